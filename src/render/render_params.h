// Camera and render settings: plain parameters shared by the C API (CorayCameraDesc,
// CorayRenderSettings mirror them), the scene loaders and the renderer.
#pragma once
#include <cstdint>
#include <string>


namespace coray {

enum class CameraType : uint32_t { kPinhole = 0, kThinLens = 1 };

// A camera looking from `position` towards `look_at`, `up` giving the roll. The image
// plane spans vertical_fov_degrees vertically; the horizontal extent follows from the
// framebuffer's aspect ratio (square pixels). kThinLens samples a disk of radius
// aperture_radius (world units) on the lens and focuses at focus_distance along the
// view axis (<= 0: the distance to look_at).
struct CameraParams {
  CameraType type = CameraType::kPinhole;
  float position[3] = {0.0f, 0.0f, 5.0f};
  float look_at[3] = {0.0f, 0.0f, 0.0f};
  float up[3] = {0.0f, 1.0f, 0.0f};
  float vertical_fov_degrees = 45.0f;  // (0, 180)
  float aperture_radius = 0.0f;        // >= 0
  float focus_distance = 0.0f;
};

// "" when valid, else a message naming the first bad field and its value.
std::string check_camera(const CameraParams& camera);

// Anti-aliasing: how the samples of a pixel are chosen (fixed values: the C API's
// CorayAaMode mirrors them).
//   kUniform       samples_per_pixel samples of a correlated multi-jittered pattern
//                  (stratified: N x N for spp = N^2; 1: the pixel centre); the default
//   kOff           one sample at the pixel centre, whatever samples_per_pixel says
//   kAdaptive      adaptive refinement (adaptive_aa.h) with a 4x visibility map
//   kAdaptiveHigh  the same with a 6x visibility map
enum class AaMode : uint32_t { kUniform = 0, kOff = 1, kAdaptive = 2, kAdaptiveHigh = 3 };

// How to render one image.
struct RenderParams {
  int width = 640, height = 480;     // framebuffer size when a loader creates one
  int samples_per_pixel = 1;         // >= 1, stratified jittered (1: pixel centre)
  int max_depth = 5;                 // reflection/refraction bounces, >= 0
  uint32_t seed = 0;                 // the same seed gives the same image at any thread count
  float background[3] = {0.0f, 0.0f, 0.0f};  // radiance of rays that miss, cd/m^2
  float ambient[3] = {0.0f, 0.0f, 0.0f};     // constant term: adds ambient * diffuse reflectance, cd/m^2
  AaMode aa_mode = AaMode::kUniform;
  // A window of a larger image (a tile of a frame rendered in pieces, e.g. on several
  // machines). image_width x image_height is the whole image the camera spans; 0 x 0:
  // the framebuffer is the whole image. Otherwise the framebuffer holds the pixels from
  // (window_x, window_y) on, each bit-identical to the same pixel of a render of the
  // whole image (renderer.h, render_frame).
  int image_width = 0, image_height = 0;
  int window_x = 0, window_y = 0;
  // Environment light on glossy Phong and tabulated surfaces: true, multiple
  // importance sampling of the environment and the BRDF (docs/rendering.md); false,
  // environment importance sampling alone. Not in the C API (always true there): the
  // tests and benches compare the two estimators with it.
  bool environment_mis = true;
  // Every sampled light (area lights, the sun's disk) and the environment take this many
  // times their own `samples` at each shading point, stratified together. Not in the C
  // API (1 there): the adaptive anti-aliasing re-shades the corner samples of noisy
  // pixels with more light samples instead of tracing more pixel samples.
  int light_sample_scale = 1;
};

// "uniform", "off", "adaptive", "adaptive_high"; null for a value outside the enum.
const char* aa_mode_name(AaMode mode);
// The mode of a name above; false (mode untouched) for any other string.
bool aa_mode_from_name(const char* name, AaMode& mode);

// "" when valid, else a message naming the first bad field and its value.
std::string check_render_params(const RenderParams& params);

// "" when the window of params fits around a framebuffer of fb_width x fb_height
// (no window: always), else a message naming the fields and values.
std::string check_render_window(const RenderParams& params, int fb_width, int fb_height);

}  // namespace coray
