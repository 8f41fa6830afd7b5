// Fluid mass conservation with time-varying voidage (Eq. (4) summed over the domain):
//   sum_c (eps_new - eps_old) Omega / dt + outflow - inflow = 0
// holds exactly for the discrete scheme (continuity is imposed per cell and the face fluxes
// telescope), so it must close to the pressure solver's tolerance: 1e-8 of the inflow (brief)
// every step. The balance is recomputed here from public accessors, not taken from the report.
// Also: the particle-fluid exchange summed over faces equals the cell sum
// sum_c (beta_v_c - beta_c ucell_c) Omega (the identity in fluid.hpp), to round-off (1e-12).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "cfd_fields.hpp"
#include "fluidbed/theory/constants.hpp"

using namespace fluidbed::cfd;

namespace {

constexpr double rho = 1000.0, mu = 1.3e-3;
constexpr double U_in = 5e-3;                  // [m/s]
constexpr double dt = 1e-3;                    // [s]
constexpr int steps = 60;
constexpr double eps_background = 0.6, bump_depth = 0.25;  // eps = 0.6 - 0.25 exp(...)
constexpr double bump_radius = 0.006;         // [m]
constexpr double bump_speed = 0.1;            // upward [m/s]
constexpr double beta_bed = 2e5;               // [kg m^-3 s^-1]
constexpr double particle_vy = 0.02;           // particle velocity in the bump [m/s]
constexpr double mass_tolerance = 1e-8;        // relative to the inflow, brief
constexpr double identity_tolerance = 1e-12;   // relative, round-off of a sum of ~1e3 terms

double bump_eps(double x, double y, double t, double x0, double y0) {
  const double yc = y0 + bump_speed * t;
  const double r2 = (x - x0) * (x - x0) + (y - yc) * (y - yc);
  return eps_background - bump_depth * std::exp(-r2 / (bump_radius * bump_radius));
}

void run_bump(const FluidGrid& g, SideWall wall, PressureSolverKind kind) {
  FluidSolver solver(g, {rho, mu}, wall, kind);
  test::StepFields fields(g);
  const double x0 = 0.37 * g.width, y0 = 0.2 * g.height;
  auto fill = [&](std::vector<double>& e, double t) {
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        e[j * g.nx + i] = bump_eps((i + 0.5) * g.dx(), (j + 0.5) * g.dy(), t, x0, y0);
  };
  fill(fields.eps_new, 0.0);
  solver.initialise_hydrostatic(fields.eps_new, U_in);
  const double omega = g.cell_volume(), inflow = U_in * g.width * g.depth;
  double worst = 0, worst_div = 0;
  for (int n = 0; n < steps; ++n) {
    fields.eps_old = fields.eps_new;
    fill(fields.eps_new, (n + 1) * dt);
    for (int c = 0; c < g.cells(); ++c) {
      const double solid = 1 - fields.eps_new[c];
      fields.beta[c] = beta_bed * solid;
      fields.beta_v_x[c] = 0.1 * fields.beta[c] * particle_vy;
      fields.beta_v_y[c] = fields.beta[c] * particle_vy;
    }
    const FluidStepReport rep = solver.step(fields.input(dt, U_in));
    double storage = 0, outflow = 0;
    for (int c = 0; c < g.cells(); ++c)
      storage += (fields.eps_new[c] - fields.eps_old[c]) * omega / dt;
    for (int i = 0; i < g.nx; ++i) outflow += solver.superficial_vy(i, g.ny) * g.dx() * g.depth;
    const double balance = std::abs(storage + outflow - inflow) / inflow;
    worst = std::max(worst, balance);
    worst_div = std::max(worst_div, rep.max_abs_divergence);
    REQUIRE(std::abs(storage) > 0);  // the bump does change the voidage
    REQUIRE(balance < mass_tolerance);
    REQUIRE(rep.mass_balance_relative < mass_tolerance);

    double fx = 0, fy = 0, scale = 0;
    for (int c = 0; c < g.cells(); ++c) {
      fx += (fields.beta_v_x[c] - fields.beta[c] * solver.ux_cell(c)) * omega;
      fy += (fields.beta_v_y[c] - fields.beta[c] * solver.uy_cell(c)) * omega;
      scale += std::abs(fields.beta_v_y[c] * omega);
    }
    REQUIRE(std::abs(rep.exchange_force_x - fx) <= identity_tolerance * scale);
    REQUIRE(std::abs(rep.exchange_force_y - fy) <= identity_tolerance * scale);
  }
  WARN("moving voidage bump: worst mass balance " << worst << " of the inflow, worst |div| "
                                                  << worst_div << " 1/s");
}

}  // namespace

