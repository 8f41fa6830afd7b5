// The verification suites. Each case below is one coupled run; the comment above it says what
// it checks, against which reference, with which tolerance and why (README.md repeats this).
#include "fluidbed/solver/version.hpp"
#include "fluidbed/theory/format.hpp"
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/verification/expectations.hpp"

#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/pbm.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "internal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>


namespace fluidbed::verification {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace detail {

std::string str(double x) { return theory::format_number(x); }
/// Numbers in files that a rescore or a resume reads again: exact, so they read back bitwise.
std::string exact(double x) { return theory::format_exact(x); }

std::vector<std::string> cat(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> v;
  for (const auto& p : parts) v.insert(v.end(), p.begin(), p.end());
  return v;
}

// The plain settling at the run's own contacts (packing.hpp). The water-glass scene packs its
// paper-scale bed by soft settling (1 % of the moduli); these reduced beds pack in seconds
// without it, and keep the procedure their records were measured with.
extern const std::vector<std::string> plain_settling{"packing.settle_stiffness=1", "packing.damping_time=0"};
// Quick water cases: E = 1e7 Pa and dt = 5e-6 s. With the paper's E = 1e8 Pa the settled
// glass bed is unstable above dt ~ 3e-6 s (multi-contact vibration; the solver refuses it).
// Contacts do not set the fluidized equilibrium (drag balances the buoyant weight), which is
// what every water record scores; the paper itself used "lower than realistic contact
// parameters" for this reason.
extern const std::vector<std::string> soft_water =
    cat({{"particles.E=1e7", "dem.E_wall=1e7", "dem.dt=5e-6"}, plain_settling});
// Short fall, slow start: packing time grows with the fall height.
extern const std::vector<std::string> short_fall =
    cat({{"packing.lattice_fill=0.5", "packing.random_speed=0.01"}, plain_settling});


json make_record(const CaseSpec& spec, const std::string& scenario, const std::string& quantity,
                 const std::string& unit, const Score& s, std::optional<double> paper,
                 const std::string& reason, double wall_s, json details) {
  return json{{"name", spec.name + "/" + quantity},
              {"case", spec.name},
              {"scenario", scenario},
              {"quantity", quantity},
              {"unit", unit},
              {"measured", s.measured},
              {"theory", s.theory},
              {"paper", paper ? json(*paper) : json(nullptr)},
              {"error", s.error},
              {"error_kind", s.relative ? "relative" : s.upper_bound ? "upper-bound" : "absolute"},
              {"tolerance", s.tolerance},
              {"tolerance_reason", reason},
              {"pass", s.pass},
              {"wall_s", wall_s},
              {"details", std::move(details)}};
}

// The inlet schedule each scenario's scene starts with (Scenario::inlet).
void inlet_step(const CaseSpec& spec, scene::Scene& s) {  // column: u1, then u2 from t_step
  if (spec.u2 > 0) {
    s.set("inlet.times=0," + str(spec.t_step));
    s.set("inlet.velocities=" + str(spec.u1) + "," + str(spec.u2));
  } else {
    s.set("inlet.times=0");
    s.set("inlet.velocities=" + str(spec.u1));
  }
}
void inlet_closed(const CaseSpec&, scene::Scene& s) {
  // A fluidization curve's levels are fractions of u_mf of the packed bed: the run sets them
  // after packing (DriveHooks::inlet_from_bed); the bed packs with the inlet closed.
  s.set("inlet.times=0");
  s.set("inlet.velocities=0");
}
void inlet_packing_plug(const CaseSpec& spec, scene::Scene& s) {
  // A rain-down packs the bed against the top grid at U_pack; the run itself drops the inlet
  // at t_drop to U_over_umf x u_mf of the measured plug (rain_down_hooks).
  s.set("inlet.times=0");
  s.set("inlet.velocities=" + str(spec.U_pack));
}
void inlet_fixed(const CaseSpec& spec, scene::Scene& s) {
  if (spec.U_pack > 0) {  // an extreme case: packs, then drops to U
    s.set("inlet.times=0," + str(spec.t_drop));
    s.set("inlet.velocities=" + str(spec.U_pack) + "," + str(spec.U));
  } else {
    s.set("inlet.times=0");
    s.set("inlet.velocities=" + str(spec.U));
  }
}

/// The inlet the registry gives the case's scenario (Scenario::inlet, defined below).
void scenario_inlet(const CaseSpec& spec, scene::Scene& s);

scene::Scene build_scene(const CaseSpec& spec, const std::string& closure) {
  scene::Scene s = scene::Scene::named(spec.scene);
  for (const auto& a : spec.sets) s.set(a);
  if (!closure.empty()) s.set("fluid.closure=" + closure);
  s.set("run.duration=" + str(spec.duration));
  scenario_inlet(spec, s);
  return s;
}


// The quick suite's three case geometries, shared with the trade study (studies.cpp).

// The glass column: 600 glass spheres in a periodic 1D water column 2 mm (10 d) wide, 3 cm
// high, 60 cells (2.5 d), with the kernel voidage. With exact sphere-cell volumes a partly
// filled surface cell holds its particles back (the surface locks to cell faces and rises in
// bursts of 0.16-0.43 mm/s where Eq. (7) gives 0.30), and the steady 1D bed forms close-packed
// rafts below the cell scale (README: the step from steady); the kernel spreads a particle over
// two cells and the rise is linear.
/// Cases that run the same past (CaseSpec::shares_past_with): `donor` leaves it, the others
/// start from it.
void share_past(CaseSpec& c, const std::string& donor) {
  if (c.name == donor) c.leaves_past = true;
  else c.shares_past_with = donor;
}

/// The rain-downs of one fit pack the same plug until the drop: the first (1.15 u_mf) leaves
/// its past, the others start from it.
void share_plug_packing(CaseSpec& c, const std::string& prefix) { share_past(c, prefix + "1.15"); }

CaseSpec glass_column_case() {
  CaseSpec c;
  c.kind = Kind::column;
  c.scene = "water-glass";
  c.sets = cat({soft_water, short_fall,
                {"particles.count=600", "box.width=2e-3", "box.height=0.03",
                 "fluid.nx=1", "fluid.ny=60", "box.periodic_x=true",
                 "fluid.voidage_method=kernel"}});
  c.doc = "1D water-glass column: Eq. (7) from packed and from steady, steady voidage";
  c.u1 = 1.2e-3;
  c.u2 = 1.5e-3;
  c.t_step = 5.0;
  c.duration = 10.0;
  c.steady_window = 1.0;
  c.steady_slope_fraction = 0.8;
  c.sample_interval = 0.02;
  return c;
}

CaseSpec alumina_2d_case(double U) {
  CaseSpec c;
  c.kind = Kind::regime;
  c.scene = "alumina-air";
  c.sets = cat({short_fall, {"particles.count=1200", "box.width=1.5e-3",
                             "box.height=0.01", "fluid.nx=10", "fluid.ny=40"}});
  c.doc = "2D alumina-air bed: regime vs the PBM's u_mb";
  c.U = U;
  c.duration = 0.25;
  c.snapshot_from = 0.1;
  c.snapshot_interval = 2e-3;
  c.sample_interval = 2e-3;
  return c;
}

// The rain-down as the paper ran it (spec README item 9): a planar monolayer of alumina with
// side walls, the paper's 5 mm (71 d) width and cells (25 x 20 cells of 0.2 x 0.3 mm), in a
// box 6 mm tall holding 2250 particles (a plug about 2.1 mm thick; the reduction from the
// 10000-particle, 3 cm bed of Table 2). 0.2 m/s (above u_t = 0.127 m/s) for 0.06 s packs the
// bed against the top grid (at rest from about 0.04 s); then the inlet drops to
// U_over_umf x u_mf(eps_plug). The run stops once the plug has gone. Narrower beds erode
// slower (README: the rain-down resolution study): 50 d gives an intercept 15 % low, 30 d 26 %.
CaseSpec rain_down_case(double U_over_umf) {
  CaseSpec c;
  c.kind = Kind::rain_down;
  c.scene = "alumina-air";
  c.sets = cat({short_fall, {"particles.count=2250", "box.width=5e-3",
                             "box.height=0.006", "fluid.nx=25", "fluid.ny=20"}});
  c.doc = "2D walled alumina plug against the top grid: rain-down (dynamic shock) speed";
  c.U_pack = 0.2;
  c.t_drop = 0.06;
  c.U_over_umf = U_over_umf;
  c.duration = 0.46;  // at most: a run stops once its plug has gone
  c.sample_interval = 1e-3;
  c.snapshot_interval = 1e-3;
  return c;
}

// The fluidization curve (Kind::fluidization_curve): the inlet rises in levels from 0.2 to
// 1.3 u_mf of the packed bed and falls back to 0.2 u_mf, each level held `hold` seconds and
// read over its last half. Levels, not a continuous ramp: a free packed bed lags a rising
// inlet by its consolidation time (the bed expands as the drag unloads its contacts and
// draws fluid in, Terzaghi's consolidation; README: the fluidization curve), so a ramp reads
// the packed line low by (consolidation time / time since the start); a held level settles
// to the fixed bed's pressure drop. The falling branch starts at the top level: from 1.3 u_mf
// the bed re-packs within a level. coupling.relaxation_fraction = 0.1: at the default 0.2 the
// drag held over a fluid step keeps the packed glass bed's contacts vibrating (v_rms 3e-5 m/s
// after 1.5 s) and reads its pressure drop 1.0 % low; at 0.12 tau_p it comes to rest.
CaseSpec fluidization_curve_case() {
  CaseSpec c;
  c.kind = Kind::fluidization_curve;
  c.curve_up = {0.2, 0.4, 0.6, 0.8, 1.15, 1.3};
  c.curve_down = {1.15, 0.6, 0.4, 0.2};
  c.packed_max = 0.8;
  c.fluidized_min = 1.1;
  c.window_fraction = 0.5;
  return c;
}

// Glass in water: the periodic 1D column of glass_column_case.
CaseSpec glass_curve_case() {
  CaseSpec c = fluidization_curve_case();
  const CaseSpec col = glass_column_case();
  c.name = "curve-glass";
  c.scene = col.scene;
  c.sets = cat({col.sets, {"coupling.relaxation_fraction=0.1"}});
  c.doc = "1D water-glass column: fluidization curve up and down, u_mf, plateau (PBM)";
  c.hold = 0.5;
  c.hold_down = 3.0;  // from 1.3 u_mf the surface falls 0.3 mm at 0.3 mm/s, then settles
  c.sample_interval = 0.02;
  c.duration = c.hold * double(c.curve_up.size()) + c.hold_down * double(c.curve_down.size());
  c.curve_reason =
      "3 % on the packed slope and u_mf: the packed voidage is defined only to the surface "
      "measure, about a quarter diameter over a bed 57 d high (+-0.0025 in eps), and "
      "d ln(dp)/d eps ~ -10 on the packed line; 1 % on the plateau: a fluidized 1D column "
      "carries its whole weight by drag, the bottom half cell included (FluidSolver::"
      "inlet_pressure)";
  return c;
}

// Alumina in air: the walled 2D bed of alumina_2d_case.
CaseSpec alumina_curve_case() {
  CaseSpec c = fluidization_curve_case();
  const CaseSpec bed = alumina_2d_case(0.0);
  c.name = "curve-alumina";
  c.scene = bed.scene;
  c.sets = cat({bed.sets, {"coupling.relaxation_fraction=0.1"}});
  c.doc = "2D walled alumina-air bed: fluidization curve up and down, u_mf, plateau (PBM)";
  c.hold = 0.06;
  c.hold_down = 0.1;
  c.sample_interval = 2e-3;
  c.duration = c.hold * double(c.curve_up.size()) + c.hold_down * double(c.curve_down.size());
  c.curve_reason =
      "3 % on the packed slope and u_mf: the packed voidage is defined only to the surface "
      "measure, about a quarter diameter over a bed 60 d high (+-0.0025 in eps), and "
      "d ln(dp)/d eps ~ -10 on the packed line; 1 % on the plateau: the fluidized bed "
      "carries its weight by drag; the side walls carry ~0.1 % (measured 0.05 %)";
  return c;
}

}  // namespace detail

namespace {

using namespace detail;


// ------------------------------------------------------------------------------ quick suite

std::vector<CaseSpec> quick_cases() {
  std::vector<CaseSpec> v;
  {
    // glass-column: the column of glass_column_case. Fluidized from packed at u1 = 1.2 mm/s
    // (Eq. 7 from the packed bed, u1 = u_mf(eps0 measured)), steady at 1.2 mm/s over [4, 5] s
    // (eps vs eps_eq), stepped to u2 = 1.5 mm/s at 5 s (Eq. 7 from steady, Fig. 2: u2 - u1 of
    // the inlet velocities), final voidage over [9, 10] s vs eps_eq(1.5 mm/s).
    CaseSpec c = glass_column_case();
    c.name = "glass-column";
    v.push_back(c);
  }
  // glass-step-1.5 and glass-step-0.9: Fig. 2's two steps from a steady bed at 1.2 mm/s, in a
  // walled 2D bed as the paper's: 1200 glass spheres, 3.6 mm (18 d) x 3 cm, 6 x 50 cells
  // (0.6 mm), kernel voidage; steady over [4, 5] s, the step at 5 s, 8.5 s. Eq. (7) with the
  // inlet velocities, fitted from the step to 60 % of the predicted change, 5 %.
  for (double u2 : {1.5e-3, 0.9e-3}) {
    CaseSpec c = glass_column_case();
    c.name = "glass-step-" + str(u2 * 1e3);
    share_past(c, "glass-step-1.5");  // one run to the step for both
    c.sets = cat({soft_water, short_fall,
                  {"particles.count=1200", "box.width=3.6e-3", "box.height=0.03",
                   "fluid.nx=6", "fluid.ny=50", "fluid.voidage_method=kernel"}});
    c.u2 = u2;
    c.duration = 8.5;
    c.steady_slope_fraction = 0.6;
    c.score_from_packed = false;  // the 1D glass-column scores the rise from packed
    c.doc = "2D walled water-glass bed: Eq. (7) for the step 1.2 -> " + str(u2 * 1e3) +
            " mm/s from steady (Fig. 2)";
    v.push_back(c);
  }
  {
    // glass-2d: 700 glass spheres in a 3.6 mm x 2.4 cm water bed with side walls, 6 x 40 cells
    // (cells 0.6 mm, ~8 particles each at eps0), at the paper's top velocity 4.0 mm/s. The PBM
    // is stable for glass in water (u_K/u_D <= 0.28): the bed must stay homogeneous (no rising
    // bubbles over 1 s of snapshots); its steady voidage is scored against eps_eq(4 mm/s).
    CaseSpec c;
    c.name = "glass-2d-4.0";
    c.kind = Kind::regime;
    c.scene = "water-glass";
    c.sets = cat({soft_water, short_fall,
                  {"particles.count=700", "box.width=3.6e-3", "box.height=0.024",
                   "fluid.nx=6", "fluid.ny=40"}});
    c.doc = "2D water-glass bed at 4.0 mm/s: homogeneous, steady voidage";
    c.U = 4.0e-3;
    c.duration = 7.0;  // the bed is still rising at 0.25 mm/s at 4 s
    c.snapshot_from = 6.0;
    c.snapshot_interval = 0.02;
    c.sample_interval = 0.02;
    v.push_back(c);
  }
  // alumina-2d: 1200 alumina particles in a 1.5 mm x 1 cm air bed, 10 x 40 cells, paper dt.
  // At 5.0 mm/s (below the Di Felice PBM u_mb = 8.06 mm/s) homogeneous; at 12 mm/s (above)
  // bubbling: bubbles = connected cells with eps > min(eps_mean + 0.15, 0.8) and above the
  // cells' noise floor (median + 2 sigma), >= 2 cells, tracked over snapshots every 2 ms,
  // rising >= 3 cells over >= 3 snapshots; >= 2 such tracks.
  for (double U : {5.0e-3, 12.0e-3}) {
    CaseSpec c = alumina_2d_case(U);
    c.name = U < 1e-2 ? "alumina-2d-5.0" : "alumina-2d-12.0";
    // The bubbling bed is watched 0.6 s: in 0.15 s windows after the fill this 10-cell bed
    // showed 1, 4, 2 and 4 rising tracks (the first: not bubbling by the criterion); earlier
    // windows that began during the fill read its start-up voids. Over 0.3 s seed 2 showed 1
    // (homogeneous by the criterion; seeds 1 and 3: 6 and more); over 0.6 s seeds 1-3 show 13,
    // 4 and 10 (quick-seeds.json).
    if (U > 1e-2) c.duration = c.snapshot_from + 0.6;
    v.push_back(c);
  }
  // rain-down (Fig. 5): the walled 2D plug of rain_down_case at the paper's width and cells,
  // dropped to 1.15, 1.3, 1.45 and 1.6 u_mf of its measured interior voidage (the paper:
  // 1.08 to 1.9 u_mf). Per velocity: the paper's speed within (0.25, 1.2) u_D; together
  // (aggregate_records): the intercept of the paper's speed against U - u_mf within 10 % of
  // Eq. (8), a negative slope and R^2 >= 0.95; the tracked speed's intercept on the band.
  for (double f : {1.15, 1.3, 1.45, 1.6}) {
    CaseSpec c = rain_down_case(f);
    c.name = "rain-down-" + str(f);
    share_plug_packing(c, "rain-down-");
    v.push_back(c);
  }
  // curve-glass and curve-alumina: the fluidization curve (fluidization_curve_case) of each
  // paper system, glass in the 1D water column of glass-column, alumina in the walled 2D air
  // bed of alumina-2d. Tolerances: README, the fluidization curve.
  for (CaseSpec c : {glass_curve_case(), alumina_curve_case()}) v.push_back(c);
  return v;
}

// ------------------------------------------------------------------------------ paper suite

/// The paper's rain-down (Table 2's bed as the plug): the packing flow [m/s], the inlet's drop
/// [s], and the longest run [s] (the quick plug's 0.4 s after its drop scaled by the plug's
/// thickness, 4.4x, after this drop).
constexpr double paper_rain_down_U_pack = 0.5;
constexpr double paper_rain_down_t_drop = 0.15;
constexpr double paper_rain_down_duration = 2.0;

// The paper suite's expected outcomes other than a pass, with their tested causes:
// verification/gold/expectations.json.
std::vector<CaseSpec> paper_cases() {
  std::vector<CaseSpec> v;
  // Water (Table 1, 15000 particles, 36 x 100 cells): the paper's bed and cells, with one
  // reduction, the quick suite's soft_water contacts (E = 1e7 Pa, dt = 5e-6 s; the paper's
  // E = 1e8 Pa needs dt <= ~3e-6 s on this bed, its 1e-5 s is refused). Why it is harmless, from
  // the trade study (water-step group, E = 1e7 against 1e8 Pa, fdabbc8): the steady voidage
  // moves by 0.07 % (tolerance 2 %), the voidage after the step by 0.04 % (2 %), the rate from
  // steady by 0.16 % (5 %). Windows timed to the bed (timed_to_bed): each steady window (5 s,
  // as before) starts 1.25 PBM fill times after its inlet change, so the durations follow the
  // bed: 14-16 s simulated per velocity, 30-31 s per step (they were 30 and 60 s).
  // Measured on this VM (b074327, one thread): these contacts pack the bed in 31 s (eps0 0.441,
  // the stability check's bed bound omega*dt 1.63 against the limit 1.94), then 43 ns per
  // particle-step coupled (fluid 26 %: the fluid step stays at 0.2 tau_p = 9.5e-5 s, now 19 DEM
  // steps), 130 s of wall per simulated s: about 30-35 min per velocity and 65 min per step,
  // 4.3 h of core time for the six (2.2 h on two cores). In the gold's end-to-end run (760ef2a,
  // two at a time) the steady cases took 1518-2139 s each (the gold README).
  for (double U : {0.9e-3, 1.2e-3, 1.5e-3, 4.0e-3}) {
    CaseSpec c;
    c.name = "paper-water-" + str(U * 1e3);
    c.kind = Kind::regime;
    c.scene = "water-glass";
    c.sets = cat({soft_water, short_fall});
    c.doc = "Table 1 bed at " + str(U * 1e3) + " mm/s: steady voidage (Fig. 1), homogeneous";
    c.U = U;
    c.snapshot_from = 0.0;  // timed: 1.25 fills after the start
    c.duration = 5.0;       // the window, after the fill
    c.snapshot_interval = 0.05;
    c.sample_interval = 0.05;
    v.push_back(c);
  }
  // Fig. 2: steady at 1.2 mm/s, then 0.9 and 1.5 mm/s; 5 s steady windows, timed as above.
  for (double u2 : {0.9e-3, 1.5e-3}) {
    CaseSpec c;
    c.name = "paper-water-step-1.2-" + str(u2 * 1e3);
    share_past(c, "paper-water-step-1.2-0.9");  // one run to the step for both
    c.kind = Kind::column;
    c.scene = "water-glass";
    // Kernel voidage, as the quick columns (exact volumes lock the surface to cell faces).
    c.sets = cat({soft_water, short_fall, {"fluid.voidage_method=kernel"}});
    c.steady_slope_fraction = 0.8;
    c.doc = "Fig. 2: step 1.2 -> " + str(u2 * 1e3) + " mm/s from steady";
    c.u1 = 1.2e-3;
    c.u2 = u2;
    c.steady_window = 5.0;
    c.t_step = c.steady_window;                 // timed: + 1.25 fills of the rise to 1.2 mm/s
    c.duration = c.t_step + c.steady_window;    // timed: + 1.25 fills of the step
    c.sample_interval = 0.05;
    v.push_back(c);
  }
  // Air (Table 2, 10000 particles, 25 x 100 cells, dt = 5e-7 s): Fig. 3 and the regime.
  for (double U : {4.5e-3, 5.0e-3, 5.5e-3, 6.0e-3, 6.5e-3, 7.0e-3, 9.0e-3, 12.0e-3}) {
    CaseSpec c;
    c.name = "paper-air-" + str(U * 1e3);
    c.kind = Kind::regime;
    c.scene = "alumina-air";
    c.sets = short_fall;
    c.doc = "Table 2 bed at " + str(U * 1e3) + " mm/s: steady voidage (Fig. 3), regime";
    c.U = U;
    c.duration = 2.0;
    c.snapshot_from = 1.0;
    c.snapshot_interval = 2e-3;
    c.sample_interval = 2e-3;
    v.push_back(c);
  }
  // Fig. 5: the rain-down as the paper ran it, Table 2's bed as the plug (the scene itself:
  // 10000 particles, 5 mm with side walls, 3 cm tall, 25 x 100 cells of 0.2 x 0.3 mm), at five
  // velocities, 1.15 to 1.75 u_mf of the measured plug, to the quick suite's four. The quick
  // suite's thin plug (2250 particles, 2.1 mm, in a 6 mm box) is not a harmless reduction: the
  // rain-down study's w71-thick2 (the plug doubled) moved the intercept by 17 % of u_D (the
  // record's tolerance is 10 %). The plug is packed against the grid by 0.5 m/s ("a very high
  // inlet velocity", spec README item 9; about 4 u_t) for 0.15 s: at the quick plug's 0.2 m/s
  // the bed rose as a slug but the particles it shed rose at about U - u_t = 0.07 m/s across
  // some 2 cm, and at 0.4 s the plug held 8245 of the 10000 (a pilot run, since stopped); at
  // 0.5 m/s it held 9573 at 0.05 s and 9900 at 0.12 s (another pilot). A run stops once its
  // plug has gone.
  for (double f : {1.15, 1.3, 1.45, 1.6, 1.75}) {
    CaseSpec c = rain_down_case(f);
    c.name = "paper-rain-down-" + str(f);
    share_plug_packing(c, "paper-rain-down-");
    c.doc = "Fig. 5: rain-down at " + str(f) + " u_mf, Table 2's bed as the plug";
    c.fit_group = "paper-rain-down";
    c.sets = short_fall;
    c.U_pack = paper_rain_down_U_pack;
    c.t_drop = paper_rain_down_t_drop;
    c.duration = paper_rain_down_duration;
    v.push_back(c);
  }
  // curve-glass-slow and curve-alumina-slow: the quick suite's fluidization curves with every
  // level held twice as long, scored the same way: the quick curves' ramp is slow enough when
  // these read the same within the tolerances (README: the fluidization curve).
  for (CaseSpec c : {glass_curve_case(), alumina_curve_case()}) {
    c.name += "-slow";
    c.hold *= 2;
    c.hold_down *= 2;
    c.sample_interval *= 2;
    c.duration *= 2;
    c.doc += ", levels held twice as long";
    v.push_back(c);
  }
  return v;
}

// ------------------------------------------------------------------------ rain-down study

// What the rain-down intercept depends on (README: the rain-down resolution study). Each group
// is one fit of four velocities, 1.15 to 1.6 u_mf of the measured plug: the bed width at the
// paper's cells (0.2 x 0.3 mm), then at the paper's width the cell height (1 to 4.3 d) and the
// voidage method. Every group is scored as the quick suite's fit is.
std::vector<CaseSpec> rain_down_study_cases() {
  struct Group {
    std::string name;
    double width;
    int count, nx, ny;
    std::vector<std::string> extra;
    double height = 0.006;  ///< box height [m]; the plug's thickness follows count / width
  };
  const std::vector<Group> groups{
      {"w10", 0.7e-3, 315, 3, 20, {}},          // 10 d
      {"w30", 2.1e-3, 945, 10, 20, {}},         // 30 d
      {"w50", 3.5e-3, 1575, 17, 20, {}},        // 50 d
      {"w71", 5e-3, 2250, 25, 20, {}},          // 71 d: the paper's width and cells
      {"w71-dy1d", 5e-3, 2250, 25, 86, {}},     // cells 0.2 x 0.07 mm (1 d tall)
      {"w71-dy2d", 5e-3, 2250, 25, 43, {}},     // cells 0.2 x 0.14 mm (2 d tall)
      {"w71-dy2.9d", 5e-3, 2250, 25, 30, {}},   // cells 0.2 x 0.2 mm (2.9 d tall)
      {"w71-kernel", 5e-3, 2250, 25, 20, {"fluid.voidage_method=kernel"}},
      // The cause of the width effect: wall friction holding a narrow plug (Janssen).
      {"w30-frictionless-walls", 2.1e-3, 945, 10, 20, {"dem.friction_pw=0"}},
      // The plug's thickness (the paper suite's reduction: 2.1 mm against the 10000-particle
      // bed of Table 2): twice the particles in a box twice as tall, the same cells.
      {"w71-thick2", 5e-3, 4500, 25, 40, {}, 0.012},
  };
  std::vector<CaseSpec> v;
  for (const auto& g : groups)
    for (double f : {1.15, 1.3, 1.45, 1.6}) {
      CaseSpec c = rain_down_case(f);
      c.name = "study-" + g.name + "-" + str(f);
      share_plug_packing(c, "study-" + g.name + "-");
      c.fit_group = "study-" + g.name;
      c.sets = cat({short_fall,
                    {"particles.count=" + std::to_string(g.count), "box.width=" + str(g.width),
                     "box.height=" + str(g.height), "fluid.nx=" + std::to_string(g.nx),
                     "fluid.ny=" + std::to_string(g.ny)},
                    g.extra});
      c.doc = "rain-down study " + g.name + " at " + str(f) + " u_mf";
      c.duration *= g.height / 0.006;  // a thicker plug takes as much longer to rain down
      v.push_back(c);
    }
  return v;
}

// ------------------------------------------------------------------------------ records


struct Row {
  double t, U_in, H, eps_bed, eps_std, dp;
  double H_top = 0;  ///< mean top (y + R) of the highest W/d particles: a second surface measure
};


using Clock = std::chrono::steady_clock;

/// A case's past for the cases that share it (CaseSpec::leaves_past): DIR/past/ holds
/// packed.ckpt, packed.json, checkpoint/, timeseries.csv, fields.csv and past.json.
constexpr const char* past_folder = "past";
constexpr const char* past_record = "past.json";

/// Where a case departs from the past it shares: a column's step, a rain-down's drop (the inlet
/// the run chooses from the plug).
double past_until(const CaseSpec& c) { return c.kind == Kind::rain_down ? c.t_drop : c.t_step; }

/// Drives one run: samples every `interval`, voidage fields from `fields_from`, checkpoints,
/// progress, and resume from dir/checkpoint.* (see README: what resumes).
/// Rain-down: the plug held against the top grid at one sample (plug_members, plug_state),
/// written to plug.csv (t, members, volume, phi_interior, thickness; SI).
struct PlugRow {
  double t = 0;
  int members = 0;
  double volume = 0, phi_interior = 0, thickness = 0;
};

struct Driven {
  std::vector<Row> rows;
  std::vector<VoidageField> fields;
  std::vector<PlugRow> plug;
  /// The inlet velocity the event (DriveHooks) chose at its time; NaN without one [m/s].
  double inlet_after_event = std::numeric_limits<double>::quiet_NaN();
  double eps0 = 0;
  int n_particles = 0;
  double wall_s = 0;
  json run_info;
  /// The case as run: its schedule timed to the bed (timed_to_bed), which the analysis reads.
  CaseSpec spec;
  /// A rescore of a folder without fields.csv (the paper campaign's gold keeps no fields): the
  /// records stored in its case.json, whose field-based verdicts are then carried over.
  std::optional<json> stored_records;
};

/// What a scenario adds to the generic drive: a one-time event that chooses the inlet velocity
/// from the run's state, a plug measure at every sample, and an early end.
struct DriveHooks {
  double event_time = -1;  ///< < 0: no event
  std::function<double(const CoupledRun&, const Driven&)> event;  ///< the inlet from then on [m/s]
  bool track_plug = false;  ///< measure the plug against the top grid at every sample
  std::function<bool(const Driven&)> done;  ///< true: the run has what it needs, it stops
  /// The inlet schedule from the packed bed's voidage eps_ref (the first sample's eps_bed),
  /// set before the first step (a fluidization curve's levels); empty: the scene's.
  /// The case is the one timed to the bed (timed_to_bed).
  std::function<coupling::InletSchedule(const CaseSpec&, double eps_ref)> inlet_from_bed;
};


void read_plug(const fs::path& path, double t_max, Driven& d) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    PlugRow r;
    if (std::sscanf(line.c_str(), "%lf,%d,%lf,%lf,%lf", &r.t, &r.members, &r.volume,
                    &r.phi_interior, &r.thickness) == 5 && r.t <= t_max + 1e-12)
      d.plug.push_back(r);
  }
}

