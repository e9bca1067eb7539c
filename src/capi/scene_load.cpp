// coray_scene_load: a SceneDescription (io/scene_description.h) turned into coray
// objects: committed geometries, textures, materials, instances, lights, a committed
// scene, and a camera (the file's, or one framing the scene).
//
// No handle exists until everything is built: the objects are held by shared_ptr
// only, so on any error they all go away with the stack, and the caller sees no
// object and untouched outputs. Only the scene and the camera get handles, last.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "capi/api_call.h"
#include "capi/camera.h"
#include "capi/desc_convert.h"
#include "capi/scene.h"
#include "image/file_read.h"
#include "io/scene_description.h"

using namespace coray;

namespace {

// Runs body; an invalid-argument failure (a value the loader let through) becomes a
// parse error of the file naming the element.
template <class Body>
void as_parse_error(const std::string& element, Body&& body) {
  try {
    body();
  } catch (const ApiFailure& failure) {
    if (failure.status != CORAY_ERROR_INVALID_ARGUMENT) throw;
    fail(CORAY_ERROR_PARSE, "%s: %s", element.c_str(), failure.message.c_str());
  }
}

std::string element_name(const std::string& path, const char* kind, std::size_t index, const std::string& name) {
  std::string s = path + ": " + kind + " " + std::to_string(index);
  if (!name.empty()) s += " ('" + name + "')";
  return s;
}

template <class T>
const std::shared_ptr<T>& pick(const std::vector<std::shared_ptr<T>>& items, int64_t index, const std::string& element,
                               const char* what) {
  if (index < 0 || std::size_t(index) >= items.size())
    fail(CORAY_ERROR_PARSE, "%s: %s index %lld is out of range (%zu defined)", element.c_str(), what,
         static_cast<long long>(index), items.size());
  return items[std::size_t(index)];
}

struct Loaded {
  std::shared_ptr<Scene> scene;
  std::vector<std::shared_ptr<Texture>> textures;
  std::vector<std::shared_ptr<Material>> materials;
  std::vector<std::shared_ptr<Geometry>> geometries;
};

void make_textures(Loaded& out, const std::shared_ptr<Device>& device, const SceneDescription& desc,
                   const std::string& path) {
  for (std::size_t i = 0; i < desc.textures.size(); ++i) {
    const TextureData& data = desc.textures[i];
    MipPyramid pyramid;
    try {
      device->arena().execute([&] { pyramid = MipPyramid::build(data.image, data.encoding); });
    } catch (const std::invalid_argument& e) {
      fail(CORAY_ERROR_PARSE, "%s: %s", element_name(path, "texture", i, data.name).c_str(), e.what());
    }
    auto texture = std::make_shared<Texture>(device, std::move(pyramid));
    texture->set_wrap(data.wrap_u, data.wrap_v);
    out.textures.push_back(std::move(texture));
  }
}

void make_materials(Loaded& out, const std::shared_ptr<Device>& device, const SceneDescription& desc,
                    const std::string& path) {
  for (std::size_t i = 0; i < desc.materials.size(); ++i) {
    const std::string element =
        element_name(path, "material", i, i < desc.material_names.size() ? desc.material_names[i] : "");
    MaterialParams params = desc.materials[i];
    const std::string problem = check_material(params, int64_t(out.textures.size()));
    if (!problem.empty()) fail(CORAY_ERROR_PARSE, "%s: %s", element.c_str(), problem.c_str());
    std::shared_ptr<Texture> texture;
    if (params.diffuse_texture >= 0) texture = pick(out.textures, params.diffuse_texture, element, "texture");
    params.diffuse_texture = texture ? 0 : -1;  // the Material convention
    auto material = std::make_shared<Material>(device, params.brdf);
    material->set(params, std::move(texture), nullptr);
    out.materials.push_back(std::move(material));
  }
}

void make_geometries(Loaded& out, const std::shared_ptr<Device>& device, const SceneDescription& desc,
                     const std::string& path) {
  for (std::size_t i = 0; i < desc.meshes.size(); ++i) {
    const MeshData& mesh = desc.meshes[i];
    const std::string element = element_name(path, "mesh", i, mesh.name);
    auto geometry = std::make_shared<Geometry>(device, device->next_geometry_id());
    as_parse_error(element, [&] {
      if (mesh.positions.size() % 3 || mesh.indices.size() % 3 || mesh.normals.size() % 3 || mesh.texcoords.size() % 2)
        fail(CORAY_ERROR_INVALID_ARGUMENT, "a buffer's length is not a whole number of elements");
      geometry->set_vertices(mesh.positions.data(), mesh.positions.size() / 3, 0, CORAY_BUFFER_COPY);
      geometry->set_indices(mesh.indices.data(), mesh.indices.size() / 3, 0, CORAY_BUFFER_COPY);
      if (!mesh.normals.empty())
        geometry->set_normals(mesh.normals.data(), mesh.normals.size() / 3, 0, CORAY_BUFFER_COPY);
      if (!mesh.texcoords.empty())
        geometry->set_texcoords(mesh.texcoords.data(), mesh.texcoords.size() / 2, 0, CORAY_BUFFER_COPY);
      geometry->set_build_quality(mesh.build_quality);
      geometry->commit();
    });
    if (mesh.material >= 0) geometry->set_material(pick(out.materials, mesh.material, element, "material"));
    out.geometries.push_back(std::move(geometry));
  }
}

void make_scene(Loaded& out, const std::shared_ptr<Device>& device, const SceneDescription& desc,
                const std::string& path) {
  out.scene = std::make_shared<Scene>(device);
  out.scene->set_build_quality(desc.build_quality);
  for (std::size_t i = 0; i < desc.instances.size(); ++i) {
    const InstanceData& data = desc.instances[i];
    const std::string element = element_name(path, "instance", i, "");
    auto instance = std::make_shared<Instance>(device, pick(out.geometries, data.mesh, element, "mesh"));
    as_parse_error(element, [&] { instance->set_transform(data.world_from_object); });
    if (data.material >= 0) instance->set_material(pick(out.materials, data.material, element, "material"));
    out.scene->attach(std::move(instance));
  }
  for (std::size_t i = 0; i < desc.lights.size(); ++i) {
    const std::string problem = check_light(desc.lights[i]);
    if (!problem.empty())
      fail(CORAY_ERROR_PARSE, "%s: %s", element_name(path, "light", i, "").c_str(), problem.c_str());
    out.scene->attach_light(std::make_shared<Light>(device, desc.lights[i]));
  }
  if (desc.has_environment && desc.environment.sky) {
    out.scene->set_environment(desc.environment.sky);
  } else if (desc.has_environment) {
    const EnvironmentData& env = desc.environment;
    EnvironmentParams params;
    params.scale = env.scale;
    params.samples = env.samples;
    environment_rotation(env.up, env.rotation_degrees, params.world_from_env);
    const std::string element = path + ": environment";
    try {
      out.scene->set_environment(std::make_shared<const EnvironmentLight>(
          env.texture.image.width, env.texture.image.height, env.texture.image.rgba.data(), params));
    } catch (const std::invalid_argument& e) {
      fail(CORAY_ERROR_PARSE, "%s: %s", element.c_str(), e.what());
    }
  }
  out.scene->commit();
}

// A camera on +z of the bounds' centre, looking at it, at the distance where the
// bounding sphere just fits the narrower of the two fields of view (45 degrees
// vertically, the horizontal one from the image's aspect ratio).
CameraParams framing_camera(const CoraySceneInfo& info, const RenderParams& render) {
  CameraParams camera;
  double centre[3], radius2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    centre[a] = 0.5 * (double(info.bounds_lo[a]) + info.bounds_hi[a]);
    const double half = 0.5 * (double(info.bounds_hi[a]) - info.bounds_lo[a]);
    radius2 += half * half;
  }
  double radius = std::sqrt(radius2);
  if (!(radius > 0.0) || !std::isfinite(radius)) radius = 1.0;  // empty scene or a point
  const double half_vertical = 0.5 * double(camera.vertical_fov_degrees) * M_PI / 180.0;
  const double aspect = render.height > 0 ? double(render.width) / render.height : 1.0;
  const double half_horizontal = std::atan(std::tan(half_vertical) * aspect);
  const double distance = radius / std::sin(std::min(half_vertical, half_horizontal));
  for (int a = 0; a < 3; ++a) {
    camera.look_at[a] = float(centre[a]);
    camera.position[a] = float(centre[a] + (a == 2 ? distance : 0.0));
  }
  camera.up[0] = 0.0f, camera.up[1] = 1.0f, camera.up[2] = 0.0f;
  return camera;
}

}  // namespace

