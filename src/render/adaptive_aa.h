// Adaptive anti-aliasing: the fixed design of the three refinement levels (sample
// positions, zones, discontinuity tables, box-filter weights, thresholds). Plain
// constexpr data shared by every ISA's kernel (adaptive_kernels_impl.h) and by the
// tests, which check the tables against the rules written here.
//
// Per 64x64 tile:
//   visibility map  kVisibilityFactor{Normal,High} x that many id-only rays per pixel
//                   (plus a one-sample ring round the tile); neighbouring samples that
//                   see different objects, strongly different normals or depths mark
//                   the pixels they touch, the zones their midpoint lies in, and vote
//                   for the edge's direction (visibility_map_impl.h).
//   level 1         rays through the pixel corners, a (w+1) x (h+1) matrix shared by
//                   neighbouring pixels; corners of pixels whose mean is noisy are
//                   re-shaded with more light samples (kNoiseRelative). A pixel with
//                   no mark and no corner contrast beyond the noise is the corners'
//                   average; one whose contrast is its texture's alone stops at
//                   level 2 (kTextureMinAlbedo). Otherwise the corner differences decide
//                   the direction: a discontinuity whose colour changes along x
//                   ("vertical") is handled in a frame rotated by 90 degrees, so one
//                   code path, written for a horizontal discontinuity (colour changing
//                   along v), serves both.
//   level 2         rays through E, F, G, H, the centres of the pixel's quadrants in
//                   the local frame. Per channel (R, G, B) one quad of comparisons
//                   (A-E, B-F, C-G, D-H) gives a 4-bit mask; the mask indexes the
//                   discontinuity table of the pixel's column case (does A-C, does
//                   B-D contrast in that channel), giving zone flags z0..z4; the three
//                   channels' flags are OR-ed, with the zones the visibility map marked.
//   level 3         one zigzag packet into each flagged zone: points 1/20 pixel apart
//                   along v (the high gradient), alternating between two columns.
//                   Even points are traced; an odd point is traced where its zone was
//                   marked by the visibility map (geometry may be thinner than 1/10
//                   pixel), in a pixel whose corners contrast strongly along both
//                   axes (kDiagonalContrastRelative: every zone then), or where its
//                   two neighbours contrast, else interpolated as their mean. The box
//                   filter then writes the pixel at once: each zone weighs its area, a flagged zone by the mean of its points, an
//                   unflagged one by its fixed level-1/2 samples (kZoneSampleWeights).
//   level 4         a refined pixel whose traced samples span more than
//                   kHdrContrastLevels times the tile's level (a sharp highlight, an
//                   emitter's edge) is estimated afresh from n x n multi-jittered
//                   samples (hdr_side).
//
// Local frame: (u, v) in [0, 1]^2, u to the right, v downwards for a horizontal
// discontinuity (identity); for a vertical one the frame is the pixel turned by 90
// degrees: x = 1 - v, y = u (so the colour change along x becomes one along v).
//
//   v=0   A +----------+----------+ B        zones (local frame):
//           |   z0  E  |  F  z1   |            z0 = [0, .5] x [0, .25]   area 1/8
//   v=.25   +----------+----------+            z1 = [.5, 1] x [0, .25]   area 1/8
//           |          z4         |            z4 = [0, 1] x [.25, .75]  area 1/2
//   v=.75   +----------+----------+            z2 = [0, .5] x [.75, 1]   area 1/8
//           |   z2  G  |  H  z3   |            z3 = [.5, 1] x [.75, 1]   area 1/8
//   v=1   C +----------+----------+ D        E(.25,.25) F(.75,.25) G(.25,.75) H(.75,.75)
//
// Discontinuity tables: on the left column the transitions A->E (bit 0: z0), E->G
// (inferred: z4) and G->C (bit 2: z2) must add up to A->C: the middle transition is
// inferred by parity, m = b0 ^ b2 ^ contrast(A, C); likewise on the right with bits
// 1, 3 and contrast(B, D). A mask with no bit and no column contrast (a pixel marked
// only by the visibility map) flags nothing here: the visibility map's zones cover it,
// and a pixel left with no zone at all gets z4.
#pragma once
#include <array>
#include <cstdint>

