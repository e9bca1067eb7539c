// Adaptive anti-aliasing (src/render/adaptive_aa.h, adaptive_kernels_impl.h), for
// every ISA and packet width the CPU runs: the tables follow their stated rules; a
// flat region costs about one ray per pixel and equals the centre sample exactly;
// edges (a black/white half-plane at an angle, a lit sphere with its shadow) come
// within a stated error of a 256-spp reference, far closer than 1 spp; wires 0.1
// pixel wide are caught where centre sampling misses them; a horizontal and a
// vertical edge give the same image up to the 90-degree rotation; an edge of low
// contrast against the tile stops at level 2 within uniform 4's error; the image is the
// same at any thread count; the stats report the rays per pixel. No timing.
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "render/adaptive_aa.h"
#include "isa_kernel_lookup.h"
#include "render/adaptive_kernels.h"
#include "render/render_kernels.h"
#include "simd/cpu_isa.h"
#include "render_fixtures.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "test_util.h"

using namespace coray_test;
namespace aa = coray::adaptive_aa;

namespace {

constexpr float kPi = 3.14159265358979f;

struct IsaWidth {
  const char* isa;
  int width;
};

// Every (ISA, packet width) this CPU runs.
std::vector<IsaWidth> all_kernels() {
  std::vector<IsaWidth> out;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const AdaptiveKernels* k = family_kernels(isa, &IsaKernels::adaptive);
    if (!k) continue;
    const int widths[4] = {1, 4, 8, 16};
    for (int i = 0; i < 4; ++i)
      if (k->tile[i]) out.push_back({isa, widths[i]});
  }
  return out;
}

// A quad in the plane z = 0 facing +z: from the line through (cx, cy) at angle
// `degrees`, `width` to its left, 2 * length long.
MeshSpec strip(float cx, float cy, float degrees, float width, float length = 10.0f) {
  const float a = degrees * kPi / 180.0f;
  const float t[2] = {std::cos(a), std::sin(a)}, n[2] = {-std::sin(a), std::cos(a)};
  MeshSpec m;
  const float p[4][2] = {{cx - length * t[0], cy - length * t[1]},
                         {cx + length * t[0], cy + length * t[1]},
                         {cx + length * t[0] + width * n[0], cy + length * t[1] + width * n[1]},
                         {cx - length * t[0] + width * n[0], cy - length * t[1] + width * n[1]}};
  for (const auto& q : p) m.positions.insert(m.positions.end(), {q[0], q[1], 0.0f});
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// White (ambient-lit, radiance 1) geometry on black.
TestScene white_on_black(const std::vector<MeshSpec>& parts) {
  TestScene s;
  s.rs.materials = {default_material(), lambert(1.0f)};
  for (const MeshSpec& m : parts) s.add(m, 1);
  s.commit();
  return s;
}

// A sphere of material `ball` (radius r, centre at, smooth normals) on a floor of
// material `floor` under an omni light at `light`.
struct SphereOnFloor {
  MaterialParams floor, ball;
  float r;
  float at[3];
  int segments, rings;
  float light[3];
  float intensity;
};
TestScene sphere_on_floor(const SphereOnFloor& d) {
  TestScene s;
  s.rs.materials = {default_material(), d.floor, d.ball};
  s.add(quad_z(5.0f), 1);
  s.add(sphere(d.r, d.segments, d.rings), 2, d.at);
  LightParams omni;
  for (int a = 0; a < 3; ++a) omni.position[a] = d.light[a];
  omni.intensity = d.intensity;
  s.rs.lights = {omni};
  s.commit();
  return s;
}

// A Phong sphere on a floor under an omni light: silhouette, shading and a shadow edge.
TestScene lit_scene() {
  MaterialParams shiny = lambert(0.6f);
  shiny.specular[0] = shiny.specular[1] = shiny.specular[2] = 0.3f;
  shiny.exponent = 30.0f;
  return sphere_on_floor({lambert(0.7f), shiny, 0.35f, {0.1f, 0.05f, 0.35f}, 48, 24, {1.5f, 1.0f, 2.5f}, 20.0f});
}

struct Rendered {
  Framebuffer fb;
  RenderStats stats;
};

Rendered render(const TestScene& s, const CameraParams& cam, int w, int h, AaMode mode, int spp = 1,
                const char* isa = nullptr, int width = 0, int threads = 2, float ambient = 1.0f) {
  Rendered r{Framebuffer(w, h), {}};
  RenderParams params;
  params.aa_mode = mode;
  params.samples_per_pixel = spp;
  params.seed = 3;
  params.ambient[0] = params.ambient[1] = params.ambient[2] = ambient;
  RenderOptions options;
  options.kernels = isa_kernels_named(isa);
  options.packet_width = width;
  tbb::task_arena arena(threads);
  arena.execute([&] { r.stats = render_frame(s.rs, cam, params, r.fb, options); });
  return r;
}

struct ImageError {
  double rmse = 0, max = 0;
};

ImageError error_against(const Framebuffer& a, const Framebuffer& ref) {
  ImageError e;
  double sum = 0;
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = double(a.pixel(x, y)[c]) - double(ref.pixel(x, y)[c]);
        sum += d * d;
        e.max = std::max(e.max, std::fabs(d));
      }
  e.rmse = std::sqrt(sum / (3.0 * a.width() * a.height()));
  return e;
}

