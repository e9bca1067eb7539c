// CorayLight: defaults per type, create/set/get, attaching to scenes (ids, once per
// scene, several scenes), older descriptors, and every argument error.
#include <cstddef>
#include <vector>

#include "capi/capi_fixtures.h"
#include "capi/handles.h"
#include "capi/scene.h"

struct Fixture {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
};

static int setup(void** state) {
  auto* f = new Fixture;
  if (coray_device_create(nullptr, &f->device) != CORAY_OK) return -1;
  if (coray_scene_create(f->device, &f->scene) != CORAY_OK) return -1;
  *state = f;
  return 0;
}

static int teardown(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  coray_release(f->scene);
  coray_release(f->device);
  delete f;
  return 0;
}

// The lights of the scene's committed RenderScene.
static std::vector<coray::LightParams> committed_lights(CorayScene scene) {
  auto& s = static_cast<coray::Scene&>(*coray::handle_lookup(scene));
  coray::Scene::Reader reader(s);
  return reader.render_scene().lights;
}

static void desc_init_fills_the_defaults_of_each_type(void** state) {
  const CorayLightType types[] = {CORAY_LIGHT_OMNI, CORAY_LIGHT_SPOT, CORAY_LIGHT_PARALLEL, CORAY_LIGHT_DIRECTED};
  for (CorayLightType type : types) {
    CorayLightDesc d{};
    std::memset(&d, 0xCD, sizeof d);
    coray_light_desc_init(type, &d);
    assert_int_equal(d.struct_size, sizeof(CorayLightDesc));
    assert_int_equal(d.type, type);
    assert_float_equal(d.intensity, 100.0f, 0.0f);
    assert_float_equal(d.color[0], 1.0f, 0.0f);
    assert_float_equal(d.position[1], 0.0f, 0.0f);
    assert_float_equal(d.direction[2], -1.0f, 0.0f);
    assert_float_equal(d.inner_angle, 0.3f, 0.0f);
    assert_float_equal(d.outer_angle, 0.5f, 0.0f);
    assert_float_equal(d.exponent, 1.0f, 0.0f);
  }
  coray_light_desc_init(CORAY_LIGHT_OMNI, nullptr);
}

static void create_set_get_round_trip(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayLight l = nullptr;
  CHECK_OK(coray_light_create(f->device, nullptr, &l));  // NULL: an omni light of 100 cd
  CorayLightDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_light_get(l, &got));
  assert_int_equal(got.type, CORAY_LIGHT_OMNI);
  assert_float_equal(got.intensity, 100.0f, 0.0f);
  CorayLightDesc d{};
  coray_light_desc_init(CORAY_LIGHT_SPOT, &d);
  d.position[0] = 1;
  d.direction[1] = -2;
  d.color[2] = 0.5f;
  d.intensity = 250;
  d.inner_angle = 0.1f;
  d.outer_angle = 0.2f;
  CHECK_OK(coray_light_set(l, &d));
  CHECK_OK(coray_light_get(l, &got));
  assert_int_equal(got.type, CORAY_LIGHT_SPOT);
  assert_float_equal(got.position[0], 1.0f, 0.0f);
  assert_float_equal(got.direction[1], -2.0f, 0.0f);  // as given; the scene normalizes its copy
  assert_float_equal(got.color[2], 0.5f, 0.0f);
  assert_float_equal(got.intensity, 250.0f, 0.0f);
  assert_float_equal(got.inner_angle, 0.1f, 0.0f);
  assert_float_equal(got.outer_angle, 0.2f, 0.0f);
  CHECK_OK(coray_release(l));
}

