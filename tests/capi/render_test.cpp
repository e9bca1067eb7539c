// coray_render: the photometric check (a Lambertian plane under an omni light),
// materials seen through scene commits, textures, progress and cancellation, stats,
// older settings/stats structs, every argument error, and the luminance statistics a
// render leaves for tone mapping.
#include <cstddef>
#include <thread>
#include <vector>

#include "capi/capi_fixtures.h"
#include "capi/framebuffer.h"
#include "capi/handles.h"
#include "image/tonemap.h"

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr uint32_t kSize = 65;       // odd: the centre pixel looks straight down the axis
constexpr float kDistance = 5.0f;    // camera and light at (0, 0, 5), the plane at z = 0
constexpr float kIntensity = 100.0f; // cd

struct Fixture {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
  CorayGeometry plane = nullptr;
  CorayInstance instance = nullptr;
  CorayLight light = nullptr;
  CorayCamera camera = nullptr;
  CorayFramebuffer fb = nullptr;
};

int setup(void** state) {
  auto* f = new Fixture;
  if (coray_device_create(nullptr, &f->device) != CORAY_OK) return -1;
  CHECK_OK(coray_scene_create(f->device, &f->scene));
  // A 20 x 20 square facing +z, with texture coordinates for the texture case.
  Mesh quad = make_quad(10);
  const float uv[8] = {0, 1, 1, 1, 1, 0, 0, 0};
  CHECK_OK(coray_geometry_create(f->device, &f->plane));
  CHECK_OK(coray_geometry_set_vertices(f->plane, quad.vertices.data(), 4, 0, CORAY_BUFFER_COPY));
  CHECK_OK(coray_geometry_set_indices(f->plane, quad.indices.data(), 2, 0, CORAY_BUFFER_COPY));
  CHECK_OK(coray_geometry_set_texcoords(f->plane, uv, 4, 0, CORAY_BUFFER_COPY));
  CHECK_OK(coray_geometry_commit(f->plane));
  CHECK_OK(coray_instance_create(f->device, f->plane, &f->instance));
  uint32_t instance_id;
  CHECK_OK(coray_scene_attach_instance(f->scene, f->instance, &instance_id));
  CorayLightDesc light{};
  coray_light_desc_init(CORAY_LIGHT_OMNI, &light);
  light.position[2] = kDistance;
  light.intensity = kIntensity;
  CHECK_OK(coray_light_create(f->device, &light, &f->light));
  CHECK_OK(coray_scene_attach_light(f->scene, f->light, nullptr));
  CHECK_OK(coray_scene_commit(f->scene));
  CorayCameraDesc camera{};
  coray_camera_desc_init(&camera);  // at (0, 0, 5) looking at the origin
  CHECK_OK(coray_camera_create(f->device, &camera, &f->camera));
  const uint32_t aovs = CORAY_PLANE_DEPTH | CORAY_PLANE_ALBEDO | CORAY_PLANE_PRIMITIVE_ID;
  CHECK_OK(coray_framebuffer_create(f->device, kSize, kSize, aovs, &f->fb));
  *state = f;
  return 0;
}

int teardown(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  for (void* h : {static_cast<void*>(f->fb), static_cast<void*>(f->camera), static_cast<void*>(f->light),
                  static_cast<void*>(f->instance), static_cast<void*>(f->plane), static_cast<void*>(f->scene),
                  static_cast<void*>(f->device)})
    coray_release(h);
  delete f;
  return 0;
}

// Element (x, y) of a plane, `components` values per pixel.
template <class T>
T plane_value(CorayFramebuffer fb, CorayFramebufferPlane plane, uint32_t x, uint32_t y, int components, int c) {
  void* data = nullptr;
  size_t stride = 0;
  CHECK_OK(coray_framebuffer_map(fb, plane, &data, &stride));
  return reinterpret_cast<const T*>(static_cast<const uint8_t*>(data) + y * stride)[x * components + c];
}

float centre_luminance(CorayFramebuffer fb) {
  const uint32_t c = kSize / 2;
  const float r = plane_value<float>(fb, CORAY_PLANE_RGBA, c, c, 4, 0);
  const float g = plane_value<float>(fb, CORAY_PLANE_RGBA, c, c, 4, 1);
  const float b = plane_value<float>(fb, CORAY_PLANE_RGBA, c, c, 4, 2);
  return 0.2126f * r + 0.7152f * g + 0.0722f * b;
}

