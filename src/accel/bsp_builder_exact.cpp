// The exact SAH sweep, O(N log N) after Wald and Havran 2006 (see bsp_builder_sah.h):
// the builder of BuildQuality::kHigh at every node and of kMedium below the binned
// levels.
//
// Each node owns its references (primitive id + bounds clipped to the node's cell)
// and three event lists, one per axis, sorted by (position, type, reference). The
// lists are sorted once when the subtree starts; a split keeps the events of the
// references that go to one side only (a filtered copy stays sorted), and only the
// straddling references get new events, which are sorted and merged in: O(N log N)
// overall.
//
// Closed cells. A reference goes left when its box touches x_k <= p and right when
// it touches x_k >= p, so a primitive touching the split plane, or lying in it, is
// in both children. The sweep therefore evaluates, at each event position p, the
// planes one float below and above p (which leave the primitives starting, resp.
// ending, at p on one side: this is how empty space next to geometry is cut off),
// and the plane p itself where both of those are other events' positions (events on
// consecutive floats, as on a mesh far from the origin, where the cells are a few
// floats wide). Only planes strictly inside the cell are candidates, so every split
// makes progress.
#include <algorithm>
#include <vector>

#include <tbb/parallel_invoke.h>

#include "accel/bsp_build_parts.h"
#include "math/box.h"

namespace coray::bsp_build {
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

struct NodeData {
  std::vector<Ref> refs;
  std::vector<Event> events[3];
};

constexpr uint32_t kNone = 0xffffffffu;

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

class ExactBuilder {
 public:
  explicit ExactBuilder(const Context& c) : c_(c) {}

  void build(NodeData&& data, const Box3& cell, const NodeState& state, Output& out, uint32_t node_index,
             Scratch& scratch) const {
    const std::size_t n = data.refs.size();
    SplitCandidates candidates;
    if (may_split(c_, state, n))
      candidates = find_split(data, cell, max_child_refs(state, n), out.event_work);
    const SplitChoice split = choose_split(c_, candidates, state, n);
    if (!split.found) {
      make_leaf(data.refs, state.depth, out, node_index, candidates.separating_over_budget);
      scratch.give(std::move(data));
      return;
    }
    const uint32_t pair = add_inner(out, node_index, split.axis, split.pos);
    Box3 cells[2] = {cell, cell};
    cells[0].hi[split.axis] = split.pos;
    cells[1].lo[split.axis] = split.pos;
    NodeData child[2] = {scratch.take(), scratch.take()};
    partition(data, cell, cells, split.axis, split.pos, child[0], child[1], scratch, out.event_work);
    scratch.give(std::move(data));

    const std::size_t total = child[0].refs.size() + child[1].refs.size();
    const NodeState states[2] = {child_state(state, n, child[0].refs.size(), total),
                                 child_state(state, n, child[1].refs.size(), total)};
    const bool parallel = c_.threads && n >= kParallelRefs;
    build_pair(out, pair, parallel, [&](int side, Output& o, uint32_t index) {
      if (!parallel) return build(std::move(child[side]), cells[side], states[side], o, index, scratch);
      Scratch own;  // a task of its own: its own scratch space
      build(std::move(child[side]), cells[side], states[side], o, index, own);
    });
  }

 private:
  // The SAH sweep over the sorted events of every axis.
  SplitCandidates find_split(const NodeData& data, const Box3& cell, uint64_t max_child, uint64_t& work) const {
    const uint64_t n = data.refs.size();
    SplitSearch search(c_.settings, cell, n, max_child);
    if (!search.usable()) return SplitCandidates{};
    for (uint32_t k = 0; k < 3; ++k) {
      if (!(cell.lo[k] < cell.hi[k])) continue;
      search.begin_axis(k);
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
        const float below = float_below(p), above = float_above(p);
        const bool below_free = below != prev, above_free = i == m || ev_k[i].pos != above;
        if (below_free) search.consider(below, nl, nr);  // starts at p go right
        // The plane p itself (the primitives touching it on both sides) is never
        // cheaper than a free plane one float below or above it.
        if (!below_free && !above_free) search.consider(p, nl + count[kStart] + count[kPlanar], nr);
        nl += count[kStart] + count[kPlanar];
        nr -= count[kEnd] + count[kPlanar];
        if (above_free) search.consider(above, nl, nr);  // ends at p go left
        prev = p;
      }
    }
    return search.found();
  }

  // Classifies the references (left 1, right 2, both 3), clips the straddling ones
  // to each child cell and builds the children's sorted event lists by filtering
  // and merging (no re-sort).
  void partition(const NodeData& data, const Box3& cell, const Box3 (&cells)[2], uint32_t k, float p, NodeData& left,
                 NodeData& right, Scratch& s, uint64_t& work) const {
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
        Box3 b[2];
        child_boxes(c_, r, cell, cells, k, p, b);
        if (box_is_valid(b[0])) { side |= 1; s.box_left.push_back(b[0]); }
        if (box_is_valid(b[1])) { side |= 2; s.box_right.push_back(b[1]); }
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
  static void build_child_events(const NodeData& data, NodeData& left, NodeData& right, Scratch& s, uint64_t& work) {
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

  const Context& c_;
};

}  // namespace

void build_exact(const Context& c, std::vector<Ref>&& refs, const Box3& cell, const NodeState& state, Output& out,
                 uint32_t node_index) {
  NodeData data;
  data.refs = std::move(refs);
  const std::size_t n = data.refs.size();
  for (auto& e : data.events) e.reserve(2 * n);
  for (std::size_t i = 0; i < n; ++i) push_events(data.refs[i].box, uint32_t(i), data.events);
  auto sort_axis = [&](int a) { std::sort(data.events[a].begin(), data.events[a].end(), event_less); };
  if (n >= kParallelRefs)
    tbb::parallel_invoke([&] { sort_axis(0); }, [&] { sort_axis(1); }, [&] { sort_axis(2); });
  else
    for (int a = 0; a < 3; ++a) sort_axis(a);
  out.event_work += 6ull * n;
  Scratch scratch;
  ExactBuilder(c).build(std::move(data), cell, state, out, node_index, scratch);
}

}  // namespace coray::bsp_build
