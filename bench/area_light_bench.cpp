// area_light_bench: run time against error of the area lights' stratified estimates,
// for samples = 1, 2, 4, ..., 256 points per shading point, each with the renderer's
// sampling ("solid_angle": solid angle near the light, area far away,
// light/area_light_sampling.h) and with area sampling everywhere ("area", the
// estimator before solid-angle sampling), measured in the same run.
//
// Scenes: a Lambertian plane z = 0 (reflectance rho) under one area light at height
// 1 facing it, seen from straight above; every pixel sees the plane, so its exact
// luminance is L = rho * E / pi with E in closed form (light/area_light_reference.h):
//   rectangle  Lambert's polygon formula;
//   disk       the disk parallel to the plane, at any offset from its axis;
//   linear     the finite segment of isotropic elements.
// Each also with an opaque square between light and plane ("+ occluder": soft
// shadows, penumbra and umbra), again against an exact reference: the rectangle
// minus the occluder's shadow outline on the light (a rectangle: Lambert's formula
// twice), the segment minus its hidden part (an interval), the disk minus the
// outline by the azimuth integral of the closed radial form (4096 azimuths; the
// integral is checked against the closed forms at start-up). Pixels that see the
// occluder are left out. Near-field rows: each light alone at height 0.1, 0.01 and
// 0.001 above the plane (the same closed forms).
//
// Time to error (--time-to-error, also in the full run): the lights alone at height 1
// and 0.1, for light samples N = 1, 4, 16, 64 and pixel samples spp = 1, 4, 16, 64
// (the renderer stratifies a pixel's spp * N light points together): the render time
// and error of each, and per N the least time of those renders that reach a relative
// RMSE of 1% and 0.5%, for choosing the default LightParams::samples.
//
// Per case and sample count: the render time on one thread with the widest kernel
// the CPU runs (the thread's CPU time, best of the repeats: bench_util.h), and
// against the reference image the RMSE (cd/m^2 and relative to the mean reference
// luminance), the largest relative pixel error (pixels above 1% of the brightest reference pixel) and the mean signed
// relative error over the image; and, from a second render with another seed, the
// RMSE split into noise (what changes with the sampling pattern) and per-pixel bias
// (what does not: an unbiased estimate has none).
// Writes DIR/area_light_error.csv and DIR/area_light_time_to_error.csv;
// bench/plot_area_light.py plots them.
//
//   area_light_bench [--quick] [--out DIR] [--repeat N] [--size N] [--no-occluder]
//                    [--time-to-error]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench_util.h"
#include "light/area_light_reference.h"

using namespace coray;
using namespace coray_bench;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr float kRho = 0.5f;
constexpr float kLightHeight = 1.0f;
constexpr float kIntensity = 300.0f;  // cd (rectangle, disk: along the normal; linear: the whole segment)
// The occluder: the square |x|, |y| <= kOccluderHalf at height kOccluderZ. Its
// shadow outline seen from a plane point is a square of half-size
// kOccluderHalf * kLightHeight / kOccluderZ on the light's plane, which covers the
// whole rectangle and disk from points near the centre (umbra) and parts elsewhere.
constexpr float kOccluderHalf = 0.25f;
constexpr float kOccluderZ = 0.5f;

// Rectangle: x in [-0.3, 0.5], y in [-0.2, 0.3] (off centre, so that a swapped axis shows).
constexpr double kRectX0 = -0.3, kRectX1 = 0.5, kRectY0 = -0.2, kRectY1 = 0.3;
constexpr double kDiskX = 0.05, kDiskY = -0.05, kDiskR = 0.4;
constexpr double kLineX0 = -0.5, kLineX1 = 0.7, kLineY = 0.05;

enum class Shape { kRectangle, kDisk, kLinear };

struct Case {
  const char* name;
  Shape shape;
  bool occluder;
  double height = kLightHeight;  // of the light above the plane
};

