// texture_bench: trilinear lookups per second, scalar against each SIMD width, on a
// 2048 x 2048 RGBA float texture (11 levels above the base), for
//   coherent: the lookups of a 1024 x 768 pinhole view of a textured plane running to
//             the horizon, in scan-line order (neighbouring lanes hit neighbouring
//             texels, footprints grow smoothly);
//   random:   uniform random (u, v) and footprints 2^U(0, 11) (every gather misses).
// Writes OUT/texture.csv: pattern,isa,width,lookups,seconds,mlookups_per_s (best of
// the repeats, one thread).
//
//   texture_bench --out DIR [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "kernels/batch_kernels.h"
#include "isa_kernel_lookup.h"

using namespace coray;

namespace {

struct Lookups {
  std::vector<float> u, v, footprint, r, g, b, a;
  void resize_out() {
    r.resize(u.size());
    g.resize(u.size());
    b.resize(u.size());
    a.resize(u.size());
  }
  TextureLookups view() {
    return TextureLookups{u.data(), v.data(), footprint.data(), r.data(), g.data(), b.data(), a.data(), u.size()};
  }
};

Lookups coherent_plane(int width, int height, int texels) {
  Lookups q;
  const double tan_half = std::tan(30.0 * 3.14159265358979 / 180.0), aspect = double(width) / height, tile = 8.0;
  auto uv_at = [&](double px, double py, double& u, double& v) {
    const double dx = (2.0 * px / width - 1.0) * tan_half * aspect;
    const double dy = -(2.0 * py / height - 1.0) * tan_half - 0.02;
    if (dy > -1e-6) return false;
    const double t = 1.0 / -dy;
    u = t * dx / tile + 0.5;
    v = t / tile;
    return true;
  };
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double u, v, ux, vx, uy, vy;
      if (!uv_at(x + 0.5, y + 0.5, u, v) || !uv_at(x + 1.5, y + 0.5, ux, vx) || !uv_at(x + 0.5, y + 1.5, uy, vy)) continue;
      q.u.push_back(float(u));
      q.v.push_back(float(v));
      q.footprint.push_back(float(std::max(std::hypot(ux - u, vx - v), std::hypot(uy - u, vy - v)) * texels));
    }
  q.resize_out();
  return q;
}

Lookups random_lookups(std::size_t n) {
  Lookups q;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> uv(0.0f, 1.0f), lg(0.0f, 11.0f);
  for (std::size_t i = 0; i < n; ++i) {
    q.u.push_back(uv(rng));
    q.v.push_back(uv(rng));
    q.footprint.push_back(std::exp2(lg(rng)));
  }
  q.resize_out();
  return q;
}

double time_best(const TextureKernels* k, int entry, const MipView& tex, Lookups& q, int repeats) {
  double best = 1e30;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    k->sample[entry](tex, WrapMode::kRepeat, WrapMode::kRepeat, q.view());
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = ".";
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else {
      std::fprintf(stderr, "usage: %s --out DIR [--quick]\n", argv[0]);
      return 2;
    }
  }
  const int size = quick ? 512 : 2048, repeats = quick ? 2 : 5;
  std::vector<float> px(std::size_t(size) * size * 4);
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> dist(0.0f, 1.0f);
  for (float& v : px) v = dist(rng);
  const auto t0 = std::chrono::steady_clock::now();
  const MipPyramid pyramid = MipPyramid::build_linear(size, size, px.data());
  std::printf("texture %d x %d, %d levels, %.1f MiB, built in %.3f s\n", size, size, pyramid.level_count(),
              pyramid.bytes() / 1048576.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());

  Lookups coherent = coherent_plane(quick ? 256 : 1024, quick ? 192 : 768, size);
  Lookups random = random_lookups(quick ? 50000 : 1000000);

  std::filesystem::create_directories(out);
  const std::string path = (std::filesystem::path(out) / "texture.csv").string();
  FILE* csv = std::fopen(path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "texture_bench: cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(csv, "pattern,isa,width,lookups,seconds,mlookups_per_s\n");
  std::printf("%-9s %-7s %3s %10s %14s %8s\n", "pattern", "isa", "W", "lookups", "Mlookups/s", "vs W=1");
  for (auto [name, q] : {std::pair<const char*, Lookups*>{"coherent", &coherent}, {"random", &random}}) {
    double scalar_rate = 0.0;
    for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
      const TextureKernels* k = family_kernels(isa, &BatchKernels::texture);
      if (!k) continue;
      for (int e = 0; e < 4; ++e) {
        if (e > 0 && k->width[e] == k->width[e - 1]) continue;  // same kernel
        const double s = time_best(k, e, pyramid.view(), *q, repeats);
        const double rate = double(q->u.size()) / s / 1e6;
        if (scalar_rate == 0.0) scalar_rate = rate;
        std::printf("%-9s %-7s %3d %10zu %14.2f %7.2fx\n", name, isa, k->width[e], q->u.size(), rate, rate / scalar_rate);
        std::fprintf(csv, "%s,%s,%d,%zu,%.6f,%.3f\n", name, isa, k->width[e], q->u.size(), s, rate);
      }
    }
  }
  std::fclose(csv);
  std::printf("wrote %s\n", path.c_str());
  return 0;
}
