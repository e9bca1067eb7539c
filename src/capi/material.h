// CorayMaterial: a value object, MaterialParams plus the texture it uses. Scenes
// copy (snapshot) it at their commit, so a change shows in a scene only after that
// scene's next commit.
//
// The material keeps its texture alive (shared_ptr) and also holds one reference on
// the texture's handle, so that coray_material_get() can hand that handle back,
// borrowed and live, for as long as the material uses the texture.
#pragma once
#include <memory>
#include <mutex>

#include "capi/texture.h"
#include "material/material.h"

namespace coray {

class Material final : public DeviceChild {
 public:
  static constexpr ObjectType kType = ObjectType::kMaterial;

  // What a scene commit copies. params.diffuse_texture is 0 with a texture, else -1.
  struct Snapshot {
    MaterialParams params;
    std::shared_ptr<Texture> texture;
  };

  // brdf: the table of a material made from BRDF data (null otherwise); it never
  // changes, and a tabulated material's parameters always use it.
  explicit Material(std::shared_ptr<Device> device, std::shared_ptr<const BrdfTable> brdf = nullptr);
  ~Material() override;

  // params must have passed check_material(); texture_handle (may be null) is the
  // handle of texture, on which the material takes a reference.
  void set(const MaterialParams& params, std::shared_ptr<Texture> texture, CorayTexture texture_handle);
  Snapshot snapshot() const;
  // The parameters and the borrowed handle of the texture (null for none).
  MaterialParams get(CorayTexture* texture_handle) const;
  const std::shared_ptr<const BrdfTable>& brdf() const { return brdf_; }

 private:
  const std::shared_ptr<const BrdfTable> brdf_;
  mutable std::mutex mutex_;
  MaterialParams params_;
  std::shared_ptr<Texture> texture_;
  CorayTexture texture_handle_ = nullptr;  // one reference held (when not null)
};

}  // namespace coray
