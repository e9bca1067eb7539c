// Closed-form illuminance from area sources, in double precision: the reference values
// that the renderer's stratified estimates (light/area_light_sampling.h) are
// checked against by tests/render/render_analytic_test.cpp and measured against by
// bench/area_light_bench.cpp. Not used by any kernel.
//
// Units as in lights.h: luminance L in cd/m^2, intensity in cd, illuminance E in
// lux. A Lambertian plane of reflectance rho under illuminance E has luminance
// rho * E / pi.
//
//   polygon_illuminance        Lambert's formula for a uniform Lambertian polygon
//                              (kRectangle is a parallelogram): exact.
//   disk_illuminance_parallel  a Lambertian disk parallel to the receiving plane, at
//                              any offset from its axis: exact (the form factor of a
//                              differential area to a parallel coaxial or offset
//                              disk, Howell's catalogue B-13).
//   segment_illuminance        a segment of isotropic elements (kLinear), receiver
//                              of any orientation: exact.
//   parallel_region_illuminance  a Lambertian emitter covering any region of a plane
//                              parallel to the receiving plane (a source partly
//                              hidden by an occluder, say), as a 1D integral over the
//                              azimuth of closed-form radial integrals: numerical in
//                              one dimension only, error set by `steps`.
//   clipped_polygon_illuminance  any planar Lambertian polygon, also one partly behind
//                              the receiver's tangent plane (grazing receivers):
//                              clipped to the half-space in front, then Lambert: exact.
//   clipped_segment_illuminance  the same for a segment: exact; on the segment's line
//                              (d = 0) the limit I/len (n.t) (1/|l0| - 1/|l1|) form.
//   disk_polygon               the vertices of a regular n-gon inscribed in a disk
//                              (with clipped_polygon_illuminance a disk at any
//                              receiver orientation: area error 2 pi^2 / (3 n^2), 4e-7
//                              relative at n = 4096, and less for the illuminance).
// Each states when it holds; outside that (a source partly behind the receiver's
// tangent plane for the unclipped forms) it gives a wrong value, not an error.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

