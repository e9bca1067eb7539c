// The bounds of the two parts of a triangle cut by an axis-aligned plane, in SSE: the
// binned kd-tree builds (bsp_builder_binned.cpp) clip every reference that straddles
// a split plane this way, at every level (internal to accel/; SSE2 builds only).
#pragma once
#if defined(__SSE2__)
#include <emmintrin.h>

#include <cstdint>
#include <limits>

#include "accel/triangle_records.h"

namespace coray::bsp_build {

// The bounds of the parts of triangle t on each side of the plane x_k = p (lo[0],
// hi[0] below, lo[1], hi[1] above, in lanes 0-2; a side the triangle misses stays
// +inf / -inf), in float: the vertices on each side and the points where edges cross
// the plane. A crossing point a + s (b - a), s = (p - a_k) / (b_k - a_k), is off by a
// few units in the last place of the triangle's largest coordinate; it is widened by
// 2^-18 of that (32 units), so the bounds hold the exact parts. On the plane's own
// axis the crossing points are p exactly. Lane 3 is not meaningful.
inline void split_triangle_bounds(const TriangleVertices& t, uint32_t k, float p, __m128 (&lo)[2], __m128 (&hi)[2]) {
  // Vertices in lanes 0-2; lane 3 holds another coordinate of the same triangle (v2
  // from v1[2] on, so that no load reaches past the record).
  const __m128 v2_from = _mm_loadu_ps(t.v1 + 2);
  const __m128 v[3] = {_mm_loadu_ps(t.v0), _mm_loadu_ps(t.v1), _mm_shuffle_ps(v2_from, v2_from, _MM_SHUFFLE(3, 3, 2, 1))};
  const float vk[3] = {t.v0[k], t.v1[k], t.v2[k]};
  const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity()), minus_inf = _mm_sub_ps(_mm_setzero_ps(), inf);
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  __m128 mag = _mm_setzero_ps();
  lo[0] = lo[1] = inf;
  hi[0] = hi[1] = minus_inf;
  for (int i = 0; i < 3; ++i) {
    if (vk[i] <= p) {
      lo[0] = _mm_min_ps(v[i], lo[0]);
      hi[0] = _mm_max_ps(v[i], hi[0]);
    }
    if (vk[i] >= p) {
      lo[1] = _mm_min_ps(v[i], lo[1]);
      hi[1] = _mm_max_ps(v[i], hi[1]);
    }
    mag = _mm_max_ps(_mm_and_ps(v[i], abs_mask), mag);
  }
  // The largest of the nine magnitudes (lane 3 repeats one of them).
  mag = _mm_max_ps(mag, _mm_shuffle_ps(mag, mag, _MM_SHUFFLE(1, 0, 3, 2)));
  mag = _mm_max_ps(mag, _mm_shuffle_ps(mag, mag, _MM_SHUFFLE(2, 3, 0, 1)));
  const __m128 tol = _mm_max_ps(_mm_mul_ps(mag, _mm_set1_ps(0x1p-18f)), _mm_set1_ps(std::numeric_limits<float>::min()));
  alignas(16) static constexpr uint32_t kLane[3][4] = {{~0u, 0, 0, 0}, {0, ~0u, 0, 0}, {0, 0, ~0u, 0}};
  const __m128 on_axis = _mm_load_ps(reinterpret_cast<const float*>(kLane[k]));
  const __m128 plane = _mm_and_ps(on_axis, _mm_set1_ps(p));
  for (int i = 0; i < 3; ++i) {
    const int j = i == 2 ? 0 : i + 1;
    if (!((vk[i] < p && vk[j] > p) || (vk[i] > p && vk[j] < p))) continue;
    const __m128 s = _mm_set1_ps((p - vk[i]) / (vk[j] - vk[i]));
    const __m128 x = _mm_add_ps(v[i], _mm_mul_ps(s, _mm_sub_ps(v[j], v[i])));
    const __m128 x_lo = _mm_or_ps(plane, _mm_andnot_ps(on_axis, _mm_sub_ps(x, tol)));
    const __m128 x_hi = _mm_or_ps(plane, _mm_andnot_ps(on_axis, _mm_add_ps(x, tol)));
    for (int side = 0; side < 2; ++side) {
      lo[side] = _mm_min_ps(x_lo, lo[side]);
      hi[side] = _mm_max_ps(x_hi, hi[side]);
    }
  }
}

// The bounds of a reference straddling x_k = p within each child cell: its box, the
// child cell (cell_lo, cell_hi: lane 3 unused) and its triangle's part on that side,
// intersected (lanes 0-2 of lo[side], hi[side]); returns a bit per side whose bounds
// are a valid box (bit 0 below, bit 1 above). box_lo and box_hi are read four floats
// each (within a Ref: lo and hi[0], hi and the prim field).
inline int split_reference(const TriangleVertices& t, const float* box_lo, const float* box_hi,
                           const __m128 (&cell_lo)[2], const __m128 (&cell_hi)[2], uint32_t k, float p,
                           __m128 (&lo)[2], __m128 (&hi)[2]) {
  __m128 part_lo[2], part_hi[2];
  split_triangle_bounds(t, k, p, part_lo, part_hi);
  const __m128 b_lo = _mm_loadu_ps(box_lo), b_hi = _mm_loadu_ps(box_hi);
  int valid = 0;
  for (int side = 0; side < 2; ++side) {
    lo[side] = _mm_max_ps(_mm_max_ps(b_lo, cell_lo[side]), part_lo[side]);
    hi[side] = _mm_min_ps(_mm_min_ps(b_hi, cell_hi[side]), part_hi[side]);
    if ((_mm_movemask_ps(_mm_cmple_ps(lo[side], hi[side])) & 7) == 7) valid |= 1 << side;  // box_is_valid
  }
  return valid;
}

// A child cell's bounds as split_reference reads them.
inline void cell_vectors(const Box3 (&cells)[2], __m128 (&lo)[2], __m128 (&hi)[2]) {
  for (int side = 0; side < 2; ++side) {
    lo[side] = _mm_setr_ps(cells[side].lo[0], cells[side].lo[1], cells[side].lo[2], 0.0f);
    hi[side] = _mm_setr_ps(cells[side].hi[0], cells[side].hi[1], cells[side].hi[2], 0.0f);
  }
}

}  // namespace coray::bsp_build
#endif
