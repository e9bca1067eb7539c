// Illuminance at sensor points (lux), for packets of W points: the lights, area
// sampling, the environment (importance sampled), shadow packets and transparent
// attenuation of a render, evaluated for a surface with the sensor's normal. E = sum over lights of I cos(theta) / r^2 times
// visibility (area lights: their stratified estimate). Light colours are normalized
// to luminance 1, so the luminous illuminance is the sum of the factors themselves.
#pragma once
#include <cstddef>
#include <cstdint>

#include "render/integrator_impl.h"

CORAY_ISA_BEGIN

// points, normals: 3 floats each per sensor (normals need not be unit, non-zero);
// out: count lux values.
template <int W>
inline void illuminance_points(const RenderScene& rs, const float* points, const float* normals, std::size_t count,
                               std::size_t first_index, uint32_t seed, float* out, uint64_t& shadow_rays) {
  using namespace integrator_detail;
  using V = vfloat<W>;
  RenderParams params;  // one "pixel sample" per sensor
  params.seed = seed;
  IntegratorCounters counters;
  const IntegratorContext ctx{rs, params, counters};
  for (std::size_t base = 0; base < count; base += W) {
    const int n = int(count - base < std::size_t(W) ? count - base : std::size_t(W));
    alignas(64) float p[3][W], nn[3][W];
    alignas(64) int32_t pattern[W];
    for (int i = 0; i < W; ++i) {
      const std::size_t k = base + std::size_t(i < n ? i : 0);
      for (int a = 0; a < 3; ++a) p[a][i] = points[3 * k + a], nn[a][i] = normals[3 * k + a];
      pattern[i] = int32_t(hash_combine(seed, uint32_t(first_index + base + std::size_t(i))));
    }
    const vmask<W> active = vint<W>::step() < vint<W>(n);
    const Vec3P<W> pos(V::loadu(p[0]), V::loadu(p[1]), V::loadu(p[2]));
    const Vec3P<W> normal = normalize(Vec3P<W>(V::loadu(nn[0]), V::loadu(nn[1]), V::loadu(nn[2])));
    RayPacketW<W> ray;  // only the sampling state is read
    ray.pattern = vint<W>::loadu(pattern);
    ray.sample = 0;
    // Sensors see the side their normal faces: only lanes with cos_l > 0 trace (below).
    const Vec3P<W> shadow_org = offset_ray_origin(pos, normal);
    V e_sum(0.0f);
    // luminance: the Y of the light's colour (1 for the normalized light colours).
    auto add = [&](const LightSample<W>& ls, const V& luminance) {
      const V cos_l = dot(normal, ls.wi);
      vmask<W> m = ls.mask & (cos_l > V(0.0f));
      if (none(m)) return;
      const V vis = shadow_visibility(ctx, m, shadow_org, ls.wi, ls.distance * V(1.0f - 1.0f / 4096.0f));
      e_sum = select(m, madd(ls.scale * cos_l * luminance, vis, e_sum), e_sum);
    };
    const V one(1.0f);
    for (std::size_t li = 0; li < rs.lights.size(); ++li) {
      const LightParams& light = rs.lights[li];
      if (!light_is_sampled(light)) {
        add(sample_point_light(light, pos, active), one);
        continue;
      }
      const AreaLightSampler<W> sampler(light, pos, active);
      for (uint32_t k = 0; k < light.samples; ++k) {
        V su, sv;
        area_sample_points<W>(ray, uint32_t(li), k, light.samples, params, su, sv);
        add(sampler.sample(su, sv), one);
      }
    }
    if (rs.features & kFeatureEnvironment) {
      const uint32_t env_samples = rs.environment->params().samples;
      for (uint32_t k = 0; k < env_samples; ++k) {
        LightSample<W> ls;
        Vec3P<W> c;
        environment_samples<W>(*rs.environment, ray, active, k, env_samples, params, ls, c);
        add(ls, madd(c.x, V(0.2126f), madd(c.y, V(0.7152f), c.z * V(0.0722f))));
      }
    }
    alignas(64) float e[W];
    storeu(e, e_sum);
    for (int i = 0; i < n; ++i) out[base + std::size_t(i)] = e[i];
  }
  shadow_rays += counters.shadow_rays;
}

CORAY_ISA_END