static void bad_values_are_named(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayLight l = nullptr;
  CHECK_OK(coray_light_create(f->device, nullptr, &l));
  CorayLightDesc d{};
  coray_light_desc_init(CORAY_LIGHT_SPOT, &d);
  d.inner_angle = 0.3f;
  d.outer_angle = 0.2f;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_set(l, &d));
  CHECK_MESSAGE("inner_angle = 0.3 rad");
  coray_light_desc_init(CORAY_LIGHT_DIRECTED, &d);
  d.direction[0] = d.direction[1] = d.direction[2] = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_set(l, &d));
  CHECK_MESSAGE("direction = (0, 0, 0) must be non-zero");
  coray_light_desc_init(CORAY_LIGHT_OMNI, &d);
  d.intensity = -1;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_create(f->device, &d, &l));
  CHECK_MESSAGE("intensity = -1");
  coray_light_desc_init(static_cast<CorayLightType>(8), &d);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_set(l, &d));
  CHECK_MESSAGE("type = 8 is not a CorayLightType");
  // A light made without IES data cannot become goniometric.
  coray_light_desc_init(CORAY_LIGHT_GONIOMETRIC, &d);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_set(l, &d));
  CHECK_MESSAGE("a goniometric light needs its photometry");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_create(f->device, &d, &l));
  coray_light_desc_init(CORAY_LIGHT_OMNI, &d);
  d.struct_size = 7;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_set(l, &d));
  CHECK_MESSAGE("desc->struct_size = 7 is too small");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_set(l, nullptr));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_get(l, nullptr));
  CorayLightDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_light_get(l, &got));
  assert_int_equal(got.type, CORAY_LIGHT_OMNI);  // unchanged by the failures
  assert_float_equal(got.intensity, 100.0f, 0.0f);
  check_handle_errors(f->device, "device", "CorayDevice",
                      [&](void* h) { return coray_light_create(static_cast<CorayDevice>(h), nullptr, &l); });
  check_handle_errors(f->device, "light", "CorayLight",
                      [&](void* h) { return coray_light_set(static_cast<CorayLight>(h), &d); });
  check_handle_errors(f->device, "light", "CorayLight",
                      [&](void* h) { return coray_light_get(static_cast<CorayLight>(h), &got); });
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_create(f->device, nullptr, nullptr));
  CHECK_OK(coray_release(l));
}

static void older_smaller_desc(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  // A struct that ends before inner_angle: the spot angles take their defaults.
  const uint32_t old_size = offsetof(CorayLightDesc, inner_angle);
  std::vector<unsigned char> storage(old_size);  // exactly: a read past it is an ASan error
  CorayLightDesc full{};
  coray_light_desc_init(CORAY_LIGHT_SPOT, &full);
  full.intensity = 42;
  full.struct_size = old_size;
  std::memcpy(storage.data(), &full, old_size);
  CorayLight l = nullptr;
  CHECK_OK(coray_light_create(f->device, reinterpret_cast<CorayLightDesc*>(storage.data()), &l));
  std::vector<unsigned char> out(sizeof(CorayLightDesc), 0xAB);
  std::memcpy(out.data(), &old_size, sizeof old_size);
  CHECK_OK(coray_light_get(l, reinterpret_cast<CorayLightDesc*>(out.data())));
  for (std::size_t i = old_size; i < out.size(); ++i) assert_int_equal(out[i], 0xAB);
  CorayLightDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_light_get(l, &got));
  assert_float_equal(got.intensity, 42.0f, 0.0f);
  assert_float_equal(got.outer_angle, 0.5f, 0.0f);
  CHECK_OK(coray_release(l));
}

