// Traversal kernels against the brute-force reference: the scalar table here, each
// SIMD table in traverse_test_<isa>.cpp; edge cases (axis-aligned rays, rays in split
// and triangle planes, -0, NaN, Inf, empty and degenerate scenes, far offsets, tfar =
// 0, tnear = tfar) for every table this CPU runs.
#include <cstring>

#include "accel/brute_force.h"

#include "test_util.h"

using namespace coray_test;

static void random_scenes_scalar(void**) {
  World w;
  build_world(w, 7u, 2048);
  assert_true(run_world_suite(*coray::query_kernels_scalar(), w, "random world"));
}

// Tables this CPU can run.
static std::vector<const coray::QueryKernels*> tables() {
  std::vector<const coray::QueryKernels*> t = {coray::query_kernels_scalar()};
  if (coray_test_cpu_has("sse4")) t.push_back(coray::query_kernels_sse4());
  if (coray_test_cpu_has("avx2")) t.push_back(coray::query_kernels_avx2());
  if (coray_test_cpu_has("avx512") && coray::query_kernels_avx512()) t.push_back(coray::query_kernels_avx512());
  else std::printf("note: avx512 table not run (CPU lacks AVX-512)\n");
  return t;
}

// Builds fast + robust accels of a scene made of the given meshes (identity
// instances), and references for the rays.
static void finish_world(World& w) {
  for (size_t m = 0; m < w.scene.meshes.size(); ++m) {
    TestInstance in;
    identity(in.m);
    in.mesh = int(m), in.instance_id = uint32_t(m), in.geometry_id = uint32_t(m), in.transparent = false;
    w.scene.instances.push_back(in);
  }
  w.scene.build(false);
  w.robust = build_robust_accel(w.scene);
  w.refs.resize(w.rays.size());
  for (size_t i = 0; i < w.rays.size(); ++i) reference_hits(w.scene, w.rays[i], w.refs[i]);
}

// A grid in z = 0 (shared vertices) and a soup: rays along the axes (+0 and -0
// components), rays lying in split planes and in the grid's plane, at grid vertices.
static void axis_aligned_and_plane_rays(void**) {
  World w;
  std::mt19937 rng(5);
  TestMesh grid;
  const int n = 8;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) {
      grid.vertices.push_back(-1.0f + 2.0f * x / n);
      grid.vertices.push_back(-1.0f + 2.0f * y / n);
      grid.vertices.push_back(0.0f);
    }
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      const uint32_t t[6] = {a, b, d, a, d, c};
      grid.indices.insert(grid.indices.end(), t, t + 6);
    }
  w.scene.meshes.push_back(grid);
  w.scene.meshes.push_back(make_soup(rng, 400, 1.0f, 0.2f));
  const TestMesh& soup = w.scene.meshes[1];
  std::uniform_real_distribution<float> U(-1.2f, 1.2f);
  const float mz = -0.0f;
  for (int i = 0; i < 3000; ++i) {
    float o[3] = {U(rng), U(rng), U(rng)};
    float d[3] = {0, 0, 0};
    const int axis = i % 3;
    d[axis] = (i / 3) % 2 ? 1.0f : -1.0f;
    for (int a = 0; a < 3; ++a)
      if (a != axis && (i / 6) % 2) d[a] = mz;  // -0 components
    if (i % 4 == 0) {
      // Lie in the planes of soup vertices (the builder's split candidates).
      const float* v = &soup.vertices[3 * (rng() % (soup.vertices.size() / 3))];
      for (int a = 0; a < 3; ++a)
        if (a != axis) o[a] = v[a];
    }
    if (i % 5 == 0 && axis == 2) {  // at grid vertices
      o[0] = -1.0f + 2.0f * float(rng() % (n + 1)) / n;
      o[1] = -1.0f + 2.0f * float(rng() % (n + 1)) / n;
    }
    if (i % 7 == 0) o[2] = 0.0f, d[2] = 0.0f, d[0] = 1.0f, d[1] = 0.37f;  // in the grid's plane
    o[axis] = d[axis] > 0 ? -2.0f : 2.0f;
    w.rays.push_back(make_ray(o, d, 0.0f, INFINITY));
  }
  finish_world(w);
  for (const coray::QueryKernels* k : tables()) {
    const SuiteResult r = run_suite(*k, w.scene, *w.robust, w.rays, w.refs, true, "axis-aligned / in-plane rays");
    std::printf("  => failures %llu, near-ties %llu of %llu (edge-aimed rays: ties expected, not limited)\n",
                (unsigned long long)r.failures, (unsigned long long)r.near_ties, (unsigned long long)r.checks);
    assert_int_equal(r.failures, 0);
  }
}

