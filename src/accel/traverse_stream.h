// Ray streams: N arbitrary AoS rays, regrouped into coherent packets of W lanes.
//
// Regrouping: the stream is cut into chunks of kStreamChunk rays (so the scratch
// space lives on the stack, no heap allocation). In a chunk each ray gets a 32-bit
// key: its direction octant (3 bits, the packet traversal's splitting criterion),
// its dominant axis (2 bits) and a 26-bit 2D Morton code of its cube-map direction
// coordinates (see ray_key); invalid rays get the key 0xFFFFFFFF and end up
// together at the back. The
// (key, index) pairs are radix-sorted (sort_chunk), unless the chunk is already in
// coherent order (coherent_order). Consecutive runs of W rays are gathered into SoA
// packets, kFrustumRays of them at a time traced together (as one frustum where they
// share an origin and an octant and are narrow, traverse_frustum.h; else packet by
// packet), and the results scattered back to the caller's order. A sorted group of
// kFrustumRays rays far apart in origin and direction (incoherent rays,
// group_is_scattered) is traced as single rays instead, several at a time with
// interleaved traversals (traverse_interleaved.h). Rays of one camera or of one
// light land in packets of neighbouring directions, and every packet is (almost
// always) a single octant, so it is traversed without being split.
// W = 1 (scalar ISA): the rays are traced one by one, in order.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "accel/traverse_frustum.h"
#include "accel/traverse_interleaved.h"
#include "accel/traverse_packet.h"
#include "accel/traverse_ray1.h"

CORAY_ISA_BEGIN

namespace stream_detail {
inline constexpr std::size_t kStreamChunk = 4096;

CORAY_SIMD_INLINE uint32_t spread_bits13(uint32_t x) {  // 13 bits -> every second bit
  x &= 0x1fffu;
  x = (x | (x << 8)) & 0x00ff00ffu;
  x = (x | (x << 4)) & 0x0f0f0f0fu;
  x = (x | (x << 2)) & 0x33333333u;
  x = (x | (x << 1)) & 0x55555555u;
  return x;
}

// Octant (3 bits) | dominant axis (2 bits) | 2D Morton code (13 + 13 bits) of the
// direction's cube-map coordinates (the two minor components over the major one).
// A pinhole camera's rays map linearly to cube-map coordinates, so the Morton order
// cuts the image into square-ish tiles.
CORAY_SIMD_INLINE uint32_t ray_key(const CorayRay& r) {
  const float org[3] = {r.org_x, r.org_y, r.org_z};
  const float dir[3] = {r.dir_x, r.dir_y, r.dir_z};
  if (!trav_detail::ray_is_valid(org, dir, r.tnear, r.tfar)) return 0xFFFFFFFFu;
  const uint32_t octant = (std::signbit(dir[0]) ? 1u : 0u) | (std::signbit(dir[1]) ? 2u : 0u) |
                          (std::signbit(dir[2]) ? 4u : 0u);
  const float ax = std::fabs(dir[0]), ay = std::fabs(dir[1]), az = std::fabs(dir[2]);
  uint32_t major = 0;
  if (ay > ax) major = 1;
  if (az > (major == 0 ? ax : ay)) major = 2;
  const uint32_t a = major == 0 ? 1u : 0u, b = major == 2 ? 1u : 2u;
  const float inv = 1.0f / std::fabs(dir[major]);
  const float cu = dir[a] * inv, cv = dir[b] * inv;  // in [-1, 1]
  const uint32_t qu = static_cast<uint32_t>((cu + 1.0f) * 4095.5f);
  const uint32_t qv = static_cast<uint32_t>((cv + 1.0f) * 4095.5f);
  return (octant << 29) | (major << 27) | (spread_bits13(qu) << 1) | spread_bits13(qv);
}

// Sorted (key << 32 | index) of rays [0, n) of the chunk: an LSD radix sort of the
// 32-bit keys in three 11-bit passes (stable, so equal keys keep the caller's order);
// a pass whose digit is the same for all rays (the octant and axis bits of a coherent
// chunk, typically) is skipped.
CORAY_SIMD_INLINE void sort_chunk(const CorayRay* rays, std::size_t n, uint64_t* order, uint64_t* scratch) {
  for (std::size_t i = 0; i < n; ++i) order[i] = (static_cast<uint64_t>(ray_key(rays[i])) << 32) | i;
  uint64_t* src = order;
  uint64_t* dst = scratch;
  for (int shift = 32; shift < 64; shift += 11) {
    uint32_t count[2048] = {};
    for (std::size_t i = 0; i < n; ++i) ++count[(src[i] >> shift) & 2047u];
    if (count[(src[0] >> shift) & 2047u] == n) continue;
    uint32_t sum = 0;
    for (uint32_t& c : count) {
      const uint32_t x = c;
      c = sum;
      sum += x;
    }
    for (std::size_t i = 0; i < n; ++i) dst[count[(src[i] >> shift) & 2047u]++] = src[i];
    std::swap(src, dst);
  }
  if (src != order) std::copy(src, src + n, order);
}

template <int W>
struct alignas(64) PacketSoA {
  float org[3][W], dir[3][W], tnear[W], tfar[W];
  int32_t valid[W];
  RaySoAView view() const {
    return RaySoAView{{org[0], org[1], org[2]}, {dir[0], dir[1], dir[2]}, tnear, tfar};
  }
};

template <int W>
CORAY_SIMD_INLINE void gather_packet(PacketSoA<W>& p, const CorayRay* rays, const uint64_t* order, std::size_t n) {
  for (std::size_t i = 0; i < static_cast<std::size_t>(W); ++i) {
    if (i < n) {
      const CorayRay& r = rays[static_cast<uint32_t>(order[i])];
      p.org[0][i] = r.org_x;
      p.org[1][i] = r.org_y;
      p.org[2][i] = r.org_z;
      p.dir[0][i] = r.dir_x;
      p.dir[1][i] = r.dir_y;
      p.dir[2][i] = r.dir_z;
      p.tnear[i] = r.tnear;
      p.tfar[i] = r.tfar;
      p.valid[i] = -1;
    } else {
      p.org[0][i] = p.org[1][i] = p.org[2][i] = 0.0f;
      p.dir[0][i] = p.dir[1][i] = p.dir[2][i] = 1.0f;
      p.tnear[i] = p.tfar[i] = 0.0f;
      p.valid[i] = 0;
    }
  }
}
}  // namespace stream_detail

