#include "light/environment.h"
#include "math/constants.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace coray {
namespace {

// Index of the interval of `cdf` (n + 1 increasing entries from 0 to 1) holding u.
int find_interval(const float* cdf, int n, float u) {
  const float* it = std::upper_bound(cdf, cdf + n + 1, u);
  int i = int(it - cdf) - 1;
  return std::clamp(i, 0, n - 1);
}

}  // namespace

// world_from_env: the rotation taking +Y onto `up` (about the axis +Y x up, by the
// angle between them), after a turn of `degrees` about +Y.
void environment_rotation(const float up_in[3], float degrees, float m[9]) {
  double up[3] = {up_in[0], up_in[1], up_in[2]};
  const double len = std::sqrt(up[0] * up[0] + up[1] * up[1] + up[2] * up[2]);
  for (double& c : up) c /= len;
  const double t = double(degrees) * 3.14159265358979323846 / 180.0;
  const double yaw[9] = {std::cos(t), 0, std::sin(t), 0, 1, 0, -std::sin(t), 0, std::cos(t)};
  // Rodrigues: axis k = Y x up, cos = up_y.
  double k[3] = {up[2], 0.0, -up[0]};
  const double s = std::sqrt(k[0] * k[0] + k[2] * k[2]), c = up[1];
  double tilt[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  if (s > 1e-12) {
    for (double& v : k) v /= s;
    const double K[9] = {0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0};
    double K2[9];
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 3; ++q) K2[3 * r + q] = K[3 * r] * K[q] + K[3 * r + 1] * K[3 + q] + K[3 * r + 2] * K[6 + q];
    for (int i = 0; i < 9; ++i) tilt[i] += s * K[i] + (1.0 - c) * K2[i];
  } else if (c < 0.0) {  // up = -Y: half a turn about X
    const double flip[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};
    std::memcpy(tilt, flip, sizeof tilt);
  }
  for (int r = 0; r < 3; ++r)
    for (int q = 0; q < 3; ++q)
      m[3 * r + q] = float(tilt[3 * r] * yaw[q] + tilt[3 * r + 1] * yaw[3 + q] + tilt[3 * r + 2] * yaw[6 + q]);
}

std::string check_environment(const EnvironmentParams& p) {
  if (!(std::isfinite(p.scale) && p.scale >= 0.0f)) return "scale = " + std::to_string(p.scale) + " must be finite and >= 0";
  if (!(p.samples >= 1 && p.samples <= 4096)) return "samples = " + std::to_string(p.samples) + " is outside [1, 4096]";
  // A rotation: orthonormal rows, determinant +1 (to 1e-4).
  const float* m = p.world_from_env;
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(m[i])) return "world_from_env[" + std::to_string(i) + "] is not finite";
  for (int r = 0; r < 3; ++r)
    for (int s = 0; s < 3; ++s) {
      const double d = double(m[3 * r]) * m[3 * s] + double(m[3 * r + 1]) * m[3 * s + 1] + double(m[3 * r + 2]) * m[3 * s + 2];
      if (std::fabs(d - (r == s ? 1.0 : 0.0)) > 1e-4) return "world_from_env is not a rotation (rows not orthonormal)";
    }
  const double det = double(m[0]) * (double(m[4]) * m[8] - double(m[5]) * m[7]) -
                     double(m[1]) * (double(m[3]) * m[8] - double(m[5]) * m[6]) +
                     double(m[2]) * (double(m[3]) * m[7] - double(m[4]) * m[6]);
  if (det < 0.0) return "world_from_env is a reflection (determinant -1), not a rotation";
  return "";
}

