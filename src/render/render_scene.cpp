#include "render/render_scene.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace coray {

MaterialParams default_material() { return MaterialParams{}; }

void finalize_render_scene(RenderScene& scene) {
  if (!scene.accel) throw std::invalid_argument("render scene: no acceleration data");
  if (scene.materials.empty()) scene.materials.push_back(default_material());
  if (scene.instance_material.size() != scene.accel->instances.size())
    throw std::invalid_argument("render scene: " + std::to_string(scene.instance_material.size()) +
                                " instance materials for " + std::to_string(scene.accel->instances.size()) +
                                " instances");
  for (std::size_t i = 0; i < scene.instance_material.size(); ++i)
    if (scene.instance_material[i] >= scene.materials.size())
      throw std::invalid_argument("render scene: instance " + std::to_string(i) + " has material " +
                                  std::to_string(scene.instance_material[i]) + " of " +
                                  std::to_string(scene.materials.size()));
  uint32_t features = 0;
  // Only materials some instance uses decide the features (a scene pays for what it shows).
  std::vector<bool> used(scene.materials.size(), false);
  for (uint32_t m : scene.instance_material) used[m] = true;
  for (std::size_t i = 0; i < scene.materials.size(); ++i) {
    finalize_material(scene.materials[i]);
    if (!used[i]) continue;
    const MaterialParams& m = scene.materials[i];
    if (m.type == MaterialType::kTabulated) {
      if (!m.brdf) throw std::invalid_argument("render scene: material " + std::to_string(i) + " has no BRDF table");
      features |= kFeatureTabulated;
      if (m.brdf->kind() == BrdfTableKind::kAnisotropic) features |= kFeatureAnisotropic;
    }
    if (m.diffuse_texture >= 0) {
      if (std::size_t(m.diffuse_texture) >= scene.textures.size() || !scene.textures[m.diffuse_texture])
        throw std::invalid_argument("render scene: material " + std::to_string(i) + " uses texture " +
                                    std::to_string(m.diffuse_texture) + " of " +
                                    std::to_string(scene.textures.size()));
      features |= kFeatureTextures;
    }
    if (material_is_transparent(m)) features |= kFeatureTransparency;
    if (m.type == MaterialType::kMirror) features |= kFeatureMirror;
    if (m.type == MaterialType::kDielectric) features |= kFeatureMirror | kFeatureRefraction;
    if (m.type == MaterialType::kPhong && (m.specular[0] > 0 || m.specular[1] > 0 || m.specular[2] > 0))
      features |= kFeatureSpecular;
    if (m.emission[0] > 0 || m.emission[1] > 0 || m.emission[2] > 0) features |= kFeatureEmission;
  }
  for (LightParams& light : scene.lights) {
    finalize_light(light);
    features |= kFeatureOmni << uint32_t(light.type);
    if (light_is_sun_disk(light)) features |= kFeatureSunDisk;
  }
  if (scene.environment && !scene.environment->black()) features |= kFeatureEnvironment;
  scene.features = features;
}

}  // namespace coray
