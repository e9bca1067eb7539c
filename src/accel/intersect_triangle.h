// Ray/triangle tests used by the traversal kernels (traverse_*.h).
//
//   * Projection test (Wald 2004, "Realtime Ray Tracing and Interactive Global
//     Illumination", ch. 7): the fast default. One ProjectionTriangle (48 bytes, one
//     cache line at most) per triangle; in a packet all lanes test the same triangle,
//     so the record is loaded once and broadcast.
//   * Watertight test (Woop, Benthin, Wald 2013, JCGT 2(1) "Watertight Ray/Triangle
//     Intersection"): scene flag `robust`. The per-ray constants (kx, ky, kz and the
//     shear Sx, Sy, Sz) are computed once per ray (WatertightRay1) or once per packet
//     (WatertightPacket).
//
// Both tests report t, u, v with hit = (1-u-v) p0 + u p1 + v p2 (coray.h), and accept a
// hit when tnear <= t <= tfar (both ends inclusive; tfar is the current closest t) and
// t is finite.
//
// Watertight precision: every form of the watertight test (one ray, a packet against one
// triangle, one ray against a group of triangles: intersect_triangle_group.h) runs the
// same float operations, tri_detail::watertight_core, so within one ISA a ray gets the
// same t, u, v bits from every query. Its watertightness rests on two triangles that
// share an edge computing exactly negated edge functions: the products are rounded
// separately (GCC would otherwise contract a*b - c*d into one fma, which breaks the
// antisymmetry), a shared vertex is sheared by the same instruction in every triangle,
// and an edge function that is exactly 0 is recomputed in double from the same float
// sheared coordinates (the paper's fallback).
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "accel/triangle_records.h"
#include "simd/simd.h"

CORAY_ISA_BEGIN

namespace tri_detail {
inline constexpr uint32_t kMod3[5] = {0, 1, 2, 0, 1};
inline constexpr float kInf = std::numeric_limits<float>::infinity();
}  // namespace tri_detail

// ---------------------------------------------------------------------------
// Projection test, one ray.
// Returns true and writes t, u, v when the ray hits with tnear <= t <= tfar.
CORAY_SIMD_INLINE bool intersect_projection1(const ProjectionTriangle& tri, const float org[3],
                                             const float dir[3], float tnear, float tfar,
                                             float& t_out, float& u_out, float& v_out) {
  const uint32_t k = tri.k;
  const uint32_t ku = tri_detail::kMod3[k + 1];
  const uint32_t kv = tri_detail::kMod3[k + 2];
  const float denom = dir[k] + tri.n_u * dir[ku] + tri.n_v * dir[kv];
  const float num = tri.n_d - org[k] - tri.n_u * org[ku] - tri.n_v * org[kv];
  const float t = num / denom;
  if (!(t >= tnear && t <= tfar && t < tri_detail::kInf)) return false;  // NaN fails too
  const float hu = org[ku] + t * dir[ku];
  const float hv = org[kv] + t * dir[kv];
  const float beta = tri.b_nu * hu + tri.b_nv * hv + tri.b_d;
  if (!(beta >= 0.0f)) return false;
  const float gamma = tri.c_nu * hu + tri.c_nv * hv + tri.c_d;
  if (!(gamma >= 0.0f && beta + gamma <= 1.0f)) return false;
  t_out = t;
  u_out = beta;
  v_out = gamma;
  return true;
}

// ---------------------------------------------------------------------------
// Watertight test, one ray: per-ray precomputation (section 3 of the paper).
struct WatertightRay1 {
  float org[3];
  int kx, ky, kz;
  float Sx, Sy, Sz;
};

