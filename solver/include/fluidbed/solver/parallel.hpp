#pragma once
// How many threads a loop may use. A run never asks for more threads than the work needs, nor
// more than the cores it has: OpenMP threads that wait at a barrier on a busy core cost
// milliseconds, and two 600-particle runs started together with the default threads took
// 5.7x the wall time of the same runs with one thread each (16.5 s against 2.9 s, 9f5ad49).
#include <cstdint>

namespace fluidbed::parallel {

/// Below this many items (particles) a loop runs serially: a parallel region's start-up and
/// barrier cost more than it saves. Results are identical either way (static schedules; the
/// sums that are written out are serial, in fixed blocks, or in the serial order, e.g.
/// CellWeights::spread_all).
inline constexpr std::int64_t min_items = 4096;

/// Threads a run may use: set by `run.threads` / `--threads` (> 0), or 0 for automatic. The
/// automatic count is the cores this process may run on (its affinity mask, at most
/// OMP_NUM_THREADS when that is set) less the other runnable tasks seen at the moment it is
/// chosen (/proc/loadavg), at least 1.
void set_max_threads(int threads);
int max_threads();
/// Physical memory of this machine [B] (sysconf; 0 if unknown).
double physical_memory_bytes();
/// The automatic count, as described above (re-read at each call).
int automatic_threads();

/// Threads for a loop over `items` items: 1 below min_items, else max_threads().
int threads_for(std::int64_t items);

/// OpenMP's wait policy for this process: a bounded spin (GOMP_SPINCOUNT = wait_spin_count,
/// then the thread sleeps) unless OMP_WAIT_POLICY or GOMP_SPINCOUNT was set by the user. Fully
/// passive (0) made two threads slower than one on the paper's water bed (44.6 against 37.2 ns
/// per particle-step: each step's parallel regions woke sleeping threads); the runtime's own
/// default spin is what made two concurrent runs 25-40x slower (issue 11); 30000 gave 24.3 ns. The runtime reads it when the program loads, so a program that wants
/// it calls this first thing in main(): it sets the variable and re-executes itself once (argv
/// unchanged). Returns only when nothing was to be done or the re-execution failed.
inline constexpr const char* wait_spin_count = "30000";
void ensure_passive_wait(char** argv);

}  // namespace fluidbed::parallel
