// ray_bench — throughput of coray's ray queries (Mrays/s) by SIMD width, ray kind,
// scene and thread count, build times, and Embree 3 on exactly the same rays.
//
//   ray_bench [--quick] [--out DIR] [--width W] [--height H] [--repeat N]
//             [--build-repeat N] [--budget SECONDS] [--incoherent N] [--mesh FILE]
//             [--scenes a,b,c] [--no-embree]
//
// Writes DIR/rays.csv, DIR/build.csv, DIR/agreement.csv and DIR/machine.txt and prints
// a table. Every time is the best of --repeat runs (a config stops repeating once its
// runs took --budget seconds). Ray generation, packet set-up and scene builds are
// outside the timed region. Only active lanes count as rays.
//
// Ray kinds (generated once into arrays, then fed to every engine):
//   primary     pinhole camera, one ray per pixel, ordered in 8x8 pixel tiles and
//               Morton order inside a tile, so packets of 4 / 8 / 16 consecutive rays
//               cover 2x2 / 4x2 / 4x4 pixels;
//   shadow      from a point light (the common origin of every packet) to each primary
//               hit point, tfar = 1 - 1e-3 with dir = hit - light (just short of the
//               hit), traced with the occlusion queries; pixels whose primary ray
//               missed are inactive lanes;
//   incoherent  uniform random origins in the scene bounds, uniform random directions.
//
// Engines: coray W=1 (isa=scalar, coray_intersect1), W=4 (isa=sse4, coray_intersect4),
// W=8 (isa=avx2, coray_intersect8), W=16 (isa=avx512, or isa=avx2 running 16-lane
// packets as 2x8), coray-packets (coray_intersect_packets16 / coray_occluded_packets16
// on the W=16 device, each task's packets in one call: runs of four packets, an 8x8
// tile, traced as one frustum), coray-stream (coray_intersect_stream /
// coray_occluded_stream at the widest ISA, 4096 rays a call); embree (rtcIntersect1/4/8/16, rtcOccluded1/4/8/16
// on the same instanced scene); embree-flat (bunny only: the mesh directly in the
// scene, no instance level: Embree's best case).
//
// Agreement: fraction of active rays whose result equals the reference (Embree
// rtcIntersect1/rtcOccluded1 on the instanced scene when built with Embree, else coray
// isa=scalar intersect1): same hit/miss and, for hits, the same primitive and
// instance id; for occlusion the same occluded flag. max_rel_t_diff: largest
// |t - t_ref| / t_ref over agreeing hits.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include "coray/coray.h"
#include "embree_memory.h"
#include "io/mesh_file.h"

#ifdef CORAY_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace {

using Clock = std::chrono::steady_clock;
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr uint32_t kInvalid = 0xFFFFFFFFu;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// ----------------------------------------------------------------------------------
// Options

struct Options {
  bool quick = false;
  std::string out = "build/bench";
  int width = 1024, height = 768;
  int repeat = 5;
  int build_repeat = 5;
  double budget = 1.5;     // seconds of repeated runs per config before it stops
  double min_total = 0.4;  // seconds: short configs repeat beyond --repeat up to this
  size_t incoherent = 0;   // 0: width * height / 2
  std::string mesh = coray::kSystemBunnyPath;
  std::vector<std::string> scenes;  // empty: all
  bool embree = true;
};

[[noreturn]] void usage(const char* message) {
  std::fprintf(stderr, "ray_bench: %s\n", message);
  std::fprintf(stderr,
               "usage: ray_bench [--quick] [--out DIR] [--width W] [--height H] [--repeat N]\n"
               "                 [--build-repeat N] [--budget S] [--incoherent N] [--mesh FILE]\n"
               "                 [--scenes bunny,bunny64,bunny16ring] [--no-embree]\n");
  std::exit(2);
}

Options parse_options(int argc, char** argv) {
  Options o;
  bool size_given = false, repeat_given = false, build_repeat_given = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    auto positive = [&](const std::string& v) {
      char* end = nullptr;
      long n = std::strtol(v.c_str(), &end, 10);
      if (!end || *end || n <= 0) usage(("bad value for " + a + ": " + v).c_str());
      return n;
    };
    if (a == "--quick") o.quick = true;
    else if (a == "--out") o.out = value();
    else if (a == "--width") o.width = int(positive(value())), size_given = true;
    else if (a == "--height") o.height = int(positive(value())), size_given = true;
    else if (a == "--repeat") o.repeat = int(positive(value())), repeat_given = true;
    else if (a == "--build-repeat") o.build_repeat = int(positive(value())), build_repeat_given = true;
    else if (a == "--budget") o.budget = std::atof(value().c_str());
    else if (a == "--incoherent") o.incoherent = size_t(positive(value()));
    else if (a == "--mesh") o.mesh = value();
    else if (a == "--no-embree") o.embree = false;
    else if (a == "--scenes") {
      std::stringstream ss(value());
      for (std::string s; std::getline(ss, s, ',');)
        if (!s.empty()) o.scenes.push_back(s);
    } else if (a == "--help" || a == "-h") usage("help");
    else usage(("unknown option " + a).c_str());
  }
  if (o.quick) {
    if (!size_given) o.width = 128, o.height = 96;
    if (!repeat_given) o.repeat = 1;
    if (!build_repeat_given) o.build_repeat = 1;
    o.min_total = 0;
  }
  if (o.incoherent == 0) o.incoherent = std::max<size_t>(size_t(o.width) * o.height / 2, 16);
  return o;
}

// ----------------------------------------------------------------------------------
// Small math

