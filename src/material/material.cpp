#include "material/material.h"
#include "math/number_text.h"

#include <array>
#include <charconv>
#include <cmath>

namespace coray {
namespace {

// Shortest decimal that reads back as the same float ("1.5", "nan", "inf"), so a
// message shows the value the caller actually passed.
std::string material_field(const char* field, int i) { return std::string(field) + "[" + std::to_string(i) + "]"; }

// "" when lo <= v <= hi (false for NaN, so NaN is always rejected).
std::string check_material_range(const std::string& field, float v, float lo, float hi) {
  if (v >= lo && v <= hi) return "";
  return field + " = " + number_text(v) + " is outside [" + number_text(lo) + ", " + number_text(hi) + "]";
}

std::string check_material_rgb(const char* field, const float rgb[3], float lo, float hi) {
  for (int i = 0; i < 3; ++i)
    if (std::string m = check_material_range(material_field(field, i), rgb[i], lo, hi); !m.empty()) return m;
  return "";
}

std::string check_material_finite(const std::string& field, float v) {
  if (std::isfinite(v)) return "";
  return field + " = " + number_text(v) + " is not finite";
}

}  // namespace

std::string check_material(const MaterialParams& m, int64_t texture_count) {
  if (m.type != MaterialType::kPhong && m.type != MaterialType::kMirror && m.type != MaterialType::kDielectric &&
      m.type != MaterialType::kTabulated)
    return "type = " + std::to_string(uint32_t(m.type)) +
           " is not a material type (0 phong, 1 mirror, 2 dielectric, 3 tabulated)";
  std::string problem;
  if (!(problem = check_material_rgb("diffuse", m.diffuse, 0.0f, 1.0f)).empty()) return problem;
  if (!(problem = check_material_rgb("specular", m.specular, 0.0f, 1.0f)).empty()) return problem;
  if (!(problem = check_material_range("exponent", m.exponent, 0.0f, 1.0e6f)).empty()) return problem;
  if (!(problem = check_material_range("ior", m.ior, 1.0f, 4.0f)).empty()) return problem;
  if (!(problem = check_material_rgb("transmission", m.transmission, 0.0f, 1.0f)).empty()) return problem;
  if (!(problem = check_material_range("opacity", m.opacity, 0.0f, 1.0f)).empty()) return problem;
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(m.emission[i]) || m.emission[i] < 0.0f)
      return material_field("emission", i) + " = " + number_text(m.emission[i]) + " must be finite and >= 0";
  for (int i = 0; i < 2; ++i) {
    if (!(problem = check_material_finite(material_field("uv_scale", i), m.uv_scale[i])).empty()) return problem;
    if (!(problem = check_material_finite(material_field("uv_offset", i), m.uv_offset[i])).empty()) return problem;
  }
  if (m.diffuse_texture < -1 || (texture_count >= 0 && m.diffuse_texture >= texture_count)) {
    std::string allowed = texture_count > 0 ? "-1 or 0.." + std::to_string(texture_count - 1)
                          : texture_count == 0 ? "-1: the scene has no textures"
                                               : "-1 or a texture index";
    return "diffuse_texture = " + std::to_string(m.diffuse_texture) + " is not a texture index (" + allowed + ")";
  }
  // Energy conservation of the normalized Phong lobe (see material.h). The slack
  // absorbs the rounding of decimal inputs such as 0.7 + 0.3.
  if (m.type == MaterialType::kPhong) {
    for (int i = 0; i < 3; ++i) {
      const float sum = m.diffuse[i] + m.specular[i];
      if (sum > 1.0f + 1.0e-6f)
        return material_field("diffuse", i) + " + " + material_field("specular", i) + " = " + number_text(sum) +
               " > 1: the material would create energy";
    }
  }
  if (m.type == MaterialType::kTabulated) {
    if (!m.brdf)
      return "a tabulated material needs its BRDF table (coray_material_create_from_brdf(), or \"brdf\" in a scene "
             "file)";
    if (m.diffuse_texture >= 0)
      return "diffuse_texture is set: a tabulated material takes no texture (its BRDF is the table)";
    const BrdfTable::MaxAlbedo a = m.brdf->max_albedo();
    if (a.value > 1.0 + kBrdfAlbedoTolerance)
      return "the BRDF table \"" + m.brdf->name() + "\" reflects " + number_text(float(a.value)) +
             " of the light it receives (channel " + std::to_string(a.channel) + "): more than 1 would create energy";
  }
  return "";
}

void finalize_material(MaterialParams& m) {
  if (m.type != MaterialType::kTabulated || !m.brdf) return;
  m.brdf_view = m.brdf->view();
  const double normal[3] = {0.0, 0.0, 1.0};
  const std::array<double, 3> albedo = m.brdf->directional_albedo(normal);
  for (int c = 0; c < 3; ++c) m.brdf_albedo[c] = float(albedo[c]);
}

}  // namespace coray