// The error of uniform `spp` spp (no ambient) against ref, n x n.
ImageError uniform_error(const TestScene& s, const CameraParams& cam, int n, int spp, const Framebuffer& ref) {
  return error_against(render(s, cam, n, n, AaMode::kUniform, spp, nullptr, 0, 2, 0.0f).fb, ref);
}

double rays_per_pixel(const Rendered& r) { return double(r.stats.primary_rays) / (r.fb.width() * r.fb.height()); }

// ---- The tables ---------------------------------------------------------------------

void test_tables_follow_their_rules(void**) {
  // Zones tile the pixel: areas sum to 1; each zigzag point lies in its zone, 1/20
  // pixel apart along v, alternating columns.
  float area = 0;
  for (int z = 0; z < aa::kZoneCount; ++z) {
    const aa::ZoneRect& r = aa::kZones[std::size_t(z)];
    assert_true(std::fabs((r.u1 - r.u0) * (r.v1 - r.v0) - aa::kZoneArea[std::size_t(z)]) < 1e-6f);
    area += aa::kZoneArea[std::size_t(z)];
    float weights = 0;
    for (int s = 0; s < aa::kFixedSamples; ++s) weights += aa::kZoneSampleWeights[z][s];
    assert_true(std::fabs(weights - 1.0f) < 1e-6f);
    for (int k = 0; k < aa::kZigzagCount[std::size_t(z)]; ++k) {
      const aa::Point2 p = aa::zigzag_point(z, k);
      assert_true(p.u > r.u0 && p.u < r.u1 && p.v > r.v0 && p.v < r.v1);
      if (k > 0) {
        const aa::Point2 q = aa::zigzag_point(z, k - 1);
        assert_true(std::fabs(std::fabs(p.v - q.v) - 1.0f / 20.0f) < 1e-6f);
        assert_true(p.u != q.u);
      }
    }
  }
  assert_true(std::fabs(area - 1.0f) < 1e-6f);
  // The table: bit i flags zone i; z4 by the parity of each column's transitions.
  for (uint32_t c = 0; c < 4; ++c)
    for (uint32_t m = 0; m < 16; ++m) {
      const uint32_t z = aa::kDiscontinuityTables[c][m];
      assert_int_equal(z & 0xfu, m);
      const uint32_t left_mid = (m & 1u) ^ ((m >> 2) & 1u) ^ (c & 1u);
      const uint32_t right_mid = ((m >> 1) & 1u) ^ ((m >> 3) & 1u) ^ ((c >> 1) & 1u);
      assert_int_equal((z >> 4) & 1u, left_mid | right_mid);
    }
  // No contrast anywhere: no zone (the visibility map's zones decide).
  assert_int_equal(aa::kDiscontinuityTables[0][0], 0);
  // A horizontal edge through the middle: both columns contrast, no quadrant does.
  assert_int_equal(aa::kDiscontinuityTables[3][0], 1u << 4);
  // The rotated frame is a rotation (det +1) and inverts.
  const aa::Point2 a = aa::local_to_pixel(true, {0.2f, 0.1f});
  const aa::Point2 b = aa::pixel_to_local(true, a);
  assert_true(std::fabs(b.u - 0.2f) < 1e-6f && std::fabs(b.v - 0.1f) < 1e-6f);
  assert_true(std::fabs(a.u - 0.9f) < 1e-6f && std::fabs(a.v - 0.2f) < 1e-6f);
}

// ---- Flat regions ---------------------------------------------------------------------

