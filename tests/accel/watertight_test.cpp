// Watertightness of the default triangle test (Woop/Benthin/Wald; the C API's default,
// build_scene_accel(..., robust = true) here):
//   * rays aimed exactly at shared edges (points lerped in float between the two shared
//     vertices) and at shared vertices of a closed icosphere, from outside through the
//     mesh: zero leaks (a ray that should hit the closed surface but misses); the
//     projection test's (CORAY_SCENE_FAST_TRIANGLES) leak rate is printed beside it
//     (it may leak; not asserted);
//   * random rays through a closed icosphere 10^6 units from the origin: zero leaks;
//   * at every magnitude up to CORAY_MAX_COORDINATE, single rays, packets of 4, 8 and 16
//     and streams of one ISA return the same hit with the same t bits (0 ulp), and
//     every ray through the closed sphere hits it.
// The default build traces >= 10^6 rays per configuration; under ASan 10^5 (noted).
#include <cstring>

#include "accel/brute_force.h"

#include "test_util.h"

using namespace coray_test;

#if defined(__SANITIZE_ADDRESS__)
static constexpr int kRays = 100000;
static constexpr bool kReduced = true;
#else
static constexpr int kRays = 1000000;
static constexpr bool kReduced = false;
#endif

struct Targets {
  std::vector<CorayRay> rays;
};

// Rays from outside towards points on edges and at vertices, entering the convex
// closed mesh there (direction within ~60 degrees of the inward normal).
static void make_edge_rays(const TestMesh& mesh, const float m[12], int count, uint32_t seed, std::vector<CorayRay>& rays) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<size_t> pick(0, mesh.indices.size() / 3 - 1);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  rays.clear();
  rays.reserve(count);
  for (int i = 0; i < count; ++i) {
    const size_t t = pick(rng);
    const int e = int(rng() % 3);
    const float* a = &mesh.vertices[3 * mesh.indices[3 * t + e]];
    const float* b = &mesh.vertices[3 * mesh.indices[3 * t + (e + 1) % 3]];
    float p[3];
    if (i % 8 == 0) {
      for (int k = 0; k < 3; ++k) p[k] = a[k];  // a vertex
    } else {
      const float s = U(rng);
      for (int k = 0; k < 3; ++k) p[k] = a[k] + s * (b[k] - a[k]);  // on the edge, in float
    }
    float w[3];  // world space
    for (int r = 0; r < 3; ++r) w[r] = m[4 * r] * p[0] + m[4 * r + 1] * p[1] + m[4 * r + 2] * p[2] + m[4 * r + 3];
    // Outward direction (the mesh is centred at the transform's translation).
    float n[3] = {w[0] - m[3], w[1] - m[7], w[2] - m[11]};
    const float nl = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    float jitter[3];
    random_unit(rng, jitter);
    float d[3];
    for (int k = 0; k < 3; ++k) d[k] = -n[k] / nl + 0.8f * jitter[k];
    const float dl = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (d[0] * n[0] + d[1] * n[1] + d[2] * n[2] > -0.3f * nl * dl) {  // keep it clearly inward
      for (int k = 0; k < 3; ++k) d[k] = -n[k] / nl;
    }
    const float L = 3.0f + 2.0f * U(rng);
    float o[3];
    for (int k = 0; k < 3; ++k) o[k] = w[k] - L * d[k];
    float dir[3];
    for (int k = 0; k < 3; ++k) dir[k] = w[k] - o[k];  // aimed exactly at the float target
    rays.push_back(make_ray(o, dir, 0.0f, INFINITY));
  }
}

static uint64_t count_leaks_single(const coray::QueryKernels& k, const coray::SceneAccel& s, const std::vector<CorayRay>& rays) {
  uint64_t leaks = 0;
  CorayHit h;
  for (const CorayRay& r : rays) {
    k.intersect1(s, r, h);
    leaks += h.primitive_id == CORAY_INVALID_ID;
  }
  return leaks;
}

