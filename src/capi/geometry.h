// CorayGeometry: pending vertex/index buffers (copied or shared), the shading
// attributes (normals, texture coordinates), flags, material and build quality, and
// the committed MeshAccel (kd-tree, triangle records, MeshShading) that scenes use.
// Flags and material are read by each scene commit; the buffers and the build
// quality only by the geometry's commit.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "accel/bsp_builder_sah.h"
#include "accel/scene_accel.h"
#include "capi/device.h"
#include "capi/material.h"

namespace coray {

// A caller's buffer as a setter received it: copied (packed) or shared.
struct InputBuffer {
  std::vector<uint8_t> copy;      // CORAY_BUFFER_COPY: packed elements
  const uint8_t* shared = nullptr;  // CORAY_BUFFER_SHARED: the caller's memory
  std::size_t count = 0;
  std::size_t stride = 0;         // bytes between elements
  bool set = false;

  const uint8_t* data() const { return shared ? shared : copy.data(); }
};

class Geometry final : public DeviceChild {
 public:
  static constexpr ObjectType kType = ObjectType::kGeometry;
  Geometry(std::shared_ptr<Device> device, uint32_t id);

  uint32_t id() const { return id_; }

  void set_vertices(const float* data, std::size_t count, std::size_t stride, CorayBufferMode mode);
  void set_indices(const uint32_t* data, std::size_t count, std::size_t stride, CorayBufferMode mode);
  void set_normals(const float* data, std::size_t count, std::size_t stride, CorayBufferMode mode);
  void set_texcoords(const float* data, std::size_t count, std::size_t stride, CorayBufferMode mode);
  void set_material(std::shared_ptr<Material> material);  // null: the default material
  std::shared_ptr<Material> material() const;
  void set_flags(uint32_t flags);
  uint32_t flags() const;
  void set_build_quality(BuildQuality quality) { build_quality_.store(quality); }
  BuildQuality build_quality() const { return build_quality_.load(); }
  void commit();  // throws ApiFailure; keeps the previous committed state on failure

  std::shared_ptr<const MeshAccel> committed() const;
  void fill_info(CorayGeometryInfo& info) const;

 private:
  void validate() const;

  uint32_t id_;
  InputBuffer vertices_;
  InputBuffer indices_;
  InputBuffer normals_;    // count 0: none
  InputBuffer texcoords_;  // count 0: none
  std::atomic<BuildQuality> build_quality_{BuildQuality::kMedium};  // of the next commit's tree
  mutable std::mutex committed_mutex_;  // scenes read these during their commits:
  uint32_t flags_ = 0;
  std::shared_ptr<Material> material_;
  std::shared_ptr<const MeshAccel> committed_;
  uint32_t committed_vertex_count_ = 0;
  BuildQuality committed_build_quality_ = BuildQuality::kLow;  // of committed_'s tree
  uint64_t build_count_ = 0;
};

}  // namespace coray
