// Tabulated-BRDF materials through the C API: coray_material_create_from_brdf (coray
// binary and text files, a measured Mitsuba .pbsdf) and _from_brdf_data, the errors
// (missing file, corrupt bytes, a table that would create energy, a desc of another
// type or with a texture, NULL arguments) leaving nothing behind, coray_material_set
// keeping the table, a scene file with "tabulated" materials (file and MERL fit), and
// a render of a plane against the table's reference value.
#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "io/brdf_file.h"
#include "material/brdf_generate.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "capi/capi_fixtures.h"

namespace {

using coray::BrdfTable;
using coray::BrdfTableKind;

BrdfTable ward_table(double rho_s) {
  coray::WardParams p;
  p.rho_d[0] = 0.4, p.rho_d[1] = 0.3, p.rho_d[2] = 0.2;
  p.rho_s[0] = p.rho_s[1] = p.rho_s[2] = rho_s;
  p.alpha_x = p.alpha_y = 0.3;
  return coray::tabulate_brdf(BrdfTableKind::kIsotropic, coray::brdf_isotropic_grid(12, 13),
                              [p](const double wi[3], const double wo[3]) { return coray::ward_brdf(p, wi, wo); },
                              "ward");
}

struct World {
  CorayDevice device = nullptr;
  World() { CHECK_OK(coray_device_create(nullptr, &device)); }
  ~World() { coray_release(device); }
};

std::string data_brdf(const char* file) {
  return coray_test_data_path("brdf") + "/" + file;
}

void test_create_from_files_and_data(void**) {
  World w;
  const BrdfTable table = ward_table(0.1);
  const std::string bin = test_file("ward.cbrdf"), txt = test_file("ward.txt");
  coray::write_brdf_file(bin, table, coray::BrdfFileFormat::kBinary);
  coray::write_brdf_file(txt, table, coray::BrdfFileFormat::kText);
  for (const std::string& path : {bin, txt, data_brdf("pbsdf/spectralon_lowres.pbsdf")}) {
    CorayMaterial m = nullptr;
    CHECK_OK(coray_material_create_from_brdf(w.device, path.c_str(), nullptr, &m));
    CorayMaterialDesc d{};
    d.struct_size = sizeof d;
    CHECK_OK(coray_material_get(m, &d));
    assert_int_equal(d.type, CORAY_MATERIAL_TABULATED);
    CHECK_OK(coray_release(m));
  }
  const std::string bytes = coray::brdf_table_to_binary(table);
  CorayMaterialDesc d{};
  coray_material_desc_init(&d);
  d.type = CORAY_MATERIAL_TABULATED;
  d.emission[0] = 2.0f;
  CorayMaterial m = nullptr;
  CHECK_OK(coray_material_create_from_brdf_data(w.device, bytes.data(), bytes.size(), "mem.cbrdf", &d, &m));
  // set changes the other fields and keeps the table; the type may change and come back.
  d.opacity = 0.5f;
  CHECK_OK(coray_material_set(m, &d));
  CorayMaterialDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_material_get(m, &got));
  assert_float_equal(got.opacity, 0.5f, 0.0f);
  assert_float_equal(got.emission[0], 2.0f, 0.0f);
  d.type = CORAY_MATERIAL_PHONG;
  CHECK_OK(coray_material_set(m, &d));
  d.type = CORAY_MATERIAL_TABULATED;
  CHECK_OK(coray_material_set(m, &d));
  // A texture does not apply to a table: refused, nothing changes.
  std::vector<float> texel = {1, 1, 1, 1};
  CorayTexture tex = nullptr;
  CHECK_OK(coray_texture_create_from_rgba32f(w.device, 1, 1, texel.data(), 0, &tex));
  d.diffuse_texture = tex;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_set(m, &d));
  CHECK_MESSAGE("a tabulated material takes no texture");
  CHECK_OK(coray_material_get(m, &got));
  assert_true(got.diffuse_texture == nullptr && got.type == CORAY_MATERIAL_TABULATED);
  CHECK_OK(coray_release(tex));
  CHECK_OK(coray_release(m));
  // A material made without a table cannot become tabulated.
  CHECK_OK(coray_material_create(w.device, nullptr, &m));
  coray_material_desc_init(&d);
  d.type = CORAY_MATERIAL_TABULATED;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_set(m, &d));
  CHECK_MESSAGE("a tabulated material needs its BRDF table");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_create(w.device, &d, &m));
  CHECK_OK(coray_release(m));
}

