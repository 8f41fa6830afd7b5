// Fixed bed: uniform eps = 0.45, particles at rest, Ergun drag at the known steady velocity.
// Exact discrete steady state (Eq. 5 with du/dt = 0, uniform u = U/eps so convection and
// viscous terms vanish): 0 = -eps dp/dy + rho eps g_y - beta u  =>  dp/dy = -rho g - beta U/eps^2,
// and beta U/eps^2 is Ergun's pressure drop
//   dp/L = 150 mu (1-eps)^2 U/(eps^3 d^2) + 1.75 rho (1-eps) U^2/(eps^3 d)
// (S. Ergun, Chem. Eng. Prog. 48 (1952) 89-94), evaluated here in that published form.
// Tolerance 1e-6 relative (brief); the scheme reproduces it to round-off.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "cfd_fields.hpp"
#include "fluidbed/theory/constants.hpp"

using namespace fluidbed::cfd;
using Catch::Matchers::WithinRel;

namespace {

constexpr double eps_bed = 0.45;
constexpr double ergun_viscous = 150.0, ergun_inertial = 1.75;  // Ergun (1952)
constexpr double tolerance = 1e-6;                               // relative, brief
constexpr int steps = 20;

struct Fluid {
  double rho, mu, d, U, dt;
};

/// Ergun's pressure drop per unit length of bed [Pa/m], published form.
double ergun_dp_per_length(const Fluid& f) {
  const double phi = 1 - eps_bed, e3 = eps_bed * eps_bed * eps_bed;
  return ergun_viscous * f.mu * phi * phi * f.U / (e3 * f.d * f.d) +
         ergun_inertial * f.rho * phi * f.U * f.U / (e3 * f.d);
}

void check_fixed_bed(const FluidGrid& g, const Fluid& f) {
  const double phi = 1 - eps_bed, u = f.U / eps_bed;
  const double beta = ergun_viscous * phi * phi * f.mu / (eps_bed * f.d * f.d) +
                      ergun_inertial * f.rho * phi * u / f.d;
  FluidSolver solver(g, {f.rho, f.mu}, SideWall::free_slip);
  test::StepFields fields(g, eps_bed, beta);
  solver.initialise_hydrostatic(fields.eps_new, f.U);
  for (int n = 0; n < steps; ++n) solver.step(fields.input(f.dt, f.U));

  const double dpdy_ref = -f.rho * fluidbed::theory::g - ergun_dp_per_length(f);
  INFO("reference dp/dy = " << dpdy_ref << " Pa/m");
  const double dy = g.dy();
  const auto& p = solver.pressure();
  for (int i = 0; i < g.nx; ++i) {
    for (int j = 0; j + 1 < g.ny; ++j)
      REQUIRE_THAT((p[(j + 1) * g.nx + i] - p[j * g.nx + i]) / dy, WithinRel(dpdy_ref, tolerance));
    for (int j = 0; j < g.ny; ++j) {
      REQUIRE_THAT(solver.dpdy_cell(j * g.nx + i), WithinRel(dpdy_ref, tolerance));
      REQUIRE_THAT(solver.uy_cell(j * g.nx + i), WithinRel(u, tolerance));
    }
    // top cell centre is dy/2 below the outlet, where p = 0
    REQUIRE_THAT(p[(g.ny - 1) * g.nx + i], WithinRel(-0.5 * dy * dpdy_ref, tolerance));
  }
  const double drop_ref = -dpdy_ref * (g.ny - 1) * dy;
  REQUIRE_THAT(solver.pressure_drop(), WithinRel(drop_ref, tolerance));
}

const Fluid water{1000.0, 1.3e-3, 200e-6, 1e-3, 1e-3};   // glass in water, U = 1 mm/s
const Fluid air{1.205, 1.8e-5, 70e-6, 5e-3, 1e-4};       // alumina in air, U = 5 mm/s

}  // namespace

TEST_CASE("fixed bed pressure gradient matches Ergun in water (1D)", "[cfd][ergun]") {
  check_fixed_bed({1, 50, 0.01, 0.2, 0.01, false}, water);
}

TEST_CASE("fixed bed pressure gradient matches Ergun in air (1D)", "[cfd][ergun]") {
  check_fixed_bed({1, 50, 0.005, 0.1, 0.005, false}, air);
}

TEST_CASE("fixed bed pressure gradient matches Ergun in water (2D)", "[cfd][ergun]") {
  check_fixed_bed({8, 40, 0.016, 0.08, 0.002, false}, water);
}

TEST_CASE("fixed bed pressure gradient matches Ergun in air (2D)", "[cfd][ergun]") {
  check_fixed_bed({8, 40, 0.008, 0.04, 0.001, false}, air);
}

