#include "fluidbed/solver/version.hpp"
#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/parallel.hpp"
#include "fluidbed/solver/binary_io.hpp"

#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/format.hpp"
#include "fluidbed/theory/drag.hpp"
#include "fluidbed/theory/range_error.hpp"

#include "run_limits.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <type_traits>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace fluidbed {

using namespace run_limits;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Without a fluid, DEM steps are run in chunks of this fraction of the output interval.
constexpr double dem_only_chunk_fraction = 0.1;
/// Upper bound of the automatic coupling interval (keeps dt_cfd resolving the bed's waves).
constexpr int max_auto_interval = 1000;
/// A particle held by several contacts vibrates faster than its stiffest single contact. This
/// factor multiplies the measured single-contact omega*dt before the comparison with the
/// velocity-Verlet limit. It is empirical: the settled water-glass bed (167 layers, E = 1e8 Pa)
/// has a stiffest contact of omega*dt = 3.07 at dt = 1e-5 s. It blows up at dt = 5.5e-6 s
/// (1.69 single) and runs at 2.2e-6 s (0.68 single), and a 60-layer column blew up at 5e-6 s
/// (1.03 single). So the bed's limit lies near 1.9 / 1.8 of the single contact's.
constexpr double multi_contact_factor = 1.8;
/// The automatic coupling interval keeps dt_cfd at this fraction of the fluid's explicit limit.
constexpr double fluid_stability_safety = 0.9;
/// Rows of the bed-height measure are this fraction of a particle diameter high [-]: fine
/// enough that the measure does not lock to rows (0.25 d and 0.5 d rows gave the same rise
/// rates, 2.5 d fluid cells 30 % less), coarse enough that a row holds several particles.
constexpr double surface_row_fraction = 0.25;
/// Estimates of the checks before packing (preflight), deliberately on the high side:
/// particles with their SoA fields and about 12 neighbour slots of 14 doubles [B];
constexpr double estimated_bytes_per_particle = 2048;
/// the fluid's fields, work arrays and pressure matrix per cell [B];
constexpr double estimated_bytes_per_cell = 512;
/// the Cholesky factor's fill per cell and per cell of the grid's narrow side [B];
constexpr double estimated_factor_bytes_per_band_cell = 16;
/// memory limit when run.memory_limit = 0, a fraction of the machine's physical memory [-];
constexpr double default_memory_fraction = 0.8;
/// cost of one coupled particle-step: the paper's water bed runs at 95-109 ns on one core
/// (README), small beds cost more per particle [s].
constexpr double estimated_seconds_per_particle_step = 200e-9;
/// Rows with a solid fraction above this count as occupied (bed-height measure) [-].
constexpr double occupied_phi = 1e-3;

std::string num(double x) { return theory::format_number(x, 6); }

}  // namespace

namespace {

/// The keys that define a packed bed, with their values (packed.json).
nlohmann::json packing_keys(const scene::Scene& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& p : scene::params()) {
    const std::string section = p.key.substr(0, p.key.find('.'));
    const bool defines = section == "material" || section == "particles" || section == "packing" ||
                         section == "box" || section == "dem" || p.key == "fluid.enabled";
    if (!defines || p.key == "particles.frozen" || p.key == "dem.allow_unstable_dt") continue;
    const scene::Value v = s.value(p.key);
    if (p.type == scene::Type::integer) j[p.key] = static_cast<std::int64_t>(std::get<double>(v));
    else std::visit([&](const auto& x) { j[p.key] = x; }, v);
  }
  return j;
}

constexpr const char* packed_checkpoint = "packed.ckpt";
/// FNV-1a, 64 bits (offset basis and prime of the specification).
constexpr std::uint64_t fnv_offset = 14695981039346656037ULL, fnv_prime = 1099511628211ULL;
constexpr const char* packed_record = "packed.json";

}  // namespace

