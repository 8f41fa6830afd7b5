// Particle-to-cell weights and voidage: exact sphere-cell volumes and the linear-hat kernel.
#include "fluidbed/solver/coupling/voidage.hpp"
#include "fluidbed/solver/parallel.hpp"
#include "fluidbed/theory/constants.hpp"

#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

using namespace fluidbed::coupling;
using fluidbed::theory::pi;

namespace {
// Midpoint-rule integral of the sphere's thickness 2 sqrt(R^2 - x^2 - y^2) over a box: an
// independent reference. Its error is ~3e-5 relative with n = 2000: the thickness has a square-root
// edge that the rule resolves only to first order.
double brute_force(double R, double x0, double x1, double y0, double y1, int n = 2000) {
  double v = 0;
  const double hx = (x1 - x0) / n, hy = (y1 - y0) / n;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double x = x0 + (a + 0.5) * hx, y = y0 + (b + 0.5) * hy;
      const double r2 = R * R - x * x - y * y;
      if (r2 > 0) v += 2 * std::sqrt(r2) * hx * hy;
    }
  return v;
}

// Q(a, b) by Gauss-Legendre quadrature of the slice area over x, on 64 panels per piece with the
// end substitution x = lo + L (3u^2 - 2u^3) that smooths the (X -+ x)^(3/2) ends: an independent
// reference to ~1e-13 relative, as slow as it is accurate.
double quadrant_by_quadrature(double R, double a, double b) {
  constexpr std::array<double, 5> gx{-0.9061798459386640, -0.5384693101056831, 0.0,
                                     0.5384693101056831, 0.9061798459386640};
  constexpr std::array<double, 5> gw{0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                     0.4786286704993665, 0.2369268850561891};
  const auto slice_above = [](double rho, double y) {  // disc of radius rho, area above y
    if (rho <= 0) return 0.0;
    const double t = std::clamp(y / rho, -1.0, 1.0);
    return rho * rho * (std::acos(t) - t * std::sqrt(1.0 - t * t));
  };
  // The slice area has (x -+ X)^(3/2) kinks at x = -X, X (X^2 = R^2 - b^2) besides the ends:
  // integrate piece by piece between them.
  std::vector<double> cuts{std::max(a, -R)};
  if (std::abs(b) < R) {
    const double X = std::sqrt(R * R - b * b);
    for (double k : {-X, X})
      if (k > cuts.front() && k < R) cuts.push_back(k);
  }
  cuts.push_back(R);
  constexpr int panels = 64;
  double v = 0;
  for (std::size_t piece = 0; piece + 1 < cuts.size(); ++piece) {
    const double lo = cuts[piece], L = cuts[piece + 1] - lo;
    if (!(L > 0)) continue;
    for (int k = 0; k < panels; ++k)
      for (std::size_t q = 0; q < gx.size(); ++q) {
        const double u = (k + 0.5 * (gx[q] + 1.0)) / panels;
        const double x = lo + L * u * u * (3.0 - 2.0 * u);
        const double jac = L * 6.0 * u * (1.0 - u) * 0.5 * gw[q] / panels;
        v += jac * slice_above(std::sqrt(std::max(0.0, R * R - x * x)), b);
      }
  }
  return v;
}
}  // namespace

TEST_CASE("sphere quadrant volume: the closed form against a fine quadrature", "[voidage]") {
  // Corners all over the sphere's square, every sign combination, and its edges. Tolerance
  // 1e-10 of the sphere's volume: the quadrature's own error is ~1e-13; the closed form is exact
  // to round-off (the 12-point rule it replaced was good to ~1e-8).
  const double R = 1.0, V = 4.0 / 3.0 * pi;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.05, 1.05);
  int cut = 0;
  for (int k = 0; k < 400; ++k) {
    const double a = u(rng), b = u(rng);
    INFO("a = " << a << ", b = " << b);
    const double ref = quadrant_by_quadrature(R, a, b);
    CHECK(std::abs(sphere_quadrant_volume(R, a, b) - ref) < 1e-10 * V);
    cut += ref > 0 && ref < V;
  }
  CHECK(cut > 300);  // most corners cut the sphere: the test exercises the formula
  for (auto [a, b] : {std::pair{0.0, 0.0}, std::pair{0.6, 0.0}, std::pair{0.0, -0.6},
                      std::pair{0.6, 0.8}, std::pair{-0.6, -0.8}, std::pair{0.999999, 0.0}})
    CHECK(std::abs(sphere_quadrant_volume(R, a, b) - quadrant_by_quadrature(R, a, b)) < 1e-10 * V);
}