void read_files(const fs::path& csv_path, const fs::path& fields_path, double t_max, Driven& d) {
  // timeseries.csv by column name (the solver's format, sample_columns(); older folders wrote
  // the first seven of its columns under the same names).
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream hs(line);
    std::string n;
    while (std::getline(hs, n, ',')) names.push_back(n);
  }
  auto index = [&](const char* n) {
    const auto it = std::find(names.begin(), names.end(), n);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  };
  const int it = index("t"), iu = index("U_in"), ih = index("bed_height"), ie = index("eps_bed"),
            is = index("eps_std"), ip = index("pressure_drop"), itop = index("top_particles_height");
  if (it < 0 || iu < 0 || ih < 0 || ie < 0 || is < 0 || ip < 0)
    throw std::runtime_error(csv_path.string() + ": not a fluidbed time series (header '" +
                             line + "')");
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    std::string cell;
    while (std::getline(ls, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() < names.size()) continue;
    Row r{v[it], v[iu], v[ih], v[ie], v[is], v[ip]};
    if (itop >= 0) r.H_top = v[itop];
    if (r.t <= t_max + 1e-12) d.rows.push_back(r);
  }
  std::ifstream fin(fields_path);
  while (std::getline(fin, line)) {
    std::istringstream ls(line);
    VoidageField f;
    char comma;
    ls >> f.t >> comma >> f.nx >> comma >> f.ny >> comma >> f.dx >> comma >> f.dy;
    double e;
    while (ls >> comma >> e) f.eps.push_back(e);
    if (f.t <= t_max + 1e-12) d.fields.push_back(std::move(f));
  }
}

