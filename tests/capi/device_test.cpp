// CorayDevice: version, config string, ISA choice, errors, handles.
#include <thread>

#include "capi/capi_fixtures.h"

static void version_matches_header(void**) {
  assert_int_equal(coray_version_number(), CORAY_VERSION_NUMBER);
  assert_string_equal(coray_version(), CORAY_VERSION_STRING);
}

static void default_device_picks_widest_isa(void**) {
  CorayDevice d = nullptr;
  CHECK_OK(coray_device_create(nullptr, &d));
  int64_t isa = 0, width = 0, cpu = 0, threads = 0;
  CHECK_OK(coray_device_get_property(d, CORAY_DEVICE_PROPERTY_ISA, &isa));
  CHECK_OK(coray_device_get_property(d, CORAY_DEVICE_PROPERTY_NATIVE_WIDTH, &width));
  CHECK_OK(coray_device_get_property(d, CORAY_DEVICE_PROPERTY_CPU_ISAS, &cpu));
  CHECK_OK(coray_device_get_property(d, CORAY_DEVICE_PROPERTY_THREADS, &threads));
  int64_t widest = (cpu & 8) ? 16 : (cpu & 4) ? 8 : (cpu & 2) ? 4 : 1;
  assert_int_equal(isa, widest);
  assert_int_equal(width, widest);
  assert_true(threads >= 1);
  CHECK_OK(coray_release(d));
}

static void config_selects_each_supported_isa(void**) {
  const char* names[] = {"scalar", "sse4", "avx2", "avx512"};
  const int64_t widths[] = {1, 4, 8, 16};
  CorayDevice probe = nullptr;
  CHECK_OK(coray_device_create("", &probe));
  int64_t cpu = 0;
  CHECK_OK(coray_device_get_property(probe, CORAY_DEVICE_PROPERTY_CPU_ISAS, &cpu));
  CHECK_OK(coray_release(probe));
  for (int i = 0; i < 4; ++i) {
    std::string config = std::string("isa=") + names[i] + ",threads=1,verbose=0";
    CorayDevice d = nullptr;
    CorayStatus s = coray_device_create(config.c_str(), &d);
    if (cpu & (1 << i)) {
      CHECK_OK(s);
      int64_t width = 0, threads = 0;
      CHECK_OK(coray_device_get_property(d, CORAY_DEVICE_PROPERTY_NATIVE_WIDTH, &width));
      CHECK_OK(coray_device_get_property(d, CORAY_DEVICE_PROPERTY_THREADS, &threads));
      assert_int_equal(width, widths[i]);
      assert_int_equal(threads, 1);
      CHECK_OK(coray_release(d));
    } else {
      // Asking for an ISA the CPU lacks is a clear error naming it.
      assert_int_equal(s, CORAY_ERROR_UNSUPPORTED);
      CHECK_MESSAGE(names[i]);
      CHECK_MESSAGE("this CPU lacks");
      assert_null(d);
    }
  }
}

static void bad_config_is_rejected_with_the_value(void**) {
  CorayDevice d = nullptr;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("isa=neon", &d));
  CHECK_MESSAGE("isa=neon");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("threads=-3", &d));
  CHECK_MESSAGE("threads=-3");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("colour=blue", &d));
  CHECK_MESSAGE("colour");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("verbose", &d));
  CHECK_MESSAGE("verbose");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("isa=auto", nullptr));
  CHECK_MESSAGE("out_device");
  assert_null(d);
}


// Issue 17: a 1 MiB config string gave a 1 MiB message; each shown value is cut to 64
// characters and its length given.
static void long_config_text_is_cut_in_messages(void**) {
  CorayDevice d = nullptr;
  const std::string value(1 << 20, '7');
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create(("threads=" + value).c_str(), &d));
  CHECK_MESSAGE("config threads=7777777777777777777777777777777777777777777777777777777777777777... (1048576 characters)");
  assert_true(std::strlen(coray_last_error()) < 300);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create((std::string(1 << 20, 'k') + "=1").c_str(), &d));
  assert_true(std::strlen(coray_last_error()) < 400);
  CHECK_MESSAGE("(1048576 characters)");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create(std::string(1 << 20, 'x').c_str(), &d));
  assert_true(std::strlen(coray_last_error()) < 300);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create(("isa=" + value).c_str(), &d));
  assert_true(std::strlen(coray_last_error()) < 300);
  assert_null(d);
}

