// Tabulated BRDFs: the interpolant (exact at nodes, error against the analytic Ward
// function falling with resolution), the packet kernels of every ISA and width against
// the scalar reference within the bound that fast_acos/fast_atan2 imply, the binary
// search on grid values and beyond the ends, energy (directional albedo <= 1 for
// generated tables and for every table built from tests/data/brdf), the file
// formats (round trips, malformed files, a mutation fuzz loop) and the data readers.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "io/brdf_file.h"
#include "isa_kernel_lookup.h"
#include "kernels/batch_kernels.h"
#include "material/brdf_generate.h"
#include "material/brdf_table.h"
// After the C++ headers: cmocka defines a fail() macro that <ios> would collide with.
#include "test_util.h"

using namespace coray;

namespace {

constexpr double kPi = 3.14159265358979323846;
const char* const kIsas[] = {"scalar", "sse4", "avx2", "avx512"};

std::string data_dir() {
  return coray_test_data_path("brdf");
}

// A random strictly increasing grid of n values on [lo, hi] (both ends included).
std::vector<float> random_axis(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> cuts(std::size_t(n - 2));
  for (double& c : cuts) c = lo + (hi - lo) * (0.02 + 0.96 * u(rng));
  std::sort(cuts.begin(), cuts.end());
  std::vector<float> a = {float(lo)};
  for (double c : cuts)
    if (float(c) > a.back()) a.push_back(float(c));
  while (int(a.size()) < n - 1) a.push_back(std::nextafter(a.back(), 10.0f));
  a.push_back(float(hi));
  return a;
}

// A table of random values in [0, scale) on random irregular axes. Phi axes cover
// their whole domain with equal values at 0 and 2 pi (periodic), so the interpolant
// is continuous across the seam and Lipschitz bounds hold there.
BrdfTable random_table(BrdfTableKind kind, const int sizes[4], unsigned seed, float scale = 1.0f,
                       const std::string& name = "random") {
  std::mt19937 rng(seed);
  const int count = brdf_axis_count(kind);
  std::vector<std::vector<float>> axes;
  for (int k = 0; k < count; ++k) {
    const double hi = brdf_axis_is_theta(kind, k) ? 0.5 * kPi : (kind == BrdfTableKind::kIsotropic ? kPi : 2.0 * kPi);
    axes.push_back(random_axis(rng, sizes[k], 0.0, hi));
  }
  int64_t nodes = 1;
  for (int k = 0; k < count; ++k) nodes *= sizes[k];
  std::uniform_real_distribution<float> v(0.0f, scale);
  std::vector<float> rgb(std::size_t(3 * nodes));
  for (float& x : rgb) x = v(rng);
  // Periodic phi axes: the last node copies the first.
  BrdfTable probe(kind, axes, rgb);
  for (int k = 0; k < count; ++k) {
    if (brdf_axis_is_theta(kind, k) || kind == BrdfTableKind::kIsotropic) continue;
    int index[4] = {0, 0, 0, 0};
    for (int64_t n = 0; n < nodes; ++n) {
      int rest = int(n);
      for (int j = count - 1; j >= 0; --j) {
        index[j] = rest % sizes[j];
        rest /= sizes[j];
      }
      if (index[k] != sizes[k] - 1) continue;
      int first[4] = {index[0], index[1], index[2], index[3]};
      first[k] = 0;
      const int64_t from = probe.node_index(first);
      for (int c = 0; c < 3; ++c) rgb[std::size_t(3 * n + c)] = rgb[std::size_t(3 * from + c)];
    }
  }
  return BrdfTable(kind, std::move(axes), rgb, name);
}

// Per-axis Lipschitz constants of the interpolant: largest |dv| / |da| over the cells.
std::array<double, 4> lipschitz(const BrdfTable& t) {
  std::array<double, 4> L = {0, 0, 0, 0};
  const int count = t.axis_count();
  for (int64_t n = 0; n < t.node_count(); ++n) {
    int index[4] = {0, 0, 0, 0};
    int64_t rest = n;
    for (int j = count - 1; j >= 0; --j) {
      index[j] = int(rest % int64_t(t.axis(j).size()));
      rest /= int64_t(t.axis(j).size());
    }
    for (int k = 0; k < count; ++k) {
      if (index[k] + 1 >= int(t.axis(k).size())) continue;
      int next[4] = {index[0], index[1], index[2], index[3]};
      ++next[k];
      const auto a = t.node_rgb(n), b = t.node_rgb(t.node_index(next));
      const double h = double(t.axis(k)[std::size_t(index[k] + 1)]) - double(t.axis(k)[std::size_t(index[k])]);
      for (int c = 0; c < 3; ++c) L[std::size_t(k)] = std::max(L[std::size_t(k)], std::fabs(double(b[c]) - a[c]) / h);
    }
  }
  return L;
}

double max_value(const BrdfTable& t) {
  double m = 0.0;
  for (float v : t.rgb()) m = std::max(m, double(v));
  return m;
}

// Uniform directions on the upper hemisphere.
void random_hemisphere(std::mt19937& rng, float d[3]) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double z = u(rng), phi = 2.0 * kPi * u(rng), s = std::sqrt(std::max(0.0, 1.0 - z * z));
  d[0] = float(s * std::cos(phi));
  d[1] = float(s * std::sin(phi));
  d[2] = float(z);
}

struct Pairs {
  std::vector<float> ix, iy, iz, ox, oy, oz, r, g, b;
  explicit Pairs(std::size_t n) : ix(n), iy(n), iz(n), ox(n), oy(n), oz(n), r(n), g(n), b(n) {}
  std::size_t size() const { return ix.size(); }
  BrdfQueries queries() {
    return BrdfQueries{ix.data(), iy.data(), iz.data(), ox.data(), oy.data(), oz.data(), r.data(), g.data(), b.data(),
                       ix.size()};
  }
};

