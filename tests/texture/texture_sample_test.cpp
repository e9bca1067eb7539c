// Trilinear sampling through the per-ISA kernel tables: every ISA and width against
// the scalar table, wrap and clamp at the borders, level selection from the
// footprint, and accuracy against a supersampled reference on a checkerboard plane
// running to the horizon.
#include "test_util.h"
#include "isa_kernel_lookup.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "kernels/batch_kernels.h"

using namespace coray;

namespace {

struct Batch {
  std::vector<float> u, v, footprint, r, g, b, a;
  explicit Batch(std::size_t n) : u(n), v(n), footprint(n, 1.0f), r(n), g(n), b(n), a(n) {}
  TextureLookups lookups() {
    return TextureLookups{u.data(), v.data(), footprint.data(), r.data(), g.data(), b.data(), a.data(), u.size()};
  }
};

void run(const TextureKernels* k, int entry, const MipPyramid& p, WrapMode wu, WrapMode wv, Batch& q) {
  k->sample[entry](p.view(), wu, wv, q.lookups());
}

MipPyramid random_texture(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> dist(0.0f, 1.0f);
  std::vector<float> px(std::size_t(w) * h * 4);
  for (float& v : px) v = dist(rng);
  return MipPyramid::build_linear(w, h, px.data());
}

// ---------------------------------------------------------------------------
// Every ISA the CPU runs, every width: bit-identical to W = 1 of the same ISA (all
// operations are lane-wise), and within 3e-5 of the scalar table (W = 1 without FMA):
// with FMA, u * size - 1/2 rounds once instead of twice, and at size 256 an ulp of the
// texel coordinate (2^-15) times a texel step of at most 1 bounds the difference.
// Measured on Zen 1: sse4 0, avx2 1.5e-6 (texels in [0, 1]).
void TextureSample_every_width_matches_scalar(void** state) {
  const TextureKernels* scalar = family_kernels("scalar", &BatchKernels::texture);
  const int sizes[][2] = {{256, 256}, {37, 53}, {1, 7}};
  const std::size_t n = 4099;  // not a multiple of 16: the masked tail runs too
  int tables = 0;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const TextureKernels* k = family_kernels(isa, &BatchKernels::texture);
    if (!k) {
      std::printf("texture sample: %s not run (CPU lacks it)\n", isa);
      continue;
    }
    ++tables;
    for (int e = 0; e < 4; ++e) {
      double worst = 0.0, worst_same_isa = 0.0;
      for (const auto& s : sizes)
        for (int wrap = 0; wrap < 4; ++wrap) {
          const MipPyramid p = random_texture(s[0], s[1], unsigned(s[0] + wrap));
          const WrapMode wu = WrapMode(wrap & 1), wv = WrapMode(wrap >> 1);
          std::mt19937 rng(7 + wrap);
          std::uniform_real_distribution<float> uv(-3.0f, 3.0f), lg(-3.0f, 12.0f);
          Batch ref(n), one(n), got(n);
          for (std::size_t i = 0; i < n; ++i) {
            ref.u[i] = one.u[i] = got.u[i] = uv(rng);
            ref.v[i] = one.v[i] = got.v[i] = uv(rng);
            ref.footprint[i] = one.footprint[i] = got.footprint[i] = std::exp2(lg(rng));
          }
          run(scalar, 0, p, wu, wv, ref);
          run(k, 0, p, wu, wv, one);
          run(k, e, p, wu, wv, got);
          for (std::size_t i = 0; i < n; ++i) {
            worst = std::max({worst, double(std::fabs(ref.r[i] - got.r[i])), double(std::fabs(ref.g[i] - got.g[i])),
                              double(std::fabs(ref.b[i] - got.b[i])), double(std::fabs(ref.a[i] - got.a[i]))});
            worst_same_isa = std::max({worst_same_isa, double(std::fabs(one.r[i] - got.r[i])), double(std::fabs(one.g[i] - got.g[i])),
                                       double(std::fabs(one.b[i] - got.b[i])), double(std::fabs(one.a[i] - got.a[i]))});
          }
        }
      std::printf("texture sample: %-6s W=%-2d max abs difference vs scalar %.3g, vs %s W=1 %.3g\n", k->isa_name,
                  k->width[e], worst, k->isa_name, worst_same_isa);
      assert_true(worst <= 3e-5);
      assert_true(worst_same_isa == 0.0);
    }
  }
  assert_true(tables >= 1);
}

