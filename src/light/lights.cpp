#include "light/lights.h"
#include "math/number_text.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace coray {
namespace {

// Shortest decimal that reads back as the same float ("1.5", "nan", "inf").
// Angles are radians in LightParams but usually written in degrees (scene files,
// the C API's users): the message gives both.
std::string light_angle_text(float radians) {
  return number_text(radians) + " rad (" + number_text(float(double(radians) * 180.0 / std::numbers::pi)) + " deg)";
}

bool light_vector_finite(const float v[3]) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

const char* light_type_name(LightType type) {
  static const char* const names[kLightTypeCount] = {"omni", "spot",     "parallel", "directed",
                                                     "linear", "disk", "rectangle", "goniometric"};
  return uint32_t(type) < kLightTypeCount ? names[uint32_t(type)] : "unknown";
}

LightParams default_light(LightType type) {
  LightParams light;
  light.type = type;
  if (type == LightType::kGoniometric) {
    light.direction[0] = 0.0f, light.direction[1] = -1.0f, light.direction[2] = 0.0f;
    light.intensity = 1.0f;
  }
  return light;
}

std::string check_light(const LightParams& light) {
  const bool known = uint32_t(light.type) < kLightTypeCount;
  if (!known)
    return "type = " + std::to_string(uint32_t(light.type)) +
           " is not a light type (0 omni, 1 spot, 2 parallel, 3 directed, 4 linear, 5 disk, 6 rectangle, "
           "7 goniometric)";
  if (!std::isfinite(light.intensity) || light.intensity < 0.0f)
    return "intensity = " + number_text(light.intensity) + " must be finite and >= 0";
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(light.color[i]) || light.color[i] < 0.0f)
      return "color[" + std::to_string(i) + "] = " + number_text(light.color[i]) + " must be finite and >= 0";
  // The colour is normalized to luminance 1, which needs a positive luminance.
  if (!(rec709_luminance(light.color) > 0.0f))
    return "color = " + vector_text(light.color) + " has luminance 0 and cannot be normalized";
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(light.position[i]))
      return "position[" + std::to_string(i) + "] = " + number_text(light.position[i]) + " is not finite";
  if (light.type != LightType::kOmni && light.type != LightType::kLinear && light.type != LightType::kRectangle) {
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(light.direction[i]))
        return "direction[" + std::to_string(i) + "] = " + number_text(light.direction[i]) + " is not finite";
    if (light.direction[0] == 0.0f && light.direction[1] == 0.0f && light.direction[2] == 0.0f)
      return "direction = " + vector_text(light.direction) + " must be non-zero";
  } else if (!light_vector_finite(light.direction)) {
    return "direction = " + vector_text(light.direction) + " is not finite";
  }
  if (light.type == LightType::kSpot) {
    const float half_pi = float(std::numbers::pi / 2);
    if (!(light.outer_angle >= 0.0f && light.outer_angle <= half_pi))
      return "outer_angle = " + light_angle_text(light.outer_angle) + " is outside [0, pi/2]";
    if (!(light.inner_angle >= 0.0f && light.inner_angle <= light.outer_angle))
      return "inner_angle = " + light_angle_text(light.inner_angle) + " is outside [0, outer_angle = " +
             light_angle_text(light.outer_angle) + "]";
  }
  if (light.type == LightType::kParallel) {
    // [0, pi/2): a cone of half-angle 90 degrees or more is no disk of a distant source.
    if (!(light.angular_radius >= 0.0f && light.angular_radius < float(std::numbers::pi / 2)))
      return "angular_radius = " + light_angle_text(light.angular_radius) + " is outside [0, pi/2)";
    if (!(light.limb_darkening >= 0.0f && light.limb_darkening <= 1.0f))
      return "limb_darkening = " + number_text(light.limb_darkening) + " is outside [0, 1]";
  }
  if (!(light.exponent >= 0.0f && light.exponent <= 1.0e4f))
    return "exponent = " + number_text(light.exponent) + " is outside [0, 10000]";
  if (light_is_sampled(light) && !(light.samples >= 1 && light.samples <= 4096))
    return "samples = " + std::to_string(light.samples) + " is outside [1, 4096]";
  if (light_is_area(light.type)) {
    if (!light_vector_finite(light.edge_u)) return "edge_u = " + vector_text(light.edge_u) + " is not finite";
    if (!light_vector_finite(light.edge_v)) return "edge_v = " + vector_text(light.edge_v) + " is not finite";
    const float* u = light.edge_u;
    const float* v = light.edge_v;
    if (light.type == LightType::kLinear && !(u[0] * u[0] + u[1] * u[1] + u[2] * u[2] > 0.0f))
      return "edge_u = " + vector_text(u) + " must be non-zero (the segment)";
    if (light.type == LightType::kRectangle) {
      const float c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
      if (!(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] > 0.0f))
        return "edge_u = " + vector_text(u) + " and edge_v = " + vector_text(v) +
               " span no area (parallel or zero)";
    }
    if (light.type == LightType::kDisk && !(std::isfinite(light.radius) && light.radius > 0.0f))
      return "radius = " + number_text(light.radius) + " must be finite and > 0";
  }
  if (light.type == LightType::kGoniometric) {
    if (!light.photometry)
      return "a goniometric light needs its photometry (coray_light_create_from_ies(), or \"ies\" in a scene file)";
    if (!light_vector_finite(light.edge_u)) return "edge_u = " + vector_text(light.edge_u) + " is not finite";
    if (!light_vector_finite(light.up)) return "up = " + vector_text(light.up) + " is not finite";
    if (light.up[0] == 0.0f && light.up[1] == 0.0f && light.up[2] == 0.0f)
      return "up = " + vector_text(light.up) + " must be non-zero";
    try {
      (void)luminaire_frame_aimed(light.direction, light.edge_u);
    } catch (const std::invalid_argument&) {
      return "edge_u = " + vector_text(light.edge_u) + " is parallel to direction = " +
             vector_text(light.direction) + ": it must give the luminaire's horizontal angle 0";
    }
  }
  return "";
}