// Random pairs, with some special lanes: below the horizon, along the normal, on the
// horizon, NaN.
Pairs random_pairs(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  Pairs p(n);
  for (std::size_t i = 0; i < n; ++i) {
    float wi[3], wo[3];
    random_hemisphere(rng, wi);
    random_hemisphere(rng, wo);
    switch (i % 97) {
      case 3: wi[2] = -wi[2]; break;
      case 5: wo[2] = -0.0f; break;
      case 7: wi[0] = wi[1] = 0.0f, wi[2] = 1.0f; break;
      case 11: wo[0] = wo[1] = 0.0f, wo[2] = 1.0f; break;
      case 13: wo[2] = std::numeric_limits<float>::quiet_NaN(); break;
      case 17: wi[0] = std::numeric_limits<float>::quiet_NaN(); break;
      default: break;
    }
    p.ix[i] = wi[0], p.iy[i] = wi[1], p.iz[i] = wi[2];
    p.ox[i] = wo[0], p.oy[i] = wo[1], p.oz[i] = wo[2];
  }
  return p;
}

// The energy-weighted interpolation error of a table against an analytic BRDF: the mean
// over incident directions (theta_i stratified in [0, 80 deg], phi_i random) of
// integral |f_table - f| cos(theta_o) d(omega_o), by cosine-weighted sampling of wo.
double energy_error(const BrdfTable& table, const BrdfFunction& exact, int incident, int outgoing, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double sum = 0.0;
  for (int i = 0; i < incident; ++i) {
    const double theta_i = (80.0 * kPi / 180.0) * (i + u(rng)) / incident, phi_i = 2.0 * kPi * u(rng);
    const double wi[3] = {std::sin(theta_i) * std::cos(phi_i), std::sin(theta_i) * std::sin(phi_i), std::cos(theta_i)};
    double e = 0.0;
    for (int j = 0; j < outgoing; ++j) {
      const double r = std::sqrt(u(rng)), phi = 2.0 * kPi * u(rng);
      const double wo[3] = {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(1e-12, 1.0 - r * r))};
      const auto t = table.evaluate(wi, wo);
      const auto f = exact(wi, wo);
      for (int c = 0; c < 3; ++c) e += std::fabs(t[c] - f[c]) / 3.0;
    }
    sum += e * kPi / outgoing;  // pdf = cos / pi
  }
  return sum / incident;
}

// Brute-force albedo of the interpolant by the midpoint rule in (cos theta_o, phi_o).
std::array<double, 3> brute_force_albedo(const BrdfTable& t, const double wi[3], int nt, int np) {
  std::array<double, 3> sum = {0, 0, 0};
  for (int i = 0; i < nt; ++i) {
    const double mu = (i + 0.5) / nt, s = std::sqrt(1.0 - mu * mu);
    for (int j = 0; j < np; ++j) {
      const double phi = 2.0 * kPi * (j + 0.5) / np;
      const double wo[3] = {s * std::cos(phi), s * std::sin(phi), mu};
      const auto f = t.evaluate(wi, wo);
      for (int c = 0; c < 3; ++c) sum[c] += f[c] * mu;
    }
  }
  for (double& v : sum) v *= (1.0 / nt) * (2.0 * kPi / np);
  return sum;
}

bool throws_parse_error(const std::string& bytes, const char* expect_in_message = nullptr) {
  try {
    (void)parse_brdf_table(bytes, "test.cbrdf");
  } catch (const SceneFileError& e) {
    if (expect_in_message && !std::strstr(e.what(), expect_in_message)) {
      std::printf("  message '%s' lacks '%s'\n", e.what(), expect_in_message);
      return false;
    }
    return e.kind() == SceneFileError::Kind::kParse && std::strstr(e.what(), "test.cbrdf") != nullptr;
  }
  return false;
}

WardParams test_ward(double ax, double ay) {
  WardParams w;
  const double rho_d[3] = {0.25, 0.3, 0.35}, rho_s[3] = {0.2, 0.15, 0.1};
  for (int c = 0; c < 3; ++c) w.rho_d[c] = rho_d[c], w.rho_s[c] = rho_s[c];
  w.alpha_x = ax;
  w.alpha_y = ay;
  return w;
}

// ---------------------------------------------------------------------------
// Interpolation

// At every node the interpolant returns the node's value exactly, for every kind, on
// irregular grids; between nodes it is bounded by the corner values.
void BrdfTable_interpolation_exact_at_nodes(void**) {
  const int sizes[3][4] = {{5, 7, 9, 0}, {4, 6, 11, 0}, {5, 3, 6, 7}};
  const BrdfTableKind kinds[3] = {BrdfTableKind::kIsotropic, BrdfTableKind::kIsotropicFull, BrdfTableKind::kAnisotropic};
  for (int t = 0; t < 3; ++t) {
    const BrdfTable table = random_table(kinds[t], sizes[t], 10u + unsigned(t));
    const int count = table.axis_count();
    for (int64_t n = 0; n < table.node_count(); ++n) {
      int index[4] = {0, 0, 0, 0};
      int64_t rest = n;
      for (int j = count - 1; j >= 0; --j) {
        index[j] = int(rest % int64_t(table.axis(j).size()));
        rest /= int64_t(table.axis(j).size());
      }
      double coord[4] = {0, 0, 0, 0};
      for (int k = 0; k < count; ++k) coord[k] = table.axis(k)[std::size_t(index[k])];
      const auto v = table.evaluate_angles(coord);
      const auto node = table.node_rgb(n);
      for (int c = 0; c < 3; ++c) assert_true(v[c] == double(node[c]));
    }
    std::printf("interpolation: %s table, %lld nodes, exact at every node\n", brdf_kind_name(kinds[t]),
                (long long)table.node_count());
  }
}

