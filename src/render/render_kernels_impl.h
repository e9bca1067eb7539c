// Renders one tile in primary packets of W lanes; render_kernels_<isa>.cpp
// instantiates it for the widths its ISA has (see render_kernels.h).
//
// A packet covers a block of pixels (1x1, 2x2, 4x2, 4x4 for W = 1, 4, 8, 16), all at
// the same sample index, so its rays are coherent. Sample s of pixel p is sample s of
// the correlated multi-jittered pattern hash(seed, p) (the pixel centre when spp is
// 1); a thin lens draws its lens point from a second pattern. Pixel = mean of the
// samples' radiance; alpha = fraction of samples that hit; AOVs from sample 0.
#pragma once
#include <cmath>
#include <cstdint>

#include "math/sampling.h"
#include "render/illuminance_impl.h"
#include "render/integrator_impl.h"
#include "render/primary_packet.h"
#include "render/render_kernels.h"

CORAY_ISA_BEGIN

template <int W>
struct PacketBlock {
  static constexpr int kWidth = W == 1 ? 1 : (W == 4 ? 2 : 4);
  static constexpr int kHeight = W / kWidth;
};

// F: the feature mask of the shading kernel (integrator_impl.h).
template <int W, uint32_t F = kFeaturesAll>
inline void render_tile(const TileJob& job, TileCounters& out) {
  using V = vfloat<W>;
  using Block = PacketBlock<W>;
  const RenderScene& rs = *job.scene;
  const RenderParams& params = *job.params;
  const CameraFrame& cam = *job.camera;
  Framebuffer& fb = *job.framebuffer;
  IntegratorCounters counters;
  const IntegratorContext ctx{rs, params, counters};
  const int spp = params.samples_per_pixel > 0 ? params.samples_per_pixel : 1;
  const PrimaryRays<W> camera_rays(cam);
  // Each of spp samples stands for 1/spp of the pixel: its cone is 1/sqrt(spp) as wide,
  // so supersampling converges to the box-filtered image of the finest texels.
  const V cone_spread(cam.pixel_spread_angle / std::sqrt(float(spp)));

  for (int by = job.rect.y0; by < job.rect.y1; by += Block::kHeight) {
    for (int bx = job.rect.x0; bx < job.rect.x1; bx += Block::kWidth) {
      alignas(64) int32_t px[W], py[W];
      alignas(64) uint32_t pattern[W];
      uint32_t valid_bits = 0;
      for (int i = 0; i < W; ++i) {
        px[i] = bx + i % Block::kWidth;
        py[i] = by + i / Block::kWidth;
        if (px[i] < job.rect.x1 && py[i] < job.rect.y1) valid_bits |= 1u << i;
        pattern[i] = hash_combine(params.seed, uint32_t(py[i]) * uint32_t(cam.width) + uint32_t(px[i]));
      }
      const vmask<W> valid = vmask<W>::from_bits(valid_bits);
      Vec3P<W> sum = Vec3P<W>::splat(0.0f);
      V coverage(0.0f);
      PrimaryAov<W> aov0, aov;
      aov.attributes = false;
      for (int s = 0; s < spp; ++s) {
        alignas(64) float sx[W], sy[W], lx[W], ly[W];
        for (int i = 0; i < W; ++i) {
          float jx = 0.5f, jy = 0.5f;
          if (spp > 1) cmj_sample(uint32_t(s), uint32_t(spp), pattern[i], jx, jy);
          sx[i] = float(px[i]) + jx;
          sy[i] = float(py[i]) + jy;
          lx[i] = ly[i] = 0.0f;
          if (cam.thin_lens) lens_offset(uint32_t(s), uint32_t(spp), pattern[i], lx[i], ly[i]);
        }
        const RayPacketW<W> ray = camera_rays.packet(sx, sy, lx, ly, valid, pattern, uint32_t(s), cone_spread);
        counters.primary_rays += uint64_t(popcount(valid));
        PrimaryAov<W>& a = s == 0 ? aov0 : aov;
        sum += radiance<W, F>(ctx, ray, 0, &a);
        coverage = coverage + select(a.hit, V(1.0f), V(0.0f));
      }
      const V inv(1.0f / float(spp));
      alignas(64) float r[W], g[W], b[W], alpha[W];
      alignas(64) float depth[W], nx[W], ny[W], nz[W], ax[W], ay[W], az[W];
      alignas(64) int32_t prim[W];
      storeu(r, sum.x * inv), storeu(g, sum.y * inv), storeu(b, sum.z * inv), storeu(alpha, coverage * inv);
      storeu(depth, aov0.depth);
      storeu(nx, aov0.normal.x), storeu(ny, aov0.normal.y), storeu(nz, aov0.normal.z);
      storeu(ax, aov0.albedo.x), storeu(ay, aov0.albedo.y), storeu(az, aov0.albedo.z);
      storeu(prim, aov0.primitive_id);
      for (uint32_t bits = valid_bits; bits; bits &= bits - 1) {
        const int i = __builtin_ctz(bits);
        const int x = px[i] - job.framebuffer_x0, y = py[i] - job.framebuffer_y0;
        float* p = fb.pixel(x, y);
        const float rgb[3] = {r[i], g[i], b[i]};
        for (int c = 0; c < 3; ++c) {
          const bool ok = std::isfinite(rgb[c]);
          p[c] = ok ? rgb[c] : 0.0f;
        }
        p[3] = alpha[i];
        if (float* d = fb.depth()) d[std::size_t(y) * fb.depth_stride() + std::size_t(x)] = depth[i];
        if (float* n = fb.normal()) {
          float* q = n + std::size_t(y) * fb.normal_stride() + 3 * std::size_t(x);
          q[0] = nx[i], q[1] = ny[i], q[2] = nz[i];
        }
        if (float* al = fb.albedo()) {
          float* q = al + std::size_t(y) * fb.albedo_stride() + 3 * std::size_t(x);
          q[0] = ax[i], q[1] = ay[i], q[2] = az[i];
        }
        if (uint32_t* id = fb.primitive_id())
          id[std::size_t(y) * fb.primitive_id_stride() + std::size_t(x)] = uint32_t(prim[i]);
      }
    }
  }
  out.primary_rays += counters.primary_rays;
  out.shadow_rays += counters.shadow_rays;
  out.secondary_rays += counters.secondary_rays;
}

template <int Native>
inline RenderKernels make_render_kernels(const char* name) {
  RenderKernels k{};
  k.isa_name = name;
  k.native_width = Native;
  k.tile[0] = &render_tile<1>;
  if constexpr (Native >= 4) {
    k.tile[1] = &render_tile<4>;
    k.tile[2] = &render_tile<8>;
  }
  if constexpr (Native >= 8) k.tile[3] = &render_tile<16>;
  k.specialised[0] = &render_tile<Native, kSpecialisedKernels[0].features>;
  k.specialised[1] = &render_tile<Native, kSpecialisedKernels[1].features>;
  k.specialised[2] = &render_tile<Native, kSpecialisedKernels[2].features>;
  static_assert(kSpecialisedKernelCount == 3, "instantiate every specialised kernel");
  k.illuminance = &illuminance_points<Native>;
  return k;
}

CORAY_ISA_END
