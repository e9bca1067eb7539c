"""The synthetic edge scene of aa_bench (edge_scene_json, bench/aa_edge_scene.h), as a
coray scene file: two half-plane edges, five wires 0.1 pixel wide at 8-84 degrees and a
lit sphere, white on black, ambient lit. The wire width depends on the image height, so
the file is written for the size the bench renders. Keep it in step with the C++ one
(peer_bench's coray errors then equal aa_bench's).
"""
import json
import math


def _strip(index, cx, cy, degrees, width, length):
    a = math.radians(degrees)
    t = (math.cos(a), math.sin(a))
    n = (-math.sin(a), math.cos(a))
    corners = [(cx - length * t[0], cy - length * t[1]),
               (cx + length * t[0], cy + length * t[1]),
               (cx + length * t[0] + width * n[0], cy + length * t[1] + width * n[1]),
               (cx - length * t[0] + width * n[0], cy - length * t[1] + width * n[1])]
    positions = [v for x, y in corners for v in (round(x, 6), round(y, 6), 0.0)]
    return {"name": "strip%d" % index, "material": "white",
            "inline": {"positions": positions, "indices": [0, 1, 2, 0, 2, 3]}}


def edge_scene(width, height):
    """The scene as a dict (json.dump it to a .json file)."""
    pixel = 2.0 * 2.0 * math.tan(math.radians(20.0)) / height
    meshes = [_strip(0, -0.2, -0.05, 17.0, 3.0, 3.0), _strip(1, 0.35, 0.2, 71.0, 0.3, 0.25)]
    for i in range(5):
        meshes.append(_strip(2 + i, -0.55 + 0.1 * i, -0.45, 8.0 + 19.0 * i, 0.1 * pixel, 0.25))
    meshes.append({"name": "ball", "material": "grey", "sphere": {"center": [0.3, -0.35, 0.12], "radius": 0.12}})
    return {
        "format": "coray-scene", "version": 1,
        "camera": {"position": [0, 0, 2], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40},
        "render": {"width": width, "height": height, "ambient": [1, 1, 1], "background": [0, 0, 0]},
        "materials": [{"name": "white", "diffuse": 1.0},
                      {"name": "grey", "diffuse": 0.5, "specular": 0.3, "exponent": 40}],
        "meshes": meshes,
        "lights": [{"type": "omni", "position": [1, 1, 2], "intensity": 6}],
    }


def write_edge_scene(path, width, height):
    with open(path, "w") as f:
        json.dump(edge_scene(width, height), f)
    return path
