// The renderer against closed-form values, for every ISA and packet width the CPU
// runs: a Lambertian plane under omni, spot, parallel and directed lights
// (E = I cos(theta) / r^2, L = rho / pi * E), spot cone edges, shadows, attenuation by
// transparent surfaces, a mirror's image and a glass surface's Fresnel reflection.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "light/area_light_reference.h"
#include "isa_kernel_lookup.h"
#include "render/render_kernels.h"
#include "render_fixtures.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "test_util.h"

using namespace coray_test;

namespace {

constexpr float kPi = 3.14159265358979f;

// The kernels under test: render_variants() (render_fixtures.h).
std::vector<Variant> variants() { return render_variants(); }

Framebuffer render(const TestScene& s, const CameraParams& cam, int w, int h, const Variant& v, int spp = 1,
                   uint32_t aovs = kAovNone) {
  Framebuffer fb(w, h, aovs);
  RenderParams params;
  params.samples_per_pixel = spp;
  RenderOptions options;
  options.kernels = isa_kernels_named(v.isa);
  options.packet_width = v.width;
  render_frame(s.rs, cam, params, fb, options);
  return fb;
}

float luminance_at(const Framebuffer& fb, int x, int y) { return fb.pixel(x, y)[1]; }  // grey scenes: G

void expect_rel(float got, float want, float tol, const char* what, const Variant& v, int x, int y) {
  const float err = std::fabs(got - want) / std::max(std::fabs(want), 1e-6f);
  if (err > tol) {
    std::fprintf(stderr, "%s [%s W=%d] pixel (%d, %d): got %.7g, want %.7g (rel %.3g > %.3g)\n", what, v.isa, v.width,
                 x, y, got, want, err, tol);
    fail();
  }
}

// A large plane z = 0 of reflectance rho, seen from above.
TestScene lambert_plane(float rho) {
  TestScene s;
  s.rs.materials = {default_material(), lambert(rho)};
  s.add(quad_z(100.0f), 1);
  return s;
}

void test_omni_lambert(void**) {
  const float rho = 0.5f, I = 100.0f;
  const float light[3] = {0.3f, -0.2f, 1.5f};
  TestScene s = lambert_plane(rho);
  LightParams l;
  l.type = LightType::kOmni;
  for (int a = 0; a < 3; ++a) l.position[a] = light[a];
  l.intensity = I;
  s.rs.lights = {l};
  s.commit();
  const CameraParams cam = camera_looking_down(2.0f);
  const int w = 37, h = 29;
  for (const Variant& v : variants()) {
    const Framebuffer fb = render(s, cam, w, h, v);
    for (int y = 0; y < h; y += 4)
      for (int x = 0; x < w; x += 3) {
        float p[3];
        pixel_on_plane(cam, w, h, x, y, p);
        const float d[3] = {light[0] - p[0], light[1] - p[1], light[2] - p[2]};
        const float r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const float cos_theta = d[2] / std::sqrt(r2);
        const float E = I * cos_theta / r2;
        expect_rel(luminance_at(fb, x, y), rho / kPi * E, 0.01f, "omni", v, x, y);
      }
  }
}

void test_spot_edges(void**) {
  const float rho = 0.8f, I = 500.0f, height = 1.0f;
  const float inner = 20.0f * kPi / 180.0f, outer = 30.0f * kPi / 180.0f;
  TestScene s = lambert_plane(rho);
  LightParams l;
  l.type = LightType::kSpot;
  l.position[0] = 0, l.position[1] = 0, l.position[2] = height;
  l.direction[0] = 0, l.direction[1] = 0, l.direction[2] = -1;
  l.intensity = I;
  l.inner_angle = inner;
  l.outer_angle = outer;
  s.rs.lights = {l};
  s.commit();
  const CameraParams cam = camera_looking_down(2.0f, 60.0f);
  const int w = 64, h = 64;
  int inside = 0, outside = 0, between = 0;
  for (const Variant& v : variants()) {
    const Framebuffer fb = render(s, cam, w, h, v);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float p[3];
        pixel_on_plane(cam, w, h, x, y, p);
        const float r2 = p[0] * p[0] + p[1] * p[1] + height * height;
        const float angle = std::acos(height / std::sqrt(r2));
        const float full = rho / kPi * I * (height / std::sqrt(r2)) / r2;
        const float got = luminance_at(fb, x, y);
        if (angle < inner - 1e-3f) {
          expect_rel(got, full, 0.01f, "spot inside", v, x, y);
          ++inside;
        } else if (angle > outer + 1e-3f) {
          if (got != 0.0f) {
            std::fprintf(stderr, "spot outside [%s W=%d] (%d, %d): %g\n", v.isa, v.width, x, y, got);
            fail();
          }
          ++outside;
        } else {
          assert_true(got >= 0.0f && got <= full * 1.0001f);
          ++between;
        }
      }
  }
  assert_true(inside > 0 && outside > 0 && between > 0);
}