TEST_CASE("sphere-box volume: symmetric cuts are exact", "[voidage]") {
  const double R = 1e-4, V = 4.0 / 3.0 * pi * R * R * R;
  // Whole sphere, half, quarter: exact by symmetry (tolerance: round-off, 1e-12).
  CHECK(sphere_box_volume(R, -1, 1, -1, 1) == Approx(V).epsilon(1e-12));
  CHECK(sphere_box_volume(R, 0, 1, -1, 1) == Approx(V / 2).epsilon(1e-12));
  CHECK(sphere_box_volume(R, 0, 1, 0, 1) == Approx(V / 4).epsilon(1e-12));
  // A slab |y| < h: spherical segment pi h (R^2 - h^2/3) * 2 (closed form).
  const double h = 0.3 * R;
  CHECK(sphere_box_volume(R, -1, 1, -h, h) == Approx(2 * pi * h * (R * R - h * h / 3)).epsilon(1e-12));
}

TEST_CASE("sphere-box volume: off-centre corner cut against brute force", "[voidage]") {
  const double R = 1.0;
  // Tolerance 1e-4: the midpoint reference's own error (~3e-5) dominates.
  for (auto [x0, y0] : {std::pair{0.3, -0.2}, std::pair{-0.7, 0.55}, std::pair{0.1, 0.1}}) {
    INFO("corner " << x0 << ", " << y0);
    CHECK(sphere_box_volume(R, x0, 2, y0, 2) == Approx(brute_force(R, x0, 1, y0, 1)).epsilon(1e-4));
  }
  // Four cells that partition the sphere sum to its volume (inclusion-exclusion: round-off).
  const double xs = 0.37, ys = -0.21;
  const double sum = sphere_box_volume(R, -2, xs, -2, ys) + sphere_box_volume(R, xs, 2, -2, ys) +
                     sphere_box_volume(R, -2, xs, ys, 2) + sphere_box_volume(R, xs, 2, ys, 2);
  CHECK(sum == Approx(4.0 / 3.0 * pi).epsilon(1e-12));
  // Q(a, b) = Q(b, a) by symmetry, computed along different branches (round-off: 1e-13).
  CHECK(sphere_quadrant_volume(R, 0.3, -0.45) == Approx(sphere_quadrant_volume(R, -0.45, 0.3)).epsilon(1e-13));
  CHECK(sphere_quadrant_volume(R, 0.2, 0.6) == Approx(sphere_quadrant_volume(R, 0.6, 0.2)).epsilon(1e-13));
}

