// light/area_light_sampling.h for every width W of the translation unit (included by
// area_light_sampling_test_<isa>.cpp with CORAY_TEST_ISA set):
//
//   matches_reference  lane by lane against the double-precision reference
//                      (area_light_sampling_reference.h): the same choice of sampler
//                      (away from its threshold), the same mask, the sample point within
//                      5e-4 of the light's size (area samplers, segment) or of the map's
//                      (u, v) (rectangle, disk: the float point is the double map's for
//                      (u, v) +- 5e-4) and the weight within a relative 2e-4 (of the
//                      largest weight for the disk); every lane's values finite, for points near and
//                      far, on the light's plane, behind it, at its corner, on a
//                      segment's line, 1e-7 above a light.
//   near_field         the estimate of E (sum of scale * cos * 1) against the closed
//                      forms of light/area_light_reference.h, for a receiving plane at
//                      1 mm, 1 cm and 10 cm from each light type, facing it and at a
//                      grazing 85 degrees, points below the centre, an edge and outside;
//                      a point in a light's own plane. The largest single-sample weight
//                      stays within its stated bound (2 pi L / N for rectangle and disk,
//                      pi I / (length d N) for the segment), where area sampling's goes
//                      as 1 / r^2; the error falls at least as N^-0.75 from 4 to 256
//                      samples (stratified sampling of a smooth integrand: N^-1).
#pragma once

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "area_light_sampling_reference.h"
#include "isa_unit_widths.h"
#include "light/area_light_reference.h"
#include "light/area_light_sampling.h"
#include "math/sampling.h"
// after the C++ headers: cmocka defines macros (fail, ...) that clash with <ios>
#include "test_util.h"

#ifndef CORAY_TEST_ISA
#error "define CORAY_TEST_ISA before including area_light_sampling_cases.h"
#endif

