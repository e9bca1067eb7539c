// Incoherent single rays, traced kInterleavedLanes at a time with their traversals
// interleaved: one step (an inner node, or a leaf and what follows it) of every lane
// per round.
//
// Why: a single incoherent ray's kd-tree walk is a chain of dependent loads (node ->
// split -> child -> node), and on a tree larger than the L1 cache many of them miss
// it; measured on the bunny, about 12 ns a node step. Packets do not help rays that
// share nothing (their traversal visits the union of the lanes' cells). The lanes'
// chains are independent, so interleaving them lets the core keep several node loads
// in flight at once, as hardware threads would: against one coray_intersect1 call per
// ray, 1 lane measured 0.9x, 2 lanes 1.07x, 8 lanes 1.25x.
//
// Each lane runs exactly traverse_scene1's algorithm (the same clip, steps, leaf
// tests, front-to-back pops, instance mailbox and tie rule), so its result is
// bit-identical to coray_intersect1 / coray_occluded1 for the same ray; only the
// order in which the lanes' work is done differs. The state machine per lane:
//   top-level inner node -> step; top-level leaf -> enter its instances one by one
//   (mailbox, object-space ray, root clip); mesh box node -> box_step
//   (traverse_box1.h); mesh leaf ->
//   triangle tests, then `advance`: the mesh's next stack entry, else back to the
//   top-level leaf's next instance, else the top level's next stack entry.
// Both levels share one stack (the mesh's entries above `mesh_base`).
#pragma once
#include <cstddef>
#include <cstdint>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "accel/traverse_ray1.h"

CORAY_ISA_BEGIN

