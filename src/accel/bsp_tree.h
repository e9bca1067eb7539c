// A built kd-tree: nodes, the primitive references of the leaves and the bounds.
// Built by bsp_builder_sah.cpp, read by the traversal kernels (traverse_*.h).
#pragma once
#include <cstdint>
#include <vector>

#include "accel/aligned_vector.h"
#include "accel/bsp_box_node.h"
#include "accel/bsp_node.h"
#include "math/box3.h"

namespace coray {

struct BspTree {
  AlignedVector<BspNode> nodes;    // nodes[0] is the root (a leaf for an empty tree)
  std::vector<uint32_t> prim_refs;  // leaf payloads index this array
  AlignedVector<BspBoxNode> box_nodes;  // meshes: the single rays' view (bsp_box_node.h)
  Box3 bounds{{0, 0, 0}, {0, 0, 0}};
  uint32_t depth = 0;               // deepest leaf; traversal stacks are kMaxDepth deep
  uint32_t leaf_count = 0;
  uint32_t empty_leaf_count = 0;

  static constexpr uint32_t kMaxDepth = 64;

  bool empty() const { return prim_refs.empty(); }
  std::size_t byte_size() const {
    return nodes.size() * sizeof(BspNode) + prim_refs.size() * sizeof(uint32_t) +
           box_nodes.size() * sizeof(BspBoxNode);
  }
};

}  // namespace coray
