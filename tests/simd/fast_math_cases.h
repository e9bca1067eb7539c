// Error sweeps for src/simd/fast_math.h, included by fast_math_test_<isa>.cpp with
// CORAY_TEST_ISA defined. Every function runs at W = kNativeWidth over its accepted
// range (exhaustively where stated below), is compared with the double-precision
// std:: function, and the measured maximum error must not exceed the bound stated in
// fast_math.h. A subset of the inputs is also run at W = 1 (and at every other width of
// the translation unit), which must give the same bits.
//
// The sweeps run over blocks of 4096 consecutive floats; see kStride for the suites (and
// sanitizer builds) that test every k-th block only, dense inside each block.
#pragma once

#include "simd/fast_math.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <cinttypes>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

// after the C++ headers: cmocka defines macros (fail, ...) that clash with <ios>
#include "test_util.h"

#ifndef CORAY_TEST_ISA
#error "define CORAY_TEST_ISA before including fast_math_cases.h"
#endif

#if defined(__SANITIZE_ADDRESS__)
#define CORAY_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CORAY_TEST_SANITIZED 1
#endif
#endif
#ifndef CORAY_TEST_SANITIZED
#define CORAY_TEST_SANITIZED 0
#endif

namespace fast_math_test {

using coray::vfloat;
using coray::vint;
using coray::vmask;
constexpr int W = coray::kNativeWidth;
constexpr uint32_t kBlock = 4096;
// To keep the whole simd test set near a minute on a 2-core machine, only the AVX2 and
// AVX-512 suites are exhaustive; the SSE4 suite (W = 4, no FMA) sweeps every 4th block
// and the scalar suite (W = 1, one float at a time) every 32nd block; sanitizer builds
// test 16 times fewer blocks again. The sparse sweeps below 2^-24 (exp2) and 2^-12 (acos)
// take every (61 * kStride)-th float.
constexpr uint32_t kStride = (CORAY_TEST_SANITIZED ? 16 : 1) * (W == 1 ? 32 : W == 4 ? 4 : 1);

// Stated bounds (keep in sync with the comments in src/simd/fast_math.h).
constexpr double kLog2AbsA = 5.0e-7, kLog2AbsB = 0x1p-24;  // abs <= A + B |log2 x|
constexpr double kExp2Rel = 2.5e-7;
constexpr double kExp2DenormAbs = 0x1p-148;
constexpr double kPowRelA = 3.0e-7, kPowRelY = 4.0e-7, kPowRelL = 1.0e-7;
constexpr double kAcosAbs = 5.0e-7;
constexpr double kAtan2Abs = 4.0e-7;
constexpr double kSinCosAbs = 1.2e-7;

inline float f_of(uint32_t b) { return std::bit_cast<float>(b); }
inline uint32_t b_of(float f) { return std::bit_cast<uint32_t>(f); }

struct MaxErr {
  double err = 0;
  float x = 0, y = 0, got = 0;
  double want = 0;
  uint64_t n = 0;
  uint64_t failures = 0;  // wrong special values / bit mismatches
  void add(double e, float x_, float y_, float got_, double want_) {
    ++n;
    if (!(e <= err)) {  // also catches NaN errors
      err = std::isnan(e) ? INFINITY : e;
      x = x_; y = y_; got = got_; want = want_;
    }
  }
  void merge(const MaxErr& o) {
    if (o.err > err) { err = o.err; x = o.x; y = o.y; got = o.got; want = o.want; }
    n += o.n;
    failures += o.failures;
  }
};

inline int thread_count() { return std::max(1u, std::min(8u, std::thread::hardware_concurrency())); }

// Calls fn(begin, end, acc) on [0, n) split in kBlock-sized blocks over the threads
// (every kStride-th block only); returns the merged accumulators.
template <class Acc, class Fn>
Acc parallel_blocks(uint64_t n, Fn fn) {
  const uint64_t blocks = (n + kBlock - 1) / kBlock;
  std::atomic<uint64_t> next{0};
  const int nt = thread_count();
  std::vector<Acc> accs(nt);
  std::vector<std::thread> threads;
  for (int t = 0; t < nt; ++t) {
    threads.emplace_back([&, t] {
      Acc local;  // thread-local: no false sharing between the accumulators
      for (;;) {
        const uint64_t chunk = next.fetch_add(64);
        if (chunk >= blocks) break;
        for (uint64_t blk = chunk; blk < std::min(blocks, chunk + 64); ++blk) {
          if (blk % kStride != 0) continue;
          fn(blk * kBlock, std::min(n, (blk + 1) * kBlock), local);
        }
      }
      accs[t] = local;
    });
  }
  for (auto& th : threads) th.join();
  Acc total = accs[0];
  for (int t = 1; t < nt; ++t) total.merge(accs[t]);
  return total;
}

// Loads W floats starting at xs (unaligned).
inline vfloat<W> loadw(const float* xs) { return vfloat<W>::loadu(xs); }

// Same bits at every width of the TU as at W = kNativeWidth (given in got[]), for the
// one-argument function f (a generic lambda taking vfloat<V>).
template <class F>
uint64_t check_widths(F f, const float* xs, const float* got) {
  uint64_t bad = 0;
  for (int l = 0; l < W; ++l) {
    const float r1 = f(vfloat<1>(xs[l]))[0];
    if (b_of(r1) != b_of(got[l])) ++bad;
  }
#if defined(__SSE4_2__)
  for (int l = 0; l + 4 <= W; l += 4) {
    alignas(64) float r[4];
    store(r, f(vfloat<4>::loadu(xs + l)));
    for (int k = 0; k < 4; ++k) bad += b_of(r[k]) != b_of(got[l + k]);
  }
#endif
#if defined(__AVX2__)
  for (int l = 0; l + 8 <= W; l += 8) {
    alignas(64) float r[8];
    store(r, f(vfloat<8>::loadu(xs + l)));
    for (int k = 0; k < 8; ++k) bad += b_of(r[k]) != b_of(got[l + k]);
  }
#endif
  if constexpr (W < coray::kMaxWidth) {
    // The wider-than-native pair type: two native packets side by side.
    constexpr int V = coray::kMaxWidth;
    alignas(64) float in[V], r[V];
    for (int k = 0; k < V; ++k) in[k] = xs[k % W];
    store(r, f(vfloat<V>::load(in)));
    for (int k = 0; k < V; ++k) bad += b_of(r[k]) != b_of(got[k % W]);
  }
  return bad;
}

template <class F2>
uint64_t check_widths2(F2 f, const float* ys, const float* xs, const float* got) {
  uint64_t bad = 0;
  for (int l = 0; l < W; ++l) {
    const float r1 = f(vfloat<1>(ys[l]), vfloat<1>(xs[l]))[0];
    if (b_of(r1) != b_of(got[l])) ++bad;
  }
  if constexpr (W < coray::kMaxWidth) {
    constexpr int V = coray::kMaxWidth;
    alignas(64) float iy[V], ix[V], r[V];
    for (int k = 0; k < V; ++k) { iy[k] = ys[k % W]; ix[k] = xs[k % W]; }
    store(r, f(vfloat<V>::load(iy), vfloat<V>::load(ix)));
    for (int k = 0; k < V; ++k) bad += b_of(r[k]) != b_of(got[k % W]);
  }
  return bad;
}

const auto log2_fn = [](const auto& x) { return coray::fast_log2(x); };
const auto exp2_fn = [](const auto& x) { return coray::fast_exp2(x); };
const auto acos_fn = [](const auto& x) { return coray::fast_acos(x); };
const auto atan2_fn = [](const auto& y, const auto& x) { return coray::fast_atan2(y, x); };
const auto pow_fn = [](const auto& x, const auto& y) { return coray::fast_pow(x, y); };

inline float eval1(float x, int which) {
  switch (which) {
    case 0: return coray::fast_log2(vfloat<W>(x))[0];
    case 1: return coray::fast_exp2(vfloat<W>(x))[0];
    default: return coray::fast_acos(vfloat<W>(x))[0];
  }
}

struct Timer {  // wall seconds, and CPU seconds of the process (all threads)
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  std::clock_t c0 = std::clock();
  double s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
  double cpu() const { return static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; }
};

// ---------------------------------------------------------------------------
// log2: every float from +0 to FLT_MAX (exhaustive: 2^31 - 2^23 values).
// Reference: log2(2^e * m) = e + log2(m), with log2(m) in double for each of the 2^23
// mantissas; denormals use std::log2 directly.
struct Log2Acc {
  MaxErr all, ratio, near1;
  void merge(const Log2Acc& o) { all.merge(o.all); ratio.merge(o.ratio); near1.merge(o.near1); }
};

static void log2_sweep(void**) {
  Timer timer;
  std::vector<double> refm(1u << 23);
  for (uint32_t j = 0; j < (1u << 23); ++j) refm[j] = std::log2(1.0 + j * 0x1p-23);
  // Blocks of mantissas; each block runs through all 255 exponent fields (0 = denormals)
  // so that its slice of refm stays in cache.
  const Log2Acc acc = parallel_blocks<Log2Acc>(1u << 23, [&](uint64_t begin, uint64_t end, Log2Acc& a) {
    alignas(64) float xs[W], rs[W];
    for (uint32_t e = 0; e < 255; ++e) {
      const bool near = e == 126 || e == 127;
      for (uint64_t j = begin; j < end; j += W) {
        const uint32_t b = (e << 23) | static_cast<uint32_t>(j);
        const vfloat<W> x = asFloat(vint<W>(static_cast<int32_t>(b)) + vint<W>::step());
        const vfloat<W> r = coray::fast_log2(x);
        store(rs, r);
        if (e == 0) {  // denormals (and +0): std::log2 directly
          for (int l = 0; l < W; ++l) {
            const uint32_t xb = b + l;
            if (xb == 0) {
              if (!(std::isinf(rs[l]) && rs[l] < 0)) ++a.all.failures;
              continue;
            }
            const double want = std::log2(static_cast<double>(f_of(xb)));
            const double err = std::fabs(static_cast<double>(rs[l]) - want);
            a.all.add(err, f_of(xb), 0, rs[l], want);
            const double bound = kLog2AbsA + kLog2AbsB * std::fabs(want);
            a.ratio.add(err / bound, f_of(xb), 0, rs[l], want);
          }
        } else {
          const double ed = static_cast<double>(e) - 127.0;
          for (int l = 0; l < W; ++l) {
            const double want = ed + refm[j + l];
            const double err = std::fabs(static_cast<double>(rs[l]) - want);
            const double bound = kLog2AbsA + kLog2AbsB * std::fabs(want);
            if (!(err <= a.ratio.err * bound)) a.ratio.add(err / bound, f_of(b + l), 0, rs[l], want);
            if (!(err <= a.all.err)) a.all.add(err, f_of(b + l), 0, rs[l], want);
            if (near && !(err <= a.near1.err)) a.near1.add(err, f_of(b + l), 0, rs[l], want);
          }
          a.all.n += W;
        }
        if (((j - begin) / W) % 61 == 0) {
          store(xs, x);
          a.all.failures += check_widths(log2_fn, xs, rs);
        }
      }
    }
  });
  // Special values and negative inputs.
  uint64_t bad = acc.all.failures;
  bad += !(std::isinf(eval1(-0.0f, 0)) && eval1(-0.0f, 0) < 0);
  bad += !(std::isinf(eval1(INFINITY, 0)) && eval1(INFINITY, 0) > 0);
  bad += !std::isnan(eval1(NAN, 0));
  bad += !std::isnan(eval1(-INFINITY, 0));
  bad += eval1(1.0f, 0) != 0.0f;
  bad += eval1(2.0f, 0) != 1.0f;  // t = 0 at every power of two: exact
  bad += eval1(0x1p-149f, 0) != -149.0f;
  for (uint32_t b = 0x80000001u; b < 0xff800000u; b += 40009) bad += !std::isnan(eval1(f_of(b), 0));
  printf("[%s] fast_log2 W=%d: %" PRIu64 " inputs, max abs err %.3g at x=%.9g (got %.9g want %.12g); "
         "max err / (%.1e + %.2e |log2 x|) = %.3f at x=%.9g; [1/2,2]: max abs err %.3g (stated %.3g) at x=%.9g; "
         "special/bit failures %" PRIu64 "; %.2f s (cpu %.2f s)\n",
         CORAY_TEST_ISA, W, acc.all.n, acc.all.err, acc.all.x, acc.all.got, acc.all.want, kLog2AbsA, kLog2AbsB,
         acc.ratio.err, acc.ratio.x, acc.near1.err, kLog2AbsA, acc.near1.x, bad, timer.s(), timer.cpu());
  assert_true(acc.all.n > 0);
  assert_true(acc.ratio.err <= 1.0);
  assert_true(acc.near1.err <= kLog2AbsA);
  assert_int_equal(bad, 0);
}

// ---------------------------------------------------------------------------
// exp2: every float x with 2^-24 <= |x| <= 151 (exhaustive, both signs), every 61st
// float with |x| < 2^-24, saturation beyond. Reference: exp2_ref (Taylor series in
// double, checked against std::exp2), exp2(-x) = 1 / exp2(x).
struct Exp2Acc {
  MaxErr rel, denorm;
  void merge(const Exp2Acc& o) { rel.merge(o.rel); denorm.merge(o.denorm); }
};

// inv_want = 1 / want (the relative error is |got * inv_want - 1|)
inline void exp2_classify(Exp2Acc& a, float x, float got, double want, double inv_want) {
  if (x >= 128.0f) {
    if (!(std::isinf(got) && got > 0)) ++a.rel.failures;
  } else if (x < -151.0f) {
    if (got != 0.0f) ++a.rel.failures;
  } else if (x < -126.0f) {
    a.denorm.add(std::fabs(got - want), x, 0, got, want);
  } else if (std::isinf(got) && want * (1.0 + kExp2Rel) >= 0x1.fffffep127) {
    // overflow within the stated relative error of FLT_MAX: allowed
  } else {
    const double rel = std::fabs(got * inv_want - 1.0);
    if (!(rel <= a.rel.err)) a.rel.add(rel, x, 0, got, want); else ++a.rel.n;
  }
}

// Reference 2^x in double: x = i + f (i = nearest integer, f exact in [-1/2, 1/2]),
// 2^f by its Taylor series to degree 10 (truncation < 3e-13 relative), times 2^i.
// Checked against std::exp2 on a subset (exp2_sweep).
inline double exp2_ref(double x) {
  const double i = (x + 0x1.8p52) - 0x1.8p52;
  const double t = (x - i) * 0.69314718055994530942;
  double p = 1.0 / 3628800.0;  // 1/10!
  p = p * t + 1.0 / 362880;
  p = p * t + 1.0 / 40320;
  p = p * t + 1.0 / 5040;
  p = p * t + 1.0 / 720;
  p = p * t + 1.0 / 120;
  p = p * t + 1.0 / 24;
  p = p * t + 1.0 / 6;
  p = p * t + 1.0 / 2;
  p = p * t + 1.0;
  p = p * t + 1.0;
  return p * std::bit_cast<double>(static_cast<uint64_t>(static_cast<int64_t>(i) + 1023) << 52);
}

static void exp2_sweep(void**) {
  Timer timer;
  const uint32_t lo = 0x33800000u;   // 2^-24
  const uint32_t hi = 0x43170001u;   // just above 151
  const Exp2Acc acc = parallel_blocks<Exp2Acc>(hi - lo, [&](uint64_t begin, uint64_t end, Exp2Acc& a) {
    alignas(64) float xs[W], rp[W], rn[W];
    for (uint64_t b = begin; b < end; b += W) {
      const vfloat<W> x = asFloat(vint<W>(static_cast<int32_t>(lo + b)) + vint<W>::step());
      store(rp, coray::fast_exp2(x));
      store(rn, coray::fast_exp2(-x));
      store(xs, x);
      double es[W];
      for (int l = 0; l < W; ++l) es[l] = exp2_ref(static_cast<double>(xs[l]));
      for (int l = 0; l < W; ++l) {
        const double e = es[l];
        const double inv = 1.0 / e;
        exp2_classify(a, xs[l], rp[l], e, inv);
        exp2_classify(a, -xs[l], rn[l], inv, e);
      }
      if (((b - begin) / W) % 61 == 0) {
        for (int l = 0; l < W; ++l) {  // the reference itself
          const double e = std::exp2(static_cast<double>(xs[l]));
          if (!(std::fabs(es[l] - e) <= 1e-12 * e)) ++a.rel.failures;
        }
        a.rel.failures += check_widths(exp2_fn, xs, rp);
        for (int l = 0; l < W; ++l) xs[l] = -xs[l];
        a.rel.failures += check_widths(exp2_fn, xs, rn);
      }
    }
  });
  Exp2Acc tiny;
  for (uint32_t b = 0; b < lo; b += 61 * kStride) {
    for (float x : {f_of(b), -f_of(b)}) {
      const double e = std::exp2(static_cast<double>(x));
      exp2_classify(tiny, x, eval1(x, 1), e, 1.0 / e);
    }
  }
  Exp2Acc total = acc;
  total.merge(tiny);
  uint64_t bad = total.rel.failures;
  bad += eval1(0.0f, 1) != 1.0f;
  bad += eval1(-0.0f, 1) != 1.0f;
  bad += eval1(1.0f, 1) != 2.0f;
  bad += eval1(-INFINITY, 1) != 0.0f;
  bad += !(std::isinf(eval1(INFINITY, 1)));
  bad += !(std::isinf(eval1(1e30f, 1)));
  bad += eval1(-1e30f, 1) != 0.0f;
  bad += !std::isnan(eval1(NAN, 1));
  bad += eval1(-149.0f, 1) != 0x1p-149f;
  printf("[%s] fast_exp2 W=%d: %" PRIu64 " inputs, max rel err %.3g (stated %.3g) at x=%.9g (got %.9g want %.12g); "
         "denormal results: max abs err %.3g (stated %.3g) at x=%.9g; special/bit failures %" PRIu64 "; %.2f s (cpu %.2f s)\n",
         CORAY_TEST_ISA, W, total.rel.n + total.denorm.n, total.rel.err, kExp2Rel, total.rel.x, total.rel.got,
         total.rel.want, total.denorm.err, kExp2DenormAbs, total.denorm.x, bad, timer.s(), timer.cpu());
  assert_true(total.rel.err <= kExp2Rel);
  assert_true(total.denorm.err <= kExp2DenormAbs);
  assert_int_equal(bad, 0);
}

// ---------------------------------------------------------------------------
// acos: every float with 2^-12 <= |x| <= 1 (exhaustive, both signs), every 61st float
// with |x| < 2^-12, NaN outside. Reference std::acos (acos(-x) = pi - acos(x)).
static void acos_sweep(void**) {
  Timer timer;
  const uint32_t lo = 0x39800000u;   // 2^-12
  const uint32_t hi = 0x3f800001u;   // just above 1.0
  const double pi = 3.14159265358979323846;
  const MaxErr acc = parallel_blocks<MaxErr>(hi - lo, [&](uint64_t begin, uint64_t end, MaxErr& a) {
    alignas(64) float xs[W], rp[W], rn[W];
    for (uint64_t b = begin; b < end; b += W) {
      const vfloat<W> x = asFloat(vint<W>(static_cast<int32_t>(lo + b)) + vint<W>::step());
      store(rp, coray::fast_acos(x));
      store(rn, coray::fast_acos(-x));
      store(xs, x);
      for (int l = 0; l < W; ++l) {
        if (xs[l] > 1.0f) {
          a.failures += !std::isnan(rp[l]) + !std::isnan(rn[l]);
          continue;
        }
        const double want = std::acos(static_cast<double>(xs[l]));
        a.add(std::fabs(rp[l] - want), xs[l], 0, rp[l], want);
        a.add(std::fabs(rn[l] - (pi - want)), -xs[l], 0, rn[l], pi - want);
      }
      if (((b - begin) / W) % 61 == 0) {
        a.failures += check_widths(acos_fn, xs, rp);
        for (int l = 0; l < W; ++l) xs[l] = -xs[l];
        a.failures += check_widths(acos_fn, xs, rn);
      }
    }
  });
  MaxErr total = acc;
  for (uint32_t b = 0; b < lo; b += 61 * kStride) {
    for (float x : {f_of(b), -f_of(b)}) {
      const double want = std::acos(static_cast<double>(x));
      const float got = eval1(x, 2);
      total.add(std::fabs(got - want), x, 0, got, want);
    }
  }
  uint64_t bad = total.failures;
  bad += eval1(1.0f, 2) != 0.0f;
  bad += std::fabs(eval1(-1.0f, 2) - pi) > kAcosAbs;
  for (uint32_t b = 0x3f800001u; b <= 0x7fc00000u; b += 10007) bad += !std::isnan(eval1(f_of(b), 2)) + !std::isnan(eval1(-f_of(b), 2));
  bad += !std::isnan(eval1(INFINITY, 2)) + !std::isnan(eval1(-INFINITY, 2)) + !std::isnan(eval1(NAN, 2));
  printf("[%s] fast_acos W=%d: %" PRIu64 " inputs, max abs err %.3g rad (stated %.3g) at x=%.9g (got %.9g want %.12g); "
         "special/bit failures %" PRIu64 "; %.2f s (cpu %.2f s)\n",
         CORAY_TEST_ISA, W, total.n, total.err, kAcosAbs, total.x, total.got, total.want, bad, timer.s(), timer.cpu());
  assert_true(total.err <= kAcosAbs);
  assert_int_equal(bad, 0);
}

// ---------------------------------------------------------------------------
// atan2: a 4096 x 4096 grid over signs and magnitudes (+-0, denormals, 2^-149 ..
// FLT_MAX log-spaced, +-inf), a dense grid around |y| = |x| and 2^24 random points.
inline std::vector<float> atan2_axis() {
  std::vector<float> v = {0.0f, -0.0f, INFINITY, -INFINITY, 0x1p-149f, -0x1p-149f, 0x1.fffffep127f, -0x1.fffffep127f};
  const int rest = 4096 - static_cast<int>(v.size());
  for (int i = 0; i < rest / 2; ++i) {
    const float m = std::exp2(-149.0f + 277.0f * static_cast<float>(i) / static_cast<float>(rest / 2 - 1));
    v.push_back(m);
    v.push_back(-m);
  }
  return v;
}

inline bool atan2_special_ok(float y, float x, float got) {
  const double want = std::atan2(static_cast<double>(y), static_cast<double>(x));
  if (std::isnan(want)) return std::isnan(got);
  // corner cases: same sign bit as std::atan2 and within the error bound
  return std::signbit(got) == std::signbit(want) && std::fabs(got - want) <= kAtan2Abs;
}

static void atan2_sweep(void**) {
  Timer timer;
  const std::vector<float> axis = atan2_axis();
  const uint64_t n_axis = axis.size();
  MaxErr acc = parallel_blocks<MaxErr>(n_axis * n_axis, [&](uint64_t begin, uint64_t end, MaxErr& a) {
    alignas(64) float ys[W], xs[W], rs[W];
    for (uint64_t k = begin; k < end; k += W) {
      for (int l = 0; l < W; ++l) {
        ys[l] = axis[(k + l) / n_axis];
        xs[l] = axis[(k + l) % n_axis];
      }
      store(rs, coray::fast_atan2(vfloat<W>::load(ys), vfloat<W>::load(xs)));
      for (int l = 0; l < W; ++l) {
        const double want = std::atan2(static_cast<double>(ys[l]), static_cast<double>(xs[l]));
        if (std::signbit(rs[l]) != std::signbit(want)) ++a.failures;
        a.add(std::fabs(rs[l] - want), xs[l], ys[l], rs[l], want);
      }
      if (((k - begin) / W) % 61 == 0) a.failures += check_widths2(atan2_fn, ys, xs, rs);
    }
  });
  // near the diagonal and random points
  const uint64_t n_rand = CORAY_TEST_SANITIZED ? (1u << 21) : (1u << 24);
  const MaxErr rnd = parallel_blocks<MaxErr>(n_rand, [&](uint64_t begin, uint64_t end, MaxErr& a) {
    std::mt19937 rng(static_cast<uint32_t>(begin));
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    alignas(64) float ys[W], xs[W], rs[W];
    for (uint64_t k = begin; k < end; k += W) {
      for (int l = 0; l < W; ++l) {
        xs[l] = u(rng);
        ys[l] = (k & 1) ? u(rng) : xs[l] * (1.0f + 0.01f * u(rng)) * ((k & 2) ? -1.0f : 1.0f);
        if (k & 4) { xs[l] = f_of(rng() & 0xff7fffffu); ys[l] = f_of(rng() & 0xff7fffffu); }  // random finite bits
      }
      store(rs, coray::fast_atan2(vfloat<W>::load(ys), vfloat<W>::load(xs)));
      for (int l = 0; l < W; ++l) {
        const double want = std::atan2(static_cast<double>(ys[l]), static_cast<double>(xs[l]));
        a.add(std::fabs(rs[l] - want), xs[l], ys[l], rs[l], want);
      }
    }
  });
  acc.merge(rnd);
  uint64_t bad = acc.failures;
  const float specials[] = {0.0f, -0.0f, 1.0f, -1.0f, 0x1p-149f, INFINITY, -INFINITY, NAN};
  for (float y : specials)
    for (float x : specials) bad += !atan2_special_ok(y, x, coray::fast_atan2(vfloat<W>(y), vfloat<W>(x))[0]);
  printf("[%s] fast_atan2 W=%d: %" PRIu64 " inputs, max abs err %.3g rad (stated %.3g) at (y=%.9g, x=%.9g) "
         "(got %.9g want %.12g); special/sign/bit failures %" PRIu64 "; %.2f s (cpu %.2f s)\n",
         CORAY_TEST_ISA, W, acc.n, acc.err, kAtan2Abs, acc.y, acc.x, acc.got, acc.want, bad, timer.s(), timer.cpu());
  assert_true(acc.err <= kAtan2Abs);
  assert_int_equal(bad, 0);
}

// ---------------------------------------------------------------------------
// pow: 2^24 random (x, y) with x log-uniform over the positive floats (denormals
// included) and y chosen so that the result spans the normal range, plus y in
// [-4, 4]; the relative error must stay under A + B|y| + C|y log2 x| where the result
// is a normal float.
static void pow_sweep(void**) {
  Timer timer;
  const uint64_t n = CORAY_TEST_SANITIZED ? (1u << 21) : (1u << 24);
  struct PowAcc {
    MaxErr ratio;  // error / bound
    MaxErr rel;
    void merge(const PowAcc& o) { ratio.merge(o.ratio); rel.merge(o.rel); }
  };
  const PowAcc acc = parallel_blocks<PowAcc>(n, [&](uint64_t begin, uint64_t end, PowAcc& a) {
    std::mt19937 rng(static_cast<uint32_t>(begin) ^ 0x9e3779b9u);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    alignas(64) float xs[W], ys[W], rs[W];
    for (uint64_t k = begin; k < end; k += W) {
      for (int l = 0; l < W; ++l) {
        xs[l] = std::exp2(-149.0f + 276.9f * u(rng));
        const float lx = std::log2(xs[l]);
        if ((k + l) & 1) ys[l] = 8.0f * u(rng) - 4.0f;
        else ys[l] = (std::fabs(lx) > 1e-3f) ? (252.0f * u(rng) - 126.0f) / lx : 8.0f * u(rng) - 4.0f;
      }
      store(rs, coray::fast_pow(vfloat<W>::load(xs), vfloat<W>::load(ys)));
      for (int l = 0; l < W; ++l) {
        const double want = std::pow(static_cast<double>(xs[l]), static_cast<double>(ys[l]));
        if (!(want >= 0x1p-126 && want <= 0x1.fffffep127)) continue;
        const double rel = std::fabs(rs[l] - want) / want;
        const double L = std::fabs(static_cast<double>(ys[l]) * std::log2(static_cast<double>(xs[l])));
        const double bound = kPowRelA + kPowRelY * std::fabs(ys[l]) + kPowRelL * L;
        if (std::isinf(rs[l]) && want * (1.0 + bound) >= 0x1.fffffep127) continue;
        a.rel.add(rel, xs[l], ys[l], rs[l], want);
        a.ratio.add(rel / bound, xs[l], ys[l], rs[l], want);
      }
      if (((k - begin) / W) % 61 == 0) a.ratio.failures += check_widths2(pow_fn, xs, ys, rs);
    }
  });
  uint64_t bad = acc.ratio.failures;
  auto p = [](float x, float y) { return coray::fast_pow(vfloat<W>(x), vfloat<W>(y))[0]; };
  bad += p(0.0f, 2.0f) != 0.0f;
  bad += !std::isinf(p(0.0f, -2.0f));
  bad += p(3.0f, 0.0f) != 1.0f;
  bad += p(0.0f, 0.0f) != 1.0f;
  bad += p(NAN, 0.0f) != 1.0f;
  bad += p(1.0f, 123.0f) != 1.0f;
  bad += !std::isinf(p(INFINITY, 2.0f));
  bad += p(INFINITY, -2.0f) != 0.0f;
  bad += !std::isnan(p(-2.0f, 2.0f));
  bad += !std::isnan(p(NAN, 2.0f));
  bad += p(2.0f, 10.0f) != 1024.0f;
  printf("[%s] fast_pow W=%d: %" PRIu64 " inputs with normal results, max rel err %.3g at (x=%.9g, y=%.9g); "
         "max err/bound %.3f at (x=%.9g, y=%.9g, got %.9g want %.12g) (bound %.1e + %.1e|y| + %.1e|y log2 x|); "
         "special/bit failures %" PRIu64 "; %.2f s (cpu %.2f s)\n",
         CORAY_TEST_ISA, W, acc.rel.n, acc.rel.err, acc.rel.x, acc.rel.y, acc.ratio.err, acc.ratio.x, acc.ratio.y,
         acc.ratio.got, acc.ratio.want, kPowRelA, kPowRelY, kPowRelL, bad, timer.s(), timer.cpu());
  assert_true(acc.ratio.err <= 1.0);
  assert_int_equal(bad, 0);
}

// ---------------------------------------------------------------------------
// sincos: every float with 2^-12 <= |x| <= 16 (exhaustive, both signs), every 61st
// float with |x| < 2^-12, NaN for +-inf and NaN. Reference std::sin, std::cos in double.
const auto sin_fn = [](const auto& x) { auto s = x, c = x; coray::fast_sincos(x, s, c); return s; };
const auto cos_fn = [](const auto& x) { auto s = x, c = x; coray::fast_sincos(x, s, c); return c; };

static void sincos_sweep(void**) {
  Timer timer;
  const uint32_t lo = 0x39800000u;  // 2^-12
  const uint32_t hi = 0x41800001u;  // just above 16
  const MaxErr acc = parallel_blocks<MaxErr>(hi - lo, [&](uint64_t begin, uint64_t end, MaxErr& a) {
    alignas(64) float xs[W], sp[W], cp[W], sn[W], cn[W];
    for (uint64_t b = begin; b < end; b += W) {
      const vfloat<W> x = asFloat(vint<W>(static_cast<int32_t>(lo + b)) + vint<W>::step());
      vfloat<W> s, c;
      coray::fast_sincos(x, s, c);
      store(sp, s), store(cp, c);
      coray::fast_sincos(-x, s, c);
      store(sn, s), store(cn, c);
      store(xs, x);
      for (int l = 0; l < W; ++l) {
        if (xs[l] > 16.0f) continue;
        const double xd = static_cast<double>(xs[l]), ws = std::sin(xd), wc = std::cos(xd);
        a.add(std::fabs(sp[l] - ws), xs[l], 0, sp[l], ws);
        a.add(std::fabs(cp[l] - wc), xs[l], 1, cp[l], wc);
        a.add(std::fabs(sn[l] + ws), -xs[l], 0, sn[l], -ws);
        a.add(std::fabs(cn[l] - wc), -xs[l], 1, cn[l], wc);
      }
      if (((b - begin) / W) % 61 == 0) {
        a.failures += check_widths(sin_fn, xs, sp) + check_widths(cos_fn, xs, cp);
      }
    }
  });
  MaxErr total = acc;
  uint64_t bad = total.failures;
  for (uint32_t b = 0; b < lo; b += 61 * kStride) {
    for (float x : {f_of(b), -f_of(b)}) {
      vfloat<W> s, c;
      coray::fast_sincos(vfloat<W>(x), s, c);
      const double xd = static_cast<double>(x);
      total.add(std::fabs(s[0] - std::sin(xd)), x, 0, s[0], std::sin(xd));
      total.add(std::fabs(c[0] - std::cos(xd)), x, 1, c[0], std::cos(xd));
    }
  }
  {
    vfloat<W> s, c;
    coray::fast_sincos(vfloat<W>(0.0f), s, c);
    bad += s[0] != 0.0f || std::signbit(s[0]) || c[0] != 1.0f;
    coray::fast_sincos(vfloat<W>(-0.0f), s, c);
    bad += s[0] != 0.0f || c[0] != 1.0f;  // sin(-0) = +0 (fast_math.h)
    for (float x : {INFINITY, -INFINITY, NAN}) {
      coray::fast_sincos(vfloat<W>(x), s, c);
      bad += !std::isnan(s[0]) + !std::isnan(c[0]);
    }
  }
  printf("[%s] fast_sincos W=%d: %" PRIu64 " values, max abs err %.3g (stated %.3g) at x=%.9g (%s: got %.9g want "
         "%.12g); special/bit failures %" PRIu64 "; %.2f s (cpu %.2f s)\n",
         CORAY_TEST_ISA, W, total.n, total.err, kSinCosAbs, total.x, total.y == 0 ? "sin" : "cos", total.got,
         total.want, bad, timer.s(), timer.cpu());
  assert_true(total.err <= kSinCosAbs);
  assert_int_equal(bad, 0);
}

inline int run_all() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(log2_sweep), cmocka_unit_test(exp2_sweep), cmocka_unit_test(acos_sweep),
      cmocka_unit_test(atan2_sweep), cmocka_unit_test(pow_sweep), cmocka_unit_test(sincos_sweep),
  };
  return cmocka_run_group_tests_name("fast_math_" CORAY_TEST_ISA, tests, nullptr, nullptr);
}

}  // namespace fast_math_test
