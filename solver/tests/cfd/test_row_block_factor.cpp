// RowBlockFactor (row_block_factor.hpp): the block LDL^T by rows of cells solves A x = b as the
// sparse Cholesky factor does, for the pressure matrix's pattern (5-point, walls or a periodic
// wrap in x), its float copy (the CG's preconditioner) within float round-off, and it refuses a
// matrix that is not SPD. Reference: Eigen's SimplicialLLT on the same
// matrix; tolerance 1e-12 of max |x| (both are backward stable; cond(A) is up to about 1e5 here
// (36 x 100, couplings 0.1-10, the outlet row the only Dirichlet one), so the two solutions
// agree to ~1e-16 x 1e5).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/SparseCholesky>

#include "fluidbed/solver/cfd/fluid.hpp"
#include "fluidbed/solver/cfd/row_block_factor.hpp"

using fluidbed::cfd::RowBlockFactor;

namespace {

constexpr double agreement = 1e-12;  // relative to max |x|, see the header comment
constexpr double preconditioner_agreement = 1e-5;  // the float copy, see below

// A 5-point matrix on nx x ny cells with random positive couplings in [0.1, 10] (the range of
// the pressure equation's T_f between bed and freeboard) and a Dirichlet-like extra diagonal on
// the top row (the outlet), as FluidSolver assembles it.
Eigen::SparseMatrix<double> five_point(int nx, int ny, bool periodic, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> coupling(0.1, 10.0);
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> diag(std::size_t(nx) * ny, 0.0);
  auto link = [&](int a, int b) {
    const double c = coupling(gen);
    t.emplace_back(a, b, -c);
    t.emplace_back(b, a, -c);
    diag[std::size_t(a)] += c;
    diag[std::size_t(b)] += c;
  };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) link(j * nx + i, j * nx + i + 1);
    if (periodic && nx > 2) link(j * nx + nx - 1, j * nx);
    if (j + 1 < ny)
      for (int i = 0; i < nx; ++i) link(j * nx + i, (j + 1) * nx + i);
  }
  for (int i = 0; i < nx; ++i) diag[std::size_t((ny - 1) * nx + i)] += coupling(gen);
  for (std::size_t c = 0; c < diag.size(); ++c) t.emplace_back(int(c), int(c), diag[c]);
  Eigen::SparseMatrix<double> A(nx * ny, nx * ny);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("the row-block factor solves the 5-point pressure matrix as the sparse Cholesky does",
          "[cfd][pressure]") {
  struct Case {
    int nx, ny;
    bool periodic;
  };
  // One column (a 1D bed: the blocks are scalars), narrow and the paper's widths, walls and the
  // periodic wrap, a row count of 1 (no coupling between rows).
  const Case cases[] = {{1, 40, false}, {3, 7, true}, {16, 48, false}, {25, 20, false},
                        {36, 100, false}, {10, 40, true}, {9, 1, false}};
  unsigned seed = 1;
  for (const auto& c : cases) {
    INFO("nx = " << c.nx << ", ny = " << c.ny << (c.periodic ? ", periodic" : ", walls"));
    const auto A = five_point(c.nx, c.ny, c.periodic, seed++);
    Eigen::VectorXd b = Eigen::VectorXd::NullaryExpr(A.rows(), [&](Eigen::Index k) {
      return std::sin(0.37 * double(k)) + 0.1 * double(k % 7);
    });
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(A);
    REQUIRE(llt.info() == Eigen::Success);
    const Eigen::VectorXd reference = llt.solve(b);
    RowBlockFactor rows;
    REQUIRE(rows.factorise(A, c.nx, c.ny));
    Eigen::VectorXd x;
    rows.solve(b, x);
    CHECK(max_abs(x - reference) <= agreement * max_abs(reference));
    // and the residual itself, independent of the reference
    CHECK(max_abs(A * x - b) <= agreement * max_abs(b) * 1e2);
    // The preconditioner's sweeps on the inverses rounded to float: within float round-off
    // (6e-8) times the growth through the ny sweeps of this matrix (cond up to ~1e5): 1e-5.
    Eigen::VectorXd x_pre;
    rows.solve(b, x_pre, RowBlockFactor::Precision::preconditioner);
    CHECK(max_abs(x_pre - reference) <= preconditioner_agreement * max_abs(reference));
    if (c.nx * c.ny > 1) CHECK(max_abs(x_pre - x) > 0.0);  // it is the rounded copy
  }
}

