// The coupling's stability limit against runs: issue 44's column at three density ratios, at a
// fixed coupling interval below and above the limit min_i a*(eps_i) m_i / K'_i that
// CoupledRun evaluates on the packed bed (coupling_stability.hpp). README.md: the derivation,
// the measured thresholds and the tolerances.
#include "../case_util.hpp"

#include "fluidbed/solver/coupled_run.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace fluidbed;

namespace {

constexpr double settle_time = 0.03;  // run time of each fixed-interval run [s]
/// The fixed intervals, as fractions of the limit: measured thresholds lie at 0.9-1.5 of it
/// (README), so 0.6 must run and 1.8 must stop.
constexpr double below = 0.6, above = 1.8;

struct Material {
  const char* name;
  double rho_p, mu, dt;  // the particle relaxation time rho_p d^2 / (18 mu) held at 1.39 ms
};

scene::Scene column(const Material& m) {
  scene::Scene s = scene::Scene::named(std::string(FLUIDBED_CASE_DIR) + "/coupling_stability/column.toml");
  s.set("material.rho_p=" + verify::g17(m.rho_p));
  s.set("material.mu=" + verify::g17(m.mu));
  s.set("dem.dt=" + verify::g17(m.dt));
  return s;
}

}  // namespace

TEST_CASE("coupling stability: fixed intervals below the limit run, above it stop",
          "[coupled][coupling-stability]") {
  // rho_f / rho_p = 0.04, 0.4 (glass in water), 0.83: the limit's added-mass share grows.
  const std::vector<Material> materials{{"heavy (rho_p/rho_f = 25)", 25000.0, 0.04, 3e-6},
                                        {"glass (2.5)", 2500.0, 4e-3, 3e-6},
                                        {"light (1.2)", 1200.0, 1.92e-3, 2e-6}};
  for (const Material& m : materials) {
    INFO(m.name);
    scene::Scene s = column(m);
    CoupledRun automatic(s, false);
    const double limit = automatic.coupling_limit();
    const double dt = s.config().dem.dt;
    REQUIRE(std::isfinite(limit));
    // The automatic interval starts at coupling.stability_fraction x the limit (at least one
    // DEM step) and stays within it.
    const double fraction = s.config().coupling.stability_fraction;
    CHECK(automatic.coupling_interval() <= std::max(1, static_cast<int>(fraction * limit / dt)));
    REQUIRE_NOTHROW(automatic.advance_to(settle_time));
    CHECK(automatic.summary().max_coupling_number <= fraction + 1e-12);

    const int n_below = std::max(1, static_cast<int>(below * limit / dt));
    const int n_above = static_cast<int>(std::ceil(above * limit / dt));
    INFO("limit " << limit << " s = " << limit / dt << " DEM steps; below " << n_below
                  << ", above " << n_above);
    s.set("coupling.interval=" + std::to_string(n_below));
    CoupledRun stable(s, false, "");
    CHECK_NOTHROW(stable.advance_to(settle_time));
    s.set("coupling.interval=" + std::to_string(n_above));
    CoupledRun unstable(s, false, "");
    CHECK_THROWS(unstable.advance_to(settle_time));
  }
}

TEST_CASE("coupling stability: one DEM step per fluid step runs a bed of density ratio 1.2",
          "[coupled][coupling-stability]") {
  // The DEM's first half kick of an interval took the last evaluation's force, the old fluid
  // force: lagged by dt_dem/2, at one DEM step per fluid step a light bed diverged (this bed
  // stopped at t = 84 us, before exchange.cpp hands the change of the force to that kick).
  scene::Scene s = column({"light", 1200.0, 1.92e-3, 2e-6});
  s.set("coupling.interval=1");
  CoupledRun run(s, false);
  REQUIRE_NOTHROW(run.advance_to(settle_time));
  CHECK(run.summary().max_mass_balance < 1e-12);
  CHECK(run.summary().max_momentum_balance < 1e-12);
}