// A spot aimed obliquely at the plane: every pixel, the penumbra included, against
// I smoothstep(cos outer, cos inner, cos axis) cos(theta) / r^2 (the room's reading lamp
// is aimed so; its peers' references disagreed until the specular lobes were removed,
// and this pins coray's side of it).
void test_oblique_spot(void**) {
  const float rho = 0.7f, I = 300.0f;
  const double inner = 15.0 * kPi / 180.0, outer = 30.0 * kPi / 180.0;
  const double pos[3] = {0.2, -0.1, 1.0}, target[3] = {0.7, 0.35, 0.0};
  double axis[3] = {target[0] - pos[0], target[1] - pos[1], target[2] - pos[2]};
  const double len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  for (double& a : axis) a /= len;
  TestScene s = lambert_plane(rho);
  LightParams l;
  l.type = LightType::kSpot;
  for (int a = 0; a < 3; ++a) l.position[a] = float(pos[a]), l.direction[a] = float(axis[a]);
  l.intensity = I;
  l.inner_angle = float(inner);
  l.outer_angle = float(outer);
  s.rs.lights = {l};
  s.commit();
  const CameraParams cam = camera_looking_down(2.0f, 70.0f);
  const int w = 64, h = 64;
  const double co = std::cos(outer), ci = std::cos(inner);
  // The peak is at most I / (height^2): the closed form's scale for the tolerances.
  const double peak = rho / kPi * I / (pos[2] * pos[2]);
  for (const Variant& v : variants()) {
    const Framebuffer fb = render(s, cam, w, h, v);
    int lit = 0, penumbra = 0, dark = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float p[3];
        pixel_on_plane(cam, w, h, x, y, p);
        const double d[3] = {pos[0] - p[0], pos[1] - p[1], pos[2] - p[2]};
        const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], r = std::sqrt(r2);
        const double cos_axis = -(d[0] * axis[0] + d[1] * axis[1] + d[2] * axis[2]) / r;
        const double t = std::clamp((cos_axis - co) / (ci - co), 0.0, 1.0);
        const double want = rho / kPi * I * t * t * (3.0 - 2.0 * t) * (d[2] / r) / r2;
        const float got = luminance_at(fb, x, y);
        if (cos_axis < co - 1e-5) {
          if (got != 0.0f) {
            std::fprintf(stderr, "oblique spot outside [%s W=%d] (%d, %d): %g\n", v.isa, v.width, x, y, got);
            fail();
          }
          ++dark;
        } else if (want > 1e-3 * peak) {
          // 0.1% of the value, plus the falloff's slope times a cone cosine good to 1e-5
          // (the kernels' float normalizations, a few ulp of the cosine, move a pixel
          // near the outer edge by up to 0.25% of its small value).
          const double full = rho / kPi * I * (d[2] / r) / r2;
          const double slope = full * 6.0 * t * (1.0 - t) / (ci - co);
          const double tol = 1e-3 * want + slope * 1e-5;
          if (std::fabs(double(got) - want) > tol) {
            std::fprintf(stderr, "oblique spot [%s W=%d] (%d, %d): got %.7g, want %.7g (tolerance %.3g)\n", v.isa,
                         v.width, x, y, double(got), want, tol);
            fail();
          }
          ++(t < 1.0 ? penumbra : lit);
        }
      }
    assert_true(lit > 20 && penumbra > 20 && dark > 20);
  }
}

