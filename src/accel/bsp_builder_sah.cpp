// The kd-tree builds' entry points (see bsp_builder_sah.h): the root's references and
// bounds, the depth limit, and the builder of the quality level (bsp_build_parts.h).
#include "accel/bsp_builder_sah.h"
#include "accel/bsp_box_nodes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "accel/bsp_build_order.h"
#include "accel/bsp_build_parts.h"
#include "math/box.h"

namespace coray {
namespace {

using bsp_build::Ref;

// Primitives per chunk of the parallel pass that gathers the root's references.
constexpr std::size_t kRootChunk = 8192;

// Meshes of at least this many triangles are built in spatial order (bsp_build_order.h);
// smaller ones stay in cache whatever their order.
constexpr std::size_t kSpatialOrderMin = 4096;

// Threads the build may use: the arena's, capped by a tbb::global_control.
int build_threads() {
  return std::min<int>(tbb::this_task_arena::max_concurrency(),
                       int(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
}

BspTree build_tree(const TriangleVertices* tris, const Box3* boxes, uint32_t count, const BspBuildSettings& settings,
                   BspBuildStats* stats, bool box_nodes) {
  const auto t0 = std::chrono::steady_clock::now();
  // The root's references and bounds, in parallel chunks concatenated in order.
  const std::size_t chunks = (std::size_t(count) + kRootChunk - 1) / kRootChunk;
  std::vector<std::vector<Ref>> parts(chunks);
  std::vector<Box3> part_bounds(chunks, empty_box());
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
    const uint32_t begin = uint32_t(c * kRootChunk), end = uint32_t(std::min<std::size_t>(count, (c + 1) * kRootChunk));
    parts[c].reserve(end - begin);
    for (uint32_t i = begin; i < end; ++i) {
      Box3 b;
      if (tris) {
        if (!bsp_build::finite_triangle_bounds(tris[i], b)) continue;
      } else {
        b = boxes[i];
        if (!box_is_valid(b) || !box_is_finite(b)) continue;
      }
      for (int a = 0; a < 3; ++a) {  // finite bounds: plain comparisons, not fmin / fmax calls
        part_bounds[c].lo[a] = b.lo[a] < part_bounds[c].lo[a] ? b.lo[a] : part_bounds[c].lo[a];
        part_bounds[c].hi[a] = b.hi[a] > part_bounds[c].hi[a] ? b.hi[a] : part_bounds[c].hi[a];
      }
      parts[c].push_back(Ref{b, i});
    }
  });
  std::vector<Ref> refs;
  Box3 bounds = empty_box();
  std::size_t total = 0;
  for (const auto& part : parts) total += part.size();
  refs.reserve(total);
  for (std::size_t c = 0; c < chunks; ++c) {
    refs.insert(refs.end(), parts[c].begin(), parts[c].end());
    std::vector<Ref>().swap(parts[c]);
    box_grow(bounds, part_bounds[c]);
  }
  const std::size_t n = refs.size();
  if (n > BspNode::kMaxIndex) throw std::length_error("coray: too many primitives for the kd-tree");

  uint32_t max_depth = settings.max_depth;
  if (max_depth == 0) max_depth = n > 0 ? uint32_t(8.0 + 1.3 * std::log2(double(n))) : 0u;
  max_depth = std::min(max_depth, BspTree::kMaxDepth - 2);
  const bool clip = tris != nullptr && settings.clip_triangles && settings.quality != BuildQuality::kLow;
  // Builds that clip read the triangles of straddling references: in spatial order.
  bsp_build::SpatialOrder order;
  const bool reorder = clip && n >= kSpatialOrderMin;
  if (reorder) order = bsp_build::spatial_order(tris, refs, bounds);
  const bsp_build::Context context{reorder ? order.tris.get() : tris, settings, max_depth, clip,
                                   settings.quality == BuildQuality::kHigh, build_threads() > 1};
  bsp_build::NodeState root;
  root.budget = bsp_build::kDuplicationBudget;
  bsp_build::Output out;
  if (settings.quality == BuildQuality::kHigh)
    bsp_build::build_exact(context, std::move(refs), bounds, root, out, 0);
  else
    bsp_build::build_binned(context, std::move(refs), bounds, root, out, 0);
  const bool root_is_leaf = out.nodes[0].is_leaf();
  if (root_is_leaf) out.nodes.resize(1);
  if (reorder) {
    order.tris.reset();
    bsp_build::restore_input_order(order, out.refs);
  }

  BspTree tree;
  tree.nodes = std::move(out.nodes);
  tree.prim_refs = std::move(out.refs);
  if (n > 0) tree.bounds = bounds;
  tree.depth = out.depth;
  tree.leaf_count = uint32_t(out.leaf_count);
  tree.empty_leaf_count = uint32_t(out.empty_leaf_count);
  if (box_nodes) build_box_nodes(tree);  // single rays walk meshes by box nodes (bsp_box_node.h)
  if (stats) {
    *stats = BspBuildStats{};
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats->node_count = tree.nodes.size() - (root_is_leaf ? 0 : 1);
    stats->leaf_count = out.leaf_count;
    stats->empty_leaf_count = out.empty_leaf_count;
    stats->ref_count = tree.prim_refs.size();
    stats->depth = out.depth;
    stats->event_work = out.event_work;
    stats->budget_limited_leaves = out.budget_limited_leaves;
  }
  return tree;
}

}  // namespace

BspTree build_bsp_triangles(const TriangleVertices* tris, uint32_t count, const BspBuildSettings& settings,
                            BspBuildStats* stats) {
  return build_tree(tris, nullptr, count, settings, stats, true);
}

BspTree build_bsp_boxes(const Box3* boxes, uint32_t count, const BspBuildSettings& settings, BspBuildStats* stats) {
  return build_tree(nullptr, boxes, count, settings, stats, false);
}

}  // namespace coray
