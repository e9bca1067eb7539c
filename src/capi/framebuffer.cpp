#include "capi/framebuffer.h"

#include <stdexcept>
#include <vector>

#include "capi/api_call.h"
#include "capi/desc_convert.h"
#include "image/image_io.h"
#include "image/tonemap.h"

namespace coray {

static_assert(uint32_t(CORAY_PLANE_DEPTH) == kAovDepth && uint32_t(CORAY_PLANE_NORMAL) == kAovNormal &&
                  uint32_t(CORAY_PLANE_ALBEDO) == kAovAlbedo && uint32_t(CORAY_PLANE_PRIMITIVE_ID) == kAovPrimitiveId,
              "the C plane bits are the FramebufferAov bits");

FramebufferObject::Writer::Writer(FramebufferObject& object) : lock_(object.lock_) {
  if (!lock_.try_lock())
    fail(CORAY_ERROR_INVALID_OPERATION,
         "framebuffer is in use by another thread (a render into it, or tone mapping or writing it)");
}

FramebufferObject::Reader::Reader(FramebufferObject& object) : lock_(object.lock_) {
  if (!lock_.try_lock_shared())
    fail(CORAY_ERROR_INVALID_OPERATION, "framebuffer is being rendered into by another thread");
}

}  // namespace coray

using namespace coray;

namespace {

constexpr uint32_t kMaxSide = 65536;
constexpr uint32_t kAllPlanes = CORAY_PLANE_DEPTH | CORAY_PLANE_NORMAL | CORAY_PLANE_ALBEDO | CORAY_PLANE_PRIMITIVE_ID;

// desc (NULL: defaults) as TonemapSettings, rows in parallel.
TonemapSettings tonemap_settings_from_c(const CorayTonemapDesc* desc) {
  TonemapSettings settings;
  if (desc) {
    require_struct_size(desc->struct_size, "desc", "CorayTonemapDesc", sizeof(CorayTonemapDesc));
    settings = tonemap_from_desc(*desc);
  }
  settings.parallel = true;
  return settings;
}

void tonemap_into(FramebufferObject& object, TonemapSettings settings, uint8_t* dst, std::size_t stride) {
  const Framebuffer& fb = object.framebuffer();
  const RgbaImageView view{fb.rgba(), fb.width(), fb.height(), fb.rgba_stride()};
  settings.kernels = object.device().kernels().tonemap;  // the device's ISA, as every call
  settings.blocks = object.reusable_blocks();  // the render's statistics, when still valid
  object.device().arena().execute([&] { tonemap_to_rgba8(view, settings, dst, stride); });
}

const char* plane_name(int32_t plane) {
  switch (plane) {
    case CORAY_PLANE_DEPTH: return "depth";
    case CORAY_PLANE_NORMAL: return "normal";
    case CORAY_PLANE_ALBEDO: return "albedo";
    case CORAY_PLANE_PRIMITIVE_ID: return "primitive id";
    default: return "rgba";
  }
}

}  // namespace

extern "C" CORAY_API CorayStatus coray_framebuffer_create(CorayDevice device, uint32_t width, uint32_t height,
                                                          uint32_t aovs, CorayFramebuffer* out_framebuffer) {
  return api_call("coray_framebuffer_create", [&](CallContext& call) {
    call.get<Device>(device, "device");
    require_pointer(out_framebuffer, "out_framebuffer");
    if (width < 1 || width > kMaxSide)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "width = %u is outside 1..%u", width, kMaxSide);
    if (height < 1 || height > kMaxSide)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "height = %u is outside 1..%u", height, kMaxSide);
    if (aovs & ~kAllPlanes)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "aovs = 0x%x has unknown bits 0x%x", aovs, aovs & ~kAllPlanes);
    auto object = std::make_shared<FramebufferObject>(call.get_shared<Device>(device, "device"), int(width),
                                                      int(height), aovs);
    *out_framebuffer = static_cast<CorayFramebuffer>(handle_create(std::move(object)));
  });
}

extern "C" CORAY_API CorayStatus coray_framebuffer_get_size(CorayFramebuffer framebuffer, uint32_t* out_width,
                                                            uint32_t* out_height, uint32_t* out_aovs) {
  return api_call("coray_framebuffer_get_size", [&](CallContext& call) {
    Framebuffer& fb = call.get<FramebufferObject>(framebuffer, "framebuffer").framebuffer();
    if (out_width) *out_width = uint32_t(fb.width());
    if (out_height) *out_height = uint32_t(fb.height());
    if (out_aovs) *out_aovs = fb.aovs();
  });
}

