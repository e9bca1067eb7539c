// Tabulated BRDF lookups for packets of W lanes (templates on W, for the ISA translation
// units: the render kernels' shading, render/integrator_impl.h). brdf_table.h has the
// table, its conventions and the scalar reference.
//
// Per packet, for all lanes at once:
//   1. angles from the local-frame directions: theta = fast_acos(clamp(z, -1, 1));
//      the isotropic kinds take phi_diff from one fast_atan2 of the xy projections'
//      cross and dot products (then |.| for kIsotropic, +2 pi where negative for
//      kIsotropicFull), the anisotropic kind phi = fast_atan2(y, x) (+2 pi where
//      negative);
//   2. per axis, a branch-free binary search: i = 0, then for step = first_step,
//      first_step / 2, ..., 1: i += step where keys[i + step] <= x (gather, compare,
//      select); ceil(log2(size)) steps for every lane (BrdfTableView explains the
//      NaN-padded keys). t = (x - axis[i]) / (axis[i+1] - axis[i]) clamped to [0, 1];
//   3. multilinear interpolation: 2^D corners (8 or 16), each three gathers (r, g, b of
//      one 16-byte node), lerps along the last axis first; lerp(t, a, b) =
//      (1 - t) a + t b, so a node is returned exactly at t = 0 and at t = 1.
// Lanes with wi.z <= 0 or wo.z <= 0 give 0; a packet where every lane does returns at
// once. Every input is safe: NaN angles search to cell 0 with t = 0, so indices stay in
// the table and no NaN reaches the output (NaN directions give finite values or 0).
//
// Accuracy against BrdfTable::evaluate (double angles, double interpolation), for the
// same float directions: fast_acos is within 5.0e-7 rad and fast_atan2 within 4.0e-7
// rad (simd/fast_math.h); with the float rounding of the cross/dot products and of the
// 2 pi shift, every angle is within kBrdfAngleError = 1e-6 rad of the reference. The
// interpolant is Lipschitz in each angle with constant L_k = the largest
// |value difference| / |axis step| over the cells of axis k, so the result differs by
// at most 1e-6 * sum_k L_k plus the float rounding of the interpolation (t and the
// lerps: kBrdfRoundingError = 4e-6 relative to the largest value of the table).
// tests/material/brdf_table_test.cpp checks that bound for every ISA and width (through
// the stream tables of tests/kernels/batch_kernels.h).
//
// Within one translation unit every W gives the same bits as W = 1 (all operations are
// lane-wise); between ISAs results may differ in the last bits (FMA or not).
#pragma once
#include "material/brdf_table.h"
#include "math/vec3_packet.h"
#include "simd/fast_math.h"

CORAY_ISA_BEGIN

inline constexpr float kBrdfAngleError = 1e-6f;
inline constexpr float kBrdfRoundingError = 4e-6f;

// The cell of a lane on one axis: the lower node's index and the weight of the upper one.
template <int W>
struct BrdfCell {
  vint<W> index;
  vfloat<W> t;
};

namespace brdf_detail {

inline constexpr float kTwoPi = 6.28318548f;  // float(2 pi)

template <int W>
CORAY_SIMD_INLINE vfloat<W> theta_of(const vfloat<W>& z) {
  return fast_acos(min(max(z, vfloat<W>(-1.0f)), vfloat<W>(1.0f)));
}

// phi in [0, 2 pi].
template <int W>
CORAY_SIMD_INLINE vfloat<W> phi_of(const vfloat<W>& y, const vfloat<W>& x) {
  const vfloat<W> p = fast_atan2(y, x);
  return select(p < vfloat<W>(0.0f), p + vfloat<W>(kTwoPi), p);
}

template <int W>
CORAY_SIMD_INLINE Vec3P<W> fetch(const float* rgbx, const vint<W>& node) {
  const vint<W> i = node << 2;
  return {gather(rgbx, i), gather(rgbx + 1, i), gather(rgbx + 2, i)};
}

// (1 - t) a + t b: exactly a at t = 0 and exactly b at t = 1.
template <int W>
CORAY_SIMD_INLINE Vec3P<W> lerp(const vfloat<W>& t, const Vec3P<W>& a, const Vec3P<W>& b) {
  const vfloat<W> s = vfloat<W>(1.0f) - t;
  return {madd(t, b.x, s * a.x), madd(t, b.y, s * a.y), madd(t, b.z, s * a.z)};
}

}  // namespace brdf_detail

