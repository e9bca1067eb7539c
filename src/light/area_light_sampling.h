// Area lights (kRectangle, kDisk, kLinear; lights.h), and parallel lights with a disk
// (angular_radius > 0, the sun: light/sun_disk_sampling.h, directions uniform in the
// disk's cone, distance +inf), for a packet of shading points:
// AreaLightSampler sets up one light for the W points once, then sample(su, sv) gives
// one of `count` stratified points per lane as a LightSample. The estimate of the
// illuminance is the sum over the count samples of scale * cos(theta) * visibility,
// theta the angle between the receiver's normal and wi. (su, sv) in [0,1)^2 come from
// the renderer's correlated multi-jittered pattern (render/integrator_impl.h
// area_sample_points; sv is the coordinate with exactly `count` strata). Every map
// below is area-preserving from the unit square, so the stratification carries over.
//
// Estimators, per lane (L the luminance, Omega a solid angle, N = count):
//
//   rectangle, solid angle (spherical rectangle, light/spherical_rectangle.h):
//     directions uniform over the rectangle's solid angle Omega, scale = L Omega / N.
//     Its variance comes from the receiver's cosine and the visibility alone; one
//     sample's weight is at most 2 pi L / N however close the point is.
//   disk, polar about the foot (light/disk_polar_sampling.h): the azimuth phi about
//     the foot of the perpendicular from the point to the disk's plane, uniform
//     (or in the window the disk subtends, through phi = centre + half_width sin(t),
//     t uniform), and along phi the direction uniform in solid angle over the chord:
//     an exact density, scale = L J(phi) (w_hi - w_lo) / N with w = 1 - cos(angle
//     from the normal) at the chord's ends and J = 2 pi (or pi half_width cos t), at
//     most 2 pi L / N. Not uniform in solid angle (the weight varies with phi), so it
//     gains in the near field only, and area sampling is used from a distance of the
//     radius on (below). Measured against the alternatives (tests and
//     docs/rendering.md): uniform solid-angle sampling of the spherical rectangle of
//     the disk's bounding square with the points outside the disk rejected was exact
//     and bounded too, but its rejected corners break the stratification: at height
//     1 over a disk of radius 0.4 its relative RMSE was 0.096 at 16 samples against
//     0.011 for area sampling; the spherical ellipse of Guillen et al. (2017) is
//     uniform but needs numerical inversion of elliptic integrals.
//   linear, subtended angle: the point at angle theta = theta0 + sv dtheta seen from
//     the lane's point, between the angles theta0, theta1 of the segment's ends from
//     the foot of the perpendicular (distance d): dl / r^2 = dtheta / d, so
//     scale = (intensity / length) dtheta / (d N), at most pi intensity / (length d N)
//     (the illuminance itself grows as 1/d near the line).
//   area (the far field, and parallelograms that are not rectangles): points uniform
//     over the area A (the disk by the concentric map, the segment by length),
//     scale = I cos(theta_light) / (r^2 N) (I = intensity; cos 1 for the segment).
//     Unbounded as r -> 0 (infinite variance for a point on a light's plane next to
//     it), but exact in density and, far away, as good as solid-angle sampling.
//
// The choice is per lane: the rectangle by solid angle where Omega >= kMinSolidAngle
// sr, the segment by angle where dtheta >= kMinSubtendedAngle rad, the disk by polar
// sampling where the point is nearer than kDiskNearField radii to the disk; area
// sampling elsewhere. Measured (16 correlated multi-jittered samples, 512 patterns, a
// receiver facing the light; relative RMS error / mean error of E, float kernels):
//   rectangle 1 x 0.6 m: solid angle 4x below area in RMS from Omega = 2 sr
//     (0.0068 / 0.028) down to 6e-6 sr (2.7e-6 / 8.5e-6); float's bias of the
//     solid-angle map stays below 2e-6 there and reaches 1.6e-6 at 6e-7 sr and 1.2e-5
//     at 6e-8 sr, where area sampling's RMS is lower: the switch is at 1e-5 sr.
//   segment 1.2 m: angle 3x below length in RMS from dtheta = 2.2 rad (0.0069 /
//     0.021) to 1.2e-3 rad (8.1e-7 / 2.0e-6), equal near 4e-4 rad (the float floor,
//     7.8e-7): the switch is at 5e-4 rad.
//   disk (stratified 4 x 4, double precision, radius 1; polar / area, over offsets
//     0, 0.5, 0.95, 1.5 and 4 from the axis): at height 0.3 0.020 to 0.091 against
//     0.046 to 0.48 (area better only 4 off the axis, 3 radii from the disk); at
//     height 1 0.006 to 0.14 against 0.041 to 0.099 (alike: the switch); at height 3
//     0.0009 to 0.21 against 0.009 to 0.024 (area better but on the axis): the polar
//     weights vary with the azimuth, which does not average out far away. The switch
//     is at a distance of one radius from the disk's nearest point.
// Cost: one sample of the solid-angle map costs about 1.3x an area sample in the
// renderer (area_light_bench, shadow rays included), less than its gain in samples.
//
// Rectangles: the solid-angle map needs perpendicular edges. A parallelogram whose
// edges are perpendicular within |cos| <= 1e-5 is sampled as the rectangle of edge_u
// and the part of edge_v perpendicular to it (the same area; the shapes differ by
// that shear, 1e-5 of the area, a bias below 1e-5); other parallelograms are sampled
// by area at every distance (exact, the near-field variance stays; check_light
// accepts any parallelogram).
//
// Degenerate points give no NaN or infinity: behind a one-sided light or in its plane
// the lane is masked; on a segment's line (d = 0) area sampling is used, whose
// weight is finite off the segment and masked on it (r = 0).
#pragma once
#include <cmath>
#include <cstdint>
#include <numbers>

