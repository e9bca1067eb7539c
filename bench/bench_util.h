// Helpers shared by the benchmark programs that render through the internal layers
// (area_light_bench, light_bench): timing, the common arguments, small procedural
// meshes, a scene built straight from the acceleration and render layers (no C API,
// so that a bench can choose the ISA and the packet width of the tile kernels and set
// LightParams fields the C API does not have), and one-thread renders.
//
// Timing: renders run on one thread and are timed by that thread's CPU time
// (CLOCK_THREAD_CPUTIME_ID), the best of several runs after an untimed one, as
// render_bench does with wall time: on a shared machine the time the thread waits
// for a core does not count (on an idle one the two are the same). Benches that
// compare many configurations run them in rounds (each configuration once per
// round) so that a busy spell of the machine hits all of them alike.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <time.h>  // clock_gettime(CLOCK_THREAD_CPUTIME_ID)

#include <tbb/task_arena.h>

#include "accel/mesh_build.h"
#include "isa_kernel_lookup.h"
#include "accel/scene_build.h"
#include "render/camera_frame.h"
#include "render/render_kernels.h"
#include "render/renderer.h"
#include "simd/cpu_isa.h"

namespace coray_bench {

// CPU seconds the calling thread has used.
inline double thread_cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// The calling thread's CPU seconds for one call of fn.
template <typename Fn>
double cpu_seconds(const Fn& fn) {
  const double t0 = thread_cpu_seconds();
  fn();
  return thread_cpu_seconds() - t0;
}

// One untimed run (caches, lazy tables), then the best of `repeat` timed runs, in
// the calling thread's CPU seconds.
template <typename Fn>
double best_cpu_seconds(int repeat, const Fn& fn) {
  fn();
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) best = std::min(best, cpu_seconds(fn));
  return best;
}

// The arguments every bench takes: --quick (a smoke run of a few seconds), --out DIR,
// --repeat N.
struct CommonArgs {
  std::string out_dir = ".";
  bool quick = false;
  int repeat = 0;  // 0: the bench's default (1 with --quick)
};

// Consumes argv[i] (and its value) when it is a common argument; false otherwise.
inline bool parse_common_arg(int argc, char** argv, int& i, CommonArgs& args) {
  if (!std::strcmp(argv[i], "--quick")) {
    args.quick = true;
    return true;
  }
  if (!std::strcmp(argv[i], "--out") && i + 1 < argc) {
    args.out_dir = argv[++i];
    return true;
  }
  if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) {
    args.repeat = std::max(1, std::atoi(argv[++i]));
    return true;
  }
  return false;
}

// A triangle mesh with optional per-vertex normals.
struct BenchMesh {
  std::vector<float> positions;  // 3 per vertex
  std::vector<uint32_t> indices; // 3 per triangle
  std::vector<float> normals;    // empty or 3 per vertex
};

// The axis-aligned rectangle [x0, x1] x [y0, y1] in the plane z, two triangles
// (two-sided for the renderer).
inline BenchMesh rect_z(float x0, float y0, float x1, float y1, float z) {
  BenchMesh m;
  m.positions = {x0, y0, z, x1, y0, z, x1, y1, z, x0, y1, z};
  m.indices = {0, 1, 2, 0, 2, 3};
  return m;
}

