// Unit tests of DemSystem: input validation, neighbour list, determinism, stability guards.
#include "fluidbed/solver/dem/packing.hpp"
#include "fluidbed/solver/parallel.hpp"
#include "fluidbed/solver/scene.hpp"
#include "fluidbed/solver/dem/stability.hpp"
#include "fluidbed/solver/dem/system.hpp"

#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <limits>
#include <set>
#include <utility>

using namespace fluidbed::dem;

namespace {

DemConfig small_box(Mode mode) {
  DemConfig c;
  c.mode = mode;
  c.box_width = 0.004;
  c.box_height = 0.01;
  c.dt = 5e-7;
  return c;
}

DemSystem small_bed(Mode mode, int n, std::uint64_t seed = 3) {
  DemConfig c = small_box(mode);
  c.parallel_min_particles = 0;  // exercise the OpenMP loops even for small beds
  DemSystem s(c);
  PackingOptions o;
  o.n_particles = n;
  o.radius = 1e-4;
  o.seed = seed;
  o.random_speed = 0.1;
  place_lattice(s, o);
  return s;
}

/// Bitwise equality of the particle states of two runs (positions, velocities, spins).
void check_same_state(const Particles& a, const Particles& b) {
  CHECK(a.x == b.x);
  CHECK(a.y == b.y);
  CHECK(a.z == b.z);
  CHECK(a.vx == b.vx);
  CHECK(a.vy == b.vy);
  CHECK(a.wz == b.wz);
  CHECK(a.wx == b.wx);
}

}  // namespace

TEST_CASE("bad parameters are refused naming key, value and range", "[config]") {
  DemConfig c;
  c.dt = -1e-5;
  CHECK_THROWS_WITH(DemSystem(c), Catch::Contains("dt = -1e-05") && Catch::Contains("(0, 0.01]"));
  c = DemConfig{};
  c.restitution_pp = 1.5;
  CHECK_THROWS_WITH(DemSystem(c), Catch::Contains("restitution_pp = 1.5"));
  c = DemConfig{};
  c.species[0].nu = 0.5;
  CHECK_THROWS_WITH(DemSystem(c), Catch::Contains("species[0].nu = 0.5") &&
                                      Catch::Contains("[0, 0.5)"));
  CHECK_THROWS_WITH(fluidbed::scene::dem_scene("sand-air"),
                    Catch::Contains("scene 'sand-air'") && Catch::Contains("water-glass"));
  DemSystem s{DemConfig{}};
  CHECK_THROWS_WITH(s.add_particle(0.01, 0.01, 0, -1e-4), Catch::Contains("radius"));
  CHECK_THROWS_WITH(s.add_particle(0.05, 0.01, 0, 1e-4), Catch::Contains("x [m] = 0.05"));
}

TEST_CASE("every table parameter has its default inside its range", "[config]") {
  const DemConfig c;
  for (const ParamSpec& s : dem_param_specs()) {
    INFO(s.key);
    CHECK(c.*(s.member) == s.default_value);
    CHECK((s.min_inclusive ? s.default_value >= s.min : s.default_value > s.min));
    CHECK(s.default_value <= s.max);
  }
}

TEST_CASE("Verlet list holds every pair within contact distance + skin", "[neighbors]") {
  for (bool periodic : {false, true}) {
    DemConfig c = small_box(Mode::planar);
    c.periodic_x = periodic;
    DemSystem s(c);
    PackingOptions o;
    o.n_particles = 300;
    o.radius = 1e-4;
    o.random_speed = 0.3;
    place_lattice(s, o);
    s.run(20000);  // particles fall and collide, several rebuilds
    const Particles& p = s.particles();
    const PairList& nl = s.pair_list();
    std::set<std::pair<int, int>> listed;
    for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i)
      for (auto k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k)
        listed.insert({static_cast<int>(i), nl.j[static_cast<std::size_t>(k)]});
    // brute force: all pairs currently in contact must be in the list
    int contacts = 0, near = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        double dx = p.x[i] - p.x[j];
        if (periodic) dx -= c.box_width * std::round(dx / c.box_width);
        const double dy = p.y[i] - p.y[j];
        const double dist = std::sqrt(dx * dx + dy * dy);
        if (dist < p.radius[i] + p.radius[j] + 0.5 * nl.skin) ++near;
        if (dist < p.radius[i] + p.radius[j]) {
          ++contacts;
          CHECK(listed.count({static_cast<int>(i), static_cast<int>(j)}) == 1);
        }
      }
    INFO("periodic " << periodic << ", contacts " << contacts);
    CHECK(near > 10);  // the check above is not vacuous: the falling bed has close pairs
    CHECK(nl.builds > 1);
  }
}

