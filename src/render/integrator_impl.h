// The Whitted integrator for packets of W rays (templates on W, compiled once per ISA
// in render_kernels_<isa>.cpp through render_kernels_impl.h).
//
// radiance(packet):
//   1. closest hits of the active lanes (packet traversal; W = 1 the single-ray one);
//      lanes that miss get the background radiance.
//   2. surface attributes, one masked pass per distinct triangle (surface_packet.h).
//   3. material parameters, one masked pass per distinct material: diffuse, specular,
//      exponent, opacity, emission, and the diffuse texture (trilinear, footprint from
//      the ray cone) only for the lanes of a textured material.
//   4. direct light, once for all Phong and tabulated-BRDF lanes, light by light
//      (a table is looked up in the local shading frame, one pass per distinct
//      table among the lanes, brdf_table_eval.h): the lanes a light
//      cannot reach are masked (sample_point_light, back side) before its shadow
//      packet is traced; transparent surfaces attenuate shadow rays instead of
//      blocking them (all-hits traversal, only when the scene has transparency).
//      L += opacity * f * E, E = I cos(theta) / r^2, f the Phong lobe or the table.
//      An environment is importance sampled; on glossy Phong and tabulated lanes
//      also BRDF sampled, the two combined by the power heuristic (environment MIS,
//      docs/rendering.md).
//   5. secondary packets, each traced once for all lanes that need it: reflection
//      (mirror: `specular`; glass: Fresnel R), refraction (glass: (1 - R) * tint /
//      eta^2, the radiance compression of a change of medium), and pass-through
//      ((1 - opacity), straight on). Depth counts bounces of any kind; a lane is not
//      continued when its path weight is below kMinPathWeight (the radiance dropped
//      is at most that fraction of what the continuation would see).
// Normals are turned to face the incoming ray (two-sided surfaces). Non-finite
// radiance never leaves a lane (a guard replaces it with 0 and counts it).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "accel/traverse_all_hits.h"
#include "light/area_light_sampling.h"
#include "light/point_light_eval.h"
#include "material/brdf_table_eval.h"
#include "material/fresnel.h"
#include "material/phong.h"
#include "math/offset_ray.h"
#include "math/sampling.h"
#include "math/sampling_packet.h"
#include "math/vec3_packet.h"
#include "render/packet_trace.h"
#include "render/render_params.h"
#include "render/render_scene.h"
#include "render/surface_packet.h"
#include "simd/fast_math.h"
#include "texture/texture_sample.h"

CORAY_ISA_BEGIN

inline constexpr float kMinPathWeight = 1.0e-4f;

// Feature masks a shading kernel is compiled for (RenderFeature bits): code for a
// feature outside the mask is not in the kernel at all; inside it, the scene's own
// features (RenderScene::features) still switch stages off per packet. kFeaturesAll
// is the general kernel; render_kernels.h lists the specialised ones.
inline constexpr uint32_t kFeaturesAll = ~0u;

// True when kernel mask F has `bit` and the scene uses it.
template <uint32_t F>
CORAY_SIMD_INLINE bool has_feature(const RenderScene& rs, uint32_t bit) {
  return (F & bit) != 0 && (rs.features & bit) != 0;
}

struct IntegratorCounters {
  uint64_t primary_rays = 0;
  uint64_t shadow_rays = 0;
  uint64_t secondary_rays = 0;
};

struct IntegratorContext {
  const RenderScene& rs;
  const RenderParams& params;
  IntegratorCounters& counters;
};

template <int W>
struct RayPacketW {
  vmask<W> active;
  Vec3P<W> org;
  Vec3P<W> dir;         // unit
  Vec3P<W> weight;      // path weight (throughput) of each lane, for the cut-off only
  vfloat<W> cone_width; // ray cone width at org
  vfloat<W> cone_spread;
  // Sampling state: per-lane pattern seed (from seed and pixel, changed per bounce) and
  // the pixel sample this packet carries, of samples_per_pixel.
  vint<W> pattern;
  uint32_t sample = 0;
};

// What the first hit of a primary packet leaves for the AOV planes.
template <int W>
struct PrimaryAov {
  bool attributes = true;  // false: only `hit` is wanted (samples after the first)
  vmask<W> hit;
  vfloat<W> depth;
  Vec3P<W> normal;
  Vec3P<W> albedo;
  vint<W> primitive_id;
};

// Per-lane material values after step 3.
template <int W>
struct MaterialPacket {
  Vec3P<W> diffuse, specular, emission, transmission;
  vfloat<W> exponent, opacity, ior;
  vmask<W> phong, mirror, glass, tabulated;
};

