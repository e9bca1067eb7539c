// Sun illuminance and the Preetham clear sky: the zenith luminance and chromaticity
// against the paper's formulas (written out again here), the Perez distribution's
// symmetry about the sun's vertical plane, finite non-negative radiance everywhere
// (at the sun, on the horizon, below it, degenerate directions), monotone darkening
// away from the sun near it, the published turbidity trends, the sun's illuminance at
// a high sun against typical clear-sky measurements, the air mass against Kasten and
// Young's table, the equirectangular bake and its mapping, invalid parameters, and a
// qualitative comparison with Mitsuba 3's Hosek-Wilkie reference renders
// (tests/data/sky/mitsuba_sky_renders, read with coray::read_image).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "image/image_read.h"
#include "light/lights.h"
#include "light/sun_position.h"
#include "light/sun_sky.h"

// CMocka last: its macros (fail, ...) clash with standard headers.
#include "test_util.h"

using namespace coray;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180;

void expect_near(double got, double want, double tol, const char* what) {
  if (!(std::fabs(got - want) <= tol)) {
    std::printf("%s: got %.10g, want %.10g (tolerance %.3g)\n", what, got, want, tol);
    fail();
  }
}

// Towards the sun at an elevation and azimuth (degrees, azimuth from north eastward).
std::array<double, 3> sun_at(double elevation_deg, double azimuth_deg) {
  return sun_frame_direction(90 - elevation_deg, azimuth_deg);
}

PreethamSky make_sky(double elevation_deg, double azimuth_deg, double turbidity, double albedo = 0) {
  SkyParams p;
  p.sun_direction = sun_at(elevation_deg, azimuth_deg);
  p.turbidity = turbidity;
  p.ground_albedo = albedo;
  return PreethamSky(p);
}

double rec709_y(const std::array<float, 3>& c) { return 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]; }

const double kTurbidities[] = {1.7, 2, 3, 4, 6, 8, 10};
const double kElevations[] = {0, 0.5, 5, 15, 30, 45, 60, 75, 89, 90};

// Preetham et al. 1999, Appendix A.2, written out independently of the library.
double paper_zenith_Y_kcd(double t, double ts) {
  const double chi = (4.0 / 9 - t / 120) * (kPi - 2 * ts);
  return (4.0453 * t - 4.9710) * std::tan(chi) - 0.2155 * t + 2.4192;
}
double paper_zenith_chroma(const double m[3][4], double t, double ts) {
  const double tv[3] = {t * t, t, 1}, sv[4] = {ts * ts * ts, ts * ts, ts, 1};
  double r = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) r += tv[i] * m[i][j] * sv[j];
  return r;
}
const double kMx[3][4] = {{0.00166, -0.00375, 0.00209, 0},
                          {-0.02903, 0.06377, -0.03202, 0.00394},
                          {0.11693, -0.21196, 0.06052, 0.25886}};
const double kMy[3][4] = {{0.00275, -0.00610, 0.00317, 0},
                          {-0.04214, 0.08970, -0.04153, 0.00516},
                          {0.15346, -0.26756, 0.06670, 0.26688}};

void Sky_zenith_matches_preetham_formulas(void** state) {
  (void)state;
  for (double t : kTurbidities)
    for (double e : kElevations) {
      const PreethamSky sky = make_sky(e, 120, t);
      const double ts = (90 - e) * kDeg;
      const double want = 1000 * paper_zenith_Y_kcd(t, ts);
      const std::array<double, 3> c = sky.xyY({0, 0, 1});
      expect_near(c[2], want, 1e-9 * want, "zenith luminance");
      expect_near(sky.zenith_luminance(), want, 1e-9 * want, "zenith_luminance()");
      expect_near(c[0], paper_zenith_chroma(kMx, t, ts), 1e-12, "zenith x");
      expect_near(c[1], paper_zenith_chroma(kMy, t, ts), 1e-12, "zenith y");
      expect_near(PreethamSky::zenith_luminance_kcd(t, ts), want / 1000, 1e-12 * want, "formula");
      // The RGB radiance carries the same luminance (no clamping at the zenith).
      // 2e-4: the 4-digit Rec.709 luminance weights against the 7-digit XYZ matrix.
      expect_near(rec709_y(sky.radiance({0, 0, 1})), want, 2e-4 * want, "zenith RGB luminance");
    }
  // A worked value: T = 3, sun elevation 45 deg -> chi = 0.74176, Y_z = 8.5788 kcd/m^2.
  expect_near(make_sky(45, 0, 3).zenith_luminance(), 1000 * paper_zenith_Y_kcd(3, 45 * kDeg), 1e-6, "T3 e45");
  std::printf("zenith luminance, T = 3, sun elevation 45: %.1f cd/m^2\n", make_sky(45, 0, 3).zenith_luminance());
}

