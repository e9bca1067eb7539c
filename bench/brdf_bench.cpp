// brdf_bench: the seed paper's Table 1: an anisotropic BRDF table of 17 x 7 x 17 x 13
// nodes (theta_in x phi_in x theta_out x phi_out, sampled from anisotropic Ward,
// alpha_x 0.3, alpha_y 0.12) evaluated 100k, 200k and 400k times, scalar against
// each SIMD width (the batch kernels of tests/kernels/batch_kernels.h: angles by
// fast_acos/fast_atan2, branch-free binary search per axis, quadrilinear interpolation
// with gathers). Also an isotropic table (24 x 24 x 33, isotropic Ward) at the same
// counts, for comparison.
//   random:   wi, wo uniform on the hemisphere, independent per pair;
//   coherent: a 2-D sweep of wo (a 1-D scan of a sphere lit by one light: neighbouring
//             pairs have neighbouring directions, so lanes of a packet share cells).
// Writes OUT/brdf_table1.csv:
//   table,pattern,evaluations,isa,width,seconds,mevals_per_s,speedup_vs_scalar
// (best of the repeats, one thread).
//
//   brdf_bench --out DIR [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "material/brdf_generate.h"
#include "isa_kernel_lookup.h"
#include "kernels/batch_kernels.h"

using namespace coray;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Pairs {
  std::vector<float> ix, iy, iz, ox, oy, oz, r, g, b;
  void push(const double wi[3], const double wo[3]) {
    ix.push_back(float(wi[0])), iy.push_back(float(wi[1])), iz.push_back(float(wi[2]));
    ox.push_back(float(wo[0])), oy.push_back(float(wo[1])), oz.push_back(float(wo[2]));
  }
  void resize_out() {
    r.resize(ix.size());
    g.resize(ix.size());
    b.resize(ix.size());
  }
  BrdfQueries first(std::size_t n) {
    return BrdfQueries{ix.data(), iy.data(), iz.data(), ox.data(), oy.data(), oz.data(), r.data(), g.data(), b.data(), n};
  }
};

void hemisphere(double u, double v, double d[3]) {
  const double z = u, phi = 2.0 * kPi * v, s = std::sqrt(std::max(0.0, 1.0 - z * z));
  d[0] = s * std::cos(phi), d[1] = s * std::sin(phi), d[2] = z;
}

Pairs random_pairs(std::size_t n) {
  Pairs p;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    double wi[3], wo[3];
    hemisphere(u(rng), u(rng), wi);
    hemisphere(u(rng), u(rng), wo);
    p.push(wi, wo);
  }
  p.resize_out();
  return p;
}

// Scan lines over a sphere seen from +Z and lit from one direction: the normal varies
// smoothly; wi (the light) and wo (the viewer) are expressed in each point's local
// frame; only lit points are kept (the scan repeats to reach n).
Pairs coherent_pairs(std::size_t n) {
  Pairs p;
  const int side = int(std::ceil(std::sqrt(double(n) / 0.78)));
  const double light[3] = {0.48, 0.36, 0.8};  // unit
  for (int y = 0; y < side && p.ix.size() < n; ++y)
    for (int x = 0; x < side && p.ix.size() < n; ++x) {
      const double sx = 2.0 * (x + 0.5) / side - 1.0, sy = 2.0 * (y + 0.5) / side - 1.0;
      const double rr = sx * sx + sy * sy;
      if (rr >= 0.999) continue;
      const double nrm[3] = {sx, sy, std::sqrt(1.0 - rr)};
      // Tangent frame: t = normalize(cross(+Y, n)), b = cross(n, t).
      double t[3] = {nrm[2], 0.0, -nrm[0]};
      const double tl = std::sqrt(t[0] * t[0] + t[2] * t[2]);
      t[0] /= tl, t[2] /= tl;
      const double bt[3] = {nrm[1] * t[2] - nrm[2] * t[1], nrm[2] * t[0] - nrm[0] * t[2], nrm[0] * t[1] - nrm[1] * t[0]};
      auto local = [&](const double w[3], double o[3]) {
        o[0] = w[0] * t[0] + w[1] * t[1] + w[2] * t[2];
        o[1] = w[0] * bt[0] + w[1] * bt[1] + w[2] * bt[2];
        o[2] = w[0] * nrm[0] + w[1] * nrm[1] + w[2] * nrm[2];
      };
      const double view[3] = {0.0, 0.0, 1.0};
      double wi[3], wo[3];
      local(light, wi);
      local(view, wo);
      if (wi[2] > 0.0) p.push(wi, wo);  // only the lit part is shaded
    }
  const std::size_t scan = p.ix.size();
  for (std::size_t j = 0; p.ix.size() < n; j = (j + 1) % scan) {  // repeat the scan up to n
    const double wi[3] = {p.ix[j], p.iy[j], p.iz[j]}, wo[3] = {p.ox[j], p.oy[j], p.oz[j]};
    p.push(wi, wo);
  }
  p.resize_out();
  return p;
}

