// CorayLight: a value object holding LightParams. Scenes copy it at their commit, so
// a change shows in a scene only after that scene's next commit. A light made from an
// IES file keeps its photometry (shared, immutable) across coray_light_set().
#pragma once
#include <memory>
#include <mutex>

#include "capi/device.h"
#include "light/lights.h"

namespace coray {

class Light final : public DeviceChild {
 public:
  static constexpr ObjectType kType = ObjectType::kLight;
  Light(std::shared_ptr<Device> device, const LightParams& params)
      : DeviceChild(kType, std::move(device)), params_(params), photometry_(params.photometry) {}

  // params must have passed check_light().
  void set(const LightParams& params) {
    std::lock_guard<std::mutex> lock(mutex_);
    params_ = params;
  }
  LightParams get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return params_;
  }
  // The photometry it was created with (null for lights not made from IES data); it
  // never changes.
  const std::shared_ptr<const Photometry>& photometry() const { return photometry_; }

 private:
  mutable std::mutex mutex_;
  LightParams params_;
  const std::shared_ptr<const Photometry> photometry_;
};

// Converts and validates desc (NULL: the defaults of `default_type`); a goniometric
// light gets `photometry` (null: check_light() reports it missing). Throws ApiFailure
// naming the bad field.
LightParams light_params_from_c(const CorayLightDesc* desc, LightType default_type = LightType::kOmni,
                                const std::shared_ptr<const Photometry>& photometry = nullptr);

}  // namespace coray
