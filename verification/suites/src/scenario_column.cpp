// The column scenario (Kind::column, "step-change"): its inlet, its schedule timed to the bed
// and its analysis (Eq. 7 from packed and from steady, the steady and final voidages).
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/pbm.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "internal.hpp"
#include "scenario.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>


namespace fluidbed::verification::detail {

using json = nlohmann::json;

void inlet_step(const CaseSpec& spec, scene::Scene& s) {  // column: u1, then u2 from t_step
  if (spec.u2 > 0) {
    s.set("inlet.times=0," + str(spec.t_step));
    s.set("inlet.velocities=" + str(spec.u1) + "," + str(spec.u2));
  } else {
    s.set("inlet.times=0");
    s.set("inlet.velocities=" + str(spec.u1));
  }
}

namespace {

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

}  // namespace

const char* voidage_reason =
    "2 % relative on the steady voidage: the PBM equilibrium is exact for a uniform suspension; "
    "the column's finite-cell voidage and wall-free periodic box leave ~1 % deviations";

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

}  // namespace fluidbed::verification::detail
