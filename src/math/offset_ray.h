// Origins of secondary rays that do not hit the surface they leave, at any distance
// from the world origin: Waechter and Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection", Ray Tracing Gems (2019), ch. 6. The hit point moves along the
// unit geometric normal n, per axis i by trunc(kIntScale * n_i) = up to 256 steps of
// the coordinate's float bit pattern (ulps), so the offset grows with the coordinate's
// magnitude as its rounding error does; where |p_i| < kOrigin (1/32), where ulps are
// tiny, by the absolute kFloatScale * n_i (2^-16 n_i) instead.
//
// Bound: per axis |o_i - p_i| <= 256 ulps of p_i <= 2^-15 |n_i| |p_i| (1 + 2^-14)
// where |p_i| >= 1/32, else 2^-16 |n_i| (+ half an ulp of rounding); so
// |o - p| <= 2^-16 + 2^-15 max_i |p_i| (1 + 2^-13). The origin moves off the plane
// far enough to cover the error of a point from the barycentric interpolation of
// the triangle (a few ulps of the coordinates); a point from org + t * dir carries
// the rounding of t * dir as well, which the offset covers while |t * dir| is not
// much larger than |p| (tests/capi/ray_origin_test.cpp measures both).
//
// The same template serves the packet shading code (W = 4, 8, 16) and the C API's
// coray_offset_ray_origins (W = 1, src/capi/ray_origin.cpp). kFloatScale * n is a
// power-of-two scaling, exact (short of n_i < 2^-110, subnormal), so fused and unfused
// multiply-adds give the same bits on every ISA. A coordinate within 256 ulps of
// FLT_MAX would step into Inf/NaN bit patterns; the C API rejects such points.
#pragma once
#include "math/vec3_packet.h"

CORAY_ISA_BEGIN

namespace offset_detail {
inline constexpr float kOrigin = 1.0f / 32.0f;
inline constexpr float kFloatScale = 1.0f / 65536.0f;
inline constexpr float kIntScale = 256.0f;

template <int W>
CORAY_SIMD_INLINE vfloat<W> offset_axis(const vfloat<W>& p, const vfloat<W>& n) {
  const vint<W> of = toInt(vfloat<W>(kIntScale) * n);
  const vint<W> bits = asInt(p);
  const vfloat<W> stepped = asFloat(select(p < vfloat<W>(0.0f), bits - of, bits + of));
  return select(abs(p) < vfloat<W>(kOrigin), madd(vfloat<W>(kFloatScale), n, p), stepped);
}
}  // namespace offset_detail

// p moved off the surface along n: the unit geometric normal, pointing to the side
// the new ray leaves into.
template <int W>
CORAY_SIMD_INLINE Vec3P<W> offset_ray_origin(const Vec3P<W>& p, const Vec3P<W>& n) {
  return {offset_detail::offset_axis(p.x, n.x), offset_detail::offset_axis(p.y, n.y),
          offset_detail::offset_axis(p.z, n.z)};
}

// The side a ray along dir leaves toward: n where dot(n, dir) >= 0 (a direction in
// the surface's plane takes n's side), -n where it is < 0. n: the unit geometric
// normal, either orientation; dir need not be unit.
template <int W>
CORAY_SIMD_INLINE Vec3P<W> leaving_side(const Vec3P<W>& n, const Vec3P<W>& dir) {
  return select(dot(n, dir) >= vfloat<W>(0.0f), n, -n);
}

// p moved off the surface to the side a ray along dir leaves toward (leaving_side).
template <int W>
CORAY_SIMD_INLINE Vec3P<W> offset_ray_origin(const Vec3P<W>& p, const Vec3P<W>& n, const Vec3P<W>& dir) {
  return offset_ray_origin(p, leaving_side(n, dir));
}

// A point interpolated on a triangle, p_error its rounding's bound along n (the
// renderer's SurfacePacket::p_error): p moved p_error along n first, then as
// offset_ray_origin moves it. Waechter and Binder's offset scales with |p|, which
// covers a point's error only where the triangle's vertices are not much larger than
// p: on a large quad, points near the world origin carry the vertices' rounding
// (the renderer's shadow rays measured 11% of the light lost on a 120-unit tilted
// quad seen near the origin).
template <int W>
CORAY_SIMD_INLINE Vec3P<W> offset_surface_point(const Vec3P<W>& p, const Vec3P<W>& n, const vfloat<W>& p_error) {
  return offset_ray_origin(madd(n, p_error, p), n);
}

// As offset_ray_origin(p, n, dir), with the triangle's p_error.
template <int W>
CORAY_SIMD_INLINE Vec3P<W> offset_surface_point(const Vec3P<W>& p, const Vec3P<W>& n, const vfloat<W>& p_error,
                                                const Vec3P<W>& dir) {
  return offset_surface_point(p, leaving_side(n, dir), p_error);
}

CORAY_ISA_END