CORAY_SIMD_INLINE WatertightRay1 make_watertight_ray1(const float org[3], const float dir[3]) {
  WatertightRay1 r;
  r.org[0] = org[0];
  r.org[1] = org[1];
  r.org[2] = org[2];
  const float ax = std::fabs(dir[0]), ay = std::fabs(dir[1]), az = std::fabs(dir[2]);
  int kz = 0;
  if (ay > ax) kz = 1;
  if (az > (kz == 0 ? ax : ay)) kz = 2;
  int kx = kz + 1 == 3 ? 0 : kz + 1;
  int ky = kx + 1 == 3 ? 0 : kx + 1;
  // Swap kx and ky to preserve the winding direction of triangles.
  if (dir[kz] < 0.0f) {
    const int tmp = kx;
    kx = ky;
    ky = tmp;
  }
  r.kx = kx;
  r.ky = ky;
  r.kz = kz;
  r.Sx = dir[kx] / dir[kz];
  r.Sy = dir[ky] / dir[kz];
  r.Sz = 1.0f / dir[kz];
  return r;
}

namespace tri_detail {
// Keeps the compiler from fusing a product into a following add/sub (an empty asm
// that "changes" the register). A helper over the public vfloat layout; the SIMD
// layer may later provide it.
template <int W>
CORAY_SIMD_INLINE void no_contract(vfloat<W>& x) {
  if constexpr (requires { x.lo; x.hi; }) {
    no_contract(x.lo);
    no_contract(x.hi);
  } else {
    asm("" : "+v"(x.v));
  }
}

// The watertight test from the vertices relative to the ray origin, in the ray's
// permuted frame (A_kx = A[kx] - org[kx], ...), W lanes at once. The lanes are either
// the rays of a packet against one triangle (intersect_watertight) or one ray against
// W triangles (intersect_watertight_group, the single-ray kernels): the same
// operations in the same order, and every vfloat<W> operation gives the bits of
// vfloat<1>'s (simd/vfloat1.h), so a ray gets the same t, u, v from every query of one
// ISA whatever the packet width.
//
//   * shear with one nmadd per coordinate (the same instruction for every vertex, so a
//     shared vertex gets the same sheared coordinates in every triangle);
//   * edge functions as two separately rounded products and one subtraction
//     (no_contract keeps the compiler from fusing them, so the two triangles of a
//     shared edge get exactly negated values), and, for lanes where an edge function
//     is exactly 0, the paper's recomputation in double from the same float sheared
//     coordinates;
//   * t from the barycentric weights (U, V, W) / det and the scaled z coordinates,
//     rather than the paper's (U Az + V Bz + W Cz) / det: the weights lie in [0, 1]
//     for a hit, so t overflows only where it is itself beyond float range (the
//     paper's numerator overflows for coordinates above about 2^42).
// Returns the lanes of `active` that hit with tnear <= t <= tfar and t finite.
template <int W>
CORAY_SIMD_INLINE vmask<W> watertight_core(const vmask<W>& active, const vfloat<W>& Akx, const vfloat<W>& Aky,
                                           const vfloat<W>& Akz, const vfloat<W>& Bkx, const vfloat<W>& Bky,
                                           const vfloat<W>& Bkz, const vfloat<W>& Ckx, const vfloat<W>& Cky,
                                           const vfloat<W>& Ckz, const vfloat<W>& Sx, const vfloat<W>& Sy,
                                           const vfloat<W>& Sz, const vfloat<W>& tnear, const vfloat<W>& tfar,
                                           vfloat<W>& t_out, vfloat<W>& u_out, vfloat<W>& v_out) {
  using V = vfloat<W>;
  using M = vmask<W>;
  t_out = u_out = v_out = V(0.0f);  // defined on every return (read only where hit)
  // Shear and scale (one nmadd each: Ax = A[kx] - Sx * A[kz]).
  const V Ax = nmadd(Sx, Akz, Akx), Ay = nmadd(Sy, Akz, Aky);
  const V Bx = nmadd(Sx, Bkz, Bkx), By = nmadd(Sy, Bkz, Bky);
  const V Cx = nmadd(Sx, Ckz, Ckx), Cy = nmadd(Sy, Ckz, Cky);
  // Edge functions: two separately rounded products, one subtraction.
  V u0 = Cx * By, u1 = Cy * Bx, v0 = Ax * Cy, v1 = Ay * Cx, w0 = Bx * Ay, w1 = By * Ax;
  no_contract(u0);
  no_contract(u1);
  no_contract(v0);
  no_contract(v1);
  no_contract(w0);
  no_contract(w1);
  V U = u0 - u1, Vb = v0 - v1, Wb = w0 - w1;
  const V zero(0.0f);
  // A nonzero float edge function has the sign of the exact one (each product is
  // rounded monotonically), so lanes with a strictly negative and a strictly positive
  // value miss whatever the fallback computes: test them first, which is all most
  // triangle tests need.
  M m = andnot(((U < zero) | (Vb < zero) | (Wb < zero)) & ((U > zero) | (Vb > zero) | (Wb > zero)), active);
  if (none(m)) return m;
  const M exact_zero = m & ((U == zero) | (Vb == zero) | (Wb == zero));
  if (any(exact_zero)) {
    // The paper's fallback: recompute the edge functions in double (exact products)
    // from the same float sheared coordinates, for those lanes only.
    alignas(64) float ax[W], ay[W], bx[W], by[W], cx[W], cy[W], uu[W], vv[W], ww[W];
    storeu(ax, Ax), storeu(ay, Ay), storeu(bx, Bx), storeu(by, By), storeu(cx, Cx), storeu(cy, Cy);
    storeu(uu, U), storeu(vv, Vb), storeu(ww, Wb);
    for (uint32_t bits = movemask(exact_zero); bits; bits &= bits - 1) {
      const int i = __builtin_ctz(bits);
      uu[i] = static_cast<float>(static_cast<double>(cx[i]) * by[i] - static_cast<double>(cy[i]) * bx[i]);
      vv[i] = static_cast<float>(static_cast<double>(ax[i]) * cy[i] - static_cast<double>(ay[i]) * cx[i]);
      ww[i] = static_cast<float>(static_cast<double>(bx[i]) * ay[i] - static_cast<double>(by[i]) * ax[i]);
    }
    U = V::loadu(uu);
    Vb = V::loadu(vv);
    Wb = V::loadu(ww);
    m = andnot(((U < zero) | (Vb < zero) | (Wb < zero)) & ((U > zero) | (Vb > zero) | (Wb > zero)), m);
    if (none(m)) return m;
  }
  const V det = U + Vb + Wb;
  m &= det != zero;
  if (none(m)) return m;
  const V inv_det = V(1.0f) / det;
  const V b0 = U * inv_det, b1 = Vb * inv_det, b2 = Wb * inv_det;
  const V t = madd(b0, Sz * Akz, madd(b1, Sz * Bkz, b2 * (Sz * Ckz)));
  m &= (t >= tnear) & (t <= tfar) & (t < V(kInf));
  t_out = t;
  u_out = b1;
  v_out = b2;
  return m;
}
}  // namespace tri_detail

