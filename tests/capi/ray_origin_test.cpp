// coray_offset_ray_origins: rays leaving hit points of a tessellated sphere at
// distances 1, 1e3 and 1e5 from the world origin, towards a point light, along random
// directions on the outer side and through the surface, never hit the triangle they
// leave when they start at the offset origin with tnear = 0, while the origin stays
// within the header's bound of the hit point; from the hit point itself many do. Also
// the call's values, sides, in-place use and errors.
#include <algorithm>
#include <cfloat>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

#include "capi/capi_fixtures.h"

namespace {

struct Vec {
  float x, y, z;
};

Vec sub(const Vec& a, const Vec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
double dot(const Vec& a, const Vec& b) { return double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z; }

Vec random_unit(std::mt19937& rng) {
  std::normal_distribution<float> g;
  for (;;) {
    const Vec v{g(rng), g(rng), g(rng)};
    const double len = std::sqrt(dot(v, v));
    if (len > 1e-3) return {float(v.x / len), float(v.y / len), float(v.z / len)};
  }
}

Vec offset_origin(const Vec& p, const Vec& ng, const Vec& dir) {
  Vec o;
  CHECK_OK(coray_offset_ray_origins(&p.x, &ng.x, &dir.x, 1, &o.x));
  return o;
}

// The header's bound on |origin - point|, and the ulps each coordinate stepped.
double distance_bound(const Vec& p) {
  const double largest = std::max({std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
  return (std::ldexp(1.0, -16) + std::ldexp(1.0, -15) * largest) * (1.0 + std::ldexp(1.0, -13));
}

uint32_t ulps_between(float a, float b) {
  int32_t ia, ib;
  std::memcpy(&ia, &a, 4);
  std::memcpy(&ib, &b, 4);
  return uint32_t(std::abs(ia - ib));
}

// Rays leaving hit points, by where they start.
enum Start { kOffsetFromBarycentric, kOffsetFromRayPoint, kRawPoint, kRawPointTnear1e4, kStartCount };
const char* const kStartNames[kStartCount] = {"offset origin (barycentric point), tnear 0",
                                              "offset origin (org + t*dir), tnear 0",
                                              "hit point (barycentric), tnear 0", "hit point, tnear 1e-4"};
// Where they go.
enum Leave { kToLight, kOutward, kInward, kLeaveCount };
const char* const kLeaveNames[kLeaveCount] = {"to light", "outward", "inward"};

struct Tally {
  int rays[kStartCount][kLeaveCount] = {};
  int self_hits[kStartCount][kLeaveCount] = {};
  int leaks = 0;              // inward offset rays that found nothing (left the sphere)
  double worst_distance = 0;  // largest |origin - point| / bound
  uint32_t worst_ulps = 0;    // largest per-coordinate step where |p_i| >= 1/32
};

struct SphereWorld {
  Mesh mesh;
  CorayDevice device = nullptr;
  CorayGeometry geometry = nullptr;
  CorayInstance instance = nullptr;
  CorayScene scene = nullptr;

  SphereWorld(const double centre[3], double radius, uint32_t flags) {
    mesh = make_sphere(centre, radius, 64, 32);
    CHECK_OK(coray_device_create(nullptr, &device));
    geometry = make_geometry(device, mesh);
    CHECK_OK(coray_instance_create(device, geometry, &instance));
    CHECK_OK(coray_scene_create(device, &scene));
    uint32_t instance_id = 0;
    CHECK_OK(coray_scene_attach_instance(scene, instance, &instance_id));
    CHECK_OK(coray_scene_set_flags(scene, flags));
    CHECK_OK(coray_scene_commit(scene));
  }
  ~SphereWorld() {
    coray_release(scene);
    coray_release(instance);
    coray_release(geometry);
    coray_release(device);
  }
  Vec vertex(uint32_t prim, int k) const {
    const float* v = &mesh.vertices[3 * mesh.indices[3 * prim + k]];
    return {v[0], v[1], v[2]};
  }
};

// One secondary ray from o along d: whether it hits the triangle `prim` it leaves (for
// rays leaving outward from a convex mesh: whether it hits anything at all; nothing
// else is there). tfar = 1 for the light (d reaches it).
bool self_hit(const SphereWorld& w, Leave leave, uint32_t prim, const Vec& o, const Vec& d, float tnear,
              bool* leak) {
  const float tfar = leave == kToLight ? 1.0f : INFINITY;
  const CorayRay ray = make_ray(o.x, o.y, o.z, d.x, d.y, d.z, tnear, tfar);
  if (leave == kToLight) {
    int32_t occluded = 0;
    CHECK_OK(coray_occluded1(w.scene, &ray, &occluded));
    return occluded != 0;
  }
  CorayHit hit;
  CHECK_OK(coray_intersect1(w.scene, &ray, &hit));
  if (leave == kOutward) return hit.geometry_id != CORAY_INVALID_ID;
  if (leak) *leak = hit.geometry_id == CORAY_INVALID_ID;
  return hit.primitive_id == prim;
}

void measure(double scale, uint32_t flags, int primaries, Tally& tally) {
  const double centre[3] = {0.6 * scale, 0.48 * scale, 0.64 * scale};
  const double radius = 0.7 * scale;  // the sphere reaches across the coordinate planes
  SphereWorld w(centre, radius, flags);
  const Vec c{float(centre[0]), float(centre[1]), float(centre[2])};
  const Vec light{float(centre[0] + 4 * radius * 0.3), float(centre[1] + 4 * radius * 0.5),
                  float(centre[2] + 4 * radius * 0.81)};
  std::mt19937 rng(uint32_t(scale) + flags);
  std::uniform_real_distribution<float> U(-0.6f, 0.6f);
  const float r = float(radius);
  for (int k = 0; k < primaries; ++k) {
    const Vec e = random_unit(rng);
    const Vec eye{c.x + 3 * r * e.x, c.y + 3 * r * e.y, c.z + 3 * r * e.z};
    const Vec target{c.x + r * U(rng), c.y + r * U(rng), c.z + r * U(rng)};
    const Vec dir = sub(target, eye);
    const CorayRay primary = make_ray(eye.x, eye.y, eye.z, dir.x, dir.y, dir.z);
    CorayHit hit;
    CHECK_OK(coray_intersect1(w.scene, &primary, &hit));
    if (hit.geometry_id == CORAY_INVALID_ID) continue;
    const Vec p0 = w.vertex(hit.primitive_id, 0), p1 = w.vertex(hit.primitive_id, 1),
              p2 = w.vertex(hit.primitive_id, 2);
    const float b0 = 1.0f - hit.u - hit.v;
    const Vec bary{b0 * p0.x + hit.u * p1.x + hit.v * p2.x, b0 * p0.y + hit.u * p1.y + hit.v * p2.y,
                   b0 * p0.z + hit.u * p1.z + hit.v * p2.z};
    const Vec along{eye.x + hit.t * dir.x, eye.y + hit.t * dir.y, eye.z + hit.t * dir.z};
    const Vec ng{hit.Ng_x, hit.Ng_y, hit.Ng_z};  // outward: the sphere winds that way
    Vec to_light = sub(light, bary);
    Vec out = random_unit(rng), in;
    if (dot(out, ng) < 0) out = {-out.x, -out.y, -out.z};
    in = random_unit(rng);
    if (dot(in, ng) > 0) in = {-in.x, -in.y, -in.z};
    for (int leave = 0; leave < kLeaveCount; ++leave) {
      if (leave == kToLight && dot(to_light, ng) <= 0) continue;  // the unlit side
      const Vec d = leave == kToLight ? to_light : leave == kOutward ? out : in;
      for (int start = 0; start < kStartCount; ++start) {
        const Vec p = start == kOffsetFromRayPoint ? along : bary;
        const bool offset = start == kOffsetFromBarycentric || start == kOffsetFromRayPoint;
        Vec o = p, dd = d;
        if (start == kOffsetFromRayPoint && leave == kToLight) dd = sub(light, along);
        if (offset) o = offset_origin(p, ng, dd);
        float tnear = 0.0f;
        if (start == kRawPointTnear1e4) {  // the usual fixed epsilon, along a unit direction
          const double len = std::sqrt(dot(dd, dd));
          dd = {float(dd.x / len), float(dd.y / len), float(dd.z / len)};
          tnear = 1e-4f;
        }
        bool leak = false;
        ++tally.rays[start][leave];
        if (self_hit(w, Leave(leave), hit.primitive_id, o, dd, tnear, offset ? &leak : nullptr))
          ++tally.self_hits[start][leave];
        if (leak) ++tally.leaks;
        if (!offset) continue;
        const Vec delta = sub(o, p);
        tally.worst_distance = std::max(tally.worst_distance, std::sqrt(dot(delta, delta)) / distance_bound(p));
        const float pc[3] = {p.x, p.y, p.z}, oc[3] = {o.x, o.y, o.z};
        for (int a = 0; a < 3; ++a)
          if (std::fabs(pc[a]) >= 1.0f / 32.0f) tally.worst_ulps = std::max(tally.worst_ulps, ulps_between(pc[a], oc[a]));
      }
    }
  }
}

void print_tally(double scale, uint32_t flags, const Tally& t) {
  std::printf("scale %g, %s triangle test:\n", scale, flags ? "watertight" : "projection");
  for (int s = 0; s < kStartCount; ++s) {
    std::printf("  %-46s", kStartNames[s]);
    for (int l = 0; l < kLeaveCount; ++l)
      std::printf("  %s %5d / %5d (%5.1f%%)", kLeaveNames[l], t.self_hits[s][l], t.rays[s][l],
                  100.0 * t.self_hits[s][l] / std::max(1, t.rays[s][l]));
    std::printf("\n");
  }
  std::printf("  offset: worst |o - p| = %.3f of the bound, worst step %u ulps; inward leaks %d\n",
              t.worst_distance, t.worst_ulps, t.leaks);
}

}  // namespace

static void no_self_hits_at_any_distance_from_the_origin(void**) {
  for (double scale : {1.0, 1e3, 1e5})
    for (uint32_t flags : {0u, uint32_t(CORAY_SCENE_ROBUST)}) {
      Tally t;
      measure(scale, flags, 3000, t);
      print_tally(scale, flags, t);
      for (int l = 0; l < kLeaveCount; ++l) {
        assert_true(t.rays[kOffsetFromBarycentric][l] > 500);
        assert_int_equal(t.self_hits[kOffsetFromBarycentric][l], 0);
        assert_int_equal(t.self_hits[kOffsetFromRayPoint][l], 0);
      }
      assert_int_equal(t.leaks, 0);
      // From the hit point itself a good part of the outgoing rays find their own triangle.
      for (int l : {kToLight, kOutward})
        assert_true(t.self_hits[kRawPoint][l] > t.rays[kRawPoint][l] / 10);
      assert_true(t.worst_distance <= 1.0);
      assert_true(t.worst_ulps <= 256);
    }
}

static void values_follow_waechter_and_binder(void**) {
  // Away from the origin: 256 * n_i ulps per axis, away from the surface.
  Vec o = offset_origin({1.0f, 2.0f, -3.0f}, {0, 0, 5}, {0, 0, 1});
  assert_true(o.x == 1.0f && o.y == 2.0f);
  assert_true(o.z == -3.0f + 256 * std::ldexp(1.0f, -22));  // ulp of 3 is 2^-22, towards +z
  o = offset_origin({1.0f, 2.0f, -3.0f}, {0, 0, 5}, {0, 0, -1});
  assert_true(o.z == -3.0f - 256 * std::ldexp(1.0f, -22));
  // A unit normal (0.6, 0.8, 0): trunc(153.6) = 153 and trunc(204.8) = 204 ulps.
  o = offset_origin({4.0f, -4.0f, 7.0f}, {3, 4, 0}, {1, 1, 0});
  assert_int_equal(ulps_between(o.x, 4.0f), 153);
  assert_int_equal(ulps_between(o.y, -4.0f), 204);
  assert_true(o.x > 4.0f && o.y > -4.0f && o.z == 7.0f);
  // Near the origin (|p_i| < 1/32): 2^-16 n_i.
  o = offset_origin({0.01f, 0.0f, -0.02f}, {1, 0, 0}, {1, 0, 0});
  assert_true(o.x == 0.01f + std::ldexp(1.0f, -16) && o.y == 0.0f && o.z == -0.02f);
  o = offset_origin({0.0f, 0.0f, 0.0f}, {0, -2, 0}, {0, 1, 0});  // leaves along +y = -Ng
  assert_true(o.y == std::ldexp(1.0f, -16));
}

static void side_and_normal_length_do_not_matter_only_the_direction(void**) {
  const Vec p{123.25f, -0.01f, 40.0f};
  const Vec n{0.3f, -0.5f, 0.8f};
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const Vec d = random_unit(rng);
    const Vec o = offset_origin(p, n, d);
    // Either orientation of the normal, any power-of-two length: the same bits.
    for (float s : {-1.0f, 0x1p-100f, 0x1p100f, -0x1p-120f}) {
      const Vec o2 = offset_origin(p, {n.x * s, n.y * s, n.z * s}, d);
      assert_memory_equal(&o, &o2, sizeof o);
    }
    // The origin lies on the side the direction leaves toward.
    const double side = dot(sub(o, p), n) * dot(d, n);
    assert_true(side > 0);
  }
  // A direction in the surface's plane takes Ng's side.
  const Vec o = offset_origin({5, 5, 5}, {0, 0, 1}, {1, 0, 0});
  assert_true(o.z > 5.0f);
  // Subnormal and huge normals and directions are fine.
  const Vec tiny = offset_origin({5, 5, 5}, {0, 0, 1e-44f}, {1e-40f, 0, -1e-45f});
  assert_true(tiny.z < 5.0f);
  const Vec huge = offset_origin({5, 5, 5}, {FLT_MAX, FLT_MAX, FLT_MAX}, {FLT_MAX, -FLT_MAX, FLT_MAX});
  assert_true(huge.x > 5.0f && huge.y > 5.0f && huge.z > 5.0f);
}

static void many_at_once_and_in_place(void**) {
  const float points[6] = {1, 2, 3, -1e5f, 0.001f, 7};
  const float normals[6] = {0, 1, 0, 1, 1, 1};
  const float dirs[6] = {0, -1, 0, 1, 0, 0};
  float out[6];
  CHECK_OK(coray_offset_ray_origins(points, normals, dirs, 2, out));
  for (int i = 0; i < 2; ++i) {
    const Vec o = offset_origin({points[3 * i], points[3 * i + 1], points[3 * i + 2]},
                                {normals[3 * i], normals[3 * i + 1], normals[3 * i + 2]},
                                {dirs[3 * i], dirs[3 * i + 1], dirs[3 * i + 2]});
    assert_memory_equal(&o, out + 3 * i, sizeof o);
  }
  float in_place[6];
  std::memcpy(in_place, points, sizeof in_place);
  CHECK_OK(coray_offset_ray_origins(in_place, normals, dirs, 2, in_place));
  assert_memory_equal(in_place, out, sizeof out);
  CHECK_OK(coray_offset_ray_origins(nullptr, nullptr, nullptr, 0, nullptr));
}

static void bad_input_is_named_and_nothing_is_written(void**) {
  const float good[3] = {1, 2, 3};
  float out[6] = {-7, -7, -7, -7, -7, -7};
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_offset_ray_origins(nullptr, good, good, 1, out));
  CHECK_MESSAGE("points is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_offset_ray_origins(good, nullptr, good, 1, out));
  CHECK_MESSAGE("normals is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_offset_ray_origins(good, good, nullptr, 1, out));
  CHECK_MESSAGE("directions is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_offset_ray_origins(good, good, good, 1, nullptr));
  CHECK_MESSAGE("out_origins is NULL");
  struct Case {
    float point[3], normal[3], dir[3];
    const char* message;
  };
  const Case cases[] = {
      {{1, NAN, 3}, {0, 0, 1}, {0, 0, 1}, "points[1] = (1, nan, 3) is not finite"},
      {{1, 2, 3}, {0, INFINITY, 1}, {0, 0, 1}, "normals[1] = (0, inf, 1) is not finite"},
      {{1, 2, 3}, {0, 0, 1}, {-INFINITY, 0, 1}, "directions[1] = (-inf, 0, 1) is not finite"},
      {{1, 2, 3}, {0, -0.0f, 0}, {0, 0, 1}, "normals[1] = (0, -0, 0) is zero"},
      {{1, 2, 3}, {0, 0, 1}, {0, 0, 0}, "directions[1] = (0, 0, 0) is zero"},
      {{1, -FLT_MAX, 3}, {0, 0, 1}, {0, 0, 1}, "points[1] = (1, -3.4028235e+38, 3) has a coordinate within 256 ulps"},
  };
  for (const Case& c : cases) {
    const float points[6] = {1, 2, 3, c.point[0], c.point[1], c.point[2]};
    const float normals[6] = {0, 0, 1, c.normal[0], c.normal[1], c.normal[2]};
    const float dirs[6] = {0, 0, 1, c.dir[0], c.dir[1], c.dir[2]};
    CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_offset_ray_origins(points, normals, dirs, 2, out));
    CHECK_MESSAGE(c.message);
    for (float v : out) assert_true(v == -7.0f);  // entry 0 was fine, and still not written
  }
  // 256 ulps short of FLT_MAX is still fine.
  int32_t bits = 0x7F7FFFFF - 256;
  float largest;
  std::memcpy(&largest, &bits, 4);
  const Vec o = offset_origin({largest, 0, 0}, {1, 0, 0}, {1, 0, 0});
  assert_true(o.x == FLT_MAX);
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(no_self_hits_at_any_distance_from_the_origin),
      cmocka_unit_test(values_follow_waechter_and_binder),
      cmocka_unit_test(side_and_normal_length_do_not_matter_only_the_direction),
      cmocka_unit_test(many_at_once_and_in_place),
      cmocka_unit_test(bad_input_is_named_and_nothing_is_written),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
