// Internal: the table of tone-mapping kernels of one ISA (tonemap_kernels_isa.cpp,
// instantiations of tonemap_impl.h) and the resolved per-pixel constants. Plain data,
// shared by every ISA; see tonemap.h for the maths.
#pragma once

#include <cstddef>
#include <cstdint>

#include "image/tonemap.h"

namespace coray {

// sRGB rgba8 encoding without dithering (tonemap.h, step 3): entry i is the exact
// IEC 61966-2-1 code of the linear value i / (kSrgb8TableSize - 1), rounded to
// nearest (computed in double); a value v in [0, 1] uses the entry nearest to
// v * (kSrgb8TableSize - 1) (ties to even).
constexpr int kSrgb8TableSize = 8192;
// The table (built once, thread-safe); monotone, entry 0 = 0, last entry = 255.
const uint8_t* srgb8_table();

struct TonemapMapParams {
  TonemapOperator op = TonemapOperator::kClamp;
  TonemapEncoding encoding = TonemapEncoding::kSrgb;
  float scale = 1.0f;       // kReinhard: key / L_avg; kExposure: 2^ev; kClamp: 1
  float inv_white2 = 0.0f;  // kReinhard: 1 / L_white^2
  float inv_gamma = 1.0f / 2.2f;
  bool dither = false;
  const uint8_t* srgb8_codes = nullptr;  // srgb8_table() (kSrgb rgba8 without dither)
};

struct TonemapKernels {
  const char* isa_name;
  int width;  // W of the kernels
  // Mean luminance (sanitised input) of each kLogAverageBlock^2 block of block rows
  // [by0, by1): out[(by - by0) * blocks_x + bx].
  void (*reduce_blocks)(const RgbaImageView& image, int by0, int by1, float* out);
  // sum of log2(delta + v[i]) and max of v[i] over i < n (v[i] >= 0, finite).
  void (*log_sum)(const float* v, std::size_t n, float delta, double* sum, float* max);
  // Rows [y0, y1) of image to dst (row y at dst + y * stride; bytes / floats).
  void (*map_rgba8)(const RgbaImageView& image, int y0, int y1, const TonemapMapParams& params, uint8_t* dst,
                    std::size_t dst_stride);
  void (*map_float)(const RgbaImageView& image, int y0, int y1, const TonemapMapParams& params, float* dst,
                    std::size_t dst_stride);
};

const TonemapKernels* tonemap_kernels_scalar();
const TonemapKernels* tonemap_kernels_sse4();
const TonemapKernels* tonemap_kernels_avx2();
const TonemapKernels* tonemap_kernels_avx512();

}  // namespace coray