// ---------------------------------------------------------------------------
// A 4 x 4 texture of distinct texels, footprint 1 (level 0 only).
MipPyramid numbered_4x4() {
  std::vector<float> px(4 * 4 * 4);
  for (int i = 0; i < 16; ++i) {
    px[i * 4 + 0] = float(i % 4);   // column
    px[i * 4 + 1] = float(i / 4);   // row
    px[i * 4 + 2] = float(i);
    px[i * 4 + 3] = 1.0f;
  }
  return MipPyramid::build_linear(4, 4, px.data());
}

void TextureSample_wrap_and_clamp_at_the_borders(void** state) {
  const MipPyramid p = numbered_4x4();
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const TextureKernels* k = family_kernels(isa, &BatchKernels::texture);
    if (!k) continue;
    for (int e = 0; e < 4; ++e) {
      // u at a texel centre, on the left border, on the right border, one period over.
      const float us[] = {0.375f, 0.0f, 1.0f, 1.375f, -0.625f, 0.125f, 0.999999f};
      Batch q(7);
      for (int i = 0; i < 7; ++i) {
        q.u[i] = us[i];
        q.v[i] = 0.375f;  // row 1 centre
      }
      run(k, e, p, WrapMode::kRepeat, WrapMode::kClamp, q);
      assert_true(std::fabs(q.r[0] - 1.0f) < 1e-6f);   // texel 1
      assert_true(std::fabs(q.r[1] - 1.5f) < 1e-6f);   // halfway between 3 and 0 (repeat)
      assert_true(std::fabs(q.r[2] - 1.5f) < 1e-6f);
      assert_true(std::fabs(q.r[3] - 1.0f) < 1e-5f);   // 1.375 = 0.375 + 1
      assert_true(std::fabs(q.r[4] - 1.0f) < 1e-5f);   // -0.625 = 0.375 - 1
      assert_true(std::fabs(q.r[5] - 0.0f) < 1e-6f);   // centre of texel 0
      for (int i = 0; i < 7; ++i) assert_true(std::fabs(q.g[i] - 1.0f) < 1e-6f);
      run(k, e, p, WrapMode::kClamp, WrapMode::kRepeat, q);
      assert_true(std::fabs(q.r[0] - 1.0f) < 1e-6f);
      assert_true(q.r[1] == 0.0f);                     // clamped to texel 0
      assert_true(q.r[2] == 3.0f);                     // clamped to texel 3
      assert_true(q.r[3] == 3.0f);
      assert_true(q.r[4] == 0.0f);
      assert_true(q.r[6] == 3.0f);
      // v on the top border with repeat: halfway between rows 0 and 3.
      for (int i = 0; i < 7; ++i) q.v[i] = 0.0f;
      run(k, e, p, WrapMode::kClamp, WrapMode::kRepeat, q);
      assert_true(std::fabs(q.g[0] - 1.5f) < 1e-6f);
      run(k, e, p, WrapMode::kClamp, WrapMode::kClamp, q);
      assert_true(q.g[0] == 0.0f);
      // Non-finite coordinates read as 0 and give finite colours.
      q.u[0] = NAN;
      q.u[1] = INFINITY;
      q.v[2] = -INFINITY;
      run(k, e, p, WrapMode::kRepeat, WrapMode::kRepeat, q);
      for (int i = 0; i < 3; ++i) assert_true(std::isfinite(q.r[i]) && std::isfinite(q.g[i]));
    }
  }
}

