// The C runner of the conformance cases (tests/conformance/cases/*.json, format in
// FORMAT.md): each case is one CMocka test; every step calls the C API and checks
// the status, the message and the results (hits, infos, descriptors read back,
// rendered pixels and statistics). An unknown op or field fails the case.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coray/coray.h"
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
    else if (scene && s == "fast_triangles") f |= CORAY_SCENE_FAST_TRIANGLES;
    else f |= 0x40000000u;  // unknown names become an unknown bit: the library must reject it
  }
  return f;
}


// ---- Descriptors ------------------------------------------------------------------

constexpr uint32_t kUnknownEnum = 0x40000000u;  // an enumerator name the runner does not know

template <class Enum>
Enum enum_from(const json& name, std::initializer_list<std::pair<const char*, Enum>> known) {
  const std::string s = name.get<std::string>();
  for (const auto& [n, v] : known)
    if (s == n) return v;
  Enum unknown;
  std::memcpy(&unknown, &kUnknownEnum, sizeof unknown);
  return unknown;
}

CorayMaterialType material_type(const json& j) {
  return enum_from<CorayMaterialType>(
      j, {{"phong", CORAY_MATERIAL_PHONG},
          {"mirror", CORAY_MATERIAL_MIRROR},
          {"dielectric", CORAY_MATERIAL_DIELECTRIC},
          {"tabulated", CORAY_MATERIAL_TABULATED}});
}
CorayLightType light_type(const json& j) {
  return enum_from<CorayLightType>(j, {{"omni", CORAY_LIGHT_OMNI},
                                       {"spot", CORAY_LIGHT_SPOT},
                                       {"parallel", CORAY_LIGHT_PARALLEL},
                                       {"directed", CORAY_LIGHT_DIRECTED},
                                       {"linear", CORAY_LIGHT_LINEAR},
                                       {"disk", CORAY_LIGHT_DISK},
                                       {"rectangle", CORAY_LIGHT_RECTANGLE},
                                       {"goniometric", CORAY_LIGHT_GONIOMETRIC}});
}
CorayCameraType camera_type(const json& j) {
  return enum_from<CorayCameraType>(j, {{"pinhole", CORAY_CAMERA_PINHOLE}, {"thin_lens", CORAY_CAMERA_THIN_LENS}});
}
CorayAaMode aa_mode(const json& j) {
  return enum_from<CorayAaMode>(j, {{"uniform", CORAY_AA_UNIFORM},
                                    {"off", CORAY_AA_OFF},
                                    {"adaptive", CORAY_AA_ADAPTIVE},
                                    {"adaptive_high", CORAY_AA_ADAPTIVE_HIGH}});
}
CorayTextureWrap wrap_mode(const json& j) {
  return enum_from<CorayTextureWrap>(j, {{"repeat", CORAY_TEXTURE_WRAP_REPEAT}, {"clamp", CORAY_TEXTURE_WRAP_CLAMP}});
}
constexpr std::pair<const char*, CorayBuildQuality> kBuildQualities[] = {
    {"low", CORAY_BUILD_QUALITY_LOW}, {"medium", CORAY_BUILD_QUALITY_MEDIUM}, {"high", CORAY_BUILD_QUALITY_HIGH}};
CorayBuildQuality build_quality(const json& j) {
  return enum_from<CorayBuildQuality>(j, {kBuildQualities[0], kBuildQualities[1], kBuildQualities[2]});
}
std::string build_quality_name(CorayBuildQuality q) {
  for (const auto& [name, value] : kBuildQualities)
    if (value == q) return name;
  return std::to_string(int64_t(q));
}

uint32_t aov_bits(const json& list) {
  uint32_t bits = 0;
  for (const auto& name : list) {
    const std::string s = name.get<std::string>();
    if (s == "depth") bits |= CORAY_PLANE_DEPTH;
    else if (s == "normal") bits |= CORAY_PLANE_NORMAL;
    else if (s == "albedo") bits |= CORAY_PLANE_ALBEDO;
    else if (s == "primitive_id") bits |= CORAY_PLANE_PRIMITIVE_ID;
    else bits |= 0x40000000u;
  }
  return bits;
}

void numbers_into(float* dst, const json& j, std::size_t n, const std::string& where) {
  if (!j.is_array() || j.size() != n) case_fail(where + ": " + j.dump() + " is not " + std::to_string(n) + " numbers");
  for (std::size_t k = 0; k < n; ++k) dst[k] = number(j[k]);
}

// A list of [x, y, z] as packed floats (three per entry).
std::vector<float> packed_vectors(const json& list, const std::string& where) {
  std::vector<float> out;
  for (const auto& entry : list) {
    float v[3];
    numbers_into(v, entry, 3, where);
    out.insert(out.end(), v, v + 3);
  }
  return out;
}

// A number or vector of the expectation, rounded to float32, against what a get gave.
void expect_floats(const float* got, const json& want, std::size_t n, const std::string& key, const std::string& where) {
  float w[4];
  if (n == 1) w[0] = number(want);
  else numbers_into(w, want, n, where);
  for (std::size_t k = 0; k < n; ++k)
    if (!(got[k] == w[k])) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "%s: %s[%zu] = %.9g, expected %.9g", where.c_str(), key.c_str(), k, double(got[k]),
                    double(w[k]));
      case_fail(buf);
    }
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

