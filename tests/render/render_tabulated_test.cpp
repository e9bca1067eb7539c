// Tabulated-BRDF materials in the renderer, for every ISA and packet width the CPU
// runs: a plane under an omni light must show L = f(wi, wo) E with f the table's
// scalar reference (BrdfTable::evaluate) in the local frame (normal +z, tangent dp/du)
// and E = I cos / r^2, for an isotropic Ward table and an anisotropic one (turning the
// texture coordinates turns its highlight); a white furnace (uniform environment)
// returns the table's directional albedo and never more than the light it receives;
// a Lambert table matches the Phong material of the same albedo.
#include <algorithm>
#include <cmath>
#include <cstdio>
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

// The kernels under test: render_variants() (render_fixtures.h).
std::vector<Variant> variants() { return render_variants(); }

Framebuffer render(const TestScene& s, const CameraParams& cam, int w, int h, const Variant& v) {
  Framebuffer fb(w, h, kAovNone);
  RenderOptions options;
  options.kernels = isa_kernels_named(v.isa);
  options.packet_width = v.width;
  render_frame(s.rs, cam, RenderParams{}, fb, options);
  return fb;
}

MaterialParams tabulated(std::shared_ptr<const BrdfTable> table) {
  MaterialParams m;
  m.type = MaterialType::kTabulated;
  m.brdf = std::move(table);
  assert_string_equal(check_material(m).c_str(), "");
  return m;
}

std::shared_ptr<const BrdfTable> ward_isotropic_table() {
  WardParams p;
  p.rho_d[0] = 0.3, p.rho_d[1] = 0.2, p.rho_d[2] = 0.1;
  p.rho_s[0] = p.rho_s[1] = p.rho_s[2] = 0.15;
  p.alpha_x = p.alpha_y = 0.25;
  return std::make_shared<const BrdfTable>(tabulate_brdf(
      BrdfTableKind::kIsotropic, brdf_isotropic_grid(24, 33),
      [p](const double wi[3], const double wo[3]) { return ward_brdf(p, wi, wo); }, "ward"));
}

std::shared_ptr<const BrdfTable> ward_anisotropic_table() {
  WardParams p;
  p.rho_d[0] = p.rho_d[1] = p.rho_d[2] = 0.1;
  p.rho_s[0] = p.rho_s[1] = p.rho_s[2] = 0.2;
  p.alpha_x = 0.1, p.alpha_y = 0.45;
  return std::make_shared<const BrdfTable>(tabulate_brdf(
      BrdfTableKind::kAnisotropic, brdf_anisotropic_uniform_grid(17, 17, 17, 33),
      [p](const double wi[3], const double wo[3]) { return ward_brdf(p, wi, wo); }, "ward aniso"));
}

// Pixels of the plane z = 0 (tangent `tangent`, normal +z) under an omni light at
// `light` against the reference f(wi, wo) I cos / r^2 (green channel).
void check_plane(const TestScene& s, const float light[3], float intensity, const BrdfTable& table,
                 const float tangent[3], const char* what) {
  const CameraParams cam = camera_looking_down(2.0f, 60.0f);
  const int w = 37, h = 29;
  const float bitangent[3] = {-tangent[1], tangent[0], 0.0f};  // z x t
  double peak = 0.0;
  for (int64_t i = 0; i < table.node_count(); ++i) peak = std::max(peak, double(table.node_rgb(i)[1]));
  for (const Variant& v : variants()) {
    const Framebuffer fb = render(s, cam, w, h, v);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float p[3];
        pixel_on_plane(cam, w, h, x, y, p);
        float to_light[3], to_eye[3];
        for (int a = 0; a < 3; ++a) to_light[a] = light[a] - p[a], to_eye[a] = cam.position[a] - p[a];
        const float r2 = to_light[0] * to_light[0] + to_light[1] * to_light[1] + to_light[2] * to_light[2];
        const float rl = std::sqrt(r2);
        const float re = std::sqrt(to_eye[0] * to_eye[0] + to_eye[1] * to_eye[1] + to_eye[2] * to_eye[2]);
        float wi[3], wo[3];
        const float* axes[3] = {tangent, bitangent, nullptr};
        for (int a = 0; a < 2; ++a) {
          wi[a] = (to_light[0] * axes[a][0] + to_light[1] * axes[a][1] + to_light[2] * axes[a][2]) / rl;
          wo[a] = (to_eye[0] * axes[a][0] + to_eye[1] * axes[a][1] + to_eye[2] * axes[a][2]) / re;
        }
        wi[2] = to_light[2] / rl, wo[2] = to_eye[2] / re;
        const double want = table.evaluate(wi, wo)[1] * intensity * wi[2] / r2;
        const double got = fb.pixel(x, y)[1];
        // The packet lookup's angle error (1e-6 rad, brdf_table_eval.h) and the
        // pixel's position rounding move the value by far less than 1e-3 of the peak.
        const double tol = 2e-3 * want + 1e-3 * peak * intensity / r2;
        if (std::fabs(got - want) > tol) {
          std::fprintf(stderr, "%s [%s W=%d] pixel (%d, %d): got %.7g, want %.7g\n", what, v.isa, v.width, x, y, got,
                       want);
          fail();
        }
      }
  }
}

