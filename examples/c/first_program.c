#include <coray/coray.h>
#include <math.h>
#include <stdio.h>

int main(void) {
  static const float vertices[9] = {-1, -1, 0,  1, -1, 0,  0, 1, 0};
  static const uint32_t indices[3] = {0, 1, 2};
  CorayDevice device;
  CorayGeometry triangle;
  CorayInstance instance;
  CorayScene scene;
  uint32_t instance_id;

  if (coray_device_create("isa=auto", &device) != CORAY_OK) {
    fprintf(stderr, "%s\n", coray_last_error());
    return 1;
  }
  coray_geometry_create(device, &triangle);
  coray_geometry_set_vertices(triangle, vertices, 3, 0, CORAY_BUFFER_COPY);
  coray_geometry_set_indices(triangle, indices, 1, 0, CORAY_BUFFER_COPY);
  if (coray_geometry_commit(triangle) != CORAY_OK) {
    fprintf(stderr, "%s\n", coray_last_error());  /* names the bad entry */
    return 1;
  }
  coray_instance_create(device, triangle, &instance);
  coray_scene_create(device, &scene);
  coray_scene_attach_instance(scene, instance, &instance_id);
  coray_scene_commit(scene);

  /* A packet of 4 parallel rays along +z (SoA, 16-byte aligned). */
  CorayRay4 rays;
  CorayHit4 hits;
  int32_t valid[4] = {-1, -1, -1, -1};
  for (int i = 0; i < 4; ++i) {
    rays.org_x[i] = -0.3f + 0.2f * i; rays.org_y[i] = 0; rays.org_z[i] = -2;
    rays.dir_x[i] = 0; rays.dir_y[i] = 0; rays.dir_z[i] = 1;
    rays.tnear[i] = 0; rays.tfar[i] = INFINITY;
  }
  coray_intersect4(valid, scene, &rays, &hits);
  for (int i = 0; i < 4; ++i)
    printf("lane %d: t = %g, triangle %u\n", i, hits.t[i], hits.primitive_id[i]);

  coray_release(scene);
  coray_release(instance);
  coray_release(triangle);
  coray_release(device);
  return 0;
}
