// Uniform sampling of the solid angle a rectangle subtends, for W shading points at
// once: the spherical rectangle of Urena, Fajardo and King 2013 ("An Area-Preserving
// Parametrization for Spherical Rectangles", EGSR), in pbrt-v4's form.
//
// spherical_rectangle() sets up, per lane, the rectangle in its own frame (ex along
// the first edge, ey along the second, ez = ex x ey) relative to the lane's point: one
// corner at (x0, y0, z0), the opposite one at (x1, y1, z0). Only points that see the
// side ez faces (z0 < 0) are valid: a one-sided emitter lights nothing behind it or in
// its plane. sample_spherical_rectangle() maps (u, v) in [0,1)^2 to a point (xu, yv, z0)
// on the rectangle, relative to the lane's point; the map is area-preserving from the
// unit square onto the spherical rectangle, so every direction has density
// 1 / solid_angle and stratified (u, v) give stratified directions.
//
// Solid angle: below pi sr the sum of two spherical triangles by Van Oosterom and
// Strackee's formula, tan(Omega_t / 2) = |a.(b x c)| / (|a||b||c| + (a.b)|c| + (a.c)|b|
// + (b.c)|a|) (here a.(b x c) = |z0| width height for both halves): it keeps its
// relative precision for small solid angles, where the paper's sum of four inner angles
// minus 2 pi cancels catastrophically in float; above pi sr that sum, written as
// 2 pi minus the four angles' complements (small and precise there). It is the weight
// of a sample (area_light_sampling.h).
//
// The map sweeps that solid angle and uses the complements of the four inner angles
// (fast_atan2, abs error 4e-7 rad each) and fast_sincos (1.2e-7), in a form that keeps
// relative precision close to the light (sample_spherical_rectangle); far away its
// error is about 1e-6 rad on the sphere, absolute, i.e. a fraction of about
// 1e-6 / Omega of the rectangle. The points lie on the rectangle whatever the error
// (xu, yv are clamped to its extent); the error only moves them. area_light_sampling.h
// uses this map only above a solid angle and area sampling below it.
#pragma once
#include <cmath>

#include "math/constants.h"
#include "math/vec3_packet.h"
#include "simd/fast_math.h"

CORAY_ISA_BEGIN

// A rectangle in world space: corner, unit edge directions ex, ey (perpendicular), the
// normal ez = ex x ey of the side it emits to, and the edge lengths.
struct LightRectangle {
  float corner[3];
  float ex[3], ey[3], ez[3];
  float width, height;
};

template <int W>
struct SphericalRectangle {
  vfloat<W> x0, y0, z0, x1, y1;  // the rectangle relative to the point, in its frame
  vfloat<W> gc01, gc23;          // pi - g0 + pi - g1 and pi - g2 + pi - g3 (the paper's inner angles g)
  vfloat<W> e0, e1;              // 1 - |b0|, 1 - |b1| (b: z of the normals of the planes through the y edges)
  vmask<W> b0_negative, b1_negative;
  vfloat<W> k0;                  // sqrt(1 - b0^2) = |z0| / sqrt(z0^2 + y0^2)
  vfloat<W> solid_angle;         // precise (two triangles); also the angle the map sweeps
  vmask<W> valid;                // z0 < 0 and a finite solid angle > 0
};

// 1 - a / r, r = sqrt(a^2 + q2), without cancellation: q2 / (r (r + a)) where
// a > 0, else (r - a) / r.
template <int W>
CORAY_SIMD_INLINE vfloat<W> one_minus_ratio(const vfloat<W>& a, const vfloat<W>& r, const vfloat<W>& q2) {
  return select(a > vfloat<W>(0.0f), q2 / (r * (r + a)), (r - a) / r);
}

