#include "render/camera_frame.h"
#include "math/constants.h"

#include <cmath>
#include <stdexcept>

namespace coray {
namespace {

void normalize(float v[3]) {
  const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  v[0] /= len, v[1] /= len, v[2] /= len;
}

void cross(const float a[3], const float b[3], float out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace

CameraFrame make_camera_frame(const CameraParams& camera, int width, int height) {
  const std::string problem = check_camera(camera);
  if (!problem.empty()) throw std::invalid_argument("camera: " + problem);
  if (width < 1 || height < 1) throw std::invalid_argument("camera frame: the image size must be at least 1x1");
  CameraFrame f;
  f.width = width;
  f.height = height;
  float view[3];
  for (int a = 0; a < 3; ++a) {
    f.origin[a] = camera.position[a];
    view[a] = camera.look_at[a] - camera.position[a];
  }
  const float look_distance = std::sqrt(view[0] * view[0] + view[1] * view[1] + view[2] * view[2]);
  for (int a = 0; a < 3; ++a) f.forward[a] = view[a] / look_distance;
  cross(f.forward, camera.up, f.right);
  normalize(f.right);
  cross(f.right, f.forward, f.up);
  normalize(f.up);
  const double half = 0.5 * double(camera.vertical_fov_degrees) * kPi / 180.0;
  f.tan_half_height = float(std::tan(half));
  f.tan_half_width = f.tan_half_height * float(width) / float(height);
  f.pixel_spread_angle = float(std::atan(2.0 * std::tan(half) / double(height)));
  f.thin_lens = camera.type == CameraType::kThinLens && camera.aperture_radius > 0.0f;
  f.aperture_radius = camera.aperture_radius;
  f.focus_distance = camera.focus_distance > 0.0f ? camera.focus_distance : look_distance;
  return f;
}

}  // namespace coray