std::string packed_bed_key(const scene::Scene& scene) {
  const std::string text = packing_keys(scene).dump() + "|" + std::string(fluidbed::solver::commit());
  std::uint64_t h = fnv_offset;
  for (unsigned char c : text) h = (h ^ c) * fnv_prime;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

PackCacheEntry pack_cache_entry(const std::string& cache_dir, const scene::Scene& scene) {
  const std::filesystem::path entry = std::filesystem::path(cache_dir) / packed_bed_key(scene);
  if (std::filesystem::exists(entry / packed_checkpoint) &&
      std::filesystem::exists(entry / packed_record))
    return {entry.string(), ""};
  return {"", entry.string()};
}

CoupledRun::CoupledRun(const scene::Scene& scene, bool verbose, const std::string& packed_from)
    : scene_(scene), verbose_(verbose) {
  material_ = scene::material(scene_.config());
  theory::validate(material_);  // rho_p > rho_f among others
  if (const auto threads = scene_.config().run.threads; threads > 0)
    parallel::set_max_threads(static_cast<int>(threads));
  const dem::DemConfig cfg = scene::dem_config(scene_.config());
  dem::validate(cfg);
  for (const auto& [key, extent] : {std::pair<const char*, double>{"box.width", cfg.box_width},
                                    {"box.height", cfg.box_height}})
    if (extent < material_.d)
      throw std::invalid_argument(std::string(key) + " = " + num(extent) +
                                  " m is outside the allowed range [material.d = " +
                                  num(material_.d) + ", 10] m: the box must hold one particle");
  if (cfg.box_depth < material_.d)
    throw std::invalid_argument("box.depth = " + num(cfg.box_depth) +
                                " m is outside the allowed range [material.d = " +
                                num(material_.d) + ", 10] m: the bed must hold one particle");
  const double floor = scene_.config().fluid.eps_floor, ceiling = scene_.config().fluid.eps_ceiling;
  eps_floor_ = floor;
  eps_ceiling_ = ceiling;
  frozen_ = scene_.config().particles.frozen;
  if (!(floor < ceiling))
    throw std::invalid_argument("fluid.eps_floor = " + num(floor) +
                                " must be below fluid.eps_ceiling = " + num(ceiling));
  cells_ = {scene_.config().fluid.nx, scene_.config().fluid.ny, cfg.box_width,
            cfg.box_height, cfg.box_depth, cfg.periodic_x};
  const double R = 0.5 * material_.d;
  preflight(cfg);  // before anything is allocated or packed
  weights_ = std::make_unique<coupling::CellWeights>(
      cells_, coupling::parse_voidage_method(scene_.config().fluid.voidage_method), R);
  const bool with_fluid = scene_.config().fluid.enabled;
  if (with_fluid) {
    inlet_.emplace(scene_.config().inlet.times, scene_.config().inlet.velocities,
                   coupling::InletSchedule::parse_profile(scene_.config().inlet.profile));
    exchange_ = coupling::make_exchange(scene_.config().fluid.closure, material_);
  }

  dem_ = std::make_unique<dem::DemSystem>(cfg);
  dem::PackingOptions pack = scene::packing_options(scene_.config());
  const auto t_pack = Clock::now();
  nlohmann::json packed;
  if (!packed_from.empty()) {
    // Refused before anything runs: the folder, its files, and every key that packed the bed.
    const std::string ck = packed_from + "/" + packed_checkpoint, rec = packed_from + "/" + packed_record;
    if (!std::filesystem::exists(ck) || !std::filesystem::exists(rec))
      throw std::invalid_argument("--from " + packed_from + ": no packed bed there (" +
                                  packed_checkpoint + " and " + packed_record +
                                  " are written by a run that starts at t = 0 with --out)");
    std::ifstream(rec) >> packed;
    const nlohmann::json here = packing_keys(scene_);
    for (const auto& [key, value] : here.items())
      if (!packed.at("keys").contains(key) || packed.at("keys").at(key) != value)
        throw std::invalid_argument(
            "--from " + packed_from + ": " + key + " = " + value.dump() + " here, but the bed " +
            "there was packed with " + key + " = " +
            (packed.at("keys").contains(key) ? packed.at("keys").at(key).dump() : "(absent)") +
            "; the packing keys must be equal (material, particles, packing, box, dem)");
  }
  if (verbose_ && packed_from.empty()) {
    pack.progress_interval = scene_.config().run.progress_interval;
    pack.progress = [&, max_time = pack.max_time](double t, double ke_ratio, double dt,
                                                  const char* phase) {
      std::printf("[pack] settling %d particles (%s): t = %.4f s simulated (limit %.4g s), "
                  "kinetic energy %.3g x the settled threshold, dt = %.3g s, %.0f s wall\n",
                  pack.n_particles, phase, t, max_time, ke_ratio, dt, seconds_since(t_pack));
      std::fflush(stdout);
    };
  }
  if (!packed_from.empty()) {
    dem_->load_checkpoint(packed_from + "/" + packed_checkpoint);
    const auto& pk = packed.at("packing");
    packing_.eps0 = pk.at("eps0").get<double>();
    packing_.surface_height = pk.at("surface_height").get<double>();
    packing_.settle_time = pk.at("settle_time").get<double>();
    packing_.converged = pk.at("converged").get<bool>();
    packing_.dt_settle = pk.at("dt_settle").get<double>();
    packing_.steps = pk.at("steps").get<std::int64_t>();
    packed_from_ = packed_from;
  } else {
    dem::place_lattice(*dem_, pack);
    // The dt against the contact limit, estimated from the scene (the bottom contact under the
    // bed's weight, stability.hpp), before the settling: a dt beyond it is refused at once.
    if (const auto estimate = dem::stability_report(*dem_);
        !estimate.within_limit && !cfg.allow_unstable_dt)
      throw std::invalid_argument(
          "dem.dt = " + num(cfg.dt) + " s is outside the allowed range (0, " +
          num(estimate.dt_max) + "] s: the contact stability limit estimated before packing "
          "(the bottom contact under " + num(estimate.bed_layers) + " layers: omega*dt = " +
          num(estimate.omega_dt) + " > " + num(estimate.omega_dt_allowed) + " allowed); a "
          "smaller dem.dt or a softer particles.E, or dem.allow_unstable_dt = true for stability "
          "studies");
    if (verbose_) {
      std::printf("[pack] placed %d particles; settling them (progress every %.3g s)\n",
                  pack.n_particles, pack.progress_interval);
      std::fflush(stdout);
    }
    if (with_fluid) {
      // Settle in the fluid at rest: buoyancy rho_f g V_p as a held external force, so that the
      // packed bed carries the contact loads it will have in the fluid.
      auto& p = dem_->particles();
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        p.fy_ext[i] = material_.rho_f * theory::g * 4.0 / 3.0 * theory::pi * r * r * r;
      }
    }
    packing_ = dem::settle(*dem_, pack);
  }
  if (!packing_.converged && !scene_.config().packing.allow_unsettled)
    throw std::invalid_argument(
        "packing: the bed was not at rest after packing.max_time = " +
        num(scene_.config().packing.max_time) + " s (mean kinetic energy " +
        num(packing_.ke_per_particle) + " J per particle, settled below " +
        num(packing_.ke_threshold) + " J; eps0 would be " + num(packing_.eps0) +
        "): raise packing.max_time, lower packing.lattice_fill, or set "
        "packing.allow_unsettled = true");
  stability_ = dem::stability_report(*dem_);
  if (verbose_) {
    if (!packed_from_.empty()) std::printf("[pack] loaded from %s/%s\n", packed_from_.c_str(), packed_checkpoint);
    std::printf("[pack] %d particles settled in %.3f s simulated (%.1f s wall): eps0 = %.4f, "
                "surface %.4f m%s\n",
                pack.n_particles, packing_.settle_time, seconds_since(t_pack), packing_.eps0,
                packing_.surface_height, packing_.converged ? "" : " (NOT settled: max_time hit)");
    std::printf("%s\n", stability_.to_text().c_str());
  }
  monitor_contacts_ = cfg.allow_unstable_dt;
  const double bed_omega_dt = multi_contact_factor * stability_.measured_omega_dt;
  if (bed_omega_dt > stability_.omega_dt_allowed && !cfg.allow_unstable_dt)
    throw std::invalid_argument(
        "dem.dt = " + num(cfg.dt) + " s is beyond the contact stability limit of the packed bed: "
        "stiffest contact omega*dt = " + num(stability_.measured_omega_dt) + " x " +
        num(multi_contact_factor) + " (several contacts per particle) = " + num(bed_omega_dt) +
        " > " + num(stability_.omega_dt_allowed) + " allowed (" +
        num(stability_.omega_dt_limit) + " is the velocity-Verlet limit); allowed range dem.dt <= " +
        num(cfg.dt * stability_.omega_dt_allowed / bed_omega_dt) +
        " s, or a softer particles.E; dem.allow_unstable_dt = true starts it anyway and stops "
        "where the contacts exceed the limit");
  if (!stability_.within_limit && !cfg.allow_unstable_dt)
    throw std::invalid_argument(
        "dem.dt = " + num(cfg.dt) + " s is beyond the contact stability limit: omega*dt = " +
        num(stability_.omega_dt) + " > " + num(stability_.omega_dt_allowed) +
        " (dt_max = " + num(stability_.dt_max) +
        " s); set dem.allow_unstable_dt = true for stability studies");

  weights_->update(dem_->particles().x, dem_->particles().y, dem_->particles().radius);
  summary_.limited_cells_max = weights_->voidage(dem_->particles().radius, floor, ceiling, eps_);
  eps_old_ = eps_;
  const std::size_t n_cells = eps_.size();
  ux_.assign(n_cells, 0.0);
  uy_.assign(n_cells, 0.0);
  dpdx_.assign(n_cells, 0.0);
  dpdy_.assign(n_cells, 0.0);

  summary_.scene = scene_.config().scene.name;
  summary_.dt_dem = cfg.dt;
  if (with_fluid) {
    const double tau = exchange_->relaxation_time(std::max(packing_.eps0, floor), 0.0);
    summary_.relaxation_time = tau;
    const int requested = scene_.config().coupling.interval;
    interval_ = requested > 0
                    ? requested
                    : std::clamp(static_cast<int>(scene_.config().coupling.relaxation_fraction *
                                                  tau / cfg.dt),
                                 1, max_auto_interval);
    const double max_fraction = scene_.config().coupling.max_relaxation_fraction;
    if (interval_ * cfg.dt > max_fraction * tau)
      throw std::invalid_argument(
          "coupling.interval = " + std::to_string(interval_) + " gives dt_cfd = " +
          num(interval_ * cfg.dt) + " s, outside the allowed range (0, " + num(max_fraction * tau) +
          "] s = coupling.max_relaxation_fraction x the particle relaxation time " + num(tau) +
          " s (drag held explicit on the particles over a fluid step)");
    const cfd::SideWall side = scene_.config().fluid.side_wall == "no-slip"
                                   ? cfd::SideWall::no_slip : cfd::SideWall::free_slip;
    fluid_ = std::make_unique<cfd::FluidSolver>(
        cfd::FluidGrid{cells_.nx, cells_.ny, cells_.width, cells_.height, cells_.depth,
                       cells_.periodic_x},
        cfd::FluidProperties{material_.rho_f, material_.mu}, side,
        cfd::parse_pressure_solver(scene_.config().fluid.pressure_solver));
    // The fluid's explicit convection and diffusion bound dt_cfd too (clear fluid at the
    // largest inlet velocity of the schedule).
    const auto vel = scene_.config().inlet.velocities;
    const double U_max = vel.empty() ? 0.0 : *std::max_element(vel.begin(), vel.end());
    const double dt_fluid_max = fluid_->max_stable_dt(U_max);
    if (requested == 0) {
      interval_ = std::clamp(static_cast<int>(fluid_stability_safety * dt_fluid_max / cfg.dt), 1,
                             interval_);
      adaptive_interval_ = true;
      nominal_interval_ = interval_;
    } else if (interval_ * cfg.dt > dt_fluid_max) {
      throw std::invalid_argument(
          "coupling.interval = " + std::to_string(interval_) + " gives dt_cfd = " +
          num(interval_ * cfg.dt) + " s, beyond the fluid's explicit limit " + num(dt_fluid_max) +
          " s (convection at the top inlet velocity " + num(U_max) +
          " m/s and viscous diffusion on " + num(cells_.width / cells_.nx) + " x " +
          num(cells_.height / cells_.ny) + " m cells); allowed range coupling.interval <= " +
          std::to_string(static_cast<long>(dt_fluid_max / cfg.dt)));
    }
    fluid_->initialise_hydrostatic(eps_, inlet_->at(0.0));
    refresh_cell_fields();
    // The coupling limit of the packed bed in the initial flow: the automatic interval starts
    // within it (the later ones follow each fluid step's, adapt_interval); a fixed one beyond
    // it is told so.
    exchange_->coefficients(dem_->particles(), *weights_, {eps_, ux_, uy_, dpdx_, dpdy_}, sources_);
    last_min_coupling_limit_ = exchange_->min_coupling_limit();
    if (adaptive_interval_)
      interval_ = std::clamp(
          static_cast<int>(scene_.config().coupling.stability_fraction * last_min_coupling_limit_ / cfg.dt), 1,
          interval_);
    else if (verbose_ && interval_ * cfg.dt > last_min_coupling_limit_)
      std::printf("[run] note: coupling.interval = %d gives dt_cfd = %s s, %s x the coupling's "
                  "stability limit a* m/K' = %s s of the packed bed: its collective mode grows "
                  "(%s)\n",
                  interval_, num(interval_ * cfg.dt).c_str(),
                  num(interval_ * cfg.dt / last_min_coupling_limit_).c_str(),
                  num(last_min_coupling_limit_).c_str(),
                  coupling_remedy(last_min_coupling_limit_).c_str());
  } else {
    interval_ = std::max(1, static_cast<int>(dem_only_chunk_fraction *
                                             scene_.config().run.output_interval / cfg.dt));
  }
  summary_.coupling_interval = interval_;
  summary_.coupling_interval_min = interval_;
  summary_.coupling_interval_max = interval_;
  summary_.dt_cfd = interval_ * cfg.dt;
  bed_height();  // no reference held yet: measures the packed bed's own phi_ref
  surface_phi_ref_ = last_phi_ref_;
  if (verbose_) std::printf("%s\n", description().c_str());
}

