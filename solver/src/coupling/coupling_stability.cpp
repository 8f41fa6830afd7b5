#include "fluidbed/solver/coupling/coupling_stability.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fluidbed::coupling {

namespace {

/// Eq. (C1)'s characteristic polynomial z^3 + b2 z^2 + b1 z + b0.
struct Cubic {
  double b2, b1, b0;
};

Cubic characteristic(double a, double eps, double density_ratio) {
  const double c = (1.0 - eps) / eps;
  const double M = c * density_ratio;  // added mass of the displaced fluid per particle mass
  const double A = 1.0 - a * (1.0 + c) * (1.0 + 0.5 * c) - 0.5 * M;
  const double B = -0.5 * a * c * (1.0 + c);
  const double C = 0.5 * M;
  return {-A, -B, -C};
}

/// Jury's (Schur-Cohn's) conditions: every root strictly inside the unit circle.
bool schur_stable(const Cubic& p) {
  const double P1 = 1.0 + p.b2 + p.b1 + p.b0;
  const double Pm1 = -1.0 + p.b2 - p.b1 + p.b0;
  return P1 > 0 && Pm1 < 0 && std::abs(p.b0) < 1.0 &&
         std::abs(p.b0 * p.b0 - 1.0) > std::abs(p.b0 * p.b2 - p.b1);
}

void check(double eps, double density_ratio) {
  if (!(eps > 0 && eps <= 1))
    throw std::invalid_argument("coupling stability: eps = " + std::to_string(eps) +
                                " is outside the allowed range (0, 1]");
  if (!(density_ratio >= 0 && std::isfinite(density_ratio)))
    throw std::invalid_argument("coupling stability: rho_f / rho_p = " +
                                std::to_string(density_ratio) +
                                " is outside the allowed range [0, inf)");
}

/// Bisection width on a [-].
constexpr double a_tolerance = 1e-12;
/// a* <= 2 (the clear-fluid limit); the bracket's top [-].
constexpr double a_bracket = 2.0;

}  // namespace

double lagged_coupling_growth(double a, double eps, double density_ratio) {
  check(eps, density_ratio);
  const Cubic p = characteristic(a, eps, density_ratio);
  Eigen::Matrix3d companion;
  companion << -p.b2, -p.b1, -p.b0, 1, 0, 0, 0, 1, 0;
  return companion.eigenvalues().cwiseAbs().maxCoeff();
}

double lagged_coupling_limit(double eps, double density_ratio) {
  check(eps, density_ratio);
  // The stable set in a is [0, a*): at a -> 0+ the neutral root z = 1 moves inside, unless the
  // added mass alone is unstable (|b0| = M/2 >= 1, or the pair at a = 0 outside).
  double lo = 0, hi = a_bracket;
  if (!schur_stable(characteristic(a_tolerance, eps, density_ratio))) return 0.0;
  if (schur_stable(characteristic(hi, eps, density_ratio))) return hi;
  while (hi - lo > a_tolerance) {
    const double mid = 0.5 * (lo + hi);
    (schur_stable(characteristic(mid, eps, density_ratio)) ? lo : hi) = mid;
  }
  return lo;
}

CouplingLimitTable::CouplingLimitTable(double density_ratio)
    : density_ratio_(density_ratio), a_star_(nodes, 0.0) {
  for (int k = 1; k < nodes; ++k)
    a_star_[static_cast<std::size_t>(k)] =
        lagged_coupling_limit(double(k) / double(nodes - 1), density_ratio);
  // a* rises with eps; the node at or below eps is then a lower bound. Enforce it where the
  // bisection's last bit would say otherwise.
  for (int k = nodes - 2; k >= 0; --k)
    a_star_[static_cast<std::size_t>(k)] =
        std::min(a_star_[static_cast<std::size_t>(k)], a_star_[static_cast<std::size_t>(k + 1)]);
}

}  // namespace fluidbed::coupling
