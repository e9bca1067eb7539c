#include "capi/material.h"

#include "capi/api_call.h"
#include "image/file_read.h"
#include "capi/desc_convert.h"
#include "io/brdf_file.h"

namespace coray {

Material::Material(std::shared_ptr<Device> device, std::shared_ptr<const BrdfTable> brdf)
    : DeviceChild(kType, std::move(device)), brdf_(std::move(brdf)) {}

Material::~Material() {
  if (texture_handle_) handle_release(texture_handle_);
}

void Material::set(const MaterialParams& params, std::shared_ptr<Texture> texture, CorayTexture texture_handle) {
  if (texture_handle && !handle_retain(texture_handle))
    fail(CORAY_ERROR_INVALID_ARGUMENT, "desc->diffuse_texture was released during the call");
  CorayTexture previous;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    params_ = params;
    texture_ = std::move(texture);
    previous = texture_handle_;
    texture_handle_ = texture_handle;
  }
  if (previous) handle_release(previous);  // outside the lock: it may free the texture
}

Material::Snapshot Material::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return Snapshot{params_, texture_};
}

MaterialParams Material::get(CorayTexture* texture_handle) const {
  std::lock_guard<std::mutex> lock(mutex_);
  *texture_handle = texture_handle_;
  return params_;
}

}  // namespace coray

using namespace coray;

namespace {

// Validates desc (NULL: defaults) and resolves its texture, which must belong to
// `device`.
struct ResolvedMaterial {
  MaterialParams params;
  std::shared_ptr<Texture> texture;
  CorayTexture texture_handle = nullptr;
};

// A tabulated material gets `brdf` (null: check_material() reports it missing); with
// desc NULL the parameters are the defaults, of a tabulated material when brdf is set.
ResolvedMaterial resolve_material_desc(CallContext& call, const CorayMaterialDesc* desc, const Device& device,
                                       const std::shared_ptr<const BrdfTable>& brdf = nullptr) {
  ResolvedMaterial r;
  if (!desc) {
    if (brdf) r.params.type = MaterialType::kTabulated, r.params.brdf = brdf;
    return r;
  }
  require_struct_size(desc->struct_size, "desc", "CorayMaterialDesc", sizeof(CorayMaterialDesc));
  r.params = material_params_from_desc(*desc, &r.texture_handle);
  if (r.params.type == MaterialType::kTabulated) r.params.brdf = brdf;
  if (r.texture_handle) {
    r.texture = call.get_shared<Texture>(r.texture_handle, "desc->diffuse_texture");
    if (&r.texture->device() != &device)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "desc->diffuse_texture belongs to another device than the material");
  }
  const std::string problem = check_material(r.params);
  if (!problem.empty()) fail(CORAY_ERROR_INVALID_ARGUMENT, "%s", problem.c_str());
  return r;
}

}  // namespace

extern "C" CORAY_API void coray_material_desc_init(CorayMaterialDesc* desc) {
  init_desc_within_caller_size(desc, [](CorayMaterialDesc& d) {
    material_desc_from_params(MaterialParams{}, nullptr, &d);
  });
}

extern "C" CORAY_API CorayStatus coray_material_create(CorayDevice device, const CorayMaterialDesc* desc,
                                                       CorayMaterial* out_material) {
  return api_call("coray_material_create", [&](CallContext& call) {
    Device& d = call.get<Device>(device, "device");
    require_pointer(out_material, "out_material");
    ResolvedMaterial r = resolve_material_desc(call, desc, d);
    auto material = std::make_shared<Material>(call.get_shared<Device>(device, "device"));
    material->set(r.params, std::move(r.texture), r.texture_handle);
    *out_material = static_cast<CorayMaterial>(handle_create(std::move(material)));
  });
}

extern "C" CORAY_API CorayStatus coray_material_set(CorayMaterial material, const CorayMaterialDesc* desc) {
  return api_call("coray_material_set", [&](CallContext& call) {
    Material& m = call.get<Material>(material, "material");
    require_pointer(desc, "desc");
    ResolvedMaterial r = resolve_material_desc(call, desc, m.device(), m.brdf());
    m.set(r.params, std::move(r.texture), r.texture_handle);
  });
}

namespace {

// The shared part of the two BRDF constructors: `read` gives the table.
template <typename ReadTable>
CorayStatus create_brdf_material(const char* function, CorayDevice device, const CorayMaterialDesc* desc,
                                 CorayMaterial* out_material, const ReadTable& read) {
  return api_call(function, [&](CallContext& call) {
    Device& d = call.get<Device>(device, "device");
    require_pointer(out_material, "out_material");
    if (desc) {
      require_struct_size(desc->struct_size, "desc", "CorayMaterialDesc", sizeof(CorayMaterialDesc));
      if (desc->type != CORAY_MATERIAL_TABULATED)
        fail(CORAY_ERROR_INVALID_ARGUMENT, "desc->type = %d: a BRDF table makes a tabulated material (type %d)",
             int(desc->type), int(CORAY_MATERIAL_TABULATED));
    }
    std::shared_ptr<const BrdfTable> table;
    try {
      const ReadLimitsScope limits(d.read_limits());
      table = read();
    } catch (const SceneFileError& e) {
      fail(e.kind() == SceneFileError::Kind::kIo ? CORAY_ERROR_IO : CORAY_ERROR_PARSE, "%s", e.what());
    }
    ResolvedMaterial r = resolve_material_desc(call, desc, d, table);
    auto material = std::make_shared<Material>(call.get_shared<Device>(device, "device"), table);
    material->set(r.params, std::move(r.texture), r.texture_handle);
    *out_material = static_cast<CorayMaterial>(handle_create(std::move(material)));
  });
}

}  // namespace

extern "C" CORAY_API CorayStatus coray_material_create_from_brdf(CorayDevice device, const char* path,
                                                                 const CorayMaterialDesc* desc,
                                                                 CorayMaterial* out_material) {
  return create_brdf_material("coray_material_create_from_brdf", device, desc, out_material, [&] {
    require_pointer(path, "path");
    return read_brdf_material_file(path);
  });
}

extern "C" CORAY_API CorayStatus coray_material_create_from_brdf_data(CorayDevice device, const void* data,
                                                                      size_t size, const char* name,
                                                                      const CorayMaterialDesc* desc,
                                                                      CorayMaterial* out_material) {
  return create_brdf_material("coray_material_create_from_brdf_data", device, desc, out_material, [&] {
    if (!data && size > 0) fail(CORAY_ERROR_INVALID_ARGUMENT, "data is NULL with size = %zu", size);
    return brdf_material_table(std::string(static_cast<const char*>(data ? data : ""), size),
                               name ? name : "brdf data");
  });
}

extern "C" CORAY_API CorayStatus coray_material_get(CorayMaterial material, CorayMaterialDesc* desc) {
  return api_call("coray_material_get", [&](CallContext& call) {
    Material& m = call.get<Material>(material, "material");
    require_pointer(desc, "desc");
    require_struct_size(desc->struct_size, "desc", "CorayMaterialDesc", sizeof(CorayMaterialDesc));
    CorayTexture texture = nullptr;
    MaterialParams params = m.get(&texture);
    material_desc_from_params(params, texture, desc);
  });
}
