// Block LDL^T of the pressure matrix by rows of cells: see row_block_factor.hpp.
#include "fluidbed/solver/cfd/row_block_factor.hpp"
#include "../target_clones.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace fluidbed::cfd {
namespace {

using Index = std::ptrdiff_t;
/// Rows of a stored block are padded to a multiple of this (one AVX-512 register of doubles).
constexpr Index lanes = 8;

// Lower Cholesky factor of the dense SPD n x n matrix s (row-major, lower triangle read), in
// place, right-looking: column k is scaled, then the trailing rows are updated by axpys over
// contiguous row segments. col: n values of work. False at a pivot that is not positive and
// finite.
FLUIDBED_CLONES bool dense_cholesky(double* s, Index n, double* col) {
  for (Index k = 0; k < n; ++k) {
    const double pivot = s[k * n + k];
    if (!(pivot > 0.0) || !std::isfinite(pivot)) return false;
    const double l_kk = std::sqrt(pivot);
    s[k * n + k] = l_kk;
    for (Index i = k + 1; i < n; ++i) {
      s[i * n + k] /= l_kk;
      col[i] = s[i * n + k];
    }
    for (Index i = k + 1; i < n; ++i) {
      const double l_ik = col[i];
      double* row = s + i * n;
      for (Index m = k + 1; m <= i; ++m) row[m] -= l_ik * col[m];
    }
  }
  return true;
}

// inv = (L L^T)^-1 for the lower factor l (row-major): X = L^-1 row by row (X_i = (e_i -
// sum_{m<i} L_im X_m) / L_ii), then inv = X^T X as a sum of outer products of X's rows, in
// ascending row order for every entry, mirrored to the upper triangle. x: n x n of work.
FLUIDBED_CLONES void dense_inverse_from_factor(const double* l, Index n, double* x, double* inv) {
  std::fill(x, x + n * n, 0.0);
  for (Index i = 0; i < n; ++i) {
    double* xi = x + i * n;
    xi[i] = 1.0;
    for (Index m = 0; m < i; ++m) {
      const double l_im = l[i * n + m];
      const double* xm = x + m * n;
      for (Index c = 0; c <= m; ++c) xi[c] -= l_im * xm[c];
    }
    const double l_ii = l[i * n + i];
    for (Index c = 0; c <= i; ++c) xi[c] /= l_ii;
  }
  std::fill(inv, inv + n * n, 0.0);
  for (Index m = 0; m < n; ++m) {
    const double* xm = x + m * n;
    for (Index a = 0; a <= m; ++a) {
      const double x_ma = xm[a];
      double* row = inv + a * n;
      for (Index b = 0; b <= a; ++b) row[b] += x_ma * xm[b];
    }
  }
  for (Index a = 0; a < n; ++a)
    for (Index b = a + 1; b < n; ++b) inv[a * n + b] = inv[b * n + a];
}

// out = base + S y (base null: out = S y) for S symmetric, stored as nx columns of ld values
// (ld a multiple of lanes, the rows beyond nx zero): the columns in ascending order, each an axpy
// into accumulators held in registers, chunks of lanes x C rows at a time.
template <Index C, class Value>
[[gnu::always_inline]] inline void product_chunk(const Value* s, Index ld, const double* y,
                                                 Index nx, const double* base, double* out) {
  double acc[lanes * C];
  for (Index k = 0; k < lanes * C; ++k) acc[k] = base ? base[k] : 0.0;
  for (Index b = 0; b < nx; ++b) {
    const double y_b = y[b];
    const Value* col = s + b * ld;
    for (Index k = 0; k < lanes * C; ++k) acc[k] += double(col[k]) * y_b;
  }
  for (Index k = 0; k < lanes * C; ++k) out[k] = acc[k];
}

template <class Value>
[[gnu::always_inline]] inline void symmetric_product(const Value* s, Index ld, const double* y,
                                                     Index nx, const double* base, double* out) {
  constexpr Index wide = 4;
  Index a = 0;
  for (; a + wide * lanes <= ld; a += wide * lanes)
    product_chunk<wide>(s + a, ld, y, nx, base ? base + a : nullptr, out + a);
  for (; a < ld; a += lanes) product_chunk<1>(s + a, ld, y, nx, base ? base + a : nullptr, out + a);
}

// The forward and backward sweeps (header) on rows of ld values: w holds the forward w_j, x the
// result, row one row of work.
template <class Value>
[[gnu::always_inline]] inline void sweeps(const Value* inverse, const double* coupling,
                                          const double* r, double* x, double* w, double* row,
                                          Index nx, Index ld, Index ny) {
  const Index block = nx * ld;
  for (Index j = 0; j < ny; ++j) {
    const double* r_j = r + j * nx;
    if (j == 0) {
      for (Index a = 0; a < nx; ++a) row[a] = r_j[a];
    } else {
      const double* t = coupling + (j - 1) * nx;
      const double* w_prev = w + (j - 1) * ld;
      for (Index a = 0; a < nx; ++a) row[a] = r_j[a] + t[a] * w_prev[a];
    }
    symmetric_product(inverse + j * block, ld, row, nx, nullptr, w + j * ld);
  }
  for (Index a = 0; a < ld; ++a) x[(ny - 1) * ld + a] = w[(ny - 1) * ld + a];
  for (Index j = ny - 2; j >= 0; --j) {
    const double* t = coupling + j * nx;
    const double* x_next = x + (j + 1) * ld;
    for (Index a = 0; a < nx; ++a) row[a] = t[a] * x_next[a];
    symmetric_product(inverse + j * block, ld, row, nx, w + j * ld, x + j * ld);
  }
}

FLUIDBED_CLONES void sweeps_double(const double* inverse, const double* coupling, const double* r,
                                   double* x, double* w, double* row, Index nx, Index ld, Index ny) {
  sweeps(inverse, coupling, r, x, w, row, nx, ld, ny);
}
FLUIDBED_CLONES void sweeps_float(const float* inverse, const double* coupling, const double* r,
                                  double* x, double* w, double* row, Index nx, Index ld, Index ny) {
  sweeps(inverse, coupling, r, x, w, row, nx, ld, ny);
}

}  // namespace

