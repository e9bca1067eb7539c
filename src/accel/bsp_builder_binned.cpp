// Binned SAH for the kd-tree (BuildQuality::kLow, and kMedium with clipping),
// after Shevtsov, Soupikov and Kapustin 2007 ("Highly parallel fast kd-tree
// construction for interactive ray tracing of dynamic scenes") and Choi et al. 2010:
// per axis, the references' lower and upper bounds are counted into B equal bins of
// the cell (bins_for); the B - 1 bin boundaries are the candidate planes, with
// nl = #(lower bound's bin < j) and nr = #(upper bound's bin >= j), the exact counts up
// to the float rounding of the bin index; besides them, on each axis the planes
// just outside the references' bounds (empty cuts, counts exact: 0 and n). Straddling
// triangles are clipped to the split plane (child_boxes). A node costs O(n) instead of the exact
// sweep's sorted events, and needs no events at all; the chosen plane's partition
// is exact (closed cells as in the sweep: bsp_builder_exact.cpp).
//
// Parallel inside large nodes: the bin counts (integer sums, so any split of the
// work gives the same counts) and the partition (fixed chunks, concatenated in
// order); over nodes as the exact sweep (build_pair). The tree is the same for any
// thread count.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "accel/bsp_build_parts.h"
#include "accel/bsp_split_bounds.h"
#include "math/box.h"

namespace coray::bsp_build {
namespace {

// Bins per axis: kMaxBins for large nodes, fewer for small ones, where the sweep over
// the bins would cost more than the counting (make bench: build_bench). Small nodes
// mostly cut empty space, which the planes at the references' bounds do exactly: 4
// bins up to 32 references instead of 8 took 9% fewer instructions (callgrind, bunny)
// for the same primary-ray speed, and 8 instead of 16 up to 256 another 1.4%.
constexpr int kMaxBins = 32;
inline int bins_for(std::size_t n) { return n <= 32 ? 4 : n <= 256 ? 8 : kMaxBins; }

// Nodes of at least this many references count into two sets of bins (find_split).
constexpr std::size_t kTwoCountsRefs = 128;

// Nodes of at least this many references count and partition in parallel chunks.
constexpr std::size_t kParallelChunk = 16384;

// The counts of the first `bins` bins per axis (only those are zeroed: most nodes are
// small and use few).
struct BinCounts {
  explicit BinCounts(int bins) : bins(bins) {
    for (int a = 0; a < 3; ++a) {
      std::memset(lower[a], 0, sizeof(uint32_t) * std::size_t(bins));
      std::memset(upper[a], 0, sizeof(uint32_t) * std::size_t(bins));
    }
  }
  void add(const BinCounts& o) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < bins; ++b) {
        lower[a][b] += o.lower[a][b];
        upper[a][b] += o.upper[a][b];
      }
      bounds.lo[a] = std::min(bounds.lo[a], o.bounds.lo[a]);
      bounds.hi[a] = std::max(bounds.hi[a], o.bounds.hi[a]);
    }
  }

  int bins;
  uint32_t lower[3][kMaxBins], upper[3][kMaxBins];
  Box3 bounds = empty_box();  // of the references counted
};

// The bin of coordinate x on an axis starting at lo with `scale` bins per unit, of
// `last` + 1 bins.
inline int bin_of(float x, float lo, float scale, float last) {
  const float f = (x - lo) * scale;
  return f <= 0.0f ? 0 : int(f < last ? f : last);
}

// What find_split counted in a node. A split at a plane outside the references'
// bounds (an empty cut: two thirds of the bunny's inner nodes) hands the same
// references to a cell that differs on the split axis only, so its child keeps the
// other two axes' counts and the bounds and recounts one axis (find_split's
// `recount_axis`).
struct NodeCounts {
  Box3 bounds;  // of the references
  // Nodes of up to 32 references: per axis, the references at or below (left) and at
  // or above (right) the three planes (lane 3: the cell's hi).
  alignas(16) uint32_t left[3][4], right[3][4];
  // Larger nodes: the bins.
  uint32_t lower[3][kMaxBins], upper[3][kMaxBins];
};