#include "light/disk_polar_sampling.h"
#include "light/lights.h"
#include "light/point_light_eval.h"
#include "light/spherical_rectangle.h"
#include "light/sun_disk_sampling.h"
#include "math/sampling_packet.h"

CORAY_ISA_BEGIN

namespace area_light_detail {
constexpr float kMinSolidAngle = 1e-5f;      // sr: below it the rectangle is sampled by area
constexpr float kDiskNearField = 1.0f;       // radii: from there on the disk is sampled by area
constexpr float kMinSubtendedAngle = 5e-4f;  // rad: below it the segment is sampled by length
constexpr float kRightAngleCos = 1e-5f;      // |cos| of the edges' angle taken as perpendicular

inline float length3(const float a[3]) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
inline void cross3(const float a[3], const float b[3], float c[3]) {
  c[0] = a[1] * b[2] - a[2] * b[1], c[1] = a[2] * b[0] - a[0] * b[2], c[2] = a[0] * b[1] - a[1] * b[0];
}

// The solid-angle frame of a rectangle light (false for a parallelogram that is not
// one).
inline bool light_rectangle(const LightParams& light, LightRectangle& rect) {
  const float* u = light.edge_u;
  const float* v = light.edge_v;
  const float lu = length3(u), lv = length3(v);
  const float uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  if (!(std::fabs(uv) <= kRightAngleCos * lu * lv)) return false;
  float v_perp[3];
  for (int a = 0; a < 3; ++a) v_perp[a] = v[a] - uv / (lu * lu) * u[a];
  const float lvp = length3(v_perp);
  for (int a = 0; a < 3; ++a) {
    rect.corner[a] = light.position[a];
    rect.ex[a] = u[a] / lu, rect.ey[a] = v_perp[a] / lvp;
  }
  cross3(rect.ex, rect.ey, rect.ez);
  const float lz = length3(rect.ez);
  for (int a = 0; a < 3; ++a) rect.ez[a] /= lz;
  rect.width = lu, rect.height = lvp;
  return true;
}
}  // namespace area_light_detail

template <int W>
class AreaLightSampler {
 public:
  using V = vfloat<W>;

