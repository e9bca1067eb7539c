// Every vfloat/vint/vmask operation of every width W of the translation unit, checked
// lane by lane against the W = 1 scalar reference on random and special inputs
// (+-0, +-inf, NaN, denormals, FLT_MAX, rounding ties, int extremes, all mask
// patterns for W <= 8). Included by simd_ops_test_<isa>.cpp with CORAY_TEST_ISA set.
#pragma once

#include "simd/simd.h"

#include <cinttypes>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

// after the C++ headers: cmocka defines macros (fail, ...) that clash with <ios>
#include "test_util.h"

#ifndef CORAY_TEST_ISA
#error "define CORAY_TEST_ISA before including simd_ops_cases.h"
#endif

namespace simd_ops_test {

using coray::vfloat;
using coray::vint;
using coray::vmask;
using F1 = vfloat<1>;
using I1 = vint<1>;
using M1 = vmask<1>;

inline uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }
inline bool same(float a, float b) { return bits(a) == bits(b) || (std::isnan(a) && std::isnan(b)); }

struct Failures {
  int count = 0;
  void report(const char* what, int w, int lane, double a, double b, double got, double want) {
    if (++count <= 20)
      printf("[%s] W=%d %s lane %d: inputs (%.9g, %.9g) got %.9g want %.9g\n", CORAY_TEST_ISA, w, what, lane, a, b, got,
             want);
  }
};

inline float special_float(std::mt19937& rng) {
  static const float sp[] = {0.0f, -0.0f, 1.0f, -1.0f, INFINITY, -INFINITY, NAN, -NAN, 0x1p-149f, -0x1p-149f,
                             0x1.fffffep127f, -0x1.fffffep127f, 0x1p-126f, 0x1.fffffcp-127f, 0.5f, -0.5f, 1.5f, 2.5f,
                             -2.5f, 3.5f, -3.5f, 8388607.5f, 8388608.0f, 16777217.0f, 2147483648.0f, -2147483648.0f,
                             2147483520.0f, 1e-40f, -1e-40f, 3.0f, 7.0f, 1e30f};
  switch (rng() % 4) {
    case 0: return sp[rng() % (sizeof(sp) / sizeof(sp[0]))];
    case 1: return std::bit_cast<float>(static_cast<uint32_t>(rng()));  // any bits, NaNs included
    case 2: return std::uniform_real_distribution<float>(-100.0f, 100.0f)(rng);
    default: return static_cast<float>(static_cast<int>(rng() % 41) - 20) * 0.5f;
  }
}

inline int32_t special_int(std::mt19937& rng) {
  static const int32_t sp[] = {0, 1, -1, 2, 31, 32, 0x7fffffff, INT32_MIN, INT32_MIN + 1, 0x55555555,
                               static_cast<int32_t>(0xaaaaaaaau), 65536, -65536};
  switch (rng() % 3) {
    case 0: return sp[rng() % (sizeof(sp) / sizeof(sp[0]))];
    case 1: return static_cast<int32_t>(rng());
    default: return static_cast<int32_t>(rng() % 201) - 100;
  }
}

template <int W>
struct Case {
  alignas(64) float a[W], b[W], c[W];
  alignas(64) int32_t i[W], j[W];
  uint32_t m, n;  // mask bits
};

template <int W>
Case<W> make_case(std::mt19937& rng) {
  Case<W> k;
  for (int l = 0; l < W; ++l) {
    k.a[l] = special_float(rng);
    k.b[l] = special_float(rng);
    k.c[l] = special_float(rng);
    k.i[l] = special_int(rng);
    k.j[l] = special_int(rng);
  }
  k.m = static_cast<uint32_t>(rng()) & coray::simd_detail::all_bits(W);
  k.n = static_cast<uint32_t>(rng()) & coray::simd_detail::all_bits(W);
  if (rng() % 8 == 0) k.m = 0;
  if (rng() % 8 == 0) k.m = coray::simd_detail::all_bits(W);
  return k;
}

template <int W>
struct Checker {
  Failures& fail;
  const Case<W>& k;

