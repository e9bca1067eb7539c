// SceneDescription: everything a scene file says, as plain data, before any coray
// object exists. The loaders (scene_json.h, scene_gltf.h, scene_obj.h) fill it; the
// C API's coray_scene_load() turns it into geometries, materials, textures, lights,
// instances, a committed scene and a camera. A loader either returns a complete,
// validated description or throws SceneFileError: nothing half-made ever escapes.
#pragma once
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "accel/bsp_builder_sah.h"
#include "image/image_read.h"
#include "image/tonemap.h"
#include "light/environment.h"
#include "light/lights.h"
#include "material/material.h"
#include "render/render_params.h"
#include "texture/mip_pyramid.h"

namespace coray {

struct MeshData {
  std::string name;
  std::vector<float> positions;   // 3 per vertex, object space
  std::vector<float> normals;     // empty, or 3 per vertex (shading normals)
  std::vector<float> texcoords;   // empty, or 2 per vertex (u, v; v = 0 at the image's top row)
  std::vector<uint32_t> indices;  // 3 per triangle, each < vertex count
  int32_t material = -1;          // index into SceneDescription::materials, -1: default
  BuildQuality build_quality = BuildQuality::kMedium;  // of the mesh's kd-tree
};

struct TextureData {
  std::string name;               // the file's path as written in the scene (for messages)
  ImageRGBA image;                // read at load time (read_image)
  TextureEncoding encoding = TextureEncoding::kSrgb;
  WrapMode wrap_u = WrapMode::kRepeat, wrap_v = WrapMode::kRepeat;
};

struct InstanceData {
  uint32_t mesh = 0;              // index into SceneDescription::meshes
  float world_from_object[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};  // row-major 3x4
  int32_t material = -1;          // overrides the mesh's material when >= 0
};

// An HDR panorama around the scene (the JSON "environment" key).
struct EnvironmentData {
  TextureData texture;            // linear (EXR, HDR): the panorama
  float scale = 1.0f;
  float rotation_degrees = 0.0f;
  float up[3] = {0.0f, 1.0f, 0.0f};
  uint32_t samples = 16;
  // A ready environment (a daylight sky, already oriented): used instead of texture,
  // scale, rotation and up when set.
  std::shared_ptr<const EnvironmentLight> sky;
};

struct SceneDescription {
  std::vector<MeshData> meshes;
  std::vector<std::string> material_names;  // parallel to materials
  std::vector<MaterialParams> materials;
  std::vector<TextureData> textures;
  std::vector<InstanceData> instances;
  std::vector<LightParams> lights;
  bool has_environment = false;
  EnvironmentData environment;
  bool has_camera = false;
  CameraParams camera;
  RenderParams render;
  TonemapSettings tonemap;                  // the file's tone mapping for PNG output
  BuildQuality build_quality = BuildQuality::kMedium;  // of the scene's top-level tree
  // Remarks that did not stop the load, one sentence each, naming the file: an
  // optional mesh file that is missing and was skipped, a feature approximated
  // ("mirrored repeat wraps as repeat"). Callers may print them; nothing depends on them.
  std::vector<std::string> notes;
};

// What went wrong while loading: kIo (a file cannot be opened or read) or kParse (the
// bytes are not a valid scene: syntax, a bad value, a dangling reference). The message
// names the file, the position where there is one ("scene.json:12:7" or a JSON
// pointer "/materials/2/diffuse/0"), and the problem.
class SceneFileError : public std::runtime_error {
 public:
  enum class Kind { kIo, kParse };
  SceneFileError(Kind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

// Loads a scene file, choosing the loader by extension (case-insensitive): .json
// (coray's format, docs/scene_format.md), .gltf/.glb (glTF 2.0), .obj (OBJ + MTL).
// Relative paths inside the file resolve against the file's folder. Throws
// SceneFileError (unknown extension: kParse naming it).
SceneDescription load_scene_file(const std::string& path);

}  // namespace coray