// Vectors of references reused by the nodes of one task's subtree, so that nodes do
// not allocate (vectors keep their capacity).
class RefPool {
 public:
  std::vector<Ref> take() {
    if (free_.empty()) return {};
    std::vector<Ref> v = std::move(free_.back());
    free_.pop_back();
    return v;
  }
  void give(std::vector<Ref>&& v) {
    v.clear();
    free_.push_back(std::move(v));
  }

 private:
  std::vector<std::vector<Ref>> free_;
};

class BinnedBuilder {
 public:
  explicit BinnedBuilder(const Context& c) : c_(c) {}

  // Builds the subtree of refs in cell at out.nodes[node_index]. A child of an empty
  // cut passes its parent's counts (inherited) and the axis the cut moved.
  void build(std::vector<Ref>&& refs, const Box3& cell, const NodeState& state, Output& out, uint32_t node_index,
             RefPool& pool, NodeCounts* inherited = nullptr, int recount_axis = -1) const {
    const std::size_t n = refs.size();
    NodeCounts own;
    NodeCounts& counts = inherited ? *inherited : own;
    SplitCandidates candidates;
    if (may_split(c_, state, n))
      candidates = find_split(refs, cell, max_child_refs(state, n), counts, inherited ? recount_axis : -1,
                              out.event_work);
    const SplitChoice split = choose_split(c_, candidates, state, n);
    if (!split.found) {
      make_leaf(refs, state.depth, out, node_index, candidates.separating_over_budget);
      pool.give(std::move(refs));
      return;
    }
    Box3 cells[2] = {cell, cell};
    cells[0].hi[split.axis] = split.pos;
    cells[1].lo[split.axis] = split.pos;
    // A plane outside the references' bounds: every reference goes to one side as it
    // is (closed cells: none reaches the plane), so there is nothing to partition. The
    // same tree as through the partition, built in place whatever the thread count
    // (one side is an empty leaf).
    const uint32_t k = split.axis;
    const int empty_side = split.pos < counts.bounds.lo[k] ? 0 : split.pos > counts.bounds.hi[k] ? 1 : -1;
    if (empty_side >= 0) {
      const uint32_t pair = add_inner(out, node_index, k, split.pos);
      const NodeState full_state = child_state(state, n, n, n);
      const std::vector<Ref> none;
      if (empty_side == 0) make_leaf(none, state.depth + 1, out, pair);
      build(std::move(refs), cells[1 - empty_side], full_state, out, pair + uint32_t(1 - empty_side), pool, &counts,
            int(k));
      if (empty_side == 1) make_leaf(none, state.depth + 1, out, pair + 1);
      return;
    }
    std::vector<Ref> child[2] = {pool.take(), pool.take()};
    // The bin counts are the children's sizes up to references that only touch the
    // plane: room for them at once, not by doubling.
    child[0].reserve(split.left + 4);
    child[1].reserve(split.right + 4);
    partition(refs, cell, cells, split.axis, split.pos, child);
    out.event_work += n;
    // The bin counts leave out references that only touch the plane: the budget
    // holds for the real counts.
    if (child[0].size() + child[1].size() > max_child_refs(state, n)) {
      make_leaf(refs, state.depth, out, node_index, true);
      for (auto& v : child) pool.give(std::move(v));
      pool.give(std::move(refs));
      return;
    }
    const uint32_t pair = add_inner(out, node_index, split.axis, split.pos);
    const std::size_t total = child[0].size() + child[1].size();
    const NodeState states[2] = {child_state(state, n, child[0].size(), total),
                                 child_state(state, n, child[1].size(), total)};
    if (c_.threads && n >= kParallelRefs) {
      std::vector<Ref>().swap(refs);  // free the parent's references before the subtrees
      build_in_parallel(child, cells, states, out, pair);
      return;
    }
    pool.give(std::move(refs));
    build(std::move(child[0]), cells[0], states[0], out, pair, pool);
    build(std::move(child[1]), cells[1], states[1], out, pair + 1, pool);
  }