template <int W>
inline SphericalRectangle<W> spherical_rectangle(const LightRectangle& rect, const Vec3P<W>& p) {
  using V = vfloat<W>;
  SphericalRectangle<W> s;
  const Vec3P<W> d = Vec3P<W>::broadcast(rect.corner) - p;
  s.x0 = dot(d, Vec3P<W>::broadcast(rect.ex));
  s.y0 = dot(d, Vec3P<W>::broadcast(rect.ey));
  s.z0 = dot(d, Vec3P<W>::broadcast(rect.ez));
  s.x1 = s.x0 + V(rect.width);
  s.y1 = s.y0 + V(rect.height);
  const V z2 = s.z0 * s.z0, az = abs(s.z0);
  const V xx0 = s.x0 * s.x0, xx1 = s.x1 * s.x1, yy0 = s.y0 * s.y0, yy1 = s.y1 * s.y1;
  const V l00 = sqrt(xx0 + yy0 + z2), l10 = sqrt(xx1 + yy0 + z2), l11 = sqrt(xx1 + yy1 + z2),
          l01 = sqrt(xx0 + yy1 + z2);
  // The inner angles between the planes through the point and two neighbouring edges
  // (the paper's g0..g3, between -n_i and n_i+1), as their complements pi - g_i =
  // atan2(|n_i x n_i+1|, n_i . n_i+1): precise near 0, where the near field needs them
  // (g -> pi as the point nears the light's plane), and never acos of a cosine near 1.
  //   pi - g0 = atan2(|z0| l10, -x1 y0), pi - g1 = atan2(|z0| l11, x1 y1),
  //   pi - g2 = atan2(|z0| l01, -x0 y1), pi - g3 = atan2(|z0| l00, x0 y0).
  s.gc01 = fast_atan2(az * l10, -(s.x1 * s.y0)) + fast_atan2(az * l11, s.x1 * s.y1);
  s.gc23 = fast_atan2(az * l01, -(s.x0 * s.y1)) + fast_atan2(az * l00, s.x0 * s.y0);
  const V ry0 = sqrt(z2 + yy0), ry1 = sqrt(z2 + yy1);
  // b0 = -y0 / ry0, b1 = y1 / ry1.
  s.e0 = one_minus_ratio(abs(s.y0), ry0, z2);
  s.e1 = one_minus_ratio(abs(s.y1), ry1, z2);
  s.b0_negative = s.y0 > V(0.0f);
  s.b1_negative = s.y1 < V(0.0f);
  s.k0 = az / ry0;
  // Two triangles (v00, v10, v11) and (v00, v11, v01).
  const V x0x1 = s.x0 * s.x1, y0y1 = s.y0 * s.y1;
  const V d00_10 = x0x1 + yy0 + z2, d00_11 = x0x1 + y0y1 + z2, d10_11 = xx1 + y0y1 + z2;
  const V d00_01 = xx0 + y0y1 + z2, d11_01 = x0x1 + yy1 + z2;
  const V num = az * V(rect.width * rect.height);
  const V den1 = madd(l00 * l10, l11, madd(d00_10, l11, madd(d00_11, l10, d10_11 * l00)));
  const V den2 = madd(l00 * l11, l01, madd(d00_11, l01, madd(d00_01, l11, d11_01 * l00)));
  const V triangles = V(2.0f) * (fast_atan2(num, den1) + fast_atan2(num, den2));
  // Above pi sr the triangles' denominators approach 0 from rounding-sized values (a
  // point 1e-7 below a 1 m light); there 2 pi minus the four complements, all small and
  // relatively precise, is the precise form.
  const V complements = s.gc01 + s.gc23;
  const V pi = V(float(kPi));
  s.solid_angle = select(complements < pi, (pi - complements) + pi, triangles);
  s.valid = (s.z0 < V(0.0f)) & (s.solid_angle > V(0.0f)) & isfinite(s.solid_angle);
  return s;
}

