// simd/transpose.h for every width W of the translation unit, against a scalar
// reference: load_rgba puts pixel rgba_lane_pixel<W>(j) of the group in lane j (bit for
// bit, NaN payloads, infinities and denormals included), store_rgba is its exact
// inverse, transpose4_lanes is an involution that transposes each 128-bit lane's 4x4
// block, rgba_lane_pixels and rgba_pixel_order agree with rgba_lane_pixel, and the map
// is a permutation of the group. Included by transpose_test_<isa>.cpp with
// CORAY_TEST_ISA set.
#pragma once

#include "simd/transpose.h"

#include <cstring>
#include <random>
#include <vector>

// after the C++ headers: cmocka defines macros (fail, ...) that clash with <ios>
#include "test_util.h"

#ifndef CORAY_TEST_ISA
#error "define CORAY_TEST_ISA before including transpose_cases.h"
#endif

namespace transpose_test {

using coray::vfloat;
using coray::vint;

inline uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

// Any bit pattern (NaNs with payloads, infinities, denormals, -0).
inline float random_float(std::mt19937& rng) {
  const uint32_t u = static_cast<uint32_t>(rng());
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

template <int W>
void lane_map_is_a_permutation() {
  bool seen[W] = {};
  for (int j = 0; j < W; ++j) {
    const int p = coray::rgba_lane_pixel<W>(j);
    assert_true(p >= 0 && p < W);
    assert_false(seen[p]);
    seen[p] = true;
  }
  const vint<W> lanes = coray::rgba_lane_pixels<W>();
  for (int j = 0; j < W; ++j) assert_int_equal(lanes[j], coray::rgba_lane_pixel<W>(j));
}

template <int W>
void load_store_match_reference(std::mt19937& rng) {
  alignas(64) float src[4 * W + 1];
  alignas(64) float back[4 * W + 1];
  for (int rep = 0; rep < 2000; ++rep) {
    // Odd offsets too: the loads and stores need no alignment.
    const int off = rep & 1;
    for (int i = 0; i < 4 * W; ++i) src[off + i] = random_float(rng);
    vfloat<W> ch[4];
    coray::load_rgba(src + off, ch[0], ch[1], ch[2], ch[3]);
    for (int j = 0; j < W; ++j)
      for (int c = 0; c < 4; ++c)
        assert_int_equal(bits(ch[c][j]), bits(src[off + 4 * coray::rgba_lane_pixel<W>(j) + c]));
    std::memset(back, 0, sizeof(back));
    coray::store_rgba(back + off, ch[0], ch[1], ch[2], ch[3]);
    assert_memory_equal(back + off, src + off, 4 * W * sizeof(float));
  }
}

template <int W>
void transpose_is_blockwise_and_an_involution(std::mt19937& rng) {
  if constexpr (W >= 4) {
    for (int rep = 0; rep < 2000; ++rep) {
      alignas(64) float m[4][W];
      for (auto& row : m)
        for (float& x : row) x = random_float(rng);
      vfloat<W> v[4];
      for (int i = 0; i < 4; ++i) v[i] = vfloat<W>::loadu(m[i]);
      transpose4_lanes(v[0], v[1], v[2], v[3]);  // found by ADL: declared for W >= 4 only
      // Lane k * 4 + c of row i is element (row c, lane k * 4 + i) of the input.
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < W; ++j) assert_int_equal(bits(v[i][j]), bits(m[j % 4][j / 4 * 4 + i]));
      transpose4_lanes(v[0], v[1], v[2], v[3]);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < W; ++j) assert_int_equal(bits(v[i][j]), bits(m[i][j]));
    }
  }
}

template <int W>
void pixel_order_sorts_lanes(std::mt19937& rng) {
  for (int rep = 0; rep < 2000; ++rep) {
    alignas(64) int32_t in[W];
    for (int j = 0; j < W; ++j) in[j] = static_cast<int32_t>(rng());
    const vint<W> out = coray::rgba_pixel_order(vint<W>::loadu(in));
    for (int j = 0; j < W; ++j) assert_int_equal(out[coray::rgba_lane_pixel<W>(j)], in[j]);
  }
  // A group's lane positions come out as 0, 1, ..., W - 1.
  const vint<W> sorted = coray::rgba_pixel_order(coray::rgba_lane_pixels<W>());
  for (int i = 0; i < W; ++i) assert_int_equal(sorted[i], i);
}

template <int W>
void test_width(void**) {
  std::mt19937 rng(1234 + W);
  lane_map_is_a_permutation<W>();
  load_store_match_reference<W>(rng);
  transpose_is_blockwise_and_an_involution<W>(rng);
  pixel_order_sorts_lanes<W>(rng);
}

inline int run_all() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_width<1>),
#if defined(__SSE4_2__)
      cmocka_unit_test(test_width<4>),
      cmocka_unit_test(test_width<8>),
#endif
#if defined(__AVX2__)
      cmocka_unit_test(test_width<16>),
#endif
  };
  return cmocka_run_group_tests_name("transpose_" CORAY_TEST_ISA, tests, nullptr, nullptr);
}

}  // namespace transpose_test