// Levels with distinct constant colours (red = level number): the level the sampler
// used is read back from the colour.
void TextureSample_level_from_footprint(void** state) {
  std::vector<ImageRGBA> levels;
  for (int w = 64, l = 0;; w /= 2, ++l) {
    ImageRGBA img;
    img.width = img.height = w;
    img.rgba.assign(std::size_t(w) * w * 4, float(l));
    levels.push_back(img);
    if (w == 1) break;
  }
  const MipPyramid p = MipPyramid::from_levels(levels);  // 7 levels, 0..6
  const float fps[] = {1.0f, 2.0f, 4.0f, 8.0f, 16.0f, 32.0f, 64.0f, 0.25f, 0.0f, -1.0f, NAN, INFINITY, 1e30f,
                       2.0f * std::sqrt(2.0f), 3.0f, 1.0f + 1e-6f};
  const float expect[] = {0, 1, 2, 3, 4, 5, 6, 0, 0, 0, 0, 6, 6, 1.5f, float(std::log2(3.0)), float(std::log2(1.0 + 1e-6))};
  const int n = int(std::size(fps));
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const TextureKernels* k = family_kernels(isa, &BatchKernels::texture);
    if (!k) continue;
    for (int e = 0; e < 4; ++e) {
      Batch q{std::size_t(n)};
      for (int i = 0; i < n; ++i) {
        q.u[i] = 0.3f;
        q.v[i] = 0.6f;
        q.footprint[i] = fps[i];
      }
      run(k, e, p, WrapMode::kRepeat, WrapMode::kRepeat, q);
      for (int i = 0; i < 13; ++i) assert_true(q.r[i] == expect[i]);  // exact at powers of two
      for (int i = 13; i < n; ++i) assert_true(std::fabs(q.r[i] - expect[i]) < 1e-5f);
    }
  }
}

// ---------------------------------------------------------------------------
// Checkerboard plane to the horizon, pinhole camera, against a 16 x 16 supersampled
// box-filtered reference of each pixel.
constexpr int kTex = 256, kSquare = 16;  // 16 x 16 squares of 16 texels
constexpr float kTileWorld = 8.0f;       // the texture repeats every 8 world units

float checker(float u, float v) {  // the level-0 texel at (u, v), repeat
  const int x = int(std::floor((u - std::floor(u)) * kTex)) % kTex;
  const int y = int(std::floor((v - std::floor(v)) * kTex)) % kTex;
  return float(((x / kSquare) + (y / kSquare)) & 1);
}

struct Camera {
  int width = 160, height = 120;
  float tan_half = std::tan(0.5f * 60.0f * 3.14159265f / 180.0f);
  float eye_height = 1.0f;
  // uv of the ray through image point (px, py) (pixel units), false above the horizon.
  bool uv_at(double px, double py, double& u, double& v) const {
    const double aspect = double(width) / height;
    const double dx = (2.0 * px / width - 1.0) * tan_half * aspect;
    const double dy = -(2.0 * py / height - 1.0) * tan_half - 0.02;  // tilted slightly down
    if (dy > -1e-6) return false;
    const double t = eye_height / -dy;
    u = (t * dx) / kTileWorld + 0.5;
    v = t / kTileWorld;
    return true;
  }
};

