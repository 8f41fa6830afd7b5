#include "fluidbed/solver/coupling/exchange.hpp"
#include "fluidbed/solver/parallel.hpp"

#include "../target_clones.hpp"

#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/drag.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fluidbed::coupling {

namespace {

using theory::pi;

/// What coefficients() reduces over a block of particles, then over the bed.
struct BlockExtremes {
  double limit_at_rest = std::numeric_limits<double>::infinity();  ///< min a*(eps_i) m_i/K_i [s]
  double eps_lo = 1, eps_hi = 0;  ///< least and largest particle voidage [-]
  double Re_hi = 0;               ///< largest particle Re [-]
};

template <class Closure>
class ClosureExchange final : public Exchange {
 public:
  ClosureExchange(Closure c, const theory::Material& m)
      : closure_(std::move(c)), m_(m), limit_table_(m.rho_f / m.rho_p) {}

  void coefficients(const dem::Particles& p, const CellWeights& w, const CellFields& f,
                    ExchangeSources& s) override {
    const std::size_t n = p.size();
    require_same_particles(w, n);
    const std::size_t cells = static_cast<std::size_t>(w.grid().cells());
    K_.resize(n);
    vx0_.resize(n);
    vy0_.resize(n);
    vz0_.resize(n);
    Re_.resize(n);
    block_extremes_.resize((n + block - 1) / block);
    // Blocks of particles: the gather of the cell fields, then the closure over the block in a
    // loop of its own, which vectorises where the closure is branch-free (Di Felice on det_math).
    // Each particle's K depends on it alone: neither blocks nor threads change a bit.
    // In the weights' ranges: each thread reads the weights it wrote.
    static_assert(CellWeights::block % block == 0, "the weights' ranges are whole blocks");
    w.for_ranges([&](int, std::size_t i0, std::size_t i1) {
      for (std::size_t b = i0; b < i1; b += block)
        block_extremes_[b / block] = coefficients_block(b, std::min(i1, b + block), p, w, f);
    });
    s.beta.assign(cells, 0.0);
    s.beta_vx.assign(cells, 0.0);
    s.beta_vy.assign(cells, 0.0);
    const double inv_omega = 1.0 / w.grid().cell_volume();
    // The bits of a serial spread, particle by particle (spread_all).
    w.spread_all<3>(
        [&](std::size_t i) {
          const double k = K_[i] * inv_omega;
          return std::array<double, 3>{k, k * vx0_[i], k * vy0_[i]};
        },
        {std::span<double>(s.beta), std::span<double>(s.beta_vx), std::span<double>(s.beta_vy)});
    // The blocks' extremes over the bed (min and max: exact in any order). K' = K (1 +
    // dlnF/dlnRe): the stiffening at the bed's largest Re and at its least and largest
    // voidage, the larger of the two, for every particle. dlnF/dlnRe rises with Re (0 in
    // Stokes flow, 1 in Newton's regime) and is monotone in eps for the registered closures,
    // so this bounds each particle's own; two closure calls per fluid step instead of one per
    // particle (which cost 1.5 ms per fluid step on the paper's bed).
    bed_ = BlockExtremes{};
    for (const BlockExtremes& e : block_extremes_) {
      bed_.limit_at_rest = std::min(bed_.limit_at_rest, e.limit_at_rest);
      bed_.eps_lo = std::min(bed_.eps_lo, e.eps_lo);
      bed_.eps_hi = std::max(bed_.eps_hi, e.eps_hi);
      bed_.Re_hi = std::max(bed_.Re_hi, e.Re_hi);
    }
    const double stiffening_bound =
        n ? std::max(stiffening(bed_.eps_lo, bed_.Re_hi), stiffening(bed_.eps_hi, bed_.Re_hi)) : 1.0;
    min_coupling_limit_ = bed_.limit_at_rest / stiffening_bound;
  }

  /// 1 + dlnF/dlnRe by a forward difference in Re (1 at Re = 0, where F is flat in Re).
  double stiffening(double eps, double Re) const {
    const double F0 = closure_.F(eps, Re);
    const double F1 = closure_.F(eps, Re * (1.0 + re_step));
    return 1.0 + std::max(0.0, (F1 - F0) / (F0 * re_step));
  }

