#include "accel/bsp_box_nodes.h"

#include <limits>
#include <vector>

namespace coray {
namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;
// Subtrees of at most this many non-empty leaves stay binary (walked by the binary
// steps below a box node's child). Measured on the bunny's incoherent rays against the
// binary walk alone (paired runs): all in box nodes 0.74x the time at +19.5 bytes a
// triangle, 4 leaves 0.76x at +5.8, 6 leaves 0.79x at +4.6, 8 leaves 0.83x at +2.8.
// 6 keeps the mesh within Embree's bytes a triangle with a margin.
constexpr uint32_t kBinaryBelow = 6;

// A kd node after the chain of empty cuts below it, with the box that chain leaves
// of its cell; node = kNone where everything below is empty.
struct Sub {
  uint32_t node = kNone;
  Box3 box;
};

bool is_empty_leaf(const BspNode& n) { return n.word == BspNode::kLeafTag; }

Sub skip_empty_cuts(const BspNode* nodes, uint32_t node, Box3 box) {
  for (;;) {
    const BspNode& n = nodes[node];
    if (n.is_leaf()) return n.leaf_count() ? Sub{node, box} : Sub{};
    const uint32_t left = n.left_child(), axis = n.axis();
    const bool left_empty = is_empty_leaf(nodes[left]), right_empty = is_empty_leaf(nodes[left + 1]);
    if (left_empty && right_empty) return Sub{};
    if (!left_empty && !right_empty) return Sub{node, box};
    if (left_empty) {
      box.lo[axis] = n.split() > box.lo[axis] ? n.split() : box.lo[axis];
      node = left + 1;
    } else {
      box.hi[axis] = n.split() < box.hi[axis] ? n.split() : box.hi[axis];
      node = left;
    }
  }
}

// Appends to kids the two children of split s (both have content), each after its
// empty cuts.
void add_split_children(const BspNode* nodes, const Sub& s, Sub* kids, int& count) {
  const BspNode& n = nodes[s.node];
  const uint32_t axis = n.axis();
  Box3 left = s.box, right = s.box;
  left.hi[axis] = n.split() < left.hi[axis] ? n.split() : left.hi[axis];
  right.lo[axis] = n.split() > right.lo[axis] ? n.split() : right.lo[axis];
  for (const Sub& c : {skip_empty_cuts(nodes, n.left_child(), left), skip_empty_cuts(nodes, n.left_child() + 1, right)})
    if (c.node != kNone) kids[count++] = c;
}

// Non-empty leaves below each node.
uint32_t count_leaves(const BspNode* nodes, uint32_t node, std::vector<uint32_t>& leaves) {
  const BspNode& n = nodes[node];
  if (n.is_leaf()) return leaves[node] = n.leaf_count() ? 1u : 0u;
  return leaves[node] = count_leaves(nodes, n.left_child(), leaves) + count_leaves(nodes, n.left_child() + 1, leaves);
}

struct Builder {
  const BspNode* nodes;
  std::vector<uint32_t> leaves;  // count_leaves
  AlignedVector<BspBoxNode>& out;

  // A child as it is stored: a kd leaf, a binary subtree, or a box node to build.
  bool stays(const Sub& s) const { return nodes[s.node].is_leaf() || leaves[s.node] <= kBinaryBelow; }
  uint32_t code(const Sub& s) const {
    return nodes[s.node].is_leaf() ? (s.node | BspBoxNode::kLeafBit) : (s.node | BspBoxNode::kBinaryBit);
  }

  uint32_t build(const Sub& s) {
    const uint32_t index = uint32_t(out.size());
    out.emplace_back();
    Sub kids[4];
    int count = 0;
    if (s.node != kNone && stays(s)) {
      kids[count++] = s;  // a small tree: one child
    } else if (s.node != kNone) {
      Sub two[2];
      int n2 = 0;
      add_split_children(nodes, s, two, n2);
      for (int i = 0; i < n2; ++i) {
        if (stays(two[i]))
          kids[count++] = two[i];
        else
          add_split_children(nodes, two[i], kids, count);  // its two children take its place
      }
    }
    BspBoxNode b{};
    constexpr float inf = std::numeric_limits<float>::infinity();
    for (int c = 0; c < 4; ++c) {
      for (int a = 0; a < 3; ++a) {
        b.lo[a][c] = c < count ? kids[c].box.lo[a] : inf;  // unused: an empty box no ray meets
        b.hi[a][c] = c < count ? kids[c].box.hi[a] : -inf;
      }
      b.child[c] = c < count && stays(kids[c]) ? code(kids[c]) : 0u;
    }
    out[index] = b;
    for (int c = 0; c < count; ++c)
      if (!stays(kids[c])) {
        const uint32_t sub = build(kids[c]);
        out[index].child[c] = sub;
      }
    return index;
  }
};

}  // namespace

void build_box_nodes(BspTree& tree) {
  tree.box_nodes.clear();
  if (tree.nodes.empty()) return;
  Builder b{tree.nodes.data(), std::vector<uint32_t>(tree.nodes.size()), tree.box_nodes};
  count_leaves(b.nodes, 0, b.leaves);
  b.build(skip_empty_cuts(tree.nodes.data(), 0, tree.bounds));
}

}  // namespace coray