struct V3 {
  float x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(float s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 normalize(V3 a) { return (1.0f / std::sqrt(dot(a, a))) * a; }

// Row-major 3x4 affine map, as coray_instance_set_transform and Embree's
// RTC_FORMAT_FLOAT3X4_ROW_MAJOR take it.
using Xfm = std::array<float, 12>;

Xfm identity() { return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}; }
Xfm translate(V3 t) { return {1, 0, 0, t.x, 0, 1, 0, t.y, 0, 0, 1, t.z}; }
Xfm scale(float s) { return {s, 0, 0, 0, 0, s, 0, 0, 0, 0, s, 0}; }
Xfm rotate_y(float a) {
  float c = std::cos(a), s = std::sin(a);
  return {c, 0, s, 0, 0, 1, 0, 0, -s, 0, c, 0};
}
Xfm rotate_x(float a) {
  float c = std::cos(a), s = std::sin(a);
  return {1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0};
}
Xfm operator*(const Xfm& a, const Xfm& b) {  // a after b
  Xfm r{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      r[i * 4 + j] = a[i * 4 + 0] * b[0 * 4 + j] + a[i * 4 + 1] * b[1 * 4 + j] + a[i * 4 + 2] * b[2 * 4 + j];
    r[i * 4 + 3] = a[i * 4 + 0] * b[3] + a[i * 4 + 1] * b[7] + a[i * 4 + 2] * b[11] + a[i * 4 + 3];
  }
  return r;
}
V3 apply(const Xfm& m, V3 p) {
  return {m[0] * p.x + m[1] * p.y + m[2] * p.z + m[3], m[4] * p.x + m[5] * p.y + m[6] * p.z + m[7],
          m[8] * p.x + m[9] * p.y + m[10] * p.z + m[11]};
}

struct Bounds {
  V3 lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
  void grow(V3 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  V3 center() const { return 0.5f * (lo + hi); }
  float radius() const { return 0.5f * std::sqrt(dot(hi - lo, hi - lo)); }
};

// ----------------------------------------------------------------------------------
// Scenes (all instances of the one mesh)

struct SceneDesc {
  std::string name;
  std::vector<Xfm> transforms;
  V3 view_dir;   // from the scene center towards the camera
  float zoom = 1; // camera distance relative to fitting the bounding sphere
  Bounds bounds; // world bounds (of the transformed mesh boxes)
  uint64_t triangles = 0;
};

SceneDesc make_scene(const std::string& name, const Bounds& mesh_bounds, size_t mesh_triangles) {
  SceneDesc d;
  d.name = name;
  const V3 c = mesh_bounds.center();
  const V3 ext = mesh_bounds.hi - mesh_bounds.lo;
  const float size = std::max({ext.x, ext.y, ext.z});
  const Xfm center_at_origin = translate(-1.0f * c);
  if (name == "bunny") {
    d.transforms = {identity()};
    d.view_dir = normalize({0.3f, 0.25f, 1.0f});
    d.zoom = 0.75f;
  } else if (name == "bunny64") {  // 4x4x4 grid, some rotated, scaled 0.7 .. 1.0
    const float spacing = 1.25f * size;
    for (int k = 0; k < 4; ++k)
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          const int n = i + 4 * j + 16 * k;
          Xfm m = scale(0.7f + 0.1f * float(n % 4));
          if (n % 3 == 1) m = rotate_y(0.8f * float(n)) * m;
          if (n % 5 == 2) m = rotate_x(0.6f) * m;
          V3 p = {spacing * (float(i) - 1.5f), spacing * (float(j) - 1.5f), spacing * (float(k) - 1.5f)};
          d.transforms.push_back(translate(p) * m * center_at_origin);
        }
    d.view_dir = normalize({0.9f, 0.6f, 1.3f});
    d.zoom = 0.85f;
  } else if (name == "bunny16ring") {  // 16 bunnies on a ring, each facing the centre
    const int n = 16;
    const float radius = 1.3f * size * float(n) / (2.0f * float(M_PI));
    for (int i = 0; i < n; ++i) {
      const float a = 2.0f * float(M_PI) * float(i) / float(n);
      V3 p = {radius * std::cos(a), 0.0f, radius * std::sin(a)};
      d.transforms.push_back(translate(p) * rotate_y(-a - 0.5f * float(M_PI)) * center_at_origin);
    }
    d.view_dir = normalize({0.0f, 0.3f, 1.0f});
    d.zoom = 0.55f;
  } else {
    std::fprintf(stderr, "ray_bench: unknown scene '%s'\n", name.c_str());
    std::exit(2);
  }
  for (const Xfm& m : d.transforms) {
    for (int corner = 0; corner < 8; ++corner) {
      V3 p = {(corner & 1) ? mesh_bounds.hi.x : mesh_bounds.lo.x, (corner & 2) ? mesh_bounds.hi.y : mesh_bounds.lo.y,
              (corner & 4) ? mesh_bounds.hi.z : mesh_bounds.lo.z};
      d.bounds.grow(apply(m, p));
    }
  }
  d.triangles = uint64_t(mesh_triangles) * d.transforms.size();
  return d;
}

// ----------------------------------------------------------------------------------
// Rays

struct RaySet {
  std::string kind;
  bool occlusion = false;
  bool coherent = true;
  size_t slot_count = 0;              // a multiple of 16
  std::vector<CorayRay> slot_rays;    // per slot
  std::vector<int32_t> active;        // per slot: -1 active, 0 not a ray
  std::vector<uint32_t> active_slots; // the active slots in order
  std::vector<CorayRay> compact;      // their rays (W=1 and the stream API)
  size_t rays() const { return compact.size(); }
  void resize(size_t n) {
    slot_count = (n + 15) / 16 * 16;
    slot_rays.assign(slot_count, CorayRay{0, 0, 0, 0, 0, 0, 1, 0});
    active.assign(slot_count, 0);
  }
  void finalize() {
    active_slots.clear();
    compact.clear();
    for (size_t s = 0; s < slot_count; ++s)
      if (active[s]) {
        active_slots.push_back(uint32_t(s));
        compact.push_back(slot_rays[s]);
      }
  }
};

uint32_t morton8x8(uint32_t x, uint32_t y) {  // x, y in [0, 8)
  return (x & 1) | ((y & 1) << 1) | ((x & 2) << 1) | ((y & 2) << 2) | ((x & 4) << 2) | ((y & 4) << 3);
}

// Primary rays: slot = tile * 64 + morton(x % 8, y % 8), tiles in row-major order.
RaySet make_primary(const SceneDesc& scene, int width, int height) {
  RaySet set;
  set.kind = "primary";
  const int tiles_x = (width + 7) / 8, tiles_y = (height + 7) / 8;
  set.resize(size_t(tiles_x) * tiles_y * 64);
  const V3 center = scene.bounds.center();
  const float fovy = 40.0f * float(M_PI) / 180.0f;
  const float tan_half = std::tan(0.5f * fovy);
  const float aspect = float(width) / float(height);
  const float fit = scene.bounds.radius() / std::sin(0.5f * fovy * std::min(1.0f, aspect));
  const V3 eye = center + (scene.zoom * fit) * scene.view_dir;
  const V3 fwd = -1.0f * scene.view_dir;
  const V3 right = normalize(cross(fwd, {0, 1, 0}));
  const V3 up = cross(right, fwd);
  for (int ty = 0; ty < tiles_y; ++ty)
    for (int tx = 0; tx < tiles_x; ++tx)
      for (uint32_t y = 0; y < 8; ++y)
        for (uint32_t x = 0; x < 8; ++x) {
          const int px = tx * 8 + int(x), py = ty * 8 + int(y);
          if (px >= width || py >= height) continue;
          const size_t slot = (size_t(ty) * tiles_x + tx) * 64 + morton8x8(x, y);
          const float u = ((float(px) + 0.5f) / float(width) * 2.0f - 1.0f) * tan_half * aspect;
          const float v = (1.0f - (float(py) + 0.5f) / float(height) * 2.0f) * tan_half;
          const V3 d = normalize(fwd + u * right + v * up);
          set.slot_rays[slot] = {eye.x, eye.y, eye.z, 0.0f, d.x, d.y, d.z, kInf};
          set.active[slot] = -1;
        }
  set.finalize();
  return set;
}

struct HitRec {
  float t;
  uint32_t prim;  // primitive id; for occlusion queries: the occluded flag
  uint32_t inst;
};

V3 light_position(const SceneDesc& scene) {
  const float r = scene.bounds.radius();
  return scene.bounds.center() + r * V3{0.8f, 1.6f, 1.1f};
}

// Shadow rays: same slots as the primary rays; active where the reference primary
// ray hit.
RaySet make_shadow(const SceneDesc& scene, const RaySet& primary, const std::vector<HitRec>& primary_hits) {
  RaySet set;
  set.kind = "shadow";
  set.occlusion = true;
  set.resize(primary.slot_count);
  const V3 light = light_position(scene);
  for (size_t s = 0; s < primary.slot_count; ++s) {
    if (!primary.active[s] || primary_hits[s].prim == kInvalid) continue;
    const CorayRay& r = primary.slot_rays[s];
    const float t = primary_hits[s].t;
    const V3 p = {r.org_x + t * r.dir_x, r.org_y + t * r.dir_y, r.org_z + t * r.dir_z};
    const V3 d = p - light;
    set.slot_rays[s] = {light.x, light.y, light.z, 0.0f, d.x, d.y, d.z, 1.0f - 1e-3f};
    set.active[s] = -1;
  }
  set.finalize();
  return set;
}

RaySet make_incoherent(const SceneDesc& scene, size_t count) {
  RaySet set;
  set.kind = "incoherent";
  set.coherent = false;
  set.resize(count);
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  const Bounds& b = scene.bounds;
  for (size_t s = 0; s < count; ++s) {
    const V3 o = {b.lo.x + u01(rng) * (b.hi.x - b.lo.x), b.lo.y + u01(rng) * (b.hi.y - b.lo.y),
                  b.lo.z + u01(rng) * (b.hi.z - b.lo.z)};
    const float z = 2.0f * u01(rng) - 1.0f, phi = 2.0f * float(M_PI) * u01(rng);
    const float rxy = std::sqrt(std::max(0.0f, 1.0f - z * z));
    set.slot_rays[s] = {o.x, o.y, o.z, 0.0f, rxy * std::cos(phi), rxy * std::sin(phi), z, kInf};
    set.active[s] = -1;
  }
  set.finalize();
  return set;
}

// ----------------------------------------------------------------------------------
// Packets

template <int W> struct CorayPacket;
template <> struct CorayPacket<4> {
  using Ray = CorayRay4;
  using Hit = CorayHit4;
  static constexpr const char* kIntersect = "coray_intersect4";
  static constexpr const char* kOccluded = "coray_occluded4";
  static CorayStatus intersect(const int32_t* v, CorayScene s, const Ray* r, Hit* h) { return coray_intersect4(v, s, r, h); }
  static CorayStatus occluded(const int32_t* v, CorayScene s, const Ray* r, int32_t* o) { return coray_occluded4(v, s, r, o); }
};
template <> struct CorayPacket<8> {
  using Ray = CorayRay8;
  using Hit = CorayHit8;
  static constexpr const char* kIntersect = "coray_intersect8";
  static constexpr const char* kOccluded = "coray_occluded8";
  static CorayStatus intersect(const int32_t* v, CorayScene s, const Ray* r, Hit* h) { return coray_intersect8(v, s, r, h); }
  static CorayStatus occluded(const int32_t* v, CorayScene s, const Ray* r, int32_t* o) { return coray_occluded8(v, s, r, o); }
};
template <> struct CorayPacket<16> {
  using Ray = CorayRay16;
  using Hit = CorayHit16;
  static constexpr const char* kIntersect = "coray_intersect16";
  static constexpr const char* kOccluded = "coray_occluded16";
  static CorayStatus intersect(const int32_t* v, CorayScene s, const Ray* r, Hit* h) { return coray_intersect16(v, s, r, h); }
  static CorayStatus occluded(const int32_t* v, CorayScene s, const Ray* r, int32_t* o) { return coray_occluded16(v, s, r, o); }
};

// Packets of W consecutive slots; packets without an active lane are left out.
template <int W> struct PacketSet {
  std::vector<typename CorayPacket<W>::Ray> rays;  // std::allocator honours alignas
  std::vector<std::array<int32_t, W>> valid;
  std::vector<uint32_t> base;                      // first slot of the packet
  explicit PacketSet(const RaySet& set) {
    for (size_t p = 0; p < set.slot_count / W; ++p) {
      std::array<int32_t, W> v{};
      bool any = false;
      for (int i = 0; i < W; ++i) any |= (v[i] = set.active[p * W + i]) != 0;
      if (!any) continue;
      typename CorayPacket<W>::Ray r{};
      for (int i = 0; i < W; ++i) {
        const CorayRay& s = set.slot_rays[p * W + i];
        r.org_x[i] = s.org_x, r.org_y[i] = s.org_y, r.org_z[i] = s.org_z, r.tnear[i] = s.tnear;
        r.dir_x[i] = s.dir_x, r.dir_y[i] = s.dir_y, r.dir_z[i] = s.dir_z, r.tfar[i] = s.tfar;
      }
      rays.push_back(r);
      valid.push_back(v);
      base.push_back(uint32_t(p * W));
    }
  }
  size_t size() const { return rays.size(); }
};

struct AllPackets {
  PacketSet<4> p4;
  PacketSet<8> p8;
  PacketSet<16> p16;
  explicit AllPackets(const RaySet& s) : p4(s), p8(s), p16(s) {}
  template <int W> const PacketSet<W>& get() const {
    if constexpr (W == 4) return p4;
    else if constexpr (W == 8) return p8;
    else return p16;
  }
};

// ----------------------------------------------------------------------------------
// Running a config

// The first failing call of a run (from any thread).
struct ErrorSink {
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::string message;
  bool ok() const { return !failed.load(std::memory_order_relaxed); }
  void report(const char* function, CorayStatus status) {
    std::lock_guard<std::mutex> lock(mutex);
    if (failed) return;
    message = std::string(function) + ": " + coray_status_name(status) + ": " + coray_last_error();
    failed = true;
  }
  void report(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex);
    if (failed) return;
    message = text;
    failed = true;
  }
};