// Watertight test, one ray. Returns true and writes t, u, v when tnear <= t <= tfar.
// The W = 1 form of watertight_core: the same bits as any packet or group test of the
// same ISA for this ray and triangle.
CORAY_SIMD_INLINE bool intersect_watertight1(const TriangleVertices& tri, const WatertightRay1& r,
                                             float tnear, float tfar, float& t_out, float& u_out,
                                             float& v_out) {
  using V = vfloat<1>;
  const int kx = r.kx, ky = r.ky, kz = r.kz;
  const V Akx = V(tri.v0[kx] - r.org[kx]), Aky = V(tri.v0[ky] - r.org[ky]), Akz = V(tri.v0[kz] - r.org[kz]);
  const V Bkx = V(tri.v1[kx] - r.org[kx]), Bky = V(tri.v1[ky] - r.org[ky]), Bkz = V(tri.v1[kz] - r.org[kz]);
  const V Ckx = V(tri.v2[kx] - r.org[kx]), Cky = V(tri.v2[ky] - r.org[ky]), Ckz = V(tri.v2[kz] - r.org[kz]);
  V t, u, v;
  const vmask<1> hit = tri_detail::watertight_core<1>(vmask<1>(true), Akx, Aky, Akz, Bkx, Bky, Bkz, Ckx, Cky, Ckz,
                                                      V(r.Sx), V(r.Sy), V(r.Sz), V(tnear), V(tfar), t, u, v);
  if (none(hit)) return false;
  t_out = t.v;
  u_out = u.v;
  v_out = v.v;
  return true;
}

