// coray_scene_set_environment: a texture's level 0 as an importance-sampled HDR
// panorama, oriented by an up axis and a rotation about it.
#include <cmath>
#include <cstring>

#include "capi/api_call.h"
#include "capi/desc_convert.h"
#include "capi/scene.h"
#include "capi/texture.h"

using namespace coray;

extern "C" CORAY_API void coray_environment_desc_init(CorayEnvironmentDesc* desc) {
  init_desc_within_caller_size(desc, [](CorayEnvironmentDesc& d) {
    d.scale = 1.0f;
    d.rotation_degrees = 0.0f;
    d.up[1] = 1.0f;
    d.samples = 16;
  });
}

extern "C" CORAY_API CorayStatus coray_scene_set_environment(CorayScene scene, CorayTexture texture,
                                                             const CorayEnvironmentDesc* desc) {
  return api_call("coray_scene_set_environment", [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    if (!texture) {
      s.set_environment(nullptr);
      return;
    }
    Texture& t = call.get<Texture>(texture, "texture");
    if (&t.device() != &s.device()) fail(CORAY_ERROR_INVALID_ARGUMENT, "texture belongs to another device than the scene");
    CorayEnvironmentDesc d{};
    coray_environment_desc_init(&d);
    if (desc) {
      require_struct_size(desc->struct_size, "desc", "CorayEnvironmentDesc", sizeof(CorayEnvironmentDesc));
      std::memcpy(&d, desc, std::min<std::size_t>(desc->struct_size, sizeof d));
      d.struct_size = sizeof d;
    }
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(d.up[i])) fail(CORAY_ERROR_INVALID_ARGUMENT, "desc->up[%d] = %g is not finite", i, double(d.up[i]));
    if (d.up[0] == 0.0f && d.up[1] == 0.0f && d.up[2] == 0.0f) fail(CORAY_ERROR_INVALID_ARGUMENT, "desc->up is (0, 0, 0)");
    if (!std::isfinite(d.rotation_degrees))
      fail(CORAY_ERROR_INVALID_ARGUMENT, "desc->rotation_degrees = %g is not finite", double(d.rotation_degrees));
    EnvironmentParams params;
    params.scale = d.scale;
    params.samples = d.samples;
    environment_rotation(d.up, d.rotation_degrees, params.world_from_env);
    if (std::string problem = check_environment(params); !problem.empty())
      fail(CORAY_ERROR_INVALID_ARGUMENT, "desc: %s", problem.c_str());
    std::shared_ptr<const TextureResource> resource = t.resource();
    const MipPyramid& pyramid = *resource->pyramid;
    std::shared_ptr<const EnvironmentLight> env;
    try {
      env = std::make_shared<const EnvironmentLight>(pyramid.width(0), pyramid.height(0), pyramid.level_texels(0), params);
    } catch (const std::invalid_argument& e) {
      fail(CORAY_ERROR_INVALID_ARGUMENT, "texture: %s", e.what());
    }
    s.set_environment(std::move(env));
  });
}
