// The adaptive anti-aliasing tile kernel for packets of W rays; the design (levels,
// zones, tables, weights, thresholds) is in adaptive_aa.h, the visibility map in
// visibility_map_impl.h. adaptive_kernels_isa.cpp instantiates it (AdaptiveTile below
// runs the steps).
//
// Per tile:
//   1. the discontinuity map (S x S sub-pixel samples, traced as id-only packets or
//      rasterized, visibility_map_impl.h);
//   2. level 1: shaded packets through the (w+1) x (h+1) pixel corners, kept as a
//      matrix (a corner serves up to four pixels); the corners of noisy pixels
//      re-shaded with more light samples; then W pixels at a time: the corners'
//      contrast and average, and the direction of the discontinuity;
//   3. level 2: packets through E, F, G, H of the pixels left, the per-channel
//      comparison quads and the table lookups (W pixels a lane each);
//   4. level 3: zigzag packets into the flagged zones, in two passes (the points to
//      trace outright, then the odd points whose neighbours contrast); the others are
//      interpolated; the box filter writes each pixel once;
//   5. level 4: pixels whose samples span far more than the tile's level, estimated
//      afresh from n x n samples.
// Shaded rays of all pixels of a level are gathered into packets of W, in tile order,
// so the image does not depend on the thread count or the tile order (a corner on a
// tile border is traced by both tiles, with the same ray and the same sample seed).
// Every shaded sample's ray cone spreads by a quarter of the pixel's angle (uniform 16
// spp's cone), so that its texture lookups blur no more than the box filter of the
// pixel's samples does: half the angle (a sample standing for a quarter of a flat
// pixel) prefiltered textures beyond the reference (aa_bench, demo at 512x384: RMSE
// 0.0205 against 0.0158 at a quarter, uniform 25 spp 0.0159; glass and room at
// 1024x768 1-3 % less error for 3-5 % more shaded rays, textures contrasting more).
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

// Shaded samples at image positions (x, y): radiance, hit (0/1), the radiance's
// light-sampling variance and the first hit's diffuse reflectance (textured) per
// channel, SoA.
struct ShadedPoints {
  std::vector<float> x, y;
  std::vector<float> r, g, b, hit;
  std::vector<float> var_r, var_g, var_b;
  std::vector<float> alb_r, alb_g, alb_b;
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
  pts.var_r.resize(n), pts.var_g.resize(n), pts.var_b.resize(n);
  pts.alb_r.resize(n), pts.alb_g.resize(n), pts.alb_b.resize(n);
  const PrimaryRays<W> camera_rays(cam);
  const V cone_spread(0.25f * cam.pixel_spread_angle);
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
    Vec3P<W> variance;
    const Vec3P<W> L = radiance<W>(ctx, ray, 0, &aov, &variance);
    alignas(64) float r[W], g[W], b[W], h[W], vr[W], vg[W], vb[W], ar[W], ag[W], ab[W];
    storeu(r, L.x), storeu(g, L.y), storeu(b, L.z), storeu(h, select(aov.hit, V(1.0f), V(0.0f)));
    storeu(vr, variance.x), storeu(vg, variance.y), storeu(vb, variance.z);
    storeu(ar, aov.albedo.x), storeu(ag, aov.albedo.y), storeu(ab, aov.albedo.z);
    auto finite_or_0 = [](float x) { return std::isfinite(x) ? x : 0.0f; };
    for (int l = 0; l < W && i0 + std::size_t(l) < n; ++l) {
      const std::size_t k = i0 + std::size_t(l);
      // Non-finite radiance would spread through the filter: such a sample counts as 0.
      pts.r[k] = finite_or_0(r[l]), pts.g[k] = finite_or_0(g[l]), pts.b[k] = finite_or_0(b[l]);
      pts.hit[k] = h[l];
      pts.var_r[k] = finite_or_0(vr[l]), pts.var_g[k] = finite_or_0(vg[l]), pts.var_b[k] = finite_or_0(vb[l]);
      pts.alb_r[k] = finite_or_0(ar[l]), pts.alb_g[k] = finite_or_0(ag[l]), pts.alb_b[k] = finite_or_0(ab[l]);
    }
  }
}

// Per channel: |a - b| > kContrastRelative * max(a, b) + kContrastAbsolute, and (noise
// aware, adaptive_aa.h) > kNoiseSigmas * sqrt(var_sum), var_sum = var a + var b.
template <int W>
CORAY_SIMD_INLINE vmask<W> contrast(const vfloat<W>& a, const vfloat<W>& b, const vfloat<W>& var_sum) {
  using namespace adaptive_aa;
  const vfloat<W> d = abs(a - b);
  return (d > madd(max(abs(a), abs(b)), vfloat<W>(kContrastRelative), vfloat<W>(kContrastAbsolute))) &
         (d > vfloat<W>(kNoiseSigmas) * sqrt(var_sum));
}

// contrast() for one sample pair; `relative` replaces kContrastRelative where a rule
// asks for a stronger contrast.
inline bool contrast1(float a, float b, float var_sum, float relative = adaptive_aa::kContrastRelative) {
  const float d = std::fabs(a - b);
  return d > relative * std::fmax(std::fabs(a), std::fabs(b)) + adaptive_aa::kContrastAbsolute &&
         d > adaptive_aa::kNoiseSigmas * std::sqrt(var_sum);
}