TEST_CASE("results are bitwise independent of the thread count", "[determinism]") {
  for (Mode mode : {Mode::planar, Mode::full3d}) {
    auto run = [mode](int threads) {
      fluidbed::parallel::set_max_threads(threads);
      DemSystem s = small_bed(mode, 200);
      s.run(3000);
      return s.particles();
    };
    // 2 and 3 threads: one range boundary, and a middle range with a halo at its start and
    // partners beyond its end (the threaded planar sweep's halo, DemSystem::find_halo)
    const Particles a = run(1);
    for (int threads : {2, 3}) {
      INFO("threads " << threads);
      const Particles b = run(threads);
      check_same_state(a, b);
    }
    fluidbed::parallel::set_max_threads(0);
  }
}

TEST_CASE("bitwise thread independence holds on periodic and mixed beds", "[determinism]") {
  // the sweep's other code paths: periodic images, and two species of two radii (per-slot
  // contact constants, per-particle radius and mass instead of the one-radius constants)
  for (Mode mode : {Mode::planar, Mode::full3d}) {
    for (bool mixed : {false, true}) {
      std::int64_t touching = 0;  // pair contacts seen, summed over 30 samples of the run
      auto run = [mode, mixed, &touching](int threads) {
        fluidbed::parallel::set_max_threads(threads);
        DemConfig c = small_box(mode);
        c.parallel_min_particles = 0;
        c.periodic_x = !mixed;
        if (mixed) c.species.push_back(Species{1500, 5e7, 0.3});
        DemSystem s(c);
        PackingOptions o;
        o.n_particles = 200;
        o.radius = 1e-4;
        o.random_speed = 0.5;
        place_lattice(s, o);
        if (mixed) {  // every third particle: species 1 at 0.8 R, same place and speed
          DemSystem m(c);
          const Particles& p = s.particles();
          for (std::size_t i = 0; i < p.size(); ++i)
            m.add_particle(p.x[i], p.y[i], p.z[i], i % 3 == 0 ? 0.8e-4 : 1e-4,
                           i % 3 == 0 ? 1 : 0, p.vx[i], p.vy[i], p.vz[i]);
          touching = 0;
          for (int chunk = 0; chunk < 30; ++chunk) m.run(100), touching += m.contact_stats().pair_contacts;
          return m.particles();
        }
        touching = 0;
        for (int chunk = 0; chunk < 30; ++chunk) s.run(100), touching += s.contact_stats().pair_contacts;
        return s.particles();
      };
      const Particles a = run(1);
      for (int threads : {2, 3}) {
        INFO("threads " << threads);
        const Particles b = run(threads);
        check_same_state(a, b);
      }
      fluidbed::parallel::set_max_threads(0);
      // the pair law ran: contacts existed during the run
      WARN("pair contacts seen in 30 samples: " << touching);
      CHECK(touching > 0);
    }
  }
}

TEST_CASE("the threaded planar sweep keeps the bits over many blocks and fewer threads",
          "[determinism]") {
  // 1200 particles in a box 40 diameters wide: 600 or 400 per range at 2 or 3 threads, so
  // each range sweeps several blocks of 128 particles: those at its start hold its halo (about
  // one row of particles), those at its end have partners beyond it, and those between are the
  // quiet blocks that skip the halo test. Last, 3 ranges on 1 thread: the sweep called inside an
  // active parallel region, where the runtime gives the nested region one thread.
  DemConfig c = small_box(Mode::planar);
  c.box_width = 0.008;
  c.parallel_min_particles = 0;
  DemSystem packed(c);
  PackingOptions o;
  o.n_particles = 1200;
  o.radius = 1e-4;
  o.seed = 5;
  fluidbed::parallel::set_max_threads(1);
  pack_bed(packed, o);  // settled: every particle in contact
  auto run = [&packed](int threads, bool nested) {
    fluidbed::parallel::set_max_threads(threads);
    DemSystem s = packed;
    if (!nested) {
      s.run(1500);
    } else {
      const int levels = omp_get_max_active_levels();
      omp_set_max_active_levels(1);
      int inner_threads = 0;
#pragma omp parallel num_threads(2)
      {
#pragma omp single
        {
#pragma omp parallel num_threads(threads)
          inner_threads = omp_get_num_threads();
          s.run(1500);
        }
      }
      omp_set_max_active_levels(levels);
      CHECK(inner_threads == 1);  // the case ran with fewer threads than ranges
    }
    INFO("pair contacts at the end: " << s.contact_stats().pair_contacts);
    CHECK(s.contact_stats().pair_contacts > 1500);  // a settled bed: the halo has pairs
    return s.particles();
  };
  const Particles a = run(1, false);
  for (int threads : {2, 3}) {
    INFO("threads " << threads);
    check_same_state(a, run(threads, false));
  }
  INFO("3 ranges on one thread");
  check_same_state(a, run(3, true));
  fluidbed::parallel::set_max_threads(0);
}

