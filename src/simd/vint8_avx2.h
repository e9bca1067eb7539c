// vint<8> for AVX2 (also used by the AVX-512 translation units): eight int32 lanes in
// __m256i. Arithmetic wraps modulo 2^32; shift counts outside 0..31 give 0 (<<, srl)
// or the sign fill (>>).
#pragma once

#include "vint4_sse4.h"
#include "vmask8_avx2.h"

CORAY_ISA_BEGIN

namespace simd_detail {
typedef int32_t v8si __attribute__((vector_size(32)));
}  // namespace simd_detail

template <> struct vint<8> {
  __m256i v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vint() = default;
  CORAY_SIMD_INLINE vint(__m256i a) : v(a) {}
  CORAY_SIMD_INLINE vint(int32_t i) : v(_mm256_set1_epi32(i)) {}
  CORAY_SIMD_INLINE vint(int32_t a, int32_t b, int32_t c, int32_t d, int32_t e, int32_t f, int32_t g, int32_t h)
      : v(_mm256_setr_epi32(a, b, c, d, e, f, g, h)) {}
  // Concatenation of two 4-lane vectors (lanes 0..3, then 4..7).
  CORAY_SIMD_INLINE vint(const vint4& lo, const vint4& hi) : v(_mm256_inserti128_si256(_mm256_castsi128_si256(lo.v), hi.v, 1)) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vint zero() { return _mm256_setzero_si256(); }
  static CORAY_SIMD_INLINE vint one() { return _mm256_set1_epi32(1); }
  static CORAY_SIMD_INLINE vint step() { return _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7); }

  // -------------------------------------------------------------------------
  // Loads (load: 32-byte aligned; masked: inactive lanes are 0 and not read)
  static CORAY_SIMD_INLINE vint load(const int32_t* p) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(p)); }
  static CORAY_SIMD_INLINE vint loadu(const int32_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
  static CORAY_SIMD_INLINE vint loadu(const vmask8& m, const int32_t* p) { return _mm256_maskload_epi32(p, m.vi()); }
  static CORAY_SIMD_INLINE vint load(const vmask8& m, const int32_t* p) { return _mm256_maskload_epi32(p, m.vi()); }
  static CORAY_SIMD_INLINE vint broadcast(const int32_t* p) { return _mm256_set1_epi32(*p); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE int32_t operator[](int i) const { return ((simd_detail::v8si)v)[i]; }
};

CORAY_SIMD_INLINE void insert(vint8& a, int i, int32_t x) {
  simd_detail::v8si t = (simd_detail::v8si)a.v;
  t[i] = x;
  a.v = (__m256i)t;
}

// ---------------------------------------------------------------------------
// Stores (store: 32-byte aligned; masked: inactive lanes are not written)
CORAY_SIMD_INLINE void store(int32_t* p, const vint8& a) { _mm256_store_si256(reinterpret_cast<__m256i*>(p), a.v); }
CORAY_SIMD_INLINE void storeu(int32_t* p, const vint8& a) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), a.v); }
CORAY_SIMD_INLINE void store(const vmask8& m, int32_t* p, const vint8& a) { _mm256_maskstore_epi32(p, m.vi(), a.v); }
CORAY_SIMD_INLINE void storeu(const vmask8& m, int32_t* p, const vint8& a) { _mm256_maskstore_epi32(p, m.vi(), a.v); }