// The error figure: tables of isotropic and anisotropic Ward on grids of increasing
// resolution, measured against the exact function (energy_error); it must fall at
// every step and end below a bound.
void BrdfTable_error_against_ward_falls_with_resolution(void**) {
  const WardParams iso = test_ward(0.25, 0.25);
  const BrdfFunction iso_f = [&](const double* wi, const double* wo) { return ward_brdf(iso, wi, wo); };
  const int iso_sizes[][2] = {{9, 13}, {17, 25}, {33, 49}, {65, 97}};
  double previous = 1e30;
  std::printf("Ward error figure: mean over theta_i <= 80 deg of integral |f_table - f_ward| cos d(omega)\n");
  std::printf("  isotropic Ward (alpha 0.25; theta denser at grazing, phi_diff denser at pi):\n");
  for (const auto& s : iso_sizes) {
    const BrdfTable t = tabulate_brdf(BrdfTableKind::kIsotropic, brdf_isotropic_grid(s[0], s[1]), iso_f, "ward iso");
    const double e = energy_error(t, iso_f, 64, 1500, 5);
    std::printf("    %3d x %3d x %3d  (%8lld nodes): error %.5f\n", s[0], s[0], s[1], (long long)t.node_count(), e);
    assert_true(e < previous);
    previous = e;
  }
  assert_true(previous < 0.01);

  // A uniform grid of the same size, for comparison (this figure weights grazing angles
  // by their cosine, so the grazing-dense theta axes buy little here).
  const BrdfTable uniform =
      tabulate_brdf(BrdfTableKind::kIsotropic,
                    {brdf_uniform_axis(33, 0.0, 0.5 * kPi), brdf_uniform_axis(33, 0.0, 0.5 * kPi), brdf_uniform_axis(49, 0.0, kPi)},
                    iso_f, "ward iso uniform");
  std::printf("    uniform 33 x 33 x 49: error %.5f\n", energy_error(uniform, iso_f, 64, 1500, 5));

  const WardParams aniso = test_ward(0.3, 0.12);
  const BrdfFunction aniso_f = [&](const double* wi, const double* wo) { return ward_brdf(aniso, wi, wo); };
  const int aniso_sizes[][4] = {{9, 13, 9, 13}, {17, 25, 17, 25}, {33, 49, 33, 49}};
  std::printf("  anisotropic Ward (alpha_x 0.3, alpha_y 0.12; uniform axes):\n");
  previous = 1e30;
  for (const auto& s : aniso_sizes) {
    const BrdfTable t = tabulate_brdf(BrdfTableKind::kAnisotropic, brdf_anisotropic_uniform_grid(s[0], s[1], s[2], s[3]),
                                      aniso_f, "ward aniso");
    const double e = energy_error(t, aniso_f, 64, 1500, 6);
    std::printf("    %3d x %3d x %3d x %3d (%8lld nodes): error %.5f\n", s[0], s[1], s[2], s[3], (long long)t.node_count(), e);
    assert_true(e < previous);
    previous = e;
  }
  assert_true(previous < 0.03);
}

// ---------------------------------------------------------------------------
// Kernels

// Every ISA the CPU runs, every width, against the scalar reference (double angles):
// within 1e-6 * sum_k L_k + 4e-6 * max value (brdf_table_eval.h), and bit-identical to
// the same ISA's W = 1. No NaN in any output; 0 for pairs below the horizon.
void BrdfKernels_every_width_matches_reference(void**) {
  std::vector<std::pair<std::string, BrdfTable>> tables;
  const int iso_sizes[4] = {9, 13, 17, 0}, full_sizes[4] = {7, 9, 21, 0}, aniso_sizes[4] = {6, 7, 8, 9};
  tables.emplace_back("random isotropic", random_table(BrdfTableKind::kIsotropic, iso_sizes, 21));
  tables.emplace_back("random isotropic_full", random_table(BrdfTableKind::kIsotropicFull, full_sizes, 22));
  tables.emplace_back("random anisotropic", random_table(BrdfTableKind::kAnisotropic, aniso_sizes, 23));
  const WardParams w = test_ward(0.3, 0.12);
  tables.emplace_back("ward 17x7x17x13",
                      tabulate_brdf(BrdfTableKind::kAnisotropic, brdf_anisotropic_uniform_grid(17, 7, 17, 13),
                                    [&](const double* wi, const double* wo) { return ward_brdf(w, wi, wo); }));
  const WardParams wi_iso = test_ward(0.2, 0.2);
  tables.emplace_back("ward isotropic 24x24x33",
                      tabulate_brdf(BrdfTableKind::kIsotropic, brdf_isotropic_grid(24, 33),
                                    [&](const double* wi, const double* wo) { return ward_brdf(wi_iso, wi, wo); }));
  const std::size_t n = 20011;  // not a multiple of 16: the masked tail runs too
  int isas_run = 0;
  for (const char* isa : kIsas) {
    const BrdfKernels* k = family_kernels(isa, &BatchKernels::brdf);
    if (!k) {
      std::printf("brdf kernels: %s not run (CPU lacks it)\n", isa);
      continue;
    }
    ++isas_run;
    for (auto& [label, table] : tables) {
      const auto L = lipschitz(table);
      const double bound = 1e-6 * (L[0] + L[1] + L[2] + L[3]) + 4e-6 * max_value(table) + 1e-30;
      Pairs one = random_pairs(n, 99);
      k->eval[0](table.view(), one.queries());
      for (int e = 0; e < 4; ++e) {
        if (e > 0 && k->width[e] == k->width[e - 1]) continue;
        Pairs p = random_pairs(n, 99);
        k->eval[e](table.view(), p.queries());
        double worst = 0.0;
        bool same_bits = true;
        for (std::size_t i = 0; i < n; ++i) {
          const float wi[3] = {p.ix[i], p.iy[i], p.iz[i]}, wo[3] = {p.ox[i], p.oy[i], p.oz[i]};
          const auto ref = table.evaluate(wi, wo);
          const float got[3] = {p.r[i], p.g[i], p.b[i]};
          const float got1[3] = {one.r[i], one.g[i], one.b[i]};
          for (int c = 0; c < 3; ++c) {
            assert_false(std::isnan(got[c]));
            worst = std::max(worst, std::fabs(double(got[c]) - ref[c]));
            if (std::memcmp(&got[c], &got1[c], 4) != 0) same_bits = false;
          }
          if (!(wi[2] > 0.0f) || !(wo[2] > 0.0f))
            for (int c = 0; c < 3; ++c) assert_true(got[c] == 0.0f);
        }
        std::printf("brdf kernels: %-6s W=%-2d %-24s max |diff| vs reference %.3g (bound %.3g)%s\n", k->isa_name,
                    k->width[e], label.c_str(), worst, bound, same_bits ? ", same bits as W=1" : "");
        assert_true(worst <= bound);
        assert_true(same_bits);
      }
    }
  }
  assert_true(isas_run >= 1);
}

