// The pieces the kd-tree builders share (see bsp_build_parts.h).
#include "accel/bsp_build_parts.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "accel/bsp_split_bounds.h"
#include "math/box.h"

namespace coray::bsp_build {

SplitSearch::SplitSearch(const BspBuildSettings& s, const Box3& cell, uint64_t n, uint64_t max_child_refs)
    : cell_(cell), kt_(s.traversal_cost), ki_(s.intersection_cost), bonus_(s.empty_bonus), inv_area_(0), n_(n),
      max_child_refs_(max_child_refs) {
  const double area = box_surface_area(cell);
  usable_ = area > 0 && std::isfinite(area);
  if (usable_) inv_area_ = 1.0 / area;
}

void SplitSearch::begin_axis(uint32_t k) {
  axis_ = k;
  lo_ = cell_.lo[k];
  hi_ = cell_.hi[k];
  const uint32_t u = (k + 1) % 3, v = (k + 2) % 3;
  const double eu = double(cell_.hi[u]) - cell_.lo[u], ev = double(cell_.hi[v]) - cell_.lo[v];
  cap_ = eu * ev;
  perim_ = eu + ev;
}

void SplitSearch::consider_planes(const float* pos, const uint32_t* nl, const uint32_t* nr, int count) {
#if !defined(__SSE2__)
  for (int j = 0; j < count; ++j)
    if (pos[j] != pos[j - 1]) consider(pos[j], nl[j], nr[j]);
#else
  alignas(16) float costs[4], separating_costs[4];
  const PlaneCosts4 plane_costs(lo_, hi_, cap_, perim_, float(kt_), 2.0 * ki_ * inv_area_, float(bonus_),
                                max_child_refs_, n_);
  int over_budget = 0;
  for (int j = 0; j < count; j += 4) {
    __m128 valid_cost, separating_cost;
    plane_costs(_mm_loadu_ps(pos + j), _mm_loadu_ps(pos + j - 1),
                _mm_loadu_si128(reinterpret_cast<const __m128i*>(nl + j)),
                _mm_loadu_si128(reinterpret_cast<const __m128i*>(nr + j)), valid_cost, separating_cost, over_budget);
    // Most steps find nothing cheaper: test all four planes at once first.
    if (!_mm_movemask_ps(_mm_or_ps(_mm_cmplt_ps(valid_cost, _mm_set1_ps(float(found_.best.cost))),
                                   _mm_cmplt_ps(separating_cost, _mm_set1_ps(float(found_.separating.cost))))))
      continue;
    _mm_store_ps(costs, valid_cost);
    _mm_store_ps(separating_costs, separating_cost);
    for (int i = 0; i < 4; ++i) {
      if (costs[i] < found_.best.cost) found_.best = SplitChoice{true, axis_, pos[j + i], costs[i], nl[j + i], nr[j + i]};
      if (separating_costs[i] < found_.separating.cost)
        found_.separating = SplitChoice{true, axis_, pos[j + i], separating_costs[i], nl[j + i], nr[j + i]};
    }
  }
  if (over_budget) found_.separating_over_budget = true;
#endif
}

// Truncation is the floor here (a non-negative product), without a libm call.
uint64_t max_child_refs(const NodeState& s, std::size_t n) { return uint64_t(s.budget * double(n)); }

namespace {
bool too_large_for_a_leaf(const Context& c, std::size_t n) {
  return n > kFallbackLeafRefs || (c.settings.max_leaf_size != 0 && n > c.settings.max_leaf_size);
}
}  // namespace

bool may_split(const Context& c, const NodeState& s, std::size_t n) {
  return n > 0 && s.depth < c.max_depth && (s.stalls < kMaxStalls || too_large_for_a_leaf(c, n));
}

SplitChoice choose_split(const Context& c, const SplitCandidates& candidates, const NodeState& s, std::size_t n) {
  if (s.stalls < kMaxStalls && candidates.best.found &&
      candidates.best.cost < double(c.settings.intersection_cost) * double(n))
    return candidates.best;
  return too_large_for_a_leaf(c, n) ? candidates.separating : SplitChoice{};
}

NodeState child_state(const NodeState& parent, std::size_t n, std::size_t child_refs, std::size_t total_refs) {
  NodeState s;
  s.depth = parent.depth + 1;
  s.stalls = child_refs >= n ? parent.stalls + 1 : 0;
  s.budget = parent.budget * double(n) / double(total_refs);
  return s;
}

namespace {

// A convex polygon in double: a triangle clipped to boxes.
struct ClipPolygon {
  double v[16][3];
  int count = 0;
};

// The part of `in` where sign * (x_a - bound) >= 0 (Sutherland-Hodgman).
void clip_half_space(const ClipPolygon& in, int a, double bound, double sign, ClipPolygon& out) {
  out.count = 0;
  for (int i = 0; i < in.count; ++i) {
    const double* p = in.v[i];
    const double* q = in.v[i + 1 < in.count ? i + 1 : 0];  // no integer division per vertex
    const double dp = sign * (p[a] - bound), dq = sign * (q[a] - bound);
    if (dp >= 0) {
      double* o = out.v[out.count++];
      o[0] = p[0]; o[1] = p[1]; o[2] = p[2];
    }
    if ((dp >= 0) != (dq >= 0)) {
      const double w = dp / (dp - dq);
      double* o = out.v[out.count++];
      for (int c = 0; c < 3; ++c) o[c] = p[c] + w * (q[c] - p[c]);
      o[a] = bound;
    }
  }
}

// Clips `poly` in place to sign * (x_a - bound) >= 0; a plane that leaves every
// vertex inside (the usual case) costs one pass of comparisons.
void clip_in_place(ClipPolygon& poly, int a, double bound, double sign, ClipPolygon& spare) {
  bool all_inside = true;
  for (int i = 0; i < poly.count && all_inside; ++i) all_inside = sign * (poly.v[i][a] - bound) >= 0;
  if (all_inside) return;
  clip_half_space(poly, a, bound, sign, spare);
  poly = spare;
}

// The polygon's bounds widened by tol and rounded outward to float; invalid when empty.
Box3 rounded_bounds(const ClipPolygon& poly, double tol) {
  if (poly.count == 0) return empty_box();
  Box3 r;
  for (int a = 0; a < 3; ++a) {
    double lo = poly.v[0][a], hi = lo;
    for (int i = 1; i < poly.count; ++i) {
      lo = poly.v[i][a] < lo ? poly.v[i][a] : lo;
      hi = poly.v[i][a] > hi ? poly.v[i][a] : hi;
    }
    lo -= tol;
    hi += tol;
    float flo = float(lo), fhi = float(hi);
    if (double(flo) > lo) flo = float_below(flo);
    if (double(fhi) < hi) fhi = float_above(fhi);
    r.lo[a] = flo;
    r.hi[a] = fhi;
  }
  return r;
}

// The triangle as a polygon in double, and the tolerance of its clipping: clipping
// runs in double with planes moved outward by a tolerance far above the double
// rounding error, and the result is rounded outward to float, so float error never
// drops a primitive from a cell.
double triangle_polygon(const TriangleVertices& t, const Box3& cell, ClipPolygon& poly) {
  const float* v[3] = {t.v0, t.v1, t.v2};
  auto larger = [](double a, double b) { return a > b ? a : b; };  // finite input
  double mag = 0;
  for (int a = 0; a < 3; ++a) mag = larger(mag, larger(std::fabs(double(cell.lo[a])), std::fabs(double(cell.hi[a]))));
  poly.count = 3;
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) {
      poly.v[i][a] = v[i][a];
      mag = larger(mag, std::fabs(double(v[i][a])));
    }
  return larger(mag * 1e-12, 1e-300);
}

// The triangle's part within the cell (widened by tol).
void clip_to_cell(const Box3& cell, double tol, ClipPolygon& poly) {
  ClipPolygon spare;
  for (int a = 0; a < 3 && poly.count > 0; ++a) {
    clip_in_place(poly, a, double(cell.lo[a]) - tol, 1.0, spare);
    if (poly.count > 0) clip_in_place(poly, a, double(cell.hi[a]) + tol, -1.0, spare);
  }
}

// The intersection of two finite boxes (no NaN: plain comparisons, which inline,
// instead of std::fmin / std::fmax).
inline Box3 finite_box_intersection(const Box3& a, const Box3& b) {
  Box3 r;
  for (int i = 0; i < 3; ++i) {
    r.lo[i] = a.lo[i] > b.lo[i] ? a.lo[i] : b.lo[i];
    r.hi[i] = a.hi[i] < b.hi[i] ? a.hi[i] : b.hi[i];
  }
  return r;
}

#if !defined(__SSE2__)
// The scalar form of bsp_split_bounds.h's split_triangle_bounds (the same operations
// in the same order): out[0] below, out[1] above.
void split_triangle_bounds(const TriangleVertices& t, uint32_t k, float p, Box3 (&out)[2]) {
  // Plain comparisons (finite input), which compile to minss / maxss, not calls.
  auto grow = [](Box3& b, int axis, float lo, float hi) {
    b.lo[axis] = lo < b.lo[axis] ? lo : b.lo[axis];
    b.hi[axis] = hi > b.hi[axis] ? hi : b.hi[axis];
  };
  const float* v[3] = {t.v0, t.v1, t.v2};
  out[0] = empty_box();
  out[1] = empty_box();
  float mag = 0;
  for (int i = 0; i < 3; ++i) {
    const bool below = v[i][k] <= p, above = v[i][k] >= p;
    for (int a = 0; a < 3; ++a) {
      if (below) grow(out[0], a, v[i][a], v[i][a]);
      if (above) grow(out[1], a, v[i][a], v[i][a]);
      const float m = std::fabs(v[i][a]);
      mag = m > mag ? m : mag;
    }
  }
  const float tol = std::max(mag * 0x1p-18f, std::numeric_limits<float>::min());
  for (int i = 0; i < 3; ++i) {
    const float* a = v[i];
    const float* b = v[i == 2 ? 0 : i + 1];
    if (!((a[k] < p && b[k] > p) || (a[k] > p && b[k] < p))) continue;
    const float s = (p - a[k]) / (b[k] - a[k]);
    for (int axis = 0; axis < 3; ++axis) {
      float lo = p, hi = p;
      if (axis != int(k)) {
        const float x = a[axis] + s * (b[axis] - a[axis]);
        lo = x - tol;
        hi = x + tol;
      }
      grow(out[0], axis, lo, hi);
      grow(out[1], axis, lo, hi);
    }
  }
}

#endif

}  // namespace

