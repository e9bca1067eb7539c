#include "capi/camera.h"

#include "capi/api_call.h"
#include "capi/desc_convert.h"

namespace coray {

CameraParams camera_params_from_c(const CorayCameraDesc* desc) {
  if (!desc) return CameraParams{};
  require_struct_size(desc->struct_size, "desc", "CorayCameraDesc", sizeof(CorayCameraDesc));
  CameraParams params = camera_params_from_desc(*desc);
  const std::string problem = check_camera(params);
  if (!problem.empty()) fail(CORAY_ERROR_INVALID_ARGUMENT, "%s", problem.c_str());
  return params;
}

}  // namespace coray

using namespace coray;

extern "C" CORAY_API void coray_camera_desc_init(CorayCameraDesc* desc) {
  init_desc_within_caller_size(desc, [](CorayCameraDesc& d) { camera_desc_from_params(CameraParams{}, &d); });
}

extern "C" CORAY_API CorayStatus coray_camera_create(CorayDevice device, const CorayCameraDesc* desc,
                                                     CorayCamera* out_camera) {
  return api_call("coray_camera_create", [&](CallContext& call) {
    call.get<Device>(device, "device");
    require_pointer(out_camera, "out_camera");
    CameraParams params = camera_params_from_c(desc);
    auto camera = std::make_shared<Camera>(call.get_shared<Device>(device, "device"), params);
    *out_camera = static_cast<CorayCamera>(handle_create(std::move(camera)));
  });
}

extern "C" CORAY_API CorayStatus coray_camera_set(CorayCamera camera, const CorayCameraDesc* desc) {
  return api_call("coray_camera_set", [&](CallContext& call) {
    Camera& c = call.get<Camera>(camera, "camera");
    require_pointer(desc, "desc");
    c.set(camera_params_from_c(desc));
  });
}

extern "C" CORAY_API CorayStatus coray_camera_get(CorayCamera camera, CorayCameraDesc* desc) {
  return api_call("coray_camera_get", [&](CallContext& call) {
    Camera& c = call.get<Camera>(camera, "camera");
    require_pointer(desc, "desc");
    require_struct_size(desc->struct_size, "desc", "CorayCameraDesc", sizeof(CorayCameraDesc));
    camera_desc_from_params(c.get(), desc);
  });
}
