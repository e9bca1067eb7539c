#include "capi/light.h"

#include <cstring>

#include "capi/api_call.h"
#include "image/file_read.h"
#include "capi/desc_convert.h"
#include "io/ies_file.h"

namespace coray {

LightParams light_params_from_c(const CorayLightDesc* desc, LightType default_type,
                                const std::shared_ptr<const Photometry>& photometry) {
  LightParams params = default_light(default_type);
  if (desc) {
    require_struct_size(desc->struct_size, "desc", "CorayLightDesc", sizeof(CorayLightDesc));
    params = light_params_from_desc(*desc);
  }
  if (params.type == LightType::kGoniometric) params.photometry = photometry;
  const std::string problem = check_light(params);
  if (!problem.empty()) fail(CORAY_ERROR_INVALID_ARGUMENT, "%s", problem.c_str());
  return params;
}

}  // namespace coray

using namespace coray;

extern "C" CORAY_API void coray_light_desc_init(CorayLightType type, CorayLightDesc* desc) {
  init_desc_within_caller_size(desc, [type](CorayLightDesc& d) {
    // A type outside the enum gets the common defaults (create/set report it).
    const bool known = uint32_t(type) < kLightTypeCount;
    light_desc_from_params(known ? default_light(LightType(type)) : LightParams{}, &d);
    // Copied as bytes: an unknown type (even a negative one) is reported by create/set.
    std::memcpy(&d.type, &type, sizeof d.type);
  });
}

extern "C" CORAY_API CorayStatus coray_light_create(CorayDevice device, const CorayLightDesc* desc,
                                                    CorayLight* out_light) {
  return api_call("coray_light_create", [&](CallContext& call) {
    call.get<Device>(device, "device");
    require_pointer(out_light, "out_light");
    LightParams params = light_params_from_c(desc);
    auto light = std::make_shared<Light>(call.get_shared<Device>(device, "device"), params);
    *out_light = static_cast<CorayLight>(handle_create(std::move(light)));
  });
}

namespace {

// The shared part of the two IES constructors: `read` gives the parsed profile.
template <typename ReadProfile>
CorayStatus create_ies_light(const char* function, CorayDevice device, const CorayLightDesc* desc,
                             CorayLight* out_light, const ReadProfile& read) {
  return api_call(function, [&](CallContext& call) {
    Device& d = call.get<Device>(device, "device");
    require_pointer(out_light, "out_light");
    if (desc) {
      require_struct_size(desc->struct_size, "desc", "CorayLightDesc", sizeof(CorayLightDesc));
      if (desc->type != CORAY_LIGHT_GONIOMETRIC)
        fail(CORAY_ERROR_INVALID_ARGUMENT, "desc->type = %d: an IES file makes a goniometric light (type %d)",
             int(desc->type), int(CORAY_LIGHT_GONIOMETRIC));
    }
    std::shared_ptr<const Photometry> photometry;
    try {
      const ReadLimitsScope limits(d.read_limits());  // the files read (the IES file, its TILT file)
      photometry = ies_photometry(read());
    } catch (const SceneFileError& e) {
      fail(e.kind() == SceneFileError::Kind::kIo ? CORAY_ERROR_IO : CORAY_ERROR_PARSE, "%s", e.what());
    }
    LightParams params = light_params_from_c(desc, LightType::kGoniometric, photometry);
    auto light = std::make_shared<Light>(call.get_shared<Device>(device, "device"), params);
    *out_light = static_cast<CorayLight>(handle_create(std::move(light)));
  });
}

}  // namespace

extern "C" CORAY_API CorayStatus coray_light_create_from_ies(CorayDevice device, const char* path,
                                                             const CorayLightDesc* desc, CorayLight* out_light) {
  return create_ies_light("coray_light_create_from_ies", device, desc, out_light, [&] {
    require_pointer(path, "path");
    return read_ies_file(path);
  });
}

extern "C" CORAY_API CorayStatus coray_light_create_from_ies_data(CorayDevice device, const void* data, size_t size,
                                                                  const char* name, const CorayLightDesc* desc,
                                                                  CorayLight* out_light) {
  return create_ies_light("coray_light_create_from_ies_data", device, desc, out_light, [&] {
    if (!data && size > 0) fail(CORAY_ERROR_INVALID_ARGUMENT, "data is NULL with size = %zu", size);
    return parse_ies(std::string(data ? static_cast<const char*>(data) : "", size), name ? name : "ies data");
  });
}

extern "C" CORAY_API CorayStatus coray_light_get_flux(CorayLight light, double* out_lumens) {
  return api_call("coray_light_get_flux", [&](CallContext& call) {
    Light& l = call.get<Light>(light, "light");
    require_pointer(out_lumens, "out_lumens");
    const double flux = light_flux_lumens(l.get());
    if (flux < 0.0) fail(CORAY_ERROR_INVALID_OPERATION, "a parallel light has no finite luminous flux");
    *out_lumens = flux;
  });
}

extern "C" CORAY_API CorayStatus coray_light_set(CorayLight light, const CorayLightDesc* desc) {
  return api_call("coray_light_set", [&](CallContext& call) {
    Light& l = call.get<Light>(light, "light");
    require_pointer(desc, "desc");
    l.set(light_params_from_c(desc, LightType::kOmni, l.photometry()));
  });
}

extern "C" CORAY_API CorayStatus coray_light_get(CorayLight light, CorayLightDesc* desc) {
  return api_call("coray_light_get", [&](CallContext& call) {
    Light& l = call.get<Light>(light, "light");
    require_pointer(desc, "desc");
    require_struct_size(desc->struct_size, "desc", "CorayLightDesc", sizeof(CorayLightDesc));
    light_desc_from_params(l.get(), desc);
  });
}
