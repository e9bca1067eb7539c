// coray_scene_set_environment: illuminance under a uniform panorama (E = pi Le), the
// up axis and rotation, misses seeing the panorama, clearing it, and argument errors.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "capi/capi_fixtures.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

CorayTexture make_panorama(CorayDevice device, float top, float bottom, int w = 32, int h = 16) {
  std::vector<float> texels(std::size_t(w) * h * 4);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i)
      for (int c = 0; c < 4; ++c) texels[(std::size_t(j) * w + i) * 4 + c] = c == 3 ? 1.0f : (j < h / 2 ? top : bottom);
  CorayTexture t = nullptr;
  CHECK_OK(coray_texture_create_from_rgba32f(device, uint32_t(w), uint32_t(h), texels.data(), 0, &t));
  return t;
}

void test_uniform_and_up_axis(void**) {
  CorayDevice device = nullptr;
  CHECK_OK(coray_device_create(nullptr, &device));
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_create(device, &scene));
  CorayTexture uniform = make_panorama(device, 3.0f, 3.0f);
  CorayEnvironmentDesc desc{};
  coray_environment_desc_init(&desc);
  desc.samples = 1024;
  CHECK_OK(coray_scene_set_environment(scene, uniform, &desc));
  CHECK_OK(coray_scene_commit(scene));
  const float p[3] = {0, 0, 0}, n[3] = {0.3f, 1.0f, -0.2f};
  float e = 0.0f;
  CHECK_OK(coray_illuminance(scene, p, n, 1, &e, nullptr));
  assert_true(std::fabs(e - kPi * 3.0) < 0.01 * kPi * 3.0);

  // Bright upper half, dark lower half, the zenith put on +Z: a sensor facing +Z gets
  // pi * 5, one facing -Z nothing.
  CorayTexture sky = make_panorama(device, 5.0f, 0.0f);
  desc.up[0] = 0.0f, desc.up[1] = 0.0f, desc.up[2] = 1.0f;
  desc.rotation_degrees = 33.0f;
  CHECK_OK(coray_scene_set_environment(scene, sky, &desc));
  CHECK_OK(coray_scene_commit(scene));
  const float points[6] = {0, 0, 0, 0, 0, 0}, normals[6] = {0, 0, 1, 0, 0, -1};
  float lux[2];
  CHECK_OK(coray_illuminance(scene, points, normals, 2, lux, nullptr));
  assert_true(std::fabs(lux[0] - kPi * 5.0) < 0.01 * kPi * 5.0);
  assert_true(lux[1] < 1e-3f);

  // Misses see the panorama: a camera looking up (+Z) sees 5 cd/m^2.
  CorayCameraDesc cd{};
  coray_camera_desc_init(&cd);
  cd.position[2] = 0.0f;
  cd.look_at[0] = 0.0f, cd.look_at[1] = 0.0f, cd.look_at[2] = 1.0f;
  cd.up[0] = 0.0f, cd.up[1] = 1.0f, cd.up[2] = 0.0f;
  cd.vertical_fov_degrees = 30.0f;
  CorayCamera camera = nullptr;
  CHECK_OK(coray_camera_create(device, &cd, &camera));
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(device, 8, 8, 0, &fb));
  CHECK_OK(coray_render(scene, camera, fb, nullptr, nullptr, nullptr, nullptr));
  void* data = nullptr;
  size_t stride = 0;
  CHECK_OK(coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride));
  const float* px = static_cast<const float*>(data);
  assert_true(px[0] == 5.0f && px[1] == 5.0f && px[3] == 0.0f);

  // Cleared: no light, misses see the background (black).
  CHECK_OK(coray_scene_set_environment(scene, nullptr, nullptr));
  CHECK_OK(coray_scene_commit(scene));
  CHECK_OK(coray_illuminance(scene, points, normals, 1, lux, nullptr));
  assert_true(lux[0] == 0.0f);
  coray_release(fb);
  coray_release(camera);
  coray_release(sky);
  coray_release(uniform);
  coray_release(scene);
  coray_release(device);
}

