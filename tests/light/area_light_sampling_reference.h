// A scalar double-precision reference of light/area_light_sampling.h (and of
// light/spherical_rectangle.h and light/disk_polar_sampling.h): the same estimators
// and the same per-point choice between the near-field sampler and area sampling,
// written plainly with std:: functions, for the lane-by-lane checks of
// area_light_sampling_cases.h. Its thresholds are area_light_detail's.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "light/lights.h"
#include "math/sampling.h"

namespace area_sampling_ref {

using D3 = std::array<double, 3>;
constexpr double kPi = std::numbers::pi;

inline D3 d3(const float v[3]) { return {v[0], v[1], v[2]}; }
inline D3 add(const D3& a, const D3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline D3 sub(const D3& a, const D3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline D3 mul(const D3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double dot(const D3& a, const D3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline D3 cross(const D3& a, const D3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double len(const D3& a) { return std::sqrt(dot(a, a)); }
inline D3 unit(const D3& a) { return mul(a, 1.0 / len(a)); }

// Spherical rectangle (Urena et al. 2013), the paper's formulas as they stand, in long
// double (x86: a 64-bit significand) so that they stay precise 1e-7 from the light.
using LD = long double;
struct SphRect {
  LD x0, y0, z0, x1, y1, b0, b1, g2g3, map_angle;
  double solid_angle;
};

inline SphRect sph_rect(const D3& corner, const D3& ex, const D3& ey, const D3& ez, double w, double h, const D3& p) {
  SphRect s;
  const D3 d = sub(corner, p);
  s.x0 = dot(d, ex), s.y0 = dot(d, ey), s.z0 = dot(d, ez);
  s.x1 = s.x0 + w, s.y1 = s.y0 + h;
  using L3 = std::array<LD, 3>;
  auto cr = [](const L3& a, const L3& b) -> L3 {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  auto un = [](const L3& a) -> L3 {
    const LD l = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    return {a[0] / l, a[1] / l, a[2] / l};
  };
  const L3 v00 = {s.x0, s.y0, s.z0}, v10 = {s.x1, s.y0, s.z0}, v11 = {s.x1, s.y1, s.z0}, v01 = {s.x0, s.y1, s.z0};
  const L3 n0 = un(cr(v00, v10)), n1 = un(cr(v10, v11)), n2 = un(cr(v11, v01)), n3 = un(cr(v01, v00));
  // The angle between -a and b, from both its sine and cosine.
  auto angle = [&](const L3& a, const L3& b) {
    const L3 c = cr(a, b);
    return std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), -(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]));
  };
  const LD g0 = angle(n0, n1), g1 = angle(n1, n2), g2 = angle(n2, n3), g3 = angle(n3, n0);
  s.b0 = n0[2], s.b1 = n2[2];
  s.g2g3 = g2 + g3;
  s.map_angle = g0 + g1 + g2 + g3 - 2.0L * std::numbers::pi_v<LD>;
  // Two triangles, Van Oosterom and Strackee.
  auto tri = [](const D3& a, const D3& b, const D3& c) {
    const double num = std::fabs(dot(a, cross(b, c)));
    const double la = len(a), lb = len(b), lc = len(c);
    return 2.0 * std::atan2(num, la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la);
  };
  const D3 d00 = {double(s.x0), double(s.y0), double(s.z0)}, d10 = {double(s.x1), double(s.y0), double(s.z0)},
           d11 = {double(s.x1), double(s.y1), double(s.z0)}, d01 = {double(s.x0), double(s.y1), double(s.z0)};
  s.solid_angle = tri(d00, d10, d11) + tri(d00, d11, d01);
  return s;
}

inline void sph_rect_sample(const SphRect& s, double u, double v, double& xu, double& yv) {
  const LD au = LD(u) * s.map_angle - s.g2g3;
  const LD fu = (std::cos(au) * s.b0 - s.b1) / std::sin(au);
  LD cu = std::copysign(1.0L / std::sqrt(fu * fu + s.b0 * s.b0), fu);
  cu = std::clamp(cu, -1.0L, 1.0L);
  const LD x = 1.0L - cu * cu > 0.0L ? -(cu * s.z0) / std::sqrt(1.0L - cu * cu) : (cu > 0 ? -1e300L : 1e300L) * s.z0;
  const LD xl = std::clamp(x, s.x0, s.x1);
  const LD dd = std::sqrt(xl * xl + s.z0 * s.z0);
  const LD h0 = s.y0 / std::sqrt(dd * dd + s.y0 * s.y0), h1 = s.y1 / std::sqrt(dd * dd + s.y1 * s.y1);
  const LD hv = h0 + LD(v) * (h1 - h0);
  const LD y = hv * hv < 1.0L ? hv * dd / std::sqrt(1.0L - hv * hv) : (hv > 0 ? s.y1 : s.y0);
  xu = double(xl);
  yv = double(std::clamp(y, s.y0, s.y1));
}

// The inverse of the map: (u, v) of the point (xu, yv, z0) of the rectangle, u the
// share of the solid angle of [x0, xu] x [y0, y1], v that of hv between h0 and h1.
inline void sph_rect_inverse(const SphRect& s, double xu, double yv, double& u, double& v) {
  auto omega = [&](double xa, double xb) {
    const D3 a = {double(s.x0), double(s.y0), double(s.z0)}, b = {xb, double(s.y0), double(s.z0)},
             c = {xb, double(s.y1), double(s.z0)}, d = {double(s.x0), double(s.y1), double(s.z0)};
    (void)xa;
    auto tri = [](const D3& p, const D3& q, const D3& r) {
      const double num = std::fabs(dot(p, cross(q, r)));
      const double lp = len(p), lq = len(q), lr = len(r);
      return 2.0 * std::atan2(num, lp * lq * lr + dot(p, q) * lr + dot(p, r) * lq + dot(q, r) * lp);
    };
    return tri(a, b, c) + tri(a, c, d);
  };
  u = xu <= double(s.x0) ? 0.0 : omega(double(s.x0), xu) / s.solid_angle;
  const double dd2 = xu * xu + double(s.z0) * double(s.z0);
  const double h0 = double(s.y0) / std::sqrt(dd2 + double(s.y0) * double(s.y0)),
               h1 = double(s.y1) / std::sqrt(dd2 + double(s.y1) * double(s.y1)), h = yv / std::sqrt(dd2 + yv * yv);
  v = (h - h0) / (h1 - h0);
}

struct Sample {
  bool valid = false;      // the light reaches the point with this sample
  bool near_field = false; // chosen sampler: solid angle / angle / polar (else area)
  double criterion = 1.0;  // the choice's measure over its threshold: near field where >= 1 (disk: > 1)
  D3 to_light{};           // from the point to the sample point
  double scale = 0.0;      // as LightSample::scale
  // The rectangle's solid-angle sampler: the map's (u, v) of a vector to the light,
  // from the light's frame (sph_rect_inverse).
  bool has_inverse = false;
  SphRect rect{};
  D3 ex{}, ey{};
  // The disk's polar sampler: its inverse (disk_polar_inverse).
  bool has_disk_inverse = false;
  D3 centre{}, normal{};
  double radius = 0.0;
  D3 point{};
  void inverse(const D3& to_light, double& u, double& v) const;
};

// The chord [lo, hi] of the disk (centre o from the foot, |o| = dist, radius R) along
// the unit direction (ex, ey) from the foot.
inline void disk_chord(double ex, double ey, double ox, double oy, double dist, double R, double& lo, double& hi) {
  const double eo = ex * ox + ey * oy;
  const double root = std::sqrt(std::max(eo * eo + R * R - dist * dist, 0.0));
  lo = std::max(eo - root, 0.0), hi = std::max(eo + root, lo);
}

// w = 1 - cos of the angle from the normal to a disk point rho from the foot, height h.
inline double one_minus_cos(double rho, double h) {
  const double r = std::sqrt(rho * rho + h * h);
  return rho * rho / (r * (r + h));
}

// Disk polar sampling about the foot, as light/disk_polar_sampling.h.
inline void disk_polar_sample(const D3& c, const D3& t1, const D3& t2, const D3& n, double R, const D3& p, double u,
                              double v, D3& to_light, double& solid_angle) {
  const D3 rel = sub(p, c);
  const double h = dot(rel, n), ox = -dot(rel, t1), oy = -dot(rel, t2), dist = std::hypot(ox, oy);
  double phi, jac;
  if (dist <= R) {
    phi = 2.0 * kPi * u - kPi, jac = 2.0 * kPi;
  } else {
    const double alpha = std::asin(R / dist), t = kPi * (u - 0.5);
    phi = std::atan2(oy, ox) + alpha * std::sin(t), jac = kPi * alpha * std::cos(t);
  }
  const double ex = std::cos(phi), ey = std::sin(phi);
  double lo, hi;
  disk_chord(ex, ey, ox, oy, dist, R, lo, hi);
  const double w_lo = one_minus_cos(lo, h), w_hi = one_minus_cos(hi, h);
  const double w = w_lo + v * (w_hi - w_lo);
  const double rho = std::clamp(h * std::sqrt(w * (2.0 - w)) / (1.0 - w), lo, hi);
  to_light = sub(add(mul(t1, rho * ex), mul(t2, rho * ey)), mul(n, h));
  solid_angle = jac * (w_hi - w_lo);
}

// The inverse of disk_polar_sample: (u, v) of the vector to_light from p.
inline void disk_polar_inverse(const D3& c, const D3& t1, const D3& t2, const D3& n, double R, const D3& p,
                               const D3& to_light, double& u, double& v) {
  const D3 rel = sub(p, c);
  const double h = dot(rel, n), ox = -dot(rel, t1), oy = -dot(rel, t2), dist = std::hypot(ox, oy);
  const double tx = dot(to_light, t1), ty = dot(to_light, t2);
  const double phi = std::atan2(ty, tx), rho = std::hypot(tx, ty);
  if (dist <= R) {
    u = (phi + kPi) / (2.0 * kPi);
  } else {
    const double alpha = std::asin(R / dist);
    double dphi = phi - std::atan2(oy, ox);
    dphi = std::remainder(dphi, 2.0 * kPi);
    u = std::asin(std::clamp(dphi / alpha, -1.0, 1.0)) / kPi + 0.5;
  }
  double lo, hi;
  disk_chord(std::cos(phi), std::sin(phi), ox, oy, dist, R, lo, hi);
  v = hi > lo ? (one_minus_cos(rho, h) - one_minus_cos(lo, h)) / (one_minus_cos(hi, h) - one_minus_cos(lo, h)) : 0.0;
}

inline void Sample::inverse(const D3& to, double& u, double& v) const {
  if (has_disk_inverse) {
    disk_polar_inverse(centre, ex, ey, normal, radius, point, to, u, v);
    return;
  }
  sph_rect_inverse(rect, dot(to, ex), dot(to, ey), u, v);
}

// The sample (su, sv) of `count` of a finalized area light at the point p, with the
// choice of sampler made from the double values and the given thresholds.
struct Thresholds {
  double min_solid_angle, disk_near_field, min_subtended_angle, right_angle_cos;
};

// mode: 0 chooses as the kernels do, 1 forces area sampling, 2 the near-field sampler
// (where the light type and shape have one).
inline Sample area_sample(const coray::LightParams& light, const D3& p, double su, double sv, const Thresholds& th,
                          int mode = 0) {
  using coray::LightType;
  Sample s;
  const double count = light.samples, I = light.intensity;
  const D3 origin = d3(light.position);
  if (I <= 0.0) return s;
  if (light.type == LightType::kLinear) {
    const D3 edge = d3(light.edge_u);
    const double length = len(edge);
    const D3 t = mul(edge, 1.0 / length);
    const D3 d = sub(origin, p);
    const double l0 = dot(d, t), l1 = l0 + length;
    const D3 foot = sub(d, mul(t, l0));
    const double dist = len(foot);
    const double theta0 = std::atan2(l0, dist), theta1 = std::atan2(l1, dist);
    s.criterion = dist > 1e-6 * length ? (theta1 - theta0) / th.min_subtended_angle : 0.0;
    if (mode != 1 && dist > 1e-6 * length && (mode == 2 || s.criterion >= 1.0)) {
      const double theta = theta0 + sv * (theta1 - theta0);
      const double l = std::clamp(dist * std::tan(theta), l0, l1);
      s.near_field = true;
      s.to_light = add(foot, mul(t, l));
      s.scale = I / length * (theta1 - theta0) / (dist * count);
      s.valid = true;
      return s;
    }
    s.to_light = sub(add(origin, mul(edge, sv)), p);
    const double d2 = dot(s.to_light, s.to_light);
    s.valid = d2 > 0.0;
    s.scale = s.valid ? I / count / d2 : 0.0;
    return s;
  }
  D3 normal, t1, t2;
  if (light.type == LightType::kDisk) {
    normal = d3(light.direction);
    float f1[3], f2[3];
    // The kernels' frame (point_light_eval.h), so that both map (su, sv) alike.
    const float sign = std::copysign(1.0f, light.direction[2]);
    const float a = -1.0f / (sign + light.direction[2]);
    const float b = light.direction[0] * light.direction[1] * a;
    f1[0] = 1.0f + sign * light.direction[0] * light.direction[0] * a, f1[1] = sign * b, f1[2] = -sign * light.direction[0];
    f2[0] = b, f2[1] = sign + light.direction[1] * light.direction[1] * a, f2[2] = -light.direction[1];
    t1 = d3(f1), t2 = d3(f2);
    const double h = dot(sub(p, origin), normal);
    if (!(h > 0.0)) return s;
    const D3 rel = sub(p, origin);
    const double planar = std::hypot(dot(rel, t1), dot(rel, t2));
    const double outside = std::max(planar - double(light.radius), 0.0);
    const double near = th.disk_near_field * light.radius;
    s.criterion = near * near / (outside * outside + h * h);
    if (mode != 1 && (mode == 2 || s.criterion > 1.0)) {
      double omega;
      disk_polar_sample(origin, t1, t2, normal, light.radius, p, su, sv, s.to_light, omega);
      s.near_field = true;
      s.has_disk_inverse = true, s.centre = origin, s.ex = t1, s.ey = t2, s.normal = normal;
      s.radius = light.radius, s.point = p;
      s.scale = I / (kPi * double(light.radius) * light.radius) * omega / count;
      s.valid = s.scale > 0.0;
      return s;
    }
    double dx, dy;
    {
      float fx, fy;
      coray::concentric_disk(float(su), float(sv), fx, fy);
      dx = fx, dy = fy;
    }
    s.to_light = sub(add(origin, add(mul(t1, dx * light.radius), mul(t2, dy * light.radius))), p);
  } else {
    const D3 u = d3(light.edge_u), v = d3(light.edge_v);
    normal = unit(cross(u, v));
    s.criterion = 0.0;
    const double lu = len(u), lv = len(v), uv = dot(u, v);
    if (std::fabs(uv) <= th.right_angle_cos * lu * lv) {
      const D3 vp = sub(v, mul(u, uv / (lu * lu)));
      const D3 ex = unit(u), ey = unit(vp), ez = cross(ex, ey);
      const SphRect r = sph_rect(origin, ex, ey, ez, lu, len(vp), p);
      if (!(r.z0 < 0.0L)) return s;
      s.criterion = r.solid_angle / th.min_solid_angle;
      if (mode != 1 && (mode == 2 || s.criterion >= 1.0)) {
        double xu, yv;
        sph_rect_sample(r, su, sv, xu, yv);
        s.near_field = true;
        s.has_inverse = true, s.rect = r, s.ex = ex, s.ey = ey;
        s.to_light = add(add(mul(ex, xu), mul(ey, yv)), mul(ez, double(r.z0)));
        s.scale = I / (lu * len(vp)) * r.solid_angle / count;
        s.valid = true;
        return s;
      }
    }
    s.to_light = sub(add(origin, add(mul(u, su), mul(v, sv))), p);
  }
  const double d2 = dot(s.to_light, s.to_light);
  if (!(d2 > 0.0)) return s;
  const double cos_light = -dot(s.to_light, normal) / std::sqrt(d2);
  if (!(cos_light > 0.0)) return s;
  s.valid = true;
  s.scale = I * cos_light / (count * d2);
  return s;
}

}  // namespace area_sampling_ref
