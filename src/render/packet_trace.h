// The renderer's view of the traversal kernels: closest hit and occlusion for a
// packet of W lanes given as SIMD registers (no C structs in between), returning the
// compact hit state (instance record index, compact triangle index, t, barycentrics).
// W = 1 uses the single-ray traversal (the scalar baseline); wider packets the packet
// traversal of traverse_packet.h. Rays must be valid (finite, non-zero direction) in
// the active lanes; the renderer makes them so.
#pragma once
#include <cstdint>

#include "accel/traverse_all_hits.h"
#include "accel/traverse_frustum.h"
#include "accel/traverse_packet.h"
#include "accel/traverse_ray1.h"
#include "math/vec3_packet.h"

CORAY_ISA_BEGIN

template <int W>
CORAY_SIMD_INLINE void make_packet_ray(const Vec3P<W>& org, const Vec3P<W>& dir, const vfloat<W>& tnear,
                                       PacketRay<W>& ray) {
  for (int a = 0; a < 3; ++a) {
    ray.org[a] = org[a];
    ray.dir[a] = dir[a];
    ray.rdir[a] = vfloat<W>(1.0f) / dir[a];
  }
  ray.tnear = tnear;
}

// Closest hits of the active lanes below tfar. hit.inst < 0: miss.
template <int W>
inline void trace_closest(const SceneAccel& scene, const vmask<W>& active, const Vec3P<W>& org, const Vec3P<W>& dir,
                          const vfloat<W>& tfar, PacketHitState<W>& hit) {
  hit.limit = select(active, tfar, vfloat<W>(0.0f));
  hit.clear_hit();
  if (none(active)) return;
  if constexpr (W == 1) {
    const float o[3] = {org.x[0], org.y[0], org.z[0]};
    const float d[3] = {dir.x[0], dir.y[0], dir.z[0]};
    Ray1 ray;
    make_ray1(ray, o, d, 0.0f);
    float limit = tfar[0];
    float bu = 0, bv = 0;
    int32_t binst = -1, bprim = 0;
    auto on_hit = [&](uint32_t inst, float t, float u, float v, uint32_t prim) {
      if (t < limit || binst < 0) {
        limit = t;
        bu = u;
        bv = v;
        binst = int32_t(inst);
        bprim = int32_t(prim);
      }
      return false;
    };
    if (scene.robust)
      traverse_scene1<true>(scene, ray, limit, on_hit);
    else
      traverse_scene1<false>(scene, ray, limit, on_hit);
    hit.limit = vfloat<W>(limit);
    hit.u = vfloat<W>(bu);
    hit.v = vfloat<W>(bv);
    hit.inst = vint<W>(binst);
    hit.prim = vint<W>(bprim);
  } else {
    PacketRay<W> ray;
    make_packet_ray(org, dir, vfloat<W>(0.0f), ray);
    if (scene.robust)
      trace_packet_valid<W, true, false>(scene, active, ray, hit);
    else
      trace_packet_valid<W, false, false>(scene, active, ray, hit);
  }
}

// Closest hits of K packets at once: one frustum where their active lanes share an
// origin and an octant and the directions are narrow (traverse_frustum.h), else packet
// by packet. Lane by lane the same as trace_closest on each packet.
template <int W, int K>
inline void trace_closest_group(const SceneAccel& scene, const vmask<W>* active, const Vec3P<W>* org,
                                const Vec3P<W>* dir, const vfloat<W>& tfar, PacketHitState<W>* hit) {
  if constexpr (W == 1) {
    for (int k = 0; k < K; ++k) trace_closest(scene, active[k], org[k], dir[k], tfar, hit[k]);
  } else {
    PacketRay<W> ray[K];
    for (int k = 0; k < K; ++k) {
      hit[k].limit = select(active[k], tfar, vfloat<W>(0.0f));
      hit[k].clear_hit();
      make_packet_ray(org[k], dir[k], vfloat<W>(0.0f), ray[k]);
    }
    if (scene.robust)
      trace_frustum_valid<W, K, true, false>(scene, ray, active, hit);
    else
      trace_frustum_valid<W, K, false, false>(scene, ray, active, hit);
  }
}

// Lanes of `active` that something blocks between org and org + tfar * dir.
// With `crossed_transparent`: only opaque surfaces block, and the lanes that hit a
// transparent instance are added to *crossed_transparent (W = 1: a lane that meets
// any surface is added to it and none is reported blocked, the conservative answer
// that sends it to the caller's walk).
template <int W>
inline vmask<W> trace_occluded(const SceneAccel& scene, const vmask<W>& active, const Vec3P<W>& org,
                               const Vec3P<W>& dir, const vfloat<W>& tfar,
                               vmask<W>* crossed_transparent = nullptr) {
  if (none(active)) return active;
  if constexpr (W == 1) {
    const CorayRay r{org.x[0], org.y[0], org.z[0], 0.0f, dir.x[0], dir.y[0], dir.z[0], tfar[0]};
    const vmask<W> blocked(occluded1(scene, r));
    if (!crossed_transparent) return blocked;
    *crossed_transparent |= blocked;
    return vmask<W>(false);
  } else {
    PacketRay<W> ray;
    make_packet_ray(org, dir, vfloat<W>(0.0f), ray);
    PacketHitState<W> hit;
    hit.crossed_transparent = crossed_transparent;
    hit.limit = select(active, tfar, vfloat<W>(0.0f));
    if (scene.robust)
      trace_packet_valid<W, true, true>(scene, active, ray, hit);
    else
      trace_packet_valid<W, false, true>(scene, active, ray, hit);
    return active & (hit.limit == vfloat<W>::neg_inf());
  }
}

CORAY_ISA_END
