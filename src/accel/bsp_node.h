// The kd-tree (BSP) node: 8 bytes, as in Wald's thesis. Both children of an inner
// node sit side by side (left at `child_index`, right at `child_index + 1`), and the
// node array is 64-byte aligned with pairs starting at even indices, so a pair never
// straddles a cache line.
//
// This header is shared by the builders and the traversal kernels; it holds plain
// data and constexpr helpers only (no ISA namespace needed).
#pragma once
#include <cstdint>
#include <cstring>

namespace coray {

struct BspNode {
  // bits 0..1: split axis 0/1/2 for an inner node, 3 for a leaf.
  // bits 2..31: inner: index of the left child (right = left + 1);
  //             leaf: number of primitive references.
  uint32_t word;
  // inner: split position (float bits); leaf: offset into BspTree::prim_refs.
  uint32_t payload;

  static constexpr uint32_t kLeafTag = 3u;
  static constexpr uint32_t kMaxIndex = (1u << 30) - 1u;

  bool is_leaf() const { return (word & 3u) == kLeafTag; }
  uint32_t axis() const { return word & 3u; }
  uint32_t left_child() const { return word >> 2; }
  uint32_t right_child() const { return (word >> 2) + 1u; }
  uint32_t leaf_count() const { return word >> 2; }
  uint32_t leaf_offset() const { return payload; }
  float split() const {
    float f;
    std::memcpy(&f, &payload, sizeof f);
    return f;
  }

  static BspNode make_inner(uint32_t axis, float split, uint32_t left_child_index) {
    BspNode n;
    n.word = (left_child_index << 2) | axis;
    std::memcpy(&n.payload, &split, sizeof split);
    return n;
  }
  static BspNode make_leaf(uint32_t count, uint32_t offset) {
    BspNode n;
    n.word = (count << 2) | kLeafTag;
    n.payload = offset;
    return n;
  }
};
static_assert(sizeof(BspNode) == 8, "BspNode must be 8 bytes");

}  // namespace coray
