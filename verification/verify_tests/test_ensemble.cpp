// Verdicts over realisations (ensemble.hpp) on synthetic deviations with hand-computed answers.
// References: Student's t quantiles from the standard tables (e.g. NIST/SEMATECH e-Handbook,
// 1.3.6.7.2: t_0.975 = 12.706 (1 dof), 2.776 (4), 2.365 (7), 2.262 (9)).
#include "fluidbed/verification/ensemble.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace v = fluidbed::verification;
using Approx = Catch::Detail::Approx;

TEST_CASE("ensemble: Student's t quantiles against the tables", "[ensemble]") {
  struct Row { int dof; double t; };
  for (const Row r : {Row{1, 12.7062}, Row{4, 2.77645}, Row{7, 2.36462}, Row{9, 2.26216},
                      Row{30, 2.04227}})
    CHECK(v::student_t_quantile(0.975, r.dof) == Approx(r.t).epsilon(1e-5));
  CHECK(v::student_t_quantile(0.5, 3) == Approx(0.0).margin(1e-12));
  CHECK_THROWS_AS(v::student_t_quantile(0.975, 0), std::invalid_argument);
  CHECK_THROWS_AS(v::student_t_quantile(1.0, 4), std::invalid_argument);
}

TEST_CASE("ensemble: n, mean, sd and the 95 % half-width", "[ensemble]") {
  const std::vector<double> x{1, 2, 3, 4, 5};
  const auto s = v::ensemble_stats(x);
  CHECK(s.n == 5);
  CHECK(s.mean == Approx(3.0));
  CHECK(s.sd == Approx(std::sqrt(2.5)));  // sum of squares 10 over n - 1 = 4
  CHECK(s.half_width == Approx(2.77645 * std::sqrt(2.5) / std::sqrt(5.0)).epsilon(1e-5));
  const auto one = v::ensemble_stats(std::vector<double>{0.3});
  CHECK(one.sd == 0);
  CHECK(std::isinf(one.half_width));
  CHECK_THROWS_AS(v::ensemble_stats(std::vector<double>{}), std::invalid_argument);
  CHECK_THROWS_AS(v::ensemble_stats(std::vector<double>{1, NAN}), std::invalid_argument);
  CHECK_THROWS_AS(v::ensemble_stats(x, 1.0), std::invalid_argument);
}

TEST_CASE("ensemble: the verdict from the interval, with the n that would decide it",
          "[ensemble]") {
  const double tol = 0.02;
  const auto two = v::Acceptance::two_sided;
  // mean 0.01, sd 0.00158, half-width 0.00196: inside [-0.02, 0.02].
  auto r = v::ensemble_verdict(std::vector<double>{0.01, 0.012, 0.008, 0.011, 0.009}, tol, two);
  CHECK(r.verdict == v::Verdict::pass);
  CHECK(r.n_to_decide == 0);
  // mean 0.055 +- 0.012: wholly outside.
  r = v::ensemble_verdict(std::vector<double>{0.05, 0.06, 0.055}, tol, two);
  CHECK(r.verdict == v::Verdict::fail);
  CHECK(r.verdict == v::ensemble_verdict(std::vector<double>{-0.05, -0.06, -0.055}, tol, two).verdict);
  // mean 0.017, sd sqrt(17e-6) = 0.00412, half-width 0.00512 > 0.003 from the limit: undecided.
  // t_{0.975, n-1} / sqrt(n) < 0.003 / 0.00412 = 0.7276 first at n = 10 (2.262 / 3.162 =
  // 0.7154; n = 9: 2.306 / 3 = 0.7687).
  r = v::ensemble_verdict(std::vector<double>{0.012, 0.014, 0.017, 0.020, 0.022}, tol, two);
  CHECK(r.verdict == v::Verdict::undecided);
  CHECK(r.deviation.sd == Approx(std::sqrt(17e-6)));
  CHECK(r.n_to_decide == 10);
  // The mean on the limit: no n decides it.
  r = v::ensemble_verdict(std::vector<double>{0.018, 0.022, 0.02, 0.019, 0.021}, tol, two);
  CHECK(r.verdict == v::Verdict::undecided);
  CHECK(r.n_to_decide == -1);
  // Identical realisations: decided as one.
  CHECK(v::ensemble_verdict(std::vector<double>{0.03, 0.03}, tol, two).verdict ==
        v::Verdict::fail);
  // One realisation: its own pass or fail.
  CHECK(v::ensemble_verdict(std::vector<double>{0.019}, tol, two).verdict == v::Verdict::pass);
  CHECK(v::ensemble_verdict(std::vector<double>{-0.021}, tol, two).verdict == v::Verdict::fail);
  // An upper bound: d = measured - bound must be < 0.
  const auto up = v::Acceptance::upper_bound;
  CHECK(v::ensemble_verdict(std::vector<double>{-0.1, -0.2, -0.15}, 0, up).verdict ==
        v::Verdict::pass);
  CHECK(v::ensemble_verdict(std::vector<double>{0.1, 0.2, 0.15}, 0, up).verdict ==
        v::Verdict::fail);
  CHECK(v::ensemble_verdict(std::vector<double>{0.1, -0.1}, 0, up).verdict ==
        v::Verdict::undecided);
  CHECK(v::ensemble_verdict(std::vector<double>{0.0}, 0, up).verdict == v::Verdict::fail);
  CHECK_THROWS_AS(v::ensemble_verdict(std::vector<double>{0.1}, -1, two), std::invalid_argument);
}
