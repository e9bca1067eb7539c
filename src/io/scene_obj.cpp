#include "io/scene_obj.h"

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <regex>
#include <sstream>
#include <unordered_map>

#include <tiny_obj_loader.h>

#include "image/file_read.h"
#include "io/scene_path.h"
#include "io/scene_validate.h"
#include "io/texture_file.h"

namespace coray {
namespace {

[[noreturn]] void fail_obj(const std::string& message) {
  throw SceneFileError(SceneFileError::Kind::kParse, message);
}

// Reads the .mtl files that `mtllib` names, relative to the OBJ's folder, and
// remembers which folder each material came from (texture paths are relative to
// the .mtl). A file that cannot be read is remembered and reported as kIo after parsing.
class MtlFileReader : public tinyobj::MaterialReader {
 public:
  MtlFileReader(std::string folder, bool read_files) : folder_(std::move(folder)), read_files_(read_files) {}

  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* material_map, std::string* warn, std::string* err) override {
    if (!read_files_) return true;
    const std::string path = resolve_scene_path(folder_, name);
    std::string text;
    try {
      text = read_file_text(path, "material library");  // regular files only, within max_file_bytes
    } catch (const SceneFileError& e) {
      if (unreadable_.empty()) unreadable_ = e.what();
      return false;
    }
    std::istringstream in(text);
    tinyobj::LoadMtl(material_map, materials, &in, warn, err);
    material_folders_.resize(materials->size(), folder_of(path));
    return true;
  }

  // The message of the first material library that could not be read ("" if none).
  const std::string& unreadable() const { return unreadable_; }
  std::string material_folder(std::size_t material) const {
    return material < material_folders_.size() ? material_folders_[material] : folder_;
  }

