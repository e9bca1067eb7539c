#include "io/scene_gltf.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <optional>

#include "image/file_read.h"
#include "io/gltf_accessor.h"
#include "io/json_reader.h"
#include "io/gltf_material.h"
#include "io/scene_path.h"
#include "io/scene_transform.h"
#include "io/scene_validate.h"
#include "io/tinygltf_config.h"
#include "math/affine.h"

namespace coray {
namespace {

// ---------------------------------------------------------------------------
// tinygltf callbacks: images are kept as bytes (decoded only when a material uses
// them), and files are read here so that a missing buffer file is known by path.

struct LoadState {
  std::map<int, std::vector<uint8_t>> embedded_images;
  std::string folder;        // the glTF file's folder ("." for none): external files are looked up there only
  std::string missing_file;  // the first external file that could not be found
  std::string read_error;    // the message of the first one that could not be read
};

bool keep_image_bytes(tinygltf::Image*, const int image_index, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void* user) {
  if (size > 0) static_cast<LoadState*>(user)->embedded_images[image_index].assign(bytes, bytes + size);
  return true;
}

// tinygltf looks for a buffer's URI in the glTF file's folder, then in ".": only the
// first is accepted (a file of that name in the current folder is not the one meant).
bool file_exists(const std::string& path, void* user) {
  auto& state = *static_cast<LoadState*>(user);
  const std::string prefix = state.folder.back() == '/' ? state.folder : state.folder + "/";
  const bool in_folder = path.rfind(prefix, 0) == 0;
  std::error_code ec;
  const bool exists = in_folder && std::filesystem::exists(path, ec);
  if (!exists && state.missing_file.empty() && in_folder) state.missing_file = path;
  return exists;
}

std::string expand_file_path(const std::string& path, void*) { return path; }  // no ~ or $VAR expansion

// Regular files only, within max_file_bytes (image/file_read.h).
bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  auto& state = *static_cast<LoadState*>(user);
  try {
    *out = read_regular_file(path, "buffer file");
    return true;
  } catch (const FileReadError& e) {
    if (state.read_error.empty()) state.read_error = e.what();
    if (err) *err += std::string(e.what()) + "\n";
    return false;
  }
}

// The JSON text of a .gltf, or the JSON chunk of a .glb (empty when the GLB header is
// damaged: tinygltf reports that).
std::string_view gltf_json_text(const uint8_t* data, std::size_t size, bool binary) {
  if (!binary) return std::string_view(reinterpret_cast<const char*>(data), size);
  if (size < 20) return {};
  const auto u32 = [&](std::size_t at) {
    return uint32_t(data[at]) | uint32_t(data[at + 1]) << 8 | uint32_t(data[at + 2]) << 16 | uint32_t(data[at + 3]) << 24;
  };
  const uint64_t chunk_length = u32(12);
  if (u32(16) != 0x4E4F534Au || chunk_length > size - 20) return {};  // "JSON"
  return std::string_view(reinterpret_cast<const char*>(data) + 20, std::size_t(chunk_length));
}

bool write_whole_file(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "the loader does not write files\n";
  return false;
}

std::string first_line(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  if (std::size_t end = text.find('\n'); end != std::string::npos) text = text.substr(0, end) + " (...)";
  return text.empty() ? "cannot be parsed" : text;
}

// ---------------------------------------------------------------------------

class GltfConverter {
 public:
  GltfConverter(const tinygltf::Model& model, const std::string& file_name) : model_(model), file_name_(file_name) {}

  void convert_meshes(SceneDescription& scene) {
    primitive_meshes_.resize(model_.meshes.size());
    for (std::size_t mi = 0; mi < model_.meshes.size(); ++mi) {
      const tinygltf::Mesh& mesh = model_.meshes[mi];
      for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        std::optional<MeshData> data = read_primitive(mi, pi, scene);
        if (!data) {
          primitive_meshes_[mi].push_back(-1);
          continue;
        }
        scene.meshes.push_back(std::move(*data));
        primitive_meshes_[mi].push_back(int32_t(scene.meshes.size() - 1));
      }
    }
  }

