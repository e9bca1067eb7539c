// visibility_bench [--quick] [--out DIR] [--repeat N] [--scenes demo,edges,car,glass,room]
//                  [--width W --height H]
//
// The adaptive anti-aliasing visibility map made two ways (src/render/
// visibility_map_impl.h): id-only ray packets through its jittered samples, or the
// frame's triangles rasterized at the same samples (visibility_raster.h). Per scene
// and visibility factor S (4: adaptive, 6: adaptive_high), on one thread, in
// milliseconds per frame:
//   map        the grids of every tile filled: traced; rasterized = the per-frame
//              projection and binning ("setup") plus the tiles' depth-tested passes
//   frame      the whole adaptive frame (render_frame) with either map
// and how far the two agree: the share of map samples whose instance or triangle
// differs, and the pixels of the two frames that differ at all. Scenes: the bundled
// demo (scenes/demo.json), the synthetic edge scene of aa_bench (aa_edge_scene.h) and
// the seed's three (scenes/car.json, glass.json, room.json; the optional system meshes
// are used where installed, as seed_scenes_bench says), 1024 x 768 (--quick: 256 x
// 192, one round). Time: the thread's CPU time (bench_util.h), the best of --repeat
// rounds (default 2), each configuration once per round. Writes DIR/visibility.csv:
//   scene,S,triangles,drawn_triangles,bin_refs_per_triangle,samples,map_trace_ms,
//   raster_setup_ms,raster_tiles_ms,map_raster_ms,map_speedup,frame_trace_ms,
//   frame_raster_ms,frame_speedup,map_differ_share,map_differ_share_no_ties,
//   frame_pixels_differ,auto_method
// (map_differ_share_no_ties leaves out the samples where both fills see a surface at
// the same distance: coplanar overlaps, which rounding decides either way.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "aa_edge_scene.h"
#include "isa_kernel_lookup.h"
#include "bench_scene_file.h"
#include "bench_util.h"
#include "coray/coray.h"
#include "capi/camera.h"
#include "capi/desc_convert.h"
#include "capi/handles.h"
#include "capi/scene.h"
#include "render/adaptive_kernels.h"
#include "render/visibility_grid.h"
#include "render/visibility_raster.h"

namespace {

using namespace coray;
using coray_bench::thread_cpu_seconds;

// A scene file loaded through the C API (one thread); the bench reads its committed state.
struct Loaded : coray_bench::LoadedSceneFile {
  explicit Loaded(const std::string& path) { load("visibility_bench", "threads=1", path); }
};

struct Row {
  std::string scene;
  int S = 0;
  uint64_t triangles = 0, drawn = 0, bin_refs = 0, samples = 0;
  double map_trace = 1e30, setup = 1e30, tiles = 1e30, map_raster = 1e30;
  double frame_trace = 1e30, frame_raster = 1e30;
  uint64_t map_differ = 0, map_ties = 0, pixels_differ = 0;
  bool auto_raster = false;  // what RenderOptions' default (kAuto) picks
};

// Samples whose instance or triangle differ between two fills, and among them those
// where both see a surface at the same distance (1e-4 relative): coplanar overlaps
// (z-fighting, which float rounding decides either way) or a sample on the edge
// shared by two triangles, rather than a silhouette.
struct Agreement {
  uint64_t differ = 0, ties = 0;
};

// The map of every tile, traced (raster null) or rasterized; CPU seconds of the fills
// only (placing the samples is common to both and not counted). `check_against`: the
// traced grids are compared with this fill's.
double fill_all_tiles(const SceneAccel& accel, const CameraFrame& frame, const VisibilityRaster* raster, int S,
                      uint32_t seed, VisibilityFillFn fill, uint64_t* samples, Agreement* check_against) {
  const Framebuffer tiles(frame.width, frame.height);
  double seconds = 0;
  VisibilityGrid g, reference;
  for (int t = 0; t < tiles.tile_count(); ++t) {
    const TileRect rect = tiles.tile(t);
    place_visibility_samples(rect, S, seed, g);
    const double t0 = thread_cpu_seconds();
    const uint64_t n = fill(accel, frame, raster, rect, g);
    seconds += thread_cpu_seconds() - t0;
    if (samples) *samples += n;
    if (check_against) {
      reference = g;
      fill(accel, frame, nullptr, rect, reference);
      for (std::size_t k = 0; k < g.size(); ++k) {
        if (g.inst[k] == reference.inst[k] && g.prim[k] == reference.prim[k]) continue;
        ++check_against->differ;
        const bool both = g.inst[k] >= 0 && reference.inst[k] >= 0;
        check_against->ties += both && std::fabs(g.t[k] - reference.t[k]) <= 1e-4f * reference.t[k] ? 1 : 0;
      }
    }
  }
  return seconds;
}

}  // namespace

