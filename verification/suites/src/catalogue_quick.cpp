// The verification suites. Each case below is one coupled run; the comment above it says what
// it checks, against which reference, with which tolerance and why (README.md repeats this).
#include "fluidbed/theory/format.hpp"
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/solver/scene.hpp"
#include "internal.hpp"

#include <string>
#include <vector>


namespace fluidbed::verification::detail {

std::string str(double x) { return theory::format_number(x); }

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

}  // namespace fluidbed::verification::detail
