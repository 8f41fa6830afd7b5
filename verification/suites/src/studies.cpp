// The two studies beside the verification suites (README.md: The trade suite, The extremes
// suite):
//  - "trade": the speed-accuracy trade. Three fixed cases, each cost knob swept alone from the
//    case's base settings; every run's error against the PBM and against the finest run of its
//    knob's sweep, with its wall time (trade_table).
//  - "extremes": the stability matrix. Runs at the edges of the parameter space, each ending
//    refused, stopped, stable and accurate, or (a bug) unstable and undetected.
#include "fluidbed/solver/version.hpp"
#include "internal.hpp"

#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/pbm.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>


namespace fluidbed::verification::detail {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

// ------------------------------------------------------------------------------ trade cases

/// Hertz contact time scales as E^(-2/5): the E knob moves dt with it, keeping the run at the
/// same fraction of its contact stability limit (the real cost of a stiffer contact).
constexpr double hertz_dt_exponent = -0.4;

double round3(double x) {
  const double p = std::pow(10.0, std::floor(std::log10(x)) - 2);
  return std::round(x / p) * p;
}

struct Variant {
  std::string knob, value;
  std::optional<double> value_num;
  std::vector<std::string> sets;
  bool finest = false;
};

/// Builds a group: the base run (finest for the knobs in `base_finest`) and one run per variant.
void add_group(std::vector<CaseSpec>& out, const CaseSpec& base, const std::string& group,
               const std::vector<std::pair<std::string, std::string>>& quantities,
               const std::vector<std::string>& base_finest, const std::vector<Variant>& variants) {
  CaseSpec b = base;
  b.name = "trade-" + group + "-base";
  b.trade = TradeInfo{group, "base", "base", std::nullopt, quantities, base_finest};
  out.push_back(b);
  for (const auto& v : variants) {
    CaseSpec c = base;
    std::string label = v.value_num ? str(*v.value_num) : v.value;
    for (char& ch : label)
      if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-') ch = '_';
    c.name = "trade-" + group + "-" + v.knob + "-" + label;
    c.sets.insert(c.sets.end(), v.sets.begin(), v.sets.end());
    c.trade = TradeInfo{group, v.knob, v.value, v.value_num, quantities,
                        v.finest ? std::vector<std::string>{v.knob} : std::vector<std::string>{}};
    out.push_back(c);
  }
}

Variant dt_variant(double dt, bool finest = false) {
  return {"dt", str(dt) + " s", dt, {"dem.dt=" + str(dt)}, finest};
}

Variant E_variant(double E, double E_base, double dt_base, bool finest = false) {
  const double dt = round3(dt_base * std::pow(E / E_base, hertz_dt_exponent));
  return {"E", str(E) + " Pa (dt " + str(dt) + " s)", E,
          {"particles.E=" + str(E), "dem.E_wall=" + str(E), "dem.dt=" + str(dt)}, finest};
}

Variant interval_variant(int n, bool finest = false) {
  return {"coupling_interval", std::to_string(n), double(n),
          {"coupling.interval=" + std::to_string(n)}, finest};
}

Variant grid_variant(int nx, int ny, bool finest = false) {
  return {"grid", std::to_string(nx) + "x" + std::to_string(ny), double(nx * ny),
          {"fluid.nx=" + std::to_string(nx), "fluid.ny=" + std::to_string(ny)}, finest};
}

/// The bed width at the same bed height (particle count in proportion). A narrower box needs a
/// taller initial lattice (packing.lattice_fill) to hold its particles at 1.05 d spacing.
Variant width_variant(double W, int n, int nx, bool finest = false, double lattice_fill = 0) {
  Variant v{"width", str(W * 1e3) + " mm (" + std::to_string(n) + " particles)", double(n),
            {"box.width=" + str(W), "particles.count=" + std::to_string(n),
             "fluid.nx=" + std::to_string(nx)},
            finest};
  if (lattice_fill > 0) v.sets.push_back("packing.lattice_fill=" + str(lattice_fill));
  return v;
}

}  // namespace

