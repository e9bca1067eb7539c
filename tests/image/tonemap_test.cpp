// Tone mapping: log-average against double-precision references, monotonicity over a
// dense sweep of L in [0, 1e30] for every operator and encoding, finite and sane
// output for black / extreme / Inf / NaN / negative input, every ISA against scalar,
// the sRGB rgba8 table against the exact curve (every entry and cell, and a dense
// sweep of floats), the Reinhard factor against double precision, and every row width
// up to 40 (all packet remainders) writing exactly its pixels, and the reduced copy
// made tile by tile (as a render makes it) against the whole image's.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "texture/framebuffer.h"
#include "image/tonemap.h"
#include "image/tonemap_kernels.h"

// CMocka last: its macros (fail, ...) clash with standard headers.
#include "isa_kernel_lookup.h"
#include "test_util.h"

using namespace coray;

namespace {

// Each ISA's tone-mapping kernels from the device tables; null where the CPU lacks it.
const TonemapKernels* const kIsas[] = {
    family_kernels("scalar", &IsaKernels::tonemap), family_kernels("sse4", &IsaKernels::tonemap),
    family_kernels("avx2", &IsaKernels::tonemap), family_kernels("avx512", &IsaKernels::tonemap)};
const TonemapKernels* const kScalar = kIsas[0];
const TonemapOperator kOps[] = {TonemapOperator::kReinhard, TonemapOperator::kExposure, TonemapOperator::kClamp};
const TonemapEncoding kEncs[] = {TonemapEncoding::kSrgb, TonemapEncoding::kGamma, TonemapEncoding::kLinear};

struct Image {
  int w, h;
  std::vector<float> px;
  Image(int w_, int h_) : w(w_), h(h_), px(std::size_t(w_) * h_ * 4, 0.0f) {}
  float* at(int x, int y) { return px.data() + (std::size_t(y) * w + x) * 4; }
  RgbaImageView view() const { return {px.data(), w, h, std::size_t(w) * 4}; }
  void set(int x, int y, float r, float g, float b, float a = 1.0f) {
    float* p = at(x, y);
    p[0] = r, p[1] = g, p[2] = b, p[3] = a;
  }
};

double lum(const float* p) { return 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]; }

// exp(mean(log(delta + L))) over the full-resolution pixels, double precision.
double full_log_average(Image& im, double delta) {
  double s = 0;
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) s += std::log(delta + lum(im.at(x, y)));
  return std::exp(s / (double(im.w) * im.h));
}
// The same over 4x4 block means (what luminance_stats approximates), double precision.
double reduced_log_average(Image& im, double delta) {
  double s = 0;
  int n = 0;
  for (int by = 0; by < im.h; by += 4)
    for (int bx = 0; bx < im.w; bx += 4) {
      double m = 0;
      int c = 0;
      for (int y = by; y < std::min(by + 4, im.h); ++y)
        for (int x = bx; x < std::min(bx + 4, im.w); ++x, ++c) m += lum(im.at(x, y));
      s += c * std::log(delta + m / c);  // weighted by pixel count, as the library does
      n += c;
    }
  return std::exp(s / n);
}

std::vector<uint8_t> map8(const Image& im, TonemapSettings s) {
  std::vector<uint8_t> out(std::size_t(im.w) * im.h * 4);
  tonemap_to_rgba8(im.view(), s, out.data(), std::size_t(im.w) * 4);
  return out;
}
std::vector<float> mapf(const Image& im, TonemapSettings s) {
  std::vector<float> out(std::size_t(im.w) * im.h * 4);
  tonemap_to_float(im.view(), s, out.data(), std::size_t(im.w) * 4);
  return out;
}

// A sweep of grey (or coloured) values: pixel 0 is 0, then log-spaced 1e-9 .. 1e30.
Image sweep(int n, float cr, float cg, float cb) {
  Image im(n, 1);
  im.set(0, 0, 0, 0, 0);
  for (int i = 1; i < n; ++i) {
    const double l = std::pow(10.0, -9.0 + 39.0 * double(i - 1) / double(n - 2));
    im.set(i, 0, float(l * cr), float(l * cg), float(l * cb));
  }
  return im;
}

// IEC 61966-2-1 in double, and its code value rounded to nearest.
double srgb_exact(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055; }
int srgb_code_exact(double v) { return int(std::floor(srgb_exact(v) * 255.0 + 0.5)); }

// The documented input rule in double: NaN/negative -> 0, > kMaxInput -> kMaxInput,
// +inf in a colour channel -> kMaxInput grey.
void sanitize_reference(const float* p, double out[3]) {
  bool inf = false;
  for (int c = 0; c < 3; ++c) {
    inf |= p[c] == std::numeric_limits<float>::infinity();
    out[c] = std::isnan(p[c]) || p[c] < 0 ? 0.0 : std::min(double(p[c]), double(kMaxInput));
  }
  if (inf) out[0] = out[1] = out[2] = kMaxInput;
}

}  // namespace

