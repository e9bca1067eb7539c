// Surface attributes at the hits of a packet: position (from the barycentrics of the
// world-space triangle, the accuracy math/offset_ray.h needs), unit geometric and shading
// normals, texture coordinates, material, and the triangle's texel density for ray
// cone texture filtering.
//
// Coherence: lanes that hit the same triangle of the same instance are filled in one
// masked pass, with the triangle's data (vertices, normals, uvs, transform) fetched
// once and broadcast; a packet whose lanes all hit one triangle costs one pass. The
// number of passes is the number of distinct triangles in the packet.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "accel/traverse_packet.h"
#include "math/vec3_packet.h"
#include "render/render_scene.h"

CORAY_ISA_BEGIN

template <int W>
struct SurfacePacket {
  vmask<W> valid;     // lanes with a hit
  Vec3P<W> p;         // world position
  // Bound on p's rounding along ng (world units): p is interpolated from the
  // triangle's vertices, so its error grows with their magnitudes, not p's
  // (interpolation_error). offset_surface_point moves secondary origins past it.
  vfloat<W> p_error;
  Vec3P<W> ng;        // unit geometric normal (winding order convention, not flipped)
  Vec3P<W> n;         // unit shading normal (interpolated, else ng), same side as ng
  vfloat<W> u, v;     // texture coordinates (the barycentrics when the mesh has none)
  vint<W> material;   // index into RenderScene::materials
  // sqrt(uv area / world area) of the triangle: uv units per world unit, for the
  // texture footprint (Akenine-Moeller et al. 2019, "Texture level of detail
  // strategies for real-time ray tracing", ray cones).
  vfloat<W> uv_density;
  // World dp/du (not unit): the tangent of anisotropic BRDFs. Filled only when the
  // scene has one (kFeatureAnisotropic), else zero; from the texture coordinates, or
  // the first triangle edge where the mesh has none or they are degenerate.
  Vec3P<W> dpdu;
};

