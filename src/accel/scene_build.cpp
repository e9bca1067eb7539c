// SceneAccel (the top level) from instances (see scene_build.h).
#include "accel/scene_build.h"

#include <cstring>
#include <stdexcept>
#include <unordered_set>
#include <vector>

#include "accel/bsp_builder_sah.h"
#include "math/affine.h"
#include "math/box.h"

namespace coray {

std::unique_ptr<SceneAccel> build_scene_accel(const InstanceInput* instances, std::size_t count, bool robust,
                                              const BspBuildSettings& top_settings) {
  auto scene = std::make_unique<SceneAccel>();
  scene->robust = robust;
  scene->instances.resize(count);
  std::vector<Box3> boxes(count);
  std::unordered_set<const MeshAccel*> seen;
  for (std::size_t i = 0; i < count; ++i) {
    const InstanceInput& in = instances[i];
    InstanceRecord& rec = scene->instances[i];
    std::memcpy(rec.world_from_object, in.world_from_object, sizeof rec.world_from_object);
    if (!invert_affine(in.world_from_object, rec.object_from_world, nullptr)) {
      // The caller validated the transform; keep the record defined anyway.
      identity_affine(rec.object_from_world);
    }
    cofactor_matrix(in.world_from_object, rec.normal_to_world);
    rec.identity = is_identity_affine(in.world_from_object) ? 1u : 0u;
    rec.mesh = in.mesh.get();
    rec.instance_id = in.instance_id;
    rec.geometry_id = in.geometry_id;
    rec.transparent = in.transparent ? 1u : 0u;
    scene->any_transparent = scene->any_transparent || in.transparent;
    if (in.mesh && seen.insert(in.mesh.get()).second) {
      scene->mesh_owners.push_back(in.mesh);
      if (!robust) in.mesh->projection_records();  // the projection test reads them
    }
    const bool empty = !in.mesh || in.mesh->tree.empty();
    rec.world_bounds = empty ? Box3{{0, 0, 0}, {0, 0, 0}}
                     : rec.identity ? in.mesh->tree.bounds
                                    : transform_box(in.world_from_object, in.mesh->tree.bounds);
    // An empty box (lo > hi) is left out of the tree by build_bsp_boxes().
    boxes[i] = empty ? empty_box() : rec.world_bounds;
  }
  if (count > 0xffffffffu) throw std::length_error("coray: too many instances");
  scene->top = build_bsp_boxes(boxes.data(), uint32_t(count), top_settings);
  scene->bounds = scene->top.bounds;
  return scene;
}

}  // namespace coray
