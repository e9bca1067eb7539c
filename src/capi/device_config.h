// The device config string ("isa=avx2,threads=2,verbose=1") and its parser.
#pragma once
#include <string>

#include "coray/coray.h"

namespace coray {

struct DeviceConfig {
  CorayIsa isa = CORAY_ISA_FORCE32;  // CORAY_ISA_FORCE32 stands for "auto"
  int threads = 0;                   // 0: all cores
  int verbose = 0;
};

// Throws ApiFailure(CORAY_ERROR_INVALID_ARGUMENT) naming the bad key or value.
DeviceConfig parse_device_config(const char* config);

}  // namespace coray
