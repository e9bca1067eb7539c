// The rasterized visibility map (src/render/visibility_raster.h,
// visibility_raster_impl.h) against the traced one (visibility_map_impl.h), for every
// ISA and packet width the CPU runs: on the same jittered samples the two grids see
// the same instance and triangle everywhere but a tiny share of samples (those within
// float rounding of an edge, bounded below), and the same distance to 1e-4 relative;
// on scenes with transformed instances (rotation, non-uniform scale, shear, mirror),
// triangles crossing the camera plane or behind it, one edge-on to the camera, a
// camera inside a closed room, the bundled demo scene, and the ring samples outside
// the image; triangles sharing an edge leave no gap. The full adaptive render with
// rasterized maps equals the traced one (bound: a handful of pixels). The raster does
// not depend on the thread count; the default method follows its samples-per-triangle
// rule.
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "coray/coray.h"
#include "isa_kernel_lookup.h"
#include "capi/camera.h"
#include "capi/handles.h"
#include "capi/scene.h"
#include "render/adaptive_kernels.h"
#include "render/camera_frame.h"
#include "render/visibility_grid.h"
#include "render/visibility_raster.h"
#include "render_fixtures.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "test_util.h"

using namespace coray_test;

namespace {

constexpr float kPi = 3.14159265358979f;
// Samples whose instance or triangle may differ (within float rounding of an edge).
constexpr double kMaxMismatchShare = 1e-4;
constexpr double kMaxRelativeT = 1e-4;

struct Kernel {
  const char* isa;
  int width, slot;
  const AdaptiveKernels* table;
};

// Every (ISA, packet width) this CPU runs.
std::vector<Kernel> all_kernels() {
  std::vector<Kernel> out;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const AdaptiveKernels* k = family_kernels(isa, &IsaKernels::adaptive);
    if (!k) continue;
    const int widths[4] = {1, 4, 8, 16};
    for (int i = 0; i < 4; ++i)
      if (k->tile[i] && k->visibility_fill[i]) out.push_back({isa, widths[i], i, k});
  }
  return out;
}

// A row-major 3x4 transform: rotation about `axis` by `degrees`, then per-axis scale,
// then translation (world = T R S object, with R applied after S).
void make_transform(const float axis[3], float degrees, const float scale[3], const float at[3], float m[12]) {
  const float len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  const float x = axis[0] / len, y = axis[1] / len, z = axis[2] / len;
  const float a = degrees * kPi / 180.0f, c = std::cos(a), s = std::sin(a), t = 1.0f - c;
  const float r[9] = {t * x * x + c,     t * x * y - s * z, t * x * z + s * y, t * x * y + s * z, t * y * y + c,
                      t * y * z - s * x, t * x * z - s * y, t * y * z + s * x, t * z * z + c};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[4 * i + j] = r[3 * i + j] * scale[j];
    m[4 * i + 3] = at[i];
  }
}

// Adds an instance of `spec` with a full transform.
void add_transformed(TestScene& s, const MeshSpec& spec, uint32_t material, const float m[12]) {
  s.add(spec, material);
  std::copy(m, m + 12, s.inputs.back().world_from_object);
}

// A unit cube [-1, 1]^3, faces wound outwards.
MeshSpec cube() {
  MeshSpec m;
  m.positions = {-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1};
  m.indices = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
               3, 6, 2, 3, 7, 6, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5};
  return m;
}

MeshSpec triangle(std::initializer_list<float> p) {
  MeshSpec m;
  m.positions = p;
  m.indices = {0, 1, 2};
  return m;
}

CameraParams camera(float px, float py, float pz, float lx, float ly, float lz, float fov = 50.0f) {
  CameraParams c;
  c.position[0] = px, c.position[1] = py, c.position[2] = pz;
  c.look_at[0] = lx, c.look_at[1] = ly, c.look_at[2] = lz;
  c.up[0] = 0, c.up[1] = 0, c.up[2] = 1;
  c.vertical_fov_degrees = fov;
  return c;
}

