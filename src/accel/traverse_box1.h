// Single-ray traversal of a mesh's box nodes (bsp_box_node.h): per node the slab test
// of its (up to four) child boxes at once, the nearest child next, the others pushed;
// a child that is a small binary subtree is walked by traverse_bsp1's steps, its far
// children pushed on the same stack (kBinaryBit entries).
//
// The rules of traverse_bsp1 (traverse_ray1.h) hold here too:
//   * slab distances are (plane - org) * rdir with rdir = 1/dir exactly; the entry
//     is widened down and the exit up by a relative 2^-20, so rounding only adds
//     boxes, never drops one the segment touches;
//   * a NaN distance (the origin in a box face with that direction component zero,
//     0 * inf) is ignored, which keeps the ray inside that slab;
//   * the boxes lie in disjoint kd cells, so a ray meets them in the kd-tree's front
//     to back order: children are pushed farthest first, entries popped front to back,
//     and the first entry that starts behind the closest hit ends traversal.
// Measured on the bunny's incoherent rays: 0.79-0.93x the binary walk's time in paired
// runs under load (docs/benchmarks.md, "Box nodes for single rays").
#pragma once
#include <cstdint>

#include "accel/ray1.h"

CORAY_ISA_BEGIN

namespace box_detail {
typedef float v4f __attribute__((vector_size(16)));
typedef int32_t v4i __attribute__((vector_size(16)));

CORAY_SIMD_INLINE v4f load4(const float* p) {
  v4f v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
CORAY_SIMD_INLINE v4f splat(float x) { return v4f{x, x, x, x}; }
// max / min that keep `acc` where x is NaN.
CORAY_SIMD_INLINE v4f max_keep(v4f x, v4f acc) { return x > acc ? x : acc; }
CORAY_SIMD_INLINE v4f min_keep(v4f x, v4f acc) { return x < acc ? x : acc; }
CORAY_SIMD_INLINE uint32_t lane_bits(v4i m) {
#if defined(__SSE__)
  return uint32_t(__builtin_ia32_movmskps(reinterpret_cast<v4f>(m)));
#else
  return uint32_t(m[0] & 1) | uint32_t(m[1] & 1) << 1 | uint32_t(m[2] & 1) << 2 | uint32_t(m[3] & 1) << 3;
#endif
}
}  // namespace box_detail

// One step through box node `b` on the segment [tmin, tmax]: false when the segment
// meets none of its children; else `node`, tmin and tmax become the nearest child's
// and the others are pushed at `top` (advancing it), farthest first.
CORAY_SIMD_INLINE bool box_step(const BspBoxNode& b, const Ray1& ray, uint32_t& node, float& tmin, float& tmax,
                                TraversalEntry1*& top) {
  using namespace trav_detail;
  using namespace box_detail;
  const float* near_x = ray.sign[0] ? b.hi[0] : b.lo[0];
  const float* far_x = ray.sign[0] ? b.lo[0] : b.hi[0];
  const float* near_y = ray.sign[1] ? b.hi[1] : b.lo[1];
  const float* far_y = ray.sign[1] ? b.lo[1] : b.hi[1];
  const float* near_z = ray.sign[2] ? b.hi[2] : b.lo[2];
  const float* far_z = ray.sign[2] ? b.lo[2] : b.hi[2];
  const v4f ox = splat(ray.org[0]), oy = splat(ray.org[1]), oz = splat(ray.org[2]);
  const v4f rx = splat(ray.rdir[0]), ry = splat(ray.rdir[1]), rz = splat(ray.rdir[2]);
  const v4f nx = (load4(near_x) - ox) * rx, fx = (load4(far_x) - ox) * rx;
  const v4f ny = (load4(near_y) - oy) * ry, fy = (load4(far_y) - oy) * ry;
  const v4f nz = (load4(near_z) - oz) * rz, fz = (load4(far_z) - oz) * rz;
  v4f tn = max_keep(nx, max_keep(ny, max_keep(nz, splat(-kInf))));
  v4f tf = min_keep(fx, min_keep(fy, min_keep(fz, splat(kInf))));
  tn = max_keep(tn * kWidenLo, splat(tmin));  // an entry > 0 moves down, one < 0 is below tmin
  tf = min_keep(tf * kWidenHi, splat(tmax));  // an exit > 0 moves up, one < 0 misses anyway
  const uint32_t m = lane_bits(tn <= tf);
  if (m == 0) return false;
  uint32_t c = uint32_t(__builtin_ctz(m));
  if (m & (m - 1)) {
    // Several children: sort them by entry distance, farthest first (a network of
    // compare-exchanges, no branches on the distances).
    alignas(16) float near[4], far[4];
    __builtin_memcpy(near, &tn, sizeof near);
    __builtin_memcpy(far, &tf, sizeof far);
    uint32_t order[4], k = 0;
    for (uint32_t bits = m; bits; bits &= bits - 1) order[k++] = uint32_t(__builtin_ctz(bits));
    auto order_pair = [&](uint32_t i, uint32_t j) {  // order[i] not nearer than order[j]
      const uint32_t a = order[i], z = order[j];
      const bool swap = near[a] < near[z];
      order[i] = swap ? z : a;
      order[j] = swap ? a : z;
    };
    if (k == 2) {
      order_pair(0, 1);
    } else if (k == 3) {
      order_pair(0, 1), order_pair(1, 2), order_pair(0, 1);
    } else {
      order_pair(0, 1), order_pair(2, 3), order_pair(0, 2), order_pair(1, 3), order_pair(1, 2);
    }
    for (uint32_t j = 0; j + 1 < k; ++j) *top++ = TraversalEntry1{b.child[order[j]], near[order[j]], far[order[j]]};
    c = order[k - 1];
  }
  node = b.child[c];
  tmin = tn[c];
  tmax = tf[c];
  return true;
}

// As traverse_bsp1 (traverse_ray1.h) over tree.box_nodes: leaf(first_ref, count) for
// every non-empty leaf the segment [ray.tnear, limit] touches, front to back; leaf
// returns true to stop. Returns true when a leaf asked to stop.
template <class LeafFn>
inline bool traverse_box1(const BspTree& tree, const Ray1& ray, const float& limit, LeafFn&& leaf) {
  if (tree.box_nodes.empty()) return false;  // no nodes: an empty tree
  float tmin, tmax;
  if (!clip_to_root(tree, ray, limit, tmin, tmax)) return false;
  const BspBoxNode* boxes = tree.box_nodes.data();
  const BspNode* nodes = tree.nodes.data();
  // At most three entries a level, at most kMaxDepth levels.
  TraversalEntry1 stack[3 * BspTree::kMaxDepth];
  TraversalEntry1* top = stack;
  uint32_t node = 0;
  for (;;) {
    bool to_leaf = true;
    while (!(node & BspBoxNode::kLeafBit)) {
      if (node & BspBoxNode::kBinaryBit) {  // a small subtree: the binary walk
        uint32_t b = node & ~BspBoxNode::kBinaryBit;
        BspNode n = nodes[b];
        while (!n.is_leaf()) {
          b = kd_step(n, ray, tmin, tmax, top, BspBoxNode::kBinaryBit);
          n = nodes[b];
        }
        to_leaf = n.leaf_count() != 0;
        node = b | BspBoxNode::kLeafBit;
        break;
      }
      if (!box_step(boxes[node], ray, node, tmin, tmax, top)) {
        to_leaf = false;
        break;
      }
    }
    if (to_leaf) {
      const BspNode n = nodes[node & ~BspBoxNode::kLeafBit];
      if (leaf(n.leaf_offset(), n.leaf_count())) return true;
    }
    if (!pop_entry(stack, top, limit, node, tmin, tmax)) return false;
  }
}

CORAY_ISA_END
