// Light sources: plain parameters shared by the C API (CorayLightDesc mirrors them),
// the scene loaders and the light kernels. Point sources (omni, spot, parallel,
// directed) and area sources (linear, disk, rectangle), the latter sampled with
// `samples` stratified points per shading point (soft shadows).
//
// Photometric units. `intensity` is the luminous intensity in candela along the
// brightest direction (omni, spot inside its inner cone, directed along its axis); for
// kParallel it is the illuminance in lux on a surface facing the light. `color` is a
// relative linear Rec.709 RGB tint; it is normalized to luminance 1
// (rgb / Y(rgb)), so the light's luminous intensity is exactly `intensity` whatever
// its colour. Illuminance at a point at distance r, angle theta between the surface
// normal and the direction to the light: E = I(direction) cos(theta) / r^2 lux.
//
//   kOmni      uniform in every direction: I = intensity.
//   kSpot      a cone about `direction`: I = intensity * smoothstep(cos(outer_angle),
//              cos(inner_angle), cos(angle to the axis)) (pbrt-v4's falloff): full
//              inside the inner half-angle, zero outside the outer one.
//   kParallel  a distant source (like the sun): light travels along `direction`,
//              E = intensity * cos(theta), no fall-off, no position. With
//              angular_radius r > 0 it is a disk of half-angle r about -direction
//              (the sun: 0.2666 deg) of luminance L(mu) = L0 (1 - u (1 - mu)),
//              u = limb_darkening (the linear limb-darkening law; mu the cosine at
//              the source's surface, sqrt(1 - (sin gamma / sin r)^2) at angle gamma
//              from the disk's centre), L0 = intensity / (pi sin^2 r (1 - u / 3)), so
//              that the illuminance facing it is still `intensity` (and on a plane
//              with the whole disk above it still intensity * cos(theta)): soft
//              shadows with penumbrae of the disk's width, sampled with `samples`
//              directions per shading point (light/sun_disk_sampling.h).
//   kDirected  a cosine lobe about `direction`: I = intensity * max(0, cos)^exponent.
//   kLinear    a segment from `position` to `position + edge_u` made of isotropic
//              elements (a thin tube seen from afar): `intensity` is the candela of
//              the whole segment, the same in every direction; each element dl has
//              intensity * dl / length.
//   kDisk      a one-sided Lambertian disk of `radius` centred at `position`, facing
//              `direction`: I(angle to the normal) = intensity * cos; luminance
//              L = intensity / (pi radius^2) cd/m^2.
//   kRectangle a one-sided Lambertian parallelogram with corner `position` and edges
//              `edge_u`, `edge_v`, facing edge_u x edge_v: I = intensity * cos,
//              L = intensity / |edge_u x edge_v|.
//   kGoniometric a luminaire measured on a photometric web (an IES file): its
//              distribution (photometry, candela) looked up in the direction from
//              the light to the point, times `intensity` (a dimensionless multiplier,
//              1 for the luminaire as measured) and the lamp-tilt factor of its
//              orientation. Oriented by `direction`, where its nadir (vertical angle
//              0) points, and `edge_u`, the direction of horizontal angle 0 (made
//              perpendicular to direction); `up` is the world's up, from which the
//              tilt of a TILT=INCLUDE lamp is measured (light/goniometric.h).
// Area sources are estimated with `samples` points per shading point (stratified:
// correlated multi-jitter, per pixel and sample), each with its own shadow ray,
// chosen uniformly in the solid angle the light subtends (rectangle, disk) or in the
// angle it subtends (segment) where that is large, uniformly over the area or
// length far away (light/area_light_sampling.h gives the estimators, their bounds and
// the switch): the estimate is unbiased, every sample's weight stays bounded however
// close the point is to the light, and its noise falls as 1/samples for smooth
// visibility.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "light/goniometric.h"

