// One ray against the triangles of a kd-tree leaf, several at once: the single-ray
// kernels' leaf test (traverse_ray1.h). A leaf's triangles are tested W at a time
// (kLeafGroupWidth: the native width, at most 8), lanes = triangles, with the
// watertight arithmetic of tri_detail::watertight_core, so the ray gets the bits the
// packet kernels compute for it (intersect_triangle.h). The vertex components are
// gathered from the mesh's TriangleVertices records by the leaf's references in the
// ray's permuted order (kx, ky, kz), so no shuffle is needed afterwards; the group's
// loads are independent of each other and of the tests, which lets the memory system
// fetch a leaf's records in parallel instead of one test's miss after another.
//
// Hits are reported in reference order, each checked against the current limit just
// before it is reported, so a caller sees exactly what testing the references one by
// one would give: the same hits, in the same order, with t <= limit at the call.
#pragma once
#include <cstdint>

#include "accel/intersect_triangle.h"

CORAY_ISA_BEGIN

inline constexpr int kLeafGroupWidth = kNativeWidth < 8 ? kNativeWidth : 8;


// Tests refs[0 .. count) against the ray. on_hit(t, u, v, ref) is called for each hit
// with tnear <= t <= limit (limit read at the call; on_hit may lower it) and returns
// true to stop. Returns true when stopped.
template <class OnHit>
CORAY_SIMD_INLINE bool intersect_watertight_group(const TriangleVertices* tris, const uint32_t* refs, uint32_t count,
                                                  const WatertightRay1& r, float tnear, float& limit,
                                                  OnHit&& on_hit) {
  constexpr int W = kLeafGroupWidth;
  using V = vfloat<W>;
  using I = vint<W>;
  if constexpr (W == 1) {
    for (uint32_t j = 0; j < count; ++j) {
      float t, u, v;
      if (intersect_watertight1(tris[refs[j]], r, tnear, limit, t, u, v) && on_hit(t, u, v, refs[j])) return true;
    }
    return false;
  } else {
    static_assert(sizeof(TriangleVertices) == 9 * sizeof(float), "gather offsets assume 9 packed floats");
    const float* base = tris[0].v0;
    const int kx = r.kx, ky = r.ky, kz = r.kz;
    const V ox(r.org[kx]), oy(r.org[ky]), oz(r.org[kz]);
    const V Sx(r.Sx), Sy(r.Sy), Sz(r.Sz), tn(tnear);
    for (uint32_t j = 0; j < count; j += W) {
      const uint32_t n = count - j < uint32_t(W) ? count - j : uint32_t(W);
      const vmask<W> active = I::step() < I(int32_t(n));
      // Inactive lanes read record 0 (always present when count > 0). (Loading each
      // record as three rows and transposing them measured only 1-2% faster than the
      // gathers on Zen 1, so the simpler gathers stay.)
      const I idx = select(active, I::loadu(active, reinterpret_cast<const int32_t*>(refs + j)), I::zero()) * I(9);
      const V Akx = gather(base, idx + I(kx)) - ox, Aky = gather(base, idx + I(ky)) - oy;
      const V Akz = gather(base, idx + I(kz)) - oz;
      const V Bkx = gather(base, idx + I(3 + kx)) - ox, Bky = gather(base, idx + I(3 + ky)) - oy;
      const V Bkz = gather(base, idx + I(3 + kz)) - oz;
      const V Ckx = gather(base, idx + I(6 + kx)) - ox, Cky = gather(base, idx + I(6 + ky)) - oy;
      const V Ckz = gather(base, idx + I(6 + kz)) - oz;
      V t, u, v;
      const vmask<W> hit = tri_detail::watertight_core<W>(active, Akx, Aky, Akz, Bkx, Bky, Bkz, Ckx, Cky, Ckz, Sx, Sy,
                                                          Sz, tn, V(limit), t, u, v);
      uint32_t bits = movemask(hit);
      if (bits == 0) continue;
      alignas(64) float ts[W], us[W], vs[W];
      storeu(ts, t);
      storeu(us, u);
      storeu(vs, v);
      for (; bits; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        if (ts[i] <= limit && on_hit(ts[i], us[i], vs[i], refs[j + uint32_t(i)])) return true;
      }
    }
    return false;
  }
}

CORAY_ISA_END
