// Generic SIMD packet declarations: vfloat<W>, vint<W> (int32 lanes) and vmask<W>.
//
// Each width is a full specialisation in its own header, one per type x width x ISA
// (vfloat4_sse4.h, vint8_avx2.h, vmask16_avx512.h, ...); the W=1 forms in vfloat1.h,
// vint1.h and vmask1.h are plain float/int/bool wrappers, usable in every translation
// unit, and are the reference the wider forms are tested against. simd.h includes the
// widths the current translation unit's ISA allows and defines kNativeWidth.
//
// Conventions shared by every width (see the width headers for the operations):
//   * operators are free functions; comparisons return vmask<W>; select(m, a, b) picks
//     a where m is set;
//   * in masked forms the mask comes first: store(m, p, v), any(valid, m), ...;
//   * vfloat<W>() and vint<W>() leave the lanes uninitialised; vfloat<W>(float),
//     vint<W>(int) and vmask<W>(bool) broadcast and are implicit, so `v + 1.0f` and
//     `select(m, v, 0.0f)` work;
//   * lane iteration: for (uint32_t bits = movemask(m); bits; bits &= bits - 1) {
//       int i = __builtin_ctz(bits); ... }
#pragma once

#include "isa_namespace.h"

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

#if defined(__x86_64__) || defined(__i386__)
// GCC 12 warns "__Y is used uninitialized" inside its own avx512fintrin.h (the
// _mm512_undefined_* helpers, GCC PR 105593) wherever an AVX-512 intrinsic is
// inlined; the warning is located in the header, so silencing it around the include
// is enough.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

#if defined(_MSC_VER)
#define CORAY_SIMD_INLINE __forceinline
#else
#define CORAY_SIMD_INLINE inline __attribute__((always_inline))
#endif

CORAY_ISA_BEGIN

template <int W> struct vfloat;
template <int W> struct vint;
template <int W> struct vmask;

using vfloat1 = vfloat<1>;
using vfloat4 = vfloat<4>;
using vfloat8 = vfloat<8>;
using vfloat16 = vfloat<16>;
using vint1 = vint<1>;
using vint4 = vint<4>;
using vint8 = vint<8>;
using vint16 = vint<16>;
using vmask1 = vmask<1>;
using vmask4 = vmask<4>;
using vmask8 = vmask<8>;
using vmask16 = vmask<16>;

namespace simd_detail {
// Lane bits of a mask with the low W lanes set.
constexpr uint32_t all_bits(int w) { return w >= 32 ? 0xffffffffu : ((1u << w) - 1u); }
}  // namespace simd_detail

CORAY_ISA_END
