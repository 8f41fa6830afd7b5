#pragma once
// Fluid-particle momentum exchange: the paper's Eq. (1) forces on the particles and the source
// F_fp of Eq. (6) for the fluid, with the drag closure from the theory registry (the same F(eps, Re)
// that the PBM uses), selected once at the boundary and inlined in the loop over particles.
//
// One fluid step of dt_cfd = N dt_dem, as the coupled run performs it:
//  1. coefficients(): at t^n, per particle, eps_i = sum_c w_ic eps_c and u_i = sum_c w_ic u_c, with
//     the weights of voidage.hpp. Then U_s = eps_i |u_i - v_i^n|, Re_i = rho_f d_i U_s / mu, and
//     K_i = 3 pi mu d_i F(eps_i, Re_i) eps_i. K_i is the drag per unit interstitial slip, because
//     f_d = 3 pi mu d U_s F, Eq. (2). The spread gives beta_c = sum_i w_ic K_i / Omega and
//     beta_v_c = sum_i w_ic K_i v_i^n / Omega, the semi-implicit F_fp = beta_c (vbar_c - u) of
//     Eq. (6).
//  2. The fluid solves u^{n+1}, p^{n+1} with beta u^{n+1} implicit.
//  3. apply_forces(): f_d,i = K_i (u_i^{n+1} - v_i^n) and f_p,i = -grad(p)_i V_p,i, Eq. (1). These
//     are held on the particles over the N DEM steps. This is exactly minus the fluid's drag
//     source, sum_c Omega (beta_c u_c^{n+1} - beta_v_c), because the same K_i, weights and
//     v_i^n enter both. The momentum given to the particles therefore equals the momentum
//     taken from the fluid to round-off (the ledger).
// Holding f_d fixed over dt_cfd is explicit in the particle velocity. One particle alone is
// stable for dt_cfd < 2 tau_p, tau_p = m_i / K_i its relaxation time; in a bed the pressure's
// response to the solid flux and the displaced fluid's inertia, both lagged one interval, bound
// it far lower (coupling_stability.hpp: dt_cfd < a*(eps_i, rho_f/rho_p) m_i / K'_i, with K' the
// drag's derivative in the slip). coefficients() evaluates a*(eps_i) m_i / K_i per particle and
// the stiffening K'/K = 1 + dlnF/dlnRe once, bounded at the bed's largest Re; the ledger carries
// the least limit, from which the coupled run sizes the automatic interval.
#include "fluidbed/solver/coupling/coupling_stability.hpp"
#include "fluidbed/solver/coupling/voidage.hpp"
#include "fluidbed/solver/dem/particles.hpp"
#include "fluidbed/theory/material.hpp"

#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace fluidbed::coupling {

/// Cell-centred fluid fields the exchange reads.
struct CellFields {
  std::span<const double> eps, ux, uy, dpdx, dpdy;
};

/// Per-cell semi-implicit drag source for the fluid (per unit volume).
struct ExchangeSources {
  std::vector<double> beta;              ///< [kg m^-3 s^-1]
  std::vector<double> beta_vx, beta_vy;  ///< [N m^-3]
};

/// Momentum rates [N] of one fluid step, both sides.
struct ExchangeLedger {
  double drag_on_particles_x = 0, drag_on_particles_y = 0;  ///< sum_i f_d,i
  double pressure_on_particles_y = 0;                        ///< sum_i f_p,i (y)
  double min_relaxation_time = 0;                            ///< min_i m_i / K_i [s]
  /// min_i a*(eps_i) m_i / K_i over 1 + dlnF/dlnRe at the bed's largest Re (its bound over
  /// the particles): the largest stable dt_cfd (coupling_stability.hpp) [s]
  double min_coupling_limit = 0;
  double max_Re = 0;                                         ///< largest particle Re [-]
  double min_eps = 1;                                        ///< least particle voidage eps_i [-]
};

class Exchange {
 public:
  virtual ~Exchange() = default;
  /// Step 1: coefficients at t^n; fills `sources` (resized to the grid's cells).
  virtual void coefficients(const dem::Particles& p, const CellWeights& w, const CellFields& f,
                            ExchangeSources& sources) = 0;
  /// Step 3: sets p.fx_ext, fy_ext, fz_ext from the new fluid fields; returns the ledger.
  virtual ExchangeLedger apply_forces(dem::Particles& p, const CellWeights& w,
                                      const CellFields& f) = 0;
  /// m_i / K_i of a particle at voidage eps and particle Reynolds number Re (0: at rest in
  /// fluid at rest; for choosing N and for the limits checked before packing).
  virtual double relaxation_time(double eps, double Re) const = 0;
  /// a*(eps, rho_f/rho_p) m / K'(eps, Re): the largest stable dt_cfd of one particle of the
  /// material at voidage eps and Re (coupling_stability.hpp) [s].
  virtual double coupling_limit(double eps, double Re) const = 0;
  /// The least coupling limit over the particles of the last coefficients() [s].
  virtual double min_coupling_limit() const = 0;
};

/// Builds the exchange for a registered closure (throws on an unknown name).
std::unique_ptr<Exchange> make_exchange(std::string_view closure, const theory::Material& m);

/// The fluid side of the ledger: sum_c Omega (beta_c u_c - beta_v_c) for u the new cell
/// velocities, i.e. the drag the fluid loses [N] (x, y).
std::pair<double, double> fluid_drag_loss(const ExchangeSources& s, const CellFields& f,
                                          double cell_volume);

}  // namespace fluidbed::coupling
