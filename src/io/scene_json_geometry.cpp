#include "io/scene_json_geometry.h"
#include "image/file_read.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "io/mesh_generators.h"
#include "io/scene_obj.h"
#include "io/scene_path.h"
#include "io/scene_transform.h"
#include "math/number_text.h"

namespace coray {
namespace {

// A flat array of numbers, `per_item` per vertex. The loop avoids building a
// JsonValue (and its pointer string) per element unless an element is bad.
std::vector<float> read_flat_floats(const JsonValue& v, std::size_t per_item) {
  const nlohmann::json& array = v.json();
  if (!array.is_array())
    v.fail("expected a flat array of numbers (" + std::to_string(per_item) + " per vertex), got " + v.type_description());
  std::vector<float> out;
  out.reserve(array.size());
  for (std::size_t i = 0; i < array.size(); ++i) {
    const nlohmann::json& e = array[i];
    if (e.is_number() && std::isfinite(float(e.get<double>()))) {
      out.push_back(float(e.get<double>()));
      continue;
    }
    JsonValue(e, v.file_name(), json_pointer_child(v.pointer(), i)).to_float();  // fails with the reason
  }
  if (out.size() % per_item != 0)
    v.fail("has " + std::to_string(out.size()) + " numbers, not a multiple of " + std::to_string(per_item));
  return out;
}

void read_inline(const JsonValue& value, MeshData& mesh) {
  const JsonObject o(value, {"positions", "normals", "texcoords", "indices"}, "an inline mesh");
  mesh.positions = read_flat_floats(o.at("positions"), 3);
  const std::size_t vertex_count = mesh.positions.size() / 3;
  if (vertex_count == 0) o.at("positions").fail("no vertices");
  if (auto normals = o.find("normals")) {
    mesh.normals = read_flat_floats(*normals, 3);
    if (mesh.normals.size() != mesh.positions.size())
      normals->fail("has " + std::to_string(mesh.normals.size() / 3) + " normals for " + std::to_string(vertex_count) + " vertices");
  }
  if (auto texcoords = o.find("texcoords")) {
    mesh.texcoords = read_flat_floats(*texcoords, 2);
    if (mesh.texcoords.size() != 2 * vertex_count)
      texcoords->fail("has " + std::to_string(mesh.texcoords.size() / 2) + " texture coordinates for " +
                      std::to_string(vertex_count) + " vertices");
  }
  const JsonValue indices = o.at("indices");
  if (!indices.json().is_array()) indices.fail(std::string("expected a flat array of vertex indices, got ") + indices.type_description());
  mesh.indices.reserve(indices.json().size());
  for (std::size_t i = 0; i < indices.json().size(); ++i) {
    const nlohmann::json& e = indices.json()[i];
    if (e.is_number_unsigned() && e.get<uint64_t>() < vertex_count) {
      mesh.indices.push_back(uint32_t(e.get<uint64_t>()));
      continue;
    }
    const JsonValue element(e, indices.file_name(), json_pointer_child(indices.pointer(), i));
    const int64_t index = element.integer(0, int64_t(UINT32_MAX));
    if (uint64_t(index) >= vertex_count)
      element.fail(std::to_string(index) + " >= vertex count " + std::to_string(vertex_count));
    mesh.indices.push_back(uint32_t(index));
  }
  if (mesh.indices.empty()) indices.fail("no triangles");
  if (mesh.indices.size() % 3 != 0)
    indices.fail("has " + std::to_string(mesh.indices.size()) + " entries, not a multiple of 3");
}

void read_sphere(const JsonValue& value, MeshData& mesh) {
  const JsonObject o(value, {"center", "radius", "segments", "rings"}, "a sphere");
  float center[3] = {0, 0, 0};
  o.get_rgb("center", center, /*scalar_ok=*/false);
  const JsonValue radius_value = o.at("radius");
  const float radius = radius_value.to_float();
  if (!(radius > 0.0f)) radius_value.fail("radius = " + radius_value.json().dump() + " must be > 0");
  const int segments = o.has("segments") ? int(o.at("segments").integer(3, 4096)) : 48;
  const int rings = o.has("rings") ? int(o.at("rings").integer(2, 4096)) : 24;
  const uint64_t limit = current_read_limits().max_mesh_triangles, triangles = 2 * uint64_t(segments) * uint64_t(rings);
  if (triangles > limit)
    o.fail("segments * rings = " + std::to_string(segments) + " * " + std::to_string(rings) + " makes " +
           std::to_string(triangles) + " triangles, over the limit max_mesh_triangles = " + std::to_string(limit) +
           " (device config)");
  MeshData generated = make_sphere(center, radius, segments, rings);
  mesh.positions = std::move(generated.positions);
  mesh.normals = std::move(generated.normals);
  mesh.texcoords = std::move(generated.texcoords);
  mesh.indices = std::move(generated.indices);
}

void read_box(const JsonValue& value, MeshData& mesh) {
  const JsonObject o(value, {"min", "max"}, "a box");
  float lo[3], hi[3];
  o.at("min").floats(lo, 3);
  o.at("max").floats(hi, 3);
  for (int i = 0; i < 3; ++i)
    if (!(lo[i] < hi[i]))
      o.at("max").fail("max[" + std::to_string(i) + "] = " + number_text(hi[i]) + " must be greater than min[" +
                       std::to_string(i) + "] = " + number_text(lo[i]));
  MeshData generated = make_box(lo, hi);
  mesh.positions = std::move(generated.positions);
  mesh.normals = std::move(generated.normals);
  mesh.texcoords = std::move(generated.texcoords);
  mesh.indices = std::move(generated.indices);
}

void read_quad(const JsonValue& value, MeshData& mesh) {
  const JsonObject o(value, {"corners", "center", "size", "normal", "u_axis", "uv_repeat"}, "a quad");
  float corners[4][3];
  if (auto given = o.find("corners")) {
    for (const char* key : {"center", "size", "normal", "u_axis"}) o.forbid(key, "cannot be combined with corners");
    const std::vector<JsonValue> points = given->elements();
    if (points.size() != 4) given->fail("expected 4 corners, got " + std::to_string(points.size()));
    for (int k = 0; k < 4; ++k) points[k].floats(corners[k], 3);
  } else {
    float center[3], size[2], normal[3], u_axis[3] = {0, 0, 0};
    o.at("center").floats(center, 3);
    const JsonValue size_value = o.at("size");
    if (size_value.json().is_number()) size[0] = size[1] = size_value.to_float();
    else size_value.floats(size, 2);
    if (!(size[0] > 0.0f && size[1] > 0.0f)) size_value.fail("the quad's width and height must be > 0");
    o.at("normal").floats(normal, 3);
    o.get_rgb("u_axis", u_axis, /*scalar_ok=*/false);
    if (!quad_corners(center, size, normal, u_axis, corners))
      o.fail("normal must be non-zero and u_axis (when given) not parallel to it");
  }
  float uv_repeat[2] = {1.0f, 1.0f};
  if (auto repeat = o.find("uv_repeat")) {
    if (repeat->json().is_number()) uv_repeat[0] = uv_repeat[1] = repeat->to_float();
    else repeat->floats(uv_repeat, 2);
  }
  MeshData generated = make_quad(corners, uv_repeat);
  for (float n : generated.normals)
    if (!std::isfinite(n)) o.fail("the corners do not span a plane (the quad is degenerate)");
  mesh.positions = std::move(generated.positions);
  mesh.normals = std::move(generated.normals);
  mesh.texcoords = std::move(generated.texcoords);
  mesh.indices = std::move(generated.indices);
}

bool read_file(const JsonObject& o, const JsonValue& file, const std::string& folder, MeshData& mesh,
               std::vector<std::string>& notes) {
  const std::string path = resolve_scene_path(folder, file.string());
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (extension != ".obj") file.fail("mesh files must be Wavefront .obj files, got \"" + file.string() + "\"");
  const bool optional = o.get_bool("optional", false);
  try {
    std::vector<std::string> remarks;
    MeshData loaded = load_obj_geometry(path, &remarks);
    for (const std::string& remark : remarks) notes.push_back(file.file_name() + ": " + file.pointer() + ": " + remark);
    mesh.positions = std::move(loaded.positions);
    mesh.normals = std::move(loaded.normals);
    mesh.texcoords = std::move(loaded.texcoords);
    mesh.indices = std::move(loaded.indices);
    return true;
  } catch (const SceneFileError& e) {
    if (optional && e.kind() == SceneFileError::Kind::kIo) {
      notes.push_back(file.file_name() + ": " + o.value().pointer() + ": optional mesh \"" + mesh.name +
                      "\" skipped: " + e.what());
      return false;
    }
    // The nested file's message (its path, maybe its line) after where the scene names it.
    throw SceneFileError(e.kind(), file.file_name() + ": " + file.pointer() + ": " + e.what());
  }
}

}  // namespace

bool read_json_mesh_geometry(const JsonObject& o, const std::string& folder, MeshData& mesh,
                             std::vector<std::string>& notes) {
  std::vector<const char*> given;
  for (const char* key : kJsonMeshSources)
    if (o.has(key)) given.push_back(key);
  if (given.size() != 1) {
    std::string listed;
    for (const char* key : given) listed += std::string(listed.empty() ? "" : ", ") + key;
    o.fail("a mesh needs exactly one of file, inline, sphere, box or quad" +
           (given.empty() ? std::string() : " (it has " + listed + ")"));
  }
  if (!o.has("file")) o.forbid("optional", "applies to file meshes only");
  const std::string source = given[0];
  const JsonValue value = o.at(given[0]);
  if (source == "file") return read_file(o, value, folder, mesh, notes);
  if (source == "inline") read_inline(value, mesh);
  else if (source == "sphere") read_sphere(value, mesh);
  else if (source == "box") read_box(value, mesh);
  else read_quad(value, mesh);
  return true;
}

void read_json_transform(const JsonValue& value, float m[12]) {
  if (value.json().is_array()) {
    const std::vector<JsonValue> rows = value.elements();
    if (rows.size() != 3 && rows.size() != 4)
      value.fail("expected a matrix of 3 or 4 rows of 4 numbers, got " + std::to_string(rows.size()) + " rows");
    for (int i = 0; i < 3; ++i) rows[i].floats(m + 4 * i, 4);
    if (rows.size() == 4) {
      float last[4];
      rows[3].floats(last, 4);
      if (last[0] != 0.0f || last[1] != 0.0f || last[2] != 0.0f || last[3] != 1.0f)
        rows[3].fail("the last row must be [0, 0, 0, 1] (projective transforms are not supported)");
    }
  } else {
    const JsonObject o(value, {"translate", "rotate_deg", "rotate_axis", "rotate_angle_deg", "scale"}, "a transform");
    float translate[3] = {0, 0, 0}, scale[3] = {1, 1, 1};
    o.get_rgb("translate", translate, /*scalar_ok=*/false);
    o.get_rgb("scale", scale, /*scalar_ok=*/true);
    double rotation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    if (o.has("rotate_deg")) {
      o.forbid("rotate_axis", "cannot be combined with rotate_deg");
      o.forbid("rotate_angle_deg", "cannot be combined with rotate_deg");
      float euler[3];
      o.at("rotate_deg").floats(euler, 3);
      const double degrees[3] = {euler[0], euler[1], euler[2]};
      rotation_from_euler_degrees(degrees, rotation);
    } else if (o.has("rotate_axis") || o.has("rotate_angle_deg")) {
      float axis[3];
      o.at("rotate_axis").floats(axis, 3);
      const double axis_d[3] = {axis[0], axis[1], axis[2]};
      if (!rotation_from_axis_angle(axis_d, o.at("rotate_angle_deg").to_float(), rotation))
        o.at("rotate_axis").fail("the rotation axis must be non-zero");
    }
    const double t[3] = {translate[0], translate[1], translate[2]}, s[3] = {scale[0], scale[1], scale[2]};
    affine_from_trs(t, rotation, s, m);
  }
  for (int k = 0; k < 12; ++k)
    if (!std::isfinite(m[k])) value.fail("the transform has a non-finite entry");
  const double det = double(m[0]) * (double(m[5]) * m[10] - double(m[6]) * m[9]) -
                     double(m[1]) * (double(m[4]) * m[10] - double(m[6]) * m[8]) +
                     double(m[2]) * (double(m[4]) * m[9] - double(m[5]) * m[8]);
  if (!(std::fabs(det) > 1e-30) || !std::isfinite(det))
    value.fail("the transform is singular (determinant " + number_text(float(det)) + "): it would flatten the mesh");
}

}  // namespace coray
