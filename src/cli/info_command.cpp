#include <cstdio>
#include <cstring>
#include <string>

#include "coray/coray.h"
#include "cli/commands.h"

namespace coray::cli {

int run_info(int argc, char** argv) {
  std::string config = "verbose=0";
  const char* scene_path = nullptr;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--isa") && i + 1 < argc) config += std::string(",isa=") + argv[++i];
    else if (argv[i][0] != '-' && !scene_path) scene_path = argv[i];
    else {
      std::fprintf(stderr, "coray info: unknown option '%s'\n", argv[i]);
      return 2;
    }
  }
  CorayDevice device = nullptr;
  if (coray_device_create(config.c_str(), &device) != CORAY_OK) {
    std::fprintf(stderr, "coray info: %s\n", coray_last_error());
    return 1;
  }
  int64_t isa = 0, width = 0, threads = 0, cpu = 0;
  coray_device_get_property(device, CORAY_DEVICE_PROPERTY_ISA, &isa);
  coray_device_get_property(device, CORAY_DEVICE_PROPERTY_NATIVE_WIDTH, &width);
  coray_device_get_property(device, CORAY_DEVICE_PROPERTY_THREADS, &threads);
  coray_device_get_property(device, CORAY_DEVICE_PROPERTY_CPU_ISAS, &cpu);
  const char* names[] = {"scalar", "sse4", "avx2", "avx512"};
  std::string cpu_list;
  for (int b = 0; b < 4; ++b)
    if (cpu & (1 << b)) cpu_list += std::string(cpu_list.empty() ? "" : ", ") + names[b];
  std::printf("coray %s (header %s)\n", coray_version(), CORAY_VERSION_STRING);
  std::printf("cpu ISAs:   %s\n", cpu_list.c_str());
  std::printf("device ISA: %s, %lld lanes, %lld threads\n",
              isa == 16 ? "avx512" : isa == 8 ? "avx2" : isa == 4 ? "sse4" : "scalar", (long long)width,
              (long long)threads);
  int rc = 0;
  if (scene_path) {
    CorayScene scene = nullptr;
    CorayRenderSettings settings{};
    coray_render_settings_init(&settings);
    if (coray_scene_load(device, scene_path, &scene, nullptr, &settings, nullptr) != CORAY_OK) {
      std::fprintf(stderr, "coray info: %s\n", coray_last_error());
      rc = 1;
    } else {
      CoraySceneInfo info;
      std::memset(&info, 0, sizeof info);
      info.struct_size = sizeof info;
      coray_scene_get_info(scene, &info);
      std::printf("scene %s: %u instances, %llu triangles, top-level build %.3f ms\n", scene_path,
                  info.instance_count, (unsigned long long)info.triangle_count, info.top_build_seconds * 1e3);
      static const char* const kAaNames[] = {"uniform", "off", "adaptive", "adaptive_high"};
      std::printf("render settings: %ux%u, %u spp, aa %s, depth %u\n", settings.width, settings.height,
                  settings.samples_per_pixel, settings.aa_mode < 4 ? kAaNames[settings.aa_mode] : "?",
                  settings.max_depth);
    }
    coray_release(scene);
  }
  coray_release(device);
  return rc;
}

}  // namespace coray::cli