// A constant region: about 1 ray per pixel (the shared corners), no refinement, and
// exactly the centre sample's value. A smoothly lit plane: no refinement either, and
// close to the reference.
void test_flat_region_costs_one_ray(void**) {
  const TestScene s = white_on_black({quad_z(5.0f)});
  const CameraParams cam = camera_looking_down(2.0f, 40.0f);
  const int w = 100, h = 70;  // tiles 64x64, 36x64, 64x6, 36x6
  const Rendered off = render(s, cam, w, h, AaMode::kOff);
  const double corners = 65.0 * 65 + 37.0 * 65 + 65.0 * 7 + 37.0 * 7;
  for (const IsaWidth& k : all_kernels()) {
    for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
      const Rendered r = render(s, cam, w, h, mode, 1, k.isa, k.width);
      for (int y = 0; y < h; ++y)
        assert_memory_equal(r.fb.rgba_row(y), off.fb.rgba_row(y), sizeof(float) * 4 * std::size_t(w));
      assert_int_equal(r.stats.refined_pixels, 0);
      assert_int_equal(r.stats.primary_rays, uint64_t(corners));
      const int S = mode == AaMode::kAdaptive ? 4 : 6;
      const uint64_t vis = uint64_t((64 * S + 2) * (64 * S + 2) + (36 * S + 2) * (64 * S + 2) +
                                    (64 * S + 2) * (6 * S + 2) + (36 * S + 2) * (6 * S + 2));
      assert_int_equal(r.stats.visibility_rays, vis);
    }
  }
  std::printf("flat region: %.4f shaded rays per pixel\n", corners / (w * h));

  TestScene lit;
  lit.rs.materials = {default_material(), lambert(0.7f)};
  lit.add(quad_z(5.0f), 1);
  LightParams omni;
  omni.position[0] = 0.3f, omni.position[1] = 0.2f, omni.position[2] = 3.0f;
  omni.intensity = 30.0f;
  lit.rs.lights = {omni};
  lit.commit();
  const Rendered ref = render(lit, cam, 64, 64, AaMode::kUniform, 256, nullptr, 0, 2, 0.0f);
  const Rendered r = render(lit, cam, 64, 64, AaMode::kAdaptive, 1, nullptr, 0, 2, 0.0f);
  assert_int_equal(r.stats.refined_pixels, 0);
  const ImageError e = error_against(r.fb, ref.fb);
  double mean = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) mean += ref.fb.pixel(x, y)[1] / (64.0 * 64.0);
  std::printf("lit plane: rmse %.2e (relative %.2e), max %.2e\n", e.rmse, e.rmse / mean, e.max);
  assert_true(e.rmse < 1e-3 * mean);
}

// ---- Edges ------------------------------------------------------------------------------

// max_rays: shaded rays per pixel (scene-dependent: the share of edge pixels).
void check_edge_scene(const char* name, const TestScene& s, const CameraParams& cam, float ambient,
                      double max_rmse, double max_ratio, double max_rays) {
  const int n = 64;
  const Rendered ref = render(s, cam, n, n, AaMode::kUniform, 256, nullptr, 0, 2, ambient);
  const Rendered one = render(s, cam, n, n, AaMode::kOff, 1, nullptr, 0, 2, ambient);
  const ImageError e1 = error_against(one.fb, ref.fb);
  for (const IsaWidth& k : all_kernels())
    for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
      const Rendered r = render(s, cam, n, n, mode, 1, k.isa, k.width, 2, ambient);
      const ImageError e = error_against(r.fb, ref.fb);
      std::printf("%s %s W=%d %s: rmse %.4f max %.4f (1 spp: rmse %.4f max %.4f), %.3f shaded + %.1f map samples/px, "
                  "%.1f%% refined\n",
                  name, k.isa, k.width, aa_mode_name(mode), e.rmse, e.max, e1.rmse, e1.max, rays_per_pixel(r),
                  double(r.stats.visibility_rays) / (n * n), 100.0 * double(r.stats.refined_pixels) / (n * n));
      assert_true(e.rmse < max_rmse);
      assert_true(e.rmse < max_ratio * e1.rmse);
      assert_true(rays_per_pixel(r) < max_rays);
    }
}

void test_half_plane_edge(void**) {
  // The edge at 20 degrees through the image centre: radiance 1 on one side, 0 on the other.
  const TestScene s = white_on_black({strip(0.013f, -0.007f, 20.0f, 20.0f)});
  check_edge_scene("half-plane", s, camera_looking_down(2.0f, 40.0f), 1.0f, 0.02, 0.25, 2.0);
}

void test_lit_scene_edges(void**) {
  const TestScene s = lit_scene();
  CameraParams cam;
  cam.position[0] = 0.0f, cam.position[1] = -2.0f, cam.position[2] = 1.6f;
  cam.look_at[0] = 0.0f, cam.look_at[1] = 0.0f, cam.look_at[2] = 0.3f;
  cam.up[0] = 0.0f, cam.up[1] = 0.0f, cam.up[2] = 1.0f;
  cam.vertical_fov_degrees = 40.0f;
  check_edge_scene("lit sphere", s, cam, 0.0f, 0.01, 0.4, 6.0);
}