/// A run's files in `folder` up to run time t (a resume's own, or a shared past's): the rows,
/// fields and plug rows into d, and the time series' lines as they were written (returned, to
/// be written again unchanged).
std::vector<std::string> read_up_to(const fs::path& folder, double t, Driven& d) {
  read_files(folder / "timeseries.csv", folder / "fields.csv", t, d);
  read_plug(folder / "plug.csv", t, d);
  std::vector<std::string> lines;
  std::ifstream in(folder / "timeseries.csv");
  std::string line;
  std::getline(in, line);  // the header
  for (std::size_t k = 0; k < d.rows.size() && std::getline(in, line); ++k) lines.push_back(line);
  return lines;
}

/// The schedule of a case as json (case.json "schedule", case_state.json), and back.
json schedule_json(const CaseSpec& c) {
  return json{{"t_step", c.t_step},
              {"duration", c.duration},
              {"snapshot_from", c.snapshot_from},
              {"hold_down", c.hold_down},
              {"t_drop", c.t_drop}};
}
CaseSpec with_schedule(CaseSpec c, const json& j) {
  c.t_step = j.at("t_step").get<double>();
  c.duration = j.at("duration").get<double>();
  c.snapshot_from = j.at("snapshot_from").get<double>();
  c.hold_down = j.at("hold_down").get<double>();
  // A case stored before the schedule held the drop time gets the spec's (the paper gold's
  // thin-plug rain-downs, which dropped at 0.06 s, had it added to their case.json: the gold
  // README).
  if (j.contains("t_drop")) c.t_drop = j.at("t_drop").get<double>();
  return c;
}

/// Whether the case's scenario times its windows to the bed (Scenario::timed; below).
bool timed_by_bed(Kind kind);

/// The case timed to the bed that was packed: eps0 (the packing's), the first sample's height
/// and voidage, the PBM of the scene's closure.
CaseSpec timed_case(const CaseSpec& spec, const scene::Scene& s, double eps0, double H0,
                    double eps_start) {
  if (!timed_by_bed(spec.kind) || spec.fill_margin <= 0) return spec;
  const theory::ParticleBed bed(scene::material(s.config()), s.config().fluid.closure, eps0);
  return timed_to_bed(spec, bed, H0, eps_start);
}