  // light: finalized, light_is_sampled() (an area type or a sun disk); p: the lanes'
  // points; active: the lanes to light; count: the samples each lane takes (each
  // sample's weight is 1 / count), the light's own `samples` unless the render scales them.
  AreaLightSampler(const LightParams& light, const Vec3P<W>& p, const vmask<W>& active)
      : AreaLightSampler(light, p, active, light.samples) {}
  AreaLightSampler(const LightParams& light, const Vec3P<W>& p, const vmask<W>& active, uint32_t count)
      : light_(light), p_(p), count_(float(count)) {
    using namespace area_light_detail;
    mask_ = active & vmask<W>(light.intensity > 0.0f);
    solid_ = vmask<W>(false);
    scale_solid_ = V(0.0f);
    const bool exact_only = light.area_sampling == AreaSampling::kArea;
    if (light.type == LightType::kParallel) {
      sun_ = sun_disk_frame(light);
      scale_solid_ = V(sun_.weight / count_);
      solid_ = mask_;
    } else if (light.type == LightType::kLinear) {
      const float len = length3(light.edge_u);
      for (int a = 0; a < 3; ++a) t_[a] = light.edge_u[a] / len;
      length_ = len;
      const Vec3P<W> t = Vec3P<W>::broadcast(t_);
      const Vec3P<W> d = Vec3P<W>::broadcast(light.position) - p;
      l0_ = dot(d, t);
      foot_ = d - t * l0_;  // from the point to the nearest point of the line
      const V d2 = dot(foot_, foot_);
      dist_ = sqrt(d2);
      const V l1 = l0_ + V(len);
      theta0_ = fast_atan2(l0_, dist_);
      dtheta_ = fast_atan2(dist_ * V(len), madd(l0_, l1, d2));
      if (!exact_only)
        solid_ = mask_ & (dist_ > V(1e-6f * len)) & (dtheta_ >= V(kMinSubtendedAngle)) & isfinite(dtheta_);
      scale_solid_ = V(light.intensity / (len * count_)) * dtheta_ / select(solid_, dist_, V(1.0f));
    } else if (light.type == LightType::kDisk) {
      for (int a = 0; a < 3; ++a) ez_[a] = light.direction[a];
      light_tangent_frame(light.direction, ex_, ey_);  // ex_ x ey_ = direction
      disk_ = disk_polar<W>(light.position, ex_, ey_, ez_, light.radius, p);
      mask_ &= disk_.h > V(0.0f);  // one-sided: nothing behind the disk or in its plane
      const float r = kDiskNearField * light.radius;
      if (!exact_only) solid_ = mask_ & (disk_.nearest2 < V(r * r));
      scale_solid_ = V(light.intensity / (float(std::numbers::pi) * light.radius * light.radius * count_));
    } else {
      cross3(light.edge_u, light.edge_v, ez_);  // the emitting side's normal
      const float lz = length3(ez_);
      for (int a = 0; a < 3; ++a) ez_[a] /= lz;
      LightRectangle rect;
      if (light_rectangle(light, rect)) {
        for (int a = 0; a < 3; ++a) ex_[a] = rect.ex[a], ey_[a] = rect.ey[a], ez_[a] = rect.ez[a];
        sr_ = spherical_rectangle<W>(rect, p);
        mask_ &= sr_.z0 < V(0.0f);  // one-sided: nothing behind the light or in its plane
        if (!exact_only) solid_ = mask_ & sr_.valid & (sr_.solid_angle >= V(kMinSolidAngle));
        scale_solid_ = V(light.intensity / (rect.width * rect.height * count_)) * sr_.solid_angle;
      }
    }
    area_ = andnot(solid_, mask_);
  }

