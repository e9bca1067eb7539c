// Embree's allocations counted by its device memory monitor, for the benches that put
// coray's bytes per triangle beside Embree's (ray_bench, build_bench).
#pragma once
#ifdef CORAY_HAVE_EMBREE
#include <atomic>
#include <cstdint>

#include <sys/types.h>  // ssize_t

#include <embree3/rtcore.h>

// rtcSetDeviceMemoryMonitorFunction(device, EmbreeMemory::monitor, &memory): `bytes`
// then follows every allocation and release of the device.
struct EmbreeMemory {
  std::atomic<int64_t> bytes{0};
  static bool monitor(void* user, ssize_t bytes, bool) {
    static_cast<EmbreeMemory*>(user)->bytes += int64_t(bytes);
    return true;
  }
};
#endif
