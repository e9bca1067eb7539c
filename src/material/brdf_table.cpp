#include "material/brdf_table.h"
#include "math/constants.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace coray {

namespace {

constexpr double kTwoPi = 2.0 * kPi;

const char* const kIsotropicAxes[3] = {"theta_in", "theta_out", "phi_diff"};
const char* const kAnisotropicAxes[4] = {"theta_in", "phi_in", "theta_out", "phi_out"};

std::string format_float(float v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

// The cell of x on an increasing axis and the weight of its upper node, clamped: below
// the first node (and NaN) t = 0 in the first cell, at or above the last t = 1 in the
// last cell.
void locate(const std::vector<float>& a, double x, int& i, double& t) {
  const int n = int(a.size());
  if (!(x > double(a[0]))) {
    i = 0;
    t = 0.0;
    return;
  }
  if (x >= double(a[n - 1])) {
    i = n - 2;
    t = 1.0;
    return;
  }
  i = int(std::upper_bound(a.begin(), a.end(), x, [](double v, float e) { return v < double(e); }) - a.begin()) - 1;
  i = std::clamp(i, 0, n - 2);
  t = (x - double(a[i])) / (double(a[i + 1]) - double(a[i]));
  t = std::clamp(t, 0.0, 1.0);
}

// The antiderivatives of sin(t) cos(t) and of t sin(t) cos(t).
double antiderivative_s(double t) { return 0.5 * std::sin(t) * std::sin(t); }
double antiderivative_ts(double t) { return -0.25 * t * std::cos(2.0 * t) + 0.125 * std::sin(2.0 * t); }

// Integral weights of the hat functions of an axis (constant beyond the ends) over
// [0, upper]: with sin cos for theta axes, plain for phi axes.
std::vector<double> hat_weights(const std::vector<float>& a, bool theta, double upper) {
  const int n = int(a.size());
  std::vector<double> w(n, 0.0);
  const double first = double(a[0]), last = double(a[n - 1]);
  if (theta) {
    w[0] += antiderivative_s(first) - antiderivative_s(0.0);
    if (last < upper) w[n - 1] += antiderivative_s(upper) - antiderivative_s(last);
    for (int i = 0; i + 1 < n; ++i) {
      const double lo = a[i], hi = a[i + 1], h = hi - lo;
      const double ds = antiderivative_s(hi) - antiderivative_s(lo);
      const double dts = antiderivative_ts(hi) - antiderivative_ts(lo);
      w[i] += (hi * ds - dts) / h;
      w[i + 1] += (dts - lo * ds) / h;
    }
  } else {
    w[0] += first;
    w[n - 1] += std::max(0.0, upper - last);
    for (int i = 0; i + 1 < n; ++i) {
      const double h = double(a[i + 1]) - double(a[i]);
      w[i] += 0.5 * h;
      w[i + 1] += 0.5 * h;
    }
  }
  return w;
}

}  // namespace

int brdf_axis_count(BrdfTableKind kind) {
  switch (kind) {
    case BrdfTableKind::kIsotropic:
    case BrdfTableKind::kIsotropicFull: return 3;
    case BrdfTableKind::kAnisotropic: return 4;
  }
  return 0;
}

const char* brdf_axis_name(BrdfTableKind kind, int axis) {
  const int n = brdf_axis_count(kind);
  if (axis < 0 || axis >= n) return "";
  return n == 3 ? kIsotropicAxes[axis] : kAnisotropicAxes[axis];
}

const char* brdf_kind_name(BrdfTableKind kind) {
  switch (kind) {
    case BrdfTableKind::kIsotropic: return "isotropic";
    case BrdfTableKind::kIsotropicFull: return "isotropic_full";
    case BrdfTableKind::kAnisotropic: return "anisotropic";
  }
  return "";
}

bool brdf_axis_is_theta(BrdfTableKind kind, int axis) {
  if (brdf_axis_count(kind) == 3) return axis == 0 || axis == 1;
  return axis == 0 || axis == 2;
}

float brdf_axis_max(BrdfTableKind kind, int axis) {
  if (brdf_axis_is_theta(kind, axis)) return 1.57079637f;  // float just above pi/2
  if (kind == BrdfTableKind::kIsotropic) return 3.14159274f;
  return 6.28318548f;
}

std::string BrdfTable::check(BrdfTableKind kind, const std::vector<std::vector<float>>& axes,
                             const std::vector<float>& rgb) {
  const int count = brdf_axis_count(kind);
  if (count == 0) return "kind " + std::to_string(uint32_t(kind)) + " is not 1, 2 or 3";
  if (int(axes.size()) != count)
    return std::string(brdf_kind_name(kind)) + " table needs " + std::to_string(count) + " axes, got " +
           std::to_string(axes.size());
  int64_t nodes = 1;
  for (int k = 0; k < count; ++k) {
    const std::vector<float>& a = axes[k];
    const std::string what = "axis " + std::to_string(k) + " (" + brdf_axis_name(kind, k) + ")";
    if (a.size() < 2 || a.size() > std::size_t(kBrdfMaxAxisSize))
      return what + " has " + std::to_string(a.size()) + " values, not 2 to " + std::to_string(kBrdfMaxAxisSize);
    const float hi = brdf_axis_max(kind, k);
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (!std::isfinite(a[i]) || a[i] < 0.0f || a[i] > hi)
        return what + " value " + std::to_string(i) + " = " + format_float(a[i]) + " is outside [0, " +
               format_float(hi) + "]";
      if (i > 0 && !(a[i] > a[i - 1]))
        return what + " value " + std::to_string(i) + " = " + format_float(a[i]) + " is not greater than value " +
               std::to_string(i - 1) + " = " + format_float(a[i - 1]);
    }
    nodes *= int64_t(a.size());
    if (nodes > kBrdfMaxNodeCount)
      return "the table has more than " + std::to_string(kBrdfMaxNodeCount) + " nodes";
  }
  if (int64_t(rgb.size()) != 3 * nodes)
    return "rgb has " + std::to_string(rgb.size()) + " values, expected 3 x " + std::to_string(nodes) + " nodes";
  static const char* const kChannel[3] = {"r", "g", "b"};
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    if (std::isfinite(rgb[i]) && rgb[i] >= 0.0f) continue;
    const std::string where = "rgb value " + std::to_string(i) + " (node " + std::to_string(i / 3) + ", " +
                              kChannel[i % 3] + ") = " + format_float(rgb[i]);
    return where + (std::isfinite(rgb[i]) ? " is negative" : " is not finite");
  }
  return "";
}