TEST_CASE("exact weights: solid volume conserved and continuous in position", "[voidage]") {
  const CellGrid grid{36, 100, 0.018, 0.08, 2e-4, false};
  const double R = 1e-4;
  CellWeights w(grid, VoidageMethod::exact, R);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(R, grid.width - R), uy(R, grid.height - R);
  const int n = 2000;
  std::vector<double> x(n), y(n), r(n, R);
  for (int i = 0; i < n; ++i) x[i] = ux(rng), y[i] = uy(rng);
  w.update(x, y, r);
  std::vector<double> eps;
  CHECK(w.voidage(r, -1e9, 1.0, eps) == 0);  // no limiting: random spheres may overlap
  double solid = 0;
  for (double e : eps) solid += (1 - e) * grid.cell_volume();
  // Total solid volume is n V_p to round-off (weights normalised per particle).
  CHECK(solid == Approx(n * 4.0 / 3.0 * pi * R * R * R).epsilon(1e-12));
  // Moving a particle across a face by 2e-9 m changes no weight by more than 1e-4: no jumps.
  std::vector<double> x1{grid.dx() - 1e-9}, x2{grid.dx() + 1e-9}, y1{0.5 * grid.dy()}, r1{R};
  CellWeights a(grid, VoidageMethod::exact, R), b(grid, VoidageMethod::exact, R);
  a.update(x1, y1, r1);
  b.update(x2, y1, r1);
  std::vector<double> ind(static_cast<std::size_t>(grid.cells()), 0.0);
  ind[0] = 1.0;  // indicator of cell (0, 0)
  CHECK(a.at_particle(0, ind) == Approx(b.at_particle(0, ind)).margin(1e-4));
  CHECK(a.at_particle(0, ind) == Approx(0.5).margin(1e-4));  // centred on the face: half each
}

namespace {

// Particles whose weights differ from the reference in any bit, and those cut by a face. The
// reference: each touched cell's sphere_box_volume, clipped at 0, normalised by their sum in
// column-major order, as the general path does. The cells are those inside the grid, and a wall
// cell's outer face is at the sphere's edge (-R or R), so a sphere that overlaps a wall (as
// soft spheres do) is whole in the wall's cells. A periodic x has no wall in x (the particles
// given must then not cross x = 0 or x = W).
struct WeightMismatches {
  int mismatches = 0, cut = 0;
};
WeightMismatches exact_weight_mismatches(const CellGrid& grid, double R, const std::vector<double>& x,
                                         const std::vector<double>& y) {
  const double dx = grid.dx(), dy = grid.dy();
  const std::size_t n = x.size();
  CellWeights w(grid, VoidageMethod::exact, R);
  const std::vector<double> r(n, R);
  w.update(x, y, r);
  std::vector<double> ind(static_cast<std::size_t>(grid.cells()), 0.0);
  WeightMismatches out;
  const bool x_walls = !grid.periodic_x;
  for (std::size_t i = 0; i < n; ++i) {
    int i0 = static_cast<int>(std::floor((x[i] - R) / dx)), i1 = static_cast<int>(std::floor((x[i] + R) / dx));
    const int j0 = std::max(0, static_cast<int>(std::floor((y[i] - R) / dy)));
    const int j1 = std::min(grid.ny - 1, static_cast<int>(std::floor((y[i] + R) / dy)));
    if (x_walls) i0 = std::max(0, i0), i1 = std::min(grid.nx - 1, i1);
    const auto x_lo = [&](int ii) { return x_walls && ii == 0 ? -R : ii * dx - x[i]; };
    const auto x_hi = [&](int ii) { return x_walls && ii == grid.nx - 1 ? R : (ii + 1) * dx - x[i]; };
    const auto y_lo = [&](int jj) { return jj == 0 ? -R : jj * dy - y[i]; };
    const auto y_hi = [&](int jj) { return jj == grid.ny - 1 ? R : (jj + 1) * dy - y[i]; };
    std::vector<double> v;
    double total = 0.0;
    for (int ii = i0; ii <= i1; ++ii)
      for (int jj = j0; jj <= j1; ++jj) {
        const double vc = std::max(0.0, sphere_box_volume(R, x_lo(ii), x_hi(ii), y_lo(jj), y_hi(jj)));
        v.push_back(vc);
        total += vc;
      }
    out.cut += v.size() > 1;
    std::size_t k = 0;
    for (int ii = i0; ii <= i1; ++ii)
      for (int jj = j0; jj <= j1; ++jj, ++k) {
        const std::size_t c = static_cast<std::size_t>(jj * grid.nx + ii);
        ind[c] = 1.0;
        out.mismatches += w.at_particle(i, ind) != v[k] * (1.0 / total);
        ind[c] = 0.0;
      }
  }
  return out;
}

}  // namespace