namespace integrator_detail {

template <int W>
CORAY_SIMD_INLINE vfloat<W> max3(const Vec3P<W>& v) {
  return max(v.x, max(v.y, v.z));
}

// Opacity and diffuse colour of material `mp` at the lanes of `m` (texture applied).
template <int W>
inline void apply_texture(const RenderScene& rs, const MaterialParams& mp, const vmask<W>& m,
                          const SurfacePacket<W>& s, const vfloat<W>& footprint_world, MaterialPacket<W>& mat) {
  using V = vfloat<W>;
  const TextureResource& tex = *rs.textures[uint32_t(mp.diffuse_texture)];
  const MipPyramid& pyramid = *tex.pyramid;
  const MipView view = pyramid.view();
  const V u = madd(s.u, V(mp.uv_scale[0]), V(mp.uv_offset[0]));
  const V v = madd(s.v, V(mp.uv_scale[1]), V(mp.uv_offset[1]));
  // Footprint in level-0 texels: world width * uv per world unit * texels per uv.
  const float scale = std::sqrt(std::fabs(mp.uv_scale[0] * mp.uv_scale[1])) *
                      float(pyramid.width(0) > pyramid.height(0) ? pyramid.width(0) : pyramid.height(0));
  const V footprint = footprint_world * s.uv_density * V(scale);
  const V uu = select(m, u, V(0.0f)), vv = select(m, v, V(0.0f)), ff = select(m, footprint, V(0.0f));
  const RGBA<W> c = sample_trilinear<W>(view, tex.wrap_u, tex.wrap_v, uu, vv, ff);
  mat.diffuse.x = select(m, mat.diffuse.x * c.r, mat.diffuse.x);
  mat.diffuse.y = select(m, mat.diffuse.y * c.g, mat.diffuse.y);
  mat.diffuse.z = select(m, mat.diffuse.z * c.b, mat.diffuse.z);
  if (mp.texture_alpha_is_opacity) mat.opacity = select(m, mat.opacity * min(max(c.a, V(0.0f)), V(1.0f)), mat.opacity);
}

// Step 3: one masked pass per distinct material among the lanes of s.valid.
template <int W, uint32_t F = kFeaturesAll>
inline void gather_materials(const RenderScene& rs, const SurfacePacket<W>& s, const vfloat<W>& footprint_world,
                             MaterialPacket<W>& mat) {
  using V = vfloat<W>;
  mat.diffuse = mat.specular = mat.emission = Vec3P<W>::splat(0.0f);
  mat.transmission = Vec3P<W>::splat(1.0f);
  mat.exponent = V(1.0f);
  mat.opacity = V(1.0f);
  mat.ior = V(1.5f);
  mat.phong = mat.mirror = mat.glass = mat.tabulated = vmask<W>(false);
  const bool textures = has_feature<F>(rs, kFeatureTextures);
  for (uint32_t rest = movemask(s.valid); rest;) {
    const int lane = __builtin_ctz(rest);
    const int32_t id = s.material[lane];
    const uint32_t group = rest & movemask(s.material == vint<W>(id));
    rest &= ~group;
    const vmask<W> m = vmask<W>::from_bits(group);
    const MaterialParams& mp = rs.materials[uint32_t(id)];
    mat.diffuse = select(m, Vec3P<W>::broadcast(mp.diffuse), mat.diffuse);
    mat.specular = select(m, Vec3P<W>::broadcast(mp.specular), mat.specular);
    mat.emission = select(m, Vec3P<W>::broadcast(mp.emission), mat.emission);
    mat.transmission = select(m, Vec3P<W>::broadcast(mp.transmission), mat.transmission);
    mat.exponent = select(m, V(mp.exponent), mat.exponent);
    mat.opacity = select(m, V(mp.opacity), mat.opacity);
    mat.ior = select(m, V(mp.ior), mat.ior);
    switch (mp.type) {
      case MaterialType::kPhong: mat.phong |= m; break;
      case MaterialType::kMirror: mat.mirror |= m; break;
      case MaterialType::kDielectric: mat.glass |= m; break;
      case MaterialType::kTabulated:
        mat.tabulated |= m;
        // The albedo at normal incidence stands for the colour (ambient, albedo AOV).
        mat.diffuse = select(m, Vec3P<W>::broadcast(mp.brdf_albedo), mat.diffuse);
        break;
    }
    if (textures && mp.diffuse_texture >= 0) apply_texture(rs, mp, m, s, footprint_world, mat);
  }
}

// Opacity of the surface at one all-hits record (texture alpha evaluated at level 0).
inline float hit_opacity(const RenderScene& rs, const all_hits_detail::RawHit& h) {
  PacketHitState<1> hit;
  hit.limit = vfloat<1>(h.t);
  hit.u = vfloat<1>(h.u);
  hit.v = vfloat<1>(h.v);
  hit.inst = vint<1>(int32_t(h.inst));
  hit.prim = vint<1>(int32_t(h.prim));
  SurfacePacket<1> s;
  fetch_surfaces<1>(rs, hit, vmask<1>(true), s);
  MaterialPacket<1> mat;
  gather_materials<1>(rs, s, vfloat<1>(0.0f), mat);
  return mat.opacity[0];
}

// Fraction of light that passes from org along dir up to tfar: 0 when an opaque
// surface is in the way, else the product of (1 - opacity) of the transparent
// surfaces crossed (each once: the all-hits traversal with its dedup rule).
template <bool Robust>
inline float shadow_transmittance1(const RenderScene& rs, const float org[3], const float dir[3], float tfar) {
  using all_hits_detail::RawHit;
  const SceneAccel& scene = *rs.accel;
  Ray1 ray;
  make_ray1(ray, org, dir, 0.0f);
  RawHit local[all_hits_detail::kLocalHits];
  uint32_t n = 0;
  bool blocked = false, overflow = false;
  float limit = tfar;
  traverse_scene1<Robust>(scene, ray, limit, [&](uint32_t inst, float t, float u, float v, uint32_t prim) {
    if (!scene.instances[inst].transparent) {
      blocked = true;
      return true;  // opaque: nothing passes, stop
    }
    if (n < all_hits_detail::kLocalHits) {
      local[n] = RawHit{t, u, v, inst, prim, n};
      ++n;
    } else
      overflow = true;
    return false;
  });
  if (blocked || overflow) return 0.0f;  // overflow: > 256 layers, far below any visible light
  std::sort(local, local + n, [](const RawHit& a, const RawHit& b) { return a.t < b.t || (a.t == b.t && a.order < b.order); });
  float transmittance = 1.0f;
  for (uint32_t i = 0; i < n; ++i) {
    bool dup = false;
    for (uint32_t j = i; j-- > 0;) {
      if (local[i].t - local[j].t > 1e-6f * std::max(1.0f, std::fabs(local[i].t))) break;
      if (all_hits_detail::same_surface(local[i], local[j])) dup = true;
    }
    if (dup) continue;
    transmittance *= 1.0f - hit_opacity(rs, local[i]);
    if (transmittance <= 0.0f) return 0.0f;
  }
  return transmittance;
}

// Visibility of each lane's light segment: 1 free, 0 blocked, in between through
// transparent surfaces.
template <int W, uint32_t F = kFeaturesAll>
inline vfloat<W> shadow_visibility(const IntegratorContext& ctx, const vmask<W>& mask, const Vec3P<W>& org,
                                   const Vec3P<W>& dir, const vfloat<W>& tfar) {
  using V = vfloat<W>;
  const SceneAccel& scene = *ctx.rs.accel;
  ctx.counters.shadow_rays += uint64_t(popcount(mask));
  if (!has_feature<F>(ctx.rs, kFeatureTransparency)) {
    const vmask<W> blocked = trace_occluded(scene, mask, org, dir, tfar);
    return select(blocked, V(0.0f), V(1.0f));
  }
  // One packet occlusion query in which only opaque surfaces block settles most
  // lanes with the values the walk below would give: an opaque hit anywhere on the
  // segment, 0; no hit at all, 1 (no factor). Only the lanes that cross transparent
  // surfaces and nothing opaque walk their hits one ray at a time for the layers'
  // factors. (On the car at 1024x768 the walk for every lane was 73% of the frame, for
  // every lane the packet found blocked by anything 22%.)
  vmask<W> crossed(false);
  const vmask<W> blocked = trace_occluded(scene, mask, org, dir, tfar, &crossed);
  const vmask<W> walk = andnot(blocked, crossed & mask);
  if (none(walk)) return select(andnot(blocked, mask), V(1.0f), V(0.0f));
  alignas(64) float vis[W];
  alignas(64) float ox[W], oy[W], oz[W], dx[W], dy[W], dz[W], tf[W];
  storeu(vis, select(andnot(blocked, mask), V(1.0f), V(0.0f)));
  storeu(ox, org.x), storeu(oy, org.y), storeu(oz, org.z);
  storeu(dx, dir.x), storeu(dy, dir.y), storeu(dz, dir.z), storeu(tf, tfar);
  for (uint32_t bits = movemask(walk); bits; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    const float o[3] = {ox[i], oy[i], oz[i]}, d[3] = {dx[i], dy[i], dz[i]};
    vis[i] = scene.robust ? shadow_transmittance1<true>(ctx.rs, o, d, tf[i])
                          : shadow_transmittance1<false>(ctx.rs, o, d, tf[i]);
  }
  return V::loadu(vis);
}

// The samples a sampled light (or the environment) of `samples` takes at one shading
// point: samples times the render's light_sample_scale.
inline uint32_t light_samples_at_point(uint32_t samples, const RenderParams& params) {
  return samples * uint32_t(params.light_sample_scale > 0 ? params.light_sample_scale : 1);
}

// Point k of the `count` samples light li takes at a shading point, for every lane:
// stratified over those and the pixel's samples together (index sample * count + k of
// a correlated multi-jittered pattern of count * spp points), the pattern chosen per
// lane and per light. The light's sampler (light/area_light_sampling.h) maps them onto it.
template <int W>
inline void area_sample_points(const RayPacketW<W>& ray, uint32_t li, uint32_t k, uint32_t count,
                               const RenderParams& params, vfloat<W>& su, vfloat<W>& sv) {
  const uint32_t spp = params.samples_per_pixel > 0 ? uint32_t(params.samples_per_pixel) : 1u;
  const uint32_t total = count * spp;
  const uint32_t index = ray.sample * count + k;
  // The lanes' patterns: hash_combine(pattern, li) lane-wise (math/sampling.h).
  const vint<W> seed = ray.pattern;
  const vint<W> mixed = seed ^ (vint<W>(int32_t(li + 0x9e3779b9u)) + (seed << 6) + srl(seed, 2));
  cmj_sample_packet<W>(index, total, hash32_packet<W>(mixed), su, sv);
}

// Importance sample k of `count` of the environment for every lane of `active`: the
// direction, and radiance / (pdf * count) as the colour (scale 1), so that the sum
// over k of f * colour * cos * visibility estimates the environment's reflected
// radiance; pdf_out (if given) receives the pdf (1/sr, for MIS weights). Lanes whose
// sample has pdf 0 are masked.
template <int W>
inline void environment_samples(const EnvironmentLight& env, const RayPacketW<W>& ray, const vmask<W>& active,
                                uint32_t k, uint32_t count, const RenderParams& params, LightSample<W>& ls,
                                Vec3P<W>& color, vfloat<W>* pdf_out = nullptr) {
  const uint32_t spp = params.samples_per_pixel > 0 ? uint32_t(params.samples_per_pixel) : 1u;
  alignas(64) int32_t pattern[W];
  alignas(64) float d[3][W], c[3][W], p[W];
  alignas(64) int32_t ok[W];
  storeu(pattern, ray.pattern);
  const uint32_t bits = movemask(active);
  for (int i = 0; i < W; ++i) {
    d[0][i] = 0.0f, d[1][i] = 1.0f, d[2][i] = 0.0f;
    c[0][i] = c[1][i] = c[2][i] = 0.0f;
    p[i] = 0.0f;
    ok[i] = 0;
    if (!((bits >> i) & 1u)) continue;
    float u1, u2, dir[3], pdf, rgb[3];
    cmj_sample(ray.sample * count + k, count * spp, hash_combine(uint32_t(pattern[i]), 0xe17u), u1, u2);
    env.sample(u1, u2, dir, pdf, rgb);
    if (!(pdf > 0.0f)) continue;
    const float w = 1.0f / (pdf * float(count));
    for (int a = 0; a < 3; ++a) d[a][i] = dir[a], c[a][i] = rgb[a] * w;
    p[i] = pdf;
    ok[i] = -1;
  }
  ls.wi = Vec3P<W>(vfloat<W>::loadu(d[0]), vfloat<W>::loadu(d[1]), vfloat<W>::loadu(d[2]));
  ls.distance = vfloat<W>::pos_inf();
  ls.scale = vfloat<W>(1.0f);
  ls.mask = active & (vint<W>::loadu(ok) != vint<W>(0));
  color = Vec3P<W>(vfloat<W>::loadu(c[0]), vfloat<W>::loadu(c[1]), vfloat<W>::loadu(c[2]));
  if (pdf_out) *pdf_out = vfloat<W>::loadu(p);
}

// Radiance of the environment along dir at the lanes of m (0 elsewhere), and its pdf
// (1/sr) there when pdf is given.
template <int W>
inline Vec3P<W> environment_radiance(const EnvironmentLight& env, const vmask<W>& m, const Vec3P<W>& dir,
                                     vfloat<W>* pdf = nullptr) {
  alignas(64) float dx[W], dy[W], dz[W], r[3][W], p[W];
  storeu(dx, dir.x), storeu(dy, dir.y), storeu(dz, dir.z);
  for (int i = 0; i < W; ++i) r[0][i] = r[1][i] = r[2][i] = p[i] = 0.0f;
  for (uint32_t bits = movemask(m); bits; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    const float d[3] = {dx[i], dy[i], dz[i]};
    float rgb[3];
    env.radiance(d, rgb);
    r[0][i] = rgb[0], r[1][i] = rgb[1], r[2][i] = rgb[2];
    if (pdf) p[i] = env.pdf(d);
  }
  if (pdf) *pdf = vfloat<W>::loadu(p);
  return Vec3P<W>(vfloat<W>::loadu(r[0]), vfloat<W>::loadu(r[1]), vfloat<W>::loadu(r[2]));
}

// Radiance of the environment (or the background colour) along the missing lanes.
template <int W, uint32_t F = kFeaturesAll>
inline Vec3P<W> miss_radiance(const IntegratorContext& ctx, const RayPacketW<W>& ray, const vmask<W>& missed) {
  if (!has_feature<F>(ctx.rs, kFeatureEnvironment))
    return select(missed, Vec3P<W>::broadcast(ctx.params.background), Vec3P<W>::splat(0.0f));
  return environment_radiance<W>(*ctx.rs.environment, missed, ray.dir);
}

// The local shading frame of tabulated BRDFs: normal n, tangent dp/du made
// perpendicular to n, or where that is degenerate (no tangents computed: isotropic
// tables do not depend on it) any perpendicular (math/vec3_packet.h).
template <int W>
struct ShadingFrame {
  Vec3P<W> t, b, n;
  CORAY_SIMD_INLINE Vec3P<W> to_local(const Vec3P<W>& w) const { return {dot(w, t), dot(w, b), dot(w, n)}; }
};

template <int W>
inline ShadingFrame<W> shading_frame(const Vec3P<W>& n, const Vec3P<W>& dpdu) {
  using V = vfloat<W>;
  const Vec3P<W> any_t = any_perpendicular(n);
  const Vec3P<W> tp = dpdu - n * dot(n, dpdu);
  const V len2 = dot(tp, tp);
  const vmask<W> usable = len2 > V(1e-24f);
  const Vec3P<W> t = select(usable, tp * (V(1.0f) / sqrt(select(usable, len2, V(1.0f)))), any_t);
  return {t, cross(n, t), n};
}

// f of the tabulated lanes of `m` (one pass per distinct material: the lanes of a
// material share one table); wo_local precomputed per packet.
template <int W>
inline Vec3P<W> tabulated_brdf(const RenderScene& rs, const vint<W>& material, const vmask<W>& m,
                               const ShadingFrame<W>& frame, const Vec3P<W>& wi, const Vec3P<W>& wo_local) {
  Vec3P<W> f = Vec3P<W>::splat(0.0f);
  const Vec3P<W> wi_local = frame.to_local(wi);
  for (uint32_t rest = movemask(m); rest;) {
    const int32_t id = material[__builtin_ctz(rest)];
    const uint32_t group = rest & movemask(material == vint<W>(id));
    rest &= ~group;
    const Vec3P<W> fg = brdf_table_eval<W>(rs.materials[uint32_t(id)].brdf_view, wi_local, wo_local);
    f = select(vmask<W>::from_bits(group), fg, f);
  }
  return f;
}

// Veach's power heuristic (beta = 2) in the multi-sample model: the weight of a
// strategy whose n_a samples have pdf p_a at x against one whose n_b have p_b,
// (n_a p_a)^2 / ((n_a p_a)^2 + (n_b p_b)^2); 0 where n_a p_a = 0.
template <int W>
CORAY_SIMD_INLINE vfloat<W> power_heuristic(const vfloat<W>& na_pa, const vfloat<W>& nb_pb) {
  using V = vfloat<W>;
  const V a2 = na_pa * na_pa, b2 = nb_pb * nb_pb;
  return select(a2 > V(0.0f), a2 / (a2 + b2), V(0.0f));
}

// The BRDF-sampling strategy of environment MIS: a mixture, per lane, of the Phong
// specular lobe (cosine power e about r = reflect(-wo, n)) with probability `lobe`
// and cosine-weighted directions about n otherwise. Phong lanes: lobe = 1, the
// specular lobe alone, which is all of the BRDF that takes part in MIS there (the
// diffuse part keeps the environment samples alone: direct_light's add()); mixing in
// cosine samples and weighing the whole BRDF measured 1.1-1.2x environment sampling's
// RMSE on kd 0.3 surfaces, the lobe alone 0.79-1.04x (render_environment_mis_test).
// Tabulated lanes: lobe = 0 (cosine-weighted: the table has no sampling routine, and
// cos / pi is an exact pdf that covers every lobe, narrow or wide).
template <int W>
struct GlossyMixture {
  Vec3P<W> n, r;
  vfloat<W> exponent, lobe;

