// vint<4> for SSE4.1/4.2 (also used by the AVX2 and AVX-512 translation units):
// four int32 lanes in __m128i. Arithmetic wraps modulo 2^32; shift counts outside
// 0..31 give 0 (<<, srl) or the sign fill (>>).
#pragma once

#include "vmask4_sse4.h"

CORAY_ISA_BEGIN

namespace simd_detail {
typedef int32_t v4si __attribute__((vector_size(16)));
}  // namespace simd_detail

template <> struct vint<4> {
  __m128i v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vint() = default;
  CORAY_SIMD_INLINE vint(__m128i a) : v(a) {}
  CORAY_SIMD_INLINE vint(int32_t i) : v(_mm_set1_epi32(i)) {}
  CORAY_SIMD_INLINE vint(int32_t a, int32_t b, int32_t c, int32_t d) : v(_mm_setr_epi32(a, b, c, d)) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vint zero() { return _mm_setzero_si128(); }
  static CORAY_SIMD_INLINE vint one() { return _mm_set1_epi32(1); }
  static CORAY_SIMD_INLINE vint step() { return _mm_setr_epi32(0, 1, 2, 3); }

  // -------------------------------------------------------------------------
  // Loads (load: 16-byte aligned; masked: inactive lanes are 0 and not read)
  static CORAY_SIMD_INLINE vint load(const int32_t* p) { return _mm_load_si128(reinterpret_cast<const __m128i*>(p)); }
  static CORAY_SIMD_INLINE vint loadu(const int32_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
  static CORAY_SIMD_INLINE vint loadu(const vmask4& m, const int32_t* p) {
#if defined(__AVX2__)
    return _mm_maskload_epi32(p, m.vi());
#else
    const uint32_t bits = movemask(m);
    return _mm_setr_epi32((bits & 1) ? p[0] : 0, (bits & 2) ? p[1] : 0, (bits & 4) ? p[2] : 0, (bits & 8) ? p[3] : 0);
#endif
  }
  static CORAY_SIMD_INLINE vint load(const vmask4& m, const int32_t* p) { return loadu(m, p); }
  static CORAY_SIMD_INLINE vint broadcast(const int32_t* p) { return _mm_set1_epi32(*p); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE int32_t operator[](int i) const { return ((simd_detail::v4si)v)[i]; }
};

CORAY_SIMD_INLINE void insert(vint4& a, int i, int32_t x) {
  simd_detail::v4si t = (simd_detail::v4si)a.v;
  t[i] = x;
  a.v = (__m128i)t;
}

// ---------------------------------------------------------------------------
// Stores (store: 16-byte aligned; masked: inactive lanes are not written)
CORAY_SIMD_INLINE void store(int32_t* p, const vint4& a) { _mm_store_si128(reinterpret_cast<__m128i*>(p), a.v); }
CORAY_SIMD_INLINE void storeu(int32_t* p, const vint4& a) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), a.v); }
CORAY_SIMD_INLINE void storeu(const vmask4& m, int32_t* p, const vint4& a) {
#if defined(__AVX2__)
  _mm_maskstore_epi32(p, m.vi(), a.v);
#else
  for (uint32_t bits = movemask(m); bits; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    p[i] = a[i];
  }
#endif
}
CORAY_SIMD_INLINE void store(const vmask4& m, int32_t* p, const vint4& a) { storeu(m, p, a); }