std::vector<CaseSpec> trade_cases() {
  std::vector<CaseSpec> v;
  {
    // water-step: the quick suite's glass column, shortened: fluidized at 1.2 mm/s, stepped to
    // 1.5 mm/s at 4 s (Fig. 2), 8 s. Base: E = 1e7 Pa, dt = 5e-6 s, automatic coupling
    // interval (20), 1 x 60 cells, kernel voidage (the reference: exact volumes lock the
    // surface to cell faces), planar, 1D, 2 mm / 600 particles.
    CaseSpec c = glass_column_case();
    c.doc = "trade: water column, step 1.2 -> 1.5 mm/s";
    c.t_step = 4.0;
    c.duration = 8.0;
    const double E0 = 1e7, dt0 = 5e-6;
    add_group(v, c, "water-step",
              {{"surface-speed-from-steady", "water-step-rate"},
               {"final-voidage-u2", "water-step-voidage"}},
              {"voidage_method"},
              {dt_variant(2.5e-6, true), dt_variant(8e-6), dt_variant(1.2e-5),
               E_variant(1e6, E0, dt0), E_variant(1e8, E0, dt0, true),
               interval_variant(5, true), interval_variant(50),
               grid_variant(1, 30), grid_variant(1, 120, true),
               {"voidage_method", "exact", std::nullopt, {"fluid.voidage_method=exact"}, false},
               {"mode", "full3d", std::nullopt, {"particles.mode=full3d"}, true},
               {"fluid_dim", "2D (5 x 60)", 5.0, {"fluid.nx=5"}, true},
               width_variant(1e-3, 300, 1, false, 0.9), width_variant(4e-3, 1200, 1, true)});
  }
  {
    // alumina-6: the quick suite's 2D alumina bed at 6 mm/s (below u_mb: homogeneous), 0.2 s,
    // steady voidage over [0.1, 0.2] s. Base: E = 1e8 Pa, dt = 5e-7 s (the paper's), automatic
    // interval, 10 x 40 cells, exact, planar, 2D, 1.5 mm / 1200 particles.
    CaseSpec c = alumina_2d_case(6.0e-3);
    c.doc = "trade: 2D alumina bed at 6 mm/s";
    c.duration = 0.2;
    const double E0 = 1e8, dt0 = 5e-7;
    add_group(v, c, "alumina-6", {{"steady-voidage", "alumina-6-voidage"}},
              {"voidage_method", "fluid_dim"},
              {dt_variant(2.5e-7, true), dt_variant(1e-6), dt_variant(2e-6),
               E_variant(1e7, E0, dt0), E_variant(1e9, E0, dt0, true),
               interval_variant(100, true), interval_variant(1000),
               grid_variant(5, 20), grid_variant(20, 80, true),
               {"voidage_method", "kernel", std::nullopt, {"fluid.voidage_method=kernel"}, false},
               {"mode", "full3d", std::nullopt, {"particles.mode=full3d"}, true},
               {"fluid_dim", "1D (1 x 40)", 1.0, {"fluid.nx=1"}, false},
               width_variant(0.75e-3, 600, 5), width_variant(3e-3, 2400, 20, true)});
  }
  {
    // rain-down-1.5: the quick suite's walled 2D plug, narrowed to 30 d, dropped to 1.5 u_mf
    // of its measured interior; the paper's interface speed (plug thickness / detachment time,
    // over u_D). Base: E = 1e8 Pa, dt = 5e-7 s, automatic interval, 10 x 20 cells, exact,
    // planar, 2D, 2.1 mm (30 d) / 945 particles; the width knob's finest is the quick suite's
    // 5 mm.
    CaseSpec c = rain_down_case(1.5);
    c.sets = cat({short_fall, {"particles.count=945", "box.width=2.1e-3",
                               "box.height=0.006", "fluid.nx=10", "fluid.ny=20"}});
    c.doc = "trade: 2D walled alumina rain-down at 1.5 u_mf";
    c.fit_group = "";  // one velocity under different knobs: no fit
    const double E0 = 1e8, dt0 = 5e-7;
    add_group(v, c, "rain-down-1.5", {{"interface-speed-paper", "rain-down-1.5-speed"}},
              {"voidage_method", "fluid_dim"},
              {dt_variant(2.5e-7, true), dt_variant(1e-6),
               E_variant(1e7, E0, dt0), E_variant(1e9, E0, dt0, true),
               interval_variant(100, true), interval_variant(300),
               grid_variant(5, 10), grid_variant(20, 40, true),
               {"voidage_method", "kernel", std::nullopt, {"fluid.voidage_method=kernel"}, false},
               {"mode", "full3d", std::nullopt, {"particles.mode=full3d"}, true},
               {"fluid_dim", "1D (1 x 20)", 1.0, {"fluid.nx=1"}, false},
               width_variant(1.05e-3, 472, 5), width_variant(5e-3, 2250, 25, true)});
  }
  return v;
}

// ------------------------------------------------------------------------------ extremes cases

