#pragma once
#include "fluidbed/theory/closures/closure_info.hpp"
#include "fluidbed/theory/closures/single_particle.hpp"
#include "fluidbed/theory/det_math.hpp"
#include "fluidbed/theory/material.hpp"

#include <cmath>

namespace fluidbed::theory {

/// Di Felice (1994), the paper's Eqs. (2)-(3):
///   f_d = 1/2 C_D rho_f pi R^2 eps^2 |u - v| (u - v) eps^-chi                     // Eq. (2)
///   chi = 3.7 - 0.65 exp[-(1.5 - log10 Re)^2 / 2]                                   // Eq. (3)
/// with Dallavalle's C_D = (0.63 + 4.8/sqrt(Re))^2 and Re = rho_f d eps |u - v| / mu.
/// In the dimensionless form: F = (C_D Re / 24) eps^-chi.
/// Limits: Re -> 0 gives chi -> 3.7 exactly (log10 0 is never taken); eps -> 1 gives Dallavalle.
/// Validity: 1e-2 < Re < 1e4, 0.4 <= eps <= 1 (Di Felice's data).
/// Reference: R. Di Felice, Int. J. Multiphase Flow 20 (1994) 153-159, Eqs. (9), (14).
/// Evaluated with det_math's exp and log (no branch, no library call): the solver's exchange loop
/// vectorises over particles with the same bits on every instruction set; within 1e-14 of libm's.
struct DiFelice {
  static constexpr ClosureInfo info{
      "difelice", "R. Di Felice, Int. J. Multiphase Flow 20 (1994) 153-159",
      "f_d = 1/2 C_D rho pi R^2 eps^2 |u-v|(u-v) eps^-chi, Dallavalle C_D; F = C_D Re/24 eps^-chi",
      0.4, 1.0, 1e4};
  explicit DiFelice(const Material& /*unused*/) {}

  /// The exponent chi(Re), Eq. (3). Re = 0 (or NaN) returns the limit 3.7.
  static double chi(double Re) noexcept {
    constexpr double chi_max = 3.7, chi_dip = 0.65, log_Re_dip = 1.5;
    constexpr double inv_ln10 = 0.43429448190325182765;  // log10 Re = ln Re / ln 10
    const bool positive = Re > 0.0;
    const double x = log_Re_dip - det::det_log(positive ? Re : 1.0) * inv_ln10;
    const double dip = chi_dip * det::det_exp(-0.5 * x * x);
    return positive ? chi_max - dip : chi_max;
  }
  double F(double eps, double Re) const noexcept {
    return single_particle::dallavalle_CdRe_24(Re) * det::det_pow(eps, -chi(Re));
  }
};

}  // namespace fluidbed::theory
