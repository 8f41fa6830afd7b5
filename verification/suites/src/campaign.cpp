// A suite's campaign over realisations: see campaign.hpp.
#include "fluidbed/verification/campaign.hpp"

#include "fluidbed/verification/ensemble.hpp"
#include "fluidbed/solver/version.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

namespace fluidbed::verification {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad_seeds(const std::string& text, const std::string& why) {
  throw std::invalid_argument(
      "fluidbed verify: --seeds " + (text.empty() ? std::string("''") : text) + ": " + why +
      "; allowed: a count N (seeds 1 to N), a range A-B, a list A,B,C or lists of ranges "
      "(1-3,7), at most " + std::to_string(max_seeds) + " seeds, each in [0, " +
      std::to_string(max_seed_value) + "]");
}

std::uint64_t seed_number(const std::string& text, const std::string& item) {
  if (item.empty() || item.size() > 10 ||
      !std::all_of(item.begin(), item.end(), [](unsigned char c) { return std::isdigit(c); }))
    bad_seeds(text, "'" + item + "' is not a non-negative integer");
  const std::uint64_t v = std::stoull(item);
  if (v > max_seed_value) bad_seeds(text, "seed " + item + " is above the largest seed");
  return v;
}

double number_or_nan(const json& r, const char* key) {
  return r.contains(key) && r.at(key).is_number() ? r.at(key).get<double>() : NAN;
}

/// The deviation of one realisation from its theory, in the record's terms (ensemble.hpp).
std::optional<double> deviation(const json& r) {
  const double m = number_or_nan(r, "measured"), t = number_or_nan(r, "theory");
  if (!std::isfinite(m) || !std::isfinite(t)) return std::nullopt;
  const std::string kind = r.value("error_kind", std::string("relative"));
  if (kind == "relative") return t != 0 ? std::optional<double>((m - t) / std::abs(t)) : std::nullopt;
  if (kind == "absolute" || kind == "upper-bound") return m - t;
  return std::nullopt;  // outcome records: their pass flag
}

/// Writes a results file whole or not at all: to `path`.tmp, checked, then renamed over
/// `path` (a reader never sees half a file; a full disk is an error naming the file).
void write_results(const fs::path& path, const json& j) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp);
    f << j.dump(2) << '\n';
    f.flush();
    if (!f) throw std::runtime_error("fluidbed verify: could not write " + tmp.string());
  }
  fs::rename(tmp, path);
}

}  // namespace

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  auto add = [&](std::uint64_t s) {
    if (!seen.insert(s).second) bad_seeds(text, "seed " + std::to_string(s) + " is repeated");
    if (static_cast<int>(seeds.size()) >= max_seeds)
      bad_seeds(text, "more than " + std::to_string(max_seeds) + " seeds");
    seeds.push_back(s);
  };
  if (text.empty()) bad_seeds(text, "empty");
  const bool count = text.find_first_of(",-") == std::string::npos;
  if (count) {
    const std::uint64_t n = seed_number(text, text);
    if (n < 1) bad_seeds(text, "a count of 0 realisations");
    if (n > static_cast<std::uint64_t>(max_seeds))
      bad_seeds(text, "more than " + std::to_string(max_seeds) + " seeds");
    for (std::uint64_t s = 1; s <= n; ++s) add(s);
    return seeds;
  }
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos) {
      add(seed_number(text, item));
    } else {
      const std::uint64_t a = seed_number(text, item.substr(0, dash));
      const std::uint64_t b = seed_number(text, item.substr(dash + 1));
      if (b < a) bad_seeds(text, "the range " + item + " is reversed");
      if (b - a >= static_cast<std::uint64_t>(max_seeds))
        bad_seeds(text, "more than " + std::to_string(max_seeds) + " seeds");
      for (std::uint64_t s = a; s <= b; ++s) add(s);
    }
    start = comma + 1;
  }
  return seeds;
}

std::string seed_folder(std::uint64_t seed) { return "seed-" + std::to_string(seed); }

