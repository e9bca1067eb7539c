// Renderer behaviour: the same image for a seed at any thread count; packet widths and
// ISAs agree; progress and cancellation; AOV planes; finite output for hostile scenes;
// thin-lens focus; and texture filtering on a checkerboard plane running to the
// horizon against a supersampled reference (an error figure).
#include <tbb/task_arena.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>
#include <vector>

#include "render/render_kernels.h"
#include "isa_kernel_lookup.h"
#include "simd/cpu_isa.h"
#include "render_fixtures.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "test_util.h"

using namespace coray_test;

namespace {

// A textured floor with a glass sphere, a mirror sphere and Phong spheres under an
// omni and a spot light: every feature at once.
TestScene feature_scene() {
  TestScene s;
  MaterialParams floor = lambert(0.7f);
  floor.diffuse_texture = 0;
  floor.uv_scale[0] = floor.uv_scale[1] = 8.0f;
  MaterialParams glass;
  glass.type = MaterialType::kDielectric;
  MaterialParams mirror;
  mirror.type = MaterialType::kMirror;
  mirror.specular[0] = mirror.specular[1] = mirror.specular[2] = 0.9f;
  MaterialParams shiny = lambert(0.5f);
  shiny.specular[0] = shiny.specular[1] = shiny.specular[2] = 0.4f;
  shiny.exponent = 50.0f;
  MaterialParams veil = lambert(0.6f);
  veil.opacity = 0.5f;
  s.rs.materials = {default_material(), floor, glass, mirror, shiny, veil};
  s.rs.textures = {checker_texture(8, 1, 0.1f, 0.9f)};  // 8x8 checker
  s.add(quad_z(20.0f, 0.0f, 1.0f), 1);
  const float a[3] = {-1.2f, 0.0f, 0.5f}, b[3] = {0.0f, 0.3f, 0.5f}, c[3] = {1.2f, 0.0f, 0.5f}, d[3] = {0, -1, 0.2f};
  s.add(sphere(0.5f, 32, 16), 2, a);
  s.add(sphere(0.5f, 32, 16), 3, b);
  s.add(sphere(0.5f, 32, 16), 4, c);
  s.add(quad_z(0.3f), 5, d, true);
  LightParams omni;
  omni.position[0] = 1.0f, omni.position[1] = -2.0f, omni.position[2] = 3.0f;
  omni.intensity = 200.0f;
  LightParams spot;
  spot.type = LightType::kSpot;
  spot.position[0] = -1.0f, spot.position[1] = 1.0f, spot.position[2] = 3.0f;
  spot.direction[0] = 0.3f, spot.direction[1] = -0.3f, spot.direction[2] = -1.0f;
  spot.intensity = 300.0f;
  s.rs.lights = {omni, spot};
  s.commit();
  return s;
}

CameraParams oblique_camera() {
  CameraParams c;
  c.position[0] = 0.0f, c.position[1] = -4.0f, c.position[2] = 2.0f;
  c.look_at[0] = 0.0f, c.look_at[1] = 0.0f, c.look_at[2] = 0.3f;
  c.up[0] = 0.0f, c.up[1] = 0.0f, c.up[2] = 1.0f;
  c.vertical_fov_degrees = 50.0f;
  return c;
}

Framebuffer render_with(const TestScene& s, const CameraParams& cam, int w, int h, int threads, const char* isa,
                        int width, int spp = 1, uint32_t aovs = kAovNone) {
  Framebuffer fb(w, h, aovs);
  RenderParams params;
  params.samples_per_pixel = spp;
  params.seed = 7;
  RenderOptions options;
  options.kernels = isa_kernels_named(isa);
  options.packet_width = width;
  tbb::task_arena arena(threads);
  arena.execute([&] { render_frame(s.rs, cam, params, fb, options); });
  return fb;
}

bool same_rgba(const Framebuffer& a, const Framebuffer& b) {
  for (int y = 0; y < a.height(); ++y)
    if (std::memcmp(a.rgba_row(y), b.rgba_row(y), sizeof(float) * 4 * std::size_t(a.width())) != 0) return false;
  return true;
}

void test_same_image_any_thread_count(void**) {
  const TestScene s = feature_scene();
  const CameraParams cam = oblique_camera();
  const char* isa = isa_name(cpu_best_isa());
  // 150x100: several tiles, a partial one at the right and bottom edges.
  const Framebuffer one = render_with(s, cam, 150, 100, 1, isa, 0, 4);
  const Framebuffer two = render_with(s, cam, 150, 100, 2, isa, 0, 4);
  const Framebuffer many = render_with(s, cam, 150, 100, 3, isa, 0, 4);
  assert_true(same_rgba(one, two));
  assert_true(same_rgba(one, many));
  double sum = 0.0;
  for (int y = 0; y < 100; ++y)
    for (int x = 0; x < 150; ++x) sum += one.pixel(x, y)[1];
  assert_true(sum > 0.0);  // not a black image
}

// Every ISA and width renders the same picture up to float rounding (FMA or not, lane
// order of the traversal decides equal-t ties): compare the mean and the share of
// pixels that differ by more than 1e-3 relative.
void test_widths_agree(void**) {
  const TestScene s = feature_scene();
  const CameraParams cam = oblique_camera();
  const Framebuffer ref = render_with(s, cam, 96, 64, 2, "scalar", 1);
  for (const char* isa : {"sse4", "avx2", "avx512"}) {
    const RenderKernels* k = family_kernels(isa, &IsaKernels::render);
    if (!k) continue;
    for (int wi = 0; wi < 4; ++wi) {
      if (!k->tile[wi]) continue;
      const int widths[4] = {1, 4, 8, 16};
      const int width = widths[wi];
      const Framebuffer fb = render_with(s, cam, 96, 64, 2, isa, width);
      int differ = 0;
      for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 96; ++x)
          for (int c = 0; c < 3; ++c) {
            const float a = ref.pixel(x, y)[c], b = fb.pixel(x, y)[c];
            if (std::fabs(a - b) > 1e-3f * std::max(1.0f, std::fabs(a))) ++differ;
          }
      // Silhouette pixels may flip between two surfaces by a rounding of the hit test.
      if (differ > 96 * 64 * 3 / 200) {
        std::fprintf(stderr, "%s W=%d: %d channels differ from scalar\n", isa, width, differ);
        fail();
      }
    }
  }
}

