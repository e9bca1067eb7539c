// Environment MIS in the renderer (integrator_impl.h, direct_light: environment
// importance sampling and BRDF sampling combined by the power heuristic), for every
// ISA and packet width the CPU runs:
//   - white furnace: a plane of energy-normalized glossy Phong under a uniform
//     environment of radiance Le reflects Le times its directional albedo, integrated
//     here in double, for several exponents, tilts (view angles) and diffuse parts;
//   - maps with a hot patch and a bright region on a glossy plane: the MIS estimate
//     matches the integral of f cos L over the sphere computed here in double, and
//     its RMSE over pixels and seeds is below environment sampling alone
//     (RenderParams::environment_mis = false) for narrow lobes and not far above it
//     for wide ones;
//   - a tabulated (Ward) table under the same map: MIS matches the table's reference
//     integral too;
//   - a large tilted Lambert quad seen near the world origin: every pixel rho Le (the
//     shadow rays' origins clear the vertices' rounding, math/offset_ray.h);
//   - the image is the same bits at 1 and 2 threads.
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "material/brdf_generate.h"
#include "isa_kernel_lookup.h"
#include "render/render_kernels.h"
#include "render_fixtures.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "test_util.h"

using namespace coray_test;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Phong {
  double kd, ks, exponent;
  double c_min = exponent > 0.0 ? std::exp(std::log(1e-16) / exponent) : 0.0;
};

// f(wi, wo) cos(theta_i) of the Phong model (material.h) in double, n the unit normal.
double phong_f_cos(const Phong& m, const double wi[3], const double wo[3], const double n[3]) {
  const double cos_i = wi[0] * n[0] + wi[1] * n[1] + wi[2] * n[2];
  if (cos_i <= 0.0) return 0.0;
  const double dn = wo[0] * n[0] + wo[1] * n[1] + wo[2] * n[2];
  const double r[3] = {2 * dn * n[0] - wo[0], 2 * dn * n[1] - wo[1], 2 * dn * n[2] - wo[2]};
  const double c = wi[0] * r[0] + wi[1] * r[1] + wi[2] * r[2];
  // Below c_min, c^n < 1e-16: skip the power (the reference integrals call this often).
  const double lobe = c > m.c_min ? std::pow(c, m.exponent) : 0.0;
  return (m.kd / kPi + m.ks * (m.exponent + 2.0) / (2.0 * kPi) * lobe) * cos_i;
}

// Directional albedo of Phong at wo: kd + the lobe's integral, done in coordinates
// about the mirror direction r (alpha from r up to where cos^n < 1e-14, midpoint).
double phong_albedo(const Phong& m, const double wo[3], const double n[3]) {
  const double dn = wo[0] * n[0] + wo[1] * n[1] + wo[2] * n[2];
  const double r[3] = {2 * dn * n[0] - wo[0], 2 * dn * n[1] - wo[1], 2 * dn * n[2] - wo[2]};
  // t, b perpendicular to r.
  double t[3] = {std::fabs(r[0]) < 0.9 ? 1.0 : 0.0, std::fabs(r[0]) < 0.9 ? 0.0 : 1.0, 0.0};
  const double tr = t[0] * r[0] + t[1] * r[1] + t[2] * r[2];
  for (int a = 0; a < 3; ++a) t[a] -= tr * r[a];
  const double tl = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
  for (double& x : t) x /= tl;
  const double b[3] = {r[1] * t[2] - r[2] * t[1], r[2] * t[0] - r[0] * t[2], r[0] * t[1] - r[1] * t[0]};
  const double alpha_max = m.exponent > 0.0 ? std::min(kPi / 2, std::acos(std::exp(std::log(1e-14) / m.exponent))) : kPi / 2;
  const int na = 600, nphi = 720;
  double lobe = 0.0;
  for (int i = 0; i < na; ++i) {
    const double alpha = (i + 0.5) * alpha_max / na;
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    double ring = 0.0;
    for (int j = 0; j < nphi; ++j) {
      const double phi = (j + 0.5) * 2.0 * kPi / nphi;
      const double cp = std::cos(phi), sp = std::sin(phi);
      double wi[3];
      for (int a = 0; a < 3; ++a) wi[a] = sa * cp * t[a] + sa * sp * b[a] + ca * r[a];
      ring += std::max(0.0, wi[0] * n[0] + wi[1] * n[1] + wi[2] * n[2]);
    }
    lobe += std::pow(ca, m.exponent) * sa * ring;
  }
  lobe *= (alpha_max / na) * (2.0 * kPi / nphi) * (m.exponent + 2.0) / (2.0 * kPi);
  return m.kd + m.ks * lobe;
}

