// Column expansion: the bed's voidage at u1 within 1 % of eps_eq(u1), the rise from the packed bed
// within 5 % of Eq. (7), the drag and fluid-mass balances closed (README.md: measures, tolerances,
// the seeds they were measured on).
#include "fluidbed/solver/coupled_run.hpp"
#include "fluidbed/solver/coupling/voidage.hpp"
#include "fluidbed/theory/pbm.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace fluidbed;

namespace {
constexpr double u1 = 1.2e-3, u2 = 1.5e-3, t_step = 6.0;  // the scene's inlet schedule [m/s, s]

scene::Scene column_scene() {
  auto scene = scene::Scene::from_file(FLUIDBED_CASE_DIR "/column_expansion/scene.toml");
  if (const char* seed = std::getenv("FLUIDBED_COLUMN_SEED")) scene.set(std::string("particles.seed=") + seed);
  return scene;
}

// Least-squares slope of y(x).
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) mx += x[i], my += y[i];
  mx /= double(x.size()), my /= double(x.size());
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxy / sxx;
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double e : v) s += e;
  return s / double(v.size());
}
// Interior voidage on the fluid's cells: mean cell voidage between 20 % and 70 % of the bed
// height (printed, not asserted: README, "The bed's inside").
double interior_voidage(const CoupledRun& run) {
  const auto& eps = run.voidage();
  const double dy = run.fluid()->grid().dy(), H = run.sample().bed_height;
  const int ja = static_cast<int>(0.2 * H / dy), jb = static_cast<int>(0.7 * H / dy);
  double sum = 0;
  for (int j = ja; j < jb; ++j) sum += eps[static_cast<std::size_t>(j)];
  return sum / (jb - ja);
}
// Window voidage from the particles alone: between the centre heights at fractions lo and hi of
// the particles sorted by height, 1 - (their solid volume in the window) / (window volume), with
// exact sphere-slab volumes. Independent of the fluid grid and of the surface.
double window_voidage(const CoupledRun& run, double lo, double hi) {
  const auto& p = run.dem().particles();
  std::vector<double> ys(p.y.begin(), p.y.end());
  std::sort(ys.begin(), ys.end());
  const double ya = ys[static_cast<std::size_t>(lo * double(ys.size()))];
  const double yb = ys[static_cast<std::size_t>(hi * double(ys.size()))];
  double solid = 0;
  for (std::size_t i = 0; i < p.size(); ++i) solid += coupling::sphere_slab_volume(p.y[i], p.radius[i], ya, yb);
  const auto& g = run.fluid()->grid();
  return 1.0 - solid / (g.width * g.depth * (yb - ya));
}
}  // namespace

