// Test support for the traversal suites: random scenes built with the real builders,
// random rays, and a scalar brute-force reference intersector in double precision
// (Moller-Trumbore over the world-space transformed triangles of the caller's data).
//
// Comparison rules (check_closest / check_occluded):
//   * tolerance kTolT = 1e-4 relative (times max(1, t));
//   * a reference hit is "strict" when its smallest barycentric is >= kEdgeMargin
//     (1e-4) and t lies inside [tnear, tfar] by more than the tolerance, "loose" when it
//     is within kEdgeMargin of the triangle or the tolerance of the segment;
//   * a kernel hit is right when it matches a loose reference hit of the same
//     instance and primitive in t, and no strict hit lies closer by more than the
//     tolerance. It is exact when it is the closest strict hit too, else a near-tie;
//   * a kernel miss is right when there is no strict hit (a near-tie if loose hits exist).
// Near-ties are counted; the suites require them to be rare.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "accel/mesh_build.h"
#include "accel/query_kernels.h"
#include "accel/scene_build.h"
#include "coray/coray.h"

namespace coray_test {

inline constexpr double kTolT = 1e-4;
inline constexpr double kEdgeMargin = 1e-4;

struct TestMesh {
  std::vector<float> vertices;  // xyz
  std::vector<uint32_t> indices;
  std::shared_ptr<coray::MeshAccel> accel;
  void build() {
    coray::MeshInput in{vertices.data(), vertices.size() / 3, 12, indices.data(), indices.size() / 3, 12};
    accel = coray::build_mesh_accel(in);
  }
};

struct TestInstance {
  float m[12];
  int mesh;
  uint32_t instance_id, geometry_id;
  bool transparent;
};

struct WorldTri {
  double p[3][3];
  uint32_t instance_id, geometry_id, primitive_id;
  bool transparent;
};

struct TestScene {
  std::vector<TestMesh> meshes;
  std::vector<TestInstance> instances;
  std::unique_ptr<coray::SceneAccel> accel;
  std::vector<WorldTri> tris;
  void build(bool robust) {
    for (auto& m : meshes)
      if (!m.accel) m.build();
    std::vector<coray::InstanceInput> in;
    for (const auto& i : instances) {
      coray::InstanceInput x;
      std::copy(i.m, i.m + 12, x.world_from_object);
      x.mesh = meshes[i.mesh].accel;
      x.instance_id = i.instance_id;
      x.geometry_id = i.geometry_id;
      x.transparent = i.transparent;
      in.push_back(x);
    }
    accel = coray::build_scene_accel(in.data(), in.size(), robust);
    tris.clear();
    for (const auto& i : instances) {
      const TestMesh& mesh = meshes[i.mesh];
      for (size_t t = 0; t < mesh.indices.size() / 3; ++t) {
        WorldTri w;
        for (int k = 0; k < 3; ++k) {
          const float* v = &mesh.vertices[3 * mesh.indices[3 * t + k]];
          for (int r = 0; r < 3; ++r)
            w.p[k][r] = double(i.m[4 * r]) * v[0] + double(i.m[4 * r + 1]) * v[1] + double(i.m[4 * r + 2]) * v[2] +
                        double(i.m[4 * r + 3]);
        }
        w.instance_id = i.instance_id;
        w.geometry_id = i.geometry_id;
        w.primitive_id = uint32_t(t);
        w.transparent = i.transparent;
        tris.push_back(w);
      }
    }
  }
};

inline void identity(float m[12]) {
  const float id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  std::copy(id, id + 12, m);
}

// rotation (axis, angle) * diag(scale) + translation
inline void make_transform(float m[12], const double axis_in[3], double angle, const double scale[3],
                           const double tr[3]) {
  double l = std::sqrt(axis_in[0] * axis_in[0] + axis_in[1] * axis_in[1] + axis_in[2] * axis_in[2]);
  const double x = axis_in[0] / l, y = axis_in[1] / l, z = axis_in[2] / l;
  const double c = std::cos(angle), s = std::sin(angle), C = 1 - c;
  const double R[3][3] = {{c + x * x * C, x * y * C - z * s, x * z * C + y * s},
                          {y * x * C + z * s, c + y * y * C, y * z * C - x * s},
                          {z * x * C - y * s, z * y * C + x * s, c + z * z * C}};
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) m[4 * r + k] = float(R[r][k] * scale[k]);
    m[4 * r + 3] = float(tr[r]);
  }
}