void Sky_symmetric_about_the_sun_vertical_plane(void** state) {
  (void)state;
  const double sun_azimuth = 37;
  for (double t : {2.0, 5.0, 10.0})
    for (double e : {5.0, 30.0, 70.0}) {
      const PreethamSky sky = make_sky(e, sun_azimuth, t);
      double worst = 0;
      for (int i = 0; i <= 45; ++i)
        for (int j = 0; j < 72; ++j) {
          const double zenith = i * 2.0, offset = j * 5.0 + 2.5;
          // Azimuths sun_azimuth +- offset mirror each other in the sun's vertical plane.
          const double a = sky.luminance(sun_frame_direction(zenith, sun_azimuth + offset));
          const double b = sky.luminance(sun_frame_direction(zenith, sun_azimuth - offset));
          worst = std::max(worst, std::fabs(a - b) / std::max(a, 1e-30));
          const std::array<float, 3> ra = sky.radiance(sun_frame_direction(zenith, sun_azimuth + offset));
          const std::array<float, 3> rb = sky.radiance(sun_frame_direction(zenith, sun_azimuth - offset));
          for (int k = 0; k < 3; ++k) assert_true(std::fabs(ra[k] - rb[k]) <= 1e-5f * std::max(ra[k], 1.0f));
        }
      assert_true(worst < 1e-12);
    }
}

void expect_valid(const std::array<float, 3>& rgb, double Y) {
  for (float c : rgb)
    if (!(std::isfinite(c) && c >= 0)) {
      std::printf("bad radiance component %g\n", double(c));
      fail();
    }
  if (!(std::isfinite(Y) && Y >= 0)) {
    std::printf("bad luminance %g\n", Y);
    fail();
  }
}

void Sky_radiance_finite_and_non_negative_everywhere(void** state) {
  (void)state;
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  for (double t : kTurbidities)
    for (double e : kElevations)
      for (double albedo : {0.0, 0.3, 1.0}) {
        const PreethamSky sky = make_sky(e, 200, t, albedo);
        const std::array<double, 3> s = sky.sun_direction();
        const std::array<std::array<double, 3>, 14> special = {{
            s, {-s[0], -s[1], -s[2]}, {0, 0, 1}, {0, 0, -1}, {s[0], s[1], 0}, {1, 0, 0},
            {0, 1, 1e-300}, {0, 1, -1e-300}, {1e-310, 0, 0}, {0, 0, 0}, {nan, 0, 1}, {inf, 0, 0},
            {1e300, 1e300, 1e300}, {0, -1, 0}}};
        for (const std::array<double, 3>& d : special) expect_valid(sky.radiance(d), sky.luminance(d));
        // A dense grid with exact horizon rows (zenith 90) and rows just above/below.
        for (int i = 0; i <= 360; ++i)
          for (int j = 0; j < 72; ++j) {
            const std::array<double, 3> d = sun_frame_direction(i * 0.5, j * 5.0);
            expect_valid(sky.radiance(d), sky.luminance(d));
          }
        for (double dz : {1e-12, 1e-7, 1e-4}) {
          expect_valid(sky.radiance({s[0], s[1], dz}), sky.luminance({s[0], s[1], dz}));
          expect_valid(sky.radiance({s[0], s[1], -dz}), sky.luminance({s[0], s[1], -dz}));
        }
        // Degenerate input gives black, never NaN.
        const std::array<float, 3> black = sky.radiance({nan, nan, nan});
        assert_true(black[0] == 0 && black[1] == 0 && black[2] == 0);
        assert_true(std::isfinite(sky.horizontal_illuminance_lux()) && sky.horizontal_illuminance_lux() > 0);
      }
}

