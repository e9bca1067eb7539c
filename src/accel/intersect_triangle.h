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
// Note on the single-ray watertight test's precision (intersect_watertight1; the
// W-wide test below follows the paper's float path, see its comment). The paper computes the edge functions
// U = Cx*By - Cy*Bx, ... in float and recomputes them in double when one is exactly
// 0. Its watertightness rests on the two triangles sharing an edge computing exactly
// negated values. GCC contracts a*b - c*d into fma(a, b, -(c*d)) by default (also for
// intrinsics, with -mfma), which breaks that antisymmetry. We therefore evaluate the
// edge functions in double from the float sheared coordinates *always*: a product of
// two floats is exact in double, so U, V, W have their exact signs whether or not the
// compiler fuses, and the paper's "exactly 0 -> redo in double" fallback is subsumed
// (the double result is what that fallback computes). The shear itself,
// A[kx] - Sx*A[kz], is evaluated the same way (exact double product, then rounded to
// float), so a shared vertex gets bit-identical sheared coordinates in every triangle.
#pragma once
#include <cmath>
#include <cstdint>
#include <limits>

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
// a - s*b with an exact product (float*float fits a double) and one rounding to double,
// then to float: immune to FMA contraction, so bit-identical wherever it is evaluated.
CORAY_SIMD_INLINE float shear(float a, float s, float b) {
  return static_cast<float>(static_cast<double>(a) - static_cast<double>(s) * static_cast<double>(b));
}
}  // namespace tri_detail

// Watertight test, one ray. Returns true and writes t, u, v when tnear <= t <= tfar.
CORAY_SIMD_INLINE bool intersect_watertight1(const TriangleVertices& tri, const WatertightRay1& r,
                                             float tnear, float tfar, float& t_out, float& u_out,
                                             float& v_out) {
  using tri_detail::shear;
  // Vertices relative to the ray origin.
  const float A[3] = {tri.v0[0] - r.org[0], tri.v0[1] - r.org[1], tri.v0[2] - r.org[2]};
  const float B[3] = {tri.v1[0] - r.org[0], tri.v1[1] - r.org[1], tri.v1[2] - r.org[2]};
  const float C[3] = {tri.v2[0] - r.org[0], tri.v2[1] - r.org[1], tri.v2[2] - r.org[2]};
  // Shear and scale of the vertices.
  const float Ax = shear(A[r.kx], r.Sx, A[r.kz]);
  const float Ay = shear(A[r.ky], r.Sy, A[r.kz]);
  const float Bx = shear(B[r.kx], r.Sx, B[r.kz]);
  const float By = shear(B[r.ky], r.Sy, B[r.kz]);
  const float Cx = shear(C[r.kx], r.Sx, C[r.kz]);
  const float Cy = shear(C[r.ky], r.Sy, C[r.kz]);
  // Scaled barycentric coordinates (exact signs, see the header comment).
  const double U = static_cast<double>(Cx) * By - static_cast<double>(Cy) * Bx;
  const double V = static_cast<double>(Ax) * Cy - static_cast<double>(Ay) * Cx;
  const double Wb = static_cast<double>(Bx) * Ay - static_cast<double>(By) * Ax;
  if ((U < 0.0 || V < 0.0 || Wb < 0.0) && (U > 0.0 || V > 0.0 || Wb > 0.0)) return false;
  const double det = U + V + Wb;
  if (det == 0.0) return false;
  const double Az = static_cast<double>(r.Sz) * A[r.kz];
  const double Bz = static_cast<double>(r.Sz) * B[r.kz];
  const double Cz = static_cast<double>(r.Sz) * C[r.kz];
  const double T = U * Az + V * Bz + Wb * Cz;
  const double inv_det = 1.0 / det;
  const float t = static_cast<float>(T * inv_det);
  if (!(t >= tnear && t <= tfar && t < tri_detail::kInf)) return false;
  t_out = t;
  u_out = static_cast<float>(V * inv_det);
  v_out = static_cast<float>(Wb * inv_det);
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
}  // namespace tri_detail

