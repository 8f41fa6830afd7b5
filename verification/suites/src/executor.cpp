#include "fluidbed/verification/executor.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace fluidbed::verification {

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The environment of a case process: this one's, with OMP_NUM_THREADS=1 (one core per case).
std::vector<std::string> case_environment() {
  std::vector<std::string> env{"OMP_NUM_THREADS=1"};
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind("OMP_NUM_THREADS=", 0) != 0) env.emplace_back(*e);
  return env;
}

std::vector<char*> c_strings(std::vector<std::string>& v) {
  std::vector<char*> p;
  for (auto& s : v) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

/// Runs a program found on PATH and returns its exit status and standard output; its standard
/// error goes to ours, or nowhere when quiet.
std::pair<int, std::string> capture(std::vector<std::string> argv, bool quiet = false) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("cannot create a pipe for " + argv.front());
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fd[1], 1);
  posix_spawn_file_actions_addclose(&fa, fd[0]);
  if (quiet) posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  auto cargv = c_strings(argv);
  const int rc = posix_spawnp(&pid, argv.front().c_str(), &fa, nullptr, cargv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fd[1]);
  if (rc != 0) {
    close(fd[0]);
    return {127, ""};
  }
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fd[0], buf, sizeof buf)) > 0) out.append(buf, std::size_t(n));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

bool on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty() && access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool finished(const CaseTask& t) { return fs::exists(t.dir / "case.json"); }

// ----------------------------------------------------------------------------------- local

class LocalExecutor final : public Executor {
 public:
  LocalExecutor(fs::path program, int jobs) : program_(std::move(program)), jobs_(jobs) {}

  std::string describe() const override {
    return std::to_string(jobs_) + " at a time on this machine";
  }

  void run(const std::vector<CaseTask>& tasks,
           const std::function<void(const std::string&, const std::string&)>& on_start,
           const std::function<void(const TaskEnd&)>& on_end,
           const std::function<void()>& on_tick) override {
    std::map<pid_t, std::pair<const CaseTask*, Clock::time_point>> running;
    std::size_t next = 0;
    auto last_tick = Clock::now();
    while (next < tasks.size() || !running.empty()) {
      while (next < tasks.size() && static_cast<int>(running.size()) < jobs_) {
        const CaseTask& t = tasks[next++];
        running[spawn(t)] = {&t, Clock::now()};
        on_start(t.name, "pid " + std::to_string(running.rbegin()->first));
      }
      int status = 0;
      const pid_t done = waitpid(-1, &status, WNOHANG);
      if (done > 0 && running.count(done)) {
        const auto [t, start] = running[done];
        running.erase(done);
        TaskEnd e;
        e.name = t->name;
        e.wall_s = seconds_since(start);
        e.state = WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                    : "signal " + std::to_string(WTERMSIG(status));
        e.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && finished(*t);
        on_end(e);
        continue;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      if (seconds_since(last_tick) > 60) {
        on_tick();
        last_tick = Clock::now();
      }
    }
  }

 private:
  pid_t spawn(const CaseTask& t) const {
    fs::create_directories(t.dir);
    std::vector<std::string> args{"fluidbed"};
    args.insert(args.end(), t.args.begin(), t.args.end());
    auto argv = c_strings(args);
    auto env_s = case_environment();
    auto envp = c_strings(env_s);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    const std::string log = (t.dir / "log.txt").string();
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, program_.c_str(), &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) throw std::runtime_error("fluidbed verify: cannot start a case process");
    return pid;
  }

  fs::path program_;
  int jobs_;
};

// ----------------------------------------------------------------------------------- slurm

/// A task of a submitted array: its job id, index and case.
struct Submitted {
  std::string job;  ///< the array's job id
  int index = 0;    ///< SLURM_ARRAY_TASK_ID
  std::string name;
};

class SlurmExecutor final : public Executor {
 public:
  explicit SlurmExecutor(SlurmOptions o) : o_(std::move(o)) {}

  std::string describe() const override {
    return "Slurm job arrays" + (o_.partition.empty() ? std::string() : " on partition " + o_.partition);
  }