  // Sample (su, sv) of the `count` of every lane.
  LightSample<W> sample(const V& su, const V& sv) const {
    LightSample<W> s;
    s.mask = mask_;
    if (light_.type == LightType::kParallel) {
      V profile;
      sample_sun_disk<W>(sun_, su, sv, s.wi, profile);
      s.distance = V::pos_inf();
      const V scale = scale_solid_ * profile;
      s.mask &= scale > V(0.0f);
      s.scale = select(s.mask, scale, V(0.0f));
      return s;
    }
    Vec3P<W> to_light = Vec3P<W>::splat(0.0f);
    if (any(area_)) to_light = area_point(su, sv) - p_;
    V scale = scale_solid_;
    if (any(solid_)) {
      Vec3P<W> local;
      V share(1.0f);
      solid_angle_direction(su, sv, local, share);
      to_light = select(solid_, local, to_light);
      scale = scale * share;
    }
    const V d2 = dot(to_light, to_light);
    s.distance = sqrt(d2);
    s.mask &= d2 > V(0.0f);
    s.wi = to_light * (V(1.0f) / select(s.mask, s.distance, V(1.0f)));
    if (any(area_)) {
      V share(light_.intensity / count_);
      if (light_.type != LightType::kLinear) {
        // One-sided Lambertian emitter: I = intensity * cos(angle to its normal).
        const V cos_light = -dot(s.wi, Vec3P<W>::broadcast(ez_));
        s.mask = andnot(area_ & (cos_light <= V(0.0f)), s.mask);
        share = share * max(cos_light, V(0.0f));
      }
      scale = select(area_, share / select(s.mask, d2, V(1.0f)), scale);
    }
    s.mask &= scale > V(0.0f);
    s.scale = select(s.mask, scale, V(0.0f));
    return s;
  }

  // The lanes sampled by solid angle (subtended angle for the segment; every lane of a
  // sun disk); the others of the active ones by area.
  const vmask<W>& solid_angle_lanes() const { return solid_; }

 private:
  // The area sampler's point on the light.
  Vec3P<W> area_point(const V& su, const V& sv) const {
    const Vec3P<W> origin = Vec3P<W>::broadcast(light_.position);
    if (light_.type == LightType::kLinear) return madd(Vec3P<W>::broadcast(light_.edge_u), sv, origin);
    if (light_.type == LightType::kDisk) {
      V dx, dy;
      concentric_disk_packet<W>(su, sv, dx, dy);
      const V r(light_.radius);
      return madd(Vec3P<W>::broadcast(ey_), dy * r, madd(Vec3P<W>::broadcast(ex_), dx * r, origin));
    }
    // Any parallelogram (also the rectangles far away).
    return madd(Vec3P<W>::broadcast(light_.edge_v), sv, madd(Vec3P<W>::broadcast(light_.edge_u), su, origin));
  }

  // The near-field sampler's vector from the point to the light, and the factor of
  // scale_solid_ that varies per sample (the disk's J (w_hi - w_lo), else 1).
  void solid_angle_direction(const V& su, const V& sv, Vec3P<W>& to_light, V& share) const {
    if (light_.type == LightType::kLinear) {
      V sin_t, cos_t;
      fast_sincos(madd(sv, dtheta_, theta0_), sin_t, cos_t);
      // Along the line from the foot; clamped to the segment (cos_t -> 0 at the ends).
      V l = dist_ * sin_t / max(cos_t, V(1e-30f));
      l = min(max(l, l0_), l0_ + V(length_));
      to_light = madd(Vec3P<W>::broadcast(t_), l, foot_);
      return;
    }
    if (light_.type == LightType::kDisk) {
      V tx, ty;
      sample_disk_polar<W>(disk_, light_.radius, su, sv, tx, ty, share);
      to_light = madd(Vec3P<W>::broadcast(ez_), -disk_.h,
                      madd(Vec3P<W>::broadcast(ey_), ty, Vec3P<W>::broadcast(ex_) * tx));
      return;
    }
    V xu, yv;
    sample_spherical_rectangle<W>(sr_, su, sv, xu, yv);
    to_light = madd(Vec3P<W>::broadcast(ez_), sr_.z0,
                    madd(Vec3P<W>::broadcast(ey_), yv, Vec3P<W>::broadcast(ex_) * xu));
  }

  const LightParams& light_;
  Vec3P<W> p_;
  float count_;
  vmask<W> mask_, solid_, area_;
  V scale_solid_;
  float ex_[3] = {}, ey_[3] = {}, ez_[3] = {};  // the light's frame; ez_: the emitting side (not linear)
  SphericalRectangle<W> sr_;                    // rectangle
  DiskPolar<W> disk_;                           // disk
  SunDiskFrame sun_;                            // parallel (a sun disk)
  // linear
  float t_[3] = {}, length_ = 0.0f;
  Vec3P<W> foot_;
  V l0_, dist_, theta0_, dtheta_;
};

CORAY_ISA_END