inline TestMesh make_soup(std::mt19937& rng, int count, float extent, float size) {
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  TestMesh m;
  for (int i = 0; i < count; ++i) {
    const float c[3] = {U(rng) * extent, U(rng) * extent, U(rng) * extent};
    for (int k = 0; k < 3; ++k) {
      for (int a = 0; a < 3; ++a) m.vertices.push_back(c[a] + U(rng) * size);
      m.indices.push_back(uint32_t(3 * i + k));
    }
  }
  return m;
}

// Subdivided icosahedron with shared vertices (closed, consistently wound).
inline TestMesh make_icosphere(int subdivisions, float radius, const float center[3]) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<double> v = {-1, t, 0, 1, t, 0, -1, -t, 0, 1, -t, 0, 0, -1, t, 0, 1, t,
                           0, -1, -t, 0, 1, -t, t, 0, -1, t, 0, 1, -t, 0, -1, -t, 0, 1};
  std::vector<uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,
                             11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8,
                             3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  for (size_t i = 0; i < v.size(); i += 3) {
    const double l = std::sqrt(v[i] * v[i] + v[i + 1] * v[i + 1] + v[i + 2] * v[i + 2]);
    for (int a = 0; a < 3; ++a) v[i + a] /= l;
  }
  for (int s = 0; s < subdivisions; ++s) {
    std::vector<uint32_t> nf;
    std::vector<std::pair<uint64_t, uint32_t>> cache;
    auto mid = [&](uint32_t a, uint32_t b) {
      const uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      for (auto& e : cache)
        if (e.first == key) return e.second;
      double p[3], l = 0;
      for (int k = 0; k < 3; ++k) {
        p[k] = (v[3 * a + k] + v[3 * b + k]) * 0.5;
        l += p[k] * p[k];
      }
      l = std::sqrt(l);
      const uint32_t id = uint32_t(v.size() / 3);
      for (int k = 0; k < 3; ++k) v.push_back(p[k] / l);
      cache.push_back({key, id});
      return id;
    };
    for (size_t i = 0; i < f.size(); i += 3) {
      const uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
      const uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      const uint32_t tri[12] = {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca};
      nf.insert(nf.end(), tri, tri + 12);
    }
    f.swap(nf);
  }
  TestMesh m;
  for (size_t i = 0; i < v.size(); i += 3)
    for (int a = 0; a < 3; ++a) m.vertices.push_back(float(center[a] + radius * v[i + a]));
  m.indices = f;
  return m;
}

// ---------------------------------------------------------------------------
// Reference intersector

struct RefHit {
  double t, u, v, min_bary;
  uint32_t instance_id, geometry_id, primitive_id;
  bool transparent;
};

// Every triangle hit within kEdgeMargin of the triangle and the tolerance of the segment.
inline void reference_hits(const TestScene& s, const CorayRay& r, std::vector<RefHit>& out) {
  out.clear();
  const double o[3] = {r.org_x, r.org_y, r.org_z}, d[3] = {r.dir_x, r.dir_y, r.dir_z};
  const double tn = r.tnear, tf = r.tfar;
  for (const WorldTri& w : s.tris) {
    double e1[3], e2[3], pv[3], tv[3], qv[3];
    for (int a = 0; a < 3; ++a) {
      e1[a] = w.p[1][a] - w.p[0][a];
      e2[a] = w.p[2][a] - w.p[0][a];
      tv[a] = o[a] - w.p[0][a];
    }
    pv[0] = d[1] * e2[2] - d[2] * e2[1];
    pv[1] = d[2] * e2[0] - d[0] * e2[2];
    pv[2] = d[0] * e2[1] - d[1] * e2[0];
    const double det = e1[0] * pv[0] + e1[1] * pv[1] + e1[2] * pv[2];
    if (det == 0.0 || !std::isfinite(det)) continue;
    const double inv = 1.0 / det;
    const double u = (tv[0] * pv[0] + tv[1] * pv[1] + tv[2] * pv[2]) * inv;
    qv[0] = tv[1] * e1[2] - tv[2] * e1[1];
    qv[1] = tv[2] * e1[0] - tv[0] * e1[2];
    qv[2] = tv[0] * e1[1] - tv[1] * e1[0];
    const double v = (d[0] * qv[0] + d[1] * qv[1] + d[2] * qv[2]) * inv;
    const double t = (e2[0] * qv[0] + e2[1] * qv[1] + e2[2] * qv[2]) * inv;
    const double mb = std::min(u, std::min(v, 1.0 - u - v));
    if (mb < -kEdgeMargin) continue;
    const double tol = kTolT * std::max(1.0, std::fabs(t));
    if (t < tn - tol || t > tf + tol) continue;
    // Edge distance also accounts for the segment ends: a hit at the ends is loose.
    double margin = mb;
    if (t < tn + tol || t > tf - tol) margin = std::min(margin, 0.0);
    out.push_back({t, u, v, margin, w.instance_id, w.geometry_id, w.primitive_id, w.transparent});
  }
  std::sort(out.begin(), out.end(), [](const RefHit& a, const RefHit& b) { return a.t < b.t; });
}