std::vector<json> ensemble_records(const std::vector<std::pair<std::uint64_t, json>>& per_seed,
                                   double confidence) {
  // Record names in order of first appearance; each name's realisations in seed order.
  std::vector<std::string> order;
  std::map<std::string, std::vector<std::pair<std::uint64_t, const json*>>> by_name;
  for (const auto& [seed, results] : per_seed)
    for (const auto& r : results.at("cases")) {
      const std::string name = r.at("name").get<std::string>();
      auto& list = by_name[name];
      if (list.empty()) order.push_back(name);
      list.emplace_back(seed, &r);
    }
  std::vector<json> out;
  for (const auto& name : order) {
    const auto& reals = by_name.at(name);
    const json& first = *reals.front().second;
    json rec;
    for (const char* k : {"name", "case", "scenario", "quantity", "unit", "error_kind",
                          "tolerance", "tolerance_reason", "expected", "expected_reason",
                          "expected_range", "paper", "run"})
      if (first.contains(k)) rec[k] = first.at(k);
    json seeds = json::array(), measured = json::array(), theory = json::array(),
         passes = json::array();
    std::vector<double> devs, ms, ts;
    double wall = 0;
    bool all_deviations = true;
    int n_pass = 0;
    for (const auto& [seed, r] : reals) {
      seeds.push_back(seed);
      measured.push_back(r->contains("measured") ? r->at("measured") : json());
      theory.push_back(r->contains("theory") ? r->at("theory") : json());
      const bool p = r->value("pass", false);
      passes.push_back(p);
      n_pass += p;
      wall += std::isfinite(number_or_nan(*r, "wall_s")) ? number_or_nan(*r, "wall_s") : 0.0;
      const auto d = deviation(*r);
      if (d) {
        devs.push_back(*d);
        ms.push_back(number_or_nan(*r, "measured"));
        ts.push_back(number_or_nan(*r, "theory"));
      } else {
        all_deviations = false;
      }
    }
    const int n = static_cast<int>(reals.size());
    json ens{{"n", n}, {"seeds", seeds}, {"measured", measured}, {"theory", theory},
             {"passes", passes}, {"confidence", confidence}};
    Verdict verdict = n_pass == n ? Verdict::pass : (n_pass == 0 ? Verdict::fail : Verdict::undecided);
    int n_to_decide = verdict == Verdict::undecided ? -1 : 0;
    if (all_deviations) {
      const std::string kind = first.value("error_kind", std::string("relative"));
      const double tol = kind == "upper-bound" ? 0.0 : number_or_nan(first, "tolerance");
      const EnsembleVerdict ev = ensemble_verdict(
          devs, tol, kind == "upper-bound" ? Acceptance::upper_bound : Acceptance::two_sided,
          confidence);
      verdict = ev.verdict;
      n_to_decide = ev.n_to_decide;
      const EnsembleStats m = ensemble_stats(ms, confidence);
      double t_mean = 0;
      for (double t : ts) t_mean += t;
      t_mean /= static_cast<double>(ts.size());
      const auto& d = ev.deviation;
      const bool one = d.n == 1;
      ens["deviation"] = {{"mean", d.mean}, {"sd", one ? json() : json(d.sd)},
                          {"half_width", one ? json() : json(d.half_width)},
                          {"interval", one ? json() : json::array({d.mean - d.half_width,
                                                                   d.mean + d.half_width})}};
      ens["measured_mean"] = m.mean;
      ens["measured_sd"] = one ? json() : json(m.sd);
      rec["measured"] = m.mean;
      rec["theory"] = t_mean;
      rec["error"] = kind == "upper-bound" ? std::max(0.0, d.mean) : std::abs(d.mean);
    } else {
      rec["measured"] = n == 1 ? first.value("measured", json()) : json();
      rec["theory"] = n == 1 ? first.value("theory", json()) : json();
      rec["error"] = n == 1 ? first.value("error", json()) : json();
    }
    ens["n_to_decide"] = n_to_decide;
    const bool info = first.value("expected", std::string()) == "info";
    rec["verdict"] = info ? "info" : verdict_name(verdict);
    rec["pass"] = verdict == Verdict::pass;
    rec["wall_s"] = wall;
    rec["ensemble"] = ens;
    out.push_back(std::move(rec));
  }
  return out;
}

bool is_ensemble_regression(const json& r) {
  const std::string expected = r.value("expected", std::string("pass"));
  const std::string verdict = r.value("verdict", std::string());
  if (expected == "pass") return verdict == "fail";
  if (expected != "scatter" && expected != "fail") return false;
  if (expected == "fail" && verdict == "pass") return false;  // an improvement
  const double m = number_or_nan(r, "measured");
  const json& range = r.contains("expected_range") ? r.at("expected_range") : json();
  if (!std::isfinite(m) || !range.is_array() || range.size() != 2) return true;
  return !(range[0].get<double>() <= m && m <= range[1].get<double>());
}

