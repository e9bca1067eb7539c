// The C runner of the conformance cases (tests/conformance/cases/*.json, format in
// FORMAT.md): each case is one CMocka test; every step calls the C API and checks
// the status, the message and the results. An unknown op fails the case.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "c_api/coray.h"
#include "test_util.h"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> g_cases;
std::string g_failure;  // why the current case failed

struct CaseFailure {
  std::string message;
};

[[noreturn]] void case_fail(const std::string& message) { throw CaseFailure{message}; }

float number(const json& j) {
  if (j.is_string()) {
    std::string s = j.get<std::string>();
    if (s == "inf") return INFINITY;
    if (s == "-inf") return -INFINITY;
    if (s == "nan") return NAN;
    if (s == "-0") return -0.0f;
    case_fail("bad number string '" + s + "'");
  }
  return j.get<float>();
}

CorayRay ray_from(const json& j) {
  CorayRay r;
  r.org_x = number(j.at("org")[0]); r.org_y = number(j.at("org")[1]); r.org_z = number(j.at("org")[2]);
  r.dir_x = number(j.at("dir")[0]); r.dir_y = number(j.at("dir")[1]); r.dir_z = number(j.at("dir")[2]);
  r.tnear = j.contains("tnear") ? number(j["tnear"]) : 0.0f;
  r.tfar = j.contains("tfar") ? number(j["tfar"]) : INFINITY;
  return r;
}

CorayStatus status_from_name(const std::string& name) {
  for (int s = 0; s <= 8; ++s)
    if (name == coray_status_name(CorayStatus(s))) return CorayStatus(s);
  case_fail("unknown status name " + name);
}

void check_hit(const json& e, const CorayHit& h, const std::string& where) {
  auto bad = [&](const std::string& what) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s: %s (got t=%.9g u=%g v=%g ids g=%u p=%u i=%u Ng=%g,%g,%g)", where.c_str(),
                  what.c_str(), h.t, h.u, h.v, h.geometry_id, h.primitive_id, h.instance_id, h.Ng_x, h.Ng_y, h.Ng_z);
    case_fail(buf);
  };
  if (e.value("miss", false)) {
    if (!(std::isinf(h.t) && h.t > 0) || h.geometry_id != CORAY_INVALID_ID || h.primitive_id != CORAY_INVALID_ID ||
        h.instance_id != CORAY_INVALID_ID)
      bad("expected a miss");
    return;
  }
  if (h.geometry_id == CORAY_INVALID_ID) bad("expected a hit");
  if (e.contains("t")) {
    double t = e["t"].get<double>(), tol = e.value("t_tol", 1e-5);
    if (std::fabs(h.t - t) > tol * std::max(1.0, std::fabs(t))) bad("t differs from " + std::to_string(t));
  }
  double uv_tol = e.value("uv_tol", 1e-5);
  if (e.contains("u") && std::fabs(h.u - e["u"].get<double>()) > uv_tol) bad("u differs");
  if (e.contains("v") && std::fabs(h.v - e["v"].get<double>()) > uv_tol) bad("v differs");
  for (const char* id : {"geometry_id", "primitive_id", "instance_id"}) {
    if (!e.contains(id)) continue;
    uint32_t got = !std::strcmp(id, "geometry_id") ? h.geometry_id
                   : !std::strcmp(id, "primitive_id") ? h.primitive_id : h.instance_id;
    if (got != e[id].get<uint32_t>()) bad(std::string(id) + " differs from " + std::to_string(e[id].get<uint32_t>()));
  }
  if (e.contains("Ng_dir")) {
    double n = std::sqrt(double(h.Ng_x) * h.Ng_x + double(h.Ng_y) * h.Ng_y + double(h.Ng_z) * h.Ng_z);
    if (!(n > 0)) bad("Ng is zero");
    double got[3] = {h.Ng_x / n, h.Ng_y / n, h.Ng_z / n};
    for (int k = 0; k < 3; ++k)
      if (std::fabs(got[k] - e["Ng_dir"][k].get<double>()) > 1e-5) bad("Ng direction differs");
  }
}

