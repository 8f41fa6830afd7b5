#include "fluidbed/solver/coupling/voidage.hpp"
#include "fluidbed/solver/parallel.hpp"
#include "../target_clones.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/range_error.hpp"

#include <algorithm>
#include <cstdint>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fluidbed::coupling {

using theory::pi;

std::string_view to_string(VoidageMethod m) {
  return m == VoidageMethod::exact ? "exact" : "kernel";
}

VoidageMethod parse_voidage_method(std::string_view name) {
  if (name == "exact") return VoidageMethod::exact;
  if (name == "kernel") return VoidageMethod::kernel;
  throw std::invalid_argument("fluid.voidage_method = '" + std::string(name) +
                              "' is not allowed; choose one of: exact, kernel");
}

namespace {

// Volume of a sphere of radius R.
[[gnu::always_inline]] inline double sphere_volume(double R) { return 4.0 / 3.0 * pi * R * R * R; }
// Volume of the cap of height h in [0, 2R] of a sphere of radius R.
[[gnu::always_inline]] inline double cap_volume(double R, double h) {
  return pi * h * h * (3.0 * R - h) / 3.0;
}

// Volume of the sphere (radius R, centre 0) with x > a: a spherical segment.
double segment_above(double R, double a) {
  if (a <= -R) return sphere_volume(R);
  if (a >= R) return 0.0;
  return cap_volume(R, R - a);
}

// Integral of the full disc area pi (R^2 - x^2) over [lo, hi].
double full_disc_integral(double R, double lo, double hi) {
  if (!(hi > lo)) return 0.0;
  const auto F = [R](double x) { return pi * (R * R * x - x * x * x / 3.0); };
  return F(hi) - F(lo);
}

}  // namespace

double sphere_slab_volume(double y_c, double R, double a, double b) {
  return full_disc_integral(R, std::max(a - y_c, -R), std::min(b - y_c, R));
}

namespace {

// Q(a, b) for 0 <= a, 0 <= b, a^2 + b^2 < R^2, in closed form. With c = sqrt(R^2 - a^2 - b^2),
// X^2 = R^2 - b^2 and the slice x = const cut at y = b (area rho^2 acos(b/rho) - b sqrt(rho^2 -
// b^2), rho^2 = R^2 - x^2), integrating over x in [a, X] by parts gives
//   Q = -(R^2 a - a^3/3) atan2(c, b) + (b/3)((X^2/2 - 2 R^2) J + a c/2)
//       + (2 R^3/3)(pi/2 - atan(a b / (R c))) - (b/2)(X^2 J - a c),   J = atan2(c, a).
// Checks: Q(0, 0) = pi R^3/3 (a quarter sphere); Q(a, 0) = half the segment above a.
double quadrant_first(double R, double a, double b) {
  const double R2 = R * R;
  const double c2 = R2 - a * a - b * b;
  if (!(c2 > 0.0)) return 0.0;
  const double c = std::sqrt(c2);
  const double X2 = R2 - b * b;
  const double J = std::atan2(c, a);
  const double corner = c > 0.0 ? std::atan2(a * b, R * c) : 0.5 * pi;
  return -(R2 * a - a * a * a / 3.0) * std::atan2(c, b) +
         b / 3.0 * ((0.5 * X2 - 2.0 * R2) * J + 0.5 * a * c) +
         2.0 * R2 * R / 3.0 * (0.5 * pi - corner) - 0.5 * b * (X2 * J - a * c);
}

}  // namespace

double sphere_quadrant_volume(double R, double a, double b) {
  if (a >= R || b >= R) return 0.0;
  if (a <= -R) return segment_above(R, b);
  if (b <= -R) return segment_above(R, a);
  // Reflections: {x > a, y > b} = {x > a} minus the mirror image of {x > a, y > -b}, and the
  // same in x, so only the first quadrant needs the closed form.
  if (a < 0.0) return segment_above(R, b) - sphere_quadrant_volume(R, -a, b);
  if (b < 0.0) return segment_above(R, a) - sphere_quadrant_volume(R, a, -b);
  return quadrant_first(R, a, b);
}

