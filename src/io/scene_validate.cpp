#include "io/scene_validate.h"
#include "image/file_read.h"
#include "math/number_text.h"

#include <charconv>
#include <cmath>

namespace coray {
namespace {

std::string check_finite_floats(const char* field, const std::vector<float>& values) {
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      return std::string(field) + "[" + std::to_string(i) + "] = " + number_text(values[i]) + " is not finite";
  return "";
}

std::string described_object(const char* kind, std::size_t index, const std::string& name) {
  std::string s = std::string(kind) + "[" + std::to_string(index) + "]";
  return name.empty() ? s : s + " \"" + name + "\"";
}

[[noreturn]] void fail_validation(const std::string& file_name, const std::string& what, const std::string& problem) {
  throw SceneFileError(SceneFileError::Kind::kParse, file_name + ": " + what + ": " + problem);
}

}  // namespace

std::string check_mesh_data(const MeshData& mesh) {
  if (mesh.positions.size() % 3 != 0)
    return "positions has " + std::to_string(mesh.positions.size()) + " floats, not a multiple of 3";
  const std::size_t vertex_count = mesh.positions.size() / 3;
  if (vertex_count == 0) return "no vertices";
  if (vertex_count > std::size_t(UINT32_MAX)) return "more than 2^32 - 1 vertices";
  const uint64_t limit = current_read_limits().max_mesh_triangles;
  if (vertex_count > limit || mesh.indices.size() / 3 > limit)
    return std::to_string(vertex_count) + " vertices and " + std::to_string(mesh.indices.size() / 3) +
           " triangles: over the limit max_mesh_triangles = " + std::to_string(limit) + " (device config)";
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size())
    return "normals has " + std::to_string(mesh.normals.size()) + " floats for " + std::to_string(vertex_count) +
           " vertices (3 per vertex)";
  if (!mesh.texcoords.empty() && mesh.texcoords.size() != 2 * vertex_count)
    return "texcoords has " + std::to_string(mesh.texcoords.size()) + " floats for " + std::to_string(vertex_count) +
           " vertices (2 per vertex)";
  if (mesh.indices.empty()) return "no triangles";
  if (mesh.indices.size() % 3 != 0)
    return "indices has " + std::to_string(mesh.indices.size()) + " entries, not a multiple of 3";
  std::string problem;
  if (!(problem = check_finite_floats("positions", mesh.positions)).empty()) return problem;
  if (!(problem = check_finite_floats("normals", mesh.normals)).empty()) return problem;
  if (!(problem = check_finite_floats("texcoords", mesh.texcoords)).empty()) return problem;
  for (std::size_t i = 0; i < mesh.indices.size(); ++i)
    if (mesh.indices[i] >= vertex_count)
      return "indices[" + std::to_string(i) + "] = " + std::to_string(mesh.indices[i]) + " >= vertex count " +
             std::to_string(vertex_count);
  return "";
}

std::string check_tonemap_settings(const TonemapSettings& t) {
  const std::string prefix = "tonemap.";
  if (t.op != TonemapOperator::kReinhard && t.op != TonemapOperator::kExposure && t.op != TonemapOperator::kClamp)
    return prefix + "op = " + std::to_string(uint32_t(t.op)) + " is not an operator (0 reinhard, 1 exposure, 2 clamp)";
  if (!(std::isfinite(t.key) && t.key > 0.0f)) return prefix + "key = " + number_text(t.key) + " must be finite and > 0";
  // white <= 0 selects the automatic white point and +inf disables burn-out
  // (tonemap.h): only NaN is meaningless.
  if (std::isnan(t.white)) return prefix + "white = " + number_text(t.white) + " is not a number";
  if (!(std::isfinite(t.log_average) && t.log_average >= 0.0f))
    return prefix + "log_average = " + number_text(t.log_average) + " must be finite and >= 0 (0: measure it)";
  if (!(std::isfinite(t.delta) && t.delta > 0.0f))
    return prefix + "delta = " + number_text(t.delta) + " must be finite and > 0";
  if (!std::isfinite(t.exposure_ev)) return prefix + "exposure_ev = " + number_text(t.exposure_ev) + " is not finite";
  if (t.encoding != TonemapEncoding::kSrgb && t.encoding != TonemapEncoding::kGamma &&
      t.encoding != TonemapEncoding::kLinear)
    return prefix + "encoding = " + std::to_string(uint32_t(t.encoding)) +
           " is not an encoding (0 srgb, 1 gamma, 2 linear)";
  if (!(std::isfinite(t.gamma) && t.gamma > 0.0f))
    return prefix + "gamma = " + number_text(t.gamma) + " must be finite and > 0";
  return "";
}

void validate_scene_description(const SceneDescription& scene, const std::string& file_name) {
  std::string problem;
  const int64_t material_count = int64_t(scene.materials.size());
  if (scene.material_names.size() != scene.materials.size())
    fail_validation(file_name, "materials", "material_names and materials differ in length");
  for (std::size_t i = 0; i < scene.textures.size(); ++i) {
    const ImageRGBA& image = scene.textures[i].image;
    if (image.width <= 0 || image.height <= 0 ||
        image.rgba.size() != std::size_t(image.width) * std::size_t(image.height) * 4)
      fail_validation(file_name, described_object("textures", i, scene.textures[i].name), "the image is empty or inconsistent");
  }
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    if (!(problem = check_material(scene.materials[i], int64_t(scene.textures.size()))).empty())
      fail_validation(file_name, described_object("materials", i, scene.material_names[i]), problem);
  for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
    const MeshData& mesh = scene.meshes[i];
    if (!(problem = check_mesh_data(mesh)).empty()) fail_validation(file_name, described_object("meshes", i, mesh.name), problem);
    if (mesh.material < -1 || mesh.material >= material_count)
      fail_validation(file_name, described_object("meshes", i, mesh.name), "material = " + std::to_string(mesh.material) + " is not a material index");
  }
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const InstanceData& instance = scene.instances[i];
    if (instance.mesh >= scene.meshes.size())
      fail_validation(file_name, described_object("instances", i, ""), "mesh = " + std::to_string(instance.mesh) + " is not a mesh index");
    if (instance.material < -1 || instance.material >= material_count)
      fail_validation(file_name, described_object("instances", i, ""), "material = " + std::to_string(instance.material) + " is not a material index");
    for (int k = 0; k < 12; ++k)
      if (!std::isfinite(instance.world_from_object[k]))
        fail_validation(file_name, described_object("instances", i, ""),
             "world_from_object[" + std::to_string(k) + "] = " + number_text(instance.world_from_object[k]) + " is not finite");
  }
  for (std::size_t i = 0; i < scene.lights.size(); ++i)
    if (!(problem = check_light(scene.lights[i])).empty()) fail_validation(file_name, described_object("lights", i, ""), problem);
  if (scene.has_camera && !(problem = check_camera(scene.camera)).empty()) fail_validation(file_name, "camera", problem);
  if (!(problem = check_render_params(scene.render)).empty()) fail_validation(file_name, "render", problem);
  if (!(problem = check_tonemap_settings(scene.tonemap)).empty()) fail_validation(file_name, "render", problem);
}

}  // namespace coray