template <class F> void for_chunks(size_t n, size_t grain, bool parallel, F&& f) {
  if (!parallel) {
    f(size_t(0), n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, std::max<size_t>(grain, 1)),
                    [&](const tbb::blocked_range<size_t>& r) { f(r.begin(), r.end()); });
}

// One way of tracing a ray set: run() traces every ray once (the timed part) and
// returns "" or an error; collect() writes the results of the last run per slot.
struct Config {
  std::string engine;
  int width = 1;
  std::string isa;  // label for the table
  std::function<std::string(bool parallel)> run;
  std::function<void(std::vector<HitRec>&)> collect;
};

constexpr size_t kStreamChunk = 4096;
constexpr int kMaxRuns = 50;  // per config

Config coray_single(CorayScene scene, const RaySet& set, const std::string& isa) {
  auto hits = std::make_shared<std::vector<CorayHit>>(set.rays());
  auto occ = std::make_shared<std::vector<int32_t>>(set.rays());
  Config c{"coray", 1, isa, nullptr, nullptr};
  c.run = [scene, &set, hits, occ](bool parallel) {
    ErrorSink sink;
    for_chunks(set.rays(), 64, parallel, [&](size_t b, size_t e) {
      for (size_t i = b; i < e && sink.ok(); ++i) {
        CorayStatus st = set.occlusion ? coray_occluded1(scene, &set.compact[i], &(*occ)[i])
                                       : coray_intersect1(scene, &set.compact[i], &(*hits)[i]);
        if (st != CORAY_OK) sink.report(set.occlusion ? "coray_occluded1" : "coray_intersect1", st);
      }
    });
    return sink.message;
  };
  c.collect = [&set, hits, occ](std::vector<HitRec>& out) {
    for (size_t i = 0; i < set.rays(); ++i) {
      const CorayHit& h = (*hits)[i];
      out[set.active_slots[i]] = set.occlusion ? HitRec{0, uint32_t((*occ)[i] != 0), 0}
                                               : HitRec{h.t, h.primitive_id, h.instance_id};
    }
  };
  return c;
}

template <int W>
Config coray_packets(CorayScene scene, const RaySet& set, const PacketSet<W>& packets, const std::string& isa) {
  using P = CorayPacket<W>;
  auto hits = std::make_shared<std::vector<typename P::Hit>>(packets.size());
  auto occ = std::make_shared<std::vector<std::array<int32_t, W>>>(packets.size());
  Config c{"coray", W, isa, nullptr, nullptr};
  c.run = [scene, &set, &packets, hits, occ](bool parallel) {
    ErrorSink sink;
    for_chunks(packets.size(), 64 / W, parallel, [&](size_t b, size_t e) {
      for (size_t p = b; p < e && sink.ok(); ++p) {
        CorayStatus st = set.occlusion
                             ? P::occluded(packets.valid[p].data(), scene, &packets.rays[p], (*occ)[p].data())
                             : P::intersect(packets.valid[p].data(), scene, &packets.rays[p], &(*hits)[p]);
        if (st != CORAY_OK) sink.report(set.occlusion ? P::kOccluded : P::kIntersect, st);
      }
    });
    return sink.message;
  };
  c.collect = [&set, &packets, hits, occ](std::vector<HitRec>& out) {
    for (size_t p = 0; p < packets.size(); ++p)
      for (int i = 0; i < W; ++i) {
        if (!packets.valid[p][i]) continue;
        const auto& h = (*hits)[p];
        out[packets.base[p] + i] = set.occlusion ? HitRec{0, uint32_t((*occ)[p][i] != 0), 0}
                                                 : HitRec{h.t[i], h.primitive_id[i], h.instance_id[i]};
      }
  };
  return c;
}

// coray_intersect_packets16 / coray_occluded_packets16: each task's packets in one
// call, so that runs of four (an 8x8 tile) are traced as one frustum.
Config coray_packet_array(CorayScene scene, const RaySet& set, const PacketSet<16>& packets, const std::string& isa) {
  auto hits = std::make_shared<std::vector<CorayHit16>>(packets.size());
  auto occ = std::make_shared<std::vector<std::array<int32_t, 16>>>(packets.size());
  Config c{"coray-packets", 16, isa, nullptr, nullptr};
  c.run = [scene, &set, &packets, hits, occ](bool parallel) {
    ErrorSink sink;
    for_chunks(packets.size(), 4, parallel, [&](size_t b, size_t e) {
      if (!sink.ok() || b == e) return;
      CorayStatus st = set.occlusion
                           ? coray_occluded_packets16(packets.valid[b].data(), scene, &packets.rays[b], (*occ)[b].data(), e - b)
                           : coray_intersect_packets16(packets.valid[b].data(), scene, &packets.rays[b], &(*hits)[b], e - b);
      if (st != CORAY_OK) sink.report(set.occlusion ? "coray_occluded_packets16" : "coray_intersect_packets16", st);
    });
    return sink.message;
  };
  c.collect = [&set, &packets, hits, occ](std::vector<HitRec>& out) {
    for (size_t p = 0; p < packets.size(); ++p)
      for (int i = 0; i < 16; ++i) {
        if (!packets.valid[p][i]) continue;
        const auto& h = (*hits)[p];
        out[packets.base[p] + i] = set.occlusion ? HitRec{0, uint32_t((*occ)[p][i] != 0), 0}
                                                 : HitRec{h.t[i], h.primitive_id[i], h.instance_id[i]};
      }
  };
  return c;
}