struct GridDiff {
  uint64_t samples = 0, hits = 0, mismatches = 0, t_bad = 0;
  uint64_t ring_outside = 0, ring_outside_hits = 0, ring_outside_mismatches = 0;
  double worst_t = 0;
  std::vector<uint64_t> seen_by_inst;  // raster samples per instance record
};

// Both fills of every tile's grid of a w x h image, compared sample by sample.
GridDiff compare_grids(const SceneAccel& accel, const CameraParams& cp, int w, int h, int S, const Kernel& k,
                       uint32_t seed = 5) {
  const CameraFrame frame = make_camera_frame(cp, w, h);
  const VisibilityRaster raster = build_visibility_raster(accel, frame);
  const Framebuffer fb(w, h);
  GridDiff d;
  d.seen_by_inst.assign(accel.instances.size(), 0);
  for (int tile = 0; tile < fb.tile_count(); ++tile) {
    const TileRect rect = fb.tile(tile);
    VisibilityGrid traced;
    place_visibility_samples(rect, S, seed, traced);
    VisibilityGrid drawn = traced;
    const uint64_t rays = k.table->visibility_fill[k.slot](accel, frame, nullptr, rect, traced);
    const uint64_t samples = k.table->visibility_fill[k.slot](accel, frame, &raster, rect, drawn);
    assert_int_equal(rays, traced.size());
    assert_int_equal(samples, traced.size());
    for (int j = 0; j < traced.height; ++j)
      for (int i = 0; i < traced.width; ++i) {
        const std::size_t s = std::size_t(j) * std::size_t(traced.width) + std::size_t(i);
        const bool ring = i == 0 || j == 0 || i == traced.width - 1 || j == traced.height - 1;
        const float x = float(rect.x0) + traced.x[s], y = float(rect.y0) + traced.y[s];
        const bool outside = ring && (x < 0.0f || y < 0.0f || x > float(w) || y > float(h));
        const bool same = traced.inst[s] == drawn.inst[s] && traced.prim[s] == drawn.prim[s];
        ++d.samples;
        d.hits += traced.inst[s] >= 0 ? 1 : 0;
        if (drawn.inst[s] >= 0) ++d.seen_by_inst[std::size_t(drawn.inst[s])];
        if (outside) {
          ++d.ring_outside;
          d.ring_outside_hits += traced.inst[s] >= 0 ? 1 : 0;
          d.ring_outside_mismatches += same ? 0 : 1;
        }
        if (!same) {
          ++d.mismatches;
          continue;
        }
        if (traced.inst[s] < 0) {
          assert_true(std::isinf(drawn.t[s]) && drawn.prim[s] == 0);
          continue;
        }
        const double rel = std::fabs(double(drawn.t[s]) - double(traced.t[s])) / double(traced.t[s]);
        d.worst_t = std::max(d.worst_t, rel);
        d.t_bad += rel > kMaxRelativeT ? 1 : 0;
      }
  }
  return d;
}

// Both grids of a scene at S = 4 and 6 for every kernel: the stated bounds.
void check_grids(const char* name, const SceneAccel& accel, const CameraParams& cam, int w, int h,
                 double min_hit_share = 0.05) {
  for (const Kernel& k : all_kernels())
    for (int S : {4, 6}) {
      const GridDiff d = compare_grids(accel, cam, w, h, S, k);
      std::printf("%s %s W=%d S=%d: %llu samples, %.1f%% hits, %llu differ (%.4f%%), worst t %.2e; ring outside the "
                  "image: %llu samples, %llu hits, %llu differ\n",
                  name, k.isa, k.width, S, (unsigned long long)d.samples, 100.0 * double(d.hits) / double(d.samples),
                  (unsigned long long)d.mismatches, 100.0 * double(d.mismatches) / double(d.samples), d.worst_t,
                  (unsigned long long)d.ring_outside, (unsigned long long)d.ring_outside_hits,
                  (unsigned long long)d.ring_outside_mismatches);
      assert_true(double(d.hits) >= min_hit_share * double(d.samples));
      assert_true(double(d.mismatches) <= kMaxMismatchShare * double(d.samples));
      assert_int_equal(d.t_bad, 0);
      assert_true(d.ring_outside > 0);
      assert_true(double(d.ring_outside_mismatches) <= kMaxMismatchShare * double(d.ring_outside) + 1.0);
    }
}

