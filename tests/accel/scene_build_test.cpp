// Tests of accel/scene_build.h: instance records (inverse, cofactor, bounds,
// identity), empty meshes, empty scenes, the top-level tree and its build settings.
#include <cmath>
#include <cstring>
#include <vector>

#include "accel/mesh_build.h"
#include "accel/scene_build.h"
#include "math/affine.h"
#include "math/vec3.h"
#include "test_util.h"

using namespace coray;

namespace {

std::shared_ptr<const MeshAccel> cube_mesh() {
  static const float v[] = {-1, -1, -1, 1, -1, -1, 1, 1, -1, -1, 1, -1, -1, -1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1};
  static const uint32_t idx[] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                 2, 3, 7, 2, 7, 6, 1, 2, 6, 1, 6, 5, 0, 4, 7, 0, 7, 3};
  return build_mesh_accel(MeshInput{v, 8, 12, idx, 12, 12});
}

void check_record(const InstanceRecord& r, const MeshAccel& mesh) {
  float prod[12];
  compose_affine(r.world_from_object, r.object_from_world, prod);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) assert_float_equal(prod[4 * i + j], i == j ? 1.0f : 0.0f, 1e-5);
  for (const TriangleVertices& t : mesh.vertices) {
    float w[3][3];
    transform_point(r.world_from_object, t.v0, w[0]);
    transform_point(r.world_from_object, t.v1, w[1]);
    transform_point(r.world_from_object, t.v2, w[2]);
    for (auto& p : w)
      for (int a = 0; a < 3; ++a) assert_true(p[a] >= r.world_bounds.lo[a] && p[a] <= r.world_bounds.hi[a]);
    // normal_to_world * Ng_object = cross of the world edges
    Vec3f ng = cross(Vec3f::load(t.v1) - Vec3f::load(t.v0), Vec3f::load(t.v2) - Vec3f::load(t.v0));
    Vec3f expect = cross(Vec3f::load(w[1]) - Vec3f::load(w[0]), Vec3f::load(w[2]) - Vec3f::load(w[0]));
    float n[3] = {ng.x, ng.y, ng.z}, got[3];
    transform_normal(r.normal_to_world, n, got);
    for (int a = 0; a < 3; ++a) assert_float_equal(got[a], expect[a], 1e-3 * (length(expect) + 1));
  }
}

void scene_instances_records(void** state) {
  auto mesh = cube_mesh();
  const float c = std::cos(0.6f), s = std::sin(0.6f);
  std::vector<InstanceInput> in(4);
  const float mats[4][12] = {
      {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0},                // identity
      {c, -s, 0, 10, s, c, 0, -5, 0, 0, 1, 2},             // rotation + translation
      {3, 0, 0, -10, 0, 0.5f, 0, 0, 0, 0, 7, 30},          // non-uniform scale
      {-1, 0, 0, 0, 0, 2, 0.5f, 4, 0, 0, 1, -20},          // mirror + shear: det < 0
  };
  for (int i = 0; i < 4; ++i) {
    std::memcpy(in[i].world_from_object, mats[i], sizeof mats[i]);
    in[i].mesh = mesh;
    in[i].instance_id = 100 + i;
    in[i].geometry_id = 7;
    in[i].transparent = i == 2;
  }
  auto scene = build_scene_accel(in.data(), in.size(), true);
  assert_int_equal(scene->instances.size(), 4);
  assert_true(scene->robust);
  assert_true(scene->any_transparent);
  assert_int_equal(scene->mesh_owners.size(), 1);
  assert_int_equal(scene->instances[0].identity, 1);
  for (int i = 1; i < 4; ++i) assert_int_equal(scene->instances[i].identity, 0);
  for (int i = 0; i < 4; ++i) {
    const InstanceRecord& r = scene->instances[i];
    assert_int_equal(r.instance_id, 100 + i);
    assert_int_equal(r.geometry_id, 7);
    assert_int_equal(r.transparent, i == 2 ? 1 : 0);
    assert_ptr_equal(r.mesh, mesh.get());
    check_record(r, *mesh);
    for (int a = 0; a < 3; ++a)
      assert_true(scene->bounds.lo[a] <= r.world_bounds.lo[a] && scene->bounds.hi[a] >= r.world_bounds.hi[a]);
  }
  // the negative determinant flips the normal matrix: det(C) = det(L)^2 but C = det(L) L^-T
  float inv[12] = {};
  assert_true(invert_affine(mats[3], inv, nullptr));
  assert_float_equal(scene->instances[3].normal_to_world[0], float(affine_determinant(mats[3]) * inv[0]), 1e-6);
  // the top-level tree references each instance
  std::vector<int> seen(4, 0);
  for (uint32_t r : scene->top.prim_refs) seen.at(r) = 1;
  for (int x : seen) assert_int_equal(x, 1);
}