TEST_CASE("exact weights: the closed-form cases equal the inclusion-exclusion to the bit", "[voidage]") {
  // CellWeights takes a sphere inside one cell, or cut by one face, in closed form (a branch-free
  // pass over a block where the box has walls); the general path (and sphere_box_volume) by
  // inclusion-exclusion over quadrant volumes. Interior particles of the paper's water grid, so
  // every case occurs: inside one cell, cut by an x face, by a y face, by both.
  const CellGrid grid{36, 100, 0.018, 0.08, 2e-4, false};
  const double R = 1e-4, dx = grid.dx(), dy = grid.dy();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(2 * dx, grid.width - 2 * dx), uy(2 * dy, grid.height - 2 * dy);
  const int n = 20000;
  std::vector<double> x(n), y(n);
  for (int i = 0; i < n; ++i) x[i] = ux(rng), y[i] = uy(rng);
  // Exactly on faces and at face distance R too (the closed forms' boundaries).
  x[0] = 5 * dx + R, y[0] = 7.5 * dy;
  x[1] = 5 * dx - R, y[1] = 7 * dy + R;
  x[2] = 5.5 * dx, y[2] = 7 * dy;
  const auto m = exact_weight_mismatches(grid, R, x, y);
  CHECK(m.cut > n / 2);  // the face cases are exercised (about 55 % of random positions)
  CHECK(m.mismatches == 0);
  // A periodic x takes exact_weights' own closed forms (the branch-free pass is for walls).
  CellGrid periodic = grid;
  periodic.periodic_x = true;
  const auto mp = exact_weight_mismatches(periodic, R, x, y);
  CHECK(mp.cut > n / 2);
  CHECK(mp.mismatches == 0);
}

TEST_CASE("exact weights at the walls: the closed-form cases equal the inclusion-exclusion to the bit",
          "[voidage]") {
  // Spheres in the wall cells (left, right, bottom, top, the corners), overlapping a wall by up
  // to R/2 (soft spheres against a wall), touching it, or clear of it: there the outer face of a
  // cell is the sphere's own edge (the branch-free pass's wall rule) and the cells are clamped
  // into the grid. And a grid of 2 x 2 cells, where a cell is at two walls at once.
  const double R = 1e-4;
  for (const CellGrid grid : {CellGrid{36, 100, 0.018, 0.08, 2e-4, false}, CellGrid{2, 2, 1e-3, 1.6e-3, 2e-4, false}}) {
    const double dx = grid.dx(), dy = grid.dy();
    std::mt19937_64 rng(12);
    std::uniform_real_distribution<double> near_x(0.5 * R, 1.5 * dx), near_y(0.5 * R, 1.5 * dy);
    std::uniform_real_distribution<double> ux(R, grid.width - R), uy(R, grid.height - R), pick(0, 1);
    const int n = 8000;
    std::vector<double> x(n), y(n);
    for (int i = 0; i < n; ++i) {
      x[i] = ux(rng), y[i] = uy(rng);
      const double side = pick(rng);  // which wall(s) the sphere is near
      if (side < 0.25 || side >= 0.75) x[i] = side < 0.25 ? near_x(rng) : grid.width - near_x(rng);
      if (side >= 0.5) y[i] = side < 0.75 ? near_y(rng) : grid.height - near_y(rng);
    }
    // Touching a wall exactly, and a corner; overlapping the bottom wall in its first cell.
    x[0] = R, y[0] = 0.5 * dy;
    x[1] = grid.width - R, y[1] = R;
    x[2] = R, y[2] = grid.height - R;
    x[3] = 0.5 * dx, y[3] = 0.9 * R;
    const auto m = exact_weight_mismatches(grid, R, x, y);
    CHECK(m.cut > n / 4);
    CHECK(m.mismatches == 0);
  }
}