// A hard shadow edge on a Lambert wall (z = 0) from an omni light at (2, 2, 2) and a
// blocker at z = 1 out of the camera's view, whose edge through (1, 1, 1) at `degrees`
// casts a straight edge through the wall's origin at the same angle. At 135 degrees it
// runs along the image diagonal, through pixel corners: the zone tables, written for a
// discontinuity along one axis of the pixel, valued half of each such pixel by samples
// on the lit side (1.75 times the reference) until pixels whose corners change along
// both axes traced every zigzag point.
TestScene shadow_edge_scene(float degrees) {
  TestScene s;
  s.rs.materials = {default_material(), lambert(0.8f)};
  s.add(quad_z(5.0f), 1);
  const float a = degrees * kPi / 180.0f;
  const float d[2] = {std::cos(a), std::sin(a)};
  float n[2] = {-d[1], d[0]};
  if (n[0] + n[1] < 0.0f) n[0] = -n[0], n[1] = -n[1];  // away from the camera's axis
  MeshSpec blocker;
  const float p[4][2] = {{1.0f - 3.0f * d[0], 1.0f - 3.0f * d[1]},
                         {1.0f + 3.0f * d[0], 1.0f + 3.0f * d[1]},
                         {1.0f + 3.0f * d[0] + 3.0f * n[0], 1.0f + 3.0f * d[1] + 3.0f * n[1]},
                         {1.0f - 3.0f * d[0] + 3.0f * n[0], 1.0f - 3.0f * d[1] + 3.0f * n[1]}};
  for (const auto& q : p) blocker.positions.insert(blocker.positions.end(), {q[0], q[1], 1.0f});
  blocker.indices = {0, 1, 2, 0, 2, 3};
  s.add(blocker, 1);
  LightParams omni;
  omni.position[0] = omni.position[1] = omni.position[2] = 2.0f;
  omni.intensity = 5.0f;
  s.rs.lights = {omni};
  s.commit();
  return s;
}

// The rule for interpolation: adaptive's per-pixel error never above uniform
// 4 spp's, against a 1024-spp reference (and its RMSE not either).
void test_hard_shadow_edges(void**) {
  const int n = 64;
  const CameraParams cam = camera_looking_down(2.0f, 40.0f);
  for (float degrees : {135.0f, 120.0f, 150.0f}) {
    const TestScene s = shadow_edge_scene(degrees);
    const Rendered ref = render(s, cam, n, n, AaMode::kUniform, 1024, nullptr, 0, 2, 0.0f);
    const ImageError e4 = uniform_error(s, cam, n, 4, ref.fb);
    for (const IsaWidth& k : all_kernels())
      for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
        const Rendered r = render(s, cam, n, n, mode, 1, k.isa, k.width, 2, 0.0f);
        const ImageError e = error_against(r.fb, ref.fb);
        std::printf("shadow edge at %.0f deg %s W=%d %s: rmse %.5f max %.5f (uniform 4: rmse %.5f max %.5f), %.3f "
                    "shaded rays/px\n",
                    degrees, k.isa, k.width, aa_mode_name(mode), e.rmse, e.max, e4.rmse, e4.max, rays_per_pixel(r));
        assert_true(e.max <= e4.max);
        assert_true(e.rmse <= e4.rmse);
      }
  }
}

