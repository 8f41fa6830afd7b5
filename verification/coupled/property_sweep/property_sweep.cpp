#include "property_sweep.hpp"

#include "../case_util.hpp"

#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/coupling/exchange.hpp"
#include "fluidbed/solver/dem/stability.hpp"
#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/drag.hpp"
#include "fluidbed/theory/pbm.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <utility>

namespace fluidbed::verify::sweep {

namespace {

/// The material of a target Archimedes number at a given fluid, density ratio and diameter:
/// mu = sqrt(rho_f (rho_p - rho_f) g d^3 / Ar).
SweepMaterial with_archimedes(std::string name, double rho_f, double density_ratio, double d,
                              double Ar) {
  theory::Material m;
  m.d = d;
  m.rho_f = rho_f;
  m.rho_p = density_ratio * rho_f;
  m.mu = std::sqrt(rho_f * (m.rho_p - rho_f) * theory::g * d * d * d / Ar);
  return {std::move(name), m};
}

/// The bed's geometry in diameters: width, height, fluid cells across, particles.
struct Shape {
  double width_d, height_d;
  int nx, ny, count;
  bool periodic;
};
Shape shape(Geometry g) {
  switch (g) {
    case Geometry::column: return {8, 60, 1, 30, 300, true};       // cells 8 d x 2 d
    case Geometry::walled_2d: return {20, 40, 10, 20, 400, false};  // cells 2 d x 2 d
    case Geometry::periodic_2d: return {20, 40, 10, 20, 400, true};
  }
  return {};
}

/// dem.dt of a material: within its contacts (0.8 of the Rayleigh time at the scenes' E,
/// where the paper's bed runs at 1.1) and within the coupling's stability limit in a packed
/// bed at rest at eps = 0.36 (random close packing) under the stiffest registered closure,
/// so that one DEM step per fluid step is stable there (coupling_stability.hpp).
constexpr double rayleigh_fraction = 0.8;
constexpr double dense_voidage = 0.36;
constexpr double coupling_fraction = 0.8;
/// The scenes' contact modulus and Poisson ratio (water-glass.toml) [Pa], [-].
constexpr double scene_E = 1e8, scene_nu = 0.25;
/// The inlet as a fraction of the closure's u_mf at a nominal packed voidage of 0.40 [-].
constexpr double inlet_fraction = 0.5;
constexpr double nominal_eps0 = 0.40;
/// Samples of the run [s]; the pressure drop is read over the last 40 % of them.
constexpr double sample_interval = 1e-3;
constexpr double read_fraction = 0.4;

double material_dt(const theory::Material& m) {
  double dt = rayleigh_fraction * dem::rayleigh_time(0.5 * m.d, m.rho_p, scene_E, scene_nu);
  for (const auto& info : theory::closure_list())
    dt = std::min(dt, coupling_fraction *
                          coupling::make_exchange(info.name, m)->coupling_limit(dense_voidage, 0.0));
  // Three significant digits, so the scene prints as it runs.
  const double p = std::pow(10.0, std::floor(std::log10(dt)) - 2);
  return std::floor(dt / p) * p;
}

}  // namespace

const char* geometry_name(Geometry g) {
  switch (g) {
    case Geometry::column: return "periodic-column";
    case Geometry::walled_2d: return "walled-2d";
    case Geometry::periodic_2d: return "periodic-2d";
  }
  return "?";
}

const std::vector<SweepMaterial>& materials() {
  static const std::vector<SweepMaterial> list{
      with_archimedes("liquid-1.2-Ar1e-2", 1000.0, 1.2, 100e-6, 1e-2),  // near-neutral, viscous
      with_archimedes("liquid-2.5-Ar10", 1000.0, 2.5, 100e-6, 10.0),    // glass in water
      with_archimedes("liquid-1.5-Ar300", 800.0, 1.5, 300e-6, 300.0),   // plastic in oil
      with_archimedes("liquid-8-Ar1e4", 1000.0, 8.0, 500e-6, 1e4),      // steel in water
      with_archimedes("gas-1000-Ar1e-2", 1.2, 1000.0, 20e-6, 1e-2),     // fine powder
      with_archimedes("gas-2000-Ar1e3", 1.2, 2000.0, 225e-6, 1e3),      // glass in air
  };
  return list;
}

std::vector<SweepPoint> full_grid() {
  std::vector<SweepPoint> grid;
  for (const auto& mat : materials())
    for (const auto& info : theory::closure_list())
      for (const char* method : {"exact", "kernel"})
        for (Geometry g : {Geometry::column, Geometry::walled_2d, Geometry::periodic_2d})
          grid.push_back({mat, std::string(info.name), method, g});
  return grid;
}

std::vector<SweepPoint> reduced_grid() {
  const std::array<std::pair<const char*, Geometry>, 6> pairs{{
      {"exact", Geometry::column}, {"kernel", Geometry::walled_2d},
      {"exact", Geometry::periodic_2d}, {"kernel", Geometry::column},
      {"exact", Geometry::walled_2d}, {"kernel", Geometry::periodic_2d}}};
  std::vector<SweepPoint> grid;
  const auto& closures = theory::closure_list();
  for (std::size_t k = 0; k < materials().size(); ++k)
    for (std::size_t c = 0; c < closures.size(); ++c) {
      const auto& [method, g] = pairs[(k + c) % pairs.size()];
      grid.push_back({materials()[k], std::string(closures[c].name), method, g});
    }
  return grid;
}

scene::Scene sweep_scene(const SweepPoint& p) {
  const theory::Material& m = p.material.m;
  const Shape s = shape(p.geometry);
  const double u_mf = theory::ParticleBed(m, p.closure, nominal_eps0).u_mf();
  scene::Scene sc = scene::Scene::named("water-glass");
  for (const std::string& a :
       {"scene.name=sweep-" + p.material.name, "material.d=" + g17(m.d),
        "material.rho_p=" + g17(m.rho_p), "material.rho_f=" + g17(m.rho_f),
        "material.mu=" + g17(m.mu), "particles.count=" + std::to_string(s.count),
        "box.width=" + g17(s.width_d * m.d), "box.height=" + g17(s.height_d * m.d),
        "box.depth=" + g17(m.d), std::string("box.periodic_x=") + (s.periodic ? "true" : "false"),
        "fluid.nx=" + std::to_string(s.nx), "fluid.ny=" + std::to_string(s.ny),
        "fluid.closure=" + p.closure, "fluid.voidage_method=" + p.voidage_method,
        "dem.dt=" + g17(material_dt(m)), "inlet.velocities=" + g17(inlet_fraction * u_mf)})
    sc.set(a);
  return sc;
}

SweepOutcome run_point(const SweepPoint& p, const std::string& pack_cache, double duration) {
  SweepOutcome o;
  o.point = p;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    const scene::Scene sc = sweep_scene(p);
    o.dt_dem = sc.config().dem.dt;
    const PackCacheEntry entry = pack_cache_entry(pack_cache, sc);
    CoupledRun run(sc, false, entry.from);
    if (!entry.store.empty()) run.store_packed_bed(entry.store);
    o.eps0 = run.packing().eps0;
    o.interval_start = run.coupling_interval();
    std::vector<double> drops;
    double weight = 0;
    for (double t = sample_interval; t < duration + 0.5 * sample_interval; t += sample_interval) {
      run.advance_to(t);
      const Sample s = run.sample();
      o.max_sample_mass_balance = std::max(o.max_sample_mass_balance, s.mass_balance);
      o.max_sample_momentum_balance = std::max(o.max_sample_momentum_balance, s.momentum_balance);
      if (t >= (1.0 - read_fraction) * duration) drops.push_back(s.pressure_drop);
      weight = s.bed_weight_per_area;
    }
    double sum = 0;
    for (double d : drops) sum += d;
    o.drop_over_weight = sum / double(drops.size()) / weight;
    o.expected_drop_over_weight =
        theory::ParticleBed(p.material.m, p.closure, o.eps0)
            .packed_drop_over_weight(sc.config().inlet.velocities.front());
    const RunSummary& sum_ = run.summary();
    o.interval_min = sum_.coupling_interval_min;
    o.max_mass_balance = sum_.max_mass_balance;
    o.max_momentum_balance = sum_.max_momentum_balance;
    o.max_coupling_number = sum_.max_coupling_number;
  } catch (const std::exception& e) {
    o.stopped = true;
    o.message = e.what();
  }
  o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}

}  // namespace fluidbed::verify::sweep
