#pragma once
// Linear stability of the lagged fluid-particle coupling of exchange.hpp: the largest coupling
// interval dt_cfd at which a bed's collective particle motion does not grow.
//
// The scheme (exchange.hpp, fluid.hpp): at t^n the fluid takes one step of dt_cfd whose
// continuity sees the voidage change over the last interval, i.e. the mean solid velocity
// s^n = (v^{n-1} + v^n) / 2 of [t^{n-1}, t^n]; its drag is implicit in u, with the particles at
// v^n; the particles then hold f_d = K (u^{n+1} - v^n) and f_p = -V_p grad p^{n+1} over the next
// dt_cfd. Take the worst case, a horizontal layer of particles moving together (a 1D column; a
// 2D bed has the same mode), at voidage eps, with c = (1 - eps) / eps:
//   continuity:   eps u + (1 - eps) s = U       =>   du = -c ds
//   fluid:        eps dp/dy = rho_f eps (u^n - u^{n+1}) / dt_cfd + beta (v^n - u^{n+1}) + ...
//   particle:     -V_p dp/dy = m (rho_f / rho_p) (u^{n+1} - u^n) / dt_cfd + c K (u^{n+1} - v^n)
// (beta = n K with n = (1 - eps) / V_p particles per volume). With a = dt_cfd K' / m, where
// K' = K (1 + dlnF/dlnRe) is the drag's derivative in the slip (f_d = K(w) w), and the added
// mass ratio M = c rho_f / rho_p, the perturbations obey
//   v^{n+1} = A v^n + B v^{n-1} + C v^{n-2},                                      // Eq. (C1)
//   A = 1 - a (1 + c)(1 + c/2) - M/2,   B = -a c (1 + c) / 2,   C = M / 2.
// It is stable while every root of z^3 - A z^2 - B z - C lies inside the unit circle; the
// stable range of a is [0, a*) with a* = lagged_coupling_limit(eps, rho_f / rho_p). In clear
// fluid (eps -> 1) a* -> 2, the explicit drag's own limit dt_cfd < 2 m/K'. In a packed bed the
// pressure's response to the solid flux (the factor c) and the fluid's inertia (M, the added
// mass of the displaced fluid, lagged by one interval) bring it far lower: at eps = 0.4, a* =
// 0.53 for a gas (rho_f/rho_p -> 0), 0.35 for glass in water (0.4), 0.18 at a density ratio of
// 1.2; where M > 2 (eps below 0.29 at a density ratio of 1.2) no interval is stable.
// The automatic coupling interval keeps dt_cfd at a fraction of min_i a*(eps_i) m_i / K'_i
// (CoupledRun); verification/coupled/coupling_stability checks the bound against runs.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace fluidbed::coupling {

/// The largest root modulus of Eq. (C1)'s characteristic polynomial at a = dt_cfd K'/m [-],
/// voidage eps in (0, 1] and density ratio rho_f / rho_p >= 0: below 1 the mode decays.
double lagged_coupling_growth(double a, double eps, double density_ratio);

/// a*: the supremum of a = dt_cfd K' / m for which Eq. (C1) is stable (Jury's conditions,
/// bisected to 1e-12); 0 where no interval is (the added mass M = c rho_f/rho_p beyond 2).
/// eps in (0, 1], density_ratio = rho_f / rho_p >= 0.
double lagged_coupling_limit(double eps, double density_ratio);

/// a*(eps) for one density ratio, tabulated on a uniform grid of eps in [0, 1] for the hot loop:
/// the value at the grid node at or below eps, so it never exceeds a* (a* rises with eps).
class CouplingLimitTable {
 public:
  static constexpr int nodes = 1025;
  explicit CouplingLimitTable(double density_ratio);
  double operator()(double eps) const noexcept {
    const double x = std::clamp(eps * double(nodes - 1), 0.0, double(nodes - 1));
    return a_star_[static_cast<std::size_t>(x)];
  }
  double density_ratio() const { return density_ratio_; }

 private:
  double density_ratio_;
  std::vector<double> a_star_;
};

}  // namespace fluidbed::coupling
