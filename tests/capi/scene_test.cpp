// CorayScene and CorayInstance: commit rules, moving instances, transactional
// commits, query/commit races, the query entry points' argument checks, negative
// tnear in every query, and the RenderScene a commit builds (materials, textures,
// transparency from materials).
#include <atomic>
#include <thread>

#include "capi/capi_fixtures.h"
#include "capi/handles.h"
#include "capi/scene.h"

using Fixture = SceneFixture;

static void query_before_commit_is_invalid_operation(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayRay ray = make_ray(0, 0, -5, 0, 0, 1);
  CorayHit hit;
  CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_intersect1(f->scene, &ray, &hit));
  CHECK_MESSAGE("not been committed");
  int32_t occluded;
  CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_occluded1(f->scene, &ray, &occluded));
}

static void empty_scene_misses_everything(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CHECK_OK(coray_scene_commit(f->scene));
  CorayRay ray = make_ray(0, 0, -5, 0, 0, 1);
  CorayHit hit;
  CHECK_OK(coray_intersect1(f->scene, &ray, &hit));
  assert_true(std::isinf(hit.t) && hit.t > 0);
  assert_int_equal(hit.geometry_id, CORAY_INVALID_ID);
  assert_int_equal(hit.primitive_id, CORAY_INVALID_ID);
  assert_int_equal(hit.instance_id, CORAY_INVALID_ID);
  int32_t occluded = 7;
  CHECK_OK(coray_occluded1(f->scene, &ray, &occluded));
  assert_int_equal(occluded, 0);
  CorayHit list[4];
  uint32_t count = 9;
  CHECK_OK(coray_intersect_all1(f->scene, &ray, list, 4, &count));
  assert_int_equal(count, 0);
  CHECK_OK(coray_intersect_stream(f->scene, nullptr, nullptr, 0));
}

static void moving_an_instance_rebuilds_only_the_top_level(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayInstance a = nullptr, b = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &a));
  CHECK_OK(coray_instance_create(f->device, f->box, &b));
  float m[12];
  translation(m, 10, 0, 0);
  CHECK_OK(coray_instance_set_transform(b, m));
  uint32_t ia, ib;
  CHECK_OK(coray_scene_attach_instance(f->scene, a, &ia));
  CHECK_OK(coray_scene_attach_instance(f->scene, b, &ib));
  assert_int_equal(ia, 0);
  assert_int_equal(ib, 1);
  CHECK_OK(coray_scene_commit(f->scene));
  CorayGeometryInfo before = CORAY_GEOMETRY_INFO_INIT;
  CHECK_OK(coray_geometry_get_info(f->box, &before));

  CorayRay ray = make_ray(10, 0, -5, 0, 0, 1);
  CorayHit hit;
  CHECK_OK(coray_intersect1(f->scene, &ray, &hit));
  assert_int_equal(hit.instance_id, ib);
  assert_float_equal(hit.t, 4.0f, 1e-5f);

  for (int step = 1; step <= 20; ++step) {
    translation(m, 10, float(step), 0);
    CHECK_OK(coray_instance_set_transform(b, m));
    CHECK_OK(coray_scene_commit(f->scene));
    CorayRay r = make_ray(10, float(step), -5, 0, 0, 1);
    CHECK_OK(coray_intersect1(f->scene, &r, &hit));
    assert_int_equal(hit.instance_id, ib);
    assert_int_equal(hit.geometry_id, before.geometry_id);
  }
  CorayGeometryInfo after = CORAY_GEOMETRY_INFO_INIT;
  CHECK_OK(coray_geometry_get_info(f->box, &after));
  assert_int_equal(after.build_count, before.build_count);  // no per-geometry tree touched
  CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(f->scene, &info));
  assert_int_equal(info.commit_count, 21);  // a fresh scene per test
  assert_int_equal(info.instance_count, 2);
  assert_int_equal(info.triangle_count, 24);
  assert_float_equal(info.bounds_hi[1], 21.0f, 1e-4f);

  CHECK_OK(coray_scene_detach_instance(f->scene, ia));
  CHECK_OK(coray_scene_detach_instance(f->scene, ib));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_detach_instance(f->scene, ib));
  CHECK_MESSAGE("instance_id = 1");
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_release(a));
  CHECK_OK(coray_release(b));
}

static void bad_transforms_are_rejected(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayInstance inst = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &inst));
  float singular[12] = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0};
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_instance_set_transform(inst, singular));
  CHECK_MESSAGE("singular");
  float nan_entry[12] = {1, 0, 0, NAN, 0, 1, 0, 0, 0, 0, 1, 0};
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_instance_set_transform(inst, nan_entry));
  CHECK_MESSAGE("world_from_object[3]");
  float back[12];
  CHECK_OK(coray_instance_get_transform(inst, back));
  assert_float_equal(back[0], 1.0f, 0.0f);
  assert_float_equal(back[3], 0.0f, 0.0f);
  CHECK_OK(coray_release(inst));
}