namespace interleave_detail {
// One step through inner node `n` on the segment [tmin, tmax]: returns the child to
// visit next, narrows the segment to it, and pushes the far child with its segment
// (at *top, advancing top) when the ray visits both.
CORAY_SIMD_INLINE uint32_t branch_free_step(const BspNode& n, const Ray1& ray, float& tmin, float& tmax,
                                          TraversalEntry1*& top) {
  using namespace trav_detail;
  const uint32_t axis = n.axis();
  const float d = (n.split() - ray.org[axis]) * ray.rdir[axis];
  const uint32_t first = n.left_child() + ray.sign[axis];
  const uint32_t second = first ^ 1u;
  // traverse_bsp1's decisions (the same widened tests, so the same cells), without
  // branches: for incoherent rays the three-way choice is a coin toss that a branch
  // mispredicts about every other node, and the compare this puts on the node-to-node
  // chain is hidden here by the other lanes' work (compilers turn the plain ?: form
  // back into branches, hence the SSE compare masks). The far child's entry is
  // written every step and kept (top advanced) only when both children are visited;
  // the caller's stack has room for one entry beyond its deepest push.
  // Where both are visited d >= tmin (1 - 2^-20) >= 0 (or NaN), so d's widened
  // bounds are d (1 -+ 2^-20) without widen's sign test. The near child's segment
  // ends at the plane; "near only" leaves tmax (< d) as it is, "far only" keeps the
  // whole segment. NaN d (a ray in the plane): neither test holds, both children with
  // the segment unchanged.
  top->node = second;
  top->tmax = tmax;
#if defined(__SSE2__)
  const __m128 vd = _mm_set_ss(d);
  const __m128 far_only = _mm_cmplt_ss(vd, _mm_set_ss(tmin * kWidenLo));  // the plane lies before the segment
  const __m128 near_only = _mm_cmpgt_ss(vd, _mm_set_ss(tmax * kWidenHi));  // the plane lies behind it
  const __m128 vtmin = _mm_set_ss(tmin);
  top->tmin = _mm_cvtss_f32(_mm_max_ss(_mm_mul_ss(vd, _mm_set_ss(kWidenLo)), vtmin));  // NaN -> tmin
  const uint32_t far_bit = uint32_t(_mm_movemask_ps(far_only)) & 1u;
  top += (uint32_t(_mm_movemask_ps(_mm_or_ps(far_only, near_only))) & 1u) ^ 1u;
  const __m128 end = _mm_or_ps(_mm_and_ps(far_only, _mm_set_ss(kInf)),
                               _mm_andnot_ps(far_only, _mm_mul_ss(vd, _mm_set_ss(kWidenHi))));
  tmax = _mm_cvtss_f32(_mm_min_ss(end, _mm_set_ss(tmax)));  // NaN -> tmax
  return first ^ far_bit;
#else
  const bool far_only = d < tmin * kWidenLo;
  const bool near_only = d > tmax * kWidenHi;
  const float dlo = d * kWidenLo, dhi = d * kWidenHi;
  top->tmin = dlo > tmin ? dlo : tmin;
  top += !(far_only | near_only);
  const float end = far_only ? kInf : dhi;
  tmax = end < tmax ? end : tmax;
  return first ^ uint32_t(far_only);
#endif
}

// Lanes in flight: on the bunny's incoherent rays 4, 8 and 16 lanes measured alike
// (alternating runs of one probe; 2 lanes gave 1.07x, 1 lane 0.9x of single calls).
inline constexpr int kInterleavedLanes = 8;

struct Lane {
  Ray1 world;
  Ray1 object;                // the current instance's object-space ray (non-identity)
  WatertightRay1 wray;        // of *ray, in a mesh (Robust only)
  const Ray1* ray;            // &world at the top level, the instance's ray in a mesh
  const MeshAccel* mesh;      // null at the top level
  const BspNode* nodes;       // the current tree's nodes
  const BspBoxNode* boxes;    // in a mesh: its box nodes (bsp_box_node.h)
  uint32_t node;
  float tmin, tmax, limit;
  TraversalEntry1* top;       // the stack's first free entry
  TraversalEntry1* mesh_base; // where the current mesh's entries begin
  uint32_t cursor, cursor_end;  // the top-level leaf's instance references not yet entered
  uint32_t inst;              // the current instance's index
  uint32_t best_inst, best_prim;
  float best_u, best_v;
  bool occluded;
  std::size_t ray_index;
  trav_detail::InstanceMailbox1 mailbox;
  // Top-level entries below mesh_base (at most kMaxDepth, and branch_free_step writes
  // one entry past the top), the mesh's above (box_step pushes at most three a level).
  TraversalEntry1 stack[4 * (BspTree::kMaxDepth + 1)];
};

// Enters instance `index` of the current top-level leaf: false when the mailbox has
// seen it, its mesh is empty or the ray misses its root box.
template <bool Robust>
CORAY_SIMD_INLINE bool enter_instance(const SceneAccel& scene, Lane& lane, uint32_t index) {
  if (lane.mailbox.test_and_set(index)) return false;
  const InstanceRecord& inst = scene.instances[index];
  const MeshAccel& mesh = *inst.mesh;
  if (mesh.tree.box_nodes.empty()) return false;
  const Ray1& obj = object_ray1(inst, lane.world, lane.object);
  float tmin, tmax;
  if (!clip_to_root(mesh.tree, obj, lane.limit, tmin, tmax)) return false;
  lane.ray = &obj;
  if constexpr (Robust) lane.wray = make_watertight_ray1(obj.org, obj.dir);
  lane.mesh = &mesh;
  lane.inst = index;
  lane.nodes = mesh.tree.nodes.data();
  lane.boxes = mesh.tree.box_nodes.data();
  lane.node = 0;
  lane.tmin = tmin;
  lane.tmax = tmax;
  lane.mesh_base = lane.top;
  return true;
}

// Starts the load of the lane's next node: the lane reads it only a round later.
CORAY_SIMD_INLINE void prefetch_next(const Lane& lane) {
  if (!lane.mesh)
    __builtin_prefetch(&lane.nodes[lane.node]);
  else if (lane.node & (BspBoxNode::kLeafBit | BspBoxNode::kBinaryBit))
    __builtin_prefetch(&lane.nodes[lane.node & ~(BspBoxNode::kLeafBit | BspBoxNode::kBinaryBit)]);
  else
    __builtin_prefetch(&lane.boxes[lane.node]);
}

// Sets the lane's segment from stack entry `e` (its far end clipped to the hit).
CORAY_SIMD_INLINE void resume(Lane& lane, const TraversalEntry1& e) {
  lane.node = e.node;
  lane.tmin = e.tmin;
  lane.tmax = e.tmax < lane.limit ? e.tmax : lane.limit;
  prefetch_next(lane);
}

// The current leaf is done: moves the lane to the next node it must visit, as
// traverse_bsp1's pop and traverse_scene1's leaf loop do. True when the ray is done.
template <bool Robust>
CORAY_SIMD_INLINE bool advance(const SceneAccel& scene, Lane& lane) {
  for (;;) {
    if (lane.mesh) {
      if (lane.top != lane.mesh_base) {
        const TraversalEntry1& e = *--lane.top;
        if (!(e.tmin > lane.limit)) {
          resume(lane, e);
          return false;
        }
      }
      // The mesh is done: its stack is empty or every entry lies behind the hit.
      lane.top = lane.mesh_base;
      lane.mesh = nullptr;
      lane.ray = &lane.world;
      lane.nodes = scene.top.nodes.data();
    }
    if (lane.cursor < lane.cursor_end) {
      if (enter_instance<Robust>(scene, lane, scene.top.prim_refs[lane.cursor++])) return false;
      continue;
    }
    if (lane.top == lane.stack) return true;
    const TraversalEntry1& e = *--lane.top;
    if (e.tmin > lane.limit) return true;  // front to back: all others lie further
    resume(lane, e);
    return false;
  }
}

// Starts ray `r` (the caller's index i) in the lane. False when it is done at once:
// invalid (coray.h: invalid rays miss), or missing the scene's box.
inline bool start(const SceneAccel& scene, Lane& lane, const CorayRay& r, std::size_t i) {
  lane.ray_index = i;
  lane.best_inst = trav_detail::kNoInstance;
  lane.occluded = false;
  const float org[3] = {r.org_x, r.org_y, r.org_z};
  const float dir[3] = {r.dir_x, r.dir_y, r.dir_z};
  if (!trav_detail::ray_is_valid(org, dir, r.tnear, r.tfar)) return false;
  make_ray1(lane.world, org, dir, r.tnear);
  lane.limit = r.tfar;
  if (scene.top.nodes.empty()) return false;
  if (!clip_to_root(scene.top, lane.world, lane.limit, lane.tmin, lane.tmax)) return false;
  lane.mailbox = trav_detail::InstanceMailbox1{};
  lane.ray = &lane.world;
  lane.mesh = nullptr;
  lane.nodes = scene.top.nodes.data();
  lane.node = 0;
  lane.top = lane.mesh_base = lane.stack;
  lane.cursor = lane.cursor_end = 0;
  return true;
}

// One step of the lane: an inner node, or a leaf and the move to the next node.
// True when the ray is done.
template <bool Robust, bool Occlusion>
CORAY_SIMD_INLINE bool step(const SceneAccel& scene, Lane& lane) {
  if (lane.mesh && (lane.node & BspBoxNode::kBinaryBit)) {  // a small subtree: binary steps
    const uint32_t b = lane.node & ~BspBoxNode::kBinaryBit;
    const BspNode bn = lane.nodes[b];
    if (!bn.is_leaf()) {
      TraversalEntry1* entry = lane.top;
      lane.node = branch_free_step(bn, *lane.ray, lane.tmin, lane.tmax, lane.top) | BspBoxNode::kBinaryBit;
      entry->node |= BspBoxNode::kBinaryBit;  // kept or not, the entry it wrote
      prefetch_next(lane);
      return false;
    }
    if (bn.leaf_count() == 0) return advance<Robust>(scene, lane);
    lane.node = b | BspBoxNode::kLeafBit;
  } else if (lane.mesh && !(lane.node & BspBoxNode::kLeafBit)) {  // a mesh's box node
    if (!box_step(lane.boxes[lane.node], *lane.ray, lane.node, lane.tmin, lane.tmax, lane.top))
      return advance<Robust>(scene, lane);
    prefetch_next(lane);
    return false;
  }
  const BspNode n = lane.nodes[lane.node & ~BspBoxNode::kLeafBit];
  if (!lane.mesh) {
    if (!n.is_leaf()) {
      lane.node = branch_free_step(n, *lane.ray, lane.tmin, lane.tmax, lane.top);
      prefetch_next(lane);
      return false;
    }
    // A top-level leaf: its instances, one by one.
    lane.cursor = n.leaf_offset();
    lane.cursor_end = n.leaf_offset() + n.leaf_count();
    return advance<Robust>(scene, lane);
  }
  {
    const bool stop = intersect_leaf1<Robust>(
        *lane.mesh, *lane.ray, lane.wray, n.leaf_offset(), n.leaf_count(), lane.limit,
        [&](float t, float u, float v, uint32_t prim) {
          if constexpr (Occlusion) {
            return true;
          } else {
            // As intersect1_impl: t <= limit holds; the first found at equal t wins.
            if (t < lane.limit || lane.best_inst == trav_detail::kNoInstance) {
              lane.limit = t;
              lane.best_u = u;
              lane.best_v = v;
              lane.best_inst = lane.inst;
              lane.best_prim = prim;
            }
            return false;
          }
        });
    if (Occlusion && stop) {
      lane.occluded = true;
      return true;
    }
  }
  return advance<Robust>(scene, lane);
}

// Traces rays[order(0 .. n-1)] and calls finish(lane) as each ray is done
// (lane.ray_index is its position j in 0 .. n-1; order maps j to the ray).
template <bool Robust, bool Occlusion, class Order, class Finish>
inline void trace_interleaved(const SceneAccel& scene, const CorayRay* rays, std::size_t n, Order&& order,
                              Finish&& finish) {
  Lane lanes[kInterleavedLanes];
  bool live[kInterleavedLanes];
  std::size_t next = 0;
  // Fills the lane with the next ray that needs a traversal; false when none is left.
  auto refill = [&](Lane& lane) {
    while (next < n) {
      const std::size_t j = next++;
      if (start(scene, lane, rays[order(j)], j)) return true;
      finish(lane);
    }
    return false;
  };
  int running = 0;
  for (int k = 0; k < kInterleavedLanes; ++k) running += (live[k] = refill(lanes[k])) ? 1 : 0;
  while (running > 0) {
    for (int k = 0; k < kInterleavedLanes; ++k) {
      if (!live[k]) continue;
      Lane& lane = lanes[k];
      if (!step<Robust, Occlusion>(scene, lane)) continue;
      finish(lane);
      if (!(live[k] = refill(lane))) --running;
    }
  }
}
}  // namespace interleave_detail

