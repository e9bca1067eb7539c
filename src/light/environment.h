// An HDR environment: an equirectangular panorama of radiance that surrounds the
// scene, seen by rays that miss and lighting Phong and tabulated surfaces by importance
// sampling (glossy ones also by BRDF sampling, combined by MIS: docs/rendering.md).
//
// Frame: the panorama's own frame has +Y up. Texel (i, j) of a W x H image covers
// azimuth phi in [2 pi i / W, 2 pi (i+1) / W) and polar angle theta (from +Y) in
// [pi j / H, pi (j+1) / H): row 0 is the zenith. The direction of (theta, phi) is
// (sin theta sin phi, cos theta, -sin theta cos phi): phi = 0 looks down -Z (the
// centre column of the image is +Z behind the viewer, the usual "latlong" layout).
// world_from_env rotates that frame into the world (e.g. a yaw about the up axis, or
// +Y onto +Z for z-up scenes).
//
// Radiance is piecewise constant per texel (nearest lookup), in cd/m^2 = texel value
// * scale. Importance sampling draws a texel with probability proportional to its
// luminance times its solid angle (a marginal CDF over rows, a conditional CDF per
// row), then a uniform direction in it, so pdf(dir) = p(texel) / solid_angle(texel)
// matches the lookup exactly: the estimator of a constant environment has no noise
// from the sampling itself (the white furnace test relies on it). Texels of zero
// luminance are never drawn; a map that is black everywhere lights nothing.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace coray {

struct EnvironmentParams {
  float scale = 1.0f;                 // cd/m^2 per unit of texel value, >= 0
  float world_from_env[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // row-major rotation
  uint32_t samples = 16;              // importance samples per shading point, 1..4096
};

std::string check_environment(const EnvironmentParams& params);

// world_from_env for a panorama whose zenith (+Y) goes onto `up` (non-zero), turned by
// `degrees` about it: the rotation taking +Y onto up about +Y x up, after a turn about +Y.
void environment_rotation(const float up[3], float degrees, float world_from_env[9]);

class EnvironmentLight {
 public:
  // rgba: width x height float RGBA texels, rows packed, row 0 = zenith. Throws
  // std::invalid_argument for an empty image, non-finite or negative texels, or bad params.
  EnvironmentLight(int width, int height, const float* rgba, const EnvironmentParams& params);

  int width() const { return width_; }
  int height() const { return height_; }
  const EnvironmentParams& params() const { return params_; }
  // Rec.709 luminance of the whole sphere's mean radiance (cd/m^2), for tests.
  double mean_luminance() const { return mean_luminance_; }
  bool black() const { return total_weight_ <= 0.0; }

  // Radiance along a world direction (unit), nearest texel, times scale.
  void radiance(const float dir[3], float rgb[3]) const;
  // A direction (world, unit) for (u1, u2) in [0,1)^2, its pdf in 1/sr and the
  // radiance of the texel it was drawn from (no second lookup, so pdf and radiance
  // always belong to the same texel). When the map is black, returns pdf 0.
  void sample(float u1, float u2, float dir[3], float& pdf, float rgb[3]) const;
  // pdf of sample() producing `dir`.
  float pdf(const float dir[3]) const;

  // Plain data for the kernels.
  const float* texels() const { return rgb_.data(); }          // 3 floats per texel, scaled
  const float* row_cdf() const { return row_cdf_.data(); }     // height + 1 entries, 0 .. 1
  const float* column_cdf() const { return column_cdf_.data(); }  // height * (width + 1)

 private:
  int texel_of(const float dir[3]) const;
  int width_, height_;
  EnvironmentParams params_;
  std::vector<float> rgb_;
  std::vector<float> row_cdf_;
  std::vector<float> column_cdf_;
  std::vector<float> texel_pdf_;  // per texel: p(texel) / solid angle (1/sr)
  double total_weight_ = 0.0;
  double mean_luminance_ = 0.0;
};

}  // namespace coray