namespace surface_detail {

inline void transform_point(const InstanceRecord& r, const float p[3], float out[3]) {
  if (r.identity) {
    out[0] = p[0], out[1] = p[1], out[2] = p[2];
    return;
  }
  const float* m = r.world_from_object;
  for (int i = 0; i < 3; ++i) out[i] = m[4 * i] * p[0] + m[4 * i + 1] * p[1] + m[4 * i + 2] * p[2] + m[4 * i + 3];
}

// Per axis, the largest magnitude in the computation of the world vertex v:
// |v| itself, or for an instance sum_j |m_ij v_j| + |t_i| (the transform's terms can
// be far larger than their sum).
inline void vertex_magnitude(const InstanceRecord& r, const float v[3], float out[3]) {
  if (r.identity) {
    for (int i = 0; i < 3; ++i) out[i] = std::fabs(v[i]);
    return;
  }
  const float* m = r.world_from_object;
  for (int i = 0; i < 3; ++i)
    out[i] = std::fabs(m[4 * i] * v[0]) + std::fabs(m[4 * i + 1] * v[1]) + std::fabs(m[4 * i + 2] * v[2]) +
             std::fabs(m[4 * i + 3]);
}

// A bound on the rounding, along the unit normal n, of a point a + e1 u + e2 v
// interpolated from world vertices whose computation reaches magnitudes `mag` (per
// axis): the transform (4 roundings), the edges (1 more, 2x the magnitude) and the
// interpolation (3) stay below 32 float epsilons (2^-19) of the magnitudes; the bound
// is 2^-15 = 16 times that, sum_i |n_i| mag_i (the error's reach along n), as
// Waechter and Binder take 256 ulps for theirs.
inline float interpolation_error(const float n[3], const float mag[3]) {
  constexpr float kScale = 1.0f / 32768.0f;
  return kScale * (std::fabs(n[0]) * mag[0] + std::fabs(n[1]) * mag[1] + std::fabs(n[2]) * mag[2]);
}

inline void transform_normal(const InstanceRecord& r, const float n[3], float out[3]) {
  if (r.identity) {
    out[0] = n[0], out[1] = n[1], out[2] = n[2];
    return;
  }
  const float* c = r.normal_to_world;
  for (int i = 0; i < 3; ++i) out[i] = c[3 * i] * n[0] + c[3 * i + 1] * n[1] + c[3 * i + 2] * n[2];
}

inline void normalize3(float v[3]) {
  const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  const float inv = len > 0.0f ? 1.0f / len : 0.0f;
  v[0] *= inv, v[1] *= inv, v[2] *= inv;
}

inline void cross3(const float a[3], const float b[3], float out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace surface_detail

template <int W>
inline void fetch_surfaces(const RenderScene& rs, const PacketHitState<W>& hit, const vmask<W>& hit_mask,
                           SurfacePacket<W>& s) {
  using namespace surface_detail;
  using V = vfloat<W>;
  const SceneAccel& scene = *rs.accel;
  s.valid = hit_mask;
  s.p = s.ng = s.n = Vec3P<W>::splat(0.0f);
  s.p_error = V(0.0f);
  s.ng.z = s.n.z = V(1.0f);
  s.u = s.v = V(0.0f);
  s.material = vint<W>(0);
  s.uv_density = V(0.0f);
  s.dpdu = Vec3P<W>::splat(0.0f);
  const bool tangents = (rs.features & kFeatureAnisotropic) != 0;
  for (uint32_t rest = movemask(hit_mask); rest;) {
    const int lane = __builtin_ctz(rest);
    const int32_t inst_index = hit.inst[lane];
    const int32_t prim = hit.prim[lane];
    const uint32_t group = rest & movemask((hit.inst == vint<W>(inst_index)) & (hit.prim == vint<W>(prim)));
    rest &= ~group;
    const vmask<W> m = vmask<W>::from_bits(group);

    const InstanceRecord& rec = scene.instances[uint32_t(inst_index)];
    const MeshAccel& mesh = *rec.mesh;
    const TriangleVertices& tv = mesh.vertices[uint32_t(prim)];
    float a[3], b[3], c[3];
    transform_point(rec, tv.v0, a);
    transform_point(rec, tv.v1, b);
    transform_point(rec, tv.v2, c);
    const float e1[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const float e2[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    float ng[3];
    cross3(e1, e2, ng);
    const float world_area2 = std::sqrt(ng[0] * ng[0] + ng[1] * ng[1] + ng[2] * ng[2]);
    normalize3(ng);
    float mag[3], mb[3], mc[3];
    vertex_magnitude(rec, tv.v0, mag);
    vertex_magnitude(rec, tv.v1, mb);
    vertex_magnitude(rec, tv.v2, mc);
    for (int i = 0; i < 3; ++i) mag[i] = std::max({mag[i], mb[i], mc[i]});
    s.p_error = select(m, V(interpolation_error(ng, mag)), s.p_error);

    const V bu = hit.u, bv = hit.v;
    const Vec3P<W> pa = Vec3P<W>::broadcast(a);
    const Vec3P<W> p = madd(Vec3P<W>::broadcast(e2), bv, madd(Vec3P<W>::broadcast(e1), bu, pa));
    s.p = select(m, p, s.p);
    const Vec3P<W> ngv = Vec3P<W>::broadcast(ng);
    s.ng = select(m, ngv, s.ng);

    Vec3P<W> n = ngv;
    V u = bu, v = bv;
    float density = 0.0f;
    float dpdu[3] = {e1[0], e1[1], e1[2]};
    const MeshShading& sh = mesh.shading;
    if (!sh.indices.empty()) {
      const uint32_t caller = mesh.caller_index(uint32_t(prim));
      const uint32_t* idx = sh.indices.data() + 3 * std::size_t(caller);
      if (!sh.normals.empty()) {
        float n0[3], n1[3], n2[3];
        transform_normal(rec, sh.normals.data() + 3 * std::size_t(idx[0]), n0);
        transform_normal(rec, sh.normals.data() + 3 * std::size_t(idx[1]), n1);
        transform_normal(rec, sh.normals.data() + 3 * std::size_t(idx[2]), n2);
        normalize3(n0), normalize3(n1), normalize3(n2);
        const Vec3P<W> c0 = Vec3P<W>::broadcast(n0);
        const Vec3P<W> d1 = Vec3P<W>::broadcast(n1) - c0, d2 = Vec3P<W>::broadcast(n2) - c0;
        Vec3P<W> ni = madd(d2, bv, madd(d1, bu, c0));
        const V len2 = dot(ni, ni);
        ni = ni * (V(1.0f) / sqrt(len2));
        // Interpolated normals of opposite vertex normals can vanish; keep Ng there.
        // The shading normal is put on the geometric normal's side.
        const vmask<W> usable = len2 > V(1e-12f);
        ni = select(dot(ni, ngv) < V(0.0f), -ni, ni);
        n = select(usable, ni, ngv);
      }
      if (!sh.texcoords.empty()) {
        const float* t0 = sh.texcoords.data() + 2 * std::size_t(idx[0]);
        const float* t1 = sh.texcoords.data() + 2 * std::size_t(idx[1]);
        const float* t2 = sh.texcoords.data() + 2 * std::size_t(idx[2]);
        u = madd(V(t2[0] - t0[0]), bv, madd(V(t1[0] - t0[0]), bu, V(t0[0])));
        v = madd(V(t2[1] - t0[1]), bv, madd(V(t1[1] - t0[1]), bu, V(t0[1])));
        const float uv_area2 =
            std::fabs((t1[0] - t0[0]) * (t2[1] - t0[1]) - (t2[0] - t0[0]) * (t1[1] - t0[1]));
        density = world_area2 > 0.0f ? std::sqrt(uv_area2 / world_area2) : 0.0f;
        // dp/du from p - p0 = e1 (u - u0 along edge 1) ... solved for the u direction:
        // dp/du = (dv2 e1 - dv1 e2) / (du1 dv2 - du2 dv1).
        const float du1 = t1[0] - t0[0], dv1 = t1[1] - t0[1], du2 = t2[0] - t0[0], dv2 = t2[1] - t0[1];
        const float det = du1 * dv2 - du2 * dv1;
        if (tangents && det != 0.0f && std::isfinite(1.0f / det))
          for (int a = 0; a < 3; ++a) dpdu[a] = (dv2 * e1[a] - dv1 * e2[a]) / det;
      }
    }
    if (density == 0.0f && world_area2 > 0.0f) density = std::sqrt(1.0f / world_area2);  // barycentric uv: area 1/2
    s.n = select(m, n, s.n);
    s.u = select(m, u, s.u);
    s.v = select(m, v, s.v);
    s.uv_density = select(m, V(density), s.uv_density);
    if (tangents) s.dpdu = select(m, Vec3P<W>::broadcast(dpdu), s.dpdu);
    s.material = select(m, vint<W>(int32_t(rs.instance_material[uint32_t(inst_index)])), s.material);
  }
}

CORAY_ISA_END
