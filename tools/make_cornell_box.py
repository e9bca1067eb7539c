#!/usr/bin/env python3
"""Writes scenes/cornell.json: the Cornell box from the Cornell Program of Computer
Graphics' published measurements (millimetres, converted to metres), each quad turned
to face the box's inside (the walls) or away from its block (the blocks), with the
ceiling panel as a rectangle light. Run from anywhere; it writes
next to itself at ../scenes/cornell.json."""
import json
import os
S = 0.001  # the Cornell data are in millimetres
def P(*v): return [round(x * S, 4) for x in v]
walls = {
 "floor":     ("white", [(552.8,0,0),(0,0,0),(0,0,559.2),(549.6,0,559.2)]),
 "ceiling":   ("white", [(556,548.8,0),(556,548.8,559.2),(0,548.8,559.2),(0,548.8,0)]),
 "back_wall": ("white", [(549.6,0,559.2),(0,0,559.2),(0,548.8,559.2),(556,548.8,559.2)]),
 "green_wall":("green", [(0,0,559.2),(0,0,0),(0,548.8,0),(0,548.8,559.2)]),
 "red_wall":  ("red",   [(552.8,0,0),(549.6,0,559.2),(556,548.8,559.2),(556,548.8,0)]),
}
short = [[(130,165,65),(82,165,225),(240,165,272),(290,165,114)],
 [(290,0,114),(290,165,114),(240,165,272),(240,0,272)],
 [(130,0,65),(130,165,65),(290,165,114),(290,0,114)],
 [(82,0,225),(82,165,225),(130,165,65),(130,0,65)],
 [(240,0,272),(240,165,272),(82,165,225),(82,0,225)]]
tall = [[(423,330,247),(265,330,296),(314,330,456),(472,330,406)],
 [(423,0,247),(423,330,247),(472,330,406),(472,0,406)],
 [(472,0,406),(472,330,406),(314,330,456),(314,0,456)],
 [(314,0,456),(314,330,456),(265,330,296),(265,0,296)],
 [(265,0,296),(265,330,296),(423,330,247),(423,0,247)]]
def sub(a,b): return [a[i]-b[i] for i in range(3)]
def cross(a,b): return [a[1]*b[2]-a[2]*b[1], a[2]*b[0]-a[0]*b[2], a[0]*b[1]-a[1]*b[0]]
def dot(a,b): return sum(a[i]*b[i] for i in range(3))
def oriented(c, toward):
    n = cross(sub(c[2], c[0]), sub(c[3], c[1]))
    centre = [sum(p[i] for p in c)/4 for i in range(3)]
    return c if dot(n, sub(toward(centre), centre)) > 0 else list(reversed(c))
inside = lambda centre: (278, 274, 280)
meshes = []
for name, (mat, c) in walls.items():
    c = oriented(c, inside)
    meshes.append({"name": name, "material": mat, "quad": {"corners": [P(*p) for p in c]}})
for bname, faces in (("short_block", short), ("tall_block", tall)):
    allp = [p for f in faces for p in f]
    bc = [sum(p[i] for p in allp)/len(allp) for i in range(3)]
    for k, f in enumerate(faces):
        away = lambda centre, bc=bc: [2*centre[i]-bc[i] for i in range(3)]
        f = oriented(f, away)
        meshes.append({"name": "%s_%d" % (bname, k), "material": "white", "quad": {"corners": [P(*p) for p in f]}})
# The light: 130 mm x 105 mm just below the ceiling, facing down.
L = 20000.0                     # cd/m^2 (luminance of the white of the colour below)
col = [1.0, 0.706, 0.235]       # the classic (17, 12, 4), normalized
lum = 0.2126*col[0] + 0.7152*col[1] + 0.0722*col[2]
col = [round(x/lum, 4) for x in col]  # luminance 1
area = 0.130 * 0.105
lc = [(343,548.7,227),(343,548.7,332),(213,548.7,332),(213,548.7,227)]
lc = oriented(lc, lambda centre: (centre[0], 0, centre[2]))
# No emissive quad for the panel: one coplanar with the light would stand in the way of
# the peers' shadow rays (POV-Ray's and Cycles' references came out 2-4x darker than
# coray's with one); the light itself is not seen by camera rays.
scene = {
 "format": "coray-scene", "version": 1,
 "_comment": "The Cornell box (the classic data from the Cornell Program of Computer Graphics, in metres): "
             "white, red and green Lambertian walls, two white blocks, a 130 mm x 105 mm ceiling panel light of "
             "20000 cd/m^2 (the light, not seen by camera rays). Direct light only (no ambient): the ceiling is lit by nothing. Metres, candela, cd/m^2.",
 "camera": {"type": "pinhole", "position": [0.278, 0.273, -0.8], "look_at": [0.278, 0.273, 0.0], "up": [0, 1, 0], "fov": 39.3},
 "render": {"width": 1024, "height": 768, "spp": 1, "max_depth": 1, "seed": 1, "background": [0, 0, 0],
            "ambient": [0, 0, 0], "tonemap": {"operator": "reinhard", "key": 0.18, "white": 0, "encoding": "srgb"}},
 "materials": [
   {"name": "white", "type": "phong", "diffuse": [0.73, 0.73, 0.73]},
   {"name": "red", "type": "phong", "diffuse": [0.63, 0.065, 0.05]},
   {"name": "green", "type": "phong", "diffuse": [0.14, 0.45, 0.091]}],
 "meshes": meshes,
 "lights": [{"name": "ceiling panel", "type": "rectangle",
             "position": P(213, 548.7, 227), "edge_u": P(130, 0, 0), "edge_v": P(0, 0, 105),
             "color": col, "intensity": round(L*area, 2), "samples": 16}],
}
# The rectangle faces edge_u x edge_v = +x * +z = -y: down. Good.
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scenes", "cornell.json")
with open(out, "w") as f:
    json.dump(scene, f, indent=1)
    f.write("\n")
