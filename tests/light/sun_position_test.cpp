// Sun position (NREL SPA): the published SPA example (Reda & Andreas 2004, and the
// expected output of NREL's spa_tester.c, tests/data/SOURCES.md section 5a), the
// Julian day table and the nutation, sidereal time and apparent-sun examples of
// Meeus, "Astronomical Algorithms" (2nd ed., 1998), on which the SPA is built, an
// independent cross-check against the PSA algorithm (Blanco-Muriel et al., Solar
// Energy 70(5):431, 2001, stated accuracy 0.5 arcmin for 1999-2015) over random
// places and times, the frame conventions, and invalid inputs rejected with messages
// that name the value.
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "light/sun_position.h"

// CMocka last: its macros (fail, ...) clash with standard headers.
#include "test_util.h"

using namespace coray;

namespace {

constexpr double kPi = 3.14159265358979323846;

void expect_near(double got, double want, double tol, const char* what) {
  if (!(std::fabs(got - want) <= tol)) {
    std::printf("%s: got %.10f, want %.10f (tolerance %.3g, diff %.3g)\n", what, got, want, tol, got - want);
    fail();
  }
}

SunPositionInput spa_example() {
  SunPositionInput in;
  in.year = 2003;
  in.month = 10;
  in.day = 17;
  in.hour = 12;
  in.minute = 30;
  in.second = 30;
  in.timezone_hours = -7;
  in.delta_ut1_s = 0;
  in.delta_t_s = 67;
  in.longitude = -105.1786;
  in.latitude = 39.742476;
  in.elevation_m = 1830.14;
  in.pressure_mbar = 820;
  in.temperature_c = 11;
  in.atmospheric_refraction_deg = 0.5667;
  return in;
}

// The SPA paper's example; expected values as printed by NREL's spa_tester.c (their
// last printed digit bounds the tolerance of each intermediate value).
void SunPosition_spa_example_matches_published_values(void** state) {
  (void)state;
  const SunPosition p = compute_sun_position(spa_example());
  std::printf("SPA example: zenith %.7f (published 50.111622, diff %.2e), azimuth %.7f (published 194.340241, diff %.2e)\n",
              p.zenith, p.zenith - 50.111622, p.azimuth, p.azimuth - 194.340241);
  expect_near(p.julian_day, 2452930.312847, 5e-7, "julian day");
  const spa::HeliocentricPosition earth =
      spa::earth_heliocentric((p.julian_ephemeris_day - 2451545.0) / 365250.0);
  expect_near(earth.longitude, 24.01826, 5e-6, "L");
  expect_near(earth.latitude, -1.011219e-4, 5e-10, "B");
  expect_near(earth.radius_au, 0.996542, 5e-7, "R");
  const spa::Nutation nut = spa::nutation_and_obliquity((p.julian_ephemeris_day - 2451545.0) / 36525.0);
  expect_near(nut.delta_psi, -3.998404e-3, 5e-10, "delta psi");
  expect_near(nut.delta_epsilon, 1.666568e-3, 5e-10, "delta epsilon");
  expect_near(nut.true_obliquity, 23.440465, 5e-7, "epsilon");
  expect_near(p.hour_angle, 11.105902, 5e-7, "H");
  // The algorithm's stated accuracy...
  expect_near(p.zenith, 50.111622, 0.0003, "zenith (stated accuracy)");
  expect_near(p.azimuth, 194.340241, 0.0003, "azimuth (stated accuracy)");
  // ...and agreement with the reference implementation to its printed digits.
  expect_near(p.zenith, 50.111622, 1e-6, "zenith (reference output)");
  expect_near(p.azimuth, 194.340241, 1e-6, "azimuth (reference output)");
  expect_near(p.elevation, 90 - p.zenith, 1e-12, "elevation");
  // Refraction at 820 mbar, 11 C lifts the sun by about 0.016 degrees here.
  assert_true(p.zenith_geometric - p.zenith > 0.01 && p.zenith_geometric - p.zenith < 0.02);
}

// Meeus, Astronomical Algorithms, Table 7.A and Examples 7.a/7.b (the SPA paper's
// Table A4.1 repeats the table): Julian days of calendar dates, Julian calendar
// before 1582-10-15, astronomical year numbering.
void SunPosition_julian_day_matches_meeus_table(void** state) {
  (void)state;
  struct Case {
    int y, m, d, h, min;
    double s, jd;
  };
  const Case cases[] = {
      {2000, 1, 1, 12, 0, 0, 2451545.0},   {1999, 1, 1, 0, 0, 0, 2451179.5},
      {1987, 1, 27, 0, 0, 0, 2446822.5},   {1987, 6, 19, 12, 0, 0, 2446966.0},
      {1988, 1, 27, 0, 0, 0, 2447187.5},   {1988, 6, 19, 12, 0, 0, 2447332.0},
      {1900, 1, 1, 0, 0, 0, 2415020.5},    {1600, 1, 1, 0, 0, 0, 2305447.5},
      {1600, 12, 31, 0, 0, 0, 2305812.5},  {837, 4, 10, 7, 12, 0, 2026871.8},
      {-123, 12, 31, 0, 0, 0, 1676496.5},  {-122, 1, 1, 0, 0, 0, 1676497.5},
      {-1000, 7, 12, 12, 0, 0, 1356001.0}, {-1000, 2, 29, 0, 0, 0, 1355866.5},
      {-1001, 8, 17, 21, 36, 0, 1355671.4}, {-4712, 1, 1, 12, 0, 0, 0.0},
      {1957, 10, 4, 19, 26, 24, 2436116.31}, {333, 1, 27, 12, 0, 0, 1842713.0},
  };
  for (const Case& c : cases) {
    const double jd = spa::julian_day(c.y, c.m, c.d, c.h, c.min, c.s, 0.0);
    char what[64];
    std::snprintf(what, sizeof what, "JD of %d-%02d-%02d %02d:%02d", c.y, c.m, c.d, c.h, c.min);
    expect_near(jd, c.jd, 1e-6, what);
  }
  // Time zone and delta-UT1 shift the instant.
  expect_near(spa::julian_day(2000, 1, 1, 5, 0, 0, -7.0), 2451545.0, 1e-9, "JD with time zone -7");
  expect_near(spa::julian_day(2000, 1, 1, 12, 0, 0, 0.0, 0.5), 2451545.0 + 0.5 / 86400, 1e-9, "JD with delta UT1");
}

// Meeus Example 22.a: 1987 April 10, 0h TD (JDE 2446895.5): nutation in longitude
// -3.788", in obliquity +9.443", true obliquity 23 deg 26' 36.850".
void SunPosition_nutation_matches_meeus_example_22a(void** state) {
  (void)state;
  const spa::Nutation n = spa::nutation_and_obliquity((2446895.5 - 2451545.0) / 36525.0);
  expect_near(n.delta_psi * 3600, -3.788, 0.002, "delta psi (arcsec)");
  expect_near(n.delta_epsilon * 3600, 9.443, 0.002, "delta epsilon (arcsec)");
  expect_near(n.true_obliquity, 23 + 26 / 60.0 + 36.850 / 3600.0, 0.01 / 3600, "true obliquity");
}

// Meeus Examples 12.a and 12.b: mean sidereal time at Greenwich on 1987 April 10 at
// 0h UT (13h10m46.3668s) and at 19h21m00s UT (8h34m57.0896s).
void SunPosition_sidereal_time_matches_meeus_examples_12(void** state) {
  (void)state;
  const double a = spa::greenwich_mean_sidereal_time(2446895.5);
  expect_near(a, (13 + 10 / 60.0 + 46.3668 / 3600.0) * 15, 1e-5, "mean sidereal time 0h UT");
  const double b = spa::greenwich_mean_sidereal_time(spa::julian_day(1987, 4, 10, 19, 21, 0, 0));
  expect_near(b, (8 + 34 / 60.0 + 57.0896 / 3600.0) * 15, 1e-5, "mean sidereal time 19h21m UT");
}

// Meeus Example 25.b (the sun with the full VSOP87 theory): 1992 October 13.0 TD,
// apparent right ascension 13h13m30.749s, declination -7 deg 47' 01.74", R =
// 0.99760775 AU. The SPA uses a truncated VSOP87 and omits Meeus's FK5 correction
// (0.09"), so agreement is expected to the SPA's accuracy, 0.0003 degrees.
void SunPosition_apparent_sun_matches_meeus_example_25b(void** state) {
  (void)state;
  SunPositionInput in;
  in.year = 1992;
  in.month = 10;
  in.day = 13;
  in.hour = 0;
  in.delta_t_s = 0;  // the example's time is already dynamical time
  const SunPosition p = compute_sun_position(in);
  const double ra = (13 + 13 / 60.0 + 30.749 / 3600.0) * 15;
  const double dec = -(7 + 47 / 60.0 + 1.74 / 3600.0);
  std::printf("Meeus 25.b: RA diff %.2e deg, dec diff %.2e deg, R diff %.2e AU\n", p.right_ascension - ra,
              p.declination - dec, p.earth_sun_distance_au - 0.99760775);
  expect_near(p.right_ascension, ra, 0.0003, "apparent right ascension");
  expect_near(p.declination, dec, 0.0003, "apparent declination");
  expect_near(p.earth_sun_distance_au, 0.99760775, 2e-7, "R");
}

// The PSA (Blanco-Muriel et al. 2001), written here from the paper: UT input, no
// refraction, parallax on the zenith. Returns the unit direction in the sun frame.
std::array<double, 3> psa_direction(int year, int month, int day, double ut_hours, double lat, double lon) {
  const long aux1 = (month - 14) / 12;
  const long aux2 = (1461L * (year + 4800 + aux1)) / 4 + (367L * (month - 2 - 12 * aux1)) / 12 -
                    (3L * ((year + 4900 + aux1) / 100)) / 4 + day - 32075;
  const double n = double(aux2) - 0.5 + ut_hours / 24.0 - 2451545.0;
  const double omega = 2.1429 - 0.0010394594 * n;
  const double mean_longitude = 4.8950630 + 0.017202791698 * n;
  const double anomaly = 6.2400600 + 0.0172019699 * n;
  const double ecl_longitude = mean_longitude + 0.03341607 * std::sin(anomaly) + 0.00034894 * std::sin(2 * anomaly) -
                               0.0001134 - 0.0000203 * std::sin(omega);
  const double obliquity = 0.4090928 - 6.2140e-9 * n + 0.0000396 * std::cos(omega);
  double ra = std::atan2(std::cos(obliquity) * std::sin(ecl_longitude), std::cos(ecl_longitude));
  if (ra < 0) ra += 2 * kPi;
  const double dec = std::asin(std::sin(obliquity) * std::sin(ecl_longitude));
  const double gmst = 6.6974243242 + 0.0657098283 * n + ut_hours;
  const double lmst = (gmst * 15 + lon) * kPi / 180;
  const double phi = lat * kPi / 180;
  const double hour_angle = lmst - ra;
  double zenith = std::acos(std::cos(phi) * std::cos(hour_angle) * std::cos(dec) + std::sin(dec) * std::sin(phi));
  const double azimuth = std::atan2(-std::sin(hour_angle), std::tan(dec) * std::cos(phi) - std::sin(phi) * std::cos(hour_angle));
  zenith += (6371.01 / 149597890.0) * std::sin(zenith);
  return {std::sin(zenith) * std::sin(azimuth), std::sin(zenith) * std::cos(azimuth), std::cos(zenith)};
}

// An independent algorithm over 3000 random places and instants in 1999..2015: the
// two must agree within PSA's stated 0.5 arcmin (0.0083 deg) plus SPA's 0.0003 deg.
void SunPosition_agrees_with_psa_over_its_validity_range(void** state) {
  (void)state;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double worst = 0;
  for (int i = 0; i < 3000; ++i) {
    SunPositionInput in;
    in.year = 1999 + int(uni(rng) * 17);  // 1999..2015
    in.month = 1 + int(uni(rng) * 12);
    in.day = 1 + int(uni(rng) * 28);
    in.hour = int(uni(rng) * 24);
    in.minute = int(uni(rng) * 60);
    in.second = std::floor(uni(rng) * 60);
    in.timezone_hours = 0;
    in.latitude = -89.9 + 179.8 * uni(rng);
    in.longitude = -180 + 360 * uni(rng);
    in.pressure_mbar = 0;  // geometric, as PSA
    const SunPosition p = compute_sun_position(in);
    const std::array<double, 3> q =
        psa_direction(in.year, in.month, in.day, in.hour + in.minute / 60.0 + in.second / 3600.0, in.latitude,
                      in.longitude);
    const double c = p.direction[0] * q[0] + p.direction[1] * q[1] + p.direction[2] * q[2];
    const double angle = std::acos(std::fmin(1.0, c)) * 180 / kPi;
    if (angle > worst) worst = angle;
  }
  std::printf("SPA vs PSA: largest angle between sun directions over 3000 cases %.5f deg\n", worst);
  assert_true(worst <= 0.0083 + 0.0003);
}

void SunPosition_frame_and_azimuth_conventions(void** state) {
  (void)state;
  // The SPA example: azimuth 194 deg (a little west of south): x (east) < 0, y (north) < 0.
  const SunPosition p = compute_sun_position(spa_example());
  const std::array<double, 3> d = sun_frame_direction(p.zenith, p.azimuth);
  for (int i = 0; i < 3; ++i) expect_near(p.direction[i], d[i], 1e-12, "direction = sun_frame_direction");
  expect_near(p.direction[2], std::cos(p.zenith * kPi / 180), 1e-12, "z = cos(zenith)");
  expect_near(p.direction[0] * p.direction[0] + p.direction[1] * p.direction[1] + p.direction[2] * p.direction[2], 1,
              1e-12, "unit length");
  assert_true(p.direction[0] < 0 && p.direction[1] < 0 && p.direction[2] > 0);

  // Denver, morning: south-east; afternoon: south-west (azimuth eastward from north).
  SunPositionInput in = spa_example();
  in.hour = 9;
  in.minute = 0;
  const SunPosition morning = compute_sun_position(in);
  assert_true(morning.azimuth > 90 && morning.azimuth < 180 && morning.direction[0] > 0);
  in.hour = 15;
  const SunPosition afternoon = compute_sun_position(in);
  assert_true(afternoon.azimuth > 180 && afternoon.azimuth < 270 && afternoon.direction[0] < 0);

  // Sydney at local noon in June: the sun is in the north, low (winter).
  SunPositionInput syd;
  syd.year = 2003;
  syd.month = 6;
  syd.day = 21;
  syd.hour = 12;
  syd.timezone_hours = 10;
  syd.latitude = -33.87;
  syd.longitude = 151.21;
  const SunPosition s = compute_sun_position(syd);
  assert_true(std::cos(s.azimuth * kPi / 180) > 0.99);
  expect_near(s.elevation, 90 - 33.87 - 23.44, 0.5, "Sydney winter noon elevation");

  // Scene axes. Z up: identity by default; Y up: east +X, up +Y, north -Z.
  const std::array<double, 3> east{1, 0, 0}, north{0, 1, 0}, up{0, 0, 1};
  const std::array<double, 3> zy_e = sun_frame_to_y_up(east), zy_n = sun_frame_to_y_up(north),
                              zy_u = sun_frame_to_y_up(up);
  const std::array<double, 3> want_e{1, 0, 0}, want_n{0, 0, -1}, want_u{0, 1, 0};
  for (int i = 0; i < 3; ++i) {
    expect_near(zy_e[i], want_e[i], 1e-12, "Y up: east");
    expect_near(zy_n[i], want_n[i], 1e-12, "Y up: north");
    expect_near(zy_u[i], want_u[i], 1e-12, "Y up: up");
    expect_near(sun_frame_to_z_up(p.direction)[i], p.direction[i], 1e-12, "Z up: identity");
  }
  // North rotated 90 degrees counter-clockwise (seen from above) points to -X.
  expect_near(sun_frame_to_z_up(north, 90)[0], -1, 1e-12, "Z up, north rotated");
  expect_near(sun_frame_to_y_up(north, 90)[0], -1, 1e-12, "Y up, north rotated");
  // Right-handed: the mapped frame keeps east x north = up.
  const std::array<double, 3> r = sun_frame_to_scene(p.direction, {0, 1, 0}, {0, 0, -1});
  expect_near(r[1], p.direction[2], 1e-12, "generic mapping keeps the height");
  bool threw = false;
  try {
    sun_frame_to_scene(p.direction, {0, 1, 0}, {0, 0.6, 0.8});
  } catch (const std::invalid_argument& e) {
    threw = std::string(e.what()).find("scene_north") != std::string::npos;
  }
  assert_true(threw);
}

void SunPosition_delta_t_estimate_and_insensitivity(void** state) {
  (void)state;
  // Observed delta-T: 63.8 s at 2000.0, 64.5 s in 2003, 69.2 s in 2020 (IERS).
  expect_near(estimate_delta_t_seconds(2000, 1), 63.8, 0.5, "delta T 2000");
  expect_near(estimate_delta_t_seconds(2003, 10), 64.5, 1.0, "delta T 2003");
  expect_near(estimate_delta_t_seconds(2020, 1), 69.4, 2.5, "delta T 2020");
  // The SPA example with the estimate instead of the given 67 s: well within accuracy.
  SunPositionInput in = spa_example();
  in.delta_t_s = std::nan("");
  const SunPosition p = compute_sun_position(in);
  expect_near(p.zenith, 50.111622, 0.0003, "zenith with estimated delta T");
  expect_near(p.azimuth, 194.340241, 0.0003, "azimuth with estimated delta T");
  assert_true(std::fabs(p.delta_t_s - 64.6) < 1.5);
}

void SunPosition_refraction_can_be_turned_off(void** state) {
  (void)state;
  SunPositionInput in = spa_example();
  in.pressure_mbar = 0;
  const SunPosition p = compute_sun_position(in);
  expect_near(p.zenith, p.zenith_geometric, 0, "no refraction at pressure 0");
  // Below the horizon by more than sun radius + refraction: no refraction either.
  in = spa_example();
  in.hour = 2;
  const SunPosition night = compute_sun_position(in);
  assert_true(night.elevation < -1);
  expect_near(night.zenith, night.zenith_geometric, 0, "no refraction at night");
  assert_true(night.direction[2] < 0);
}

void expect_rejected(const SunPositionInput& in, const char* needle) {
  const std::string message = check_sun_position_input(in);
  if (message.find(needle) == std::string::npos) {
    std::printf("expected a message containing \"%s\", got \"%s\"\n", needle, message.c_str());
    fail();
  }
  bool threw = false;
  try {
    compute_sun_position(in);
  } catch (const std::invalid_argument& e) {
    threw = message == e.what();
  }
  assert_true(threw);
}

void SunPosition_invalid_inputs_are_rejected_with_the_value(void** state) {
  (void)state;
  const SunPositionInput ok = spa_example();
  assert_true(check_sun_position_input(ok).empty());
  SunPositionInput in = ok;
  in.latitude = 91;
  expect_rejected(in, "latitude = 91 must be in [-90, 90]");
  in = ok;
  in.latitude = std::nan("");
  expect_rejected(in, "latitude = nan");
  in = ok;
  in.longitude = -180.5;
  expect_rejected(in, "longitude = -180.5");
  in = ok;
  in.month = 13;
  expect_rejected(in, "month = 13");
  in = ok;
  in.month = 4;
  in.day = 31;
  expect_rejected(in, "day = 31 must be in [1, 30]");
  in = ok;
  in.month = 2;
  in.day = 29;  // 2003 is not a leap year
  expect_rejected(in, "day = 29 must be in [1, 28]");
  in.year = 1900;  // Gregorian: not a leap year
  expect_rejected(in, "day = 29");
  in.year = 2000;
  assert_true(check_sun_position_input(in).empty());
  in.year = 1500;  // Julian calendar: a leap year
  assert_true(check_sun_position_input(in).empty());
  in = ok;
  in.year = 1582;
  in.month = 10;
  in.day = 10;
  expect_rejected(in, "1582-10-05..14 do not exist");
  in = ok;
  in.year = 6001;
  expect_rejected(in, "year = 6001");
  in = ok;
  in.hour = 25;
  expect_rejected(in, "hour = 25");
  in = ok;
  in.hour = 24;
  expect_rejected(in, "hour = 24 is allowed only as 24:00:00");
  in = ok;
  in.second = 60;
  expect_rejected(in, "second = 60");
  in = ok;
  in.second = std::numeric_limits<double>::infinity();
  expect_rejected(in, "second = inf");
  in = ok;
  in.timezone_hours = 19;
  expect_rejected(in, "timezone_hours = 19");
  in = ok;
  in.pressure_mbar = -1;
  expect_rejected(in, "pressure_mbar = -1");
  in = ok;
  in.temperature_c = -300;
  expect_rejected(in, "temperature_c = -300");
  in = ok;
  in.delta_t_s = 9000;
  expect_rejected(in, "delta_t_s = 9000");
  in = ok;
  in.delta_ut1_s = 1;
  expect_rejected(in, "delta_ut1_s = 1");
  in = ok;
  in.elevation_m = std::nan("");
  expect_rejected(in, "elevation_m = nan");
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(SunPosition_spa_example_matches_published_values),
      cmocka_unit_test(SunPosition_julian_day_matches_meeus_table),
      cmocka_unit_test(SunPosition_nutation_matches_meeus_example_22a),
      cmocka_unit_test(SunPosition_sidereal_time_matches_meeus_examples_12),
      cmocka_unit_test(SunPosition_apparent_sun_matches_meeus_example_25b),
      cmocka_unit_test(SunPosition_agrees_with_psa_over_its_validity_range),
      cmocka_unit_test(SunPosition_frame_and_azimuth_conventions),
      cmocka_unit_test(SunPosition_delta_t_estimate_and_insensitivity),
      cmocka_unit_test(SunPosition_refraction_can_be_turned_off),
      cmocka_unit_test(SunPosition_invalid_inputs_are_rejected_with_the_value),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
