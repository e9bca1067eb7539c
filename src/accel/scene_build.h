// SceneAccel (the top level) from instances of committed meshes.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>

#include "accel/bsp_builder_sah.h"
#include "accel/scene_accel.h"

namespace coray {

struct InstanceInput {
  float world_from_object[12];                 // validated invertible by the caller
  std::shared_ptr<const MeshAccel> mesh;       // committed mesh
  uint32_t instance_id; uint32_t geometry_id; bool transparent;
};

// Fills instances (inverse, cofactor normal matrix, world bounds, identity flag),
// the top-level tree over the instances' world bounds (prim_refs index
// `instances`), mesh_owners (each distinct mesh once, in order of first use),
// bounds (of the non-empty instances), robust and any_transparent. Instances whose
// mesh is empty (or null) are kept in `instances`, with zero world bounds, but not
// put in the tree. top_settings build the top-level tree (the C API passes the scene's
// build quality, or BuildQuality::kLow under CORAY_SCENE_DYNAMIC).
// World bounds: the 8 corners of the mesh tree's bounds, transformed and rounded
// outward (see transform_box() in math/affine.h). Identity: exactly the identity.
// Throws std::bad_alloc / std::length_error (see bsp_builder_sah.h).
std::unique_ptr<SceneAccel> build_scene_accel(const InstanceInput* instances, std::size_t count, bool robust,
                                              const BspBuildSettings& top_settings = {});

}  // namespace coray