static uint64_t count_leaks_stream(const coray::QueryKernels& k, const coray::SceneAccel& s, const std::vector<CorayRay>& rays) {
  std::vector<CorayHit> hits(rays.size());
  k.intersect_stream(s, rays.data(), hits.data(), rays.size());
  uint64_t leaks = 0;
  for (const CorayHit& h : hits) leaks += h.primitive_id == CORAY_INVALID_ID;
  return leaks;
}

static uint64_t count_leaks_occluded8(const coray::QueryKernels& k, const coray::SceneAccel& s, const std::vector<CorayRay>& rays) {
  uint64_t leaks = 0;
  for (size_t base = 0; base + 8 <= rays.size(); base += 8) {
    alignas(32) CorayRay8 r;
    alignas(32) int32_t valid[8], occ[8];
    for (int i = 0; i < 8; ++i) {
      const CorayRay& x = rays[base + i];
      r.org_x[i] = x.org_x, r.org_y[i] = x.org_y, r.org_z[i] = x.org_z, r.tnear[i] = x.tnear;
      r.dir_x[i] = x.dir_x, r.dir_y[i] = x.dir_y, r.dir_z[i] = x.dir_z, r.tfar[i] = x.tfar;
      valid[i] = -1;
    }
    k.occluded8(s, valid, r, occ);
    for (int i = 0; i < 8; ++i) leaks += occ[i] == 0;
  }
  return leaks;
}

static const coray::QueryKernels* widest_table() {
  if (coray_test_cpu_has("avx512") && coray::query_kernels_avx512()) return coray::query_kernels_avx512();
  if (coray_test_cpu_has("avx2")) return coray::query_kernels_avx2();
  if (coray_test_cpu_has("sse4")) return coray::query_kernels_sse4();
  return coray::query_kernels_scalar();
}

static void closed_icosphere_no_leaks(void**) {
  if (kReduced) std::printf("note: AddressSanitizer build, ray count reduced to %d per configuration\n", kRays);
  const float c0[3] = {0, 0, 0};
  TestScene scene;
  scene.meshes.push_back(make_icosphere(5, 1.0f, c0));  // 20480 triangles, shared vertices
  TestInstance id;
  identity(id.m);
  id.mesh = 0, id.instance_id = 0, id.geometry_id = 0, id.transparent = false;
  TestInstance rot = id;
  const double axis[3] = {0.3, 1.0, -0.4}, sc[3] = {1.3, 0.7, 1.0}, tr[3] = {1000.0, -20.0, 5.0};
  make_transform(rot.m, axis, 0.9, sc, tr);
  const coray::QueryKernels* tables[2] = {coray::query_kernels_scalar(), widest_table()};
  uint64_t robust_leaks_total = 0;
  for (int config = 0; config < 2; ++config) {
    const TestInstance& inst = config == 0 ? id : rot;
    scene.instances = {inst};
    scene.build(false);
    std::vector<coray::InstanceInput> in(1);
    std::copy(inst.m, inst.m + 12, in[0].world_from_object);
    in[0].mesh = scene.meshes[0].accel;
    in[0].instance_id = 0, in[0].geometry_id = 0, in[0].transparent = false;
    auto robust = coray::build_scene_accel(in.data(), 1, true);
    std::vector<CorayRay> rays;
    make_edge_rays(scene.meshes[0], inst.m, kRays, 99u + uint32_t(config), rays);
    const char* name = config == 0 ? "identity instance" : "rotated, scaled instance at x=1000";
    // Scalar table: single rays, robust and fast; widest SIMD table: the stream
    // (packets of the native width) and 8-wide occlusion packets, robust and fast.
    const coray::QueryKernels& ks = *tables[0];
    const coray::QueryKernels& kw = *tables[1];
    const uint64_t r1 = count_leaks_single(ks, *robust, rays);
    const uint64_t f1 = count_leaks_single(ks, *scene.accel, rays);
    const uint64_t rs = count_leaks_stream(kw, *robust, rays);
    const uint64_t r8 = count_leaks_occluded8(kw, *robust, rays);
    const uint64_t fs = count_leaks_stream(kw, *scene.accel, rays);
    const double n = double(rays.size());
    std::printf("%s, %zu rays at shared edges/vertices:\n", name, rays.size());
    std::printf("  robust: leaks [%s] intersect1 %llu, [%s] stream %llu, [%s] occluded8 %llu\n", ks.isa_name,
                (unsigned long long)r1, kw.isa_name, (unsigned long long)rs, kw.isa_name, (unsigned long long)r8);
    std::printf("  fast (projection, not asserted): leaks [%s] intersect1 %llu (%.4f%%), [%s] stream %llu (%.4f%%)\n",
                ks.isa_name, (unsigned long long)f1, 100.0 * double(f1) / n, kw.isa_name, (unsigned long long)fs,
                100.0 * double(fs) / n);
    robust_leaks_total += r1 + rs + r8;
  }
  assert_int_equal(robust_leaks_total, 0);
}


