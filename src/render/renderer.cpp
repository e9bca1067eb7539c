#include "render/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <memory>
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

// One tile of a render: a tile of the whole image's 64x64 grid, and the part of it
// inside the framebuffer's window (both in image pixels). They are the same but for
// the tiles that a window off the grid cuts.
struct WindowTile {
  TileRect image;
  TileRect inside;
  bool whole() const {
    return image.x0 == inside.x0 && image.y0 == inside.y0 && image.x1 == inside.x1 && image.y1 == inside.y1;
  }
};

// The image tiles that meet the window [x0, x0 + width) x [y0, y0 + height) of an
// image of image_width x image_height, row-major.
std::vector<WindowTile> window_tiles(int image_width, int image_height, int x0, int y0, int width, int height) {
  const int n = Framebuffer::kTileSize;
  std::vector<WindowTile> tiles;
  for (int ty = y0 / n; ty * n < y0 + height; ++ty)
    for (int tx = x0 / n; tx * n < x0 + width; ++tx) {
      WindowTile t;
      t.image = TileRect{tx * n, ty * n, std::min((tx + 1) * n, image_width), std::min((ty + 1) * n, image_height)};
      t.inside = TileRect{std::max(t.image.x0, x0), std::max(t.image.y0, y0), std::min(t.image.x1, x0 + width),
                          std::min(t.image.y1, y0 + height)};
      tiles.push_back(t);
    }
  return tiles;
}

// Copies rect (image pixels) of every plane from `from` (whose pixel (0, 0) is image
// pixel (from_x0, from_y0)) into `to` (likewise at (to_x0, to_y0)); same planes.
void copy_pixels(const Framebuffer& from, int from_x0, int from_y0, Framebuffer& to, int to_x0, int to_y0,
                 const TileRect& rect) {
  for (int y = rect.y0; y < rect.y1; ++y) {
    const std::size_t fy = std::size_t(y - from_y0), ty = std::size_t(y - to_y0);
    const std::size_t fx = std::size_t(rect.x0 - from_x0), tx = std::size_t(rect.x0 - to_x0);
    const std::size_t w = std::size_t(rect.width());
    std::copy_n(from.rgba() + fy * from.rgba_stride() + 4 * fx, 4 * w, to.rgba() + ty * to.rgba_stride() + 4 * tx);
    if (to.depth())
      std::copy_n(from.depth() + fy * from.depth_stride() + fx, w, to.depth() + ty * to.depth_stride() + tx);
    if (to.normal())
      std::copy_n(from.normal() + fy * from.normal_stride() + 3 * fx, 3 * w,
                  to.normal() + ty * to.normal_stride() + 3 * tx);
    if (to.albedo())
      std::copy_n(from.albedo() + fy * from.albedo_stride() + 3 * fx, 3 * w,
                  to.albedo() + ty * to.albedo_stride() + 3 * tx);
    if (to.primitive_id())
      std::copy_n(from.primitive_id() + fy * from.primitive_id_stride() + fx, w,
                  to.primitive_id() + ty * to.primitive_id_stride() + tx);
  }
}

TileRect shifted(const TileRect& r, int dx, int dy) { return TileRect{r.x0 - dx, r.y0 - dy, r.x1 - dx, r.y1 - dy}; }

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
  // The whole image, and where the framebuffer lies in it (a window, or all of it).
  const std::string window_problem = check_render_window(params, framebuffer.width(), framebuffer.height());
  if (!window_problem.empty()) throw std::invalid_argument("render settings: " + window_problem);
  const bool windowed = params.image_width > 0;
  const int image_width = windowed ? params.image_width : framebuffer.width();
  const int image_height = windowed ? params.image_height : framebuffer.height();
  const int window_x = windowed ? params.window_x : 0, window_y = windowed ? params.window_y : 0;
  const CameraFrame frame = make_camera_frame(camera, image_width, image_height);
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

  // Every tile is one of the whole image's 64x64 grid, rendered whole, so that a pixel
  // comes out the same in a window as in the whole image: adaptive AA's tiles look at
  // their own pixels only (a pixel's refinement depends on its tile's neighbours), and
  // the packets of a tile cover the same pixels. A tile that a window off the grid cuts
  // is rendered into a scratch framebuffer of its own, and its pixels inside copied.
  const std::vector<WindowTile> grid =
      window_tiles(image_width, image_height, window_x, window_y, framebuffer.width(), framebuffer.height());
  const int tiles = int(grid.size());
  std::vector<AdaptiveTileCounters> counters(static_cast<std::size_t>(tiles));
  std::vector<uint8_t> done(static_cast<std::size_t>(tiles), 0);
  std::atomic<int> finished{0};
  std::atomic<bool> cancel{false};
  // Tone mapping's reduction follows the tiles when they are the framebuffer's own
  // (a window on the grid); otherwise it runs over the framebuffer's tiles at the end.
  const bool reduce_per_tile = window_x % Framebuffer::kTileSize == 0 && window_y % Framebuffer::kTileSize == 0;

  // Tiles run as tasks of the calling thread's arena, the calling thread among the
  // workers. Only the calling thread calls `progress` (after each tile it finishes),
  // so the callback is never concurrent and needs no locking; cancellation takes
  // effect within one tile of the caller's time.
  const std::thread::id caller = std::this_thread::get_id();
  tbb::parallel_for(tbb::blocked_range<int>(0, tiles, 1), [&](const tbb::blocked_range<int>& range) {
    for (int t = range.begin(); t != range.end(); ++t) {
      if (cancel.load(std::memory_order_relaxed)) return;
      const WindowTile& tile = grid[std::size_t(t)];
      std::unique_ptr<Framebuffer> scratch;
      if (!tile.whole()) scratch = std::make_unique<Framebuffer>(tile.image.width(), tile.image.height(), framebuffer.aovs());
      TileJob job{&scene, &frame, &tile_params, scratch ? scratch.get() : &framebuffer, tile.image,
                  rasterize ? &raster : nullptr};
      job.framebuffer_x0 = scratch ? tile.image.x0 : window_x;
      job.framebuffer_y0 = scratch ? tile.image.y0 : window_y;
      if (adaptive_fn)
        adaptive_fn(job, counters[std::size_t(t)]);
      else
        tile_fn(job, counters[std::size_t(t)].shading);
      if (scratch) copy_pixels(*scratch, tile.image.x0, tile.image.y0, framebuffer, window_x, window_y, tile.inside);
      if (options.luminance_blocks && reduce_per_tile) {
        const TileRect r = shifted(tile.inside, window_x, window_y);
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
      if (!done[std::size_t(t)]) clear_tile(framebuffer, shifted(grid[std::size_t(t)].inside, window_x, window_y));
    throw RenderCancelled();
  }
  if (options.luminance_blocks && !reduce_per_tile) {
    tbb::parallel_for(0, framebuffer.tile_count(), [&](int t) {
      const TileRect r = framebuffer.tile(t);
      reduce_luminance_blocks(rgba_view, r.x0, r.y0, r.x1, r.y1, *options.luminance_blocks);
    });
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
