// The table of trilinear texture kernels of one ISA (texture_kernels_isa.cpp, only
// instantiations of texture_sample.h).
#pragma once
#include <cstddef>

#include "texture/mip_pyramid.h"

namespace coray {

// Structure-of-arrays lookups: count entries of u, v, footprint in; r, g, b, a out.
struct TextureLookups {
  const float* u = nullptr;
  const float* v = nullptr;
  const float* footprint = nullptr;  // level-0 texels (see texture_sample.h)
  float* r = nullptr;
  float* g = nullptr;
  float* b = nullptr;
  float* a = nullptr;
  std::size_t count = 0;
};

using TextureSampleFn = void (*)(const MipView& texture, WrapMode wrap_u, WrapMode wrap_v, const TextureLookups& lookups);

struct TextureKernels {
  const char* isa_name;  // "scalar", "sse4", "avx2", "avx512"
  int native_width;      // 1, 4, 8, 16
  // sample[k] processes packets of width[k] lanes, asked for as 1, 4, 8, 16 (k = 0..3);
  // an ISA without a width uses its widest one below it (scalar: 1 for all).
  TextureSampleFn sample[4];
  int width[4];
  TextureSampleFn sample_native;
};

// Defined in texture_kernels_isa.cpp, once per ISA; the device's table
// (render/isa_kernels.h) holds the one the CPU runs.
const TextureKernels* texture_kernels_scalar();
const TextureKernels* texture_kernels_sse4();
const TextureKernels* texture_kernels_avx2();
const TextureKernels* texture_kernels_avx512();

}  // namespace coray