struct CompareStats {
  uint64_t rays = 0, hits = 0, exact = 0, near_ties = 0, failures = 0;
  double max_rel_t = 0;
  void print(const char* what) const {
    std::printf("  %-34s rays %8llu hits %8llu near-ties %5llu failures %llu max rel dt %.2e\n", what,
                (unsigned long long)rays, (unsigned long long)hits, (unsigned long long)near_ties,
                (unsigned long long)failures, max_rel_t);
  }
};

inline bool is_valid_ray(const CorayRay& r) {
  const float f[8] = {r.org_x, r.org_y, r.org_z, r.tnear, r.dir_x, r.dir_y, r.dir_z, r.tfar};
  for (int i = 0; i < 7; ++i)
    if (i != 3 && !std::isfinite(f[i])) return false;
  if (std::isnan(r.tnear) || std::isnan(r.tfar)) return false;
  if (r.dir_x == 0 && r.dir_y == 0 && r.dir_z == 0) return false;
  return r.tnear >= 0 && r.tnear <= r.tfar;
}

inline bool is_miss(const CorayHit& h) {
  return std::isinf(h.t) && h.t > 0 && h.u == 0 && h.v == 0 && h.Ng_x == 0 && h.Ng_y == 0 && h.Ng_z == 0 &&
         h.geometry_id == CORAY_INVALID_ID && h.primitive_id == CORAY_INVALID_ID && h.instance_id == CORAY_INVALID_ID;
}

// Checks one kernel closest hit against the reference. Returns false on a failure
// (and prints it when verbose).
inline bool check_closest(const TestScene& s, const CorayRay& r, const CorayHit& h, const std::vector<RefHit>& ref,
                          CompareStats& st, bool verbose = true) {
  ++st.rays;
  double strict_t = INFINITY;
  for (const RefHit& x : ref)
    if (x.min_bary >= kEdgeMargin) {
      strict_t = x.t;
      break;
    }
  if (!is_valid_ray(r)) {
    if (is_miss(h)) return true;
    ++st.failures;
    if (verbose) std::printf("    invalid ray did not miss\n");
    return false;
  }
  if (h.primitive_id == CORAY_INVALID_ID) {
    if (!is_miss(h)) {
      ++st.failures;
      if (verbose) std::printf("    miss record not canonical\n");
      return false;
    }
    if (std::isinf(strict_t)) {
      if (!ref.empty()) ++st.near_ties;
      return true;
    }
    ++st.failures;
    if (verbose && st.failures < 10)
      std::printf("    MISS but reference hits t=%.9g (org %g %g %g dir %g %g %g tn %g tf %g)\n", strict_t, r.org_x,
                  r.org_y, r.org_z, r.dir_x, r.dir_y, r.dir_z, r.tnear, r.tfar);
    return false;
  }
  ++st.hits;
  for (const RefHit& x : ref) {
    if (x.instance_id != h.instance_id || x.primitive_id != h.primitive_id) continue;
    const double tol = kTolT * std::max(1.0, std::fabs(x.t));
    const double dt = std::fabs(x.t - h.t);
    if (dt > tol) continue;
    if (x.t > strict_t + kTolT * std::max(1.0, strict_t)) break;
    st.max_rel_t = std::max(st.max_rel_t, dt / std::max(1.0, std::fabs(x.t)));
    // Barycentrics and Ng of the reported primitive.
    const double du = std::fabs(x.u - h.u), dv = std::fabs(x.v - h.v);
    if (du > 1e-3 || dv > 1e-3 || x.geometry_id != h.geometry_id) {
      ++st.failures;
      if (verbose && st.failures < 10) std::printf("    u/v/geometry mismatch: u %g vs %g, v %g vs %g\n", h.u, x.u, h.v, x.v);
      return false;
    }
    if (x.min_bary >= kEdgeMargin && std::fabs(x.t - strict_t) <= kTolT * std::max(1.0, strict_t))
      ++st.exact;
    else
      ++st.near_ties;
    return true;
  }
  ++st.failures;
  if (verbose && st.failures < 10)
    std::printf("    hit inst %u prim %u t=%.9g not confirmed (reference closest strict t=%.9g, %zu ref hits)\n",
                h.instance_id, h.primitive_id, h.t, strict_t, ref.size());
  return false;
}

