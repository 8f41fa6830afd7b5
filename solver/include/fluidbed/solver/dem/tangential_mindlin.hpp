#pragma once
// Tangential contact sub-model 3/5: Mindlin "no-slip" tangential spring with history, after
// Di Renzo & Di Maio, Chem. Eng. Sci. 59 (2004) 525 (their model "MD no-slip", Table 1):
//
//   k_t  = 8 G* a,   a = sqrt(R* delta),   1/G* = (2 - nu_i)/G_i + (2 - nu_j)/G_j,
//          G = E / (2 (1 + nu))                         (Mindlin 1949; Di Renzo & Di Maio Eq. (12))
//   xi  <- rotate(xi) + v_t dt        tangential displacement, stored per contact (history)
//   F_t  = -k_t xi - eta_t v_t,   eta_t = c(e) sqrt(k_t m*)  (same prefactor c as the normal
//                                                             dashpot, EDEM/LIGGGHTS convention)
//
// rotate(xi): the stored displacement is projected onto the current tangent plane and rescaled
// to its previous length (as LAMMPS granular does), so a rigidly rotating pair keeps its spring.
// Validity: small tangential displacement, elastic bodies, constant normal load during
// micro-slip is NOT modelled (the full Mindlin-Deresiewicz loading/unloading hysteresis is
// replaced by the no-slip spring plus the Coulomb cap, Coulomb sub-model 4/5), which
// Di Renzo & Di Maio (2004) show reproduces Maw, Barber & Fawcett (1976) oblique impacts.
#include "normal_hertz.hpp"
#include "vec.hpp"

#include <cmath>

namespace fluidbed::dem {

/// Prefactor of k_t = 8 G* a (Mindlin 1949).
inline constexpr double mindlin_stiffness_prefactor = 8.0;

/// Effective shear modulus G* [Pa].
inline double effective_shear_modulus(double E_i, double nu_i, double E_j, double nu_j) {
  const double G_i = E_i / (2.0 * (1.0 + nu_i));
  const double G_j = E_j / (2.0 * (1.0 + nu_j));
  return 1.0 / ((2.0 - nu_i) / G_i + (2.0 - nu_j) / G_j);
}

/// k_t [N/m].
inline double mindlin_tangential_stiffness(double G_star, double a) {
  return mindlin_stiffness_prefactor * G_star * a;
}

/// Rotate the stored displacement xi into the tangent plane of normal n, preserving |xi|.
template <class V>
V project_history(V xi, V n) {
  const double old2 = norm2(xi);
  if (old2 == 0.0) return xi;
  const V p = xi - dot(xi, n) * n;
  const double new2 = norm2(p);
  if (new2 == 0.0) return p;
  return std::sqrt(old2 / new2) * p;
}

/// Trial tangential force F_t = -k_t xi - eta_t v_t [N] (before the Coulomb cap).
template <class V>
V mindlin_tangential_force(double k_t, double eta_t, V xi, V v_t) {
  return (-k_t) * xi - eta_t * v_t;
}

/// Planar contacts carry their spring as one signed length s along the tangent t = (-n_y, n_x)
/// of the step that stored it (xi = s t, stored as (hx, hy) = xi and hz = s). In the plane the
/// rotation of project_history onto the new tangent is exact without a square root:
/// xi -> sign(xi . t_new) |s| t_new. Returns the rotated s.
inline double rotate_planar_history(double hx, double hy, double s, double nx, double ny) {
  const double proj = hy * nx - hx * ny;  // xi . t_new
  const double len = std::fabs(s);
  return proj > 0.0 ? len : (proj < 0.0 ? -len : 0.0);
}

/// The sub-model as a policy of ContactLaw (contact_model.hpp): k_t = 8 G* a = kt_ratio kn
/// sqrt(delta) with kt_ratio = 8 G* / ((4/3) E*) = 6 G*/E*. T is double (the planar tangent
/// component) or V3.
struct MindlinTangential {
  static double ratio(double G_star, double E_star) {
    return mindlin_stiffness_prefactor * G_star / (hertz_force_prefactor * E_star);
  }
  static double stiffness(double kt_ratio, double kn, double sd) { return kt_ratio * kn * sd; }
  /// sqrt(k_t / S_n) = sqrt(8 G* / (2 E*)): the tangential dashpot relative to the normal one.
  static double damping_ratio(double G_star, double E_star) {
    return std::sqrt(mindlin_stiffness_prefactor * G_star / (hertz_stiffness_prefactor * E_star));
  }
  template <class T>
  static T force(double k_t, double eta_t, T xi, T v_t) {
    return mindlin_tangential_force(k_t, eta_t, xi, v_t);
  }
};

}  // namespace fluidbed::dem
