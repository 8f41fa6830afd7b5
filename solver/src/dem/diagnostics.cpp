// DemSystem diagnostics (energies, contact statistics) and the binary checkpoint.
#include "fluidbed/solver/dem/system.hpp"
#include "fluidbed/solver/binary_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace fluidbed::dem {

namespace {
constexpr double hertz_energy_prefactor = 8.0 / 15.0;  // U = 8/15 E* sqrt(R*) delta^(5/2)
constexpr double inertia_factor = 0.4;                 // I = 2/5 m R^2
constexpr char checkpoint_magic[8] = {'F', 'B', 'D', 'E', 'M', '0', '0', '1'};

// Calls fn(i, j, overlap, R_i + R_j) for every listed pair in contact (diagnostics, serial).
template <class Fn>
void for_each_touching_pair(const Particles& p, const PairList& nl, Fn&& fn) {
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i) {
    for (auto k = static_cast<std::size_t>(nl.row_start[i]);
         k < static_cast<std::size_t>(nl.row_start[i + 1]); ++k) {
      const auto j = static_cast<std::size_t>(nl.j[k]);
      const double dx = p.x[i] - p.x[j] + nl.shift_x[k], dy = p.y[i] - p.y[j],
                   dz = p.z[i] - p.z[j];
      const double rs = p.radius[i] + p.radius[j];
      const double delta = rs - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (delta > 0) fn(i, j, delta, rs);
    }
  }
}
}  // namespace

EnergyReport DemSystem::energy() const {
  EnergyReport r;
  const Particles& p = p_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = p.mass[i], I = inertia_factor * m * p.radius[i] * p.radius[i];
    r.kinetic_translational += 0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    r.kinetic_rotational += 0.5 * I * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
    r.potential_gravity += m * config_.gravity * p.y[i];
    for (const Wall& w : active_walls_) {
      const double delta = p.radius[i] - (w.nx * p.x[i] + w.ny * p.y[i] + w.nz * p.z[i] - w.offset);
      if (delta > 0)
        r.elastic += hertz_energy_prefactor * wall_params(p.species[i]).E_star *
                     std::sqrt(p.radius[i]) * delta * delta * std::sqrt(delta);
    }
  }
  for_each_touching_pair(p, nl_, [&](std::size_t i, std::size_t j, double delta, double rs) {
    const double R_star = p.radius[i] * p.radius[j] / rs;
    r.elastic += hertz_energy_prefactor * pair_params(p.species[i], p.species[j]).E_star *
                 std::sqrt(R_star) * delta * delta * std::sqrt(delta);
  });
  return r;
}

DemSystem::ContactStats DemSystem::contact_stats() const {
  ContactStats s;
  const Particles& p = p_;
  const double dt = config_.dt;
  std::vector<double> k_sum(p.size(), 0.0);
  auto consider = [&](double delta, double E_star, double R_star, double m_star, bool wall) {
    s.max_overlap = std::max(s.max_overlap, delta);
    const double k = hertz_normal_stiffness(E_star, std::sqrt(R_star * delta));
    const double h = std::sqrt(k / m_star) * dt;
    if (h > s.max_omega_dt) {
      s.max_omega_dt = h;
      s.max_omega_is_wall = wall;
    }
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (const Wall& w : active_walls_) {
      const double delta = p.radius[i] - (w.nx * p.x[i] + w.ny * p.y[i] + w.nz * p.z[i] - w.offset);
      if (delta > 0) {
        ++s.wall_contacts;
        const ContactPairParams& wp = wall_params(p.species[i]);
        consider(delta, wp.E_star, p.radius[i], p.mass[i], true);
        const double a = std::sqrt(p.radius[i] * delta);
        k_sum[i] += hertz_normal_stiffness(wp.E_star, a) +
                    (wp.mu > 0 ? mindlin_tangential_stiffness(wp.G_star, a) : 0.0);
      }
    }
  }
  for_each_touching_pair(p, nl_, [&](std::size_t i, std::size_t j, double delta, double rs) {
    ++s.pair_contacts;
    const ContactPairParams& pp = pair_params(p.species[i], p.species[j]);
    const double R_star = p.radius[i] * p.radius[j] / rs;
    consider(delta, pp.E_star, R_star, p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]), false);
    const double a = std::sqrt(R_star * delta);
    const double k_pair = hertz_normal_stiffness(pp.E_star, a) +
                          (pp.mu > 0 ? mindlin_tangential_stiffness(pp.G_star, a) : 0.0);
    k_sum[i] += k_pair;
    k_sum[j] += k_pair;
  });
  for (std::size_t i = 0; i < p.size(); ++i)
    s.bed_omega_dt = std::max(s.bed_omega_dt, std::sqrt(2.0 * k_sum[i] / p.mass[i]) * dt);
  return s;
}

