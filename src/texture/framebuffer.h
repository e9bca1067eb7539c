// Framebuffer: the float image a render writes, in physical units.
//
// RGBA is linear Rec.709 RGB in cd/m^2 (the Y of the primaries is luminance) plus a
// coverage alpha in [0, 1], four floats per pixel, interleaved. Optional AOV planes
// (arbitrary output values) sit beside it, each its own plane:
//   depth         1 float  per pixel, ray distance t of the primary hit (+inf: none)
//   normal        3 floats per pixel (x, y, z interleaved), shading normal, world space
//   albedo        3 floats per pixel (r, g, b interleaved), diffuse reflectance
//   primitive id  1 uint32 per pixel (kInvalidPrimitiveId: none)
// Row 0 is the top row. Every row of every plane starts on a 64-byte boundary; the row
// stride (in elements of the plane, not bytes) is exposed so that a caller can read
// or write a plane in place, without a copy. Pixels past the width inside a row's
// padding exist but carry no meaning.
//
// Tiles: the image is cut into kTileSize x kTileSize tiles (64x64, those at the right
// and bottom edges smaller), numbered row-major from the top left.
//
// Thread-safety: none internal; distinct pixels (e.g. distinct tiles) may be written
// from different threads at once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

namespace coray {

// Which AOV planes a framebuffer holds (bit set).
enum FramebufferAov : uint32_t {
  kAovNone = 0,
  kAovDepth = 1u << 0,
  kAovNormal = 1u << 1,
  kAovAlbedo = 1u << 2,
  kAovPrimitiveId = 1u << 3,
  kAovAll = 0xfu,
};

// A rectangle of pixels: [x0, x1) x [y0, y1).
struct TileRect {
  int x0, y0, x1, y1;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

class Framebuffer {
 public:
  static constexpr int kTileSize = 64;
  static constexpr std::size_t kRowAlignment = 64;  // bytes
  static constexpr uint32_t kInvalidPrimitiveId = 0xffffffffu;

  // width, height >= 1 (std::invalid_argument otherwise, or when the size overflows);
  // aovs: a FramebufferAov bit set. The planes start cleared (see clear()).
  Framebuffer(int width, int height, uint32_t aovs = kAovNone);
  Framebuffer(Framebuffer&&) noexcept;
  Framebuffer& operator=(Framebuffer&&) noexcept;
  ~Framebuffer();
  Framebuffer(const Framebuffer&) = delete;
  Framebuffer& operator=(const Framebuffer&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  uint32_t aovs() const { return aovs_; }
  bool has(FramebufferAov aov) const { return (aovs_ & aov) == aov && aov != kAovNone; }

  // Clears every plane: RGBA to 0 (transparent black), depth to +inf, normal and
  // albedo to 0, primitive id to kInvalidPrimitiveId.
  void clear();

  // RGBA plane: 4 floats per pixel; row y starts at rgba() + y * rgba_stride().
  float* rgba() { return rgba_; }
  const float* rgba() const { return rgba_; }
  std::size_t rgba_stride() const { return rgba_stride_; }  // floats per row, >= 4 * width
  float* rgba_row(int y) { return rgba_ + std::size_t(y) * rgba_stride_; }
  const float* rgba_row(int y) const { return rgba_ + std::size_t(y) * rgba_stride_; }
  float* pixel(int x, int y) { return rgba_row(y) + 4 * std::size_t(x); }
  const float* pixel(int x, int y) const { return rgba_row(y) + 4 * std::size_t(x); }

  // AOV planes; null where the framebuffer lacks the plane. Strides in elements of the
  // plane's type per row (depth: floats >= width, normal/albedo: floats >= 3 * width,
  // primitive id: uint32 >= width).
  float* depth() { return depth_; }
  const float* depth() const { return depth_; }
  std::size_t depth_stride() const { return depth_stride_; }
  float* normal() { return normal_; }
  const float* normal() const { return normal_; }
  std::size_t normal_stride() const { return normal_stride_; }
  float* albedo() { return albedo_; }
  const float* albedo() const { return albedo_; }
  std::size_t albedo_stride() const { return albedo_stride_; }
  uint32_t* primitive_id() { return primitive_id_; }
  const uint32_t* primitive_id() const { return primitive_id_; }
  std::size_t primitive_id_stride() const { return primitive_id_stride_; }

  // Tiles of kTileSize x kTileSize.
  int tile_count_x() const { return (width_ + kTileSize - 1) / kTileSize; }
  int tile_count_y() const { return (height_ + kTileSize - 1) / kTileSize; }
  int tile_count() const { return tile_count_x() * tile_count_y(); }
  // Precondition: 0 <= index < tile_count() (std::out_of_range otherwise).
  TileRect tile(int index) const;

 private:
  struct FreeAligned {
    void operator()(void* p) const;
  };
  int width_ = 0, height_ = 0;
  uint32_t aovs_ = 0;
  std::unique_ptr<std::byte, FreeAligned> storage_;  // all planes, one allocation
  float* rgba_ = nullptr;
  float* depth_ = nullptr;
  float* normal_ = nullptr;
  float* albedo_ = nullptr;
  uint32_t* primitive_id_ = nullptr;
  std::size_t rgba_stride_ = 0, depth_stride_ = 0, normal_stride_ = 0, albedo_stride_ = 0,
              primitive_id_stride_ = 0;
};

}  // namespace coray
