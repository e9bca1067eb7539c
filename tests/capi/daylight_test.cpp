// Daylight through the C API: the SPA test vector through coray_daylight_compute, the
// sun's direction in Y-up and Z-up scenes, the sun light's parameters, the sky's
// illuminance on a horizontal sensor against the integral coray_daylight_compute
// reports, the circumsolar glow on the sun's side, night, every argument error, and
// "daylight" in a scene file.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "capi/capi_fixtures.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// NREL SPA's test vector (tests/data/SOURCES.md section 5a).
CorayDaylightDesc golden() {
  CorayDaylightDesc d{};
  coray_daylight_desc_init(&d);
  d.year = 2003, d.month = 10, d.day = 17, d.hour = 12, d.minute = 30, d.second = 30;
  d.timezone_hours = -7;
  d.latitude = 39.742476, d.longitude = -105.1786, d.elevation_m = 1830.14;
  d.pressure_mbar = 820, d.temperature_c = 11;
  return d;
}

CorayDaylightInfo compute(const CorayDaylightDesc& d) {
  CorayDaylightInfo info;
  info.struct_size = sizeof info;
  CHECK_OK(coray_daylight_compute(&d, &info));
  return info;
}

void test_position_and_frames(void**) {
  CorayDaylightDesc d = golden();
  const CorayDaylightInfo y_up = compute(d);
  // delta-T is estimated (64.5 s for 2003 instead of the vector's 67 s): 3e-5 degrees.
  assert_true(std::fabs(y_up.zenith_degrees - 50.111622) < 1e-3);
  assert_true(std::fabs(y_up.azimuth_degrees - 194.340241) < 1e-3);
  const double z = y_up.zenith_degrees * kPi / 180, a = y_up.azimuth_degrees * kPi / 180;
  // Y up, north -Z: east +X, so to_sun = (sin z sin a, cos z, -sin z cos a).
  assert_float_equal(y_up.to_sun[0], std::sin(z) * std::sin(a), 1e-5);
  assert_float_equal(y_up.to_sun[1], std::cos(z), 1e-5);
  assert_float_equal(y_up.to_sun[2], -std::sin(z) * std::cos(a), 1e-5);
  // Z up, north +Y: the sun frame itself.
  d.up[0] = 0, d.up[1] = 0, d.up[2] = 1;
  d.north[0] = 0, d.north[1] = 1, d.north[2] = 0;
  const CorayDaylightInfo z_up = compute(d);
  assert_float_equal(z_up.to_sun[0], std::sin(z) * std::sin(a), 1e-5);
  assert_float_equal(z_up.to_sun[1], std::sin(z) * std::cos(a), 1e-5);
  assert_float_equal(z_up.to_sun[2], std::cos(z), 1e-5);
  // Plausible daylight: tens of klx of sun, several klx of clear sky.
  assert_true(y_up.sun_illuminance_lux > 60000 && y_up.sun_illuminance_lux < 120000);
  assert_true(y_up.sky_horizontal_lux > 3000 && y_up.sky_horizontal_lux < 30000);
  assert_float_equal(z_up.sky_horizontal_lux, y_up.sky_horizontal_lux, 1e-6 * y_up.sky_horizontal_lux);
  // An older, smaller info struct: nothing written beyond it.
  std::vector<unsigned char> small(sizeof(CorayDaylightInfo), 0xAB);
  const uint32_t size = offsetof(CorayDaylightInfo, to_sun);
  std::memcpy(small.data(), &size, sizeof size);
  CHECK_OK(coray_daylight_compute(&d, reinterpret_cast<CorayDaylightInfo*>(small.data())));
  for (std::size_t i = size; i < small.size(); ++i) assert_int_equal(small[i], 0xAB);
}

void test_sun_light_and_sky_illuminance(void**) {
  CorayDevice device = nullptr;
  CHECK_OK(coray_device_create(nullptr, &device));
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_create(device, &scene));
  CorayDaylightDesc d = golden();
  d.sky_samples = 2048;
  const CorayDaylightInfo info = compute(d);
  CorayLight sun = nullptr;
  CHECK_OK(coray_light_create_sun(device, &d, &sun));
  CorayLightDesc ld{};
  ld.struct_size = sizeof ld;
  CHECK_OK(coray_light_get(sun, &ld));
  assert_int_equal(ld.type, CORAY_LIGHT_PARALLEL);
  assert_float_equal(ld.intensity, float(info.sun_illuminance_lux), 1e-3f * ld.intensity);
  for (int a = 0; a < 3; ++a) assert_float_equal(ld.direction[a], -info.to_sun[a], 1e-6f);
  // The sky alone on a horizontal sensor: the integral the compute call reports.
  CHECK_OK(coray_scene_set_sky(scene, &d));
  CHECK_OK(coray_scene_commit(scene));
  const float p[3] = {0, 0, 0}, up[3] = {0, 1, 0};
  float sky_only = 0.0f;
  CHECK_OK(coray_illuminance(scene, p, up, 1, &sky_only, nullptr));
  if (std::fabs(sky_only - info.sky_horizontal_lux) > 0.03 * info.sky_horizontal_lux)
    fail_msg("sky on the horizontal: %g lux, the map integrates to %g", sky_only, info.sky_horizontal_lux);
  // The circumsolar glow: a sensor tilted 60 degrees towards the sun's azimuth gets
  // more sky light than one tilted the other way.
  const float hx = info.to_sun[0], hz = info.to_sun[2];
  const float hl = std::sqrt(hx * hx + hz * hz);
  const float towards[3] = {0.866f * hx / hl, 0.5f, 0.866f * hz / hl}, away[3] = {-towards[0], 0.5f, -towards[2]};
  float e_towards = 0.0f, e_away = 0.0f;
  CHECK_OK(coray_illuminance(scene, p, towards, 1, &e_towards, nullptr));
  CHECK_OK(coray_illuminance(scene, p, away, 1, &e_away, nullptr));
  assert_true(e_towards > 1.5f * e_away);
  // With the sun: E = E_sun cos(zenith) + the sky.
  CHECK_OK(coray_scene_attach_light(scene, sun, nullptr));
  CHECK_OK(coray_scene_commit(scene));
  float both = 0.0f;
  CHECK_OK(coray_illuminance(scene, p, up, 1, &both, nullptr));
  const double want = info.sun_illuminance_lux * std::cos(info.zenith_degrees * kPi / 180) + sky_only;
  assert_true(std::fabs(both - want) < 1e-3 * want);
  // Night: the sun has intensity 0 and the sky is removed.
  d.hour = 2;
  CorayLight moonless = nullptr;
  CHECK_OK(coray_light_create_sun(device, &d, &moonless));
  CHECK_OK(coray_light_get(moonless, &ld));
  assert_true(ld.intensity == 0.0f);
  CHECK_OK(coray_scene_set_sky(scene, &d));
  CHECK_OK(coray_scene_detach_light(scene, 0));
  CHECK_OK(coray_scene_commit(scene));
  float night = -1.0f;
  CHECK_OK(coray_illuminance(scene, p, up, 1, &night, nullptr));
  assert_true(night == 0.0f);
  CHECK_OK(coray_release(moonless));
  CHECK_OK(coray_release(sun));
  CHECK_OK(coray_release(scene));
  CHECK_OK(coray_release(device));
}