// ---- Scenes -----------------------------------------------------------------------

// An omni light above, so that renders have shading and shadow edges as well.
void add_light(TestScene& s) {
  LightParams omni;
  omni.position[0] = 1.0f, omni.position[1] = -1.0f, omni.position[2] = 2.8f;
  omni.intensity = 20.0f;
  s.rs.lights = {omni};
}

// A floor and a sphere moved off the origin, looked at obliquely.
TestScene floor_and_sphere() {
  TestScene s;
  s.add(quad_z(5.0f), 0);
  const float at[3] = {0.1f, 0.05f, 0.35f};
  s.add(sphere(0.35f, 48, 24), 0, at);
  add_light(s);
  s.commit();
  return s;
}

// One sphere and one cube mesh, each instanced with rotations, non-uniform scales, a
// mirror (negative determinant) and a shear, over a floor.
TestScene transformed_instances() {
  TestScene s;
  s.add(quad_z(4.0f), 0);
  const MeshSpec ball = sphere(1.0f, 32, 16), box = cube();
  const float axes[4][3] = {{0, 0, 1}, {1, 1, 0}, {1, -2, 3}, {0, 1, 0}};
  for (int i = 0; i < 8; ++i) {
    float m[12];
    const float scale[3] = {0.3f + 0.05f * float(i), 0.2f + 0.1f * float(i % 3), i % 2 ? -0.25f : 0.25f};
    const float at[3] = {-1.2f + 0.35f * float(i), 0.4f * float(i % 3) - 0.4f, 0.4f};
    make_transform(axes[i % 4], 17.0f + 29.0f * float(i), scale, at, m);
    if (i == 5) m[1] += 0.3f;  // a shear
    add_transformed(s, i % 2 ? box : ball, 0, m);
  }
  add_light(s);
  s.commit();
  return s;
}

// The camera at (0, 0, 1) looking along +y: a floor and a wall triangle reaching
// behind it (crossing the camera plane), a triangle wholly behind it, and one whose
// plane holds the camera (edge-on: invisible to both). Instances 0..3 in that order.
TestScene across_camera_plane() {
  TestScene s;
  s.add(quad_z(50.0f), 0);                                     // floor round the camera
  s.add(triangle({1.5f, -6.0f, 0.0f, 1.0f, 9.0f, 0.0f, 2.5f, 4.0f, 4.0f}), 0);  // wall, from behind
  s.add(triangle({-1.0f, -3.0f, 0.5f, 1.0f, -3.0f, 0.5f, 0.0f, -4.0f, 2.0f}), 0);  // behind
  s.add(triangle({0.0f, 2.0f, 0.0f, 0.0f, 6.0f, 0.5f, 0.0f, 3.0f, 3.0f}), 0);     // plane x = 0
  add_light(s);
  s.commit();
  return s;
}

// A closed room 6 x 5 x 3 (the floor keeps the cube's outward winding, the other
// faces are flipped: the camera sees back faces and front faces), a pillar and a
// ball; the camera inside, near a corner.
TestScene closed_room() {
  TestScene s;
  MeshSpec room = cube();
  for (std::size_t t = 0; t + 2 < room.indices.size(); t += 3)
    if (t >= 6) std::swap(room.indices[t + 1], room.indices[t + 2]);
  float m[12];
  const float axis[3] = {0, 0, 1}, size[3] = {3.0f, 2.5f, 1.5f}, centre[3] = {0, 0, 1.5f};
  make_transform(axis, 0.0f, size, centre, m);
  add_transformed(s, room, 0, m);
  const float pillar[3] = {0.25f, 0.25f, 1.5f}, pillar_at[3] = {1.0f, 0.5f, 1.5f};
  make_transform(axis, 30.0f, pillar, pillar_at, m);
  add_transformed(s, cube(), 0, m);
  const float ball_at[3] = {-0.8f, 1.0f, 0.6f};
  s.add(sphere(0.6f, 40, 20), 0, ball_at);
  add_light(s);
  s.commit();
  return s;
}

