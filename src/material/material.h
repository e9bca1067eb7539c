// Materials: what a surface does with light. Plain parameters, shared by the C API
// (CorayMaterialDesc mirrors them field for field), the scene loaders and the shading
// kernels.
//
//   kPhong       energy-normalized Phong: f = diffuse / pi + specular (n + 2) / (2 pi)
//                cos^n(alpha), alpha between the mirror direction of the light and the
//                view direction (Lewis 1994). diffuse + specular <= 1 per channel keeps
//                the reflected power at or below the incident one (a white furnace
//                test checks it); check_material() rejects more.
//   kMirror      ideal specular reflection with reflectance `specular` (per channel).
//   kTabulated   a tabulated (measured or sampled) BRDF, `brdf` (material/brdf_table.h),
//                in the local shading frame: normal = the shading normal, tangent =
//                dp/du of the surface's texture coordinates (the first triangle edge
//                without them) made perpendicular to it. Lit by every light source as
//                Phong is; it casts no reflected rays (Whitted: only ideal mirrors and
//                glass do). A table whose directional albedo exceeds 1 is refused (the
//                readers renormalize or reject such files). diffuse, specular,
//                exponent and textures do not apply.
//   kDielectric  smooth glass: Fresnel (exact, unpolarized) reflection and refraction
//                by the index of refraction `ior` (the outside is vacuum/air, 1.0), with
//                total internal reflection; the refracted ray is tinted by
//                `transmission`.
// Every type adds `emission` (cd/m^2, seen directly and in reflections; it does not
// light other surfaces) and has an `opacity` in [0, 1]: the fraction of light the
// surface stops. Below 1 the surface is "transparent" for the all-hits query: shadow
// rays are attenuated by (1 - opacity) instead of blocked, and camera rays see
// opacity * shading + (1 - opacity) * what lies behind.
//
// Textures: diffuse_texture (an index into the scene's textures, -1 for none)
// multiplies `diffuse` by the texture's RGB; with texture_alpha_is_opacity its alpha
// multiplies `opacity`. Texture coordinates are uv * uv_scale + uv_offset.
#pragma once
#include <cstdint>
#include <memory>
#include <string>

#include "material/brdf_table.h"

namespace coray {

enum class MaterialType : uint32_t { kPhong = 0, kMirror = 1, kDielectric = 2, kTabulated = 3 };

struct MaterialParams {
  MaterialType type = MaterialType::kPhong;
  float diffuse[3] = {0.8f, 0.8f, 0.8f};  // reflectance in [0, 1]
  float specular[3] = {0.0f, 0.0f, 0.0f}; // Phong: specular reflectance; mirror: reflectance
  float exponent = 32.0f;                 // Phong exponent n >= 0
  float ior = 1.5f;                       // dielectric, in [1, 4]
  float transmission[3] = {1.0f, 1.0f, 1.0f};  // dielectric tint in [0, 1]
  float opacity = 1.0f;                   // [0, 1]
  float emission[3] = {0.0f, 0.0f, 0.0f}; // cd/m^2, >= 0
  int32_t diffuse_texture = -1;           // index into the scene's textures, -1: none
  bool texture_alpha_is_opacity = false;
  float uv_scale[2] = {1.0f, 1.0f};
  float uv_offset[2] = {0.0f, 0.0f};
  std::shared_ptr<const BrdfTable> brdf;  // tabulated: required (shared, immutable)

  // Derived by finalize_material() for the kernels (tabulated): the table's lookup
  // view (valid while brdf lives, which this struct keeps alive) and its directional
  // albedo at normal incidence, the "diffuse colour" for the ambient term and the
  // albedo AOV.
  BrdfTableView brdf_view;
  float brdf_albedo[3] = {0.0f, 0.0f, 0.0f};
};

// What the kernels need (tabulated: brdf_view, brdf_albedo). Precondition:
// check_material() passed.
void finalize_material(MaterialParams& material);

// "" when the parameters are valid, else a message naming the first bad field and its
// value ("diffuse[1] = 1.5 is outside [0, 1]"). texture_count bounds diffuse_texture
// (pass -1 to skip that check).
std::string check_material(const MaterialParams& material, int64_t texture_count = -1);

// True when the surface can let light through (opacity < 1, or opacity from a texture).
inline bool material_is_transparent(const MaterialParams& m) {
  return m.opacity < 1.0f || (m.diffuse_texture >= 0 && m.texture_alpha_is_opacity);
}

}  // namespace coray