// Along great circles leaving the sun (towards the zenith, and sideways across the
// sun's vertical), the sky darkens monotonically for the first 20 degrees.
void Sky_darkens_monotonically_away_from_the_sun(void** state) {
  (void)state;
  for (double t : kTurbidities)
    for (double e : {5.0, 15.0, 30.0, 45.0, 60.0}) {
      const PreethamSky sky = make_sky(e, 150, t);
      const std::array<double, 3> s = sky.sun_direction();
      // Tangents at the sun: towards the zenith (z minus its part along s), sideways (s x z).
      std::array<double, 3> up{-s[2] * s[0], -s[2] * s[1], 1 - s[2] * s[2]};
      std::array<double, 3> side{s[1], -s[0], 0};
      for (std::array<double, 3>* v : {&up, &side}) {
        const double len = std::sqrt((*v)[0] * (*v)[0] + (*v)[1] * (*v)[1] + (*v)[2] * (*v)[2]);
        for (double& c : *v) c /= len;
      }
      for (const std::array<double, 3>& tangent : {up, side}) {
        double previous = std::numeric_limits<double>::infinity();
        for (int k = 0; k <= 200; ++k) {
          const double g = k * 0.1 * kDeg;
          std::array<double, 3> d;
          for (int i = 0; i < 3; ++i) d[i] = std::cos(g) * s[i] + std::sin(g) * tangent[i];
          if (d[2] < 0) break;  // the sideways circle leaves the sky for a low sun
          const double y = sky.luminance(d);
          if (!(y < previous)) {
            std::printf("not darker at %.1f deg from the sun (T %.1f, elevation %.0f): %g >= %g\n", g / kDeg, t, e, y,
                        previous);
            fail();
          }
          previous = y;
        }
      }
    }
}

// Preetham et al. (1999), section 3 and figures: a more turbid sky is brighter at the
// zenith, less saturated (whiter, the blue-to-red ratio drops), and brighter towards
// the horizon relative to the zenith; a higher sun makes a brighter zenith.
void Sky_turbidity_dependence_follows_the_paper(void** state) {
  (void)state;
  for (double e : {10.0, 20.0, 45.0, 70.0}) {
    double last_zenith = 0, last_blue_red = 1e30;
    for (double t : {2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0}) {
      const PreethamSky sky = make_sky(e, 180, t);
      const std::array<float, 3> z = sky.radiance({0, 0, 1});
      const double blue_red = z[2] / z[0];
      if (!(sky.zenith_luminance() > last_zenith && blue_red < last_blue_red)) {
        std::printf("T %.0f, elevation %.0f: zenith %g (previous %g), B/R %g (previous %g)\n", t, e,
                    sky.zenith_luminance(), last_zenith, blue_red, last_blue_red);
        fail();
      }
      last_zenith = sky.zenith_luminance();
      last_blue_red = blue_red;
    }
  }
  for (double t : {2.0, 4.0, 8.0}) {
    double last = 0;
    for (double e : {5.0, 15.0, 30.0, 50.0, 70.0, 90.0}) {
      const double z = make_sky(e, 0, t).zenith_luminance();
      assert_true(z > last);
      last = z;
    }
  }
  // The clear sky is blue at the zenith opposite a high sun.
  const std::array<float, 3> z = make_sky(60, 0, 2.5).radiance({0, 0, 1});
  assert_true(z[2] > z[1] && z[1] > z[0]);
}

