#include <cstdio>
#include <cstring>
#include <string>

#include "c_api/coray.h"
#include "cli/commands.h"

namespace coray::cli {

int run_info(int argc, char** argv) {
  std::string config = "verbose=0";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--isa") && i + 1 < argc) config += std::string(",isa=") + argv[++i];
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
  coray_release(device);
  return 0;
}

}  // namespace coray::cli