 private:
  // The children of a large node as two tasks (build_pair: each into its own output,
  // spliced in order). Out of line, like find_split, so that the tasks' state is not
  // part of build()'s recursive frame.
  [[gnu::noinline]] void build_in_parallel(std::vector<Ref> (&child)[2], const Box3 (&cells)[2],
                                           const NodeState (&states)[2], Output& out, uint32_t pair) const {
    build_pair(out, pair, true, [&](int side, Output& o, uint32_t index) {
      RefPool own;  // a task of its own: its own pool
      build(std::move(child[side]), cells[side], states[side], o, index, own);
    });
  }

  // The split candidates of a node; counts receives what was counted. recount_axis
  // >= 0: counts holds this node's counts but for that axis (an empty cut's child).
  // Out of line: inlined, its scratch (bins, planes, costs) made every level of the
  // recursive build() a 5 kB frame, most of a node's work touching fresh stack.
  [[gnu::noinline]] SplitCandidates find_split(const std::vector<Ref>& refs, const Box3& cell, uint64_t max_child,
                                               NodeCounts& counts, int recount_axis, uint64_t& work) const {
    const std::size_t n = refs.size();
    const int bin_count = bins_for(n);
#if defined(__SSE2__)
    if (bin_count == 4) return find_split_small(refs, cell, max_child, counts, recount_axis, work);
#endif
    SplitSearch search(c_.settings, cell, n, max_child);
    if (!search.usable()) return SplitCandidates{};
    const float last = float(bin_count - 1);
    float scale[3];
    for (int a = 0; a < 3; ++a) {
      const float extent = cell.hi[a] - cell.lo[a];
      scale[a] = extent > 0 ? float(bin_count) / extent : 0.0f;
    }
    if (recount_axis >= 0) {
      const int k = recount_axis;
      std::memset(counts.lower[k], 0, sizeof(uint32_t) * std::size_t(bin_count));
      std::memset(counts.upper[k], 0, sizeof(uint32_t) * std::size_t(bin_count));
      for (const Ref& r : refs) {
        ++counts.lower[k][bin_of(r.box.lo[k], cell.lo[k], scale[k], last)];
        ++counts.upper[k][bin_of(r.box.hi[k], cell.lo[k], scale[k], last)];
      }
    } else {
      count_all(refs, cell, bin_count, scale, counts);
    }
    work += n;
    return sweep_bins(cell, n, bin_count, counts, search);
  }

  // The bins of every axis, in parallel chunks for large nodes.
  void count_all(const std::vector<Ref>& refs, const Box3& cell, int bin_count, const float (&scale)[3],
                 NodeCounts& counts) const {
    const std::size_t n = refs.size();
    const float last = float(bin_count - 1);
    auto count = [&](std::size_t begin, std::size_t end, BinCounts& bins) {
#if defined(__SSE2__)
      // The three lower and three upper bins of a reference in two 4-lane steps.
      const __m128 cell_lo = _mm_setr_ps(cell.lo[0], cell.lo[1], cell.lo[2], 0.0f);
      const __m128 scales = _mm_setr_ps(scale[0], scale[1], scale[2], 0.0f);
      const __m128 zero = _mm_setzero_ps(), top = _mm_set1_ps(last);
      // One unaligned load of four floats: lo[3] and hi[0], or hi[3] and the prim
      // field, within the Ref; the fourth lane is not used.
      static_assert(offsetof(Ref, prim) == offsetof(Ref, box) + sizeof(Box3) && sizeof(Box3) == 24);
      auto bins_of = [&](__m128 x) {
        const __m128 f = _mm_mul_ps(_mm_sub_ps(x, cell_lo), scales);
        return _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(f, zero), top));
      };
      // The references' bounds on the way (the fourth lanes are not stored).
      __m128 bound_lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
      __m128 bound_hi = _mm_sub_ps(_mm_setzero_ps(), bound_lo);
      auto add_ref = [&](const Box3& b, BinCounts& to) {
        const __m128 lo = _mm_loadu_ps(b.lo), hi = _mm_loadu_ps(b.hi);
        bound_lo = _mm_min_ps(bound_lo, lo);
        bound_hi = _mm_max_ps(bound_hi, hi);
        alignas(16) int32_t lo_bin[4], hi_bin[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lo_bin), bins_of(lo));
        _mm_store_si128(reinterpret_cast<__m128i*>(hi_bin), bins_of(hi));
        for (int a = 0; a < 3; ++a) {
          ++to.lower[a][lo_bin[a]];
          ++to.upper[a][hi_bin[a]];
        }
      };
      std::size_t i = begin;
      if (end - begin >= kTwoCountsRefs) {
        // Neighbouring references (spatially sorted) mostly fall into the same bins:
        // alternating between two sets of counts halves the chains of increments of
        // one counter that must wait for each other through memory.
        BinCounts odd(bins.bins);
        for (; i + 1 < end; i += 2) {
          add_ref(refs[i].box, bins);
          add_ref(refs[i + 1].box, odd);
        }
        bins.add(odd);
      }
      for (; i < end; ++i) add_ref(refs[i].box, bins);
      alignas(16) float lo_out[4], hi_out[4];
      _mm_store_ps(lo_out, bound_lo);
      _mm_store_ps(hi_out, bound_hi);
      for (int a = 0; a < 3; ++a) {
        bins.bounds.lo[a] = std::min(bins.bounds.lo[a], lo_out[a]);
        bins.bounds.hi[a] = std::max(bins.bounds.hi[a], hi_out[a]);
      }