MaterialParams phong_material(const Phong& p) {
  MaterialParams m;
  m.diffuse[0] = m.diffuse[1] = m.diffuse[2] = float(p.kd);
  m.specular[0] = m.specular[1] = m.specular[2] = float(p.ks);
  m.exponent = float(p.exponent);
  assert_string_equal(check_material(m).c_str(), "");
  return m;
}

constexpr int kImage = 12;                  // kImage x kImage pixels
constexpr float kFov = 40.0f, kDistance = 3.0f;

// The camera at kDistance from the origin, looking at it from `tilt` radians off the
// +z axis (towards -y), up +y; tilt 0 is camera_looking_down.
CameraParams tilted_camera(double tilt) {
  CameraParams c = camera_looking_down(kDistance, kFov);
  c.position[1] = float(-kDistance * std::sin(tilt));
  c.position[2] = float(kDistance * std::cos(tilt));
  return c;
}

// Unit direction from the pixel centre's hit back to the camera: the pinhole ray
// forward + x' right + y' up with forward (0, sin, -cos) tilt, right +x, up (0, cos, sin).
void view_direction(int x, int y, double tilt, double wo[3]) {
  const double th = std::tan(0.5 * kFov * kPi / 180.0), tw = th;
  const double nx = (2.0 * (x + 0.5) / kImage - 1.0) * tw, ny = (1.0 - 2.0 * (y + 0.5) / kImage) * th;
  const double s = std::sin(tilt), c = std::cos(tilt);
  const double d[3] = {nx, s + ny * c, -c + ny * s};
  const double l = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  for (int a = 0; a < 3; ++a) wo[a] = -d[a] / l;
}

// The reference image: of_wo(wo) for each pixel's view direction.
template <class OfWo>
std::vector<double> reference_image(double tilt, const OfWo& of_wo) {
  std::vector<double> want(kImage * kImage);
  for (int y = 0; y < kImage; ++y)
    for (int x = 0; x < kImage; ++x) {
      double wo[3];
      view_direction(x, y, tilt, wo);
      want[y * kImage + x] = of_wo(wo);
    }
  return want;
}

Framebuffer render(const TestScene& s, const Variant& v, bool mis, uint32_t seed = 0, int threads = 0,
                   double tilt = 0.0) {
  Framebuffer fb(kImage, kImage, kAovNone);
  RenderParams params;
  params.environment_mis = mis;
  params.seed = seed;
  params.max_depth = 0;
  RenderOptions options;
  options.kernels = isa_kernels_named(v.isa);
  options.packet_width = v.width;
  const CameraParams cam = tilted_camera(tilt);
  if (threads > 0) {
    tbb::task_arena arena(threads);
    arena.execute([&] { render_frame(s.rs, cam, params, fb, options); });
  } else {
    render_frame(s.rs, cam, params, fb, options);
  }
  return fb;
}

std::shared_ptr<EnvironmentLight> uniform_environment(float le, uint32_t samples) {
  std::vector<float> texels(16 * 8 * 4, le);
  EnvironmentParams ep;
  ep.samples = samples;
  return std::make_shared<EnvironmentLight>(16, 8, texels.data(), ep);
}

