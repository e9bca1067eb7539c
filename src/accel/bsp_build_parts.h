// The pieces the kd-tree builders share (internal to accel/): the reference of a
// primitive in a cell, a subtree in the final node layout, the SAH cost of a plane,
// the rules that end a subtree, and the two ways of building one (exact sweep and
// binned). bsp_builder_sah.h is the public side; bsp_builder_sah.cpp gathers the root
// and chooses the builder by BuildQuality.
#pragma once
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include <tbb/parallel_invoke.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "accel/bsp_builder_sah.h"
#include "accel/bsp_tree.h"
#include "math/box3.h"

namespace coray::bsp_build {

// A primitive within a cell: conservative bounds of its part inside the cell.
struct Ref {
  Box3 box;
  uint32_t prim;
};

// The bounds of a triangle; false when a coordinate is not finite (x * 0 is 0 for a
// finite x and NaN for an infinite or NaN one: one test for all nine).
inline bool finite_triangle_bounds(const TriangleVertices& t, Box3& b) {
  const float* v[3] = {t.v0, t.v1, t.v2};
  float zero = 0.0f;
  for (int a = 0; a < 3; ++a) {
    const float x = v[0][a], y = v[1][a], z = v[2][a];
    zero += x * 0.0f + y * 0.0f + z * 0.0f;
    const float lo = x < y ? x : y, hi = x > y ? x : y;
    b.lo[a] = z < lo ? z : lo;
    b.hi[a] = z > hi ? z : hi;
  }
  return zero == 0.0f;
}

// A (sub)tree in the final layout: nodes[0] its root, nodes[1] padding, pairs from 2.
struct Output {
  AlignedVector<BspNode> nodes;
  std::vector<uint32_t> refs;
  uint64_t leaf_count = 0, empty_leaf_count = 0, event_work = 0;
  uint64_t budget_limited_leaves = 0;  // see BspBuildStats
  uint32_t depth = 0;

  Output() { nodes.resize(2, BspNode::make_leaf(0, 0)); }
};

// What a whole build shares: the input and the limits.
struct Context {
  const TriangleVertices* tris;  // null when building over boxes
  BspBuildSettings settings;
  uint32_t max_depth;
  bool clip;  // clip straddling triangles to the child cells (perfect splits)
  // Clip them to the whole cell too (kHigh), not only to the split plane (child_boxes).
  bool clip_to_cell = false;
  // More than one thread may run the build: large nodes build their children as
  // separate tasks (build_pair). With one, the same tree is built in place, without
  // the subtrees' copies.
  bool threads = true;
};

// Where a node stands: its depth; how many splits in a row led to it without lowering
// the reference count (kMaxStalls); the factor by which its subtree may still multiply
// its references (kDuplicationBudget).
struct NodeState {
  uint32_t depth = 0;
  uint32_t stalls = 0;
  double budget = 0;
};

// Subtrees above this many references build their children in parallel.
constexpr std::size_t kParallelRefs = 4096;

// Termination guard (after Havran's limit on "bad refinements"): a node reached by
// this many splits in a row that did not lower its reference count becomes a leaf.
// With closed cells every cell around a vertex holds all triangles incident to it,
// a configuration that looks the same at every scale, so the SAH alone would keep
// cutting empty space around it down to the depth limit.
#ifndef CORAY_BSP_MAX_STALLS
#define CORAY_BSP_MAX_STALLS 6
#endif
constexpr uint32_t kMaxStalls = CORAY_BSP_MAX_STALLS;

// Duplication budget: a split that sends nl + nr = r * n references to its children
// divides its children's budget by r, and only splits with r <= budget are
// considered, so a tree holds at most kDuplicationBudget * N references. Ordinary
// meshes stay well below it; without it, heavily overlapping triangles in a flat or
// thin cell (where the children's areas add up to the parent's, so the SAH rewards
// every split that lowers both counts) or around a vertex shared by thousands of
// triangles multiply their references at every level. 3 was measured best on the
// bunny (docs/benchmarks.md).
#ifndef CORAY_BSP_DUPLICATION_BUDGET
#define CORAY_BSP_DUPLICATION_BUDGET 3.0
#endif
constexpr double kDuplicationBudget = CORAY_BSP_DUPLICATION_BUDGET;

// The fallback split: a node of more than this many references that the SAH would
// make a leaf is still split when a plane sends fewer references than the node holds
// to each child, so a leaf larger than this holds primitives that no plane inside its
// cell separates (or the depth or stall limit stopped it). Leaves that large cost
// more than an extra level whatever the SAH's estimate says.
constexpr std::size_t kFallbackLeafRefs = 64;

// The neighbouring floats of a finite x (bit arithmetic; nextafter is slow).
inline float float_above(float x) {
  if (x == 0.0f) return std::numeric_limits<float>::denorm_min();
  uint32_t b;
  std::memcpy(&b, &x, 4);
  b = x > 0 ? b + 1 : b - 1;
  std::memcpy(&x, &b, 4);
  return x;
}
inline float float_below(float x) { return -float_above(-x); }

struct SplitChoice {
  bool found = false;
  uint32_t axis = 0;
  float pos = 0;
  double cost = std::numeric_limits<double>::infinity();
  uint64_t left = 0, right = 0;
};

// The cheapest plane, and the cheapest of those that send fewer than the node's n
// references to each child (for the fallback split); whether a separating plane was
// passed over for the duplication budget.
struct SplitCandidates {
  SplitChoice best, separating;
  bool separating_over_budget = false;
};

#if defined(__SSE2__)
// The SAH cost of four candidate planes of one axis in float SSE, by SplitSearch's
// rules: cost = kt + 2 ki / A ((cap + (p - lo) perim) nl + (cap + (hi - p) perim) nr),
// times the empty bonus where a side is empty; planes outside (lo, hi), equal to the
// plane before them or over the budget get an infinite cost (and an infinite
// separating cost, which only planes sending fewer than the node's n references to
// each side have).
struct PlaneCosts4 {
  __m128 lo, hi, cap, perim;  // the axis: the cell's extent, the cross-section's area and half-perimeter
  __m128 kt, k_area, bonus;   // traversal cost, 2 ki / A, empty bonus
  __m128i max_total, n;       // the budget's limit on nl + nr and the node's n, biased by the sign bit

