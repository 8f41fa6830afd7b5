#pragma once
// Normal contact sub-model 2/5: viscous damping calibrated to a restitution coefficient e.
//
//   F_nd   = -eta_n v_n,   eta_n = c(e) sqrt(S_n m*),   S_n = 2 E* sqrt(R* delta)
//   F_n    = max(0, F_ne + F_nd)       (no attraction: total normal force clamped at zero, the
//                                        LAMMPS `limit_damping` choice)
//
// Two mappings c(e) are provided:
//  * Tsuji / LAMMPS `hertz/material` + `damping tsuji`-style mapping (Tsuji, Tanaka & Ishida,
//    Powder Technol. 71 (1992) 239; the form used by EDEM and LIGGGHTS "hertz"):
//      beta = ln(e) / sqrt(ln^2 e + pi^2),   c = -2 sqrt(5/6) beta                       (*)
//    (*) is exact for a LINEAR spring-dashpot; for Hertz with this damping it is not: the
//    restitution it produces differs from e (measured in verification/dem/normal_impact,
//    e.g. e_target 0.5 -> e_actual ~0.62).
//  * `calibrated` (default): c is the root of e_model(c) = e, where e_model is the restitution of
//    the dimensionless collision   X'' = -X^(3/2) - sqrt(3/2) c X^(1/4) X',  X(0)=0, X'(0)=1,
//    with the same zero clamp. That equation follows from m* x'' = -F_n(x, x') with
//    x = L X, t = tau T, (4/3)(E* sqrt(R*)/m*) sqrt(L) tau^2 = 1, L = v0 tau; it contains no
//    impact speed, so e_model is independent of v0 and one root solve per e is exact.
//    Solved with RK4 (dimensionless step 2e-4) and bisection to 1e-12 in c; cached per e.
//
// Validity: 0 < e <= 1 (allowed range of the solver: [restitution_min, 1]); dashpot linear in
// the normal relative velocity v_n (> 0 separating). Equivalent damping ratio of the linearised
// contact: zeta = c/2 (used by the time-step stability criterion).
#include "normal_hertz.hpp"

#include <cmath>

namespace fluidbed::dem {

enum class DampingMapping { calibrated, tsuji };

/// Smallest restitution coefficient the calibration accepts [-].
inline constexpr double restitution_min = 0.05;

/// c(e) of the Tsuji/LAMMPS mapping (*): c = -2 sqrt(5/6) ln(e)/sqrt(ln^2 e + pi^2).
double damping_coefficient_tsuji(double e);

/// Restitution of the dimensionless Hertz collision with damping prefactor c (see above).
/// If `contact_time` is not null it receives the dimensionless contact duration T_c.
double hertz_damped_restitution(double c, double* contact_time = nullptr);

/// c(e) such that hertz_damped_restitution(c) == e (bisection, cached). e in [restitution_min, 1].
double damping_coefficient_calibrated(double e);

/// c(e) under the chosen mapping.
double damping_coefficient(double e, DampingMapping mapping);

/// Damping coefficient eta_n = c sqrt(S m*) [kg/s].
inline double dashpot_coefficient(double c, double stiffness, double m_star) {
  return c * std::sqrt(stiffness * m_star);
}

/// The sub-model as a policy of ContactLaw (contact_model.hpp). Constant part of the pair:
/// cn = c sqrt(2 E* sqrt(R*) m*), so eta_n = c sqrt(S_n m*) = cn delta^(1/4); the tangential
/// dashpot eta_t = c sqrt(k_t m*) = eta_t_ratio eta_n with eta_t_ratio = sqrt(k_t / S_n).
struct ViscoelasticDamping {
  static double coefficient(double c, double E_star, double R_star, double m_star) {
    return c * std::sqrt(hertz_stiffness_prefactor * E_star * std::sqrt(R_star) * m_star);
  }
  /// eta_n [N s/m] from cn and q = delta^(1/4).
  static double normal(double cn, double q) { return cn * q; }
  /// F_n = max(0, F_ne - eta_n v_n) [N]: the contact never attracts.
  static double damped_normal_force(double F_ne, double eta_n, double v_n) {
    const double F_n = F_ne - eta_n * v_n;
    return F_n > 0.0 ? F_n : 0.0;
  }
  static double tangential(double eta_t_ratio, double eta_n) { return eta_t_ratio * eta_n; }
};

}  // namespace fluidbed::dem