void test_isotropic_table_under_point_light(void**) {
  const std::shared_ptr<const BrdfTable> table = ward_isotropic_table();
  TestScene s;
  s.rs.materials = {default_material(), tabulated(table)};
  s.add(quad_z(100.0f), 1);
  LightParams l;
  const float light[3] = {0.4f, -0.3f, 1.2f};
  for (int a = 0; a < 3; ++a) l.position[a] = light[a];
  l.intensity = 50.0f;
  s.rs.lights = {l};
  s.commit();
  assert_true((s.rs.features & kFeatureTabulated) && !(s.rs.features & kFeatureAnisotropic));
  const float tangent[3] = {1, 0, 0};  // any: the isotropic table does not depend on it
  check_plane(s, light, l.intensity, *table, tangent, "isotropic ward");
}

void test_anisotropic_table_follows_the_texture_coordinates(void**) {
  const std::shared_ptr<const BrdfTable> table = ward_anisotropic_table();
  LightParams l;
  const float light[3] = {0.5f, 0.2f, 1.0f};
  for (int a = 0; a < 3; ++a) l.position[a] = light[a];
  l.intensity = 30.0f;
  // quad_z's u grows along +x: tangent +x.
  TestScene s;
  s.rs.materials = {default_material(), tabulated(table)};
  s.add(quad_z(100.0f), 1);
  s.rs.lights = {l};
  s.commit();
  assert_true(s.rs.features & kFeatureAnisotropic);
  const float tx[3] = {1, 0, 0};
  check_plane(s, light, l.intensity, *table, tx, "anisotropic, u along +x");
  // The same plane with u along +y (uv turned by 90 degrees): tangent +y.
  MeshSpec turned = quad_z(100.0f);
  // Vertices (-h,-h), (h,-h), (h,h), (-h,h): u = (y + h) / 2h, v = (x + h) / 2h.
  turned.texcoords = {0, 0, 0, 1, 1, 1, 1, 0};
  TestScene t;
  t.rs.materials = {default_material(), tabulated(table)};
  t.add(turned, 1);
  t.rs.lights = {l};
  t.commit();
  const float ty[3] = {0, 1, 0};
  check_plane(t, light, l.intensity, *table, ty, "anisotropic, u along +y");
  // The highlight really turned: the two images differ.
  const CameraParams cam = camera_looking_down(2.0f, 60.0f);
  const Framebuffer a = render(s, cam, 37, 29, variants()[0]), b = render(t, cam, 37, 29, variants()[0]);
  double diff = 0.0, sum = 0.0;
  for (int y = 0; y < 29; ++y)
    for (int x = 0; x < 37; ++x) diff += std::fabs(a.pixel(x, y)[1] - b.pixel(x, y)[1]), sum += a.pixel(x, y)[1];
  assert_true(diff > 0.1 * sum);
}

// White furnace: a sphere in a uniform environment of radiance Le returns
// Le x directional albedo(wo), which the table gives exactly for its interpolant
// (brdf_table.h); nothing exceeds Le.
void test_white_furnace_energy(void**) {
  const float Le = 2.0f;
  for (int which = 0; which < 2; ++which) {
    std::shared_ptr<const BrdfTable> table;
    if (which == 0) {
      LambertParams p;
      p.albedo[0] = p.albedo[1] = p.albedo[2] = 0.85;
      table = std::make_shared<const BrdfTable>(tabulate_brdf(
          BrdfTableKind::kIsotropic, brdf_isotropic_grid(8, 9),
          [p](const double wi[3], const double wo[3]) { return lambert_brdf(p, wi, wo); }, "lambert"));
    } else {
      table = ward_isotropic_table();
    }
    TestScene s;
    s.rs.materials = {default_material(), tabulated(table)};
    s.add(sphere(1.0f, 96, 48), 1);
    std::vector<float> texels(16 * 8 * 4, Le);
    EnvironmentParams ep;
    ep.samples = 256;
    s.rs.environment = std::make_shared<EnvironmentLight>(16, 8, texels.data(), ep);
    s.commit();
    CameraParams cam;
    cam.position[0] = 0.0f, cam.position[1] = 0.0f, cam.position[2] = 4.0f;
    cam.vertical_fov_degrees = 40.0f;
    const int w = 24, h = 24;
    for (const Variant& v : variants()) {
      const Framebuffer fb = render(s, cam, w, h, v);
      double sum = 0.0, want_sum = 0.0;
      int hits = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const float* p = fb.pixel(x, y);
          if (p[3] == 0.0f) continue;
          // wo in the local frame: the sphere's normal at the hit, towards the camera.
          CameraParams c = cam;
          const float th = std::tan(0.5f * c.vertical_fov_degrees * 3.14159265f / 180.0f);
          const double d[3] = {(2.0 * (x + 0.5) / w - 1.0) * th, (1.0 - 2.0 * (y + 0.5) / h) * th, -1.0};
          const double dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
          const double dir[3] = {d[0] / dl, d[1] / dl, d[2] / dl};
          const double b = 4.0 * dir[2], disc = b * b - (16.0 - 1.0);
          if (disc <= 0.0) continue;  // a silhouette pixel: skip
          const double t = -b - std::sqrt(disc);
          const double n[3] = {t * dir[0], t * dir[1], 4.0 + t * dir[2]};
          const double cos_o = -(n[0] * dir[0] + n[1] * dir[1] + n[2] * dir[2]);
          if (cos_o < 0.2) continue;  // grazing: the pixel mixes very different albedos
          const double wo[3] = {std::sqrt(std::max(0.0, 1.0 - cos_o * cos_o)), 0.0, cos_o};
          const double want = Le * table->directional_albedo(wo)[1];
          if (p[1] > Le * 1.03f || std::fabs(p[1] - want) > 0.03 * want) {
            std::fprintf(stderr, "furnace %s [%s W=%d] pixel (%d, %d): %.6g, want %.6g\n", table->name().c_str(),
                         v.isa, v.width, x, y, p[1], want);
            fail();
          }
          sum += p[1], want_sum += want, ++hits;
        }
      assert_true(hits > w * h / 5);
      if (std::fabs(sum - want_sum) > 0.005 * want_sum) {
        std::fprintf(stderr, "furnace %s [%s W=%d]: mean %.6g, want %.6g\n", table->name().c_str(), v.isa, v.width,
                     sum / hits, want_sum / hits);
        fail();
      }
    }
  }
}

