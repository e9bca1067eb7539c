// coray_intersect_packets16 / coray_occluded_packets16: arrays of 16-ray packets,
// traced four at a time as a frustum where coherent. Lane by lane they must give
// exactly what coray_intersect16 / coray_occluded16 give (the same triangle test on
// the same lanes: the same t bits and ids), leave inactive lanes untouched, and check
// their arguments. Every ISA the CPU runs, both triangle tests, instances that are
// identity, rotated, scaled and mirrored, coherent tiles and runs that are not.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "capi_fixtures.h"

namespace {

uint32_t morton4x4(uint32_t x, uint32_t y) {
  return (x & 1) | ((y & 1) << 1) | ((x & 2) << 1) | ((y & 2) << 2);
}

struct World {
  CorayDevice device = nullptr;
  CorayGeometry sphere = nullptr, box = nullptr;
  std::vector<CorayInstance> instances;
  CorayScene scene = nullptr;
  ~World() {
    coray_release(scene);
    for (CorayInstance i : instances) coray_release(i);
    coray_release(sphere);
    coray_release(box);
    coray_release(device);
  }
};

void add_instance(World& w, CorayGeometry g, const float m[12]) {
  CorayInstance inst = nullptr;
  CHECK_OK(coray_instance_create(w.device, g, &inst));
  CHECK_OK(coray_instance_set_transform(inst, m));
  uint32_t id = 0;
  CHECK_OK(coray_scene_attach_instance(w.scene, inst, &id));
  w.instances.push_back(inst);
}

void build_world(World& w, const char* isa, uint32_t flags) {
  CHECK_OK(coray_device_create((std::string("isa=") + isa).c_str(), &w.device));
  const double c[3] = {0, 0, 0};
  w.sphere = make_geometry(w.device, make_sphere(c, 1.0, 48, 24));
  w.box = make_geometry(w.device, make_box(-0.5f, 0.5f));
  CHECK_OK(coray_scene_create(w.device, &w.scene));
  CHECK_OK(coray_scene_set_flags(w.scene, flags));
  const float identity[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  add_instance(w, w.sphere, identity);
  const float ca = std::cos(0.7f), sa = std::sin(0.7f);
  const float rotated[12] = {ca, -sa, 0, 1.6f, sa, ca, 0, 0.3f, 0, 0, 1, -0.5f};  // about z, moved right
  add_instance(w, w.box, rotated);
  const float mirrored[12] = {-0.8f, 0, 0, -1.5f, 0, 1.3f, 0, -0.2f, 0, 0, 0.6f, 0.4f};  // negative determinant
  add_instance(w, w.sphere, mirrored);
  CHECK_OK(coray_scene_commit(w.scene));
}

// An image of tiles_x x tiles_y 8x8 tiles seen from `eye`, as four 4x4-pixel packets
// per tile (Morton order inside each packet). The field of view is narrow enough for
// every tile to be traced as one frustum (traverse_frustum.h traces frusta up to a
// 1.5-degree half-angle; tile_half_angle_degrees checks that the tiles are narrower).
std::vector<CorayRay16> camera_packets(const float eye[3], int tiles_x, int tiles_y) {
  std::vector<CorayRay16> packets(size_t(tiles_x) * tiles_y * 4);
  const int width = tiles_x * 8, height = tiles_y * 8;
  for (int py = 0; py < height; ++py)
    for (int px = 0; px < width; ++px) {
      const int tile = (py / 8) * tiles_x + px / 8;
      const int quad = ((py % 8) / 4) * 2 + (px % 8) / 4;
      const uint32_t lane = morton4x4(uint32_t(px % 4), uint32_t(py % 4));
      CorayRay16& p = packets[size_t(tile) * 4 + size_t(quad)];
      const float u = (float(px) + 0.5f) / float(width) * 2 - 1, v = (float(py) + 0.5f) / float(height) * 2 - 1;
      p.org_x[lane] = eye[0], p.org_y[lane] = eye[1], p.org_z[lane] = eye[2], p.tnear[lane] = 0;
      p.dir_x[lane] = 0.6f * u - 0.1f * eye[0], p.dir_y[lane] = 0.45f * v - 0.1f * eye[1], p.dir_z[lane] = 1.0f;
      p.tfar[lane] = INFINITY;
    }
  return packets;
}

// The largest angle between a tile's ray and its tile's mean direction.
double tile_half_angle_degrees(const std::vector<CorayRay16>& packets) {
  double worst = 0;
  for (size_t t = 0; t + 4 <= packets.size(); t += 4) {
    double mean[3] = {0, 0, 0}, unit[64][3];
    for (int k = 0; k < 64; ++k) {
      const CorayRay16& p = packets[t + size_t(k / 16)];
      const int i = k % 16;
      const double d[3] = {p.dir_x[i], p.dir_y[i], p.dir_z[i]};
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (int a = 0; a < 3; ++a) mean[a] += unit[k][a] = d[a] / len;
    }
    const double len = std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]);
    for (int k = 0; k < 64; ++k) {
      const double c = (unit[k][0] * mean[0] + unit[k][1] * mean[1] + unit[k][2] * mean[2]) / len;
      worst = std::max(worst, std::acos(std::min(1.0, c)) * 180.0 / 3.14159265358979323846);
    }
  }
  return worst;
}