namespace coray {

enum class LightType : uint32_t {
  kOmni = 0,
  kSpot = 1,
  kParallel = 2,
  kDirected = 3,
  kLinear = 4,
  kDisk = 5,
  kRectangle = 6,
  kGoniometric = 7,
};
constexpr uint32_t kLightTypeCount = 8;

// "omni", "spot", ... "goniometric" (the names of scene files and messages).
const char* light_type_name(LightType type);

inline bool light_is_area(LightType t) {
  return t == LightType::kLinear || t == LightType::kDisk || t == LightType::kRectangle;
}

// How area lights choose their points. Internal (not in the C API or scene files):
// kSolidAngle is what the renderer uses (solid angle near, area far:
// light/area_light_sampling.h); kArea samples by area at every distance, the
// estimator before solid-angle sampling, kept for area_light_bench's comparison.
enum class AreaSampling : uint32_t { kSolidAngle = 0, kArea = 1 };

struct LightParams {
  LightType type = LightType::kOmni;
  float position[3] = {0.0f, 0.0f, 0.0f};   // world space (not kParallel)
  float direction[3] = {0.0f, 0.0f, -1.0f}; // axis (spot, directed) or travel direction (parallel)
  float color[3] = {1.0f, 1.0f, 1.0f};      // relative tint, normalized to luminance 1
  float intensity = 100.0f;                 // cd (kParallel: lux), >= 0
  float inner_angle = 0.3f;                 // spot: half-angle of full intensity, radians
  float outer_angle = 0.5f;                 // spot: half-angle of zero intensity, radians
  float exponent = 1.0f;                    // directed: cosine exponent >= 0
  float edge_u[3] = {1.0f, 0.0f, 0.0f};     // linear: the segment; rectangle: first edge
  float edge_v[3] = {0.0f, 1.0f, 0.0f};     // rectangle: second edge
  float radius = 0.5f;                      // disk, > 0
  uint32_t samples = 16;                    // area lights: points per shading point, 1..4096
  AreaSampling area_sampling = AreaSampling::kSolidAngle;  // area lights (internal, see above)
  float up[3] = {0.0f, 1.0f, 0.0f};         // goniometric: world up, for the lamp tilt
  float angular_radius = 0.0f;              // parallel: the disk's half-angle, radians, [0, pi/2); 0: a point
  float limb_darkening = 0.0f;              // parallel with a disk: u of the linear law, [0, 1]
  std::shared_ptr<const Photometry> photometry;  // goniometric: required

  // Derived by finalize_light() for the kernels (goniometric): the rotation
  // luminaire_from_world and the lookup view of photometry's distribution (valid
  // while photometry lives, which this struct keeps alive).
  LuminaireFrame frame;
  GoniometricView view;
};

// A parallel light with a disk (angular_radius > 0): sampled with `samples`
// directions like an area light (light/area_light_sampling.h), where a point-like
// parallel light takes the single direction of sample_point_light().
inline bool light_is_sun_disk(const LightParams& light) {
  return light.type == LightType::kParallel && light.angular_radius > 0.0f;
}

// Whether the renderer samples the light with `samples` points (area lights and sun
// disks) rather than once (point lights).
inline bool light_is_sampled(const LightParams& light) { return light_is_area(light.type) || light_is_sun_disk(light); }

// The defaults of a type: those above, except goniometric (nadir -y, horizontal 0
// along +x, intensity multiplier 1).
LightParams default_light(LightType type);

// The lamp-tilt factor of a goniometric light in its orientation (1 without a tilt
// table or for other types).
double light_tilt_factor(const LightParams& light);

// What the kernels need: unit direction, colour normalized to luminance 1, and for a
// goniometric light its frame, view and the tilt factor folded into intensity.
// Precondition: check_light() passed.
void finalize_light(LightParams& light);

// The total luminous flux in lumen (omni and linear 4 pi I, spot
// 2 pi I ((1 - cos inner) + (cos inner - cos outer) / 2) (exact for the smoothstep
// fall-off), directed 2 pi I / (n + 1), disk and rectangle pi I, goniometric the
// integral of its distribution times intensity and tilt factor); a negative value for
// a parallel light, which has none. Precondition: check_light() passed.
double light_flux_lumens(const LightParams& light);

// "" when valid, else a message naming the first bad field and its value.
std::string check_light(const LightParams& light);

// Rec.709 luminance of linear RGB.
inline float rec709_luminance(const float rgb[3]) {
  return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2];
}

}  // namespace coray