BrdfTable::BrdfTable(BrdfTableKind kind, std::vector<std::vector<float>> axes, const std::vector<float>& rgb,
                     std::string name)
    : kind_(kind), name_(std::move(name)) {
  const std::string problem = check(kind, axes, rgb);
  if (!problem.empty()) throw std::invalid_argument("BRDF table" + (name_.empty() ? "" : " '" + name_ + "'") + ": " + problem);
  const int count = axis_count();
  node_count_ = 1;
  for (int k = 0; k < count; ++k) {
    axes_[k] = std::move(axes[k]);
    node_count_ *= int64_t(axes_[k].size());
  }
  int32_t s = 1;
  for (int k = count - 1; k >= 0; --k) {
    stride_[k] = s;
    s *= int32_t(axes_[k].size());
  }
  rgbx_.assign(std::size_t(4 * node_count_), 0.0f);
  for (int64_t i = 0; i < node_count_; ++i)
    for (int c = 0; c < 3; ++c) rgbx_[std::size_t(4 * i + c)] = rgb[std::size_t(3 * i + c)];
  build_search_keys();
  compute_outgoing_weights();
  update_albedo();
}

void BrdfTable::build_search_keys() {
  for (int k = 0; k < axis_count(); ++k) {
    const std::size_t n = axes_[k].size();
    const std::size_t first = std::bit_floor(n - 1);
    // NaN pads: `pad <= x` is false for every x, +inf included.
    keys_[k].assign(2 * first, std::numeric_limits<float>::quiet_NaN());
    std::copy(axes_[k].begin(), axes_[k].end() - 1, keys_[k].begin());
  }
}

