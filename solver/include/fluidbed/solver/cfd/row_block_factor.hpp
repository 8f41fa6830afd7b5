#pragma once
// Exact factor of the pressure matrix by rows of cells: block LDL^T of a block-tridiagonal SPD
// matrix (the block Thomas algorithm; Golub & Van Loan, Matrix Computations, 4th ed., §4.5.1,
// block tridiagonal systems; Meurant 1992, SIAM J. Matrix Anal. Appl. 13, 707).
//
// Ordering the cells row by row (c = j nx + i, fluid.hpp), the 5-point pressure matrix is block
// tridiagonal in the ny rows: A_jj (nx x nx) holds row j's diagonal and its x-face couplings (the
// periodic wrap included), A_j,j+1 = -diag(t_j) the y-face couplings to the row above. With the
// Schur complements
//   S_0 = A_00,   S_j+1 = A_j+1,j+1 - diag(t_j) S_j^-1 diag(t_j),
// every S_j is SPD (A is), and A x = r is solved by
//   forward:  w_0 = S_0^-1 r_0,   w_j+1 = S_j+1^-1 (r_j+1 + t_j o w_j),
//   backward: x_ny-1 = w_ny-1,    x_j = w_j + S_j^-1 (t_j o x_j+1),
// (o: the element-wise product). The factor keeps the dense inverses S_j^-1 (from the Cholesky
// factor of S_j, S_j^-1 = L^-T L^-1): a solve is 2 ny - 1 dense nx x nx products, axpy by axpy
// over contiguous columns into accumulators held in registers (vectorised, no reduction: the
// same bits on every instruction set and thread count). A copy of the inverses rounded to float
// serves as the lagged CG's preconditioner (Precision::preconditioner: half the memory traffic;
// an SPD M within float round-off of A, and the CG's own residual sets the accuracy); the direct
// solve keeps the doubles. Cost: about nx^3 ny / 2 multiply-adds to factorise, 2 nx^2 ny per
// solve, 1.5 nx^2 ny doubles of memory. It serves narrow grids (FluidSolver takes it up to
// max_row_block_cells = 64 cells per row; the project's beds have nx <= 36). Measured on the
// paper's water grid (36 x 100, one thread, this project's 2-core AMD EPYC VM, 2026-12-23):
// factorise 0.78 ms, solve 33 us; the sparse AMD factor it replaced (62161 non-zeros in L) took
// about 2.3 ms to factorise and 90 us per solve, scattered accesses bounding its triangular
// solves.
#include <Eigen/SparseCore>

#include <vector>

namespace fluidbed::cfd {

class RowBlockFactor {
 public:
  /// Factorises the n x n matrix A (n = nx ny; only couplings inside a row and between
  /// adjacent rows may be non-zero; A symmetric). Returns false where A is not numerically SPD
  /// (a pivot of some S_j not positive and finite); the factor is then unusable.
  bool factorise(const Eigen::SparseMatrix<double>& A, int nx, int ny);
  /// exact: x = A^-1 r to round-off. preconditioner: the same sweeps on the inverses rounded to
  /// float (half the memory traffic), x = M^-1 r for an SPD M within ~1e-7 of A: for a
  /// preconditioned CG, whose own residual sets the accuracy.
  enum class Precision { exact, preconditioner };
  /// x = A^-1 r for the factorised A (x and r may not alias). Not thread-safe: the sweeps work in
  /// the factor's own buffers (one solve at a time per factor).
  void solve(const Eigen::VectorXd& r, Eigen::VectorXd& x, Precision precision = Precision::exact) const;

 private:
  int nx_ = 0, ny_ = 0;
  std::ptrdiff_t ld_ = 0;  ///< stored values per column of a block: nx padded to whole registers
  bool ready_ = false;
  std::vector<double> inverse_;   ///< S_j^-1, ny blocks of nx columns of ld (symmetric, whole)
  std::vector<float> inverse_float_;  ///< inverse_ rounded to float (Precision::preconditioner)
  std::vector<double> coupling_;  ///< t_j, (ny - 1) rows of nx: -A(cell(i, j), cell(i, j + 1))
  std::vector<double> work_;      ///< the dense Schur complement and its factor (nx x nx each)
  mutable std::vector<double> w_;  ///< the sweeps' w_j and x_j (ny rows of ld each) and one row
};

}  // namespace fluidbed::cfd
