// Correlated multi-jittered samples for W lanes at once (math/sampling.h's cmj_sample
// with one pattern per lane and the sample index and count shared): Kensler's permute
// and randfloat hashes in vint<W> arithmetic, the cycle walk of permute as a masked
// loop until every lane is inside its range. The results are the scalar ones bit for
// bit (tests/math/sampling_packet_test_<isa>.cpp): integer hashing is exact; the
// divisions by the (shared) grid sizes are float estimates corrected to the exact
// quotient; the uint32 -> float conversion of randfloat is split into two exact halves
// whose sum rounds once, as float(uint32) does. Only `p mod l` (p a full 32-bit lane
// value) is computed lane by lane.
// Also concentric_disk_packet, the Shirley-Chiu map per lane (near the scalar one).
#pragma once
#include <cstdint>

#include "math/sampling.h"
#include "simd/fast_math.h"
#include "simd/simd.h"

CORAY_ISA_BEGIN

namespace sampling_packet_detail {

template <int W>
CORAY_SIMD_INLINE vint<W> u32(uint32_t c) {
  return vint<W>(int32_t(c));
}

// (q, r) = (x / d, x % d) for 0 <= x < 2^24 and 1 <= d < 2^24: a float estimate of the
// quotient (off by at most one), then one correction each way.
template <int W>
CORAY_SIMD_INLINE void divmod_small(const vint<W>& x, uint32_t d, vint<W>& q, vint<W>& r) {
  const vint<W> dv = u32<W>(d);
  q = toInt(toFloat(x) * vfloat<W>(1.0f / float(d)));
  r = x - q * dv;
  const vmask<W> low = r < vint<W>(0);
  q = select(low, q - vint<W>(1), q);
  r = select(low, r + dv, r);
  const vmask<W> high = !(r < dv);
  q = select(high, q + vint<W>(1), q);
  r = select(high, r - dv, r);
}

// Kensler's permute(i, l, p) for every lane (i < l <= 2^24 in every lane).
template <int W>
inline vint<W> permute(const vint<W>& i0, uint32_t l, const vint<W>& p) {
  uint32_t w = l - 1;
  w |= w >> 1, w |= w >> 2, w |= w >> 4, w |= w >> 8, w |= w >> 16;
  const vint<W> wv = u32<W>(w), lv = u32<W>(l);
  const vint<W> p16 = srl(p, 16), p8 = srl(p, 8), p23 = srl(p, 23), p27 = srl(p, 27) | vint<W>(1);
  vint<W> i = i0, out = i0;
  vmask<W> pending(true);
  do {
    i = i ^ p;
    i = i * u32<W>(0xe170893du);
    i = i ^ p16;
    i = i ^ srl(i & wv, 4);
    i = i ^ p8;
    i = i * u32<W>(0x0929eb3fu);
    i = i ^ p23;
    i = i ^ srl(i & wv, 1);
    i = i * p27;
    i = i * u32<W>(0x6935fa69u);
    i = i ^ srl(i & wv, 11);
    i = i * u32<W>(0x74dcb303u);
    i = i ^ srl(i & wv, 2);
    i = i * u32<W>(0x9e501cc3u);
    i = i ^ srl(i & wv, 2);
    i = i * u32<W>(0xc860a3dfu);
    i = i & wv;
    i = i ^ srl(i, 5);
    const vmask<W> inside = i < lv;  // i < 2^24 here: the signed compare is exact
    out = select(pending & inside, i, out);
    pending = pending & !inside;
  } while (any(pending));
  // (i + p) mod l = (i + p mod l) mod l: i < l, so one subtraction finishes it.
  alignas(64) int32_t pl[W];
  storeu(pl, p);
  for (int k = 0; k < W; ++k) pl[k] = int32_t(uint32_t(pl[k]) % l);
  vint<W> sum = out + vint<W>::loadu(pl);
  sum = select(sum < lv, sum, sum - lv);
  return sum;
}

template <int W>
CORAY_SIMD_INLINE vfloat<W> randfloat(const vint<W>& i0, const vint<W>& p) {
  vint<W> i = i0 ^ p;
  i = i ^ srl(i, 17);
  i = i ^ srl(i, 10);
  i = i * u32<W>(0xb36534e5u);
  i = i ^ srl(i, 12);
  i = i ^ srl(i, 21);
  i = i * u32<W>(0x93fc4795u);
  i = i ^ u32<W>(0xdf6e307fu);
  i = i ^ srl(i, 17);
  i = i * (srl(p, 18) | vint<W>(1));
  // float(uint32): hi * 65536 and lo are exact floats; their sum rounds once.
  const vfloat<W> f = madd(toFloat(srl(i, 16)), vfloat<W>(65536.0f), toFloat(i & vint<W>(0xffff)));
  return f * vfloat<W>(1.0f / 4294967808.0f);
}

}  // namespace sampling_packet_detail