void CoupledRun::preflight(const dem::DemConfig& cfg) const {
  // Every limit that can be known from the scene alone, checked before any allocation or
  // packing; each error names the key that causes it, its value and the allowed range.
  const long long n = scene_.config().particles.count;
  const double R = 0.5 * material_.d, fill = scene_.config().packing.lattice_fill;
  if (const long long cap = dem::lattice_capacity(cfg, R, fill); n > cap)
    throw std::invalid_argument(
        "particles.count = " + std::to_string(n) + " is outside the allowed range [1, " +
        std::to_string(cap) + "] for this box: the initial lattice (spacing 1.05 material.d = " +
        num(1.05 * material_.d) + " m over packing.lattice_fill = " + num(fill) +
        " of box.height = " + num(cfg.box_height) + " m, box.width = " + num(cfg.box_width) +
        " m) holds no more; widen or heighten the box");
  // Memory: the particles and their neighbour lists, the fluid's fields and its pressure
  // matrix (with the Cholesky factor's fill), estimated from the sizes.
  const double cells = double(cells_.nx) * double(cells_.ny);
  const double bytes = double(n) * estimated_bytes_per_particle +
                       cells * (estimated_bytes_per_cell +
                                estimated_factor_bytes_per_band_cell *
                                    std::min(cells_.nx, cells_.ny));
  const double memory_limit = scene_.config().run.memory_limit > 0
                                  ? scene_.config().run.memory_limit
                                  : default_memory_fraction * parallel::physical_memory_bytes();
  if (bytes > memory_limit)
    throw std::invalid_argument(
        "estimated memory " + num(bytes / 1e9) + " GB for particles.count = " +
        std::to_string(n) + " and fluid.nx x fluid.ny = " + std::to_string(cells_.nx) + " x " +
        std::to_string(cells_.ny) + " cells is outside the allowed range [0, run.memory_limit = " +
        num(memory_limit / 1e9) + " GB]" +
        (scene_.config().run.memory_limit > 0 ? "" : " (0: 80 % of this machine's memory)") +
        "; set run.memory_limit (bytes) to lift it");
  // Time: the run's particle-steps at a conservative cost per particle-step.
  const double duration = scene_.config().run.duration;
  const double seconds = double(n) * duration / cfg.dt * estimated_seconds_per_particle_step;
  const double time_limit = scene_.config().run.time_limit;
  if (time_limit > 0 && seconds > time_limit)
    throw std::invalid_argument(
        "estimated wall time " + num(seconds / 3600) + " h for particles.count = " +
        std::to_string(n) + " over run.duration = " + num(duration) + " s at dem.dt = " +
        num(cfg.dt) + " s (" + num(estimated_seconds_per_particle_step * 1e9) +
        " ns per particle-step) is outside the allowed range [0, run.time_limit = " +
        num(time_limit / 3600) + " h]; set run.time_limit (s; 0: no limit) to lift it");
  if (!scene_.config().fluid.enabled) return;
  // The fluid's explicit limit at the top inlet velocity: even one DEM step per fluid step
  // must be within it.
  const auto& vel = scene_.config().inlet.velocities;
  const double U_max = vel.empty() ? 0.0 : *std::max_element(vel.begin(), vel.end());
  const cfd::FluidGrid grid{cells_.nx, cells_.ny, cells_.width, cells_.height, cells_.depth,
                            cells_.periodic_x};
  const cfd::FluidProperties props{material_.rho_f, material_.mu};
  const double dx = grid.dx(), dy = grid.dy();
  // 1 / max_stable_dt = U / (dy/2) + viscous, the viscous part proportional to mu.
  const double viscous = 1.0 / cfd::max_stable_dt(grid, props, 0.0);
  if (viscous * cfg.dt > 1.0)
    throw std::invalid_argument(
        "material.mu = " + num(material_.mu) + " Pa s is outside the allowed range (0, " +
        num(material_.mu / (viscous * cfg.dt)) +
        "] Pa s for these fluid cells (" + num(dx) + " x " + num(dy) + " m) and dem.dt = " +
        num(cfg.dt) + " s: the fluid's explicit viscous limit; coarser cells (fluid.nx, "
        "fluid.ny) or a smaller dem.dt");
  if (cfg.dt > cfd::max_stable_dt(grid, props, U_max))
    throw std::invalid_argument(
        "inlet.velocities: the top velocity " + num(U_max) + " m/s is outside the allowed range "
        "[0, " + num((1.0 / cfg.dt - viscous) * 0.5 * dy) + "] m/s for these fluid cells (" +
        num(dx) + " x " + num(dy) + " m) and dem.dt = " + num(cfg.dt) +
        " s: the fluid's explicit limit is below one DEM step; coarser cells or a smaller dem.dt");
  // The drag held over one DEM step: dem.dt within the relaxation limits at the loosest
  // packed voidage (the largest relaxation time a packed bed can have).
  const auto exchange = coupling::make_exchange(scene_.config().fluid.closure, material_);
  const double max_fraction = scene_.config().coupling.max_relaxation_fraction;
  const double tau_rest = exchange->relaxation_time(loosest_packed_voidage, 0.0);
  if (cfg.dt > max_fraction * tau_rest)
    throw std::invalid_argument(
        "material.mu = " + num(material_.mu) + " Pa s with material.d = " + num(material_.d) +
        " m and material.rho_p = " + num(material_.rho_p) + " kg/m^3 gives a particle "
        "relaxation time of " + num(tau_rest) + " s (eps = " + num(loosest_packed_voidage) +
        ", closure " + scene_.config().fluid.closure + "), below dem.dt = " + num(cfg.dt) +
        " s / coupling.max_relaxation_fraction = " + num(max_fraction) +
        ": the drag held over one DEM step is unstable; allowed range material.mu <= about " +
        num(material_.mu * max_fraction * tau_rest / cfg.dt) + " Pa s, or dem.dt <= " +
        num(max_fraction * tau_rest) + " s");
  // The lagged coupling's limit (coupling_stability.hpp) in the loosest packed bed at rest:
  // beyond it no coupling interval is stable, even one DEM step.
  const double limit_rest = exchange->coupling_limit(loosest_packed_voidage, 0.0);
  if (cfg.dt > limit_rest)
    throw std::invalid_argument(
        "dem.dt = " + num(cfg.dt) + " s is outside the allowed range (0, " + num(limit_rest) +
        "] s: the lagged fluid-particle coupling's stability limit a* m/K' in a packed bed at "
        "rest (eps = " + num(loosest_packed_voidage) + ", rho_f/rho_p = " +
        num(material_.rho_f / material_.rho_p) + ", closure " + scene_.config().fluid.closure +
        ", m/K = " + num(tau_rest) + " s), below which no coupling interval is stable, "
        "not even one DEM step; a smaller dem.dt (with softer particles.E where the contacts "
        "need it)");
  const double Re_max = material_.rho_f * material_.d * U_max / material_.mu;
  const double tau_fast = exchange->relaxation_time(loosest_packed_voidage, Re_max);
  // (the coupling limit at the top velocity is met during the run: the automatic interval
  // follows it, and a run whose dem.dt is beyond it is told what would do)
  if (cfg.dt > explicit_drag_limit * tau_fast) {
    double lo = 0, hi = U_max;  // the largest top velocity within the limit (tau falls with U)
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      const double Re = material_.rho_f * material_.d * mid / material_.mu;
      (cfg.dt > explicit_drag_limit * exchange->relaxation_time(loosest_packed_voidage, Re) ? hi
                                                                                            : lo) = mid;
    }
    throw std::invalid_argument(
        "inlet.velocities: the top velocity " + num(U_max) + " m/s is outside the allowed range "
        "[0, " + num(lo) + "] m/s at dem.dt = " + num(cfg.dt) + " s: there the particle "
        "relaxation time m/K is " + num(tau_fast) + " s (Re = " + num(Re_max) + ", closure " +
        scene_.config().fluid.closure + ") and the drag held over one DEM step diverges beyond "
        "dem.dt = " + num(explicit_drag_limit) + " m/K; a smaller dem.dt");
  }
}

std::string CoupledRun::description() const {
  std::ostringstream s;
  s << "[run] scene " << summary_.scene << ": " << dem_->size() << " particles, "
    << (scene_.config().particles.mode) << ", dt_dem = " << summary_.dt_dem << " s, "
    << parallel::threads_for(static_cast<std::int64_t>(dem_->size())) << " thread(s)";
  if (fluid_) {
    s << "; fluid " << cells_.nx << " x " << cells_.ny << " cells, closure "
      << scene_.config().fluid.closure << ", voidage " << scene_.config().fluid.voidage_method
      << "; coupling every N = " << interval_ << " DEM steps, dt_cfd = " << dt_cfd()
      << " s = " << dt_cfd() / summary_.relaxation_time << " x tau_p (tau_p = "
      << summary_.relaxation_time << " s)"
      << (adaptive_interval_ ? "; automatic: at most " + num(scene_.config().coupling.stability_fraction) +
                                   " x the coupling's stability limit a* m/K' (now " +
                                   num(last_min_coupling_limit_) +
                                   " s) and within the fluid's explicit limit during the run"
                             : "; coupling limit a* m/K' " + num(last_min_coupling_limit_) + " s");
  } else {
    s << "; no fluid (DEM only)";
  }
  return s.str();
}

