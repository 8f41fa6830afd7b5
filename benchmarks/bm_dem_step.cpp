// DEM step cost on the settled beds of the paper: ns per particle-step on 1 and 2 threads.
//
// The settled bed is packed once (pack_bed, seed 1, planar mode) and cached as a checkpoint in
// FLUIDBED_DEM_CACHE (default: <build>/dem-cache/<scene>.ckpt, with the packing options it was
// packed with in <scene>.ckpt.packing: a bed packed otherwise is packed again with the scene's
// [packing]); `fluidbed dem --preset <scene>
// --out <dir>` writes the same file (bed.ckpt). The timed steps use the paper's contact
// parameters; the time step is the paper's unless the settled bed's stiffest contact makes it
// unstable (water-glass at 1e-5 s: stiffest contact omega*dt = 3.1 > 1.94, the bed explodes
// within 10 steps), in which case dt = dt_safety * limit / (Gershgorin bound of the bed's
// highest frequency times dt), see DemSystem::ContactStats::bed_omega_dt.
//
// FLUIDBED_BENCH_PARTICLES packs a smaller bed in the same box (cached as <scene>-<N>.ckpt); the
// full water-glass bed (15000) packs in about 50 s on one core (the scene's soft settling). Below
// DemConfig::parallel_min_particles (4096) the step runs serially, so threads:2 equals threads:1.
#include "fluidbed/solver/dem/packing.hpp"
#include "fluidbed/solver/parallel.hpp"
#include "fluidbed/solver/scene.hpp"
#include "fluidbed/solver/dem/stability.hpp"
#include "fluidbed/solver/dem/system.hpp"

#include <benchmark/benchmark.h>

#include <fstream>
#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

using namespace fluidbed::dem;

namespace {

/// FLUIDBED_BENCH_PARTICLES, or 0 (the paper's count) when unset.
int bench_particles() {
  const char* env = std::getenv("FLUIDBED_BENCH_PARTICLES");
  if (!env || !*env) return 0;
  char* end = nullptr;
  const long n = std::strtol(env, &end, 10);
  if (*end != '\0' || n < 1 || n > 10'000'000)
    throw std::invalid_argument(std::string("FLUIDBED_BENCH_PARTICLES = '") + env +
                                "' is not a particle count in [1, 10000000]");
  return static_cast<int>(n);
}

std::string cache_path(const std::string& scene, int particles) {
  const char* env = std::getenv("FLUIDBED_DEM_CACHE");
  const std::string dir = env ? env : FLUIDBED_DEM_CACHE_DEFAULT;
  std::filesystem::create_directories(dir);
  return dir + "/" + scene + (particles > 0 ? "-" + std::to_string(particles) : "") + ".ckpt";
}

/// The settled bed of `scene`, at the benchmark dt (see above).
DemSystem& settled(const std::string& name) {
  static std::map<std::string, std::unique_ptr<DemSystem>> beds;
  auto& bed = beds[name];
  if (bed) return *bed;
  const DemScene scene = fluidbed::scene::dem_scene(name);  // from the scene file
  DemConfig c = scene.config;
  c.allow_unstable_dt = true;  // the paper's water dt is beyond the limit; set below
  bed = std::make_unique<DemSystem>(c);
  const int particles = bench_particles();
  const std::string path = cache_path(name, particles);
  PackingOptions o = scene.packing;
  o.n_particles = particles > 0 ? particles : scene.n_particles;
  // the cached bed is reused only if the scene packs it the same way (path.packing holds the
  // options it was packed with)
  const std::string how = describe(o), how_path = path + ".packing";
  std::string cached_how;
  if (std::ifstream in(how_path); in) std::getline(in, cached_how);
  if (std::filesystem::exists(path) && cached_how == how) {
    bed->load_checkpoint(path);
  } else {
    pack_bed(*bed, o);
    bed->save_checkpoint(path);
    std::ofstream(how_path) << how << "\n";
  }
  const StabilityReport r = stability_report(*bed);
  const double allowed = c.dt_safety * verlet_stability_limit(r.measured_zeta);
  if (r.measured_bed_omega_dt > allowed) bed->set_dt(c.dt * allowed / r.measured_bed_omega_dt);
  return *bed;
}

void BM_dem_step(benchmark::State& state, const std::string& name, int threads) {
  fluidbed::parallel::set_max_threads(threads);
  DemSystem& s = settled(name);
  DemSystem bed = s;  // each run starts from the same settled state
  for (auto _ : state) bed.step();
  const double n = static_cast<double>(bed.size());
  state.counters["ns_per_particle_step"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * n * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["particles"] = n;
  state.counters["dt"] = bed.config().dt;
  state.counters["pairs"] = static_cast<double>(bed.pair_list().pairs());
}

void register_all() {
  for (const std::string scene : {"water-glass", "alumina-air"}) {
    for (int threads : {1, 2}) {
      const std::string bm_name = "BM_dem_step/" + scene + "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(bm_name.c_str(), [scene, threads](benchmark::State& st) {
        BM_dem_step(st, scene, threads);
      })
          ->Unit(benchmark::kMillisecond)
          ->MinTime(2.0)
          ->UseRealTime();
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