namespace {

using Writer = io::BinaryWriter;
using Reader = io::BinaryReader;

template <class IO, class P, class L>
void visit_state(IO& io, P& p, L& nl) {
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.wx, &p.wy, &p.wz, &p.fx, &p.fy,
                  &p.fz, &p.tx, &p.ty, &p.tz, &p.fx_ext, &p.fy_ext, &p.fz_ext, &p.radius,
                  &p.mass, &p.inv_mass, &p.inv_inertia})
    io.vec(*v);
  io.vec(p.species);
  io.vec(nl.row_start), io.vec(nl.j), io.vec(nl.shift_x);
  for (auto* v : {&nl.hx, &nl.hy, &nl.hz, &nl.fx, &nl.fy, &nl.fz, &nl.mx, &nl.my, &nl.mz, &nl.x0,
                  &nl.y0, &nl.z0})
    io.vec(*v);
  io.vec(nl.inc_start), io.vec(nl.inc);
  io.pod(nl.skin), io.pod(nl.builds);
}

}  // namespace

void DemSystem::save_checkpoint(const std::string& path) const {
  Writer w(path);
  for (char c : checkpoint_magic) w.pod(c);
  w.pod(static_cast<std::int32_t>(config_.mode));
  w.pod(config_.dt);
  w.pod(static_cast<std::uint64_t>(active_walls_.size()));
  w.pod(time_), w.pod(step_), w.pod(max_radius_);
  const std::uint8_t flags = static_cast<std::uint8_t>((need_build_ ? 1 : 0) | (forces_valid_ ? 2 : 0));
  w.pod(flags);
  visit_state(w, p_, nl_);
  w.vec(whx_), w.vec(why_), w.vec(whz_);
  w.finish();
}

void DemSystem::load_checkpoint(const std::string& path) {
  Reader r(path);
  char magic[sizeof(checkpoint_magic)];
  for (char& c : magic) r.pod(c);
  if (std::memcmp(magic, checkpoint_magic, sizeof magic) != 0)
    throw std::runtime_error("dem: checkpoint: '" + path + "' is not a fluidbed DEM checkpoint");
  std::int32_t mode = 0;
  double dt = 0;
  std::uint64_t nw = 0;
  r.pod(mode), r.pod(dt), r.pod(nw);
  // dt may differ (e.g. a settled bed continued at another dt); then forces are still those
  // of the saved state and the run is a restart at the new dt
  if (mode != static_cast<std::int32_t>(config_.mode) || nw != active_walls_.size()) {
    std::ostringstream os;
    os << "dem: checkpoint: '" << path << "' was written with mode " << mode << ", dt = " << dt
       << " s, " << nw << " walls; this system has mode " << static_cast<int>(config_.mode)
       << ", dt = " << config_.dt << " s, " << active_walls_.size() << " walls";
    throw std::runtime_error(os.str());
  }
  r.pod(time_), r.pod(step_), r.pod(max_radius_);
  std::uint8_t flags = 0;
  r.pod(flags);
  need_build_ = (flags & 1) != 0;
  forces_valid_ = (flags & 2) != 0;
  visit_state(r, p_, nl_);
  r.vec(whx_), r.vec(why_), r.vec(whz_);
  one_radius_ = std::all_of(p_.radius.begin(), p_.radius.end(),
                            [&](double x) { return x == p_.radius.front(); });
  dt_checked_ = false;
  (void)dt;
  // Planar checkpoints written before hz held the signed spring length s (xi = s t, see
  // neighbor_list.hpp) have hz = 0 beside a non-zero xi: recover s from xi and the current
  // tangent. (Where hz is written by the force sweep, xi = 0 whenever s = 0.)
  if (config_.mode == Mode::planar && nl_.row_start.size() == p_.size() + 1) {
    const Particles& p = p_;
    for (std::size_t i = 0; i + 1 < nl_.row_start.size(); ++i) {
      for (auto k = static_cast<std::size_t>(nl_.row_start[i]);
           k < static_cast<std::size_t>(nl_.row_start[i + 1]); ++k) {
        if (nl_.hz[k] != 0.0 || (nl_.hx[k] == 0.0 && nl_.hy[k] == 0.0)) continue;
        const auto j = static_cast<std::size_t>(nl_.j[k]);
        const double dx = p.x[i] - p.x[j] + nl_.shift_x[k], dy = p.y[i] - p.y[j];
        const double proj = nl_.hy[k] * dx - nl_.hx[k] * dy;  // xi . t |d|, t = (-n_y, n_x)
        const double len = std::sqrt(nl_.hx[k] * nl_.hx[k] + nl_.hy[k] * nl_.hy[k]);
        nl_.hz[k] = proj < 0.0 ? -len : len;
      }
    }
  }
  derive_pair_data();
  wall_flag_.clear();  // re-derived from the wall history by the next force sweep
}

}  // namespace fluidbed::dem
