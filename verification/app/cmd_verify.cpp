// `fluidbed verify --suite quick|paper --out DIR [--closure NAME]`: runs the suite's cases as
// coupled DEM-CFD runs, each in its own process (one core each, --jobs at a time), scores them
// against the PBM and writes DIR/results.json (records) with DIR/cases/<case>/ (time series,
// voidage fields, case.json, log.txt). Exit status: 0 when every record has its expected outcome,
// 1 when one does not, 2 when a case failed to run.
#include "fluidbed/solver/version.hpp"
#include "subcommand.hpp"
#include "fluidbed/solver/parallel.hpp"
#include "theory_json.hpp"

#include "fluidbed/solver/scene.hpp"
#include "fluidbed/theory/drag.hpp"

#include "fluidbed/verification/campaign.hpp"
#include "fluidbed/verification/executor.hpp"
#include "fluidbed/verification/suites.hpp"

#include <nlohmann/json.hpp>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <memory>
#include <string>
#include <thread>
#include <vector>



namespace fluidbed::app {

namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;
namespace v = fluidbed::verification;

struct VerifyOptions {
  std::string suite = "quick";
  std::string out;
  std::string closure;
  std::string only_case;   // internal: run this one case in this process
  std::vector<std::string> select;  // run only these cases
  std::vector<std::string> sets;    // KEY=VALUE applied to every case's scene after its own
  int jobs = 0;
  double checkpoint_every = -1;
  bool resume = false;
  bool list = false;
  bool rescore = false;
  std::string pack_cache;      // a case process: the suite's packing cache (case_args)
  bool no_pack_cache = false;  // --no-pack-cache: every case packs its own bed
  std::string seeds_text;          // --seeds: the realisations (campaign.hpp)
  bool seeds_given = false;        // --seeds given (an empty text is refused, not ignored)
  std::string executor = "local";   // local | slurm
  v::SlurmOptions slurm;            // --partition, --time, --mem, --account, --sbatch-arg, --poll
};

std::string tail_of(const fs::path& p, std::size_t n = 600) {
  std::ifstream f(p);
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return s.size() > n ? s.substr(s.size() - n) : s;
}

std::string last_line_with(const fs::path& p, const std::string& key) {
  std::ifstream f(p);
  std::string line, last;
  while (std::getline(f, line))
    if (line.find(key) != std::string::npos) last = line;
  return last;
}

/// The current time as ISO 8601 UTC, to the second.
std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

int run_one(const VerifyOptions& o) {
  fluidbed::parallel::set_max_threads(1);
  for (v::CaseSpec c : v::suite_cases(o.suite))
    if (c.name == o.only_case) {
      c.sets.insert(c.sets.end(), o.sets.begin(), o.sets.end());
      v::CaseOptions co;
      co.closure = o.closure;
      co.verbose = true;
      co.checkpoint_every_s = o.checkpoint_every;
      co.pack_cache = o.pack_cache;
      co.rescore = o.rescore;
      json r;
      try {
        r = v::run_case(c, o.out, co);
      } catch (const std::exception& e) {
        // How the case ended, for the parent (the trade table): refused or stopped.
        std::ofstream(fs::path(o.out) / "failure.json")
            << json{{"outcome", v::failure_outcome(e)}, {"message", e.what()}}.dump(2) << '\n';
        throw;
      }
      auto num = [](const json& j) { return j.is_number() ? j.get<double>() : NAN; };
      for (const auto& rec : r.at("records"))
        std::printf("[record] %s: measured %.6g, theory %.6g, error %.3g (tol %.3g) %s\n",
                    rec.at("name").get<std::string>().c_str(), num(rec.at("measured")),
                    num(rec.at("theory")), num(rec.at("error")), num(rec.at("tolerance")),
                    rec.at("pass").get<bool>() ? "PASS" : "FAIL");
      return 0;
    }
  std::fprintf(stderr, "fluidbed verify: no case '%s' in suite %s\n", o.only_case.c_str(),
               o.suite.c_str());
  return 2;
}

/// The arguments of one case's process (after the program name).
std::vector<std::string> case_args(const VerifyOptions& o, const std::string& name,
                                   const fs::path& dir) {
  std::vector<std::string> args{"verify", "--suite", o.suite, "--case", name,
                                "--out", fs::absolute(dir).string(), "--checkpoint-every",
                                std::to_string(o.checkpoint_every)};
  if (o.rescore) args.push_back("--rescore");
  // The suite's packing cache: cases that pack the same bed (the same packing keys and seed)
  // pack it once. Not in the trade study, whose costs are each run's whole wall time.
  if (o.suite != "trade" && !o.no_pack_cache) {
    args.push_back("--pack-cache");
    args.push_back(fs::absolute(fs::path(o.out) / "pack-cache").string());
  }
  for (const auto& a : o.sets) {
    args.push_back("--set");
    args.push_back(a);
  }
  if (!o.closure.empty()) {
    args.push_back("--closure");
    args.push_back(o.closure);
  }
  return args;
}

/// DIR/theory/<scene>.json: the PBM of each scene the runs used, on the runs' closure, at the
/// mean packed voidage of that scene's runs, with its curves (the report's theory lines). Where
/// a scene has steady-bed (regime) runs, only theirs: the beds of Figs. 1 and 3, not a
/// rain-down's plug or a 1D column packed otherwise (records use their own run's eps0).
void write_theory(const fs::path& out, const json& runs, const std::string& closure,
                  const std::set<std::string>& regime_cases) {
  constexpr int curve_points = 200;
  std::map<std::string, std::pair<double, int>> eps0;  // scene -> (sum, count)
  std::map<std::string, std::string> closures;
  std::set<std::string> scenes_with_regime;
  for (const auto& [name, run] : runs.items())
    if (regime_cases.count(name) && run.contains("scene"))
      scenes_with_regime.insert(run.at("scene").get<std::string>());
  for (const auto& [name, run] : runs.items()) {
    if (!run.contains("scene") || !run.contains("eps0")) continue;
    if (scenes_with_regime.count(run.at("scene").get<std::string>()) && !regime_cases.count(name))
      continue;
    auto& e = eps0[run.at("scene").get<std::string>()];
    e.first += run.at("eps0").get<double>();
    ++e.second;
    closures[run.at("scene").get<std::string>()] = run.at("closure").get<std::string>();
  }
  if (eps0.empty()) return;
  fs::create_directories(out / "theory");
  for (const auto& [scene_name, e] : eps0) {
    const auto s = scene::Scene::named(scene_name);
    const theory::Material m = scene::material(s.config());
    auto j = theory_json(m, "scene " + scene_name,
                         closure.empty() ? closures[scene_name] : closure, e.first / e.second,
                         curve_points);
    j["eps0_source"] = "mean packed voidage of the " + std::to_string(e.second) +
                       (scenes_with_regime.count(scene_name) ? " steady-bed (regime) runs"
                                                             : " runs") +
                       " of this scene in the suite";
    std::ofstream(out / "theory" / (scene_name + ".json")) << j.dump(2) << '\n';
  }
}

/// Largest --jobs (cases at a time).
constexpr int max_jobs = 1024;

/// Prints one realisation's results: its table of records (`table`) and its summary line.
void print_realisation(const json& res, const v::Realisation& real, bool table) {
  const json& records = res.at("cases");
  const int passed = res.at("passed").get<int>(), mismatches = res.at("unexpected_outcomes").get<int>();
  const int improvements = res.at("improvements").get<int>();
  const int failures_to_run = res.at("cases_failed_to_run").get<int>();
  const fs::path out = real.out;
  if (table) {
    std::printf("\n%-52s %12s %12s %8s %8s %s\n", "record", "measured", "theory", "error", "tol", "");
    for (const auto& r : records) {
      auto num = [&](const char* k) { return r.at(k).is_number() ? r.at(k).get<double>() : NAN; };
      const std::string expected = r.at("expected").get<std::string>();
      const char* note = expected == "info"                       ? " (informational: not scored)"
                         : expected == "fail" && v::is_regression(r) ? " (OFF its expected-fail range)"
                         : expected == "fail"                        ? " (expected fail, within its range)"
                         : expected != "scatter"                     ? ""
                         : v::is_regression(r)                       ? " (OFF its scatter range)"
                                                    : " (scatter-limited: within its range)";
      std::printf("%-52s %12.5g %12.5g %8.3g %8.3g %s%s\n", r.at("name").get<std::string>().c_str(),
                  num("measured"), num("theory"), num("error"), num("tolerance"),
                  r.at("pass").get<bool>() ? "pass" : "FAIL", note);
    }
  }
  const std::string label =
      real.seed ? "one realisation, particles.seed=" + std::to_string(*real.seed)
                : std::string("one realisation");
  const std::string who = real.prefix.empty() ? "" : real.prefix.substr(0, real.prefix.size() - 1) + ": ";
  std::printf("[verify] %s%d of %zu records pass, %d regressions, %d expected failures now "
              "pass, %d cases failed to run (%s); %.0f s wall; %s\n",
              who.c_str(), passed, records.size(), mismatches, improvements,
              failures_to_run, label.c_str(), res.at("wall_s").get<double>(),
              (out / "results.json").c_str());
}

/// The confidence of the ensembles' intervals.
constexpr double ensemble_confidence = 0.95;

/// Prints a --seeds run's ensemble (v::ensemble_results): every record with its mean, interval
/// and verdict, and the summary line.
void print_ensemble(const json& res, const fs::path& rj) {
  const json& records = res.at("cases");
  const json& seeds = res.at("seeds");
  const std::size_t n_seeds = seeds.size();
  const int passed = res.at("passed").get<int>(), failed = res.at("failed").get<int>();
  const int undecided = res.at("undecided").get<int>();
  const int regressions = res.at("unexpected_outcomes").get<int>();
  const int improvements = res.at("improvements").get<int>();
  const double confidence = res.at("confidence").get<double>();

  std::printf("\n%zu realisations (particles.seed %s), each record's deviation from theory d "
              "(relative records: (m - t)/|t|) as its mean +- the %.0f %% interval:\n",
              n_seeds, seeds.dump().c_str(), 100 * confidence);
  std::printf("%-50s %3s %12s %12s %21s %8s %s\n", "record", "n", "mean", "theory", "d +- interval",
              "tol", "verdict");
  for (const auto& r : records) {
    auto num = [&](const json& j) { return j.is_number() ? j.get<double>() : NAN; };
    const json& e = r.at("ensemble");
    const json d = e.value("deviation", json::object());
    char dev[64];
    std::snprintf(dev, sizeof dev, "%+.3g +- %.2g", num(d.value("mean", json())),
                  num(d.value("half_width", json())));
    const std::string verdict = r.at("verdict").get<std::string>();
    std::string note;
    const int n_decide = e.at("n_to_decide").get<int>();
    if (verdict == "undecided")
      note = n_decide > 0 ? " (needs more realisations: about " + std::to_string(n_decide) + ")"
                          : " (needs more realisations: the mean sits on the limit)";
    if (v::is_ensemble_regression(r)) note += " REGRESSION";
    else if (r.value("expected", std::string()) == "fail") note += " (expected fail)";
    std::printf("%-50s %3d %12.5g %12.5g %21s %8.3g %s%s\n", r.at("name").get<std::string>().c_str(),
                e.at("n").get<int>(), num(r.value("measured", json())),
                num(r.value("theory", json())), dev, num(r.value("tolerance", json())),
                verdict.c_str(), note.c_str());
  }
  std::printf("[verify] %zu records over %zu realisations: %d pass, %d fail, %d undecided; %d "
              "regressions, %d expected failures now pass; %.0f s wall; %s\n",
              records.size(), n_seeds, passed, failed, undecided, regressions,
              improvements, res.at("wall_s").get<double>(), rj.c_str());
}


int run_suite(const VerifyOptions& o) {
  const auto cases = v::suite_cases(o.suite);
  if (o.list) {
    for (const auto& c : cases) std::printf("%-28s %s\n", c.name.c_str(), c.doc.c_str());
    return 0;
  }
  if (o.out.empty()) throw std::invalid_argument("fluidbed verify: --out DIR is required");
  // Every option checked before any case starts.
  if (o.jobs < 0 || o.jobs > max_jobs)
    throw std::invalid_argument("fluidbed verify: --jobs = " + std::to_string(o.jobs) +
                                " is outside the allowed range [0, " + std::to_string(max_jobs) +
                                "] (0: the number of cores)");
  for (const auto& name : o.select)
    if (std::none_of(cases.begin(), cases.end(), [&](const auto& c) { return c.name == name; })) {
      std::string known;
      for (const auto& c : cases) known += (known.empty() ? "" : ", ") + c.name;
      throw std::invalid_argument("fluidbed verify: --only " + name + ": no such case in suite " +
                                  o.suite + "; its cases: " + known);
    }
  if (!o.closure.empty()) {
    bool known = false;
    std::string names;
    for (const auto& c : theory::closure_list()) {
      known = known || c.name == o.closure;
      names += (names.empty() ? "" : ", ") + std::string(c.name);
    }
    if (!known)
      throw std::invalid_argument("fluidbed verify: --closure " + o.closure +
                                  " is not a registered closure; allowed: " + names);
  }
  for (const auto& c : cases) {  // each --set on each selected case's scene, as the case will
    if (!o.select.empty() && std::find(o.select.begin(), o.select.end(), c.name) == o.select.end())
      continue;
    if (o.sets.empty()) break;
    scene::Scene s = scene::Scene::named(c.scene);
    try {
      for (const auto& a : c.sets) s.set(a);
    } catch (const std::exception&) {
      continue;  // a case that is refused by its own settings (extremes): its outcome to score
    }
    v::CaseSpec with_user = c;  // the case parameters (--set case.U_pack=...), checked per case
    with_user.sets = o.sets;
    try {
      (void)v::with_case_sets(with_user);
    } catch (const std::exception& e) {
      throw std::invalid_argument("fluidbed verify: case " + c.name + ": " + e.what());
    }
    for (const auto& a : o.sets) {
      if (v::is_case_set(a)) continue;
      try {
        s.set(a);
      } catch (const std::exception& e) {
        throw std::invalid_argument("fluidbed verify: --set " + a + " (case " + c.name +
                                    "): " + e.what());
      }
    }
  }
  // The realisations: one (the scene's seed, or --set's) into OUT itself; with --seeds, each
  // seed into OUT/seed-<s>/ with particles.seed=<s> after the other --set arguments.
  const v::CampaignOptions copt{o.suite, o.closure, o.select, o.rescore, o.resume};
  std::vector<v::Realisation> reals;
  if (!o.seeds_given) {
    reals.push_back({std::nullopt, o.out, o.sets, "", nullptr});
  } else {
    const auto seeds = v::parse_seeds(o.seeds_text);
    for (const auto& a : o.sets)
      if (a.rfind("particles.seed=", 0) == 0)
        throw std::invalid_argument("fluidbed verify: --set " + a + " with --seeds " +
                                    o.seeds_text + ": give the seeds in one of them");
    for (const auto s : seeds) {
      v::Realisation r{s, o.out, o.sets, "", nullptr};
      r.sets.push_back("particles.seed=" + std::to_string(s));
      if (seeds.size() > 1) {
        r.out = (fs::path(o.out) / v::seed_folder(s)).string();
        r.prefix = v::seed_folder(s) + "/";
      }
      reals.push_back(std::move(r));
    }
  }
  const bool ensemble = reals.size() > 1;
  for (auto& r : reals) r.earlier_campaign = v::earlier_campaign_in(copt, r.out);
  if (ensemble) (void)v::earlier_campaign_in(copt, o.out);  // its own results.json: the same suite
  const fs::path out = o.out;
  // Local cases run the running binary itself (/proc/self/exe: the same file even if it is
  // rebuilt meanwhile); Slurm tasks a copy of it in OUT/slurm/.
  const fs::path self = "/proc/self/exe";
  std::unique_ptr<v::Executor> executor;
  int jobs = 0;
  if (o.executor == "slurm") {
    v::SlurmOptions so = o.slurm;
    so.program = self;
    so.resume = o.resume;
    so.out = fs::absolute(out);
    so.job_name = "fluidbed-" + o.suite;
    so.max_parallel = o.jobs;
    executor = v::slurm_executor(so);  // checks its options before anything runs
    jobs = o.jobs;
  } else {
    jobs = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    executor = v::local_executor(self, jobs);
  }
  VerifyOptions co = o;
  if (co.checkpoint_every < 0) co.checkpoint_every = o.suite == "paper" ? 600.0 : 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string started_utc = utc_now();
  auto selected = [&](const v::CaseSpec& c) {
    return o.select.empty() || std::find(o.select.begin(), o.select.end(), c.name) != o.select.end();
  };
  std::vector<v::CaseTask> tasks;
  std::map<std::string, fs::path> task_dir;  // task name -> its case folder
  for (const auto& r : reals) {
    const fs::path rout = r.out;
    fs::create_directories(rout / "cases");
    std::vector<const v::CaseSpec*> todo;
    for (const auto& c : cases) {
      if (!selected(c)) continue;
      const fs::path cj = rout / "cases" / c.name / "case.json";
      if (o.rescore && !fs::exists(cj)) continue;
      if (o.resume && fs::exists(cj)) {
        std::printf("[verify] %s%s: done earlier (resume), kept\n", r.prefix.c_str(), c.name.c_str());
        continue;
      }
      todo.push_back(&c);
    }
    {
      std::vector<std::string> names;
      for (const auto* c : todo) names.push_back(r.prefix + c->name);
      executor->before_start(names);  // may refuse (Slurm tasks of an earlier run still live)
    }
    // A fresh run packs afresh: a cached bed is keyed by the commit, not by a changed working
    // tree (a --resume keeps the cache with the checkpoints).
    if (!o.resume && !o.rescore) fs::remove_all(rout / "pack-cache");
    for (const auto* c : todo) {
      const fs::path dir = rout / "cases" / c->name;
      if (!o.rescore) {
        fs::remove(dir / "case.json");
        fs::remove(dir / "failure.json");
      }
      if (!o.resume && !o.rescore) {  // a fresh run: no checkpoint of an earlier one is kept
        for (const char* f : {"case_state.json", "packed.ckpt", "packed.json", "checkpoint.json",
                              "checkpoint.bin"})
          fs::remove(dir / f);
        fs::remove_all(dir / "checkpoint");
        fs::remove_all(dir / "past");  // the past left for the cases that share it
        fs::remove_all(dir / "past.tmp");
      }
    }
    VerifyOptions ro = co;
    ro.out = r.out;
    ro.sets = r.sets;
    for (const auto* c : todo) {
      const fs::path dir = rout / "cases" / c->name;
      fs::create_directories(dir);
      v::CaseTask t{r.prefix + c->name, dir, case_args(ro, c->name, dir), {}, {}};
      if (!c->shares_past_with.empty()) {  // after the past it shares is there (the local pool)
        t.after_task = r.prefix + c->shares_past_with;
        t.after_file = rout / "cases" / c->shares_past_with / "past" / "past.json";
      }
      task_dir[t.name] = dir;
      tasks.push_back(std::move(t));
    }
  }
  std::printf("[verify] suite %s: %zu cases to run%s, %s, output %s\n", o.suite.c_str(),
              tasks.size(),
              ensemble ? (" (" + std::to_string(reals.size()) + " realisations)").c_str() : "",
              executor->describe().c_str(), out.c_str());
  std::fflush(stdout);
  v::Ended ended;
  std::vector<std::string> running;
  executor->run(
      tasks,
      [&](const std::string& name, const std::string& id) {
        running.push_back(name);
        std::printf("[verify] started %s (%s)\n", name.c_str(), id.c_str());
        std::fflush(stdout);
      },
      [&](const v::TaskEnd& e) {
        running.erase(std::remove(running.begin(), running.end(), e.name), running.end());
        if (!e.ok) {
          ++ended.failures_to_run;
          ended.errors[e.name] = tail_of(task_dir[e.name] / "log.txt");
          const fs::path fj = task_dir[e.name] / "failure.json";
          if (fs::exists(fj)) std::ifstream(fj) >> ended.failures[e.name];
        }
        std::printf("[verify] finished %s in %.0f s: %s\n", e.name.c_str(), e.wall_s,
                    e.ok ? "ok" : ("FAILED TO RUN (" + e.state + "; see its log.txt)").c_str());
        std::fflush(stdout);
      },
      [&] {
        for (const auto& name : running) {
          const auto line = last_line_with(task_dir[name] / "log.txt", "[progress]");
          if (!line.empty()) std::printf("%s\n", line.c_str());
        }
        std::fflush(stdout);
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const v::Invocation inv{wall, jobs, executor->name(), started_utc};
  std::set<std::string> regime_cases;
  for (const auto& c : cases)
    if (c.kind == v::Kind::regime) regime_cases.insert(c.name);
  std::vector<std::pair<std::uint64_t, json>> per_seed;
  int mismatches = 0;
  for (const auto& r : reals) {
    const json res = v::gather_realisation(copt, cases, r, ended, inv);
    write_theory(r.out, res.at("runs"), o.closure, regime_cases);
    print_realisation(res, r, !ensemble);
    per_seed.emplace_back(r.seed.value_or(0), res);
    mismatches += res.at("unexpected_outcomes").get<int>();
  }
  if (!ensemble) {
    // A trade run that does not start (a knob beyond a limit) is one of the study's results.
    if (o.suite == "trade") return mismatches ? 1 : 0;
    return ended.failures_to_run ? 2 : (mismatches ? 1 : 0);
  }
  const json ens = v::ensemble_results(copt, per_seed, inv, o.out);
  print_ensemble(ens, fs::path(o.out) / "results.json");
  return ended.failures_to_run ? 2 : (ens.at("unexpected_outcomes").get<int>() ? 1 : 0);
}

}  // namespace

Subcommand verify_command() {
  return {"verify", "Verification suites scored against the PBM (quick: CI scale; paper: Tables 1-2)",
          [](CLI::App& sub) -> std::function<int()> {
            auto o = std::make_shared<VerifyOptions>();
            sub.add_option("--suite", o->suite, "quick (CI scale, ~5 min on 2 cores), paper (Tables 1-2, a campaign), trade (speed-accuracy study), extremes (stability matrix), rain-down-study (the rain-down intercept against width, cells and voidage method)")
                ->check(CLI::IsMember({"quick", "paper", "trade", "extremes", "rain-down-study"}));
            sub.add_option("--out", o->out, "output folder (results.json, cases/<case>/)");
            sub.add_option("--closure", o->closure,
                           "drag closure for every run and its PBM (default: the scenes')");
            sub.add_option("--only", o->select, "run only these cases (repeatable)");
            sub.add_option("--set", o->sets,
                           "KEY=VALUE on every case's scene, after the case's own settings "
                           "(repeatable; recorded in each run's overrides); case.U_pack=V and "
                           "case.t_drop=T set a plug-packing case's schedule (the suites' README)");
            CLI::Option* seeds = sub.add_option("--seeds", o->seeds_text,
                           "realisations: run every case at each particles.seed into "
                           "OUT/seed-<s>/ and score each record by the 95 % interval of its "
                           "mean: a count N (seeds 1 to N), A-B, or A,B,C (at most 64)");
            sub.add_option("--jobs", o->jobs, "cases at a time (default: the number of cores; slurm: the array's limit, default none)");
            sub.add_option("--checkpoint-every", o->checkpoint_every,
                           "wall seconds between checkpoints (default: paper 600, quick none)");
            sub.add_flag("--resume", o->resume,
                         "keep finished cases and resume unfinished ones from their checkpoints");
            sub.add_flag("--list", o->list, "list the suite's cases");
            sub.add_option("--pack-cache", o->pack_cache,
                           "packing cache of one case's process (a suite run gives its cases "
                           "OUT/pack-cache, the trade study none)");
            sub.add_flag("--no-pack-cache", o->no_pack_cache,
                         "every case packs its own bed (no OUT/pack-cache)");
            sub.add_flag("--rescore", o->rescore,
                         "score finished cases again from their files, without running them");
            sub.add_option("--executor", o->executor,
                           "where the cases run: local (a process pool here, the default) or "
                           "slurm (a job array; docs/cluster.md)")
                ->check(CLI::IsMember({"local", "slurm"}));
            sub.add_option("--partition", o->slurm.partition, "slurm: sbatch --partition");
            sub.add_option("--time", o->slurm.time,
                           "slurm: time limit per case (sbatch --time: M, H:M:S, D-H:M:S...)");
            sub.add_option("--mem", o->slurm.mem, "slurm: memory per case (sbatch --mem, e.g. 2G)");
            sub.add_option("--account", o->slurm.account, "slurm: sbatch --account");
            sub.add_option("--sbatch-arg", o->slurm.sbatch_args,
                           "slurm: a further sbatch argument, as given (repeatable)");
            sub.add_option("--poll", o->slurm.poll_s,
                           "slurm: seconds between squeue polls (default 10)");
            sub.add_option("--case", o->only_case, "(internal) run one case in this process")
                ->group("");
            return [o, seeds] {
              o->seeds_given = seeds->count() > 0;
              return o->only_case.empty() ? run_suite(*o) : run_one(*o);
            };
          }};
}

}  // namespace fluidbed::app
