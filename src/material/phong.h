// The energy-normalized Phong BRDF for packets (material.h has the model):
//   f(wi, wo) = kd / pi + ks (n + 2) / (2 pi) max(0, dot(reflect(-wi, N), wo))^n
// The (n + 2) / (2 pi) factor makes the lobe integrate (times cos) to at most 1 over
// the hemisphere, exactly 1 for light from the normal (tests/material/phong_test.cpp
// integrates it numerically). The power is fast_pow (rel. error <= 3e-7 + 4e-7 n +
// 1e-7 |n log2(cos)|, simd/fast_math.h).
#pragma once
#include "math/vec3_packet.h"
#include "simd/fast_math.h"

CORAY_ISA_BEGIN

inline constexpr float kPhongInvPi = 0.318309886183790671f;

// wi: unit direction to the light, wo: unit direction to the viewer, n: unit normal.
// with_specular = false skips the lobe (a scene without specular materials).
// The specular lobe's factor (n + 2) / (2 pi) max(0, dot(reflect(-wi, N), wo))^n,
// which ks scales.
template <int W>
CORAY_SIMD_INLINE vfloat<W> phong_lobe(const vfloat<W>& exponent, const Vec3P<W>& wi, const Vec3P<W>& wo,
                                       const Vec3P<W>& n) {
  using V = vfloat<W>;
  const V cos_r = max(dot(reflect(-wi, n), wo), V(0.0f));
  return fast_pow(cos_r, exponent) * (exponent + V(2.0f)) * V(0.5f * kPhongInvPi);
}

// w_diffuse and w_specular weigh the two parts (the integrator's environment MIS
// weighs only the lobe); 1 and 1 is the BRDF itself.
template <int W>
CORAY_SIMD_INLINE Vec3P<W> phong_brdf(const Vec3P<W>& kd, const Vec3P<W>& ks, const vfloat<W>& exponent,
                                      const Vec3P<W>& wi, const Vec3P<W>& wo, const Vec3P<W>& n,
                                      bool with_specular = true, const vfloat<W>& w_diffuse = vfloat<W>(1.0f),
                                      const vfloat<W>& w_specular = vfloat<W>(1.0f)) {
  Vec3P<W> f = kd * (vfloat<W>(kPhongInvPi) * w_diffuse);
  if (with_specular) f = madd(ks, phong_lobe<W>(exponent, wi, wo, n) * w_specular, f);
  return f;
}

// Sampling a cosine-power lobe about a unit axis: cos(alpha) = u1^(1 / (e + 1)),
// azimuth 2 pi u2, so that pdf(wi) = (e + 1) / (2 pi) cos^e(alpha) (1/sr, 0 where
// alpha >= 90 degrees). About r = reflect(-wo, n) with e the Phong exponent it is the
// specular lobe's own shape (dot(reflect(-wi, n), wo) = dot(wi, r)); exponent 1 about
// the normal is cosine-weighted sampling, pdf cos(theta) / pi. The power is fast_pow,
// in the pdf and in the sample alike (relative error as for phong_brdf).
template <int W>
CORAY_SIMD_INLINE vfloat<W> cosine_power_pdf(const vfloat<W>& exponent, const Vec3P<W>& axis, const Vec3P<W>& wi) {
  using V = vfloat<W>;
  const V c = dot(axis, wi);
  const V p = fast_pow(max(c, V(0.0f)), exponent) * (exponent + V(1.0f)) * V(0.5f * kPhongInvPi);
  return select(c > V(0.0f), p, V(0.0f));
}

template <int W>
CORAY_SIMD_INLINE Vec3P<W> cosine_power_sample(const vfloat<W>& exponent, const Vec3P<W>& axis, const vfloat<W>& u1,
                                               const vfloat<W>& u2) {
  using V = vfloat<W>;
  const V cos_a = fast_pow(u1, V(1.0f) / (exponent + V(1.0f)));
  const V sin_a = sqrt(max(V(1.0f) - cos_a * cos_a, V(0.0f)));
  V s, c;
  fast_sincos(u2 * V(6.28318530717958648f), s, c);
  const Vec3P<W> t = any_perpendicular(axis);
  const Vec3P<W> b = cross(axis, t);
  return normalize(t * (sin_a * c) + b * (sin_a * s) + axis * cos_a);
}

CORAY_ISA_END
