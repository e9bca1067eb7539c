// Helpers over coray::Box3 (plain data in math/box3.h): empty box, union,
// intersection, surface area. Inline, inside the ISA namespace.
#pragma once
#include <cmath>
#include <limits>

#include "math/box3.h"
#include "simd/isa_namespace.h"

CORAY_ISA_BEGIN

// The empty box: lo = +inf, hi = -inf, so that grow() works from it.
inline Box3 empty_box() {
  constexpr float inf = std::numeric_limits<float>::infinity();
  return Box3{{inf, inf, inf}, {-inf, -inf, -inf}};
}
// True when lo <= hi on every axis (a point or a flat box is not empty); false for NaN.
inline bool box_is_valid(const Box3& b) {
  return b.lo[0] <= b.hi[0] && b.lo[1] <= b.hi[1] && b.lo[2] <= b.hi[2];
}
inline bool box_is_finite(const Box3& b) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(b.lo[a]) || !std::isfinite(b.hi[a])) return false;
  return true;
}
inline void box_grow(Box3& b, const float p[3]) {
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::fmin(b.lo[a], p[a]);
    b.hi[a] = std::fmax(b.hi[a], p[a]);
  }
}
inline void box_grow(Box3& b, const Box3& o) {
  for (int a = 0; a < 3; ++a) {
    b.lo[a] = std::fmin(b.lo[a], o.lo[a]);
    b.hi[a] = std::fmax(b.hi[a], o.hi[a]);
  }
}
inline Box3 box_intersection(const Box3& a, const Box3& b) {
  Box3 r;
  for (int i = 0; i < 3; ++i) {
    r.lo[i] = std::fmax(a.lo[i], b.lo[i]);
    r.hi[i] = std::fmin(a.hi[i], b.hi[i]);
  }
  return r;
}
// True when p lies in the closed box.
inline bool box_contains(const Box3& b, const float p[3]) {
  return p[0] >= b.lo[0] && p[0] <= b.hi[0] && p[1] >= b.lo[1] && p[1] <= b.hi[1] &&
         p[2] >= b.lo[2] && p[2] <= b.hi[2];
}
inline bool box_contains(const Box3& outer, const Box3& inner) {
  return box_contains(outer, inner.lo) && box_contains(outer, inner.hi);
}
// Surface area in double (a float product may overflow for huge boxes).
inline double box_surface_area(const Box3& b) {
  double dx = double(b.hi[0]) - b.lo[0], dy = double(b.hi[1]) - b.lo[1], dz = double(b.hi[2]) - b.lo[2];
  return 2.0 * (dx * dy + dy * dz + dz * dx);
}

CORAY_ISA_END