void Sun_illuminance_matches_clear_sky_values(void** state) {
  (void)state;
  // Typical clear-sky direct normal illuminance at a high sun is about 100 klx
  // (e.g. the IES Lighting Handbook's clear-day design values; measured 80..110 klx).
  const double zenith_sun = sun_normal_illuminance_lux(90);
  std::printf("sun normal illuminance at elevation 90: %.0f lux; 30: %.0f; 10: %.0f; 2: %.0f; 0: %.0f\n", zenith_sun,
              sun_normal_illuminance_lux(30), sun_normal_illuminance_lux(10), sun_normal_illuminance_lux(2),
              sun_normal_illuminance_lux(0));
  expect_near(zenith_sun, 100000, 15000, "sun at the zenith");
  expect_near(zenith_sun, 128000 * std::exp(-0.21 * kasten_young_air_mass(0)), 1e-6, "the model's formula");
  // Monotone in elevation, 0 below the disc, finite and small at the horizon.
  double last = -1;
  for (int i = -100; i <= 900; ++i) {
    const double v = sun_normal_illuminance_lux(i * 0.1);
    assert_true(std::isfinite(v) && v >= 0 && v >= last);
    last = v;
  }
  assert_true(sun_normal_illuminance_lux(-0.3) == 0);
  assert_true(sun_normal_illuminance_lux(0) > 0 && sun_normal_illuminance_lux(0) < 100);
  // Half of the disc is above the horizon at elevation 0.
  expect_near(sun_normal_illuminance_lux(0), 0.5 * 128000 * std::exp(-0.21 * kasten_young_air_mass(90)), 1e-9,
              "half disc");
  // Closer to the sun: brighter as 1/R^2; higher site: brighter.
  SunIlluminanceParams p;
  p.earth_sun_distance_au = 0.9833;
  expect_near(sun_normal_illuminance_lux(60, p) / sun_normal_illuminance_lux(60), 1 / (0.9833 * 0.9833), 1e-9,
              "1/R^2");
  p = {};
  p.pressure_mbar = 820;
  assert_true(sun_normal_illuminance_lux(30, p) > sun_normal_illuminance_lux(30));
  // Errors name the value.
  p = {};
  p.extinction_coefficient = 0;
  bool threw = false;
  try {
    sun_normal_illuminance_lux(30, p);
  } catch (const std::invalid_argument& e) {
    threw = std::string(e.what()).find("extinction_coefficient = 0") != std::string::npos;
  }
  assert_true(threw);
  threw = false;
  try {
    sun_normal_illuminance_lux(std::nan(""));
  } catch (const std::invalid_argument& e) {
    threw = std::string(e.what()).find("elevation_deg = nan") != std::string::npos;
  }
  assert_true(threw);
}

// Kasten & Young (1989): m(0) = 1, the plane-parallel secant at moderate zenith
// angles, and their tabulated 38.0868 at the horizon (the formula gives 37.92, within
// the formula's stated 0.5%).
void Sun_air_mass_matches_kasten_young(void** state) {
  (void)state;
  expect_near(kasten_young_air_mass(0), 1, 5e-4, "m(0)");
  expect_near(kasten_young_air_mass(60), 2, 0.01, "m(60)");
  expect_near(kasten_young_air_mass(90), 38.0868, 0.005 * 38.0868, "m(90)");
  assert_true(std::isfinite(kasten_young_air_mass(95.9)));
  bool threw = false;
  try {
    kasten_young_air_mass(96);
  } catch (const std::invalid_argument& e) {
    threw = std::string(e.what()).find("zenith_deg = 96") != std::string::npos;
  }
  assert_true(threw);
}

void Sun_as_parallel_light_and_angular_radius(void** state) {
  (void)state;
  SunPositionInput in;
  in.year = 2003, in.month = 6, in.day = 21, in.hour = 13, in.timezone_hours = 1;
  in.latitude = 48.2, in.longitude = 16.37;  // Vienna, summer solstice, 13:00 CET
  const SunPosition pos = compute_sun_position(in);
  const std::array<double, 3> to_sun = sun_frame_to_y_up(pos.direction);
  const double lux = sun_normal_illuminance_lux(pos.elevation);
  const LightParams light = sun_parallel_light(to_sun, lux);
  assert_true(light.type == LightType::kParallel);
  assert_true(check_light(light).empty());
  for (int i = 0; i < 3; ++i) expect_near(light.direction[i], -to_sun[i], 1e-6, "travel direction = -to_sun");
  assert_true(light.direction[1] < 0);  // travelling down, in a Y-up scene
  expect_near(light.intensity, lux, 1e-3 * lux, "intensity in lux");
  std::printf("Vienna 2003-06-21 13:00 CET: elevation %.3f deg, azimuth %.3f deg, sun %.0f lux\n", pos.elevation,
              pos.azimuth, lux);
  // Angular radius: 0.2665 deg at 1 AU (the 0.5330 deg mean diameter), 0.2711 at
  // perihelion (0.9833 AU).
  expect_near(sun_angular_radius_rad() / kDeg, 0.26645, 5e-5, "radius at 1 AU");
  expect_near(sun_angular_radius_rad(0.9833) / kDeg, 0.26645 / 0.9833, 5e-5, "radius at perihelion");
  expect_near(sun_angular_radius_rad(pos.earth_sun_distance_au), kSunAngularRadiusRad / pos.earth_sun_distance_au,
              1e-15, "radius from the position");
  bool threw = false;
  try {
    sun_parallel_light({0, 0, 0}, 1000);
  } catch (const std::invalid_argument& e) {
    threw = std::string(e.what()).find("to_sun = (0, 0, 0)") != std::string::npos;
  }
  assert_true(threw);
}