Driven drive(const CaseSpec& spec_in, const std::string& dir, const CaseOptions& o,
             double interval, bool keep_fields, const DriveHooks& hooks = {}) {
  Driven d;
  d.spec = spec_in;
  if (o.rescore) {
    json old;
    std::ifstream(fs::path(dir) / "case.json") >> old;
    d.run_info = old.at("run");
    d.eps0 = d.run_info.at("eps0").get<double>();
    d.n_particles = d.run_info.at("particles").get<int>();
    d.wall_s = d.run_info.at("wall_s").get<double>();
    read_files(fs::path(dir) / "timeseries.csv", fs::path(dir) / "fields.csv", 1e300, d);
    if (keep_fields && !fs::exists(fs::path(dir) / "fields.csv")) d.stored_records = old.at("records");
    read_plug(fs::path(dir) / "plug.csv", 1e300, d);
    if (old.contains("extra") && old.at("extra").contains("U"))
      d.inlet_after_event = old.at("extra").at("U").get<double>();
    // The schedule the run had (a folder from before timed schedules: the spec's own).
    if (old.contains("schedule")) d.spec = with_schedule(spec_in, old.at("schedule"));
    // ... and its description: a case stored before its spec changed says what it ran.
    if (old.contains("doc")) d.spec.doc = old.at("doc").get<std::string>();
    return d;
  }
  scene::Scene s = build_scene(spec_in, o.closure);
  // Resume: the run's own checkpoint (CoupledRun::save_checkpoint: DEM, fluid, clocks, inlet)
  // and the case's state beside it; the packed bed from packed.ckpt, so nothing is packed
  // again. The resumed run is bitwise the uninterrupted one.
  const fs::path case_state = fs::path(dir) / "case_state.json";
  const fs::path csv_path = fs::path(dir) / "timeseries.csv", fields_path = fs::path(dir) / "fields.csv";
  json ck;
  std::vector<std::string> kept_rows;  // resume: the time series up to the checkpoint
  const bool resume = o.checkpoint_every_s > 0 && fs::exists(case_state) &&
                      fs::exists(fs::path(dir) / "checkpoint" / "run.ckpt") &&
                      fs::exists(fs::path(dir) / "packed.ckpt");
  const auto t0 = Clock::now();
  // A past shared with another case (CaseSpec::shares_past_with): its packed bed, if it was
  // packed for this scene by this build (the rest is checked once the run is built).
  const fs::path past_dir = spec_in.shares_past_with.empty()
                                ? fs::path()
                                : fs::path(dir).parent_path() / spec_in.shares_past_with / past_folder;
  json past;
  if (!resume && !past_dir.empty() && fs::exists(past_dir / past_record)) {
    std::ifstream(past_dir / past_record) >> past;
    if (past.value("packed_bed_key", "") != packed_bed_key(s)) {
      if (o.verbose)
        std::printf("[verify] %s: the past left by %s was packed for another scene or build; "
                    "running from the start\n", spec_in.name.c_str(), spec_in.shares_past_with.c_str());
      past = json();
    }
  }
  PackCacheEntry cache;  // the packed bed from the suite's cache, or stored there once packed
  if (!resume && past.is_null() && !o.pack_cache.empty()) cache = pack_cache_entry(o.pack_cache, s);
  const std::string packed_from = resume ? dir : !past.is_null() ? past_dir.string() : cache.from;
  CoupledRun run(s, o.verbose && !o.rescore, packed_from);
  if (!cache.store.empty()) run.store_packed_bed(cache.store);
  const fs::path past_tmp = fs::path(dir) / (std::string(past_folder) + ".tmp");
  if (spec_in.leaves_past && !resume) {
    fs::remove_all(past_tmp);
    fs::create_directories(past_tmp);
    run.save_packed_bed(past_tmp.string());
  }
  json shared_past;  // the run info's note of the past it started from
  const double W = s.config().box.width, D = s.config().box.depth;
  const double box_top = s.config().box.height, d_p = s.config().material.d;
  const bool periodic = s.config().box.periodic_x;
  double eps_ref = std::numeric_limits<double>::quiet_NaN();
  if (resume) {
    std::ifstream(case_state) >> ck;
    run.load_checkpoint(dir);
    d.eps0 = ck.at("eps0").get<double>();
    if (ck.contains("eps_ref")) eps_ref = ck.at("eps_ref").get<double>();
    if (ck.contains("schedule")) d.spec = with_schedule(spec_in, ck.at("schedule"));
    // Earlier rows and fields from the files, up to the checkpoint time.
    kept_rows = read_up_to(dir, run.time(), d);
    if (ck.contains("inlet_after_event")) d.inlet_after_event = ck.at("inlet_after_event").get<double>();
  } else {
    d.eps0 = run.packing().eps0;
    if (o.checkpoint_every_s > 0) run.save_packed_bed(dir);
    // The schedule timed to this bed (a resume has it from case_state.json); a later step of
    // the inlet moves with it.
    const Sample packed = run.sample();
    d.spec = timed_case(spec_in, s, d.eps0, packed.bed_height, packed.eps_bed);
    if (hooks.inlet_from_bed) {  // the levels from the packed bed (a resume has them already)
      eps_ref = packed.eps_bed;
      run.set_inlet(hooks.inlet_from_bed(d.spec, eps_ref));
    } else if (d.spec.t_step != spec_in.t_step) {
      scene::Scene timed = s;
      scenario_inlet(d.spec, timed);
      run.set_inlet(coupling::InletSchedule(
          timed.config().inlet.times, timed.config().inlet.velocities,
          coupling::InletSchedule::parse_profile(timed.config().inlet.profile)));
    }
  }
  const CaseSpec& spec = d.spec;
  const double fields_from = keep_fields ? spec.snapshot_from : 1e300;
  if (!past.is_null()) {
    // The past holds: the same step time, sampling and fields, and the same run up to there
    // (load_shared_past refuses what differs before it loads anything).
    std::string differs;
    if (past.at("until").get<double>() != past_until(spec))
      differs = "the step or drop at " + str(past_until(spec)) + " s here, " +
                str(past.at("until").get<double>()) + " s there";
    else if (past.at("sample_interval").get<double>() != interval) differs = "the sampling interval";
    else if (past.at("fields_from").get<double>() != fields_from) differs = "the voidage fields kept";
    else if (past.at("voidage_method").get<std::string>() != s.config().fluid.voidage_method)
      differs = "the voidage method";
    if (differs.empty()) {
      try {
        run.load_shared_past(past_dir.string());
      } catch (const std::invalid_argument& e) {
        differs = e.what();
      }
    }
    if (!differs.empty()) {
      if (o.verbose)
        std::printf("[verify] %s: not starting from the past of %s (%s); running from the start\n",
                    spec.name.c_str(), spec.shares_past_with.c_str(), differs.c_str());
    } else {
      kept_rows = read_up_to(past_dir, run.time(), d);
      shared_past = {{"case", spec.shares_past_with}, {"t", run.time()},
                     {"dem_steps", run.summary().dem_steps}};
      if (o.verbose)
        std::printf("[verify] %s: starts from the past of %s at t = %.4f s (the run up to the "
                    "step or drop is that case's)\n", spec.name.c_str(), spec.shares_past_with.c_str(), run.time());
    }
  }
  d.n_particles = static_cast<int>(run.dem().size());
  // Rewrite the files with what is kept, then append.
  std::ofstream csv(csv_path), fcsv(fields_path);
  csv.precision(10);
  fcsv.precision(8);
  write_timeseries_header(csv);
  for (const auto& line : kept_rows) csv << line << '\n';
  auto write_field = [](std::ostream& os, const VoidageField& f) {
    os << exact(f.t) << ',' << f.nx << ',' << f.ny << ',' << exact(f.dx) << ',' << exact(f.dy);
    for (double e : f.eps) os << ',' << exact(e);
    os << '\n';
  };
  for (const auto& f : d.fields) write_field(fcsv, f);
  std::ofstream pcsv;
  auto write_plug = [&](const PlugRow& r) {
    pcsv << exact(r.t) << ',' << r.members << ',' << exact(r.volume) << ','
         << exact(r.phi_interior) << ',' << exact(r.thickness) << '\n';
  };
  if (hooks.track_plug) {
    pcsv.open(fs::path(dir) / "plug.csv");
    pcsv.precision(10);
    pcsv << "t,members,volume,phi_interior,thickness\n";
    for (const auto& r : d.plug) write_plug(r);
  }
  bool event_done = !std::isnan(d.inlet_after_event);
  const int nx = s.config().fluid.nx, ny = s.config().fluid.ny;
  const double dx = s.config().box.width / nx, dy = s.config().box.height / ny;
  auto record = [&] {
    const Sample smp = run.sample();
    const double t = run.time();
    Row r{t, smp.U_in, smp.bed_height, smp.eps_bed, smp.eps_std, smp.pressure_drop};
    r.H_top = smp.top_particles_height;
    const auto& p = run.dem().particles();
    d.rows.push_back(r);
    write_timeseries_row(csv, smp);
    if (t >= fields_from - 1e-12) {
      d.fields.push_back({nx, ny, dx, dy, t, run.voidage()});
      write_field(fcsv, d.fields.back());
    }
    if (hooks.track_plug) {
      const auto members = plug_members(p.x, p.y, p.radius, W, periodic, box_top);
      const auto st = plug_state(p.y, p.radius, members, W, D, box_top, d_p);
      d.plug.push_back({t, st.members, st.volume, st.phi_interior, st.thickness});
      write_plug(d.plug.back());
    }
    if (hooks.event && !event_done && t >= hooks.event_time - 1e-12) {
      if (hooks.track_plug) {  // the plug as it stands at the drop: its voidage field, once
        std::ofstream pf(fs::path(dir) / "plug_field.csv");
        pf.precision(8);
        write_field(pf, VoidageField{nx, ny, dx, dy, t, run.voidage()});
      }
      d.inlet_after_event = hooks.event(run, d);
      run.set_inlet(coupling::InletSchedule({0.0}, {d.inlet_after_event},
                                            coupling::InletSchedule::Profile::step));
      event_done = true;
    }
  };
  if (!resume && shared_past.is_null()) record();
  // The past this run leaves (CaseSpec::leaves_past): its state at the last sample before the
  // step, once, with the packed bed and the files up to there; renamed into place when whole.
  const double until = past_until(spec);
  bool past_left = !spec.leaves_past || until <= 0 || fs::exists(fs::path(dir) / past_folder);
  auto leave_past = [&] {
    csv.flush();
    fcsv.flush();
    if (!fs::exists(past_tmp / "packed.ckpt")) {  // resumed: the bed from this case's folder
      fs::create_directories(past_tmp);
      for (const char* f : {"packed.ckpt", "packed.json"})
        fs::copy_file(fs::path(dir) / f, past_tmp / f, fs::copy_options::overwrite_existing);
    }
    run.save_checkpoint(past_tmp.string());
    fs::copy_file(csv_path, past_tmp / "timeseries.csv", fs::copy_options::overwrite_existing);
    fs::copy_file(fields_path, past_tmp / "fields.csv", fs::copy_options::overwrite_existing);
    if (pcsv.is_open()) {
      pcsv.flush();
      fs::copy_file(fs::path(dir) / "plug.csv", past_tmp / "plug.csv", fs::copy_options::overwrite_existing);
    }
    std::ofstream(past_tmp / past_record)
        << json{{"case", spec.name}, {"t", run.time()}, {"until", until},
                {"sample_interval", interval}, {"fields_from", fields_from},
                {"voidage_method", s.config().fluid.voidage_method},
                {"packed_bed_key", packed_bed_key(s)}, {"commit", fluidbed::solver::commit()}}
               .dump(2);
    fs::remove_all(fs::path(dir) / past_folder);
    fs::rename(past_tmp, fs::path(dir) / past_folder);
    past_left = true;
  };
  const auto t_run = Clock::now();
  auto last_ck = Clock::now(), last_progress = Clock::now();
  const double t_start = run.time();
  const int n_steps = static_cast<int>(std::llround(spec.duration / interval));
  int k = static_cast<int>(std::llround((run.time()) / interval));
  for (++k; k <= n_steps; ++k) {
    run.advance_to(k * interval);
    record();
    if (!past_left && (k + 1) * interval >= until - 1e-12 && run.time() < until - 1e-12)
      leave_past();
    if (hooks.done && hooks.done(d)) break;
    const auto now = Clock::now();
    const double t = run.time();
    if (o.verbose && std::chrono::duration<double>(now - last_progress).count() > 30) {
      const double wall = std::chrono::duration<double>(now - t_run).count();
      const double speed = (t - t_start) / std::max(wall, 1e-9);
      std::printf("[progress] %s: t = %.4f / %.4f s, %.3g s simulated per wall s, %.0f s left\n",
                  spec.name.c_str(), t, spec.duration, speed, (spec.duration - t) / std::max(speed, 1e-30));
      std::fflush(stdout);
      last_progress = now;
    }
    const bool interrupt = o.stop_at >= 0 && t >= o.stop_at - 1e-12;
    if (interrupt || (o.checkpoint_every_s > 0 &&
                      std::chrono::duration<double>(now - last_ck).count() > o.checkpoint_every_s)) {
      csv.flush();
      fcsv.flush();
      if (pcsv.is_open()) pcsv.flush();
      run.save_checkpoint(dir);
      json ckj{{"t", t}, {"eps0", d.eps0}, {"schedule", schedule_json(spec)}};
      if (event_done) ckj["inlet_after_event"] = d.inlet_after_event;
      if (std::isfinite(eps_ref)) ckj["eps_ref"] = eps_ref;
      std::ofstream(case_state) << ckj.dump(2);
      last_ck = now;
    }
    if (interrupt)
      throw CaseInterrupted(spec.name + ": stopped at t = " + str(t) +
                            " s after its checkpoint (CaseOptions::stop_at)");
  }
  d.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const auto& sum = run.summary();
  d.run_info = json{{"scene", sum.scene},
                    {"commit", fluidbed::solver::commit()},
                    {"dt", sum.dt_dem},
                    {"dt_cfd", sum.dt_cfd},
                    {"coupling_interval", sum.coupling_interval},
                    {"voidage_method", s.config().fluid.voidage_method},
                    {"mode", s.config().particles.mode},
                    {"closure", s.config().fluid.closure},
                    {"particles", d.n_particles},
                    {"grid", {nx, ny}},
                    {"box", {s.config().box.width, s.config().box.height, s.config().box.depth}},
                    {"periodic_x", s.config().box.periodic_x},
                    {"E", s.config().particles.E},
                    {"eps0", d.eps0},
                    {"packing_converged", run.packing().converged},
                    {"packed_bed_from_cache", !cache.from.empty()},
                    {"simulated_s", run.time()},
                    {"coupling_interval_min", sum.coupling_interval_min},
                    {"coupling_interval_max", sum.coupling_interval_max},
                    {"wall_s", d.wall_s},
                    {"resumed_from", resume ? json(ck.at("t")) : json(nullptr)},
                    {"max_mass_balance", sum.max_mass_balance},
                    {"max_momentum_balance", sum.max_momentum_balance},
                    // DEM steps taken after packing (a resumed run's included) x particles
                    {"particle_steps", double(sum.dem_steps) * d.n_particles},
                    {"min_relaxation_time", std::isfinite(sum.min_relaxation_time)
                                                ? json(sum.min_relaxation_time) : json(nullptr)},
                    {"overrides", spec.sets}};
  if (!spec.case_sets.empty()) d.run_info["case_overrides"] = spec.case_sets;
  if (resume) d.run_info["note"] = "resumed from the run's checkpoint (bitwise the uninterrupted run)";
  if (!shared_past.is_null()) d.run_info["shared_past"] = shared_past;
  return d;
}

template <class F>
std::vector<double> column(const std::vector<Row>& rows, F f) {
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(f(r));
  return v;
}

// ------------------------------------------------------------------------------ analyses

const char* slope_reason =
    "5 % on the Eq. (7) slope: in a periodic 1D column the rise is one-dimensional, as Eq. (7) "
    "assumes; the window (step to 40 % of the predicted change) keeps to the linear part; "
    "the 5 % covers the noise of the surface measure (~1/10 of a cell) over that window";
const char* steady_slope_reason =
    "5 % on the Eq. (7) slope u2 - u1 after a step from a steady bed: the bed above the "
    "kinematic front from the distributor moves at u2 - u1 until the front reaches the surface, "
    "so the rise is linear; the window runs from the step to the fraction of the predicted "
    "change given in details (the slow first 0.5 s of the surface weighs less in a longer "
    "window; README: the step from steady); 5 % covers the measure's noise and the surface "
    "layer's lag";
const char* voidage_reason =
    "2 % relative on the steady voidage: the PBM equilibrium is exact for a uniform suspension; "
    "the column's finite-cell voidage and wall-free periodic box leave ~1 % deviations";
const char* water_contacts =
    "; water cases run at E = 1e7 Pa, dt = 5e-6 s (the paper's E = 1e8 Pa is unstable above "
    "dt ~ 3e-6 s); contacts do not set the fluidized equilibrium, which is what is scored";