// A Lambert table of albedo rho renders as the Phong material of diffuse rho
// (f = rho / pi both), up to the table's float rounding.
void test_lambert_table_matches_phong(void**) {
  LambertParams p;
  p.albedo[0] = 0.5, p.albedo[1] = 0.7, p.albedo[2] = 0.2;
  auto table = std::make_shared<const BrdfTable>(tabulate_brdf(
      BrdfTableKind::kIsotropic, brdf_isotropic_grid(6, 5),
      [p](const double wi[3], const double wo[3]) { return lambert_brdf(p, wi, wo); }, "lambert"));
  MaterialParams phong;
  phong.diffuse[0] = 0.5f, phong.diffuse[1] = 0.7f, phong.diffuse[2] = 0.2f;
  LightParams l;
  l.position[0] = 0.2f, l.position[1] = 0.1f, l.position[2] = 1.0f;
  TestScene a, b;
  a.rs.materials = {default_material(), tabulated(table)};
  b.rs.materials = {default_material(), phong};
  a.add(quad_z(10.0f), 1);
  b.add(quad_z(10.0f), 1);
  a.rs.lights = b.rs.lights = {l};
  a.commit();
  b.commit();
  const CameraParams cam = camera_looking_down(2.0f, 50.0f);
  for (const Variant& v : variants()) {
    const Framebuffer fa = render(a, cam, 20, 16, v), fb = render(b, cam, 20, 16, v);
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 20; ++x)
        for (int c = 0; c < 3; ++c) {
          const float ga = fa.pixel(x, y)[c], gb = fb.pixel(x, y)[c];
          if (std::fabs(ga - gb) > 1e-5f * gb + 1e-7f) {
            std::fprintf(stderr, "[%s W=%d] (%d, %d) channel %d: table %.7g, phong %.7g\n", v.isa, v.width, x, y, c,
                         ga, gb);
            fail();
          }
        }
  }
}

void test_check_material_refusals(void**) {
  MaterialParams m;
  m.type = MaterialType::kTabulated;
  assert_true(check_material(m).find("needs its BRDF table") != std::string::npos);
  m.brdf = ward_isotropic_table();
  m.diffuse_texture = 0;
  assert_true(check_material(m, 1).find("takes no texture") != std::string::npos);
  // A table reflecting more than it receives: Lambert of albedo 1.2.
  LambertParams p;
  p.albedo[0] = p.albedo[1] = p.albedo[2] = 1.2;
  m.diffuse_texture = -1;
  m.brdf = std::make_shared<const BrdfTable>(tabulate_brdf(
      BrdfTableKind::kIsotropic, brdf_isotropic_grid(4, 3),
      [p](const double wi[3], const double wo[3]) { return lambert_brdf(p, wi, wo); }, "hot"));
  assert_true(check_material(m).find("\"hot\" reflects 1.2") != std::string::npos);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_isotropic_table_under_point_light),
      cmocka_unit_test(test_anisotropic_table_follows_the_texture_coordinates),
      cmocka_unit_test(test_white_furnace_energy),
      cmocka_unit_test(test_lambert_table_matches_phong),
      cmocka_unit_test(test_check_material_refusals),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