// Highlights thousands of times the image's level, a few pixels wide (the car's chrome
// and tail lamps under its spots): a sharp Phong lobe (n = 4000) on a dark sphere under
// an omni light, seen from above. The zigzag's two columns cannot integrate such a peak
// (the car's brightest pixel read 0.82 of its reference, that one pixel 0.32 of the
// image's relative RMSE); level 4 estimates pixels past kHdrContrastLevels times the
// tile's level from n x n samples. The aim is the bar here: adaptive's largest
// pixel error and RMSE never above uniform 25 spp's, against 1024 spp (without level 4:
// RMSE 0.209 and largest error 12.1 against uniform 25's 0.084 and 5.19).
void test_highlights(void**) {
  const int n = 64;
  MaterialParams chrome = lambert(0.02f);
  chrome.specular[0] = chrome.specular[1] = chrome.specular[2] = 0.9f;
  chrome.exponent = 4000.0f;
  const TestScene s =
      sphere_on_floor({lambert(0.05f), chrome, 0.4f, {0.013f, -0.021f, 0.4f}, 96, 48, {0.6f, 0.4f, 3.0f}, 20.0f});
  const CameraParams cam = camera_looking_down(2.5f, 40.0f);
  const Rendered ref = render(s, cam, n, n, AaMode::kUniform, 1024, nullptr, 0, 2, 0.0f);
  float peak = 0.0f;
  double mean = 0.0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) peak = std::max(peak, ref.fb.pixel(x, y)[0]), mean += ref.fb.pixel(x, y)[0];
  mean /= double(n) * n;
  std::printf("highlight: brightest pixel %.1f, image mean %.3f\n", peak, mean);
  assert_true(peak > 1000.0 * mean);  // the case this test is about
  const ImageError e25 = uniform_error(s, cam, n, 25, ref.fb);
  for (const IsaWidth& k : all_kernels())
    for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
      const Rendered r = render(s, cam, n, n, mode, 1, k.isa, k.width, 2, 0.0f);
      const ImageError e = error_against(r.fb, ref.fb);
      std::printf("highlight %s W=%d %s: rmse %.4f max %.4f (uniform 25: rmse %.4f max %.4f), %.3f shaded rays/px\n",
                  k.isa, k.width, aa_mode_name(mode), e.rmse, e.max, e25.rmse, e25.max, rays_per_pixel(r));
      assert_true(e.max <= e25.max);
      assert_true(e.rmse <= e25.rmse);
    }
}

// Light-sampling noise is not an edge: a Lambert plane under a rectangle light of 4
// samples (neighbouring corners differ by tens of percent) has no discontinuity, so
// no pixel may be split into zigzags for it; the corners of noisy pixels are re-shaded
// with more light samples instead (kNoiseRelative), so the light samples a shaded ray
// rise above the light's 4 while the shaded rays stay near one a pixel. Measured
// against 256 spp: RMSE 0.085 at 2.05 shaded rays a pixel (uniform 4: 0.090; before
// light samples, 24 more pixel samples at noisy pixels: 0.255 at 2.27 rays). Asserted:
// at most uniform 4's RMSE, under 2.5 shaded rays a pixel, no pixel refined, more than
// 4 light samples a shaded ray, and the image mean within 1 % of the reference's (a
// sample replaced because it looked noisy must not bias the pixel).
void test_noise_is_not_an_edge(void**) {
  const int n = 64;
  TestScene s;
  s.rs.materials = {default_material(), lambert(0.6f)};
  s.add(quad_z(5.0f), 1);
  LightParams l;
  l.type = LightType::kRectangle;  // 1 x 1 at height 0.6, facing down
  l.position[0] = -0.5f, l.position[1] = 0.5f, l.position[2] = 0.6f;
  l.edge_u[0] = 1.0f, l.edge_u[1] = 0.0f, l.edge_u[2] = 0.0f;
  l.edge_v[0] = 0.0f, l.edge_v[1] = -1.0f, l.edge_v[2] = 0.0f;
  l.intensity = 100.0f;
  l.samples = 4;
  s.rs.lights = {l};
  s.commit();
  const CameraParams cam = camera_looking_down(2.0f, 40.0f);
  const Rendered ref = render(s, cam, n, n, AaMode::kUniform, 256, nullptr, 0, 2, 0.0f);
  const ImageError e4 = uniform_error(s, cam, n, 4, ref.fb), e1 = uniform_error(s, cam, n, 1, ref.fb);
  std::printf("noisy plane uniform 1: rmse %.4f; uniform 4: rmse %.4f\n", e1.rmse, e4.rmse);
  auto mean = [](const Framebuffer& fb) {
    double m = 0;
    for (int y = 0; y < fb.height(); ++y)
      for (int x = 0; x < fb.width(); ++x) m += fb.pixel(x, y)[0];
    return m / double(fb.width() * fb.height());
  };
  const double ref_mean = mean(ref.fb);
  for (const IsaWidth& k : all_kernels())
    for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
      const Rendered r = render(s, cam, n, n, mode, 1, k.isa, k.width, 2, 0.0f);
      const ImageError e = error_against(r.fb, ref.fb);
      const double light_samples = double(r.stats.shadow_rays) / double(r.stats.primary_rays);
      std::printf("noisy plane %s W=%d %s: rmse %.4f max %.4f (uniform 4: rmse %.4f max %.4f), %.3f shaded rays/px, "
                  "%.2f light samples a shaded ray, %.1f%% refined, mean / reference %.4f\n",
                  k.isa, k.width, aa_mode_name(mode), e.rmse, e.max, e4.rmse, e4.max, rays_per_pixel(r), light_samples,
                  100.0 * double(r.stats.refined_pixels) / double(n * n), mean(r.fb) / ref_mean);
      assert_true(e.rmse <= e4.rmse);
      assert_true(rays_per_pixel(r) < 2.5);
      assert_int_equal(r.stats.refined_pixels, 0);
      assert_true(light_samples > 4.0);
      assert_true(std::fabs(mean(r.fb) / ref_mean - 1.0) < 0.01);
    }
}