namespace {

using Check = ExtremeInfo::Check;

// A small periodic water column (300 glass spheres, 2 mm x 2 cm, 1 x 20 cells, E = 1e7 Pa,
// dt = 5e-6 s): the base most water edges start from.
const std::vector<std::string> small_water{"particles.count=300", "box.width=2e-3",
                                           "box.height=0.02", "fluid.nx=1", "fluid.ny=20",
                                           "box.periodic_x=true"};
// A small periodic air column (300 alumina particles, 0.7 mm x 6 mm, 1 x 30 cells).
const std::vector<std::string> small_air{"particles.count=300", "box.width=7e-4",
                                         "box.height=0.006", "fluid.nx=1", "fluid.ny=30",
                                         "box.periodic_x=true"};
// Particles left where the lattice puts them (no settling): a dilute suspension at rest. A
// function: plain_settling lives in another translation unit (no static-initialisation order).
std::vector<std::string> spread() {
  return cat({{"packing.max_time=1e-6", "packing.lattice_fill=0.95", "packing.random_speed=0",
               "packing.allow_unsettled=true"},
              plain_settling});
}

const char* at_rest_reason =
    "1 % relative on the mean bed voidage against the packed eps0: below u_mf a bed must stay "
    "packed; a contact or coupling instability would lift, compress or scatter it";
const char* settling_reason =
    "3 % relative: in a dilute batch suspension (zero net volumetric flux) each particle "
    "falls at U_eq(eps) of the PBM at the voidage of its cell (the slip is the superficial "
    "U); 3 % covers the self-voidage of a particle in its cell and the finite averaging";

CaseSpec extreme(const std::string& name, const std::string& scene_name,
                 std::vector<std::string> sets, const std::string& edge,
                 const std::string& expected, Check check, double tolerance, double duration,
                 const std::string& reason) {
  CaseSpec c;
  c.name = name;
  c.kind = Kind::extreme;
  c.scene = scene_name;
  c.sets = std::move(sets);
  c.doc = edge;
  c.duration = duration;
  c.sample_interval = duration / 50;
  c.extreme = ExtremeInfo{edge, expected, check, tolerance, 0, reason, ""};
  return c;
}

}  // namespace