  vfloat<W> A() const { return vfloat<W>::load(k.a); }
  vfloat<W> B() const { return vfloat<W>::load(k.b); }
  vfloat<W> C() const { return vfloat<W>::load(k.c); }
  vint<W> I() const { return vint<W>::load(k.i); }
  vint<W> J() const { return vint<W>::load(k.j); }
  vmask<W> M() const { return vmask<W>::from_bits(k.m); }
  vmask<W> N() const { return vmask<W>::from_bits(k.n); }
  bool m1(int l) const { return (k.m >> l) & 1; }
  bool n1(int l) const { return (k.n >> l) & 1; }

  void float_lanes(const char* what, const vfloat<W>& got, auto ref) {
    for (int l = 0; l < W; ++l) {
      const float want = ref(l);
      if (!same(got[l], want)) fail.report(what, W, l, k.a[l], k.b[l], got[l], want);
    }
  }
  void int_lanes(const char* what, const vint<W>& got, auto ref) {
    for (int l = 0; l < W; ++l) {
      const int32_t want = ref(l);
      if (got[l] != want) fail.report(what, W, l, k.i[l], k.j[l], got[l], want);
    }
  }
  void mask_lanes(const char* what, const vmask<W>& got, auto ref) {
    for (int l = 0; l < W; ++l) {
      const bool want = ref(l);
      if (got[l] != want || (((movemask(got) >> l) & 1) != want)) fail.report(what, W, l, k.a[l], k.b[l], got[l], want);
    }
    if (movemask(got) >> W) fail.report(what, W, -1, 0, 0, movemask(got), 0);
  }
  void scalar(const char* what, double got, double want) {
    if (!(got == want || (std::isnan(got) && std::isnan(want)))) fail.report(what, W, -1, 0, 0, got, want);
  }