// Texture contrast is not an edge: a checkered plane (texels 0.1 and 0.9, squares of
// 2 x 2 texels about 2.3 pixels wide, mip-mapped) under an omni light. Its corners
// contrast in colour but not in shading, so its pixels stop at level 2, the box
// filter of eight samples each filtered over a quarter pixel (kTextureMinAlbedo),
// instead of zigzags. Measured against 1024 spp: RMSE 0.0087, largest error 0.030 at
// 4.98 shaded rays a pixel (99 % of the pixels refined); zigzags, as before the rule:
// 0.0047 and 0.030 at 28.7 rays; uniform 4: 0.0194 and 0.082. Asserted: the issue's
// bar for texture edges, RMSE and largest pixel error at most uniform 4's, and no
// zigzag (at most 1 + 4 shaded rays a refined pixel, with slack).
void test_texture_contrast_is_not_an_edge(void**) {
  const int n = 64;
  TestScene s;
  MaterialParams floor = lambert(1.0f);
  floor.diffuse_texture = 0;
  floor.uv_scale[0] = floor.uv_scale[1] = 6.0f;
  s.rs.materials = {default_material(), floor};
  s.rs.textures = {checker_texture(64, 2, 0.1f, 0.9f)};
  s.add(quad_z(5.0f), 1);
  LightParams omni;
  omni.position[0] = 0.3f, omni.position[1] = -0.2f, omni.position[2] = 2.0f;
  omni.intensity = 10.0f;
  s.rs.lights = {omni};
  s.commit();
  const CameraParams cam = camera_looking_down(2.0f, 40.0f);
  const Rendered ref = render(s, cam, n, n, AaMode::kUniform, 1024, nullptr, 0, 2, 0.0f);
  const ImageError e4 = uniform_error(s, cam, n, 4, ref.fb), e1 = uniform_error(s, cam, n, 1, ref.fb);
  const ImageError e2 = uniform_error(s, cam, n, 2, ref.fb);
  std::printf("checker uniform 1: rmse %.4f max %.4f; uniform 2: rmse %.4f max %.4f\n", e1.rmse, e1.max, e2.rmse, e2.max);
  for (const IsaWidth& k : all_kernels())
    for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
      const Rendered r = render(s, cam, n, n, mode, 1, k.isa, k.width, 2, 0.0f);
      const ImageError e = error_against(r.fb, ref.fb);
      const double refined = double(r.stats.refined_pixels) / double(n * n);
      std::printf("checker %s W=%d %s: rmse %.4f max %.4f (uniform 4: rmse %.4f max %.4f), %.3f shaded rays/px, "
                  "%.1f%% refined\n",
                  k.isa, k.width, aa_mode_name(mode), e.rmse, e.max, e4.rmse, e4.max, rays_per_pixel(r), 100.0 * refined);
      assert_true(e.rmse <= e4.rmse);
      assert_true(e.max <= e4.max);
      assert_true(refined > 0.2);  // the case this test is about: most pixels hold a texture edge
      assert_true(rays_per_pixel(r) < 1.2 + 4.5 * refined);
    }
}

