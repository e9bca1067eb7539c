// The sun disk's sampler (light/sun_disk_sampling.h, through AreaLightSampler) for
// every width W of the translation unit (included by sun_disk_sampling_test_<isa>.cpp
// with CORAY_TEST_ISA set):
//
//   matches_reference   lane by lane against the double-precision map (the
//                       concentric map and the cap map in double): the direction
//                       within 4e-7 rad + 2e-6 r, the weight within a relative 2e-6,
//                       the distance +inf, the mask; and each width against W = 1 of
//                       the same unit (the scalar form) within 2.5e-7 per component and
//                       a relative 1e-6 of the weight. Radii from 1e-30 rad (which must
//                       give the axis, not NaN) through the sun's 0.2666 deg to
//                       89.9 deg, limb darkening 0, 0.6, 1, axes along and off the
//                       coordinate axes, (u, v) at the map's edges.
//   radial_distribution the fraction of the weight times cos(gamma) of 2^18
//                       correlated multi-jittered samples within sin(gamma) / sin(r) < t
//                       against its closed form (uniform: t^2; limb darkened:
//                       ((1 - u) t^2 + u (2/3)(1 - (1 - t^2)^1.5)) / (1 - u / 3)),
//                       within 2e-4; the quadrants of the azimuth within 2e-4 of 1/4.
//   unoccluded_plane    E = sum of weight * cos(theta) on a plane with the whole disk
//                       above its horizon against intensity * cos(theta) (exact for any
//                       r and u): the mean over 64 patterns of 16 samples within 4
//                       standard errors + 2e-6, its RMS within the bound stated below.
//   straight_edge       the visible fraction behind a straight edge (a great circle at
//                       angular distance beta from the disk's centre) seen from a
//                       receiver facing the sun: the closed form of a circular segment
//                       for the uniform disk, the numerically integrated limb-darkened
//                       profile, at t = tan(beta) / tan(r) in [-1, 1] (the tangent-plane
//                       model is exact to about 2 r^2 = 4e-5 for the sun); exactly 0
//                       and exactly full outside; the error falls as about N^-0.75.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "isa_unit_widths.h"
#include "light/area_light_sampling.h"
#include "math/sampling.h"
// after the C++ headers: cmocka defines macros (fail, ...) that clash with <ios>
#include "test_util.h"

#ifndef CORAY_TEST_ISA
#error "define CORAY_TEST_ISA before including sun_disk_sampling_cases.h"
#endif