uint32_t flags_from(const json& list, bool scene) {
  uint32_t f = 0;
  for (const auto& name : list) {
    std::string s = name.get<std::string>();
    if (!scene && s == "transparent") f |= CORAY_GEOMETRY_TRANSPARENT;
    else if (scene && s == "robust") f |= CORAY_SCENE_ROBUST;
    else if (scene && s == "dynamic") f |= CORAY_SCENE_DYNAMIC;
    else f |= 0x40000000u;  // unknown names become an unknown bit: the library must reject it
  }
  return f;
}

template <int W, class Ray, class Hit>
CorayStatus packet_intersect(const int32_t* valid, CorayScene s, const Ray* r, Hit* h) {
  if constexpr (W == 4) return coray_intersect4(valid, s, r, h);
  else if constexpr (W == 8) return coray_intersect8(valid, s, r, h);
  else return coray_intersect16(valid, s, r, h);
}
template <int W, class Ray>
CorayStatus packet_occluded(const int32_t* valid, CorayScene s, const Ray* r, int32_t* o) {
  if constexpr (W == 4) return coray_occluded4(valid, s, r, o);
  else if constexpr (W == 8) return coray_occluded8(valid, s, r, o);
  else return coray_occluded16(valid, s, r, o);
}

template <int W, class Ray, class Hit>
CorayStatus run_packet(const json& step, CorayScene scene, bool occlusion, const std::string& where) {
  alignas(64) Ray rays;
  alignas(64) Hit hits;
  int32_t valid[W], occluded[W];
  const json& list = step.at("rays");
  if (list.size() != W) case_fail(where + ": packet needs exactly " + std::to_string(W) + " rays");
  std::memset(&hits, 0xEE, sizeof hits);
  for (int k = 0; k < W; ++k) {
    CorayRay r = ray_from(list[k]);
    rays.org_x[k] = r.org_x; rays.org_y[k] = r.org_y; rays.org_z[k] = r.org_z; rays.tnear[k] = r.tnear;
    rays.dir_x[k] = r.dir_x; rays.dir_y[k] = r.dir_y; rays.dir_z[k] = r.dir_z; rays.tfar[k] = r.tfar;
    valid[k] = step.at("valid")[k].get<bool>() ? -1 : 0;
    occluded[k] = 0x5EED;
  }
  CorayStatus status = occlusion ? packet_occluded<W>(valid, scene, &rays, occluded)
                                 : packet_intersect<W>(valid, scene, &rays, &hits);
  if (status != CORAY_OK) return status;
  for (int k = 0; k < W; ++k) {
    std::string lane = where + " lane " + std::to_string(k);
    if (occlusion) {
      const json& e = step.at("expect_occluded")[k];
      if (e.is_null()) {
        if (occluded[k] != 0x5EED) case_fail(lane + ": inactive lane was written");
      } else if ((occluded[k] != 0) != e.get<bool>()) {
        case_fail(lane + ": occlusion differs");
      }
    } else {
      const json& e = step.at("expect_hits")[k];
      if (e.is_null()) {
        uint32_t word;
        std::memcpy(&word, &hits.t[k], 4);
        if (word != 0xEEEEEEEEu) case_fail(lane + ": inactive lane was written");
      } else {
        CorayHit h{hits.t[k], hits.u[k], hits.v[k], hits.Ng_x[k], hits.Ng_y[k], hits.Ng_z[k],
                   hits.geometry_id[k], hits.primitive_id[k], hits.instance_id[k]};
        check_hit(e, h, lane);
      }
    }
  }
  return CORAY_OK;
}

