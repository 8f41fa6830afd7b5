// Scoring functions on synthetic inputs with known answers.
#include "fluidbed/verification/scoring.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

using namespace fluidbed::verification;

namespace {

// A 2D voidage field: uniform eps_bed with Gaussian noise below the surface row, 1 above.
VoidageField noisy_bed(int nx, int ny, int bed_rows, double eps_bed, double noise,
                       std::mt19937_64& rng, double t) {
  std::normal_distribution<double> n(0.0, noise);
  VoidageField f{nx, ny, 1e-4, 2.5e-4, t, std::vector<double>(std::size_t(nx * ny), 1.0)};
  for (int j = 0; j < bed_rows; ++j)
    for (int i = 0; i < nx; ++i)
      f.eps[std::size_t(j * nx + i)] = std::clamp(eps_bed + n(rng), 0.3, 1.0);
  return f;
}

}  // namespace

TEST_CASE("fit_line recovers a line exactly and reports R2 = 1", "[scoring]") {
  std::vector<double> x{0, 1, 2, 3}, y{1, 3, 5, 7};
  const auto f = fit_line(x, y);
  CHECK(f.slope == Approx(2.0));
  CHECK(f.intercept == Approx(1.0));
  CHECK(f.r2 == Approx(1.0));
  CHECK(f.slope_stderr == Approx(0.0).margin(1e-12));
  CHECK_THROWS(fit_line(std::vector<double>{1.0}, std::vector<double>{2.0}));
  CHECK_THROWS(fit_line(std::vector<double>{1, 1}, std::vector<double>{2, 3}));
}

TEST_CASE("surface_slope recovers the slope of a noisy linear rise within 5 percent", "[scoring]") {
  // A bed at rest until t = 1 s, then H rises at 0.63 mm/s towards a plateau 2 mm higher,
  // with 20 um noise sampled every 20 ms (the 1D glass column's noise level).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 20e-6);
  const double slope = 0.63e-3, H0 = 11.4e-3, dH = 2e-3, t_step = 1.0;
  std::vector<double> t, H;
  for (int k = 0; k <= 400; ++k) {
    const double tk = 0.02 * k;
    const double rise = std::clamp(slope * (tk - t_step), 0.0, dH);
    t.push_back(tk);
    H.push_back(H0 + rise + noise(rng));
  }
  const auto s = surface_slope(t, H, t_step, dH, {});
  CHECK(s.reached);
  CHECK(s.fit.slope == Approx(slope).epsilon(0.05));
  CHECK(s.t_begin == Approx(t_step));
  CHECK(s.t_end > t_step + 0.3 * dH / slope);
  CHECK(s.t_end < t_step + 0.5 * dH / slope);
  CHECK(score_relative(s.fit.slope, slope, 0.05).pass);
  // A fall (negative step) works the same way.
  for (auto& h : H) h = 2 * H0 - h;
  const auto d = surface_slope(t, H, t_step, -dH, {});
  CHECK(d.fit.slope == Approx(-slope).epsilon(0.05));
}

TEST_CASE("a deliberately wrong simulation result fails its score", "[scoring]") {
  // Surface rising at u2 - 0 (the packed-bed u_mf forgotten) instead of u2 - u_mf.
  std::vector<double> t, H;
  const double wrong = 1.2e-3, theory = 1.2e-3 - 0.567e-3;
  for (int k = 0; k <= 100; ++k) {
    t.push_back(0.02 * k);
    H.push_back(0.0114 + wrong * 0.02 * k);
  }
  const auto s = surface_slope(t, H, 0.0, 2e-3, {});
  const auto sc = score_relative(s.fit.slope, theory, 0.05);
  CHECK_FALSE(sc.pass);
  CHECK(sc.error > 0.5);
  // A steady voidage 5 % off fails a 2 % tolerance; NaN never passes.
  CHECK_FALSE(score_relative(0.55, 0.527, 0.02).pass);
  CHECK_FALSE(score_relative(std::nan(""), 0.527, 0.02).pass);
  CHECK(score_absolute(0.53, 0.527, 0.01).pass);
}

TEST_CASE("steady_stats gives the mean and spreads over the window only", "[scoring]") {
  std::vector<double> t, e, s, H;
  for (int k = 0; k < 100; ++k) {
    t.push_back(0.1 * k);
    e.push_back(k < 50 ? 0.45 : (k % 2 ? 0.52 : 0.54));
    s.push_back(0.03);
    H.push_back(0.013);
  }
  const auto st = steady_stats(t, e, s, H, 5.0, 10.0);
  CHECK(st.n == 50);
  CHECK(st.eps_mean == Approx(0.53));
  CHECK(st.eps_time_std == Approx(0.01));
  CHECK(st.eps_space_std == Approx(0.03));
  CHECK(st.H_drift == Approx(0.0).margin(1e-12));
}

