// Build identity, recorded in run summaries.
#include "fluidbed/solver/version.hpp"

#ifdef FLUIDBED_COMMIT_HEADER
#include FLUIDBED_COMMIT_HEADER
#endif
#ifndef FLUIDBED_COMMIT
#define FLUIDBED_COMMIT "unknown"
#endif

namespace fluidbed::solver {
const char* version() { return "0.1.0"; }
const char* commit() { return FLUIDBED_COMMIT; }
}  // namespace fluidbed::solver