TEST_CASE("exact weights in a 1D column: spherical segments", "[voidage]") {
  const CellGrid grid{1, 10, 0.002, 0.01, 2e-4, true};
  const double R = 1e-4, dy = grid.dy();
  CellWeights w(grid, VoidageMethod::exact, R);
  const double yc = 3 * dy + 0.4 * R;  // cut by the face y = 3 dy, 0.4 R below the centre
  std::vector<double> x{0.001}, y{yc}, r{R};
  w.update(x, y, r);
  std::vector<double> ind(10, 0.0);
  ind[2] = 1.0;
  // Cap below the plane at distance a = 0.4 R from the centre: pi h^2 (3R - h)/3, h = R - a.
  const double h = R - 0.4 * R;
  CHECK(w.at_particle(0, ind) == Approx(pi * h * h * (3 * R - h) / 3 / (4.0 / 3.0 * pi * R * R * R)).epsilon(1e-9));
}

TEST_CASE("exact weights in a periodic 1D column: a sphere across the periodic face is whole",
          "[voidage]") {
  // One periodic column is the whole periodic width, so a sphere that crosses x = 0 (or x = W)
  // lies whole in it: its row weights are its slab volumes (sphere_slab_volume, closed form) over
  // its volume, whatever its x. Before the fix the weights were cut to the sphere's cap beyond the
  // face (0.158 instead of 0.216 at x = R/2), and a cap that rounds to nothing gave 0/0 (NaN:
  // the column test's particles.seed 6 stopped on eps_new = -nan).
  const CellGrid grid{1, 10, 0.002, 0.01, 2e-4, true};
  const double R = 1e-4, dy = grid.dy(), V = 4.0 / 3.0 * pi * R * R * R;
  CellWeights w(grid, VoidageMethod::exact, R);
  const double yc = 3 * dy + 0.4 * R;  // cut by the face y = 3 dy, 0.4 R below the centre
  // The last two: centres outside [0, W] by up to 2 R, as a particle drifts between rebuilds of
  // the neighbour list (which wraps positions) at dem.skin_ratio = 2.
  const std::vector<double> x{0.001, 0.5 * R, 1e-12, R * (1 - 1e-12), grid.width - 0.5 * R,
                              grid.width - 1e-12, -1.5 * R, grid.width + 2.0 * R};
  const std::vector<double> y(x.size(), yc), r(x.size(), R);
  w.update(x, y, r);
  std::vector<double> row2(10, 0.0), row3(10, 0.0);
  row2[2] = 1.0;
  row3[3] = 1.0;
  const double below = sphere_slab_volume(yc, R, 0.0, 3 * dy) / V;
  const double above = sphere_slab_volume(yc, R, 3 * dy, grid.height) / V;
  for (std::size_t k = 0; k < x.size(); ++k) {
    INFO("x = " << x[k]);
    CHECK(w.at_particle(k, row2) == Approx(below).epsilon(1e-12));
    CHECK(w.at_particle(k, row3) == Approx(above).epsilon(1e-12));
  }
}

TEST_CASE("kernel weights: partition of unity and exact at centres", "[voidage]") {
  const CellGrid grid{25, 100, 0.005, 0.03, 7e-5, true};
  CellWeights w(grid, VoidageMethod::kernel, 3.5e-5);
  std::vector<double> x{2.5 * grid.dx(), 1e-6}, y{10.5 * grid.dy(), 20.25 * grid.dy()}, r(2, 3.5e-5);
  w.update(x, y, r);
  std::vector<double> ones(static_cast<std::size_t>(grid.cells()), 1.0), ind(ones.size(), 0.0);
  CHECK(w.at_particle(0, ones) == Approx(1.0).epsilon(1e-14));
  CHECK(w.at_particle(1, ones) == Approx(1.0).epsilon(1e-14));
  ind[10 * 25 + 2] = 1.0;
  CHECK(w.at_particle(0, ind) == Approx(1.0).epsilon(1e-14));  // at a cell centre: that cell
  // Periodic in x: a particle at x ~ 0 shares its weight with the last column.
  std::vector<double> last(ones.size(), 0.0);
  for (int j = 0; j < 100; ++j) last[static_cast<std::size_t>(j * 25 + 24)] = 1.0;
  CHECK(w.at_particle(1, last) == Approx(0.5 - 1e-6 / grid.dx()).epsilon(1e-9));
}

