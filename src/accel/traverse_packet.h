// Packet traversal of W rays with an active-lane mask (Wald 2004, ch. 7; Havran's
// packet kd traversal; Reshetov et al. 2005 for the "packets wider than SIMD" idea).
//
//   * All lanes of a traversed packet share the sign of each direction component, so
//     every lane agrees on which child is near. A packet is first split by direction
//     octant into sub-packets (lane masks), each traced on its own; after an instance
//     transform the object-space packet is split again by its object-space octant.
//   * Inner node: t_split for all lanes; near only / far only / both (far pushed with
//     the lanes that need it) by any/none over the active lanes. The same widening
//     and NaN rules as traverse_ray1.h apply, lane by lane.
//   * Leaf: every triangle against all active lanes (one record broadcast to all).
//   * Termination: a stack entry is resumed only for the lanes whose closest hit lies
//     behind its tmin; occluded lanes get limit = -inf, which retires them everywhere.
//   * Common origin (all active lanes share org, e.g. primary or shadow rays from one
//     point): detected once per query; t_split uses the scalar origin and the
//     projection test's plane numerator becomes one scalar per triangle.
//   * W may exceed the native SIMD width (vfloat<16> on AVX2 is 2 x 8 lanes): the
//     traversal decisions are then made for 16 rays at once, which amortizes them.
//
// No heap allocation: the stack (BspTree::kMaxDepth entries) lives in locals.
#pragma once
#include <cstdint>

#include "accel/intersect_triangle.h"
#include "accel/scene_accel.h"
#include "accel/traverse_ray1.h"
#include "coray/coray.h"

CORAY_ISA_BEGIN

template <int W>
struct PacketRay {
  vfloat<W> org[3];
  vfloat<W> dir[3];
  vfloat<W> rdir[3];
  vfloat<W> tnear;
};

// Running result of a packet: limit = closest t so far (starts at tfar; -inf marks an
// occluded lane in occlusion queries), with its barycentrics, instance and compact
// primitive index.
template <int W>
struct PacketHitState {
  vfloat<W> limit;
  vfloat<W> u, v;
  vint<W> inst;
  vint<W> prim;
  // Occlusion queries through traverse_scene_packet (trace_packet_valid) only: when
  // set, a transparent instance (InstanceRecord::transparent) retires no lane; the
  // lanes that hit one are added to it instead, so one query tells blocked lanes (an
  // opaque hit), free ones and those that only cross transparent surfaces apart (the
  // renderer's shadow rays).
  vmask<W>* crossed_transparent = nullptr;
  // No hit yet in any lane (limit is set by the caller).
  CORAY_SIMD_INLINE void clear_hit() {
    u = v = vfloat<W>(0.0f);
    inst = vint<W>(-1);
    prim = vint<W>(0);
  }
};

namespace packet_detail {

template <int W>
CORAY_SIMD_INLINE void widen(const vfloat<W>& d, vfloat<W>& lo, vfloat<W>& hi) {
  const vfloat<W> a = d * vfloat<W>(trav_detail::kWidenLo);
  const vfloat<W> b = d * vfloat<W>(trav_detail::kWidenHi);
  lo = min(a, b);  // NaN in, NaN out (min/max return b when either is NaN)
  hi = max(a, b);
}

// Clips each lane's segment [tmin, tmax] to `box` (the slab test, widened; a NaN
// bound, a lane in a face plane, is ignored). sign: the lanes' direction octant.
template <int W, bool CommonOrigin>
CORAY_SIMD_INLINE void clip_to_box(const Box3& box, const PacketRay<W>& ray, const float org_s[3],
                                   const uint32_t sign[3], vfloat<W>& tmin, vfloat<W>& tmax) {
  using V = vfloat<W>;
  for (int a = 0; a < 3; ++a) {
    const float near_plane = sign[a] ? box.hi[a] : box.lo[a];
    const float far_plane = sign[a] ? box.lo[a] : box.hi[a];
    V lo, hi, dummy;
    if constexpr (CommonOrigin) {
      widen(V(near_plane - org_s[a]) * ray.rdir[a], lo, dummy);
      widen(V(far_plane - org_s[a]) * ray.rdir[a], dummy, hi);
    } else {
      widen((V(near_plane) - ray.org[a]) * ray.rdir[a], lo, dummy);
      widen((V(far_plane) - ray.org[a]) * ray.rdir[a], dummy, hi);
    }
    tmin = select(lo > tmin, lo, tmin);  // NaN is ignored
    tmax = select(hi < tmax, hi, tmax);
  }
}

// Lanes of `bits` whose octant equals that of lane `lane`.
CORAY_SIMD_INLINE uint32_t octant_group(uint32_t bits, uint32_t sx, uint32_t sy, uint32_t sz, int lane) {
  const uint32_t ax = (sx >> lane) & 1u ? sx : ~sx;
  const uint32_t ay = (sy >> lane) & 1u ? sy : ~sy;
  const uint32_t az = (sz >> lane) & 1u ? sz : ~sz;
  return bits & ax & ay & az;
}

// Per-ray mailbox of instances: the lanes that already traversed an instance skip it
// when another top-level leaf references it again.
template <int W>
struct InstanceMailbox {
  uint32_t id[8] = {trav_detail::kNoInstance, trav_detail::kNoInstance, trav_detail::kNoInstance,
                    trav_detail::kNoInstance, trav_detail::kNoInstance, trav_detail::kNoInstance,
                    trav_detail::kNoInstance, trav_detail::kNoInstance};
  uint32_t lanes[8] = {};
  uint32_t next = 0;
  // Returns the lanes of `bits` that have not traversed `inst` yet and marks them.
  CORAY_SIMD_INLINE uint32_t claim(uint32_t inst, uint32_t bits) {
    for (int s = 0; s < 8; ++s) {
      if (id[s] == inst) {
        const uint32_t fresh = bits & ~lanes[s];
        lanes[s] |= fresh;
        return fresh;
      }
    }
    const uint32_t s = next++ & 7u;
    id[s] = inst;
    lanes[s] = bits;
    return bits;
  }
};

}  // namespace packet_detail