void record(const std::string& case_name, const std::string& name, const std::vector<CorayHit>& hits) {
  const char* dir = std::getenv("CORAY_CONFORMANCE_OUT");
  if (!dir) return;
  fs::path out = fs::path(dir) / "c";
  fs::create_directories(out);
  std::ofstream f(out / (case_name + "." + name + ".bin"), std::ios::binary);
  f.write(reinterpret_cast<const char*>(hits.data()), std::streamsize(hits.size() * sizeof(CorayHit)));
}

struct Handles {
  std::map<std::string, void*> named;
  std::vector<void*> owned;  // released at the end unless released by a step
  void* get(const json& step, const char* field) {
    std::string name = step.at(field).get<std::string>();
    auto it = named.find(name);
    if (it == named.end()) case_fail(std::string("step refers to unknown handle '") + name + "'");
    return it->second;
  }
  void bind(const json& step, void* handle) {
    named[step.at("as").get<std::string>()] = handle;
    owned.push_back(handle);
  }
  ~Handles() {
    for (auto it = owned.rbegin(); it != owned.rend(); ++it) coray_release(*it);
  }
};

template <class Info>
void check_info(const json& expect, const Info& info, const std::string& where) {
  for (auto& [key, value] : expect.items()) {
    uint64_t got;
    if constexpr (std::is_same_v<Info, CorayGeometryInfo>) {
      if (key == "triangle_count") got = info.triangle_count;
      else if (key == "degenerate_count") got = info.degenerate_count;
      else if (key == "vertex_count") got = info.vertex_count;
      else if (key == "committed") got = info.committed;
      else if (key == "build_count") got = info.build_count;
      else case_fail(where + ": unknown geometry info field " + key);
    } else {
      if (key == "instance_count") got = info.instance_count;
      else if (key == "triangle_count") got = info.triangle_count;
      else if (key == "committed") got = info.committed;
      else if (key == "commit_count") got = info.commit_count;
      else case_fail(where + ": unknown scene info field " + key);
    }
    const uint64_t want = value;
    if (got != want)
      case_fail(where + ": " + key + " = " + std::to_string(got) + ", expected " + std::to_string(want));
  }
}

