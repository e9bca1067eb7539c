// Tests of math/affine.h: inverse, cofactor matrix, composition, boxes.
#include "test_util.h"

#include <cmath>
#include <cstring>

#include "math/affine.h"
#include "math/vec3.h"

using namespace coray;

static void make_rotation(float angle, const float axis_in[3], float m[12]) {
  Vec3f a = normalize(Vec3f::load(axis_in));
  const float c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  const float r[12] = {t * a.x * a.x + c, t * a.x * a.y - s * a.z, t * a.x * a.z + s * a.y, 1.5f,
                       t * a.x * a.y + s * a.z, t * a.y * a.y + c, t * a.y * a.z - s * a.x, -2.0f,
                       t * a.x * a.z - s * a.y, t * a.y * a.z + s * a.x, t * a.z * a.z + c, 0.25f};
  std::memcpy(m, r, sizeof r);
}

static void check_inverse(const float m[12], float tol) {
  float inv[12], det = 0;
  assert_true(invert_affine(m, inv, &det));
  float prod[12];
  compose_affine(m, inv, prod);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) assert_float_equal(prod[4 * i + j], i == j ? 1.0f : 0.0f, tol);
  compose_affine(inv, m, prod);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) assert_float_equal(prod[4 * i + j], i == j ? 1.0f : 0.0f, tol);
  assert_float_equal(det, float(affine_determinant(m)), 1e-6f * std::fabs(det));
}

// (L e1) x (L e2) == C (e1 x e2) for the cofactor matrix C.
static void check_cofactor(const float m[12], float rel_tol) {
  float c[9];
  cofactor_matrix(m, c);
  const float e1[3] = {0.3f, -1.2f, 0.7f}, e2[3] = {1.1f, 0.4f, -0.5f};
  float l1[3], l2[3];
  transform_vector(m, e1, l1);
  transform_vector(m, e2, l2);
  Vec3f expect = cross(Vec3f::load(l1), Vec3f::load(l2));
  Vec3f n = cross(Vec3f::load(e1), Vec3f::load(e2));
  float n3[3] = {n.x, n.y, n.z}, got[3];
  transform_normal(c, n3, got);
  const float scale = length(expect) + 1e-30f;
  for (int i = 0; i < 3; ++i) assert_float_equal(got[i], expect[i], rel_tol * scale);
  // C = det * L^-T
  float inv[12];
  assert_true(invert_affine(m, inv, nullptr));
  const double det = affine_determinant(m);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) assert_float_equal(c[3 * i + j], float(det * inv[4 * j + i]), 1e-5f * std::fabs(float(det)) + 1e-6f);
}

static void affine_inverse_of_rotation(void** state) {
  const float axis[3] = {1, 2, 3};
  float m[12];
  make_rotation(0.7f, axis, m);
  check_inverse(m, 1e-6f);
  check_cofactor(m, 1e-5f);
  float det;
  float inv[12];
  assert_true(invert_affine(m, inv, &det));
  assert_float_equal(det, 1.0f, 1e-6f);
}

static void affine_inverse_of_nonuniform_scale_and_shear(void** state) {
  const float m[12] = {2.0f, 0.5f, 0.0f, 1.0f, 0.0f, 0.25f, 0.1f, -3.0f, 0.0f, 0.0f, 8.0f, 4.0f};
  check_inverse(m, 1e-5f);
  check_cofactor(m, 1e-5f);
}

static void affine_negative_determinant(void** state) {
  const float m[12] = {-1, 0, 0, 0, 0, 2, 0, 0, 0, 0, 3, 5};  // a mirror
  float inv[12], det;
  assert_true(invert_affine(m, inv, &det));
  assert_float_equal(det, -6.0f, 0.0f);
  check_inverse(m, 1e-6f);
  check_cofactor(m, 1e-6f);
  float c[9];
  cofactor_matrix(m, c);
  // det(C) = det(L)^2 > 0, and C = det L^-T: for this diagonal L, C = diag(6, -3, -2)
  assert_float_equal(c[0], 6.0f, 0.0f);
  assert_float_equal(c[4], -3.0f, 0.0f);
  assert_float_equal(c[8], -2.0f, 0.0f);
}

static void affine_singular_is_rejected(void** state) {
  const float singular[12] = {1, 2, 3, 0, 2, 4, 6, 0, 0, 0, 1, 0};
  float inv[12] = {42};
  float det = 1;
  assert_false(invert_affine(singular, inv, &det));
  assert_float_equal(det, 0.0f, 0.0f);
  assert_float_equal(inv[0], 42.0f, 0.0f);  // untouched
  const float tiny[12] = {1e-11f, 0, 0, 0, 0, 1e-11f, 0, 0, 0, 0, 1e-11f, 0};  // det 1e-33
  assert_false(invert_affine(tiny, inv, &det));
  const float huge_inverse[12] = {1e-20f, 0, 0, 0, 0, 1e20f, 0, 0, 0, 0, 1e5f, 0};  // det 1e5, inverse 1e20 ok
  assert_true(invert_affine(huge_inverse, inv, &det));
  const float overflow[12] = {1e-39f, 0, 0, 0, 0, 1e30f, 0, 0, 0, 0, 1e10f, 0};  // det 10, 1/1e-39 overflows float
  assert_false(invert_affine(overflow, inv, &det));
}

static void affine_identity_detection(void** state) {
  float m[12];
  identity_affine(m);
  assert_true(is_identity_affine(m));
  m[3] = 1e-30f;
  assert_false(is_identity_affine(m));
  identity_affine(m);
  m[5] = std::nextafter(1.0f, 2.0f);
  assert_false(is_identity_affine(m));
}

static void affine_transform_box_contains_corners(void** state) {
  const float axis[3] = {-1, 0.5f, 2};
  float r[12], s[12] = {3, 0, 0, 100, 0, -0.5f, 0, 7, 0, 0, 2, -1000}, m[12];
  make_rotation(2.1f, axis, r);
  compose_affine(r, s, m);
  const Box3 b{{-1, 2, 3}, {4, 5.5f, 3}};
  const Box3 w = transform_box(m, b);
  for (int corner = 0; corner < 8; ++corner) {
    const float p[3] = {corner & 1 ? b.hi[0] : b.lo[0], corner & 2 ? b.hi[1] : b.lo[1], corner & 4 ? b.hi[2] : b.lo[2]};
    float q[3];
    transform_point(m, p, q);
    for (int a = 0; a < 3; ++a) {
      assert_true(q[a] >= w.lo[a] && q[a] <= w.hi[a]);
      // the same point in plain float arithmetic
      const float f = m[4 * a] * p[0] + m[4 * a + 1] * p[1] + m[4 * a + 2] * p[2] + m[4 * a + 3];
      assert_true(f >= w.lo[a] && f <= w.hi[a]);
    }
  }
  for (int a = 0; a < 3; ++a) assert_true(w.hi[a] - w.lo[a] < 20.0f);  // not absurdly padded
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(affine_inverse_of_rotation),
      cmocka_unit_test(affine_inverse_of_nonuniform_scale_and_shear),
      cmocka_unit_test(affine_negative_determinant),
      cmocka_unit_test(affine_singular_is_rejected),
      cmocka_unit_test(affine_identity_detection),
      cmocka_unit_test(affine_transform_box_contains_corners),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