// The binary search for lanes exactly on grid values, below the first value, above the
// last, at +-inf and NaN, for every ISA and width: the result is the (clamped) node's
// value, bit for bit (t = 0 or 1 exactly, and lerp returns the node exactly there).
void BrdfKernels_search_on_grid_values_and_ends(void**) {
  const int sizes[3][4] = {{2, 3, 17, 0}, {16, 9, 5, 0}, {3, 5, 2, 33}};
  const BrdfTableKind kinds[3] = {BrdfTableKind::kIsotropic, BrdfTableKind::kIsotropicFull, BrdfTableKind::kAnisotropic};
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  for (int t = 0; t < 3; ++t) {
    const BrdfTable table = random_table(kinds[t], sizes[t], 40u + unsigned(t));
    const int count = table.axis_count();
    // Per lane and axis: a node value, or a value beyond an end (which clamps to it).
    std::mt19937 rng(7 + t);
    const std::size_t n = 4133;
    std::vector<float> coord[4];
    std::vector<double> clamped[4];
    for (int k = 0; k < count; ++k) {
      const std::vector<float>& a = table.axis(k);
      std::uniform_int_distribution<int> pick(0, int(a.size()) - 1), special(0, 9);
      for (std::size_t i = 0; i < n; ++i) {
        const int s = special(rng);
        float x;
        double c;
        if (s == 0) x = -1.0f, c = a.front();
        else if (s == 1) x = std::nextafter(a.front(), -inf), c = a.front();
        else if (s == 2) x = a.back() + 1.0f, c = a.back();
        else if (s == 3) x = inf, c = a.back();
        else if (s == 4) x = -inf, c = a.front();
        else if (s == 5) x = nan, c = a.front();
        else if (s == 6) x = a.back(), c = a.back();
        else if (s == 7) x = a.front(), c = a.front();
        else {
          const int j = pick(rng);
          x = a[std::size_t(j)];
          c = x;
        }
        coord[k].push_back(x);
        clamped[k].push_back(c);
      }
    }
    for (const char* isa : kIsas) {
      const BrdfKernels* k = family_kernels(isa, &BatchKernels::brdf);
      if (!k) continue;
      for (int e = 0; e < 4; ++e) {
        if (e > 0 && k->width[e] == k->width[e - 1]) continue;
        std::vector<float> r(n), g(n), b(n);
        BrdfCoordQueries q;
        for (int j = 0; j < count; ++j) q.coord[j] = coord[j].data();
        q.r = r.data(), q.g = g.data(), q.b = b.data(), q.count = n;
        k->eval_coord[e](table.view(), q);
        for (std::size_t i = 0; i < n; ++i) {
          double c[4] = {0, 0, 0, 0};
          for (int j = 0; j < count; ++j) c[j] = clamped[j][i];
          const auto ref = table.evaluate_angles(c);
          assert_true(double(r[i]) == ref[0] && double(g[i]) == ref[1] && double(b[i]) == ref[2]);
        }
      }
    }
    std::string dims;
    for (int k = 0; k < count; ++k) {
      if (k > 0) dims += 'x';
      dims += std::to_string(sizes[t][k]);
    }
    std::printf("search: %s table %s: node values exact for every ISA and width, ends clamp\n",
                brdf_kind_name(kinds[t]), dims.c_str());
  }
}

// ---------------------------------------------------------------------------
// Energy

void check_energy(const BrdfTable& t, const char* label, bool print = true) {
  const BrdfTable::MaxAlbedo m = t.max_albedo();
  if (print) std::printf("energy: %-34s max directional albedo %.5f\n", label, m.value);
  assert_true(m.value <= 1.0 + kBrdfAlbedoTolerance);
}