TEST_CASE("a rising bubble is classified bubbling and a uniform noisy field homogeneous",
          "[scoring]") {
  std::mt19937_64 rng(3);
  const int nx = 10, ny = 40, bed = 30;
  std::vector<VoidageField> bubbly, uniform;
  for (int s = 0; s < 12; ++s) {
    const double t = 0.002 * s;
    auto f = noisy_bed(nx, ny, bed, 0.55, 0.03, rng, t);
    // A 2 x 2-cell bubble at eps 0.9 rising one cell per snapshot from row 3; a second one
    // starts later at another column.
    const int j = 3 + s, i = 2;
    for (int dj = 0; dj < 2; ++dj)
      for (int di = 0; di < 2; ++di)
        if (j + dj < bed) f.eps[std::size_t((j + dj) * nx + i + di)] = 0.9;
    if (s >= 4) {
      const int j2 = 2 + (s - 4), i2 = 6;
      for (int dj = 0; dj < 2; ++dj) f.eps[std::size_t((j2 + dj) * nx + i2)] = 0.92;
    }
    bubbly.push_back(f);
    uniform.push_back(noisy_bed(nx, ny, bed, 0.55, 0.03, rng, t));
  }
  const auto b = classify_regime(bubbly);
  CHECK(b.bubbling);
  CHECK(b.rising_tracks >= 2);
  CHECK(b.mean_rise_speed == Approx(2.5e-4 / 0.002).epsilon(0.15));
  const auto u = classify_regime(uniform);
  CHECK_FALSE(u.bubbling);
  CHECK(u.rising_tracks == 0);
  CHECK(u.eps_mean == Approx(0.55).epsilon(0.02));
  CHECK(u.eps_std == Approx(0.03).epsilon(0.2));
  // Bubble detection on one field: the surface rows (eps = 1 above the bed) are not a bubble.
  const auto a = find_bubbles(bubbly[0]);
  CHECK(a.bed_rows == 27);
  REQUIRE(a.bubbles.size() == 1);
  CHECK(a.bubbles[0].cells == 4);
  CHECK(a.bubbles[0].y == Approx(4.0 * 2.5e-4));
}

TEST_CASE("a uniform dilute bed of few particles per cell is not bubbling: the noise floor",
          "[scoring]") {
  // The 2D glass bed at 4 mm/s (glass-2d-4.0: 6 x 40 cells of 0.6 mm, 4-5 particles per cell)
  // measured eps 0.71 +- 0.085 across its cells under the Ergun closure, 0.74 +- 0.071 under
  // Beetstra's, 50 snapshots. Uncorrelated Gaussian noise of that size has no bubbles; with
  // the threshold min(eps_mean + 0.15, 0.8) alone it read bubbling in 20 of 20 realisations
  // (2 rising tracks or more; measured when the noise floor was added). With the floor: none.
  struct State {
    double eps, sd;
  };
  for (const State st : {State{0.71, 0.085}, State{0.74, 0.071}}) {
    int bubbling = 0;
    for (int seed = 1; seed <= 20; ++seed) {
      std::mt19937_64 rng(seed);
      std::vector<VoidageField> snaps;
      for (int s = 0; s < 50; ++s) snaps.push_back(noisy_bed(6, 40, 30, st.eps, st.sd, rng, 0.02 * s));
      bubbling += classify_regime(snaps).bubbling;
      BubbleOptions no_floor;  // the detector before the floor, the speed bound and the chance level
      no_floor.noise_sigmas = 0;
      no_floor.jitter_cells = 4.0;
      no_floor.max_rise_speed = 0.0;  // (4 cells: the cap)
      no_floor.subtract_chance = false;
      if (seed == 1) CHECK(classify_regime(snaps, no_floor).bubbling);  // the old reading
    }
    CHECK(bubbling == 0);
  }
  // The floor leaves a real void visible: 2 x 2 bubbles of empty cells rising one cell per
  // snapshot (2 ms apart: 125 mm/s) through the same dilute noise are found and tracked.
  std::mt19937_64 rng(7);
  std::vector<VoidageField> snaps;
  for (int s = 0; s < 12; ++s) {
    auto f = noisy_bed(6, 40, 30, 0.71, 0.085, rng, 0.002 * s);
    for (int k : {0, 1})
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di) {
          const int j = 3 + s + dj + 10 * k, i = 1 + 3 * k + di;
          if (j < 27) f.eps[std::size_t(j * 6 + i)] = 1.0;
        }
    snaps.push_back(f);
  }
  CHECK(classify_regime(snaps).bubbling);
}

