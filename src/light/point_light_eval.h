// Point lights for a packet of shading points (see lights.h for the models and
// units). sample_point_light() gives, per lane, the unit direction to the light, the
// distance to it (+inf for parallel) and the illuminance factor I(direction) / r^2
// (parallel: E), before the cosine at the surface and before shadows. Goniometric
// lights are point sources too: their intensity is the web's lookup. Lanes a light
// cannot reach (outside a spot's cone, behind a directed lobe, zero intensity) are
// cleared from the mask here, before any shadow ray is traced for them.
#pragma once
#include <cmath>

#include "light/goniometric_eval.h"
#include "light/lights.h"
#include "math/vec3_packet.h"
#include "simd/fast_math.h"

CORAY_ISA_BEGIN

template <int W>
struct LightSample {
  vmask<W> mask;      // lanes the light reaches (before the surface cosine and shadows)
  Vec3P<W> wi;        // unit direction from the point to the light
  vfloat<W> distance; // to the light (+inf for parallel)
  vfloat<W> scale;    // I(-wi) / distance^2 in lux per unit colour (parallel: E)
};

// The spot fall-off: smoothstep from cos(outer) (0) to cos(inner) (1); a hard edge
// when the angles are equal.
template <int W>
CORAY_SIMD_INLINE vfloat<W> spot_falloff(const vfloat<W>& cos_axis, float cos_inner, float cos_outer) {
  using V = vfloat<W>;
  if (!(cos_inner > cos_outer)) return select(cos_axis >= V(cos_outer), V(1.0f), V(0.0f));
  const V t = min(max((cos_axis - V(cos_outer)) * V(1.0f / (cos_inner - cos_outer)), V(0.0f)), V(1.0f));
  return t * t * (V(3.0f) - V(2.0f) * t);
}

// light: finalized (unit direction, normalized colour).
template <int W>
inline LightSample<W> sample_point_light(const LightParams& light, const Vec3P<W>& p, const vmask<W>& active) {
  using V = vfloat<W>;
  LightSample<W> s;
  s.mask = active & vmask<W>(light.intensity > 0.0f);
  if (light.type == LightType::kParallel) {
    s.wi = -Vec3P<W>::broadcast(light.direction);
    s.distance = V::pos_inf();
    s.scale = V(light.intensity);
    return s;
  }
  const Vec3P<W> to_light = Vec3P<W>::broadcast(light.position) - p;
  const V d2 = dot(to_light, to_light);
  s.distance = sqrt(d2);
  s.wi = to_light * (V(1.0f) / s.distance);
  s.mask &= d2 > V(0.0f);
  V intensity(light.intensity);
  if (light.type == LightType::kGoniometric) {
    // The web's candela in the direction from the light to the point, all lanes at
    // once (goniometric_eval.h); lanes in the luminaire's dark directions are masked.
    const V candela = goniometric_intensity_world<W>(light.view, light.frame, -s.wi);
    s.mask &= candela > V(0.0f);
    intensity = intensity * candela;
  } else if (light.type == LightType::kSpot || light.type == LightType::kDirected) {
    // Cosine between the light's axis and the direction from the light to the point.
    const V cos_axis = -dot(s.wi, Vec3P<W>::broadcast(light.direction));
    if (light.type == LightType::kSpot) {
      const V f = spot_falloff(cos_axis, std::cos(light.inner_angle), std::cos(light.outer_angle));
      s.mask &= f > V(0.0f);
      intensity = intensity * f;
    } else {
      s.mask &= cos_axis > V(0.0f);
      const V c = max(cos_axis, V(0.0f));
      intensity = intensity * (light.exponent == 1.0f ? c : fast_pow(c, V(light.exponent)));
    }
  }
  s.scale = intensity / d2;
  return s;
}

// An orthonormal pair perpendicular to the unit vector n (Duff et al. 2017).
inline void light_tangent_frame(const float n[3], float t1[3], float t2[3]) {
  const float sign = std::copysign(1.0f, n[2]);
  const float a = -1.0f / (sign + n[2]);
  const float b = n[0] * n[1] * a;
  t1[0] = 1.0f + sign * n[0] * n[0] * a, t1[1] = sign * b, t1[2] = -sign * n[0];
  t2[0] = b, t2[1] = sign + n[1] * n[1] * a, t2[2] = -n[1];
}

// One of `count` stratified points on an area light for every lane: (su, sv) in
// [0,1)^2 per lane (for the disk already mapped onto the unit disk, as (dx, dy)).
// scale is that point's share of the illuminance factor: the estimate of E is the
// sum over the count points of scale * cos(theta) * visibility.
template <int W>
inline LightSample<W> sample_area_light(const LightParams& light, const Vec3P<W>& p, const vmask<W>& active,
                                        const vfloat<W>& su, const vfloat<W>& sv, uint32_t count) {
  using V = vfloat<W>;
  LightSample<W> s;
  s.mask = active & vmask<W>(light.intensity > 0.0f);
  Vec3P<W> q;
  float normal[3] = {0.0f, 0.0f, 0.0f};
  const Vec3P<W> origin = Vec3P<W>::broadcast(light.position);
  if (light.type == LightType::kLinear) {
    // sv: the pattern's coordinate with exactly `count` strata (cmj_sample's y), so
    // the 1-D segment is stratified for every sample count, not only for squares.
    q = madd(Vec3P<W>::broadcast(light.edge_u), sv, origin);
  } else if (light.type == LightType::kDisk) {
    float t1[3], t2[3];
    light_tangent_frame(light.direction, t1, t2);
    for (int a = 0; a < 3; ++a) normal[a] = light.direction[a];
    const V r(light.radius);
    q = madd(Vec3P<W>::broadcast(t2), sv * r, madd(Vec3P<W>::broadcast(t1), su * r, origin));
  } else {
    const float* u = light.edge_u;
    const float* v = light.edge_v;
    float c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const float len = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    for (int a = 0; a < 3; ++a) normal[a] = c[a] / len;
    q = madd(Vec3P<W>::broadcast(v), sv, madd(Vec3P<W>::broadcast(u), su, origin));
  }
  const Vec3P<W> to_light = q - p;
  const V d2 = dot(to_light, to_light);
  s.distance = sqrt(d2);
  s.wi = to_light * (V(1.0f) / s.distance);
  s.mask &= d2 > V(0.0f);
  V share(light.intensity / float(count));
  if (light.type != LightType::kLinear) {
    // One-sided Lambertian emitter: I = intensity * cos(angle to its normal).
    const V cos_light = -dot(s.wi, Vec3P<W>::broadcast(normal));
    s.mask &= cos_light > V(0.0f);
    share = share * max(cos_light, V(0.0f));
  }
  s.scale = share / d2;
  return s;
}

CORAY_ISA_END