// intersect_packets16 / occluded_packets16: rays and valid hold 16 * count entries,
// packet p being entries 16 p .. 16 p + 15; count 0 passes NULL arrays.
CorayStatus run_packet_array(const json& step, CorayScene scene, bool occlusion, const std::string& where) {
  const json& list = step.at("rays");
  const json& valid_list = step.at("valid");
  const json& expect = step.at(occlusion ? "expect_occluded" : "expect_hits");
  if (list.size() % 16 != 0) case_fail(where + ": " + std::to_string(list.size()) + " rays is not 16 * count");
  if (valid_list.size() != list.size() || expect.size() != list.size())
    case_fail(where + ": rays, valid and expectations differ in length");
  const std::size_t count = list.size() / 16;
  std::vector<CorayRay16> rays(count);  // 64-byte aligned (over-aligned new)
  std::vector<CorayHit16> hits(count);
  std::vector<int32_t> valid(list.size()), occluded(list.size(), 0x5EED);
  if (count) std::memset(hits.data(), 0xEE, hits.size() * sizeof(CorayHit16));  // data() may be NULL for 0
  for (std::size_t p = 0; p < count; ++p)
    for (int k = 0; k < 16; ++k) {
      const std::size_t i = 16 * p + k;
      CorayRay r = ray_from(list[i]);
      CorayRay16& rp = rays[p];
      rp.org_x[k] = r.org_x; rp.org_y[k] = r.org_y; rp.org_z[k] = r.org_z; rp.tnear[k] = r.tnear;
      rp.dir_x[k] = r.dir_x; rp.dir_y[k] = r.dir_y; rp.dir_z[k] = r.dir_z; rp.tfar[k] = r.tfar;
      valid[i] = valid_list[i].get<bool>() ? -1 : 0;
    }
  const int32_t* v = count ? valid.data() : nullptr;
  const CorayRay16* r = count ? rays.data() : nullptr;
  CorayStatus status = occlusion ? coray_occluded_packets16(v, scene, r, count ? occluded.data() : nullptr, count)
                                 : coray_intersect_packets16(v, scene, r, count ? hits.data() : nullptr, count);
  if (status != CORAY_OK) return status;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::size_t p = i / 16, k = i % 16;
    std::string lane = where + " packet " + std::to_string(p) + " lane " + std::to_string(k);
    const json& e = expect[i];
    if (occlusion) {
      if (e.is_null()) {
        if (occluded[i] != 0x5EED) case_fail(lane + ": inactive lane was written");
      } else if ((occluded[i] != 0) != e.get<bool>()) {
        case_fail(lane + ": occlusion differs");
      }
    } else {
      const CorayHit16& hp = hits[p];
      if (e.is_null()) {
        // the whole lane (all nine fields) must keep its 0xEE bytes
        const float fields[6] = {hp.t[k], hp.u[k], hp.v[k], hp.Ng_x[k], hp.Ng_y[k], hp.Ng_z[k]};
        bool untouched = hp.geometry_id[k] == 0xEEEEEEEEu && hp.primitive_id[k] == 0xEEEEEEEEu &&
                         hp.instance_id[k] == 0xEEEEEEEEu;
        for (float f : fields) {
          uint32_t word;
          std::memcpy(&word, &f, 4);
          untouched = untouched && word == 0xEEEEEEEEu;
        }
        if (!untouched) case_fail(lane + ": inactive lane was written");
      } else {
        CorayHit h{hp.t[k], hp.u[k], hp.v[k], hp.Ng_x[k], hp.Ng_y[k], hp.Ng_z[k],
                   hp.geometry_id[k], hp.primitive_id[k], hp.instance_id[k]};
        check_hit(e, h, lane);
      }
    }
  }
  return CORAY_OK;
}

void record_bytes(const std::string& case_name, const std::string& name, const void* data, std::size_t size) {
  const char* dir = std::getenv("CORAY_CONFORMANCE_OUT");
  if (!dir) return;
  fs::path out = fs::path(dir) / "c";
  fs::create_directories(out);
  std::ofstream f(out / (case_name + "." + name + ".bin"), std::ios::binary);
  f.write(static_cast<const char*>(data), std::streamsize(size));
}

void record(const std::string& case_name, const std::string& name, const std::vector<CorayHit>& hits) {
  record_bytes(case_name, name, hits.data(), hits.size() * sizeof(CorayHit));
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
  void bind(const json& step, void* handle) { bind_name(step.at("as").get<std::string>(), handle); }
  void bind_name(const std::string& name, void* handle) {
    named[name] = handle;
    owned.push_back(handle);
  }
  // A handle field that may be null (no object).
  void* get_optional(const json& step, const char* field) {
    return step.at(field).is_null() ? nullptr : get(step, field);
  }
  ~Handles() {
    for (auto it = owned.rbegin(); it != owned.rend(); ++it) coray_release(*it);
  }
};


CorayMaterialDesc material_desc(const json& fields, Handles& h, const std::string& where,
                                CorayMaterialType default_type = CORAY_MATERIAL_PHONG) {
  CorayMaterialDesc d{};
  coray_material_desc_init(&d);
  d.type = default_type;
  for (auto& [key, value] : fields.items()) {
    if (key == "type") d.type = material_type(value);
    else if (key == "diffuse") numbers_into(d.diffuse, value, 3, where);
    else if (key == "specular") numbers_into(d.specular, value, 3, where);
    else if (key == "transmission") numbers_into(d.transmission, value, 3, where);
    else if (key == "emission") numbers_into(d.emission, value, 3, where);
    else if (key == "uv_scale") numbers_into(d.uv_scale, value, 2, where);
    else if (key == "uv_offset") numbers_into(d.uv_offset, value, 2, where);
    else if (key == "exponent") d.exponent = number(value);
    else if (key == "ior") d.ior = number(value);
    else if (key == "opacity") d.opacity = number(value);
    else if (key == "diffuse_texture") d.diffuse_texture = static_cast<CorayTexture>(h.get_optional(fields, "diffuse_texture"));
    else if (key == "texture_alpha_is_opacity") d.texture_alpha_is_opacity = value.get<bool>() ? 1 : 0;
    else case_fail(where + ": unknown material field " + key);
  }
  return d;
}

void check_material(const CorayMaterialDesc& d, const json& expect, Handles& h, const std::string& where) {
  for (auto& [key, value] : expect.items()) {
    if (key == "type") {
      if (d.type != material_type(value)) case_fail(where + ": type = " + std::to_string(int(d.type)));
    } else if (key == "diffuse") expect_floats(d.diffuse, value, 3, key, where);
    else if (key == "specular") expect_floats(d.specular, value, 3, key, where);
    else if (key == "transmission") expect_floats(d.transmission, value, 3, key, where);
    else if (key == "emission") expect_floats(d.emission, value, 3, key, where);
    else if (key == "uv_scale") expect_floats(d.uv_scale, value, 2, key, where);
    else if (key == "uv_offset") expect_floats(d.uv_offset, value, 2, key, where);
    else if (key == "exponent") expect_floats(&d.exponent, value, 1, key, where);
    else if (key == "ior") expect_floats(&d.ior, value, 1, key, where);
    else if (key == "opacity") expect_floats(&d.opacity, value, 1, key, where);
    else if (key == "diffuse_texture") {
      if (static_cast<void*>(d.diffuse_texture) != h.get_optional(expect, "diffuse_texture"))
        case_fail(where + ": diffuse_texture is another handle");
    } else if (key == "texture_alpha_is_opacity") {
      if ((d.texture_alpha_is_opacity != 0) != value.get<bool>()) case_fail(where + ": texture_alpha_is_opacity differs");
    } else case_fail(where + ": unknown material field " + key);
  }
}

// A JSON number in double precision (number() rounds to float32): the daylight desc's
// double fields and its expectations.
double number64(const json& j) { return j.is_string() ? double(number(j)) : j.get<double>(); }

