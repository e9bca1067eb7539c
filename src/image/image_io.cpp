#include "image/image_io.h"

#include <stdexcept>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <half.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

namespace coray {

void write_exr(const std::string& path, const float* rgba, int width, int height, ExrPixelType type) {
  if (width <= 0 || height <= 0) throw std::runtime_error(path + ": empty image");
  try {
    Imf::Header header(width, height);
    const char* names[4] = {"R", "G", "B", "A"};
    Imf::FrameBuffer frame;
    std::vector<half> halves;
    if (type == ExrPixelType::kHalf) {
      halves.resize(std::size_t(width) * height * 4);
      for (std::size_t i = 0; i < halves.size(); ++i) halves[i] = half(rgba[i]);
    }
    for (int c = 0; c < 4; ++c) {
      if (type == ExrPixelType::kHalf) {
        header.channels().insert(names[c], Imf::Channel(Imf::HALF));
        frame.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(halves.data() + c),
                                          sizeof(half) * 4, sizeof(half) * 4 * std::size_t(width)));
      } else {
        header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        frame.insert(names[c], Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(rgba + c)),
                                          sizeof(float) * 4, sizeof(float) * 4 * std::size_t(width)));
      }
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(height);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write EXR: " + e.what());
  }
}

void write_png(const std::string& path, const uint8_t* rgba8, int width, int height) {
  if (width <= 0 || height <= 0) throw std::runtime_error(path + ": empty image");
  if (!stbi_write_png(path.c_str(), width, height, 4, rgba8, width * 4))
    throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace coray
