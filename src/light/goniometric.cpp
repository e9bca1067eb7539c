#include "light/goniometric.h"
#include "math/constants.h"
#include "math/number_text.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

namespace coray {

namespace {

int round_up_pow2(int n) {
  int p = 1;
  while (p < n) p *= 2;
  return p;
}

// i in [0, n - 2] and t in [0, 1] with a[i] <= x <= a[i + 1]; x in [a[0], a[n - 1]].
void locate(const std::vector<float>& a, double x, std::size_t& i, double& t) {
  const std::size_t n = a.size();
  std::size_t k = std::size_t(std::upper_bound(a.begin(), a.end(), float(x)) - a.begin());
  // upper_bound on the float of x can be one off where x is not a float: step back
  // until a[k - 1] <= x < a[k] holds in double.
  while (k > 0 && double(a[k - 1]) > x) --k;
  while (k < n && double(a[k]) <= x) ++k;
  i = k == 0 ? 0 : std::min(k - 1, n - 2);
  const double lo = a[i], hi = a[i + 1];
  t = std::clamp((x - lo) / (hi - lo), 0.0, 1.0);
}

// Integrals over [a, b] (radians) of the two linear hat functions times sin(theta):
// wa = int (b - th)/(b - a) sin th, wb = int (th - a)/(b - a) sin th.
void sin_weights(double a, double b, double& wa, double& wb) {
  const double d = b - a;
  const double s = (std::sin(b) - std::sin(a)) / d;
  wb = s - std::cos(b);
  wa = std::cos(a) - s;
}

}  // namespace

const char* horizontal_symmetry_name(HorizontalSymmetry symmetry) {
  switch (symmetry) {
    case HorizontalSymmetry::kAxial: return "axial (one angle)";
    case HorizontalSymmetry::kQuadrant: return "quadrant (0-90)";
    case HorizontalSymmetry::kBilateral0_180: return "bilateral (0-180)";
    case HorizontalSymmetry::kBilateral90_270: return "bilateral (90-270)";
    case HorizontalSymmetry::kNone: return "none (0-360)";
  }
  return "?";
}

bool classify_horizontal_angles(const std::vector<float>& h, HorizontalSymmetry& symmetry, std::string& message) {
  if (h.empty()) {
    message = "no horizontal angles";
    return false;
  }
  for (std::size_t i = 0; i < h.size(); ++i) {
    if (!(h[i] >= 0.0f && h[i] <= 360.0f)) {
      message = "horizontal angle " + std::to_string(i + 1) + " = " + number_text(h[i]) + " is outside [0, 360]";
      return false;
    }
    if (i > 0 && !(h[i] > h[i - 1])) {
      message = "horizontal angle " + std::to_string(i + 1) + " = " + number_text(h[i]) +
                " is not above the previous one (" + number_text(h[i - 1]) + ")";
      return false;
    }
  }
  const float first = h.front(), last = h.back();
  if (h.size() == 1) {
    if (first == 0.0f) {
      symmetry = HorizontalSymmetry::kAxial;
      return true;
    }
  } else if (first == 0.0f && last == 90.0f) {
    symmetry = HorizontalSymmetry::kQuadrant;
    return true;
  } else if (first == 0.0f && last == 180.0f) {
    symmetry = HorizontalSymmetry::kBilateral0_180;
    return true;
  } else if (first == 90.0f && last == 270.0f) {
    symmetry = HorizontalSymmetry::kBilateral90_270;
    return true;
  } else if (first == 0.0f && last > 180.0f) {
    symmetry = HorizontalSymmetry::kNone;
    return true;
  }
  message = "horizontal angles " + number_text(first) + ".." + number_text(last) +
            " match no LM-63 symmetry (one angle 0, 0..90, 0..180, 90..270, or 0..360)";
  return false;
}

// ---------------------------------------------------------------------------
// Frames

LuminaireFrame luminaire_frame_aimed(const float aim[3], const float up[3]) {
  const double a[3] = {aim[0], aim[1], aim[2]}, u[3] = {up[0], up[1], up[2]};
  const double alen = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(alen > 0.0) || !std::isfinite(alen)) throw std::invalid_argument("luminaire aim direction is zero or not finite");
  const double z[3] = {-a[0] / alen, -a[1] / alen, -a[2] / alen};
  const double uz = u[0] * z[0] + u[1] * z[1] + u[2] * z[2];
  double x[3] = {u[0] - uz * z[0], u[1] - uz * z[1], u[2] - uz * z[2]};
  const double ulen = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  const double xlen = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  if (!(ulen > 0.0) || !std::isfinite(ulen) || !(xlen > 1e-6 * ulen))
    throw std::invalid_argument("luminaire up vector is zero, not finite or parallel to the aim direction");
  for (double& c : x) c /= xlen;
  const double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
  LuminaireFrame f;
  for (int c = 0; c < 3; ++c) {
    f.m[c] = float(x[c]);
    f.m[3 + c] = float(y[c]);
    f.m[6 + c] = float(z[c]);
  }
  return f;
}