TEST_CASE("rain_down_interface recovers the interface speed and the u_D intercept", "[scoring]") {
  // Plugs of 3 mm eroded from below at s(U) = 34.6 mm/s - 0.8 (U - u_mf), with edge noise.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 20e-6);
  const double top = 6e-3, plug = 3e-3, t_drop = 0.05, uD = 34.6e-3;
  std::vector<double> excess, paper, tracked;
  for (double ex : {0.5e-3, 1.5e-3, 2.5e-3, 3.5e-3}) {
    const double s = uD - 0.8 * ex;
    std::vector<double> t;
    std::vector<std::optional<double>> edge;
    for (int k = 0; k < 400; ++k) {
      const double tk = 1e-3 * k;
      t.push_back(tk);
      const double e = top - plug + s * std::max(0.0, tk - t_drop);
      if (e < top - 0.2e-3) edge.emplace_back(e + noise(rng));
      else edge.emplace_back(std::nullopt);
    }
    const auto m = rain_down_interface(t, edge, t_drop, top);
    REQUIRE(m.detached);
    CHECK(m.H_plug0 == Approx(plug).epsilon(0.02));
    CHECK(m.tracked.slope == Approx(s).epsilon(0.02));
    excess.push_back(ex);
    paper.push_back(m.speed_paper);
    tracked.push_back(m.tracked.slope);
  }
  const auto fp = fit_line(excess, tracked);
  CHECK(fp.intercept == Approx(uD).epsilon(0.02));
  CHECK(fp.slope == Approx(-0.8).epsilon(0.1));
  CHECK(fp.r2 > 0.95);
  // The paper's measure (plug / detach time) sees the 0.2 mm top layer end early: a bias of
  // about 0.2/3 = 7 %, which the intercept shows.
  const auto fq = fit_line(excess, paper);
  CHECK(fq.intercept == Approx(uD * 3.0 / 2.8).epsilon(0.03));
}

namespace {
// A hexagonal monolayer plug of `rows` rows of `cols` touching spheres (diameter d) hanging from
// the top grid at y = top: row 0 touches the grid. Returns x, y; R is d/2 for all.
void hex_plug(int cols, int rows, double d, double top, std::vector<double>& x,
              std::vector<double>& y) {
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      x.push_back((c + (r % 2 ? 1.0 : 0.5)) * d);
      y.push_back(top - 0.5 * d - r * std::sqrt(3.0) / 2.0 * d);
    }
}
}  // namespace

TEST_CASE("plug_members keeps the plug and leaves out detached particles", "[scoring]") {
  const double d = 70e-6, top = 6e-3;
  const int cols = 30, rows = 20;
  const double width = (cols + 0.5) * d;
  std::vector<double> x, y;
  hex_plug(cols, rows, d, top, x, y);
  const std::size_t n_plug = x.size();
  // A chain of two particles hanging in contact under the plug's lowest row: members.
  const double y_low = y.back();
  x.push_back(x.back());
  y.push_back(y_low - d);
  x.push_back(x.back());
  y.push_back(y_low - 2 * d);
  // A row that has left: 0.3 d below the chain, and a particle falling far below: not members.
  for (int c = 0; c < cols; ++c) {
    x.push_back((c + 0.5) * d);
    y.push_back(y_low - 3.3 * d);
  }
  x.push_back(0.5 * width);
  y.push_back(1e-3);
  const std::vector<double> R(x.size(), 0.5 * d);
  const auto m = plug_members(x, y, R, width, false, top);
  std::size_t count = 0;
  for (char c : m) count += c ? 1 : 0;
  CHECK(count == n_plug + 2);
  for (std::size_t i = 0; i < n_plug + 2; ++i) CHECK(m[i] == 1);
  // Periodic: a plug split across the seam is still one plug (seeds are on both sides anyway);
  // a particle touching the plug only across the seam is a member.
  std::vector<double> xs = {0.2 * d, width - 0.3 * d}, ys = {top - 0.5 * d, top - 0.5 * d - 0.6 * d};
  const std::vector<double> Rs(2, 0.5 * d);
  const auto mp = plug_members(xs, ys, Rs, width, true, top);
  CHECK(mp[1] == 1);
  const auto mw = plug_members(xs, ys, Rs, width, false, top);
  CHECK(mw[1] == 0);
}