static void lights_attach_to_scenes_from_their_next_commit(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayLightDesc d{};
  coray_light_desc_init(CORAY_LIGHT_DIRECTED, &d);
  d.direction[0] = 3;
  d.direction[1] = 0;
  d.direction[2] = 4;
  d.color[0] = 2;  // normalized to luminance 1 in the scene's copy
  CorayLight a = nullptr, b = nullptr;
  CHECK_OK(coray_light_create(f->device, &d, &a));
  CHECK_OK(coray_light_create(f->device, nullptr, &b));
  uint32_t ia = 99, ib = 99;
  CHECK_OK(coray_scene_attach_light(f->scene, a, &ia));
  CHECK_OK(coray_scene_attach_light(f->scene, b, &ib));
  assert_int_equal(ia, 0);
  assert_int_equal(ib, 1);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_attach_light(f->scene, a, nullptr));
  CHECK_MESSAGE("light is already attached to this scene (light id 0)");
  CHECK_OK(coray_scene_commit(f->scene));
  std::vector<coray::LightParams> lights = committed_lights(f->scene);
  assert_int_equal(lights.size(), 2);
  assert_float_equal(lights[0].direction[0], 0.6f, 1e-6f);
  assert_float_equal(lights[0].direction[2], 0.8f, 1e-6f);
  assert_float_equal(coray::rec709_luminance(lights[0].color), 1.0f, 1e-5f);
  // A change shows at the next commit only.
  d.intensity = 7;
  CHECK_OK(coray_light_set(a, &d));
  assert_float_equal(committed_lights(f->scene)[0].intensity, 100.0f, 0.0f);
  CHECK_OK(coray_scene_commit(f->scene));
  assert_float_equal(committed_lights(f->scene)[0].intensity, 7.0f, 0.0f);
  // Detach; the id is reused; a light may light several scenes.
  CHECK_OK(coray_scene_detach_light(f->scene, ia));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_detach_light(f->scene, ia));
  CHECK_MESSAGE("light_id = 0 is not attached to this scene");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_detach_light(f->scene, 12345));
  CHECK_OK(coray_scene_commit(f->scene));
  assert_int_equal(committed_lights(f->scene).size(), 1);
  CorayScene second = nullptr;
  CHECK_OK(coray_scene_create(f->device, &second));
  CHECK_OK(coray_scene_attach_light(second, b, nullptr));
  CHECK_OK(coray_scene_attach_light(f->scene, a, &ia));
  assert_int_equal(ia, 0);
  // The scenes hold the lights: releasing the handles is safe.
  CHECK_OK(coray_release(a));
  CHECK_OK(coray_release(b));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_scene_commit(second));
  assert_int_equal(committed_lights(f->scene).size(), 2);
  assert_int_equal(committed_lights(second).size(), 1);
  CHECK_OK(coray_release(second));
}

static void attach_light_errors(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayLight l = nullptr;
  CHECK_OK(coray_light_create(f->device, nullptr, &l));
  check_handle_errors(f->device, "scene", "CorayScene",
                      [&](void* h) { return coray_scene_attach_light(static_cast<CorayScene>(h), l, nullptr); });
  check_handle_errors(f->device, "light", "CorayLight",
                      [&](void* h) { return coray_scene_attach_light(f->scene, static_cast<CorayLight>(h), nullptr); });
  check_handle_errors(f->device, "scene", "CorayScene",
                      [&](void* h) { return coray_scene_detach_light(static_cast<CorayScene>(h), 0); });
  CorayDevice other = nullptr;
  CHECK_OK(coray_device_create(nullptr, &other));
  CorayLight foreign = nullptr;
  CHECK_OK(coray_light_create(other, nullptr, &foreign));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_attach_light(f->scene, foreign, nullptr));
  CHECK_MESSAGE("light belongs to another device than the scene");
  CHECK_OK(coray_release(foreign));
  CHECK_OK(coray_release(other));
  CHECK_OK(coray_release(l));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(desc_init_fills_the_defaults_of_each_type, setup, teardown),
      cmocka_unit_test_setup_teardown(create_set_get_round_trip, setup, teardown),
      cmocka_unit_test_setup_teardown(bad_values_are_named, setup, teardown),
      cmocka_unit_test_setup_teardown(older_smaller_desc, setup, teardown),
      cmocka_unit_test_setup_teardown(lights_attach_to_scenes_from_their_next_commit, setup, teardown),
      cmocka_unit_test_setup_teardown(attach_light_errors, setup, teardown),
  };
  return cmocka_run_group_tests_name("CorayLight", tests, nullptr, nullptr);
}