inline bool check_occluded(const CorayRay& r, bool occ, const std::vector<RefHit>& ref, CompareStats& st) {
  ++st.rays;
  bool strict = false;
  for (const RefHit& x : ref) strict |= x.min_bary >= kEdgeMargin;
  if (!is_valid_ray(r)) {
    if (!occ) return true;
    ++st.failures;
    return false;
  }
  if (occ) ++st.hits;
  if (strict == occ) {
    if (!strict && !ref.empty()) ++st.near_ties;
    return true;
  }
  if (!strict && !ref.empty()) {
    ++st.near_ties;
    return true;
  }
  ++st.failures;
  return false;
}

// Checks the all-hits list: sorted, deduplicated, each hit confirmed by the reference,
// and every strict transparent hit in front of the first strict opaque one present.
inline bool check_all_hits(const CorayRay& r, const CorayHit* hits, uint32_t total, uint32_t capacity,
                           const std::vector<RefHit>& ref, CompareStats& st) {
  ++st.rays;
  if (!is_valid_ray(r)) {
    if (total == 0) return true;
    ++st.failures;
    return false;
  }
  const uint32_t n = std::min(total, capacity);
  for (uint32_t i = 0; i + 1 < n; ++i)
    if (!(hits[i].t <= hits[i + 1].t)) {
      ++st.failures;
      return false;
    }
  for (uint32_t i = 0; i < n; ++i) {
    bool found = false;
    for (const RefHit& x : ref)
      if (x.instance_id == hits[i].instance_id && x.primitive_id == hits[i].primitive_id &&
          std::fabs(x.t - hits[i].t) <= kTolT * std::max(1.0, std::fabs(x.t)))
        found = true;
    if (!found) {
      ++st.failures;
      return false;
    }
    for (uint32_t j = 0; j < i; ++j)
      if (hits[j].instance_id == hits[i].instance_id &&
          std::fabs(hits[j].t - hits[i].t) <= 1e-6 * std::max(1.0f, std::fabs(hits[i].t))) {
        ++st.failures;  // duplicate surface
        return false;
      }
  }
  // Strict hits in front of the first strict opaque hit must all be present (one per
  // surface), unless they are near in t to another hit (ambiguous order).
  double opaque_t = INFINITY;
  for (const RefHit& x : ref)
    if (x.min_bary >= kEdgeMargin && !x.transparent) {
      opaque_t = x.t;
      break;
    }
  uint32_t expected = 0;
  bool ambiguous = false;
  for (size_t i = 0; i < ref.size(); ++i) {
    const RefHit& x = ref[i];
    if (x.min_bary < kEdgeMargin) {
      if (x.t <= opaque_t + 1e-3) ambiguous = true;
      continue;
    }
    if (x.t > opaque_t) break;
    ++expected;
  }
  st.hits += n;
  if (total == expected) return true;
  if (ambiguous) {
    ++st.near_ties;
    return true;
  }
  ++st.failures;
  if (st.failures < 5) std::printf("    all-hits: total %u expected %u\n", total, expected);
  return false;
}


// ---------------------------------------------------------------------------
// Rays

inline void random_unit(std::mt19937& rng, float d[3]) {
  std::normal_distribution<float> N(0.0f, 1.0f);
  float l;
  do {
    d[0] = N(rng);
    d[1] = N(rng);
    d[2] = N(rng);
    l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  } while (l < 1e-3f);
  d[0] /= l, d[1] /= l, d[2] /= l;
}

