// render_bench: the seed paper's per-stage table for the bundled demo scene at
// 1024x768, scalar (W = 1) against the widest packets, in one run:
//   trace    primary rays only (coray_intersect1 on a scalar device against
//            coray_intersect16 / the native width on the best device), one thread
//   frame    the whole image through coray_render (shading, textures, lights,
//            shadow, reflection and refraction packets), one thread
//   shade    frame - trace: everything after the primary hits
//   texture  1024x768 trilinear lookups (scalar kernel vs the widest)
//   tonemap  Reinhard + sRGB of the 1024x768 frame to rgba8 (scalar vs widest)
// plus the frame time on one thread and on all threads. Writes DIR/render_stages.csv
// and DIR/render_frame.csv.
//
//   render_bench [--quick] [--out DIR] [--repeat N] [--scene FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bench_scene_file.h"
#include "isa_kernel_lookup.h"
#include "coray/coray.h"
#include "image/tonemap.h"
#include "kernels/batch_kernels.h"
#include "render/camera_frame.h"
#include "simd/cpu_isa.h"

using Clock = std::chrono::steady_clock;

namespace {

template <typename Fn>
double best_seconds(int repeat, const Fn& fn) {
  fn();
  double best = 1e30;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    fn();
    best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

void check(CorayStatus s, const char* what) { coray_bench::check_ok("render_bench", s, what); }

using Loaded = coray_bench::LoadedSceneFile;

void load(Loaded& l, const std::string& config, const std::string& path) {
  l.load("render_bench", config, path);
  l.settings.width = 1024;
  l.settings.height = 768;
}

double frame_seconds(Loaded& l, CorayFramebuffer fb, int repeat, CorayRenderStats* stats) {
  return best_seconds(repeat, [&] { check(coray_render(l.scene, l.camera, fb, &l.settings, nullptr, nullptr, stats), "render"); });
}

// Primary rays of the camera for every pixel centre, in 4x4 blocks (the renderer's
// packet layout), as CorayRay16 packets.
std::vector<CorayRay16> primary_packets(Loaded& l) {
  CorayCameraDesc desc{};
  desc.struct_size = sizeof desc;
  check(coray_camera_get(l.camera, &desc), "camera");
  coray::CameraParams p;
  std::memcpy(p.position, desc.position, sizeof p.position);
  std::memcpy(p.look_at, desc.look_at, sizeof p.look_at);
  std::memcpy(p.up, desc.up, sizeof p.up);
  p.vertical_fov_degrees = desc.vertical_fov_degrees;
  const coray::CameraFrame f = coray::make_camera_frame(p, 1024, 768);
  std::vector<CorayRay16> packets;
  for (int by = 0; by < 768; by += 4)
    for (int bx = 0; bx < 1024; bx += 4) {
      CorayRay16 r{};
      for (int i = 0; i < 16; ++i) {
        const float x = float(bx + i % 4) + 0.5f, y = float(by + i / 4) + 0.5f;
        const float nx = (2.0f * x / 1024.0f - 1.0f) * f.tan_half_width;
        const float ny = (1.0f - 2.0f * y / 768.0f) * f.tan_half_height;
        float d[3];
        for (int a = 0; a < 3; ++a) d[a] = f.forward[a] + nx * f.right[a] + ny * f.up[a];
        r.org_x[i] = f.origin[0], r.org_y[i] = f.origin[1], r.org_z[i] = f.origin[2];
        r.dir_x[i] = d[0], r.dir_y[i] = d[1], r.dir_z[i] = d[2];
        r.tnear[i] = 0.0f;
        r.tfar[i] = INFINITY;
      }
      packets.push_back(r);
    }
  return packets;
}

double trace_seconds(Loaded& l, const std::vector<CorayRay16>& packets, bool scalar, int repeat) {
  int32_t valid[16];
  for (int& v : valid) v = -1;
  return best_seconds(repeat, [&] {
    for (const CorayRay16& p : packets) {
      if (scalar) {
        for (int i = 0; i < 16; ++i) {
          const CorayRay r{p.org_x[i], p.org_y[i], p.org_z[i], p.tnear[i], p.dir_x[i], p.dir_y[i], p.dir_z[i], p.tfar[i]};
          CorayHit h;
          coray_intersect1(l.scene, &r, &h);
        }
      } else {
        CorayHit16 h;
        coray_intersect16(valid, l.scene, &p, &h);
      }
    }
  });
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = ".";
  std::string scene = std::string(CORAY_SOURCE_DIR) + "/scenes/demo.json";
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) repeat = 1;
    else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--scene") && i + 1 < argc) scene = argv[++i];
    else {
      std::fprintf(stderr, "usage: render_bench [--quick] [--out DIR] [--repeat N] [--scene FILE]\n");
      return 2;
    }
  }
  const std::string best = coray::isa_name(coray::cpu_best_isa());
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("render_bench: %s at 1024x768, best ISA %s, %u cores, best of %d\n", scene.c_str(), best.c_str(), cores,
              repeat);