  // pdf (1/sr) of drawing wi.
  CORAY_SIMD_INLINE vfloat<W> pdf(const Vec3P<W>& wi) const {
    using V = vfloat<W>;
    const V cosine = max(dot(n, wi), V(0.0f)) * V(kPhongInvPi);
    return madd(lobe, cosine_power_pdf<W>(exponent, r, wi) - cosine, cosine);
  }
  // The direction for (u1, u2) in [0,1)^2: u1 < lobe picks the lobe (u1 / lobe
  // reused as its first coordinate), else the cosine part ((u1 - lobe) / (1 - lobe)).
  CORAY_SIMD_INLINE Vec3P<W> sample(const vfloat<W>& u1, const vfloat<W>& u2) const {
    using V = vfloat<W>;
    const vmask<W> pick_lobe = u1 < lobe;
    const V u = select(pick_lobe, u1 / select(pick_lobe, lobe, V(1.0f)),
                       (u1 - lobe) / max(V(1.0f) - lobe, V(1e-30f)));
    const V e = select(pick_lobe, exponent, V(1.0f));
    return cosine_power_sample<W>(e, select(pick_lobe, r, n), min(u, V(0x1.fffffep-1f)), u2);
  }
};

template <int W>
inline GlossyMixture<W> glossy_mixture(const MaterialPacket<W>& mat, const Vec3P<W>& n, const Vec3P<W>& wo) {
  using V = vfloat<W>;
  const V lobe = select(mat.phong & (max3(mat.specular) > V(0.0f)), V(1.0f), V(0.0f));
  return {n, reflect(-wo, n), mat.exponent, lobe};
}

// Lanes that light the environment by MIS: Phong with a specular lobe, and every
// tabulated BRDF. Diffuse-only Phong keeps environment sampling alone: f cos is at
// most 1 / pi there, so its variance is bounded by the environment's own (none at
// all for a uniform map, whose pdf is then uniform), and BRDF samples would take
// rays from the strategy that resolves small bright texels.
template <int W>
CORAY_SIMD_INLINE vmask<W> environment_mis_lanes(const MaterialPacket<W>& mat, const vmask<W>& lit, bool specular,
                                                 bool tabulated) {
  vmask<W> m(false);
  if (specular) m |= mat.phong & (max3(mat.specular) > vfloat<W>(0.0f));
  if (tabulated) m |= mat.tabulated;
  return lit & m;
}

// Step 4: direct light from every light for the Phong and tabulated lanes.
// The variance of one sampled light's estimate, the sum of its n samples'
// contributions c (a blocked or unlit sample contributing 0), estimated from them:
// n / (n - 1) (sum c^2 - (sum c)^2 / n), per channel. The adaptive anti-aliasing tells
// light-sampling noise from edges by it.
template <int W>
struct SampleSpread {
  Vec3P<W> s1 = Vec3P<W>::splat(0.0f), s2 = Vec3P<W>::splat(0.0f);
  CORAY_SIMD_INLINE void add(const Vec3P<W>& c) {
    s1 += c;
    s2 += c * c;
  }
  CORAY_SIMD_INLINE Vec3P<W> variance(uint32_t n) const {
    if (n < 2) return Vec3P<W>::splat(0.0f);
    const vfloat<W> inv_n(1.0f / float(n)), scale(float(n) / float(n - 1));
    const Vec3P<W> v = (s2 - s1 * s1 * inv_n) * scale;
    return {max(v.x, vfloat<W>(0.0f)), max(v.y, vfloat<W>(0.0f)), max(v.z, vfloat<W>(0.0f))};
  }
};

// Direct light at the lanes of `lit`. variance (optional): receives, added per lane,
// the light-sampling variance of the result (SampleSpread per sampled light and
// environment sample set; point lights add none).
template <int W, uint32_t F = kFeaturesAll>
inline Vec3P<W> direct_light(const IntegratorContext& ctx, const RayPacketW<W>& ray, const SurfacePacket<W>& s,
                             const Vec3P<W>& n, const Vec3P<W>& ng, const MaterialPacket<W>& mat,
                             const vmask<W>& lit, Vec3P<W>* variance = nullptr) {
  using V = vfloat<W>;
  Vec3P<W> sum = Vec3P<W>::splat(0.0f);
  if (none(lit)) return sum;
  // Shadow rays leave on ng's side: only lanes with dot(ng, wi) > 0 trace one (below).
  const Vec3P<W> shadow_org = offset_surface_point(s.p, ng, s.p_error);
  const Vec3P<W> wo = -ray.dir;
  const bool specular = has_feature<F>(ctx.rs, kFeatureSpecular);
  const vmask<W> tabulated = lit & mat.tabulated;
  const bool any_tabulated = has_feature<F>(ctx.rs, kFeatureTabulated) && any(tabulated);
  ShadingFrame<W> frame;
  Vec3P<W> wo_local;
  if (any_tabulated) {
    frame = shading_frame<W>(n, s.dpdu);
    wo_local = frame.to_local(wo);
  }
  // w_diffuse and w_specular weigh the Phong BRDF's two parts (environment MIS below:
  // only the specular lobe takes part in it); a tabulated lane's BRDF takes w_specular.
  auto add = [&](const LightSample<W>& ls, const Vec3P<W>& color, const V& w_diffuse = V(1.0f),
                 const V& w_specular = V(1.0f)) {
    const V cos_l = dot(n, ls.wi);
    // Lit side: in front of both the shading and the geometric normal.
    vmask<W> m = ls.mask & (cos_l > V(0.0f)) & (dot(ng, ls.wi) > V(0.0f));
    if (none(m)) return;
    // Stop short of the light itself (a light on a surface must not shadow itself).
    const V tfar = ls.distance * V(1.0f - 1.0f / 4096.0f);
    const V vis = shadow_visibility<W, F>(ctx, m, shadow_org, ls.wi, tfar);
    m &= vis > V(0.0f);
    if (none(m)) return;
    const V e = ls.scale * cos_l * vis;  // illuminance, lux per unit colour
    Vec3P<W> f = phong_brdf(mat.diffuse, mat.specular, mat.exponent, ls.wi, wo, n, specular, w_diffuse, w_specular);
    if (any_tabulated && any(m & tabulated))
      f = select(tabulated,
                 tabulated_brdf<W>(ctx.rs, s.material, m & tabulated, frame, ls.wi, wo_local) * w_specular, f);
    const Vec3P<W> contribution = f * color * e;
    sum = select(m, sum + contribution, sum);
  };
  for (std::size_t li = 0; li < ctx.rs.lights.size(); ++li) {
    const LightParams& light = ctx.rs.lights[li];
    constexpr uint32_t kSampled = kFeatureLinear | kFeatureDisk | kFeatureRectangle | kFeatureSunDisk;
    if (!(F & kSampled) || !light_is_sampled(light)) {
      add(sample_point_light(light, s.p, lit), Vec3P<W>::broadcast(light.color));
      continue;
    }
    const uint32_t count = light_samples_at_point(light.samples, ctx.params);
    const AreaLightSampler<W> sampler(light, s.p, lit, count);
    SampleSpread<W> spread;
    for (uint32_t k = 0; k < count; ++k) {
      V su, sv;
      area_sample_points<W>(ray, uint32_t(li), k, count, ctx.params, su, sv);
      const Vec3P<W> before = sum;
      add(sampler.sample(su, sv), Vec3P<W>::broadcast(light.color));
      if (variance) spread.add(sum - before);
    }
    if (variance) *variance += spread.variance(count);
  }
  if (has_feature<F>(ctx.rs, kFeatureEnvironment)) {
    // Environment MIS (docs/rendering.md): every lane takes `count` environment
    // samples; the lanes of environment_mis_lanes take (count + 1) / 2 BRDF samples
    // (glossy_mixture) besides, and weight both by the power heuristic (the others
    // weight their environment samples 1).
    const EnvironmentLight& env = *ctx.rs.environment;
    const uint32_t count = light_samples_at_point(env.params().samples, ctx.params);
    const uint32_t brdf_count = ctx.params.environment_mis ? (count + 1) / 2 : 0;
    const vmask<W> mis = brdf_count > 0 ? environment_mis_lanes(mat, lit, specular, any_tabulated) : vmask<W>(false);
    GlossyMixture<W> mixture;
    if (any(mis)) mixture = glossy_mixture<W>(mat, n, wo);
    const V n_env{float(count)}, n_brdf{float(brdf_count)};
    SampleSpread<W> env_spread, brdf_spread;
    for (uint32_t k = 0; k < count; ++k) {
      const Vec3P<W> before = sum;
      LightSample<W> ls;
      Vec3P<W> radiance_over_pdf;
      V env_pdf;
      environment_samples<W>(env, ray, lit, k, count, ctx.params, ls, radiance_over_pdf, &env_pdf);
      const vmask<W> weighted = mis & ls.mask;
      V w_specular(1.0f);
      if (any(weighted))
        w_specular = select(weighted, power_heuristic<W>(n_env * env_pdf, n_brdf * mixture.pdf(ls.wi)), w_specular);
      add(ls, radiance_over_pdf, V(1.0f), w_specular);
      if (variance) env_spread.add(sum - before);
    }
    if (variance) *variance += env_spread.variance(count);
    for (uint32_t k = 0; k < brdf_count && any(mis); ++k) {
      const Vec3P<W> before = sum;
      // Point k of brdf_count * spp of a pattern of its own per lane (salt 0xb5d).
      V u1, u2;
      const uint32_t spp = ctx.params.samples_per_pixel > 0 ? uint32_t(ctx.params.samples_per_pixel) : 1u;
      const vint<W> seed = ray.pattern;
      const vint<W> mixed = seed ^ (vint<W>(int32_t(0xb5du + 0x9e3779b9u)) + (seed << 6) + srl(seed, 2));
      cmj_sample_packet<W>(ray.sample * brdf_count + k, brdf_count * spp, hash32_packet<W>(mixed), u1, u2);
      LightSample<W> ls;
      ls.wi = mixture.sample(u1, u2);
      ls.distance = V::pos_inf();
      ls.scale = V(1.0f);
      const V brdf_pdf = mixture.pdf(ls.wi);
      ls.mask = mis & (brdf_pdf > V(0.0f)) & (dot(n, ls.wi) > V(0.0f)) & (dot(ng, ls.wi) > V(0.0f));
      if (none(ls.mask)) continue;  // contributes 0: nothing to add to the spread
      V env_pdf;
      const Vec3P<W> le = environment_radiance<W>(env, ls.mask, ls.wi, &env_pdf);
      const V nb_pb = n_brdf * brdf_pdf;
      const V w = power_heuristic<W>(nb_pb, n_env * env_pdf) / select(ls.mask, nb_pb, V(1.0f));
      add(ls, le * w, V(0.0f), V(1.0f));  // the diffuse part is the environment samples' alone
      if (variance) brdf_spread.add(sum - before);
    }
    if (variance) *variance += brdf_spread.variance(brdf_count);  // 0 where nothing was added
  }
  return sum;
}

}  // namespace integrator_detail

