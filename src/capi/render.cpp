// coray_render: settings and handles checked, then render_frame() on the device's
// threads, reading the scene's committed state through a Scene::Reader for the whole
// render (a commit meanwhile waits for it) and holding the framebuffer exclusively.
#include <stdexcept>
#include <thread>

#include "capi/api_call.h"
#include "capi/camera.h"
#include "capi/desc_convert.h"
#include "capi/framebuffer.h"
#include "capi/scene.h"
#include "render/renderer.h"

using namespace coray;

extern "C" CORAY_API void coray_render_settings_init(CorayRenderSettings* settings) {
  init_desc_within_caller_size(settings, [](CorayRenderSettings& s) {
    render_settings_from_params(RenderParams{}, &s);
  });
}

namespace {

RenderParams render_params_from_c(const CorayRenderSettings* settings) {
  if (!settings) return RenderParams{};
  require_struct_size(settings->struct_size, "settings", "CorayRenderSettings", sizeof(CorayRenderSettings));
  RenderParams params = render_params_from_settings(*settings);
  const std::string problem = check_render_params(params);
  if (!problem.empty()) fail(CORAY_ERROR_INVALID_ARGUMENT, "%s", problem.c_str());
  return params;
}

// Runs render_frame on the device's threads, with `progress` called only from the
// calling thread, as coray.h promises. task_arena::execute normally runs the functor
// on the calling thread; when every slot of the device's arena is taken (say, another
// render on the device), it runs it on one of the arena's workers instead. Then the
// render is redone here in an arena of its own, which the calling thread always joins.
RenderStats render_on_device(Device& device, const RenderScene& scene, const CameraParams& camera,
                             const RenderParams& params, Framebuffer& framebuffer, const RenderProgress& progress,
                             LuminanceBlocks* luminance_blocks) {
  RenderOptions options;
  options.kernels = &device.kernels();
  options.luminance_blocks = luminance_blocks;
  const std::thread::id caller = std::this_thread::get_id();
  RenderStats stats;
  bool ran = false;
  device.arena().execute([&] {
    if (std::this_thread::get_id() != caller) return;
    ran = true;
    stats = render_frame(scene, camera, params, framebuffer, options, progress);
  });
  if (!ran) {
    tbb::task_arena own(device.threads());
    own.execute([&] { stats = render_frame(scene, camera, params, framebuffer, options, progress); });
  }
  return stats;
}

}  // namespace

extern "C" CORAY_API CorayStatus coray_render(CorayScene scene, CorayCamera camera, CorayFramebuffer framebuffer,
                                              const CorayRenderSettings* settings, CorayProgressCallback progress,
                                              void* user_data, CorayRenderStats* stats) {
  return api_call("coray_render", [&](CallContext& call) {
    // Owning references: a render is long, and the caller may release its handles
    // from another thread meanwhile.
    std::shared_ptr<Scene> scene_owner = call.get_shared<Scene>(scene, "scene");
    std::shared_ptr<Camera> camera_owner = call.get_shared<Camera>(camera, "camera");
    std::shared_ptr<FramebufferObject> fb_owner = call.get_shared<FramebufferObject>(framebuffer, "framebuffer");
    Scene& s = *scene_owner;
    Camera& c = *camera_owner;
    FramebufferObject& f = *fb_owner;
    if (&c.device() != &s.device()) fail(CORAY_ERROR_INVALID_ARGUMENT, "camera belongs to another device than the scene");
    if (&f.device() != &s.device())
      fail(CORAY_ERROR_INVALID_ARGUMENT, "framebuffer belongs to another device than the scene");
    if (stats) require_struct_size(stats->struct_size, "stats", "CorayRenderStats", sizeof(CorayRenderStats));
    const RenderParams params = render_params_from_c(settings);
    const CameraParams camera_params = c.get();

    float last_fraction = -1.0f;
    RenderProgress relay;
    if (progress) {
      relay = [&](float fraction) {
        last_fraction = fraction;
        return progress(user_data, fraction) == 0;
      };
    }
    Scene::Reader reader(s);
    Scene::RenderingOnThisThread rendering(s);  // a commit from the callback would wait for itself
    FramebufferObject::Writer writer(f);
    RenderStats result;
    try {
      result = render_on_device(s.device(), reader.render_scene(), camera_params, params, f.framebuffer(), relay,
                                f.begin_render());
      f.end_render(true);
    } catch (const RenderCancelled& e) {
      fail(CORAY_ERROR_CANCELLED, "%s", e.what());
    } catch (const std::invalid_argument& e) {
      fail(CORAY_ERROR_INVALID_ARGUMENT, "%s", e.what());
    }
    // The promised final call, should the renderer's last report be short of 1.
    if (progress && last_fraction < 1.0f) progress(user_data, 1.0f);
    if (stats) render_stats_to_c(result, stats);
  });
}