// The point for (u, v) in [0,1)^2, relative to the lane's point in the rectangle's
// frame: (xu, yv, z0). Lanes that are not valid get finite values of no meaning.
//
// The paper's steps, rewritten so that no step subtracts nearly equal floats where the
// point is close to the light (a 1 m light seen from 1 mm needs 1 - cos ~ 1e-6 to be
// resolved): the swept angle a = au + 2 pi = u Omega + (pi - g2) + (pi - g3) is taken
// from the nearer of its two ends (2 pi - a = (1 - u) Omega + (pi - g0) + (pi - g1)),
// with 1 -+ cos(a) = 2 sin^2(a/2), 2 cos^2(a/2); cos(a) b0 - b1 from 1 - |b| forms;
// xu = -cu z0 / sqrt(1 - cu^2) as copysign(|z0| / sqrt(fu^2 - k0^2), fu) (the same,
// since 1 - b0^2 = k0^2); and 1 -+ hv as the interpolation of 1 -+ h0 and 1 -+ h1.
template <int W>
inline void sample_spherical_rectangle(const SphericalRectangle<W>& s, const vfloat<W>& u, const vfloat<W>& v,
                                       vfloat<W>& xu, vfloat<W>& yv) {
  using V = vfloat<W>;
  const V one(1.0f), half(0.5f), zero(0.0f);
  // x: the paper's fu = (cos(au) b0 - b1) / sin(au).
  const vmask<W> lower = u < half;
  const V a_half = half * select(lower, madd(u, s.solid_angle, s.gc23), madd(one - u, s.solid_angle, s.gc01));
  V sh, ch;
  fast_sincos(a_half, sh, ch);
  const V two_sc = V(2.0f) * sh * ch;
  const V sin_a = select(lower, two_sc, -two_sc);
  // cos(a) b0 - b1 with cos(a) = +-(1 - ea), b0 = +-(1 - e0), b1 = +-(1 - e1): where
  // the signs of cos(a) b0 and b1 agree, +-(e1 - ea - e0 + ea e0), all small terms.
  const V sh2 = sh * sh, ch2 = ch * ch;
  const vmask<W> cos_negative = ch2 < sh2;
  const V ea = V(2.0f) * min(sh2, ch2);
  const vmask<W> same = (cos_negative ^ s.b0_negative) == s.b1_negative;
  const V agree = madd(ea, s.e0, (s.e1 - ea) - s.e0);
  const V differ = -madd(one - ea, one - s.e0, one - s.e1);
  const V num_abs = select(same, agree, differ);
  const V num = select(s.b1_negative, -num_abs, num_abs);
  const V fu = num / sin_a;
  const V af = abs(fu);
  const V den = max((af - s.k0) * (af + s.k0), zero);
  xu = copysign(abs(s.z0) / sqrt(den), fu);  // +-inf where |cu| >= 1: clamped to the edge below
  xu = select(isnan(xu), s.x0, xu);
  xu = min(max(xu, s.x0), s.x1);
  // y: hv uniform between h0 = y0 / sqrt(dd^2 + y0^2) and h1 (the same for y1),
  // yv = hv dd / sqrt((1 - hv)(1 + hv)).
  const V dd2 = madd(xu, xu, s.z0 * s.z0), dd = sqrt(dd2);
  const V r0 = sqrt(madd(s.y0, s.y0, dd2)), r1 = sqrt(madd(s.y1, s.y1, dd2));
  const V h0 = s.y0 / r0, h1 = s.y1 / r1;
  const V w0 = one - v;
  const V om = madd(w0, one_minus_ratio(s.y0, r0, dd2), v * one_minus_ratio(s.y1, r1, dd2));
  const V op = madd(w0, one_minus_ratio(-s.y0, r0, dd2), v * one_minus_ratio(-s.y1, r1, dd2));
  const V hv = madd(v, h1 - h0, h0);
  yv = hv * dd / sqrt(om * op);
  yv = select(isnan(yv), s.y0, yv);
  yv = min(max(yv, s.y0), s.y1);
}

CORAY_ISA_END
