// SAH kd-tree builder, O(N log N) after Wald and Havran 2006 (see bsp_builder_sah.h).
//
// Each node owns its references (primitive id + bounds clipped to the node's cell)
// and three event lists, one per axis, sorted by (position, type, reference). The
// lists are sorted once at the root; a split keeps the events of the references
// that go to one side only (a filtered copy stays sorted), and only the straddling
// references get new events, which are sorted and merged in: O(N log N) overall.
//
// Closed cells. A reference goes left when its box touches x_k <= p and right when
// it touches x_k >= p, so a primitive touching the split plane, or lying in it, is
// in both children. The sweep therefore evaluates, at each event position p, the
// plane p itself (touching primitives on both sides) and the planes one float
// below and above p (which leave the primitives starting, resp. ending, at p on one
// side: this is how empty space next to geometry is cut off). Only planes strictly
// inside the cell are candidates, so every split makes progress.
#include "accel/bsp_builder_sah.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include <tbb/parallel_invoke.h>

#include "math/box.h"

namespace coray {
namespace {

enum EventType : uint32_t { kEnd = 0, kPlanar = 1, kStart = 2 };

struct Event {
  float pos;
  uint32_t code;  // reference index << 2 | EventType
  uint32_t ref() const { return code >> 2; }
  uint32_t type() const { return code & 3u; }
};

// A strict total order, so that the sorted lists (and the tree) do not depend on
// the sort algorithm or on threads.
inline bool event_less(const Event& a, const Event& b) {
  if (a.pos != b.pos) return a.pos < b.pos;
  if (a.type() != b.type()) return a.type() < b.type();
  return a.ref() < b.ref();
}

struct Ref {
  Box3 box;  // conservative bounds of the primitive within the current cell
  uint32_t prim;
};

struct NodeData {
  std::vector<Ref> refs;
  std::vector<Event> events[3];
};

// Subtrees above this many references build their children in parallel.
constexpr std::size_t kParallelRefs = 4096;
constexpr uint32_t kNone = 0xffffffffu;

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
// bunny (make bench, against 4 and 6: fastest primary and shadow packets, 0.52 s
// build instead of 0.92 s, 115 instead of 156 bytes per triangle).
#ifndef CORAY_BSP_DUPLICATION_BUDGET
#define CORAY_BSP_DUPLICATION_BUDGET 3.0
#endif
constexpr double kDuplicationBudget = CORAY_BSP_DUPLICATION_BUDGET;

// Per-task scratch space, reused by every node of a sequential subtree so that
// nodes do not allocate (vectors keep their capacity).
struct Scratch {
  std::vector<uint8_t> side;
  std::vector<uint32_t> map_left, map_right;
  std::vector<Box3> box_left, box_right;
  std::vector<uint32_t> straddling;
  std::vector<Event> kept, kept_right, fresh;
  std::vector<NodeData> pool;

