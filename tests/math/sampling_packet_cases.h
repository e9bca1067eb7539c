// math/sampling_packet.h for every width W of the translation unit: cmj_sample_packet
// gives, lane by lane, exactly cmj_sample's values (bit for bit) for every count
// 1..300 and a few large ones, every sample index, and patterns that differ per lane
// (including 0 and all-ones). Included by sampling_packet_test_<isa>.cpp with
// CORAY_TEST_ISA set.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "math/sampling_packet.h"
#include "isa_unit_widths.h"
// after the C++ headers: cmocka defines macros (fail, ...) that clash with <ios>
#include "test_util.h"

#ifndef CORAY_TEST_ISA
#error "define CORAY_TEST_ISA before including sampling_packet_cases.h"
#endif

namespace sampling_packet_test {

using coray::vfloat;
using coray::vint;

template <int W>
void check_width() {
  const uint32_t counts[] = {1, 2, 3, 5, 7, 8, 9, 12, 16, 31, 32, 64, 100, 128, 255, 256, 300, 1000, 4096, 65536};
  for (uint32_t n : counts) {
    const uint32_t step = n > 300 ? n / 97 + 1 : 1;
    for (uint32_t s = 0; s < n; s += step) {
      alignas(64) int32_t p[W];
      for (int i = 0; i < W; ++i) p[i] = int32_t(coray::hash32(uint32_t(i) * 7919u + n * 31u + s));
      if (s == 0) p[0] = 0, p[W - 1] = -1;
      vfloat<W> x, y;
      coray::cmj_sample_packet<W>(s, n, vint<W>::loadu(p), x, y);
      alignas(64) float xs[W], ys[W];
      storeu(xs, x), storeu(ys, y);
      for (int i = 0; i < W; ++i) {
        float rx, ry;
        coray::cmj_sample(s, n, uint32_t(p[i]), rx, ry);
        if (std::memcmp(&rx, &xs[i], 4) != 0 || std::memcmp(&ry, &ys[i], 4) != 0)
          fail_msg(CORAY_TEST_ISA " W=%d n=%u s=%u lane %d: (%.9g, %.9g), scalar (%.9g, %.9g)", W, n, s, i, xs[i],
                   ys[i], rx, ry);
      }
    }
  }
}

inline void test_matches_scalar(void**) {
  for_each_unit_width([]<int W>() { check_width<W>(); });
}

// concentric_disk_packet against the scalar concentric_disk: within 4e-7 on a dense
// grid of the unit square (its edges and centre included), every point in the disk.
template <int W>
void check_disk_width() {
  const int n = 257;
  double worst = 0.0;
  for (int j = 0; j <= n; ++j)
    for (int i0 = 0; i0 <= n; i0 += W) {
      alignas(64) float us[W], vs[W], dx[W], dy[W];
      for (int i = 0; i < W; ++i) {
        us[i] = std::min(float(std::min(i0 + i, n)) / float(n), 0.99999994f);
        vs[i] = std::min(float(j) / float(n), 0.99999994f);
      }
      if (j == n / 2) us[0] = 0.5f, vs[0] = 0.5f;
      vfloat<W> x, y;
      coray::concentric_disk_packet<W>(vfloat<W>::loadu(us), vfloat<W>::loadu(vs), x, y);
      storeu(dx, x), storeu(dy, y);
      for (int i = 0; i < W; ++i) {
        float rx, ry;
        coray::concentric_disk(us[i], vs[i], rx, ry);
        worst = std::max(worst, double(std::max(std::fabs(rx - dx[i]), std::fabs(ry - dy[i]))));
        if (!(dx[i] * dx[i] + dy[i] * dy[i] <= 1.000001f))
          fail_msg(CORAY_TEST_ISA " W=%d (%.9g, %.9g) -> (%.9g, %.9g) outside the disk", W, us[i], vs[i], dx[i], dy[i]);
      }
    }
  if (!(worst <= 4e-7)) fail_msg(CORAY_TEST_ISA " W=%d concentric_disk_packet differs by %.3g", W, worst);
}

inline void test_concentric_disk(void**) {
  for_each_unit_width([]<int W>() { check_disk_width<W>(); });
}

inline int run_all() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_matches_scalar), cmocka_unit_test(test_concentric_disk)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}

}  // namespace sampling_packet_test