// White furnace: every pixel of a glossy plane shows Le * albedo(wo) within 4%
// (256 environment + 128 BRDF samples per pixel: the worst pixel measured 1.7%, kd
// 0.3, n 40), the mean over the image within 0.3% (measured at most 0.056%). The
// view angles reach 75 degrees from the normal (tilt 0.9 rad plus half the 40 degree
// field of view). CORAY_TEST_VERBOSE=1 prints the errors.
void test_white_furnace_glossy(void**) {
  const float Le = 1.0f;
  const Phong materials[] = {{0.0, 0.95, 8.0}, {0.0, 0.95, 100.0}, {0.0, 0.95, 1000.0}, {0.3, 0.6, 40.0}};
  const double tilts[] = {0.0, 0.5, 0.9};
  for (const Phong& m : materials)
    for (const double tilt : tilts) {
      TestScene s;
      s.rs.materials = {default_material(), phong_material(m)};
      s.add(quad_z(60.0f), 1);
      s.rs.environment = uniform_environment(Le, 256);
      s.commit();
      const double n[3] = {0.0, 0.0, 1.0};
      const std::vector<double> want =
          reference_image(tilt, [&](const double wo[3]) { return Le * phong_albedo(m, wo, n); });
      for (const Variant& v : render_variants()) {
        const Framebuffer fb = render(s, v, true, 0, 0, tilt);
        double sum = 0.0, want_sum = 0.0, worst = 0.0;
        for (int y = 0; y < kImage; ++y)
          for (int x = 0; x < kImage; ++x) {
            const float* p = fb.pixel(x, y);
            assert_true(p[3] == 1.0f);
            const double w = want[y * kImage + x];
            worst = std::max(worst, std::fabs(p[1] - w) / w);
            sum += p[1], want_sum += w;
          }
        const double mean_err = std::fabs(sum - want_sum) / want_sum;
        if (getenv("CORAY_TEST_VERBOSE"))
          std::fprintf(stderr, "furnace kd %g ks %g n %g tilt %g [%s W=%d]: worst pixel %.4g, mean %.4g\n", m.kd, m.ks,
                       m.exponent, tilt, v.isa, v.width, worst, mean_err);
        if (worst > 0.04 || mean_err > 0.003) {
          std::fprintf(stderr, "furnace kd %g ks %g n %g tilt %g [%s W=%d]: worst pixel %.4g, mean %.4g\n", m.kd, m.ks,
                       m.exponent, tilt, v.isa, v.width, worst, mean_err);
          fail();
        }
      }
    }
}

// A 48 x 24 map of radiance 0.05 with a patch of `radiance` covering texel rows
// [j0, j1) and columns [i0, i1). The world zenith +z is the env frame's theta = 90
// degrees, phi = 180 degrees: row 12, column 24.
constexpr int kMapW = 48, kMapH = 24;
std::shared_ptr<EnvironmentLight> patch_environment(uint32_t samples, int j0, int j1, int i0, int i1, float radiance) {
  std::vector<float> texels(kMapW * kMapH * 4, 0.05f);
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i)
      for (int c = 0; c < 3; ++c) texels[(j * kMapW + i) * 4 + c] = radiance;
  EnvironmentParams ep;
  ep.samples = samples;
  return std::make_shared<EnvironmentLight>(kMapW, kMapH, texels.data(), ep);
}
// A hot 2 x 2 texel patch of 400 cd/m^2 (0.066 sr, 17 degrees from +z).
std::shared_ptr<EnvironmentLight> hot_patch_environment(uint32_t samples) {
  return patch_environment(samples, 9, 11, 24, 26, 400.0f);
}
// A bright 4 x 6 texel region of 50 cd/m^2 (0.41 sr) about +z.
std::shared_ptr<EnvironmentLight> bright_region_environment(uint32_t samples) {
  return patch_environment(samples, 9, 13, 21, 27, 50.0f);
}

