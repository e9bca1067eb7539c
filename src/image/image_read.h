// Reading texture images into float RGBA: PNG and JPEG (stb_image, 8 or 16 bits per
// channel), Radiance HDR (.hdr, RGBE, through stb_image) and OpenEXR (RGBA or Y, half,
// float or uint channels). The format is recognised from the file's first bytes, not
// its name.
//
// Values: HDR and EXR pixels are linear and returned as they are. Integer-encoded
// pixels (PNG/JPEG) are returned as raw code values v / (2^bits - 1) in [0, 1] with
// ImageRGBA::integer_encoded set: whether they are sRGB-encoded colour or linear data
// (normal, roughness maps) is the caller's decision, made when the mip pyramid is built
// (see texture/mip_pyramid.h, TextureEncoding).
//
// Errors throw std::runtime_error whose message starts with the path and names the
// problem ("a.png: cannot decode PNG/JPEG/HDR: bad png sig"); nothing half-made is
// returned. Damaged files are rejected, never read out of bounds (fuzzed in
// tests/image/image_read_test.cpp). Images larger than kMaxImageTexels are rejected.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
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

// Reads an image file. Missing channels are filled: grey -> R = G = B, no alpha ->
// A = 1. Throws std::runtime_error (path, then the problem) on any failure.
ImageRGBA read_image(const std::string& path);

// The same from bytes in memory; `name` is used in error messages only.
ImageRGBA read_image_memory(const uint8_t* data, std::size_t size, const std::string& name);

}  // namespace coray
