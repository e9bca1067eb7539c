// Tone mapping: from the framebuffer's linear RGB in cd/m^2 to display values.
//
// Pipeline (each step streams over the pixels once):
//   1. Statistics (Reinhard only, unless TonemapSettings::log_average is given): the
//      image is reduced by kLogAverageBlock x kLogAverageBlock box filtering of its
//      luminance (one pass over the full image, blocks at the right/bottom edges average
//      the pixels they have), then the log-average over the reduced copy (one pass over
//      1/16 of the data):   L_avg = exp( mean over blocks of log(delta + L_block) ),
//      the mean weighting each block by its pixel count (edge blocks count less),
//      Reinhard et al. 2002, eq. 1, with delta = TonemapSettings::delta.
//      The pass sums each block channel by channel straight from the interleaved rows
//      (max(v, 0) per value) and weights the sums once per block; a block whose sum
//      could hide a value above kMaxInput or +inf is summed again pixel by pixel with
//      the full input rule below, so the result is that of the rule in every case
//      (tests/image/tonemap_test.cpp, luminance_stats_special_blocks).
//      Down-sampling error: by Jensen's inequality the reduced value is never below the
//      full-resolution one, and equals it where each block is constant. For a block
//      whose pixels lie within a factor r of each other the error is at most
//      (1 + r)^2 / (4 r) (AM/GM of two values), e.g. +12.5% for r = 2 at pixel-level
//      contrast; smooth renders are far below that. Measured (tests/image/
//      tonemap_test.cpp): pixel checkerboard of 1 and 9 cd/m^2 +66.7% (exactly the
//      closed form 5/3), smooth gradient and band-limited noise < 0.1%.
//   2. Mapping, per pixel, by the operator:
//      kReinhard  L = Y(rgb) (Rec.709 luminance), L_s = (key / L_avg) * L,
//                 L_d = L_s (1 + L_s / L_white^2) / (1 + L_s)   (eq. 4, burn-out),
//                 rgb_out = rgb * L_d / L (colour scaled by the luminance ratio).
//                 The ratio is computed as scale * (1 + L_s / L_white^2) / (1 + L_s)
//                 (scale = key / L_avg) with one division (correctly rounded, every
//                 ISA): the float output is within a relative 1e-6 of the formula in
//                 double (measured <= 2.5e-7; tonemap_test.cpp,
//                 reinhard_matches_double_reference).
//                 L_white <= 0 selects max(1, the largest L_s of the reduced image)
//                 (the brightest block maps to 1, Reinhard's suggestion; never below
//                 1, so a flat image is not pushed to white); +inf gives
//                 L_s / (1 + L_s). L_white is clamped to >= 1e-3.
//      kExposure  rgb_out = rgb * 2^exposure_ev.
//      kClamp     rgb_out = rgb (the values taken as display values as they are).
//      Every operator then clamps each channel to [0, 1].
//   3. Encoding: kSrgb (IEC 61966-2-1 piecewise curve), kGamma (v^(1/gamma)) or
//      kLinear; the power function is fast_pow (fast_log2/fast_exp2 of
//      src/simd/fast_math.h). Output rgba8 (v * 255 rounded to nearest, optional
//      dithering of +-0.5 code value by a hash of (x, y); off by default) or float.
//      Alpha is clamped to [0, 1] (NaN -> 0) and never encoded.
//      rgba8 + kSrgb without dithering does not evaluate the curve: it looks the code
//      up in a table of 8192 exact codes (entry i = the IEC curve at i / 8191, in
//      double, rounded to nearest), at the index nearest to v * 8191 (ties to even;
//      the kernels round by adding 2^23, see tonemap_impl.h). The curve rises by at
//      most 12.92 * 255 code values per unit of v, so within half a table step it
//      changes by <= 0.21 code values and every looked-up code is within 1 of the
//      exactly rounded curve (none further). Tested over every table entry and cell and
//      over every 173rd float in [0, 1] plus both sides of every cell boundary in
//      tonemap_test.cpp (srgb8_table_cells_within_one_code,
//      srgb8_table_path_dense_floats: 0.63% differ by 1, monotone along the sweep);
//      checked once over all 1065353217 floats in [0, 1] for the scalar, SSE4 and AVX2
//      kernels: worst 1, 0.625% differ, monotone. Alpha there is the code nearest to
//      a * 255 (rounded by adding 2^23 as well). Dithered sRGB, kGamma and all float
//      output use fast_pow as above.
//
// Robustness (documented input handling, applied per channel before anything else):
//   NaN -> 0, negative (and -inf) -> 0, +inf in any colour channel -> the whole pixel
//   becomes kMaxInput in every channel (so it burns out to white under every operator
//   and encoding), finite values above
//   kMaxInput are clamped to kMaxInput. Black images, a single extreme pixel and any
//   mix of these give finite outputs in [0, 1] (no NaN). The operators are monotone
//   non-decreasing in L for a fixed chromaticity.
//
// SIMD: the kernels are templates on W (tonemap_impl.h) compiled per ISA
// (tonemap_kernels_isa.cpp); the caller passes the table of the ISA to run (a
// device's, TonemapSettings::kernels). Pixels are split
// into channel packets in registers (simd/transpose.h). The sRGB rgba8 table path runs
// 8 lanes on SSE4 and AVX2 (16 on AVX-512): its vector maths leaves rounded table
// indices and a scalar loop does the lookups, software-pipelined so that the two run
// at once on the vector and the integer units. The other mapping paths run two native
// packets side by side on SSE4 (W = 8) and AVX2 (W = 16), their dependency chain per
// packet being long; AVX-512 runs its native W = 16.
// Results of different ISAs agree to <= 1 code value in rgba8 and to a relative 1e-5
// (plus 1e-7 absolute) in float output (the ISAs differ only by FMA contraction and
// the lane order of the sums), as tests/image/tonemap_test.cpp checks.
//
// Speed: measured by bench/tonemap_bench against a memcpy of the same bytes; the
// figures are in docs/rendering.md ("Tone mapping") and docs/benchmarks.md.
//
// Thread-safety: the functions are reentrant; with parallel = true they run over
// rows with oneTBB in the calling thread's arena (grain: 8 rows for the mapping,
// 16 rows for the statistics).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace coray {

