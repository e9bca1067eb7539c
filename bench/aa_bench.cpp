// aa_bench [--quick] [--out DIR] [--scenes a,b,...] [--seed-size WxH] [--reference-spp N]
//          [--repeat N] [--modes uniform,adaptive,adaptive_high] [--reference-cache DIR]
// — anti-aliasing error against
// time: uniform 1, 4, 9, 16, 25 spp and the two adaptive modes, against a 256-spp
// stratified reference, on a synthetic edge scene ("edges": white half-planes and thin
// wires at several angles, and a lit sphere, on black), the demo scene
// (scenes/demo.json) and the seed's three scenes (scenes/car.json, glass.json,
// room.json). Writes DIR/aa_error.csv:
//   scene,mode,spp,shaded_rays_per_pixel,id_rays_per_pixel,refined_share,seconds,rmse,max_error,
//   shadow_rays_per_pixel,rmse_clamped
// (shadow_rays_per_pixel: the light samples, counted apart from the shaded rays;
// id_rays_per_pixel: the visibility map's samples per pixel, traced as id-only rays
// or rasterized, whichever the renderer's default picks; visibility_bench compares
// the two.)
// Errors are on the linear RGB in cd/m^2 divided by the reference image's mean
// luminance-ish level (the mean of its RGB), so the scenes compare. Time: the wall
// time of the render on one thread (threads=1), best of `repeat` runs. The reference
// is rendered on every thread (the image does not depend on the thread count).
// Sizes: edges and demo 512x384, the seed scenes 256x192 (each pixel of theirs costs
// several times a demo pixel: area-light shadow rays); --quick: 192x144 and 128x96,
// a 64-spp reference, one run each. --seed-size: the seed scenes at another size (their
// own is 1024x768); --reference-cache: reference images kept in DIR and reused (named
// by scene, size and samples only: empty DIR when the renderer or a scene changes).
// rmse_clamped (a last column): both images clamped at kClampLevels times the
// reference's mean first.
// bench/plot_aa.py makes DIR/aa_error.png from it.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "aa_edge_scene.h"
#include "coray/coray.h"