double light_tilt_factor(const LightParams& light) {
  if (light.type != LightType::kGoniometric || !light.photometry || light.photometry->tilt.angles_deg.empty())
    return 1.0;
  return light.photometry->tilt.factor(luminaire_tilt_deg(luminaire_frame_aimed(light.direction, light.edge_u), light.up));
}

void finalize_light(LightParams& light) {
  const float len = std::sqrt(light.direction[0] * light.direction[0] + light.direction[1] * light.direction[1] +
                              light.direction[2] * light.direction[2]);
  if (light.type == LightType::kGoniometric) {
    light.intensity = float(double(light.intensity) * light_tilt_factor(light));
    light.frame = luminaire_frame_aimed(light.direction, light.edge_u);
    light.view = light.photometry->distribution.view();
  }
  if (len > 0.0f)
    for (float& d : light.direction) d /= len;
  const float y = rec709_luminance(light.color);
  if (y > 0.0f)
    for (float& c : light.color) c /= y;
}

double light_flux_lumens(const LightParams& light) {
  const double pi = std::numbers::pi;
  const double i = light.intensity;
  switch (light.type) {
    case LightType::kOmni:
    case LightType::kLinear: return 4.0 * pi * i;
    case LightType::kSpot: {
      // The smoothstep s(t) of t = (cos - cos_outer) / (cos_inner - cos_outer)
      // integrates to 1/2 over [0, 1], so the fall-off band gives half its solid angle.
      const double ci = std::cos(double(light.inner_angle)), co = std::cos(double(light.outer_angle));
      return 2.0 * pi * i * ((1.0 - ci) + 0.5 * (ci - co));
    }
    case LightType::kParallel: return -1.0;
    case LightType::kDirected: return 2.0 * pi * i / (double(light.exponent) + 1.0);
    case LightType::kDisk:
    case LightType::kRectangle: return pi * i;
    case LightType::kGoniometric:
      return light.photometry ? i * light_tilt_factor(light) * light.photometry->distribution.total_flux_lumens() : 0.0;
  }
  return -1.0;
}

}  // namespace coray
