// The automatic coupling interval follows the run's state: a plug packing against the top grid
// at 0.2 m/s in a walled 2D alumina bed needs a shorter fluid step than the clear-fluid bound
// the interval starts from. Fixed within that bound the run stops (explicit number > 1);
// automatic, it adapts and runs with the number <= 1.
#include "fluidbed/solver/coupled_run.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace fluidbed;

namespace {

constexpr double packing_time = 0.05;  // the plug forms at 0.02-0.04 s

scene::Scene packing_plug() {
  scene::Scene s = scene::Scene::named("alumina-air");
  for (const char* a : {"particles.count=945", "box.width=2.1e-3", "box.height=0.006",
                        "fluid.nx=10", "fluid.ny=20", "inlet.velocities=0.2",
                        "packing.lattice_fill=0.5", "packing.random_speed=0.01"})
    s.set(a);
  return s;
}

}  // namespace

TEST_CASE("automatic coupling interval: adapts where the fixed starting interval stops",
          "[coupled][interval]") {
  // Reference: FluidSolver's explicit number must stay <= 1 (fluid.hpp). The automatic interval
  // starts at 0.9 x the clear-fluid limit and aims at 0.8 x the limit of the last step; as the
  // plug forms it went from 752 down to 657 DEM steps with the number at 0.88 (measured with
  // the soft settling of the packing, issue 11). Fixed at the start the number
  // reaches only ~1.0 (1.016 at 1988656, below 1 in other realisations of the packing): the
  // fixed run is set 10 % above the start, still within the clear-fluid limit (1/0.9 = 1.11 x
  // the start), where the plug drives the number to ~1.1.
  scene::Scene s = packing_plug();
  CoupledRun automatic(s, false);
  REQUIRE_NOTHROW(automatic.advance_to(packing_time));
  const RunSummary& sum = automatic.summary();
  CHECK(sum.max_explicit_stability <= 1.0);
  CHECK(sum.coupling_interval_min < sum.coupling_interval);
  CHECK(sum.coupling_interval_changes > 0);
  // Mass and momentum stay balanced across the interval changes (the fluid step spans the
  // DEM interval that actually ran): the solver's own per-step targets.
  CHECK(sum.max_mass_balance < 1e-9);
  CHECK(sum.max_momentum_balance < 1e-9);

  // The fixed run 10 % above the ceiling the clear-fluid limit sets (nominal_interval(); the
  // start itself may sit below it, at the coupling's stability limit).
  constexpr double above_start = 1.1;  // < 1/0.9: within the clear-fluid limit
  s.set("coupling.interval=" +
        std::to_string(static_cast<int>(above_start * automatic.nominal_interval())));
  CoupledRun fixed(s, false);
  CHECK_THROWS_WITH(fixed.advance_to(packing_time),
                    Catch::Contains("explicit") && Catch::Contains("coupling.interval"));
}
