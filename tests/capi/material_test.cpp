// CorayMaterial: defaults, create/set/get round trips, the texture reference and its
// borrowed handle, older (smaller) descriptors, and every argument error.
#include <cstddef>
#include <vector>

#include "capi/capi_fixtures.h"
#include "capi/handles.h"

struct Fixture {
  CorayDevice device = nullptr;
  CorayTexture texture = nullptr;
};

static CorayTexture make_texture(CorayDevice device) {
  const float texels[4 * 4] = {1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1, 1, 1, 1, 0.5f};
  CorayTexture t = nullptr;
  CHECK_OK(coray_texture_create_from_rgba32f(device, 2, 2, texels, 0, &t));
  return t;
}

static int setup(void** state) {
  auto* f = new Fixture;
  if (coray_device_create(nullptr, &f->device) != CORAY_OK) return -1;
  f->texture = make_texture(f->device);
  *state = f;
  return 0;
}

static int teardown(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  coray_release(f->texture);
  coray_release(f->device);
  delete f;
  return 0;
}

static void desc_init_fills_the_documented_defaults(void** state) {
  CorayMaterialDesc d{};
  std::memset(&d, 0xCD, sizeof d);
  coray_material_desc_init(&d);
  assert_int_equal(d.struct_size, sizeof(CorayMaterialDesc));
  assert_int_equal(d.type, CORAY_MATERIAL_PHONG);
  for (int i = 0; i < 3; ++i) {
    assert_float_equal(d.diffuse[i], 0.8f, 0.0f);
    assert_float_equal(d.specular[i], 0.0f, 0.0f);
    assert_float_equal(d.transmission[i], 1.0f, 0.0f);
    assert_float_equal(d.emission[i], 0.0f, 0.0f);
  }
  assert_float_equal(d.exponent, 32.0f, 0.0f);
  assert_float_equal(d.ior, 1.5f, 0.0f);
  assert_float_equal(d.opacity, 1.0f, 0.0f);
  assert_null(d.diffuse_texture);
  assert_int_equal(d.texture_alpha_is_opacity, 0);
  assert_float_equal(d.uv_scale[0], 1.0f, 0.0f);
  assert_float_equal(d.uv_scale[1], 1.0f, 0.0f);
  assert_float_equal(d.uv_offset[0], 0.0f, 0.0f);
  coray_material_desc_init(nullptr);  // a no-op
}

static void create_set_get_round_trip(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayMaterial m = nullptr;
  CHECK_OK(coray_material_create(f->device, nullptr, &m));  // NULL: defaults
  CorayMaterialDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_material_get(m, &got));
  assert_float_equal(got.diffuse[0], 0.8f, 0.0f);

  CorayMaterialDesc d{};
  coray_material_desc_init(&d);
  d.type = CORAY_MATERIAL_DIELECTRIC;
  d.diffuse[1] = 0.25f;
  d.specular[2] = 0.5f;
  d.ior = 1.33f;
  d.opacity = 0.5f;
  d.emission[0] = 12.0f;
  d.diffuse_texture = f->texture;
  d.texture_alpha_is_opacity = 1;
  d.uv_scale[1] = 3.0f;
  d.uv_offset[0] = -0.5f;
  CHECK_OK(coray_material_set(m, &d));
  std::memset(&got, 0, sizeof got);
  got.struct_size = sizeof got;
  CHECK_OK(coray_material_get(m, &got));
  assert_int_equal(got.type, CORAY_MATERIAL_DIELECTRIC);
  assert_float_equal(got.diffuse[1], 0.25f, 0.0f);
  assert_float_equal(got.specular[2], 0.5f, 0.0f);
  assert_float_equal(got.ior, 1.33f, 0.0f);
  assert_float_equal(got.opacity, 0.5f, 0.0f);
  assert_float_equal(got.emission[0], 12.0f, 0.0f);
  assert_ptr_equal(got.diffuse_texture, f->texture);
  assert_int_equal(got.texture_alpha_is_opacity, 1);
  assert_float_equal(got.uv_scale[1], 3.0f, 0.0f);
  assert_float_equal(got.uv_offset[0], -0.5f, 0.0f);
  // Setting without a texture drops it.
  coray_material_desc_init(&d);
  CHECK_OK(coray_material_set(m, &d));
  CHECK_OK(coray_material_get(m, &got));
  assert_null(got.diffuse_texture);
  CHECK_OK(coray_release(m));
}

static void material_keeps_its_texture_handle_alive(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const uint64_t live = coray::handle_live_count();
  CorayTexture t = make_texture(f->device);
  CorayMaterialDesc d{};
  coray_material_desc_init(&d);
  d.diffuse_texture = t;
  CorayMaterial m = nullptr;
  CHECK_OK(coray_material_create(f->device, &d, &m));
  CHECK_OK(coray_release(t));  // the caller is done with it; the material is not
  CorayMaterialDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_material_get(m, &got));
  assert_ptr_equal(got.diffuse_texture, t);
  uint32_t w = 0;
  CHECK_OK(coray_texture_get_size(got.diffuse_texture, &w, nullptr, nullptr));  // borrowed, live
  assert_int_equal(w, 2);
  CHECK_OK(coray_release(m));  // its reference on the texture handle goes with it
  assert_int_equal(coray::handle_live_count(), live);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_texture_get_size(t, &w, nullptr, nullptr));
}