std::vector<CaseSpec> extreme_cases() {
  std::vector<CaseSpec> v;
  const std::vector<std::string> water = cat({soft_water, short_fall, small_water});
  auto at_rest = [&](CaseSpec c, double U_over_umf) {
    c.extreme->U_over_umf = U_over_umf;
    return c;
  };
  // A refusal or stop must name what causes it: the fragment its message must contain.
  auto says = [](CaseSpec c, std::string fragment) {
    c.extreme->expected_message = std::move(fragment);
    return c;
  };
  // --- time step against the contact limit (E = 1e7 Pa: limit ~9.5e-6 s for this bed)
  v.push_back(at_rest(extreme("dt-near-limit", "water-glass", cat({water, {"dem.dt=8.5e-6"}}),
                              "dt just below the contact stability limit", "stable-accurate",
                              Check::packed_at_rest, 0.01, 0.3, at_rest_reason), 0.8));
  v.push_back(says(extreme("dt-beyond-limit", "water-glass", cat({water, {"dem.dt=1.5e-5"}}),
                      "dt 1.6x beyond the contact stability limit", "refused",
                      Check::packed_at_rest, 0.01, 0.3, at_rest_reason), "dem.dt = 1.5e-05 s is beyond the contact stability limit"));
  v.push_back(says(at_rest(extreme("dt-beyond-limit-forced", "water-glass",
                              cat({water, {"dem.dt=1.5e-5", "dem.allow_unstable_dt=true"}}),
                              "dt 1.6x beyond the limit, run anyway (dem.allow_unstable_dt)",
                              "stopped", Check::packed_at_rest, 0.01, 0.3, at_rest_reason),
                      0.8), "dem: unstable run: dem.dt = 1.5e-05 s is beyond the contact stability limit"));
  v.push_back(says(extreme("paper-water-dt", "water-glass",
                      cat({short_fall, small_water, {"dem.dt=1e-5"}}),
                      "the paper's water setting: E = 1e8 Pa at dt = 1e-5 s", "refused",
                      Check::packed_at_rest, 0.01, 0.3, at_rest_reason), "dem.dt = 1e-05 s is beyond the contact stability limit"));
  // --- contact stiffness
  v.push_back(at_rest(extreme("very-soft-contacts", "water-glass",
                              cat({water, {"particles.E=1e5", "dem.E_wall=1e5"}}),
                              "very soft contacts: E = 1e5 Pa, 1000x below the paper's",
                              "stable-accurate", Check::packed_at_rest, 0.01, 0.3,
                              at_rest_reason), 0.8));
  // Measured: the settling bed's overlap reaches 0.254 R at t = 0.022 s (limit 0.25 R).
  v.push_back(says(extreme("too-soft-contacts", "water-glass",
                      cat({water, {"particles.E=1e4", "dem.E_wall=1e4"}}),
                      "contacts too soft for the bed's weight: E = 1e4 Pa (overlap > 0.25 R)",
                      "stopped", Check::packed_at_rest, 0.01, 0.3, at_rest_reason), "dem: unstable run: overlap/R"));
  v.push_back(says(extreme("very-stiff-contacts", "water-glass",
                      cat({water, {"particles.E=1e11", "dem.E_wall=1e11"}}),
                      "very stiff contacts (E = 1e11 Pa) at the soft contacts' dt 5e-6 s",
                      "refused", Check::packed_at_rest, 0.01, 0.3, at_rest_reason), "dem.dt = 5e-06 s is outside the allowed range (0, "));
  v.push_back(at_rest(extreme("very-stiff-contacts-small-dt", "water-glass",
                              cat({water, {"particles.E=1e11", "dem.E_wall=1e11",
                                           "dem.dt=1.2e-7", "particles.count=100",
                                           "box.height=0.01", "fluid.ny=10"}}),
                              "very stiff contacts (E = 1e11 Pa) at dt = 1.2e-7 s", "stable-accurate",
                              Check::packed_at_rest, 0.01, 0.02, at_rest_reason), 0.8));
  // --- voidage edges
  v.push_back(extreme("dilute-suspension", "water-glass",
                      cat({soft_water, spread(),
                           {"particles.count=20", "box.width=2e-3", "box.height=0.03",
                            "fluid.nx=1", "fluid.ny=15", "box.periodic_x=true"}}),
                      "voidage -> 1: 20 glass spheres settling in water (eps > 0.99)",
                      "stable-accurate", Check::batch_settling, 0.03, 0.3, settling_reason));
  v.push_back(at_rest(extreme("packing-limit-fine-cells", "water-glass",
                              cat({water, {"fluid.ny=100"}}),
                              "voidage at the packing limit in cells one diameter tall",
                              "stable-accurate", Check::packed_at_rest, 0.01, 0.3,
                              at_rest_reason), 0.9));
  v.push_back(says(extreme("voidage-ceiling-above-1", "water-glass",
                      cat({water, {"fluid.eps_ceiling=1.2"}}), "a voidage limit outside (0, 1]",
                      "refused", Check::packed_at_rest, 0.01, 0.3, at_rest_reason), "fluid.eps_ceiling = 1.2"));
  v.push_back(says(extreme("voidage-floor-zero", "water-glass", cat({water, {"fluid.eps_floor=0"}}),
                      "a voidage floor of 0 (drag closures diverge)", "refused",
                      Check::packed_at_rest, 0.01, 0.3, at_rest_reason), "fluid.eps_floor = 0"));
  // --- cells against particles
  v.push_back(at_rest(extreme("cells-smaller-than-particle", "water-glass",
                              cat({water, {"fluid.nx=10", "fluid.ny=200"}}),
                              "cells smaller than a particle: 0.2 x 0.1 mm for d = 0.2 mm",
                              "stable-accurate", Check::packed_at_rest, 0.01, 0.3,
                              at_rest_reason), 0.8));
  // --- coupling interval against the fluid's explicit limit and the particles' relaxation
  {
    // The rain-down packing flow (0.2 m/s) with 2000 DEM steps per fluid step: dt_cfd = 1 ms
    // against the fluid's explicit limit of 0.36 ms on these cells (the trade study's
    // rain-down run at this interval blew up to 1000 m/s before the limit was enforced).
    auto c = extreme("coupling-beyond-fluid-limit", "alumina-air",
                     cat({short_fall, small_air, {"coupling.interval=2000"}}),
                     "a fixed coupling interval beyond the fluid's explicit (CFL, viscous) limit",
                     "refused", Check::packs_at_grid, 0.05, 0.05,
                     "the fluid's explicit convection and diffusion diverge beyond the limit");
    c.U = 0.2;
    v.push_back(says(c, "coupling.interval = 2000 gives dt_cfd"));
  }
  // Allowed at the start (coupling.interval 120 is refused there), beyond 2 m/K once the bed
  // compacts locally. The run stops with the coupling's message where the check at the fluid
  // step sees it first (seeds 2-4: 2.8-4.4 ms), or with the DEM's overlap where a particle at
  // 1.91 m/K diverged within the interval (seed 1 since det_math: 5.2 ms); that message then
  // names the overshooting drag too. Either names the smallest particle relaxation time.
  v.push_back(says(at_rest(extreme("coupling-beyond-relaxation", "water-glass",
                              cat({water, {"coupling.interval=80"}}),
                              "dt_cfd beyond twice the smallest particle relaxation time",
                              "stopped", Check::packed_at_rest, 0.01, 0.3, at_rest_reason),
                      0.8), "the smallest particle relaxation time m/K"));
  // --- Reynolds number
  v.push_back(extreme("tiny-particles", "water-glass",
                      cat({spread(),
                           {"material.d=1e-5", "particles.count=20", "box.width=1e-4",
                            "box.height=1.5e-3", "box.depth=1e-5", "fluid.nx=1",
                            "fluid.ny=15", "box.periodic_x=true", "particles.E=1e7",
                            "dem.E_wall=1e7", "dem.dt=1e-7"}}),
                      "Re_p -> 0: 10 um glass settling in water (Re_p ~ 5e-4)",
                      "stable-accurate", Check::batch_settling, 0.03, 2e-3, settling_reason));
  // --- inlet velocity
  {
    // A packed plug carries a drag of ~U/u_mf times its weight on the top grid: at 2 u_t
    // (~125x) stiff contacts hold it, and at 10 u_t (~600x) the softened E = 1e7 Pa ones.
    auto c = extreme("high-inlet-velocity", "water-glass",
                     cat({short_fall, small_water, {"dem.dt=2e-6"}}),
                     "very high inlet velocity: 0.05 m/s, 2 u_t (E = 1e8 Pa)", "stable-accurate",
                     Check::packs_at_grid, 0.05, 0.3,
                     "5 % relative on the mean particle height: far above u_t the bed must sit "
                     "as a plug against the top grid at its packed voidage");
    c.U = 0.05;
    v.push_back(c);
    // Until issue 44 this run stopped, the plug driven past 0.25 R into the grid (0.254 R at
    // t = 0.144 s, then at 0.066 s): with the interval at the coupling's stability limit the
    // plug's load no longer oscillates on top of its static drag, and it holds (mean height
    // 2.2 % above the packed plug's).
    auto d = extreme("high-inlet-velocity-soft", "water-glass", water,
                     "very high inlet velocity: 0.25 m/s, 10 u_t, softened contacts (E = 1e7 Pa)",
                     "stable-accurate", Check::packs_at_grid, 0.05, 0.3,
                     "5 % relative on the mean particle height: the softened contacts carry the "
                     "plug's drag load against the top grid at its packed voidage");
    d.U = 0.25;
    v.push_back(d);
  }
  {
    // Measured: the plug is driven into the top grid, wall overlap 0.39 R at t = 0.036 s.
    auto c = extreme("extreme-inlet-velocity-air", "alumina-air", cat({short_fall, small_air}),
                     "extreme inlet velocity: 20 m/s of air through 70 um alumina (160 u_t)",
                     "stopped", Check::packs_at_grid, 0.05, 0.05,
                     "the drag load of a plug at 160 u_t drives it into the top grid");
    c.U = 20.0;
    v.push_back(says(c, "dem: unstable run: overlap/R"));
  }
  // --- density ratio
  v.push_back(extreme("near-neutral-buoyancy", "water-glass",
                      cat({soft_water, spread(),
                           {"material.rho_p=1010", "particles.count=20", "box.width=2e-3",
                            "box.height=0.03", "fluid.nx=1", "fluid.ny=15",
                            "box.periodic_x=true"}}),
                      "density ratio 1.01 (rho_p = 1010 kg/m3 in water), dilute settling",
                      "stable-accurate", Check::batch_settling, 0.03, 0.3, settling_reason));
  v.push_back(says(extreme("density-ratio-one", "water-glass",
                      cat({water, {"material.rho_p=1000"}}), "rho_p = rho_f (no bed)",
                      "refused", Check::packed_at_rest, 0.01, 0.3, at_rest_reason), "rho_p = 1000 is outside the allowed range"));
  // The PBM puts 70 um steel in air in the bubbling class from u_mf (u_K/u_D = 4.3 > 1), so a
  // fluidized state has no uniform-bed reference; the check is the bed held at 0.8 u_mf
  // (u_mf ~ 27 mm/s: a drag 800x the alumina's at the same packing). Measured: a 2 u_mf run of
  // the 1D column overexpands to eps 0.58 against the uniform eps_eq 0.54, as the PBM says.
  v.push_back(at_rest(extreme("heavy-particles-in-air", "alumina-air",
                              cat({short_fall, small_air, {"material.rho_p=7800"}}),
                              "density ratio 6500: 70 um steel in air, held at 0.8 u_mf",
                              "stable-accurate", Check::packed_at_rest, 0.01, 0.1,
                              at_rest_reason), 0.8));
  // --- bad input
  v.push_back(says(extreme("negative-diameter", "water-glass", cat({water, {"material.d=-2e-4"}}),
                      "a negative particle diameter", "refused", Check::packed_at_rest, 0.01,
                      0.3, at_rest_reason), "material.d = -0.0002 m is outside the allowed range"));
  v.push_back(says(extreme("unknown-key", "water-glass", cat({water, {"fluid.viscosity=1e-3"}}),
                      "an unknown scene key", "refused", Check::packed_at_rest, 0.01, 0.3,
                      at_rest_reason), "unknown scene key 'fluid.viscosity'"));
  return v;
}

