#include "capi/desc_convert.h"

#include <climits>
#include <cmath>
#include <cstring>

#include "capi/errors.h"

namespace coray {

// The C enums and the internal ones share their values (to_desc casts).
static_assert(int(MaterialType::kDielectric) == CORAY_MATERIAL_DIELECTRIC && int(MaterialType::kMirror) == CORAY_MATERIAL_MIRROR &&
              int(MaterialType::kTabulated) == CORAY_MATERIAL_TABULATED);
static_assert(int(LightType::kDirected) == CORAY_LIGHT_DIRECTED && int(LightType::kParallel) == CORAY_LIGHT_PARALLEL &&
              int(LightType::kSpot) == CORAY_LIGHT_SPOT && int(LightType::kGoniometric) == CORAY_LIGHT_GONIOMETRIC);
static_assert(int(CameraType::kThinLens) == CORAY_CAMERA_THIN_LENS);
static_assert(int(TonemapOperator::kClamp) == CORAY_TONEMAP_CLAMP && int(TonemapOperator::kExposure) == CORAY_TONEMAP_EXPOSURE);
static_assert(int(TonemapEncoding::kLinear) == CORAY_ENCODING_LINEAR && int(TonemapEncoding::kGamma) == CORAY_ENCODING_GAMMA);
static_assert(int(BuildQuality::kLow) == CORAY_BUILD_QUALITY_LOW && int(BuildQuality::kMedium) == CORAY_BUILD_QUALITY_MEDIUM &&
              int(BuildQuality::kHigh) == CORAY_BUILD_QUALITY_HIGH);

namespace {

// Where one field of a descriptor lies.
struct FieldSpan {
  std::size_t offset, bytes;
};
#define CORAY_FIELD(Desc, field) FieldSpan{offsetof(Desc, field), sizeof(Desc::field)}

// Copies the fields that lie wholly within `size` bytes from src to dst. Only those
// bytes of src (a caller's struct may be that small) and of dst are touched.
template <class Desc, std::size_t N>
void copy_fields(Desc& dst, const Desc& src, uint32_t size, const FieldSpan (&fields)[N]) {
  for (const FieldSpan& f : fields)
    if (f.offset + f.bytes <= size)
      std::memcpy(reinterpret_cast<char*>(&dst) + f.offset, reinterpret_cast<const char*>(&src) + f.offset,
                  f.bytes);
}

const FieldSpan kMaterialFields[] = {
    CORAY_FIELD(CorayMaterialDesc, type),         CORAY_FIELD(CorayMaterialDesc, diffuse),
    CORAY_FIELD(CorayMaterialDesc, specular),     CORAY_FIELD(CorayMaterialDesc, exponent),
    CORAY_FIELD(CorayMaterialDesc, ior),          CORAY_FIELD(CorayMaterialDesc, transmission),
    CORAY_FIELD(CorayMaterialDesc, opacity),      CORAY_FIELD(CorayMaterialDesc, emission),
    CORAY_FIELD(CorayMaterialDesc, diffuse_texture), CORAY_FIELD(CorayMaterialDesc, texture_alpha_is_opacity),
    CORAY_FIELD(CorayMaterialDesc, uv_scale),     CORAY_FIELD(CorayMaterialDesc, uv_offset),
};
const FieldSpan kLightFields[] = {
    CORAY_FIELD(CorayLightDesc, type),        CORAY_FIELD(CorayLightDesc, position),
    CORAY_FIELD(CorayLightDesc, direction),   CORAY_FIELD(CorayLightDesc, color),
    CORAY_FIELD(CorayLightDesc, intensity),   CORAY_FIELD(CorayLightDesc, inner_angle),
    CORAY_FIELD(CorayLightDesc, outer_angle), CORAY_FIELD(CorayLightDesc, exponent),
    CORAY_FIELD(CorayLightDesc, edge_u),      CORAY_FIELD(CorayLightDesc, edge_v),
    CORAY_FIELD(CorayLightDesc, radius),      CORAY_FIELD(CorayLightDesc, samples),
    CORAY_FIELD(CorayLightDesc, up),          CORAY_FIELD(CorayLightDesc, angular_radius),
    CORAY_FIELD(CorayLightDesc, limb_darkening),
};
const FieldSpan kCameraFields[] = {
    CORAY_FIELD(CorayCameraDesc, type),    CORAY_FIELD(CorayCameraDesc, position),
    CORAY_FIELD(CorayCameraDesc, look_at), CORAY_FIELD(CorayCameraDesc, up),
    CORAY_FIELD(CorayCameraDesc, vertical_fov_degrees), CORAY_FIELD(CorayCameraDesc, aperture_radius),
    CORAY_FIELD(CorayCameraDesc, focus_distance),
};
const FieldSpan kSettingsFields[] = {
    CORAY_FIELD(CorayRenderSettings, samples_per_pixel), CORAY_FIELD(CorayRenderSettings, max_depth),
    CORAY_FIELD(CorayRenderSettings, seed),              CORAY_FIELD(CorayRenderSettings, background),
    CORAY_FIELD(CorayRenderSettings, ambient),           CORAY_FIELD(CorayRenderSettings, width),
    CORAY_FIELD(CorayRenderSettings, height),            CORAY_FIELD(CorayRenderSettings, aa_mode),
    CORAY_FIELD(CorayRenderSettings, image_width),       CORAY_FIELD(CorayRenderSettings, image_height),
    CORAY_FIELD(CorayRenderSettings, window_x),          CORAY_FIELD(CorayRenderSettings, window_y),
};
const FieldSpan kTonemapFields[] = {
    CORAY_FIELD(CorayTonemapDesc, op),          CORAY_FIELD(CorayTonemapDesc, key),
    CORAY_FIELD(CorayTonemapDesc, white),       CORAY_FIELD(CorayTonemapDesc, log_average),
    CORAY_FIELD(CorayTonemapDesc, exposure_ev), CORAY_FIELD(CorayTonemapDesc, encoding),
    CORAY_FIELD(CorayTonemapDesc, gamma),       CORAY_FIELD(CorayTonemapDesc, dither),
};
const FieldSpan kStatsFields[] = {
    CORAY_FIELD(CorayRenderStats, seconds),     CORAY_FIELD(CorayRenderStats, primary_rays),
    CORAY_FIELD(CorayRenderStats, shadow_rays), CORAY_FIELD(CorayRenderStats, secondary_rays),
    CORAY_FIELD(CorayRenderStats, visibility_rays), CORAY_FIELD(CorayRenderStats, refined_pixels),
};
#undef CORAY_FIELD

// The caller's descriptor completed with defaults for the fields it lacks.
template <class Desc, std::size_t N>
Desc complete(const Desc& input, const Desc& defaults, const FieldSpan (&fields)[N]) {
  Desc full = defaults;
  copy_fields(full, input, input.struct_size, fields);
  full.struct_size = sizeof(Desc);
  return full;
}

void copy3(float* dst, const float* src) { std::memcpy(dst, src, 3 * sizeof(float)); }

uint32_t require_flag(uint32_t value, const char* field) {
  if (value > 1) fail(CORAY_ERROR_INVALID_ARGUMENT, "%s = %u: must be 0 or 1", field, value);
  return value;
}

int to_int(uint32_t value, const char* field) {
  if (value > uint32_t(INT_MAX)) fail(CORAY_ERROR_INVALID_ARGUMENT, "%s = %u is too large", field, value);
  return int(value);
}

// The full descriptors of the internal defaults, built once.
template <class Desc>
Desc zeroed() {
  Desc d;
  std::memset(&d, 0, sizeof d);
  d.struct_size = sizeof(Desc);
  return d;
}

}  // namespace

void require_struct_size(uint32_t size, const char* argument, const char* type_name, std::size_t full_size) {
  if (size < kMinDescSize)
    fail(CORAY_ERROR_INVALID_ARGUMENT, "%s->struct_size = %u is too small (set it to sizeof(%s) = %zu)", argument,
         size, type_name, full_size);
}

// ---- Materials ------------------------------------------------------------------

MaterialParams material_params_from_desc(const CorayMaterialDesc& input, CorayTexture* texture) {
  CorayMaterialDesc defaults = zeroed<CorayMaterialDesc>();
  material_desc_from_params(MaterialParams{}, nullptr, &defaults);
  const CorayMaterialDesc d = complete(input, defaults, kMaterialFields);
  MaterialParams p;
  switch (enum_value(d.type)) {
    case CORAY_MATERIAL_PHONG: p.type = MaterialType::kPhong; break;
    case CORAY_MATERIAL_MIRROR: p.type = MaterialType::kMirror; break;
    case CORAY_MATERIAL_DIELECTRIC: p.type = MaterialType::kDielectric; break;
    case CORAY_MATERIAL_TABULATED: p.type = MaterialType::kTabulated; break;
    default:
      fail(CORAY_ERROR_INVALID_ARGUMENT,
           "type = %d is not a CorayMaterialType (0 phong, 1 mirror, 2 dielectric, 3 tabulated)",
           enum_value(d.type));
  }
  copy3(p.diffuse, d.diffuse);
  copy3(p.specular, d.specular);
  p.exponent = d.exponent;
  p.ior = d.ior;
  copy3(p.transmission, d.transmission);
  p.opacity = d.opacity;
  copy3(p.emission, d.emission);
  p.diffuse_texture = d.diffuse_texture ? 0 : -1;
  p.texture_alpha_is_opacity = require_flag(d.texture_alpha_is_opacity, "texture_alpha_is_opacity") != 0;
  std::memcpy(p.uv_scale, d.uv_scale, sizeof p.uv_scale);
  std::memcpy(p.uv_offset, d.uv_offset, sizeof p.uv_offset);
  *texture = d.diffuse_texture;
  return p;
}

void material_desc_from_params(const MaterialParams& p, CorayTexture texture, CorayMaterialDesc* out) {
  CorayMaterialDesc d = zeroed<CorayMaterialDesc>();
  d.type = static_cast<CorayMaterialType>(p.type);
  copy3(d.diffuse, p.diffuse);
  copy3(d.specular, p.specular);
  d.exponent = p.exponent;
  d.ior = p.ior;
  copy3(d.transmission, p.transmission);
  d.opacity = p.opacity;
  copy3(d.emission, p.emission);
  d.diffuse_texture = texture;
  d.texture_alpha_is_opacity = p.texture_alpha_is_opacity ? 1 : 0;
  std::memcpy(d.uv_scale, p.uv_scale, sizeof d.uv_scale);
  std::memcpy(d.uv_offset, p.uv_offset, sizeof d.uv_offset);
  copy_fields(*out, d, out->struct_size, kMaterialFields);
}

// ---- Lights ---------------------------------------------------------------------

LightParams light_params_from_desc(const CorayLightDesc& input) {
  CorayLightDesc defaults = zeroed<CorayLightDesc>();
  light_desc_from_params(LightParams{}, &defaults);
  const CorayLightDesc d = complete(input, defaults, kLightFields);
  LightParams p;
  switch (enum_value(d.type)) {
    case CORAY_LIGHT_OMNI: p.type = LightType::kOmni; break;
    case CORAY_LIGHT_SPOT: p.type = LightType::kSpot; break;
    case CORAY_LIGHT_PARALLEL: p.type = LightType::kParallel; break;
    case CORAY_LIGHT_DIRECTED: p.type = LightType::kDirected; break;
    case CORAY_LIGHT_LINEAR: p.type = LightType::kLinear; break;
    case CORAY_LIGHT_DISK: p.type = LightType::kDisk; break;
    case CORAY_LIGHT_RECTANGLE: p.type = LightType::kRectangle; break;
    case CORAY_LIGHT_GONIOMETRIC: p.type = LightType::kGoniometric; break;
    default:
      fail(CORAY_ERROR_INVALID_ARGUMENT,
           "type = %d is not a CorayLightType (0 omni, 1 spot, 2 parallel, 3 directed, 4 linear, 5 disk, 6 rectangle, "
           "7 goniometric)",
           enum_value(d.type));
  }
  copy3(p.position, d.position);
  copy3(p.direction, d.direction);
  copy3(p.color, d.color);
  p.intensity = d.intensity;
  p.inner_angle = d.inner_angle;
  p.outer_angle = d.outer_angle;
  p.exponent = d.exponent;
  copy3(p.edge_u, d.edge_u);
  copy3(p.edge_v, d.edge_v);
  p.radius = d.radius;
  p.samples = d.samples;
  copy3(p.up, d.up);
  p.angular_radius = d.angular_radius;
  p.limb_darkening = d.limb_darkening;
  return p;
}

void light_desc_from_params(const LightParams& p, CorayLightDesc* out) {
  CorayLightDesc d = zeroed<CorayLightDesc>();
  d.type = static_cast<CorayLightType>(p.type);
  copy3(d.position, p.position);
  copy3(d.direction, p.direction);
  copy3(d.color, p.color);
  d.intensity = p.intensity;
  d.inner_angle = p.inner_angle;
  d.outer_angle = p.outer_angle;
  d.exponent = p.exponent;
  copy3(d.edge_u, p.edge_u);
  copy3(d.edge_v, p.edge_v);
  d.radius = p.radius;
  d.samples = p.samples;
  copy3(d.up, p.up);
  d.angular_radius = p.angular_radius;
  d.limb_darkening = p.limb_darkening;
  copy_fields(*out, d, out->struct_size, kLightFields);
}

// ---- Cameras --------------------------------------------------------------------

CameraParams camera_params_from_desc(const CorayCameraDesc& input) {
  CorayCameraDesc defaults = zeroed<CorayCameraDesc>();
  camera_desc_from_params(CameraParams{}, &defaults);
  const CorayCameraDesc d = complete(input, defaults, kCameraFields);
  CameraParams p;
  switch (enum_value(d.type)) {
    case CORAY_CAMERA_PINHOLE: p.type = CameraType::kPinhole; break;
    case CORAY_CAMERA_THIN_LENS: p.type = CameraType::kThinLens; break;
    default:
      fail(CORAY_ERROR_INVALID_ARGUMENT, "type = %d is not a CorayCameraType (0 pinhole, 1 thin lens)",
           enum_value(d.type));
  }
  copy3(p.position, d.position);
  copy3(p.look_at, d.look_at);
  copy3(p.up, d.up);
  p.vertical_fov_degrees = d.vertical_fov_degrees;
  p.aperture_radius = d.aperture_radius;
  p.focus_distance = d.focus_distance;
  return p;
}

void camera_desc_from_params(const CameraParams& p, CorayCameraDesc* out) {
  CorayCameraDesc d = zeroed<CorayCameraDesc>();
  d.type = static_cast<CorayCameraType>(p.type);
  copy3(d.position, p.position);
  copy3(d.look_at, p.look_at);
  copy3(d.up, p.up);
  d.vertical_fov_degrees = p.vertical_fov_degrees;
  d.aperture_radius = p.aperture_radius;
  d.focus_distance = p.focus_distance;
  copy_fields(*out, d, out->struct_size, kCameraFields);
}

// ---- Render settings and statistics ---------------------------------------------

RenderParams render_params_from_settings(const CorayRenderSettings& input) {
  CorayRenderSettings defaults = zeroed<CorayRenderSettings>();
  render_settings_from_params(RenderParams{}, &defaults);
  const CorayRenderSettings s = complete(input, defaults, kSettingsFields);
  RenderParams p;
  p.samples_per_pixel = to_int(s.samples_per_pixel, "samples_per_pixel");
  p.max_depth = to_int(s.max_depth, "max_depth");
  p.seed = s.seed;
  copy3(p.background, s.background);
  copy3(p.ambient, s.ambient);
  p.width = to_int(s.width, "width");
  p.height = to_int(s.height, "height");
  // Out-of-range values are kept, for check_render_params to name.
  p.aa_mode = AaMode(s.aa_mode);
  p.image_width = to_int(s.image_width, "image_width");
  p.image_height = to_int(s.image_height, "image_height");
  p.window_x = to_int(s.window_x, "window_x");
  p.window_y = to_int(s.window_y, "window_y");
  return p;
}

void render_settings_from_params(const RenderParams& p, CorayRenderSettings* out) {
  CorayRenderSettings s = zeroed<CorayRenderSettings>();
  s.samples_per_pixel = uint32_t(p.samples_per_pixel);
  s.max_depth = uint32_t(p.max_depth);
  s.seed = p.seed;
  copy3(s.background, p.background);
  copy3(s.ambient, p.ambient);
  s.width = uint32_t(p.width);
  s.height = uint32_t(p.height);
  s.aa_mode = uint32_t(p.aa_mode);
  s.image_width = uint32_t(p.image_width);
  s.image_height = uint32_t(p.image_height);
  s.window_x = uint32_t(p.window_x);
  s.window_y = uint32_t(p.window_y);
  copy_fields(*out, s, out->struct_size, kSettingsFields);
}

void render_stats_to_c(const RenderStats& stats, CorayRenderStats* out) {
  CorayRenderStats s = zeroed<CorayRenderStats>();
  s.seconds = stats.seconds;
  s.primary_rays = stats.primary_rays;
  s.shadow_rays = stats.shadow_rays;
  s.secondary_rays = stats.secondary_rays;
  s.visibility_rays = stats.visibility_rays;
  s.refined_pixels = stats.refined_pixels;
  copy_fields(*out, s, out->struct_size, kStatsFields);
}

// ---- Tone mapping ---------------------------------------------------------------

TonemapSettings tonemap_from_desc(const CorayTonemapDesc& input) {
  CorayTonemapDesc defaults = zeroed<CorayTonemapDesc>();
  tonemap_desc_from_settings(TonemapSettings{}, &defaults);
  const CorayTonemapDesc d = complete(input, defaults, kTonemapFields);
  TonemapSettings t;
  switch (enum_value(d.op)) {
    case CORAY_TONEMAP_REINHARD: t.op = TonemapOperator::kReinhard; break;
    case CORAY_TONEMAP_EXPOSURE: t.op = TonemapOperator::kExposure; break;
    case CORAY_TONEMAP_CLAMP: t.op = TonemapOperator::kClamp; break;
    default:
      fail(CORAY_ERROR_INVALID_ARGUMENT,
           "op = %d is not a CorayTonemapOperator (0 reinhard, 1 exposure, 2 clamp)", enum_value(d.op));
  }
  switch (enum_value(d.encoding)) {
    case CORAY_ENCODING_SRGB: t.encoding = TonemapEncoding::kSrgb; break;
    case CORAY_ENCODING_GAMMA: t.encoding = TonemapEncoding::kGamma; break;
    case CORAY_ENCODING_LINEAR: t.encoding = TonemapEncoding::kLinear; break;
    default:
      fail(CORAY_ERROR_INVALID_ARGUMENT, "encoding = %d is not a CorayOutputEncoding (0 srgb, 1 gamma, 2 linear)",
           enum_value(d.encoding));
  }
  if (!(std::isfinite(d.key) && d.key > 0.0f))
    fail(CORAY_ERROR_INVALID_ARGUMENT, "key = %g must be finite and > 0", double(d.key));
  if (std::isnan(d.white)) fail(CORAY_ERROR_INVALID_ARGUMENT, "white = nan (<= 0: auto, +inf: no burn-out)");
  if (!std::isfinite(d.log_average))
    fail(CORAY_ERROR_INVALID_ARGUMENT, "log_average = %g is not finite", double(d.log_average));
  if (!std::isfinite(d.exposure_ev))
    fail(CORAY_ERROR_INVALID_ARGUMENT, "exposure_ev = %g is not finite", double(d.exposure_ev));
  if (!(std::isfinite(d.gamma) && d.gamma > 0.0f))
    fail(CORAY_ERROR_INVALID_ARGUMENT, "gamma = %g must be finite and > 0", double(d.gamma));
  t.key = d.key;
  t.white = d.white;
  t.log_average = d.log_average;
  t.exposure_ev = d.exposure_ev;
  t.gamma = d.gamma;
  t.dither = require_flag(d.dither, "dither") != 0;
  return t;
}

void tonemap_desc_from_settings(const TonemapSettings& t, CorayTonemapDesc* out) {
  CorayTonemapDesc d = zeroed<CorayTonemapDesc>();
  d.op = static_cast<CorayTonemapOperator>(t.op);
  d.key = t.key;
  d.white = t.white;
  d.log_average = t.log_average;
  d.exposure_ev = t.exposure_ev;
  d.encoding = static_cast<CorayOutputEncoding>(t.encoding);
  d.gamma = t.gamma;
  d.dither = t.dither ? 1 : 0;
  copy_fields(*out, d, out->struct_size, kTonemapFields);
}

BuildQuality build_quality_from_c(const CorayBuildQuality& quality, const char* argument) {
  switch (enum_value(quality)) {
    case CORAY_BUILD_QUALITY_LOW: return BuildQuality::kLow;
    case CORAY_BUILD_QUALITY_MEDIUM: return BuildQuality::kMedium;
    case CORAY_BUILD_QUALITY_HIGH: return BuildQuality::kHigh;
    default:
      fail(CORAY_ERROR_INVALID_ARGUMENT, "%s = %d is not a CorayBuildQuality (0 low, 1 medium, 2 high)", argument,
           enum_value(quality));
  }
}

}  // namespace coray