bool RowBlockFactor::factorise(const Eigen::SparseMatrix<double>& A, int nx, int ny) {
  const Index n = Index(nx) * ny;
  if (nx < 1 || ny < 1 || A.rows() != n || A.cols() != n)
    throw std::logic_error("RowBlockFactor: a " + std::to_string(A.rows()) + " x " +
                           std::to_string(A.cols()) + " matrix for " + std::to_string(nx) +
                           " x " + std::to_string(ny) + " cells");
  ready_ = false;
  nx_ = nx;
  ny_ = ny;
  const Index block = Index(nx) * nx;
  ld_ = (nx + lanes - 1) / lanes * lanes;
  inverse_.assign(std::size_t(nx * ld_ * ny), 0.0);
  inverse_float_.assign(inverse_.size(), 0.0f);
  coupling_.assign(std::size_t(nx) * std::size_t(std::max(ny - 1, 0)), 0.0);
  work_.resize(std::size_t(3 * block + nx));
  w_.assign(std::size_t(2 * ld_ * ny + ld_), 0.0);
  double* s = work_.data();
  double* x = s + block;
  double* inv = x + block;
  double* col = inv + block;
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* values = A.valuePtr();
  // A column-major matrix that is compressed (outerIndexPtr gives each column's range).
  if (!A.isCompressed()) throw std::logic_error("RowBlockFactor: the matrix is not compressed");
  for (Index j = 0; j < ny; ++j) {
    std::fill(s, s + block, 0.0);
    const Index first = j * nx;
    for (Index a = 0; a < nx; ++a) {
      const Index c = first + a;
      for (int k = outer[c]; k < outer[c + 1]; ++k) {
        const Index r = inner[k];
        if (r >= first && r < first + nx) {
          s[(r - first) * nx + a] = values[k];
        } else if (r == c - nx) {
          coupling_[std::size_t((j - 1) * nx + a)] = -values[k];
        } else if (r != c + nx) {
          throw std::logic_error("RowBlockFactor: entry (" + std::to_string(r) + ", " +
                                 std::to_string(c) + ") couples cells beyond adjacent rows");
        }
      }
    }
    if (j > 0) {  // S_j = A_jj - diag(t) S_j-1^-1 diag(t)
      const double* t = coupling_.data() + (j - 1) * nx;
      const double* prev = inverse_.data() + (j - 1) * nx * ld_;
      for (Index a = 0; a < nx; ++a)
        for (Index b = 0; b < nx; ++b) s[a * nx + b] -= t[a] * prev[a * ld_ + b] * t[b];
    }
    if (!dense_cholesky(s, nx, col)) return false;
    dense_inverse_from_factor(s, nx, x, inv);
    double* stored = inverse_.data() + j * nx * ld_;
    float* rounded = inverse_float_.data() + j * nx * ld_;
    for (Index b = 0; b < nx; ++b) {
      std::copy(inv + b * nx, inv + (b + 1) * nx, stored + b * ld_);
      for (Index a = 0; a < nx; ++a) rounded[b * ld_ + a] = static_cast<float>(inv[b * nx + a]);
    }
  }
  ready_ = true;
  return true;
}

void RowBlockFactor::solve(const Eigen::VectorXd& r, Eigen::VectorXd& x, Precision precision) const {
  if (!ready_) throw std::logic_error("RowBlockFactor: solve before a successful factorise");
  const Index n = Index(nx_) * ny_;
  if (r.size() != n) throw std::logic_error("RowBlockFactor: right-hand side of the wrong size");
  double* w = w_.data();
  double* xp = w + ld_ * ny_;
  if (precision == Precision::exact)
    sweeps_double(inverse_.data(), coupling_.data(), r.data(), xp, w, xp + ld_ * ny_, nx_, ld_, ny_);
  else
    sweeps_float(inverse_float_.data(), coupling_.data(), r.data(), xp, w, xp + ld_ * ny_, nx_, ld_,
                 ny_);
  x.resize(n);
  for (Index j = 0; j < ny_; ++j)
    std::copy(xp + j * ld_, xp + j * ld_ + nx_, x.data() + j * nx_);
}

}  // namespace fluidbed::cfd
