// Developed plane Poiseuille flow between no-slip side walls (eps = 1, beta = 0), uniform inlet
// (the viscous term of the momentum equation, Eq. (5)):
// far from the inlet the profile is u(x) = 1.5 U (1 - (2x/W - 1)^2), the laminar solution of the
// Navier-Stokes equations between parallel plates (e.g. F. M. White, Viscous Fluid Flow, 3rd ed.,
// Sect. 3-3.2), U the mean velocity. Tolerance 2 % (brief) at the cell centres of a row near the
// outlet; a second-order scheme on 20 cells across is well inside it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "cfd_fields.hpp"

using namespace fluidbed::cfd;

namespace {

constexpr double rho = 1000.0, mu = 1.0;        // viscous liquid: Re = rho U W/mu = 0.1
constexpr double width = 0.01, height = 0.05;   // [m], H = 5 W (entrance length ~ 0.6 W)
constexpr int nx = 20, ny = 50;
constexpr double U_mean = 0.01;                 // [m/s]
constexpr double viscous_number = 0.25;         // mu dt (1/dx^2 + 1/dy^2)/rho, stable below 1/2
constexpr double steady_change = 1e-9;          // relative change of v per step at "steady"
constexpr int max_steps = 20000;
constexpr double poiseuille_peak = 1.5;         // u_max / U of plane Poiseuille flow
constexpr double tolerance = 0.02;              // relative to the centre value, brief
constexpr int rows_below_top = 3;               // checked row: near the outlet

}  // namespace

TEST_CASE("plane Poiseuille profile between no-slip walls", "[cfd][poiseuille]") {
  const FluidGrid g{nx, ny, width, height, 0.001, false};
  const double dx = g.dx(), dy = g.dy();
  const double dt = viscous_number * rho / (mu * (1 / (dx * dx) + 1 / (dy * dy)));
  FluidSolver solver(g, {rho, mu}, SideWall::no_slip);
  test::StepFields fields(g);
  solver.initialise_hydrostatic(fields.eps_new, U_mean);
  std::vector<double> v_prev = solver.v_faces();
  int n = 0;
  double change = 1;
  for (; n < max_steps && change > steady_change; ++n) {
    solver.step(fields.input(dt, U_mean));
    change = 0;
    for (std::size_t f = 0; f < v_prev.size(); ++f)
      change = std::max(change, std::abs(solver.v_faces()[f] - v_prev[f]) / U_mean);
    v_prev = solver.v_faces();
  }
  INFO("steps to steady: " << n << ", last change " << change);
  REQUIRE(change <= steady_change);
  const int j = ny - 1 - rows_below_top;
  const double u_centre = poiseuille_peak * U_mean;
  double max_error = 0;
  for (int i = 0; i < nx; ++i) {
    const double x = (i + 0.5) * dx, s = 2 * x / width - 1;
    const double u_ref = poiseuille_peak * U_mean * (1 - s * s);
    const double err = std::abs(solver.uy_cell(j * nx + i) - u_ref) / u_centre;
    max_error = std::max(max_error, err);
  }
  // centre: the two cells straddling x = W/2 (nx even)
  const double x_c = (nx / 2 + 0.5) * dx, s_c = 2 * x_c / width - 1;
  const double centre_ref = poiseuille_peak * U_mean * (1 - s_c * s_c);
  const double centre_error = std::abs(solver.uy_cell(j * nx + nx / 2) - centre_ref) / centre_ref;
  WARN("Poiseuille: centre error " << centre_error << ", max profile error / u_max " << max_error
                                   << " after " << n << " steps");
  REQUIRE(centre_error < tolerance);
  REQUIRE(max_error < tolerance);
}
