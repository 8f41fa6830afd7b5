// The fluidization-curve scenario (Kind::fluidization_curve): its inlet, its drive hook (the
// levels from the packed bed), its schedule timed to the bed and its analysis.
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/pbm.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "internal.hpp"
#include "scenario.hpp"

#include "fluidbed/solver/coupled_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>


namespace fluidbed::verification::detail {

using json = nlohmann::json;

void inlet_closed(const CaseSpec&, scene::Scene& s) {
  // A fluidization curve's levels are fractions of u_mf of the packed bed: the run sets them
  // after packing (DriveHooks::inlet_from_bed); the bed packs with the inlet closed.
  s.set("inlet.times=0");
  s.set("inlet.velocities=0");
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

}  // namespace fluidbed::verification::detail
