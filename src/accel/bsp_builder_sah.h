// SAH kd-tree (BSP) builders, at three quality levels (BuildQuality below):
//   - the exact sweep after Wald and Havran 2006, "On building fast kd-trees for ray
//     tracing, and on doing that in O(N log N)": per-axis events (end, planar, start)
//     sorted once, an SAH sweep per node, perfect splits (straddling triangles are
//     clipped to each child cell), new events sorted and merged with the untouched
//     ones (bsp_builder_exact.cpp);
//   - binned SAH after Shevtsov, Soupikov and Kapustin 2007: kBins candidate planes
//     per axis from bin counts, O(n) per node and no events (bsp_builder_binned.cpp).
//
// Cells are CLOSED: every primitive that touches a cell in exact arithmetic
// (including one that only touches its boundary, or lies in a split plane) is
// referenced by that cell's leaf. Clipped bounds are computed in double and
// rounded outward (kHigh), or in float and widened by a bound on its error
// (kMedium), so float error never drops a primitive from a cell.
//
// Bounds, whatever the input: depth <= max_depth (8 + 1.3 log2 N by default, at most
// BspTree::kMaxDepth - 2); references <= kDuplicationBudget (3) N; a leaf holds more
// than kFallbackLeafRefs (64) references only where (a) no plane inside its cell sends
// fewer references than it holds to both children (their bounds within the cell
// share a point: coincident triangles, or many meeting at one vertex), (b) the depth
// limit ended the branch, or (c) a separating plane would have exceeded the
// duplication budget (long thin triangles crossing many cells; counted in
// BspBuildStats::budget_limited_leaves). The work is O(N log N) (bsp_builder_sah_test).
//
// Layout: see bsp_node.h. nodes[0] is the root; when the root is split, nodes[1] is
// padding (an empty leaf that no inner node points to) and every child pair starts
// at an even index. Large nodes and subtrees are built in parallel with oneTBB; the
// result is the same for any number of threads. Builds that clip (kMedium, kHigh) of
// 4096 triangles or more run over a copy of the triangles in Morton order
// (bsp_build_order.h): the nodes are those of any input order, and a leaf lists its
// triangles in that spatial order.
#pragma once
#include <cstdint>

#include "accel/bsp_tree.h"
#include "accel/triangle_records.h"

namespace coray {

// How much build time buys traversal speed (the C API's CorayBuildQuality):
//   kLow:    binned SAH, straddling triangles not clipped to the child cells (for
//            geometry rebuilt often: dynamic meshes, top levels);
//   kMedium: binned SAH with perfect splits (straddling triangles clipped to the
//            split plane), the default;
//   kHigh:   the exact O(N log N) event sweep with perfect splits at every node (for
//            static scenes).
// Handing the small nodes of kMedium to the exact sweep was measured (build_bench,
// bunny, below 64 and 1024 references): slower to build, no faster to trace.
enum class BuildQuality : uint8_t { kLow = 0, kMedium = 1, kHigh = 2 };

struct BspBuildSettings {
  BuildQuality quality = BuildQuality::kMedium;
  float traversal_cost = 1.0f;      // cost of one inner-node step
  float intersection_cost = 1.5f;   // cost of one primitive test
  float empty_bonus = 0.8f;         // cost factor when a child is empty (Wald & Havran)
  uint32_t max_depth = 0;           // 0: 8 + 1.3 log2(N), at most BspTree::kMaxDepth - 2
  uint32_t max_leaf_size = 0;       // 0: no forced leaf size limit beyond the SAH
  bool clip_triangles = true;       // perfect splits (clip the triangle to the cell)
};

struct BspBuildStats {
  double seconds;            // wall time of the build
  uint64_t node_count;       // nodes in the tree, the padding node excluded
  uint64_t leaf_count;
  uint64_t empty_leaf_count;
  uint64_t ref_count;        // prim_refs.size()
  uint32_t depth;            // deepest leaf (root = 0)
  // Work counter (an addition to the agreed interface): events swept, classified
  // and generated over the whole build, for checking the O(N log N) behaviour.
  uint64_t event_work = 0;
  // Leaves of more than 64 references that the duplication budget kept from a split
  // separating them (the third case of the leaf bound above).
  uint64_t budget_limited_leaves = 0;
};

// Builds a tree over count triangles (v0 v1 v2 each), with its box nodes for single
// rays (bsp_box_node.h). prim_refs hold triangle indices. Triangles with a non-finite coordinate are left out of the tree;
// degenerate (zero-area) ones are kept (the mesh builder skips them before).
// Throws std::bad_alloc, or std::length_error when the tree would exceed the node
// format (BspNode::kMaxIndex nodes or references per leaf, 2^32 references).
BspTree build_bsp_triangles(const TriangleVertices* tris, uint32_t count, const BspBuildSettings& settings,
                            BspBuildStats* stats = nullptr);

// Same over boxes, without box nodes (the top level's walk is the binary one);
// prim_refs hold box indices. A box with lo > hi on some axis (an
// empty box) or a non-finite bound is left out of the tree (no reference at all).
BspTree build_bsp_boxes(const Box3* boxes, uint32_t count, const BspBuildSettings& settings,
                        BspBuildStats* stats = nullptr);

}  // namespace coray