template <int W>
inline void make_watertight_packet(WatertightPacket<W>& p, const vmask<W>& active,
                                              const vfloat<W> org[3], const vfloat<W> dir[3]) {
  alignas(64) float o[3][W], d[3][W], sx[W], sy[W], sz[W];
  for (int a = 0; a < 3; ++a) {
    storeu(o[a], org[a]);
    storeu(d[a], dir[a]);
  }
  p.uniform = true;
  int first = -1;
  for (int i = 0; i < W; ++i) sx[i] = sy[i] = sz[i] = 0.0f;
  for (uint32_t bits = movemask(active); bits; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    const float oi[3] = {o[0][i], o[1][i], o[2][i]};
    const float di[3] = {d[0][i], d[1][i], d[2][i]};
    const WatertightRay1 r = make_watertight_ray1(oi, di);
    p.lane[i] = r;
    sx[i] = r.Sx;
    sy[i] = r.Sy;
    sz[i] = r.Sz;
    if (first < 0) {
      first = i;
      p.kx = r.kx;
      p.ky = r.ky;
      p.kz = r.kz;
    } else if (r.kx != p.kx || r.ky != p.ky || r.kz != p.kz) {
      p.uniform = false;
    }
  }
  p.Sx = vfloat<W>::loadu(sx);
  p.Sy = vfloat<W>::loadu(sy);
  p.Sz = vfloat<W>::loadu(sz);
}

template <int W>
inline vmask<W> intersect_watertight(const TriangleVertices& tri, const WatertightPacket<W>& p,
                                                const vmask<W>& active, const vfloat<W> org[3],
                                                const vfloat<W>& tnear, const vfloat<W>& tfar,
                                                vfloat<W>& t_out, vfloat<W>& u_out, vfloat<W>& v_out) {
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
  // Vertices relative to the origin (only the permuted components are needed).
  const V Akx = V(tri.v0[kx]) - org[kx], Aky = V(tri.v0[ky]) - org[ky], Akz = V(tri.v0[kz]) - org[kz];
  const V Bkx = V(tri.v1[kx]) - org[kx], Bky = V(tri.v1[ky]) - org[ky], Bkz = V(tri.v1[kz]) - org[kz];
  const V Ckx = V(tri.v2[kx]) - org[kx], Cky = V(tri.v2[ky]) - org[ky], Ckz = V(tri.v2[kz]) - org[kz];
  // Shear and scale (one nmadd each: Ax = A[kx] - Sx * A[kz]).
  const V Ax = nmadd(p.Sx, Akz, Akx), Ay = nmadd(p.Sy, Akz, Aky);
  const V Bx = nmadd(p.Sx, Bkz, Bkx), By = nmadd(p.Sy, Bkz, Bky);
  const V Cx = nmadd(p.Sx, Ckz, Ckx), Cy = nmadd(p.Sy, Ckz, Cky);
  // Edge functions: two separately rounded products, one subtraction.
  V u0 = Cx * By, u1 = Cy * Bx, v0 = Ax * Cy, v1 = Ay * Cx, w0 = Bx * Ay, w1 = By * Ax;
  tri_detail::no_contract(u0);
  tri_detail::no_contract(u1);
  tri_detail::no_contract(v0);
  tri_detail::no_contract(v1);
  tri_detail::no_contract(w0);
  tri_detail::no_contract(w1);
  V U = u0 - u1, Vb = v0 - v1, Wb = w0 - w1;
  const V zero(0.0f);
  const M exact_zero = active & ((U == zero) | (Vb == zero) | (Wb == zero));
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
  }
  M m = andnot(((U < zero) | (Vb < zero) | (Wb < zero)) & ((U > zero) | (Vb > zero) | (Wb > zero)), active);
  if (none(m)) return m;
  const V det = U + Vb + Wb;
  m &= det != zero;
  if (none(m)) return m;
  const V Az = p.Sz * Akz, Bz = p.Sz * Bkz, Cz = p.Sz * Ckz;
  const V T = madd(U, Az, madd(Vb, Bz, Wb * Cz));
  const V inv_det = V(1.0f) / det;
  const V t = T * inv_det;
  m &= (t >= tnear) & (t <= tfar) & (t < V(tri_detail::kInf));
  t_out = t;
  u_out = Vb * inv_det;
  v_out = Wb * inv_det;
  return m;
}

CORAY_ISA_END