static void log_average_constant_image_exact(void**) {
  for (float v : {0.0f, 1e-3f, 0.5f, 100.0f, 3e4f}) {
    Image im(61, 37);
    for (int y = 0; y < im.h; ++y)
      for (int x = 0; x < im.w; ++x) im.set(x, y, v, v, v);
    for (const TonemapKernels* isa : kIsas) {
      if (!isa) continue;
      const LuminanceStats st = luminance_stats(im.view(), kDefaultDelta, isa);
      const double expect = double(kDefaultDelta) + double(v);  // exact for a constant image
      assert_true(std::fabs(st.log_average - expect) <= 2e-5 * expect);
      assert_int_equal(st.blocks_x, 16);
      assert_int_equal(st.blocks_y, 10);
    }
  }
}

// Pixel checkerboard of L1 and L2: every 4x4 block holds 8 of each, so the reduced
// log-average is delta + (L1 + L2) / 2 in closed form, while the full-resolution one is
// sqrt((delta + L1)(delta + L2)); their ratio is the down-sampling error (AM/GM).
static void log_average_two_value_closed_form(void**) {
  const double d = kDefaultDelta, l1 = 1.0, l2 = 9.0;
  Image im(64, 48);
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const float v = float(((x + y) & 1) ? l2 : l1);
      im.set(x, y, v, v, v);
    }
  const double reduced = d + (l1 + l2) / 2, full = std::sqrt((d + l1) * (d + l2));
  assert_true(std::fabs(reduced_log_average(im, d) - reduced) <= 1e-9 * reduced);
  assert_true(std::fabs(full_log_average(im, d) - full) <= 1e-9 * full);
  for (const TonemapKernels* isa : kIsas) {
    if (!isa) continue;
    const LuminanceStats st = luminance_stats(im.view(), float(d), isa);
    assert_true(std::fabs(st.log_average - reduced) <= 2e-5 * reduced);
    assert_true(std::fabs(st.max_block - 5.0f) <= 1e-5f);
  }
  printf("two-value checkerboard 1 | 9: reduced %.6f, full %.6f, error %+.2f%% (closed form %+.2f%%)\n",
         double(luminance_stats(im.view()).log_average), full,
         100.0 * (luminance_stats(im.view()).log_average / full - 1.0), 100.0 * (reduced / full - 1.0));
  // Jensen: block reduction never lowers the log-average.
  assert_true(reduced >= full);
}

// Smooth images (what a render mostly is): the reduced value is within 0.1% of the
// full-resolution one; the measured figure is printed. The widths are not multiples of
// 4: edge blocks must count by their pixel share.
static void log_average_smooth_images_error(void**) {
  Image grad(257, 131), blob(300, 200);
  for (int y = 0; y < grad.h; ++y)
    for (int x = 0; x < grad.w; ++x) {
      const float v = 0.01f * std::pow(1e4f, float(x) / float(grad.w - 1));  // 4 decades across
      grad.set(x, y, v, 0.8f * v, 1.2f * v);
    }
  for (int y = 0; y < blob.h; ++y)
    for (int x = 0; x < blob.w; ++x) {
      const float v = 50.0f * (1.5f + std::sin(0.05f * x) * std::cos(0.07f * y)) + 0.1f;
      blob.set(x, y, v, v, v);
    }
  for (Image* im : {&grad, &blob}) {
    const double full = full_log_average(*im, kDefaultDelta);
    const double reduced = reduced_log_average(*im, kDefaultDelta);
    const double got = luminance_stats(im->view()).log_average;
    printf("smooth %dx%d: full %.6g, reduced (double) %.6g, measured %.6g: error vs full %+.4f%%, vs reduced "
           "%+.2e\n",
           im->w, im->h, full, reduced, got, 100.0 * (got / full - 1.0), got / reduced - 1.0);
    assert_true(std::fabs(got / full - 1.0) <= 1e-3);
    assert_true(std::fabs(got / reduced - 1.0) <= 2e-5);
  }
}

// Every ISA, operator and encoding: output non-decreasing along the sweep, per channel,
// in rgba8 exactly and in float within a relative 1e-6 (a few float ulps).
static void operator_monotone_over_sweep(void**) {
  const float colours[][3] = {{1, 1, 1}, {1.0f, 0.5f, 0.1f}, {0.05f, 0.2f, 1.0f}};
  for (const auto& col : colours) {
    const Image im = sweep(20000, col[0], col[1], col[2]);
    for (const TonemapKernels* isa : kIsas) {
      if (!isa) continue;
      for (TonemapOperator op : kOps)
        for (TonemapEncoding enc : kEncs)
          for (float log_average : {0.0f, 1.0f, 1e-3f}) {
            TonemapSettings s;
            s.op = op;
            s.encoding = enc;
            s.kernels = isa;
            s.log_average = log_average;
            s.exposure_ev = -3.0f;
            const std::vector<uint8_t> o8 = map8(im, s);
            const std::vector<float> of = mapf(im, s);
            for (int i = 1; i < im.w; ++i)
              for (int c = 0; c < 3; ++c) {
                if (o8[4 * i + c] < o8[4 * (i - 1) + c]) {
                  fprintf(stderr, "rgba8 not monotone: isa %s op %d enc %d at L %g channel %d\n",
                          isa->isa_name, int(op), int(enc), im.px[4 * i + 1], c);
                  fail();
                }
                const float a = of[4 * (i - 1) + c], b = of[4 * i + c];
                if (!(b >= a * (1.0f - 1e-6f))) {
                  fprintf(stderr, "float not monotone: isa %s op %d enc %d at %d: %.9g < %.9g\n",
                          isa->isa_name, int(op), int(enc), i, b, a);
                  fail();
                }
              }
            // The top of the sweep burns out to white; 0 stays black.
            for (int c = 0; c < 3; ++c) {
              assert_int_equal(o8[c], 0);
              if (col[c] == 1.0f) assert_int_equal(o8[4 * (im.w - 1) + c], 255);
            }
          }
    }
  }
}

