#include "image/image_io.h"

#include <stdexcept>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <half.h>

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

namespace coray {

namespace {

// A plane of `channels` floats per pixel, row_stride floats per row, written as the
// named channels; half channels are converted into `store`, float ones point into the
// source.
void add_float_plane(Imf::Header& header, Imf::FrameBuffer& frame, std::vector<std::vector<half>>& store,
                     const float* data, int width, int height, std::size_t row_stride,
                     const std::vector<std::string>& names, ExrPixelType type) {
  const std::size_t channels = names.size();
  if (type == ExrPixelType::kHalf) {
    store.emplace_back(std::size_t(width) * height * channels);
    std::vector<half>& h = store.back();
    for (int y = 0; y < height; ++y) {
      const float* row = data + std::size_t(y) * row_stride;
      half* out = h.data() + std::size_t(y) * width * channels;
      for (std::size_t i = 0; i < std::size_t(width) * channels; ++i) out[i] = half(row[i]);
    }
    for (std::size_t c = 0; c < channels; ++c) {
      header.channels().insert(names[c], Imf::Channel(Imf::HALF));
      frame.insert(names[c], Imf::Slice(Imf::HALF, reinterpret_cast<char*>(h.data() + c), sizeof(half) * channels,
                                        sizeof(half) * channels * std::size_t(width)));
    }
  } else {
    for (std::size_t c = 0; c < channels; ++c) {
      header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
      frame.insert(names[c], Imf::Slice(Imf::FLOAT, const_cast<char*>(reinterpret_cast<const char*>(data + c)),
                                        sizeof(float) * channels, sizeof(float) * row_stride));
    }
  }
}

void write_frame(const std::string& path, Imf::Header& header, Imf::FrameBuffer& frame, int height) {
  Imf::OutputFile file(path.c_str(), header);
  file.setFrameBuffer(frame);
  file.writePixels(height);
}

}  // namespace

void write_exr(const std::string& path, const float* rgba, int width, int height, ExrPixelType type,
               std::size_t row_stride) {
  if (width <= 0 || height <= 0 || !rgba) throw std::runtime_error(path + ": cannot write EXR: empty image");
  if (row_stride == 0) row_stride = 4 * std::size_t(width);
  try {
    Imf::Header header(width, height);
    Imf::FrameBuffer frame;
    std::vector<std::vector<half>> store;
    add_float_plane(header, frame, store, rgba, width, height, row_stride, {"R", "G", "B", "A"}, type);
    write_frame(path, header, frame, height);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write EXR: " + e.what());
  }
}

void write_exr(const std::string& path, const Framebuffer& fb, ExrPixelType type) {
  const int w = fb.width(), h = fb.height();
  try {
    Imf::Header header(w, h);
    Imf::FrameBuffer frame;
    std::vector<std::vector<half>> store;
    store.reserve(3);  // pointers into the vectors must stay valid
    add_float_plane(header, frame, store, fb.rgba(), w, h, fb.rgba_stride(), {"R", "G", "B", "A"}, type);
    if (fb.depth())
      add_float_plane(header, frame, store, fb.depth(), w, h, fb.depth_stride(), {"depth.Z"}, ExrPixelType::kFloat);
    if (fb.normal())
      add_float_plane(header, frame, store, fb.normal(), w, h, fb.normal_stride(), {"normal.X", "normal.Y", "normal.Z"},
                      type);
    if (fb.albedo())
      add_float_plane(header, frame, store, fb.albedo(), w, h, fb.albedo_stride(), {"albedo.R", "albedo.G", "albedo.B"},
                      type);
    if (fb.primitive_id()) {
      header.channels().insert("primid.id", Imf::Channel(Imf::UINT));
      frame.insert("primid.id",
                   Imf::Slice(Imf::UINT, const_cast<char*>(reinterpret_cast<const char*>(fb.primitive_id())),
                              sizeof(uint32_t), sizeof(uint32_t) * fb.primitive_id_stride()));
    }
    write_frame(path, header, frame, h);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot write EXR: " + e.what());
  }
}

void write_png(const std::string& path, const uint8_t* rgba8, int width, int height, std::size_t row_stride) {
  if (width <= 0 || height <= 0 || !rgba8) throw std::runtime_error(path + ": cannot write PNG: empty image");
  if (row_stride == 0) row_stride = 4 * std::size_t(width);
  if (!stbi_write_png(path.c_str(), width, height, 4, rgba8, int(row_stride)))
    throw std::runtime_error(path + ": cannot write PNG");
}

namespace {

struct OpenedExr {
  Imf::InputFile file;
  int x0, y0, width, height;
  explicit OpenedExr(const std::string& path) : file(path.c_str()) {
    const Imath::Box2i dw = file.header().dataWindow();
    x0 = dw.min.x;
    y0 = dw.min.y;
    width = dw.max.x - dw.min.x + 1;
    height = dw.max.y - dw.min.y + 1;
  }
  // Base pointer for a slice such that pixel (x0, y0) lands at data[0].
  template <typename T>
  char* base(T* data, std::size_t xs, std::size_t ys) const {
    return reinterpret_cast<char*>(data) - std::ptrdiff_t(x0) * std::ptrdiff_t(xs) - std::ptrdiff_t(y0) * std::ptrdiff_t(ys);
  }
};

template <typename T>
std::vector<T> read_channel(const std::string& path, const std::string& channel, Imf::PixelType type) {
  try {
    OpenedExr exr(path);
    if (!exr.file.header().channels().findChannel(channel))
      throw std::runtime_error("no channel '" + channel + "'");
    std::vector<T> out(std::size_t(exr.width) * exr.height);
    Imf::FrameBuffer frame;
    frame.insert(channel, Imf::Slice(type, exr.base(out.data(), sizeof(T), sizeof(T) * exr.width), sizeof(T),
                                     sizeof(T) * std::size_t(exr.width)));
    exr.file.setFrameBuffer(frame);
    exr.file.readPixels(exr.y0, exr.y0 + exr.height - 1);
    return out;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read EXR: " + e.what());
  }
}

}  // namespace

ExrRgbaImage read_exr_rgba(const std::string& path) {
  try {
    OpenedExr exr(path);
    ExrRgbaImage img;
    img.width = exr.width;
    img.height = exr.height;
    img.rgba.assign(std::size_t(exr.width) * exr.height * 4, 0.0f);
    const std::size_t xs = 4 * sizeof(float), ys = xs * std::size_t(exr.width);
    Imf::FrameBuffer frame;
    const char* names[4] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c)
      frame.insert(names[c], Imf::Slice(Imf::FLOAT, exr.base(img.rgba.data() + c, xs, ys), xs, ys, 1, 1,
                                        c == 3 ? 1.0 : 0.0));
    exr.file.setFrameBuffer(frame);
    exr.file.readPixels(exr.y0, exr.y0 + exr.height - 1);
    return img;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read EXR: " + e.what());
  }
}

std::vector<std::string> read_exr_channel_names(const std::string& path) {
  try {
    OpenedExr exr(path);
    std::vector<std::string> names;
    for (auto it = exr.file.header().channels().begin(); it != exr.file.header().channels().end(); ++it)
      names.emplace_back(it.name());
    return names;  // ChannelList iterates in sorted order
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read EXR: " + e.what());
  }
}

std::vector<float> read_exr_channel(const std::string& path, const std::string& channel) {
  return read_channel<float>(path, channel, Imf::FLOAT);
}

std::vector<uint32_t> read_exr_channel_uint(const std::string& path, const std::string& channel) {
  return read_channel<uint32_t>(path, channel, Imf::UINT);
}

}  // namespace coray
