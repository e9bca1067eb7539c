// Polar sampling of a disk about the foot of each lane's point, with an exact density
// and a bounded weight, for W points at once (the near-field sampler of disk lights,
// light/area_light_sampling.h).
//
// With the point at height h > 0 above the disk's plane and f its foot there, a disk
// point at distance rho from f in the azimuth phi is seen at angle theta from the
// normal, cos(theta) = h / sqrt(rho^2 + h^2), and the solid angle element is
// d(omega) = sin(theta) d(theta) d(phi) = dw d(phi) with w = 1 - cos(theta). Along phi
// the disk is the chord rho in [lo, hi] (lo = 0 when f is inside the disk), so
//   1. phi: uniform over the circle (f inside the disk), J = 2 pi; or, with the disk
//      seen in the window centre +- half_width (half_width = asin(R / D), D the
//      distance from f to the centre), phi = centre + half_width sin(t), t uniform in
//      [-pi/2, pi/2], J = pi half_width cos(t) (this removes the square-root ends of
//      the chord length at the window's edges, as area_light_reference.h does);
//   2. w uniform in [w(lo), w(hi)], and rho from it.
// The density is 1 / (J (w_hi - w_lo)) per steradian, so a sample's weight (its
// luminance times solid angle share) is L J (w_hi - w_lo) / count, at most
// 2 pi L / count. (u, v) -> (phi, w) is a product of monotonic maps, so stratified
// (u, v) stay stratified.
//
// Precision: w = rho^2 / (r (r + h)) keeps its relative precision for small angles and
// cos = h / r for angles near pi/2; rho = h sqrt(w (2 - w)) / cos uses the two
// interpolated forms (the one that is small is the precise one), so points at 1e-6 of
// the radius above a disk still land within about 1e-4 of the radius of their place.
#pragma once
#include <numbers>

#include "math/vec3_packet.h"
#include "simd/fast_math.h"

CORAY_ISA_BEGIN

template <int W>
struct DiskPolar {
  vfloat<W> h;            // height above the plane (> 0 on the lit side)
  vfloat<W> ox, oy;       // the centre relative to the foot, in the disk's frame (t1, t2)
  vfloat<W> d2;           // ox^2 + oy^2
  vfloat<W> centre;       // azimuth of the centre
  vfloat<W> half_width;   // of the window; pi when the foot is inside the disk
  vmask<W> full;          // foot inside the disk: phi over the whole circle
  vfloat<W> nearest2;     // squared distance to the nearest disk point
};

// centre, t1, t2, n: the disk (n = t1 x t2, the side it emits to), radius R.
template <int W>
inline DiskPolar<W> disk_polar(const float centre[3], const float t1[3], const float t2[3], const float n[3],
                               float radius, const Vec3P<W>& p) {
  using V = vfloat<W>;
  DiskPolar<W> s;
  const Vec3P<W> rel = p - Vec3P<W>::broadcast(centre);
  s.h = dot(rel, Vec3P<W>::broadcast(n));
  s.ox = -dot(rel, Vec3P<W>::broadcast(t1));
  s.oy = -dot(rel, Vec3P<W>::broadcast(t2));
  s.d2 = madd(s.ox, s.ox, s.oy * s.oy);
  const V r2(radius * radius);
  s.full = s.d2 <= r2;
  s.centre = fast_atan2(s.oy, s.ox);
  // asin(R / D) = atan2(R, sqrt(D^2 - R^2)).
  s.half_width = select(s.full, V(float(std::numbers::pi)),
                        fast_atan2(V(radius), sqrt(max(s.d2 - r2, V(0.0f)))));
  const V outside = max(sqrt(s.d2) - V(radius), V(0.0f));
  s.nearest2 = madd(outside, outside, s.h * s.h);
  return s;
}

// The sample for (u, v): the vector from the point to the disk point as in-plane
// components (along t1, t2; the normal component is -h) and J (w_hi - w_lo), the
// solid angle share (weight / (L / count)); 0 where the chord is empty (rounding at
// the window's edges).
template <int W>
inline void sample_disk_polar(const DiskPolar<W>& s, float radius, const vfloat<W>& u, const vfloat<W>& v,
                              vfloat<W>& to_x, vfloat<W>& to_y, vfloat<W>& solid_angle) {
  using V = vfloat<W>;
  constexpr float kPi = float(std::numbers::pi);
  V sin_t, cos_t;
  fast_sincos(V(kPi) * (u - V(0.5f)), sin_t, cos_t);
  const V phi = select(s.full, madd(V(2.0f * kPi), u, V(-kPi)), madd(s.half_width, sin_t, s.centre));
  const V jacobian = select(s.full, V(2.0f * kPi), V(kPi) * s.half_width * max(cos_t, V(0.0f)));
  V ey, ex;
  fast_sincos(phi, ey, ex);
  // The chord: |rho e - o| = R.
  const V eo = madd(ex, s.ox, ey * s.oy);
  const V disc = max(madd(eo, eo, V(radius * radius) - s.d2), V(0.0f));
  const V root = sqrt(disc);
  const V lo = max(eo - root, V(0.0f)), hi = max(eo + root, lo);
  const V h2 = s.h * s.h;
  const V r_lo = sqrt(madd(lo, lo, h2)), r_hi = sqrt(madd(hi, hi, h2));
  const V w_lo = lo * lo / (r_lo * (r_lo + s.h)), w_hi = hi * hi / (r_hi * (r_hi + s.h));
  const V c_lo = s.h / r_lo, c_hi = s.h / r_hi;
  const V w = madd(v, w_hi - w_lo, w_lo), c = madd(v, c_hi - c_lo, c_lo);
  V rho = s.h * sqrt(max(w * (V(2.0f) - w), V(0.0f))) / c;
  rho = select(isnan(rho), hi, rho);
  rho = min(max(rho, lo), hi);
  to_x = rho * ex;
  to_y = rho * ey;
  solid_angle = jacobian * max(w_hi - w_lo, V(0.0f));
}

CORAY_ISA_END