json analyse_column(const CaseSpec& spec, const Driven& d, const theory::ParticleBed& bed,
                    const std::string& extra_reason) {
  json recs = json::array();
  const auto t = column(d.rows, [](const Row& r) { return r.t; });
  const auto H = column(d.rows, [](const Row& r) { return r.H; });
  const auto eb = column(d.rows, [](const Row& r) { return r.eps_bed; });
  const auto es = column(d.rows, [](const Row& r) { return r.eps_std; });
  const auto Ht = column(d.rows, [](const Row& r) { return r.H_top; });
  SlopeWindowOptions wo;
  wo.fraction = spec.slope_fraction;
  const double w = d.wall_s;
  // The same window fitted on the top particles' height: a second, grid-free surface measure.
  auto top_slope = [&](const SurfaceSlope& sl) {
    std::vector<double> tt, hh;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= sl.t_begin && t[i] <= sl.t_end) {
        tt.push_back(t[i]);
        hh.push_back(Ht[i]);
      }
    return tt.size() >= 2 ? fit_line(tt, hh).slope : 0.0;
  };
  // 1. From packed: u1 = U_eq(eps0 measured) = u_mf(eps0).
  if (spec.score_from_packed) {
    const double eps_start = eb.front();
    const double eps2 = bed.eps_eq(spec.u1);
    const double dH = height_change(H.front(), eps_start, eps2);
    const auto sl = surface_slope(t, H, 0.0, dH, wo);
    const double theory = theory::ParticleBed::surface_speed(bed.u_mf(), spec.u1);
    recs.push_back(make_record(
        spec, "step-change", "surface-speed-from-packed", "m/s",
        score_relative(sl.fit.slope, theory, spec.slope_tolerance), std::nullopt,
        std::string(slope_reason) + extra_reason, w,
        {{"u1", bed.u_mf()}, {"u2", spec.u1}, {"eps0", d.eps0}, {"eps_eq_u2", eps2},
         {"window", {sl.t_begin, sl.t_end}}, {"points", sl.fit.n}, {"r2", sl.fit.r2},
         {"slope_stderr", sl.fit.slope_stderr}, {"predicted_dH", dH}, {"reached", sl.reached},
         {"slope_top_particles", top_slope(sl)}}));
  }
  if (spec.u2 <= 0) return recs;
  // 2. Steady at u1 over [t_step - window, t_step].
  const auto st = steady_stats(t, eb, es, H, spec.t_step - spec.steady_window, spec.t_step);
  if (spec.score_from_packed) {
    const double th = bed.eps_eq(spec.u1);
    recs.push_back(make_record(
        spec, "steady-expansion", "steady-voidage-u1", "-",
        score_relative(st.eps_mean, th, spec.voidage_tolerance), std::nullopt,
        std::string(voidage_reason) + extra_reason, w,
        {{"U", spec.u1}, {"window", {spec.t_step - spec.steady_window, spec.t_step}},
         {"eps_time_std", st.eps_time_std}, {"eps_space_std", st.eps_space_std},
         {"H_drift", st.H_drift}, {"samples", st.n}}));
  }
  // 3. Step u1 -> u2 from the steady state (Fig. 2): Eq. (7) with the inlet velocities. The
  // state below the step is the equilibrium (u1, eps1); u1 is the inlet velocity, not
  // U_eq(measured eps1): d ln U_eq / d eps ~ 9, so a 1 % bias of the measured voidage would
  // move the prediction u2 - u1 by 40 %. The measured eps1 is scored above.
  {
    const double u1m = bed.U_eq(st.eps_mean);
    const double eps2 = bed.eps_eq(spec.u2);
    double H0 = 0;
    int n = 0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= spec.t_step - spec.steady_window && t[i] <= spec.t_step) {
        H0 += H[i];
        ++n;
      }
    H0 /= std::max(n, 1);
    const double dH = height_change(H0, st.eps_mean, eps2);
    SlopeWindowOptions ws = wo;
    ws.fraction = spec.steady_slope_fraction;
    const auto sl = surface_slope(t, H, spec.t_step, dH, ws);
    const double theory = theory::ParticleBed::surface_speed(spec.u1, spec.u2);
    recs.push_back(make_record(
        spec, "step-change", "surface-speed-from-steady", "m/s",
        score_relative(sl.fit.slope, theory, spec.slope_tolerance), std::nullopt,
        std::string(steady_slope_reason) + extra_reason, w,
        {{"u1_inlet", spec.u1}, {"u1_from_measured_eps", u1m}, {"eps1", st.eps_mean},
         {"fraction", spec.steady_slope_fraction},
         {"u2", spec.u2}, {"eps_eq_u2", eps2}, {"window", {sl.t_begin, sl.t_end}},
         {"points", sl.fit.n}, {"r2", sl.fit.r2}, {"slope_stderr", sl.fit.slope_stderr},
         {"predicted_dH", dH}, {"reached", sl.reached}, {"slope_top_particles", top_slope(sl)}}));
  }
  // 4. Final voidage at u2 over the last window.
  {
    const auto fs2 = steady_stats(t, eb, es, H, spec.duration - spec.steady_window, spec.duration + 1e-9);
    const double th = bed.eps_eq(spec.u2);
    recs.push_back(make_record(
        spec, "step-change", "final-voidage-u2", "-",
        score_relative(fs2.eps_mean, th, spec.voidage_tolerance), std::nullopt,
        std::string(voidage_reason) + extra_reason, w,
        {{"U", spec.u2}, {"window", {spec.duration - spec.steady_window, spec.duration}},
         {"eps_time_std", fs2.eps_time_std}, {"eps_space_std", fs2.eps_space_std},
         {"H_drift", fs2.H_drift}}));
  }
  return recs;
}

json analyse_regime(const CaseSpec& spec, const Driven& d, const theory::ParticleBed& bed,
                    const std::string& extra_reason) {
  json recs = json::array();
  const auto t = column(d.rows, [](const Row& r) { return r.t; });
  const auto H = column(d.rows, [](const Row& r) { return r.H; });
  const auto eb = column(d.rows, [](const Row& r) { return r.eps_bed; });
  const auto es = column(d.rows, [](const Row& r) { return r.eps_std; });
  const double w = d.wall_s;
  const auto mb = bed.minimum_bubbling();
  const bool pbm_bubbling = mb.u_mb && spec.U > *mb.u_mb;
  const auto rg = classify_regime(d.fields);
  // Rescored without its fields (fields.csv not stored): the detector's stored verdict, scored
  // against the PBM's regime as computed now. Without a stored record either, nothing to score.
  std::optional<json> stored_regime;
  if (d.stored_records) {
    for (const auto& r : *d.stored_records)
      if (r.value("quantity", "") == "regime-bubbling") stored_regime = r;
    if (!stored_regime)
      throw std::runtime_error(spec.name + ": fields.csv is not in the case folder and its "
                               "case.json holds no regime record: the regime cannot be rescored");
  }
  json details{{"U", spec.U},
               {"rising_tracks", rg.rising_tracks},
               {"bubble_detections", rg.bubble_detections},
               {"snapshots", rg.snapshots},
               {"snapshots_with_bubbles", rg.snapshots_with_bubbles},
               {"eps_mean_cells", rg.eps_mean},
               {"eps_std_cells", rg.eps_std},
               {"mean_rise_speed", rg.mean_rise_speed},
               {"chance_tracks", rg.chance_tracks},
               {"eps_mb", mb.eps_mb ? json(*mb.eps_mb) : json(nullptr)},
               {"u_mb", mb.u_mb ? json(*mb.u_mb) : json(nullptr)},
               {"max_uK_over_uD", mb.max_uK_over_uD},
               {"criterion", "bubbling if the tracks of >= 2-cell regions with eps > "
                             "min(eps_mean + 0.15, 0.8) and > median + 2 sigma (1.4826 MAD) "
                             "of the bed cells inside the bed that rise >= 3 cells over >= 3 "
                             "snapshots (moving <= 1 cell + 0.15 m/s x the snapshot interval, "
                             "at most 4 cells, between snapshots) outnumber by >= 2 those found in reversed "
                             "time (chance_tracks: voids that sink); measured/theory "
                             "1 = bubbling, 0 = homogeneous"}};
  double bubbling = rg.bubbling ? 1.0 : 0.0;
  if (stored_regime) {
    bubbling = stored_regime->at("measured").get<double>();
    json kept = stored_regime->at("details");
    for (const char* k : {"eps_mb", "u_mb", "max_uK_over_uD"}) kept[k] = details[k];
    kept["rescored_from"] = "case.json: fields.csv not stored; the bubble detector's verdict as "
                            "the run scored it, against the PBM's regime as computed now";
    details = kept;
  }
  recs.push_back(make_record(
      spec, "regime", "regime-bubbling", "-",
      score_absolute(bubbling, pbm_bubbling ? 1.0 : 0.0, 0.0), std::nullopt,
      "exact: the regime must match the PBM's (homogeneous below u_mb, bubbling above; glass "
      "in water is stable at every voidage)" + extra_reason,
      w, details));
  // Steady voidage over the snapshot window (Fig. 1 / Fig. 3); the PBM eps_eq assumes a uniform
  // bed, so it is only scored where the PBM predicts homogeneous fluidization. Above u_mb the
  // PBM predicts the regime (scored above) and the transition velocity (the u_mb bracket of the
  // case group, aggregate_records), not a voidage: the record is then kept, expected "info".
  const auto st = steady_stats(t, eb, es, H, spec.snapshot_from, spec.duration + 1e-9);
  const double th = bed.eps_eq(spec.U);
  std::optional<double> paper;
  if (spec.scene == "alumina-air" && std::abs(spec.U - 9.0e-3) < 1e-9) paper = 0.536;
  auto sc = score_relative(st.eps_mean, th, pbm_bubbling ? 0.05 : 0.02);
  json steady = make_record(
      spec, "steady-expansion", "steady-voidage", "-", sc, paper,
      std::string(pbm_bubbling ? "not scored (expected info): above u_mb the PBM's uniform bed "
                                 "is unstable, so its eps_eq is no prediction of a bubbling "
                                 "bed's mean voidage; shown against it at 5 % for reference"
                               : voidage_reason) + extra_reason,
      w,
      {{"U", spec.U}, {"window", {spec.snapshot_from, spec.duration}},
       {"eps_time_std", st.eps_time_std}, {"eps_space_std", st.eps_space_std},
       {"H_drift", st.H_drift}, {"samples", st.n}});
  if (pbm_bubbling) {
    steady["expected"] = "info";
    steady["expected_reason"] = "measured and shown, not scored (tolerance_reason says why)";
  }
  recs.push_back(steady);
  return recs;
}

