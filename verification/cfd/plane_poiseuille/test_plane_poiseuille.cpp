// Developed plane Poiseuille flow between no-slip side walls (eps = 1, beta = 0), uniform inlet
// (the viscous term of the momentum equation, Eq. (5)):
// far from the inlet the profile is u(x) = 1.5 U (1 - (2x/W - 1)^2), the laminar solution of the
// Navier-Stokes equations between parallel plates (e.g. F. M. White, Viscous Fluid Flow, 3rd ed.,
// Sect. 3-3.2), U the mean velocity. Tolerance 2 % (brief) at the cell centres of a row near the
// outlet; a second-order scheme on 20 cells across is well inside it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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
/// Smallest observed order accepted for a second-order scheme: 2 less 15 % for what the
/// steady criterion and the entrance flow leave in the error [-].
constexpr double min_order = 1.7;

struct PoiseuilleErrors {
  double centre = 0, max_profile = 0;  ///< relative to the centre velocity [-]
  int steps = 0;
  double change = 1;
};

/// Runs the channel on nx x (2.5 nx) cells to steady state and measures the profile errors.
PoiseuilleErrors run_poiseuille(int cells_x) {
  const int cells_y = cells_x * ny / nx;
  const FluidGrid g{cells_x, cells_y, width, height, 0.001, false};
  const double dx = g.dx(), dy = g.dy();
  const double dt = viscous_number * rho / (mu * (1 / (dx * dx) + 1 / (dy * dy)));
  FluidSolver solver(g, {rho, mu}, SideWall::no_slip);
  test::StepFields fields(g);
  solver.initialise_hydrostatic(fields.eps_new, U_mean);
  std::vector<double> v_prev = solver.v_faces();
  PoiseuilleErrors e;
  for (; e.steps < max_steps * (cells_x / nx) * (cells_x / nx) + max_steps && e.change > steady_change;
       ++e.steps) {
    solver.step(fields.input(dt, U_mean));
    e.change = 0;
    for (std::size_t f = 0; f < v_prev.size(); ++f)
      e.change = std::max(e.change, std::abs(solver.v_faces()[f] - v_prev[f]) / U_mean);
    v_prev = solver.v_faces();
  }
  const int j = cells_y - 1 - rows_below_top * cells_y / ny;
  const double u_centre = poiseuille_peak * U_mean;
  for (int i = 0; i < cells_x; ++i) {
    const double x = (i + 0.5) * dx, s = 2 * x / width - 1;
    const double u_ref = poiseuille_peak * U_mean * (1 - s * s);
    e.max_profile = std::max(e.max_profile,
                             std::abs(solver.uy_cell(j * cells_x + i) - u_ref) / u_centre);
  }
  // centre: the cell just right of x = W/2 (cells_x even)
  const double x_c = (cells_x / 2 + 0.5) * dx, s_c = 2 * x_c / width - 1;
  const double centre_ref = poiseuille_peak * U_mean * (1 - s_c * s_c);
  e.centre = std::abs(solver.uy_cell(j * cells_x + cells_x / 2) - centre_ref) / centre_ref;
  return e;
}

}  // namespace

TEST_CASE("plane Poiseuille profile between no-slip walls", "[cfd][poiseuille]") {
  const PoiseuilleErrors e = run_poiseuille(nx);
  INFO("steps to steady: " << e.steps << ", last change " << e.change);
  REQUIRE(e.change <= steady_change);
  INFO("centre error " << e.centre << ", max profile error / u_max " << e.max_profile);
  REQUIRE(e.centre < tolerance);
  REQUIRE(e.max_profile < tolerance);
}

TEST_CASE("plane Poiseuille: second-order convergence on three grids", "[cfd][poiseuille]") {
  // The convergence table (deal.II step-7 style): the max profile error on 10 x 25, 20 x 50 and
  // 40 x 100 cells and the observed order log2(e_h / e_h/2). The scheme is second order in
  // space; the order must be at least min_order on both refinements.
  std::vector<std::pair<int, PoiseuilleErrors>> rows;
  for (int cells : {nx / 2, nx, 2 * nx}) rows.emplace_back(cells, run_poiseuille(cells));
  std::ostringstream table;
  table << "cells | max profile error | centre error | observed order (max) | steps\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& [cells, e] = rows[k];
    table << cells << " x " << cells * ny / nx << " | " << e.max_profile << " | " << e.centre
          << " | "
          << (k ? std::to_string(std::log2(rows[k - 1].second.max_profile / e.max_profile)) : "-")
          << " | " << e.steps << "\n";
  }
  INFO(table.str());
  for (const auto& [cells, e] : rows) REQUIRE(e.change <= steady_change);
  for (std::size_t k = 1; k < rows.size(); ++k)
    CHECK(std::log2(rows[k - 1].second.max_profile / rows[k].second.max_profile) >= min_order);
  WARN(table.str());  // the table in the test log
}