static void robust_special_inputs(void**) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  // Mid-grey image with specials in the first pixels and one extreme pixel.
  Image im(70, 9);
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) im.set(x, y, 0.2f, 0.2f, 0.2f);
  im.set(0, 0, nan, nan, nan, nan);
  im.set(1, 0, inf, inf, inf);
  im.set(2, 0, -1.0f, -inf, -5.0f, -1.0f);
  im.set(3, 0, inf, 0.0f, 0.0f);           // +inf in one channel: white
  im.set(4, 0, nan, 0.3f, -0.0f);          // NaN red -> 0
  im.set(5, 0, 1e30f, 1e30f, 1e30f);       // extreme
  im.set(6, 0, 3e38f, 3e38f, 3e38f, 2.0f); // beyond kMaxInput
  for (const TonemapKernels* isa : kIsas) {
    if (!isa) continue;
    for (TonemapOperator op : kOps)
      for (TonemapEncoding enc : kEncs) {
        TonemapSettings s;
        s.op = op;
        s.encoding = enc;
        s.kernels = isa;
        const std::vector<float> of = mapf(im, s);
        for (float v : of) assert_true(std::isfinite(v) && v >= 0.0f && v <= 1.0f);
        const std::vector<uint8_t> o8 = map8(im, s);
        const uint8_t* p = o8.data();
        for (int c = 0; c < 4; ++c) assert_int_equal(p[0 * 4 + c], 0);      // NaN -> 0
        for (int c = 0; c < 3; ++c) assert_int_equal(p[1 * 4 + c], 255);    // +inf -> white
        for (int c = 0; c < 4; ++c) assert_int_equal(p[2 * 4 + c], 0);      // negative -> 0
        for (int c = 0; c < 3; ++c) assert_int_equal(p[3 * 4 + c], 255);    // +inf channel -> white
        assert_int_equal(p[4 * 4 + 0], 0);
        for (int c = 0; c < 3; ++c) assert_int_equal(p[6 * 4 + c], 255);
        assert_int_equal(p[6 * 4 + 3], 255);
        // The rest of the image is neither black nor white under Reinhard (the extreme
        // pixel moves the log-average only by its share of the blocks).
      }
  }
  // One extreme pixel (1e30) in a 256x256 mid-grey image: it is white, the rest stays
  // mid-grey. It moves the log-average by its share of 4096 blocks (x 2^(98/4096) =
  // 1.017) and lifts the auto white point from 1 to ~1e30 (L_s -> L_s / (1 + L_s):
  // 0.180 -> 0.153), together 118 -> 108 in sRGB codes.
  Image big(256, 256);
  for (int y = 0; y < big.h; ++y)
    for (int x = 0; x < big.w; ++x) big.set(x, y, 0.2f, 0.2f, 0.2f);
  TonemapSettings s;
  const std::vector<uint8_t> before = map8(big, s);
  big.set(100, 100, 1e30f, 1e30f, 1e30f);
  const std::vector<uint8_t> after = map8(big, s);
  const uint8_t* q = after.data() + (std::size_t(100) * 256 + 100) * 4;
  assert_int_equal(q[0], 255);
  const int g0 = before[1], g1 = after[1];
  printf("one 1e30 pixel in 256x256 of 0.2 cd/m^2: grey code %d -> %d\n", g0, g1);
  assert_true(g1 > 20 && g1 < 235 && std::abs(g1 - g0) <= 12);
  // A caller's L_avg so large that the Reinhard scale (key / L_avg = 3.3e-45) makes the
  // luminance weights denormal or zero (0.0722 * scale rounds to 0, so +inf * weight is
  // NaN): the kernels then apply the full input rule to every packet, so a +inf channel
  // still turns the whole pixel into kMaxInput grey (r = g = b), in every ISA and on
  // both table and fast_pow paths.
  Image tiny(19, 2);
  for (int y = 0; y < tiny.h; ++y)
    for (int x = 0; x < tiny.w; ++x) tiny.set(x, y, 1e30f * float(x + 1), 2e29f, 1e28f);
  tiny.set(3, 0, 0.0f, 0.0f, inf);
  tiny.set(11, 1, 0.0f, 5.0f, inf);
  for (const TonemapKernels* isa : kIsas) {
    if (!isa) continue;
    for (bool dither : {false, true}) {
      TonemapSettings t;
      t.kernels = isa;
      t.key = 1e-6f;
      t.log_average = 3e38f;
      t.white = 1.0f;
      t.dither = dither;
      const std::vector<uint8_t> o8 = map8(tiny, t);
      const std::vector<float> of = mapf(tiny, t);
      for (int i : {3, 19 + 11}) {
        assert_int_equal(o8[4 * i + 0], o8[4 * i + 1]);
        assert_int_equal(o8[4 * i + 1], o8[4 * i + 2]);
        assert_true(of[4 * i + 0] == of[4 * i + 1] && of[4 * i + 1] == of[4 * i + 2]);
      }
    }
  }
}

