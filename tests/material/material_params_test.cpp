// Parameter validation of materials, lights and cameras (check_material,
// check_light, check_camera, check_render_params): defaults pass, every bad field is
// rejected with a message that names the field and its value, NaN everywhere.
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "light/lights.h"
#include "material/material.h"
#include "render/render_params.h"
#include "test_util.h"

using namespace coray;

static const float kNaN = std::numeric_limits<float>::quiet_NaN();
static const float kInf = std::numeric_limits<float>::infinity();

// The message is non-empty and contains `expected`.
static void expect_problem(const std::string& message, const char* expected) {
  if (message.empty()) fail_msg("accepted; expected a problem containing \"%s\"", expected);
  if (message.find(expected) == std::string::npos) fail_msg("\"%s\" lacks \"%s\"", message.c_str(), expected);
}

static void material_defaults_and_types_pass(void**) {
  MaterialParams m;
  assert_string_equal(check_material(m).c_str(), "");
  m.type = MaterialType::kMirror;
  m.specular[0] = m.specular[1] = m.specular[2] = 1.0f;
  assert_string_equal(check_material(m).c_str(), "");  // a mirror is not a Phong lobe: no energy sum
  m.type = MaterialType::kDielectric;
  m.ior = 4.0f;
  assert_string_equal(check_material(m).c_str(), "");
  m.ior = 1.0f;
  assert_string_equal(check_material(m).c_str(), "");
}

static void material_ranges_name_field_and_value(void**) {
  MaterialParams m;
  m.diffuse[1] = 1.5f;
  assert_string_equal(check_material(m).c_str(), "diffuse[1] = 1.5 is outside [0, 1]");
  m = {};
  m.diffuse[1] = 0.8f;
  m.specular[1] = 0.5f;
  assert_string_equal(check_material(m).c_str(), "diffuse[1] + specular[1] = 1.3 > 1: the material would create energy");
  m = {};
  m.diffuse[0] = 0.7f;
  m.specular[0] = 0.3f;  // exactly 1 after decimal rounding: allowed
  assert_string_equal(check_material(m).c_str(), "");
  m = {};
  m.specular[2] = -0.1f;
  expect_problem(check_material(m), "specular[2] = -0.1");
  m = {};
  m.exponent = 2e6f;
  expect_problem(check_material(m), "exponent = 2e+06 is outside [0, 1e+06]");
  m = {};
  m.ior = 0.9f;
  expect_problem(check_material(m), "ior = 0.9 is outside [1, 4]");
  m = {};
  m.ior = 4.5f;
  expect_problem(check_material(m), "ior");
  m = {};
  m.transmission[0] = 1.01f;
  expect_problem(check_material(m), "transmission[0] = 1.01");
  m = {};
  m.opacity = -0.5f;
  expect_problem(check_material(m), "opacity = -0.5");
  m = {};
  m.emission[2] = -1.0f;
  expect_problem(check_material(m), "emission[2] = -1 must be finite and >= 0");
  m = {};
  m.emission[0] = kInf;
  expect_problem(check_material(m), "emission[0] = inf");
  m = {};
  m.uv_scale[1] = kInf;
  expect_problem(check_material(m), "uv_scale[1] = inf is not finite");
  m = {};
  m.uv_offset[0] = kNaN;
  expect_problem(check_material(m), "uv_offset[0] = nan");
  m = {};
  m.type = MaterialType(7);
  expect_problem(check_material(m), "type = 7");
}

static void material_nan_is_rejected_in_every_float(void**) {
  const MaterialParams base;
  float MaterialParams::*scalars[] = {&MaterialParams::exponent, &MaterialParams::ior, &MaterialParams::opacity};
  for (auto field : scalars) {
    MaterialParams m = base;
    m.*field = kNaN;
    expect_problem(check_material(m), "nan");
  }
  for (int i = 0; i < 3; ++i) {
    for (float* (*pick)(MaterialParams&) : {+[](MaterialParams& m) { return m.diffuse; }, +[](MaterialParams& m) { return m.specular; },
                                            +[](MaterialParams& m) { return m.transmission; },
                                            +[](MaterialParams& m) { return m.emission; }}) {
      MaterialParams m = base;
      pick(m)[i] = kNaN;
      expect_problem(check_material(m), "nan");
    }
  }
}

static void material_texture_index_is_bounded(void**) {
  MaterialParams m;
  m.diffuse_texture = 2;
  assert_string_equal(check_material(m, 3).c_str(), "");
  assert_string_equal(check_material(m).c_str(), "");  // -1: the count is not checked
  expect_problem(check_material(m, 2), "diffuse_texture = 2 is not a texture index (-1 or 0..1)");
  expect_problem(check_material(m, 0), "the scene has no textures");
  m.diffuse_texture = -2;
  expect_problem(check_material(m), "diffuse_texture = -2");
}

