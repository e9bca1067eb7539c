// CorayBuildQuality of geometries and scenes: defaults, set/get, bad values (the
// previous value stays), the level taking effect at commit (CorayGeometryInfo /
// CoraySceneInfo), CORAY_SCENE_DYNAMIC, and the same hits at every level, checked
// against the brute-force reference intersector of the accel suites.
#include <random>
#include <vector>

#include "accel/brute_force.h"
#include "capi/capi_fixtures.h"

namespace {

constexpr CorayBuildQuality kLevels[] = {CORAY_BUILD_QUALITY_LOW, CORAY_BUILD_QUALITY_MEDIUM,
                                         CORAY_BUILD_QUALITY_HIGH};

// A value that is no enumerator, as a C caller may pass. In C++ it must stay inside the
// enum's range (0 .. 2^31 - 1, set by CORAY_BUILD_QUALITY_FORCE32): loading a negative
// one is undefined behaviour, and clang's UBSan (make test-clang) reports it.
CorayBuildQuality bad_quality(int32_t value) {
  CorayBuildQuality q;
  std::memcpy(&q, &value, sizeof q);
  return q;
}

using Fixture = SceneFixture;

CorayBuildQuality geometry_quality(CorayGeometry g) {
  CorayBuildQuality q = bad_quality(7);
  CHECK_OK(coray_geometry_get_build_quality(g, &q));
  return q;
}

CorayBuildQuality scene_quality(CorayScene s) {
  CorayBuildQuality q = bad_quality(7);
  CHECK_OK(coray_scene_get_build_quality(s, &q));
  return q;
}

CorayGeometryInfo geometry_info(CorayGeometry g) {
  CorayGeometryInfo info = CORAY_GEOMETRY_INFO_INIT;
  CHECK_OK(coray_geometry_get_info(g, &info));
  return info;
}

CoraySceneInfo scene_info(CorayScene s) {
  CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(s, &info));
  return info;
}

// An older caller's Info struct of `size` bytes (struct_size = size): the get call
// writes nothing beyond them.
template <class Info, class GetInfo>
void older_info_gets_nothing_beyond(uint32_t size, GetInfo&& get_info) {
  unsigned char buffer[sizeof(Info)];
  std::memset(buffer, 0xAB, sizeof buffer);
  std::memcpy(buffer, &size, 4);
  CHECK_OK(get_info(reinterpret_cast<Info*>(buffer)));
  for (size_t i = size; i < sizeof buffer; ++i) assert_int_equal(buffer[i], 0xAB);
}

void defaults_are_medium(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayGeometry g = nullptr;
  CHECK_OK(coray_geometry_create(f->device, &g));
  assert_int_equal(geometry_quality(g), CORAY_BUILD_QUALITY_MEDIUM);
  assert_int_equal(geometry_info(g).committed, 0);
  assert_int_equal(geometry_info(g).build_quality, 0);  // before the first commit
  CHECK_OK(coray_geometry_commit(g));
  assert_int_equal(geometry_info(g).build_quality, CORAY_BUILD_QUALITY_MEDIUM);
  assert_int_equal(scene_quality(f->scene), CORAY_BUILD_QUALITY_MEDIUM);
  assert_int_equal(scene_info(f->scene).top_build_quality, 0);
  CHECK_OK(coray_scene_commit(f->scene));
  assert_int_equal(scene_info(f->scene).top_build_quality, CORAY_BUILD_QUALITY_MEDIUM);
  CHECK_OK(coray_release(g));
}