// ------------------------------------------------------------------------------ extremes runner

namespace {

struct CheckResult {
  double measured = std::numeric_limits<double>::quiet_NaN();
  double reference = std::numeric_limits<double>::quiet_NaN();
  std::string quantity;
  std::string insane;  ///< non-empty: what is physically wrong with the final state
};

/// Every particle finite and inside the box; every cell voidage finite, in (0, 1].
std::string sanity(const CoupledRun& run) {
  const auto& p = run.dem().particles();
  const auto& c = run.dem().config();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double R = p.radius[i];
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.vy[i]))
      return "particle " + std::to_string(i) + " has a non-finite state";
    if (p.y[i] < 0.5 * R || p.y[i] > c.box_height - 0.5 * R)
      return "particle " + std::to_string(i) + " left the box: y = " + str(p.y[i]) + " m";
  }
  for (std::size_t k = 0; k < run.voidage().size(); ++k) {
    const double e = run.voidage()[k];
    if (!std::isfinite(e) || e <= 0 || e > 1)
      return "cell " + std::to_string(k) + " voidage = " + str(e) + " outside (0, 1]";
  }
  // Round-off alone reaches 2e-8 of a tiny flux (tiny-particles: u_t = 6e-5 m/s against a
  // hydrostatic pressure field); a continuity failure is orders of magnitude larger.
  constexpr double mass_balance_sane = 1e-6;
  if (run.summary().max_mass_balance > mass_balance_sane)
    return "fluid mass balance residual " + str(run.summary().max_mass_balance);
  return "";
}

}  // namespace