#else
      for (std::size_t i = begin; i < end; ++i) {
        const Box3& b = refs[i].box;
        for (int a = 0; a < 3; ++a) {
          ++bins.lower[a][bin_of(b.lo[a], cell.lo[a], scale[a], last)];
          ++bins.upper[a][bin_of(b.hi[a], cell.lo[a], scale[a], last)];
        }
        box_grow(bins.bounds, b);
      }
#endif
    };
    BinCounts bins(bin_count);
    if (!c_.threads || n < 2 * kParallelChunk) {
      count(0, n, bins);
    } else {
      bins = tbb::parallel_reduce(
          tbb::blocked_range<std::size_t>(0, n, kParallelChunk), BinCounts(bin_count),
          [&](const tbb::blocked_range<std::size_t>& r, BinCounts acc) {
            count(r.begin(), r.end(), acc);
            return acc;
          },
          [](BinCounts a, const BinCounts& b) {
            a.add(b);
            return a;
          });
    }
    for (int a = 0; a < 3; ++a) {
      std::memcpy(counts.lower[a], bins.lower[a], sizeof(uint32_t) * std::size_t(bin_count));
      std::memcpy(counts.upper[a], bins.upper[a], sizeof(uint32_t) * std::size_t(bin_count));
    }
    counts.bounds = bins.bounds;
  }

  // The candidate planes of every axis from the bins, and the planes just outside the
  // references' bounds.
  static SplitCandidates sweep_bins(const Box3& cell, std::size_t n, int bin_count, const NodeCounts& counts,
                                    SplitSearch& search) {
    // Planes j = 1 .. bins - 1 at pos[j - 1], pos[-1] = lo; the last slot pads the
    // count to a multiple of 4 with the cell's hi (never inside).
    alignas(16) float pos_with_lo[kMaxBins + 4];
    alignas(16) uint32_t nl[kMaxBins], nr[kMaxBins];
    float* pos = pos_with_lo + 4;
    for (uint32_t k = 0; k < 3; ++k) {
      const float lo = cell.lo[k], hi = cell.hi[k];
      if (!(lo < hi)) continue;
      search.begin_axis(k);
      const double width = (double(hi) - double(lo)) / bin_count;
      uint32_t left = 0, right = uint32_t(n);
      pos[-1] = lo;
      for (int j = 1; j < bin_count; ++j) {
        left += counts.lower[k][j - 1];
        right -= counts.upper[k][j - 1];
        pos[j - 1] = float(double(lo) + width * j);
        nl[j - 1] = left;
        nr[j - 1] = right;
      }
      pos[bin_count - 1] = hi;
      nl[bin_count - 1] = nr[bin_count - 1] = 0;
      search.consider_planes(pos, nl, nr, bin_count);
      // And the planes just outside the references' bounds: an empty cut there takes
      // in one split what the bin boundaries approach over several levels.
      search.consider(float_below(counts.bounds.lo[k]), 0, n);
      search.consider(float_above(counts.bounds.hi[k]), n, 0);
    }
    return search.found();
  }

