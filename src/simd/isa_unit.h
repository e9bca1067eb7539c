// What a kernel unit knows about the ISA it is compiled for. A file named
// <family>_kernels_isa.cpp is compiled once per ISA (CMakeLists.txt, one object library per
// ISA, as Embree's build compiles its kernels), with that ISA's flags, its inline
// namespace (simd/isa_namespace.h) and CORAY_ISA_<isa> / CORAY_ISA_SUFFIX defined;
// the unit defines its family's entry point CORAY_ISA_ENTRY(family) = family_<isa>,
// e.g. render_kernels_avx2(), which the device's kernel table (render/isa_kernels.h)
// collects.
#pragma once
#include "coray/coray.h"
#include "simd/isa_namespace.h"

#if !defined(CORAY_ISA_SUFFIX)
#error "a *_isa.cpp unit is compiled once per ISA by CMake (CORAY_ISA_SUFFIX undefined)"
#endif

#define CORAY_ISA_CAT2(a, b) a##b
#define CORAY_ISA_CAT(a, b) CORAY_ISA_CAT2(a, b)
// The name of this unit's entry point of a kernel family: family_scalar, ... .
#define CORAY_ISA_ENTRY(family) CORAY_ISA_CAT(family, CORAY_ISA_SUFFIX)

CORAY_ISA_BEGIN

// kUnitWidth: the native packet width. kUnitLanes4/8/16: the packet widths with which
// families that serve several widths answer requests for 4, 8 and 16 lanes (the
// widest the ISA has up to that count; SSE4's 8 is two 4-lane halves, AVX2's 16 two
// 8-lane halves).
#if defined(CORAY_ISA_scalar)
inline constexpr CorayIsa kUnitIsa = CORAY_ISA_SCALAR;
inline constexpr int kUnitWidth = 1, kUnitLanes4 = 1, kUnitLanes8 = 1, kUnitLanes16 = 1;
#elif defined(CORAY_ISA_sse4)
inline constexpr CorayIsa kUnitIsa = CORAY_ISA_SSE4;
inline constexpr int kUnitWidth = 4, kUnitLanes4 = 4, kUnitLanes8 = 8, kUnitLanes16 = 8;
#elif defined(CORAY_ISA_avx2)
inline constexpr CorayIsa kUnitIsa = CORAY_ISA_AVX2;
inline constexpr int kUnitWidth = 8, kUnitLanes4 = 4, kUnitLanes8 = 8, kUnitLanes16 = 16;
#elif defined(CORAY_ISA_avx512)
inline constexpr CorayIsa kUnitIsa = CORAY_ISA_AVX512;
inline constexpr int kUnitWidth = 16, kUnitLanes4 = 4, kUnitLanes8 = 8, kUnitLanes16 = 16;
#else
#error "unknown ISA unit"
#endif
// The table's name for the ISA, as isa_name() (simd/cpu_isa.h) gives it.
inline constexpr const char* kUnitIsaName = CORAY_ISA_SCALAR == kUnitIsa ? "scalar"
                                            : CORAY_ISA_SSE4 == kUnitIsa ? "sse4"
                                            : CORAY_ISA_AVX2 == kUnitIsa ? "avx2"
                                                                         : "avx512";

CORAY_ISA_END
