// build_bench: kd-tree build time and memory against Embree, by quality level, mesh
// size and thread count, and what each level's tree costs at trace time.
//
//   build_bench [--quick] [--out DIR] [--repeat N] [--max-triangles N] [--mesh FILE.obj]
//               [--levels low,medium,high] [--no-trace] [--traversal-cost K]
//
// Meshes: the Stanford bunny of a Debian package (io/mesh_file.h kSystemBunnyPath, or
// --mesh), the two largest real models of a Debian package (kRealModels; not with
// --quick), and bumpy spheres (a UV sphere whose radius varies by 5%) of about 10^4,
// 10^5, 10^6 and 10^7 triangles (--max-triangles caps them; --quick stops at 10^5).
// For each, each quality level (low, medium, high) and 1 and all threads: the best
// wall time of --repeat builds of build_mesh_accel (the records and the tree, as
// coray_geometry_commit builds them; CPU time of the thread with one thread), its bytes per triangle (MeshAccel::byte_size,
// as coray_geometry_get_info reports it), and Embree's rtcCommitScene at its default
// (medium) quality with its memory monitor's count, in the same run. Per level and
// thread count the exponent b of time = a N^b, fitted by least squares in log-log over
// the sphere sizes. Trace cost: primary rays of a 512x512 view of each mesh, through
// the stream kernel of the widest ISA on one thread, on each level's tree, with the
// default and the watertight triangle test (Mrays/s, best of --repeat in 3 rounds).
//
// Writes DIR/build_scale.csv (one row per mesh, engine, level, threads) and
// DIR/build_trace.csv (one row per mesh and level); prints a summary.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/info.h>


#ifdef CORAY_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

#include "accel/mesh_build.h"
#include "accel/scene_build.h"
#include "bench_util.h"
#include "embree_memory.h"
#include "io/mesh_file.h"
#include "isa_kernel_lookup.h"

namespace {

using Clock = std::chrono::steady_clock;
using coray::BuildQuality;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Seconds of fn(): the thread's CPU time with one thread (bench_util.h; a busy machine
// disturbs it less, and with one thread oneTBB runs the build on the calling thread),
// wall time with more.
template <class Fn>
double timed(int threads, const Fn& fn) {
  if (threads == 1) return coray_bench::cpu_seconds(fn);
  const auto t0 = Clock::now();
  fn();
  return seconds_since(t0);
}

struct Mesh {
  std::string name;
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  std::size_t triangles() const { return indices.size() / 3; }
};

// A UV sphere of radius about 1 whose radius varies by 5% (so that the triangles are
// not all alike), with about `target` triangles.
Mesh bumpy_sphere(std::size_t target) {
  const int rings = std::max(4, int(std::sqrt(double(target) / 4.0)));
  const int segments = 2 * rings;
  Mesh m;
  m.name = "sphere";
  for (int r = 0; r <= rings; ++r) {
    const double th = M_PI * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double ph = 2 * M_PI * s / segments;
      const double radius = 1.0 + 0.05 * std::sin(7 * th) * std::sin(5 * ph);
      m.positions.push_back(float(radius * std::sin(th) * std::cos(ph)));
      m.positions.push_back(float(radius * std::cos(th)));
      m.positions.push_back(float(radius * std::sin(th) * std::sin(ph)));
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = uint32_t(r * segments + s), b = uint32_t(r * segments + (s + 1) % segments);
      const uint32_t c = a + uint32_t(segments), d = b + uint32_t(segments);
      if (r > 0) m.indices.insert(m.indices.end(), {a, c, b});
      if (r < rings - 1) m.indices.insert(m.indices.end(), {b, c, d});
    }
  return m;
}

const char* level_name(BuildQuality q) {
  return q == BuildQuality::kLow ? "low" : q == BuildQuality::kMedium ? "medium" : "high";
}

// The SAH's cost of a traversal step relative to BspBuildSettings' default
// (--traversal-cost), for measuring what the constant buys.
float g_traversal_cost = coray::BspBuildSettings{}.traversal_cost;

std::shared_ptr<coray::MeshAccel> build(const Mesh& m, BuildQuality q) {
  coray::MeshInput in{m.positions.data(), m.positions.size() / 3, 12, m.indices.data(), m.triangles(), 12};
  coray::BspBuildSettings s;
  s.quality = q;
  s.traversal_cost = g_traversal_cost;
  return coray::build_mesh_accel(in, s);
}

struct BuildResult {
  double seconds = 0;
  double bytes_per_triangle = 0;
  double nodes_per_triangle = 0, refs_per_triangle = 0;  // coray's tree
  uint32_t depth = 0;
};

// Best wall time of `repeat` builds with `threads` threads.
BuildResult time_coray(const Mesh& m, BuildQuality q, int threads, int repeat) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  BuildResult r{1e30, 0};
  for (int i = 0; i < repeat; ++i) {
    std::shared_ptr<coray::MeshAccel> accel;
    r.seconds = std::min(r.seconds, timed(threads, [&] { accel = build(m, q); }));
    r.bytes_per_triangle = double(accel->byte_size()) / double(m.triangles());
    r.nodes_per_triangle = double(accel->tree.nodes.size()) / double(m.triangles());
    r.refs_per_triangle = double(accel->tree.prim_refs.size()) / double(m.triangles());
    r.depth = accel->tree.depth;
  }
  return r;
}

