#include "fluidbed/solver/coupling/voidage.hpp"
#include "fluidbed/solver/parallel.hpp"

#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/range_error.hpp"

#include <algorithm>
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

// 12-point Gauss-Legendre nodes and weights on [-1, 1] (Abramowitz and Stegun, Table 25.4).
constexpr std::array<double, 12> gl_x{
    -0.9815606342467192, -0.9041172563704749, -0.7699026741943047, -0.5873179542866175,
    -0.3678314989981802, -0.1252334085114689, 0.1252334085114689,  0.3678314989981802,
    0.5873179542866175,  0.7699026741943047,  0.9041172563704749,  0.9815606342467192};
constexpr std::array<double, 12> gl_w{
    0.0471753363865118, 0.1069393259953184, 0.1600783285433462, 0.2031674267230659,
    0.2334925365383548, 0.2491470458134028, 0.2491470458134028, 0.2334925365383548,
    0.2031674267230659, 0.1600783285433462, 0.1069393259953184, 0.0471753363865118};

// Volume of the sphere (radius R, centre 0) with x > a: a spherical segment.
double segment_above(double R, double a) {
  if (a <= -R) return 4.0 / 3.0 * pi * R * R * R;
  if (a >= R) return 0.0;
  const double h = R - a;
  return pi * h * h * (3.0 * R - h) / 3.0;
}

// Integral of the full disc area pi (R^2 - x^2) over [lo, hi].
double full_disc_integral(double R, double lo, double hi) {
  if (!(hi > lo)) return 0.0;
  const auto F = [R](double x) { return pi * (R * R * x - x * x * x / 3.0); };
  return F(hi) - F(lo);
}

// Area of the disc of radius rho (centre 0) above height b.
double disc_area_above(double rho, double b) {
  if (rho <= 0.0) return 0.0;
  const double t = std::clamp(b / rho, -1.0, 1.0);
  return rho * rho * (0.5 * pi - std::asin(t) - t * std::sqrt(1.0 - t * t));
}

}  // namespace

double sphere_slab_volume(double y_c, double R, double a, double b) {
  return full_disc_integral(R, std::max(a - y_c, -R), std::min(b - y_c, R));
}

double sphere_quadrant_volume(double R, double a, double b) {
  if (a >= R || b >= R) return 0.0;
  if (a <= -R) return segment_above(R, b);
  if (b <= -R) return segment_above(R, a);
  // The plane y = b cuts the slice disc at x in (-X, X); outside it the disc lies wholly above
  // b (b < 0, area pi rho^2, closed form) or wholly below (b >= 0, area 0).
  const double X = std::sqrt(R * R - b * b);
  double volume = 0.0;
  if (b < 0.0) volume += full_disc_integral(R, std::max(a, -R), -X) + full_disc_integral(R, std::max(a, X), R);
  const double lo = std::max(a, -X), hi = X;
  if (hi > lo) {
    // The slice area behaves as (X -+ x)^(3/2) at the ends; x = lo + L (3u^2 - 2u^3) makes the
    // integrand smooth there, so 12-point Gauss-Legendre converges to ~1e-8.
    const double L = hi - lo;
    for (std::size_t q = 0; q < gl_x.size(); ++q) {
      const double u = 0.5 * (gl_x[q] + 1.0);
      const double x = lo + L * u * u * (3.0 - 2.0 * u);
      const double jacobian = L * 6.0 * u * (1.0 - u);
      const double rho = std::sqrt(std::max(0.0, R * R - x * x));
      volume += 0.5 * gl_w[q] * jacobian * disc_area_above(rho, b);
    }
  }
  return volume;
}

double sphere_box_volume(double R, double x0, double x1, double y0, double y1) {
  if (!(x1 > x0) || !(y1 > y0)) return 0.0;
  // Inclusion-exclusion over the quadrant volumes Q(a, b) = |sphere and x > a and y > b|.
  return sphere_quadrant_volume(R, x0, y0) - sphere_quadrant_volume(R, x1, y0) -
         sphere_quadrant_volume(R, x0, y1) + sphere_quadrant_volume(R, x1, y1);
}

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
  // The kernel always writes its 2 x 2 hat (folded onto one cell where nx or ny is 1).
  if (method == VoidageMethod::kernel) slots_ = std::max(slots_, kernel_slots);
}

void CellWeights::update(std::span<const double> x, std::span<const double> y,
                         std::span<const double> radius) {
  const std::size_t n = x.size();
  cell_.assign(n * slots_, 0);
  weight_.assign(n * slots_, 0.0);
#pragma omp parallel for schedule(static) num_threads(parallel::threads_for(std::int64_t(n)))
  for (std::size_t i = 0; i < n; ++i) {
    if (method_ == VoidageMethod::exact)
      exact_weights(i, x[i], y[i], radius[i]);
    else
      kernel_weights(i, x[i], y[i]);
  }
}

void CellWeights::exact_weights(std::size_t i, double xi, double yi, double R) {
  const double dx = grid_.dx(), dy = grid_.dy();
  const int i_lo = static_cast<int>(std::floor((xi - R) / dx));
  const int j_lo = std::max(0, static_cast<int>(std::floor((yi - R) / dy)));
  const int j_hi = std::min(grid_.ny - 1, static_cast<int>(std::floor((yi + R) / dy)));
  int i_hi = static_cast<int>(std::floor((xi + R) / dx));
  int i_first = i_lo;
  if (!grid_.periodic_x) {
    i_first = std::max(0, i_lo);
    i_hi = std::min(grid_.nx - 1, i_hi);
  }
  const std::size_t base = i * slots_;
  std::size_t k = 0;
  double total = 0.0;
  for (int ii = i_first; ii <= i_hi && ii < i_first + span_x_; ++ii) {
    // Non-periodic: the outermost cells extend to the walls (a sphere never crosses them).
    double x0 = ii * dx - xi, x1 = (ii + 1) * dx - xi;
    if (!grid_.periodic_x && ii == 0) x0 = -R;
    if (!grid_.periodic_x && ii == grid_.nx - 1) x1 = R;
    const int cell_i = ((ii % grid_.nx) + grid_.nx) % grid_.nx;
    for (int jj = j_lo; jj <= j_hi && jj < j_lo + span_y_; ++jj) {
      double y0 = jj * dy - yi, y1 = (jj + 1) * dy - yi;
      if (jj == 0) y0 = -R;
      if (jj == grid_.ny - 1) y1 = R;
      // Inclusion-exclusion can leave -1e-20 in a barely touched cell: clip at zero.
      const double v = std::max(0.0, sphere_box_volume(R, x0, x1, y0, y1));
      cell_[base + k] = jj * grid_.nx + cell_i;
      weight_[base + k] = v;
      total += v;
      ++k;
    }
  }
  for (std::size_t s = 0; s < k; ++s) weight_[base + s] /= total;  // round-off only
}

void CellWeights::kernel_weights(std::size_t i, double xi, double yi) {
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
}

int CellWeights::voidage(std::span<const double> radius, double eps_floor, double eps_ceiling,
                         std::vector<double>& eps) const {
  const std::size_t n_cells = static_cast<std::size_t>(grid_.cells());
  std::vector<double> solid(n_cells, 0.0);
  for (std::size_t i = 0; i < radius.size(); ++i) {
    const double R = radius[i];
    spread(i, 4.0 / 3.0 * pi * R * R * R, solid);
  }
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