TEST_CASE("1D column of glass in water expands to eps_eq", "[coupled]") {
  CoupledRun run(column_scene(), false);
  const theory::ParticleBed pbm(run.material(), "difelice", window_voidage(run, 0.2, 0.7));
  const double eps1 = pbm.eps_eq(u1), eps2 = pbm.eps_eq(u2);
  // Steady state at u1 over 4.5-6 s; then the step u1 -> u2, its rise fitted until half the
  // predicted rise (printed: README, "The step").
  const double t_steady = 4.5, t_end = 8.0;
  std::vector<double> eps_whole, eps_cells, eps_window, t_b, h_b;
  double H_step = 0;
  while (run.time() < t_end - 1e-9) {
    run.advance_to(run.time() + 0.02);
    const auto s = run.sample();
    if (s.t < t_step) {
      if (s.t >= t_steady) {
        eps_whole.push_back(s.eps_bed);
        eps_cells.push_back(interior_voidage(run));
        eps_window.push_back(window_voidage(run, 0.2, 0.7));
        H_step = s.bed_height;
      }
    } else if (s.t >= t_step + 0.05) {
      const double H2 = H_step * (1 - eps1) / (1 - eps2);  // solid volume conserved
      if (s.bed_height < H_step + 0.5 * (H2 - H_step) && (t_b.empty() || t_b.back() > s.t - 0.03)) {
        t_b.push_back(s.t);
        h_b.push_back(s.bed_height);
      }
    }
  }
  const double whole = mean(eps_whole), cells = mean(eps_cells), window = mean(eps_window);
  const double rate_step = theory::ParticleBed::surface_speed(u1, u2), measured_step = slope(t_b, h_b);  // Eq. (7)
  std::printf("column expansion: at %.1f mm/s eps_eq = %.4f; whole bed %.4f (%+.2f %%), interior cells "
              "%.4f (%+.2f %%), particle window %.4f (%+.2f %%); step %.1f -> %.1f mm/s: Eq. (7) %.4e m/s, "
              "measured %.4e (%+.2f %%, %zu points); max momentum balance %.2e, max mass balance %.2e\n",
              1e3 * u1, eps1, whole, 100 * (whole / eps1 - 1), cells, 100 * (cells / eps1 - 1), window,
              100 * (window / eps1 - 1), 1e3 * u1, 1e3 * u2, rate_step, measured_step,
              100 * (measured_step / rate_step - 1), t_b.size(), run.summary().max_momentum_balance,
              run.summary().max_mass_balance);
  CHECK(whole == Approx(eps1).epsilon(0.01));
  CHECK(run.summary().max_momentum_balance < 1e-12);
  CHECK(run.summary().max_mass_balance < 1e-8);
}

TEST_CASE("1D column of frictionless glass in water rises from packed at Eq. (7)'s rate", "[coupled]") {
  auto scene = column_scene();
  scene.set("dem.friction_pp=0");
  scene.set("dem.friction_pw=0");
  CoupledRun run(scene, false);
  // eps0 by the steady state's measure (the whole bed below the surface): u_mf grows roughly as
  // eps^4.7 / (1 - eps), so 1 % in eps0 moves the predicted rate by about 5 %.
  const double H0 = run.sample().bed_height, eps0 = run.sample().eps_bed;
  const double eps0_window = window_voidage(run, 0.2, 0.7);
  const theory::ParticleBed pbm(run.material(), "difelice", eps0);
  const double eps1 = pbm.eps_eq(u1);
  const double H1 = H0 * (1 - eps0) / (1 - eps1);  // solid volume conserved
  // Rise fitted from 0.1 s (0.1 s after the inlet starts) to half the predicted rise.
  const double t_fit_start = 0.1;
  std::vector<double> t_a, h_a;
  while (run.sample().bed_height < H0 + 0.6 * (H1 - H0) && run.time() < 3.0) {
    run.advance_to(run.time() + 0.02);
    const auto s = run.sample();
    if (s.t >= t_fit_start && s.bed_height < H0 + 0.5 * (H1 - H0) && (t_a.empty() || t_a.back() > s.t - 0.03)) {
      t_a.push_back(s.t);
      h_a.push_back(s.bed_height);
    }
  }
  const double rate = theory::ParticleBed::surface_speed(pbm.u_mf(), u1);  // Eq. (7), item 8
  const double measured = slope(t_a, h_a);
  const theory::ParticleBed pbm_window(run.material(), "difelice", eps0_window);
  const double rate_window = theory::ParticleBed::surface_speed(pbm_window.u_mf(), u1);
  std::printf("column rise from packed (frictionless): eps0 %.4f (particle window %.4f); Eq. (7) %.4e m/s, "
              "measured %.4e (%+.2f %%; against the window's eps0 %+.2f %%, %zu points); "
              "max momentum balance %.2e, max mass balance %.2e\n",
              eps0, eps0_window, rate, measured, 100 * (measured / rate - 1),
              100 * (measured / rate_window - 1), t_a.size(), run.summary().max_momentum_balance,
              run.summary().max_mass_balance);
  REQUIRE(t_a.size() >= 5);
  CHECK(measured == Approx(rate).epsilon(0.05));
  CHECK(run.summary().max_momentum_balance < 1e-12);
  CHECK(run.summary().max_mass_balance < 1e-8);
}