void CoupledRun::refresh_cell_fields() { fluid_->cell_fields(ux_, uy_, dpdx_, dpdy_); }

void CoupledRun::interval_step() {
  auto& p = dem_->particles();
  if (fluid_) {
    const auto t0 = Clock::now();
    weights_->update(p.x, p.y, p.radius);
    summary_.limited_cells_max = std::max(
        summary_.limited_cells_max, weights_->voidage(p.radius, eps_floor_, eps_ceiling_, eps_));
    exchange_->coefficients(p, *weights_, {eps_, ux_, uy_, dpdx_, dpdy_}, sources_);
    cfd::FluidStepInput in;
    // The fluid step spans the time over which the voidage went from eps_old_ to eps_: the
    // last DEM interval (its length changes where the automatic interval adapts).
    in.dt = fluid_steps_dt_ > 0 ? fluid_steps_dt_ : dt_cfd();
    in.U_inlet = inlet_->at(t_ + dt_cfd());
    in.eps_old = eps_old_;
    in.eps_new = eps_;
    in.beta = sources_.beta;
    in.beta_v_x = sources_.beta_vx;
    in.beta_v_y = sources_.beta_vy;
    last_fluid_ = fluid_->step(in);
    refresh_cell_fields();
    const coupling::CellFields now{eps_, ux_, uy_, dpdx_, dpdy_};
    const auto ledger = exchange_->apply_forces(p, *weights_, now);
    const auto [loss_x, loss_y] = coupling::fluid_drag_loss(sources_, now, cells_.cell_volume());
    const double scale = std::abs(ledger.drag_on_particles_x) + std::abs(ledger.drag_on_particles_y);
    last_momentum_balance_ =
        scale > 0 ? (std::abs(ledger.drag_on_particles_x - loss_x) +
                     std::abs(ledger.drag_on_particles_y - loss_y)) / scale
                  : 0.0;
    check_coupling(ledger);
    last_drag_y_ = ledger.drag_on_particles_y;
    last_max_Re_ = ledger.max_Re;
    last_min_relaxation_time_ = ledger.min_relaxation_time;
    last_min_coupling_limit_ = ledger.min_coupling_limit;
    summary_.max_momentum_balance = std::max(summary_.max_momentum_balance, last_momentum_balance_);
    summary_.max_mass_balance = std::max(summary_.max_mass_balance, last_fluid_.mass_balance_relative);
    summary_.max_cfl = std::max(summary_.max_cfl, last_fluid_.max_cfl);
    summary_.max_explicit_stability =
        std::max(summary_.max_explicit_stability, last_fluid_.explicit_stability);
    if (last_fluid_.explicit_stability > 1.0) {
      std::ostringstream os;
      os << "fluid: unstable run at t = " << num(t_) << " s (fluid step " << last_fluid_.step
         << "): the explicit convection and diffusion number at the "
         << last_fluid_.explicit_stability_face << "-face (" << last_fluid_.explicit_stability_i
         << ", " << last_fluid_.explicit_stability_j << ") is "
         << num(last_fluid_.explicit_stability) << " > 1 at dt_cfd = " << num(dt_cfd()) << " s; ";
      const long allowed = static_cast<long>(interval_ / last_fluid_.explicit_stability);
      if (allowed >= 1)
        os << "allowed range coupling.interval <= " << allowed << " (or coarser fluid cells)";
      else
        os << "no coupling interval is within it at dem.dt = " << num(dem_->config().dt)
           << " s: a dem.dt <= " << num(dt_cfd() / last_fluid_.explicit_stability)
           << " s, or coarser fluid cells";
      throw Instability(os.str());
    }
    eps_old_ = eps_;
    fluid_steps_dt_ = dt_cfd();  // the next fluid step spans the DEM interval run below
    ++summary_.fluid_steps;
    summary_.fluid_seconds += seconds_since(t0);
  }
  if (monitor_contacts_) check_contacts_in_run();
  if (!frozen_) {
    try {
      dem_->run(interval_);
    } catch (const dem::DemInstability& e) {
      // The DEM counts its steps and time from the start of packing; say the run's time too.
      // Where the coupling is beyond its stability limit over this interval, name it: it is
      // the likely cause even where the divergence reached the DEM's limits first.
      std::string cause;
      if (fluid_ && dt_cfd() > last_min_coupling_limit_)
        cause = "; the coupling over this fluid step is beyond its stability limit: dt_cfd = " +
                num(dt_cfd()) + " s (coupling.interval " + std::to_string(interval_) +
                " x dem.dt) is " + num(dt_cfd() / last_min_coupling_limit_) +
                " x the least coupling limit a* m/K' = " + num(last_min_coupling_limit_) +
                " s (the smallest particle relaxation time m/K is " +
                num(last_min_relaxation_time_) + " s); " + coupling_remedy(last_min_coupling_limit_);
      throw dem::DemInstability("at run time t = " + num(t_) + " s after packing (" +
                                std::to_string(summary_.dem_steps) + " DEM steps since; the DEM's "
                                "own step and t below include the packing's): " + e.what() + cause);
    }
    summary_.dem_steps += interval_;
  }
  t_ += dt_cfd();
}

void CoupledRun::check_contacts_in_run() const {
  // dem.allow_unstable_dt skips the start-up refusal (a packed bed may be beyond the limit
  // while the fluidized bed it becomes is not), never the limit itself: the same test as the
  // refusal, on the contacts of the moment, at every coupling interval.
  const auto s = dem_->contact_stats();
  const double bed_omega_dt = multi_contact_factor * s.max_omega_dt;
  if (bed_omega_dt <= stability_.omega_dt_allowed) return;
  std::ostringstream os;
  os << "dem: unstable run: dem.dt = " << num(dem_->config().dt)
     << " s is beyond the contact stability limit at t = " << num(t_) << " s (DEM step "
     << summary_.dem_steps << "): stiffest contact omega*dt = " << num(s.max_omega_dt) << " x "
     << num(multi_contact_factor) << " = " << num(bed_omega_dt) << " > "
     << num(stability_.omega_dt_allowed)
     << " allowed; dem.allow_unstable_dt lets a run start beyond the limit, the run stops when "
        "its contacts are beyond it";
  throw dem::DemInstability(os.str());
}

void CoupledRun::advance_to(double t_end) {
  while (t_ + 0.5 * dt_cfd() < t_end) interval_step();
}

void CoupledRun::reset_inlet(const coupling::InletSchedule& inlet) {
  if (!fluid_) throw std::invalid_argument("reset_inlet: fluid.enabled = false, there is no inlet");
  inlet_.emplace(inlet);
  t_ = 0.0;
  fluid_->initialise_hydrostatic(eps_, inlet_->at(0.0));
  refresh_cell_fields();
}

void CoupledRun::set_inlet(const coupling::InletSchedule& inlet) {
  if (!fluid_) throw std::invalid_argument("set_inlet: fluid.enabled = false, there is no inlet");
  const double dt_fluid_max = fluid_->max_stable_dt(inlet.max_velocity());
  if (!adaptive_interval_ && dt_cfd() > dt_fluid_max)
    throw std::invalid_argument(
        "inlet: top velocity " + num(inlet.max_velocity()) + " m/s with coupling.interval = " +
        std::to_string(interval_) + " gives dt_cfd = " + num(dt_cfd()) +
        " s, beyond the fluid's explicit limit " + num(dt_fluid_max) + " s");
  if (adaptive_interval_) {
    nominal_interval_ = std::clamp(
        static_cast<int>(fluid_stability_safety * dt_fluid_max / dem_->config().dt), 1,
        nominal_interval_);
    interval_ = std::min(interval_, nominal_interval_);
  }
  inlet_.emplace(inlet);
}