#ifdef CORAY_HAVE_EMBREE

BuildResult time_embree(const Mesh& m, int threads, int repeat) {
  const std::string config = "threads=" + std::to_string(threads);
  RTCDevice device = rtcNewDevice(config.c_str());
  EmbreeMemory memory;
  rtcSetDeviceMemoryMonitorFunction(device, EmbreeMemory::monitor, &memory);
  BuildResult r{1e30, 0};
  for (int i = 0; i < repeat; ++i) {
    RTCScene scene = rtcNewScene(device);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          12, m.positions.size() / 3));
    auto* ix = static_cast<uint32_t*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, m.triangles()));
    std::memcpy(v, m.positions.data(), m.positions.size() * sizeof(float));
    std::memcpy(ix, m.indices.data(), m.indices.size() * sizeof(uint32_t));
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    const int64_t before = memory.bytes;
    r.seconds = std::min(r.seconds, timed(threads, [&] { rtcCommitScene(scene); }));
    r.bytes_per_triangle = double(memory.bytes - before) / double(m.triangles());
    rtcReleaseScene(scene);
  }
  rtcReleaseDevice(device);
  return r;
}
#endif

// Primary rays of a width x width view of the mesh's bounding box, from the +z side.
std::vector<CorayRay> primary_rays(const coray::Box3& b, int width) {
  const float c[3] = {0.5f * (b.lo[0] + b.hi[0]), 0.5f * (b.lo[1] + b.hi[1]), 0.5f * (b.lo[2] + b.hi[2])};
  const float size = std::max({b.hi[0] - b.lo[0], b.hi[1] - b.lo[1], b.hi[2] - b.lo[2]});
  const float eye[3] = {c[0] + 0.3f * size, c[1] + 0.25f * size, c[2] + 1.6f * size};
  std::vector<CorayRay> rays;
  rays.reserve(std::size_t(width) * width);
  for (int y = 0; y < width; ++y)
    for (int x = 0; x < width; ++x) {
      CorayRay r{};
      const float target[3] = {c[0] + size * (float(x) / width - 0.5f), c[1] + size * (0.5f - float(y) / width), c[2]};
      float d[3], len = 0;
      for (int a = 0; a < 3; ++a) {
        d[a] = target[a] - eye[a];
        len += d[a] * d[a];
      }
      len = std::sqrt(len);
      r.org_x = eye[0];
      r.org_y = eye[1];
      r.org_z = eye[2];
      r.dir_x = d[0] / len;
      r.dir_y = d[1] / len;
      r.dir_z = d[2] / len;
      r.tnear = 0;
      r.tfar = INFINITY;
      rays.push_back(r);
    }
  return rays;
}

// Mrays/s of the stream kernel on one thread over the mesh's tree at quality q, with
// the default or the watertight (robust) triangle test.
double trace_mrays(const Mesh& m, BuildQuality q, bool robust, int repeat) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
  coray::InstanceInput instance{};
  const float identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  std::memcpy(instance.world_from_object, identity, sizeof identity);
  instance.mesh = build(m, q);
  std::unique_ptr<coray::SceneAccel> scene = coray::build_scene_accel(&instance, 1, robust);
  const std::vector<CorayRay> rays = primary_rays(scene->bounds, 512);
  std::vector<CorayHit> hits(rays.size());
  const coray::QueryKernels* k = best_isa_kernels().query;
  double best = 1e30;
  for (int i = 0; i <= repeat; ++i) {
    const double t = timed(1, [&] { k->intersect_stream(*scene, rays.data(), hits.data(), rays.size()); });
    if (i > 0) best = std::min(best, t);  // the first run warms the caches
  }
  return double(rays.size()) / best * 1e-6;
}

