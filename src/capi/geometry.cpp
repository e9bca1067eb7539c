#include "capi/geometry.h"

#include <cmath>
#include <cstring>

#include "accel/mesh_build.h"
#include "capi/api_call.h"
#include "capi/desc_convert.h"

namespace coray {

namespace {

constexpr std::size_t kMaxElements = std::size_t(1) << 30;

void set_buffer(InputBuffer& buffer, const void* data, std::size_t count, std::size_t stride,
                CorayBufferMode mode, const char* what, std::size_t element_bytes = 12) {
  if (mode != CORAY_BUFFER_COPY && mode != CORAY_BUFFER_SHARED)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "mode = %d is not a CorayBufferMode", int(mode));
  if (count > kMaxElements)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "%s count = %zu exceeds the limit of %zu", what, count,
         kMaxElements);
  if (count > 0 && !data) fail(CORAY_ERROR_INVALID_ARGUMENT, "data is NULL with %s count = %zu", what, count);
  if (stride == 0) stride = element_bytes;
  if (stride < element_bytes || stride % 4 != 0)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "stride_bytes = %zu: must be 0, or at least %zu and a multiple of 4",
         stride, element_bytes);
  if (data && reinterpret_cast<uintptr_t>(data) % 4 != 0)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "data = %p is not 4-byte aligned", data);
  InputBuffer next;
  next.count = count;
  next.set = true;
  if (mode == CORAY_BUFFER_SHARED) {
    next.shared = static_cast<const uint8_t*>(data);
    next.stride = stride;
  } else {
    next.copy.resize(count * element_bytes);  // packed; may throw bad_alloc before anything changed
    for (std::size_t i = 0; i < count; ++i)
      std::memcpy(next.copy.data() + i * element_bytes, static_cast<const uint8_t*>(data) + i * stride,
                  element_bytes);
    next.stride = element_bytes;
  }
  buffer = std::move(next);
}

const char* axis_name(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

// A per-vertex attribute buffer (normals: 3 floats, texcoords: 2) at commit: its count
// must equal the vertex count and every value be finite.
void validate_attribute(const InputBuffer& buffer, std::size_t vertex_count, int components, const char* what,
                        const char* const* component_names) {
  if (buffer.count != vertex_count)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "%s count = %zu != vertex count %zu", what, buffer.count, vertex_count);
  for (std::size_t i = 0; i < buffer.count; ++i) {
    float value[3];
    std::memcpy(value, buffer.data() + i * buffer.stride, sizeof(float) * components);
    for (int c = 0; c < components; ++c)
      if (!std::isfinite(value[c]))
        fail(CORAY_ERROR_INVALID_ARGUMENT, "%s buffer entry %zu has %s = %g (not finite)", what, i,
             component_names[c], double(value[c]));
  }
}

// Packs a per-vertex attribute buffer (empty when it has no entries).
std::vector<float> pack_attribute(const InputBuffer& buffer, int components) {
  std::vector<float> packed(buffer.count * components);
  for (std::size_t i = 0; i < buffer.count; ++i)
    std::memcpy(packed.data() + i * components, buffer.data() + i * buffer.stride, sizeof(float) * components);
  return packed;
}

const char* const kXyz[] = {"x", "y", "z"};
const char* const kUv[] = {"u", "v"};

}  // namespace

Geometry::Geometry(std::shared_ptr<Device> device, uint32_t id)
    : DeviceChild(kType, std::move(device)), id_(id) {}

void Geometry::set_vertices(const float* data, std::size_t count, std::size_t stride,
                            CorayBufferMode mode) {
  set_buffer(vertices_, data, count, stride, mode, "vertex");
}

void Geometry::set_indices(const uint32_t* data, std::size_t count, std::size_t stride,
                           CorayBufferMode mode) {
  set_buffer(indices_, data, count, stride, mode, "triangle");
}

void Geometry::set_normals(const float* data, std::size_t count, std::size_t stride, CorayBufferMode mode) {
  set_buffer(normals_, data, count, stride, mode, "normal");
}

void Geometry::set_texcoords(const float* data, std::size_t count, std::size_t stride, CorayBufferMode mode) {
  set_buffer(texcoords_, data, count, stride, mode, "texcoord", 8);
}

void Geometry::set_material(std::shared_ptr<Material> material) {
  std::lock_guard<std::mutex> lock(committed_mutex_);
  material_ = std::move(material);
}

std::shared_ptr<Material> Geometry::material() const {
  std::lock_guard<std::mutex> lock(committed_mutex_);
  return material_;
}

