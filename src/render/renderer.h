// The renderer: one frame of a RenderScene through a camera into a Framebuffer.
//
// Work: the framebuffer's 64x64 tiles are spread over the calling thread's oneTBB
// arena (parallel_for, one task per tile); a tile is traced in packets of the chosen
// ISA's width (a packet covers a small block of pixels: 2x2 for 4 lanes, 4x2 for 8,
// 4x4 for 16). Each pixel's samples are stratified jitter seeded by (seed, pixel,
// sample), so the image is the same for a seed whatever the thread count or tile
// order. Whitted integrator: see integrator_impl.h.
#pragma once
#include <cstdint>
#include <functional>
#include <stdexcept>

#include "image/tonemap.h"
#include "texture/framebuffer.h"
#include "render/render_params.h"
#include "render/render_scene.h"

namespace coray {

struct IsaKernels;  // render/isa_kernels.h

struct RenderStats {
  double seconds = 0.0;
  uint64_t primary_rays = 0;
  uint64_t shadow_rays = 0;
  uint64_t secondary_rays = 0;
  // Adaptive anti-aliasing only (0 otherwise): samples of the visibility maps (the
  // id-only rays when traced; as many rasterized otherwise), and the pixels that
  // needed more than their corners. primary_rays counts shaded camera rays in every
  // mode, so primary_rays / pixels is the rays per pixel.
  uint64_t visibility_rays = 0;
  uint64_t refined_pixels = 0;
  bool visibility_rasterized = false;  // the maps were rasterized (RenderOptions::visibility)
};

// Called from the rendering thread with the fraction of tiles done; returns false to
// cancel the render.
using RenderProgress = std::function<bool(float fraction)>;

class RenderCancelled : public std::runtime_error {
 public:
  RenderCancelled() : std::runtime_error("the progress callback cancelled the render") {}
};

// How adaptive AA fills its visibility maps (visibility_map_impl.h): id-only ray
// packets, or the frame's triangles rasterized at the same samples
// (visibility_raster.h). Both give the same map up to samples within float rounding
// of an edge (and coplanar overlaps, which rounding decides either way). kAuto
// rasterizes when the maps have enough samples per triangle in view to pay for the
// projection (prefer_visibility_raster(): at least 2), and traces otherwise.
enum class VisibilityMethod : uint32_t { kAuto = 0, kTrace = 1, kRaster = 2 };

struct RenderOptions {
  // The kernel table of the device's ISA (isa_kernels.h); required.
  const IsaKernels* kernels = nullptr;
  int packet_width = 0;       // lanes per primary packet: 1, 4, 8, 16; 0: the ISA's native width
  // Shading kernel: at the native width a scene runs the specialised kernel its
  // features fit (render_kernels.h) unless this asks for the general one (benches and
  // tests compare the two); other widths always run the general one.
  bool general_kernel = false;
  // Adaptive AA only: how the visibility maps are made.
  VisibilityMethod visibility = VisibilityMethod::kAuto;
  // When set: tone mapping's reduced luminance copy of the frame (image/tonemap.h),
  // reset to the framebuffer's size and filled tile by tile as each tile's pixels are
  // final, while they are still in cache, so that tone mapping the frame reads it once.
  // Complete only when render_frame returns normally.
  LuminanceBlocks* luminance_blocks = nullptr;
};

// Renders every pixel of `framebuffer` (RGBA and its AOV planes): the whole image, or
// with params.image_width/height set the window of that image from (params.window_x,
// params.window_y) on, each pixel bit-identical to the same pixel of the whole image
// (the tiles are always those of the whole image's 64x64 grid; a tile that a window
// off the grid cuts is rendered whole into a scratch framebuffer). Throws
// std::invalid_argument for bad parameters (check_camera / check_render_params
// messages, or an ISA the CPU lacks), RenderCancelled when `progress` says stop (the
// tiles not finished are cleared).
RenderStats render_frame(const RenderScene& scene, const CameraParams& camera, const RenderParams& params,
                         Framebuffer& framebuffer, const RenderOptions& options = {},
                         const RenderProgress& progress = {});

// Illuminance in lux at `count` sensor points (points, normals: 3 floats each; a
// normal need not be unit length but must be non-zero and finite, as every point
// coordinate must be finite: std::invalid_argument naming the first bad entry),
// with the lights, area sampling, shadows and transparency of a render. Runs in
// chunks over the calling thread's oneTBB arena; the result does not depend on the
// thread count (sensor i's samples are seeded by (seed, first_index + i), so a chunk
// of a larger set, given its first sensor's index, gives the lux of the whole set's
// call). Returns the number of shadow rays traced.
uint64_t illuminance_at(const RenderScene& scene, const float* points, const float* normals, std::size_t count,
                        uint32_t seed, float* out_lux, const RenderOptions& options = {}, uint64_t first_index = 0);

}  // namespace coray