void child_boxes(const Context& c, const Ref& r, const Box3& cell, const Box3 (&cells)[2], uint32_t k, float p,
                 Box3 (&out)[2]) {
  out[0] = finite_box_intersection(r.box, cells[0]);
  out[1] = finite_box_intersection(r.box, cells[1]);
  if (!c.clip) return;
  // Each side's part of the triangle within the parent cell (c.clip_to_cell: kHigh,
  // in double) or of the whole triangle (split_triangle_bounds, in float), bounded
  // and intersected with the reference's box in the child cell. The reference's box
  // already bounds the triangle within the parent cell, so either bounds the triangle
  // within the child cell; the whole triangle's part is looser only where the
  // triangle reaches beyond the parent cell on another axis. The binned builds skip
  // the cell (build_bench, bunny and spheres: 11-15% shorter medium builds in double,
  // primary rays about 1.5% slower; in float 10% fewer instructions again).
  if (!c.clip_to_cell) {
#if defined(__SSE2__)
    // The binned partition's own form (split_reference); an invalid side stays invalid.
    __m128 cell_lo[2], cell_hi[2], lo[2], hi[2];
    cell_vectors(cells, cell_lo, cell_hi);
    split_reference(c.tris[r.prim], r.box.lo, r.box.hi, cell_lo, cell_hi, k, p, lo, hi);
    for (int side = 0; side < 2; ++side) {
      alignas(16) float l[4], h[4];
      _mm_store_ps(l, lo[side]);
      _mm_store_ps(h, hi[side]);
      out[side] = Box3{{l[0], l[1], l[2]}, {h[0], h[1], h[2]}};
    }
#else
    Box3 parts[2];
    split_triangle_bounds(c.tris[r.prim], k, p, parts);
    for (int side = 0; side < 2; ++side)
      if (box_is_valid(out[side])) out[side] = finite_box_intersection(out[side], parts[side]);
#endif
    return;
  }
  ClipPolygon poly, half;
  const double tol = triangle_polygon(c.tris[r.prim], cell, poly);
  clip_to_cell(cell, tol, poly);
  for (int side = 0; side < 2; ++side) {
    if (!box_is_valid(out[side])) continue;
    clip_half_space(poly, int(k), side == 0 ? double(p) + tol : double(p) - tol, side == 0 ? -1.0 : 1.0, half);
    out[side] = finite_box_intersection(out[side], rounded_bounds(half, tol));
  }
}

