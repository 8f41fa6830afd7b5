// The rain-down scenario (Kind::rain_down, "rain-down"): its inlet, its drive hooks (the drop
// chosen from the measured plug, the early end) and its analysis (the interface speed).
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/pbm.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "internal.hpp"
#include "scenario.hpp"

#include "fluidbed/solver/coupled_run.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>


namespace fluidbed::verification::detail {

using json = nlohmann::json;

void inlet_packing_plug(const CaseSpec& spec, scene::Scene& s) {
  // A rain-down packs the bed against the top grid at U_pack; the run itself drops the inlet
  // at t_drop to U_over_umf x u_mf of the measured plug (rain_down_hooks).
  s.set("inlet.times=0");
  s.set("inlet.velocities=" + str(spec.U_pack));
}

namespace {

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

}  // namespace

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

}  // namespace fluidbed::verification::detail
