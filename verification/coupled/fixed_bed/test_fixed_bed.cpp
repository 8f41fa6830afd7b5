// Fixed packed bed: pressure drop against the closure's prediction, both systems, several U.
#include "../case_util.hpp"
#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/theory/constants.hpp"
#include "fluidbed/theory/drag.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

using namespace fluidbed;
using verify::g17;

TEST_CASE("fixed bed pressure drop matches the closure", "[coupled]") {
  struct Case {
    const char* preset;
    double width_in_d;
    int count;
    std::vector<double> U;
  };
  for (const Case& c : {Case{"water-glass", 20, 2000, {0.2e-3, 1.0e-3, 3.0e-3}},
                        Case{"alumina-air", 20, 2000, {2e-3, 4e-3, 8e-3}}}) {
    scene::Scene s = scene::Scene::named(c.preset);
    const double d = s.config().material.d;
    const int cells_y = 25;  // rows 8 d tall: ~100 particles per row
    const double W = c.width_in_d * d, H = 200 * d;
    s.set("particles.count=" + std::to_string(c.count));
    s.set("particles.E=1e7");
    s.set("dem.E_wall=1e7");
    s.set("dem.dt=" + g17(0.5 * s.config().dem.dt));  // stable packing (README)
    s.set("box.periodic_x=true");
    s.set("particles.frozen=true");
    s.set("packing.lattice_fill=0.6");
    s.set("packing.random_speed=0.01");
    s.set("packing.settle_stiffness=1");  // plain settling (the scene's soft one is for its
    s.set("packing.damping_time=0");      // paper-scale bed)
    s.set("box.width=" + g17(W));
    s.set("box.height=" + g17(H));
    s.set("fluid.nx=1");
    s.set("fluid.ny=" + std::to_string(cells_y));
    const theory::Material m{d, s.config().material.rho_p, s.config().material.rho_f,
                             s.config().material.mu};
    const theory::DragModel drag(s.config().fluid.closure, m);
    CoupledRun fixed(s, false);  // one packing, reused for every U
    for (double U : c.U) {
      fixed.reset_inlet(coupling::InletSchedule({0.0}, {U}, coupling::InletSchedule::Profile::step));
      fixed.advance_to(0.05);  // many fluid relaxation times (rho eps/beta ~ 1e-4 s)
      const auto& f = *fixed.fluid();
      const auto& eps = fixed.voidage();
      const double H_bed = fixed.sample().bed_height;
      const double dy = f.grid().dy();
      const int ja = static_cast<int>(0.2 * H_bed / dy), jb = static_cast<int>(0.7 * H_bed / dy);
      double predicted = 0;
      for (int j = ja; j < jb; ++j) {  // from the centre of row ja to that of row jb
        const double e = 0.5 * (eps[static_cast<std::size_t>(j)] + eps[static_cast<std::size_t>(j + 1)]);
        predicted += (1 - e) / m.volume() * drag.force(e, U) / e * dy;
      }
      const double measured = f.row_mean_pressure(ja) - f.row_mean_pressure(jb) -
                              m.rho_f * theory::g * (jb - ja) * dy;
      std::printf("%s U = %.2e m/s: dp = %.5g Pa, predicted %.5g Pa (%.3f %%), rows %d-%d\n",
                  c.preset, U, measured, predicted, 100 * (measured / predicted - 1), ja, jb);
      INFO(c.preset << " U = " << U);
      CHECK(measured == Approx(predicted).epsilon(0.01));
    }
  }
}
