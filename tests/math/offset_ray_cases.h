// math/offset_ray.h for every width W of the translation unit: offset_ray_origin gives,
// lane by lane, exactly the bits of the paper's scalar offset_ray (Waechter and Binder
// 2019, written out again below from the paper's listing) for points across the float
// range (near the origin, at the 1/32 switch, both signs, up to 1e30) and unit normals
// of every direction; the three-argument form picks the side by the sign of
// dot(n, dir) per lane. Included by offset_ray_test_<isa>.cpp with CORAY_TEST_ISA set.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

#include "math/offset_ray.h"
#include "isa_unit_widths.h"
// after the C++ headers: cmocka defines macros (fail, ...) that clash with <ios>
#include "test_util.h"

#ifndef CORAY_TEST_ISA
#error "define CORAY_TEST_ISA before including offset_ray_cases.h"
#endif

namespace offset_ray_test {

using coray::Vec3P;
using coray::vfloat;

// The paper's listing, one coordinate.
inline float reference_axis(float p, float n) {
  const float origin = 1.0f / 32.0f, float_scale = 1.0f / 65536.0f, int_scale = 256.0f;
  const int32_t of = int32_t(int_scale * n);
  int32_t bits;
  std::memcpy(&bits, &p, 4);
  bits += p < 0 ? -of : of;
  float stepped;
  std::memcpy(&stepped, &bits, 4);
  return std::fabs(p) < origin ? p + float_scale * n : stepped;
}

struct Sample {
  float p[3], n[3], d[3];
};

inline Sample random_sample(std::mt19937& rng) {
  std::normal_distribution<float> g;
  std::uniform_real_distribution<float> exponent(-12.0f, 30.0f);
  std::uniform_int_distribution<int> kind(0, 5);
  Sample s;
  for (int a = 0; a < 3; ++a) {
    switch (kind(rng)) {
      case 0: s.p[a] = 0.0f; break;
      case 1: s.p[a] = (g(rng) < 0 ? -1.0f : 1.0f) / 32.0f; break;  // the switch itself
      case 2: s.p[a] = std::nextafter(1.0f / 32.0f, 0.0f) * (g(rng) < 0 ? -1.0f : 1.0f); break;
      default: s.p[a] = g(rng) * std::pow(10.0f, exponent(rng)); break;
    }
    s.n[a] = g(rng);
    s.d[a] = g(rng);
  }
  const float len = std::sqrt(s.n[0] * s.n[0] + s.n[1] * s.n[1] + s.n[2] * s.n[2]);
  for (float& c : s.n) c /= len;
  return s;
}

template <int W>
void check_width() {
  std::mt19937 rng(W * 7 + 1);
  for (int round = 0; round < 2000; ++round) {
    Sample s[W];
    alignas(64) float p[3][W], n[3][W], d[3][W];
    for (int i = 0; i < W; ++i) {
      s[i] = random_sample(rng);
      for (int a = 0; a < 3; ++a) p[a][i] = s[i].p[a], n[a][i] = s[i].n[a], d[a][i] = s[i].d[a];
    }
    const Vec3P<W> P(vfloat<W>::loadu(p[0]), vfloat<W>::loadu(p[1]), vfloat<W>::loadu(p[2]));
    const Vec3P<W> N(vfloat<W>::loadu(n[0]), vfloat<W>::loadu(n[1]), vfloat<W>::loadu(n[2]));
    const Vec3P<W> D(vfloat<W>::loadu(d[0]), vfloat<W>::loadu(d[1]), vfloat<W>::loadu(d[2]));
    const Vec3P<W> front = coray::offset_ray_origin(P, N);
    const Vec3P<W> sided = coray::offset_ray_origin(P, N, D);
    alignas(64) float f[3][W], o[3][W];
    for (int a = 0; a < 3; ++a) storeu(f[a], front[a]), storeu(o[a], sided[a]);
    for (int i = 0; i < W; ++i) {
      const float nd = s[i].n[0] * s[i].d[0] + s[i].n[1] * s[i].d[1] + s[i].n[2] * s[i].d[2];
      const float side = nd >= 0 ? 1.0f : -1.0f;
      const bool side_clear = std::fabs(nd) > 1e-5f;  // rounding of the dot cannot flip it
      for (int a = 0; a < 3; ++a) {
        const float want_front = reference_axis(s[i].p[a], s[i].n[a]);
        const float want = reference_axis(s[i].p[a], side * s[i].n[a]);
        if (std::memcmp(&want_front, &f[a][i], 4) != 0 || (side_clear && std::memcmp(&want, &o[a][i], 4) != 0))
          fail_msg(CORAY_TEST_ISA " W=%d lane %d axis %d: p %.9g n %.9g side %g: got %.9g / %.9g, paper %.9g / %.9g",
                   W, i, a, s[i].p[a], s[i].n[a], side, f[a][i], o[a][i], want_front, want);
      }
    }
  }
}

inline void test_matches_the_paper(void**) {
  for_each_unit_width([]<int W>() { check_width<W>(); });
}

inline int run_all() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_matches_the_paper)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}

}  // namespace offset_ray_test
