// Writing images: OpenEXR (linear float RGBA, half or float channels) and 8-bit PNG
// (stb_image_write). Errors throw std::runtime_error naming the file.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace coray {

enum class ExrPixelType { kHalf, kFloat };

// rgba: width * height * 4 floats, row 0 at the top.
void write_exr(const std::string& path, const float* rgba, int width, int height,
               ExrPixelType type = ExrPixelType::kHalf);

// rgba8: width * height * 4 bytes, row 0 at the top.
void write_png(const std::string& path, const uint8_t* rgba8, int width, int height);

}  // namespace coray