#if defined(__SSE2__)
  // Every axis of a small node: the counts at its three planes, and the bounds.
  static void count_small(const std::vector<Ref>& refs, const __m128 (&planes)[3], NodeCounts& counts) {
    __m128i left[3], right[3];
    for (int a = 0; a < 3; ++a) left[a] = right[a] = _mm_setzero_si128();
    __m128 bound_lo = _mm_set1_ps(std::numeric_limits<float>::infinity());
    __m128 bound_hi = _mm_sub_ps(_mm_setzero_ps(), bound_lo);
    auto count_axis = [&](auto axis, __m128 lo, __m128 hi) {
      constexpr int a = decltype(axis)::value;
      const __m128 l = _mm_shuffle_ps(lo, lo, _MM_SHUFFLE(a, a, a, a));
      const __m128 h = _mm_shuffle_ps(hi, hi, _MM_SHUFFLE(a, a, a, a));
      left[a] = _mm_sub_epi32(left[a], _mm_castps_si128(_mm_cmple_ps(l, planes[a])));
      right[a] = _mm_sub_epi32(right[a], _mm_castps_si128(_mm_cmpge_ps(h, planes[a])));
    };
    for (const Ref& r : refs) {
      const __m128 lo = _mm_loadu_ps(r.box.lo), hi = _mm_loadu_ps(r.box.hi);  // fourth lanes unused
      bound_lo = _mm_min_ps(bound_lo, lo);
      bound_hi = _mm_max_ps(bound_hi, hi);
      count_axis(std::integral_constant<int, 0>{}, lo, hi);
      count_axis(std::integral_constant<int, 1>{}, lo, hi);
      count_axis(std::integral_constant<int, 2>{}, lo, hi);
    }
    alignas(16) float bounds_lo[4], bounds_hi[4];
    _mm_store_ps(bounds_lo, bound_lo);
    _mm_store_ps(bounds_hi, bound_hi);
    for (int a = 0; a < 3; ++a) {
      _mm_store_si128(reinterpret_cast<__m128i*>(counts.left[a]), left[a]);
      _mm_store_si128(reinterpret_cast<__m128i*>(counts.right[a]), right[a]);
      counts.bounds.lo[a] = bounds_lo[a];
      counts.bounds.hi[a] = bounds_hi[a];
    }
  }

  // A node of up to 32 references: the three planes of each axis where 4 bins would
  // have their boundaries, counted exactly in SSE (a reference counts left when its
  // lower bound is at or below the plane, right when its upper bound is at or above:
  // the partition's closed cells), with no bins and no prefix sums.
  SplitCandidates find_split_small(const std::vector<Ref>& refs, const Box3& cell, uint64_t max_child,
                                   NodeCounts& counts, int recount_axis, uint64_t& work) const {
    const std::size_t n = refs.size();
    const double area = box_surface_area(cell);
    if (!(area > 0 && std::isfinite(area))) return SplitCandidates{};  // SplitSearch::usable
    __m128 planes[3];
    for (int a = 0; a < 3; ++a) {
      const double lo = cell.lo[a], width = (double(cell.hi[a]) - lo) / 4;
      planes[a] = _mm_setr_ps(float(lo + width), float(lo + 2 * width), float(lo + 3 * width), cell.hi[a]);
    }
    if (recount_axis >= 0) {
      const int k = recount_axis;
      __m128i left = _mm_setzero_si128(), right = _mm_setzero_si128();
      for (const Ref& r : refs) {
        left = _mm_sub_epi32(left, _mm_castps_si128(_mm_cmple_ps(_mm_set1_ps(r.box.lo[k]), planes[k])));
        right = _mm_sub_epi32(right, _mm_castps_si128(_mm_cmpge_ps(_mm_set1_ps(r.box.hi[k]), planes[k])));
      }
      _mm_store_si128(reinterpret_cast<__m128i*>(counts.left[k]), left);
      _mm_store_si128(reinterpret_cast<__m128i*>(counts.right[k]), right);
    } else {
      count_small(refs, planes, counts);
    }
    work += n;
    return small_candidates(cell, area, n, max_child, planes, counts);
  }

  // SplitSearch's choice among a small node's planes (per axis the three of the
  // counts, then the two just outside the bounds; the first of the least cost) with
  // its rules for each plane, in float SSE for all fifteen at once: the three axes'
  // costs do not wait for each other, as they do through SplitSearch's running best.
  SplitCandidates small_candidates(const Box3& cell, double area, std::size_t n, uint64_t max_child,
                                   const __m128 (&planes)[3], const NodeCounts& counts) const {
    const BspBuildSettings& st = c_.settings;
    const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity());
    const __m128i zero = _mm_setzero_si128(), n_lanes = _mm_set1_epi32(int32_t(n));
    const double k_area = 2.0 * double(st.intersection_cost) / area;
    // Candidates 2k (the three planes of axis k; lane 3 the cell's hi, never inside)
    // and 2k + 1 (below and above the bounds; lanes 2, 3 the cell's hi): cost, cost as
    // a separating plane, position and counts; an infinite cost where not valid.
    __m128 cost[6], separating_cost[6], pos[6];
    __m128i nl[6], nr[6];
    int over_budget = 0;
    for (int k = 0; k < 3; ++k) {
      const float lo = cell.lo[k], hi = cell.hi[k];
      if (!(lo < hi)) {
        for (int t = 2 * k; t < 2 * k + 2; ++t) {
          cost[t] = separating_cost[t] = inf;
          pos[t] = _mm_setzero_ps();
          nl[t] = nr[t] = zero;
        }
        continue;
      }
      const int u = (k + 1) % 3, v = (k + 2) % 3;
      const double eu = double(cell.hi[u]) - cell.lo[u], ev = double(cell.hi[v]) - cell.lo[v];
      const PlaneCosts4 plane_costs(lo, hi, eu * ev, eu + ev, st.traversal_cost, k_area, st.empty_bonus, max_child, n);
      pos[2 * k] = planes[k];
      nl[2 * k] = _mm_load_si128(reinterpret_cast<const __m128i*>(counts.left[k]));
      nr[2 * k] = _mm_load_si128(reinterpret_cast<const __m128i*>(counts.right[k]));
      pos[2 * k + 1] = _mm_setr_ps(float_below(counts.bounds.lo[k]), float_above(counts.bounds.hi[k]), hi, hi);
      nl[2 * k + 1] = _mm_and_si128(n_lanes, _mm_setr_epi32(0, -1, 0, 0));
      nr[2 * k + 1] = _mm_and_si128(n_lanes, _mm_setr_epi32(-1, 0, 0, 0));
      // Equal neighbouring planes count once (the first); the bound planes differ.
      const __m128 before[2] = {
          _mm_move_ss(_mm_castsi128_ps(_mm_slli_si128(_mm_castps_si128(planes[k]), 4)), _mm_set_ss(lo)),
          _mm_castsi128_ps(_mm_set1_epi32(-1))};  // NaN: equal to nothing
      for (int t = 2 * k; t < 2 * k + 2; ++t)
        plane_costs(pos[t], before[t - 2 * k], nl[t], nr[t], cost[t], separating_cost[t], over_budget);
    }
    SplitCandidates found;
    found.separating_over_budget = over_budget != 0;
    // The first candidate of the least cost, in the order above.
    auto cheapest = [&](const __m128 (&costs)[6], SplitChoice& choice) {
      __m128 m = costs[0];
      for (int t = 1; t < 6; ++t) m = _mm_min_ps(m, costs[t]);
      m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(1, 0, 3, 2)));
      m = _mm_min_ps(m, _mm_shuffle_ps(m, m, _MM_SHUFFLE(2, 3, 0, 1)));
      const float least = _mm_cvtss_f32(m);
      if (!(least < std::numeric_limits<float>::infinity())) return;
      for (int t = 0; t < 6; ++t) {
        const int lanes = _mm_movemask_ps(_mm_cmpeq_ps(costs[t], m));
        if (!lanes) continue;
        const int lane = __builtin_ctz(unsigned(lanes));
        alignas(16) float p[4];
        alignas(16) uint32_t l[4], r[4];
        _mm_store_ps(p, pos[t]);
        _mm_store_si128(reinterpret_cast<__m128i*>(l), nl[t]);
        _mm_store_si128(reinterpret_cast<__m128i*>(r), nr[t]);
        choice = SplitChoice{true, uint32_t(t / 2), p[lane], double(least), l[lane], r[lane]};
        return;
      }
    };
    cheapest(cost, found.best);
    cheapest(separating_cost, found.separating);
    return found;
  }
