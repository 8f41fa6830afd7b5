#pragma once
// exp and log of plain arithmetic: no library call and no branch, so a loop that calls them
// vectorises, and every instruction set gives the same bits (built with -ffp-contract=off: no
// fused multiply-add; the operations are IEEE-754 +, -, *, / in a fixed order).
//
// det_exp(x):  x = k ln2 + r, |r| <= ln2/2 (Cody-Waite, ln2 in two parts), e^r = 1 + r + r^2 q(r)
//              with q the Taylor series to r^13 (truncation < 1e-17 relative), times 2^k built in
//              the exponent bits (two factors, so that subnormal results round once).
//              Faithful: within 0.96 ulp of e^x over [-745, 709.7] (theory test "det_math");
//              0 below -745.13, +inf above 709.78, NaN for NaN.
// det_log(x):  x = m 2^e, m in [sqrt(1/2), sqrt(2)) from the bits (subnormals scaled by 2^54
//              first), log m = f - h + s (h + R), f = m - 1, s = f/(2 + f), h = f^2/2, R the
//              series of 2 atanh(s) to s^21 (truncation < 1e-17). Within 0.75 ulp; -inf at 0,
//              NaN below 0 and for NaN, +inf at +inf.
// det_pow(x, y) = det_exp(y det_log(x)) for x > 0: the argument's rounding is multiplied by
//              |y log x|, so its error grows with it: within 32 ulp (29.2 measured, 6.5e-15
//              relative) for eps^-chi, eps in [1e-3, 1], chi in [3, 3.7]. Off the closures'
//              domain it departs from std::pow: pow(0, 0), pow(1, inf), pow(inf, 0) give NaN.
// References: W. J. Cody and W. Waite, Software Manual for the Elementary Functions (1980),
// ch. 5-6 (argument reduction); fdlibm e_exp.c and e_log.c (the same reductions).
#include <bit>
#include <cstdint>
#include <limits>

namespace fluidbed::theory::det {

namespace detail {
constexpr double ln2_hi = 6.93147180369123816490e-01;  // fdlibm: ln2 with its low 32 bits zero
constexpr double ln2_lo = 1.90821492927058770002e-10;  // ln2 - ln2_hi
constexpr double log2e = 1.44269504088896338700e+00;
constexpr double round_shift = 6755399441055744.0;       // 1.5 * 2^52: x + it rounds x to an integer
constexpr double exp_max = 709.782712893383973096;       // log(DBL_MAX)
constexpr double exp_min = -745.1332191019411;           // below: e^x rounds to 0
constexpr double sqrt_half = 0.70710678118654752440;
constexpr double two_54 = 18014398509481984.0;

inline double select(bool c, double a, double b) noexcept { return c ? a : b; }
}  // namespace detail

/// 2^k for an integral k in [-1022, 1023], from the exponent bits (k + 1.5 2^52 holds k in its
/// low mantissa bits; integer add and shift only, which vectorise on AVX2 too).
inline double pow2i(double k) noexcept {
  const std::uint64_t k_bits = std::bit_cast<std::uint64_t>(k + detail::round_shift) -
                               std::bit_cast<std::uint64_t>(detail::round_shift);
  return std::bit_cast<double>((k_bits + 1023) << 52);
}

/// e^x, branch-free (see the file comment for its accuracy).
inline double det_exp(double x) noexcept {
  using namespace detail;
  // Clamp so that k stays within [-1077, 1025]; the ends are set below.
  const double xc = x < -746.0 ? -746.0 : (x > 710.0 ? 710.0 : x);
  const double kd = (xc * log2e + round_shift) - round_shift;  // nearest integer to x / ln2
  const double r = (xc - kd * ln2_hi) - kd * ln2_lo;            // |r| <= ln2/2 (+ tiny)
  // e^r = 1 + (r + r^2 q(r)), q the Taylor series from 1/2 to r^11/13!, Horner; the 1 added
  // last keeps the rounding of the small part below half an ulp of the result.
  double q = 1.0 / 6227020800.0;  // 1/13!
  q = q * r + 1.0 / 479001600.0;
  q = q * r + 1.0 / 39916800.0;
  q = q * r + 1.0 / 3628800.0;
  q = q * r + 1.0 / 362880.0;
  q = q * r + 1.0 / 40320.0;
  q = q * r + 1.0 / 5040.0;
  q = q * r + 1.0 / 720.0;
  q = q * r + 1.0 / 120.0;
  q = q * r + 1.0 / 24.0;
  q = q * r + 1.0 / 6.0;
  q = q * r + 0.5;
  const double p = 1.0 + (r + (r * r) * q);
  // 2^k as two normal factors (k1 + k2 = k), so that results in the subnormals round once, there.
  const double k1 = (0.5 * kd + round_shift) - round_shift, k2 = kd - k1;  // integers
  double y = (p * pow2i(k1)) * pow2i(k2);
  y = select(x < exp_min, 0.0, y);
  y = select(x > exp_max, std::numeric_limits<double>::infinity(), y);
  y = select(x != x, x, y);
  return y;
}

/// Natural logarithm, branch-free (see the file comment for its accuracy).
inline double det_log(double x) noexcept {
  using namespace detail;
  const bool subnormal = x < std::numeric_limits<double>::min();
  const double xs = select(subnormal, x * two_54, x);
  const auto bits = std::bit_cast<std::uint64_t>(xs);
  // The biased exponent field as a double, without an integer conversion: 2^52 + field - 2^52.
  const double field = std::bit_cast<double>(((bits >> 52) & 0x7ff) | 0x4330000000000000ULL) - 4503599627370496.0;
  double m = std::bit_cast<double>((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);  // [1, 2)
  const bool high = m >= 2.0 * sqrt_half;  // m in [sqrt 2, 2): halve it, e + 1
  m = select(high, 0.5 * m, m);
  // log(1 + f) = f - h + s (h + R), f = m - 1 (exact), s = f / (2 + f), h = f^2 / 2 and
  // R = sum_k 2 s^2k / (2k + 1) to s^20 (fdlibm's arrangement of 2 atanh(s)).
  const double f = m - 1.0;
  const double s = f / (2.0 + f), z = s * s, h = 0.5 * f * f;
  double R = 2.0 / 21.0;
  R = R * z + 2.0 / 19.0;
  R = R * z + 2.0 / 17.0;
  R = R * z + 2.0 / 15.0;
  R = R * z + 2.0 / 13.0;
  R = R * z + 2.0 / 11.0;
  R = R * z + 2.0 / 9.0;
  R = R * z + 2.0 / 7.0;
  R = R * z + 2.0 / 5.0;
  R = R * z + 2.0 / 3.0;
  R = R * z;
  const double ed = field - 1023.0 + select(high, 1.0, 0.0) - select(subnormal, 54.0, 0.0);
  double y = ed * ln2_hi - ((h - (s * (h + R) + ed * ln2_lo)) - f);
  y = select(x == 0.0, -std::numeric_limits<double>::infinity(), y);
  y = select(x < 0.0, std::numeric_limits<double>::quiet_NaN(), y);
  y = select(x == std::numeric_limits<double>::infinity(), x, y);
  y = select(x != x, x, y);
  return y;
}

/// x^y = e^(y log x) for x > 0 (0 -> 0 or +inf by the sign of y, as e^(y (-inf))).
inline double det_pow(double x, double y) noexcept { return det_exp(y * det_log(x)); }

}  // namespace fluidbed::theory::det