void TextureSample_checkerboard_to_the_horizon_against_supersampling(void** state) {
  std::vector<float> px(std::size_t(kTex) * kTex * 4);
  for (int y = 0; y < kTex; ++y)
    for (int x = 0; x < kTex; ++x) {
      const float c = float(((x / kSquare) + (y / kSquare)) & 1);
      float* t = px.data() + (std::size_t(y) * kTex + x) * 4;
      t[0] = t[1] = t[2] = c;
      t[3] = 1.0f;
    }
  const MipPyramid pyramid = MipPyramid::build_linear(kTex, kTex, px.data());
  const Camera cam;
  std::vector<float> reference;
  Batch q(0);
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      double u, v, ux = 0, vx = 0, uy = 0, vy = 0;
      // The pixel's corners must all be below the horizon.
      if (!cam.uv_at(x + 0.5, y + 0.5, u, v) || !cam.uv_at(x, y, ux, vx)) continue;
      // Footprint: the larger screen-space derivative of uv, in level-0 texels.
      cam.uv_at(x + 1.5, y + 0.5, ux, vx);
      cam.uv_at(x + 0.5, y + 1.5, uy, vy);
      const double fx = std::hypot(ux - u, vx - v) * kTex, fy = std::hypot(uy - u, vy - v) * kTex;
      double sum = 0.0;
      int count = 0;
      for (int sy = 0; sy < 16; ++sy)
        for (int sx = 0; sx < 16; ++sx) {
          double su, sv;
          if (cam.uv_at(x + (sx + 0.5) / 16.0, y + (sy + 0.5) / 16.0, su, sv)) {
            sum += checker(float(su), float(sv));
            ++count;
          }
        }
      reference.push_back(float(sum / count));
      q.u.push_back(float(u));
      q.v.push_back(float(v));
      q.footprint.push_back(float(std::max(fx, fy)));
    }
  const std::size_t n = q.u.size();
  q.r.resize(n);
  q.g.resize(n);
  q.b.resize(n);
  q.a.resize(n);
  best_batch_kernels().texture.sample_native(pyramid.view(), WrapMode::kRepeat, WrapMode::kRepeat, q.lookups());

  // Bands by footprint (texels per pixel), near to far. Bounds: measured x ~1.5
  // (measured, AVX2 on Zen 1: RMSE 0.042 / 0.052 / 0.122 / 0.157 / 0.063, max 0.24 /
  // 0.36 / 0.41 / 0.45 / 0.24). The error grows toward the horizon: the footprint is
  // the larger axis of an ever more anisotropic pixel footprint, so trilinear blurs
  // along the short axis what the reference still resolves (bands 4..64). In the last
  // band trilinear is the exact mean 0.5 and the remaining error is the reference's
  // own: 256 regular samples over more than 64 texels of checker alias.
  struct Band {
    const char* name;
    float lo, hi, rmse_bound, max_bound;
    double sq = 0.0, max = 0.0, mean = 0.0, ref_mean = 0.0;
    int count = 0;
  } bands[] = {{"fp < 1 (magnified)", 0.0f, 1.0f, 0.065f, 0.36f}, {"1 <= fp < 4", 1.0f, 4.0f, 0.08f, 0.54f},
               {"4 <= fp < 16", 4.0f, 16.0f, 0.18f, 0.62f},      {"16 <= fp < 64", 16.0f, 64.0f, 0.24f, 0.67f},
               {"fp >= 64 (horizon)", 64.0f, INFINITY, 0.10f, 0.36f}};
  for (std::size_t i = 0; i < n; ++i)
    for (Band& b : bands)
      if (q.footprint[i] >= b.lo && q.footprint[i] < b.hi) {
        const double d = double(q.r[i]) - reference[i];
        b.sq += d * d;
        b.max = std::max(b.max, std::fabs(d));
        b.mean += q.r[i];
        b.ref_mean += reference[i];
        ++b.count;
      }
  std::printf("checkerboard plane %dx%d, trilinear (%s) vs 16x16 supersampled box reference:\n", cam.width, cam.height,
              best_batch_kernels().texture.isa_name);
  for (Band& b : bands) {
    assert_true(b.count > 0);
    const double rmse = std::sqrt(b.sq / b.count);
    std::printf("  %-20s pixels %5d  RMSE %.4f (bound %.3f)  max %.4f (bound %.3f)  mean %.4f (reference %.4f)\n", b.name,
                b.count, rmse, b.rmse_bound, b.max, b.max_bound, b.mean / b.count, b.ref_mean / b.count);
    assert_true(rmse < b.rmse_bound);
    assert_true(b.max < b.max_bound);
  }
  // No aliasing energy at the horizon: level >= 5 of this checker is uniform, so the
  // lookups converge to the texture mean 0.5.
  const Band& far = bands[4];
  assert_true(std::fabs(far.mean / far.count - 0.5) < 0.01);
  for (std::size_t i = 0; i < n; ++i)
    if (q.footprint[i] >= 32.0f) assert_true(std::fabs(q.r[i] - 0.5f) < 1e-5f);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(TextureSample_every_width_matches_scalar),
      cmocka_unit_test(TextureSample_wrap_and_clamp_at_the_borders),
      cmocka_unit_test(TextureSample_level_from_footprint),
      cmocka_unit_test(TextureSample_checkerboard_to_the_horizon_against_supersampling),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