  void run(const std::vector<CaseTask>& tasks,
           const std::function<void(const std::string&, const std::string&)>& on_start,
           const std::function<void(const TaskEnd&)>& on_end,
           const std::function<void()>& on_tick) override {
    const fs::path state_dir = o_.out / "slurm";
    fs::create_directories(state_dir);
    const fs::path state_file = state_dir / "jobs.json";
    json jobs = json::array();  // [{job, tasks: [names by index]}], every submission so far
    if (fs::exists(state_file)) std::ifstream(state_file) >> jobs;

    std::map<std::string, const CaseTask*> by_name;
    for (const auto& t : tasks) by_name[t.name] = &t;
    std::map<std::string, Submitted> tracked;  // case -> its live task
    std::map<std::string, Clock::time_point> since;

    // Adopt the tasks of earlier submissions that are still queued or running (a verify that
    // was stopped while its array ran): they are not submitted twice.
    std::vector<std::string> earlier;
    for (const auto& j : jobs) earlier.push_back(j.at("job").get<std::string>());
    const auto live = queue_states(earlier);
    for (const auto& j : jobs) {
      const auto names = j.at("tasks").get<std::vector<std::string>>();
      for (std::size_t k = 0; k < names.size(); ++k) {
        const std::string key = j.at("job").get<std::string>() + "_" + std::to_string(k);
        if (!live.count(key) || !by_name.count(names[k]) || tracked.count(names[k])) continue;
        tracked[names[k]] = {j.at("job").get<std::string>(), int(k), names[k]};
        since[names[k]] = Clock::now();
        on_start(names[k], "Slurm task " + key + " (adopted, " + live.at(key) + ")");
      }
    }
    std::vector<const CaseTask*> to_submit;
    for (const auto& t : tasks)
      if (!tracked.count(t.name)) to_submit.push_back(&t);
    if (!to_submit.empty()) {
      const std::string job = submit(to_submit, jobs.size());
      json names = json::array();
      for (std::size_t k = 0; k < to_submit.size(); ++k) {
        names.push_back(to_submit[k]->name);
        tracked[to_submit[k]->name] = {job, int(k), to_submit[k]->name};
        since[to_submit[k]->name] = Clock::now();
        on_start(to_submit[k]->name, "Slurm task " + job + "_" + std::to_string(k));
      }
      jobs.push_back({{"job", job}, {"tasks", names}});
      std::ofstream(state_file) << jobs.dump(2) << '\n';
    }

    // Follow them: a task that has left the queue has ended; its state from sacct (or scontrol).
    auto last_tick = Clock::now();
    auto last_seen_queue = Clock::now();
    constexpr double queue_unreachable_s = 600;  // squeue failing this long: give up
    while (!tracked.empty()) {
      std::this_thread::sleep_for(std::chrono::duration<double>(o_.poll_s));
      std::set<std::string> ids;
      for (const auto& [name, s] : tracked) ids.insert(s.job);
      std::optional<std::map<std::string, std::string>> states;
      try {
        states = queue_states({ids.begin(), ids.end()});
        last_seen_queue = Clock::now();
      } catch (const std::runtime_error& e) {
        if (seconds_since(last_seen_queue) > queue_unreachable_s) throw;
        continue;  // the controller may be busy or restarting: ask again
      }
      std::vector<std::string> ended;
      for (const auto& [name, s] : tracked)
        if (!states->count(s.job + "_" + std::to_string(s.index))) ended.push_back(name);
      for (const auto& name : ended) {
        const Submitted s = tracked.at(name);
        TaskEnd e;
        e.name = name;
        e.wall_s = seconds_since(since.at(name));
        e.state = end_state(s);
        e.ok = finished(*by_name.at(name)) &&
               (e.state == "COMPLETED" || e.state.rfind("UNKNOWN", 0) == 0);
        tracked.erase(name);
        on_end(e);
      }
      if (seconds_since(last_tick) > 60) {
        on_tick();
        last_tick = Clock::now();
      }
    }
  }

 private:
  /// Writes the array's script and submits it; returns the job id.
  std::string submit(const std::vector<const CaseTask*>& tasks, std::size_t serial) const {
    const fs::path dir = o_.out / "slurm";
    const fs::path script = dir / ("array-" + std::to_string(serial) + ".sh");
    {
      std::ofstream f(script);
      f << "#!/bin/bash\n"
           "# fluidbed verify: one suite case per array task (written by the slurm executor)\n"
           "export OMP_NUM_THREADS=1\n"
           "case \"$SLURM_ARRAY_TASK_ID\" in\n";
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        const CaseTask& t = *tasks[k];
        fs::create_directories(t.dir);
        f << "  " << k << ")\n    exec " << shell_quote(fs::absolute(o_.program).string());
        for (const auto& a : t.args) f << ' ' << shell_quote(a);
        f << " > " << shell_quote(fs::absolute(t.dir / "log.txt").string()) << " 2>&1 ;;\n";
      }
      f << "  *) echo \"no case for array task $SLURM_ARRAY_TASK_ID\" >&2; exit 2 ;;\nesac\n";
    }
    fs::permissions(script, fs::perms::owner_all, fs::perm_options::add);
    std::vector<std::string> argv{"sbatch", "--parsable", "--job-name=" + o_.job_name,
                                  "--cpus-per-task=1",
                                  "--output=" + fs::absolute(dir / "%A_%a.out").string()};
    std::string array = "--array=0-" + std::to_string(tasks.size() - 1);
    if (o_.max_parallel > 0) array += "%" + std::to_string(o_.max_parallel);
    argv.push_back(array);
    if (!o_.partition.empty()) argv.push_back("--partition=" + o_.partition);
    if (!o_.time.empty()) argv.push_back("--time=" + o_.time);
    if (!o_.mem.empty()) argv.push_back("--mem=" + o_.mem);
    if (!o_.account.empty()) argv.push_back("--account=" + o_.account);
    argv.insert(argv.end(), o_.sbatch_args.begin(), o_.sbatch_args.end());
    argv.push_back(fs::absolute(script).string());
    const auto [rc, out] = capture(argv);
    std::string job = out.substr(0, out.find_first_of(";\n"));
    if (rc != 0 || job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
      throw std::runtime_error("fluidbed verify: sbatch failed (exit " + std::to_string(rc) +
                               "): " + out + "; the script is " + script.string());
    return job;
  }