  // K_i and Re_i of particles [i0, i1), at most `block` of them; returns the block's extremes.
  FLUIDBED_CLONES BlockExtremes coefficients_block(std::size_t i0, std::size_t i1,
                                                   const dem::Particles& p, const CellWeights& w,
                                                   const CellFields& f) {
    const double rho_over_mu = m_.rho_f / m_.mu;
    const double stokes = 3.0 * pi * m_.mu;
    std::array<double, block> eps_b, Re_b;
    const std::size_t m = i1 - i0;
    // v^n, held for the forces after the fluid step (copied here, by the thread that reads it)
    std::copy(p.vx.begin() + std::ptrdiff_t(i0), p.vx.begin() + std::ptrdiff_t(i1), vx0_.begin() + std::ptrdiff_t(i0));
    std::copy(p.vy.begin() + std::ptrdiff_t(i0), p.vy.begin() + std::ptrdiff_t(i1), vy0_.begin() + std::ptrdiff_t(i0));
    std::copy(p.vz.begin() + std::ptrdiff_t(i0), p.vz.begin() + std::ptrdiff_t(i1), vz0_.begin() + std::ptrdiff_t(i0));
    w.with_uniform_slots([&](auto slots) {
      for (std::size_t k = 0; k < m; ++k) {
        const std::size_t i = i0 + k;
        const auto [eps_i, ux_i, uy_i] = w.at_particle<3, slots>(i, {f.eps, f.ux, f.uy});
        const double sx = ux_i - p.vx[i];
        const double sy = uy_i - p.vy[i];
        const double sz = -p.vz[i];  // the one-cell-deep fluid has no z velocity
        const double U_s = eps_i * std::sqrt(sx * sx + sy * sy + sz * sz);  // superficial slip
        eps_b[k] = eps_i;
        Re_b[k] = rho_over_mu * (2.0 * p.radius[i]) * U_s;
      }
    });
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = i0 + k;
      const double d_i = 2.0 * p.radius[i];
      Re_[i] = Re_b[k];
      K_[i] = stokes * d_i * closure_.F(eps_b[k], Re_b[k]) * eps_b[k];  // Eq. (2): f_d = K (u - v)
    }
    // The coupling's stability limit at rest, a*(eps_i) m_i / K_i (coefficients() divides the
    // least by the stiffening 1 + dlnF/dlnRe), and the block's extremes. A loop of its own:
    // another store in the closure's loop above kept GCC from vectorising it (the fluid step
    // on the paper's bed cost 2.7 against 1.4 ms).
    BlockExtremes e;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = i0 + k;
      e.limit_at_rest = std::min(e.limit_at_rest, limit_table_(eps_b[k]) * p.mass[i] / K_[i]);
      e.eps_lo = std::min(e.eps_lo, eps_b[k]);
      e.eps_hi = std::max(e.eps_hi, eps_b[k]);
      e.Re_hi = std::max(e.Re_hi, Re_b[k]);
    }
    return e;
  }

  ExchangeLedger apply_forces(dem::Particles& p, const CellWeights& w,
                              const CellFields& f) override {
    const std::size_t n = p.size();
    require_same_particles(w, n);
    if (K_.size() != n)
      throw std::logic_error("Exchange::apply_forces: coefficients of " + std::to_string(K_.size()) +
                             " particles for " + std::to_string(n));
    // The forces in the weights' ranges; the ledger's sums per block of particles, then over the
    // blocks in order: the same bits for any thread count.
    const std::size_t n_blocks = (n + block - 1) / block;
    block_ledger_.resize(n_blocks);
    w.for_ranges([&](int, std::size_t i0, std::size_t i1) {
      for (std::size_t b = i0; b < i1; b += block) block_ledger_[b / block] = forces_block(b, std::min(i1, b + block), p, w, f);
    });
    ExchangeLedger L;
    L.min_relaxation_time = std::numeric_limits<double>::infinity();
    L.min_coupling_limit = std::numeric_limits<double>::infinity();
    for (const ExchangeLedger& B : block_ledger_) {
      L.drag_on_particles_x += B.drag_on_particles_x;
      L.drag_on_particles_y += B.drag_on_particles_y;
      L.pressure_on_particles_y += B.pressure_on_particles_y;
      L.min_relaxation_time = std::min(L.min_relaxation_time, B.min_relaxation_time);
      L.max_Re = std::max(L.max_Re, B.max_Re);
    }
    // From coefficients(), the same particles and coefficients.
    L.min_coupling_limit = min_coupling_limit_;
    L.min_eps = bed_.eps_lo;
    return L;
  }

  // Eq. (1)'s forces on particles [i0, i1), and their part of the ledger.
  ExchangeLedger forces_block(std::size_t i0, std::size_t i1, dem::Particles& p, const CellWeights& w,
                              const CellFields& f) const {
    ExchangeLedger L;
    L.min_relaxation_time = std::numeric_limits<double>::infinity();
    w.with_uniform_slots([&](auto slots) {
    for (std::size_t i = i0; i < i1; ++i) {
      const double R = p.radius[i];
      const double V_p = 4.0 / 3.0 * pi * R * R * R;
      const auto [ux_i, uy_i, dpdx_i, dpdy_i] = w.at_particle<4, slots>(i, {f.ux, f.uy, f.dpdx, f.dpdy});
      const double Vdpdx = V_p * dpdx_i, Vdpdy = V_p * dpdy_i;
      const double fx = K_[i] * (ux_i - vx0_[i]) - Vdpdx;
      const double fy = K_[i] * (uy_i - vy0_[i]) - Vdpdy;
      const double fz = -K_[i] * vz0_[i];
      // The DEM's next step starts with a half kick by p.f, its last evaluation, which holds
      // the old external force: the change goes in too, so that the new force acts over the
      // whole interval (a stale half kick lags it by dt_dem / 2, which at one DEM step per
      // fluid step destabilises beds of density ratio below about 1.3; coupling_stability.hpp).
      p.fx[i] += fx - p.fx_ext[i];
      p.fy[i] += fy - p.fy_ext[i];
      p.fz[i] += fz - p.fz_ext[i];
      p.fx_ext[i] = fx;
      p.fy_ext[i] = fy;
      p.fz_ext[i] = fz;
      L.drag_on_particles_x += p.fx_ext[i] + Vdpdx;
      L.drag_on_particles_y += p.fy_ext[i] + Vdpdy;
      L.pressure_on_particles_y -= Vdpdy;
      if (K_[i] > 0) L.min_relaxation_time = std::min(L.min_relaxation_time, p.mass[i] / K_[i]);
      L.max_Re = std::max(L.max_Re, Re_[i]);
    }
    });
    return L;
  }

  double relaxation_time(double eps, double Re) const override {
    const double m_p = m_.rho_p * m_.volume();
    return m_p / (3.0 * pi * m_.mu * m_.d * closure_.F(eps, Re) * eps);
  }

  double coupling_limit(double eps, double Re) const override {
    return limit_table_(eps) * relaxation_time(eps, Re) / stiffening(eps, Re);
  }

  double min_coupling_limit() const override { return min_coupling_limit_; }

 private:
  // The passes run over the weights' particle ranges: the weights must be those of p.
  static void require_same_particles(const CellWeights& w, std::size_t n) {
    const std::size_t weighted = w.range_begin(w.ranges());
    if (weighted != n)
      throw std::logic_error("Exchange: weights of " + std::to_string(weighted) + " particles for " +
                             std::to_string(n) + " (CellWeights::update with these particles first)");
  }

  static constexpr std::size_t block = 256;
  /// Relative step of Re in the forward difference of dlnF/dlnRe [-].
  static constexpr double re_step = 1e-3;
  Closure closure_;
  theory::Material m_;
  CouplingLimitTable limit_table_;  // a*(eps) at this material's rho_f / rho_p
  std::vector<double> K_, vx0_, vy0_, vz0_, Re_;
  std::vector<BlockExtremes> block_extremes_;  // of each block of particles
  BlockExtremes bed_;                          // over the bed, last coefficients()
  double min_coupling_limit_ = std::numeric_limits<double>::infinity();  // [s]
  std::vector<ExchangeLedger> block_ledger_;  // the ledger of each block of particles
};

}  // namespace

std::unique_ptr<Exchange> make_exchange(std::string_view closure, const theory::Material& m) {
  return theory::with_closure(closure, m, [&](auto c) -> std::unique_ptr<Exchange> {
    return std::make_unique<ClosureExchange<decltype(c)>>(c, m);
  });
}

std::pair<double, double> fluid_drag_loss(const ExchangeSources& s, const CellFields& f,
                                          double cell_volume) {
  double lx = 0, ly = 0;
  for (std::size_t c = 0; c < s.beta.size(); ++c) {
    lx += s.beta[c] * f.ux[c] - s.beta_vx[c];
    ly += s.beta[c] * f.uy[c] - s.beta_vy[c];
  }
  return {lx * cell_volume, ly * cell_volume};
}

}  // namespace fluidbed::coupling
