// `fluidbed dem`: pack a bed of one of the paper's scenes, report the time-step stability, the
// packed voidage against the paper's, and the cost in ns per particle-step.
#include "subcommand.hpp"
#include "fluidbed/solver/parallel.hpp"
#include "fluidbed/solver/scene.hpp"

#include "fluidbed/solver/dem/packing.hpp"
#include "fluidbed/solver/dem/stability.hpp"
#include "fluidbed/solver/dem/system.hpp"

#include <nlohmann/json.hpp>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

namespace fluidbed::app {

namespace {

using namespace fluidbed::dem;

struct DemOptions {
  std::string preset;
  std::uint64_t seed = 1;
  int threads = 0;
  std::optional<int> particles;
  std::optional<double> dt;
  std::string out;
  std::string from;
  std::string mode = "planar";
  bool json = false;
  bool allow_unstable_dt = false;
  int bench_steps = 500;
};

/// Largest number of particles a preset may be asked for.
constexpr int max_particles = 10'000'000;

nlohmann::json report_json(const StabilityReport& r) {
  return {{"dt", r.dt},
          {"impact_speed", r.impact_speed},
          {"t_contact_pp", r.t_contact_pp},
          {"t_contact_pw", r.t_contact_pw},
          {"steps_per_contact", r.steps_per_contact},
          {"t_rayleigh", r.t_rayleigh},
          {"dt_over_rayleigh", r.dt_over_rayleigh},
          {"bed_layers", r.bed_layers},
          {"bottom_load", r.bottom_load},
          {"omega_dt_pw", r.omega_dt_pw},
          {"omega_dt_pp", r.omega_dt_pp},
          {"omega_dt", r.omega_dt},
          {"zeta", r.zeta},
          {"omega_dt_limit", r.omega_dt_limit},
          {"omega_dt_allowed", r.omega_dt_allowed},
          {"dt_max", r.dt_max},
          {"within_limit", r.within_limit},
          {"measured_max_overlap", r.measured_max_overlap},
          {"measured_omega_dt", r.measured_omega_dt},
          {"measured_bed_omega_dt", r.measured_bed_omega_dt}};
}

/// LAMMPS data file (atom_style sphere: id type diameter density x y z) of the current state.
void write_lammps_data(const DemSystem& s, const std::string& path) {
  std::ofstream f(path);
  const DemConfig& c = s.config();
  const Particles& p = s.particles();
  f.precision(17);
  f << "fluidbed settled bed\n\n" << p.size() << " atoms\n1 atom types\n\n";
  f << "0 " << c.box_width << " xlo xhi\n0 " << c.box_height << " ylo yhi\n";
  f << -0.5 * c.box_depth << " " << 0.5 * c.box_depth << " zlo zhi\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = c.species[static_cast<std::size_t>(p.species[i])].density;
    f << i + 1 << " 1 " << 2 * p.radius[i] << " " << rho << " " << p.x[i] << " " << p.y[i]
      << " " << p.z[i] << "\n";
  }
}

int run_dem(const DemOptions& o) {
  if (o.threads < 0 || o.threads > 1024)
    throw std::invalid_argument("dem: --threads = " + std::to_string(o.threads) +
                                " is outside the allowed range [0, 1024] (0: automatic)");
  fluidbed::parallel::set_max_threads(o.threads);
  const DemScene scene = fluidbed::scene::dem_scene(o.preset);  // from the scene file
  if (o.particles && (*o.particles < 1 || *o.particles > max_particles))
    throw std::invalid_argument("dem: particles = " + std::to_string(*o.particles) +
                                " is outside the allowed range [1, " +
                                std::to_string(max_particles) + "]");
  // The scene's spelling (particles.mode): planar or full3d.
  if (o.mode != "planar" && o.mode != "full3d")
    throw std::invalid_argument("dem: --mode = '" + o.mode +
                                "' is not allowed; allowed: planar, full3d (as particles.mode)");
  if (o.bench_steps < 0 || o.bench_steps > 10'000'000)
    throw std::invalid_argument("dem: bench-steps = " + std::to_string(o.bench_steps) +
                                " is outside the allowed range [0, 10000000]");
  DemConfig config = scene.config;
  config.mode = o.mode == "full3d" ? Mode::full3d : Mode::planar;
  if (o.dt) config.dt = *o.dt;
  config.allow_unstable_dt = o.allow_unstable_dt;
  DemSystem sys(config);  // validates every parameter (dt included) before anything runs
  PackingOptions pack = scene.packing;
  pack.n_particles = o.particles.value_or(scene.n_particles);
  pack.seed = o.seed;
  nlohmann::json j;
  j["preset"] = scene.name;
  j["mode"] = o.mode;
  j["threads"] = fluidbed::parallel::max_threads();
  if (!o.from.empty()) {
    sys.load_checkpoint(o.from);
  } else {
    place_lattice(sys, pack);
  }
  // refuse a dt beyond the limit before any step runs (the estimate needs only the particles)
  const StabilityReport estimate = stability_report(sys);
  if (!estimate.within_limit && !o.allow_unstable_dt) {
    std::cerr << estimate.to_text();
    sys.step();  // throws the dt error (key dt, value, allowed limit)
  }
  if (o.from.empty()) {
    const PackingResult r = settle(sys, pack);
    j["packing"] = {{"particles", pack.n_particles},   {"seed", pack.seed},
                    {"converged", r.converged},        {"settle_time", r.settle_time},
                    {"steps", r.steps},                {"dt_settle", r.dt_settle},
                    {"ke_per_particle", r.ke_per_particle}, {"ke_threshold", r.ke_threshold}};
  }
  const VoidageResult v = bed_voidage(sys);
  j["eps0"] = v.eps;
  j["eps0_paper"] = scene.eps0_paper;
  j["surface_height"] = v.surface_height;
  const StabilityReport rep = stability_report(sys);
  j["stability"] = report_json(rep);
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    sys.save_checkpoint(o.out + "/bed.ckpt");
    write_lammps_data(sys, o.out + "/bed.data");
  }
  // timing at the run dt, from the settled bed
  double ns_per_ps = 0;
  std::string failure;
  if (o.bench_steps > 0) {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      sys.run(o.bench_steps);
    } catch (const DemInstability& e) {
      failure = e.what();
    }
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ns_per_ps = sec * 1e9 / (static_cast<double>(o.bench_steps) * static_cast<double>(sys.size()));
  }
  j["bench_steps"] = o.bench_steps;
  j["ns_per_particle_step"] = ns_per_ps;
  j["unstable"] = failure.empty() ? nlohmann::json(nullptr) : nlohmann::json(failure);
  if (!o.out.empty()) std::ofstream(o.out + "/report.json") << j.dump(2) << "\n";
  if (o.json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("fluidbed dem: %s (%s), %zu particles, %s mode, %d threads\n", scene.name.c_str(),
                scene.description.c_str(), sys.size(), o.mode.c_str(), fluidbed::parallel::max_threads());
    if (j.contains("packing"))
      std::printf("packing: settled %s after %.4g s (%lld steps of dt_settle = %.3g s)\n",
                  j["packing"]["converged"].get<bool>() ? "yes" : "NO",
                  j["packing"]["settle_time"].get<double>(),
                  static_cast<long long>(j["packing"]["steps"].get<std::int64_t>()),
                  j["packing"]["dt_settle"].get<double>());
    std::printf("eps0 = %.4f (paper %.3f, difference %+.4f); surface at %.4g m\n", v.eps,
                scene.eps0_paper, v.eps - scene.eps0_paper, v.surface_height);
    std::printf("%s", rep.to_text().c_str());
    if (o.bench_steps > 0)
      std::printf("cost: %.1f ns per particle-step over %d steps at dt = %.3g s\n", ns_per_ps,
                  o.bench_steps, sys.config().dt);
    if (!failure.empty()) std::printf("UNSTABLE at the run dt: %s\n", failure.c_str());
  }
  return failure.empty() ? 0 : 3;
}

}  // namespace

