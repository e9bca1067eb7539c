// The table of tile-rendering kernels of one ISA (render_kernels_isa.cpp, only
// instantiations of render_kernels_impl.h).
#pragma once
#include <cstddef>
#include <cstdint>

#include "render/camera_frame.h"
#include "texture/framebuffer.h"
#include "render/render_params.h"
#include "render/render_scene.h"

namespace coray {

struct VisibilityRaster;

struct TileJob {
  const RenderScene* scene;
  const CameraFrame* camera;
  const RenderParams* params;
  Framebuffer* framebuffer;
  TileRect rect;  // in image pixels (the camera frame's), which the seeds and rays follow
  // Adaptive AA: the frame's projected triangles when the visibility map is
  // rasterized (visibility_raster.h); null: the map is traced.
  const VisibilityRaster* visibility_raster = nullptr;
  // The image pixel that is the framebuffer's pixel (0, 0): image pixel (x, y) is
  // written at framebuffer pixel (x - framebuffer_x0, y - framebuffer_y0). Non-zero
  // for a window of a larger image, or a scratch framebuffer of one tile.
  int framebuffer_x0 = 0, framebuffer_y0 = 0;
};

struct TileCounters {
  uint64_t primary_rays = 0;
  uint64_t shadow_rays = 0;
  uint64_t secondary_rays = 0;
};

using RenderTileFn = void (*)(const TileJob& job, TileCounters& counters);
// Illuminance (lux) at count sensor points with normals (3 floats each), see
// illuminance_impl.h.
// first_index numbers the first sensor (its samples are seeded by (seed, index)).
using IlluminanceFn = void (*)(const RenderScene& scene, const float* points, const float* normals, std::size_t count,
                               std::size_t first_index, uint32_t seed, float* out_lux, uint64_t& shadow_rays);

// The specialised shading kernels (DESIGN.md "Skip what the scene does not need"):
// each is the integrator compiled for a feature mask, so that code for features
// outside it is not in the kernel at all. A scene whose features fit in one runs the
// first that fits (at the ISA's native width); any other scene runs the general kernel
// (tile[]), which tests every feature at run time.
inline constexpr uint32_t kPointLightFeatures =
    kFeatureOmni | kFeatureSpot | kFeatureParallel | kFeatureDirected | kFeatureGoniometric;
// Sampled lights (light_is_sampled): the area lights and parallel lights with a disk.
inline constexpr uint32_t kAreaLightFeatures = kFeatureLinear | kFeatureDisk | kFeatureRectangle | kFeatureSunDisk;
inline constexpr int kSpecialisedKernelCount = 3;
struct SpecialisedKernelInfo {
  const char* name;
  uint32_t features;
};
inline constexpr SpecialisedKernelInfo kSpecialisedKernels[kSpecialisedKernelCount] = {
    // Phong (and emitters) under point lights: no textures, no secondary rays.
    {"direct", kPointLightFeatures | kFeatureSpecular | kFeatureEmission},
    // Whitted scenes: + textures, mirrors, glass and transparency, point lights only.
    {"whitted", kPointLightFeatures | kFeatureSpecular | kFeatureEmission | kFeatureTextures | kFeatureMirror |
                    kFeatureRefraction | kFeatureTransparency},
    // Lighting studies: + area lights, the environment and tabulated BRDFs, no
    // secondary rays.
    {"lighting", kPointLightFeatures | kAreaLightFeatures | kFeatureEnvironment | kFeatureSpecular |
                     kFeatureEmission | kFeatureTextures | kFeatureTabulated | kFeatureAnisotropic},
};

// The index of the first specialised kernel whose mask holds every feature of a
// scene, or -1 (the general kernel).
inline int specialised_kernel_for(uint32_t scene_features) {
  for (int k = 0; k < kSpecialisedKernelCount; ++k)
    if ((scene_features & ~kSpecialisedKernels[k].features) == 0) return k;
  return -1;
}

struct RenderKernels {
  const char* isa_name;  // "scalar", "sse4", "avx2", "avx512"
  int native_width;      // 1, 4, 8, 16
  // tile[k] traces primary packets of 1, 4, 8, 16 lanes (k = 0..3) with the general
  // kernel; null where this ISA has no kernel of that width (scalar: only 1).
  RenderTileFn tile[4];
  // specialised[k]: kSpecialisedKernels[k] at the native width.
  RenderTileFn specialised[kSpecialisedKernelCount];
  IlluminanceFn illuminance;  // at the native width
};

const RenderKernels* render_kernels_scalar();
const RenderKernels* render_kernels_sse4();
const RenderKernels* render_kernels_avx2();
const RenderKernels* render_kernels_avx512();

// The table for an ISA the CPU runs, else null.
}  // namespace coray