LightParams make_light(Shape shape, uint32_t samples, double height, AreaSampling sampling) {
  LightParams l;
  l.intensity = kIntensity;
  l.samples = samples;
  l.area_sampling = sampling;
  const float h = float(height);
  switch (shape) {
    case Shape::kRectangle:
      // Corner (x0, y1), edges +x and -y: edge_u x edge_v = -z, facing the plane.
      l.type = LightType::kRectangle;
      l.position[0] = float(kRectX0), l.position[1] = float(kRectY1), l.position[2] = h;
      l.edge_u[0] = float(kRectX1 - kRectX0), l.edge_u[1] = 0.0f, l.edge_u[2] = 0.0f;
      l.edge_v[0] = 0.0f, l.edge_v[1] = float(kRectY0 - kRectY1), l.edge_v[2] = 0.0f;
      break;
    case Shape::kDisk:
      l.type = LightType::kDisk;
      l.position[0] = float(kDiskX), l.position[1] = float(kDiskY), l.position[2] = h;
      l.direction[0] = 0.0f, l.direction[1] = 0.0f, l.direction[2] = -1.0f;
      l.radius = float(kDiskR);
      break;
    case Shape::kLinear:
      l.type = LightType::kLinear;
      l.position[0] = float(kLineX0), l.position[1] = float(kLineY), l.position[2] = h;
      l.edge_u[0] = float(kLineX1 - kLineX0), l.edge_u[1] = 0.0f, l.edge_u[2] = 0.0f;
      break;
  }
  return l;
}

// 1D interval [a0, a1] minus [b0, b1], as up to two intervals.
void subtract_interval(double a0, double a1, double b0, double b1, RadialIntervals& out) {
  if (b1 <= a0 || b0 >= a1 || b1 <= b0) {
    out.add(a0, a1);
    return;
  }
  out.add(a0, std::min(a1, b0));
  out.add(std::max(a0, b1), a1);
}

// Where the ray f + rho (ux, uy), rho >= 0, is inside the axis-aligned rectangle.
bool ray_in_rect(double fx, double fy, double ux, double uy, double x0, double y0, double x1, double y1, double& lo,
                 double& hi) {
  lo = 0.0, hi = 1e300;
  const double f[2] = {fx, fy}, u[2] = {ux, uy}, mn[2] = {x0, y0}, mx[2] = {x1, y1};
  for (int k = 0; k < 2; ++k) {
    if (std::fabs(u[k]) < 1e-300) {
      if (f[k] < mn[k] || f[k] > mx[k]) return false;
      continue;
    }
    double t0 = (mn[k] - f[k]) / u[k], t1 = (mx[k] - f[k]) / u[k];
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0), hi = std::min(hi, t1);
  }
  return hi > lo;
}

// Where the ray f + rho u is inside the disk (centre c, radius R).
bool ray_in_disk(double fx, double fy, double ux, double uy, double cx, double cy, double R, double& lo, double& hi) {
  const double ox = fx - cx, oy = fy - cy;
  const double b = ux * ox + uy * oy, c = ox * ox + oy * oy - R * R;
  const double disc = b * b - c;
  if (disc <= 0.0) return false;
  const double s = std::sqrt(disc);
  lo = std::max(0.0, -b - s), hi = -b + s;
  return hi > lo;
}

// The occluder's shadow outline on the light's plane seen from the plane point p
// (z = 0): the occluder square scaled about p by kLightHeight / kOccluderZ.
void occluder_outline(const double p[2], double& x0, double& y0, double& x1, double& y1) {
  const double s = double(kLightHeight) / double(kOccluderZ), a = kOccluderHalf;
  x0 = p[0] + s * (-a - p[0]), x1 = p[0] + s * (a - p[0]);
  y0 = p[1] + s * (-a - p[1]), y1 = p[1] + s * (a - p[1]);
}