// NaN anywhere -> miss; Inf origin or direction -> miss (documented: non-finite
// origin/direction is invalid); tfar = +inf fine; tnear = +inf finds nothing; zero
// direction, tnear < 0 and tnear > tfar miss; tfar = 0 and tnear = tfar.
static void special_values(void**) {
  World w;
  std::mt19937 rng(9);
  w.scene.meshes.push_back(make_soup(rng, 300, 1.0f, 0.3f));
  const float nan = NAN, inf = INFINITY;
  const CorayRay base{0.1f, 0.2f, -3.0f, 0.0f, 0.01f, 0.02f, 1.0f, inf};
  for (int field = 0; field < 8; ++field)
    for (float bad : {nan, inf, -inf}) {
      CorayRay r = base;
      (&r.org_x)[field] = bad;
      w.rays.push_back(r);
    }
  CorayRay r = base;
  r.dir_x = r.dir_y = r.dir_z = 0.0f;
  w.rays.push_back(r);  // zero direction
  r = base, r.tnear = -1.0f;
  w.rays.push_back(r);  // tnear < 0
  r = base, r.tnear = 5.0f, r.tfar = 4.0f;
  w.rays.push_back(r);  // tnear > tfar
  // tfar = 0 and tnear = tfar at random positions along rays that hit.
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  for (int i = 0; i < 400; ++i) {
    float o[3] = {U(rng) * 3, U(rng) * 3, U(rng) * 3}, d[3];
    random_unit(rng, d);
    const float t = i % 2 ? 0.0f : 2.0f * (U(rng) + 1.0f);
    w.rays.push_back(make_ray(o, d, t, t));
  }
  finish_world(w);
  for (const coray::QueryKernels* k : tables()) {
    const SuiteResult res = run_suite(*k, w.scene, *w.robust, w.rays, w.refs, true, "NaN/Inf/invalid/tfar=0/tnear=tfar");
    assert_int_equal(res.failures, 0);
    // Explicitly: every NaN/Inf/invalid ray misses with the canonical miss record.
    for (size_t i = 0; i < 27; ++i) {
      const CorayRay& x = w.rays[i];
      const bool tfar_inf_ok = (i == 7 * 3 + 1);  // tfar = +inf is a valid ray
      CorayHit h;
      k->intersect1(*w.scene.accel, x, h);
      if (tfar_inf_ok) continue;
      assert_true(is_miss(h));
      assert_false(k->occluded1(*w.scene.accel, x));
      CorayHit all[4];
      assert_int_equal(k->intersect_all1(*w.scene.accel, x, all, 4), 0);
    }
  }
}