// Generated tables conserve energy; the exact albedo of the interpolant agrees with a
// brute-force quadrature of evaluate() (printed), and a Lambert table's albedo is its
// reflectance to rounding.
void BrdfTable_generated_tables_conserve_energy(void**) {
  LambertParams lambert;
  lambert.albedo[0] = 0.9, lambert.albedo[1] = 0.5, lambert.albedo[2] = 0.1;
  const BrdfTable lt = tabulate_brdf(BrdfTableKind::kIsotropic, brdf_isotropic_grid(7, 9),
                                     [&](const double* wi, const double* wo) { return lambert_brdf(lambert, wi, wo); });
  for (int64_t n = 0; n < lt.incident_node_count(); ++n)
    for (int c = 0; c < 3; ++c) assert_true(std::fabs(lt.incident_node_albedo(n)[c] - lambert.albedo[c]) < 1e-6);
  check_energy(lt, "lambert (0.9, 0.5, 0.1)");

  PhongReferenceParams phong;
  const BrdfTable pt = tabulate_brdf(BrdfTableKind::kIsotropic, brdf_isotropic_grid(33, 65),
                                     [&](const double* wi, const double* wo) { return phong_reference_brdf(phong, wi, wo); });
  check_energy(pt, "phong kd 0.5 ks 0.3 n 20");
  const WardParams iso = test_ward(0.25, 0.25), aniso = test_ward(0.3, 0.12);
  const BrdfTable wt = tabulate_brdf(BrdfTableKind::kIsotropic, brdf_isotropic_grid(33, 49),
                                     [&](const double* wi, const double* wo) { return ward_brdf(iso, wi, wo); });
  check_energy(wt, "ward isotropic 33x33x49");
  const BrdfTable at = tabulate_brdf(BrdfTableKind::kAnisotropic, brdf_anisotropic_uniform_grid(17, 7, 17, 13),
                                     [&](const double* wi, const double* wo) { return ward_brdf(aniso, wi, wo); });
  check_energy(at, "ward anisotropic 17x7x17x13");

  // The exact albedo against brute force, at a few incident directions.
  double worst = 0.0;
  for (const BrdfTable* t : {&pt, &wt, &at})
    for (double theta : {0.0, 0.4, 0.9, 1.3, 1.55}) {
      const double wi[3] = {std::sin(theta) * std::cos(0.7), std::sin(theta) * std::sin(0.7), std::cos(theta)};
      const auto exact = t->directional_albedo(wi);
      const auto brute = brute_force_albedo(*t, wi, 400, 800);
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(exact[c] - brute[c]));
    }
  std::printf("energy: exact albedo of the interpolant vs midpoint quadrature (400 x 800): max |diff| %.2e\n", worst);
  assert_true(worst < 2e-3);
}

// Every table made from tests/data/brdf: the 100 SGD and 100 ABC MERL fits and the
// Spectralon pBSDF. The importers renormalize (brdf_file.h); the result conserves
// energy at every incident direction.
void BrdfTable_data_tables_conserve_energy(void**) {
  const std::string dir = data_dir();
  for (const char* csv : {"merl_sgd_fits.csv", "merl_abc_fits.csv"}) {
    const std::vector<ImportedBrdf> tables = load_merl_fit_tables(dir + "/merl_fits/" + csv);
    assert_int_equal(tables.size(), 100);
    int scaled = 0;
    double largest = 0.0, largest_after = 0.0;
    std::string worst_name;
    for (const ImportedBrdf& t : tables) {
      check_energy(*t.table, t.name.c_str(), false);
      if (t.energy.slices_scaled > 0) ++scaled;
      if (t.energy.largest_albedo > largest) {
        largest = t.energy.largest_albedo;
        worst_name = t.name;
      }
      largest_after = std::max(largest_after, t.table->max_albedo().value);
    }
    std::printf("energy: %s: 100 tables (24x24x33), %d renormalized (largest albedo before %.3f, %s), max after %.6f\n",
                csv, scaled, largest, worst_name.c_str(), largest_after);
  }
  const PbsdfData p = read_pbsdf_file(dir + "/pbsdf/spectralon_lowres.pbsdf");
  const ImportedBrdf spectralon = pbsdf_table(p, "spectralon_lowres");
  check_energy(*spectralon.table, "spectralon_lowres (pbsdf, 19x19x37)");
  const double normal[3] = {0.0, 0.0, 1.0};
  const auto a0 = spectralon.table->directional_albedo(normal);
  std::printf("energy: spectralon albedo at normal incidence %.3f %.3f %.3f; largest before renormalization %.3f (%lld slices scaled)\n",
              a0[0], a0[1], a0[2], spectralon.energy.largest_albedo, (long long)spectralon.energy.slices_scaled);
}

// A coray file whose table reflects more than it receives is rejected by default and
// renormalized on request.
void BrdfFile_energy_policy(void**) {
  LambertParams hot;
  hot.albedo[0] = hot.albedo[1] = hot.albedo[2] = 1.2;
  const BrdfTable t = tabulate_brdf(BrdfTableKind::kIsotropic, brdf_isotropic_grid(5, 5),
                                    [&](const double* wi, const double* wo) { return lambert_brdf(hot, wi, wo); }, "hot");
  const std::string bytes = brdf_table_to_binary(t);
  assert_true(throws_parse_error(bytes, "reflects more energy"));
  const BrdfTable fixed = parse_brdf_table(bytes, "test.cbrdf", BrdfEnergyPolicy::kRenormalize);
  const double m = fixed.max_albedo().value;
  std::printf("energy policy: albedo 1.2 rejected by default; renormalized to %.7f\n", m);
  assert_true(m <= 1.0 && m > 0.999);
}

// ---------------------------------------------------------------------------
// Files

void assert_same_table(const BrdfTable& a, const BrdfTable& b) {
  assert_true(a.kind() == b.kind());
  assert_true(a.name() == b.name());
  for (int k = 0; k < a.axis_count(); ++k) assert_true(a.axis(k) == b.axis(k));
  const std::vector<float> ra = a.rgb(), rb = b.rgb();
  assert_int_equal(ra.size(), rb.size());
  assert_true(std::memcmp(ra.data(), rb.data(), ra.size() * 4) == 0);
}

