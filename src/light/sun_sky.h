// Daylight: the sun as a parallel light with a physical illuminance, and a clear sky
// as an HDR environment (Preetham, Shirley and Smits, "A Practical Analytic Model for
// Daylight", SIGGRAPH 1999). See docs/natural_light.md for the sources, accuracy and a
// worked example.
//
// Frame: the sun frame of light/sun_position.h, +X east, +Y north, +Z up. Directions
// are unit vectors pointing AWAY from the observer (towards the sun, towards the sky
// point seen). sun_frame_to_scene() and friends map them into a scene's axes.
//
// Units: illuminance in lux, luminance in cd/m^2; RGB is linear Rec.709 whose
// Y = 0.2126 R + 0.7152 G + 0.0722 B is the luminance in cd/m^2 (the framebuffer's
// convention, docs/rendering.md).
//
// Why Preetham and not Hosek-Wilkie (2012): the Hosek-Wilkie model is defined by its
// fitted coefficient datasets (thousands of numbers: 3 x 1080 + 3 x 120 for RGB alone,
// more for the spectral version); they are not in this repository and were not
// reproduced. Preetham's model is closed-form with
// two small published tables, implemented here from the paper. The Mitsuba references
// in shared/data/sky are Hosek-Wilkie renders, so the tests compare only normalized,
// qualitative features against them (tests/light/sun_sky_test.cpp).
//
// Errors: constructors and functions taking parameters throw std::invalid_argument
// with a message that names the field and its value; check_* return the same message
// ("" = valid) without throwing.
#pragma once
#include <array>
#include <limits>
#include <string>

#include "texture/image_rgba.h"
#include "light/lights.h"