// Bed in the lower half under a particle-free freeboard, started from the hydrostatic state with
// dt = 1 ms, about 7 times rho eps / beta: an explicit drag would be unstable (dt beta/(rho eps)
// > 2); the implicit one must settle to the same steady gradients as above, Ergun's inside the
// bed (two rows away from the bed surface) and hydrostatic in the freeboard, 1e-6 relative.
TEST_CASE("fixed bed under a freeboard settles with dt above the drag relaxation time",
          "[cfd][ergun]") {
  const FluidGrid g{6, 40, 0.012, 0.08, 0.002, false};
  const Fluid& f = water;
  const double phi = 1 - eps_bed, u = f.U / eps_bed;
  const double beta = ergun_viscous * phi * phi * f.mu / (eps_bed * f.d * f.d) +
                      ergun_inertial * f.rho * phi * u / f.d;
  REQUIRE(f.dt * beta / (f.rho * eps_bed) > 2);  // explicit drag would be unstable
  const int bed_rows = g.ny / 2, margin = 2;
  test::StepFields fields(g);
  for (int c = 0; c < bed_rows * g.nx; ++c) {
    fields.eps_old[c] = fields.eps_new[c] = eps_bed;
    fields.beta[c] = beta;
  }
  // free slip: no-slip wall friction (a Brinkman layer) would shift dp/dy by ~3e-5
  FluidSolver solver(g, {f.rho, f.mu}, SideWall::free_slip);
  solver.initialise_hydrostatic(fields.eps_new, f.U);
  for (int n = 0; n < 3 * steps; ++n) solver.step(fields.input(f.dt, f.U));
  const double dpdy_bed = -f.rho * fluidbed::theory::g - ergun_dp_per_length(f);
  const double dpdy_free = -f.rho * fluidbed::theory::g;
  for (int i = 0; i < g.nx; ++i) {
    for (int j = 0; j < bed_rows - margin; ++j)
      REQUIRE_THAT(solver.dpdy_cell(j * g.nx + i), WithinRel(dpdy_bed, tolerance));
    for (int j = bed_rows + margin; j < g.ny; ++j)
      REQUIRE_THAT(solver.dpdy_cell(j * g.nx + i), WithinRel(dpdy_free, tolerance));
  }
}

// Convergence (deal.II step-7 style): a graded fixed bed, eps rising linearly from 0.40 at the
// distributor to 0.60 at the outlet (1D, water, U = 0.1 mm/s so that convection, rho U^2 ~
// 1e-5 Pa, and the viscous term stay below 1e-5 of the drag), on 10, 20 and 40 cells. Each
// cell holds eps(y) at its centre and Ergun's beta there. Reference: the exact pressure
// difference between the bottom and top cell centres, the integral of rho g + beta U / eps^2
// (Eq. 5 at rest, as above) over that span, by composite Simpson on 20000 intervals. The
// scheme is second order (cell-centred values, face averages); the observed order
// log2(e_h / e_h/2) must be at least 1.7 on both refinements (2 less 15 %). The table is
// printed in the test log.
TEST_CASE("graded fixed bed: the Ergun pressure drop converges at second order",
          "[cfd][ergun][convergence]") {
  const Fluid f{1000.0, 1.3e-3, 200e-6, 1e-4, 1e-3};
  const double height = 0.02, eps_bottom = 0.40, eps_top = 0.60;
  auto eps_at = [&](double y) { return eps_bottom + (eps_top - eps_bottom) * y / height; };
  auto beta_at = [&](double eps) {
    const double phi = 1 - eps;
    return ergun_viscous * phi * phi * f.mu / (eps * f.d * f.d) +
           ergun_inertial * f.rho * phi * (f.U / eps) / f.d;
  };
  auto gradient = [&](double y) {  // -dp/dy
    const double e = eps_at(y);
    return f.rho * fluidbed::theory::g + beta_at(e) * f.U / (e * e);
  };
  auto simpson = [&](double a, double b) {
    constexpr int n = 20000;
    const double h = (b - a) / n;
    double s = gradient(a) + gradient(b);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * gradient(a + k * h);
    return s * h / 3;
  };
  std::vector<double> err;
  std::printf("| cells | dp reference [Pa] | dp measured [Pa] | relative error | observed order |\n"
              "|---|---|---|---|---|\n");
  for (int ny : {10, 20, 40}) {
    const FluidGrid g{1, ny, 0.002, height, 0.002, false};
    const double dy = g.dy();
    test::StepFields fields(g);
    for (int j = 0; j < ny; ++j) {
      const double e = eps_at((j + 0.5) * dy);
      fields.eps_old[j] = fields.eps_new[j] = e;
      fields.beta[j] = beta_at(e);
    }
    FluidSolver solver(g, {f.rho, f.mu}, SideWall::free_slip);
    solver.initialise_hydrostatic(fields.eps_new, f.U);
    for (int n = 0; n < 3 * steps; ++n) solver.step(fields.input(f.dt, f.U));
    const auto& p = solver.pressure();
    const double measured = p[0] - p[ny - 1];
    const double reference = simpson(0.5 * dy, height - 0.5 * dy);
    err.push_back(std::fabs(measured - reference) / reference);
    const double order = err.size() > 1 ? std::log2(err[err.size() - 2] / err.back()) : NAN;
    std::printf("| %d | %.8g | %.8g | %.3e | %.2f |\n", ny, reference, measured, err.back(), order);
  }
  for (std::size_t k = 1; k < err.size(); ++k) {
    INFO("refinement " << k << ": error " << err[k - 1] << " -> " << err[k]);
    CHECK(std::log2(err[k - 1] / err[k]) >= 1.7);
  }
}
