#include "fluidbed/solver/dem/system.hpp"
#include "fluidbed/solver/parallel.hpp"

#include "fluidbed/solver/dem/stability.hpp"
#include "force_sweep.hpp"
#include "fluidbed/theory/constants.hpp"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <limits>
#include <cmath>
#include <sstream>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace fluidbed::dem {

namespace {

/// Moment of inertia of a solid sphere, I = (2/5) m R^2.
constexpr double sphere_inertia_factor = 0.4;
/// Hertz elastic energy U = (8/15) E* sqrt(R*) delta^(5/2) (integral of Eq. (4.23)).
constexpr double hertz_energy_prefactor = 8.0 / 15.0;

/// Particles per block of the force sweep (on each thread): its slot outputs (~2.7 slots per
/// particle in a settled planar bed, 3 doubles each in the block buffer, besides the slot's
/// spring and the pair's state) stay within the 48 KiB L1 data cache.
constexpr std::int64_t sweep_block = 128;

double sphere_mass(double radius, double density) {
  return density * 4.0 / 3.0 * theory::pi * radius * radius * radius;
}

}  // namespace

DemSystem::DemSystem(DemConfig config) : config_(std::move(config)) {
  validate(config_);
  walls_ = box_walls(config_);
  for (const Wall& w : walls_)
    if (!(config_.mode == Mode::planar && w.z_wall)) active_walls_.push_back(w);
  n_species_ = static_cast<int>(config_.species.size());
  build_contact_params();
}

void DemSystem::build_contact_params() {
  // G* scales with E at fixed nu, so the ratios (PairRatios) do not change with the scale
  const double k = stiffness_scale_;
  const double c_pp = damping_coefficient(config_.restitution_pp, config_.damping_mapping);
  const double c_pw = damping_coefficient(config_.restitution_pw, config_.damping_mapping);
  pp_params_.clear(), pw_params_.clear(), pp_ratios_.clear();
  for (const Species& a : config_.species) {
    for (const Species& b : config_.species) {
      pp_params_.push_back({effective_modulus(k * a.E, a.nu, k * b.E, b.nu),
                            effective_shear_modulus(k * a.E, a.nu, k * b.E, b.nu), c_pp,
                            config_.friction_pp, config_.restitution_pp});
    }
    pw_params_.push_back({effective_modulus(k * a.E, a.nu, k * config_.E_wall, config_.nu_wall),
                          effective_shear_modulus(k * a.E, a.nu, k * config_.E_wall, config_.nu_wall),
                          c_pw, config_.friction_pw, config_.restitution_pw});
  }
  for (const ContactPairParams& cp : pp_params_) pp_ratios_.push_back(pair_ratios(cp));
}

void DemSystem::set_stiffness_scale(double scale) {
  if (!(scale > 0 && scale <= 1)) {
    std::ostringstream os;
    os << "dem: stiffness scale = " << scale << " is outside the allowed range (0, 1]";
    throw std::invalid_argument(os.str());
  }
  if (scale == stiffness_scale_) return;
  // the tangential springs keep their forces: k_t scales with E, so xi scales inversely
  const double keep = stiffness_scale_ / scale;
  for (auto* v : {&nl_.hx, &nl_.hy, &nl_.hz, &whx_, &why_, &whz_})
    for (double& x : *v) x *= keep;
  stiffness_scale_ = scale;
  build_contact_params();
  derive_pair_data();  // the slots' kn, cn
  dt_checked_ = false;
}

