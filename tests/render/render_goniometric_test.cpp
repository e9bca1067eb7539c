// Goniometric (IES) lights in the renderer, for every ISA and packet width the CPU
// runs: a Lambertian plane lit by a real luminaire must show L = rho / pi * E with
// E = I(theta, phi) cos / r^2, I from the distribution's scalar reference lookup in
// the luminaire frame, both for the luminaire hanging straight down and aimed
// obliquely with a turned 0-degree plane; illuminance at chosen photometric angles;
// dark directions cast no light (and no shadow rays); the lamp-tilt factor of a
// TILT=INCLUDE file follows the orientation; the flux of every light type.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/ies_file.h"
#include "isa_kernel_lookup.h"
#include "render/render_kernels.h"
#include "render_fixtures.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "test_util.h"

using namespace coray_test;

namespace {

constexpr double kPi = 3.14159265358979323846;

// The kernels under test: render_variants() (render_fixtures.h).
std::vector<Variant> variants() { return render_variants(); }

std::shared_ptr<const Photometry> load_photometry(const char* file) {
  const std::string dir = coray_test_data_path("ies");
  return ies_photometry(read_ies_file(dir + "/" + file));
}

LightParams luminaire(const std::shared_ptr<const Photometry>& photometry, const float position[3],
                      const float aim[3], const float zero_plane[3]) {
  LightParams l = default_light(LightType::kGoniometric);
  l.photometry = photometry;
  for (int a = 0; a < 3; ++a) l.position[a] = position[a], l.direction[a] = aim[a], l.edge_u[a] = zero_plane[a];
  l.intensity = 0.5f;  // a multiplier: half the measured candela
  assert_string_equal(check_light(l).c_str(), "");
  return l;
}

// E = multiplier * I(direction in the luminaire frame) * cos / r^2 at p (normal +z),
// with the reference (double) lookup.
double expected_lux(const LightParams& l, const float p[3]) {
  const double d[3] = {double(p[0]) - l.position[0], double(p[1]) - l.position[1], double(p[2]) - l.position[2]};
  const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], r = std::sqrt(r2);
  const LuminaireFrame f = luminaire_frame_aimed(l.direction, l.edge_u);
  float local[3];
  for (int row = 0; row < 3; ++row)
    local[row] = float((f.m[3 * row] * d[0] + f.m[3 * row + 1] * d[1] + f.m[3 * row + 2] * d[2]) / r);
  const double cos_surface = std::max(0.0, -d[2] / r);
  return double(l.intensity) * l.photometry->distribution.intensity(local) * cos_surface / r2;
}

// The renderer's pixels against rho / pi * E for a light, at every ISA and width.
void check_plane(const LightParams& light, const char* what) {
  const float rho = 0.6f;
  TestScene s;
  s.rs.materials = {default_material(), lambert(rho)};
  s.add(quad_z(100.0f), 1);
  s.rs.lights = {light};
  s.commit();
  const CameraParams cam = camera_looking_down(2.5f, 70.0f);
  const int w = 41, h = 33;
  // The tolerance: the packet lookup's angle error (fast acos/atan2, ~6e-5 degrees)
  // times the web's steepest slope is far below 1e-3 of the peak; where the web
  // jumps (the edge of a 0-90 file) a pixel may fall on either side of the jump.
  const double peak = light.intensity * light.photometry->distribution.intensity_max() / (2.5 * 2.5);
  for (const Variant& v : variants()) {
    Framebuffer fb(w, h, kAovNone);
    RenderParams params;
    RenderOptions options;
    options.kernels = isa_kernels_named(v.isa);
    options.packet_width = v.width;
    render_frame(s.rs, cam, params, fb, options);
    int checked = 0, lit = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float p[3];
        pixel_on_plane(cam, w, h, x, y, p);
        const double want = rho / kPi * expected_lux(light, p);
        const double got = fb.pixel(x, y)[1];
        const double tol = 2e-3 * want + 1e-4 * rho / kPi * peak;
        if (std::fabs(got - want) > tol) {
          std::fprintf(stderr, "%s [%s W=%d] pixel (%d, %d): got %.7g, want %.7g\n", what, v.isa, v.width, x, y, got,
                       want);
          fail();
        }
        ++checked;
        lit += want > 1e-3 * rho / kPi * peak;
      }
    assert_true(checked == w * h && lit > w * h / 8);  // the test sees the light, not only darkness
  }
}

void test_plane_under_hanging_luminaire(void**) {
  // A 0-360 roadway luminaire (no symmetry): every horizontal angle is its own.
  const float position[3] = {0.3f, -0.2f, 1.2f}, down[3] = {0, 0, -1}, x[3] = {1, 0, 0};
  check_plane(luminaire(load_photometry("roadway_lm63-1995_os8988_60w.ies"), position, down, x), "roadway hanging");
  // A bilateral 0-180 spotlight.
  check_plane(luminaire(load_photometry("infinity_lm63-1995_tight_focused.ies"), position, down, x), "tight focused");
}