// A read-only view of interleaved linear RGBA floats (e.g. Framebuffer::rgba()).
// row_stride in floats (>= 4 * width); row 0 at the top.
struct RgbaImageView {
  const float* pixels = nullptr;
  int width = 0;
  int height = 0;
  std::size_t row_stride = 0;
};

enum class TonemapOperator : uint32_t { kReinhard = 0, kExposure = 1, kClamp = 2 };
enum class TonemapEncoding : uint32_t { kSrgb = 0, kGamma = 1, kLinear = 2 };

constexpr int kLogAverageBlock = 4;        // box reduction factor for the log-average
constexpr float kMaxInput = 1.0e30f;       // larger (and +inf) inputs are clamped to it
constexpr float kDefaultDelta = 1.0e-4f;   // cd/m^2, the delta of the log-average

struct LuminanceBlocks;  // below
struct TonemapKernels;   // tonemap_kernels.h: one ISA's kernels

struct TonemapSettings {
  TonemapOperator op = TonemapOperator::kReinhard;
  float key = 0.18f;         // Reinhard key a, > 0 (clamped to [1e-6, 1e6])
  float white = 0.0f;        // Reinhard L_white in scaled units; <= 0: auto (see above)
  float log_average = 0.0f;  // > 0: use this L_avg (cd/m^2) instead of measuring it
  float delta = kDefaultDelta;
  float exposure_ev = 0.0f;  // kExposure: scale 2^ev (ev clamped to [-64, 64])
  TonemapEncoding encoding = TonemapEncoding::kSrgb;
  float gamma = 2.2f;        // kGamma: v^(1/gamma), gamma clamped to [0.1, 10]
  bool dither = false;       // rgba8 only
  bool parallel = false;     // rows in parallel with oneTBB
  // The kernels that run: a device's table (render/isa_kernels.h); null: the scalar
  // reference kernels.
  const TonemapKernels* kernels = nullptr;
  // The image's reduced copy, when the caller has one (a render made it: see
  // LuminanceBlocks below). Used only where it matches the image's size and the
  // kernels' ISA; otherwise, or when null, the statistics are measured.
  const LuminanceBlocks* blocks = nullptr;
};

// Luminance statistics from the reduced image (step 1 above).
struct LuminanceStats {
  float log_average = 0.0f;     // exp(mean(log(delta + L_block))), cd/m^2
  float max_block = 0.0f;       // largest block mean luminance, cd/m^2
  int blocks_x = 0, blocks_y = 0;
};

// The image must be at least 1x1 with pixels != null (std::invalid_argument).
// kernels null: the scalar reference kernels.
LuminanceStats luminance_stats(const RgbaImageView& image, float delta = kDefaultDelta,
                               const TonemapKernels* kernels = nullptr, bool parallel = false);

// The reduced copy of step 1 as an object of its own, so that a renderer can make it
// tile by tile while each finished tile is still in cache: tone mapping that frame
// afterwards (TonemapSettings::blocks) reads the full image once, in the mapping pass,
// instead of twice. A block's mean depends on its own pixels only and every tile
// starts on a block boundary (64 = 16 blocks), so blocks made by rectangles equal, bit
// for bit, those luminance_stats() makes for the whole image with the same ISA's
// kernels; the statistics from them are then identical too.
struct LuminanceBlocks {
  int width = 0, height = 0;  // the image's size, pixels
  int blocks_x = 0, blocks_y = 0;
  const TonemapKernels* kernels = nullptr;  // the kernels that made the values
  std::vector<float> values;             // blocks_y rows of blocks_x block means, cd/m^2
};

// Sizes `blocks` for a width x height image (>= 1x1; std::invalid_argument below) to
// be reduced by `kernels` (null: the scalar reference kernels).
void reset_luminance_blocks(LuminanceBlocks& blocks, int width, int height, const TonemapKernels* kernels = nullptr);
// Reduces pixels [x0, x1) x [y0, y1) of `image` (the size `blocks` was reset for) into
// their blocks. x0 and y0 are multiples of kLogAverageBlock, x1 and y1 too or the
// image's edge (std::invalid_argument otherwise). Disjoint rectangles may be reduced
// from different threads at once.
void reduce_luminance_blocks(const RgbaImageView& image, int x0, int y0, int x1, int y1, LuminanceBlocks& blocks);
// Step 1's statistics from blocks that cover the whole image.
LuminanceStats luminance_stats_from_blocks(const LuminanceBlocks& blocks, float delta = kDefaultDelta);

// Tone maps into 8-bit RGBA (dst_row_stride in bytes, >= 4 * width).
void tonemap_to_rgba8(const RgbaImageView& image, const TonemapSettings& settings, uint8_t* dst,
                      std::size_t dst_row_stride);
// Tone maps into float RGBA in [0, 1] (dst_row_stride in floats, >= 4 * width). dst
// may equal image.pixels (in place) when the strides match.
void tonemap_to_float(const RgbaImageView& image, const TonemapSettings& settings, float* dst,
                      std::size_t dst_row_stride);

}  // namespace coray