std::size_t DemSystem::add_particle(double x, double y, double z, double radius, int species,
                                    double vx, double vy, double vz) {
  auto bad = [](const std::string& key, double value, const std::string& range) {
    std::ostringstream os;
    os << "dem: particle " << key << " = " << value << " is outside the allowed range " << range;
    throw std::invalid_argument(os.str());
  };
  if (!(radius > 0 && radius < 0.5 * config_.box_width))
    bad("radius [m]", radius, "(0, box_width/2 = " + std::to_string(0.5 * config_.box_width) + ")");
  if (species < 0 || species >= n_species_)
    bad("species", species, "[0, " + std::to_string(n_species_ - 1) + "]");
  if (!(x >= 0 && x <= config_.box_width)) bad("x [m]", x, "[0, box_width]");
  if (!(y >= 0 && y <= config_.box_height)) bad("y [m]", y, "[0, box_height]");
  if (config_.mode == Mode::planar) {
    z = 0;
    vz = 0;
  } else if (!(std::fabs(z) <= 0.5 * config_.box_depth)) {
    bad("z [m]", z, "[-box_depth/2, box_depth/2]");
  }
  const double m = sphere_mass(radius, config_.species[static_cast<std::size_t>(species)].density);
  p_.x.push_back(x), p_.y.push_back(y), p_.z.push_back(z);
  p_.vx.push_back(vx), p_.vy.push_back(vy), p_.vz.push_back(vz);
  p_.wx.push_back(0), p_.wy.push_back(0), p_.wz.push_back(0);
  p_.fx.push_back(0), p_.fy.push_back(0), p_.fz.push_back(0);
  p_.tx.push_back(0), p_.ty.push_back(0), p_.tz.push_back(0);
  p_.fx_ext.push_back(0), p_.fy_ext.push_back(0), p_.fz_ext.push_back(0);
  p_.radius.push_back(radius);
  p_.mass.push_back(m);
  p_.inv_mass.push_back(1.0 / m);
  p_.inv_inertia.push_back(1.0 / (sphere_inertia_factor * m * radius * radius));
  p_.species.push_back(species);
  const std::size_t nw = active_walls_.size();
  whx_.resize(p_.size() * nw, 0.0);
  why_.resize(p_.size() * nw, 0.0);
  whz_.resize(p_.size() * nw, 0.0);
  max_radius_ = std::max(max_radius_, radius);
  one_radius_ = p_.size() == 1 || (one_radius_ && radius == p_.radius.front());
  need_build_ = true;
  forces_valid_ = false;
  dt_checked_ = false;
  return p_.size() - 1;
}

void DemSystem::set_dt(double dt) {
  DemConfig c = config_;
  c.dt = dt;
  validate(c);
  config_.dt = dt;
  dt_checked_ = false;
}

void DemSystem::scale_velocities(double factor) {
  for (auto* v : {&p_.vx, &p_.vy, &p_.vz, &p_.wx, &p_.wy, &p_.wz})
    for (double& x : *v) x *= factor;
}

void DemSystem::freeze() {
  std::fill(p_.vx.begin(), p_.vx.end(), 0.0);
  std::fill(p_.vy.begin(), p_.vy.end(), 0.0);
  std::fill(p_.vz.begin(), p_.vz.end(), 0.0);
  std::fill(p_.wx.begin(), p_.wx.end(), 0.0);
  std::fill(p_.wy.begin(), p_.wy.end(), 0.0);
  std::fill(p_.wz.begin(), p_.wz.end(), 0.0);
  forces_valid_ = false;
}

void DemSystem::check_time_step() {
  if (p_.size() == 0) return;
  if (!config_.allow_unstable_dt) {
    const StabilityReport r = stability_report(*this);
    if (!r.within_limit) {
      std::ostringstream os;
      os << "dem: dt = " << config_.dt << " s is beyond the stability limit: allowed dt <= "
         << r.dt_max << " s (omega*dt = " << r.omega_dt << " at the bed-bottom contact > "
         << r.omega_dt_allowed << " = dt_safety " << r.dt_safety << " x velocity-Verlet limit "
         << r.omega_dt_limit << "); use a smaller dt, or allow_unstable_dt "
         << "(--allow-unstable-dt) for stability studies";
      throw std::invalid_argument(os.str());
    }
  }
  dt_checked_ = true;
}

void DemSystem::run(std::int64_t n_steps) {
  for (std::int64_t s = 0; s < n_steps; ++s) step();
}