void test_plane_under_aimed_luminaire(void**) {
  // Aimed obliquely, its 0-degree plane turned: the frame is neither identity nor a
  // rotation about one axis.
  const float position[3] = {-0.4f, 0.1f, 1.0f}, aim[3] = {0.5f, 0.3f, -1.0f}, zero[3] = {0.2f, 1.0f, 0.1f};
  check_plane(luminaire(load_photometry("aec_lm63-2002_italo1_absolute.ies"), position, aim, zero), "italo aimed");
  check_plane(luminaire(load_photometry("qssi_lm63-1995_area_light.ies"), position, aim, zero), "qssi aimed");
}

// Illuminance at the points where chosen photometric angles (theta, phi) meet the
// floor equals I(theta, phi) cos / r^2 with I read from the file's grid directly.
void test_illuminance_at_chosen_angles(void**) {
  const IesProfile profile = read_ies_file(coray_test_data_path("ies") + "/roadway_lm63-1995_os8988_60w.ies");
  const float position[3] = {0.0f, 0.0f, 3.0f}, down[3] = {0, 0, -1}, x[3] = {1, 0, 0};
  LightParams l = luminaire(ies_photometry(profile), position, down, x);
  l.intensity = 1.0f;
  TestScene s;
  s.add(quad_z(0.01f, -50.0f), 0);  // far below: no shadow on the sensors
  s.rs.lights = {l};
  s.commit();
  const int nv = int(profile.vertical_deg.size());
  std::vector<float> points, normals, want;
  // Grid angles (no interpolation: the file's candela times its scale, exactly).
  for (int h : {0, 9, 18, 30, 45, 60}) {
    for (int v : {0, 40, 90, 120}) {
      const double theta = profile.vertical_deg[v] * kPi / 180.0, phi = profile.horizontal_deg[h] * kPi / 180.0;
      const double d[3] = {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta)};
      const double t = 3.0 / -d[2];  // to the floor z = 0
      points.insert(points.end(), {float(t * d[0]), float(t * d[1]), 0.0f});
      normals.insert(normals.end(), {0.0f, 0.0f, 1.0f});
      const double candela = profile.candela[std::size_t(h) * nv + v] * profile.candela_scale();
      want.push_back(float(candela * std::cos(theta) / (t * t)));
    }
  }
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    if (!family_kernels(isa, &IsaKernels::render)) continue;
    std::vector<float> lux(want.size(), -1.0f);
    RenderOptions options;
    options.kernels = isa_kernels_named(isa);
    illuminance_at(s.rs, points.data(), normals.data(), want.size(), 0, lux.data(), options);
    for (std::size_t i = 0; i < want.size(); ++i) {
      // Float rounding of the point (the angles come back within ~1e-5 degrees).
      if (std::fabs(lux[i] - want[i]) > 2e-4 * want[i] + 1e-6f) {
        std::fprintf(stderr, "[%s] sensor %zu: %.7g lux, want %.7g\n", isa, i, lux[i], want[i]);
        fail();
      }
    }
  }
}

// A downlight's upper hemisphere is dark: a plane above it gets exactly 0, and the
// renderer traces no shadow rays for those lanes.
void test_dark_directions_cast_nothing(void**) {
  const float position[3] = {0.0f, 0.0f, -1.0f}, down[3] = {0, 0, -1}, x[3] = {1, 0, 0};
  // 0-90 file hanging 1 m below the plane z = 0 (its light goes down, away from it).
  LightParams l = luminaire(load_photometry("erco_lm63-2002_medium_scatter.ies"), position, down, x);
  TestScene s;
  MeshSpec plane = quad_z(100.0f);
  // Facing down towards the light: flip the winding so the plane's front faces it.
  std::swap(plane.indices[1], plane.indices[2]);
  std::swap(plane.indices[4], plane.indices[5]);
  s.rs.materials = {default_material(), lambert(0.8f)};
  s.add(plane, 1);
  s.rs.lights = {l};
  s.commit();
  CameraParams cam = camera_looking_down(-3.0f);  // below, looking up at the plane
  cam.look_at[2] = 0.0f;
  Framebuffer fb(16, 16, kAovNone);
  const RenderStats stats = render_frame(s.rs, cam, RenderParams{}, fb, best_render_options());
  for (int y = 0; y < 16; ++y)
    for (int x2 = 0; x2 < 16; ++x2) assert_true(fb.pixel(x2, y)[1] == 0.0f);
  assert_int_equal(stats.shadow_rays, 0);
}