  NodeData take() {
    if (pool.empty()) return NodeData{};
    NodeData d = std::move(pool.back());
    pool.pop_back();
    return d;
  }
  void give(NodeData&& d) {
    d.refs.clear();
    for (auto& e : d.events) e.clear();
    pool.push_back(std::move(d));
  }
};

// A (sub)tree in the final layout: nodes[0] its root, nodes[1] padding, pairs from 2.
struct Output {
  AlignedVector<BspNode> nodes;
  std::vector<uint32_t> refs;
  uint64_t leaf_count = 0, empty_leaf_count = 0, event_work = 0;
  uint32_t depth = 0;
};

struct SplitChoice {
  bool found = false;
  uint32_t axis = 0;
  float pos = 0;
  double cost = std::numeric_limits<double>::infinity();
  uint64_t left = 0, right = 0;
};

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

// Bounds of triangle t clipped to the closed box cell, conservative: clipping runs
// in double against the cell widened by a tolerance far above the double rounding
// error, and the result is rounded outward to float. Returns an invalid box when
// the triangle misses the (widened) cell.
Box3 clipped_triangle_bounds(const TriangleVertices& t, const Box3& cell) {
  double poly[2][16][3];
  int count = 3;
  const float* v[3] = {t.v0, t.v1, t.v2};
  double mag = 0;
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) {
      poly[0][i][a] = v[i][a];
      mag = std::fmax(mag, std::fabs(double(v[i][a])));
      mag = std::fmax(mag, std::fmax(std::fabs(double(cell.lo[a])), std::fabs(double(cell.hi[a]))));
    }
  const double tol = std::fmax(mag * 1e-12, 1e-300);
  int cur = 0;
  for (int a = 0; a < 3; ++a) {
    for (int s = 0; s < 2; ++s) {
      const double bound = s == 0 ? double(cell.lo[a]) - tol : double(cell.hi[a]) + tol;
      const double sign = s == 0 ? 1.0 : -1.0;
      const double(*in)[3] = poly[cur];
      double(*out)[3] = poly[cur ^ 1];
      int n = 0;
      for (int i = 0; i < count; ++i) {
        const double* p = in[i];
        const double* q = in[(i + 1) % count];
        const double dp = sign * (p[a] - bound), dq = sign * (q[a] - bound);
        if (dp >= 0) {
          out[n][0] = p[0]; out[n][1] = p[1]; out[n][2] = p[2];
          ++n;
        }
        if ((dp >= 0) != (dq >= 0)) {
          const double w = dp / (dp - dq);
          for (int c = 0; c < 3; ++c) out[n][c] = p[c] + w * (q[c] - p[c]);
          out[n][a] = bound;
          ++n;
        }
      }
      count = n;
      cur ^= 1;
      if (count == 0) return empty_box();
    }
  }
  Box3 r;
  for (int a = 0; a < 3; ++a) {
    double lo = poly[cur][0][a], hi = lo;
    for (int i = 1; i < count; ++i) {
      lo = std::fmin(lo, poly[cur][i][a]);
      hi = std::fmax(hi, poly[cur][i][a]);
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

void push_events(const Box3& b, uint32_t ref, std::vector<Event>* events) {
  for (int a = 0; a < 3; ++a) {
    if (b.lo[a] == b.hi[a]) {
      events[a].push_back(Event{b.lo[a], ref << 2 | kPlanar});
    } else {
      events[a].push_back(Event{b.lo[a], ref << 2 | kStart});
      events[a].push_back(Event{b.hi[a], ref << 2 | kEnd});
    }
  }
}

class Builder {
 public:
  Builder(const TriangleVertices* tris, const BspBuildSettings& s, uint32_t max_depth)
      : tris_(tris), settings_(s), max_depth_(max_depth),
        clip_(tris != nullptr && s.clip_triangles && s.quality != BuildQuality::kLow) {}

  // stalls: how many splits in a row led to this node without lowering its
  // reference count (see kMaxStalls).
  // budget: the factor by which this subtree may still multiply its references
  // (see kDuplicationBudget).
  void build(NodeData&& data, const Box3& cell, uint32_t depth, uint32_t stalls, double budget, Output& out,
             uint32_t node_index, Scratch& scratch) const {
    const std::size_t n = data.refs.size();
    SplitChoice split;
    if (n > 0 && depth < max_depth_ && stalls < kMaxStalls) {
      const uint64_t max_child_refs = uint64_t(std::floor(budget * double(n)));
      split = find_split(data, cell, max_child_refs, out.event_work);
    }
    const double leaf_cost = double(settings_.intersection_cost) * double(n);
    bool do_split = split.found && split.cost < leaf_cost;
    if (!do_split && split.found && settings_.max_leaf_size != 0 && n > settings_.max_leaf_size &&
        (split.left < n || split.right < n))
      do_split = true;
    if (!do_split) {
      make_leaf(data, depth, out, node_index);
      scratch.give(std::move(data));
      return;
    }
    const std::size_t pair = out.nodes.size();
    if (pair + 1 > BspNode::kMaxIndex) throw std::length_error("coray: kd-tree exceeds the node index range");
    out.nodes.resize(pair + 2);
    out.nodes[node_index] = BspNode::make_inner(split.axis, split.pos, uint32_t(pair));

    Box3 cell_left = cell, cell_right = cell;
    cell_left.hi[split.axis] = split.pos;
    cell_right.lo[split.axis] = split.pos;
    NodeData left = scratch.take(), right = scratch.take();
    partition(data, cell_left, cell_right, split.axis, split.pos, left, right, scratch, out.event_work);
    scratch.give(std::move(data));

    const double child_budget = budget * double(n) / double(left.refs.size() + right.refs.size());
    const uint32_t stalls_left = left.refs.size() >= n ? stalls + 1 : 0;
    const uint32_t stalls_right = right.refs.size() >= n ? stalls + 1 : 0;
    if (n >= kParallelRefs) {
      Output sub[2];
      Scratch sub_scratch[2];
      for (auto& s : sub) s.nodes.resize(2, BspNode::make_leaf(0, 0));
      tbb::parallel_invoke(
          [&] { build(std::move(left), cell_left, depth + 1, stalls_left, child_budget, sub[0], 0, sub_scratch[0]); },
          [&] { build(std::move(right), cell_right, depth + 1, stalls_right, child_budget, sub[1], 0, sub_scratch[1]); });
      splice(sub[0], out, uint32_t(pair));
      splice(sub[1], out, uint32_t(pair + 1));
    } else {
      build(std::move(left), cell_left, depth + 1, stalls_left, child_budget, out, uint32_t(pair), scratch);
      build(std::move(right), cell_right, depth + 1, stalls_right, child_budget, out, uint32_t(pair + 1), scratch);
    }
  }

 private:
  void make_leaf(const NodeData& data, uint32_t depth, Output& out, uint32_t node_index) const {
    const std::size_t n = data.refs.size();
    const std::size_t offset = out.refs.size();
    if (n > BspNode::kMaxIndex || offset + n > 0xffffffffull)
      throw std::length_error("coray: kd-tree exceeds the reference range");
    for (const Ref& r : data.refs) out.refs.push_back(r.prim);
    out.nodes[node_index] = BspNode::make_leaf(uint32_t(n), n ? uint32_t(offset) : 0u);
    ++out.leaf_count;
    if (n == 0) ++out.empty_leaf_count;
    out.depth = std::max(out.depth, depth);
  }

  // Appends subtree `sub` (root at 0, pairs from 2) to out, its root at root_index.
  static void splice(const Output& sub, Output& out, uint32_t root_index) {
    const std::size_t node_base = out.nodes.size();  // even: out holds root, pad, pairs
    const std::size_t ref_base = out.refs.size();
    if (node_base + sub.nodes.size() > BspNode::kMaxIndex + 1ull)
      throw std::length_error("coray: kd-tree exceeds the node index range");
    if (ref_base + sub.refs.size() > 0xffffffffull)
      throw std::length_error("coray: kd-tree exceeds the reference range");
    auto relocate = [&](BspNode node) {
      if (node.is_leaf()) {
        if (node.leaf_count() > 0) node.payload += uint32_t(ref_base);
        return node;
      }
      return BspNode::make_inner(node.axis(), node.split(), uint32_t(node.left_child() - 2 + node_base));
    };
    out.nodes[root_index] = relocate(sub.nodes[0]);
    out.nodes.reserve(node_base + sub.nodes.size() - 2);
    for (std::size_t i = 2; i < sub.nodes.size(); ++i) out.nodes.push_back(relocate(sub.nodes[i]));
    out.refs.insert(out.refs.end(), sub.refs.begin(), sub.refs.end());
    out.leaf_count += sub.leaf_count;
    out.empty_leaf_count += sub.empty_leaf_count;
    out.event_work += sub.event_work;
    out.depth = std::max(out.depth, sub.depth);
  }

  // The SAH sweep over the sorted events of every axis.
  // Only splits whose children hold at most max_child_refs references count.
  SplitChoice find_split(const NodeData& data, const Box3& cell, uint64_t max_child_refs, uint64_t& work) const {
    SplitChoice best;
    const double area = box_surface_area(cell);
    if (!(area > 0) || !std::isfinite(area)) return best;
    const double inv_area = 1.0 / area;
    const double kt = settings_.traversal_cost, ki = settings_.intersection_cost;
    const double bonus = settings_.empty_bonus;
    const uint64_t n = data.refs.size();
    for (uint32_t k = 0; k < 3; ++k) {
      const float lo = cell.lo[k], hi = cell.hi[k];
      if (!(lo < hi)) continue;
      const uint32_t u = (k + 1) % 3, v = (k + 2) % 3;
      const double eu = double(cell.hi[u]) - cell.lo[u], ev = double(cell.hi[v]) - cell.lo[v];
      const double cap = eu * ev, perim = eu + ev;
      auto consider = [&](float p, uint64_t nl, uint64_t nr) {
        if (!(p > lo && p < hi) || nl + nr > max_child_refs) return;
        const double area_left = 2.0 * (cap + (double(p) - lo) * perim);
        const double area_right = 2.0 * (cap + (double(hi) - p) * perim);
        double cost = kt + ki * (area_left * double(nl) + area_right * double(nr)) * inv_area;
        if (nl == 0 || nr == 0) cost *= bonus;
        if (cost < best.cost) {
          best.found = true;
          best.cost = cost;
          best.axis = k;
          best.pos = p;
          best.left = nl;
          best.right = nr;
        }
      };
      const std::vector<Event>& ev_k = data.events[k];
      const std::size_t m = ev_k.size();
      work += m;
      uint64_t nl = 0, nr = n;  // #(lo < p), #(hi >= p) before the group at p
      float prev = -std::numeric_limits<float>::infinity();
      std::size_t i = 0;
      while (i < m) {
        const float p = ev_k[i].pos;
        uint64_t count[3] = {0, 0, 0};
        while (i < m && ev_k[i].pos == p) ++count[ev_k[i++].type()];
        // The plane p itself (the primitives touching it on both sides) is never
        // cheaper than the planes one float below or above it, so only those count.
        const float below = float_below(p), above = float_above(p);
        if (below != prev) consider(below, nl, nr);                     // starts at p go right
        nl += count[kStart] + count[kPlanar];
        nr -= count[kEnd] + count[kPlanar];
        if (i == m || ev_k[i].pos != above) consider(above, nl, nr);    // ends at p go left
        prev = p;
      }
    }
    return best;
  }

  // Classifies the references (left 1, right 2, both 3), clips the straddling ones
  // to each child cell and builds the children's sorted event lists by filtering
  // and merging (no re-sort).
  void partition(const NodeData& data, const Box3& cell_left, const Box3& cell_right, uint32_t k, float p,
                 NodeData& left, NodeData& right, Scratch& s, uint64_t& work) const {
    const std::size_t n = data.refs.size();
    s.side.resize(n);
    s.map_left.resize(n);
    s.map_right.resize(n);
    s.box_left.clear();
    s.box_right.clear();
    s.straddling.clear();
    uint32_t nl = 0, nr = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Ref& r = data.refs[i];
      uint8_t side;
      if (r.box.hi[k] < p) {
        side = 1;
      } else if (r.box.lo[k] > p) {
        side = 2;
      } else {
        side = 0;
        Box3 bl = child_box(r, cell_left), br = child_box(r, cell_right);
        if (box_is_valid(bl)) { side |= 1; s.box_left.push_back(bl); }
        if (box_is_valid(br)) { side |= 2; s.box_right.push_back(br); }
        side |= 4;  // its events are new
        s.straddling.push_back(uint32_t(i));
      }
      s.side[i] = side;
      s.map_left[i] = (side & 1) ? nl++ : kNone;
      s.map_right[i] = (side & 2) ? nr++ : kNone;
    }
    work += n;
    if (nl > BspNode::kMaxIndex || nr > BspNode::kMaxIndex)
      throw std::length_error("coray: kd-tree exceeds the reference range");
    left.refs.resize(nl);
    right.refs.resize(nr);
    std::size_t bl_i = 0, br_i = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const uint8_t side = s.side[i];
      const Ref& r = data.refs[i];
      if (side & 1) left.refs[s.map_left[i]] = Ref{(side & 4) ? s.box_left[bl_i++] : r.box, r.prim};
      if (side & 2) right.refs[s.map_right[i]] = Ref{(side & 4) ? s.box_right[br_i++] : r.box, r.prim};
    }
    build_child_events(data, left, right, s, work);
  }

  // Events of the children: the kept events of the one-side references (still
  // sorted after renumbering, as the renumbering is monotonic) merged with the
  // sorted new events of the clipped straddling references.
  void build_child_events(const NodeData& data, NodeData& left, NodeData& right, Scratch& s,
                          uint64_t& work) const {
    for (uint32_t a = 0; a < 3; ++a) {
      const std::vector<Event>& src = data.events[a];
      s.kept.resize(src.size());
      s.kept_right.resize(src.size());
      std::size_t kl = 0, kr = 0;
      for (const Event& e : src) {
        const uint32_t r = e.ref();
        const uint8_t side = s.side[r];
        if (side == 1) s.kept[kl++] = Event{e.pos, s.map_left[r] << 2 | e.type()};
        else if (side == 2) s.kept_right[kr++] = Event{e.pos, s.map_right[r] << 2 | e.type()};
      }
      merge_fresh(s.kept.data(), kl, s.straddling, s.map_left, 1, left, a, s);
      merge_fresh(s.kept_right.data(), kr, s.straddling, s.map_right, 2, right, a, s);
      work += src.size() + 2 * s.straddling.size();
    }
  }

  static void merge_fresh(const Event* kept, std::size_t kept_count, const std::vector<uint32_t>& straddling,
                          const std::vector<uint32_t>& map, uint8_t side_bit, NodeData& child, uint32_t a,
                          Scratch& s) {
    s.fresh.resize(2 * straddling.size());
    std::size_t f = 0;
    for (uint32_t i : straddling) {
      if (!(s.side[i] & side_bit)) continue;
      const uint32_t ref = map[i];
      const Box3& b = child.refs[ref].box;
      if (b.lo[a] == b.hi[a]) {
        s.fresh[f++] = Event{b.lo[a], ref << 2 | kPlanar};
      } else {
        s.fresh[f++] = Event{b.lo[a], ref << 2 | kStart};
        s.fresh[f++] = Event{b.hi[a], ref << 2 | kEnd};
      }
    }
    std::sort(s.fresh.begin(), s.fresh.begin() + f, event_less);
    std::vector<Event>& target = child.events[a];
    target.resize(kept_count + f);
    std::merge(kept, kept + kept_count, s.fresh.begin(), s.fresh.begin() + f, target.begin(), event_less);
  }

  // Conservative bounds of a straddling reference within a child cell.
  Box3 child_box(const Ref& r, const Box3& child_cell) const {
    Box3 b = box_intersection(r.box, child_cell);
    if (clip_ && box_is_valid(b)) b = box_intersection(b, clipped_triangle_bounds(tris_[r.prim], child_cell));
    return b;
  }

  const TriangleVertices* tris_;
  BspBuildSettings settings_;
  uint32_t max_depth_;
  bool clip_;
};

BspTree build_tree(const TriangleVertices* tris, const Box3* boxes, uint32_t count, const BspBuildSettings& settings,
                   BspBuildStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  NodeData root;
  root.refs.reserve(count);
  Box3 bounds = empty_box();
  for (uint32_t i = 0; i < count; ++i) {
    Box3 b;
    if (tris) {
      b = empty_box();
      box_grow(b, tris[i].v0);
      box_grow(b, tris[i].v1);
      box_grow(b, tris[i].v2);
      bool finite = true;
      for (int a = 0; a < 3; ++a)
        finite = finite && std::isfinite(tris[i].v0[a]) && std::isfinite(tris[i].v1[a]) && std::isfinite(tris[i].v2[a]);
      if (!finite) continue;
    } else {
      b = boxes[i];
    }
    if (!box_is_valid(b) || !box_is_finite(b)) continue;
    box_grow(bounds, b);
    root.refs.push_back(Ref{b, i});
  }
  const std::size_t n = root.refs.size();
  if (n > BspNode::kMaxIndex) throw std::length_error("coray: too many primitives for the kd-tree");
  for (auto& e : root.events) e.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) push_events(root.refs[i].box, uint32_t(i), root.events);
  tbb::parallel_invoke([&] { std::sort(root.events[0].begin(), root.events[0].end(), event_less); },
                       [&] { std::sort(root.events[1].begin(), root.events[1].end(), event_less); },
                       [&] { std::sort(root.events[2].begin(), root.events[2].end(), event_less); });

