#pragma once
// When the lagged pressure solver (PressureSolverKind::lagged_cholesky) renews its factor.
//
// A cycle starts with a factorisation (cost F, in CG iterations, plus one direct solve, about
// one iteration) and goes on with lagged solves of k_2, k_3, ... iterations. Its mean cost per
// step after n steps is g(n) = (F + 1 + sum_{i=2..n} k_i) / n. For iteration counts that do not
// fall as the factor ages, the mean is least where the next step would cost more than the mean
// so far, k_{n+1} > g(n) (the renewal rule of replacement theory: renew when the marginal cost
// exceeds the average cost). The next count is predicted by the last one: renew at step n + 1
// where k_n n > F + 1 + sum_{i=2..n} k_i. A factor whose solves take the same number k <= F + 1
// of iterations is therefore kept; one whose solves grow is renewed once the growth has cost a
// factorisation. (The step after a factorisation always iterates, so where every k_2 > F + 1 a
// factorisation per step would be cheaper; the rule then renews every other step. The next
// count is predicted by the last: a count that jitters renews on a spike, early.) The rule
// reads iteration counts only, never clocks: a run's bits do not depend on the machine's speed.
//
// F from the row-block factor's micro-benchmark on this project's machine (one thread,
// 2026-12-23; a 5-point matrix of nx x 100 cells): factorise / (float preconditioner sweep +
// stencil product) = 6.9, 14.1, 20.5, 26.4, 34.0 and 40.0 at nx = 8, 16, 24, 36, 48, 64
// (dense nx^3 per row against nx^2 per row), taken as F = 2 + 2 nx / 3 (within 20 % of each).
// The sparse factor beyond max_row_block_cells (Eigen's SimplicialLLT) took about as many of its
// own iterations at 36 x 100 (2.3 ms against 0.09 ms + the product); it is not fitted on its
// own grids (nx > 64), where its cost grows otherwise than nx^3 per row: there the model is a
// guess, which moves only the cost of a run, not its accuracy (the CG's tolerance is the same).
//
// Two bounds keep the rule safe: a factor at most lagged_max_age steps old, and a solve that
// has not converged in lagged_max_iterations iterations refactorises at once (FluidSolver).

#include <cstdint>

namespace fluidbed::cfd {

/// The oldest factor kept, in fluid steps [-]: a bound, not the rule (the rule above renews
/// first wherever the iterations grow).
inline constexpr std::int64_t lagged_max_age = 256;
/// A lagged solve that has not converged in this many iterations gives up; the step then
/// factorises its own matrix [-].
inline constexpr int lagged_max_iterations = 20;
/// F = lagged_factor_cost_base + lagged_factor_cost_per_cell nx: a factorisation's cost in CG
/// iterations (fit above) [-].
inline constexpr double lagged_factor_cost_base = 2.0;
inline constexpr double lagged_factor_cost_per_cell = 2.0 / 3.0;

/// F for a grid of nx cells per row [CG iterations].
constexpr double lagged_factor_cost(int nx) {
  return lagged_factor_cost_base + lagged_factor_cost_per_cell * nx;
}

/// Whether the next step renews the factor. age: steps solved with the factor, its own
/// factorising step included (>= 1); last_iterations: the last lagged solve's iterations (0
/// where the last step factorised); iterations_since: the sum of the lagged solves' iterations
/// since the factorisation; factor_cost: lagged_factor_cost(nx).
constexpr bool lagged_factor_stale(std::int64_t age, std::int32_t last_iterations,
                                   std::int64_t iterations_since, double factor_cost) {
  if (age >= lagged_max_age) return true;
  const double direct_solve = 1.0;  // the factorising step's own solve [CG iterations]
  return double(last_iterations) * double(age) >
         factor_cost + direct_solve + double(iterations_since);
}

}  // namespace fluidbed::cfd