namespace {

// How the faces of a sphere's cells (at most 2 x 2 of them) cut it, per direction: the sphere
// lies in one column (row), or one face at distance x1 (y1) inside it cuts it in two. x0..x2,
// y0..y2: the faces relative to the centre (x2 = R for one column, y2 = R for one row). The
// exact weights' closed forms and weights_block's branch-free pass both read it (Count: int or
// a double holding one), so both take the same cases.
// The flags are ints (0 or 1) and |x1| < R is -R < x1 < R in one test: with bool members, or
// the two comparisons, GCC 12 leaves weights_block's pass unvectorised (control flow).
struct FaceCuts {
  int whole_x, cut_x, whole_y, cut_y;
  /// One face inside the sphere, or none.
  [[gnu::always_inline]] bool one_face() const {
    return ((whole_x & (whole_y | cut_y)) | (cut_x & whole_y)) != 0;
  }
  /// That face's distance from the centre (R: none).
  [[gnu::always_inline]] double face(double x1, double y1, double R) const {
    return cut_x ? x1 : cut_y ? y1 : R;
  }
};
template <class Count>
[[gnu::always_inline]] inline FaceCuts face_cuts(double R, Count n_cols, Count n_rows, double x0,
                                                 double x1, double x2, double y0, double y1,
                                                 double y2) {
  return {(n_cols == 1) & (x0 <= -R) & (x1 >= R),
          (n_cols == 2) & (x0 <= -R) & (std::abs(x1) < R) & (x2 >= R),
          (n_rows == 1) & (y0 <= -R) & (y1 >= R),
          (n_rows == 2) & (y0 <= -R) & (std::abs(y1) < R) & (y2 >= R)};
}

// sphere_quadrant_volume with its cheap cases inline (a face beyond the sphere: zero or a
// segment), the same branches in the same order, so the same bits; the weights of a sphere
// inside one cell, or cut by one face, never call the closed form.
[[gnu::always_inline]] inline double quadrant_volume_inline(double R, double a, double b) {
  if (a >= R || b >= R) return 0.0;
  if (a <= -R) return segment_above(R, b);
  if (b <= -R) return segment_above(R, a);
  return sphere_quadrant_volume(R, a, b);
}

}  // namespace

double sphere_box_volume(double R, double x0, double x1, double y0, double y1) {
  if (!(x1 > x0) || !(y1 > y0)) return 0.0;
  // Inclusion-exclusion over the quadrant volumes Q(a, b) = |sphere and x > a and y > b|.
  return sphere_quadrant_volume(R, x0, y0) - sphere_quadrant_volume(R, x1, y0) -
         sphere_quadrant_volume(R, x0, y1) + sphere_quadrant_volume(R, x1, y1);
}

/// Up to this many slots per particle the sums run over every slot (see slots_in_sums).
constexpr std::size_t max_slots_summed_whole = 4;
/// Slots the exact weights' one-face case writes (exact_weights, weights_block).
constexpr std::size_t exact_min_slots = 2;

CellWeights::CellWeights(const CellGrid& grid, VoidageMethod method, double max_radius)
    : grid_(grid), method_(method) {
  theory::require_in_range("fluid.nx", grid.nx, 1, 1e6, "cells");
  theory::require_in_range("fluid.ny", grid.ny, 1, 1e6, "cells");
  theory::require_in_range("box.width", grid.width, 0.0, 1e3, "m", theory::Bounds::open_closed);
  theory::require_in_range("box.height", grid.height, 0.0, 1e3, "m", theory::Bounds::open_closed);
  theory::require_in_range("box.depth", grid.depth, 0.0, 1e3, "m", theory::Bounds::open_closed);
  const auto reach = [](double diameter, double h, int n) {
    return std::min(n, static_cast<int>(std::ceil(diameter / h)) + 1);
  };
  span_x_ = std::max(method == VoidageMethod::kernel ? std::min(2, grid.nx) : 1,
                     reach(2 * max_radius, grid.dx(), grid.nx));
  span_y_ = std::max(method == VoidageMethod::kernel ? std::min(2, grid.ny) : 1,
                     reach(2 * max_radius, grid.dy(), grid.ny));
  slots_ = static_cast<std::size_t>(span_x_ * span_y_);
  // The kernel always writes its 2 x 2 hat (folded onto one cell where nx or ny is 1); the exact
  // weights' one-face case always writes two slots (the second weight 0 for a sphere inside one
  // cell), so a 1 x 1 grid still gets two.
  if (method == VoidageMethod::kernel) slots_ = std::max(slots_, kernel_slots);
  if (method == VoidageMethod::exact) slots_ = std::max(slots_, exact_min_slots);
  all_slots_in_sums_ = slots_ <= max_slots_summed_whole;
}

