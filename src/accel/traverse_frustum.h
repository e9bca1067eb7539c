// Frustum traversal: K packets of W lanes (e.g. 4 x 16 = an 8x8 pixel tile) that
// share one origin and one direction octant walk the kd-tree once, as a whole, with
// interval arithmetic (Wald, Boulos and Shirley's interval culling of ray packets;
// Reshetov, Soupikov and Hurley 2005 for trees walked by a frustum of many rays).
//
//   * With a common origin o, a lane's t_split is (split - o[axis]) * rdir[axis]
//     with one scalar difference for every lane, so the lanes' t_split lie between
//     (split - o) * rdir_lo and (split - o) * rdir_hi, the rdir range of the frustum
//     (one sign per axis: the octant). Rounding is monotonic, so these bounds are the
//     exact extremes of the lanes' own values.
//   * The frustum keeps one segment [tmin, tmax]: the smallest tnear and the largest
//     closest hit of its lanes. Far only when every lane's t_split lies before tmin,
//     near only when every one lies behind tmax, else both (far pushed). Each lane's
//     own decisions would visit a subset of these cells: the traversal is exact for
//     every lane, only more cells are visited.
//   * Widening (2^-20, as in traverse_ray1.h) on the t_split and root-box bounds; a
//     NaN bound (a lane in the plane) makes both children visited.
//   * The cell box is carried along; at a leaf each packet tests it against its own
//     lanes (the slab test with the same widening) and only the lanes whose segment
//     [tnear, closest hit] meets the cell test the leaf's triangles, with the packet
//     kernels' triangle tests (so a lane gets the hits the packet kernel gives it).
//   * An entry is resumed only while some lane's closest hit lies behind its tmin;
//     occluded lanes have limit -inf and retire.
//
// Per node this costs a few scalar operations for all K * W rays instead of a vector
// step per packet. Frusta that are not common-origin and single-octant are traced
// packet by packet (trace_frustum_valid checks).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "accel/traverse_packet.h"
#include "math/vec3_packet.h"

CORAY_ISA_BEGIN

template <int W, int K>
struct FrustumRays {
  const PacketRay<W>* packet;  // K packets, all lanes with origin `org`
  vmask<W> active[K];
  float org[3];
  uint32_t sign[3];            // the octant: 1 where dir's sign bit is set
  float rdir_lo[3], rdir_hi[3];  // range of rdir over the active lanes
};

namespace frustum_detail {

using trav_detail::kInf;

// Leaves a frustum reaches before its occupancy decides whether it stays one.
inline constexpr uint32_t kSparseLeaves = 4;

// Widened range of (plane - org) * rdir for rdir in [rlo, rhi] (one sign).
CORAY_SIMD_INLINE void t_range(float diff, float rlo, float rhi, float& lo, float& hi) {
  const float a = diff * rlo, b = diff * rhi;
  if (a != a || b != b) {  // 0 * inf: some lane lies in the plane
    lo = -kInf;
    hi = kInf;
    return;
  }
  float l = a < b ? a : b, h = a < b ? b : a, dummy;
  trav_detail::widen(l, l, dummy);
  trav_detail::widen(h, dummy, h);
  lo = l;
  hi = h;
}

// Lanes of `lanes` whose segment [tnear, limit] meets the cell (slab test, widened),
// and their segments inside it, [enter, exit].
template <int W>
CORAY_SIMD_INLINE vmask<W> segments_in_cell(const Box3& cell, const PacketRay<W>& ray, const float org[3],
                                            const uint32_t sign[3], const vfloat<W>& limit, vmask<W> lanes,
                                            vfloat<W>& enter, vfloat<W>& exit) {
  enter = ray.tnear;
  exit = limit;
  packet_detail::clip_to_box<W, true>(cell, ray, org, sign, enter, exit);
  return lanes & (enter <= exit);
}

template <int W>
CORAY_SIMD_INLINE vmask<W> lanes_in_cell(const Box3& cell, const PacketRay<W>& ray, const float org[3],
                                         const uint32_t sign[3], const vfloat<W>& limit, vmask<W> lanes) {
  vfloat<W> enter, exit;
  return segments_in_cell(cell, ray, org, sign, limit, lanes, enter, exit);
}

template <int W, int K>
CORAY_SIMD_INLINE float farthest_limit(const FrustumRays<W, K>& fr, const PacketHitState<W>* hit) {
  float m = -kInf;
  for (int k = 0; k < K; ++k)
    if (any(fr.active[k])) m = std::max(m, reduce_max(fr.active[k], hit[k].limit));
  return m;
}

}  // namespace frustum_detail

