#include "io/mesh_file.h"
#include "image/file_read.h"

#include <stdexcept>

#include <tiny_obj_loader.h>

namespace coray {

TriangleMeshData load_obj_mesh(const std::string& path) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  std::string text;
  try {
    text = read_regular_file_text(path, "OBJ file");  // regular files only, within max_file_bytes
  } catch (const FileReadError& e) {
    throw std::runtime_error(e.what());
  }
  if (!reader.ParseFromString(text, "", config)) {
    std::string why = reader.Error().empty() ? "cannot be parsed" : reader.Error();
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    throw std::runtime_error(path + ": " + why);
  }
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  TriangleMeshData mesh;
  mesh.positions.assign(attrib.vertices.begin(), attrib.vertices.end());
  const std::size_t vertex_count = mesh.vertex_count();
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    std::size_t offset = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      std::size_t n = shape.mesh.num_face_vertices[f];
      for (std::size_t k = 0; k < n; ++k) {
        int index = shape.mesh.indices[offset + k].vertex_index;
        if (index < 0 || std::size_t(index) >= vertex_count)
          throw std::runtime_error(path + ": face " + std::to_string(f) + " of shape '" + shape.name +
                                   "' uses vertex " + std::to_string(index) + " of " +
                                   std::to_string(vertex_count));
        if (n == 3) mesh.indices.push_back(uint32_t(index));
      }
      offset += n;
    }
  }
  if (mesh.indices.empty()) throw std::runtime_error(path + ": no triangles");
  return mesh;
}

}  // namespace coray