// Integral of f_cos(wi) L(wi) over the sphere: midpoint rule on a grid aligned with
// the map's texels, sub x sub points per texel (L exact per point: piecewise constant).
template <class FCos>
double sphere_integral(const EnvironmentLight& env, int sub, const FCos& f_cos) {
  const int nt = kMapH * sub, np = kMapW * sub;
  double sum = 0.0;
  for (int j = 0; j < nt; ++j) {
    const double theta = (j + 0.5) * kPi / nt;
    const double st = std::sin(theta), ct = std::cos(theta);
    for (int i = 0; i < np; ++i) {
      const double phi = (i + 0.5) * 2.0 * kPi / np;
      const double wi[3] = {st * std::sin(phi), ct, -st * std::cos(phi)};
      const double fc = f_cos(wi);
      if (fc == 0.0) continue;
      const float d[3] = {float(wi[0]), float(wi[1]), float(wi[2])};
      float rgb[3];
      env.radiance(d, rgb);
      sum += fc * rgb[1] * st;
    }
  }
  return sum * (kPi / nt) * (2.0 * kPi / np);
}

struct Errors {
  double bias = 0.0;  // |mean estimate - mean reference| / mean reference
  double rmse = 0.0;  // RMSE over pixels and seeds / mean reference
};

// Error of the plane's image against `want` over `seeds` seeds.
Errors image_errors(const TestScene& s, const Variant& v, bool mis, const std::vector<double>& want, int seeds) {
  double sum = 0.0, want_sum = 0.0, sq = 0.0;
  for (int seed = 0; seed < seeds; ++seed) {
    const Framebuffer fb = render(s, v, mis, uint32_t(seed) * 7919u + 1u);
    for (int y = 0; y < kImage; ++y)
      for (int x = 0; x < kImage; ++x) {
        const double got = fb.pixel(x, y)[1], w = want[y * kImage + x];
        sum += got, want_sum += w, sq += (got - w) * (got - w);
      }
  }
  const double count = double(seeds) * kImage * kImage;
  return {std::fabs(sum - want_sum) / want_sum, std::sqrt(sq / count) / (want_sum / count)};
}

