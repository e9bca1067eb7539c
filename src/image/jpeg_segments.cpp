#include "image/jpeg_segments.h"

#include <stdexcept>

namespace coray {
namespace {

// Markers that stand alone (no length field): TEM, RST0..RST7, SOI, EOI.
bool stands_alone(uint8_t marker) { return marker == 0x01 || (marker >= 0xD0 && marker <= 0xD9); }

// The tables of one DHT segment: each is a class and id byte, 16 code counts and as
// many symbols as the counts add up to. stb_image starts another table while the
// segment's `length` (without the length field) is not used up, and reads its counts
// even past the segment's end (and past the file's end, as zeros): `p` .. `p + n` is
// the rest of the file.
void check_huffman_tables(const uint8_t* p, std::size_t length, std::size_t n, const std::string& name) {
  for (std::size_t at = 0; at < length && at < n;) {
    unsigned codes = 0;
    for (std::size_t i = at + 1; i <= at + 16 && i < n; ++i) codes += p[i];
    if (codes > 256)
      throw std::runtime_error(name + ": cannot decode JPEG: Huffman table " + std::to_string(p[at] & 15) +
                               " declares " + std::to_string(codes) + " codes (at most 256)");
    at += 17 + codes;
  }
}

}  // namespace

void check_jpeg_segments(const uint8_t* data, std::size_t size, const std::string& name) {
  if (size < 2 || data[0] != 0xFF || data[1] != 0xD8) return;  // stb_image reports it
  std::size_t at = 2;
  while (at + 1 < size) {
    if (data[at] != 0xFF) {
      // Entropy-coded data after a scan header: a 0xFF there is followed by 0x00 (a
      // stuffed byte) or a restart marker; anything else starts the next segment.
      ++at;
      continue;
    }
    const uint8_t marker = data[at + 1];
    if (marker == 0xFF) {  // a fill byte
      ++at;
      continue;
    }
    if (marker == 0x00 || stands_alone(marker)) {
      at += 2;
      continue;
    }
    if (at + 4 > size) return;
    const std::size_t length = std::size_t(data[at + 2]) << 8 | data[at + 3];
    if (length < 2) return;  // stb_image reports the damage
    if (marker == 0xC4) check_huffman_tables(data + at + 4, length - 2, size - (at + 4), name);
    at += 2 + length;
  }
}

}  // namespace coray
