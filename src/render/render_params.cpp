#include "render/render_params.h"
#include "math/number_text.h"

#include <charconv>
#include <cmath>
#include <string_view>

namespace coray {
namespace {

// Shortest decimal that reads back as the same float ("1.5", "nan", "inf").
std::string check_camera_vector(const char* field, const float v[3]) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i]))
      return std::string(field) + "[" + std::to_string(i) + "] = " + number_text(v[i]) + " is not finite";
  return "";
}

std::string check_render_colour(const char* field, const float v[3]) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i]) || v[i] < 0.0f)
      return std::string(field) + "[" + std::to_string(i) + "] = " + number_text(v[i]) + " must be finite and >= 0";
  return "";
}

std::string check_render_int(const char* field, int v, int lo, int hi) {
  if (v >= lo && v <= hi) return "";
  return std::string(field) + " = " + std::to_string(v) + " is outside [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]";
}

}  // namespace

std::string check_camera(const CameraParams& camera) {
  if (camera.type != CameraType::kPinhole && camera.type != CameraType::kThinLens)
    return "type = " + std::to_string(uint32_t(camera.type)) + " is not a camera type (0 pinhole, 1 thin lens)";
  std::string problem;
  if (!(problem = check_camera_vector("position", camera.position)).empty()) return problem;
  if (!(problem = check_camera_vector("look_at", camera.look_at)).empty()) return problem;
  if (!(problem = check_camera_vector("up", camera.up)).empty()) return problem;
  // In double: the difference of two finite floats can overflow float.
  double view[3], up[3];
  for (int i = 0; i < 3; ++i) {
    view[i] = double(camera.look_at[i]) - double(camera.position[i]);
    up[i] = camera.up[i];
  }
  const double view_length = std::sqrt(view[0] * view[0] + view[1] * view[1] + view[2] * view[2]);
  if (!(view_length > 0.0))
    return "look_at = " + vector_text(camera.look_at) + " equals position: the view direction is undefined";
  const double up_length = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
  if (!(up_length > 0.0)) return "up = " + vector_text(camera.up) + " must be non-zero";
  const double cross[3] = {view[1] * up[2] - view[2] * up[1], view[2] * up[0] - view[0] * up[2],
                           view[0] * up[1] - view[1] * up[0]};
  const double sine = std::sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]) /
                      (view_length * up_length);
  if (!(sine > 1.0e-6))
    return "up = " + vector_text(camera.up) + " is parallel to the view direction: the roll is undefined";
  if (!(camera.vertical_fov_degrees > 0.0f && camera.vertical_fov_degrees < 180.0f))
    return "vertical_fov_degrees = " + number_text(camera.vertical_fov_degrees) + " is outside (0, 180)";
  if (!(std::isfinite(camera.aperture_radius) && camera.aperture_radius >= 0.0f))
    return "aperture_radius = " + number_text(camera.aperture_radius) + " must be finite and >= 0";
  if (!std::isfinite(camera.focus_distance))
    return "focus_distance = " + number_text(camera.focus_distance) + " is not finite";
  return "";
}

const char* aa_mode_name(AaMode mode) {
  switch (mode) {
    case AaMode::kUniform: return "uniform";
    case AaMode::kOff: return "off";
    case AaMode::kAdaptive: return "adaptive";
    case AaMode::kAdaptiveHigh: return "adaptive_high";
  }
  return nullptr;
}

bool aa_mode_from_name(const char* name, AaMode& mode) {
  for (AaMode m : {AaMode::kUniform, AaMode::kOff, AaMode::kAdaptive, AaMode::kAdaptiveHigh})
    if (std::string_view(name) == aa_mode_name(m)) {
      mode = m;
      return true;
    }
  return false;
}

std::string check_render_params(const RenderParams& params) {
  std::string problem;
  if (!aa_mode_name(params.aa_mode))
    return "aa_mode = " + std::to_string(uint32_t(params.aa_mode)) +
           " is not an anti-aliasing mode (0 uniform, 1 off, 2 adaptive, 3 adaptive high)";
  if (!(problem = check_render_int("width", params.width, 1, 65536)).empty()) return problem;
  if (!(problem = check_render_int("height", params.height, 1, 65536)).empty()) return problem;
  if (!(problem = check_render_int("samples_per_pixel", params.samples_per_pixel, 1, 65536)).empty()) return problem;
  if (!(problem = check_render_int("light_sample_scale", params.light_sample_scale, 1, 65536)).empty()) return problem;
  if (!(problem = check_render_int("max_depth", params.max_depth, 0, 64)).empty()) return problem;
  if (!(problem = check_render_colour("background", params.background)).empty()) return problem;
  if (!(problem = check_render_colour("ambient", params.ambient)).empty()) return problem;
  if (params.image_width == 0 && params.image_height == 0) {
    if (params.window_x != 0 || params.window_y != 0)
      return "window_x, window_y = " + std::to_string(params.window_x) + ", " + std::to_string(params.window_y) +
             " need an image size (image_width, image_height are 0: the framebuffer is the whole image)";
    return "";
  }
  if (!(problem = check_render_int("image_width", params.image_width, 1, 65536)).empty()) return problem;
  if (!(problem = check_render_int("image_height", params.image_height, 1, 65536)).empty()) return problem;
  if (!(problem = check_render_int("window_x", params.window_x, 0, params.image_width - 1)).empty()) return problem;
  return check_render_int("window_y", params.window_y, 0, params.image_height - 1);
}

std::string check_render_window(const RenderParams& params, int fb_width, int fb_height) {
  if (params.image_width == 0 && params.image_height == 0) return "";
  if (int64_t(params.window_x) + fb_width > params.image_width)
    return "window_x + framebuffer width = " + std::to_string(params.window_x) + " + " + std::to_string(fb_width) +
           " > image_width = " + std::to_string(params.image_width);
  if (int64_t(params.window_y) + fb_height > params.image_height)
    return "window_y + framebuffer height = " + std::to_string(params.window_y) + " + " + std::to_string(fb_height) +
           " > image_height = " + std::to_string(params.image_height);
  return "";
}

}  // namespace coray