static void black_image_stays_black(void**) {
  Image im(33, 17);
  for (const TonemapKernels* isa : kIsas) {
    if (!isa) continue;
    for (TonemapOperator op : kOps) {
      TonemapSettings s;
      s.op = op;
      s.kernels = isa;
      const LuminanceStats st = luminance_stats(im.view(), kDefaultDelta, isa);
      assert_true(std::fabs(st.log_average - kDefaultDelta) <= 1e-5f * kDefaultDelta);
      for (float v : mapf(im, s)) assert_true(v == 0.0f);
      for (std::size_t i = 0; i < std::size_t(im.w) * im.h * 4; ++i) assert_int_equal(map8(im, s)[i], 0);
    }
  }
}

// A random HDR image (log-uniform over 12 decades, random hue, specials mixed in):
// every ISA against scalar, rgba8 within 1 code value and float within 1e-5 relative.
static void simd_matches_scalar(void**) {
  Image im(203, 67);  // not a multiple of any W or of the chunk
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const float l = std::pow(10.0f, -6.0f + 12.0f * u(rng));
      im.set(x, y, l * u(rng), l * u(rng), l * u(rng), u(rng));
    }
  im.set(5, 5, std::numeric_limits<float>::infinity(), 1, 1);
  im.set(6, 5, std::numeric_limits<float>::quiet_NaN(), 1, 1);
  for (const TonemapKernels* isa : kIsas) {
    if (isa == kScalar || !isa) continue;
    int max8 = 0;
    double maxrel = 0;
    std::size_t differ8 = 0;
    for (TonemapOperator op : kOps)
      for (TonemapEncoding enc : kEncs)
        for (bool dither : {false, true}) {
          TonemapSettings s;
          s.op = op;
          s.encoding = enc;
          s.dither = dither;
          s.exposure_ev = 2.5f;
          s.kernels = kScalar;
          const std::vector<uint8_t> r8 = map8(im, s);
          const std::vector<float> rf = mapf(im, s);
          s.kernels = isa;
          const std::vector<uint8_t> o8 = map8(im, s);
          const std::vector<float> of = mapf(im, s);
          for (std::size_t i = 0; i < r8.size(); ++i) {
            const int d = std::abs(int(r8[i]) - int(o8[i]));
            max8 = std::max(max8, d);
            differ8 += d != 0;
            const double e = std::fabs(double(rf[i]) - double(of[i]));
            if (e > 1e-7) maxrel = std::max(maxrel, e / std::max(double(rf[i]), 1e-30));
            assert_true(e <= 1e-5 * rf[i] + 1e-7);
          }
        }
    printf("%s vs scalar: rgba8 max diff %d code values (%zu of %zu values differ), float max rel %.2e\n",
           isa->isa_name, max8, differ8, std::size_t(im.w) * im.h * 4 * 18, maxrel);
    assert_true(max8 <= 1);
    // The statistics agree too.
    const float a = luminance_stats(im.view(), kDefaultDelta, kScalar).log_average;
    const float b = luminance_stats(im.view(), kDefaultDelta, isa).log_average;
    assert_true(std::fabs(a - b) <= 1e-5f * a);
  }
}

// kClamp + sRGB against the exact IEC 61966-2-1 curve in double, rounded: <= 1 code.
static void srgb_encode_matches_exact_curve(void**) {
  const int n = 4096;
  Image im(n, 1);
  for (int i = 0; i < n; ++i) {
    const float v = float(i) / float(n - 1);
    im.set(i, 0, v, v, v, v);
  }
  TonemapSettings s;
  s.op = TonemapOperator::kClamp;
  for (const TonemapKernels* isa : kIsas) {
    if (!isa) continue;
    s.kernels = isa;
    const std::vector<uint8_t> o8 = map8(im, s);
    int worst = 0, mismatches = 0;
    for (int i = 0; i < n; ++i) {
      const double v = double(im.px[4 * i]);
      const double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055;
      const int expect = int(std::floor(e * 255.0 + 0.5));
      const int d = std::abs(int(o8[4 * i]) - expect);
      worst = std::max(worst, d);
      mismatches += d != 0;
      assert_int_equal(o8[4 * i + 3], int(std::floor(v * 255.0 + 0.5)));  // alpha linear
    }
    printf("%s sRGB vs exact: %d of %d codes differ, worst %d\n", isa->isa_name, mismatches, n, worst);
    assert_true(worst <= 1);
  }
}

