// The records of a suite's case groups rather than of one case: the rain-down fits (Fig. 5) and
// the transition velocity's bracket (Fig. 3).
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/verification/expectations.hpp"

#include "fluidbed/verification/scoring.hpp"
#include "internal.hpp"
#include "scenario.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>


namespace fluidbed::verification {

using json = nlohmann::json;

using namespace detail;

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
