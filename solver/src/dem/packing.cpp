#include "fluidbed/solver/dem/packing.hpp"

#include "fluidbed/solver/dem/stability.hpp"
#include "fluidbed/solver/dem/system.hpp"
#include "fluidbed/theory/constants.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace fluidbed::dem {

namespace {

/// Smallest lattice spacing, in diameters: leaves a gap so no contact exists at t = 0.
constexpr double min_spacing_diameters = 1.05;
/// 2^-53: maps 53 random bits to [0, 1).
constexpr double unit_scale = 1.0 / 9007199254740992.0;
/// Hertz contact time t_c ~ E^(-2/5) (Johnson, Contact Mechanics, Eq. 11.24).
constexpr double hertz_time_modulus_exponent = 0.4;

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * unit_scale; }

}  // namespace

long long lattice_capacity(const DemConfig& c, double radius, double lattice_fill) {
  const double d = 2.0 * radius;
  const auto per_row = static_cast<long long>(std::floor(c.box_width / (min_spacing_diameters * d)));
  const auto rows = static_cast<long long>(
      std::floor(lattice_fill * c.box_height / (min_spacing_diameters * d)));
  return std::max(per_row, 0LL) * std::max(rows, 0LL);
}

void place_lattice(DemSystem& sys, const PackingOptions& o) {
  const DemConfig& c = sys.config();
  if (o.n_particles <= 0) {
    throw std::invalid_argument("dem: particles = " + std::to_string(o.n_particles) +
                                " is outside the allowed range [1, 10^7]");
  }
  if (!(o.radius > 0)) {
    std::ostringstream os;
    os << "dem: radius = " << o.radius << " m is outside the allowed range (0, box_width/2)";
    throw std::invalid_argument(os.str());
  }
  const double d = 2.0 * o.radius;
  const double W = c.box_width;
  const double H = o.lattice_fill * c.box_height;
  const int per_row_max = static_cast<int>(std::floor(W / (min_spacing_diameters * d)));
  const int rows_max = static_cast<int>(std::floor(H / (min_spacing_diameters * d)));
  if (per_row_max < 1 || static_cast<long long>(per_row_max) * rows_max < o.n_particles) {
    std::ostringstream os;
    os << "dem: particles = " << o.n_particles << " do not fit on a lattice of spacing "
       << min_spacing_diameters << " d in the box; allowed range [1, "
       << static_cast<long long>(std::max(per_row_max, 0)) * rows_max << "]";
    throw std::invalid_argument(os.str());
  }
  // square-ish lattice: choose columns so the spacing is the same in x and y
  const double area_per = W * H / o.n_particles;
  const double a0 = std::max(min_spacing_diameters * d, std::sqrt(area_per));
  int per_row = std::clamp(static_cast<int>(std::floor(W / a0)), 1, per_row_max);
  int rows = (o.n_particles + per_row - 1) / per_row;
  while (rows > rows_max && per_row < per_row_max) {
    ++per_row;
    rows = (o.n_particles + per_row - 1) / per_row;
  }
  const double sx = W / per_row;
  const double sy = std::min(H / rows, std::max(sx, min_spacing_diameters * d));
  std::mt19937_64 rng(o.seed);
  const bool planar = c.mode == Mode::planar;
  for (int k = 0; k < o.n_particles; ++k) {
    const int row = k / per_row, col = k % per_row;
    const double x = (col + 0.5) * sx;
    const double y = o.radius + row * sy + 0.5 * (sy - d);
    const double vx = o.random_speed * (2 * uniform(rng) - 1);
    const double vy = o.random_speed * (2 * uniform(rng) - 1);
    const double vz = planar ? 0.0 : o.random_speed * (2 * uniform(rng) - 1);
    sys.add_particle(x, y, 0.0, o.radius, o.species, vx, vy, vz);
  }
}