// A transform that puts a geometry beyond CORAY_MAX_COORDINATE, or scales areas
// beyond float (a tiny mesh scaled up: world size fine, normal matrix overflowing), is
// refused at the scene commit, naming the instance; the previous state stays. A large
// transform inside the bound commits and its hits have finite normals.
static void instance_placements_beyond_float_are_refused_at_commit(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayInstance inst = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &inst));
  uint32_t id = 0;
  CHECK_OK(coray_scene_attach_instance(f->scene, inst, &id));
  float big[12] = {1e15f, 0, 0, 0, 0, 1e15f, 0, 0, 0, 0, 1e15f, 0};  // the box to +-1e15 < 2^60
  CHECK_OK(coray_instance_set_transform(inst, big));
  CHECK_OK(coray_scene_commit(f->scene));
  CorayRay ray = make_ray(0.25e15f, 0.5e15f, -5e15f, 0, 0, 1);
  CorayHit hit;
  CHECK_OK(coray_intersect1(f->scene, &ray, &hit));
  assert_int_equal(hit.instance_id, id);
  assert_true(std::isfinite(hit.Ng_x) && std::isfinite(hit.Ng_y) && std::isfinite(hit.Ng_z) && hit.Ng_z != 0.0f);
  float beyond[12] = {1e20f, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  CHECK_OK(coray_instance_set_transform(inst, beyond));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_commit(f->scene));
  CHECK_MESSAGE("instance 0 (geometry");
  CHECK_MESSAGE("its transform puts the mesh's bounds at x = -1e+20, beyond CORAY_MAX_COORDINATE");
  CHECK_OK(coray_intersect1(f->scene, &ray, &hit));  // the previous state answers
  assert_int_equal(hit.instance_id, id);

  // A triangle of size 1e-15 scaled by 1e20: world size 1e5, but the normal matrix
  // (1e40 an entry) overflows float.
  Mesh tiny;
  tiny.vertices = {0, 0, 0, 1e-15f, 0, 0, 0, 1e-15f, 0};
  tiny.indices = {0, 1, 2};
  CorayGeometry g = make_geometry(f->device, tiny);
  CorayInstance scaled = nullptr;
  CHECK_OK(coray_instance_create(f->device, g, &scaled));
  float up[12] = {1e20f, 0, 0, 0, 0, 1e20f, 0, 0, 0, 0, 1e20f, 0};
  CHECK_OK(coray_instance_set_transform(scaled, up));
  CHECK_OK(coray_instance_set_transform(inst, big));
  uint32_t scaled_id = 0;
  CHECK_OK(coray_scene_attach_instance(f->scene, scaled, &scaled_id));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_commit(f->scene));
  CHECK_MESSAGE("instance 1 (geometry");
  CHECK_MESSAGE("scales areas beyond float");
  CHECK_OK(coray_scene_detach_instance(f->scene, scaled_id));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_release(scaled));
  CHECK_OK(coray_release(g));
  CHECK_OK(coray_release(inst));
}

static void commit_with_uncommitted_geometry_keeps_previous_state(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayInstance good = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &good));
  uint32_t id_good, id_bad;
  CHECK_OK(coray_scene_attach_instance(f->scene, good, &id_good));
  CHECK_OK(coray_scene_commit(f->scene));
  CorayGeometry raw = nullptr;
  CHECK_OK(coray_geometry_create(f->device, &raw));
  uint32_t raw_id;
  CHECK_OK(coray_geometry_get_id(raw, &raw_id));
  CorayInstance bad = nullptr;
  CHECK_OK(coray_instance_create(f->device, raw, &bad));
  CHECK_OK(coray_scene_attach_instance(f->scene, bad, &id_bad));
  CHECK_STATUS(CORAY_ERROR_INVALID_OPERATION, coray_scene_commit(f->scene));
  char expected[128];
  std::snprintf(expected, sizeof expected, "instance %u uses geometry %u, which has not been committed",
                id_bad, raw_id);
  CHECK_MESSAGE(expected);
  // The previous state answers queries.
  CorayRay ray = make_ray(0, 0, -5, 0, 0, 1);
  CorayHit hit;
  CHECK_OK(coray_intersect1(f->scene, &ray, &hit));
  assert_int_equal(hit.instance_id, id_good);
  CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(f->scene, &info));
  assert_int_equal(info.instance_count, 1);
  CHECK_OK(coray_scene_detach_instance(f->scene, id_bad));
  CHECK_OK(coray_scene_detach_instance(f->scene, id_good));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_release(bad));
  CHECK_OK(coray_release(raw));
  CHECK_OK(coray_release(good));
}

