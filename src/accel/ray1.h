// One ray as the single-ray kernels take it (traverse_ray1.h, traverse_box1.h,
// traverse_interleaved.h): validity, set-up (reciprocal direction and signs), the
// clip to a tree's root box and the traversal stack entry. The robustness rules these
// follow are stated in traverse_ray1.h.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

#include "accel/intersect_triangle_group.h"
#include "accel/scene_accel.h"
#include "coray/coray.h"

CORAY_ISA_BEGIN

namespace trav_detail {
inline constexpr float kInf = std::numeric_limits<float>::infinity();
inline constexpr float kWidenLo = 1.0f - 1.0f / 1048576.0f;  // 1 - 2^-20
inline constexpr float kWidenHi = 1.0f + 1.0f / 1048576.0f;  // 1 + 2^-20
inline constexpr uint32_t kNoInstance = 0xFFFFFFFFu;

CORAY_SIMD_INLINE bool finite(float x) { return std::fabs(x) < kInf; }

// coray.h: invalid rays miss.
CORAY_SIMD_INLINE bool ray_is_valid(const float org[3], const float dir[3], float tnear, float tfar) {
  if (!(finite(org[0]) && finite(org[1]) && finite(org[2]))) return false;
  if (!(finite(dir[0]) && finite(dir[1]) && finite(dir[2]))) return false;
  if (dir[0] == 0.0f && dir[1] == 0.0f && dir[2] == 0.0f) return false;
  if (!(tnear >= 0.0f && tnear <= tfar)) return false;  // also rejects NaN
  return true;
}

CORAY_SIMD_INLINE void write_miss(CorayHit& h) {
  h.t = kInf;
  h.u = h.v = 0.0f;
  h.Ng_x = h.Ng_y = h.Ng_z = 0.0f;
  h.geometry_id = h.primitive_id = h.instance_id = CORAY_INVALID_ID;
}

CORAY_SIMD_INLINE void transform_point(const float m[12], const float p[3], float out[3]) {
  out[0] = m[0] * p[0] + m[1] * p[1] + m[2] * p[2] + m[3];
  out[1] = m[4] * p[0] + m[5] * p[1] + m[6] * p[2] + m[7];
  out[2] = m[8] * p[0] + m[9] * p[1] + m[10] * p[2] + m[11];
}
CORAY_SIMD_INLINE void transform_vector(const float m[12], const float d[3], float out[3]) {
  out[0] = m[0] * d[0] + m[1] * d[1] + m[2] * d[2];
  out[1] = m[4] * d[0] + m[5] * d[1] + m[6] * d[2];
  out[2] = m[8] * d[0] + m[9] * d[1] + m[10] * d[2];
}

// World-space Ng of compact triangle `prim` of instance `inst`: the object-space
// cross(p1 - p0, p2 - p0) mapped by the cofactor matrix.
CORAY_SIMD_INLINE void world_normal(const InstanceRecord& inst, uint32_t prim, float out[3]) {
  const TriangleVertices& tv = inst.mesh->vertices[prim];
  const float e1[3] = {tv.v1[0] - tv.v0[0], tv.v1[1] - tv.v0[1], tv.v1[2] - tv.v0[2]};
  const float e2[3] = {tv.v2[0] - tv.v0[0], tv.v2[1] - tv.v0[1], tv.v2[2] - tv.v0[2]};
  const float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                      e1[0] * e2[1] - e1[1] * e2[0]};
  if (inst.identity) {
    out[0] = n[0];
    out[1] = n[1];
    out[2] = n[2];
    return;
  }
  const float* c = inst.normal_to_world;
  out[0] = c[0] * n[0] + c[1] * n[1] + c[2] * n[2];
  out[1] = c[3] * n[0] + c[4] * n[1] + c[5] * n[2];
  out[2] = c[6] * n[0] + c[7] * n[1] + c[8] * n[2];
}

// Widened lower and upper bounds of a computed t (NaN stays NaN in both).
CORAY_SIMD_INLINE void widen(float d, float& lo, float& hi) {
  const float a = d * kWidenLo, b = d * kWidenHi;
  lo = a < b ? a : b;
  hi = a < b ? b : a;
}

// Tiny mailbox of instances already traversed by this ray: an instance referenced
// by several top-level leaves is traversed once (its first traversal already covered
// the whole ray segment).
struct InstanceMailbox1 {
  uint32_t slot[8] = {kNoInstance, kNoInstance, kNoInstance, kNoInstance,
                      kNoInstance, kNoInstance, kNoInstance, kNoInstance};
  uint32_t next = 0;
  CORAY_SIMD_INLINE bool test_and_set(uint32_t id) {
    for (uint32_t s : slot)
      if (s == id) return true;
    slot[next++ & 7u] = id;
    return false;
  }
};
}  // namespace trav_detail

