// det_math: exp, log and pow of plain arithmetic against long-double libm, in ulps of the double
// result (a faithful result is within 1 ulp of the exact value; libm's long double is exact to
// ~1e-19 relative, 2000 times finer than a double's ulp).
#include "fluidbed/theory/det_math.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

using namespace fluidbed::theory::det;

namespace {
// |got - exact| in ulps of the double nearest the exact value.
double ulps(double got, long double exact) {
  const double r = std::fabs(static_cast<double>(exact));
  double ulp = std::nextafter(r, std::numeric_limits<double>::infinity()) - r;
  if (!(ulp > 0)) ulp = std::numeric_limits<double>::denorm_min();
  return static_cast<double>(std::fabs(static_cast<long double>(got) - exact) / ulp);
}
}  // namespace

TEST_CASE("det_math: exp within 1 ulp, log within 0.75 ulp, pow within 32 ulp", "[det_math]") {
  // Bounds: the header's stated accuracy (measured on 2e6 points when it was written: 0.954,
  // 0.741 and 29.2 ulp).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst_exp = 0, worst_log = 0, worst_pow = 0, worst_sub = 0;
  for (int k = 0; k < 200000; ++k) {
    const double x = -745.0 + 1454.7 * u(rng);  // the whole finite range of e^x
    worst_exp = std::max(worst_exp, ulps(det_exp(x), std::exp(static_cast<long double>(x))));
    const double xs = -708.0 - 37.0 * u(rng);  // subnormal results
    worst_sub = std::max(worst_sub, ulps(det_exp(xs), std::exp(static_cast<long double>(xs))));
    const double y = std::exp(-700.0 + 1400.0 * u(rng));  // log over the normal range
    worst_log = std::max(worst_log, ulps(det_log(y), std::log(static_cast<long double>(y))));
    const double y1 = 1.0 + (u(rng) - 0.5) * 1e-3;  // near 1, where log is smallest
    worst_log = std::max(worst_log, ulps(det_log(y1), std::log(static_cast<long double>(y1))));
    const double eps = 1e-3 + (1.0 - 1e-3) * u(rng), chi = 3.0 + 0.7 * u(rng);  // eps^-chi
    worst_pow = std::max(worst_pow, ulps(det_pow(eps, -chi), std::pow(static_cast<long double>(eps),
                                                                       -static_cast<long double>(chi))));
  }
  INFO("exp " << worst_exp << " (subnormal " << worst_sub << "), log " << worst_log << ", pow " << worst_pow);
  CHECK(worst_exp < 1.0);
  CHECK(worst_sub < 1.0);
  CHECK(worst_log < 0.75);
  CHECK(worst_pow < 32.0);
  CHECK(worst_exp > 0.5);  // the bound is not slack: a correctly rounded exp would be below 0.5
}

TEST_CASE("det_math: the ends of the ranges and the special values", "[det_math]") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(det_exp(0.0) == 1.0);
  CHECK(det_log(1.0) == 0.0);
  CHECK(det_exp(-746.0) == 0.0);
  CHECK(det_exp(-745.0) == std::numeric_limits<double>::denorm_min());  // e^-745 = 4.9e-324
  CHECK(det_exp(710.0) == inf);
  CHECK(det_exp(709.7) == Approx(std::exp(709.7)).epsilon(1e-15));
  CHECK(std::isnan(det_exp(std::nan(""))));
  CHECK(det_log(0.0) == -inf);
  CHECK(std::isnan(det_log(-1.0)));
  CHECK(std::isnan(det_log(std::nan(""))));
  CHECK(det_log(inf) == inf);
  CHECK(det_log(std::numeric_limits<double>::denorm_min()) == Approx(std::log(4.9406564584124654e-324)).epsilon(1e-16));
  CHECK(det_log(std::numeric_limits<double>::max()) == Approx(709.782712893384).epsilon(1e-15));
  CHECK(det_pow(0.5, -2.0) == Approx(4.0).epsilon(1e-15));
}
