// vint<16> for AVX-512F: sixteen int32 lanes in __m512i. Arithmetic wraps modulo 2^32;
// shift counts outside 0..31 give 0 (<<, srl) or the sign fill (>>).
#pragma once

#include "vint8_avx2.h"
#include "vmask16_avx512.h"

CORAY_ISA_BEGIN

namespace simd_detail {
typedef int32_t v16si __attribute__((vector_size(64)));
}  // namespace simd_detail

template <> struct vint<16> {
  __m512i v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vint() = default;
  CORAY_SIMD_INLINE vint(__m512i a) : v(a) {}
  CORAY_SIMD_INLINE vint(int32_t i) : v(_mm512_set1_epi32(i)) {}
  // Concatenation of two 8-lane vectors (lanes 0..7, then 8..15).
  CORAY_SIMD_INLINE vint(const vint8& lo, const vint8& hi) : v(_mm512_inserti64x4(_mm512_castsi256_si512(lo.v), hi.v, 1)) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vint zero() { return _mm512_setzero_si512(); }
  static CORAY_SIMD_INLINE vint one() { return _mm512_set1_epi32(1); }
  static CORAY_SIMD_INLINE vint step() { return _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15); }

  // -------------------------------------------------------------------------
  // Loads (load: 64-byte aligned; masked: inactive lanes are 0 and not read)
  static CORAY_SIMD_INLINE vint load(const int32_t* p) { return _mm512_load_si512(p); }
  static CORAY_SIMD_INLINE vint loadu(const int32_t* p) { return _mm512_loadu_si512(p); }
  static CORAY_SIMD_INLINE vint load(const vmask16& m, const int32_t* p) { return _mm512_maskz_loadu_epi32(m.v, p); }
  static CORAY_SIMD_INLINE vint loadu(const vmask16& m, const int32_t* p) { return _mm512_maskz_loadu_epi32(m.v, p); }
  static CORAY_SIMD_INLINE vint broadcast(const int32_t* p) { return _mm512_set1_epi32(*p); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE int32_t operator[](int i) const { return ((simd_detail::v16si)v)[i]; }
};

CORAY_SIMD_INLINE void insert(vint16& a, int i, int32_t x) {
  a.v = _mm512_mask_set1_epi32(a.v, static_cast<__mmask16>(1u << i), x);
}

// ---------------------------------------------------------------------------
// Stores (store: 64-byte aligned; masked: inactive lanes are not written)
CORAY_SIMD_INLINE void store(int32_t* p, const vint16& a) { _mm512_store_si512(p, a.v); }
CORAY_SIMD_INLINE void storeu(int32_t* p, const vint16& a) { _mm512_storeu_si512(p, a.v); }
CORAY_SIMD_INLINE void store(const vmask16& m, int32_t* p, const vint16& a) { _mm512_mask_storeu_epi32(p, m.v, a.v); }
CORAY_SIMD_INLINE void storeu(const vmask16& m, int32_t* p, const vint16& a) { _mm512_mask_storeu_epi32(p, m.v, a.v); }