// Walks `tree` for the frustum and calls leaf(first_ref, count, cell) for each leaf
// it reaches, front to back along the frustum. hit[k].limit is read after each leaf.
// An entry that only one packet still needs (no lane of the others has its closest
// hit behind the entry's tmin) is offered to handoff(k, node, cell): true when it
// traced packet k through that subtree itself, false to go on as a frustum. Without
// it one lane that misses the front surface would drag all K packets through
// everything behind it.
template <int W, int K, class LeafFn, class HandoffFn>
inline void traverse_bsp_frustum(const BspTree& tree, const FrustumRays<W, K>& fr, const PacketHitState<W>* hit,
                                 LeafFn&& leaf, HandoffFn&& handoff) {
  using namespace frustum_detail;
  if (tree.nodes.empty()) return;
  float tmin = kInf;
  for (int k = 0; k < K; ++k)
    if (any(fr.active[k])) tmin = std::min(tmin, reduce_min(fr.active[k], fr.packet[k].tnear));
  float tmax = farthest_limit(fr, hit);
  for (int a = 0; a < 3; ++a) {
    const float near_plane = fr.sign[a] ? tree.bounds.hi[a] : tree.bounds.lo[a];
    const float far_plane = fr.sign[a] ? tree.bounds.lo[a] : tree.bounds.hi[a];
    float lo, hi, dummy;
    t_range(near_plane - fr.org[a], fr.rdir_lo[a], fr.rdir_hi[a], lo, dummy);
    t_range(far_plane - fr.org[a], fr.rdir_lo[a], fr.rdir_hi[a], dummy, hi);
    tmin = std::max(tmin, lo);
    tmax = std::min(tmax, hi);
  }
  if (!(tmin <= tmax)) return;

  struct Entry {
    Box3 cell;
    float tmin, tmax;
    uint32_t node;
  };
  Entry stack[BspTree::kMaxDepth + 1];
  int sp = 0;
  const BspNode* nodes = tree.nodes.data();
  uint32_t node = 0;
  Box3 cell = tree.bounds;
  uint32_t leaves = 0, leaf_packets = 0;  // leaves reached, and packets with lanes in them
  for (;;) {
    BspNode n = nodes[node];
    while (!n.is_leaf()) {
      const uint32_t axis = n.axis();
      const float split = n.split();
      float dlo, dhi;
      t_range(split - fr.org[axis], fr.rdir_lo[axis], fr.rdir_hi[axis], dlo, dhi);
      const uint32_t first = n.left_child() + fr.sign[axis];
      const uint32_t second = first ^ 1u;
      // The near child is the low side for a positive direction, the high side else.
      const bool near_is_low = fr.sign[axis] == 0;
      if (dhi < tmin) {
        node = second;  // every lane's plane lies before its segment: far only
        (near_is_low ? cell.lo[axis] : cell.hi[axis]) = split;
      } else if (dlo > tmax) {
        node = first;  // every lane's plane lies behind its segment: near only
        (near_is_low ? cell.hi[axis] : cell.lo[axis]) = split;
      } else {
        Entry& e = stack[sp++];
        e.node = second;
        e.tmin = std::max(dlo, tmin);
        e.tmax = tmax;
        e.cell = cell;
        (near_is_low ? e.cell.lo[axis] : e.cell.hi[axis]) = split;
        (near_is_low ? cell.hi[axis] : cell.lo[axis]) = split;
        node = first;
        tmax = std::min(dhi, tmax);
      }
      n = nodes[node];
      if (!n.is_leaf()) __builtin_prefetch(&nodes[n.left_child()]);
    }
    if (n.leaf_count() != 0) {
      leaf_packets += leaf(n.leaf_offset(), n.leaf_count(), cell);
      ++leaves;
    }
    for (;;) {
      if (sp == 0) return;
      const Entry& e = stack[--sp];
      uint32_t needed = 0;
      float far_limit = -kInf;
      for (int k = 0; k < K; ++k) {
        if (none(fr.active[k])) continue;
        const float m = reduce_max(fr.active[k], hit[k].limit);
        if (m >= e.tmin) needed |= 1u << k, far_limit = std::max(far_limit, m);
      }
      if (needed == 0) continue;
      if ((needed & (needed - 1)) == 0 && handoff(__builtin_ctz(needed), e.node, e.cell)) continue;
      // Sparse frusta (rays far apart next to the cells: far objects, many small
      // ones) reach many leaves that most of their packets miss; once the leaves so
      // far held lanes of fewer than half the packets, the rest goes packet by packet.
      if (leaves >= frustum_detail::kSparseLeaves && 2 * leaf_packets < leaves * uint32_t(K)) {
        bool handed = true;
        for (uint32_t m = needed; m && handed; m &= m - 1) handed = handoff(__builtin_ctz(m), e.node, e.cell);
        if (handed) continue;
      }
      node = e.node;
      tmin = e.tmin;
      tmax = std::min(e.tmax, far_limit);
      cell = e.cell;
      break;
    }
  }
}

