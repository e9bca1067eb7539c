/* Loads two copies of libcoray in one process and uses both at once. */
#define _GNU_SOURCE /* dlvsym */
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>

#include "coray/coray.h"

typedef CorayStatus (*DeviceCreate)(const char*, CorayDevice*);
typedef CorayStatus (*SceneCreate)(CorayDevice, CorayScene*);
typedef CorayStatus (*SceneCommit)(CorayScene);
typedef CorayStatus (*Intersect1)(CorayScene, const CorayRay*, CorayHit*);
typedef CorayStatus (*Release)(void*);
typedef const char* (*Version)(void);

static int use(const char* path, void** keep) {
  void* lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!lib) { fprintf(stderr, "dlopen %s: %s\n", path, dlerror()); return 1; }
  *keep = lib;
  DeviceCreate device_create = (DeviceCreate)dlsym(lib, "coray_device_create");
  SceneCreate scene_create = (SceneCreate)dlsym(lib, "coray_scene_create");
  SceneCommit scene_commit = (SceneCommit)dlsym(lib, "coray_scene_commit");
  Intersect1 intersect1 = (Intersect1)dlsym(lib, "coray_intersect1");
  Release release = (Release)dlsym(lib, "coray_release");
  Version version = (Version)dlvsym(lib, "coray_version", "CORAY_0");
  if (!device_create || !scene_create || !scene_commit || !intersect1 || !release || !version) {
    fprintf(stderr, "%s: missing symbols (dlvsym CORAY_0)\n", path);
    return 1;
  }
  CorayDevice device = NULL;
  CorayScene scene = NULL;
  if (device_create("threads=1", &device) != CORAY_OK) return 1;
  if (scene_create(device, &scene) != CORAY_OK) return 1;
  if (scene_commit(scene) != CORAY_OK) return 1;
  CorayRay ray = {0, 0, 0, 0, 0, 0, 1, INFINITY};
  CorayHit hit;
  if (intersect1(scene, &ray, &hit) != CORAY_OK || hit.geometry_id != CORAY_INVALID_ID) return 1;
  printf("%s: version %s, empty scene traced\n", path, version());
  release(scene);
  release(device);
  return 0;
}

int main(int argc, char** argv) {
  void* a = NULL;
  void* b = NULL;
  if (argc != 3) return 2;
  if (use(argv[1], &a) || use(argv[2], &b)) return 1;
  if (a == b) { fprintf(stderr, "the two copies were not loaded separately\n"); return 1; }
  printf("two copies of libcoray live in one process\n");
  return 0;
}
