// Tests of math/vec3.h and math/box.h.
#include "test_util.h"

#include "math/box.h"
#include "math/vec3.h"

using namespace coray;

static void vec3_operators(void** state) {
  Vec3f a(1, 2, 3), b(-2, 0.5f, 4);
  assert_true(a + b == Vec3f(-1, 2.5f, 7));
  assert_true(a - b == Vec3f(3, 1.5f, -1));
  assert_true(a * 2.0f == Vec3f(2, 4, 6));
  assert_float_equal(dot(a, b), -2 + 1 + 12, 0);
  Vec3f c = cross(a, b);
  assert_float_equal(dot(c, a), 0, 1e-6);
  assert_float_equal(dot(c, b), 0, 1e-6);
  assert_true(cross(Vec3f(1, 0, 0), Vec3f(0, 1, 0)) == Vec3f(0, 0, 1));
  assert_float_equal(length(Vec3f(3, 4, 0)), 5, 0);
  assert_int_equal(dominant_axis(Vec3f(0.1f, -3, 2)), 1);
  assert_float_equal(a[2], 3, 0);
}

static void box_helpers(void** state) {
  Box3 b = empty_box();
  assert_false(box_is_valid(b));
  const float p[3] = {1, 2, 3}, q[3] = {-1, 5, 3};
  box_grow(b, p);
  assert_true(box_is_valid(b));
  box_grow(b, q);
  assert_true(box_contains(b, p) && box_contains(b, q));
  assert_float_equal(box_surface_area(b), 2 * (2 * 3 + 0 + 0), 0);
  Box3 c{{0, 0, 0}, {10, 3, 10}};
  Box3 i = box_intersection(b, c);
  assert_float_equal(i.lo[0], 0, 0);
  assert_float_equal(i.hi[1], 3, 0);
  assert_true(box_contains(b, i));
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(vec3_operators), cmocka_unit_test(box_helpers)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