namespace {

// rmse_clamped: both images clamped at this many times the reference's mean first, as
// bench/peers/peer_bench.py does (CLAMP): about what a display shows, where the linear
// RMSE is mostly that of a few pixels hundreds of times the mean (sky, highlights).
constexpr double kClampLevels = 10.0;

void check(CorayStatus s, const char* what) {
  if (s != CORAY_OK) {
    std::fprintf(stderr, "aa_bench: %s: %s\n", what, coray_last_error());
    std::exit(1);
  }
}

struct Image {
  std::vector<float> rgb;
  int w = 0, h = 0;
};

struct Loaded {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  CorayRenderSettings settings{};
};

struct Run {
  Image image;
  CorayRenderStats stats{};
  double seconds = 0;
};

Run render(Loaded& l, uint32_t mode, uint32_t spp, int repeat) {
  CorayRenderSettings s = l.settings;
  s.aa_mode = mode;
  s.samples_per_pixel = spp;
  CorayFramebuffer fb = nullptr;
  check(coray_framebuffer_create(l.device, s.width, s.height, 0, &fb), "framebuffer");
  Run r;
  r.seconds = 1e30;
  r.stats.struct_size = sizeof(CorayRenderStats);
  for (int i = 0; i < repeat; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    check(coray_render(l.scene, l.camera, fb, &s, nullptr, nullptr, &r.stats), "render");
    r.seconds = std::min(r.seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  void* data = nullptr;
  size_t stride = 0;
  check(coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride), "map");
  r.image.w = int(s.width), r.image.h = int(s.height);
  r.image.rgb.resize(std::size_t(s.width) * s.height * 3);
  for (uint32_t y = 0; y < s.height; ++y) {
    const float* row = reinterpret_cast<const float*>(static_cast<const char*>(data) + y * stride);
    for (uint32_t x = 0; x < s.width; ++x)
      for (int c = 0; c < 3; ++c) r.image.rgb[(std::size_t(y) * s.width + x) * 3 + c] = row[4 * x + c];
  }
  coray_release(fb);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // a line at a time: long runs show progress in a log
  bool quick = false;
  std::string out = ".";
  std::string only = "edges,demo,car,glass,room";
  std::string seed_size;  // WxH of the seed scenes; empty: the default below
  int reference_arg = 0, repeat_arg = 0;
  std::string modes = ",uniform,adaptive,adaptive_high,";
  std::string reference_cache;  // a folder for the reference images (reused when there)
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else if (!std::strcmp(argv[i], "--scenes") && i + 1 < argc) only = std::string(",") + argv[++i] + ",";
    else if (!std::strcmp(argv[i], "--seed-size") && i + 1 < argc) seed_size = argv[++i];
    else if (!std::strcmp(argv[i], "--reference-spp") && i + 1 < argc) reference_arg = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc) repeat_arg = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--modes") && i + 1 < argc) modes = std::string(",") + argv[++i] + ",";
    else if (!std::strcmp(argv[i], "--reference-cache") && i + 1 < argc) reference_cache = argv[++i];
    else {
      std::fprintf(stderr, "usage: aa_bench [--quick] [--out DIR] [--scenes edges,demo,car,glass,room]\n"
                           "                [--seed-size WxH] [--reference-spp N] [--repeat N]\n"
                           "                [--modes uniform,adaptive,adaptive_high] [--reference-cache DIR]\n");
      return 2;
    }
  }
  if (only.front() != ',') only = "," + only + ",";
  if (modes.front() != ',') modes = "," + modes + ",";
  std::filesystem::create_directories(out);
  const int width = quick ? 192 : 512, height = quick ? 144 : 384;
  const int repeat = repeat_arg > 0 ? repeat_arg : quick ? 1 : 2;
  const uint32_t reference_spp = reference_arg > 0 ? uint32_t(reference_arg) : quick ? 64 : 256;
  const std::string edge_path = out + "/aa_edge_scene.json";
  std::ofstream(edge_path) << coray_bench::edge_scene_json(width, height);
  const std::string scenes_dir = std::string(CORAY_SOURCE_DIR) + "/scenes/";
  int seed_width = quick ? 128 : 256, seed_height = quick ? 96 : 192;
  if (!seed_size.empty() &&
      (std::sscanf(seed_size.c_str(), "%dx%d", &seed_width, &seed_height) != 2 || seed_width < 8 ||
       seed_height < 8 || seed_width > 8192 || seed_height > 8192)) {
    std::fprintf(stderr, "aa_bench: --seed-size '%s' is not WxH with 8 <= W, H <= 8192\n", seed_size.c_str());
    return 2;
  }
  struct SceneRun {
    const char* name;
    std::string path;
    int width, height;
  };
  const SceneRun scene_runs[] = {{"edges", edge_path, width, height},
                                 {"demo", scenes_dir + "demo.json", width, height},
                                 {"car", scenes_dir + "car.json", seed_width, seed_height},
                                 {"glass", scenes_dir + "glass.json", seed_width, seed_height},
                                 {"room", scenes_dir + "room.json", seed_width, seed_height}};