// ---------------------------------------------------------------------------
// Operators
CORAY_SIMD_INLINE vint8 operator+(const vint8& a) { return a; }
CORAY_SIMD_INLINE vint8 operator-(const vint8& a) { return _mm256_sub_epi32(_mm256_setzero_si256(), a.v); }
CORAY_SIMD_INLINE vint8 operator+(const vint8& a, const vint8& b) { return _mm256_add_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint8 operator-(const vint8& a, const vint8& b) { return _mm256_sub_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint8 operator*(const vint8& a, const vint8& b) { return _mm256_mullo_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint8 operator&(const vint8& a, const vint8& b) { return _mm256_and_si256(a.v, b.v); }
CORAY_SIMD_INLINE vint8 operator|(const vint8& a, const vint8& b) { return _mm256_or_si256(a.v, b.v); }
CORAY_SIMD_INLINE vint8 operator^(const vint8& a, const vint8& b) { return _mm256_xor_si256(a.v, b.v); }
CORAY_SIMD_INLINE vint8 operator~(const vint8& a) { return _mm256_xor_si256(a.v, _mm256_set1_epi32(-1)); }
// andnot(a, b) = ~a & b
CORAY_SIMD_INLINE vint8 andnot(const vint8& a, const vint8& b) { return _mm256_andnot_si256(a.v, b.v); }
CORAY_SIMD_INLINE vint8 operator<<(const vint8& a, int n) { return _mm256_sll_epi32(a.v, _mm_cvtsi32_si128(n)); }
// Arithmetic shift right.
CORAY_SIMD_INLINE vint8 operator>>(const vint8& a, int n) { return _mm256_sra_epi32(a.v, _mm_cvtsi32_si128(n)); }
// Logical shift right.
CORAY_SIMD_INLINE vint8 srl(const vint8& a, int n) { return _mm256_srl_epi32(a.v, _mm_cvtsi32_si128(n)); }

CORAY_SIMD_INLINE vint8& operator+=(vint8& a, const vint8& b) { return a = a + b; }
CORAY_SIMD_INLINE vint8& operator-=(vint8& a, const vint8& b) { return a = a - b; }
CORAY_SIMD_INLINE vint8& operator*=(vint8& a, const vint8& b) { return a = a * b; }
CORAY_SIMD_INLINE vint8& operator&=(vint8& a, const vint8& b) { return a = a & b; }
CORAY_SIMD_INLINE vint8& operator|=(vint8& a, const vint8& b) { return a = a | b; }
CORAY_SIMD_INLINE vint8& operator^=(vint8& a, const vint8& b) { return a = a ^ b; }
CORAY_SIMD_INLINE vint8& operator<<=(vint8& a, int n) { return a = a << n; }
CORAY_SIMD_INLINE vint8& operator>>=(vint8& a, int n) { return a = a >> n; }

CORAY_SIMD_INLINE vint8 min(const vint8& a, const vint8& b) { return _mm256_min_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint8 max(const vint8& a, const vint8& b) { return _mm256_max_epi32(a.v, b.v); }

// ---------------------------------------------------------------------------
// Comparisons, select
CORAY_SIMD_INLINE vmask8 operator==(const vint8& a, const vint8& b) { return _mm256_cmpeq_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vmask8 operator!=(const vint8& a, const vint8& b) { return !vmask8(_mm256_cmpeq_epi32(a.v, b.v)); }
CORAY_SIMD_INLINE vmask8 operator<(const vint8& a, const vint8& b) { return _mm256_cmpgt_epi32(b.v, a.v); }
CORAY_SIMD_INLINE vmask8 operator>(const vint8& a, const vint8& b) { return _mm256_cmpgt_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vmask8 operator<=(const vint8& a, const vint8& b) { return !vmask8(_mm256_cmpgt_epi32(a.v, b.v)); }
CORAY_SIMD_INLINE vmask8 operator>=(const vint8& a, const vint8& b) { return !vmask8(_mm256_cmpgt_epi32(b.v, a.v)); }
CORAY_SIMD_INLINE vint8 select(const vmask8& m, const vint8& a, const vint8& b) {
  return _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(b.v), _mm256_castsi256_ps(a.v), m.v));
}

// ---------------------------------------------------------------------------
// Reductions (reduce_add wraps modulo 2^32): the two 4-lane halves are combined first.
CORAY_SIMD_INLINE vint4 lower_half(const vint8& a) { return _mm256_castsi256_si128(a.v); }
CORAY_SIMD_INLINE vint4 upper_half(const vint8& a) { return _mm256_extracti128_si256(a.v, 1); }
CORAY_SIMD_INLINE int32_t reduce_add(const vint8& a) { return reduce_add(lower_half(a) + upper_half(a)); }
CORAY_SIMD_INLINE int32_t reduce_min(const vint8& a) { return reduce_min(min(lower_half(a), upper_half(a))); }
CORAY_SIMD_INLINE int32_t reduce_max(const vint8& a) { return reduce_max(max(lower_half(a), upper_half(a))); }

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vint8 gather(const int32_t* base, const vint8& index) { return _mm256_i32gather_epi32(base, index.v, 4); }
CORAY_SIMD_INLINE vint8 gather(const vmask8& m, const int32_t* base, const vint8& index) {
  return _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), base, index.v, m.vi(), 4);
}

CORAY_ISA_END
