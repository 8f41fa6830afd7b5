#pragma once
// Normal contact sub-model 1/5: Hertz elastic force between two spheres (or a sphere and a
// plane, R_j -> infinity).
//
//   F_ne = (4/3) E* sqrt(R*) delta^(3/2)                          Eq. (4.23) of Johnson (1985)
//   S_n  = dF_ne/d delta = 2 E* sqrt(R* delta) = 2 E* a,  a = sqrt(R* delta) the contact radius
//   1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j,   1/R* = 1/R_i + 1/R_j
//
// Reference: K. L. Johnson, Contact Mechanics, CUP 1985, Sect. 4.2; used in this form by
// Di Renzo & Di Maio, Chem. Eng. Sci. 59 (2004) 525, Table 1 ("Hertz").
// Validity: small elastic overlap, delta << R* (the solver stops a run where delta exceeds
// DemConfig::max_overlap_ratio * min(R_i, R_j)); frictionless, non-adhesive, elastic bodies.
#include <cmath>

namespace fluidbed::dem {

/// Coefficient of F = (4/3) E* a delta, Eq. (4.23) of Johnson (1985).
inline constexpr double hertz_force_prefactor = 4.0 / 3.0;
/// Coefficient of S_n = 2 E* a (derivative of Eq. (4.23)).
inline constexpr double hertz_stiffness_prefactor = 2.0;

/// Effective modulus E* [Pa] of two elastic bodies.
inline double effective_modulus(double E_i, double nu_i, double E_j, double nu_j) {
  return 1.0 / ((1.0 - nu_i * nu_i) / E_i + (1.0 - nu_j * nu_j) / E_j);
}

/// Hertz elastic normal force [N]; `a` = sqrt(R* delta) [m], delta the overlap [m].
inline double hertz_normal_force(double E_star, double a, double delta) {
  return hertz_force_prefactor * E_star * a * delta;
}

/// Hertz normal stiffness S_n = dF/d delta [N/m].
inline double hertz_normal_stiffness(double E_star, double a) {
  return hertz_stiffness_prefactor * E_star * a;
}

/// Overlap [m] at which the Hertz force equals `force` [N] (inverse of Eq. (4.23)).
inline double hertz_overlap_at_force(double E_star, double R_star, double force) {
  return std::cbrt(std::pow(force / (hertz_force_prefactor * E_star * std::sqrt(R_star)), 2.0));
}

/// The sub-model as a policy of ContactLaw (contact_model.hpp). The pair's constant part is
/// precomputed: kn = (4/3) E* sqrt(R*), so F_ne = kn delta sqrt(delta) (Eq. (4.23)) costs no
/// square root beyond sqrt(delta), which the damping and the tangential spring share.
struct HertzNormal {
  static double coefficient(double E_star, double R_star) {
    return hertz_force_prefactor * E_star * std::sqrt(R_star);
  }
  /// F_ne [N] from kn, delta and sd = sqrt(delta).
  static double force(double kn, double delta, double sd) { return kn * delta * sd; }
};

}  // namespace fluidbed::dem
