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

/// The environment of the Slurm client commands: this one's without SQUEUE_* and SACCT_*
/// (a user's SQUEUE_STATES or SQUEUE_USERS would change what the queue seems to hold).
std::vector<std::string> client_environment() {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string v(*e);
    if (v.rfind("SQUEUE_", 0) != 0 && v.rfind("SACCT_", 0) != 0) env.push_back(v);
  }
  return env;
}

enum class Stderr { ours, discard, merge };

/// Runs a program found on PATH and returns its exit status and standard output; its standard
/// error goes to ours, nowhere, or into the output.
std::pair<int, std::string> capture(std::vector<std::string> argv, Stderr err = Stderr::ours) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("cannot create a pipe for " + argv.front());
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fd[1], 1);
  posix_spawn_file_actions_addclose(&fa, fd[0]);
  if (err == Stderr::discard) posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  if (err == Stderr::merge) posix_spawn_file_actions_adddup2(&fa, fd[1], 2);
  pid_t pid = 0;
  auto cargv = c_strings(argv);
  auto env_s = client_environment();
  auto envp = c_strings(env_s);
  const int rc = posix_spawnp(&pid, argv.front().c_str(), &fa, nullptr, cargv.data(), envp.data());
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
  std::string name() const override { return "local"; }

  void run(const std::vector<CaseTask>& tasks,
           const std::function<void(const std::string&, const std::string&)>& on_start,
           const std::function<void(const TaskEnd&)>& on_end,
           const std::function<void()>& on_tick) override {
    std::map<pid_t, std::pair<const CaseTask*, Clock::time_point>> running;
    std::vector<const CaseTask*> waiting;  // in order; each starts when ready (CaseTask::after_*)
    for (const auto& t : tasks) waiting.push_back(&t);
    std::set<std::string> ended;
    std::set<std::string> names;
    for (const auto& t : tasks) names.insert(t.name);
    auto ready = [&](const CaseTask& t) {
      return t.after_task.empty() || !names.count(t.after_task) || ended.count(t.after_task) ||
             (!t.after_file.empty() && fs::exists(t.after_file));
    };
    auto last_tick = Clock::now();
    while (!waiting.empty() || !running.empty()) {
      for (auto it = waiting.begin();
           it != waiting.end() && static_cast<int>(running.size()) < jobs_;) {
        if (!ready(**it)) {
          ++it;
          continue;
        }
        const CaseTask& t = **it;
        it = waiting.erase(it);
        const pid_t pid = spawn(t);
        running[pid] = {&t, Clock::now()};
        on_start(t.name, "pid " + std::to_string(pid));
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
        ended.insert(t->name);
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

struct QueueEntry {
  std::string state, reason;
};

/// Slurm's final job states (a task in one of them has ended).
bool final_state(const std::string& s) {
  static const std::set<std::string> finals{"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT",
                                            "OUT_OF_MEMORY", "NODE_FAIL", "PREEMPTED",
                                            "BOOT_FAIL", "DEADLINE"};
  return finals.count(s) > 0;
}

class SlurmExecutor final : public Executor {
 public:
  explicit SlurmExecutor(SlurmOptions o) : o_(std::move(o)) {}

  std::string describe() const override {
    return "Slurm job arrays" + (o_.partition.empty() ? std::string() : " on partition " + o_.partition);
  }
  std::string name() const override { return "slurm"; }

  void before_start(const std::vector<std::string>& names) override {
    jobs_ = read_jobs();
    std::vector<std::string> ids;
    for (const auto& j : jobs_) ids.push_back(j.at("job").get<std::string>());
    live_ = queue_states(ids);
    const std::set<std::string> wanted(names.begin(), names.end());
    std::string busy;
    for (const auto& j : jobs_) {
      const auto& ts = j.at("tasks");
      for (std::size_t k = 0; k < ts.size(); ++k) {
        const std::string key = j.at("job").get<std::string>() + "_" + std::to_string(k);
        const std::string name = ts[k].at("name").get<std::string>();
        if (!live_.count(key) || !wanted.count(name)) continue;
        if (!o_.resume)
          busy += (busy.empty() ? "" : ", ") + name + " (task " + key + ", " + live_.at(key).state + ")";
      }
    }
    if (!busy.empty())
      throw std::invalid_argument(
          "fluidbed verify: " + (o_.out / "slurm" / "jobs.json").string() +
          ": Slurm tasks of an earlier run of this folder are still queued or running: " + busy +
          "; give --resume to adopt them, or cancel them first (scancel)");
  }

  void run(const std::vector<CaseTask>& tasks,
           const std::function<void(const std::string&, const std::string&)>& on_start,
           const std::function<void(const TaskEnd&)>& on_end,
           const std::function<void()>& on_tick) override {
    std::map<std::string, const CaseTask*> by_name;
    for (const auto& t : tasks) by_name[t.name] = &t;
    std::map<std::string, Submitted> tracked;  // case -> its live task
    std::map<std::string, Clock::time_point> since;

    // --resume: adopt the tasks of earlier submissions still queued or running, when they run
    // this case with the same arguments (a verify that was stopped while its array ran).
    if (o_.resume) {
      for (const auto& j : jobs_) {
        const auto& ts = j.at("tasks");
        for (std::size_t k = 0; k < ts.size(); ++k) {
          const std::string job = j.at("job").get<std::string>();
          const std::string key = job + "_" + std::to_string(k);
          const std::string name = ts[k].at("name").get<std::string>();
          if (!live_.count(key) || !by_name.count(name) || tracked.count(name)) continue;
          if (ts[k].at("args").get<std::vector<std::string>>() != by_name.at(name)->args)
            throw std::invalid_argument(
                "fluidbed verify: --resume: Slurm task " + key + " runs " + name +
                " with other arguments (--set, --closure or --checkpoint-every) than this "
                "run's; cancel it (scancel " + key + ") or resume with the same options");
          tracked[name] = {job, int(k), name};
          since[name] = Clock::now();
          on_start(name, "Slurm task " + key + " (adopted, " + live_.at(key).state + ")");
        }
      }
    }
    std::vector<const CaseTask*> to_submit;
    for (const auto& t : tasks)
      if (!tracked.count(t.name)) to_submit.push_back(&t);
    if (!to_submit.empty()) {
      const auto [job, program] = submit(to_submit, jobs_.size());
      json ts = json::array();
      for (std::size_t k = 0; k < to_submit.size(); ++k) {
        ts.push_back({{"name", to_submit[k]->name}, {"args", to_submit[k]->args}});
        tracked[to_submit[k]->name] = {job, int(k), to_submit[k]->name};
        since[to_submit[k]->name] = Clock::now();
      }
      jobs_.push_back({{"job", job}, {"program", program}, {"tasks", ts}});
      write_jobs();
      for (std::size_t k = 0; k < to_submit.size(); ++k)
        on_start(to_submit[k]->name, "Slurm task " + job + "_" + std::to_string(k));
    }

    // Follow them. A task that has left the queue has ended once sacct or scontrol gives its
    // final state (accounting may lag the queue); a COMPLETED one once its case.json is seen
    // (a shared file system may show it late). Neither within end_grace_s: UNKNOWN.
    auto last_tick = Clock::now();
    auto last_seen_queue = Clock::now();
    constexpr double queue_unreachable_s = 600;  // squeue failing this long: give up
    std::map<std::string, Clock::time_point> absent_since;
    while (!tracked.empty()) {
      std::this_thread::sleep_for(std::chrono::duration<double>(o_.poll_s));
      std::set<std::string> ids;
      for (const auto& [name, s] : tracked) ids.insert(s.job);
      std::map<std::string, QueueEntry> states;
      try {
        states = queue_states({ids.begin(), ids.end()});
        last_seen_queue = Clock::now();
      } catch (const std::runtime_error&) {
        if (seconds_since(last_seen_queue) > queue_unreachable_s) throw;
        continue;  // the controller may be busy or restarting: ask again
      }
      std::vector<TaskEnd> ended;
      for (const auto& [name, s] : tracked) {
        const std::string key = s.job + "_" + std::to_string(s.index);
        if (states.count(key)) {
          absent_since.erase(name);
          continue;
        }
        const auto first = absent_since.emplace(name, Clock::now()).first->second;
        const double absent_s = seconds_since(first);
        const std::string state = end_state(s);
        const bool done_files = finished(*by_name.at(name));
        const bool waited = absent_s >= o_.end_grace_s;
        if (final_state(state) && (state != "COMPLETED" || done_files || waited)) {
          ended.push_back({name, done_files && state == "COMPLETED", seconds_since(since.at(name)), state});
        } else if (waited) {
          ended.push_back({name, done_files, seconds_since(since.at(name)),
                           "UNKNOWN (left the queue " + std::to_string(int(absent_s)) +
                               " s ago; last state known: " + state + ")"});
        }
      }
      for (const auto& e : ended) {
        tracked.erase(e.name);
        absent_since.erase(e.name);
        on_end(e);
      }
      if (seconds_since(last_tick) > 60) {
        for (const auto& [name, s] : tracked) {
          const auto it = states.find(s.job + "_" + std::to_string(s.index));
          if (it != states.end() && it->second.state == "PENDING")
            std::printf("[verify] %s: Slurm task %s_%d pending (%s)\n", name.c_str(),
                        s.job.c_str(), s.index, it->second.reason.c_str());
        }
        on_tick();
        last_tick = Clock::now();
      }
    }
  }

 private:
  fs::path state_file() const { return o_.out / "slurm" / "jobs.json"; }

  json read_jobs() const {
    json jobs = json::array();  // [{job, program, tasks: [{name, args}]}], every submission
    if (!fs::exists(state_file())) return jobs;
    try {
      std::ifstream(state_file()) >> jobs;
      for (const auto& j : jobs)
        for (const auto& t : j.at("tasks")) (void)t.at("name"), (void)t.at("args");
    } catch (const std::exception& e) {
      throw std::invalid_argument("fluidbed verify: " + state_file().string() +
                                  " is not a jobs file of the slurm executor (" + e.what() +
                                  "); move it away to start afresh");
    }
    return jobs;
  }

  void write_jobs() const {  // atomically: a stop mid-write leaves the old file
    const fs::path tmp = state_file().string() + ".tmp";
    std::ofstream(tmp) << jobs_.dump(2) << '\n';
    fs::rename(tmp, state_file());
  }

  /// Copies the binary, writes the array's script and submits it; returns the job id and the
  /// binary's copy.
  std::pair<std::string, std::string> submit(const std::vector<const CaseTask*>& tasks,
                                             std::size_t serial) const {
    const fs::path dir = o_.out / "slurm";
    fs::create_directories(dir);
    const fs::path program = dir / ("fluidbed-" + std::to_string(serial));
    fs::copy_file(o_.program, program, fs::copy_options::overwrite_existing);
    fs::permissions(program, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec,
                    fs::perm_options::add);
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
        f << "  " << k << ")\n    exec " << shell_quote(fs::absolute(program).string());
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
    const auto [rc, out] = capture(argv, Stderr::merge);
    const std::string job = out.substr(0, out.find_first_of(";\n"));
    if (rc != 0 || job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
      throw std::runtime_error("fluidbed verify: sbatch failed (exit " + std::to_string(rc) +
                               "): " + out + "; the script is " + script.string());
    return {job, program.string()};
  }

  /// "JOB_INDEX" -> state and reason of every task of these arrays still in the queue: this
  /// user's queue (squeue --me -r), filtered here, so that an id squeue no longer knows is not
  /// an error. Throws std::runtime_error when squeue fails (the controller unreachable).
  static std::map<std::string, QueueEntry> queue_states(const std::vector<std::string>& jobs) {
    std::map<std::string, QueueEntry> live;
    if (jobs.empty()) return live;
    const std::set<std::string> wanted(jobs.begin(), jobs.end());
    const auto [rc, out] = capture({"squeue", "-h", "-r", "--me", "-o", "%F|%K|%T|%r"},
                                   Stderr::discard);
    if (rc != 0) throw std::runtime_error("fluidbed verify: squeue failed (exit " +
                                          std::to_string(rc) + "): the controller unreachable?");
    std::stringstream ss(out);
    std::string line;
    while (std::getline(ss, line)) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      std::string x;
      while (std::getline(ls, x, '|')) f.push_back(x);
      if (f.size() < 3 || !wanted.count(f[0])) continue;
      live[f[0] + "_" + f[1]] = {f[2], f.size() > 3 ? f[3] : ""};
    }
    return live;
  }

  /// The state of a task that has left the queue: sacct where accounting is on, else scontrol
  /// (which knows a job for MinJobAge after it ends), else "not known".
  static std::string end_state(const Submitted& s) {
    const std::string id = s.job + "_" + std::to_string(s.index);
    {
      const auto [rc, out] = capture({"sacct", "-n", "-X", "-P", "-j", id, "-o", "State"},
                                     Stderr::discard);
      const std::string state = out.substr(0, out.find_first_of(" \n"));
      if (rc == 0 && !state.empty()) return state;
    }
    const auto [rc, out] = capture({"scontrol", "-o", "show", "job", id}, Stderr::discard);
    const std::regex state_re("JobState=([A-Z_]+)");
    std::smatch m;
    if (rc == 0 && std::regex_search(out, m, state_re)) return m[1];
    return "not known to sacct or scontrol";
  }

  SlurmOptions o_;
  json jobs_ = json::array();
  std::map<std::string, QueueEntry> live_;
};

}  // namespace

std::unique_ptr<Executor> local_executor(fs::path program, int jobs) {
  if (jobs < 1) throw std::invalid_argument("local executor: jobs = " + std::to_string(jobs) +
                                            " must be at least 1");
  return std::make_unique<LocalExecutor>(std::move(program), jobs);
}

bool valid_slurm_time(const std::string& s) {
  static const std::regex re(
      R"(\d+|\d+:\d+|\d+:\d+:\d+|\d+-\d+|\d+-\d+:\d+|\d+-\d+:\d+:\d+|UNLIMITED|INFINITE)");
  return std::regex_match(s, re);
}

bool valid_slurm_mem(const std::string& s) {
  static const std::regex re(R"(\d+[KMGTkmgt]?)");
  return std::regex_match(s, re);
}

std::unique_ptr<Executor> slurm_executor(const SlurmOptions& o) {
  if (!o.time.empty() && !valid_slurm_time(o.time))
    throw std::invalid_argument("fluidbed verify: --time " + o.time +
                                " is not a Slurm time; allowed: minutes, M:S, H:M:S, D-H, "
                                "D-H:M, D-H:M:S, UNLIMITED or INFINITE");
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
  for (const auto& a : o.sbatch_args)
    if (a == "-M" || a.rfind("-M", 0) == 0 || a.rfind("--cluster", 0) == 0)
      throw std::invalid_argument("fluidbed verify: --sbatch-arg " + a +
                                  ": submitting to another cluster is not supported (the "
                                  "queue is followed on this one); run verify there");
  for (const char* p : {"sbatch", "squeue", "scontrol"})
    if (!on_path(p))
      throw std::invalid_argument(std::string("fluidbed verify: --executor slurm needs ") + p +
                                  " on PATH (Debian: slurm-client); it is not there");
  return std::make_unique<SlurmExecutor>(o);
}

}  // namespace fluidbed::verification
