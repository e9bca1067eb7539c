// Tabulated (measured or sampled) BRDFs: RGB values in 1/sr on a grid of angles, and
// their interpolant. The packet lookups are in brdf_table_eval.h (templates on W); the
// file format is in io/brdf_file.h and docs/brdf_format.md.
//
// Frame: the local shading frame, normal = +Z, tangent = +X, bitangent = +Y. Both
// directions point away from the surface (wi towards the light, wo towards the
// viewer) and are unit vectors. theta = acos(z) in [0, pi/2], phi = atan2(y, x) taken
// into [0, 2 pi). A pair with wi.z <= 0 or wo.z <= 0 (at or below the horizon)
// evaluates to 0.
//
// Kinds (the values are part of the file format; never renumbered):
//   kIsotropic      axes (theta_in, theta_out, phi_diff), phi_diff = |phi_out - phi_in|
//                   folded into [0, pi]. Assumes the BRDF is mirror symmetric in
//                   phi_diff (f(dphi) = f(-dphi)), which holds for every isotropic
//                   model in brdf_generate.h and for MERL-style data.
//   kIsotropicFull  axes (theta_in, theta_out, phi_diff), phi_diff = phi_out - phi_in
//                   taken into [0, 2 pi): no symmetry assumed.
//   kAnisotropic    axes (theta_in, phi_in, theta_out, phi_out), phi in [0, 2 pi).
//
// Each axis is a strictly increasing, irregular grid of 2 to kMaxAxisSize angles
// inside its domain ([0, pi/2] for theta, [0, pi] for a folded phi_diff, [0, 2 pi]
// otherwise). Nodes are stored in C order: the first axis varies slowest. The
// interpolant is multilinear in the angles (trilinear for the isotropic kinds,
// quadrilinear for the anisotropic one) and constant beyond the first and last node
// of an axis. Phi axes are not wrapped: a table covering the whole circle lists both
// 0 and 2 pi (brdf_generate.h does, with equal values); otherwise the gap clamps.
//
// Energy: directional_albedo(wi) = integral of f(wi, wo) cos(theta_out) over the
// hemisphere of wo, for the interpolant itself. It is computed exactly (up to double
// rounding): along the outgoing axes the interpolant is piecewise linear, so the phi
// integral is the trapezoid rule on the nodes and the theta integral of a linear
// function times sin(theta) cos(theta) has a closed form. Along the incident axes it
// is multilinear, so the albedo of any wi is the same interpolation of the albedos at
// the incident nodes, and max_albedo() (over the nodes) bounds every direction.
// A table whose albedo exceeds 1 reflects more energy than it receives; what to do
// about it is the loader's choice (BrdfEnergyPolicy, io/brdf_file.h):
// renormalize_energy() scales such incident slices down to albedo 1.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace coray {

enum class BrdfTableKind : uint32_t { kIsotropic = 1, kIsotropicFull = 2, kAnisotropic = 3 };

inline constexpr int kBrdfMaxAxisSize = 4096;
// At most 2^24 nodes (256 MiB of kernel data), so that node * 4 fits an int32 gather index.
inline constexpr int64_t kBrdfMaxNodeCount = int64_t(1) << 24;
// Albedo above 1 by at most this much is accepted as rounding or measurement noise.
inline constexpr double kBrdfAlbedoTolerance = 1e-3;

// Number of axes of a kind (3 or 4), 0 for an unknown value.
int brdf_axis_count(BrdfTableKind kind);
// The axis names of a kind, as the text format writes them ("theta_in", ...).
const char* brdf_axis_name(BrdfTableKind kind, int axis);
// "isotropic", "isotropic_full", "anisotropic"; "" for an unknown value.
const char* brdf_kind_name(BrdfTableKind kind);
// The upper end of an axis's domain (pi/2, pi or 2 pi, as the float just above).
float brdf_axis_max(BrdfTableKind kind, int axis);
// True for the theta axes (a cell's weight in the albedo integral includes sin cos).
bool brdf_axis_is_theta(BrdfTableKind kind, int axis);

// Plain data for the kernels (brdf_table_eval.h): pointers into a BrdfTable, valid while
// it lives. Unused entries of the 4-arrays (kIsotropic*: index 3) are zero.
struct BrdfTableView {
  BrdfTableKind kind = BrdfTableKind::kIsotropic;
  int32_t axis_count = 0;
  int32_t size[4] = {0, 0, 0, 0};        // nodes per axis
  int32_t stride[4] = {0, 0, 0, 0};      // nodes between neighbours along an axis
  int32_t first_step[4] = {0, 0, 0, 0};  // bit_floor(size - 1): first step of the search
  const float* axis[4] = {nullptr, nullptr, nullptr, nullptr};  // size[k] values
  // axis[k][0 .. size-2] then NaN up to 2 * first_step entries (NaN <= x is false for
  // every x, +inf included): a search that starts
  // at 0 and adds first_step, first_step/2, ..., 1 where keys[i + step] <= x ends on
  // the cell [axis[i], axis[i+1]] holding x (clamped to the first and last cell), in
  // ceil(log2(size)) steps for every lane.
  const float* search_keys[4] = {nullptr, nullptr, nullptr, nullptr};
  const float* rgbx = nullptr;  // 4 floats per node: r, g, b, 0 (one 16-byte texel)
};

