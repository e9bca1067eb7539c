// seed_scenes_bench: the seed paper's Tables 3 and 4 for its three scenes, re-created
// from real data as scenes/car.json, scenes/glass.json and scenes/room.json: the
// time of one whole frame (coray_render: primary rays, shading, textures, every light
// with its shadow packets, reflection and refraction to the scene's depth) with
// W = 1 (an isa=scalar device) and with each packet width the CPU runs (sse4 W = 4,
// avx2 W = 8, avx512 W = 16: each device's native width), the best of them and its
// speedup over W = 1, with the scene's triangles (instanced ones counted again),
// lights and depth.
//   Table 3: one thread (a device with threads=1; the render runs on the calling
//            thread, timed by that thread's CPU time, as bench_util.h explains)
//   Table 4: all cores (a device with every thread; wall time)
// Configurations run in rounds (each once per round, best of the rounds), so that a
// busy spell of a shared machine hits them alike. Writes DIR/seed_scenes.csv and the
// widest ISA's all-core frame of each scene as DIR/seed_<scene>.png.
//
//   seed_scenes_bench [--quick] [--out DIR] [--repeat N] [--scenes car,glass,room]
//                     [--width W --height H]
//
// --quick: 256x192 instead of the scenes' 1024x768, one round. --repeat: rounds
// (default 2). The scenes' optional system meshes (the Stanford bunny of glmark2-data,
// the Wuson of assimp-testmodels; tools/bootstrap.sh installs both for `make bench`)
// are reported when missing: the run goes on, with fewer triangles.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_util.h"
#include "isa_kernel_lookup.h"
#include "coray/coray.h"
#include "io/scene_description.h"

namespace {

using Clock = std::chrono::steady_clock;

void check(CorayStatus s, const std::string& what) {
  if (s != CORAY_OK) {
    std::fprintf(stderr, "seed_scenes_bench: %s: %s\n", what.c_str(), coray_last_error());
    std::exit(1);
  }
}

// The seed's speedups of its best SSE width over W = 1 (Table 3, one thread).
struct SeedScene {
  const char* name;
  const char* file;
  const char* seed_speedup;
};
constexpr SeedScene kSeedScenes[] = {
    {"car", "car.json", "3.6x"}, {"glass", "glass.json", "2.6x"}, {"room", "room.json", "3.5x"}};

// One device (an ISA, one thread or all) with the scene loaded into it.
struct Config {
  std::string isa;
  bool one_thread = true;
  int64_t width = 1;  // native packet width
  CorayDevice device = nullptr;
  CorayScene scene = nullptr;
  CorayCamera camera = nullptr;
  CorayFramebuffer framebuffer = nullptr;
  CorayRenderSettings settings{};
  CorayTonemapDesc tonemap{};
  double best = 1e30;
  CorayRenderStats stats{};

  Config() = default;
  Config(const Config&) = delete;
  Config& operator=(const Config&) = delete;
  ~Config() {
    coray_release(framebuffer);
    coray_release(camera);
    coray_release(scene);
    coray_release(device);
  }

  void load(const std::string& path, int width_px, int height_px) {
    const std::string config = "isa=" + isa + (one_thread ? ",threads=1" : "") + ",verbose=0";
    check(coray_device_create(config.c_str(), &device), config);
    check(coray_device_get_property(device, CORAY_DEVICE_PROPERTY_NATIVE_WIDTH, &width), "native width");
    coray_render_settings_init(&settings);
    coray_tonemap_desc_init(&tonemap);
    check(coray_scene_load(device, path.c_str(), &scene, &camera, &settings, &tonemap), path);
    if (width_px > 0) settings.width = uint32_t(width_px), settings.height = uint32_t(height_px);
    check(coray_framebuffer_create(device, settings.width, settings.height, 0, &framebuffer), "framebuffer");
  }

  // One frame; keeps the best time (thread CPU time on one thread, wall time on all).
  void render_once() {
    CorayRenderStats s{};
    s.struct_size = sizeof s;
    const auto wall0 = Clock::now();
    const double cpu = coray_bench::cpu_seconds(
        [&] { check(coray_render(scene, camera, framebuffer, &settings, nullptr, nullptr, &s), "render"); });
    const double wall = std::chrono::duration<double>(Clock::now() - wall0).count();
    const double t = one_thread ? cpu : wall;
    if (t < best) best = t, stats = s;
  }

