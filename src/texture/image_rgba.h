// ImageRGBA: a float RGBA image in memory, the container the image readers fill
// (image/image_read.h) and the textures and sky are built from. Plain data.
#pragma once
#include <cstddef>
#include <vector>

namespace coray {

// Upper bound on width * height accepted by the readers (2^28 texels = 4 GiB of float
// RGBA), so that a damaged header cannot ask for an absurd allocation.
constexpr std::size_t kMaxImageTexels = std::size_t(1) << 28;

enum class ImageFileFormat { kPng, kJpeg, kHdr, kExr };

// A float RGBA image, row 0 at the top, 4 floats per texel (R, G, B, A), rows packed.
struct ImageRGBA {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;  // width * height * 4
  // True when the values are integer code values scaled to [0, 1] (PNG, JPEG): a
  // colour map among them is sRGB-encoded and must be decoded before filtering.
  bool integer_encoded = false;
  int bits_per_channel = 32;   // 8 or 16 (integer files), 16 (EXR half), 32 (float)
  int source_channels = 4;     // channels in the file (1 grey/Y, 2 grey+alpha, 3, 4)
  ImageFileFormat format = ImageFileFormat::kExr;

  float* texel(int x, int y) { return rgba.data() + (std::size_t(y) * width + x) * 4; }
  const float* texel(int x, int y) const { return rgba.data() + (std::size_t(y) * width + x) * 4; }
};

}  // namespace coray
