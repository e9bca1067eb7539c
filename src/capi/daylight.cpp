// Daylight through the C API: coray_daylight_compute, coray_light_create_sun and
// coray_scene_set_sky over light/daylight.h.
#include <algorithm>
#include <cstring>

#include "capi/api_call.h"
#include "capi/desc_convert.h"
#include "capi/light.h"
#include "capi/scene.h"
#include "light/daylight.h"

using namespace coray;

namespace {

// desc (a caller's older, smaller struct gets the defaults beyond it) as DaylightParams;
// throws ApiFailure naming the bad field.
DaylightParams daylight_params_from_c(const CorayDaylightDesc* desc) {
  require_pointer(desc, "desc");
  require_struct_size(desc->struct_size, "desc", "CorayDaylightDesc", sizeof(CorayDaylightDesc));
  CorayDaylightDesc d{};
  coray_daylight_desc_init(&d);
  std::memcpy(&d, desc, std::min<std::size_t>(desc->struct_size, sizeof d));
  DaylightParams p;
  SunPositionInput& w = p.when;
  w.year = d.year, w.month = d.month, w.day = d.day, w.hour = d.hour, w.minute = d.minute, w.second = d.second;
  w.timezone_hours = d.timezone_hours;
  w.latitude = d.latitude, w.longitude = d.longitude, w.elevation_m = d.elevation_m;
  w.pressure_mbar = d.pressure_mbar, w.temperature_c = d.temperature_c;
  p.turbidity = d.turbidity;
  p.ground_albedo = d.ground_albedo;
  std::memcpy(p.up, d.up, sizeof p.up);
  std::memcpy(p.north, d.north, sizeof p.north);
  // Sizes above INT_MAX fail the range check as they should.
  p.sky_width = int(std::min<uint32_t>(d.sky_width, 1u << 30));
  p.sky_height = int(std::min<uint32_t>(d.sky_height, 1u << 30));
  p.sky_samples = d.sky_samples;
  p.sun_angular_radius_degrees = d.sun_angular_radius_degrees;
  p.sun_limb_darkening = d.sun_limb_darkening;
  if (std::string problem = check_daylight(p); !problem.empty())
    fail(CORAY_ERROR_INVALID_ARGUMENT, "desc: %s", problem.c_str());
  return p;
}

}  // namespace

extern "C" CORAY_API void coray_daylight_desc_init(CorayDaylightDesc* desc) {
  init_desc_within_caller_size(desc, [](CorayDaylightDesc& d) {
    const DaylightParams p;
    d.year = p.when.year, d.month = p.when.month, d.day = p.when.day;
    d.hour = p.when.hour, d.minute = p.when.minute, d.second = p.when.second;
    d.timezone_hours = p.when.timezone_hours;
    d.latitude = p.when.latitude, d.longitude = p.when.longitude, d.elevation_m = p.when.elevation_m;
    d.pressure_mbar = p.when.pressure_mbar, d.temperature_c = p.when.temperature_c;
    d.turbidity = p.turbidity;
    d.ground_albedo = p.ground_albedo;
    std::memcpy(d.up, p.up, sizeof d.up);
    std::memcpy(d.north, p.north, sizeof d.north);
    d.sky_width = uint32_t(p.sky_width), d.sky_height = uint32_t(p.sky_height);
    d.sky_samples = p.sky_samples;
    d.sun_angular_radius_degrees = p.sun_angular_radius_degrees;
    d.sun_limb_darkening = p.sun_limb_darkening;
  });
}

extern "C" CORAY_API CorayStatus coray_daylight_compute(const CorayDaylightDesc* desc, CorayDaylightInfo* info) {
  return api_call("coray_daylight_compute", [&](CallContext&) {
    const DaylightParams p = daylight_params_from_c(desc);
    require_pointer(info, "info");
    require_struct_size(info->struct_size, "info", "CorayDaylightInfo", sizeof(CorayDaylightInfo));
    const Daylight d = make_daylight(p);
    CorayDaylightInfo out;
    std::memset(&out, 0, sizeof out);
    out.struct_size = info->struct_size;
    out.zenith_degrees = d.position.zenith;
    out.azimuth_degrees = d.position.azimuth;
    for (int a = 0; a < 3; ++a) out.to_sun[a] = float(d.to_sun[a]);
    out.sun_illuminance_lux = d.sun_normal_lux;
    out.sky_horizontal_lux = d.sky_horizontal_lux;
    std::memcpy(info, &out, std::min<std::size_t>(info->struct_size, sizeof out));
  });
}

extern "C" CORAY_API CorayStatus coray_light_create_sun(CorayDevice device, const CorayDaylightDesc* desc,
                                                        CorayLight* out_light) {
  return api_call("coray_light_create_sun", [&](CallContext& call) {
    call.get<Device>(device, "device");
    require_pointer(out_light, "out_light");
    DaylightParams p = daylight_params_from_c(desc);
    p.sky_width = 8, p.sky_height = 4;  // the sky is not needed: bake the smallest
    const Daylight d = make_daylight(p);
    auto light = std::make_shared<Light>(call.get_shared<Device>(device, "device"), d.sun);
    *out_light = static_cast<CorayLight>(handle_create(std::move(light)));
  });
}

extern "C" CORAY_API CorayStatus coray_scene_set_sky(CorayScene scene, const CorayDaylightDesc* desc) {
  return api_call("coray_scene_set_sky", [&](CallContext& call) {
    Scene& s = call.get<Scene>(scene, "scene");
    const Daylight d = make_daylight(daylight_params_from_c(desc));
    s.set_environment(d.sky);
  });
}
