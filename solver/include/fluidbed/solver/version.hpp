#pragma once
// Build identity: the version and the source commit, recorded in run summaries and printed by
// `fluidbed --version`.
namespace fluidbed::solver {
const char* version();
/// The git commit the build was made from, stamped at every build ("unknown" outside a
/// checkout; ci/commit_stamp.cmake).
const char* commit();
}  // namespace fluidbed::solver