  Loaded scalar1, best1;
  load(scalar1, "isa=scalar,threads=1", scene);
  load(best1, "isa=" + best + ",threads=1", scene);
  CorayFramebuffer fb = nullptr;
  check(coray_framebuffer_create(best1.device, 1024, 768, 0, &fb), "framebuffer");
  CorayFramebuffer fb_scalar = nullptr;
  check(coray_framebuffer_create(scalar1.device, 1024, 768, 0, &fb_scalar), "framebuffer");

  // Stages on one thread.
  const std::vector<CorayRay16> packets = primary_packets(best1);
  const double trace_w1 = trace_seconds(scalar1, packets, true, repeat);
  const double trace_best = trace_seconds(best1, packets, false, repeat);
  CorayRenderStats stats_w1{sizeof(CorayRenderStats), 0, 0, 0, 0, 0, 0}, stats_best = stats_w1;
  const double frame_w1 = frame_seconds(scalar1, fb_scalar, repeat, &stats_w1);
  const double frame_best = frame_seconds(best1, fb, repeat, &stats_best);

  // Texture lookups: one per pixel, footprints of a receding floor (1 to 16 texels).
  const std::size_t n = 1024 * 768;
  std::vector<float> u(n), v(n), fp(n), r(n), g(n), b(n), a(n);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> uni(0.0f, 1.0f);
  for (std::size_t i = 0; i < n; ++i) {
    u[i] = uni(rng) * 8.0f, v[i] = float(i / 1024) / 768.0f * 8.0f, fp[i] = std::exp2(uni(rng) * 4.0f);
  }
  std::vector<float> texels(512 * 512 * 4);
  for (float& t : texels) t = uni(rng);
  const coray::MipPyramid pyramid = coray::MipPyramid::build_linear(512, 512, texels.data());
  const coray::TextureLookups lookups{u.data(), v.data(), fp.data(), r.data(), g.data(), b.data(), a.data(), n};
  const coray::TextureKernels* tex_w1 = family_kernels("scalar", &coray::BatchKernels::texture);
  const coray::TextureKernels* tex_best = &best_batch_kernels().texture;
  const double texture_w1 = best_seconds(repeat, [&] {
    tex_w1->sample_native(pyramid.view(), coray::WrapMode::kRepeat, coray::WrapMode::kRepeat, lookups);
  });
  const double texture_best = best_seconds(repeat, [&] {
    tex_best->sample_native(pyramid.view(), coray::WrapMode::kRepeat, coray::WrapMode::kRepeat, lookups);
  });

