#pragma once
// Executors: where a suite's cases run. Each case is one process,
//   fluidbed verify --suite S --case NAME --out DIR/cases/NAME ...
// that writes its case.json when it finishes and resumes from the checkpoint in its folder when
// started again. An executor only starts those processes and says when each has ended; the
// suite's selection before and its gathering after are the same for every executor.
//   local: a pool of child processes on this machine, `jobs` at a time (the default).
//   slurm: one Slurm job array (sbatch), followed with squeue, its tasks' end states from sacct
//          (or scontrol where accounting is off); a later --resume adopts the tasks still queued
//          or running and resubmits those that failed or were killed.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fluidbed::verification {

/// One case to run: its name, its folder (log.txt is written there) and the arguments of its
/// process after the program name.
struct CaseTask {
  std::string name;
  std::filesystem::path dir;
  std::vector<std::string> args;
  /// The local pool starts this task once `after_file` exists or the task named `after_task`
  /// has ended (a case that shares another's past: that case's past.json); meanwhile it starts
  /// the tasks behind it. Empty: at once. Slurm starts every task at once (the case then runs
  /// from its start unless the file is already there).
  std::filesystem::path after_file;
  std::string after_task;
};

/// How a case's process ended.
struct TaskEnd {
  std::string name;
  bool ok = false;      ///< exit status 0 and its case.json written
  double wall_s = 0;    ///< from start (or submission, for Slurm) to the end seen [s]
  std::string state;    ///< "exit 0", "exit 2", "signal 9"; Slurm: COMPLETED, FAILED, CANCELLED...
};

class Executor {
 public:
  virtual ~Executor() = default;
  /// Called with the cases to run before their folders are cleaned for a fresh start: an
  /// executor refuses here (std::invalid_argument) what it cannot start, e.g. Slurm tasks of an
  /// earlier submission still queued or running in a run that is not --resume.
  virtual void before_start(const std::vector<std::string>& /*case_names*/) {}
  /// Runs every task; on_start(name, id) when one starts or is submitted, on_end as each ends
  /// (in the order they end), on_tick about every poll while any runs. Returns when all ended.
  virtual void run(const std::vector<CaseTask>& tasks,
                   const std::function<void(const std::string&, const std::string&)>& on_start,
                   const std::function<void(const TaskEnd&)>& on_end,
                   const std::function<void()>& on_tick) = 0;
  virtual std::string describe() const = 0;  ///< "2 at a time on this machine", "Slurm job arrays"
  virtual std::string name() const = 0;      ///< "local" or "slurm" (results.json "executor")
};

/// The local pool: `jobs` processes at a time, each with OMP_NUM_THREADS=1, each running
/// `program` (give /proc/self/exe: the running binary even if the file is rebuilt meanwhile).
std::unique_ptr<Executor> local_executor(std::filesystem::path program, int jobs);

struct SlurmOptions {
  /// The fluidbed binary; each submission runs a copy of it in out/slurm/ (the compute nodes
  /// must see out/), so a rebuild while an array runs changes nothing. A resubmission runs a
  /// copy of the binary that resubmits.
  std::filesystem::path program;
  std::filesystem::path out;      ///< the suite's folder (state in out/slurm/)
  std::string job_name = "fluidbed";
  std::string partition;          ///< --partition; empty: the cluster's default
  std::string time;               ///< --time per task (Slurm's formats); empty: the default
  std::string mem;                ///< --mem per task (e.g. 2G); empty: the default
  std::string account;            ///< --account; empty: none
  std::vector<std::string> sbatch_args;  ///< further sbatch arguments, as given
  int max_parallel = 0;           ///< tasks at once (--array=...%N); 0: no limit
  double poll_s = 10;             ///< seconds between squeue polls
  /// --resume: adopt the tasks of earlier submissions still queued or running (with the same
  /// arguments). Without it, such tasks are refused before anything is cleaned or submitted.
  bool resume = false;
  /// A task that has left the queue counts as ended when sacct or scontrol gives a final state;
  /// with none after this long it ends as UNKNOWN. A COMPLETED task whose case.json is not yet
  /// visible (a shared file system's attribute cache) is waited for as long.
  double end_grace_s = 120;
};

/// Checks the options (the formats of --time and --mem, sbatch on PATH) and returns the
/// executor; std::invalid_argument names the option, its value and what is allowed.
std::unique_ptr<Executor> slurm_executor(const SlurmOptions& options);

/// Slurm's time formats: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S (digits only), UNLIMITED, INFINITE.
bool valid_slurm_time(const std::string& s);
/// A memory size: digits with an optional K, M, G or T (either case).
bool valid_slurm_mem(const std::string& s);

}  // namespace fluidbed::verification