// ---- Grids ------------------------------------------------------------------------

void test_grid_floor_and_sphere(void**) {
  const TestScene s = floor_and_sphere();
  check_grids("floor and sphere", *s.accel, camera(0.0f, -2.0f, 1.6f, 0.0f, 0.0f, 0.3f, 40.0f), 150, 100);
}

void test_grid_transformed_instances(void**) {
  const TestScene s = transformed_instances();
  check_grids("transformed instances", *s.accel, camera(0.5f, -3.0f, 2.2f, 0.0f, 0.0f, 0.3f, 45.0f), 160, 120);
}

void test_grid_across_camera_plane(void**) {
  const TestScene s = across_camera_plane();
  const CameraParams cam = camera(0.0f, 0.0f, 1.0f, 0.0f, 10.0f, 1.0f, 70.0f);
  check_grids("across the camera plane", *s.accel, cam, 130, 90);
  // The wall and floor are seen; the triangle behind and the edge-on one never are
  // (dropped at projection, as the tracer misses them).
  const CameraFrame frame = make_camera_frame(cam, 130, 90);
  const VisibilityRaster raster = build_visibility_raster(*s.accel, frame);
  for (const RasterTriangle& t : raster.triangles) assert_true(t.inst < 2);
  assert_int_equal(raster.scene_triangles, 5);
  assert_int_equal(raster.drawn_triangles, 3);
  const GridDiff d = compare_grids(*s.accel, cam, 130, 90, 4, all_kernels().front());
  assert_true(d.seen_by_inst[0] > 0 && d.seen_by_inst[1] > 0);
  assert_int_equal(d.seen_by_inst[2], 0);
  assert_int_equal(d.seen_by_inst[3], 0);
}

void test_grid_inside_closed_room(void**) {
  const TestScene s = closed_room();
  const CameraParams cam = camera(2.2f, -1.8f, 1.7f, -1.0f, 1.0f, 1.0f, 75.0f);
  check_grids("inside a closed room", *s.accel, cam, 140, 100, 1.0);  // every sample hits
}

// The bundled demo scene (scenes/demo.json), loaded through the C API.
void test_grid_demo_scene(void**) {
  CorayDevice device = nullptr;
  assert_int_equal(coray_device_create(nullptr, &device), CORAY_OK);
  CorayScene scene = nullptr;
  CorayCamera cam = nullptr;
  CorayRenderSettings settings{};
  coray_render_settings_init(&settings);
  const std::string path = std::string(CORAY_SOURCE_DIR) + "/scenes/demo.json";
  assert_int_equal(coray_scene_load(device, path.c_str(), &scene, &cam, &settings, nullptr), CORAY_OK);
  {
    coray::Scene::Reader reader(static_cast<coray::Scene&>(*coray::handle_lookup(scene)));
    const CameraParams cp = static_cast<coray::Camera&>(*coray::handle_lookup(cam)).get();
    check_grids("demo", reader.accel(), cp, 200, 150, 1.0);
  }
  coray_release(cam);
  coray_release(scene);
  coray_release(device);
}