// Empty scene, an instance of an empty mesh, and a mesh of only degenerate triangles.
static void empty_and_degenerate(void**) {
  std::vector<CorayRay> rays;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  for (int i = 0; i < 512; ++i) {
    float o[3] = {U(rng), U(rng), U(rng)}, d[3];
    random_unit(rng, d);
    rays.push_back(make_ray(o, d, 0.0f, INFINITY));
  }
  const float eye[3] = {0.1f, 0.2f, -3.0f};
  camera_rays(rays, eye, 16, 0.5f);
  TestMesh degen;
  const float v[] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 0, 1, 0, 0.5f, 0.5f, 0.5f, 1e-30f, 0, 0};
  degen.vertices.assign(v, v + sizeof v / sizeof v[0]);
  const uint32_t idx[] = {0, 1, 2, 3, 4, 5, 0, 0, 0, 5, 5, 3, 0, 6, 1};  // collinear, repeated, ...
  degen.indices.assign(idx, idx + sizeof idx / sizeof idx[0]);
  degen.build();
  TestMesh empty;
  empty.build();
  std::vector<std::unique_ptr<coray::SceneAccel>> scenes;
  for (int robust = 0; robust < 2; ++robust) {
    scenes.push_back(coray::build_scene_accel(nullptr, 0, robust));
    coray::InstanceInput in[2];
    for (int j = 0; j < 2; ++j) {
      identity(in[j].world_from_object);
      in[j].instance_id = uint32_t(j), in[j].geometry_id = uint32_t(j), in[j].transparent = false;
    }
    in[0].mesh = degen.accel;
    in[1].mesh = empty.accel;
    scenes.push_back(coray::build_scene_accel(in, 2, robust));
  }
  for (const coray::QueryKernels* k : tables()) {
    uint64_t not_missed = 0;
    for (const auto& s : scenes) {
      std::vector<CorayHit> hits(rays.size());
      std::vector<uint8_t> occ(rays.size());
      k->intersect_stream(*s, rays.data(), hits.data(), rays.size());
      k->occluded_stream(*s, rays.data(), occ.data(), rays.size());
      for (size_t i = 0; i < rays.size(); ++i) {
        CorayHit h;
        k->intersect1(*s, rays[i], h);
        CorayHit all[2];
        not_missed += !is_miss(h) + !is_miss(hits[i]) + occ[i] + k->occluded1(*s, rays[i]) +
                      k->intersect_all1(*s, rays[i], all, 2);
      }
      for (size_t base = 0; base + 16 <= rays.size(); base += 16) {
        alignas(64) CorayRay16 r;
        alignas(64) CorayHit16 h;
        alignas(64) int32_t valid[16], o[16];
        for (int i = 0; i < 16; ++i) {
          const CorayRay& x = rays[base + i];
          r.org_x[i] = x.org_x, r.org_y[i] = x.org_y, r.org_z[i] = x.org_z, r.tnear[i] = x.tnear;
          r.dir_x[i] = x.dir_x, r.dir_y[i] = x.dir_y, r.dir_z[i] = x.dir_z, r.tfar[i] = x.tfar;
          valid[i] = -1;
        }
        k->intersect16(*s, valid, r, h);
        k->occluded16(*s, valid, r, o);
        for (int i = 0; i < 16; ++i) {
          const CorayHit x{h.t[i], h.u[i], h.v[i], h.Ng_x[i], h.Ng_y[i], h.Ng_z[i], h.geometry_id[i], h.primitive_id[i], h.instance_id[i]};
          not_missed += !is_miss(x) + (o[i] != 0);
        }
      }
    }
    std::printf(" [%s] empty / degenerate scenes: %llu non-misses\n", k->isa_name, (unsigned long long)not_missed);
    assert_int_equal(not_missed, 0);
  }
}

// A mesh 10^5 units from the origin (object-space coordinates), robust on: brute
// force agreement; camera and random rays from nearby.
static void far_from_origin(void**) {
  World w;
  std::mt19937 rng(17);
  TestMesh soup = make_soup(rng, 800, 1.0f, 0.2f);
  const float c[3] = {0.0f, 0.0f, 0.0f};
  TestMesh sphere = make_icosphere(3, 0.7f, c);
  for (TestMesh* m : {&soup, &sphere})
    for (size_t i = 0; i < m->vertices.size(); i += 3) m->vertices[i] += 1e5f, m->vertices[i + 1] -= 1e5f;
  w.scene.meshes.push_back(soup);
  w.scene.meshes.push_back(sphere);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  for (int i = 0; i < 3000; ++i) {
    float o[3] = {1e5f + U(rng) * 3, -1e5f + U(rng) * 3, U(rng) * 3}, d[3];
    if (i < 1024) {
      o[0] = 1e5f + 0.3f, o[1] = -1e5f + 0.2f, o[2] = -4.0f;  // a pinhole camera
      d[0] = ((i % 32) + 0.5f) / 32 - 0.5f, d[1] = ((i / 32) + 0.5f) / 32 - 0.5f, d[2] = 1.0f;
    } else {
      random_unit(rng, d);
    }
    w.rays.push_back(make_ray(o, d, 0.0f, INFINITY));
  }
  finish_world(w);
  for (const coray::QueryKernels* k : tables()) {
    // Only the robust half is asserted (the projection test's precomputed plane
    // loses digits at 1e5); the fast half is printed.
    const SuiteResult r = run_suite(*k, w.scene, *w.robust, w.rays, w.refs, false, "mesh at 1e5 from the origin", false);
    std::printf("  => robust failures %llu (asserted 0); fast projection test disagreements %llu (not asserted:\n"
                "     its precomputed plane/edge constants lose digits at 1e5, use the robust flag there)\n",
                (unsigned long long)r.failures, (unsigned long long)r.fast_unasserted_failures);
    assert_int_equal(r.failures, 0);
    assert_true(double(r.near_ties) < 0.01 * double(r.checks));
  }
}