// One mesh (object space) for the frustum.
template <int W, int K, bool Robust, bool Occlusion>
inline void traverse_mesh_frustum(const MeshAccel& mesh, const FrustumRays<W, K>& fr, PacketHitState<W>* hit,
                                  uint32_t inst_index) {
  WatertightPacket<W> wpacket[K];
  if constexpr (Robust)
    for (int k = 0; k < K; ++k) make_watertight_packet(wpacket[k], fr.active[k], fr.packet[k].org, fr.packet[k].dir);
  const uint32_t* refs = mesh.tree.prim_refs.data();
  auto leaf = [&](uint32_t first, uint32_t count, const Box3& cell) {
    uint32_t packets = 0;
    for (int k = 0; k < K; ++k) {
      if (none(fr.active[k])) continue;
      const vmask<W> lanes =
          frustum_detail::lanes_in_cell(cell, fr.packet[k], fr.org, fr.sign, hit[k].limit, fr.active[k]);
      if (none(lanes)) continue;
      ++packets;
      intersect_leaf_packet<W, Robust, Occlusion, true>(mesh, wpacket[k], refs + first, count, lanes, fr.packet[k],
                                                        fr.org, hit[k], inst_index);
    }
    return packets;
  };
  // One packet left for a subtree: the packet traversal from that node, its lanes'
  // segments clipped to the subtree's cell.
  auto handoff = [&](int k, uint32_t node, const Box3& cell) {
    vfloat<W> enter, exit;
    const vmask<W> lanes = frustum_detail::segments_in_cell(cell, fr.packet[k], fr.org, fr.sign, hit[k].limit,
                                                            fr.active[k], enter, exit);
    if (any(lanes))
      traverse_bsp_subtree_packet<W, true>(mesh.tree, node, lanes, enter, exit, fr.packet[k], fr.org, fr.sign,
                                           hit[k].limit, [&](uint32_t first, uint32_t count, vmask<W> l) {
                                             intersect_leaf_packet<W, Robust, Occlusion, true>(
                                                 mesh, wpacket[k], refs + first, count, l, fr.packet[k], fr.org,
                                                 hit[k], inst_index);
                                           });
    return true;
  };
  traverse_bsp_frustum<W, K>(mesh.tree, fr, hit, leaf, handoff);
}

