#pragma once
// Verdicts over realisations. A DEM-CFD bed is chaotic: runs that differ only in
// particles.seed (or in the last bit of any operation) are draws of one random process, and a
// record's value scatters by the seeds' spread. A record is judged here by the confidence
// interval of its mean over n realisations, not by one draw:
//
//   d_k   the deviation of realisation k from its theory: (m_k - t_k)/|t_k| for a relative
//         record, m_k - t_k for an absolute one, m_k - bound_k for a one-sided upper bound
//         (each realisation has its own theory: the PBM at its own packed voidage);
//   mean  d = sum d_k / n,  s^2 = sum (d_k - d)^2 / (n - 1);
//   CI    d +- t_{1-(1-c)/2, n-1} s / sqrt(n)        (Student's t, confidence c, default 95 %);
//   pass  where the interval lies inside the acceptance (|d| <= tol; d < 0 for a bound), fail
//         where it lies wholly outside, undecided where it straddles a limit: then the n at
//         which the interval, at the measured spread, would clear that limit.
//
// One realisation (n = 1) has no interval: its verdict is its own pass or fail, labelled as
// one realisation. Pure functions (GSL's t quantile); tests: verify_tests/test_ensemble.cpp.
#include <span>

namespace fluidbed::verification {

/// The p-quantile of Student's t with `dof` degrees of freedom (P(T <= t) = p). Throws
/// std::invalid_argument unless dof >= 1 and 0 < p < 1.
double student_t_quantile(double p, int dof);

struct EnsembleStats {
  int n = 0;
  double mean = 0;
  double sd = 0;          ///< sample standard deviation (divisor n - 1); 0 for n = 1
  double half_width = 0;  ///< t_{1-(1-c)/2, n-1} sd / sqrt(n); +inf for n = 1
  double confidence = 0;  ///< c
};

/// n, mean, sd and the half-width of the mean's confidence interval at `confidence` (in
/// (0, 1)). Throws std::invalid_argument for no values or a non-finite one.
EnsembleStats ensemble_stats(std::span<const double> values, double confidence = 0.95);

enum class Verdict { pass, fail, undecided };
const char* verdict_name(Verdict v);  ///< "pass", "fail", "undecided"

/// How a record passes on its deviation d: |d| <= tolerance, or d < 0 (an upper bound).
enum class Acceptance { two_sided, upper_bound };

struct EnsembleVerdict {
  EnsembleStats deviation;  ///< the statistics of the deviations d_k
  Verdict verdict = Verdict::undecided;
  /// Undecided: the smallest n at which the interval at the measured sd would clear the limit
  /// it straddles (pass or fail side, whichever the mean is on); -1 where no n up to
  /// max_realisations would (the mean on the limit, or one realisation: no spread known).
  /// Decided: 0.
  int n_to_decide = 0;
};

/// The largest n that n_to_decide reports.
constexpr int max_realisations = 100000;

/// The verdict of a record's realisations from their deviations (see the top of this file).
/// n = 1: the pass or fail of the one value, as a one-realisation run scores it. Throws
/// std::invalid_argument for no deviations, a non-finite one or a negative tolerance.
EnsembleVerdict ensemble_verdict(std::span<const double> deviations, double tolerance,
                                 Acceptance acceptance, double confidence = 0.95);

}  // namespace fluidbed::verification
