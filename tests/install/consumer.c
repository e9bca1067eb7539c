/* A small C99 program against the installed coray: one triangle, one packet. */
#include <coray/coray.h>
#include <math.h>
#include <stdio.h>

#define CHECK(call)                                                        \
  do {                                                                     \
    CorayStatus s_ = (call);                                               \
    if (s_ != CORAY_OK) {                                                  \
      fprintf(stderr, "%s failed: %s\n", #call, coray_last_error());       \
      return 1;                                                            \
    }                                                                      \
  } while (0)

int main(void) {
  static const float vertices[9] = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
  static const uint32_t indices[3] = {0, 1, 2};
  CorayDevice device;
  CorayGeometry geometry;
  CorayInstance instance;
  CorayScene scene;
  uint32_t instance_id;
  CorayRay4 rays;
  CorayHit4 hits;
  int32_t valid[4] = {-1, -1, -1, -1};
  int i;

  if (coray_version_number() / 10000 != CORAY_VERSION_MAJOR) return 1;
  CHECK(coray_device_create(NULL, &device));
  CHECK(coray_geometry_create(device, &geometry));
  CHECK(coray_geometry_set_vertices(geometry, vertices, 3, 0, CORAY_BUFFER_COPY));
  CHECK(coray_geometry_set_indices(geometry, indices, 1, 0, CORAY_BUFFER_COPY));
  CHECK(coray_geometry_commit(geometry));
  CHECK(coray_instance_create(device, geometry, &instance));
  CHECK(coray_scene_create(device, &scene));
  CHECK(coray_scene_attach_instance(scene, instance, &instance_id));
  CHECK(coray_scene_commit(scene));
  for (i = 0; i < 4; ++i) {
    rays.org_x[i] = -0.3f + 0.2f * (float)i;
    rays.org_y[i] = 0.0f;
    rays.org_z[i] = -2.0f;
    rays.tnear[i] = 0.0f;
    rays.dir_x[i] = 0.0f;
    rays.dir_y[i] = 0.0f;
    rays.dir_z[i] = 1.0f;
    rays.tfar[i] = INFINITY;
  }
  CHECK(coray_intersect4(valid, scene, &rays, &hits));
  for (i = 0; i < 4; ++i) {
    if (hits.geometry_id[i] == CORAY_INVALID_ID || fabsf(hits.t[i] - 2.0f) > 1e-5f) {
      fprintf(stderr, "lane %d: unexpected hit t=%g\n", i, hits.t[i]);
      return 1;
    }
  }
  printf("coray %s: packet of 4 hit the triangle at t = %g\n", coray_version(), hits.t[0]);
  coray_release(scene);
  coray_release(instance);
  coray_release(geometry);
  coray_release(device);
  return 0;
}