int main(int argc, char** argv) {
  coray_bench::CommonArgs args;
  std::string only = "demo,edges,car,glass,room";
  int width = 0, height = 0;
  for (int i = 1; i < argc; ++i) {
    if (coray_bench::parse_common_arg(argc, argv, i, args)) continue;
    if (!std::strcmp(argv[i], "--scenes") && i + 1 < argc) only = argv[++i];
    else if (!std::strcmp(argv[i], "--width") && i + 1 < argc) width = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--height") && i + 1 < argc) height = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: visibility_bench [--quick] [--out DIR] [--repeat N] [--scenes a,b] "
                           "[--width W --height H]\n");
      return 2;
    }
  }
  if (width <= 0 || height <= 0) width = args.quick ? 256 : 1024, height = args.quick ? 192 : 768;
  const int rounds = args.repeat ? args.repeat : args.quick ? 1 : 2;
  std::filesystem::create_directories(args.out_dir);
  const std::string edge_path = args.out_dir + "/visibility_edge_scene.json";
  std::ofstream(edge_path) << coray_bench::edge_scene_json(width, height);
  const std::string scenes_dir = std::string(CORAY_SOURCE_DIR) + "/scenes/";
  const std::vector<std::pair<std::string, std::string>> all = {{"demo", scenes_dir + "demo.json"},
                                                                {"edges", edge_path},
                                                                {"car", scenes_dir + "car.json"},
                                                                {"glass", scenes_dir + "glass.json"},
                                                                {"room", scenes_dir + "room.json"}};
  const char* isa = isa_name(cpu_best_isa());
  const AdaptiveKernels* kernels = family_kernels(isa, &IsaKernels::adaptive);
  const int native = family_kernels(isa, &IsaKernels::render)->native_width;
  const VisibilityFillFn fill = kernels->visibility_fill[native == 1 ? 0 : native == 4 ? 1 : native == 8 ? 2 : 3];
  std::printf("visibility maps, %dx%d, one thread, %s W=%d, best of %d rounds (ms per frame)\n", width, height, isa,
              native, rounds);

  FILE* csv = coray_bench::open_csv(args.out_dir, "visibility.csv",
                                    "scene,S,triangles,drawn_triangles,bin_refs_per_triangle,samples,map_trace_ms,"
                                    "raster_setup_ms,raster_tiles_ms,map_raster_ms,map_speedup,frame_trace_ms,"
                                    "frame_raster_ms,frame_speedup,map_differ_share,map_differ_share_no_ties,"
                                    "frame_pixels_differ,auto_method");
  std::printf("%-6s %2s %9s %10s %10s %9s %7s %11s %11s %7s %9s %9s %7s %6s\n", "scene", "S", "triangles",
              "map trace", "map raster", "(setup)", "speedup", "frame trace", "frame rast", "speedup", "map diff",
              "(no ties)", "px diff", "auto");
  tbb::task_arena arena(1, 1);
  for (const auto& [name, path] : all) {
    if (("," + only + ",").find("," + name + ",") == std::string::npos) continue;
    Loaded l(path);
    Scene::Reader reader(static_cast<Scene&>(*handle_lookup(l.scene)));
    const RenderScene& rs = reader.render_scene();
    const CameraParams camera = static_cast<Camera&>(*handle_lookup(l.camera)).get();
    RenderParams params = render_params_from_settings(l.settings);
    params.width = width, params.height = height;
    const CameraFrame frame = make_camera_frame(camera, width, height);
    for (int S : {4, 6}) {
      Row row;
      row.scene = name, row.S = S;
      row.auto_raster = prefer_visibility_raster(*rs.accel, frame, S);
      params.aa_mode = S == 4 ? AaMode::kAdaptive : AaMode::kAdaptiveHigh;
      Framebuffer traced(width, height), drawn(width, height);
      for (int round = 0; round < rounds; ++round) {
        arena.execute([&] {
          const bool first = round == 0;
          uint64_t samples = 0;
          row.map_trace = std::min(row.map_trace, fill_all_tiles(*rs.accel, frame, nullptr, S, params.seed, fill,
                                                                 first ? &samples : nullptr, nullptr));
          const double t0 = thread_cpu_seconds();
          const VisibilityRaster raster = build_visibility_raster(*rs.accel, frame);
          const double setup = thread_cpu_seconds() - t0;
          Agreement agreement;
          const double tiles = fill_all_tiles(*rs.accel, frame, &raster, S, params.seed, fill, nullptr,
                                              first ? &agreement : nullptr);
          row.setup = std::min(row.setup, setup);
          row.tiles = std::min(row.tiles, tiles);
          row.map_raster = std::min(row.map_raster, setup + tiles);
          if (first) {
            row.map_differ = agreement.differ, row.map_ties = agreement.ties;
            row.samples = samples;
            row.triangles = raster.scene_triangles;
            row.drawn = raster.drawn_triangles;
            row.bin_refs = raster.bin_triangles.size();
          }
          RenderOptions options;
          options.kernels = isa_kernels_named(isa);
          options.visibility = VisibilityMethod::kTrace;
          row.frame_trace = std::min(row.frame_trace, coray_bench::cpu_seconds([&] {
                                       render_frame(rs, camera, params, traced, options);
                                     }));
          options.visibility = VisibilityMethod::kRaster;
          row.frame_raster = std::min(row.frame_raster, coray_bench::cpu_seconds([&] {
                                        render_frame(rs, camera, params, drawn, options);
                                      }));
        });
      }
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
          row.pixels_differ += std::memcmp(traced.pixel(x, y), drawn.pixel(x, y), 4 * sizeof(float)) != 0 ? 1 : 0;
      const double ms = 1000.0;
      const double share = double(row.map_differ) / double(std::max<uint64_t>(row.samples, 1));
      const double edge_share = double(row.map_differ - row.map_ties) / double(std::max<uint64_t>(row.samples, 1));
      const double refs = double(row.bin_refs) / double(std::max<uint64_t>(row.drawn, 1));
      const char* chosen = row.auto_raster ? "raster" : "trace";
      std::printf("%-6s %2d %9llu %10.1f %10.1f %9.1f %6.2fx %11.1f %11.1f %6.3fx %8.4f%% %8.4f%% %7llu %6s\n",
                  name.c_str(), S, (unsigned long long)row.triangles, ms * row.map_trace, ms * row.map_raster,
                  ms * row.setup, row.map_trace / row.map_raster, ms * row.frame_trace, ms * row.frame_raster,
                  row.frame_trace / row.frame_raster, 100.0 * share, 100.0 * edge_share,
                  (unsigned long long)row.pixels_differ, chosen);
      std::fprintf(csv, "%s,%d,%llu,%llu,%.3f,%llu,%.3f,%.3f,%.3f,%.3f,%.4f,%.3f,%.3f,%.4f,%.3g,%.3g,%llu,%s\n",
                   name.c_str(), S, (unsigned long long)row.triangles, (unsigned long long)row.drawn, refs,
                   (unsigned long long)row.samples, ms * row.map_trace, ms * row.setup, ms * row.tiles,
                   ms * row.map_raster, row.map_trace / row.map_raster, ms * row.frame_trace, ms * row.frame_raster,
                   row.frame_trace / row.frame_raster, share, edge_share, (unsigned long long)row.pixels_differ,
                   chosen);
      std::fflush(stdout);
    }
  }
  std::fclose(csv);
  std::printf("wrote %s/visibility.csv\n", args.out_dir.c_str());
  return 0;
}