void CellWeights::update(std::span<const double> x, std::span<const double> y,
                         std::span<const double> radius) {
  const std::size_t n = x.size();
  // Every slot is written below (the unused ones weight 0, on the particle's first cell for the
  // exact weights, cell 0 for the kernel's): no clearing pass.
  cell_.resize(n * slots_);
  weight_.resize(n * slots_);
  used_.resize(n);
  // Ranges of whole blocks, one per thread; the later passes over particles (spread_all, the
  // exchange's) keep them, so each thread reads back the weights it wrote.
  const std::size_t n_blocks = (n + block - 1) / block;
  const auto threads = static_cast<std::size_t>(
      std::max<std::int64_t>(1, std::min<std::int64_t>(parallel::threads_for(std::int64_t(n)),
                                                       std::int64_t(n_blocks))));
  range_begin_.resize(threads + 1);
  for (std::size_t r = 0; r <= threads; ++r)
    range_begin_[r] = std::min(n, n_blocks * r / threads * block);
  const auto cells = static_cast<std::size_t>(grid_.cells());
  owner_.assign(cells, 0);
  deferred_.resize(threads);
  touched_.resize(threads * cells);
  // Blocks of particles, each in an instruction-set clone (the weights of a particle depend on
  // it alone, so neither the blocks nor the threads change a bit); then each cell's owner.
  for_ranges(
      [&](int r, std::size_t i0, std::size_t i1) {
        for (std::size_t b = i0; b < i1; b += block) weights_block(b, std::min(i1, b + block), x, y, radius);
        if (threads > 1) mark_touched(i0, i1, touched_.data() + std::size_t(r) * cells);
      },
      [&] {
        if (threads == 1) return;
        for (std::size_t c = 0; c < cells; ++c) {
          std::size_t r = 0;
          while (r + 1 < threads && !touched_[r * cells + c]) ++r;
          owner_[c] = static_cast<int>(r);
        }
      });
  for (auto& d : deferred_) d.clear();
  if (threads == 1) return;
  for_ranges([&](int r, std::size_t i0, std::size_t i1) {
    auto& d = deferred_[static_cast<std::size_t>(r)];
    for (std::size_t i = i0; i < i1; ++i)
      for (std::size_t k = 0, base = i * slots_; k < used_[i]; ++k)
        if (owner_[static_cast<std::size_t>(cell_[base + k])] != r) d.push_back(base + k);
  });
}

void CellWeights::mark_touched(std::size_t i0, std::size_t i1, std::uint8_t* touched) const {
  std::fill(touched, touched + grid_.cells(), std::uint8_t{0});
  for (std::size_t i = i0; i < i1; ++i)
    for (std::size_t k = 0, base = i * slots_; k < used_[i]; ++k) touched[cell_[base + k]] = 1;
}

void CellWeights::for_ranges(const std::function<void(int, std::size_t, std::size_t)>& body,
                             const std::function<void()>& after) const {
  const int n_ranges = ranges();
  if (n_ranges == 1) {
    body(0, range_begin_[0], range_begin_[1]);
    if (after) after();
    return;
  }
#pragma omp parallel num_threads(n_ranges)
  {
    int t = 0, nt = 1;
#ifdef _OPENMP
    t = omp_get_thread_num();
    nt = omp_get_num_threads();
#endif
    for (int r = t; r < n_ranges; r += nt)
      body(r, range_begin_[static_cast<std::size_t>(r)], range_begin_[static_cast<std::size_t>(r) + 1]);
    if (after) {
#pragma omp barrier
#pragma omp single
      after();
    }
  }
}

