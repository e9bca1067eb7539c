// Goniometric lights through the C API: coray_light_create_from_ies (a real file) and
// _from_ies_data (bytes), their errors (missing file, bad data, wrong desc type, NULL
// arguments) leaving nothing behind, coray_light_set keeping the photometry,
// coray_light_get_flux for every type, illuminance of the committed scene against
// I cos / r^2, and a scene file with an "ies" light.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "io/ies_file.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "capi/capi_fixtures.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// 100 cd below the horizon, 0 above (an axial 0-90 web), 1000 lm lamp.
const char kDownlight[] =
    "IESNA:LM-63-2002\n[TEST] downlight\n[MANUFAC] coray tests\nTILT=NONE\n"
    "1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n100 80 0\n";

struct World {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
  ~World() {
    coray_release(scene);
    coray_release(device);
  }
};

std::string data_ies(const char* file) {
  return coray_test_data_path("ies") + "/" + file;
}

void test_create_from_file_and_flux(void**) {
  World w;
  CHECK_OK(coray_device_create(nullptr, &w.device));
  CorayLight l = nullptr;
  // NULL desc: the goniometric defaults (multiplier 1, nadir -y).
  CHECK_OK(coray_light_create_from_ies(w.device, data_ies("roadway_lm63-1995_os8988_60w.ies").c_str(), nullptr, &l));
  CorayLightDesc d{};
  d.struct_size = sizeof d;
  CHECK_OK(coray_light_get(l, &d));
  assert_int_equal(d.type, CORAY_LIGHT_GONIOMETRIC);
  assert_float_equal(d.intensity, 1.0f, 0.0f);
  assert_float_equal(d.direction[1], -1.0f, 0.0f);
  double flux = 0.0;
  CHECK_OK(coray_light_get_flux(l, &flux));
  assert_true(std::fabs(flux - 9155.4) < 0.002 * 9155.4);  // SOURCES.md: stated 9155.7 lm
  // set moves, re-aims and scales it; the photometry stays.
  d.intensity = 2.0f;
  d.position[1] = 4.0f;
  CHECK_OK(coray_light_set(l, &d));
  CHECK_OK(coray_light_get_flux(l, &flux));
  assert_true(std::fabs(flux - 2.0 * 9155.4) < 0.004 * 9155.4);
  // A bad field fails and changes nothing.
  d.edge_u[0] = 0, d.edge_u[1] = 3, d.edge_u[2] = 0;  // parallel to the nadir -y
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_set(l, &d));
  CHECK_MESSAGE("edge_u = (0, 3, 0) is parallel to direction = (0, -1, 0)");
  d.edge_u[0] = 1, d.edge_u[1] = 0;
  d.up[0] = d.up[1] = d.up[2] = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_set(l, &d));
  CHECK_MESSAGE("up = (0, 0, 0) must be non-zero");
  CorayLightDesc now{};
  now.struct_size = sizeof now;
  CHECK_OK(coray_light_get(l, &now));
  assert_float_equal(now.intensity, 2.0f, 0.0f);
  assert_float_equal(now.up[1], 1.0f, 0.0f);
  // It may become another type and come back: the light keeps its photometry.
  coray_light_desc_init(CORAY_LIGHT_OMNI, &d);
  CHECK_OK(coray_light_set(l, &d));
  CHECK_OK(coray_light_get_flux(l, &flux));
  assert_float_equal(flux, 4.0 * kPi * 100.0, 1e-9);
  coray_light_desc_init(CORAY_LIGHT_GONIOMETRIC, &d);
  CHECK_OK(coray_light_set(l, &d));
  CHECK_OK(coray_light_get_flux(l, &flux));
  assert_true(std::fabs(flux - 9155.4) < 0.002 * 9155.4);
  CHECK_OK(coray_release(l));
}

void test_flux_errors(void**) {
  World w;
  CHECK_OK(coray_device_create(nullptr, &w.device));
  CorayLightDesc d{};
  coray_light_desc_init(CORAY_LIGHT_PARALLEL, &d);
  CorayLight l = nullptr;
  CHECK_OK(coray_light_create(w.device, &d, &l));
  double flux = -1.0;
  CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_light_get_flux(l, &flux));
  CHECK_MESSAGE("a parallel light has no finite luminous flux");
  assert_true(flux == -1.0);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_get_flux(l, nullptr));
  CHECK_MESSAGE("out_lumens is NULL");
  check_handle_errors(w.device, "light", "CorayLight",
                      [&](void* h) { return coray_light_get_flux(static_cast<CorayLight>(h), &flux); });
  CHECK_OK(coray_release(l));
}