template <int W, bool CommonOrigin, class LeafFn>
inline void traverse_bsp_subtree_packet(const BspTree& tree, uint32_t node, vmask<W> active, vfloat<W> tmin,
                                        vfloat<W> tmax, const PacketRay<W>& ray, const float org_s[3],
                                        const uint32_t sign[3], const vfloat<W>& limit, LeafFn&& leaf);

// Traverses `tree` for the lanes of `active` (all sharing the direction signs `sign`)
// and calls leaf(first_ref, count, active_lanes) for each leaf in front-to-back order.
// `limit` is read after every leaf (it holds the closest t per lane).
template <int W, bool CommonOrigin, class LeafFn>
inline void traverse_bsp_packet(const BspTree& tree, vmask<W> active, const PacketRay<W>& ray,
                                           const float org_s[3], const uint32_t sign[3],
                                           const vfloat<W>& limit, LeafFn&& leaf) {
  if (tree.nodes.empty()) return;
  vfloat<W> tmin = ray.tnear, tmax = limit;
  packet_detail::clip_to_box<W, CommonOrigin>(tree.bounds, ray, org_s, sign, tmin, tmax);
  active &= tmin <= tmax;
  if (none(active)) return;
  traverse_bsp_subtree_packet<W, CommonOrigin>(tree, 0, active, tmin, tmax, ray, org_s, sign, limit, leaf);
}

