// The force sweep of DemSystem: see force_sweep.hpp.
#include "force_sweep.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

// The pair stage runs in instruction-set clones (target_clones.hpp).
#include "../target_clones.hpp"

namespace fluidbed::dem::sweep {

namespace {

/// Planar pairs: one lane per slot, every branch a select, so the loop vectorises (gathers of
/// the two particles' state, contiguous slot data). Outputs go to out_*[k - base].
/// Uniform: one species and one radius, so R, kn and cn are constants (no loads).
template <bool Periodic, bool OneSpecies, bool Uniform>
[[gnu::always_inline]] inline int planar_pairs_body(const Data& d, std::int32_t k0,
                                                    std::int32_t k1, double* __restrict out_x,
                                                    double* __restrict out_y,
                                                    double* __restrict out_m, std::int32_t base) {
  const double* __restrict x = d.x;
  const double* __restrict y = d.y;
  const double* __restrict vx = d.vx;
  const double* __restrict vy = d.vy;
  const double* __restrict wz = d.wz;
  const double* __restrict radius = d.radius;
  const int* __restrict species = d.species;
  const std::int32_t* __restrict owner = d.owner;
  const std::int32_t* __restrict jj = d.j;
  const double* __restrict shift_x = d.shift_x;
  const double* __restrict kn = d.kn;
  const double* __restrict cn = d.cn;
  double* __restrict hx = d.hx;
  double* __restrict hy = d.hy;
  double* __restrict hz = d.hz;
  const PairRatios* __restrict ratios = d.ratios;
  const PairRatios r0 = ratios[0];
  const int ns = d.ns;
  const double R0 = d.R0, kn0 = d.kn0, cn0 = d.cn0;
  const double dt = d.dt_hist, overlap_ratio = d.overlap_ratio;
  int bad = no_index;
#pragma omp simd reduction(min : bad)
  for (std::int32_t k = k0; k < k1; ++k) {
    const std::int32_t i = owner[k], j = jj[k];
    // geometry, once
    double dx = x[i] - x[j];
    if constexpr (Periodic) dx += shift_x[k];
    const double dy = y[i] - y[j];
    const double Ri = Uniform ? R0 : radius[i], Rj = Uniform ? R0 : radius[j];
    const double r_sum = Ri + Rj;
    const double r2 = dx * dx + dy * dy;
    const bool touching = r2 < r_sum * r_sum;
    const double dist = std::sqrt(r2);
    const double delta = r_sum - dist;
    const bool sound = dist > 0.0 && delta <= overlap_ratio * std::min(Ri, Rj);
    bad = touching && !sound ? std::min(bad, static_cast<int>(k)) : bad;
    const bool active = touching && sound;
    const double inv = 1.0 / (active ? dist : 1.0);
    const double nx = dx * inv, ny = dy * inv;
    const PlanarKinematics kin =
        planar_kinematics(nx, ny, vx[i] - vx[j], vy[i] - vy[j], Ri * wz[i] + Rj * wz[j]);
    // the law
    ContactCoefficients c;
    c.kn = Uniform ? kn0 : kn[k], c.cn = Uniform ? cn0 : cn[k];
    c.ratios = OneSpecies ? r0 : ratios[species[i] * ns + species[j]];
    const double s_old = rotate_planar_history(hx[k], hy[k], hz[k], nx, ny);
    const ContactForce<double> f =
        HertzMindlin::evaluate(c, active ? delta : 0.0, kin.v_n, kin.v_t, s_old, dt);
    // the slot's outputs (zero and a released spring where not in contact)
    const double s = active ? f.xi : 0.0;
    hx[k] = -s * ny, hy[k] = s * nx, hz[k] = s;
    const double fx = active ? f.F_n * nx - f.F_t * ny : 0.0;
    const double fy = active ? f.F_n * ny + f.F_t * nx : 0.0;
    const double lever = active ? f.F_t : 0.0;  // n x (F_t t) = F_t
    out_x[k - base] = fx, out_y[k - base] = fy, out_m[k - base] = lever;
  }
  return bad;
}

/// 3D pairs: the same stages with vector springs (project_history keeps its branches).
template <bool Periodic, bool OneSpecies>
[[gnu::always_inline]] inline int full3d_pairs_body(const Data& d, std::int32_t k0,
                                                    std::int32_t k1) {
  const PairRatios r0 = d.ratios[0];
  int bad = no_index;
  for (std::int32_t k = k0; k < k1; ++k) {
    const std::int32_t i = d.owner[k], j = d.j[k];
    double dx = d.x[i] - d.x[j];
    if constexpr (Periodic) dx += d.shift_x[k];
    const V3 dr{dx, d.y[i] - d.y[j], d.z[i] - d.z[j]};
    const double Ri = d.radius[i], Rj = d.radius[j];
    const double r_sum = Ri + Rj;
    const double r2 = dot(dr, dr);
    const bool touching = r2 < r_sum * r_sum;
    const double dist = std::sqrt(r2);
    const double delta = r_sum - dist;
    const bool sound = dist > 0.0 && delta <= d.overlap_ratio * std::min(Ri, Rj);
    if (touching && !sound) bad = std::min(bad, static_cast<int>(k));
    if (!(touching && sound)) {
      d.hx[k] = 0.0, d.hy[k] = 0.0, d.hz[k] = 0.0;
      d.sfx[k] = d.sfy[k] = d.sfz[k] = d.smx[k] = d.smy[k] = d.smz[k] = 0.0;
      continue;
    }
    const ContactGeometry<V3> g = full3d_geometry(
        dr, dist, r_sum, {d.vx[i] - d.vx[j], d.vy[i] - d.vy[j], d.vz[i] - d.vz[j]},
        {Ri * d.wx[i] + Rj * d.wx[j], Ri * d.wy[i] + Rj * d.wy[j], Ri * d.wz[i] + Rj * d.wz[j]});
    ContactCoefficients c;
    c.kn = d.kn[k], c.cn = d.cn[k];
    c.ratios = OneSpecies ? r0 : d.ratios[d.species[i] * d.ns + d.species[j]];
    const V3 xi_old = project_history(V3{d.hx[k], d.hy[k], d.hz[k]}, g.n);
    const ContactForce<V3> f = HertzMindlin::evaluate(c, g.delta, g.v_n, g.v_t, xi_old, d.dt_hist);
    d.hx[k] = f.xi.x, d.hy[k] = f.xi.y, d.hz[k] = f.xi.z;
    d.sfx[k] = f.F_n * g.n.x + f.F_t.x;
    d.sfy[k] = f.F_n * g.n.y + f.F_t.y;
    d.sfz[k] = f.F_n * g.n.z + f.F_t.z;
    const V3 lever = cross(g.n, f.F_t);
    d.smx[k] = lever.x, d.smy[k] = lever.y, d.smz[k] = lever.z;
  }
  for (std::int32_t k = k0; k < k1; ++k) {
    const std::int32_t q = d.inc_pos[k];
    d.ifx[q] = d.sfx[k], d.ify[q] = d.sfy[k], d.ifz[q] = d.sfz[k];
    d.imx[q] = d.smx[k], d.imy[q] = d.smy[k], d.imz[q] = d.smz[k];
  }
  return bad;
}

// One clone set per combination, chosen once per sweep (planar_pairs).
#define FLUIDBED_PLANAR_PAIRS(name, P, O, U)                                                 \
  FLUIDBED_CLONES int name(const Data& d, std::int32_t a, std::int32_t b, double* ox,     \
                                double* oy, double* om, std::int32_t base) {                 \
    return planar_pairs_body<P, O, U>(d, a, b, ox, oy, om, base);                           \
  }
FLUIDBED_PLANAR_PAIRS(planar_ttt_block, true, true, true)
FLUIDBED_PLANAR_PAIRS(planar_ttf_block, true, true, false)
FLUIDBED_PLANAR_PAIRS(planar_tff_block, true, false, false)
FLUIDBED_PLANAR_PAIRS(planar_ftt_block, false, true, true)
FLUIDBED_PLANAR_PAIRS(planar_ftf_block, false, true, false)
FLUIDBED_PLANAR_PAIRS(planar_fff_block, false, false, false)
#undef FLUIDBED_PLANAR_PAIRS

using PlanarPairs = int (*)(const Data&, std::int32_t, std::int32_t, double*, double*, double*,
                            std::int32_t);
PlanarPairs planar_pairs(const Data& d) {
  const bool u = d.uniform && d.one_species;
  if (d.periodic) return u ? planar_ttt_block : d.one_species ? planar_ttf_block : planar_tff_block;
  return u ? planar_ftt_block : d.one_species ? planar_ftf_block : planar_fff_block;
}

/// Stage finish for one particle's walls: the pairs' law (HertzMindlin::evaluate,
/// contact_model.hpp) on the wall as a body of infinite radius and mass (R* = R_i, m* = m_i),
/// with the wall's normal as n (pointing into the domain) and the same spring conventions:
/// planar, the signed length s along t = (-n_y, n_x) in whz and s t in whx, why; 3D, the vector.
template <bool Planar>
[[gnu::always_inline]] inline void walls_of(const Data& d, std::int64_t i, double Ri, double mi,
                                            double& fx, double& fy, double& fz, double& tx,
                                            double& ty, double& tz, bool& touched, Bad& bad) {
  const double xi = d.x[i], yi = d.y[i], zi = Planar ? 0.0 : d.z[i];
  const ContactPairParams& wp = d.wparams[d.one_species ? 0 : d.species[i]];
  for (std::size_t w = 0; w < d.nw; ++w) {
    const WallPlane wall = d.walls[w];
    double dist = wall.nx * xi + wall.ny * yi - wall.offset;
    if constexpr (!Planar) dist += wall.nz * zi;
    const double delta = Ri - dist;
    const std::size_t h = static_cast<std::size_t>(i) * d.nw + w;
    if (delta <= 0.0) {
      d.whx[h] = 0.0, d.why[h] = 0.0, d.whz[h] = 0.0;
      continue;
    }
    touched = true;
    if (delta > d.overlap_ratio * Ri) bad.particle = std::min(bad.particle, static_cast<int>(i));
    const ContactCoefficients c = contact_coefficients(wp, Ri, mi);
    if constexpr (Planar) {
      const double nx = wall.nx, ny = wall.ny;
      const PlanarKinematics kin = planar_kinematics(nx, ny, d.vx[i], d.vy[i], Ri * d.wz[i]);
      const double s_old = rotate_planar_history(d.whx[h], d.why[h], d.whz[h], nx, ny);
      const ContactForce<double> f =
          HertzMindlin::evaluate(c, delta, kin.v_n, kin.v_t, s_old, d.dt_hist);
      d.whx[h] = -f.xi * ny, d.why[h] = f.xi * nx, d.whz[h] = f.xi;
      fx += f.F_n * nx - f.F_t * ny;
      fy += f.F_n * ny + f.F_t * nx;
      tz -= Ri * f.F_t;  // n x (F_t t) = F_t
    } else {
      const V3 nrm{wall.nx, wall.ny, wall.nz};
      const ContactGeometry<V3> g = full3d_wall_geometry(
          nrm, delta, {d.vx[i], d.vy[i], d.vz[i]}, {Ri * d.wx[i], Ri * d.wy[i], Ri * d.wz[i]});
      const V3 xi_old = project_history(V3{d.whx[h], d.why[h], d.whz[h]}, g.n);
      const ContactForce<V3> f = HertzMindlin::evaluate(c, g.delta, g.v_n, g.v_t, xi_old, d.dt_hist);
      d.whx[h] = f.xi.x, d.why[h] = f.xi.y, d.whz[h] = f.xi.z;
      fx += f.F_n * nrm.x + f.F_t.x;
      fy += f.F_n * nrm.y + f.F_t.y;
      fz += f.F_n * nrm.z + f.F_t.z;
      const V3 lever = cross(nrm, f.F_t);
      tx -= Ri * lever.x, ty -= Ri * lever.y, tz -= Ri * lever.z;
    }
  }
}

/// Where finish_body finds a particle's pair sums. scatter (planar): its own row's slots in the
/// block buffer, its incoming sums accumulated in afx, afy, amz by the rows before it (their
/// partners' adds done here; with Halo, a halo partner's go to its incoming copies instead, and
/// a halo particle leaves its own sums in afx, afy, amz and is not finished). own (planar, a
/// threaded sweep's halo after the barrier): those own sums, and its incoming copies. slots
/// (3D, threads): both from the slot outputs. Each adds the same terms in the same order: the
/// same bits.
enum class Sums { scatter, own, slots };

template <bool Planar, bool Uniform, Sums Mode, bool Halo = false>
void finish_body(const Data& d, std::int64_t b, std::int64_t e, Bad& bad, const double* bx,
                 const double* by, const double* bm, std::int32_t base) {
  // every array in a restrict local: the stores below cannot alias the pointers in d
  double* __restrict x = d.x;
  double* __restrict y = d.y;
  double* __restrict z = d.z;
  double* __restrict vx = d.vx;
  double* __restrict vy = d.vy;
  double* __restrict vz = d.vz;
  double* __restrict wx = d.wx;
  double* __restrict wy = d.wy;
  double* __restrict wz = d.wz;
  double* __restrict fx_out = d.fx;
  double* __restrict fy_out = d.fy;
  double* __restrict fz_out = d.fz;
  double* __restrict tx_out = d.tx;
  double* __restrict ty_out = d.ty;
  double* __restrict tz_out = d.tz;
  const double* __restrict fx_ext = d.fx_ext;
  const double* __restrict fy_ext = d.fy_ext;
  const double* __restrict fz_ext = d.fz_ext;
  const double* __restrict radius = d.radius;
  const double* __restrict mass = d.mass;
  const double* __restrict inv_mass = d.inv_mass;
  const double* __restrict inv_inertia = d.inv_inertia;
  const std::int32_t* __restrict jj = d.j;
  double* __restrict afx = d.afx;
  double* __restrict afy = d.afy;
  double* __restrict amz = d.amz;
  const double* __restrict buf_x = bx;
  const double* __restrict buf_y = by;
  const double* __restrict buf_m = bm;
  const double R0 = d.R0, m0 = d.m0, inv_m0 = d.inv_m0, inv_I0 = d.inv_I0;
  const std::int32_t* __restrict row_start = d.row_start;
  const std::int32_t* __restrict inc_start = d.inc_start;
  const double* __restrict in_fx = d.ifx;
  const double* __restrict in_fy = d.ify;
  const double* __restrict in_fz = d.ifz;
  const double* __restrict in_mx = d.imx;
  const double* __restrict in_my = d.imy;
  const double* __restrict in_mz = d.imz;
  // Halo: the incoming copies of the halo's slots, written here and read by Sums::own (another
  // instantiation). Not restrict: they alias in_fx, ..., which this one does not access.
  const std::uint8_t* __restrict halo = d.halo;
  const std::int32_t* __restrict inc_pos = d.inc_pos;
  double* copy_fx = d.ifx;
  double* copy_fy = d.ify;
  double* copy_mz = d.imz;
  std::uint8_t* __restrict wall_flag = d.wall_flag;
  const bool wall_box = d.wall_box, kick = d.kick;
  const double half = d.half, grav = d.g, vmax2 = d.vmax2;
  const double* __restrict sfx = d.sfx;
  const double* __restrict sfy = d.sfy;
  const double* __restrict sfz = d.sfz;
  const double* __restrict smx = d.smx;
  const double* __restrict smy = d.smy;
  const double* __restrict smz = d.smz;
  const double px = d.plus[0], py = d.plus[1], pz = d.plus[2];
  const double mx = d.minus[0], my = d.minus[1], mz = d.minus[2];
  for (std::int64_t i = b; i < e; ++i) {
    // scatter, as a gather: own row (force on i) and incoming slots (minus the force), each in
    // slot order
    double ofx = 0.0, ofy = 0.0, ofz = 0.0, olx = 0.0, oly = 0.0, olz = 0.0;
    double ifx = 0.0, ify = 0.0, ifz = 0.0, ilx = 0.0, ily = 0.0, ilz = 0.0;
    if constexpr (Mode == Sums::scatter) {
      static_assert(Planar, "the scatter path is planar");
      for (std::int32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
        const double gx = buf_x[k - base], gy = buf_y[k - base], gm = buf_m[k - base];
        ofx += gx, ofy += gy, olz += gm;
        const std::int32_t j = jj[k];
        if (Halo && halo[j]) {  // summed by j's thread after the barrier, in slot order
          const std::int32_t q = inc_pos[k];
          copy_fx[q] = gx, copy_fy[q] = gy, copy_mz[q] = gm;
        } else {
          afx[j] -= gx, afy[j] -= gy, amz[j] += gm;
        }
      }
      if (Halo && halo[i]) {  // finished after the barrier (Sums::own), from these own sums
        afx[i] = ofx, afy[i] = ofy, amz[i] = olz;
        continue;
      }
      ifx = afx[i], ify = afy[i], ilz = amz[i];
      afx[i] = 0.0, afy[i] = 0.0, amz[i] = 0.0;
    } else if constexpr (Mode == Sums::own) {
      static_assert(Planar, "the own-sums path is planar");
      ofx = afx[i], ofy = afy[i], olz = amz[i];
      afx[i] = 0.0, afy[i] = 0.0, amz[i] = 0.0;  // zero between sweeps, as the scatter path's
      for (std::int32_t q = inc_start[i]; q < inc_start[i + 1]; ++q)
        ifx -= in_fx[q], ify -= in_fy[q], ilz += in_mz[q];
    } else {
      for (std::int32_t k = row_start[i]; k < row_start[i + 1]; ++k) {
        ofx += sfx[k], ofy += sfy[k], olz += smz[k];
        if constexpr (!Planar) ofz += sfz[k], olx += smx[k], oly += smy[k];
      }
      for (std::int32_t q = inc_start[i]; q < inc_start[i + 1]; ++q) {
        ifx -= in_fx[q], ify -= in_fy[q], ilz += in_mz[q];
        if constexpr (!Planar) ifz -= in_fz[q], ilx += in_mx[q], ily += in_my[q];
      }
    }
    // finish: external + gravity + pairs, walls, kick, checks
    const double Ri = Uniform ? R0 : radius[i], mi = Uniform ? m0 : mass[i];
    const double xi = x[i], yi = y[i];
    const double zi = Planar ? 0.0 : z[i];
    double fx = (fx_ext[i] + ifx) + ofx;
    double fy = ((fy_ext[i] - mi * grav) + ify) + ofy;
    double fz = 0.0;
    if constexpr (!Planar) fz = (fz_ext[i] + ifz) + ofz;
    double tx = 0.0, ty = 0.0, tz = 0.0;
    bool clear = wall_box && xi - px >= Ri && -xi - mx >= Ri && yi - py >= Ri && -yi - my >= Ri;
    if constexpr (!Planar) clear = clear && zi - pz >= Ri && -zi - mz >= Ri;
    if (clear) {
      if (wall_flag[i]) {  // left the walls: springs released
        for (std::size_t w = 0; w < d.nw; ++w) {
          const std::size_t h = static_cast<std::size_t>(i) * d.nw + w;
          d.whx[h] = 0.0, d.why[h] = 0.0, d.whz[h] = 0.0;
        }
        wall_flag[i] = 0;
      }
    } else {
      bool touched = false;
      walls_of<Planar>(d, i, Ri, mi, fx, fy, fz, tx, ty, tz, touched, bad);
      wall_flag[i] = touched ? 1 : 0;
    }
    tz -= Ri * (ilz + olz);
    if constexpr (!Planar) {
      tx -= Ri * (ilx + olx);
      ty -= Ri * (ily + oly);
    }
    fx_out[i] = fx, fy_out[i] = fy, tz_out[i] = tz;
    if constexpr (!Planar) fz_out[i] = fz, tx_out[i] = tx, ty_out[i] = ty;
    double vxn = vx[i], vyn = vy[i], vzn = Planar ? 0.0 : vz[i];
    if (kick) {
      const double im = Uniform ? inv_m0 : inv_mass[i];
      const double iI = Uniform ? inv_I0 : inv_inertia[i];
      vxn += half * fx * im;
      vyn += half * fy * im;
      vx[i] = vxn, vy[i] = vyn;
      wz[i] += half * tz * iI;
      if constexpr (!Planar) {
        vzn += half * fz * im;
        vz[i] = vzn;
        wx[i] += half * tx * iI;
        wy[i] += half * ty * iI;
      }
    }
    double v2 = vxn * vxn + vyn * vyn;
    if constexpr (!Planar) v2 += vzn * vzn;
    double sum = fx + fy + tz + xi + yi;
    if constexpr (!Planar) sum += fz + zi;
    if (!(v2 <= vmax2) || !std::isfinite(sum))
      bad.particle = std::min(bad.particle, static_cast<int>(i));
  }
}

}  // namespace

int evaluate_pairs(const Data& d, std::int32_t k0, std::int32_t k1) {
  assert(!d.planar);  // planar pairs: sweep_block
  if (k1 <= k0) return no_index;
  if (d.periodic)
    return d.one_species ? full3d_pairs_body<true, true>(d, k0, k1)
                         : full3d_pairs_body<true, false>(d, k0, k1);
  return d.one_species ? full3d_pairs_body<false, true>(d, k0, k1)
                       : full3d_pairs_body<false, false>(d, k0, k1);
}

void finish_particles(const Data& d, std::int64_t b, std::int64_t e, Bad& bad) {
  if (e <= b) return;
  const bool u = d.uniform && d.one_species;
  if (d.planar)
    u ? finish_body<true, true, Sums::own>(d, b, e, bad, nullptr, nullptr, nullptr, 0)
      : finish_body<true, false, Sums::own>(d, b, e, bad, nullptr, nullptr, nullptr, 0);
  else
    u ? finish_body<false, true, Sums::slots>(d, b, e, bad, nullptr, nullptr, nullptr, 0)
      : finish_body<false, false, Sums::slots>(d, b, e, bad, nullptr, nullptr, nullptr, 0);
}

void sweep_block(const Data& d, std::int64_t b, std::int64_t e, Bad& bad, double* buffer,
                 bool with_halo) {
  const std::int32_t k0 = d.row_start[b], k1 = d.row_start[e];
  if (!d.planar) {
    bad.pair = std::min(bad.pair, evaluate_pairs(d, k0, k1));
    finish_particles(d, b, e, bad);
    return;
  }
  const std::int32_t m = k1 - k0;
  double *bx = buffer, *by = buffer + m, *bm = buffer + 2 * m;
  if (k1 > k0) bad.pair = std::min(bad.pair, planar_pairs(d)(d, k0, k1, bx, by, bm, k0));
  const bool u = d.uniform && d.one_species;
  if (with_halo)
    u ? finish_body<true, true, Sums::scatter, true>(d, b, e, bad, bx, by, bm, k0)
      : finish_body<true, false, Sums::scatter, true>(d, b, e, bad, bx, by, bm, k0);
  else
    u ? finish_body<true, true, Sums::scatter>(d, b, e, bad, bx, by, bm, k0)
      : finish_body<true, false, Sums::scatter>(d, b, e, bad, bx, by, bm, k0);
}

const char* pair_kernel_isa() {
#if FLUIDBED_HAVE_CLONES
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return "avx512f";
  if (__builtin_cpu_supports("avx2")) return "avx2";
#endif
  return "default";
}

}  // namespace fluidbed::dem::sweep