// hash32 (math/sampling.h) of every lane.
template <int W>
CORAY_SIMD_INLINE vint<W> hash32_packet(vint<W> x) {
  using sampling_packet_detail::u32;
  x = x ^ srl(x, 16);
  x = x * u32<W>(0x7feb352du);
  x = x ^ srl(x, 15);
  x = x * u32<W>(0x846ca68bu);
  x = x ^ srl(x, 16);
  return x;
}

// Sample s of n (n <= 2^24) of the pattern p of every lane, in [0, 1)^2: cmj_sample
// per lane.
template <int W>
inline void cmj_sample_packet(uint32_t s, uint32_t n, const vint<W>& p, vfloat<W>& x, vfloat<W>& y) {
  using namespace sampling_packet_detail;
  uint32_t m = cmj_columns(n);
  const uint32_t k = (n + m - 1) / m;
  const vint<W> sp = permute<W>(vint<W>(int32_t(s)), n, p * u32<W>(0x51633e2du));
  vint<W> row, column;
  divmod_small<W>(sp, m, row, column);  // s / m, s % m
  const vint<W> sx = permute<W>(column, m, p * u32<W>(0x68bc21ebu));
  const vint<W> sy = permute<W>(row, k, p * u32<W>(0x02e5be93u));
  const vfloat<W> jx = randfloat<W>(sp, p * u32<W>(0x967a889bu));
  const vfloat<W> jy = randfloat<W>(sp, p * u32<W>(0x368cc8b7u));
  // The scalar expressions, in the same order of float operations.
  x = (toFloat(sx) + (toFloat(sy) + jx) / vfloat<W>(float(k))) / vfloat<W>(float(m));
  y = (toFloat(sp) + jy) / vfloat<W>(float(n));
  const vfloat<W> below_one(0.99999994f);
  x = select(x < vfloat<W>(1.0f), x, below_one);
  y = select(y < vfloat<W>(1.0f), y, below_one);
}

// concentric_disk per lane: the same map, with fast_sincos for the angle, so the
// points differ from the scalar ones by at most about 2.4e-7 (|r| <= 1 times the
// sincos error, plus rounding; tests/math/sampling_packet_test_<isa>.cpp).
template <int W>
inline void concentric_disk_packet(const vfloat<W>& u, const vfloat<W>& v, vfloat<W>& dx, vfloat<W>& dy) {
  using V = vfloat<W>;
  const V a = msub(V(2.0f), u, V(1.0f)), b = msub(V(2.0f), v, V(1.0f));
  const vmask<W> wide = abs(a) > abs(b);
  const V r = select(wide, a, b), other = select(wide, b, a);
  // |other| <= |r|; r = 0 only at the centre, where the angle does not matter.
  const V ratio = select(r == V(0.0f), V(0.0f), other / r);
  constexpr float kPi4 = 0.78539816339744831f;
  const V phi = select(wide, V(kPi4) * ratio, nmadd(V(kPi4), ratio, V(2.0f * kPi4)));
  V s, c;
  fast_sincos(phi, s, c);
  dx = r * c;
  dy = r * s;
}

CORAY_ISA_END