// ---------------------------------------------------------------------------
// Projection test, W lanes against one triangle. `org_common` variant: all lanes
// share the origin (scalar org), which makes the plane numerator a scalar.
// Returns the mask of lanes that hit with tnear <= t <= tfar; writes t, u, v there
// (other lanes of t_out/u_out/v_out hold garbage).
template <int W>
CORAY_SIMD_INLINE vmask<W> intersect_projection(const ProjectionTriangle& tri, const vmask<W>& active,
                                                const vfloat<W> org[3], const vfloat<W> dir[3],
                                                const vfloat<W>& tnear, const vfloat<W>& tfar,
                                                vfloat<W>& t_out, vfloat<W>& u_out, vfloat<W>& v_out) {
  const uint32_t k = tri.k;
  const uint32_t ku = tri_detail::kMod3[k + 1];
  const uint32_t kv = tri_detail::kMod3[k + 2];
  const vfloat<W> n_u(tri.n_u), n_v(tri.n_v);
  const vfloat<W> denom = madd(n_v, dir[kv], madd(n_u, dir[ku], dir[k]));
  const vfloat<W> num = vfloat<W>(tri.n_d) - org[k] - n_u * org[ku] - n_v * org[kv];
  const vfloat<W> t = num / denom;
  vmask<W> m = active & (t >= tnear) & (t <= tfar) & (t < vfloat<W>(tri_detail::kInf));
  if (none(m)) return m;
  const vfloat<W> hu = madd(t, dir[ku], org[ku]);
  const vfloat<W> hv = madd(t, dir[kv], org[kv]);
  const vfloat<W> beta = madd(vfloat<W>(tri.b_nu), hu, madd(vfloat<W>(tri.b_nv), hv, vfloat<W>(tri.b_d)));
  const vfloat<W> gamma = madd(vfloat<W>(tri.c_nu), hu, madd(vfloat<W>(tri.c_nv), hv, vfloat<W>(tri.c_d)));
  m &= (beta >= vfloat<W>(0.0f)) & (gamma >= vfloat<W>(0.0f)) & (beta + gamma <= vfloat<W>(1.0f));
  t_out = t;
  u_out = beta;
  v_out = gamma;
  return m;
}