namespace coray {

using RefVec3 = std::array<double, 3>;

namespace area_reference_detail {
inline double dot(const RefVec3& a, const RefVec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline RefVec3 sub(const RefVec3& a, const RefVec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline RefVec3 cross(const RefVec3& a, const RefVec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
}  // namespace area_reference_detail

// Illuminance at x (unit normal n) from a uniform Lambertian polygon of luminance L
// with vertices `verts` in order (either winding): E = L/2 * |sum_i angle(u_i, u_i+1)
// n . unit(u_i x u_i+1)|, u_i = verts[i] - x. Holds when the polygon is planar, x sees
// its emitting side, and it lies wholly in front of x's tangent plane.
inline double polygon_illuminance(std::span<const RefVec3> verts, const RefVec3& x, const RefVec3& n, double L) {
  using namespace area_reference_detail;
  double sum = 0.0;
  const std::size_t count = verts.size();
  for (std::size_t i = 0; i < count; ++i) {
    const RefVec3 a = sub(verts[i], x), b = sub(verts[(i + 1) % count], x);
    const RefVec3 c = cross(a, b);
    const double lc = std::sqrt(dot(c, c));
    if (lc == 0.0) continue;  // an edge pointing at x subtends no angle
    const double cos_ab = std::clamp(dot(a, b) / std::sqrt(dot(a, a) * dot(b, b)), -1.0, 1.0);
    sum += std::acos(cos_ab) * dot(n, c) / lc;
  }
  return std::fabs(0.5 * L * sum);
}

// Illuminance on a plane parallel to a Lambertian disk (luminance L, radius R) that
// faces it from distance h, at horizontal distance `offset` from the disk's axis:
// E = pi L / 2 * (1 - (a^2 + h^2 - R^2) / sqrt((a^2 + h^2 + R^2)^2 - 4 R^2 a^2)),
// a = offset; on the axis pi L R^2 / (R^2 + h^2) = I / (R^2 + h^2) for I = L pi R^2.
inline double disk_illuminance_parallel(double L, double R, double h, double offset) {
  const double a2 = offset * offset, h2 = h * h, r2 = R * R;
  const double s = a2 + h2 + r2;
  return 0.5 * std::numbers::pi * L * (1.0 - (a2 + h2 - r2) / std::sqrt(s * s - 4.0 * r2 * a2));
}

// Illuminance at x (unit normal n) from the segment a..b of isotropic elements with
// intensity_per_length cd/m (kLinear: intensity / length): with t the unit direction
// a -> b, c = the foot of x on the line minus x (|c| = d > 0) and l the signed
// distance along t from the foot,
//   E = intensity_per_length * [(n.c) l / (d^2 sqrt(d^2 + l^2)) - (n.t) / sqrt(d^2 + l^2)]
// between the ends. Holds when the whole segment is in front of x's tangent plane and
// x is not on the segment's line.
inline double segment_illuminance(const RefVec3& a, const RefVec3& b, double intensity_per_length, const RefVec3& x,
                                  const RefVec3& n) {
  using namespace area_reference_detail;
  const RefVec3 ab = sub(b, a);
  const double len = std::sqrt(dot(ab, ab));
  if (len == 0.0) return 0.0;
  const RefVec3 t = {ab[0] / len, ab[1] / len, ab[2] / len};
  const double l0 = dot(sub(a, x), t), l1 = l0 + len;
  const RefVec3 ax = sub(a, x);
  const RefVec3 c = {ax[0] - l0 * t[0], ax[1] - l0 * t[1], ax[2] - l0 * t[2]};
  const double d2 = dot(c, c), nc = dot(n, c), nt = dot(n, t);
  auto primitive = [&](double l) {
    const double r = std::sqrt(d2 + l * l);
    return nc * l / (d2 * r) - nt / r;
  };
  return intensity_per_length * (primitive(l1) - primitive(l0));
}

// Illuminance at x (unit normal n) from a uniform Lambertian planar polygon of
// luminance L seen from its emitting side, whatever its position relative to x's
// tangent plane: the polygon clipped to {y : n.(y - x) >= 0} (Sutherland-Hodgman),
// then Lambert's formula.
inline double clipped_polygon_illuminance(std::span<const RefVec3> verts, const RefVec3& x, const RefVec3& n,
                                          double L) {
  using namespace area_reference_detail;
  std::vector<RefVec3> clipped;
  const std::size_t count = verts.size();
  for (std::size_t i = 0; i < count; ++i) {
    const RefVec3& a = verts[i];
    const RefVec3& b = verts[(i + 1) % count];
    const double da = dot(n, sub(a, x)), db = dot(n, sub(b, x));
    if (da >= 0.0) clipped.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) {
      const double t = da / (da - db);
      clipped.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])});
    }
  }
  if (clipped.size() < 3) return 0.0;
  return polygon_illuminance(clipped, x, n, L);
}

