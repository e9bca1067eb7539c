#include "image/image_read.h"
#include "image/file_read.h"
#include "image/jpeg_segments.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <utility>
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
  const uint64_t limit = std::min<uint64_t>(current_read_limits().max_image_texels, kMaxImageTexels);
  if (width > (1 << 24) || height > (1 << 24) || uint64_t(width) * uint64_t(height) > limit)
    fail(name, "image too large (" + std::to_string(width) + " x " + std::to_string(height) +
                   " texels, over the limit max_image_texels = " + std::to_string(limit) + ", device config)");
}

uint32_t load_be32(const uint8_t* p) {
  return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

// A little-endian uint32 (EXR headers).
uint32_t load_le32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// The PNG header's size, checked before stb_image sees the file: stb_image's info call
// reports a too-large header as "unknown image type" and its decoder reserves the
// header's size before it reads any pixel data. Deflate expands at most 1032:1, so a
// file too short to hold its header's pixels is refused as damaged (a 119-byte file
// cannot make the decoder reserve gigabytes).
void check_png_header(const uint8_t* data, std::size_t size, const std::string& name) {
  if (size < 33 || std::memcmp(data + 12, "IHDR", 4) != 0) fail(name, "cannot decode PNG: no IHDR header");
  const uint32_t width = load_be32(data + 16), height = load_be32(data + 20);
  check_size(name, width, height);
  const unsigned bits = data[24], colour = data[25];
  const unsigned channels = colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 1;
  const uint64_t row_bytes = 1 + (uint64_t(width) * channels * std::max(bits, 1u) + 7) / 8;
  const uint64_t raw_bytes = row_bytes * height;
  if (raw_bytes > uint64_t(size) * 1032 + 65536)
    fail(name, "cannot decode PNG: the file (" + std::to_string(size) + " bytes) is too short for its " +
                   std::to_string(width) + " x " + std::to_string(height) +
                   " header (damaged or truncated; deflate expands at most 1032:1)");
}

// Radiance HDR: walks the scanlines as stb_image decodes them (flat RGBE or the new
// run-length form) and refuses a file whose data ends early: stb_image reads past the
// end as zeros and would return a partly black image without a word.
void check_hdr_complete(const uint8_t* data, std::size_t size, const std::string& name) {
  // The header: lines up to an empty one, then the resolution line.
  std::size_t pos = 0;
  const auto next_line = [&](std::string& line) {
    const uint8_t* end = static_cast<const uint8_t*>(std::memchr(data + pos, '\n', size - pos));
    if (!end) return false;
    line.assign(reinterpret_cast<const char*>(data + pos), std::size_t(end - (data + pos)));
    pos = std::size_t(end - data) + 1;
    return true;
  };
  std::string line;
  do {
    if (!next_line(line)) return;  // stb_image reports the damaged header
  } while (!line.empty());
  int height = 0, width = 0;
  if (!next_line(line) || std::sscanf(line.c_str(), "-Y %d +X %d", &height, &width) != 2 || width <= 0 || height <= 0)
    return;
  check_size(name, width, height);
  const auto truncated = [&](int y) {
    fail(name, "truncated HDR: the pixel data ends in scanline " + std::to_string(y) + " of " + std::to_string(height) +
                   " (" + std::to_string(size) + " bytes)");
  };
  for (int y = 0; y < height; ++y) {
    const bool rle_possible = width >= 8 && width < 32768;
    if (rle_possible && size - pos < 4) truncated(y);
    if (!rle_possible || data[pos] != 2 || data[pos + 1] != 2 || (data[pos + 2] & 0x80)) {
      // Flat from here to the end of the image (stb_image decodes the rest so).
      const uint64_t needed = (uint64_t(height - y) * uint64_t(width)) * 4;
      if (needed > size - pos) truncated(y);
      return;
    }
    if ((int(data[pos + 2]) << 8 | data[pos + 3]) != width) return;  // stb_image reports the bad length
    pos += 4;
    for (int component = 0; component < 4; ++component) {
      for (int x = 0; x < width;) {
        if (pos >= size) truncated(y);
        int count = data[pos++];
        if (count > 128) {
          count -= 128;
          if (pos >= size) truncated(y);
          ++pos;
        } else {
          if (std::size_t(count) > size - pos) truncated(y);
          pos += std::size_t(count);
        }
        // stb_image reports a run past the scanline's end, but loops forever on an
        // empty one (found by tests/fuzz/fuzz_texture: regression hdr_empty_run).
        if (count == 0)
          fail(name, "cannot decode HDR: an empty run-length run in scanline " + std::to_string(y) + " of " +
                         std::to_string(height));
        if (count > width - x) return;  // stb_image reports the bad run
        x += count;
      }
    }
  }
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
  if (format == ImageFileFormat::kPng) check_png_header(data, size, name);
  if (format == ImageFileFormat::kHdr) check_hdr_complete(data, size, name);
  if (format == ImageFileFormat::kJpeg) check_jpeg_segments(data, size, name);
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

// The OpenEXR header's attributes (name, type, a 32-bit size, the value; an empty name
// ends the header), walked before OpenEXR reads it: OpenEXR allocates an attribute's
// declared size before it finds the file too short (a 2 kB file made it reserve 1.9 GB;
// found by tests/fuzz/fuzz_environment, regression exr_quarantine_rss). A size past the
// end of the file is refused; anything else is left to OpenEXR.
// Where OpenEXR's reading of a name or type string starting at `at` ends: it reads
// bytes up to and including a NUL, but at most limit + 1 of them (Xdr::read), so a
// longer unterminated name ends there and the next field starts right after it.
std::size_t exr_string_end(const uint8_t* data, std::size_t size, std::size_t at, std::size_t limit) {
  const std::size_t span = std::min(size - at, limit + 1);
  const uint8_t* nul = static_cast<const uint8_t*>(std::memchr(data + at, 0, span));
  return nul ? std::size_t(nul - data) + 1 : at + span;
}

// The value size of OpenEXR's fixed-size attribute types (0: variable or unknown).
uint32_t exr_fixed_value_size(const std::string& type) {
  static const std::pair<const char*, uint32_t> kFixed[] = {
      {"box2i", 16}, {"box2f", 16}, {"v2i", 8},  {"v2f", 8},   {"v2d", 16},     {"v3i", 12},
      {"v3f", 12},   {"v3d", 24},   {"int", 4},  {"float", 4}, {"double", 8},   {"compression", 1},
      {"lineOrder", 1}, {"envmap", 1}, {"deepImageState", 1}, {"chromaticities", 32}, {"m33f", 36},
      {"m33d", 72},  {"m44f", 64},  {"m44d", 128}, {"rational", 8}, {"timecode", 8}, {"keycode", 28},
      {"tiledesc", 9}};
  for (const auto& [t, n] : kFixed)
    if (type == t) return n;
  return 0;
}

// The bytes OpenEXR reads for a value whose length it takes from the value itself, not
// from the declared size (0: not such a type, or the value runs past the file):
//   chlist:  channels of a name (up to 255 bytes and its terminator) and 16 bytes,
//            ended by an empty name;
//   preview: width and height (uint32 each) and width x height RGBA bytes.
uint64_t exr_self_sized_value(const std::string& type, const uint8_t* data, std::size_t size, std::size_t at) {
  if (type == "chlist") {
    std::size_t p = at;
    for (;;) {
      if (p >= size) return 0;
      if (data[p] == 0) return p + 1 - at;
      p = exr_string_end(data, size, p, 255);
      if (p > size || data[p - 1] != 0) return 0;
      p += 16;
    }
  }
  if (type == "preview") {
    if (at + 8 > size) return 0;
    return 8 + 4 * uint64_t(load_le32(data + at)) * load_le32(data + at + 4);
  }
  return 0;
}

void check_exr_header(const uint8_t* data, std::size_t size, const std::string& name) {
  if (size < 8) return;
  std::size_t at = 8;  // magic and version
  // Names and types are at most 31 bytes, 255 with the long-names flag (0x400).
  const std::size_t limit = (data[5] & 0x04) ? 255 : 31;
  // Single-part files have one header; a multi-part file's headers follow each other,
  // ended by an empty one: walk until the first empty name, which ends either.
  for (int attribute = 0; at < size; ++attribute) {
    if (data[at] == 0) return;  // the end of the header
    const std::size_t type_at = exr_string_end(data, size, at, limit);
    if (type_at >= size) return;
    const std::size_t size_at = exr_string_end(data, size, type_at, limit);
    if (size_at + 4 > size) return;
    const uint32_t declared = load_le32(data + size_at);
    if (declared > size - (size_at + 4))
      fail(name, "cannot decode EXR: header attribute " + std::to_string(attribute) + " declares " +
                     std::to_string(declared) + " bytes, more than the file holds (" + std::to_string(size) + " bytes)");
    // OpenEXR reads a value of a fixed-size type in its own size whatever the
    // attribute declares, and the next attribute from there: a declared size that
    // differs would make this walk and OpenEXR's part ways (a box2i declaring 1 byte
    // hid a string declaring 1.9 GB behind it).
    const std::string type(reinterpret_cast<const char*>(data + type_at), strnlen(reinterpret_cast<const char*>(data + type_at), size_at - type_at));
    const uint32_t fixed = exr_fixed_value_size(type);
    if (fixed != 0 && declared != fixed)
      fail(name, "cannot decode EXR: header attribute " + std::to_string(attribute) + " of type " + type +
                     " declares " + std::to_string(declared) + " bytes, its type has " + std::to_string(fixed));
    // The same for the types OpenEXR sizes by their content (a channel list declaring
    // 39 bytes whose channels ran on hid a string declaring 1.9 GB; a preview's width
    // and height size its allocation).
    if (type == "chlist" || type == "preview") {
      const uint64_t read = exr_self_sized_value(type, data, size, size_at + 4);
      if (read != declared)
        fail(name, "cannot decode EXR: header attribute " + std::to_string(attribute) + " of type " + type +
                       " declares " + std::to_string(declared) + " bytes, its content takes " +
                       (read ? std::to_string(read) : std::string("more than the file holds")));
    }
    at = size_at + 4 + declared;
  }
}

ImageRGBA read_exr(const uint8_t* data, std::size_t size, const std::string& name) {
  check_exr_header(data, size, name);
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
  const std::vector<uint8_t> bytes = read_regular_file(path, "image file");  // FileReadError names the path
  return read_image_memory(bytes.data(), bytes.size(), path);
}

}  // namespace coray