// Low contrast against the tile is not worth a zigzag (kLowContrastLevels): two
// half-planes of different materials meet along a line at 30 degrees, ambient-lit.
// Reflectances 0.30 and 0.36 contrast by more than kContrastRelative but span far less
// than half the tile's level, so the edge's pixels (marked by the visibility map) stop
// at level 2, the box filter of their eight samples; 0.05 against 1.0 spans more and
// keeps the zigzags. Asserted: the low-contrast edge at most uniform 4's RMSE and
// largest error, against 1024 spp, with no zigzag point (at most 1 + 4 shaded rays a
// refined pixel, with slack); the high-contrast one traces zigzags (more rays than
// that) and stays within the half-plane test's bound.
void test_low_contrast_edges_stop_at_level_2(void**) {
  const int n = 64;
  const CameraParams cam = camera_looking_down(2.0f, 40.0f);
  struct Case {
    float dim, bright;
    bool zigzags;
  };
  for (const Case& c : {Case{0.30f, 0.36f, false}, Case{0.05f, 1.0f, true}}) {
    TestScene s;
    s.rs.materials = {default_material(), lambert(c.dim), lambert(c.bright)};
    s.add(strip(0.013f, -0.007f, 30.0f, 20.0f), 1);
    s.add(strip(0.013f, -0.007f, 210.0f, 20.0f), 2);
    s.commit();
    const Rendered ref = render(s, cam, n, n, AaMode::kUniform, 1024);
    const ImageError e4 = error_against(render(s, cam, n, n, AaMode::kUniform, 4).fb, ref.fb);
    for (const IsaWidth& k : all_kernels())
      for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
        const Rendered r = render(s, cam, n, n, mode, 1, k.isa, k.width);
        const ImageError e = error_against(r.fb, ref.fb);
        const double refined = double(r.stats.refined_pixels) / double(n * n);
        std::printf("edge %.2f / %.2f %s W=%d %s: rmse %.5f max %.5f (uniform 4: rmse %.5f max %.5f), %.3f shaded "
                    "rays/px, %.1f%% refined\n",
                    c.dim, c.bright, k.isa, k.width, aa_mode_name(mode), e.rmse, e.max, e4.rmse, e4.max,
                    rays_per_pixel(r), 100.0 * refined);
        assert_true(refined > 0.01);  // the edge's pixels are refined
        if (c.zigzags) {
          assert_true(rays_per_pixel(r) > 1.2 + 4.5 * refined);
          assert_true(e.max <= 0.25 * (c.bright - c.dim));
        } else {
          assert_true(rays_per_pixel(r) < 1.2 + 4.5 * refined);
          assert_true(e.rmse <= e4.rmse);
          assert_true(e.max <= e4.max);
        }
      }
  }
}

// ---- Thin geometry --------------------------------------------------------------------

// Wires 0.1 pixel wide, at several angles: the share of the pixels on a wire's centre
// line that show it (alpha > 0).
void test_thin_wires_are_caught(void**) {
  const int n = 64;
  const CameraParams cam = camera_looking_down(2.0f, 40.0f);
  const float pixel = 2.0f * 2.0f * std::tan(20.0f * kPi / 180.0f) / float(n);  // world size of a pixel at z = 0
  for (float degrees : {3.0f, 30.0f, 60.0f, 88.0f}) {
    const float cx = 0.011f, cy = -0.004f;
    const TestScene s = white_on_black({strip(cx, cy, degrees, 0.1f * pixel, 0.6f)});
    // Pixels whose centre lies within 0.3 pixel of the wire (and well inside the image).
    const float a = degrees * kPi / 180.0f;
    auto on_wire = [&](int x, int y) {
      const float wx = (float(x) + 0.5f - 0.5f * n) * pixel - cx, wy = (0.5f * n - float(y) - 0.5f) * pixel - cy;
      const float d = -std::sin(a) * wx + std::cos(a) * wy - 0.05f * pixel;  // from the wire's centre line
      return std::fabs(d) < 0.3f * pixel && std::fabs(wx) < 0.5f && std::fabs(wy) < 0.5f;
    };
    auto caught = [&](const Framebuffer& fb) {
      int on = 0, seen = 0;
      for (int y = 2; y < n - 2; ++y)
        for (int x = 2; x < n - 2; ++x)
          if (on_wire(x, y)) {
            ++on;
            seen += fb.pixel(x, y)[3] > 0.0f ? 1 : 0;
          }
      return double(seen) / double(std::max(on, 1));
    };
    const double centre = caught(render(s, cam, n, n, AaMode::kOff).fb);
    for (const IsaWidth& k : all_kernels())
      for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
        const Rendered r = render(s, cam, n, n, mode, 1, k.isa, k.width);
        const double share = caught(r.fb);
        std::printf("wire at %.0f deg %s W=%d %s: %.0f%% of its pixels caught (centre sampling %.0f%%)\n", degrees,
                    k.isa, k.width, aa_mode_name(mode), 100.0 * share, 100.0 * centre);
        assert_true(share >= (mode == AaMode::kAdaptiveHigh ? 0.95 : 0.85));
        assert_true(centre < 0.5);
      }
  }
}

// ---- Symmetry, determinism ----------------------------------------------------------

