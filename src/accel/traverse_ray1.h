// Single-ray kd-tree (BSP) traversal, two levels: the scene's top tree over instance
// world bounds, then per instance the ray in object space through the mesh's tree.
//
// Traversal (Wald's thesis, ch. 7; Havran's TA_B^rec without the recursion):
//   * [tmin, tmax] is the ray segment [tnear, tfar] clipped to the root box;
//   * at an inner node t_split = (split - org[axis]) * rdir[axis]; the near child is
//     the one on the origin's side (left when dir[axis] has its sign bit clear);
//     far only when t_split < tmin, near only when t_split > tmax, else both (far
//     pushed with [t_split, tmax]);
//   * a hit ends traversal once every remaining stack entry starts behind it (entries
//     are popped front to back, so the first one with tmin > closest t ends it). Hits
//     are never discarded for lying outside the current cell: the closest one wins.
//
// Robustness rules (shared with traverse_packet.h):
//   * rdir = 1/dir exactly (IEEE): a +0 or -0 component gives +inf or -inf with that
//     sign, which puts the origin's side first as it should. A ray lying exactly in a
//     split plane (dir[axis] = 0 and org[axis] = split) gives 0*inf = NaN; NaN fails
//     both the far-only and near-only tests, so both children are visited with the
//     unchanged interval. The same holds for the root box faces.
//   * t_split and the root-box entry/exit are widened by a relative 2^-20 (about 8 ulp,
//     above the 1.5 ulp rounding of (split - org) * rdir) before the near/far
//     decisions, so rounding can only make traversal visit more, never skip a cell the
//     ray touches.
//
// Rays (coray.h): a ray with a NaN anywhere, a non-finite origin or direction, a zero
// direction, tnear < 0 or tnear > tfar is invalid and misses ("invalid rays miss").
// tfar = +inf is fine; tnear = tfar finds only hits at exactly that t.
#pragma once
#include <cmath>
#include <cstdint>

#include "accel/ray1.h"
#include "accel/traverse_box1.h"
#include "coray/coray.h"

CORAY_ISA_BEGIN

// Traverses `tree` front to back and calls leaf(first_ref, count) for every leaf the
// segment [ray.tnear, limit] touches; `limit` may shrink during traversal (the
// closest hit so far). leaf returns true to stop traversal (occlusion).
// Returns true when a leaf asked to stop.
template <class LeafFn>
inline bool traverse_bsp1(const BspTree& tree, const Ray1& ray, const float& limit,
                                     LeafFn&& leaf) {
  using namespace trav_detail;
  if (tree.nodes.empty()) return false;
  float tmin, tmax;
  if (!clip_to_root(tree, ray, limit, tmin, tmax)) return false;
  TraversalEntry1 stack[BspTree::kMaxDepth + 1];
  TraversalEntry1* top = stack;
  const BspNode* nodes = tree.nodes.data();
  uint32_t node = 0;
  for (;;) {
    BspNode n = nodes[node];
    while (!n.is_leaf()) {
      node = kd_step(n, ray, tmin, tmax, top, 0);
      n = nodes[node];
      if (!n.is_leaf()) __builtin_prefetch(&nodes[n.left_child()]);
    }
    if (n.leaf_count() != 0 && leaf(n.leaf_offset(), n.leaf_count())) return true;
    if (!pop_entry(stack, top, limit, node, tmin, tmax)) return false;
  }
}

// The triangles refs[first, first + count) of `mesh` against the object-space ray:
// on_hit(t, u, v, compact_prim) for each hit with tnear <= t <= limit (it may lower
// `limit`; true stops). `wray` is the ray's watertight set-up (Robust only).
template <bool Robust, class OnHit>
CORAY_SIMD_INLINE bool intersect_leaf1(const MeshAccel& mesh, const Ray1& ray, const WatertightRay1& wray,
                                       uint32_t first, uint32_t count, float& limit, OnHit&& on_hit) {
  const uint32_t* refs = mesh.tree.prim_refs.data();
  if constexpr (Robust) {
    return intersect_watertight_group(mesh.vertices.data(), refs + first, count, wray, ray.tnear, limit, on_hit);
  } else {
    // Built at the commit of every scene that uses the projection test (scene_build.cpp).
    const ProjectionTriangle* projection = mesh.projection_if_built();
    for (uint32_t j = 0; j < count; ++j) {
      const uint32_t prim = refs[first + j];
      float t, u, v;
      if (intersect_projection1(projection[prim], ray.org, ray.dir, ray.tnear, limit, t, u, v) &&
          on_hit(t, u, v, prim))
        return true;
    }
    return false;
  }
}

// Traverses one mesh (object space). on_hit(t, u, v, compact_prim) is called for
// each triangle hit with tnear <= t <= limit; it returns true to stop (occlusion) and
// may lower `limit`. Returns true when stopped.
template <bool Robust, class OnHit>
inline bool traverse_mesh1(const MeshAccel& mesh, const Ray1& ray, float& limit, OnHit&& on_hit) {
  WatertightRay1 wray;
  if constexpr (Robust) wray = make_watertight_ray1(ray.org, ray.dir);
  // Always inlined: a leaf call would save and restore the traversal's vector state.
  return traverse_box1(mesh.tree, ray, limit, [&](uint32_t first, uint32_t count) __attribute__((always_inline)) {
    return intersect_leaf1<Robust>(mesh, ray, wray, first, count, limit, on_hit);
  });
}

