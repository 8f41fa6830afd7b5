// The lagged pressure solver's renewal rule (lagged_factor_policy.hpp) against its reference:
// the cycle length that minimises the mean cost per step, found by brute force over every length.
#include "fluidbed/solver/cfd/lagged_factor_policy.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <functional>
#include <vector>

using namespace fluidbed::cfd;

namespace {

/// Mean cost per step of a cycle of n steps: a factorisation (F, plus its direct solve of one
/// iteration) and lagged solves of k(2), ..., k(n) iterations [CG iterations per step].
double mean_cost(int n, double F, const std::function<int(int)>& k) {
  double total = F + 1.0;
  for (int i = 2; i <= n; ++i) total += k(i);
  return total / n;
}

/// The cycle length the rule gives: the first n after which lagged_factor_stale says renew.
int rule_cycle(double F, const std::function<int(int)>& k) {
  std::int64_t sum = 0;
  std::int32_t last = 0;
  for (int n = 1;; ++n) {
    if (n > 1) {
      last = k(n);
      sum += last;
    }
    if (lagged_factor_stale(n, last, sum, F)) return n;
  }
}

}  // namespace

TEST_CASE("the lagged factor is renewed within one step of the cheapest cycle", "[cfd][lagged]") {
  // Iterations growing linearly with the factor's age, k(i) = k0 + floor((i - 2) / every): the
  // mean cost g(n) falls, then rises; its minimum over n (brute force to 256) is the reference.
  // The rule sees k(n) only, not k(n + 1), so it may renew one step late; never early.
  for (double F : {lagged_factor_cost(8), lagged_factor_cost(36), lagged_factor_cost(64)})
    for (int k0 : {1, 4, 6})
      for (int every : {1, 2, 5, 9}) {
        const auto k = [&](int i) { return k0 + (i - 2) / every; };
        int best = 1;
        for (int n = 2; n <= int(lagged_max_age); ++n)
          if (mean_cost(n, F, k) < mean_cost(best, F, k)) best = n;
        const int n = rule_cycle(F, k);
        INFO("F " << F << " k0 " << k0 << " every " << every << ": best " << best << ", rule " << n);
        CHECK(n >= best);
        CHECK(n <= best + 1);
      }
}

TEST_CASE("a factor whose solves keep their iteration count is kept to the age bound",
          "[cfd][lagged]") {
  // Constant iterations: the mean cost falls with every step, so only lagged_max_age renews.
  for (int k : {1, 4, 5, 12})
    CHECK(rule_cycle(lagged_factor_cost(36), [k](int) { return k; }) == lagged_max_age);
  // A hand-worked case, F = 10: iterations 2, 4, 6 after the factorising step.
  // Step 3: 4 * 3 = 12 against 10 + 1 + 6 = 17, kept; step 4: 6 * 4 = 24 against 23, renewed.
  CHECK_FALSE(lagged_factor_stale(3, 4, 6, 10.0));
  CHECK(lagged_factor_stale(4, 6, 12, 10.0));
  // The step that factorised (no lagged solve yet) never asks for a renewal.
  CHECK_FALSE(lagged_factor_stale(1, 0, 0, 0.0));
}

TEST_CASE("a factorisation costs more CG iterations on wider grids", "[cfd][lagged]") {
  // The fit of the micro-benchmark (lagged_factor_policy.hpp): factorise / (sweep + product) =
  // 6.9, 26.4, 40.0 at nx = 8, 36, 64; the model within 20 % of each.
  CHECK(lagged_factor_cost(8) == Approx(6.9).epsilon(0.2));
  CHECK(lagged_factor_cost(36) == Approx(26.4).epsilon(0.2));
  CHECK(lagged_factor_cost(64) == Approx(40.0).epsilon(0.2));
}