// The rays of `order` (n of them; order(j) is the index into rays) with their
// traversals interleaved: hits[order(j)] as coray_intersect1 gives it.
template <class Order>
inline void intersect_interleaved(const SceneAccel& scene, const CorayRay* rays, std::size_t n, Order&& order,
                                  CorayHit* hits) {
  using interleave_detail::Lane;
  auto finish = [&](const Lane& lane) {
    CorayHit& h = hits[order(lane.ray_index)];
    trav_detail::write_miss(h);
    if (lane.best_inst != trav_detail::kNoInstance)
      write_hit1(scene, lane.best_inst, lane.best_prim, lane.limit, lane.best_u, lane.best_v, h);
  };
  if (scene.robust)
    interleave_detail::trace_interleaved<true, false>(scene, rays, n, order, finish);
  else
    interleave_detail::trace_interleaved<false, false>(scene, rays, n, order, finish);
}

// As intersect_interleaved, for occlusion: occluded[order(j)] = 1 or 0.
template <class Order>
inline void occluded_interleaved(const SceneAccel& scene, const CorayRay* rays, std::size_t n, Order&& order,
                                 uint8_t* occluded) {
  using interleave_detail::Lane;
  auto finish = [&](const Lane& lane) { occluded[order(lane.ray_index)] = lane.occluded ? 1 : 0; };
  if (scene.robust)
    interleave_detail::trace_interleaved<true, true>(scene, rays, n, order, finish);
  else
    interleave_detail::trace_interleaved<false, true>(scene, rays, n, order, finish);
}

CORAY_ISA_END
