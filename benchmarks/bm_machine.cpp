// What parallel work costs on this machine: the floor under any loop that runs on two threads.
//
// BM_parallel_region: one empty OpenMP region of two threads (start and join); with the barrier
// and a `single` that a two-phase pass (CellWeights::spread_all, a split solve) adds. The
// regions run back to back under the runtime's default wait policy (this program does not set
// fluidbed's GOMP_SPINCOUNT), so the threads spin between them: the runtime's handshake alone.
// BM_core_to_core: one cache line passed between two threads and back (std::atomic, acquire and
// release); the counter one_way_ns is half the round trip: how long a value written on one core
// takes to reach the other. A parallel pass whose threads read what the other wrote pays it per
// line, and a region's start and join pay it a few times.
//
// On the project's 2-core AMD EPYC VM (2026-12-23) a line took 175-220 ns one way, an empty
// region 2.9 us and one with the barrier 5.5 us; the fluid step's pieces on the paper's 36 x 100 grid take 5-220 us on one
// thread, which is why they stay serial (README, Status).
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

void BM_parallel_region(benchmark::State& state) {
  const bool with_barrier = state.range(0) != 0;
  int team = 0;
  for (auto _ : state) {
#pragma omp parallel num_threads(2)
    {
      if (with_barrier) {
#pragma omp barrier
#pragma omp single
        benchmark::ClobberMemory();
      }
#ifdef _OPENMP
#pragma omp master
      team = omp_get_num_threads();
#endif
    }
  }
  state.counters["team"] = team;  // the threads the runtime gave
}
BENCHMARK(BM_parallel_region)->Arg(0)->Arg(1)->ArgName("barrier")->UseRealTime();

void BM_core_to_core(benchmark::State& state) {
  alignas(64) std::atomic<long> line{0};
  std::atomic<bool> stop{false};
  std::thread echo([&] {  // answers each odd value with the next even one
    long seen = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const long v = line.load(std::memory_order_acquire);
      if (v != seen && (v & 1)) {
        seen = v + 1;
        line.store(seen, std::memory_order_release);
      }
    }
  });
  long v = 0;
  for (auto _ : state) {
    line.store(v + 1, std::memory_order_release);
    while (line.load(std::memory_order_acquire) != v + 2) {
    }
    v += 2;
  }
  stop = true;
  echo.join();
  state.counters["one_way_ns"] = benchmark::Counter(
      double(state.iterations()) * 2.0 * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_core_to_core)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
