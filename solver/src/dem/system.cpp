#include "fluidbed/solver/dem/system.hpp"
#include "fluidbed/solver/parallel.hpp"

#include "fluidbed/solver/dem/stability.hpp"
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
constexpr int no_index = INT_MAX;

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
  const double c_pp = damping_coefficient(config_.restitution_pp, config_.damping_mapping);
  const double c_pw = damping_coefficient(config_.restitution_pw, config_.damping_mapping);
  for (const Species& a : config_.species) {
    for (const Species& b : config_.species) {
      pp_params_.push_back({effective_modulus(a.E, a.nu, b.E, b.nu),
                            effective_shear_modulus(a.E, a.nu, b.E, b.nu), c_pp,
                            config_.friction_pp, config_.restitution_pp});
    }
    pw_params_.push_back({effective_modulus(a.E, a.nu, config_.E_wall, config_.nu_wall),
                          effective_shear_modulus(a.E, a.nu, config_.E_wall, config_.nu_wall),
                          c_pw, config_.friction_pw, config_.restitution_pw});
  }
  for (const ContactPairParams& cp : pp_params_) pp_ratios_.push_back(pair_ratios(cp));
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
    forces_and_kick<M>(true);  // history not advanced on this evaluation (dt_hist = 0)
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
  forces_and_kick<M>(false);
  time_ += dt;
  ++step_;
}

