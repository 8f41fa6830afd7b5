#include "fluidbed/theory/pbm.hpp"

#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/format.hpp"
#include "fluidbed/theory/range_error.hpp"
#include "fluidbed/theory/roots.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace fluidbed::theory {

namespace {

constexpr RootTolerance tight{0.0, 1e-14, 300};
constexpr int max_bracket_doublings = 80;
constexpr double eps_step = 1e-4;      // initial GSL step for d/deps
constexpr double log_Re_step = 1e-3;   // initial GSL step for d/d(ln Re)

std::string num(double x) { return format_number(x, 8); }

// Searches [eps0, 1) for the first voidage where excess(eps) = u_K - u_D reaches zero.
// `ratio` gives u_K/u_D for the stability margin; `U` the equilibrium velocity.
template <class Excess, class Ratio, class Velocity>
BubblingPoint first_crossing(double eps0, int scan_points, Excess excess, Ratio ratio,
                             Velocity U, const std::string& what) {
  BubblingPoint bp;
  const double step = (1.0 - eps0) / scan_points;
  double eps_prev = eps0, h_prev = excess(eps0);
  bp.max_uK_over_uD = ratio(eps0);
  if (h_prev >= 0.0) {
    bp.kind = BubblingPoint::Kind::at_eps0;
    bp.eps_mb = eps0;
    bp.u_mb = U(eps0);
    return bp;
  }
  for (int i = 1; i < scan_points; ++i) {
    const double eps = eps0 + i * step;
    const double h = excess(eps);
    bp.max_uK_over_uD = std::max(bp.max_uK_over_uD, ratio(eps));
    if (h >= 0.0) {
      const double eps_mb = brent_root(excess, eps_prev, eps, what, {1e-13, 0.0, 300});
      bp.kind = BubblingPoint::Kind::crossing;
      bp.eps_mb = eps_mb;
      bp.u_mb = U(eps_mb);
      return bp;
    }
    eps_prev = eps;
    h_prev = h;
  }
  bp.kind = BubblingPoint::Kind::stable;
  return bp;
}

double dynamic_wave_speed(const Material& m, double eps) {  // Eq. (8), d = 2R
  return std::sqrt(3.2 * g * m.d * (1.0 - eps) * (m.rho_p - m.rho_f) / m.rho_p);
}

}  // namespace

ParticleBed::ParticleBed(const Material& m, std::string_view closure, double eps0)
    : drag_(closure, m), eps0_(eps0), u_t_(0.0) {
  require_in_range("eps0", eps0, eps_floor, 1.0, "(packed-bed voidage)", Bounds::closed_open);
  u_t_ = U_eq(1.0);
}

double ParticleBed::packed_drop_over_weight(double U) const {
  require_in_range("U", U, 0.0, 1e6, "(superficial velocity of the packed branch) [m/s]");
  const Material& m = material();
  return m.stokes_drag_scale() * U * drag_.F(eps0_, m.reynolds(U)) / (eps0_ * m.buoyant_weight());
}

double ParticleBed::packed_velocity_at(double ratio) const {
  require_in_range("ratio", ratio, 0.0, 1e6, "(dp over bed weight on the packed branch)",
                   Bounds::open_closed);
  auto G = [&](double U) { return packed_drop_over_weight(U) - ratio; };
  // dp/W grows at least linearly in U (F >= its creeping-flow value): u_mf * ratio brackets
  // from below when ratio >= 1, and the bracket is widened by doubling.
  double lo = 0.0, hi = u_mf() * std::max(ratio, 1.0);
  for (int i = 0; G(hi) <= 0.0; ++i) {
    if (i == max_bracket_doublings)
      throw std::runtime_error("packed_velocity_at: no bracket for dp/W = " + num(ratio));
    lo = hi;
    hi *= 2.0;
  }
  return brent_root(G, lo, hi, "packed_velocity_at", tight);
}

double ParticleBed::U_eq(double eps) const {
  require_in_range("eps", eps, eps_floor, 1.0, "(voidage for U_eq)", Bounds::closed_closed);
  const Material& m = material();
  const double load = eps * m.buoyant_weight();  // uniform equilibrium, spec README item 3
  const double K0 = m.stokes_drag_scale();
  auto G = [&](double U) { return K0 * U * drag_.F(eps, m.reynolds(U)) - load; };
  // Creeping-flow estimate; closures' F grows with Re, so this usually brackets already.
  double hi = load / (K0 * drag_.F(eps, 0.0));
  constexpr double fallback_hi = 1.0;  // [m/s]; Ergun has no creeping-flow drag at eps = 1
  if (!std::isfinite(hi)) hi = fallback_hi;
  for (int i = 0; G(hi) <= 0.0; ++i) {
    if (i == max_bracket_doublings)
      throw std::runtime_error("U_eq: no bracket for eps = " + num(eps) + " with closure " +
                               std::string(drag_.info().name));
    hi *= 2.0;
  }
  return brent_root(G, 0.0, hi, "U_eq(eps = " + num(eps) + ")", tight);
}