static void parallel_equals_serial_and_strides(void**) {
  Framebuffer fb(150, 97);
  for (int y = 0; y < fb.height(); ++y)
    for (int x = 0; x < fb.width(); ++x) {
      float* p = fb.pixel(x, y);
      p[0] = 0.01f * float(x * y), p[1] = float(x), p[2] = float(y), p[3] = 1.0f;
    }
  const RgbaImageView v{fb.rgba(), fb.width(), fb.height(), fb.rgba_stride()};
  TonemapSettings s;
  std::vector<uint8_t> a(150 * 97 * 4), b(150 * 97 * 4);
  tonemap_to_rgba8(v, s, a.data(), 150 * 4);
  s.parallel = true;
  tonemap_to_rgba8(v, s, b.data(), 150 * 4);
  assert_memory_equal(a.data(), b.data(), a.size());
  // In place, float, on the padded framebuffer rows.
  std::vector<float> copy(150 * 97 * 4);
  tonemap_to_float(v, s, copy.data(), 150 * 4);
  tonemap_to_float(v, s, fb.rgba(), fb.rgba_stride());
  for (int y = 0; y < fb.height(); ++y)
    assert_memory_equal(fb.rgba_row(y), copy.data() + std::size_t(y) * 600, 600 * sizeof(float));
}

static void dither_off_by_default_and_bounded(void**) {
  Image im(128, 256);
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const float v = float(x) / 127.0f;
      im.set(x, y, v, v, v);
    }
  TonemapSettings s;
  s.op = TonemapOperator::kClamp;
  assert_false(s.dither);
  const std::vector<uint8_t> plain = map8(im, s);
  s.dither = true;
  const std::vector<uint8_t> dith = map8(im, s);
  int changed = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    const int d = int(dith[i]) - int(plain[i]);
    assert_true(d >= -1 && d <= 1);
    changed += d != 0;
  }
  assert_true(changed > 0);
  // Unbiased: per column, the mean dithered code is the exact encoded value * 255.
  double worst = 0;
  for (int x = 0; x < im.w; ++x) {
    const double v = double(im.px[4 * x]);
    const double e = 255.0 * (v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055);
    double m = 0;
    for (int y = 0; y < im.h; ++y)
      for (int c = 0; c < 3; ++c) m += dith[(std::size_t(y) * im.w + x) * 4 + c];
    m /= 3.0 * im.h;
    if (e > 0.5 && e < 254.5) worst = std::max(worst, std::fabs(m - e));
  }
  printf("dither: %d of %zu values changed, worst column mean bias %.3f code values\n", changed, plain.size(), worst);
  assert_true(worst < 0.15);  // 256 independent offsets per column (grey: r, g, b share one)
}

// The table itself: entry i is the exact code of i / (N - 1); monotone from 0 to 255;
// every value v whose index is i (v in [(i - 1/2) / (N - 1), (i + 1/2) / (N - 1)],
// widened by a float rounding) has an exact curve value within the stated 0.21 code
// values of entry i's, so the looked-up code is within 1 of the exactly rounded one.
static void srgb8_table_cells_within_one_code(void**) {
  const uint8_t* t = srgb8_table();
  const int n = kSrgb8TableSize;
  assert_int_equal(t[0], 0);
  assert_int_equal(t[n - 1], 255);
  double worst = 0;
  for (int i = 0; i < n; ++i) {
    const double vi = double(i) / double(n - 1);
    assert_int_equal(t[i], srgb_code_exact(vi));
    if (i > 0) assert_true(t[i] >= t[i - 1]);
    const double lo = std::max(0.0, (double(i) - 0.5) / double(n - 1) * (1.0 - 1e-7));
    const double hi = std::min(1.0, (double(i) + 0.5) / double(n - 1) * (1.0 + 1e-7));
    for (double v : {lo, hi}) {
      worst = std::max(worst, 255.0 * std::fabs(srgb_exact(v) - srgb_exact(vi)));
      assert_true(std::abs(srgb_code_exact(v) - int(t[i])) <= 1);
    }
  }
  printf("sRGB table: %d entries, largest curve change within a cell %.4f code values\n", n, worst);
  assert_true(worst <= 0.21);
}

