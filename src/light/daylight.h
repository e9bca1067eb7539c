// Daylight for a scene: the sun (a parallel light with its physical illuminance) and
// the clear sky (a Preetham environment) for a place and a local time, in the scene's
// axes. Built from light/sun_position.h (NREL SPA) and light/sun_sky.h (sunlight and
// the Preetham sky); docs/natural_light.md has the models and their accuracy.
//
// Frames. The scene gives its unit up vector and the unit vector pointing to
// geographic north (perpendicular to up); east = north x up. The sun direction is
// sun_frame_to_scene() of the SPA's direction. The sky is baked in the sun frame
// (bake_sky_equirect) and shown through the environment rotation whose columns are
// east, up and south, which is exactly the panorama frame of light/environment.h
// (its +X east, +Y up, +Z south for that layout), so the sky's circumsolar glow sits
// around the sun light's direction.
//
// Night: with the sun's centre below the horizon the sun light has intensity 0 and
// there is no sky (Preetham's model is a daylight fit without twilight); the sky
// pointer is then null.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "light/environment.h"
#include "light/lights.h"
#include "light/sun_position.h"
#include "light/sun_sky.h"

namespace coray {

struct DaylightParams {
  SunPositionInput when;           // place, date, local time and atmosphere of the SPA
  double turbidity = 3.0;          // [1.7, 10] (SkyParams)
  double ground_albedo = 0.0;      // [0, 1]: the ground below the horizon in the sky map
  float up[3] = {0.0f, 1.0f, 0.0f};       // the scene's up (unit after normalization)
  float north[3] = {0.0f, 0.0f, -1.0f};   // geographic north, perpendicular to up
  int sky_width = 256;             // the baked panorama, 8..8192 x 4..4096 texels
  int sky_height = 128;
  uint32_t sky_samples = 64;       // environment importance samples per shading point
  // The sun light's disk (LightParams::angular_radius, limb_darkening): the mean
  // apparent radius (kSunAngularRadiusRad, 0.26645 deg) by default; 0: a point.
  double sun_angular_radius_degrees = kSunAngularRadiusRad * 180.0 / 3.14159265358979323846;  // [0, 90)
  double sun_limb_darkening = 0.0;  // [0, 1]
};

// "" when valid, else the first problem named ("turbidity = 12 is outside [1.7, 10]",
// "sun_angular_radius_degrees = 90 is outside [0, 90)",
// "north = (0, 1, 0) is not perpendicular to up = (0, 1, 0)", a SunPositionInput
// field).
std::string check_daylight(const DaylightParams& params);

struct Daylight {
  SunPosition position;                 // zenith, azimuth, ... (sun frame)
  std::array<double, 3> to_sun{0, 1, 0};  // unit, scene axes
  double sun_normal_lux = 0.0;          // on a surface facing the sun; 0 at night
  LightParams sun;                      // parallel, intensity = sun_normal_lux, the params' disk
  std::shared_ptr<const EnvironmentLight> sky;  // null at night
  // The sky's illuminance on a horizontal surface (lux): the integral of its
  // radiance times cos over the upper hemisphere of the baked map; 0 at night.
  double sky_horizontal_lux = 0.0;
};

// Throws std::invalid_argument with check_daylight()'s message.
Daylight make_daylight(const DaylightParams& params);

}  // namespace coray
