// Fast transcendental functions for packets (Dammertz/Benthin-style coherent
// visualization maths): templates on W that work for every vfloat<W> of the
// translation unit, W = 1 included, and give the same bits for every W of one
// translation unit (all steps are lane-wise IEEE operations; madd is fused on FMA
// ISAs for W = 1 too). Between ISAs the last bits may differ (FMA or not).
//
// Error bounds below are MEASURED over the whole accepted range by
// tests/simd/fast_math_test_*.cpp against double-precision references (std:: or, for
// exp2, a Taylor series checked against std::exp2), and the test fails if they are
// exceeded: log2 over all 2^31 - 2^23 positive finite floats, exp2 over every float with
// 2^-24 <= |x| <= 151, acos over every float with 2^-12 <= |x| <= 1 (every 61st float
// below those magnitudes) in the AVX2 and AVX-512 suites; the SSE4 suite tests every
// 4th and the scalar suite every 32nd block of 4096 consecutive floats of those sweeps. "abs" = |fast - exact|,
// "rel" = |fast - exact| / |exact|.
//
// Corner cases follow std:: except where a function's comment says otherwise.
#pragma once

#include "simd.h"

CORAY_ISA_BEGIN

namespace fast_math_detail {
constexpr float kPiHi = 3.14159274101257324f;       // float(pi)
constexpr float kPiLo = -8.74227765734758577e-8f;   // pi - kPiHi
constexpr float kPio2Hi = 1.57079637050628662f;     // float(pi / 2)
constexpr float kPio2Lo = -4.37113882867379289e-8f; // pi/2 - kPio2Hi

template <int W>
CORAY_SIMD_INLINE vfloat<W> horner(const vfloat<W>& x, float c0, float c1, float c2, float c3, float c4,
                                   float c5, float c6) {
  vfloat<W> p = madd(vfloat<W>(c6), x, vfloat<W>(c5));
  p = madd(p, x, vfloat<W>(c4));
  p = madd(p, x, vfloat<W>(c3));
  p = madd(p, x, vfloat<W>(c2));
  p = madd(p, x, vfloat<W>(c1));
  return madd(p, x, vfloat<W>(c0));
}
template <int W>
CORAY_SIMD_INLINE vfloat<W> horner(const vfloat<W>& x, float c0, float c1, float c2, float c3, float c4,
                                   float c5, float c6, float c7) {
  return madd(horner(x, c1, c2, c3, c4, c5, c6, c7), x, vfloat<W>(c0));
}
}  // namespace fast_math_detail

// fast_log2(x): log2 for every float x.
//   x = 2^e * m with m in [sqrt(1/2), sqrt(2)) (exponent bits, denormals scaled by
//   2^23 first), log2(x) = e + t * P(t), t = m - 1, P a degree-6 minimax fit.
//   Error: abs <= 5.0e-7 + 2^-24 * |log2 x| over all finite x > 0 (the second term is
//   the rounding of the result to float), i.e. abs <= 5.0e-7 for x in [1/2, 2] and
//   abs <= 9.4e-6 everywhere (measured: 3.8e-7 on [1/2, 2] with FMA, 4.0e-7 without;
//   8.0e-6 overall, at denormal x); exact at powers of two (0 at x = 1).
//   Special: log2(+-0) = -inf, log2(+inf) = +inf, x < 0 or NaN -> NaN.
template <int W>
CORAY_SIMD_INLINE vfloat<W> fast_log2(const vfloat<W>& x) {
  using F = vfloat<W>;
  using I = vint<W>;
  const vmask<W> tiny = x < 1.17549435e-38f;  // denormals (and 0, negatives: fixed below)
  F xs = x;
  I ebias = I::zero();
  if (any(tiny)) {
    xs = select(tiny, x * 8388608.0f, x);
    ebias = select(tiny, I(23), I::zero());
  }
  // bits - bits(sqrt(1/2)): the exponent field is then e such that m = x / 2^e lies in
  // [sqrt(1/2), sqrt(2)).
  const I bits = asInt(xs);
  const I e = (bits - I(0x3f3504f3)) >> 23;
  const F m = asFloat(bits - (e << 23));
  const F t = m - 1.0f;  // exact
  const F p = fast_math_detail::horner(t, 1.44269970f, -0.721375871f, 0.480465033f, -0.358961850f,
                                       0.297262597f, -0.272697936f, 0.170634478f);
  F r = madd(t, p, toFloat(e - ebias));
  const vmask<W> special = !((x > 0.0f) & (x < F::pos_inf()));
  if (any(special)) {
    r = select(x == F::pos_inf(), F::pos_inf(), r);
    r = select(x == 0.0f, F::neg_inf(), r);
    r = select((x < 0.0f) | isnan(x), F::nan(), r);
  }
  return r;
}