// The table path as the kernels run it (kClamp, sRGB, rgba8) on a dense sweep of
// floats in [0, 1] (every 173rd bit pattern, plus both neighbours of every cell
// boundary): within 1 code of the exact curve for every ISA, monotone along the sweep.
static void srgb8_table_path_dense_floats(void**) {
  std::vector<float> v;
  for (uint32_t bits = 0; bits <= 0x3f800000u; bits += 173) {
    float f;
    std::memcpy(&f, &bits, 4);
    v.push_back(f);
  }
  for (int i = 0; i < kSrgb8TableSize - 1; ++i) {
    const float b = float((double(i) + 0.5) / double(kSrgb8TableSize - 1));
    v.push_back(std::nextafter(b, 0.0f));
    v.push_back(b);
    v.push_back(std::nextafter(b, 1.0f));
  }
  v.push_back(1.0f);
  std::sort(v.begin(), v.end());
  const int w = 1024, h = int((v.size() + 3 * w - 1) / (3 * w));
  Image im(w, h);
  for (std::size_t k = 0; k < std::size_t(w) * h * 3; ++k) {
    const float x = v[std::min(k, v.size() - 1)];
    im.px[k / 3 * 4 + k % 3] = x;
    im.px[k / 3 * 4 + 3] = 1.0f;
  }
  std::vector<int> exact(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) exact[k] = srgb_code_exact(double(v[k]));
  TonemapSettings s;
  s.op = TonemapOperator::kClamp;
  for (const TonemapKernels* isa : kIsas) {
    if (!isa) continue;
    s.kernels = isa;
    const std::vector<uint8_t> o8 = map8(im, s);
    int worst = 0, prev = 0;
    std::size_t differ = 0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const int code = o8[k / 3 * 4 + k % 3];
      const int d = std::abs(code - exact[k]);
      worst = std::max(worst, d);
      differ += d != 0;
      assert_true(code >= prev);
      prev = code;
    }
    printf("%s sRGB table path: %zu floats in [0, 1], %zu (%.2f%%) differ from the exact code, worst %d\n",
           isa->isa_name, v.size(), differ, 100.0 * double(differ) / double(v.size()), worst);
    assert_true(worst <= 1);
  }
}

// Reinhard with a given L_avg and L_white, linear float output, against the formula of
// tonemap.h in double: the float roundings stay within a relative 1e-6 (printed: the
// measured worst).
static void reinhard_matches_double_reference(void**) {
  Image im(203, 31);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) {
      const float l = std::pow(10.0f, -4.0f + 8.0f * u(rng));
      im.set(x, y, l * u(rng), l * u(rng), l * u(rng), 1.0f);
    }
  TonemapSettings s;
  s.encoding = TonemapEncoding::kLinear;
  s.log_average = 3.0f;
  s.white = 7.5f;
  const double scale = double(s.key) / double(s.log_average), w2 = double(s.white) * s.white;
  for (const TonemapKernels* isa : kIsas) {
    if (!isa) continue;
    s.kernels = isa;
    const std::vector<float> of = mapf(im, s);
    double worst = 0;
    for (int i = 0; i < im.w * im.h; ++i) {
      const float* p = im.px.data() + 4 * i;
      const double ls = scale * lum(p), f = scale * (1.0 + ls / w2) / (1.0 + ls);
      for (int c = 0; c < 3; ++c) {
        const double e = std::min(double(p[c]) * f, 1.0);
        const double err = std::fabs(double(of[4 * i + c]) - e);
        if (e > 1e-30) worst = std::max(worst, err / e);
        assert_true(err <= 1e-6 * e + 1e-30);
      }
    }
    printf("%s Reinhard float vs double: worst relative error %.2e\n", isa->isa_name, worst);
  }
}

// A zero channel stays exactly zero next to an extreme one, at the largest factors the
// operators allow (scale 1e12, L_white 1e-3: the factor is 1e18 there), and the
// extreme channel saturates; no 0 * inf anywhere.
static void zero_channel_stays_zero_at_extreme_factors(void**) {
  Image im(9, 1);
  im.set(0, 0, 0.0f, 1e30f, 0.0f);
  im.set(1, 0, 0.0f, 0.0f, 3e38f);
  im.set(2, 0, 0.0f, std::numeric_limits<float>::infinity(), 0.0f);  // +inf: white
  for (int x = 3; x < 9; ++x) im.set(x, 0, 0.0f, 1e-30f * float(x), 0.0f);
  for (const TonemapKernels* isa : kIsas) {
    if (!isa) continue;
    for (TonemapOperator op : kOps)
      for (TonemapEncoding enc : kEncs) {
        TonemapSettings s;
        s.op = op;
        s.encoding = enc;
        s.kernels = isa;
        s.key = 1e6f;
        s.log_average = 1e-30f;
        s.white = 1e-3f;
        s.exposure_ev = 64.0f;
        const std::vector<uint8_t> o8 = map8(im, s);
        const std::vector<float> of = mapf(im, s);
        for (float v : of) assert_true(std::isfinite(v) && v >= 0.0f && v <= 1.0f);
        assert_int_equal(o8[0], 0);
        assert_int_equal(o8[1], 255);
        assert_int_equal(o8[2], 0);
        assert_true(of[0] == 0.0f && of[2] == 0.0f);
        assert_int_equal(o8[4 + 0], 0);
        assert_int_equal(o8[4 + 1], 0);
        assert_int_equal(o8[4 + 2], 255);
        for (int c = 0; c < 3; ++c) assert_int_equal(o8[8 + c], 255);
        for (int x = 3; x < 9; ++x) assert_true(of[4 * x] == 0.0f && of[4 * x + 2] == 0.0f);
      }
  }
}

