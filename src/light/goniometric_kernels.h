// The table of goniometric lookup kernels of one ISA (goniometric_kernels_isa.cpp,
// only instantiations of goniometric_eval.h). Each entry evaluates a stream of lookups in packets of width[k] lanes.
#pragma once
#include <cstddef>
#include <cstdint>

#include "light/goniometric.h"

namespace coray {

// Unit world directions in (structure of arrays), candela out; the directions are
// rotated by `frame` (luminaire_from_world) before the lookup.
struct GoniometricQueries {
  const float* x = nullptr;
  const float* y = nullptr;
  const float* z = nullptr;
  float* candela = nullptr;
  std::size_t count = 0;
};

// Angles in degrees in (theta from the nadir, phi from +X), candela out.
struct GoniometricAngleQueries {
  const float* theta_deg = nullptr;
  const float* phi_deg = nullptr;
  float* candela = nullptr;
  std::size_t count = 0;
};

// The cell search alone, on one padded angle array (GoniometricView's vertical_deg or
// horizontal_deg with its first step): index and t out (see goniometric_locate).
struct GoniometricCellQueries {
  const float* angles = nullptr;
  int first_step = 0;
  const float* x = nullptr;
  int32_t* index = nullptr;
  float* t = nullptr;
  std::size_t count = 0;
};

using GoniometricIntensityFn = void (*)(const GoniometricView& d, const LuminaireFrame& frame, const GoniometricQueries& q);
using GoniometricAnglesFn = void (*)(const GoniometricView& d, const GoniometricAngleQueries& q);
using GoniometricLocateFn = void (*)(const GoniometricCellQueries& q);

struct GoniometricKernels {
  const char* isa_name;  // "scalar", "sse4", "avx2", "avx512"
  int native_width;      // 1, 4, 8, 16
  // Entry k serves requests for 1, 4, 8, 16 lanes (k = 0..3) with packets of width[k]
  // lanes; an ISA without a width uses its widest one below it (scalar: 1 for all).
  GoniometricIntensityFn intensity[4];
  GoniometricAnglesFn intensity_deg[4];
  GoniometricLocateFn locate[4];
  int width[4];
  GoniometricIntensityFn intensity_native;
};

// Defined in goniometric_kernels_isa.cpp, once per ISA; the device's table
// (render/isa_kernels.h) holds the one the CPU runs.
const GoniometricKernels* goniometric_kernels_scalar();
const GoniometricKernels* goniometric_kernels_sse4();
const GoniometricKernels* goniometric_kernels_avx2();
const GoniometricKernels* goniometric_kernels_avx512();

}  // namespace coray