json run_extreme_case(const CaseSpec& spec, const std::string& dir, const std::string& closure) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const ExtremeInfo& x = *spec.extreme;
  std::string setting;
  for (const auto& s : spec.sets) setting += (setting.empty() ? "" : " ") + s;
  if (spec.U > 0) setting += " inlet=" + str(spec.U) + " m/s";
  if (x.U_over_umf > 0) setting += " inlet=" + str(x.U_over_umf) + " u_mf";
  std::string outcome, message;
  CheckResult cr;
  json run_info = json::object();
  try {
    scene::Scene s = build_scene(spec, closure);
    CoupledRun run(s, true);
    const theory::Material m = run.material();
    const std::string clo = s.config().fluid.closure;
    const theory::ParticleBed bed(m, clo, run.packing().eps0);
    if (x.U_over_umf > 0) {
      const double U = x.U_over_umf * bed.u_mf();
      run.reset_inlet(coupling::InletSchedule({0.0}, {U}, coupling::InletSchedule::Profile::step));
      setting += " (" + str(U) + " m/s)";
    }
    const Sample first = run.sample();
    const auto& p = run.dem().particles();
    const auto& cfg = run.dem().config();
    const int nx = s.config().fluid.nx, ny = s.config().fluid.ny;
    const double dx = cfg.box_width / nx, dy = cfg.box_height / ny;
    double sum_m = 0, sum_r = 0, eps_sum = 0;
    int n_m = 0;
    const int n_samples = 50;
    for (int k = 1; k <= n_samples; ++k) {
      const double t = spec.duration * k / n_samples;
      run.advance_to(t);
      const bool in_window = t >= 0.6 * spec.duration - 1e-12;
      if (x.check == Check::batch_settling && t >= 0.2 * spec.duration) {
        // Particles clear of the floor (5 d): speed vs U_eq at the voidage of their cell.
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (p.y[i] < 5 * m.d) continue;
          const int ci = std::clamp(static_cast<int>(p.x[i] / dx), 0, nx - 1);
          const int cj = std::clamp(static_cast<int>(p.y[i] / dy), 0, ny - 1);
          const double e = run.voidage()[static_cast<std::size_t>(cj * nx + ci)];
          sum_m += -p.vy[i];
          sum_r += bed.U_eq(e);
          eps_sum += e;
          ++n_m;
        }
      } else if ((x.check == Check::packed_at_rest || x.check == Check::steady_voidage) &&
                 in_window) {
        sum_m += run.sample().eps_bed;
        ++n_m;
      }
    }
    run_info = json{{"dt", cfg.dt}, {"E", s.config().particles.E}, {"eps0", run.packing().eps0},
                    {"coupling_interval", run.coupling_interval()}, {"particles", p.size()},
                    {"grid", {nx, ny}}, {"closure", clo},
                    {"max_mass_balance", run.summary().max_mass_balance}};
    switch (x.check) {
      case Check::packed_at_rest:
        cr.quantity = "mean voidage vs packed eps0";
        cr.measured = n_m ? sum_m / n_m : cr.measured;
        cr.reference = first.eps_bed;
        break;
      case Check::steady_voidage:
        cr.quantity = "mean voidage vs eps_eq(U)";
        cr.measured = n_m ? sum_m / n_m : cr.measured;
        cr.reference = bed.eps_eq(x.U_over_umf > 0 ? x.U_over_umf * bed.u_mf() : spec.U);
        break;
      case Check::batch_settling:
        cr.quantity = "settling speed vs U_eq(eps of the cell)";
        if (n_m) {
          cr.measured = sum_m / n_m;
          cr.reference = sum_r / n_m;
          run_info["mean_cell_voidage_seen"] = eps_sum / n_m;
        }
        break;
      case Check::packs_at_grid: {
        cr.quantity = "mean particle height vs a plug against the top grid";
        double ym = 0, vp = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
          ym += p.y[i] / double(p.size());
          vp += 4.0 / 3.0 * theory::pi * std::pow(p.radius[i], 3);
        }
        const double plug = vp / ((1 - run.packing().eps0) * cfg.box_width * cfg.box_depth);
        cr.measured = ym;
        cr.reference = cfg.box_height - 0.5 * plug;
        break;
      }
    }
    cr.insane = sanity(run);
    if (!cr.insane.empty()) {
      outcome = "unstable-undetected";
      message = "ran to the end without a message, but " + cr.insane;
    } else if (!std::isfinite(cr.measured) ||
               std::abs(cr.measured - cr.reference) > x.tolerance * std::abs(cr.reference)) {
      outcome = "unstable-undetected";
      message = "ran to the end without a message, but the check failed: " + cr.quantity + " " +
                str(cr.measured) + " vs " + str(cr.reference);
    } else {
      outcome = "stable-accurate";
      message = cr.quantity + ": " + str(cr.measured) + " vs " + str(cr.reference);
    }
  } catch (const std::exception& e) {
    outcome = failure_outcome(e);
    message = e.what();
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const bool says_why = x.expected_message.empty() || message.find(x.expected_message) != std::string::npos;
  const bool as_expected =
      outcome == x.expected_outcome && outcome != "unstable-undetected" && says_why;
  const double err = std::isfinite(cr.measured) && std::isfinite(cr.reference) && cr.reference != 0
                         ? std::abs(cr.measured - cr.reference) / std::abs(cr.reference)
                         : std::numeric_limits<double>::quiet_NaN();
  auto num = [](double a) { return std::isfinite(a) ? json(a) : json(nullptr); };
  json check = outcome == "refused" || outcome == "stopped"
                   ? json(nullptr)
                   : json{{"quantity", cr.quantity}, {"measured", num(cr.measured)},
                          {"reference", num(cr.reference)}, {"error", num(err)},
                          {"tolerance", x.tolerance}};
  json entry{{"case", spec.name},        {"edge", x.edge},       {"setting", setting},
             {"expected_outcome", x.expected_outcome},           {"outcome", outcome},
             {"expected_message", x.expected_message},
             {"message", message},       {"check", check},       {"wall_s", wall},
             {"reason", x.reason}};
  json rec{{"name", spec.name + "/outcome"},
           {"case", spec.name},
           {"scenario", "extremes"},
           {"quantity", "outcome"},
           {"unit", "-"},
           {"measured", num(cr.measured)},
           {"theory", num(cr.reference)},
           {"paper", nullptr},
           {"error", num(err)},
           // "outcome": the verdict is details.outcome == details.expected_outcome, the message
           // holding details.expected_message, and for stable-accurate the relative check
           {"error_kind", "outcome"},
           {"tolerance", x.tolerance},
           {"tolerance_reason", "outcome " + x.expected_outcome + " expected" +
                                    (x.expected_message.empty()
                                         ? std::string()
                                         : ", its message naming '" + x.expected_message + "'") +
                                    "; " + x.reason},
           {"pass", as_expected},
           {"expected", "pass"},
           {"expected_reason", ""},
           {"wall_s", wall},
           {"details", entry}};
  run_info["scene"] = spec.scene;
  run_info["commit"] = fluidbed::solver::commit();
  run_info["wall_s"] = wall;
  run_info["overrides"] = spec.sets;
  rec["run"] = run_info;
  json out{{"case", spec.name}, {"doc", spec.doc}, {"run", run_info}, {"extra", json::object()},
           {"extreme", entry}, {"records", json::array({rec})}};
  std::ofstream(fs::path(dir) / "case.json") << out.dump(2) << '\n';
  std::printf("[extreme] %s: %s (expected %s): %s\n", spec.name.c_str(), outcome.c_str(),
              x.expected_outcome.c_str(), message.c_str());
  return out;
}

}  // namespace fluidbed::verification::detail

