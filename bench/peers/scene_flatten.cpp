// scene_flatten SCENE OUT.json — a coray scene file, read by the library's own loader
// (src/io: JSON, glTF, OBJ), written as one flat world-space description for the peer
// renderers of bench/peers/ (POV-Ray, Cycles), so that their scenes come from exactly
// the geometry, materials, lights and camera coray renders, not from a second parser.
//
//   meshes     one per placed instance: world-space positions, shading normals (the
//              inverse transpose applied; empty: flat), texture coordinates with the
//              material's uv_scale/uv_offset applied (v = 0 at the image's top row,
//              as in coray), triangle indices, the material's index
//   materials  type (phong, mirror, dielectric, tabulated), diffuse, specular,
//              exponent, ior, transmission, opacity, emission; a diffuse texture is
//              baked with the material's diffuse colour into OUT_tex<k>.png (sRGB, 8
//              bits), so that a peer multiplies nothing: its colour is the texture
//   lights     type, position, unit direction, colour normalized to luminance 1 (as
//              coray's kernels use it), intensity (cd; parallel: lux), cone half
//              angles in degrees, exponent, edges, radius, samples
//   camera, render (size, depth, ambient, background), and the loader's notes
//
// Units are coray's: metres, candela, cd/m^2. Exit status 1 on a load error.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "io/scene_description.h"
#include "texture/mip_pyramid.h"