TEST_CASE("the row-block factor refuses a matrix that is not SPD, and a pattern it cannot hold",
          "[cfd][pressure][errors]") {
  auto A = five_point(4, 5, false, 7);
  RowBlockFactor rows;
  A.coeffRef(9, 9) = -1.0;  // a negative diagonal: not positive definite
  CHECK_FALSE(rows.factorise(A, 4, 5));
  Eigen::VectorXd x;
  CHECK_THROWS_AS(rows.solve(Eigen::VectorXd::Ones(20), x), std::logic_error);
  // A coupling two rows apart is outside the block-tridiagonal pattern.
  auto B = five_point(4, 5, false, 8);
  B.coeffRef(0, 8) = -0.5;
  B.coeffRef(8, 0) = -0.5;
  B.makeCompressed();
  CHECK_THROWS_WITH(rows.factorise(B, 4, 5), Catch::Contains("beyond adjacent rows"));
}

TEST_CASE("grids wider than the row-block limit take the sparse factor and agree with the CG",
          "[cfd][pressure]") {
  // nx = max_row_block_cells + 8: the pressure equation goes to Eigen's SimplicialLLT (cholesky,
  // and lagged_cholesky's preconditioner). Both must solve it as the incomplete-Cholesky CG does,
  // to 1e-9 of the pressure drop (the CG's tolerance, as "Cholesky and CG pressure solvers agree").
  using namespace fluidbed::cfd;
  const int nx = max_row_block_cells + 8, ny = 6;
  const FluidGrid g{nx, ny, 0.002 * nx, 0.012, 0.002, false};
  const double rho = 1000.0, mu = 1.3e-3, U_in = 5e-3, dt = 1e-3;
  std::vector<double> eps_old(std::size_t(g.cells()), 0.6), eps_new = eps_old;
  std::vector<double> beta(std::size_t(g.cells()), 8e4), bvx(beta.size(), 0.0), bvy(beta.size());
  for (std::size_t c = 0; c < beta.size(); ++c) bvy[c] = beta[c] * 0.02;
  eps_new[std::size_t(2 * nx + 11)] = 0.5;  // one cell loses fluid volume
  FluidStepInput in{dt, U_in, eps_old, eps_new, beta, bvx, bvy};
  FluidSolver cg(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::conjugate_gradient);
  FluidSolver chol(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::cholesky);
  FluidSolver lagged(g, {rho, mu}, SideWall::no_slip, PressureSolverKind::lagged_cholesky);
  for (auto* s : {&cg, &chol, &lagged}) s->initialise_hydrostatic(eps_old, U_in);
  CHECK_FALSE(chol.pressure_factor_by_rows());
  CHECK_FALSE(lagged.pressure_factor_by_rows());
  const FluidGrid narrow{max_row_block_cells, ny, 0.002 * max_row_block_cells, 0.012, 0.002, false};
  CHECK(FluidSolver(narrow, {rho, mu}, SideWall::no_slip, PressureSolverKind::cholesky)
            .pressure_factor_by_rows());
  REQUIRE(cg.step(in).iterations > 0);
  REQUIRE(chol.step(in).iterations == 0);
  lagged.step(in);
  // A second step with 5 % more drag: the matrix changes, and the first step's factor now
  // preconditions the lagged solver's CG.
  for (std::size_t c = 0; c < beta.size(); ++c) beta[c] *= 1.05;
  in.eps_old = eps_new;
  const FluidStepReport second = lagged.step(in);
  cg.step(in);
  chol.step(in);
  CHECK(second.iterations > 0);
  const double drop = chol.pressure_drop();
  REQUIRE(drop > 0);
  for (int c = 0; c < g.cells(); ++c) {
    CHECK(std::abs(cg.pressure()[c] - chol.pressure()[c]) < 1e-9 * drop);
    CHECK(std::abs(lagged.pressure()[c] - chol.pressure()[c]) < 1e-9 * drop);
  }
}