static void older_smaller_desc_takes_defaults(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  // A caller whose struct ends before diffuse_texture: the rest takes defaults.
  const uint32_t old_size = offsetof(CorayMaterialDesc, diffuse_texture);
  std::vector<unsigned char> storage(old_size);  // exactly: a read past it is an ASan error
  CorayMaterialDesc full{};
  coray_material_desc_init(&full);
  full.diffuse[0] = 0.1f;
  full.struct_size = old_size;
  std::memcpy(storage.data(), &full, old_size);
  CorayMaterial m = nullptr;
  CHECK_OK(coray_material_create(f->device, reinterpret_cast<CorayMaterialDesc*>(storage.data()), &m));
  CorayMaterialDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_material_get(m, &got));
  assert_float_equal(got.diffuse[0], 0.1f, 0.0f);
  assert_null(got.diffuse_texture);
  assert_float_equal(got.uv_scale[0], 1.0f, 0.0f);
  // get into the old struct writes nothing past its size.
  std::vector<unsigned char> out(sizeof(CorayMaterialDesc), 0xAB);
  std::memcpy(out.data(), &old_size, sizeof old_size);
  CHECK_OK(coray_material_get(m, reinterpret_cast<CorayMaterialDesc*>(out.data())));
  for (std::size_t i = old_size; i < out.size(); ++i) assert_int_equal(out[i], 0xAB);
  float diffuse0;
  std::memcpy(&diffuse0, out.data() + offsetof(CorayMaterialDesc, diffuse), sizeof diffuse0);
  assert_float_equal(diffuse0, 0.1f, 0.0f);
  CHECK_OK(coray_release(m));
}

static void bad_values_are_named_and_change_nothing(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayMaterial m = nullptr;
  CHECK_OK(coray_material_create(f->device, nullptr, &m));
  CorayMaterialDesc d{};
  coray_material_desc_init(&d);
  d.diffuse[1] = 0.8f;
  d.specular[1] = 0.5f;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_set(m, &d));
  CHECK_MESSAGE("diffuse[1] + specular[1] = 1.3");
  coray_material_desc_init(&d);
  d.opacity = 1.5f;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_set(m, &d));
  CHECK_MESSAGE("opacity = 1.5");
  coray_material_desc_init(&d);
  d.type = static_cast<CorayMaterialType>(9);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_set(m, &d));
  CHECK_MESSAGE("type = 9 is not a CorayMaterialType");
  coray_material_desc_init(&d);
  d.texture_alpha_is_opacity = 2;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_set(m, &d));
  CHECK_MESSAGE("texture_alpha_is_opacity = 2: must be 0 or 1");
  coray_material_desc_init(&d);
  d.emission[2] = NAN;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_create(f->device, &d, &m));
  CHECK_MESSAGE("emission[2]");
  coray_material_desc_init(&d);
  d.struct_size = 4;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_set(m, &d));
  CHECK_MESSAGE("desc->struct_size = 4 is too small");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_set(m, nullptr));
  CHECK_MESSAGE("desc is NULL");
  // Nothing changed.
  CorayMaterialDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_material_get(m, &got));
  assert_float_equal(got.specular[1], 0.0f, 0.0f);
  assert_float_equal(got.opacity, 1.0f, 0.0f);
  got.struct_size = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_get(m, &got));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_get(m, nullptr));
  CHECK_OK(coray_release(m));
}

static void handle_errors(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayMaterialDesc d{};
  coray_material_desc_init(&d);
  CorayMaterial m = nullptr;
  check_handle_errors(f->device, "device", "CorayDevice",
                      [&](void* h) { return coray_material_create(static_cast<CorayDevice>(h), &d, &m); });
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_create(f->device, &d, nullptr));
  CHECK_MESSAGE("out_material is NULL");
  check_handle_errors(f->device, "material", "CorayMaterial",
                      [&](void* h) { return coray_material_set(static_cast<CorayMaterial>(h), &d); });
  check_handle_errors(f->device, "material", "CorayMaterial", [&](void* h) {
    CorayMaterialDesc got{};
    got.struct_size = sizeof got;
    return coray_material_get(static_cast<CorayMaterial>(h), &got);
  });
  // A dead texture handle, and a handle of another type, in the descriptor.
  d.diffuse_texture = static_cast<CorayTexture>(static_cast<void*>(dead_scene_handle(f->device)));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_create(f->device, &d, &m));
  CHECK_MESSAGE("desc->diffuse_texture = ");
  CHECK_MESSAGE("is not a live handle");
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_create(f->device, &scene));
  d.diffuse_texture = static_cast<CorayTexture>(static_cast<void*>(scene));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_create(f->device, &d, &m));
  CHECK_MESSAGE("desc->diffuse_texture is a CorayScene, expected a CorayTexture");
  CHECK_OK(coray_release(scene));
  // Another device's texture.
  CorayDevice other = nullptr;
  CHECK_OK(coray_device_create(nullptr, &other));
  CorayTexture foreign = make_texture(other);
  d.diffuse_texture = foreign;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_material_create(f->device, &d, &m));
  CHECK_MESSAGE("desc->diffuse_texture belongs to another device");
  assert_null(m);
  CHECK_OK(coray_release(foreign));
  CHECK_OK(coray_release(other));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(desc_init_fills_the_documented_defaults, setup, teardown),
      cmocka_unit_test_setup_teardown(create_set_get_round_trip, setup, teardown),
      cmocka_unit_test_setup_teardown(material_keeps_its_texture_handle_alive, setup, teardown),
      cmocka_unit_test_setup_teardown(older_smaller_desc_takes_defaults, setup, teardown),
      cmocka_unit_test_setup_teardown(bad_values_are_named_and_change_nothing, setup, teardown),
      cmocka_unit_test_setup_teardown(handle_errors, setup, teardown),
  };
  return cmocka_run_group_tests_name("CorayMaterial", tests, nullptr, nullptr);
}