namespace area_light_sampling_test {

using coray::LightParams;
using coray::LightType;
using coray::vfloat;
using coray::vmask;
using area_sampling_ref::D3;

inline area_sampling_ref::Thresholds thresholds() {
  using namespace coray::area_light_detail;
  return {kMinSolidAngle, kDiskNearField, kMinSubtendedAngle, kRightAngleCos};
}

// The lights: sizes about 1 m, oriented off the axes.
inline LightParams rectangle_light(bool sheared = false) {
  LightParams l = coray::default_light(LightType::kRectangle);
  l.intensity = 250.0f;
  const float c = std::cos(0.3f), s = std::sin(0.3f);
  l.position[0] = -0.4f, l.position[1] = 0.2f, l.position[2] = 1.0f;
  l.edge_u[0] = 1.0f * c, l.edge_u[1] = 1.0f * s, l.edge_u[2] = 0.0f;
  l.edge_v[0] = 0.6f * s, l.edge_v[1] = -0.6f * c, l.edge_v[2] = 0.0f;  // u x v = -z: faces down
  if (sheared) l.edge_v[0] += 0.2f;
  coray::finalize_light(l);
  return l;
}

inline LightParams disk_light() {
  LightParams l = coray::default_light(LightType::kDisk);
  l.intensity = 250.0f;
  l.position[0] = 0.1f, l.position[1] = -0.2f, l.position[2] = 1.0f;
  l.direction[0] = 0.0f, l.direction[1] = 0.0f, l.direction[2] = -1.0f;
  l.radius = 0.5f;
  coray::finalize_light(l);
  return l;
}

inline LightParams tilted_disk_light() {
  LightParams l = disk_light();
  l.direction[0] = 0.3f, l.direction[1] = -0.4f, l.direction[2] = -0.8f;
  coray::finalize_light(l);
  return l;
}

inline LightParams linear_light() {
  LightParams l = coray::default_light(LightType::kLinear);
  l.intensity = 250.0f;
  l.position[0] = -0.6f, l.position[1] = 0.1f, l.position[2] = 1.0f;
  l.edge_u[0] = 1.2f, l.edge_u[1] = 0.1f, l.edge_u[2] = 0.0f;
  coray::finalize_light(l);
  return l;
}

inline double light_size(const LightParams& l) {
  if (l.type == LightType::kDisk) return 2.0 * l.radius;
  const D3 u = area_sampling_ref::d3(l.edge_u), v = area_sampling_ref::d3(l.edge_v);
  return l.type == LightType::kLinear ? area_sampling_ref::len(u) : area_sampling_ref::len(area_sampling_ref::add(u, v));
}

// A point on the light (its centre) and the emitting side's normal (linear: any
// perpendicular to it).
inline void light_centre(const LightParams& l, D3& c, D3& n) {
  using namespace area_sampling_ref;
  const D3 o = d3(l.position), u = d3(l.edge_u), v = d3(l.edge_v);
  if (l.type == LightType::kDisk) c = o, n = d3(l.direction);
  else if (l.type == LightType::kLinear) c = add(o, mul(u, 0.5)), n = unit(cross(u, {0.0, 0.0, 1.0}));
  else c = add(o, mul(add(u, v), 0.5)), n = unit(cross(u, v));
}

// The stated bound of one sample's weight times count (near-field samplers).
inline double weight_bound(const LightParams& l, const D3& x) {
  using namespace area_sampling_ref;
  if (l.type == LightType::kLinear) {
    const D3 u = d3(l.edge_u), t = unit(u), d = sub(d3(l.position), x);
    const D3 foot = sub(d, mul(t, dot(d, t)));
    return kPi * l.intensity / (len(u) * len(foot));
  }
  const double area = l.type == LightType::kDisk ? kPi * double(l.radius) * l.radius : len(cross(d3(l.edge_u), d3(l.edge_v)));
  return 2.0 * kPi * l.intensity / area;
}

struct Stats {
  double worst_point = 0.0, worst_scale = 0.0;
  uint64_t lanes = 0, near_lanes = 0, compared = 0;
};

// One packet: W points (one per lane), one (su, sv) per lane.
template <int W>
void check_packet(const LightParams& light, const D3* pts, const double* su, const double* sv, Stats& st) {
  using V = vfloat<W>;
  alignas(64) float px[W], py[W], pz[W], u[W], v[W];
  for (int i = 0; i < W; ++i)
    px[i] = float(pts[i][0]), py[i] = float(pts[i][1]), pz[i] = float(pts[i][2]), u[i] = float(su[i]),
    v[i] = float(sv[i]);
  const coray::Vec3P<W> p(V::loadu(px), V::loadu(py), V::loadu(pz));
  const coray::AreaLightSampler<W> sampler(light, p, vmask<W>(true));
  const coray::LightSample<W> s = sampler.sample(V::loadu(u), V::loadu(v));
  alignas(64) float wx[W], wy[W], wz[W], dist[W], scale[W];
  storeu(wx, s.wi.x), storeu(wy, s.wi.y), storeu(wz, s.wi.z), storeu(dist, s.distance), storeu(scale, s.scale);
  const uint32_t mask = movemask(s.mask), near = movemask(sampler.solid_angle_lanes());
  const double size = light_size(light);
  for (int i = 0; i < W; ++i) {
    ++st.lanes;
    const bool on = (mask >> i) & 1u, is_near = (near >> i) & 1u;
    if (!std::isfinite(wx[i]) || !std::isfinite(wy[i]) || !std::isfinite(wz[i]) || !std::isfinite(dist[i]) ||
        !std::isfinite(scale[i]) || scale[i] < 0.0f)
      fail_msg(CORAY_TEST_ISA " W=%d %s lane %d at (%.9g, %.9g, %.9g): wi (%g, %g, %g) distance %g scale %g", W,
               coray::light_type_name(light.type), i, px[i], py[i], pz[i], wx[i], wy[i], wz[i], dist[i], scale[i]);
    if (!on && scale[i] != 0.0f) fail_msg(CORAY_TEST_ISA " W=%d masked lane %d has scale %g", W, i, scale[i]);
    // The reference from the float point (the kernel sees the rounded one).
    const D3 pf = {px[i], py[i], pz[i]};
    const area_sampling_ref::Sample choose = area_sampling_ref::area_sample(light, pf, u[i], v[i], thresholds());
    D3 lc, ln;
    light_centre(light, lc, ln);
    const double plane_distance = std::fabs(area_sampling_ref::dot(area_sampling_ref::sub(pf, lc), ln));
    // Near the threshold, or within rounding of the light's plane (lit or not).
    const bool borderline = std::fabs(choose.criterion - 1.0) < 0.02 ||
                            (light.type != LightType::kLinear && plane_distance < 1e-6 * light_size(light));
    if (!borderline && choose.valid && is_near != choose.near_field)
      fail_msg(CORAY_TEST_ISA " W=%d %s lane %d at (%.9g, %.9g, %.9g): near-field choice %d, reference %d (%.6g)", W,
               coray::light_type_name(light.type), i, px[i], py[i], pz[i], int(is_near), int(choose.near_field),
               choose.criterion);
    const area_sampling_ref::Sample ref =
        area_sampling_ref::area_sample(light, pf, u[i], v[i], thresholds(), is_near ? 2 : 1);
    st.near_lanes += is_near;
    // Validity: the same, except for points within rounding of the light's plane or
    // at a sample that ends on the point.
    const double r = area_sampling_ref::len(ref.to_light);
    if (on != ref.valid) {
      D3 c, n;
      light_centre(light, c, n);
      const double plane = std::fabs(area_sampling_ref::dot(area_sampling_ref::sub(pf, c), n));
      if (plane > 1e-5 * size && r > 1e-5 * size && ref.scale > 1e-6 * light.intensity / light.samples)
        fail_msg(CORAY_TEST_ISA " W=%d %s lane %d at (%.9g, %.9g, %.9g) (u %.9g v %.9g): mask %d, reference %d", W,
                 coray::light_type_name(light.type), i, px[i], py[i], pz[i], u[i], v[i], int(on), int(ref.valid));
      continue;
    }
    if (!on) continue;
    ++st.compared;
    const D3 got = {double(wx[i]) * dist[i], double(wy[i]) * dist[i], double(wz[i]) * dist[i]};
    // The near-field maps of the rectangle and disk are compared in their own (u, v):
    // the float point is the double map's for (u, v) +- du (the float angles' absolute
    // error moves points by a large distance where a small solid angle spans much of
    // the light, at low elevation or at a disk's tangent, without a change in the
    // estimate). The others by position.
    // Weights are compared relative to the largest one (tiny weights at the ends of
    // the disk's window have no relative precision and no effect).
    const double bound = light.type == LightType::kLinear ? ref.scale : weight_bound(light, pf) / light.samples;
    const double dscale = std::fabs(scale[i] - ref.scale) / std::max(ref.scale, 1e-3 * bound);
    double dpos;
    if (ref.has_inverse || ref.has_disk_inverse) {
      double gu, gv;
      ref.inverse(got, gu, gv);
      double du = std::fabs(gu - u[i]);
      if (ref.has_disk_inverse) du = std::min(du, 1.0 - du);  // the full circle's u wraps round
      // At the foot of a disk's point (rho = 0, v = 0) the azimuth has no meaning.
      if (ref.has_disk_inverse && std::hypot(area_sampling_ref::dot(got, ref.ex), area_sampling_ref::dot(got, ref.ey)) <
                                      1e-6 * light.radius)
        du = 0.0;
      dpos = std::max(du, std::fabs(gv - v[i]));
    } else {
      dpos = area_sampling_ref::len(area_sampling_ref::sub(got, ref.to_light)) / (size + r);
    }
    // Within 1e-5 of the light's size from its plane float resolves less (stated in
    // area_light_sampling.h).
    D3 c, n;
    light_centre(light, c, n);
    const double height = std::fabs(area_sampling_ref::dot(area_sampling_ref::sub(pf, c), n));
    // Positions are not compared within 1e-5 of the light's size from its plane (float
    // resolves less there, stated in area_light_sampling.h), nor for samples of
    // negligible weight (the disk's window ends, where its chord is a tangent and the
    // inverse map is ill-conditioned).
    const bool close = height < 1e-5 * size || ref.scale < 1e-3 * bound;
    // Nor weights of samples within 1e-5 of the size from the point (1 / r^2 of a
    // rounded r).
    const double tol_pos = close ? INFINITY : 5e-4;
    const double tol_scale = r < 1e-5 * size ? INFINITY : height < 1e-5 * size ? 1e-2 : 2e-4;
    if (tol_pos < INFINITY && dpos > st.worst_point) st.worst_point = dpos;
    if (tol_scale < INFINITY && dscale > st.worst_scale) st.worst_scale = dscale;
    if (!(dpos <= tol_pos) || !(dscale <= tol_scale))
      fail_msg(CORAY_TEST_ISA " W=%d %s (%s) lane %d at (%.9g, %.9g, %.9g) (u %.9g v %.9g): point off by %.3g "
               "(%s), scale %.9g against %.9g (rel %.3g)",
               W, coray::light_type_name(light.type), is_near ? "near field" : "area", i, px[i], py[i], pz[i], u[i],
               v[i], dpos, ref.has_inverse ? "in u, v" : "of the size", scale[i], ref.scale, dscale);
  }
}

// Points around a light at every scale of distance, and the hard ones.
inline std::vector<D3> probe_points(const LightParams& light, std::mt19937& rng) {
  using namespace area_sampling_ref;
  D3 c, n;
  light_centre(light, c, n);
  std::vector<D3> pts;
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const double size = light_size(light);
  for (double scale : {1e-7, 1e-5, 1e-3, 1e-2, 0.1, 0.5, 1.0, 3.0, 10.0, 100.0, 1000.0})
    for (int k = 0; k < 48; ++k) {
      // Below the light (the lit side), spread over twice its size sideways.
      const D3 side = {U(rng) * size, U(rng) * size, U(rng) * size};
      const D3 lateral = sub(side, mul(n, dot(side, n)));
      const double h = scale * size * (0.05 + std::fabs(U(rng)));
      pts.push_back(add(add(c, lateral), mul(n, h)));
    }
  // Hard ones: the light's plane, behind it, its corner or end, its centre from 1e-7,
  // a segment's line beyond its end.
  const D3 o = d3(light.position), u = d3(light.edge_u);
  pts.push_back(c);
  pts.push_back(o);
  pts.push_back(add(c, mul(n, -0.01)));
  pts.push_back(add(c, mul(n, 1e-7)));
  pts.push_back(add(o, mul(n, 1e-7)));
  pts.push_back(add(c, {0.3 * size * n[1], -0.3 * size * n[0], 0.0}));
  if (light.type == LightType::kLinear) {
    pts.push_back(add(o, mul(u, -0.5)));
    pts.push_back(add(o, mul(u, 1.5)));
    pts.push_back(add(o, mul(u, 0.5)));
  } else {
    pts.push_back(add(c, mul(sub(c, o), 2.0)));  // in the plane, outside
  }
  pts.push_back(add(c, mul(n, 1e6)));
  return pts;
}

template <int W>
void check_width_matches(const LightParams& light, const char* what) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> U01(0.0, 0.99999994);
  std::vector<D3> pts = probe_points(light, rng);
  Stats st;
  for (int pass = 0; pass < 6; ++pass)
    for (std::size_t base = 0; base < pts.size(); base += W) {
      D3 lanes[W];
      double su[W], sv[W];
      for (int i = 0; i < W; ++i) {
        lanes[i] = pts[std::min(pts.size() - 1, base + std::size_t(i))];
        su[i] = U01(rng), sv[i] = U01(rng);
        if (pass == 0) su[i] = sv[i] = 0.0;  // the map's edges
        if (pass == 1) su[i] = sv[i] = 0.99999994;
      }
      check_packet<W>(light, lanes, su, sv, st);
    }
  if (W == coray::kNativeWidth || W == 1)
    std::printf("[%s] W=%d %s: %" PRIu64 " lanes (%" PRIu64 " near field), %" PRIu64
                " compared: worst point %.3g (of the size, or in u, v), worst scale rel %.3g\n",
                CORAY_TEST_ISA, W, what, st.lanes, st.near_lanes, st.compared, st.worst_point, st.worst_scale);
}