CorayStatus run_step(const json& step, Handles& h, const std::string& case_name, const std::string& where) {
  const std::string op = step.at("op").get<std::string>();
  if (op == "device_create") {
    CorayDevice d = nullptr;
    std::string config = step.value("config", "");
    CorayStatus s = coray_device_create(config.c_str(), &d);
    if (s == CORAY_OK) h.bind(step, d);
    return s;
  }
  if (op == "geometry_create") {
    CorayGeometry g = nullptr;
    CorayStatus s = coray_geometry_create(static_cast<CorayDevice>(h.get(step, "device")), &g);
    if (s == CORAY_OK) h.bind(step, g);
    return s;
  }
  if (op == "geometry_set_vertices") {
    std::vector<float> v;
    for (const auto& p : step.at("vertices"))
      for (int k = 0; k < 3; ++k) v.push_back(number(p[k]));
    return coray_geometry_set_vertices(static_cast<CorayGeometry>(h.get(step, "geometry")), v.data(), v.size() / 3,
                                       0, CORAY_BUFFER_COPY);
  }
  if (op == "geometry_set_indices") {
    std::vector<uint32_t> idx;
    for (const auto& t : step.at("indices"))
      for (int k = 0; k < 3; ++k) idx.push_back(t[k].get<uint32_t>());
    return coray_geometry_set_indices(static_cast<CorayGeometry>(h.get(step, "geometry")), idx.data(),
                                      idx.size() / 3, 0, CORAY_BUFFER_COPY);
  }
  if (op == "geometry_set_flags")
    return coray_geometry_set_flags(static_cast<CorayGeometry>(h.get(step, "geometry")),
                                    flags_from(step.at("flags"), false));
  if (op == "geometry_commit") return coray_geometry_commit(static_cast<CorayGeometry>(h.get(step, "geometry")));
  if (op == "geometry_info") {
    CorayGeometryInfo info = CORAY_GEOMETRY_INFO_INIT;
    CorayStatus s = coray_geometry_get_info(static_cast<CorayGeometry>(h.get(step, "geometry")), &info);
    if (s == CORAY_OK) check_info(step.at("expect"), info, where);
    return s;
  }
  if (op == "instance_create") {
    CorayInstance i = nullptr;
    CorayStatus s = coray_instance_create(static_cast<CorayDevice>(h.get(step, "device")),
                                          static_cast<CorayGeometry>(h.get(step, "geometry")), &i);
    if (s == CORAY_OK) h.bind(step, i);
    return s;
  }
  if (op == "instance_set_transform") {
    float m[12];
    for (int k = 0; k < 12; ++k) m[k] = number(step.at("transform")[k]);
    return coray_instance_set_transform(static_cast<CorayInstance>(h.get(step, "instance")), m);
  }
  if (op == "scene_create") {
    CorayScene sc = nullptr;
    CorayStatus s = coray_scene_create(static_cast<CorayDevice>(h.get(step, "device")), &sc);
    if (s == CORAY_OK) h.bind(step, sc);
    return s;
  }
  CorayScene scene = step.contains("scene") ? static_cast<CorayScene>(h.get(step, "scene")) : nullptr;
  if (op == "scene_set_flags") return coray_scene_set_flags(scene, flags_from(step.at("flags"), true));
  if (op == "scene_attach_instance") {
    uint32_t id = 0;
    CorayStatus s = coray_scene_attach_instance(scene, static_cast<CorayInstance>(h.get(step, "instance")), &id);
    if (s == CORAY_OK && step.contains("expect_id") && id != step["expect_id"].get<uint32_t>())
      case_fail(where + ": attached as id " + std::to_string(id));
    return s;
  }
  if (op == "scene_detach_instance") return coray_scene_detach_instance(scene, step.at("id").get<uint32_t>());
  if (op == "scene_commit") return coray_scene_commit(scene);
  if (op == "scene_info") {
    CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
    CorayStatus s = coray_scene_get_info(scene, &info);
    if (s == CORAY_OK) check_info(step.at("expect"), info, where);
    return s;
  }
  if (op == "release") {
    void* handle = h.get(step, "handle");
    CorayStatus s = coray_release(handle);
    if (s == CORAY_OK) h.owned.erase(std::find(h.owned.begin(), h.owned.end(), handle));
    return s;
  }
  if (op == "intersect1") {
    CorayRay r = ray_from(step.at("ray"));
    CorayHit hit;
    CorayStatus s = coray_intersect1(scene, &r, &hit);
    if (s == CORAY_OK) check_hit(step.at("expect_hit"), hit, where);
    return s;
  }
  if (op == "occluded1") {
    CorayRay r = ray_from(step.at("ray"));
    int32_t occluded = -7;
    CorayStatus s = coray_occluded1(scene, &r, &occluded);
    if (s == CORAY_OK && (occluded != 0) != step.at("expect_occluded").get<bool>())
      case_fail(where + ": occlusion differs");
    return s;
  }
  if (op == "intersect_packet" || op == "occluded_packet") {
    bool occlusion = op == "occluded_packet";
    int width = step.at("width").get<int>();
    if (width == 4) return run_packet<4, CorayRay4, CorayHit4>(step, scene, occlusion, where);
    if (width == 8) return run_packet<8, CorayRay8, CorayHit8>(step, scene, occlusion, where);
    if (width == 16) return run_packet<16, CorayRay16, CorayHit16>(step, scene, occlusion, where);
    case_fail(where + ": bad packet width");
  }
  if (op == "intersect_stream" || op == "occluded_stream") {
    std::vector<CorayRay> rays;
    for (const auto& r : step.at("rays")) rays.push_back(ray_from(r));
    if (op == "occluded_stream") {
      std::vector<uint8_t> occluded(rays.size(), 77);
      CorayStatus s = coray_occluded_stream(scene, rays.data(), occluded.data(), rays.size());
      if (s != CORAY_OK) return s;
      for (size_t k = 0; k < rays.size(); ++k)
        if ((occluded[k] != 0) != step.at("expect_occluded")[k].get<bool>())
          case_fail(where + " ray " + std::to_string(k) + ": occlusion differs");
      return s;
    }
    std::vector<CorayHit> hits(rays.size());
    CorayStatus s = coray_intersect_stream(scene, rays.data(), hits.data(), rays.size());
    if (s != CORAY_OK) return s;
    for (size_t k = 0; k < rays.size(); ++k)
      check_hit(step.at("expect_hits")[k], hits[k], where + " ray " + std::to_string(k));
    if (step.contains("record")) record(case_name, step["record"].get<std::string>(), hits);
    return s;
  }
  if (op == "intersect_all1") {
    CorayRay r = ray_from(step.at("ray"));
    uint32_t capacity = step.at("capacity").get<uint32_t>();
    std::vector<CorayHit> hits(std::max<uint32_t>(capacity, 1));
    uint32_t count = 0;
    CorayStatus s = coray_intersect_all1(scene, &r, hits.data(), capacity, &count);
    if (s != CORAY_OK) return s;
    if (count != step.at("expect_count").get<uint32_t>())
      case_fail(where + ": " + std::to_string(count) + " hits, expected " +
                std::to_string(step["expect_count"].get<uint32_t>()));
    const json& expect = step.at("expect_hits");
    for (size_t k = 0; k < expect.size(); ++k) check_hit(expect[k], hits[k], where + " hit " + std::to_string(k));
    return s;
  }
  case_fail(where + ": unknown op '" + op + "'");
}