namespace {

/// Everything the force sweep reads and writes (raw pointers into the SoA arrays).
struct SweepData {
  // particles
  double *x, *y, *z, *vx, *vy, *vz, *wx, *wy, *wz, *fx, *fy, *fz, *tx, *ty, *tz;
  const double *fx_ext, *fy_ext, *fz_ext, *radius, *mass, *inv_mass, *inv_inertia;
  const int* species;
  // pair list
  const std::int32_t *row_start, *j, *inc_start, *inc;
  const double *shift_x, *kn, *cn;
  double *hx, *hy, *hz;
  double *sfx, *sfy, *sfz, *smx, *smy, *smz;  // slot outputs (two-pass sweep)
  // per-particle sums: incoming pairs (one-pass sweep) or own row (two-pass sweep); zero
  // between sweeps
  double *afx, *afy, *afz, *alx, *aly, *alz;
  // walls
  const WallPlane* walls;
  std::size_t nw;
  // all walls axis-aligned, one per direction: a particle with c_a - plus[a] >= R and
  // -c_a - minus[a] >= R on every axis touches none (exactly the test n . x - offset >= R)
  bool wall_box;
  double plus[3], minus[3];
  std::uint8_t* wall_flag;  ///< particle touched a wall at the last evaluation (history may be set)
  const ContactPairParams* wparams;
  double *whx, *why, *whz;
  // contact constants per species pair
  const PairRatios* ratios;
  int ns;
  double dt_hist, half, g, vmax2, overlap_ratio;
  bool kick;
};

struct SweepBad {
  int pair = no_index;      ///< smallest slot with a bad overlap
  int particle = no_index;  ///< smallest particle with a bad wall overlap, speed or NaN
};

/// Pair forces of one contact, on i (the partner gets minus), and the torque lever n x F_t.
struct PairForce {
  double fx = 0, fy = 0, fz = 0, lx = 0, ly = 0, lz = 0;
};

/// The force sweep over particles b..e.
///  Pass 0 (one thread): row i's pairs, their forces added to i's own sum and scattered to the
///    partners' incoming sums (partners j > i: complete when their row comes), then particle
///    i is finished (walls, total force, kick, checks).
///  Pass 1 (several threads, rows): pair forces to the slot outputs, own sums per particle.
///  Pass 2 (several threads, particles): incoming sums gathered from the slots, in slot order,
///    then finished as in pass 0.
/// Both orders add, per particle, (external + sum of incoming in slot order) + sum of own row
/// in slot order, then walls in order: the result is bitwise the same for any thread count.
template <Mode M, bool Periodic, bool OneSpecies, int Pass>
void sweep(const SweepData& d, std::int64_t b, std::int64_t e, SweepBad& bad) {
  constexpr bool planar = M == Mode::planar;
  double* __restrict x = d.x;
  double* __restrict y = d.y;
  double* __restrict z = d.z;
  double* __restrict vx = d.vx;
  double* __restrict vy = d.vy;
  double* __restrict vz = d.vz;
  double* __restrict wx = d.wx;
  double* __restrict wy = d.wy;
  double* __restrict wz = d.wz;
  const double* __restrict radius = d.radius;
  const int* __restrict species = d.species;
  const std::int32_t* __restrict row_start = d.row_start;
  const std::int32_t* __restrict jj = d.j;
  const double* __restrict shift_x = d.shift_x;
  const double* __restrict kn_slot = d.kn;
  const double* __restrict cn_slot = d.cn;
  double* __restrict hx = d.hx;
  double* __restrict hy = d.hy;
  double* __restrict hz = d.hz;
  double* __restrict afx = d.afx;
  double* __restrict afy = d.afy;
  double* __restrict afz = d.afz;
  double* __restrict alx = d.alx;
  double* __restrict aly = d.aly;
  double* __restrict alz = d.alz;
  double* __restrict sfx = d.sfx;
  double* __restrict sfy = d.sfy;
  double* __restrict sfz = d.sfz;
  double* __restrict smx = d.smx;
  double* __restrict smy = d.smy;
  double* __restrict smz = d.smz;
  const PairRatios* __restrict ratios = d.ratios;
  constexpr bool one_species = OneSpecies;
  const int ns = d.ns;
  const PairRatios pr0 = ratios[0];
  // the finishing part's constants and arrays, in locals (stores cannot alias them)
  const double* __restrict fx_ext = d.fx_ext;
  const double* __restrict fy_ext = d.fy_ext;
  const double* __restrict fz_ext = d.fz_ext;
  const double* __restrict mass = d.mass;
  const double* __restrict inv_mass = d.inv_mass;
  const double* __restrict inv_inertia = d.inv_inertia;
  double* __restrict fx_out = d.fx;
  double* __restrict fy_out = d.fy;
  double* __restrict fz_out = d.fz;
  double* __restrict tx_out = d.tx;
  double* __restrict ty_out = d.ty;
  double* __restrict tz_out = d.tz;
  std::uint8_t* __restrict wall_flag = d.wall_flag;
  const bool wall_box = d.wall_box;
  const double px = d.plus[0], py = d.plus[1], pz = d.plus[2];
  const double mx = d.minus[0], my = d.minus[1], mz = d.minus[2];
  const double half = d.half, grav = d.g, vmax2 = d.vmax2;
  const bool kick = d.kick;
  const double dt_hist = d.dt_hist;
  const double overlap_ratio = d.overlap_ratio;

  for (std::int64_t i = b; i < e; ++i) {
    double ofx = 0.0, ofy = 0.0, ofz = 0.0, olx = 0.0, oly = 0.0, olz = 0.0;
    if constexpr (Pass != 2) {
      const double xi = x[i], yi = y[i], Ri = radius[i];
      const double vxi = vx[i], vyi = vy[i], wzi = wz[i];
      double zi = 0.0, vzi = 0.0, wxi = 0.0, wyi = 0.0;
      if constexpr (!planar) zi = z[i], vzi = vz[i], wxi = wx[i], wyi = wy[i];
      const int si = one_species ? 0 : species[i];
      const std::int32_t k_end = row_start[i + 1];
      for (std::int32_t k = row_start[i]; k < k_end; ++k) {
        const std::int32_t j = jj[k];
        double dx = xi - x[j];
        if constexpr (Periodic) dx += shift_x[k];
        const double dy = yi - y[j];
        const double Rj = radius[j];
        const double r_sum = Ri + Rj;
        double r2 = dx * dx + dy * dy;
        double dz = 0.0;
        if constexpr (!planar) {
          dz = zi - z[j];
          r2 += dz * dz;
        }
        if (r2 >= r_sum * r_sum) {  // not touching: no force, the spring is released
          hx[k] = 0.0, hy[k] = 0.0, hz[k] = 0.0;
          if constexpr (Pass == 1) {
            sfx[k] = 0.0, sfy[k] = 0.0, smz[k] = 0.0;
            if constexpr (!planar) sfz[k] = 0.0, smx[k] = 0.0, smy[k] = 0.0;
          }
          continue;
        }
        const double dist = std::sqrt(r2);
        const double delta = r_sum - dist;
        if (!(dist > 0.0) || delta > overlap_ratio * std::min(Ri, Rj)) {
          bad.pair = std::min(bad.pair, static_cast<int>(k));
          continue;
        }
        const double inv = 1.0 / dist;
        const PairRatios pr = one_species ? pr0 : ratios[si * ns + species[j]];
        // Hertz + dashpot (contact_model.hpp): F_ne = 4/3 E* sqrt(R*) delta^(3/2) and
        // eta_n = c sqrt(S_n m*) = c sqrt(2 E* sqrt(R*) m*) delta^(1/4); Mindlin k_t = 8 G* a =
        // (6 G*/E*) kn sqrt(delta), eta_t = c sqrt(k_t m*) = sqrt(4 G*/E*) eta_n
        const double sd = std::sqrt(delta > 0.0 ? delta : 0.0);
        const double q = std::sqrt(sd);
        const double kn = kn_slot[k];
        const double eta_n = cn_slot[k] * q;
        PairForce out;
        if constexpr (planar) {
          const double nx = dx * inv, ny = dy * inv;
          const double wR = Ri * wzi + Rj * wz[j];
          const double vcx = (vxi - vx[j]) + wR * ny;
          const double vcy = (vyi - vy[j]) - wR * nx;
          const double v_n = vcx * nx + vcy * ny;
          const double v_t = vcy * nx - vcx * ny;  // along t = (-n_y, n_x)
          double F_n = kn * delta * sd - eta_n * v_n;
          F_n = F_n > 0.0 ? F_n : 0.0;
          double f = 0.0, s = 0.0;
          if (pr.mu > 0.0) {
            const double k_t = pr.kt * kn * sd;
            const double eta_t = pr.eta_t * eta_n;
            // history rotated onto the new tangent, length kept: xi = s_old t_old -> +-|s| t
            const double proj = hy[k] * nx - hx[k] * ny;
            const double len = std::fabs(hz[k]);
            s = proj > 0.0 ? len : (proj < 0.0 ? -len : 0.0);
            s += dt_hist * v_t;
            f = -k_t * s - eta_t * v_t;
            const double limit = pr.mu * F_n;
            if (std::fabs(f) > limit) {  // Coulomb cap, spring reset to the capped force
              f = std::copysign(limit, f);
              s = -(f + eta_t * v_t) / k_t;
            }
          }
          hx[k] = -s * ny, hy[k] = s * nx, hz[k] = s;
          out.fx = F_n * nx - f * ny;
          out.fy = F_n * ny + f * nx;
          out.lz = f;  // n x (f t) = f
        } else {
          const V3 nrm{dx * inv, dy * inv, dz * inv};
          const V3 wR{Ri * wxi + Rj * wx[j], Ri * wyi + Rj * wy[j], Ri * wzi + Rj * wz[j]};
          const V3 dv{vxi - vx[j], vyi - vy[j], vzi - vz[j]};
          const V3 vc = dv - cross(wR, nrm);
          const double v_n = dot(vc, nrm);
          const V3 v_t = vc - v_n * nrm;
          double F_n = kn * delta * sd - eta_n * v_n;
          F_n = F_n > 0.0 ? F_n : 0.0;
          V3 xi_t{}, F_t{};
          if (pr.mu > 0.0) {
            const double k_t = pr.kt * kn * sd;
            const double eta_t = pr.eta_t * eta_n;
            xi_t = project_history(V3{hx[k], hy[k], hz[k]}, nrm) + dt_hist * v_t;
            F_t = mindlin_tangential_force(k_t, eta_t, xi_t, v_t);
            coulomb_limit(pr.mu, F_n, k_t, eta_t, v_t, F_t, xi_t);
          }
          hx[k] = xi_t.x, hy[k] = xi_t.y, hz[k] = xi_t.z;
          out.fx = F_n * nrm.x + F_t.x;
          out.fy = F_n * nrm.y + F_t.y;
          out.fz = F_n * nrm.z + F_t.z;
          const V3 lever = cross(nrm, F_t);
          out.lx = lever.x, out.ly = lever.y, out.lz = lever.z;
        }
        ofx += out.fx, ofy += out.fy, olz += out.lz;
        if constexpr (!planar) ofz += out.fz, olx += out.lx, oly += out.ly;
        if constexpr (Pass == 0) {
          afx[j] -= out.fx, afy[j] -= out.fy, alz[j] += out.lz;
          if constexpr (!planar) afz[j] -= out.fz, alx[j] += out.lx, aly[j] += out.ly;
        } else {
          sfx[k] = out.fx, sfy[k] = out.fy, smz[k] = out.lz;
          if constexpr (!planar) sfz[k] = out.fz, smx[k] = out.lx, smy[k] = out.ly;
        }
      }
      if constexpr (Pass == 1) {
        afx[i] = ofx, afy[i] = ofy, alz[i] = olz;
        if constexpr (!planar) afz[i] = ofz, alx[i] = olx, aly[i] = oly;
        continue;
      }
    }
    // incoming sums
    double ifx = 0.0, ify = 0.0, ifz = 0.0, ilx = 0.0, ily = 0.0, ilz = 0.0;
    if constexpr (Pass == 0) {
      ifx = afx[i], ify = afy[i], ilz = alz[i];
      afx[i] = 0.0, afy[i] = 0.0, alz[i] = 0.0;
      if constexpr (!planar) {
        ifz = afz[i], ilx = alx[i], ily = aly[i];
        afz[i] = 0.0, alx[i] = 0.0, aly[i] = 0.0;
      }
    } else if constexpr (Pass == 2) {
      ofx = afx[i], ofy = afy[i], olz = alz[i];
      afx[i] = 0.0, afy[i] = 0.0, alz[i] = 0.0;
      if constexpr (!planar) {
        ofz = afz[i], olx = alx[i], oly = aly[i];
        afz[i] = 0.0, alx[i] = 0.0, aly[i] = 0.0;
      }
      const std::int32_t e_end = d.inc_start[i + 1];
      for (std::int32_t q = d.inc_start[i]; q < e_end; ++q) {
        const std::int32_t slot = d.inc[q];
        ifx -= sfx[slot], ify -= sfy[slot], ilz += smz[slot];
        if constexpr (!planar) ifz -= sfz[slot], ilx += smx[slot], ily += smy[slot];
      }
    }
    if constexpr (Pass != 1) {
      // finish particle i: external + gravity + pairs, walls, kick, checks
      const double Ri = radius[i], mi = mass[i];
      const double xi = x[i], yi = y[i];
      const double zi = planar ? 0.0 : z[i];
      double fx = (fx_ext[i] + ifx) + ofx;
      double fy = ((fy_ext[i] - mi * grav) + ify) + ofy;
      double fz = 0.0;
      if constexpr (!planar) fz = (fz_ext[i] + ifz) + ofz;
      double tx = 0.0, ty = 0.0, tz = 0.0;
      const ContactPairParams& wp = d.wparams[one_species ? 0 : species[i]];
      bool clear = wall_box && xi - px >= Ri && -xi - mx >= Ri && yi - py >= Ri && -yi - my >= Ri;
      if constexpr (!planar) clear = clear && zi - pz >= Ri && -zi - mz >= Ri;
      if (clear) {
        if (wall_flag[i]) {  // left the walls: springs released
          for (std::size_t w = 0; w < d.nw; ++w) {
            const std::size_t h = static_cast<std::size_t>(i) * d.nw + w;
            d.whx[h] = 0.0, d.why[h] = 0.0;
            if constexpr (!planar) d.whz[h] = 0.0;
          }
          wall_flag[i] = 0;
        }
      }
      bool touched = false;
      for (std::size_t w = 0; w < (clear ? 0 : d.nw); ++w) {
        const WallPlane wall = d.walls[w];
        double dist = wall.nx * xi + wall.ny * yi - wall.offset;
        if constexpr (!planar) dist += wall.nz * zi;
        const double delta = Ri - dist;
        const std::size_t h = static_cast<std::size_t>(i) * d.nw + w;
        if (delta <= 0.0) {
          d.whx[h] = 0.0, d.why[h] = 0.0;
          if constexpr (!planar) d.whz[h] = 0.0;
          continue;
        }
        touched = true;
        if (delta > overlap_ratio * Ri) bad.particle = std::min(bad.particle, static_cast<int>(i));
        if constexpr (planar) {
          const V2 nrm{wall.nx, wall.ny};
          const ContactGeometry<V2> gw = planar_wall_geometry(nrm, delta, {vx[i], vy[i]}, Ri * wz[i]);
          V2 hist{d.whx[h], d.why[h]};
          const ContactForce<V2> cf = evaluate_contact(wp, gw, Ri, mi, dt_hist, hist);
          d.whx[h] = hist.x, d.why[h] = hist.y;
          fx += cf.F_n * nrm.x + cf.F_t.x;
          fy += cf.F_n * nrm.y + cf.F_t.y;
          tz -= Ri * cross_z(nrm, cf.F_t);
        } else {
          const V3 nrm{wall.nx, wall.ny, wall.nz};
          const ContactGeometry<V3> gw = full3d_wall_geometry(
              nrm, delta, {vx[i], vy[i], vz[i]}, {Ri * wx[i], Ri * wy[i], Ri * wz[i]});
          V3 hist{d.whx[h], d.why[h], d.whz[h]};
          const ContactForce<V3> cf = evaluate_contact(wp, gw, Ri, mi, dt_hist, hist);
          d.whx[h] = hist.x, d.why[h] = hist.y, d.whz[h] = hist.z;
          fx += cf.F_n * nrm.x + cf.F_t.x;
          fy += cf.F_n * nrm.y + cf.F_t.y;
          fz += cf.F_n * nrm.z + cf.F_t.z;
          const V3 lever = cross(nrm, cf.F_t);
          tx -= Ri * lever.x, ty -= Ri * lever.y, tz -= Ri * lever.z;
        }
      }
      if (!clear) wall_flag[i] = touched ? 1 : 0;
      tz -= Ri * (ilz + olz);
      if constexpr (!planar) {
        tx -= Ri * (ilx + olx);
        ty -= Ri * (ily + oly);
      }
      fx_out[i] = fx, fy_out[i] = fy, tz_out[i] = tz;
      if constexpr (!planar) fz_out[i] = fz, tx_out[i] = tx, ty_out[i] = ty;
      double vxn = vx[i], vyn = vy[i], vzn = 0.0;
      if (kick) {
        const double im = inv_mass[i], iI = inv_inertia[i];
        vxn += half * fx * im;
        vyn += half * fy * im;
        vx[i] = vxn, vy[i] = vyn;
        wz[i] += half * tz * iI;
        if constexpr (!planar) {
          vzn = vz[i] + half * fz * im;
          vz[i] = vzn;
          wx[i] += half * tx * iI;
          wy[i] += half * ty * iI;
        }
      } else if constexpr (!planar) {
        vzn = vz[i];
      }
      double v2 = vxn * vxn + vyn * vyn;
      if constexpr (!planar) v2 += vzn * vzn;
      double sum = fx + fy + tz + xi + yi;
      if constexpr (!planar) sum += fz + zi;
      if (!(v2 <= vmax2) || !std::isfinite(sum))
        bad.particle = std::min(bad.particle, static_cast<int>(i));
    }
  }
}

}  // namespace