void test_parallel_and_directed(void**) {
  const float rho = 0.6f;
  for (int kind = 0; kind < 2; ++kind) {
    TestScene s = lambert_plane(rho);
    LightParams l;
    if (kind == 0) {
      l.type = LightType::kParallel;
      l.direction[0] = 0.5f, l.direction[1] = 0.0f, l.direction[2] = -1.0f;
      l.intensity = 1000.0f;  // lux
    } else {
      l.type = LightType::kDirected;
      l.position[0] = 0.2f, l.position[1] = 0.1f, l.position[2] = 1.0f;
      l.direction[0] = 0.3f, l.direction[1] = 0.0f, l.direction[2] = -1.0f;
      l.intensity = 200.0f;
      l.exponent = 3.0f;
    }
    s.rs.lights = {l};
    s.commit();
    const LightParams& fl = s.rs.lights[0];  // finalized: unit direction
    const CameraParams cam = camera_looking_down(2.0f);
    const int w = 33, h = 25;
    for (const Variant& v : variants()) {
      const Framebuffer fb = render(s, cam, w, h, v);
      for (int y = 0; y < h; y += 3)
        for (int x = 0; x < w; x += 4) {
          float want;
          if (kind == 0) {
            want = rho / kPi * 1000.0f * -fl.direction[2];
          } else {
            float p[3];
            pixel_on_plane(cam, w, h, x, y, p);
            const float d[3] = {fl.position[0] - p[0], fl.position[1] - p[1], fl.position[2] - p[2]};
            const float r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], r = std::sqrt(r2);
            const float cos_axis = -(d[0] * fl.direction[0] + d[1] * fl.direction[1] + d[2] * fl.direction[2]) / r;
            want = rho / kPi * 200.0f * std::pow(std::max(cos_axis, 0.0f), 3.0f) * (d[2] / r) / r2;
          }
          expect_rel(luminance_at(fb, x, y), want, 0.01f, kind == 0 ? "parallel" : "directed", v, x, y);
        }
    }
  }
}

// An opaque square between an omni light and the plane casts a shadow of exactly its
// projected size; a transparent one (opacity 0.25) lets 0.75 of the light through.
void test_shadows_and_transparency(void**) {
  for (int transparent = 0; transparent < 2; ++transparent) {
    TestScene s;
    MaterialParams blocker = lambert(0.5f);
    if (transparent) blocker.opacity = 0.25f;
    s.rs.materials = {default_material(), lambert(0.5f), blocker};
    s.add(quad_z(100.0f), 1);
    const float up[3] = {0.0f, 0.0f, 0.5f};
    s.add(quad_z(0.1f), 2, up, transparent != 0);  // z = 0.5, |x|, |y| <= 0.1
    LightParams l;
    l.position[0] = 0, l.position[1] = 0, l.position[2] = 1.0f;
    l.intensity = 100.0f;
    s.rs.lights = {l};
    s.commit();
    // Camera off to the side so it sees the plane under the blocker.
    CameraParams cam = camera_looking_down(3.0f, 30.0f);
    cam.position[0] = 0.0f;
    const int w = 41, h = 41;
    for (const Variant& v : variants()) {
      const Framebuffer fb = render(s, cam, w, h, v);
      int shadowed = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          float p[3];
          pixel_on_plane(cam, w, h, x, y, p);
          // The ray from the camera (0, 0, 3) to p crosses z = 0.5 at 5/6 of the way:
          // skip pixels whose view ray meets the blocker (they show the blocker).
          const float q = 5.0f / 6.0f;
          if (std::fabs(p[0] * q) <= 0.11f && std::fabs(p[1] * q) <= 0.11f) continue;
          const float r2 = p[0] * p[0] + p[1] * p[1] + 1.0f;
          const float full = 0.5f / kPi * 100.0f * (1.0f / std::sqrt(r2)) / r2;
          // Shadow of the blocker (light at height 1, blocker at 0.5): |x|, |y| <= 0.2.
          const bool in_shadow = std::fabs(p[0]) < 0.19f && std::fabs(p[1]) < 0.19f;
          const bool near_edge = std::fabs(std::fabs(p[0]) - 0.2f) < 0.02f || std::fabs(std::fabs(p[1]) - 0.2f) < 0.02f;
          if (near_edge) continue;
          const float want = in_shadow ? (transparent ? 0.75f * full : 0.0f) : full;
          if (in_shadow) ++shadowed;
          if (want == 0.0f)
            assert_true(luminance_at(fb, x, y) == 0.0f);
          else
            expect_rel(luminance_at(fb, x, y), want, 0.01f, transparent ? "transparent shadow" : "shadow", v, x, y);
        }
      assert_true(shadowed > 0);
    }
  }
}