  /// "JOB_INDEX" -> state of every task of these arrays still in the queue (squeue -r).
  static std::map<std::string, std::string> queue_states(const std::vector<std::string>& jobs) {
    std::map<std::string, std::string> live;
    if (jobs.empty()) return live;
    std::string list;
    for (const auto& j : jobs) list += (list.empty() ? "" : ",") + j;
    const auto [rc, out] = capture({"squeue", "-h", "-r", "-j", list, "-o", "%F|%K|%T"}, true);
    if (rc != 0) {
      // squeue refuses ids it no longer knows ("Invalid job id specified") once every task of
      // them has left: ask one by one, so that a known one is still seen.
      if (jobs.size() > 1) {
        for (const auto& j : jobs)
          for (auto& kv : queue_states({j})) live.insert(kv);
        return live;
      }
      const auto [rc2, err] = capture({"squeue", "-h", "-o", "%F"}, true);  // is the queue reachable?
      if (rc2 != 0) throw std::runtime_error("fluidbed verify: squeue cannot reach the controller");
      return live;  // reachable: the job has left it
    }
    std::stringstream ss(out);
    std::string line;
    while (std::getline(ss, line)) {
      const auto a = line.find('|'), b = line.find('|', a + 1);
      if (a == std::string::npos || b == std::string::npos) continue;
      live[line.substr(0, a) + "_" + line.substr(a + 1, b - a - 1)] = line.substr(b + 1);
    }
    return live;
  }

  /// The end state of a task that has left the queue: sacct where accounting is on, else
  /// scontrol (which knows a job for MinJobAge after it ends), else UNKNOWN.
  static std::string end_state(const Submitted& s) {
    const std::string id = s.job + "_" + std::to_string(s.index);
    {
      const auto [rc, out] = capture({"sacct", "-n", "-X", "-P", "-j", id, "-o", "State"}, true);
      const std::string state = out.substr(0, out.find_first_of(" \n"));
      if (rc == 0 && !state.empty()) return state;
    }
    const auto [rc, out] = capture({"scontrol", "-o", "show", "job", id}, true);
    const std::regex state_re("JobState=([A-Z_]+)");
    std::smatch m;
    if (rc == 0 && std::regex_search(out, m, state_re)) return m[1];
    return "UNKNOWN (left the queue; neither sacct nor scontrol knows it)";
  }

  SlurmOptions o_;
};

}  // namespace

std::unique_ptr<Executor> local_executor(fs::path program, int jobs) {
  if (jobs < 1) throw std::invalid_argument("local executor: jobs = " + std::to_string(jobs) +
                                            " must be at least 1");
  return std::make_unique<LocalExecutor>(std::move(program), jobs);
}

bool valid_slurm_time(const std::string& s) {
  static const std::regex re(R"(\d+|\d+:\d+|\d+:\d+:\d+|\d+-\d+|\d+-\d+:\d+|\d+-\d+:\d+:\d+)");
  return std::regex_match(s, re);
}

bool valid_slurm_mem(const std::string& s) {
  static const std::regex re(R"(\d+[KMGT]?)");
  return std::regex_match(s, re);
}

std::unique_ptr<Executor> slurm_executor(const SlurmOptions& o) {
  if (!o.time.empty() && !valid_slurm_time(o.time))
    throw std::invalid_argument("fluidbed verify: --time " + o.time +
                                " is not a Slurm time; allowed: minutes, M:S, H:M:S, D-H, "
                                "D-H:M or D-H:M:S");
  if (!o.mem.empty() && !valid_slurm_mem(o.mem))
    throw std::invalid_argument("fluidbed verify: --mem " + o.mem +
                                " is not a memory size; allowed: digits with K, M, G or T "
                                "(megabytes without)");
  if (!(o.poll_s > 0 && o.poll_s <= 3600))
    throw std::invalid_argument("fluidbed verify: --poll " + (std::ostringstream() << o.poll_s).str() +
                                " s is outside the allowed range (0, 3600]");
  if (o.max_parallel < 0)
    throw std::invalid_argument("fluidbed verify: --jobs " + std::to_string(o.max_parallel) +
                                " must be >= 0 (0: no limit on the array's tasks at once)");
  for (const char* p : {"sbatch", "squeue", "scontrol"})
    if (!on_path(p))
      throw std::invalid_argument(std::string("fluidbed verify: --executor slurm needs ") + p +
                                  " on PATH (Debian: slurm-client); it is not there");
  return std::make_unique<SlurmExecutor>(o);
}

}  // namespace fluidbed::verification
