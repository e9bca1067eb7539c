#include "texture/framebuffer.h"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>

namespace coray {

namespace {
// Elements per row such that a row of `count` elements of `elem` bytes fills whole
// 64-byte lines.
std::size_t padded_stride(std::size_t count, std::size_t elem) {
  const std::size_t per_line = Framebuffer::kRowAlignment / elem;
  return (count + per_line - 1) / per_line * per_line;
}
}  // namespace

void Framebuffer::FreeAligned::operator()(void* p) const { std::free(p); }

Framebuffer::Framebuffer(int width, int height, uint32_t aovs) : width_(width), height_(height), aovs_(aovs & kAovAll) {
  if (width < 1 || height < 1)
    throw std::invalid_argument("framebuffer size " + std::to_string(width) + "x" + std::to_string(height) +
                                " is not at least 1x1");
  const std::size_t w = std::size_t(width), h = std::size_t(height);
  rgba_stride_ = padded_stride(4 * w, sizeof(float));
  std::size_t bytes = rgba_stride_ * h * sizeof(float);
  std::size_t off_depth = 0, off_normal = 0, off_albedo = 0, off_id = 0;
  if (aovs_ & kAovDepth) {
    depth_stride_ = padded_stride(w, sizeof(float));
    off_depth = bytes;
    bytes += depth_stride_ * h * sizeof(float);
  }
  if (aovs_ & kAovNormal) {
    normal_stride_ = padded_stride(3 * w, sizeof(float));
    off_normal = bytes;
    bytes += normal_stride_ * h * sizeof(float);
  }
  if (aovs_ & kAovAlbedo) {
    albedo_stride_ = padded_stride(3 * w, sizeof(float));
    off_albedo = bytes;
    bytes += albedo_stride_ * h * sizeof(float);
  }
  if (aovs_ & kAovPrimitiveId) {
    primitive_id_stride_ = padded_stride(w, sizeof(uint32_t));
    off_id = bytes;
    bytes += primitive_id_stride_ * h * sizeof(uint32_t);
  }
  // 10 floats per pixel at most, padded: overflow only for absurd sizes (> 2^58 pixels
  // is impossible with int sizes, but size_t may be 32-bit elsewhere).
  if (bytes / h / 4 < w) throw std::invalid_argument("framebuffer size overflows");
  void* p = std::aligned_alloc(kRowAlignment, bytes);
  if (!p) throw std::bad_alloc();
  storage_.reset(static_cast<std::byte*>(p));
  std::byte* base = storage_.get();
  rgba_ = reinterpret_cast<float*>(base);
  if (aovs_ & kAovDepth) depth_ = reinterpret_cast<float*>(base + off_depth);
  if (aovs_ & kAovNormal) normal_ = reinterpret_cast<float*>(base + off_normal);
  if (aovs_ & kAovAlbedo) albedo_ = reinterpret_cast<float*>(base + off_albedo);
  if (aovs_ & kAovPrimitiveId) primitive_id_ = reinterpret_cast<uint32_t*>(base + off_id);
  clear();
}

Framebuffer::Framebuffer(Framebuffer&&) noexcept = default;
Framebuffer& Framebuffer::operator=(Framebuffer&&) noexcept = default;
Framebuffer::~Framebuffer() = default;

void Framebuffer::clear() {
  const std::size_t h = std::size_t(height_);
  std::fill_n(rgba_, rgba_stride_ * h, 0.0f);
  if (depth_) std::fill_n(depth_, depth_stride_ * h, std::numeric_limits<float>::infinity());
  if (normal_) std::fill_n(normal_, normal_stride_ * h, 0.0f);
  if (albedo_) std::fill_n(albedo_, albedo_stride_ * h, 0.0f);
  if (primitive_id_) std::fill_n(primitive_id_, primitive_id_stride_ * h, kInvalidPrimitiveId);
}

TileRect Framebuffer::tile(int index) const {
  if (index < 0 || index >= tile_count())
    throw std::out_of_range("tile index " + std::to_string(index) + " outside [0, " +
                            std::to_string(tile_count()) + ")");
  const int tx = index % tile_count_x(), ty = index / tile_count_x();
  TileRect r;
  r.x0 = tx * kTileSize;
  r.y0 = ty * kTileSize;
  r.x1 = std::min(r.x0 + kTileSize, width_);
  r.y1 = std::min(r.y0 + kTileSize, height_);
  return r;
}

}  // namespace coray