namespace stream_detail {
// Sorted rays are traced kFrustumRays at a time (K packets of W lanes) as a frustum
// when they share an origin and an octant (traverse_frustum.h), else packet by packet.
inline constexpr int kFrustumRays = 64;

// Gathers and loads packet k of the group starting at order[0] (n rays left).
template <int W>
CORAY_SIMD_INLINE vmask<W> load_group_packet(PacketSoA<W>& soa, const CorayRay* rays, const uint64_t* order,
                                             std::size_t n, int k, PacketRay<W>& ray, PacketHitState<W>& hit,
                                             vmask<W>& requested) {
  const std::size_t begin = std::size_t(k) * W;
  gather_packet<W>(soa, rays, order + std::min(begin, n), begin < n ? std::min<std::size_t>(W, n - begin) : 0);
  const vmask<W> ok = load_packet<W>(soa.valid, soa.view(), ray, hit.limit, requested);
  hit.clear_hit();
  return ok;
}

// True when the chunk's own order is already coherent: every run of kFrustumRays
// consecutive rays (the last may be shorter) has one origin and one direction octant
// (a camera's tiles or rows, a light's shadow rays). Such a chunk is traced in the
// caller's order: no sort, and the gathers and hit writes run through memory in order.
inline bool coherent_order(const CorayRay* rays, std::size_t n) {
  for (std::size_t g = 0; g < n; g += kFrustumRays) {
    const CorayRay& a = rays[g];
    const bool sx = std::signbit(a.dir_x), sy = std::signbit(a.dir_y), sz = std::signbit(a.dir_z);
    const std::size_t end = std::min<std::size_t>(n, g + kFrustumRays);
    for (std::size_t i = g + 1; i < end; ++i) {
      const CorayRay& r = rays[i];
      if (r.org_x != a.org_x || r.org_y != a.org_y || r.org_z != a.org_z || std::signbit(r.dir_x) != sx ||
          std::signbit(r.dir_y) != sy || std::signbit(r.dir_z) != sz)
        return false;
    }
  }
  return true;
}

// Packets pay for the union of their lanes' cells, so rays that lie apart in origin
// and in direction are traced as single rays (interleaved, traverse_interleaved.h)
// instead. A sorted group goes to the single rays when its origins spread over more
// than kPacketOriginSpread of the scene's largest extent on some axis and its unit
// directions over more than kPacketDirectionSpread on some axis (about 6 degrees).
// A camera's or a light's rays share one origin, and parallel rays (an orthographic
// camera) one direction: both stay packets. Bounce, ambient-occlusion and
// ray_bench's incoherent rays start all over the scene, and a group of 64 of 4096
// sorted random directions covers about 4 pi / 64 sr (a cap some 25 degrees across).
inline constexpr float kPacketOriginSpread = 1.0f / 32.0f;
inline constexpr float kPacketDirectionSpread = 0.1f;

// The largest origin spread (any axis) a packet group may have in this scene.
inline float packet_origin_limit(const SceneAccel& scene) {
  const Box3& b = scene.top.bounds;
  float extent = 0.0f;
  for (int a = 0; a < 3; ++a) {
    const float e = b.hi[a] - b.lo[a];
    if (e > extent) extent = e;  // NaN ignored
  }
  return extent * kPacketOriginSpread;
}

// Per-axis spread (largest minus smallest) of v(rays[order[j]]) over j < m, false
// when it exceeds `limit` on some axis (or is NaN: invalid rays, sorted to the back,
// may send a group to the single rays, which give them their miss as well).
template <class Vec>
CORAY_SIMD_INLINE bool spread_within(const CorayRay* rays, const uint64_t* order, std::size_t m, float limit,
                                     Vec&& v) {
  float lo[3], hi[3];
  v(rays[static_cast<uint32_t>(order[0])], lo);
  std::copy(lo, lo + 3, hi);
  for (std::size_t j = 1; j < m; ++j) {
    float x[3];
    v(rays[static_cast<uint32_t>(order[j])], x);
    for (int k = 0; k < 3; ++k) {
      lo[k] = x[k] < lo[k] ? x[k] : lo[k];
      hi[k] = x[k] > hi[k] ? x[k] : hi[k];
    }
  }
  for (int k = 0; k < 3; ++k)
    if (!(hi[k] - lo[k] <= limit)) return false;
  return true;
}

// True when the m sorted rays rays[order[0 .. m-1]] are better traced one by one.
inline bool group_is_scattered(const CorayRay* rays, const uint64_t* order, std::size_t m, float origin_limit) {
  if (spread_within(rays, order, m, origin_limit, [](const CorayRay& r, float o[3]) {
        o[0] = r.org_x, o[1] = r.org_y, o[2] = r.org_z;
      }))
    return false;
  return !spread_within(rays, order, m, kPacketDirectionSpread, [](const CorayRay& r, float d[3]) {
    const float inv = 1.0f / std::sqrt(r.dir_x * r.dir_x + r.dir_y * r.dir_y + r.dir_z * r.dir_z);
    d[0] = r.dir_x * inv, d[1] = r.dir_y * inv, d[2] = r.dir_z * inv;
  });
}

// Traces count rays (W > 1) chunk by chunk, in the chunk's own order when it is
// coherent_order, else sorted by ray_key, kFrustumRays at a time: groups that are not
// scattered through trace_frustum_valid, handing each packet to
// finish(ray_index_of(j), m, hit, ok) (its m rays, the j-th of which is
// rays[ray_index_of(j)]); the scattered groups' rays, collected per chunk, through
// singles(ray_index_of, m), which traces rays[ray_index_of(0 .. m-1)] one by one.
template <int W, bool Occlusion, class Finish, class Singles>
inline void trace_stream(const SceneAccel& scene, const CorayRay* rays, std::size_t count, Finish&& finish,
                         Singles&& singles) {
  constexpr int K = kFrustumRays / W;
  uint64_t order[kStreamChunk], scratch[kStreamChunk];
  uint32_t scattered[kStreamChunk];
  PacketSoA<W> soa;
  PacketRay<W> ray[K];
  PacketHitState<W> hit[K];
  vmask<W> ok[K], requested[K];
  const float origin_limit = packet_origin_limit(scene);
  for (std::size_t base = 0; base < count; base += kStreamChunk) {
    const std::size_t n = std::min(kStreamChunk, count - base);
    const CorayRay* chunk = rays + base;
    const bool in_order = coherent_order(chunk, n);
    if (in_order) {
      for (std::size_t i = 0; i < n; ++i) order[i] = i;
    } else {
      sort_chunk(chunk, n, order, scratch);
    }
    std::size_t scattered_count = 0;
    for (std::size_t i = 0; i < n; i += std::size_t(K) * W) {
      const std::size_t m = std::min<std::size_t>(std::size_t(K) * W, n - i);
      if (!in_order && group_is_scattered(chunk, order + i, m, origin_limit)) {
        for (std::size_t j = 0; j < m; ++j) scattered[scattered_count++] = static_cast<uint32_t>(order[i + j]);
        continue;
      }
      for (int k = 0; k < K; ++k) ok[k] = load_group_packet<W>(soa, chunk, order + i, n - i, k, ray[k], hit[k], requested[k]);
      if (scene.robust)
        trace_frustum_valid<W, K, true, Occlusion>(scene, ray, ok, hit);
      else
        trace_frustum_valid<W, K, false, Occlusion>(scene, ray, ok, hit);
      for (int k = 0; k < K; ++k) {
        const std::size_t begin = i + std::size_t(k) * W;
        if (begin >= n) break;
        const uint64_t* slice = order + begin;
        finish([&](std::size_t j) { return base + static_cast<uint32_t>(slice[j]); },
               std::min<std::size_t>(W, n - begin), hit[k], ok[k], requested[k]);
      }
    }
    if (scattered_count > 0)
      singles([&](std::size_t j) { return base + scattered[j]; }, scattered_count);
  }
}
}  // namespace stream_detail

