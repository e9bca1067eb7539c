// Point lights for a packet of shading points (see lights.h for the models and
// units). sample_point_light() gives, per lane, the unit direction to the light, the
// distance to it (+inf for parallel) and the illuminance factor I(direction) / r^2
// (parallel: E), before the cosine at the surface and before shadows. Goniometric
// lights are point sources too: their intensity is the web's lookup. Lanes a light
// cannot reach (outside a spot's cone, behind a directed lobe, zero intensity) are
// cleared from the mask here, before any shadow ray is traced for them. Area lights
// use the same LightSample, from light/area_light_sampling.h.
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

CORAY_ISA_END
