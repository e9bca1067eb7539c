// CorayCamera: defaults, create/set/get, older descriptors, and every argument error.
#include <cstddef>
#include <vector>

#include "capi/capi_fixtures.h"

struct Fixture {
  CorayDevice device = nullptr;
};

static int setup(void** state) {
  auto* f = new Fixture;
  if (coray_device_create(nullptr, &f->device) != CORAY_OK) return -1;
  *state = f;
  return 0;
}

static int teardown(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  coray_release(f->device);
  delete f;
  return 0;
}

static void desc_init_fills_the_documented_defaults(void** state) {
  CorayCameraDesc d{};
  std::memset(&d, 0xCD, sizeof d);
  coray_camera_desc_init(&d);
  assert_int_equal(d.struct_size, sizeof(CorayCameraDesc));
  assert_int_equal(d.type, CORAY_CAMERA_PINHOLE);
  assert_float_equal(d.position[2], 5.0f, 0.0f);
  assert_float_equal(d.look_at[0], 0.0f, 0.0f);
  assert_float_equal(d.up[1], 1.0f, 0.0f);
  assert_float_equal(d.vertical_fov_degrees, 45.0f, 0.0f);
  assert_float_equal(d.aperture_radius, 0.0f, 0.0f);
  assert_float_equal(d.focus_distance, 0.0f, 0.0f);
  coray_camera_desc_init(nullptr);
}

static void create_set_get_round_trip(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayCamera c = nullptr;
  CHECK_OK(coray_camera_create(f->device, nullptr, &c));
  CorayCameraDesc d{};
  coray_camera_desc_init(&d);
  d.type = CORAY_CAMERA_THIN_LENS;
  d.position[0] = 1;
  d.look_at[1] = 2;
  d.up[0] = 0.5f;
  d.vertical_fov_degrees = 30;
  d.aperture_radius = 0.05f;
  d.focus_distance = 4;
  CHECK_OK(coray_camera_set(c, &d));
  CorayCameraDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_camera_get(c, &got));
  assert_memory_equal(&got, &d, sizeof d);
  CHECK_OK(coray_release(c));
}

static void bad_values_are_named(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayCamera c = nullptr;
  CHECK_OK(coray_camera_create(f->device, nullptr, &c));
  CorayCameraDesc d{};
  coray_camera_desc_init(&d);
  d.look_at[2] = 5;  // = position
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_set(c, &d));
  CHECK_MESSAGE("equals position");
  coray_camera_desc_init(&d);
  d.up[0] = 0, d.up[1] = 0, d.up[2] = 2;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_set(c, &d));
  CHECK_MESSAGE("is parallel to the view direction");
  const float fovs[] = {0.0f, 180.0f, NAN};
  for (float fov : fovs) {
    coray_camera_desc_init(&d);
    d.vertical_fov_degrees = fov;
    CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_create(f->device, &d, &c));
    CHECK_MESSAGE("vertical_fov_degrees = ");
  }
  coray_camera_desc_init(&d);
  d.aperture_radius = -1;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_set(c, &d));
  CHECK_MESSAGE("aperture_radius = -1");
  coray_camera_desc_init(&d);
  d.type = static_cast<CorayCameraType>(3);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_set(c, &d));
  CHECK_MESSAGE("type = 3 is not a CorayCameraType");
  coray_camera_desc_init(&d);
  d.struct_size = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_set(c, &d));
  CHECK_MESSAGE("desc->struct_size = 0 is too small");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_set(c, nullptr));
  CorayCameraDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_camera_get(c, &got));
  assert_float_equal(got.position[2], 5.0f, 0.0f);  // unchanged
  assert_float_equal(got.aperture_radius, 0.0f, 0.0f);
  got.struct_size = 3;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_get(c, &got));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_get(c, nullptr));
  check_handle_errors(f->device, "device", "CorayDevice",
                      [&](void* h) { return coray_camera_create(static_cast<CorayDevice>(h), nullptr, &c); });
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_camera_create(f->device, nullptr, nullptr));
  coray_camera_desc_init(&d);
  check_handle_errors(f->device, "camera", "CorayCamera",
                      [&](void* h) { return coray_camera_set(static_cast<CorayCamera>(h), &d); });
  got.struct_size = sizeof got;
  check_handle_errors(f->device, "camera", "CorayCamera",
                      [&](void* h) { return coray_camera_get(static_cast<CorayCamera>(h), &got); });
  CHECK_OK(coray_release(c));
}

static void older_smaller_desc(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  // A struct that ends before the thin-lens fields.
  const uint32_t old_size = offsetof(CorayCameraDesc, aperture_radius);
  std::vector<unsigned char> storage(old_size);  // exactly: a read past it is an ASan error
  CorayCameraDesc full{};
  coray_camera_desc_init(&full);
  full.vertical_fov_degrees = 60;
  full.struct_size = old_size;
  std::memcpy(storage.data(), &full, old_size);
  CorayCamera c = nullptr;
  CHECK_OK(coray_camera_create(f->device, reinterpret_cast<CorayCameraDesc*>(storage.data()), &c));
  std::vector<unsigned char> out(sizeof(CorayCameraDesc), 0xAB);
  std::memcpy(out.data(), &old_size, sizeof old_size);
  CHECK_OK(coray_camera_get(c, reinterpret_cast<CorayCameraDesc*>(out.data())));
  for (std::size_t i = old_size; i < out.size(); ++i) assert_int_equal(out[i], 0xAB);
  CorayCameraDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_camera_get(c, &got));
  assert_float_equal(got.vertical_fov_degrees, 60.0f, 0.0f);
  assert_float_equal(got.aperture_radius, 0.0f, 0.0f);
  CHECK_OK(coray_release(c));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(desc_init_fills_the_documented_defaults, setup, teardown),
      cmocka_unit_test_setup_teardown(create_set_get_round_trip, setup, teardown),
      cmocka_unit_test_setup_teardown(bad_values_are_named, setup, teardown),
      cmocka_unit_test_setup_teardown(older_smaller_desc, setup, teardown),
  };
  return cmocka_run_group_tests_name("CorayCamera", tests, nullptr, nullptr);
}
