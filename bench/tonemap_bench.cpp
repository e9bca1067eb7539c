// tonemap_bench: tone maps a 4K (3840x2160) float RGBA image (Reinhard + sRGB to
// rgba8, statistics pass included) with the scalar kernels and the widest SIMD ones,
// on one thread and on all threads, next to a plain memcpy of the same bytes (the
// 16-byte/pixel input) in the same run. Prints GB/s of input bytes and the ratio to
// memcpy; writes DIR/tonemap.csv. For the widest ISA it also times the two passes
// apart: the statistics pass alone (luminance_stats) and the map + encode pass alone
// (the same L_avg and L_white given, so no statistics are taken). One-thread lines also
// give the best CPU time of the calling thread ("cpu ms", and the ratio of the memcpy's
// CPU time to it): on a machine shared with other work, time spent waiting for a core
// does not count there, while the wall-clock figures include it.
// "after a render" is the Reinhard tone mapping of a frame whose reduced luminance copy
// the renderer made tile by tile (LuminanceBlocks, TonemapSettings::blocks): the
// statistics pass is gone and the image is read once. "traffic GB/s" counts the bytes
// each line moves to and from memory: memcpy 32 a pixel (16 read, 16 written), the
// full tone mapping 36 (16 read twice, 4 written), the statistics pass 16, the mapping
// pass and "after a render" 20: how close each runs to the copy's bandwidth.
//
//   tonemap_bench [--quick] [--out DIR] [--repeat N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>

#include "texture/framebuffer.h"
#include "isa_kernel_lookup.h"
#include "image/tonemap_kernels.h"
#include "image/tonemap.h"

using namespace coray;
using Clock = std::chrono::steady_clock;

static double thread_cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Timing {
  double wall = 1e30;  // best wall-clock seconds
  double cpu = 1e30;   // best CPU seconds of the calling thread (meaningful for one thread)
};