// Fills the octant and rdir range of a frustum whose packets and active lanes are
// set; false when the active lanes do not share one octant.
template <int W, int K>
inline bool frustum_bounds(FrustumRays<W, K>& fr) {
  bool first = true;
  for (int k = 0; k < K; ++k) {
    const vmask<W> m = fr.active[k];
    if (none(m)) continue;
    const uint32_t bits = movemask(m);
    for (int a = 0; a < 3; ++a) {
      const uint32_t neg = movemask(signbit_mask(fr.packet[k].dir[a])) & bits;
      if (neg != 0 && neg != bits) return false;
      const uint32_t s = neg ? 1u : 0u;
      const float lo = reduce_min(m, fr.packet[k].rdir[a]), hi = reduce_max(m, fr.packet[k].rdir[a]);
      if (first) {
        fr.sign[a] = s;
        fr.rdir_lo[a] = lo;
        fr.rdir_hi[a] = hi;
      } else {
        if (fr.sign[a] != s) return false;
        fr.rdir_lo[a] = std::min(fr.rdir_lo[a], lo);
        fr.rdir_hi[a] = std::max(fr.rdir_hi[a], hi);
      }
    }
    first = false;
  }
  return !first;
}

// Two-level traversal of a frustum. At each instance the frustum keeps only the lanes
// still searching whose segment meets the instance's world box (without this, one lane
// that misses the front objects drags the whole frustum through every instance behind
// them: the shared segment reaches as far as its farthest lane). One packet left: it
// is traced as a packet; more: as a frustum of those lanes (in object space, when the
// instance's transform keeps them in one octant; else packet by packet).
template <int W, int K, bool Robust, bool Occlusion>
inline void traverse_scene_frustum(const SceneAccel& scene, const FrustumRays<W, K>& fr, PacketHitState<W>* hit) {
  trav_detail::InstanceMailbox1 mailbox;
  const uint32_t* refs = scene.top.prim_refs.data();
  auto no_handoff = [](int, uint32_t, const Box3&) { return false; };  // the top level stays a frustum
  traverse_bsp_frustum<W, K>(scene.top, fr, hit, [&](uint32_t first, uint32_t count, const Box3&) -> uint32_t {
    for (uint32_t j = 0; j < count; ++j) {
      const uint32_t index = refs[first + j];
      if (mailbox.test_and_set(index)) continue;
      const InstanceRecord& inst = scene.instances[index];
      FrustumRays<W, K> sub = fr;
      int packets = 0, last = 0;
      for (int k = 0; k < K; ++k) {
        const vmask<W> live = fr.active[k] & (hit[k].limit >= fr.packet[k].tnear);
        sub.active[k] = any(live) ? frustum_detail::lanes_in_cell(inst.world_bounds, fr.packet[k], fr.org, fr.sign,
                                                                 hit[k].limit, live)
                                  : live;
        if (any(sub.active[k])) ++packets, last = k;
      }
      // Segments only shrink, so lanes that miss the box now never need this instance.
      if (packets == 0) continue;
      if (packets == 1) {
        trace_instance_packet<W, Robust, Occlusion, true>(inst, index, movemask(sub.active[last]), fr.packet[last],
                                                          fr.org, fr.sign, hit[last]);
        continue;
      }
      if (inst.identity) {
        frustum_bounds(sub);  // the range of the lanes kept (they share fr's octant)
        traverse_mesh_frustum<W, K, Robust, Occlusion>(*inst.mesh, sub, hit, index);
        continue;
      }
      PacketRay<W> obj[K];
      FrustumRays<W, K> ofr;
      ofr.packet = obj;
      for (int k = 0; k < K; ++k) {
        ofr.active[k] = sub.active[k];
        transform_packet(inst, fr.packet[k], obj[k]);
      }
      trav_detail::transform_point(inst.object_from_world, fr.org, ofr.org);
      if (frustum_bounds(ofr)) {
        traverse_mesh_frustum<W, K, Robust, Occlusion>(*inst.mesh, ofr, hit, index);
        continue;
      }
      for (int k = 0; k < K; ++k) {
        const uint32_t bits = movemask(sub.active[k]);
        if (bits)
          trace_instance_packet<W, Robust, Occlusion, true>(inst, index, bits, fr.packet[k], fr.org, fr.sign, hit[k]);
      }
    }
    return uint32_t(K);  // the top level's leaves are instance lists: never "sparse"
  }, no_handoff);
}

