// The visibility map of a tile and its reduction to a per-pixel discontinuity map
// (adaptive anti-aliasing, see adaptive_aa.h), for packets of W lanes.
//
// The map is a VisibilityGrid (visibility_grid.h: S x S jittered sub-pixel samples
// per pixel plus a one-sample ring round the tile, each with the visible instance,
// triangle and distance). It is filled one of two ways, from the same sample
// positions: by tracing id-only packets (trace_visibility_grid: trace_closest, no
// shading at all), or by rasterizing the frame's projected triangles
// (visibility_raster.h, raster_visibility_grid); the reduction is the same for both.
//
// Two neighbouring samples are discontinuous when they see different instances (a
// miss is an instance of its own), or different triangles of one instance whose
// normals differ by more than kNormalCosine or whose depths differ by more than
// kDepthRelative. Each discontinuous pair marks the pixels its two samples lie in,
// adds the zones its midpoint falls in (for both local frames, the orientation being
// decided later) and votes for the discontinuity's direction: a pair along x means an
// edge across x ("vertical").
//
// Thin lens cameras: the map is made with pinhole rays (the lens centre).
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "math/vec3_packet.h"
#include "render/adaptive_aa.h"
#include "render/camera_frame.h"
#include "texture/framebuffer.h"
#include "render/packet_trace.h"
#include "render/render_scene.h"
#include "render/visibility_grid.h"
#include "render/visibility_raster_impl.h"

CORAY_ISA_BEGIN

// One pixel of the discontinuity map.
struct PixelMarks {
  uint8_t marked = 0;
  uint8_t inner = 0;          // some discontinuous pair has both samples in this pixel
  uint8_t zones[2] = {0, 0};  // zone flags in the horizontal (0) and vertical (1) frame
  uint16_t votes_x = 0;       // discontinuous pairs along x (a vertical edge)
  uint16_t votes_y = 0;       // along y (a horizontal edge)
};