void BrdfFile_round_trip_binary_and_text(void**) {
  const int iso[4] = {4, 5, 6, 0}, full[4] = {3, 4, 9, 0}, aniso[4] = {3, 4, 5, 6};
  const std::string dir = std::string(CORAY_BINARY_DIR) + "/brdf_test_files";
  std::filesystem::create_directories(dir);
  int i = 0;
  for (const BrdfTable& t : {random_table(BrdfTableKind::kIsotropic, iso, 51, 0.2f),
                             random_table(BrdfTableKind::kIsotropicFull, full, 52, 0.2f),
                             random_table(BrdfTableKind::kAnisotropic, aniso, 53, 0.2f)}) {
    assert_same_table(t, parse_brdf_table(brdf_table_to_binary(t), "mem.cbrdf"));
    assert_same_table(t, parse_brdf_table(brdf_table_to_text(t), "mem.txt"));
    const std::string bin = dir + "/t" + std::to_string(i) + ".cbrdf", txt = dir + "/t" + std::to_string(i) + ".txt";
    write_brdf_file(bin, t, BrdfFileFormat::kBinary);
    write_brdf_file(txt, t, BrdfFileFormat::kText);
    assert_same_table(t, read_brdf_file(bin));
    assert_same_table(t, read_brdf_file(txt));
    ++i;
  }
  // Generated Ward, with a name.
  const WardParams w = test_ward(0.3, 0.12);
  const BrdfTable ward = tabulate_brdf(BrdfTableKind::kAnisotropic, brdf_anisotropic_uniform_grid(17, 7, 17, 13),
                                       [&](const double* wi, const double* wo) { return ward_brdf(w, wi, wo); },
                                       "ward ax=0.3 ay=0.12");
  const std::string bytes = brdf_table_to_binary(ward);
  assert_same_table(ward, parse_brdf_table(bytes, "ward.cbrdf"));
  assert_same_table(ward, parse_brdf_table(brdf_table_to_text(ward), "ward.txt"));
  std::printf("files: binary and text round trips bit-exact (ward 17x7x17x13: %zu bytes binary)\n", bytes.size());
  // A missing file is an io error.
  try {
    (void)read_brdf_file(dir + "/does_not_exist.cbrdf");
    fail();
  } catch (const SceneFileError& e) {
    assert_true(e.kind() == SceneFileError::Kind::kIo);
  }
}

// Byte offsets of the binary layout (see docs/brdf_format.md).
void put_u32(std::string& s, std::size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + std::size_t(i)] = char((v >> (8 * i)) & 0xffu);
}
void put_f32(std::string& s, std::size_t at, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  put_u32(s, at, u);
}