#endif

  // The references of each child (closed cells: a reference touching the plane goes
  // to both, clipped to each), in the parent's order.
  void partition(const std::vector<Ref>& refs, const Box3& cell, const Box3 (&cells)[2], uint32_t k, float p,
                 std::vector<Ref> (&child)[2]) const {
#if defined(__SSE2__)
    // child_boxes of the binned builds in SSE, inline (split_reference: the vectors are
    // the boxes, with no stores and loads between the steps): the same floats.
    const bool split_in_sse = c_.clip && !c_.clip_to_cell;
    __m128 cell_lo[2], cell_hi[2];
    cell_vectors(cells, cell_lo, cell_hi);
#endif
    auto classify = [&](std::size_t begin, std::size_t end, std::vector<Ref>& left, std::vector<Ref>& right) {
      for (std::size_t i = begin; i < end; ++i) {
        const Ref& r = refs[i];
        if (r.box.hi[k] < p) {
          left.push_back(r);
        } else if (r.box.lo[k] > p) {
          right.push_back(r);
        } else {
#if defined(__SSE2__)
          if (split_in_sse) {
            __m128 lo[2], hi[2];
            const int valid = split_reference(c_.tris[r.prim], r.box.lo, r.box.hi, cell_lo, cell_hi, k, p, lo, hi);
            for (int side = 0; side < 2; ++side) {
              if (!(valid & (1 << side))) continue;
              Ref part;
              _mm_storeu_ps(part.box.lo, lo[side]);  // and hi[0], stored over next
              _mm_storeu_ps(part.box.hi, hi[side]);  // and the prim field, stored over next
              part.prim = r.prim;
              (side == 0 ? left : right).push_back(part);
            }
            continue;
          }
#endif
          Box3 b[2];
          child_boxes(c_, r, cell, cells, k, p, b);
          if (box_is_valid(b[0])) left.push_back(Ref{b[0], r.prim});
          if (box_is_valid(b[1])) right.push_back(Ref{b[1], r.prim});
        }
      }
    };
    const std::size_t n = refs.size();
    if (!c_.threads || n < 2 * kParallelChunk) {
      classify(0, n, child[0], child[1]);
    } else {
      const std::size_t chunks = (n + kParallelChunk - 1) / kParallelChunk;
      std::vector<std::vector<Ref>> left(chunks), right(chunks);
      tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
        const std::size_t begin = c * kParallelChunk, end = std::min(n, begin + kParallelChunk);
        left[c].reserve(end - begin);
        right[c].reserve(end - begin);
        classify(begin, end, left[c], right[c]);
      });
      for (int side = 0; side < 2; ++side) {
        std::vector<std::vector<Ref>>& parts = side == 0 ? left : right;
        std::size_t total = 0;
        for (const auto& part : parts) total += part.size();
        child[side].reserve(total);
        for (auto& part : parts) {
          child[side].insert(child[side].end(), part.begin(), part.end());
          std::vector<Ref>().swap(part);
        }
      }
    }
    if (child[0].size() > BspNode::kMaxIndex || child[1].size() > BspNode::kMaxIndex)
      throw std::length_error("coray: kd-tree exceeds the reference range");
  }

  const Context& c_;
};

}  // namespace

void build_binned(const Context& c, std::vector<Ref>&& refs, const Box3& cell, const NodeState& state, Output& out,
                  uint32_t node_index) {
  RefPool pool;
  BinnedBuilder(c).build(std::move(refs), cell, state, out, node_index, pool);
}

}  // namespace coray::bsp_build
