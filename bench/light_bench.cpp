// light_bench: the seed's Table 2, the cost of the lighting computation per light
// type, scalar (W = 1) against SIMD packets, on one thread.
//
// Scene: a ground plane and a 4 x 4 grid of spheres (37k triangles), 512x384 pixels,
// one primary ray per pixel, Lambertian, no reflections. It is rendered once without
// lights ("base": primary rays, surface fetch, materials, the framebuffer) and once
// lit by a single light of each type; the light's cost is the difference: sampling
// the light, the masks, the shadow packets and the BRDF for its lanes. Area lights
// and the sun's disk take their default 16 samples (16 shadow rays per lit pixel). Kernels: the scalar
// one (W = 1), SSE4 at its 4 lanes (the seed's SSE), and the widest ISA the CPU runs
// at its native width ("SIMD", what a device picks) and, where it is narrower than
// 16, at 16 lanes. Each render is timed by the thread's CPU time, best of the
// repeats, in rounds over all configurations (bench_util.h). Writes
// DIR/light_types.csv.
//
// The light types come from kLightCases below, the one list to extend (one entry per
// type).
//
//   light_bench [--quick] [--out DIR] [--repeat N] [--width W --height H] [--lights a,b]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_util.h"
#include "io/ies_file.h"
#include "test_data_path.h"

using namespace coray;
using namespace coray_bench;

