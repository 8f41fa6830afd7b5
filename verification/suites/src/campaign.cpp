// A suite's campaign over realisations: see campaign.hpp.
#include "fluidbed/verification/campaign.hpp"

#include "fluidbed/verification/ensemble.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

namespace fluidbed::verification {

using json = nlohmann::json;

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

}  // namespace fluidbed::verification