// fast_exp2(x): 2^x for every float x.
//   x = i + f, i = round(x), f in [-1/2, 1/2]; 2^f = 1 + f * Q(f), Q a degree-4
//   minimax fit; 2^i is built in the exponent bits (two factors where 2^i alone is not
//   a normal float, so denormal results and overflow round correctly).
//   Error: rel <= 2.5e-7 (measured 1.7e-7 with FMA, 1.9e-7 without) for x in
//   [-126, 128) (normal results; a result within that
//   relative error of FLT_MAX may overflow to +inf); for x in [-151, -126) (denormal
//   results) abs <= 2.8e-45 (two denormal steps, 2^-148).
//   Special: x >= 128 -> +inf, x <= -151 -> +0 (no flush: results down to 2^-149 are
//   kept), exp2(0) = 1 exactly, -inf -> 0, +inf -> +inf, NaN -> NaN.
template <int W>
CORAY_SIMD_INLINE vfloat<W> fast_exp2(const vfloat<W>& x) {
  using F = vfloat<W>;
  using I = vint<W>;
  const F xc = min(max(x, F(-151.0f)), F(128.0f));
  const F i = round(xc);
  const F f = xc - i;  // exact
  F p = madd(F(1.32647273e-3f), f, F(9.67151299e-3f));
  p = madd(p, f, F(5.55073358e-2f));
  p = madd(p, f, F(0.240222421f));
  p = madd(p, f, F(0.693146978f));
  p = madd(p, f, F(1.0f));
  const I n = toInt(i);
  F r;
  const vmask<W> wide = (n < I(-126)) | (n > I(127));
  if (none(wide)) {
    r = p * asFloat((n + I(127)) << 23);
  } else {
    const I h = n >> 1;
    r = (p * asFloat((h + I(127)) << 23)) * asFloat((n - h + I(127)) << 23);
  }
  return select(isnan(x), x, r);
}

// fast_pow(x, y) = fast_exp2(y * fast_log2(x)).
//   Error for x > 0 and results in the normal range, with L = |y * log2(x)|:
//   rel <= 3.0e-7 + 4.0e-7 * |y| + 1.0e-7 * L  (the error of log2 is amplified by
//   y, and float cannot hold y*log2(x) more precisely than 2^-24 * L); measured at most
//   0.74 of that bound on 2^24 random points, e.g. rel 3e-4 at L ~ 126, |y| ~ 2800.
//   Special: y = +-0 -> 1 (any x, NaN included); x = +-0: y > 0 -> +0, y < 0 -> +inf;
//   x = +inf: y > 0 -> +inf, y < 0 -> 0; x = 1 -> 1 for finite y; x < 0 -> NaN (also
//   for integer y, unlike std::pow); NaN x or y -> NaN (except y = 0); x = 1 with
//   y = +-inf -> NaN (std::pow gives 1).
template <int W>
CORAY_SIMD_INLINE vfloat<W> fast_pow(const vfloat<W>& x, const vfloat<W>& y) {
  const vfloat<W> r = fast_exp2(y * fast_log2(x));
  return select(y == 0.0f, vfloat<W>(1.0f), r);
}

// fast_acos(x): acos on [-1, 1].
//   acos(|x|) = sqrt(1 - |x|) * P(|x|), P a degree-7 minimax fit (Abramowitz-Stegun
//   4.4.45 form); acos(x) = pi - acos(-x) for x < 0.
//   Error: abs <= 5.0e-7 rad on [-1, 1] (measured 4.4e-7, near x = -0.42 where the
//   result ~2 is rounded to float); acos(1) = 0 exactly.
//   Special: |x| > 1 and NaN -> NaN.
template <int W>
CORAY_SIMD_INLINE vfloat<W> fast_acos(const vfloat<W>& x) {
  using F = vfloat<W>;
  const F ax = abs(x);
  const F s = sqrt(F(1.0f) - ax);  // NaN for |x| > 1
  const F p = fast_math_detail::horner(ax, 1.57079631f, -0.214599892f, 0.0889992650f, -0.0503127851f,
                                       0.0313354724f, -0.0178089875f, 0.00724545060f, -0.00144148067f);
  const F r = s * p;
  const F rneg = (F(fast_math_detail::kPiHi) - r) + F(fast_math_detail::kPiLo);
  return select(x < 0.0f, rneg, r);
}

