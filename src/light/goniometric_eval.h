// Goniometric lookups for packets of W lanes (templates on W, for the ISA translation
// units: point lights in the query and render kernels, light/point_light_eval.h).
// Conventions and units: light/goniometric.h (type C: theta from the nadir -Z, phi
// counter-clockwise from +X; degrees; candela).
//
// One lookup, as the seed does it:
//   1. spherical coordinates of the unit direction in the luminaire frame:
//        theta = fast_acos(-d.z) * 180/pi,  phi = fast_atan2(d.y, d.x) * 180/pi (+360
//        where negative);
//   2. the cell on each irregular angle array, for all lanes at once: a branch-free
//      binary search, log2(P) steps of gather + compare + select (P = the power of two
//      >= the angle count, the same steps for every lane; the arrays are padded with
//      +inf up to index P);
//   3. bilinear interpolation of the four gathered candela values, in the form
//      a + t (b - a): exactly a at t = 0 and wherever b = a, so a lane exactly on a
//      grid angle gets exactly the stored value, and so does any phi of an axially
//      symmetric web. (A lane on the last grid angle is found in the last "cell" with
//      t = 0, reading the zero padding column or row with weight 0; t rounds to 1
//      only just below the next angle, never on it.)
// Lanes outside the web's vertical range get 0, as do lanes with a NaN or infinite
// direction component.
//
// Accuracy against the exact angles (GoniometricDistribution::intensity on the same
// float direction, in double). fast_acos is within 5.0e-7 rad and fast_atan2 within
// 4.0e-7 rad (simd/fast_math.h); with the rounding of the degree conversion (the
// constant, the product) and of phi + 360, the angles are within
//   d_theta <= 5e-5 deg,  d_phi <= 6e-5 deg.
// The bilinear function is continuous inside the web, so the lookup is within
//   |dI| <= L_theta * d_theta + L_phi * d_phi + 1e-6 * I_max
// of the reference, where L_theta and L_phi are the largest candela steps per degree
// of the grid (|c[v+1] - c[v]| / (theta[v+1] - theta[v]), and likewise along phi) and
// the last term bounds the float arithmetic of steps 2 and 3 (measured: at most 0.14
// of the bound, 1.5e-6 of I_max, on the 12 real files, tests/light/goniometric_test.cpp).
// (Where the distribution
// jumps, at the edge of a vertical range that ends in non-zero candela, or at phi 0/360
// in a 0-360 file whose 360 row differs from its 0 row, the two may fall on either
// side of the jump within d_theta or d_phi of it.) Within one translation unit every W
// gives the same bits as W = 1 (all operations are lane-wise).
#pragma once
#include "light/goniometric.h"
#include "math/vec3_packet.h"
#include "simd/fast_math.h"

CORAY_ISA_BEGIN

namespace goniometric_detail {
constexpr float kDegPerRad = 57.2957795130823209f;
}  // namespace goniometric_detail

// The cell of x on a padded angle array (see GoniometricView): index i with
// a[i] <= x < a[i + 1] (i = count - 1 where x is the last angle, with t = 0 there:
// a[count] is +inf) and t = (x - a[i]) / (a[i + 1] - a[i]) in [0, 1] (0 exactly on
// a[i]; 1 only by rounding, for x just below a[i + 1]).
// Precondition: a[0] <= x <= a[count - 1] in every lane.
template <int W>
struct GoniometricCell {
  vint<W> index;
  vfloat<W> t;
};

template <int W>
CORAY_SIMD_INLINE GoniometricCell<W> goniometric_locate(const float* a, int first_step, const vfloat<W>& x) {
  vint<W> base(0);
  vfloat<W> lo(a[0]);
  for (int step = first_step; step > 0; step >>= 1) {
    const vint<W> probe = base + vint<W>(step);
    const vfloat<W> at = gather(a, probe);
    const vmask<W> le = at <= x;
    base = select(le, probe, base);
    lo = select(le, at, lo);
  }
  const vfloat<W> hi = gather(a, base + vint<W>(1));
  return {base, (x - lo) / (hi - lo)};
}

