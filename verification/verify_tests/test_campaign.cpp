// The campaign over realisations (campaign.hpp): --seeds parsing, the ensemble records of
// synthetic one-seed results and the regression rule on them. The numbers are hand-computed:
// t_0.975 with 1 and 2 degrees of freedom 12.7062 and 4.30265 (the t tables).
#include "fluidbed/verification/campaign.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace v = fluidbed::verification;
using json = nlohmann::json;
using Approx = Catch::Detail::Approx;

TEST_CASE("campaign: --seeds counts, ranges and lists; bad text refused naming the option",
          "[campaign]") {
  using S = std::vector<std::uint64_t>;
  CHECK(v::parse_seeds("3") == S{1, 2, 3});
  CHECK(v::parse_seeds("4-6") == S{4, 5, 6});
  CHECK(v::parse_seeds("1-3,7,10-11") == S{1, 2, 3, 7, 10, 11});
  CHECK(v::parse_seeds("0,4294967295") == S{0, 4294967295ULL});
  CHECK(v::parse_seeds("64").size() == 64);
  for (const char* bad : {"", "0", "65", "3-1", "a", "1,,2", "1-", "-3", "1,1", "1-3,2",
                          "4294967296", "1-100", "2.5", " 3"}) {
    INFO(bad);
    CHECK_THROWS_WITH(v::parse_seeds(bad), Catch::Contains("--seeds") &&
                                               Catch::Contains("allowed: a count N"));
  }
  CHECK(v::seed_folder(7) == "seed-7");
}

namespace {

json record(const std::string& name, const char* kind, double measured, double theory,
            double tol, const char* expected = "pass") {
  json r{{"name", name}, {"case", "c"}, {"scenario", "s"}, {"quantity", "q"},
         {"error_kind", kind}, {"measured", measured}, {"theory", theory},
         {"tolerance", tol}, {"expected", expected}, {"wall_s", 1.0}};
  const double err = std::string(kind) == "relative" ? std::abs(measured - theory) / theory
                                                     : std::abs(measured - theory);
  r["error"] = err;
  r["pass"] = std::string(kind) == "upper-bound" ? measured < theory : err <= tol;
  return r;
}

json results(std::vector<json> cases) { return {{"suite", "quick"}, {"cases", cases}}; }

}  // namespace

TEST_CASE("campaign: ensemble records from one-seed results", "[campaign]") {
  // Three seeds. "a": relative, theory 1.00/1.02/0.98 (each seed its own), measured
  // 1.01/1.03/0.99: deviations 0.01, 0.0098039, 0.0102041, mean 0.0100027, sd 2.0e-4,
  // half-width 4.30265 x 2.0e-4 / sqrt(3) = 5.0e-4: inside +-0.02, pass.
  // "b": absolute, deviations 0.01, 0.03, 0.02 against tolerance 0.02: mean on the limit,
  // undecided with no n. "c": an upper bound 2, deviations -1, -1.1, -0.9: mean -1 +- 0.25,
  // pass.
  // "d": a record without a measured value at one seed: verdict from the pass flags.
  std::vector<std::pair<std::uint64_t, json>> per_seed;
  const double ma[] = {1.01, 1.03, 0.99}, ta[] = {1.00, 1.02, 0.98};
  const double mb[] = {0.51, 0.53, 0.52};
  const double mc[] = {1.0, 0.9, 1.1};
  for (int k = 0; k < 3; ++k) {
    json d = record("d", "absolute", 1.0, 1.0, 0.1);
    if (k == 1) {
      d["measured"] = nullptr;
      d["pass"] = false;
    }
    per_seed.emplace_back(k + 1, results({record("a", "relative", ma[k], ta[k], 0.02),
                                          record("b", "absolute", mb[k], 0.5, 0.02),
                                          record("c", "upper-bound", mc[k], 2.0, 0.0), d}));
  }
  const auto recs = v::ensemble_records(per_seed);
  REQUIRE(recs.size() == 4);
  const json& a = recs[0];
  CHECK(a.at("name") == "a");
  CHECK(a.at("ensemble").at("n") == 3);
  CHECK(a.at("ensemble").at("seeds") == json::array({1, 2, 3}));
  const double d1 = 0.01, d2 = 0.01 / 1.02, d3 = 0.01 / 0.98;
  const double mean = (d1 + d2 + d3) / 3;
  const double sd = std::sqrt(((d1 - mean) * (d1 - mean) + (d2 - mean) * (d2 - mean) +
                               (d3 - mean) * (d3 - mean)) / 2);
  CHECK(a.at("ensemble").at("deviation").at("mean").get<double>() == Approx(mean));
  CHECK(a.at("ensemble").at("deviation").at("sd").get<double>() == Approx(sd));
  CHECK(a.at("ensemble").at("deviation").at("half_width").get<double>() ==
        Approx(4.30265 * sd / std::sqrt(3.0)).epsilon(1e-5));
  CHECK(a.at("measured").get<double>() == Approx((1.01 + 1.03 + 0.99) / 3));
  CHECK(a.at("theory").get<double>() == Approx(1.0));
  CHECK(a.at("verdict") == "pass");
  CHECK(a.at("pass") == true);
  CHECK(a.at("wall_s").get<double>() == Approx(3.0));
  CHECK(recs[1].at("verdict") == "undecided");
  CHECK(recs[1].at("ensemble").at("n_to_decide") == -1);
  CHECK(recs[2].at("verdict") == "pass");
  CHECK(recs[3].at("verdict") == "undecided");  // pass, no value, pass
  CHECK(recs[3].at("ensemble").at("passes") == json::array({true, false, true}));
  // The regression rule: an expected pass is one only where its verdict is fail.
  CHECK_FALSE(v::is_ensemble_regression(recs[1]));
  json failing = recs[0];
  failing["verdict"] = "fail";
  CHECK(v::is_ensemble_regression(failing));
  // An expected failure: its mean must stay in its range unless it now passes.
  json bounded = recs[1];
  bounded["expected"] = "fail";
  bounded["expected_range"] = {0.50, 0.54};
  CHECK_FALSE(v::is_ensemble_regression(bounded));
  bounded["expected_range"] = {0.53, 0.54};
  CHECK(v::is_ensemble_regression(bounded));
  bounded["verdict"] = "pass";
  CHECK_FALSE(v::is_ensemble_regression(bounded));  // an improvement
}
