// The verification suites. Each case below is one coupled run; the comment above it says what
// it checks, against which reference, with which tolerance and why (README.md repeats this).
#include "fluidbed/verification/suites.hpp"

#include "internal.hpp"

#include <string>
#include <vector>


namespace fluidbed::verification::detail {

// ------------------------------------------------------------------------------ paper suite

namespace {

/// The paper's rain-down (Table 2's bed as the plug): the packing flow [m/s], the inlet's drop
/// [s], and the longest run [s] (the quick plug's 0.4 s after its drop scaled by the plug's
/// thickness, 4.4x, after this drop).
constexpr double paper_rain_down_U_pack = 0.5;
constexpr double paper_rain_down_t_drop = 0.15;
constexpr double paper_rain_down_duration = 2.0;

}  // namespace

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

}  // namespace fluidbed::verification::detail
