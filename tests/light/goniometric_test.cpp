// Goniometric distributions (src/light/goniometric.h) and their packet lookup
// (goniometric_eval.h through the per-ISA tables of kernels/batch_kernels.h): exact
// candela at the grid angles, bilinear between them, the symmetry expansion against
// explicit data, the flux of the 12 real files against tests/data/SOURCES.md, the
// branch-free binary search on irregular grids, every ISA and width against the
// scalar reference within the bound that fast_acos / fast_atan2 imply, orientation.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "test_util.h"
#include "isa_kernel_lookup.h"

#include "io/ies_file.h"
#include "kernels/batch_kernels.h"

using namespace coray;

namespace {

const std::string kIesDir = coray_test_data_path("ies");
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

bool have_data() {
  if (std::filesystem::is_directory(kIesDir)) return true;
  std::printf("ies data folder %s absent: real-file cases not run\n", kIesDir.c_str());
  return false;
}

// Flux figures of SOURCES.md section 1: the cross-check integrator's, and the stated
// ones where the file or the manufacturer gives one (0 where none).
struct FluxReference {
  const char* file;
  double cross_check;
  double stated;
};
const FluxReference kFiles[] = {
    {"erco_lm63-1986_double_focus_downlight.ies", 1305.2, 1300.6},  // LOR 0.5912 x 2200 lm
    {"erco_lm63-1986_chm70_par38_display.ies", 4055.8, 0},
    {"lithonia_iesna91_hqm_lamphead.ies", 33.15, 0},
    {"halo_iesna91_recessed.ies", 796.5, 0},
    {"infinity_lm63-1995_tight_focused.ies", 6522.4, 0},
    {"qssi_lm63-1995_area_light.ies", 28338, 0},
    {"hewilliams_lm63-1995_overhead_8lamps.ies", 37031, 0},
    {"erco_lm63-2002_medium_scatter.ies", 707.5, 0},
    {"hewilliams_lm63-2002_bollard.ies", 2553.5, 0},
    {"interlight_lm63-2002_highbay_ovni_absolute.ies", 5300.8, 5300},  // "5300LM" in the name
    {"aec_lm63-2002_italo1_absolute.ies", 10579.9, 0},
    {"roadway_lm63-1995_os8988_60w.ies", 9155.4, 9155.7},
};

const char* kIsas[] = {"scalar", "sse4", "avx2", "avx512"};

// The file's value times its factors, in double, rounded once: what the grid holds.
float expected_candela(const IesProfile& p, int h, int v) {
  const double scale = p.candela_multiplier * p.ballast_factor * (p.version <= IesVersion::kLm63_1995 ? p.ballast_lamp_field : 1.0);
  return float(p.candela[std::size_t(h) * p.vertical_deg.size() + v] * scale);
}

// The horizontal angle of the file's own rows that phi (in [0, 360]) reads through the
// symmetry (independent of the expansion in goniometric.cpp).
double mirrored_phi(HorizontalSymmetry s, double phi) {
  switch (s) {
    case HorizontalSymmetry::kAxial: return 0.0;
    case HorizontalSymmetry::kQuadrant: {
      double p = phi > 180.0 ? phi - 180.0 : phi;
      return p > 90.0 ? 180.0 - p : p;
    }
    case HorizontalSymmetry::kBilateral0_180: return phi > 180.0 ? 360.0 - phi : phi;
    case HorizontalSymmetry::kBilateral90_270: return phi < 90.0 ? 180.0 - phi : (phi > 270.0 ? 540.0 - phi : phi);
    case HorizontalSymmetry::kNone: return phi;
  }
  return phi;
}

// Bilinear on the file's grid, in double (linear search); phi on the closed range of
// the file's angles (a 0-360 file not ending at 360 closes with its 0 row).
double file_bilinear(const IesProfile& p, double theta, double phi) {
  const std::vector<float>& v = p.vertical_deg;
  std::vector<double> h(p.horizontal_deg.begin(), p.horizontal_deg.end());
  std::vector<int> row(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) row[i] = int(i);
  if (p.symmetry == HorizontalSymmetry::kNone && h.back() < 360.0) {
    h.push_back(360.0);
    row.push_back(0);
  }
  if (theta < v.front() || theta > v.back()) return 0.0;
  const auto cell = [](const auto& a, double x, std::size_t& i, double& t) {
    i = 0;
    while (i + 2 < a.size() && !(x < double(a[i + 1]))) ++i;
    t = a.size() < 2 ? 0.0 : (x - a[i]) / (double(a[i + 1]) - a[i]);
  };
  std::size_t i, j = 0;
  double t, s = 0.0;
  cell(v, theta, i, t);
  if (h.size() > 1) cell(h, phi, j, s);
  const double scale = p.candela_multiplier * p.ballast_factor * (p.version <= IesVersion::kLm63_1995 ? p.ballast_lamp_field : 1.0);
  const std::size_t nv = v.size();
  auto c = [&](std::size_t hh, std::size_t vv) { return double(float(p.candela[std::size_t(row[hh]) * nv + vv] * scale)); };
  const std::size_t j1 = h.size() > 1 ? j + 1 : j;
  return (1 - s) * ((1 - t) * c(j, i) + t * c(j, i + 1)) + s * ((1 - t) * c(j1, i) + t * c(j1, i + 1));
}

struct Loaded {
  IesProfile profile;
  GoniometricDistribution dist;
};

std::vector<Loaded> load_all() {
  std::vector<Loaded> all;
  for (const FluxReference& f : kFiles) {
    IesProfile p = read_ies_file(kIesDir + "/" + f.file);
    GoniometricDistribution d = goniometric_distribution(p);
    all.push_back({std::move(p), std::move(d)});
  }
  return all;
}

// ---------------------------------------------------------------------------

void Goniometric_exact_values_at_the_grid_angles(void**) {
  if (!have_data()) fail_msg("shared test data not found (ies)");
  const std::vector<Loaded> all = load_all();
  for (const Loaded& l : all) {
    const IesProfile& p = l.profile;
    const GoniometricDistribution& d = l.dist;
    std::vector<float> theta, phi, want;
    for (std::size_t h = 0; h < p.horizontal_deg.size(); ++h)
      for (std::size_t v = 0; v < p.vertical_deg.size(); ++v) {
        const float c = expected_candela(p, int(h), int(v));
        const double a = p.horizontal_deg[h];
        // The file's angle and every angle the symmetry maps onto it.
        std::vector<double> images = {a};
        switch (p.symmetry) {
          case HorizontalSymmetry::kAxial: images = {0.0, 45.0, 90.0, 180.0, 271.5, 360.0}; break;
          case HorizontalSymmetry::kQuadrant: images = {a, 180.0 - a, 180.0 + a, 360.0 - a}; break;
          case HorizontalSymmetry::kBilateral0_180: images = {a, 360.0 - a}; break;
          case HorizontalSymmetry::kBilateral90_270: images = {a, a <= 180 ? 180.0 - a : 540.0 - a}; break;
          case HorizontalSymmetry::kNone: break;
        }
        for (double img : images) {
          img = double(float(img));  // the expansion stores float(mirrored angle)
          const float got = d.intensity(p.vertical_deg[v], img);
          if (got != c) std::printf("%s: h %g (image %g) v %g: %.9g, want %.9g\n", p.name.c_str(), a, img, p.vertical_deg[v], got, c);
          assert_true(got == c);
          theta.push_back(p.vertical_deg[v]);
          phi.push_back(float(img));
          want.push_back(c);
        }
      }
    // The same grid angles through every ISA and width: exact too.
    for (const char* isa : kIsas) {
      const GoniometricKernels* k = family_kernels(isa, &BatchKernels::goniometric);
      if (!k) continue;
      for (int e = 0; e < 4; ++e) {
        std::vector<float> got(theta.size(), -1.0f);
        k->intensity_deg[e](d.view(), GoniometricAngleQueries{theta.data(), phi.data(), got.data(), got.size()});
        for (std::size_t i = 0; i < got.size(); ++i) {
          if (got[i] != want[i])
            std::printf("%s %s W=%d: theta %g phi %g: %.9g, want %.9g\n", p.name.c_str(), isa, k->width[e], theta[i], phi[i], got[i], want[i]);
          assert_true(got[i] == want[i]);
        }
      }
    }
    // Outside the vertical range: 0.
    if (p.vertical_deg.back() < 180.0f) assert_true(d.intensity(p.vertical_deg.back() + 0.01, 10.0) == 0.0f);
  }
  std::printf("grid angles of %zu files: every value exact (scalar reference and every ISA/width)\n", all.size());
}

void Goniometric_bilinear_between_grid_angles(void**) {
  if (!have_data()) fail_msg("shared test data not found (ies)");
  const std::vector<Loaded> all = load_all();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Loaded& l : all) {
    const IesProfile& p = l.profile;
    const GoniometricDistribution& d = l.dist;
    const double tol = 1e-6 * d.intensity_max();
    double worst = 0.0, worst_kernel = 0.0;
    std::vector<float> theta, phi, want;
    for (int n = 0; n < 4000; ++n) {
      // Cell midpoints for the first quarter, random points after.
      const std::size_t v = rng() % (p.vertical_deg.size() - 1);
      const double tv = n < 1000 ? 0.5 : unit(rng);
      const double th = p.vertical_deg[v] + tv * (double(p.vertical_deg[v + 1]) - p.vertical_deg[v]);
      const double ph = 360.0 * unit(rng);
      const double ref = file_bilinear(p, th, mirrored_phi(p.symmetry, ph));
      worst = std::max(worst, std::fabs(d.intensity(th, ph) - ref));
      theta.push_back(float(th));
      phi.push_back(float(ph));
      want.push_back(float(file_bilinear(p, float(th), mirrored_phi(p.symmetry, float(ph)))));
    }
    assert_true(worst <= tol);
    for (const char* isa : kIsas) {
      const GoniometricKernels* k = family_kernels(isa, &BatchKernels::goniometric);
      if (!k) continue;
      for (int e = 0; e < 4; ++e) {
        std::vector<float> got(theta.size());
        k->intensity_deg[e](d.view(), GoniometricAngleQueries{theta.data(), phi.data(), got.data(), got.size()});
        for (std::size_t i = 0; i < got.size(); ++i) worst_kernel = std::max(worst_kernel, double(std::fabs(got[i] - want[i])));
      }
    }
    std::printf("%-48s bilinear: reference %.2g cd, kernels %.2g cd off the file's bilinear (bound %.2g = 1e-6 I_max)\n",
                p.name.substr(p.name.rfind('/') + 1).c_str(), worst, worst_kernel, tol);
    assert_true(worst_kernel <= tol);
  }
}