namespace fluidbed::verification {

using json = nlohmann::json;

const char* failure_outcome(const std::exception& e) {
  if (dynamic_cast<const std::invalid_argument*>(&e)) return "refused";
  if (dynamic_cast<const Instability*>(&e)) return "stopped";
  return "error";  // a bug (JSON, range, I/O...): never an outcome a case may expect
}

json trade_table(const std::vector<CaseSpec>& specs, const std::map<std::string, json>& cases,
                 const std::map<std::string, json>& failures) {
  json table = json::array();
  auto find_record = [&](const std::string& name, const std::string& quantity) -> const json* {
    const auto it = cases.find(name);
    if (it == cases.end()) return nullptr;
    for (const auto& r : it->second.at("records"))
      if (r.at("quantity").get<std::string>() == quantity) return &r;
    return nullptr;
  };
  auto signed_rel = [](double a, double b) { return b != 0 ? (a - b) / std::abs(b) : NAN; };
  for (const auto& base : specs) {
    if (!base.trade || base.trade->knob != "base") continue;
    const std::string& group = base.trade->group;
    std::vector<std::string> knobs;
    for (const auto& s : specs)
      if (s.trade && s.trade->group == group && s.trade->knob != "base" &&
          std::find(knobs.begin(), knobs.end(), s.trade->knob) == knobs.end())
        knobs.push_back(s.trade->knob);
    for (const auto& [quantity, id] : base.trade->quantities) {
      for (const auto& knob : knobs) {
        std::vector<const CaseSpec*> members{&base};
        for (const auto& s : specs)
          if (s.trade && s.trade->group == group && s.trade->knob == knob) members.push_back(&s);
        const CaseSpec* ref = nullptr;
        for (const auto* mbr : members)
          if (std::find(mbr->trade->finest_for.begin(), mbr->trade->finest_for.end(), knob) !=
              mbr->trade->finest_for.end())
            ref = mbr;
        const json* ref_rec = ref ? find_record(ref->name, quantity) : nullptr;
        for (const auto* mbr : members) {
          const bool is_base = mbr == &base;
          json e{{"base", id}, {"group", group}, {"case", mbr->name}, {"knob", knob},
                 {"value", is_base ? std::string("base") : mbr->trade->value},
                 {"value_num", mbr->trade->value_num ? json(*mbr->trade->value_num) : json(nullptr)},
                 {"is_base", is_base}, {"is_finest", mbr == ref}, {"quantity", quantity},
                 {"reference_case", ref ? json(ref->name) : json(nullptr)}};
          const json* rec = find_record(mbr->name, quantity);
          if (!rec) {
            const auto f = failures.find(mbr->name);
            e["outcome"] = f != failures.end() ? f->second.at("outcome") : json("missing");
            e["message"] = f != failures.end() ? f->second.at("message") : json("no record");
            e["measured"] = nullptr;
            table.push_back(e);
            continue;
          }
          const double m = rec->at("measured").get<double>();
          const double th = rec->at("theory").get<double>();
          const auto& run = cases.at(mbr->name).at("run");
          e["outcome"] = "ran";
          e["unit"] = rec->at("unit");
          e["measured"] = m;
          e["theory"] = th;
          // A record scored on a band (rain-down speeds) has no PBM value to be off from.
          const bool band = rec->contains("details") && rec->at("details").contains("band");
          e["error_pbm"] = band ? json(nullptr) : json(signed_rel(m, th));
          e["reference_value"] = ref_rec ? ref_rec->at("measured") : json(nullptr);
          e["error_finest"] =
              ref_rec ? json(signed_rel(m, ref_rec->at("measured").get<double>())) : json(nullptr);
          e["wall_s"] = run.at("wall_s");
          e["particle_steps"] = run.value("particle_steps", 0.0);
          e["settings"] = {{"dt", run.at("dt")},
                           {"E", run.at("E")},
                           {"coupling_interval", run.at("coupling_interval")},
                           {"grid", run.at("grid")},
                           {"voidage_method", run.at("voidage_method")},
                           {"mode", run.value("mode", "planar")},
                           {"particles", run.at("particles")}};
          table.push_back(e);
        }
      }
      // error_estimate: the run's error against a run with every knob at its finest, under
      // the first-order model that the knobs' errors add: |e_K(run)| for the knob it turns
      // plus |e_j(base)| for every other knob j (the base run: the sum over all knobs).
      std::map<std::string, double> base_error;  // knob -> |error_finest| of the base run
      for (const auto& e : table)
        if (e.at("base") == id && e.at("is_base").get<bool>() && e.contains("error_finest") &&
            e.at("error_finest").is_number())
          base_error[e.at("knob").get<std::string>()] = std::abs(e.at("error_finest").get<double>());
      for (auto& e : table) {
        if (e.at("base") != id || !e.contains("error_finest") || !e.at("error_finest").is_number())
          continue;
        const bool is_base = e.at("is_base").get<bool>();
        const std::string knob = e.at("knob").get<std::string>();
        double est = is_base ? 0.0 : std::abs(e.at("error_finest").get<double>());
        bool complete = true;
        for (const auto& k : knobs) {
          if (!is_base && k == knob) continue;
          if (!base_error.count(k)) {
            complete = false;
            continue;
          }
          est += base_error.at(k);
        }
        e["error_estimate"] = complete ? json(est) : json(nullptr);
      }
    }
  }
  return table;
}

}  // namespace fluidbed::verification
