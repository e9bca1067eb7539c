// The visibility map by rasterization (adaptive anti-aliasing, see adaptive_aa.h and
// visibility_grid.h): the scene's triangles projected once per frame, binned to the
// framebuffer's tiles, then per tile drawn with a depth test at exactly the grid's
// jittered sample positions (visibility_raster_impl.h). The other way to fill the grid
// is to trace id-only packets (visibility_map_impl.h); RenderOptions::visibility picks.
//
// Projection. Every triangle of every instance (world transform applied, in double)
// is taken to camera space (right, up, forward about the camera origin: pinhole; a
// thin-lens render uses the pinhole ray through the lens centre for the map, as the
// tracer does). The camera ray through image point (x, y) has the direction
//   d(x, y) = ((2 x / width - 1) tan_half_width, (1 - 2 y / height) tan_half_height, 1),
// linear in (x, y). It meets the triangle (p0, p1, p2, relative to the origin) at a
// t > 0 exactly when d = a p0 + b p1 + c p2 with a, b, c >= 0, and a = d . (p1 x p2)
// / det, b = d . (p2 x p0) / det, c = d . (p0 x p1) / det, det = p0 . (p1 x p2): the
// three edge functions are linear in (x, y) (homogeneous rasterization, Olano and
// Greer 1997), so a sample is inside when all three, times sign(det), are >= 0. This
// is the tracer's own condition (t > 0, barycentrics >= 0), so a triangle crossing the
// camera plane is handled exactly with no clipping of the edge functions; back faces
// count (the tracer does not cull); det = 0 (a triangle edge-on to the camera, whose
// plane holds the origin, or one of zero area) is skipped, as the tracer misses it.
// Depth: with n = (p1 - p0) x (p2 - p0), the ray s d meets the plane at s = det /
// (n . d), so q(x, y) = n . d(x, y) / det = 1 / s is linear too; the nearest triangle
// has the largest q, and t = |d| / q is the distance along the unit direction, as the
// tracer reports it (to float rounding).
//
// Bounds. Only the bounding box of where a triangle can be seen needs clipping: the
// triangle is clipped (Sutherland-Hodgman, double) against the four side planes of
// the view frustum widened by kRasterMargin pixels round the image (the ring samples
// of the border tiles lie within 1/S pixel outside it). Those planes pass through the
// camera origin and together keep only points in front of it, so the clipped polygon
// projects to a finite box inside the widened image even for a triangle that crosses
// the camera plane (near-plane clipping, at distance 0: the tracer's tnear). A
// triangle entirely outside one plane is dropped before that, and an instance whose
// world box is entirely outside one plane is dropped as a whole.
//
// Precision. Each edge function is scaled so that its gradient's larger component is
// 1; the gradients are stored in float, the constant terms (about the image origin)
// in double. The tile kernel moves the constants to the tile's origin in double,
// rounds them to float once and evaluates the functions at tile-relative positions,
// so a sample's error is about 1e-5 pixel. Samples nearer an edge than that may see
// the other side than the tracer does (the tracer has its own rounding, too); the
// tests bound their share (visibility_raster_test.cpp). Two triangles sharing an edge
// (the same two vertices) get exactly negated functions for it: the cross product of
// the swapped vertices is the exact negation (visibility_raster.cpp is built for the
// baseline ISA, so no multiply-add is fused) and so is every later step (rounding is
// symmetric), so no sample falls in a gap between them or is claimed by both (see
// "Ties").
//
// Ties. A sample exactly on an edge (E = 0) belongs to the triangle when that edge is
// a top or left edge of it (top-left rule in image coordinates, y down: the gradient
// of the inward edge function has x > 0, or x = 0 and y > 0), so that two triangles
// sharing an edge do not both claim it; on equal depth the triangle drawn first (the
// lower instance record, then the lower compact triangle index) keeps the sample.
// Coplanar overlaps (two surfaces at the same distance, a decal on a wall) are
// decided by rounding, here as in the tracer, and may go either way in the two.
//
// Cost: the projection is linear in the triangles of the scene (instanced ones counted
// again) however few are visible, the tile pass linear in the samples each triangle's
// box covers (overdraw included); tracing is about logarithmic in the triangles per
// ray. Rasterizing pays from about 2 samples a triangle, which is the rule of
// RenderOptions' default (prefer_visibility_raster()); the measured costs per scene are
// in docs/rendering.md ("The visibility map: traced or rasterized") and
// docs/benchmarks.md (bench/visibility_bench.cpp).
#pragma once
#include <cstdint>
#include <vector>

