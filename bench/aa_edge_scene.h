// The synthetic edge scene of the anti-aliasing benches (aa_bench, visibility_bench):
// coray scene JSON for a width x height image.
#pragma once
#include <cmath>
#include <cstdio>
#include <string>

namespace coray_bench {

// The synthetic edge scene: a camera looking down at z = 0; half-planes and wires 0.1
// pixel wide (at 512 px) at several angles, a sphere under a light; ambient lit, so
// the edges are black/white steps and the sphere's terminator and shadow are smooth.
inline std::string edge_scene_json(int width, int height) {
  const double pixel = 2.0 * 2.0 * std::tan(20.0 * 3.14159265358979 / 180.0) / height;
  std::string s = R"({"format": "coray-scene", "version": 1,
  "camera": {"position": [0, 0, 2], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
  "render": {"width": )" + std::to_string(width) + R"(, "height": )" + std::to_string(height) +
                  R"(, "ambient": [1, 1, 1], "background": [0, 0, 0]},
  "materials": [{"name": "white", "diffuse": 1.0}, {"name": "grey", "diffuse": 0.5, "specular": 0.3, "exponent": 40}],
  "meshes": [)";
  int strips = 0;
  auto strip = [&](double cx, double cy, double degrees, double w, double len) {
    const double a = degrees * 3.14159265358979 / 180.0, t[2] = {std::cos(a), std::sin(a)},
                 n[2] = {-std::sin(a), std::cos(a)};
    const double p[4][2] = {{cx - len * t[0], cy - len * t[1]},
                            {cx + len * t[0], cy + len * t[1]},
                            {cx + len * t[0] + w * n[0], cy + len * t[1] + w * n[1]},
                            {cx - len * t[0] + w * n[0], cy - len * t[1] + w * n[1]}};
    char buf[600];
    std::snprintf(buf, sizeof buf,
                  R"({"name": "strip%d", "material": "white", "inline": {"positions": [%.6f, %.6f, 0, %.6f, %.6f, 0, %.6f, %.6f, 0, %.6f, %.6f, 0], "indices": [0, 1, 2, 0, 2, 3]}},)",
                  strips++, p[0][0], p[0][1], p[1][0], p[1][1], p[2][0], p[2][1], p[3][0], p[3][1]);
    s += buf;
  };
  // A wedge between two half-plane edges (the region left of each), wires in the rest.
  strip(-0.2, -0.05, 17.0, 3.0, 3.0);
  strip(0.35, 0.2, 71.0, 0.3, 0.25);
  for (int i = 0; i < 5; ++i) strip(-0.55 + 0.1 * i, -0.45, 8.0 + 19.0 * i, 0.1 * pixel, 0.25);
  s += R"({"name": "ball", "material": "grey", "sphere": {"center": [0.3, -0.35, 0.12], "radius": 0.12}}],
  "lights": [{"type": "omni", "position": [1, 1, 2], "intensity": 6}]})";
  return s;
}

}  // namespace coray_bench