// A UV sphere about `centre` with smooth normals.
inline BenchMesh uv_sphere(const float centre[3], float radius, int segments, int rings) {
  BenchMesh m;
  const float pi = std::numbers::pi_v<float>;
  for (int r = 0; r <= rings; ++r) {
    const float theta = pi * float(r) / float(rings);
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * pi * float(s) / float(segments);
      const float n[3] = {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
      for (int a = 0; a < 3; ++a) {
        m.positions.push_back(centre[a] + radius * n[a]);
        m.normals.push_back(n[a]);
      }
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = uint32_t(r * (segments + 1) + s), b = a + 1, c = a + uint32_t(segments + 1), d = c + 1;
      m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
    }
  return m;
}

// A scene made from BenchMesh, each mesh one instance with the identity transform.
struct BenchScene {
  std::vector<std::shared_ptr<coray::MeshAccel>> meshes;
  std::vector<coray::InstanceInput> inputs;
  std::unique_ptr<coray::SceneAccel> accel;
  coray::RenderScene rs;

  BenchScene() { rs.materials.push_back(coray::default_material()); }

  // Adds a material; returns its index.
  uint32_t add_material(const coray::MaterialParams& m) {
    const std::string problem = coray::check_material(m);
    if (!problem.empty()) die("material: " + problem);
    rs.materials.push_back(m);
    return uint32_t(rs.materials.size() - 1);
  }

  void add_mesh(const BenchMesh& data, uint32_t material) {
    const coray::MeshInput in{data.positions.data(), data.positions.size() / 3, 12,
                              data.indices.data(),   data.indices.size() / 3,   12};
    std::shared_ptr<coray::MeshAccel> mesh = coray::build_mesh_accel(in);
    mesh->shading.indices = data.indices;
    mesh->shading.normals = data.normals;
    meshes.push_back(mesh);
    coray::InstanceInput ii{};
    const float identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    std::copy(identity, identity + 12, ii.world_from_object);
    ii.mesh = mesh;
    ii.instance_id = ii.geometry_id = uint32_t(inputs.size());
    inputs.push_back(ii);
    rs.instance_material.push_back(material);
  }

  // Builds the acceleration structure; call once, after the meshes.
  void build() { accel = coray::build_scene_accel(inputs.data(), inputs.size(), false); }

  // Replaces the lights (checked) and finalizes the render scene; may be called again
  // to light the same geometry differently.
  void set_lights(const std::vector<coray::LightParams>& lights) {
    for (const coray::LightParams& l : lights) {
      const std::string problem = coray::check_light(l);
      if (!problem.empty()) die("light: " + problem);
    }
    rs.accel = accel.get();
    rs.lights = lights;
    coray::finalize_render_scene(rs);
  }

  [[noreturn]] static void die(const std::string& what) {
    std::fprintf(stderr, "bench: %s\n", what.c_str());
    std::exit(1);
  }
};

inline coray::MaterialParams lambert(float rho) {
  coray::MaterialParams m;
  m.diffuse[0] = m.diffuse[1] = m.diffuse[2] = rho;
  return m;
}

// A tile kernel: ISA and packet width (primary packets of 1, 4, 8 or 16 lanes).
struct KernelChoice {
  std::string isa;
  int width;
  // The general shading kernel even where a specialised one fits the scene
  // (render_kernels.h): comparisons between widths then run the same code.
  bool general = true;
  std::string label() const { return isa + " W=" + std::to_string(width) + (general ? "" : " specialised"); }
};

// Every (ISA, width) the CPU runs, scalar first, in the order of render_kernels.h.
inline std::vector<KernelChoice> available_kernels() {
  std::vector<KernelChoice> out;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const coray::RenderKernels* k = family_kernels(isa, &coray::IsaKernels::render);
    if (!k) continue;
    const int widths[4] = {1, 4, 8, 16};
    for (int i = 0; i < 4; ++i)
      if (k->tile[i]) out.push_back({isa, widths[i]});
  }
  return out;
}

// The widest ISA the CPU runs, at its native width (what a device picks by default).
inline KernelChoice best_native_kernel() {
  const char* isa = coray::isa_name(coray::cpu_best_isa());
  return {isa, family_kernels(isa, &coray::IsaKernels::render)->native_width};
}

// One frame on the calling thread only (an arena of one slot), with the given kernel.
inline coray::RenderStats render_one_thread(const coray::RenderScene& rs, const coray::CameraParams& camera,
                                            const coray::RenderParams& params, coray::Framebuffer& fb,
                                            const KernelChoice& kernel) {
  static tbb::task_arena arena(1, 1);
  coray::RenderOptions options;
  options.kernels = isa_kernels_named(kernel.isa.c_str());
  options.packet_width = kernel.width;
  options.general_kernel = kernel.general;
  coray::RenderStats stats;
  arena.execute([&] { stats = coray::render_frame(rs, camera, params, fb, options); });
  return stats;
}

// Where the ray through the image point (px, py), in pixels, meets the plane z = z0,
// as the tile kernels generate it (camera_frame.h); false when it does not (parallel,
// or behind the camera).
inline bool point_hits_plane_z(const coray::CameraFrame& f, double px, double py, double z0, double p[3]) {
  const double nx = (2.0 * px / f.width - 1.0) * f.tan_half_width;
  const double ny = (1.0 - 2.0 * py / f.height) * f.tan_half_height;
  double d[3];
  for (int a = 0; a < 3; ++a) d[a] = f.forward[a] + nx * f.right[a] + ny * f.up[a];
  if (d[2] == 0.0) return false;
  const double t = (z0 - f.origin[2]) / d[2];
  if (!(t > 0.0)) return false;
  for (int a = 0; a < 3; ++a) p[a] = f.origin[a] + t * d[a];
  p[2] = z0;
  return true;
}

// The same through the centre of pixel (x, y) (spp = 1).
inline bool pixel_hits_plane_z(const coray::CameraFrame& f, int x, int y, double z0, double p[3]) {
  return point_hits_plane_z(f, x + 0.5, y + 0.5, z0, p);
}

// A CSV file in the output folder, or a message and exit when it cannot be written.
inline FILE* open_csv(const std::string& dir, const std::string& name, const char* header) {
  const std::string path = dir + "/" + name;
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) BenchScene::die("cannot write " + path);
  std::fprintf(f, "%s\n", header);
  return f;
}

}  // namespace coray_bench
