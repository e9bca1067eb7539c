// The adaptive anti-aliasing tile kernel for packets of W rays; the design (levels,
// zones, tables, weights, thresholds) is in adaptive_aa.h, the visibility map in
// visibility_map_impl.h. adaptive_kernels_<isa>.cpp instantiates it.
//
// Per tile:
//   1. the discontinuity map (S x S sub-pixel samples, traced as id-only packets or
//      rasterized, visibility_map_impl.h);
//   2. level 1: shaded packets through the (w+1) x (h+1) pixel corners, kept as a
//      matrix (a corner serves up to four pixels), then W pixels at a time: the
//      corners' contrast and average, and the direction of the discontinuity;
//   3. level 2: packets through E, F, G, H of the pixels left, the per-channel
//      comparison quads and the table lookups (W pixels a lane each);
//   4. level 3: zigzag packets into the flagged zones, in two passes (the points to
//      trace outright, then the odd points whose neighbours contrast); the others are
//      interpolated; the box filter writes each pixel once.
// Shaded rays of all pixels of a level are gathered into packets of W, in tile order,
// so the image does not depend on the thread count or the tile order (a corner on a
// tile border is traced by both tiles, with the same ray and the same sample seed).
// Every shaded sample stands for about a quarter of a pixel (the four corners of a
// flat pixel): its ray cone spreads by half the pixel's angle.
// AOV planes, when the framebuffer has any, come from one extra ray through each
// pixel centre (counted as a primary ray).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "math/sampling.h"
#include "render/adaptive_aa.h"
#include "render/adaptive_kernels.h"
#include "render/integrator_impl.h"
#include "render/primary_packet.h"
#include "render/visibility_map_impl.h"

CORAY_ISA_BEGIN

namespace adaptive_detail {

// Shaded samples at image positions (x, y): radiance and hit (0/1), SoA.
struct ShadedPoints {
  std::vector<float> x, y;
  std::vector<float> r, g, b, hit;
  void add(float px, float py) {
    x.push_back(px);
    y.push_back(py);
  }
  std::size_t size() const { return x.size(); }
};

// The sample seed of an image position: the same ray gets the same seed in any tile.
inline uint32_t position_seed(uint32_t seed, float x, float y) {
  return hash_combine(hash_combine(seed, uint32_t(int32_t(std::lround(x * 240.0f)))),
                      uint32_t(int32_t(std::lround(y * 240.0f))));
}

// Traces every point of `pts` (radiance into r, g, b, hit), W at a time.
template <int W>
inline void shade_points(const IntegratorContext& ctx, const CameraFrame& cam, ShadedPoints& pts) {
  using V = vfloat<W>;
  const std::size_t n = pts.size();
  pts.r.resize(n), pts.g.resize(n), pts.b.resize(n), pts.hit.resize(n);
  const PrimaryRays<W> camera_rays(cam);
  const V cone_spread(0.5f * cam.pixel_spread_angle);
  for (std::size_t i0 = 0; i0 < n; i0 += W) {
    alignas(64) float sx[W], sy[W], lx[W], ly[W];
    alignas(64) uint32_t pattern[W];
    uint32_t valid_bits = 0;
    for (int l = 0; l < W; ++l) {
      const std::size_t k = i0 + std::size_t(l) < n ? i0 + std::size_t(l) : n - 1;
      if (i0 + std::size_t(l) < n) valid_bits |= 1u << l;
      sx[l] = pts.x[k], sy[l] = pts.y[k];
      pattern[l] = position_seed(ctx.params.seed, sx[l], sy[l]);
      lx[l] = ly[l] = 0.0f;
      if (cam.thin_lens) lens_offset(0, 1, pattern[l], lx[l], ly[l]);
    }
    const vmask<W> valid = vmask<W>::from_bits(valid_bits);
    const RayPacketW<W> ray = camera_rays.packet(sx, sy, lx, ly, valid, pattern, 0, cone_spread);
    ctx.counters.primary_rays += uint64_t(popcount(valid));
    PrimaryAov<W> aov;
    aov.attributes = false;
    const Vec3P<W> L = radiance<W>(ctx, ray, 0, &aov);
    alignas(64) float r[W], g[W], b[W], h[W];
    storeu(r, L.x), storeu(g, L.y), storeu(b, L.z), storeu(h, select(aov.hit, V(1.0f), V(0.0f)));
    for (int l = 0; l < W && i0 + std::size_t(l) < n; ++l) {
      const std::size_t k = i0 + std::size_t(l);
      // Non-finite radiance would spread through the filter: such a sample counts as 0.
      pts.r[k] = std::isfinite(r[l]) ? r[l] : 0.0f;
      pts.g[k] = std::isfinite(g[l]) ? g[l] : 0.0f;
      pts.b[k] = std::isfinite(b[l]) ? b[l] : 0.0f;
      pts.hit[k] = h[l];
    }
  }
}

// Per channel: |a - b| > kContrastRelative * max(a, b) + kContrastAbsolute.
template <int W>
CORAY_SIMD_INLINE vmask<W> contrast(const vfloat<W>& a, const vfloat<W>& b) {
  using namespace adaptive_aa;
  return abs(a - b) > madd(max(abs(a), abs(b)), vfloat<W>(kContrastRelative), vfloat<W>(kContrastAbsolute));
}

inline bool contrast1(float a, float b) {
  using namespace adaptive_aa;
  return std::fabs(a - b) > kContrastRelative * std::fmax(std::fabs(a), std::fabs(b)) + kContrastAbsolute;
}

// A pixel past level 1: where it is, its frame, its eight fixed samples (A..H in the
// local frame: r, g, b, hit) and its flagged zones.
struct RefinePixel {
  int px, py;  // tile-relative
  bool vertical;
  float sample[adaptive_aa::kFixedSamples][4];
  uint32_t zones;
  uint32_t vis_zones;
};

// Zigzag slot of point k of zone z (slots of one pixel: 5 + 5 + 5 + 5 + 10).
constexpr int zigzag_slot(int zone, int k) { return zone * 5 + k; }

}  // namespace adaptive_detail