static void query_racing_a_commit_is_reported(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayInstance inst = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &inst));
  uint32_t id;
  CHECK_OK(coray_scene_attach_instance(f->scene, inst, &id));
  CHECK_OK(coray_scene_commit(f->scene));
  std::atomic<bool> stop{false};
  std::atomic<long> ok{0}, refused{0}, other{0};
  std::thread reader([&] {
    CorayRay ray = make_ray(0, 0, -5, 0, 0, 1);
    CorayHit hit;
    while (!stop.load()) {
      CorayStatus s = coray_intersect1(f->scene, &ray, &hit);
      if (s == CORAY_OK && hit.t > 3.99f && hit.t < 4.01f) ok++;
      else if (s == CORAY_ERROR_INVALID_OPERATION) refused++;
      else other++;
    }
  });
  // Start committing only once the reader runs, so that the two really overlap
  // even when the machine is busy and the reader thread starts late.
  while (ok.load() == 0 && other.load() == 0) std::this_thread::yield();
  long commits_ok = 0, commits_refused = 0, commits_other = 0;
  for (int i = 0; i < 2000; ++i) {
    CorayStatus s = coray_scene_commit(f->scene);
    if (s == CORAY_OK) commits_ok++;
    else if (s == CORAY_ERROR_INVALID_OPERATION) commits_refused++;
    else commits_other++;
  }
  stop = true;
  reader.join();
  std::printf("race: %ld queries ok, %ld refused; %ld commits ok, %ld refused\n", ok.load(),
              refused.load(), commits_ok, commits_refused);
  assert_int_equal(other.load(), 0);
  assert_int_equal(commits_other, 0);
  assert_true(ok.load() > 0);
  assert_true(commits_ok > 0);
  CHECK_OK(coray_scene_detach_instance(f->scene, id));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_release(inst));
}


// Issue 17: two threads committing one scene both got CORAY_OK and raced on the
// committed state (TSan: write/write). A commit that starts while another runs is
// refused with CORAY_ERROR_INVALID_OPERATION (coray.h, "Threading"); the scene's
// commit count is the number of commits that succeeded.
static void concurrent_commits_of_one_scene_are_refused_not_raced(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  std::vector<CorayInstance> instances(64);
  for (std::size_t i = 0; i < instances.size(); ++i) {
    CHECK_OK(coray_instance_create(f->device, f->box, &instances[i]));
    const float m[12] = {1, 0, 0, 3.0f * float(i), 0, 1, 0, 0, 0, 0, 1, 0};
    CHECK_OK(coray_instance_set_transform(instances[i], m));
    uint32_t id;
    CHECK_OK(coray_scene_attach_instance(f->scene, instances[i], &id));
  }
  CoraySceneInfo before = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(f->scene, &before));
  const int kThreads = 4, kCommits = 200;
  std::atomic<int> ready{0};
  std::atomic<long> ok{0}, refused{0}, other{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&] {
      ready++;
      while (ready.load() < kThreads) std::this_thread::yield();
      for (int i = 0; i < kCommits; ++i) {
        const CorayStatus s = coray_scene_commit(f->scene);
        if (s == CORAY_OK) ok++;
        else if (s == CORAY_ERROR_INVALID_OPERATION && std::strstr(coray_last_error(), "another thread is committing"))
          refused++;
        else other++;
      }
    });
  for (std::thread& t : threads) t.join();
  std::printf("concurrent commits: %ld ok, %ld refused\n", ok.load(), refused.load());
  assert_int_equal(other.load(), 0);
  assert_int_equal(ok.load() + refused.load(), long(kThreads) * kCommits);
  assert_true(ok.load() > 0);
  CoraySceneInfo after = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(f->scene, &after));
  assert_int_equal(after.commit_count - before.commit_count, uint64_t(ok.load()));
  assert_int_equal(after.instance_count, instances.size());
  // The committed state is whole: every instance's box is hit.
  for (std::size_t i = 0; i < instances.size(); i += 9) {
    CorayRay ray = make_ray(3.0f * float(i), 0, -5, 0, 0, 1);
    CorayHit hit;
    CHECK_OK(coray_intersect1(f->scene, &ray, &hit));
    assert_int_equal(hit.instance_id, uint32_t(i));
  }
  for (std::size_t i = 0; i < instances.size(); ++i) {
    CHECK_OK(coray_scene_detach_instance(f->scene, uint32_t(i)));
    CHECK_OK(coray_release(instances[i]));
  }
  CHECK_OK(coray_scene_commit(f->scene));
}

// Issue 17: attaching took O(N) per instance (0.15 / 0.63 / 2.54 s for 25k / 50k /
// 100k). Ids stay the lowest free ones through detaches and reattaches.
static void attach_takes_the_lowest_free_id_at_any_count(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayScene scene;
  CHECK_OK(coray_scene_create(f->device, &scene));
  CorayInstance inst;
  CHECK_OK(coray_instance_create(f->device, f->box, &inst));
  const uint32_t n = 100000;
  uint32_t id = 0;
  for (uint32_t i = 0; i < n; ++i) {
    CHECK_OK(coray_scene_attach_instance(scene, inst, &id));
    if (id != i) fail_msg("attachment %u got id %u", i, id);
  }
  for (uint32_t i : {70000u, 5u, 99999u, 12345u, 6u}) CHECK_OK(coray_scene_detach_instance(scene, i));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_detach_instance(scene, 5));
  CHECK_MESSAGE("instance_id = 5 is not attached");
  for (uint32_t expected : {5u, 6u, 12345u, 70000u, 99999u, 100000u}) {
    CHECK_OK(coray_scene_attach_instance(scene, inst, &id));
    if (id != expected) fail_msg("got id %u, expected the lowest free %u", id, expected);
  }
  // Detach everything from the end: the table shrinks, and ids start again at 0.
  for (uint32_t i = n + 1; i-- > 0;) CHECK_OK(coray_scene_detach_instance(scene, i));
  CHECK_OK(coray_scene_attach_instance(scene, inst, &id));
  assert_int_equal(id, 0);
  CHECK_OK(coray_scene_commit(scene));
  CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
  CHECK_OK(coray_scene_get_info(scene, &info));
  assert_int_equal(info.instance_count, 1);
  CHECK_OK(coray_release(inst));
  CHECK_OK(coray_release(scene));
}

