// The triangles of a kd-tree build in spatial (Morton) order (internal to accel/).
//
// The builds that clip straddling triangles read each one's vertices at every level
// it straddles a split plane, through its reference. In the input's order those reads
// land anywhere in the triangle array, mostly in memory rather than in cache (the
// largest stall of a medium build); in Morton order the references of a node point
// into a few nearby stretches of it. The build runs over a reordered copy and maps
// its leaves' references back to input triangles. Split choices do not depend on the
// order of the references, so the nodes are those the input's order gives; a leaf
// lists its triangles in the spatial order (a tie between two triangles hit at the
// same distance goes to the first in this order).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "accel/bsp_build_parts.h"

namespace coray::bsp_build {

struct SpatialOrder {
  std::unique_ptr<TriangleVertices[]> tris;  // the referenced triangles, in Morton order
  std::unique_ptr<uint32_t[]> input_index;   // input_index[i]: the input triangle of tris[i]
};

// Reorders the root's references (refs: each the bounds of input triangle `prim` of
// `tris`, all within `bounds`) by the Morton code of their boxes' centres, stable for
// equal codes; their prim fields become indices into the returned copy.
SpatialOrder spatial_order(const TriangleVertices* tris, std::vector<Ref>& refs, const Box3& bounds);

// Maps the references of a tree built over order.tris back to input triangles.
void restore_input_order(const SpatialOrder& order, std::vector<uint32_t>& refs);

}  // namespace coray::bsp_build