void scene_empty_meshes_kept_out_of_the_tree(void** state) {
  auto mesh = cube_mesh();
  auto empty = build_mesh_accel(MeshInput{nullptr, 0, 12, nullptr, 0, 12});
  std::vector<InstanceInput> in(3);
  for (int i = 0; i < 3; ++i) {
    identity_affine(in[i].world_from_object);
    in[i].world_from_object[3] = float(5 * i);
    in[i].mesh = i == 1 ? mesh : empty;
    in[i].instance_id = i;
  }
  auto scene = build_scene_accel(in.data(), in.size(), false);
  assert_int_equal(scene->instances.size(), 3);
  assert_int_equal(scene->mesh_owners.size(), 2);
  for (uint32_t r : scene->top.prim_refs) assert_int_equal(r, 1);
  assert_true(!scene->top.prim_refs.empty());
  assert_float_equal(scene->bounds.lo[0], 4, 1e-4);
  assert_float_equal(scene->bounds.hi[0], 6, 1e-4);
  assert_false(scene->any_transparent);
}

void scene_no_instances(void** state) {
  auto scene = build_scene_accel(nullptr, 0, false);
  assert_true(scene->instances.empty());
  assert_true(scene->top.empty());
  assert_int_equal(scene->top.nodes.size(), 1);
  assert_true(scene->top.nodes[0].is_leaf());
  assert_int_equal(scene->top.nodes[0].leaf_count(), 0);
}

void scene_many_instances_tree(void** state) {
  auto mesh = cube_mesh();
  std::vector<InstanceInput> in(2000);
  for (std::size_t i = 0; i < in.size(); ++i) {
    identity_affine(in[i].world_from_object);
    in[i].world_from_object[3] = float(3 * (i % 20));
    in[i].world_from_object[7] = float(3 * ((i / 20) % 10));
    in[i].world_from_object[11] = float(3 * (i / 200));
    in[i].mesh = mesh;
    in[i].instance_id = uint32_t(i);
  }
  for (BuildQuality quality : {BuildQuality::kLow, BuildQuality::kMedium, BuildQuality::kHigh}) {
    BspBuildSettings top;
    top.quality = quality;
    auto scene = build_scene_accel(in.data(), in.size(), false, top);
    // the top-level tree is the one build_bsp_boxes makes with those settings
    std::vector<Box3> bounds;
    for (const InstanceRecord& r : scene->instances) bounds.push_back(r.world_bounds);
    const BspTree expect = build_bsp_boxes(bounds.data(), uint32_t(bounds.size()), top);
    assert_int_equal(scene->top.nodes.size(), expect.nodes.size());
    assert_memory_equal(scene->top.nodes.data(), expect.nodes.data(), expect.nodes.size() * sizeof(BspNode));
    assert_true(scene->top.prim_refs == expect.prim_refs);
    assert_true(scene->top.nodes.size() > 100);
    // the instance centres reach leaves holding them
    for (std::size_t i = 0; i < in.size(); ++i) {
      const float p[3] = {in[i].world_from_object[3], in[i].world_from_object[7], in[i].world_from_object[11]};
      uint32_t node = 0;
      while (!scene->top.nodes[node].is_leaf()) {
        const BspNode& n = scene->top.nodes[node];
        node = p[n.axis()] <= n.split() ? n.left_child() : n.right_child();
      }
      const BspNode& leaf = scene->top.nodes[node];
      bool found = false;
      for (uint32_t k = 0; k < leaf.leaf_count(); ++k) found |= scene->top.prim_refs[leaf.leaf_offset() + k] == i;
      assert_true(found);
    }
  }
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(scene_instances_records),
      cmocka_unit_test(scene_empty_meshes_kept_out_of_the_tree),
      cmocka_unit_test(scene_no_instances),
      cmocka_unit_test(scene_many_instances_tree),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
