#pragma once
// Build identity: the version and the source commit, recorded in run summaries and printed by
// `fluidbed --version`.
namespace fluidbed::solver {
const char* version();
/// The git commit the build was configured at ("unknown" outside a checkout).
const char* commit();
}  // namespace fluidbed::solver