Config coray_stream(CorayScene scene, const RaySet& set, int native_width, const std::string& isa) {
  auto hits = std::make_shared<std::vector<CorayHit>>(set.rays());
  auto occ = std::make_shared<std::vector<uint8_t>>(set.rays());
  Config c{"coray-stream", native_width, isa, nullptr, nullptr};
  c.run = [scene, &set, hits, occ](bool parallel) {
    ErrorSink sink;
    const size_t n = set.rays(), chunks = (n + kStreamChunk - 1) / kStreamChunk;
    for_chunks(chunks, 1, parallel, [&](size_t b, size_t e) {
      for (size_t k = b; k < e && sink.ok(); ++k) {
        const size_t first = k * kStreamChunk, count = std::min(kStreamChunk, n - first);
        CorayStatus st = set.occlusion
                             ? coray_occluded_stream(scene, &set.compact[first], &(*occ)[first], count)
                             : coray_intersect_stream(scene, &set.compact[first], &(*hits)[first], count);
        if (st != CORAY_OK) sink.report(set.occlusion ? "coray_occluded_stream" : "coray_intersect_stream", st);
      }
    });
    return sink.message;
  };
  c.collect = [&set, hits, occ](std::vector<HitRec>& out) {
    for (size_t i = 0; i < set.rays(); ++i) {
      const CorayHit& h = (*hits)[i];
      out[set.active_slots[i]] = set.occlusion ? HitRec{0, uint32_t((*occ)[i] != 0), 0}
                                               : HitRec{h.t, h.primitive_id, h.instance_id};
    }
  };
  return c;
}

#ifdef CORAY_HAVE_EMBREE
template <int W> struct EmbreePacket;
template <> struct EmbreePacket<4> {
  using RayHit = RTCRayHit4;
  using Ray = RTCRay4;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect4(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded4(v, s, c, r); }
};
template <> struct EmbreePacket<8> {
  using RayHit = RTCRayHit8;
  using Ray = RTCRay8;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect8(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded8(v, s, c, r); }
};
template <> struct EmbreePacket<16> {
  using RayHit = RTCRayHit16;
  using Ray = RTCRay16;
  static void intersect(const int* v, RTCScene s, RTCIntersectContext* c, RayHit* r) { rtcIntersect16(v, s, c, r); }
  static void occluded(const int* v, RTCScene s, RTCIntersectContext* c, Ray* r) { rtcOccluded16(v, s, c, r); }
};

void fill_ray1(RTCRay& e, const CorayRay& r) {
  e.org_x = r.org_x, e.org_y = r.org_y, e.org_z = r.org_z, e.tnear = r.tnear;
  e.dir_x = r.dir_x, e.dir_y = r.dir_y, e.dir_z = r.dir_z, e.time = 0.0f;
  e.tfar = r.tfar, e.mask = 0xFFFFFFFFu, e.id = 0, e.flags = 0;
}

template <int W, class ERay, class CRay> void fill_rays(ERay& e, const CRay& r) {
  for (int i = 0; i < W; ++i) {
    e.org_x[i] = r.org_x[i], e.org_y[i] = r.org_y[i], e.org_z[i] = r.org_z[i], e.tnear[i] = r.tnear[i];
    e.dir_x[i] = r.dir_x[i], e.dir_y[i] = r.dir_y[i], e.dir_z[i] = r.dir_z[i], e.time[i] = 0.0f;
    e.tfar[i] = r.tfar[i], e.mask[i] = 0xFFFFFFFFu, e.id[i] = unsigned(i), e.flags[i] = 0;
  }
}

// flat: the scene holds the mesh itself (no instance level); instance id 0 then.
uint32_t embree_inst(unsigned inst_id, bool flat) { return flat ? 0u : inst_id; }

void init_context(RTCIntersectContext& ctx, bool coherent) {
  rtcInitIntersectContext(&ctx);
  ctx.flags = coherent ? RTC_INTERSECT_CONTEXT_FLAG_COHERENT : RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
}

std::string embree_error(RTCDevice device) {
  RTCError e = rtcGetDeviceError(device);
  return e == RTC_ERROR_NONE ? std::string() : "Embree error code " + std::to_string(int(e));
}

Config embree_single(RTCDevice device, RTCScene scene, bool flat, const RaySet& set) {
  auto out = std::make_shared<std::vector<HitRec>>(set.rays());
  Config c{flat ? "embree-flat" : "embree", 1, "embree", nullptr, nullptr};
  c.run = [device, scene, flat, &set, out](bool parallel) {
    for_chunks(set.rays(), 64, parallel, [&](size_t b, size_t e) {
      RTCIntersectContext ctx;
      init_context(ctx, set.coherent);
      for (size_t i = b; i < e; ++i) {
        if (set.occlusion) {
          RTCRay r;
          fill_ray1(r, set.compact[i]);
          rtcOccluded1(scene, &ctx, &r);
          (*out)[i] = {0, uint32_t(r.tfar == -kInf), 0};
        } else {
          RTCRayHit rh;
          fill_ray1(rh.ray, set.compact[i]);
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
          rtcIntersect1(scene, &ctx, &rh);
          (*out)[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID
                          ? HitRec{kInf, kInvalid, kInvalid}
                          : HitRec{rh.ray.tfar, rh.hit.primID, embree_inst(rh.hit.instID[0], flat)};
        }
      }
    });
    return embree_error(device);
  };
  c.collect = [&set, out](std::vector<HitRec>& res) {
    for (size_t i = 0; i < set.rays(); ++i) res[set.active_slots[i]] = (*out)[i];
  };
  return c;
}

template <int W>
Config embree_packets(RTCDevice device, RTCScene scene, bool flat, const RaySet& set, const PacketSet<W>& packets) {
  using E = EmbreePacket<W>;
  auto out = std::make_shared<std::vector<HitRec>>(set.slot_count);
  Config c{flat ? "embree-flat" : "embree", W, "embree", nullptr, nullptr};
  // Embree 3.13.5's coherent occlusion kernel for 16-ray packets never returns on
  // AVX-512 CPUs (seen on an AMD EPYC with AVX-512: rtcOccluded16 spun for 14 minutes
  // on 4k shadow rays). Those packets get Embree's default (incoherent) flag, which
  // traces them with its regular packet kernel.
  const bool coherent = set.coherent && !(W == 16 && set.occlusion && __builtin_cpu_supports("avx512f"));
  if (coherent != set.coherent) c.isa = "embree incoherent-flag";
  c.run = [device, scene, flat, coherent, &set, &packets, out](bool parallel) {
    for_chunks(packets.size(), 64 / W, parallel, [&](size_t b, size_t e) {
      RTCIntersectContext ctx;
      init_context(ctx, coherent);
      for (size_t p = b; p < e; ++p) {
        // Embree reads the valid mask with aligned vector loads (its AVX-512 kernels
        // fault on a 4-byte-aligned one): copy it to the packet's alignment.
        alignas(64) int valid[W];
        std::copy(packets.valid[p].begin(), packets.valid[p].end(), valid);
        HitRec* o = out->data() + packets.base[p];
        if (set.occlusion) {
          typename E::Ray r;
          fill_rays<W>(r, packets.rays[p]);
          E::occluded(valid, scene, &ctx, &r);
          for (int i = 0; i < W; ++i)
            if (valid[i]) o[i] = {0, uint32_t(r.tfar[i] == -kInf), 0};
        } else {
          typename E::RayHit rh;
          fill_rays<W>(rh.ray, packets.rays[p]);
          for (int i = 0; i < W; ++i) rh.hit.geomID[i] = rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
          E::intersect(valid, scene, &ctx, &rh);
          for (int i = 0; i < W; ++i) {
            if (!valid[i]) continue;
            o[i] = rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID
                       ? HitRec{kInf, kInvalid, kInvalid}
                       : HitRec{rh.ray.tfar[i], rh.hit.primID[i], embree_inst(rh.hit.instID[0][i], flat)};
          }
        }
      }
    });
    return embree_error(device);
  };
  c.collect = [&set, out](std::vector<HitRec>& res) {
    for (uint32_t s : set.active_slots) res[s] = (*out)[s];
  };
  return c;
}
#endif

struct Agreement {
  double fraction = -1.0;
  double max_rel_t = 0.0;
  double t_ref_at_max = 0.0;  // the reference t where max_rel_t occurred
  size_t differing = 0;
};

Agreement compare(const RaySet& set, const std::vector<HitRec>& test, const std::vector<HitRec>& ref) {
  Agreement a;
  size_t same = 0;
  for (uint32_t s : set.active_slots) {
    const HitRec &x = test[s], &r = ref[s];
    if (set.occlusion) {
      same += x.prim == r.prim;
      continue;
    }
    const bool xh = x.prim != kInvalid, rh = r.prim != kInvalid;
    if (xh != rh) continue;
    if (!xh) {
      ++same;
      continue;
    }
    if (x.prim != r.prim || x.inst != r.inst) continue;
    ++same;
    const double rel = std::fabs(double(x.t) - double(r.t)) / std::max(std::fabs(double(r.t)), 1e-30);
    const double r_or_big = std::isfinite(rel) ? rel : 1e30;
    if (r_or_big > a.max_rel_t) a.max_rel_t = r_or_big, a.t_ref_at_max = r.t;
  }
  a.fraction = set.rays() ? double(same) / double(set.rays()) : 1.0;
  a.differing = set.rays() - same;
  return a;
}

// ----------------------------------------------------------------------------------
// Output

struct Row {
  std::string scene, kind, engine;
  int width;
  int threads;
  double mrays;
  size_t rays;
  double seconds;
  double agreement;
  std::string isa;
  double max_rel_t;
  std::string error;
};

std::string csv_safe(std::string s) {
  for (char& ch : s)
    if (ch == ',' || ch == '\n' || ch == '\r' || ch == '"') ch = ';';
  return s;
}

std::string width_label(const Row& r) {
  if (r.engine == "coray-stream") return "stream (" + r.isa + ")";
  if (r.engine == "coray-packets") return "16 x 4 frustum (" + r.isa + ")";
  if (r.engine == "coray" && r.width == 16 && r.isa != "avx512") return "16 (2x8 on AVX2)";
  return std::to_string(r.width);
}

void print_row(const Row& r) {
  if (!r.error.empty()) {
    std::printf("  %-12s %-10s %-12s %-18s %2d  ERROR: %s\n", r.scene.c_str(), r.kind.c_str(), r.engine.c_str(),
                width_label(r).c_str(), r.threads, r.error.c_str());
  } else {
    std::printf("  %-12s %-10s %-12s %-18s %2d %9.3f Mrays/s %9zu rays %8.4f s  agree %.5f  max rel dt %.2e\n",
                r.scene.c_str(), r.kind.c_str(), r.engine.c_str(), width_label(r).c_str(), r.threads, r.mrays, r.rays,
                r.seconds, r.agreement, r.max_rel_t);
  }
  std::fflush(stdout);
}

struct CsvFile {
  std::FILE* f = nullptr;
  CsvFile(const std::string& path, const char* header) {
    f = std::fopen(path.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "ray_bench: cannot write %s\n", path.c_str());
      std::exit(1);
    }
    std::fprintf(f, "%s\n", header);
    std::fflush(f);
  }
  ~CsvFile() {
    if (f) std::fclose(f);
  }
};

