// Vec3P<W>: a 3-vector of W lanes (structure of arrays), for the shading kernels.
// Operators read like scalar code; every operation is lane-wise.
#pragma once
#include "simd/simd.h"

CORAY_ISA_BEGIN

template <int W>
struct Vec3P {
  vfloat<W> x, y, z;
  Vec3P() = default;
  CORAY_SIMD_INLINE Vec3P(const vfloat<W>& x_, const vfloat<W>& y_, const vfloat<W>& z_) : x(x_), y(y_), z(z_) {}
  CORAY_SIMD_INLINE static Vec3P broadcast(const float v[3]) { return {vfloat<W>(v[0]), vfloat<W>(v[1]), vfloat<W>(v[2])}; }
  CORAY_SIMD_INLINE static Vec3P splat(float v) { return {vfloat<W>(v), vfloat<W>(v), vfloat<W>(v)}; }
  CORAY_SIMD_INLINE const vfloat<W>& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  CORAY_SIMD_INLINE vfloat<W>& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

template <int W>
CORAY_SIMD_INLINE Vec3P<W> operator+(const Vec3P<W>& a, const Vec3P<W>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <int W>
CORAY_SIMD_INLINE Vec3P<W> operator-(const Vec3P<W>& a, const Vec3P<W>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <int W>
CORAY_SIMD_INLINE Vec3P<W> operator-(const Vec3P<W>& a) { return {-a.x, -a.y, -a.z}; }
template <int W>
CORAY_SIMD_INLINE Vec3P<W> operator*(const Vec3P<W>& a, const vfloat<W>& s) { return {a.x * s, a.y * s, a.z * s}; }
template <int W>
CORAY_SIMD_INLINE Vec3P<W> operator*(const Vec3P<W>& a, const Vec3P<W>& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
template <int W>
CORAY_SIMD_INLINE Vec3P<W>& operator+=(Vec3P<W>& a, const Vec3P<W>& b) { return a = a + b; }

template <int W>
CORAY_SIMD_INLINE vfloat<W> dot(const Vec3P<W>& a, const Vec3P<W>& b) { return madd(a.x, b.x, madd(a.y, b.y, a.z * b.z)); }

template <int W>
CORAY_SIMD_INLINE Vec3P<W> cross(const Vec3P<W>& a, const Vec3P<W>& b) {
  return {msub(a.y, b.z, a.z * b.y), msub(a.z, b.x, a.x * b.z), msub(a.x, b.y, a.y * b.x)};
}

// a + s * b
template <int W>
CORAY_SIMD_INLINE Vec3P<W> madd(const Vec3P<W>& b, const vfloat<W>& s, const Vec3P<W>& a) {
  return {madd(b.x, s, a.x), madd(b.y, s, a.y), madd(b.z, s, a.z)};
}

// Unit vector (exact sqrt and division: shading directions feed Fresnel and pow).
// A zero vector gives NaN; callers mask such lanes.
template <int W>
CORAY_SIMD_INLINE Vec3P<W> normalize(const Vec3P<W>& a) {
  const vfloat<W> inv = vfloat<W>(1.0f) / sqrt(dot(a, a));
  return a * inv;
}

template <int W>
CORAY_SIMD_INLINE Vec3P<W> select(const vmask<W>& m, const Vec3P<W>& a, const Vec3P<W>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

// Mirror direction of d about the unit normal n: d - 2 (d.n) n.
template <int W>
CORAY_SIMD_INLINE Vec3P<W> reflect(const Vec3P<W>& d, const Vec3P<W>& n) {
  return madd(n, vfloat<W>(-2.0f) * dot(d, n), d);
}

// A unit vector perpendicular to the unit vector n, continuous except where n.z
// changes sign (Duff et al. 2017, "Building an orthonormal basis, revisited").
template <int W>
CORAY_SIMD_INLINE Vec3P<W> any_perpendicular(const Vec3P<W>& n) {
  using V = vfloat<W>;
  const V sign = select(n.z >= V(0.0f), V(1.0f), V(-1.0f));
  const V a = V(-1.0f) / (sign + n.z);
  return {madd(sign * n.x, n.x * a, V(1.0f)), sign * n.x * n.y * a, -sign * n.x};
}

CORAY_ISA_END
