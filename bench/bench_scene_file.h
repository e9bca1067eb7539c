// A scene file loaded through the C API for a bench (render_bench, visibility_bench):
// its device, scene, camera and settings, released together; and the status check the
// benches share (a bench stops at the first failed call, with the library's message).
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>

#include "coray/coray.h"

namespace coray_bench {

inline void check_ok(const char* program, CorayStatus s, const std::string& what) {
  if (s != CORAY_OK) {
    std::fprintf(stderr, "%s: %s: %s\n", program, what.c_str(), coray_last_error());
    std::exit(1);
  }
}

struct LoadedSceneFile {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  CorayRenderSettings settings{};

  LoadedSceneFile() = default;
  LoadedSceneFile(const LoadedSceneFile&) = delete;
  LoadedSceneFile& operator=(const LoadedSceneFile&) = delete;
  ~LoadedSceneFile() {
    coray_release(camera);
    coray_release(scene);
    coray_release(device);
  }

  // A device of `config`, then the file's scene, camera and settings.
  void load(const char* program, const std::string& config, const std::string& path) {
    check_ok(program, coray_device_create(config.c_str(), &device), "device " + config);
    coray_render_settings_init(&settings);
    check_ok(program, coray_scene_load(device, path.c_str(), &scene, &camera, &settings, nullptr), path);
  }
};

}  // namespace coray_bench
