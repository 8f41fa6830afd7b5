#pragma once
// Tangential contact sub-model 4/5: Coulomb friction limit on the tangential force.
//
//   |F_t| <= mu |F_n|;  if exceeded, F_t <- mu |F_n| F_t/|F_t| and the spring is reset to be
//   consistent with the capped force: xi = -(F_t + eta_t v_t)/k_t         (Coulomb's law;
//   Di Renzo & Di Maio, Chem. Eng. Sci. 59 (2004) 525, Eq. (13); LAMMPS granular "mindlin")
//
// Validity: dry friction, one coefficient for static and kinetic friction.
#include "vec.hpp"

#include <cmath>

namespace fluidbed::dem {

/// Applies the Coulomb cap to F_t in place and resets xi when sliding. Returns true if sliding.
template <class V>
bool coulomb_limit(double mu, double F_n, double k_t, double eta_t, V v_t, V& F_t, V& xi) {
  const double Ft2 = norm2(F_t);
  const double limit = mu * std::fabs(F_n);
  if (Ft2 <= limit * limit) return false;
  if (Ft2 > 0.0) {
    F_t = (limit / std::sqrt(Ft2)) * F_t;
  }
  xi = (k_t > 0.0) ? (-1.0 / k_t) * (F_t + eta_t * v_t) : V{};
  return true;
}

/// F_t scaled to length `limit`: copysign for a planar component (exact), F_t limit/|F_t| in 3D.
inline double scaled_to_length(double F_t, double /*Ft2*/, double limit) {
  return std::copysign(limit, F_t);
}
template <class V>
V scaled_to_length(V F_t, double Ft2, double limit) {
  return (limit / std::sqrt(Ft2)) * F_t;
}
/// |F_t| > limit: on the component itself in the plane, on the squares in 3D.
inline bool beyond_limit(double F_t, double /*Ft2*/, double limit) {
  return std::fabs(F_t) > limit;
}
template <class V>
bool beyond_limit(V /*F_t*/, double Ft2, double limit) {
  return Ft2 > limit * limit;
}
/// The spring consistent with the capped force, xi = -(F_t + eta_t v_t) / k_t (k_t > 0).
inline double spring_at(double F_t, double eta_t, double v_t, double k_t) {
  return -(F_t + eta_t * v_t) / k_t;
}
template <class V>
V spring_at(V F_t, double eta_t, V v_t, double k_t) {
  return (-1.0 / k_t) * (F_t + eta_t * v_t);
}

/// The sub-model as a policy of ContactLaw (contact_model.hpp), written without branches (the
/// selects compile to masks in the vectorised pair loop). F_n >= 0.
struct CoulombFriction {
  template <class T>
  static void cap(double mu, double F_n, double k_t, double eta_t, T v_t, T& F_t, T& xi) {
    const double Ft2 = norm2(F_t);
    const double limit = mu * F_n;
    const bool slide = beyond_limit(F_t, Ft2, limit);
    const T capped = scaled_to_length(F_t, Ft2, limit);
    const T reset = spring_at(capped, eta_t, v_t, k_t > 0.0 ? k_t : 1.0);
    F_t = slide ? capped : F_t;
    xi = slide ? (k_t > 0.0 ? reset : T{}) : xi;
  }
};

}  // namespace fluidbed::dem