// L = rho / pi * E with E = I / r^2 at normal incidence.
float expected_luminance(float reflectance) { return reflectance / kPi * kIntensity / (kDistance * kDistance); }

void check_within_one_percent(float got, float expected) {
  if (!(std::fabs(got - expected) <= 0.01f * expected))
    fail_msg("luminance %.6g cd/m^2, expected %.6g (+-1%%)", double(got), double(expected));
}

CorayMaterial grey_material(CorayDevice device, float reflectance, CorayTexture texture = nullptr) {
  CorayMaterialDesc d{};
  coray_material_desc_init(&d);
  d.diffuse[0] = d.diffuse[1] = d.diffuse[2] = reflectance;
  d.diffuse_texture = texture;
  CorayMaterial m = nullptr;
  CHECK_OK(coray_material_create(device, &d, &m));
  return m;
}

void lambertian_plane_under_an_omni_light(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CHECK_OK(coray_render(f->scene, f->camera, f->fb, nullptr, nullptr, nullptr, nullptr));
  check_within_one_percent(centre_luminance(f->fb), expected_luminance(0.8f));  // the default material
  const uint32_t c = kSize / 2;
  assert_float_equal(plane_value<float>(f->fb, CORAY_PLANE_RGBA, c, c, 4, 3), 1.0f, 1e-6f);  // covered
  assert_float_equal(plane_value<float>(f->fb, CORAY_PLANE_DEPTH, c, c, 1, 0), kDistance, 1e-3f);
  assert_float_equal(plane_value<float>(f->fb, CORAY_PLANE_ALBEDO, c, c, 3, 1), 0.8f, 1e-6f);
  const uint32_t primitive = plane_value<uint32_t>(f->fb, CORAY_PLANE_PRIMITIVE_ID, c, c, 1, 0);
  assert_true(primitive == 0 || primitive == 1);
}

void materials_show_after_the_next_scene_commit(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayMaterial half = grey_material(f->device, 0.4f);
  CHECK_OK(coray_geometry_set_material(f->plane, half));
  CHECK_OK(coray_render(f->scene, f->camera, f->fb, nullptr, nullptr, nullptr, nullptr));
  check_within_one_percent(centre_luminance(f->fb), expected_luminance(0.8f));  // not committed yet
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_render(f->scene, f->camera, f->fb, nullptr, nullptr, nullptr, nullptr));
  check_within_one_percent(centre_luminance(f->fb), expected_luminance(0.4f));
  // The instance's own material overrides the geometry's.
  CorayMaterial dark = grey_material(f->device, 0.2f);
  CHECK_OK(coray_instance_set_material(f->instance, dark));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_render(f->scene, f->camera, f->fb, nullptr, nullptr, nullptr, nullptr));
  check_within_one_percent(centre_luminance(f->fb), expected_luminance(0.2f));
  // A material change, too, waits for the commit.
  CorayMaterialDesc d{};
  coray_material_desc_init(&d);
  d.diffuse[0] = d.diffuse[1] = d.diffuse[2] = 0.6f;
  CHECK_OK(coray_material_set(dark, &d));
  CHECK_OK(coray_render(f->scene, f->camera, f->fb, nullptr, nullptr, nullptr, nullptr));
  check_within_one_percent(centre_luminance(f->fb), expected_luminance(0.2f));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_render(f->scene, f->camera, f->fb, nullptr, nullptr, nullptr, nullptr));
  check_within_one_percent(centre_luminance(f->fb), expected_luminance(0.6f));
  CHECK_OK(coray_instance_set_material(f->instance, nullptr));
  CHECK_OK(coray_geometry_set_material(f->plane, nullptr));
  CHECK_OK(coray_release(half));
  CHECK_OK(coray_release(dark));
}

void a_texture_multiplies_the_diffuse_reflectance(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  std::vector<float> texels(8 * 8 * 4, 0.5f);
  CorayTexture t = nullptr;
  CHECK_OK(coray_texture_create_from_rgba32f(f->device, 8, 8, texels.data(), 0, &t));
  CorayMaterial m = grey_material(f->device, 1.0f, t);
  CHECK_OK(coray_release(t));  // the material holds it
  CHECK_OK(coray_instance_set_material(f->instance, m));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_render(f->scene, f->camera, f->fb, nullptr, nullptr, nullptr, nullptr));
  check_within_one_percent(centre_luminance(f->fb), expected_luminance(0.5f));
  CHECK_OK(coray_instance_set_material(f->instance, nullptr));
  CHECK_OK(coray_release(m));
}

