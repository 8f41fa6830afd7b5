#pragma once
// Contact geometry, computed once per pair (or particle-wall) before the sub-models run:
// overlap delta, unit normal n (from j to i, or the wall normal), normal relative velocity v_n
// (> 0 separating) and tangential relative velocity v_t of the contact point.
//
//   delta = R_i + R_j - |x_i - x_j|,   n = (x_i - x_j)/|x_i - x_j|
//   v_c   = (v_i - v_j) - (R_i w_i + R_j w_j) x n,   v_n = v_c . n,   v_t = v_c - v_n n
//
// (rigid-body kinematics of the contact point at distance R from each centre; for a wall,
// R_j w_j = 0, v_j = 0, n = wall normal and delta = R_i - distance to the plane.)
#include "vec.hpp"

#include <cmath>

namespace fluidbed::dem {

/// Pseudo-2D treatment: `planar` locks z = 0, v_z = 0 and keeps only w_z (fast path);
/// `full3d` integrates all six degrees of freedom between the front and back walls.
enum class Mode { planar, full3d };

template <class V>
struct ContactGeometry {
  double delta = 0;  ///< overlap [m], > 0 in contact
  V n{};             ///< unit normal, pointing towards particle i
  double v_n = 0;    ///< normal relative velocity [m/s], > 0 separating
  V v_t{};           ///< tangential relative velocity of the contact point [m/s]
};

/// Planar geometry: d = x_i - x_j (with periodic shift), dv = v_i - v_j, wR = R_i w_i + R_j w_j
/// (z components; w x n = w (-n_y, n_x)). `dist` = |d| > 0.
inline ContactGeometry<V2> planar_geometry(V2 d, double dist, double r_sum, V2 dv, double wR) {
  ContactGeometry<V2> g;
  const double inv = 1.0 / dist;
  g.delta = r_sum - dist;
  g.n = {d.x * inv, d.y * inv};
  const V2 vc{dv.x + wR * g.n.y, dv.y - wR * g.n.x};
  g.v_n = dot(vc, g.n);
  g.v_t = vc - g.v_n * g.n;
  return g;
}

/// Planar contact-point velocity in the basis (n, t), t = (-n_y, n_x): v_c = dv - wR e_z x n
/// = (dv_x + wR n_y, dv_y - wR n_x), v_n = v_c . n, v_t = v_c . t. The pair loop and the
/// planar walls (dv = v_i, wR = R_i w_i) both use it.
struct PlanarKinematics {
  double v_n = 0;  ///< [m/s], > 0 separating
  double v_t = 0;  ///< [m/s], along t
};
inline PlanarKinematics planar_kinematics(double nx, double ny, double dvx, double dvy,
                                          double wR) {
  const double vcx = dvx + wR * ny;
  const double vcy = dvy - wR * nx;
  return {vcx * nx + vcy * ny, vcy * nx - vcx * ny};
}

/// 3D geometry, same conventions with wR = R_i w_i + R_j w_j as a vector.
inline ContactGeometry<V3> full3d_geometry(V3 d, double dist, double r_sum, V3 dv, V3 wR) {
  ContactGeometry<V3> g;
  const double inv = 1.0 / dist;
  g.delta = r_sum - dist;
  g.n = inv * d;
  const V3 vc = dv - cross(wR, g.n);
  g.v_n = dot(vc, g.n);
  g.v_t = vc - g.v_n * g.n;
  return g;
}

/// Planar particle-wall geometry: n the wall's inward normal, v, w_z R of the particle.
inline ContactGeometry<V2> planar_wall_geometry(V2 n, double delta, V2 v, double wR) {
  ContactGeometry<V2> g;
  g.delta = delta;
  g.n = n;
  const V2 vc{v.x + wR * n.y, v.y - wR * n.x};
  g.v_n = dot(vc, n);
  g.v_t = vc - g.v_n * n;
  return g;
}

/// 3D particle-wall geometry.
inline ContactGeometry<V3> full3d_wall_geometry(V3 n, double delta, V3 v, V3 wR) {
  ContactGeometry<V3> g;
  g.delta = delta;
  g.n = n;
  const V3 vc = v - cross(wR, n);
  g.v_n = dot(vc, n);
  g.v_t = vc - g.v_n * n;
  return g;
}

/// z component of n x F (the planar torque lever); torque on i is -R_i (n x F_t).
inline double cross_z(V2 n, V2 f) { return n.x * f.y - n.y * f.x; }

}  // namespace fluidbed::dem