template <typename Fn>
static Timing best_seconds(int repeat, const Fn& fn) {
  fn();  // warm up (page faults, caches of the code)
  Timing best;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    fn();
    best.cpu = std::min(best.cpu, thread_cpu_seconds() - c0);
    best.wall = std::min(best.wall, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  return best;
}

int main(int argc, char** argv) {
  std::string out_dir = ".";
  int repeat = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") repeat = 3;
    else if (a == "--out" && i + 1 < argc) out_dir = argv[++i];
    else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: %s [--quick] [--out DIR] [--repeat N]\n", argv[0]);
      return 2;
    }
  }
  const int w = 3840, h = 2160;
  Framebuffer fb(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float* p = fb.pixel(x, y);
      const float l = 50.0f * std::exp2(6.0f * std::sin(0.003f * x) * std::cos(0.005f * y));
      p[0] = l * 0.9f, p[1] = l, p[2] = l * (0.6f + 0.4f * float((x ^ y) & 255) / 255.0f), p[3] = 1.0f;
    }
  const RgbaImageView view{fb.rgba(), w, h, fb.rgba_stride()};
  const double bytes = double(w) * h * 16.0;
  std::vector<uint8_t> out8(std::size_t(w) * h * 4);
  std::vector<float> copy_dst(fb.rgba_stride() * h);
  const int all_threads = tbb::info::default_concurrency();

  const TonemapKernels* const scalar = family_kernels("scalar", &IsaKernels::tonemap);
  const TonemapKernels* const best = best_isa_kernels().tonemap;
  std::vector<const TonemapKernels*> isas = {scalar};
  if (best != scalar) isas.push_back(best);

  const std::string csv_path = out_dir + "/tonemap.csv";
  FILE* csv = std::fopen(csv_path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "tonemap_bench: cannot write %s\n", csv_path.c_str());
    return 1;
  }
  std::fprintf(csv, "what,isa,width,threads,pixels,ms,gb_per_s,ratio_to_memcpy,traffic_gb_per_s,cpu_ms,cpu_ratio_to_memcpy\n");
  std::printf("tone map %dx%d, %.0f MB of float RGBA, best of %d; GB/s of input bytes\n", w, h, bytes / 1e6, repeat);
  std::printf("%-30s %7s %9s %8s %9s %9s %9s %9s\n", "what", "threads", "ms", "GB/s", "x memcpy", "traffic", "cpu ms",
              "x (cpu)");

  for (int threads : {1, all_threads}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const float* src = fb.rgba();
    float* dst = copy_dst.data();
    const std::size_t n = fb.rgba_stride() * h;
    const Timing copy = best_seconds(repeat, [&] {
      if (threads == 1) {
        std::memcpy(dst, src, n * sizeof(float));
      } else {
        tbb::parallel_for(0, h, [&](int y) {
          std::memcpy(dst + std::size_t(y) * fb.rgba_stride(), src + std::size_t(y) * fb.rgba_stride(),
                      fb.rgba_stride() * sizeof(float));
        });
      }
    });
    // One line of the table and of the CSV; CPU time only where one thread did the work.
    auto report = [&](const char* what, const char* csv_what, const char* isa, int width, double traffic_per_pixel,
                      const Timing& t) {
      const double gbps = bytes / t.wall / 1e9, ratio = copy.wall / t.wall;
      const double traffic = traffic_per_pixel * double(w) * h / t.wall / 1e9;
      std::fprintf(csv, "%s,%s,%d,%d,%d,%.3f,%.3f,%.3f,%.3f", csv_what, isa, width, threads, w * h, t.wall * 1e3, gbps,
                   ratio, traffic);
      if (threads == 1) {
        std::printf("%-30s %7d %9.2f %8.2f %9.2f %9.2f %9.2f %9.2f\n", what, threads, t.wall * 1e3, gbps, ratio, traffic,
                    t.cpu * 1e3, copy.cpu / t.cpu);
        std::fprintf(csv, ",%.3f,%.3f\n", t.cpu * 1e3, copy.cpu / t.cpu);
      } else {
        std::printf("%-30s %7d %9.2f %8.2f %9.2f %9.2f %9s %9s\n", what, threads, t.wall * 1e3, gbps, ratio, traffic, "-",
                    "-");
        std::fprintf(csv, ",,\n");
      }
    };
    report("memcpy", "memcpy", "none", 0, 32.0, copy);
    for (const TonemapKernels* isa : isas) {
      TonemapSettings s;
      s.kernels = isa;
      s.parallel = threads > 1;
      const Timing t = best_seconds(repeat, [&] { tonemap_to_rgba8(view, s, out8.data(), std::size_t(w) * 4); });
      const std::string what = std::string("reinhard_srgb8_") + isa->isa_name;
      const int width = isa->width;
      report(what.c_str(), "reinhard_srgb8", isa->isa_name, width, 36.0, t);
      // The two passes apart: statistics alone, then map + encode alone with the
      // parameters the full run derives (L_avg and the auto white point given).
      if (isa == best) {
        const Timing ts = best_seconds(repeat, [&] { luminance_stats(view, kDefaultDelta, isa, threads > 1); });
        report("  stats pass only", "stats_only", isa->isa_name, width, 16.0, ts);
        const LuminanceStats st = luminance_stats(view, kDefaultDelta, isa);
        TonemapSettings m = s;
        m.log_average = st.log_average;
        m.white = float(std::max(1.0, double(m.key) / double(st.log_average) * double(st.max_block)));
        const Timing tm = best_seconds(repeat, [&] { tonemap_to_rgba8(view, m, out8.data(), std::size_t(w) * 4); });
        report("  map+encode pass only", "map_encode_only", isa->isa_name, width, 20.0, tm);
        // After a render: the renderer's tile-by-tile reduced copy (made here the way
        // render_frame makes it), the full operator with the automatic white point.
        LuminanceBlocks blocks;
        reset_luminance_blocks(blocks, w, h, isa);
        for (int t = 0; t < fb.tile_count(); ++t) {
          const TileRect r = fb.tile(t);
          reduce_luminance_blocks(view, r.x0, r.y0, r.x1, r.y1, blocks);
        }
        TonemapSettings r = s;
        r.blocks = &blocks;
        const Timing tr = best_seconds(repeat, [&] { tonemap_to_rgba8(view, r, out8.data(), std::size_t(w) * 4); });
        report("reinhard_srgb8 after a render", "reinhard_srgb8_after_render", isa->isa_name, width, 20.0, tr);
      }
    }
  }
  std::fclose(csv);
  std::printf("wrote %s\n", csv_path.c_str());
  return 0;
}