static void query_arguments_are_checked(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CHECK_OK(coray_scene_commit(f->scene));
  CorayRay ray = make_ray(0, 0, -5, 0, 0, 1);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_intersect1(f->scene, &ray, nullptr));
  CHECK_MESSAGE("hit is NULL");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_intersect1(f->scene, nullptr, nullptr));
  alignas(64) unsigned char storage[sizeof(CorayRay8) + 64];
  auto* misaligned = reinterpret_cast<CorayRay8*>(storage + 4);
  alignas(32) CorayHit8 hits;
  int32_t valid[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_intersect8(valid, f->scene, misaligned, &hits));
  CHECK_MESSAGE("not aligned to 32 bytes");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_intersect_stream(f->scene, nullptr, nullptr, 3));
  uint32_t count;
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_intersect_all1(f->scene, &ray, nullptr, 2, &count));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_set_flags(f->scene, 0x100));
}

static void packets_streams_and_all_hits_agree_with_single_rays(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  // Two boxes in a row along z; the front one transparent.
  CorayGeometry glass = make_geometry(f->device, make_box(-1, 1), CORAY_GEOMETRY_TRANSPARENT);
  CorayInstance front = nullptr, back = nullptr;
  CHECK_OK(coray_instance_create(f->device, glass, &front));
  CHECK_OK(coray_instance_create(f->device, f->box, &back));
  float m[12];
  translation(m, 0, 0, 5);
  CHECK_OK(coray_instance_set_transform(back, m));
  uint32_t id_front, id_back;
  CHECK_OK(coray_scene_attach_instance(f->scene, front, &id_front));
  CHECK_OK(coray_scene_attach_instance(f->scene, back, &id_back));
  CHECK_OK(coray_scene_set_flags(f->scene, CORAY_SCENE_ROBUST));
  CHECK_OK(coray_scene_commit(f->scene));

  alignas(64) CorayRay16 rays;
  alignas(64) CorayHit16 hits;
  int32_t valid[16];
  std::vector<CorayRay> singles(16);
  for (int i = 0; i < 16; ++i) {
    float x = -1.5f + 3.0f * float(i % 4) / 3.0f, y = -1.2f + 2.4f * float(i / 4) / 3.0f;
    singles[i] = make_ray(0.1f, 0.2f, -5, x * 0.2f, y * 0.2f, 1);
    rays.org_x[i] = singles[i].org_x; rays.org_y[i] = singles[i].org_y; rays.org_z[i] = singles[i].org_z;
    rays.dir_x[i] = singles[i].dir_x; rays.dir_y[i] = singles[i].dir_y; rays.dir_z[i] = singles[i].dir_z;
    rays.tnear[i] = 0; rays.tfar[i] = INFINITY;
    valid[i] = (i == 5) ? 0 : -1;
    hits.t[i] = -123.0f;
  }
  CHECK_OK(coray_intersect16(valid, f->scene, &rays, &hits));
  std::vector<CorayHit> stream(16);
  CHECK_OK(coray_intersect_stream(f->scene, singles.data(), stream.data(), 16));
  for (int i = 0; i < 16; ++i) {
    CorayHit h;
    CHECK_OK(coray_intersect1(f->scene, &singles[i], &h));
    assert_int_equal(stream[i].primitive_id, h.primitive_id);
    if (i == 5) {
      assert_float_equal(hits.t[i], -123.0f, 0.0f);  // inactive lane untouched
      continue;
    }
    assert_int_equal(hits.primitive_id[i], h.primitive_id);
    assert_int_equal(hits.instance_id[i], h.instance_id);
    if (h.geometry_id != CORAY_INVALID_ID) assert_float_equal(hits.t[i], h.t, 1e-4f * h.t);
    // All hits: front box (two faces, transparent) then the back box's front face.
    CorayHit list[8];
    uint32_t count = 0;
    CHECK_OK(coray_intersect_all1(f->scene, &singles[i], list, 8, &count));
    if (h.instance_id == id_front) {
      // The ray leaves the front box; whether it then meets the back box is what a
      // first-hit query from just behind the front box says.
      assert_true(count == 2 || count == 3);
      assert_int_equal(list[0].instance_id, id_front);
      assert_int_equal(list[1].instance_id, id_front);
      assert_true(list[0].t < list[1].t);
      CorayRay behind = singles[i];
      behind.tnear = list[1].t * 1.001f;
      CorayHit next;
      CHECK_OK(coray_intersect1(f->scene, &behind, &next));
      if (count == 3) {
        assert_int_equal(list[2].instance_id, id_back);
        assert_true(list[1].t < list[2].t);
        assert_float_equal(list[2].t, next.t, 1e-4f * next.t);
      } else {
        assert_int_equal(next.geometry_id, CORAY_INVALID_ID);
      }
    }
  }
  // Occlusion through the packet API.
  int32_t occluded[16];
  CHECK_OK(coray_occluded16(valid, f->scene, &rays, occluded));
  for (int i = 0; i < 16; ++i) {
    if (i == 5) continue;
    CorayHit h;
    CHECK_OK(coray_intersect1(f->scene, &singles[i], &h));
    assert_int_equal(occluded[i], h.geometry_id != CORAY_INVALID_ID ? 1 : 0);
  }
  CHECK_OK(coray_scene_detach_instance(f->scene, id_front));
  CHECK_OK(coray_scene_detach_instance(f->scene, id_back));
  CHECK_OK(coray_scene_set_flags(f->scene, 0));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_release(front));
  CHECK_OK(coray_release(back));
  CHECK_OK(coray_release(glass));
}