CorayDaylightDesc daylight_desc(const json& fields, const std::string& where) {
  CorayDaylightDesc d{};
  coray_daylight_desc_init(&d);
  for (auto& [key, value] : fields.items()) {
    if (key == "year") d.year = value.get<int32_t>();
    else if (key == "month") d.month = value.get<int32_t>();
    else if (key == "day") d.day = value.get<int32_t>();
    else if (key == "hour") d.hour = value.get<int32_t>();
    else if (key == "minute") d.minute = value.get<int32_t>();
    else if (key == "second") d.second = number64(value);
    else if (key == "timezone_hours") d.timezone_hours = number64(value);
    else if (key == "latitude") d.latitude = number64(value);
    else if (key == "longitude") d.longitude = number64(value);
    else if (key == "elevation_m") d.elevation_m = number64(value);
    else if (key == "pressure_mbar") d.pressure_mbar = number64(value);
    else if (key == "temperature_c") d.temperature_c = number64(value);
    else if (key == "turbidity") d.turbidity = number64(value);
    else if (key == "ground_albedo") d.ground_albedo = number64(value);
    else if (key == "up") numbers_into(d.up, value, 3, where);
    else if (key == "north") numbers_into(d.north, value, 3, where);
    else if (key == "sky_width") d.sky_width = value.get<uint32_t>();
    else if (key == "sky_height") d.sky_height = value.get<uint32_t>();
    else if (key == "sky_samples") d.sky_samples = value.get<uint32_t>();
    else if (key == "sun_angular_radius_degrees") d.sun_angular_radius_degrees = number64(value);
    else if (key == "sun_limb_darkening") d.sun_limb_darkening = number64(value);
    else case_fail(where + ": unknown daylight field " + key);
  }
  return d;
}

// |got - value| <= abs + rel * |value| for each of n components (expectation {"value", "rel", "abs"}).
void expect_close(const double* got, std::size_t n, const json& e, const std::string& key, const std::string& where) {
  for (auto& [k, v] : e.items())
    if (k != "value" && k != "rel" && k != "abs") case_fail(where + ": unknown " + key + " tolerance field " + k);
  const json& v = e.at("value");
  if (n > 1 && (!v.is_array() || v.size() != n)) case_fail(where + ": " + key + " expects " + std::to_string(n) + " numbers");
  const double rel = e.value("rel", 1e-9), abs_tol = e.value("abs", 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double want = number64(n > 1 ? v[i] : v);
    if (!(std::fabs(got[i] - want) <= abs_tol + rel * std::fabs(want))) {
      char buf[256];
      std::snprintf(buf, sizeof buf, ": %s[%zu] = %.17g, expected %.17g (rel %g, abs %g)", key.c_str(), i, got[i], want,
                    rel, abs_tol);
      case_fail(where + buf);
    }
  }
}

CorayLightDesc light_desc(const json& fields, const std::string& where,
                          CorayLightType default_type = CORAY_LIGHT_OMNI) {
  CorayLightDesc d{};
  coray_light_desc_init(fields.contains("type") ? light_type(fields["type"]) : default_type, &d);
  for (auto& [key, value] : fields.items()) {
    if (key == "type") continue;
    else if (key == "position") numbers_into(d.position, value, 3, where);
    else if (key == "direction") numbers_into(d.direction, value, 3, where);
    else if (key == "color") numbers_into(d.color, value, 3, where);
    else if (key == "intensity") d.intensity = number(value);
    else if (key == "inner_angle") d.inner_angle = number(value);
    else if (key == "outer_angle") d.outer_angle = number(value);
    else if (key == "exponent") d.exponent = number(value);
    else if (key == "edge_u") numbers_into(d.edge_u, value, 3, where);
    else if (key == "edge_v") numbers_into(d.edge_v, value, 3, where);
    else if (key == "radius") d.radius = number(value);
    else if (key == "samples") d.samples = value.get<uint32_t>();
    else if (key == "up") numbers_into(d.up, value, 3, where);
    else if (key == "angular_radius") d.angular_radius = number(value);
    else if (key == "limb_darkening") d.limb_darkening = number(value);
    else case_fail(where + ": unknown light field " + key);
  }
  return d;
}

void check_light(const CorayLightDesc& d, const json& expect, const std::string& where) {
  for (auto& [key, value] : expect.items()) {
    if (key == "type") {
      if (d.type != light_type(value)) case_fail(where + ": type = " + std::to_string(int(d.type)));
    } else if (key == "position") expect_floats(d.position, value, 3, key, where);
    else if (key == "direction") expect_floats(d.direction, value, 3, key, where);
    else if (key == "color") expect_floats(d.color, value, 3, key, where);
    else if (key == "intensity") expect_floats(&d.intensity, value, 1, key, where);
    else if (key == "inner_angle") expect_floats(&d.inner_angle, value, 1, key, where);
    else if (key == "outer_angle") expect_floats(&d.outer_angle, value, 1, key, where);
    else if (key == "exponent") expect_floats(&d.exponent, value, 1, key, where);
    else if (key == "edge_u") expect_floats(d.edge_u, value, 3, key, where);
    else if (key == "edge_v") expect_floats(d.edge_v, value, 3, key, where);
    else if (key == "radius") expect_floats(&d.radius, value, 1, key, where);
    else if (key == "up") expect_floats(d.up, value, 3, key, where);
    else if (key == "angular_radius") expect_floats(&d.angular_radius, value, 1, key, where);
    else if (key == "limb_darkening") expect_floats(&d.limb_darkening, value, 1, key, where);
    else if (key == "samples") {
      if (d.samples != value.get<uint32_t>()) case_fail(where + ": samples = " + std::to_string(d.samples));
    } else case_fail(where + ": unknown light field " + key);
  }
}

CorayCameraDesc camera_desc(const json& fields, const std::string& where) {
  CorayCameraDesc d{};
  coray_camera_desc_init(&d);
  for (auto& [key, value] : fields.items()) {
    if (key == "type") d.type = camera_type(value);
    else if (key == "position") numbers_into(d.position, value, 3, where);
    else if (key == "look_at") numbers_into(d.look_at, value, 3, where);
    else if (key == "up") numbers_into(d.up, value, 3, where);
    else if (key == "vertical_fov_degrees") d.vertical_fov_degrees = number(value);
    else if (key == "aperture_radius") d.aperture_radius = number(value);
    else if (key == "focus_distance") d.focus_distance = number(value);
    else case_fail(where + ": unknown camera field " + key);
  }
  return d;
}

void check_camera(const CorayCameraDesc& d, const json& expect, const std::string& where) {
  for (auto& [key, value] : expect.items()) {
    if (key == "type") {
      if (d.type != camera_type(value)) case_fail(where + ": type = " + std::to_string(int(d.type)));
    } else if (key == "position") expect_floats(d.position, value, 3, key, where);
    else if (key == "look_at") expect_floats(d.look_at, value, 3, key, where);
    else if (key == "up") expect_floats(d.up, value, 3, key, where);
    else if (key == "vertical_fov_degrees") expect_floats(&d.vertical_fov_degrees, value, 1, key, where);
    else if (key == "aperture_radius") expect_floats(&d.aperture_radius, value, 1, key, where);
    else if (key == "focus_distance") expect_floats(&d.focus_distance, value, 1, key, where);
    else case_fail(where + ": unknown camera field " + key);
  }
}

