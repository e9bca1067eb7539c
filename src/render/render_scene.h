// RenderScene: what coray_render() needs beyond the ray-query data, built by the C
// API at scene commit next to the SceneAccel and swapped in with it. Plain data, read
// by every ISA's shading kernels; immutable once built.
//
//   materials[0] is the default material (diffuse grey 0.8); instance_material[i] is
//   the material index of SceneAccel::instances[i] (the instance's own material, else
//   its geometry's, else 0). Textures are referenced by index from
//   MaterialParams::diffuse_texture into `textures`.
//   Shading attributes (per-vertex normals and texture coordinates, the caller's
//   index triples) live with the mesh: MeshAccel::shading.
//   Lights are in world space with unit directions and colours normalized to
//   luminance 1 (finalize_render_scene() does that).
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "accel/scene_accel.h"
#include "light/environment.h"
#include "light/lights.h"
#include "material/material.h"
#include "texture/mip_pyramid.h"

namespace coray {

// A texture as a scene snapshot holds it: the pyramid is shared (immutable), so a
// change of wrap mode makes a new resource without copying texels.
struct TextureResource {
  std::shared_ptr<const MipPyramid> pyramid;
  WrapMode wrap_u = WrapMode::kRepeat;
  WrapMode wrap_v = WrapMode::kRepeat;
};

// Which optional stages a scene needs (computed by finalize_render_scene()); a stage
// whose bit is clear is not run at all.
enum RenderFeature : uint32_t {
  kFeatureTextures = 1u << 0,      // some material has a diffuse texture
  kFeatureTransparency = 1u << 1,  // some material has opacity < 1 (or alpha opacity)
  kFeatureMirror = 1u << 2,        // some material reflects ideally (mirror or glass)
  kFeatureRefraction = 1u << 3,    // some material is a dielectric
  kFeatureSpecular = 1u << 4,      // some Phong material has a specular lobe
  kFeatureEmission = 1u << 5,      // some material emits
  kFeatureTabulated = 1u << 6,     // some material has a tabulated BRDF
  kFeatureAnisotropic = 1u << 7,   // ... an anisotropic one (surfaces need tangents)
  kFeatureOmni = 1u << 8,          // light type t has bit kFeatureOmni << t
  kFeatureSpot = 1u << 9,
  kFeatureParallel = 1u << 10,
  kFeatureDirected = 1u << 11,
  kFeatureLinear = 1u << 12,
  kFeatureDisk = 1u << 13,
  kFeatureRectangle = 1u << 14,
  kFeatureGoniometric = 1u << 15,
  kFeatureEnvironment = 1u << 16,  // an HDR environment lights the scene and shows on misses
  kFeatureSunDisk = 1u << 17,      // a parallel light with a disk (angular_radius > 0): sampled
};

struct RenderScene {
  const SceneAccel* accel = nullptr;  // owned by the scene's committed state
  std::vector<MaterialParams> materials;
  std::vector<uint32_t> instance_material;
  std::vector<std::shared_ptr<const TextureResource>> textures;
  std::vector<LightParams> lights;
  std::shared_ptr<const EnvironmentLight> environment;  // null: misses see the background
  uint32_t features = 0;
};

// Finalizes the lights (finalize_light()), clamps nothing, and computes `features`.
// Precondition: every material and light passed check_material()/check_light(),
// instance_material has one valid entry per accel->instances entry. Throws
// std::invalid_argument naming what is inconsistent otherwise.
void finalize_render_scene(RenderScene& scene);

// The default material (materials[0]).
MaterialParams default_material();

}  // namespace coray