// coray.h, CorayRay: a negative tnear (any size, down to a subnormal and -inf) makes
// the ray miss in every query, on every ISA and with either triangle test; -0 counts
// as 0. Rays with tnear >= 0 hit the box as the single-ray query says.
static void negative_tnear_misses_in_every_query(void**) {
  const float tnears[8] = {-1.0f, -1e-30f, -1e-40f, -INFINITY, -0.0f, 0.0f, -4.0f, 1.0f};
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    if (!coray_test_cpu_has(isa)) continue;
    CorayDevice device = nullptr;
    CHECK_OK(coray_device_create((std::string("isa=") + isa).c_str(), &device));
    CorayGeometry box = make_geometry(device, make_box(-1, 1));
    CorayInstance instance = nullptr;
    CorayScene scene = nullptr;
    CHECK_OK(coray_instance_create(device, box, &instance));
    CHECK_OK(coray_scene_create(device, &scene));
    uint32_t instance_id = 0;
    CHECK_OK(coray_scene_attach_instance(scene, instance, &instance_id));
    for (uint32_t flags : {0u, uint32_t(CORAY_SCENE_ROBUST)}) {
      CHECK_OK(coray_scene_set_flags(scene, flags));
      CHECK_OK(coray_scene_commit(scene));
      std::vector<CorayRay> rays(16);
      alignas(64) CorayRay16 r16;
      for (int i = 0; i < 16; ++i) {
        rays[i] = make_ray(-0.5f + 0.07f * float(i), 0.3f, -5, 0.01f, -0.02f, 1, tnears[i % 8]);
        r16.org_x[i] = rays[i].org_x, r16.org_y[i] = rays[i].org_y, r16.org_z[i] = rays[i].org_z;
        r16.dir_x[i] = rays[i].dir_x, r16.dir_y[i] = rays[i].dir_y, r16.dir_z[i] = rays[i].dir_z;
        r16.tnear[i] = rays[i].tnear, r16.tfar[i] = rays[i].tfar;
      }
      alignas(16) CorayRay4 r4;
      alignas(32) CorayRay8 r8;
      for (int i = 0; i < 8; ++i) {
        const int k = i % 4;
        r8.org_x[i] = r16.org_x[i], r8.org_y[i] = r16.org_y[i], r8.org_z[i] = r16.org_z[i], r8.tnear[i] = r16.tnear[i];
        r8.dir_x[i] = r16.dir_x[i], r8.dir_y[i] = r16.dir_y[i], r8.dir_z[i] = r16.dir_z[i], r8.tfar[i] = r16.tfar[i];
        if (i >= 4) continue;
        r4.org_x[k] = r16.org_x[i + 4], r4.org_y[k] = r16.org_y[i + 4], r4.org_z[k] = r16.org_z[i + 4];
        r4.dir_x[k] = r16.dir_x[i + 4], r4.dir_y[k] = r16.dir_y[i + 4], r4.dir_z[k] = r16.dir_z[i + 4];
        r4.tnear[k] = r16.tnear[i + 4], r4.tfar[k] = r16.tfar[i + 4];
      }
      const int32_t valid[16] = {-1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1, -1};
      alignas(16) CorayHit4 h4;
      alignas(32) CorayHit8 h8;
      alignas(64) CorayHit16 h16;
      int32_t o4[4], o8[8], o16[16];
      CHECK_OK(coray_intersect4(valid, scene, &r4, &h4));
      CHECK_OK(coray_intersect8(valid, scene, &r8, &h8));
      CHECK_OK(coray_intersect16(valid, scene, &r16, &h16));
      CHECK_OK(coray_occluded4(valid, scene, &r4, o4));
      CHECK_OK(coray_occluded8(valid, scene, &r8, o8));
      CHECK_OK(coray_occluded16(valid, scene, &r16, o16));
      std::vector<CorayHit> stream(16);
      std::vector<uint8_t> stream_occluded(16);
      CHECK_OK(coray_intersect_stream(scene, rays.data(), stream.data(), 16));
      CHECK_OK(coray_occluded_stream(scene, rays.data(), stream_occluded.data(), 16));
      for (int i = 0; i < 16; ++i) {
        const bool negative = std::signbit(rays[i].tnear) && rays[i].tnear != 0.0f;
        CorayHit h;
        int32_t occluded = -1;
        uint32_t all = 99;
        CorayHit list[4];
        CHECK_OK(coray_intersect1(scene, &rays[i], &h));
        CHECK_OK(coray_occluded1(scene, &rays[i], &occluded));
        CHECK_OK(coray_intersect_all1(scene, &rays[i], list, 4, &all));
        if (negative) {
          if (h.geometry_id != CORAY_INVALID_ID || !std::isinf(h.t) || occluded != 0 || all != 0)
            fail_msg("isa %s flags %u ray %d tnear %g: hit t %g, occluded %d, %u all-hits", isa, flags, i,
                     rays[i].tnear, h.t, occluded, all);
        } else {
          assert_int_not_equal(h.geometry_id, CORAY_INVALID_ID);  // tnear 0, -0 and 1 all hit the box
          assert_int_equal(occluded, 1);
          assert_true(all >= 1);
        }
        assert_int_equal(h16.primitive_id[i], h.primitive_id);
        assert_int_equal(o16[i], occluded);
        assert_int_equal(stream[i].primitive_id, h.primitive_id);
        assert_int_equal(stream_occluded[i], occluded);
        if (i < 8) {
          assert_int_equal(h8.primitive_id[i], h.primitive_id);
          assert_int_equal(o8[i], occluded);
        }
        if (i >= 4 && i < 8) {
          assert_int_equal(h4.primitive_id[i - 4], h.primitive_id);
          assert_int_equal(o4[i - 4], occluded);
        }
      }
    }
    CHECK_OK(coray_release(scene));
    CHECK_OK(coray_release(instance));
    CHECK_OK(coray_release(box));
    CHECK_OK(coray_release(device));
  }
}

