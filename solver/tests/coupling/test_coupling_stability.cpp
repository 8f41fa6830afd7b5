// The lagged coupling's stability bound (coupling_stability.hpp): closed forms where Eq. (C1)
// has them, and the bisected a* against the recurrence's own roots.
#include "fluidbed/solver/coupling/coupling_stability.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

using namespace fluidbed::coupling;

TEST_CASE("coupling limit: closed forms of Eq. (C1)", "[coupling-stability]") {
  // eps = 1: c = 0, z = 1 - a: the explicit drag's own limit a* = 2 (exact).
  CHECK(lagged_coupling_limit(1.0, 0.0) == Approx(2.0).epsilon(1e-10));
  CHECK(lagged_coupling_limit(1.0, 0.8) == Approx(2.0).epsilon(1e-10));
  // No added mass (rho_f / rho_p = 0): a quadratic, Jury's conditions give
  // a* = min(2 eps, 2 eps^2 / (1 - eps)) (the pressure's response to the solid flux).
  struct Row { double eps, a_star; };
  for (const Row r : {Row{0.25, 2 * 0.0625 / 0.75}, Row{0.4, 2 * 0.16 / 0.6}, Row{0.5, 1.0},
                      Row{0.6, 1.2}, Row{0.9, 1.8}}) {
    INFO("eps = " << r.eps);
    CHECK(lagged_coupling_limit(r.eps, 0.0) == Approx(r.a_star).epsilon(1e-9));
  }
  // Added mass alone unstable where M = c rho_f / rho_p >= 2 (|b0| = M/2 >= 1): no interval.
  CHECK(lagged_coupling_limit(0.25, 0.7) == 0.0);  // c = 3, M = 2.1
  CHECK(lagged_coupling_limit(0.4, 0.8) > 0.0);    // c = 1.5, M = 1.2
}

TEST_CASE("coupling limit: a* separates decaying from growing modes", "[coupling-stability]") {
  // Reference: the largest root of Eq. (C1)'s cubic (companion matrix), independent of the
  // Jury test the bisection uses: below 1 at 0.999 a*, above 1 at 1.001 a*.
  for (double ratio : {0.0, 0.0012, 0.04, 0.4, 0.833})
    for (double eps : {0.3, 0.36, 0.42, 0.5, 0.7, 0.95}) {
      const double a_star = lagged_coupling_limit(eps, ratio);
      INFO("eps = " << eps << ", rho_f/rho_p = " << ratio << ", a* = " << a_star);
      if (a_star == 0.0) {
        CHECK(lagged_coupling_growth(1e-6, eps, ratio) > 1.0);
        continue;
      }
      CHECK(lagged_coupling_growth(0.999 * a_star, eps, ratio) < 1.0);
      if (a_star < 2.0) CHECK(lagged_coupling_growth(1.001 * a_star, eps, ratio) > 1.0);
      // The stable range starts at 0: every smaller interval is stable too.
      for (double f : {0.01, 0.1, 0.5, 0.9}) CHECK(lagged_coupling_growth(f * a_star, eps, ratio) < 1.0);
    }
  // The paper's systems at their packed voidage (water-glass 0.43, alumina-air 0.46): the
  // values the README's derivation quotes, to the digits given.
  CHECK(lagged_coupling_limit(0.4, 0.0) == Approx(0.533).epsilon(1e-3));
  CHECK(lagged_coupling_limit(0.4, 0.4) == Approx(0.351).epsilon(2e-3));
  CHECK(lagged_coupling_limit(0.4, 1 / 1.2) == Approx(0.1831).epsilon(2e-3));
}

TEST_CASE("coupling limit table: never above a*, close below it", "[coupling-stability]") {
  for (double ratio : {0.0012, 0.4, 0.833}) {
    const CouplingLimitTable table(ratio);
    for (double eps = 0.26; eps <= 1.0; eps += 0.0137) {
      const double exact = lagged_coupling_limit(eps, ratio);
      INFO("eps = " << eps << ", rho_f/rho_p = " << ratio);
      CHECK(table(eps) <= exact);
      // One node (1/1024 in eps) below: within 1 % where a* is not near 0.
      if (exact > 0.05) CHECK(table(eps) >= 0.99 * exact);
    }
    CHECK(table(1.0) == Approx(2.0).epsilon(1e-9));
    CHECK(table(0.0) == 0.0);
  }
}

TEST_CASE("coupling limit: inputs outside their ranges are refused", "[coupling-stability]") {
  CHECK_THROWS_AS(lagged_coupling_limit(0.0, 0.4), std::invalid_argument);
  CHECK_THROWS_AS(lagged_coupling_limit(1.2, 0.4), std::invalid_argument);
  CHECK_THROWS_AS(lagged_coupling_limit(0.5, -0.1), std::invalid_argument);
  CHECK_THROWS_WITH(lagged_coupling_limit(std::nan(""), 0.4), Catch::Contains("(0, 1]"));
}
