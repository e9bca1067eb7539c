#include "material/brdf_generate.h"
#include "math/constants.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace coray {

namespace {

constexpr double kInvPi = 1.0 / kPi;

bool below_horizon(const double wi[3], const double wo[3]) { return !(wi[2] > 0.0) || !(wo[2] > 0.0); }

// Unit half vector of two unit directions.
void half_vector(const double wi[3], const double wo[3], double h[3]) {
  double s[3] = {wi[0] + wo[0], wi[1] + wo[1], wi[2] + wo[2]};
  const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
  for (int i = 0; i < 3; ++i) h[i] = s[i] / len;
}

double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// SGD masking of one direction (dj_brdf's sgd__g1): clamp(1 + lambda (1 - exp(c
// max(0, theta - theta0)^k)), 0, 1). c can be 1e38: exp overflows to +inf, and the
// clamp then gives 0 (lambda > 0) or 1 (lambda < 0); lambda = 0 is 1 (not 0 * inf).
double sgd_g1(double cos_theta, double theta0, double c, double k, double lambda) {
  if (lambda == 0.0) return 1.0;
  const double theta = std::acos(std::clamp(cos_theta, -1.0, 1.0));
  const double x = std::max(0.0, theta - theta0);
  const double g = 1.0 + lambda * (1.0 - std::exp(c * std::pow(x, k)));
  if (std::isnan(g)) return 1.0;
  return std::clamp(g, 0.0, 1.0);
}

// SGD distribution (dj_brdf's sgd__ndf): kap exp(-a) / (pi a^p cos^4(theta_h)),
// a = alpha + tan^2(theta_h) / alpha; written as exp(-a - p ln a) so that it goes to 0,
// not 0/0, towards theta_h = pi/2.
double sgd_ndf(double cos_theta_h, double alpha, double p, double kap) {
  const double c2 = cos_theta_h * cos_theta_h;
  if (!(c2 > 0.0)) return 0.0;
  const double a = alpha + (1.0 - c2) / c2 / alpha;
  const double d = kap * kInvPi * std::exp(-a - p * std::log(a)) / (c2 * c2);
  return std::isfinite(d) ? d : 0.0;
}

// Unpolarized Fresnel reflectance of a dielectric with real index n (>= 1) at cos c.
double fresnel_dielectric(double c, double n) {
  const double g = std::sqrt(std::max(0.0, n * n + c * c - 1.0));
  const double a = (g - c) / (g + c);
  const double b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
  return 0.5 * a * a * (1.0 + b * b);
}

}  // namespace

std::array<double, 3> lambert_brdf(const LambertParams& p, const double wi[3], const double wo[3]) {
  if (below_horizon(wi, wo)) return {0.0, 0.0, 0.0};
  return {p.albedo[0] * kInvPi, p.albedo[1] * kInvPi, p.albedo[2] * kInvPi};
}

std::array<double, 3> phong_reference_brdf(const PhongReferenceParams& p, const double wi[3], const double wo[3]) {
  if (below_horizon(wi, wo)) return {0.0, 0.0, 0.0};
  const double r[3] = {-wi[0], -wi[1], wi[2]};  // mirror direction of wi about +Z
  const double cos_r = std::max(0.0, dot3(r, wo));
  const double lobe = std::pow(cos_r, p.exponent) * (p.exponent + 2.0) * 0.5 * kInvPi;
  return {p.kd[0] * kInvPi + p.ks[0] * lobe, p.kd[1] * kInvPi + p.ks[1] * lobe, p.kd[2] * kInvPi + p.ks[2] * lobe};
}

std::array<double, 3> ward_brdf(const WardParams& p, const double wi[3], const double wo[3]) {
  if (below_horizon(wi, wo)) return {0.0, 0.0, 0.0};
  const double h[3] = {wi[0] + wo[0], wi[1] + wo[1], wi[2] + wo[2]};  // unnormalized: the ratio is scale-free
  const double hx = h[0] / p.alpha_x, hy = h[1] / p.alpha_y;
  const double e = std::exp(-(hx * hx + hy * hy) / (h[2] * h[2]));
  const double lobe = e / (4.0 * kPi * p.alpha_x * p.alpha_y * std::sqrt(wi[2] * wo[2]));
  std::array<double, 3> f;
  for (int c = 0; c < 3; ++c) f[c] = p.rho_d[c] * kInvPi + p.rho_s[c] * lobe;
  return f;
}

