// Binned SAH for the kd-tree (BuildQuality::kLow, and kMedium with clipping),
// after Shevtsov, Soupikov and Kapustin 2007 ("Highly parallel fast kd-tree
// construction for interactive ray tracing of dynamic scenes") and Choi et al. 2010:
// per axis, the references' lower and upper bounds are counted into B equal bins of
// the cell (bins_for); the B - 1 bin boundaries are the candidate planes, with
// nl = #(lower bound's bin < j) and nr = #(upper bound's bin >= j), the exact counts up
// to the float rounding of the bin index. A node costs O(n) instead of the exact
// sweep's sorted events, and needs no events at all; the chosen plane's partition
// is exact (closed cells as in the sweep: bsp_builder_exact.cpp).
//
// Parallel inside large nodes: the bin counts (integer sums, so any split of the
// work gives the same counts) and the partition (fixed chunks, concatenated in
// order); over nodes as the exact sweep (build_pair). The tree is the same for any
// thread count.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "accel/bsp_build_parts.h"
#include "math/box.h"

namespace coray::bsp_build {
namespace {

// Bins per axis: kMaxBins for large nodes, fewer for small ones, where the sweep over
// the bins would cost more than the counting (make bench: build_bench).
constexpr int kMaxBins = 32;
inline int bins_for(std::size_t n) { return n <= 32 ? 8 : n <= 256 ? 16 : kMaxBins; }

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
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < bins; ++b) {
        lower[a][b] += o.lower[a][b];
        upper[a][b] += o.upper[a][b];
      }
  }

  int bins;
  uint32_t lower[3][kMaxBins], upper[3][kMaxBins];
};

// The bin of coordinate x on an axis starting at lo with `scale` bins per unit, of
// `last` + 1 bins.
inline int bin_of(float x, float lo, float scale, float last) {
  const float f = (x - lo) * scale;
  return f <= 0.0f ? 0 : int(f < last ? f : last);
}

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

  void build(std::vector<Ref>&& refs, const Box3& cell, const NodeState& state, Output& out, uint32_t node_index,
             RefPool& pool) const {
    const std::size_t n = refs.size();
    SplitCandidates candidates;
    if (may_split(c_, state, n))
      candidates = find_split(refs, cell, max_child_refs(state, n), out.event_work);
    const SplitChoice split = choose_split(c_, candidates, state, n);
    if (!split.found) {
      make_leaf(refs, state.depth, out, node_index, candidates.separating_over_budget);
      pool.give(std::move(refs));
      return;
    }
    Box3 cells[2] = {cell, cell};
    cells[0].hi[split.axis] = split.pos;
    cells[1].lo[split.axis] = split.pos;
    std::vector<Ref> child[2] = {pool.take(), pool.take()};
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
    const bool parallel = n >= kParallelRefs;
    if (parallel)
      std::vector<Ref>().swap(refs);  // free the parent's references before the subtrees
    else
      pool.give(std::move(refs));

    const std::size_t total = child[0].size() + child[1].size();
    const NodeState states[2] = {child_state(state, n, child[0].size(), total),
                                 child_state(state, n, child[1].size(), total)};
    build_pair(out, pair, parallel, [&](int side, Output& o, uint32_t index) {
      if (!parallel) return build(std::move(child[side]), cells[side], states[side], o, index, pool);
      RefPool own;  // a task of its own: its own pool
      build(std::move(child[side]), cells[side], states[side], o, index, own);
    });
  }

 private:
  SplitCandidates find_split(const std::vector<Ref>& refs, const Box3& cell, uint64_t max_child, uint64_t& work) const {
    const std::size_t n = refs.size();
    SplitSearch search(c_.settings, cell, n, max_child);
    if (!search.usable()) return SplitCandidates{};
    const int bin_count = bins_for(n);
    const float last = float(bin_count - 1);
    float scale[3];
    for (int a = 0; a < 3; ++a) {
      const float extent = cell.hi[a] - cell.lo[a];
      scale[a] = extent > 0 ? float(bin_count) / extent : 0.0f;
    }
    auto count = [&](std::size_t begin, std::size_t end, BinCounts& bins) {
#if defined(__SSE2__)
      // The three lower and three upper bins of a reference in two 4-lane steps.
      const __m128 cell_lo = _mm_setr_ps(cell.lo[0], cell.lo[1], cell.lo[2], 0.0f);
      const __m128 scales = _mm_setr_ps(scale[0], scale[1], scale[2], 0.0f);
      const __m128 zero = _mm_setzero_ps(), top = _mm_set1_ps(last);
      auto bins_of = [&](const float* xyz) {
        const __m128 x = _mm_setr_ps(xyz[0], xyz[1], xyz[2], 0.0f);
        const __m128 f = _mm_mul_ps(_mm_sub_ps(x, cell_lo), scales);
        return _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(f, zero), top));
      };
      for (std::size_t i = begin; i < end; ++i) {
        const Box3& b = refs[i].box;
        alignas(16) int32_t lo_bin[4], hi_bin[4];
        _mm_store_si128(reinterpret_cast<__m128i*>(lo_bin), bins_of(b.lo));
        _mm_store_si128(reinterpret_cast<__m128i*>(hi_bin), bins_of(b.hi));
        for (int a = 0; a < 3; ++a) {
          ++bins.lower[a][lo_bin[a]];
          ++bins.upper[a][hi_bin[a]];
        }
      }
#else
      for (std::size_t i = begin; i < end; ++i) {
        const Box3& b = refs[i].box;
        for (int a = 0; a < 3; ++a) {
          ++bins.lower[a][bin_of(b.lo[a], cell.lo[a], scale[a], last)];
          ++bins.upper[a][bin_of(b.hi[a], cell.lo[a], scale[a], last)];
        }
      }
#endif
    };
    BinCounts bins(bin_count);
    if (n < 2 * kParallelChunk) {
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
    work += n;
    for (uint32_t k = 0; k < 3; ++k) {
      const float lo = cell.lo[k], hi = cell.hi[k];
      if (!(lo < hi)) continue;
      search.begin_axis(k);
      const double width = (double(hi) - double(lo)) / bin_count;
      uint64_t nl = 0, nr = n;
      float prev = lo;
      for (int j = 1; j < bin_count; ++j) {
        nl += bins.lower[k][j - 1];
        nr -= bins.upper[k][j - 1];
        const float p = float(double(lo) + width * j);
        if (p == prev) continue;  // a cell a few floats wide: boundaries coincide
        search.consider(p, nl, nr);
        prev = p;
      }
    }
    return search.found();
  }

  // The references of each child (closed cells: a reference touching the plane goes
  // to both, clipped to each), in the parent's order.
  void partition(const std::vector<Ref>& refs, const Box3& cell, const Box3 (&cells)[2], uint32_t k, float p,
                 std::vector<Ref> (&child)[2]) const {
    auto classify = [&](std::size_t begin, std::size_t end, std::vector<Ref>& left, std::vector<Ref>& right) {
      for (std::size_t i = begin; i < end; ++i) {
        const Ref& r = refs[i];
        if (r.box.hi[k] < p) {
          left.push_back(r);
        } else if (r.box.lo[k] > p) {
          right.push_back(r);
        } else {
          Box3 b[2];
          child_boxes(c_, r, cell, cells, k, p, b);
          if (box_is_valid(b[0])) left.push_back(Ref{b[0], r.prim});
          if (box_is_valid(b[1])) right.push_back(Ref{b[1], r.prim});
        }
      }
    };
    const std::size_t n = refs.size();
    if (n < 2 * kParallelChunk) {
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
