// The device config string ("isa=avx2,threads=2,verbose=1,max_file_bytes=1000000") and
// its parser (coray.h, coray_device_create, documents the keys).
#pragma once
#include <string>

#include "coray/coray.h"
#include "image/file_read.h"

namespace coray {

struct DeviceConfig {
  CorayIsa isa = CORAY_ISA_FORCE32;  // CORAY_ISA_FORCE32 stands for "auto"
  int threads = 0;                   // 0: all cores
  int verbose = 0;
  ReadLimits limits;                 // max_file_bytes=..., max_image_texels=..., ...
};

// Throws ApiFailure(CORAY_ERROR_INVALID_ARGUMENT) naming the bad key or value.
DeviceConfig parse_device_config(const char* config);

}  // namespace coray
