// The coupling's cost on top of the DEM (issue 4: at most +30 % at the paper's settings).
//
// BM_coupled/<scene> times whole coupling intervals: voidage, drag coefficients, one fluid step,
// particle forces and N DEM steps. BM_dem_only/<scene> times the same N DEM steps with the fluid
// forces held. Both report ns per particle-step. Both share one packed bed per scene (packing is
// set-up, not timed). The ratio of the two is the coupling overhead.
//
// Counters: ns_per_particle_step and particles on both; on BM_coupled also coupling_interval and
// fluid_share, the fraction of the timed wall time spent outside the DEM steps (voidage, drag
// coefficients, fluid step, particle forces), from the CoupledRun's own fluid clock
// (RunSummary::fluid_seconds, the same clock as summary.json's fluid_share).
//
// The paper's water-glass bed (15000 particles, 36 x 100 cells) packs in about 30 s on two
// threads (the scene's soft settling; it took ~10 min before). Set FLUIDBED_BENCH_PARTICLES
// to pack a smaller bed in the same box and grid.
#include "fluidbed/solver/coupled_run.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>

namespace {

fluidbed::CoupledRun& bed(const std::string& name) {
  static std::map<std::string, std::unique_ptr<fluidbed::CoupledRun>> cache;
  auto& slot = cache[name];
  if (!slot) {
    auto s = fluidbed::scene::Scene::named(name);
    if (const char* n = std::getenv("FLUIDBED_BENCH_PARTICLES")) s.set(std::string("particles.count=") + n);
    slot = std::make_unique<fluidbed::CoupledRun>(s, false);
    slot->advance_to(20 * slot->dt_cfd());  // past the start-up transient
  }
  return *slot;
}

void BM_coupled(benchmark::State& state, const std::string& name) {
  auto& run = bed(name);
  const int n = run.coupling_interval();
  const double fluid0 = run.summary().fluid_seconds;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) run.advance_to(run.time() + run.dt_cfd());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double steps = double(state.iterations()) * n * double(run.dem().size());
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["coupling_interval"] = n;
  state.counters["particles"] = double(run.dem().size());
  state.counters["fluid_share"] = wall > 0 ? (run.summary().fluid_seconds - fluid0) / wall : 0.0;
}

void BM_dem_only(benchmark::State& state, const std::string& name) {
  auto& run = bed(name);
  const int n = run.coupling_interval();
  for (auto _ : state) run.dem().run(n);
  const double steps = double(state.iterations()) * n * double(run.dem().size());
  state.counters["ns_per_particle_step"] =
      benchmark::Counter(steps * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["particles"] = double(run.dem().size());
}

const int registered = [] {
  for (const char* name : {"water-glass", "alumina-air"}) {
    benchmark::RegisterBenchmark((std::string("BM_coupled/") + name).c_str(), BM_coupled, name)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark((std::string("BM_dem_only/") + name).c_str(), BM_dem_only, name)
        ->Unit(benchmark::kMillisecond)->UseRealTime();
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