double settling_time_step(const DemSystem& sys, const PackingOptions& o) {
  if (o.dt_settle > 0) return o.dt_settle;
  const DemConfig& c = sys.config();
  const Particles& p = sys.particles();
  if (p.size() == 0) return c.dt;
  double y_top = 0, m = 0, R = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.y[i] > y_top) y_top = p.y[i];
    m = std::max(m, p.mass[i]);
    R = std::max(R, p.radius[i]);
  }
  const double v_fall = std::sqrt(2.0 * c.gravity * y_top) + o.random_speed;
  if (!(v_fall > 0)) return c.dt;
  const double t_c = hertz_contact_time(0.5 * m, 0.5 * R, sys.pair_params(0, 0).E_star, v_fall);
  // the run's dt was chosen for the run's contacts; a contact time scales as E^(-2/5), so at
  // softened contacts the same margin allows dt * scale^(-2/5) (exactly dt at scale 1)
  const double dt_cap = c.dt * std::pow(sys.stiffness_scale(), -hertz_time_modulus_exponent);
  return std::min(dt_cap, t_c / o.steps_per_contact);
}

namespace {

/// Runs checks of check_interval until the mean kinetic energy per particle is below the
/// threshold and at least t_min [s] of this phase has passed, or until t_max; with tau > 0
/// every step ends with the velocities scaled by exp(-dt/tau). Returns true when settled.
bool run_until_quiet(DemSystem& sys, const PackingOptions& o, PackingResult& r, double t0,
                     double t_min, double t_max, double tau, const char* phase,
                     std::chrono::steady_clock::time_point& last_progress) {
  const Particles& p = sys.particles();
  const double dt = sys.config().dt;
  const auto check_steps = std::max<std::int64_t>(1, std::llround(o.check_interval / dt));
  const double damp = tau > 0 ? std::exp(-dt / tau) : 1.0;
  const double phase_start = sys.time();
  while (true) {
    for (std::int64_t k = 0; k < check_steps; ++k) {
      sys.step();
      if (tau > 0) sys.scale_velocities(damp);
    }
    r.steps += check_steps;
    const EnergyReport e = sys.energy();
    r.ke_per_particle =
        (e.kinetic_translational + e.kinetic_rotational) / static_cast<double>(p.size());
    r.settle_time = sys.time() - t0;
    if (o.progress) {
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= o.progress_interval) {
        o.progress(r.settle_time, r.ke_per_particle / r.ke_threshold, dt, phase);
        last_progress = now;
      }
    }
    if (sys.time() - phase_start >= t_min && r.ke_per_particle < r.ke_threshold) return true;
    if (r.settle_time >= t_max) return false;
  }
}

}  // namespace

