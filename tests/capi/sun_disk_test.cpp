// The sun as a disk through the C API (CorayLightDesc angular_radius, limb_darkening;
// coray_light_create_sun's default disk), with shadows traced by coray_illuminance:
//
//   penumbra_facing     an opaque half-plane whose straight edge lies at height h = 100
//                       above the ground, the sun at 40 degrees: sensors on the ground facing
//                       the sun, placed where the edge is at t = tan(beta) / tan(r) disk
//                       radii from the sun's centre, receive the circular segment's
//                       fraction of a uniform disk (the tangent-plane model is exact to
//                       2 r^2 = 4e-5); 16 sensors of 4096 samples per place: the mean
//                       within 4 standard errors + 1e-4, each within 0.6 N^-0.75.
//   penumbra_ground     horizontal sensors across the penumbra of a limb-darkened sun
//                       (u = 0.6) against the irradiance integrated numerically over the
//                       disk (a 1500 x 1500 polar midpoint grid in double, its
//                       discretisation below 1e-5 of E), within the same bounds.
//   penumbra_extent     the penumbra lies exactly between x = -h cot(e - r) (first light)
//                       and x = -h cot(e + r) (full sun) from the geometric shadow's
//                       edge: 0.2% of its width before it a
//                       sensor gets exactly 0, after it exactly the lux it gets without
//                       the occluder; 2% of its width inside it gets light (first) or
//                       misses the fraction the segment gives (full); its width,
//                       h sin(2r) / (sin(e - r) sin(e + r)), about 2 h tan(r) / sin^2(e).
//   unoccluded          E = I cos(theta) on planes with the disk above their horizon
//                       (r = 5 deg, u = 0.6; the default sun), within the stated error.
//   desc_and_errors     the fields round-trip, an older struct_size gets 0 and writes
//                       nothing beyond, create_sun's default radius, and the errors:
//                       r < 0, r >= pi/2, NaN, limb darkening outside [0, 1], samples 0
//                       with r > 0, the daylight desc's two fields.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <vector>

#include "capi/capi_fixtures.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSun = 0.2666 * kPi / 180.0;  // rad
constexpr double kElevation = 40.0 * kPi / 180.0;
// The edge: the line x = kEdgeX, z = kHeight (along y) above the ground z = 0, the
// occluder the half-plane x < kEdgeX there; the geometric shadow's edge on the ground
// is x = 0. Sized so that the penumbra (2.25 m wide) lies around the origin: a
// sensor's shadow ray leaves 1.5e-5 m (or 256 ulps) off its point
// (math/offset_ray.h), which on a penumbra of a few centimetres would shift the
// fraction by 5e-4.
constexpr double kHeight = 100.0;
constexpr uint32_t kSamples = 4096;
constexpr int kSensorsPerPlace = 16;

// The sun towards +x at kElevation, so the shadow falls towards -x.
const double kToSun[3] = {std::cos(kElevation), 0.0, std::sin(kElevation)};
const double kEdgeX = kHeight / std::tan(kElevation);

struct World {
  CorayDevice device = nullptr;
  CorayScene scene = nullptr, open = nullptr;  // open: the same light, no occluder
  CorayGeometry edge = nullptr;
  CorayInstance instance = nullptr;
  CorayLight sun = nullptr;
};

// coray_light_desc_init's parallel light travelling along (dx, dy, dz), 1000 lux.
CorayLightDesc parallel_desc(double dx, double dy, double dz) {
  CorayLightDesc d{};
  d.struct_size = sizeof d;
  coray_light_desc_init(CORAY_LIGHT_PARALLEL, &d);
  d.direction[0] = float(dx), d.direction[1] = float(dy), d.direction[2] = float(dz);
  d.intensity = 1000.0f;
  return d;
}