  std::string label() const { return isa + " W=" + std::to_string(width); }
  double rays() const { return double(stats.primary_rays + stats.shadow_rays + stats.secondary_rays); }
};

struct SceneFacts {
  uint64_t triangles = 0;
  size_t lights = 0;
  uint32_t depth = 0;
  uint32_t width = 0, height = 0;
  std::vector<std::string> notes;
};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream ss(list);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  coray_bench::CommonArgs args;
  std::vector<std::string> wanted = {"car", "glass", "room"};
  int width_px = 0, height_px = 0;
  for (int i = 1; i < argc; ++i) {
    if (coray_bench::parse_common_arg(argc, argv, i, args)) continue;
    if (!std::strcmp(argv[i], "--scenes") && i + 1 < argc) wanted = split(argv[++i]);
    else if (!std::strcmp(argv[i], "--width") && i + 1 < argc) width_px = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--height") && i + 1 < argc) height_px = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: seed_scenes_bench [--quick] [--out DIR] [--repeat N] [--scenes car,glass,room] "
                   "[--width W --height H]\n");
      return 2;
    }
  }
  if (args.quick && width_px <= 0) width_px = 256, height_px = 192;
  if ((width_px > 0) != (height_px > 0)) {
    std::fprintf(stderr, "seed_scenes_bench: give both --width and --height\n");
    return 2;
  }
  const int rounds = args.repeat > 0 ? args.repeat : (args.quick ? 1 : 2);
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());

  std::vector<std::string> isas;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"})
    if ((isa_kernels_named(isa) != nullptr)) isas.push_back(isa);

  std::printf("seed_scenes_bench: ISAs %s; %u cores; best of %d round%s; %s\n", [&] {
    std::string s;
    for (const std::string& isa : isas) s += (s.empty() ? "" : ", ") + isa;
    return s;
  }().c_str(), cores, rounds, rounds == 1 ? "" : "s", width_px > 0 ? "image size overridden" : "the scenes' image size");

  FILE* csv = coray_bench::open_csv(args.out_dir, "seed_scenes.csv",
                                    "scene,triangles,lights,depth,width,height,threads,isa,packet_width,seconds,timer,"
                                    "primary_rays,shadow_rays,secondary_rays,mrays_per_s,speedup_vs_w1,best");
  struct TableRow {
    std::string scene;
    SceneFacts facts;
    double w1 = 0, best = 0;
    std::string best_label;
    std::vector<std::pair<std::string, double>> all;  // every width
  };
  std::vector<TableRow> table[2];  // [0]: one thread, [1]: all cores
  bool incomplete = false;

  for (const std::string& name : wanted) {
    const SeedScene* seed = nullptr;
    for (const SeedScene& s : kSeedScenes)
      if (name == s.name) seed = &s;
    if (!seed) {
      std::fprintf(stderr, "seed_scenes_bench: unknown scene '%s' (car, glass, room)\n", name.c_str());
      return 2;
    }
    const std::string path = std::string(CORAY_SOURCE_DIR) + "/scenes/" + seed->file;

    // What the file holds: lights, depth and the notes of skipped optional meshes.
    SceneFacts facts;
    try {
      const coray::SceneDescription desc = coray::load_scene_file(path);
      facts.lights = desc.lights.size();
      facts.notes = desc.notes;
    } catch (const coray::SceneFileError& e) {
      std::fprintf(stderr, "seed_scenes_bench: %s\n", e.what());
      return 1;
    }
    for (const std::string& note : facts.notes) {
      std::printf("  note: %s\n", note.c_str());
      std::fflush(stdout);
      if (note.find("optional mesh") != std::string::npos) incomplete = true;
    }

    for (int mode = 0; mode < 2; ++mode) {
      std::vector<std::unique_ptr<Config>> configs;
      for (const std::string& isa : isas) {
        auto c = std::make_unique<Config>();
        c->isa = isa;
        c->one_thread = mode == 0;
        c->load(path, width_px, height_px);
        configs.push_back(std::move(c));
      }
      CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
      check(coray_scene_get_info(configs[0]->scene, &info), "scene info");
      facts.triangles = info.triangle_count;
      facts.depth = configs[0]->settings.max_depth;
      facts.width = configs[0]->settings.width, facts.height = configs[0]->settings.height;
      for (int r = 0; r < rounds; ++r)
        for (auto& c : configs) c->render_once();

      TableRow row;
      row.scene = name;
      row.facts = facts;
      row.w1 = configs[0]->best;
      row.best = 1e30;
      for (size_t k = 1; k < configs.size(); ++k)
        if (configs[k]->best < row.best) row.best = configs[k]->best, row.best_label = configs[k]->label();
      if (configs.size() == 1) row.best = row.w1, row.best_label = configs[0]->label();
      for (auto& c : configs) {
        row.all.emplace_back(c->label(), c->best);
        const unsigned threads = mode == 0 ? 1u : cores;
        std::fprintf(csv, "%s,%llu,%zu,%u,%u,%u,%u,%s,%lld,%.5f,%s,%llu,%llu,%llu,%.4f,%.4f,%d\n", name.c_str(),
                     (unsigned long long)facts.triangles, facts.lights, facts.depth, facts.width, facts.height, threads,
                     c->isa.c_str(), (long long)c->width, c->best, mode == 0 ? "thread_cpu" : "wall",
                     (unsigned long long)c->stats.primary_rays, (unsigned long long)c->stats.shadow_rays,
                     (unsigned long long)c->stats.secondary_rays, c->rays() / c->best * 1e-6, row.w1 / c->best,
                     c->label() == row.best_label ? 1 : 0);
      }
      std::fflush(csv);
      std::printf("  %-6s %-9s", name.c_str(), mode == 0 ? "1 thread" : "all cores");
      for (auto& [label, t] : row.all) std::printf("  %s %.3f s", label.c_str(), t);
      std::printf("  (%.2f M rays/frame)\n", configs[0]->rays() * 1e-6);
      std::fflush(stdout);
      if (mode == 1) {
        const std::string png = args.out_dir + "/seed_" + name + ".png";
        check(coray_framebuffer_write_png(configs.back()->framebuffer, png.c_str(), &configs.back()->tonemap), png);
      }
      table[mode].push_back(row);
    }
  }
  std::fclose(csv);

  const char* titles[2] = {"Table 3: one thread (thread CPU seconds per frame)", nullptr};
  std::string title4 = "Table 4: all cores (" + std::to_string(cores) + " threads, wall seconds per frame)";
  titles[1] = title4.c_str();
  for (int mode = 0; mode < 2; ++mode) {
    std::printf("\n%s\n", titles[mode]);
    std::printf("%-7s %10s %7s %6s %10s %10s %-12s %8s %6s\n", "scene", "triangles", "lights", "depth", "W=1 s",
                "best W s", "best W", "speedup", "seed");
    for (const TableRow& row : table[mode]) {
      const char* seed = "";
      for (const SeedScene& s : kSeedScenes)
        if (row.scene == s.name && mode == 0) seed = s.seed_speedup;
      std::printf("%-7s %10llu %7zu %6u %10.3f %10.3f %-12s %7.2fx %6s\n", row.scene.c_str(),
                  (unsigned long long)row.facts.triangles, row.facts.lights, row.facts.depth, row.w1, row.best,
                  row.best_label.c_str(), row.w1 / row.best, seed);
    }
  }
  std::printf("\nimage %ux%u; the seed's speedups are for SSE (W = 4) on one thread.\n",
              table[0].empty() ? 0u : table[0][0].facts.width, table[0].empty() ? 0u : table[0][0].facts.height);
  if (incomplete)
    std::printf("WARNING: an optional system mesh was missing (see the notes above): install glmark2-data and "
                "assimp-testmodels (tools/bootstrap.sh) for the full scenes.\n");
  std::printf("wrote %s/seed_scenes.csv\n", args.out_dir.c_str());
  return 0;
}