// Explicit 0-360 data against each symmetry: the same function, the same flux.
void Goniometric_symmetry_expansion_equals_explicit_data(void**) {
  const std::vector<float> vertical = {0, 10, 35, 60, 90, 120, 180};
  auto value = [](float v, float h) { return 100.0 + 3.0 * v + 0.7 * h + 0.01 * v * h; };  // on the source rows
  struct Case {
    HorizontalSymmetry symmetry;
    std::vector<float> horizontal;
  };
  const Case cases[] = {
      {HorizontalSymmetry::kAxial, {0}},
      {HorizontalSymmetry::kQuadrant, {0, 20, 45, 90}},
      {HorizontalSymmetry::kBilateral0_180, {0, 30, 90, 150, 180}},
      {HorizontalSymmetry::kBilateral90_270, {90, 135, 180, 250, 270}},
      {HorizontalSymmetry::kBilateral90_270, {90, 135, 225, 270}},  // no 180 row: interpolated
      {HorizontalSymmetry::kNone, {0, 60, 120, 200, 300}},          // closed over 360 by the 0 row
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> th(0.0, 180.0), ph(0.0, 360.0);
  for (const Case& c : cases) {
    PhotometricWeb web;
    web.vertical_deg = vertical;
    web.horizontal_deg = c.horizontal;
    for (float h : c.horizontal)
      for (float v : vertical) web.candela.push_back(value(v, h));
    web.scale = 1.5;
    const GoniometricDistribution d(web);
    assert_int_equal(int(d.symmetry()), int(c.symmetry));
    assert_true(d.horizontal_deg().front() == 0.0f && d.horizontal_deg().back() == 360.0f);
    // Explicit: the expanded angles, each row read from the source through the
    // symmetry (bilinear on the source rows where the mirror falls between them).
    IesProfile src;
    src.vertical_deg = vertical;
    src.horizontal_deg = c.horizontal;
    src.candela = web.candela;
    src.candela_multiplier = 1.5;
    src.symmetry = c.symmetry;
    src.version = IesVersion::kLm63_2002;
    PhotometricWeb explicit_web;
    explicit_web.vertical_deg = vertical;
    explicit_web.horizontal_deg = d.horizontal_deg();
    for (float h : d.horizontal_deg())
      for (float v : vertical) explicit_web.candela.push_back(file_bilinear(src, v, mirrored_phi(c.symmetry, h)));
    const GoniometricDistribution e(explicit_web);
    assert_int_equal(int(e.symmetry()), int(HorizontalSymmetry::kNone));
    double worst = 0.0;
    for (int n = 0; n < 20000; ++n) {
      const double t = th(rng), p = ph(rng);
      worst = std::max(worst, double(std::fabs(d.intensity(t, p) - e.intensity(t, p))));
      const double mirror = double(std::fabs(d.intensity(t, p) - file_bilinear(src, t, mirrored_phi(c.symmetry, p))));
      worst = std::max(worst, mirror);
    }
    const double flux_diff = std::fabs(d.total_flux_lumens() - e.total_flux_lumens()) / e.total_flux_lumens();
    std::printf("symmetry %-20s (%zu rows -> %zu): max |symmetric - explicit| %.2g cd, flux %.6f vs %.6f lm\n",
                horizontal_symmetry_name(c.symmetry), c.horizontal.size(), d.horizontal_deg().size(), worst, d.total_flux_lumens(),
                e.total_flux_lumens());
    assert_true(worst <= 1e-6 * d.intensity_max());  // float storage of the products
    assert_true(flux_diff <= 1e-6);
  }
}

// ---------------------------------------------------------------------------
// Flux

// The midpoint rule on a fine (theta, phi) grid of the scalar reference: an
// independent check of the closed form.
double numeric_flux(const GoniometricDistribution& d, int n_theta, int n_phi) {
  double sum = 0.0;
  const double dt = 180.0 / n_theta, dp = 360.0 / n_phi;
  for (int i = 0; i < n_theta; ++i) {
    const double t = (i + 0.5) * dt;
    double ring = 0.0;
    for (int j = 0; j < n_phi; ++j) ring += d.intensity(t, (j + 0.5) * dp);
    sum += ring * std::sin(t * kDeg);
  }
  return sum * dt * kDeg * dp * kDeg;
}

void Goniometric_flux_of_the_real_files_against_sources_md(void**) {
  if (!have_data()) fail_msg("shared test data not found (ies)");
  std::printf("%-48s %12s %12s %8s %10s %8s %12s %8s\n", "file", "flux (lm)", "cross-check", "diff", "stated", "diff",
              "midpoint", "diff");
  for (const FluxReference& f : kFiles) {
    const IesProfile p = read_ies_file(kIesDir + "/" + f.file);
    const GoniometricDistribution d = goniometric_distribution(p);
    const double flux = d.total_flux_lumens();
    const double cross = (flux - f.cross_check) / f.cross_check;
    const double stated = f.stated > 0 ? (flux - f.stated) / f.stated : 0.0;
    const double mid = numeric_flux(d, 1440, p.horizontal_deg.size() == 1 ? 4 : 720);
    const double mid_diff = (flux - mid) / flux;
    char stated_text[32] = "-", stated_diff[32] = "";
    if (f.stated > 0) {
      std::snprintf(stated_text, sizeof stated_text, "%.1f", f.stated);
      std::snprintf(stated_diff, sizeof stated_diff, "%+.3f%%", 100 * stated);
    }
    std::printf("%-48s %12.2f %12.2f %+7.3f%% %10s %8s %12.2f %+.0e\n", f.file, flux, f.cross_check, 100 * cross, stated_text,
                stated_diff, mid, mid_diff);
    assert_true(std::fabs(cross) <= 0.005);
    assert_true(std::fabs(stated) <= 0.005);
    assert_true(std::fabs(mid_diff) <= 2e-3);
    // Relative photometry: the luminaire cannot give more than its lamps' lumens.
    if (!p.absolute_photometry()) assert_true(flux <= p.lamp_count * p.lumens_per_lamp * 1.001);
  }
}

void Goniometric_flux_of_analytic_distributions(void**) {
  // Uniform 1 cd over the sphere: 4 pi lm, exactly (the closed form is exact for a
  // bilinear distribution, constant included).
  PhotometricWeb uniform;
  uniform.vertical_deg = {0, 7.5, 90, 91, 180};
  uniform.horizontal_deg = {0};
  uniform.candela.assign(5, 1.0);
  const double four_pi = 4.0 * kPi;
  const double u = GoniometricDistribution(uniform).total_flux_lumens();
  assert_true(std::fabs(u - four_pi) <= 1e-12 * four_pi);
  // The lower hemisphere only: 2 pi.
  uniform.vertical_deg = {0, 45, 90};
  uniform.candela.assign(3, 1.0);
  assert_true(std::fabs(GoniometricDistribution(uniform).total_flux_lumens() - 2 * kPi) <= 1e-12);
  // A function linear in theta is bilinear: I = theta (radians) over [0, pi] gives
  // int theta sin theta = pi, times 2 pi.
  PhotometricWeb ramp;
  ramp.vertical_deg = {0, 30, 100, 180};
  ramp.horizontal_deg = {0, 90};
  for (int h = 0; h < 2; ++h)
    for (float v : ramp.vertical_deg) ramp.candela.push_back(v * kDeg);
  const double r = GoniometricDistribution(ramp).total_flux_lumens();
  std::printf("analytic flux: uniform %.15f (4 pi %.15f), theta ramp %.12f (2 pi^2 %.12f)\n", u, four_pi, r, 2 * kPi * kPi);
  assert_true(std::fabs(r - 2 * kPi * kPi) <= 1e-6 * r);  // float storage of the candela
  // A Lambertian downlight I0 cos(theta) sampled every 0.5 degree: pi I0 within the
  // bilinear interpolation's error (the chord under a concave curve).
  PhotometricWeb lambert;
  for (int i = 0; i <= 180; ++i) lambert.vertical_deg.push_back(0.5f * i);
  lambert.horizontal_deg = {0};
  for (float v : lambert.vertical_deg) lambert.candela.push_back(1000.0 * std::cos(v * kDeg));
  const double lf = GoniometricDistribution(lambert).total_flux_lumens();
  assert_true(std::fabs(lf - 1000.0 * kPi) <= 1e-4 * lf);
}

// ---------------------------------------------------------------------------
// The cell search

// An angle array padded as GoniometricView wants it: +inf up to the power of two.
std::vector<float> padded(const std::vector<float>& a, int& first_step) {
  int p = 1;
  while (p < int(a.size())) p *= 2;
  first_step = p / 2;
  std::vector<float> out(std::size_t(p) + 1, INFINITY);
  std::copy(a.begin(), a.end(), out.begin());
  return out;
}

void Goniometric_binary_search_on_irregular_grids(void**) {
  std::mt19937 rng(3);
  std::vector<std::vector<float>> grids = {
      {0, 180},
      {0, 90, 180},
      {0, 0.5f, 1, 2.5f, 5, 10, 10.25f, 45, 90, 135, 179.5f, 180},
      {0, 360},
      {0, 5, 15, 25, 35, 45, 47.5f, 50, 52.5f, 55, 90, 92.5f, 95, 105, 180, 185, 270, 355, 360},
  };
  for (int n : {3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 32, 33, 64, 65, 73, 361, 722}) {  // around powers of two
    // Random steps (ratios up to 100) scaled to span [0, 180] or [0, 360].
    std::uniform_real_distribution<double> step(0.01, 1.0);
    std::vector<double> s = {0.0};
    for (int i = 1; i < n; ++i) s.push_back(s.back() + step(rng));
    const double span = n % 2 ? 180.0 : 360.0;
    std::vector<float> g;
    for (double v : s) g.push_back(float(v * span / s.back()));
    g.back() = float(span);
    grids.push_back(g);
  }
  int lanes = 0;
  for (const auto& g : grids) {
    int first_step;
    const std::vector<float> a = padded(g, first_step);
    std::vector<float> x;
    for (std::size_t i = 0; i < g.size(); ++i) {
      x.push_back(g[i]);  // exactly on every grid angle, both ends included
      if (i + 1 < g.size()) {
        x.push_back(0.5f * (g[i] + g[i + 1]));
        x.push_back(std::nextafter(g[i + 1], g[i]));  // just below the next angle
        x.push_back(std::nextafter(g[i], g[i + 1]));  // just above this one
      }
    }
    std::uniform_real_distribution<float> any(g.front(), g.back());
    for (int i = 0; i < 300; ++i) x.push_back(any(rng));
    for (const char* isa : kIsas) {
      const GoniometricKernels* k = family_kernels(isa, &BatchKernels::goniometric);
      if (!k) continue;
      for (int e = 0; e < 4; ++e) {
        std::vector<int32_t> index(x.size(), -7);
        std::vector<float> t(x.size(), -7.0f);
        k->locate[e](GoniometricCellQueries{a.data(), first_step, x.data(), index.data(), t.data(), x.size()});
        for (std::size_t i = 0; i < x.size(); ++i) {
          // The reference: the last angle <= x.
          const int want = int(std::upper_bound(g.begin(), g.end(), x[i]) - g.begin()) - 1;
          if (index[i] != want) std::printf("grid of %zu, %s W=%d: x %.9g -> %d, want %d\n", g.size(), isa, k->width[e], x[i], index[i], want);
          assert_int_equal(index[i], want);
          const double want_t = want + 1 < int(g.size()) ? (double(x[i]) - g[want]) / (double(g[want + 1]) - g[want]) : 0.0;
          assert_true(t[i] >= 0.0f && t[i] <= 1.0f);
          // float rounding of x - a[i] and a[i + 1] - a[i]: a few ulp of the angle.
          const double t_tol = want + 1 < int(g.size()) ? 1e-6 + 4.0 * std::ldexp(std::fabs(x[i]) + 1.0, -24) / (double(g[want + 1]) - g[want]) : 0.0;
          assert_true(std::fabs(t[i] - want_t) <= t_tol);
          if (x[i] == g[want]) assert_true(t[i] == 0.0f);  // on a grid angle: exactly 0
          ++lanes;
        }
      }
    }
  }
  std::printf("binary search: %d lanes on %zu irregular grids (2 to 722 angles), every ISA and width: all cells right\n", lanes,
              grids.size());
}

// ---------------------------------------------------------------------------
// Packet lookups from directions against the scalar reference

struct Slopes {
  double theta = 0.0, phi = 0.0;  // candela per degree, the grid's largest steps
};

Slopes grid_slopes(const GoniometricDistribution& d) {
  Slopes s;
  const auto& v = d.vertical_deg();
  const auto& h = d.horizontal_deg();
  for (std::size_t j = 0; j < h.size(); ++j)
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i + 1 < v.size())
        s.theta = std::max(s.theta, std::fabs(double(d.candela_at(int(j), int(i + 1))) - d.candela_at(int(j), int(i))) /
                                        (double(v[i + 1]) - v[i]));
      if (j + 1 < h.size())
        s.phi = std::max(s.phi, std::fabs(double(d.candela_at(int(j + 1), int(i))) - d.candela_at(int(j), int(i))) /
                                    (double(h[j + 1]) - h[j]));
    }
  return s;
}