// Shadow rays that meet a transparent layer, an opaque one, both, or neither: the
// packet's occlusion query settles the opaque and the free lanes and sends only the
// transparent-only ones through the layer walk (integrator_impl.h shadow_visibility).
// An omni light at (2, 0, 1) above the plane z = 0; out of the camera's view, a
// transparent square (opacity 0.25) at z = 0.9 shades the plane where y < 0 and an
// opaque one at z = 0.8 where x > 0.3 (both cover the corner x > 0.3, y < 0).
void test_shadows_through_layers(void**) {
  TestScene s;
  MaterialParams veil = lambert(0.5f);
  veil.opacity = 0.25f;
  s.rs.materials = {default_material(), lambert(0.5f), veil, lambert(0.5f)};
  s.add(quad_z(100.0f), 1);
  // On the plane, the segment to the light crosses z = h at (2 + (1 - h)(x - 2), (1 - h) y).
  const float veil_at[3] = {2.0f, -0.5f, 0.9f};  // x in [1.5, 2.5], y in [-1, 0]: all y < 0
  s.add(quad_z(0.5f), 2, veil_at, true);
  const float wall_at[3] = {2.16f, 0.0f, 0.8f};  // x in [1.66, 2.66], |y| <= 0.5: x > 0.3
  s.add(quad_z(0.5f), 3, wall_at);
  LightParams l;
  l.position[0] = 2.0f, l.position[1] = 0, l.position[2] = 1.0f;
  l.intensity = 100.0f;
  s.rs.lights = {l};
  s.commit();
  const CameraParams cam = camera_looking_down(3.0f, 30.0f);  // sees |x|, |y| <= 0.8
  const int w = 41, h = 41;
  for (const Variant& v : variants()) {
    const Framebuffer fb = render(s, cam, w, h, v);
    int counts[3] = {0, 0, 0};  // free, through the veil, blocked
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float p[3];
        pixel_on_plane(cam, w, h, x, y, p);
        if (std::fabs(p[0] - 0.3f) < 0.03f || std::fabs(p[1]) < 0.03f) continue;  // shadow edges
        const float dx = 2.0f - p[0], r2 = dx * dx + p[1] * p[1] + 1.0f;
        const float full = 0.5f / kPi * 100.0f * (1.0f / std::sqrt(r2)) / r2;
        if (p[0] > 0.3f) {
          ++counts[2];
          assert_true(luminance_at(fb, x, y) == 0.0f);
        } else if (p[1] < 0.0f) {
          ++counts[1];
          expect_rel(luminance_at(fb, x, y), 0.75f * full, 0.01f, "through the veil", v, x, y);
        } else {
          ++counts[0];
          expect_rel(luminance_at(fb, x, y), full, 0.01f, "free", v, x, y);
        }
      }
    assert_true(counts[0] > 0 && counts[1] > 0 && counts[2] > 0);
  }
}

// Camera rays through a transparent surface: opacity * its shading + (1 - opacity) *
// what lies behind.
void test_see_through(void**) {
  TestScene s;
  MaterialParams veil = lambert(0.0f);
  veil.opacity = 0.3f;
  veil.emission[0] = veil.emission[1] = veil.emission[2] = 10.0f;
  MaterialParams back = lambert(0.0f);
  back.emission[0] = back.emission[1] = back.emission[2] = 2.0f;
  s.rs.materials = {default_material(), back, veil};
  s.add(quad_z(100.0f), 1);
  const float up[3] = {0.0f, 0.0f, 0.5f};
  s.add(quad_z(100.0f), 2, up, true);
  s.commit();
  const CameraParams cam = camera_looking_down(2.0f);
  for (const Variant& v : variants()) {
    const Framebuffer fb = render(s, cam, 9, 9, v);
    expect_rel(luminance_at(fb, 4, 4), 0.3f * 10.0f + 0.7f * 2.0f, 1e-5f, "see-through", v, 4, 4);
  }
}