// The traversal loop from `node` on, for lanes whose segments inside its cell are
// [tmin, tmax] (the root: the segments clipped to the tree's box; traverse_frustum.h
// hands a subtree over with the segments clipped to the subtree's cell).
template <int W, bool CommonOrigin, class LeafFn>
inline void traverse_bsp_subtree_packet(const BspTree& tree, uint32_t node, vmask<W> active, vfloat<W> tmin,
                                        vfloat<W> tmax, const PacketRay<W>& ray, const float org_s[3],
                                        const uint32_t sign[3], const vfloat<W>& limit, LeafFn&& leaf) {
  using packet_detail::widen;
  using V = vfloat<W>;
  using M = vmask<W>;
  struct Entry {
    V tmin, tmax;
    M active;
    uint32_t node;
  };
  Entry stack[BspTree::kMaxDepth + 1];
  int sp = 0;
  const BspNode* nodes = tree.nodes.data();
  for (;;) {
    BspNode n = nodes[node];
    while (!n.is_leaf()) {
      const uint32_t axis = n.axis();
      V d;
      if constexpr (CommonOrigin)
        d = V(n.split() - org_s[axis]) * ray.rdir[axis];
      else
        d = (V(n.split()) - ray.org[axis]) * ray.rdir[axis];
      const uint32_t first = n.left_child() + sign[axis];
      const uint32_t second = first ^ 1u;
      // As in traverse_bsp1: tmin >= 0, so comparing d with the widened ends of the
      // segment is the widened-d test, with the multiplications off the chain from
      // one node to the next.
      const M need_near = andnot(d < tmin * V(trav_detail::kWidenLo), active);
      const M need_far = andnot(d > tmax * V(trav_detail::kWidenHi), active);
      V dlo, dhi;
      widen(d, dlo, dhi);
      if (none(need_far)) {
        node = first;
        tmax = select(dhi < tmax, dhi, tmax);
      } else if (none(need_near)) {
        node = second;
        tmin = select(dlo > tmin, dlo, tmin);
      } else {
        Entry& e = stack[sp++];
        e.node = second;
        e.tmin = select(dlo > tmin, dlo, tmin);
        e.tmax = tmax;
        e.active = need_far;
        node = first;
        tmax = select(dhi < tmax, dhi, tmax);
        active = need_near;
      }
      n = nodes[node];
      if (!n.is_leaf()) __builtin_prefetch(&nodes[n.left_child()]);
    }
    if (n.leaf_count() != 0) leaf(n.leaf_offset(), n.leaf_count(), active);
    // Resume the next entry that still has lanes whose closest hit lies behind it.
    for (;;) {
      if (sp == 0) return;
      const Entry& e = stack[--sp];
      const M resume = e.active & (e.tmin <= limit);
      if (none(resume)) continue;
      node = e.node;
      tmin = e.tmin;
      tmax = select(limit < e.tmax, limit, e.tmax);
      active = resume;
      break;
    }
  }
}

// Tests the references refs[0 .. count) of a leaf against the lanes of `lanes`,
// lowering hit.limit (occlusion: a hit sets the lane's limit to -inf, retiring it).
template <int W, bool Robust, bool Occlusion, bool CommonOrigin>
CORAY_SIMD_INLINE void intersect_leaf_packet(const MeshAccel& mesh, const WatertightPacket<W>& wpacket,
                                             const uint32_t* refs, uint32_t count, vmask<W> lanes,
                                             const PacketRay<W>& ray, const float org_s[3], PacketHitState<W>& hit,
                                             uint32_t inst_index) {
  using V = vfloat<W>;
  using M = vmask<W>;
  const ProjectionTriangle* proj = mesh.projection_if_built();
  const TriangleVertices* verts = mesh.vertices.data();
  for (uint32_t j = 0; j < count; ++j) {
    const uint32_t prim = refs[j];
    V t, u, v;
    M m;
    if constexpr (Robust) {
      if (j + 1 < count) __builtin_prefetch(&verts[refs[j + 1]]);
      m = intersect_watertight(verts[prim], wpacket, lanes, ray.org, ray.tnear, hit.limit, t, u, v,
                               CommonOrigin ? org_s : nullptr);
    } else {
      if (j + 1 < count) __builtin_prefetch(&proj[refs[j + 1]]);
      if constexpr (CommonOrigin)
        m = intersect_projection_common_origin(proj[prim], lanes, org_s, ray.dir, ray.tnear, hit.limit, t, u, v);
      else
        m = intersect_projection(proj[prim], lanes, ray.org, ray.dir, ray.tnear, hit.limit, t, u, v);
    }
    if (none(m)) continue;
    if constexpr (Occlusion) {
      hit.limit = select(m, V::neg_inf(), hit.limit);
      lanes = andnot(m, lanes);
      if (none(lanes)) return;
    } else {
      hit.limit = select(m, t, hit.limit);
      hit.u = select(m, u, hit.u);
      hit.v = select(m, v, hit.v);
      hit.inst = select(m, vint<W>(static_cast<int32_t>(inst_index)), hit.inst);
      hit.prim = select(m, vint<W>(static_cast<int32_t>(prim)), hit.prim);
    }
  }
}

// Traverses one mesh (object space) for the lanes of `active`. Occlusion: a hit sets
// the lane's limit to -inf (retired).
template <int W, bool Robust, bool Occlusion, bool CommonOrigin>
inline void traverse_mesh_packet(const MeshAccel& mesh, const vmask<W>& active, const PacketRay<W>& ray,
                                            const float org_s[3], const uint32_t sign[3],
                                            PacketHitState<W>& hit, uint32_t inst_index) {
  WatertightPacket<W> wpacket;
  if constexpr (Robust) make_watertight_packet(wpacket, active, ray.org, ray.dir);
  const uint32_t* refs = mesh.tree.prim_refs.data();
  traverse_bsp_packet<W, CommonOrigin>(
      mesh.tree, active, ray, org_s, sign, hit.limit, [&](uint32_t first, uint32_t count, vmask<W> lanes) {
        intersect_leaf_packet<W, Robust, Occlusion, CommonOrigin>(mesh, wpacket, refs + first, count, lanes, ray,
                                                                  org_s, hit, inst_index);
      });
}