namespace sun_disk_sampling_test {

using coray::LightParams;
using coray::LightType;
using coray::vfloat;
using coray::vmask;

constexpr double kPi = 3.14159265358979323846;
constexpr double kSunRadius = 0.2666 * kPi / 180.0;

inline LightParams sun_light(double radius, double limb, const float direction[3], float intensity = 1000.0f) {
  LightParams l = coray::default_light(LightType::kParallel);
  for (int a = 0; a < 3; ++a) l.direction[a] = direction[a];
  l.intensity = intensity;
  l.angular_radius = float(radius);
  l.limb_darkening = float(limb);
  coray::finalize_light(l);
  return l;
}

// The double-precision map: (u, v) -> the direction (axis, t1, t2 the kernel's
// frame) and the weight * count.
struct Ref {
  double wi[3];
  double weight, max_weight, mu;  // weight at mu = 1, the source's cosine there
};

inline Ref reference(const LightParams& l, double u, double v) {
  const coray::SunDiskFrame f = coray::sun_disk_frame(l);  // the frame only (floats)
  const double a = 2.0 * u - 1.0, b = 2.0 * v - 1.0;
  double r, phi;
  if (std::fabs(a) > std::fabs(b)) r = a, phi = kPi / 4.0 * (b / a);
  else r = b, phi = b == 0.0 ? 0.0 : kPi / 2.0 - kPi / 4.0 * (a / b);
  const double dx = r * std::cos(phi), dy = r * std::sin(phi);
  const double rho2 = std::min(dx * dx + dy * dy, 1.0);
  const double rr = l.angular_radius, ld = l.limb_darkening;
  const double w = 2.0 * std::sin(rr / 2.0) * std::sin(rr / 2.0);  // 1 - cos(r) without cancellation
  const double cos_g = 1.0 - rho2 * w;
  const double k = std::sqrt(w * (2.0 - rho2 * w));
  Ref out;
  for (int c = 0; c < 3; ++c) out.wi[c] = f.axis[c] * cos_g + (f.t1[c] * dx + f.t2[c] * dy) * k;
  // sin(gamma) = rho k; s = sin(gamma) / sin(r).
  const double s = rr > 0.0 && std::sin(rr) > 0.0 ? std::sqrt(rho2) * k / std::sin(rr) : 0.0;
  out.mu = std::sqrt(std::max(1.0 - s * s, 0.0));
  out.max_weight = double(l.intensity) * 2.0 / ((1.0 + std::cos(rr)) * (1.0 - ld / 3.0));
  out.weight = out.max_weight * (1.0 - ld + ld * out.mu);
  return out;
}

struct Lane {
  float wi[3], distance, scale;
  bool on;
};

template <int W>
void sample_lanes(const LightParams& l, const float* u, const float* v, Lane* out) {
  using V = vfloat<W>;
  const coray::Vec3P<W> p = coray::Vec3P<W>::splat(0.5f);  // any point: the disk is at infinity
  const coray::AreaLightSampler<W> sampler(l, p, vmask<W>(true));
  const coray::LightSample<W> s = sampler.sample(V::loadu(u), V::loadu(v));
  alignas(64) float x[W], y[W], z[W], d[W], sc[W];
  storeu(x, s.wi.x), storeu(y, s.wi.y), storeu(z, s.wi.z), storeu(d, s.distance), storeu(sc, s.scale);
  const uint32_t mask = movemask(s.mask);
  for (int i = 0; i < W; ++i) out[i] = {{x[i], y[i], z[i]}, d[i], sc[i], ((mask >> i) & 1u) != 0};
}

inline std::vector<LightParams> test_lights() {
  const float dirs[][3] = {{0.0f, 0.0f, -1.0f}, {0.0f, 0.0f, 1.0f}, {0.3f, -0.5f, -0.8f}, {-0.9f, 0.1f, 0.2f}};
  std::vector<LightParams> lights;
  for (double r : {1e-30, 1e-6, kSunRadius, 0.1, 1.0, 89.9 * kPi / 180.0})
    for (double ld : {0.0, 0.6, 1.0})
      for (const auto& d : dirs) lights.push_back(sun_light(r, ld, d));
  return lights;
}

template <int W>
void check_width(std::vector<double>& worst) {
  std::vector<float> us, vs;
  const float edges[] = {0.0f, 0.5f, 0.99999994f, 0.25f, 0.75f};
  for (float a : edges)
    for (float b : edges) us.push_back(a), vs.push_back(b);
  for (uint32_t k = 0; k < 400; ++k)
    us.push_back(float(coray::hash32(2 * k) >> 8) * 0x1p-24f), vs.push_back(float(coray::hash32(2 * k + 1) >> 8) * 0x1p-24f);
  while (us.size() % 16) us.push_back(0.5f), vs.push_back(0.5f);
  for (const LightParams& l : test_lights()) {
    const double r = l.angular_radius;
    for (std::size_t base = 0; base < us.size(); base += W) {
      Lane got[W], scalar[W];
      sample_lanes<W>(l, &us[base], &vs[base], got);
      for (int i = 0; i < W; ++i) sample_lanes<1>(l, &us[base + i], &vs[base + i], &scalar[i]);
      for (int i = 0; i < W; ++i) {
        const Lane& g = got[i];
        const Ref ref = reference(l, us[base + i], vs[base + i]);
        const double cross[3] = {g.wi[1] * ref.wi[2] - g.wi[2] * ref.wi[1], g.wi[2] * ref.wi[0] - g.wi[0] * ref.wi[2],
                                 g.wi[0] * ref.wi[1] - g.wi[1] * ref.wi[0]};
        const double angle = std::sqrt(cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]);
        const double len = std::sqrt(double(g.wi[0]) * g.wi[0] + double(g.wi[1]) * g.wi[1] + double(g.wi[2]) * g.wi[2]);
        // Weights relative to the largest (the profile's 0 at the rim of a fully
        // darkened limb has no relative precision); with limb darkening the profile
        // carries the map's error of rho^2 (6e-7) over mu near the rim (stated in
        // light/sun_disk_sampling.h).
        const double dw = std::fabs(double(g.scale) * l.samples - ref.weight) / ref.max_weight;
        const double tol_w = 2e-6 + double(l.limb_darkening) * std::min(1e-6 / ref.mu, 2e-3);
        const bool want_on = ref.weight > 0.0 || ref.max_weight == 0.0;
        const bool negligible = ref.weight < 1e-3 * ref.max_weight;
        worst[0] = std::max(worst[0], angle / (4e-7 + 2e-6 * r));
        worst[1] = std::max(worst[1], dw / tol_w);
        if ((g.on != want_on && !negligible) || !(g.distance == INFINITY) || !(angle <= 4e-7 + 2e-6 * r) ||
            !(std::fabs(len - 1.0) <= 3e-7) || !(dw <= tol_w))
          fail_msg(CORAY_TEST_ISA " W=%d r %.3g rad u %.1f axis (%g %g %g) (u %.9g, v %.9g): on %d distance %g, wi "
                   "(%.9g %.9g %.9g) |%.9g| off by %.3g rad, weight %.9g against %.9g",
                   W, r, double(l.limb_darkening), -l.direction[0], -l.direction[1], -l.direction[2], us[base + i],
                   vs[base + i], int(g.on), g.distance, g.wi[0], g.wi[1], g.wi[2], len, angle,
                   double(g.scale) * l.samples, ref.weight);
        // The width against the scalar form of the same unit.
        const Lane& s = scalar[i];
        double dmax = 0.0;
        for (int c = 0; c < 3; ++c) dmax = std::max(dmax, std::fabs(double(g.wi[c]) - s.wi[c]));
        const double ds = std::fabs(double(g.scale) - s.scale) * l.samples / ref.max_weight;
        worst[2] = std::max(worst[2], dmax);
        if (!(dmax <= 2.5e-7) || !(ds <= tol_w) || (g.on != s.on && !negligible))
          fail_msg(CORAY_TEST_ISA " W=%d against W=1, r %.3g u %.1f (u %.9g, v %.9g): wi off by %.3g, scale rel %.3g",
                   W, r, double(l.limb_darkening), us[base + i], vs[base + i], dmax, ds);
      }
    }
  }
}