// Directions: uniform on the sphere, plus the poles, the axes and the directions of
// grid angles.
void test_directions(const GoniometricDistribution& d, std::size_t n, unsigned seed, std::vector<float>& x, std::vector<float>& y,
                     std::vector<float>& z) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  const float axes[][3] = {{0, 0, -1}, {0, 0, 1}, {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0.6f, 0.8f, 0}, {-0.6f, -0.8f, 0}};
  for (const auto& a : axes) {
    x.push_back(a[0]);
    y.push_back(a[1]);
    z.push_back(a[2]);
  }
  for (float t : d.vertical_deg())
    for (float p : {0.0f, 45.0f, 90.0f, 180.0f, 270.0f, 359.0f}) {
      x.push_back(float(std::sin(t * kDeg) * std::cos(p * kDeg)));
      y.push_back(float(std::sin(t * kDeg) * std::sin(p * kDeg)));
      z.push_back(float(-std::cos(t * kDeg)));
    }
  while (x.size() < n) {
    const float a = g(rng), b = g(rng), c = g(rng);
    const float len = std::sqrt(a * a + b * b + c * c);
    if (!(len > 1e-3f)) continue;
    x.push_back(a / len);
    y.push_back(b / len);
    z.push_back(c / len);
  }
}

// The angle errors the lookup's fast_acos (5.0e-7 rad) and fast_atan2 (4.0e-7 rad)
// allow, with the degree conversion and phi + 360 (see goniometric_eval.h).
constexpr double kThetaErrorDeg = 5e-5;
constexpr double kPhiErrorDeg = 6e-5;