// Object-space packet of a transformed instance (dir not renormalized: t is shared).
template <int W>
CORAY_SIMD_INLINE void transform_packet(const InstanceRecord& inst, const PacketRay<W>& world, PacketRay<W>& obj) {
  using V = vfloat<W>;
  const float* m = inst.object_from_world;
  for (int r = 0; r < 3; ++r) {
    const V m0(m[4 * r + 0]), m1(m[4 * r + 1]), m2(m[4 * r + 2]), m3(m[4 * r + 3]);
    obj.org[r] = madd(m0, world.org[0], madd(m1, world.org[1], madd(m2, world.org[2], m3)));
    obj.dir[r] = madd(m0, world.dir[0], madd(m1, world.dir[1], m2 * world.dir[2]));
    obj.rdir[r] = V(1.0f) / obj.dir[r];  // exact: +-0 -> +-inf
  }
  obj.tnear = world.tnear;
}

// Traces the packet through one instance, splitting it by object-space octant.
template <int W, bool Robust, bool Occlusion, bool CommonOrigin>
inline void trace_instance_packet(const InstanceRecord& inst, uint32_t inst_index, uint32_t lane_bits,
                                             const PacketRay<W>& world, const float world_org_s[3],
                                             const uint32_t world_sign[3], PacketHitState<W>& hit) {
  if (inst.identity) {
    traverse_mesh_packet<W, Robust, Occlusion, CommonOrigin>(*inst.mesh, vmask<W>::from_bits(lane_bits), world,
                                                             world_org_s, world_sign, hit, inst_index);
    return;
  }
  PacketRay<W> obj;
  transform_packet(inst, world, obj);
  float obj_org_s[3] = {0.0f, 0.0f, 0.0f};
  if constexpr (CommonOrigin) trav_detail::transform_point(inst.object_from_world, world_org_s, obj_org_s);
  const uint32_t sx = movemask(signbit_mask(obj.dir[0]));
  const uint32_t sy = movemask(signbit_mask(obj.dir[1]));
  const uint32_t sz = movemask(signbit_mask(obj.dir[2]));
  for (uint32_t rest = lane_bits; rest;) {
    const int lane = __builtin_ctz(rest);
    const uint32_t group = packet_detail::octant_group(rest, sx, sy, sz, lane);
    rest &= ~group;
    const uint32_t sign[3] = {(sx >> lane) & 1u, (sy >> lane) & 1u, (sz >> lane) & 1u};
    traverse_mesh_packet<W, Robust, Occlusion, CommonOrigin>(*inst.mesh, vmask<W>::from_bits(group), obj,
                                                             obj_org_s, sign, hit, inst_index);
  }
}

// An occlusion query's visit of a transparent instance when the query marks crossed
// lanes (PacketHitState::crossed_transparent): the same any-hit query into a state of
// its own, whose retired lanes are the ones that crossed. Out of line, so that the
// traversal that inlines trace_instance_packet stays as it was for every other query.
template <int W, bool Robust, bool CommonOrigin>
[[gnu::noinline]] void mark_crossed_transparent(const InstanceRecord& inst, uint32_t inst_index, uint32_t lane_bits,
                                                const PacketRay<W>& world, const float world_org_s[3],
                                                const uint32_t world_sign[3], PacketHitState<W>& hit) {
  PacketHitState<W> probe;
  probe.limit = hit.limit;
  trace_instance_packet<W, Robust, true, CommonOrigin>(inst, inst_index, lane_bits, world, world_org_s, world_sign,
                                                       probe);
  *hit.crossed_transparent |= vmask<W>::from_bits(lane_bits) & (probe.limit == vfloat<W>::neg_inf());
}

