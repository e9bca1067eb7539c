// Image files: OpenEXR (linear float RGBA plus AOV layers, half or float channels)
// through OpenEXR 3, and 8-bit RGBA PNG through stb_image_write.
//
// EXR channel names: R, G, B, A for the colour (cd/m^2, as the framebuffer holds it),
// and, for each AOV the framebuffer has, a layer:
//   depth.Z                         FLOAT always (half cannot hold distances finely)
//   normal.X, normal.Y, normal.Z    the chosen pixel type
//   albedo.R, albedo.G, albedo.B    the chosen pixel type
//   primid.id                       UINT (Framebuffer::kInvalidPrimitiveId where none)
// Half channels take the nearest half (values beyond 65504 become +inf, as OpenEXR's
// half conversion does). Row 0 is the top row (INCREASING_Y); ZIP compression.
//
// Errors (unwritable or unreadable path, bad file, empty image) throw
// std::runtime_error whose message starts with the file name; the C API maps them to
// CORAY_ERROR_IO. Thread-safety: reentrant (distinct files from distinct threads).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "texture/framebuffer.h"

namespace coray {

enum class ExrPixelType { kHalf, kFloat };

// Writes RGBA (4 floats per pixel, row_stride floats per row, 0 = 4 * width), row 0 at
// the top.
void write_exr(const std::string& path, const float* rgba, int width, int height,
               ExrPixelType type = ExrPixelType::kHalf, std::size_t row_stride = 0);

// Writes the framebuffer's RGBA and every AOV plane it has (see the names above),
// straight from its planes (no copy for float channels).
void write_exr(const std::string& path, const Framebuffer& framebuffer, ExrPixelType type = ExrPixelType::kHalf);

// Writes 8-bit RGBA (row_stride bytes per row, 0 = 4 * width), row 0 at the top.
void write_png(const std::string& path, const uint8_t* rgba8, int width, int height, std::size_t row_stride = 0);

// An EXR read back as float RGBA (channels R, G, B, A; a missing colour channel reads
// 0, a missing A reads 1), 4 floats per pixel, tightly packed, row 0 at the top.
struct ExrRgbaImage {
  int width = 0;
  int height = 0;
  std::vector<float> rgba;
};
ExrRgbaImage read_exr_rgba(const std::string& path);

// The channel names of an EXR file, sorted (e.g. "A", "B", "G", "R", "depth.Z").
std::vector<std::string> read_exr_channel_names(const std::string& path);
// One channel as floats (width * height, row 0 at the top); a missing channel throws.
std::vector<float> read_exr_channel(const std::string& path, const std::string& channel);
// One UINT channel (e.g. "primid.id"); a missing channel throws.
std::vector<uint32_t> read_exr_channel_uint(const std::string& path, const std::string& channel);

}  // namespace coray
