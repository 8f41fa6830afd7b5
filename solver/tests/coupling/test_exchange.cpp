// Momentum exchange: drag equals the theory closure; the ledger closes to round-off (the fluid
// loses what the particles gain, Eq. (6)).
#include "fluidbed/solver/coupling/exchange.hpp"
#include "fluidbed/solver/parallel.hpp"
#include "fluidbed/theory/drag.hpp"
#include "fluidbed/theory/constants.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace fluidbed;
using namespace fluidbed::coupling;

namespace {
dem::Particles make_particles(std::size_t n, double R, double rho_p) {
  dem::Particles p;
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.fx, &p.fy, &p.fz, &p.fx_ext,
                  &p.fy_ext, &p.fz_ext, &p.radius, &p.mass})
    v->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    p.radius[i] = R;
    p.mass[i] = rho_p * 4.0 / 3.0 * theory::pi * R * R * R;
  }
  return p;
}
// n particles at random in the lower part of the grid (y below y_max) with random velocities,
// and random cell fields ux, uy, dp/dx, dp/dy about an upward flow against gravity's gradient.
struct RandomBed {
  dem::Particles p;
  std::vector<double> ux, uy, dpdx, dpdy;
};
RandomBed random_bed(std::size_t n, double R, double rho_p, const CellGrid& grid, double y_max,
                     unsigned seed) {
  RandomBed b{make_particles(n, R, rho_p), {}, {}, {}, {}};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(R, grid.width - R), uy(R, y_max), uv(-0.02, 0.02);
  for (std::size_t i = 0; i < n; ++i) {
    b.p.x[i] = ux(rng);
    b.p.y[i] = uy(rng);
    b.p.vx[i] = uv(rng);
    b.p.vy[i] = uv(rng);
  }
  const auto cells = static_cast<std::size_t>(grid.cells());
  for (auto* v : {&b.ux, &b.uy, &b.dpdx, &b.dpdy}) v->resize(cells);
  for (std::size_t c = 0; c < cells; ++c) {
    b.ux[c] = uv(rng);
    b.uy[c] = 0.01 + uv(rng);
    b.dpdx[c] = 10 * uv(rng);
    b.dpdy[c] = -11.8 + uv(rng);
  }
  return b;
}
}  // namespace

TEST_CASE("one particle in uniform flow gets the closure's drag", "[exchange]") {
  const auto& pre = theory::preset("water-glass");
  const CellGrid grid{4, 4, 0.002, 0.002, 2e-4, false};
  CellWeights w(grid, VoidageMethod::exact, 1e-4);
  auto p = make_particles(1, 1e-4, pre.material.rho_p);
  p.x[0] = 0.0011;
  p.y[0] = 0.0009;
  p.vy[0] = -1e-3;
  w.update(p.x, p.y, p.radius);
  const std::size_t cells = 16;
  std::vector<double> eps(cells, 0.6), ux(cells, 0.0), uy(cells, 2e-3), zero(cells, 0.0);
  const CellFields f{eps, ux, uy, zero, zero};
  ExchangeSources s;
  for (const auto& info : theory::closure_list()) {
    auto ex = make_exchange(info.name, pre.material);
    ex->coefficients(p, w, f, s);
    ex->apply_forces(p, w, f);
    // Reference: the theory's DragModel at eps = 0.6 and U_s = eps (u - v) = 0.6 * 3e-3.
    const double expected = theory::DragModel(info.name, pre.material).force(0.6, 0.6 * 3e-3);
    INFO(info.name);
    CHECK(p.fy_ext[0] == Approx(expected).epsilon(1e-12));
    CHECK(p.fx_ext[0] == Approx(0.0).margin(1e-20));
  }
}

TEST_CASE("momentum ledger closes to round-off", "[exchange]") {
  const auto& pre = theory::preset("alumina-air");
  const CellGrid grid{25, 100, 0.005, 0.03, 7e-5, false};
  const double R = 3.5e-5;
  for (auto method : {VoidageMethod::exact, VoidageMethod::kernel}) {
    CellWeights w(grid, method, R);
    auto [p, fx, fy, gx, gy] = random_bed(3000, R, pre.material.rho_p, grid, 0.01, 3);
    w.update(p.x, p.y, p.radius);
    std::vector<double> eps;
    w.voidage(p.radius, 0.25, 1.0, eps);
    const CellFields f{eps, fx, fy, gx, gy};
    auto ex = make_exchange("difelice", pre.material);
    ExchangeSources s;
    ex->coefficients(p, w, f, s);
    // The "new" fluid differs from the old one: only the lumped coefficients must agree.
    for (auto& v : fy) v *= 1.3;
    const auto ledger = ex->apply_forces(p, w, f);
    const auto [lx, ly] = fluid_drag_loss(s, f, grid.cell_volume());
    // Round-off: sums of 3000 terms of either sign, relative to the sum of magnitudes (1e-11).
    const double scale = std::abs(ledger.drag_on_particles_y) + std::abs(ledger.drag_on_particles_x);
    CHECK(std::abs(ledger.drag_on_particles_x - lx) < 1e-11 * scale);
    CHECK(std::abs(ledger.drag_on_particles_y - ly) < 1e-11 * scale);
  }
}

