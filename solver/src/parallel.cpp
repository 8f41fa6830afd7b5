#include "fluidbed/solver/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sched.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace fluidbed::parallel {

namespace {
std::atomic<int> configured{0};  // 0: automatic
std::atomic<int> chosen{0};      // the automatic count, chosen once per process

int affinity_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

/// Runnable tasks other than this one (/proc/loadavg's fourth field "running/total").
int other_runnable() {
  std::ifstream f("/proc/loadavg");
  double l1, l5, l15;
  int running = 0, total = 0;
  char slash;
  if (f >> l1 >> l5 >> l15 >> running >> slash >> total) return std::max(0, running - 1);
  return 0;
}
}  // namespace

int automatic_threads() {
  int cores = affinity_cores();
  if (const char* env = std::getenv("OMP_NUM_THREADS"); env && std::atoi(env) > 0)
    cores = std::min(cores, std::atoi(env));
  return std::max(1, cores - other_runnable());
}

void set_max_threads(int threads) {
  configured = std::max(0, threads);
  chosen = 0;
}

int max_threads() {
  if (configured > 0) return configured;
  if (chosen == 0) chosen = automatic_threads();
  return chosen;
}

int threads_for(std::int64_t items) { return items < min_items ? 1 : max_threads(); }

void ensure_passive_wait(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
  if (setenv("GOMP_SPINCOUNT", wait_spin_count, 0) != 0) return;
  execv("/proc/self/exe", argv);  // returns only on failure: run on with the runtime's default
}

}  // namespace fluidbed::parallel

namespace fluidbed::parallel {

double physical_memory_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
}

}  // namespace fluidbed::parallel