// The azimuth window of the disk seen from the foot p (full circle when p is under it).
void disk_window(const double p[2], double& centre, double& half_width) {
  const double dx = kDiskX - p[0], dy = kDiskY - p[1], dist = std::hypot(dx, dy);
  centre = std::atan2(dy, dx);
  half_width = dist > kDiskR ? std::asin(kDiskR / dist) : kPi;
}

double rect_luminance() { return kIntensity / ((kRectX1 - kRectX0) * (kRectY1 - kRectY0)); }
double disk_luminance() { return kIntensity / (kPi * kDiskR * kDiskR); }

double rect_polygon_E(double x0, double y0, double x1, double y1, const RefVec3& x, double h = kLightHeight) {
  const RefVec3 verts[4] = {{x0, y0, h}, {x1, y0, h}, {x1, y1, h}, {x0, y1, h}};
  return polygon_illuminance(verts, x, {0.0, 0.0, 1.0}, rect_luminance());
}

// Exact illuminance (lux) at the plane point p = (x, y, 0) with normal +z.
double reference_E(const Case& c, const double p[2]) {
  const RefVec3 x = {p[0], p[1], 0.0}, n = {0.0, 0.0, 1.0};
  const double h = c.height;  // the occluder cases are at kLightHeight
  double ox0 = 0, oy0 = 0, ox1 = 0, oy1 = 0;
  if (c.occluder) occluder_outline(p, ox0, oy0, ox1, oy1);
  switch (c.shape) {
    case Shape::kRectangle: {
      double E = rect_polygon_E(kRectX0, kRectY0, kRectX1, kRectY1, x, h);
      if (c.occluder) {
        // Lambert's formula is additive over areas: subtract the hidden part.
        const double ix0 = std::max(kRectX0, ox0), ix1 = std::min(kRectX1, ox1);
        const double iy0 = std::max(kRectY0, oy0), iy1 = std::min(kRectY1, oy1);
        if (ix1 > ix0 && iy1 > iy0) E -= rect_polygon_E(ix0, iy0, ix1, iy1, x);
      }
      return std::max(E, 0.0);
    }
    case Shape::kDisk: {
      if (!c.occluder) return disk_illuminance_parallel(disk_luminance(), kDiskR, h, std::hypot(p[0] - kDiskX, p[1] - kDiskY));
      double centre, half_width;
      disk_window(p, centre, half_width);
      return parallel_region_illuminance(
          disk_luminance(), h,
          [&](double ux, double uy) {
            RadialIntervals r;
            double d0, d1, r0, r1;
            if (!ray_in_disk(p[0], p[1], ux, uy, kDiskX, kDiskY, kDiskR, d0, d1)) return r;
            if (!ray_in_rect(p[0], p[1], ux, uy, ox0, oy0, ox1, oy1, r0, r1)) r0 = r1 = -1.0;
            subtract_interval(d0, d1, r0, r1, r);
            return r;
          },
          4096, centre, half_width);
    }
    case Shape::kLinear: {
      const double per_length = kIntensity / (kLineX1 - kLineX0);
      double E = segment_illuminance({kLineX0, kLineY, h}, {kLineX1, kLineY, h}, per_length, x, n);
      if (c.occluder) {
        // The ray to the line point (s, kLineY, h) crosses the occluder's plane at
        // y = p.y + (kLineY - p.y) zo / h (the same for every s) and at
        // x = p.x + (s - p.x) zo / h: hidden for s in the outline's x range.
        const double q = double(kOccluderZ) / h;
        const double y_cross = p[1] + (kLineY - p[1]) * q;
        if (std::fabs(y_cross) <= kOccluderHalf) {
          const double s0 = std::max(kLineX0, ox0), s1 = std::min(kLineX1, ox1);
          if (s1 > s0) E -= segment_illuminance({s0, kLineY, h}, {s1, kLineY, h}, per_length, x, n);
        }
      }
      return std::max(E, 0.0);
    }
  }
  return 0.0;
}