FLUIDBED_CLONES void CellWeights::weights_block(std::size_t i0, std::size_t i1,
                                                std::span<const double> x,
                                                std::span<const double> y,
                                                std::span<const double> radius) {
  if (method_ == VoidageMethod::kernel) {  // the method once per block, not per particle
    for (std::size_t i = i0; i < i1; ++i) kernel_weights(i, x[i], y[i]);
    return;
  }
  // The exact weights in passes over the block, so that the divisions of many particles overlap
  // (one particle's are a chain of dependent divisions) and the commonest case (a sphere inside
  // one cell or cut by one face only: about 90 % of the paper's water bed) takes no branch:
  // (1) the floors of the sphere's extent in cells, vectorised; (2a) that case's test, cells and
  // the distance of its one cutting face (R: none), vectorised, in a box with walls; (2b) its
  // slots, and every other particle through exact_weights, which leaves the same for that case
  // (a periodic box); (3) that case's weights, vectorised. The operations and their order are
  // those of one particle at a time (same bits, tested).
  const double dx = grid_.dx(), dy = grid_.dy();
  const std::size_t m = i1 - i0;
  std::array<double, weights_block_size> lo_x, hi_x, lo_y, hi_y, face, w0, w1;
  std::array<bool, weights_block_size> one_face;
  for (std::size_t k = 0; k < m; ++k) {
    const double xi = x[i0 + k], yi = y[i0 + k], R = radius[i0 + k];
    lo_x[k] = std::floor((xi - R) / dx);
    hi_x[k] = std::floor((xi + R) / dx);
    lo_y[k] = std::floor((yi - R) / dy);
    hi_y[k] = std::floor((yi + R) / dy);
  }
  // (2a) The commonest cases without a branch, vectorised: a sphere inside one cell, or cut by
  // one face only, in a grid with walls (exact_weights' first branch, the same values: same
  // bits). Cell indices are exact small integers in doubles here.
  std::array<double, weights_block_size> cell0, cell1;
  std::array<std::uint8_t, weights_block_size> fast;
  if (grid_.periodic_x) {
    fast.fill(0);
  } else {
    const double last_col = grid_.nx - 1, last_row = grid_.ny - 1, nx = grid_.nx;
    const double max_cols = span_x_, max_rows = span_y_;
    const double reach_x = 2.0 * grid_.width, reach_y = 2.0 * grid_.height;
    for (std::size_t k = 0; k < m; ++k) {
      const double xi = x[i0 + k], yi = y[i0 + k], R = radius[i0 + k];
      const double col = std::max(0.0, lo_x[k]), row = std::max(0.0, lo_y[k]);
      const double n_cols = std::min(std::min(last_col, hi_x[k]) - col + 1, max_cols);
      const double n_rows = std::min(std::min(last_row, hi_y[k]) - row + 1, max_rows);
      // exact_weights' x_face(0..2), y_face(0..2): a wall cell's outer face at the sphere's edge
      const double x_0 = col * dx - xi, x_1 = (col + 1) * dx - xi, x_2 = (col + 2) * dx - xi;
      const double y_0 = row * dy - yi, y_1 = (row + 1) * dy - yi, y_2 = (row + 2) * dy - yi;
      const double x0 = col == 0 ? -R : x_0;
      const double x1 = (n_cols == 1) & (col == last_col) ? R : x_1;
      const double x2 = (n_cols == 2) & (col + 1 != last_col) ? x_2 : R;
      const double y0 = row == 0 ? -R : y_0;
      const double y1 = (n_rows == 1) & (row == last_row) ? R : y_1;
      const double y2 = (n_rows == 2) & (row + 1 != last_row) ? y_2 : R;
      const FaceCuts cuts = face_cuts(R, n_cols, n_rows, x0, x1, x2, y0, y1, y2);
      // A sphere within twice the box's size of its origin: a non-finite position or radius
      // (or one whose floors overflow an int in exact_weights) goes there.
      const bool near = (std::abs(xi) + R < reach_x) & (std::abs(yi) + R < reach_y);
      const bool one = cuts.one_face() & near;
      const double first = row * nx + col;
      fast[k] = one;
      face[k] = cuts.face(x1, y1, R);
      cell0[k] = one ? first : 0.0;
      const double beyond = cuts.cut_x ? first + 1 : cuts.cut_y ? first + nx : first;
      cell1[k] = one ? beyond : 0.0;
    }
  }
  // (2b) Their slots (the rest zero on the first cell, as exact_weights writes them); every
  // other particle through exact_weights.
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t i = i0 + k, base = i * slots_;
    if (fast[k]) {
      const int c0 = static_cast<int>(cell0[k]);
      for (std::size_t s = 0; s < slots_; ++s) {
        cell_[base + s] = c0;
        weight_[base + s] = 0.0;
      }
      cell_[base + 1] = static_cast<int>(cell1[k]);
      used_[i] = 2;
      one_face[k] = true;
    } else {
      face[k] = radius[i];
      one_face[k] = exact_weights(i, x[i], y[i], radius[i], {lo_x[k], hi_x[k], lo_y[k], hi_y[k], dx, dy},
                                  face[k]);
    }
  }
  for (std::size_t k = 0; k < m; ++k) {
    // One face at distance a inside the sphere: V - S below it and S beyond, S = Q(a, -R) the
    // segment (segment_above, whose branches a in (-R, R] does not need); a sphere inside one
    // cell is the case a = R, S = 0, whose weights V (1/V) and 0 are the one-cell values.
    const double R = radius[i0 + k];
    const double V = sphere_volume(R);  // Q(a <= -R, b <= -R): the whole sphere
    const double S = cap_volume(R, R - face[k]);
    const double v0 = std::max(0.0, V - S), v1 = std::max(0.0, S);
    const double inv_total = 1.0 / ((0.0 + v0) + v1);
    w0[k] = v0 * inv_total;
    w1[k] = v1 * inv_total;
  }
  for (std::size_t k = 0; k < m; ++k)
    if (one_face[k]) {
      const std::size_t base = (i0 + k) * slots_;
      weight_[base] = w0[k];
      weight_[base + 1] = w1[k];
    }
}