void DemSystem::step() {
  if (!dt_checked_) check_time_step();
  if (config_.mode == Mode::planar)
    step_impl<Mode::planar>();
  else
    step_impl<Mode::full3d>();
}

template <Mode M>
void DemSystem::step_impl() {
  constexpr bool planar = M == Mode::planar;
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  if (!forces_valid_) {
    if (need_build_) build_neighbors();
    forces_and_kick(true);  // history not advanced on this evaluation (dt_hist = 0)
    forces_valid_ = true;
  }
  const double dt = config_.dt;
  const double half = 0.5 * dt;
  double max_d2 = 0.0;
  const std::int64_t par_min = config_.parallel_min_particles;
  Particles& p = p_;
  const PairList& nl = nl_;
#pragma omp parallel for schedule(static) reduction(max : max_d2) if (n >= par_min) \
    num_threads(parallel::max_threads())
  for (std::int64_t i = 0; i < n; ++i) {
    const double im = p.inv_mass[i], iI = p.inv_inertia[i];
    p.vx[i] += half * p.fx[i] * im;
    p.vy[i] += half * p.fy[i] * im;
    p.wz[i] += half * p.tz[i] * iI;
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    const double ddx = p.x[i] - nl.x0[i], ddy = p.y[i] - nl.y0[i];
    double d2 = ddx * ddx + ddy * ddy;
    if constexpr (!planar) {
      p.vz[i] += half * p.fz[i] * im;
      p.wx[i] += half * p.tx[i] * iI;
      p.wy[i] += half * p.ty[i] * iI;
      p.z[i] += dt * p.vz[i];
      const double ddz = p.z[i] - nl.z0[i];
      d2 += ddz * ddz;
    }
    max_d2 = std::max(max_d2, d2);
  }
  const double half_skin = 0.5 * nl_.skin;
  if (need_build_ || max_d2 > half_skin * half_skin) build_neighbors();
  if (hook_) hook_(*this);
  forces_and_kick(false);
  time_ += dt;
  ++step_;
}