struct ProgressLog {
  std::thread::id caller;
  std::vector<float> fractions;
  bool other_thread = false;
  int cancel_at = -1;  // call index at which to ask to stop
};

int log_progress(void* user_data, float fraction) {
  auto* log = static_cast<ProgressLog*>(user_data);
  if (std::this_thread::get_id() != log->caller) log->other_thread = true;
  log->fractions.push_back(fraction);
  return int(log->fractions.size()) - 1 == log->cancel_at ? 1 : 0;
}

void progress_runs_on_the_calling_thread_and_ends_at_one(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer big = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, 300, 200, 0, &big));  // 5 x 4 tiles
  ProgressLog log;
  log.caller = std::this_thread::get_id();
  CorayRenderStats stats;
  stats.struct_size = sizeof stats;
  CHECK_OK(coray_render(f->scene, f->camera, big, nullptr, log_progress, &log, &stats));
  assert_false(log.other_thread);
  assert_true(log.fractions.size() >= 1);
  for (std::size_t i = 1; i < log.fractions.size(); ++i) assert_true(log.fractions[i] >= log.fractions[i - 1]);
  assert_float_equal(log.fractions.back(), 1.0f, 0.0f);
  assert_true(stats.primary_rays >= 300u * 200u);
  assert_true(stats.shadow_rays > 0);
  assert_true(stats.seconds > 0.0);
  CHECK_OK(coray_release(big));
}

void cancelling_through_the_callback(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayFramebuffer big = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, 512, 512, 0, &big));  // 64 tiles
  ProgressLog log;
  log.caller = std::this_thread::get_id();
  log.cancel_at = 0;
  CorayRenderStats stats;
  std::memset(&stats, 0xAB, sizeof stats);
  stats.struct_size = sizeof stats;
  CHECK_STATUS(CORAY_ERROR_CANCELLED, coray_render(f->scene, f->camera, big, nullptr, log_progress, &log, &stats));
  CHECK_MESSAGE("cancel");
  assert_false(log.other_thread);
  // The device works on: the next render succeeds.
  CHECK_OK(coray_render(f->scene, f->camera, big, nullptr, nullptr, nullptr, nullptr));
  CHECK_OK(coray_release(big));
}

struct Reentry {
  CorayScene scene = nullptr;
  CorayStatus commit = CORAY_OK;
  CorayStatus query = CORAY_ERROR_INTERNAL;
  std::string message;
};

int reenter(void* user_data, float) {
  auto* r = static_cast<Reentry*>(user_data);
  r->commit = coray_scene_commit(r->scene);
  r->message = coray_last_error();
  CorayRay ray = make_ray(0, 0, 5, 0, 0, -1);
  CorayHit hit;
  r->query = coray_intersect1(r->scene, &ray, &hit);
  return 0;
}

void callbacks_may_query_but_not_commit_the_scene(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  Reentry r;
  r.scene = f->scene;
  CHECK_OK(coray_render(f->scene, f->camera, f->fb, nullptr, reenter, &r, nullptr));
  assert_int_equal(r.commit, CORAY_ERROR_INVALID_OPERATION);  // it would wait for its own render
  assert_non_null(std::strstr(r.message.c_str(), "this thread is rendering the scene"));
  assert_int_equal(r.query, CORAY_OK);
  CHECK_OK(coray_scene_commit(f->scene));  // after the render, fine
}

