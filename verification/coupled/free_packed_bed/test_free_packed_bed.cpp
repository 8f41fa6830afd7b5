// A free packed bed below u_mf gives the frozen bed's pressure drop (issue 16), and the lag
// before it does is the bed's consolidation (README.md in this folder).
#include "../case_util.hpp"
#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/theory/pbm.hpp"

#include <catch2/catch.hpp>

#include <cstdio>
#include <string>

using namespace fluidbed;
using verify::g17;

namespace {

// The textbook powder of the issue: 1 mm, 3000 kg/m3 in a 0.1 Pa s liquid; 300 particles in
// a periodic 1D column 10 d wide, 1 x 40 cells, E = 1e7 Pa, dt = 1e-5 s.
scene::Scene textbook(bool frozen) {
  scene::Scene s = scene::Scene::named("water-glass");
  for (const char* kv : {"material.d=1e-3", "material.rho_p=3000", "material.rho_f=1000",
                         "material.mu=0.1", "particles.count=300", "particles.E=1e7",
                         "dem.E_wall=1e7", "dem.dt=1e-5", "box.width=0.01",
                         "box.height=0.06", "box.depth=1e-3", "box.periodic_x=true",
                         "fluid.nx=1", "fluid.ny=40", "inlet.times=0", "inlet.velocities=0",
                         // plain settling (the scene's soft one is for its paper-scale bed)
                         "packing.settle_stiffness=1", "packing.damping_time=0"})
    s.set(kv);
  s.set(std::string("particles.frozen=") + (frozen ? "true" : "false"));
  return s;
}

}  // namespace

TEST_CASE("a free packed bed below u_mf gives the frozen bed pressure drop", "[coupled]") {
  CoupledRun frozen(textbook(true), false), free(textbook(false), false);
  const auto& m = frozen.scene();
  const theory::Material mat = scene::material(m.config());
  // Both runs pack the same bed (same seed); the inlet steps to half of its u_mf.
  REQUIRE(free.packing().eps0 == frozen.packing().eps0);
  const double U = 0.5 * theory::ParticleBed(mat, m.config().fluid.closure, frozen.packing().eps0).u_mf();
  const coupling::InletSchedule half({0.0}, {U}, coupling::InletSchedule::Profile::step);
  frozen.set_inlet(half);
  free.set_inlet(half);
  // Reference: the frozen bed's steady pressure drop (the fluid alone relaxes in ~1e-3 s).
  frozen.advance_to(0.05);
  const double dp_frozen = frozen.sample().pressure_drop;
  // The lag: right after the step the free bed's drop is far below the frozen one, because
  // the drag unloads the contacts and the bed expands, drawing fluid in (consolidation,
  // time scale ~ bed compression / u_mf ~ 0.1-0.2 s here; measured 0.499 at 0.05 s).
  free.advance_to(0.05);
  const double early = free.sample().pressure_drop / dp_frozen;
  // Settled: after ~12 consolidation times the two agree within 1 % (measured 0.13 %).
  free.advance_to(2.0);
  const double late = free.sample().pressure_drop / dp_frozen;
  std::printf("U = %.4g m/s: frozen dp = %.5g Pa; free/frozen at 0.05 s %.4f, at 2 s %.5f\n", U,
              dp_frozen, early, late);
  CHECK(early < 0.9);
  CHECK(late == Approx(1.0).epsilon(0.01));
}