template <int W>
void check_width_all_lights() {
  check_width_matches<W>(rectangle_light(), "rectangle");
  check_width_matches<W>(rectangle_light(true), "parallelogram");
  check_width_matches<W>(disk_light(), "disk");
  check_width_matches<W>(tilted_disk_light(), "tilted disk");
  check_width_matches<W>(linear_light(), "linear");
}

inline void test_matches_reference(void**) {
  for_each_unit_width([]<int W>() { check_width_all_lights<W>(); });
}

// ---------------------------------------------------------------------------
// Near-field accuracy at the widest width: the estimate of E at a point from `count`
// correlated multi-jittered samples of pattern `pattern` (as the renderer makes them).
struct Estimate {
  double e = 0.0, max_weight = 0.0;  // max_weight: the largest scale * count
};

inline Estimate estimate(const LightParams& light, const D3& x, const D3& n, uint32_t count, uint32_t pattern) {
  constexpr int W = coray::kNativeWidth;
  using V = vfloat<W>;
  LightParams l = light;
  l.samples = count;
  const coray::Vec3P<W> p = coray::Vec3P<W>::splat(0.0f) + coray::Vec3P<W>(V(float(x[0])), V(float(x[1])), V(float(x[2])));
  const coray::AreaLightSampler<W> sampler(l, p, vmask<W>(true));
  Estimate out;
  for (uint32_t k = 0; k < count; ++k) {
    float u, v;
    coray::cmj_sample(k, count, pattern, u, v);
    const coray::LightSample<W> s = sampler.sample(V(u), V(v));
    if (!(movemask(s.mask) & 1u)) continue;
    const double cos_s = n[0] * s.wi.x[0] + n[1] * s.wi.y[0] + n[2] * s.wi.z[0];
    if (!std::isfinite(s.scale[0]) || !std::isfinite(cos_s)) fail_msg("non-finite sample");
    out.max_weight = std::max(out.max_weight, double(s.scale[0]) * count);
    if (cos_s > 0.0) out.e += double(s.scale[0]) * cos_s;
  }
  return out;
}