struct BuildRow {
  std::string item, scene, engine;
  int threads;
  double seconds;
  uint64_t triangles;
  uint64_t bytes;
  std::string note;
};

void write_build_row(CsvFile& csv, const BuildRow& b) {
  std::fprintf(csv.f, "%s,%s,%s,%d,%.6g,%llu,%llu,%.3f,%s\n", b.item.c_str(), b.scene.c_str(), b.engine.c_str(),
               b.threads, b.seconds, (unsigned long long)b.triangles, (unsigned long long)b.bytes,
               b.triangles ? double(b.bytes) / double(b.triangles) : 0.0, csv_safe(b.note).c_str());
  std::fflush(csv.f);
  std::printf("  %-22s %-12s %-8s threads %2d  %10.4f ms", b.item.c_str(), b.scene.c_str(), b.engine.c_str(),
              b.threads, 1e3 * b.seconds);
  if (b.bytes) std::printf("  %7.1f bytes/tri", double(b.bytes) / double(b.triangles));
  if (!b.note.empty()) std::printf("  (%s)", b.note.c_str());
  std::printf("\n");
  std::fflush(stdout);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) {
      auto p = line.find(':');
      if (p != std::string::npos) return line.substr(p + 2);
    }
  return "unknown";
}

// ----------------------------------------------------------------------------------
// coray objects

std::string last_error_text(const char* what, CorayStatus st) {
  return std::string(what) + ": " + coray_status_name(st) + ": " + coray_last_error();
}

struct CorayDeviceSlot {
  std::string isa;       // "scalar", "sse4", "avx2", "avx512"
  CorayDevice device = nullptr;
  CorayGeometry mesh = nullptr;
  int native_width = 0;
};

bool make_mesh(CorayDevice device, const coray::TriangleMeshData& mesh, CorayGeometry* out, std::string* error) {
  CorayGeometry g = nullptr;
  CorayStatus st = coray_geometry_create(device, &g);
  if (st == CORAY_OK)
    st = coray_geometry_set_vertices(g, mesh.positions.data(), mesh.vertex_count(), 0, CORAY_BUFFER_COPY);
  if (st == CORAY_OK) st = coray_geometry_set_indices(g, mesh.indices.data(), mesh.triangle_count(), 0, CORAY_BUFFER_COPY);
  if (st == CORAY_OK) st = coray_geometry_commit(g);
  if (st != CORAY_OK) {
    *error = last_error_text("geometry", st);
    coray_release(g);
    return false;
  }
  *out = g;
  return true;
}

struct CorayWorld {
  CorayScene scene = nullptr;
  std::vector<CorayInstance> instances;
  double top_build_seconds = 0;
  ~CorayWorld() {
    coray_release(scene);
    for (CorayInstance i : instances) coray_release(i);
  }
};

std::unique_ptr<CorayWorld> make_world(CorayDevice device, CorayGeometry mesh, const SceneDesc& d, uint32_t flags,
                                       std::string* error) {
  auto w = std::make_unique<CorayWorld>();
  CorayStatus st = coray_scene_create(device, &w->scene);
  if (st == CORAY_OK) st = coray_scene_set_flags(w->scene, flags);
  for (size_t i = 0; st == CORAY_OK && i < d.transforms.size(); ++i) {
    CorayInstance inst = nullptr;
    st = coray_instance_create(device, mesh, &inst);
    if (st != CORAY_OK) break;
    w->instances.push_back(inst);
    st = coray_instance_set_transform(inst, d.transforms[i].data());
    uint32_t id = 0;
    if (st == CORAY_OK) st = coray_scene_attach_instance(w->scene, inst, &id);
    if (st == CORAY_OK && id != i) {
      *error = "unexpected instance id " + std::to_string(id) + " for attachment " + std::to_string(i);
      return nullptr;
    }
  }
  if (st == CORAY_OK) st = coray_scene_commit(w->scene);
  if (st != CORAY_OK) {
    *error = last_error_text("scene", st);
    return nullptr;
  }
  CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
  if (coray_scene_get_info(w->scene, &info) == CORAY_OK) w->top_build_seconds = info.top_build_seconds;
  return w;
}

#ifdef CORAY_HAVE_EMBREE

void embree_error_callback(void*, RTCError code, const char* message) {
  std::fprintf(stderr, "ray_bench: Embree error %d: %s\n", int(code), message ? message : "");
}

RTCScene embree_mesh_scene(RTCDevice device, const coray::TriangleMeshData& mesh, bool commit) {
  RTCScene scene = rtcNewScene(device);
  rtcSetSceneFlags(scene, RTC_SCENE_FLAG_NONE);
  RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertex_count()));
  auto* i = static_cast<uint32_t*>(
      rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), mesh.triangle_count()));
  std::memcpy(v, mesh.positions.data(), mesh.positions.size() * sizeof(float));
  std::memcpy(i, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
  rtcCommitGeometry(g);
  rtcAttachGeometry(scene, g);
  rtcReleaseGeometry(g);
  if (commit) rtcCommitScene(scene);
  return scene;
}

struct EmbreeWorld {
  RTCScene scene = nullptr;
  std::vector<RTCGeometry> instances;  // borrowed (owned by the scene)
  ~EmbreeWorld() {
    if (scene) rtcReleaseScene(scene);
  }
};

std::unique_ptr<EmbreeWorld> embree_world(RTCDevice device, RTCScene mesh_scene, const SceneDesc& d, double* seconds) {
  auto w = std::make_unique<EmbreeWorld>();
  w->scene = rtcNewScene(device);
  rtcSetSceneFlags(w->scene, RTC_SCENE_FLAG_NONE);
  for (const Xfm& m : d.transforms) {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(g, mesh_scene);
    rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, m.data());
    rtcCommitGeometry(g);
    rtcAttachGeometry(w->scene, g);
    w->instances.push_back(g);
    rtcReleaseGeometry(g);
  }
  auto t0 = Clock::now();
  rtcCommitScene(w->scene);
  if (seconds) *seconds = seconds_since(t0);
  return w;
}
#endif

}  // namespace

// ----------------------------------------------------------------------------------

