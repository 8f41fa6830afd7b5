// The regime scenario (Kind::regime, "regime"): its inlet (shared with the extremes), its
// schedule timed to the bed and its analysis (the bubbling regime, the steady voidage).
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/pbm.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "internal.hpp"
#include "scenario.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>


namespace fluidbed::verification::detail {

using json = nlohmann::json;

void inlet_fixed(const CaseSpec& spec, scene::Scene& s) {
  if (spec.U_pack > 0) {  // an extreme case: packs, then drops to U
    s.set("inlet.times=0," + str(spec.t_drop));
    s.set("inlet.velocities=" + str(spec.U_pack) + "," + str(spec.U));
  } else {
    s.set("inlet.times=0");
    s.set("inlet.velocities=" + str(spec.U));
  }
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

}  // namespace fluidbed::verification::detail
