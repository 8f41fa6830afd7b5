// The suites' expectations as data: see expectations.hpp.
#include "fluidbed/verification/expectations.hpp"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#ifndef FLUIDBED_GOLD_SOURCE_DIR
#error "FLUIDBED_GOLD_SOURCE_DIR (the source tree's verification/gold) must be defined"
#endif

namespace fluidbed::verification {

using json = nlohmann::json;

namespace {

constexpr const char* file_name = "expectations.json";

[[noreturn]] void bad(const std::string& source, std::size_t k, const std::string& why) {
  throw std::invalid_argument(source + ": expectations[" + std::to_string(k) + "]: " + why);
}

std::string text_of(const json& e, const char* key, const std::string& source, std::size_t k,
                    bool required = true) {
  if (!e.contains(key)) {
    if (required) bad(source, k, std::string("lacks the key '") + key + "'");
    return "";
  }
  if (!e.at(key).is_string()) bad(source, k, std::string("'") + key + "' must be a string");
  return e.at(key).get<std::string>();
}

std::vector<double> numbers_of(const json& e, const char* key, const std::string& source,
                               std::size_t k) {
  const json& a = e.at(key);
  if (!a.is_array() || a.empty())
    bad(source, k, std::string("'") + key + "' must be a non-empty array of numbers");
  std::vector<double> v;
  for (const auto& x : a) {
    if (!x.is_number()) bad(source, k, std::string("'") + key + "' holds " + x.dump() + ", not a number");
    v.push_back(x.get<double>());
  }
  return v;
}

}  // namespace

std::filesystem::path gold_dir() {
  if (const char* env = std::getenv("FLUIDBED_GOLD_DIR"); env && *env) return env;
  return FLUIDBED_GOLD_SOURCE_DIR;
}

std::vector<ExpectationRow> parse_expectations(const std::string& text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const std::exception& e) {
    throw std::invalid_argument(source + " is not readable JSON (" + e.what() + ")");
  }
  if (!doc.is_object() || !doc.contains("expectations") || !doc.at("expectations").is_array())
    throw std::invalid_argument(source + ": needs an object with an array 'expectations'");
  static const std::set<std::string> keys{"suite", "owner", "quantity", "closure", "kind",
                                          "realisations", "range", "runs", "where", "why",
                                          "cause"};
  std::vector<ExpectationRow> rows;
  const json& list = doc.at("expectations");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const json& e = list[k];
    if (!e.is_object()) bad(source, k, "is not an object");
    for (const auto& [key, value] : e.items())
      if (!keys.count(key)) {
        std::string allowed;
        for (const auto& a : keys) allowed += (allowed.empty() ? "" : ", ") + a;
        bad(source, k, "unknown key '" + key + "'; allowed: " + allowed);
      }
    ExpectationRow row;
    row.suite = text_of(e, "suite", source, k);
    row.owner = text_of(e, "owner", source, k);
    const std::string quantity = text_of(e, "quantity", source, k);
    const std::string closure = text_of(e, "closure", source, k, false);
    const std::string kind = text_of(e, "kind", source, k);
    std::vector<double> reals;
    if (e.contains("realisations")) reals = numbers_of(e, "realisations", source, k);
    if (kind == "scatter") {
      if (reals.empty()) bad(source, k, "kind 'scatter' needs 'realisations'");
      if (e.contains("range")) bad(source, k, "kind 'scatter' takes its range from 'realisations', not 'range'");
      row.expectation = scatter_by_realisations(quantity, closure, reals,
                                                text_of(e, "runs", source, k),
                                                text_of(e, "where", source, k, false),
                                                text_of(e, "why", source, k));
    } else if (kind == "fail") {
      const std::string cause = text_of(e, "cause", source, k);
      if (!reals.empty() && e.contains("range"))
        bad(source, k, "kind 'fail' takes 'range' or 'realisations', not both");
      if (!reals.empty()) {
        row.expectation = bounded_by_realisations(quantity, closure, reals, cause);
      } else {
        if (!e.contains("range")) bad(source, k, "kind 'fail' needs 'range' or 'realisations'");
        const auto r = numbers_of(e, "range", source, k);
        if (r.size() != 2 || r[0] > r[1])
          bad(source, k, "'range' must be [low, high] with low <= high");
        row.expectation = bounded_failure(quantity, closure, r[0], r[1], cause);
      }
    } else {
      bad(source, k, "kind '" + kind + "' is not one of: scatter, fail");
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<Expectation> expectations_for(const std::string& suite, const std::string& owner) {
  static const std::vector<ExpectationRow> rows = [] {
    const auto path = gold_dir() / file_name;
    std::ifstream in(path);
    if (!in)
      throw std::invalid_argument("the suites' expectations file " + path.string() +
                                  " is not readable (set FLUIDBED_GOLD_DIR to the folder that "
                                  "holds it)");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_expectations(ss.str(), path.string());
  }();
  std::vector<Expectation> out;
  for (const auto& r : rows)
    if ((r.suite == suite || r.suite == "*") && r.owner == owner) out.push_back(r.expectation);
  return out;
}

}  // namespace fluidbed::verification