inline double reference_e(const LightParams& l, const D3& x, const D3& n) {
  using namespace area_sampling_ref;
  const D3 o = d3(l.position), u = d3(l.edge_u), v = d3(l.edge_v);
  if (l.type == LightType::kLinear)
    return coray::clipped_segment_illuminance(o, add(o, u), l.intensity / len(u), x, n);
  if (l.type == LightType::kDisk) {
    const std::vector<D3> poly = coray::disk_polygon(o, d3(l.direction), l.radius, 4096);
    return coray::clipped_polygon_illuminance(poly, x, n, l.intensity / (kPi * double(l.radius) * l.radius));
  }
  const D3 verts[4] = {o, add(o, u), add(add(o, u), v), add(o, v)};
  return coray::clipped_polygon_illuminance(verts, x, n, l.intensity / len(cross(u, v)));
}

struct NearCase {
  const char* light;
  const char* where;
  double distance;
  bool grazing;
  double e_ref;
  double bias, rms16, rms256, slope, max_weight, bound, area_max_weight, area_rms16;
};

inline void run_near_case(const LightParams& l, const char* where, const D3& x, const D3& n, double distance,
                          bool grazing, std::vector<NearCase>& out) {
  const double e_ref = reference_e(l, x, n);
  NearCase c{coray::light_type_name(l.type), where, distance, grazing, e_ref, 0, 0, 0, 0, 0, weight_bound(l, x), 0, 0};
  const uint32_t counts[] = {4, 16, 64, 256};
  double rms[4] = {};
  const int patterns = 48;
  double mean64 = 0.0;
  for (int ci = 0; ci < 4; ++ci) {
    double sq = 0.0;
    for (int pat = 0; pat < patterns; ++pat) {
      const Estimate e = estimate(l, x, n, counts[ci], coray::hash32(uint32_t(pat) * 977u + 13u));
      c.max_weight = std::max(c.max_weight, e.max_weight);
      sq += (e.e - e_ref) * (e.e - e_ref);
      if (counts[ci] == 64) mean64 += e.e / patterns;
    }
    rms[ci] = e_ref > 0.0 ? std::sqrt(sq / patterns) / e_ref : std::sqrt(sq / patterns);
  }
  // Area sampling, the estimator before, on the same patterns (for the table only).
  LightParams area = l;
  area.area_sampling = coray::AreaSampling::kArea;
  double area_sq = 0.0;
  for (int pat = 0; pat < patterns; ++pat) {
    const Estimate e = estimate(area, x, n, 16, coray::hash32(uint32_t(pat) * 977u + 13u));
    c.area_max_weight = std::max(c.area_max_weight, e.max_weight);
    area_sq += (e.e - e_ref) * (e.e - e_ref);
  }
  c.area_rms16 = e_ref > 0.0 ? std::sqrt(area_sq / patterns) / e_ref : std::sqrt(area_sq / patterns);
  c.bias = e_ref > 0.0 ? (mean64 - e_ref) / e_ref : mean64;
  c.rms16 = rms[1], c.rms256 = rms[3];
  c.slope = std::log(rms[3] / rms[0]) / std::log(256.0 / 4.0);
  out.push_back(c);
}