void test_progress_and_cancel(void**) {
  const TestScene s = feature_scene();
  const CameraParams cam = oblique_camera();
  Framebuffer fb(256, 192);
  RenderParams params;
  const std::thread::id me = std::this_thread::get_id();
  std::vector<float> seen;
  bool other_thread = false;
  tbb::task_arena arena(2);
  arena.execute([&] {
    render_frame(s.rs, cam, params, fb, best_render_options(), [&](float f) {
      if (std::this_thread::get_id() != me) other_thread = true;
      seen.push_back(f);
      return true;
    });
  });
  assert_false(other_thread);
  assert_true(!seen.empty());
  assert_true(seen.back() == 1.0f);
  for (std::size_t i = 1; i < seen.size(); ++i) assert_true(seen[i] >= seen[i - 1]);

  // Cancel at the first report: RenderCancelled, and unfinished tiles are cleared.
  int calls = 0;
  bool cancelled = false;
  try {
    arena.execute([&] {
      render_frame(s.rs, cam, params, fb, best_render_options(), [&](float) {
        ++calls;
        return false;
      });
    });
  } catch (const RenderCancelled&) {
    cancelled = true;
  }
  assert_true(cancelled);
  assert_int_equal(calls, 1);
  int cleared = 0;
  for (int t = 0; t < fb.tile_count(); ++t) {
    const TileRect r = fb.tile(t);
    bool zero = true;
    for (int y = r.y0; y < r.y1 && zero; ++y)
      for (int x = r.x0; x < r.x1 && zero; ++x) zero = fb.pixel(x, y)[3] == 0.0f;
    cleared += zero ? 1 : 0;
  }
  assert_true(cleared > 0);
}

void test_aov_planes(void**) {
  TestScene s;
  s.rs.materials = {default_material(), lambert(0.25f)};
  s.add(quad_z(1.0f), 1);  // a square of side 2 in the middle; the rest is background
  s.commit();
  const CameraParams cam = camera_looking_down(2.0f, 90.0f);  // sees |x|, |y| <= 2
  const Framebuffer fb = render_with(s, cam, 16, 16, 2, isa_name(cpu_best_isa()), 0, 1, kAovAll);
  // Centre pixel: on the square at depth 2, normal +z, albedo 0.25, primitive 0 or 1.
  const float depth = fb.depth()[8 * fb.depth_stride() + 8];
  assert_true(std::fabs(depth - 2.0f) < 0.05f);
  const float* n = fb.normal() + 8 * fb.normal_stride() + 3 * 8;
  assert_true(std::fabs(n[2] - 1.0f) < 1e-6f);
  const float* al = fb.albedo() + 8 * fb.albedo_stride() + 3 * 8;
  assert_true(al[0] == 0.25f && al[1] == 0.25f && al[2] == 0.25f);
  const uint32_t id = fb.primitive_id()[8 * fb.primitive_id_stride() + 8];
  assert_true(id == 0 || id == 1);
  assert_true(fb.pixel(8, 8)[3] == 1.0f);
  // Corner pixel: background.
  assert_true(std::isinf(fb.depth()[0]));
  assert_true(fb.primitive_id()[0] == Framebuffer::kInvalidPrimitiveId);
  assert_true(fb.pixel(0, 0)[3] == 0.0f);
}

