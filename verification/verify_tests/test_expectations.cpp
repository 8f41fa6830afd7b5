// The expectations of records (suites.hpp): a bounded expected failure's range from its
// realisations, and the regression rule that reads it. Reference: the definitions in
// suites.hpp (range [min - w/2, max + w/2], w = max - min; a record off its range is a
// regression, an expected failure that passes an improvement); the numbers are exact arithmetic.
#include "fluidbed/verification/suites.hpp"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace v = fluidbed::verification;
using nlohmann::json;

namespace {
json record(double measured, bool pass) {
  return json{{"quantity", "steady-voidage"}, {"measured", measured}, {"pass", pass},
              {"run", {{"closure", "difelice"}}}};
}
}  // namespace

TEST_CASE("widened_range widens the realisations by half their spread on each side", "[expect]") {
  const auto [lo, hi] = v::widened_range({0.6469, 0.6432});
  CHECK(lo == Approx(0.6432 - 0.5 * 0.0037).margin(1e-15));
  CHECK(hi == Approx(0.6469 + 0.5 * 0.0037).margin(1e-15));
  const auto one = v::widened_range({0.5});
  CHECK(one.first == 0.5);
  CHECK(one.second == 0.5);
  CHECK_THROWS_AS(v::widened_range({}), std::logic_error);
}

TEST_CASE("a bounded failure from realisations holds values inside its range, flags those off it",
          "[expect]") {
  const v::Expectation e =
      v::bounded_by_realisations("steady-voidage", "difelice", {0.529, 0.531}, "a tested cause");
  REQUIRE(e.range);
  CHECK(e.range->first == Approx(0.528));
  CHECK(e.range->second == Approx(0.532));
  CHECK_FALSE(e.pass);

  json inside = record(0.5295, false);
  REQUIRE(v::apply_expectation(e, inside));
  CHECK(inside.at("expected") == "fail");
  CHECK_FALSE(v::is_regression(inside));

  json off = record(0.5335, false);  // failing, and beyond the realisations' range
  v::apply_expectation(e, off);
  CHECK(v::is_regression(off));

  json improved = record(0.55, true);  // passes its tolerance: an improvement, not a regression
  v::apply_expectation(e, improved);
  CHECK_FALSE(v::is_regression(improved));

  json other = record(0.5295, false);  // another closure's run: the expectation does not apply
  other["run"]["closure"] = "beetstra";
  CHECK_FALSE(v::apply_expectation(e, other));
}

TEST_CASE("a scatter-limited record is held to its realisations' range, pass or fail", "[expect]") {
  const v::Expectation e = v::scatter_by_realisations("steady-voidage", "difelice", {0.5163, 0.5188},
                                                      "seeds 1 and 2 of difelice", "", "why");
  REQUIRE(e.range);
  CHECK(e.pass);
  CHECK(e.range->first == Approx(0.5163 - 0.5 * 0.0025));
  CHECK(e.range->second == Approx(0.5188 + 0.5 * 0.0025));

  json failing_inside = record(0.5163, false);
  v::apply_expectation(e, failing_inside);
  CHECK(failing_inside.at("expected") == "scatter");
  CHECK_FALSE(v::is_regression(failing_inside));

  json passing_outside = record(0.5227, true);  // a pass off the range is a drift: regression
  v::apply_expectation(e, passing_outside);
  CHECK(v::is_regression(passing_outside));
}

// The expectations file (verification/gold/expectations.json, expectations.hpp): its entries
// compose the same ranges and reasons as the helpers; bad entries are refused naming the key;
// every entry names a case of its suite (or an aggregate: <group>-fit, <group>-transition), a
// registered closure and a quantity.
#include "fluidbed/theory/drag.hpp"
#include "fluidbed/verification/expectations.hpp"

#include <set>

TEST_CASE("expectations file: entries compose ranges and reasons, bad entries are refused",
          "[expect]") {
  const auto rows = v::parse_expectations(R"J({"expectations": [
      {"suite": "quick", "owner": "c", "quantity": "q", "closure": "ergun", "kind": "scatter",
       "realisations": [1.0, 2.0], "runs": "seeds 1-2", "where": " (f.json)", "why": "W."},
      {"suite": "*", "owner": "g-fit", "quantity": "q", "closure": "difelice", "kind": "fail",
       "range": [0.2, 0.25], "cause": "a cause"}]})J",
                                          "t.json");
  REQUIRE(rows.size() == 2);
  const auto& s = rows[0].expectation;
  CHECK(s.pass);
  CHECK(s.range->first == Approx(0.5));  // [1, 2] widened by 0.5 on each side
  CHECK(s.range->second == Approx(2.5));
  CHECK(s.reason == v::scatter_by_realisations("q", "ergun", {1.0, 2.0}, "seeds 1-2", " (f.json)",
                                               "W.").reason);
  CHECK_FALSE(rows[1].expectation.pass);
  CHECK(rows[1].expectation.reason ==
        v::bounded_failure("q", "difelice", 0.2, 0.25, "a cause").reason);
  const std::string head = R"({"expectations": [{"suite": "quick", "owner": "c", "quantity": "q", )";
  struct Bad { const char* body; const char* needle; };
  for (const Bad b : {Bad{R"("kind": "scatter", "runs": "r", "why": "w"}]})", "needs 'realisations'"},
                      Bad{R"("kind": "fail", "cause": "c"}]})", "needs 'range' or 'realisations'"},
                      Bad{R"("kind": "fail", "range": [2, 1], "cause": "c"}]})", "low <= high"},
                      Bad{R"("kind": "maybe"}]})", "kind 'maybe' is not one of: scatter, fail"},
                      Bad{R"("kind": "fail", "range": [1, 2], "cause": "c", "seeds": 3}]})",
                          "unknown key 'seeds'"},
                      Bad{R"("kind": "fail", "range": [1, "x"], "cause": "c"}]})", "not a number"}}) {
    INFO(b.body);
    CHECK_THROWS_WITH(v::parse_expectations(head + b.body, "t.json"),
                      Catch::Contains("t.json: expectations[0]") && Catch::Contains(b.needle));
  }
  CHECK_THROWS_WITH(v::parse_expectations("{", "t.json"), Catch::Contains("not readable JSON"));
}

TEST_CASE("expectations file: every entry names a case of its suite, a closure, a quantity",
          "[expect]") {
  std::set<std::string> closures;
  for (const auto& c : fluidbed::theory::closure_list()) closures.insert(std::string(c.name));
  const std::set<std::string> suites{"quick", "paper", "trade", "extremes", "rain-down-study"};
  std::map<std::string, std::set<std::string>> cases;  // suite -> case names
  for (const auto& s : suites)
    for (const auto& c : v::suite_cases(s)) cases[s].insert(c.name);
  std::ifstream in(v::gold_dir() / "expectations.json");
  REQUIRE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  const auto rows = v::parse_expectations(ss.str(), "expectations.json");
  CHECK(rows.size() >= 1);
  auto ends_with = [](const std::string& s, const std::string& t) {
    return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
  };
  for (const auto& r : rows) {
    INFO(r.suite << " " << r.owner << " " << r.expectation.quantity << " " << r.expectation.closure);
    if (r.suite == "*")
      CHECK((ends_with(r.owner, "-fit") || ends_with(r.owner, "-transition")));
    else
      CHECK(cases[r.suite].count(r.owner) == 1);
    CHECK(closures.count(r.expectation.closure) == 1);
    CHECK_FALSE(r.expectation.quantity.empty());
  }
}