// segment_illuminance for the part of a..b in front of x's tangent plane; a point on
// the segment's line but off the segment gets the limit of the formula (d -> 0):
// intensity_per_length * (n.t) * (1/l0 - 1/l1) with l the signed distances along t.
inline double clipped_segment_illuminance(const RefVec3& a, const RefVec3& b, double intensity_per_length,
                                          const RefVec3& x, const RefVec3& n) {
  using namespace area_reference_detail;
  const double da = dot(n, sub(a, x)), db = dot(n, sub(b, x));
  if (da <= 0.0 && db <= 0.0) return 0.0;
  RefVec3 a1 = a, b1 = b;
  if ((da > 0.0) != (db > 0.0)) {
    const double t = da / (da - db);
    const RefVec3 m = {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
    (da > 0.0 ? b1 : a1) = m;
  }
  const RefVec3 ab = sub(b1, a1);
  const double len = std::sqrt(dot(ab, ab));
  if (len == 0.0) return 0.0;
  const RefVec3 t = {ab[0] / len, ab[1] / len, ab[2] / len};
  const double l0 = dot(sub(a1, x), t);
  const RefVec3 ax = sub(a1, x);
  const RefVec3 c = {ax[0] - l0 * t[0], ax[1] - l0 * t[1], ax[2] - l0 * t[2]};
  if (dot(c, c) <= 1e-24 * len * len) {
    // On the line: the elements all lie along t from x (l0 and l1 of one sign).
    const double l1 = l0 + len;
    if (l0 * l1 <= 0.0) return INFINITY;
    return intensity_per_length * std::fabs(dot(n, t)) * std::fabs(1.0 / l0 - 1.0 / l1);
  }
  return std::max(0.0, segment_illuminance(a1, b1, intensity_per_length, x, n));
}

// The n vertices of a regular polygon inscribed in the disk of centre c, unit normal
// `normal` and radius R, counter-clockwise about the normal.
inline std::vector<RefVec3> disk_polygon(const RefVec3& c, const RefVec3& normal, double R, int n) {
  using namespace area_reference_detail;
  const RefVec3 helper = std::fabs(normal[0]) < 0.9 ? RefVec3{1.0, 0.0, 0.0} : RefVec3{0.0, 1.0, 0.0};
  RefVec3 t1 = cross(helper, normal);
  const double l1 = std::sqrt(dot(t1, t1));
  t1 = {t1[0] / l1, t1[1] / l1, t1[2] / l1};
  const RefVec3 t2 = cross(normal, t1);
  std::vector<RefVec3> v(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double phi = 2.0 * std::numbers::pi * double(i) / double(n);
    const double a = R * std::cos(phi), b = R * std::sin(phi);
    v[std::size_t(i)] = {c[0] + a * t1[0] + b * t2[0], c[1] + a * t1[1] + b * t2[1], c[2] + a * t1[2] + b * t2[2]};
  }
  return v;
}

// Up to four radial intervals [lo, hi] (0 <= lo <= hi) of a region along one azimuth.
struct RadialIntervals {
  int count = 0;
  double lo[4], hi[4];
  void add(double a, double b) {
    if (count < 4 && b > a) lo[count] = a, hi[count] = b, ++count;
  }
};

// Illuminance at a point from a Lambertian emitter of luminance L covering a region
// of the plane at distance h in front of it, parallel to its tangent plane (the
// emitter facing the point). In polar coordinates (rho, phi) about the point's foot
// on that plane, cos = h / r at both ends, so the radial integral is closed:
//   E = L/2 * integral over phi of sum over the region's intervals along phi of
//       h^2 / (lo^2 + h^2) - h^2 / (hi^2 + h^2).
// radial(ux, uy) returns the region's intervals along the unit direction (ux, uy) of
// the plane's 2D coordinates (RadialIntervals).
//
// The azimuth integral takes `steps` midpoints. Without a window (half_width >= pi)
// they cover the full circle: exact to rounding for a smooth periodic integrand (a
// disk around the foot), error falling as steps^-2 where the region has corners
// (about 1e-6 relative at 4096 steps for the bench's rectangles). A region seen from
// outside lies within the window phi_centre +- half_width (a disk of radius R at
// distance D: half_width = asin(R / D)); there the midpoints are taken in t with
// phi = phi_centre + half_width sin(t), which removes the square-root kinks of the
// interval ends where the rays graze the window's edges (a whole disk: exact to
// rounding from 256 steps on; the plain midpoint rule gave 5e-5 at 4096).
template <typename Radial>
double parallel_region_illuminance(double L, double h, Radial&& radial, int steps = 4096, double phi_centre = 0.0,
                                   double half_width = std::numbers::pi) {
  const double h2 = h * h;
  auto at = [&](double phi) {
    const RadialIntervals r = radial(std::cos(phi), std::sin(phi));
    double sum = 0.0;
    for (int k = 0; k < r.count; ++k) sum += h2 / (r.lo[k] * r.lo[k] + h2) - h2 / (r.hi[k] * r.hi[k] + h2);
    return sum;
  };
  double sum = 0.0;
  if (half_width >= std::numbers::pi) {
    const double dphi = 2.0 * std::numbers::pi / double(steps);
    for (int i = 0; i < steps; ++i) sum += at((double(i) + 0.5) * dphi) * dphi;
  } else {
    const double dt = std::numbers::pi / double(steps);
    for (int i = 0; i < steps; ++i) {
      const double t = -0.5 * std::numbers::pi + (double(i) + 0.5) * dt;
      sum += at(phi_centre + half_width * std::sin(t)) * half_width * std::cos(t) * dt;
    }
  }
  return 0.5 * L * sum;
}

}  // namespace coray
