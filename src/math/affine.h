// Affine transforms as row-major 3x4 float matrices (12 floats: row i = m[4i..4i+3],
// p' = L p + t with L = m[4i+j], j < 3, and t_i = m[4i+3]), as in coray.h's
// coray_instance_set_transform(). Composition, inverse (with a determinant check),
// the cofactor matrix of the linear part (for normals), and transforming points,
// vectors and boxes. Arithmetic is done in double and rounded once.
// Inline, inside the ISA namespace because ISA kernels may include it.
#pragma once
#include <cmath>
#include <cstring>

#include "math/box3.h"
#include "simd/isa_namespace.h"

CORAY_ISA_BEGIN

inline void identity_affine(float out[12]) {
  static constexpr float id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
  std::memcpy(out, id, sizeof id);
}

// True only for exactly the identity matrix (-0.0 counts as 0).
inline bool is_identity_affine(const float m[12]) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j)
      if (m[4 * i + j] != (i == j ? 1.0f : 0.0f)) return false;
  return true;
}

// out = a * b: the transform that applies b first, then a. out may alias a or b.
inline void compose_affine(const float a[12], const float b[12], float out[12]) {
  float r[12];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 4; ++j) {
      double s = j == 3 ? double(a[4 * i + 3]) : 0.0;
      for (int k = 0; k < 3; ++k) s += double(a[4 * i + k]) * b[4 * k + j];
      r[4 * i + j] = float(s);
    }
  }
  std::memcpy(out, r, sizeof r);
}

// Determinant of the linear part, in double.
inline double affine_determinant(const float m[12]) {
  const double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], k = m[10];
  return a * (e * k - f * h) - b * (d * k - f * g) + c * (d * h - e * g);
}

// Cofactor matrix of the linear part L (row-major 3x3): C = det(L) * L^-T. For edges
// e1, e2: (L e1) x (L e2) = C (e1 x e2), so C maps a geometric normal Ng = e1 x e2
// to the world-space cross product of the transformed edges (it keeps the winding
// convention and flips with a negative determinant). Defined for singular L too.
inline void cofactor_matrix(const float m[12], float out[9]) {
  const double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], k = m[10];
  const double cof[9] = {e * k - f * h, f * g - d * k, d * h - e * g,
                         c * h - b * k, a * k - c * g, b * g - a * h,
                         b * f - c * e, c * d - a * f, a * e - b * d};
  for (int i = 0; i < 9; ++i) out[i] = float(cof[i]);
}

// Inverse of an affine transform. Returns false (out_inverse unchanged) when
// |det| < 1e-30, the determinant is not finite, or an entry of the inverse is not
// finite in float. *det (when det is not null) receives the determinant in any case.
inline bool invert_affine(const float m[12], float out_inverse[12], float* det) {
  const double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9], k = m[10];
  const double c00 = e * k - f * h, c01 = f * g - d * k, c02 = d * h - e * g;
  const double dt = a * c00 + b * c01 + c * c02;
  if (det) *det = float(dt);
  if (!std::isfinite(dt) || std::fabs(dt) < 1e-30) return false;
  const double r = 1.0 / dt;
  // inverse(L) = adjugate / det = cofactor^T / det
  const double inv[9] = {c00 * r, (c * h - b * k) * r, (b * f - c * e) * r,
                         c01 * r, (a * k - c * g) * r, (c * d - a * f) * r,
                         c02 * r, (b * g - a * h) * r, (a * e - b * d) * r};
  const double t[3] = {m[3], m[7], m[11]};
  float out[12];
  for (int i = 0; i < 3; ++i) {
    double ti = 0;
    for (int j = 0; j < 3; ++j) {
      out[4 * i + j] = float(inv[3 * i + j]);
      ti -= inv[3 * i + j] * t[j];
    }
    out[4 * i + 3] = float(ti);
  }
  for (float v : out)
    if (!std::isfinite(v)) return false;
  std::memcpy(out_inverse, out, sizeof out);
  return true;
}

// p' = L p + t (out may alias p).
inline void transform_point(const float m[12], const float p[3], float out[3]) {
  float r[3];
  for (int i = 0; i < 3; ++i)
    r[i] = float(double(m[4 * i]) * p[0] + double(m[4 * i + 1]) * p[1] + double(m[4 * i + 2]) * p[2] + m[4 * i + 3]);
  out[0] = r[0]; out[1] = r[1]; out[2] = r[2];
}
// v' = L v (out may alias v).
inline void transform_vector(const float m[12], const float v[3], float out[3]) {
  float r[3];
  for (int i = 0; i < 3; ++i)
    r[i] = float(double(m[4 * i]) * v[0] + double(m[4 * i + 1]) * v[1] + double(m[4 * i + 2]) * v[2]);
  out[0] = r[0]; out[1] = r[1]; out[2] = r[2];
}
// n' = C n with a row-major 3x3 matrix (e.g. cofactor_matrix()).
inline void transform_normal(const float c[9], const float n[3], float out[3]) {
  float r[3];
  for (int i = 0; i < 3; ++i)
    r[i] = float(double(c[3 * i]) * n[0] + double(c[3 * i + 1]) * n[1] + double(c[3 * i + 2]) * n[2]);
  out[0] = r[0]; out[1] = r[1]; out[2] = r[2];
}

// Conservative box of the transformed 8 corners of b: it contains the exact image
// of b and also every point transformed in float arithmetic (each side is padded by
// 8 float ulps of the magnitude of the terms summed, and rounded outward).
inline Box3 transform_box(const float m[12], const Box3& b) {
  Box3 r;
  for (int i = 0; i < 3; ++i) {
    double lo = HUGE_VAL, hi = -HUGE_VAL, mag = 0;
    for (int corner = 0; corner < 8; ++corner) {
      double s = m[4 * i + 3], s_abs = std::fabs(double(m[4 * i + 3]));
      for (int j = 0; j < 3; ++j) {
        const double x = (corner >> j) & 1 ? b.hi[j] : b.lo[j];
        s += double(m[4 * i + j]) * x;
        s_abs += std::fabs(double(m[4 * i + j]) * x);
      }
      lo = std::fmin(lo, s);
      hi = std::fmax(hi, s);
      mag = std::fmax(mag, s_abs);
    }
    const double pad = mag * 0x1p-20;
    float flo = float(lo - pad), fhi = float(hi + pad);
    if (double(flo) > lo - pad) flo = std::nextafter(flo, -HUGE_VALF);
    if (double(fhi) < hi + pad) fhi = std::nextafter(fhi, HUGE_VALF);
    r.lo[i] = flo;
    r.hi[i] = fhi;
  }
  return r;
}

CORAY_ISA_END