 private:
  std::string folder_;
  bool read_files_;
  std::string unreadable_;
  std::vector<std::string> material_folders_;
};

struct ParsedObj {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warnings;
};

// tinyobjloader's "... (line 12.)" becomes "<path>:12: ..."; original_line maps the
// line numbers of the text it parsed back to the file's (empty: the same).
std::string obj_located_message(const std::string& path, std::string message, const std::vector<int>& original_line) {
  while (!message.empty() && (message.back() == '\n' || message.back() == '\r')) message.pop_back();
  const std::size_t first_line_end = message.find('\n');
  if (first_line_end != std::string::npos) message.resize(first_line_end);
  static const std::regex line_number("line:? ([0-9]+)");
  std::smatch match;
  if (std::regex_search(message, match, line_number)) {
    long line = std::strtol(match[1].str().c_str(), nullptr, 10);
    if (line >= 1 && std::size_t(line) <= original_line.size()) line = original_line[std::size_t(line) - 1];
    return path + ":" + std::to_string(line) + ": " + message;
  }
  return path + ": " + message;
}

// The OBJ text as tinyobjloader gets it, and for each of its lines the file's line.
struct PreparedObj {
  std::string text;
  std::vector<int> original_line;  // empty: the file's text, unchanged
};

// Checks the file's text before tinyobjloader parses it, and splits large polygons:
// - tinyobjloader reads a bad number ("nan", "1x5") as 0 and wraps a face index that
//   does not fit an int; so every number of the vertex and face lines is checked, and
//   the line with a bad one is named;
// - its triangulation of a face of more than 4 corners is quadratic in the corners
//   (and it counts a face's corners in a byte when it does not triangulate), so such a
//   face becomes its fan of triangles here, one "f" line each: (0, k, k + 1), O(n).
//   Quads stay (tinyobjloader splits them along the shorter diagonal). A face of more
//   than max_polygon_vertices corners is refused.
PreparedObj prepare_obj_text(const std::string& path, std::string text) {
  const uint64_t max_corners = current_read_limits().max_polygon_vertices;
  const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  PreparedObj prepared;
  bool rewritten = false;
  std::size_t line_start = 0;
  for (int line = 1; line_start < text.size(); ++line) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string::npos) line_end = text.size();
    const std::string_view whole(text.data() + line_start, line_end - line_start);
    std::string_view rest = whole;
    line_start = line_end + 1;
    const auto keep_line = [&] {
      if (!rewritten) return;
      prepared.text.append(whole);
      prepared.text += '\n';
      prepared.original_line.push_back(line);
    };
    if (const std::size_t hash = rest.find('#'); hash != std::string_view::npos) rest = rest.substr(0, hash);
    std::vector<std::string_view> tokens;
    for (std::size_t i = 0; i < rest.size();) {
      while (i < rest.size() && is_space(rest[i])) ++i;
      const std::size_t start = i;
      while (i < rest.size() && !is_space(rest[i])) ++i;
      if (i > start) tokens.push_back(rest.substr(start, i - start));
    }
    if (tokens.empty()) {
      keep_line();
      continue;
    }
    const std::string_view keyword = tokens[0];
    const auto where = [&] { return path + ":" + std::to_string(line) + ": " + std::string(keyword) + ": "; };
    if (keyword == "v" || keyword == "vn" || keyword == "vt") {
      const std::size_t needed = keyword == "vt" ? 1 : 3;
      if (tokens.size() - 1 < needed)
        fail_obj(where() + std::to_string(tokens.size() - 1) + " numbers, expected at least " + std::to_string(needed));
      for (std::size_t t = 1; t < tokens.size(); ++t) {
        double value = 0.0;
        const auto [end, error] = std::from_chars(tokens[t].data(), tokens[t].data() + tokens[t].size(), value);
        if (error != std::errc() || end != tokens[t].data() + tokens[t].size())
          fail_obj(where() + "'" + std::string(tokens[t]) + "' is not a number");
        if (!std::isfinite(value) || !std::isfinite(float(value)))
          fail_obj(where() + "'" + std::string(tokens[t]) + "' is not a finite float");
      }
    } else if (keyword == "f" || keyword == "l" || keyword == "p") {
      for (std::size_t t = 1; t < tokens.size(); ++t) {
        std::string_view corner = tokens[t];
        while (!corner.empty()) {
          const std::size_t slash = corner.find('/');
          const std::string_view part = corner.substr(0, slash);
          corner = slash == std::string_view::npos ? std::string_view() : corner.substr(slash + 1);
          if (part.empty()) continue;  // "1//2": no texture coordinate
          long long value = 0;
          const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), value);
          if (error == std::errc::result_out_of_range ||
              (error == std::errc() && (value > INT32_MAX || value < -INT32_MAX)))
            fail_obj(where() + "index " + std::string(part) + " is out of range (OBJ indices are at most " +
                     std::to_string(INT32_MAX) + " in magnitude)");
          if (error != std::errc() || end != part.data() + part.size())
            fail_obj(where() + "'" + std::string(tokens[t]) + "' is not a vertex reference (v, v/vt, v//vn or v/vt/vn)");
          if (value == 0) fail_obj(where() + "index 0 in '" + std::string(tokens[t]) + "' (OBJ indices count from 1)");
        }
      }
      const std::size_t corners = tokens.size() - 1;
      if (keyword == "f" && corners > max_corners)
        fail_obj(where() + "a face of " + std::to_string(corners) + " corners, over the limit max_polygon_vertices = " +
                 std::to_string(max_corners) + " (device config)");
      if (keyword == "f" && corners > 4) {
        if (!rewritten) {  // the lines before this one, unchanged
          rewritten = true;
          prepared.text.assign(text.data(), std::size_t(whole.data() - text.data()));
          for (int l = 1; l < line; ++l) prepared.original_line.push_back(l);
        }
        for (std::size_t k = 2; k < corners; ++k) {
          prepared.text += "f ";
          prepared.text.append(tokens[1]);
          prepared.text += ' ';
          prepared.text.append(tokens[k]);
          prepared.text += ' ';
          prepared.text.append(tokens[k + 1]);
          prepared.text += '\n';
          prepared.original_line.push_back(line);
        }
        continue;
      }
    }
    keep_line();
  }
  if (!rewritten) prepared.text = std::move(text);
  return prepared;
}