  PlaneCosts4(float lo_, float hi_, double cap_, double perim_, float kt_, double k_area_, float bonus_,
              uint64_t max_child, uint64_t n_)
      : lo(_mm_set1_ps(lo_)), hi(_mm_set1_ps(hi_)), cap(_mm_set1_ps(float(cap_))), perim(_mm_set1_ps(float(perim_))),
        kt(_mm_set1_ps(kt_)), k_area(_mm_set1_ps(float(k_area_))), bonus(_mm_set1_ps(bonus_)),
        max_total(biased(max_child < 0xffffffffull ? uint32_t(max_child) : 0xffffffffu)), n(biased(uint32_t(n_))) {}

  // Planes p (before: the plane before each), nl = l, nr = r; over_budget gets a bit for
  // each separating plane the budget left out.
  void operator()(__m128 p, __m128 before, __m128i l, __m128i r, __m128& cost, __m128& separating_cost,
                  int& over_budget) const {
    const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
    const __m128i sign = _mm_set1_epi32(int32_t(0x80000000u)), zero = _mm_setzero_si128();
    const __m128 inside = _mm_and_ps(_mm_and_ps(_mm_cmpgt_ps(p, lo), _mm_cmplt_ps(p, hi)), _mm_cmpneq_ps(p, before));
    const __m128 over = _mm_castsi128_ps(_mm_cmpgt_epi32(_mm_xor_si128(_mm_add_epi32(l, r), sign), max_total));
    const __m128 separating = _mm_castsi128_ps(
        _mm_and_si128(_mm_cmplt_epi32(_mm_xor_si128(l, sign), n), _mm_cmplt_epi32(_mm_xor_si128(r, sign), n)));
    const __m128 empty = _mm_castsi128_ps(_mm_or_si128(_mm_cmpeq_epi32(l, zero), _mm_cmpeq_epi32(r, zero)));
    const __m128 area_left = _mm_add_ps(cap, _mm_mul_ps(_mm_sub_ps(p, lo), perim));
    const __m128 area_right = _mm_add_ps(cap, _mm_mul_ps(_mm_sub_ps(hi, p), perim));
    // Counts below 2^30 convert exactly enough through the signed conversion.
    __m128 c = _mm_add_ps(kt, _mm_mul_ps(k_area, _mm_add_ps(_mm_mul_ps(area_left, _mm_cvtepi32_ps(l)),
                                                             _mm_mul_ps(area_right, _mm_cvtepi32_ps(r)))));
    c = _mm_or_ps(_mm_and_ps(empty, _mm_mul_ps(c, bonus)), _mm_andnot_ps(empty, c));
    const __m128 valid = _mm_andnot_ps(over, inside), valid_separating = _mm_and_ps(valid, separating);
    cost = _mm_or_ps(_mm_and_ps(valid, c), _mm_andnot_ps(valid, inf));
    separating_cost = _mm_or_ps(_mm_and_ps(valid_separating, c), _mm_andnot_ps(valid_separating, inf));
    over_budget |= _mm_movemask_ps(_mm_and_ps(_mm_and_ps(inside, over), separating));
  }