TEST_CASE("mass balance closes with a moving voidage bump (no-slip walls)", "[cfd][mass]") {
  run_bump({16, 48, 0.032, 0.096, 0.002, false}, SideWall::no_slip, PressureSolverKind::cholesky);
}

TEST_CASE("mass balance closes with a moving voidage bump (no-slip walls and CG)", "[cfd][mass]") {
  run_bump({16, 48, 0.032, 0.096, 0.002, false}, SideWall::no_slip,
           PressureSolverKind::conjugate_gradient);
}

TEST_CASE("mass balance closes with a moving voidage bump (periodic)", "[cfd][mass]") {
  run_bump({16, 48, 0.032, 0.096, 0.002, true}, SideWall::free_slip, PressureSolverKind::cholesky);
}

TEST_CASE("Cholesky and CG pressure solvers agree", "[cfd][mass]") {
  const FluidGrid g{12, 36, 0.024, 0.072, 0.002, false};
  FluidSolver cg(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::conjugate_gradient);
  FluidSolver chol(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::cholesky);
  test::StepFields fields(g, eps_background, beta_bed);
  fields.eps_new[5 * g.nx + 4] = 0.5;  // one cell loses fluid volume
  cg.initialise_hydrostatic(fields.eps_old, U_in);
  chol.initialise_hydrostatic(fields.eps_old, U_in);
  const FluidStepReport r1 = cg.step(fields.input(dt, U_in));
  const FluidStepReport r2 = chol.step(fields.input(dt, U_in));
  REQUIRE(r1.mass_balance_relative < mass_tolerance);
  REQUIRE(r2.mass_balance_relative < mass_tolerance);
  REQUIRE(r2.iterations == 0);
  REQUIRE(r1.iterations > 0);
  // both solve the same SPD system: pressures agree to the CG tolerance (1e-9 of the drop)
  const double drop = cg.pressure_drop();
  for (int c = 0; c < g.cells(); ++c)
    REQUIRE(std::abs(cg.pressure()[c] - chol.pressure()[c]) < 1e-9 * drop);
}

TEST_CASE("mass balance closes with a moving voidage bump (no-slip walls, lagged factor)",
          "[cfd][mass]") {
  run_bump({16, 48, 0.032, 0.096, 0.002, false}, SideWall::no_slip,
           PressureSolverKind::lagged_cholesky);
}

namespace {
// The moving bump of run_bump as a stepper, for the lagged-factor comparisons below.
struct BumpStepper {
  FluidGrid g;
  test::StepFields fields;
  double x0, y0;
  int n = 0;
  explicit BumpStepper(const FluidGrid& grid)
      : g(grid), fields(grid), x0(0.37 * grid.width), y0(0.2 * grid.height) {
    fill(fields.eps_new, 0.0);
  }
  void fill(std::vector<double>& e, double t) const {
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        e[j * g.nx + i] = bump_eps((i + 0.5) * g.dx(), (j + 0.5) * g.dy(), t, x0, y0);
  }
  FluidStepInput next() {
    fields.eps_old = fields.eps_new;
    fill(fields.eps_new, (n + 1) * dt);
    for (int c = 0; c < g.cells(); ++c) {
      fields.beta[c] = beta_bed * (1 - fields.eps_new[c]);
      fields.beta_v_x[c] = 0.1 * fields.beta[c] * particle_vy;
      fields.beta_v_y[c] = fields.beta[c] * particle_vy;
    }
    ++n;
    return fields.input(dt, U_in);
  }
};
}  // namespace

