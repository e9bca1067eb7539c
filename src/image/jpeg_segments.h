// A walk over a JPEG file's marker segments before stb_image decodes it, for the
// defects of the stb_image that Debian ships (2.27) that a damaged file can reach.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace coray {

// Throws std::runtime_error("<name>: cannot decode JPEG: ...") for a Huffman table
// (DHT) that declares more than 256 codes (stb_image 2.27 writes them past its
// 257-entry size table; found by tests/fuzz/fuzz_texture; stb_image 2.28 refuses them)
// and for a scan that decodes with a Huffman table no DHT defined before it (stb_image
// would decode with uninitialized tables). Every other structure, damaged or not, is
// left to stb_image to accept or report.
void check_jpeg_segments(const uint8_t* data, std::size_t size, const std::string& name);

}  // namespace coray