  void convert_nodes(SceneDescription& scene) {
    std::vector<int> roots;
    if (!model_.scenes.empty()) {
      const int chosen = model_.defaultScene >= 0 ? model_.defaultScene : 0;
      if (std::size_t(chosen) >= model_.scenes.size()) fail("/scene", "scene " + std::to_string(chosen) + " does not exist");
      roots = model_.scenes[std::size_t(chosen)].nodes;
    } else {
      std::vector<char> is_child(model_.nodes.size(), 0);
      for (const tinygltf::Node& node : model_.nodes)
        for (int child : node.children)
          if (child >= 0 && std::size_t(child) < model_.nodes.size()) is_child[std::size_t(child)] = 1;
      for (std::size_t i = 0; i < model_.nodes.size(); ++i)
        if (!is_child[i]) roots.push_back(int(i));
    }
    // Depth first in node order, without recursion (a deep hierarchy cannot overflow
    // the stack); a node reached twice means the graph is not a forest.
    struct Pending {
      int node;
      float parent[12];
    };
    std::vector<Pending> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.push_back({*it, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0}});
    std::vector<char> visited(model_.nodes.size(), 0);
    while (!stack.empty()) {
      const Pending pending = stack.back();
      stack.pop_back();
      const std::string where = "/nodes/" + std::to_string(pending.node);
      if (pending.node < 0 || std::size_t(pending.node) >= model_.nodes.size())
        fail(where, "the node does not exist");
      if (visited[std::size_t(pending.node)]) fail(where, "the node is reached twice (the node hierarchy is not a tree)");
      visited[std::size_t(pending.node)] = 1;
      const tinygltf::Node& node = model_.nodes[std::size_t(pending.node)];
      float local[12], world[12];
      local_transform(node, where, local);
      compose_affine(pending.parent, local, world);
      add_node_contents(node, where, world, scene);
      for (auto it = node.children.rbegin(); it != node.children.rend(); ++it) {
        Pending child{*it, {}};
        std::copy(world, world + 12, child.parent);
        stack.push_back(child);
      }
    }
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& problem) const {
    throw SceneFileError(SceneFileError::Kind::kParse, file_name_ + ": " + where + ": " + problem);
  }

  std::optional<MeshData> read_primitive(std::size_t mi, std::size_t pi, SceneDescription& scene) const {
    const tinygltf::Mesh& mesh = model_.meshes[mi];
    const tinygltf::Primitive& primitive = mesh.primitives[pi];
    const std::string where = "/meshes/" + std::to_string(mi) + "/primitives/" + std::to_string(pi);
    const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
    static const char* const kModeNames[] = {"points", "lines", "line loop", "line strip"};
    if (mode >= 0 && mode <= 3)
      fail(where, "mode " + std::to_string(mode) + " (" + kModeNames[mode] + ") is not supported (triangles only)");
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN)
      fail(where, "mode " + std::to_string(mode) + " is not a glTF primitive mode");

    MeshData data;
    data.name = mesh.name.empty() ? "mesh " + std::to_string(mi) : mesh.name;
    if (mesh.primitives.size() > 1) data.name += "/" + std::to_string(pi);
    const auto attribute = [&](const char* name) {
      auto it = primitive.attributes.find(name);
      return it == primitive.attributes.end() ? -1 : it->second;
    };
    const int position = attribute("POSITION");
    if (position < 0) fail(where, "the primitive has no POSITION attribute");
    data.positions = read_gltf_floats(model_, position, 3, file_name_, where + "/attributes/POSITION");
    const std::size_t vertex_count = data.positions.size() / 3;
    if (const int normal = attribute("NORMAL"); normal >= 0) {
      data.normals = read_gltf_floats(model_, normal, 3, file_name_, where + "/attributes/NORMAL");
      if (data.normals.size() != data.positions.size())
        fail(where + "/attributes/NORMAL", "has " + std::to_string(data.normals.size() / 3) + " elements for " +
                                               std::to_string(vertex_count) + " vertices");
    }
    if (const int texcoord = attribute("TEXCOORD_0"); texcoord >= 0) {
      data.texcoords = read_gltf_floats(model_, texcoord, 2, file_name_, where + "/attributes/TEXCOORD_0");
      if (data.texcoords.size() != 2 * vertex_count)
        fail(where + "/attributes/TEXCOORD_0", "has " + std::to_string(data.texcoords.size() / 2) + " elements for " +
                                                   std::to_string(vertex_count) + " vertices");
    }
    std::vector<uint32_t> corners;
    if (primitive.indices >= 0) {
      corners = read_gltf_indices(model_, primitive.indices, file_name_, where + "/indices");
      for (std::size_t k = 0; k < corners.size(); ++k)
        if (corners[k] >= vertex_count)
          fail(where + "/indices", "index " + std::to_string(k) + " = " + std::to_string(corners[k]) +
                                       " >= vertex count " + std::to_string(vertex_count));
    } else {
      corners.resize(vertex_count);
      for (std::size_t k = 0; k < vertex_count; ++k) corners[k] = uint32_t(k);
    }
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (corners.size() % 3 != 0)
        fail(where, std::to_string(corners.size()) + " indices do not make whole triangles");
      data.indices = std::move(corners);
    } else {
      // Strips alternate their winding so that every triangle faces the same way.
      for (std::size_t k = 2; k < corners.size(); ++k) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN) data.indices.insert(data.indices.end(), {corners[0], corners[k - 1], corners[k]});
        else if (k % 2 == 0) data.indices.insert(data.indices.end(), {corners[k - 2], corners[k - 1], corners[k]});
        else data.indices.insert(data.indices.end(), {corners[k - 1], corners[k - 2], corners[k]});
      }
    }
    if (primitive.material >= 0) {
      if (std::size_t(primitive.material) >= model_.materials.size())
        fail(where, "material " + std::to_string(primitive.material) + " does not exist");
      data.material = primitive.material;
    }
    if (!primitive.targets.empty()) scene.notes.push_back(file_name_ + ": " + where + ": morph targets are ignored");
    if (data.indices.empty() || vertex_count == 0) {
      scene.notes.push_back(file_name_ + ": " + where + ": the primitive has no triangles; skipped");
      return std::nullopt;
    }
    return data;
  }

  void local_transform(const tinygltf::Node& node, const std::string& where, float out[12]) const {
    if (!node.matrix.empty()) {
      if (node.matrix.size() != 16) fail(where + "/matrix", "expected 16 numbers");
      if (!affine_from_column_major(node.matrix.data(), out))
        fail(where + "/matrix", "the last row is not (0, 0, 0, 1) (projective transforms are not supported)");
      return;
    }
    double t[3] = {0, 0, 0}, q[4] = {0, 0, 0, 1}, s[3] = {1, 1, 1}, rotation[9];
    if (!node.translation.empty() && node.translation.size() != 3) fail(where + "/translation", "expected 3 numbers");
    if (!node.rotation.empty() && node.rotation.size() != 4) fail(where + "/rotation", "expected 4 numbers");
    if (!node.scale.empty() && node.scale.size() != 3) fail(where + "/scale", "expected 3 numbers");
    std::copy(node.translation.begin(), node.translation.end(), t);
    std::copy(node.rotation.begin(), node.rotation.end(), q);
    std::copy(node.scale.begin(), node.scale.end(), s);
    if (!rotation_from_quaternion(q, rotation)) fail(where + "/rotation", "the quaternion is zero or not finite");
    affine_from_trs(t, rotation, s, out);
  }

  void add_node_contents(const tinygltf::Node& node, const std::string& where, const float world[12],
                         SceneDescription& scene) {
    bool finite = true;
    for (int k = 0; k < 12; ++k) finite = finite && std::isfinite(world[k]);
    if (!finite) fail(where, "the composed transform is not finite");
    if (node.mesh >= 0) {
      if (std::size_t(node.mesh) >= model_.meshes.size()) fail(where, "mesh " + std::to_string(node.mesh) + " does not exist");
      if (node.skin >= 0) scene.notes.push_back(file_name_ + ": " + where + ": skinning is ignored (the bind pose is used)");
      if (affine_determinant(world) == 0.0) {
        scene.notes.push_back(file_name_ + ": " + where + ": the node's transform is singular; its mesh is skipped");
      } else {
        for (int32_t mesh : primitive_meshes_[std::size_t(node.mesh)]) {
          if (mesh < 0) continue;
          InstanceData instance;
          instance.mesh = uint32_t(mesh);
          std::copy(world, world + 12, instance.world_from_object);
          scene.instances.push_back(instance);
        }
      }
    }
    if (node.camera >= 0) add_camera(node.camera, where, world, scene);
    if (auto it = node.extensions.find("KHR_lights_punctual"); it != node.extensions.end()) {
      const tinygltf::Value& extension = it->second;
      if (!extension.IsObject() || !extension.Has("light") || !extension.Get("light").IsInt())
        fail(where + "/extensions/KHR_lights_punctual", "expected {\"light\": <index>}");
      add_light(extension.Get("light").GetNumberAsInt(), where, world, scene);
    }
  }

  // The node's -Z axis (glTF cameras and lights point along it), normalized; false
  // when the transform collapses it.
  static bool node_forward(const float world[12], float out[3]) {
    const float minus_z[3] = {0, 0, -1};
    transform_vector(world, minus_z, out);
    const double length = std::sqrt(double(out[0]) * out[0] + double(out[1]) * out[1] + double(out[2]) * out[2]);
    if (!(length > 0.0) || !std::isfinite(length)) return false;
    for (int i = 0; i < 3; ++i) out[i] = float(out[i] / length);
    return true;
  }

  void add_camera(int index, const std::string& where, const float world[12], SceneDescription& scene) {
    const std::string camera_where = "/cameras/" + std::to_string(index);
    if (std::size_t(index) >= model_.cameras.size()) fail(where, "camera " + std::to_string(index) + " does not exist");
    if (scene.has_camera) return;  // the first one wins
    const tinygltf::Camera& camera = model_.cameras[std::size_t(index)];
    if (camera.type != "perspective") {
      scene.notes.push_back(file_name_ + ": " + camera_where + ": " + camera.type + " cameras are not supported; skipped");
      return;
    }
    CameraParams c;
    float forward[3];
    if (!node_forward(world, forward)) fail(where, "the camera node's transform is singular");
    const float up[3] = {0, 1, 0};
    transform_vector(world, up, c.up);
    for (int i = 0; i < 3; ++i) {
      c.position[i] = world[4 * i + 3];
      c.look_at[i] = c.position[i] + forward[i];
    }
    c.vertical_fov_degrees = float(camera.perspective.yfov * 180.0 / std::numbers::pi);
    if (std::string problem = check_camera(c); !problem.empty()) fail(camera_where, problem);
    scene.camera = c;
    scene.has_camera = true;
    const double aspect = camera.perspective.aspectRatio;
    if (aspect > 0.0 && std::isfinite(aspect))
      scene.render.height = int(std::clamp(std::lround(scene.render.width / aspect), 1L, 65536L));
  }

  void add_light(int index, const std::string& where, const float world[12], SceneDescription& scene) {
    const std::string light_where = "/extensions/KHR_lights_punctual/lights/" + std::to_string(index);
    if (index < 0 || std::size_t(index) >= model_.lights.size())
      fail(where + "/extensions/KHR_lights_punctual", "light " + std::to_string(index) + " does not exist");
    const tinygltf::Light& gl = model_.lights[std::size_t(index)];
    LightParams light;
    if (gl.type == "point") light.type = LightType::kOmni;
    else if (gl.type == "spot") light.type = LightType::kSpot;
    else if (gl.type == "directional") light.type = LightType::kParallel;
    else fail(light_where, "light type \"" + gl.type + "\" is not supported (point, spot, directional)");
    if (!gl.color.empty() && gl.color.size() != 3) fail(light_where + "/color", "expected 3 numbers");
    for (std::size_t i = 0; i < gl.color.size(); ++i) light.color[i] = float(gl.color[i]);
    const float luminance = rec709_luminance(light.color);
    if (!(luminance > 0.0f) && std::isfinite(luminance)) {
      scene.notes.push_back(file_name_ + ": " + light_where + ": the light's colour is black; skipped");
      return;
    }
    light.intensity = float(gl.intensity * luminance);  // coray's intensity is the luminous one
    for (int i = 0; i < 3; ++i) light.position[i] = world[4 * i + 3];
    if (!node_forward(world, light.direction)) {
      if (light.type != LightType::kOmni) fail(where, "the light node's transform is singular");
      light.direction[0] = light.direction[1] = 0.0f;  // unused by omni lights
      light.direction[2] = -1.0f;
    }
    if (light.type == LightType::kSpot) {
      light.inner_angle = float(gl.spot.innerConeAngle);
      light.outer_angle = float(gl.spot.outerConeAngle);
    }
    if (gl.range > 0.0)
      scene.notes.push_back(file_name_ + ": " + light_where + ": range is ignored (the light falls off with 1/r^2 forever)");
    if (std::string problem = check_light(light); !problem.empty()) fail(light_where, problem);
    scene.lights.push_back(light);
  }

  const tinygltf::Model& model_;
  const std::string& file_name_;
  std::vector<std::vector<int32_t>> primitive_meshes_;  // per glTF mesh, per primitive: index in scene.meshes or -1
};

}  // namespace

