#pragma once
// The Particle Bed Model (Foscolo and Gibilaro 1984, 1987) built on any registered closure.
// All quantities SI; voidage eps in (0, 1].
#include "fluidbed/theory/drag.hpp"
#include "fluidbed/theory/material.hpp"

#include <optional>
#include <string>
#include <vector>

namespace fluidbed::theory {

/// Where homogeneous fluidization ends (u_K reaches u_D).
struct BubblingPoint {
  enum class Kind {
    at_eps0,  ///< u_K >= u_D already at eps0: bubbles from minimum fluidization (Geldart B)
    crossing, ///< first eps above eps0 where u_K = u_D (Geldart A)
    stable    ///< u_K < u_D up to eps -> 1: homogeneous at every velocity (liquid beds)
  };
  Kind kind = Kind::stable;
  std::optional<double> eps_mb;  ///< minimum-bubbling voidage; empty when stable
  std::optional<double> u_mb;    ///< U_eq(eps_mb) [m/s]; empty when stable
  double max_uK_over_uD = 0;     ///< the largest u_K/u_D over [eps0, 1): the stability margin
};

struct SweepRow {
  double eps, U_eq, u_K, u_D;
};

/// The PBM for one material, one closure and one packed voidage eps0.
class ParticleBed {
 public:
  /// Validates the material and eps0 in (0, 1); throws std::invalid_argument naming the key.
  ParticleBed(const Material& m, std::string_view closure, double eps0);

  const Material& material() const { return drag_.material(); }
  const DragModel& drag() const { return drag_; }
  double eps0() const { return eps0_; }

  /// Superficial velocity holding a uniform suspension at eps: the root in U of
  /// f_d(eps, U) = eps (rho_p - rho_f) g V_p (uniform equilibrium, spec README item 3).
  double U_eq(double eps) const;
  /// Terminal velocity of one particle, U_eq(1).
  double u_t() const { return u_t_; }
  /// Minimum fluidization velocity, U_eq(eps0).
  double u_mf() const { return U_eq(eps0_); }
  /// Voidage in equilibrium with U, the inverse of U_eq on [eps_floor, 1]; U must lie in
  /// (U_eq(eps_floor), u_t) or it throws with the allowed range.
  double eps_eq(double U) const;
  /// dU_eq/deps from the implicit-function theorem on the equilibrium, with GSL derivatives
  /// of the closure's F in eps and ln Re.
  double dU_eq_deps(double eps) const;
  /// Kinematic (continuity) wave speed u_K = (1 - eps) dU_eq/deps.
  double u_K(double eps) const { return (1.0 - eps) * dU_eq_deps(eps); }
  /// Dynamic (elastic) wave speed, Eq. (8): u_D = sqrt(3.2 g d (1 - eps)(rho_p - rho_f)/rho_p).
  double u_D(double eps) const;

  /// The minimum bubbling point: first eps >= eps0 where u_K reaches u_D (scan of
  /// `scan_points` intervals, then Brent to 1e-12).
  BubblingPoint minimum_bubbling(int scan_points = 4000) const;

  /// The fluidization curve's packed branch: the pressure drop across the fixed bed at eps0
  /// (particles at rest) over the bed's buoyant weight per area, at superficial velocity U,
  ///   dp / W = f_d(eps0, U) / (eps0 (rho_p - rho_f) g V_p),
  /// from the fluid balance eps dp/L = n f_d (n = (1 - eps0)/V_p) and W/L = (1 - eps0)
  /// (rho_p - rho_f) g (spec README item 3). It is 1 at U = u_mf; above u_mf a free bed
  /// fluidizes and dp/W stays 1 (the plateau). With the Ergun closure it is Ergun's equation
  /// over W/L. U >= 0 [m/s].
  double packed_drop_over_weight(double U) const;
  /// The inverse on the packed branch: U where packed_drop_over_weight(U) = ratio (> 0) [m/s].
  double packed_velocity_at(double ratio) const;

  /// Kinematic shock speed between a lower state eps_below and an upper state eps_above,
  /// both carried by superficial velocity U (particles at v = U - U_eq(eps)):
  /// s = [phi v] / [phi], phi = 1 - eps.
  double kinematic_shock_speed(double eps_below, double eps_above, double U) const;
  /// Bed-surface speed after a step from u1 to u2, Eq. (7): dH/dt = u2 - u1.
  static double surface_speed(double u1, double u2) { return u2 - u1; }  // Eq. (7)
  /// Eq. (7) for a start from the packed bed at rest: u1 = u_mf (spec README item 8).
  double surface_speed_from_packed(double u2) const { return surface_speed(u_mf(), u2); }

  /// eps, U_eq, u_K, u_D from eps0 towards 1 (n rows, last at 1 - (1-eps0)/n).
  std::vector<SweepRow> sweep(int n) const;

  /// The lowest voidage U_eq/eps_eq work at.
  static constexpr double eps_floor = 0.2;

 private:
  DragModel drag_;
  double eps0_;
  double u_t_;
};

/// The Foscolo-Gibilaro closed form with the Richardson-Zaki law U = u_t eps^n, n from
/// Khan-Richardson and u_t from Dallavalle's drag: homogeneous while
///   (g d / u_t^2)^(1/2) ((rho_p - rho_f)/rho_p)^(1/2) >= 0.56 n (1 - eps)^(1/2) eps^(n-1);
/// eps_mb is where equality holds (searched upward from eps0), u_mb = u_t eps_mb^n.
struct RichardsonZakiCriterion {
  double n;
  double u_t;
  BubblingPoint point;
};
RichardsonZakiCriterion foscolo_gibilaro_rz(const Material& m, double eps0);

/// Terminal velocity from Dallavalle's drag: C_D(Re_t) Re_t^2 = (4/3) Ar.
double dallavalle_terminal_velocity(const Material& m);

}  // namespace fluidbed::theory
