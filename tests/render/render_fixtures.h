// Small scenes for the renderer suites, built straight from the internal layers
// (mesh and scene acceleration, RenderScene), without the C API.
#pragma once
#include <cmath>
#include <memory>
#include <vector>

#include "accel/mesh_build.h"
#include "isa_kernel_lookup.h"
#include "accel/scene_build.h"
#include "render/render_kernels.h"
#include "render/renderer.h"

namespace coray_test {

using namespace coray;

// An ISA and primary-packet width of the tile kernels.
struct Variant {
  const char* isa;
  int width;
};

// Every (ISA, width) the CPU runs, scalar W = 1 first (it always exists).
inline std::vector<Variant> render_variants() {
  std::vector<Variant> out;
  for (const char* isa : {"scalar", "sse4", "avx2", "avx512"}) {
    const RenderKernels* k = family_kernels(isa, &IsaKernels::render);
    if (!k) continue;
    const int widths[4] = {1, 4, 8, 16};
    for (int i = 0; i < 4; ++i)
      if (k->tile[i]) out.push_back({isa, widths[i]});
  }
  return out;
}

struct MeshSpec {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  std::vector<float> texcoords;  // optional, 2 per vertex
  std::vector<float> normals;    // optional, 3 per vertex
};

// An axis-aligned square in the plane z = z0, facing +z, side 2 * half, uv over [0, repeat]^2.
inline MeshSpec quad_z(float half, float z0 = 0.0f, float repeat = 1.0f) {
  MeshSpec m;
  m.positions = {-half, -half, z0, half, -half, z0, half, half, z0, -half, half, z0};
  m.indices = {0, 1, 2, 0, 2, 3};
  m.texcoords = {0, repeat, repeat, repeat, repeat, 0, 0, 0};
  return m;
}

// A UV sphere with normals.
inline MeshSpec sphere(float radius, int segments = 64, int rings = 32) {
  MeshSpec m;
  constexpr float kPi = 3.14159265358979f;
  for (int r = 0; r <= rings; ++r) {
    const float theta = kPi * float(r) / float(rings);
    for (int s = 0; s <= segments; ++s) {
      const float phi = 2.0f * kPi * float(s) / float(segments);
      const float n[3] = {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
      for (int a = 0; a < 3; ++a) {
        m.positions.push_back(radius * n[a]);
        m.normals.push_back(n[a]);
      }
      m.texcoords.push_back(float(s) / float(segments));
      m.texcoords.push_back(float(r) / float(rings));
    }
  }
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = uint32_t(r * (segments + 1) + s), b = a + 1, c = a + uint32_t(segments + 1), d = c + 1;
      // Counter-clockwise seen from outside: outward geometric normals.
      m.indices.insert(m.indices.end(), {a, b, c, b, d, c});
    }
  return m;
}

struct TestScene {
  std::vector<std::shared_ptr<MeshAccel>> meshes;
  std::vector<InstanceInput> inputs;
  std::unique_ptr<SceneAccel> accel;
  RenderScene rs;

  // Adds an instance of `spec` with material index `material` (0: default) and an
  // optional translation.
  void add(const MeshSpec& spec, uint32_t material, const float translate[3] = nullptr, bool transparent = false) {
    MeshInput in{spec.positions.data(), spec.positions.size() / 3, 12, spec.indices.data(), spec.indices.size() / 3, 12};
    std::shared_ptr<MeshAccel> mesh = build_mesh_accel(in);
    mesh->shading.indices = spec.indices;
    mesh->shading.texcoords = spec.texcoords;
    mesh->shading.normals = spec.normals;
    meshes.push_back(mesh);
    InstanceInput ii{};
    const float id[12] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0};
    for (int i = 0; i < 12; ++i) ii.world_from_object[i] = id[i];
    if (translate) ii.world_from_object[3] = translate[0], ii.world_from_object[7] = translate[1],
                   ii.world_from_object[11] = translate[2];
    ii.mesh = mesh;
    ii.instance_id = uint32_t(inputs.size());
    ii.geometry_id = uint32_t(inputs.size());
    ii.transparent = transparent;
    inputs.push_back(ii);
    rs.instance_material.push_back(material);
  }

  void commit() {
    accel = build_scene_accel(inputs.data(), inputs.size(), false);
    rs.accel = accel.get();
    if (rs.materials.empty()) rs.materials.push_back(default_material());
    finalize_render_scene(rs);
  }
};

inline MaterialParams lambert(float rho) {
  MaterialParams m;
  m.diffuse[0] = m.diffuse[1] = m.diffuse[2] = rho;
  return m;
}

// A size x size linear RGBA texture of squares `square` texels wide, alternating dark
// and light (alpha 1), mip-mapped.
inline std::shared_ptr<TextureResource> checker_texture(int size, int square, float dark, float light) {
  std::vector<float> texels(std::size_t(size) * std::size_t(size) * 4);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      for (int c = 0; c < 4; ++c)
        texels[(std::size_t(y) * std::size_t(size) + std::size_t(x)) * 4 + std::size_t(c)] =
            c == 3 ? 1.0f : (((x / square + y / square) & 1) ? light : dark);
  auto tex = std::make_shared<TextureResource>();
  tex->pyramid = std::make_shared<const MipPyramid>(MipPyramid::build_linear(size, size, texels.data()));
  return tex;
}

inline CameraParams camera_looking_down(float height, float fov = 40.0f) {
  CameraParams c;
  c.position[0] = 0, c.position[1] = 0, c.position[2] = height;
  c.look_at[0] = 0, c.look_at[1] = 0, c.look_at[2] = 0;
  c.up[0] = 0, c.up[1] = 1, c.up[2] = 0;
  c.vertical_fov_degrees = fov;
  return c;
}

// World point where the camera ray through pixel centre (x, y) meets the plane z = 0.
inline void pixel_on_plane(const CameraParams& cam, int width, int height, int x, int y, float p[3]) {
  const float th = std::tan(0.5f * cam.vertical_fov_degrees * 3.14159265358979f / 180.0f);
  const float tw = th * float(width) / float(height);
  const float nx = (2.0f * (float(x) + 0.5f) / float(width) - 1.0f) * tw;
  const float ny = (1.0f - 2.0f * (float(y) + 0.5f) / float(height)) * th;
  // Looking down -z with up +y: right = forward x up = (0,0,-1) x (0,1,0) = (1, 0, 0).
  const float d[3] = {nx, ny, -1.0f};
  const float t = cam.position[2] / -d[2];
  p[0] = cam.position[0] + t * d[0];
  p[1] = cam.position[1] + t * d[1];
  p[2] = 0.0f;
}

}  // namespace coray_test
