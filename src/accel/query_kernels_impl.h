// Fills the QueryKernels table (query_kernels.h) of the translation unit's ISA. Each
// query_kernels_<isa>.cpp includes this, instantiates make_query_kernels<Native>()
// and returns a pointer to its static table.
//
// Packet widths per ISA (measured on Zen 1, see the traversal report):
//   scalar (Native 1): intersect4/8/16 loop over the lanes with the single-ray path;
//   sse4   (Native 4): 4 native; 8 as one packet of vfloat<8> = 2 x 4 lanes (a packet
//                      wider than SIMD amortizes the traversal decisions); 16 as two
//                      packets of 8;
//   avx2   (Native 8): 4 with SSE vfloat<4>; 8 native; 16 as one packet of vfloat<16>
//                      = 2 x 8 lanes;
//   avx512 (Native 16): 4 and 8 with the SSE/AVX2 types; 16 native.
// Arrays of 16-ray packets (intersect_packets16) are traced four packets at a time as
// K sub-packets of P16 lanes, one frustum where coherent.
// The robust (watertight) or fast (projection) triangle test is chosen once per query
// from SceneAccel::robust (a template parameter inside).
#pragma once
#include <cstddef>
#include <cstdint>

#include "accel/query_kernels.h"
#include "accel/traverse_all_hits.h"
#include "accel/traverse_packet.h"
#include "accel/traverse_packet_array.h"
#include "accel/traverse_ray1.h"
#include "accel/traverse_stream.h"

CORAY_ISA_BEGIN

namespace kernels_detail {

// Lane loop with the single-ray path (scalar ISA).
template <int N, class RayN, class HitN>
inline void intersect_lanes1(const SceneAccel& scene, const int32_t* valid, const RayN& r, HitN& h) {
  for (int i = 0; i < N; ++i) {
    if (!valid[i]) continue;
    const CorayRay ray{r.org_x[i], r.org_y[i], r.org_z[i], r.tnear[i], r.dir_x[i], r.dir_y[i], r.dir_z[i], r.tfar[i]};
    CorayHit hit;
    intersect1(scene, ray, hit);
    h.t[i] = hit.t;
    h.u[i] = hit.u;
    h.v[i] = hit.v;
    h.Ng_x[i] = hit.Ng_x;
    h.Ng_y[i] = hit.Ng_y;
    h.Ng_z[i] = hit.Ng_z;
    h.geometry_id[i] = hit.geometry_id;
    h.primitive_id[i] = hit.primitive_id;
    h.instance_id[i] = hit.instance_id;
  }
}

template <int N, class RayN>
inline void occluded_lanes1(const SceneAccel& scene, const int32_t* valid, const RayN& r, int32_t* occluded) {
  for (int i = 0; i < N; ++i) {
    if (!valid[i]) continue;
    const CorayRay ray{r.org_x[i], r.org_y[i], r.org_z[i], r.tnear[i], r.dir_x[i], r.dir_y[i], r.dir_z[i], r.tfar[i]};
    occluded[i] = occluded1(scene, ray) ? 1 : 0;
  }
}

// A C packet of N lanes traced as N / P packets of P lanes (P = 1: lane loop).
template <int N, int P, class RayN, class HitN>
inline void intersect_as(const SceneAccel& scene, const int32_t* valid, const RayN& r, HitN& h) {
  if constexpr (P == 1) {
    intersect_lanes1<N>(scene, valid, r, h);
  } else {
    for (int off = 0; off < N; off += P) intersect_packet<P>(scene, valid + off, ray_view(r, off), hit_view(h, off));
  }
}

template <int N, int P, class RayN>
inline void occluded_as(const SceneAccel& scene, const int32_t* valid, const RayN& r, int32_t* occluded) {
  if constexpr (P == 1) {
    occluded_lanes1<N>(scene, valid, r, occluded);
  } else {
    for (int off = 0; off < N; off += P) {
      const uint32_t bits = occluded_packet<P>(scene, valid + off, ray_view(r, off));
      for (int i = 0; i < P; ++i)
        if (valid[off + i]) occluded[off + i] = static_cast<int32_t>((bits >> i) & 1u);
    }
  }
}

constexpr int packet_width_for(int native, int n) {
  if (native == 1) return 1;
  if (native == 4) return n >= 8 ? 8 : 4;  // 8 and 16 as (2 x 4)-lane packets of 8
  return n;                                 // avx2: 4, 8, 16 (2 x 8); avx512: all native
}

}  // namespace kernels_detail

template <int Native>
inline QueryKernels make_query_kernels(const char* isa_name) {
  using namespace kernels_detail;
  constexpr int P4 = packet_width_for(Native, 4);
  constexpr int P8 = packet_width_for(Native, 8);
  constexpr int P16 = packet_width_for(Native, 16);
  QueryKernels k{};
  k.isa_name = isa_name;
  k.native_width = Native;
  k.intersect1 = [](const SceneAccel& s, const CorayRay& r, CorayHit& h) { intersect1(s, r, h); };
  k.occluded1 = [](const SceneAccel& s, const CorayRay& r) { return occluded1(s, r); };
  k.intersect4 = [](const SceneAccel& s, const int32_t* v, const CorayRay4& r, CorayHit4& h) {
    intersect_as<4, P4>(s, v, r, h);
  };
  k.intersect8 = [](const SceneAccel& s, const int32_t* v, const CorayRay8& r, CorayHit8& h) {
    intersect_as<8, P8>(s, v, r, h);
  };
  k.intersect16 = [](const SceneAccel& s, const int32_t* v, const CorayRay16& r, CorayHit16& h) {
    intersect_as<16, P16>(s, v, r, h);
  };
  k.occluded4 = [](const SceneAccel& s, const int32_t* v, const CorayRay4& r, int32_t* o) { occluded_as<4, P4>(s, v, r, o); };
  k.occluded8 = [](const SceneAccel& s, const int32_t* v, const CorayRay8& r, int32_t* o) { occluded_as<8, P8>(s, v, r, o); };
  k.occluded16 = [](const SceneAccel& s, const int32_t* v, const CorayRay16& r, int32_t* o) {
    occluded_as<16, P16>(s, v, r, o);
  };
  k.intersect_packets16 = [](const SceneAccel& s, const int32_t* v, const CorayRay16* r, CorayHit16* h, std::size_t n) {
    if constexpr (P16 == 1) {
      for (std::size_t c = 0; c < n; ++c) intersect_lanes1<16>(s, v + 16 * c, r[c], h[c]);
    } else {
      intersect_packet_array<P16>(s, v, r, h, n);
    }
  };
  k.occluded_packets16 = [](const SceneAccel& s, const int32_t* v, const CorayRay16* r, int32_t* o, std::size_t n) {
    if constexpr (P16 == 1) {
      for (std::size_t c = 0; c < n; ++c) occluded_lanes1<16>(s, v + 16 * c, r[c], o + 16 * c);
    } else {
      occluded_packet_array<P16>(s, v, r, o, n);
    }
  };
  k.intersect_stream = [](const SceneAccel& s, const CorayRay* r, CorayHit* h, std::size_t n) {
    intersect_stream<Native>(s, r, h, n);
  };
  k.occluded_stream = [](const SceneAccel& s, const CorayRay* r, uint8_t* o, std::size_t n) {
    occluded_stream<Native>(s, r, o, n);
  };
  k.intersect_all1 = [](const SceneAccel& s, const CorayRay& r, CorayHit* h, uint32_t cap) {
    return intersect_all1(s, r, h, cap);
  };
  return k;
}

CORAY_ISA_END