// Two-level traversal of one octant sub-packet.
template <int W, bool Robust, bool Occlusion, bool CommonOrigin>
inline void traverse_scene_packet(const SceneAccel& scene, const vmask<W>& active,
                                             const PacketRay<W>& world, const float org_s[3],
                                             const uint32_t sign[3], PacketHitState<W>& hit) {
  packet_detail::InstanceMailbox<W> mailbox;
  const uint32_t* refs = scene.top.prim_refs.data();
  traverse_bsp_packet<W, CommonOrigin>(
      scene.top, active, world, org_s, sign, hit.limit, [&](uint32_t first, uint32_t count, vmask<W> lanes) {
        const uint32_t bits = movemask(lanes);
        for (uint32_t j = 0; j < count; ++j) {
          const uint32_t index = refs[first + j];
          // Lanes still searching (occluded lanes have limit -inf).
          const uint32_t live = bits & movemask(hit.limit >= world.tnear);
          const uint32_t fresh = mailbox.claim(index, live);
          if (!fresh) continue;
          if constexpr (Occlusion) {
            if (hit.crossed_transparent && scene.instances[index].transparent) {
              mark_crossed_transparent<W, Robust, CommonOrigin>(scene.instances[index], index, fresh, world, org_s,
                                                                sign, hit);
              continue;
            }
          }
          trace_instance_packet<W, Robust, Occlusion, CommonOrigin>(scene.instances[index], index, fresh, world,
                                                                    org_s, sign, hit);
        }
      });
}

// ---------------------------------------------------------------------------
// Query entry points over SoA views (so that a CorayRay16 can be traced as two
// packets of 8, and the stream can trace its own gathered packets).

struct RaySoAView {
  const float* org[3];
  const float* dir[3];
  const float* tnear;
  const float* tfar;
};

struct HitSoAView {
  float* t;
  float* u;
  float* v;
  float* Ng[3];
  uint32_t* geometry_id;
  uint32_t* primitive_id;
  uint32_t* instance_id;
};

// Loads lanes [0, W) of the view, validates them (invalid rays miss) and prepares the
// packet. Returns the lanes to trace; `requested` are the lanes the caller marked
// active (they all get an output).
// Writes the lanes of `requested` of a finished packet into the caller's arrays: a
// miss for lanes without a hit, else t, u, v, world Ng and the ids.
template <int W>
inline void write_packet_hits(const SceneAccel& scene, const PacketHitState<W>& hit, const vmask<W>& requested,
                              const HitSoAView& out) {
  alignas(64) float t[W], u[W], v[W];
  alignas(64) int32_t inst[W], prim[W];
  storeu(t, hit.limit);
  storeu(u, hit.u);
  storeu(v, hit.v);
  storeu(inst, hit.inst);
  storeu(prim, hit.prim);
  for (uint32_t bits = movemask(requested); bits; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    if (inst[i] < 0) {
      out.t[i] = trav_detail::kInf;
      out.u[i] = out.v[i] = 0.0f;
      out.Ng[0][i] = out.Ng[1][i] = out.Ng[2][i] = 0.0f;
      out.geometry_id[i] = out.primitive_id[i] = out.instance_id[i] = CORAY_INVALID_ID;
      continue;
    }
    const InstanceRecord& rec = scene.instances[static_cast<uint32_t>(inst[i])];
    out.t[i] = t[i];
    out.u[i] = u[i];
    out.v[i] = v[i];
    float ng[3];
    trav_detail::world_normal(rec, static_cast<uint32_t>(prim[i]), ng);
    out.Ng[0][i] = ng[0];
    out.Ng[1][i] = ng[1];
    out.Ng[2][i] = ng[2];
    out.geometry_id[i] = rec.geometry_id;
    out.primitive_id[i] = rec.mesh->caller_index(static_cast<uint32_t>(prim[i]));
    out.instance_id[i] = rec.instance_id;
  }
}

template <int W>
inline vmask<W> load_packet(const int32_t* valid, const RaySoAView& in, PacketRay<W>& ray,
                                       vfloat<W>& tfar, vmask<W>& requested) {
  using V = vfloat<W>;
  using M = vmask<W>;
  requested = vint<W>::loadu(valid) != vint<W>(0);
  const V inf = V::pos_inf();
  M ok = requested;
  M nonzero(false);
  for (int a = 0; a < 3; ++a) {
    ray.org[a] = V::loadu(in.org[a]);
    ray.dir[a] = V::loadu(in.dir[a]);
    ok &= (abs(ray.org[a]) < inf) & (abs(ray.dir[a]) < inf);
    nonzero |= ray.dir[a] != V(0.0f);
  }
  ray.tnear = V::loadu(in.tnear);
  tfar = V::loadu(in.tfar);
  ok &= nonzero & (ray.tnear >= V(0.0f)) & (ray.tnear <= tfar);
  // Inactive and invalid lanes get a harmless ray so that no lane computes NaN noise.
  for (int a = 0; a < 3; ++a) {
    ray.org[a] = select(ok, ray.org[a], V(0.0f));
    ray.dir[a] = select(ok, ray.dir[a], V(1.0f));
    ray.rdir[a] = V(1.0f) / ray.dir[a];
  }
  ray.tnear = select(ok, ray.tnear, V(0.0f));
  tfar = select(ok, tfar, V(0.0f));
  return ok;
}