World make_world(double radius, double limb) {
  World w;
  CHECK_OK(coray_device_create(nullptr, &w.device));
  Mesh m;
  // Rays through the penumbra cross z = h within 0.8 m of the edge.
  const float x0 = float(kEdgeX) - 20.0f, x1 = float(kEdgeX), y = 20.0f, h = float(kHeight);
  m.vertices = {x0, -y, h, x1, -y, h, x1, y, h, x0, y, h};
  m.indices = {0, 1, 2, 0, 2, 3};
  w.edge = make_geometry(w.device, m);
  CHECK_OK(coray_instance_create(w.device, w.edge, &w.instance));
  CorayLightDesc d = parallel_desc(-kToSun[0], -kToSun[1], -kToSun[2]);
  d.angular_radius = float(radius);
  d.limb_darkening = float(limb);
  d.samples = kSamples;
  CHECK_OK(coray_light_create(w.device, &d, &w.sun));
  CHECK_OK(coray_scene_create(w.device, &w.scene));
  uint32_t id = 0;
  CHECK_OK(coray_scene_attach_instance(w.scene, w.instance, &id));
  CHECK_OK(coray_scene_attach_light(w.scene, w.sun, nullptr));
  CHECK_OK(coray_scene_commit(w.scene));
  CHECK_OK(coray_scene_create(w.device, &w.open));
  CHECK_OK(coray_scene_attach_light(w.open, w.sun, nullptr));
  CHECK_OK(coray_scene_commit(w.open));
  return w;
}

void release(World& w) {
  for (void* h : {static_cast<void*>(w.sun), static_cast<void*>(w.open), static_cast<void*>(w.scene),
                  static_cast<void*>(w.instance), static_cast<void*>(w.edge), static_cast<void*>(w.device)})
    CHECK_OK(coray_release(h));
}

// The signed angular distance beta of the edge's great circle from the sun's centre,
// seen from (x, 0, 0): with x' = x - kEdgeX the plane through the point and the edge
// has the normal (h, 0, x') / |.|, and the sun's side of it (beta > 0) is the lit one.
double edge_beta(double x) {
  const double xr = x - kEdgeX;
  return std::asin((kHeight * kToSun[0] + xr * kToSun[2]) / std::hypot(kHeight, xr));
}