 private:
  static __m128i biased(uint32_t x) { return _mm_set1_epi32(int32_t(x ^ 0x80000000u)); }
};
#endif

// The SAH cost of the candidate planes of one cell, keeping the cheapest: each
// plane with nl references on its left and nr on its right costs
//   K_t + K_i (A_l nl + A_r nr) / A,   times the empty bonus when a side is empty.
// Only planes strictly inside the cell whose children hold at most max_child_refs
// references count.
class SplitSearch {
 public:
  SplitSearch(const BspBuildSettings& s, const Box3& cell, uint64_t n, uint64_t max_child_refs);
  bool usable() const { return usable_; }  // false for a cell of zero or infinite area
  void begin_axis(uint32_t axis);           // the axis of the next consider() calls
  void consider(float p, uint64_t nl, uint64_t nr) {
    if (!(p > lo_ && p < hi_)) return;
    if (nl + nr > max_child_refs_) {
      if (nl < n_ && nr < n_) found_.separating_over_budget = true;
      return;
    }
    const double area_left = 2.0 * (cap_ + (double(p) - lo_) * perim_);
    const double area_right = 2.0 * (cap_ + (double(hi_) - p) * perim_);
    double cost = kt_ + ki_ * (area_left * double(nl) + area_right * double(nr)) * inv_area_;
    if (nl == 0 || nr == 0) cost *= bonus_;
    if (cost < found_.best.cost) found_.best = SplitChoice{true, axis_, p, cost, nl, nr};
    if (nl < n_ && nr < n_ && cost < found_.separating.cost) found_.separating = SplitChoice{true, axis_, p, cost, nl, nr};
  }
  // The same for the planes of one axis at once: pos[0..count) ascending with
  // pos[-1] readable (the plane before the first, or lo: equal neighbours count once),
  // nl and nr their counts; count a multiple of 4, the padding planes at or above the
  // cell's hi. In float (four planes per step): the binned builder's many small nodes
  // spend most of their search here.
  void consider_planes(const float* pos, const uint32_t* nl, const uint32_t* nr, int count);
  const SplitCandidates& found() const { return found_; }

 private:
  const Box3 cell_;
  double kt_, ki_, bonus_, inv_area_;
  uint64_t n_, max_child_refs_;
  bool usable_;
  uint32_t axis_ = 0;
  float lo_ = 0, hi_ = 0;
  double cap_ = 0, perim_ = 0;
  SplitCandidates found_;
};

// The search's limit for a node of n references in state s.
uint64_t max_child_refs(const NodeState& s, std::size_t n);

// Whether a node of n references in state s looks for a split at all: below the
// depth limit, and either below the stall limit or large enough for the fallback.
bool may_split(const Context& c, const NodeState& s, std::size_t n);

// The split of a node of n references (found = false: a leaf): the cheapest plane
// when it costs less than the leaf and the stall limit is not reached, else the
// cheapest separating one when the node holds more than kFallbackLeafRefs or the
// settings' max_leaf_size.
SplitChoice choose_split(const Context& c, const SplitCandidates& candidates, const NodeState& s, std::size_t n);

// The state of a child holding `child_refs` of its parent's n references, when the
// parent sends `total_refs` to its two children.
NodeState child_state(const NodeState& parent, std::size_t n, std::size_t child_refs, std::size_t total_refs);

// Conservative bounds of a reference straddling the plane x_k = p of `cell` within
// each child cell (cells[0] below, cells[1] above), clipped when c.clip; an invalid
// box for a child it misses.
void child_boxes(const Context& c, const Ref& r, const Box3& cell, const Box3 (&cells)[2], uint32_t k, float p,
                 Box3 (&out)[2]);

// Writes a leaf of `refs` at out.nodes[node_index]; over_budget: the duplication
// budget stopped a separating split of it (counted when it holds more than
// kFallbackLeafRefs).
void make_leaf(const std::vector<Ref>& refs, uint32_t depth, Output& out, uint32_t node_index,
               bool over_budget = false);

// Makes out.nodes[node_index] an inner node and appends its child pair; returns the
// pair's first index.
uint32_t add_inner(Output& out, uint32_t node_index, uint32_t axis, float pos);

// Builds the two children of the pair at out.nodes[pair]: build(side, output, index)
// builds child `side` (0 left, 1 right) at output.nodes[index]. In parallel (each
// child into its own Output, spliced in order, so the tree does not depend on the
// thread count) when `parallel`.
// Appends subtree `sub` (root at 0, pairs from 2) to out, its root at root_index.
void splice(const Output& sub, Output& out, uint32_t root_index);

template <class BuildChild>
void build_pair(Output& out, uint32_t pair, bool parallel, BuildChild&& build) {
  if (!parallel) {
    build(0, out, pair);
    build(1, out, pair + 1);
    return;
  }
  Output sub[2];
  tbb::parallel_invoke([&] { build(0, sub[0], 0u); }, [&] { build(1, sub[1], 0u); });
  splice(sub[0], out, pair);
  splice(sub[1], out, pair + 1);
}

// A subtree over refs in cell, by the exact event sweep (bsp_builder_exact.cpp) or by
// binned SAH (bsp_builder_binned.cpp).
void build_exact(const Context& c, std::vector<Ref>&& refs, const Box3& cell, const NodeState& state, Output& out,
                 uint32_t node_index);
void build_binned(const Context& c, std::vector<Ref>&& refs, const Box3& cell, const NodeState& state, Output& out,
                  uint32_t node_index);

}  // namespace coray::bsp_build
