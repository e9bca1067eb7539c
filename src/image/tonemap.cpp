// Tone mapping: statistics and parameter resolution (see tonemap.h). Baseline x86-64
// code; the kernels are in tonemap_kernels_isa.cpp (one table per ISA).
#include "image/tonemap.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "image/tonemap_kernels.h"

namespace coray {

namespace {

// The kernels a call runs: the caller's table (a device's), else the scalar reference.
const TonemapKernels& kernels_or_scalar(const TonemapKernels* kernels) {
  return kernels ? *kernels : *tonemap_kernels_scalar();
}

void check_view(const RgbaImageView& image) {
  if (!image.pixels) throw std::invalid_argument("tone mapping: image pixels are null");
  if (image.width < 1 || image.height < 1)
    throw std::invalid_argument("tone mapping: image size " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " is not at least 1x1");
  if (image.row_stride < 4 * std::size_t(image.width))
    throw std::invalid_argument("tone mapping: row stride " + std::to_string(image.row_stride) +
                                " < 4 * width " + std::to_string(4 * std::size_t(image.width)));
}

// Runs fn(y0, y1) over [0, n), in parallel (grain: rows) or in this thread.
template <typename Fn>
void for_rows(int n, bool parallel, int grain, const Fn& fn) {
  if (!parallel || n <= grain) {
    fn(0, n);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, n, grain),
                    [&](const tbb::blocked_range<int>& r) { fn(r.begin(), r.end()); });
}

std::array<uint8_t, kSrgb8TableSize> make_srgb8_table() {
  std::array<uint8_t, kSrgb8TableSize> t{};
  for (int i = 0; i < kSrgb8TableSize; ++i) {
    const double v = double(i) / double(kSrgb8TableSize - 1);
    const double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
    t[i] = uint8_t(std::clamp(std::floor(e * 255.0 + 0.5), 0.0, 255.0));
  }
  return t;
}

float clampf(float v, float lo, float hi) { return std::isnan(v) ? lo : std::min(std::max(v, lo), hi); }

TonemapMapParams resolve_params(const RgbaImageView& image, const TonemapSettings& s) {
  TonemapMapParams p;
  p.op = s.op;
  p.encoding = s.encoding;
  p.inv_gamma = 1.0f / clampf(s.gamma, 0.1f, 10.0f);
  p.dither = s.dither;
  p.srgb8_codes = srgb8_table();
  switch (s.op) {
    case TonemapOperator::kReinhard: {
      const float key = clampf(s.key, 1e-6f, 1e6f);
      float log_average = s.log_average;
      float max_block = 0.0f;
      const bool measure = !(log_average > 0.0f && std::isfinite(log_average));
      const bool auto_white = !(s.white > 0.0f);
      if (measure || auto_white) {
        const TonemapKernels& k = kernels_or_scalar(s.kernels);
        const bool have_blocks = s.blocks && s.blocks->width == image.width && s.blocks->height == image.height &&
                                 s.blocks->kernels == &k;
        const LuminanceStats st = have_blocks ? luminance_stats_from_blocks(*s.blocks, s.delta)
                                              : luminance_stats(image, s.delta, &k, s.parallel);
        if (measure) log_average = st.log_average;
        max_block = st.max_block;
      }
      p.scale = std::min(key / std::max(log_average, 1e-30f), 1e12f);
      const double white = auto_white ? std::max(1.0, double(p.scale) * double(max_block)) : double(s.white);
      const double w = std::max(white, 1e-3);
      p.inv_white2 = std::isinf(w) ? 0.0f : float(1.0 / (w * w));
      break;
    }
    case TonemapOperator::kExposure:
      p.scale = float(std::exp2(double(clampf(s.exposure_ev, -64.0f, 64.0f))));
      break;
    case TonemapOperator::kClamp:
    default:
      p.op = TonemapOperator::kClamp;
      p.scale = 1.0f;
      break;
  }
  if (p.encoding != TonemapEncoding::kGamma && p.encoding != TonemapEncoding::kLinear)
    p.encoding = TonemapEncoding::kSrgb;
  return p;
}

}  // namespace

const uint8_t* srgb8_table() {
  static const std::array<uint8_t, kSrgb8TableSize> table = make_srgb8_table();
  return table.data();
}

void reset_luminance_blocks(LuminanceBlocks& blocks, int width, int height, const TonemapKernels* kernels) {
  if (width < 1 || height < 1)
    throw std::invalid_argument("luminance blocks: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is not at least 1x1");
  blocks.kernels = &kernels_or_scalar(kernels);
  blocks.width = width;
  blocks.height = height;
  blocks.blocks_x = (width + kLogAverageBlock - 1) / kLogAverageBlock;
  blocks.blocks_y = (height + kLogAverageBlock - 1) / kLogAverageBlock;
  blocks.values.assign(std::size_t(blocks.blocks_x) * std::size_t(blocks.blocks_y), 0.0f);
}

