#include "light/sun_position.h"
#include "math/constants.h"
#include "math/number_text.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace coray {
namespace {

constexpr double kDegPerRad = 180.0 / kPi;
constexpr double kSunRadiusDeg = 0.26667;  // the SPA's apparent solar radius

double deg(double rad) { return rad * kDegPerRad; }
double rad(double deg) { return deg * kRadPerDeg; }

// x mod 360 into [0, 360).
double limit_degrees(double x) {
  double r = std::fmod(x, 360.0);
  if (r < 0) r += 360.0;
  if (r >= 360.0) r -= 360.0;  // fmod of a tiny negative number + 360 can round to 360
  return r;
}

// Shortest text that reads back as the same double ("91", "nan", "1e+300").
// ---------------------------------------------------------------------------
// Periodic terms, Reda & Andreas (2004) Table A4.2: each row (A, B, C) contributes
// A cos(B + C * JME). Units: 1e-8 rad (L, B) and 1e-8 AU (R).

struct PeriodicTerm {
  double a, b, c;
};

constexpr PeriodicTerm kL0[] = {
    {175347046.0, 0, 0}, {3341656.0, 4.6692568, 6283.07585}, {34894.0, 4.6261, 12566.1517},
    {3497.0, 2.7441, 5753.3849}, {3418.0, 2.8289, 3.5231}, {3136.0, 3.6277, 77713.7715},
    {2676.0, 4.4181, 7860.4194}, {2343.0, 6.1352, 3930.2097}, {1324.0, 0.7425, 11506.7698},
    {1273.0, 2.0371, 529.691}, {1199.0, 1.1096, 1577.3435}, {990.0, 5.233, 5884.927},
    {902.0, 2.045, 26.298}, {857.0, 3.508, 398.149}, {780.0, 1.179, 5223.694},
    {753.0, 2.533, 5507.553}, {505.0, 4.583, 18849.228}, {492.0, 4.205, 775.523},
    {357.0, 2.92, 0.067}, {317.0, 5.849, 11790.629}, {284.0, 1.899, 796.298},
    {271.0, 0.315, 10977.079}, {243.0, 0.345, 5486.778}, {206.0, 4.806, 2544.314},
    {205.0, 1.869, 5573.143}, {202.0, 2.458, 6069.777}, {156.0, 0.833, 213.299},
    {132.0, 3.411, 2942.463}, {126.0, 1.083, 20.775}, {115.0, 0.645, 0.98},
    {103.0, 0.636, 4694.003}, {102.0, 0.976, 15720.839}, {102.0, 4.267, 7.114},
    {99.0, 6.21, 2146.17}, {98.0, 0.68, 155.42}, {86.0, 5.98, 161000.69},
    {85.0, 1.3, 6275.96}, {85.0, 3.67, 71430.7}, {80.0, 1.81, 17260.15},
    {79.0, 3.04, 12036.46}, {75.0, 1.76, 5088.63}, {74.0, 3.5, 3154.69},
    {74.0, 4.68, 801.82}, {70.0, 0.83, 9437.76}, {62.0, 3.98, 8827.39},
    {61.0, 1.82, 7084.9}, {57.0, 2.78, 6286.6}, {56.0, 4.39, 14143.5},
    {56.0, 3.47, 6279.55}, {52.0, 0.19, 12139.55}, {52.0, 1.33, 1748.02},
    {51.0, 0.28, 5856.48}, {49.0, 0.49, 1194.45}, {41.0, 5.37, 8429.24},
    {41.0, 2.4, 19651.05}, {39.0, 6.17, 10447.39}, {37.0, 6.04, 10213.29},
    {37.0, 2.57, 1059.38}, {36.0, 1.71, 2352.87}, {36.0, 1.78, 6812.77},
    {33.0, 0.59, 17789.85}, {30.0, 0.44, 83996.85}, {30.0, 2.74, 1349.87},
    {25.0, 3.16, 4690.48}};
constexpr PeriodicTerm kL1[] = {
    {628331966747.0, 0, 0}, {206059.0, 2.678235, 6283.07585}, {4303.0, 2.6351, 12566.1517},
    {425.0, 1.59, 3.523}, {119.0, 5.796, 26.298}, {109.0, 2.966, 1577.344},
    {93.0, 2.59, 18849.23}, {72.0, 1.14, 529.69}, {68.0, 1.87, 398.15},
    {67.0, 4.41, 5507.55}, {59.0, 2.89, 5223.69}, {56.0, 2.17, 155.42},
    {45.0, 0.4, 796.3}, {36.0, 0.47, 775.52}, {29.0, 2.65, 7.11},
    {21.0, 5.34, 0.98}, {19.0, 1.85, 5486.78}, {19.0, 4.97, 213.3},
    {17.0, 2.99, 6275.96}, {16.0, 0.03, 2544.31}, {16.0, 1.43, 2146.17},
    {15.0, 1.21, 10977.08}, {12.0, 2.83, 1748.02}, {12.0, 3.26, 5088.63},
    {12.0, 5.27, 1194.45}, {12.0, 2.08, 4694.0}, {11.0, 0.77, 553.57},
    {10.0, 1.3, 6286.6}, {10.0, 4.24, 1349.87}, {9.0, 2.7, 242.73},
    {9.0, 5.64, 951.72}, {8.0, 5.3, 2352.87}, {6.0, 2.65, 9437.76},
    {6.0, 4.67, 4690.48}};
constexpr PeriodicTerm kL2[] = {
    {52919.0, 0, 0}, {8720.0, 1.0721, 6283.0758}, {309.0, 0.867, 12566.152},
    {27.0, 0.05, 3.52}, {16.0, 5.19, 26.3}, {16.0, 3.68, 155.42},
    {10.0, 0.76, 18849.23}, {9.0, 2.06, 77713.77}, {7.0, 0.83, 775.52},
    {5.0, 4.66, 1577.34}, {4.0, 1.03, 7.11}, {4.0, 3.44, 5573.14},
    {3.0, 5.14, 796.3}, {3.0, 6.05, 5507.55}, {3.0, 1.19, 242.73},
    {3.0, 6.12, 529.69}, {3.0, 0.31, 398.15}, {3.0, 2.28, 553.57},
    {2.0, 4.38, 5223.69}, {2.0, 3.75, 0.98}};
constexpr PeriodicTerm kL3[] = {
    {289.0, 5.844, 6283.076}, {35.0, 0, 0}, {17.0, 5.49, 12566.15}, {3.0, 5.2, 155.42},
    {1.0, 4.72, 3.52}, {1.0, 5.3, 18849.23}, {1.0, 5.97, 242.73}};
constexpr PeriodicTerm kL4[] = {{114.0, 3.142, 0}, {8.0, 4.13, 6283.08}, {1.0, 3.84, 12566.15}};
constexpr PeriodicTerm kL5[] = {{1.0, 3.14, 0}};

constexpr PeriodicTerm kB0[] = {
    {280.0, 3.199, 84334.662}, {102.0, 5.422, 5507.553}, {80.0, 3.88, 5223.69},
    {44.0, 3.7, 2352.87}, {32.0, 4.0, 1577.34}};
constexpr PeriodicTerm kB1[] = {{9.0, 3.9, 5507.55}, {6.0, 1.73, 5223.69}};

constexpr PeriodicTerm kR0[] = {
    {100013989.0, 0, 0}, {1670700.0, 3.0984635, 6283.07585}, {13956.0, 3.05525, 12566.1517},
    {3084.0, 5.1985, 77713.7715}, {1628.0, 1.1739, 5753.3849}, {1576.0, 2.8469, 7860.4194},
    {925.0, 5.453, 11506.77}, {542.0, 4.564, 3930.21}, {472.0, 3.661, 5884.927},
    {346.0, 0.964, 5507.553}, {329.0, 5.9, 5223.694}, {307.0, 0.299, 5573.143},
    {243.0, 4.273, 11790.629}, {212.0, 5.847, 1577.344}, {186.0, 5.022, 10977.079},
    {175.0, 3.012, 18849.228}, {110.0, 5.055, 5486.778}, {98.0, 0.89, 6069.78},
    {86.0, 5.69, 15720.84}, {86.0, 1.27, 161000.69}, {65.0, 0.27, 17260.15},
    {63.0, 0.92, 529.69}, {57.0, 2.01, 83996.85}, {56.0, 5.24, 71430.7},
    {49.0, 3.25, 2544.31}, {47.0, 2.58, 775.52}, {45.0, 5.54, 9437.76},
    {43.0, 6.01, 6275.96}, {39.0, 5.36, 4694.0}, {38.0, 2.39, 8827.39},
    {37.0, 0.83, 19651.05}, {37.0, 4.9, 12139.55}, {36.0, 1.67, 12036.46},
    {35.0, 1.84, 2942.46}, {33.0, 0.24, 7084.9}, {32.0, 0.18, 5088.63},
    {32.0, 1.78, 398.15}, {28.0, 1.21, 6286.6}, {28.0, 1.9, 6279.55},
    {26.0, 4.59, 10447.39}};
constexpr PeriodicTerm kR1[] = {
    {103019.0, 1.10749, 6283.07585}, {1721.0, 1.0644, 12566.1517}, {702.0, 3.142, 0},
    {32.0, 1.02, 18849.23}, {31.0, 2.84, 5507.55}, {25.0, 1.32, 5223.69},
    {18.0, 1.42, 1577.34}, {10.0, 5.91, 10977.08}, {9.0, 1.42, 6275.96},
    {9.0, 0.27, 5486.78}};
constexpr PeriodicTerm kR2[] = {
    {4359.0, 5.7846, 6283.0758}, {124.0, 5.579, 12566.152}, {12.0, 3.14, 0},
    {9.0, 3.63, 77713.77}, {6.0, 1.87, 5573.14}, {3.0, 5.47, 18849.23}};
constexpr PeriodicTerm kR3[] = {{145.0, 4.273, 6283.076}, {7.0, 3.92, 12566.15}};
constexpr PeriodicTerm kR4[] = {{4.0, 2.56, 6283.08}};

template <std::size_t N>
double sum_terms(const PeriodicTerm (&terms)[N], double jme) {
  double s = 0;
  for (const PeriodicTerm& t : terms) s += t.a * std::cos(t.b + t.c * jme);
  return s;
}

// Horner over the series: (X0 + X1 jme + X2 jme^2 + ...) / 1e8.
double series(const double* x, int count, double jme) {
  double s = 0;
  for (int i = count - 1; i >= 0; --i) s = s * jme + x[i];
  return s / 1e8;
}

// ---------------------------------------------------------------------------
// Nutation, Reda & Andreas (2004) Table A4.3 (the IAU 1980 theory's 63 largest
// terms): multiples of X0..X4, and the coefficients a, b (longitude) and c, d
// (obliquity) in 0.0001 arcseconds.

struct NutationTerm {
  signed char y[5];
  double a, b, c, d;
};

constexpr NutationTerm kNutation[] = {
    {{0, 0, 0, 0, 1}, -171996, -174.2, 92025, 8.9},
    {{-2, 0, 0, 2, 2}, -13187, -1.6, 5736, -3.1},
    {{0, 0, 0, 2, 2}, -2274, -0.2, 977, -0.5},
    {{0, 0, 0, 0, 2}, 2062, 0.2, -895, 0.5},
    {{0, 1, 0, 0, 0}, 1426, -3.4, 54, -0.1},
    {{0, 0, 1, 0, 0}, 712, 0.1, -7, 0},
    {{-2, 1, 0, 2, 2}, -517, 1.2, 224, -0.6},
    {{0, 0, 0, 2, 1}, -386, -0.4, 200, 0},
    {{0, 0, 1, 2, 2}, -301, 0, 129, -0.1},
    {{-2, -1, 0, 2, 2}, 217, -0.5, -95, 0.3},
    {{-2, 0, 1, 0, 0}, -158, 0, 0, 0},
    {{-2, 0, 0, 2, 1}, 129, 0.1, -70, 0},
    {{0, 0, -1, 2, 2}, 123, 0, -53, 0},
    {{2, 0, 0, 0, 0}, 63, 0, 0, 0},
    {{0, 0, 1, 0, 1}, 63, 0.1, -33, 0},
    {{2, 0, -1, 2, 2}, -59, 0, 26, 0},
    {{0, 0, -1, 0, 1}, -58, -0.1, 32, 0},
    {{0, 0, 1, 2, 1}, -51, 0, 27, 0},
    {{-2, 0, 2, 0, 0}, 48, 0, 0, 0},
    {{0, 0, -2, 2, 1}, 46, 0, -24, 0},
    {{2, 0, 0, 2, 2}, -38, 0, 16, 0},
    {{0, 0, 2, 2, 2}, -31, 0, 13, 0},
    {{0, 0, 2, 0, 0}, 29, 0, 0, 0},
    {{-2, 0, 1, 2, 2}, 29, 0, -12, 0},
    {{0, 0, 0, 2, 0}, 26, 0, 0, 0},
    {{-2, 0, 0, 2, 0}, -22, 0, 0, 0},
    {{0, 0, -1, 2, 1}, 21, 0, -10, 0},
    {{0, 2, 0, 0, 0}, 17, -0.1, 0, 0},
    {{2, 0, -1, 0, 1}, 16, 0, -8, 0},
    {{-2, 2, 0, 2, 2}, -16, 0.1, 7, 0},
    {{0, 1, 0, 0, 1}, -15, 0, 9, 0},
    {{-2, 0, 1, 0, 1}, -13, 0, 7, 0},
    {{0, -1, 0, 0, 1}, -12, 0, 6, 0},
    {{0, 0, 2, -2, 0}, 11, 0, 0, 0},
    {{2, 0, -1, 2, 1}, -10, 0, 5, 0},
    {{2, 0, 1, 2, 2}, -8, 0, 3, 0},
    {{0, 1, 0, 2, 2}, 7, 0, -3, 0},
    {{-2, 1, 1, 0, 0}, -7, 0, 0, 0},
    {{0, -1, 0, 2, 2}, -7, 0, 3, 0},
    {{2, 0, 0, 2, 1}, -7, 0, 3, 0},
    {{2, 0, 1, 0, 0}, 6, 0, 0, 0},
    {{-2, 0, 2, 2, 2}, 6, 0, -3, 0},
    {{-2, 0, 1, 2, 1}, 6, 0, -3, 0},
    {{2, 0, -2, 0, 1}, -6, 0, 3, 0},
    {{2, 0, 0, 0, 1}, -6, 0, 3, 0},
    {{0, -1, 1, 0, 0}, 5, 0, 0, 0},
    {{-2, -1, 0, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 0, 0, 1}, -5, 0, 3, 0},
    {{0, 0, 2, 2, 1}, -5, 0, 3, 0},
    {{-2, 0, 2, 0, 1}, 4, 0, 0, 0},
    {{-2, 1, 0, 2, 1}, 4, 0, 0, 0},
    {{0, 0, 1, -2, 0}, 4, 0, 0, 0},
    {{-1, 0, 1, 0, 0}, -4, 0, 0, 0},
    {{-2, 1, 0, 0, 0}, -4, 0, 0, 0},
    {{1, 0, 0, 0, 0}, -4, 0, 0, 0},
    {{0, 0, 1, 2, 0}, 3, 0, 0, 0},
    {{0, 0, -2, 2, 2}, -3, 0, 0, 0},
    {{-1, -1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, 1, 1, 0, 0}, -3, 0, 0, 0},
    {{0, -1, 1, 2, 2}, -3, 0, 0, 0},
    {{2, -1, -1, 2, 2}, -3, 0, 0, 0},
    {{0, 0, 3, 2, 2}, -3, 0, 0, 0},
    {{2, -1, 0, 2, 2}, -3, 0, 0, 0},
};

bool is_leap_year(int year) {
  if (year < 1582) return year % 4 == 0;  // Julian calendar (also for negative years)
  return (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
}

int days_in_month(int year, int month) {
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (month == 2 && is_leap_year(year)) return 29;
  return kDays[month - 1];
}

std::string range_message(const char* field, double value, const char* range) {
  return std::string(field) + " = " + number_text(value) + " must be " + range;
}

bool in_range(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

// ---------------------------------------------------------------------------

std::string check_sun_position_input(const SunPositionInput& in) {
  if (in.year < -2000 || in.year > 6000)
    return "year = " + std::to_string(in.year) + " is outside the SPA's range [-2000, 6000]";
  if (in.month < 1 || in.month > 12) return "month = " + std::to_string(in.month) + " must be in [1, 12]";
  const int month_days = days_in_month(in.year, in.month);
  if (in.day < 1 || in.day > month_days)
    return "day = " + std::to_string(in.day) + " must be in [1, " + std::to_string(month_days) + "] for " +
           std::to_string(in.year) + "-" + std::to_string(in.month);
  if (in.year == 1582 && in.month == 10 && in.day >= 5 && in.day <= 14)
    return "day = " + std::to_string(in.day) +
           ": 1582-10-05..14 do not exist (the Julian calendar ends on 10-04, the Gregorian begins on 10-15)";
  if (in.hour < 0 || in.hour > 24) return "hour = " + std::to_string(in.hour) + " must be in [0, 24]";
  if (in.minute < 0 || in.minute > 59) return "minute = " + std::to_string(in.minute) + " must be in [0, 59]";
  if (!(std::isfinite(in.second) && in.second >= 0 && in.second < 60))
    return range_message("second", in.second, "finite and in [0, 60)");
  if (in.hour == 24 && (in.minute != 0 || in.second != 0))
    return "hour = 24 is allowed only as 24:00:00 (minute = " + std::to_string(in.minute) +
           ", second = " + number_text(in.second) + ")";
  if (!in_range(in.timezone_hours, -18, 18)) return range_message("timezone_hours", in.timezone_hours, "in [-18, 18]");
  if (!in_range(in.latitude, -90, 90)) return range_message("latitude", in.latitude, "in [-90, 90]");
  if (!in_range(in.longitude, -180, 180)) return range_message("longitude", in.longitude, "in [-180, 180]");
  if (!(std::isfinite(in.elevation_m) && in.elevation_m >= -6500000))
    return range_message("elevation_m", in.elevation_m, "finite and >= -6500000");
  if (!(std::isfinite(in.delta_ut1_s) && in.delta_ut1_s > -1 && in.delta_ut1_s < 1))
    return range_message("delta_ut1_s", in.delta_ut1_s, "in (-1, 1)");
  if (!std::isnan(in.delta_t_s) && !in_range(in.delta_t_s, -8000, 8000))
    return range_message("delta_t_s", in.delta_t_s, "in [-8000, 8000] (or NaN to estimate it)");
  if (!in_range(in.pressure_mbar, 0, 5000)) return range_message("pressure_mbar", in.pressure_mbar, "in [0, 5000]");
  if (!(std::isfinite(in.temperature_c) && in.temperature_c > -273 && in.temperature_c < 6000))
    return range_message("temperature_c", in.temperature_c, "in (-273, 6000)");
  if (!in_range(in.atmospheric_refraction_deg, -5, 5))
    return range_message("atmospheric_refraction_deg", in.atmospheric_refraction_deg, "in [-5, 5]");
  return "";
}

double estimate_delta_t_seconds(int year, int month) {
  // Espenak & Meeus (2006): y is the decimal year at the middle of the month.
  const double y = year + (month - 0.5) / 12.0;
  if (y >= 1986 && y < 2005) {
    const double t = y - 2000;
    return 63.86 + t * (0.3345 + t * (-0.060374 + t * (0.0017275 + t * (0.000651814 + t * 0.00002373599))));
  }
  if (y >= 2005 && y < 2050) {
    const double t = y - 2000;
    return 62.92 + t * (0.32217 + t * 0.005589);
  }
  const double u = (y - 1820) / 100;
  if (y >= 2050 && y < 2150) return -20 + 32 * u * u - 0.5628 * (2150 - y);
  return -20 + 32 * u * u;
}

namespace spa {

double julian_day(int year, int month, int day, int hour, int minute, double second, double timezone_hours,
                  double delta_ut1_s) {
  const double day_decimal =
      day + (hour - timezone_hours + (minute + (second + delta_ut1_s) / 60.0) / 60.0) / 24.0;
  if (month < 3) {
    month += 12;
    year -= 1;
  }
  // INT() of the paper truncates towards zero; year + 4716 > 0 in the valid range.
  double jd = std::trunc(365.25 * (year + 4716.0)) + std::trunc(30.6001 * (month + 1)) + day_decimal - 1524.5;
  if (jd > 2299160.0) {  // Gregorian calendar
    const double a = std::trunc(year / 100.0);
    jd += 2 - a + std::trunc(a / 4);
  }
  return jd;
}

HeliocentricPosition earth_heliocentric(double jme) {
  const double l[6] = {sum_terms(kL0, jme), sum_terms(kL1, jme), sum_terms(kL2, jme),
                       sum_terms(kL3, jme), sum_terms(kL4, jme), sum_terms(kL5, jme)};
  const double b[2] = {sum_terms(kB0, jme), sum_terms(kB1, jme)};
  const double r[5] = {sum_terms(kR0, jme), sum_terms(kR1, jme), sum_terms(kR2, jme), sum_terms(kR3, jme),
                       sum_terms(kR4, jme)};
  return {limit_degrees(deg(series(l, 6, jme))), deg(series(b, 2, jme)), series(r, 5, jme)};
}

Nutation nutation_and_obliquity(double jce) {
  const double jce2 = jce * jce, jce3 = jce2 * jce;
  // Mean elongation of the moon from the sun, mean anomalies of the sun and the moon,
  // the moon's argument of latitude, longitude of the moon's ascending node (degrees).
  const double x[5] = {
      297.85036 + 445267.111480 * jce - 0.0019142 * jce2 + jce3 / 189474.0,
      357.52772 + 35999.050340 * jce - 0.0001603 * jce2 - jce3 / 300000.0,
      134.96298 + 477198.867398 * jce + 0.0086972 * jce2 + jce3 / 56250.0,
      93.27191 + 483202.017538 * jce - 0.0036825 * jce2 + jce3 / 327270.0,
      125.04452 - 1934.136261 * jce + 0.0020708 * jce2 + jce3 / 450000.0,
  };
  double sum_psi = 0, sum_eps = 0;
  for (const NutationTerm& t : kNutation) {
    double arg = 0;
    for (int j = 0; j < 5; ++j) arg += x[j] * t.y[j];
    arg = rad(arg);
    sum_psi += (t.a + t.b * jce) * std::sin(arg);
    sum_eps += (t.c + t.d * jce) * std::cos(arg);
  }
  const double delta_psi = sum_psi / 36000000.0;
  const double delta_eps = sum_eps / 36000000.0;
  // Mean obliquity (arcseconds), Laskar's polynomial in U = JME / 10 (SPA eq. 24).
  const double u = jce / 100.0;
  static constexpr double kObliquity[11] = {84381.448, -4680.93, -1.55, 1999.25, -51.38, -249.67,
                                            -39.05,    7.12,     27.87, 5.79,    2.45};
  double eps0 = 0;
  for (int i = 10; i >= 0; --i) eps0 = eps0 * u + kObliquity[i];
  return {delta_psi, delta_eps, eps0 / 3600.0 + delta_eps};
}

double greenwich_mean_sidereal_time(double jd) {
  const double jc = (jd - 2451545.0) / 36525.0;
  return limit_degrees(280.46061837 + 360.98564736629 * (jd - 2451545.0) + jc * jc * (0.000387933 - jc / 38710000.0));
}

}  // namespace spa

std::array<double, 3> sun_frame_direction(double zenith_deg, double azimuth_deg) {
  const double z = rad(zenith_deg), a = rad(azimuth_deg);
  return {std::sin(z) * std::sin(a), std::sin(z) * std::cos(a), std::cos(z)};
}

SunPosition compute_sun_position(const SunPositionInput& in) {
  const std::string error = check_sun_position_input(in);
  if (!error.empty()) throw std::invalid_argument(error);

  SunPosition out;
  const double delta_t = std::isnan(in.delta_t_s) ? estimate_delta_t_seconds(in.year, in.month) : in.delta_t_s;
  out.delta_t_s = delta_t;

  // 3.1 Julian day, ephemeris day, centuries, millennium.
  const double jd = spa::julian_day(in.year, in.month, in.day, in.hour, in.minute, in.second, in.timezone_hours,
                                    in.delta_ut1_s);
  const double jde = jd + delta_t / 86400.0;
  const double jce = (jde - 2451545.0) / 36525.0;
  const double jme = jce / 10.0;
  out.julian_day = jd;
  out.julian_ephemeris_day = jde;

  // 3.2-3.3 Earth heliocentric position, then the geocentric sun.
  const spa::HeliocentricPosition earth = spa::earth_heliocentric(jme);
  out.earth_sun_distance_au = earth.radius_au;
  const double theta = limit_degrees(earth.longitude + 180.0);  // geocentric longitude
  const double beta = -earth.latitude;                         // geocentric latitude

  // 3.4-3.5 Nutation and the true obliquity of the ecliptic.
  const spa::Nutation nut = spa::nutation_and_obliquity(jce);
  const double epsilon = rad(nut.true_obliquity);

  // 3.6-3.7 Aberration, apparent sun longitude.
  const double delta_tau = -20.4898 / (3600.0 * earth.radius_au);
  const double lambda = rad(theta + nut.delta_psi + delta_tau);

  // 3.8 Apparent sidereal time at Greenwich.
  const double nu = spa::greenwich_mean_sidereal_time(jd) + nut.delta_psi * std::cos(epsilon);

  // 3.9-3.10 Geocentric right ascension and declination.
  const double beta_r = rad(beta);
  const double alpha = limit_degrees(deg(std::atan2(
      std::sin(lambda) * std::cos(epsilon) - std::tan(beta_r) * std::sin(epsilon), std::cos(lambda))));
  const double delta = deg(std::asin(std::sin(beta_r) * std::cos(epsilon) +
                                     std::cos(beta_r) * std::sin(epsilon) * std::sin(lambda)));
  out.right_ascension = alpha;
  out.declination = delta;

  // 3.11 Observer local hour angle.
  const double h = limit_degrees(nu + in.longitude - alpha);
  out.hour_angle = h;

  // 3.12 Topocentric right ascension and declination (parallax).
  const double xi = rad(8.794 / (3600.0 * earth.radius_au));  // equatorial horizontal parallax
  const double phi = rad(in.latitude);
  const double u = std::atan(0.99664719 * std::tan(phi));
  const double x = std::cos(u) + in.elevation_m / 6378140.0 * std::cos(phi);
  const double y = 0.99664719 * std::sin(u) + in.elevation_m / 6378140.0 * std::sin(phi);
  const double h_r = rad(h), delta_r = rad(delta);
  const double delta_alpha = std::atan2(-x * std::sin(xi) * std::sin(h_r), std::cos(delta_r) - x * std::sin(xi) * std::cos(h_r));
  const double delta_prime = std::atan2((std::sin(delta_r) - y * std::sin(xi)) * std::cos(delta_alpha),
                                        std::cos(delta_r) - x * std::sin(xi) * std::cos(h_r));
  out.topocentric_right_ascension = limit_degrees(alpha + deg(delta_alpha));
  out.topocentric_declination = deg(delta_prime);

  // 3.13 Topocentric local hour angle; 3.14 zenith with refraction.
  const double h_prime = h_r - delta_alpha;
  const double e0 = deg(std::asin(std::sin(phi) * std::sin(delta_prime) +
                                  std::cos(phi) * std::cos(delta_prime) * std::cos(h_prime)));
  double delta_e = 0;
  if (e0 >= -(kSunRadiusDeg + in.atmospheric_refraction_deg) && in.pressure_mbar > 0)
    delta_e = (in.pressure_mbar / 1010.0) * (283.0 / (273.0 + in.temperature_c)) * 1.02 /
              (60.0 * std::tan(rad(e0 + 10.3 / (e0 + 5.11))));
  const double e = e0 + delta_e;
  out.zenith_geometric = 90.0 - e0;
  out.zenith = 90.0 - e;
  out.elevation = e;

  // 3.15 Topocentric azimuth, eastward from north.
  const double gamma = deg(std::atan2(std::sin(h_prime), std::cos(h_prime) * std::sin(phi) - std::tan(delta_prime) * std::cos(phi)));
  out.azimuth = limit_degrees(gamma + 180.0);
  out.direction = sun_frame_direction(out.zenith, out.azimuth);
  return out;
}

std::array<double, 3> sun_frame_to_scene(const std::array<double, 3>& v, const std::array<double, 3>& up,
                                         const std::array<double, 3>& north) {
  auto finite = [](const std::array<double, 3>& a) {
    return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
  };
  auto text = [](const std::array<double, 3>& a) { return vector_text(a.data()); };
  auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  if (!finite(up) || std::fabs(dot(up, up) - 1) > 1e-6)
    throw std::invalid_argument("scene_up = " + text(up) + " must be a finite unit vector");
  if (!finite(north) || std::fabs(dot(north, north) - 1) > 1e-6)
    throw std::invalid_argument("scene_north = " + text(north) + " must be a finite unit vector");
  if (std::fabs(dot(up, north)) > 1e-6)
    throw std::invalid_argument("scene_north = " + text(north) + " is not perpendicular to scene_up = " + text(up));
  const std::array<double, 3> east = {north[1] * up[2] - north[2] * up[1], north[2] * up[0] - north[0] * up[2],
                                      north[0] * up[1] - north[1] * up[0]};
  std::array<double, 3> r;
  for (int i = 0; i < 3; ++i) r[i] = v[0] * east[i] + v[1] * north[i] + v[2] * up[i];
  return r;
}

std::array<double, 3> sun_frame_to_z_up(const std::array<double, 3>& v, double north_angle_deg) {
  // Default north +Y; rotated counter-clockwise about +Z seen from above.
  const double a = rad(north_angle_deg);
  return sun_frame_to_scene(v, {0, 0, 1}, {-std::sin(a), std::cos(a), 0});
}

std::array<double, 3> sun_frame_to_y_up(const std::array<double, 3>& v, double north_angle_deg) {
  // Default north -Z; counter-clockwise about +Y seen from above (+Y towards the eye):
  // a rotation by a about +Y takes -Z to (-sin a, 0, -cos a).
  const double a = rad(north_angle_deg);
  return sun_frame_to_scene(v, {0, 1, 0}, {-std::sin(a), 0, -std::cos(a)});
}

}  // namespace coray