// Triangles sharing edges leave no gap: a plane cut into 40 x 40 quads (two
// triangles each) and a fan of 97 slivers round the image centre, both filling the
// view, cover every sample of the rasterized grid (any width, both S).
void test_shared_edges_leave_no_gap(void**) {
  MeshSpec plane;
  const int n = 40;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      plane.positions.insert(plane.positions.end(), {-3.0f + 6.0f * float(i) / n, -3.0f + 6.0f * float(j) / n,
                                                     0.05f * std::sin(float(i * j))});
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      plane.indices.insert(plane.indices.end(), {a, b, d, a, d, c});
    }
  MeshSpec fan;
  fan.positions = {0.0f, 0.0f, 0.0f};
  const int spokes = 97;
  for (int k = 0; k < spokes; ++k) {
    const float a = 2.0f * kPi * float(k) / float(spokes);
    fan.positions.insert(fan.positions.end(), {20.0f * std::cos(a), 20.0f * std::sin(a), 0.0f});
    fan.indices.insert(fan.indices.end(), {0u, uint32_t(1 + k), uint32_t(1 + (k + 1) % spokes)});
  }
  for (const MeshSpec* m : {&plane, &fan}) {
    TestScene s;
    s.add(*m, 0);
    s.commit();
    const CameraParams cam = camera(0.01f, -0.02f, 2.0f, 0.0f, 0.0f, 0.0f, 50.0f);
    const CameraFrame frame = make_camera_frame(cam, 96, 80);
    const VisibilityRaster raster = build_visibility_raster(*s.accel, frame);
    const Framebuffer fb(96, 80);
    for (const Kernel& k : all_kernels())
      for (int S : {4, 6})
        for (int tile = 0; tile < fb.tile_count(); ++tile) {
          VisibilityGrid g;
          place_visibility_samples(fb.tile(tile), S, 7, g);
          k.table->visibility_fill[k.slot](*s.accel, frame, &raster, fb.tile(tile), g);
          for (std::size_t i = 0; i < g.size(); ++i) assert_int_equal(g.inst[i], 0);
        }
  }
}

// The raster is the same whatever the thread count.
void test_raster_any_thread_count(void**) {
  const TestScene s = transformed_instances();
  const CameraFrame frame = make_camera_frame(camera(0.5f, -3.0f, 2.2f, 0.0f, 0.0f, 0.3f, 45.0f), 160, 120);
  VisibilityRaster one, three;
  tbb::task_arena(1).execute([&] { one = build_visibility_raster(*s.accel, frame); });
  tbb::task_arena(3).execute([&] { three = build_visibility_raster(*s.accel, frame); });
  assert_int_equal(one.triangles.size(), three.triangles.size());
  assert_memory_equal(one.triangles.data(), three.triangles.data(), one.triangles.size() * sizeof(RasterTriangle));
  assert_true(one.bin_start == three.bin_start && one.bin_triangles == three.bin_triangles);
  assert_true(one.drawn_triangles > 0 && one.drawn_triangles <= one.scene_triangles);
}

// ---- Whole renders ----------------------------------------------------------------

// Adaptive renders with traced and rasterized maps: the pixels that differ at all,
// and by how much.
void check_render(const char* name, const TestScene& s, const CameraParams& cam, int w, int h, int max_pixels) {
  for (AaMode mode : {AaMode::kAdaptive, AaMode::kAdaptiveHigh}) {
    RenderParams params;
    params.aa_mode = mode;
    params.seed = 11;
    params.ambient[0] = params.ambient[1] = params.ambient[2] = 0.2f;
    Framebuffer traced(w, h), drawn(w, h);
    RenderOptions options = best_render_options();
    options.visibility = VisibilityMethod::kTrace;
    tbb::task_arena arena(2);
    RenderStats st, sd;
    arena.execute([&] { st = render_frame(s.rs, cam, params, traced, options); });
    options.visibility = VisibilityMethod::kRaster;
    arena.execute([&] { sd = render_frame(s.rs, cam, params, drawn, options); });
    int differ = 0;
    double worst = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 4; ++c) {
          const double d = std::fabs(double(traced.pixel(x, y)[c]) - double(drawn.pixel(x, y)[c]));
          worst = std::max(worst, d);
          if (d > 0.0) {
            ++differ;
            break;
          }
        }
    std::printf("%s %s: %d of %d pixels differ (max %.3g), refined %llu / %llu, map samples %llu / %llu\n", name,
                aa_mode_name(mode), differ, w * h, worst, (unsigned long long)st.refined_pixels,
                (unsigned long long)sd.refined_pixels, (unsigned long long)st.visibility_rays,
                (unsigned long long)sd.visibility_rays);
    assert_true(differ <= max_pixels);
    assert_false(st.visibility_rasterized);
    assert_true(sd.visibility_rasterized);
    assert_int_equal(st.visibility_rays, sd.visibility_rays);
    assert_true(st.refined_pixels > 0);
  }
}