// A glossy plane (normal +z) seen from above under the hot patch and the bright
// region, 16 environment samples per pixel (MIS: + 8 BRDF samples), 8 seeds; RMSE
// over pixels and seeds relative to the mean reference, MIS / environment alone
// (scalar W=1 and the last variant, AVX-512 W=16 here, gave the same to 3 digits):
//   n 1000, bright region     0.075 / 1.36   (ratio 0.055; asserted < 0.2)
//   n 1000, hot patch         0.25  / 0.50   (0.51; < 0.75)
//   n 200, bright region      0.089 / 0.27   (0.33; < 0.6)
//   n 64, bright region       0.080 / 0.100  (0.80; < 0.9)
//   kd 0.3 n 4, bright region 0.036 / 0.035  (1.03; < 1.15)
//   kd 0.3 n 4, hot patch     0.035 / 0.034  (1.04; < 1.15)
//   kd 0.3 ks 0.6 n 64, bright region 0.073 / 0.092 (0.79; < 0.9)
//   kd 0.3 ks 0.6 n 200, bright region 0.081 / 0.243 (0.34; < 0.5)
// Only the specular lobe takes part in MIS (the diffuse part keeps the environment
// samples alone): weighing the whole BRDF, with a cosine part in the BRDF samples'
// mixture, measured 1.10, 1.09, 1.21 and 0.58 on the kd 0.3 rows.
// Bias of MIS (|mean - reference| / reference) at most 0.004, asserted < 0.02; the
// reference quadrature converges to better than that (40 x 40 points per texel for
// n 1000). Environment alone misses the dim sky on the narrow lobes (no sample
// leaves the bright part), hence its 1.36.
void test_patch_glossy(void**) {
  struct Case {
    const char* what;
    std::shared_ptr<EnvironmentLight> env;
    Phong m;
    int sub;             // reference quadrature points per texel side
    double max_ratio;    // RMSE(MIS) / RMSE(environment alone) asserted
  };
  const Case cases[] = {
      {"narrow lobe (n 1000), bright region", bright_region_environment(16), {0.0, 0.95, 1000.0}, 40, 0.2},
      {"narrow lobe (n 1000), hot patch", hot_patch_environment(16), {0.0, 0.95, 1000.0}, 40, 0.75},
      {"medium lobe (n 200), bright region", bright_region_environment(16), {0.0, 0.95, 200.0}, 24, 0.6},
      {"medium lobe (n 64), bright region", bright_region_environment(16), {0.0, 0.95, 64.0}, 16, 0.9},
      {"wide lobe (kd 0.3, n 4), bright region", bright_region_environment(16), {0.3, 0.5, 4.0}, 12, 1.15},
      {"wide lobe (kd 0.3, n 4), hot patch", hot_patch_environment(16), {0.3, 0.5, 4.0}, 12, 1.15},
      {"kd 0.3, ks 0.6, n 64, bright region", bright_region_environment(16), {0.3, 0.6, 64.0}, 16, 0.9},
      {"kd 0.3, ks 0.6, n 200, bright region", bright_region_environment(16), {0.3, 0.6, 200.0}, 24, 0.5},
  };
  const std::vector<Variant> all = render_variants();
  const Variant tested[2] = {all.front(), all.back()};
  for (const Case& c : cases) {
    TestScene s;
    s.rs.materials = {default_material(), phong_material(c.m)};
    s.add(quad_z(60.0f), 1);
    s.rs.environment = c.env;
    s.commit();
    const double n[3] = {0.0, 0.0, 1.0};
    const std::vector<double> want = reference_image(0.0, [&](const double wo[3]) {
      return sphere_integral(*c.env, c.sub, [&](const double wi[3]) { return phong_f_cos(c.m, wi, wo, n); });
    });
    for (const Variant& v : tested) {
      const Errors mis = image_errors(s, v, true, want, 8), alone = image_errors(s, v, false, want, 8);
      std::fprintf(stderr, "%s [%s W=%d]: RMSE MIS %.4g, environment alone %.4g (ratio %.3g); bias %.3g, %.3g\n",
                   c.what, v.isa, v.width, mis.rmse, alone.rmse, mis.rmse / alone.rmse, mis.bias, alone.bias);
      assert_true(mis.bias < 0.02);
      assert_true(mis.rmse < c.max_ratio * alone.rmse);
    }
  }
}

// A tabulated Ward table (alpha 0.15; its BRDF samples are cosine-weighted) under
// the hot patch: MIS equals the integral of the table's reference f (double,
// BrdfTable::evaluate) within 2% (bias measured 2e-5), and is not noisier than
// environment sampling alone by more than 20%. Measured: RMSE 0.046 MIS, 0.045 alone
// (ratio 1.03; 1.03 too under the bright region): cosine sampling does not follow
// a narrow table lobe, so the gain a table-driven sampler would bring is not here.
void test_hot_patch_tabulated(void**) {
  WardParams p;
  p.rho_d[0] = p.rho_d[1] = p.rho_d[2] = 0.2;
  p.rho_s[0] = p.rho_s[1] = p.rho_s[2] = 0.3;
  p.alpha_x = p.alpha_y = 0.15;
  auto table = std::make_shared<const BrdfTable>(tabulate_brdf(
      BrdfTableKind::kIsotropic, brdf_isotropic_grid(24, 33),
      [p](const double wi[3], const double wo[3]) { return ward_brdf(p, wi, wo); }, "ward"));
  MaterialParams m;
  m.type = MaterialType::kTabulated;
  m.brdf = table;
  assert_string_equal(check_material(m).c_str(), "");
  const std::shared_ptr<EnvironmentLight> env = hot_patch_environment(16);
  TestScene s;
  s.rs.materials = {default_material(), m};
  s.add(quad_z(60.0f), 1);
  s.rs.environment = env;
  s.commit();
  // The local frame of the plane: normal +z, tangent +x (quad_z's dp/du).
  const std::vector<double> want = reference_image(0.0, [&](const double wo[3]) {
    return sphere_integral(*env, 12, [&](const double wi[3]) {
      return wi[2] > 0.0 ? table->evaluate(wi, wo)[1] * wi[2] : 0.0;
    });
  });
  const Variant v = render_variants().back();
  const Errors mis = image_errors(s, v, true, want, 8), alone = image_errors(s, v, false, want, 8);
  std::fprintf(stderr, "hot patch ward [%s W=%d]: RMSE MIS %.4g, environment alone %.4g (ratio %.3g); bias %.3g, %.3g\n",
               v.isa, v.width, mis.rmse, alone.rmse, mis.rmse / alone.rmse, mis.bias, alone.bias);
  assert_true(mis.bias < 0.02);
  assert_true(mis.rmse < 1.2 * alone.rmse);
}