void test_errors(void**) {
  CorayDaylightInfo info;
  info.struct_size = sizeof info;
  CorayDaylightDesc d = golden();
  d.month = 13;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_daylight_compute(&d, &info));
  CHECK_MESSAGE("month = 13");
  d = golden();
  d.north[0] = 0, d.north[1] = 1, d.north[2] = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_daylight_compute(&d, &info));
  CHECK_MESSAGE("north = (0, 1, 0) is not perpendicular to up = (0, 1, 0)");
  d = golden();
  d.turbidity = 12;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_daylight_compute(&d, &info));
  CHECK_MESSAGE("turbidity = 12");
  d = golden();
  d.sky_width = 4;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_daylight_compute(&d, &info));
  CHECK_MESSAGE("sky size 4 x 128");
  d = golden();
  d.up[0] = NAN;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_daylight_compute(&d, &info));
  CHECK_MESSAGE("up = (nan");
  d = golden();
  d.struct_size = 3;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_daylight_compute(&d, &info));
  CHECK_MESSAGE("desc->struct_size = 3 is too small");
  d = golden();
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_daylight_compute(nullptr, &info));
  CHECK_MESSAGE("desc is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_daylight_compute(&d, nullptr));
  CHECK_MESSAGE("info is NULL");
  CorayDevice device = nullptr;
  CHECK_OK(coray_device_create(nullptr, &device));
  CorayLight l = nullptr;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_create_sun(device, &d, nullptr));
  CHECK_MESSAGE("out_light is NULL");
  check_handle_errors(device, "device", "CorayDevice",
                      [&](void* h) { return coray_light_create_sun(static_cast<CorayDevice>(h), &d, &l); });
  check_handle_errors(device, "scene", "CorayScene",
                      [&](void* h) { return coray_scene_set_sky(static_cast<CorayScene>(h), &d); });
  CHECK_OK(coray_release(device));
}

void test_scene_file(void**) {
  const std::string path = test_file("daylight_scene.json");
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1,
    "meshes": [{"name": "ground", "quad": {"center": [0, 0, 0], "size": 10, "normal": [0, 1, 0]}}],
    "daylight": {"date": "2003-10-17", "time": "12:30:30", "timezone": -7, "latitude": 39.742476,
                 "longitude": -105.1786, "elevation": 1830.14, "pressure": 820, "temperature": 11,
                 "turbidity": 2.5, "samples": 256}})";
  CorayDevice device = nullptr;
  CHECK_OK(coray_device_create(nullptr, &device));
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_load(device, path.c_str(), &scene, nullptr, nullptr, nullptr));
  const float p[3] = {0, 0.001f, 0}, up[3] = {0, 1, 0};
  float lux = 0.0f;
  CHECK_OK(coray_illuminance(scene, p, up, 1, &lux, nullptr));
  CorayDaylightDesc d = golden();
  d.turbidity = 2.5;
  const CorayDaylightInfo info = compute(d);
  const double want = info.sun_illuminance_lux * std::cos(info.zenith_degrees * kPi / 180) + info.sky_horizontal_lux;
  if (std::fabs(lux - want) > 0.05 * want) fail_msg("scene file daylight: %g lux, want about %g", lux, want);
  CHECK_OK(coray_release(scene));
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1,
    "daylight": {"date": "2003-10-17", "time": "noon", "timezone": -7, "latitude": 0, "longitude": 0}})";
  CorayScene none = nullptr;
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_scene_load(device, path.c_str(), &none, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("/daylight/time: expected a local time");
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1,
    "daylight": {"date": "2003-02-30", "time": "12:00", "timezone": 0, "latitude": 0, "longitude": 0}})";
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_scene_load(device, path.c_str(), &none, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("day = 30");
  assert_true(none == nullptr);
  CHECK_OK(coray_release(device));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_position_and_frames),
      cmocka_unit_test(test_sun_light_and_sky_illuminance),
      cmocka_unit_test(test_errors),
      cmocka_unit_test(test_scene_file),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