void Geometry::set_flags(uint32_t flags) {
  if (flags & ~uint32_t(CORAY_GEOMETRY_TRANSPARENT))
    fail(CORAY_ERROR_INVALID_ARGUMENT, "flags = 0x%x has unknown bits 0x%x", flags,
         flags & ~uint32_t(CORAY_GEOMETRY_TRANSPARENT));
  std::lock_guard<std::mutex> lock(committed_mutex_);
  flags_ = flags;
}

uint32_t Geometry::flags() const {
  std::lock_guard<std::mutex> lock(committed_mutex_);
  return flags_;
}

void Geometry::validate() const {
  std::size_t vertex_count = vertices_.set ? vertices_.count : 0;
  std::size_t triangle_count = indices_.set ? indices_.count : 0;
  if (triangle_count > 0 && vertex_count == 0)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "geometry %u has %zu triangles but no vertex buffer", id_,
         triangle_count);
  for (std::size_t i = 0; i < vertex_count; ++i) {
    float p[3];
    std::memcpy(p, vertices_.data() + i * vertices_.stride, sizeof p);
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(p[a]))
        fail(CORAY_ERROR_INVALID_ARGUMENT, "vertex buffer entry %zu has %s = %g (not finite)", i,
             axis_name(a), double(p[a]));
      if (std::fabs(p[a]) > CORAY_MAX_COORDINATE)
        fail(CORAY_ERROR_INVALID_ARGUMENT,
             "vertex buffer entry %zu has %s = %g, beyond CORAY_MAX_COORDINATE = 2^60 (%g)", i, axis_name(a),
             double(p[a]), double(CORAY_MAX_COORDINATE));
    }
  }
  for (std::size_t i = 0; i < triangle_count; ++i) {
    uint32_t tri[3];
    std::memcpy(tri, indices_.data() + i * indices_.stride, sizeof tri);
    for (int k = 0; k < 3; ++k)
      if (tri[k] >= vertex_count)
        fail(CORAY_ERROR_INVALID_ARGUMENT,
             "index buffer entry %zu = %u >= vertex count %zu (triangle %zu, corner %d)", i * 3 + k,
             tri[k], vertex_count, i, k);
  }
  // Attribute buffers with no entries are "removed" (NULL with count 0).
  if (normals_.count > 0) validate_attribute(normals_, vertex_count, 3, "normal", kXyz);
  if (texcoords_.count > 0) validate_attribute(texcoords_, vertex_count, 2, "texcoord", kUv);
}

void Geometry::commit() {
  validate();
  MeshInput input{};
  input.vertices = vertices_.set ? reinterpret_cast<const float*>(vertices_.data()) : nullptr;
  input.vertex_count = vertices_.set ? vertices_.count : 0;
  input.vertex_stride_bytes = vertices_.set ? vertices_.stride : 12;
  input.indices = indices_.set ? reinterpret_cast<const uint32_t*>(indices_.data()) : nullptr;
  input.triangle_count = indices_.set ? indices_.count : 0;
  input.index_stride_bytes = indices_.set ? indices_.stride : 12;
  BspBuildSettings settings;
  settings.quality = build_quality();
  std::shared_ptr<MeshAccel> built;
  device().arena().execute([&] { built = build_mesh_accel(input, settings); });
  if (normals_.count > 0 || texcoords_.count > 0) {
    // Shading finds a hit's vertices through its primitive id, in the caller's order.
    MeshShading& shading = built->shading;
    shading.indices.resize(input.triangle_count * 3);
    for (std::size_t i = 0; i < input.triangle_count; ++i)
      std::memcpy(shading.indices.data() + i * 3, indices_.data() + i * indices_.stride, 3 * sizeof(uint32_t));
    shading.normals = pack_attribute(normals_, 3);
    shading.texcoords = pack_attribute(texcoords_, 2);
  }
  std::lock_guard<std::mutex> lock(committed_mutex_);
  committed_ = std::move(built);
  committed_vertex_count_ = uint32_t(input.vertex_count);
  committed_build_quality_ = settings.quality;
  ++build_count_;
}

std::shared_ptr<const MeshAccel> Geometry::committed() const {
  std::lock_guard<std::mutex> lock(committed_mutex_);
  return committed_;
}

void Geometry::fill_info(CorayGeometryInfo& out) const {
  CorayGeometryInfo info{};
  info.struct_size = out.struct_size;
  info.geometry_id = id_;
  {
    std::lock_guard<std::mutex> lock(committed_mutex_);
    info.build_count = build_count_;
    info.flags = flags_;
    if (committed_) {
      info.committed = 1;
      info.triangle_count = committed_->triangle_count;
      info.degenerate_count = committed_->degenerate_count;
      info.vertex_count = committed_vertex_count_;
      info.node_count = uint32_t(committed_->tree.nodes.size());
      info.leaf_count = committed_->tree.leaf_count;
      info.tree_depth = committed_->tree.depth;
      info.byte_size = committed_->byte_size();
      info.build_seconds = committed_->build_seconds;
      info.build_quality = build_quality_to_c(committed_build_quality_);
    }
  }
  std::size_t n = out.struct_size < sizeof info ? out.struct_size : sizeof info;
  std::memcpy(&out, &info, n);
}

}  // namespace coray