void check_against_packets(World& w, const std::vector<CorayRay16>& rays, const std::vector<int32_t>& valid,
                           const char* what) {
  const size_t n = rays.size();
  std::vector<CorayHit16> ref(n), got(n);
  std::vector<int32_t> ref_occ(16 * n, 7), got_occ(16 * n, 7);
  std::memset(got.data(), 0xEE, n * sizeof(CorayHit16));
  for (size_t p = 0; p < n; ++p) {
    CHECK_OK(coray_intersect16(valid.data() + 16 * p, w.scene, &rays[p], &ref[p]));
    CHECK_OK(coray_occluded16(valid.data() + 16 * p, w.scene, &rays[p], ref_occ.data() + 16 * p));
  }
  CHECK_OK(coray_intersect_packets16(valid.data(), w.scene, rays.data(), got.data(), n));
  CHECK_OK(coray_occluded_packets16(valid.data(), w.scene, rays.data(), got_occ.data(), n));
  size_t hits = 0;
  for (size_t p = 0; p < n; ++p)
    for (int i = 0; i < 16; ++i) {
      const size_t l = 16 * p + size_t(i);
      if (!valid[l]) {
        uint32_t word;
        std::memcpy(&word, &got[p].t[i], 4);
        if (word != 0xEEEEEEEEu || got[p].primitive_id[i] != 0xEEEEEEEEu || got_occ[l] != 7)
          fail_msg("%s: packet %zu lane %d is inactive but was written", what, p, i);
        continue;
      }
      uint32_t a, b;
      std::memcpy(&a, &ref[p].t[i], 4);
      std::memcpy(&b, &got[p].t[i], 4);
      if (a != b || ref[p].primitive_id[i] != got[p].primitive_id[i] ||
          ref[p].instance_id[i] != got[p].instance_id[i] || ref[p].geometry_id[i] != got[p].geometry_id[i] ||
          std::memcmp(&ref[p].Ng_x[i], &got[p].Ng_x[i], 4) != 0 || ref_occ[l] != got_occ[l])
        fail_msg("%s: packet %zu lane %d: t %.9g / %.9g, prim %u / %u, instance %u / %u, occluded %d / %d", what, p,
                 i, double(ref[p].t[i]), double(got[p].t[i]), ref[p].primitive_id[i], got[p].primitive_id[i],
                 ref[p].instance_id[i], got[p].instance_id[i], ref_occ[l], got_occ[l]);
      hits += ref[p].geometry_id[i] != CORAY_INVALID_ID;
    }
  if (hits == 0) fail_msg("%s: no ray hit anything (the case tests nothing)", what);
}

// Shadow rays from one light towards the first hits of `primary` (active where they
// hit), stopping just short of them: common origin, one frustum per tile.
std::vector<CorayRay16> shadow_packets(const std::vector<CorayRay16>& primary, const std::vector<CorayHit16>& hits,
                                       const float light[3], std::vector<int32_t>& valid) {
  std::vector<CorayRay16> shadow(primary.size());
  valid.assign(16 * primary.size(), 0);
  for (size_t p = 0; p < primary.size(); ++p)
    for (int i = 0; i < 16; ++i) {
      CorayRay16& s = shadow[p];
      s.org_x[i] = light[0], s.org_y[i] = light[1], s.org_z[i] = light[2], s.tnear[i] = 0, s.tfar[i] = 1 - 1e-3f;
      s.dir_x[i] = 0, s.dir_y[i] = 0, s.dir_z[i] = 1;
      const float t = hits[p].t[i];
      if (!std::isfinite(t)) continue;
      const CorayRay16& r = primary[p];
      s.dir_x[i] = r.org_x[i] + t * r.dir_x[i] - light[0];
      s.dir_y[i] = r.org_y[i] + t * r.dir_y[i] - light[1];
      s.dir_z[i] = r.org_z[i] + t * r.dir_z[i] - light[2];
      valid[16 * p + size_t(i)] = -1;
    }
  return shadow;
}

}  // namespace

