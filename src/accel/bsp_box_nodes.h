// Builds a kd-tree's box nodes (bsp_box_node.h) from its binary nodes.
#pragma once
#include "accel/bsp_tree.h"

namespace coray {

// Fills tree.box_nodes from tree.nodes and tree.bounds: at least one node whenever
// tree.nodes is not empty (a tree without content gets one with no children). Throws
// std::bad_alloc.
void build_box_nodes(BspTree& tree);

}  // namespace coray
