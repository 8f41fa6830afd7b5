// trade_table (suites.hpp): each run's error against the PBM and against the finest run of its
// knob's sweep, on synthetic case files whose numbers are chosen so that every expected value
// is exact arithmetic (reference: the definitions in suites.hpp / suites/README.md).
#include "fluidbed/verification/suites.hpp"
#include "fluidbed/solver/dem/system.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

namespace v = fluidbed::verification;
using json = nlohmann::json;

namespace {

v::CaseSpec spec(const std::string& name, const std::string& knob, const std::string& value,
                 std::vector<std::string> finest_for) {
  v::CaseSpec c;
  c.name = name;
  c.trade = v::TradeInfo{"g", knob, value, std::nullopt, {{"q", "g-q"}}, std::move(finest_for)};
  return c;
}

json case_json(double measured, double theory, double wall) {
  return json{{"records", json::array({json{{"quantity", "q"}, {"measured", measured},
                                            {"theory", theory}, {"unit", "-"}}})},
              {"run", json{{"wall_s", wall}, {"dt", 1e-6}, {"E", 1e7}, {"coupling_interval", 10},
                           {"grid", {1, 10}}, {"voidage_method", "exact"}, {"particles", 100},
                           {"particle_steps", 1e6}}}};
}

const json* find(const json& table, const std::string& c, const std::string& knob) {
  for (const auto& e : table)
    if (e.at("case") == c && e.at("knob") == knob) return &e;
  return nullptr;
}

}  // namespace

TEST_CASE("failure outcome: invalid_argument is a refusal, an Instability a stop, else an error", "[trade]") {
  CHECK(std::string(v::failure_outcome(std::invalid_argument("dem.dt = 1 s"))) == "refused");
  CHECK(std::string(v::failure_outcome(fluidbed::dem::DemInstability("dem: unstable run"))) ==
        "stopped");
  CHECK(std::string(v::failure_outcome(fluidbed::Instability("fluid: unstable run"))) == "stopped");
  // a bug is not an outcome: a JSON or range error must not satisfy an expected "stopped"
  CHECK(std::string(v::failure_outcome(std::runtime_error("json: key not found"))) == "error");
  CHECK(std::string(v::failure_outcome(std::out_of_range("vector::at"))) == "error");
}

TEST_CASE("trade table: errors against the finest run of each knob and against the PBM",
          "[trade]") {
  // base 0.50; dt: fine 0.40 (finest), coarse refused; voidage_method: kernel 0.55, the base
  // is the finest of that knob. PBM theory 0.40 everywhere.
  const std::vector<v::CaseSpec> specs{spec("base", "base", "base", {"voidage_method"}),
                                       spec("dt-fine", "dt", "1e-7 s", {"dt"}),
                                       spec("dt-coarse", "dt", "1e-5 s", {}),
                                       spec("kernel", "voidage_method", "kernel", {})};
  const std::map<std::string, json> cases{{"base", case_json(0.50, 0.40, 10)},
                                          {"dt-fine", case_json(0.40, 0.40, 40)},
                                          {"kernel", case_json(0.55, 0.40, 9)}};
  const std::map<std::string, json> failures{
      {"dt-coarse", json{{"outcome", "refused"},
                         {"message", "dem.dt = 1e-05 s is beyond the limit"}}}};
  const json t = v::trade_table(specs, cases, failures);
  // base once per knob, each variant once: 2 (dt sweep) + 1 (refused) + 2 (voidage sweep)
  REQUIRE(t.size() == 5);

  const json* base_dt = find(t, "base", "dt");
  REQUIRE(base_dt);
  CHECK(base_dt->at("is_base").get<bool>());
  CHECK(base_dt->at("reference_case") == "dt-fine");
  CHECK(base_dt->at("error_finest").get<double>() == Approx(0.25).epsilon(1e-12));  // 0.5/0.4-1
  CHECK(base_dt->at("error_pbm").get<double>() == Approx(0.25).epsilon(1e-12));
  CHECK(base_dt->at("wall_s").get<double>() == 10);

  const json* fine = find(t, "dt-fine", "dt");
  REQUIRE(fine);
  CHECK(fine->at("is_finest").get<bool>());
  CHECK(fine->at("error_finest").get<double>() == 0.0);

  const json* coarse = find(t, "dt-coarse", "dt");
  REQUIRE(coarse);
  CHECK(coarse->at("outcome") == "refused");
  CHECK(coarse->at("measured").is_null());
  CHECK(coarse->at("message") == "dem.dt = 1e-05 s is beyond the limit");

  const json* base_vm = find(t, "base", "voidage_method");
  REQUIRE(base_vm);
  CHECK(base_vm->at("is_finest").get<bool>());
  CHECK(base_vm->at("error_finest").get<double>() == 0.0);
  const json* kernel = find(t, "kernel", "voidage_method");
  REQUIRE(kernel);
  CHECK(kernel->at("error_finest").get<double>() == Approx(0.1).epsilon(1e-12));  // 0.55/0.5-1
  CHECK(kernel->at("error_pbm").get<double>() == Approx(0.375).epsilon(1e-12));   // 0.55/0.4-1
  CHECK(kernel->at("base") == "g-q");

  // error_estimate: |own knob's error| + the base run's errors of the other knobs.
  CHECK(base_dt->at("error_estimate").get<double>() == Approx(0.25).epsilon(1e-12));  // 0.25 + 0
  CHECK(base_vm->at("error_estimate").get<double>() == Approx(0.25).epsilon(1e-12));
  CHECK(fine->at("error_estimate").get<double>() == Approx(0.0).margin(1e-15));  // 0 + 0 (vm)
  CHECK(kernel->at("error_estimate").get<double>() == Approx(0.35).epsilon(1e-12));  // 0.1 + 0.25
}
