// The property sweep (README.md): default runs that never stop, with balanced mass and
// momentum and, below u_mf, the closure's packed pressure drop.
#include "property_sweep.hpp"

#include "fluidbed/solver/cfd/fluid.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

using namespace fluidbed::verify::sweep;

namespace {

/// At every sample (each 1 ms) the last fluid step's mass and momentum balances are below
/// 1e-12 (issue 44); over every fluid step, below the pressure solver's own mass-balance target
/// (cfd::mass_balance_target, 1e-11: the lagged CG stops there) and the same for the momentum
/// ledger (round-off of sums over the particles).
constexpr double sample_balance_limit = 1e-12;
constexpr double step_balance_limit = fluidbed::cfd::mass_balance_target;
/// dp/W of the bed below u_mf against the closure's packed branch at the run's own eps0:
/// within 35 %. The packed branch assumes a uniform bed at eps0; a bed 20-40 diameters high
/// and 8-20 wide has its looser wall and surface layers (eps0 is the mean below the surface),
/// and the 2D beds' gas short-cuts along the walls (measured on the reduced grid: README).
constexpr double drop_tolerance = 0.35;

std::string cache_dir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("fluidbed-sweep-cache-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

nlohmann::json to_json(const SweepOutcome& o) {
  return {{"material", o.point.material.name}, {"Ar", o.point.material.m.archimedes()},
          {"density_ratio", o.point.material.m.rho_p / o.point.material.m.rho_f},
          {"closure", o.point.closure}, {"voidage_method", o.point.voidage_method},
          {"geometry", geometry_name(o.point.geometry)}, {"stopped", o.stopped},
          {"message", o.message}, {"dt_dem", o.dt_dem}, {"interval_start", o.interval_start},
          {"interval_min", o.interval_min}, {"max_mass_balance", o.max_mass_balance},
          {"max_momentum_balance", o.max_momentum_balance},
          {"max_sample_mass_balance", o.max_sample_mass_balance},
          {"max_sample_momentum_balance", o.max_sample_momentum_balance},
          {"max_coupling_number", o.max_coupling_number}, {"eps0", o.eps0},
          {"drop_over_weight", o.drop_over_weight},
          {"expected_drop_over_weight", o.expected_drop_over_weight}, {"wall_s", o.wall_s}};
}

void check(const SweepOutcome& o) {
  INFO(o.point.material.name << " (Ar " << o.point.material.m.archimedes() << ", rho_p/rho_f "
                             << o.point.material.m.rho_p / o.point.material.m.rho_f << "), "
                             << o.point.closure << ", " << o.point.voidage_method << ", "
                             << geometry_name(o.point.geometry) << ": " << o.message);
  REQUIRE_FALSE(o.stopped);
  CHECK(o.max_sample_mass_balance < sample_balance_limit);
  CHECK(o.max_sample_momentum_balance < sample_balance_limit);
  CHECK(o.max_mass_balance < step_balance_limit);
  CHECK(o.max_momentum_balance < step_balance_limit);
  CHECK(o.drop_over_weight ==
        Approx(o.expected_drop_over_weight).epsilon(drop_tolerance));
}

void print(const SweepOutcome& o) {
  std::printf("%-18s %-16s %-6s %-15s %-7s dt %.3g N %d-%d cn %.2f eps0 %.3f dp/W %.3f (%.3f) "
              "mass %.1e/%.1e mom %.1e/%.1e %.1f s %s\n",
              o.point.material.name.c_str(), o.point.closure.c_str(),
              o.point.voidage_method.c_str(), geometry_name(o.point.geometry),
              o.stopped ? "STOPPED" : "ran", o.dt_dem, o.interval_min, o.interval_start,
              o.max_coupling_number, o.eps0, o.drop_over_weight, o.expected_drop_over_weight,
              o.max_sample_mass_balance, o.max_mass_balance, o.max_sample_momentum_balance,
              o.max_momentum_balance, o.wall_s, o.message.c_str());
}

}  // namespace

TEST_CASE("property sweep: default runs never stop and hold their bands (reduced grid)",
          "[coupled][property-sweep]") {
  const std::string cache = cache_dir();
  for (const SweepPoint& p : reduced_grid()) {
    const SweepOutcome o = run_point(p, cache);
    print(o);
    check(o);
  }
  std::filesystem::remove_all(cache);
}

// The whole grid as a study (hidden from CTest): coupled_verify "[property-sweep-full]";
// writes property-sweep.json to $FLUIDBED_SWEEP_OUT (default: the working directory).
TEST_CASE("property sweep: the full grid", "[.][property-sweep-full]") {
  const std::string cache = cache_dir();
  nlohmann::json rows = nlohmann::json::array();
  const char* out = std::getenv("FLUIDBED_SWEEP_OUT");
  const std::filesystem::path file = std::filesystem::path(out ? out : ".") / "property-sweep.json";
  for (const SweepPoint& p : full_grid()) {
    const SweepOutcome o = run_point(p, cache);
    print(o);
    rows.push_back(to_json(o));
    std::ofstream(file) << nlohmann::json{{"points", rows}}.dump(1) << '\n';
    check(o);
  }
  std::filesystem::remove_all(cache);
}