TEST_CASE("plug_state measures the interior solid fraction of a synthetic plug", "[scoring]") {
  // Reference: a hexagonal monolayer of touching spheres one diameter deep has the solid
  // fraction pi / (3 sqrt 3) = 0.6046 (area sqrt(3)/2 d^2 per sphere of volume pi d^3 / 6).
  // Tolerance 1 %: the finite width (half a diameter of empty edge per row) and the slab
  // ends; the interior leaves out the grid row and the bottom row.
  const double d = 70e-6, top = 6e-3;
  const int cols = 40, rows = 30;
  const double width = cols * d + 0.5 * d, depth = d;
  std::vector<double> x, y;
  hex_plug(cols, rows, d, top, x, y);
  const std::vector<double> R(x.size(), 0.5 * d);
  const std::vector<char> all(x.size(), 1);
  const auto st = plug_state(y, R, all, width, depth, top, d);
  const double phi_hex = std::numbers::pi / (3.0 * std::sqrt(3.0));
  const double phi_ref = phi_hex * cols / (cols + 0.5);  // the half-diameter gap at one wall
  CHECK(st.members == cols * rows);
  CHECK(st.phi_interior == Approx(phi_ref).epsilon(0.01));
  CHECK(st.interior_slabs >= 20);
  // The equivalent thickness is the lattice height rows * sqrt(3)/2 d within a diameter.
  CHECK(st.thickness == Approx(rows * std::sqrt(3.0) / 2.0 * d).margin(d));
  // Without members: nothing.
  const std::vector<char> none(x.size(), 0);
  CHECK(plug_state(y, R, none, width, depth, top, d).members == 0);
}

TEST_CASE("score_below is a one-sided bound", "[scoring]") {
  CHECK(score_below(-0.3, 0.0).pass);
  CHECK_FALSE(score_below(0.0, 0.0).pass);
  CHECK(score_below(0.2, 0.0).error == Approx(0.2));
  CHECK_FALSE(score_below(std::nan(""), 0.0).pass);
}

TEST_CASE("fluidization curve: levels and the lab's reading", "[scoring][curve]") {
  // Synthetic staircase, 11 samples per level (t step 0.1 s): up 1, 2, 3, 4 (packed,
  // dp = 1.05 W U / u_mf with u_mf = 5), 6, 7 (fluidized, dp = W), down 6, 4, 2 (the down
  // branch re-packs looser: dp = 0.9 W U / u_mf). Reference: by construction, the reading
  // gives the scale 1.05 (0.9), the plateau W and u_mf = 5 / 1.05 (5 / 0.9) to round-off.
  const double W = 300.0, u_mf = 5.0;
  const std::vector<double> up_U{1, 2, 3, 4, 6, 7}, down_U{6, 4, 2};
  std::vector<double> t, U, dp, eps;
  double time = 0;
  auto level = [&](double u, double value, double ramp) {
    for (int k = 0; k <= 10; ++k) {
      t.push_back(time);
      U.push_back(u);
      dp.push_back(value + ramp * k);
      eps.push_back(0.4 + 0.001 * u);
      time += 0.1;
    }
  };
  for (double u : up_U) level(u, u < u_mf ? 1.05 * W * u / u_mf : W, 0.0);
  for (double u : down_U) level(u, u < u_mf ? 0.9 * W * u / u_mf : W, 0.0);
  const auto levels = curve_levels(t, U, dp, eps, 0.5);
  REQUIRE(levels.size() == 9);
  CHECK(levels[5].up);          // the top level closes the rising branch
  CHECK_FALSE(levels[6].up);
  CHECK(levels[2].samples == 6);  // last half of 11 samples spaced 0.1 s: t_end - 0.5 s
  CHECK(levels[2].dp == Approx(1.05 * W * 3 / u_mf).epsilon(1e-14));
  CHECK(levels[2].eps_bed == Approx(0.403).epsilon(1e-14));
  CHECK(levels[2].drift == Approx(0.0).margin(1e-14));
  auto shape = [&](double u) { return u / u_mf; };
  auto inverse = [&](double r) { return r * u_mf; };
  const auto rise = read_curve(levels, true, W, 4.5, 5.5, shape, inverse);
  CHECK(rise.packed_points == 4);
  CHECK(rise.plateau_points == 2);
  CHECK(rise.scale == Approx(1.05).epsilon(1e-14));
  CHECK(rise.packed_r2 == Approx(1.0).epsilon(1e-12));
  CHECK(rise.plateau == Approx(W).epsilon(1e-14));
  CHECK(rise.u_mf == Approx(u_mf / 1.05).epsilon(1e-14));
  const auto fall = read_curve(levels, false, W, 4.5, 5.5, shape, inverse);
  CHECK(fall.packed_points == 2);
  CHECK(fall.plateau_points == 1);
  CHECK(fall.u_mf == Approx(u_mf / 0.9).epsilon(1e-14));
  // A level still moving when read: dp rising by 1 Pa per sample over the window of 6
  // samples: (mean of the last 3 - mean of the first 3) / mean = 3 / (100 + 2.5).
  std::vector<double> t2{0, 1, 2, 3, 4, 5}, U2(6, 1.0), dp2{100, 101, 102, 103, 104, 105},
      e2(6, 0.4);
  const auto moving = curve_levels(t2, U2, dp2, e2, 1.0);
  REQUIRE(moving.size() == 1);
  CHECK(moving[0].drift == Approx(3.0 / 102.5).epsilon(1e-14));
  // No packed or no fluidized level: u_mf is not read (0), never extrapolated.
  CHECK(read_curve(levels, true, W, 0.5, 5.5, shape, inverse).u_mf == 0.0);
  CHECK(read_curve(levels, true, W, 4.5, 100, shape, inverse).u_mf == 0.0);
}