ParsedObj parse_obj(const std::string& path, MtlFileReader& mtl_reader) {
  const PreparedObj prepared = prepare_obj_text(path, read_file_text(path, "OBJ file"));
  std::istringstream stream(prepared.text);
  ParsedObj obj;
  std::string error;
  const bool ok = tinyobj::LoadObj(&obj.attrib, &obj.shapes, &obj.materials, &obj.warnings, &error, &stream,
                                   &mtl_reader, /*triangulate=*/true, /*default_vcols_fallback=*/false);
  if (!mtl_reader.unreadable().empty())
    throw SceneFileError(SceneFileError::Kind::kIo, mtl_reader.unreadable() + " (named by " + path + ")");
  if (!ok || !error.empty())
    fail_obj(obj_located_message(path, error.empty() ? "cannot be parsed" : error, prepared.original_line));
  return obj;
}

struct ObjVertexKey {
  int position, normal, texcoord;
  bool operator==(const ObjVertexKey&) const = default;
};
struct ObjVertexKeyHash {
  std::size_t operator()(const ObjVertexKey& k) const {
    return std::size_t(k.position) * 73856093u ^ std::size_t(k.normal) * 19349663u ^ std::size_t(k.texcoord) * 83492791u;
  }
};

// A mesh being de-indexed: OBJ index triples to shared vertices.
struct ObjMeshBuilder {
  MeshData mesh;
  std::unordered_map<ObjVertexKey, uint32_t, ObjVertexKeyHash> vertices;
  bool normal_missing = false, normal_present = false, texcoord_present = false;

  void add(const tinyobj::attrib_t& attrib, const ObjVertexKey& key) {
    auto [it, inserted] = vertices.try_emplace(key, uint32_t(vertices.size()));
    if (inserted) {
      const float* p = &attrib.vertices[3 * std::size_t(key.position)];
      mesh.positions.insert(mesh.positions.end(), p, p + 3);
      if (key.normal >= 0) {
        const float* n = &attrib.normals[3 * std::size_t(key.normal)];
        mesh.normals.insert(mesh.normals.end(), n, n + 3);
        normal_present = true;
      } else {
        mesh.normals.insert(mesh.normals.end(), {0.0f, 0.0f, 0.0f});
        normal_missing = true;
      }
      if (key.texcoord >= 0) {
        const float* t = &attrib.texcoords[2 * std::size_t(key.texcoord)];
        mesh.texcoords.insert(mesh.texcoords.end(), {t[0], 1.0f - t[1]});  // OBJ's v = 0 is the bottom row
        texcoord_present = true;
      } else {
        mesh.texcoords.insert(mesh.texcoords.end(), {0.0f, 0.0f});
      }
    }
    mesh.indices.push_back(it->second);
  }

  MeshData finish(const std::string& path, std::vector<std::string>& notes) {
    if (!normal_present || normal_missing) {
      if (normal_present)
        notes.push_back(path + ": mesh \"" + mesh.name + "\" has normals on some vertices only; using geometric normals");
      mesh.normals.clear();
    }
    if (!texcoord_present) mesh.texcoords.clear();
    return std::move(mesh);
  }
};

// Checks a face corner's three indices against the attribute counts.
ObjVertexKey checked_key(const std::string& path, const tinyobj::attrib_t& attrib, const tinyobj::shape_t& shape,
                      std::size_t face, const tinyobj::index_t& index) {
  const auto check = [&](int i, std::size_t count, const char* what, bool optional) {
    if ((optional && i == -1) || (i >= 0 && std::size_t(i) < count)) return;
    fail_obj(path + ": face " + std::to_string(face) + " of shape \"" + shape.name + "\" uses " + what + " " +
               std::to_string(i + 1) + " of " + std::to_string(count) + " (OBJ indices count from 1)");
  };
  check(index.vertex_index, attrib.vertices.size() / 3, "vertex", false);
  check(index.normal_index, attrib.normals.size() / 3, "normal", true);
  check(index.texcoord_index, attrib.texcoords.size() / 2, "texture coordinate", true);
  return {index.vertex_index, index.normal_index, index.texcoord_index};
}