// The references agree with each other: the azimuth integral against the disk's closed
// form, and against Lambert's formula for the rectangle minus the occluder's outline.
// Returns the largest relative difference.
double check_references() {
  double worst = 0.0;
  const double pts[][2] = {{0.0, 0.0}, {0.05, -0.05}, {0.3, 0.2}, {-0.7, 0.4}, {1.1, -0.9}, {0.41, 0.02}};
  for (const auto& p : pts) {
    const double closed = disk_illuminance_parallel(disk_luminance(), kDiskR, kLightHeight,
                                                    std::hypot(p[0] - kDiskX, p[1] - kDiskY));
    double centre, half_width;
    disk_window(p, centre, half_width);
    const double polar = parallel_region_illuminance(
        disk_luminance(), kLightHeight,
        [&](double ux, double uy) {
          RadialIntervals r;
          double d0, d1;
          if (ray_in_disk(p[0], p[1], ux, uy, kDiskX, kDiskY, kDiskR, d0, d1)) r.add(d0, d1);
          return r;
        },
        4096, centre, half_width);
    worst = std::max(worst, std::fabs(polar - closed) / closed);
    const Case rect_occ{"", Shape::kRectangle, true};
    const double lambert = reference_E(rect_occ, p);
    double ox0, oy0, ox1, oy1;
    occluder_outline(p, ox0, oy0, ox1, oy1);
    const double polar_rect = parallel_region_illuminance(rect_luminance(), kLightHeight, [&](double ux, double uy) {
      RadialIntervals r;
      double a0, a1, b0, b1;
      if (!ray_in_rect(p[0], p[1], ux, uy, kRectX0, kRectY0, kRectX1, kRectY1, a0, a1)) return r;
      if (!ray_in_rect(p[0], p[1], ux, uy, ox0, oy0, ox1, oy1, b0, b1)) b0 = b1 = -1.0;
      subtract_interval(a0, a1, b0, b1, r);
      return r;
    });
    const double full = rect_polygon_E(kRectX0, kRectY0, kRectX1, kRectY1, {p[0], p[1], 0.0});
    worst = std::max(worst, std::fabs(polar_rect - lambert) / full);
  }
  return worst;
}

struct ErrorStats {
  double rmse = 0, rel_rmse = 0, max_rel = 0, mean_rel = 0;
  double noise_rel = 0, bias_rel = 0;  // the parts of rel_rmse that change with the seed and that do not
  std::size_t pixels = 0;
};

// fb against the reference; other: the same render with another seed, which splits
// the error into noise (rms(fb - other) / sqrt(2): what changes with the sampling
// pattern) and the rest, a per-pixel bias (sqrt(RMSE^2 - noise^2)).
ErrorStats compare(const Framebuffer& fb, const Framebuffer& other, const std::vector<double>& ref,
                   const std::vector<uint8_t>& use) {
  double peak = 0.0, sum_ref = 0.0, sum_sq = 0.0, sum_diff = 0.0, sum_seed_sq = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ref.size(); ++i)
    if (use[i]) peak = std::max(peak, ref[i]);
  ErrorStats e;
  const int w = fb.width();
  for (std::size_t i = 0; i < ref.size(); ++i) {
    if (!use[i]) continue;
    const int x = int(i % std::size_t(w)), y = int(i / std::size_t(w));
    const double got = fb.pixel(x, y)[1];  // grey scene: G = luminance
    const double d = got - ref[i], ds = got - other.pixel(x, y)[1];
    sum_sq += d * d, sum_diff += d, sum_ref += ref[i], sum_seed_sq += ds * ds;
    ++n;
    if (ref[i] >= 0.01 * peak) e.max_rel = std::max(e.max_rel, std::fabs(d) / ref[i]);
  }
  e.pixels = n;
  e.rmse = std::sqrt(sum_sq / double(n));
  e.rel_rmse = e.rmse / (sum_ref / double(n));
  e.mean_rel = sum_diff / sum_ref;
  e.noise_rel = std::sqrt(0.5 * sum_seed_sq / double(n)) / (sum_ref / double(n));
  e.bias_rel = std::sqrt(std::max(0.0, e.rel_rmse * e.rel_rmse - e.noise_rel * e.noise_rel));
  return e;
}

