#pragma once
// The Particle Bed Model of one material and closure as JSON: what `fluidbed theory --json`
// prints and what `fluidbed verify` writes beside its results (DIR/theory/<scene>.json) for the
// report's theory curves. `sweep` > 0 adds the curves (sweep: eps, U_eq, u_K, u_D) with
// that many points.
#include "fluidbed/theory/material.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace fluidbed::app {

nlohmann::json theory_json(const theory::Material& m, const std::string& source,
                           const std::string& closure, double eps0, int sweep);

}  // namespace fluidbed::app