// Calls visit(shape, material_id, keys[3]) for every triangle (tinyobjloader has
// split quads, prepare_obj_text larger faces); refuses more than max_mesh_triangles
// triangles in all (the limit in effect).
template <typename Visit>
void for_each_triangle(const std::string& path, const ParsedObj& obj, Visit&& visit) {
  const uint64_t limit = current_read_limits().max_mesh_triangles;
  uint64_t triangles = 0;
  for (const tinyobj::shape_t& shape : obj.shapes) {
    std::size_t offset = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      const std::size_t n = shape.mesh.num_face_vertices[f];
      if (offset + n > shape.mesh.indices.size()) fail_obj(path + ": shape \"" + shape.name + "\" is truncated");
      if (n == 3) {
        if (++triangles > limit)
          fail_obj(path + ": more than max_mesh_triangles = " + std::to_string(limit) + " triangles (device config)");
        ObjVertexKey keys[3];
        for (std::size_t k = 0; k < 3; ++k) keys[k] = checked_key(path, obj.attrib, shape, f, shape.mesh.indices[offset + k]);
        const int material = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
        visit(shape, material, keys);
      }
      offset += n;
    }
  }
}

// ---------------------------------------------------------------------------
// Materials

float obj_clamp01(float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : v; }

bool obj_is_black(const float rgb[3]) { return rgb[0] == 0.0f && rgb[1] == 0.0f && rgb[2] == 0.0f; }

// Textures shared between materials that name the same file.
class ObjTextureTable {
 public:
  ObjTextureTable(SceneDescription& scene) : scene_(scene) {}

  // Index of the texture for `path` (resolved) with `encoding`, reading it once.
  int32_t get(const std::string& path, const std::string& name, TextureEncoding encoding, WrapMode wrap) {
    const std::string key = path + (encoding == TextureEncoding::kSrgb ? "|srgb" : "|linear") +
                            (wrap == WrapMode::kClamp ? "|clamp" : "|repeat");
    if (auto it = index_.find(key); it != index_.end()) return it->second;
    TextureData texture;
    texture.name = name;
    texture.image = read_scene_image(path);
    texture.encoding = encoding;
    texture.wrap_u = texture.wrap_v = wrap;
    return add(key, std::move(texture));
  }

  int32_t add(const std::string& key, TextureData texture) {
    scene_.textures.push_back(std::move(texture));
    const int32_t index = int32_t(scene_.textures.size() - 1);
    index_[key] = index;
    return index;
  }

  TextureData& at(int32_t index) { return scene_.textures[std::size_t(index)]; }

 private:
  SceneDescription& scene_;
  std::map<std::string, int32_t> index_;
};

// The opacity of a map_d texel: its alpha when the file has one, else its grey value.
float matte_value(const ImageRGBA& image, int x, int y) {
  const float* t = image.texel(x, y);
  return (image.source_channels == 2 || image.source_channels == 4) ? t[3] : t[0];
}