// fast_atan2(y, x): the angle of (x, y) in [-pi, pi], like std::atan2.
//   a = min(|x|,|y|) / max(|x|,|y|) in [0, 1], atan(a) = a * P(a^2), P a degree-7
//   minimax fit, then the octant is restored (base + -r, base in {0, pi/2, pi}, one
//   rounding) and the sign of y.
//   Error: abs <= 4.0e-7 rad over all finite and infinite (x, y) (measured 3.0e-7 on
//   a dense grid plus 2^24 random points).
//   Special (as std::atan2): atan2(+-0, +0) = +-0, atan2(+-0, -0) = +-pi,
//   atan2(+-0, x<0) = +-pi, atan2(+-0, x>0) = +-0, atan2(y != 0, +-0) = +-pi/2,
//   atan2(+-inf, +inf) = +-pi/4, atan2(+-inf, -inf) = +-3pi/4,
//   atan2(+-inf, finite) = +-pi/2, atan2(+-finite, +inf) = +-0,
//   atan2(+-finite, -inf) = +-pi; NaN in either -> NaN. (Results are the float
//   nearest to these values, e.g. 1.5707964f for pi/2.)
template <int W>
CORAY_SIMD_INLINE vfloat<W> fast_atan2(const vfloat<W>& y, const vfloat<W>& x) {
  using F = vfloat<W>;
  const F ax = abs(x);
  const F ay = abs(y);
  const F num = min(ax, ay);
  const F den = max(ax, ay);
  F a = num / den;
  const vmask<W> undefined = isnan(a);  // 0/0 -> 0, inf/inf -> 1 (NaN inputs: fixed below)
  if (any(undefined)) a = select(undefined, select(num == F::pos_inf(), F(1.0f), F::zero()), a);
  const F s = a * a;
  const F p = fast_math_detail::horner(s, 0.999999336f, -0.333298608f, 0.199465656f, -0.139086293f,
                                       0.0964219656f, -0.0559123163f, 0.0218629506f, -0.00405456519f);
  const F r0 = a * p;
  // Octant: r0 where |y| <= |x| and x >= 0, pi/2 - r0 where |y| > |x| and x >= 0,
  // pi - r0 where |y| <= |x| and x < 0, pi/2 + r0 where |y| > |x| and x < 0 (x < 0
  // meaning x's sign bit, so -0 counts); one rounding: (base_hi + -+r0) + base_lo.
  const vmask<W> swap = ay > ax;
  const vmask<W> neg = signbit_mask(x);
  const F base_hi = select(swap, F(fast_math_detail::kPio2Hi), select(neg, F(fast_math_detail::kPiHi), F::zero()));
  const F base_lo = select(swap, F(fast_math_detail::kPio2Lo), select(neg, F(fast_math_detail::kPiLo), F::zero()));
  F r = (base_hi + select(swap ^ neg, -r0, r0)) + base_lo;
  r = xorsign(r, y);
  const vmask<W> nan_in = isnan(x) | isnan(y);
  if (any(nan_in)) r = select(nan_in, x + y, r);
  return r;
}

// fast_sincos(x, s, c): sin(x) and cos(x) together, for |x| <= 16 (radians).
//   q = round(x * 2/pi); r = x - q pi/2 with pi/2 in three parts (Cody-Waite: the
//   first two products are exact for |q| < 2^10), |r| <= pi/4 + rounding; sin and cos
//   of r by the minimax polynomials of Cephes' sinf and cosf (degree 7 and 8); the
//   quadrant q mod 4 swaps and signs them.
//   Error: abs <= 1.2e-7 for |x| <= 16, both results (measured 9.2e-8 with and
//   without FMA, at cos(2.37)); sin(+-0) = +0 (no sign of zero kept) and
//   cos(+-0) = 1 exactly.
//   Special: +-inf and NaN -> NaN. |x| > 16 is outside the tested range (the
//   reduction's error grows with |x|).
template <int W>
CORAY_SIMD_INLINE void fast_sincos(const vfloat<W>& x, vfloat<W>& sin_x, vfloat<W>& cos_x) {
  using F = vfloat<W>;
  const F q = round(x * F(0.636619772367581343f));
  F r = nmadd(q, F(1.5703125f), x);
  r = nmadd(q, F(4.837512969970703125e-4f), r);
  r = nmadd(q, F(7.54978995489188216e-8f), r);
  const F z = r * r;
  const F sp = madd(r * z, madd(madd(F(-1.9515295891e-4f), z, F(8.3321608736e-3f)), z, F(-1.6666654611e-1f)), r);
  const F cp = madd(z * z, madd(madd(F(2.443315711809948e-5f), z, F(-1.388731625493765e-3f)), z,
                                F(4.166664568298827e-2f)),
                    nmadd(F(0.5f), z, F(1.0f)));
  // The quadrant q mod 4 in {0, 1, 2, 3} (exact in float for these q).
  const F quadrant = nmadd(F(4.0f), floor(q * F(0.25f)), q);
  const vmask<W> odd = (quadrant == F(1.0f)) | (quadrant == F(3.0f));
  const F s = select(odd, cp, sp), c = select(odd, sp, cp);
  sin_x = select(quadrant >= F(2.0f), -s, s);
  cos_x = select((quadrant == F(1.0f)) | (quadrant == F(2.0f)), -c, c);
}

CORAY_ISA_END