void Goniometric_every_isa_and_width_matches_the_reference(void**) {
  if (!have_data()) fail_msg("shared test data not found (ies)");
  const std::vector<Loaded> all = load_all();
  const std::size_t n = 20011;  // not a multiple of 16: the masked tail runs too
  int tables = 0;
  for (const char* isa : kIsas) {
    const GoniometricKernels* k = family_kernels(isa, &BatchKernels::goniometric);
    if (!k) {
      std::printf("goniometric: %s not run (CPU lacks it)\n", isa);
      continue;
    }
    ++tables;
    for (int e = 0; e < 4; ++e) {
      double worst_ratio = 0.0, worst_abs_rel = 0.0, worst_same_isa = 0.0;
      int excluded = 0;
      for (const Loaded& l : all) {
        const GoniometricDistribution& d = l.dist;
        const Slopes s = grid_slopes(d);
        const double bound = s.theta * kThetaErrorDeg + s.phi * kPhiErrorDeg + 1e-6 * d.intensity_max();
        std::vector<float> x, y, z;
        test_directions(d, n, 17, x, y, z);
        std::vector<float> got(x.size(), -1.0f), one(x.size(), -1.0f);
        const LuminaireFrame identity;
        k->intensity[e](d.view(), identity, GoniometricQueries{x.data(), y.data(), z.data(), got.data(), got.size()});
        k->intensity[0](d.view(), identity, GoniometricQueries{x.data(), y.data(), z.data(), one.data(), one.size()});
        const float vmin = d.vertical_deg().front(), vmax = d.vertical_deg().back();
        // Where the distribution jumps: a vertical range ending in non-zero candela
        // (at vmax < 180 or vmin > 0), a 0-360 file whose 360 row is not its 0 row.
        bool edge_jumps = false, seam_jumps = false;
        for (std::size_t j = 0; j < d.horizontal_deg().size(); ++j) {
          edge_jumps |= (vmax < 180.0f && d.candela_at(int(j), int(d.vertical_deg().size()) - 1) != 0.0f) ||
                        (vmin > 0.0f && d.candela_at(int(j), 0) != 0.0f);
        }
        for (std::size_t i = 0; i < d.vertical_deg().size(); ++i)
          seam_jumps |= d.candela_at(0, int(i)) != d.candela_at(int(d.horizontal_deg().size()) - 1, int(i));
        for (std::size_t i = 0; i < x.size(); ++i) {
          const float dir[3] = {x[i], y[i], z[i]};
          const double theta = std::acos(std::clamp(-double(z[i]), -1.0, 1.0)) / kDeg;
          double phi = std::atan2(double(y[i]), double(x[i])) / kDeg;
          if (phi < 0) phi += 360.0;
          if ((edge_jumps && (std::fabs(theta - vmax) < 2 * kThetaErrorDeg || std::fabs(theta - vmin) < 2 * kThetaErrorDeg)) ||
              (seam_jumps && (phi < 2 * kPhiErrorDeg || phi > 360.0 - 2 * kPhiErrorDeg))) {
            ++excluded;
            continue;
          }
          const double ref = d.intensity(dir);
          const double diff = std::fabs(double(got[i]) - ref);
          if (diff > bound)
            std::printf("%s %s W=%d: dir (%.9g %.9g %.9g) theta %.7f phi %.7f: %.9g, reference %.9g, bound %.3g\n",
                        l.profile.name.c_str(), isa, k->width[e], x[i], y[i], z[i], theta, phi, got[i], ref, bound);
          assert_true(diff <= bound);
          worst_ratio = std::max(worst_ratio, diff / bound);
          worst_abs_rel = std::max(worst_abs_rel, diff / d.intensity_max());
          worst_same_isa = std::max(worst_same_isa, double(std::fabs(got[i] - one[i])));
        }
      }
      std::printf("goniometric: %-6s W=%-2d 12 files x %zu directions: max |diff| %.2g of I_max, %.3f of the bound; vs %s W=1 %.3g"
                  " (%d lanes at a jump left out)\n",
                  k->isa_name, k->width[e], n, worst_abs_rel, worst_ratio, k->isa_name, worst_same_isa, excluded);
      assert_true(worst_same_isa == 0.0);
    }
  }
  assert_true(tables >= 1);
}

