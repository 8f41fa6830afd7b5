// The exchange's closure loop (ClosureExchange::coefficients_block) is cloned for AVX-512, AVX2 and
// the portable x86-64 set. Di Felice on det_math must give the same bits in each: the same loop is
// compiled here for each instruction set (this file is built with the solver's -ffp-contract=off)
// and run where the CPU has it, on eps and Re over the closure's range and beyond.
#include "fluidbed/theory/closures/difelice.hpp"
#include "fluidbed/theory/material.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using fluidbed::theory::DiFelice;

namespace {
#define FLUIDBED_F_LOOP                                                         \
  for (std::size_t k = 0; k < n; ++k) out[k] = c.F(eps[k], Re[k]);

void loop_default(const DiFelice& c, const double* eps, const double* Re, double* out, std::size_t n) {
  FLUIDBED_F_LOOP
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target("avx2"))) void loop_avx2(const DiFelice& c, const double* eps, const double* Re,
                                               double* out, std::size_t n) {
  FLUIDBED_F_LOOP
}
__attribute__((target("avx512f"))) void loop_avx512(const DiFelice& c, const double* eps,
                                                    const double* Re, double* out, std::size_t n) {
  FLUIDBED_F_LOOP
}
#endif
int bit_mismatches(const std::vector<double>& a, const std::vector<double>& b) {
  int m = 0;
  for (std::size_t k = 0; k < a.size(); ++k) m += std::memcmp(&a[k], &b[k], sizeof(double)) != 0;
  return m;
}
}  // namespace

TEST_CASE("Di Felice on det_math: every instruction-set clone gives the portable bits", "[exchange][clones]") {
  const DiFelice c(fluidbed::theory::Material{});
  const std::size_t n = 100000;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> eps(n), Re(n), f0(n), f1(n, 0.0), f2(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    eps[k] = 0.05 + 0.95 * u(rng);
    Re[k] = std::pow(10.0, -8.0 + 12.0 * u(rng));  // creeping flow to 1e4
  }
  Re[0] = 0.0;    // the Re -> 0 limit
  eps[1] = 1.0;   // a lone particle
  loop_default(c, eps.data(), Re.data(), f0.data(), n);
  // Reference for the values themselves: libm's pow, exp and log10 (the closure before det_math).
  double worst = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double chi = Re[k] > 0 ? 3.7 - 0.65 * std::exp(-0.5 * std::pow(1.5 - std::log10(Re[k]), 2)) : 3.7;
    const double s = 0.63 * std::sqrt(Re[k]) + 4.8;
    worst = std::max(worst, std::abs(f0[k] / (s * s / 24.0 * std::pow(eps[k], -chi)) - 1.0));
  }
  INFO("largest relative difference from libm: " << worst);
  CHECK(worst < 1e-14);  // det_math's pow: 6.5e-15 at eps = 1e-3 (det_math.hpp), less here
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  int ran = 0;
  if (__builtin_cpu_supports("avx2")) {
    loop_avx2(c, eps.data(), Re.data(), f1.data(), n);
    CHECK(bit_mismatches(f0, f1) == 0);
    ++ran;
  }
  if (__builtin_cpu_supports("avx512f")) {
    loop_avx512(c, eps.data(), Re.data(), f2.data(), n);
    CHECK(bit_mismatches(f0, f2) == 0);
    ++ran;
  }
  WARN("instruction-set clones compared on this CPU: " << ran);
#endif
}