// f = (rho_d + rho_s F(cos_d) D(h) G1(i) G1(o) / (i.z o.z)) / pi, per channel, with
// F(c) = f0 - c f1 + (1 - c)^5 (1 - f0) (dj_brdf's fresnel::sgd).
std::array<double, 3> sgd_brdf(const SgdFit& p, const double wi[3], const double wo[3]) {
  if (below_horizon(wi, wo)) return {0.0, 0.0, 0.0};
  double h[3];
  half_vector(wi, wo, h);
  const double cos_d = std::clamp(dot3(wi, h), 0.0, 1.0);
  std::array<double, 3> f;
  for (int c = 0; c < 3; ++c) {
    const double fresnel = p.f0[c] - cos_d * p.f1[c] + std::pow(1.0 - cos_d, 5.0) * (1.0 - p.f0[c]);
    const double d = sgd_ndf(h[2], p.alpha[c], p.p[c], p.kap[c]);
    const double g = sgd_g1(wi[2], p.theta0[c], p.c[c], p.k[c], p.lambda[c]) *
                     sgd_g1(wo[2], p.theta0[c], p.c[c], p.k[c], p.lambda[c]);
    f[c] = (p.rho_d[c] + p.rho_s[c] * fresnel * d * g / (wi[2] * wo[2])) * kInvPi;
  }
  return f;
}

// f = kd / pi + F(cos_d) D G / (pi i.z o.z), D = A / (1 + B (1 - cos theta_h))^C, F the
// unpolarized dielectric Fresnel term of index ior, G = min(1, 2 h.z i.z / (h.i),
// 2 h.z o.z / (h.o)) (Cook-Torrance).
std::array<double, 3> abc_brdf(const AbcFit& p, const double wi[3], const double wo[3]) {
  if (below_horizon(wi, wo)) return {0.0, 0.0, 0.0};
  double h[3];
  half_vector(wi, wo, h);
  const double cos_d = std::clamp(dot3(wi, h), 1e-300, 1.0);
  const double fresnel = fresnel_dielectric(cos_d, p.ior);
  const double g = std::min({1.0, 2.0 * h[2] * wi[2] / cos_d, 2.0 * h[2] * wo[2] / cos_d});
  const double base = 1.0 + p.b * (1.0 - h[2]);
  std::array<double, 3> f;
  for (int c = 0; c < 3; ++c) {
    const double d = p.a[c] / std::pow(base, p.c);
    f[c] = p.kd[c] * kInvPi + fresnel * d * g / (kPi * wi[2] * wo[2]);
  }
  return f;
}

std::vector<float> brdf_uniform_axis(int n, double lo, double hi) {
  if (n < 2) throw std::invalid_argument("brdf_uniform_axis: n = " + std::to_string(n) + " < 2");
  std::vector<float> a(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) a[std::size_t(k)] = float(lo + (hi - lo) * double(k) / double(n - 1));
  return a;
}

std::vector<float> brdf_grazing_axis(int n) {
  if (n < 2) throw std::invalid_argument("brdf_grazing_axis: n = " + std::to_string(n) + " < 2");
  std::vector<float> a(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) a[std::size_t(k)] = float(0.5 * kPi * std::sin(0.5 * kPi * double(k) / double(n - 1)));
  return a;
}

std::vector<float> brdf_peak_axis(int n, double lo, double hi, double peak, double power) {
  if (n < 2) throw std::invalid_argument("brdf_peak_axis: n = " + std::to_string(n) + " < 2");
  peak = std::clamp(peak, lo, hi);
  const double s_lo = peak > lo ? -1.0 : 0.0, s_hi = peak < hi ? 1.0 : 0.0;
  std::vector<float> a(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double s = s_lo + (s_hi - s_lo) * double(k) / double(n - 1);
    const double g = std::pow(std::fabs(s), power);
    a[std::size_t(k)] = float(s < 0.0 ? peak - (peak - lo) * g : peak + (hi - peak) * g);
  }
  a.front() = float(lo);
  a.back() = float(hi);
  return a;
}