// The statistics pass sums blocks straight from the interleaved rows with max(v, 0)
// and takes the exact per-pixel rule only where a block could hide a value above
// kMaxInput: blocks with +inf, values above kMaxInput, values just below it, NaN,
// negatives and infinite or huge alpha must give the documented result (double
// reference), for every ISA, with partial blocks at the right and bottom edges.
static void luminance_stats_special_blocks(void**) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  Image im(23, 10);
  for (int y = 0; y < im.h; ++y)
    for (int x = 0; x < im.w; ++x) im.set(x, y, 0.5f + 0.01f * x, 0.25f + 0.02f * y, 1.0f, 1.0f);
  im.set(0, 0, inf, 0.0f, 0.0f);           // block (0, 0): +inf red -> white pixel
  im.set(5, 1, 2e30f, 0.0f, 0.0f);         // block (1, 0): clamped to 1e30
  im.set(9, 2, 0.0f, 0.0f, 9.9e29f);       // block (2, 0): just below kMaxInput
  im.set(13, 3, nan, -1.0f, -inf, inf);    // block (3, 0): NaN, negatives, alpha +inf
  im.set(17, 0, 1.0f, 1.0f, 1.0f, 3e38f);  // block (4, 0): huge alpha
  im.set(18, 1, 1.0f, 1.0f, 1.0f, 3e38f);
  im.set(21, 9, 0.0f, 3e38f, 0.0f, nan);   // partial block (5, 2): clamped, alpha NaN
  im.set(4, 5, 1e29f, 1e29f, 1e29f);       // block (1, 1): large but exact
  double sum = 0, max_block = 0;
  for (int by = 0; by < 3; ++by)
    for (int bx = 0; bx < 6; ++bx) {
      double m = 0;
      int n = 0;
      for (int y = 4 * by; y < std::min(4 * by + 4, im.h); ++y)
        for (int x = 4 * bx; x < std::min(4 * bx + 4, im.w); ++x, ++n) {
          double c[3];
          sanitize_reference(im.at(x, y), c);
          m += 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
        }
      m /= n;
      max_block = std::max(max_block, m);
      sum += n * std::log(double(kDefaultDelta) + m);
    }
  const double log_average = std::exp(sum / (double(im.w) * im.h));
  for (const TonemapKernels* isa : kIsas) {
    if (!isa) continue;
    const LuminanceStats st = luminance_stats(im.view(), kDefaultDelta, isa);
    assert_true(std::isfinite(st.log_average) && std::isfinite(st.max_block));
    assert_true(std::fabs(st.log_average - log_average) <= 2e-5 * log_average);
    assert_true(std::fabs(st.max_block - max_block) <= 2e-5 * max_block);
  }
}

// Row ends: for every width 1..40 (every remainder of every packet width, short rows
// below one packet) each ISA writes exactly the image's pixels, none of the padding
// after a row, in rgba8 (table path, fast_pow path, dithered) and float, and agrees
// with the scalar kernels there.
static void every_width_writes_exactly_its_pixels(void**) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int h = 3, pad8 = 24, padf = 6;
  for (int w = 1; w <= 40; ++w) {
    Image im(w, h);
    for (float& v : im.px) v = 4.0f * u(rng);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) im.at(x, y)[3] = u(rng);
    const std::size_t s8 = std::size_t(w) * 4 + pad8, sf = std::size_t(w) * 4 + padf;
    for (TonemapEncoding enc : {TonemapEncoding::kSrgb, TonemapEncoding::kGamma})
      for (bool dither : {false, true}) {
        TonemapSettings s;
        s.encoding = enc;
        s.dither = dither;
        std::vector<uint8_t> ref8;
        std::vector<float> reff;
        for (const TonemapKernels* isa : kIsas) {
          if (!isa) continue;
          s.kernels = isa;
          std::vector<uint8_t> o8(s8 * h, 0xA5);
          std::vector<float> of(sf * h, -7.0f);
          tonemap_to_rgba8(im.view(), s, o8.data(), s8);
          tonemap_to_float(im.view(), s, of.data(), sf);
          for (int y = 0; y < h; ++y) {
            for (int i = 0; i < pad8; ++i) assert_int_equal(o8[y * s8 + 4 * w + i], 0xA5);
            for (int i = 0; i < padf; ++i) assert_true(of[y * sf + 4 * w + i] == -7.0f);
            // Every pixel written: alpha is the input's (rounded in rgba8).
            for (int x = 0; x < w; ++x) {
              const float a = im.at(x, y)[3];
              assert_true(std::fabs(double(o8[y * s8 + 4 * x + 3]) - 255.0 * a) <= 0.5001);
              assert_true(of[y * sf + 4 * x + 3] == a);
            }
          }
          if (isa == kScalar) {
            ref8 = o8;
            reff = of;
            continue;
          }
          for (int y = 0; y < h; ++y)
            for (int i = 0; i < 4 * w; ++i) {
              assert_true(std::abs(int(o8[y * s8 + i]) - int(ref8[y * s8 + i])) <= 1);
              const float a = of[y * sf + i], b = reff[y * sf + i];
              assert_true(std::fabs(a - b) <= 1e-5f * b + 1e-7f);
            }
        }
      }
  }
}