int64_t BrdfTable::node_index(const int index[4]) const {
  int64_t n = 0;
  for (int k = 0; k < axis_count(); ++k) n += int64_t(index[k]) * stride_[k];
  return n;
}

std::vector<float> BrdfTable::rgb() const {
  std::vector<float> out(std::size_t(3 * node_count_));
  for (int64_t i = 0; i < node_count_; ++i)
    for (int c = 0; c < 3; ++c) out[std::size_t(3 * i + c)] = rgbx_[std::size_t(4 * i + c)];
  return out;
}

void BrdfTable::scale_node(int64_t i, float s) {
  for (int c = 0; c < 3; ++c) rgbx_[std::size_t(4 * i + c)] *= s;
}

std::array<double, 4> BrdfTable::angles(const double wi[3], const double wo[3]) const {
  auto theta = [](double z) { return std::acos(std::clamp(z, -1.0, 1.0)); };
  auto phi = [](double y, double x) {
    const double p = std::atan2(y, x);
    return p < 0.0 ? p + kTwoPi : p;
  };
  if (kind_ == BrdfTableKind::kAnisotropic)
    return {theta(wi[2]), phi(wi[1], wi[0]), theta(wo[2]), phi(wo[1], wo[0])};
  // phi_out - phi_in from one atan2 of the projections' cross and dot products.
  const double cross = wi[0] * wo[1] - wi[1] * wo[0];
  const double dot = wi[0] * wo[0] + wi[1] * wo[1];
  double d = std::atan2(cross, dot);  // [-pi, pi]
  if (kind_ == BrdfTableKind::kIsotropic)
    d = std::fabs(d);
  else if (d < 0.0)
    d += kTwoPi;
  return {theta(wi[2]), theta(wo[2]), d, 0.0};
}

std::array<double, 3> BrdfTable::evaluate_angles(const double coord[4]) const {
  const int count = axis_count();
  int index[4] = {0, 0, 0, 0};
  double t[4] = {0, 0, 0, 0};
  for (int k = 0; k < count; ++k) locate(axes_[k], coord[k], index[k], t[k]);
  std::array<double, 3> sum = {0.0, 0.0, 0.0};
  for (int corner = 0; corner < (1 << count); ++corner) {
    double w = 1.0;
    int64_t node = 0;
    for (int k = 0; k < count; ++k) {
      const bool upper = (corner >> k) & 1;
      w *= upper ? t[k] : 1.0 - t[k];
      node += int64_t(index[k] + (upper ? 1 : 0)) * stride_[k];
    }
    if (w == 0.0) continue;
    for (int c = 0; c < 3; ++c) sum[c] += w * double(rgbx_[std::size_t(4 * node + c)]);
  }
  return sum;
}

std::array<double, 3> BrdfTable::evaluate(const double wi[3], const double wo[3]) const {
  if (!(wi[2] > 0.0) || !(wo[2] > 0.0)) return {0.0, 0.0, 0.0};
  const std::array<double, 4> a = angles(wi, wo);
  return evaluate_angles(a.data());
}

std::array<double, 3> BrdfTable::evaluate(const float wi[3], const float wo[3]) const {
  const double di[3] = {wi[0], wi[1], wi[2]}, dout[3] = {wo[0], wo[1], wo[2]};
  return evaluate(di, dout);
}

void BrdfTable::compute_outgoing_weights() {
  const int count = axis_count();
  const int theta_axis = count - 2, phi_axis = count - 1;
  out_weight_theta_ = hat_weights(axes_[theta_axis], true, kPi / 2.0);
  const double phi_upper = kind_ == BrdfTableKind::kIsotropic ? kPi : kTwoPi;
  out_weight_phi_ = hat_weights(axes_[phi_axis], false, phi_upper);
  // A folded phi_diff covers the circle of phi_out twice.
  if (kind_ == BrdfTableKind::kIsotropic)
    for (double& w : out_weight_phi_) w *= 2.0;
}