void test_errors_leave_nothing(void**) {
  World w;
  CorayMaterial m = reinterpret_cast<CorayMaterial>(0x1);  // untouched on failure
  CHECK_STATUS(CORAY_ERROR_IO, coray_material_create_from_brdf(w.device, "no/such/table.cbrdf", nullptr, &m));
  CHECK_MESSAGE("no/such/table.cbrdf");
  std::string bytes = coray::brdf_table_to_binary(ward_table(0.1));
  const std::string truncated = bytes.substr(0, bytes.size() - 5);
  CHECK_STATUS(CORAY_ERROR_PARSE,
               coray_material_create_from_brdf_data(w.device, truncated.data(), truncated.size(), "cut.cbrdf", nullptr, &m));
  CHECK_MESSAGE("cut.cbrdf");
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_material_create_from_brdf_data(w.device, "hello", 5, nullptr, nullptr, &m));
  CHECK_MESSAGE("brdf data");
  // Ward at rho_s = 0.9 reflects more than it receives near grazing: refused.
  const std::string hot = coray::brdf_table_to_binary(ward_table(0.9));
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_material_create_from_brdf_data(w.device, hot.data(), hot.size(), "hot.cbrdf",
                                                                       nullptr, &m));
  CHECK_MESSAGE("albedo");
  CorayMaterialDesc d{};
  coray_material_desc_init(&d);  // phong
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_material_create_from_brdf_data(w.device, bytes.data(), bytes.size(), nullptr, &d, &m));
  CHECK_MESSAGE("desc->type = 0: a BRDF table makes a tabulated material (type 3)");
  d.type = CORAY_MATERIAL_TABULATED;
  d.opacity = 2.0f;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_material_create_from_brdf_data(w.device, bytes.data(), bytes.size(), nullptr, &d, &m));
  CHECK_MESSAGE("opacity = 2");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_create_from_brdf(w.device, nullptr, nullptr, &m));
  CHECK_MESSAGE("path is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_create_from_brdf_data(w.device, nullptr, 3, nullptr, nullptr, &m));
  CHECK_MESSAGE("data is NULL with size = 3");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_material_create_from_brdf_data(w.device, bytes.data(), bytes.size(), nullptr, nullptr, nullptr));
  CHECK_MESSAGE("out_material is NULL");
  assert_true(m == reinterpret_cast<CorayMaterial>(0x1));
  check_handle_errors(w.device, "device", "CorayDevice", [&](void* h) {
    return coray_material_create_from_brdf_data(static_cast<CorayDevice>(h), bytes.data(), bytes.size(), nullptr,
                                                nullptr, &m);
  });
}

// A plane of the table's material under an omni light straight above the pixel the
// camera looks at: L = f(wi, wo) I cos / r^2 with the table's reference f.
void test_render_and_scene_file(void**) {
  World w;
  const BrdfTable table = ward_table(0.1);
  const std::string bin = test_file("ward_scene.cbrdf");
  coray::write_brdf_file(bin, table, coray::BrdfFileFormat::kBinary);
  const std::string path = test_file("tabulated_scene.json");
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1,
    "camera": {"position": [0, 2, 0], "look_at": [0, 0, 0], "up": [0, 0, -1], "fov": 10},
    "render": {"width": 9, "height": 9, "spp": 1, "max_depth": 1},
    "materials": [{"name": "ward", "type": "tabulated", "brdf": ")"
                      << bin << R"("},
                  {"name": "paint", "type": "tabulated",
                   "brdf": {"merl_fit": ")"
                      << data_brdf("merl_fits/merl_abc_fits.csv") << R"(", "name": "blue-metallic-paint"}}],
    "meshes": [{"name": "floor", "material": "ward", "quad": {"center": [0, 0, 0], "size": 4, "normal": [0, 1, 0]}},
               {"name": "far", "material": "paint", "quad": {"center": [0, -5, 0], "size": 1, "normal": [0, 1, 0]}}],
    "lights": [{"type": "omni", "position": [0.5, 1, 0], "intensity": 10}]})";
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  CorayRenderSettings settings{};
  settings.struct_size = sizeof settings;
  CHECK_OK(coray_scene_load(w.device, path.c_str(), &scene, &camera, &settings, nullptr));
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(w.device, 9, 9, 0, &fb));
  CHECK_OK(coray_render(scene, camera, fb, &settings, nullptr, nullptr, nullptr));
  void* data = nullptr;
  size_t stride = 0;
  CHECK_OK(coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride));
  const float* centre = reinterpret_cast<const float*>(static_cast<const char*>(data) + 4 * stride) + 4 * 4;
  // The centre pixel sees about (0, 0, 0); light at (0.5, 1, 0), eye at (0, 2, 0).
  const double r2 = 0.25 + 1.0, r = std::sqrt(r2);
  const double wi[3] = {0.5 / r, 0.0, 1.0 / r}, wo[3] = {0.0, 0.0, 1.0};  // local: normal +y -> +z
  const double want = table.evaluate(wi, wo)[1] * 10.0 * (1.0 / r) / r2;
  if (std::fabs(centre[1] - want) > 0.02 * want) fail_msg("centre pixel %g, want %g", centre[1], want);
  CHECK_OK(coray_release(fb));
  CHECK_OK(coray_release(camera));
  CHECK_OK(coray_release(scene));
  // Errors name the scene pointer: a missing fit, a table on a phong material.
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1, "materials": [{"name": "p", "type": "tabulated",
    "brdf": {"merl_fit": ")" << data_brdf("merl_fits/merl_abc_fits.csv")
                      << R"(", "name": "unobtainium"}}]})";
  CorayScene none = nullptr;
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_scene_load(w.device, path.c_str(), &none, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("/materials/0/brdf");
  CHECK_MESSAGE("no fit named \"unobtainium\"");
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1, "materials": [{"name": "p", "brdf": "x.cbrdf"}]})";
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_scene_load(w.device, path.c_str(), &none, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("applies to tabulated materials only");
  std::ofstream(path) << R"({"format": "coray-scene", "version": 1,
    "materials": [{"name": "p", "type": "tabulated", "brdf": "missing.cbrdf"}]})";
  CHECK_STATUS(CORAY_ERROR_IO, coray_scene_load(w.device, path.c_str(), &none, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("missing.cbrdf");
  assert_true(none == nullptr);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_create_from_files_and_data),
      cmocka_unit_test(test_errors_leave_nothing),
      cmocka_unit_test(test_render_and_scene_file),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