// One case's scene and reference images: at the pixel centres (what one sample per
// pixel sees) and, where asked, averaged over the pixel (8 x 8 points: what spp > 1
// estimates, the pixel's box).
struct CaseScene {
  BenchScene scene;
  std::vector<double> ref, ref_pixel;
  std::vector<uint8_t> use;
};

void build_case(const Case& c, const CameraFrame& frame, int size, CaseScene& out, bool pixel_average = false) {
  const uint32_t plane_mat = out.scene.add_material(lambert(kRho));
  out.scene.add_mesh(rect_z(-50.0f, -50.0f, 50.0f, 50.0f, 0.0f), plane_mat);
  if (c.occluder)
    out.scene.add_mesh(rect_z(-kOccluderHalf, -kOccluderHalf, kOccluderHalf, kOccluderHalf, kOccluderZ), plane_mat);
  out.scene.build();
  // The reference image, and which pixels see the plane (not the occluder).
  out.ref.assign(std::size_t(size) * std::size_t(size), 0.0);
  out.use.assign(out.ref.size(), 0);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(size) + std::size_t(x);
      double p[3], q[3];
      if (!pixel_hits_plane_z(frame, x, y, 0.0, p)) continue;
      if (c.occluder && pixel_hits_plane_z(frame, x, y, kOccluderZ, q) && std::fabs(q[0]) <= 1.01 * kOccluderHalf &&
          std::fabs(q[1]) <= 1.01 * kOccluderHalf)
        continue;
      out.ref[i] = kRho / kPi * reference_E(c, p);
      out.use[i] = 1;
    }
  if (!pixel_average) return;
  out.ref_pixel.assign(out.ref.size(), 0.0);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const std::size_t i = std::size_t(y) * std::size_t(size) + std::size_t(x);
      if (!out.use[i]) continue;
      double sum = 0.0;
      for (int j = 0; j < 8; ++j)
        for (int k = 0; k < 8; ++k) {
          double p[3];
          point_hits_plane_z(frame, x + (k + 0.5) / 8.0, y + (j + 0.5) / 8.0, 0.0, p);
          sum += reference_E(c, p);
        }
      out.ref_pixel[i] = kRho / kPi * sum / 64.0;
    }
}

struct Measured {
  double seconds = 0.0;
  uint64_t shadow_rays = 0;
  ErrorStats e;
};

Measured measure(CaseScene& cs, const Case& c, AreaSampling sampling, uint32_t samples, int spp, int size, int repeat,
                 const CameraParams& cam, const KernelChoice& kernel) {
  cs.scene.set_lights({make_light(c.shape, samples, c.height, sampling)});
  RenderParams params;
  params.max_depth = 0;
  params.samples_per_pixel = spp;
  RenderParams other_params = params;
  other_params.seed = params.seed + 1;
  Framebuffer fb(size, size), fb_other(size, size);
  Measured m;
  RenderStats stats;
  m.seconds = best_cpu_seconds(repeat, [&] { stats = render_one_thread(cs.scene.rs, cam, params, fb, kernel); });
  render_one_thread(cs.scene.rs, cam, other_params, fb_other, kernel);
  m.shadow_rays = stats.shadow_rays;
  m.e = compare(fb, fb_other, spp > 1 && !cs.ref_pixel.empty() ? cs.ref_pixel : cs.ref, cs.use);
  return m;
}

const char* sampling_name(AreaSampling s) { return s == AreaSampling::kArea ? "area" : "solid_angle"; }

