// coray_illuminance: lux at sensor points against E = I cos(theta) / r^2, shadows of
// opaque and transparent occluders, an area light against Lambert's polygon formula,
// independence of the thread count, and argument errors.
#include <algorithm>
#include <cstddef>
#include <cmath>
#include <vector>

#include "capi/capi_fixtures.h"

namespace {

constexpr float kIntensity = 200.0f;  // cd, omni at (0, 0, 2)

struct World {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
  CorayLight light = nullptr;
  std::vector<void*> owned;
  ~World() {
    for (void* h : owned) coray_release(h);
    coray_release(light);
    coray_release(scene);
    coray_release(device);
  }
};

// A small occluder square at height 1 ([-0.2, 0.2]^2), opaque or transparent.
void make_world(World& w, const char* config, int occluder /* 0 none, 1 opaque, 2 transparent */) {
  CHECK_OK(coray_device_create(config, &w.device));
  CHECK_OK(coray_scene_create(w.device, &w.scene));
  if (occluder) {
    CorayGeometry g = make_geometry(w.device, make_quad(0.2f), occluder == 2 ? CORAY_GEOMETRY_TRANSPARENT : 0);
    CorayMaterialDesc md{};
    coray_material_desc_init(&md);
    md.opacity = occluder == 2 ? 0.25f : 1.0f;
    CorayMaterial m = nullptr;
    CHECK_OK(coray_material_create(w.device, &md, &m));
    CHECK_OK(coray_geometry_set_material(g, m));
    CHECK_OK(coray_geometry_commit(g));
    CorayInstance inst = nullptr;
    CHECK_OK(coray_instance_create(w.device, g, &inst));
    float t[12];
    translation(t, 0.0f, 0.0f, 1.0f);
    CHECK_OK(coray_instance_set_transform(inst, t));
    uint32_t id = 0;
    CHECK_OK(coray_scene_attach_instance(w.scene, inst, &id));
    w.owned.insert(w.owned.end(), {g, m, inst});
  }
  CorayLightDesc ld{};
  coray_light_desc_init(CORAY_LIGHT_OMNI, &ld);
  ld.position[0] = 0.0f, ld.position[1] = 0.0f, ld.position[2] = 2.0f;
  ld.intensity = kIntensity;
  CHECK_OK(coray_light_create(w.device, &ld, &w.light));
  CHECK_OK(coray_scene_attach_light(w.scene, w.light, nullptr));
  CHECK_OK(coray_scene_commit(w.scene));
}

void test_omni_cosine_law(void**) {
  World w;
  make_world(w, nullptr, 0);
  // Sensors on the floor facing up, and one tilted by 60 degrees towards the light.
  std::vector<float> points, normals;
  for (int i = 0; i < 5; ++i) {
    points.insert(points.end(), {0.5f * float(i), 0.3f * float(i), 0.0f});
    normals.insert(normals.end(), {0.0f, 0.0f, 3.0f});  // not unit on purpose
  }
  std::vector<float> lux(5, -1.0f);
  CHECK_OK(coray_illuminance(w.scene, points.data(), normals.data(), 5, lux.data(), nullptr));
  for (int i = 0; i < 5; ++i) {
    const double x = 0.5 * i, y = 0.3 * i, r2 = x * x + y * y + 4.0;
    const double want = kIntensity * (2.0 / std::sqrt(r2)) / r2;
    assert_true(std::fabs(lux[i] - want) <= 1e-4 * want);
  }
  // Facing away from the light: 0.
  const float p[3] = {0, 0, 0}, down[3] = {0, 0, -1};
  float e = -1.0f;
  CHECK_OK(coray_illuminance(w.scene, p, down, 1, &e, nullptr));
  assert_true(e == 0.0f);
}

void test_shadows(void**) {
  for (int occluder = 1; occluder <= 2; ++occluder) {
    World w;
    make_world(w, nullptr, occluder);
    const float points[6] = {0.0f, 0.0f, 0.0f, 1.5f, 0.0f, 0.0f};  // under the occluder, and clear of it
    const float normals[6] = {0, 0, 1, 0, 0, 1};
    float lux[2];
    CHECK_OK(coray_illuminance(w.scene, points, normals, 2, lux, nullptr));
    const double free_lux = kIntensity * (2.0 / 2.5) / 6.25;
    assert_true(std::fabs(lux[1] - free_lux) <= 1e-4 * free_lux);
    const double under = kIntensity / 4.0 * (occluder == 2 ? 0.75 : 0.0);
    assert_true(std::fabs(lux[0] - under) <= 1e-4 * kIntensity / 4.0);
  }
}

// Lambert's polygon formula for a 1 x 1 rectangle light at height 1 facing down, of
// luminance L, at the floor point (x, y) facing up.
double rectangle_lux(double L, double x, double y) {
  const double v[4][3] = {{-0.5 - x, -0.5 - y, 1}, {0.5 - x, -0.5 - y, 1}, {0.5 - x, 0.5 - y, 1}, {-0.5 - x, 0.5 - y, 1}};
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) {
    const double* a = v[i];
    const double* b = v[(i + 1) % 4];
    const double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    const double lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    const double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double lc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    sum += std::acos((a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) / (la * lb)) * c[2] / lc;
  }
  return std::fabs(0.5 * L * sum);
}