CorayRenderSettings render_settings(const json& fields, const std::string& where) {
  CorayRenderSettings s{};
  coray_render_settings_init(&s);
  for (auto& [key, value] : fields.items()) {
    if (key == "samples_per_pixel") s.samples_per_pixel = value.get<uint32_t>();
    else if (key == "max_depth") s.max_depth = value.get<uint32_t>();
    else if (key == "seed") s.seed = value.get<uint32_t>();
    else if (key == "width") s.width = value.get<uint32_t>();
    else if (key == "height") s.height = value.get<uint32_t>();
    else if (key == "background") numbers_into(s.background, value, 3, where);
    else if (key == "ambient") numbers_into(s.ambient, value, 3, where);
    else if (key == "aa_mode") s.aa_mode = uint32_t(aa_mode(value));
    else if (key == "image_width") s.image_width = value.get<uint32_t>();
    else if (key == "image_height") s.image_height = value.get<uint32_t>();
    else if (key == "window_x") s.window_x = value.get<uint32_t>();
    else if (key == "window_y") s.window_y = value.get<uint32_t>();
    else case_fail(where + ": unknown render settings field " + key);
  }
  return s;
}

void check_settings(const CorayRenderSettings& s, const json& expect, const std::string& where) {
  for (auto& item : expect.items()) {
    // Named copies, not a structured binding: clang 14 cannot capture those in a lambda.
    const std::string key = item.key();
    const json& value = item.value();
    auto integer = [&](uint32_t got) {
      if (got != value.get<uint32_t>())
        case_fail(where + ": settings " + key + " = " + std::to_string(got) + ", expected " + value.dump());
    };
    if (key == "samples_per_pixel") integer(s.samples_per_pixel);
    else if (key == "max_depth") integer(s.max_depth);
    else if (key == "seed") integer(s.seed);
    else if (key == "width") integer(s.width);
    else if (key == "height") integer(s.height);
    else if (key == "image_width") integer(s.image_width);
    else if (key == "image_height") integer(s.image_height);
    else if (key == "window_x") integer(s.window_x);
    else if (key == "window_y") integer(s.window_y);
    else if (key == "background") expect_floats(s.background, value, 3, key, where);
    else if (key == "ambient") expect_floats(s.ambient, value, 3, key, where);
    else if (key == "aa_mode") {
      if (s.aa_mode != uint32_t(aa_mode(value)))
        case_fail(where + ": settings aa_mode = " + std::to_string(s.aa_mode) + ", expected " + value.dump());
    } else case_fail(where + ": unknown render settings field " + key);
  }
}

struct ProgressLog {
  std::vector<float> fractions;
  long long cancel_at = -1;
};

int log_progress(void* user_data, float fraction) {
  auto* log = static_cast<ProgressLog*>(user_data);
  log->fractions.push_back(fraction);
  return log->cancel_at >= 0 && static_cast<long long>(log->fractions.size()) - 1 == log->cancel_at ? 1 : 0;
}

void check_progress(const ProgressLog& log, bool finished, const std::string& where) {
  for (std::size_t k = 0; k < log.fractions.size(); ++k)
    if (!(log.fractions[k] >= 0.0f && log.fractions[k] <= 1.0f) || (k > 0 && log.fractions[k] < log.fractions[k - 1]))
      case_fail(where + ": progress fractions leave [0, 1] or decrease");
  if (finished && (log.fractions.empty() || log.fractions.back() != 1.0f))
    case_fail(where + ": the last progress call was not 1.0");
  if (!finished && log.cancel_at >= 0 && static_cast<long long>(log.fractions.size()) != log.cancel_at + 1)
    case_fail(where + ": " + std::to_string(log.fractions.size()) + " progress calls, cancelled at call " +
              std::to_string(log.cancel_at));
}

// The pixels, stats and record of a successful render.
void check_render(const json& step, CorayFramebuffer fb, const CorayRenderStats& stats, const std::string& case_name,
                  const std::string& where) {
  uint32_t width = 0, height = 0, aovs = 0;
  if (coray_framebuffer_get_size(fb, &width, &height, &aovs) != CORAY_OK) case_fail(where + ": get_size failed");
  void* data = nullptr;
  size_t stride = 0;
  if (coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &data, &stride) != CORAY_OK) case_fail(where + ": map failed");
  auto rgba = [&](uint32_t x, uint32_t y) {
    return reinterpret_cast<const float*>(static_cast<const uint8_t*>(data) + y * stride) + 4 * x;
  };
  int index = 0;
  for (const json& p : step.at("expect_pixels")) {
    const std::string at = where + " pixel " + std::to_string(index++);
    for (auto& [key, value] : p.items())
      if (key != "x" && key != "y" && key != "rgba" && key != "luminance" && key != "depth" && key != "rel" &&
          key != "abs")
        case_fail(at + ": unknown pixel field " + key);
    const uint32_t x = p.at("x").get<uint32_t>(), y = p.at("y").get<uint32_t>();
    if (x >= width || y >= height) case_fail(at + ": pixel is outside the image");
    const double rel = p.value("rel", 1e-3), abs_tol = p.value("abs", 1e-6);
    const float* v = rgba(x, y);
    std::vector<double> got, want;
    if (p.contains("rgba")) {
      for (int c = 0; c < 4; ++c) got.push_back(v[c]), want.push_back(number(p["rgba"][c]));
    } else if (p.contains("luminance")) {
      got.push_back(0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2]);
      want.push_back(number(p["luminance"]));
    } else if (p.contains("depth")) {
      void* depth = nullptr;
      size_t depth_stride = 0;
      if (coray_framebuffer_map(fb, CORAY_PLANE_DEPTH, &depth, &depth_stride) != CORAY_OK)
        case_fail(at + ": the framebuffer has no depth plane");
      got.push_back(reinterpret_cast<const float*>(static_cast<const uint8_t*>(depth) + y * depth_stride)[x]);
      want.push_back(number(p["depth"]));
    } else {
      case_fail(at + ": a pixel expectation needs rgba, luminance or depth");
    }
    for (std::size_t k = 0; k < got.size(); ++k)
      if (!(std::fabs(got[k] - want[k]) <= abs_tol + rel * std::fabs(want[k]))) {
        char buf[256];
        std::snprintf(buf, sizeof buf, ": (%u, %u) component %zu = %.9g, expected %.9g (rel %g, abs %g)", x, y, k,
                      got[k], want[k], rel, abs_tol);
        case_fail(at + buf);
      }
  }
  if (step.contains("expect_stats")) {
    for (auto& [key, value] : step["expect_stats"].items()) {
      uint64_t got;
      if (key == "primary_rays") got = stats.primary_rays;
      else if (key == "shadow_rays") got = stats.shadow_rays;
      else if (key == "secondary_rays") got = stats.secondary_rays;
      else if (key == "visibility_rays") got = stats.visibility_rays;
      else if (key == "refined_pixels") got = stats.refined_pixels;
      else case_fail(where + ": unknown stats field " + key);
      const uint64_t lo = value.is_array() ? value[0].get<uint64_t>() : value.get<uint64_t>();
      const uint64_t hi = value.is_array() ? value[1].get<uint64_t>() : lo;
      if (got < lo || got > hi) case_fail(where + ": " + key + " = " + std::to_string(got) + ", expected " + value.dump());
    }
  }
  if (step.contains("record")) {
    std::vector<float> packed;
    packed.reserve(std::size_t(width) * height * 4);
    for (uint32_t y = 0; y < height; ++y) packed.insert(packed.end(), rgba(0, y), rgba(0, y) + 4 * width);
    record_bytes(case_name, step["record"].get<std::string>(), packed.data(), packed.size() * sizeof(float));
  }
}