// The limits of coray.h "Limits" are config keys; bad values name the key and range.
static void config_sets_the_read_limits(void**) {
  CorayDevice d = nullptr;
  CHECK_OK(coray_device_create("max_file_bytes=1000, max_image_texels=64,max_mesh_triangles=10,"
                               "max_polygon_vertices=5,max_json_depth=8",
                               &d));
  CHECK_OK(coray_release(d));
  d = nullptr;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("max_file_bytes=0", &d));
  CHECK_MESSAGE("config max_file_bytes=0: expected an integer in [1, 1099511627776]");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("max_image_texels=268435457", &d));
  CHECK_MESSAGE("max_image_texels=268435457: expected an integer in [1, 268435456]");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("max_polygon_vertices=2", &d));
  CHECK_MESSAGE("max_polygon_vertices=2: expected an integer in [3, ");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("max_json_depth=513", &d));
  CHECK_MESSAGE("max_json_depth=513: expected an integer in [1, 512]");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("max_mesh_triangles=1x", &d));
  CHECK_MESSAGE("max_mesh_triangles=1x");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("max_files=1", &d));
  CHECK_MESSAGE("expected isa, threads, verbose, max_file_bytes, max_image_texels, max_mesh_triangles");
  assert_null(d);
}

// Issue 17: after an error callback that made a failing call, coray_last_error()
// returned the inner call's message; and the inner failure is not passed to the
// callback again (a callback whose own call always fails would recurse forever).
struct NestedLog {
  CorayDevice device = nullptr;
  int calls = 0;
  std::string inner_message;
};

static void nested_failure_in_callback_keeps_the_outer_message(void**) {
  NestedLog log;
  CHECK_OK(coray_device_create(nullptr, &log.device));
  CHECK_OK(coray_device_set_error_callback(
      log.device,
      [](void* user, CorayStatus, const char*) {
        auto* l = static_cast<NestedLog*>(user);
        ++l->calls;
        int64_t value = 0;
        if (coray_device_get_property(l->device, CorayDeviceProperty(999), &value) != CORAY_OK)
          l->inner_message = coray_last_error();
      },
      &log));
  int64_t value = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_get_property(log.device, CORAY_DEVICE_PROPERTY_ISA, nullptr));
  assert_int_equal(log.calls, 1);
  assert_true(log.inner_message.find("property = 999 is unknown") != std::string::npos);
  CHECK_MESSAGE("coray_device_get_property: out_value is NULL");
  CHECK_OK(coray_device_get_property(log.device, CORAY_DEVICE_PROPERTY_ISA, &value));
  CHECK_OK(coray_release(log.device));
}

struct CallbackLog {
  int calls = 0;
  CorayStatus status = CORAY_OK;
  std::string message;
};

static void error_callback_receives_failures(void**) {
  CorayDevice d = nullptr;
  CHECK_OK(coray_device_create(nullptr, &d));
  CallbackLog log;
  CHECK_OK(coray_device_set_error_callback(
      d,
      [](void* user, CorayStatus status, const char* message) {
        auto* l = static_cast<CallbackLog*>(user);
        l->calls++;
        l->status = status;
        l->message = message;
      },
      &log));
  CorayGeometry g = nullptr;
  CHECK_OK(coray_geometry_create(d, &g));
  const uint32_t bad[3] = {0, 1, 7};
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  CHECK_OK(coray_geometry_set_vertices(g, v, 3, 0, CORAY_BUFFER_COPY));
  CHECK_OK(coray_geometry_set_indices(g, bad, 1, 0, CORAY_BUFFER_COPY));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_geometry_commit(g));
  assert_int_equal(log.calls, 1);
  assert_int_equal(log.status, CORAY_ERROR_INVALID_ARGUMENT);
  assert_string_equal(log.message.c_str(), coray_last_error());
  CHECK_OK(coray_device_set_error_callback(d, nullptr, nullptr));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_geometry_commit(g));
  assert_int_equal(log.calls, 1);
  CHECK_OK(coray_release(g));
  CHECK_OK(coray_release(d));
}

static void last_error_is_per_thread(void**) {
  CorayDevice d = nullptr;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_device_create("isa=bogus", &d));
  std::string other;
  std::thread t([&] {
    other = coray_last_error();  // nothing failed on this thread yet
    CorayDevice d2 = nullptr;
    coray_device_create("threads=x", &d2);
  });
  t.join();
  assert_string_equal(other.c_str(), "");
  CHECK_MESSAGE("isa=bogus");
}