inline CorayRay make_ray(const float o[3], const float d[3], float tnear, float tfar) {
  return CorayRay{o[0], o[1], o[2], tnear, d[0], d[1], d[2], tfar};
}

// Pinhole camera at eye looking at the origin, n x n rays.
inline void camera_rays(std::vector<CorayRay>& rays, const float eye[3], int n, float fov_scale) {
  float f[3] = {-eye[0], -eye[1], -eye[2]};
  const float l = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (float& x : f) x /= l;
  float up[3] = {0, 1, 0};
  float r[3] = {f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]};
  const float rl = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  for (float& x : r) x /= rl;
  const float u[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float sx = ((x + 0.5f) / n * 2 - 1) * fov_scale, sy = ((y + 0.5f) / n * 2 - 1) * fov_scale;
      const float d[3] = {f[0] + sx * r[0] + sy * u[0], f[1] + sx * r[1] + sy * u[1], f[2] + sx * r[2] + sy * u[2]};
      rays.push_back(make_ray(eye, d, 0.0f, INFINITY));
    }
}

// ---------------------------------------------------------------------------
// The traversal suite for one kernel table: every query and width against the
// reference, over the given scene (built robust and fast) and rays.

struct SuiteResult {
  uint64_t failures = 0, near_ties = 0, checks = 0;
  uint64_t fast_unasserted_failures = 0;  // with assert_fast = false
};

template <int N, class RayN, class HitN>
inline void run_packets(const coray::QueryKernels& k, const coray::SceneAccel& scene, const std::vector<CorayRay>& rays,
                        std::vector<CorayHit>& out, std::vector<int32_t>& occ, std::mt19937& rng,
                        void (*isect)(const coray::SceneAccel&, const int32_t*, const RayN&, HitN&),
                        void (*occl)(const coray::SceneAccel&, const int32_t*, const RayN&, int32_t*), bool& untouched_ok) {
  out.assign(rays.size(), CorayHit{});
  occ.assign(rays.size(), -7);
  std::uniform_int_distribution<int> coin(0, 9);
  for (size_t base = 0; base < rays.size(); base += N) {
    alignas(64) RayN r;
    alignas(64) HitN h;
    alignas(64) int32_t valid[N];
    alignas(64) int32_t o[N];
    for (int i = 0; i < N; ++i) {
      const size_t j = base + i;
      const CorayRay x = j < rays.size() ? rays[j] : CorayRay{0, 0, 0, 0, 1, 0, 0, 1};
      valid[i] = (j < rays.size() && coin(rng) != 0) ? -1 : 0;
      r.org_x[i] = x.org_x, r.org_y[i] = x.org_y, r.org_z[i] = x.org_z, r.tnear[i] = x.tnear;
      r.dir_x[i] = x.dir_x, r.dir_y[i] = x.dir_y, r.dir_z[i] = x.dir_z, r.tfar[i] = x.tfar;
      h.t[i] = -42.0f;
      h.primitive_id[i] = 4242;
      o[i] = -7;
    }
    isect(scene, valid, r, h);
    occl(scene, valid, r, o);
    for (int i = 0; i < N; ++i) {
      const size_t j = base + i;
      if (!valid[i]) {
        if (h.t[i] != -42.0f || h.primitive_id[i] != 4242 || o[i] != -7) untouched_ok = false;
        if (j < rays.size()) {
          // Fill from the single-ray kernel so that the caller can check every ray.
          k.intersect1(scene, rays[j], out[j]);
          occ[j] = k.occluded1(scene, rays[j]) ? 1 : 0;
        }
        continue;
      }
      out[j] = CorayHit{h.t[i], h.u[i], h.v[i], h.Ng_x[i], h.Ng_y[i], h.Ng_z[i],
                        h.geometry_id[i], h.primitive_id[i], h.instance_id[i]};
      occ[j] = o[i];
    }
  }
}

