// A step case started from its sibling's past (CaseSpec::shares_past_with: the run up to the
// step is the sibling's, left in its past/ folder) is bitwise the same case run from its start:
// the same time series byte for byte and the same records (reference: the shared-past contract
// of CaseSpec and CoupledRun::load_shared_past). Tolerance zero. A sibling whose inlet differs
// before the step is refused and the case runs from its start.
//
// The cases are the quick suite's glass-column (the 1D water column, 600 particles) stepped
// from 1.2 mm/s at 0.3 s instead of 5 s, 0.6 s in all, untimed (fill_margin 0), so that each
// runs in seconds: the donor steps to 1.5 mm/s, the sharer to 0.9 mm/s.
#include "fluidbed/verification/executor.hpp"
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

v::CaseSpec short_column(const std::string& name, double u1, double u2) {
  v::CaseSpec c;
  for (auto& q : v::suite_cases("quick"))
    if (q.name == "glass-column") c = q;
  REQUIRE(c.name == "glass-column");
  c.name = name;
  c.u1 = u1;
  c.u2 = u2;
  c.t_step = 0.3;
  c.duration = 0.6;
  c.steady_window = 0.1;
  c.fill_margin = 0;  // the times as written
  return c;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("shared past: a step started from its sibling's past is bitwise the whole run",
          "[shared-past]") {
  const fs::path base = fs::temp_directory_path() / "fluidbed-shared-past";
  fs::remove_all(base);
  v::CaseOptions o;
  auto donor = short_column("step-a", 1.2e-3, 1.5e-3);
  donor.leaves_past = true;
  auto sharer = short_column("step-b", 1.2e-3, 0.9e-3);
  sharer.shares_past_with = "step-a";

  const json donor_run = v::run_case(donor, (base / "cases" / "step-a").string(), o);
  const fs::path past = base / "cases" / "step-a" / "past";
  REQUIRE(fs::exists(past / "past.json"));
  json pj;
  std::ifstream(past / "past.json") >> pj;
  // The last sample before the step: at most one sampling interval before it, and half a fluid
  // step (a sample is taken at the fluid step nearest its time; the automatic interval varies).
  const double half_fluid_step = 0.5 * donor_run.at("run").at("coupling_interval_max").get<double>() *
                                 donor_run.at("run").at("dt").get<double>();
  CHECK(pj.at("t").get<double>() < donor.t_step);
  CHECK(pj.at("t").get<double>() > donor.t_step - donor.sample_interval - half_fluid_step - 1e-9);

  const json shared = v::run_case(sharer, (base / "cases" / "step-b").string(), o);
  REQUIRE(shared.at("run").contains("shared_past"));
  CHECK(shared.at("run").at("shared_past").at("case") == "step-a");

  auto whole_spec = sharer;
  whole_spec.shares_past_with.clear();
  const json whole = v::run_case(whole_spec, (base / "whole" / "step-b").string(), o);
  CHECK(!whole.at("run").contains("shared_past"));

  CHECK(slurp(base / "whole" / "step-b" / "timeseries.csv") ==
        slurp(base / "cases" / "step-b" / "timeseries.csv"));
  const auto& a = whole.at("records");
  const auto& b = shared.at("records");
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() > 0);
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO(a[k].at("quantity").get<std::string>());
    CHECK(a[k].at("measured").dump() == b[k].at("measured").dump());
  }
  CHECK(whole.at("run").at("particle_steps") == shared.at("run").at("particle_steps"));

  // Another velocity before the step: the past is not this case's, so it runs from its start.
  auto other = short_column("step-c", 1.3e-3, 0.9e-3);
  other.shares_past_with = "step-a";
  const json refused = v::run_case(other, (base / "cases" / "step-c").string(), o);
  CHECK(!refused.at("run").contains("shared_past"));
}