inline void test_near_field(void**) {
  using namespace area_sampling_ref;
  std::vector<NearCase> cases;
  const LightParams lights[] = {rectangle_light(), disk_light(), tilted_disk_light(), linear_light()};
  for (const LightParams& l : lights) {
    D3 c, ln;
    light_centre(l, c, ln);
    // An edge point of the light: for the linear one its end.
    const D3 o = d3(l.position), v = d3(l.edge_v);
    D3 edge;
    if (l.type == LightType::kLinear) edge = o;
    else if (l.type == LightType::kDisk) edge = add(o, mul(unit(cross(ln, {0.0, 1.0, 0.0})), l.radius));
    else edge = add(o, mul(v, 0.5));
    const D3 out_dir = unit(sub(edge, c));
    const D3 outside = add(edge, mul(out_dir, 0.05));
    for (double d : {1e-3, 1e-2, 1e-1}) {
      for (int g = 0; g < 2; ++g) {
        // Facing the light; grazing: tilted 85 degrees towards the light's centre.
        const double tilt = g ? 85.0 * kPi / 180.0 : 0.0;
        const D3 n = unit(sub(mul(ln, -std::cos(tilt)), mul(out_dir, std::sin(tilt))));
        const D3 centre_pt = add(c, mul(ln, d)), edge_pt = add(edge, mul(ln, d)), out_pt = add(outside, mul(ln, d));
        run_near_case(l, "centre", centre_pt, n, d, g, cases);
        run_near_case(l, "edge", edge_pt, n, d, g, cases);
        run_near_case(l, "outside", out_pt, n, d, g, cases);
      }
    }
  }
  int bad = 0;
  std::printf("[%s] near field, W=%d: relative error of E (48 patterns), largest sample weight * N over its bound\n",
              CORAY_TEST_ISA, coray::kNativeWidth);
  std::printf("  %-10s %-8s %7s %4s %12s %10s %10s %10s %7s %9s %12s %12s\n", "light", "point", "d (m)", "graz",
              "E (lux)", "bias@64", "rms@16", "rms@256", "slope", "w/bound", "area w/bound", "area rms@16");
  for (const NearCase& c : cases) {
    std::printf("  %-10s %-8s %7.0e %4d %12.6g %+10.2e %10.3g %10.3g %7.2f %9.3f %12.3g %12.3g\n", c.light, c.where,
                c.distance, int(c.grazing), c.e_ref, c.bias, c.rms16, c.rms256, c.slope, c.max_weight / c.bound,
                c.area_max_weight / c.bound, c.area_rms16);
    if (!(c.max_weight <= c.bound * (1.0 + 1e-4))) ++bad, std::printf("    ^ weight above its bound\n");
    if (c.e_ref == 0.0) {
      if (!(c.rms16 == 0.0 && c.rms256 == 0.0)) ++bad, std::printf("    ^ light where there is none\n");
      continue;
    }
    // Unbiased: the mean of 48 estimates of 64 samples within 4 standard errors
    // (rms@16 / 2 / sqrt(48), the N^-1 rate) plus float rounding.
    if (!(std::fabs(c.bias) <= 4.0 * c.rms16 / std::sqrt(48.0) / 2.0 + 3e-4)) ++bad, std::printf("    ^ biased\n");
    // The rate: N^-0.75 at least where the integrand is smooth (stratification gives
    // N^-1); N^-0.5 where the receiver's tangent plane cuts the light (grazing) or the
    // disk's rim passes overhead (its edge point): discontinuities across the strata.
    const bool hard = c.grazing || (std::string(c.light) == "disk" && std::string(c.where) == "edge");
    if (!(c.slope <= (hard ? -0.5 : -0.75) || c.rms256 < 1e-5)) ++bad, std::printf("    ^ error falls too slowly\n");
    if (!hard && !(c.rms16 <= 0.1)) ++bad, std::printf("    ^ error at 16 samples above 10%%\n");
  }
  assert_int_equal(bad, 0);
}