void DemSystem::forces_and_kick(bool first_evaluation) {
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  const auto nu = static_cast<std::size_t>(n);
  const std::size_t nw = active_walls_.size();
  if (wall_planes_.size() != nw) {
    wall_planes_.clear();
    for (const Wall& w : active_walls_) wall_planes_.push_back({w.nx, w.ny, w.nz, w.offset});
  }
  if (wall_flag_.size() != nu) {  // derived: a wall spring of the particle may be loaded
    wall_flag_.assign(nu, 0);
    for (std::size_t h = 0; h < nu * nw; ++h)
      if (whx_[h] != 0.0 || why_[h] != 0.0 || whz_[h] != 0.0) wall_flag_[h / nw] = 1;
  }
  Particles& p = p_;
  PairList& nl = nl_;
  sweep::Data d{};
  d.x = p.x.data(), d.y = p.y.data(), d.z = p.z.data();
  d.vx = p.vx.data(), d.vy = p.vy.data(), d.vz = p.vz.data();
  d.wx = p.wx.data(), d.wy = p.wy.data(), d.wz = p.wz.data();
  d.fx = p.fx.data(), d.fy = p.fy.data(), d.fz = p.fz.data();
  d.tx = p.tx.data(), d.ty = p.ty.data(), d.tz = p.tz.data();
  d.fx_ext = p.fx_ext.data(), d.fy_ext = p.fy_ext.data(), d.fz_ext = p.fz_ext.data();
  d.radius = p.radius.data(), d.mass = p.mass.data();
  d.inv_mass = p.inv_mass.data(), d.inv_inertia = p.inv_inertia.data();
  d.species = p.species.data();
  d.row_start = nl.row_start.data(), d.owner = nl.owner.data(), d.j = nl.j.data();
  d.inc_start = nl.inc_start.data(), d.inc = nl.inc.data(), d.inc_pos = nl.inc_pos.data();
  d.ifx = nl.ifx.data(), d.ify = nl.ify.data(), d.ifz = nl.ifz.data();
  d.imx = nl.imx.data(), d.imy = nl.imy.data(), d.imz = nl.imz.data();
  d.shift_x = nl.shift_x.data(), d.kn = nl.kn.data(), d.cn = nl.cn.data();
  d.hx = nl.hx.data(), d.hy = nl.hy.data(), d.hz = nl.hz.data();
  d.sfx = nl.fx.data(), d.sfy = nl.fy.data(), d.sfz = nl.fz.data();
  d.smx = nl.mx.data(), d.smy = nl.my.data(), d.smz = nl.mz.data();
  d.walls = wall_planes_.data(), d.nw = wall_planes_.size(), d.wparams = pw_params_.data();
  d.whx = whx_.data(), d.why = why_.data(), d.whz = whz_.data();
  d.wall_flag = wall_flag_.data();
  d.wall_box = true;
  for (int a = 0; a < 3; ++a) d.plus[a] = d.minus[a] = -std::numeric_limits<double>::infinity();
  for (const WallPlane& w : wall_planes_) {
    const double c[3] = {w.nx, w.ny, w.nz};
    int axis = -1, nonzero = 0;
    for (int a = 0; a < 3; ++a)
      if (c[a] != 0.0) ++nonzero, axis = a;
    if (nonzero != 1 || std::fabs(c[axis]) != 1.0) {
      d.wall_box = false;
      continue;
    }
    double& slot = c[axis] > 0 ? d.plus[axis] : d.minus[axis];
    if (slot != -std::numeric_limits<double>::infinity()) d.wall_box = false;
    slot = w.offset;
  }
  d.ratios = pp_ratios_.data(), d.ns = n_species_;
  for (auto* v : {&in_fx_, &in_fy_, &in_mz_})
    if (v->size() != nu) v->assign(nu, 0.0);
  d.afx = in_fx_.data(), d.afy = in_fy_.data(), d.amz = in_mz_.data();
  d.uniform = n > 0 && one_radius_;
  if (d.uniform && n_species_ == 1) {
    d.R0 = p.radius[0], d.m0 = p.mass[0], d.inv_m0 = p.inv_mass[0], d.inv_I0 = p.inv_inertia[0];
    // R* and m* as the slots' (derive_pair_data), so both paths give the same bits
    const double R_star = d.R0 * d.R0 / (d.R0 + d.R0), m_star = d.m0 * d.m0 / (d.m0 + d.m0);
    const ContactCoefficients c0 = contact_coefficients(pp_params_[0], R_star, m_star);
    d.kn0 = c0.kn, d.cn0 = c0.cn;
  }
  d.periodic = config_.periodic_x;
  d.one_species = n_species_ == 1;
  d.planar = config_.mode == Mode::planar;
  d.dt_hist = first_evaluation ? 0.0 : config_.dt;
  d.half = 0.5 * config_.dt;
  d.g = config_.gravity;
  d.vmax2 = config_.max_speed * config_.max_speed;
  d.overlap_ratio = config_.max_overlap_ratio;
  d.kick = !first_evaluation;

  sweep::Bad bad;
  int threads = 1;
#ifdef _OPENMP
  if (n >= config_.parallel_min_particles) threads = parallel::max_threads();
#endif
  const auto slot_of = [&](std::int64_t i) { return nl.row_start[static_cast<std::size_t>(i)]; };
  if (threads <= 1 || n == 0) {
    // blocks of particles, each evaluated and finished while its slots are in cache: a
    // particle's incoming slots belong to rows i < it, all evaluated by then
    for (std::int64_t b = 0; b < n; b += sweep_block) {
      const std::int64_t e = std::min(n, b + sweep_block);
      const auto slots = static_cast<std::size_t>(slot_of(e) - slot_of(b));
      if (block_buffer_.size() < 3 * slots) block_buffer_.resize(3 * slots);
      sweep::sweep_block(d, b, e, bad, block_buffer_.data());
    }
  } else {
    if (thread_buffers_.size() < static_cast<std::size_t>(threads))
      thread_buffers_.resize(static_cast<std::size_t>(threads));
    if (d.planar) {
      find_halo(threads);
      d.halo = halo_.data();
    }
#pragma omp parallel num_threads(threads)
    {
      sweep::Bad mine;
      std::int64_t t = 0, nt = 1;
#ifdef _OPENMP
      t = omp_get_thread_num();
      nt = omp_get_num_threads();
#endif
      if (d.planar) {
        // Ranges of about equal work (thread_begin_), in blocks as on one thread, each halo after
        // the barrier. A thread takes every nt-th range where the runtime gave fewer threads.
        std::vector<double>& buffer = thread_buffers_[static_cast<std::size_t>(t)];
        for (std::int64_t r = t; r < threads; r += nt) {
          const std::int64_t b = thread_begin_[static_cast<std::size_t>(r)];
          const std::int64_t e = thread_begin_[static_cast<std::size_t>(r) + 1];
          const std::int64_t quiet_b = halo_quiet_[2 * static_cast<std::size_t>(r)];
          const std::int64_t quiet_e = halo_quiet_[2 * static_cast<std::size_t>(r) + 1];
          for (std::int64_t bb = b; bb < e; bb += sweep_block) {
            const std::int64_t ee = std::min(e, bb + sweep_block);
            const auto slots = static_cast<std::size_t>(slot_of(ee) - slot_of(bb));
            if (buffer.size() < 3 * slots) buffer.resize(3 * slots);
            sweep::sweep_block(d, bb, ee, mine, buffer.data(), bb < quiet_b || ee > quiet_e);
          }
        }
#pragma omp barrier
        for (std::int64_t r = t; r < threads; r += nt)
          for (const auto& [hb, he] : halo_runs_[static_cast<std::size_t>(r)])
            sweep::finish_particles(d, hb, he, mine);
      } else {
        const std::int64_t b = n * t / nt, e = n * (t + 1) / nt;
        mine.pair = sweep::evaluate_pairs(d, slot_of(b), slot_of(e));
#pragma omp barrier
        sweep::finish_particles(d, b, e, mine);
      }
#pragma omp critical(fluidbed_dem_sweep_bad)
      {
        bad.pair = std::min(bad.pair, mine.pair);
        bad.particle = std::min(bad.particle, mine.particle);
      }
    }
  }
  if (bad.pair != sweep::no_index) {

    const auto it = std::upper_bound(nl.row_start.begin(), nl.row_start.end(), bad.pair);
    const auto i = static_cast<std::size_t>(it - nl.row_start.begin() - 1);
    const auto k = static_cast<std::size_t>(bad.pair);
    const auto j = static_cast<std::size_t>(nl.j[k]);
    const double dx = p.x[i] - p.x[j] + nl.shift_x[k];
    const double dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    const double delta = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
    std::ostringstream os;
    os << "overlap/R (pair with particle " << j << ")";
    report_instability(i, os.str().c_str(), delta / std::min(p.radius[i], p.radius[j]),
                       config_.max_overlap_ratio);
  }
  if (bad.particle != sweep::no_index) {
    const auto i = static_cast<std::size_t>(bad.particle);
    const double fsum = p.fx[i] + p.fy[i] + p.fz[i] + p.tz[i];
    const double pos = p.x[i] + p.y[i] + p.z[i];
    const double v = std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    if (!std::isfinite(pos)) report_instability(i, "position (non-finite)", pos, 0);
    if (!std::isfinite(fsum)) report_instability(i, "force (non-finite)", fsum, 0);
    if (!std::isfinite(v) || v > config_.max_speed)
      report_instability(i, "speed |v| [m/s]", v, config_.max_speed);
    double worst = 0;
    for (const Wall& wall : active_walls_) {
      const double dist = wall.nx * p.x[i] + wall.ny * p.y[i] + wall.nz * p.z[i] - wall.offset;
      worst = std::max(worst, (p.radius[i] - dist) / p.radius[i]);
    }
    report_instability(i, "wall overlap/R", worst, config_.max_overlap_ratio);
  }
}

