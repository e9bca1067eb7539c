// EXR and PNG writing: round trips, AOV layers, errors naming the file.

#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <vector>

#include "image/image_io.h"

#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#include <stb/stb_image.h>

// CMocka last: its macros (fail, ...) clash with standard headers.
#include "test_util.h"

using namespace coray;

static std::string temp_path(const char* name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "coray_image_io_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

static void fill(Framebuffer& fb) {
  for (int y = 0; y < fb.height(); ++y)
    for (int x = 0; x < fb.width(); ++x) {
      float* p = fb.pixel(x, y);
      p[0] = 0.001f * float(x + 1) * float(y + 1);
      p[1] = 1000.0f + float(x);
      p[2] = 1.0f / float(1 + x + y);
      p[3] = 0.5f;
      if (fb.depth()) fb.depth()[y * fb.depth_stride() + x] = 1000.0f + 0.125f * float(x + 7 * y);
      if (fb.normal())
        for (int c = 0; c < 3; ++c) fb.normal()[y * fb.normal_stride() + 3 * x + c] = float(c) - 1.0f + 0.01f * float(x);
      if (fb.albedo())
        for (int c = 0; c < 3; ++c) fb.albedo()[y * fb.albedo_stride() + 3 * x + c] = 0.1f * float(c + 1);
      if (fb.primitive_id()) fb.primitive_id()[y * fb.primitive_id_stride() + x] = uint32_t(x * 1000 + y);
    }
}

static void exr_round_trip(ExrPixelType type, float rel_tol) {
  Framebuffer fb(37, 21);
  fill(fb);
  const std::string path = temp_path(type == ExrPixelType::kHalf ? "rt_half.exr" : "rt_float.exr");
  write_exr(path, fb, type);
  const ExrRgbaImage img = read_exr_rgba(path);
  assert_int_equal(img.width, 37);
  assert_int_equal(img.height, 21);
  for (int y = 0; y < 21; ++y)
    for (int x = 0; x < 37; ++x)
      for (int c = 0; c < 4; ++c) {
        const float a = fb.pixel(x, y)[c], b = img.rgba[(std::size_t(y) * 37 + x) * 4 + c];
        if (!(std::fabs(a - b) <= rel_tol * std::fabs(a))) {
          fprintf(stderr, "pixel (%d, %d) channel %d: wrote %.9g read %.9g\n", x, y, c, a, b);
          fail();
        }
      }
}

// Half precision: 11 significant bits, nearest rounding -> relative error <= 2^-11.
static void exr_half_round_trip(void**) { exr_round_trip(ExrPixelType::kHalf, 1.0f / 2048.0f); }
static void exr_float_round_trip(void**) { exr_round_trip(ExrPixelType::kFloat, 0.0f); }

static void exr_raw_pointer_with_stride(void**) {
  std::vector<float> rgba(10 * 3 * 4 + 8 * 3, -1.0f);  // stride 48 floats for width 10
  for (int y = 0; y < 3; ++y)
    for (int i = 0; i < 40; ++i) rgba[y * 48 + i] = float(y * 40 + i);
  const std::string path = temp_path("raw.exr");
  write_exr(path, rgba.data(), 10, 3, ExrPixelType::kFloat, 48);
  const ExrRgbaImage img = read_exr_rgba(path);
  for (int y = 0; y < 3; ++y)
    for (int i = 0; i < 40; ++i) assert_true(img.rgba[y * 40 + i] == float(y * 40 + i));
}

static void exr_aov_layers(void**) {
  for (ExrPixelType type : {ExrPixelType::kHalf, ExrPixelType::kFloat}) {
    Framebuffer fb(19, 11, kAovAll);
    fill(fb);
    const std::string path = temp_path("aov.exr");
    write_exr(path, fb, type);
    const std::vector<std::string> names = read_exr_channel_names(path);
    const std::vector<std::string> expect = {"A",        "B",        "G",        "R",        "albedo.B",
                                             "albedo.G", "albedo.R", "depth.Z",  "normal.X", "normal.Y",
                                             "normal.Z", "primid.id"};
    assert_int_equal(names.size(), expect.size());
    for (std::size_t i = 0; i < names.size(); ++i) assert_string_equal(names[i].c_str(), expect[i].c_str());
    const float tol = type == ExrPixelType::kHalf ? 1.0f / 2048.0f : 0.0f;
    const std::vector<float> depth = read_exr_channel(path, "depth.Z");  // always FLOAT: exact
    const std::vector<float> ny = read_exr_channel(path, "normal.Y");
    const std::vector<float> ab = read_exr_channel(path, "albedo.B");
    const std::vector<uint32_t> id = read_exr_channel_uint(path, "primid.id");
    for (int y = 0; y < 11; ++y)
      for (int x = 0; x < 19; ++x) {
        const std::size_t i = std::size_t(y) * 19 + x;
        assert_true(depth[i] == fb.depth()[y * fb.depth_stride() + x]);
        const float n = fb.normal()[y * fb.normal_stride() + 3 * x + 1];
        assert_true(std::fabs(ny[i] - n) <= tol * std::fabs(n));
        const float a = fb.albedo()[y * fb.albedo_stride() + 3 * x + 2];
        assert_true(std::fabs(ab[i] - a) <= tol * a);
        assert_int_equal(id[i], uint32_t(x * 1000 + y));
      }
  }
}

static void png_written_and_readable(void**) {
  const int w = 13, h = 7;
  std::vector<uint8_t> px(std::size_t(w) * h * 4);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = uint8_t(i * 37 + 11);
  const std::string path = temp_path("out.png");
  write_png(path, px.data(), w, h);
  int rw = 0, rh = 0, comp = 0;
  uint8_t* data = stbi_load(path.c_str(), &rw, &rh, &comp, 4);
  assert_non_null(data);
  assert_int_equal(rw, w);
  assert_int_equal(rh, h);
  assert_int_equal(comp, 4);
  assert_memory_equal(data, px.data(), px.size());
  stbi_image_free(data);
}

template <typename Fn>
static void expect_error_naming(const std::string& path, Fn fn) {
  bool threw = false;
  try {
    fn();
  } catch (const std::runtime_error& e) {
    threw = true;
    if (std::string(e.what()).find(path) == std::string::npos) {
      fprintf(stderr, "message '%s' does not name '%s'\n", e.what(), path.c_str());
      fail();
    }
  }
  assert_true(threw);
}

static void bad_path_throws_naming_file(void**) {
  const std::string bad = "/nonexistent_dir_coray/sub/img";
  Framebuffer fb(4, 4);
  std::vector<uint8_t> px(64, 0);
  expect_error_naming(bad + ".exr", [&] { write_exr(bad + ".exr", fb); });
  expect_error_naming(bad + ".exr", [&] { write_exr(bad + ".exr", fb.rgba(), 4, 4); });
  expect_error_naming(bad + ".png", [&] { write_png(bad + ".png", px.data(), 4, 4); });
  expect_error_naming(bad + ".exr", [&] { read_exr_rgba(bad + ".exr"); });
  // Not an EXR file.
  const std::string png = temp_path("not_exr.png");
  write_png(png, px.data(), 4, 4);
  expect_error_naming(png, [&] { read_exr_rgba(png); });
  // Missing channel.
  const std::string exr = temp_path("no_aov.exr");
  write_exr(exr, fb);
  expect_error_naming(exr, [&] { read_exr_channel(exr, "depth.Z"); });
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(exr_half_round_trip),        cmocka_unit_test(exr_float_round_trip),
      cmocka_unit_test(exr_raw_pointer_with_stride), cmocka_unit_test(exr_aov_layers),
      cmocka_unit_test(png_written_and_readable),   cmocka_unit_test(bad_path_throws_naming_file),
  };
  return cmocka_run_group_tests_name("ImageIo", tests, nullptr, nullptr);
}
