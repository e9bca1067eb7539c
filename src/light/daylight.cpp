#include "light/daylight.h"
#include "math/number_text.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace coray {
namespace {

std::array<double, 3> unit(const float v[3]) {
  const double len = std::sqrt(double(v[0]) * v[0] + double(v[1]) * v[1] + double(v[2]) * v[2]);
  return {v[0] / len, v[1] / len, v[2] / len};
}

}  // namespace

std::string check_daylight(const DaylightParams& p) {
  if (std::string problem = check_sun_position_input(p.when); !problem.empty()) return problem;
  if (!(p.turbidity >= 1.7 && p.turbidity <= 10.0))
    return "turbidity = " + std::to_string(p.turbidity) + " is outside [1.7, 10]";
  if (!(p.ground_albedo >= 0.0 && p.ground_albedo <= 1.0))
    return "ground_albedo = " + std::to_string(p.ground_albedo) + " is outside [0, 1]";
  for (const auto& [name, v] : {std::pair<const char*, const float*>{"up", p.up}, {"north", p.north}}) {
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
      return std::string(name) + " = " + vector_text(v) + " is not finite";
    if (v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f) return std::string(name) + " = " + vector_text(v) + " is zero";
  }
  const std::array<double, 3> u = unit(p.up), n = unit(p.north);
  if (std::fabs(u[0] * n[0] + u[1] * n[1] + u[2] * n[2]) > 1e-4)
    return "north = " + vector_text(p.north) + " is not perpendicular to up = " + vector_text(p.up);
  if (!(p.sky_width >= 8 && p.sky_width <= 8192 && p.sky_height >= 4 && p.sky_height <= 4096))
    return "sky size " + std::to_string(p.sky_width) + " x " + std::to_string(p.sky_height) +
           " is outside 8..8192 x 4..4096";
  if (!(p.sky_samples >= 1 && p.sky_samples <= 4096))
    return "sky_samples = " + std::to_string(p.sky_samples) + " is outside [1, 4096]";
  if (!(p.sun_angular_radius_degrees >= 0.0 && p.sun_angular_radius_degrees < 90.0))
    return "sun_angular_radius_degrees = " + number_text(p.sun_angular_radius_degrees) + " is outside [0, 90)";
  if (!(p.sun_limb_darkening >= 0.0 && p.sun_limb_darkening <= 1.0))
    return "sun_limb_darkening = " + number_text(p.sun_limb_darkening) + " is outside [0, 1]";
  return "";
}

Daylight make_daylight(const DaylightParams& p) {
  if (std::string problem = check_daylight(p); !problem.empty()) throw std::invalid_argument(problem);
  Daylight d;
  d.position = compute_sun_position(p.when);
  const std::array<double, 3> up = unit(p.up);
  std::array<double, 3> north = unit(p.north);
  // Exactly perpendicular (the check allows 1e-4 of rounding in the caller's vectors).
  const double un = up[0] * north[0] + up[1] * north[1] + up[2] * north[2];
  for (int a = 0; a < 3; ++a) north[a] -= un * up[a];
  const double nl = std::sqrt(north[0] * north[0] + north[1] * north[1] + north[2] * north[2]);
  for (double& c : north) c /= nl;
  d.to_sun = sun_frame_to_scene(d.position.direction, up, north);
  SunIlluminanceParams sun_params;
  sun_params.pressure_mbar = p.when.pressure_mbar > 0.0 ? std::min(p.when.pressure_mbar, 1200.0) : 1013.25;
  sun_params.earth_sun_distance_au = d.position.earth_sun_distance_au;
  d.sun_normal_lux = sun_normal_illuminance_lux(d.position.elevation, sun_params);
  d.sun = sun_parallel_light(d.to_sun, d.sun_normal_lux);
  // Below pi/2 in float too (check_light's bound) for radii within rounding of 90 deg.
  d.sun.angular_radius = std::min(float(p.sun_angular_radius_degrees * (3.14159265358979323846 / 180.0)),
                                  std::nextafter(float(3.14159265358979323846 / 2), 0.0f));
  d.sun.limb_darkening = float(p.sun_limb_darkening);
  if (d.position.elevation < 0.0) return d;  // night: no sky

  SkyParams sky;
  sky.sun_direction = d.position.direction;
  sky.turbidity = p.turbidity;
  sky.ground_albedo = p.ground_albedo;
  sky.sun_illuminance_lux = d.sun_normal_lux;
  const PreethamSky model(sky);
  const ImageRGBA image = bake_sky_equirect(model, p.sky_width, p.sky_height);
  // Columns east, up, south: the panorama frame of environment.h in the sun frame
  // (its direction (sin t sin f, cos t, -sin t cos f) is bake_sky_equirect's
  // (sin t sin f, sin t cos f, cos t) read as east, up and minus north).
  const std::array<double, 3> east = {north[1] * up[2] - north[2] * up[1], north[2] * up[0] - north[0] * up[2],
                                      north[0] * up[1] - north[1] * up[0]};
  EnvironmentParams env;
  env.samples = p.sky_samples;
  for (int r = 0; r < 3; ++r) {
    env.world_from_env[3 * r + 0] = float(east[r]);
    env.world_from_env[3 * r + 1] = float(up[r]);
    env.world_from_env[3 * r + 2] = float(-north[r]);
  }
  d.sky = std::make_shared<const EnvironmentLight>(image.width, image.height, image.rgba.data(), env);
  // Horizontal illuminance of the sky: sum of L cos(theta) d(omega) over the upper
  // rows (row j spans theta in [pi j / H, pi (j + 1) / H) from the zenith).
  const double pi = 3.14159265358979323846;
  double e = 0.0;
  for (int j = 0; j < image.height / 2; ++j) {
    const double t0 = pi * j / image.height, t1 = pi * (j + 1) / image.height;
    // integral over the row of cos(theta) sin(theta) dtheta, times dphi per texel
    const double w = 0.5 * (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0)) * (2.0 * pi / image.width);
    for (int i = 0; i < image.width; ++i) {
      const float* t = image.rgba.data() + 4 * (std::size_t(j) * image.width + i);
      e += w * (0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2]);
    }
  }
  d.sky_horizontal_lux = e;
  return d;
}

}  // namespace coray
