// The table of query kernels of one ISA. Each ISA's kernels live in
// src/accel/query_kernels_isa.cpp (instantiations only, compiled with that ISA's
// flags); the device's kernel table (render/isa_kernels.h) holds one.
#pragma once
#include <cstddef>
#include <cstdint>

#include "coray/coray.h"
#include "accel/scene_accel.h"

namespace coray {

struct QueryKernels {
  const char* isa_name;  // "scalar", "sse4", "avx2", "avx512"
  int native_width;      // 1, 4, 8, 16

  void (*intersect1)(const SceneAccel& scene, const CorayRay& ray, CorayHit& hit);
  bool (*occluded1)(const SceneAccel& scene, const CorayRay& ray);

  // valid[i] != 0: lane active. Inactive lanes of the outputs are left untouched.
  void (*intersect4)(const SceneAccel&, const int32_t* valid, const CorayRay4&, CorayHit4&);
  void (*intersect8)(const SceneAccel&, const int32_t* valid, const CorayRay8&, CorayHit8&);
  void (*intersect16)(const SceneAccel&, const int32_t* valid, const CorayRay16&, CorayHit16&);
  void (*occluded4)(const SceneAccel&, const int32_t* valid, const CorayRay4&, int32_t* occluded);
  void (*occluded8)(const SceneAccel&, const int32_t* valid, const CorayRay8&, int32_t* occluded);
  void (*occluded16)(const SceneAccel&, const int32_t* valid, const CorayRay16&, int32_t* occluded);

  // count packets of 16 (valid: 16 per packet), traced four at a time as a frustum
  // where their active lanes share an origin and an octant (traverse_packet_array.h).
  void (*intersect_packets16)(const SceneAccel&, const int32_t* valid, const CorayRay16* rays, CorayHit16* hits,
                              std::size_t count);
  void (*occluded_packets16)(const SceneAccel&, const int32_t* valid, const CorayRay16* rays, int32_t* occluded,
                             std::size_t count);

  // Arbitrary rays, regrouped internally into coherent packets of native_width.
  void (*intersect_stream)(const SceneAccel&, const CorayRay* rays, CorayHit* hits, std::size_t count);
  void (*occluded_stream)(const SceneAccel&, const CorayRay* rays, uint8_t* occluded, std::size_t count);

  // All hits up to and including the first opaque one, sorted by t, deduplicated
  // (see coray_intersect_all1). Writes min(total, capacity); returns the total.
  uint32_t (*intersect_all1)(const SceneAccel&, const CorayRay& ray, CorayHit* hits, uint32_t capacity);
};

// Defined in query_kernels_isa.cpp, once per ISA; the device's table
// (render/isa_kernels.h) holds the one the CPU runs.
const QueryKernels* query_kernels_scalar();
const QueryKernels* query_kernels_sse4();
const QueryKernels* query_kernels_avx2();
const QueryKernels* query_kernels_avx512();

}  // namespace coray