double CoupledRun::bed_height() const {
  // Row solid fractions on rows a quarter diameter high, from the particles themselves (exact
  // sphere-slab volumes): independent of the fluid grid. On the fluid's cells the measure locks
  // to the cell faces (a rise inside a cell 2.5 d tall was read 20-40 % off).
  const auto& p = dem_->particles();
  const double h_target = surface_row_fraction * material_.d;
  const int ny = std::max(1, static_cast<int>(std::ceil(cells_.height / h_target)));
  const double dy = cells_.height / ny;
  const double row_volume = cells_.width * cells_.depth * dy;
  std::vector<double> phi(static_cast<std::size_t>(ny), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double y = p.y[i], R = p.radius[i];
    const int j0 = std::clamp(static_cast<int>(std::floor((y - R) / dy)), 0, ny - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor((y + R) / dy)), 0, ny - 1);
    for (int j = j0; j <= j1; ++j)
      phi[static_cast<std::size_t>(j)] +=
          coupling::sphere_slab_volume(y, R, j * dy, (j + 1) * dy) / row_volume;
  }
  int top = -1;
  for (int j = 0; j < ny; ++j)
    if (phi[static_cast<std::size_t>(j)] > occupied_phi) top = j;
  if (top < 0) return 0.0;
  double phi_ref = surface_phi_ref_;
  if (!(phi_ref > 0)) {  // at construction: the packed bed's own reference, then kept
    const int n_ref = std::max(1, (top + 1) / 2);
    phi_ref = 0;
    for (int j = 0; j < n_ref; ++j) phi_ref += phi[static_cast<std::size_t>(j)];
    phi_ref /= n_ref;
  }
  last_phi_ref_ = phi_ref;
  const double half = 0.5 * phi_ref;
  // Highest row j at or above half; H interpolates between the centres of rows j and j + 1.
  for (int j = top; j >= 0; --j) {
    const double here = phi[static_cast<std::size_t>(j)];
    if (here < half) continue;
    const double above = j + 1 < ny ? phi[static_cast<std::size_t>(j + 1)] : 0.0;
    return (j + 0.5 + (here - half) / (here - above)) * dy;
  }
  return 0.5 * dy;
}

Sample CoupledRun::sample() const {
  Sample s;
  const auto& p = dem_->particles();
  s.t = t_;
  s.U_in = inlet_ ? inlet_->at(t_) : 0.0;
  s.bed_height = bed_height();
  double solid = 0, ke = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double R = p.radius[i];
    solid += 4.0 / 3.0 * theory::pi * R * R * R;
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    const double w2 = p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i];
    ke += 0.5 * p.mass[i] * v2 + 0.5 * w2 / p.inv_inertia[i];
  }
  const double area = cells_.width * cells_.depth;
  s.eps_bed = s.bed_height > 0 ? 1.0 - solid / (area * s.bed_height) : 1.0;
  s.kinetic_energy = ke;
  s.bed_weight_per_area = solid * (material_.rho_p - material_.rho_f) * theory::g / area;
  {
    // The highest round(W / d) particle tops: one layer's worth across the width.
    std::vector<double> top(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) top[i] = p.y[i] + p.radius[i];
    const std::size_t m = std::min(
        top.size(), static_cast<std::size_t>(std::max(1.0, std::round(cells_.width / material_.d))));
    if (m > 0) {
      std::nth_element(top.begin(), top.begin() + static_cast<std::ptrdiff_t>(m - 1), top.end(),
                       std::greater<double>());
      for (std::size_t i = 0; i < m; ++i) s.top_particles_height += top[i] / double(m);
    }
  }
  // Spread of the cell voidage over the rows wholly below the surface.
  const int rows = std::max(1, static_cast<int>(std::floor(s.bed_height / cells_.dy())) - 1);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int j = 0; j < std::min(rows, cells_.ny); ++j)
    for (int i = 0; i < cells_.nx; ++i) {
      const double e = eps_[static_cast<std::size_t>(j * cells_.nx + i)];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  const double mean = n ? sum / n : 0.0;
  s.eps_std = n > 1 ? std::sqrt(std::max(0.0, sum2 / n - mean * mean)) : 0.0;
  if (fluid_) {
    const double dy = cells_.dy();
    s.pressure_drop = fluid_->inlet_pressure() - material_.rho_f * theory::g * cells_.ny * dy;
    s.mass_balance = last_fluid_.mass_balance_relative;
    s.momentum_balance = last_momentum_balance_;
    s.drag_on_particles_y = last_drag_y_;
    s.max_Re = last_max_Re_;
    s.cg_iterations = last_fluid_.iterations;
    s.cg_residual = last_fluid_.residual;
    s.coupling_number = dt_cfd() / last_min_coupling_limit_;
  }
  return s;
}

namespace {

/// Legacy VTK BINARY sections hold big-endian values.
template <class T>
void put_big_endian(std::ostream& out, T v) {
  static_assert(sizeof(T) == 8 || sizeof(T) == 4);
  if constexpr (sizeof(T) == 8) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    if constexpr (std::endian::native == std::endian::little) u = __builtin_bswap64(u);
    out.write(reinterpret_cast<const char*>(&u), 8);
  } else {
    std::uint32_t u;
    std::memcpy(&u, &v, 4);
    if constexpr (std::endian::native == std::endian::little) u = __builtin_bswap32(u);
    out.write(reinterpret_cast<const char*>(&u), 4);
  }
}

void put_scalars(std::ostream& out, const char* name, const std::vector<double>& v) {
  out << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
  for (double x : v) put_big_endian(out, x);
  out << '\n';
}

void put_vectors(std::ostream& out, const char* name, const std::vector<double>& x,
                 const std::vector<double>& y, const std::vector<double>& z) {
  out << "VECTORS " << name << " double\n";
  for (std::size_t i = 0; i < x.size(); ++i)
    put_big_endian(out, x[i]), put_big_endian(out, y[i]), put_big_endian(out, z.empty() ? 0.0 : z[i]);
  out << '\n';
}

}  // namespace

void CoupledRun::write_vtk(const std::string& dir, int index) const {
  // Legacy VTK, BINARY (big-endian; ParaView and VisIt read it; 3-4x smaller and faster to
  // write than ASCII). Fields and units: docs/output.md.
  char name[64];
  std::snprintf(name, sizeof name, "/particles_%05d.vtk", index);
  const auto& p = dem_->particles();
  const std::size_t n = p.size();
  {
    std::ofstream f(dir + name, std::ios::binary);
    f << "# vtk DataFile Version 3.0\nfluidbed particles, run time t = " << num(t_)
      << " s\nBINARY\nDATASET POLYDATA\nPOINTS " << n << " double\n";
    for (std::size_t i = 0; i < n; ++i)
      put_big_endian(f, p.x[i]), put_big_endian(f, p.y[i]), put_big_endian(f, p.z[i]);
    f << "\nVERTICES " << n << ' ' << 2 * n << '\n';
    for (std::size_t i = 0; i < n; ++i)
      put_big_endian(f, std::int32_t{1}), put_big_endian(f, static_cast<std::int32_t>(i));
    f << "\nPOINT_DATA " << n << "\nSCALARS id int 1\nLOOKUP_TABLE default\n";
    for (std::size_t i = 0; i < n; ++i) put_big_endian(f, static_cast<std::int32_t>(i));
    f << '\n';
    put_scalars(f, "radius", p.radius);
    put_vectors(f, "velocity", p.vx, p.vy, p.vz);
    put_vectors(f, "angular_velocity", p.wx, p.wy, p.wz);
    put_vectors(f, "force", p.fx, p.fy, p.fz);
    put_vectors(f, "fluid_force", p.fx_ext, p.fy_ext, p.fz_ext);
  }
  if (!fluid_) return;
  std::snprintf(name, sizeof name, "/fluid_%05d.vtk", index);
  std::ofstream f(dir + name, std::ios::binary);
  const int nx = cells_.nx, ny = cells_.ny;
  f << "# vtk DataFile Version 3.0\nfluidbed fluid, run time t = " << num(t_)
    << " s\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS " << nx + 1 << ' ' << ny + 1
    << " 2\nORIGIN 0 0 " << num(-0.5 * cells_.depth) << "\nSPACING " << num(cells_.dx()) << ' '
    << num(cells_.dy()) << ' ' << num(cells_.depth) << "\nCELL_DATA " << nx * ny << '\n';
  put_scalars(f, "voidage", eps_);
  put_scalars(f, "pressure", fluid_->pressure());
  put_vectors(f, "interstitial_velocity", ux_, uy_, {});
}