extern "C" CORAY_API CorayStatus coray_scene_load(CorayDevice device, const char* path, CorayScene* out_scene,
                                                  CorayCamera* out_camera, CorayRenderSettings* settings,
                                                  CorayTonemapDesc* tonemap) {
  return api_call("coray_scene_load", [&](CallContext& call) {
    call.get<Device>(device, "device");
    require_pointer(path, "path");
    require_pointer(out_scene, "out_scene");
    if (settings) require_struct_size(settings->struct_size, "settings", "CorayRenderSettings", sizeof(CorayRenderSettings));
    if (tonemap) require_struct_size(tonemap->struct_size, "tonemap", "CorayTonemapDesc", sizeof(CorayTonemapDesc));
    std::shared_ptr<Device> owner = call.get_shared<Device>(device, "device");

    const ReadLimitsScope limits(owner->read_limits());  // every file this load reads
    SceneDescription desc;
    try {
      desc = load_scene_file(path);
    } catch (const SceneFileError& e) {
      fail(e.kind() == SceneFileError::Kind::kIo ? CORAY_ERROR_IO : CORAY_ERROR_PARSE, "%s", e.what());
    }
    if (owner->verbose() >= 1)
      for (const std::string& note : desc.notes) std::fprintf(stderr, "coray: note: %s\n", note.c_str());
    Loaded loaded;
    make_textures(loaded, owner, desc, path);
    make_materials(loaded, owner, desc, path);
    make_geometries(loaded, owner, desc, path);
    make_scene(loaded, owner, desc, path);

    CameraParams camera = desc.camera;
    if (!desc.has_camera) {
      CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
      loaded.scene->fill_info(info);
      camera = framing_camera(info, desc.render);
    }
    const std::string problem = check_camera(camera);
    if (!problem.empty() && !desc.has_camera) {
      CoraySceneInfo info = CORAY_SCENE_INFO_INIT;
      loaded.scene->fill_info(info);
      fail(CORAY_ERROR_PARSE,
           "%s: the file has no camera, and none can frame the scene: its bounds [%g, %g, %g] .. [%g, %g, %g] are too "
           "large or too far from the origin for float coordinates (%s); add a camera",
           path, double(info.bounds_lo[0]), double(info.bounds_lo[1]), double(info.bounds_lo[2]),
           double(info.bounds_hi[0]), double(info.bounds_hi[1]), double(info.bounds_hi[2]), problem.c_str());
    }
    if (!problem.empty()) fail(CORAY_ERROR_PARSE, "%s: camera: %s", path, problem.c_str());
    auto camera_object = std::make_shared<Camera>(owner, camera);

    // Handles last; if the second cannot be made, the first is given back.
    void* scene_handle = handle_create(loaded.scene);
    void* camera_handle = nullptr;
    if (out_camera) {
      try {
        camera_handle = handle_create(std::move(camera_object));
      } catch (...) {
        handle_release(scene_handle);
        throw;
      }
    }
    *out_scene = static_cast<CorayScene>(scene_handle);
    if (out_camera) *out_camera = static_cast<CorayCamera>(camera_handle);
    if (settings) render_settings_from_params(desc.render, settings);
    if (tonemap) tonemap_desc_from_settings(desc.tonemap, tonemap);
  });
}
