#include <atomic>
#include <cmath>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "render/render_kernels.h"
#include "render/renderer.h"
#include "render/isa_kernels.h"

namespace coray {

uint64_t illuminance_at(const RenderScene& scene, const float* points, const float* normals, std::size_t count,
                        uint32_t seed, float* out_lux, const RenderOptions& options, uint64_t first_index) {
  if (!scene.accel) throw std::invalid_argument("illuminance: the scene has no committed state");
  if (count == 0) return 0;
  if (!points || !normals || !out_lux) throw std::invalid_argument("illuminance: points, normals and out must not be null");
  for (std::size_t i = 0; i < count; ++i) {
    const float* p = points + 3 * i;
    const float* n = normals + 3 * i;
    for (int a = 0; a < 3; ++a) {
      if (!std::isfinite(p[a]))
        throw std::invalid_argument("point " + std::to_string(i) + " has " + "xyz"[a] + " = " + std::to_string(p[a]) +
                                    ", not finite");
      if (!std::isfinite(n[a]))
        throw std::invalid_argument("normal " + std::to_string(i) + " has " + "xyz"[a] + " = " + std::to_string(n[a]) +
                                    ", not finite");
    }
    if (n[0] == 0.0f && n[1] == 0.0f && n[2] == 0.0f)
      throw std::invalid_argument("normal " + std::to_string(i) + " is (0, 0, 0)");
  }
  if (!options.kernels) throw std::invalid_argument("illuminance: no kernel table (RenderOptions::kernels is null)");
  const RenderKernels* kernels = options.kernels->render;
  // Chunks of whole packets, so that each sensor is in the same packet lanes whatever
  // the split (results are lane-wise anyway).
  constexpr std::size_t kChunk = 256;
  std::atomic<uint64_t> shadow_rays{0};
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, (count + kChunk - 1) / kChunk),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t c = r.begin(); c != r.end(); ++c) {
                        const std::size_t begin = c * kChunk;
                        const std::size_t n = std::min(kChunk, count - begin);
                        uint64_t rays = 0;
                        kernels->illuminance(scene, points + 3 * begin, normals + 3 * begin, n,
                                             std::size_t(first_index) + begin, seed,
                                             out_lux + begin, rays);
                        shadow_rays.fetch_add(rays, std::memory_order_relaxed);
                      }
                    });
  return shadow_rays.load();
}

}  // namespace coray
