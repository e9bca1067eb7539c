// Correlated multi-jittered sampling (math/sampling.h) for every sample count 1..300:
// each of the n rows [j/n, (j+1)/n) holds exactly one sample of a pattern, each of the
// m = floor(sqrt(n)) columns holds ceil or floor(n/m) of them, the points cover the
// whole square (no empty corner: the bug of a grid with m k > n filled as if it were
// n), and the mean over many patterns is 1/2 in both axes.
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <vector>

#include "math/sampling.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "test_util.h"

using namespace coray;

namespace {

void test_stratified_for_every_count(void**) {
  for (uint32_t n = 1; n <= 300; ++n) {
    uint32_t m = uint32_t(std::sqrt(double(n)));
    while (m * m > n) --m;
    while ((m + 1) * (m + 1) <= n) ++m;
    for (uint32_t p : {0u, 1u, 77u, 0xdeadbeefu}) {
      std::vector<int> rows(n, 0), columns(m, 0);
      for (uint32_t s = 0; s < n; ++s) {
        float x, y;
        cmj_sample(s, n, p, x, y);
        if (!(x >= 0.0f && x < 1.0f && y >= 0.0f && y < 1.0f)) fail_msg("n %u: sample %u at (%g, %g)", n, s, x, y);
        ++rows[std::min<uint32_t>(uint32_t(y * n), n - 1)];
        ++columns[std::min<uint32_t>(uint32_t(x * m), m - 1)];
      }
      for (uint32_t j = 0; j < n; ++j)
        if (rows[j] != 1) fail_msg("n %u pattern %u: row %u holds %d samples", n, p, j, rows[j]);
      const int lo = int(n / m), hi = int((n + m - 1) / m);
      for (uint32_t c = 0; c < m; ++c)
        if (columns[c] < lo || columns[c] > hi) fail_msg("n %u pattern %u: column %u holds %d", n, p, c, columns[c]);
    }
  }
}

void test_unbiased_for_non_square_counts(void**) {
  for (uint32_t n : {2u, 3u, 8u, 12u, 32u, 128u}) {
    double mx = 0.0, my = 0.0;
    int corner = 0;
    const int patterns = 4000;
    for (int p = 0; p < patterns; ++p)
      for (uint32_t s = 0; s < n; ++s) {
        float x, y;
        cmj_sample(s, n, uint32_t(p) * 2654435761u + 1u, x, y);
        mx += x, my += y;
        corner += (x >= 0.75f && y >= 0.75f);
      }
    mx /= double(patterns) * n, my /= double(patterns) * n;
    // The standard error of the mean of uniform points is 0.29 / sqrt(count) <= 0.003.
    if (std::fabs(mx - 0.5) > 0.01 || std::fabs(my - 0.5) > 0.01) fail_msg("n %u: mean (%g, %g)", n, mx, my);
    const double corner_share = double(corner) / (double(patterns) * n);
    if (std::fabs(corner_share - 1.0 / 16.0) > 0.01) fail_msg("n %u: %.4f of the samples in the top corner", n, corner_share);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_stratified_for_every_count),
      cmocka_unit_test(test_unbiased_for_non_square_counts),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