  // Tone mapping of the rendered frame.
  void* pixels = nullptr;
  size_t stride = 0;
  check(coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &pixels, &stride), "map");
  const coray::RgbaImageView view{static_cast<const float*>(pixels), 1024, 768, stride / sizeof(float)};
  std::vector<uint8_t> out8(1024 * 768 * 4);
  auto tonemap_with = [&](const coray::TonemapKernels* kernels) {
    coray::TonemapSettings ts;
    ts.kernels = kernels;
    return best_seconds(repeat, [&] { coray::tonemap_to_rgba8(view, ts, out8.data(), 1024 * 4); });
  };
  const double tonemap_w1 = tonemap_with(family_kernels("scalar", &coray::IsaKernels::tonemap));
  const double tonemap_best = tonemap_with(best_isa_kernels().tonemap);

  // The frame on all cores.
  Loaded best_all;
  load(best_all, "isa=" + best, scene);
  CorayFramebuffer fb_all = nullptr;
  check(coray_framebuffer_create(best_all.device, 1024, 768, 0, &fb_all), "framebuffer");
  CorayRenderStats stats_all{sizeof(CorayRenderStats), 0, 0, 0, 0, 0, 0};
  const double frame_all = frame_seconds(best_all, fb_all, repeat, &stats_all);

  struct Row {
    const char* stage;
    double w1, best;
  };
  const Row rows[] = {{"trace (primary)", trace_w1, trace_best},
                      {"shade (frame - trace)", frame_w1 - trace_w1, frame_best - trace_best},
                      {"texture (1 lookup/pixel)", texture_w1, texture_best},
                      {"tone map", tonemap_w1, tonemap_best},
                      {"frame", frame_w1, frame_best}};
  std::printf("\n%-26s %12s %12s %9s   (one thread, %s)\n", "stage", "W=1 ms", best.c_str(), "speedup", best.c_str());
  const std::string stages_csv = out_dir + "/render_stages.csv";
  FILE* csv = std::fopen(stages_csv.c_str(), "w");
  if (csv) std::fprintf(csv, "stage,w1_ms,best_ms,best_isa,speedup\n");
  for (const Row& row : rows) {
    std::printf("%-26s %12.2f %12.2f %8.2fx\n", row.stage, row.w1 * 1e3, row.best * 1e3, row.w1 / row.best);
    if (csv) std::fprintf(csv, "%s,%.4f,%.4f,%s,%.4f\n", row.stage, row.w1 * 1e3, row.best * 1e3, best.c_str(), row.w1 / row.best);
  }
  if (csv) std::fclose(csv);
  auto rays = [](const CorayRenderStats& s) { return double(s.primary_rays + s.shadow_rays + s.secondary_rays); };
  std::printf("\nframe 1024x768: W=1 1 thread %.3f s; %s 1 thread %.3f s; %s %u threads %.3f s (%.2fx of 1 thread)\n",
              frame_w1, best.c_str(), frame_best, best.c_str(), cores, frame_all, frame_best / frame_all);
  std::printf("rays per frame: %.0f primary, %.0f shadow, %.0f secondary; %.2f Mrays/s on all threads\n",
              double(stats_all.primary_rays), double(stats_all.shadow_rays), double(stats_all.secondary_rays),
              rays(stats_all) / frame_all * 1e-6);
  const std::string frame_csv = out_dir + "/render_frame.csv";
  if (FILE* f = std::fopen(frame_csv.c_str(), "w")) {
    std::fprintf(f, "isa,threads,seconds,rays,mrays_per_s\n");
    std::fprintf(f, "scalar,1,%.5f,%.0f,%.4f\n", frame_w1, rays(stats_w1), rays(stats_w1) / frame_w1 * 1e-6);
    std::fprintf(f, "%s,1,%.5f,%.0f,%.4f\n", best.c_str(), frame_best, rays(stats_best), rays(stats_best) / frame_best * 1e-6);
    std::fprintf(f, "%s,%u,%.5f,%.0f,%.4f\n", best.c_str(), cores, frame_all, rays(stats_all), rays(stats_all) / frame_all * 1e-6);
    std::fclose(f);
  }
  coray_release(fb_all);
  coray_release(fb);
  coray_release(fb_scalar);
  return 0;
}