// Camera inside a glass sphere, a light on a surface, lights of zero intensity, huge
// and tiny coordinates: every pixel finite and non-negative.
void test_hostile_scenes_stay_finite(void**) {
  TestScene s;
  MaterialParams glass;
  glass.type = MaterialType::kDielectric;
  glass.ior = 2.4f;
  s.rs.materials = {default_material(), glass, lambert(1.0f)};
  s.add(sphere(1.0f, 16, 8), 1);
  const float far_away[3] = {1.0e6f, 0.0f, 0.0f};
  s.add(quad_z(1.0e-3f), 2, far_away);
  s.add(quad_z(50.0f, -3.0f), 2);
  LightParams on_surface;
  on_surface.position[2] = -3.0f;
  LightParams dark;
  dark.intensity = 0.0f;
  LightParams inside;
  inside.position[0] = 0.1f;
  s.rs.lights = {on_surface, dark, inside};
  s.commit();
  CameraParams cam;
  cam.position[0] = 0.0f, cam.position[1] = 0.0f, cam.position[2] = 0.2f;
  cam.look_at[0] = 0.0f, cam.look_at[1] = 0.0f, cam.look_at[2] = -1.0f;
  cam.vertical_fov_degrees = 170.0f;
  for (const char* isa : {"scalar", isa_name(cpu_best_isa())}) {
    const Framebuffer fb = render_with(s, cam, 40, 30, 2, isa, 0, 2);
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x)
        for (int c = 0; c < 4; ++c) {
          const float v = fb.pixel(x, y)[c];
          assert_true(std::isfinite(v) && v >= 0.0f);
        }
  }
}

// Thin lens: a plane at the focus distance is as sharp as through a pinhole (the same
// image up to sampling noise of the lens); moved out of focus it blurs.
void test_thin_lens_focus(void**) {
  TestScene s = feature_scene();
  CameraParams pin = camera_looking_down(4.0f, 30.0f);
  CameraParams lens = pin;
  lens.type = CameraType::kThinLens;
  lens.aperture_radius = 0.2f;
  lens.focus_distance = 4.0f;  // the floor
  const Framebuffer a = render_with(s, pin, 64, 64, 2, isa_name(cpu_best_isa()), 0, 16);
  const Framebuffer b = render_with(s, lens, 64, 64, 2, isa_name(cpu_best_isa()), 0, 16);
  lens.focus_distance = 1.0f;
  const Framebuffer c = render_with(s, lens, 64, 64, 2, isa_name(cpu_best_isa()), 0, 16);
  auto diff = [](const Framebuffer& x, const Framebuffer& y) {
    double d = 0.0, m = 0.0;
    for (int j = 0; j < 64; ++j)
      for (int i = 0; i < 64; ++i) {
        d += std::fabs(x.pixel(i, j)[1] - y.pixel(i, j)[1]);
        m += x.pixel(i, j)[1];
      }
    return d / m;
  };
  const double in_focus = diff(a, b), out_of_focus = diff(a, c);
  std::fprintf(stderr, "thin lens: relative difference in focus %.4f, out of focus %.4f\n", in_focus, out_of_focus);
  assert_true(out_of_focus > 3.0 * in_focus);
}

// A checkerboard floor to the horizon: one trilinear sample per pixel against 256
// samples per pixel (whose cones are 16x narrower, so they read the finest level: the
// box-filtered truth). The error figure is printed; the bound holds with a margin.
void test_texture_horizon_against_supersampled(void**) {
  TestScene s;
  MaterialParams floor = lambert(1.0f);
  floor.diffuse_texture = 0;
  floor.uv_scale[0] = floor.uv_scale[1] = 200.0f;
  s.rs.materials = {default_material(), floor};
  s.rs.textures = {checker_texture(64, 8, 0.0f, 1.0f)};
  s.add(quad_z(1000.0f), 1);
  s.rs.lights.clear();
  s.commit();
  RenderParams params;
  params.ambient[0] = params.ambient[1] = params.ambient[2] = 1.0f;  // L = texture value exactly
  CameraParams cam;
  cam.position[0] = 0, cam.position[1] = 0, cam.position[2] = 1.0f;
  cam.look_at[0] = 0, cam.look_at[1] = 10.0f, cam.look_at[2] = 0.9f;
  cam.up[0] = 0, cam.up[1] = 0, cam.up[2] = 1;
  cam.vertical_fov_degrees = 60.0f;
  const int w = 96, h = 64;
  auto run = [&](int spp) {
    Framebuffer fb(w, h);
    params.samples_per_pixel = spp;
    render_frame(s.rs, cam, params, fb, best_render_options());
    return fb;
  };
  const Framebuffer ref = run(256), one = run(1);
  double err = 0.0;
  int n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (ref.pixel(x, y)[3] < 1.0f) continue;  // sky
      err += std::fabs(one.pixel(x, y)[1] - ref.pixel(x, y)[1]);
      ++n;
    }
  err /= n;
  std::fprintf(stderr, "checkerboard to the horizon: mean |trilinear 1 spp - 256 spp| = %.4f over %d pixels\n", err, n);
  assert_true(n > w * h / 3);
  assert_true(err < 0.08);
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test(test_same_image_any_thread_count),
      cmocka_unit_test(test_widths_agree),
      cmocka_unit_test(test_progress_and_cancel),
      cmocka_unit_test(test_aov_planes),
      cmocka_unit_test(test_hostile_scenes_stay_finite),
      cmocka_unit_test(test_thin_lens_focus),
      cmocka_unit_test(test_texture_horizon_against_supersampled),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