extern "C" CORAY_API CorayStatus coray_framebuffer_map(CorayFramebuffer framebuffer, CorayFramebufferPlane plane,
                                                       void** out_data, size_t* out_row_stride_bytes) {
  return api_call("coray_framebuffer_map", [&](CallContext& call) {
    FramebufferObject& object = call.get<FramebufferObject>(framebuffer, "framebuffer");
    Framebuffer& fb = object.framebuffer();
    require_pointer(out_data, "out_data");
    require_pointer(out_row_stride_bytes, "out_row_stride_bytes");
    void* data = nullptr;
    std::size_t stride = 0;
    const int32_t plane_value = enum_value(plane);
    switch (plane_value) {
      case CORAY_PLANE_RGBA:
        data = fb.rgba();
        stride = fb.rgba_stride() * sizeof(float);
        object.rgba_mapped();  // writable from now on: the render's statistics are not trusted
        break;
      case CORAY_PLANE_DEPTH: data = fb.depth(); stride = fb.depth_stride() * sizeof(float); break;
      case CORAY_PLANE_NORMAL: data = fb.normal(); stride = fb.normal_stride() * sizeof(float); break;
      case CORAY_PLANE_ALBEDO: data = fb.albedo(); stride = fb.albedo_stride() * sizeof(float); break;
      case CORAY_PLANE_PRIMITIVE_ID:
        data = fb.primitive_id();
        stride = fb.primitive_id_stride() * sizeof(uint32_t);
        break;
      default:
        fail(CORAY_ERROR_INVALID_ARGUMENT,
             "plane = %d is not a CorayFramebufferPlane (0 rgba, 1 depth, 2 normal, 4 albedo, 8 primitive id)",
             plane_value);
    }
    if (!data)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "plane = %d: the framebuffer has no %s plane (aovs = 0x%x)", plane_value,
           plane_name(plane_value), fb.aovs());
    *out_data = data;
    *out_row_stride_bytes = stride;
  });
}

extern "C" CORAY_API void coray_tonemap_desc_init(CorayTonemapDesc* desc) {
  init_desc_within_caller_size(desc, [](CorayTonemapDesc& d) {
    tonemap_desc_from_settings(TonemapSettings{}, &d);
  });
}

extern "C" CORAY_API CorayStatus coray_framebuffer_tonemap_rgba8(CorayFramebuffer framebuffer,
                                                                 const CorayTonemapDesc* desc, uint8_t* dst,
                                                                 size_t dst_row_stride_bytes) {
  return api_call("coray_framebuffer_tonemap_rgba8", [&](CallContext& call) {
    // An owning reference: tone mapping and writing take a while.
    std::shared_ptr<FramebufferObject> owner = call.get_shared<FramebufferObject>(framebuffer, "framebuffer");
    FramebufferObject& object = *owner;
    const TonemapSettings settings = tonemap_settings_from_c(desc);
    require_pointer(dst, "dst");
    const std::size_t packed = std::size_t(object.framebuffer().width()) * 4;
    if (dst_row_stride_bytes == 0) dst_row_stride_bytes = packed;
    if (dst_row_stride_bytes < packed)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "dst_row_stride_bytes = %zu is below 4 * width = %zu",
           dst_row_stride_bytes, packed);
    FramebufferObject::Reader reader(object);
    tonemap_into(object, settings, dst, dst_row_stride_bytes);
  });
}

extern "C" CORAY_API CorayStatus coray_framebuffer_write_exr(CorayFramebuffer framebuffer, const char* path,
                                                             uint32_t flags) {
  return api_call("coray_framebuffer_write_exr", [&](CallContext& call) {
    // An owning reference: tone mapping and writing take a while.
    std::shared_ptr<FramebufferObject> owner = call.get_shared<FramebufferObject>(framebuffer, "framebuffer");
    FramebufferObject& object = *owner;
    require_pointer(path, "path");
    const uint32_t known = CORAY_EXR_FLOAT | CORAY_EXR_AOVS;
    if (flags & ~known) fail(CORAY_ERROR_INVALID_ARGUMENT, "flags = 0x%x has unknown bits 0x%x", flags, flags & ~known);
    const ExrPixelType type = (flags & CORAY_EXR_FLOAT) ? ExrPixelType::kFloat : ExrPixelType::kHalf;
    FramebufferObject::Reader reader(object);
    const Framebuffer& fb = object.framebuffer();
    try {
      if (flags & CORAY_EXR_AOVS) write_exr(path, fb, type);
      else write_exr(path, fb.rgba(), fb.width(), fb.height(), type, fb.rgba_stride());
    } catch (const std::runtime_error& e) {
      fail(CORAY_ERROR_IO, "%s", e.what());  // the message starts with the path
    }
  });
}

extern "C" CORAY_API CorayStatus coray_framebuffer_write_png(CorayFramebuffer framebuffer, const char* path,
                                                             const CorayTonemapDesc* desc) {
  return api_call("coray_framebuffer_write_png", [&](CallContext& call) {
    // An owning reference: tone mapping and writing take a while.
    std::shared_ptr<FramebufferObject> owner = call.get_shared<FramebufferObject>(framebuffer, "framebuffer");
    FramebufferObject& object = *owner;
    require_pointer(path, "path");
    const TonemapSettings settings = tonemap_settings_from_c(desc);
    const Framebuffer& fb = object.framebuffer();
    std::vector<uint8_t> rgba8(std::size_t(fb.width()) * fb.height() * 4);
    {
      FramebufferObject::Reader reader(object);
      tonemap_into(object, settings, rgba8.data(), std::size_t(fb.width()) * 4);
    }
    try {
      write_png(path, rgba8.data(), fb.width(), fb.height());
    } catch (const std::runtime_error& e) {
      fail(CORAY_ERROR_IO, "%s", e.what());
    }
  });
}
