// Which ISAs the CPU (and OS) support, and the query kernel table for each.
#pragma once
#include <cstdint>

#include "coray/coray.h"
#include "accel/query_kernels.h"

namespace coray {

// Bit set: 1 scalar, 2 sse4, 4 avx2, 8 avx512 (as CORAY_DEVICE_PROPERTY_CPU_ISAS).
uint32_t cpu_isa_bits();
bool cpu_supports(CorayIsa isa);
CorayIsa widest_cpu_isa();
// The kernels of an ISA compiled into this build, or null.
const QueryKernels* kernels_for(CorayIsa isa);

}  // namespace coray