static coray::Scene& scene_object(CorayScene s) { return static_cast<coray::Scene&>(*coray::handle_lookup(s)); }

static CorayMaterial make_material(CorayDevice device, float opacity, CorayTexture texture = nullptr,
                                   uint32_t alpha_is_opacity = 0) {
  CorayMaterialDesc d{};
  coray_material_desc_init(&d);
  d.opacity = opacity;
  d.diffuse_texture = texture;
  d.texture_alpha_is_opacity = alpha_is_opacity;
  CorayMaterial m = nullptr;
  CHECK_OK(coray_material_create(device, &d, &m));
  return m;
}

static void commit_snapshots_materials_and_textures(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  const float texels[4] = {1, 1, 1, 1};
  CorayTexture tex = nullptr;
  CHECK_OK(coray_texture_create_from_rgba32f(f->device, 1, 1, texels, 0, &tex));
  CorayMaterial on_geometry = make_material(f->device, 1.0f, tex);
  CorayMaterial on_instance = make_material(f->device, 1.0f, tex);  // same texture: stored once
  CorayGeometry plain = make_geometry(f->device, make_box(-1, 1));
  CHECK_OK(coray_geometry_set_material(f->box, on_geometry));
  CorayInstance a = nullptr, b = nullptr, c = nullptr, d = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &a));       // the geometry's material
  CHECK_OK(coray_instance_create(f->device, f->box, &b));       // its own
  CHECK_OK(coray_instance_create(f->device, plain, &c));        // the default
  CHECK_OK(coray_instance_create(f->device, plain, &d));        // its own, shared with b
  CHECK_OK(coray_instance_set_material(b, on_instance));
  CHECK_OK(coray_instance_set_material(d, on_instance));
  uint32_t ids[4];
  CorayInstance all[4] = {a, b, c, d};
  for (int i = 0; i < 4; ++i) CHECK_OK(coray_scene_attach_instance(f->scene, all[i], &ids[i]));
  CHECK_OK(coray_scene_commit(f->scene));
  {
    coray::Scene::Reader reader(scene_object(f->scene));
    const coray::RenderScene& rs = reader.render_scene();
    assert_ptr_equal(rs.accel, &reader.accel());
    assert_int_equal(rs.materials.size(), 3);  // default, on_geometry, on_instance
    assert_float_equal(rs.materials[0].diffuse[0], coray::default_material().diffuse[0], 0.0f);
    assert_int_equal(rs.materials[0].diffuse_texture, -1);
    assert_int_equal(rs.instance_material.size(), 4);
    assert_int_equal(rs.instance_material[0], 1);
    assert_int_equal(rs.instance_material[1], 2);
    assert_int_equal(rs.instance_material[2], 0);
    assert_int_equal(rs.instance_material[3], 2);
    assert_int_equal(rs.textures.size(), 1);
    assert_int_equal(rs.materials[1].diffuse_texture, 0);
    assert_int_equal(rs.materials[2].diffuse_texture, 0);
    assert_true(rs.features & coray::kFeatureTextures);
    assert_int_equal(int(rs.textures[0]->wrap_u), int(coray::WrapMode::kRepeat));
  }
  // Wrap and material changes reach the scene at its next commit only.
  CHECK_OK(coray_texture_set_wrap(tex, CORAY_TEXTURE_WRAP_CLAMP, CORAY_TEXTURE_WRAP_CLAMP));
  CorayMaterialDesc md{};
  coray_material_desc_init(&md);
  md.diffuse[2] = 0.25f;
  CHECK_OK(coray_material_set(on_instance, &md));
  {
    coray::Scene::Reader reader(scene_object(f->scene));
    assert_int_equal(int(reader.render_scene().textures[0]->wrap_u), int(coray::WrapMode::kRepeat));
    assert_float_equal(reader.render_scene().materials[2].diffuse[2], 0.8f, 0.0f);
  }
  CHECK_OK(coray_scene_commit(f->scene));
  {
    coray::Scene::Reader reader(scene_object(f->scene));
    const coray::RenderScene& rs = reader.render_scene();
    assert_int_equal(int(rs.textures[0]->wrap_u), int(coray::WrapMode::kClamp));
    assert_float_equal(rs.materials[2].diffuse[2], 0.25f, 0.0f);
    assert_int_equal(rs.materials[2].diffuse_texture, -1);  // md has no texture
  }
  for (int i = 0; i < 4; ++i) CHECK_OK(coray_scene_detach_instance(f->scene, ids[i]));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_geometry_set_material(f->box, nullptr));
  for (CorayInstance i : all) CHECK_OK(coray_release(i));
  for (void* h : {static_cast<void*>(plain), static_cast<void*>(on_geometry), static_cast<void*>(on_instance),
                  static_cast<void*>(tex)})
    CHECK_OK(coray_release(h));
}