TEST_CASE("planar mode keeps z = 0, v_z = 0 and only w_z", "[planar]") {
  DemSystem s = small_bed(Mode::planar, 150);
  s.run(3000);
  const Particles& p = s.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    CHECK(p.z[i] == 0.0);
    CHECK(p.vz[i] == 0.0);
    CHECK(p.wx[i] == 0.0);
    CHECK(p.wy[i] == 0.0);
  }
}

TEST_CASE("external force array and hook act on the particles", "[coupling]") {
  DemConfig c = small_box(Mode::planar);
  c.gravity = 0;
  DemSystem s(c);
  s.add_particle(0.002, 0.005, 0, 1e-4);
  const double m = s.particles().mass[0];
  const double F = 1e-6;  // [N]
  int calls = 0;
  s.set_external_force_hook([&](DemSystem& sys) {
    ++calls;
    sys.particles().fx_ext[0] = F;
  });
  const int n = 100;
  s.run(n);
  CHECK(calls == n);
  // constant force from the first hook call on: v = F/m (n dt - dt/2) (first half kick missed)
  CHECK(s.particles().vx[0] == Approx(F / m * (n - 0.5) * c.dt).epsilon(1e-12));
}

TEST_CASE("tangential history survives neighbour-list rebuilds", "[neighbors]") {
  DemConfig c = small_box(Mode::planar);
  c.gravity = 0;
  c.skin_ratio = 0.01;  // tiny skin: frequent rebuilds
  DemSystem s(c);
  // two touching spheres, one sliding over the other: tangential spring loads
  s.add_particle(0.002, 0.005, 0, 1e-4);
  s.add_particle(0.002, 0.005 + 2e-4 - 1e-7, 0, 1e-4, 0, 0.05, 0, 0);
  // pressed together by external forces so the contact lasts
  const double F_press = 1e-5;  // [N]
  s.particles().fy_ext[0] = F_press;
  s.particles().fy_ext[1] = -F_press;
  s.run(1);
  const auto builds0 = s.pair_list().builds;
  double h_prev = 0;
  for (int k = 0; k < 50; ++k) {
    s.step();
    const PairList& nl = s.pair_list();
    REQUIRE(nl.pairs() == 1);
    h_prev = std::fabs(nl.hx[0]);
  }
  CHECK(s.pair_list().builds > builds0);
  CHECK(h_prev > 0.0);
}

TEST_CASE("a dt beyond the stability limit is refused before any step", "[stability]") {
  DemSystem s = small_bed(Mode::planar, 300);
  s.set_dt(1e-4);
  CHECK_THROWS_WITH(s.step(), Catch::Contains("dt = 0.0001 s") && Catch::Contains("allowed dt <="));
  CHECK(s.step_count() == 0);
  DemConfig c = small_box(Mode::planar);
  c.allow_unstable_dt = true;
  c.dt = 1e-4;
  DemSystem t(c);
  t.add_particle(0.002, 0.005, 0, 1e-4);
  CHECK_NOTHROW(t.step());
}