double time_best(BrdfEvalFn fn, const BrdfTableView& table, Pairs& pairs, std::size_t n, int repeats) {
  double best = 1e30;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn(table, pairs.first(n));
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
  const int repeats = quick ? 2 : 9;
  WardParams aniso;
  aniso.alpha_x = 0.3, aniso.alpha_y = 0.12;
  const BrdfTable table1 = tabulate_brdf(BrdfTableKind::kAnisotropic, brdf_anisotropic_uniform_grid(17, 7, 17, 13),
                                         [&](const double* wi, const double* wo) { return ward_brdf(aniso, wi, wo); },
                                         "ward anisotropic 17x7x17x13");
  WardParams iso;
  iso.alpha_x = iso.alpha_y = 0.2;
  const BrdfTable iso_table = tabulate_brdf(BrdfTableKind::kIsotropic, brdf_isotropic_grid(24, 33),
                                            [&](const double* wi, const double* wo) { return ward_brdf(iso, wi, wo); },
                                            "ward isotropic 24x24x33");
  const std::size_t counts[3] = {100000, 200000, 400000};
  Pairs random = random_pairs(counts[2]);
  Pairs coherent = coherent_pairs(counts[2]);

  std::filesystem::create_directories(out);
  const std::string path = (std::filesystem::path(out) / "brdf_table1.csv").string();
  FILE* csv = std::fopen(path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "brdf_bench: cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(csv, "table,pattern,evaluations,isa,width,seconds,mevals_per_s,speedup_vs_scalar\n");

  // The kernels to time: scalar W=1, then every other (ISA, width) the CPU runs.
  struct Entry {
    const BrdfKernels* k;
    int e;
  };
  std::vector<Entry> entries;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const BrdfKernels* k = family_kernels(isa, &BatchKernels::brdf);
    if (!k) continue;
    for (int e = 0; e < 4; ++e) {
      if (e > 0 && k->width[e] == k->width[e - 1]) continue;
      if (std::strcmp(isa, "scalar") != 0 && k->width[e] == 1) continue;  // W=1 of a SIMD ISA: not a SIMD row
      entries.push_back({k, e});
    }
  }

  for (const BrdfTable* table : {&table1, &iso_table}) {
    const BrdfTableView view = table->view();
    std::printf("\n%s (%lld nodes, %.0f KiB), best of %d, one thread\n", table->name().c_str(),
                (long long)table->node_count(), double(table->node_count()) * 16.0 / 1024.0, repeats);
    for (auto [pattern, pairs] : {std::pair<const char*, Pairs*>{"random", &random}, {"coherent", &coherent}}) {
      // Header: evaluations | scalar ms | (isa W ms speedup)...
      std::printf("%-9s %11s", pattern, "evaluations");
      for (const Entry& en : entries) std::printf(" | %6s W=%-2d ms    x", en.k->isa_name, en.k->width[en.e]);
      std::printf("\n");
      for (std::size_t n : counts) {
        std::printf("%-9s %11zu", "", n);
        double scalar_s = 0.0;
        for (const Entry& en : entries) {
          const double s = time_best(en.k->eval[en.e], view, *pairs, n, repeats);
          if (scalar_s == 0.0) scalar_s = s;
          std::printf(" | %14.2f %5.2f", s * 1e3, scalar_s / s);
          std::fprintf(csv, "%s,%s,%zu,%s,%d,%.6f,%.3f,%.3f\n", table == &table1 ? "aniso_17x7x17x13" : "iso_24x24x33",
                       pattern, n, en.k->isa_name, en.k->width[en.e], s, double(n) / s / 1e6, scalar_s / s);
        }
        std::printf("\n");
      }
    }
  }
  std::fclose(csv);
  std::printf("\nwrote %s\n", path.c_str());
  return 0;
}