void brdf_node_directions(BrdfTableKind kind, const double coord[4], double wi[3], double wo[3]) {
  double theta_i, phi_i, theta_o, phi_o;
  if (kind == BrdfTableKind::kAnisotropic) {
    theta_i = coord[0];
    phi_i = coord[1];
    theta_o = coord[2];
    phi_o = coord[3];
  } else {
    theta_i = coord[0];
    phi_i = 0.0;
    theta_o = coord[1];
    phi_o = coord[2];
  }
  wi[0] = std::sin(theta_i) * std::cos(phi_i);
  wi[1] = std::sin(theta_i) * std::sin(phi_i);
  wi[2] = std::cos(theta_i);
  wo[0] = std::sin(theta_o) * std::cos(phi_o);
  wo[1] = std::sin(theta_o) * std::sin(phi_o);
  wo[2] = std::cos(theta_o);
}

BrdfTable tabulate_brdf(BrdfTableKind kind, std::vector<std::vector<float>> axes, const BrdfFunction& f,
                        std::string name, double max_theta) {
  const int count = brdf_axis_count(kind);
  if (count == 0 || int(axes.size()) != count)
    throw std::invalid_argument("tabulate_brdf: kind " + std::to_string(uint32_t(kind)) + " with " +
                                std::to_string(axes.size()) + " axes");
  int64_t nodes = 1;
  for (const auto& a : axes) {
    if (a.size() < 2 || a.size() > std::size_t(kBrdfMaxAxisSize))
      throw std::invalid_argument("tabulate_brdf: an axis has " + std::to_string(a.size()) + " values");
    nodes *= int64_t(a.size());
    if (nodes > kBrdfMaxNodeCount) throw std::invalid_argument("tabulate_brdf: too many nodes");
  }
  std::vector<float> rgb(std::size_t(3 * nodes));
  int index[4] = {0, 0, 0, 0};
  for (int64_t n = 0; n < nodes; ++n) {
    double coord[4] = {0, 0, 0, 0};
    for (int k = 0; k < count; ++k) {
      coord[k] = axes[std::size_t(k)][std::size_t(index[k])];
      if (brdf_axis_is_theta(kind, k)) coord[k] = std::min(coord[k], max_theta);
    }
    double wi[3], wo[3];
    brdf_node_directions(kind, coord, wi, wo);
    const std::array<double, 3> v = f(wi, wo);
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(v[c])) {
        std::ostringstream msg;
        msg << "tabulate_brdf" << (name.empty() ? "" : " '" + name + "'") << ": value " << v[c] << " at node " << n
            << " (angles";
        for (int k = 0; k < count; ++k) msg << " " << coord[k];
        msg << ") is not finite";
        throw std::invalid_argument(msg.str());
      }
      rgb[std::size_t(3 * n + c)] = float(std::max(0.0, v[c]));
    }
    for (int k = count - 1; k >= 0; --k) {  // next node, last axis fastest
      if (++index[k] < int(axes[std::size_t(k)].size())) break;
      index[k] = 0;
    }
  }
  return BrdfTable(kind, std::move(axes), rgb, std::move(name));
}

std::vector<std::vector<float>> brdf_isotropic_grid(int theta_count, int phi_count) {
  return {brdf_grazing_axis(theta_count), brdf_grazing_axis(theta_count), brdf_peak_axis(phi_count, 0.0, kPi, kPi)};
}

std::vector<std::vector<float>> brdf_anisotropic_uniform_grid(int theta_in, int phi_in, int theta_out, int phi_out) {
  return {brdf_uniform_axis(theta_in, 0.0, 0.5 * kPi), brdf_uniform_axis(phi_in, 0.0, 2.0 * kPi),
          brdf_uniform_axis(theta_out, 0.0, 0.5 * kPi), brdf_uniform_axis(phi_out, 0.0, 2.0 * kPi)};
}

}  // namespace coray