void Sky_ground_and_horizontal_illuminance(void** state) {
  (void)state;
  for (double t : {2.0, 3.0})
    for (double e : {5.0, 10.0, 30.0, 60.0, 90.0}) {
      const PreethamSky sky = make_sky(e, 0, t, 0.3);
      const double sun_h = sun_normal_illuminance_lux(e) * std::sin(e * kDeg);
      const double want_Y = 0.3 * (sun_h + sky.horizontal_illuminance_lux()) / kPi;
      const double got = rec709_y(sky.ground_radiance());
      // The RGB sky irradiance is integrated from clamped RGB, so its luminance can
      // exceed the integrated Y slightly.
      expect_near(got, want_Y, 0.01 * want_Y, "ground luminance");
      expect_near(sky.luminance({0.3, 0.2, -0.9}), got, 1e-3 * got, "ground luminance via luminance()");
      // Against the IES clear-sky horizontal sky illuminance 0.8 + 15.5 sqrt(sin e) klx
      // (IES Lighting Handbook): the Preetham sky is brighter, measured 1.6x..3.2x for
      // T 2..3 (it is bright towards the horizon); the band [0.5, 3.5] pins that and
      // catches unit errors.
      const double ies = 800 + 15500 * std::sqrt(std::sin(e * kDeg));
      const double ratio = sky.horizontal_illuminance_lux() / ies;
      std::printf("T %.0f, sun elevation %2.0f: sky horizontal %6.0f lux = %.2f x IES clear sky; sun horizontal %6.0f lux\n",
                  t, e, sky.horizontal_illuminance_lux(), ratio, sun_h);
      assert_true(ratio > 0.5 && ratio < 3.5);
    }
  // Black ground by default.
  const std::array<float, 3> g = make_sky(30, 0, 3).radiance({0, 0, -1});
  assert_true(g[0] == 0 && g[1] == 0 && g[2] == 0);
  // A given sun illuminance is used as given.
  SkyParams p;
  p.sun_direction = sun_at(30, 0);
  p.ground_albedo = 0.5;
  p.sun_illuminance_lux = 0;
  const PreethamSky sky(p);
  expect_near(rec709_y(sky.ground_radiance()), 0.5 * sky.horizontal_illuminance_lux() / kPi,
              0.01 * sky.horizontal_illuminance_lux(), "sky-only ground");
}

void Sky_bake_equirect_mapping(void** state) {
  (void)state;
  for (double u : {0.0, 0.1, 0.25, 0.5, 0.77, 0.999})
    for (double v : {0.0001, 0.2, 0.5, 0.8, 0.9999}) {
      const std::array<double, 2> uv = equirect_uv(equirect_direction(u, v));
      expect_near(uv[0], u, 1e-9, "u round trip");
      expect_near(uv[1], v, 1e-9, "v round trip");
    }
  // u = 0 north, 0.25 east; v = 0 zenith, 0.5 horizon.
  const std::array<double, 3> n = equirect_direction(0, 0.5), east = equirect_direction(0.25, 0.5);
  expect_near(n[1], 1, 1e-12, "u = 0 is north");
  expect_near(east[0], 1, 1e-12, "u = 0.25 is east");
  expect_near(equirect_direction(0.3, 0)[2], 1, 1e-12, "v = 0 is the zenith");

  const PreethamSky sky = make_sky(25, 110, 3, 0.2);
  const int w = 128, h = 64;
  const ImageRGBA img = bake_sky_equirect(sky, w, h);
  assert_int_equal(img.width, w);
  assert_int_equal(img.height, h);
  assert_int_equal(img.rgba.size(), std::size_t(w) * h * 4);
  int best_col = -1, best_row = -1;
  double best = -1;
  for (int row = 0; row < h; ++row)
    for (int col = 0; col < w; ++col) {
      const float* t = img.texel(col, row);
      const std::array<float, 3> want = sky.radiance(equirect_direction((col + 0.5) / w, (row + 0.5) / h));
      for (int k = 0; k < 3; ++k) assert_true(t[k] == want[k]);
      assert_true(t[3] == 1.0f);
      const double y = 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2];
      if (row < h / 2 && y > best) best = y, best_col = col, best_row = row;
      if (row >= h / 2)  // the ground: uniform
        for (int k = 0; k < 3; ++k) assert_true(t[k] == sky.ground_radiance()[k]);
    }
  // The brightest sky texel is the one holding the sun (azimuth 110, zenith 65).
  assert_int_equal(best_col, int(110.0 / 360 * w));
  assert_int_equal(best_row, int(65.0 / 180 * h));
  bool threw = false;
  try {
    bake_sky_equirect(sky, 0, 10);
  } catch (const std::invalid_argument& e) {
    threw = std::string(e.what()).find("width = 0") != std::string::npos;
  }
  assert_true(threw);
}