static void light_defaults_pass_and_bad_fields_fail(void**) {
  for (LightType type : {LightType::kOmni, LightType::kSpot, LightType::kParallel, LightType::kDirected}) {
    LightParams light;
    light.type = type;
    assert_string_equal(check_light(light).c_str(), "");
  }
  LightParams light;
  light.type = LightType(9);
  expect_problem(check_light(light), "type = 9");
  light = {};
  light.intensity = -1.0f;
  expect_problem(check_light(light), "intensity = -1");
  light.intensity = kNaN;
  expect_problem(check_light(light), "intensity = nan");
  light = {};
  light.color[1] = -0.5f;
  expect_problem(check_light(light), "color[1] = -0.5");
  light = {};
  light.color[0] = light.color[1] = light.color[2] = 0.0f;
  expect_problem(check_light(light), "luminance 0");
  light = {};
  light.position[2] = kInf;
  expect_problem(check_light(light), "position[2] = inf");
  light = {};
  light.type = LightType::kSpot;
  light.direction[0] = light.direction[1] = light.direction[2] = 0.0f;
  expect_problem(check_light(light), "direction = (0, 0, 0) must be non-zero");
  light.type = LightType::kOmni;  // omni lights have no axis
  assert_string_equal(check_light(light).c_str(), "");
  light = {};
  light.type = LightType::kParallel;
  light.direction[1] = kNaN;
  expect_problem(check_light(light), "direction[1] = nan");
  light = {};
  light.exponent = 2e4f;
  expect_problem(check_light(light), "exponent = 20000");
}

static void spot_angles_are_ordered_and_at_most_a_right_angle(void**) {
  LightParams light;
  light.type = LightType::kSpot;
  light.inner_angle = 0.0f;
  light.outer_angle = float(M_PI / 2);
  assert_string_equal(check_light(light).c_str(), "");
  light.outer_angle = 1.6f;
  expect_problem(check_light(light), "outer_angle = 1.6 rad (91.67");
  light.outer_angle = 0.4f;
  light.inner_angle = 0.5f;
  expect_problem(check_light(light), "inner_angle = 0.5 rad");
  light.inner_angle = -0.1f;
  expect_problem(check_light(light), "inner_angle = -0.1");
  light.inner_angle = kNaN;
  expect_problem(check_light(light), "inner_angle = nan");
  // Angles only matter for spots.
  light.type = LightType::kOmni;
  assert_string_equal(check_light(light).c_str(), "");
}

static void camera_checks(void**) {
  CameraParams c;
  assert_string_equal(check_camera(c).c_str(), "");
  c.type = CameraType(5);
  expect_problem(check_camera(c), "type = 5");
  c = {};
  c.position[0] = kNaN;
  expect_problem(check_camera(c), "position[0] = nan");
  c = {};
  c.look_at[2] = kInf;
  expect_problem(check_camera(c), "look_at[2] = inf");
  c = {};
  c.up[1] = kNaN;
  expect_problem(check_camera(c), "up[1] = nan");
  c = {};
  std::memcpy(c.look_at, c.position, sizeof c.look_at);
  expect_problem(check_camera(c), "equals position");
  c = {};
  c.up[0] = 0.0f, c.up[1] = 0.0f, c.up[2] = -3.0f;  // along the view direction (0, 0, -1)
  expect_problem(check_camera(c), "parallel to the view direction");
  c.up[1] = 0.0f, c.up[2] = 0.0f;
  expect_problem(check_camera(c), "up = (0, 0, 0) must be non-zero");
  c = {};
  for (float fov : {0.0f, -10.0f, 180.0f, 200.0f, kNaN}) {
    c.vertical_fov_degrees = fov;
    expect_problem(check_camera(c), "vertical_fov_degrees");
  }
  c.vertical_fov_degrees = 179.5f;
  assert_string_equal(check_camera(c).c_str(), "");
  c = {};
  c.type = CameraType::kThinLens;
  c.aperture_radius = -0.01f;
  expect_problem(check_camera(c), "aperture_radius = -0.01");
  c.aperture_radius = 0.05f;
  c.focus_distance = kInf;
  expect_problem(check_camera(c), "focus_distance = inf");
  c.focus_distance = -1.0f;  // <= 0: focus at look_at
  assert_string_equal(check_camera(c).c_str(), "");
  // Far-apart finite coordinates do not overflow the view direction.
  c = {};
  c.position[0] = -3e38f;
  c.look_at[0] = 3e38f;
  assert_string_equal(check_camera(c).c_str(), "");
}

static void render_params_checks(void**) {
  RenderParams r;
  assert_string_equal(check_render_params(r).c_str(), "");
  r.width = 0;
  assert_string_equal(check_render_params(r).c_str(), "width = 0 is outside [1, 65536]");
  r = {};
  r.height = 65537;
  expect_problem(check_render_params(r), "height = 65537");
  r = {};
  r.samples_per_pixel = 0;
  expect_problem(check_render_params(r), "samples_per_pixel = 0");
  r = {};
  r.max_depth = 65;
  expect_problem(check_render_params(r), "max_depth = 65 is outside [0, 64]");
  r.max_depth = 0;
  assert_string_equal(check_render_params(r).c_str(), "");
  r = {};
  r.background[1] = -1.0f;
  expect_problem(check_render_params(r), "background[1] = -1");
  r = {};
  r.ambient[2] = kNaN;
  expect_problem(check_render_params(r), "ambient[2] = nan");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(material_defaults_and_types_pass),
      cmocka_unit_test(material_ranges_name_field_and_value),
      cmocka_unit_test(material_nan_is_rejected_in_every_float),
      cmocka_unit_test(material_texture_index_is_bounded),
      cmocka_unit_test(light_defaults_pass_and_bad_fields_fail),
      cmocka_unit_test(spot_angles_are_ordered_and_at_most_a_right_angle),
      cmocka_unit_test(camera_checks),
      cmocka_unit_test(render_params_checks),
  };
  return cmocka_run_group_tests_name("MaterialLightCameraParams", tests, nullptr, nullptr);
}