namespace {

/// The columns of timeseries.csv, in order: name, unit, meaning and the Sample field. The
/// reference (docs/output.md) is generated from this table (`fluidbed scene --output-reference`).
const std::vector<SampleColumn>& columns_table() {
  static const std::vector<SampleColumn> table{
      {"t", "s", "run time: simulated time since the end of packing",
       [](const Sample& s) { return s.t; }},
      {"U_in", "m/s", "superficial inlet velocity", [](const Sample& s) { return s.U_in; }},
      {"bed_height", "m",
       "bed surface: where the solid fraction on rows d/4 high falls to half the packed bed's",
       [](const Sample& s) { return s.bed_height; }},
      {"eps_bed", "-", "mean voidage below the surface: 1 - V_solid / (W D bed_height)",
       [](const Sample& s) { return s.eps_bed; }},
      {"eps_std", "-", "standard deviation of the cell voidage on the rows below the surface",
       [](const Sample& s) { return s.eps_std; }},
      {"pressure_drop", "Pa",
       "inlet face minus outlet face, hydrostatic rho_f g H_box removed",
       [](const Sample& s) { return s.pressure_drop; }},
      {"bed_weight_per_area", "Pa", "buoyant bed weight N (rho_p - rho_f) g V_p / (W D)",
       [](const Sample& s) { return s.bed_weight_per_area; }},
      {"top_particles_height", "m",
       "mean top (y + R) of the highest W/d particles: a second surface measure",
       [](const Sample& s) { return s.top_particles_height; }},
      {"kinetic_energy", "J", "particles, translational and rotational",
       [](const Sample& s) { return s.kinetic_energy; }},
      {"mass_balance", "-", "fluid-mass residual of the last fluid step, relative",
       [](const Sample& s) { return s.mass_balance; }},
      {"momentum_balance", "-",
       "|drag on the particles - drag lost by the fluid| / |drag|, last fluid step",
       [](const Sample& s) { return s.momentum_balance; }},
      {"drag_on_particles_y", "N", "vertical drag on all particles, last fluid step",
       [](const Sample& s) { return s.drag_on_particles_y; }},
      {"max_Re", "-", "largest particle Reynolds number, last fluid step",
       [](const Sample& s) { return s.max_Re; }},
      {"cg_iterations", "-", "pressure-solver iterations of the last fluid step (0: a direct solve, a step where lagged-cholesky refactorised, or a lagged solve whose warm start met the tolerance)",
       [](const Sample& s) { return double(s.cg_iterations); }},
      {"cg_residual", "-", "relative residual of the last pressure solve",
       [](const Sample& s) { return s.cg_residual; }},
      {"coupling_number", "-",
       "dt_cfd over the least stability limit of the lagged coupling, min_i a*(eps_i) m_i/K'_i "
       "(the bed's collective mode grows beyond 1; the automatic interval keeps it at coupling.stability_fraction)",
       [](const Sample& s) { return s.coupling_number; }},
  };
  return table;
}

constexpr const char* checkpoint_folder = "checkpoint";
// 002: the pressure solver's lagged factor (FluidSolver::State) joined the state.
// 003: and the sum of its lagged solves' iterations (the renewal rule, lagged_factor_policy.hpp).
// 004: the coupling's stability limit (the last fluid step's, and the summary's fields).
constexpr char run_checkpoint_magic[8] = {'F', 'B', 'R', 'U', 'N', '0', '0', '4'};

/// Keeps the header and the first `rows` rows of a CSV file (a resumed run drops what a
/// killed run wrote after its checkpoint).
void truncate_rows(const std::string& path, std::int64_t rows) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("resume: " + path + " is missing");
  std::string kept, line;
  for (std::int64_t n = -1; n < rows && std::getline(in, line); ++n) kept += line + '\n';
  in.close();
  std::ofstream(path) << kept;
}

}  // namespace

const std::vector<SampleColumn>& sample_columns() { return columns_table(); }

std::string sample_columns_markdown() {
  std::string out = "| column | unit | meaning |\n|---|---|---|\n";
  for (const auto& c : sample_columns())
    out += std::string("| `") + c.name + "` | " + c.unit + " | " + c.meaning + " |\n";
  return out;
}

std::string output_reference_markdown() {
  return
      "# Run-folder reference\n\n"
      "Generated by `fluidbed scene --output-reference` from the column table in "
      "`solver/src/run/coupled_run.cpp` (`sample_columns()`); a test checks that this file "
      "matches it. Units are SI. `fluidbed run SCENE --out DIR` writes into DIR:\n\n"
      "| file | what |\n|---|---|\n"
      "| `scene.toml` | the scene that ran, every key, `run.duration` = the run's end time: "
      "`fluidbed run DIR/scene.toml` runs it again, bitwise |\n"
      "| `timeseries.csv` | one row every `run.output_interval` (columns below); `fluidbed verify` "
      "cases write the same format |\n"
      "| `summary.json` | counts, time steps, wall time, the packing, the stability report, the "
      "coupling's least stability limit and largest coupling number (`min_coupling_limit`, "
      "`max_coupling_number`), the particles' least voidage and largest Re, the last sample |\n"
      "| `packed.ckpt`, `packed.json` | the packed bed and the keys that made it (`run --from DIR`) |\n"
      "| `checkpoint/` | the run's whole state (`run --resume DIR --duration T`), written every "
      "`run.checkpoint_interval` wall seconds and at the end |\n"
      "| `particles_NNNNN.vtk`, `particles.pvd` | particle snapshots (legacy VTK, binary) and their "
      "time series for ParaView |\n"
      "| `fluid_NNNNN.vtk`, `fluid.pvd` | fluid snapshots on the cell grid, and their series |\n"
      "| `plots/*.png` | written by `fluidbed plot DIR`: `history.png` (bed height, mean voidage, "
      "pressure drop / bed weight against time), `voidage.png` (the last voidage field) |\n"
      "\n## timeseries.csv\n\nTime `t` is run time: zero at the end of packing (DEM messages "
      "during packing count settling time separately).\n\n" +
      sample_columns_markdown() +
      "\n## particles_NNNNN.vtk\n\nPOLYDATA, one vertex per particle, POINT_DATA:\n\n"
      "| field | unit | meaning |\n|---|---|---|\n"
      "| `id` | - | particle index, fixed for the run |\n"
      "| `radius` | m | |\n"
      "| `velocity` | m/s | |\n"
      "| `angular_velocity` | rad/s | |\n"
      "| `force` | N | total force of the last evaluation: contacts, gravity and the fluid |\n"
      "| `fluid_force` | N | drag and pressure-gradient force of the fluid, held over the fluid "
      "step |\n"
      "\n## fluid_NNNNN.vtk\n\nSTRUCTURED_POINTS, one cell per fluid cell (one layer in z), "
      "CELL_DATA:\n\n"
      "| field | unit | meaning |\n|---|---|---|\n"
      "| `voidage` | - | cell voidage, within [fluid.eps_floor, fluid.eps_ceiling] |\n"
      "| `pressure` | Pa | full pressure at the cell centre, hydrostatic included; p = 0 at the "
      "outlet face |\n"
      "| `interstitial_velocity` | m/s | fluid velocity at the cell centre (not superficial: "
      "multiply by `voidage` for eps u) |\n";
}

void write_timeseries_header(std::ostream& out) {
  for (std::size_t k = 0; k < sample_columns().size(); ++k)
    out << (k ? "," : "") << sample_columns()[k].name;
  out << '\n';
}

void write_timeseries_row(std::ostream& out, const Sample& s) {
  for (std::size_t k = 0; k < sample_columns().size(); ++k)
    out << (k ? "," : "") << theory::format_exact(sample_columns()[k].get(s));
  out << '\n';
}

namespace {

/// Reads or writes the run's state in one order (save and load cannot drift apart).
template <class IO, class Run>
void visit_run_state(IO& io, Run& r) {
  io.pod(r.t), io.pod(r.interval), io.pod(r.nominal_interval), io.pod(r.adaptive),
      io.pod(r.fluid_steps_dt), io.pod(r.surface_phi_ref), io.pod(r.last_phi_ref);
  io.vec(r.eps), io.vec(r.eps_old);
  io.pod(r.last_fluid), io.pod(r.last_momentum_balance), io.pod(r.last_drag_y),
      io.pod(r.last_max_Re), io.pod(r.last_min_coupling_limit);
  io.vec(r.inlet_times), io.vec(r.inlet_velocities), io.pod(r.inlet_profile);
  io.pod(r.has_fluid);
  io.vec(r.fluid.u), io.vec(r.fluid.v), io.vec(r.fluid.p), io.vec(r.fluid.eps),
      io.pod(r.fluid.step);
  io.vec(r.fluid.factor_values), io.pod(r.fluid.factor_age), io.pod(r.fluid.pcg_iterations),
      io.pod(r.fluid.factor_iterations);
  auto& m = r.summary;
  io.pod(m.dem_steps), io.pod(m.fluid_steps), io.pod(m.coupling_interval),
      io.pod(m.coupling_interval_min), io.pod(m.coupling_interval_max),
      io.pod(m.coupling_interval_changes), io.pod(m.dt_dem),
      io.pod(m.dt_cfd), io.pod(m.relaxation_time), io.pod(m.max_cfl),
      io.pod(m.max_explicit_stability), io.pod(m.max_mass_balance),
      io.pod(m.max_momentum_balance), io.pod(m.wall_seconds), io.pod(m.fluid_seconds),
      io.pod(m.ns_per_particle_step), io.pod(m.limited_cells_max), io.pod(m.min_relaxation_time),
      io.pod(m.min_coupling_limit), io.pod(m.max_coupling_number), io.pod(m.min_particle_voidage),
      io.pod(m.max_particle_Re);
  io.pod(r.clock_active), io.pod(r.next_out), io.pod(r.next_snap), io.pod(r.snapshot),
      io.pod(r.csv_rows), io.vec(r.snapshot_times);
}

/// Everything of a CoupledRun that a checkpoint holds besides the DEM.
struct RunState {
  double t = 0;
  std::int32_t interval = 1, nominal_interval = 1;
  std::uint8_t adaptive = 0;
  double fluid_steps_dt = 0, surface_phi_ref = 0, last_phi_ref = 0;
  std::vector<double> eps, eps_old;
  cfd::FluidStepReport last_fluid{};
  double last_momentum_balance = 0, last_drag_y = 0, last_max_Re = 0;
  double last_min_coupling_limit = std::numeric_limits<double>::infinity();
  std::vector<double> inlet_times, inlet_velocities;
  std::int32_t inlet_profile = 0;
  std::uint8_t has_fluid = 0;
  cfd::FluidSolver::State fluid;
  RunSummary summary;
  std::uint8_t clock_active = 0;
  double next_out = 0, next_snap = 0;
  std::int32_t snapshot = 0;
  std::int64_t csv_rows = 0;
  std::vector<double> snapshot_times;
};
static_assert(std::is_trivially_copyable_v<cfd::FluidStepReport>);

}  // namespace