int main(int argc, char** argv) {
  const Options opt = parse_options(argc, argv);
  std::filesystem::create_directories(opt.out);
  const int all_threads = std::max(1, int(tbb::info::default_concurrency()));

#ifdef CORAY_HAVE_EMBREE
  const bool use_embree = opt.embree;
#else
  const bool use_embree = false;
  if (opt.embree) std::printf("note: built without Embree 3 (CORAY_HAVE_EMBREE unset): coray only\n");
#endif

  // ---- the mesh
  coray::TriangleMeshData mesh;
  try {
    mesh = coray::load_obj_mesh(opt.mesh);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ray_bench: %s\n", e.what());
    return 1;
  }
  Bounds mesh_bounds;
  for (size_t i = 0; i < mesh.vertex_count(); ++i)
    mesh_bounds.grow({mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2]});

  {
    std::time_t now = std::time(nullptr);
    char date[64];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&now));
    std::ofstream m(opt.out + "/machine.txt");
    m << "date: " << date << "\ncpu: " << cpu_model() << "\nthreads: " << all_threads
      << "\ncoray: " << coray_version() << "\nembree: " << (use_embree ? "yes" : "no")
      << "\nimage: " << opt.width << "x" << opt.height << "\nrepeat: " << opt.repeat << "\nquick: " << opt.quick
      << "\nmesh: " << opt.mesh << " (" << mesh.triangle_count() << " triangles)\n";
    std::printf("ray_bench: coray %s, %s, %d threads, %s, %s (%zu triangles)%s\n", coray_version(),
                cpu_model().c_str(), all_threads, date, opt.mesh.c_str(), mesh.triangle_count(),
                opt.quick ? ", QUICK" : "");
  }

  // ---- devices, one per ISA
  std::vector<CorayDeviceSlot> devices;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    CorayDeviceSlot slot;
    slot.isa = isa;
    std::string config = std::string("isa=") + isa;
    CorayStatus st = coray_device_create(config.c_str(), &slot.device);
    if (st != CORAY_OK) {
      std::printf("  device %-16s: not available (%s)\n", config.c_str(), last_error_text("coray_device_create", st).c_str());
      continue;
    }
    int64_t w = 0;
    coray_device_get_property(slot.device, CORAY_DEVICE_PROPERTY_NATIVE_WIDTH, &w);
    slot.native_width = int(w);
    std::string error;
    if (!make_mesh(slot.device, mesh, &slot.mesh, &error)) {
      std::printf("  device %-16s: mesh build failed: %s\n", config.c_str(), error.c_str());
      coray_release(slot.device);
      continue;
    }
    std::printf("  device %-16s: native width %d\n", config.c_str(), slot.native_width);
    devices.push_back(slot);
  }
  auto device_for = [&](const std::string& isa) -> CorayDeviceSlot* {
    for (auto& d : devices)
      if (d.isa == isa) return &d;
    return nullptr;
  };
  CorayDeviceSlot* widest = device_for("avx512");
  if (!widest) widest = device_for("avx2");
  if (!widest) widest = device_for("sse4");
  CorayDeviceSlot* dev16 = device_for("avx512") ? device_for("avx512") : device_for("avx2");

  // ---- build times
  CsvFile build_csv(opt.out + "/build.csv", "item,scene,engine,threads,seconds,triangles,bytes,bytes_per_triangle,note");
  std::map<std::string, double> build_best;  // "engine/threads" -> best bunny build seconds
  std::printf("\nBuild (best of %d)\n", opt.build_repeat);
  const std::string build_isa = widest ? widest->isa : "scalar";
  for (int threads : {1, all_threads}) {
    std::string config = "isa=" + build_isa + ",threads=" + std::to_string(threads);
    CorayDevice dev = nullptr;
    CorayStatus st = coray_device_create(config.c_str(), &dev);
    if (st != CORAY_OK) {
      std::printf("  coray build device %s: %s\n", config.c_str(), last_error_text("coray_device_create", st).c_str());
      continue;
    }
    double best = kInf, best_wall = kInf;
    uint64_t bytes = 0;
    std::string error;
    for (int r = 0; r < opt.build_repeat; ++r) {
      CorayGeometry g = nullptr;
      st = coray_geometry_create(dev, &g);
      if (st == CORAY_OK)
        st = coray_geometry_set_vertices(g, mesh.positions.data(), mesh.vertex_count(), 0, CORAY_BUFFER_COPY);
      if (st == CORAY_OK)
        st = coray_geometry_set_indices(g, mesh.indices.data(), mesh.triangle_count(), 0, CORAY_BUFFER_COPY);
      auto t0 = Clock::now();
      if (st == CORAY_OK) st = coray_geometry_commit(g);
      const double wall = seconds_since(t0);
      CorayGeometryInfo info = CORAY_GEOMETRY_INFO_INIT;
      if (st == CORAY_OK) st = coray_geometry_get_info(g, &info);
      if (st != CORAY_OK) {
        error = last_error_text("geometry build", st);
        coray_release(g);
        break;
      }
      best = std::min(best, info.build_seconds);
      best_wall = std::min(best_wall, wall);
      bytes = info.byte_size;
      coray_release(g);
    }
    if (!error.empty()) {
      std::printf("  coray bunny build: %s\n", error.c_str());
      write_build_row(build_csv, {"mesh_build", "bunny", "coray", threads, 0, mesh.triangle_count(), 0, "error: " + error});
    } else {
      char note[128];
      std::snprintf(note, sizeof note, "isa=%s; build_seconds; commit wall %.4f s", build_isa.c_str(), best_wall);
      write_build_row(build_csv, {"mesh_build", "bunny", "coray", threads, best, mesh.triangle_count(), bytes, note});
      build_best["coray/" + std::to_string(threads)] = best;
    }
    coray_release(dev);
  }
#ifdef CORAY_HAVE_EMBREE
  if (use_embree) {
    for (int threads : {1, all_threads}) {
      std::string config = threads == 1 ? "threads=1" : "";
      RTCDevice dev = rtcNewDevice(config.c_str());
      EmbreeMemory memory;
      rtcSetDeviceMemoryMonitorFunction(dev, EmbreeMemory::monitor, &memory);
      double best = kInf;
      int64_t bytes = 0;
      for (int r = 0; r < opt.build_repeat; ++r) {
        RTCScene s = embree_mesh_scene(dev, mesh, false);
        const int64_t before = memory.bytes;
        auto t0 = Clock::now();
        rtcCommitScene(s);
        best = std::min(best, seconds_since(t0));
        bytes = memory.bytes - before;
        rtcReleaseScene(s);
      }
      write_build_row(build_csv, {"mesh_build", "bunny", "embree", threads, best, mesh.triangle_count(),
                                  uint64_t(std::max<int64_t>(bytes, 0)),
                                  std::string("rtcCommitScene; device config '") + config +
                                      "'; bytes = memory monitor delta of the commit"});
      build_best["embree/" + std::to_string(threads)] = best;
      rtcReleaseDevice(dev);
    }
  }
#endif

#ifdef CORAY_HAVE_EMBREE
  // The tracing device is made after the build times: while a device of all threads
  // exists, a later "threads=1" device builds on all of them too (its one-thread build
  // time was the two-thread one, with twice the CPU time).
  RTCDevice edevice = nullptr;
  RTCScene emesh = nullptr;
  if (use_embree) {
    edevice = rtcNewDevice(nullptr);
    rtcSetDeviceErrorFunction(edevice, embree_error_callback, nullptr);
    emesh = embree_mesh_scene(edevice, mesh, true);
  }
#endif

  // Top-level rebuild after moving one instance of the 64-instance scene.
  const SceneDesc grid = make_scene("bunny64", mesh_bounds, mesh.triangle_count());
  double top_best_coray = -1, top_best_embree = -1;
  if (widest) {
    std::string error;
    auto world = make_world(widest->device, widest->mesh, grid, CORAY_SCENE_DEFAULT, &error);
    if (!world) {
      std::printf("  coray bunny64 scene: %s\n", error.c_str());
    } else {
      CorayGeometryInfo before = CORAY_GEOMETRY_INFO_INIT, after = CORAY_GEOMETRY_INFO_INIT;
      coray_geometry_get_info(widest->mesh, &before);
      double best = kInf, best_top = kInf;
      const int reps = std::max(3, 2 * opt.build_repeat);
      for (int r = 0; r < reps && error.empty(); ++r) {
        Xfm m = translate({0.01f * float(r + 1) * grid.bounds.radius(), 0, 0}) * grid.transforms[0];
        auto t0 = Clock::now();
        CorayStatus st = coray_instance_set_transform(world->instances[0], m.data());
        if (st == CORAY_OK) st = coray_scene_commit(world->scene);
        const double wall = seconds_since(t0);
        CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
        if (st == CORAY_OK) st = coray_scene_get_info(world->scene, &info);
        if (st != CORAY_OK) error = last_error_text("move instance", st);
        best = std::min(best, wall);
        best_top = std::min(best_top, info.top_build_seconds);
      }
      coray_geometry_get_info(widest->mesh, &after);
      if (!error.empty()) {
        std::printf("  coray top rebuild: %s\n", error.c_str());
      } else {
        char note[200];
        std::snprintf(note, sizeof note,
                      "set_transform+scene_commit wall; top_build_seconds %.6f; geometry build_count %llu -> %llu%s",
                      best_top, (unsigned long long)before.build_count, (unsigned long long)after.build_count,
                      before.build_count == after.build_count ? " (only the top level rebuilt)" : " (GEOMETRY REBUILT)");
        write_build_row(build_csv, {"top_rebuild_move_one", "bunny64", "coray", all_threads, best, grid.triangles, 0, note});
        top_best_coray = best;
      }
      write_build_row(build_csv, {"scene_commit", "bunny64", "coray", all_threads, world->top_build_seconds,
                                  grid.triangles, 0, "first commit; top_build_seconds"});
    }
  }
