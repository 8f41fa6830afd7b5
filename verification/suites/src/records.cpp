// A case's records: run_case (the scenario's drive and analysis, case.json), the expected
// outcomes applied to the records, the Expectation helpers, the case parameters
// (--set case.<name>) and the record format with the campaign's cost estimate.
#include "fluidbed/theory/format.hpp"
#include "fluidbed/verification/suites.hpp"

#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/pbm.hpp"
#include "fluidbed/verification/scoring.hpp"
#include "internal.hpp"
#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>


namespace fluidbed::verification {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace detail {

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

}  // namespace detail

using namespace detail;

namespace {

const char* water_contacts =
    "; water cases run at E = 1e7 Pa, dt = 5e-6 s (the paper's E = 1e8 Pa is unstable above "
    "dt ~ 3e-6 s); contacts do not set the fluidized equilibrium, which is what is scored";

}  // namespace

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
  const DriveHooks hooks = sc.hooks ? sc.hooks(spec_in, closure, m) : DriveHooks{};
  const Driven d = drive(sc, spec_in, dir, o, hooks);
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

}  // namespace fluidbed::verification