void BrdfFile_malformed_files_rejected(void**) {
  const int sizes[4] = {3, 4, 5, 0};
  const BrdfTable t = random_table(BrdfTableKind::kIsotropic, sizes, 61, 0.2f, "");  // no name
  const std::string good = brdf_table_to_binary(t);
  // Layout: magic 0, version 8, kind 12, axis count 16, sizes 20/24/28, name length 32,
  // axes from 36 (3 + 4 + 5 floats), rgb from 84.
  const std::size_t axes_at = 36, rgb_at = 36 + 4 * 12;
  assert_int_equal(good.size(), rgb_at + 12 * 60);
  // Every truncation.
  for (std::size_t n = 0; n < good.size(); ++n) assert_true(throws_parse_error(good.substr(0, n)));
  assert_true(throws_parse_error(good.substr(0, 50), "truncated"));
  assert_true(throws_parse_error(good + "x", "trailing"));
  std::string s = good;
  s[1] = 'X';
  assert_true(throws_parse_error(s, "not a coray BRDF table"));
  s = good, put_u32(s, 8, 2);
  assert_true(throws_parse_error(s, "byte 8: version 2"));
  s = good, put_u32(s, 12, 7);
  assert_true(throws_parse_error(s, "byte 12: kind 7"));
  s = good, put_u32(s, 16, 4);
  assert_true(throws_parse_error(s, "byte 16: axis count"));
  s = good, put_u32(s, 24, 0x80000000u);
  assert_true(throws_parse_error(s, "byte 24"));
  s = good, put_u32(s, 24, 4097);
  assert_true(throws_parse_error(s, "outside [2, 4096]"));
  s = good, put_u32(s, 20, 4096), put_u32(s, 24, 4096), put_u32(s, 28, 4096);
  assert_true(throws_parse_error(s, "more than"));
  s = good, put_u32(s, 20, 1);
  assert_true(throws_parse_error(s, "byte 20"));
  s = good, put_u32(s, 32, 0xffffffffu);
  assert_true(throws_parse_error(s, "name length"));
  s = good, put_f32(s, axes_at + 4, t.axis(0)[0]);  // axis 0 value 1 = value 0
  assert_true(throws_parse_error(s, "is not greater than"));
  s = good, put_f32(s, axes_at + 4 * 3 + 8, 0.0f);  // axis 1 value 2 below value 1
  assert_true(throws_parse_error(s, "byte 56: axis 1 (theta_out) value 2"));
  s = good, put_f32(s, axes_at, -0.5f);
  assert_true(throws_parse_error(s, "outside [0,"));
  s = good, put_f32(s, axes_at + 4 * 11, 4.0f);  // phi_diff beyond pi
  assert_true(throws_parse_error(s, "outside [0, 3.1415927]"));
  s = good, put_f32(s, rgb_at + 4 * 7, std::numeric_limits<float>::quiet_NaN());
  assert_true(throws_parse_error(s, "rgb value 7 (node 2, g) = nan is not finite"));
  s = good, put_f32(s, rgb_at + 4 * 9, -0.01f);
  assert_true(throws_parse_error(s, "is negative"));
  s = good, put_f32(s, rgb_at, std::numeric_limits<float>::infinity());
  assert_true(throws_parse_error(s, "not finite"));
  s = good, put_f32(s, axes_at + 8, std::numeric_limits<float>::quiet_NaN());
  assert_true(throws_parse_error(s, "outside"));

  // Text.
  const std::string text = brdf_table_to_text(t);
  auto replace_first = [](std::string x, const std::string& from, const std::string& to) {
    const std::size_t p = x.find(from);
    assert_true(p != std::string::npos);
    return x.replace(p, from.size(), to);
  };
  assert_true(throws_parse_error(replace_first(text, "coray_brdf_text 1", "coray_brdf_text 9"), "version"));
  assert_true(throws_parse_error(replace_first(text, "kind isotropic", "kind spherical"), ":3:6: kind 'spherical'"));
  assert_true(throws_parse_error(replace_first(text, "axis theta_out", "axis phi_in"), "is theta_out"));
  assert_true(throws_parse_error(replace_first(text, "axis theta_in 3", "axis theta_in 5000"), "exceeds 4096"));
  assert_true(throws_parse_error(replace_first(text, "axis theta_in 3", "axis theta_in 1"), "not 2 to 4096"));
  assert_true(throws_parse_error(replace_first(text, "data\n", "data\nnan "), "is not finite"));
  assert_true(throws_parse_error(replace_first(text, "data\n", "data\n-1 "), "is negative"));
  assert_true(throws_parse_error(replace_first(text, "data\n", "data\nabc "), "expected an rgb value, got 'abc'"));
  assert_true(throws_parse_error(replace_first(text, "data\n", "data\n1e60 "), "out of the float range"));
  assert_true(throws_parse_error(replace_first(text, "end\n", ""), "unexpected end of file"));
  assert_true(throws_parse_error(text + "0.5\n", "after 'end'"));
  assert_true(throws_parse_error(text.substr(0, text.size() / 2), "unexpected end of file"));
  // Non-monotone text axis: theta_in value 0 (written "0") becomes 1.57, above value 1.
  {
    const std::string first = "axis theta_in 3\n0 ";
    std::string bad = text;
    const std::size_t at = bad.find(first);
    assert_true(at != std::string::npos);
    bad.replace(at + first.size() - 2, 1, "1.57");
    assert_true(throws_parse_error(bad, ":5:6: axis 0 (theta_in) value 1 ="));
  }
  std::printf("files: truncations at every length, bad magic/version/kind/axis count, huge sizes, non-monotone "
              "axes, NaN, inf, negative values, trailing bytes: all rejected with file and position\n");
}

// Random mutations of valid files: either a table (that passes validation) or
// SceneFileError, never another exception and never a crash.
void BrdfFile_mutation_fuzz(void**) {
  const int sizes[4] = {3, 4, 3, 5};
  const BrdfTable t = random_table(BrdfTableKind::kAnisotropic, sizes, 71, 0.1f);
  const std::string seeds[2] = {brdf_table_to_binary(t), brdf_table_to_text(t)};
  std::mt19937 rng(72);
  int accepted = 0, rejected = 0;
  for (int iter = 0; iter < 6000; ++iter) {
    std::string s = seeds[iter % 2];
    const int edits = 1 + int(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % (s.size() + 1);
      switch (rng() % 6) {
        case 0: if (at < s.size()) s[at] = char(rng()); break;
        case 1: if (at < s.size()) s[at] = char(s[at] ^ (1 << (rng() % 8))); break;
        case 2: s.insert(at, 1, char(rng())); break;
        case 3: if (at < s.size()) s.erase(at, 1 + rng() % 8); break;
        case 4: s.resize(at); break;
        default: if (at + 4 <= s.size()) put_u32(s, at, uint32_t(rng())); break;
      }
    }
    try {
      const BrdfTable r = parse_brdf_table(s, "fuzz");
      std::vector<std::vector<float>> axes;
      for (int k = 0; k < r.axis_count(); ++k) axes.push_back(r.axis(k));
      assert_true(BrdfTable::check(r.kind(), axes, r.rgb()).empty());
      assert_true(r.max_albedo().value <= 1.0 + kBrdfAlbedoTolerance);
      ++accepted;
    } catch (const SceneFileError&) {
      ++rejected;
    }
  }
  // The data readers too: CSV and tensor file mutations.
  const std::string dir = data_dir();
  int data_rejected = 0;
  {
    std::ifstream in(dir + "/pbsdf/spectralon_lowres.pbsdf", std::ios::binary);
    if (!in) fail_msg("cannot read %s/pbsdf/spectralon_lowres.pbsdf", dir.c_str());
    const std::string pb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (int iter = 0; iter < 300; ++iter) {
      std::string s = pb;
      const std::size_t at = rng() % 240;  // the header and the field table
      if (rng() % 3 == 0) s.resize(rng() % s.size());
      else put_u32(s, std::min(at, s.size() - 4), uint32_t(rng()));
      try {
        (void)parse_pbsdf(s, "fuzz.pbsdf");
      } catch (const SceneFileError&) {
        ++data_rejected;
      }
    }
  }
  std::printf("fuzz: 6000 mutated tables: %d accepted, %d rejected with SceneFileError; 300 mutated pbsdf: %d rejected\n",
              accepted, rejected, data_rejected);
  assert_true(rejected > 5000);
}