#ifdef CORAY_HAVE_EMBREE
  if (use_embree) {
    double first = 0;
    auto world = embree_world(edevice, emesh, grid, &first);
    double best = kInf;
    const int reps = std::max(3, 2 * opt.build_repeat);
    for (int r = 0; r < reps; ++r) {
      Xfm m = translate({0.01f * float(r + 1) * grid.bounds.radius(), 0, 0}) * grid.transforms[0];
      auto t0 = Clock::now();
      rtcSetGeometryTransform(world->instances[0], 0, RTC_FORMAT_FLOAT3X4_ROW_MAJOR, m.data());
      rtcCommitGeometry(world->instances[0]);
      rtcCommitScene(world->scene);
      best = std::min(best, seconds_since(t0));
    }
    write_build_row(build_csv, {"top_rebuild_move_one", "bunny64", "embree", all_threads, best, grid.triangles, 0,
                                "rtcSetGeometryTransform+rtcCommitGeometry+rtcCommitScene wall"});
    write_build_row(build_csv, {"scene_commit", "bunny64", "embree", all_threads, first, grid.triangles, 0,
                                "first rtcCommitScene of the instance scene"});
    top_best_embree = best;
  }
#endif

  // ---- ray throughput
  CsvFile rays_csv(opt.out + "/rays.csv",
                   "scene,ray_kind,engine,width,threads,mrays_per_s,rays,seconds,agreement,isa,max_rel_t_diff,error");
  CsvFile agree_csv(opt.out + "/agreement.csv",
                    "scene,ray_kind,engine,width,threads,reference,rays,differing,agreement,max_rel_t_diff,t_ref_at_max,scene_radius");
  std::vector<Row> rows;
  int failed_configs = 0;

  std::vector<std::string> scene_names = {"bunny", "bunny64", "bunny16ring"};
  if (!opt.scenes.empty()) scene_names = opt.scenes;
  for (const std::string& scene_name : scene_names) {
    const SceneDesc desc = make_scene(scene_name, mesh_bounds, mesh.triangle_count());
    std::printf("\nScene %s: %zu instances, %llu triangles\n", desc.name.c_str(), desc.transforms.size(),
                (unsigned long long)desc.triangles);

    std::map<std::string, std::unique_ptr<CorayWorld>> worlds;  // by isa
    // The projection test (CORAY_SCENE_FAST_TRIANGLES), engine "coray-fast": single rays,
    // the 16-lane packets and the stream, beside the watertight default.
    std::map<std::string, std::unique_ptr<CorayWorld>> fast_worlds;
    for (auto& d : devices) {
      std::string error;
      if (&d == dev16 || &d == widest || d.isa == "scalar") {
        if (auto f = make_world(d.device, d.mesh, desc, CORAY_SCENE_FAST_TRIANGLES, &error))
          fast_worlds[d.isa] = std::move(f);
        else
          std::printf("  coray-fast isa=%s scene build failed: %s\n", d.isa.c_str(), error.c_str());
      }
      auto w = make_world(d.device, d.mesh, desc, CORAY_SCENE_DEFAULT, &error);
      if (!w) {
        std::printf("  coray isa=%s scene build failed: %s\n", d.isa.c_str(), error.c_str());
        continue;
      }
      if (&d == widest)
        write_build_row(build_csv, {"scene_commit", desc.name, "coray", all_threads, w->top_build_seconds,
                                    desc.triangles, 0, "top_build_seconds (isa=" + d.isa + ")"});
      worlds[d.isa] = std::move(w);
    }
    auto scene_for = [&](const CorayDeviceSlot* d) -> CorayScene {
      if (!d) return nullptr;
      auto it = worlds.find(d->isa);
      return it == worlds.end() ? nullptr : it->second->scene;
    };
#ifdef CORAY_HAVE_EMBREE
    std::unique_ptr<EmbreeWorld> eworld;
    if (use_embree) {
      double secs = 0;
      eworld = embree_world(edevice, emesh, desc, &secs);
      write_build_row(build_csv, {"scene_commit", desc.name, "embree", all_threads, secs, desc.triangles, 0,
                                  "first rtcCommitScene of the instance scene"});
    }
#endif

    std::vector<HitRec> primary_ref;
    for (const char* kind : {"primary", "shadow", "incoherent"}) {
      RaySet set;
      if (std::string(kind) == "primary") set = make_primary(desc, opt.width, opt.height);
      else if (std::string(kind) == "shadow") set = make_shadow(desc, make_primary(desc, opt.width, opt.height), primary_ref);
      else set = make_incoherent(desc, opt.incoherent);
      if (set.rays() == 0) {
        std::printf("  %s: no rays (nothing hit by the primary rays?)\n", kind);
        continue;
      }
      const AllPackets packets(set);

      // Reference results (untimed).
      std::vector<Config> configs;
      std::string reference_name;
#ifdef CORAY_HAVE_EMBREE
      if (use_embree) {
        configs.push_back(embree_single(edevice, eworld->scene, false, set));
        reference_name = "embree-1";
      }
#endif
      if (configs.empty()) {
        if (CorayScene s = scene_for(device_for("scalar"))) {
          configs.push_back(coray_single(s, set, "scalar"));
          reference_name = "coray-scalar-1";
        }
      }
      std::vector<HitRec> ref(set.slot_count, HitRec{kInf, kInvalid, kInvalid});
      bool have_ref = false;
      if (!configs.empty()) {
        std::string err = configs[0].run(true);
        if (err.empty()) {
          configs[0].collect(ref);
          have_ref = true;
        } else {
          std::printf("  reference (%s) failed: %s\n", reference_name.c_str(), err.c_str());
        }
      }
      if (std::string(kind) == "primary") {
        size_t hits = 0;
        for (uint32_t s : set.active_slots) hits += ref[s].prim != kInvalid;
        std::printf("  primary rays hitting the scene: %.1f%% (reference %s)\n",
                    100.0 * double(hits) / double(std::max<size_t>(set.rays(), 1)), reference_name.c_str());
        primary_ref = ref;
        if (!have_ref) std::printf("  no reference hits: shadow rays will be empty\n");
      }
      configs.clear();

      // Every config of this ray set.
      if (CorayScene s = scene_for(device_for("scalar"))) configs.push_back(coray_single(s, set, "scalar"));
      if (CorayScene s = scene_for(device_for("sse4"))) configs.push_back(coray_packets<4>(s, set, packets.p4, "sse4"));
      if (CorayScene s = scene_for(device_for("avx2"))) configs.push_back(coray_packets<8>(s, set, packets.p8, "avx2"));
      if (CorayScene s = scene_for(dev16)) configs.push_back(coray_packets<16>(s, set, packets.p16, dev16->isa));
      if (CorayScene s = scene_for(dev16)) configs.push_back(coray_packet_array(s, set, packets.p16, dev16->isa));
      if (CorayScene s = scene_for(widest)) configs.push_back(coray_stream(s, set, widest->native_width, widest->isa));
      auto fast_scene = [&](const CorayDeviceSlot* d) -> CorayScene {
        auto it = d ? fast_worlds.find(d->isa) : fast_worlds.end();
        return it == fast_worlds.end() ? nullptr : it->second->scene;
      };
      const size_t first_fast = configs.size();
      if (CorayScene s = fast_scene(device_for("scalar"))) configs.push_back(coray_single(s, set, "scalar"));
      if (CorayScene s = fast_scene(dev16)) configs.push_back(coray_packets<16>(s, set, packets.p16, dev16->isa));
      if (CorayScene s = fast_scene(widest)) configs.push_back(coray_stream(s, set, widest->native_width, widest->isa));
      for (size_t i = first_fast; i < configs.size(); ++i) configs[i].engine = "coray-fast";
#ifdef CORAY_HAVE_EMBREE
      if (use_embree) {
        for (bool flat : {false, true}) {
          if (flat && desc.transforms.size() != 1) continue;
          RTCScene s = flat ? emesh : eworld->scene;
          configs.push_back(embree_single(edevice, s, flat, set));
          configs.push_back(embree_packets<4>(edevice, s, flat, set, packets.p4));
          configs.push_back(embree_packets<8>(edevice, s, flat, set, packets.p8));
          configs.push_back(embree_packets<16>(edevice, s, flat, set, packets.p16));
        }
      }
#endif

      std::vector<HitRec> result(set.slot_count);
      for (int threads : {1, all_threads}) {
        for (Config& c : configs) {
          Row row{desc.name, kind, c.engine, c.width, threads, 0, set.rays(), 0, -1, c.isa, 0, ""};
          double best = kInf, total = 0;
          // At least --repeat runs, more while they took under opt.min_total in all (short
          // runs are the noisiest); stop after --budget seconds (and 2 runs).
          for (int r = 0; r < kMaxRuns && (r < opt.repeat || total < opt.min_total); ++r) {
            auto t0 = Clock::now();
            std::string err = c.run(threads > 1);
            const double secs = seconds_since(t0);
            if (!err.empty()) {
              row.error = err;
              break;
            }
            best = std::min(best, secs);
            total += secs;
            if (total > opt.budget && r >= 1) break;
          }
          if (row.error.empty()) {
            row.seconds = best;
            row.mrays = double(set.rays()) / best * 1e-6;
            std::fill(result.begin(), result.end(), HitRec{kInf, kInvalid, kInvalid});
            c.collect(result);
            if (have_ref) {
              Agreement a = compare(set, result, ref);
              row.agreement = a.fraction;
              row.max_rel_t = a.max_rel_t;
              std::fprintf(agree_csv.f, "%s,%s,%s,%d,%d,%s,%zu,%zu,%.6f,%.3e,%.4g,%.4g\n", row.scene.c_str(), kind,
                           row.engine.c_str(), row.width, threads, reference_name.c_str(), set.rays(), a.differing,
                           a.fraction, a.max_rel_t, a.t_ref_at_max, desc.bounds.radius());
              std::fflush(agree_csv.f);
            }
          } else {
            ++failed_configs;
          }
          std::fprintf(rays_csv.f, "%s,%s,%s,%d,%d,%.4f,%zu,%.6f,%.6f,%s,%.3e,%s\n", row.scene.c_str(),
                       row.kind.c_str(), row.engine.c_str(), row.width, row.threads, row.mrays, row.rays, row.seconds,
                       row.agreement, row.isa.c_str(), row.max_rel_t, csv_safe(row.error).c_str());
          std::fflush(rays_csv.f);
          print_row(row);
          rows.push_back(row);
        }
      }
    }
  }

  // ---- summary
  auto find = [&](const std::string& scene, const std::string& kind, const std::string& engine, int width,
                  int threads) -> double {
    for (const Row& r : rows)
      if (r.scene == scene && r.kind == kind && r.engine == engine && r.width == width && r.threads == threads &&
          r.error.empty())
        return r.mrays;
    return 0;
  };
  auto best_width = [&](const std::string& scene, const std::string& kind, const std::string& engine, int threads,
                        int* width) {
    double best = 0;
    for (int w : {1, 4, 8, 16}) {
      double v = find(scene, kind, engine, w, threads);
      if (v > best) best = v, *width = w;
    }
    return best;
  };
  auto verdict = [](double value, double aim) { return value >= aim ? "met" : "NOT met"; };
  std::printf("\nSummary (ratios within this run; single thread unless noted)\n");
  const std::string label16 = dev16 && dev16->isa == "avx512" ? "16" : "16 (2x8 on AVX2)";
  for (const std::string& s : scene_names)
    for (int threads : {1, all_threads}) {
      double w1 = find(s, "primary", "coray", 1, threads);
      double w4 = find(s, "primary", "coray", 4, threads), w8 = find(s, "primary", "coray", 8, threads);
      double w16 = find(s, "primary", "coray", 16, threads);
      double frustum = find(s, "primary", "coray-packets", 16, threads);
      if (w1 > 0)
        std::printf("  %-12s primary, %d thr: speedup over W=1: W=4 %.2fx, W=8 %.2fx, W=%s %.2fx, packets of 16 "
                    "as frusta of 64 %.2fx (aim 8x: %s)\n",
                    s.c_str(), threads, w4 / w1, w8 / w1, label16.c_str(), w16 / w1, frustum / w1,
                    verdict(std::max(w16, frustum) / w1, 8.0));
    }
  for (const std::string& s : scene_names)
    for (const char* kind : {"primary", "shadow", "incoherent"}) {
      const double f1 = find(s, kind, "coray-fast", 1, 1), w1 = find(s, kind, "coray", 1, 1);
      const double f16 = find(s, kind, "coray-fast", 16, 1), w16 = find(s, kind, "coray", 16, 1);
      if (f1 > 0 && f16 > 0)
        std::printf("  %-12s %-10s 1 thr: watertight default / projection test (FAST_TRIANGLES): W=1 %.2fx, "
                    "W=%s %.2fx\n", s.c_str(), kind, w1 / f1, label16.c_str(), w16 / f16);
    }
  if (use_embree) {
    // coray's best (every width, the frusta of coray_intersect_packets16, the stream)
    // against Embree's best width (1 included); the aims: bunny primary 1.5x on the
    // instanced scene and 1.2x against the bare mesh, bunny shadow 1.5x, the
    // instanced scenes 1.2x, incoherent rays 0.6x.
    auto best_coray = [&](const std::string& scene, const std::string& kind, int threads, std::string* label) {
      double best = 0;
      for (int w : {1, 4, 8, 16}) {
        const double v = find(scene, kind, "coray", w, threads);
        if (v > best) best = v, *label = "W=" + std::to_string(w);
      }
      const double frustum = find(scene, kind, "coray-packets", 16, threads);
      if (frustum > best) best = frustum, *label = "packets16 as frusta";
      const double stream = find(scene, kind, "coray-stream", 16, threads);
      if (stream > best) best = stream, *label = "stream";
      return best;
    };
    for (const std::string& s : scene_names)
      for (const char* kind : {"primary", "shadow", "incoherent"})
        for (const char* engine : {"embree", "embree-flat"}) {
          if (std::string(engine) == "embree-flat" && s != "bunny") continue;
          const std::string k = kind;
          double aim = k == "incoherent" ? 0.6 : s != "bunny" ? 1.2 : k == "shadow" ? 1.5 : 0.0;
          if (s == "bunny" && k == "primary") aim = std::string(engine) == "embree" ? 1.5 : 1.2;
          for (int threads : {1, all_threads}) {
            std::string label;
            int ew = 0;
            const double c = best_coray(s, kind, threads, &label), e = best_width(s, kind, engine, threads, &ew);
            if (c > 0 && e > 0)
              std::printf("  %-12s %-10s %d thr: coray best (%s) %.3f / %s best (W=%d) %.3f Mrays/s = %.2fx "
                          "(aim %.1fx: %s)\n",
                          s.c_str(), kind, threads, label.c_str(), c, engine, ew, e, c / e, aim, verdict(c / e, aim));
          }
        }
    for (int threads : {1, all_threads}) {
      auto c = build_best.find("coray/" + std::to_string(threads));
      auto e = build_best.find("embree/" + std::to_string(threads));
      if (c != build_best.end() && e != build_best.end())
        std::printf("  bunny build, %d thr: coray %.4f s / Embree %.4f s = %.2fx (aim within 1.5x: %s)\n", threads,
                    c->second, e->second, c->second / e->second, c->second / e->second <= 1.5 ? "met" : "NOT met");
    }
    if (top_best_coray >= 0 && top_best_embree >= 0)
      std::printf("  bunny64 top-level rebuild after moving one instance: coray %.3f ms, Embree %.3f ms\n",
                  1e3 * top_best_coray, 1e3 * top_best_embree);
  }
  if (failed_configs)
    std::printf("\n%d configs failed (their rows carry the error message)\n", failed_configs);
  std::printf("\nwrote %s/rays.csv, build.csv, agreement.csv, machine.txt\n", opt.out.c_str());

#ifdef CORAY_HAVE_EMBREE
  if (emesh) rtcReleaseScene(emesh);
  if (edevice) rtcReleaseDevice(edevice);
#endif
  for (auto& d : devices) {
    coray_release(d.mesh);
    coray_release(d.device);
  }
  return 0;
}
