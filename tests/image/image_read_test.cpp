// read_image: round trips (PNG 8/16-bit exact, EXR float exact and half within half
// precision, HDR within RGBE precision), errors naming the file, truncated and
// byte-flipped files rejected without crashing (run under ASan+UBSan too), damaged JPEG
// Huffman tables refused before stb_image sees them.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "image/file_read.h"
#include "image/image_io.h"
#include "image/image_read.h"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STB_IMAGE_WRITE_STATIC
#include <stb/stb_image_write.h>

#include <unistd.h>

// Last: CMocka defines macros (fail, ...) that clash with <iostream> names.
#include "test_util.h"

using namespace coray;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() { return test_temp_dir("coray_image_read_test"); }

std::vector<uint8_t> file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& p, const uint8_t* data, std::size_t n) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(n));
}

// The message of the runtime_error read_image throws, or "" when it did not throw.
std::string error_of(const std::string& path) {
  try {
    read_image(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// The same for bytes in memory (read_image_memory).
std::string memory_error_of(const std::vector<uint8_t>& bytes, const char* name) {
  try {
    read_image_memory(bytes.data(), bytes.size(), name);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

const int kW = 13, kH = 7;

fs::path make_png(std::vector<uint8_t>& bytes8) {
  std::mt19937 rng(3);
  bytes8.resize(kW * kH * 4);
  for (uint8_t& b : bytes8) b = uint8_t(rng());
  const fs::path p = temp_dir() / "rgba8.png";
  write_png(p.string(), bytes8.data(), kW, kH);
  return p;
}

fs::path make_exr(std::vector<float>& rgba, ExrPixelType type, const char* name) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> dist(-2.0f, 100.0f);
  rgba.resize(kW * kH * 4);
  for (float& v : rgba) v = dist(rng);
  const fs::path p = temp_dir() / name;
  write_exr(p.string(), rgba.data(), kW, kH, type);
  return p;
}

void ImageRead_png_8bit_round_trip_is_exact(void** state) {
  std::vector<uint8_t> bytes8;
  const ImageRGBA img = read_image(make_png(bytes8).string());
  assert_int_equal(img.width, kW);
  assert_int_equal(img.height, kH);
  assert_true(img.integer_encoded);
  assert_int_equal(img.bits_per_channel, 8);
  assert_true(img.format == ImageFileFormat::kPng);
  for (std::size_t i = 0; i < bytes8.size(); ++i) assert_true(img.rgba[i] == float(bytes8[i]) / 255.0f);
  // A grey PNG: R = G = B, A = 1.
  std::vector<uint8_t> grey(kW * kH);
  for (std::size_t i = 0; i < grey.size(); ++i) grey[i] = uint8_t(i * 7);
  const fs::path gp = temp_dir() / "grey.png";
  assert_true(stbi_write_png(gp.string().c_str(), kW, kH, 1, grey.data(), kW) != 0);
  const ImageRGBA g = read_image(gp.string());
  assert_int_equal(g.source_channels, 1);
  for (std::size_t i = 0; i < grey.size(); ++i) {
    assert_true(g.rgba[i * 4] == float(grey[i]) / 255.0f && g.rgba[i * 4 + 2] == g.rgba[i * 4]);
    assert_true(g.rgba[i * 4 + 3] == 1.0f);
  }
}

void ImageRead_exr_float_round_trip_is_exact_and_half_within_half_precision(void** state) {
  std::vector<float> rgba;
  const ImageRGBA f = read_image(make_exr(rgba, ExrPixelType::kFloat, "float.exr").string());
  assert_int_equal(f.width, kW);
  assert_int_equal(f.height, kH);
  assert_false(f.integer_encoded);
  assert_int_equal(f.bits_per_channel, 32);
  for (std::size_t i = 0; i < rgba.size(); ++i) assert_true(f.rgba[i] == rgba[i]);
  const ImageRGBA h = read_image(make_exr(rgba, ExrPixelType::kHalf, "half.exr").string());
  assert_int_equal(h.bits_per_channel, 16);
  for (std::size_t i = 0; i < rgba.size(); ++i) assert_true(std::fabs(h.rgba[i] - rgba[i]) <= std::fabs(rgba[i]) * 4.9e-4f + 6e-8f);
}

// RGBE keeps 8 mantissa bits relative to the largest of R, G, B: each channel is
// within 2^-8 of that maximum (stb rounds down when writing, then adds 1/2 on read).
void ImageRead_hdr_round_trip_within_rgbe_precision(void** state) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> dist(0.001f, 50.0f);
  std::vector<float> rgb(kW * kH * 3);
  for (float& v : rgb) v = dist(rng);
  const fs::path p = temp_dir() / "image.hdr";
  assert_true(stbi_write_hdr(p.string().c_str(), kW, kH, 3, rgb.data()) != 0);
  const ImageRGBA img = read_image(p.string());
  assert_true(img.format == ImageFileFormat::kHdr);
  assert_false(img.integer_encoded);
  double worst = 0.0;
  for (int i = 0; i < kW * kH; ++i) {
    const float m = std::fmax(rgb[i * 3], std::fmax(rgb[i * 3 + 1], rgb[i * 3 + 2]));
    for (int c = 0; c < 3; ++c) worst = std::fmax(worst, std::fabs(img.rgba[i * 4 + c] - rgb[i * 3 + c]) / m);
    assert_true(img.rgba[i * 4 + 3] == 1.0f);
  }
  std::printf("HDR round trip: worst error %.3g of the pixel's largest channel\n", worst);
  assert_true(worst <= 1.0 / 128.0);
}

void ImageRead_errors_name_the_file(void** state) {
  const std::string missing = (temp_dir() / "does_not_exist.png").string();
  std::string e = error_of(missing);
  assert_true(e.find(missing) == 0 && e.find("cannot open") != std::string::npos);
  const fs::path junk = temp_dir() / "junk.png";
  const char text[] = "this is not an image at all";
  write_bytes(junk, reinterpret_cast<const uint8_t*>(text), sizeof text);
  e = error_of(junk.string());
  assert_true(e.find(junk.string()) == 0 && e.find("unknown image format") != std::string::npos);
  const fs::path empty = temp_dir() / "empty.exr";
  write_bytes(empty, nullptr, 0);
  assert_true(error_of(empty.string()).find("empty file") != std::string::npos);
}

// Every prefix length class of a valid file must throw (never crash, never return a
// half-read image as if whole: stb and OpenEXR both report short data).
void check_truncations(const std::vector<uint8_t>& bytes, const char* what) {
  int rejected = 0, tried = 0;
  for (std::size_t len = 1; len < bytes.size(); len += (len < 64 ? 1 : 37)) {
    ++tried;
    try {
      read_image_memory(bytes.data(), len, what);
    } catch (const std::runtime_error& e) {
      assert_true(std::string(e.what()).find(what) == 0);
      ++rejected;
    }
  }
  std::printf("%s: %d of %d truncations rejected\n", what, rejected, tried);
  assert_int_equal(rejected, tried);
}

void ImageRead_truncated_files_throw(void** state) {
  std::vector<uint8_t> bytes8;
  check_truncations(file_bytes(make_png(bytes8)), "truncated.png");
  std::vector<float> rgba;
  check_truncations(file_bytes(make_exr(rgba, ExrPixelType::kHalf, "t.exr")), "truncated.exr");
  // Issue 17: stb_image read a truncated HDR's missing pixels as zeros.
  std::vector<float> rgb(std::size_t(kW) * kH * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.25f + 0.01f * float(i % 97);
  const fs::path p = temp_dir() / "truncated.hdr";
  assert_true(stbi_write_hdr(p.string().c_str(), kW, kH, 3, rgb.data()) != 0);
  const std::vector<uint8_t> hdr = file_bytes(p);
  assert_int_equal(read_image_memory(hdr.data(), hdr.size(), "whole.hdr").width, kW);
  check_truncations(hdr, "truncated.hdr");
  const std::string e = memory_error_of(std::vector<uint8_t>(hdr.begin(), hdr.end() - 10), "cut.hdr");
  assert_true(e.find("cut.hdr: truncated HDR: the pixel data ends in scanline 6 of 7") == 0);
}

// A PNG of a signature and an IHDR chunk declaring width x height (8-bit RGBA), then
// a tiny IDAT and IEND (CRCs are not checked by stb_image).
std::vector<uint8_t> png_header_only(uint32_t width, uint32_t height) {
  std::vector<uint8_t> b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (uint32_t v : {width, height})
    for (int shift = 24; shift >= 0; shift -= 8) b.push_back(uint8_t(v >> shift));
  b.insert(b.end(), {8, 6, 0, 0, 0, 0, 0, 0, 0});  // depth, colour type, methods, CRC
  const uint8_t idat[] = {0, 0, 0, 8, 'I', 'D', 'A', 'T', 0x78, 0x9c, 0x63, 0, 0, 0, 0, 1, 0, 0, 0, 0};
  b.insert(b.end(), std::begin(idat), std::end(idat));
  const uint8_t iend[] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  b.insert(b.end(), std::begin(iend), std::end(iend));
  return b;
}

// Issue 17: a PNG header of 100000 x 100000 said "unknown image type", and a small
// PNG with a large header made stb_image reserve gigabytes before reading its data.
void ImageRead_png_header_is_checked_before_decoding(void** state) {
  std::string e = memory_error_of(png_header_only(100000, 100000), "big.png");
  assert_true(e.find("big.png: image too large (100000 x 100000 texels, over the limit max_image_texels = ") == 0);
  e = memory_error_of(png_header_only(16384, 8192), "bomb.png");
  assert_true(e.find("bomb.png: cannot decode PNG: the file (") == 0);
  assert_true(e.find("is too short for its 16384 x 8192 header") != std::string::npos);
  // Within the limit a decodable PNG decodes; the device's limit refuses it, named.
  std::vector<uint8_t> bytes8;
  const std::vector<uint8_t> png = file_bytes(make_png(bytes8));
  assert_true(memory_error_of(png, "ok.png").empty());
  ReadLimits limits;
  limits.max_image_texels = 90;  // kW * kH = 91
  const ReadLimitsScope scope(limits);
  e = memory_error_of(png, "small_limit.png");
  assert_true(e.find("small_limit.png: image too large (13 x 7 texels, over the limit max_image_texels = 90") == 0);
}

// Random byte flips: any outcome but a crash (or a sanitizer report) is fine.
void fuzz(std::vector<uint8_t> bytes, const char* what, unsigned seed, int rounds) {
  std::mt19937 rng(seed);
  int rejected = 0;
  for (int round = 0; round < rounds; ++round) {
    std::vector<uint8_t> m = bytes;
    const int flips = 1 + int(rng() % 8);
    for (int f = 0; f < flips; ++f) m[rng() % m.size()] ^= uint8_t(1u << (rng() % 8));
    try {
      const ImageRGBA img = read_image_memory(m.data(), m.size(), what);
      assert_true(img.rgba.size() == std::size_t(img.width) * img.height * 4);
    } catch (const std::runtime_error&) {
      ++rejected;
    }
  }
  std::printf("%s: %d byte-flipped files, %d rejected, the rest decoded\n", what, rounds, rejected);
}

void ImageRead_byte_flips_never_crash(void** state) {
  std::vector<uint8_t> bytes8;
  fuzz(file_bytes(make_png(bytes8)), "fuzz.png", 1, 400);
  std::vector<float> rgba;
  fuzz(file_bytes(make_exr(rgba, ExrPixelType::kHalf, "f1.exr")), "fuzz_half.exr", 2, 300);
  fuzz(file_bytes(make_exr(rgba, ExrPixelType::kFloat, "f2.exr")), "fuzz_float.exr", 3, 300);
  std::vector<float> rgb(kW * kH * 3, 0.5f);
  const fs::path p = temp_dir() / "fuzz.hdr";
  assert_true(stbi_write_hdr(p.string().c_str(), kW, kH, 3, rgb.data()) != 0);
  fuzz(file_bytes(p), "fuzz.hdr", 4, 300);
}

// Issue 17 (found by tests/fuzz/fuzz_texture): a JPEG Huffman table that declares more
// than 256 codes made stb_image 2.27 write past its size table; it is refused with the
// count named, and the JPEG it was made from still reads. Likewise a scan that uses a
// table no DHT defined.
void ImageRead_jpeg_damaged_huffman_tables_are_refused(void** state) {
  std::vector<uint8_t> rgb(std::size_t(kW) * kH * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = uint8_t(i * 7);
  const fs::path p = temp_dir() / "huffman.jpg";
  assert_true(stbi_write_jpg(p.string().c_str(), kW, kH, 3, rgb.data(), 90) != 0);
  std::vector<uint8_t> jpeg = file_bytes(p);
  assert_int_equal(read_image_memory(jpeg.data(), jpeg.size(), "whole.jpg").width, kW);
  std::size_t dht = 0;
  for (std::size_t i = 2; i + 1 < jpeg.size() && !dht; ++i)
    if (jpeg[i] == 0xFF && jpeg[i + 1] == 0xC4) dht = i;
  assert_true(dht > 0);
  for (int i = 0; i < 16; ++i) jpeg[dht + 5 + i] = 20;  // 320 codes in the first table
  const std::string e = memory_error_of(jpeg, "huffman.jpg");
  assert_true(e.find("huffman.jpg: cannot decode JPEG: Huffman table 0 declares 320 codes (at most 256)") == 0);
  // A scan naming a table no DHT defined (stb_image would decode with uninitialized
  // tables; found by tests/fuzz/fuzz_environment).
  std::vector<uint8_t> undefined = file_bytes(p);
  std::size_t sos = 0;
  for (std::size_t i = 2; i + 1 < undefined.size() && !sos; ++i)
    if (undefined[i] == 0xFF && undefined[i + 1] == 0xDA) sos = i;
  assert_true(sos > 0);
  undefined[sos + 6] = 0x22;  // the first component's DC and AC tables: 2 and 2
  const std::string u = memory_error_of(undefined, "undefined.jpg");
  assert_true(u.find("undefined.jpg: cannot decode JPEG: scan 0 uses Huffman table DC 2, which no DHT segment before it "
                     "defines") == 0);
}

// Issue 17 (found by tests/fuzz/fuzz_texture): a run-length HDR scanline with an empty
// run made stb_image loop forever; it is refused with the scanline named.
void ImageRead_hdr_empty_run_is_refused(void** state) {
  std::string text = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 16\n";
  text += std::string("\x02\x02\x00\x10", 4);
  text += std::string(1, '\0');  // a run of no pixels
  text += std::string(200, '\x01');
  const std::string e = memory_error_of(std::vector<uint8_t>(text.begin(), text.end()), "empty_run.hdr");
  assert_true(e.find("empty_run.hdr: cannot decode HDR: an empty run-length run in scanline 0 of 2") == 0);
}

// Issue 17 (found by tests/fuzz/fuzz_environment): an EXR header attribute declaring
// more bytes than the file holds made OpenEXR reserve them first (1.9 GB for 2 kB);
// it is refused before OpenEXR reads the header.
void ImageRead_exr_attribute_beyond_the_file_is_refused(void** state) {
  std::vector<float> rgba;
  std::vector<uint8_t> exr = file_bytes(make_exr(rgba, ExrPixelType::kHalf, "attribute.exr"));
  assert_true(exr.size() > 32 && std::string(reinterpret_cast<const char*>(exr.data()) + 8) == "channels");
  const std::size_t size_at = 8 + sizeof "channels" + sizeof "chlist";
  exr[size_at] = 0xff, exr[size_at + 1] = 0xff, exr[size_at + 2] = 0xff, exr[size_at + 3] = 0x7f;
  const std::string e = memory_error_of(exr, "attribute.exr");
  assert_true(e.find("attribute.exr: cannot decode EXR: header attribute 0 declares 2147483647 bytes, more than the "
                     "file holds") == 0);
}

// Issue 17 (found by tests/fuzz/fuzz_environment in CI): OpenEXR reads a fixed-size
// value (a box2i: 16 bytes) whatever size its attribute declares, so a box2i declaring
// 1 byte hid the attributes behind it from the size check (one declared a 1.9 GB
// string); a declared size that differs from the type's is refused.
void ImageRead_exr_fixed_size_attribute_of_another_size_is_refused(void** state) {
  std::vector<float> rgba;
  std::vector<uint8_t> exr = file_bytes(make_exr(rgba, ExrPixelType::kHalf, "box.exr"));
  const uint8_t pattern[] = {'d', 'a', 't', 'a', 'W', 'i', 'n', 'd', 'o', 'w', 0, 'b', 'o', 'x', '2', 'i', 0};
  auto it = std::search(exr.begin(), exr.end(), std::begin(pattern), std::end(pattern));
  assert_true(it != exr.end());
  const std::size_t size_at = std::size_t(it - exr.begin()) + sizeof pattern;
  assert_int_equal(exr[size_at], 16);
  exr[size_at] = 1;
  const std::string e = memory_error_of(exr, "box.exr");
  assert_true(e.find("box.exr: cannot decode EXR: header attribute ") == 0);
  assert_true(e.find(" of type box2i declares 1 bytes, its type has 16") != std::string::npos);
}

// A channel list whose declared size differs from what its channels take (OpenEXR
// reads it up to its empty name): refused, naming both sizes; the file as written
// still loads.
void ImageRead_exr_channel_list_of_another_size_is_refused(void** state) {
  std::vector<float> rgba;
  std::vector<uint8_t> exr = file_bytes(make_exr(rgba, ExrPixelType::kHalf, "chlist.exr"));
  const uint8_t pattern[] = {'c', 'h', 'a', 'n', 'n', 'e', 'l', 's', 0, 'c', 'h', 'l', 'i', 's', 't', 0};
  auto it = std::search(exr.begin(), exr.end(), std::begin(pattern), std::end(pattern));
  assert_true(it != exr.end());
  const std::size_t size_at = std::size_t(it - exr.begin()) + sizeof pattern;
  assert_string_equal(memory_error_of(exr, "chlist.exr").c_str(), "");
  const uint8_t declared = exr[size_at];
  exr[size_at] = uint8_t(declared - 1);
  const std::string e = memory_error_of(exr, "chlist.exr");
  assert_true(e.find("chlist.exr: cannot decode EXR: header attribute ") == 0);
  assert_true(e.find(" of type chlist declares " + std::to_string(declared - 1) + " bytes, its content takes " +
                     std::to_string(declared)) != std::string::npos);
}

int remove_temp_dir(void** state) {
  std::error_code ec;
  fs::remove_all(temp_dir(), ec);
  return 0;
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(ImageRead_png_8bit_round_trip_is_exact),
      cmocka_unit_test(ImageRead_exr_float_round_trip_is_exact_and_half_within_half_precision),
      cmocka_unit_test(ImageRead_hdr_round_trip_within_rgbe_precision),
      cmocka_unit_test(ImageRead_errors_name_the_file),
      cmocka_unit_test(ImageRead_truncated_files_throw),
      cmocka_unit_test(ImageRead_png_header_is_checked_before_decoding),
      cmocka_unit_test(ImageRead_byte_flips_never_crash),
      cmocka_unit_test(ImageRead_jpeg_damaged_huffman_tables_are_refused),
      cmocka_unit_test(ImageRead_hdr_empty_run_is_refused),
      cmocka_unit_test(ImageRead_exr_attribute_beyond_the_file_is_refused),
      cmocka_unit_test(ImageRead_exr_fixed_size_attribute_of_another_size_is_refused),
      cmocka_unit_test(ImageRead_exr_channel_list_of_another_size_is_refused),
  };
  return cmocka_run_group_tests(tests, nullptr, remove_temp_dir);
}