TEST_CASE("voidage method names are validated", "[voidage][errors]") {
  CHECK(parse_voidage_method("exact") == VoidageMethod::exact);
  CHECK_THROWS_WITH(parse_voidage_method("centroid"),
                    Catch::Contains("fluid.voidage_method") && Catch::Contains("kernel"));
}

TEST_CASE("kernel weights in a 1D column: no write past a particle's slots", "[voidage]") {
  // nx = 1: the 2 x 2 hat folds onto one column. Before the fix the hat wrote 4 weights into
  // 2 slots per particle (a heap overflow found by the trade study's 1D kernel runs). With
  // several particles the solid volume must still be conserved exactly and each particle's
  // weights must sum to one (partition of unity).
  const CellGrid grid{1, 60, 0.002, 0.03, 2e-4, true};
  const double R = 1e-4;
  CellWeights w(grid, VoidageMethod::kernel, R);
  CHECK(w.slots() >= 4);
  std::vector<double> x, y, r;
  for (int k = 0; k < 50; ++k) {
    x.push_back(1e-3 + 1e-5 * k);
    y.push_back(2e-4 + 5.3e-4 * k);
    r.push_back(R);
  }
  w.update(x, y, r);
  std::vector<double> ones(60, 1.0);
  for (std::size_t k = 0; k < x.size(); ++k) CHECK(w.at_particle(k, ones) == Approx(1.0).epsilon(1e-14));
  std::vector<double> eps;
  w.voidage(r, 1e-6, 1.0, eps);
  double solid = 0;
  for (double e : eps) solid += (1 - e) * grid.cell_volume();
  CHECK(solid == Approx(50 * 4.0 / 3.0 * pi * R * R * R).epsilon(1e-12));
}

TEST_CASE("sphere slab volume: the sphere, its half and a partition", "[voidage]") {
  // Reference: 4/3 pi R^3 for the whole sphere, half of it above the centre plane, and slabs
  // that partition the sphere summing to it (closed form, round-off tolerance).
  const double R = 35e-6, y = 1e-3, V = 4.0 / 3.0 * pi * R * R * R;
  CHECK(sphere_slab_volume(y, R, 0.0, 1.0) == Approx(V).epsilon(1e-12));
  CHECK(sphere_slab_volume(y, R, y, 1.0) == Approx(0.5 * V).epsilon(1e-12));
  CHECK(sphere_slab_volume(y, R, y + R, 1.0) == 0.0);
  double sum = 0;
  for (int k = 0; k < 7; ++k)
    sum += sphere_slab_volume(y, R, y - 1.3 * R + k * 0.4 * R, y - 1.3 * R + (k + 1) * 0.4 * R);
  CHECK(sum == Approx(V).epsilon(1e-12));
  // A slab through the sphere agrees with the brute-force box integral (x over the whole sphere).
  CHECK(sphere_slab_volume(0.0, R, -0.3 * R, 0.5 * R) ==
        Approx(brute_force(R, -R, R, -0.3 * R, 0.5 * R)).epsilon(1e-4));
}

TEST_CASE("exact weights on a 1 x 1 grid: every particle whole in the one cell, within its slots",
          "[voidage]") {
  // One cell: each sphere lies whole in it (weight 1 to round-off, V (1/V)); the one-face case
  // writes two slots, so the weights must own two per particle (a write past the last
  // particle's slots would corrupt the heap or the next block's first particle: 300 particles
  // span two blocks of 256). Reference: the solid volume, exact.
  const CellGrid grid{1, 1, 0.02, 0.02, 2e-4, false};
  const double R = 1e-4;
  CellWeights w(grid, VoidageMethod::exact, R);
  REQUIRE(w.slots() >= 2);
  const int n = 300;
  std::vector<double> x(n), y(n), r(n, R);
  for (int i = 0; i < n; ++i) {
    x[i] = R + (grid.width - 2 * R) * ((i * 37) % 101) / 100.0;
    y[i] = R + (grid.height - 2 * R) * ((i * 53) % 97) / 96.0;
  }
  w.update(x, y, r);
  std::vector<double> one{1.0};
  for (int i = 0; i < n; ++i) CHECK(w.at_particle(static_cast<std::size_t>(i), one) == Approx(1.0).epsilon(1e-15));
  std::vector<double> eps;
  w.voidage(r, 0.0, 1.0, eps);
  const double solid = n * 4.0 / 3.0 * pi * R * R * R;
  CHECK(eps[0] == Approx(1.0 - solid / grid.cell_volume()).epsilon(1e-13));
}