// The ground point whose edge is at beta (bisection; beta grows with x there).
double x_at_beta(double beta) {
  double lo = kEdgeX - kHeight / std::tan(kElevation - 3.0 * kSun);
  double hi = kEdgeX - kHeight / std::tan(kElevation + 3.0 * kSun);
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (edge_beta(mid) < beta ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Lux at kSensorsPerPlace sensors along y at ground point x with normal n.
std::vector<float> lux_at(CorayScene scene, double x, const double n[3], uint64_t first_index) {
  std::vector<float> points, normals, out(kSensorsPerPlace);
  for (int j = 0; j < kSensorsPerPlace; ++j) {
    points.insert(points.end(), {float(x), float(-5.0 + 10.0 * j / double(kSensorsPerPlace)), 0.0f});
    normals.insert(normals.end(), {float(n[0]), float(n[1]), float(n[2])});
  }
  CorayIlluminanceSettings s{};
  s.struct_size = sizeof s;
  s.seed = 11;
  s.first_index = first_index;
  CHECK_OK(coray_illuminance(scene, points.data(), normals.data(), kSensorsPerPlace, out.data(), &s));
  return out;
}

double segment_fraction(double t) {
  t = std::clamp(t, -1.0, 1.0);
  return 0.5 + (t * std::sqrt(1.0 - t * t) + std::asin(t)) / kPi;
}

// The irradiance at ground point x on a receiver of normal n, per lux of the light,
// integrated over the disk (radius r, limb darkening u) in polar coordinates about
// its centre: L(mu) (n . w) visible(w) sin(gamma) d(gamma) d(phi), L0 normalised so
// that the disk gives 1 lux facing it.
double integrated_irradiance(double x, const double n[3], double r, double u) {
  const int ng = 1500, nphi = 1500;
  const double e1[3] = {-kToSun[2], 0.0, kToSun[0]}, e2[3] = {0.0, 1.0, 0.0};
  double visible = 0.0, facing = 0.0;
  for (int i = 0; i < ng; ++i) {
    const double g = (i + 0.5) * r / ng;
    const double s = std::sin(g) / std::sin(r);
    const double mu = std::sqrt(std::max(1.0 - s * s, 0.0));
    const double ring = (1.0 - u + u * mu) * std::sin(g) * (r / ng) * (2.0 * kPi / nphi);
    for (int k = 0; k < nphi; ++k) {
      const double phi = (k + 0.5) * 2.0 * kPi / nphi;
      double w[3];
      for (int a = 0; a < 3; ++a)
        w[a] = kToSun[a] * std::cos(g) + std::sin(g) * (std::cos(phi) * e1[a] + std::sin(phi) * e2[a]);
      facing += ring * std::cos(g);
      const double c = n[0] * w[0] + n[1] * w[1] + n[2] * w[2];
      if (c > 0.0 && kHeight * w[0] + (x - kEdgeX) * w[2] > 0.0) visible += ring * c;
    }
  }
  return visible / facing;
}

struct PlaceStats {
  double mean_error, rms;  // of E / I against the reference
};

PlaceStats errors(const std::vector<float>& lux, double want) {
  double sum = 0.0, sq = 0.0;
  for (float e : lux) {
    const double d = e / 1000.0 - want;
    sum += d, sq += d * d;
  }
  return {sum / double(lux.size()), std::sqrt(sq / double(lux.size()))};
}

// The bounds: the mean within 4 standard errors (rms / 4 for 16 sensors) + 1e-4 (the
// model's 4e-5 and float rounding), each sensor within 0.6 N^-0.75 (the straight
// edge's stratified rate, tests/light/sun_disk_sampling_cases.h).
bool within_bounds(const PlaceStats& s) {
  return std::fabs(s.mean_error) <= s.rms + 1e-4 && s.rms <= 0.6 * std::pow(double(kSamples), -0.75);
}

void test_penumbra_facing(void**) {
  World w = make_world(kSun, 0.0);
  std::printf("penumbra, sensors facing the sun (uniform disk), %u samples x %d sensors:\n", kSamples,
              kSensorsPerPlace);
  uint64_t index = 0;
  for (double t : {-0.95, -0.8, -0.5, -0.2, 0.0, 0.25, 0.5, 0.8, 0.95}) {
    const double x = x_at_beta(std::atan(t * std::tan(kSun)));
    const std::vector<float> lux = lux_at(w.scene, x, kToSun, index += kSensorsPerPlace);
    const double want = segment_fraction(t);
    const PlaceStats s = errors(lux, want);
    std::printf("  t %+5.2f x %.5f: fraction %.6f, mean error %+.2e, rms %.2e\n", t, x, want, s.mean_error, s.rms);
    if (!within_bounds(s))
      fail_msg("facing the sun at t = %.2f: mean error %.3g, rms %.3g (fraction %.6f)", t, s.mean_error, s.rms, want);
  }
  release(w);
}

void test_penumbra_ground(void**) {
  const double limb = 0.6;
  World w = make_world(kSun, limb);
  const double up[3] = {0.0, 0.0, 1.0};
  const double x_first = kEdgeX - kHeight / std::tan(kElevation - kSun);
  const double x_full = kEdgeX - kHeight / std::tan(kElevation + kSun);
  std::printf("penumbra on the ground, limb darkening %.1f, %u samples x %d sensors (E / I):\n", limb, kSamples,
              kSensorsPerPlace);
  uint64_t index = 1000;
  for (double f : {0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95}) {
    const double x = x_first + f * (x_full - x_first);
    const double want = integrated_irradiance(x, up, kSun, limb);
    const std::vector<float> lux = lux_at(w.scene, x, up, index += kSensorsPerPlace);
    const PlaceStats s = errors(lux, want);
    std::printf("  %.0f%% into it, x %.5f: E / I %.6f (integrated), mean error %+.2e, rms %.2e\n", 100 * f, x, want,
                s.mean_error, s.rms);
    if (!within_bounds(s))
      fail_msg("ground at %.0f%% of the penumbra: mean error %.3g, rms %.3g (E / I %.6f)", 100 * f, s.mean_error,
               s.rms, want);
  }
  // Outside it, the integral is the unoccluded one: sin(elevation).
  const double open = integrated_irradiance(x_full + 10.0, up, kSun, limb);
  if (!(std::fabs(open - std::sin(kElevation)) <= 1e-5))
    fail_msg("the integral of the open disk %.9f differs from sin(e) = %.9f", open, std::sin(kElevation));
  release(w);
}

void test_penumbra_extent(void**) {
  World w = make_world(kSun, 0.0);
  const double up[3] = {0.0, 0.0, 1.0};
  const double x_first = kEdgeX - kHeight / std::tan(kElevation - kSun);
  const double x_full = kEdgeX - kHeight / std::tan(kElevation + kSun);
  const double width = x_full - x_first;  // towards the sun
  const double formula = kHeight * std::sin(2.0 * kSun) / (std::sin(kElevation - kSun) * std::sin(kElevation + kSun));
  const double approx = 2.0 * kHeight * std::tan(kSun) / (std::sin(kElevation) * std::sin(kElevation));
  std::printf("penumbra on the ground: x from %.6f to %.6f, width %.6f (h sin 2r / (sin(e-r) sin(e+r)) = %.6f, "
              "2 h tan r / sin^2 e = %.6f)\n",
              x_first, x_full, width, formula, approx);
  assert_true(std::fabs(width - formula) <= 1e-12);
  assert_true(std::fabs(width - approx) <= 1e-4 * width);
  // Just outside: exactly dark; exactly the open scene's lux (no sample occluded).
  for (float e : lux_at(w.scene, x_first - 0.002 * width, up, 0))
    if (e != 0.0f) fail_msg("before the penumbra: %g lux", e);
  const std::vector<float> lit = lux_at(w.scene, x_full + 0.002 * width, up, 100);
  const std::vector<float> open = lux_at(w.open, x_full + 0.002 * width, up, 100);
  for (int j = 0; j < kSensorsPerPlace; ++j)
    if (lit[j] != open[j]) fail_msg("after the penumbra: %.9g lux, unoccluded %.9g", lit[j], open[j]);
  // Just inside: some light; some shadow.
  for (float e : lux_at(w.scene, x_first + 0.02 * width, up, 200))
    if (!(e > 0.0f)) fail_msg("2%% into the penumbra from its dark side: no light");
  const std::vector<float> shade = lux_at(w.scene, x_full - 0.02 * width, up, 300);
  const std::vector<float> bright = lux_at(w.open, x_full - 0.02 * width, up, 300);
  double lost = 0.0;
  for (int j = 0; j < kSensorsPerPlace; ++j) lost += (bright[j] - shade[j]) / bright[j] / kSensorsPerPlace;
  // About the segment beyond t = 0.96 (the edge cuts 2% of the width off): 0.0047.
  const double want = 1.0 - segment_fraction(1.0 - 2.0 * 0.02);
  std::printf("  2%% inside the full-sun side the edge takes %.5f of the light (segment %.5f)\n", lost, want);
  if (!(lost > 0.5 * want && lost < 1.5 * want)) fail_msg("2%% inside the full-sun side: %.3g of the light lost", lost);
  release(w);
}

void test_unoccluded(void**) {
  CorayDevice device = nullptr;
  CHECK_OK(coray_device_create(nullptr, &device));
  CorayLightDesc d = parallel_desc(0.0, 0.0, -1.0);
  d.angular_radius = float(5.0 * kPi / 180.0);
  d.limb_darkening = 0.6f;
  d.samples = 1024;
  CorayLight light = nullptr;
  CHECK_OK(coray_light_create(device, &d, &light));
  CorayScene scene = nullptr;
  CHECK_OK(coray_scene_create(device, &scene));
  CHECK_OK(coray_scene_attach_light(scene, light, nullptr));
  CHECK_OK(coray_scene_commit(scene));
  // 64 sensors at each tilt: the mean of E against I cos(theta) within 4 standard
  // errors + 1e-5; the profile's spread at 1024 samples (0.05 u (16 / N)^0.85,
  // sun_disk_sampling_cases.h) bounds each sensor.
  const int n = 64;
  for (double theta_deg : {0.0, 30.0, 60.0, 84.0}) {
    const double th = theta_deg * kPi / 180.0;
    std::vector<float> p(3 * n, 0.0f), nn, lux(n);
    for (int i = 0; i < n; ++i) nn.insert(nn.end(), {0.0f, float(std::sin(th)), float(std::cos(th))});
    CHECK_OK(coray_illuminance(scene, p.data(), nn.data(), n, lux.data(), nullptr));
    const double want = 1000.0 * std::cos(th);
    double sum = 0.0, sq = 0.0;
    for (float e : lux) sum += e / want - 1.0, sq += (e / want - 1.0) * (e / want - 1.0);
    const double mean = sum / n, rms = std::sqrt(sq / n);
    const double bound = 0.05 * 0.6 * std::pow(16.0 / 1024.0, 0.85) + 5.0 * kPi / 180.0 * std::tan(th) / 32.0;
    std::printf("unoccluded, r 5 deg, u 0.6, theta %2.0f: mean %+.2e rms %.2e (bound %.2e)\n", theta_deg, mean, rms,
                bound);
    if (!(std::fabs(mean) <= 4.0 * rms / 8.0 + 1e-5) || !(rms <= bound))
      fail_msg("unoccluded at %.0f deg: mean %.3g rms %.3g", theta_deg, mean, rms);
  }
  CHECK_OK(coray_release(scene));
  CHECK_OK(coray_release(light));
  CHECK_OK(coray_release(device));
}

void test_desc_and_errors(void**) {
  CorayDevice device = nullptr;
  CHECK_OK(coray_device_create(nullptr, &device));
  CorayLightDesc d = parallel_desc(0.0, 0.0, -1.0);
  assert_true(d.angular_radius == 0.0f && d.limb_darkening == 0.0f);
  d.angular_radius = 0.01f, d.limb_darkening = 0.3f;
  CorayLight light = nullptr;
  CHECK_OK(coray_light_create(device, &d, &light));
  CorayLightDesc got{};
  got.struct_size = sizeof got;
  CHECK_OK(coray_light_get(light, &got));
  assert_true(got.angular_radius == 0.01f && got.limb_darkening == 0.3f);
  // An older struct (up to `up`): the light it makes is a point; nothing is written
  // beyond it by get.
  std::vector<unsigned char> small(sizeof(CorayLightDesc), 0xAB);
  CorayLightDesc old = d;
  old.struct_size = uint32_t(offsetof(CorayLightDesc, angular_radius));
  std::memcpy(small.data(), &old, old.struct_size);
  CHECK_OK(coray_light_set(light, reinterpret_cast<const CorayLightDesc*>(small.data())));
  CHECK_OK(coray_light_get(light, &got));
  assert_true(got.angular_radius == 0.0f && got.limb_darkening == 0.0f);
  CHECK_OK(coray_light_get(light, reinterpret_cast<CorayLightDesc*>(small.data())));
  for (std::size_t i = old.struct_size; i < small.size(); ++i) assert_int_equal(small[i], 0xAB);
  // Errors, naming the value; the light keeps its parameters.
  struct Bad {
    float radius, limb;
    uint32_t samples;
    const char* message;
  } bad[] = {{-0.1f, 0.0f, 16, "angular_radius = -0.1 rad (-5.729578 deg) is outside [0, pi/2)"},
             {float(kPi / 2), 0.0f, 16, "angular_radius = 1.5707964 rad (90 deg) is outside [0, pi/2)"},
             {2.0f, 0.0f, 16, "angular_radius = 2 rad"},
             {NAN, 0.0f, 16, "angular_radius = nan rad"},
             {0.01f, 1.5f, 16, "limb_darkening = 1.5 is outside [0, 1]"},
             {0.01f, -0.25f, 16, "limb_darkening = -0.25 is outside [0, 1]"},
             {0.01f, NAN, 16, "limb_darkening = nan"},
             {0.01f, 0.0f, 0, "samples = 0 is outside [1, 4096]"}};
  for (const Bad& b : bad) {
    CorayLightDesc e = d;
    e.angular_radius = b.radius, e.limb_darkening = b.limb, e.samples = b.samples;
    CorayLight none = nullptr;
    CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_create(device, &e, &none));
    CHECK_MESSAGE(b.message);
    CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_set(light, &e));
    CHECK_MESSAGE(b.message);
    assert_true(none == nullptr);
  }
  // A point-like parallel light keeps ignoring samples (as before).
  CorayLightDesc point = d;
  point.angular_radius = 0.0f, point.samples = 0;
  CHECK_OK(coray_light_set(light, &point));
  // The sun: its mean apparent radius by default, 0 on request; the desc's errors.
  CorayDaylightDesc day{};
  day.struct_size = sizeof day;
  coray_daylight_desc_init(&day);
  assert_true(std::fabs(day.sun_angular_radius_degrees - 0.26645) < 1e-4 && day.sun_limb_darkening == 0.0);
  day.hour = 12, day.latitude = 45;
  CorayLight sun = nullptr;
  CHECK_OK(coray_light_create_sun(device, &day, &sun));
  CHECK_OK(coray_light_get(sun, &got));
  assert_true(std::fabs(got.angular_radius - 0.0046505f) < 1e-7f && got.samples == 16);
  CHECK_OK(coray_release(sun));
  day.sun_angular_radius_degrees = 0.0, day.sun_limb_darkening = 0.6;
  CHECK_OK(coray_light_create_sun(device, &day, &sun));
  CHECK_OK(coray_light_get(sun, &got));
  assert_true(got.angular_radius == 0.0f && got.limb_darkening == 0.6f);
  CHECK_OK(coray_release(sun));
  for (double r : {-0.5, 90.0, double(NAN)}) {
    CorayDaylightDesc e = day;
    e.sun_angular_radius_degrees = r;
    CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_create_sun(device, &e, &sun));
    CHECK_MESSAGE("sun_angular_radius_degrees = ");
    CHECK_MESSAGE(" is outside [0, 90)");
  }
  day.sun_limb_darkening = 2.0;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_light_create_sun(device, &day, &sun));
  CHECK_MESSAGE("sun_limb_darkening = 2 is outside [0, 1]");
  // An older daylight desc (without the two fields) gets the default disk.
  CorayDaylightDesc older = day;
  older.struct_size = uint32_t(offsetof(CorayDaylightDesc, sun_angular_radius_degrees));
  CHECK_OK(coray_light_create_sun(device, &older, &sun));
  CHECK_OK(coray_light_get(sun, &got));
  assert_true(std::fabs(got.angular_radius - 0.0046505f) < 1e-7f && got.limb_darkening == 0.0f);
  CHECK_OK(coray_release(sun));
  CHECK_OK(coray_release(light));
  CHECK_OK(coray_release(device));
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_penumbra_facing), cmocka_unit_test(test_penumbra_ground),
      cmocka_unit_test(test_penumbra_extent), cmocka_unit_test(test_unoccluded),
      cmocka_unit_test(test_desc_and_errors),
  };
  return cmocka_run_group_tests_name("sun_disk", tests, nullptr, nullptr);
}