template <int W>
inline void intersect_stream(const SceneAccel& scene, const CorayRay* rays, CorayHit* hits, std::size_t count) {
  if constexpr (W == 1) {
    for (std::size_t i = 0; i < count; ++i) intersect1(scene, rays[i], hits[i]);
  } else {
    alignas(64) float t[W], u[W], v[W], ng[3][W];
    alignas(64) uint32_t geom[W], prim[W], inst[W];
    const HitSoAView out{t, u, v, {ng[0], ng[1], ng[2]}, geom, prim, inst};
    stream_detail::trace_stream<W, false>(
        scene, rays, count,
        [&](auto ray_index_of, std::size_t m, const PacketHitState<W>& hit, const vmask<W>&, const vmask<W>& requested) {
          write_packet_hits<W>(scene, hit, requested, out);
          for (std::size_t j = 0; j < m; ++j) {
            CorayHit& h = hits[ray_index_of(j)];
            h.t = t[j];
            h.u = u[j];
            h.v = v[j];
            h.Ng_x = ng[0][j];
            h.Ng_y = ng[1][j];
            h.Ng_z = ng[2][j];
            h.geometry_id = geom[j];
            h.primitive_id = prim[j];
            h.instance_id = inst[j];
          }
        },
        [&](auto ray_index_of, std::size_t m) { intersect_interleaved(scene, rays, m, ray_index_of, hits); });
  }
}

template <int W>
inline void occluded_stream(const SceneAccel& scene, const CorayRay* rays, uint8_t* occluded, std::size_t count) {
  if constexpr (W == 1) {
    for (std::size_t i = 0; i < count; ++i) occluded[i] = occluded1(scene, rays[i]) ? 1 : 0;
  } else {
    stream_detail::trace_stream<W, true>(
        scene, rays, count,
        [&](auto ray_index_of, std::size_t m, const PacketHitState<W>& hit, const vmask<W>& ok, const vmask<W>&) {
          const uint32_t bits = movemask(ok & (hit.limit == vfloat<W>::neg_inf()));
          for (std::size_t j = 0; j < m; ++j) occluded[ray_index_of(j)] = (bits >> j) & 1u;
        },
        [&](auto ray_index_of, std::size_t m) { occluded_interleaved(scene, rays, m, ray_index_of, occluded); });
  }
}

CORAY_ISA_END