TEST_CASE("voids that appear at random places are not rising bubbles: the chance level",
          "[scoring]") {
  // The paper's alumina bed at 12 mm/s carries about 4 voids per snapshot (1970 in 501
  // snapshots, 2 ms apart, 0.3 mm cells). With a fixed match distance of 4 cells per snapshot
  // its snapshots in random order gave 24-34 rising tracks against 27 in order: chance
  // matching alone. Here: 8 voids of 2 x 2 cells at random places in each of 200 snapshots,
  // 2 ms apart, in a 25 x 60-cell bed of 0.2 x 0.3 mm cells; nothing rises. The fixed jump
  // finds 9-18 rising tracks in each of the 5 realisations (measured when the bound came).
  const int nx = 25, ny = 80, bed = 60;
  const int voids_per_snapshot = 8;
  const auto random_voids = [&](std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<int> col(0, nx - 2), row(0, bed - 10);
    std::vector<VoidageField> snaps;
    for (int s = 0; s < 200; ++s) {
      auto f = noisy_bed(nx, ny, bed, 0.52, 0.03, rng, 0.002 * s);
      f.dx = 2e-4;
      f.dy = 3e-4;
      for (int v = 0; v < voids_per_snapshot; ++v) {
        const int i = col(rng), j = row(rng);
        for (int dj = 0; dj < 2; ++dj)
          for (int di = 0; di < 2; ++di) f.eps[std::size_t((j + dj) * nx + i + di)] = 0.75;
      }
      snaps.push_back(f);
    }
    return snaps;
  };
  BubbleOptions fixed_jump;  // the tracker before the bound: 4 cells per snapshot, no chance
  fixed_jump.jitter_cells = 4.0;
  fixed_jump.max_rise_speed = 0.0;
  fixed_jump.subtract_chance = false;
  int old_reading = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const auto snaps = random_voids(seed);
    old_reading += classify_regime(snaps, fixed_jump).rising_tracks >= 2;
    const auto r = classify_regime(snaps);
    CHECK_FALSE(r.bubbling);
    CHECK(r.rising_tracks - r.chance_tracks < 2);
  }
  CHECK(old_reading == 5);
  // The same bed with two 2 x 2 voids rising 0.1 cell per snapshot (15 mm/s) on top of the
  // random ones: bubbling, above the chance level (6 tracks against 0 when written).
  auto snaps = random_voids(9);
  for (int s = 0; s < 200; ++s)
    for (int k : {0, 1}) {
      const int j = 2 + (s / 10) + 20 * k, i = 5 + 12 * k;
      if (j + 1 >= bed) continue;
      for (int dj = 0; dj < 2; ++dj)
        for (int di = 0; di < 2; ++di)
          snaps[std::size_t(s)].eps[std::size_t((j + dj) * nx + i + di)] = 0.9;
    }
  const auto r = classify_regime(snaps);
  CHECK(r.bubbling);
  CHECK(r.rising_tracks >= r.chance_tracks + 2);
  // (Their speed is not asserted: random voids that touch a rising one shift its centroid; the
  // first test above checks the speed of clean bubbles.)
}