void run_case(void** state) {
  const fs::path& path = *static_cast<const fs::path*>(*state);
  std::ifstream in(path);
  json doc = json::parse(in);
  std::string name = doc.at("name").get<std::string>();
  assert_string_equal(name.c_str(), path.stem().string().c_str());
  try {
    Handles handles;
    int index = 0;
    for (const json& step : doc.at("steps")) {
      std::string where = name + " step " + std::to_string(index++) + " (" + step.at("op").get<std::string>() + ")";
      CorayStatus expected = status_from_name(step.value("expect_status", std::string("CORAY_OK")));
      CorayStatus got = run_step(step, handles, name, where);
      if (got != expected)
        case_fail(where + ": returned " + coray_status_name(got) + ", expected " + coray_status_name(expected) +
                  " (message: " + coray_last_error() + ")");
      if (expected != CORAY_OK && step.contains("expect_message")) {
        std::string part = step["expect_message"].get<std::string>();
        if (!std::strstr(coray_last_error(), part.c_str()))
          case_fail(where + ": message '" + coray_last_error() + "' lacks '" + part + "'");
      }
    }
  } catch (const CaseFailure& f) {
    fail_msg("%s", f.message.c_str());
  } catch (const std::exception& e) {
    fail_msg("%s: malformed case: %s", name.c_str(), e.what());
  }
}

}  // namespace

int main(void) {
  fs::path dir = fs::path(CORAY_SOURCE_DIR) / "tests" / "conformance" / "cases";
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().extension() == ".json") g_cases.push_back(entry.path());
  std::sort(g_cases.begin(), g_cases.end());
  if (g_cases.empty()) {
    std::printf("no conformance cases in %s\n", dir.c_str());
    return 1;
  }
  std::vector<CMUnitTest> tests;
  std::vector<std::string> names;
  names.reserve(g_cases.size());
  for (const auto& p : g_cases) {
    names.push_back(p.stem().string());
    CMUnitTest t{names.back().c_str(), run_case, nullptr, nullptr, const_cast<fs::path*>(&p)};
    tests.push_back(t);
  }
  return _cmocka_run_group_tests("conformance", tests.data(), tests.size(), nullptr, nullptr);
}