using namespace coray;

extern "C" CORAY_API CorayStatus coray_geometry_create(CorayDevice device, CorayGeometry* out_geometry) {
  return api_call("coray_geometry_create", [&](CallContext& call) {
    Device& d = call.get<Device>(device, "device");
    require_pointer(out_geometry, "out_geometry");
    auto owner = call.get_shared<Device>(device, "device");
    auto geometry = std::make_shared<Geometry>(owner, d.next_geometry_id());
    *out_geometry = static_cast<CorayGeometry>(handle_create(std::move(geometry)));
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_set_vertices(CorayGeometry geometry, const float* data,
                                                             size_t vertex_count, size_t stride_bytes,
                                                             CorayBufferMode mode) {
  return api_call("coray_geometry_set_vertices", [&](CallContext& call) {
    call.get<Geometry>(geometry, "geometry").set_vertices(data, vertex_count, stride_bytes, mode);
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_set_indices(CorayGeometry geometry, const uint32_t* data,
                                                            size_t triangle_count, size_t stride_bytes,
                                                            CorayBufferMode mode) {
  return api_call("coray_geometry_set_indices", [&](CallContext& call) {
    call.get<Geometry>(geometry, "geometry").set_indices(data, triangle_count, stride_bytes, mode);
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_set_flags(CorayGeometry geometry, uint32_t flags) {
  return api_call("coray_geometry_set_flags", [&](CallContext& call) {
    call.get<Geometry>(geometry, "geometry").set_flags(flags);
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_set_build_quality(CorayGeometry geometry, CorayBuildQuality quality) {
  return api_call("coray_geometry_set_build_quality", [&](CallContext& call) {
    Geometry& g = call.get<Geometry>(geometry, "geometry");
    g.set_build_quality(build_quality_from_c(quality, "quality"));
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_get_build_quality(CorayGeometry geometry,
                                                                  CorayBuildQuality* out_quality) {
  return api_call("coray_geometry_get_build_quality", [&](CallContext& call) {
    Geometry& g = call.get<Geometry>(geometry, "geometry");
    require_pointer(out_quality, "out_quality");
    *out_quality = build_quality_to_c(g.build_quality());
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_commit(CorayGeometry geometry) {
  return api_call("coray_geometry_commit", [&](CallContext& call) {
    call.get<Geometry>(geometry, "geometry").commit();
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_get_info(CorayGeometry geometry, CorayGeometryInfo* info) {
  return api_call("coray_geometry_get_info", [&](CallContext& call) {
    Geometry& g = call.get<Geometry>(geometry, "geometry");
    require_pointer(info, "info");
    if (info->struct_size < 8)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "info->struct_size = %u is too small (set it to sizeof(CorayGeometryInfo))",
           info->struct_size);
    g.fill_info(*info);
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_get_id(CorayGeometry geometry, uint32_t* out_id) {
  return api_call("coray_geometry_get_id", [&](CallContext& call) {
    Geometry& g = call.get<Geometry>(geometry, "geometry");
    require_pointer(out_id, "out_id");
    *out_id = g.id();
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_set_normals(CorayGeometry geometry, const float* data, size_t count,
                                                            size_t stride_bytes, CorayBufferMode mode) {
  return api_call("coray_geometry_set_normals", [&](CallContext& call) {
    call.get<Geometry>(geometry, "geometry").set_normals(data, count, stride_bytes, mode);
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_set_texcoords(CorayGeometry geometry, const float* data,
                                                              size_t count, size_t stride_bytes,
                                                              CorayBufferMode mode) {
  return api_call("coray_geometry_set_texcoords", [&](CallContext& call) {
    call.get<Geometry>(geometry, "geometry").set_texcoords(data, count, stride_bytes, mode);
  });
}

extern "C" CORAY_API CorayStatus coray_geometry_set_material(CorayGeometry geometry, CorayMaterial material) {
  return api_call("coray_geometry_set_material", [&](CallContext& call) {
    Geometry& g = call.get<Geometry>(geometry, "geometry");
    std::shared_ptr<Material> m;
    if (material) {
      m = call.get_shared<Material>(material, "material");
      if (&m->device() != &g.device())
        fail(CORAY_ERROR_INVALID_ARGUMENT, "material belongs to another device than geometry %u", g.id());
    }
    g.set_material(std::move(m));
  });
}