// Blocks made tile by tile (as a render makes them, LuminanceBlocks) equal the whole
// image's reduced copy bit for bit, for every ISA, at sizes with partial tiles and
// partial blocks and with special values, in any tile order; the statistics and the
// tone-mapped output from them are identical; bad rectangles are refused.
static void tile_blocks_equal_whole_image(void**) {
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  std::mt19937 rng(19);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const std::array<int, 2> sizes[] = {{203, 131}, {64, 64}, {1, 1}, {130, 7}};
  for (const std::array<int, 2>& size : sizes) {
    Image im(size[0], size[1]);
    for (int y = 0; y < im.h; ++y)
      for (int x = 0; x < im.w; ++x) {
        const float l = std::pow(10.0f, -4.0f + 8.0f * u(rng));
        im.set(x, y, l * u(rng), l * u(rng), l * u(rng), u(rng));
      }
    if (im.w > 70 && im.h > 5) {
      im.set(3, 2, inf, 1, 1);
      im.set(66, 5, nan, -2, 1);
      im.set(im.w - 1, im.h - 1, 2e30f, 0, 0);
    }
    for (const TonemapKernels* isa : kIsas) {
      if (!isa) continue;
      LuminanceBlocks whole, tiled;
      reset_luminance_blocks(whole, im.w, im.h, isa);
      reduce_luminance_blocks(im.view(), 0, 0, im.w, im.h, whole);
      reset_luminance_blocks(tiled, im.w, im.h, isa);
      const int T = Framebuffer::kTileSize, tx = (im.w + T - 1) / T, ty = (im.h + T - 1) / T;
      for (int t = tx * ty - 1; t >= 0; --t) {  // backwards: the order does not matter
        const int x0 = (t % tx) * T, y0 = (t / tx) * T;
        reduce_luminance_blocks(im.view(), x0, y0, std::min(x0 + T, im.w), std::min(y0 + T, im.h), tiled);
      }
      assert_int_equal(whole.values.size(), tiled.values.size());
      assert_memory_equal(whole.values.data(), tiled.values.data(), whole.values.size() * sizeof(float));
      const LuminanceStats a = luminance_stats(im.view(), kDefaultDelta, isa);
      const LuminanceStats b = luminance_stats_from_blocks(tiled);
      assert_memory_equal(&a.log_average, &b.log_average, sizeof(float));
      assert_memory_equal(&a.max_block, &b.max_block, sizeof(float));
      TonemapSettings s;
      s.kernels = isa;
      const std::vector<uint8_t> measured = map8(im, s);
      s.blocks = &tiled;
      assert_true(map8(im, s) == measured);
      // Blocks of another ISA or size are not used: the statistics are measured.
      LuminanceBlocks other;
      reset_luminance_blocks(other, im.w, im.h, isa == kScalar ? best_isa_kernels().tonemap : kScalar);
      if (other.kernels != isa) {
        s.blocks = &other;  // all zero: would give a very different scale if used
        assert_true(map8(im, s) == measured);
      }
    }
  }
  // Rectangles off the block grid, outside the image, or for another size.
  Image im(20, 10);
  LuminanceBlocks blocks;
  reset_luminance_blocks(blocks, 20, 10);
  const int bad[][4] = {{2, 0, 8, 8}, {0, 1, 8, 8}, {0, 0, 6, 8}, {0, 0, 24, 8}, {-4, 0, 8, 8}, {8, 0, 8, 8}};
  for (const auto& r : bad) {
    bool threw = false;
    try {
      reduce_luminance_blocks(im.view(), r[0], r[1], r[2], r[3], blocks);
    } catch (const std::invalid_argument&) {
      threw = true;
    }
    assert_true(threw);
  }
  reduce_luminance_blocks(im.view(), 16, 8, 20, 10, blocks);  // the image's edge: fine
  LuminanceBlocks small;
  reset_luminance_blocks(small, 10, 10);
  bool threw = false;
  try {
    reduce_luminance_blocks(im.view(), 0, 0, 8, 8, small);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  assert_true(threw);
}

static void bad_arguments_throw(void**) {
  TonemapSettings s;
  uint8_t out[16];
  bool threw = false;
  try {
    tonemap_to_rgba8(RgbaImageView{nullptr, 2, 2, 8}, s, out, 8);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  assert_true(threw);
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(log_average_constant_image_exact),
      cmocka_unit_test(log_average_two_value_closed_form),
      cmocka_unit_test(log_average_smooth_images_error),
      cmocka_unit_test(operator_monotone_over_sweep),
      cmocka_unit_test(robust_special_inputs),
      cmocka_unit_test(black_image_stays_black),
      cmocka_unit_test(simd_matches_scalar),
      cmocka_unit_test(srgb_encode_matches_exact_curve),
      cmocka_unit_test(parallel_equals_serial_and_strides),
      cmocka_unit_test(dither_off_by_default_and_bounded),
      cmocka_unit_test(srgb8_table_cells_within_one_code),
      cmocka_unit_test(srgb8_table_path_dense_floats),
      cmocka_unit_test(reinhard_matches_double_reference),
      cmocka_unit_test(zero_channel_stays_zero_at_extreme_factors),
      cmocka_unit_test(luminance_stats_special_blocks),
      cmocka_unit_test(every_width_writes_exactly_its_pixels),
      cmocka_unit_test(tile_blocks_equal_whole_image),
      cmocka_unit_test(bad_arguments_throw),
  };
  return cmocka_run_group_tests_name("Tonemap", tests, nullptr, nullptr);
}