static void packets16_equal_packet_queries_lane_by_lane(void**) {
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    if (!coray_test_cpu_has(isa)) continue;
    for (uint32_t flags : {0u, uint32_t(CORAY_SCENE_FAST_TRIANGLES)}) {
      World w;
      build_world(w, isa, flags);
      const std::string tag = std::string(isa) + (flags ? " fast" : " robust");
      const float eye[3] = {0.2f, 0.1f, -4.0f};
      std::vector<CorayRay16> rays = camera_packets(eye, 40, 30);  // 4800 packets: whole frusta
      const double half_angle = tile_half_angle_degrees(rays);
      if (!(half_angle < 1.2)) fail_msg("the camera's tiles span %.2f degrees: too wide for frusta", half_angle);
      std::vector<int32_t> all(16 * rays.size(), -1);
      check_against_packets(w, rays, all, (tag + " camera tiles").c_str());

      // Random inactive lanes and a count that ends inside a frustum.
      std::mt19937 rng(7);
      std::vector<int32_t> some(16 * rays.size());
      for (int32_t& v : some) v = (rng() % 4 == 0) ? 0 : (rng() % 2 ? -1 : 5);
      const size_t middle_row = 4 * 40 * 15 + 4 * 10;  // tile row 15, from tile 10 on: rays that hit
      std::vector<CorayRay16> cut(rays.begin() + middle_row, rays.begin() + middle_row + 39);
      some.resize(16 * cut.size());
      check_against_packets(w, cut, some, (tag + " partial lanes, 39 packets").c_str());

      // Runs that are not one frustum: a packet from another origin, lanes in
      // another octant, invalid rays.
      std::vector<CorayRay16> mixed = rays;
      const size_t m = middle_row;
      for (int i = 0; i < 16; ++i) mixed[m + 1].org_x[i] += 0.25f;
      mixed[m + 5].dir_x[3] = -mixed[m + 5].dir_x[3] - 0.5f;
      mixed[m + 9].dir_y[0] = NAN;
      mixed[m + 10].tnear[2] = -1.0f;
      mixed[m + 13].dir_x[7] = mixed[m + 13].dir_y[7] = mixed[m + 13].dir_z[7] = 0.0f;
      check_against_packets(w, mixed, all, (tag + " mixed runs").c_str());

      // Shadow rays from a light to the first hits.
      std::vector<CorayHit16> primary(rays.size());
      CHECK_OK(coray_intersect_packets16(all.data(), w.scene, rays.data(), primary.data(), rays.size()));
      const float light[3] = {2.5f, 3.0f, -2.0f};
      std::vector<int32_t> shadow_valid;
      std::vector<CorayRay16> shadow = shadow_packets(rays, primary, light, shadow_valid);
      check_against_packets(w, shadow, shadow_valid, (tag + " shadow rays").c_str());
    }
  }
}

static void packets16_check_their_arguments(void** state) {
  auto* f = static_cast<SceneFixture*>(*state);
  CorayInstance inst = nullptr;
  CHECK_OK(coray_instance_create(f->device, f->box, &inst));
  uint32_t id = 0;
  CHECK_OK(coray_scene_attach_instance(f->scene, inst, &id));
  CHECK_OK(coray_scene_commit(f->scene));
  CHECK_OK(coray_intersect_packets16(nullptr, f->scene, nullptr, nullptr, 0));
  CHECK_OK(coray_occluded_packets16(nullptr, f->scene, nullptr, nullptr, 0));
  std::vector<CorayRay16> rays(2);
  std::vector<CorayHit16> hits(2);
  std::vector<int32_t> valid(32, -1), occluded(32);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_intersect_packets16(nullptr, f->scene, rays.data(), hits.data(), 2));
  CHECK_MESSAGE("valid");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_occluded_packets16(valid.data(), f->scene, rays.data(), nullptr, 2));
  CHECK_MESSAGE("occluded");
  const CorayRay16* misaligned = reinterpret_cast<const CorayRay16*>(reinterpret_cast<const char*>(rays.data()) + 4);
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT,
               coray_intersect_packets16(valid.data(), f->scene, misaligned, hits.data(), 1));
  CHECK_MESSAGE("rays");
  CHECK_STATUS(CORAY_ERROR_INVALID_ARGUMENT, coray_intersect_packets16(valid.data(), nullptr, rays.data(), hits.data(), 2));
  CHECK_MESSAGE("scene");
  CHECK_OK(coray_release(inst));
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(packets16_equal_packet_queries_lane_by_lane),
      cmocka_unit_test_setup_teardown(packets16_check_their_arguments, setup_scene_fixture, teardown_scene_fixture),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
