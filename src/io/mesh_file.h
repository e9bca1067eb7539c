// Triangle meshes from files (Wavefront OBJ through tinyobjloader): positions and
// triangle indices only. Scene-level import (materials, glTF, JSON) builds on this.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace coray {

struct TriangleMeshData {
  std::vector<float> positions;   // x, y, z per vertex
  std::vector<uint32_t> indices;  // 3 per triangle (polygons are fan-triangulated)
  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
};

// Loads an OBJ file. Throws std::runtime_error naming the file and the problem;
// on failure nothing is returned (no half-filled mesh).
TriangleMeshData load_obj_mesh(const std::string& path);

// The Stanford bunny from the glmark2-data system package, if installed.
inline const char* kSystemBunnyPath = "/usr/share/glmark2/models/bunny.obj";

}  // namespace coray