SceneDescription parse_scene_gltf(const uint8_t* data, std::size_t size, const std::string& file_name,
                                  const std::string& folder) {
  if (size > std::size_t(UINT32_MAX))
    throw SceneFileError(SceneFileError::Kind::kParse, file_name + ": larger than 4 GiB");
  const bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  // tinygltf parses JSON recursively: its nesting is bounded before it sees the text.
  const uint32_t max_depth = current_read_limits().max_json_depth;
  const std::string_view json = gltf_json_text(data, size, binary);
  if (const std::size_t at = json_depth_exceeded_at(json, max_depth); at != std::string_view::npos)
    throw SceneFileError(SceneFileError::Kind::kParse,
                         file_name + (binary ? ": JSON chunk" : "") + ":" + json_line_column(json, at) +
                             ": nesting deeper than " + std::to_string(max_depth) +
                             " levels (the limit max_json_depth, device config)");
  LoadState state;
  state.folder = folder.empty() ? "." : folder;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keep_image_bytes, &state);
  loader.SetFsCallbacks({&file_exists, &expand_file_path, &read_whole_file, &write_whole_file, &state});
  tinygltf::Model model;
  std::string error, warning;
  bool ok = false;
  try {
    ok = binary ? loader.LoadBinaryFromMemory(&model, &error, &warning, data, unsigned(size), state.folder)
                : loader.LoadASCIIFromString(&model, &error, &warning, reinterpret_cast<const char*>(data),
                                             unsigned(size), state.folder);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    throw SceneFileError(SceneFileError::Kind::kParse, file_name + ": " + e.what());
  }
  if (!ok) {
    if (!state.read_error.empty())
      throw SceneFileError(SceneFileError::Kind::kIo, state.read_error + " (named by " + file_name + ")");
    if (!state.missing_file.empty())
      throw SceneFileError(SceneFileError::Kind::kIo, state.missing_file + ": cannot open buffer file (named by " +
                                                          file_name + "): no such file");
    throw SceneFileError(SceneFileError::Kind::kParse, file_name + ": " + first_line(error));
  }

  SceneDescription scene;
  convert_gltf_materials(model, state.embedded_images, file_name, folder, scene);
  GltfConverter converter(model, file_name);
  converter.convert_meshes(scene);
  converter.convert_nodes(scene);
  validate_scene_description(scene, file_name);
  return scene;
}

SceneDescription load_scene_gltf(const std::string& path) {
  const std::vector<uint8_t> bytes = read_file_bytes(path, "glTF file");
  return parse_scene_gltf(bytes.data(), bytes.size(), path, folder_of(path));
}

}  // namespace coray
