// Goniometric light sources: a luminous intensity distribution measured on a
// photometric web (IES LM-63 files, src/io/ies_file.h, give one), for lookups in any
// direction, with its total flux.
//
// Units. Intensities are candela; the flux is lumen. Every factor of the source (the
// file's candela multiplier, ballast factor, ballast-lamp factor, tilt factor) is
// applied once, when the distribution is built: intensity() and the packet lookup
// (goniometric_eval.h) return finished candela.
//
// Convention (photometric type C, as LM-63 defines it), in the luminaire frame:
//   * the vertical angle theta is measured from the nadir, which is -Z: theta = 0
//     straight down (0, 0, -1), 90 on the horizon (the XY plane), 180 straight up;
//   * the horizontal angle phi turns about the Z axis, counter-clockwise seen from
//     above: phi = 0 along +X (the luminaire's length axis, the "0-180 plane"),
//     90 along +Y, 180 along -X, 270 along -Y.
// So a unit direction d from the luminaire maps to
//   theta = acos(-d.z),  phi = atan2(d.y, d.x) (+360 when negative),
// and back: d = (sin theta cos phi, sin theta sin phi, -cos theta).
// Angles are in degrees everywhere in this module (the unit of the files).
//
// Orientation: a LuminaireFrame is the rotation luminaire_from_world (row-major 3x3;
// its rows are the luminaire's X, Y, Z axes in world coordinates). Directions are
// rotated into the luminaire frame before the lookup. luminaire_frame_aimed() builds
// one from the direction the nadir points to and an up vector.
//
// Symmetry: the horizontal angles of a web follow one of LM-63's symmetries (see
// HorizontalSymmetry). The distribution expands them once into rows covering the
// whole [0, 360] range, so that no lookup needs symmetry logic; the expanded
// bilinear function equals the bilinear function of the file's rows read through the
// symmetry (mirroring maps cells onto cells linearly).
//
// Interpolation: bilinear in (theta, phi) on the web's irregular grid; at a grid
// angle the value is exactly the stored candela. Outside the web's vertical range
// (e.g. above 90 for a 0-90 file) the intensity is 0.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace coray {

// The horizontal symmetries of LM-63 (type C), by the range of horizontal angles given.
enum class HorizontalSymmetry : uint32_t {
  kAxial = 0,            // one angle (0): the same in every vertical plane
  kQuadrant = 1,         // 0..90: symmetric about the 0-180 and the 90-270 planes
  kBilateral0_180 = 2,   // 0..180: symmetric about the 0-180 plane
  kBilateral90_270 = 3,  // 90..270: symmetric about the 90-270 plane
  kNone = 4,             // 0..360 (or 0..a, 180 < a < 360, closed over 360 by the 0 row)
};

// The symmetry the angles (degrees, strictly increasing) give, or false with a
// message (e.g. "horizontal angles 0..120 match no LM-63 symmetry") when none.
bool classify_horizontal_angles(const std::vector<float>& horizontal_deg, HorizontalSymmetry& symmetry,
                                std::string& message);
const char* horizontal_symmetry_name(HorizontalSymmetry symmetry);

// A type C photometric web: what a distribution is built from.
struct PhotometricWeb {
  std::vector<float> vertical_deg;    // >= 2, strictly increasing, in [0, 180]
  std::vector<float> horizontal_deg;  // >= 1, strictly increasing, one of the symmetries
  std::vector<double> candela;        // horizontal-major: candela[h * vertical count + v], >= 0
  double scale = 1.0;                 // multiplier applied to every value (>= 0)
};

// The rotation luminaire_from_world (row-major: m[3 * r + c]; row r is the luminaire's
// axis r in world coordinates). Identity by default.
struct LuminaireFrame {
  float m[9] = {1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f};
};

// The frame whose nadir (-Z, vertical angle 0) points along `aim` and whose +X axis
// (horizontal angle 0) is `up` made perpendicular to `aim` (up - (up . a) a,
// normalized); +Y = Z x X. Both need not be unit. For a floodlight tilted up from
// straight down, pass the world up vector: the luminaire's 0-180 plane is then the
// vertical plane of the tilt, with 0 on the sky side. Throws std::invalid_argument
// when aim is zero or not finite, or up is parallel to aim.
LuminaireFrame luminaire_frame_aimed(const float aim[3], const float up[3]);

// The angle in degrees between the luminaire's +Z axis (in world coordinates) and
// `world_up`: how far the luminaire is tilted from its photometric position (nadir
// straight down). This is the angle an LM-63 TILT table is read at.
double luminaire_tilt_deg(const LuminaireFrame& frame, const float world_up[3]);