void CoupledRun::save_checkpoint(const std::string& dir) const {
  namespace fs = std::filesystem;
  const fs::path final_dir = fs::path(dir) / checkpoint_folder;
  const fs::path tmp = fs::path(dir) / (std::string(checkpoint_folder) + ".tmp");
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  dem_->save_checkpoint((tmp / "dem.ckpt").string());
  RunState r;
  r.t = t_;
  r.interval = interval_;
  r.nominal_interval = nominal_interval_;
  r.adaptive = adaptive_interval_;
  r.fluid_steps_dt = fluid_steps_dt_;
  r.surface_phi_ref = surface_phi_ref_;
  r.last_phi_ref = last_phi_ref_;
  r.eps = eps_;
  r.eps_old = eps_old_;
  r.last_fluid = last_fluid_;
  r.last_momentum_balance = last_momentum_balance_;
  r.last_drag_y = last_drag_y_;
  r.last_max_Re = last_max_Re_;
  r.last_min_coupling_limit = last_min_coupling_limit_;
  if (inlet_) {
    r.inlet_times = inlet_->times();
    r.inlet_velocities = inlet_->velocities();
    r.inlet_profile = static_cast<std::int32_t>(inlet_->profile());
  }
  r.has_fluid = fluid_ != nullptr;
  if (fluid_) r.fluid = fluid_->state();
  r.summary = summary_;
  r.clock_active = clock_.active;
  r.next_out = clock_.next_out;
  r.next_snap = clock_.next_snap;
  r.snapshot = clock_.snapshot;
  r.csv_rows = clock_.csv_rows;
  r.snapshot_times = clock_.snapshot_times;
  {
    io::BinaryWriter w((tmp / "run.ckpt").string());
    for (char c : run_checkpoint_magic) w.pod(c);
    w.text(scene_.to_toml());
    visit_run_state(w, r);
    w.finish();
  }
  nlohmann::json info{{"t", t_},
                      {"dem_steps", summary_.dem_steps},
                      {"fluid_steps", summary_.fluid_steps},
                      {"coupling_interval", interval_},
                      {"commit", fluidbed::solver::commit()},
                      {"files", {"dem.ckpt", "run.ckpt"}}};
  std::ofstream(tmp / "checkpoint.json") << info.dump(2) << '\n';
  fs::remove_all(final_dir);
  fs::rename(tmp, final_dir);
}

void CoupledRun::load_checkpoint(const std::string& dir) { load_state(dir, false); }

void CoupledRun::load_shared_past(const std::string& dir) { load_state(dir, true); }

void CoupledRun::load_state(const std::string& dir, bool shared_past) {
  namespace fs = std::filesystem;
  const std::string what = shared_past ? "shared past " + dir : "--resume " + dir;
  const fs::path from = fs::path(dir) / checkpoint_folder;
  if (!fs::exists(from / "run.ckpt") || !fs::exists(from / "dem.ckpt"))
    throw std::invalid_argument(what + ": no checkpoint there (" +
                                (from / "run.ckpt").string() + "; a run with --out writes one "
                                "at its end and every run.checkpoint_interval s)");
  io::BinaryReader in((from / "run.ckpt").string());
  char magic[sizeof run_checkpoint_magic];
  for (char& c : magic) in.pod(c);
  if (std::memcmp(magic, run_checkpoint_magic, 5) == 0 &&
      std::memcmp(magic, run_checkpoint_magic, sizeof magic) != 0)
    throw std::invalid_argument(in.path() + " is a fluidbed run checkpoint of format " +
                                std::string(magic + 5, 3) + "; this build reads format " +
                                std::string(run_checkpoint_magic + 5, 3) +
                                " only (rerun the case, or resume it with the build that wrote it)");
  if (std::memcmp(magic, run_checkpoint_magic, sizeof magic) != 0)
    throw std::invalid_argument(in.path() + " is not a fluidbed run checkpoint");
  std::string scene_text;
  in.text(scene_text);
  const scene::Scene saved = scene::Scene::from_toml(scene_text, in.path());
  for (const auto& p : scene::params()) {
    if (p.key.rfind("run.", 0) == 0) continue;  // output and wall-clock settings may change
    if (shared_past && p.key.rfind("inlet.", 0) == 0) continue;  // compared as a schedule below
    const std::string a = saved.value_text(p.key), b = scene_.value_text(p.key);
    if (a != b)
      throw std::invalid_argument(what + ": " + p.key + " = " + b +
                                  " here, but the checkpoint ran with " + p.key + " = " + a +
                                  (shared_past ? "; only run.* and inlet.* keys may differ"
                                               : "; only run.* keys may change on a resume"));
  }
  RunState r;
  visit_run_state(in, r);
  if (r.eps.size() != eps_.size() || bool(r.has_fluid) != (fluid_ != nullptr))
    throw std::invalid_argument(in.path() + ": written for another grid or fluid setting");
  if (shared_past) {
    if (!fluid_) throw std::invalid_argument(what + ": a run without fluid has no inlet to share");
    if (t_ != 0.0 || summary_.dem_steps != 0)
      throw std::logic_error(what + ": only a run that has not stepped takes a shared past");
    // The same inlet velocity at every time up to the checkpoint's: both schedules are step or
    // linear between their points, so they agree on [0, t] where they agree at the points of
    // both up to t, and at t.
    const coupling::InletSchedule past(r.inlet_times, r.inlet_velocities,
                                       static_cast<coupling::InletSchedule::Profile>(r.inlet_profile));
    if (past.profile() != inlet_->profile())
      throw std::invalid_argument(what + ": the inlet profiles differ");
    std::vector<double> points{r.t};
    for (const auto* times : {&past.times(), &inlet_->times()})
      for (double tp : *times)
        if (tp <= r.t) points.push_back(tp);
    for (double tp : points)
      if (past.at(tp) != inlet_->at(tp))
        throw std::invalid_argument(what + ": the inlet is " + num(inlet_->at(tp)) +
                                    " m/s here at t = " + num(tp) + " s, " + num(past.at(tp)) +
                                    " m/s in the checkpoint's run, before its time " + num(r.t) + " s");
    if (bool(r.adaptive) != adaptive_interval_ ||
        (adaptive_interval_ && r.nominal_interval != nominal_interval_))
      throw std::invalid_argument(
          what + ": the automatic coupling interval's ceiling is " +
          std::to_string(nominal_interval_) + " DEM steps here, " +
          std::to_string(r.nominal_interval) + " in the checkpoint's run (the top inlet velocity "
          "sets it)");
  }
  dem_->load_checkpoint((from / "dem.ckpt").string());
  t_ = r.t;
  interval_ = r.interval;
  nominal_interval_ = r.nominal_interval;
  adaptive_interval_ = r.adaptive != 0;
  fluid_steps_dt_ = r.fluid_steps_dt;
  surface_phi_ref_ = r.surface_phi_ref;
  last_phi_ref_ = r.last_phi_ref;
  eps_ = r.eps;
  eps_old_ = r.eps_old;
  last_fluid_ = r.last_fluid;
  last_momentum_balance_ = r.last_momentum_balance;
  last_drag_y_ = r.last_drag_y;
  last_max_Re_ = r.last_max_Re;
  last_min_coupling_limit_ = r.last_min_coupling_limit;
  if (fluid_) {
    if (!shared_past)  // a shared past keeps this run's own schedule
      inlet_.emplace(r.inlet_times, r.inlet_velocities,
                     static_cast<coupling::InletSchedule::Profile>(r.inlet_profile));
    fluid_->restore(r.fluid);
    refresh_cell_fields();  // the cell weights are rebuilt at the next interval's start
  }
  const std::string name = summary_.scene;
  summary_ = r.summary;
  summary_.scene = name;
  clock_ = {};
  clock_.active = r.clock_active != 0;
  clock_.dir = dir;
  clock_.next_out = r.next_out;
  clock_.next_snap = r.next_snap;
  clock_.snapshot = r.snapshot;
  clock_.csv_rows = r.csv_rows;
  clock_.snapshot_times = r.snapshot_times;
}

void CoupledRun::write_series(const std::string& dir, bool with_final) const {
  for (const char* kind : {"particles", "fluid"}) {
    if (std::string(kind) == "fluid" && !fluid_) continue;
    std::ofstream f(dir + "/" + kind + ".pvd");
    f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    char name[64];
    auto entry = [&](int index, double t) {
      std::snprintf(name, sizeof name, "%s_%05d.vtk", kind, index);
      f << "  <DataSet timestep=\"" << num(t) << "\" file=\"" << name << "\"/>\n";
    };
    for (std::size_t k = 0; k < clock_.snapshot_times.size(); ++k)
      entry(static_cast<int>(k), clock_.snapshot_times[k]);
    if (with_final) entry(clock_.snapshot, final_snapshot_time_);
    f << "</Collection>\n</VTKFile>\n";
  }
}

