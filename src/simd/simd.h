// Aggregator: includes every SIMD width the current translation unit's ISA allows and
// defines kNativeWidth, selected from the compiler's ISA macros (the *_sse4.cpp,
// *_avx2.cpp and *_avx512.cpp files get their -m flags from CMake):
//
//   TU ISA                         widths         native  wider-than-native
//   baseline x86-64 (*_scalar.cpp)  1              1
//   SSE4.2   (__SSE4_2__)           1, 4, 8        4       vfloat<8>  = 2 x vfloat<4>
//   AVX2+FMA (__AVX2__)             1, 4, 8, 16    8       vfloat<16> = 2 x vfloat<8>
//   AVX-512F (__AVX512F__)          1, 4, 8, 16    16      (4 and 8 use the SSE/AVX2 code)
//
// All of it lives in coray::CORAY_ISA_NS (see isa_namespace.h).
#pragma once

#include "varying.h"
#include "vfloat1.h"
#include "vint1.h"
#include "vmask1.h"

#if defined(__SSE4_2__)
#include "vfloat4_sse4.h"
#include "vint4_sse4.h"
#include "vmask4_sse4.h"
#endif

#if defined(__AVX512F__)
#include "vfloat8_avx2.h"
#include "vint8_avx2.h"
#include "vmask8_avx2.h"
#include "vfloat16_avx512.h"
#include "vint16_avx512.h"
#include "vmask16_avx512.h"
#elif defined(__AVX2__)
#include "vfloat8_avx2.h"
#include "vint8_avx2.h"
#include "vmask8_avx2.h"
#include "vfloat16_avx2.h"
#include "vint16_avx2.h"
#include "vmask16_avx2.h"
#elif defined(__SSE4_2__)
#include "vfloat8_sse4.h"
#include "vint8_sse4.h"
#include "vmask8_sse4.h"
#endif

CORAY_ISA_BEGIN

#if defined(__AVX512F__)
constexpr int kNativeWidth = 16;
#elif defined(__AVX2__)
constexpr int kNativeWidth = 8;
#elif defined(__SSE4_2__)
constexpr int kNativeWidth = 4;
#else
constexpr int kNativeWidth = 1;
#endif

// The widest packet type this translation unit provides (>= kNativeWidth).
#if defined(__AVX2__)
constexpr int kMaxWidth = 16;
#elif defined(__SSE4_2__)
constexpr int kMaxWidth = 8;
#else
constexpr int kMaxWidth = 1;
#endif

CORAY_ISA_END