namespace {

struct LightCase {
  const char* name;
  LightParams (*make)();
};

// One light of each type, placed so that it reaches most of what the camera sees
// (the spot's cone covers the sphere grid, the directed lobe is wide).
const LightCase kLightCases[] = {
    {"omni",
     [] {
       LightParams l;
       l.type = LightType::kOmni;
       l.position[0] = 1.0f, l.position[1] = -1.0f, l.position[2] = 4.0f;
       return l;
     }},
    {"spot",
     [] {
       LightParams l;
       l.type = LightType::kSpot;
       l.position[0] = 0.0f, l.position[1] = -1.0f, l.position[2] = 5.0f;
       l.direction[0] = 0.0f, l.direction[1] = 0.2f, l.direction[2] = -1.0f;
       l.inner_angle = 0.45f, l.outer_angle = 0.6f;
       return l;
     }},
    {"parallel",
     [] {
       LightParams l;
       l.type = LightType::kParallel;
       l.direction[0] = 0.3f, l.direction[1] = 0.4f, l.direction[2] = -1.0f;
       l.intensity = 1000.0f;
       return l;
     }},
    {"sun_disk",
     [] {
       // The parallel light as the sun's disk (0.2666 deg): 16 directions, 16 shadow
       // rays per lit pixel, as an area light.
       LightParams l;
       l.type = LightType::kParallel;
       l.direction[0] = 0.3f, l.direction[1] = 0.4f, l.direction[2] = -1.0f;
       l.intensity = 1000.0f;
       l.angular_radius = 0.0046530f;
       return l;
     }},
    {"directed",
     [] {
       LightParams l;
       l.type = LightType::kDirected;
       l.position[0] = 0.0f, l.position[1] = -2.0f, l.position[2] = 5.0f;
       l.direction[0] = 0.0f, l.direction[1] = 0.3f, l.direction[2] = -1.0f;
       l.exponent = 4.0f;  // not 1: the cosine power goes through fast_pow
       return l;
     }},
    {"linear",
     [] {
       LightParams l;
       l.type = LightType::kLinear;
       l.position[0] = -1.5f, l.position[1] = 0.0f, l.position[2] = 4.0f;
       l.edge_u[0] = 3.0f, l.edge_u[1] = 0.0f, l.edge_u[2] = 0.0f;
       return l;
     }},
    {"disk",
     [] {
       LightParams l;
       l.type = LightType::kDisk;
       l.position[0] = 0.0f, l.position[1] = 0.0f, l.position[2] = 4.0f;
       l.direction[0] = 0.0f, l.direction[1] = 0.0f, l.direction[2] = -1.0f;
       l.radius = 0.5f;
       return l;
     }},
    {"rectangle",
     [] {
       LightParams l;
       l.type = LightType::kRectangle;  // edge_u x edge_v = -z: facing down
       l.position[0] = -0.5f, l.position[1] = -0.5f, l.position[2] = 4.0f;
       l.edge_u[0] = 0.0f, l.edge_u[1] = 1.0f, l.edge_u[2] = 0.0f;
       l.edge_v[0] = 1.0f, l.edge_v[1] = 0.0f, l.edge_v[2] = 0.0f;
       return l;
     }},
    {"goniometric",
     [] {
       // A real luminaire (an ERCO downlight measured on a 37 x 73 web), hanging
       // above the spheres and tilted like the spot.
       LightParams l = default_light(LightType::kGoniometric);
       l.position[0] = 0.0f, l.position[1] = -1.0f, l.position[2] = 4.0f;
       l.direction[0] = 0.0f, l.direction[1] = 0.2f, l.direction[2] = -1.0f;
       l.edge_u[0] = 1.0f, l.edge_u[1] = 0.0f, l.edge_u[2] = 0.0f;
       const std::string dir = coray_test_data_path("ies");
       l.photometry = ies_photometry(read_ies_file(dir + "/erco_lm63-2002_medium_scatter.ies"));
       return l;
     }},
};

// The kernels to compare: W = 1 first (the baseline), then SSE4 at 4 lanes, AVX2 at
// 8 lanes when a wider ISA is the best (the issues' Table 2 aim is stated for AVX2
// W = 8), the widest ISA at its native width, and that ISA at 16 lanes when it is
// narrower.
std::vector<KernelChoice> kernels_to_compare(int& simd_index) {
  const std::vector<KernelChoice> all = available_kernels();
  const KernelChoice best = best_native_kernel();
  auto has = [&](const std::string& isa, int width) {
    return std::any_of(all.begin(), all.end(), [&](const KernelChoice& k) { return k.isa == isa && k.width == width; });
  };
  std::vector<KernelChoice> out = {{"scalar", 1}};
  if (has("sse4", 4) && best.isa != "sse4") out.push_back({"sse4", 4});
  if (has("avx2", 8) && best.isa == "avx512") out.push_back({"avx2", 8});
  simd_index = int(out.size());
  if (best.isa != "scalar") out.push_back(best);
  if (best.width < 16 && has(best.isa, 16)) out.push_back({best.isa, 16});
  if (simd_index >= int(out.size())) simd_index = 0;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CommonArgs args;
  int width = 0, height = 0;
  std::string only;  // --lights: comma-separated names of kLightCases to run (default all)
  for (int i = 1; i < argc; ++i) {
    if (parse_common_arg(argc, argv, i, args)) continue;
    if (!std::strcmp(argv[i], "--lights") && i + 1 < argc) {
      // Built piece by piece: "," + std::string&& and = "," trip GCC 12's false -Wrestrict.
      only.assign(1, ',');
      only += argv[++i];
      only.push_back(',');
    }
    else if (!std::strcmp(argv[i], "--width") && i + 1 < argc) width = std::max(8, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--height") && i + 1 < argc) height = std::max(8, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: light_bench [--quick] [--out DIR] [--repeat N] [--width W --height H] [--lights a,b]\n");
      return 2;
    }
  }
  const int repeat = args.repeat ? args.repeat : (args.quick ? 1 : 5);
  if (!width) width = args.quick ? 128 : 512;
  if (!height) height = args.quick ? 96 : 384;