// ---------------------------------------------------------------------------
// Data readers

void BrdfFile_merl_fit_csvs(void**) {
  const std::string dir = data_dir() + "/merl_fits/";
  const std::vector<SgdFit> sgd = read_merl_sgd_fits(dir + "merl_sgd_fits.csv");
  assert_int_equal(sgd.size(), 100);
  assert_string_equal(sgd[0].name.c_str(), "alum-bronze");
  assert_true(sgd[0].rho_d[0] == 0.0478786);
  int empty_other = 0, huge_c = 0;
  for (const SgdFit& f : sgd) {
    if (f.other_name.empty()) ++empty_other;
    for (double c : f.c) huge_c += c >= 1e38 ? 1 : 0;
  }
  assert_int_equal(empty_other, 14);
  assert_true(huge_c > 0);
  const std::vector<AbcFit> abc = read_merl_abc_fits(dir + "merl_abc_fits.csv");
  assert_int_equal(abc.size(), 100);
  assert_true(abc[1].name == "alumina-oxide" && abc[1].ior == 1.437706);
  std::printf("merl fits: 100 SGD rows (%d without other_name, %d channels with c = 1e38), 100 ABC rows\n", empty_other,
              huge_c);
  // The models match dj_brdf's formulas at one configuration computed by hand:
  // SGD alum-bronze red at normal incidence and view: theta_h = 0, cos_d = 1.
  const double n[3] = {0.0, 0.0, 1.0};
  const SgdFit& ab = sgd[0];
  const double d0 = ab.kap[0] * std::exp(-ab.alpha[0]) / (kPi * std::pow(ab.alpha[0], ab.p[0]));
  const double g1 = std::clamp(1.0 + ab.lambda[0] * (1.0 - std::exp(ab.c[0] * std::pow(std::max(0.0, -ab.theta0[0]), ab.k[0]))), 0.0, 1.0);
  const double expect = (ab.rho_d[0] + ab.rho_s[0] * (ab.f0[0] - ab.f1[0]) * d0 * g1 * g1) / kPi;
  assert_true(std::fabs(sgd_brdf(ab, n, n)[0] - expect) <= 1e-12 * expect);

  // Malformed CSVs name the line and column.
  const std::string bad = std::string(CORAY_BINARY_DIR) + "/brdf_test_files/bad.csv";
  std::filesystem::create_directories(std::string(CORAY_BINARY_DIR) + "/brdf_test_files");
  {
    std::ifstream in(dir + "merl_abc_fits.csv");
    std::string csv((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    csv.replace(csv.find("0.024514"), 8, "zero.024");
    std::ofstream(bad) << csv;
  }
  try {
    (void)read_merl_abc_fits(bad);
    fail();
  } catch (const SceneFileError& e) {
    std::printf("merl fits: malformed: %s\n", e.what());
    assert_true(std::strstr(e.what(), "bad.csv:2: column 'kD_r' = 'zero.024' is not a number") != nullptr);
  }
  try {
    (void)read_merl_sgd_fits(dir + "merl_abc_fits.csv");
    fail();
  } catch (const SceneFileError& e) {
    assert_true(std::strstr(e.what(), "column 2 is 'kD_r', expected 'other_name'") != nullptr);
  }
}

void BrdfFile_pbsdf_reader(void**) {
  const std::string path = data_dir() + "/pbsdf/spectralon_lowres.pbsdf";
  const PbsdfData p = read_pbsdf_file(path);
  assert_int_equal(p.phi_d.size(), 22);
  assert_int_equal(p.theta_d.size(), 9);
  assert_int_equal(p.theta_h.size(), 9);
  assert_int_equal(p.wavelengths.size(), 5);
  assert_false(p.grids_stored);
  assert_true(p.wavelengths[0] == 450.0f && p.wavelengths[4] == 650.0f);
  const float expect[5] = {0.2224f, 0.2277f, 0.2174f, 0.2214f, 0.2237f};  // SOURCES.md
  for (int w = 0; w < 5; ++w) assert_true(std::fabs(p.m00_at(0, 0, 0, std::size_t(w)) - expect[w]) < 1e-4f);
  float lo = 1e30f, hi = 0.0f;
  for (float v : p.m00) lo = std::min(lo, v), hi = std::max(hi, v);
  std::printf("pbsdf: 22 x 9 x 9 x 5 Mueller matrices, grids not stored (assumed uniform), M00 in [%.4g, %.4g]\n", lo, hi);
  assert_true(lo >= 0.0f && std::fabs(hi - 7.24f) < 0.01f);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(BrdfTable_interpolation_exact_at_nodes),
      cmocka_unit_test(BrdfTable_error_against_ward_falls_with_resolution),
      cmocka_unit_test(BrdfKernels_every_width_matches_reference),
      cmocka_unit_test(BrdfKernels_search_on_grid_values_and_ends),
      cmocka_unit_test(BrdfTable_generated_tables_conserve_energy),
      cmocka_unit_test(BrdfTable_data_tables_conserve_energy),
      cmocka_unit_test(BrdfFile_energy_policy),
      cmocka_unit_test(BrdfFile_round_trip_binary_and_text),
      cmocka_unit_test(BrdfFile_malformed_files_rejected),
      cmocka_unit_test(BrdfFile_mutation_fuzz),
      cmocka_unit_test(BrdfFile_merl_fit_csvs),
      cmocka_unit_test(BrdfFile_pbsdf_reader),
  };
  // CORAY_TEST_FILTER=BrdfFile_* runs a subset (cmocka's glob).
  if (const char* filter = std::getenv("CORAY_TEST_FILTER")) cmocka_set_test_filter(filter);
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