TEST_CASE("an unstable run stops naming the quantity, step and particle", "[stability]") {
  DemConfig c = small_box(Mode::planar);
  DemSystem s(c);
  s.add_particle(0.002, 0.005, 0, 1e-4);
  s.add_particle(0.003, 0.005, 0, 1e-4);
  s.run(3);
  s.particles().fx_ext[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(s.step(), DemInstability);
  DemSystem t(c);
  t.add_particle(0.002, 0.005, 0, 1e-4, 0, 0, 100.0);
  CHECK_THROWS_WITH(t.step(), Catch::Contains("speed |v|") && Catch::Contains("step 1") &&
                                  Catch::Contains("particle 0"));
}

TEST_CASE("stability report of the paper's water case", "[stability]") {
  const DemScene sc = fluidbed::scene::dem_scene("water-glass");
  DemConfig table1 = sc.config;
  table1.dt = 1e-5;  // Table 1's dt (the shipped scene runs at 3e-6 s, within the limit)
  DemSystem s(table1);
  PackingOptions o;
  o.n_particles = sc.n_particles;
  o.radius = 0.5 * sc.diameter;
  place_lattice(s, o);
  const StabilityReport r = stability_report(s);
  // 15000 particles, 90 per row of touching spheres -> 166.7 layers
  CHECK(r.bed_layers == Approx(15000 * 2e-4 / 0.018));
  CHECK(r.omega_dt_limit == Approx(verlet_stability_limit(0.5 * s.wall_params(0).c_damp)));
  // hand estimate (stability.hpp): wall contact 1.71, particle-particle 1.97, Verlet limit at
  // zeta = 0.031 is 1.938: the paper's dt is just beyond the limit and is refused by default
  CHECK(r.omega_dt_pw == Approx(1.71).epsilon(0.01));
  CHECK(r.omega_dt_pp == Approx(1.97).epsilon(0.01));
  CHECK_FALSE(r.within_limit);
  CHECK_THROWS_WITH(s.step(), Catch::Contains("dt = 1e-05 s"));
}

TEST_CASE("thread policy: serial below the work threshold, the set count above", "[threads]") {
  // Reference: parallel.hpp's contract. Automatic: within [1, cores of the affinity mask].
  using namespace fluidbed::parallel;
  set_max_threads(0);
  const int automatic = max_threads();
  CHECK(automatic >= 1);
  CHECK(automatic <= omp_get_num_procs());
  CHECK(threads_for(min_items - 1) == 1);
  CHECK(threads_for(min_items) == automatic);
  set_max_threads(3);
  CHECK(max_threads() == 3);
  CHECK(threads_for(100) == 1);
  CHECK(threads_for(100000) == 3);
  set_max_threads(0);
  CHECK(max_threads() >= 1);  // re-chosen from the load of the moment
}

TEST_CASE("soft settling packs to the plain settling's voidage", "[packing]") {
  // Reference: the plain settling of the same beds (packing.hpp). Tolerance 0.005 on the mean
  // eps0 over seeds 1-3: one 300-particle bed scatters by ~0.005 between realisations
  // (verification/dem/planar_vs_3d/README.md), and soft settling is another realisation.
  auto pack = [](std::uint64_t seed, double stiffness, double damping) {
    DemConfig c;
    c.box_width = 0.004;
    c.box_height = 0.012;
    c.dt = 1e-6;
    DemSystem s(c);
    PackingOptions o;
    o.n_particles = 300;
    o.radius = 1e-4;
    o.seed = seed;
    o.settle_stiffness = stiffness;
    o.damping_time = damping;
    const PackingResult r = pack_bed(s, o);
    CHECK(r.converged);
    CHECK(s.stiffness_scale() == 1.0);  // the run's own contacts at the end
    CHECK(s.config().dt == c.dt);
    return r.eps0;
  };
  constexpr int n_seeds = 3;
  // soft: the water-glass scene's settling (1 % of the moduli, 5 ms). Measured: plain 0.4498,
  // soft 0.4480. At 10 % of the moduli (with the fall's dt cap of packing.cpp) these beds came
  // out 0.0077 denser than plain, outside the tolerance: packing.hpp.
  double plain = 0, soft = 0;
  for (std::uint64_t seed = 1; seed <= n_seeds; ++seed) {
    plain += pack(seed, 1.0, 0.0) / n_seeds;
    soft += pack(seed, 0.01, 5e-3) / n_seeds;
  }
  INFO("mean eps0 plain " << plain << ", soft " << soft);
  CHECK(std::fabs(soft - plain) < 0.005);
}

TEST_CASE("settling options out of range are refused by name", "[packing]") {
  DemConfig c;
  c.box_width = 0.004;
  c.box_height = 0.012;
  DemSystem s(c);
  PackingOptions o;
  o.n_particles = 10;
  o.radius = 1e-4;
  place_lattice(s, o);
  o.settle_stiffness = 0.0;
  CHECK_THROWS_WITH(settle(s, o), Catch::Contains("settle_stiffness = 0") &&
                                      Catch::Contains("(0, 1]"));
  o.settle_stiffness = 0.1;
  o.stiffen_factor = 1.0;
  CHECK_THROWS_WITH(settle(s, o), Catch::Contains("stiffen_factor = 1") &&
                                      Catch::Contains("(1, inf)"));
  o.stiffen_factor = 3.0;
  o.damping_time = -1.0;
  CHECK_THROWS_WITH(settle(s, o), Catch::Contains("damping_time = -1"));
}