inline SuiteResult run_suite(const coray::QueryKernels& k, TestScene& scene_fast, const coray::SceneAccel& robust_accel,
                             const std::vector<CorayRay>& rays, const std::vector<std::vector<RefHit>>& refs,
                             bool check_all, const char* label, bool assert_fast = true) {
  SuiteResult res;
  std::mt19937 rng(1234);
  std::printf(" [%s] %s: %zu rays, %zu triangles\n", k.isa_name, label, rays.size(), scene_fast.tris.size());
  for (int robust = 0; robust < 2; ++robust) {
    const coray::SceneAccel& scene = robust ? robust_accel : *scene_fast.accel;
    const char* mode = robust ? "robust" : "fast";
    auto account = [&](const CompareStats& st, const char* what) {
      char name[64];
      std::snprintf(name, sizeof name, "%s %s", mode, what);
      st.print(name);
      if (!robust && !assert_fast) {
        res.fast_unasserted_failures += st.failures;
        return;
      }
      res.failures += st.failures;
      res.near_ties += st.near_ties;
      res.checks += st.rays;
    };
    std::vector<CorayHit> out(rays.size());
    std::vector<int32_t> occ(rays.size());
    // width 1
    {
      CompareStats st, so;
      for (size_t i = 0; i < rays.size(); ++i) {
        k.intersect1(scene, rays[i], out[i]);
        check_closest(scene_fast, rays[i], out[i], refs[i], st);
        check_occluded(rays[i], k.occluded1(scene, rays[i]), refs[i], so);
      }
      account(st, "intersect1");
      account(so, "occluded1");
    }
    auto check_width = [&](const char* what) {
      CompareStats st, so;
      for (size_t i = 0; i < rays.size(); ++i) {
        check_closest(scene_fast, rays[i], out[i], refs[i], st);
        if (occ[i] != 0 && occ[i] != 1) ++so.failures;
        check_occluded(rays[i], occ[i] == 1, refs[i], so);
      }
      char a[48], b[48];
      std::snprintf(a, sizeof a, "intersect%s", what);
      std::snprintf(b, sizeof b, "occluded%s", what);
      account(st, a);
      account(so, b);
    };
    bool untouched = true;
    run_packets<4, CorayRay4, CorayHit4>(k, scene, rays, out, occ, rng, k.intersect4, k.occluded4, untouched);
    check_width("4");
    run_packets<8, CorayRay8, CorayHit8>(k, scene, rays, out, occ, rng, k.intersect8, k.occluded8, untouched);
    check_width("8");
    run_packets<16, CorayRay16, CorayHit16>(k, scene, rays, out, occ, rng, k.intersect16, k.occluded16, untouched);
    check_width("16");
    if (!untouched) {
      std::printf("  FAIL: a packet query wrote an inactive lane\n");
      ++res.failures;
    }
    {
      std::vector<uint8_t> o8(rays.size(), 7);
      k.intersect_stream(scene, rays.data(), out.data(), rays.size());
      k.occluded_stream(scene, rays.data(), o8.data(), rays.size());
      for (size_t i = 0; i < rays.size(); ++i) occ[i] = o8[i];
      check_width("_stream");
    }
    if (check_all) {
      CompareStats st;
      std::vector<CorayHit> hits(64);
      for (size_t i = 0; i < rays.size(); ++i) {
        const uint32_t cap = uint32_t(i % 5 == 0 ? 1 : 64);
        const uint32_t total = k.intersect_all1(scene, rays[i], hits.data(), cap);
        check_all_hits(rays[i], hits.data(), total, cap, refs[i], st);
        // The last hit (when all fit) is the closest opaque hit when it exists.
      }
      account(st, "intersect_all1");
    }
  }
  return res;
}


// A random world: a soup and an icosphere, instanced with rotation, non-uniform
// scale, mirroring and translation (one transparent), plus its rays and references.
// The scene's instances built again with the watertight (robust) triangle test.
inline std::unique_ptr<coray::SceneAccel> build_robust_accel(const TestScene& scene) {
  std::vector<coray::InstanceInput> in;
  for (const auto& i : scene.instances) {
    coray::InstanceInput x;
    std::copy(i.m, i.m + 12, x.world_from_object);
    x.mesh = scene.meshes[i.mesh].accel;
    x.instance_id = i.instance_id, x.geometry_id = i.geometry_id, x.transparent = i.transparent;
    in.push_back(x);
  }
  return coray::build_scene_accel(in.data(), in.size(), true);
}

struct World {
  TestScene scene;
  std::unique_ptr<coray::SceneAccel> robust;
  std::vector<CorayRay> rays;
  std::vector<std::vector<RefHit>> refs;
};