  // ---------------------------------------------------------------- vfloat
  void floats() {
    const F1 z = 0.0f;
    (void)z;
#define CORAY_F_UN(name, expr)                                                                   \
  float_lanes(name, [&] { [[maybe_unused]] const vfloat<W> a = A(); return expr; }(),                             \
              [&](int l) { [[maybe_unused]] const F1 a = k.a[l]; return (expr)[0]; })
#define CORAY_F_BIN(name, expr)                                                                  \
  float_lanes(name, [&] { [[maybe_unused]] const vfloat<W> a = A(), b = B(); return expr; }(),                    \
              [&](int l) { [[maybe_unused]] const F1 a = k.a[l], b = k.b[l]; return (expr)[0]; })
#define CORAY_F_TRI(name, expr)                                                                  \
  float_lanes(name, [&] { [[maybe_unused]] const vfloat<W> a = A(), b = B(), c = C(); return expr; }(),           \
              [&](int l) { [[maybe_unused]] const F1 a = k.a[l], b = k.b[l], c = k.c[l]; return (expr)[0]; })
#define CORAY_F_CMP(name, expr)                                                                  \
  mask_lanes(name, [&] { [[maybe_unused]] const vfloat<W> a = A(), b = B(); return expr; }(),                     \
             [&](int l) { [[maybe_unused]] const F1 a = k.a[l], b = k.b[l]; return (expr)[0]; })
    CORAY_F_BIN("a+b", a + b);
    CORAY_F_BIN("a-b", a - b);
    CORAY_F_BIN("a*b", a * b);
    CORAY_F_BIN("a/b", a / b);
    CORAY_F_UN("-a", -a);
    CORAY_F_UN("+a", +a);
    CORAY_F_UN("a+2", a + 2.0f);
    CORAY_F_UN("2-a", 2.0f - a);
    CORAY_F_UN("a*3", a * 3.0f);
    CORAY_F_UN("3/a", 3.0f / a);
    CORAY_F_BIN("+=", [&] { auto t = a; t += b; return t; }());
    CORAY_F_BIN("-=", [&] { auto t = a; t -= b; return t; }());
    CORAY_F_BIN("*=", [&] { auto t = a; t *= b; return t; }());
    CORAY_F_BIN("/=", [&] { auto t = a; t /= b; return t; }());
    CORAY_F_BIN("min", min(a, b));
    CORAY_F_BIN("max", max(a, b));
    CORAY_F_UN("min(a,1)", min(a, 1.0f));
    CORAY_F_UN("abs", abs(a));
    CORAY_F_UN("sqrt", sqrt(a));
    CORAY_F_UN("floor", floor(a));
    CORAY_F_UN("ceil", ceil(a));
    CORAY_F_UN("trunc", trunc(a));
    CORAY_F_UN("round", round(a));
    CORAY_F_TRI("madd", madd(a, b, c));
    CORAY_F_TRI("msub", msub(a, b, c));
    CORAY_F_TRI("nmadd", nmadd(a, b, c));
    CORAY_F_TRI("nmsub", nmsub(a, b, c));
    CORAY_F_BIN("xorsign", xorsign(a, b));
    CORAY_F_BIN("copysign", copysign(a, b));
    CORAY_F_CMP("==", a == b);
    CORAY_F_CMP("!=", a != b);
    CORAY_F_CMP("<", a < b);
    CORAY_F_CMP("<=", a <= b);
    CORAY_F_CMP(">", a > b);
    CORAY_F_CMP(">=", a >= b);
    CORAY_F_CMP("a<1", a < 1.0f);
    CORAY_F_CMP("0>=a", 0.0f >= a);
    CORAY_F_CMP("signbit_mask", signbit_mask(a));
    CORAY_F_CMP("isnan", isnan(a));
    CORAY_F_CMP("isfinite", isfinite(a));
    float_lanes("select", select(M(), A(), B()), [&](int l) { return select(M1(m1(l)), F1(k.a[l]), F1(k.b[l]))[0]; });
    float_lanes("select(m,a,0)", select(M(), A(), 0.0f), [&](int l) { return m1(l) ? k.a[l] : 0.0f; });
    // casts and conversions
    int_lanes("asInt", asInt(A()), [&](int l) { return asInt(F1(k.a[l]))[0]; });
    float_lanes("asFloat", asFloat(I()), [&](int l) { return asFloat(I1(k.i[l]))[0]; });
    float_lanes("toFloat", toFloat(I()), [&](int l) { return toFloat(I1(k.i[l]))[0]; });
    int_lanes("toInt", toInt(A()), [&](int l) { return toInt(F1(k.a[l]))[0]; });
    // estimates: relative error on normal inputs, exact special values
    for (int l = 0; l < W; ++l) {
      const float x = k.a[l];
      const float r = rcp(A())[l], rf = rcp_fast(A())[l], rs = rsqrt(A())[l];
      const float ax = std::fabs(x);
      if (ax >= 0x1p-125f && ax <= 0x1p125f) {
        const double e = std::fabs(r * static_cast<double>(x) - 1.0);
        const double ef = std::fabs(rf * static_cast<double>(x) - 1.0);
        if (!(e <= 3 * 0x1p-23)) fail.report("rcp", W, l, x, 0, r, 1.0 / x);
        if (!(ef <= 1.5 * 0x1p-12)) fail.report("rcp_fast", W, l, x, 0, rf, 1.0 / x);
        if (x > 0) {
          const double es = std::fabs(rs * std::sqrt(static_cast<double>(x)) - 1.0);
          if (!(es <= 3 * 0x1p-23)) fail.report("rsqrt", W, l, x, 0, rs, 1.0 / std::sqrt(x));
        }
      }
      if (x == 0.0f && !(std::isinf(r) && std::signbit(r) == std::signbit(x))) fail.report("rcp(0)", W, l, x, 0, r, 0);
      if (std::isinf(x) && !(r == 0.0f && std::signbit(r) == std::signbit(x))) fail.report("rcp(inf)", W, l, x, 0, r, 0);
      if (std::isnan(x) && !(std::isnan(r) && std::isnan(rs))) fail.report("rcp/rsqrt(nan)", W, l, x, 0, r, 0);
      if (x == 0.0f && !(std::isinf(rs))) fail.report("rsqrt(0)", W, l, x, 0, rs, 0);
      if (x == INFINITY && rs != 0.0f) fail.report("rsqrt(inf)", W, l, x, 0, rs, 0);
      // negative denormals follow the hardware estimate (-inf on SSE/AVX, see rsqrt)
      if (x <= -0x1p-126f && !std::isnan(rs)) fail.report("rsqrt(<0)", W, l, x, 0, rs, 0);
    }
    // reductions: exact for min/max without NaN lanes, add on exactly summable lanes
    bool has_nan = false;
    for (int l = 0; l < W; ++l) has_nan |= std::isnan(k.a[l]);
    if (!has_nan) {
      float mn = INFINITY, mx = -INFINITY, mmn = INFINITY, mmx = -INFINITY;
      for (int l = 0; l < W; ++l) {
        mn = min(F1(mn), F1(k.a[l]))[0];
        mx = max(F1(mx), F1(k.a[l]))[0];
        if (m1(l)) { mmn = min(F1(mmn), F1(k.a[l]))[0]; mmx = max(F1(mmx), F1(k.a[l]))[0]; }
      }
      // +-0 lanes may come out as either zero
      auto eqz = [](float g, float w) { return g == w; };
      if (!eqz(reduce_min(A()), mn)) fail.report("reduce_min", W, -1, 0, 0, reduce_min(A()), mn);
      if (!eqz(reduce_max(A()), mx)) fail.report("reduce_max", W, -1, 0, 0, reduce_max(A()), mx);
      if (!eqz(reduce_min(M(), A()), mmn)) fail.report("reduce_min(m)", W, -1, 0, 0, reduce_min(M(), A()), mmn);
      if (!eqz(reduce_max(M(), A()), mmx)) fail.report("reduce_max(m)", W, -1, 0, 0, reduce_max(M(), A()), mmx);
    }
    {
      alignas(64) float h[W];
      double sum = 0, msum = 0;
      for (int l = 0; l < W; ++l) {
        h[l] = static_cast<float>(k.i[l] % 1000) * 0.25f;
        sum += h[l];
        if (m1(l)) msum += h[l];
      }
      scalar("reduce_add", reduce_add(vfloat<W>::load(h)), sum);
      scalar("reduce_add(m)", reduce_add(M(), vfloat<W>::load(h)), msum);
    }
    // loads, stores, element access, constants
    {
      alignas(64) float buf[W + 1], out[W + 1];
      for (int l = 0; l <= W; ++l) buf[l] = k.b[l % W];
      float_lanes("loadu", vfloat<W>::loadu(buf + 1), [&](int l) { return buf[l + 1]; });
      float_lanes("load(m)", vfloat<W>::load(M(), buf), [&](int l) { return m1(l) ? buf[l] : 0.0f; });
      float_lanes("loadu(m)", vfloat<W>::loadu(M(), buf + 1), [&](int l) { return m1(l) ? buf[l + 1] : 0.0f; });
      float_lanes("broadcast", vfloat<W>::broadcast(buf + 1), [&](int) { return buf[1]; });
      for (int l = 0; l <= W; ++l) out[l] = -7.0f;
      store(out, A());
      for (int l = 0; l < W; ++l) if (!same(out[l], k.a[l])) fail.report("store", W, l, k.a[l], 0, out[l], k.a[l]);
      storeu(out + 1, A());
      for (int l = 0; l < W; ++l) if (!same(out[l + 1], k.a[l])) fail.report("storeu", W, l, k.a[l], 0, out[l + 1], k.a[l]);
      for (int l = 0; l <= W; ++l) out[l] = -7.0f;
      store(M(), out, A());
      for (int l = 0; l < W; ++l) if (!same(out[l], m1(l) ? k.a[l] : -7.0f)) fail.report("store(m)", W, l, k.a[l], 0, out[l], 0);
      for (int l = 0; l <= W; ++l) out[l] = -7.0f;
      storeu(M(), out + 1, A());
      for (int l = 0; l < W; ++l) if (!same(out[l + 1], m1(l) ? k.a[l] : -7.0f)) fail.report("storeu(m)", W, l, k.a[l], 0, out[l + 1], 0);
      if (out[0] != -7.0f) fail.report("storeu(m) before", W, -1, 0, 0, out[0], -7.0f);
      vfloat<W> t = A();
      const int lane = static_cast<int>(k.m % W);
      insert(t, lane, 42.5f);
      float_lanes("insert", t, [&](int l) { return l == lane ? 42.5f : k.a[l]; });
      float_lanes("vfloat(x)", vfloat<W>(k.c[0]), [&](int) { return k.c[0]; });
      float_lanes("zero", vfloat<W>::zero(), [](int) { return 0.0f; });
      float_lanes("one", vfloat<W>::one(), [](int) { return 1.0f; });
      float_lanes("pos_inf", vfloat<W>::pos_inf(), [](int) { return INFINITY; });
      float_lanes("neg_inf", vfloat<W>::neg_inf(), [](int) { return -INFINITY; });
      float_lanes("nan", vfloat<W>::nan(), [](int) { return NAN; });
      float_lanes("step", vfloat<W>::step(), [](int l) { return static_cast<float>(l); });
    }
    // gather (indices into a table of 64 floats; masked lanes get out-of-range indices
    // that must not be read)
    {
      alignas(64) float table[64];
      for (int t = 0; t < 64; ++t) table[t] = k.c[t % W] + static_cast<float>(t);
      alignas(64) int32_t idx[W], midx[W];
      for (int l = 0; l < W; ++l) {
        idx[l] = static_cast<int32_t>(static_cast<uint32_t>(k.i[l]) % 64u);
        midx[l] = m1(l) ? idx[l] : 0x40000000;
      }
      float_lanes("gather", gather(table, vint<W>::load(idx)), [&](int l) { return table[idx[l]]; });
      float_lanes("gather(m)", gather(M(), table, vint<W>::load(midx)), [&](int l) { return m1(l) ? table[idx[l]] : 0.0f; });
    }
#undef CORAY_F_UN
#undef CORAY_F_BIN
#undef CORAY_F_TRI
#undef CORAY_F_CMP
  }

