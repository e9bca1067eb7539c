#include "render/renderer.h"

#include <atomic>
#include <chrono>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "render/adaptive_aa.h"
#include "render/adaptive_kernels.h"
#include "render/camera_frame.h"
#include "render/render_kernels.h"
#include "render/visibility_raster.h"
#include "render/isa_kernels.h"

namespace coray {

namespace {

// The device's table (RenderOptions::kernels); std::invalid_argument without one.
const IsaKernels& kernel_table(const RenderOptions& options) {
  if (!options.kernels) throw std::invalid_argument("render: no kernel table (RenderOptions::kernels is null)");
  return *options.kernels;
}

RenderTileFn pick_tile_kernel(const RenderOptions& options, uint32_t scene_features) {
  const RenderKernels* kernels = kernel_table(options).render;
  const int width = options.packet_width ? options.packet_width : kernels->native_width;
  int slot = -1;
  switch (width) {
    case 1: slot = 0; break;
    case 4: slot = 1; break;
    case 8: slot = 2; break;
    case 16: slot = 3; break;
    default: break;
  }
  if (slot < 0 || !kernels->tile[slot])
    throw std::invalid_argument("render: packet width " + std::to_string(width) + " is not available for isa " +
                                kernels->isa_name);
  const int specialised = specialised_kernel_for(scene_features);
  if (width == kernels->native_width && !options.general_kernel && specialised >= 0)
    return kernels->specialised[specialised];
  return kernels->tile[slot];
}

// The adaptive AA kernel of the same ISA and width as the tile kernel would use.
AdaptiveTileFn pick_adaptive_kernel(const RenderOptions& options) {
  const AdaptiveKernels* kernels = kernel_table(options).adaptive;
  const RenderKernels* shading = kernel_table(options).render;
  const int width = options.packet_width ? options.packet_width : shading->native_width;
  const int slot = width == 1 ? 0 : width == 4 ? 1 : width == 8 ? 2 : width == 16 ? 3 : -1;
  if (slot < 0 || !kernels->tile[slot])
    throw std::invalid_argument("render: packet width " + std::to_string(width) + " is not available for isa " +
                                kernels->isa_name);
  return kernels->tile[slot];
}

bool is_adaptive(AaMode mode) { return mode == AaMode::kAdaptive || mode == AaMode::kAdaptiveHigh; }

void clear_tile(Framebuffer& fb, const TileRect& r) {
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x) {
      float* p = fb.pixel(x, y);
      p[0] = p[1] = p[2] = p[3] = 0.0f;
    }
}

}  // namespace

RenderStats render_frame(const RenderScene& scene, const CameraParams& camera, const RenderParams& params,
                         Framebuffer& framebuffer, const RenderOptions& options, const RenderProgress& progress) {
  const auto start = std::chrono::steady_clock::now();
  const std::string problem = check_render_params(params);
  if (!problem.empty()) throw std::invalid_argument("render settings: " + problem);
  if (!scene.accel) throw std::invalid_argument("render: the scene has no committed state");
  const RenderTileFn tile_fn = pick_tile_kernel(options, scene.features);
  // Anti-aliasing: adaptive tiles go to the adaptive kernel; "off" is one centre sample.
  const AdaptiveTileFn adaptive_fn = is_adaptive(params.aa_mode) ? pick_adaptive_kernel(options) : nullptr;
  RenderParams tile_params = params;
  if (params.aa_mode == AaMode::kOff) tile_params.samples_per_pixel = 1;
  const CameraFrame frame = make_camera_frame(camera, framebuffer.width(), framebuffer.height());
  framebuffer.clear();
  if (options.luminance_blocks) reset_luminance_blocks(*options.luminance_blocks, framebuffer.width(), framebuffer.height(),
                           kernel_table(options).tonemap);
  const RgbaImageView rgba_view{framebuffer.rgba(), framebuffer.width(), framebuffer.height(), framebuffer.rgba_stride()};
  // A rasterized visibility map: the triangles projected once, read by every tile.
  VisibilityRaster raster;
  const int factor = params.aa_mode == AaMode::kAdaptiveHigh ? adaptive_aa::kVisibilityFactorHigh
                                                             : adaptive_aa::kVisibilityFactorNormal;
  const bool rasterize = adaptive_fn && (options.visibility == VisibilityMethod::kRaster ||
                                         (options.visibility == VisibilityMethod::kAuto &&
                                          prefer_visibility_raster(*scene.accel, frame, factor)));
  if (rasterize) raster = build_visibility_raster(*scene.accel, frame);

  const int tiles = framebuffer.tile_count();
  std::vector<AdaptiveTileCounters> counters(static_cast<std::size_t>(tiles));
  std::vector<uint8_t> done(static_cast<std::size_t>(tiles), 0);
  std::atomic<int> finished{0};
  std::atomic<bool> cancel{false};

  // Tiles run as tasks of the calling thread's arena, the calling thread among the
  // workers. Only the calling thread calls `progress` (after each tile it finishes),
  // so the callback is never concurrent and needs no locking; cancellation takes
  // effect within one tile of the caller's time.
  const std::thread::id caller = std::this_thread::get_id();
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& range) {
    for (int t = range.begin(); t != range.end(); ++t) {
      if (cancel.load(std::memory_order_relaxed)) return;
      const TileJob job{&scene, &frame, &tile_params, &framebuffer, framebuffer.tile(t), rasterize ? &raster : nullptr};
      if (adaptive_fn)
        adaptive_fn(job, counters[std::size_t(t)]);
      else
        tile_fn(job, counters[std::size_t(t)].shading);
      if (options.luminance_blocks) {
        const TileRect r = framebuffer.tile(t);
        reduce_luminance_blocks(rgba_view, r.x0, r.y0, r.x1, r.y1, *options.luminance_blocks);
      }
      done[std::size_t(t)] = 1;
      const int n = finished.fetch_add(1, std::memory_order_acq_rel) + 1;
      if (progress && std::this_thread::get_id() == caller && n < tiles) {
        if (!progress(float(n) / float(tiles))) cancel.store(true);
      }
    }
  });
  if (cancel.load()) {
    for (int t = 0; t < tiles; ++t)
      if (!done[std::size_t(t)]) clear_tile(framebuffer, framebuffer.tile(t));
    throw RenderCancelled();
  }
  if (progress) progress(1.0f);  // the image is complete: a "stop" now changes nothing

  RenderStats stats;
  stats.visibility_rasterized = rasterize;
  for (const AdaptiveTileCounters& c : counters) {
    stats.primary_rays += c.shading.primary_rays;
    stats.shadow_rays += c.shading.shadow_rays;
    stats.secondary_rays += c.shading.secondary_rays;
    stats.visibility_rays += c.visibility_rays;
    stats.refined_pixels += c.refined_pixels;
  }
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

}  // namespace coray
