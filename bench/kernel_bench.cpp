// kernel_bench: what skipping unused features saves (DESIGN.md "Skip what the scene
// does not need"). The same scenes, each using one more feature, rendered with the
// general shading kernel (every feature compiled in, switched per packet at run time)
// and with the specialised kernel their features fit (render_kernels.h), at the best
// ISA's native width on one thread (CPU time, best of the repeats). Writes
// DIR/kernel_features.csv.
//
//   kernel_bench [--quick] [--out DIR] [--repeat N]
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "bench_util.h"
#include "material/brdf_generate.h"

using namespace coray;
using namespace coray_bench;

namespace {


LightParams omni() {
  LightParams l;
  l.position[0] = 1.0f, l.position[1] = -1.0f, l.position[2] = 4.0f;
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  CommonArgs args;
  for (int i = 1; i < argc; ++i) {
    if (parse_common_arg(argc, argv, i, args)) continue;
    std::fprintf(stderr, "usage: kernel_bench [--quick] [--out DIR] [--repeat N]\n");
    return 2;
  }
  const int repeat = args.repeat ? args.repeat : (args.quick ? 1 : 5);
  const int width = args.quick ? 128 : 512, height = args.quick ? 96 : 384;
  const KernelChoice native = best_native_kernel();

  // The materials a case may put on the spheres.
  MaterialParams glossy = lambert(0.5f);
  glossy.specular[0] = glossy.specular[1] = glossy.specular[2] = 0.3f;
  MaterialParams mirror;
  mirror.type = MaterialType::kMirror;
  mirror.specular[0] = mirror.specular[1] = mirror.specular[2] = 0.9f;
  MaterialParams glass;
  glass.type = MaterialType::kDielectric;
  WardParams ward;
  MaterialParams tab;
  tab.type = MaterialType::kTabulated;
  tab.brdf = std::make_shared<const BrdfTable>(tabulate_brdf(
      BrdfTableKind::kIsotropic, brdf_isotropic_grid(16, 17),
      [ward](const double wi[3], const double wo[3]) { return ward_brdf(ward, wi, wo); }, "ward"));

  struct Case {
    const char* name;
    MaterialParams sphere_material;
    std::vector<LightParams> lights;
    bool environment;
  };
  LightParams rect = omni();
  rect.type = LightType::kRectangle;
  rect.edge_v[1] = -1.0f;  // facing down
  rect.samples = 4;
  const std::vector<Case> cases = {
      {"lambert + omni", lambert(0.8f), {omni()}, false},
      {"+ specular", glossy, {omni()}, false},
      {"+ mirror", mirror, {omni()}, false},
      {"+ glass", glass, {omni()}, false},
      {"+ rectangle light", glossy, {omni(), rect}, false},
      {"+ environment", glossy, {omni()}, true},
      {"+ tabulated BRDF", tab, {omni()}, false},
  };

  CameraParams cam;
  cam.position[0] = 0.0f, cam.position[1] = -5.0f, cam.position[2] = 3.5f;
  cam.look_at[0] = 0.0f, cam.look_at[1] = 0.0f, cam.look_at[2] = 0.3f;
  cam.up[0] = 0.0f, cam.up[1] = 0.0f, cam.up[2] = 1.0f;
  RenderParams params;
  params.max_depth = 3;

  std::printf("kernel_bench: %dx%d, %s W=%d, one thread (CPU time), best of %d\n", width, height, native.isa.c_str(),
              native.width, repeat);
  std::printf("%-20s %-10s %12s %14s %8s\n", "scene", "kernel", "general ms", "specialised ms", "ratio");
  FILE* csv = open_csv(args.out_dir, "kernel_features.csv", "scene,kernel,general_s,specialised_s,ratio");
  std::vector<float> sky(16 * 8 * 4, 0.5f);
  for (const Case& c : cases) {
    BenchScene scene;
    const uint32_t ground = scene.add_material(lambert(0.6f));
    const uint32_t ball = scene.add_material(c.sphere_material);
    scene.add_mesh(rect_z(-10.0f, -10.0f, 10.0f, 10.0f, 0.0f), ground);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const float centre[3] = {-1.2f + 1.2f * float(i), -1.2f + 1.2f * float(j), 0.4f};
        scene.add_mesh(uv_sphere(centre, 0.4f, 48, 24), ball);
      }
    scene.build();
    if (c.environment) {
      EnvironmentParams ep;
      ep.samples = 8;
      scene.rs.environment = std::make_shared<const EnvironmentLight>(16, 8, sky.data(), ep);
    }
    scene.set_lights(c.lights);
    const int which = specialised_kernel_for(scene.rs.features);
    const char* kernel = which >= 0 ? kSpecialisedKernels[which].name : "general";
    Framebuffer fb(width, height);
    KernelChoice general = native, specialised = native;
    general.general = true;
    specialised.general = false;
    double tg = 1e30, ts = 1e30;
    for (int r = 0; r <= repeat; ++r) {  // alternate, round 0 untimed
      const double g = cpu_seconds([&] { render_one_thread(scene.rs, cam, params, fb, general); });
      const double s = cpu_seconds([&] { render_one_thread(scene.rs, cam, params, fb, specialised); });
      if (r > 0) tg = std::min(tg, g), ts = std::min(ts, s);
    }
    std::printf("%-20s %-10s %12.2f %14.2f %7.3fx\n", c.name, kernel, 1e3 * tg, 1e3 * ts, tg / ts);
    if (csv) std::fprintf(csv, "%s,%s,%.6f,%.6f,%.4f\n", c.name, kernel, tg, ts, tg / ts);
  }
  if (csv) std::fclose(csv);
  std::printf("wrote %s/kernel_features.csv\n", args.out_dir.c_str());
  return 0;
}