inline void test_matches_reference(void**) {
  for_each_unit_width([]<int W>() {
    std::vector<double> worst(3, 0.0);
    check_width<W>(worst);
    std::printf("[%s] W=%d: direction off by at most %.3g of its bound (4e-7 + 2e-6 r rad), weight %.3g of "
                "its bound, components against W=1 %.3g\n",
                CORAY_TEST_ISA, W, worst[0], worst[1], worst[2]);
  });
}

// ---------------------------------------------------------------------------
// At the unit's widest width: grids and patterns of (u, v) through the sampler.

// The samples of `count` stratified points of pattern `pattern` (as the renderer makes
// them; the pattern's strata as area_sample_points uses them) for one lane.
template <class Visit>
void for_each_sample(const LightParams& light, uint32_t count, uint32_t pattern, Visit&& visit) {
  constexpr int W = coray::kNativeWidth;
  using V = vfloat<W>;
  LightParams l = light;
  l.samples = count;
  const coray::AreaLightSampler<W> sampler(l, coray::Vec3P<W>::splat(0.0f), vmask<W>(true));
  for (uint32_t k = 0; k < count; ++k) {
    float u, v;
    coray::cmj_sample(k, count, pattern, u, v);
    const coray::LightSample<W> s = sampler.sample(V(u), V(v));
    const double wi[3] = {s.wi.x[0], s.wi.y[0], s.wi.z[0]};
    visit(wi, double(s.scale[0]), (movemask(s.mask) & 1u) != 0);
  }
}

