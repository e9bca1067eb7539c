// `coray demo`: the bundled demo scene traced through the C API with 16-ray packets
// (4x4 pixels): primary packets, then shadow packets from the point light (a common
// origin) to the hit points, Lambertian shading. Writes EXR (linear) and PNG (sRGB).
// Until the full renderer lands this is the ray-tracing core's showcase.
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "c_api/coray.h"
#include "cli/commands.h"
#include "image/image_io.h"
#include "io/mesh_file.h"

namespace coray::cli {

namespace {

struct Options {
  std::string exr = "demo.exr";
  std::string png;
  int width = 1024;
  int height = 768;
  int threads = 0;
  std::string isa = "auto";
};

#define DEMO_CHECK(call)                                                           \
  do {                                                                             \
    if ((call) != CORAY_OK) {                                                      \
      std::fprintf(stderr, "coray demo: %s\n", coray_last_error());                \
      return nullptr;                                                              \
    }                                                                              \
  } while (0)

CorayGeometry make_mesh(CorayDevice device, const std::vector<float>& v, const std::vector<uint32_t>& idx) {
  CorayGeometry g = nullptr;
  DEMO_CHECK(coray_geometry_create(device, &g));
  DEMO_CHECK(coray_geometry_set_vertices(g, v.data(), v.size() / 3, 0, CORAY_BUFFER_COPY));
  DEMO_CHECK(coray_geometry_set_indices(g, idx.data(), idx.size() / 3, 0, CORAY_BUFFER_COPY));
  DEMO_CHECK(coray_geometry_commit(g));
  return g;
}

// A UV sphere, used in place of the bunny when glmark2-data is not installed.
TriangleMeshData make_sphere(int rings, int segments) {
  TriangleMeshData m;
  for (int r = 0; r <= rings; ++r) {
    float theta = float(M_PI) * r / rings;
    for (int s = 0; s < segments; ++s) {
      float phi = 2.0f * float(M_PI) * s / segments;
      m.positions.insert(m.positions.end(),
                         {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)});
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      uint32_t a = r * segments + s, b = r * segments + (s + 1) % segments;
      uint32_t c = a + segments, d = b + segments;
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  return m;
}

struct Vec {
  float x, y, z;
};
Vec sub(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec normalize(Vec a) {
  float l = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  return l > 0 ? Vec{a.x / l, a.y / l, a.z / l} : a;
}
Vec cross(Vec a, Vec b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
float dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }

uint8_t to_srgb8(float linear) {
  float c = linear <= 0 ? 0.0f : linear >= 1 ? 1.0f : linear;
  float s = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  return uint8_t(std::lround(s * 255.0f));
}

struct DemoScene {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
  std::vector<void*> objects;
  uint64_t triangles = 0;
  bool bunny = false;
  ~DemoScene() {
    for (void* o : objects) coray_release(o);
    coray_release(scene);
    coray_release(device);
  }
};

CorayScene build_scene(DemoScene& demo) {
  CorayDevice device = demo.device;
  DEMO_CHECK(coray_scene_create(device, &demo.scene));
  // Room: floor and three walls, 10 x 10 x 5.
  std::vector<float> room = {-5, 0, -5, 5, 0, -5, 5, 0, 5, -5, 0, 5,   // floor 0-3
                             -5, 5, -5, 5, 5, -5, -5, 5, 5, 5, 5, 5};  // top 4-7
  std::vector<uint32_t> room_idx = {0, 2, 1, 0, 3, 2,  3, 6, 7, 3, 7, 2,  // floor, back wall (z = 5)
                                    0, 4, 6, 0, 6, 3,  1, 2, 7, 1, 7, 5};  // left, right walls
  CorayGeometry room_geometry = make_mesh(device, room, room_idx);
  if (!room_geometry) return nullptr;
  demo.objects.push_back(room_geometry);

  TriangleMeshData model;
  try {
    model = load_obj_mesh(kSystemBunnyPath);
    demo.bunny = true;
  } catch (const std::exception&) {
    model = make_sphere(96, 192);
  }
  // Normalise the model to unit height standing on y = 0, centred on x, z.
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (std::size_t i = 0; i < model.positions.size(); ++i) {
    lo[i % 3] = std::fmin(lo[i % 3], model.positions[i]);
    hi[i % 3] = std::fmax(hi[i % 3], model.positions[i]);
  }
  float scale = 1.0f / (hi[1] - lo[1]);
  for (std::size_t i = 0; i < model.positions.size(); i += 3) {
    model.positions[i] = (model.positions[i] - 0.5f * (lo[0] + hi[0])) * scale;
    model.positions[i + 1] = (model.positions[i + 1] - lo[1]) * scale;
    model.positions[i + 2] = (model.positions[i + 2] - 0.5f * (lo[2] + hi[2])) * scale;
  }
  CorayGeometry model_geometry = make_mesh(device, model.positions, model.indices);
  if (!model_geometry) return nullptr;
  demo.objects.push_back(model_geometry);

  auto place = [&](CorayGeometry g, const float m[12]) -> bool {
    CorayInstance inst = nullptr;
    uint32_t id;
    if (coray_instance_create(device, g, &inst) != CORAY_OK) return false;
    demo.objects.push_back(inst);
    if (coray_instance_set_transform(inst, m) != CORAY_OK) return false;
    return coray_scene_attach_instance(demo.scene, inst, &id) == CORAY_OK;
  };
  const float identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  bool ok = place(room_geometry, identity);
  // Three models: a big one in the middle, two smaller turned ones beside it.
  for (int k = 0; k < 3; ++k) {
    float s = k == 0 ? 2.5f : 1.4f;
    float angle = k == 0 ? -2.2f : (k == 1 ? 1.9f : -1.2f);
    float tx = k == 0 ? 0.0f : (k == 1 ? -2.6f : 2.6f), tz = k == 0 ? 0.0f : 1.2f;
    float c = std::cos(angle) * s, sn = std::sin(angle) * s;
    const float m[12] = {c, 0, sn, tx, 0, s, 0, 0, -sn, 0, c, tz};
    ok = ok && place(model_geometry, m);
  }
  if (!ok) {
    std::fprintf(stderr, "coray demo: %s\n", coray_last_error());
    return nullptr;
  }
  DEMO_CHECK(coray_scene_commit(demo.scene));
  demo.triangles = room_idx.size() / 3 + 3 * model.triangle_count();
  return demo.scene;
}

}  // namespace

int run_demo(int argc, char** argv) {
  Options opt;
  for (int i = 1; i < argc; ++i) {
    auto next = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "coray demo: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    if (!std::strcmp(argv[i], "-o")) opt.exr = next("-o");
    else if (!std::strcmp(argv[i], "--png")) opt.png = next("--png");
    else if (!std::strcmp(argv[i], "--width")) opt.width = std::atoi(next("--width"));
    else if (!std::strcmp(argv[i], "--height")) opt.height = std::atoi(next("--height"));
    else if (!std::strcmp(argv[i], "--threads")) opt.threads = std::atoi(next("--threads"));
    else if (!std::strcmp(argv[i], "--isa")) opt.isa = next("--isa");
    else {
      std::fprintf(stderr, "coray demo: unknown option '%s'\n", argv[i]);
      return 2;
    }
  }
  if (opt.width <= 0 || opt.height <= 0 || opt.width > 16384 || opt.height > 16384) {
    std::fprintf(stderr, "coray demo: --width/--height must be in 1..16384\n");
    return 2;
  }
  DemoScene demo;
  std::string config = "isa=" + opt.isa + ",threads=" + std::to_string(opt.threads);
  if (coray_device_create(config.c_str(), &demo.device) != CORAY_OK) {
    std::fprintf(stderr, "coray demo: %s\n", coray_last_error());
    return 1;
  }
  auto t0 = std::chrono::steady_clock::now();
  CorayScene scene = build_scene(demo);
  if (!scene) return 1;
  auto t1 = std::chrono::steady_clock::now();

  const int W = opt.width, H = opt.height;
  const Vec eye{0.0f, 2.0f, -4.6f}, target{0.0f, 1.0f, 0.5f}, light{-2.0f, 4.5f, -2.5f};
  const Vec forward = normalize(sub(target, eye));
  const Vec right = normalize(cross(Vec{0, 1, 0}, forward));
  const Vec up = cross(forward, right);
  const float tan_half = std::tan(0.5f * 62.0f * float(M_PI) / 180.0f);
  const float aspect = float(W) / float(H);
  std::vector<float> rgba(std::size_t(W) * H * 4, 0.0f);
  std::atomic<uint64_t> rays{0};
  std::atomic<int> errors{0};
  const float palette[4][3] = {{0.75f, 0.72f, 0.68f}, {0.85f, 0.55f, 0.35f}, {0.4f, 0.6f, 0.85f}, {0.5f, 0.8f, 0.5f}};
  const float light_intensity = 60.0f;

  int threads = opt.threads > 0 ? opt.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  auto t2 = std::chrono::steady_clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range2d<int>(0, (H + 3) / 4, 4, 0, (W + 3) / 4, 16),
                      [&](const tbb::blocked_range2d<int>& r) {
      alignas(64) CorayRay16 primary;
      alignas(64) CorayHit16 hit;
      alignas(64) CorayRay16 shadow;
      int32_t valid[16], shadow_valid[16], occluded[16];
      uint64_t local_rays = 0;
      for (int by = r.rows().begin(); by < r.rows().end(); ++by)
        for (int bx = r.cols().begin(); bx < r.cols().end(); ++bx) {
          for (int k = 0; k < 16; ++k) {
            int x = bx * 4 + (k & 3), y = by * 4 + (k >> 2);
            valid[k] = (x < W && y < H) ? -1 : 0;
            float px = (2.0f * (float(x) + 0.5f) / float(W) - 1.0f) * tan_half * aspect;
            float py = (1.0f - 2.0f * (float(y) + 0.5f) / float(H)) * tan_half;
            Vec d{forward.x + px * right.x + py * up.x, forward.y + px * right.y + py * up.y,
                  forward.z + px * right.z + py * up.z};
            primary.org_x[k] = eye.x; primary.org_y[k] = eye.y; primary.org_z[k] = eye.z;
            primary.dir_x[k] = d.x; primary.dir_y[k] = d.y; primary.dir_z[k] = d.z;
            primary.tnear[k] = 0.0f; primary.tfar[k] = INFINITY;
          }
          if (coray_intersect16(valid, scene, &primary, &hit) != CORAY_OK) errors++;
          for (int k = 0; k < 16; ++k) {
            shadow_valid[k] = (valid[k] && hit.geometry_id[k] != CORAY_INVALID_ID) ? -1 : 0;
            local_rays += valid[k] ? 1 : 0;
            if (!shadow_valid[k]) continue;
            Vec p{eye.x + hit.t[k] * primary.dir_x[k], eye.y + hit.t[k] * primary.dir_y[k],
                  eye.z + hit.t[k] * primary.dir_z[k]};
            shadow.org_x[k] = light.x; shadow.org_y[k] = light.y; shadow.org_z[k] = light.z;
            shadow.dir_x[k] = p.x - light.x; shadow.dir_y[k] = p.y - light.y; shadow.dir_z[k] = p.z - light.z;
            shadow.tnear[k] = 0.0f; shadow.tfar[k] = 0.999f;
            local_rays++;
          }
          if (coray_occluded16(shadow_valid, scene, &shadow, occluded) != CORAY_OK) errors++;
          for (int k = 0; k < 16; ++k) {
            if (!valid[k]) continue;
            int x = bx * 4 + (k & 3), y = by * 4 + (k >> 2);
            float* out = &rgba[(std::size_t(y) * W + x) * 4];
            out[3] = 1.0f;
            if (!shadow_valid[k]) continue;
            Vec n = normalize(Vec{hit.Ng_x[k], hit.Ng_y[k], hit.Ng_z[k]});
            Vec view{primary.dir_x[k], primary.dir_y[k], primary.dir_z[k]};
            if (dot(n, view) > 0) n = Vec{-n.x, -n.y, -n.z};
            Vec to_light{-shadow.dir_x[k], -shadow.dir_y[k], -shadow.dir_z[k]};
            float dist2 = dot(to_light, to_light);
            float cosine = std::fmax(0.0f, dot(n, normalize(to_light)));
            float direct = occluded[k] ? 0.0f : light_intensity * cosine / dist2;
            int material = hit.instance_id[k] == 0 ? 0 : 1 + int(hit.instance_id[k] % 3);
            for (int c = 0; c < 3; ++c)
              out[c] = palette[material][c] * float(M_1_PI) * (direct + 0.08f * float(M_PI));
          }
        }
      rays += local_rays;
    });
  });
  auto t3 = std::chrono::steady_clock::now();
  if (errors) {
    std::fprintf(stderr, "coray demo: %d packet queries failed: %s\n", errors.load(), coray_last_error());
    return 1;
  }
  try {
    write_exr(opt.exr, rgba.data(), W, H, ExrPixelType::kHalf);
    if (!opt.png.empty()) {
      std::vector<uint8_t> rgba8(rgba.size());
      for (std::size_t i = 0; i < rgba.size(); ++i) rgba8[i] = (i % 4 == 3) ? 255 : to_srgb8(rgba[i]);
      write_png(opt.png, rgba8.data(), W, H);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coray demo: %s\n", e.what());
    return 1;
  }
  double build_s = std::chrono::duration<double>(t1 - t0).count();
  double trace_s = std::chrono::duration<double>(t3 - t2).count();
  int64_t width = 0;
  coray_device_get_property(demo.device, CORAY_DEVICE_PROPERTY_NATIVE_WIDTH, &width);
  std::printf("coray demo: %dx%d, %llu triangles (%s), %d threads, %lld-lane kernels\n", W, H,
              (unsigned long long)demo.triangles, demo.bunny ? "3 Stanford bunnies" : "3 spheres: glmark2-data not installed",
              threads, (long long)width);
  std::printf("  scene build %.3f s, trace %.3f s, %llu rays (primary + shadow), %.1f Mrays/s\n", build_s,
              trace_s, (unsigned long long)rays.load(), double(rays.load()) / trace_s * 1e-6);
  std::printf("  wrote %s%s%s\n", opt.exr.c_str(), opt.png.empty() ? "" : " and ", opt.png.c_str());
  return 0;
}

}  // namespace coray::cli