double ParticleBed::eps_eq(double U) const {
  const double U_lo = U_eq(eps_floor);
  if (!(U > U_lo && U < u_t_)) {
    throw std::invalid_argument("U = " + num(U) + " m/s is outside the allowed range (" +
                                num(U_lo) + ", " + num(u_t_) +
                                ") m/s for eps_eq: (U_eq(" + num(eps_floor) +
                                "), u_t) with closure " + std::string(drag_.info().name));
  }
  const Material& m = material();
  const double Re = m.reynolds(U);
  const double drag_per_F = m.stokes_drag_scale() * U;
  const double W = m.buoyant_weight();
  auto H = [&](double eps) { return drag_per_F * drag_.F(eps, Re) - eps * W; };
  return brent_root(H, eps_floor, 1.0, "eps_eq(U = " + num(U) + ")", {1e-15, 0.0, 300});
}

double ParticleBed::dU_eq_deps(double eps) const {
  const Material& m = material();
  const double U = U_eq(eps);
  const double Re = m.reynolds(U);
  const double K0 = m.stokes_drag_scale();
  // Keep stencils inside [0, 1] and on one side of a closure's deliberate jump.
  double lo = 0.0, hi = 1.0;
  const double jump = drag_.info().eps_jump;
  if (jump > 0.0) (eps >= jump ? lo : hi) = jump;
  const double h = eps < 1.0 ? std::min(eps_step, 0.25 * std::max(1.0 - eps, eps - lo)) : eps_step;
  const std::string where = std::string(drag_.info().name) + " at eps = " + num(eps);
  const double F = drag_.F(eps, Re);
  const double dF_deps = derivative([&](double e) { return drag_.F(e, Re); }, eps, h, lo, hi,
                                    "dF/deps, " + where, F);
  const double dF_dlnRe = derivative([&](double t) { return drag_.F(eps, std::exp(t)); },
                                     std::log(Re), log_Re_step, -1e300, 1e300,
                                     "dF/dlnRe, " + where, F);
  // G(eps, U) = K0 U F(eps, Re(U)) - eps W = 0  =>  dU/deps = -G_eps / G_U.
  const double G_eps = K0 * U * dF_deps - m.buoyant_weight();
  const double G_U = K0 * (F + dF_dlnRe);
  return -G_eps / G_U;
}

double ParticleBed::u_D(double eps) const {
  require_in_range("eps", eps, 0.0, 1.0, "(voidage for u_D)", Bounds::open_closed);
  return dynamic_wave_speed(material(), eps);
}

BubblingPoint ParticleBed::minimum_bubbling(int scan_points) const {
  return first_crossing(
      eps0_, scan_points, [&](double e) { return u_K(e) - u_D(e); },
      [&](double e) { return u_K(e) / u_D(e); }, [&](double e) { return U_eq(e); },
      "u_K(eps) = u_D(eps) with closure " + std::string(drag_.info().name));
}

double ParticleBed::kinematic_shock_speed(double eps_below, double eps_above, double U) const {
  const double phi_b = 1.0 - eps_below, phi_a = 1.0 - eps_above;
  const double v_b = U - U_eq(eps_below), v_a = U - U_eq(eps_above);
  if (eps_below == eps_above)  // the continuity wave d(phi v)/dphi
    return v_b + phi_b * dU_eq_deps(eps_below);
  return (phi_b * v_b - phi_a * v_a) / (phi_b - phi_a);
}

std::vector<SweepRow> ParticleBed::sweep(int n) const {
  require_in_range("sweep points", n, 2, 1e6, "", Bounds::closed_closed);
  std::vector<SweepRow> rows;
  rows.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double eps = eps0_ + i * (1.0 - eps0_) / n;
    rows.push_back({eps, U_eq(eps), u_K(eps), u_D(eps)});
  }
  return rows;
}

double dallavalle_terminal_velocity(const Material& m) {
  validate(m);
  const double target = 4.0 / 3.0 * m.archimedes();  // C_D Re_t^2 = (4/3) Ar
  auto f = [&](double Re) {
    const double s = 0.63 * std::sqrt(Re) + 4.8;
    return s * s * Re - target;
  };
  const double hi = 2.0 * std::max(target / (4.8 * 4.8), std::sqrt(target) / 0.63) + 1.0;
  const double Re_t = brent_root(f, 0.0, hi, "Dallavalle terminal Re", tight);
  return Re_t * m.mu / (m.rho_f * m.d);
}

RichardsonZakiCriterion foscolo_gibilaro_rz(const Material& m, double eps0) {
  validate(m);
  require_in_range("eps0", eps0, ParticleBed::eps_floor, 1.0, "(packed-bed voidage)",
                   Bounds::closed_open);
  RichardsonZakiCriterion c;
  c.n = khan_richardson_n(m.archimedes());
  c.u_t = dallavalle_terminal_velocity(m);
  // Closed form: 0.56 n (1-eps)^(1/2) eps^(n-1) vs (g d/u_t^2)^(1/2) ((rho_p-rho_f)/rho_p)^(1/2),
  // with 0.56 = 1/sqrt(3.2) from Eq. (8). Written as u_K = n u_t eps^(n-1) (1 - eps) vs u_D.
  auto uK = [&](double e) { return c.n * c.u_t * std::pow(e, c.n - 1.0) * (1.0 - e); };
  auto uD = [&](double e) { return dynamic_wave_speed(m, e); };
  c.point = first_crossing(
      eps0, 4000, [&](double e) { return uK(e) - uD(e); }, [&](double e) { return uK(e) / uD(e); },
      [&](double e) { return c.u_t * std::pow(e, c.n); },
      "Foscolo-Gibilaro criterion with Richardson-Zaki");
  return c;
}

}  // namespace fluidbed::theory