/// The run that produced a results folder, from its results.json: its `campaign` block, or, for
/// a results.json written before the block existed, its own wall if it ran the cases (at least
/// the longest case's wall: a rescore's wall is seconds). Null when neither says.
json campaign_of(const json& results) {
  if (results.contains("campaign") && results.at("campaign").is_object())
    return results.at("campaign");
  if (results.value("rescored", false) || !results.contains("wall_s") ||
      !results.at("wall_s").is_number())
    return nullptr;
  double longest = 0.0;
  if (results.contains("runs"))
    for (const auto& [name, run] : results.at("runs").items())
      if (run.contains("wall_s") && run.at("wall_s").is_number())
        longest = std::max(longest, run.at("wall_s").get<double>());
  const double wall = results.at("wall_s").get<double>();
  if (longest <= 0.0 || wall < longest) return nullptr;
  return {{"wall_s", wall}, {"commit", results.value("commit", json())},
          {"jobs", results.value("jobs", json())}, {"executor", results.value("executor", json())},
          {"started_utc", nullptr}, {"resumes", nullptr}, {"wall_complete", true}};
}

json earlier_campaign_in(const CampaignOptions& o, const std::filesystem::path& dir) {
  if (!o.rescore && !o.resume) return nullptr;
  const fs::path rj = dir / "results.json";
  if (!fs::exists(rj)) return nullptr;
  json old;
  try {
    std::ifstream(rj) >> old;
  } catch (const std::exception& e) {
    throw std::invalid_argument("fluidbed verify: " + rj.string() + " is not readable JSON (" +
                                e.what() + ")");
  }
  const std::string was = old.value("suite", std::string());
  if (was != o.suite)
    throw std::invalid_argument("fluidbed verify: " +
                                std::string(o.rescore ? "--rescore" : "--resume") + " --suite " +
                                o.suite + ": " + dir.string() + " holds suite '" + was +
                                "'; give that suite or another --out");
  return campaign_of(old);
}

/// The campaign of a realisation's results: the wall of the run that produced its cases. A
/// rescore keeps the earlier run's; a resume adds its own wall to the earlier invocations' (wall_complete false where an
/// interrupted invocation wrote no results.json, so its wall is not known); a fresh run is its
/// own campaign.
json campaign_for(const CampaignOptions& o, const json& earlier, const Invocation& inv) {
  if (o.rescore) return earlier;
  json campaign{{"wall_s", inv.wall_s}, {"commit", fluidbed::solver::commit()}, {"jobs", inv.jobs},
                {"executor", inv.executor}, {"started_utc", inv.started_utc}, {"resumes", 0},
                {"wall_complete", !o.resume}};
  if (o.resume) {
    const auto number_or = [&](const char* key, double fallback) {
      return earlier.is_object() && earlier.contains(key) && earlier.at(key).is_number()
                 ? earlier.at(key).get<double>()
                 : fallback;
    };
    campaign["resumes"] = static_cast<int>(number_or("resumes", 0.0)) + 1;
    if (earlier.is_object()) {
      campaign["wall_s"] = number_or("wall_s", 0.0) + inv.wall_s;
      campaign["started_utc"] = earlier.value("started_utc", json());
      campaign["wall_complete"] = earlier.value("wall_complete", false);
    }
  }
  return campaign;
}

