// The disk of a distant source (a parallel light with angular_radius r > 0: the sun)
// sampled uniformly in the solid angle of its cone, for W points at once (the
// sampler of AreaLightSampler for such lights, light/area_light_sampling.h).
//
// The map. (u, v) in [0,1)^2 -> the concentric map's point (dx, dy) of the unit disk
// (Shirley and Chiu 1997, area-preserving), rho^2 = dx^2 + dy^2 -> the direction at
// angle gamma from the cone's axis with 1 - cos(gamma) = rho^2 w, w = 1 - cos(r)
// (uniform over the cap: its solid angle 2 pi (1 - cos gamma) grows as rho^2), in the
// azimuth of (dx, dy). In the frame (t1, t2, axis):
//   wi = axis (1 - rho^2 w) + (t1 dx + t2 dy) k,   k = sqrt(w (2 - rho^2 w)),
// unit by construction (sin gamma = rho k). Both steps are area-preserving, so the
// renderer's stratified (u, v) stay stratified over the disk. w is 2 sin^2(r / 2),
// computed in double: 1 - cos(r) in float would lose all precision for the sun
// (w = 1.08e-5), and nothing below divides by it, so r -> 0 degrades to the exact
// parallel direction, never to NaN.
//
// The estimator. The pdf is 1 / Omega per steradian, Omega = 2 pi w. The luminance is
// L(mu) = L0 (1 - u + u mu) (u the limb-darkening coefficient), mu the cosine at the
// source's surface: with s = sin(gamma) / sin(r),
//   mu = sqrt(1 - s^2) = sqrt((1 - rho^2) (2 - w (1 + rho^2)) / (2 - w))
// (no cancellation as rho -> 1). L0 = intensity / (pi sin^2 r (1 - u / 3)) makes the
// illuminance facing the disk, the integral of L cos(gamma) over the cap, exactly
// `intensity` (the integral of (1 - u + u mu) t dt for t = sin gamma in [0, sin r] is
// sin^2 r (1 - u / 3) / 2). One sample's weight is
//   L(mu) Omega / N = intensity * 2 / ((1 + cos r)(1 - u / 3)) * (1 - u + u mu) / N,
// at most intensity * 1.5 * 2 / ((1 + cos r) N) (u = 1, mu = 1): the estimate of E on
// a receiver is the sum of weight * cos(theta) * visibility, unbiased. Unoccluded, with
// the disk above the receiver's horizon, the uniform disk's error comes only from the
// variation of cos(theta) across it (about r tan(theta) + r^2 of E for one sample),
// which stratification divides by more than N^1.25: for the sun at 16 samples the RMS
// is 2e-7 of E facing it, 4.5e-5 at theta = 40 deg, 3.1e-4 at 80 deg. The limb's
// profile adds its own spread (0.236 u / (1 - u / 3) for one sample, its square root
// at the rim falling as about N^-0.85): 1.65e-2 at 16 samples for u = 0.6, 3.3e-2 for
// u = 1 (importance sampling of the profile would remove it; not done). Across a
// shadow edge the visibility is a step over the disk and the error of the visible
// fraction falls as N^-0.75: 1.4e-2 at 64 samples, 1.9e-3 at 1024, 5.9e-4 at 4096
// (tests/light/sun_disk_sampling_cases.h, docs/rendering.md).
//
// Precision: the concentric map's points are within about 2.4e-7 of the scalar map's
// (math/sampling_packet.h), i.e. 2.4e-7 r in angle; the weight is exact up to float
// rounding (relative 2e-6) except that with limb darkening the profile near the rim,
// mu about sqrt(1 - rho^2), carries the map's error of rho^2 as 1e-6 u / mu.
#pragma once
#include <cmath>

#include "light/lights.h"
#include "light/point_light_eval.h"
#include "math/sampling_packet.h"
#include "math/vec3_packet.h"

CORAY_ISA_BEGIN

// What a packet needs of the disk, computed once per light (scalar).
struct SunDiskFrame {
  float axis[3] = {0.0f, 0.0f, 1.0f};  // towards the disk's centre (-direction), unit
  float t1[3] = {1.0f, 0.0f, 0.0f};    // t1 x t2 = axis
  float t2[3] = {0.0f, 1.0f, 0.0f};
  float w = 0.0f;                      // 1 - cos(r)
  float weight = 0.0f;                 // intensity * 2 / ((1 + cos r)(1 - u / 3)) = L0 Omega
  float limb_darkening = 0.0f;         // u
};

// light: finalized (unit direction), light_is_sun_disk().
inline SunDiskFrame sun_disk_frame(const LightParams& light) {
  SunDiskFrame f;
  for (int a = 0; a < 3; ++a) f.axis[a] = -light.direction[a];
  light_tangent_frame(f.axis, f.t1, f.t2);
  const double r = light.angular_radius, u = light.limb_darkening;
  const double half_sin = std::sin(0.5 * r);
  f.w = float(2.0 * half_sin * half_sin);
  f.weight = float(double(light.intensity) * 2.0 / ((1.0 + std::cos(r)) * (1.0 - u / 3.0)));
  f.limb_darkening = light.limb_darkening;
  return f;
}

// The direction of (u, v) per lane, and the limb's profile 1 - u + u mu there (1
// without limb darkening): the sample's weight is frame.weight * profile / count.
template <int W>
inline void sample_sun_disk(const SunDiskFrame& f, const vfloat<W>& u, const vfloat<W>& v, Vec3P<W>& wi,
                            vfloat<W>& profile) {
  using V = vfloat<W>;
  V dx, dy;
  concentric_disk_packet<W>(u, v, dx, dy);
  const V rho2 = min(madd(dx, dx, dy * dy), V(1.0f));
  const V w(f.w);
  const V rho2w = rho2 * w;
  const V k = sqrt(max(w * (V(2.0f) - rho2w), V(0.0f)));
  wi = madd(Vec3P<W>::broadcast(f.axis), V(1.0f) - rho2w,
            madd(Vec3P<W>::broadcast(f.t2), dy * k, Vec3P<W>::broadcast(f.t1) * (dx * k)));
  if (f.limb_darkening == 0.0f) {
    profile = V(1.0f);
    return;
  }
  const V mu = sqrt(max((V(1.0f) - rho2) * nmadd(w, V(1.0f) + rho2, V(2.0f)) * V(1.0f / (2.0f - f.w)), V(0.0f)));
  const V ld(f.limb_darkening);
  profile = madd(ld, mu, V(1.0f) - ld);
}

CORAY_ISA_END