#include "accel/scene_accel.h"
#include "render/camera_frame.h"
#include "texture/framebuffer.h"

namespace coray {

// Pixels round the image that the raster covers (more than the 1/S of the ring).
inline constexpr double kRasterMargin = 1.0;

// One projected triangle (image pixels, x right, y down; functions about the image
// origin, their constant terms in double, see "Precision").
struct RasterTriangle {
  // Edge k: E_k(x, y) = ea[k] x + eb[k] y + ec[k], >= 0 inside.
  float ea[3], eb[3];
  double ec[3];
  // Reciprocal depth: q(x, y) = qa x + qb y + qc = 1 / s, > 0 in front.
  float qa, qb;
  double qc;
  float x0, y0, x1, y1;  // bounding box of the visible part, widened image
  uint32_t top_left;     // bit k: edge k is a top or a left edge (claims E = 0)
  int32_t inst, prim;    // instance record and compact triangle index; inst < 0: dropped
};
static_assert(sizeof(RasterTriangle) == 96, "RasterTriangle: 96 bytes (the memory the rule bounds)");

struct VisibilityRaster {
  int width = 0, height = 0;     // image
  int tiles_x = 0, tiles_y = 0;  // bins: the framebuffer's tiles (Framebuffer::kTileSize)
  // One slot per triangle of the instances not dropped as a whole, in instance order
  // then compact triangle order; a dropped triangle keeps its slot with inst = -1.
  std::vector<RasterTriangle> triangles;
  // Bin b = ty * tiles_x + tx lists bin_triangles[bin_start[b] .. bin_start[b + 1]),
  // ascending: the triangles whose box comes within kRasterMargin of tile (tx, ty).
  std::vector<uint32_t> bin_start;
  std::vector<uint32_t> bin_triangles;
  uint64_t scene_triangles = 0;  // triangles of all instances (instanced counted again)
  uint64_t drawn_triangles = 0;  // triangles not dropped

  // The bin of the framebuffer tile starting at pixel (x0, y0).
  int bin_of(int x0, int y0) const { return (y0 / Framebuffer::kTileSize) * tiles_x + x0 / Framebuffer::kTileSize; }
};

// Projects and bins the triangles of `scene` for `camera` (its pinhole frame). Runs in
// parallel over the calling thread's oneTBB arena; the result does not depend on the
// thread count.
VisibilityRaster build_visibility_raster(const SceneAccel& scene, const CameraFrame& camera);

// The triangles build_visibility_raster would project (those of the instances not
// dropped as a whole), counted from the instances' boxes alone.
uint64_t visibility_raster_candidates(const SceneAccel& scene, const CameraFrame& camera);

// VisibilityMethod::kAuto's rule: rasterize when the frame's maps (about width x height
// x S^2 samples) have at least kRasterSamplesPerTriangle samples per candidate
// triangle. The projection costs 145-180 ns a triangle, a map sample 3-18 ns drawn
// against 36-100 ns traced (one thread, AVX2), so rasterizing pays from about 2
// samples a triangle: measured break-even at 2.0-2.4 (the car at 128x96 with S = 6,
// the demo at 128x96 with S = 4), 1.6x-11.5x faster maps from 3.5 samples a triangle
// on (docs/rendering.md). It also bounds the raster's memory (RasterTriangle, 96
// bytes a triangle in view) by the size of the maps.
inline constexpr double kRasterSamplesPerTriangle = 2.0;
bool prefer_visibility_raster(const SceneAccel& scene, const CameraFrame& camera, int S);

}  // namespace coray