[[gnu::always_inline]] inline bool CellWeights::exact_weights(std::size_t i, double xi, double yi,
                                                             double R, const Extent& e,
                                                             double& face) {
  const double dx = e.dx, dy = e.dy;  // the grid's, computed once per block
  const int i_lo = static_cast<int>(e.lo_x);
  const int j_lo = std::max(0, static_cast<int>(e.lo_y));
  const int j_hi = std::min(grid_.ny - 1, static_cast<int>(e.hi_y));
  int i_hi = static_cast<int>(e.hi_x);
  // The sphere's x extent ends at its own edge at a wall, and also in a periodic box of one
  // column: that column is the whole periodic width, so a sphere crossing x = 0 lies whole in it
  // (the part beyond the face is its periodic image's, in the same column), whatever its x (a
  // centre is wrapped into [0, W] only when the neighbour list is rebuilt, up to half the skin
  // later). The slots cap the columns at nx, so the wrapping below cannot give it two.
  const bool one_periodic_column = grid_.periodic_x && grid_.nx == 1;
  const bool x_ends_at_sphere = !grid_.periodic_x || one_periodic_column;
  int i_first = i_lo;
  if (one_periodic_column) {
    i_first = 0;
    i_hi = 0;
  } else if (!grid_.periodic_x) {
    i_first = std::max(0, i_lo);
    i_hi = std::min(grid_.nx - 1, i_hi);
  }
  const int n_cols = std::min(i_hi - i_first + 1, span_x_);
  const int n_rows = std::min(j_hi - j_lo + 1, span_y_);
  const std::size_t base = i * slots_;
  // Every slot first holds weight 0 on the particle's first cell (clamped into the grid): the
  // used ones are overwritten below. A sum over all slots then adds 0 to one of the particle's
  // own cells, not to one cell shared by every particle (slots_in_sums).
  const int own_column = grid_.periodic_x ? ((i_first % grid_.nx) + grid_.nx) % grid_.nx
                                          : std::clamp(i_first, 0, grid_.nx - 1);
  const int own_cell = std::clamp(j_lo, 0, grid_.ny - 1) * grid_.nx + own_column;
  for (std::size_t k = 0; k < slots_; ++k) {
    cell_[base + k] = own_cell;
    weight_[base + k] = 0.0;
  }
  used_[i] = 0;
  if (n_cols <= 0 || n_rows <= 0) return false;
  // Face c (r) of the particle's cells relative to its centre. Non-periodic (or one periodic
  // column): the outermost cells extend to the walls (a sphere never crosses them), so their
  // outer faces are at -R and R.
  const auto x_face = [&](int c) {
    const int ii = i_first + c;
    if (x_ends_at_sphere && c == 0 && ii == 0) return -R;
    if (x_ends_at_sphere && c == n_cols && ii - 1 == grid_.nx - 1) return R;
    return ii * dx - xi;
  };
  const auto y_face = [&](int r) {
    const int jj = j_lo + r;
    if (r == 0 && jj == 0) return -R;
    if (r == n_rows && jj - 1 == grid_.ny - 1) return R;
    return jj * dy - yi;
  };
  const auto cell_x = [&](int c) {  // the cell index of column c
    const int ii = i_first + c;
    // Periodic images: one box width off at most unless the sphere is wider than the box.
    int cell_i = ii < 0 ? ii + grid_.nx : ii >= grid_.nx ? ii - grid_.nx : ii;
    if (cell_i < 0 || cell_i >= grid_.nx) cell_i = ((ii % grid_.nx) + grid_.nx) % grid_.nx;
    return cell_i;
  };
  // The common cases in closed form, with the values the general path computes (the same
  // branches of quadrant_volume_inline taken, the same operations in the same order, so the same
  // bits): a sphere inside one cell (weight V/V), cut by one face only, x or y (V - S and S, S
  // the segment beyond the face), or by one x and one y face (the four cells around the corner,
  // from the segments and one quadrant volume). Every other case takes the general path. The
  // first three share one branch-free path (which case a particle is varies from particle to
  // particle: a branch on it is mispredicted).
  if (n_cols <= 2 && n_rows <= 2) {
    const double x0 = x_face(0), x1 = x_face(1), y0 = y_face(0), y1 = y_face(1);
    const double x2 = n_cols == 2 ? x_face(2) : R, y2 = n_rows == 2 ? y_face(2) : R;
    const double V = segment_above(R, -R);  // Q(a <= -R, b <= -R): the whole sphere
    const FaceCuts cuts = face_cuts(R, n_cols, n_rows, x0, x1, x2, y0, y1, y2);
    const int col0 = cell_x(0), col1 = n_cols == 2 ? cell_x(1) : col0;
    const int row0 = j_lo * grid_.nx, row1 = n_rows == 2 ? row0 + grid_.nx : row0;
    if (cuts.one_face()) {
      // One face inside the sphere, or none: the cells (the general path's c-major order: the
      // first cell, then the one beyond the face) and the face's distance; weights_block
      // computes the weights.
      face = cuts.face(x1, y1, R);
      cell_[base] = row0 + col0;
      cell_[base + 1] = cuts.cut_x ? row0 + col1 : row1 + col0;
      used_[i] = 2;
      return true;
    }
    if (cuts.cut_x & cuts.cut_y) {
      // Faces x1, y1 inside the sphere: the quadrant volumes at the 3 x 3 face corners are V,
      // S_x = Q(x1, -R), S_y = Q(-R, y1), Q = Q(x1, y1) and zeros, so the general path's
      // inclusion-exclusion q(c, r) - q(c+1, r) - q(c, r+1) + q(c+1, r+1) reads as below.
      const double S_x = segment_above(R, x1), S_y = segment_above(R, y1);
      const double Q = sphere_quadrant_volume(R, x1, y1);
      const double v00 = std::max(0.0, ((V - S_x) - S_y) + Q);
      const double v01 = std::max(0.0, ((S_y - Q) - 0.0) + 0.0);
      const double v10 = std::max(0.0, ((S_x - 0.0) - Q) + 0.0);
      const double v11 = std::max(0.0, ((Q - 0.0) - 0.0) + 0.0);
      const double inv_total = 1.0 / ((((0.0 + v00) + v01) + v10) + v11);
      cell_[base] = row0 + col0;
      cell_[base + 1] = row1 + col0;
      cell_[base + 2] = row0 + col1;
      cell_[base + 3] = row1 + col1;
      weight_[base] = v00 * inv_total;
      weight_[base + 1] = v01 * inv_total;
      weight_[base + 2] = v10 * inv_total;
      weight_[base + 3] = v11 * inv_total;
      used_[i] = 4;
      return false;
    }
  }
  // Cell faces relative to the centre. Neighbouring cells share a face, so each quadrant volume
  // Q(x_a, y_b) at a face corner is computed once and reused by the up to four cells around it
  // (the same arguments and the same inclusion-exclusion order as sphere_box_volume: same bits).
  constexpr int max_stack_faces = 8;
  std::array<double, max_stack_faces> xs_stack, ys_stack;  // written before read: no zeroing
  std::array<double, max_stack_faces * max_stack_faces> q_stack;
  std::vector<double> xs_heap, ys_heap, q_heap;
  const bool on_stack = n_cols < max_stack_faces && n_rows < max_stack_faces;
  if (!on_stack) {
    xs_heap.resize(std::size_t(n_cols) + 1);
    ys_heap.resize(std::size_t(n_rows) + 1);
    q_heap.resize((std::size_t(n_cols) + 1) * (std::size_t(n_rows) + 1));
  }
  double* xs = on_stack ? xs_stack.data() : xs_heap.data();
  double* ys = on_stack ? ys_stack.data() : ys_heap.data();
  double* q = on_stack ? q_stack.data() : q_heap.data();
  for (int c = 0; c <= n_cols; ++c) xs[c] = x_face(c);
  for (int r = 0; r <= n_rows; ++r) ys[r] = y_face(r);
  const int q_stride = n_rows + 1;
  for (int c = 0; c <= n_cols; ++c)
    for (int r = 0; r <= n_rows; ++r) q[c * q_stride + r] = quadrant_volume_inline(R, xs[c], ys[r]);

  std::size_t k = 0;
  double total = 0.0;
  for (int c = 0; c < n_cols; ++c) {
    const int cell_i = cell_x(c);
    for (int r = 0; r < n_rows; ++r) {
      const int jj = j_lo + r;
      double v = 0.0;
      if (xs[c + 1] > xs[c] && ys[r + 1] > ys[r])
        v = q[c * q_stride + r] - q[(c + 1) * q_stride + r] - q[c * q_stride + r + 1] +
            q[(c + 1) * q_stride + r + 1];
      // Inclusion-exclusion can leave -1e-20 in a barely touched cell: clip at zero.
      v = std::max(0.0, v);
      cell_[base + k] = jj * grid_.nx + cell_i;
      weight_[base + k] = v;
      total += v;
      ++k;
    }
  }
  const double inv_total = 1.0 / total;  // normalised: the weights sum to 1 to round-off
  for (std::size_t s = 0; s < k; ++s) weight_[base + s] *= inv_total;
  used_[i] = static_cast<std::uint32_t>(k);
  return false;
}

