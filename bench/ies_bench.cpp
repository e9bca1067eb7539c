// ies_bench: goniometric (IES) lookups per second, scalar against each SIMD width, on
// the 12 real LM-63 files of tests/data/ies, for
//   plane:  the directions from the luminaire, 3 m up and aimed down, to the points of
//           a 1000 x 1000 grid on a 40 m x 40 m floor, in scan-line order (neighbouring
//           lanes read neighbouring cells, as a shading packet does);
//   random: directions uniform on the sphere (the cells of a packet scatter).
// Each lookup rotates the direction into the luminaire frame, takes fast_acos and
// fast_atan2, runs the two branch-free binary searches and the bilinear
// interpolation (light/goniometric_eval.h). Writes OUT/ies_lookup.csv:
// file,pattern,isa,width,lookups,seconds,mlookups_per_s,speedup (best of the repeats,
// one thread; speedup against the scalar table, W = 1).
//
//   ies_bench --out DIR [--quick] [--data DIR]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "io/ies_file.h"
#include "isa_kernel_lookup.h"
#include "kernels/batch_kernels.h"

using namespace coray;

namespace {

struct Directions {
  std::vector<float> x, y, z, candela;
  void add(double a, double b, double c) {
    const double len = std::sqrt(a * a + b * b + c * c);
    x.push_back(float(a / len));
    y.push_back(float(b / len));
    z.push_back(float(c / len));
  }
  GoniometricQueries queries() { return GoniometricQueries{x.data(), y.data(), z.data(), candela.data(), x.size()}; }
};

Directions plane_directions(int side) {
  Directions d;
  for (int j = 0; j < side; ++j)
    for (int i = 0; i < side; ++i) d.add(40.0 * ((i + 0.5) / side - 0.5), 40.0 * ((j + 0.5) / side - 0.5), -3.0);
  d.candela.resize(d.x.size());
  return d;
}

Directions random_directions(std::size_t n) {
  Directions d;
  std::mt19937 rng(1);
  std::normal_distribution<double> g;
  while (d.x.size() < n) {
    const double a = g(rng), b = g(rng), c = g(rng);
    if (a * a + b * b + c * c > 1e-6) d.add(a, b, c);
  }
  d.candela.resize(d.x.size());
  return d;
}

double time_best(const GoniometricKernels* k, int entry, const GoniometricView& view, const LuminaireFrame& frame,
                 Directions& q, int repeats) {
  double best = 1e30;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    k->intensity[entry](view, frame, q.queries());
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = ".", data = std::string(CORAY_SOURCE_DIR) + "/tests/data/ies";
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else if (!std::strcmp(argv[i], "--data") && i + 1 < argc) data = argv[++i];
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else {
      std::fprintf(stderr, "usage: %s --out DIR [--quick] [--data DIR]\n", argv[0]);
      return 2;
    }
  }
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(data, ec))
    if (e.path().extension() == ".ies") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    std::fprintf(stderr, "ies_bench: no .ies files in %s\n", data.c_str());
    return 1;
  }
  const int repeats = quick ? 1 : 5;
  Directions plane = plane_directions(quick ? 300 : 1000);
  Directions random = random_directions(quick ? 90000 : 1000000);
  const float down[3] = {0, 0, -1}, xaxis[3] = {1, 0, 0};
  const LuminaireFrame frame = luminaire_frame_aimed(down, xaxis);

  std::filesystem::create_directories(out);
  const std::string path = (std::filesystem::path(out) / "ies_lookup.csv").string();
  FILE* csv = std::fopen(path.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "ies_bench: cannot write %s\n", path.c_str());
    return 1;
  }
  std::fprintf(csv, "file,pattern,isa,width,lookups,seconds,mlookups_per_s,speedup\n");

  // The configurations this CPU runs: (table, entry), one per distinct width.
  struct Config {
    const GoniometricKernels* k;
    int entry;
    std::string label;
  };
  std::vector<Config> configs;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const GoniometricKernels* k = family_kernels(isa, &BatchKernels::goniometric);
    if (!k) continue;
    for (int e = 0; e < 4; ++e) {
      if (e > 0 && k->width[e] == k->width[e - 1]) continue;  // the same kernel
      if (std::strcmp(isa, "scalar") == 0 && e > 0) continue;
      configs.push_back({k, e, std::string(isa) + "/" + std::to_string(k->width[e])});
    }
  }
  std::printf("Mlookups/s, one thread, %zu plane and %zu random directions per file, best of %d\n", plane.x.size(),
              random.x.size(), repeats);
  std::printf("%-40s %-6s %4s %4s", "file", "dirs", "V", "H");
  for (const Config& c : configs) std::printf(" %9s", c.label.c_str());
  std::printf(" %8s\n", "best/W1");
  std::vector<double> log_speedup(configs.size(), 0.0);
  int rows = 0;
  for (const auto& f : files) {
    IesProfile p;
    GoniometricDistribution d;
    try {
      p = read_ies_file(f.string());
      d = goniometric_distribution(p);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ies_bench: %s\n", e.what());
      std::fclose(csv);
      return 1;
    }
    const GoniometricView view = d.view();
    const std::string name = f.stem().string();
    for (auto [pattern, q] : {std::pair<const char*, Directions*>{"plane", &plane}, {"random", &random}}) {
      std::printf("%-40.40s %-6s %4d %4d", name.c_str(), pattern, view.vertical_count, view.horizontal_count);
      double scalar_rate = 0.0, best = 0.0;
      for (std::size_t c = 0; c < configs.size(); ++c) {
        const double s = time_best(configs[c].k, configs[c].entry, view, frame, *q, repeats);
        const double rate = double(q->x.size()) / s / 1e6;
        if (c == 0) scalar_rate = rate;
        best = std::max(best, rate);
        log_speedup[c] += std::log(rate / scalar_rate);
        std::printf(" %9.1f", rate);
        std::fprintf(csv, "%s,%s,%s,%d,%zu,%.6f,%.3f,%.3f\n", name.c_str(), pattern, configs[c].k->isa_name,
                     configs[c].k->width[configs[c].entry], q->x.size(), s, rate, rate / scalar_rate);
      }
      std::printf(" %7.2fx\n", best / scalar_rate);
      ++rows;
    }
  }
  std::printf("%-40s %-6s %4s %4s", "geometric mean speedup vs scalar/1", "", "", "");
  for (std::size_t c = 0; c < configs.size(); ++c) std::printf(" %8.2fx", std::exp(log_speedup[c] / rows));
  std::printf("\n");
  std::fclose(csv);
  std::printf("wrote %s\n", path.c_str());
  return 0;
}