// ---------------------------------------------------------------------------
// Operators
CORAY_SIMD_INLINE vint4 operator+(const vint4& a) { return a; }
CORAY_SIMD_INLINE vint4 operator-(const vint4& a) { return _mm_sub_epi32(_mm_setzero_si128(), a.v); }
CORAY_SIMD_INLINE vint4 operator+(const vint4& a, const vint4& b) { return _mm_add_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint4 operator-(const vint4& a, const vint4& b) { return _mm_sub_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint4 operator*(const vint4& a, const vint4& b) { return _mm_mullo_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint4 operator&(const vint4& a, const vint4& b) { return _mm_and_si128(a.v, b.v); }
CORAY_SIMD_INLINE vint4 operator|(const vint4& a, const vint4& b) { return _mm_or_si128(a.v, b.v); }
CORAY_SIMD_INLINE vint4 operator^(const vint4& a, const vint4& b) { return _mm_xor_si128(a.v, b.v); }
CORAY_SIMD_INLINE vint4 operator~(const vint4& a) { return _mm_xor_si128(a.v, _mm_set1_epi32(-1)); }
// andnot(a, b) = ~a & b
CORAY_SIMD_INLINE vint4 andnot(const vint4& a, const vint4& b) { return _mm_andnot_si128(a.v, b.v); }
CORAY_SIMD_INLINE vint4 operator<<(const vint4& a, int n) { return _mm_sll_epi32(a.v, _mm_cvtsi32_si128(n)); }
// Arithmetic shift right.
CORAY_SIMD_INLINE vint4 operator>>(const vint4& a, int n) { return _mm_sra_epi32(a.v, _mm_cvtsi32_si128(n)); }
// Logical shift right.
CORAY_SIMD_INLINE vint4 srl(const vint4& a, int n) { return _mm_srl_epi32(a.v, _mm_cvtsi32_si128(n)); }

CORAY_SIMD_INLINE vint4& operator+=(vint4& a, const vint4& b) { return a = a + b; }
CORAY_SIMD_INLINE vint4& operator-=(vint4& a, const vint4& b) { return a = a - b; }
CORAY_SIMD_INLINE vint4& operator*=(vint4& a, const vint4& b) { return a = a * b; }
CORAY_SIMD_INLINE vint4& operator&=(vint4& a, const vint4& b) { return a = a & b; }
CORAY_SIMD_INLINE vint4& operator|=(vint4& a, const vint4& b) { return a = a | b; }
CORAY_SIMD_INLINE vint4& operator^=(vint4& a, const vint4& b) { return a = a ^ b; }
CORAY_SIMD_INLINE vint4& operator<<=(vint4& a, int n) { return a = a << n; }
CORAY_SIMD_INLINE vint4& operator>>=(vint4& a, int n) { return a = a >> n; }

CORAY_SIMD_INLINE vint4 min(const vint4& a, const vint4& b) { return _mm_min_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vint4 max(const vint4& a, const vint4& b) { return _mm_max_epi32(a.v, b.v); }

// ---------------------------------------------------------------------------
// Comparisons, select
CORAY_SIMD_INLINE vmask4 operator==(const vint4& a, const vint4& b) { return _mm_cmpeq_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vmask4 operator!=(const vint4& a, const vint4& b) { return !vmask4(_mm_cmpeq_epi32(a.v, b.v)); }
CORAY_SIMD_INLINE vmask4 operator<(const vint4& a, const vint4& b) { return _mm_cmplt_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vmask4 operator>(const vint4& a, const vint4& b) { return _mm_cmpgt_epi32(a.v, b.v); }
CORAY_SIMD_INLINE vmask4 operator<=(const vint4& a, const vint4& b) { return !vmask4(_mm_cmpgt_epi32(a.v, b.v)); }
CORAY_SIMD_INLINE vmask4 operator>=(const vint4& a, const vint4& b) { return !vmask4(_mm_cmplt_epi32(a.v, b.v)); }
CORAY_SIMD_INLINE vint4 select(const vmask4& m, const vint4& a, const vint4& b) {
  return _mm_castps_si128(_mm_blendv_ps(_mm_castsi128_ps(b.v), _mm_castsi128_ps(a.v), m.v));
}

// ---------------------------------------------------------------------------
// Reductions (reduce_add wraps modulo 2^32)
namespace simd_detail {
CORAY_SIMD_INLINE __m128i swap_pairs_epi32(__m128i a) { return _mm_shuffle_epi32(a, _MM_SHUFFLE(2, 3, 0, 1)); }
CORAY_SIMD_INLINE __m128i swap_halves_epi32(__m128i a) { return _mm_shuffle_epi32(a, _MM_SHUFFLE(1, 0, 3, 2)); }
}  // namespace simd_detail
CORAY_SIMD_INLINE int32_t reduce_add(const vint4& a) {
  const __m128i t = _mm_add_epi32(a.v, simd_detail::swap_pairs_epi32(a.v));
  return _mm_cvtsi128_si32(_mm_add_epi32(t, simd_detail::swap_halves_epi32(t)));
}
CORAY_SIMD_INLINE int32_t reduce_min(const vint4& a) {
  const __m128i t = _mm_min_epi32(a.v, simd_detail::swap_pairs_epi32(a.v));
  return _mm_cvtsi128_si32(_mm_min_epi32(t, simd_detail::swap_halves_epi32(t)));
}
CORAY_SIMD_INLINE int32_t reduce_max(const vint4& a) {
  const __m128i t = _mm_max_epi32(a.v, simd_detail::swap_pairs_epi32(a.v));
  return _mm_cvtsi128_si32(_mm_max_epi32(t, simd_detail::swap_halves_epi32(t)));
}

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vint4 gather(const int32_t* base, const vint4& index) {
#if defined(__AVX2__)
  return _mm_i32gather_epi32(base, index.v, 4);
#else
  return _mm_setr_epi32(base[index[0]], base[index[1]], base[index[2]], base[index[3]]);
#endif
}
CORAY_SIMD_INLINE vint4 gather(const vmask4& m, const int32_t* base, const vint4& index) {
#if defined(__AVX2__)
  return _mm_mask_i32gather_epi32(_mm_setzero_si128(), base, index.v, m.vi(), 4);
#else
  const uint32_t bits = movemask(m);
  return _mm_setr_epi32((bits & 1) ? base[index[0]] : 0, (bits & 2) ? base[index[1]] : 0,
                        (bits & 4) ? base[index[2]] : 0, (bits & 8) ? base[index[3]] : 0);
#endif
}

CORAY_ISA_END
