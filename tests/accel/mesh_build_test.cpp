// Tests of accel/mesh_build.h: degenerate triangles, primitive ids, projection
// records, strides, the tree over the compact triangles, and the build settings
// (quality) reaching the builder.
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "accel/mesh_build.h"
#include "test_util.h"

using namespace coray;

namespace {

// beta, gamma and the plane of Wald's projection record at point h.
void eval(const ProjectionTriangle& p, const float h[3], float* beta, float* gamma, float* plane) {
  const uint32_t k = p.k, u = (k + 1) % 3, v = (k + 2) % 3;
  *beta = p.b_nu * h[u] + p.b_nv * h[v] + p.b_d;
  *gamma = p.c_nu * h[u] + p.c_nv * h[v] + p.c_d;
  *plane = h[k] + p.n_u * h[u] + p.n_v * h[v] - p.n_d;  // 0 on the plane
}

void mesh_degenerates_are_counted_and_skipped(void** state) {
  const float v[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 2, 0, 0, 3, 0, 0, 0, 0, 1, 1e-30f, 0, 0};
  const uint32_t idx[] = {
      0, 1, 2,  // ok -> compact 0
      0, 0, 2,  // repeated index
      0, 1, 3,  // collinear (all on the x axis)
      1, 3, 4,  // collinear
      2, 2, 2,  // all the same
      0, 2, 5,  // ok -> compact 1
      0, 6, 2,  // area ~1e-30: zero-area in float terms? kept only if its record is finite
      5, 1, 2,  // ok
  };
  MeshInput in{v, 7, 12, idx, 8, 12};
  auto m = build_mesh_accel(in);
  assert_int_equal(m->triangle_count, 8);
  assert_int_equal(m->degenerate_count + m->vertices.size(), 8);
  assert_true(m->degenerate_count >= 4);
  assert_int_equal(m->primitive_ids.size(), m->vertices.size());
  // The projection records are built on demand, one per compact triangle.
  assert_null(m->projection_if_built());
  assert_int_equal(m->projection_records().size(), m->vertices.size());
  assert_non_null(m->projection_if_built());
  assert_int_equal(m->primitive_ids[0], 0);
  assert_int_equal(m->primitive_ids[1], 5);
  assert_int_equal(m->primitive_ids.back(), 7);
  for (std::size_t i = 0; i < m->vertices.size(); ++i) {
    const uint32_t* t = idx + 3 * m->primitive_ids[i];
    assert_memory_equal(m->vertices[i].v0, v + 3 * t[0], 12);
    assert_memory_equal(m->vertices[i].v1, v + 3 * t[1], 12);
    assert_memory_equal(m->vertices[i].v2, v + 3 * t[2], 12);
  }
  for (uint32_t r : m->tree.prim_refs) assert_true(r < m->vertices.size());
  assert_true(m->build_seconds >= 0);
}

void mesh_all_degenerate_gives_empty_tree(void** state) {
  const float v[] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
  const uint32_t idx[] = {0, 1, 2, 0, 0, 1, 2, 1, 0};
  MeshInput in{v, 3, 12, idx, 3, 12};
  auto m = build_mesh_accel(in);
  assert_int_equal(m->degenerate_count, 3);
  assert_true(m->vertices.empty());
  assert_true(m->tree.empty());
  assert_int_equal(m->tree.nodes.size(), 1);
  assert_true(m->tree.nodes[0].is_leaf());
  // and no triangles at all
  MeshInput none{nullptr, 0, 12, nullptr, 0, 12};
  m = build_mesh_accel(none);
  assert_int_equal(m->triangle_count, 0);
  assert_true(m->tree.empty());
}

void mesh_projection_reproduces_the_plane(void** state) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-10, 10), w(0, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    float a[3], b[3], c[3];
    for (int i = 0; i < 3; ++i) { a[i] = u(rng); b[i] = u(rng); c[i] = u(rng); }
    ProjectionTriangle p;
    if (!make_projection_triangle(a, b, c, &p)) continue;
    assert_true(p.k < 3);
    const float* verts[3] = {a, b, c};
    const float expect_beta[3] = {0, 1, 0}, expect_gamma[3] = {0, 0, 1};
    for (int vi = 0; vi < 3; ++vi) {
      float beta, gamma, plane;
      eval(p, verts[vi], &beta, &gamma, &plane);
      assert_float_equal(beta, expect_beta[vi], 1e-3);
      assert_float_equal(gamma, expect_gamma[vi], 1e-3);
      assert_float_equal(plane, 0, 1e-3 * 30);
    }
    for (int s = 0; s < 8; ++s) {
      float r1 = w(rng), r2 = w(rng);
      if (r1 + r2 > 1) { r1 = 1 - r1; r2 = 1 - r2; }
      float h[3];
      for (int i = 0; i < 3; ++i) h[i] = a[i] + r1 * (b[i] - a[i]) + r2 * (c[i] - a[i]);
      float beta, gamma, plane;
      eval(p, h, &beta, &gamma, &plane);
      // beta weighs B, gamma weighs C
      assert_float_equal(beta, r1, 2e-3);
      assert_float_equal(gamma, r2, 2e-3);
      assert_true(beta >= -2e-3f && gamma >= -2e-3f && beta + gamma <= 1 + 2e-3f);
      assert_float_equal(plane, 0, 1e-2);
    }
  }
}