void set_get_and_bad_values(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  for (CorayBuildQuality q : kLevels) {
    CHECK_OK(coray_geometry_set_build_quality(f->box, q));
    assert_int_equal(geometry_quality(f->box), q);
    CHECK_OK(coray_scene_set_build_quality(f->scene, q));
    assert_int_equal(scene_quality(f->scene), q);
  }
  // A bad value is named and leaves the previous one (HIGH).
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_geometry_set_build_quality(f->box, bad_quality(3)));
  CHECK_MESSAGE("quality = 3 is not a CorayBuildQuality (0 low, 1 medium, 2 high)");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_geometry_set_build_quality(f->box, bad_quality(1 << 30)));
  CHECK_MESSAGE("quality = 1073741824 is not a CorayBuildQuality");
  assert_int_equal(geometry_quality(f->box), CORAY_BUILD_QUALITY_HIGH);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_build_quality(f->scene, CORAY_BUILD_QUALITY_FORCE32));
  CHECK_MESSAGE("quality = 2147483647 is not a CorayBuildQuality");
  assert_int_equal(scene_quality(f->scene), CORAY_BUILD_QUALITY_HIGH);
  // NULL out pointers and bad handles.
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_geometry_get_build_quality(f->box, nullptr));
  CHECK_MESSAGE("out_quality is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_get_build_quality(f->scene, nullptr));
  CHECK_MESSAGE("out_quality is NULL");
  CorayBuildQuality out;
  check_handle_errors(f->device, "geometry", "CorayGeometry", [&](void* h) {
    return coray_geometry_set_build_quality(static_cast<CorayGeometry>(h), CORAY_BUILD_QUALITY_LOW);
  });
  check_handle_errors(f->device, "geometry", "CorayGeometry",
                      [&](void* h) { return coray_geometry_get_build_quality(static_cast<CorayGeometry>(h), &out); });
  check_handle_errors(f->device, "scene", "CorayScene", [&](void* h) {
    return coray_scene_set_build_quality(static_cast<CorayScene>(h), CORAY_BUILD_QUALITY_LOW);
  });
  check_handle_errors(f->device, "scene", "CorayScene",
                      [&](void* h) { return coray_scene_get_build_quality(static_cast<CorayScene>(h), &out); });
}

void geometry_level_takes_effect_at_commit(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  assert_int_equal(geometry_info(f->box).build_quality, CORAY_BUILD_QUALITY_MEDIUM);  // committed by setup
  CHECK_OK(coray_geometry_set_build_quality(f->box, CORAY_BUILD_QUALITY_LOW));
  assert_int_equal(geometry_info(f->box).build_quality, CORAY_BUILD_QUALITY_MEDIUM);
  CHECK_OK(coray_geometry_commit(f->box));
  assert_int_equal(geometry_info(f->box).build_quality, CORAY_BUILD_QUALITY_LOW);
  assert_int_equal(geometry_info(f->box).build_count, 2);
  // A failed commit keeps the tree and the level it was built with.
  CHECK_OK(coray_geometry_set_build_quality(f->box, CORAY_BUILD_QUALITY_HIGH));
  const uint32_t bad_indices[] = {0, 1, 99};
  CHECK_OK(coray_geometry_set_indices(f->box, bad_indices, 1, 0, CORAY_BUFFER_COPY));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_geometry_commit(f->box));
  assert_int_equal(geometry_info(f->box).build_quality, CORAY_BUILD_QUALITY_LOW);
  assert_int_equal(geometry_quality(f->box), CORAY_BUILD_QUALITY_HIGH);
  // An older caller's CorayGeometryInfo, ending before build_quality, does not receive it.
  older_info_gets_nothing_beyond<CorayGeometryInfo>(
      offsetof(CorayGeometryInfo, build_quality), [&](CorayGeometryInfo* info) { return coray_geometry_get_info(f->box, info); });
}

