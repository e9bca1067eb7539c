// All hits along one ray up to and including the first opaque one (coray.h,
// coray_intersect_all1): hits on transparent instances (InstanceRecord::transparent)
// do not stop the ray; the closest opaque hit bounds the segment. The list is sorted
// by t and deduplicated: two hits of the same instance with |dt| <= 1e-6 * max(1, t)
// are one surface (a ray through an edge or vertex shared by several triangles), and
// the first found of them is kept. Writes min(total, capacity) hits; returns total.
//
// Hits are gathered in a fixed local buffer; only a ray with more than kLocalHits
// raw hits before the opaque cut falls back to a heap buffer.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "accel/traverse_ray1.h"

CORAY_ISA_BEGIN

namespace all_hits_detail {
struct RawHit {
  float t, u, v;
  uint32_t inst;
  uint32_t prim;
  uint32_t order;  // discovery order, for a deterministic sort
};
inline constexpr uint32_t kLocalHits = 256;

CORAY_SIMD_INLINE bool same_surface(const RawHit& a, const RawHit& b) {
  if (a.inst != b.inst) return false;
  const float scale = std::max(1.0f, std::max(std::fabs(a.t), std::fabs(b.t)));
  return std::fabs(a.t - b.t) <= 1e-6f * scale;
}
}  // namespace all_hits_detail

template <bool Robust>
inline uint32_t intersect_all1_impl(const SceneAccel& scene, const CorayRay& r, CorayHit* out, uint32_t capacity) {
  using namespace trav_detail;
  using all_hits_detail::RawHit;
  const float org[3] = {r.org_x, r.org_y, r.org_z};
  const float dir[3] = {r.dir_x, r.dir_y, r.dir_z};
  if (!ray_is_valid(org, dir, r.tnear, r.tfar)) return 0;
  Ray1 world;
  make_ray1(world, org, dir, r.tnear);

  RawHit local[all_hits_detail::kLocalHits];
  std::vector<RawHit> heap;
  uint32_t n = 0;
  float limit = r.tfar;  // closest opaque t so far (or tfar)
  // A duplicate of the cutting opaque hit may lie up to the dedup tolerance behind
  // it; keep collecting up to that (traversal continues while tmin <= limit).
  traverse_scene1<Robust>(scene, world, limit, [&](uint32_t inst, float t, float u, float v, uint32_t prim) {
    const RawHit h{t, u, v, inst, prim, n};
    if (heap.empty() && n < all_hits_detail::kLocalHits) {
      local[n] = h;
    } else {
      if (heap.empty()) heap.assign(local, local + n);
      heap.push_back(h);
    }
    ++n;
    if (!scene.instances[inst].transparent && t < limit) limit = t;
    return false;
  });
  RawHit* hits = heap.empty() ? local : heap.data();
  std::sort(hits, hits + n, [](const RawHit& a, const RawHit& b) {
    return a.t < b.t || (a.t == b.t && a.order < b.order);
  });
  // Dedup (against every kept hit of the same instance within tolerance) and cut
  // after the first opaque hit.
  uint32_t kept = 0;
  for (uint32_t i = 0; i < n; ++i) {
    bool dup = false;
    for (uint32_t j = kept; j-- > 0;) {
      if (hits[i].t - hits[j].t > 1e-6f * std::max(1.0f, std::fabs(hits[i].t))) break;
      if (all_hits_detail::same_surface(hits[i], hits[j])) {
        dup = true;
        break;
      }
    }
    if (dup) continue;
    hits[kept++] = hits[i];
    if (!scene.instances[hits[i].inst].transparent) break;
  }
  const uint32_t written = std::min(kept, capacity);
  for (uint32_t i = 0; i < written; ++i) {
    const RawHit& h = hits[i];
    const InstanceRecord& inst = scene.instances[h.inst];
    CorayHit& o = out[i];
    o.t = h.t;
    o.u = h.u;
    o.v = h.v;
    float ng[3];
    world_normal(inst, h.prim, ng);
    o.Ng_x = ng[0];
    o.Ng_y = ng[1];
    o.Ng_z = ng[2];
    o.geometry_id = inst.geometry_id;
    o.primitive_id = inst.mesh->caller_index(h.prim);
    o.instance_id = inst.instance_id;
  }
  return kept;
}

inline uint32_t intersect_all1(const SceneAccel& scene, const CorayRay& ray, CorayHit* hits, uint32_t capacity) {
  return scene.robust ? intersect_all1_impl<true>(scene, ray, hits, capacity)
                      : intersect_all1_impl<false>(scene, ray, hits, capacity);
}

CORAY_ISA_END