static void release_twice_and_use_after_release_are_reported(void**) {
  CorayDevice d = nullptr;
  CHECK_OK(coray_device_create(nullptr, &d));
  CorayGeometry g = nullptr;
  CHECK_OK(coray_geometry_create(d, &g));
  CHECK_OK(coray_retain(g));
  CHECK_OK(coray_release(g));  // back to one reference
  CHECK_OK(coray_release(g));  // dead now
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_release(g));
  CHECK_MESSAGE("not a live handle");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_retain(g));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_geometry_commit(g));
  CHECK_MESSAGE("geometry");
  // A new object reusing the slot does not revive the old handle.
  CorayGeometry g2 = nullptr;
  CHECK_OK(coray_geometry_create(d, &g2));
  assert_ptr_not_equal(g, g2);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_geometry_commit(g));
  CHECK_OK(coray_release(g2));
  CHECK_OK(coray_release(nullptr));  // NULL is a no-op
  CHECK_OK(coray_release(d));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_release(d));
}

static void wrong_handle_type_and_garbage_are_reported(void**) {
  CorayDevice d = nullptr;
  CHECK_OK(coray_device_create(nullptr, &d));
  CorayScene s = nullptr;
  CHECK_OK(coray_scene_create(d, &s));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_geometry_commit(reinterpret_cast<CorayGeometry>(s)));
  CHECK_MESSAGE("is a CorayScene, expected a CorayGeometry");
  int local = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_commit(reinterpret_cast<CorayScene>(&local)));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_release(&local));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_commit(nullptr));
  CHECK_MESSAGE("scene is NULL");
  CHECK_OK(coray_release(s));
  CHECK_OK(coray_release(d));
}

static void objects_keep_their_device_alive(void**) {
  CorayDevice d = nullptr;
  CHECK_OK(coray_device_create(nullptr, &d));
  Mesh box = make_box(-1, 1);
  CorayGeometry g = make_geometry(d, box);
  CorayInstance inst = nullptr;
  CHECK_OK(coray_instance_create(d, g, &inst));
  CorayScene s = nullptr;
  CHECK_OK(coray_scene_create(d, &s));
  uint32_t id = 99;
  CHECK_OK(coray_scene_attach_instance(s, inst, &id));
  assert_int_equal(id, 0);
  // Release everything but the scene: it still works.
  CHECK_OK(coray_release(inst));
  CHECK_OK(coray_release(g));
  CHECK_OK(coray_release(d));
  CHECK_OK(coray_scene_commit(s));
  CorayRay ray = make_ray(0, 0, -5, 0, 0, 1);
  CorayHit hit;
  CHECK_OK(coray_intersect1(s, &ray, &hit));
  assert_float_equal(hit.t, 4.0f, 1e-5f);
  CHECK_OK(coray_release(s));
}

static void releasing_the_device_handle_clears_its_callback(void**) {
  CorayDevice d = nullptr;
  CHECK_OK(coray_device_create(nullptr, &d));
  CallbackLog log;
  CHECK_OK(coray_device_set_error_callback(
      d, [](void* user, CorayStatus, const char*) { static_cast<CallbackLog*>(user)->calls++; }, &log));
  CorayScene s = nullptr;
  CHECK_OK(coray_scene_create(d, &s));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_flags(s, 0x100));
  assert_int_equal(log.calls, 1);
  CHECK_OK(coray_release(d));  // the scene keeps the device alive, without the callback
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_flags(s, 0x100));
  assert_int_equal(log.calls, 1);
  CHECK_OK(coray_release(s));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(version_matches_header),
      cmocka_unit_test(default_device_picks_widest_isa),
      cmocka_unit_test(config_selects_each_supported_isa),
      cmocka_unit_test(bad_config_is_rejected_with_the_value),
      cmocka_unit_test(long_config_text_is_cut_in_messages),
      cmocka_unit_test(config_sets_the_read_limits),
      cmocka_unit_test(nested_failure_in_callback_keeps_the_outer_message),
      cmocka_unit_test(error_callback_receives_failures),
      cmocka_unit_test(last_error_is_per_thread),
      cmocka_unit_test(release_twice_and_use_after_release_are_reported),
      cmocka_unit_test(wrong_handle_type_and_garbage_are_reported),
      cmocka_unit_test(objects_keep_their_device_alive),
      cmocka_unit_test(releasing_the_device_handle_clears_its_callback),
  };
  return cmocka_run_group_tests_name("CorayDevice", tests, nullptr, nullptr);
}