fs::path g_conformance_dir;  // scene_load paths are relative to it

// A build quality read back (a get op or an info field) against the expected name.
void expect_build_quality(CorayBuildQuality got, const json& want, const std::string& what, const std::string& where) {
  if (build_quality_name(got) != want.get<std::string>())
    case_fail(where + ": " + what + " = " + build_quality_name(got) + ", expected " + want.get<std::string>());
}

template <class Info>
void check_info(const json& expect, const Info& info, const std::string& where) {
  for (auto& [key, value] : expect.items()) {
    uint64_t got;
    if constexpr (std::is_same_v<Info, CorayGeometryInfo>) {
      if (key == "build_quality") {
        expect_build_quality(info.build_quality, value, key, where);
        continue;
      }
      if (key == "triangle_count") got = info.triangle_count;
      else if (key == "degenerate_count") got = info.degenerate_count;
      else if (key == "vertex_count") got = info.vertex_count;
      else if (key == "committed") got = info.committed;
      else if (key == "build_count") got = info.build_count;
      else case_fail(where + ": unknown geometry info field " + key);
    } else {
      if (key == "top_build_quality") {
        expect_build_quality(info.top_build_quality, value, key, where);
        continue;
      }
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
  if (op == "geometry_set_build_quality")
    return coray_geometry_set_build_quality(static_cast<CorayGeometry>(h.get(step, "geometry")),
                                            build_quality(step.at("quality")));
  if (op == "geometry_get_build_quality") {
    CorayBuildQuality q = CORAY_BUILD_QUALITY_FORCE32;
    CorayStatus s = coray_geometry_get_build_quality(static_cast<CorayGeometry>(h.get(step, "geometry")), &q);
    if (s == CORAY_OK) expect_build_quality(q, step.at("expect"), "build quality", where);
    return s;
  }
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
  // (`"scene": null` passes NULL: the packet-array ops' error steps)
  CorayScene scene = step.contains("scene") ? static_cast<CorayScene>(h.get_optional(step, "scene")) : nullptr;
  if (op == "scene_set_flags") return coray_scene_set_flags(scene, flags_from(step.at("flags"), true));
  if (op == "scene_set_build_quality") return coray_scene_set_build_quality(scene, build_quality(step.at("quality")));
  if (op == "scene_get_build_quality") {
    CorayBuildQuality q = CORAY_BUILD_QUALITY_FORCE32;
    CorayStatus s = coray_scene_get_build_quality(scene, &q);
    if (s == CORAY_OK) expect_build_quality(q, step.at("expect"), "build quality", where);
    return s;
  }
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
  if (op == "intersect_packets16" || op == "occluded_packets16")
    return run_packet_array(step, scene, op == "occluded_packets16", where);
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
  // ---- Rendering, shading attributes and scene files ------------------------------
  if (op == "geometry_set_normals" || op == "geometry_set_texcoords") {
    const bool normals = op == "geometry_set_normals";
    const int n = normals ? 3 : 2;
    std::vector<float> v;
    for (const auto& item : step.at(normals ? "normals" : "texcoords")) {
      if (item.size() != std::size_t(n)) case_fail(where + ": an entry of " + std::to_string(item.size()) + " numbers");
      for (int k = 0; k < n; ++k) v.push_back(number(item[k]));
    }
    CorayGeometry g = static_cast<CorayGeometry>(h.get(step, "geometry"));
    const float* data = v.empty() ? nullptr : v.data();
    return normals ? coray_geometry_set_normals(g, data, v.size() / 3, 0, CORAY_BUFFER_COPY)
                   : coray_geometry_set_texcoords(g, data, v.size() / 2, 0, CORAY_BUFFER_COPY);
  }
  if (op == "scene_attach_light") {
    uint32_t id = 0;
    CorayStatus s = coray_scene_attach_light(scene, static_cast<CorayLight>(h.get(step, "light")), &id);
    if (s == CORAY_OK && step.contains("expect_id") && id != step["expect_id"].get<uint32_t>())
      case_fail(where + ": attached as light id " + std::to_string(id));
    return s;
  }
  if (op == "scene_detach_light") return coray_scene_detach_light(scene, step.at("id").get<uint32_t>());
  if (op == "scene_get_instance") {
    CorayInstance i = nullptr;
    CorayStatus s = coray_scene_get_instance(scene, step.at("id").get<uint32_t>(), &i);
    if (s == CORAY_OK) h.bind(step, i);
    return s;
  }
  if (op == "scene_get_light") {
    CorayLight l = nullptr;
    CorayStatus s = coray_scene_get_light(scene, step.at("id").get<uint32_t>(), &l);
    if (s == CORAY_OK) h.bind(step, l);
    return s;
  }
  if (op == "geometry_set_material")
    return coray_geometry_set_material(static_cast<CorayGeometry>(h.get(step, "geometry")),
                                       static_cast<CorayMaterial>(h.get_optional(step, "material")));
  if (op == "instance_set_material")
    return coray_instance_set_material(static_cast<CorayInstance>(h.get(step, "instance")),
                                       static_cast<CorayMaterial>(h.get_optional(step, "material")));
  if (op == "texture_create_rgba") {
    std::vector<float> texels;
    for (const auto& t : step.at("texels")) {
      if (t.size() != 4) case_fail(where + ": a texel of " + std::to_string(t.size()) + " numbers");
      for (int k = 0; k < 4; ++k) texels.push_back(number(t[k]));
    }
    const uint32_t width = step.at("width").get<uint32_t>(), height = step.at("height").get<uint32_t>();
    if (!texels.empty() && texels.size() != std::size_t(width) * height * 4) case_fail(where + ": texel count");
    CorayTexture t = nullptr;
    CorayStatus s = coray_texture_create_from_rgba32f(static_cast<CorayDevice>(h.get(step, "device")), width, height,
                                                      texels.empty() ? nullptr : texels.data(), 0, &t);
    if (s == CORAY_OK) h.bind(step, t);
    return s;
  }
  if (op == "texture_set_wrap")
    return coray_texture_set_wrap(static_cast<CorayTexture>(h.get(step, "texture")), wrap_mode(step.at("wrap_u")),
                                  wrap_mode(step.at("wrap_v")));
  if (op == "texture_size") {
    uint32_t width = 0, height = 0, levels = 0;
    CorayStatus s = coray_texture_get_size(static_cast<CorayTexture>(h.get(step, "texture")), &width, &height, &levels);
    if (s != CORAY_OK) return s;
    for (auto& [key, value] : step.at("expect").items()) {
      const uint32_t got = key == "width" ? width : key == "height" ? height : key == "levels" ? levels : ~0u;
      if (got == ~0u) case_fail(where + ": unknown texture field " + key);
      if (got != value.get<uint32_t>()) case_fail(where + ": " + key + " = " + std::to_string(got));
    }
    return s;
  }
  if (op == "material_create") {
    CorayMaterialDesc d = material_desc(step.at("fields"), h, where);
    CorayMaterial m = nullptr;
    CorayStatus s = coray_material_create(static_cast<CorayDevice>(h.get(step, "device")), &d, &m);
    if (s == CORAY_OK) h.bind(step, m);
    return s;
  }
  if (op == "material_set") {
    CorayMaterialDesc d = material_desc(step.at("fields"), h, where);
    return coray_material_set(static_cast<CorayMaterial>(h.get(step, "material")), &d);
  }
  if (op == "material_create_from_brdf" || op == "material_create_from_brdf_data") {
    // fields: coray_material_desc_init, type (default tabulated) and the fields; none: NULL.
    CorayMaterialDesc d{};
    const bool has_desc = step.contains("fields");
    if (has_desc) d = material_desc(step["fields"], h, where, CORAY_MATERIAL_TABULATED);
    CorayDevice device = static_cast<CorayDevice>(h.get(step, "device"));
    CorayMaterial m = nullptr;
    CorayStatus s;
    if (op == "material_create_from_brdf") {
      const fs::path path = g_conformance_dir / step.at("path").get<std::string>();
      s = coray_material_create_from_brdf(device, path.string().c_str(), has_desc ? &d : nullptr, &m);
    } else {
      const std::string data = step.at("data").get<std::string>();  // UTF-8 bytes, no terminating zero passed
      const bool named = step.contains("name") && !step["name"].is_null();
      const std::string name = named ? step["name"].get<std::string>() : "";
      s = coray_material_create_from_brdf_data(device, data.data(), data.size(), named ? name.c_str() : nullptr,
                                               has_desc ? &d : nullptr, &m);
    }
    if (s == CORAY_OK) h.bind(step, m);
    return s;
  }
  if (op == "material_get") {
    CorayMaterialDesc d{};
    std::memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    CorayStatus s = coray_material_get(static_cast<CorayMaterial>(h.get(step, "material")), &d);
    if (s == CORAY_OK) check_material(d, step.at("expect"), h, where);
    return s;
  }
  if (op == "light_create") {
    CorayLightDesc d = light_desc(step.at("fields"), where);
    CorayLight l = nullptr;
    CorayStatus s = coray_light_create(static_cast<CorayDevice>(h.get(step, "device")), &d, &l);
    if (s == CORAY_OK) h.bind(step, l);
    return s;
  }
  if (op == "light_set") {
    CorayLightDesc d = light_desc(step.at("fields"), where);
    return coray_light_set(static_cast<CorayLight>(h.get(step, "light")), &d);
  }
  if (op == "light_get") {
    CorayLightDesc d{};
    std::memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    CorayStatus s = coray_light_get(static_cast<CorayLight>(h.get(step, "light")), &d);
    if (s == CORAY_OK) check_light(d, step.at("expect"), where);
    return s;
  }
  if (op == "light_create_from_ies" || op == "light_create_from_ies_data") {
    // fields: coray_light_desc_init(type, default goniometric) and the fields; none: NULL.
    CorayLightDesc d{};
    const bool has_desc = step.contains("fields");
    if (has_desc) d = light_desc(step["fields"], where, CORAY_LIGHT_GONIOMETRIC);
    CorayDevice device = static_cast<CorayDevice>(h.get(step, "device"));
    CorayLight l = nullptr;
    CorayStatus s;
    if (op == "light_create_from_ies") {
      const fs::path path = g_conformance_dir / step.at("path").get<std::string>();
      s = coray_light_create_from_ies(device, path.string().c_str(), has_desc ? &d : nullptr, &l);
    } else {
      const std::string data = step.at("data").get<std::string>();  // UTF-8 bytes, no terminating zero passed
      const bool named = step.contains("name") && !step["name"].is_null();
      const std::string name = named ? step["name"].get<std::string>() : "";
      s = coray_light_create_from_ies_data(device, data.data(), data.size(), named ? name.c_str() : nullptr,
                                           has_desc ? &d : nullptr, &l);
    }
    if (s == CORAY_OK) h.bind(step, l);
    return s;
  }
  if (op == "light_get_flux") {
    for (auto& [key, value] : step.items())
      if (key != "op" && key != "light" && key != "expect_lumens" && key != "record" && key != "expect_status" &&
          key != "expect_message")
        case_fail(where + ": unknown flux field " + key);
    double lumens = -1.0;
    CorayStatus s = coray_light_get_flux(static_cast<CorayLight>(h.get(step, "light")), &lumens);
    if (s != CORAY_OK) return s;
    if (step.contains("expect_lumens")) {
      const json& e = step["expect_lumens"];
      for (auto& [key, value] : e.items())
        if (key != "value" && key != "rel" && key != "abs") case_fail(where + ": unknown lumens field " + key);
      // In double: the flux is a double (number() would round to float32).
      const json& v = e.at("value");
      const double want = v.is_string() ? double(number(v)) : v.get<double>();
      const double rel = e.value("rel", 1e-9), abs_tol = e.value("abs", 0.0);
      if (!(std::fabs(lumens - want) <= abs_tol + rel * std::fabs(want))) {
        char buf[256];
        std::snprintf(buf, sizeof buf, ": flux = %.17g lm, expected %.17g (rel %g, abs %g)", lumens, want, rel,
                      abs_tol);
        case_fail(where + buf);
      }
    }
    if (step.contains("record")) {
      static_assert(sizeof(double) == 8, "float64 records");
      record_bytes(case_name, step["record"].get<std::string>(), &lumens, sizeof lumens);  // little-endian hosts
    }
    return s;
  }
  if (op == "daylight_compute") {
    for (auto& [key, value] : step.items())
      if (key != "op" && key != "fields" && key != "expect" && key != "record" && key != "expect_status" &&
          key != "expect_message")
        case_fail(where + ": unknown daylight_compute field " + key);
    const CorayDaylightDesc d = daylight_desc(step.at("fields"), where);
    CorayDaylightInfo info;
    std::memset(&info, 0, sizeof info);
    info.struct_size = sizeof info;
    CorayStatus s = coray_daylight_compute(&d, &info);
    if (s != CORAY_OK) return s;
    if (step.contains("expect")) {
      for (auto& [key, e] : step["expect"].items()) {
        if (key == "to_sun") {
          const double v[3] = {info.to_sun[0], info.to_sun[1], info.to_sun[2]};
          expect_close(v, 3, e, key, where);
        } else {
          const double got = key == "zenith_degrees"        ? info.zenith_degrees
                             : key == "azimuth_degrees"     ? info.azimuth_degrees
                             : key == "sun_illuminance_lux" ? info.sun_illuminance_lux
                             : key == "sky_horizontal_lux"  ? info.sky_horizontal_lux
                                                            : (case_fail(where + ": unknown daylight info field " + key), 0.0);
          expect_close(&got, 1, e, key, where);
        }
      }
    }
    if (step.contains("record")) {  // zenith, azimuth (f64), to_sun (3 f32), sun lux, sky lux (f64): 44 bytes
      unsigned char bytes[44];     // little-endian hosts
      std::memcpy(bytes, &info.zenith_degrees, 8);
      std::memcpy(bytes + 8, &info.azimuth_degrees, 8);
      std::memcpy(bytes + 16, info.to_sun, 12);
      std::memcpy(bytes + 28, &info.sun_illuminance_lux, 8);
      std::memcpy(bytes + 36, &info.sky_horizontal_lux, 8);
      record_bytes(case_name, step["record"].get<std::string>(), bytes, sizeof bytes);
    }
    return s;
  }
  if (op == "light_create_sun") {
    const CorayDaylightDesc d = daylight_desc(step.at("fields"), where);
    CorayLight l = nullptr;
    CorayStatus s = coray_light_create_sun(static_cast<CorayDevice>(h.get(step, "device")), &d, &l);
    if (s == CORAY_OK) h.bind(step, l);
    return s;
  }
  if (op == "camera_create") {
    CorayCameraDesc d = camera_desc(step.at("fields"), where);
    CorayCamera c = nullptr;
    CorayStatus s = coray_camera_create(static_cast<CorayDevice>(h.get(step, "device")), &d, &c);
    if (s == CORAY_OK) h.bind(step, c);
    return s;
  }
  if (op == "camera_set") {
    CorayCameraDesc d = camera_desc(step.at("fields"), where);
    return coray_camera_set(static_cast<CorayCamera>(h.get(step, "camera")), &d);
  }
  if (op == "camera_get") {
    CorayCameraDesc d{};
    std::memset(&d, 0, sizeof d);
    d.struct_size = sizeof d;
    CorayStatus s = coray_camera_get(static_cast<CorayCamera>(h.get(step, "camera")), &d);
    if (s == CORAY_OK) check_camera(d, step.at("expect"), where);
    return s;
  }
  if (op == "framebuffer_create") {
    CorayFramebuffer fb = nullptr;
    CorayStatus s = coray_framebuffer_create(static_cast<CorayDevice>(h.get(step, "device")),
                                             step.at("width").get<uint32_t>(), step.at("height").get<uint32_t>(),
                                             aov_bits(step.value("aovs", json::array())), &fb);
    if (s == CORAY_OK) h.bind(step, fb);
    return s;
  }
  if (op == "framebuffer_size") {
    uint32_t width = 0, height = 0, aovs = 0;
    CorayStatus s =
        coray_framebuffer_get_size(static_cast<CorayFramebuffer>(h.get(step, "framebuffer")), &width, &height, &aovs);
    if (s != CORAY_OK) return s;
    for (auto& [key, value] : step.at("expect").items()) {
      const uint32_t got = key == "width" ? width : key == "height" ? height : key == "aovs" ? aovs : ~0u;
      if (got == ~0u) case_fail(where + ": unknown framebuffer field " + key);
      const uint32_t want = key == "aovs" ? aov_bits(value) : value.get<uint32_t>();
      if (got != want) case_fail(where + ": " + key + " = " + std::to_string(got) + ", expected " + std::to_string(want));
    }
    return s;
  }
  if (op == "framebuffer_compare") {
    for (auto& [key, value] : step.items())
      if (key != "op" && key != "framebuffer" && key != "reference" && key != "x" && key != "y")
        case_fail(where + ": unknown framebuffer_compare field " + key);
    auto fb = static_cast<CorayFramebuffer>(h.get(step, "framebuffer"));
    auto ref = static_cast<CorayFramebuffer>(h.get(step, "reference"));
    const uint32_t x0 = step.at("x").get<uint32_t>(), y0 = step.at("y").get<uint32_t>();
    uint32_t w = 0, hgt = 0, rw = 0, rh = 0;
    CorayStatus s = coray_framebuffer_get_size(fb, &w, &hgt, nullptr);
    if (s != CORAY_OK) return s;
    if ((s = coray_framebuffer_get_size(ref, &rw, &rh, nullptr)) != CORAY_OK) return s;
    if (x0 + w > rw || y0 + hgt > rh) case_fail(where + ": the framebuffer does not fit the reference at (x, y)");
    void *a = nullptr, *b = nullptr;
    size_t sa = 0, sb = 0;
    if ((s = coray_framebuffer_map(fb, CORAY_PLANE_RGBA, &a, &sa)) != CORAY_OK) return s;
    if ((s = coray_framebuffer_map(ref, CORAY_PLANE_RGBA, &b, &sb)) != CORAY_OK) return s;
    for (uint32_t y = 0; y < hgt; ++y)
      if (std::memcmp(static_cast<const uint8_t*>(a) + y * sa, static_cast<const uint8_t*>(b) + (y0 + y) * sb + 16 * x0,
                      16 * std::size_t(w)) != 0)
        case_fail(where + ": row " + std::to_string(y) + " differs from the reference's row " + std::to_string(y0 + y));
    return s;
  }
  if (op == "render") {
    for (auto& [key, value] : step.items())
      if (key != "op" && key != "scene" && key != "camera" && key != "framebuffer" && key != "settings" &&
          key != "cancel_at" && key != "expect_progress" && key != "expect_pixels" && key != "expect_stats" &&
          key != "record" && key != "expect_status" && key != "expect_message")
        case_fail(where + ": unknown render field " + key);
    CorayRenderSettings settings{};
    const bool has_settings = step.contains("settings");
    if (has_settings) settings = render_settings(step["settings"], where);
    ProgressLog log;
    const bool with_progress = step.contains("cancel_at") || step.value("expect_progress", false);
    if (step.contains("cancel_at")) log.cancel_at = step["cancel_at"].get<long long>();
    CorayRenderStats stats;
    std::memset(&stats, 0, sizeof stats);
    stats.struct_size = sizeof stats;
    CorayFramebuffer fb = static_cast<CorayFramebuffer>(h.get(step, "framebuffer"));
    CorayStatus s = coray_render(scene, static_cast<CorayCamera>(h.get(step, "camera")), fb,
                                 has_settings ? &settings : nullptr, with_progress ? log_progress : nullptr, &log,
                                 &stats);
    if (step.value("expect_progress", false) && (s == CORAY_OK || s == CORAY_ERROR_CANCELLED))
      check_progress(log, s == CORAY_OK, where);
    if (s == CORAY_OK) check_render(step, fb, stats, case_name, where);
    return s;
  }
  if (op == "scene_load") {
    const fs::path path = g_conformance_dir / step.at("path").get<std::string>();
    CorayScene loaded = nullptr;
    CorayCamera camera = nullptr;
    CorayRenderSettings settings{};
    std::memset(&settings, 0, sizeof settings);
    settings.struct_size = sizeof settings;
    CorayTonemapDesc tonemap{};
    std::memset(&tonemap, 0, sizeof tonemap);
    tonemap.struct_size = sizeof tonemap;
    CorayStatus s = coray_scene_load(static_cast<CorayDevice>(h.get(step, "device")), path.string().c_str(), &loaded,
                                     &camera, &settings, &tonemap);
    if (s != CORAY_OK) return s;
    h.bind(step, loaded);
    if (step.contains("camera_as")) h.bind_name(step["camera_as"].get<std::string>(), camera);
    else coray_release(camera);
    if (step.contains("expect_settings")) check_settings(settings, step["expect_settings"], where);
    return s;
  }
  if (op == "illuminance") {
    for (auto& [key, value] : step.items())
      if (key != "op" && key != "scene" && key != "points" && key != "normals" && key != "seed" &&
          key != "first_index" && key != "expect_lux" && key != "record" && key != "expect_status" &&
          key != "expect_message")
        case_fail(where + ": unknown illuminance field " + key);
    const std::vector<float> points = packed_vectors(step.at("points"), where);
    const std::vector<float> normals = packed_vectors(step.at("normals"), where);
    if (points.size() != normals.size()) case_fail(where + ": points and normals differ in count");
    const std::size_t count = points.size() / 3;
    std::vector<float> lux(count, -1.0f);
    CorayIlluminanceSettings settings;
    std::memset(&settings, 0, sizeof settings);
    settings.struct_size = sizeof settings;
    settings.seed = step.value("seed", 0u);
    settings.first_index = step.value("first_index", uint64_t(0));
    CorayStatus s = coray_illuminance(scene, count ? points.data() : nullptr, count ? normals.data() : nullptr, count,
                                      count ? lux.data() : nullptr, &settings);
    if (s != CORAY_OK) return s;
    if (step.contains("expect_lux")) {
      const json& want = step["expect_lux"];
      if (want.size() != count) case_fail(where + ": expect_lux has " + std::to_string(want.size()) + " entries");
      for (std::size_t i = 0; i < count; ++i) {
        for (auto& [key, value] : want[i].items())
          if (key != "value" && key != "rel" && key != "abs") case_fail(where + ": unknown lux field " + key);
        const double w = number(want[i].at("value")), rel = want[i].value("rel", 1e-4),
                     abs_tol = want[i].value("abs", 1e-6);
        if (!(std::fabs(lux[i] - w) <= abs_tol + rel * std::fabs(w))) {
          char buf[256];
          std::snprintf(buf, sizeof buf, ": sensor %zu = %.9g lux, expected %.9g (rel %g, abs %g)", i, lux[i], w, rel,
                        abs_tol);
          case_fail(where + buf);
        }
      }
    }
    if (step.contains("record"))
      record_bytes(case_name, step["record"].get<std::string>(), lux.data(), lux.size() * sizeof(float));
    return s;
  }
  if (op == "offset_ray_origins") {
    for (auto& [key, value] : step.items())
      if (key != "op" && key != "points" && key != "normals" && key != "directions" && key != "expect_origins" &&
          key != "record" && key != "expect_status" && key != "expect_message")
        case_fail(where + ": unknown offset_ray_origins field " + key);
    const std::vector<float> points = packed_vectors(step.at("points"), where);
    const std::vector<float> normals = packed_vectors(step.at("normals"), where);
    const std::vector<float> directions = packed_vectors(step.at("directions"), where);
    if (points.size() != normals.size() || points.size() != directions.size())
      case_fail(where + ": points, normals and directions differ in count");
    const std::size_t count = points.size() / 3;
    std::vector<float> origins(points.size(), -7.0f);
    CorayStatus s = coray_offset_ray_origins(count ? points.data() : nullptr, count ? normals.data() : nullptr,
                                             count ? directions.data() : nullptr, count,
                                             count ? origins.data() : nullptr);
    if (s != CORAY_OK) {
      for (float o : origins)
        if (o != -7.0f) case_fail(where + ": a failing call wrote an origin");
      return s;
    }
    if (step.contains("expect_origins")) {
      const std::vector<float> want = packed_vectors(step["expect_origins"], where);
      if (want.size() != origins.size()) case_fail(where + ": expect_origins differs in count");
      for (std::size_t k = 0; k < want.size(); ++k)
        if (std::memcmp(&want[k], &origins[k], sizeof(float)) != 0) {
          char buf[200];
          std::snprintf(buf, sizeof buf, ": origin %zu axis %zu = %.9g, expected %.9g (bit for bit)", k / 3, k % 3,
                        origins[k], want[k]);
          case_fail(where + buf);
        }
    }
    if (step.contains("record"))
      record_bytes(case_name, step["record"].get<std::string>(), origins.data(), origins.size() * sizeof(float));
    return s;
  }
  if (op == "scene_set_environment") {
    CorayEnvironmentDesc d{};
    coray_environment_desc_init(&d);
    for (auto& [key, value] : step.items()) {
      if (key == "scale") d.scale = number(value);
      else if (key == "rotation_degrees") d.rotation_degrees = number(value);
      else if (key == "up") numbers_into(d.up, value, 3, where);
      else if (key == "samples") d.samples = value.get<uint32_t>();
      else if (key != "op" && key != "scene" && key != "texture" && key != "expect_status" && key != "expect_message")
        case_fail(where + ": unknown environment field " + key);
    }
    return coray_scene_set_environment(scene, static_cast<CorayTexture>(h.get_optional(step, "texture")), &d);
  }
  if (op == "scene_set_sky") {
    const CorayDaylightDesc d = daylight_desc(step.at("fields"), where);
    return coray_scene_set_sky(scene, &d);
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
  g_conformance_dir = fs::path(CORAY_SOURCE_DIR) / "tests" / "conformance";
  fs::path dir = g_conformance_dir / "cases";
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
