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

#include "texture/image_rgba.h"

namespace coray {

// Reads an image file. Missing channels are filled: grey -> R = G = B, no alpha ->
// A = 1. Throws std::runtime_error (path, then the problem) on any failure.
ImageRGBA read_image(const std::string& path);

// The same from bytes in memory; `name` is used in error messages only.
ImageRGBA read_image_memory(const uint8_t* data, std::size_t size, const std::string& name);

}  // namespace coray
