// MeshAccel from a triangle mesh: skips degenerate triangles, precomputes the
// per-triangle records (triangle_records.h) and builds the mesh's kd-tree.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>

#include "accel/bsp_builder_sah.h"
#include "accel/scene_accel.h"

namespace coray {

struct MeshInput {
  const float* vertices; std::size_t vertex_count; std::size_t vertex_stride_bytes;   // stride >= 12
  const uint32_t* indices; std::size_t triangle_count; std::size_t index_stride_bytes; // stride >= 12
};

// Precondition (checked by the C API before): every index < vertex_count, every
// coordinate finite, triangle_count < 2^32.
// Skips degenerate triangles (a repeated index, zero area, or a normal whose
// precomputed projection data is not finite in float) and counts them; fills
// vertices, primitive_ids (empty when none is skipped), tree, triangle_count, degenerate_count and
// build_seconds (records and tree). Compact triangle i is caller triangle
// primitive_ids[i], with A = v0, B = v1, C = v2 of its index triple; the projection
// record's beta weighs B and gamma weighs C (hit = A + beta (B-A) + gamma (C-A)).
// Throws std::bad_alloc on allocation failure, nothing else.
std::shared_ptr<MeshAccel> build_mesh_accel(const MeshInput& input, const BspBuildSettings& settings = {});

// The projection record of one triangle (Wald's test); false when the triangle is
// degenerate (zero area or a non-finite record). Used by build_mesh_accel().
bool make_projection_triangle(const float a[3], const float b[3], const float c[3], ProjectionTriangle* out);

}  // namespace coray