void mesh_strides_and_tree(void** state) {
  // A tessellated torus with a 16-byte vertex stride and a 16-byte index stride.
  const int rings = 40, sides = 24;
  std::vector<float> v;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const double a = 2 * M_PI * i / rings, b = 2 * M_PI * j / sides;
      v.insert(v.end(), {float((3 + std::cos(b)) * std::cos(a)), float((3 + std::cos(b)) * std::sin(a)),
                         float(std::sin(b)), 12345.0f});
    }
  std::vector<uint32_t> idx;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < sides; ++j) {
      const uint32_t p = i * sides + j, q = ((i + 1) % rings) * sides + j, r = ((i + 1) % rings) * sides + (j + 1) % sides,
                     s = i * sides + (j + 1) % sides;
      idx.insert(idx.end(), {p, q, r, 0xdeadbeef, p, r, s, 0xdeadbeef});
    }
  MeshInput in{v.data(), v.size() / 4, 16, idx.data(), idx.size() / 4, 16};
  auto m = build_mesh_accel(in);
  assert_int_equal(m->triangle_count, rings * sides * 2);
  assert_int_equal(m->degenerate_count, 0);
  assert_int_equal(m->vertices.size(), rings * sides * 2);
  assert_true(m->primitive_ids.empty());  // nothing skipped: the identity map, no table
  for (std::size_t i = 0; i < m->vertices.size(); ++i) {
    assert_int_equal(m->caller_index(uint32_t(i)), i);
    const uint32_t* t = idx.data() + 4 * m->caller_index(uint32_t(i));
    assert_memory_equal(m->vertices[i].v2, v.data() + 4 * t[2], 12);
  }
  assert_true(m->tree.nodes.size() > 1);
  assert_float_equal(m->tree.bounds.hi[2], 1, 1e-6);
  assert_float_equal(m->tree.bounds.lo[0], -4, 1e-6);
  // every compact triangle is referenced
  std::vector<uint8_t> seen(m->vertices.size(), 0);
  for (uint32_t r : m->tree.prim_refs) seen[r] = 1;
  for (uint8_t s : seen) assert_int_equal(s, 1);
}

bool same_tree(const BspTree& a, const BspTree& b) {
  return a.nodes.size() == b.nodes.size() && a.prim_refs == b.prim_refs &&
         std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(BspNode)) == 0;
}

// build_mesh_accel builds its tree with the settings it is given: for each quality,
// the tree is the one build_bsp_triangles makes of the compact triangles with those
// settings (the builder is deterministic).
void mesh_settings_reach_the_builder(void** state) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> pos(-10, 10), offset(-1, 1);
  std::vector<float> v;
  std::vector<uint32_t> idx;
  for (uint32_t t = 0; t < 3000; ++t) {
    const float c[3] = {pos(rng), pos(rng), pos(rng)};
    for (int k = 0; k < 3; ++k) v.insert(v.end(), {c[0] + offset(rng), c[1] + offset(rng), c[2] + offset(rng)});
    idx.insert(idx.end(), {3 * t, 3 * t + 1, 3 * t + 2});
  }
  MeshInput in{v.data(), v.size() / 3, 12, idx.data(), idx.size() / 3, 12};
  for (BuildQuality quality : {BuildQuality::kLow, BuildQuality::kMedium, BuildQuality::kHigh}) {
    BspBuildSettings settings;
    settings.quality = quality;
    auto m = build_mesh_accel(in, settings);
    BspTree expect = build_bsp_triangles(m->vertices.data(), uint32_t(m->vertices.size()), settings);
    assert_true(same_tree(m->tree, expect));
  }
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(mesh_degenerates_are_counted_and_skipped),
      cmocka_unit_test(mesh_all_degenerate_gives_empty_tree),
      cmocka_unit_test(mesh_projection_reproduces_the_plane),
      cmocka_unit_test(mesh_strides_and_tree),
      cmocka_unit_test(mesh_settings_reach_the_builder),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
