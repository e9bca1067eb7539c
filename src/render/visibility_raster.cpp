#include "render/visibility_raster.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace coray {
namespace {

struct Vec3d {
  double x, y, z;
};

Vec3d sub(const Vec3d& a, const Vec3d& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3d cross(const Vec3d& a, const Vec3d& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

// The camera in double: world -> camera space, camera space -> image, and the four
// side planes of the widened frustum (plane . p >= 0 inside, through the origin).
struct Projector {
  Vec3d origin, right, up, forward;
  double tan_w, tan_h;
  double width, height;
  Vec3d planes[4];

  explicit Projector(const CameraFrame& c) {
    origin = {c.origin[0], c.origin[1], c.origin[2]};
    right = {c.right[0], c.right[1], c.right[2]};
    up = {c.up[0], c.up[1], c.up[2]};
    forward = {c.forward[0], c.forward[1], c.forward[2]};
    tan_w = c.tan_half_width, tan_h = c.tan_half_height;
    width = c.width, height = c.height;
    // Image x in [-m, width + m]: |x_cam| <= kx z_cam with kx = (1 + 2 m / width) tan_w.
    const double kx = (1.0 + 2.0 * kRasterMargin / width) * tan_w;
    const double ky = (1.0 + 2.0 * kRasterMargin / height) * tan_h;
    planes[0] = {-1.0, 0.0, kx};
    planes[1] = {1.0, 0.0, kx};
    planes[2] = {0.0, -1.0, ky};
    planes[3] = {0.0, 1.0, ky};
  }

  Vec3d to_camera(const Vec3d& world) const {
    const Vec3d p = sub(world, origin);
    return {dot(p, right), dot(p, up), dot(p, forward)};
  }

  uint32_t outcode(const Vec3d& p) const {
    uint32_t code = 0;
    for (int k = 0; k < 4; ++k)
      if (dot(planes[k], p) < 0.0) code |= 1u << k;
    return code;
  }

  // Image position of a camera-space point inside the widened frustum, clamped to
  // it (a point at the apex, z = 0, can only come from rounding: the whole image).
  void project(const Vec3d& p, double& x, double& y, double box[4]) const {
    if (p.z > 0.0) {
      x = std::clamp((p.x / (p.z * tan_w) + 1.0) * 0.5 * width, -kRasterMargin, width + kRasterMargin);
      y = std::clamp((1.0 - p.y / (p.z * tan_h)) * 0.5 * height, -kRasterMargin, height + kRasterMargin);
      box[0] = std::min(box[0], x), box[1] = std::min(box[1], y);
      box[2] = std::max(box[2], x), box[3] = std::max(box[3], y);
    } else {
      box[0] = box[1] = -kRasterMargin;
      box[2] = width + kRasterMargin, box[3] = height + kRasterMargin;
    }
  }
};

// Clips the polygon poly[0..n) against plane . p >= 0 (Sutherland-Hodgman) into out;
// returns the new count (at most n + 1).
int clip_polygon(const Vec3d* poly, int n, const Vec3d& plane, Vec3d* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3d& a = poly[i];
    const Vec3d& b = poly[(i + 1) % n];
    const double da = dot(plane, a), db = dot(plane, b);
    if (da >= 0.0) out[m++] = a;
    if ((da >= 0.0) != (db >= 0.0)) {
      const double s = da / (da - db);
      out[m++] = {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), a.z + s * (b.z - a.z)};
    }
  }
  return m;
}

// Whether every corner of the world box lies outside one of the side planes.
bool box_outside(const Projector& pr, const Box3& box) {
  uint32_t all = 0xfu;
  for (int c = 0; c < 8; ++c) {
    const Vec3d w = {(c & 1) ? box.hi[0] : box.lo[0], (c & 2) ? box.hi[1] : box.lo[1], (c & 4) ? box.hi[2] : box.lo[2]};
    all &= pr.outcode(pr.to_camera(w));
  }
  return all != 0;
}

// Projects triangle `prim` of instance record `inst`; false when it cannot be seen.
bool project_triangle(const Projector& pr, const InstanceRecord& r, int32_t inst, int32_t prim, RasterTriangle& out) {
  const TriangleVertices& tv = r.mesh->vertices[uint32_t(prim)];
  const float* v[3] = {tv.v0, tv.v1, tv.v2};
  Vec3d c[3];
  for (int k = 0; k < 3; ++k) {
    Vec3d w = {v[k][0], v[k][1], v[k][2]};
    if (!r.identity) {
      const float* m = r.world_from_object;
      w = {double(m[0]) * w.x + double(m[1]) * w.y + double(m[2]) * w.z + double(m[3]),
           double(m[4]) * w.x + double(m[5]) * w.y + double(m[6]) * w.z + double(m[7]),
           double(m[8]) * w.x + double(m[9]) * w.y + double(m[10]) * w.z + double(m[11])};
    }
    c[k] = pr.to_camera(w);
  }
  const uint32_t o0 = pr.outcode(c[0]), o1 = pr.outcode(c[1]), o2 = pr.outcode(c[2]);
  if (o0 & o1 & o2) return false;
  const Vec3d n = cross(sub(c[1], c[0]), sub(c[2], c[0]));
  const double det = dot(n, c[0]);
  if (!(det != 0.0) || !std::isfinite(det)) return false;

  // Bounding box of the part inside the widened frustum.
  double box[4] = {1e300, 1e300, -1e300, -1e300};
  double x, y;
  if ((o0 | o1 | o2) == 0) {
    for (int k = 0; k < 3; ++k) pr.project(c[k], x, y, box);
  } else {
    Vec3d a[8], b[8];
    int count = 3;
    for (int k = 0; k < 3; ++k) a[k] = c[k];
    for (int p = 0; p < 4 && count > 0; ++p) {
      count = clip_polygon(a, count, pr.planes[p], b);
      std::copy(b, b + count, a);
    }
    if (count == 0) return false;
    for (int k = 0; k < count; ++k) pr.project(a[k], x, y, box);
  }

  // Image (x, y) -> camera direction d = (ax x + bx, ay y + by, 1).
  const double ax = 2.0 * pr.tan_w / pr.width, bx = -pr.tan_w;
  const double ay = -2.0 * pr.tan_h / pr.height, by = pr.tan_h;
  // f . d(x, y): (gradient x, gradient y, value at the image origin).
  auto linear = [&](const Vec3d& f, double g[3]) {
    g[0] = f.x * ax;
    g[1] = f.y * ay;
    g[2] = f.x * bx + f.y * by + f.z;
  };
  const double sign = det > 0.0 ? 1.0 : -1.0;
  out.top_left = 0;
  for (int k = 0; k < 3; ++k) {
    double g[3];
    linear(cross(c[(k + 1) % 3], c[(k + 2) % 3]), g);
    const double big = std::max(std::fabs(g[0]), std::fabs(g[1]));
    const double scale = sign / (big > 0.0 ? big : std::max(std::fabs(g[2]), 1e-300));
    out.ea[k] = float(g[0] * scale), out.eb[k] = float(g[1] * scale), out.ec[k] = g[2] * scale;
    if (out.ea[k] > 0.0f || (out.ea[k] == 0.0f && out.eb[k] > 0.0f)) out.top_left |= 1u << k;
  }
  double g[3];
  linear(n, g);
  out.qa = float(g[0] / det), out.qb = float(g[1] / det), out.qc = g[2] / det;
  // Widened by a hair, so that the box does not decide a sample the edges accept.
  const double pad = 1e-3;
  out.x0 = float(box[0] - pad), out.y0 = float(box[1] - pad);
  out.x1 = float(box[2] + pad), out.y1 = float(box[3] + pad);
  out.inst = inst, out.prim = prim;
  for (double f : {double(out.ea[0]), double(out.ea[1]), double(out.ea[2]), double(out.eb[0]), double(out.eb[1]),
                   double(out.eb[2]), out.ec[0], out.ec[1], out.ec[2], double(out.qa), double(out.qb), out.qc})
    if (!std::isfinite(f)) return false;
  return true;
}

// Slots of the instances that can be seen: first[i] is instance i's first slot,
// first[instances] the count. Returns the triangles of all instances.
uint64_t candidate_slots(const Projector& pr, const SceneAccel& scene, std::vector<std::size_t>& first) {
  const std::size_t instances = scene.instances.size();
  first.assign(instances + 1, 0);
  uint64_t all = 0;
  for (std::size_t i = 0; i < instances; ++i) {
    const InstanceRecord& rec = scene.instances[i];
    const std::size_t count = rec.mesh ? rec.mesh->vertices.size() : 0;
    all += count;
    first[i + 1] = first[i] + (count > 0 && !box_outside(pr, rec.world_bounds) ? count : 0);
  }
  return all;
}

}  // namespace