// A pixel past level 1: where it is, its frame, its eight fixed samples (A..H in the
// local frame: r, g, b, hit) and its flagged zones.
struct RefinePixel {
  int px, py;  // tile-relative
  bool vertical;
  float sample[adaptive_aa::kFixedSamples][4];
  float variance[adaptive_aa::kFixedSamples][3];  // of sample[k]'s r, g, b
  uint32_t zones;
  uint32_t vis_zones;
  float albedo[adaptive_aa::kFixedSamples][3];    // of the first hit (textured)
  bool texture_only;  // a colour contrast the reflectance explains (no shading one): level 2 only
  bool thin;          // holds or adjoins a thin feature: never stops at level 2
};

// Zigzag slot of point k of zone z (slots of one pixel: 5 + 5 + 5 + 5 + 10).
constexpr int zigzag_slot(int zone, int k) { return zone * 5 + k; }

}  // namespace adaptive_detail

namespace adaptive_detail {

using namespace adaptive_aa;

// One tile of an adaptive AA render, in the named steps of the header comment. The
// steps share the tile's state: the corner matrix, each pixel's level-1 estimate, the
// pixels past level 1 and their zigzag samples.
template <int W>
class AdaptiveTile {
 public:
  using V = vfloat<W>;

  AdaptiveTile(const TileJob& job)
      : rs_(*job.scene),
        cam_(*job.camera),
        fb_(*job.framebuffer),
        rect_(job.rect),
        fb_x0_(job.framebuffer_x0),
        fb_y0_(job.framebuffer_y0),
        visibility_raster_(job.visibility_raster),
        params_(one_sample(*job.params)),
        ctx_{rs_, params_, counters_},
        tile_width_(rect_.width()),
        tile_height_(rect_.height()),
        corner_width_(tile_width_ + 1),
        pixel_count_(std::size_t(tile_width_) * std::size_t(tile_height_)) {}

  // 1. The discontinuity map (S x S samples a pixel); returns its sample count.
  uint64_t map_discontinuities() {
    const int factor = params_.aa_mode == AaMode::kAdaptiveHigh ? kVisibilityFactorHigh : kVisibilityFactorNormal;
    return build_discontinuity_map<W>(rs_, cam_, visibility_raster_, rect_, factor, params_.seed, marks_);
  }

  // 2a. Level 1: the shaded corner matrix, padded by W so that W-wide loads stay inside.
  void shade_corners() {
    const int corner_height = tile_height_ + 1;
    for (int j = 0; j < corner_height; ++j)
      for (int i = 0; i < corner_width_; ++i) corners_.add(float(rect_.x0 + i), float(rect_.y0 + j));
    shade_points<W>(ctx_, cam_, corners_);
    for (std::vector<float>* c : {&corners_.r, &corners_.g, &corners_.b, &corners_.hit, &corners_.var_r,
                                  &corners_.var_g, &corners_.var_b, &corners_.alb_r, &corners_.alb_g, &corners_.alb_b})
      c->resize(c->size() + W, 0.0f);
    plane_[0] = corners_.r.data(), plane_[1] = corners_.g.data();
    plane_[2] = corners_.b.data(), plane_[3] = corners_.hit.data();
    variance_plane_[0] = corners_.var_r.data(), variance_plane_[1] = corners_.var_g.data();
    variance_plane_[2] = corners_.var_b.data();
    albedo_plane_[0] = corners_.alb_r.data(), albedo_plane_[1] = corners_.alb_g.data();
    albedo_plane_[2] = corners_.alb_b.data();
  }