TEST_CASE("spread_all: the serial spread's bits on any thread count and particle order",
          "[voidage][determinism]") {
  // A cell's sum is a chain of additions in particle order; the parallel spread (spread_all,
  // used by the voidage and the drag coefficients) must give the bits of spread(i) for i = 0,
  // 1, ... in turn. Reference: that serial loop. 6000 particles (above parallel::min_items) on
  // 12 x 20 cells, in layers by height (few slots on an earlier range's cells) and shuffled
  // (most slots deferred); 2 and 3 threads (3: a middle range that both owns cells and defers).
  const CellGrid grid{12, 20, 0.006, 0.01, 2e-4, false};
  const double R = 1e-4;
  const std::size_t n = 6000;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(R, grid.width - R), uy(R, grid.height - R);
  std::vector<double> x(n), y(n), r(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = ux(rng);
    y[i] = uy(rng);
    r[i] = R * (0.8 + 0.4 * static_cast<double>(i % 7) / 6.0);
  }
  for (const bool layered : {true, false}) {
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    if (layered) std::sort(order.begin(), order.end(), [&](auto a, auto b) { return y[a] < y[b]; });
    std::vector<double> xs(n), ys(n), rs(n), value(n);
    for (std::size_t k = 0; k < n; ++k) {
      xs[k] = x[order[k]], ys[k] = y[order[k]], rs[k] = r[order[k]];
      value[k] = 1.0 + 1e-3 * static_cast<double>(order[k] % 101);
    }
    for (const VoidageMethod method : {VoidageMethod::exact, VoidageMethod::kernel}) {
      CellWeights w(grid, method, 1.2 * R);
      const auto cells = static_cast<std::size_t>(grid.cells());
      fluidbed::parallel::set_max_threads(1);
      w.update(xs, ys, rs);
      CHECK(w.ranges() == 1);
      std::vector<double> reference(cells, 0.0), ref_eps;
      for (std::size_t i = 0; i < n; ++i) w.spread(i, value[i], reference);
      w.voidage(rs, 0.0, 1.0, ref_eps);
      for (const int threads : {1, 2, 3}) {
        INFO("layered " << layered << ", method " << to_string(method) << ", threads " << threads);
        fluidbed::parallel::set_max_threads(threads);
        w.update(xs, ys, rs);
        CHECK(w.ranges() == threads);
        // not vacuous: ranges meet on shared cells (layered), or share most cells (shuffled)
        if (threads > 1) CHECK(w.deferred_slots() > (layered ? 10u : n));
        std::vector<double> a(cells, 0.0), b(cells, 0.0), eps, nested(cells, 0.0);
        w.spread_all<2>([&](std::size_t i) { return std::array<double, 2>{value[i], 2.0 * value[i]}; },
                        {std::span<double>(a), std::span<double>(b)});
        w.voidage(rs, 0.0, 1.0, eps);
        // Fewer threads than ranges: inside a parallel region (nested regions off) the one
        // thread takes every range in turn, then the deferred slots.
        const int levels = omp_get_max_active_levels();
        omp_set_max_active_levels(1);
#pragma omp parallel num_threads(2)
        {
#pragma omp single
          w.spread_all<1>([&](std::size_t i) { return std::array<double, 1>{value[i]}; },
                          {std::span<double>(nested)});
        }
        omp_set_max_active_levels(levels);
        std::size_t differ_nested = 0;
        for (std::size_t c = 0; c < cells; ++c) differ_nested += nested[c] != reference[c];
        CHECK(differ_nested == 0);
        std::size_t differ = 0;
        for (std::size_t c = 0; c < cells; ++c) differ += a[c] != reference[c] || eps[c] != ref_eps[c];
        CHECK(differ == 0);
        // the second field gets the first's chain, term by term doubled: exactly 2 a (a power
        // of two scales every partial sum without rounding). This checks the fields' indexing,
        // not the order, which the comparison with the reference above does.
        std::size_t differ_b = 0;
        for (std::size_t c = 0; c < cells; ++c) differ_b += b[c] != 2.0 * a[c];
        CHECK(differ_b == 0);
      }
    }
  }
  fluidbed::parallel::set_max_threads(0);
}