// Radiance (cd/m^2) arriving along each active lane of `ray`. depth: bounces so far.
// aov (primary packets only, else null) receives the first hit's attributes.
// variance (optional): receives the light-sampling variance of the result per lane
// (direct_light's at every hit on the path, times the squared path weight).
// F: the kernel's feature mask (kFeaturesAll: the general kernel; a scene may use only
// features inside a specialised kernel's mask, render_kernels.h picks it).
template <int W, uint32_t F = kFeaturesAll>
inline Vec3P<W> radiance(const IntegratorContext& ctx, const RayPacketW<W>& ray, int depth, PrimaryAov<W>* aov,
                         Vec3P<W>* variance = nullptr) {
  using namespace integrator_detail;
  using V = vfloat<W>;
  const RenderScene& rs = ctx.rs;
  if (variance) *variance = Vec3P<W>::splat(0.0f);
  PacketHitState<W> hit;
  trace_closest(*rs.accel, ray.active, ray.org, ray.dir, V::pos_inf(), hit);
  const vmask<W> hit_mask = ray.active & (hit.inst >= vint<W>(0));
  Vec3P<W> L = miss_radiance<W, F>(ctx, ray, andnot(hit_mask, ray.active));
  if (aov) {
    aov->hit = hit_mask;
    aov->depth = select(hit_mask, hit.limit, V::pos_inf());
    aov->normal = aov->albedo = Vec3P<W>::splat(0.0f);
    aov->primitive_id = vint<W>(-1);
  }
  if (none(hit_mask)) return L;

  SurfacePacket<W> s;
  fetch_surfaces(rs, hit, hit_mask, s);
  // Face the normals towards the incoming ray.
  const vmask<W> back = dot(ray.dir, s.ng) > V(0.0f);
  const Vec3P<W> ng = select(back, -s.ng, s.ng);
  Vec3P<W> n = select(back, -s.n, s.n);
  n = select(dot(n, ray.dir) >= V(0.0f), ng, n);  // a shading normal facing away would go black
  const V cos_v = max(-dot(ray.dir, n), V(1.0e-3f));
  const V footprint = madd(ray.cone_spread, hit.limit, ray.cone_width) / cos_v;

  MaterialPacket<W> mat;
  gather_materials<W, F>(rs, s, footprint, mat);
  if (aov && aov->attributes) {
    aov->normal = n;
    aov->albedo = select(hit_mask, mat.diffuse, Vec3P<W>::splat(0.0f));
    alignas(64) int32_t inst[W], prim[W], out[W];
    storeu(inst, hit.inst);
    storeu(prim, hit.prim);
    for (int i = 0; i < W; ++i) out[i] = -1;
    for (uint32_t bits = movemask(hit_mask); bits; bits &= bits - 1) {
      const int i = __builtin_ctz(bits);
      out[i] = int32_t(rs.accel->instances[uint32_t(inst[i])].mesh->caller_index(uint32_t(prim[i])));
    }
    aov->primitive_id = vint<W>::loadu(out);
  }

  // Emission and the ambient term, weighted by opacity.
  if (has_feature<F>(rs, kFeatureEmission)) L = select(hit_mask, madd(mat.emission, mat.opacity, L), L);
  const Vec3P<W> ambient = Vec3P<W>::broadcast(ctx.params.ambient);
  // Lit lanes: Phong and tabulated BRDFs (mirrors and glass only pass rays on).
  const vmask<W> lit = hit_mask & (mat.phong | mat.tabulated);
  L = select(lit, madd(mat.diffuse * ambient, mat.opacity, L), L);
  Vec3P<W> direct_variance = Vec3P<W>::splat(0.0f);
  const Vec3P<W> direct = direct_light<W, F>(ctx, ray, s, n, ng, mat, lit, variance ? &direct_variance : nullptr);
  L = select(lit, madd(direct, mat.opacity, L), L);
  if (variance) *variance = select(lit, direct_variance * (mat.opacity * mat.opacity), *variance);

  if (depth >= ctx.params.max_depth) return L;
  const uint32_t features = rs.features & F;
  // Every secondary ray leaves from the hit point offset to the side it goes toward
  // (math/offset_ray.h: +ng for reflections, -ng through the surface).
  auto continue_lanes = [&](const vmask<W>& m, const Vec3P<W>& w, const Vec3P<W>& dir) {
    RayPacketW<W> next;
    next.weight = ray.weight * w;
    next.active = m & (max3(next.weight) > V(kMinPathWeight));
    if (none(next.active)) return;
    ctx.counters.secondary_rays += uint64_t(popcount(next.active));
    next.org = offset_surface_point(s.p, ng, s.p_error, dir);
    next.dir = dir;
    next.cone_width = madd(ray.cone_spread, hit.limit, ray.cone_width);
    next.cone_spread = ray.cone_spread;
    next.pattern = ray.pattern * vint<W>(int32_t(0x9e3779b1u)) + vint<W>(depth + 1);
    next.sample = ray.sample;
    Vec3P<W> Li_variance = Vec3P<W>::splat(0.0f);
    const Vec3P<W> Li = radiance<W, F>(ctx, next, depth + 1, nullptr, variance ? &Li_variance : nullptr);
    L = select(next.active, L + Li * w, L);
    if (variance) *variance = select(next.active, *variance + Li_variance * (w * w), *variance);
  };

  // Reflection: mirrors and the Fresnel part of glass.
  if (features & kFeatureMirror) {
    const vmask<W> glass = hit_mask & mat.glass;
    const vmask<W> mirror = hit_mask & mat.mirror;
    if (any(glass | mirror)) {
      Vec3P<W> refl_w = select(mirror, mat.specular * mat.opacity, Vec3P<W>::splat(0.0f));
      Vec3P<W> trans_w = Vec3P<W>::splat(0.0f);
      Vec3P<W> trans_dir = ray.dir;
      vmask<W> trans = vmask<W>(false);
      if (any(glass)) {
        const V cos_i = -dot(ray.dir, n);
        // Entering from the front side: eta = 1 / ior; leaving through the back: ior.
        const V eta = select(back, mat.ior, V(1.0f) / mat.ior);
        V cos_t;
        const V R = fresnel_dielectric(cos_i, eta, cos_t);
        refl_w = select(glass, Vec3P<W>::splat(1.0f) * (R * mat.opacity), refl_w);
        trans = glass & (R < V(1.0f));
        trans_w = select(trans, mat.transmission * ((V(1.0f) - R) * mat.opacity * eta * eta), trans_w);
        trans_dir = select(trans, normalize(refract(ray.dir, n, cos_i, eta, cos_t)), ray.dir);
      }
      Vec3P<W> refl_dir = reflect(ray.dir, n);
      refl_dir = select(dot(refl_dir, ng) > V(0.0f), refl_dir, reflect(ray.dir, ng));
      continue_lanes(glass | mirror, refl_w, refl_dir);
      if (features & kFeatureRefraction) {
        // The refracted ray must leave through the surface; with a shading normal it
        // may not (then it is dropped: the energy goes nowhere rather than leaking).
        trans &= dot(trans_dir, ng) < V(0.0f);
        continue_lanes(trans, trans_w, trans_dir);
      }
    }
  }
  // Pass-through of partially transparent surfaces.
  if (features & kFeatureTransparency) {
    const vmask<W> see_through = hit_mask & (mat.opacity < V(1.0f));
    if (any(see_through))
      continue_lanes(see_through, Vec3P<W>::splat(1.0f) * (V(1.0f) - mat.opacity), ray.dir);
  }
  return L;
}

CORAY_ISA_END