class BrdfTable {
 public:
  // axes: brdf_axis_count(kind) increasing grids; rgb: 3 floats per node, C order.
  // Throws std::invalid_argument with check()'s message when they are not valid.
  BrdfTable(BrdfTableKind kind, std::vector<std::vector<float>> axes, const std::vector<float>& rgb,
            std::string name = "");

  // "" when valid, else the first problem: "axis 1 (phi_in) value 3 = 0.5 is not
  // greater than value 2 = 0.5", "rgb value 17 (node 5, g) = nan is not finite",
  // "rgb value 3 = -0.1 is negative", sizes outside [2, kBrdfMaxAxisSize], node count
  // over kBrdfMaxNodeCount, values outside an axis's domain, rgb.size() != 3 * nodes.
  static std::string check(BrdfTableKind kind, const std::vector<std::vector<float>>& axes,
                           const std::vector<float>& rgb);

  BrdfTableKind kind() const { return kind_; }
  int axis_count() const { return brdf_axis_count(kind_); }
  const std::vector<float>& axis(int k) const { return axes_[k]; }
  const std::string& name() const { return name_; }
  int64_t node_count() const { return node_count_; }
  // Flat node index of per-axis indices (C order).
  int64_t node_index(const int index[4]) const;
  // RGB of node i, in 1/sr.
  std::array<float, 3> node_rgb(int64_t i) const {
    return {rgbx_[4 * i], rgbx_[4 * i + 1], rgbx_[4 * i + 2]};
  }
  // All values, 3 per node, C order (what the file writers store).
  std::vector<float> rgb() const;
  // Multiplies node i's RGB by s (finite, >= 0). Call update_albedo() afterwards.
  void scale_node(int64_t i, float s);

  // The angles of a direction pair in this table's axis order (theta/phi as in the file
  // comment, phi_diff folded or wrapped per kind), in double precision.
  std::array<double, 4> angles(const double wi[3], const double wo[3]) const;
  // Scalar reference: std::acos / std::atan2 in double, binary search, multilinear
  // interpolation in double. 0 when wi.z <= 0 or wo.z <= 0.
  std::array<double, 3> evaluate(const double wi[3], const double wo[3]) const;
  std::array<double, 3> evaluate(const float wi[3], const float wo[3]) const;
  // The interpolant at given axis coordinates (angles in the axis order).
  std::array<double, 3> evaluate_angles(const double coord[4]) const;

  // Cosine-weighted integral over the outgoing hemisphere (see the file comment),
  // per channel; 0 for wi.z <= 0.
  std::array<double, 3> directional_albedo(const double wi[3]) const;
  // The albedo at incident node n (0 .. incident_node_count() - 1: theta_in nodes for
  // the isotropic kinds, theta_in x phi_in nodes, C order, for the anisotropic one).
  const std::array<double, 3>& incident_node_albedo(int64_t n) const { return incident_albedo_[n]; }
  int64_t incident_node_count() const { return int64_t(incident_albedo_.size()); }
  // The largest albedo over incident directions and channels, and where it occurs.
  struct MaxAlbedo {
    double value = 0.0;
    int64_t incident_node = 0;
    int channel = 0;
  };
  MaxAlbedo max_albedo() const;
  // Recomputes the albedos after scale_node() calls.
  void update_albedo();

  BrdfTableView view() const;

 private:
  void build_search_keys();
  void compute_outgoing_weights();

  BrdfTableKind kind_;
  std::string name_;
  std::vector<float> axes_[4];
  std::vector<float> keys_[4];
  std::vector<float> rgbx_;
  int64_t node_count_ = 0;
  int32_t stride_[4] = {0, 0, 0, 0};
  std::vector<double> out_weight_theta_, out_weight_phi_;  // albedo quadrature weights
  std::vector<std::array<double, 3>> incident_albedo_;
};

// Scales every incident slice whose albedo exceeds 1 (largest channel) down to albedo
// 1 - 2^-20, all three channels by the same factor (the colour is kept). Incident slices
// are independent, so the result may no longer be reciprocal where it was scaled.
// Returns how many slices were scaled and the largest albedo found before scaling.
struct BrdfRenormalization {
  int64_t slices_scaled = 0;
  double largest_albedo = 0.0;  // before scaling
};
BrdfRenormalization renormalize_energy(BrdfTable& table);

}  // namespace coray