  std::FILE* csv = std::fopen((out + "/aa_error.csv").c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "aa_bench: cannot write %s/aa_error.csv\n", out.c_str());
    return 1;
  }
  std::fprintf(csv,
               "scene,mode,spp,shaded_rays_per_pixel,id_rays_per_pixel,refined_share,seconds,rmse,max_error,"
               "shadow_rays_per_pixel,rmse_clamped\n");
  for (const SceneRun& run : scene_runs) {
    if (only.find(std::string(",") + run.name + ",") == std::string::npos) continue;
    const char* name = run.name;
    const std::string& path = run.path;
    const int w = run.width, h = run.height;
    auto load = [&](Loaded& l, const char* config) {
      check(coray_device_create(config, &l.device), "device");
      coray_render_settings_init(&l.settings);
      check(coray_scene_load(l.device, path.c_str(), &l.scene, &l.camera, &l.settings, nullptr), path.c_str());
      l.settings.width = uint32_t(w), l.settings.height = uint32_t(h);
    };
    Run ref;
    const std::string cached = reference_cache.empty() ? std::string()
                                                       : reference_cache + "/" + name + "_" + std::to_string(w) + "x" +
                                                             std::to_string(h) + "_" + std::to_string(reference_spp) +
                                                             "spp.f32";
    if (!cached.empty()) {
      std::ifstream in(cached, std::ios::binary);
      ref.image.w = w, ref.image.h = h;
      ref.image.rgb.resize(std::size_t(w) * h * 3);
      if (!in.read(reinterpret_cast<char*>(ref.image.rgb.data()), std::streamsize(ref.image.rgb.size() * sizeof(float))))
        ref.image.rgb.clear();
    }
    if (ref.image.rgb.empty()) {
      Loaded all;
      load(all, "");
      ref = render(all, CORAY_AA_UNIFORM, reference_spp, 1);
      coray_release(all.camera);
      coray_release(all.scene);
      coray_release(all.device);
      if (!cached.empty()) {
        std::filesystem::create_directories(reference_cache);
        std::ofstream(cached, std::ios::binary)
            .write(reinterpret_cast<const char*>(ref.image.rgb.data()), std::streamsize(ref.image.rgb.size() * sizeof(float)));
      }
    }
    Loaded l;
    load(l, "threads=1");
    double level = 0;
    for (float v : ref.image.rgb) level += v;
    level /= double(ref.image.rgb.size());
    struct Config {
      const char* mode;
      uint32_t aa, spp;
    };
    const Config configs[] = {{"uniform", CORAY_AA_UNIFORM, 1},  {"uniform", CORAY_AA_UNIFORM, 4},
                              {"uniform", CORAY_AA_UNIFORM, 9},  {"uniform", CORAY_AA_UNIFORM, 16},
                              {"uniform", CORAY_AA_UNIFORM, 25}, {"adaptive", CORAY_AA_ADAPTIVE, 1},
                              {"adaptive_high", CORAY_AA_ADAPTIVE_HIGH, 1}};
    for (const Config& c : configs) {
      if (modes.find(std::string(",") + c.mode + ",") == std::string::npos) continue;
      const Run r = render(l, c.aa, c.spp, repeat);
      double sum = 0, sum_clamped = 0, worst = 0;
      const double top = kClampLevels * level;
      for (std::size_t i = 0; i < r.image.rgb.size(); ++i) {
        const double a = double(r.image.rgb[i]), b = double(ref.image.rgb[i]);
        const double d = (a - b) / level, dc = (std::min(a, top) - std::min(b, top)) / level;
        sum += d * d;
        sum_clamped += dc * dc;
        worst = std::max(worst, std::fabs(d));
      }
      const double pixels = double(w) * h;
      const double rmse = std::sqrt(sum / double(r.image.rgb.size()));
      const double rmse_clamped = std::sqrt(sum_clamped / double(r.image.rgb.size()));
      const double shadow = double(r.stats.shadow_rays) / pixels;
      std::fprintf(csv, "%s,%s,%u,%.4f,%.3f,%.4f,%.4f,%.6f,%.6f,%.3f,%.6f\n", name, c.mode, c.spp,
                   double(r.stats.primary_rays) / pixels, double(r.stats.visibility_rays) / pixels,
                   double(r.stats.refined_pixels) / pixels, r.seconds, rmse, worst, shadow, rmse_clamped);
      std::printf("%-6s %-14s spp %2u: %6.3f shaded + %5.2f map samples + %6.1f shadow rays/px, %5.1f%% refined, "
                  "%7.3f s, rmse %.5f (clamped %.5f), max %.4f\n",
                  name, c.mode, c.spp, double(r.stats.primary_rays) / pixels, double(r.stats.visibility_rays) / pixels,
                  shadow, 100.0 * double(r.stats.refined_pixels) / pixels, r.seconds, rmse, rmse_clamped, worst);
    }
    coray_release(l.camera);
    coray_release(l.scene);
    coray_release(l.device);
  }
  std::fclose(csv);
  std::printf("wrote %s/aa_error.csv\n", out.c_str());
  return 0;
}