// The MIS image is the same bits at 1 and 2 threads.
void test_deterministic_threads(void**) {
  TestScene s;
  s.rs.materials = {default_material(), phong_material({0.2, 0.7, 60.0})};
  s.add(quad_z(60.0f), 1);
  s.rs.environment = hot_patch_environment(8);
  s.commit();
  for (const Variant& v : render_variants()) {
    const Framebuffer a = render(s, v, true, 5, 1, 0.3), b = render(s, v, true, 5, 2, 0.3);
    for (int y = 0; y < kImage; ++y)
      for (int x = 0; x < kImage; ++x) assert_memory_equal(a.pixel(x, y), b.pixel(x, y), 4 * sizeof(float));
  }
}

}  // namespace

// Secondary-ray origins on large triangles: a Lambert quad of side 120 tilted 0.5 rad,
// seen near the world origin, under a uniform environment reflects rho Le at every
// pixel, in both triangle modes. The points are interpolated from vertices 60 units
// out, so their rounding is that of the vertices, not of |p| (< 1.2 here); with the
// shadow rays' origins offset only by Waechter and Binder's |p|-relative step the
// watertight test found the quad itself in front of 11% of them (mean 0.4445 instead
// of 0.5, 24 of 144 pixels below 0.4). Worst pixel measured 0.57% off (256 samples).
void test_furnace_large_tilted_quad(void**) {
  const float rho = 0.5f;
  for (int robust = 0; robust < 2; ++robust) {
    TestScene s;
    s.rs.materials = {default_material(), lambert(rho)};
    MeshSpec q = quad_z(60.0f);
    const float a = 0.5f, c = std::cos(a), sn = std::sin(a);
    for (size_t i = 0; i < q.positions.size(); i += 3) {
      const float y = q.positions[i + 1], z = q.positions[i + 2];
      q.positions[i + 1] = c * y - sn * z;
      q.positions[i + 2] = sn * y + c * z;
    }
    s.add(q, 1);
    s.rs.environment = uniform_environment(1.0f, 256);
    s.accel = build_scene_accel(s.inputs.data(), s.inputs.size(), robust != 0);
    s.rs.accel = s.accel.get();
    finalize_render_scene(s.rs);
    for (const Variant& v : render_variants()) {
      const Framebuffer fb = render(s, v, true, 0, 0, 0.5);
      double worst = 0.0;
      for (int y = 0; y < kImage; ++y)
        for (int x = 0; x < kImage; ++x) worst = std::max(worst, std::fabs(double(fb.pixel(x, y)[1]) - rho) / rho);
      if (getenv("CORAY_TEST_VERBOSE") || worst > 0.02)
        std::fprintf(stderr, "tilted quad, %s triangles [%s W=%d]: worst pixel %.4g\n",
                     robust ? "watertight" : "projection", v.isa, v.width, worst);
      assert_true(worst <= 0.02);
    }
  }
}

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test(test_white_furnace_glossy),
      cmocka_unit_test(test_furnace_large_tilted_quad),
      cmocka_unit_test(test_patch_glossy),
      cmocka_unit_test(test_hot_patch_tabulated),
      cmocka_unit_test(test_deterministic_threads),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