void scene_level_and_dynamic_take_effect_at_commit(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayInstance inst = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &inst));
  uint32_t id;
  CHECK_OK(coray_scene_attach_instance(f->scene, inst, &id));
  CHECK_OK(coray_scene_set_build_quality(f->scene, CORAY_BUILD_QUALITY_HIGH));
  CHECK_OK(coray_scene_commit(f->scene));
  assert_int_equal(scene_info(f->scene).top_build_quality, CORAY_BUILD_QUALITY_HIGH);
  CHECK_OK(coray_scene_set_build_quality(f->scene, CORAY_BUILD_QUALITY_LOW));
  assert_int_equal(scene_info(f->scene).top_build_quality, CORAY_BUILD_QUALITY_HIGH);
  CHECK_OK(coray_scene_commit(f->scene));
  assert_int_equal(scene_info(f->scene).top_build_quality, CORAY_BUILD_QUALITY_LOW);
  // CORAY_SCENE_DYNAMIC builds the top level at LOW whatever the property says; the
  // property itself reads back unchanged.
  CHECK_OK(coray_scene_set_build_quality(f->scene, CORAY_BUILD_QUALITY_HIGH));
  CHECK_OK(coray_scene_set_flags(f->scene, CORAY_SCENE_DYNAMIC));
  CHECK_OK(coray_scene_commit(f->scene));
  assert_int_equal(scene_info(f->scene).top_build_quality, CORAY_BUILD_QUALITY_LOW);
  assert_int_equal(scene_quality(f->scene), CORAY_BUILD_QUALITY_HIGH);
  CHECK_OK(coray_scene_set_flags(f->scene, CORAY_SCENE_DEFAULT));
  CHECK_OK(coray_scene_commit(f->scene));
  assert_int_equal(scene_info(f->scene).top_build_quality, CORAY_BUILD_QUALITY_HIGH);
  // A failed commit keeps the committed level.
  CorayGeometry raw = nullptr;
  CHECK_OK(coray_geometry_create(f->device, &raw));
  CorayInstance raw_inst = nullptr;
  CHECK_OK(coray_instance_create(f->device, raw, &raw_inst));
  CHECK_OK(coray_scene_attach_instance(f->scene, raw_inst, &id));
  CHECK_OK(coray_scene_set_build_quality(f->scene, CORAY_BUILD_QUALITY_MEDIUM));
  CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_scene_commit(f->scene));
  assert_int_equal(scene_info(f->scene).top_build_quality, CORAY_BUILD_QUALITY_HIGH);
  // An older caller's CoraySceneInfo, ending before top_build_quality, does not receive it.
  older_info_gets_nothing_beyond<CoraySceneInfo>(
      offsetof(CoraySceneInfo, top_build_quality), [&](CoraySceneInfo* info) { return coray_scene_get_info(f->scene, info); });
  CHECK_OK(coray_release(raw_inst));
  CHECK_OK(coray_release(raw));
  CHECK_OK(coray_release(inst));
}

// A world of three meshes (a triangle soup, a sphere, a box) in several instances,
// built as C geometries and as the brute-force reference.
struct World {
  coray_test::TestScene reference;
  std::vector<CorayGeometry> geometries;
  std::vector<CorayInstance> instances;
};

World make_world(CorayDevice device) {
  World w;
  std::mt19937 rng(13);
  const float centre[3] = {0, 0, 0};
  w.reference.meshes.push_back(coray_test::make_soup(rng, 2000, 4.0f, 0.6f));
  w.reference.meshes.push_back(coray_test::make_icosphere(3, 2.0f, centre));
  Mesh box = make_box(-1.5f, 1.5f);
  coray_test::TestMesh box_mesh;
  box_mesh.vertices = box.vertices;
  box_mesh.indices = box.indices;
  w.reference.meshes.push_back(box_mesh);
  for (const coray_test::TestMesh& m : w.reference.meshes) {
    CorayGeometry g = nullptr;
    CHECK_OK(coray_geometry_create(device, &g));
    CHECK_OK(coray_geometry_set_vertices(g, m.vertices.data(), m.vertices.size() / 3, 0, CORAY_BUFFER_COPY));
    CHECK_OK(coray_geometry_set_indices(g, m.indices.data(), m.indices.size() / 3, 0, CORAY_BUFFER_COPY));
    w.geometries.push_back(g);
  }
  const double axis[3] = {1, 2, 3}, scale[3] = {1, 1.5, 0.75};
  const double places[5][3] = {{0, 0, 0}, {9, 0, 0}, {-9, 1, 0}, {0, 9, 2}, {3, -9, -1}};
  for (uint32_t i = 0; i < 5; ++i) {
    coray_test::TestInstance inst{};
    coray_test::make_transform(inst.m, axis, 0.4 * i, scale, places[i]);
    inst.mesh = int(i % 3);
    inst.instance_id = i;  // attached in this order to an empty scene
    CHECK_OK(coray_geometry_get_id(w.geometries[inst.mesh], &inst.geometry_id));
    w.reference.instances.push_back(inst);
    CorayInstance handle = nullptr;
    CHECK_OK(coray_instance_create(device, w.geometries[inst.mesh], &handle));
    CHECK_OK(coray_instance_set_transform(handle, inst.m));
    w.instances.push_back(handle);
  }
  w.reference.build(false);
  return w;
}