void expect_sky_rejected(const SkyParams& p, const char* needle) {
  const std::string message = check_sky_params(p);
  if (message.find(needle) == std::string::npos) {
    std::printf("expected a message containing \"%s\", got \"%s\"\n", needle, message.c_str());
    fail();
  }
  bool threw = false;
  try {
    PreethamSky sky(p);
  } catch (const std::invalid_argument& e) {
    threw = message == e.what();
  }
  assert_true(threw);
}

void Sky_invalid_parameters_are_rejected_with_the_value(void** state) {
  (void)state;
  SkyParams ok;
  ok.sun_direction = sun_at(30, 0);
  assert_true(check_sky_params(ok).empty());
  SkyParams p = ok;
  p.turbidity = 1.0;
  expect_sky_rejected(p, "turbidity = 1 must be in [1.7, 10]");
  p.turbidity = 11;
  expect_sky_rejected(p, "turbidity = 11");
  p.turbidity = std::nan("");
  expect_sky_rejected(p, "turbidity = nan");
  p = ok;
  p.sun_direction = sun_at(-5, 0);
  expect_sky_rejected(p, "below the horizon (elevation -5");
  p.sun_direction = {0, 0, 0};
  expect_sky_rejected(p, "sun_direction = (0, 0, 0)");
  p.sun_direction = {0, std::nan(""), 1};
  expect_sky_rejected(p, "sun_direction = (0, nan, 1)");
  p = ok;
  p.ground_albedo = 1.5;
  expect_sky_rejected(p, "ground_albedo = 1.5");
  p = ok;
  p.sun_illuminance_lux = -1;
  expect_sky_rejected(p, "sun_illuminance_lux = -1");
}

// ---------------------------------------------------------------------------
// Mitsuba 3's Hosek-Wilkie sky renders (sun off), 64 x 32, RGB cases. These files are
// sampled at texel CENTRES: texel (column j, row i) looks at zenith angle
// (i + 0.5) pi / 32 and azimuth (j + 0.5) 2 pi / 64, eastward from north (rows 16..31,
// below the horizon, are 0). That is not the grid SOURCES.md 5c describes (theta =
// i pi / 31, phi = 2 pi j / 63, from the current test_sunsky.py): under that grid row
// 0 would be the zenith and constant, but it varies by 38% with the column, and
// column 63 differs from column 0; with texel centres, the circumsolar peak of every
// image lands on the computed sun azimuth to 0.01 texel. Mitsuba's sunsky frame maps
// a compass azimuth A to (-cos A, -sin A) for both the sun and the viewing direction,
// so columns are compass azimuths. The RGB cases use the plugin's default place and
// date: Tokyo (35.6894 N, 139.6917 E, UTC+9), 2010-07-10 (Mitsuba's PSA, no
// refraction: compared here with the SPA at pressure 0).
//
// Hosek-Wilkie and Preetham are different fits (Hosek-Wilkie is fitted to path-traced
// skies; the two differ most for a low sun and high turbidity, where Hosek-Wilkie has
// a much stronger circumsolar peak), and Mitsuba's RGB values are not in cd/m^2, so
// only qualitative, normalized features are compared:
//   1. azimuth: in the near-zenith ring, the sun's ring and the horizon ring, the
//      brightest column (parabolic sub-texel peak) of the reference AND of the Preetham
//      sky at the same directions is the computed sun azimuth within 0.1 texel
//      (0.56 deg): checks the SPA, the frame and the azimuth convention together;
//   2. elevation: in the sun's column, the local luminance maximum nearest the sun
//      is within one texel of it (both images);
//   3. pattern: luminance divided by its solid-angle mean over the sky; the median of
//      |ln(ours / reference)| over the sky texels is below a loose per-case bound
//      (measured 0.16, 0.26, 0.43; bounds 0.25, 0.35, 0.55), and ln luminance is
//      positively correlated (measured 0.93, 0.68, 0.62; bound 0.5);
//   4. colour: both skies are blue at the zenith (B > R); at a low sun both turn red
//      towards the sun at the horizon (B/R < 0.3).

