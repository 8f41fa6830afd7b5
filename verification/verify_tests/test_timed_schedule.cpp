// fill_time and timed_to_bed (suites.hpp): a case's windows start after its bed has filled the
// state they score, timed by the PBM of the run's closure. Reference: Eq. (7) (dH/dt = u2 - u1
// until the new state fills the bed) and the conservation of the particle volume,
// H (1 - eps) = const; the numbers below are exact arithmetic on those.
#include "fluidbed/theory/pbm.hpp"
#include "fluidbed/verification/suites.hpp"

#include <catch2/catch.hpp>

#include <cmath>

namespace v = fluidbed::verification;
namespace th = fluidbed::theory;

namespace {

// Table 2's alumina in air (spec README item 1) and a packed voidage of the quick suite's bed.
th::Material alumina() { return th::Material{70e-6, 1000.0, 1.205, 1.8e-5}; }
constexpr double eps_packed = 0.4589, H_packed = 3.79e-3;

v::CaseSpec regime(double U) {
  v::CaseSpec c;
  c.kind = v::Kind::regime;
  c.U = U;
  c.duration = 0.25;
  c.snapshot_from = 0.1;
  c.snapshot_interval = 2e-3;
  return c;
}

}  // namespace

TEST_CASE("fill_time: the rise of Eq. (7) over the height the particle volume allows",
          "[schedule]") {
  // H (1 - eps) conserved: 0.01 x 0.55 / 0.45 = 0.012222 m, dH = 2.2222 mm at 1 mm/s.
  CHECK(v::fill_time(0.01, 0.45, 0.55, 1e-3, 2e-3) == Approx(2.0 / 0.9).epsilon(1e-12));
  // The step back down: the expanded bed falls by the same 2.2222 mm at -1 mm/s.
  CHECK(v::fill_time(0.01 * 0.55 / 0.45, 0.55, 0.45, 2e-3, 1e-3) ==
        Approx(2.0 / 0.9).epsilon(1e-12));
}

TEST_CASE("timed_to_bed: a regime's window starts after the fill, keeps its length and its "
          "place among the samples", "[schedule]") {
  const th::ParticleBed bed(alumina(), "beetstra", eps_packed);
  const v::CaseSpec c = regime(5e-3);
  const v::CaseSpec t = v::timed_to_bed(c, bed, H_packed, eps_packed);
  const double t_fill = v::fill_time(H_packed, eps_packed, bed.eps_eq(5e-3), bed.u_mf(), 5e-3);
  // Beetstra's PBM expands this bed to 0.543 at 5 mm/s from u_mf = 2.6 mm/s: ~0.29 s of fill.
  CHECK(t_fill == Approx(0.29).epsilon(0.05));
  CHECK(t.snapshot_from >= c.fill_margin * t_fill);
  CHECK(t.snapshot_from < c.fill_margin * t_fill + c.snapshot_interval);
  CHECK(t.duration - t.snapshot_from == Approx(c.duration - c.snapshot_from).epsilon(1e-12));
  const double steps = (t.snapshot_from - c.snapshot_from) / c.snapshot_interval;
  CHECK(steps == Approx(std::round(steps)).margin(1e-9));

  SECTION("a window already after the fill, no margin, or another kind: unchanged") {
    v::CaseSpec late = c;
    late.snapshot_from = 1.0;
    late.duration = 1.5;
    CHECK(v::timed_to_bed(late, bed, H_packed, eps_packed).snapshot_from == 1.0);
    v::CaseSpec as_written = c;
    as_written.fill_margin = 0;
    CHECK(v::timed_to_bed(as_written, bed, H_packed, eps_packed).snapshot_from == c.snapshot_from);
    v::CaseSpec curve = c;
    curve.kind = v::Kind::fluidization_curve;
    CHECK(v::timed_to_bed(curve, bed, H_packed, eps_packed).duration == c.duration);
  }
  SECTION("below u_mf the bed stays packed: nothing to fill") {
    CHECK(v::timed_to_bed(regime(2e-3), bed, H_packed, eps_packed).snapshot_from == 0.1);
  }
}