namespace coray::adaptive_aa {

// Visibility samples per pixel along each axis: normal and high quality.
inline constexpr int kVisibilityFactorNormal = 4;
inline constexpr int kVisibilityFactorHigh = 6;

// Colour contrast of two samples, per channel: |a - b| > kContrastRelative * max(a, b)
// + kContrastAbsolute (cd/m^2). Relative, because the framebuffer is in physical units
// of any scale; the absolute floor only keeps 0 and 1e-20 from counting as an edge.
inline constexpr float kContrastRelative = 0.1f;
inline constexpr float kContrastAbsolute = 1.0e-6f;
// A pixel whose corners contrast along both axes by more than this share of the
// brighter one (plus kContrastAbsolute), in some channel, has an edge across the
// zigzag's two columns (a corner cut, a diagonal): it traces all its zigzag points in
// all five zones instead of interpolating the odd ones (30 rays). Stricter than
// kContrastRelative so that sampling noise (area lights, glossy lobes), which rarely
// reaches it along both axes, does not pay for it: measured on aa_bench's scenes, 0.1
// cost the car, glass and room 24-39% more shaded rays for no change in error, 0.3
// 11-14% (the demo, with its textured and mirrored edges: 0.0333 -> 0.0228 RMSE).
inline constexpr float kDiagonalContrastRelative = 0.3f;
// Noise-aware contrast: every shaded sample carries the light-sampling variance of its
// value (per channel, estimated from its area-light and environment samples); two
// samples contrast only where their difference also exceeds kNoiseSigmas standard
// deviations of it, sqrt(var a + var b).
inline constexpr float kNoiseSigmas = 5.0f;
// Light samples where the noise is, not pixel samples: right after level 1, a pixel
// whose corners' mean has a light-sampling variance above (kNoiseRelative max(value,
// kNoiseLevelShare level) + kContrastAbsolute)^2 in some channel (level: the tile's,
// the mean of its corners over R, G, B), ratio times that, asks for L = min(
// kMaxLightScale, ceil(ratio)) light sample sets at its corners. Each corner is
// re-shaded once, at the same image position, with the largest L of its pixels (every
// sampled light and the environment take L times their samples there, a pattern of
// their own), and the new sample replaces the first: the corner mean's variance falls
// by L, to the target. (Kept with any weight, the first sample would bias the pixel:
// it is replaced because it looked noisy, and a bright sample has the larger spread.) A pixel whose corners then
// contrast only within their noise is not refined at all (no zigzag for an edge that
// is not there): its corners' mean is the pixel. Penumbrae and glossy reflections of
// area lights so get adaptive shadow sampling, and a shaded ray a pixel.
// 0.03: on a plane under a rectangle light of 4 samples (render_adaptive_aa_test) 0.1 /
// 0.05 / 0.03 gave RMSE 0.265 / 0.210 / 0.085 at 1.03 / 1.70 / 2.05 shaded rays a
// pixel (uniform 4 spp: 0.090); on aa_bench's car, glass and room, whose error is
// edges and texture, the same shaded rays within 11 % and errors within 3 %, the
// light samples rising from 102 to 154 a pixel (glass). The level floor at 0.5 took
// that to 140 (1.0: 128, but the plane's RMSE 0.095, above uniform 4's).
inline constexpr float kNoiseRelative = 0.03f;
inline constexpr float kNoiseLevelShare = 0.5f;
inline constexpr int kMaxLightScale = 24;
// Texture contrast: a pixel not marked by the visibility map whose corners contrast in
// colour but not in shading (the radiance over the first hit's diffuse reflectance,
// noise aware, where that reflectance is at least kTextureMinAlbedo in every channel
// at every corner; mirrors, glass and misses never pass) is refined to level 2 only
// and is the box filter of its eight samples, whose texture lookups are each filtered
// over about a quarter pixel, unless the eight samples' shading contrasts too (a
// shadow or highlight edge inside it): then its zones are flagged as for any edge.
inline constexpr float kTextureMinAlbedo = 0.02f;
// Low contrast against the tile: a refined pixel whose eight samples (corners and
// quadrant centres) span less than kLowContrastLevels times the tile's level in every
// channel stops at level 2, the box filter of its eight samples, whatever its
// discontinuity (an edge between two dim surfaces, a shadow edge in a dark corner),
// unless it holds or adjoins a thin feature (those trace every zigzag point). Where the
// eight samples see what the pixel holds, its error is a share of their span, under
// half the tile's level (measured, not bounded: test_low_contrast_edges_stop_at_level_2
// against uniform 4 spp); what a frame's error is made
// of is its bright edges (the top 0.1 % of the pixels held 83-89 % of the glass and
// room scenes' squared error), which keep the zigzag or level 4. Measured on aa_bench
// (seed scenes at 1024x768, level 4 at 256 levels and the cones at half the pixel's
// angle, as then): 0.3 / 0.5 / 0.75 / 1.0 took the glass scene from 4.84 to
// 4.34 / 4.15 / 4.06 / 3.88 shaded rays a pixel at RMSE 0.01404 -> 0.01408 / 0.01407 /
// 0.01444 / 0.01470 (clamped at 10 levels: 0.01312 -> 0.01316 at 0.5), the room from
// 3.88 to 3.54 at 0.5 (0.02105 -> 0.02114), the car from 2.02 to 1.79.
inline constexpr float kLowContrastLevels = 0.5f;
// Level 4, high-dynamic-range pixels: a refined pixel whose traced samples differ, in
// some channel, by more than kHdrContrastLevels times the tile's level (the mean of
// its level-1 corners over the three channels) is estimated afresh from n x n samples
// of a correlated multi-jittered pattern over the pixel (a plain box-filter estimate,
// which converges to the box-filtered pixel as n grows), with
// n = clamp(ceil(sqrt(ratio / kHdrSideRatio)), kHdrMinSide, kHdrMaxSide). The zigzag's
// error along an edge is a fixed share of the contrast (its points lie 1/20 pixel
// apart, in two columns): against a highlight or an emitter thousands of times the
// image's level (the car's chrome under its spots, the room's sky through the window
// frame) that one pixel outweighs the rest of the image. 8 levels: measured on
// aa_bench (the seed scenes at their 1024x768, with kLowContrastLevels and the cones
// then at half the pixel's angle), 256 / 32 / 16 / 8 / 4 gave the glass
// RMSE 0.01407 / 0.01320 / 0.01303 / 0.01286 / 0.01282 at 4.15 / 4.19 / 4.21 / 4.27 /
// 4.57 shaded rays a pixel, the demo 0.0234 / 0.0222 / 0.0216 / 0.0205 / 0.0199, the
// edge scene 0.00434 -> 0.00319 at 8 (1.75 -> 1.98 rays): the bright edges that carry
// most of a frame's squared error (the window's sky against its frame: 23 levels)
// integrate better from 64 jittered samples than from the zigzag's two columns. (With
// at most 4 x 4 samples, 32 levels had raised the room's error by 5 %.)
inline constexpr float kHdrContrastLevels = 8.0f;
inline constexpr float kHdrSideRatio = 8.0f;
inline constexpr int kHdrMinSide = 8;
inline constexpr int kHdrMaxSide = 16;

constexpr int hdr_side(float ratio) {
  if (!(ratio > 0.0f)) return kHdrMinSide;
  const float q = ratio / kHdrSideRatio;
  // ceil(sqrt(q)) by integer search (constexpr; q below 256 is all that matters).
  int n = 1;
  while (n < kHdrMaxSide && float(n) * float(n) < q) ++n;
  return n < kHdrMinSide ? kHdrMinSide : n;
}

// Visibility discontinuity between two samples of the same object (different
// triangles): normals more than kNormalAngle apart (cosine below this) or depths
// differing by more than kDepthRelative of the nearer one.
inline constexpr float kNormalCosine = 0.8191520f;  // cos(35 degrees)
inline constexpr float kDepthRelative = 0.1f;

inline constexpr int kZoneCount = 5;
inline constexpr uint32_t kAllZones = (1u << kZoneCount) - 1u;

struct Point2 {
  float u, v;
};

// Level 2 samples E, F, G, H in the local frame (quadrant centres).
inline constexpr std::array<Point2, 4> kLevel2Points = {{{0.25f, 0.25f}, {0.75f, 0.25f}, {0.25f, 0.75f}, {0.75f, 0.75f}}};

// Zone rectangles [u0, u1] x [v0, v1] in the local frame, and their areas.
struct ZoneRect {
  float u0, v0, u1, v1;
};
inline constexpr std::array<ZoneRect, kZoneCount> kZones = {{{0.0f, 0.0f, 0.5f, 0.25f},
                                                            {0.5f, 0.0f, 1.0f, 0.25f},
                                                            {0.0f, 0.75f, 0.5f, 1.0f},
                                                            {0.5f, 0.75f, 1.0f, 1.0f},
                                                            {0.0f, 0.25f, 1.0f, 0.75f}}};
inline constexpr std::array<float, kZoneCount> kZoneArea = {0.125f, 0.125f, 0.125f, 0.125f, 0.5f};

// Zigzag points of each zone: 1/20 pixel apart along v, alternating between the two
// quarter columns of the zone. z0..z3 have 5 points (v extent 1/4), z4 has 10.
inline constexpr float kZigzagStep = 0.05f;
inline constexpr std::array<int, kZoneCount> kZigzagCount = {5, 5, 5, 5, 10};
inline constexpr int kMaxZigzagCount = 10;
inline constexpr int kMaxZigzagPoints = 30;  // all five zones

constexpr Point2 zigzag_point(int zone, int k) {
  const ZoneRect& z = kZones[std::size_t(zone)];
  const float du = 0.25f * (z.u1 - z.u0);
  const float u = (k % 2 == 0) ? z.u0 + du : z.u1 - du;
  // z2 and z3 run upwards from the bottom edge (the mirror images of z0 and z1).
  const float v = (zone == 2 || zone == 3) ? z.v1 - 0.025f - kZigzagStep * float(k)
                                           : z.v0 + 0.025f + kZigzagStep * float(k);
  // z0 and z2 start in the left column; z1 and z3 in the right (mirror images).
  const float uu = (zone == 1 || zone == 3) ? z.u0 + z.u1 - u : u;
  return {uu, v};
}

// The known level-2 sample that closes a zone's zigzag after its last point (an odd
// last point interpolates between its predecessor and this one): z4's last point
// (.75, .725) lies next to H. -1: the zone has an odd count and ends on a traced point.
inline constexpr std::array<int, kZoneCount> kZigzagEndSample = {-1, -1, -1, -1, 7};

// Samples of a pixel, as indices into its sample vector: A B C D (corners in the
// local frame), E F G H (level 2).
enum SampleIndex : int { kA = 0, kB, kC, kD, kE, kF, kG, kH, kFixedSamples };

// An unflagged zone's value: the mean of its corner and its quadrant centre (z0..z3),
// the mean of E..H (z4).
inline constexpr float kZoneSampleWeights[kZoneCount][kFixedSamples] = {
    {0.5f, 0, 0, 0, 0.5f, 0, 0, 0},
    {0, 0.5f, 0, 0, 0, 0.5f, 0, 0},
    {0, 0, 0.5f, 0, 0, 0, 0.5f, 0},
    {0, 0, 0, 0.5f, 0, 0, 0, 0.5f},
    {0, 0, 0, 0, 0.25f, 0.25f, 0.25f, 0.25f}};

// Zone flags from one channel's level-2 mask (bit i: sample i of A..D contrasts with
// its quadrant centre E..H) and column case (bit 0: A-C contrasts, bit 1: B-D).
constexpr uint32_t discontinuity_zones(uint32_t mask, uint32_t column_case) {
  const uint32_t b0 = mask & 1u, b1 = (mask >> 1) & 1u, b2 = (mask >> 2) & 1u, b3 = (mask >> 3) & 1u;
  const uint32_t left = column_case & 1u, right = (column_case >> 1) & 1u;
  uint32_t zones = (b0 << 0) | (b1 << 1) | (b2 << 2) | (b3 << 3);
  if ((b0 ^ b2 ^ left) | (b1 ^ b3 ^ right)) zones |= 1u << 4;
  return zones;
}

using DiscontinuityTable = std::array<uint8_t, 16>;

constexpr std::array<DiscontinuityTable, 4> make_discontinuity_tables() {
  std::array<DiscontinuityTable, 4> tables{};
  for (uint32_t c = 0; c < 4; ++c)
    for (uint32_t m = 0; m < 16; ++m) tables[c][m] = uint8_t(discontinuity_zones(m, c));
  return tables;
}

// tables[column case][level-2 mask] -> zone flags, built at compile time.
inline constexpr std::array<DiscontinuityTable, 4> kDiscontinuityTables = make_discontinuity_tables();

// The zones (bit set) whose closed rectangle contains the local point (u, v).
constexpr uint32_t zones_containing(float u, float v) {
  uint32_t zones = 0;
  for (int z = 0; z < kZoneCount; ++z) {
    const ZoneRect& r = kZones[std::size_t(z)];
    if (u >= r.u0 && u <= r.u1 && v >= r.v0 && v <= r.v1) zones |= 1u << z;
  }
  return zones;
}

// Local frame of a pixel -> offset inside the pixel (x right, y down, [0, 1]^2).
// vertical: the frame turned by 90 degrees (x = 1 - v, y = u).
constexpr Point2 local_to_pixel(bool vertical, Point2 p) { return vertical ? Point2{1.0f - p.v, p.u} : p; }
// Its inverse.
constexpr Point2 pixel_to_local(bool vertical, Point2 q) { return vertical ? Point2{q.v, 1.0f - q.u} : q; }

// Corner c (A, B, C, D of the local frame) of a pixel as offsets (dx, dy) in {0, 1}.
constexpr Point2 local_corner(bool vertical, int c) {
  return local_to_pixel(vertical, Point2{float(c & 1), float(c >> 1)});
}

}  // namespace coray::adaptive_aa