// A mirror (reflectance 0.9) facing the camera shows an emitter behind the camera.
void test_mirror_image(void**) {
  TestScene s;
  MaterialParams mirror;
  mirror.type = MaterialType::kMirror;
  mirror.specular[0] = 0.9f, mirror.specular[1] = 0.5f, mirror.specular[2] = 0.25f;
  MaterialParams emitter = lambert(0.0f);
  emitter.emission[0] = emitter.emission[1] = emitter.emission[2] = 10.0f;
  s.rs.materials = {default_material(), mirror, emitter};
  s.add(quad_z(100.0f), 1);
  const float up[3] = {0.0f, 0.0f, 5.0f};
  s.add(quad_z(100.0f), 2, up);
  s.commit();
  const CameraParams cam = camera_looking_down(2.0f);
  for (const Variant& v : variants()) {
    const Framebuffer fb = render(s, cam, 15, 11, v);
    for (int y = 0; y < 11; ++y)
      for (int x = 0; x < 15; ++x) {
        const float* p = fb.pixel(x, y);
        expect_rel(p[0], 9.0f, 1e-5f, "mirror r", v, x, y);
        expect_rel(p[1], 5.0f, 1e-5f, "mirror g", v, x, y);
        expect_rel(p[2], 2.5f, 1e-5f, "mirror b", v, x, y);
      }
  }
}

// Unpolarized Fresnel reflectance in double precision (the reference).
double fresnel_reference(double cos_i, double eta) {
  const double sin2_t = eta * eta * (1.0 - cos_i * cos_i);
  if (sin2_t >= 1.0) return 1.0;
  const double cos_t = std::sqrt(1.0 - sin2_t);
  const double rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
  const double rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
  return 0.5 * (rs * rs + rp * rp);
}

// A glass surface (ior 1.5) between two emitters: the camera sees R * upper +
// (1 - R) / ior^2 * lower, R from the exact Fresnel equations at each pixel's angle.
void test_glass_fresnel_image(void**) {
  TestScene s;
  MaterialParams glass;
  glass.type = MaterialType::kDielectric;
  glass.ior = 1.5f;
  MaterialParams upper = lambert(0.0f), lower = lambert(0.0f);
  upper.emission[0] = upper.emission[1] = upper.emission[2] = 10.0f;
  lower.emission[0] = lower.emission[1] = lower.emission[2] = 2.0f;
  s.rs.materials = {default_material(), glass, upper, lower};
  s.add(quad_z(100.0f), 1);
  const float above[3] = {0.0f, 0.0f, 5.0f}, below[3] = {0.0f, 0.0f, -1.0f};
  s.add(quad_z(1000.0f), 2, above);
  s.add(quad_z(1000.0f), 3, below);
  s.commit();
  const CameraParams cam = camera_looking_down(2.0f, 90.0f);
  const int w = 33, h = 33;
  for (const Variant& v : variants()) {
    const Framebuffer fb = render(s, cam, w, h, v);
    for (int y = 0; y < h; y += 4)
      for (int x = 0; x < w; x += 4) {
        float p[3];
        pixel_on_plane(cam, w, h, x, y, p);
        const double cos_i = 2.0 / std::sqrt(double(p[0]) * p[0] + double(p[1]) * p[1] + 4.0);
        const double R = fresnel_reference(cos_i, 1.0 / 1.5);
        const double want = R * 10.0 + (1.0 - R) / (1.5 * 1.5) * 2.0;
        expect_rel(luminance_at(fb, x, y), float(want), 1e-4f, "glass", v, x, y);
      }
    // Normal incidence: R = ((n - 1) / (n + 1))^2 = 0.04.
    expect_rel(luminance_at(fb, 16, 16), float(0.04 * 10.0 + 0.96 / 2.25 * 2.0), 1e-4f, "glass normal", v, 16, 16);
  }
}