// The widest frustum traced as one: the half-angle of the directions' bounding cone
// (about its mean direction). The interval [tmin, tmax] of a frustum is shared by its
// lanes, so its traversal covers the whole volume the frustum sweeps up to its
// farthest lane; for a wide frustum that is far more than its rays' own paths (a
// 128x96 image's 8x8 tiles, 3 degrees, over the 64 bunnies of ray_bench ran 20 to 100
// times slower than packet by packet). Narrow frusta (an 8x8 tile of a 1024-pixel
// wide image at 40 degrees is 0.3 degrees) keep their shared traversal.
inline constexpr float kFrustumMaxHalfAngleCos = 0.99966f;  // cos(1.5 degrees)

// True when every active lane's direction lies within kFrustumMaxHalfAngleCos of the
// mean of the unit directions.
template <int W, int K>
inline bool frustum_is_narrow(const FrustumRays<W, K>& fr) {
  using V = vfloat<W>;
  Vec3P<W> unit[K];
  float mean[3] = {0.0f, 0.0f, 0.0f};
  for (int k = 0; k < K; ++k) {
    if (none(fr.active[k])) continue;
    const PacketRay<W>& r = fr.packet[k];
    const V inv = V(1.0f) / sqrt(r.dir[0] * r.dir[0] + r.dir[1] * r.dir[1] + r.dir[2] * r.dir[2]);
    for (int a = 0; a < 3; ++a) {
      unit[k][a] = r.dir[a] * inv;
      mean[a] += reduce_add(select(fr.active[k], unit[k][a], V(0.0f)));
    }
  }
  const float len = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
  if (!(len > 0.0f)) return false;
  const V mx(mean[0] / len), my(mean[1] / len), mz(mean[2] / len);
  for (int k = 0; k < K; ++k) {
    if (none(fr.active[k])) continue;
    const V c = unit[k][0] * mx + unit[k][1] * my + unit[k][2] * mz;
    if (!all(fr.active[k], c >= V(kFrustumMaxHalfAngleCos))) return false;
  }
  return true;
}

// Traces K loaded packets (ok: their valid lanes): as one frustum when all valid
// lanes share one origin and one octant and the frustum is narrow, else packet by
// packet.
template <int W, int K, bool Robust, bool Occlusion>
inline void trace_frustum_valid(const SceneAccel& scene, const PacketRay<W>* rays, const vmask<W>* ok,
                                PacketHitState<W>* hit) {
  FrustumRays<W, K> fr;
  fr.packet = rays;
  int first_k = -1;
  for (int k = 0; k < K; ++k) {
    fr.active[k] = ok[k];
    if (first_k < 0 && any(ok[k])) first_k = k;
  }
  bool coherent = first_k >= 0;
  if (coherent) {
    const int lane = bsf(ok[first_k]);
    for (int a = 0; a < 3; ++a) fr.org[a] = rays[first_k].org[a][lane];
    for (int k = 0; k < K && coherent; ++k)
      coherent = all(ok[k], (rays[k].org[0] == vfloat<W>(fr.org[0])) & (rays[k].org[1] == vfloat<W>(fr.org[1])) &
                                (rays[k].org[2] == vfloat<W>(fr.org[2])));
    coherent = coherent && frustum_bounds(fr) && frustum_is_narrow(fr);
  }
  if (coherent) {
    traverse_scene_frustum<W, K, Robust, Occlusion>(scene, fr, hit);
    return;
  }
  for (int k = 0; k < K; ++k) trace_packet_valid<W, Robust, Occlusion>(scene, ok[k], rays[k], hit[k]);
}

CORAY_ISA_END