void test_errors(void**) {
  CorayDevice device = nullptr, other = nullptr;
  CHECK_OK(coray_device_create(nullptr, &device));
  CHECK_OK(coray_device_create(nullptr, &other));
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_create(device, &scene));
  CorayTexture t = make_panorama(device, 1.0f, 1.0f);
  CorayTexture foreign = make_panorama(other, 1.0f, 1.0f);
  CorayEnvironmentDesc desc{};
  coray_environment_desc_init(&desc);
  desc.up[1] = 0.0f;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_environment(scene, t, &desc));
  CHECK_MESSAGE("up is (0, 0, 0)");
  coray_environment_desc_init(&desc);
  desc.samples = 0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_environment(scene, t, &desc));
  CHECK_MESSAGE("samples = 0");
  coray_environment_desc_init(&desc);
  desc.scale = -1.0f;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_environment(scene, t, &desc));
  CHECK_MESSAGE("scale");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_environment(scene, foreign, nullptr));
  CHECK_MESSAGE("another device");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_environment(scene, reinterpret_cast<CorayTexture>(scene), nullptr));
  desc.struct_size = 4;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_environment(scene, t, &desc));
  // A negative texel.
  std::vector<float> texels(4 * 4 * 2, 1.0f);
  texels[6] = -2.0f;
  CorayTexture negative = nullptr;
  if (coray_texture_create_from_rgba32f(device, 4, 2, texels.data(), 0, &negative) == CORAY_OK) {
    CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_environment(scene, negative, nullptr));
    CHECK_MESSAGE("not a finite radiance");
    coray_release(negative);
  }
  coray_release(foreign);
  coray_release(t);
  coray_release(scene);
  coray_release(other);
  coray_release(device);
}

// The JSON "environment" key: a panorama written as EXR, loaded with the scene.
void test_scene_file(void**) {
  CorayDevice device = nullptr;
  CHECK_OK(coray_device_create(nullptr, &device));
  CorayFramebuffer fb = nullptr;
  CHECK_OK(coray_framebuffer_create(device, 16, 8, 0, &fb));
  void* data = nullptr;
  size_t stride = 0;
  CHECK_OK(coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride));
  for (int y = 0; y < 8; ++y) {
    float* row = reinterpret_cast<float*>(static_cast<char*>(data) + std::size_t(y) * stride);
    for (int x = 0; x < 16; ++x) row[4 * x] = row[4 * x + 1] = row[4 * x + 2] = row[4 * x + 3] = 2.0f;
  }
  const std::string exr = test_file("environment_uniform.exr");
  CHECK_OK(coray_framebuffer_write_exr(fb, exr.c_str(), CORAY_EXR_FLOAT));
  const std::string json = test_file("environment_scene.json");
  FILE* f = std::fopen(json.c_str(), "w");
  assert_non_null(f);
  std::fprintf(f, "{\"environment\": {\"file\": \"environment_uniform.exr\", \"scale\": 1.5, \"up\": [0, 0, 1], "
                  "\"samples\": 4096}}\n");
  std::fclose(f);
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_load(device, json.c_str(), &scene, nullptr, nullptr, nullptr));
  const float p[3] = {0, 0, 0}, n[3] = {0, 0, 1};
  float e = 0.0f;
  CHECK_OK(coray_illuminance(scene, p, n, 1, &e, nullptr));
  if (std::fabs(e - kPi * 3.0) >= 0.01 * kPi * 3.0) std::fprintf(stderr, "illuminance %g, expected %g\n", e, kPi * 3.0);
  assert_true(std::fabs(e - kPi * 3.0) < 0.01 * kPi * 3.0);
  // A bad key is a parse error naming it.
  f = std::fopen(json.c_str(), "w");
  std::fprintf(f, "{\"environment\": {\"file\": \"environment_uniform.exr\", \"rotation\": 3}}\n");
  std::fclose(f);
  CorayScene bad = nullptr;
  CHECK_STATUS(CORAY_ERROR_PARSE, coray_scene_load(device, json.c_str(), &bad, nullptr, nullptr, nullptr));
  CHECK_MESSAGE("rotation");
  coray_release(scene);
  coray_release(fb);
  coray_release(device);
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {cmocka_unit_test(test_uniform_and_up_axis), cmocka_unit_test(test_errors),
                              cmocka_unit_test(test_scene_file)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