// Prepares the object-space ray of instance `inst` (dir not renormalized: t is
// shared between world and object space). Identity instances reuse the world ray.
CORAY_SIMD_INLINE const Ray1& object_ray1(const InstanceRecord& inst, const Ray1& world, Ray1& storage) {
  if (inst.identity) return world;
  float o[3], d[3];
  trav_detail::transform_point(inst.object_from_world, world.org, o);
  trav_detail::transform_vector(inst.object_from_world, world.dir, d);
  make_ray1(storage, o, d, world.tnear);
  return storage;
}

// Two-level traversal: on_hit(instance_index, t, u, v, compact_prim) as above.
template <bool Robust, class OnHit>
inline bool traverse_scene1(const SceneAccel& scene, const Ray1& world, float& limit,
                                       OnHit&& on_hit) {
  trav_detail::InstanceMailbox1 mailbox;
  const uint32_t* refs = scene.top.prim_refs.data();
  return traverse_bsp1(scene.top, world, limit, [&](uint32_t first, uint32_t count) {
    for (uint32_t j = 0; j < count; ++j) {
      const uint32_t index = refs[first + j];
      if (mailbox.test_and_set(index)) continue;
      const InstanceRecord& inst = scene.instances[index];
      Ray1 storage;
      const Ray1& obj = object_ray1(inst, world, storage);
      const bool stop = traverse_mesh1<Robust>(*inst.mesh, obj, limit,
                                               [&](float t, float u, float v, uint32_t prim) {
                                                 return on_hit(index, t, u, v, prim);
                                               });
      if (stop) return true;
    }
    return false;
  });
}

// ---------------------------------------------------------------------------
// Queries

// The public hit record of compact triangle `prim` of instance `inst_index`.
CORAY_SIMD_INLINE void write_hit1(const SceneAccel& scene, uint32_t inst_index, uint32_t prim, float t, float u,
                                  float v, CorayHit& hit) {
  const InstanceRecord& inst = scene.instances[inst_index];
  hit.t = t;
  hit.u = u;
  hit.v = v;
  float ng[3];
  trav_detail::world_normal(inst, prim, ng);
  hit.Ng_x = ng[0];
  hit.Ng_y = ng[1];
  hit.Ng_z = ng[2];
  hit.geometry_id = inst.geometry_id;
  hit.primitive_id = inst.mesh->caller_index(prim);
  hit.instance_id = inst.instance_id;
}

template <bool Robust>
inline void intersect1_impl(const SceneAccel& scene, const CorayRay& r, CorayHit& hit) {
  using namespace trav_detail;
  const float org[3] = {r.org_x, r.org_y, r.org_z};
  const float dir[3] = {r.dir_x, r.dir_y, r.dir_z};
  write_miss(hit);
  if (!ray_is_valid(org, dir, r.tnear, r.tfar)) return;
  Ray1 world;
  make_ray1(world, org, dir, r.tnear);
  float limit = r.tfar;
  float best_u = 0, best_v = 0;
  uint32_t best_inst = kNoInstance, best_prim = 0;
  traverse_scene1<Robust>(scene, world, limit, [&](uint32_t inst, float t, float u, float v, uint32_t prim) {
    // t <= limit holds; prefer the first found at equal t (deterministic).
    if (t < limit || best_inst == kNoInstance) {
      limit = t;
      best_u = u;
      best_v = v;
      best_inst = inst;
      best_prim = prim;
    }
    return false;
  });
  if (best_inst != kNoInstance) write_hit1(scene, best_inst, best_prim, limit, best_u, best_v, hit);
}

template <bool Robust>
inline bool occluded1_impl(const SceneAccel& scene, const CorayRay& r) {
  using namespace trav_detail;
  const float org[3] = {r.org_x, r.org_y, r.org_z};
  const float dir[3] = {r.dir_x, r.dir_y, r.dir_z};
  if (!ray_is_valid(org, dir, r.tnear, r.tfar)) return false;
  Ray1 world;
  make_ray1(world, org, dir, r.tnear);
  float limit = r.tfar;
  return traverse_scene1<Robust>(scene, world, limit,
                                 [](uint32_t, float, float, float, uint32_t) { return true; });
}

inline void intersect1(const SceneAccel& scene, const CorayRay& ray, CorayHit& hit) {
  if (scene.robust)
    intersect1_impl<true>(scene, ray, hit);
  else
    intersect1_impl<false>(scene, ray, hit);
}

inline bool occluded1(const SceneAccel& scene, const CorayRay& ray) {
  return scene.robust ? occluded1_impl<true>(scene, ray) : occluded1_impl<false>(scene, ray);
}

CORAY_ISA_END