TEST_CASE("the lagged factor solves the pressure equation the direct solver solves",
          "[cfd][mass]") {
  // 60 steps of the moving bump: the lagged solver refactorises at step 0 and wherever the
  // renewal rule (lagged_factor_stale, tested against the cheapest cycle in
  // test_lagged_factor_policy.cpp) says so, and iterates in between. Both solve the same SPD
  // system each step, so the pressures agree to the CG tolerance (1e-9 of the drop, as the CG
  // test above).
  const FluidGrid g{16, 48, 0.032, 0.096, 0.002, false};
  FluidSolver lagged(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::lagged_cholesky);
  FluidSolver direct(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::cholesky);
  BumpStepper a(g), b(g);
  lagged.initialise_hydrostatic(a.fields.eps_new, U_in);
  direct.initialise_hydrostatic(b.fields.eps_new, U_in);
  int refactorised = 0, iterated = 0, most = 0;
  std::int64_t age = 0, since = 0;  // the rule's inputs, kept here from the reports
  std::int32_t last_iterations = 0;
  for (int n = 0; n < steps; ++n) {
    const bool renew = n == 0 || lagged_factor_stale(age, last_iterations, since,
                                                     lagged_factor_cost(g.nx));
    const FluidStepReport r1 = lagged.step(a.next());
    const FluidStepReport r2 = direct.step(b.next());
    REQUIRE(r2.iterations == 0);
    REQUIRE(r1.mass_balance_relative < mass_tolerance);
    // The solver renews where the rule says so (a solve beyond lagged_max_iterations would
    // renew too: none here, most <= 20 below). A renewed factor is one step old; 0 iterations
    // alone would not tell (a warm start already at the tolerance needs none).
    const bool factorised = lagged.state().factor_age == 1;
    REQUIRE(factorised == renew);
    if (renew) age = since = 0;
    ++age;
    since += r1.iterations;
    last_iterations = r1.iterations;
    (factorised ? refactorised : iterated) += 1;
    most = std::max(most, r1.iterations);
    const double drop = direct.pressure_drop();
    for (int c = 0; c < g.cells(); ++c)
      REQUIRE(std::abs(lagged.pressure()[c] - direct.pressure()[c]) < 1e-9 * drop);
  }
  // The bump moves 1 % of a cell per step, fast for a lagged factor: its iterations grow with
  // the factor's age, so the rule renews it more than once in 60 steps, and the lagged factor
  // carries most steps.
  INFO("refactorised " << refactorised << ", iterated " << iterated << ", most " << most);
  CHECK(refactorised >= 2);
  CHECK(iterated >= steps / 2);
  CHECK(most <= lagged_max_iterations);
}

TEST_CASE("a restored lagged-factor solver continues bitwise", "[cfd][mass]") {
  // Checkpoints carry the lagged factor's matrix values, its age, the last solve's iterations
  // and their sum since the factor (FluidSolver::State): a solver
  // restored at step 23 (mid-schedule) must give the same bits as the one that ran through.
  const FluidGrid g{16, 48, 0.032, 0.096, 0.002, false};
  FluidSolver through(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::lagged_cholesky);
  BumpStepper a(g);
  through.initialise_hydrostatic(a.fields.eps_new, U_in);
  for (int n = 0; n < 23; ++n) through.step(a.next());
  const FluidSolver::State saved = through.state();
  REQUIRE_FALSE(saved.factor_values.empty());
  REQUIRE(saved.factor_age > 1);  // mid-cycle: the rule's sum of iterations matters
  REQUIRE(saved.factor_iterations > 0);
  FluidSolver resumed(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::lagged_cholesky);
  resumed.restore(saved);
  BumpStepper b = a;  // the same inputs from here on
  int iterated = 0;
  for (int n = 23; n < steps; ++n) {
    const FluidStepReport r1 = through.step(a.next());
    const FluidStepReport r2 = resumed.step(b.next());
    REQUIRE(r1.iterations == r2.iterations);
    iterated += r1.iterations > 0;
    for (int c = 0; c < g.cells(); ++c) REQUIRE(through.pressure()[c] == resumed.pressure()[c]);
  }
  CHECK(iterated > 0);
  // A direct solver refuses the lagged state by name.
  FluidSolver direct(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::cholesky);
  CHECK_THROWS_WITH(direct.restore(saved), Catch::Contains("lagged pressure factor"));
}