namespace coray {

// ---------------------------------------------------------------------------
// The sun

// Solar illuminance at the mean Earth-sun distance outside the atmosphere. Published
// values range from 127.5 klx (the IES Lighting Handbook's "solar illuminance
// constant") to 133.8 klx (Darula, Hopkinson and Kittler 2005, from a newer solar
// spectrum); 128 klx is the usual round value.
constexpr double kExtraterrestrialSunIlluminanceLux = 128000.0;

// Mean apparent angular radius of the sun at 1 AU: asin(695700 km / 149597870.7 km),
// the IAU 2015 nominal solar radius (0.26645 degrees).
constexpr double kSunAngularRadiusRad = 0.0046505;

// The sun's apparent angular radius (radians) at a distance in AU (SunPosition::
// earth_sun_distance_au; 0.983..1.017 over a year): kSunAngularRadiusRad / distance,
// for soft shadows (a disc light of that half-angle). Throws for distance <= 0 or
// not finite.
double sun_angular_radius_rad(double earth_sun_distance_au = 1.0);

// Relative optical air mass of Kasten and Young, "Revised optical air mass tables and
// approximation formula", Applied Optics 28(22):4735, 1989:
//   m = 1 / (cos z + 0.50572 (96.07995 - z)^-1.6364),   z = zenith angle in degrees,
// within 0.5% of their tabulated air mass (ISO standard atmosphere) for z in
// [0, 90]; m(0) = 1, m(90) = 37.92. Accepts z in [0, 96) (a sun just below the
// horizon); throws outside or for NaN.
double kasten_young_air_mass(double zenith_deg);

// Clear-sky direct sun illuminance, Beer-Lambert with a luminous extinction
// coefficient (the IES Lighting Handbook daylight model, 9th ed. ch. 8):
//   E_normal = E_ext * exp(-c * m * p / 1013.25)   lux on a surface facing the sun,
//   E_ext    = extraterrestrial_lux / distance_au^2,
// m = kasten_young_air_mass(90 - elevation), c = extinction_coefficient (IES: 0.21
// for a clear sky, 0.80 partly cloudy), p = pressure (scales the air mass for the
// site's altitude), times the fraction of the sun's disc above the horizon when the
// elevation is within one angular radius of it (so the value goes smoothly to 0).
// Elevation 90, sea level, 1 AU: 128 klx * exp(-0.21) = 103.8 klx.
// Accuracy: an engineering clear-sky model, not a radiative-transfer one. Measured
// clear-sky direct normal illuminance at a high sun is typically 80..110 klx; the
// real value depends on aerosol and water vapour that c stands in for, so expect
// +-15% at high sun and worse (tens of percent) below about 10 degrees of elevation.
struct SunIlluminanceParams {
  double extinction_coefficient = 0.21;  // > 0 and <= 10
  double pressure_mbar = 1013.25;        // (0, 1200]
  double earth_sun_distance_au = 1.0;    // (0.9, 1.1)
  double extraterrestrial_lux = kExtraterrestrialSunIlluminanceLux;  // > 0
};
std::string check_sun_illuminance_params(const SunIlluminanceParams& params);

// `elevation_deg` is the apparent (refracted) elevation of the sun's centre, e.g.
// SunPosition::elevation; below minus the angular radius the result is 0.
double sun_normal_illuminance_lux(double elevation_deg, const SunIlluminanceParams& params = {});

// The sun as a parallel light: type kParallel, direction = the travel direction of the
// light (-to_sun, normalized), intensity = the illuminance in lux on a surface facing
// the sun, colour white (1, 1, 1). `to_sun` is in the scene's axes (map it with
// sun_frame_to_scene first). Throws for a non-finite or zero vector, or a negative or
// non-finite illuminance.
LightParams sun_parallel_light(const std::array<double, 3>& to_sun, double illuminance_lux);

// ---------------------------------------------------------------------------
// The clear sky (Preetham et al. 1999)

struct SkyParams {
  // Towards the sun, sun frame (+Z up); normalized here. Its elevation must be >= 0:
  // the model is a daylight fit and has no twilight (below the horizon its zenith
  // formula still returns a bright sky).
  std::array<double, 3> sun_direction{0.0, 0.0, 1.0};
  // Atmospheric turbidity: 2 very clear, 3 clear, 6 hazy, 10 thin fog. Accepted range
  // [1.7, 10]: Preetham's examples span 2..10, and below T = 1.2 the luminance
  // coefficient B turns positive and the horizon diverges. Zotti, Wilkie and
  // Purgathofer (2007, IEEE TVCG 13(3)) show the model is least faithful for T < 2
  // and a low sun.
  double turbidity = 3.0;
  // Below the horizon: a Lambertian ground of this albedo [0, 1] lit by the sun and
  // the sky, uniform radiance albedo * (E_sun_horizontal * white + E_sky_rgb) / pi.
  // 0 (the default) makes the ground black.
  double ground_albedo = 0.0;
  // The sun's normal illuminance used for the ground (lux); NaN: computed with
  // sun_normal_illuminance_lux(sun elevation) and its default parameters. Unused when
  // ground_albedo is 0.
  double sun_illuminance_lux = std::numeric_limits<double>::quiet_NaN();
};
std::string check_sky_params(const SkyParams& params);

// The sky's luminance and colour from the Perez et al. (1993) all-weather formula
//   F(theta, gamma) = (1 + A exp(B / cos theta)) (1 + C exp(D gamma) + E cos^2 gamma)
// with Preetham's turbidity-linear coefficients (the paper's Appendix A.2) for Y, x
// and y, each scaled by its zenith value: Y = Y_zenith F(theta, gamma) / F(0, theta_s)
// (theta = zenith angle of the direction, gamma = angle to the sun, theta_s = sun
// zenith). Zenith luminance Y_z = (4.0453 T - 4.9710) tan(chi) - 0.2155 T + 2.4192
// kcd/m^2, chi = (4/9 - T/120)(pi - 2 theta_s); zenith chromaticity from the two
// cubic-in-theta_s, quadratic-in-T polynomials of the paper.
// The sun's disc itself is NOT in the sky (it is the parallel light); the sky's
// circumsolar brightening is.
// Immutable after construction: its const methods may be called from any number of
// threads at once.
class PreethamSky {
 public:
  explicit PreethamSky(const SkyParams& params);  // throws std::invalid_argument