std::string sky_data_dir() { return coray_test_data_path("sky/mitsuba_sky_renders"); }

// Parabolic sub-texel position of the peak at column `best` of a periodic row.
double sub_texel_peak(const std::vector<double>& row, int best) {
  const int n = int(row.size());
  const double ym = row[(best + n - 1) % n], y0 = row[best], yp = row[(best + 1) % n];
  return best + 0.5 * (ym - yp) / (ym - 2 * y0 + yp);
}

void Sky_qualitatively_matches_mitsuba_hosek_wilkie_renders(void** state) {
  (void)state;
  const std::string dir = sky_data_dir();
  struct Case {
    const char* file;
    int hour, minute;
    double turbidity, max_median_log_error;
    bool low_sun;
  };
  const Case cases[] = {
      {"sky_rgb_hour9.50_t2.000_a0.200.exr", 9, 30, 2.0, 0.25, false},
      {"sky_rgb_hour12.25_t5.200_a0.000.exr", 12, 15, 5.2, 0.35, false},
      {"sky_rgb_hour18.30_t9.800_a0.500.exr", 18, 18, 9.8, 0.55, true},
  };
  constexpr int kW = 64, kH = 32;
  constexpr double kTexelDeg = 180.0 / kH;  // 5.625 degrees both ways
  for (const Case& c : cases) {
    const ImageRGBA ref = read_image(dir + "/" + c.file);
    assert_int_equal(ref.width, kW);
    assert_int_equal(ref.height, kH);
    SunPositionInput in;
    in.year = 2010, in.month = 7, in.day = 10, in.hour = c.hour, in.minute = c.minute;
    in.timezone_hours = 9, in.latitude = 35.6894, in.longitude = 139.6917;
    in.pressure_mbar = 0;
    const SunPosition pos = compute_sun_position(in);
    SkyParams sp;
    sp.sun_direction = pos.direction;
    sp.turbidity = c.turbidity;
    const PreethamSky sky(sp);

    // Luminance of both over the sky rows; rows 16.. are below the horizon.
    std::vector<std::vector<double>> ref_y(kH / 2, std::vector<double>(kW)), our_y = ref_y;
    std::vector<std::vector<std::array<double, 2>>> blue_red(kH / 2, std::vector<std::array<double, 2>>(kW));
    double ref_mean = 0, our_mean = 0, weight = 0;
    for (int row = 0; row < kH / 2; ++row)
      for (int col = 0; col < kW; ++col) {
        const float* t = ref.texel(col, row);
        const std::array<double, 3> d = sun_frame_direction((row + 0.5) * kTexelDeg, (col + 0.5) * kTexelDeg);
        const std::array<float, 3> rgb = sky.radiance(d);
        ref_y[row][col] = 0.2126 * t[0] + 0.7152 * t[1] + 0.0722 * t[2];
        our_y[row][col] = sky.luminance(d);
        blue_red[row][col] = {t[2] / t[0], rgb[2] / rgb[0]};
        const double w = std::sin((row + 0.5) * kTexelDeg * kDeg);
        ref_mean += w * ref_y[row][col];
        our_mean += w * our_y[row][col];
        weight += w;
      }
    for (int row = kH / 2; row < kH; ++row)
      for (int col = 0; col < kW; ++col) assert_true(ref.texel(col, row)[1] == 0.0f);
    ref_mean /= weight;
    our_mean /= weight;

    // 1. Azimuth of the brightest column in three rings.
    const double sun_row = pos.zenith / kTexelDeg - 0.5, sun_col = pos.azimuth / kTexelDeg - 0.5;
    const int rings[3] = {0, std::clamp(int(std::lround(sun_row)), 0, kH / 2 - 1), kH / 2 - 1};
    for (int ring : rings)
      for (const std::vector<std::vector<double>>* image : {&ref_y, &our_y}) {
        const std::vector<double>& r = (*image)[ring];
        const int best = int(std::max_element(r.begin(), r.end()) - r.begin());
        double peak = sub_texel_peak(r, best), d = std::fabs(peak - sun_col);
        d = std::min(d, kW - d);
        if (!(d <= 0.1)) {
          std::printf("%s ring %d: %s peak at column %.3f, sun at %.3f\n", c.file, ring,
                      image == &ref_y ? "reference" : "Preetham", peak, sun_col);
          fail();
        }
      }
    // 2. Elevation of the circumsolar peak: the local maximum along the sun's column
    //    nearest the sun (the horizon band can be brighter still).
    const int sc = int(std::lround(sun_col)) % kW;
    auto peak_row_near_sun = [&](const std::vector<std::vector<double>>& y) {
      int best = -1;
      for (int row = 1; row + 1 < kH / 2; ++row)
        if (y[row][sc] > y[row - 1][sc] && y[row][sc] > y[row + 1][sc] &&
            (best < 0 || std::fabs(row - sun_row) < std::fabs(best - sun_row)))
          best = row;
      return best;
    };
    const int ref_peak_row = peak_row_near_sun(ref_y), our_peak_row = peak_row_near_sun(our_y);
    assert_true(std::fabs(ref_peak_row - sun_row) <= 1.0 && std::fabs(our_peak_row - sun_row) <= 1.0);

    // 3. Normalized pattern.
    std::vector<double> log_errors;
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int row = 0; row < kH / 2; ++row)
      for (int col = 0; col < kW; ++col) {
        const double a = std::log(our_y[row][col] / our_mean), b = std::log(ref_y[row][col] / ref_mean);
        log_errors.push_back(std::fabs(a - b));
        sx += a, sy += b, sxx += a * a, syy += b * b, sxy += a * b;
      }
    const double n = double(log_errors.size());
    const double correlation = (sxy - sx * sy / n) / std::sqrt((sxx - sx * sx / n) * (syy - sy * sy / n));
    std::sort(log_errors.begin(), log_errors.end());
    const double median = log_errors[log_errors.size() / 2];
    std::printf("%s: sun zenith %.2f azimuth %.2f (texel row %.2f col %.2f); circumsolar peak row ref %d ours %d; "
                "|ln ratio| median %.3f 90%% %.3f; ln correlation %.3f; zenith B/R ref %.2f ours %.2f\n",
                c.file, pos.zenith, pos.azimuth, sun_row, sun_col, ref_peak_row, our_peak_row, median,
                log_errors[log_errors.size() * 9 / 10], correlation, blue_red[0][sc][0], blue_red[0][sc][1]);
    assert_true(median <= c.max_median_log_error);
    assert_true(correlation >= 0.5);

    // 4. Colour.
    for (int col = 0; col < kW; ++col) assert_true(blue_red[0][col][0] > 1 && blue_red[0][col][1] > 1);
    if (c.low_sun) assert_true(blue_red[kH / 2 - 1][sc][0] < 0.3 && blue_red[kH / 2 - 1][sc][1] < 0.3);
  }
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(Sky_zenith_matches_preetham_formulas),
      cmocka_unit_test(Sky_symmetric_about_the_sun_vertical_plane),
      cmocka_unit_test(Sky_radiance_finite_and_non_negative_everywhere),
      cmocka_unit_test(Sky_darkens_monotonically_away_from_the_sun),
      cmocka_unit_test(Sky_turbidity_dependence_follows_the_paper),
      cmocka_unit_test(Sun_illuminance_matches_clear_sky_values),
      cmocka_unit_test(Sun_air_mass_matches_kasten_young),
      cmocka_unit_test(Sun_as_parallel_light_and_angular_radius),
      cmocka_unit_test(Sky_ground_and_horizontal_illuminance),
      cmocka_unit_test(Sky_bake_equirect_mapping),
      cmocka_unit_test(Sky_invalid_parameters_are_rejected_with_the_value),
      cmocka_unit_test(Sky_qualitatively_matches_mitsuba_hosek_wilkie_renders),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
