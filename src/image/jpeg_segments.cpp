#include "image/jpeg_segments.h"

#include <algorithm>
#include <stdexcept>

namespace coray {
namespace {

// Markers that stand alone (no length field): TEM, RST0..RST7, SOI, EOI.
bool stands_alone(uint8_t marker) { return marker == 0x01 || (marker >= 0xD0 && marker <= 0xD9); }

// The tables of one DHT segment: each is a class and id byte, 16 code counts and as
// many symbols as the counts add up to. stb_image starts another table while the
// segment's `length` (without the length field) is not used up, and reads its counts
// even past the segment's end (and past the file's end, as zeros): `p` .. `p + n` is
// the rest of the file. Marks the tables it defines in `defined` (class, id).
void check_huffman_tables(const uint8_t* p, std::size_t length, std::size_t n, bool defined[2][4],
                          const std::string& name) {
  for (std::size_t at = 0; at < length && at < n;) {
    unsigned codes = 0;
    for (std::size_t i = at + 1; i <= at + 16 && i < n; ++i) codes += p[i];
    if (codes > 256)
      throw std::runtime_error(name + ": cannot decode JPEG: Huffman table " + std::to_string(p[at] & 15) +
                               " declares " + std::to_string(codes) + " codes (at most 256)");
    const unsigned table_class = p[at] >> 4, id = p[at] & 15;
    if (table_class < 2 && id < 4) defined[table_class][id] = true;
    at += 17 + codes;
  }
}

// A scan header (SOS payload `p` of `n` bytes): every Huffman table its components
// decode with must have been defined by a DHT segment before it. stb_image keeps its
// tables in memory it never clears, so a scan naming an undefined one decodes with
// garbage and reads outside its tables (found by tests/fuzz/fuzz_environment).
void check_scan_tables(const uint8_t* p, std::size_t n, bool progressive, const bool defined[2][4], int scan,
                       const std::string& name) {
  if (n < 1) return;  // stb_image reports the short header
  const std::size_t components = p[0];
  if (n < 1 + 2 * components + 3) return;
  const uint8_t spectral_start = p[1 + 2 * components];
  const uint8_t approximation_high = p[3 + 2 * components] >> 4;
  // Baseline scans decode DC and AC; a progressive scan decodes DC (its first pass, a
  // refinement reads raw bits) or AC.
  const bool uses_dc = !progressive || (spectral_start == 0 && approximation_high == 0);
  const bool uses_ac = !progressive || spectral_start != 0;
  for (std::size_t c = 0; c < components; ++c) {
    const unsigned dc = p[2 + 2 * c] >> 4, ac = p[2 + 2 * c] & 15;
    const auto missing = [&](const char* what, unsigned id) {
      throw std::runtime_error(name + ": cannot decode JPEG: scan " + std::to_string(scan) + " uses Huffman table " +
                               what + " " + std::to_string(id) + ", which no DHT segment before it defines");
    };
    if (uses_dc && dc < 4 && !defined[0][dc]) missing("DC", dc);
    if (uses_ac && ac < 4 && !defined[1][ac]) missing("AC", ac);
  }
}

}  // namespace

void check_jpeg_segments(const uint8_t* data, std::size_t size, const std::string& name) {
  if (size < 2 || data[0] != 0xFF || data[1] != 0xD8) return;  // stb_image reports it
  bool defined[2][4] = {};  // Huffman tables (DC, AC; ids 0..3) defined so far
  bool progressive = false;
  int scan = 0;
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
    if (marker == 0xC4) check_huffman_tables(data + at + 4, length - 2, size - (at + 4), defined, name);
    if (marker == 0xC0 || marker == 0xC1) progressive = false;
    if (marker == 0xC2) progressive = true;
    if (marker == 0xDA)
      check_scan_tables(data + at + 4, std::min(length - 2, size - (at + 4)), progressive, defined, scan++, name);
    at += 2 + length;
  }
}

}  // namespace coray