// TILT=INCLUDE: the factor is read at the luminaire's tilt from its photometric
// position (the angle between its +Z axis and the world's up), into the light's
// intensity and flux.
void test_tilt_factor_follows_orientation(void**) {
  const std::string text =
      "IESNA:LM-63-2002\n[TEST] tilt\nTILT=INCLUDE\n1\n3\n0 45 90\n1.0 0.8 0.5\n"
      "1 1000 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n100 100\n";
  const std::shared_ptr<const Photometry> ph = ies_photometry(parse_ies(text, "tilt.ies"));
  const float position[3] = {0, 0, 0}, x[3] = {1, 0, 0}, z[3] = {0, 0, 1};
  LightParams l = luminaire(ph, position, z, x);  // nadir along +z: up is +y, so tilted 90 deg
  l.up[0] = 0, l.up[1] = 1, l.up[2] = 0;
  assert_float_equal(light_tilt_factor(l), 0.5, 1e-6);
  const float down_y[3] = {0, -1, 0};
  LightParams hanging = luminaire(ph, position, down_y, x);  // photometric position: tilt 0
  assert_float_equal(light_tilt_factor(hanging), 1.0, 1e-12);
  const float aim45[3] = {1, -1, 0}, zero45[3] = {0, 0, 1};
  LightParams tilted = luminaire(ph, position, aim45, zero45);
  assert_float_equal(light_tilt_factor(tilted), 0.8, 1e-5);
  // Flux: 100 cd over the lower hemisphere (constant in 0-90 deg) = 2 pi 100 lm.
  assert_float_equal(light_flux_lumens(hanging), 0.5 * 2.0 * kPi * 100.0, 1e-6);
  assert_float_equal(light_flux_lumens(tilted), 0.8 * 0.5 * 2.0 * kPi * 100.0, 1e-4);
  // finalize_light folds the factor into the kernel's intensity.
  finalize_light(tilted);
  assert_float_equal(tilted.intensity, 0.4f, 1e-6f);
}

// light_flux_lumens for every type, against the closed forms and a numerical
// integral of the intensity over the sphere.
void test_flux_of_every_type(void**) {
  LightParams omni = default_light(LightType::kOmni);
  assert_float_equal(light_flux_lumens(omni), 4.0 * kPi * 100.0, 1e-9);
  LightParams spot = default_light(LightType::kSpot);
  spot.inner_angle = 0.2f, spot.outer_angle = 0.6f;
  // Numerical: 2 pi I integral of smoothstep(cos) sin(theta) dtheta.
  double integral = 0.0;
  const int n = 200000;
  const double ci = std::cos(double(spot.inner_angle)), co = std::cos(double(spot.outer_angle));
  for (int i = 0; i < n; ++i) {
    const double theta = (i + 0.5) * (kPi / 2) / n, c = std::cos(theta);
    const double t = std::clamp((c - co) / (ci - co), 0.0, 1.0);
    integral += t * t * (3.0 - 2.0 * t) * std::sin(theta) * (kPi / 2) / n;
  }
  assert_float_equal(light_flux_lumens(spot), 2.0 * kPi * 100.0 * integral, 1e-6 * light_flux_lumens(spot));
  LightParams directed = default_light(LightType::kDirected);
  directed.exponent = 3.0f;
  assert_float_equal(light_flux_lumens(directed), 2.0 * kPi * 100.0 / 4.0, 1e-9);
  assert_float_equal(light_flux_lumens(default_light(LightType::kDisk)), kPi * 100.0, 1e-9);
  assert_float_equal(light_flux_lumens(default_light(LightType::kRectangle)), kPi * 100.0, 1e-9);
  assert_float_equal(light_flux_lumens(default_light(LightType::kLinear)), 4.0 * kPi * 100.0, 1e-9);
  assert_true(light_flux_lumens(default_light(LightType::kParallel)) < 0.0);
  // Goniometric: the file's flux (SOURCES.md: stated 9155.7 lm, cross-check 9155.4).
  const float position[3] = {0, 0, 3}, down[3] = {0, 0, -1}, x[3] = {1, 0, 0};
  LightParams road = luminaire(load_photometry("roadway_lm63-1995_os8988_60w.ies"), position, down, x);
  road.intensity = 1.0f;
  assert_true(std::fabs(light_flux_lumens(road) - 9155.4) < 0.002 * 9155.4);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_plane_under_hanging_luminaire),
      cmocka_unit_test(test_plane_under_aimed_luminaire),
      cmocka_unit_test(test_illuminance_at_chosen_angles),
      cmocka_unit_test(test_dark_directions_cast_nothing),
      cmocka_unit_test(test_tilt_factor_follows_orientation),
      cmocka_unit_test(test_flux_of_every_type),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
