// A suite case stopped mid-run and resumed is bitwise the uninterrupted case: the same time
// series and the same records (reference: run_case's resume contract, suites.hpp; the run's
// checkpoint, CoupledRun::save_checkpoint). Tolerance zero: the files are compared byte for
// byte and the measured values with ==.
//
// The case is the quick suite's curve-glass (the 1D water column), its rising levels held
// 0.06 s and its falling ones timed to the bed with fill_margin 0.1 (timed_curve: about 0.2 s
// where the suite's 1.25 gives 2.4 s), so that it runs in seconds, about 1.2 s simulated. Its
// inlet levels are set from the packed bed by the run (DriveHooks::inlet_from_bed) and its
// schedule is timed to that bed: the resume takes both from the checkpoint, not again.
#include "fluidbed/verification/suites.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace v = fluidbed::verification;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

v::CaseSpec quick_case(const std::string& name) {
  for (auto& c : v::suite_cases("quick"))
    if (c.name == name) return c;
  FAIL("no quick case " << name);
  return {};
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json check_resume(const v::CaseSpec& spec, double stop_at) {
  const fs::path base = fs::temp_directory_path() / ("fluidbed-suite-resume-" + spec.name);
  fs::remove_all(base);
  v::CaseOptions o;
  o.checkpoint_every_s = 1e6;  // checkpoints on: only the one stop_at forces
  const json whole = v::run_case(spec, (base / "whole").string(), o);
  v::CaseOptions stop = o;
  stop.stop_at = stop_at;
  REQUIRE_THROWS_AS(v::run_case(spec, (base / "resumed").string(), stop), v::CaseInterrupted);
  REQUIRE(fs::exists(base / "resumed" / "checkpoint" / "run.ckpt"));
  const json resumed = v::run_case(spec, (base / "resumed").string(), o);
  CHECK(resumed.at("run").at("resumed_from").get<double>() >= stop_at - 1e-9);
  CHECK(resumed.at("schedule") == whole.at("schedule"));
  CHECK(slurp(base / "whole" / "timeseries.csv") == slurp(base / "resumed" / "timeseries.csv"));
  CHECK(slurp(base / "whole" / "fields.csv") == slurp(base / "resumed" / "fields.csv"));
  const auto& a = whole.at("records");
  const auto& b = resumed.at("records");
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() > 0);
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO(a[k].at("quantity").get<std::string>());
    CHECK(a[k].at("measured") == b[k].at("measured"));
  }
  // the folders stay (in the temporary directory, replaced by the next run) to look at
  return whole;
}

}  // namespace

TEST_CASE("suite resume: curve-glass stopped in its third level is bitwise the whole run",
          "[resume]") {
  auto spec = quick_case("curve-glass");
  spec.hold = 0.06;
  spec.hold_down = 0.06;
  spec.fill_margin = 0.1;  // the suite's 1.25 times the falling levels to 2.4 s (a 10 s run)
  spec.duration = spec.hold * double(spec.curve_up.size()) +
                  spec.hold_down * double(spec.curve_down.size());
  const json whole = check_resume(spec, 0.15);  // 0.15 s: in the third rising level
  // The timed path ran: the falling levels were lengthened from the bed (not the spec's 0.06),
  // yet the run stays short.
  const double hold_down = whole.at("schedule").at("hold_down").get<double>();
  CHECK(hold_down > spec.hold_down);
  CHECK(whole.at("schedule").at("duration").get<double>() < 2.0);
}