json analyse_curve(const CaseSpec& spec, const Driven& d, const std::string& closure,
                   const theory::Material& m, const scene::Scene& s,
                   const std::string& extra_reason) {
  json recs = json::array();
  if (d.rows.empty()) throw std::runtime_error(spec.name + ": no samples");
  const auto t = column(d.rows, [](const Row& r) { return r.t; });
  const auto U = column(d.rows, [](const Row& r) { return r.U_in; });
  const auto dp = column(d.rows, [](const Row& r) { return r.dp; });
  const auto eb = column(d.rows, [](const Row& r) { return r.eps_bed; });
  const auto levels = curve_levels(t, U, dp, eb, spec.window_fraction);
  // The bed's buoyant weight per area: what the fluidized bed's pressure drop carries.
  const double area = s.config().box.width * s.config().box.depth;
  const double W = d.n_particles * m.buoyant_weight() / area;
  // The packed bed's voidage: the packing's eps0 (the column-top surface, as every other
  // record's u_mf(eps0)); the re-packed bed's: eps0 plus the change of the bed-height voidage
  // (eps_bed) from the first sample to the mean over the falling packed levels (each measure
  // places the surface its own way; a change between two packed states cancels the offset).
  const theory::ParticleBed bed_up(m, closure, d.eps0);
  const double umf_up = bed_up.u_mf();
  // The levels are fractions of u_mf at the voidage the schedule was built on (curve_hooks:
  // the first sample's eps_bed), and are classified packed or fluidized by those fractions.
  // u_mf(eps0) differs from it by the two surface measures' offset (4.5 % on a seed of the
  // glass curve), which is the whole margin between the 1.15 level and fluidized_min = 1.1.
  const double umf_design = theory::ParticleBed(m, closure, d.rows.front().eps_bed).u_mf();
  double eps_fall = 0;
  int n_fall = 0;
  for (const auto& L : levels)
    if (!L.up && L.U > 0 && L.U <= spec.packed_max * umf_design * (1 + 1e-9)) {
      eps_fall += L.eps_bed;
      ++n_fall;
    }
  const double eps_up = d.eps0;
  const double eps_down = n_fall ? d.eps0 + (eps_fall / n_fall - d.rows.front().eps_bed) : eps_up;
  const theory::ParticleBed bed_down(m, closure, eps_down);
  const double umf_down = bed_down.u_mf();
  // Levels are packed or fluidized by their design fraction on both branches.
  auto reading = [&](const theory::ParticleBed& bed, bool up) {
    return read_curve(levels, up, W, spec.packed_max * umf_design * (1 + 1e-9),
                      spec.fluidized_min * umf_design * (1 - 1e-9),
                      [&](double u) { return bed.packed_drop_over_weight(u); },
                      [&](double r) { return bed.packed_velocity_at(r); });
  };
  const auto rise = reading(bed_up, true), fall = reading(bed_down, false);
  json lv = json::array();
  double max_drift = 0;
  for (const auto& L : levels) {
    lv.push_back({{"U", L.U}, {"dp", L.dp}, {"eps_bed", L.eps_bed}, {"drift", L.drift},
                  {"up", L.up}, {"t", {L.t_begin, L.t_end}}, {"samples", L.samples}});
    max_drift = std::max(max_drift, std::abs(L.drift));
  }
  // The closure's line for the figure: the fixed bed at eps_up to u_mf, then the plateau.
  json line = json::array();
  const double U_top = levels.empty() ? 0.0 : std::max_element(levels.begin(), levels.end(),
      [](const CurveLevel& a, const CurveLevel& b) { return a.U < b.U; })->U;
  for (int k = 0; k <= 40; ++k) {
    const double u = U_top * k / 40.0;
    line.push_back({u, W * std::min(1.0, bed_up.packed_drop_over_weight(u))});
  }
  const json common{{"W", W}, {"eps_up", eps_up}, {"eps_down", eps_down}, {"eps0_packing", d.eps0},
                    {"u_mf_pbm_up", umf_up}, {"u_mf_pbm_down", umf_down},
                    {"u_mf_up", rise.u_mf}, {"u_mf_down", fall.u_mf},
                    {"hysteresis", rise.u_mf - fall.u_mf},
                    {"scale_up", rise.scale}, {"scale_down", fall.scale},
                    {"packed_r2_up", rise.packed_r2}, {"packed_r2_down", fall.packed_r2},
                    {"plateau_up", rise.plateau}, {"plateau_down", fall.plateau},
                    {"plateau_spread_up", rise.plateau_spread},
                    {"hold", spec.hold}, {"window_fraction", spec.window_fraction},
                    {"packed_max", spec.packed_max}, {"fluidized_min", spec.fluidized_min}};
  const double w = d.wall_s;
  const std::string why = spec.curve_reason + extra_reason;
  // The packed line's slope at 0.5 u_mf against the closure's fixed bed at eps_up.
  const double U_ref = 0.5 * umf_up;
  const double slope_th = W * bed_up.packed_drop_over_weight(U_ref) / U_ref;
  json det = common;
  det["levels"] = lv;
  det["pbm_line"] = line;
  det["U_ref"] = U_ref;
  det["packed_points"] = rise.packed_points;
  recs.push_back(make_record(spec, "fluidization-curve", "packed-slope-up", "Pa s/m",
                             score_relative(rise.scale * slope_th, slope_th, spec.curve_slope_tolerance),
                             std::nullopt,
                             "the rising packed line (levels <= " + str(spec.packed_max) +
                                 " u_mf) at 0.5 u_mf against the closure's fixed bed at the "
                                 "packed voidage eps_up: " + why, w, det));
  recs.push_back(make_record(spec, "fluidization-curve", "plateau-up", "Pa",
                             score_relative(rise.plateau, W, spec.curve_plateau_tolerance),
                             std::nullopt,
                             "the fluidized levels (>= " + str(spec.fluidized_min) +
                                 " u_mf) carry the bed's buoyant weight per area: " + why, w,
                             common));
  recs.push_back(make_record(spec, "fluidization-curve", "u-mf-up", "m/s",
                             score_relative(rise.u_mf, umf_up, spec.curve_umf_tolerance),
                             std::nullopt,
                             "where the rising packed line meets the plateau, against the PBM's "
                             "u_mf(eps_up): " + why, w, common));
  recs.push_back(make_record(spec, "fluidization-curve", "u-mf-down", "m/s",
                             score_relative(fall.u_mf, umf_down, spec.curve_umf_tolerance),
                             std::nullopt,
                             "where the falling packed line (the re-packed bed) meets the "
                             "plateau, against the PBM's u_mf(eps_down) of that bed: " + why, w,
                             common));
  recs.push_back(make_record(spec, "fluidization-curve", "levels-settled", "-",
                             score_absolute(max_drift, 0.0, spec.curve_settled_tolerance),
                             std::nullopt,
                             "the largest relative change of a level's pressure drop between "
                             "the halves of its reading window, within " +
                                 str(spec.curve_settled_tolerance) +
                                 ": a level still moving would read otherwise after a longer "
                                 "hold (the ramp is slow enough when every level has settled)",
                             w, common));
  return recs;
}

// Rain-down band per velocity: the speed is not predicted at U > u_mf (only its limit u_D as
// U -> u_mf is theory, Eq. 8), but it must be a dynamic-shock speed of the order of u_D and
// fall as U rises; (0.25, 1.2) u_D brackets the paper's Fig. 5 points (about 0.6-1.1 u_D).
constexpr double rain_down_band_lo = 0.25, rain_down_band_hi = 1.2;
/// The tracked speed fits the plug thickness between these fractions consumed: from after
/// the loose bottom layers have fallen to before the thin rest drops as one piece.
constexpr double rain_down_track_lo = 0.1, rain_down_track_hi = 0.7;
/// A run stops this long after its plug has gone [s].
constexpr double rain_down_tail = 0.01;

/// The plug's interior voidage at the drop (the last plug sample at or before t_drop).
double plug_voidage_at_drop(const Driven& d, double t_drop, const std::string& name) {
  const PlugRow* at = nullptr;
  for (const auto& r : d.plug)
    if (r.t <= t_drop + 1e-12) at = &r;
  if (!at || at->members == 0 || !(at->phi_interior > 0))
    throw std::runtime_error(name + ": no plug against the top grid at the drop (t = " +
                             str(t_drop) + " s): the packing velocity did not pack the bed");
  return 1.0 - at->phi_interior;
}

const char* rain_down_band_reason =
    "band (0.25, 1.2) u_D(eps_plug) (absolute 0.475 around 0.725): only the limit u_D as U -> "
    "u_mf is theory (Eq. 8); at U > u_mf the paper's own points lie at 0.6-1.1 u_D. A plug that "
    "never detaches, or a speed of a different order (a held plug, a 1D column's third of u_D), "
    "fails";

json analyse_rain_down(const CaseSpec& spec, const Driven& d, const std::string& closure,
                       const theory::Material& m, const scene::Scene& s, json& extra) {
  json recs = json::array();
  const double w = d.wall_s;
  const double eps_plug = plug_voidage_at_drop(d, spec.t_drop, spec.name);
  const double phi_plug = 1.0 - eps_plug;
  const theory::ParticleBed bed(m, closure, eps_plug);
  const double u_mf = bed.u_mf(), u_D = bed.u_D(eps_plug);
  const double U = d.inlet_after_event;
  if (!std::isfinite(U)) throw std::runtime_error(spec.name + ": the inlet was never dropped");
  // Lower edge from the plug's solid volume at the plug's packed solid fraction: the plug
  // (particles connected to the grid, plug_members) as a layer of equivalent thickness. Less
  // than one particle layer left: the top surface has detached.
  const double W = s.config().box.width, D = s.config().box.depth;
  const double top = s.config().box.height, d_p = m.d;
  std::vector<double> t;
  std::vector<std::optional<double>> edge;
  for (const auto& r : d.plug) {
    if (r.t < spec.t_drop - 1e-12) continue;
    const double h = r.volume / (W * D * phi_plug);
    t.push_back(r.t);
    edge.push_back(h >= d_p ? std::optional<double>(top - h) : std::nullopt);
  }
  const auto rd = rain_down_interface(t, edge, spec.t_drop, top, rain_down_track_lo,
                                      rain_down_track_hi);
  const double speed_tracked = rd.points >= 3 ? rd.tracked.slope : 0.0;
  const double speed_paper = rd.detached ? rd.speed_paper : 0.0;
  extra = json{{"U", U}, {"U_over_umf", spec.U_over_umf}, {"u_mf_plug", u_mf},
               {"eps_plug", eps_plug}, {"u_D_plug", u_D}, {"speed_tracked", speed_tracked},
               {"speed_paper", speed_paper}, {"detached", rd.detached}, {"H_plug0", rd.H_plug0},
               {"t_detach", rd.t_detach}, {"eps0_packing", d.eps0},
               {"fit_group", spec.fit_group}};
  json common{{"U", U}, {"U_over_umf", spec.U_over_umf}, {"excess", U - u_mf},
              {"eps_plug", eps_plug}, {"u_mf_plug", u_mf}, {"u_D", u_D},
              {"H_plug0", rd.H_plug0}, {"detached", rd.detached},
              {"band", {rain_down_band_lo, rain_down_band_hi}}};
  const double mid = 0.5 * (rain_down_band_lo + rain_down_band_hi);
  const double half_band = 0.5 * (rain_down_band_hi - rain_down_band_lo);
  // One record per velocity: the paper's speed on the band. The tracked erosion speed of the
  // lower edge is measured beside it (details) and fitted in aggregate_records.
  json dp = common;
  dp["speed"] = speed_paper;
  dp["t_detach"] = rd.t_detach;
  dp["method"] = "initial plug thickness / time until the top surface detaches (the paper's)";
  dp["speed_tracked"] = speed_tracked;
  dp["tracked_points"] = rd.points;
  dp["tracked_r2"] = rd.tracked.r2;
  dp["tracked_window_consumed"] = {rain_down_track_lo, rain_down_track_hi};
  recs.push_back(make_record(spec, "rain-down", "interface-speed-paper", "u_D",
                             score_absolute(speed_paper / u_D, mid, half_band), std::nullopt,
                             rain_down_band_reason, w, dp));
  return recs;
}

DriveHooks rain_down_hooks(const CaseSpec& spec, const std::string& closure,
                           const theory::Material& m) {
  DriveHooks h;
  h.track_plug = true;
  h.event_time = spec.t_drop;
  h.event = [&spec, closure, m](const CoupledRun&, const Driven& d) {
    const double eps_plug = plug_voidage_at_drop(d, spec.t_drop, spec.name);
    return spec.U_over_umf * theory::ParticleBed(m, closure, eps_plug).u_mf();
  };
  h.done = [&spec, d_p = m.d](const Driven& d) {
    // Stop rain_down_tail after the plug is under one layer (its top surface detached).
    if (d.plug.empty() || d.plug.back().t < spec.t_drop) return false;
    for (const auto& r : d.plug)
      if (r.t > spec.t_drop && r.thickness < d_p)
        return d.plug.back().t >= r.t + rain_down_tail;
    return false;
  };
  return h;
}

DriveHooks curve_hooks(const CaseSpec&, const std::string& closure, const theory::Material& m) {
  DriveHooks h;
  h.inlet_from_bed = [closure, m](const CaseSpec& spec, double eps_ref) {
    const double u_mf = theory::ParticleBed(m, closure, eps_ref).u_mf();
    std::vector<double> times, vel;
    double t = 0;
    for (const auto* branch : {&spec.curve_up, &spec.curve_down})
      for (double f : *branch) {
        times.push_back(t);
        vel.push_back(f * u_mf);
        t += branch == &spec.curve_up ? spec.hold : spec.hold_down;
      }
    return coupling::InletSchedule(times, vel, coupling::InletSchedule::Profile::step);
  };
  return h;
}

/// What one scenario needs from the rest of the harness: its analysis's inputs.
struct Analysis {
  const CaseSpec& spec;
  const Driven& d;
  const std::string& closure;
  const theory::Material& m;
  const scene::Scene& s;
  const theory::ParticleBed& bed;  ///< the PBM at the run's packed voidage
  const std::string& extra_reason;
  json& extra;                      ///< case.json "extra" (a rain-down's chosen velocity)
};

/// A scenario: its name in the records, the inlet its scene starts with, how it is sampled,
/// the hooks of its drive and its analysis, or a runner of its own (the extremes). Adding a
/// scenario is one Kind, one row of scenarios() and its functions.
struct Scenario {
  Kind kind;
  const char* name;
  void (*inlet)(const CaseSpec&, scene::Scene&);
  bool sample_at_interval;  ///< sample every spec.sample_interval (else snapshot_interval)
  bool keep_fields;         ///< voidage fields from spec.snapshot_from (the regime's bubbles)
  DriveHooks (*hooks)(const CaseSpec&, const std::string& closure, const theory::Material&);
  json (*analyse)(const Analysis&);
  json (*run)(const CaseSpec&, const std::string& dir, const CaseOptions&);  ///< null: drive()
  /// The schedule timed to the packed bed (timed_to_bed); null: the spec's times as written.
  CaseSpec (*timed)(const CaseSpec&, const theory::ParticleBed&, double H0, double eps_start);
};

/// `t` moved later to `t_min` in whole sampling intervals (a window keeps its place among
/// the samples); never earlier.
double later_by_intervals(double t, double t_min, double interval) {
  return t_min > t ? t + interval * std::ceil((t_min - t) / interval) : t;
}

// The fill margin: the fill ends when Eq. (7)'s front from the distributor reaches the surface,
// then the bed settles onto its new state. The quick suite's beds reached their plateau at
// 1.08 (Ergun, glass column: 4.4 s of 4.09) and 1.15 (Beetstra, alumina 2D bed: 0.33 s of 0.29)
// times fill_time, so CaseSpec::fill_margin = 1.25 starts every window on the new state.

// A column: from packed to u1 (the steady window ends at the step), then u1 -> u2 (the final
// window ends the run).
CaseSpec timed_column(const CaseSpec& spec, const theory::ParticleBed& bed, double H0,
                      double eps_start) {
  CaseSpec c = spec;
  if (spec.u2 <= 0) return c;  // no step: the run scores the rise from packed only
  const double u_mf = bed.u_mf(), u_t = bed.u_t();
  double H1 = H0, eps1 = eps_start, u_below = u_mf;
  if (spec.u1 > u_mf && spec.u1 < u_t) {
    eps1 = bed.eps_eq(spec.u1);
    const double t_fill = fill_time(H0, eps_start, eps1, u_mf, spec.u1);
    c.t_step = later_by_intervals(spec.t_step, spec.fill_margin * t_fill + spec.steady_window,
                                  spec.sample_interval);
    H1 = H0 * (1 - eps_start) / (1 - eps1);
    u_below = spec.u1;
  }
  c.duration = spec.duration + (c.t_step - spec.t_step);
  if (spec.u2 > u_mf && spec.u2 < u_t) {
    const double t_fill2 = fill_time(H1, eps1, bed.eps_eq(spec.u2), u_below, spec.u2);
    c.duration = later_by_intervals(c.duration,
                                    c.t_step + spec.fill_margin * t_fill2 + spec.steady_window,
                                    spec.sample_interval);
  }
  return c;
}