// A point in a light's own plane (outside it) gets exactly 0 (one-sided emitters); a
// point on a segment's line beyond its end gets the closed form (area sampling there).
inline void test_in_the_lights_plane(void**) {
  using namespace area_sampling_ref;
  for (const LightParams& l : {rectangle_light(), disk_light(), tilted_disk_light()}) {
    D3 c, n;
    light_centre(l, c, n);
    const D3 o = d3(l.position);
    const D3 x = add(c, mul(sub(o, c), 1.5));  // in the plane, beyond the corner / edge
    for (const D3& rn : {mul(n, 1.0), mul(n, -1.0), unit(sub(c, x))}) {
      const Estimate e = estimate(l, x, rn, 16, 7u);
      if (e.e != 0.0) fail_msg("%s: a point in its plane got %g lux", coray::light_type_name(l.type), e.e);
    }
  }
  const LightParams l = linear_light();
  const D3 o = d3(l.position), u = d3(l.edge_u);
  const D3 x = add(o, mul(u, -0.25));
  const D3 n = unit(u);
  const double want = reference_e(l, x, n);
  const Estimate e = estimate(l, x, n, 256, 7u);
  if (!(std::fabs(e.e - want) <= 2e-3 * want))
    fail_msg("linear, on its line: %.9g lux, closed form %.9g", e.e, want);
}

inline int run_all() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_matches_reference), cmocka_unit_test(test_near_field),
                                     cmocka_unit_test(test_in_the_lights_plane)};
  return cmocka_run_group_tests_name("area_light_sampling_" CORAY_TEST_ISA, tests, nullptr, nullptr);
}

}  // namespace area_light_sampling_test
