// C descriptors <-> the internal parameter structs (MaterialParams, LightParams,
// CameraParams, RenderParams, TonemapSettings, RenderStats), and the C build quality
// <-> the builder's.
//
// Every descriptor starts with uint32_t struct_size, so that fields can be appended
// without breaking the ABI. On input, a field is read only when it lies wholly within
// struct_size; the others take their defaults, so a caller compiled against an older,
// smaller struct keeps working. On output, only fields wholly within struct_size are
// written. Bytes beyond struct_size are never touched, in either direction.
//
// The defaults of the *_desc_init() functions are those of the internal structs, so
// the two never disagree.
//
// The *_from_desc functions check what the internal check_* functions cannot see
// (enum values, 0/1 flags, integers too large for the internal type) and throw
// ApiFailure(CORAY_ERROR_INVALID_ARGUMENT) naming the field; the physical checks are
// check_material/check_light/check_camera/check_render_params.
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "accel/bsp_builder_sah.h"
#include "coray/coray.h"
#include "image/tonemap.h"
#include "light/lights.h"
#include "material/material.h"
#include "render/render_params.h"
#include "render/renderer.h"

namespace coray {

// The value of an enum received from C as a plain integer. A C caller may pass any
// int (-1, say), which is outside the value range of the C++ enum; reading its bytes
// instead of the enum object keeps that defined (UBSan's -fsanitize=enum agrees).
template <class Enum>
int32_t enum_value(const Enum& value) {
  static_assert(sizeof(Enum) == sizeof(int32_t), "the C enums are 32 bits (their _FORCE32 member)");
  int32_t v;
  std::memcpy(&v, &value, sizeof v);
  return v;
}

// The smallest struct_size accepted: struct_size plus the first field.
constexpr uint32_t kMinDescSize = 8;

// The number of bytes a *_desc_init() call fills (coray.h, "Descriptors"): the
// caller's struct_size when it names an older, smaller struct, else the whole struct.
constexpr uint32_t desc_init_size(uint32_t caller_size, std::size_t full_size) {
  return caller_size >= kMinDescSize && caller_size < full_size ? caller_size : uint32_t(full_size);
}

// The body of every *_desc_init(): fill(full) writes the defaults into a whole,
// zeroed struct; the caller's struct receives its first desc_init_size() bytes, and
// nothing past them is touched. NULL is a no-op.
template <class Desc, class Fill>
void init_desc_within_caller_size(Desc* desc, Fill&& fill) {
  if (!desc) return;
  const uint32_t size = desc_init_size(desc->struct_size, sizeof(Desc));
  Desc full;
  std::memset(&full, 0, sizeof full);
  full.struct_size = sizeof(Desc);
  fill(full);
  full.struct_size = size;
  std::memcpy(desc, &full, size);
}

// Throws ApiFailure(INVALID_ARGUMENT) "<argument>->struct_size = N is too small ..."
// when size < kMinDescSize.
void require_struct_size(uint32_t size, const char* argument, const char* type_name, std::size_t full_size);

// diffuse_texture becomes 0 when desc has a texture (the caller resolves the handle,
// returned in *texture) and -1 otherwise.
MaterialParams material_params_from_desc(const CorayMaterialDesc& desc, CorayTexture* texture);
// Writes params (and the borrowed texture handle) into *out, within out->struct_size.
void material_desc_from_params(const MaterialParams& params, CorayTexture texture, CorayMaterialDesc* out);

LightParams light_params_from_desc(const CorayLightDesc& desc);
void light_desc_from_params(const LightParams& params, CorayLightDesc* out);

CameraParams camera_params_from_desc(const CorayCameraDesc& desc);
void camera_desc_from_params(const CameraParams& params, CorayCameraDesc* out);

RenderParams render_params_from_settings(const CorayRenderSettings& settings);
void render_settings_from_params(const RenderParams& params, CorayRenderSettings* out);

// Also validates the values (there is no internal check function for tone mapping).
TonemapSettings tonemap_from_desc(const CorayTonemapDesc& desc);
void tonemap_desc_from_settings(const TonemapSettings& settings, CorayTonemapDesc* out);

void render_stats_to_c(const RenderStats& stats, CorayRenderStats* out);

// The builder's level of a CorayBuildQuality received from C; throws
// ApiFailure(INVALID_ARGUMENT) "<argument> = N is not a CorayBuildQuality (...)" for
// any other value. The two enums share their values.
BuildQuality build_quality_from_c(const CorayBuildQuality& quality, const char* argument);  // by reference: see enum_value()
inline CorayBuildQuality build_quality_to_c(BuildQuality quality) { return CorayBuildQuality(quality); }

}  // namespace coray