// Area lights against closed forms: a rectangle (Lambert's polygon formula), a disk
// on its axis (E = I / (R^2 + h^2) for I = L pi R^2) and an isotropic line
// (E = I/len * [l / (d sqrt(d^2 + l^2))] between the ends), within 1% at 256 samples.
void test_area_lights(void**) {
  const float rho = 0.5f;
  const float h = 1.0f;
  for (int kind = 0; kind < 3; ++kind) {
    TestScene s = lambert_plane(rho);
    LightParams l;
    l.samples = 256;
    l.intensity = 300.0f;
    if (kind == 0) {
      l.type = LightType::kRectangle;  // 0.8 x 0.5 at height h, facing down
      l.position[0] = -0.3f, l.position[1] = 0.2f, l.position[2] = h;
      l.edge_u[0] = 0.8f, l.edge_u[1] = 0.0f, l.edge_u[2] = 0.0f;
      l.edge_v[0] = 0.0f, l.edge_v[1] = -0.5f, l.edge_v[2] = 0.0f;
    } else if (kind == 1) {
      l.type = LightType::kDisk;
      l.position[0] = 0.0f, l.position[1] = 0.0f, l.position[2] = h;
      l.direction[0] = 0.0f, l.direction[1] = 0.0f, l.direction[2] = -1.0f;
      l.radius = 0.4f;
    } else {
      l.type = LightType::kLinear;  // along x at height h, from x = -0.5 to 0.7
      l.position[0] = -0.5f, l.position[1] = 0.0f, l.position[2] = h;
      l.edge_u[0] = 1.2f, l.edge_u[1] = 0.0f, l.edge_u[2] = 0.0f;
    }
    s.rs.lights = {l};
    s.commit();
    const CameraParams cam = camera_looking_down(2.0f, 30.0f);
    const int w = 21, h_px = 21;
    for (const Variant& v : variants()) {
      if (v.width == 8 && std::string(v.isa) == "sse4") continue;  // 2x4 halves: covered by avx2's 8
      const Framebuffer fb = render(s, cam, w, h_px, v);
      for (int y = 2; y < h_px; y += 6)
        for (int x = 2; x < w; x += 6) {
          float p[3];
          pixel_on_plane(cam, w, h_px, x, y, p);
          const double px[3] = {p[0], p[1], 0.0};
          double E = 0.0;
          if (kind == 0) {
            const double L = 300.0 / (0.8 * 0.5);
            const RefVec3 verts[4] = {{-0.3, 0.2, h}, {0.5, 0.2, h}, {0.5, -0.3, h}, {-0.3, -0.3, h}};
            E = polygon_illuminance(verts, {px[0], px[1], px[2]}, {0.0, 0.0, 1.0}, L);
          } else if (kind == 1) {
            if (x != 10 || y != 10) continue;  // on the axis (the formula holds off it too)
            E = disk_illuminance_parallel(300.0 / (kPi * 0.4 * 0.4), 0.4, h, 0.0);
          } else {
            E = segment_illuminance({-0.5, 0.0, h}, {0.7, 0.0, h}, 300.0 / 1.2, {px[0], px[1], px[2]}, {0.0, 0.0, 1.0});
          }
          expect_rel(luminance_at(fb, x, y), float(rho / kPi * E), 0.01f, kind == 0 ? "rectangle" : kind == 1 ? "disk" : "line", v, x, y);
        }
    }
  }
}


// The white furnace: a Lambertian sphere of albedo rho inside a uniform environment of
// radiance Le has radiance rho * Le everywhere (a convex object sees only the
// environment above each tangent plane); pixels that miss show Le.
void test_white_furnace(void**) {
  const float rho = 0.9f, Le = 2.0f;
  TestScene s;
  s.rs.materials = {default_material(), lambert(rho)};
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
    if (v.width == 8 && std::string(v.isa) == "sse4") continue;
    const Framebuffer fb = render(s, cam, w, h, v);
    double sum = 0.0;
    int hits = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float* p = fb.pixel(x, y);
        if (p[3] == 0.0f) {
          expect_rel(p[1], Le, 1e-6f, "furnace background", v, x, y);
          continue;
        }
        expect_rel(p[1], rho * Le, 0.03f, "furnace pixel", v, x, y);
        sum += p[1];
        ++hits;
      }
    assert_true(hits > w * h / 4);
    expect_rel(float(sum / hits), rho * Le, 0.005f, "furnace mean", v, -1, -1);
  }
}

}  // namespace

int main() {
  const CMUnitTest tests[] = {
      cmocka_unit_test(test_omni_lambert),       cmocka_unit_test(test_spot_edges),
      cmocka_unit_test(test_oblique_spot),
      cmocka_unit_test(test_parallel_and_directed), cmocka_unit_test(test_shadows_and_transparency),
      cmocka_unit_test(test_shadows_through_layers),
      cmocka_unit_test(test_see_through),        cmocka_unit_test(test_mirror_image),
      cmocka_unit_test(test_glass_fresnel_image), cmocka_unit_test(test_area_lights),
      cmocka_unit_test(test_white_furnace),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