// One ray prepared for traversal (world or object space).
struct Ray1 {
  float org[3];
  float dir[3];
  float rdir[3];
  uint32_t sign[3];  // 1 where dir's sign bit is set (-0 included)
  float tnear;
};

CORAY_SIMD_INLINE void make_ray1(Ray1& r, const float org[3], const float dir[3], float tnear) {
  for (int a = 0; a < 3; ++a) {
    r.org[a] = org[a];
    r.dir[a] = dir[a];
    r.rdir[a] = 1.0f / dir[a];  // +-inf for +-0: see traverse_ray1.h
    r.sign[a] = std::signbit(dir[a]) ? 1u : 0u;
  }
  r.tnear = tnear;
}

// The segment [ray.tnear, limit] clipped to the root box of `tree`, widened (NaN from
// a ray in a face plane is ignored). False when the ray misses the box.
CORAY_SIMD_INLINE bool clip_to_root(const BspTree& tree, const Ray1& ray, float limit, float& tmin, float& tmax) {
  using namespace trav_detail;
  tmin = ray.tnear;
  tmax = limit;
  for (int a = 0; a < 3; ++a) {
    const float near_plane = ray.sign[a] ? tree.bounds.hi[a] : tree.bounds.lo[a];
    const float far_plane = ray.sign[a] ? tree.bounds.lo[a] : tree.bounds.hi[a];
    float lo, hi, dummy;
    widen((near_plane - ray.org[a]) * ray.rdir[a], lo, dummy);
    widen((far_plane - ray.org[a]) * ray.rdir[a], dummy, hi);
    if (lo > tmin) tmin = lo;  // NaN (ray in the face plane) is ignored
    if (hi < tmax) tmax = hi;
  }
  return tmin <= tmax;
}

// A traversal stack entry: a far child still to visit and its segment.
struct TraversalEntry1 {
  uint32_t node;
  float tmin, tmax;
};

// Pops the next stack entry that can still hold a hit closer than `limit` into node
// and [tmin, tmax] (its far end clipped to the limit). False when the walk is done:
// the stack is empty, or (entries are front to back) the top one starts behind it.
CORAY_SIMD_INLINE bool pop_entry(const TraversalEntry1* stack, TraversalEntry1*& top, float limit, uint32_t& node,
                                 float& tmin, float& tmax) {
  if (top == stack) return false;
  --top;
  if (top->tmin > limit) return false;
  node = top->node;
  tmin = top->tmin;
  tmax = top->tmax < limit ? top->tmax : limit;
  return true;
}

// One step through kd inner node `n` on the segment [tmin, tmax] (traverse_bsp1's,
// and traverse_box1's below a box node): returns the child to visit next and narrows
// the segment to it; where the ray visits both children, pushes the far one (its
// index | tag) with its segment at *top.
CORAY_SIMD_INLINE uint32_t kd_step(const BspNode& n, const Ray1& ray, float& tmin, float& tmax, TraversalEntry1*& top,
                                   uint32_t tag) {
  using namespace trav_detail;
  // Branches, not traverse_interleaved.h's branch-free step: coherent rays'
  // branches are predicted, and a predicted branch starts the next node's load
  // before this node's compare is done (the branch-free step puts the compare on
  // the load chain: single primary rays measured 0.6x with it).
  const uint32_t axis = n.axis();
  const float d = (n.split() - ray.org[axis]) * ray.rdir[axis];
  const uint32_t first = n.left_child() + ray.sign[axis];
  const uint32_t second = first ^ 1u;
  // The widening moves to the segment's ends, off the node-to-node dependency
  // chain: tmin >= 0, so a negative d is always "far only", and for d >= 0
  // d < tmin (1 - 2^-20) is the test d (1 + 2^-20) < tmin within an ulp (the
  // margin, not its last bit, is what covers the rounding of d).
  if (d < tmin * kWidenLo) return second;  // the plane lies before the segment: far only
  if (d > tmax * kWidenHi) return first;   // the plane lies behind the segment: near only
  float dlo, dhi;
  widen(d, dlo, dhi);
  top->node = second | tag;
  top->tmin = dlo > tmin ? dlo : tmin;  // NaN -> unchanged
  top->tmax = tmax;
  ++top;
  tmax = dhi < tmax ? dhi : tmax;
  return first;
}

CORAY_ISA_END
