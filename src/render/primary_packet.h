// Camera rays of a primary packet, built the same way by the tile kernels
// (render_kernels_impl.h) and the adaptive anti-aliasing kernel
// (adaptive_kernels_impl.h): image positions in pixels, a lens offset per lane for
// thin-lens cameras, the camera frame's vectors broadcast once per tile.
#pragma once
#include <cstdint>

#include "math/sampling.h"
#include "render/camera_frame.h"
#include "render/integrator_impl.h"

CORAY_ISA_BEGIN

// The point on the unit lens disk of sample s of n for a lane seeded `pattern` (its
// own scramble, so that lens and pixel positions do not correlate).
inline void lens_offset(uint32_t s, uint32_t n, uint32_t pattern, float& lx, float& ly) {
  float a, b;
  cmj_sample(s, n, hash32(pattern ^ 0x5bd1e995u), a, b);
  concentric_disk(a, b, lx, ly);
}

template <int W>
struct PrimaryRays {
  using V = vfloat<W>;
  const CameraFrame& cam;
  const Vec3P<W> right, up, forward, origin;
  const V sx_scale, sy_scale;

  explicit PrimaryRays(const CameraFrame& c)
      : cam(c),
        right(Vec3P<W>::broadcast(c.right)),
        up(Vec3P<W>::broadcast(c.up)),
        forward(Vec3P<W>::broadcast(c.forward)),
        origin(Vec3P<W>::broadcast(c.origin)),
        sx_scale(2.0f / float(c.width)),
        sy_scale(2.0f / float(c.height)) {}

  // The packet through image positions (sx, sy) (pixels, y down) from lens offsets
  // (lx, ly) on the unit disk (read only for a thin-lens camera), with the lanes'
  // pattern seeds, the sample index and the cone spread; unit directions, weight 1.
  CORAY_SIMD_INLINE RayPacketW<W> packet(const float* sx, const float* sy, const float* lx, const float* ly,
                                         const vmask<W>& valid, const uint32_t* pattern, uint32_t sample,
                                         const V& cone_spread) const {
    const V ndc_x = msub(V::loadu(sx), sx_scale, V(1.0f)) * V(cam.tan_half_width);
    const V ndc_y = nmadd(V::loadu(sy), sy_scale, V(1.0f)) * V(cam.tan_half_height);
    Vec3P<W> dir = madd(up, ndc_y, madd(right, ndc_x, forward));
    Vec3P<W> org = origin;
    if (cam.thin_lens) {
      const Vec3P<W> focus = madd(dir, V(cam.focus_distance), origin);
      const V r(cam.aperture_radius);
      org = madd(up, V::loadu(ly) * r, madd(right, V::loadu(lx) * r, origin));
      dir = focus - org;
    }
    RayPacketW<W> ray;
    ray.active = valid;
    ray.org = org;
    ray.dir = normalize(dir);
    ray.weight = Vec3P<W>::splat(1.0f);
    ray.cone_width = V(0.0f);
    ray.cone_spread = cone_spread;
    ray.pattern = vint<W>::loadu(reinterpret_cast<const int32_t*>(pattern));
    ray.sample = sample;
    return ray;
  }
};

CORAY_ISA_END