void test_render_matches_traced(void**) {
  check_render("floor and sphere", floor_and_sphere(), camera(0.0f, -2.0f, 1.6f, 0.0f, 0.0f, 0.3f, 40.0f), 150, 100, 8);
  check_render("transformed instances", transformed_instances(), camera(0.5f, -3.0f, 2.2f, 0.0f, 0.0f, 0.3f, 45.0f),
               160, 120, 12);
  check_render("closed room", closed_room(), camera(2.2f, -1.8f, 1.7f, -1.0f, 1.0f, 1.0f, 75.0f), 140, 100, 8);
  // A thin lens: both maps use the pinhole ray through the lens centre.
  CameraParams lens = camera(0.0f, -2.0f, 1.6f, 0.0f, 0.0f, 0.3f, 40.0f);
  lens.type = CameraType::kThinLens;
  lens.aperture_radius = 0.03f;
  check_render("thin lens", floor_and_sphere(), lens, 150, 100, 8);
}

// The default (kAuto) rasterizes when the maps have at least 2 samples per triangle
// in view, and gives the image of the method it picks.
void test_auto_rule(void**) {
  TestScene dense;
  dense.add(sphere(1.0f, 256, 128), 0);  // 65024 triangles
  add_light(dense);
  dense.commit();
  const CameraParams cam = camera(0.0f, -3.0f, 0.5f, 0.0f, 0.0f, 0.0f, 45.0f);
  // 128 x 96 at S = 4: 196608 samples, 3.0 a triangle; 48 x 36: 27648, 0.43 a triangle.
  assert_true(prefer_visibility_raster(*dense.accel, make_camera_frame(cam, 128, 96), 4));
  assert_false(prefer_visibility_raster(*dense.accel, make_camera_frame(cam, 48, 36), 4));
  assert_false(prefer_visibility_raster(*dense.accel, make_camera_frame(cam, 48, 36), 6));  // 62208: 0.96
  // Turned away, nothing is in view: rasterizing costs nothing.
  const CameraParams away = camera(0.0f, -3.0f, 0.5f, 0.0f, -6.0f, 0.5f, 45.0f);
  assert_int_equal(visibility_raster_candidates(*dense.accel, make_camera_frame(away, 48, 36)), 0);
  assert_true(prefer_visibility_raster(*dense.accel, make_camera_frame(away, 48, 36), 4));
  for (const auto& [w, h, raster] : {std::tuple{128, 96, true}, std::tuple{48, 36, false}}) {
    RenderParams params;
    params.aa_mode = AaMode::kAdaptive;
    Framebuffer automatic(w, h), chosen(w, h);
    RenderOptions options = best_render_options();
    RenderStats sa, sc;
    sa = render_frame(dense.rs, cam, params, automatic, options);
    options.visibility = raster ? VisibilityMethod::kRaster : VisibilityMethod::kTrace;
    sc = render_frame(dense.rs, cam, params, chosen, options);
    assert_true(sa.visibility_rasterized == raster && sc.visibility_rasterized == raster);
    for (int y = 0; y < h; ++y) assert_memory_equal(automatic.rgba_row(y), chosen.rgba_row(y), sizeof(float) * 4 * w);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_grid_floor_and_sphere),     cmocka_unit_test(test_grid_transformed_instances),
      cmocka_unit_test(test_grid_across_camera_plane),  cmocka_unit_test(test_grid_inside_closed_room),
      cmocka_unit_test(test_grid_demo_scene),           cmocka_unit_test(test_shared_edges_leave_no_gap),
      cmocka_unit_test(test_raster_any_thread_count),
      cmocka_unit_test(test_render_matches_traced),    cmocka_unit_test(test_auto_rule),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