void older_settings_and_stats_structs(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayRenderSettings defaults{};
  std::memset(&defaults, 0xCD, sizeof defaults);
  coray_render_settings_init(&defaults);
  assert_int_equal(defaults.struct_size, sizeof(CorayRenderSettings));
  assert_int_equal(defaults.samples_per_pixel, 1);
  assert_int_equal(defaults.max_depth, 5);
  assert_int_equal(defaults.seed, 0);
  assert_float_equal(defaults.background[0], 0.0f, 0.0f);
  assert_float_equal(defaults.ambient[2], 0.0f, 0.0f);
  assert_int_equal(defaults.width, 640);
  assert_int_equal(defaults.height, 480);
  coray_render_settings_init(nullptr);
  // Settings that end before `ambient`: ambient takes its default 0.
  const uint32_t old_size = offsetof(CorayRenderSettings, ambient);
  std::vector<unsigned char> storage(old_size);  // exactly: a read past it is an ASan error
  CorayRenderSettings old = defaults;
  old.struct_size = old_size;
  old.samples_per_pixel = 4;
  std::memcpy(storage.data(), &old, old_size);
  // Stats that end after primary_rays: nothing further is written.
  const uint32_t stats_size = offsetof(CorayRenderStats, shadow_rays);
  std::vector<unsigned char> stats(sizeof(CorayRenderStats), 0xAB);
  std::memcpy(stats.data(), &stats_size, sizeof stats_size);
  CHECK_OK(coray_render(f->scene, f->camera, f->fb, reinterpret_cast<CorayRenderSettings*>(storage.data()), nullptr,
                        nullptr, reinterpret_cast<CorayRenderStats*>(stats.data())));
  check_within_one_percent(centre_luminance(f->fb), expected_luminance(0.8f));
  for (std::size_t i = stats_size; i < stats.size(); ++i) assert_int_equal(stats[i], 0xAB);
  uint64_t primary;
  std::memcpy(&primary, stats.data() + offsetof(CorayRenderStats, primary_rays), sizeof primary);
  assert_true(primary >= uint64_t(kSize) * kSize * 4);  // 4 samples per pixel were read
}