// The threaded planar sweep's ranges and halo for `threads` ranges. Range r starts at the first
// particle i with i + row_start[i] >= r (n + pairs) / threads: about equal work (a particle's
// finish and its row's slots cost about the same). Particle i is in its range's halo (kept as
// runs) where its first incoming slot (the lowest row) lies before the range. Kept while the
// pair list and the thread count are the same (derive_pair_data resets it).
void DemSystem::find_halo(int threads) {
  const std::size_t n = p_.size();
  if (halo_threads_ == threads && halo_.size() == n) return;
  const PairList& nl = nl_;
  const auto nn = static_cast<std::int64_t>(n);
  const std::int64_t work = nn + static_cast<std::int64_t>(nl.pairs());
  thread_begin_.assign(static_cast<std::size_t>(threads) + 1, nn);
  for (std::int64_t r = 0; r < threads; ++r) {
    const std::int64_t target = work * r / threads;
    std::int64_t lo = 0, hi = nn;  // the first i in [0, n] with i + row_start[i] >= target
    while (lo < hi) {
      const std::int64_t mid = lo + (hi - lo) / 2;
      if (mid + nl.row_start[static_cast<std::size_t>(mid)] >= target) hi = mid;
      else lo = mid + 1;
    }
    thread_begin_[static_cast<std::size_t>(r)] = lo;
  }
  halo_.assign(n, 0);
  halo_runs_.assign(static_cast<std::size_t>(threads), {});
  halo_quiet_.assign(2 * static_cast<std::size_t>(threads), 0);
  for (std::int64_t r = 0; r < threads; ++r) {
    const std::int64_t b = thread_begin_[static_cast<std::size_t>(r)];
    const std::int64_t e = thread_begin_[static_cast<std::size_t>(r) + 1];
    for (std::int64_t i = b; i < e; ++i) {
      const std::int32_t q0 = nl.inc_start[static_cast<std::size_t>(i)];
      if (q0 < nl.inc_start[static_cast<std::size_t>(i) + 1] &&
          nl.owner[static_cast<std::size_t>(nl.inc[static_cast<std::size_t>(q0)])] < b) {
        halo_[static_cast<std::size_t>(i)] = 1;
        auto& runs = halo_runs_[static_cast<std::size_t>(r)];
        const auto ii = static_cast<std::int32_t>(i);
        if (!runs.empty() && runs.back().second == ii)
          ++runs.back().second;
        else
          runs.push_back({ii, ii + 1});
      }
    }
    // The quiet rows [after the range's last halo particle, before the first row with a
    // partner beyond the range): their slots touch no halo particle, so their blocks skip the
    // halo's test per slot.
    const auto& runs = halo_runs_[static_cast<std::size_t>(r)];
    std::int64_t quiet_e = e;
    for (auto k = static_cast<std::size_t>(nl.row_start[static_cast<std::size_t>(b)]);
         k < static_cast<std::size_t>(nl.row_start[static_cast<std::size_t>(e)]); ++k)
      if (nl.j[k] >= e) quiet_e = std::min<std::int64_t>(quiet_e, nl.owner[k]);
    halo_quiet_[2 * static_cast<std::size_t>(r)] = runs.empty() ? b : runs.back().second;
    halo_quiet_[2 * static_cast<std::size_t>(r) + 1] = quiet_e;
  }
  halo_threads_ = threads;
}

void DemSystem::report_instability(std::size_t i, const char* quantity, double value,
                                   double limit) const {
  std::ostringstream os;
  os << "dem: unstable run: " << quantity << " = " << value;
  if (limit > 0) os << " exceeds the limit " << limit;
  os << " at step " << step_ + 1 << " (t = " << time_ + config_.dt << " s), particle " << i
     << " at (x, y, z) = (" << p_.x[i] << ", " << p_.y[i] << ", " << p_.z[i]
     << ") m; dt = " << config_.dt << " s";
  throw DemInstability(os.str());
}

}  // namespace fluidbed::dem