namespace {

using nlohmann::json;
using coray::SceneDescription;

json vec3(const float v[3]) { return json::array({v[0], v[1], v[2]}); }

void normalize3(float v[3]) {
  const float len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (len > 0)
    for (int i = 0; i < 3; ++i) v[i] /= len;
}

float srgb_encode(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

// The texture times the material's diffuse colour, sRGB-encoded 8-bit: what coray's
// shading multiplies, so a peer needs only an image texture.
void bake_texture(const coray::TextureData& texture, const float diffuse[3], const std::string& path) {
  const coray::ImageRGBA& image = texture.image;
  const bool decode = image.integer_encoded && texture.encoding == coray::TextureEncoding::kSrgb;
  std::vector<uint8_t> rgba8(std::size_t(image.width) * image.height * 4);
  for (std::size_t i = 0; i < std::size_t(image.width) * image.height; ++i) {
    for (int c = 0; c < 3; ++c) {
      float v = image.rgba[i * 4 + c];
      if (decode) v = coray::srgb_to_linear(v);
      rgba8[i * 4 + c] = uint8_t(std::lround(srgb_encode(v * diffuse[c]) * 255.0f));
    }
    rgba8[i * 4 + 3] = 255;
  }
  coray::write_png(path, rgba8.data(), image.width, image.height);
}

json materials_json(const SceneDescription& scene, const std::string& out_stem, json& notes) {
  static const char* kTypes[] = {"phong", "mirror", "dielectric", "tabulated"};
  json list = json::array();
  const std::size_t count = scene.materials.size();
  for (std::size_t i = 0; i <= count; ++i) {
    // The extra last entry is the loader's default material, for meshes without one.
    const coray::MaterialParams m = i < count ? scene.materials[i] : coray::MaterialParams{};
    json j;
    j["name"] = i < count ? scene.material_names[i] : std::string("default");
    j["type"] = kTypes[uint32_t(m.type)];
    j["diffuse"] = vec3(m.diffuse);
    j["specular"] = vec3(m.specular);
    j["exponent"] = m.exponent;
    j["ior"] = m.ior;
    j["transmission"] = vec3(m.transmission);
    j["opacity"] = m.opacity;
    j["emission"] = vec3(m.emission);
    if (m.type == coray::MaterialType::kTabulated) {
      // Peers have no tabulated BRDFs: they get a Lambert of the table's albedo at
      // normal incidence (what coray's ambient term uses).
      coray::MaterialParams finalized = m;
      coray::finalize_material(finalized);
      const float none[3] = {0.0f, 0.0f, 0.0f};
      j["diffuse"] = vec3(finalized.brdf_albedo);
      j["specular"] = vec3(none);
      notes.push_back("material " + j["name"].get<std::string>() + ": tabulated BRDF exported as Lambert");
    }
    if (m.opacity < 1.0f || m.texture_alpha_is_opacity)
      notes.push_back("material " + j["name"].get<std::string>() + ": opacity not exported (opaque)");
    j["texture"] = nullptr;
    if (m.diffuse_texture >= 0) {
      const coray::TextureData& texture = scene.textures[std::size_t(m.diffuse_texture)];
      const std::string path = out_stem + "_tex" + std::to_string(i) + ".png";
      bake_texture(texture, m.diffuse, path);
      j["texture"] = std::filesystem::absolute(path).string();
      j["texture_wrap"] = {texture.wrap_u == coray::WrapMode::kRepeat ? "repeat" : "clamp",
                           texture.wrap_v == coray::WrapMode::kRepeat ? "repeat" : "clamp"};
      j["diffuse"] = {1.0, 1.0, 1.0};  // baked into the image
    }
    list.push_back(j);
  }
  return list;
}

// One mesh per instance, in world space.
json meshes_json(const SceneDescription& scene, std::size_t& triangles) {
  json list = json::array();
  triangles = 0;
  for (const coray::InstanceData& inst : scene.instances) {
    const coray::MeshData& mesh = scene.meshes[inst.mesh];
    const int32_t material_index = inst.material >= 0 ? inst.material : mesh.material;
    const std::size_t material = material_index >= 0 ? std::size_t(material_index) : scene.materials.size();
    const float* a = inst.world_from_object;  // row-major 3x4
    // Normals: the inverse transpose of the linear part (cofactors; the determinant's
    // scale drops out when they are normalized, its sign flips the winding).
    const double c[9] = {a[5] * a[10] - a[6] * a[9], a[6] * a[8] - a[4] * a[10], a[4] * a[9] - a[5] * a[8],
                         a[2] * a[9] - a[1] * a[10], a[0] * a[10] - a[2] * a[8], a[1] * a[8] - a[0] * a[9],
                         a[1] * a[6] - a[2] * a[5], a[2] * a[4] - a[0] * a[6], a[0] * a[5] - a[1] * a[4]};
    const double det = a[0] * c[0] + a[1] * c[1] + a[2] * c[2];
    std::vector<float> positions(mesh.positions.size()), normals(mesh.normals.size());
    for (std::size_t v = 0; v + 2 < mesh.positions.size(); v += 3) {
      const float* p = &mesh.positions[v];
      for (int r = 0; r < 3; ++r)
        positions[v + r] = a[4 * r] * p[0] + a[4 * r + 1] * p[1] + a[4 * r + 2] * p[2] + a[4 * r + 3];
    }
    for (std::size_t v = 0; v + 2 < mesh.normals.size(); v += 3) {
      const float* n = &mesh.normals[v];
      float out[3];
      for (int r = 0; r < 3; ++r) out[r] = float(c[3 * r] * n[0] + c[3 * r + 1] * n[1] + c[3 * r + 2] * n[2]);
      if (det < 0)
        for (float& x : out) x = -x;
      normalize3(out);
      std::copy(out, out + 3, normals.begin() + std::ptrdiff_t(v));
    }
    std::vector<float> texcoords(mesh.texcoords.size());
    const coray::MaterialParams m = material < scene.materials.size() ? scene.materials[material] : coray::MaterialParams{};
    for (std::size_t t = 0; t + 1 < mesh.texcoords.size(); t += 2) {
      texcoords[t] = mesh.texcoords[t] * m.uv_scale[0] + m.uv_offset[0];
      texcoords[t + 1] = mesh.texcoords[t + 1] * m.uv_scale[1] + m.uv_offset[1];
    }
    std::vector<uint32_t> indices = mesh.indices;
    if (det < 0)
      for (std::size_t t = 0; t + 2 < indices.size(); t += 3) std::swap(indices[t + 1], indices[t + 2]);
    triangles += indices.size() / 3;
    list.push_back({{"name", mesh.name},
                    {"material", material},
                    {"positions", positions},
                    {"normals", normals},
                    {"texcoords", texcoords},
                    {"indices", indices}});
  }
  return list;
}

json lights_json(const SceneDescription& scene) {
  json list = json::array();
  for (const coray::LightParams& source : scene.lights) {
    coray::LightParams l = source;
    normalize3(l.direction);
    const float y = coray::rec709_luminance(l.color);
    if (y > 0)
      for (float& c : l.color) c /= y;
    list.push_back({{"type", coray::light_type_name(l.type)},
                    {"position", vec3(l.position)},
                    {"direction", vec3(l.direction)},
                    {"color", vec3(l.color)},
                    {"intensity", l.intensity},
                    {"inner_angle_deg", l.inner_angle * 180.0 / 3.14159265358979},
                    {"outer_angle_deg", l.outer_angle * 180.0 / 3.14159265358979},
                    {"exponent", l.exponent},
                    {"edge_u", vec3(l.edge_u)},
                    {"edge_v", vec3(l.edge_v)},
                    {"radius", l.radius},
                    {"samples", l.samples}});
  }
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: scene_flatten SCENE OUT.json\n");
    return 2;
  }
  const std::string out = argv[2];
  try {
    const SceneDescription scene = coray::load_scene_file(argv[1]);
    json notes = json::array();
    for (const std::string& note : scene.notes) notes.push_back(note);
    if (scene.has_environment) notes.push_back("environment not exported");
    std::filesystem::path stem(out);
    stem.replace_extension();
    json flat;
    flat["format"] = "coray-flat-scene";
    flat["source"] = std::filesystem::absolute(argv[1]).string();
    const coray::CameraParams& cam = scene.camera;
    flat["camera"] = {{"position", vec3(cam.position)},
                      {"look_at", vec3(cam.look_at)},
                      {"up", vec3(cam.up)},
                      {"fov", cam.vertical_fov_degrees}};
    if (cam.type != coray::CameraType::kPinhole) notes.push_back("thin-lens camera exported as a pinhole");
    const coray::RenderParams& r = scene.render;
    flat["render"] = {{"width", r.width},
                      {"height", r.height},
                      {"max_depth", r.max_depth},
                      {"ambient", vec3(r.ambient)},
                      {"background", vec3(r.background)}};
    flat["materials"] = materials_json(scene, stem.string(), notes);
    std::size_t triangles = 0;
    flat["meshes"] = meshes_json(scene, triangles);
    flat["triangles"] = triangles;
    flat["lights"] = lights_json(scene);
    flat["notes"] = notes;
    std::ofstream file(out);
    file << flat.dump();
    if (!file) {
      std::fprintf(stderr, "scene_flatten: cannot write %s\n", out.c_str());
      return 1;
    }
    std::printf("%s: %zu meshes, %zu triangles, %zu materials, %zu lights -> %s\n", argv[1],
                scene.instances.size(), triangles, scene.materials.size(), scene.lights.size(), out.c_str());
    for (const auto& note : notes) std::printf("  note: %s\n", note.get<std::string>().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene_flatten: %s\n", e.what());
    return 1;
  }
  return 0;
}