void test_create_errors_leave_nothing(void**) {
  World w;
  CHECK_OK(coray_device_create(nullptr, &w.device));
  CorayLight l = reinterpret_cast<CorayLight>(0x1);  // untouched on failure
  CHECK_STATUS(CORAY_ERROR_IO, coray_light_create_from_ies(w.device, "no/such/luminaire.ies", nullptr, &l));
  CHECK_MESSAGE("no/such/luminaire.ies");
  assert_true(l == reinterpret_cast<CorayLight>(0x1));
  // Photometric type A is refused with its name; counts that do not match the data.
  std::string type_a = kDownlight;
  type_a.replace(type_a.find("1 1000 1 3 1 1 2"), 16, "1 1000 1 3 1 3 2");
  CHECK_STATUS(CORAY_ERROR_PARSE,
               coray_light_create_from_ies_data(w.device, type_a.data(), type_a.size(), "type_a.ies", nullptr, &l));
  CHECK_MESSAGE("type_a.ies:");
  CHECK_MESSAGE("photometric type");
  const std::string truncated(kDownlight, sizeof kDownlight - 8);
  CHECK_STATUS(CORAY_ERROR_PARSE,
               coray_light_create_from_ies_data(w.device, truncated.data(), truncated.size(), nullptr, nullptr, &l));
  CHECK_MESSAGE("ies data");
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_light_create_from_ies_data(w.device, "", 0, "empty.ies", nullptr, &l));
  // TILT=<file> needs a folder: refused from memory.
  std::string tilt_file = kDownlight;
  tilt_file.replace(tilt_file.find("TILT=NONE"), 9, "TILT=lamp.tlt");
  CHECK_STATUS(CORAY_ERROR_PARSE,
               coray_light_create_from_ies_data(w.device, tilt_file.data(), tilt_file.size(), "t.ies", nullptr, &l));
  // A desc of another type.
  CorayLightDesc d{};
  coray_light_desc_init(CORAY_LIGHT_SPOT, &d);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_light_create_from_ies_data(w.device, kDownlight, sizeof kDownlight - 1, nullptr, &d, &l));
  CHECK_MESSAGE("desc->type = 1: an IES file makes a goniometric light (type 7)");
  coray_light_desc_init(CORAY_LIGHT_GONIOMETRIC, &d);
  d.intensity = -2.0f;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_light_create_from_ies_data(w.device, kDownlight, sizeof kDownlight - 1, nullptr, &d, &l));
  CHECK_MESSAGE("intensity = -2");
  d.intensity = 1.0f;
  d.struct_size = 4;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_light_create_from_ies_data(w.device, kDownlight, sizeof kDownlight - 1, nullptr, &d, &l));
  CHECK_MESSAGE("desc->struct_size = 4 is too small");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_create_from_ies(w.device, nullptr, nullptr, &l));
  CHECK_MESSAGE("path is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_create_from_ies_data(w.device, nullptr, 5, nullptr, nullptr, &l));
  CHECK_MESSAGE("data is NULL with size = 5");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_light_create_from_ies_data(w.device, kDownlight, sizeof kDownlight - 1, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("out_light is NULL");
  assert_true(l == reinterpret_cast<CorayLight>(0x1));
  check_handle_errors(w.device, "device", "CorayDevice", [&](void* h) {
    return coray_light_create_from_ies_data(static_cast<CorayDevice>(h), kDownlight, sizeof kDownlight - 1, nullptr,
                                            nullptr, &l);
  });
}

// The committed scene's illuminance: E = multiplier x I(theta) cos / r^2, with the
// web's value at grid angles (0 and 45 deg) and its linear interpolation between.
void test_illuminance_of_committed_light(void**) {
  World w;
  CHECK_OK(coray_device_create(nullptr, &w.device));
  CHECK_OK(coray_scene_create(w.device, &w.scene));
  CorayLightDesc d{};
  coray_light_desc_init(CORAY_LIGHT_GONIOMETRIC, &d);
  d.position[0] = 0, d.position[1] = 2, d.position[2] = 0;  // 2 m above the floor y = 0
  d.intensity = 1.5f;
  CorayLight l = nullptr;
  CHECK_OK(coray_light_create_from_ies_data(w.device, kDownlight, sizeof kDownlight - 1, "downlight.ies", &d, &l));
  CHECK_OK(coray_scene_attach_light(w.scene, l, nullptr));
  CHECK_OK(coray_release(l));
  CHECK_OK(coray_scene_commit(w.scene));
  const double thetas_deg[] = {0.0, 22.5, 45.0, 60.0, 89.0};
  std::vector<float> points, normals;
  for (double t : thetas_deg) {
    points.insert(points.end(), {float(2.0 * std::tan(t * kPi / 180.0)), 0.0f, 0.0f});
    normals.insert(normals.end(), {0.0f, 1.0f, 0.0f});
  }
  std::vector<float> lux(5, -1.0f);
  CHECK_OK(coray_illuminance(w.scene, points.data(), normals.data(), 5, lux.data(), nullptr));
  for (int i = 0; i < 5; ++i) {
    const double t = thetas_deg[i];
    const double candela = t <= 45.0 ? 100.0 - 20.0 * t / 45.0 : 80.0 - 80.0 * (t - 45.0) / 45.0;
    const double c = std::cos(t * kPi / 180.0), r = 2.0 / c;
    const double want = 1.5 * candela * c / (r * r);
    if (std::fabs(lux[i] - want) > 1e-4 * want + 1e-6) fail_msg("theta %g: %g lux, want %g", t, lux[i], want);
  }
}

void test_scene_file_light(void**) {
  const std::string ies = data_ies("erco_lm63-2002_medium_scatter.ies");
  const std::string path = test_file("ies_light_scene.json");
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1,
    "meshes": [{"name": "floor", "quad": {"center": [0, 0, 0], "size": 10, "normal": [0, 1, 0]}}],
    "lights": [{"type": "goniometric", "ies": ")" << ies << R"(", "position": [0, 3, 0], "intensity": 2}]})";
  World w;
  CHECK_OK(coray_device_create(nullptr, &w.device));
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  CHECK_OK(coray_scene_load(w.device, path.c_str(), &scene, &camera, nullptr, nullptr));
  const float p[3] = {0, 0, 0}, n[3] = {0, 1, 0};
  float e = 0.0f;
  CHECK_OK(coray_illuminance(scene, p, n, 1, &e, nullptr));
  // Straight below: 2 x I(0) / 9, I(0) the file's first value times its scale.
  CorayLight l = nullptr;
  CHECK_OK(coray_light_create_from_ies(w.device, ies.c_str(), nullptr, &l));
  double flux = 0.0;
  CHECK_OK(coray_light_get_flux(l, &flux));
  assert_true(std::fabs(flux - 707.5) < 0.002 * 707.5);  // SOURCES.md cross-check
  const coray::IesProfile profile = coray::read_ies_file(ies);
  const double want = 2.0 * profile.candela[0] * profile.candela_scale() / 9.0;
  if (std::fabs(e - want) > 1e-4 * want) fail_msg("below the luminaire: %g lux, want %g", e, want);
  CHECK_OK(coray_release(l));
  // A missing file: CORAY_ERROR_IO naming the scene's pointer and the file.
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1,
    "lights": [{"type": "goniometric", "ies": "missing.ies", "position": [0, 3, 0]}]})";
  CorayScene none = nullptr;
  CHECK_STATUS(CORAY_ERROR_IO, coray_scene_load(w.device, path.c_str(), &none, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("/lights/0/ies");
  CHECK_MESSAGE("missing.ies");
  assert_true(none == nullptr);
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1,
    "lights": [{"type": "spot", "ies": "x.ies", "position": [0, 3, 0], "direction": [0, -1, 0], "intensity": 1}]})";
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_scene_load(w.device, path.c_str(), &none, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("does not apply to spot lights");
  CHECK_OK(coray_release(camera));
  CHECK_OK(coray_release(scene));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_create_from_file_and_flux),
      cmocka_unit_test(test_flux_errors),
      cmocka_unit_test(test_create_errors_leave_nothing),
      cmocka_unit_test(test_illuminance_of_committed_light),
      cmocka_unit_test(test_scene_file_light),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