  // ---------------------------------------------------------------- vint
  void ints() {
#define CORAY_I_BIN(name, expr)                                                                  \
  int_lanes(name, [&] { [[maybe_unused]] const vint<W> a = I(), b = J(); return expr; }(),                        \
            [&](int l) { [[maybe_unused]] const I1 a = k.i[l], b = k.j[l]; return (expr)[0]; })
#define CORAY_I_CMP(name, expr)                                                                  \
  mask_lanes(name, [&] { [[maybe_unused]] const vint<W> a = I(), b = J(); return expr; }(),                       \
             [&](int l) { [[maybe_unused]] const I1 a = k.i[l], b = k.j[l]; return (expr)[0]; })
    CORAY_I_BIN("a+b", a + b);
    CORAY_I_BIN("a-b", a - b);
    CORAY_I_BIN("a*b", a * b);
    CORAY_I_BIN("-a", -a);
    CORAY_I_BIN("+a", +a);
    CORAY_I_BIN("a&b", a & b);
    CORAY_I_BIN("a|b", a | b);
    CORAY_I_BIN("a^b", a ^ b);
    CORAY_I_BIN("~a", ~a);
    CORAY_I_BIN("andnot", andnot(a, b));
    CORAY_I_BIN("a+1", a + 1);
    CORAY_I_BIN("3*a", 3 * a);
    CORAY_I_BIN("min", min(a, b));
    CORAY_I_BIN("max", max(a, b));
    CORAY_I_BIN("+=", [&] { auto t = a; t += b; return t; }());
    CORAY_I_BIN("-=", [&] { auto t = a; t -= b; return t; }());
    CORAY_I_BIN("*=", [&] { auto t = a; t *= b; return t; }());
    CORAY_I_BIN("&=", [&] { auto t = a; t &= b; return t; }());
    CORAY_I_BIN("|=", [&] { auto t = a; t |= b; return t; }());
    CORAY_I_BIN("^=", [&] { auto t = a; t ^= b; return t; }());
    for (int s : {0, 1, 7, 23, 31, 32, 33}) {
      const int n = s;
      CORAY_I_BIN("<<", a << n);
      CORAY_I_BIN(">>", a >> n);
      CORAY_I_BIN("srl", srl(a, n));
      CORAY_I_BIN("<<=", [&] { auto t = a; t <<= n; return t; }());
      CORAY_I_BIN(">>=", [&] { auto t = a; t >>= n; return t; }());
    }
    CORAY_I_BIN("<<23 const", a << 23);
    CORAY_I_BIN(">>31 const", a >> 31);
    CORAY_I_CMP("==", a == b);
    CORAY_I_CMP("!=", a != b);
    CORAY_I_CMP("<", a < b);
    CORAY_I_CMP("<=", a <= b);
    CORAY_I_CMP(">", a > b);
    CORAY_I_CMP(">=", a >= b);
    CORAY_I_CMP("a==a", a == a);
    CORAY_I_CMP("a<0", a < 0);
    int_lanes("select", select(M(), I(), J()), [&](int l) { return select(M1(m1(l)), I1(k.i[l]), I1(k.j[l]))[0]; });
    {
      uint32_t sum = 0, msum = 0;
      int32_t mn = INT32_MAX, mx = INT32_MIN;
      for (int l = 0; l < W; ++l) {
        sum += static_cast<uint32_t>(k.i[l]);
        mn = std::min(mn, k.i[l]);
        mx = std::max(mx, k.i[l]);
      }
      (void)msum;
      scalar("reduce_add(int)", reduce_add(I()), static_cast<int32_t>(sum));
      scalar("reduce_min(int)", reduce_min(I()), mn);
      scalar("reduce_max(int)", reduce_max(I()), mx);
    }
    {
      alignas(64) int32_t buf[W + 1], out[W + 1];
      for (int l = 0; l <= W; ++l) buf[l] = k.j[l % W];
      int_lanes("loadu", vint<W>::loadu(buf + 1), [&](int l) { return buf[l + 1]; });
      int_lanes("load(m)", vint<W>::load(M(), buf), [&](int l) { return m1(l) ? buf[l] : 0; });
      int_lanes("loadu(m)", vint<W>::loadu(M(), buf + 1), [&](int l) { return m1(l) ? buf[l + 1] : 0; });
      int_lanes("broadcast", vint<W>::broadcast(buf + 1), [&](int) { return buf[1]; });
      store(out, I());
      for (int l = 0; l < W; ++l) if (out[l] != k.i[l]) fail.report("store(int)", W, l, k.i[l], 0, out[l], k.i[l]);
      storeu(out + 1, I());
      for (int l = 0; l < W; ++l) if (out[l + 1] != k.i[l]) fail.report("storeu(int)", W, l, k.i[l], 0, out[l + 1], k.i[l]);
      for (int l = 0; l <= W; ++l) out[l] = -7;
      store(M(), out, I());
      for (int l = 0; l < W; ++l) if (out[l] != (m1(l) ? k.i[l] : -7)) fail.report("store(m,int)", W, l, k.i[l], 0, out[l], 0);
      for (int l = 0; l <= W; ++l) out[l] = -7;
      storeu(M(), out + 1, I());
      for (int l = 0; l < W; ++l) if (out[l + 1] != (m1(l) ? k.i[l] : -7)) fail.report("storeu(m,int)", W, l, k.i[l], 0, out[l + 1], 0);
      vint<W> t = I();
      const int lane = static_cast<int>(k.n % W);
      insert(t, lane, -42);
      int_lanes("insert(int)", t, [&](int l) { return l == lane ? -42 : k.i[l]; });
      int_lanes("vint(x)", vint<W>(k.j[0]), [&](int) { return k.j[0]; });
      int_lanes("zero(int)", vint<W>::zero(), [](int) { return 0; });
      int_lanes("one(int)", vint<W>::one(), [](int) { return 1; });
      int_lanes("step(int)", vint<W>::step(), [](int l) { return l; });
      alignas(64) int32_t table[64];
      for (int q = 0; q < 64; ++q) table[q] = k.j[q % W] ^ q;
      alignas(64) int32_t idx[W], midx[W];
      for (int l = 0; l < W; ++l) {
        idx[l] = static_cast<int32_t>(static_cast<uint32_t>(k.j[l]) % 64u);
        midx[l] = m1(l) ? idx[l] : 0x40000000;
      }
      int_lanes("gather(int)", gather(table, vint<W>::load(idx)), [&](int l) { return table[idx[l]]; });
      int_lanes("gather(m,int)", gather(M(), table, vint<W>::load(midx)), [&](int l) { return m1(l) ? table[idx[l]] : 0; });
    }
#undef CORAY_I_BIN
#undef CORAY_I_CMP
  }

