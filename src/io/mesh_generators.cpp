#include "io/mesh_generators.h"

#include <cmath>
#include <numbers>

#include "math/vec3.h"

namespace coray {
namespace {

Vec3f generator_vec(const float v[3]) { return {v[0], v[1], v[2]}; }

void push_vec3(std::vector<float>& out, Vec3f v) { out.insert(out.end(), {v.x, v.y, v.z}); }

// Appends b's vertices and triangles to a (same attributes in both).
void append_mesh(MeshData& a, const MeshData& b) {
  const uint32_t base = uint32_t(a.positions.size() / 3);
  a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
  a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
  a.texcoords.insert(a.texcoords.end(), b.texcoords.begin(), b.texcoords.end());
  for (uint32_t i : b.indices) a.indices.push_back(base + i);
}

}  // namespace

MeshData make_sphere(const float center[3], float radius, int segments, int rings) {
  MeshData mesh;
  const Vec3f c = generator_vec(center);
  const std::size_t vertex_count = std::size_t(segments + 1) * std::size_t(rings + 1);
  mesh.positions.reserve(vertex_count * 3);
  mesh.normals.reserve(vertex_count * 3);
  mesh.texcoords.reserve(vertex_count * 2);
  for (int r = 0; r <= rings; ++r) {
    const double theta = std::numbers::pi * r / rings;
    for (int s = 0; s <= segments; ++s) {
      const double phi = 2.0 * std::numbers::pi * s / segments;
      // Exact poles and seam: sin(pi) is not 0 in floating point.
      const double sin_theta = (r == 0 || r == rings) ? 0.0 : std::sin(theta);
      const double cos_theta = r == 0 ? 1.0 : r == rings ? -1.0 : std::cos(theta);
      const double cos_phi = (s == 0 || s == segments) ? 1.0 : std::cos(phi);
      const double sin_phi = (s == 0 || s == segments) ? 0.0 : std::sin(phi);
      const Vec3f n{float(sin_theta * cos_phi), float(cos_theta), float(-sin_theta * sin_phi)};
      push_vec3(mesh.positions, c + n * radius);
      push_vec3(mesh.normals, n);
      mesh.texcoords.insert(mesh.texcoords.end(), {float(s) / float(segments), float(r) / float(rings)});
    }
  }
  const auto at = [segments](int r, int s) { return uint32_t(r * (segments + 1) + s); };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const uint32_t a = at(r, s), b = at(r + 1, s), c2 = at(r + 1, s + 1), d = at(r, s + 1);
      // Row 0 is the +y pole (a = d there), the last row the -y pole (b = c2).
      if (r != rings - 1) mesh.indices.insert(mesh.indices.end(), {a, b, c2});
      if (r != 0) mesh.indices.insert(mesh.indices.end(), {a, c2, d});
    }
  }
  return mesh;
}

MeshData make_box(const float lo[3], const float hi[3]) {
  MeshData box;
  const float uv_repeat[2] = {1.0f, 1.0f};
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      float center[3], normal[3] = {0, 0, 0}, u_axis[3] = {0, 0, 0}, corners[4][3];
      for (int i = 0; i < 3; ++i) center[i] = float(0.5 * (double(lo[i]) + double(hi[i])));  // no overflow near 3e38
      center[axis] = side ? hi[axis] : lo[axis];
      normal[axis] = side ? 1.0f : -1.0f;
      // A unit quad gives the face's orientation (its in-plane axes are world axes for an
      // axis normal); each corner then moves to the box's extent on those axes.
      quad_corners(center, uv_repeat, normal, u_axis, corners);
      for (auto& corner : corners)
        for (int i = 0; i < 3; ++i)
          if (i != axis) corner[i] = corner[i] < center[i] ? lo[i] : hi[i];
      MeshData face = make_quad(corners, uv_repeat);
      // The face's normal is the axis: exact, whatever the box's magnitude.
      for (std::size_t v = 0; v < face.normals.size(); v += 3)
        for (int i = 0; i < 3; ++i) face.normals[v + i] = normal[i];
      append_mesh(box, std::move(face));
    }
  }
  return box;
}

MeshData make_quad(const float corners[4][3], const float uv_repeat[2]) {
  MeshData mesh;
  const Vec3f p0 = generator_vec(corners[0]), p1 = generator_vec(corners[1]), p2 = generator_vec(corners[2]), p3 = generator_vec(corners[3]);
  // The diagonals' cross product in double: float would overflow for corners beyond
  // about 1e19 and give a NaN normal.
  double d[2][3], c[3];
  for (int i = 0; i < 3; ++i) {
    d[0][i] = double(corners[2][i]) - double(corners[0][i]);
    d[1][i] = double(corners[3][i]) - double(corners[1][i]);
  }
  for (int i = 0; i < 3; ++i) c[i] = d[0][(i + 1) % 3] * d[1][(i + 2) % 3] - d[0][(i + 2) % 3] * d[1][(i + 1) % 3];
  const double length = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  const Vec3f n(float(c[0] / length), float(c[1] / length), float(c[2] / length));
  for (const Vec3f& p : {p0, p1, p2, p3}) {
    push_vec3(mesh.positions, p);
    push_vec3(mesh.normals, n);
  }
  const float ru = uv_repeat[0], rv = uv_repeat[1];
  mesh.texcoords = {0.0f, rv, ru, rv, ru, 0.0f, 0.0f, 0.0f};
  mesh.indices = {0, 1, 2, 0, 2, 3};
  return mesh;
}

bool quad_corners(const float center[3], const float size[2], const float normal[3], const float u_axis[3],
                  float corners[4][3]) {
  const Vec3f given_n = generator_vec(normal), given_u = generator_vec(u_axis);
  if (!(length(given_n) > 0.0f) || !is_finite(given_n) || !is_finite(given_u)) return false;
  const Vec3f n = normalize(given_n);
  Vec3f u;
  if (given_u == Vec3f{0, 0, 0}) {
    const Vec3f helper = std::fabs(n.y) > 0.99f ? Vec3f{0, 0, -1} : Vec3f{0, 1, 0};
    u = cross(helper, n);
  } else {
    u = given_u - n * dot(n, given_u);  // projected into the plane
  }
  if (!(length(u) > 1e-6f * std::fmax(1.0f, length(given_u)))) return false;
  u = normalize(u);
  const Vec3f w = cross(n, u);  // the image's "up" within the plane
  const Vec3f c = generator_vec(center), half_u = u * (0.5f * size[0]), half_w = w * (0.5f * size[1]);
  const Vec3f p[4] = {c - half_u - half_w, c + half_u - half_w, c + half_u + half_w, c - half_u + half_w};
  for (int k = 0; k < 4; ++k) {
    corners[k][0] = p[k].x;
    corners[k][1] = p[k].y;
    corners[k][2] = p[k].z;
  }
  return true;
}

}  // namespace coray