// The plain data the packet lookup reads (goniometric_eval.h), shared by every ISA.
// Pointers borrow the GoniometricDistribution's arrays: valid while it lives.
struct GoniometricView {
  // vertical_count angles, then +inf up to index 2 * vertical_first_step (inclusive).
  const float* vertical_deg = nullptr;
  // horizontal_count angles from 0 to 360 (symmetry expanded), then +inf likewise.
  const float* horizontal_deg = nullptr;
  // (horizontal_count + 1) rows of row_stride floats: candela[h * row_stride + v];
  // column vertical_count and row horizontal_count are zero padding (read with
  // weight 0 at the last grid angle).
  const float* candela = nullptr;
  int32_t vertical_count = 0;
  int32_t horizontal_count = 0;
  int32_t row_stride = 0;
  // Half the power of two >= the angle count: the first step of the binary search,
  // which takes log2(2 * first_step) steps for every lane.
  int32_t vertical_first_step = 0;
  int32_t horizontal_first_step = 0;
  float vertical_min_deg = 0.0f;  // the web's vertical range; 0 candela outside it
  float vertical_max_deg = 0.0f;
};

class GoniometricDistribution {
 public:
  // 0 cd everywhere (a valid view, so a lookup of it reads nothing out of bounds).
  GoniometricDistribution();
  // Validates and expands the web; throws std::invalid_argument naming the first bad
  // value (a value times scale must be a finite float).
  explicit GoniometricDistribution(const PhotometricWeb& web);

  // Scalar reference lookup (double arithmetic, std:: search), in candela. phi outside
  // [0, 360] is taken modulo 360 (360 itself reads the 360 row, which a 0-360 file may
  // give apart from its 0 row); theta outside the vertical range, or a non-finite
  // angle, gives 0.
  float intensity(double theta_deg, double phi_deg) const;
  // The same for a unit direction in the luminaire frame (std::acos, std::atan2).
  float intensity(const float direction[3]) const;

  // The total luminous flux of the bilinear distribution in lumen:
  //   sum over cells of the integral of I(theta, phi) sin(theta) dtheta dphi,
  // in closed form per cell (I is linear in phi, so the phi integral is the
  // trapezoid, exactly; the theta integral of (a + b theta) sin(theta) is exact),
  // in double: the result is exact up to double rounding (relative error ~1e-12).
  double total_flux_lumens() const { return flux_lumens_; }
  // The largest intensity anywhere (the bilinear function peaks at a grid angle).
  double intensity_max() const { return intensity_max_; }

  HorizontalSymmetry symmetry() const { return symmetry_; }
  // The grid after symmetry expansion (horizontal from 0 to 360).
  const std::vector<float>& vertical_deg() const { return vertical_; }
  const std::vector<float>& horizontal_deg() const { return horizontal_; }
  // Candela at grid point (h, v) of the expanded grid.
  float candela_at(int h, int v) const { return candela_[std::size_t(h) * row_stride_ + v]; }

  GoniometricView view() const;

 private:
  std::vector<float> vertical_, horizontal_;  // exact angles, no padding
  std::vector<float> vertical_padded_, horizontal_padded_;
  std::vector<float> candela_;                // padded rows
  int row_stride_ = 0;
  int vertical_first_step_ = 0, horizontal_first_step_ = 0;
  HorizontalSymmetry symmetry_ = HorizontalSymmetry::kAxial;
  double flux_lumens_ = 0.0;
  double intensity_max_ = 0.0;
};

// A lamp-tilt table (LM-63 TILT=INCLUDE or a TILT file): the factor every candela
// value is multiplied by when the lamp is tilted from its photometric position
// (luminaire_tilt_deg()), for lamps whose output depends on their burning position.
struct TiltTable {
  std::vector<float> angles_deg;  // strictly increasing, in [0, 180]
  std::vector<float> factors;     // >= 0, one per angle
  // The factor at a tilt angle: linear between the table's angles, the end values
  // beyond them (and for NaN); 1 for an empty table (no tilt dependence).
  double factor(double angle_deg) const;
};

// A luminaire's photometry as a goniometric light holds it (shared, immutable): the
// distribution with every factor of the source applied except the lamp-tilt factor,
// which depends on how the light is oriented and is applied per light.
struct Photometry {
  std::string name;                      // where it came from (a file name), for messages
  GoniometricDistribution distribution;  // candela at tilt factor 1
  TiltTable tilt;                        // empty: no tilt dependence (TILT=NONE)
};

}  // namespace coray
