// docs/model.md §2.2, §3: the per-component pieces of an irregular sea written once, as templates
// over the arithmetic type V: double (the scalar reference, sea_kernel.cpp) or a GCC vector of
// doubles (the kernels of sea_kernel.inc, compiled once per instruction set). Only elementwise
// IEEE operations (+, -, *, /, compare, select, integer shifts of the bits) and no FMA, so every
// instantiation gives the same bits lane by lane (private header).
#pragma once

#include <cstdint>

namespace wavebuoy::sea_simd {

// V with every lane c.
template <class V>
[[gnu::always_inline]] inline V splat(double c) {
  return V{} + c;
}

// c ? a : b, lane by lane (a bool for double, a mask vector for the vectors).
template <class C, class V>
[[gnu::always_inline]] inline V select(C c, V a, V b) {
  return c ? a : b;
}

// The integer type of V's bits: std::int64_t for double, the matching vector otherwise.
template <class V>
struct Bits {
  using type = decltype(V{} < V{});  // the mask vector of a comparison
};
template <>
struct Bits<double> {
  using type = std::int64_t;
};

// docs/model.md §3: e^x - 1 for |x| >= 1/4 (the Froude-Krylov closed form's large-argument branch),
// within two ulps over [-64, 64] (tests/unit/test_sea_kernel.cpp) and -1 below. x = n ln 2 + r with
// |r| <= ln 2 / 2 (Cody-Waite: n ln2_hi is exact), e^r - 1 = r + r^2 q(r) by its Taylor series to
// r^13 (truncation below 2e-17 relative) in Estrin's scheme, then 2^n (e^r - 1) + (2^n - 1).
template <class V>
[[gnu::always_inline]] inline V expm1(V x) {
  using M = typename Bits<V>::type;
  constexpr double log2e = 1.4426950408889634074, ln2_hi = 6.93147180369123816490e-01,
                   ln2_lo = 1.90821492927058770002e-10, shifter = 0x1.8p52;
  x = select(x < -64.0, splat<V>(-64.0), x);
  x = select(x > 64.0, splat<V>(64.0), x);
  const V shifted = x * log2e + shifter;  // round(x / ln 2) in the low bits
  const V n = shifted - shifter;
  const M ni = __builtin_bit_cast(M, shifted) - __builtin_bit_cast(std::int64_t, shifter);
  const V two_n = __builtin_bit_cast(V, (ni + 1023) << 52);
  const V r = (x - n * ln2_hi) - n * ln2_lo;
  constexpr double d0 = 1.0 / 2.0, d1 = 1.0 / 6.0, d2 = 1.0 / 24.0, d3 = 1.0 / 120.0,
                   d4 = 1.0 / 720.0, d5 = 1.0 / 5040.0, d6 = 1.0 / 40320.0, d7 = 1.0 / 362880.0,
                   d8 = 1.0 / 3628800.0, d9 = 1.0 / 39916800.0, d10 = 1.0 / 479001600.0,
                   d11 = 1.0 / 6227020800.0;
  const V r2 = r * r;
  const V r4 = r2 * r2;
  const V r8 = r4 * r4;
  const V q = ((d0 + d1 * r) + r2 * (d2 + d3 * r)) + r4 * ((d4 + d5 * r) + r2 * (d6 + d7 * r)) +
              r8 * ((d8 + d9 * r) + r2 * (d10 + d11 * r));
  const V p = r + r2 * q;
  return two_n * p + (two_n - 1.0);
}

// docs/model.md §3: psi(x) = (e^x - 1 - x) / x^2 and chi(x) = (e^x - 1 - x - x^2/2) / x^3 (as
// hydro::psi_chi): the Taylor branch for |x| < 1/4 (the same operations as hydro::psi_chi), the
// expm1 branch otherwise with inv = 1/x given.
template <class V>
struct PsiChi {
  V psi, chi;
};
template <class V>
[[gnu::always_inline]] inline PsiChi<V> psi_chi_series(V x) {
  constexpr double c0 = 1.0 / 6.0, c1 = 1.0 / 24.0, c2 = 1.0 / 120.0, c3 = 1.0 / 720.0,
                   c4 = 1.0 / 5040.0, c5 = 1.0 / 40320.0, c6 = 1.0 / 362880.0, c7 = 1.0 / 3628800.0,
                   c8 = 1.0 / 39916800.0, c9 = 1.0 / 479001600.0, c10 = 1.0 / 6227020800.0,
                   c11 = 1.0 / 87178291200.0;
  const V x2 = x * x;
  const V x4 = x2 * x2;
  const V x8 = x4 * x4;
  const V chi = ((c0 + c1 * x) + x2 * (c2 + c3 * x)) + x4 * ((c4 + c5 * x) + x2 * (c6 + c7 * x)) +
                x8 * ((c8 + c9 * x) + x2 * (c10 + c11 * x));
  return {0.5 + x * chi, chi};
}
template <class V>
[[gnu::always_inline]] inline PsiChi<V> psi_chi_exp(V x, V inv) {
  const V e = expm1(x) - x;
  const V psi = e * inv * inv;
  return {psi, (psi - 0.5) * inv};
}

// docs/model.md §2.2: sin(d) and cos(d) for |d| <= 1/2 (the same operations as
// detail::small_angle_sincos in waves.hpp).
template <class V>
struct SinCos {
  V s, c;
};
template <class V>
[[gnu::always_inline]] inline SinCos<V> small_angle_sincos(V d) {
  const V y = d * d, y2 = y * y, y4 = y2 * y2;
  constexpr double s1 = -1.0 / 6.0, s2 = 1.0 / 120.0, s3 = -1.0 / 5040.0, s4 = 1.0 / 362880.0,
                   s5 = -1.0 / 39916800.0, s6 = 1.0 / 6227020800.0, s7 = -1.0 / 1307674368000.0;
  constexpr double c1 = -1.0 / 2.0, c2 = 1.0 / 24.0, c3 = -1.0 / 720.0, c4 = 1.0 / 40320.0,
                   c5 = -1.0 / 3628800.0, c6 = 1.0 / 479001600.0, c7 = -1.0 / 87178291200.0,
                   c8 = 1.0 / 20922789888000.0;
  const V ps = ((1.0 + s1 * y) + y2 * (s2 + s3 * y)) + y4 * ((s4 + s5 * y) + y2 * (s6 + s7 * y));
  const V pc =
      ((1.0 + c1 * y) + y2 * (c2 + c3 * y)) + y4 * (((c4 + c5 * y) + y2 * (c6 + c7 * y)) + y4 * c8);
  return {d * ps, pc};
}

// docs/model.md §2.2: sin and cos of a phase p (|p| < 2^20 pi / 2; beyond, the Cody-Waite
// reduction loses bits), within one ulp or so of libm's: p = n pi/2 + r with pi/2 in three parts
// (fdlibm's 33-bit pio2_1, pio2_2 and the tail: n pio2_1 and n pio2_2 are exact), |r| <= pi/4,
// Taylor series of sin r to r^17 and cos r to r^18 (truncation below 1e-18), and the quadrant
// n mod 4 choosing and signing them.
template <class V>
[[gnu::always_inline]] inline SinCos<V> sincos(V p) {
  using M = typename Bits<V>::type;
  constexpr double two_over_pi = 6.36619772367581382433e-01, pio2_1 = 1.57079632673412561417e+00,
                   pio2_2 = 6.07710050630396597660e-11, pio2_2t = 2.02226624879595063154e-21,
                   shifter = 0x1.8p52;
  const V shifted = p * two_over_pi + shifter;
  const V n = shifted - shifter;
  const M q = __builtin_bit_cast(M, shifted) - __builtin_bit_cast(std::int64_t, shifter);
  const V r = ((p - n * pio2_1) - n * pio2_2) - n * pio2_2t;
  const V y = r * r, y2 = y * y, y4 = y2 * y2;
  constexpr double s1 = -1.0 / 6.0, s2 = 1.0 / 120.0, s3 = -1.0 / 5040.0, s4 = 1.0 / 362880.0,
                   s5 = -1.0 / 39916800.0, s6 = 1.0 / 6227020800.0, s7 = -1.0 / 1307674368000.0,
                   s8 = 1.0 / 355687428096000.0;
  constexpr double c1 = -1.0 / 2.0, c2 = 1.0 / 24.0, c3 = -1.0 / 720.0, c4 = 1.0 / 40320.0,
                   c5 = -1.0 / 3628800.0, c6 = 1.0 / 479001600.0, c7 = -1.0 / 87178291200.0,
                   c8 = 1.0 / 20922789888000.0, c9 = -1.0 / 6402373705728000.0;
  // sin r = r + r y (s1 + s2 y + ...), cos r = 1 + y (c1 + c2 y + ...): the small terms first.
  const V ps = ((s1 + s2 * y) + y2 * (s3 + s4 * y)) + y4 * ((s5 + s6 * y) + y2 * (s7 + s8 * y));
  const V pc =
      ((c1 + c2 * y) + y2 * (c3 + c4 * y)) + y4 * (((c5 + c6 * y) + y2 * (c7 + c8 * y)) + y4 * c9);
  const V sr = r + (r * y) * ps;
  const V cr = 1.0 + y * pc;
  const M odd = (q & 1) != 0;     // quadrants 1 and 3: sin p = +-cos r, cos p = -+sin r
  const M flip_s = (q & 2) != 0;  // quadrants 2 and 3: sin p < 0 for small r
  const M flip_c = ((q + 1) & 2) != 0;
  const V s = select(odd, cr, sr);
  const V c = select(odd, sr, cr);
  return {select(flip_s, -s, s), select(flip_c, -c, c)};
}

// The fixed reduction of the eight partial sums (component i goes into sum i mod 8).
inline double reduce8(const double (&a)[8]) {
  return ((a[0] + a[1]) + (a[2] + a[3])) + ((a[4] + a[5]) + (a[6] + a[7]));
}

}  // namespace wavebuoy::sea_simd