void reduce_luminance_blocks(const RgbaImageView& image, int x0, int y0, int x1, int y1, LuminanceBlocks& blocks) {
  check_view(image);
  constexpr int B = kLogAverageBlock;
  auto bad = [&](const char* what) {
    throw std::invalid_argument(std::string("luminance blocks: ") + what + " (rectangle [" + std::to_string(x0) +
                                ", " + std::to_string(x1) + ") x [" + std::to_string(y0) + ", " +
                                std::to_string(y1) + ") of a " + std::to_string(image.width) + "x" +
                                std::to_string(image.height) + " image)");
  };
  if (image.width != blocks.width || image.height != blocks.height) bad("the blocks were reset for another size");
  if (x0 < 0 || y0 < 0 || x1 > image.width || y1 > image.height || x0 >= x1 || y0 >= y1) bad("empty or outside");
  if (x0 % B || y0 % B || (x1 % B && x1 != image.width) || (y1 % B && y1 != image.height))
    bad("not on block boundaries");
  // The rectangle as an image of its own: its blocks are the image's blocks.
  const RgbaImageView sub{image.pixels + std::size_t(y0) * image.row_stride + 4 * std::size_t(x0), x1 - x0, y1 - y0,
                          image.row_stride};
  const int bw = (sub.width + B - 1) / B, bh = (sub.height + B - 1) / B;
  const TonemapKernels& k = *blocks.kernels;
  float* out = blocks.values.data() + std::size_t(y0 / B) * std::size_t(blocks.blocks_x) + std::size_t(x0 / B);
  if (bw == blocks.blocks_x) {
    k.reduce_blocks(sub, 0, bh, out);
    return;
  }
  // Narrower than the image: one block row at a time, each straight into its place.
  for (int by = 0; by < bh; ++by) k.reduce_blocks(sub, by, by + 1, out + std::size_t(by) * std::size_t(blocks.blocks_x));
}

LuminanceStats luminance_stats_from_blocks(const LuminanceBlocks& blocks, float delta) {
  if (blocks.values.size() != std::size_t(blocks.blocks_x) * std::size_t(blocks.blocks_y) || blocks.values.empty())
    throw std::invalid_argument("luminance blocks: not reset for an image");
  const TonemapKernels& k = *blocks.kernels;
  if (!(delta > 0.0f) || !std::isfinite(delta)) delta = kDefaultDelta;
  LuminanceStats st;
  st.blocks_x = blocks.blocks_x;
  st.blocks_y = blocks.blocks_y;
  // Pass 2: log sum over the reduced copy (1/16 of the pixels; one thread is enough).
  // Each block counts by its pixel share: the kernel sums every block with weight 1,
  // then the partial blocks of the right column and bottom row are corrected here
  // (weight = pixels / 16) so that the mean is over area, as at full resolution.
  double sum = 0.0;
  float max_block = 0.0f;
  k.log_sum(blocks.values.data(), blocks.values.size(), delta, &sum, &max_block);
  const int B = kLogAverageBlock;
  const std::size_t bx = std::size_t(st.blocks_x);
  const int last_w = blocks.width - (st.blocks_x - 1) * B, last_h = blocks.height - (st.blocks_y - 1) * B;
  if (last_w != B || last_h != B) {
    for (int by = 0; by < st.blocks_y; ++by)
      for (int bxi = 0; bxi < st.blocks_x; ++bxi) {
        const int bw = bxi == st.blocks_x - 1 ? last_w : B, bh = by == st.blocks_y - 1 ? last_h : B;
        if (bw == B && bh == B) continue;
        const double weight = double(bw * bh) / double(B * B);
        sum += (weight - 1.0) * std::log2(double(delta) + double(blocks.values[by * bx + bxi]));
      }
  }
  const double area_in_blocks = double(blocks.width) * double(blocks.height) / double(B * B);
  st.log_average = float(std::exp2(sum / area_in_blocks));
  st.max_block = max_block;
  return st;
}

LuminanceStats luminance_stats(const RgbaImageView& image, float delta, const TonemapKernels* kernels, bool parallel) {
  check_view(image);
  LuminanceBlocks blocks;
  reset_luminance_blocks(blocks, image.width, image.height, kernels);
  const TonemapKernels& k = *blocks.kernels;
  const std::size_t bx = std::size_t(blocks.blocks_x);
  // Pass 1: the reduced copy (grain: 4 block rows = 16 image rows).
  for_rows(blocks.blocks_y, parallel, 4,
           [&](int b0, int b1) { k.reduce_blocks(image, b0, b1, blocks.values.data() + b0 * bx); });
  return luminance_stats_from_blocks(blocks, delta);
}

void tonemap_to_rgba8(const RgbaImageView& image, const TonemapSettings& settings, uint8_t* dst,
                      std::size_t dst_row_stride) {
  check_view(image);
  if (!dst) throw std::invalid_argument("tone mapping: destination is null");
  if (dst_row_stride < 4 * std::size_t(image.width))
    throw std::invalid_argument("tone mapping: destination row stride " + std::to_string(dst_row_stride) +
                                " bytes < 4 * width");
  const TonemapKernels& k = kernels_or_scalar(settings.kernels);
  const TonemapMapParams p = resolve_params(image, settings);
  for_rows(image.height, settings.parallel, 8, [&](int y0, int y1) { k.map_rgba8(image, y0, y1, p, dst, dst_row_stride); });
}

void tonemap_to_float(const RgbaImageView& image, const TonemapSettings& settings, float* dst,
                      std::size_t dst_row_stride) {
  check_view(image);
  if (!dst) throw std::invalid_argument("tone mapping: destination is null");
  if (dst_row_stride < 4 * std::size_t(image.width))
    throw std::invalid_argument("tone mapping: destination row stride " + std::to_string(dst_row_stride) +
                                " floats < 4 * width");
  const TonemapKernels& k = kernels_or_scalar(settings.kernels);
  const TonemapMapParams p = resolve_params(image, settings);
  for_rows(image.height, settings.parallel, 8, [&](int y0, int y1) { k.map_float(image, y0, y1, p, dst, dst_row_stride); });
}

}  // namespace coray
