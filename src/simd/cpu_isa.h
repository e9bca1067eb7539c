// Which instruction sets this CPU runs: the one definition, keyed by the public ISA
// enum, of what each ISA's kernels need. It is exactly the set of instructions the
// build enables for that ISA's units (CMakeLists.txt, CORAY_ISA_FLAGS_<isa>), read
// with CPUID and XGETBV (the OS must save the AVX / AVX-512 register state):
//   CORAY_ISA_SCALAR  always
//   CORAY_ISA_SSE4    SSE4.2, POPCNT
//   CORAY_ISA_AVX2    + AVX2, FMA, BMI1, BMI2, LZCNT, F16C; YMM state saved
//   CORAY_ISA_AVX512  + AVX-512 F, DQ, BW, VL, CD; ZMM and opmask state saved
#pragma once
#include <cstdint>

#include "coray/coray.h"

namespace coray {

// The four ISAs, narrowest first.
inline constexpr CorayIsa kAllIsas[4] = {CORAY_ISA_SCALAR, CORAY_ISA_SSE4, CORAY_ISA_AVX2, CORAY_ISA_AVX512};

// True when the CPU runs kernels compiled for `isa` (false for values outside the enum).
bool cpu_runs(CorayIsa isa);
// Bit set of the ISAs the CPU runs: 1 scalar, 2 sse4, 4 avx2, 8 avx512
// (CORAY_DEVICE_PROPERTY_CPU_ISAS).
uint32_t cpu_isa_bits();
// The widest ISA the CPU runs.
CorayIsa cpu_best_isa();

// "scalar", "sse4", "avx2", "avx512"; "unknown" for other values.
const char* isa_name(CorayIsa isa);
// The inverse of isa_name (also "sse4.2"); false for other names or null.
bool isa_from_name(const char* name, CorayIsa* isa);
// Lanes of the ISA's native packet: 1, 4, 8, 16 (0 for other values).
int isa_native_width(CorayIsa isa);

}  // namespace coray