  BenchScene scene;
  const uint32_t ground = scene.add_material(lambert(0.6f));
  const uint32_t ball = scene.add_material(lambert(0.8f));
  scene.add_mesh(rect_z(-10.0f, -10.0f, 10.0f, 10.0f, 0.0f), ground);
  std::size_t triangles = 2;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) {
      const float centre[3] = {-1.5f + float(i), -1.5f + float(j), 0.35f};
      const BenchMesh sphere = uv_sphere(centre, 0.35f, 48, 24);
      triangles += sphere.indices.size() / 3;
      scene.add_mesh(sphere, ball);
    }
  scene.build();

  CameraParams cam;
  cam.position[0] = 0.0f, cam.position[1] = -5.0f, cam.position[2] = 3.5f;
  cam.look_at[0] = 0.0f, cam.look_at[1] = 0.0f, cam.look_at[2] = 0.3f;
  cam.up[0] = 0.0f, cam.up[1] = 0.0f, cam.up[2] = 1.0f;
  cam.vertical_fov_degrees = 45.0f;
  RenderParams params;
  params.max_depth = 0;

  int simd_index = 0;
  const std::vector<KernelChoice> kernels = kernels_to_compare(simd_index);
  std::printf("light_bench: %zu triangles, %dx%d, one thread (CPU time), best of %d rounds; area lights %u samples\n", triangles, width,
              height, repeat, LightParams{}.samples);

  std::vector<const LightCase*> cases;
  for (const LightCase& lc : kLightCases)
    if (only.empty() || only.find(std::string(",") + lc.name + ",") != std::string::npos) cases.push_back(&lc);
  if (cases.empty()) BenchScene::die("--lights names none of the light types");

  // seconds[k][0] is the base frame, seconds[k][1 + i] the frame lit by cases[i]:
  // the best over the rounds (round 0 untimed), each configuration once per round.
  const std::size_t n_cases = cases.size();
  std::vector<std::vector<double>> seconds(kernels.size(), std::vector<double>(n_cases + 1, 1e30));
  std::vector<uint64_t> shadow_rays(n_cases + 1, 0);
  Framebuffer fb(width, height);
  for (int round = 0; round <= repeat; ++round)
    for (std::size_t c = 0; c <= n_cases; ++c) {
      std::vector<LightParams> lights;
      if (c > 0) lights.push_back(cases[c - 1]->make());
      scene.set_lights(lights);
      for (std::size_t k = 0; k < kernels.size(); ++k) {
        RenderStats stats;
        const double t = cpu_seconds([&] { stats = render_one_thread(scene.rs, cam, params, fb, kernels[k]); });
        if (round > 0) seconds[k][c] = std::min(seconds[k][c], t);
        shadow_rays[c] = stats.shadow_rays;  // the same for every kernel
      }
    }

  FILE* csv = open_csv(args.out_dir, "light_types.csv",
                       "light,isa,width,frame_ms,base_ms,light_ms,shadow_rays,ns_per_shadow_ray,light_speedup_vs_w1");
  auto light_ms = [&](std::size_t k, std::size_t c) { return (seconds[k][c] - seconds[k][0]) * 1e3; };
  std::printf("\nframe without lights (base): ");
  for (std::size_t k = 0; k < kernels.size(); ++k)
    std::printf("%s%s %.2f ms", k ? ", " : "", kernels[k].label().c_str(), seconds[k][0] * 1e3);
  std::printf("\n\nlight cost = frame lit by the light - base, ms (x: speedup over W=1)\n%-12s %12s", "light type",
              "shadow rays");
  for (const KernelChoice& kc : kernels) std::printf(" %16s", kc.label().c_str());
  std::printf("\n");
  for (std::size_t c = 1; c <= n_cases; ++c) {
    std::printf("%-12s %12llu", cases[c - 1]->name, (unsigned long long)shadow_rays[c]);
    for (std::size_t k = 0; k < kernels.size(); ++k) {
      const double ms = light_ms(k, c), x = light_ms(0, c) / ms;
      if (k == 0) std::printf(" %16.2f", ms);
      else std::printf(" %9.2f %5.2fx", ms, x);
      std::fprintf(csv, "%s,%s,%d,%.4f,%.4f,%.4f,%llu,%.3f,%.4f\n", cases[c - 1]->name, kernels[k].isa.c_str(),
                   kernels[k].width, seconds[k][c] * 1e3, seconds[k][0] * 1e3, ms, (unsigned long long)shadow_rays[c],
                   shadow_rays[c] ? ms * 1e6 / double(shadow_rays[c]) : 0.0, x);
    }
    std::printf("\n");
  }
  for (std::size_t k = 0; k < kernels.size(); ++k)
    std::fprintf(csv, "base,%s,%d,%.4f,%.4f,0,0,0,%.4f\n", kernels[k].isa.c_str(), kernels[k].width,
                 seconds[k][0] * 1e3, seconds[k][0] * 1e3, seconds[0][0] / seconds[k][0]);
  std::fclose(csv);

  const KernelChoice& simd = kernels[std::size_t(simd_index)];
  std::printf("\n| light type | W=1 time (ms) | SIMD time (ms, %s) | speedup |\n|---|---|---|---|\n",
              simd.label().c_str());
  for (std::size_t c = 1; c <= n_cases; ++c)
    std::printf("| %s | %.2f | %.2f | %.2fx |\n", cases[c - 1]->name, light_ms(0, c),
                light_ms(std::size_t(simd_index), c), light_ms(0, c) / light_ms(std::size_t(simd_index), c));
  std::printf("wrote %s/light_types.csv\n", args.out_dir.c_str());
  return 0;
}