// map_d: the diffuse texture's alpha becomes the opacity map (texture_alpha_is_opacity),
// merged into a copy of the diffuse texture, or a white texture when there is none.
void apply_alpha_map(const std::string& mtl_path_prefix, const tinyobj::material_t& m, const std::string& folder,
                     ObjTextureTable& textures, MaterialParams& params, std::vector<std::string>& notes) {
  const std::string alpha_path = resolve_scene_path(folder, m.alpha_texname);
  if (!m.diffuse_texname.empty() && resolve_scene_path(folder, m.diffuse_texname) == alpha_path) {
    params.texture_alpha_is_opacity = true;  // the diffuse file carries its own alpha
    return;
  }
  const ImageRGBA alpha = read_scene_image(alpha_path);
  TextureData merged;
  if (params.diffuse_texture >= 0) {
    merged = textures.at(params.diffuse_texture);
    if (merged.image.width != alpha.width || merged.image.height != alpha.height) {
      notes.push_back(mtl_path_prefix + "material \"" + m.name + "\": map_d " + m.alpha_texname +
                      " differs in size from map_Kd; opacity map ignored");
      return;
    }
  } else {
    merged.image = alpha;
    merged.encoding = TextureEncoding::kLinear;
    for (std::size_t i = 0; i < merged.image.rgba.size(); i += 4)
      merged.image.rgba[i] = merged.image.rgba[i + 1] = merged.image.rgba[i + 2] = 1.0f;
  }
  for (int y = 0; y < alpha.height; ++y)
    for (int x = 0; x < alpha.width; ++x) merged.image.texel(x, y)[3] = matte_value(alpha, x, y);
  merged.name = (merged.name.empty() ? std::string("white") : merged.name) + "+" + m.alpha_texname;
  params.diffuse_texture = textures.add(merged.name + "|" + alpha_path + "|" + std::to_string(params.diffuse_texture),
                                        std::move(merged));
  params.texture_alpha_is_opacity = true;
}

MaterialParams obj_material(const std::string& obj_path, const tinyobj::material_t& m, const std::string& folder,
                            ObjTextureTable& textures, std::vector<std::string>& notes) {
  MaterialParams p;
  for (int i = 0; i < 3; ++i) {
    p.diffuse[i] = obj_clamp01(m.diffuse[i]);
    p.specular[i] = obj_clamp01(m.specular[i]);
    p.emission[i] = std::isfinite(m.emission[i]) ? std::max(0.0f, m.emission[i]) : m.emission[i];
  }
  p.exponent = std::isfinite(m.shininess) ? std::clamp(m.shininess, 0.0f, 1.0e6f) : m.shininess;
  p.opacity = obj_clamp01(m.dissolve);
  const bool mirror = m.illum == 3 || m.illum == 5;
  const bool glass = m.illum == 4 || m.illum == 6 || m.illum == 7 || (m.ior > 1.0f && m.dissolve < 1.0f);
  if (glass) {
    p.type = MaterialType::kDielectric;
    p.ior = m.ior > 1.0f && m.ior <= 4.0f ? m.ior : 1.5f;
    if (!(m.ior > 1.0f && m.ior <= 4.0f))
      notes.push_back(obj_path + ": material \"" + m.name + "\": Ni = " + std::to_string(m.ior) +
                      " is not a glass index of refraction; using 1.5");
    for (int i = 0; i < 3; ++i) p.transmission[i] = obj_is_black(m.transmittance) ? 1.0f : obj_clamp01(m.transmittance[i]);
    p.opacity = 1.0f;  // glass refracts; the dissolve of an OBJ glass is its transparency
  } else if (mirror) {
    p.type = MaterialType::kMirror;
    for (int i = 0; i < 3; ++i) p.specular[i] = obj_is_black(p.specular) ? 0.9f : p.specular[i];
  } else {
    // Energy conservation: scale Kd and Ks together (keeping their hue and ratio)
    // so that no channel reflects more than it receives.
    float largest = 0.0f;
    for (int i = 0; i < 3; ++i) largest = std::max(largest, p.diffuse[i] + p.specular[i]);
    if (largest > 1.0f) {
      for (int i = 0; i < 3; ++i) {
        p.diffuse[i] /= largest;
        p.specular[i] = std::min(p.specular[i] / largest, 1.0f - p.diffuse[i]);
      }
    }
  }
  if (!m.diffuse_texname.empty()) {
    const TextureEncoding encoding = m.diffuse_texopt.colorspace == "linear" ? TextureEncoding::kLinear : TextureEncoding::kSrgb;
    const WrapMode wrap = m.diffuse_texopt.clamp ? WrapMode::kClamp : WrapMode::kRepeat;
    p.diffuse_texture = textures.get(resolve_scene_path(folder, m.diffuse_texname), m.diffuse_texname, encoding, wrap);
    // OBJ applies -s/-o in its own v-up space: t = s v + o. Our v' = 1 - v, and the
    // image row is 1 - t = s v' + (1 - s - o).
    p.uv_scale[0] = m.diffuse_texopt.scale[0];
    p.uv_scale[1] = m.diffuse_texopt.scale[1];
    p.uv_offset[0] = m.diffuse_texopt.origin_offset[0];
    p.uv_offset[1] = 1.0f - m.diffuse_texopt.scale[1] - m.diffuse_texopt.origin_offset[1];
  }
  if (!m.alpha_texname.empty()) apply_alpha_map(obj_path + ": ", m, folder, textures, p, notes);
  return p;
}

}  // namespace

