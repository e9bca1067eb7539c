// Box nodes for single rays: the kd-tree's cells with its empty cuts folded into
// boxes, four children a node.
//
// Two thirds of a kd-tree's inner nodes are empty cuts (one child an empty leaf, the
// plane at the references' bounds): a single ray spends most of its node steps on
// them. A chain of empty cuts above a cell only shrinks that cell to a box, so here a
// node holds, for up to four children (the two children of a non-empty split and,
// where they are splits themselves, theirs), the box each child's chain of empty cuts
// leaves, and the child: another box node, one of the kd-tree's non-empty leaves (its
// box is its kd cell), or a small binary subtree (at most kBinaryBelow non-empty
// leaves, bsp_box_nodes.cpp), which the ray walks by the kd-tree's own steps: the
// bottom levels, where most nodes are, stay binary, so that box nodes cost about 4-5
// bytes a triangle instead of about 19. The boxes are subsets of disjoint kd cells, so
// a ray meets them in the kd-tree's front-to-back order, and the closest hit ends
// traversal as there.
#pragma once
#include <cstdint>

namespace coray {

struct alignas(64) BspBoxNode {
  float lo[3][4];      // [axis][child]; an unused child has lo = +inf, hi = -inf
  float hi[3][4];
  uint32_t child[4];   // kLeafBit: the kd-tree's leaf node index; kBinaryBit: the
                       // kd-tree's inner node index; else a box node index
  uint32_t pad[4];

  static constexpr uint32_t kLeafBit = 0x80000000u;
  static constexpr uint32_t kBinaryBit = 0x40000000u;  // node indices are < 2^30
};
static_assert(sizeof(BspBoxNode) == 128, "BspBoxNode must be two cache lines");

}  // namespace coray