TEST_CASE("sums with the slot count fixed at compile time: the run-time loop's bits", "[voidage]") {
  // with_uniform_slots picks at_particle<N, S> and spread_where<N, S> with S the slots every
  // particle sums over; they must give the generic loop's bits (S = 0). The paper's water grid
  // (exact: 2 x 2 slots), a column of cells (exact: 1 x 2), the kernel's hat (4), spheres wider
  // than a cell (exact: 4 x 3 slots, more than are summed whole: S = 0), and a column of cells
  // lower than a sphere (1 x 3: every slot summed, at run time, S = 0).
  struct Case {
    CellGrid grid;
    VoidageMethod method;
    double R;
    std::size_t slots;
  };
  const std::vector<Case> cases{{{36, 100, 0.018, 0.08, 2e-4, false}, VoidageMethod::exact, 1e-4, 4},
                                {{1, 40, 0.002, 0.03, 2e-4, false}, VoidageMethod::exact, 1e-4, 2},
                                {{36, 100, 0.018, 0.08, 2e-4, false}, VoidageMethod::kernel, 1e-4, 4},
                                {{36, 100, 0.018, 0.08, 2e-4, false}, VoidageMethod::exact, 6e-4, 0},
                                {{1, 200, 0.002, 0.03, 2e-4, false}, VoidageMethod::exact, 1e-4, 3}};
  for (const auto& [grid, method, R, slots] : cases) {
    CellWeights w(grid, method, R);
    const std::size_t n = 3000, cells = static_cast<std::size_t>(grid.cells());
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> ux(R, grid.width - R), uy(R, grid.height - R), uf(-1.0, 1.0);
    std::vector<double> x(n), y(n), r(n, R), f1(cells), f2(cells);
    for (std::size_t i = 0; i < n; ++i) x[i] = ux(rng), y[i] = uy(rng);
    for (std::size_t c = 0; c < cells; ++c) f1[c] = uf(rng), f2[c] = uf(rng);
    w.update(x, y, r);
    CHECK(w.uniform_slots_in_sums() == slots);
    const std::size_t expect_picked = slots == 2 || slots == 4 ? slots : 0;  // 3: the run-time loop
    std::size_t differ = 0, picked = 0;
    std::vector<double> generic(cells, 0.0), fixed(cells, 0.0);
    w.with_uniform_slots([&](auto s) {
      picked = s;
      for (std::size_t i = 0; i < n; ++i) {
        const std::array<std::span<const double>, 2> fields{f1, f2};
        differ += w.at_particle<2, s>(i, fields) != w.at_particle<2>(i, fields);
        const std::array<double, 1> value{uf(rng)};
        w.spread_where<1, s>(i, value, {std::span<double>(fixed)}, [](int) { return true; });
        w.spread_where<1>(i, value, {std::span<double>(generic)}, [](int) { return true; });
      }
    });
    CHECK(picked == expect_picked);
    for (std::size_t c = 0; c < cells; ++c) differ += fixed[c] != generic[c];
    CHECK(differ == 0);
  }
}
