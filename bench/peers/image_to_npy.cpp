// image_to_npy IMAGE... — each image (OpenEXR, Radiance HDR, PNG, JPEG), read by the
// library's own reader (src/image/image_read.h), written next to it as IMAGE.npy:
// float32 height x width x 3, linear RGB as stored (EXR and HDR are linear; PNG and
// JPEG give their code values in [0, 1], undecoded). bench/peers/peer_bench.py
// compares renders with NumPy through it, so that Python needs no EXR module.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "image/image_read.h"

namespace {

// NumPy's .npy format, version 1.0: magic, header length, a Python dict literal padded
// with spaces to a multiple of 64 bytes, then the raw little-endian data.
bool write_npy(const std::string& path, const coray::ImageRGBA& image) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(image.height) +
                       ", " + std::to_string(image.width) + ", 3), }";
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::vector<float> rgb(std::size_t(image.width) * image.height * 3);
  for (std::size_t i = 0; i < std::size_t(image.width) * image.height; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = image.rgba[i * 4 + c];
  std::ofstream out(path, std::ios::binary);
  const uint16_t length = uint16_t(header.size());
  out.write("\x93NUMPY\x01\x00", 8);
  out.write(reinterpret_cast<const char*>(&length), 2);  // little-endian on x86 and ARM
  out.write(header.data(), std::streamsize(header.size()));
  out.write(reinterpret_cast<const char*>(rgb.data()), std::streamsize(rgb.size() * sizeof(float)));
  return bool(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: image_to_npy IMAGE...\n");
    return 2;
  }
  int rc = 0;
  for (int i = 1; i < argc; ++i) {
    try {
      if (!write_npy(std::string(argv[i]) + ".npy", coray::read_image(argv[i]))) {
        std::fprintf(stderr, "image_to_npy: cannot write %s.npy\n", argv[i]);
        rc = 1;
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "image_to_npy: %s\n", e.what());
      rc = 1;
    }
  }
  return rc;
}