TEST_CASE("the exchange refuses weights of other particles", "[exchange][errors]") {
  // The passes run over the weights' particle ranges, so weights updated for n particles cannot
  // serve a set of m != n: a logic error naming both counts, not a read past the weights.
  const auto& pre = theory::preset("water-glass");
  const CellGrid grid{4, 4, 0.002, 0.002, 2e-4, false};
  CellWeights w(grid, VoidageMethod::exact, 1e-4);
  auto p = make_particles(3, 1e-4, pre.material.rho_p);
  for (std::size_t i = 0; i < 3; ++i) p.x[i] = p.y[i] = 0.0005 * double(i + 1);
  w.update(p.x, p.y, p.radius);
  std::vector<double> eps(16, 0.6), zero(16, 0.0);
  const CellFields f{eps, zero, zero, zero, zero};
  ExchangeSources s;
  auto ex = make_exchange("difelice", pre.material);
  auto more = make_particles(4, 1e-4, pre.material.rho_p);
  CHECK_THROWS_WITH(ex->coefficients(more, w, f, s), Catch::Contains("weights of 3 particles for 4"));
  ex->coefficients(p, w, f, s);  // the matching set is accepted
  CHECK_THROWS_WITH(ex->apply_forces(more, w, f), Catch::Contains("weights of 3 particles for 4"));
}

TEST_CASE("the exchange gives the same bits on 1, 2 and 3 threads", "[exchange][determinism]") {
  // 6000 particles (above parallel::min_items, so the weights' ranges are one per thread):
  // the sources (the parallel spread), the forces and the ledger (summed per block of 256
  // particles, then over the blocks) must not depend on the thread count. Reference: 1 thread,
  // to the bit. And the ledger still closes (1e-11 of the magnitudes, as above).
  const auto& pre = theory::preset("alumina-air");
  const CellGrid grid{25, 100, 0.005, 0.03, 7e-5, false};
  const double R = 3.5e-5;
  const auto [p, fx, fy, gx, gy] = random_bed(6000, R, pre.material.rho_p, grid, 0.015, 5);
  struct Result {
    ExchangeSources s;
    std::vector<double> fx_ext, fy_ext, fz_ext;
    ExchangeLedger ledger;
  };
  const auto run = [&](int threads) {
    fluidbed::parallel::set_max_threads(threads);
    CellWeights w(grid, VoidageMethod::exact, R);
    w.update(p.x, p.y, p.radius);
    CHECK(w.ranges() == threads);
    std::vector<double> eps;
    w.voidage(p.radius, 0.25, 1.0, eps);
    const CellFields f{eps, fx, fy, gx, gy};
    auto ex = make_exchange("difelice", pre.material);
    Result r;
    ex->coefficients(p, w, f, r.s);
    auto q = p;
    r.ledger = ex->apply_forces(q, w, f);
    r.fx_ext = q.fx_ext, r.fy_ext = q.fy_ext, r.fz_ext = q.fz_ext;
    const auto [lx, ly] = fluid_drag_loss(r.s, f, grid.cell_volume());
    const double scale = std::abs(r.ledger.drag_on_particles_y) + std::abs(r.ledger.drag_on_particles_x);
    CHECK(std::abs(r.ledger.drag_on_particles_y - ly) < 1e-11 * scale);
    CHECK(std::abs(r.ledger.drag_on_particles_x - lx) < 1e-11 * scale);
    return r;
  };
  const Result a = run(1);
  for (int threads : {2, 3}) {
    INFO("threads " << threads);
    const Result b = run(threads);
    CHECK(b.s.beta == a.s.beta);
    CHECK(b.s.beta_vx == a.s.beta_vx);
    CHECK(b.s.beta_vy == a.s.beta_vy);
    CHECK(b.fx_ext == a.fx_ext);
    CHECK(b.fy_ext == a.fy_ext);
    CHECK(b.fz_ext == a.fz_ext);
    CHECK(b.ledger.drag_on_particles_x == a.ledger.drag_on_particles_x);
    CHECK(b.ledger.drag_on_particles_y == a.ledger.drag_on_particles_y);
    CHECK(b.ledger.pressure_on_particles_y == a.ledger.pressure_on_particles_y);
    CHECK(b.ledger.min_relaxation_time == a.ledger.min_relaxation_time);
    CHECK(b.ledger.max_Re == a.ledger.max_Re);
  }
  fluidbed::parallel::set_max_threads(0);
}

