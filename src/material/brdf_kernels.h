// The table of tabulated-BRDF kernels of one ISA (brdf_kernels_isa.cpp, only
// instantiations of brdf_table_eval.h).
// Code outside the ISA translation units evaluates tables through these.
#pragma once
#include <cstddef>

#include "material/brdf_table.h"

namespace coray {

// Structure-of-arrays direction pairs in the local shading frame (normal +Z, tangent
// +X; unit vectors pointing away from the surface): count entries of each in, r, g, b
// out (1/sr). in and out may not overlap.
struct BrdfQueries {
  const float* wi_x = nullptr;
  const float* wi_y = nullptr;
  const float* wi_z = nullptr;
  const float* wo_x = nullptr;
  const float* wo_y = nullptr;
  const float* wo_z = nullptr;
  float* r = nullptr;
  float* g = nullptr;
  float* b = nullptr;
  std::size_t count = 0;
};

// Lookups at given axis coordinates (angles in radians, in the table's axis order:
// coord[0..axis_count-1]), skipping the angles-from-directions step: the binary search
// and the interpolation alone. Every coordinate is accepted (beyond the ends and NaN
// clamp as described in brdf_table.h / brdf_table_eval.h).
struct BrdfCoordQueries {
  const float* coord[4] = {nullptr, nullptr, nullptr, nullptr};
  float* r = nullptr;
  float* g = nullptr;
  float* b = nullptr;
  std::size_t count = 0;
};

using BrdfEvalFn = void (*)(const BrdfTableView& table, const BrdfQueries& queries);
using BrdfEvalCoordFn = void (*)(const BrdfTableView& table, const BrdfCoordQueries& queries);

struct BrdfKernels {
  const char* isa_name;  // "scalar", "sse4", "avx2", "avx512"
  int native_width;      // 1, 4, 8, 16
  // eval[k] processes packets of width[k] lanes, asked for as 1, 4, 8, 16 (k = 0..3);
  // an ISA without a width uses its widest one below it (scalar: 1 for all).
  BrdfEvalFn eval[4];
  BrdfEvalCoordFn eval_coord[4];  // the same widths as eval
  int width[4];
  BrdfEvalFn eval_native;
};

// Defined in brdf_kernels_isa.cpp, once per ISA; the device's table
// (render/isa_kernels.h) holds the one the CPU runs.
const BrdfKernels* brdf_kernels_scalar();
const BrdfKernels* brdf_kernels_sse4();
const BrdfKernels* brdf_kernels_avx2();
const BrdfKernels* brdf_kernels_avx512();

}  // namespace coray