// A fluidization curve: the falling level that re-packs the bed (below u_mf) is read after the
// bed has packed: the surface falls at u - u_prev (Eq. 7) onto a bed packed again at about
// eps_start, so hold_down (1 - window_fraction) >= fill_margin x that fill. A fluidized level's
// pressure drop is the bed's weight whatever its expansion (measured drifts <= 0.004 of the
// fluidized levels under all seven closures, quick suite), so the rising levels, and falling
// ones above u_mf, keep their holds.
CaseSpec timed_curve(const CaseSpec& spec, const theory::ParticleBed& bed, double H0,
                     double eps_start) {
  CaseSpec c = spec;
  if (spec.curve_up.empty() || spec.curve_down.empty() || spec.window_fraction >= 1) return c;
  const double u_ref = bed.U_eq(eps_start);  // the levels are fractions of it (curve_hooks)
  auto state = [&](double u) { return u > u_ref && u < bed.u_t() ? bed.eps_eq(u) : eps_start; };
  double u_prev = spec.curve_up.back() * u_ref, eps_prev = state(u_prev);
  double H_prev = H0 * (1 - eps_start) / (1 - eps_prev), t_longest = 0;
  for (double f : spec.curve_down) {
    const double u = f * u_ref, eps = state(u);
    if (eps == eps_start && eps_prev != eps_start)  // the level that re-packs the bed
      t_longest = std::max(t_longest, fill_time(H_prev, eps_prev, eps, u_prev, u));
    H_prev *= (1 - eps_prev) / (1 - eps);
    u_prev = u;
    eps_prev = eps;
  }
  c.hold_down = later_by_intervals(spec.hold_down,
                                   spec.fill_margin * t_longest / (1 - spec.window_fraction),
                                   spec.sample_interval);
  c.duration = spec.duration + double(spec.curve_down.size()) * (c.hold_down - spec.hold_down);
  return c;
}

// A regime: from packed to U; the snapshot window (its steady voidage) keeps its length.
CaseSpec timed_regime(const CaseSpec& spec, const theory::ParticleBed& bed, double H0,
                      double eps_start) {
  CaseSpec c = spec;
  if (spec.U_pack > 0 || !(spec.U > bed.u_mf() && spec.U < bed.u_t())) return c;
  // Above u_mb the PBM's uniform state is unstable; its fill time still bounds the bubbling
  // bed's, which expands less (the bubbles carry gas past it).
  const double t_fill = fill_time(H0, eps_start, bed.eps_eq(spec.U), bed.u_mf(), spec.U);
  c.snapshot_from = later_by_intervals(spec.snapshot_from, spec.fill_margin * t_fill,
                                       spec.snapshot_interval);
  c.duration = spec.duration + (c.snapshot_from - spec.snapshot_from);
  return c;
}

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> table{
      {Kind::column, "step-change", inlet_step, true, false, nullptr,
       [](const Analysis& a) { return analyse_column(a.spec, a.d, a.bed, a.extra_reason); },
       nullptr, timed_column},
      {Kind::regime, "regime", inlet_fixed, false, true, nullptr,
       [](const Analysis& a) { return analyse_regime(a.spec, a.d, a.bed, a.extra_reason); },
       nullptr, timed_regime},
      {Kind::rain_down, "rain-down", inlet_packing_plug, false, false, rain_down_hooks,
       [](const Analysis& a) { return analyse_rain_down(a.spec, a.d, a.closure, a.m, a.s, a.extra); },
       nullptr, nullptr},
      {Kind::extreme, "extremes", inlet_fixed, false, false, nullptr, nullptr,
       [](const CaseSpec& spec, const std::string& dir, const CaseOptions& o) {
         return run_extreme_case(spec, dir, o.closure);
       },
       nullptr},
      {Kind::fluidization_curve, "fluidization-curve", inlet_closed, true, false, curve_hooks,
       [](const Analysis& a) {
         return analyse_curve(a.spec, a.d, a.closure, a.m, a.s, a.extra_reason);
       },
       nullptr, timed_curve},
  };
  return table;
}

const Scenario& scenario(Kind kind) {
  for (const auto& sc : scenarios())
    if (sc.kind == kind) return sc;
  throw std::logic_error("suites: no scenario registered for this Kind");
}

bool timed_by_bed(Kind kind) { return scenario(kind).timed != nullptr; }

}  // namespace

double height_change(double H0, double eps_a, double eps_b) {
  return H0 * ((1 - eps_a) / (1 - eps_b) - 1);  // the particle volume H (1 - eps) conserved
}

double fill_time(double H0, double eps_a, double eps_b, double u_a, double u_b) {
  return height_change(H0, eps_a, eps_b) / (u_b - u_a);  // Eq. (7): dH/dt = u_b - u_a
}

CaseSpec timed_to_bed(const CaseSpec& spec, const theory::ParticleBed& bed, double H0,
                      double eps_start) {
  const auto timed = scenario(spec.kind).timed;
  return timed && spec.fill_margin > 0 ? timed(spec, bed, H0, eps_start) : spec;
}

namespace detail {
void scenario_inlet(const CaseSpec& spec, scene::Scene& s) { scenario(spec.kind).inlet(spec, s); }
}  // namespace detail

const char* scenario_name(Kind kind) { return scenario(kind).name; }

std::vector<CaseSpec> suite_cases(const std::string& suite) {
  std::vector<CaseSpec> cases;
  if (suite == "quick") cases = quick_cases();
  else if (suite == "paper") cases = paper_cases();
  else if (suite == "trade") cases = trade_cases();
  else if (suite == "extremes") cases = extreme_cases();
  else if (suite == "rain-down-study") cases = rain_down_study_cases();
  else
    throw std::invalid_argument("suite = '" + suite +
                                "' is unknown; allowed: quick, paper, trade, extremes, rain-down-study");
  // The expected outcomes other than a pass are data (verification/gold/expectations.json).
  for (CaseSpec& c : cases) c.expected = expectations_for(suite, c.name);
  return cases;
}

namespace {

/// The campaign's cost model: wall seconds per particle-step of a coupled run on one core of
/// this 2-core VM, per scene, as measured on the paper's beds (a case's estimate is its
/// particle-steps times this; packing not included). The report sets it against each case's
/// measured wall time.
struct SceneCost {
  const char* scene;
  int particles;  ///< the bed it was measured on: other beds get no estimate
  double ns_per_particle_step;
  const char* basis;
};
constexpr SceneCost scene_costs[] = {
    {"water-glass", 15000, 43.0,
     "43 ns per particle-step: the paper's water bed, 15000 particles, E = 1e7 Pa, dt = 5e-6 s, "
     "one thread, alone but for a paper case on the other core (b074327)"},
    {"alumina-air", 10000, 34.5,
     "34.5 ns per particle-step: one paper air case alone on this VM runs 0.00145 simulated s "
     "per wall s (10000 particles, dt = 5e-7 s; the paper campaign's README, d086122)"},
};

/// run_info with the cost estimate of its particle-steps (scene_costs), where the scene and the
/// bed size have one.
json with_estimate(json run_info, const std::string& scene) {
  for (const SceneCost& c : scene_costs)
    if (scene == c.scene && run_info.value("particles", 0) == c.particles &&
        run_info.contains("particle_steps") && run_info.at("particle_steps").is_number()) {
      // A case started from a shared past ran only the steps after it (its particle_steps,
      // as the run's summary, count the past's too).
      const double past_steps =
          run_info.contains("shared_past")
              ? run_info.at("shared_past").value("dem_steps", 0.0) * c.particles : 0.0;
      run_info["estimated_wall_s"] =
          (run_info.at("particle_steps").get<double>() - past_steps) * c.ns_per_particle_step * 1e-9;
      run_info["estimate_basis"] =
          std::string(c.basis) + (past_steps > 0 ? "; the steps after the shared past only" : "");
    }
  return run_info;
}

}  // namespace

namespace {
bool packs_a_plug(const CaseSpec& c) { return c.U_pack > 0; }
}  // namespace

const std::vector<CaseParameter>& case_parameters() {
  static const std::vector<CaseParameter> table{
      {"U_pack", "m/s", 1e-4, 10.0,
       "inlet velocity that packs the bed against the top grid before the drop",
       &CaseSpec::U_pack, packs_a_plug, "rain-down and drop cases (those that pack a plug)"},
      {"t_drop", "s", 1e-4, 100.0, "time at which the inlet drops from U_pack to the case's U",
       &CaseSpec::t_drop, packs_a_plug, "rain-down and drop cases (those that pack a plug)"},
  };
  return table;
}

bool is_case_set(const std::string& arg) { return arg.rfind("case.", 0) == 0; }

CaseSpec with_case_sets(const CaseSpec& spec) {
  CaseSpec c = spec;
  c.sets.clear();
  for (const auto& a : spec.sets) {
    if (!is_case_set(a)) {
      c.sets.push_back(a);
      continue;
    }
    const auto eq = a.find('=');
    const std::string key = a.substr(5, eq == std::string::npos ? std::string::npos : eq - 5);
    const auto& table = case_parameters();
    const auto it = std::find_if(table.begin(), table.end(),
                                 [&](const CaseParameter& p) { return key == p.name; });
    if (it == table.end()) {
      std::string names;
      for (const auto& p : table) names += (names.empty() ? "" : ", ") + std::string("case.") + p.name;
      throw std::invalid_argument("--set " + a + ": unknown case parameter '" + key +
                                  "'; declared: " + names);
    }
    // Declared and checked as a scene key is (scene::check_number), with its own name.
    scene::Param p;
    p.key = "case." + key;
    p.type = scene::Type::number;
    p.unit = it->unit;
    p.min = it->lo;
    p.max = it->hi;
    const std::string source = "--set " + a;
    const double v = scene::parse_number(eq == std::string::npos ? "" : a.substr(eq + 1), source);
    scene::check_number(p, v, source);
    if (!it->applies(spec))
      throw std::invalid_argument("--set " + a + ": case " + spec.name + " has no case." + key +
                                  "; it applies to " + it->applies_to);
    c.*(it->member) = v;
    c.case_sets.push_back(a);
  }
  if (!c.case_sets.empty() && c.U_pack > 0 && !(c.t_drop < c.duration))
    throw std::invalid_argument("--set case.t_drop=" + str(c.t_drop) + ": the drop must come "
                                "before the case's end, run.duration = " + str(c.duration) + " s");
  return c;
}

json run_case(const CaseSpec& spec_raw, const std::string& dir, const CaseOptions& o) {
  const CaseSpec spec_in = with_case_sets(spec_raw);
  fs::create_directories(dir);
  const Scenario& sc = scenario(spec_in.kind);
  if (sc.run) return sc.run(spec_in, dir, o);
  const scene::Scene s = build_scene(spec_in, o.closure);
  const theory::Material m = scene::material(s.config());
  const std::string closure = s.config().fluid.closure;
  const double interval =
      sc.sample_at_interval ? spec_in.sample_interval : spec_in.snapshot_interval;
  const DriveHooks hooks = sc.hooks ? sc.hooks(spec_in, closure, m) : DriveHooks{};
  const Driven d = drive(spec_in, dir, o, interval, sc.keep_fields, hooks);
  const CaseSpec& spec = d.spec;  // timed to the bed
  const theory::ParticleBed bed(m, closure, d.eps0);
  const std::string extra_reason = spec.scene == "water-glass" && s.config().particles.E < 1e8
                                       ? water_contacts : "";
  const json run_info = with_estimate(d.run_info, spec.scene);
  json out{{"case", spec.name}, {"doc", spec.doc}, {"run", run_info}, {"extra", json::object()},
           {"schedule", schedule_json(spec)}};
  json extra = json::object();
  json recs = sc.analyse(Analysis{spec, d, closure, m, s, bed, extra_reason, extra});
  out["extra"] = extra;
  for (auto& r : recs) r["run"] = run_info;
  apply_expectations(spec, recs);
  out["records"] = recs;
  std::ofstream(fs::path(dir) / "case.json") << out.dump(2) << '\n';
  return out;
}

void apply_expectations(const CaseSpec& spec, json& records) {
  for (auto& r : records) {
    if (spec.trade) {
      // The trade study turns knobs to coarse settings on purpose: its records are measured
      // and tabulated (trade_table), not expected to pass.
      r["expected"] = "info";
      r["expected_reason"] = "speed-accuracy trade run (" + spec.trade->knob + " = " +
                             spec.trade->value + "): informational";
      continue;
    }
    if (r.contains("expected")) continue;  // set by the analysis, which knew (analyse_regime)
    r["expected"] = "pass";
    r["expected_reason"] = "";
    for (const auto& e : spec.expected)
      if (e.quantity == r.at("quantity").get<std::string>() && apply_expectation(e, r)) break;
  }
}