// The cell of x on axis k of the table (see the file comment, step 2).
template <int W>
CORAY_SIMD_INLINE BrdfCell<W> brdf_locate(const BrdfTableView& table, int k, const vfloat<W>& x) {
  const float* keys = table.search_keys[k];
  vint<W> i = vint<W>::zero();
  for (int step = table.first_step[k]; step > 0; step >>= 1) {
    const vint<W> probe = i + vint<W>(step);
    i = select(gather(keys, probe) <= x, probe, i);
  }
  const vfloat<W> lo = gather(keys, i);  // keys[i] = axis[i] for i <= size - 2
  const vfloat<W> hi = gather(table.axis[k], i + vint<W>(1));
  const vfloat<W> t = (x - lo) / (hi - lo);
  // max(NaN, 0) = 0 for every width (the second operand wins on unordered).
  return {i, min(max(t, vfloat<W>(0.0f)), vfloat<W>(1.0f))};
}

// Multilinear interpolation over D axes (8 or 16 corners).
template <int W, int D>
CORAY_SIMD_INLINE Vec3P<W> brdf_interpolate(const BrdfTableView& table, const BrdfCell<W> (&cell)[D]) {
  vint<W> base = cell[D - 1].index;  // the last axis has stride 1
  for (int k = 0; k < D - 1; ++k) base = base + cell[k].index * vint<W>(table.stride[k]);
  constexpr int kCorners = 1 << D;
  Vec3P<W> corner[kCorners];
  for (int m = 0; m < kCorners; ++m) {
    int offset = 0;
    for (int k = 0; k < D; ++k)
      if ((m >> k) & 1) offset += table.stride[k];
    corner[m] = brdf_detail::fetch<W>(table.rgbx, base + vint<W>(offset));
  }
  // Bit k of a corner's number is its side on axis k: reduce the last axis first.
  for (int k = D - 1; k >= 0; --k) {
    const int half = 1 << k;
    for (int m = 0; m < half; ++m) corner[m] = brdf_detail::lerp(cell[k].t, corner[m], corner[m + half]);
  }
  return corner[0];
}

// A kIsotropic or kIsotropicFull table (full_phi: the latter).
template <int W>
CORAY_SIMD_INLINE Vec3P<W> brdf_table_eval_isotropic(const BrdfTableView& table, bool full_phi, const Vec3P<W>& wi,
                                                     const Vec3P<W>& wo) {
  using F = vfloat<W>;
  const vmask<W> valid = (wi.z > F(0.0f)) & (wo.z > F(0.0f));
  if (none(valid)) return Vec3P<W>::splat(0.0f);
  const F cross = msub(wi.x, wo.y, wi.y * wo.x);
  const F dot_xy = madd(wi.x, wo.x, wi.y * wo.y);
  const F d = fast_atan2(cross, dot_xy);  // phi_out - phi_in in [-pi, pi]
  const F phi_diff = full_phi ? select(d < F(0.0f), d + F(brdf_detail::kTwoPi), d) : abs(d);
  const BrdfCell<W> cell[3] = {brdf_locate<W>(table, 0, brdf_detail::theta_of(wi.z)),
                               brdf_locate<W>(table, 1, brdf_detail::theta_of(wo.z)),
                               brdf_locate<W>(table, 2, phi_diff)};
  const Vec3P<W> f = brdf_interpolate<W, 3>(table, cell);
  return select(valid, f, Vec3P<W>::splat(0.0f));
}

template <int W>
CORAY_SIMD_INLINE Vec3P<W> brdf_table_eval_anisotropic(const BrdfTableView& table, const Vec3P<W>& wi,
                                                       const Vec3P<W>& wo) {
  using F = vfloat<W>;
  const vmask<W> valid = (wi.z > F(0.0f)) & (wo.z > F(0.0f));
  if (none(valid)) return Vec3P<W>::splat(0.0f);
  const BrdfCell<W> cell[4] = {brdf_locate<W>(table, 0, brdf_detail::theta_of(wi.z)),
                               brdf_locate<W>(table, 1, brdf_detail::phi_of(wi.y, wi.x)),
                               brdf_locate<W>(table, 2, brdf_detail::theta_of(wo.z)),
                               brdf_locate<W>(table, 3, brdf_detail::phi_of(wo.y, wo.x))};
  const Vec3P<W> f = brdf_interpolate<W, 4>(table, cell);
  return select(valid, f, Vec3P<W>::splat(0.0f));
}

// f(wi, wo) in 1/sr for W lanes of local-frame unit directions (the file comment has
// the method and the error bound). Every lane is computed; mask the result where lanes
// are inactive (any inputs are safe to pass there).
template <int W>
CORAY_SIMD_INLINE Vec3P<W> brdf_table_eval(const BrdfTableView& table, const Vec3P<W>& wi, const Vec3P<W>& wo) {
  if (table.kind == BrdfTableKind::kAnisotropic) return brdf_table_eval_anisotropic<W>(table, wi, wo);
  return brdf_table_eval_isotropic<W>(table, table.kind == BrdfTableKind::kIsotropicFull, wi, wo);
}

CORAY_ISA_END