static void materials_that_let_light_through_make_instances_transparent(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  // Three boxes along z; the first two are transparent through their materials
  // (opacity, then texture alpha), the third is opaque.
  const float texels[4] = {1, 1, 1, 0.5f};
  CorayTexture alpha = nullptr;
  CHECK_OK(coray_texture_create_from_rgba32f(f->device, 1, 1, texels, 0, &alpha));
  CorayMaterial half = make_material(f->device, 0.5f);
  CorayMaterial alpha_map = make_material(f->device, 1.0f, alpha, 1);
  CorayMaterial opaque = make_material(f->device, 1.0f, alpha, 0);
  CorayInstance boxes[3] = {};
  uint32_t ids[3];
  for (int i = 0; i < 3; ++i) {
    CHECK_OK(coray_instance_create(f->device, f->box, &boxes[i]));
    float m[12];
    translation(m, 0, 0, 4.0f * float(i));
    CHECK_OK(coray_instance_set_transform(boxes[i], m));
    CHECK_OK(coray_scene_attach_instance(f->scene, boxes[i], &ids[i]));
  }
  CHECK_OK(coray_geometry_set_material(f->box, half));       // boxes 0 and 2 (overridden below)
  CHECK_OK(coray_instance_set_material(boxes[1], alpha_map));
  CHECK_OK(coray_instance_set_material(boxes[2], opaque));
  CHECK_OK(coray_scene_commit(f->scene));
  CorayRay ray = make_ray(0, 0, -5, 0, 0, 1);
  CorayHit hits[8];
  uint32_t count = 0;
  CHECK_OK(coray_intersect_all1(f->scene, &ray, hits, 8, &count));
  assert_int_equal(count, 5);  // two faces of box 0, two of box 1, the front face of box 2
  assert_int_equal(hits[0].instance_id, ids[0]);
  assert_int_equal(hits[2].instance_id, ids[1]);
  assert_int_equal(hits[4].instance_id, ids[2]);
  {
    coray::Scene::Reader reader(scene_object(f->scene));
    assert_true(reader.render_scene().features & coray::kFeatureTransparency);
  }
  // Back to opaque materials: the first box stops the ray.
  CHECK_OK(coray_geometry_set_material(f->box, opaque));
  CHECK_OK(coray_instance_set_material(boxes[1], nullptr));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_intersect_all1(f->scene, &ray, hits, 8, &count));
  assert_int_equal(count, 1);
  for (int i = 0; i < 3; ++i) CHECK_OK(coray_scene_detach_instance(f->scene, ids[i]));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_geometry_set_material(f->box, nullptr));
  for (CorayInstance i : boxes) CHECK_OK(coray_release(i));
  for (void* h : {static_cast<void*>(half), static_cast<void*>(alpha_map), static_cast<void*>(opaque),
                  static_cast<void*>(alpha)})
    CHECK_OK(coray_release(h));
}

static void instance_set_material_checks_its_handles(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayInstance inst = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &inst));
  CorayMaterial m = make_material(f->device, 1.0f);
  CHECK_OK(coray_instance_set_material(inst, m));
  CHECK_OK(coray_instance_set_material(inst, nullptr));
  check_handle_errors(f->device, "instance", "CorayInstance",
                      [&](void* h) { return coray_instance_set_material(static_cast<CorayInstance>(h), m); });
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_instance_set_material(inst, static_cast<CorayMaterial>(static_cast<void*>(f->scene))));
  CHECK_MESSAGE("material is a CorayScene, expected a CorayMaterial");
  CorayDevice other = nullptr;
  CHECK_OK(coray_device_create(nullptr, &other));
  CorayMaterial foreign = make_material(other, 1.0f);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_instance_set_material(inst, foreign));
  CHECK_MESSAGE("material belongs to another device than the instance");
  CHECK_OK(coray_release(foreign));
  CHECK_OK(coray_release(other));
  CHECK_OK(coray_release(m));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_instance_set_material(inst, m));  // dead
  CHECK_OK(coray_release(inst));
}