uint64_t visibility_raster_candidates(const SceneAccel& scene, const CameraFrame& camera) {
  std::vector<std::size_t> first;
  candidate_slots(Projector(camera), scene, first);
  return first.back();
}

bool prefer_visibility_raster(const SceneAccel& scene, const CameraFrame& camera, int S) {
  const double samples = double(camera.width) * double(camera.height) * double(S) * double(S);
  return double(visibility_raster_candidates(scene, camera)) * kRasterSamplesPerTriangle <= samples;
}

VisibilityRaster build_visibility_raster(const SceneAccel& scene, const CameraFrame& camera) {
  const Projector pr(camera);
  VisibilityRaster r;
  r.width = camera.width, r.height = camera.height;
  r.tiles_x = (camera.width + Framebuffer::kTileSize - 1) / Framebuffer::kTileSize;
  r.tiles_y = (camera.height + Framebuffer::kTileSize - 1) / Framebuffer::kTileSize;

  std::vector<std::size_t> first;
  r.scene_triangles = candidate_slots(pr, scene, first);
  const std::size_t instances = scene.instances.size();
  r.triangles.resize(first[instances]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, r.triangles.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::size_t i = std::size_t(std::upper_bound(first.begin(), first.end(), range.begin()) -
                                                  first.begin()) - 1;
                      for (std::size_t s = range.begin(); s != range.end(); ++s) {
                        while (s >= first[i + 1]) ++i;
                        RasterTriangle& t = r.triangles[s];
                        if (!project_triangle(pr, scene.instances[i], int32_t(i), int32_t(s - first[i]), t))
                          t.inst = -1;
                      }
                    });

  // Bins: count, prefix sum, fill in slot order.
  const int bins = r.tiles_x * r.tiles_y;
  r.bin_start.assign(std::size_t(bins) + 1, 0);
  const double tile = Framebuffer::kTileSize;
  auto tile_range = [&](const RasterTriangle& t, int range[4]) {
    range[0] = std::clamp(int(std::floor((double(t.x0) - kRasterMargin) / tile)), 0, r.tiles_x - 1);
    range[1] = std::clamp(int(std::floor((double(t.y0) - kRasterMargin) / tile)), 0, r.tiles_y - 1);
    range[2] = std::clamp(int(std::floor((double(t.x1) + kRasterMargin) / tile)), 0, r.tiles_x - 1);
    range[3] = std::clamp(int(std::floor((double(t.y1) + kRasterMargin) / tile)), 0, r.tiles_y - 1);
  };
  for (const RasterTriangle& t : r.triangles) {
    if (t.inst < 0) continue;
    ++r.drawn_triangles;
    int range[4];
    tile_range(t, range);
    for (int ty = range[1]; ty <= range[3]; ++ty)
      for (int tx = range[0]; tx <= range[2]; ++tx) ++r.bin_start[std::size_t(ty * r.tiles_x + tx) + 1];
  }
  for (int b = 0; b < bins; ++b) r.bin_start[std::size_t(b) + 1] += r.bin_start[std::size_t(b)];
  r.bin_triangles.resize(r.bin_start[std::size_t(bins)]);
  std::vector<uint32_t> fill(r.bin_start.begin(), r.bin_start.end() - 1);
  for (std::size_t s = 0; s < r.triangles.size(); ++s) {
    const RasterTriangle& t = r.triangles[s];
    if (t.inst < 0) continue;
    int range[4];
    tile_range(t, range);
    for (int ty = range[1]; ty <= range[3]; ++ty)
      for (int tx = range[0]; tx <= range[2]; ++tx)
        r.bin_triangles[fill[std::size_t(ty * r.tiles_x + tx)]++] = uint32_t(s);
  }
  return r;
}

}  // namespace coray
