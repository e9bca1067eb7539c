// Shared parts of the libFuzzer targets (tests/fuzz/README.md): one device with tight
// limits (coray.h "Limits") so that no input can make a run allocate more than the
// limits allow, and a per-process folder where an input is written as the file a
// path-taking call reads. Every target calls only the public C API.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "coray/coray.h"

namespace coray_fuzz {

// The limits the targets run under: small enough that libFuzzer's rss limit (2 GiB)
// is never reached, large enough for every seed. An image costs about 100 bytes a
// texel while it becomes a texture (the decoded file, float RGBA, the mipmaps) and
// ASan keeps freed memory in per-size caches and its quarantine, so inputs of many
// sizes add up: at 2^22 texels a 30 s texture campaign reached 2.1 GB of RSS (no leak:
// one input repeated stays at 380 MB), at 2^20 it stays far below the limit.
inline const char* kDeviceConfig =
    "threads=1,max_file_bytes=16777216,max_image_texels=1048576,max_mesh_triangles=2000000,"
    "max_polygon_vertices=100000,max_json_depth=64";

inline CorayDevice device() {
  static CorayDevice d = [] {
    CorayDevice created = nullptr;
    if (coray_device_create(kDeviceConfig, &created) != CORAY_OK) {
      std::fprintf(stderr, "fuzz: cannot create the device: %s\n", coray_last_error());
      std::abort();
    }
    return created;
  }();
  return d;
}

// A folder of this process's own (under TMPDIR or /tmp), removed at exit.
inline const std::string& work_folder() {
  struct Folder {
    std::string path;
    Folder() {
      const char* tmp = std::getenv("TMPDIR");
      path = std::string(tmp && *tmp ? tmp : "/tmp") + "/coray_fuzz_" + std::to_string(getpid());
      std::filesystem::create_directories(path);
    }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder folder;
  return folder.path;
}

// Writes bytes to work_folder()/name and returns the path.
inline std::string write_input(const std::string& name, const uint8_t* data, std::size_t size) {
  const std::string path = work_folder() + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

// A call must return a status from the enum and, on failure, a message.
inline void check_status(CorayStatus status) {
  if (status == CORAY_OK) return;
  if (status < CORAY_OK || status > CORAY_ERROR_INTERNAL || coray_last_error()[0] == '\0') std::abort();
  // An internal error is a bug the fuzzer should report.
  if (status == CORAY_ERROR_INTERNAL) {
    std::fprintf(stderr, "fuzz: internal error: %s\n", coray_last_error());
    std::abort();
  }
}

// Loads the scene file at path and releases what it made.
inline void load_scene(const std::string& path) {
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  const CorayStatus status = coray_scene_load(device(), path.c_str(), &scene, &camera, nullptr, nullptr);
  check_status(status);
  if (status == CORAY_OK) {
    coray_release(camera);
    coray_release(scene);
  }
}

}  // namespace coray_fuzz