// ---------------------------------------------------------------------------
// Operators
CORAY_SIMD_INLINE vint16 operator+(const vint16& a) { return a; }
CORAY_SIMD_INLINE vint16 operator-(const vint16& a) { return _mm512_sub_epi32(_mm512_setzero_si512(), a.v); }
CORAY_SIMD_INLINE vint16 operator+(const vint16& a, const vint16& b) { return _mm512_add_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint16 operator-(const vint16& a, const vint16& b) { return _mm512_sub_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint16 operator*(const vint16& a, const vint16& b) { return _mm512_mullo_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint16 operator&(const vint16& a, const vint16& b) { return _mm512_and_si512(a.v, b.v); }
CORAY_SIMD_INLINE vint16 operator|(const vint16& a, const vint16& b) { return _mm512_or_si512(a.v, b.v); }
CORAY_SIMD_INLINE vint16 operator^(const vint16& a, const vint16& b) { return _mm512_xor_si512(a.v, b.v); }
CORAY_SIMD_INLINE vint16 operator~(const vint16& a) { return _mm512_xor_si512(a.v, _mm512_set1_epi32(-1)); }
// andnot(a, b) = ~a & b
CORAY_SIMD_INLINE vint16 andnot(const vint16& a, const vint16& b) { return _mm512_andnot_si512(a.v, b.v); }
CORAY_SIMD_INLINE vint16 operator<<(const vint16& a, int n) { return _mm512_sll_epi32(a.v, _mm_cvtsi32_si128(n)); }
// Arithmetic shift right.
CORAY_SIMD_INLINE vint16 operator>>(const vint16& a, int n) { return _mm512_sra_epi32(a.v, _mm_cvtsi32_si128(n)); }
// Logical shift right.
CORAY_SIMD_INLINE vint16 srl(const vint16& a, int n) { return _mm512_srl_epi32(a.v, _mm_cvtsi32_si128(n)); }

CORAY_SIMD_INLINE vint16& operator+=(vint16& a, const vint16& b) { return a = a + b; }
CORAY_SIMD_INLINE vint16& operator-=(vint16& a, const vint16& b) { return a = a - b; }
CORAY_SIMD_INLINE vint16& operator*=(vint16& a, const vint16& b) { return a = a * b; }
CORAY_SIMD_INLINE vint16& operator&=(vint16& a, const vint16& b) { return a = a & b; }
CORAY_SIMD_INLINE vint16& operator|=(vint16& a, const vint16& b) { return a = a | b; }
CORAY_SIMD_INLINE vint16& operator^=(vint16& a, const vint16& b) { return a = a ^ b; }
CORAY_SIMD_INLINE vint16& operator<<=(vint16& a, int n) { return a = a << n; }
CORAY_SIMD_INLINE vint16& operator>>=(vint16& a, int n) { return a = a >> n; }

CORAY_SIMD_INLINE vint16 min(const vint16& a, const vint16& b) { return _mm512_min_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint16 max(const vint16& a, const vint16& b) { return _mm512_max_epi32(a.v, b.v); }

// ---------------------------------------------------------------------------
// Comparisons, select
CORAY_SIMD_INLINE vmask16 operator==(const vint16& a, const vint16& b) { return vmask16::from_kmask(_mm512_cmp_epi32_mask(a.v, b.v, _MM_CMPINT_EQ)); }
CORAY_SIMD_INLINE vmask16 operator!=(const vint16& a, const vint16& b) { return vmask16::from_kmask(_mm512_cmp_epi32_mask(a.v, b.v, _MM_CMPINT_NE)); }
CORAY_SIMD_INLINE vmask16 operator<(const vint16& a, const vint16& b) { return vmask16::from_kmask(_mm512_cmp_epi32_mask(a.v, b.v, _MM_CMPINT_LT)); }
CORAY_SIMD_INLINE vmask16 operator<=(const vint16& a, const vint16& b) { return vmask16::from_kmask(_mm512_cmp_epi32_mask(a.v, b.v, _MM_CMPINT_LE)); }
CORAY_SIMD_INLINE vmask16 operator>(const vint16& a, const vint16& b) { return vmask16::from_kmask(_mm512_cmp_epi32_mask(b.v, a.v, _MM_CMPINT_LT)); }
CORAY_SIMD_INLINE vmask16 operator>=(const vint16& a, const vint16& b) { return vmask16::from_kmask(_mm512_cmp_epi32_mask(b.v, a.v, _MM_CMPINT_LE)); }
CORAY_SIMD_INLINE vint16 select(const vmask16& m, const vint16& a, const vint16& b) { return _mm512_mask_blend_epi32(m.v, b.v, a.v); }

// ---------------------------------------------------------------------------
// Reductions (reduce_add wraps modulo 2^32): the two 8-lane halves are combined first.
CORAY_SIMD_INLINE vint8 lower_half(const vint16& a) { return _mm512_castsi512_si256(a.v); }
CORAY_SIMD_INLINE vint8 upper_half(const vint16& a) { return _mm512_extracti64x4_epi64(a.v, 1); }
CORAY_SIMD_INLINE int32_t reduce_add(const vint16& a) { return reduce_add(lower_half(a) + upper_half(a)); }
CORAY_SIMD_INLINE int32_t reduce_min(const vint16& a) { return reduce_min(min(lower_half(a), upper_half(a))); }
CORAY_SIMD_INLINE int32_t reduce_max(const vint16& a) { return reduce_max(max(lower_half(a), upper_half(a))); }

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vint16 gather(const int32_t* base, const vint16& index) { return _mm512_i32gather_epi32(index.v, base, 4); }
CORAY_SIMD_INLINE vint16 gather(const vmask16& m, const int32_t* base, const vint16& index) {
  return _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), m.v, index.v, base, 4);
}

CORAY_ISA_END
