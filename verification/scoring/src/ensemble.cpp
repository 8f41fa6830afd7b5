// Verdicts over realisations: see ensemble.hpp.
#include "fluidbed/verification/ensemble.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fluidbed::verification {

double student_t_quantile(double p, int dof) {
  if (dof < 1 || !(p > 0 && p < 1))
    throw std::invalid_argument("student_t_quantile: needs dof >= 1 and 0 < p < 1 (dof " +
                                std::to_string(dof) + ", p " + std::to_string(p) + ")");
  return gsl_cdf_tdist_Pinv(p, static_cast<double>(dof));
}

namespace {

void check_confidence(double c) {
  if (!(c > 0 && c < 1))
    throw std::invalid_argument("ensemble: confidence " + std::to_string(c) +
                                " is outside the allowed range (0, 1)");
}

/// Half-width of the mean's interval for n realisations at standard deviation sd.
double half_width_at(int n, double sd, double confidence) {
  if (n < 2) return std::numeric_limits<double>::infinity();
  return student_t_quantile(0.5 + 0.5 * confidence, n - 1) * sd / std::sqrt(double(n));
}

}  // namespace

EnsembleStats ensemble_stats(std::span<const double> values, double confidence) {
  check_confidence(confidence);
  if (values.empty()) throw std::invalid_argument("ensemble_stats: no values");
  EnsembleStats s;
  s.n = static_cast<int>(values.size());
  s.confidence = confidence;
  for (double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("ensemble_stats: a value is not finite");
    s.mean += v;
  }
  s.mean /= s.n;
  if (s.n > 1) {
    double ss = 0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
  }
  s.half_width = half_width_at(s.n, s.sd, confidence);
  return s;
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::pass: return "pass";
    case Verdict::fail: return "fail";
    case Verdict::undecided: return "undecided";
  }
  return "?";
}

EnsembleVerdict ensemble_verdict(std::span<const double> deviations, double tolerance,
                                 Acceptance acceptance, double confidence) {
  if (!(tolerance >= 0))
    throw std::invalid_argument("ensemble_verdict: tolerance " + std::to_string(tolerance) +
                                " must be >= 0");
  EnsembleVerdict v;
  v.deviation = ensemble_stats(deviations, confidence);
  const EnsembleStats& d = v.deviation;
  // The distance of the mean from the limit it is nearest to, and on which side it lies.
  double distance = 0;
  bool inside = false;
  if (acceptance == Acceptance::two_sided) {
    inside = std::abs(d.mean) <= tolerance;
    distance = std::abs(tolerance - std::abs(d.mean));
  } else {
    inside = d.mean < 0;
    distance = std::abs(d.mean);
  }
  if (d.n == 1) {
    v.verdict = inside ? Verdict::pass : Verdict::fail;
    return v;
  }
  if (d.sd == 0 || d.half_width < distance) {  // identical realisations: decided as one
    v.verdict = inside ? Verdict::pass : Verdict::fail;
    return v;
  }
  v.verdict = Verdict::undecided;
  v.n_to_decide = -1;
  if (distance > 0 && d.sd > 0) {
    // The half-width falls monotonically with n; bisect on [n + 1, max_realisations].
    int lo = d.n, hi = max_realisations;
    if (half_width_at(hi, d.sd, confidence) < distance) {
      while (hi - lo > 1) {
        const int mid = lo + (hi - lo) / 2;
        (half_width_at(mid, d.sd, confidence) < distance ? hi : lo) = mid;
      }
      v.n_to_decide = hi;
    }
  }
  return v;
}

}  // namespace fluidbed::verification