bool apply_expectation(const Expectation& e, json& r) {
  if (!e.closure.empty() && r.contains("run") && r.at("run").contains("closure") &&
      r.at("run").at("closure") != e.closure)
    return false;  // measured on another closure's runs
  if (!e.pass && !e.range)
    throw std::logic_error("expectation of " + e.quantity + ": an expected failure needs a "
                           "range of its measured value (bounded_failure)");
  r["expected"] = !e.pass ? "fail" : e.range ? "scatter" : "pass";
  r["expected_reason"] = e.reason;
  if (e.range) r["expected_range"] = {e.range->first, e.range->second};
  return true;
}

bool is_regression(const json& r) {
  const std::string expected = r.at("expected").get<std::string>();
  if (expected == "pass") return !r.at("pass").get<bool>();
  if (expected != "scatter" && expected != "fail") return false;
  if (expected == "fail" && r.at("pass").get<bool>()) return false;  // an improvement
  const json& m = r.at("measured");
  if (!m.is_number() || !std::isfinite(m.get<double>())) return true;
  const double v = m.get<double>();
  return !(v >= r.at("expected_range").at(0).get<double>() &&
           v <= r.at("expected_range").at(1).get<double>());
}

Expectation bounded_failure(const std::string& quantity, const std::string& closure,
                            double low, double high, const std::string& cause) {
  Expectation e;
  e.quantity = quantity;
  e.closure = closure;
  e.pass = false;
  e.range = std::pair{low, high};
  e.reason = "expected to fail on " + closure + ", measured within [" + str(low) + ", " +
             str(high) + "]: " + cause;
  e.why = cause;
  return e;
}

std::pair<double, double> widened_range(const std::vector<double>& realisations) {
  if (realisations.empty()) throw std::logic_error("widened_range: no realisations");
  const auto [lo, hi] = std::minmax_element(realisations.begin(), realisations.end());
  const double half_spread = 0.5 * (*hi - *lo);
  return {*lo - half_spread, *hi + half_spread};
}

Expectation bounded_by_realisations(const std::string& quantity, const std::string& closure,
                                    const std::vector<double>& realisations,
                                    const std::string& cause) {
  const auto [low, high] = widened_range(realisations);
  Expectation e = bounded_failure(quantity, closure, low, high, cause);
  e.realisations = realisations;
  return e;
}

Expectation scatter_by_realisations(const std::string& quantity, const std::string& closure,
                                    const std::vector<double>& realisations,
                                    const std::string& runs, const std::string& where,
                                    const std::string& why) {
  std::string values;
  for (double v : realisations) values += (values.empty() ? "" : ", ") + str(v);
  Expectation e;
  e.quantity = quantity;
  e.closure = closure;
  e.range = widened_range(realisations);
  e.reason = "scatter-limited: " + runs + " gave " + values + where + ", " +
             "a spread that straddles the tolerance; expected within [" + str(e.range->first) +
             ", " + str(e.range->second) + "] (the seeds widened by half their spread), pass or " +
             "fail. " + why;
  e.realisations = realisations;
  e.runs = runs;
  e.where = where;
  e.why = why;
  return e;
}

Expectation scatter_limited(const std::string& quantity, std::initializer_list<double> seeds,
                            const std::string& why, const std::string& closure) {
  // difelice: the scenes' fluid.closure, which quick-seeds.json ran
  return scatter_by_realisations(quantity, closure, std::vector<double>(seeds),
                                 "seeds 1-3 of " + closure,
                                 closure == "difelice" ? " (verification/gold/quick-seeds.json)" : "",
                                 why);
}

namespace {

/// The transition velocity (Fig. 3): per group of regime cases (a case name less its "-<U>"
/// suffix, as alumina-2d-5.0 and alumina-2d-12.0), the bracket between the fastest
/// homogeneous and the slowest bubbling run must hold the PBM's u_mb. Scored as the bracket's
/// midpoint against u_mb with half its width as the absolute tolerance: it passes exactly when
/// u_mb lies inside. Only groups with runs on both sides (a trade study's knob runs excluded).
void transition_records(const std::vector<json>& cases, std::vector<json>& out) {
  constexpr double paper_alumina_u_mb = 8.4e-3;  // [m/s] the paper's Fig. 3 (spec README)
  struct Side {
    double U = 0;
    std::string name;
  };
  struct Group {
    std::optional<Side> homogeneous, bubbling;  // fastest homogeneous, slowest bubbling
    double u_mb = 0, wall = 0;
    json run, runs = json::array();
  };
  std::vector<std::pair<std::string, Group>> groups;
  for (const auto& c : cases) {
    for (const auto& r : c.at("records")) {
      if (r.at("quantity") != "regime-bubbling" || r.at("expected") == "info") continue;
      const json& det = r.at("details");
      if (!det.at("u_mb").is_number() || !r.at("measured").is_number()) continue;
      const std::string name = c.at("case").get<std::string>();
      const std::string group = name.substr(0, name.rfind('-'));
      auto it = std::find_if(groups.begin(), groups.end(),
                             [&](const auto& g) { return g.first == group; });
      if (it == groups.end()) it = groups.insert(groups.end(), {group, Group{}});
      Group& g = it->second;
      const double U = det.at("U").get<double>();
      const bool bubbling = r.at("measured").get<double>() == 1.0;
      if (bubbling && (!g.bubbling || U < g.bubbling->U)) g.bubbling = Side{U, name};
      if (!bubbling && (!g.homogeneous || U > g.homogeneous->U)) g.homogeneous = Side{U, name};
      g.u_mb = det.at("u_mb").get<double>();
      g.wall += r.at("wall_s").is_number() ? r.at("wall_s").get<double>() : 0.0;
      if (g.run.is_null()) g.run = c.at("run");
      g.runs.push_back(name);
    }
  }
  for (const auto& [group, g] : groups) {
    if (!g.homogeneous || !g.bubbling) continue;
    const double lo = g.homogeneous->U, hi = g.bubbling->U;
    CaseSpec agg;
    agg.name = group + "-transition";
    // the paper's u_mb (Fig. 3) for its alumina only
    const std::optional<double> paper =
        g.run.value("scene", "") == "alumina-air" ? std::optional<double>(paper_alumina_u_mb)
                                                  : std::nullopt;
    json r = make_record(
        agg, "regime", "u_mb-bracket", "m/s", score_absolute(0.5 * (lo + hi), g.u_mb, 0.5 * (hi - lo)),
        paper,
        "the PBM's u_mb must lie between the fastest homogeneous run (" + g.homogeneous->name +
            ") and the slowest bubbling one (" + g.bubbling->name + "): measured is the "
            "bracket's midpoint, the tolerance its half width" +
            (hi > lo ? "" : "; a bubbling run at or below a homogeneous one fails"),
        g.wall, {{"homogeneous_max", lo}, {"bubbling_min", hi}, {"runs", g.runs}});
    if (!(hi > lo)) r["pass"] = false;
    r["run"] = g.run;
    r["expected"] = "pass";
    r["expected_reason"] = "";
    for (const Expectation& e : expectations_for("*", agg.name))  // gold/expectations.json
      if (e.quantity == "u_mb-bracket" && apply_expectation(e, r)) break;
    out.push_back(r);
  }
}

/// The fit records of one rain-down fit group (aggregate_records).
void rain_down_fit_records(const std::string& group, const std::vector<json>& cases,
                           std::vector<json>& out) {
  std::vector<double> ex_tr, sp_tr, ex_pa, sp_pa;
  double uD = 0, wall = 0;
  int n_runs = 0;
  json first_run;
  for (const auto& c : cases) {
    const auto& e = c.at("extra");
    if (!e.contains("fit_group") || e.at("fit_group") != group) continue;
    if (first_run.is_null()) first_run = c.at("run");
    wall += c.at("run").at("wall_s").get<double>();
    const double excess = e.at("U").get<double>() - e.at("u_mf_plug").get<double>();
    if (e.at("speed_tracked").get<double>() > 0) {
      ex_tr.push_back(excess);
      sp_tr.push_back(e.at("speed_tracked").get<double>());
    }
    if (e.at("detached").get<bool>()) {
      ex_pa.push_back(excess);
      sp_pa.push_back(e.at("speed_paper").get<double>());
    }
    uD += e.at("u_D_plug").get<double>();
    ++n_runs;
  }
  uD /= n_runs;
  constexpr std::size_t min_points = 4;
  constexpr double intercept_tolerance = 0.10, min_r2 = 0.95;
  const std::string need = "; needs >= " + std::to_string(min_points) +
                           " velocities with a measured speed, else it fails";
  const std::string intercept_reason =
      "10 % on the intercept against Eq. (8)'s u_D(eps_plug): the paper's own fit gave 37.7 vs "
      "34.6 mm/s (9 %) with ~5 % scatter of the points" + need;
  const std::string fit_slope_reason =
      "the speed must fall as U rises (the paper's Fig. 5; a slope >= 0 is not the rain-down "
      "of a dynamic shock)" + need;
  const std::string r2_reason =
      "R^2 >= 0.95 (absolute 0.05 below 1): the extrapolation to u_mf is only as good as the "
      "line; the paper's fit had R^2 = 0.9754" + need;
  auto add = [&](const std::string& q, const std::string& unit, const Score& sc,
                 std::optional<double> paper, const std::string& reason, json details) {
    CaseSpec agg;
    agg.name = group + "-fit";
    json r = make_record(agg, "rain-down", q, unit, sc, paper, reason, wall, std::move(details));
    r["run"] = first_run;
    r["expected"] = "pass";
    r["expected_reason"] = "";
    for (const Expectation& e : expectations_for("*", agg.name))  // gold/expectations.json
      if (e.quantity == q && apply_expectation(e, r)) break;
    out.push_back(r);
  };
  auto fit_records = [&](const std::string& method, const std::vector<double>& x,
                         const std::vector<double>& y) {
    LinearFit f;
    const bool enough = x.size() >= min_points;
    if (x.size() >= 2) f = fit_line(x, y);
    const json details{{"points", x.size()}, {"excess", x}, {"speed", y},
                       {"intercept", f.intercept}, {"slope", f.slope}, {"r2", f.r2},
                       {"slope_stderr", f.slope_stderr}, {"paper_r2", 0.9754}, {"u_D_eq8", uD}};
    add("u_D-intercept-" + method, "m/s",
        score_relative(enough ? f.intercept : 0.0, uD, intercept_tolerance), 37.7e-3,
        intercept_reason, details);
    add("fit-slope-" + method, "-",
        score_below(enough ? f.slope : std::numeric_limits<double>::quiet_NaN(), 0.0),
        std::nullopt, fit_slope_reason, details);
    add("fit-r2-" + method, "-", score_absolute(enough ? f.r2 : 0.0, 1.0, 1.0 - min_r2), 0.9754,
        r2_reason, details);
  };
  fit_records("paper-method", ex_pa, sp_pa);
  // The tracked erosion speed of the lower edge (10-70 % of the plug consumed) leaves out the
  // end, where the last third of the plug falls in one piece; its intercept is bounded on the
  // per-velocity band, not scored against Eq. (8) (README: the two speeds).
  LinearFit ft;
  if (ex_tr.size() >= 2) ft = fit_line(ex_tr, sp_tr);
  const bool enough_tr = ex_tr.size() >= min_points;
  add("u_D-intercept-tracked", "u_D",
      score_absolute(enough_tr ? ft.intercept / uD : 0.0,
                     0.5 * (rain_down_band_lo + rain_down_band_hi),
                     0.5 * (rain_down_band_hi - rain_down_band_lo)),
      std::nullopt,
      "band (0.25, 1.2) u_D: the erosion speed of the lower edge over 10-70 % of the plug; "
      "it leaves out the end, where the rest of the plug falls in one piece, so it sits below "
      "the paper's measure and is not the quantity Eq. (8) was compared with" + need,
      {{"points", ex_tr.size()}, {"excess", ex_tr}, {"speed", sp_tr}, {"intercept", ft.intercept},
       {"slope", ft.slope}, {"r2", ft.r2}, {"u_D_eq8", uD}, {"band", {rain_down_band_lo, rain_down_band_hi}}});
}

}  // namespace

std::vector<json> aggregate_records(const std::vector<json>& cases) {
  // Fig. 5: the speed of every rain-down run against its excess velocity U - u_mf(eps_plug),
  // fitted linearly per fit group; the intercept is the measured u_D (the paper's procedure,
  // spec README item 9), scored against Eq. (8) at the plug's voidage.
  std::vector<json> out;
  std::vector<std::string> groups;
  for (const auto& c : cases) {
    const auto& e = c.at("extra");
    if (!e.contains("fit_group")) continue;
    const auto g = e.at("fit_group").get<std::string>();
    if (g.empty()) continue;  // a rain-down that is no fit's point (the trade study's)
    if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
  }
  for (const auto& group : groups) rain_down_fit_records(group, cases, out);
  transition_records(cases, out);
  return out;
}


}  // namespace fluidbed::verification
