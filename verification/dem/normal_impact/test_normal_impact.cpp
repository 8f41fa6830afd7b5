// Normal impact, particle-wall and particle-particle (after MFiX DEM-01/02): measured restitution
// against the target, and the elastic contact duration against Hertz theory.
#include "fluidbed/solver/dem/stability.hpp"
#include "fluidbed/solver/dem/system.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace fluidbed::dem;

namespace {

constexpr double radius = 1e-4;            // [m], the glass of Table 1
constexpr double steps_per_contact = 1000;  // dt = t_c / 1000: duration resolved to 0.1 %
constexpr double restitution_tolerance = 0.01;  // 1 %, the requirement
constexpr double duration_tolerance = 0.01;     // 1 %; 2.87 is itself rounded (exact 2.868)

struct Impact {
  double restitution = 0;
  double duration = 0;  // [s]
  double t_c_theory = 0;
};

// One collision at normal speed v (relative speed for a pair), no gravity, no friction needed.
Impact collide(bool with_wall, Mode mode, double e, double v, DampingMapping mapping,
               double steps = steps_per_contact) {
  DemConfig c;
  c.mode = mode;
  c.gravity = 0;
  c.box_width = 0.004;
  c.box_height = 0.004;
  c.box_depth = 0.004;
  c.restitution_pp = c.restitution_pw = e;
  c.damping_mapping = mapping;
  DemSystem probe(c);
  const double m = probe.config().species[0].density * 4.0 / 3.0 * M_PI * std::pow(radius, 3);
  const double E_star = with_wall ? probe.wall_params(0).E_star : probe.pair_params(0, 0).E_star;
  const double m_star = with_wall ? m : 0.5 * m;
  const double R_star = with_wall ? radius : 0.5 * radius;
  Impact out;
  out.t_c_theory = hertz_contact_time(m_star, R_star, E_star, v);
  c.dt = out.t_c_theory / steps;
  c.allow_unstable_dt = true;  // single collision: the bed-bottom criterion does not apply
  DemSystem s(c);
  const double gap = 5.0 * v * c.dt;  // a few steps of free flight before contact
  if (with_wall) {
    s.add_particle(0.002, radius + gap, 0, radius, 0, 0, -v, 0);
  } else {
    s.add_particle(0.002 - radius - 0.5 * gap, 0.002, 0, radius, 0, 0.5 * v, 0, 0);
    s.add_particle(0.002 + radius + 0.5 * gap, 0.002, 0, radius, 0, -0.5 * v, 0, 0);
  }
  const Particles& p = s.particles();
  auto overlap = [&] {
    if (with_wall) return radius - p.y[0];
    return 2 * radius - std::fabs(p.x[1] - p.x[0]);
  };
  bool touched = false;
  std::int64_t in_contact = 0;
  for (int k = 0; k < 100 * static_cast<int>(steps); ++k) {
    s.step();
    if (overlap() > 0) {
      touched = true;
      ++in_contact;
    } else if (touched) {
      break;
    }
  }
  out.duration = static_cast<double>(in_contact) * c.dt;
  out.restitution = with_wall ? p.vy[0] / v : (p.vx[1] - p.vx[0]) / v;
  return out;
}

}  // namespace

TEST_CASE("normal impact: restitution equals its target within 1 %", "[normal_impact]") {
  for (bool wall : {true, false})
    for (Mode mode : {Mode::planar, Mode::full3d})
      for (double e : {0.5, 0.9, 1.0})
        for (double v : {0.01, 0.1, 1.0}) {
          const Impact r = collide(wall, mode, e, v, DampingMapping::calibrated);
          INFO((wall ? "wall" : "pair") << " mode " << static_cast<int>(mode) << " e " << e
                                        << " v " << v << " measured " << r.restitution);
          CHECK(r.restitution == Approx(e).epsilon(restitution_tolerance));
        }
}

TEST_CASE("normal impact: the Tsuji mapping misses the target for Hertz", "[normal_impact]") {
  // Reference behaviour (damping.hpp): the linear-spring mapping gives e_actual ~ 0.55 at
  // e_target 0.5; this documents why the calibrated mapping is the default.
  const Impact r = collide(true, Mode::planar, 0.5, 0.1, DampingMapping::tsuji);
  CHECK(r.restitution == Approx(hertz_damped_restitution(damping_coefficient_tsuji(0.5)))
                             .epsilon(restitution_tolerance));
  CHECK(r.restitution > 0.5 * (1 + restitution_tolerance));
}

TEST_CASE("normal impact: elastic contact duration matches Hertz within 1 %", "[normal_impact]") {
  // t_c = 2.87 (m*^2/(R* E*^2 v))^(1/5), Johnson (1985) Sect. 11.4
  for (bool wall : {true, false})
    for (double v : {0.01, 0.1, 1.0}) {
      const Impact r = collide(wall, Mode::planar, 1.0, v, DampingMapping::calibrated);
      INFO((wall ? "wall" : "pair") << " v " << v);
      CHECK(r.duration == Approx(r.t_c_theory).epsilon(duration_tolerance));
    }
}

TEST_CASE("normal impact: the restitution converges with dt at the integrator's order",
          "[normal_impact][convergence]") {
  // The convergence table of the DEM (deal.II step-7 style): the error |e_measured - e| of a
  // wall impact (e = 0.5, 0.1 m/s, planar) at t_c/25, t_c/50 and t_c/100, and the
  // observed order log2(err_h / err_h/2). The table is printed in the test log (ctest -V).
  const double e = 0.5, v = 0.1;
  std::vector<double> err;
  std::printf("| steps per contact | dt [s] | measured e | error | observed order |\n"
              "|---|---|---|---|---|\n");
  for (double steps : {25.0, 50.0, 100.0}) {
    const Impact r = collide(true, Mode::planar, e, v, DampingMapping::calibrated, steps);
    err.push_back(std::fabs(r.restitution - e));
    const double order = err.size() > 1 ? std::log2(err[err.size() - 2] / err.back()) : NAN;
    std::printf("| %.1f | %.3e | %.6f | %.3e | %.2f |\n", steps, r.t_c_theory / steps,
                r.restitution, err.back(), order);
  }
  // Velocity Verlet is second order: the observed order must be at least 1.7 on every
  // refinement (2 less 15 %, as for Poiseuille; measured 1.77 and 2.10; t_c/12.5 is not yet
  // asymptotic, 1.69). Below t_c/100 the error meets the floor of
  // the calibrated damping (5e-6 at t_c/200), so the table stops there.
  for (std::size_t k = 1; k < err.size(); ++k) {
    INFO("refinement " << k << ": error " << err[k - 1] << " -> " << err[k]);
    CHECK(std::log2(err[k - 1] / err[k]) >= 1.7);
  }
}