json gather_realisation(const CampaignOptions& o, const std::vector<CaseSpec>& cases,
                        const Realisation& real, const Ended& ended, const Invocation& inv) {
  const fs::path out = real.out;
  std::vector<json> case_jsons;
  std::map<std::string, json> by_name;
  std::map<std::string, json> failures;  // by case name
  json records = json::array(), runs = json::object(), extremes = json::array();
  int failures_to_run = 0;
  for (const auto& c : cases) {
    if (!o.select.empty() && std::find(o.select.begin(), o.select.end(), c.name) == o.select.end())
      continue;
    const std::string task = real.prefix + c.name;
    if (ended.failures.count(task)) failures[c.name] = ended.failures.at(task);
    if (ended.errors.count(task)) ++failures_to_run;
    const fs::path cj = out / "cases" / c.name / "case.json";
    if (!fs::exists(cj)) {
      const std::string scenario = scenario_name(c.kind);
      records.push_back({{"name", c.name + "/run"}, {"case", c.name}, {"scenario", scenario},
                         {"quantity", "run"}, {"measured", nullptr}, {"theory", nullptr},
                         {"paper", nullptr}, {"error", nullptr}, {"tolerance", nullptr},
                         {"tolerance_reason", "the case must run"}, {"pass", false},
                         {"expected", c.trade ? "info" : "pass"}, {"wall_s", nullptr},
                         {"run_error", ended.errors.count(task) ? ended.errors.at(task)
                                                                : std::string("no case.json")}});
      continue;
    }
    json j;
    std::ifstream(cj) >> j;
    for (const auto& r : j.at("records")) records.push_back(r);
    runs[c.name] = j.at("run");
    if (j.contains("extreme")) extremes.push_back(j.at("extreme"));
    by_name[c.name] = j;
    case_jsons.push_back(j);
  }
  for (auto& r : aggregate_records(case_jsons)) records.push_back(r);
  // A regression (an expected pass that fails, a scatter-limited record or an expected failure
  // off its range) is an error; an expected failure that now passes is an improvement,
  // reported so that its expectation can be updated.
  int mismatches = 0, improvements = 0, passed = 0;
  for (const auto& r : records) {
    const bool pass = r.at("pass").get<bool>();
    passed += pass;
    if (is_regression(r)) ++mismatches;
    if (r.at("expected").get<std::string>() == "fail" && pass) ++improvements;
  }
  json res{{"schema_version", 1},  // reports/report_data.py validates against it
           {"suite", o.suite},
           {"closure", o.closure.empty() ? json("scene default") : json(o.closure)},
           {"commit", fluidbed::solver::commit()},
           {"wall_s", inv.wall_s},
           {"rescored", o.rescore},
           {"campaign", campaign_for(o, real.earlier_campaign, inv)},
           {"jobs", inv.jobs},
           {"executor", inv.executor},
           {"realisations", 1},
           {"seed", real.seed ? json(*real.seed) : json()},
           {"passed", passed},
           {"records", records.size()},
           {"cases_failed_to_run", failures_to_run},
           {"unexpected_outcomes", mismatches},
           {"improvements", improvements},
           {"cases", records},
           {"runs", runs}};
  if (o.suite == "trade") res["trade"] = trade_table(cases, by_name, failures);
  if (o.suite == "extremes") res["extremes"] = extremes;
  write_results(out / "results.json", res);
  return res;
}

json ensemble_results(const CampaignOptions& o,
                      const std::vector<std::pair<std::uint64_t, json>>& per_seed,
                      const Invocation& inv, const std::filesystem::path& out_dir,
                      double confidence) {
  const auto records = ensemble_records(per_seed, confidence);
  int regressions = 0, passed = 0, failed = 0, undecided = 0, improvements = 0;
  json seeds = json::array(), folders = json::object();
  for (const auto& [seed, res] : per_seed) {
    seeds.push_back(seed);
    folders[std::to_string(seed)] = seed_folder(seed);
  }
  for (const auto& r : records) {
    const std::string verdict = r.at("verdict").get<std::string>();
    passed += verdict == "pass";
    failed += verdict == "fail";
    undecided += verdict == "undecided";
    regressions += is_ensemble_regression(r);
    improvements += r.value("expected", std::string()) == "fail" && verdict == "pass";
  }
  json res{{"schema_version", 1},
           {"suite", o.suite},
           {"closure", o.closure.empty() ? json("scene default") : json(o.closure)},
           {"commit", fluidbed::solver::commit()},
           {"wall_s", inv.wall_s},
           {"rescored", o.rescore},
           {"jobs", inv.jobs},
           {"executor", inv.executor},
           {"realisations", per_seed.size()},
           {"seeds", seeds},
           {"seed_folders", folders},
           {"confidence", confidence},
           {"passed", passed},
           {"failed", failed},
           {"undecided", undecided},
           {"records", records.size()},
           {"unexpected_outcomes", regressions},
           {"improvements", improvements},
           {"cases", records}};
  write_results(out_dir / "results.json", res);
  return res;
}

}  // namespace fluidbed::verification