template <Mode M>
void DemSystem::forces_and_kick(bool first_evaluation) {
  const bool one = n_species_ == 1;
  if (config_.periodic_x)
    one ? forces_and_kick_impl<M, true, true>(first_evaluation)
        : forces_and_kick_impl<M, true, false>(first_evaluation);
  else
    one ? forces_and_kick_impl<M, false, true>(first_evaluation)
        : forces_and_kick_impl<M, false, false>(first_evaluation);
}

template <Mode M, bool Periodic, bool OneSpecies>
void DemSystem::forces_and_kick_impl(bool first_evaluation) {
  const std::int64_t n = static_cast<std::int64_t>(p_.size());
  const auto nu = static_cast<std::size_t>(n);
  for (auto* v : {&acc_fx_, &acc_fy_, &acc_fz_, &acc_lx_, &acc_ly_, &acc_lz_})
    if (v->size() != nu) v->assign(nu, 0.0);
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
  SweepData d{};
  d.x = p.x.data(), d.y = p.y.data(), d.z = p.z.data();
  d.vx = p.vx.data(), d.vy = p.vy.data(), d.vz = p.vz.data();
  d.wx = p.wx.data(), d.wy = p.wy.data(), d.wz = p.wz.data();
  d.fx = p.fx.data(), d.fy = p.fy.data(), d.fz = p.fz.data();
  d.tx = p.tx.data(), d.ty = p.ty.data(), d.tz = p.tz.data();
  d.fx_ext = p.fx_ext.data(), d.fy_ext = p.fy_ext.data(), d.fz_ext = p.fz_ext.data();
  d.radius = p.radius.data(), d.mass = p.mass.data();
  d.inv_mass = p.inv_mass.data(), d.inv_inertia = p.inv_inertia.data();
  d.species = p.species.data();
  d.row_start = nl.row_start.data(), d.j = nl.j.data();
  d.inc_start = nl.inc_start.data(), d.inc = nl.inc.data();
  d.shift_x = nl.shift_x.data(), d.kn = nl.kn.data(), d.cn = nl.cn.data();
  d.hx = nl.hx.data(), d.hy = nl.hy.data(), d.hz = nl.hz.data();
  d.sfx = nl.fx.data(), d.sfy = nl.fy.data(), d.sfz = nl.fz.data();
  d.smx = nl.mx.data(), d.smy = nl.my.data(), d.smz = nl.mz.data();
  d.afx = acc_fx_.data(), d.afy = acc_fy_.data(), d.afz = acc_fz_.data();
  d.alx = acc_lx_.data(), d.aly = acc_ly_.data(), d.alz = acc_lz_.data();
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
  d.dt_hist = first_evaluation ? 0.0 : config_.dt;
  d.half = 0.5 * config_.dt;
  d.g = config_.gravity;
  d.vmax2 = config_.max_speed * config_.max_speed;
  d.overlap_ratio = config_.max_overlap_ratio;
  d.kick = !first_evaluation;

  SweepBad bad;
  int threads = 1;
#ifdef _OPENMP
  if (n >= config_.parallel_min_particles) threads = parallel::max_threads();
#endif
  if (threads <= 1) {
    sweep<M, Periodic, OneSpecies, 0>(d, 0, n, bad);
  } else {
#pragma omp parallel num_threads(threads)
    {
      SweepBad mine;
      std::int64_t b = 0, e = n;
#ifdef _OPENMP
      const std::int64_t t = omp_get_thread_num(), nt = omp_get_num_threads();
      b = n * t / nt;
      e = n * (t + 1) / nt;
#endif
      sweep<M, Periodic, OneSpecies, 1>(d, b, e, mine);
#pragma omp barrier
      sweep<M, Periodic, OneSpecies, 2>(d, b, e, mine);
#pragma omp critical(fluidbed_dem_sweep_bad)
      {
        bad.pair = std::min(bad.pair, mine.pair);
        bad.particle = std::min(bad.particle, mine.particle);
      }
    }
  }
  if (bad.pair != no_index) {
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
  if (bad.particle != no_index) {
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