void BrdfTable::update_albedo() {
  const int64_t n_theta = int64_t(out_weight_theta_.size()), n_phi = int64_t(out_weight_phi_.size());
  const int64_t slice = n_theta * n_phi;
  const int64_t incident = node_count_ / slice;
  incident_albedo_.assign(std::size_t(incident), {0.0, 0.0, 0.0});
  for (int64_t n = 0; n < incident; ++n) {
    std::array<double, 3> a = {0.0, 0.0, 0.0};
    const float* p = rgbx_.data() + 4 * n * slice;
    for (int64_t j = 0; j < n_theta; ++j) {
      std::array<double, 3> row = {0.0, 0.0, 0.0};
      for (int64_t k = 0; k < n_phi; ++k, p += 4)
        for (int c = 0; c < 3; ++c) row[c] += double(p[c]) * out_weight_phi_[std::size_t(k)];
      for (int c = 0; c < 3; ++c) a[c] += row[c] * out_weight_theta_[std::size_t(j)];
    }
    incident_albedo_[std::size_t(n)] = a;
  }
}

std::array<double, 3> BrdfTable::directional_albedo(const double wi[3]) const {
  if (!(wi[2] > 0.0)) return {0.0, 0.0, 0.0};
  const double wo_normal[3] = {0.0, 0.0, 1.0};
  const std::array<double, 4> a = angles(wi, wo_normal);
  std::array<double, 3> sum = {0.0, 0.0, 0.0};
  int i0;
  double t0;
  locate(axes_[0], a[0], i0, t0);
  if (kind_ != BrdfTableKind::kAnisotropic) {
    for (int c = 0; c < 3; ++c)
      sum[c] = (1.0 - t0) * incident_albedo_[std::size_t(i0)][c] + t0 * incident_albedo_[std::size_t(i0 + 1)][c];
    return sum;
  }
  int i1;
  double t1;
  locate(axes_[1], a[1], i1, t1);
  const int64_t n1 = int64_t(axes_[1].size());
  for (int corner = 0; corner < 4; ++corner) {
    const int u0 = corner & 1, u1 = corner >> 1;
    const double w = (u0 ? t0 : 1.0 - t0) * (u1 ? t1 : 1.0 - t1);
    const std::array<double, 3>& node = incident_albedo_[std::size_t((i0 + u0) * n1 + (i1 + u1))];
    for (int c = 0; c < 3; ++c) sum[c] += w * node[c];
  }
  return sum;
}

BrdfTable::MaxAlbedo BrdfTable::max_albedo() const {
  MaxAlbedo m;
  for (std::size_t n = 0; n < incident_albedo_.size(); ++n)
    for (int c = 0; c < 3; ++c)
      if (incident_albedo_[n][c] > m.value) m = MaxAlbedo{incident_albedo_[n][c], int64_t(n), c};
  return m;
}

BrdfTableView BrdfTable::view() const {
  BrdfTableView v;
  v.kind = kind_;
  v.axis_count = axis_count();
  for (int k = 0; k < v.axis_count; ++k) {
    v.size[k] = int32_t(axes_[k].size());
    v.stride[k] = stride_[k];
    v.first_step[k] = int32_t(keys_[k].size() / 2);
    v.axis[k] = axes_[k].data();
    v.search_keys[k] = keys_[k].data();
  }
  v.rgbx = rgbx_.data();
  return v;
}

BrdfRenormalization renormalize_energy(BrdfTable& table) {
  BrdfRenormalization result;
  const int64_t slices = table.incident_node_count();
  const int64_t slice = table.node_count() / slices;
  for (int64_t n = 0; n < slices; ++n) {
    const std::array<double, 3>& a = table.incident_node_albedo(n);
    const double largest = std::max({a[0], a[1], a[2]});
    result.largest_albedo = std::max(result.largest_albedo, largest);
    if (largest <= 1.0) continue;
    const float s = float((1.0 - std::ldexp(1.0, -20)) / largest);
    for (int64_t i = n * slice; i < (n + 1) * slice; ++i) table.scale_node(i, s);
    ++result.slices_scaled;
  }
  if (result.slices_scaled > 0) table.update_albedo();
  return result;
}

}  // namespace coray
