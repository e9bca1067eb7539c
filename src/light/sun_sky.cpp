#include "light/sun_sky.h"
#include "math/constants.h"
#include "math/number_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace coray {
namespace {

std::string vector_text(const std::array<double, 3>& v) { return coray::vector_text(v.data()); }

bool finite3(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

double length3(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Unit vector, or false for non-finite / zero / overflowing input.
bool normalized(const std::array<double, 3>& v, std::array<double, 3>& out) {
  if (!finite3(v)) return false;
  const double len = length3(v);
  if (!(len > 0) || !std::isfinite(len)) return false;
  out = {v[0] / len, v[1] / len, v[2] / len};
  return true;
}

// Fraction of a disc of angular radius r whose centre is at elevation e above the
// horizon (a straight line across it: the disc is tiny).
double disc_fraction_above_horizon(double e, double r) {
  if (e >= r) return 1;
  if (e <= -r) return 0;
  const double c = -e / r;  // the horizon, in disc radii from the centre
  return (std::acos(c) - c * std::sqrt(1 - c * c)) / kPi;
}

}  // namespace

// ---------------------------------------------------------------------------
// The sun

double sun_angular_radius_rad(double earth_sun_distance_au) {
  if (!(std::isfinite(earth_sun_distance_au) && earth_sun_distance_au > 0))
    throw std::invalid_argument("earth_sun_distance_au = " + number_text(earth_sun_distance_au) +
                                " must be finite and > 0");
  return kSunAngularRadiusRad / earth_sun_distance_au;
}

double kasten_young_air_mass(double zenith_deg) {
  if (!(zenith_deg >= 0 && zenith_deg < 96))
    throw std::invalid_argument("zenith_deg = " + number_text(zenith_deg) + " must be in [0, 96)");
  return 1.0 / (std::cos(zenith_deg * kRadPerDeg) + 0.50572 * std::pow(96.07995 - zenith_deg, -1.6364));
}

std::string check_sun_illuminance_params(const SunIlluminanceParams& p) {
  if (!(std::isfinite(p.extinction_coefficient) && p.extinction_coefficient > 0 && p.extinction_coefficient <= 10))
    return "extinction_coefficient = " + number_text(p.extinction_coefficient) + " must be in (0, 10]";
  if (!(std::isfinite(p.pressure_mbar) && p.pressure_mbar > 0 && p.pressure_mbar <= 1200))
    return "pressure_mbar = " + number_text(p.pressure_mbar) + " must be in (0, 1200]";
  if (!(std::isfinite(p.earth_sun_distance_au) && p.earth_sun_distance_au > 0.9 && p.earth_sun_distance_au < 1.1))
    return "earth_sun_distance_au = " + number_text(p.earth_sun_distance_au) + " must be in (0.9, 1.1)";
  if (!(std::isfinite(p.extraterrestrial_lux) && p.extraterrestrial_lux > 0))
    return "extraterrestrial_lux = " + number_text(p.extraterrestrial_lux) + " must be finite and > 0";
  return "";
}

double sun_normal_illuminance_lux(double elevation_deg, const SunIlluminanceParams& p) {
  const std::string error = check_sun_illuminance_params(p);
  if (!error.empty()) throw std::invalid_argument(error);
  if (!(elevation_deg >= -90 && elevation_deg <= 90))
    throw std::invalid_argument("elevation_deg = " + number_text(elevation_deg) + " must be in [-90, 90]");
  const double radius_deg = sun_angular_radius_rad(p.earth_sun_distance_au) / kRadPerDeg;
  const double visible = disc_fraction_above_horizon(elevation_deg, radius_deg);
  if (visible <= 0) return 0;
  const double air_mass = kasten_young_air_mass(90.0 - elevation_deg) * (p.pressure_mbar / 1013.25);
  const double outside = p.extraterrestrial_lux / (p.earth_sun_distance_au * p.earth_sun_distance_au);
  return visible * outside * std::exp(-p.extinction_coefficient * air_mass);
}

LightParams sun_parallel_light(const std::array<double, 3>& to_sun, double illuminance_lux) {
  std::array<double, 3> d;
  if (!normalized(to_sun, d))
    throw std::invalid_argument("to_sun = " + vector_text(to_sun) + " must be finite and non-zero");
  if (!(std::isfinite(illuminance_lux) && illuminance_lux >= 0))
    throw std::invalid_argument("illuminance_lux = " + number_text(illuminance_lux) + " must be finite and >= 0");
  LightParams light;
  light.type = LightType::kParallel;
  for (int i = 0; i < 3; ++i) {
    light.direction[i] = float(-d[i]);
    light.color[i] = 1.0f;
  }
  light.intensity = float(illuminance_lux);
  return light;
}

// ---------------------------------------------------------------------------
// The sky

std::array<double, 3> xyz_to_rec709(double X, double Y, double Z) {
  return {3.2404542 * X - 1.5371385 * Y - 0.4985314 * Z, -0.9692660 * X + 1.8760108 * Y + 0.0415560 * Z,
          0.0556434 * X - 0.2040259 * Y + 1.0572252 * Z};
}

namespace {

std::array<double, 3> xyY_to_rec709(double x, double y, double Y) {
  if (!(y > 0) || !(Y > 0)) return {0, 0, 0};
  return xyz_to_rec709(x * Y / y, Y, (1 - x - y) * Y / y);
}

std::array<float, 3> clamp_rgb(const std::array<double, 3>& rgb) {
  std::array<float, 3> out;
  for (int i = 0; i < 3; ++i) {
    const double v = rgb[i];
    out[i] = (v > 0 && std::isfinite(v)) ? float(v) : 0.0f;
  }
  return out;
}

}  // namespace

std::string check_sky_params(const SkyParams& p) {
  std::array<double, 3> d;
  if (!normalized(p.sun_direction, d))
    return "sun_direction = " + vector_text(p.sun_direction) + " must be finite and non-zero";
  if (d[2] < 0)
    return "sun_direction = " + vector_text(p.sun_direction) + " is below the horizon (elevation " +
           number_text(std::asin(d[2]) / kRadPerDeg) +
           " deg); the Preetham model is a daylight model valid for elevation >= 0";
  if (!(std::isfinite(p.turbidity) && p.turbidity >= 1.7 && p.turbidity <= 10))
    return "turbidity = " + number_text(p.turbidity) + " must be in [1.7, 10]";
  if (!(std::isfinite(p.ground_albedo) && p.ground_albedo >= 0 && p.ground_albedo <= 1))
    return "ground_albedo = " + number_text(p.ground_albedo) + " must be in [0, 1]";
  if (!std::isnan(p.sun_illuminance_lux) && !(std::isfinite(p.sun_illuminance_lux) && p.sun_illuminance_lux >= 0))
    return "sun_illuminance_lux = " + number_text(p.sun_illuminance_lux) + " must be finite and >= 0 (or NaN)";
  return "";
}

double PreethamSky::zenith_luminance_kcd(double t, double theta_s) {
  const double chi = (4.0 / 9.0 - t / 120.0) * (kPi - 2.0 * theta_s);
  return (4.0453 * t - 4.9710) * std::tan(chi) - 0.2155 * t + 2.4192;
}

double PreethamSky::perez(const Perez& k, double cos_theta, double gamma) {
  // cos theta is floored: B < 0 in the accepted turbidity range, so exp(B / cos) -> 0
  // at the horizon, which the floor reaches without dividing by zero.
  const double ct = std::max(cos_theta, 1e-6);
  const double cg = std::cos(gamma);
  return (1.0 + k.a * std::exp(k.b / ct)) * (1.0 + k.c * std::exp(k.d * gamma) + k.e * cg * cg);
}

PreethamSky::PreethamSky(const SkyParams& params) {
  const std::string error = check_sky_params(params);
  if (!error.empty()) throw std::invalid_argument(error);
  normalized(params.sun_direction, sun_);
  const double t = params.turbidity;
  turbidity_ = t;
  sun_zenith_ = std::acos(std::clamp(sun_[2], -1.0, 1.0));
  const double ts = sun_zenith_, ts2 = ts * ts, ts3 = ts2 * ts;

  // Preetham et al. (1999), Appendix A.2: Perez coefficients for Y, x, y.
  coef_Y_ = {0.1787 * t - 1.4630, -0.3554 * t + 0.4275, -0.0227 * t + 5.3251, 0.1206 * t - 2.5771,
             -0.0670 * t + 0.3703};
  coef_x_ = {-0.0193 * t - 0.2592, -0.0665 * t + 0.0008, -0.0004 * t + 0.2125, -0.0641 * t - 0.8989,
             -0.0033 * t + 0.0452};
  coef_y_ = {-0.0167 * t - 0.2608, -0.0950 * t + 0.0092, -0.0079 * t + 0.2102, -0.0441 * t - 1.6537,
             -0.0109 * t + 0.0529};

  // Zenith luminance (kcd/m^2 -> cd/m^2) and chromaticity:
  //   x_z = [T^2 T 1] M_x [ts^3 ts^2 ts 1]^T, the same for y_z.
  zenith_Y_ = 1000.0 * zenith_luminance_kcd(t, ts);
  zenith_x_ = t * t * (0.00166 * ts3 - 0.00375 * ts2 + 0.00209 * ts) +
              t * (-0.02903 * ts3 + 0.06377 * ts2 - 0.03202 * ts + 0.00394) +
              (0.11693 * ts3 - 0.21196 * ts2 + 0.06052 * ts + 0.25886);
  zenith_y_ = t * t * (0.00275 * ts3 - 0.00610 * ts2 + 0.00317 * ts) +
              t * (-0.04214 * ts3 + 0.08970 * ts2 - 0.04153 * ts + 0.00516) +
              (0.15346 * ts3 - 0.26756 * ts2 + 0.06670 * ts + 0.26688);
  norm_Y_ = zenith_Y_ / perez(coef_Y_, 1.0, ts);
  norm_x_ = zenith_x_ / perez(coef_x_, 1.0, ts);
  norm_y_ = zenith_y_ / perez(coef_y_, 1.0, ts);

  // Sky illuminance on the horizontal (lux) and in RGB, midpoint rule on 1 degree cells.
  constexpr int kThetaSteps = 90, kPhiSteps = 360;
  const double dtheta = 0.5 * kPi / kThetaSteps, dphi = 2 * kPi / kPhiSteps;
  double e_Y = 0;
  std::array<double, 3> e_rgb{0, 0, 0};
  for (int i = 0; i < kThetaSteps; ++i) {
    const double theta = (i + 0.5) * dtheta;
    const double weight = std::cos(theta) * std::sin(theta) * dtheta * dphi;
    for (int j = 0; j < kPhiSteps; ++j) {
      const double phi = (j + 0.5) * dphi;
      const std::array<double, 3> dir = {std::sin(theta) * std::sin(phi), std::sin(theta) * std::cos(phi),
                                         std::cos(theta)};
      const std::array<double, 3> c = sky_xyY(dir);
      const std::array<float, 3> rgb = clamp_rgb(xyY_to_rec709(c[0], c[1], c[2]));
      e_Y += c[2] * weight;
      for (int k = 0; k < 3; ++k) e_rgb[k] += rgb[k] * weight;
    }
  }
  sky_horizontal_lux_ = e_Y;

  if (params.ground_albedo > 0) {
    const double sun_lux = std::isnan(params.sun_illuminance_lux)
                               ? sun_normal_illuminance_lux(90.0 - sun_zenith_ / kRadPerDeg)
                               : params.sun_illuminance_lux;
    const double sun_horizontal = sun_lux * std::max(sun_[2], 0.0);
    std::array<double, 3> g;
    for (int k = 0; k < 3; ++k) g[k] = params.ground_albedo * (sun_horizontal + e_rgb[k]) / kPi;
    ground_rgb_ = clamp_rgb(g);
    const double X = 0.4124564 * g[0] + 0.3575761 * g[1] + 0.1804375 * g[2];
    const double Y = 0.2126729 * g[0] + 0.7151522 * g[1] + 0.0721750 * g[2];
    const double Z = 0.0193339 * g[0] + 0.1191920 * g[1] + 0.9503041 * g[2];
    const double sum = X + Y + Z;
    ground_xyY_ = sum > 0 ? std::array<double, 3>{X / sum, Y / sum, Y} : std::array<double, 3>{0, 0, 0};
  }
}

std::array<double, 3> PreethamSky::sky_xyY(const std::array<double, 3>& d) const {
  const double cos_theta = std::max(d[2], 0.0);
  const double cos_gamma = std::clamp(d[0] * sun_[0] + d[1] * sun_[1] + d[2] * sun_[2], -1.0, 1.0);
  const double gamma = std::acos(cos_gamma);
  const double Y = std::max(norm_Y_ * perez(coef_Y_, cos_theta, gamma), 0.0);
  const double x = norm_x_ * perez(coef_x_, cos_theta, gamma);
  const double y = norm_y_ * perez(coef_y_, cos_theta, gamma);
  return {x, y, Y};
}

std::array<double, 3> PreethamSky::xyY(const std::array<double, 3>& direction) const {
  std::array<double, 3> d;
  if (!normalized(direction, d)) return {0, 0, 0};
  if (d[2] < 0) return ground_xyY_;
  return sky_xyY(d);
}

double PreethamSky::luminance(const std::array<double, 3>& direction) const { return xyY(direction)[2]; }

std::array<float, 3> PreethamSky::radiance(const std::array<double, 3>& direction) const {
  std::array<double, 3> d;
  if (!normalized(direction, d)) return {0, 0, 0};
  if (d[2] < 0) return ground_rgb_;
  const std::array<double, 3> c = sky_xyY(d);
  return clamp_rgb(xyY_to_rec709(c[0], c[1], c[2]));
}

// ---------------------------------------------------------------------------
// Equirectangular maps

std::array<double, 3> equirect_direction(double u, double v) {
  const double phi = 2 * kPi * u, theta = kPi * v;
  return {std::sin(theta) * std::sin(phi), std::sin(theta) * std::cos(phi), std::cos(theta)};
}

std::array<double, 2> equirect_uv(const std::array<double, 3>& direction) {
  std::array<double, 3> d;
  if (!normalized(direction, d)) return {0, 0};
  double u = std::atan2(d[0], d[1]) / (2 * kPi);  // azimuth from +Y (north) towards +X (east)
  if (u < 0) u += 1;
  if (u >= 1) u -= 1;
  return {u, std::acos(std::clamp(d[2], -1.0, 1.0)) / kPi};
}

ImageRGBA bake_sky_equirect(const PreethamSky& sky, int width, int height) {
  if (width < 1) throw std::invalid_argument("width = " + std::to_string(width) + " must be >= 1");
  if (height < 1) throw std::invalid_argument("height = " + std::to_string(height) + " must be >= 1");
  if (std::size_t(width) * std::size_t(height) > kMaxImageTexels)
    throw std::invalid_argument("width * height = " + std::to_string(std::size_t(width) * std::size_t(height)) +
                                " exceeds kMaxImageTexels = " + std::to_string(kMaxImageTexels));
  ImageRGBA image;
  image.width = width;
  image.height = height;
  image.rgba.resize(std::size_t(width) * height * 4);
  image.integer_encoded = false;
  image.bits_per_channel = 32;
  image.source_channels = 4;
  image.format = ImageFileFormat::kExr;
  // Rows in parallel (oneTBB); every texel is independent, so the result does not
  // depend on the schedule.
  tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
    for (int row = rows.begin(); row != rows.end(); ++row) {
      const double v = (row + 0.5) / height;
      for (int col = 0; col < width; ++col) {
        const std::array<float, 3> rgb = sky.radiance(equirect_direction((col + 0.5) / width, v));
        float* texel = image.texel(col, row);
        texel[0] = rgb[0];
        texel[1] = rgb[1];
        texel[2] = rgb[2];
        texel[3] = 1.0f;
      }
    }
  });
  return image;
}

}  // namespace coray
