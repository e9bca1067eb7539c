// The specialised shading kernels (render_kernels.h): the pick of the smallest one that
// holds a scene's features, and for a scene of each class (Phong under point lights;
// textures, a mirror, glass and transparency; area lights, an environment and a
// tabulated BRDF) the same image as the general kernel, to float rounding.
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

void test_pick(void**) {
  assert_int_equal(specialised_kernel_for(kFeatureOmni), 0);
  assert_int_equal(specialised_kernel_for(kFeatureOmni | kFeatureSpecular | kFeatureGoniometric), 0);
  assert_int_equal(specialised_kernel_for(kFeatureSpot | kFeatureTextures), 1);
  assert_int_equal(specialised_kernel_for(kFeatureOmni | kFeatureMirror | kFeatureRefraction), 1);
  assert_int_equal(specialised_kernel_for(kFeatureRectangle | kFeatureEnvironment | kFeatureTabulated), 2);
  // Area lights with mirrors fit none: the general kernel.
  assert_int_equal(specialised_kernel_for(kFeatureDisk | kFeatureMirror), -1);
  assert_int_equal(specialised_kernel_for(0), 0);
}

void expect_same_image(const TestScene& s, const char* what, int expected_kernel) {
  assert_int_equal(specialised_kernel_for(s.rs.features), expected_kernel);
  CameraParams cam;
  cam.position[0] = 0.3f, cam.position[1] = 1.0f, cam.position[2] = 4.0f;
  cam.look_at[0] = 0.0f, cam.look_at[1] = 0.0f, cam.look_at[2] = 0.0f;
  RenderParams params;
  params.samples_per_pixel = 2;
  params.max_depth = 3;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const RenderKernels* k = family_kernels(isa, &IsaKernels::render);
    if (!k) continue;
    Framebuffer a(40, 30, kAovNone), b(40, 30, kAovNone);
    RenderOptions options;
    options.kernels = isa_kernels_named(isa);
    render_frame(s.rs, cam, params, a, options);
    options.general_kernel = true;
    render_frame(s.rs, cam, params, b, options);
    double sum = 0.0;
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x)
        for (int c = 0; c < 4; ++c) {
          sum += a.pixel(x, y)[c];
          // The same operations in both kernels; in the lighting scene the SSE4 build
          // was seen to differ by one float ulp in a pixel (an operation the compiler
          // evaluates differently once the surrounding code is gone), so the images
          // must agree to float rounding, not bit for bit.
          const float ga = a.pixel(x, y)[c], gb = b.pixel(x, y)[c];
          if (std::fabs(ga - gb) > 4e-7f * std::fabs(gb)) {
            std::fprintf(stderr, "%s [%s]: pixel (%d, %d) channel %d: specialised %.9g, general %.9g\n", what, isa, x,
                         y, c, a.pixel(x, y)[c], b.pixel(x, y)[c]);
            fail();
          }
        }
    assert_true(sum > 0.0);  // the scene is lit
  }
}

LightParams omni_at(float x, float y, float z) {
  LightParams l;
  l.position[0] = x, l.position[1] = y, l.position[2] = z;
  return l;
}

void test_direct_scene(void**) {
  TestScene s;
  MaterialParams glossy;
  glossy.diffuse[0] = 0.5f, glossy.specular[0] = glossy.specular[1] = glossy.specular[2] = 0.3f;
  s.rs.materials = {default_material(), glossy};
  s.add(quad_z(5.0f), 0);
  const float up[3] = {0.0f, 0.0f, 0.6f};
  s.add(sphere(0.5f, 24, 12), 1, up);
  s.rs.lights = {omni_at(1, 1, 3)};
  s.commit();
  expect_same_image(s, "direct", 0);
}

void test_whitted_scene(void**) {
  TestScene s;
  MaterialParams mirror, glass, veil;
  mirror.type = MaterialType::kMirror;
  mirror.specular[0] = mirror.specular[1] = mirror.specular[2] = 0.9f;
  glass.type = MaterialType::kDielectric;
  veil.opacity = 0.4f;
  s.rs.materials = {default_material(), mirror, glass, veil};
  s.add(quad_z(5.0f), 1);
  const float a[3] = {-0.7f, 0.0f, 0.6f}, b[3] = {0.7f, 0.0f, 0.6f}, c[3] = {0.0f, 0.8f, 0.6f};
  s.add(sphere(0.5f, 24, 12), 2, a);
  s.add(sphere(0.4f, 24, 12), 3, b, true);
  s.add(sphere(0.3f, 24, 12), 0, c);
  LightParams spot = omni_at(0, 0, 3);
  spot.type = LightType::kSpot;
  spot.outer_angle = 0.9f, spot.inner_angle = 0.6f;
  s.rs.lights = {spot, omni_at(-2, 1, 2)};
  s.commit();
  expect_same_image(s, "whitted", 1);
}

void test_lighting_scene(void**) {
  TestScene s;
  WardParams w;
  auto table = std::make_shared<const BrdfTable>(tabulate_brdf(
      BrdfTableKind::kIsotropic, brdf_isotropic_grid(10, 9),
      [w](const double wi[3], const double wo[3]) { return ward_brdf(w, wi, wo); }, "ward"));
  MaterialParams tab;
  tab.type = MaterialType::kTabulated;
  tab.brdf = table;
  s.rs.materials = {default_material(), tab};
  s.add(quad_z(5.0f), 0);
  const float up[3] = {0.0f, 0.0f, 0.6f};
  s.add(sphere(0.5f, 24, 12), 1, up);
  LightParams rect = omni_at(-0.5f, 0.5f, 2.5f);
  rect.type = LightType::kRectangle;
  rect.edge_v[1] = -1.0f;  // facing down (edge_u x edge_v = -z), towards the scene
  rect.samples = 4;
  std::vector<float> sky(8 * 4 * 4, 0.3f);
  EnvironmentParams ep;
  ep.samples = 4;
  s.rs.environment = std::make_shared<EnvironmentLight>(8, 4, sky.data(), ep);
  s.rs.lights = {rect};
  s.commit();
  expect_same_image(s, "lighting", 2);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_pick),
      cmocka_unit_test(test_direct_scene),
      cmocka_unit_test(test_whitted_scene),
      cmocka_unit_test(test_lighting_scene),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