void Goniometric_non_finite_directions_give_zero(void**) {
  PhotometricWeb w;
  w.vertical_deg = {0, 180};
  w.horizontal_deg = {0};
  w.candela = {10, 10};
  const GoniometricDistribution d(w);
  const float nan = NAN, inf = INFINITY;
  std::vector<float> x = {nan, 0, 0, inf, 0, 1}, y = {0, nan, 0, 0, -inf, 0}, z = {-1, -1, nan, 0, 0, 0};
  for (const char* isa : kIsas) {
    const GoniometricKernels* k = family_kernels(isa, &BatchKernels::goniometric);
    if (!k) continue;
    for (int e = 0; e < 4; ++e) {
      std::vector<float> got(x.size(), -1.0f);
      k->intensity[e](d.view(), LuminaireFrame{}, GoniometricQueries{x.data(), y.data(), z.data(), got.data(), got.size()});
      for (int i = 0; i < 5; ++i) assert_true(got[i] == 0.0f);
      assert_true(std::fabs(got[5] - 10.0f) < 1e-5f);
      const float th[] = {nan, 10, -1, 181}, ph[] = {10, nan, 0, 0};
      float out[4];
      k->intensity_deg[e](d.view(), GoniometricAngleQueries{th, ph, out, 4});
      assert_true(out[0] == 0.0f && out[1] == 0.0f && out[2] == 0.0f && out[3] == 0.0f);
    }
  }
  assert_true(d.intensity(NAN, 0.0) == 0.0f && d.intensity(10.0, INFINITY) == 0.0f);
  // A default distribution is dark everywhere, and its view is safe to look up.
  const GoniometricDistribution dark;
  assert_true(dark.total_flux_lumens() == 0.0 && dark.intensity_max() == 0.0);
  const GoniometricKernels* best = &best_batch_kernels().goniometric;
  std::vector<float> got(x.size(), -1.0f);
  best->intensity_native(dark.view(), LuminaireFrame{}, GoniometricQueries{x.data(), y.data(), z.data(), got.data(), got.size()});
  for (float g : got) assert_true(g == 0.0f);
  assert_true(d.intensity(90.0, -270.0) == 10.0f);  // phi modulo 360
}

