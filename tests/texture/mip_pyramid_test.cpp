// MipPyramid: level sizes for any image size, the box filter conserving the mean on
// every level, constant images staying constant, sRGB decoding before filtering.
#include "test_util.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "texture/mip_pyramid.h"

using namespace coray;

namespace {

std::vector<float> random_rgba(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(0.0f, 1.0f);
  std::vector<float> px(std::size_t(w) * h * 4);
  for (float& v : px) v = dist(rng);
  return px;
}

double level_mean(const MipPyramid& p, int level, int c) {
  const float* t = p.level_texels(level);
  const std::size_t n = std::size_t(p.width(level)) * p.height(level);
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += t[i * 4 + c];
  return sum / double(n);
}

const int kSizes[][2] = {{1, 1}, {2, 2}, {3, 3}, {7, 5}, {64, 64}, {100, 37}, {1, 9}, {17, 1}, {513, 257}, {255, 256}};

void MipPyramid_sizes_halve_down_to_one(void** state) {
  for (const auto& s : kSizes) {
    const std::vector<float> px = random_rgba(s[0], s[1], 1);
    const MipPyramid p = MipPyramid::build_linear(s[0], s[1], px.data());
    int w = s[0], h = s[1], levels = 1;
    while (w > 1 || h > 1) {
      w = w > 1 ? w / 2 : 1;
      h = h > 1 ? h / 2 : 1;
      ++levels;
    }
    assert_int_equal(p.level_count(), levels);
    for (int l = 1; l < p.level_count(); ++l) {
      assert_int_equal(p.width(l), MipPyramid::next_size(p.width(l - 1)));
      assert_int_equal(p.height(l), MipPyramid::next_size(p.height(l - 1)));
    }
    assert_int_equal(p.width(p.level_count() - 1), 1);
    assert_int_equal(p.height(p.level_count() - 1), 1);
  }
}

// Every input texel gets the same total weight (1/2 even, m/n odd), so each level's
// mean is the base mean; measured worst relative deviation ~1e-7 (float rounding).
void MipPyramid_box_filter_conserves_the_mean(void** state) {
  double worst = 0.0;
  for (const auto& s : kSizes) {
    const std::vector<float> px = random_rgba(s[0], s[1], unsigned(s[0] * 131 + s[1]));
    const MipPyramid p = MipPyramid::build_linear(s[0], s[1], px.data());
    for (int c = 0; c < 4; ++c) {
      const double base = level_mean(p, 0, c);
      for (int l = 1; l < p.level_count(); ++l) worst = std::fmax(worst, std::fabs(level_mean(p, l, c) - base) / base);
    }
  }
  std::printf("mip mean conservation: worst relative deviation %.3g over %zu sizes\n", worst, std::size(kSizes));
  assert_true(worst < 2e-6);
}

void MipPyramid_constant_image_stays_constant(void** state) {
  const int w = 37, h = 23;
  std::vector<float> px(std::size_t(w) * h * 4);
  for (std::size_t i = 0; i < px.size(); i += 4) {
    px[i] = 0.3f;
    px[i + 1] = 0.7f;
    px[i + 2] = 12.5f;
    px[i + 3] = 1.0f;
  }
  const MipPyramid p = MipPyramid::build_linear(w, h, px.data());
  for (int l = 0; l < p.level_count(); ++l) {
    const float* t = p.level_texels(l);
    for (int i = 0; i < p.width(l) * p.height(l); ++i) {
      assert_true(std::fabs(t[i * 4 + 0] - 0.3f) < 1e-6f);
      assert_true(std::fabs(t[i * 4 + 1] - 0.7f) < 1e-6f);
      assert_true(std::fabs(t[i * 4 + 2] - 12.5f) < 2e-5f);
      assert_true(std::fabs(t[i * 4 + 3] - 1.0f) < 1e-6f);
    }
  }
}

// A black/white 8-bit colour map: sRGB decoding happens before filtering, so level 1
// of a 2 x 1 black/white pair is 0.5 in linear (not the decoded 0.5 code, 0.214).
void MipPyramid_srgb_colour_maps_are_decoded_before_filtering(void** state) {
  ImageRGBA image;
  image.width = 2;
  image.height = 1;
  image.integer_encoded = true;
  image.rgba = {0.0f, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f, 1.0f, 0.5f};
  const MipPyramid colour = MipPyramid::build(image, TextureEncoding::kSrgb);
  assert_true(std::fabs(colour.level_texels(1)[0] - 0.5f) < 1e-6f);
  assert_true(std::fabs(colour.level_texels(1)[3] - 0.75f) < 1e-6f);  // alpha stays linear
  image.rgba = {0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
  const MipPyramid decoded = MipPyramid::build(image, TextureEncoding::kSrgb);
  assert_true(std::fabs(decoded.level_texels(0)[0] - 0.21404114f) < 1e-6f);
  assert_true(decoded.level_texels(0)[3] == 0.5f);
  const MipPyramid data = MipPyramid::build(image, TextureEncoding::kLinear);
  assert_true(data.level_texels(0)[0] == 0.5f);
  // Linear (EXR/HDR) images are never decoded.
  image.integer_encoded = false;
  assert_true(MipPyramid::build(image, TextureEncoding::kSrgb).level_texels(0)[0] == 0.5f);
  assert_true(std::fabs(srgb_to_linear(0.04045f) - 0.04045f / 12.92f) < 1e-9f);
  assert_true(srgb_to_linear(1.0f) == 1.0f && srgb_to_linear(0.0f) == 0.0f);
}

void MipPyramid_rejects_bad_input(void** state) {
  bool threw = false;
  try {
    MipPyramid::build_linear(0, 4, nullptr);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  assert_true(threw);
  ImageRGBA a;
  a.width = 4;
  a.height = 4;
  a.rgba.assign(64, 0.0f);
  ImageRGBA b;
  b.width = 3;  // should be 2
  b.height = 2;
  b.rgba.assign(24, 0.0f);
  threw = false;
  try {
    MipPyramid::from_levels({a, b});
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  assert_true(threw);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(MipPyramid_sizes_halve_down_to_one),
      cmocka_unit_test(MipPyramid_box_filter_conserves_the_mean),
      cmocka_unit_test(MipPyramid_constant_image_stays_constant),
      cmocka_unit_test(MipPyramid_srgb_colour_maps_are_decoded_before_filtering),
      cmocka_unit_test(MipPyramid_rejects_bad_input),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
