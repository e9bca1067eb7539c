// Small meshes and helpers shared by the C API suites.
#pragma once
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "coray/coray.h"
#include "test_util.h"

#define CHECK_OK(call)                                                                 \
  do {                                                                                 \
    CorayStatus status_ = (call);                                                      \
    if (status_ != CORAY_OK) fail_msg("%s -> %s: %s", #call, coray_status_name(status_), \
                                      coray_last_error());                             \
  } while (0)

#define CHECK_STATUS(expected, call)                                                       \
  do {                                                                                     \
    CorayStatus status_ = (call);                                                          \
    if (status_ != (expected))                                                             \
      fail_msg("%s -> %s, expected %s (message: %s)", #call, coray_status_name(status_),   \
               coray_status_name(expected), coray_last_error());                           \
  } while (0)

// The last error message contains `part`.
#define CHECK_MESSAGE(part)                                                           \
  do {                                                                                \
    if (!std::strstr(coray_last_error(), (part)))                                     \
      fail_msg("last error '%s' does not contain '%s'", coray_last_error(), (part));  \
  } while (0)

struct Mesh {
  std::vector<float> vertices;     // xyz
  std::vector<uint32_t> indices;  // 3 per triangle
  size_t vertex_count() const { return vertices.size() / 3; }
  size_t triangle_count() const { return indices.size() / 3; }
};

// Axis-aligned box [lo, hi]^3 as 12 outward-facing triangles sharing 8 vertices.
inline Mesh make_box(float lo, float hi) {
  Mesh m;
  for (int i = 0; i < 8; ++i) {
    m.vertices.push_back(i & 1 ? hi : lo);
    m.vertices.push_back(i & 2 ? hi : lo);
    m.vertices.push_back(i & 4 ? hi : lo);
  }
  const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (auto& f : faces) {
    m.indices.insert(m.indices.end(), {f[0], f[1], f[2], f[0], f[2], f[3]});
  }
  return m;
}

// A square [-s, s]^2 in the plane z = 0 as two triangles.
inline Mesh make_quad(float s) {
  Mesh m;
  m.vertices = {-s, -s, 0, s, -s, 0, s, s, 0, -s, s, 0};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// UV sphere of `segments` around the z axis by `rings` from pole to pole, centre c,
// radius r; its triangles wind counter-clockwise seen from outside (Ng points out).
// Coordinates are computed in double and rounded once.
inline Mesh make_sphere(const double c[3], double r, int segments, int rings) {
  Mesh m;
  const double pi = 3.14159265358979323846;
  for (int j = 0; j <= rings; ++j) {
    const double theta = pi * j / rings;
    for (int i = 0; i < segments; ++i) {
      const double phi = 2 * pi * i / segments;
      m.vertices.push_back(float(c[0] + r * std::sin(theta) * std::cos(phi)));
      m.vertices.push_back(float(c[1] + r * std::sin(theta) * std::sin(phi)));
      m.vertices.push_back(float(c[2] + r * std::cos(theta)));
    }
  }
  auto at = [&](int j, int i) { return uint32_t(j * segments + (i % segments)); };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      // Rows 0 and `rings` are the poles (their vertices coincide): one triangle there.
      if (j > 0) m.indices.insert(m.indices.end(), {at(j, i), at(j + 1, i), at(j, i + 1)});
      if (j + 1 < rings) m.indices.insert(m.indices.end(), {at(j, i + 1), at(j + 1, i), at(j + 1, i + 1)});
    }
  return m;
}

inline CorayGeometry make_geometry(CorayDevice device, const Mesh& mesh, uint32_t flags = 0) {
  CorayGeometry g = nullptr;
  CHECK_OK(coray_geometry_create(device, &g));
  CHECK_OK(coray_geometry_set_vertices(g, mesh.vertices.data(), mesh.vertex_count(), 0, CORAY_BUFFER_COPY));
  CHECK_OK(coray_geometry_set_indices(g, mesh.indices.data(), mesh.triangle_count(), 0, CORAY_BUFFER_COPY));
  CHECK_OK(coray_geometry_set_flags(g, flags));
  CHECK_OK(coray_geometry_commit(g));
  return g;
}

// A device, an empty scene and a committed box geometry (-1..1): the CMocka fixture
// of the scene suites (setup_scene_fixture / teardown_scene_fixture).
struct SceneFixture {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
  CorayGeometry box = nullptr;
};

inline int setup_scene_fixture(void** state) {
  auto* f = new SceneFixture;
  *state = f;
  if (coray_device_create(nullptr, &f->device) != CORAY_OK) return -1;
  if (coray_scene_create(f->device, &f->scene) != CORAY_OK) return -1;
  f->box = make_geometry(f->device, make_box(-1, 1));
  return 0;
}

inline int teardown_scene_fixture(void** state) {
  auto* f = static_cast<SceneFixture*>(*state);
  coray_release(f->box);
  coray_release(f->scene);
  coray_release(f->device);
  delete f;
  return 0;
}

inline CorayRay make_ray(float ox, float oy, float oz, float dx, float dy, float dz,
                         float tnear = 0.0f, float tfar = INFINITY) {
  CorayRay r;
  r.org_x = ox; r.org_y = oy; r.org_z = oz; r.tnear = tnear;
  r.dir_x = dx; r.dir_y = dy; r.dir_z = dz; r.tfar = tfar;
  return r;
}

inline void translation(float m[12], float x, float y, float z) {
  const float t[12] = {1, 0, 0, x, 0, 1, 0, y, 0, 0, 1, z};
  std::memcpy(m, t, sizeof t);
}

// A path in the build tree for files the suites write (the folder is created).
inline std::string test_file(const std::string& name) {
  const std::string dir = std::string(CORAY_BINARY_DIR) + "/capi_test_files";
  std::filesystem::create_directories(dir);
  return dir + "/" + name;
}

// A handle that was live once and is dead now (for use-after-free checks).
inline CorayScene dead_scene_handle(CorayDevice device) {
  CorayScene s = nullptr;
  CHECK_OK(coray_scene_create(device, &s));
  CHECK_OK(coray_release(s));
  return s;
}

// The three handle errors every METHOD reports: NULL, dead, and a handle of another
// type (a scene, or for scene arguments a camera). `call(h)` makes the call with h as
// the handle argument named `argument`.
template <class Call>
void check_handle_errors(CorayDevice device, const char* argument, const char* expected_type, Call&& call) {
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, call(nullptr));
  CHECK_MESSAGE((std::string(argument) + " is NULL").c_str());
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, call(dead_scene_handle(device)));
  CHECK_MESSAGE("is not a live handle");
  const bool scene_expected = std::string(expected_type) == "CorayScene";
  void* other = nullptr;
  if (scene_expected) {
    CHECK_OK(coray_camera_create(device, nullptr, reinterpret_cast<CorayCamera*>(&other)));
  } else {
    CHECK_OK(coray_scene_create(device, reinterpret_cast<CorayScene*>(&other)));
  }
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, call(other));
  const std::string expected = std::string(argument) + " is a " + (scene_expected ? "CorayCamera" : "CorayScene") +
                               ", expected a " + expected_type;
  CHECK_MESSAGE(expected.c_str());
  CHECK_OK(coray_release(other));
}