// coray_scene_get_instance / coray_scene_get_light: a new handle each call (one
// reference, released by the caller) to the attached object, also after the caller
// released its own; changes through it show at the next commit; bad ids, NULL
// outputs and dead scenes are refused with *out untouched.
static void get_instance_and_light_return_new_handles(void** state) {
  auto* f = static_cast<Fixture*>(*state);
  CorayInstance a = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &a));
  uint32_t id = 99;
  CHECK_OK(coray_scene_attach_instance(f->scene, a, &id));
  CHECK_OK(coray_release(a));  // the scene keeps it
  const uint64_t live = coray::handle_live_count();
  CorayInstance got = nullptr, again = nullptr;
  CHECK_OK(coray_scene_get_instance(f->scene, id, &got));
  CHECK_OK(coray_scene_get_instance(f->scene, id, &again));
  assert_ptr_not_equal(got, again);
  assert_int_equal(coray::handle_live_count(), live + 2);
  float m[12];
  translation(m, 0, 0, 3);
  CHECK_OK(coray_instance_set_transform(got, m));
  float read[12];
  CHECK_OK(coray_instance_get_transform(again, read));  // one instance behind both
  assert_memory_equal(read, m, sizeof m);
  CHECK_OK(coray_scene_commit(f->scene));
  CorayRay ray = make_ray(0.2f, 0.3f, -5, 0, 0, 1);
  CorayHit hit;
  CHECK_OK(coray_intersect1(f->scene, &ray, &hit));
  assert_float_equal(hit.t, 7.0f, 1e-5f);
  CHECK_OK(coray_release(got));
  CHECK_OK(coray_release(again));
  assert_int_equal(coray::handle_live_count(), live);

  CorayInstance untouched = reinterpret_cast<CorayInstance>(uintptr_t(0x1234));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_get_instance(f->scene, 1, &untouched));
  CHECK_MESSAGE("instance_id = 1 is not attached to this scene");
  assert_ptr_equal(untouched, reinterpret_cast<CorayInstance>(uintptr_t(0x1234)));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_get_instance(f->scene, id, nullptr));
  CHECK_MESSAGE("out_instance");

  CorayLightDesc desc{};  // struct_size 0: desc_init fills the whole struct
  coray_light_desc_init(CORAY_LIGHT_OMNI, &desc);
  desc.intensity = 7.0f;
  CorayLight light = nullptr;
  CHECK_OK(coray_light_create(f->device, &desc, &light));
  uint32_t light_id = 99;
  CHECK_OK(coray_scene_attach_light(f->scene, light, &light_id));
  CHECK_OK(coray_release(light));
  CorayLight got_light = nullptr;
  CHECK_OK(coray_scene_get_light(f->scene, light_id, &got_light));
  CorayLightDesc back{};
  coray_light_desc_init(CORAY_LIGHT_OMNI, &back);
  CHECK_OK(coray_light_get(got_light, &back));
  assert_float_equal(back.intensity, 7.0f, 0.0f);
  CHECK_OK(coray_release(got_light));
  CorayLight untouched_light = reinterpret_cast<CorayLight>(uintptr_t(0x5678));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_get_light(f->scene, light_id + 1, &untouched_light));
  CHECK_MESSAGE("light_id = 1 is not attached to this scene");
  assert_ptr_equal(untouched_light, reinterpret_cast<CorayLight>(uintptr_t(0x5678)));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_get_light(f->scene, light_id, nullptr));

  CorayScene dead = nullptr;
  CHECK_OK(coray_scene_create(f->device, &dead));
  CHECK_OK(coray_release(dead));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_get_instance(dead, 0, &got));
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_scene_get_light(dead, 0, &got_light));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(query_before_commit_is_invalid_operation, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(empty_scene_misses_everything, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(moving_an_instance_rebuilds_only_the_top_level, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(bad_transforms_are_rejected, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(instance_placements_beyond_float_are_refused_at_commit, setup_scene_fixture,
                                      teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(commit_with_uncommitted_geometry_keeps_previous_state, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(concurrent_commits_of_one_scene_are_refused_not_raced, setup_scene_fixture,
                                      teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(attach_takes_the_lowest_free_id_at_any_count, setup_scene_fixture,
                                      teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(query_racing_a_commit_is_reported, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(query_arguments_are_checked, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(packets_streams_and_all_hits_agree_with_single_rays, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test(negative_tnear_misses_in_every_query),
      cmocka_unit_test_setup_teardown(commit_snapshots_materials_and_textures, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(materials_that_let_light_through_make_instances_transparent, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(instance_set_material_checks_its_handles, setup_scene_fixture, teardown_scene_fixture),
      cmocka_unit_test_setup_teardown(get_instance_and_light_return_new_handles, setup_scene_fixture, teardown_scene_fixture),
  };
  return cmocka_run_group_tests_name("CorayScene", tests, nullptr, nullptr);
}
