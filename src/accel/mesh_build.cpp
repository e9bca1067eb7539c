// MeshAccel from a triangle mesh (see mesh_build.h).
#include "accel/mesh_build.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

#include <tbb/parallel_for.h>

namespace coray {

bool make_projection_triangle(const float a[3], const float b[3], const float c[3], ProjectionTriangle* out) {
  // Edges in double: e_ab = B - A ("c" in Wald's thesis), e_ac = C - A ("b").
  double ab[3], ac[3];
  for (int i = 0; i < 3; ++i) {
    ab[i] = double(b[i]) - a[i];
    ac[i] = double(c[i]) - a[i];
  }
  const double n[3] = {ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0]};
  const double an[3] = {std::fabs(n[0]), std::fabs(n[1]), std::fabs(n[2])};
  const uint32_t k = (an[0] >= an[1] && an[0] >= an[2]) ? 0u : (an[1] >= an[2] ? 1u : 2u);
  if (!(an[k] > 0.0) || !std::isfinite(an[k])) return false;  // zero area (collinear, coincident)
  const uint32_t u = (k + 1) % 3, v = (k + 2) % 3;
  const double inv_nk = 1.0 / n[k];
  ProjectionTriangle p{};
  p.k = k;
  p.n_u = float(n[u] * inv_nk);
  p.n_v = float(n[v] * inv_nk);
  p.n_d = float((n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) * inv_nk);
  // reci = 1 / (ac_u ab_v - ac_v ab_u) = -1 / n_k
  const double reci = -inv_nk;
  const double b_nu = -ac[v] * reci, b_nv = ac[u] * reci;
  const double c_nu = ab[v] * reci, c_nv = -ab[u] * reci;
  p.b_nu = float(b_nu);
  p.b_nv = float(b_nv);
  p.b_d = float(-(b_nu * a[u] + b_nv * a[v]));
  p.c_nu = float(c_nu);
  p.c_nv = float(c_nv);
  p.c_d = float(-(c_nu * a[u] + c_nv * a[v]));
  const float f[9] = {p.n_u, p.n_v, p.n_d, p.b_nu, p.b_nv, p.b_d, p.c_nu, p.c_nv, p.c_d};
  for (float x : f)
    if (!std::isfinite(x)) return false;
  // A triangle so thin that both edge functions vanish in float cannot be hit.
  if ((p.b_nu == 0.0f && p.b_nv == 0.0f) || (p.c_nu == 0.0f && p.c_nv == 0.0f)) return false;
  *out = p;
  return true;
}

namespace {

// Writes the records of the triangles [begin, end) that are not degenerate, in order,
// to vertices and primitive_ids from index begin on; returns how many.
std::size_t make_records(const MeshInput& input, std::size_t begin, std::size_t end, TriangleVertices* vertices,
                         uint32_t* primitive_ids) {
  const auto* vbytes = reinterpret_cast<const unsigned char*>(input.vertices);
  const auto* ibytes = reinterpret_cast<const unsigned char*>(input.indices);
  const std::size_t vstride = input.vertex_stride_bytes ? input.vertex_stride_bytes : 12;
  const std::size_t istride = input.index_stride_bytes ? input.index_stride_bytes : 12;
  std::size_t kept = begin;
  for (std::size_t i = begin; i < end; ++i) {
    uint32_t idx[3];
    std::memcpy(idx, ibytes + i * istride, sizeof idx);
    if (idx[0] == idx[1] || idx[1] == idx[2] || idx[0] == idx[2]) continue;
    TriangleVertices tv;
    std::memcpy(tv.v0, vbytes + idx[0] * vstride, 12);
    std::memcpy(tv.v1, vbytes + idx[1] * vstride, 12);
    std::memcpy(tv.v2, vbytes + idx[2] * vstride, 12);
    ProjectionTriangle pt;  // decides degeneracy for both tests; kept only on demand
    if (!make_projection_triangle(tv.v0, tv.v1, tv.v2, &pt)) continue;
    vertices[kept] = tv;
    primitive_ids[kept] = uint32_t(i);
    ++kept;
  }
  return kept - begin;
}

// Triangles per chunk of the parallel record pass (the chunks are concatenated in
// order, so the records do not depend on the thread count).
constexpr std::size_t kRecordChunk = 8192;

}  // namespace

std::shared_ptr<MeshAccel> build_mesh_accel(const MeshInput& input, const BspBuildSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  auto mesh = std::make_shared<MeshAccel>();
  const std::size_t n = input.triangle_count;
  mesh->triangle_count = uint32_t(n);
  // Each chunk writes its records where its triangles are, then the chunks close up in
  // order (no second copy of the records).
  const std::size_t chunks = (n + kRecordChunk - 1) / kRecordChunk;
  mesh->vertices.resize(n);
  mesh->primitive_ids.resize(n);
  std::vector<std::size_t> kept_in(chunks);
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t c) {
    kept_in[c] = make_records(input, c * kRecordChunk, std::min(n, (c + 1) * kRecordChunk), mesh->vertices.data(),
                              mesh->primitive_ids.data());
  });
  std::size_t kept = 0;
  for (std::size_t c = 0; c < chunks; ++c) {
    const std::size_t from = c * kRecordChunk;
    if (kept != from) {
      std::memmove(mesh->vertices.data() + kept, mesh->vertices.data() + from, kept_in[c] * sizeof(TriangleVertices));
      std::memmove(mesh->primitive_ids.data() + kept, mesh->primitive_ids.data() + from, kept_in[c] * sizeof(uint32_t));
    }
    kept += kept_in[c];
  }
  const uint32_t degenerate = uint32_t(n - kept);
  mesh->vertices.resize(kept);
  mesh->primitive_ids.resize(kept);
  if (degenerate > 0) {  // the records hold what they need, not the input's count
    mesh->vertices.shrink_to_fit();
    mesh->primitive_ids.shrink_to_fit();
  }
  mesh->degenerate_count = degenerate;
  if (degenerate == 0) mesh->primitive_ids = {};  // the identity: caller_index() needs no table
  mesh->tree = build_bsp_triangles(mesh->vertices.data(), uint32_t(mesh->vertices.size()), settings);
  mesh->build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return mesh;
}

const AlignedVector<ProjectionTriangle>& MeshAccel::projection_records() const {
  if (projection_ready_.load(std::memory_order_acquire)) return projection_;
  std::lock_guard<std::mutex> lock(projection_mutex_);
  if (projection_ready_.load(std::memory_order_relaxed)) return projection_;
  AlignedVector<ProjectionTriangle> records(vertices.size());
  tbb::parallel_for(std::size_t(0), vertices.size(), [&](std::size_t i) {
    const TriangleVertices& tv = vertices[i];
    // Commit kept exactly the triangles whose record is finite (make_records).
    make_projection_triangle(tv.v0, tv.v1, tv.v2, &records[i]);
  });
  projection_ = std::move(records);
  projection_ready_.store(true, std::memory_order_release);
  return projection_;
}

}  // namespace coray