  // 2b. Light samples where the noise is (adaptive_aa.h, kNoiseRelative): a pixel
  // whose corners' mean is noisier than kNoiseRelative of its value (or of
  // kNoiseLevelShare of the tile's level, if more) asks for L light
  // sample sets at its corners; each corner is re-shaded once with the largest L of
  // its pixels (its lights take L times their samples, a pattern of their own), and
  // the new sample replaces the first: a value chosen for being noisy, kept with any
  // weight, would bias the pixel (a bright sample has the larger spread).
  void resample_noisy_corners() {
    const std::size_t corner_count = std::size_t(corner_width_) * std::size_t(tile_height_ + 1);
    std::vector<uint16_t> scale(corner_count, 0);
    // The noise floor's level: kNoiseLevelShare of the tile's level (its corners' mean
    // over R, G, B), so that dark pixels, whose relative noise is large but whose error
    // is small against the image, do not take the most light samples.
    const float level = kNoiseLevelShare * tile_level();
    for (int py = 0; py < tile_height_; ++py)
      for (int px = 0; px < tile_width_; ++px) {
        const std::size_t a = std::size_t(py) * std::size_t(corner_width_) + std::size_t(px);
        const std::size_t idx[4] = {a, a + 1, a + std::size_t(corner_width_), a + std::size_t(corner_width_) + 1};
        float ratio = 0.0f;
        for (int c = 0; c < 3; ++c) {
          float value = 0.0f, var = 0.0f;
          for (std::size_t i : idx) value += plane_[c][i], var += variance_plane_[c][i];
          value *= 0.25f, var *= 1.0f / 16.0f;  // the mean's variance
          const float target = kNoiseRelative * std::max(std::fabs(value), level) + kContrastAbsolute;
          ratio = std::max(ratio, var / (target * target));
        }
        if (!(ratio > 1.0f)) continue;
        const float wanted = std::ceil(ratio);
        const uint16_t l = wanted < float(kMaxLightScale) ? uint16_t(std::max(1.0f, wanted)) : uint16_t(kMaxLightScale);
        for (std::size_t i : idx) scale[i] = std::max(scale[i], l);
      }
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < corner_count; ++i)
      if (scale[i] > 0) order.push_back(i);
    if (order.empty()) return;
    // Grouped by L, in raster order within a group. (Packets of W corners in raster
    // order at the largest L of their lanes took 11 % more light samples for no less
    // time on aa_bench's room.)
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scale[a] < scale[b]; });
    for (std::size_t g0 = 0; g0 < order.size();) {
      const uint16_t l = scale[order[g0]];
      std::size_t g1 = g0;
      ShadedPoints points;
      for (; g1 < order.size() && scale[order[g1]] == l; ++g1)
        points.add(corners_.x[order[g1]], corners_.y[order[g1]]);
      RenderParams scaled = params_;
      scaled.light_sample_scale = int(l);
      scaled.seed = hash_combine(params_.seed, 0x4c534353u);  // a pattern of its own
      const IntegratorContext ctx{rs_, scaled, counters_};
      shade_points<W>(ctx, cam_, points);
      for (std::size_t k = 0; k < points.size(); ++k) {
        const std::size_t i = order[g0 + k];
        corners_.r[i] = points.r[k], corners_.g[i] = points.g[k], corners_.b[i] = points.b[k];
        corners_.hit[i] = points.hit[k];
        corners_.var_r[i] = points.var_r[k], corners_.var_g[i] = points.var_g[k], corners_.var_b[i] = points.var_b[k];
        corners_.alb_r[i] = points.alb_r[k], corners_.alb_g[i] = points.alb_g[k], corners_.alb_b[i] = points.alb_b[k];
      }
      g0 = g1;
    }
  }

  // 2c. W pixels at a time: the average of each pixel's corners (its level-1 value),
  // whether they contrast, and the colour gradients along x and y.
  void average_corners() {
    result_.assign(pixel_count_ * 4, 0.0f);
    corner_contrast_.assign(pixel_count_, 0);
    gradient_x_.assign(pixel_count_, 0.0f);
    gradient_y_.assign(pixel_count_, 0.0f);
    for (int py = 0; py < tile_height_; ++py) {
      for (int px0 = 0; px0 < tile_width_; px0 += W) {
        const std::size_t top = std::size_t(py) * std::size_t(corner_width_) + std::size_t(px0);
        const std::size_t bottom = top + std::size_t(corner_width_);
        vmask<W> any_contrast(false), any_colour_contrast(false);
        V du(0.0f), dv(0.0f);
        alignas(64) float average[4][W];
        for (int c = 0; c < 4; ++c) {
          const V a = V::loadu(plane_[c] + top), b = V::loadu(plane_[c] + top + 1);
          const V cc = V::loadu(plane_[c] + bottom), d = V::loadu(plane_[c] + bottom + 1);
          // (A + B) + (C + D): exactly the value of a constant region.
          storeu(average[c], ((a + b) + (cc + d)) * V(0.25f));
          if (c == 3) break;
          const V lo = min(min(a, b), min(cc, d)), hi = max(max(a, b), max(cc, d));
          // The range of four corners against twice the largest corner variance.
          const float* var = variance_plane_[c];
          const V var_max = max(max(V::loadu(var + top), V::loadu(var + top + 1)),
                                max(V::loadu(var + bottom), V::loadu(var + bottom + 1)));
          any_contrast |= contrast(lo, hi, var_max + var_max);
          any_colour_contrast |= contrast(lo, hi, V(0.0f));
          du += abs(a - b) + abs(cc - d);
          dv += abs(a - cc) + abs(b - d);
        }
        alignas(64) float du_lanes[W], dv_lanes[W];
        storeu(du_lanes, du), storeu(dv_lanes, dv);
        const uint32_t contrast_bits = movemask(any_contrast), colour_bits = movemask(any_colour_contrast);
        for (int l = 0; l < W && px0 + l < tile_width_; ++l) {
          const std::size_t i = pixel_index(px0 + l, py);
          for (int c = 0; c < 4; ++c) result_[i * 4 + std::size_t(c)] = average[c][l];
          corner_contrast_[i] = ((contrast_bits >> l) & 1u) ? kCornersContrast
                                : ((colour_bits >> l) & 1u) ? kCornersWithinNoise
                                                            : kCornersAgree;
          gradient_x_[i] = du_lanes[l], gradient_y_[i] = dv_lanes[l];
        }
      }
    }
  }

  // 2d. The pixels past level 1: marked by the map, with contrasting corners, or next
  // to a thin feature. A pixel with a discontinuity inside it whose corners agree holds
  // something the corners missed (a wire, a small object; a straight edge through a
  // pixel always separates a corner), which likely goes on into the neighbours where
  // the map may have missed it too: those are refined with every zigzag point traced,
  // and take the pixel's direction votes.
  void select_pixels_to_refine() {
    auto holds_thin_feature = [&](std::size_t i) { return marks_[i].inner && corner_contrast_[i] == kCornersAgree; };
    std::vector<uint8_t> near_thin_feature(pixel_count_, 0);
    std::vector<PixelMarks> votes = marks_;
    for (int py = 0; py < tile_height_; ++py)
      for (int px = 0; px < tile_width_; ++px) {
        const std::size_t i = pixel_index(px, py);
        if (!holds_thin_feature(i)) continue;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = px + dx, qy = py + dy;
            if ((dx == 0 && dy == 0) || qx < 0 || qy < 0 || qx >= tile_width_ || qy >= tile_height_) continue;
            const std::size_t q = pixel_index(qx, qy);
            near_thin_feature[q] = 1;
            votes[q].votes_x = uint16_t(std::min(0xffff, votes[q].votes_x + marks_[i].votes_x));
            votes[q].votes_y = uint16_t(std::min(0xffff, votes[q].votes_y + marks_[i].votes_y));
          }
      }
    for (int py = 0; py < tile_height_; ++py)
      for (int px = 0; px < tile_width_; ++px) {
        const std::size_t i = pixel_index(px, py);
        const PixelMarks& m = marks_[i];
        // Corners that agree, or contrast only within their light-sampling noise (which
        // resample_noisy_corners has brought down to kNoiseRelative): the corners' mean.
        const bool geometry = m.marked || near_thin_feature[i];
        if (!geometry && corner_contrast_[i] != kCornersContrast) continue;
        RefinePixel pixel{};
        pixel.px = px, pixel.py = py;
        // Colour changing more along x than along y: a vertical discontinuity. Equal
        // (e.g. a thin wire all corners miss): the visibility map's votes decide.
        pixel.vertical = gradient_x_[i] > gradient_y_[i] ||
                         (gradient_x_[i] == gradient_y_[i] && votes[i].votes_x > votes[i].votes_y);
        pixel.vis_zones = m.zones[pixel.vertical ? 1 : 0] | (near_thin_feature[i] ? kAllZones : 0u);
        for (int k = 0; k < 4; ++k) {
          const Point2 o = local_corner(pixel.vertical, k);
          const std::size_t ci =
              std::size_t(py + int(o.v)) * std::size_t(corner_width_) + std::size_t(px + int(o.u));
          for (int c = 0; c < 4; ++c) pixel.sample[k][c] = plane_[c][ci];
          for (int c = 0; c < 3; ++c) pixel.variance[k][c] = variance_plane_[c][ci], pixel.albedo[k][c] = albedo_plane_[c][ci];
        }
        pixel.texture_only = !geometry && !shading_contrasts(pixel, 4);
        pixel.thin = near_thin_feature[i] || holds_thin_feature(i);
        if (!pixel.texture_only && corners_change_both_ways(px, py)) pixel.vis_zones = kAllZones;  // every point traced
        refine_.push_back(pixel);
      }
  }

  std::size_t refined_pixels() const { return refine_.size(); }

  // The tile's level: the mean of its level-1 corners over R, G, B.
  float tile_level() const {
    const std::size_t corner_count = std::size_t(corner_width_) * std::size_t(tile_height_ + 1);
    double sum = 0;
    for (std::size_t i = 0; i < corner_count; ++i) sum += double(plane_[0][i]) + plane_[1][i] + plane_[2][i];
    return float(sum / (3.0 * double(corner_count)));
  }

  // 3a. Level 2: E, F, G, H of every pixel left.
  void shade_level2() {
    ShadedPoints level2;
    for (const RefinePixel& pixel : refine_)
      for (int k = 0; k < 4; ++k) {
        const Point2 o = local_to_pixel(pixel.vertical, kLevel2Points[std::size_t(k)]);
        level2.add(float(rect_.x0 + pixel.px) + o.u, float(rect_.y0 + pixel.py) + o.v);
      }
    shade_points<W>(ctx_, cam_, level2);
    for (std::size_t p = 0; p < refine_.size(); ++p) {
      RefinePixel& pixel = refine_[p];
      for (int k = 0; k < 4; ++k) {
        const std::size_t i = 4 * p + std::size_t(k);
        pixel.sample[kE + k][0] = level2.r[i], pixel.sample[kE + k][1] = level2.g[i];
        pixel.sample[kE + k][2] = level2.b[i], pixel.sample[kE + k][3] = level2.hit[i];
        pixel.variance[kE + k][0] = level2.var_r[i], pixel.variance[kE + k][1] = level2.var_g[i];
        pixel.variance[kE + k][2] = level2.var_b[i];
        pixel.albedo[kE + k][0] = level2.alb_r[i], pixel.albedo[kE + k][1] = level2.alb_g[i];
        pixel.albedo[kE + k][2] = level2.alb_b[i];
      }
    }
  }

  // 3b. The zones to refine: three quads of comparisons (R, G, B) for W pixels at
  // once; each lane's 4-bit mask and column case index the discontinuity tables.
  void flag_zones() {
    const float low_contrast = kLowContrastLevels * tile_level();
    for (std::size_t p0 = 0; p0 < refine_.size(); p0 += W) {
      uint32_t zones[W] = {};
      for (int c = 0; c < 3; ++c) {
        alignas(64) float s[kFixedSamples][W], var[kFixedSamples][W];
        for (int l = 0; l < W; ++l) {
          const std::size_t p = p0 + std::size_t(l) < refine_.size() ? p0 + std::size_t(l) : p0;
          for (int k = 0; k < kFixedSamples; ++k) s[k][l] = refine_[p].sample[k][c], var[k][l] = refine_[p].variance[k][c];
        }
        auto pair = [&](int a, int b) {
          return movemask(contrast(V::loadu(s[a]), V::loadu(s[b]), V::loadu(var[a]) + V::loadu(var[b])));
        };
        uint32_t bit[4], column[2];
        for (int k = 0; k < 4; ++k) bit[k] = pair(k, kE + k);
        column[0] = pair(kA, kC);
        column[1] = pair(kB, kD);
        for (int l = 0; l < W; ++l) {
          const uint32_t mask = ((bit[0] >> l) & 1u) | (((bit[1] >> l) & 1u) << 1) | (((bit[2] >> l) & 1u) << 2) |
                                (((bit[3] >> l) & 1u) << 3);
          const uint32_t column_case = ((column[0] >> l) & 1u) | (((column[1] >> l) & 1u) << 1);
          zones[l] |= kDiscontinuityTables[column_case][mask];
        }
      }
      for (int l = 0; l < W && p0 + std::size_t(l) < refine_.size(); ++l) {
        RefinePixel& pixel = refine_[p0 + std::size_t(l)];
        // The eight samples' box filter is the pixel where their contrast is a texture's
        // that their shading does not confirm (their lookups are filtered over a
        // quarter pixel each), or low against the tile's level (kLowContrastLevels).
        if ((pixel.texture_only && !shading_contrasts(pixel, kFixedSamples)) ||
            (!pixel.thin && span_of_fixed_samples(pixel) < low_contrast)) {
          pixel.zones = 0;
          continue;
        }
        pixel.zones = zones[l] | pixel.vis_zones;
        if (pixel.zones == 0) pixel.zones = 1u << 4;  // no zone flagged: z4
      }
    }
  }

  // 4a. Level 3: the zigzag points of the flagged zones. Pass A traces the even points
  // and every point of a zone the visibility map marked; pass B the odd points between
  // contrasting neighbours; the rest are interpolated.
  void trace_zigzags() {
    zigzag_.assign(refine_.size() * kSlots * 4, 0.0f);
    zigzag_variance_.assign(refine_.size() * kSlots * 3, 0.0f);
    zigzag_state_.assign(refine_.size() * kSlots, kNotNeeded);
    {
      Pass pass;
      for (std::size_t p = 0; p < refine_.size(); ++p) {
        const RefinePixel& pixel = refine_[p];
        for (int z = 0; z < kZoneCount; ++z) {
          if (!((pixel.zones >> z) & 1u)) continue;
          const bool all = (pixel.vis_zones >> z) & 1u;
          for (int k = 0; k < kZigzagCount[std::size_t(z)]; ++k)
            if (k % 2 == 0 || all) add_zigzag_point(pass, p, z, k);
        }
      }
      trace(pass);
    }
    {
      Pass pass;
      for (std::size_t p = 0; p < refine_.size(); ++p) {
        const RefinePixel& pixel = refine_[p];
        for (int z = 0; z < kZoneCount; ++z) {
          if (!((pixel.zones >> z) & 1u)) continue;
          const int count = kZigzagCount[std::size_t(z)];
          for (int k = 1; k < count; k += 2) {
            const std::size_t slot = zigzag_slot_of(p, z, k);
            if (zigzag_state_[slot] != kNotNeeded) continue;
            const float* prev = &zigzag_[zigzag_slot_of(p, z, k - 1) * 4];
            const float* next = k + 1 < count ? &zigzag_[zigzag_slot_of(p, z, k + 1) * 4]
                                              : pixel.sample[kZigzagEndSample[std::size_t(z)]];
            const float* prev_var = &zigzag_variance_[zigzag_slot_of(p, z, k - 1) * 3];
            const float* next_var = k + 1 < count ? &zigzag_variance_[zigzag_slot_of(p, z, k + 1) * 3]
                                                  : pixel.variance[kZigzagEndSample[std::size_t(z)]];
            bool differ = prev[3] != next[3];
            for (int c = 0; c < 3 && !differ; ++c) differ = contrast1(prev[c], next[c], prev_var[c] + next_var[c]);
            if (differ) {
              add_zigzag_point(pass, p, z, k);
            } else {
              float* v = &zigzag_[slot * 4];
              for (int c = 0; c < 4; ++c) v[c] = 0.5f * (prev[c] + next[c]);
              zigzag_state_[slot] = kInterpolated;
            }
          }
        }
      }
      trace(pass);
    }
  }

  // 4b. The box filter of every refined pixel: each zone by its area.
  void box_filter_refined() {
    for (std::size_t p = 0; p < refine_.size(); ++p) {
      const RefinePixel& pixel = refine_[p];
      float acc[4] = {0, 0, 0, 0};
      for (int z = 0; z < kZoneCount; ++z) {
        float zone[4] = {0, 0, 0, 0};
        if ((pixel.zones >> z) & 1u) {
          const int count = kZigzagCount[std::size_t(z)];
          for (int k = 0; k < count; ++k) {
            const float* v = &zigzag_[zigzag_slot_of(p, z, k) * 4];
            for (int c = 0; c < 4; ++c) zone[c] += v[c];
          }
          for (int c = 0; c < 4; ++c) zone[c] /= float(count);
        } else {
          for (int s = 0; s < kFixedSamples; ++s)
            for (int c = 0; c < 4; ++c) zone[c] += kZoneSampleWeights[z][s] * pixel.sample[s][c];
        }
        for (int c = 0; c < 4; ++c) acc[c] += kZoneArea[std::size_t(z)] * zone[c];
      }
      float* res = &result_[pixel_index(pixel.px, pixel.py) * 4];
      for (int c = 0; c < 4; ++c) res[c] = acc[c];
    }
  }

  // 5. Level 4: the refined pixels whose samples span more than kHdrContrastLevels
  // times the tile's level are estimated afresh from n x n multi-jittered samples
  // (adaptive_aa.h, hdr_side).
  void supersample_hdr_pixels() {
    const float floor_level = std::max(tile_level(), kContrastAbsolute);
    std::vector<std::pair<std::size_t, int>> chosen;  // refined pixel, its n x n
    for (std::size_t p = 0; p < refine_.size(); ++p) {
      const RefinePixel& pixel = refine_[p];
      float lo[3], hi[3];
      for (int c = 0; c < 3; ++c) lo[c] = hi[c] = pixel.sample[0][c];
      auto grow = [&](const float* v) {
        for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], v[c]), hi[c] = std::max(hi[c], v[c]);
      };
      for (int k = 1; k < kFixedSamples; ++k) grow(pixel.sample[k]);
      for (int slot = 0; slot < kSlots; ++slot)
        if (zigzag_state_[p * kSlots + std::size_t(slot)] == kTraced) grow(&zigzag_[(p * kSlots + std::size_t(slot)) * 4]);
      float span = 0.0f;
      for (int c = 0; c < 3; ++c) span = std::max(span, hi[c] - lo[c]);
      const float ratio = span / floor_level;
      if (!(ratio > kHdrContrastLevels)) continue;
      const int n = hdr_side(ratio);
      chosen.emplace_back(p, n * n);
    }
    supersample(chosen, 0x4d5a4452u);
  }

  // Every pixel of the tile into the framebuffer (non-finite colour as 0).
  void write_pixels() {
    for (int py = 0; py < tile_height_; ++py)
      for (int px = 0; px < tile_width_; ++px) {
        const float* res = &result_[pixel_index(px, py) * 4];
        float* dst = fb_.pixel(rect_.x0 - fb_x0_ + px, rect_.y0 - fb_y0_ + py);
        for (int c = 0; c < 3; ++c) dst[c] = std::isfinite(res[c]) ? res[c] : 0.0f;
        dst[3] = res[3];
      }
  }

  // The AOV planes, when the framebuffer has any: one ray through each pixel centre,
  // from the lens centre.
  void write_aovs() {
    if (fb_.aovs() == kAovNone) return;
    const PrimaryRays<W> camera_rays(cam_);
    const int n = tile_width_ * tile_height_;
    alignas(64) const float lens_centre[W] = {};
    for (int i0 = 0; i0 < n; i0 += W) {
      alignas(64) float sx[W], sy[W];
      alignas(64) uint32_t pattern[W];
      uint32_t valid_bits = 0;
      for (int l = 0; l < W; ++l) {
        const int i = i0 + l < n ? i0 + l : n - 1;
        if (i0 + l < n) valid_bits |= 1u << l;
        sx[l] = float(rect_.x0 + i % tile_width_) + 0.5f, sy[l] = float(rect_.y0 + i / tile_width_) + 0.5f;
        pattern[l] = position_seed(params_.seed, sx[l], sy[l]);
      }
      const RayPacketW<W> ray = camera_rays.packet(sx, sy, lens_centre, lens_centre, vmask<W>::from_bits(valid_bits),
                                                   pattern, 0, V(cam_.pixel_spread_angle));
      counters_.primary_rays += uint64_t(popcount(ray.active));
      PrimaryAov<W> aov;
      radiance<W>(ctx_, ray, 0, &aov);
      alignas(64) float depth[W], nx[W], ny[W], nz[W], ax[W], ay[W], az[W];
      alignas(64) int32_t prim[W];
      storeu(depth, aov.depth);
      storeu(nx, aov.normal.x), storeu(ny, aov.normal.y), storeu(nz, aov.normal.z);
      storeu(ax, aov.albedo.x), storeu(ay, aov.albedo.y), storeu(az, aov.albedo.z);
      storeu(prim, aov.primitive_id);
      for (int l = 0; l < W && i0 + l < n; ++l) {
        const int x = rect_.x0 - fb_x0_ + (i0 + l) % tile_width_, y = rect_.y0 - fb_y0_ + (i0 + l) / tile_width_;
        if (float* d = fb_.depth()) d[std::size_t(y) * fb_.depth_stride() + std::size_t(x)] = depth[l];
        if (float* nm = fb_.normal()) {
          float* q = nm + std::size_t(y) * fb_.normal_stride() + 3 * std::size_t(x);
          q[0] = nx[l], q[1] = ny[l], q[2] = nz[l];
        }
        if (float* al = fb_.albedo()) {
          float* q = al + std::size_t(y) * fb_.albedo_stride() + 3 * std::size_t(x);
          q[0] = ax[l], q[1] = ay[l], q[2] = az[l];
        }
        if (uint32_t* id = fb_.primitive_id())
          id[std::size_t(y) * fb_.primitive_id_stride() + std::size_t(x)] = uint32_t(prim[l]);
      }
    }
  }

  const IntegratorCounters& counters() const { return counters_; }

 private:
  static constexpr int kSlots = kMaxZigzagPoints;
  // corner_contrast_ per pixel: the corners agree; contrast by the colour rule only
  // within their noise (kNoiseSigmas); contrast beyond it.
  enum CornerContrast : uint8_t { kCornersAgree = 0, kCornersWithinNoise = 1, kCornersContrast = 2 };
  enum ZigzagState : uint8_t { kNotNeeded = 0, kTraced = 1, kInterpolated = 2 };

  // The zigzag points one pass traces, and the slots their samples go to.
  struct Pass {
    ShadedPoints points;
    std::vector<std::size_t> slots;
  };

  // One sample of one: area lights and the environment draw sample 0 of their own sets.
  static RenderParams one_sample(RenderParams params) {
    params.samples_per_pixel = 1;
    return params;
  }

  // The largest span (max - min) over the channels of a pixel's eight fixed samples.
  static float span_of_fixed_samples(const RefinePixel& pixel) {
    float span = 0.0f;
    for (int c = 0; c < 3; ++c) {
      float lo = pixel.sample[0][c], hi = lo;
      for (int k = 1; k < kFixedSamples; ++k) lo = std::min(lo, pixel.sample[k][c]), hi = std::max(hi, pixel.sample[k][c]);
      span = std::max(span, hi - lo);
    }
    return span;
  }

  // Whether the first `count` samples of the pixel contrast in their shading, the
  // radiance over the first hit's reflectance (noise aware: its variance over the
  // reflectance squared), in some channel; also true where a sample's reflectance is
  // below kTextureMinAlbedo (a miss, a mirror, glass, a black surface: nothing to
  // divide by). False: the samples' colour contrast is the texture's alone.
  static bool shading_contrasts(const RefinePixel& pixel, int count) {
    for (int c = 0; c < 3; ++c) {
      float lo = 0.0f, hi = 0.0f, var_max = 0.0f;
      for (int k = 0; k < count; ++k) {
        const float a = pixel.albedo[k][c];
        if (!(a >= kTextureMinAlbedo)) return true;
        const float shading = pixel.sample[k][c] / a;
        lo = k == 0 ? shading : std::min(lo, shading), hi = k == 0 ? shading : std::max(hi, shading);
        var_max = std::max(var_max, pixel.variance[k][c] / (a * a));
      }
      if (contrast1(lo, hi, var_max + var_max)) return true;
    }
    return false;
  }

  // The zone tables and the zigzag's interpolation describe a discontinuity that runs
  // along one axis of the local frame: an odd point, in the other column, is
  // interpolated from its even neighbours in the first. Corners that contrast strongly
  // (kDiagonalContrastRelative) along x (A-B or C-D) and along y (A-C or B-D), in some
  // channel, have an edge that cuts a corner or runs diagonally, across the columns:
  // those pixels trace every zigzag point (a 45-degree shadow edge read 1.75 times its
  // value, half of each pixel taken from the lit column).
  bool corners_change_both_ways(int px, int py) const {
    const std::size_t a = std::size_t(py) * std::size_t(corner_width_) + std::size_t(px), b = a + 1;
    const std::size_t c = a + std::size_t(corner_width_), d = c + 1;
    bool along_x = false, along_y = false;
    for (int ch = 0; ch < 3; ++ch) {
      const float* v = plane_[ch];
      const float* var = variance_plane_[ch];
      auto strong = [&](std::size_t p, std::size_t q) {
        return contrast1(v[p], v[q], var[p] + var[q], kDiagonalContrastRelative);
      };
      along_x = along_x || strong(a, b) || strong(c, d);
      along_y = along_y || strong(a, c) || strong(b, d);
    }
    return along_x && along_y;
  }

  std::size_t pixel_index(int px, int py) const { return std::size_t(py) * std::size_t(tile_width_) + std::size_t(px); }
  static std::size_t zigzag_slot_of(std::size_t pixel, int zone, int k) {
    return pixel * kSlots + std::size_t(zigzag_slot(zone, k));
  }

  void add_zigzag_point(Pass& pass, std::size_t p, int zone, int k) const {
    const RefinePixel& pixel = refine_[p];
    const Point2 o = local_to_pixel(pixel.vertical, zigzag_point(zone, k));
    pass.points.add(float(rect_.x0 + pixel.px) + o.u, float(rect_.y0 + pixel.py) + o.v);
    pass.slots.push_back(zigzag_slot_of(p, zone, k));
  }

  // Traces `count` samples of a multi-jittered pattern (hashed from the seed, `salt`
  // and the pixel) in each (refined pixel, count) of `chosen`, and sets the pixel to
  // their mean.
  void supersample(const std::vector<std::pair<std::size_t, int>>& chosen, uint32_t salt) {
    if (chosen.empty()) return;
    ShadedPoints points;
    for (const auto& [p, count] : chosen) {
      const RefinePixel& pixel = refine_[p];
      const float x0 = float(rect_.x0 + pixel.px), y0 = float(rect_.y0 + pixel.py);
      const uint32_t pattern = hash_combine(hash_combine(params_.seed ^ salt, uint32_t(rect_.x0 + pixel.px)),
                                            uint32_t(rect_.y0 + pixel.py));
      for (int k = 0; k < count; ++k) {
        float jx, jy;
        cmj_sample(uint32_t(k), uint32_t(count), pattern, jx, jy);
        points.add(x0 + jx, y0 + jy);
      }
    }
    shade_points<W>(ctx_, cam_, points);
    std::size_t i = 0;
    for (const auto& [p, count] : chosen) {
      float* res = &result_[pixel_index(refine_[p].px, refine_[p].py) * 4];
      double acc[4] = {0, 0, 0, 0};
      for (int k = 0; k < count; ++k, ++i) {
        acc[0] += points.r[i], acc[1] += points.g[i];
        acc[2] += points.b[i], acc[3] += points.hit[i];
      }
      for (int c = 0; c < 4; ++c) res[c] = float(acc[c] / double(count));
    }
  }

  void trace(Pass& pass) {
    shade_points<W>(ctx_, cam_, pass.points);
    for (std::size_t i = 0; i < pass.slots.size(); ++i) {
      float* v = &zigzag_[pass.slots[i] * 4];
      v[0] = pass.points.r[i], v[1] = pass.points.g[i], v[2] = pass.points.b[i], v[3] = pass.points.hit[i];
      float* var = &zigzag_variance_[pass.slots[i] * 3];
      var[0] = pass.points.var_r[i], var[1] = pass.points.var_g[i], var[2] = pass.points.var_b[i];
      zigzag_state_[pass.slots[i]] = kTraced;
    }
  }

  const RenderScene& rs_;
  const CameraFrame& cam_;
  Framebuffer& fb_;
  const TileRect& rect_;       // image pixels
  const int fb_x0_, fb_y0_;    // the image pixel at the framebuffer's (0, 0)
  const VisibilityRaster* visibility_raster_;
  const RenderParams params_;
  IntegratorCounters counters_;
  const IntegratorContext ctx_;
  const int tile_width_, tile_height_, corner_width_;
  const std::size_t pixel_count_;

  std::vector<PixelMarks> marks_;              // the discontinuity map, per pixel
  ShadedPoints corners_;                       // level 1, (w + 1) x (h + 1) + W padding
  const float* plane_[4] = {};                 // corners_' r, g, b, hit
  const float* variance_plane_[3] = {};        // corners_' var_r, var_g, var_b
  const float* albedo_plane_[3] = {};          // corners_' alb_r, alb_g, alb_b
  std::vector<float> result_;                  // each pixel's RGBA: level 1, then the box filter
  std::vector<uint8_t> corner_contrast_;       // level 1: a CornerContrast per pixel
  std::vector<float> gradient_x_, gradient_y_;  // level 1: colour change along x, y
  std::vector<RefinePixel> refine_;            // the pixels past level 1
  std::vector<float> zigzag_;                  // level 3 samples, kSlots a pixel, RGBA
  std::vector<float> zigzag_variance_;         // the traced ones' r, g, b variances
  std::vector<uint8_t> zigzag_state_;          // a ZigzagState per slot
};

}  // namespace adaptive_detail

template <int W>
inline void render_tile_adaptive(const TileJob& job, AdaptiveTileCounters& out) {
  adaptive_detail::AdaptiveTile<W> tile(job);
  out.visibility_rays += tile.map_discontinuities();
  tile.shade_corners();
  tile.resample_noisy_corners();
  tile.average_corners();
  tile.select_pixels_to_refine();
  out.refined_pixels += tile.refined_pixels();
  tile.shade_level2();
  tile.flag_zones();
  tile.trace_zigzags();
  tile.box_filter_refined();
  tile.supersample_hdr_pixels();
  tile.write_pixels();
  tile.write_aovs();
  out.shading.primary_rays += tile.counters().primary_rays;
  out.shading.shadow_rays += tile.counters().shadow_rays;
  out.shading.secondary_rays += tile.counters().secondary_rays;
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