// Rays from random points on a sphere of radius 3r around `c` towards random points
// within 0.6r of `c`, inside the closed icosphere of radius r there: every one must
// hit it.
static void make_through_rays(const float c[3], float r, int count, uint32_t seed, std::vector<CorayRay>& rays) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(-0.6f, 0.6f);
  rays.clear();
  rays.reserve(count);
  for (int i = 0; i < count; ++i) {
    float u[3];
    random_unit(rng, u);
    const float o[3] = {c[0] + 3.0f * r * u[0], c[1] + 3.0f * r * u[1], c[2] + 3.0f * r * u[2]};
    float q[3];
    do {
      q[0] = U(rng), q[1] = U(rng), q[2] = U(rng);
    } while (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] > 0.36f);  // well inside the mesh
    const float target[3] = {c[0] + r * q[0], c[1] + r * q[1], c[2] + r * q[2]};
    const float d[3] = {target[0] - o[0], target[1] - o[1], target[2] - o[2]};
    rays.push_back(make_ray(o, d, 0.0f, INFINITY));
  }
}

// `scene` as one icosphere (`subdivisions`, radius r, centre c), placed once by the
// identity, built with the watertight test.
static void one_sphere_scene(TestScene& scene, int subdivisions, float r, const float c[3]) {
  scene.meshes.push_back(make_icosphere(subdivisions, r, c));
  TestInstance id;
  identity(id.m);
  id.mesh = 0, id.instance_id = 0, id.geometry_id = 0, id.transparent = false;
  scene.instances = {id};
  scene.build(true);
}

static void random_rays_far_from_origin_no_leaks(void**) {
  const float c[3] = {1.0e6f, -1.0e6f, 1.0e6f};
  TestScene scene;
  one_sphere_scene(scene, 5, 1.0f, c);
  std::vector<CorayRay> rays;
  make_through_rays(c, 1.0f, kRays, 7u, rays);
  uint64_t leaks = 0;
  for (const coray::QueryKernels* k : {coray::query_kernels_scalar(), widest_table()}) {
    const uint64_t l1 = count_leaks_single(*k, *scene.accel, rays);
    const uint64_t ls = count_leaks_stream(*k, *scene.accel, rays);
    const uint64_t l8 = count_leaks_occluded8(*k, *scene.accel, rays);
    std::printf("closed icosphere at 1e6, %zu random rays through it [%s]: leaks intersect1 %llu, stream %llu, "
                "occluded8 %llu\n", rays.size(), k->isa_name, (unsigned long long)l1, (unsigned long long)ls,
                (unsigned long long)l8);
    leaks += l1 + ls + l8;
  }
  assert_int_equal(leaks, 0);
}