// ---------------------------------------------------------------------------
// Orientation, and a plane lit by the source: E = I cos / r^2 at chosen angles.

void Goniometric_luminaire_frames(void**) {
  const float down[3] = {0, 0, -1}, up[3] = {0, 0, 1}, x[3] = {1, 0, 0};
  const LuminaireFrame f = luminaire_frame_aimed(down, x);  // aimed down, 0 plane along world X
  const float identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) assert_true(std::fabs(f.m[i] - identity[i]) < 1e-7f);
  assert_true(std::fabs(luminaire_tilt_deg(f, up)) < 1e-9);
  // A floodlight aimed 30 degrees above the horizon, towards +Y, with world up.
  const float aim[3] = {0, float(std::cos(30 * kDeg)), float(std::sin(30 * kDeg))};
  const LuminaireFrame g = luminaire_frame_aimed(aim, up);
  // Rows orthonormal and right-handed; the nadir (-Z) is the aim.
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      double dot = 0;
      for (int k = 0; k < 3; ++k) dot += double(g.m[3 * r + k]) * g.m[3 * c + k];
      assert_true(std::fabs(dot - (r == c ? 1.0 : 0.0)) < 1e-6);
    }
  const double cx = double(g.m[0]) * g.m[4] - double(g.m[1]) * g.m[3];  // (X x Y).z
  assert_true(std::fabs(cx - g.m[8]) < 1e-6);
  for (int k = 0; k < 3; ++k) assert_true(std::fabs(-g.m[6 + k] - aim[k]) < 1e-6f);
  assert_true(std::fabs(luminaire_tilt_deg(g, up) - 120.0) < 1e-4);  // 90 + 30 from straight down
  bool threw = false;
  try {
    luminaire_frame_aimed(up, up);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  assert_true(threw);

  // Through the kernels: an oriented lookup equals the lookup of the rotated direction.
  PhotometricWeb w;
  w.vertical_deg = {0, 30, 60, 90, 120, 150, 180};
  w.horizontal_deg = {0, 90, 180, 270, 360};
  for (int h = 0; h < 5; ++h)
    for (int v = 0; v < 7; ++v) w.candela.push_back(100.0 * (h + 1) + 10.0 * v);
  const GoniometricDistribution d(w);
  std::vector<float> wx, wy, wz, ref;
  std::mt19937 rng(9);
  std::normal_distribution<float> nd;
  while (wx.size() < 1000) {
    const float a = nd(rng), b = nd(rng), c = nd(rng), len = std::sqrt(a * a + b * b + c * c);
    const float world[3] = {a / len, b / len, c / len};
    double l[3];
    for (int r = 0; r < 3; ++r) l[r] = double(g.m[3 * r]) * world[0] + double(g.m[3 * r + 1]) * world[1] + double(g.m[3 * r + 2]) * world[2];
    if (std::fabs(l[2]) > 0.99) continue;  // acos is ill-conditioned at the poles
    const float lf[3] = {float(l[0]), float(l[1]), float(l[2])};
    wx.push_back(world[0]);
    wy.push_back(world[1]);
    wz.push_back(world[2]);
    ref.push_back(d.intensity(lf));
  }
  const Slopes s = grid_slopes(d);
  // The rotation rounds each component (a few 1e-7); away from the poles that moves the
  // angles by < 2e-4 degrees.
  const double bound = (s.theta + s.phi) * 2e-4 + 1e-6 * d.intensity_max();
  for (const char* isa : kIsas) {
    const GoniometricKernels* k = family_kernels(isa, &BatchKernels::goniometric);
    if (!k) continue;
    for (int e = 0; e < 4; ++e) {
      std::vector<float> got(wx.size());
      k->intensity[e](d.view(), g, GoniometricQueries{wx.data(), wy.data(), wz.data(), got.data(), got.size()});
      for (std::size_t i = 0; i < got.size(); ++i) assert_true(std::fabs(got[i] - ref[i]) <= bound);
    }
  }
}