SceneDescription load_scene_obj(const std::string& path) {
  MtlFileReader mtl_reader(folder_of(path), /*read_files=*/true);
  ParsedObj obj = parse_obj(path, mtl_reader);
  SceneDescription scene;
  ObjTextureTable textures(scene);
  for (std::size_t i = 0; i < obj.materials.size(); ++i) {
    const tinyobj::material_t& m = obj.materials[i];
    scene.material_names.push_back(m.name);
    scene.materials.push_back(obj_material(path, m, mtl_reader.material_folder(i), textures, scene.notes));
  }
  if (obj.warnings.find("not found in .mtl") != std::string::npos)
    scene.notes.push_back(path + ": a usemtl names a material the MTL files lack; its faces use the default material");

  // One mesh per (shape, material), in order of first appearance.
  std::vector<ObjMeshBuilder> builders;
  std::map<std::pair<const tinyobj::shape_t*, int>, std::size_t> builder_of;
  for_each_triangle(path, obj, [&](const tinyobj::shape_t& shape, int material, const ObjVertexKey keys[3]) {
    if (material < -1 || material >= int(obj.materials.size())) material = -1;
    auto [it, inserted] = builder_of.try_emplace({&shape, material}, builders.size());
    if (inserted) {
      builders.emplace_back();
      MeshData& mesh = builders.back().mesh;
      mesh.name = shape.name.empty() ? "shape" + std::to_string(builder_of.size() - 1) : shape.name;
      if (material >= 0) mesh.name += "/" + obj.materials[std::size_t(material)].name;
      mesh.material = material;
    }
    for (int k = 0; k < 3; ++k) builders[it->second].add(obj.attrib, keys[k]);
  });
  if (builders.empty()) fail_obj(path + ": no triangles");
  for (ObjMeshBuilder& builder : builders) {
    scene.meshes.push_back(builder.finish(path, scene.notes));
    InstanceData instance;
    instance.mesh = uint32_t(scene.meshes.size() - 1);
    scene.instances.push_back(instance);
  }
  validate_scene_description(scene, path);
  return scene;
}

MeshData load_obj_geometry(const std::string& path, std::vector<std::string>* notes) {
  MtlFileReader no_mtl(folder_of(path), /*read_files=*/false);
  ParsedObj obj = parse_obj(path, no_mtl);
  ObjMeshBuilder builder;
  builder.mesh.name = path;
  for_each_triangle(path, obj, [&](const tinyobj::shape_t&, int, const ObjVertexKey keys[3]) {
    for (int k = 0; k < 3; ++k) builder.add(obj.attrib, keys[k]);
  });
  if (builder.mesh.indices.empty()) fail_obj(path + ": no triangles");
  std::vector<std::string> remarks;
  MeshData mesh = builder.finish(path, remarks);
  if (notes) notes->insert(notes->end(), remarks.begin(), remarks.end());
  if (std::string problem = check_mesh_data(mesh); !problem.empty()) fail_obj(path + ": " + problem);
  return mesh;
}

}  // namespace coray
