#include "image/image_read.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImathBox.h>

// Static, so that another copy of stb_image in the library (tinygltf's) cannot clash.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_ONLY_HDR
#define STBI_NO_STDIO
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#endif
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace coray {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
  throw std::runtime_error(name + ": " + problem);
}

void check_size(const std::string& name, long long width, long long height) {
  if (width <= 0 || height <= 0) fail(name, "empty image (" + std::to_string(width) + " x " + std::to_string(height) + ")");
  if (width > (1 << 24) || height > (1 << 24) || std::size_t(width) * std::size_t(height) > kMaxImageTexels)
    fail(name, "image too large (" + std::to_string(width) + " x " + std::to_string(height) + ")");
}

bool starts_with(const uint8_t* data, std::size_t size, const char* magic, std::size_t n) {
  return size >= n && std::memcmp(data, magic, n) == 0;
}

// ---------------------------------------------------------------------------
// PNG / JPEG / HDR through stb_image (from memory: no FILE*, one error path).
struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

ImageRGBA read_stb(const uint8_t* data, std::size_t size, const std::string& name, ImageFileFormat format) {
  if (size > std::size_t(std::numeric_limits<int>::max())) fail(name, "file too large");
  const int len = static_cast<int>(size);
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(data, len, &w, &h, &channels))
    fail(name, std::string("cannot decode ") + (format == ImageFileFormat::kHdr ? "HDR" : format == ImageFileFormat::kPng ? "PNG" : "JPEG") +
                   ": " + stbi_failure_reason());
  check_size(name, w, h);

  ImageRGBA image;
  image.format = format;
  const std::size_t count = std::size_t(w) * h * 4;
  int cw = 0, ch = 0;
  if (format == ImageFileFormat::kHdr) {
    std::unique_ptr<float, StbFree> px(stbi_loadf_from_memory(data, len, &cw, &ch, &channels, 4));
    if (!px) fail(name, std::string("cannot decode HDR: ") + stbi_failure_reason());
    if (cw != w || ch != h) fail(name, "inconsistent HDR header");
    image.rgba.assign(px.get(), px.get() + count);
    image.bits_per_channel = 32;
  } else if (stbi_is_16_bit_from_memory(data, len)) {
    std::unique_ptr<stbi_us, StbFree> px(stbi_load_16_from_memory(data, len, &cw, &ch, &channels, 4));
    if (!px) fail(name, std::string("cannot decode PNG: ") + stbi_failure_reason());
    if (cw != w || ch != h) fail(name, "inconsistent PNG header");
    image.rgba.resize(count);
    for (std::size_t i = 0; i < count; ++i) image.rgba[i] = float(px.get()[i]) / 65535.0f;
    image.integer_encoded = true;
    image.bits_per_channel = 16;
  } else {
    std::unique_ptr<stbi_uc, StbFree> px(stbi_load_from_memory(data, len, &cw, &ch, &channels, 4));
    if (!px) fail(name, std::string("cannot decode ") + (format == ImageFileFormat::kPng ? "PNG" : "JPEG") + ": " + stbi_failure_reason());
    if (cw != w || ch != h) fail(name, "inconsistent image header");
    image.rgba.resize(count);
    for (std::size_t i = 0; i < count; ++i) image.rgba[i] = float(px.get()[i]) / 255.0f;
    image.integer_encoded = true;
    image.bits_per_channel = 8;
  }
  image.width = w;
  image.height = h;
  image.source_channels = channels;
  return image;
}

// ---------------------------------------------------------------------------
// OpenEXR from memory.
class MemoryIStream final : public Imf::IStream {
 public:
  MemoryIStream(const uint8_t* data, std::size_t size, const std::string& name)
      : Imf::IStream(name.c_str()), data_(data), size_(size) {}
  bool read(char c[], int n) override {
    if (n < 0 || std::size_t(n) > size_ - pos_) throw std::runtime_error("unexpected end of file");
    std::memcpy(c, data_ + pos_, std::size_t(n));
    pos_ += std::size_t(n);
    return pos_ < size_;
  }
  uint64_t tellg() override { return pos_; }
  void seekg(uint64_t pos) override {
    if (pos > size_) throw std::runtime_error("seek past the end of file");
    pos_ = std::size_t(pos);
  }