  uint32_t max_depth = settings.max_depth;
  const uint32_t depth_cap = BspTree::kMaxDepth - 2;
  if (max_depth == 0)
    max_depth = n > 0 ? uint32_t(8.0 + 1.3 * std::log2(double(n))) : 0u;
  max_depth = std::min(max_depth, depth_cap);

  Builder builder(tris, settings, max_depth);
  Output out;
  out.nodes.resize(2, BspNode::make_leaf(0, 0));
  Scratch scratch;
  const uint64_t root_work = 6ull * n;
  builder.build(std::move(root), bounds, 0, 0, kDuplicationBudget, out, 0, scratch);
  out.event_work += root_work;
  const bool root_is_leaf = out.nodes[0].is_leaf();
  if (root_is_leaf) out.nodes.resize(1);

  BspTree tree;
  tree.nodes = std::move(out.nodes);
  tree.prim_refs = std::move(out.refs);
  if (n > 0) tree.bounds = bounds;
  tree.depth = out.depth;
  tree.leaf_count = uint32_t(out.leaf_count);
  tree.empty_leaf_count = uint32_t(out.empty_leaf_count);
  if (stats) {
    *stats = BspBuildStats{};
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->node_count = tree.nodes.size() - (root_is_leaf ? 0 : 1);
    stats->leaf_count = out.leaf_count;
    stats->empty_leaf_count = out.empty_leaf_count;
    stats->ref_count = tree.prim_refs.size();
    stats->depth = out.depth;
    stats->event_work = out.event_work;
  }
  return tree;
}

}  // namespace

BspTree build_bsp_triangles(const TriangleVertices* tris, uint32_t count, const BspBuildSettings& settings,
                            BspBuildStats* stats) {
  return build_tree(tris, nullptr, count, settings, stats);
}

BspTree build_bsp_boxes(const Box3* boxes, uint32_t count, const BspBuildSettings& settings, BspBuildStats* stats) {
  return build_tree(nullptr, boxes, count, settings, stats);
}

}  // namespace coray