inline double dot3(const double a[3], const float b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

inline void test_radial_distribution(void**) {
  constexpr int W = coray::kNativeWidth;
  using V = vfloat<W>;
  const float dir[3] = {0.2f, -0.3f, -0.9f};
  for (double r : {kSunRadius, 0.5})
    for (double ld : {0.0, 0.6, 1.0}) {
      const LightParams l = sun_light(r, ld, dir);
      const coray::SunDiskFrame f = coray::sun_disk_frame(l);
      const coray::AreaLightSampler<W> sampler(l, coray::Vec3P<W>::splat(0.0f), vmask<W>(true));
      const uint32_t n = 1u << 18;  // correlated multi-jittered, as the renderer stratifies
      const double ts[] = {0.25, 0.5, 0.75, 0.9, 0.99};
      double within[5] = {}, total = 0.0, quadrant[4] = {};
      for (uint32_t i = 0; i < n; i += W) {
          alignas(64) float u[W], v[W];
          for (int k = 0; k < W; ++k) coray::cmj_sample(i + uint32_t(k), n, 4242u, u[k], v[k]);
          const coray::LightSample<W> s = sampler.sample(V::loadu(u), V::loadu(v));
          for (int k = 0; k < W; ++k) {
            const double wi[3] = {s.wi.x[k], s.wi.y[k], s.wi.z[k]};
            const double x = dot3(wi, f.t1), y = dot3(wi, f.t2);
            const double sin_g = std::hypot(x, y) / std::sin(r);
            // The profile integrates with the projected solid angle (cos(gamma)).
            const double wgt = double(s.scale[k]) * dot3(wi, f.axis);
            total += wgt;
            for (int t = 0; t < 5; ++t) within[t] += sin_g < ts[t] ? wgt : 0.0;
            quadrant[(x >= 0.0 ? 0 : 1) + (y >= 0.0 ? 0 : 2)] += wgt;
          }
      }
      for (int t = 0; t < 5; ++t) {
        const double x = ts[t];
        const double want = ((1.0 - ld) * x * x + ld * (2.0 / 3.0) * (1.0 - std::pow(1.0 - x * x, 1.5))) / (1.0 - ld / 3.0);
        if (!(std::fabs(within[t] / total - want) <= 2e-4))
          fail_msg(CORAY_TEST_ISA " r %.4g u %.1f: fraction within sin(gamma)/sin(r) < %.2f is %.6f, closed form %.6f",
                   r, ld, x, within[t] / total, want);
      }
      for (int q = 0; q < 4; ++q)
        if (!(std::fabs(quadrant[q] / total - 0.25) <= 2e-4))
          fail_msg(CORAY_TEST_ISA " r %.4g u %.1f: quadrant %d holds %.6f", r, ld, q, quadrant[q] / total);
    }
}

// E on a receiver of unit normal n from `count` samples of `pattern`, and the visible
// part behind a great circle of normal `edge` (edge . wi > 0 visible; null: none).
inline double estimate_e(const LightParams& l, const double n[3], uint32_t count, uint32_t pattern,
                         const double* edge = nullptr) {
  double e = 0.0;
  for_each_sample(l, count, pattern, [&](const double wi[3], double scale, bool on) {
    if (!on) return;
    const double c = n[0] * wi[0] + n[1] * wi[1] + n[2] * wi[2];
    if (c <= 0.0) return;
    if (edge && !(edge[0] * wi[0] + edge[1] * wi[1] + edge[2] * wi[2] > 0.0)) return;
    e += scale * c;
  });
  return e;
}

struct ErrorStats {
  double bias, rms;  // relative to the reference
};

inline ErrorStats pattern_errors(const LightParams& l, const double n[3], uint32_t count, double reference,
                                 double scale_of_error, const double* edge = nullptr, int patterns = 64) {
  double sum = 0.0, sq = 0.0;
  for (int p = 0; p < patterns; ++p) {
    const double e = estimate_e(l, n, count, coray::hash32(uint32_t(p) * 7919u + 5u), edge);
    sum += e - reference;
    sq += (e - reference) * (e - reference);
  }
  return {sum / patterns / scale_of_error, std::sqrt(sq / patterns) / scale_of_error};
}

// Stated bound of the RMS error of E at 16 samples, relative: the variation of
// cos(theta) across the disk (about r tan(theta) + r^2 for one sample), which 16 stratified
// samples divide by at least 16^1.25 = 32; with limb darkening the profile's, whose
// relative spread over the uniform disk is u 0.236 / (1 - u / 3) for one sample (0.18
// for u = 0.6) and which falls as N^-0.85 (its square root at the rim is not smooth):
// 0.05 u at 16 samples.
inline double unoccluded_rms_bound(double r, double theta, double ld) {
  return (r * std::tan(theta) + r * r) / 32.0 + 0.05 * ld + 1e-6;
}

inline void test_unoccluded_plane(void**) {
  const float dir[3] = {0.0f, 0.0f, -1.0f};  // from the zenith; receivers tilted about x
  std::printf("[%s] unoccluded plane, 16 samples x 64 patterns: relative bias / RMS of E against I cos(theta)\n",
              CORAY_TEST_ISA);
  for (double r : {kSunRadius, 5.0 * kPi / 180.0, 30.0 * kPi / 180.0})
    for (double ld : {0.0, 0.6, 1.0})
      for (double theta_deg : {0.0, 40.0, 80.0}) {
        const double theta = theta_deg * kPi / 180.0;
        if (theta + r >= kPi / 2.0) continue;  // part of the disk below the receiver's horizon
        const LightParams l = sun_light(r, ld, dir, 1000.0f);
        const double n[3] = {0.0, std::sin(theta), std::cos(theta)};
        const double want = 1000.0 * std::cos(theta);
        const ErrorStats e = pattern_errors(l, n, 16, want, want);
        const double bound = unoccluded_rms_bound(r, theta, ld);
        std::printf("  r %7.4f deg u %.1f theta %4.0f: bias %+.2e rms %.2e (bound %.2e)\n", r * 180.0 / kPi, ld,
                    theta_deg, e.bias, e.rms, bound);
        if (!(std::fabs(e.bias) <= 4.0 * e.rms / 8.0 + 2e-6) || !(e.rms <= bound))
          fail_msg(CORAY_TEST_ISA " r %.4g u %.1f theta %.0f: bias %.3g rms %.3g (bound %.3g)", r, ld, theta_deg,
                   e.bias, e.rms, bound);
      }
}

// The visible fraction of the disk of a receiver facing it, a chord at t (disk radii
// from the centre, t > 0: the centre visible): the uniform disk's circular segment,
// and the limb-darkened profile integrated numerically over strips of the disk
// (each strip's integral of 1 - u + u sqrt(1 - x^2 - y^2) over y is
// 2 (1 - u) sqrt(1 - x^2) + u (pi / 2)(1 - x^2)), Simpson's rule on 20000 intervals.
inline double segment_fraction(double t) {
  t = std::clamp(t, -1.0, 1.0);
  return 0.5 + (t * std::sqrt(1.0 - t * t) + std::asin(t)) / kPi;
}

inline double limb_fraction(double t, double ld) {
  t = std::clamp(t, -1.0, 1.0);
  auto strip = [ld](double x) {
    const double a = std::max(1.0 - x * x, 0.0);
    return 2.0 * (1.0 - ld) * std::sqrt(a) + ld * (kPi / 2.0) * a;
  };
  const int n = 20000;
  const double lo = -t, hi = 1.0, h = (hi - lo) / n;
  double s = strip(lo) + strip(hi);
  for (int i = 1; i < n; ++i) s += strip(lo + i * h) * (i % 2 ? 4.0 : 2.0);
  return s * h / 3.0 / (kPi * (1.0 - ld / 3.0));
}

inline void test_straight_edge(void**) {
  // The disk at the zenith; the edge's great circle contains the direction e2 = (sin
  // psi, cos psi, 0) (an edge at an arbitrary angle to the sampler's frame) and lies
  // at angular distance beta from the centre: its normal a sin(beta) + e cos(beta),
  // e = (cos psi, -sin psi, 0).
  const float dir[3] = {0.0f, 0.0f, -1.0f};
  const double psi = 0.37;
  const double n[3] = {0.0, 0.0, 1.0};  // the receiver faces the disk
  std::printf("[%s] straight edge, receiver facing the disk: visible fraction (1024 samples x 64 patterns)\n",
              CORAY_TEST_ISA);
  double worst = 0.0;
  for (double ld : {0.0, 0.6}) {
    const LightParams l = sun_light(kSunRadius, ld, dir, 1000.0f);
    for (double t : {-1.05, -1.0, -0.9, -0.5, -0.2, 0.0, 0.3, 0.7, 0.95, 1.0, 1.05}) {
      const double beta = std::atan(t * std::tan(kSunRadius));
      const double edge[3] = {std::cos(beta) * std::cos(psi), -std::cos(beta) * std::sin(psi), std::sin(beta)};
      const double want = ld == 0.0 ? segment_fraction(t) : limb_fraction(t, ld);
      // The receiver's cos(gamma) >= cos(r) and the tangent-plane model: 2 r^2.
      const double model = 2.0 * kSunRadius * kSunRadius;
      const ErrorStats e = pattern_errors(l, n, 1024, 1000.0 * want, 1000.0, edge);
      std::printf("  u %.1f t %+5.2f: fraction %.6f, error mean %+.2e rms %.2e\n", ld, t, want, e.bias, e.rms);
      worst = std::max(worst, e.rms);
      if (std::fabs(t) > 1.0) {
        // Outside the penumbra: exactly dark, or every sample (up to the cos(gamma) and
        // rounding, below 1.2e-5, and the limb's profile noise, as unoccluded_rms_bound's
        // at 1024 samples).
        if (!(e.rms <= (t < 0.0 ? 0.0 : model + 0.05 * ld * std::pow(16.0 / 1024.0, 0.85))))
          fail_msg(CORAY_TEST_ISA " u %.1f t %.2f (outside the penumbra): error %.3g", ld, t, e.rms);
        continue;
      }
      // The RMS bound: 0.6 N^-0.75 (a step across the stratified cells; measured
      // 2.1e-3 at most, at t = -0.5, against 3.3e-3).
      if (!(std::fabs(e.bias) <= 4.0 * e.rms / 8.0 + model) || !(e.rms <= 0.6 * std::pow(1024.0, -0.75)))
        fail_msg(CORAY_TEST_ISA " u %.1f t %.2f: mean error %.3g, rms %.3g (fraction %.6f)", ld, t, e.bias, e.rms,
                 want);
    }
  }
  // The rate: from 64 to 4096 samples the RMS at the centre falls as N^-0.75 or faster
  // (a step across stratified cells: N^-0.75 in 2-D).
  const LightParams l = sun_light(kSunRadius, 0.0, dir, 1000.0f);
  const double edge[3] = {std::cos(psi), -std::sin(psi), 0.0};
  const double r64 = pattern_errors(l, n, 64, 500.0, 1000.0, edge).rms;
  const double r4096 = pattern_errors(l, n, 4096, 500.0, 1000.0, edge).rms;
  const double slope = std::log(r4096 / r64) / std::log(64.0);
  std::printf("  rms at the centre: %.3g at 64 samples, %.3g at 4096: slope %.2f\n", r64, r4096, slope);
  if (!(slope <= -0.7)) fail_msg(CORAY_TEST_ISA " straight edge: the error falls as N^%.2f", slope);
}

inline int run_all() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_matches_reference), cmocka_unit_test(test_radial_distribution),
                                     cmocka_unit_test(test_unoccluded_plane), cmocka_unit_test(test_straight_edge)};
  return cmocka_run_group_tests_name("sun_disk_sampling_" CORAY_TEST_ISA, tests, nullptr, nullptr);
}

}  // namespace sun_disk_sampling_test