 private:
  const uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

ImageRGBA read_exr(const uint8_t* data, std::size_t size, const std::string& name) {
  ImageRGBA image;
  image.format = ImageFileFormat::kExr;
  try {
    MemoryIStream stream(data, size, name);
    Imf::InputFile file(stream);
    const Imath::Box2i window = file.header().dataWindow();
    const long long w = (long long)window.max.x - window.min.x + 1;
    const long long h = (long long)window.max.y - window.min.y + 1;
    check_size(name, w, h);
    const Imf::ChannelList& channels = file.header().channels();
    const bool has_rgb = channels.findChannel("R") || channels.findChannel("G") || channels.findChannel("B");
    const bool has_y = channels.findChannel("Y") != nullptr;
    if (!has_rgb && !has_y) fail(name, "EXR has neither R, G, B nor Y channels");
    int count = 0, bits = 16;
    for (auto it = channels.begin(); it != channels.end(); ++it) {
      const std::string n = it.name();
      if (n == "R" || n == "G" || n == "B" || n == "A" || n == "Y") {
        ++count;
        if (it.channel().type != Imf::HALF) bits = 32;
      }
    }
    image.width = int(w);
    image.height = int(h);
    image.rgba.assign(std::size_t(w) * h * 4, 0.0f);
    // The frame buffer is addressed by absolute data-window coordinates.
    const std::ptrdiff_t xs = sizeof(float) * 4, ys = xs * std::ptrdiff_t(w);
    char* origin = reinterpret_cast<char*>(image.rgba.data()) - window.min.x * xs - window.min.y * ys;
    Imf::FrameBuffer frame;
    const char* rgb_names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
      frame.insert(has_rgb ? rgb_names[c] : "Y", Imf::Slice(Imf::FLOAT, origin + c * sizeof(float), xs, ys, 1, 1, 0.0));
      if (!has_rgb) break;  // Y: one slice, replicated below
    }
    frame.insert("A", Imf::Slice(Imf::FLOAT, origin + 3 * sizeof(float), xs, ys, 1, 1, 1.0));
    file.setFrameBuffer(frame);
    file.readPixels(window.min.y, window.max.y);
    if (!has_rgb)
      for (std::size_t i = 0; i < image.rgba.size(); i += 4) image.rgba[i + 1] = image.rgba[i + 2] = image.rgba[i];
    image.bits_per_channel = bits;
    image.source_channels = count;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.rfind(name + ": ", 0) == 0) throw;
    fail(name, "cannot read EXR: " + what);
  } catch (const std::exception& e) {
    fail(name, std::string("cannot read EXR: ") + e.what());
  }
  return image;
}

}  // namespace

ImageRGBA read_image_memory(const uint8_t* data, std::size_t size, const std::string& name) {
  if (!data || size == 0) fail(name, "empty file");
  if (starts_with(data, size, "\x89PNG\r\n\x1a\n", 8)) return read_stb(data, size, name, ImageFileFormat::kPng);
  if (starts_with(data, size, "\xff\xd8\xff", 3)) return read_stb(data, size, name, ImageFileFormat::kJpeg);
  if (starts_with(data, size, "#?RADIANCE", 10) || starts_with(data, size, "#?RGBE", 6))
    return read_stb(data, size, name, ImageFileFormat::kHdr);
  if (starts_with(data, size, "\x76\x2f\x31\x01", 4)) return read_exr(data, size, name);
  fail(name, "unknown image format (not PNG, JPEG, Radiance HDR or OpenEXR)");
}

ImageRGBA read_image(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path, "cannot open file");
  const std::streamoff size = in.tellg();
  if (size < 0) fail(path, "cannot read file");
  std::vector<uint8_t> bytes(static_cast<std::size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) fail(path, "cannot read file");
  return read_image_memory(bytes.data(), bytes.size(), path);
}

}  // namespace coray