template <int W>
CORAY_SIMD_INLINE vmask<W> intersect_projection_common_origin(
    const ProjectionTriangle& tri, const vmask<W>& active, const float org[3], const vfloat<W> dir[3],
    const vfloat<W>& tnear, const vfloat<W>& tfar, vfloat<W>& t_out, vfloat<W>& u_out, vfloat<W>& v_out) {
  const uint32_t k = tri.k;
  const uint32_t ku = tri_detail::kMod3[k + 1];
  const uint32_t kv = tri_detail::kMod3[k + 2];
  const vfloat<W> denom = madd(vfloat<W>(tri.n_v), dir[kv], madd(vfloat<W>(tri.n_u), dir[ku], dir[k]));
  const float num = tri.n_d - org[k] - tri.n_u * org[ku] - tri.n_v * org[kv];  // scalar
  const vfloat<W> t = vfloat<W>(num) / denom;
  vmask<W> m = active & (t >= tnear) & (t <= tfar) & (t < vfloat<W>(tri_detail::kInf));
  if (none(m)) return m;
  const vfloat<W> hu = madd(t, dir[ku], vfloat<W>(org[ku]));
  const vfloat<W> hv = madd(t, dir[kv], vfloat<W>(org[kv]));
  const vfloat<W> beta = madd(vfloat<W>(tri.b_nu), hu, madd(vfloat<W>(tri.b_nv), hv, vfloat<W>(tri.b_d)));
  const vfloat<W> gamma = madd(vfloat<W>(tri.c_nu), hu, madd(vfloat<W>(tri.c_nv), hv, vfloat<W>(tri.c_d)));
  m &= (beta >= vfloat<W>(0.0f)) & (gamma >= vfloat<W>(0.0f)) & (beta + gamma <= vfloat<W>(1.0f));
  t_out = t;
  u_out = beta;
  v_out = gamma;
  return m;
}

// ---------------------------------------------------------------------------
// Watertight test, W lanes against one triangle. The per-packet precomputation is
// done once (make_watertight_packet). Lanes of a packet share direction signs, not
// necessarily the dominant axis kz:
//   * uniform packets (every active lane has the same kx, ky, kz, the common case
//     for coherent rays) run the paper's float algorithm W-wide: shear with one
//     nmadd per coordinate (the same instruction for every vertex, so a shared vertex
//     gets the same sheared coordinates in every triangle), edge functions as two
//     separately rounded products and one subtraction (no_contract keeps the compiler
//     from fusing them, so the two triangles of a shared edge get exactly negated
//     values), and, for lanes where an edge function is exactly 0, the paper's
//     double-precision recomputation from the same float sheared coordinates;
//   * other packets test lane by lane with intersect_watertight1.
template <int W>
struct WatertightPacket {
  WatertightRay1 lane[W];
  bool uniform;
  int kx, ky, kz;
  vfloat<W> Sx, Sy, Sz;
};

template <int W>
inline void make_watertight_packet(WatertightPacket<W>& p, const vmask<W>& active,
                                              const vfloat<W> org[3], const vfloat<W> dir[3]) {
  using V = vfloat<W>;
  using I = vint<W>;
  // The dominant axis kz of every lane at once, by make_watertight_ray1's rule, and
  // whether dir[kz] is negative (which swaps kx and ky). Packets whose active lanes
  // agree on both (coherent packets almost always do) get their shear constants as
  // three vector divisions, the same IEEE quotients as the scalar set-up; only the
  // others fall back to one WatertightRay1 per lane.
  const V ax = abs(dir[0]), ay = abs(dir[1]), az = abs(dir[2]);
  const vmask<W> y_major = ay > ax;
  const vmask<W> z_major = az > select(y_major, ay, ax);
  const I kz_lanes = select(z_major, I(2), select(y_major, I(1), I(0)));
  const V dz = select(z_major, dir[2], select(y_major, dir[1], dir[0]));
  const uint32_t bits = movemask(active);
  const int first = bits ? __builtin_ctz(bits) : 0;
  alignas(64) int32_t kz_of[W];
  storeu(kz_of, kz_lanes);
  const int kz = kz_of[first];
  const uint32_t negative = movemask(dz < V(0.0f)) & bits;
  p.uniform = bits == 0 || ((movemask(kz_lanes == I(kz)) & bits) == bits && (negative == 0 || negative == bits));
  if (p.uniform) {
    int kx = kz + 1 == 3 ? 0 : kz + 1;
    int ky = kx + 1 == 3 ? 0 : kx + 1;
    if (negative != 0) std::swap(kx, ky);  // preserve the winding direction
    p.kx = kx;
    p.ky = ky;
    p.kz = kz;
    const V zero(0.0f);
    p.Sx = select(active, dir[kx] / dir[kz], zero);
    p.Sy = select(active, dir[ky] / dir[kz], zero);
    p.Sz = select(active, V(1.0f) / dir[kz], zero);
    return;
  }
  alignas(64) float o[3][W], d[3][W];
  for (int a = 0; a < 3; ++a) {
    storeu(o[a], org[a]);
    storeu(d[a], dir[a]);
  }
  for (uint32_t rest = bits; rest; rest &= rest - 1) {
    const int i = __builtin_ctz(rest);
    const float oi[3] = {o[0][i], o[1][i], o[2][i]};
    const float di[3] = {d[0][i], d[1][i], d[2][i]};
    p.lane[i] = make_watertight_ray1(oi, di);
  }
}

