// Arrays of C packets of 16 rays (coray_intersect_packets16): every run of
// kPacketsPerFrustum consecutive packets (64 rays, e.g. an 8x8 pixel tile) is loaded
// as K packets of P lanes (P = the width the ISA traces a CorayRay16 with) and traced
// by trace_frustum_valid: as one frustum when its active lanes share an origin and an
// octant (traverse_frustum.h), else packet by packet. Per lane the results are those
// of coray_intersect16 / coray_occluded16.
#pragma once
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "accel/traverse_frustum.h"
#include "accel/traverse_packet.h"

CORAY_ISA_BEGIN

namespace packet_array_detail {
inline constexpr std::size_t kPacketsPerFrustum = 4;

// Loads sub-packet k (lanes [s P, s P + P) of C packet c of the run) or, past the
// end of the array, an empty one.
template <int P>
CORAY_SIMD_INLINE vmask<P> load_sub_packet(const int32_t* valid, const CorayRay16* rays, std::size_t c,
                                           std::size_t present, int s, PacketRay<P>& ray, PacketHitState<P>& hit,
                                           vmask<P>& requested) {
  static const int32_t kNoLanes[16] = {};
  static const CorayRay16 kNoRays = {};
  const bool here = c < present;
  const vmask<P> ok = load_packet<P>(here ? valid + 16 * c + s * P : kNoLanes, ray_view(here ? rays[c] : kNoRays, s * P),
                                     ray, hit.limit, requested);
  hit.clear_hit();
  return ok;
}

template <int P, bool Robust, bool Occlusion, class Finish>
inline void trace_packet_array(const SceneAccel& scene, const int32_t* valid, const CorayRay16* rays, std::size_t count,
                               Finish&& finish) {
  constexpr int S = 16 / P;                            // sub-packets per C packet
  constexpr int K = int(kPacketsPerFrustum) * S;       // sub-packets per frustum
  PacketRay<P> ray[K];
  PacketHitState<P> hit[K];
  vmask<P> ok[K], requested[K];
  for (std::size_t base = 0; base < count; base += kPacketsPerFrustum) {
    const std::size_t present = std::min(kPacketsPerFrustum, count - base);
    for (int k = 0; k < K; ++k)
      ok[k] = load_sub_packet<P>(valid + 16 * base, rays + base, std::size_t(k / S), present, k % S, ray[k], hit[k],
                                 requested[k]);
    trace_frustum_valid<P, K, Robust, Occlusion>(scene, ray, ok, hit);
    for (int k = 0; k < int(present) * S; ++k) finish(base + std::size_t(k / S), (k % S) * P, hit[k], ok[k], requested[k]);
  }
}
}  // namespace packet_array_detail

template <int P>
inline void intersect_packet_array(const SceneAccel& scene, const int32_t* valid, const CorayRay16* rays,
                                   CorayHit16* hits, std::size_t count) {
  auto finish = [&](std::size_t c, int offset, const PacketHitState<P>& hit, const vmask<P>&,
                    const vmask<P>& requested) { write_packet_hits<P>(scene, hit, requested, hit_view(hits[c], offset)); };
  if (scene.robust)
    packet_array_detail::trace_packet_array<P, true, false>(scene, valid, rays, count, finish);
  else
    packet_array_detail::trace_packet_array<P, false, false>(scene, valid, rays, count, finish);
}

template <int P>
inline void occluded_packet_array(const SceneAccel& scene, const int32_t* valid, const CorayRay16* rays,
                                  int32_t* occluded, std::size_t count) {
  auto finish = [&](std::size_t c, int offset, const PacketHitState<P>& hit, const vmask<P>& ok,
                    const vmask<P>& requested) {
    const uint32_t blocked = movemask(ok & (hit.limit == vfloat<P>::neg_inf()));
    for (uint32_t bits = movemask(requested); bits; bits &= bits - 1) {
      const int i = __builtin_ctz(bits);
      occluded[16 * c + std::size_t(offset + i)] = int32_t((blocked >> i) & 1u);
    }
  };
  if (scene.robust)
    packet_array_detail::trace_packet_array<P, true, true>(scene, valid, rays, count, finish);
  else
    packet_array_detail::trace_packet_array<P, false, true>(scene, valid, rays, count, finish);
}

CORAY_ISA_END