void make_leaf(const std::vector<Ref>& refs, uint32_t depth, Output& out, uint32_t node_index, bool over_budget) {
  const std::size_t n = refs.size();
  if (over_budget && n > kFallbackLeafRefs) ++out.budget_limited_leaves;
  const std::size_t offset = out.refs.size();
  if (n > BspNode::kMaxIndex || offset + n > 0xffffffffull)
    throw std::length_error("coray: kd-tree exceeds the reference range");
  for (const Ref& r : refs) out.refs.push_back(r.prim);
  out.nodes[node_index] = BspNode::make_leaf(uint32_t(n), n ? uint32_t(offset) : 0u);
  ++out.leaf_count;
  if (n == 0) ++out.empty_leaf_count;
  out.depth = std::max(out.depth, depth);
}

uint32_t add_inner(Output& out, uint32_t node_index, uint32_t axis, float pos) {
  const std::size_t pair = out.nodes.size();
  if (pair + 1 > BspNode::kMaxIndex) throw std::length_error("coray: kd-tree exceeds the node index range");
  out.nodes.resize(pair + 2);
  out.nodes[node_index] = BspNode::make_inner(axis, pos, uint32_t(pair));
  return uint32_t(pair);
}

void splice(const Output& sub, Output& out, uint32_t root_index) {
  const std::size_t node_base = out.nodes.size();  // even: out holds root, pad, pairs
  const std::size_t ref_base = out.refs.size();
  if (node_base + sub.nodes.size() > BspNode::kMaxIndex + 1ull)
    throw std::length_error("coray: kd-tree exceeds the node index range");
  if (ref_base + sub.refs.size() > 0xffffffffull) throw std::length_error("coray: kd-tree exceeds the reference range");
  // An inner node's child index moves by node_base - 2 (bits 2..31 of its word), a
  // non-empty leaf's offset by ref_base; without branches, so that the loop below runs
  // at memory speed.
  const uint32_t child_shift = uint32_t(node_base - 2) << 2, ref_shift = uint32_t(ref_base);
  auto relocate = [&](BspNode node) {
    const bool leaf = node.is_leaf();
    node.word += leaf ? 0u : child_shift;
    node.payload += leaf && node.leaf_count() > 0 ? ref_shift : 0u;
    return node;
  };
  out.nodes[root_index] = relocate(sub.nodes[0]);
  // Grow geometrically: the two halves of a pair are spliced one after the other, and an
  // exact reserve would copy the whole vector again for the second.
  const std::size_t count = sub.nodes.size() - 2;
  if (out.nodes.capacity() < node_base + count) out.nodes.reserve(std::max(node_base + count, 2 * out.nodes.capacity()));
  out.nodes.resize(node_base + count);
  BspNode* to = out.nodes.data() + node_base;
  const BspNode* from = sub.nodes.data() + 2;
  for (std::size_t i = 0; i < count; ++i) to[i] = relocate(from[i]);
  out.refs.insert(out.refs.end(), sub.refs.begin(), sub.refs.end());
  out.leaf_count += sub.leaf_count;
  out.empty_leaf_count += sub.empty_leaf_count;
  out.event_work += sub.event_work;
  out.budget_limited_leaves += sub.budget_limited_leaves;
  out.depth = std::max(out.depth, sub.depth);
}

}  // namespace coray::bsp_build
