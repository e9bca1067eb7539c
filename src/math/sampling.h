// Deterministic sampling: hashes instead of a sequential generator, so every sample
// depends only on (seed, pixel, sample index, dimension) and an image does not change
// with the thread count or the order of tiles.
//
//   hash32            Wellons' "lowbias32" integer hash (bias 0.17 in his avalanche
//                     measure), chained for several keys.
//   cmj_sample        Kensler's correlated multi-jittered sampling (Pixar tech memo
//                     13-01, 2013): sample s of n in [0,1)^2, stratified as m
//                     columns and n rows for any n; pattern p selects one of 2^32
//                     decorrelated patterns.
//   concentric_disk   Shirley-Chiu area-preserving square -> unit disk map.
// Plain scalar code (namespace coray); the kernels call it per lane where needed.
#pragma once
#include <cmath>
#include <cstdint>

namespace coray {

inline uint32_t hash32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

inline uint32_t hash_combine(uint32_t seed, uint32_t value) { return hash32(seed ^ (value + 0x9e3779b9u + (seed << 6) + (seed >> 2))); }

namespace sampling_detail {
// Kensler's permute(): a bijection of [0, l) selected by p (cycle-walking hash).
inline uint32_t permute(uint32_t i, uint32_t l, uint32_t p) {
  uint32_t w = l - 1;
  w |= w >> 1;
  w |= w >> 2;
  w |= w >> 4;
  w |= w >> 8;
  w |= w >> 16;
  do {
    i ^= p;
    i *= 0xe170893du;
    i ^= p >> 16;
    i ^= (i & w) >> 4;
    i ^= p >> 8;
    i *= 0x0929eb3fu;
    i ^= p >> 23;
    i ^= (i & w) >> 1;
    i *= 1u | p >> 27;
    i *= 0x6935fa69u;
    i ^= (i & w) >> 11;
    i *= 0x74dcb303u;
    i ^= (i & w) >> 2;
    i *= 0x9e501cc3u;
    i ^= (i & w) >> 2;
    i *= 0xc860a3dfu;
    i &= w;
    i ^= i >> 5;
  } while (i >= l);
  return (i + p) % l;
}

inline float randfloat(uint32_t i, uint32_t p) {
  i ^= p;
  i ^= i >> 17;
  i ^= i >> 10;
  i *= 0xb36534e5u;
  i ^= i >> 12;
  i ^= i >> 21;
  i *= 0x93fc4795u;
  i ^= 0xdf6e307fu;
  i ^= i >> 17;
  i *= 1u | p >> 18;
  return float(i) * (1.0f / 4294967808.0f);
}
}  // namespace sampling_detail

// Sample s (0 <= s < n) of a correlated multi-jittered pattern, in [0, 1)^2:
// Kensler's form for any n (his memo's cmj() with aspect 1): m = floor(sqrt(n))
// columns of k = ceil(n / m) sub-rows, and n strata in y, so every count is
// stratified in both axes and unbiased (an m x k grid with m k > n, filled as if it
// were n, would leave its last cells empty).
// The columns m = floor(sqrt(n)) (at least 1) of a pattern of n samples.
inline uint32_t cmj_columns(uint32_t n) {
  uint32_t m = uint32_t(std::sqrt(double(n)));
  while (m * m > n) --m;  // exact floor whatever the rounding of sqrt
  while ((m + 1) * (m + 1) <= n) ++m;
  return m > 0 ? m : 1u;
}

inline void cmj_sample(uint32_t s, uint32_t n, uint32_t p, float& x, float& y) {
  using namespace sampling_detail;
  const uint32_t m = cmj_columns(n);
  const uint32_t k = (n + m - 1) / m;
  s = permute(s, n, p * 0x51633e2du);
  const uint32_t sx = permute(s % m, m, p * 0x68bc21ebu);
  const uint32_t sy = permute(s / m, k, p * 0x02e5be93u);
  const float jx = randfloat(s, p * 0x967a889bu);
  const float jy = randfloat(s, p * 0x368cc8b7u);
  x = (float(sx) + (float(sy) + jx) / float(k)) / float(m);
  y = (float(s) + jy) / float(n);
  x = x < 1.0f ? x : 0.99999994f;
  y = y < 1.0f ? y : 0.99999994f;
}

// Shirley-Chiu concentric map of (u, v) in [0,1)^2 onto the unit disk.
inline void concentric_disk(float u, float v, float& dx, float& dy) {
  const float a = 2.0f * u - 1.0f, b = 2.0f * v - 1.0f;
  if (a == 0.0f && b == 0.0f) {
    dx = dy = 0.0f;
    return;
  }
  constexpr float kPi4 = 0.78539816339744831f;
  float r, phi;
  if (std::fabs(a) > std::fabs(b)) {
    r = a;
    phi = kPi4 * (b / a);
  } else {
    r = b;
    phi = 2.0f * kPi4 - kPi4 * (a / b);
  }
  dx = r * std::cos(phi);
  dy = r * std::sin(phi);
}

}  // namespace coray