double luminaire_tilt_deg(const LuminaireFrame& frame, const float world_up[3]) {
  const double u[3] = {world_up[0], world_up[1], world_up[2]};
  const double ulen = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  const double z[3] = {frame.m[6], frame.m[7], frame.m[8]};
  const double zlen = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
  if (!(ulen > 0.0) || !(zlen > 0.0)) return 0.0;
  const double c = (u[0] * z[0] + u[1] * z[1] + u[2] * z[2]) / (ulen * zlen);
  return std::acos(std::clamp(c, -1.0, 1.0)) / kRadPerDeg;
}

double TiltTable::factor(double angle) const {
  if (angles_deg.empty()) return 1.0;
  if (!(angle > angles_deg.front())) return factors.front();  // NaN too
  if (angle >= angles_deg.back()) return factors.back();
  const std::size_t k = std::size_t(std::upper_bound(angles_deg.begin(), angles_deg.end(), angle,
                                                     [](double a, float b) { return a < double(b); }) -
                                    angles_deg.begin());
  const double a0 = angles_deg[k - 1], a1 = angles_deg[k];
  const double t = (angle - a0) / (a1 - a0);
  return (1.0 - t) * factors[k - 1] + t * factors[k];
}

// ---------------------------------------------------------------------------
// The distribution

GoniometricDistribution::GoniometricDistribution()
    : GoniometricDistribution(PhotometricWeb{{0.0f, 180.0f}, {0.0f}, {0.0, 0.0}, 1.0}) {}

