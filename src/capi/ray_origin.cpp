// coray_offset_ray_origins: safe origins for rays that leave surfaces, through the
// renderer's own offset (math/offset_ray.h, at W = 1).
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "capi/api_call.h"
#include "math/number_text.h"
#include "math/offset_ray.h"

using namespace coray;

namespace {

using Vec3S = Vec3P<1>;

// A coordinate whose bits are above this (in magnitude) would step into the Inf/NaN
// patterns when moved 256 ulps outward.
constexpr uint32_t kLargestOffsetBits = 0x7F7FFFFFu - 256u;

// v scaled by a power of two (exact, short of underflow) so that its largest
// component has a magnitude in [1, 2): any finite non-zero v then normalizes and
// takes part in dot products without overflow.
Vec3S scaled_to_unit_range(const float v[3]) {
  const float largest = std::fmax(std::fabs(v[0]), std::fmax(std::fabs(v[1]), std::fabs(v[2])));
  const int e = std::ilogb(largest);
  return {std::scalbn(v[0], -e), std::scalbn(v[1], -e), std::scalbn(v[2], -e)};
}

Vec3S unit(const float v[3]) {
  const Vec3S s = scaled_to_unit_range(v);
  const float length = std::sqrt(s.x.v * s.x.v + s.y.v * s.y.v + s.z.v * s.z.v);
  return {s.x.v / length, s.y.v / length, s.z.v / length};
}

bool finite3(const float v[3]) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
bool zero3(const float v[3]) { return v[0] == 0.0f && v[1] == 0.0f && v[2] == 0.0f; }

[[noreturn]] void fail_value(const char* array, std::size_t i, const float v[3], const char* problem) {
  fail(CORAY_ERROR_INVALID_ARGUMENT, "%s[%zu] = %s %s", array, i, vector_text(v).c_str(), problem);
}

// Throws naming the first bad entry; nothing is written before every entry passed.
void check_entry(const float* points, const float* normals, const float* directions, std::size_t i) {
  const float* p = points + 3 * i;
  const float* n = normals + 3 * i;
  const float* d = directions + 3 * i;
  if (!finite3(p)) fail_value("points", i, p, "is not finite");
  if (!finite3(n)) fail_value("normals", i, n, "is not finite");
  if (!finite3(d)) fail_value("directions", i, d, "is not finite");
  if (zero3(n)) fail_value("normals", i, n, "is zero");
  if (zero3(d)) fail_value("directions", i, d, "is zero");
  for (int a = 0; a < 3; ++a) {
    uint32_t bits;
    std::memcpy(&bits, &p[a], sizeof bits);
    if ((bits & 0x7FFFFFFFu) > kLargestOffsetBits)
      fail_value("points", i, p, "has a coordinate within 256 ulps of FLT_MAX, whose offset would overflow");
  }
}

}  // namespace

extern "C" CORAY_API CorayStatus coray_offset_ray_origins(const float* points, const float* normals,
                                                         const float* directions, size_t count,
                                                         float* out_origins) {
  return api_call("coray_offset_ray_origins", [&](CallContext&) {
    if (count == 0) return;
    require_pointer(points, "points");
    require_pointer(normals, "normals");
    require_pointer(directions, "directions");
    require_pointer(out_origins, "out_origins");
    for (std::size_t i = 0; i < count; ++i) check_entry(points, normals, directions, i);
    for (std::size_t i = 0; i < count; ++i) {
      const float* p = points + 3 * i;
      const Vec3S o = offset_ray_origin(Vec3S(p[0], p[1], p[2]), unit(normals + 3 * i),
                                        scaled_to_unit_range(directions + 3 * i));
      float* out = out_origins + 3 * i;  // may be p (in place): p is read in full above
      out[0] = o.x.v, out[1] = o.y.v, out[2] = o.z.v;
    }
  });
}