TEST_CASE("timed_to_bed: a column's step waits for the first fill, its end for the second",
          "[schedule]") {
  const th::ParticleBed bed(alumina(), "beetstra", eps_packed);
  v::CaseSpec c;
  c.kind = v::Kind::column;
  c.u1 = 5e-3;
  c.u2 = 4e-3;  // a step down from steady
  c.t_step = 0.1;
  c.duration = 0.2;
  c.steady_window = 0.05;
  c.sample_interval = 1e-3;
  const v::CaseSpec t = v::timed_to_bed(c, bed, H_packed, eps_packed);
  const double eps1 = bed.eps_eq(c.u1), eps2 = bed.eps_eq(c.u2);
  const double fill1 = v::fill_time(H_packed, eps_packed, eps1, bed.u_mf(), c.u1);
  const double H1 = H_packed * (1 - eps_packed) / (1 - eps1);
  const double fill2 = v::fill_time(H1, eps1, eps2, c.u1, c.u2);
  CHECK(fill2 > 0);
  CHECK(t.t_step >= c.fill_margin * fill1 + c.steady_window);
  CHECK(t.t_step < c.fill_margin * fill1 + c.steady_window + c.sample_interval);
  CHECK(t.duration >= t.t_step + c.fill_margin * fill2 + c.steady_window);
  CHECK(t.duration < t.t_step + c.fill_margin * fill2 + c.steady_window + c.sample_interval);
}

TEST_CASE("timed_to_bed: a curve's falling levels wait for the bed to pack again",
          "[schedule]") {
  const th::ParticleBed bed(alumina(), "beetstra", eps_packed);
  v::CaseSpec c;
  c.kind = v::Kind::fluidization_curve;
  c.curve_up = {0.4, 0.8, 1.15, 1.3};
  c.curve_down = {1.15, 0.6, 0.2};
  c.hold = 0.06;
  c.hold_down = 0.01;
  c.window_fraction = 0.5;
  c.sample_interval = 2e-3;
  c.duration = 4 * c.hold + 3 * c.hold_down;
  const v::CaseSpec t = v::timed_to_bed(c, bed, H_packed, eps_packed);
  // The level that re-packs is 1.15 -> 0.6 u_mf: from the suspension at 1.15 u_mf, whose
  // height the particle volume gives, onto the packed bed.
  const double u_mf = bed.U_eq(eps_packed), eps_115 = bed.eps_eq(1.15 * u_mf);
  const double H_115 = H_packed * (1 - eps_packed) / (1 - eps_115);
  const double fill = v::fill_time(H_115, eps_115, eps_packed, 1.15 * u_mf, 0.6 * u_mf);
  const double needed = c.fill_margin * fill / (1 - c.window_fraction);
  CHECK(t.hold_down >= needed);
  CHECK(t.hold_down < needed + c.sample_interval);
  CHECK(t.hold == c.hold);
  CHECK(t.duration == Approx(4 * c.hold + 3 * t.hold_down).epsilon(1e-12));
}

TEST_CASE("case parameters: --set case.U_pack and case.t_drop set a plug case's schedule",
          "[schedule]") {
  // The paper suite's rain-down (packs at 0.5 m/s, drops at 0.15 s, runs to 2 s).
  v::CaseSpec rd;
  for (const auto& c : v::suite_cases("paper"))
    if (c.name == "paper-rain-down-1.3") rd = c;
  REQUIRE(rd.U_pack == 0.5);
  const std::size_t scene_sets = rd.sets.size();
  rd.sets.push_back("case.U_pack=0.3");
  rd.sets.push_back("case.t_drop=0.35");
  rd.sets.push_back("fluid.nx=1");
  const v::CaseSpec c = v::with_case_sets(rd);
  CHECK(c.U_pack == 0.3);
  CHECK(c.t_drop == 0.35);
  CHECK(c.sets.size() == scene_sets + 1);  // the scene key stays a scene set
  CHECK(c.sets.back() == "fluid.nx=1");
  REQUIRE(c.case_sets.size() == 2);
  CHECK(c.case_sets.front() == "case.U_pack=0.3");
  // refused: an unknown name, a value off the declared range, a case without a plug
  v::CaseSpec bad = rd;
  bad.sets = {"case.U_pak=0.3"};
  CHECK_THROWS_AS(v::with_case_sets(bad), std::invalid_argument);
  bad.sets = {"case.U_pack=20"};
  CHECK_THROWS_WITH(v::with_case_sets(bad),
                    Catch::Contains("case.U_pack = 20 m/s is outside the allowed range [0.0001, 10]"));
  bad.sets = {"case.U_pack=0.3x"};
  CHECK_THROWS_WITH(v::with_case_sets(bad), Catch::Contains("'0.3x' is not a number"));
  v::CaseSpec column = regime(5e-3);
  column.name = "a-regime";
  column.sets = {"case.t_drop=0.1"};
  CHECK_THROWS_WITH(v::with_case_sets(column), Catch::Contains("has no case.t_drop"));
}