  // ---------------------------------------------------------------- vmask
  void masks() {
#define CORAY_M_BIN(name, expr)                                                                  \
  mask_lanes(name, [&] { [[maybe_unused]] const vmask<W> a = M(), b = N(); return expr; }(),                      \
             [&](int l) { [[maybe_unused]] const M1 a = m1(l), b = n1(l); return (expr)[0]; })
    CORAY_M_BIN("from_bits", a);
    CORAY_M_BIN("&", a & b);
    CORAY_M_BIN("|", a | b);
    CORAY_M_BIN("^", a ^ b);
    CORAY_M_BIN("!", !a);
    CORAY_M_BIN("andnot", andnot(a, b));
    CORAY_M_BIN("==", a == b);
    CORAY_M_BIN("!=", a != b);
    CORAY_M_BIN("&=", [&] { auto t = a; t &= b; return t; }());
    CORAY_M_BIN("|=", [&] { auto t = a; t |= b; return t; }());
    CORAY_M_BIN("^=", [&] { auto t = a; t ^= b; return t; }());
    CORAY_M_BIN("select", select(a, b, !b));
    mask_lanes("vmask(true)", vmask<W>(true), [](int) { return true; });
    mask_lanes("vmask(false)", vmask<W>(false), [](int) { return false; });
    {
      vmask<W> t = M();
      const int lane = static_cast<int>(k.n % W);
      insert(t, lane, !m1(lane));
      mask_lanes("insert(mask)", t, [&](int l) { return l == lane ? !m1(l) : m1(l); });
    }
    const uint32_t all_lanes = coray::simd_detail::all_bits(W);
    const vmask<W> a = M(), b = N();
    scalar("movemask", movemask(a), k.m);
    scalar("any", any(a), k.m != 0);
    scalar("all", all(a), k.m == all_lanes);
    scalar("none", none(a), k.m == 0);
    scalar("popcount", popcount(a), __builtin_popcount(k.m));
    if (k.m) scalar("bsf", bsf(a), __builtin_ctz(k.m));
    scalar("any(v,m)", any(a, b), (k.m & k.n) != 0);
    scalar("all(v,m)", all(a, b), (k.m & ~k.n) == 0);
    scalar("none(v,m)", none(a, b), (k.m & k.n) == 0);
    scalar("popcount(v,m)", popcount(a, b), __builtin_popcount(k.m & k.n));
    int lanes_seen = 0;
    for (uint32_t bitsv = movemask(a); bitsv; bitsv &= bitsv - 1) {
      const int l = __builtin_ctz(bitsv);
      lanes_seen += a[l];
    }
    scalar("lane loop", lanes_seen, __builtin_popcount(k.m));
#undef CORAY_M_BIN
  }
};