// Streams of scattered rays (origins all over the world: the stream traces them as
// single rays with interleaved traversals, traverse_interleaved.h) give every ray
// exactly what coray_intersect1 / coray_occluded1 give it: the same t, u, v and Ng
// bits and ids, in both triangle modes, on a world of 48 overlapping instances
// (rotated, scaled, mirrored; a top-level tree with inner nodes and leaves of several
// instances). The stream mixes in a camera's rays (packets), invalid rays, short tfar
// and tnear = tfar, and spans three chunks of 4096 with a ragged end.
static void scattered_streams_match_single_rays(void**) {
  World w;
  {
    std::mt19937 mesh_rng(23);
    w.scene.meshes.push_back(make_soup(mesh_rng, 600, 1.0f, 0.2f));
    const float c0[3] = {0, 0, 0};
    w.scene.meshes.push_back(make_icosphere(2, 0.6f, c0));
    const double axes[3][3] = {{1, 2, 3}, {-1, 0.5, 0.2}, {0, 0, 1}};
    const double scales[3][3] = {{1, 1, 1}, {0.5, 1.7, 1.1}, {-1.2, 0.8, 1.0}};  // the last mirrors
    uint32_t id = 0;
    for (int z = 0; z < 3; ++z)
      for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x, ++id) {
          TestInstance in;
          const double tr[3] = {1.4 * x - 2.1, 1.4 * y - 2.1, 1.6 * z - 1.6};  // boxes overlap
          make_transform(in.m, axes[id % 3], 0.4 * id, scales[(id / 3) % 3], tr);
          in.mesh = int(id % 2);
          in.instance_id = id, in.geometry_id = id % 2, in.transparent = false;
          w.scene.instances.push_back(in);
        }
    w.scene.build(false);
    w.robust = build_robust_accel(w.scene);
  }
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  std::vector<CorayRay> rays;
  const float eye[3] = {0.2f, 0.5f, -7.0f};
  for (int block = 0; block < 3; ++block) {
    for (int i = 0; i < 3900; ++i) {
      float o[3] = {U(rng) * 4, U(rng) * 4, U(rng) * 4}, d[3];
      random_unit(rng, d);
      const float tnear = i % 7 == 0 ? 0.5f : 0.0f;
      float tfar = i % 11 == 0 ? 0.8f : INFINITY;
      for (float& x : o) x *= 0.85f;
      if (i % 97 == 0) tfar = tnear;  // only hits at exactly tnear
      rays.push_back(make_ray(o, d, tnear, tfar));
      if (i % 501 == 0) rays.back().dir_y = NAN;  // invalid: misses
      if (i % 503 == 0) rays.back().tnear = -1.0f;
    }
    camera_rays(rays, eye, 12, 0.5f);  // 144 rays of one origin
  }
  rays.resize(rays.size() - 37);
  for (int robust = 0; robust < 2; ++robust) {
    const coray::SceneAccel& scene = robust ? *w.robust : *w.scene.accel;
    for (const coray::QueryKernels* k : tables()) {
      std::vector<CorayHit> stream(rays.size());
      std::vector<uint8_t> occluded(rays.size(), 7);
      k->intersect_stream(scene, rays.data(), stream.data(), rays.size());
      k->occluded_stream(scene, rays.data(), occluded.data(), rays.size());
      uint64_t bad = 0, hits = 0;
      for (size_t i = 0; i < rays.size(); ++i) {
        CorayHit one;
        k->intersect1(scene, rays[i], one);
        hits += one.primitive_id != CORAY_INVALID_ID;
        bad += std::memcmp(&one, &stream[i], sizeof one) != 0;
        bad += occluded[i] != (k->occluded1(scene, rays[i]) ? 1 : 0);
      }
      std::printf(" [%s] %s: %zu scattered and camera rays, %llu hits, %llu disagreements with single rays\n",
                  k->isa_name, robust ? "robust" : "fast", rays.size(), (unsigned long long)hits,
                  (unsigned long long)bad);
      assert_int_equal(bad, 0);
      assert_true(hits > rays.size() / 4);
    }
  }
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(random_scenes_scalar),
      cmocka_unit_test(axis_aligned_and_plane_rays),
      cmocka_unit_test(special_values),
      cmocka_unit_test(empty_and_degenerate),
      cmocka_unit_test(far_from_origin),
      cmocka_unit_test(scattered_streams_match_single_rays),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