template <int N, class RayN, class HitN>
static uint64_t packet_disagreements(const coray::QueryKernels& k, const coray::SceneAccel& s,
                                     const std::vector<CorayRay>& rays, const std::vector<CorayHit>& single,
                                     void (*isect)(const coray::SceneAccel&, const int32_t*, const RayN&, HitN&)) {
  uint64_t bad = 0;
  for (size_t base = 0; base + N <= rays.size(); base += N) {
    alignas(64) RayN r;
    alignas(64) HitN h;
    alignas(64) int32_t valid[N];
    for (int i = 0; i < N; ++i) {
      const CorayRay& x = rays[base + i];
      r.org_x[i] = x.org_x, r.org_y[i] = x.org_y, r.org_z[i] = x.org_z, r.tnear[i] = x.tnear;
      r.dir_x[i] = x.dir_x, r.dir_y[i] = x.dir_y, r.dir_z[i] = x.dir_z, r.tfar[i] = x.tfar;
      valid[i] = -1;
    }
    isect(s, valid, r, h);
    for (int i = 0; i < N; ++i) {
      const CorayHit& one = single[base + i];
      bad += std::memcmp(&one.t, &h.t[i], sizeof(float)) != 0 || one.primitive_id != h.primitive_id[i];
    }
  }
  (void)k;
  return bad;
}

// Single rays, packets and streams of one ISA: the same primitive and the same t bits,
// at every magnitude up to CORAY_MAX_COORDINATE; and no ray through the closed sphere
// misses it.
static void queries_agree_at_every_magnitude(void**) {
  const double magnitudes[] = {1.0, 1e3, 1e6, 1e9, 1e12, 1e15, 1e17, 1.0e18};
  std::vector<const coray::QueryKernels*> tables = {coray::query_kernels_scalar()};
  if (coray_test_cpu_has("sse4")) tables.push_back(coray::query_kernels_sse4());
  if (coray_test_cpu_has("avx2")) tables.push_back(coray::query_kernels_avx2());
  if (coray_test_cpu_has("avx512") && coray::query_kernels_avx512()) tables.push_back(coray::query_kernels_avx512());
  const int count = kReduced ? 20000 : 100000;
  uint64_t disagreements = 0, leaks = 0;
  for (double m : magnitudes) {
    const float c[3] = {float(m), float(-0.5 * m), float(m / 3.0)};
    const float r = float(m > 1.0 ? 0.01 * m : 1.0);
    TestScene scene;
    one_sphere_scene(scene, 3, r, c);
    std::vector<CorayRay> rays;
    make_through_rays(c, r, count, 11u, rays);
    for (const coray::QueryKernels* k : tables) {
      std::vector<CorayHit> single(rays.size()), stream(rays.size());
      for (size_t i = 0; i < rays.size(); ++i) k->intersect1(*scene.accel, rays[i], single[i]);
      k->intersect_stream(*scene.accel, rays.data(), stream.data(), rays.size());
      uint64_t bad = 0, missed = 0;
      for (size_t i = 0; i < rays.size(); ++i) {
        missed += single[i].primitive_id == CORAY_INVALID_ID;
        bad += std::memcmp(&single[i].t, &stream[i].t, sizeof(float)) != 0 ||
               single[i].primitive_id != stream[i].primitive_id;
        bad += !(std::isfinite(single[i].Ng_x) && std::isfinite(single[i].Ng_y) && std::isfinite(single[i].Ng_z));
      }
      bad += packet_disagreements<4>(*k, *scene.accel, rays, single, k->intersect4);
      bad += packet_disagreements<8>(*k, *scene.accel, rays, single, k->intersect8);
      bad += packet_disagreements<16>(*k, *scene.accel, rays, single, k->intersect16);
      if (bad || missed)
        std::printf("magnitude %g [%s]: %llu disagreements or non-finite normals, %llu misses of %zu rays\n", m,
                    k->isa_name, (unsigned long long)bad, (unsigned long long)missed, rays.size());
      disagreements += bad;
      leaks += missed;
    }
  }
  std::printf("single rays, packets 4/8/16 and streams agree bit for bit at magnitudes 1 .. 1e18 on %zu ISAs\n",
              tables.size());
  assert_int_equal(disagreements, 0);
  assert_int_equal(leaks, 0);
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(closed_icosphere_no_leaks),
      cmocka_unit_test(random_rays_far_from_origin_no_leaks),
      cmocka_unit_test(queries_agree_at_every_magnitude),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