template <int W>
CORAY_SIMD_INLINE vmask<W> intersect_watertight(const TriangleVertices& tri, const WatertightPacket<W>& p,
                                                const vmask<W>& active, const vfloat<W> org[3],
                                                const vfloat<W>& tnear, const vfloat<W>& tfar,
                                                vfloat<W>& t_out, vfloat<W>& u_out, vfloat<W>& v_out,
                                                const float* org_common = nullptr) {
  using V = vfloat<W>;
  using M = vmask<W>;
  if (!p.uniform) {
    alignas(64) float tn[W], tf[W], to[W], uo[W], vo[W];
    storeu(tn, tnear);
    storeu(tf, tfar);
    uint32_t hit_bits = 0;
    for (uint32_t bits = movemask(active); bits; bits &= bits - 1) {
      const int i = __builtin_ctz(bits);
      to[i] = uo[i] = vo[i] = 0.0f;
      if (intersect_watertight1(tri, p.lane[i], tn[i], tf[i], to[i], uo[i], vo[i])) hit_bits |= 1u << i;
    }
    if (hit_bits == 0) return M(false);
    for (int i = 0; i < W; ++i)
      if (!((hit_bits >> i) & 1u)) to[i] = uo[i] = vo[i] = 0.0f;
    t_out = V::loadu(to);
    u_out = V::loadu(uo);
    v_out = V::loadu(vo);
    return M::from_bits(hit_bits);
  }
  const int kx = p.kx, ky = p.ky, kz = p.kz;
  // Vertices relative to the origin (only the permuted components are needed). With a
  // common origin the subtraction is one scalar per component: the same bits as every
  // lane's subtraction.
  V Akx, Aky, Akz, Bkx, Bky, Bkz, Ckx, Cky, Ckz;
  if (org_common) {
    const float* o = org_common;
    Akx = V(tri.v0[kx] - o[kx]), Aky = V(tri.v0[ky] - o[ky]), Akz = V(tri.v0[kz] - o[kz]);
    Bkx = V(tri.v1[kx] - o[kx]), Bky = V(tri.v1[ky] - o[ky]), Bkz = V(tri.v1[kz] - o[kz]);
    Ckx = V(tri.v2[kx] - o[kx]), Cky = V(tri.v2[ky] - o[ky]), Ckz = V(tri.v2[kz] - o[kz]);
  } else {
    Akx = V(tri.v0[kx]) - org[kx], Aky = V(tri.v0[ky]) - org[ky], Akz = V(tri.v0[kz]) - org[kz];
    Bkx = V(tri.v1[kx]) - org[kx], Bky = V(tri.v1[ky]) - org[ky], Bkz = V(tri.v1[kz]) - org[kz];
    Ckx = V(tri.v2[kx]) - org[kx], Cky = V(tri.v2[ky]) - org[ky], Ckz = V(tri.v2[kz]) - org[kz];
  }
  return tri_detail::watertight_core<W>(active, Akx, Aky, Akz, Bkx, Bky, Bkz, Ckx, Cky, Ckz, p.Sx, p.Sy, p.Sz, tnear,
                                        tfar, t_out, u_out, v_out);
}

CORAY_ISA_END