template <int W>
CORAY_SIMD_INLINE vfloat<W> goniometric_lerp(const vfloat<W>& t, const vfloat<W>& a, const vfloat<W>& b) {
  return madd(t, b - a, a);
}

// Intensity in candela at angles in degrees (theta in [0, 180], phi in [0, 360]; phi
// outside is clamped, theta outside the web's vertical range or NaN gives 0).
template <int W>
CORAY_SIMD_INLINE vfloat<W> goniometric_intensity_deg(const GoniometricView& d, const vfloat<W>& theta,
                                                      const vfloat<W>& phi) {
  using V = vfloat<W>;
  const vmask<W> inside = (theta >= V(d.vertical_min_deg)) & (theta <= V(d.vertical_max_deg)) & !isnan(phi);
  const V th = select(inside, theta, V(d.vertical_min_deg));
  const V ph = select(phi >= V(0.0f), select(phi <= V(360.0f), phi, V(360.0f)), V(0.0f));
  const GoniometricCell<W> cv = goniometric_locate<W>(d.vertical_deg, d.vertical_first_step, th);
  const GoniometricCell<W> ch = goniometric_locate<W>(d.horizontal_deg, d.horizontal_first_step, ph);
  const vint<W> i00 = ch.index * vint<W>(d.row_stride) + cv.index;
  const vint<W> i10 = i00 + vint<W>(d.row_stride);
  const V c00 = gather(d.candela, i00), c01 = gather(d.candela, i00 + vint<W>(1));
  const V c10 = gather(d.candela, i10), c11 = gather(d.candela, i10 + vint<W>(1));
  const V row0 = goniometric_lerp(cv.t, c00, c01), row1 = goniometric_lerp(cv.t, c10, c11);
  return select(inside, goniometric_lerp(ch.t, row0, row1), V(0.0f));
}

// Intensity in candela towards the unit direction `dir` (luminaire frame).
template <int W>
CORAY_SIMD_INLINE vfloat<W> goniometric_intensity(const GoniometricView& d, const Vec3P<W>& dir) {
  using V = vfloat<W>;
  using namespace goniometric_detail;
  const vmask<W> finite = isfinite(dir.x) & isfinite(dir.y) & isfinite(dir.z);
  const V cos_theta = min(max(-dir.z, V(-1.0f)), V(1.0f));
  const V theta = fast_acos(cos_theta) * V(kDegPerRad);
  V phi = fast_atan2(dir.y, dir.x) * V(kDegPerRad);
  phi = select(phi < V(0.0f), phi + V(360.0f), phi);
  return select(finite, goniometric_intensity_deg<W>(d, theta, phi), V(0.0f));
}

// The rotation luminaire_from_world applied to a world direction.
template <int W>
CORAY_SIMD_INLINE Vec3P<W> to_luminaire_frame(const LuminaireFrame& f, const Vec3P<W>& w) {
  using V = vfloat<W>;
  const float* m = f.m;
  return {madd(V(m[0]), w.x, madd(V(m[1]), w.y, V(m[2]) * w.z)), madd(V(m[3]), w.x, madd(V(m[4]), w.y, V(m[5]) * w.z)),
          madd(V(m[6]), w.x, madd(V(m[7]), w.y, V(m[8]) * w.z))};
}

// Intensity towards a unit world direction of a luminaire oriented by `frame`.
template <int W>
CORAY_SIMD_INLINE vfloat<W> goniometric_intensity_world(const GoniometricView& d, const LuminaireFrame& frame,
                                                        const Vec3P<W>& dir_world) {
  return goniometric_intensity<W>(d, to_luminaire_frame<W>(frame, dir_world));
}

CORAY_ISA_END
