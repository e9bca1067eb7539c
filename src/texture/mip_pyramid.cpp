#include "texture/mip_pyramid.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <tbb/parallel_for.h>

namespace coray {

float srgb_to_linear(float x) {
  if (!(x > 0.0f)) return 0.0f;
  if (x >= 1.0f) return 1.0f;
  return x <= 0.04045f ? x / 12.92f : float(std::pow((double(x) + 0.055) / 1.055, 2.4));
}

namespace {

// One axis of the filter: n source texels at stride `step` floats -> next_size(n)
// destination texels at the same stride. Weights sum to 1 per output texel and every
// input texel gets total weight m / n (odd) or 1/2 (even).
inline void filter_line(const float* src, int n, std::ptrdiff_t step, float* dst) {
  if (n == 1) {
    for (int c = 0; c < 4; ++c) dst[c] = src[c];
    return;
  }
  const int m = n / 2;
  if ((n & 1) == 0) {
    for (int i = 0; i < m; ++i) {
      const float* a = src + 2 * i * step;
      for (int c = 0; c < 4; ++c) dst[i * step + c] = 0.5f * (a[c] + a[step + c]);
    }
    return;
  }
  const float inv_n = 1.0f / float(n);
  const float w1 = float(m) * inv_n;
  for (int i = 0; i < m; ++i) {
    const float w0 = float(m - i) * inv_n, w2 = float(i + 1) * inv_n;
    const float* a = src + 2 * i * step;
    for (int c = 0; c < 4; ++c) dst[i * step + c] = w0 * a[c] + w1 * a[step + c] + w2 * a[2 * step + c];
  }
}

void check_image(int width, int height, std::size_t floats) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("mip pyramid: empty image (" + std::to_string(width) + " x " + std::to_string(height) + ")");
  if (floats != std::size_t(width) * height * 4) throw std::invalid_argument("mip pyramid: texel count does not match the size");
  // All levels together must be addressable with int32 texel indices times 4.
  if (std::size_t(width) * height > (std::size_t(1) << 28))
    throw std::invalid_argument("mip pyramid: image too large (" + std::to_string(width) + " x " + std::to_string(height) + ")");
}

}  // namespace

void MipPyramid::downsample(const float* src, int w, int h, float* dst) {
  const int nw = next_size(w);
  // x pass: h rows of w -> h rows of nw, then y pass: columns of h -> nh.
  std::vector<float> tmp(std::size_t(nw) * h * 4);
  tbb::parallel_for(0, h, [&](int y) { filter_line(src + std::size_t(y) * w * 4, w, 4, tmp.data() + std::size_t(y) * nw * 4); });
  tbb::parallel_for(0, nw, [&](int x) { filter_line(tmp.data() + std::size_t(x) * 4, h, std::ptrdiff_t(nw) * 4, dst + std::size_t(x) * 4); });
}

MipPyramid MipPyramid::build_linear(int width, int height, const float* rgba) {
  check_image(width, height, std::size_t(width > 0 ? width : 0) * (height > 0 ? height : 0) * 4);
  MipPyramid p;
  std::size_t total = 0;
  for (int w = width, h = height;; w = next_size(w), h = next_size(h)) {
    p.offset_.push_back(int32_t(total));
    p.width_.push_back(w);
    p.height_.push_back(h);
    total += std::size_t(w) * h;
    if (w == 1 && h == 1) break;
  }
  p.texels_.resize(total * 4);
  std::copy(rgba, rgba + std::size_t(width) * height * 4, p.texels_.begin());
  for (int l = 1; l < p.level_count(); ++l)
    downsample(p.texels_.data() + std::size_t(p.offset_[l - 1]) * 4, p.width_[l - 1], p.height_[l - 1],
               p.texels_.data() + std::size_t(p.offset_[l]) * 4);
  return p;
}

MipPyramid MipPyramid::build(const ImageRGBA& image, TextureEncoding encoding) {
  check_image(image.width, image.height, image.rgba.size());
  if (!image.integer_encoded || encoding == TextureEncoding::kLinear)
    return build_linear(image.width, image.height, image.rgba.data());
  // sRGB colour map: decode RGB exactly (alpha is linear), then filter.
  std::vector<float> linear(image.rgba);
  for (std::size_t i = 0; i < linear.size(); i += 4)
    for (int c = 0; c < 3; ++c) linear[i + c] = srgb_to_linear(linear[i + c]);
  return build_linear(image.width, image.height, linear.data());
}

MipPyramid MipPyramid::from_levels(const std::vector<ImageRGBA>& levels) {
  if (levels.empty()) throw std::invalid_argument("mip pyramid: no levels");
  check_image(levels[0].width, levels[0].height, levels[0].rgba.size());
  MipPyramid p;
  std::size_t total = 0;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const ImageRGBA& level = levels[l];
    check_image(level.width, level.height, level.rgba.size());
    if (l > 0 && (level.width != next_size(levels[l - 1].width) || level.height != next_size(levels[l - 1].height)))
      throw std::invalid_argument("mip pyramid: level " + std::to_string(l) + " has the wrong size");
    p.offset_.push_back(int32_t(total));
    p.width_.push_back(level.width);
    p.height_.push_back(level.height);
    total += std::size_t(level.width) * level.height;
    p.texels_.insert(p.texels_.end(), level.rgba.begin(), level.rgba.end());
  }
  if (p.width_.back() != 1 || p.height_.back() != 1) throw std::invalid_argument("mip pyramid: the last level is not 1 x 1");
  return p;
}

}  // namespace coray