inline void build_world(World& w, uint32_t seed, int rays_per_kind) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  w.scene.meshes.push_back(make_soup(rng, 1500, 1.0f, 0.15f));
  const float c0[3] = {0, 0, 0};
  w.scene.meshes.push_back(make_icosphere(3, 0.8f, c0));
  uint32_t id = 0;
  auto add = [&](int mesh, const double axis[3], double angle, const double sc[3], const double tr[3], bool transp) {
    TestInstance in;
    make_transform(in.m, axis, angle, sc, tr);
    in.mesh = mesh;
    in.instance_id = id++;
    in.geometry_id = uint32_t(mesh) + 10;
    in.transparent = transp;
    w.scene.instances.push_back(in);
  };
  {
    TestInstance in;
    identity(in.m);
    in.mesh = 0;
    in.instance_id = id++;
    in.geometry_id = 10;
    in.transparent = false;
    w.scene.instances.push_back(in);
  }
  const double ax1[3] = {1, 2, 3}, ax2[3] = {-1, 0.5, 0.2}, ax3[3] = {0, 0, 1};
  const double s1[3] = {1, 1, 1}, s2[3] = {0.5, 1.7, 1.1}, s3[3] = {-1.2, 0.8, 1.0};
  const double t1[3] = {2.5, 0, 0}, t2[3] = {-2.2, 0.7, 0.4}, t3[3] = {0, -2.4, 0.5}, t4[3] = {0.3, 2.3, -0.6};
  add(1, ax1, 0.7, s1, t1, false);
  add(1, ax2, 2.1, s2, t2, true);
  add(0, ax3, 1.3, s3, t3, false);  // negative determinant
  add(0, ax2, -0.4, s2, t4, false);
  w.scene.build(false);
  w.robust = build_robust_accel(w.scene);
  // Coherent camera rays.
  const int n = int(std::sqrt(double(rays_per_kind)));
  const float eye[3] = {0.5f, 1.0f, -7.0f};
  camera_rays(w.rays, eye, n, 0.55f);
  // Incoherent random rays.
  for (int i = 0; i < rays_per_kind; ++i) {
    float o[3] = {U(rng) * 4, U(rng) * 4, U(rng) * 4}, d[3];
    random_unit(rng, d);
    const float scale = 0.1f + 3.0f * (U(rng) + 1.0f);  // unnormalized directions
    for (float& x : d) x *= scale;
    w.rays.push_back(make_ray(o, d, U(rng) > 0.5f ? 0.3f : 0.0f, INFINITY));
  }
  // Short tfar.
  for (int i = 0; i < rays_per_kind / 2; ++i) {
    float o[3] = {U(rng) * 3, U(rng) * 3, U(rng) * 3}, d[3];
    random_unit(rng, d);
    w.rays.push_back(make_ray(o, d, 0.0f, 0.05f + 0.5f * (U(rng) + 1.0f)));
  }
  // Starting inside the meshes (the spheres and the soup).
  for (int i = 0; i < rays_per_kind / 2; ++i) {
    const double* tr = (i % 3 == 0) ? t1 : (i % 3 == 1 ? t2 : t3);
    float o[3] = {float(tr[0]) + U(rng) * 0.3f, float(tr[1]) + U(rng) * 0.3f, float(tr[2]) + U(rng) * 0.3f}, d[3];
    if (i % 3 == 2) o[0] = U(rng) * 0.5f, o[1] = U(rng) * 0.5f, o[2] = U(rng) * 0.5f;
    random_unit(rng, d);
    w.rays.push_back(make_ray(o, d, 0.0f, INFINITY));
  }
  w.refs.resize(w.rays.size());
  for (size_t i = 0; i < w.rays.size(); ++i) reference_hits(w.scene, w.rays[i], w.refs[i]);
}

// Runs the suite over a world and asserts (returns false on failure). Near-ties
// must stay below 0.5% of the checks.
inline bool run_world_suite(const coray::QueryKernels& k, World& w, const char* label) {
  const SuiteResult r = run_suite(k, w.scene, *w.robust, w.rays, w.refs, true, label);
  const double tie_rate = r.checks ? double(r.near_ties) / double(r.checks) : 0.0;
  std::printf("  => %llu checks, %llu failures, near-ties %.4f%% (limit 0.5%%)\n", (unsigned long long)r.checks,
              (unsigned long long)r.failures, 100.0 * tie_rate);
  return r.failures == 0 && tie_rate < 0.005;
}

}  // namespace coray_test