  // Luminance (cd/m^2) and CIE 1931 chromaticity (x, y) seen in `direction` (sun
  // frame, any non-zero length). Below the horizon (z < 0): the ground. Non-finite
  // or zero directions give 0 (black), never NaN.
  double luminance(const std::array<double, 3>& direction) const;
  std::array<double, 3> xyY(const std::array<double, 3>& direction) const;  // {x, y, Y}

  // Linear Rec.709 RGB radiance (cd/m^2 units: its Rec.709 luminance is Y) seen in
  // `direction`; components clamped to >= 0 (Preetham's chromaticities are inside the
  // Rec.709 gamut for most of the sky; a clamped colour gains at most the clipped part).
  std::array<float, 3> radiance(const std::array<double, 3>& direction) const;

  double zenith_luminance() const { return zenith_Y_; }  // cd/m^2
  std::array<double, 2> zenith_chromaticity() const { return {zenith_x_, zenith_y_}; }
  double sun_zenith_rad() const { return sun_zenith_; }
  const std::array<double, 3>& sun_direction() const { return sun_; }  // unit, sun frame
  double turbidity() const { return turbidity_; }

  // Illuminance (lux) from the sky alone (no sun) on an upward-facing horizontal
  // surface, integrated numerically at construction (1 x 1 degree midpoint grid).
  double horizontal_illuminance_lux() const { return sky_horizontal_lux_; }
  const std::array<float, 3>& ground_radiance() const { return ground_rgb_; }

  // Preetham's zenith luminance formula alone, kcd/m^2 (the paper's unit).
  static double zenith_luminance_kcd(double turbidity, double sun_zenith_rad);

 private:
  struct Perez {
    double a, b, c, d, e;
  };
  static double perez(const Perez& k, double cos_theta, double gamma);
  std::array<double, 3> sky_xyY(const std::array<double, 3>& unit_dir) const;

  std::array<double, 3> sun_{0, 0, 1};
  double turbidity_ = 3, sun_zenith_ = 0;
  Perez coef_Y_{}, coef_x_{}, coef_y_{};
  double zenith_Y_ = 0, zenith_x_ = 0, zenith_y_ = 0;   // cd/m^2, chromaticity
  double norm_Y_ = 0, norm_x_ = 0, norm_y_ = 0;         // zenith value / F(0, theta_s)
  double sky_horizontal_lux_ = 0;
  std::array<float, 3> ground_rgb_{0, 0, 0};
  std::array<double, 3> ground_xyY_{0, 0, 0};
};

// CIE XYZ -> linear Rec.709 (sRGB primaries, D65 white), IEC 61966-2-1 matrix.
std::array<double, 3> xyz_to_rec709(double X, double Y, double Z);

// ---------------------------------------------------------------------------
// Equirectangular sky maps

// Mapping (sun frame): u = azimuth / (2 pi), azimuth from north eastward; v = zenith
// angle / pi, v = 0 at the zenith, 0.5 at the horizon, 1 at the nadir:
//   direction(u, v) = (sin(pi v) sin(2 pi u), sin(pi v) cos(2 pi u), cos(pi v)).
// In an image of W x H texels, texel (column i, row j) covers u in [i/W, (i+1)/W),
// v in [j/H, (j+1)/H) and is evaluated at its centre; row 0 is the top (the zenith).
std::array<double, 3> equirect_direction(double u, double v);
std::array<double, 2> equirect_uv(const std::array<double, 3>& direction);  // u in [0, 1), v in [0, 1]

// The sky (and the ground below the horizon) baked into a float RGBA image, RGB in
// cd/m^2 (linear Rec.709), A = 1, one evaluation at each texel centre (rows spread
// over oneTBB's threads; the result does not depend on the schedule). Throws
// std::invalid_argument for width or height < 1 or more than kMaxImageTexels texels.
ImageRGBA bake_sky_equirect(const PreethamSky& sky, int width, int height);

}  // namespace coray