void Goniometric_plane_illuminance_at_chosen_angles(void**) {
  if (!have_data()) fail_msg("shared test data not found (ies)");
  // The luminaire 3 m above a floor (world z up), aimed down; floor points at chosen
  // (theta, phi): E = I(theta, phi) cos(theta) / r^2 with r = h / cos(theta).
  const IesProfile p = read_ies_file(kIesDir + "/infinity_lm63-1995_tight_focused.ies");
  const GoniometricDistribution d = goniometric_distribution(p);
  const float down[3] = {0, 0, -1}, xaxis[3] = {1, 0, 0};
  const LuminaireFrame f = luminaire_frame_aimed(down, xaxis);
  const double height = 3.0;
  std::vector<float> x, y, z;
  std::vector<double> want, r2;
  for (double theta : {0.0, 5.0, 12.5, 30.0, 45.0, 60.0, 72.5})
    for (double phi : {0.0, 22.5, 67.5, 100.0, 180.0, 200.0, 337.5}) {
      const double r = height / std::cos(theta * kDeg);
      const double px = r * std::sin(theta * kDeg) * std::cos(phi * kDeg), py = r * std::sin(theta * kDeg) * std::sin(phi * kDeg);
      const double len = std::sqrt(px * px + py * py + height * height);
      x.push_back(float(px / len));
      y.push_back(float(py / len));
      z.push_back(float(-height / len));
      want.push_back(file_bilinear(p, theta, mirrored_phi(p.symmetry, phi)) * std::cos(theta * kDeg) / (r * r));
      r2.push_back(r * r);
    }
  const GoniometricKernels* k = &best_batch_kernels().goniometric;
  std::vector<float> candela(x.size());
  k->intensity_native(d.view(), f, GoniometricQueries{x.data(), y.data(), z.data(), candela.data(), candela.size()});
  const Slopes s = grid_slopes(d);
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double cos_theta = -double(z[i]);
    const double e = candela[i] * cos_theta / r2[i];
    const double bound = ((s.theta + s.phi) * 1e-4 + 1e-6 * d.intensity_max()) / r2[i] + 1e-6 * want[i];
    worst = std::max(worst, std::fabs(e - want[i]) / std::max(want[i], 1e-9));
    assert_true(std::fabs(e - want[i]) <= bound);
  }
  std::printf("floor 3 m below %s (%s): %zu points, E = I cos / r^2 within %.2g (relative) of the file's bilinear candela\n",
              p.name.substr(p.name.rfind('/') + 1).c_str(), k->isa_name, x.size(), worst);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(Goniometric_exact_values_at_the_grid_angles),
      cmocka_unit_test(Goniometric_bilinear_between_grid_angles),
      cmocka_unit_test(Goniometric_symmetry_expansion_equals_explicit_data),
      cmocka_unit_test(Goniometric_flux_of_the_real_files_against_sources_md),
      cmocka_unit_test(Goniometric_flux_of_analytic_distributions),
      cmocka_unit_test(Goniometric_binary_search_on_irregular_grids),
      cmocka_unit_test(Goniometric_every_isa_and_width_matches_the_reference),
      cmocka_unit_test(Goniometric_non_finite_directions_give_zero),
      cmocka_unit_test(Goniometric_luminaire_frames),
      cmocka_unit_test(Goniometric_plane_illuminance_at_chosen_angles),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