namespace visibility_detail {

// Unit world geometric normal of compact triangle `prim` of instance record `inst`.
inline void world_normal(const SceneAccel& scene, int32_t inst, int32_t prim, float n[3]) {
  const InstanceRecord& r = scene.instances[uint32_t(inst)];
  const TriangleVertices& tv = r.mesh->vertices[uint32_t(prim)];
  const float e1[3] = {tv.v1[0] - tv.v0[0], tv.v1[1] - tv.v0[1], tv.v1[2] - tv.v0[2]};
  const float e2[3] = {tv.v2[0] - tv.v0[0], tv.v2[1] - tv.v0[1], tv.v2[2] - tv.v0[2]};
  float o[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
  if (!r.identity) {
    const float* c = r.normal_to_world;
    const float w[3] = {c[0] * o[0] + c[1] * o[1] + c[2] * o[2], c[3] * o[0] + c[4] * o[1] + c[5] * o[2],
                        c[6] * o[0] + c[7] * o[1] + c[8] * o[2]};
    o[0] = w[0], o[1] = w[1], o[2] = w[2];
  }
  const float len = std::sqrt(o[0] * o[0] + o[1] * o[1] + o[2] * o[2]);
  const float inv = len > 0.0f ? 1.0f / len : 0.0f;
  n[0] = o[0] * inv, n[1] = o[1] * inv, n[2] = o[2] * inv;
}

inline bool discontinuous(const SceneAccel& scene, const VisibilityGrid& g, std::size_t a, std::size_t b) {
  using namespace adaptive_aa;
  if (g.inst[a] != g.inst[b]) return true;
  if (g.inst[a] < 0 || g.prim[a] == g.prim[b]) return false;  // both miss, or one plane
  const float ta = g.t[a], tb = g.t[b];
  if (std::fabs(ta - tb) > kDepthRelative * std::fmin(ta, tb)) return true;
  float na[3], nb[3];
  world_normal(scene, g.inst[a], g.prim[a], na);
  world_normal(scene, g.inst[b], g.prim[b], nb);
  return na[0] * nb[0] + na[1] * nb[1] + na[2] * nb[2] < kNormalCosine;
}

}  // namespace visibility_detail

// Fills inst, prim and t of `g` (its samples placed for `rect`) by tracing id-only
// packets of W rays along grid rows, kVisibilityRows rows at a time: those packets
// share the camera's origin and are traced together, as one frustum where narrow
// (trace_closest_group). Returns the rays traced.
inline constexpr int kVisibilityRows = 4;

template <int W>
inline uint64_t trace_visibility_grid(const SceneAccel& scene, const CameraFrame& cam, const TileRect& rect,
                                      VisibilityGrid& g) {
  using V = vfloat<W>;
  constexpr int K = kVisibilityRows;
  const Vec3P<W> right = Vec3P<W>::broadcast(cam.right), up = Vec3P<W>::broadcast(cam.up),
                 forward = Vec3P<W>::broadcast(cam.forward), origin = Vec3P<W>::broadcast(cam.origin);
  const float sx_scale = 2.0f / float(cam.width), sy_scale = 2.0f / float(cam.height);
  uint64_t rays = 0;
  for (int j0 = 0; j0 < g.height; j0 += K) {
    for (int i0 = 0; i0 < g.width; i0 += W) {
      vmask<W> valid[K];
      Vec3P<W> org[K], dir[K];
      for (int r = 0; r < K; ++r) {
        const int j = j0 + r < g.height ? j0 + r : j0;  // rows past the grid: no lanes
        alignas(64) float xs[W], ys[W];
        uint32_t valid_bits = 0;
        for (int l = 0; l < W; ++l) {
          const std::size_t k = std::size_t(j) * std::size_t(g.width) + std::size_t(i0 + l < g.width ? i0 + l : i0);
          xs[l] = float(rect.x0) + g.x[k];
          ys[l] = float(rect.y0) + g.y[k];
          if (i0 + l < g.width && j0 + r < g.height) valid_bits |= 1u << l;
        }
        valid[r] = vmask<W>::from_bits(valid_bits);
        const V ndc_x = msub(V::loadu(xs), V(sx_scale), V(1.0f)) * V(cam.tan_half_width);
        const V ndc_y = nmadd(V::loadu(ys), V(sy_scale), V(1.0f)) * V(cam.tan_half_height);
        dir[r] = normalize(madd(up, ndc_y, madd(right, ndc_x, forward)));
        org[r] = origin;
      }
      PacketHitState<W> hit[K];
      trace_closest_group<W, K>(scene, valid, org, dir, V::pos_inf(), hit);
      for (int r = 0; r < K && j0 + r < g.height; ++r) {
        rays += uint64_t(popcount(valid[r]));
        alignas(64) int32_t inst[W], prim[W];
        alignas(64) float t[W];
        storeu(inst, hit[r].inst), storeu(prim, hit[r].prim), storeu(t, hit[r].limit);
        for (int l = 0; l < W && i0 + l < g.width; ++l) {
          const std::size_t k = std::size_t(j0 + r) * std::size_t(g.width) + std::size_t(i0 + l);
          g.inst[k] = inst[l];
          g.prim[k] = inst[l] < 0 ? 0 : prim[l];
          g.t[k] = t[l];
        }
      }
    }
  }
  return rays;
}

// Fills `g` for `rect` (samples placed first) the chosen way: from `raster` when it is
// given (built for this frame and camera), else by tracing. Returns the samples.
template <int W>
inline uint64_t fill_visibility_grid(const SceneAccel& scene, const CameraFrame& cam, const VisibilityRaster* raster,
                                     const TileRect& rect, VisibilityGrid& g) {
  if (raster) {
    raster_visibility_grid<W>(*raster, cam, rect, g);
    return g.size();
  }
  return trace_visibility_grid<W>(scene, cam, rect, g);
}

// Reduces a filled grid of a tile of tw x th pixels into marks (tw * th, row-major).
inline void reduce_visibility_grid(const SceneAccel& scene, const VisibilityGrid& g, int tw, int th,
                                   std::vector<PixelMarks>& marks) {
  using namespace visibility_detail;
  const int S = g.factor;
  auto pixel_of = [S](int i) { return visibility_grid_pixel(i, S); };
  marks.assign(std::size_t(tw) * std::size_t(th), PixelMarks{});
  auto mark = [&](int px, int py, float mx, float my, bool along_x, bool inner) {
    if (px < 0 || py < 0 || px >= tw || py >= th) return;
    PixelMarks& m = marks[std::size_t(py) * std::size_t(tw) + std::size_t(px)];
    m.marked = 1;
    m.inner = uint8_t(m.inner | (inner ? 1 : 0));
    if (along_x) {
      if (m.votes_x < 0xffff) ++m.votes_x;
    } else if (m.votes_y < 0xffff) {
      ++m.votes_y;
    }
    const adaptive_aa::Point2 q{std::fmin(std::fmax(mx - float(px), 0.0f), 1.0f),
                                std::fmin(std::fmax(my - float(py), 0.0f), 1.0f)};
    for (int vertical = 0; vertical < 2; ++vertical) {
      const adaptive_aa::Point2 p = adaptive_aa::pixel_to_local(vertical != 0, q);
      m.zones[vertical] = uint8_t(m.zones[vertical] | adaptive_aa::zones_containing(p.u, p.v));
    }
  };
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const std::size_t a = std::size_t(j) * std::size_t(g.width) + std::size_t(i);
      // Midpoints in tile-relative pixel units.
      if (i + 1 < g.width && discontinuous(scene, g, a, a + 1)) {
        const float mx = 0.5f * (g.x[a] + g.x[a + 1]), my = 0.5f * (g.y[a] + g.y[a + 1]);
        const int py = pixel_of(j);
        const bool inner = pixel_of(i + 1) == pixel_of(i);
        mark(pixel_of(i), py, mx, my, true, inner);
        if (!inner) mark(pixel_of(i + 1), py, mx, my, true, false);
      }
      if (j + 1 < g.height && discontinuous(scene, g, a, a + std::size_t(g.width))) {
        const std::size_t b = a + std::size_t(g.width);
        const float mx = 0.5f * (g.x[a] + g.x[b]), my = 0.5f * (g.y[a] + g.y[b]);
        const int px = pixel_of(i);
        const bool inner = pixel_of(j + 1) == pixel_of(j);
        mark(px, pixel_of(j), mx, my, false, inner);
        if (!inner) mark(px, pixel_of(j + 1), mx, my, false, false);
      }
    }
}

// The visibility map of `rect` with S x S samples per pixel (filled from `raster`, or
// traced when it is null), reduced into marks (rect.width() * rect.height(),
// row-major). Returns the samples of the map (the id-only rays when traced).
template <int W>
inline uint64_t build_discontinuity_map(const RenderScene& rs, const CameraFrame& cam, const VisibilityRaster* raster,
                                        const TileRect& rect, int S, uint32_t seed, std::vector<PixelMarks>& marks) {
  VisibilityGrid g;
  place_visibility_samples(rect, S, seed, g);
  const uint64_t samples = fill_visibility_grid<W>(*rs.accel, cam, raster, rect, g);
  reduce_visibility_grid(*rs.accel, g, rect.width(), rect.height(), marks);
  return samples;
}

CORAY_ISA_END