EnvironmentLight::EnvironmentLight(int width, int height, const float* rgba, const EnvironmentParams& params)
    : width_(width), height_(height), params_(params) {
  if (width < 1 || height < 1 || !rgba) throw std::invalid_argument("environment: the image is empty");
  if (std::string problem = check_environment(params); !problem.empty())
    throw std::invalid_argument("environment: " + problem);
  const std::size_t n = std::size_t(width) * std::size_t(height);
  rgb_.resize(3 * n);
  std::vector<double> weight(n);
  double mean = 0.0;
  for (int j = 0; j < height; ++j) {
    // Solid angle of a texel of row j: (2 pi / W) (cos theta0 - cos theta1).
    const double omega = 2.0 * kPi / width * (std::cos(kPi * j / height) - std::cos(kPi * (j + 1) / height));
    for (int i = 0; i < width; ++i) {
      const std::size_t t = std::size_t(j) * width + i;
      for (int c = 0; c < 3; ++c) {
        const float v = rgba[4 * t + c];
        if (!std::isfinite(v) || v < 0.0f)
          throw std::invalid_argument("environment: texel (" + std::to_string(i) + ", " + std::to_string(j) +
                                      ") channel " + std::to_string(c) + " = " + std::to_string(v) +
                                      " is not a finite radiance >= 0");
        rgb_[3 * t + c] = v * params.scale;
      }
      const double y = 0.2126 * rgb_[3 * t] + 0.7152 * rgb_[3 * t + 1] + 0.0722 * rgb_[3 * t + 2];
      weight[t] = y * omega;
      mean += y * omega;
    }
  }
  mean_luminance_ = mean / (4.0 * kPi);
  row_cdf_.assign(std::size_t(height) + 1, 0.0f);
  column_cdf_.assign(std::size_t(height) * (std::size_t(width) + 1), 0.0f);
  texel_pdf_.assign(n, 0.0f);
  std::vector<double> row_weight(std::size_t(height), 0.0);
  for (int j = 0; j < height; ++j) {
    double sum = 0.0;
    for (int i = 0; i < width; ++i) sum += weight[std::size_t(j) * width + i];
    row_weight[std::size_t(j)] = sum;
    float* cdf = column_cdf_.data() + std::size_t(j) * (width + 1);
    double acc = 0.0;
    for (int i = 0; i < width; ++i) {
      acc += weight[std::size_t(j) * width + i];
      cdf[i + 1] = sum > 0.0 ? float(acc / sum) : float(i + 1) / float(width);
    }
    cdf[width] = 1.0f;
    total_weight_ += sum;
  }
  double acc = 0.0;
  for (int j = 0; j < height; ++j) {
    acc += row_weight[std::size_t(j)];
    row_cdf_[std::size_t(j) + 1] = total_weight_ > 0.0 ? float(acc / total_weight_) : float(j + 1) / float(height);
  }
  row_cdf_[std::size_t(height)] = 1.0f;
  if (total_weight_ > 0.0) {
    for (int j = 0; j < height; ++j) {
      const double omega = 2.0 * kPi / width * (std::cos(kPi * j / height) - std::cos(kPi * (j + 1) / height));
      for (int i = 0; i < width; ++i) {
        const std::size_t t = std::size_t(j) * width + i;
        texel_pdf_[t] = float(weight[t] / total_weight_ / omega);
      }
    }
  }
}

int EnvironmentLight::texel_of(const float w[3]) const {
  // Into the panorama's frame: env_from_world = transpose(world_from_env).
  const float* m = params_.world_from_env;
  const float x = m[0] * w[0] + m[3] * w[1] + m[6] * w[2];
  const float y = m[1] * w[0] + m[4] * w[1] + m[7] * w[2];
  const float z = m[2] * w[0] + m[5] * w[1] + m[8] * w[2];
  const double theta = std::acos(std::clamp(double(y), -1.0, 1.0));
  double phi = std::atan2(double(x), -double(z));
  if (phi < 0.0) phi += 2.0 * kPi;
  const int i = std::clamp(int(phi / (2.0 * kPi) * width_), 0, width_ - 1);
  const int j = std::clamp(int(theta / kPi * height_), 0, height_ - 1);
  return j * width_ + i;
}

void EnvironmentLight::radiance(const float dir[3], float rgb[3]) const {
  const int t = texel_of(dir);
  for (int c = 0; c < 3; ++c) rgb[c] = rgb_[3 * std::size_t(t) + c];
}

float EnvironmentLight::pdf(const float dir[3]) const { return texel_pdf_[std::size_t(texel_of(dir))]; }

void EnvironmentLight::sample(float u1, float u2, float dir[3], float& pdf_out, float rgb[3]) const {
  if (black()) {
    dir[0] = 0, dir[1] = 1, dir[2] = 0;
    pdf_out = 0.0f;
    rgb[0] = rgb[1] = rgb[2] = 0.0f;
    return;
  }
  const int j = find_interval(row_cdf_.data(), height_, u1);
  const float r0 = row_cdf_[std::size_t(j)], r1 = row_cdf_[std::size_t(j) + 1];
  const float v_in = r1 > r0 ? (u1 - r0) / (r1 - r0) : 0.5f;  // reused: uniform within the row
  const float* cdf = column_cdf_.data() + std::size_t(j) * (width_ + 1);
  const int i = find_interval(cdf, width_, u2);
  const float c0 = cdf[i], c1 = cdf[i + 1];
  const float u_in = c1 > c0 ? (u2 - c0) / (c1 - c0) : 0.5f;
  // Uniform in solid angle inside the texel: phi linear, cos theta linear.
  const double phi = 2.0 * kPi * (i + std::clamp(double(u_in), 0.0, 0.999999)) / width_;
  const double cos0 = std::cos(kPi * j / height_), cos1 = std::cos(kPi * (j + 1) / height_);
  const double cos_theta = cos0 + (cos1 - cos0) * std::clamp(double(v_in), 0.0, 0.999999);
  const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
  const float e[3] = {float(sin_theta * std::sin(phi)), float(cos_theta), float(-sin_theta * std::cos(phi))};
  const float* m = params_.world_from_env;
  for (int r = 0; r < 3; ++r) dir[r] = m[3 * r] * e[0] + m[3 * r + 1] * e[1] + m[3 * r + 2] * e[2];
  const std::size_t t = std::size_t(j) * width_ + i;
  pdf_out = texel_pdf_[t];
  for (int c = 0; c < 3; ++c) rgb[c] = rgb_[3 * t + c];
}

}  // namespace coray