bool CoupledRun::store_packed_bed(const std::string& entry) const {
  const std::string tmp = entry + ".tmp." + std::to_string(::getpid());
  std::filesystem::create_directories(tmp);
  save_packed_bed(tmp);
  std::error_code ec;
  std::filesystem::rename(tmp, entry, ec);
  if (!ec) return true;
  std::filesystem::remove_all(tmp);  // another run stored the same bed first
  return false;
}

void CoupledRun::save_packed_bed(const std::string& dir) const {
  if (t_ != 0 || summary_.dem_steps != 0)
    throw std::logic_error("save_packed_bed: the run has stepped; the packed bed is gone");
  std::filesystem::create_directories(dir);
  dem_->save_checkpoint(dir + "/" + packed_checkpoint);
  nlohmann::json rec{{"keys", packing_keys(scene_)},
                     {"commit", fluidbed::solver::commit()},
                     {"packed_from", packed_from_.empty() ? nlohmann::json(nullptr)
                                                           : nlohmann::json(packed_from_)},
                     {"packing", {{"eps0", packing_.eps0},
                                  {"surface_height", packing_.surface_height},
                                  {"settle_time", packing_.settle_time},
                                  {"converged", packing_.converged},
                                  {"dt_settle", packing_.dt_settle},
                                  {"steps", packing_.steps}}}};
  std::ofstream(dir + "/" + packed_record) << rec.dump(2) << '\n';
}

void CoupledRun::run(double duration, const std::string& out_dir) {
  theory::require_in_range("run.duration", duration, 0.0, 1e6, "s");
  run_until(t_ + duration, out_dir);
}

void CoupledRun::run_until(double t_end, const std::string& out_dir) {
  theory::require_in_range("run.duration", t_end, t_, 1e6, "s");
  const bool output = !out_dir.empty();
  const double dt_out = scene_.config().run.output_interval;
  const double dt_snap = scene_.config().run.snapshot_interval;
  const double progress_every = scene_.config().run.progress_interval;
  const double checkpoint_every = scene_.config().run.checkpoint_interval;
  const bool continuing = output && clock_.active && clock_.dir == out_dir;
  std::ofstream csv;
  if (output) {
    std::filesystem::create_directories(out_dir);
    // What runs: the scene with run.duration the run's end time (--duration, a resume).
    scene::Scene ran = scene_;
    ran.set_value("run.duration", t_end, "run");
    std::ofstream(out_dir + "/scene.toml") << ran.to_toml();
    if (t_ == 0 && summary_.dem_steps == 0 && !continuing) save_packed_bed(out_dir);
    const std::string csv_path = out_dir + "/timeseries.csv";
    if (continuing) {
      truncate_rows(csv_path, clock_.csv_rows);
      csv.open(csv_path, std::ios::app);
    } else {
      csv.open(csv_path);
      write_timeseries_header(csv);
    }
    csv.precision(10);
  }
  auto record = [&] {
    const Sample s = sample();
    samples_.push_back(s);
    if (output) {
      write_timeseries_row(csv, s);
      ++clock_.csv_rows;
    }
  };
  auto snapshot = [&] {
    write_vtk(out_dir, clock_.snapshot++);
    clock_.snapshot_times.push_back(t_);
  };
  if (!continuing) {
    clock_ = {};
    clock_.active = output;
    clock_.dir = out_dir;
    clock_.next_out = t_ + dt_out;
    clock_.next_snap = t_ + dt_snap;
    if (output) snapshot();
    record();
  }
  const auto t0 = Clock::now();
  double next_progress = progress_every, next_checkpoint = checkpoint_every;
  const std::int64_t steps0 = summary_.dem_steps;
  const double t_start = t_;
  const double wall0 = summary_.wall_seconds;
  while (t_ + 0.5 * dt_cfd() < t_end) {
    interval_step();
    if (t_ + 0.5 * dt_cfd() >= clock_.next_out) {
      record();
      clock_.next_out += dt_out;
    }
    if (output && dt_snap > 0 && t_ + 0.5 * dt_cfd() >= clock_.next_snap) {
      snapshot();
      clock_.next_snap += dt_snap;
    }
    const double wall = seconds_since(t0);
    if (output && checkpoint_every > 0 && wall >= next_checkpoint) {
      csv.flush();
      summary_.wall_seconds = wall0 + wall;
      save_checkpoint(out_dir);
      next_checkpoint = wall + checkpoint_every;
    }
    if (verbose_ && wall >= next_progress) {
      const double done = (t_ - t_start) / std::max(t_end - t_start, 1e-300);
      const double ns = wall * 1e9 / (double(dem_->size()) * double(summary_.dem_steps - steps0));
      std::printf("[progress] t = %.4f / %.4f s, %.1f s wall, %.1f ns/particle-step, "
                  "%.1f s left\n", t_, t_end, wall, ns, wall * (1.0 - done) / std::max(done, 1e-9));
      std::fflush(stdout);
      next_progress += progress_every;
    }
  }
  summary_.wall_seconds = wall0 + seconds_since(t0);
  const std::int64_t steps = summary_.dem_steps - steps0;
  if (steps > 0)
    summary_.ns_per_particle_step = seconds_since(t0) * 1e9 / (double(dem_->size()) * double(steps));
  if (output) {
    csv.flush();
    save_checkpoint(out_dir);  // before the final snapshot: a resume writes that index again
    write_vtk(out_dir, clock_.snapshot);
    final_snapshot_time_ = t_;
    write_series(out_dir, true);
    const Sample last = sample();
    nlohmann::json j{
        {"scene", summary_.scene},
        {"description", scene_.config().scene.description},
        {"commit", fluidbed::solver::commit()},
        {"particles", dem_->size()},
        {"mode", scene_.config().particles.mode},
        {"closure", fluid_ ? scene_.config().fluid.closure : "none"},
        {"voidage_method", scene_.config().fluid.voidage_method},
        {"grid", {cells_.nx, cells_.ny}},
        {"dt_dem", summary_.dt_dem},
        {"coupling_interval", summary_.coupling_interval},
        {"coupling_interval_adaptive", adaptive_interval_},
        {"coupling_interval_min", summary_.coupling_interval_min},
        {"coupling_interval_max", summary_.coupling_interval_max},
        {"coupling_interval_changes", summary_.coupling_interval_changes},
        {"dt_cfd", summary_.dt_cfd},
        {"relaxation_time", summary_.relaxation_time},
        {"min_relaxation_time", std::isfinite(summary_.min_relaxation_time)
                                    ? nlohmann::json(summary_.min_relaxation_time)
                                    : nlohmann::json(nullptr)},
        {"min_coupling_limit", std::isfinite(summary_.min_coupling_limit)
                                   ? nlohmann::json(summary_.min_coupling_limit)
                                   : nlohmann::json(nullptr)},
        {"max_coupling_number", summary_.max_coupling_number},
        {"min_particle_voidage", summary_.min_particle_voidage},
        {"max_particle_Re", summary_.max_particle_Re},
        {"max_cfl", summary_.max_cfl},
        {"max_explicit_stability", summary_.max_explicit_stability},
        {"dem_steps", summary_.dem_steps},
        {"fluid_steps", summary_.fluid_steps},
        {"simulated_time", t_},
        {"wall_s", summary_.wall_seconds},
        {"fluid_share", summary_.wall_seconds > 0 ? summary_.fluid_seconds / summary_.wall_seconds : 0.0},
        {"ns_per_particle_step", summary_.ns_per_particle_step},
        {"max_mass_balance", summary_.max_mass_balance},
        {"max_momentum_balance", summary_.max_momentum_balance},
        {"limited_cells_max", summary_.limited_cells_max},
        {"packing", {{"eps0", packing_.eps0}, {"surface_height", packing_.surface_height},
                     {"settle_time", packing_.settle_time}, {"converged", packing_.converged}}},
        {"stability", {{"omega_dt", stability_.omega_dt}, {"omega_dt_allowed", stability_.omega_dt_allowed},
                       {"omega_dt_limit", stability_.omega_dt_limit}, {"dt_max", stability_.dt_max},
                       {"measured_omega_dt", stability_.measured_omega_dt},
                       {"within_limit", stability_.within_limit}}},
        {"final", {{"bed_height", last.bed_height}, {"eps_bed", last.eps_bed},
                   {"eps_std", last.eps_std}, {"pressure_drop", last.pressure_drop},
                   {"bed_weight_per_area", last.bed_weight_per_area}}},
    };
    std::ofstream(out_dir + "/summary.json") << j.dump(2) << '\n';
  }
  if (verbose_)
    std::printf("[done] %.4f s simulated in %.1f s wall (%.1f ns/particle-step, fluid %.0f %%); "
                "max mass balance %.2e, max momentum balance %.2e\n",
                t_, summary_.wall_seconds, summary_.ns_per_particle_step,
                100.0 * summary_.fluid_seconds / std::max(summary_.wall_seconds, 1e-300),
                summary_.max_mass_balance, summary_.max_momentum_balance);
}

}  // namespace fluidbed