TEST_CASE("apply_forces moves the change of the external force into the DEM's last total force",
          "[exchange]") {
  // The DEM's next step opens with a half kick by p.f (its last evaluation, old external force
  // included); apply_forces adds the change, so the new force acts over the whole interval.
  // Reference: p.f + (f_ext,new - f_ext,old), to round-off of the forces' size.
  const auto& pre = theory::preset("water-glass");
  const CellGrid grid{4, 4, 0.002, 0.002, 2e-4, false};
  CellWeights w(grid, VoidageMethod::exact, 1e-4);
  auto p = make_particles(1, 1e-4, pre.material.rho_p);
  p.x[0] = 0.0011, p.y[0] = 0.0009, p.vy[0] = -1e-3, p.vz[0] = 2e-4;
  const double contacts_and_gravity_y = -3e-7, old_ext_y = 5e-8, old_ext_x = -1e-8;
  p.fx_ext[0] = old_ext_x, p.fy_ext[0] = old_ext_y;
  p.fx[0] = 1e-8 + old_ext_x, p.fy[0] = contacts_and_gravity_y + old_ext_y, p.fz[0] = 0;
  w.update(p.x, p.y, p.radius);
  std::vector<double> eps(16, 0.6), ux(16, 1e-3), uy(16, 2e-3), dpdy(16, -14700.0), zero(16, 0.0);
  const CellFields f{eps, ux, uy, zero, dpdy};
  ExchangeSources s;
  auto ex = make_exchange("difelice", pre.material);
  ex->coefficients(p, w, f, s);
  ex->apply_forces(p, w, f);
  const double scale = 1e-7;
  CHECK(p.fx[0] == Approx(1e-8 + p.fx_ext[0]).margin(1e-15 * scale));
  CHECK(p.fy[0] == Approx(contacts_and_gravity_y + p.fy_ext[0]).margin(1e-15 * scale));
  CHECK(p.fz[0] == Approx(p.fz_ext[0]).margin(1e-15 * scale));
  CHECK(p.fy_ext[0] != Approx(old_ext_y));  // the force did change
}

TEST_CASE("the exchange's coupling limit is a*(eps) m / K' at each particle", "[exchange]") {
  // Reference: coupling_stability.hpp's a* (bisected) times m/K (relaxation_time) over
  // 1 + dlnF/dlnRe by a central difference of the theory's DragModel; 1e-3 relative (the
  // table's node below eps and the forward difference in the exchange).
  const auto& pre = theory::preset("water-glass");
  const CellGrid grid{4, 4, 0.002, 0.002, 2e-4, false};
  CellWeights w(grid, VoidageMethod::exact, 1e-4);
  auto p = make_particles(1, 1e-4, pre.material.rho_p);
  p.x[0] = 0.0011, p.y[0] = 0.0009, p.vy[0] = -1e-2;
  w.update(p.x, p.y, p.radius);
  for (double e : {0.42, 0.6, 0.9}) {
    std::vector<double> eps(16, e), ux(16, 0.0), uy(16, 2e-2), zero(16, 0.0);
    const CellFields f{eps, ux, uy, zero, zero};
    for (const auto& info : theory::closure_list()) {
      INFO(info.name << " at eps = " << e);
      auto ex = make_exchange(info.name, pre.material);
      ExchangeSources s;
      ex->coefficients(p, w, f, s);
      const double U_s = e * 3e-2;
      const double Re = pre.material.rho_f * pre.material.d * U_s / pre.material.mu;
      const theory::DragModel drag(info.name, pre.material);
      const double h = 1e-4;
      const double dlnF = (std::log(drag.F(e, Re * (1 + h))) - std::log(drag.F(e, Re * (1 - h)))) /
                          (std::log1p(h) - std::log1p(-h));
      const double expected = lagged_coupling_limit(e, pre.material.rho_f / pre.material.rho_p) *
                              ex->relaxation_time(e, Re) / (1.0 + std::max(0.0, dlnF));
      CHECK(ex->min_coupling_limit() == Approx(expected).epsilon(1e-3));
      CHECK(ex->coupling_limit(e, Re) == Approx(expected).epsilon(1e-3));
    }
  }
}
