#include "capi/texture.h"

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "capi/api_call.h"
#include "capi/desc_convert.h"
#include "image/file_read.h"
#include "image/image_read.h"

namespace coray {

Texture::Texture(std::shared_ptr<Device> device, MipPyramid pyramid)
    : DeviceChild(kType, std::move(device)), resource_(std::make_shared<TextureResource>()) {
  resource_->pyramid = std::make_shared<const MipPyramid>(std::move(pyramid));
}

std::shared_ptr<const TextureResource> Texture::resource() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return resource_;
}

void Texture::set_wrap(WrapMode wrap_u, WrapMode wrap_v) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (resource_->wrap_u == wrap_u && resource_->wrap_v == wrap_v) return;
  // Copies of resource_ are made only by resource(), under this mutex, or from
  // another copy; so a count of 1 means no scene holds it and none can start to.
  // The fence pairs with the release of the last other holder's decrement.
  if (resource_.use_count() != 1) {
    resource_ = std::make_shared<TextureResource>(*resource_);  // shares the pyramid; a scene keeps the old wrap
  }
  std::atomic_thread_fence(std::memory_order_acquire);
  resource_->wrap_u = wrap_u;
  resource_->wrap_v = wrap_v;
}

}  // namespace coray

using namespace coray;

namespace {

// The whole file, or ApiFailure(CORAY_ERROR_IO) naming the path and the reason:
// regular files only (a FIFO or a device is refused without blocking), within the
// device's max_file_bytes (image/file_read.h).
std::vector<uint8_t> read_file_bytes(const char* path) {
  try {
    return read_regular_file(path, "image file");
  } catch (const FileReadError& e) {
    fail(CORAY_ERROR_IO, "path: %s", e.what());  // the message starts with the path
  }
}

WrapMode wrap_from_c(const CorayTextureWrap& wrap, const char* argument) {  // by reference: see enum_value()
  switch (enum_value(wrap)) {
    case CORAY_TEXTURE_WRAP_REPEAT: return WrapMode::kRepeat;
    case CORAY_TEXTURE_WRAP_CLAMP: return WrapMode::kClamp;
    default:
      fail(CORAY_ERROR_INVALID_ARGUMENT, "%s = %d is not a CorayTextureWrap (0 repeat, 1 clamp)", argument,
           enum_value(wrap));
  }
}

void* make_texture_handle(std::shared_ptr<Device> device, MipPyramid pyramid) {
  return handle_create(std::make_shared<Texture>(std::move(device), std::move(pyramid)));
}

}  // namespace

extern "C" CORAY_API CorayStatus coray_texture_create_from_file(CorayDevice device, const char* path,
                                                                CorayTextureEncoding encoding,
                                                                CorayTexture* out_texture) {
  return api_call("coray_texture_create_from_file", [&](CallContext& call) {
    // An owning reference: building the pyramid takes a while.
    std::shared_ptr<Device> owner = call.get_shared<Device>(device, "device");
    Device& d = *owner;
    require_pointer(path, "path");
    require_pointer(out_texture, "out_texture");
    const int32_t encoding_value = enum_value(encoding);
    if (encoding_value != CORAY_TEXTURE_SRGB && encoding_value != CORAY_TEXTURE_LINEAR)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "encoding = %d is not a CorayTextureEncoding (0 srgb, 1 linear)",
           encoding_value);
    const ReadLimitsScope limits(d.read_limits());  // the file's size, the image's texels
    std::vector<uint8_t> bytes = read_file_bytes(path);
    ImageRGBA image;
    try {
      image = read_image_memory(bytes.data(), bytes.size(), path);
    } catch (const std::runtime_error& e) {
      fail(CORAY_ERROR_PARSE, "%s", e.what());  // the message starts with the path
    }
    MipPyramid pyramid;
    d.arena().execute([&] { pyramid = MipPyramid::build(image, static_cast<TextureEncoding>(encoding_value)); });
    *out_texture = static_cast<CorayTexture>(make_texture_handle(std::move(owner), std::move(pyramid)));
  });
}

extern "C" CORAY_API CorayStatus coray_texture_create_from_rgba32f(CorayDevice device, uint32_t width,
                                                                   uint32_t height, const float* rgba,
                                                                   size_t row_stride_bytes,
                                                                   CorayTexture* out_texture) {
  return api_call("coray_texture_create_from_rgba32f", [&](CallContext& call) {
    // An owning reference: building the pyramid takes a while.
    std::shared_ptr<Device> owner = call.get_shared<Device>(device, "device");
    Device& d = *owner;
    require_pointer(out_texture, "out_texture");
    if (width < 1 || height < 1)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "width = %u, height = %u: both must be at least 1", width, height);
    if (uint64_t(width) * height > kMaxImageTexels)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "width * height = %u * %u exceeds the limit of %zu texels", width, height,
           kMaxImageTexels);
    require_pointer(rgba, "rgba");
    const std::size_t packed = std::size_t(width) * 16;
    if (row_stride_bytes == 0) row_stride_bytes = packed;
    if (row_stride_bytes < packed)
      fail(CORAY_ERROR_INVALID_ARGUMENT, "row_stride_bytes = %zu is below 16 * width = %zu", row_stride_bytes,
           packed);
    std::vector<float> texels(std::size_t(width) * height * 4);
    const char* channel_names = "RGBA";
    for (uint32_t y = 0; y < height; ++y) {
      float* row = texels.data() + std::size_t(y) * width * 4;
      std::memcpy(row, reinterpret_cast<const uint8_t*>(rgba) + y * row_stride_bytes, packed);
      for (std::size_t i = 0; i < std::size_t(width) * 4; ++i)
        if (!std::isfinite(row[i]))
          fail(CORAY_ERROR_INVALID_ARGUMENT, "rgba texel (x = %zu, y = %u) channel %zu (%c) = %g is not finite",
               i / 4, y, i % 4, channel_names[i % 4], double(row[i]));
    }
    MipPyramid pyramid;
    d.arena().execute([&] { pyramid = MipPyramid::build_linear(int(width), int(height), texels.data()); });
    *out_texture = static_cast<CorayTexture>(make_texture_handle(std::move(owner), std::move(pyramid)));
  });
}

extern "C" CORAY_API CorayStatus coray_texture_set_wrap(CorayTexture texture, CorayTextureWrap wrap_u,
                                                        CorayTextureWrap wrap_v) {
  return api_call("coray_texture_set_wrap", [&](CallContext& call) {
    Texture& t = call.get<Texture>(texture, "texture");
    const WrapMode u = wrap_from_c(wrap_u, "wrap_u"), v = wrap_from_c(wrap_v, "wrap_v");
    t.set_wrap(u, v);
  });
}

extern "C" CORAY_API CorayStatus coray_texture_get_size(CorayTexture texture, uint32_t* out_width,
                                                        uint32_t* out_height, uint32_t* out_levels) {
  return api_call("coray_texture_get_size", [&](CallContext& call) {
    std::shared_ptr<const TextureResource> r = call.get<Texture>(texture, "texture").resource();
    if (out_width) *out_width = uint32_t(r->pyramid->width(0));
    if (out_height) *out_height = uint32_t(r->pyramid->height(0));
    if (out_levels) *out_levels = uint32_t(r->pyramid->level_count());
  });
}
