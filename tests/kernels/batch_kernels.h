// Batch kernels for the suites and benches: per ISA, stream loops over the library's
// per-packet lookups of three families (texture/texture_sample.h,
// material/brdf_table_eval.h, light/goniometric_eval.h). The renderer inlines those
// lookups in its shading kernels; these tables run them on arrays, W lanes at a time,
// so that every ISA and width can be checked against the scalar references and timed.
// batch_kernels_isa.cpp is compiled once per ISA exactly as the library's kernels are
// (CMakeLists.txt, simd/isa_unit.h), into a static archive that only the test and bench
// programs link; tests/isa_kernel_lookup.h looks the tables up by ISA name.
#pragma once
#include <cstddef>
#include <cstdint>

#include "coray/coray.h"
#include "light/goniometric.h"
#include "material/brdf_table.h"
#include "texture/mip_pyramid.h"

namespace coray {

// Every stream is evaluated in packets of W lanes with a masked tail (nothing read or
// written past count). Entry k of a family serves requests for 1, 4, 8, 16 lanes
// (k = 0..3) with packets of width[k] lanes; an ISA without a width uses its widest one
// below it (scalar: 1 for all).

// ---------------------------------------------------------------------------
// Trilinear texture lookups (texture_sample.h sample_trilinear)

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
  TextureSampleFn sample[4];
  int width[4];
  TextureSampleFn sample_native;
};

// ---------------------------------------------------------------------------
// Tabulated BRDFs (brdf_table_eval.h brdf_table_eval, brdf_locate, brdf_interpolate)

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
  BrdfEvalFn eval[4];             // the table's kind is chosen once per stream
  BrdfEvalCoordFn eval_coord[4];  // the same widths as eval
  int width[4];
};

// ---------------------------------------------------------------------------
// Goniometric webs (goniometric_eval.h goniometric_intensity_world,
// goniometric_intensity_deg, goniometric_locate)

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
  GoniometricIntensityFn intensity[4];
  GoniometricAnglesFn intensity_deg[4];
  GoniometricLocateFn locate[4];
  int width[4];
  GoniometricIntensityFn intensity_native;
};

// ---------------------------------------------------------------------------

// The three families of one ISA.
struct BatchKernels {
  TextureKernels texture;
  BrdfKernels brdf;
  GoniometricKernels goniometric;
};

// The tables of `isa`, or null when the CPU does not run it (or isa is not an ISA).
const BatchKernels* batch_kernels(CorayIsa isa);

// Defined in batch_kernels_isa.cpp, once per ISA; call them only through
// batch_kernels, which checks that the CPU runs the ISA.
const BatchKernels* batch_kernels_scalar();
const BatchKernels* batch_kernels_sse4();
const BatchKernels* batch_kernels_avx2();
const BatchKernels* batch_kernels_avx512();

}  // namespace coray