template <int W>
int run_width(int trials) {
  Failures fail;
  std::mt19937 rng(1234u + W);
  for (int t = 0; t < trials; ++t) {
    const Case<W> k = make_case<W>(rng);
    Checker<W> c{fail, k};
    c.floats();
    c.ints();
    c.masks();
  }
  // every mask pattern (pairs of patterns for W <= 8)
  if constexpr (W <= 8) {
    const uint32_t all = coray::simd_detail::all_bits(W);
    for (uint32_t m = 0; m <= all; ++m)
      for (uint32_t n = 0; n <= all; ++n) {
        Case<W> k = make_case<W>(rng);
        k.m = m;
        k.n = n;
        Checker<W> c{fail, k};
        c.masks();
      }
  } else {
    for (int t = 0; t < 20000; ++t) {
      Case<W> k = make_case<W>(rng);
      Checker<W> c{fail, k};
      c.masks();
    }
  }
  printf("[%s] W=%d: %d random cases + mask patterns, %d failures\n", CORAY_TEST_ISA, W, trials, fail.count);
  return fail.count;
}

template <int W>
void test_width(void**) {
  assert_int_equal(run_width<W>(4000), 0);
}

inline int run_all() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_width<1>),
#if defined(__SSE4_2__)
      cmocka_unit_test(test_width<4>),
      cmocka_unit_test(test_width<8>),
#endif
#if defined(__AVX2__)
      cmocka_unit_test(test_width<16>),
#endif
  };
  printf("[%s] kNativeWidth = %d, kMaxWidth = %d\n", CORAY_TEST_ISA, coray::kNativeWidth, coray::kMaxWidth);
  return cmocka_run_group_tests_name("simd_ops_" CORAY_TEST_ISA, tests, nullptr, nullptr);
}

}  // namespace simd_ops_test