PackingResult settle(DemSystem& sys, const PackingOptions& o) {
  PackingResult r;
  const DemConfig& c = sys.config();
  const double dt_run = c.dt;
  const double soft = o.settle_stiffness;
  const auto refuse = [](const char* key, double value, const char* range) {
    std::ostringstream os;
    os << "packing: " << key << " = " << value << " is outside the allowed range " << range;
    throw std::invalid_argument(os.str());
  };
  if (!(soft > 0 && soft <= 1)) refuse("settle_stiffness", soft, "(0, 1]");
  if (!(o.damping_time >= 0)) refuse("damping_time", o.damping_time, "[0, inf) s");
  if (soft < 1 && !(o.stiffen_factor > 1)) refuse("stiffen_factor", o.stiffen_factor, "(1, inf)");
  // 1. the fall, at soft contacts (a larger dt: t_c ~ E^(-2/5)), undamped; once the top of
  //    the lattice has landed (min_time), a global viscous damping quenches the bouncing
  sys.set_stiffness_scale(soft);
  r.dt_settle = settling_time_step(sys, o);
  sys.set_dt(r.dt_settle);
  const Particles& p = sys.particles();
  const double d = 2.0 * o.radius;
  const double m = p.size() ? p.mass.front() : 0.0;
  r.ke_threshold = o.ke_ratio * m * c.gravity * d;
  const double min_time = o.min_time > 0 ? o.min_time : std::sqrt(2.0 * c.box_height / c.gravity);
  const double t0 = sys.time();
  auto last_progress = std::chrono::steady_clock::now();
  const double tau = o.damping_time;
  bool quiet = run_until_quiet(sys, o, r, t0, min_time, tau > 0 ? min_time : o.max_time, 0.0,
                               "fall", last_progress);
  if (!quiet && tau > 0 && r.settle_time < o.max_time)
    quiet = run_until_quiet(sys, o, r, t0, 0.0, o.max_time, tau, "damped", last_progress);
  // 2. stiffen to the run's contacts in steps of stiffen_factor, damped, at the run's dt (the
  //    bed is nearly at rest: no impacts to resolve; a dt scaled as the contact time,
  //    dt_run * k^(-2/5), was tried on the paper's water bed at k = 0.01: it never came to rest)
  sys.set_dt(dt_run);
  for (double k = soft; quiet && k < 1.0;) {
    k = std::min(1.0, k * o.stiffen_factor);
    sys.set_stiffness_scale(k);
    quiet = run_until_quiet(sys, o, r, t0, 0.0, r.settle_time + o.max_time, tau, "stiffen",
                            last_progress);
  }
  // 3. at rest without damping, at the run's own contacts and dt
  sys.set_stiffness_scale(1.0);
  if (quiet && (tau > 0 || soft < 1.0))
    quiet = run_until_quiet(sys, o, r, t0, 0.0, r.settle_time + o.max_time, 0.0, "at rest",
                            last_progress);
  r.converged = quiet;
  sys.set_dt(dt_run);
  sys.freeze();
  const VoidageResult v = bed_voidage(sys);
  r.surface_height = v.surface_height;
  r.eps0 = v.eps;
  return r;
}

std::string describe(const PackingOptions& o) {
  std::ostringstream os;
  os.precision(17);
  os << "n_particles=" << o.n_particles << " radius=" << o.radius << " species=" << o.species
     << " seed=" << o.seed << " random_speed=" << o.random_speed
     << " lattice_fill=" << o.lattice_fill << " ke_ratio=" << o.ke_ratio
     << " check_interval=" << o.check_interval << " max_time=" << o.max_time
     << " min_time=" << o.min_time << " dt_settle=" << o.dt_settle
     << " steps_per_contact=" << o.steps_per_contact
     << " settle_stiffness=" << o.settle_stiffness << " stiffen_factor=" << o.stiffen_factor
     << " damping_time=" << o.damping_time;
  return os.str();
}

PackingResult pack_bed(DemSystem& sys, const PackingOptions& o) {
  place_lattice(sys, o);
  return settle(sys, o);
}

VoidageResult bed_voidage(const DemSystem& sys) {
  VoidageResult r;
  const DemConfig& c = sys.config();
  const Particles& p = sys.particles();
  if (p.size() == 0) return r;
  double R_mean = 0;
  for (double ri : p.radius) R_mean += ri;
  R_mean /= static_cast<double>(p.size());
  const double W = c.box_width;
  const int n_cols = std::max(1, static_cast<int>(std::floor(W / (2.0 * R_mean))));
  std::vector<double> top(static_cast<std::size_t>(n_cols), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    double x = p.x[i] - W * std::floor(p.x[i] / W);
    const int col = std::clamp(static_cast<int>(x / W * n_cols), 0, n_cols - 1);
    top[static_cast<std::size_t>(col)] = std::max(top[static_cast<std::size_t>(col)], p.y[i] + p.radius[i]);
  }
  double h = 0;
  for (double t : top) h += t;
  h /= n_cols;
  double Vs = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double R = p.radius[i];
    // height of the part of sphere i below y = h, clamped to [0, 2R]
    const double cap = std::clamp(h - (p.y[i] - R), 0.0, 2.0 * R);
    Vs += theory::pi * cap * cap * (3.0 * R - cap) / 3.0;  // spherical cap volume
  }
  r.surface_height = h;
  r.solid_volume = Vs;
  r.eps = 1.0 - Vs / (W * h * c.box_depth);
  return r;
}

}  // namespace fluidbed::dem