void release_world(World& w) {
  for (CorayInstance i : w.instances) CHECK_OK(coray_release(i));
  for (CorayGeometry g : w.geometries) CHECK_OK(coray_release(g));
}

// Rays from a sphere around the world towards points inside it.
std::vector<CorayRay> world_rays(int count) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> inside(-10, 10);
  std::vector<CorayRay> rays;
  for (int i = 0; i < count; ++i) {
    float d[3], o[3], target[3] = {inside(rng), inside(rng), inside(rng)};
    coray_test::random_unit(rng, d);
    for (int a = 0; a < 3; ++a) {
      o[a] = 30 * d[a];
      d[a] = target[a] - o[a];
    }
    rays.push_back(coray_test::make_ray(o, d, 0.0f, INFINITY));
  }
  return rays;
}

// Every combination of geometry and scene level gives hits that the brute-force
// reference confirms, and the very same hits (bit for bit) and occlusion as the
// first combination.
void same_hits_at_every_level(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  World w = make_world(f->device);
  uint32_t id;
  for (CorayInstance i : w.instances) CHECK_OK(coray_scene_attach_instance(f->scene, i, &id));
  const std::vector<CorayRay> rays = world_rays(3000);
  std::vector<CorayHit> first, hits(rays.size());
  std::vector<uint8_t> first_occluded, occluded(rays.size());
  std::vector<coray_test::RefHit> ref;
  for (CorayBuildQuality geometry_level : kLevels) {
    for (CorayGeometry g : w.geometries) {
      CHECK_OK(coray_geometry_set_build_quality(g, geometry_level));
      CHECK_OK(coray_geometry_commit(g));
    }
    for (CorayBuildQuality scene_level : kLevels) {
      CHECK_OK(coray_scene_set_build_quality(f->scene, scene_level));
      CHECK_OK(coray_scene_commit(f->scene));
      CHECK_OK(coray_intersect_stream(f->scene, rays.data(), hits.data(), rays.size()));
      CHECK_OK(coray_occluded_stream(f->scene, rays.data(), occluded.data(), rays.size()));
      coray_test::CompareStats stats;
      uint64_t hit_count = 0;
      for (std::size_t r = 0; r < rays.size(); ++r) {
        coray_test::reference_hits(w.reference, rays[r], ref);
        assert_true(coray_test::check_closest(w.reference, rays[r], hits[r], ref, stats));
        hit_count += hits[r].primitive_id != CORAY_INVALID_ID;
      }
      assert_true(hit_count > rays.size() / 4);  // the rays do meet the world
      if (first.empty()) {
        first = hits;
        first_occluded = occluded;
        continue;
      }
      assert_memory_equal(hits.data(), first.data(), hits.size() * sizeof(CorayHit));
      assert_memory_equal(occluded.data(), first_occluded.data(), occluded.size());
    }
  }
  release_world(w);
}

}  // namespace

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(defaults_are_medium, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(set_get_and_bad_values, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(geometry_level_takes_effect_at_commit, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(scene_level_and_dynamic_take_effect_at_commit, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(same_hits_at_every_level, setup_scene_fixture, teardown_scene_fixture),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