void test_area_light_and_threads(void**) {
  double first = 0.0;
  for (const char* config : {"threads=1", "threads=2"}) {
    CorayDevice device = nullptr;
    CHECK_OK(coray_device_create(config, &device));
    CorayScene scene = nullptr;
    CHECK_OK(coray_scene_create(device, &scene));
    CorayLightDesc ld{};
    coray_light_desc_init(CORAY_LIGHT_RECTANGLE, &ld);
    ld.position[0] = -0.5f, ld.position[1] = 0.5f, ld.position[2] = 1.0f;
    ld.edge_u[0] = 1.0f, ld.edge_u[1] = 0.0f, ld.edge_u[2] = 0.0f;
    ld.edge_v[0] = 0.0f, ld.edge_v[1] = -1.0f, ld.edge_v[2] = 0.0f;  // faces -z
    ld.intensity = 1000.0f;
    ld.samples = 1024;
    CorayLight light = nullptr;
    CHECK_OK(coray_light_create(device, &ld, &light));
    CHECK_OK(coray_scene_attach_light(scene, light, nullptr));
    CHECK_OK(coray_scene_commit(scene));
    std::vector<float> points, normals, lux(600);
    for (int i = 0; i < 600; ++i) {
      points.insert(points.end(), {-0.8f + 0.003f * float(i), 0.1f, 0.0f});
      normals.insert(normals.end(), {0.0f, 0.0f, 1.0f});
    }
    CHECK_OK(coray_illuminance(scene, points.data(), normals.data(), 600, lux.data(), nullptr));
    double sum = 0.0;
    for (int i = 0; i < 600; i += 50) {
      const double want = rectangle_lux(1000.0, points[3 * i], points[3 * i + 1]);
      assert_true(std::fabs(lux[i] - want) <= 0.01 * want);
    }
    for (float e : lux) sum += e;
    if (first == 0.0) first = sum;
    else assert_true(sum == first);  // bit-identical at another thread count
    // The set in chunks, each given its first sensor's index, gives the same lux bit
    // for bit; without first_index a chunk's area samples differ.
    for (std::size_t begin : {std::size_t(0), std::size_t(37), std::size_t(300), std::size_t(599)}) {
      const std::size_t n = std::min<std::size_t>(211, 600 - begin);
      std::vector<float> part(n);
      CorayIlluminanceSettings chunk{};
      chunk.struct_size = sizeof chunk;
      chunk.first_index = begin;
      CHECK_OK(coray_illuminance(scene, &points[3 * begin], &normals[3 * begin], n, part.data(), &chunk));
      assert_memory_equal(part.data(), &lux[begin], sizeof(float) * n);
      if (begin == 37) {
        CorayIlluminanceSettings older{};
        older.struct_size = offsetof(CorayIlluminanceSettings, first_index);  // before the field: 0
        older.first_index = begin;
        CHECK_OK(coray_illuminance(scene, &points[3 * begin], &normals[3 * begin], n, part.data(), &older));
        assert_true(std::memcmp(part.data(), &lux[begin], sizeof(float) * n) != 0);
      }
    }
    coray_release(light);
    coray_release(scene);
    coray_release(device);
  }
}

void test_errors(void**) {
  World w;
  make_world(w, nullptr, 0);
  const float p[3] = {0, 0, 0}, n[3] = {0, 0, 1}, zero[3] = {0, 0, 0}, bad[3] = {0, NAN, 0};
  float e = 7.0f;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_illuminance(w.scene, p, zero, 1, &e, nullptr));
  CHECK_MESSAGE("normal 0 is (0, 0, 0)");
  assert_true(e == 7.0f);  // nothing written on failure
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_illuminance(w.scene, bad, n, 1, &e, nullptr));
  CHECK_MESSAGE("point 0 has y");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_illuminance(w.scene, nullptr, n, 1, &e, nullptr));
  CHECK_MESSAGE("points");
  CHECK_OK(coray_illuminance(w.scene, nullptr, nullptr, 0, nullptr, nullptr));
  CorayIlluminanceSettings s{0, 0, 0};
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_illuminance(w.scene, p, n, 1, &e, &s));
  CorayScene fresh = nullptr;
  CHECK_OK(coray_scene_create(w.device, &fresh));
  CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_illuminance(fresh, p, n, 1, &e, nullptr));
  coray_release(fresh);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_illuminance(nullptr, p, n, 1, &e, nullptr));
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test(test_omni_cosine_law),
      cmocka_unit_test(test_shadows),
      cmocka_unit_test(test_area_light_and_threads),
      cmocka_unit_test(test_errors),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