[[gnu::always_inline]] inline void CellWeights::kernel_weights(std::size_t i, double xi,
                                                              double yi) {
  static_assert(kernel_slots == 4, "the hat below writes 2 x 2 weights");
  // Linear hat around cell centres: fractional centre index s = x/h - 1/2.
  const auto hat = [](double pos, double h, int n, bool periodic, std::array<int, 2>& idx,
                      std::array<double, 2>& w) {
    const double s = pos / h - 0.5;
    const int i0 = static_cast<int>(std::floor(s));
    const double f = s - i0;
    idx = {i0, i0 + 1};
    w = {1.0 - f, f};
    for (int& c : idx) c = periodic ? ((c % n) + n) % n : std::clamp(c, 0, n - 1);  // fold at walls
  };
  std::array<int, 2> ix{}, iy{};
  std::array<double, 2> wx{}, wy{};
  hat(xi, grid_.dx(), grid_.nx, grid_.periodic_x, ix, wx);
  hat(yi, grid_.dy(), grid_.ny, false, iy, wy);
  const std::size_t base = i * slots_;
  std::size_t k = 0;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      cell_[base + k] = iy[static_cast<std::size_t>(b)] * grid_.nx + ix[static_cast<std::size_t>(a)];
      weight_[base + k] = wx[static_cast<std::size_t>(a)] * wy[static_cast<std::size_t>(b)];
      ++k;
    }
  for (; k < slots_; ++k) {  // slots beyond the hat's four (large spheres, fine cells)
    cell_[base + k] = 0;
    weight_[base + k] = 0.0;
  }
  used_[i] = kernel_slots;
}

int CellWeights::voidage(std::span<const double> radius, double eps_floor, double eps_ceiling,
                         std::vector<double>& eps) const {
  const std::size_t n_cells = static_cast<std::size_t>(grid_.cells());
  if (radius.size() != used_.size())
    throw std::logic_error("CellWeights::voidage: " + std::to_string(radius.size()) +
                           " radii for weights of " + std::to_string(used_.size()) + " particles");
  std::vector<double> solid(n_cells, 0.0);
  spread_all<1>(
      [&](std::size_t i) {
        const double R = radius[i];
        return std::array<double, 1>{4.0 / 3.0 * pi * R * R * R};
      },
      {std::span<double>(solid)});
  eps.resize(n_cells);
  const double omega = grid_.cell_volume();
  int limited = 0;
  for (std::size_t c = 0; c < n_cells; ++c) {
    const double e = 1.0 - solid[c] / omega;
    eps[c] = std::clamp(e, eps_floor, eps_ceiling);
    limited += eps[c] != e;
  }
  return limited;
}

}  // namespace fluidbed::coupling