template <int W>
inline void render_tile_adaptive(const TileJob& job, AdaptiveTileCounters& out) {
  using namespace adaptive_aa;
  using namespace adaptive_detail;
  using V = vfloat<W>;
  const RenderScene& rs = *job.scene;
  const CameraFrame& cam = *job.camera;
  Framebuffer& fb = *job.framebuffer;
  const TileRect& rect = job.rect;
  // One sample of one: area lights and the environment draw sample 0 of their own sets.
  RenderParams params = *job.params;
  params.samples_per_pixel = 1;
  IntegratorCounters counters;
  const IntegratorContext ctx{rs, params, counters};
  const int S = params.aa_mode == AaMode::kAdaptiveHigh ? kVisibilityFactorHigh : kVisibilityFactorNormal;
  const int tw = rect.width(), th = rect.height();

  // 1. Discontinuity map.
  std::vector<PixelMarks> marks;
  out.visibility_rays += build_discontinuity_map<W>(rs, cam, job.visibility_raster, rect, S, params.seed, marks);

  // 2. Level 1: the corner matrix, padded by W so that W-wide loads stay inside.
  const int cw = tw + 1, ch = th + 1;
  ShadedPoints corners;
  for (int j = 0; j < ch; ++j)
    for (int i = 0; i < cw; ++i) corners.add(float(rect.x0 + i), float(rect.y0 + j));
  shade_points<W>(ctx, cam, corners);
  for (std::vector<float>* c : {&corners.r, &corners.g, &corners.b, &corners.hit}) c->resize(c->size() + W, 0.0f);
  const float* plane[4] = {corners.r.data(), corners.g.data(), corners.b.data(), corners.hit.data()};

  std::vector<float> result(std::size_t(tw) * std::size_t(th) * 4);
  std::vector<uint8_t> corner_contrast(std::size_t(tw) * std::size_t(th));
  std::vector<float> grad_x(corner_contrast.size()), grad_y(corner_contrast.size());
  for (int py = 0; py < th; ++py) {
    for (int px0 = 0; px0 < tw; px0 += W) {
      const std::size_t top = std::size_t(py) * std::size_t(cw) + std::size_t(px0);
      const std::size_t bottom = top + std::size_t(cw);
      vmask<W> any_contrast(false);
      V du(0.0f), dv(0.0f);
      alignas(64) float avg[4][W];
      for (int c = 0; c < 4; ++c) {
        const V a = V::loadu(plane[c] + top), b = V::loadu(plane[c] + top + 1);
        const V cc = V::loadu(plane[c] + bottom), d = V::loadu(plane[c] + bottom + 1);
        // (A + B) + (C + D): exactly the value of a constant region.
        storeu(avg[c], ((a + b) + (cc + d)) * V(0.25f));
        if (c == 3) break;
        const V lo = min(min(a, b), min(cc, d)), hi = max(max(a, b), max(cc, d));
        any_contrast |= contrast(lo, hi);
        du += abs(a - b) + abs(cc - d);
        dv += abs(a - cc) + abs(b - d);
      }
      alignas(64) float du_s[W], dv_s[W];
      storeu(du_s, du), storeu(dv_s, dv);
      const uint32_t contrast_bits = movemask(any_contrast);
      for (int l = 0; l < W && px0 + l < tw; ++l) {
        const std::size_t i = std::size_t(py) * std::size_t(tw) + std::size_t(px0 + l);
        for (int c = 0; c < 4; ++c) result[i * 4 + std::size_t(c)] = avg[c][l];
        corner_contrast[i] = uint8_t((contrast_bits >> l) & 1u);
        grad_x[i] = du_s[l], grad_y[i] = dv_s[l];
      }
    }
  }
  // Thin features: a pixel with a discontinuity inside it whose corners agree holds
  // something the corners missed (a wire, a small object; a straight edge through a
  // pixel always separates a corner), which likely goes on into
  // the neighbours where the map may have missed it too: those are refined with every
  // zigzag point traced, and take the pixel's direction votes.
  std::vector<uint8_t> dilated(corner_contrast.size(), 0);
  std::vector<PixelMarks> votes = marks;
  for (int py = 0; py < th; ++py)
    for (int px = 0; px < tw; ++px) {
      const std::size_t i = std::size_t(py) * std::size_t(tw) + std::size_t(px);
      if (!marks[i].inner || corner_contrast[i]) continue;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int qx = px + dx, qy = py + dy;
          if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= tw || qy >= th) continue;
          const std::size_t q = std::size_t(qy) * std::size_t(tw) + std::size_t(qx);
          dilated[q] = 1;
          votes[q].votes_x = uint16_t(std::min(0xffff, votes[q].votes_x + marks[i].votes_x));
          votes[q].votes_y = uint16_t(std::min(0xffff, votes[q].votes_y + marks[i].votes_y));
        }
    }
  std::vector<RefinePixel> refine;
  for (int py = 0; py < th; ++py)
    for (int px = 0; px < tw; ++px) {
      const std::size_t i = std::size_t(py) * std::size_t(tw) + std::size_t(px);
      const PixelMarks& m = marks[i];
      if (!m.marked && !corner_contrast[i] && !dilated[i]) continue;
      RefinePixel rp{};
      rp.px = px, rp.py = py;
      // Colour changing more along x than along y: a vertical discontinuity. Equal
      // (e.g. a thin wire all corners miss): the visibility map's votes decide.
      rp.vertical = grad_x[i] > grad_y[i] || (grad_x[i] == grad_y[i] && votes[i].votes_x > votes[i].votes_y);
      rp.vis_zones = m.zones[rp.vertical ? 1 : 0] | (dilated[i] ? kAllZones : 0u);
      for (int k = 0; k < 4; ++k) {
        const Point2 o = local_corner(rp.vertical, k);
        const std::size_t ci = std::size_t(py + int(o.v)) * std::size_t(cw) + std::size_t(px + int(o.u));
        for (int c = 0; c < 4; ++c) rp.sample[k][c] = plane[c][ci];
      }
      refine.push_back(rp);
    }
  out.refined_pixels += refine.size();

  // 3. Level 2: E, F, G, H.
  ShadedPoints level2;
  for (const RefinePixel& rp : refine)
    for (int k = 0; k < 4; ++k) {
      const Point2 o = local_to_pixel(rp.vertical, kLevel2Points[std::size_t(k)]);
      level2.add(float(rect.x0 + rp.px) + o.u, float(rect.y0 + rp.py) + o.v);
    }
  shade_points<W>(ctx, cam, level2);
  for (std::size_t p = 0; p < refine.size(); ++p) {
    RefinePixel& rp = refine[p];
    for (int k = 0; k < 4; ++k) {
      const std::size_t i = 4 * p + std::size_t(k);
      rp.sample[kE + k][0] = level2.r[i], rp.sample[kE + k][1] = level2.g[i];
      rp.sample[kE + k][2] = level2.b[i], rp.sample[kE + k][3] = level2.hit[i];
    }
  }
  // Three quads of comparisons (R, G, B) for W pixels at once; each lane's 4-bit
  // mask and column case index the discontinuity tables.
  for (std::size_t p0 = 0; p0 < refine.size(); p0 += W) {
    uint32_t zones[W] = {};
    for (int c = 0; c < 3; ++c) {
      alignas(64) float s[kFixedSamples][W];
      for (int l = 0; l < W; ++l) {
        const std::size_t p = p0 + std::size_t(l) < refine.size() ? p0 + std::size_t(l) : p0;
        for (int k = 0; k < kFixedSamples; ++k) s[k][l] = refine[p].sample[k][c];
      }
      uint32_t bit[4], column[2];
      for (int k = 0; k < 4; ++k) bit[k] = movemask(contrast(V::loadu(s[k]), V::loadu(s[kE + k])));
      column[0] = movemask(contrast(V::loadu(s[kA]), V::loadu(s[kC])));
      column[1] = movemask(contrast(V::loadu(s[kB]), V::loadu(s[kD])));
      for (int l = 0; l < W; ++l) {
        const uint32_t mask = ((bit[0] >> l) & 1u) | (((bit[1] >> l) & 1u) << 1) | (((bit[2] >> l) & 1u) << 2) |
                              (((bit[3] >> l) & 1u) << 3);
        const uint32_t column_case = ((column[0] >> l) & 1u) | (((column[1] >> l) & 1u) << 1);
        zones[l] |= kDiscontinuityTables[column_case][mask];
      }
    }
    for (int l = 0; l < W && p0 + std::size_t(l) < refine.size(); ++l) {
      RefinePixel& rp = refine[p0 + std::size_t(l)];
      rp.zones = zones[l] | rp.vis_zones;
      if (rp.zones == 0) rp.zones = 1u << 4;
    }
  }

  // 4. Level 3: zigzags. state: 0 not needed, 1 traced, 2 interpolated.
  constexpr int kSlots = kMaxZigzagPoints;
  std::vector<float> zz(refine.size() * kSlots * 4, 0.0f);
  std::vector<uint8_t> state(refine.size() * kSlots, 0);
  auto zone_point = [&](const RefinePixel& rp, int z, int k, ShadedPoints& pts) {
    const Point2 o = local_to_pixel(rp.vertical, zigzag_point(z, k));
    pts.add(float(rect.x0 + rp.px) + o.u, float(rect.y0 + rp.py) + o.v);
  };
  std::vector<std::size_t> slot_of;
  auto trace_pass = [&](ShadedPoints& pts) {
    shade_points<W>(ctx, cam, pts);
    for (std::size_t i = 0; i < slot_of.size(); ++i) {
      float* v = &zz[slot_of[i] * 4];
      v[0] = pts.r[i], v[1] = pts.g[i], v[2] = pts.b[i], v[3] = pts.hit[i];
      state[slot_of[i]] = 1;
    }
  };
  {  // pass A: even points, and every point of a zone the visibility map marked
    ShadedPoints pts;
    slot_of.clear();
    for (std::size_t p = 0; p < refine.size(); ++p) {
      const RefinePixel& rp = refine[p];
      for (int z = 0; z < kZoneCount; ++z) {
        if (!((rp.zones >> z) & 1u)) continue;
        const bool all = (rp.vis_zones >> z) & 1u;
        for (int k = 0; k < kZigzagCount[std::size_t(z)]; ++k)
          if (k % 2 == 0 || all) {
            zone_point(rp, z, k, pts);
            slot_of.push_back(p * kSlots + std::size_t(zigzag_slot(z, k)));
          }
      }
    }
    trace_pass(pts);
  }
  {  // pass B: odd points between contrasting neighbours; the rest interpolated
    ShadedPoints pts;
    slot_of.clear();
    for (std::size_t p = 0; p < refine.size(); ++p) {
      const RefinePixel& rp = refine[p];
      for (int z = 0; z < kZoneCount; ++z) {
        if (!((rp.zones >> z) & 1u)) continue;
        const int count = kZigzagCount[std::size_t(z)];
        for (int k = 1; k < count; k += 2) {
          const std::size_t slot = p * kSlots + std::size_t(zigzag_slot(z, k));
          if (state[slot]) continue;
          const float* prev = &zz[(p * kSlots + std::size_t(zigzag_slot(z, k - 1))) * 4];
          const float* next = k + 1 < count ? &zz[(p * kSlots + std::size_t(zigzag_slot(z, k + 1))) * 4]
                                            : rp.sample[kZigzagEndSample[std::size_t(z)]];
          if (contrast1(prev[0], next[0]) || contrast1(prev[1], next[1]) || contrast1(prev[2], next[2]) ||
              prev[3] != next[3]) {
            zone_point(rp, z, k, pts);
            slot_of.push_back(slot);
          } else {
            float* v = &zz[slot * 4];
            for (int c = 0; c < 4; ++c) v[c] = 0.5f * (prev[c] + next[c]);
            state[slot] = 2;
          }
        }
      }
    }
    trace_pass(pts);
  }
  // Box filter: each zone by its area.
  for (std::size_t p = 0; p < refine.size(); ++p) {
    const RefinePixel& rp = refine[p];
    float acc[4] = {0, 0, 0, 0};
    for (int z = 0; z < kZoneCount; ++z) {
      float zone[4] = {0, 0, 0, 0};
      if ((rp.zones >> z) & 1u) {
        const int count = kZigzagCount[std::size_t(z)];
        for (int k = 0; k < count; ++k) {
          const float* v = &zz[(p * kSlots + std::size_t(zigzag_slot(z, k))) * 4];
          for (int c = 0; c < 4; ++c) zone[c] += v[c];
        }
        for (int c = 0; c < 4; ++c) zone[c] /= float(count);
      } else {
        for (int s = 0; s < kFixedSamples; ++s)
          for (int c = 0; c < 4; ++c) zone[c] += kZoneSampleWeights[z][s] * rp.sample[s][c];
      }
      for (int c = 0; c < 4; ++c) acc[c] += kZoneArea[std::size_t(z)] * zone[c];
    }
    float* res = &result[(std::size_t(rp.py) * std::size_t(tw) + std::size_t(rp.px)) * 4];
    for (int c = 0; c < 4; ++c) res[c] = acc[c];
  }

  // Write the tile.
  for (int py = 0; py < th; ++py)
    for (int px = 0; px < tw; ++px) {
      const float* res = &result[(std::size_t(py) * std::size_t(tw) + std::size_t(px)) * 4];
      float* dst = fb.pixel(rect.x0 + px, rect.y0 + py);
      for (int c = 0; c < 3; ++c) {
        const bool ok = std::isfinite(res[c]);
        dst[c] = ok ? res[c] : 0.0f;
        out.shading.nonfinite += ok ? 0 : 1;
      }
      dst[3] = res[3];
    }

  if (fb.aovs() != kAovNone) {
    // AOVs: one ray through each pixel centre, from the lens centre.
    const PrimaryRays<W> camera_rays(cam);
    const int n = tw * th;
    alignas(64) const float lens_centre[W] = {};
    for (int i0 = 0; i0 < n; i0 += W) {
      alignas(64) float sx[W], sy[W];
      alignas(64) uint32_t pattern[W];
      uint32_t valid_bits = 0;
      for (int l = 0; l < W; ++l) {
        const int i = i0 + l < n ? i0 + l : n - 1;
        if (i0 + l < n) valid_bits |= 1u << l;
        sx[l] = float(rect.x0 + i % tw) + 0.5f, sy[l] = float(rect.y0 + i / tw) + 0.5f;
        pattern[l] = position_seed(params.seed, sx[l], sy[l]);
      }
      const RayPacketW<W> ray = camera_rays.packet(sx, sy, lens_centre, lens_centre, vmask<W>::from_bits(valid_bits),
                                                   pattern, 0, V(cam.pixel_spread_angle));
      counters.primary_rays += uint64_t(popcount(ray.active));
      PrimaryAov<W> aov;
      radiance<W>(ctx, ray, 0, &aov);
      alignas(64) float depth[W], nx[W], ny[W], nz[W], ax[W], ay[W], az[W];
      alignas(64) int32_t prim[W];
      storeu(depth, aov.depth);
      storeu(nx, aov.normal.x), storeu(ny, aov.normal.y), storeu(nz, aov.normal.z);
      storeu(ax, aov.albedo.x), storeu(ay, aov.albedo.y), storeu(az, aov.albedo.z);
      storeu(prim, aov.primitive_id);
      for (int l = 0; l < W && i0 + l < n; ++l) {
        const int x = rect.x0 + (i0 + l) % tw, y = rect.y0 + (i0 + l) / tw;
        if (float* d = fb.depth()) d[std::size_t(y) * fb.depth_stride() + std::size_t(x)] = depth[l];
        if (float* nm = fb.normal()) {
          float* q = nm + std::size_t(y) * fb.normal_stride() + 3 * std::size_t(x);
          q[0] = nx[l], q[1] = ny[l], q[2] = nz[l];
        }
        if (float* al = fb.albedo()) {
          float* q = al + std::size_t(y) * fb.albedo_stride() + 3 * std::size_t(x);
          q[0] = ax[l], q[1] = ay[l], q[2] = az[l];
        }
        if (uint32_t* id = fb.primitive_id())
          id[std::size_t(y) * fb.primitive_id_stride() + std::size_t(x)] = uint32_t(prim[l]);
      }
    }
  }
  out.shading.primary_rays += counters.primary_rays;
  out.shading.shadow_rays += counters.shadow_rays;
  out.shading.secondary_rays += counters.secondary_rays;
  out.shading.nonfinite += counters.nonfinite;
}

template <int Native>
inline AdaptiveKernels make_adaptive_kernels(const char* name) {
  AdaptiveKernels k{};
  k.isa_name = name;
  k.tile[0] = &render_tile_adaptive<1>;
  k.visibility_fill[0] = &fill_visibility_grid<1>;
  if constexpr (Native >= 4) {
    k.tile[1] = &render_tile_adaptive<4>;
    k.tile[2] = &render_tile_adaptive<8>;
    k.visibility_fill[1] = &fill_visibility_grid<4>;
    k.visibility_fill[2] = &fill_visibility_grid<8>;
  }
  if constexpr (Native >= 8) {
    k.tile[3] = &render_tile_adaptive<16>;
    k.visibility_fill[3] = &fill_visibility_grid<16>;
  }
  return k;
}

CORAY_ISA_END
