// The committed, read-only acceleration data that the query kernels traverse:
// one MeshAccel per committed geometry (its own kd-tree over its triangles) and a
// SceneAccel per committed scene (instances plus a top-level kd-tree over their world
// bounds). Plain data shared between all ISA kernels.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "accel/aligned_vector.h"
#include "accel/bsp_tree.h"
#include "accel/triangle_records.h"

namespace coray {

// Per-vertex attributes that only shading reads (copied at geometry commit). The
// caller's index triples are kept so that a hit's primitive id finds its vertices.
struct MeshShading {
  std::vector<uint32_t> indices;   // 3 per caller triangle (empty: no attributes at all)
  std::vector<float> normals;      // empty, or 3 per vertex
  std::vector<float> texcoords;    // empty, or 2 per vertex
  std::size_t byte_size() const {
    return indices.size() * sizeof(uint32_t) + (normals.size() + texcoords.size()) * sizeof(float);
  }
};

struct MeshAccel {
  BspTree tree;                                // leaves reference compact triangle indices
  AlignedVector<TriangleVertices> vertices;      // per compact triangle (object space)
  // Compact index -> caller's triangle index; empty when no triangle was skipped
  // (the map is then the identity): read it through caller_index().
  std::vector<uint32_t> primitive_ids;
  uint32_t triangle_count = 0;                 // as given by the caller
  uint32_t degenerate_count = 0;               // skipped at commit
  double build_seconds = 0.0;
  MeshShading shading;                         // filled by the C API when the geometry has
                                               // normals or texture coordinates

  MeshAccel() = default;
  MeshAccel(const MeshAccel&) = delete;
  MeshAccel& operator=(const MeshAccel&) = delete;

  uint32_t caller_index(uint32_t compact) const {
    return primitive_ids.empty() ? compact : primitive_ids[compact];
  }

  // The projection test's records (per compact triangle), which only scenes with
  // CORAY_SCENE_FAST_TRIANGLES read: built from `vertices` on the first call, once,
  // thread-safe (a committed mesh is shared by scenes committing concurrently).
  // Throws std::bad_alloc; a later call tries again.
  const AlignedVector<ProjectionTriangle>& projection_records() const;
  // The records if projection_records() has built them, else nullptr.
  const ProjectionTriangle* projection_if_built() const {
    return projection_ready_.load(std::memory_order_acquire) ? projection_.data() : nullptr;
  }

  std::size_t byte_size() const {
    const std::size_t projection_bytes =
        projection_ready_.load(std::memory_order_acquire) ? projection_.size() * sizeof(ProjectionTriangle) : 0;
    return tree.byte_size() + projection_bytes + vertices.size() * sizeof(TriangleVertices) +
           primitive_ids.size() * sizeof(uint32_t);
  }

 private:
  mutable std::mutex projection_mutex_;
  mutable std::atomic<bool> projection_ready_{false};
  mutable AlignedVector<ProjectionTriangle> projection_;
};

struct InstanceRecord {
  float world_from_object[12];  // row-major 3x4 affine transform
  float object_from_world[12];  // its inverse
  // Cofactor matrix of the linear part of world_from_object (row-major 3x3):
  // Ng_world = normal_to_world * Ng_object equals the cross product of the
  // transformed triangle's edges, so Ng keeps the winding-order convention in world
  // space (it flips with a negative determinant, like the vertex order does).
  float normal_to_world[9];
  Box3 world_bounds;
  const MeshAccel* mesh = nullptr;  // owned by the geometry; kept alive by the scene
  uint32_t instance_id = 0;         // as reported in hits
  uint32_t geometry_id = 0;         // as reported in hits
  uint32_t transparent = 0;         // 1: does not stop rays (all-hits query, shadows)
  uint32_t identity = 0;            // 1: transform is the identity (no ray transform)
};

struct SceneAccel {
  BspTree top;                           // leaves reference indices into `instances`
  std::vector<InstanceRecord> instances;
  // Keeps every referenced MeshAccel alive as long as this committed state exists.
  std::vector<std::shared_ptr<const MeshAccel>> mesh_owners;
  Box3 bounds{{0, 0, 0}, {0, 0, 0}};
  bool robust = true;                    // watertight triangle test (else the projection
                                         // test: CORAY_SCENE_FAST_TRIANGLES)
  bool any_transparent = false;
};

}  // namespace coray