GoniometricDistribution::GoniometricDistribution(const PhotometricWeb& web) {
  const std::size_t nv = web.vertical_deg.size(), nh_in = web.horizontal_deg.size();
  if (nv < 2) throw std::invalid_argument("photometric web: " + std::to_string(nv) + " vertical angles (at least 2 needed)");
  for (std::size_t i = 0; i < nv; ++i) {
    const float v = web.vertical_deg[i];
    if (!(v >= 0.0f && v <= 180.0f))
      throw std::invalid_argument("photometric web: vertical angle " + std::to_string(i + 1) + " = " + number_text(v) +
                                  " is outside [0, 180]");
    if (i > 0 && !(v > web.vertical_deg[i - 1]))
      throw std::invalid_argument("photometric web: vertical angle " + std::to_string(i + 1) + " = " + number_text(v) +
                                  " is not above the previous one");
  }
  std::string message;
  if (!classify_horizontal_angles(web.horizontal_deg, symmetry_, message))
    throw std::invalid_argument("photometric web: " + message);
  if (web.candela.size() != nv * nh_in)
    throw std::invalid_argument("photometric web: " + std::to_string(web.candela.size()) + " candela values for " +
                                std::to_string(nv) + " x " + std::to_string(nh_in) + " angles");
  if (!(web.scale >= 0.0) || !std::isfinite(web.scale))
    throw std::invalid_argument("photometric web: scale = " + number_text(web.scale) + " is negative or not finite");
  for (std::size_t k = 0; k < web.candela.size(); ++k) {
    const double c = web.candela[k];
    if (!(c >= 0.0) || !(c * web.scale <= double(FLT_MAX)))
      throw std::invalid_argument("photometric web: candela value " + std::to_string(k + 1) + " = " + number_text(c) +
                                  (c >= 0.0 ? " times the scale is not a finite float" : " is negative or not a number"));
  }

  // Source rows on [0, 360]: (angle, row in the web); a row < 0 means "interpolate
  // the web at this angle" (the 180 row a 90-270 web may lack).
  const std::vector<float>& h = web.horizontal_deg;
  std::vector<std::pair<double, int>> rows;
  switch (symmetry_) {
    case HorizontalSymmetry::kAxial:
      rows = {{0.0, 0}, {360.0, 0}};
      break;
    case HorizontalSymmetry::kQuadrant:
      for (std::size_t i = 0; i < nh_in; ++i) {
        const double a = h[i];
        rows.insert(rows.end(), {{a, int(i)}, {180.0 - a, int(i)}, {180.0 + a, int(i)}, {360.0 - a, int(i)}});
      }
      break;
    case HorizontalSymmetry::kBilateral0_180:
      for (std::size_t i = 0; i < nh_in; ++i) rows.insert(rows.end(), {{double(h[i]), int(i)}, {360.0 - h[i], int(i)}});
      break;
    case HorizontalSymmetry::kBilateral90_270: {
      bool has_180 = false;
      for (std::size_t i = 0; i < nh_in; ++i) {
        const double a = h[i];
        rows.push_back({a, int(i)});
        if (a <= 180.0) rows.push_back({180.0 - a, int(i)});
        if (a >= 180.0) rows.push_back({540.0 - a, int(i)});
        has_180 |= a == 180.0;
      }
      if (!has_180) rows.insert(rows.end(), {{0.0, -1}, {180.0, -1}, {360.0, -1}});
      break;
    }
    case HorizontalSymmetry::kNone:
      for (std::size_t i = 0; i < nh_in; ++i) rows.push_back({double(h[i]), int(i)});
      if (h.back() < 360.0f) rows.push_back({360.0, 0});
      break;
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<int> source;
  for (const auto& [angle, row] : rows) {
    const float a = float(angle);
    if (!horizontal_.empty() && !(a > horizontal_.back())) continue;  // a mirror of a row already there
    horizontal_.push_back(a);
    source.push_back(row);
  }

  vertical_ = web.vertical_deg;
  const int nh = int(horizontal_.size());
  // One zero column, rows of whole 64-byte lines; the lookup's gather indices are int32.
  const std::size_t stride = (nv + 1 + 15) / 16 * 16;
  if ((horizontal_.size() + 1) * stride > std::size_t(INT32_MAX))
    throw std::invalid_argument("photometric web: " + std::to_string(nv) + " x " + std::to_string(horizontal_.size()) +
                                " expanded angles are too many for 32-bit lookup indices");
  row_stride_ = int(stride);
  candela_.assign(std::size_t(nh + 1) * row_stride_, 0.0f);
  for (int j = 0; j < nh; ++j) {
    float* out = &candela_[std::size_t(j) * row_stride_];
    if (source[j] >= 0) {
      const double* in = &web.candela[std::size_t(source[j]) * nv];
      for (std::size_t v = 0; v < nv; ++v) out[v] = float(in[v] * web.scale);
    } else {
      // The 90-270 web at 180 (angle 0, 180 or 360 of the expansion): linear between
      // the file's rows around 180, which is the bilinear function's value there.
      std::size_t k = 0;
      while (h[k + 1] < 180.0f) ++k;
      const double s = (180.0 - h[k]) / (double(h[k + 1]) - h[k]);
      const double* r0 = &web.candela[k * nv];
      const double* r1 = &web.candela[(k + 1) * nv];
      for (std::size_t v = 0; v < nv; ++v) out[v] = float(((1.0 - s) * r0[v] + s * r1[v]) * web.scale);
    }
  }

  const float inf = std::numeric_limits<float>::infinity();
  const int pv = round_up_pow2(int(nv)), ph = round_up_pow2(nh);
  vertical_first_step_ = pv / 2;
  horizontal_first_step_ = ph / 2;
  vertical_padded_.assign(std::size_t(pv) + 1, inf);
  std::copy(vertical_.begin(), vertical_.end(), vertical_padded_.begin());
  horizontal_padded_.assign(std::size_t(ph) + 1, inf);
  std::copy(horizontal_.begin(), horizontal_.end(), horizontal_padded_.begin());

  // Flux in closed form (see the header) and the maximum.
  std::vector<double> wa(nv - 1), wb(nv - 1);
  for (std::size_t i = 0; i + 1 < nv; ++i) sin_weights(vertical_[i] * kRadPerDeg, vertical_[i + 1] * kRadPerDeg, wa[i], wb[i]);
  double flux = 0.0, peak = 0.0;
  for (int j = 0; j < nh; ++j)
    for (std::size_t v = 0; v < nv; ++v) peak = std::max(peak, double(candela_at(j, int(v))));
  for (int j = 0; j + 1 < nh; ++j) {
    const double dphi = (double(horizontal_[j + 1]) - horizontal_[j]) * kRadPerDeg;
    double column = 0.0;
    for (std::size_t i = 0; i + 1 < nv; ++i) {
      const double lo = double(candela_at(j, int(i))) + candela_at(j + 1, int(i));
      const double hi = double(candela_at(j, int(i + 1))) + candela_at(j + 1, int(i + 1));
      column += wa[i] * lo + wb[i] * hi;
    }
    flux += 0.5 * dphi * column;
  }
  flux_lumens_ = flux;
  intensity_max_ = peak;
}

GoniometricView GoniometricDistribution::view() const {
  GoniometricView v;
  v.vertical_deg = vertical_padded_.data();
  v.horizontal_deg = horizontal_padded_.data();
  v.candela = candela_.data();
  v.vertical_count = int32_t(vertical_.size());
  v.horizontal_count = int32_t(horizontal_.size());
  v.row_stride = row_stride_;
  v.vertical_first_step = vertical_first_step_;
  v.horizontal_first_step = horizontal_first_step_;
  v.vertical_min_deg = vertical_.empty() ? 0.0f : vertical_.front();
  v.vertical_max_deg = vertical_.empty() ? -1.0f : vertical_.back();
  return v;
}

float GoniometricDistribution::intensity(double theta, double phi) const {
  if (vertical_.size() < 2 || !std::isfinite(theta) || !std::isfinite(phi)) return 0.0f;
  if (theta < vertical_.front() || theta > vertical_.back()) return 0.0f;
  if (phi < 0.0 || phi > 360.0) {  // 360 itself stays: the 360 row of a 0-360 file
    phi = std::fmod(phi, 360.0);
    if (phi < 0.0) phi += 360.0;
  }
  std::size_t i, j;
  double t, s;
  locate(vertical_, theta, i, t);
  locate(horizontal_, phi, j, s);
  const double c00 = candela_at(int(j), int(i)), c01 = candela_at(int(j), int(i + 1));
  const double c10 = candela_at(int(j + 1), int(i)), c11 = candela_at(int(j + 1), int(i + 1));
  return float((1.0 - s) * ((1.0 - t) * c00 + t * c01) + s * ((1.0 - t) * c10 + t * c11));
}

float GoniometricDistribution::intensity(const float d[3]) const {
  const double theta = std::acos(std::clamp(-double(d[2]), -1.0, 1.0)) / kRadPerDeg;
  double phi = std::atan2(double(d[1]), double(d[0])) / kRadPerDeg;
  if (phi < 0.0) phi += 360.0;
  if (!std::isfinite(double(d[0])) || !std::isfinite(double(d[1])) || !std::isfinite(double(d[2]))) return 0.0f;
  return intensity(theta, phi);
}

}  // namespace coray