template <int W, bool Robust, bool Occlusion>
inline void trace_packet_valid(const SceneAccel& scene, const vmask<W>& ok, const PacketRay<W>& ray,
                                          PacketHitState<W>& hit) {
  if (none(ok)) return;
  // Common origin: every active lane has the origin of the first active lane.
  const int first = bsf(ok);
  const float org_s[3] = {ray.org[0][first], ray.org[1][first], ray.org[2][first]};
  const bool common = all(ok, (ray.org[0] == vfloat<W>(org_s[0])) & (ray.org[1] == vfloat<W>(org_s[1])) &
                                  (ray.org[2] == vfloat<W>(org_s[2])));
  const uint32_t sx = movemask(signbit_mask(ray.dir[0]));
  const uint32_t sy = movemask(signbit_mask(ray.dir[1]));
  const uint32_t sz = movemask(signbit_mask(ray.dir[2]));
  for (uint32_t rest = movemask(ok); rest;) {
    const int lane = __builtin_ctz(rest);
    const uint32_t group = packet_detail::octant_group(rest, sx, sy, sz, lane);
    rest &= ~group;
    const uint32_t sign[3] = {(sx >> lane) & 1u, (sy >> lane) & 1u, (sz >> lane) & 1u};
    if (common)
      traverse_scene_packet<W, Robust, Occlusion, true>(scene, vmask<W>::from_bits(group), ray, org_s, sign, hit);
    else
      traverse_scene_packet<W, Robust, Occlusion, false>(scene, vmask<W>::from_bits(group), ray, org_s, sign, hit);
  }
}

template <int W, bool Robust>
inline void intersect_packet_impl(const SceneAccel& scene, const int32_t* valid, const RaySoAView& in,
                                             const HitSoAView& out) {
  PacketRay<W> ray;
  PacketHitState<W> hit;
  vmask<W> requested;
  const vmask<W> ok = load_packet<W>(valid, in, ray, hit.limit, requested);
  hit.clear_hit();
  trace_packet_valid<W, Robust, false>(scene, ok, ray, hit);
  write_packet_hits<W>(scene, hit, requested, out);
}

template <int W, bool Robust>
inline uint32_t occluded_packet_impl(const SceneAccel& scene, const int32_t* valid, const RaySoAView& in) {
  PacketRay<W> ray;
  PacketHitState<W> hit;
  vmask<W> requested;
  const vmask<W> ok = load_packet<W>(valid, in, ray, hit.limit, requested);
  trace_packet_valid<W, Robust, true>(scene, ok, ray, hit);
  return movemask(ok & (hit.limit == vfloat<W>::neg_inf()));  // bit i: lane i occluded
}

template <int W>
inline void intersect_packet(const SceneAccel& scene, const int32_t* valid, const RaySoAView& in,
                             const HitSoAView& out) {
  if (scene.robust)
    intersect_packet_impl<W, true>(scene, valid, in, out);
  else
    intersect_packet_impl<W, false>(scene, valid, in, out);
}

template <int W>
inline uint32_t occluded_packet(const SceneAccel& scene, const int32_t* valid, const RaySoAView& in) {
  return scene.robust ? occluded_packet_impl<W, true>(scene, valid, in) : occluded_packet_impl<W, false>(scene, valid, in);
}

// Views of lanes [offset, offset + ...) of the C packet structs.
template <class RayN>
CORAY_SIMD_INLINE RaySoAView ray_view(const RayN& r, int offset) {
  return RaySoAView{{r.org_x + offset, r.org_y + offset, r.org_z + offset},
                    {r.dir_x + offset, r.dir_y + offset, r.dir_z + offset},
                    r.tnear + offset,
                    r.tfar + offset};
}
template <class HitN>
CORAY_SIMD_INLINE HitSoAView hit_view(HitN& h, int offset) {
  return HitSoAView{h.t + offset,
                    h.u + offset,
                    h.v + offset,
                    {h.Ng_x + offset, h.Ng_y + offset, h.Ng_z + offset},
                    h.geometry_id + offset,
                    h.primitive_id + offset,
                    h.instance_id + offset};
}

CORAY_ISA_END