// b of t = a N^b by least squares over (log N, log t).
double fitted_exponent(const std::vector<std::pair<double, double>>& points) {
  if (points.size() < 2) return NAN;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (auto [n, t] : points) {
    const double x = std::log(n), y = std::log(t);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double k = double(points.size());
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

[[noreturn]] void usage(const char* message) {
  std::fprintf(stderr, "build_bench: %s\nusage: build_bench [--quick] [--out DIR] [--repeat N] [--max-triangles N] [--mesh FILE.obj]\n"
               "                   [--levels low,medium,high] [--no-trace] [--traversal-cost K]\n",
               message);
  std::exit(2);
}

// The largest real models Debian ships (package openfoam-examples, installed by
// tools/bootstrap.sh for `make bench`): CAD-like city blocks (400k triangles: long thin
// and coplanar faces, axis-aligned walls) and a motorbike with its rider (332k).
struct RealModel {
  const char* name;
  const char* path;  // gzip-compressed OBJ
};
constexpr RealModel kRealModels[] = {
    {"buildings",
     "/usr/share/doc/openfoam-examples/examples/incompressible/simpleFoam/windAroundBuildings/constant/triSurface/"
     "buildings.obj.gz"},
    {"motorbike", "/usr/share/doc/openfoam-examples/examples/resources/geometry/motorBike.obj.gz"},
};

// Loads a model, decompressed into out_dir by gzip; false (and a line saying why)
// when the model is not installed or does not load.
bool load_real_model(const RealModel& model, const std::string& out_dir, Mesh& m) {
  if (FILE* f = std::fopen(model.path, "rb")) {
    std::fclose(f);
  } else {
    std::printf("build_bench: no %s (%s; package openfoam-examples)\n", model.name, model.path);
    return false;
  }
  const std::string obj = out_dir + "/" + model.name + ".obj";
  const std::string command = std::string("gzip -dc '") + model.path + "' > '" + obj + "'";
  if (std::system(command.c_str()) != 0) {
    std::printf("build_bench: could not decompress %s\n", model.path);
    return false;
  }
  bool loaded = true;
  try {
    coray::TriangleMeshData data = coray::load_obj_mesh(obj);
    m = Mesh{model.name, std::move(data.positions), std::move(data.indices)};
  } catch (const std::exception& e) {
    std::printf("build_bench: %s does not load (%s)\n", model.name, e.what());
    loaded = false;
  }
  std::remove(obj.c_str());
  return loaded;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "build/bench", mesh_path = coray::kSystemBunnyPath;
  bool quick = false;
  int repeat = 0;
  std::size_t max_triangles = 10'000'000;
  std::string levels_arg = "low,medium,high";
  bool trace = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--quick") quick = true;
    else if (a == "--out") out = value();
    else if (a == "--repeat") repeat = std::atoi(value().c_str());
    else if (a == "--max-triangles") max_triangles = std::size_t(std::atof(value().c_str()));
    else if (a == "--mesh") mesh_path = value();
    else if (a == "--levels") levels_arg = value();
    else if (a == "--no-trace") trace = false;
    else if (a == "--traversal-cost") g_traversal_cost = float(std::atof(value().c_str()));
    else usage(("unknown option " + a).c_str());
  }
  if (quick) max_triangles = std::min<std::size_t>(max_triangles, 100'000);
  if (repeat <= 0) repeat = quick ? 1 : 3;
  const int all_threads = tbb::info::default_concurrency();

  std::vector<Mesh> meshes;
  try {
    coray::TriangleMeshData bunny = coray::load_obj_mesh(mesh_path);
    meshes.push_back(Mesh{"bunny", std::move(bunny.positions), std::move(bunny.indices)});
  } catch (const std::exception& e) {
    std::printf("build_bench: no bunny (%s); spheres only\n", e.what());
  }
  for (const RealModel& model : kRealModels) {
    if (quick) break;
    if (Mesh m; load_real_model(model, out, m)) meshes.push_back(std::move(m));
  }
  for (std::size_t n = 10'000; n <= max_triangles; n *= 10) meshes.push_back(bumpy_sphere(n));

  FILE* csv = std::fopen((out + "/build_scale.csv").c_str(), "w");
  FILE* trace_csv = std::fopen((out + "/build_trace.csv").c_str(), "w");
  if (!csv || !trace_csv) usage(("cannot write into " + out).c_str());
  std::fprintf(csv, "mesh,triangles,engine,quality,threads,seconds,bytes_per_triangle,ratio_to_embree\n");
  std::fprintf(trace_csv, "mesh,triangles,quality,mrays_per_s,ratio_to_high,watertight_mrays_per_s,watertight_to_default\n");

  const BuildQuality levels[3] = {BuildQuality::kLow, BuildQuality::kMedium, BuildQuality::kHigh};
  auto level_wanted = [&](BuildQuality q) { return ("," + levels_arg + ",").find(std::string(",") + level_name(q) + ",") != std::string::npos; };
  std::map<std::string, std::vector<std::pair<double, double>>> scaling;  // "engine/level/threads" -> (N, t)
  std::printf("%-7s %9s %-7s %-6s %3s %10s %8s %9s\n", "mesh", "triangles", "engine", "level", "thr", "seconds",
              "bytes/tri", "x embree");
  for (const Mesh& m : meshes) {
    const int reps = m.triangles() >= 5'000'000 ? 1 : repeat;
    for (int threads : {1, all_threads}) {
      double embree_seconds = NAN;
#ifdef CORAY_HAVE_EMBREE
      const BuildResult e = time_embree(m, threads, reps);
      embree_seconds = e.seconds;
      std::printf("%-7s %9zu %-7s %-6s %3d %10.4f %8.1f\n", m.name.c_str(), m.triangles(), "embree", "medium", threads,
                  e.seconds, e.bytes_per_triangle);
      std::fprintf(csv, "%s,%zu,embree,medium,%d,%.6f,%.2f,1\n", m.name.c_str(), m.triangles(), threads, e.seconds,
                   e.bytes_per_triangle);
      if (m.name == "sphere") scaling["embree/medium/" + std::to_string(threads)].push_back({double(m.triangles()), e.seconds});
#endif
      for (BuildQuality q : levels) {
        if (!level_wanted(q)) continue;
        const BuildResult r = time_coray(m, q, threads, reps);
        const double ratio = r.seconds / embree_seconds;
        std::printf("%-7s %9zu %-7s %-6s %3d %10.4f %8.1f %9.2f   nodes %.2f N refs %.2f N depth %u\n", m.name.c_str(),
                    m.triangles(), "coray", level_name(q), threads, r.seconds, r.bytes_per_triangle, ratio,
                    r.nodes_per_triangle, r.refs_per_triangle, r.depth);
        std::fprintf(csv, "%s,%zu,coray,%s,%d,%.6f,%.2f,%.4f\n", m.name.c_str(), m.triangles(), level_name(q), threads,
                     r.seconds, r.bytes_per_triangle, ratio);
        if (m.name == "sphere")
          scaling[std::string("coray/") + level_name(q) + "/" + std::to_string(threads)].push_back(
              {double(m.triangles()), r.seconds});
      }
    }
    if (trace && m.triangles() <= 2'000'000) {
      // In rounds, so that a busy spell of the machine hits every tree alike.
      double mrays[3] = {0, 0, 0}, robust[3] = {0, 0, 0};
      for (int round = 0; round < 3; ++round)
        for (int i = 0; i < 3; ++i) {
          mrays[i] = std::max(mrays[i], trace_mrays(m, levels[i], false, repeat));
          robust[i] = std::max(robust[i], trace_mrays(m, levels[i], true, repeat));
        }
      for (int i = 0; i < 3; ++i) {
        std::printf("  trace %-7s %-6s: %.3f Mrays/s (%.3f of high); watertight %.3f Mrays/s (%.3f of the default test)\n",
                    m.name.c_str(), level_name(levels[i]), mrays[i], mrays[i] / mrays[2], robust[i], robust[i] / mrays[i]);
        std::fprintf(trace_csv, "%s,%zu,%s,%.4f,%.4f,%.4f,%.4f\n", m.name.c_str(), m.triangles(), level_name(levels[i]),
                     mrays[i], mrays[i] / mrays[2], robust[i], robust[i] / mrays[i]);
      }
    }
    std::fflush(csv);
    std::fflush(trace_csv);
  }
  std::printf("\nFitted exponent b of build time = a N^b over the spheres:\n");
  for (const auto& [key, points] : scaling) std::printf("  %-20s b = %.3f (%zu sizes)\n", key.c_str(), fitted_exponent(points), points.size());
  std::fclose(csv);
  std::fclose(trace_csv);
  return 0;
}
