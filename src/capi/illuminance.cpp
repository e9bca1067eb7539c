// coray_illuminance: lux at sensor points, through the renderer's light kernels on
// the device's threads, reading the scene's committed state through a Scene::Reader.
#include <cstddef>
#include <stdexcept>

#include "capi/api_call.h"
#include "capi/desc_convert.h"
#include "capi/scene.h"
#include "render/renderer.h"

using namespace coray;

extern "C" CORAY_API CorayStatus coray_illuminance(CorayScene scene, const float* points, const float* normals,
                                                   size_t count, float* out_lux,
                                                   const CorayIlluminanceSettings* settings) {
  return api_call("coray_illuminance", [&](CallContext& call) {
    std::shared_ptr<Scene> owner = call.get_shared<Scene>(scene, "scene");
    uint32_t seed = 0;
    uint64_t first_index = 0;
    if (settings) {
      require_struct_size(settings->struct_size, "settings", "CorayIlluminanceSettings",
                          sizeof(CorayIlluminanceSettings));
      seed = settings->seed;
      // Appended: read only within the caller's struct_size.
      if (settings->struct_size >= offsetof(CorayIlluminanceSettings, first_index) + sizeof(uint64_t))
        first_index = settings->first_index;
    }
    if (count > 0) {
      require_pointer(points, "points");
      require_pointer(normals, "normals");
      require_pointer(out_lux, "out_lux");
    }
    Scene::Reader reader(*owner);
    RenderOptions options;
    options.kernels = &owner->device().kernels();
    try {
      owner->device().arena().execute(
          [&] { illuminance_at(reader.render_scene(), points, normals, count, seed, out_lux, options, first_index);
          });
    } catch (const std::invalid_argument& e) {
      fail(CORAY_ERROR_INVALID_ARGUMENT, "%s", e.what());
    }
  });
}