// The least time of the renders (time, error) whose rel_rmse <= target; -1 when none
// reaches it (no interpolation: spp comes in whole numbers).
double time_to_error(const std::vector<std::pair<double, double>>& pts, double target) {
  double best = -1.0;
  for (const auto& [t, e] : pts)
    if (e <= target && (best < 0.0 || t < best)) best = t;
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  CommonArgs args;
  int size = 0;
  bool occluders = true, only_time_to_error = false;
  for (int i = 1; i < argc; ++i) {
    if (parse_common_arg(argc, argv, i, args)) continue;
    if (!std::strcmp(argv[i], "--size") && i + 1 < argc) size = std::max(8, std::atoi(argv[++i]));
    else if (!std::strcmp(argv[i], "--no-occluder")) occluders = false;
    else if (!std::strcmp(argv[i], "--time-to-error")) only_time_to_error = true;
    else {
      std::fprintf(stderr, "usage: area_light_bench [--quick] [--out DIR] [--repeat N] [--size N] [--no-occluder] "
                           "[--time-to-error]\n");
      return 2;
    }
  }
  const int repeat = args.repeat ? args.repeat : (args.quick ? 1 : 3);
  if (!size) size = args.quick ? 32 : 256;
  const uint32_t sample_counts[] = {1, 2, 4, 8, 16, 32, 64, 128, 256};
  const KernelChoice kernel = best_native_kernel();

  const double ref_check = check_references();
  std::printf("area_light_bench: %dx%d, %s, one thread (CPU time), best of %d; reference cross-check %.2g\n", size, size,
              kernel.label().c_str(), repeat, ref_check);
  if (ref_check > 1e-5) {
    std::fprintf(stderr, "area_light_bench: the references disagree by %.3g\n", ref_check);
    return 1;
  }

  std::vector<Case> cases = {{"rectangle", Shape::kRectangle, false}, {"disk", Shape::kDisk, false},
                             {"linear", Shape::kLinear, false}};
  if (occluders) {
    cases.push_back({"rectangle", Shape::kRectangle, true});
    cases.push_back({"disk", Shape::kDisk, true});
    cases.push_back({"linear", Shape::kLinear, true});
  }
  for (double h : {0.1, 0.01, 0.001})
    for (Shape shape : {Shape::kRectangle, Shape::kDisk, Shape::kLinear})
      cases.push_back({shape == Shape::kRectangle ? "rectangle" : shape == Shape::kDisk ? "disk" : "linear", shape,
                       false, h});

  CameraParams cam;
  cam.position[0] = 0.0f, cam.position[1] = 0.0f, cam.position[2] = 2.5f;
  cam.look_at[0] = cam.look_at[1] = cam.look_at[2] = 0.0f;
  cam.up[0] = 0.0f, cam.up[1] = 1.0f, cam.up[2] = 0.0f;
  cam.vertical_fov_degrees = 50.0f;  // the plane from -1.17 to 1.17 in x and y
  const CameraFrame frame = make_camera_frame(cam, size, size);
  const AreaSampling samplings[] = {AreaSampling::kArea, AreaSampling::kSolidAngle};

  if (!only_time_to_error) {
    FILE* csv = open_csv(args.out_dir, "area_light_error.csv",
                         "light,occluder,height,sampling,samples,width,height_px,isa,packet_width,seconds,shadow_rays,"
                         "pixels,rmse,rel_rmse,max_rel_err,mean_rel_err,noise_rel_rmse,bias_rel_rmse");
    std::printf("\n%-22s %6s %-11s %7s %10s %12s %10s %10s %10s %10s %10s %10s\n", "light", "height", "sampling",
                "samples", "ms", "shadow rays", "RMSE", "rel RMSE", "noise", "bias", "max rel", "mean rel");
    for (const Case& c : cases) {
      CaseScene cs;
      build_case(c, frame, size, cs);
      const std::string label = std::string(c.name) + (c.occluder ? " + occluder" : "");
      for (AreaSampling sampling : samplings)
        for (uint32_t samples : sample_counts) {
          const Measured m = measure(cs, c, sampling, samples, 1, size, repeat, cam, kernel);
          const ErrorStats& e = m.e;
          std::printf("%-22s %6g %-11s %7u %10.2f %12llu %10.4g %10.4g %10.4g %10.4g %10.4g %+10.2e\n",
                      label.c_str(), c.height, sampling_name(sampling), samples, m.seconds * 1e3,
                      (unsigned long long)m.shadow_rays, e.rmse, e.rel_rmse, e.noise_rel, e.bias_rel, e.max_rel,
                      e.mean_rel);
          std::fprintf(csv, "%s,%d,%g,%s,%u,%d,%d,%s,%d,%.6f,%llu,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", c.name,
                       c.occluder ? 1 : 0, c.height, sampling_name(sampling), samples, size, size, kernel.isa.c_str(),
                       kernel.width, m.seconds, (unsigned long long)m.shadow_rays, e.pixels, e.rmse, e.rel_rmse,
                       e.max_rel, e.mean_rel, e.noise_rel, e.bias_rel);
        }
    }
    std::fclose(csv);
    std::printf("wrote %s/area_light_error.csv\n", args.out_dir.c_str());
  }

  // Time to error over light samples N and pixel samples spp.
  FILE* tte = open_csv(args.out_dir, "area_light_time_to_error.csv",
                       "light,height,sampling,samples,spp,seconds,rel_rmse,seconds_to_1pct,seconds_to_half_pct");
  std::printf("\ntime to error (ms, renderer's sampling; '-' not reached by spp <= 64): rel RMSE 1%% / 0.5%%\n");
  std::printf("%-10s %6s %-11s %8s %12s %12s   (rel RMSE at spp 1, 4, 16, 64)\n", "light", "height", "sampling",
              "samples", "to 1%", "to 0.5%");
  const uint32_t light_samples[] = {1, 4, 16, 64};
  const int spps[] = {1, 4, 16, 64};
  for (double h : {1.0, 0.1})
    for (Shape shape : {Shape::kRectangle, Shape::kDisk, Shape::kLinear}) {
      const Case c{shape == Shape::kRectangle ? "rectangle" : shape == Shape::kDisk ? "disk" : "linear", shape, false,
                   h};
      CaseScene cs;
      build_case(c, frame, size, cs, true);
      for (AreaSampling sampling : samplings)
        for (uint32_t n : light_samples) {
          std::vector<std::pair<double, double>> pts;
          char errs[128] = "";
          for (int spp : spps) {
            // Keep it short: spp * N up to 1024 points per pixel.
            if (uint32_t(spp) * n > (args.quick ? 64u : 1024u)) break;
            const Measured m = measure(cs, c, sampling, n, spp, size, repeat, cam, kernel);
            pts.push_back({m.seconds, m.e.rel_rmse});
            std::snprintf(errs + std::strlen(errs), sizeof(errs) - std::strlen(errs), " %.3g", m.e.rel_rmse);
          }
          const double t1 = time_to_error(pts, 0.01), t05 = time_to_error(pts, 0.005);
          auto ms = [](double t) {
            static char buf[2][32];
            static int k = 0;
            k ^= 1;
            if (t < 0) std::snprintf(buf[k], sizeof(buf[k]), "-");
            else std::snprintf(buf[k], sizeof(buf[k]), "%.2f", t * 1e3);
            return buf[k];
          };
          std::printf("%-10s %6g %-11s %8u %12s %12s  %s\n", c.name, h, sampling_name(sampling), n, ms(t1), ms(t05),
                      errs);
          for (std::size_t k = 0; k < pts.size(); ++k)
            std::fprintf(tte, "%s,%g,%s,%u,%d,%.6f,%.6g,%.6f,%.6f\n", c.name, h, sampling_name(sampling), n, spps[k],
                         pts[k].first, pts[k].second, t1, t05);
        }
    }
  std::fclose(tte);
  std::printf("wrote %s/area_light_time_to_error.csv\n", args.out_dir.c_str());
  return 0;
}