// A case whose packed bed comes from the suite's packing cache (CaseOptions::pack_cache) is
// bitwise the case that packed it: the same time series byte for byte (reference: CoupledRun's
// packed_from contract). Tolerance zero.
TEST_CASE("pack cache: a case on a cached bed is bitwise the case that packed it",
          "[pack-cache]") {
  const fs::path base = fs::temp_directory_path() / "fluidbed-pack-cache";
  fs::remove_all(base);
  v::CaseOptions o;
  o.pack_cache = (base / "pack-cache").string();
  const auto spec = short_column("step-a", 1.2e-3, 1.5e-3);
  const json packed = v::run_case(spec, (base / "packed").string(), o);
  CHECK(packed.at("run").at("packed_bed_from_cache") == false);
  REQUIRE(std::distance(fs::directory_iterator(base / "pack-cache"), fs::directory_iterator{}) == 1);
  const json cached = v::run_case(spec, (base / "cached").string(), o);
  CHECK(cached.at("run").at("packed_bed_from_cache") == true);
  CHECK(slurp(base / "packed" / "timeseries.csv") == slurp(base / "cached" / "timeseries.csv"));
  CHECK(packed.at("run").at("eps0") == cached.at("run").at("eps0"));
}

// Every case that shares a past names a case of its own suite that leaves one, run on the same
// scene and settings up to the step (the same scene, overrides, u1, step time, sampling and
// fill margin; a rain-down's packing inlet and drop time): else the sharer would always fall back to its whole run, silently slower.
TEST_CASE("shared past: every sharer's donor is in its suite and runs the same past",
          "[shared-past]") {
  int sharers = 0;
  for (const char* suite : {"quick", "paper", "rain-down-study"}) {
    const auto cases = v::suite_cases(suite);
    for (const auto& c : cases) {
      if (c.shares_past_with.empty()) continue;
      ++sharers;
      INFO(suite << ": " << c.name << " shares the past of " << c.shares_past_with);
      const v::CaseSpec* donor = nullptr;
      for (const auto& d : cases)
        if (d.name == c.shares_past_with) donor = &d;
      REQUIRE(donor != nullptr);
      CHECK(donor->leaves_past);
      CHECK(donor->kind == c.kind);
      CHECK(donor->scene == c.scene);
      CHECK(donor->sets == c.sets);
      CHECK(donor->u1 == c.u1);
      CHECK(donor->t_step == c.t_step);
      CHECK(donor->t_drop == c.t_drop);
      CHECK(donor->U_pack == c.U_pack);
      CHECK(donor->fit_group == c.fit_group);
      CHECK(donor->steady_window == c.steady_window);
      CHECK(donor->sample_interval == c.sample_interval);
      CHECK(donor->fill_margin == c.fill_margin);
      CHECK((donor->u2 != c.u2 || donor->U_over_umf != c.U_over_umf));
    }
  }
  // The steps of Fig. 2 (quick, paper: one each); the rain-downs after the first of each fit
  // (quick 3, paper 4, the study's groups 3 each).
  CHECK(sharers >= 2 + 3 + 4 + 3);
}

// The local pool holds a task that waits on another's file (CaseTask::after_file) until the
// file is there, and meanwhile starts the tasks behind it. The tasks are shell scripts (the
// pool runs any program): A writes its file after 0.5 s and ends after 1.5 s, B waits on it, C
// does not. Reference: the CaseTask contract (executor.hpp).
TEST_CASE("local pool: a task waiting on a file starts once it is there, others meanwhile",
          "[shared-past]") {
  const fs::path base = fs::temp_directory_path() / "fluidbed-pool-order";
  fs::remove_all(base);
  auto task = [&](const std::string& name, const std::string& script) {
    fs::create_directories(base / name);
    return v::CaseTask{name, base / name, {"-c", script + "; touch " + (base / name / "case.json").string()}, {}, {}};
  };
  const std::string file = (base / "A" / "past.json").string();
  std::vector<v::CaseTask> tasks{task("A", "sleep 0.5; touch " + file + "; sleep 1"),
                                 task("B", "test -f " + file), task("C", "sleep 0.2")};
  tasks[1].after_file = file;
  tasks[1].after_task = "A";
  std::vector<std::string> started;
  std::vector<std::string> ended;
  bool file_there_when_B_started = false;
  auto pool = v::local_executor("/bin/sh", 2);
  pool->run(
      tasks,
      [&](const std::string& name, const std::string&) {
        started.push_back(name);
        if (name == "B") file_there_when_B_started = fs::exists(file);
      },
      [&](const v::TaskEnd& e) {
        ended.push_back(e.name);
        CHECK(e.ok);  // B's script fails unless A's file was there
      },
      [] {});
  CHECK(started == std::vector<std::string>{"A", "C", "B"});
  CHECK(file_there_when_B_started);
  CHECK(ended.size() == 3);
}
