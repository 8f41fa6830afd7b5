// One particle settling in still water and in still air reaches the closure's terminal speed:
// the particle's equation of motion, Eq. (1), with the drag of Eqs. (2)-(3) and buoyancy.
#include "../case_util.hpp"
#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/drag.hpp"
#include "fluidbed/theory/roots.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

using namespace fluidbed;
using verify::g17;

namespace {

struct Settling {
  double v, u_i, w, eps_i;
};

constexpr double relaxation_times = 8.0;  // e^-8 = 3e-4 of the initial slip left

// Builds the settling scene, lifts the particle to 3/4 of the box, runs 8 relaxation times.
Settling settle_one(const std::string& preset, double height_in_d, double cell_in_d) {
  scene::Scene s = scene::Scene::named(preset);
  const double d = s.config().material.d;
  const double W = 4 * cell_in_d * d, H = height_in_d * d;
  s.set("particles.count=1");
  s.set("box.width=" + g17(W));
  s.set("box.height=" + g17(H));
  s.set("fluid.nx=" + std::to_string(static_cast<int>(std::lround(W / (cell_in_d * d)))));
  s.set("fluid.ny=" + std::to_string(static_cast<int>(std::lround(H / (cell_in_d * d)))));
  s.set("inlet.velocities=0");
  s.set("fluid.eps_floor=0.01");
  s.set("packing.allow_unsettled=true");  // the test places its particle itself, below
  CoupledRun run(s, false);
  auto& p = run.dem().particles();
  p.y[0] = 0.75 * H;
  p.x[0] = 0.5 * W;
  p.vy[0] = 0.0;
  run.dem().invalidate_neighbors();
  const theory::Material& m = run.material();
  const double tau = run.summary().relaxation_time;
  run.advance_to(relaxation_times * tau);
  // Voidage and fluid velocity at the particle, with the coupling's own weights.
  const auto& fluid = *run.fluid();
  const auto& grid = fluid.grid();
  coupling::CellWeights w(coupling::CellGrid{grid.nx, grid.ny, grid.width, grid.height, grid.depth, grid.periodic_x},
                          coupling::VoidageMethod::exact, 0.5 * d);
  w.update(p.x, p.y, p.radius);
  std::vector<double> uy(static_cast<std::size_t>(grid.cells()));
  for (int c = 0; c < grid.cells(); ++c) uy[static_cast<std::size_t>(c)] = fluid.uy_cell(c);
  const double eps_i = w.at_particle(0, run.voidage());
  const double u_i = w.at_particle(0, uy);
  const theory::DragModel drag(s.config().fluid.closure, m);
  const double slip = theory::brent_root(
      [&](double ws) { return drag.force(eps_i, eps_i * ws) - m.buoyant_weight(); }, 0.0, 10.0,
      "terminal slip");
  return {p.vy[0], u_i, slip, eps_i};
}

}  // namespace

TEST_CASE("one particle settles at the closure's terminal speed", "[coupled]") {
  // Cells "large enough that the flow it drives itself is small": 10 d in water, 20 d in air,
  // where the fluid is 800 times lighter and the same drag accelerates it far more.
  struct Case {
    const char* preset;
    double height_in_d, cell_in_d;
  };
  for (const Case& c : {Case{"water-glass", 200.0, 10.0}, Case{"alumina-air", 570.0, 20.0}}) {
    const char* preset = c.preset;
    const Settling coarse = settle_one(preset, c.height_in_d, c.cell_in_d);
    const Settling fine = settle_one(preset, c.height_in_d, 0.5 * c.cell_in_d);
    std::printf("%s: eps_i = %.4f, terminal slip w = %.5e m/s, v = %.5e, u_i = %.3e "
                "(self-induced u_i/w = %.3f %% at %.0f d cells, %.3f %% at %.0f d)\n",
                preset, coarse.eps_i, coarse.w, coarse.v, coarse.u_i,
                100 * std::abs(coarse.u_i) / coarse.w, c.cell_in_d, 100 * std::abs(fine.u_i) / fine.w,
                0.5 * c.cell_in_d);
    INFO(preset);
    // v = u_i - w within 1 % of w in the large cells (README: issue tolerance).
    CHECK(std::abs(coarse.v - (coarse.u_i - coarse.w)) < 0.01 * coarse.w);
    // ... and the settling speed itself is the terminal slip within 1 % there: u_i is small.
    CHECK(std::abs(-coarse.v - coarse.w) < 0.01 * coarse.w + std::abs(coarse.u_i));
    // The flow the particle drives itself grows as the cells shrink.
    CHECK(std::abs(fine.u_i) > std::abs(coarse.u_i));
  }
}