Subcommand dem_command() {
  return {"dem", "pack a DEM bed of a paper scene; stability report, eps0, ns per particle-step",
          [](CLI::App& sub) -> std::function<int()> {
            auto o = std::make_shared<DemOptions>();
            sub.add_option("--preset", o->preset, "scene: water-glass, alumina-air or a .toml file")->required();
            sub.add_option("--seed", o->seed, "RNG seed of the initial velocities");
            sub.add_option("--threads", o->threads,
                           "threads for the particle loops (0: automatic, the free cores)");
            sub.add_option("--particles", o->particles, "number of particles (default: the paper's)");
            sub.add_option("--dt", o->dt, "time step [s] (default: the paper's)");
            sub.add_option("--mode", o->mode,
                           "planar (z locked, fast) | full3d (between walls), as particles.mode");
            sub.add_option("--out", o->out, "write bed.ckpt, bed.data (LAMMPS) and report.json here");
            sub.add_option("--from", o->from, "start from this checkpoint instead of packing");
            sub.add_option("--bench-steps", o->bench_steps, "steps timed on the settled bed");
            sub.add_flag("--json", o->json, "print the report as JSON");
            sub.add_flag("--allow-unstable-dt", o->allow_unstable_dt,
                         "run a dt beyond the stability limit (stability studies)");
            return [o] { return run_dem(*o); };
          }};
}

}  // namespace fluidbed::app