// The same scene seen by a camera turned by 90 degrees about its axis: the image is
// the first one turned, new(x', y') = old(x = y', y = n - 1 - x'), up to float rounding
// of the ray directions (which can move a sample across an edge).
void test_rotation_symmetry(void**) {
  const int n = 64;
  const TestScene s = white_on_black({strip(0.013f, -0.007f, 20.0f, 20.0f), strip(-0.2f, 0.3f, -35.0f, 0.01f, 0.4f)});
  const CameraParams cam = camera_looking_down(2.0f, 40.0f);
  CameraParams turned = cam;
  turned.up[0] = -1.0f, turned.up[1] = 0.0f;
  for (const IsaWidth& k : all_kernels())
    for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
      const Rendered a = render(s, cam, n, n, mode, 1, k.isa, k.width);
      const Rendered b = render(s, turned, n, n, mode, 1, k.isa, k.width);
      double sum = 0, worst = 0;
      int differ = 0;
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const double d = std::fabs(double(b.fb.pixel(x, y)[0]) - double(a.fb.pixel(y, n - 1 - x)[0]));
          sum += d;
          worst = std::max(worst, d);
          differ += d > 1e-4 ? 1 : 0;
        }
      std::printf("rotation %s W=%d %s: mean |diff| %.2e, max %.2e, %d pixels differ\n", k.isa, k.width,
                  aa_mode_name(mode), sum / (n * n), worst, differ);
      assert_true(sum / (n * n) < 2e-3);
      assert_true(differ <= n * n / 100);
      assert_true(a.stats.refined_pixels > 0);
    }
}

void test_same_image_any_thread_count(void**) {
  const TestScene s = lit_scene();
  CameraParams cam;
  cam.position[0] = 0.3f, cam.position[1] = -2.0f, cam.position[2] = 1.2f;
  cam.look_at[0] = 0.0f, cam.look_at[1] = 0.0f, cam.look_at[2] = 0.3f;
  cam.up[0] = 0.0f, cam.up[1] = 0.0f, cam.up[2] = 1.0f;
  for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
    const Rendered one = render(s, cam, 150, 100, mode, 1, nullptr, 0, 1, 0.0f);
    for (int threads : {2, 3}) {
      const Rendered r = render(s, cam, 150, 100, mode, 1, nullptr, 0, threads, 0.0f);
      for (int y = 0; y < 100; ++y)
        assert_memory_equal(r.fb.rgba_row(y), one.fb.rgba_row(y), sizeof(float) * 4 * 150);
      assert_int_equal(r.stats.primary_rays, one.stats.primary_rays);
      assert_int_equal(r.stats.refined_pixels, one.stats.refined_pixels);
    }
    std::printf("%s: %.3f shaded rays per pixel, %.1f%% refined\n", aa_mode_name(mode), rays_per_pixel(one),
                100.0 * double(one.stats.refined_pixels) / (150.0 * 100.0));
    assert_true(one.stats.primary_rays > 0 && one.stats.visibility_rays > 0);
  }
}

void test_modes_and_params(void**) {
  RenderParams p;
  assert_true(p.aa_mode == AaMode::kUniform);
  p.aa_mode = AaMode(7);
  assert_true(check_render_params(p).find("aa_mode = 7") != std::string::npos);
  AaMode m = AaMode::kUniform;
  assert_true(aa_mode_from_name("adaptive_high", m) && m == AaMode::kAdaptiveHigh);
  assert_false(aa_mode_from_name("fast", m));
  // "off" ignores samples_per_pixel: the centre sample.
  const TestScene s = lit_scene();
  const CameraParams cam = camera_looking_down(2.0f, 40.0f);
  const Rendered off = render(s, cam, 32, 32, AaMode::kOff, 16);
  const Rendered centre = render(s, cam, 32, 32, AaMode::kUniform, 1);
  for (int y = 0; y < 32; ++y)
    assert_memory_equal(off.fb.rgba_row(y), centre.fb.rgba_row(y), sizeof(float) * 4 * 32);
  assert_int_equal(off.stats.primary_rays, 32 * 32);
  assert_int_equal(off.stats.visibility_rays, 0);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_tables_follow_their_rules),
      cmocka_unit_test(test_modes_and_params),
      cmocka_unit_test(test_flat_region_costs_one_ray),
      cmocka_unit_test(test_half_plane_edge),
      cmocka_unit_test(test_lit_scene_edges),
      cmocka_unit_test(test_hard_shadow_edges),
      cmocka_unit_test(test_highlights),
      cmocka_unit_test(test_noise_is_not_an_edge),
      cmocka_unit_test(test_texture_contrast_is_not_an_edge),
      cmocka_unit_test(test_low_contrast_edges_stop_at_level_2),
      cmocka_unit_test(test_thin_wires_are_caught),
      cmocka_unit_test(test_rotation_symmetry),
      cmocka_unit_test(test_same_image_any_thread_count),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