void argument_errors(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  check_handle_errors(f->device, "scene", "CorayScene", [&](void* h) {
    return coray_render(static_cast<CorayScene>(h), f->camera, f->fb, nullptr, nullptr, nullptr, nullptr);
  });
  check_handle_errors(f->device, "camera", "CorayCamera", [&](void* h) {
    return coray_render(f->scene, static_cast<CorayCamera>(h), f->fb, nullptr, nullptr, nullptr, nullptr);
  });
  check_handle_errors(f->device, "framebuffer", "CorayFramebuffer", [&](void* h) {
    return coray_render(f->scene, f->camera, static_cast<CorayFramebuffer>(h), nullptr, nullptr, nullptr, nullptr);
  });
  CorayRenderSettings settings{};
  coray_render_settings_init(&settings);
  settings.samples_per_pixel = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(f->scene, f->camera, f->fb, &settings, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("samples_per_pixel = 0");
  coray_render_settings_init(&settings);
  settings.background[1] = -1;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(f->scene, f->camera, f->fb, &settings, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("background[1] = -1");
  coray_render_settings_init(&settings);
  settings.max_depth = 0x80000000u;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(f->scene, f->camera, f->fb, &settings, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("max_depth = 2147483648 is too large");
  coray_render_settings_init(&settings);
  settings.struct_size = 4;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(f->scene, f->camera, f->fb, &settings, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("settings->struct_size = 4 is too small");
  CorayRenderStats stats;
  stats.struct_size = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_render(f->scene, f->camera, f->fb, nullptr, nullptr, nullptr, &stats));
  CHECK_MESSAGE("stats->struct_size = 0 is too small");
  // A scene never committed.
  CorayScene fresh = nullptr;
  CHECK_OK(coray_scene_create(f->device, &fresh));
  CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_render(fresh, f->camera, f->fb, nullptr, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("not been committed");
  CHECK_OK(coray_release(fresh));
  // Another device's camera and framebuffer.
  CorayDevice other = nullptr;
  CHECK_OK(coray_device_create(nullptr, &other));
  CorayCamera foreign_camera = nullptr;
  CorayFramebuffer foreign_fb = nullptr;
  CHECK_OK(coray_camera_create(other, nullptr, &foreign_camera));
  CHECK_OK(coray_framebuffer_create(other, 4, 4, 0, &foreign_fb));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_render(f->scene, foreign_camera, f->fb, nullptr, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("camera belongs to another device");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_render(f->scene, f->camera, foreign_fb, nullptr, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("framebuffer belongs to another device");
  CHECK_OK(coray_release(foreign_camera));
  CHECK_OK(coray_release(foreign_fb));
  CHECK_OK(coray_release(other));
  // A framebuffer another render holds.
  auto& object = static_cast<coray::FramebufferObject&>(*coray::handle_lookup(f->fb));
  {
    coray::FramebufferObject::Writer busy(object);
    CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_render(f->scene, f->camera, f->fb, nullptr, nullptr, nullptr, nullptr));
    CHECK_MESSAGE("framebuffer is in use by another thread");
  }
}

// Tone mapping after a render reuses the luminance statistics the render gathered tile
// by tile, with the very output of measuring them; once the RGBA plane is mapped (the
// caller may write through it) they are measured again, and a cancelled render leaves
// none.
void tonemap_reuses_the_renders_statistics(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const uint32_t w = 200, h = 130;  // partial tiles and blocks at the right and bottom
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(f->device, w, h, 0, &fb));
  auto& object = static_cast<coray::FramebufferObject&>(*coray::handle_lookup(fb));
  assert_null(object.reusable_blocks());
  CHECK_OK(coray_render(f->scene, f->camera, fb, nullptr, nullptr, nullptr, nullptr));
  assert_non_null(object.reusable_blocks());
  const coray::Framebuffer& image = object.framebuffer();
  const coray::RgbaImageView view{image.rgba(), image.width(), image.height(), image.rgba_stride()};
  auto measured = [&] {  // the same tone mapping with the statistics measured
    coray::TonemapSettings s;
    std::vector<uint8_t> out(std::size_t(w) * h * 4);
    coray::tonemap_to_rgba8(view, s, out.data(), std::size_t(w) * 4);
    return out;
  };
  std::vector<uint8_t> out(std::size_t(w) * h * 4);
  CHECK_OK(coray_framebuffer_tonemap_rgba8(fb, nullptr, out.data(), 0));
  assert_true(out == measured());
  // The plane mapped and brightened 16 times: the statistics follow (Reinhard's output
  // barely changes), where the render's stale ones would have washed the image out.
  void* data = nullptr;
  size_t stride = 0;
  CHECK_OK(coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride));
  assert_null(object.reusable_blocks());
  for (uint32_t y = 0; y < h; ++y) {
    float* row = reinterpret_cast<float*>(static_cast<uint8_t*>(data) + y * stride);
    for (uint32_t i = 0; i < 4 * w; ++i)
      if (i % 4 != 3) row[i] *= 16.0f;
  }
  std::vector<uint8_t> brighter(out.size());
  CHECK_OK(coray_framebuffer_tonemap_rgba8(fb, nullptr, brighter.data(), 0));
  assert_true(brighter == measured());
  int worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i) worst = std::max(worst, std::abs(int(out[i]) - int(brighter[i])));
  assert_true(worst <= 2);
  // Mapped once, never trusted again: the next render's statistics are not reused.
  CHECK_OK(coray_render(f->scene, f->camera, fb, nullptr, nullptr, nullptr, nullptr));
  assert_null(object.reusable_blocks());
  CHECK_OK(coray_release(fb));
  // A cancelled render leaves no statistics.
  CHECK_OK(coray_framebuffer_create(f->device, w, h, 0, &fb));
  auto& second = static_cast<coray::FramebufferObject&>(*coray::handle_lookup(fb));
  CHECK_OK(coray_render(f->scene, f->camera, fb, nullptr, nullptr, nullptr, nullptr));
  assert_non_null(second.reusable_blocks());
  auto stop = [](void*, float) { return 1; };
  CHECK_STATUS(CORAY_ERROR_CANCELLED, coray_render(f->scene, f->camera, fb, nullptr, stop, nullptr, nullptr));
  assert_null(second.reusable_blocks());
  CHECK_OK(coray_release(fb));
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(lambertian_plane_under_an_omni_light, setup, teardown),
      cmocka_unit_test_setup_teardown(materials_show_after_the_next_scene_commit, setup, teardown),
      cmocka_unit_test_setup_teardown(a_texture_multiplies_the_diffuse_reflectance, setup, teardown),
      cmocka_unit_test_setup_teardown(progress_runs_on_the_calling_thread_and_ends_at_one, setup, teardown),
      cmocka_unit_test_setup_teardown(cancelling_through_the_callback, setup, teardown),
      cmocka_unit_test_setup_teardown(callbacks_may_query_but_not_commit_the_scene, setup, teardown),
      cmocka_unit_test_setup_teardown(older_settings_and_stats_structs, setup, teardown),
      cmocka_unit_test_setup_teardown(argument_errors, setup, teardown),
      cmocka_unit_test_setup_teardown(tonemap_reuses_the_renders_statistics, setup, teardown),
  };
  return cmocka_run_group_tests_name("coray_render", tests, nullptr, nullptr);
}
