#!/usr/bin/env python3
"""Writes tests/conformance/cases/*.json.

Expected hits come from an independent double-precision brute-force intersector
(Moller-Trumbore over every world-space triangle), not from coray; expected pixels of
the render cases from the photometric formulas of coray.h evaluated in double
precision along the camera's pixel rays. Error cases are written out by hand. Rerun after changing a case: python3 generate_cases.py
"""
import json
import math
import os
import random

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "cases")
INVALID = 0xFFFFFFFF


def box(lo, hi):
    v = [[hi if i & 1 else lo, hi if i & 2 else lo, hi if i & 4 else lo] for i in range(8)]
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    idx = []
    for a, b, c, d in faces:
        idx += [[a, b, c], [a, c, d]]
    return v, idx


def icosphere(subdivisions):
    t = (1 + 5 ** 0.5) / 2
    v = [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
         [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]]
    f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
         [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
         [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
    for _ in range(subdivisions):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                cache[key] = len(v)
                v.append([(v[a][k] + v[b][k]) / 2 for k in range(3)])
            return cache[key]

        nf = []
        for a, b, c in f:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nf += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        f = nf
    out = []
    for p in v:
        n = math.sqrt(sum(x * x for x in p))
        # Round to float32-representable values so every runner sees the same mesh.
        out.append([float(f"{x / n:.6f}") for x in p])
    return out, f


def apply(m, p):
    return [m[r * 4] * p[0] + m[r * 4 + 1] * p[1] + m[r * 4 + 2] * p[2] + m[r * 4 + 3] for r in range(3)]


def sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(a[i] * b[i] for i in range(3))


def brute_force(instances, ray, transparent_ok=False):
    """instances: list of (instance_id, geometry_id, vertices, indices, transform, transparent).
    Returns the list of all hits sorted by t: (t, u, v, Ng, gid, pid, iid, transparent)."""
    org, d = ray["org"], ray["dir"]
    tnear, tfar = ray.get("tnear", 0.0), ray.get("tfar", math.inf)
    hits = []
    for iid, gid, verts, idx, m, transparent in instances:
        wv = [apply(m, p) for p in verts]
        for pid, (a, b, c) in enumerate(idx):
            p0, p1, p2 = wv[a], wv[b], wv[c]
            e1, e2 = sub(p1, p0), sub(p2, p0)
            pv = cross(d, e2)
            det = dot(e1, pv)
            if abs(det) < 1e-300:
                continue
            tv = sub(org, p0)
            u = dot(tv, pv) / det
            qv = cross(tv, e1)
            v = dot(d, qv) / det
            t = dot(e2, qv) / det
            if u < 0 or v < 0 or u + v > 1 or t < tnear or t > tfar:
                continue
            hits.append((t, u, v, cross(e1, e2), gid, pid, iid, transparent))
    hits.sort(key=lambda h: h[0])
    return hits


def hit_expect(h, with_uv=True):
    if h is None:
        return {"miss": True}
    t, u, v, ng, gid, pid, iid, _ = h
    e = {"t": t, "t_tol": 1e-5, "geometry_id": gid, "primitive_id": pid, "instance_id": iid}
    if with_uv:
        e.update({"u": u, "v": v, "uv_tol": 1e-4})
    n = math.sqrt(dot(ng, ng))
    e["Ng_dir"] = [x / n for x in ng]
    return e


def safe_first(hits, margin=1e-4):
    """The first hit, or None for a miss; rejects rays whose answer is a near tie
    (two different triangles within margin of each other, or a hit near a triangle
    edge) so that the expectation holds for any correct float32 intersector."""
    if not hits:
        return None, True
    t, u, v = hits[0][0], hits[0][1], hits[0][2]
    if min(u, v, 1 - u - v) < margin:
        return None, False
    if len(hits) > 1 and abs(hits[1][0] - t) < margin * max(1.0, t) and hits[1][5] != hits[0][5]:
        return None, False
    return hits[0], True


def ray_json(org, d, tnear=0.0, tfar=math.inf):
    keep = lambda x: x if isinstance(x, str) else float(x)
    r = {"org": [keep(x) for x in org], "dir": [keep(x) for x in d], "tnear": tnear}
    r["tfar"] = "inf" if tfar == math.inf else tfar
    return r


def ray_native(r):
    return {"org": r["org"], "dir": r["dir"], "tnear": r["tnear"],
            "tfar": math.inf if r["tfar"] == "inf" else r["tfar"]}


def f32(x):
    import struct
    return struct.unpack("f", struct.pack("f", x))[0]


def scene_steps(geoms, insts, scene_flags=()):
    """geoms: list of (name, verts, idx, flags); insts: list of (name, geom_name, transform)."""
    steps = [{"op": "device_create", "config": "", "as": "d"}]
    for name, verts, idx, flags in geoms:
        steps += [
            {"op": "geometry_create", "device": "d", "as": name},
            {"op": "geometry_set_vertices", "geometry": name, "vertices": verts},
            {"op": "geometry_set_indices", "geometry": name, "indices": idx},
        ]
        if flags:
            steps.append({"op": "geometry_set_flags", "geometry": name, "flags": list(flags)})
        steps.append({"op": "geometry_commit", "geometry": name})
    steps.append({"op": "scene_create", "device": "d", "as": "s"})
    if scene_flags:
        steps.append({"op": "scene_set_flags", "scene": "s", "flags": list(scene_flags)})
    for k, (name, gname, m) in enumerate(insts):
        steps.append({"op": "instance_create", "device": "d", "geometry": gname, "as": name})
        if m is not None:
            steps.append({"op": "instance_set_transform", "instance": name, "transform": m})
        steps.append({"op": "scene_attach_instance", "scene": "s", "instance": name, "expect_id": k})
    steps.append({"op": "scene_commit", "scene": "s"})
    return steps


IDENTITY = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]


def world(geoms, insts):
    g = {name: (k, verts, idx, "transparent" in flags) for k, (name, verts, idx, flags) in enumerate(geoms)}
    out = []
    for iid, (name, gname, m) in enumerate(insts):
        gid, verts, idx, transparent = g[gname]
        out.append((iid, gid, verts, idx, m if m is not None else IDENTITY, transparent))
    return out


def random_rays(rng, n, scene_world, center, radius, keep_misses=0.3):
    rays, expects = [], []
    while len(rays) < n:
        # From a sphere around the scene toward a jittered point near the centre.
        a, b = rng.uniform(0, 2 * math.pi), math.acos(rng.uniform(-1, 1))
        org = [f32(center[0] + 2.5 * radius * math.sin(b) * math.cos(a)),
               f32(center[1] + 2.5 * radius * math.sin(b) * math.sin(a)),
               f32(center[2] + 2.5 * radius * math.cos(b))]
        target = [center[k] + rng.uniform(-radius, radius) for k in range(3)]
        d = [f32(x) for x in sub(target, org)]
        r = ray_json(org, d)
        h, ok = safe_first(brute_force(scene_world, ray_native(r)))
        if not ok or (h is None and rng.random() > keep_misses):
            continue
        rays.append(r)
        expects.append(hit_expect(h))
    return rays, expects


def write(case):
    path = os.path.join(OUT, case["name"] + ".json")
    with open(path, "w") as f:
        json.dump(case, f, indent=1)
        f.write("\n")


def case_box_queries(rng):
    bv, bi = box(-1.0, 1.0)
    geoms = [("box", bv, bi, ())]
    insts = [("i0", "box", None)]
    steps = scene_steps(geoms, insts)
    w = world(geoms, insts)
    named = [((0, 0, -5), (0, 0, 1)), ((-0.5, 0.25, -5), (0, 0, 1)), ((0.5, -0.25, -5), (0, 0, 1)),
             ((5, 0.3, 0.2), (-1, 0, 0)), ((0.3, 5, 0.1), (0, -2, 0)), ((3, 3, 3), (-1, -1, -1.1)),
             ((0, 0, 0), (0.2, 0.3, 1))]
    for org, d in named:
        r = ray_json(org, d)
        h, ok = safe_first(brute_force(w, ray_native(r)))
        if ok:
            steps.append({"op": "intersect1", "scene": "s", "ray": r, "expect_hit": hit_expect(h)})
    steps.append({"op": "intersect1", "scene": "s", "ray": ray_json((0, 3, -5), (0, 0, 1)),
                  "expect_hit": {"miss": True}})
    steps.append({"op": "occluded1", "scene": "s", "ray": ray_json((0, 0, -5), (0, 0, 1)), "expect_occluded": True})
    steps.append({"op": "occluded1", "scene": "s", "ray": ray_json((0, 0, -5), (0, 0, 1), 0.0, 3.9),
                  "expect_occluded": False})
    steps.append({"op": "intersect1", "scene": "s", "ray": ray_json((0.2, 0.1, -5), (0, 0, 1), 0.0, 3.5),
                  "expect_hit": {"miss": True}})
    for width in (4, 8, 16):
        rays, exp = random_rays(rng, width, w, (0, 0, 0), 1.3)
        valid = [k % 5 != 3 for k in range(width)]
        steps.append({"op": "intersect_packet", "scene": "s", "width": width, "rays": rays, "valid": valid,
                      "expect_hits": [e if v else None for e, v in zip(exp, valid)]})
        steps.append({"op": "occluded_packet", "scene": "s", "width": width, "rays": rays, "valid": valid,
                      "expect_occluded": [(not e.get("miss", False)) if v else None for e, v in zip(exp, valid)]})
    rays, exp = random_rays(rng, 64, w, (0, 0, 0), 1.3)
    steps.append({"op": "intersect_stream", "scene": "s", "rays": rays, "expect_hits": exp, "record": "stream64"})
    steps.append({"op": "occluded_stream", "scene": "s", "rays": rays,
                  "expect_occluded": [not e.get("miss", False) for e in exp]})
    write({"name": "box_queries", "description": "First hit, occlusion, packets of 4/8/16 with inactive lanes "
           "and a stream on a unit box; expected hits from a double-precision brute-force intersector.",
           "steps": steps})


def case_instances(rng):
    sv, si = icosphere(2)
    bv, bi = box(-0.5, 0.5)
    c, s = math.cos(0.7), math.sin(0.7)
    rot = [c, -s, 0, 2.5, s, c, 0, 0, 0, 0, 1, 0]                     # rotation about z + move
    scale = [2.0, 0, 0, -2.5, 0, 0.5, 0, 0.5, 0, 0, 1.5, 0]            # non-uniform scale
    mirror = [-1, 0, 0, 0, 0, 1, 0, 2.5, 0, 0, 1, 0.5]                # negative determinant
    shear = [1, 0.4, 0, 0, 0, 1, 0, -2.5, 0.2, 0, 1, 0]
    geoms = [("sphere", sv, si, ()), ("cube", bv, bi, ())]
    insts = [("a", "sphere", rot), ("b", "sphere", scale), ("c", "cube", mirror), ("e", "cube", shear),
             ("f", "sphere", None)]
    steps = scene_steps(geoms, insts)
    w = world(geoms, insts)
    rays, exp = random_rays(rng, 48, w, (0, 0, 0), 3.5)
    for r, e in zip(rays[:24], exp[:24]):
        steps.append({"op": "intersect1", "scene": "s", "ray": r, "expect_hit": e})
    steps.append({"op": "intersect_stream", "scene": "s", "rays": rays, "expect_hits": exp, "record": "stream48"})
    rays16, exp16 = random_rays(rng, 16, w, (0, 0, 0), 3.5)
    steps.append({"op": "intersect_packet", "scene": "s", "width": 16, "rays": rays16, "valid": [True] * 16,
                  "expect_hits": exp16})
    steps.append({"op": "scene_info", "scene": "s",
                  "expect": {"instance_count": 5, "triangle_count": 3 * len(si) + 2 * len(bi), "committed": 1}})
    write({"name": "instance_transforms", "description": "Instances with rotation, non-uniform scale, "
           "mirroring (negative determinant) and shear; Ng is the world cross product of the edges.",
           "steps": steps})


def case_transparency():
    bv, bi = box(-1.0, 1.0)
    geoms = [("glass", bv, bi, ("transparent",)), ("wall", bv, bi, ())]
    insts = [("front", "glass", None), ("back", "wall", [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 5]),
             ("hidden", "glass", [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 10])]
    steps = scene_steps(geoms, insts, scene_flags=("robust",))
    w = world(geoms, insts)
    for org, d in [((0.3, 0.1, -5), (0, 0, 1)), ((-0.4, 0.2, -6), (0.01, 0.02, 1))]:
        r = ray_json(org, d)
        hits = brute_force(w, ray_native(r))
        listed = []
        for h in hits:
            listed.append(h)
            if not h[7]:
                break
        steps.append({"op": "intersect_all1", "scene": "s", "ray": r, "capacity": 8, "expect_count": len(listed),
                      "expect_hits": [hit_expect(h, with_uv=False) for h in listed]})
        steps.append({"op": "intersect_all1", "scene": "s", "ray": r, "capacity": 1, "expect_count": len(listed),
                      "expect_hits": [hit_expect(listed[0], with_uv=False)]})
        # First hit still reports the transparent surface.
        steps.append({"op": "intersect1", "scene": "s", "ray": r, "expect_hit": hit_expect(hits[0], with_uv=False)})
    # Through the diagonal edge shared by two triangles of a face: reported once.
    r = ray_json((0.25, 0.25, -5), (0, 0, 1))
    steps.append({"op": "intersect_all1", "scene": "s", "ray": r, "capacity": 8, "expect_count": 3,
                  "expect_hits": [{"t": 4.0, "instance_id": 0}, {"t": 6.0, "instance_id": 0},
                                  {"t": 9.0, "instance_id": 1}]})
    steps.append({"op": "intersect_all1", "scene": "s", "ray": ray_json((0, 3, -5), (0, 0, 1)), "capacity": 4,
                  "expect_count": 0, "expect_hits": []})
    write({"name": "transparency_all_hits", "description": "All hits in front of the first opaque surface, "
           "in t order, with a shared-edge hit reported once and the capacity honoured.", "steps": steps})


def case_special_rays():
    bv, bi = box(-1.0, 1.0)
    steps = scene_steps([("box", bv, bi, ())], [("i", "box", None)], scene_flags=("robust",))
    miss = {"miss": True}
    special = [
        (ray_json((0, 0, -5), ("nan", 0, 1)), miss),
        ({"org": ["nan", 0, -5], "dir": [0, 0, 1], "tnear": 0, "tfar": "inf"}, miss),
        (ray_json((0, 0, -5), (0, 0, 0)), miss),
        (ray_json((0.5, 0.25, -5), (0, 0, 1), 5.0, 4.0), miss),
        (ray_json((0.5, 0.25, -5), (0, 0, 1), 0.0, 0.0), miss),
        ({"org": [0.5, -0.25, -5], "dir": ["-0", "-0", 1], "tnear": 0, "tfar": "inf"},
         {"t": 4.0, "primitive_id": 1, "instance_id": 0, "geometry_id": 0}),
        (ray_json((-0.5, 0.25, 5), (0, 0, -1)), {"t": 4.0, "instance_id": 0}),
        (ray_json((5, 0.5, 0.5), (-1, 0, 0)), {"t": 4.0, "instance_id": 0}),
        (ray_json((0.5, 0.5, 0.5), (0, 1, 0)), {"t": 0.5, "instance_id": 0}),  # from inside
    ]
    for r, e in special:
        steps.append({"op": "intersect1", "scene": "s", "ray": r, "expect_hit": e})
    steps.append({"op": "occluded1", "scene": "s", "ray": ray_json((0, 0, -5), ("nan", 0, 1)),
                  "expect_occluded": False})
    # A negative tnear misses in every query (coray.h, CorayRay); -0 counts as 0.
    hit = {"t": 4.0, "instance_id": 0}
    tnears = [(-1.0, miss), ("-0", hit), (-1e-30, miss), ("-inf", miss), (0.0, hit), (-4.0, miss), (1.0, hit),
              (-1e-40, miss)]
    rays = [ray_json((-0.5 + 0.1 * k, 0.25, -5), (0, 0, 1), tnear) for k, (tnear, _) in enumerate(tnears)]
    expects = [e for _, e in tnears]
    for r, e in zip(rays[:2], expects[:2]):
        steps.append({"op": "intersect1", "scene": "s", "ray": r, "expect_hit": e})
        steps.append({"op": "occluded1", "scene": "s", "ray": r, "expect_occluded": e is hit})
        steps.append({"op": "intersect_all1", "scene": "s", "ray": r, "capacity": 4,
                      "expect_count": 0 if e is miss else 1, "expect_hits": [] if e is miss else [e]})
    for width in (4, 8):
        steps.append({"op": "intersect_packet", "scene": "s", "width": width, "rays": rays[:width],
                      "valid": [True] * width, "expect_hits": expects[:width]})
        steps.append({"op": "occluded_packet", "scene": "s", "width": width, "rays": rays[:width],
                      "valid": [True] * width, "expect_occluded": [e is hit for e in expects[:width]]})
    steps.append({"op": "intersect_packet", "scene": "s", "width": 16, "rays": rays + rays,
                  "valid": [True] * 16, "expect_hits": expects + expects})
    steps.append({"op": "intersect_stream", "scene": "s", "rays": rays, "expect_hits": expects})
    steps.append({"op": "occluded_stream", "scene": "s", "rays": rays, "expect_occluded": [e is hit for e in expects]})
    write({"name": "special_rays", "description": "NaN, zero direction, tnear > tfar, tfar = 0 and -0 "
           "components; axis-aligned rays and a ray from inside (robust scene); a negative tnear misses in "
           "every query (single, packets, streams, all hits), tnear = -0 counts as 0.", "steps": steps})


# ---- Ray origins (coray_offset_ray_origins) --------------------------------------------
# Waechter and Binder's offset_ray written out in float32 arithmetic (every operation
# rounded to float32, as the C code does it), so that the expectations are bit-exact.

def f32_bits(x):
    import struct
    return struct.unpack("<I", struct.pack("<f", x))[0]


def f32_from_bits(b):
    import struct
    return struct.unpack("<f", struct.pack("<I", b & 0xFFFFFFFF))[0]


def scaled_to_unit_range(v):
    """v times the power of two that puts its largest |component| in [1, 2)."""
    e = math.frexp(max(abs(x) for x in v))[1] - 1
    return [f32(math.ldexp(x, -e)) for x in v]


def unit_f32(v):
    s = scaled_to_unit_range(v)
    length = f32(math.sqrt(f32(f32(f32(s[0] * s[0]) + f32(s[1] * s[1])) + f32(s[2] * s[2]))))
    return [f32(x / length) for x in s]


def offset_axis(p, n):
    if abs(p) < 1.0 / 32.0:
        return f32(p + f32(n / 65536.0))
    of = int(f32(256.0 * n))  # truncation toward zero
    bits = f32_bits(p)
    return f32_from_bits(bits - of if p < 0 else bits + of)


def offset_ray_origin(p, ng, d):
    p, ng, d = [f32(x) for x in p], [f32(x) for x in ng], [f32(x) for x in d]
    n = unit_f32(ng)
    s = scaled_to_unit_range(d)
    nd = f32(n[0] * s[0] + f32(n[1] * s[1] + f32(n[2] * s[2])))
    assert nd == 0 or abs(nd) > 1e-6, "keep the side clear of rounding"
    side = n if nd >= 0 else [-x for x in n]
    return [offset_axis(p[k], side[k]) for k in range(3)]


def json_f32(x):
    """A float32 value for JSON: exact as a number, "-0" for negative zero."""
    return "-0" if x == 0 and math.copysign(1.0, x) < 0 else x


def case_ray_origins(rng):
    triples = [
        ((1, 2, -3), (0, 0, 5), (0, 0, 1)),            # 256 ulps along +z
        ((1, 2, -3), (0, 0, 5), (0, 0, -1)),           # the other side
        ((4, -4, 7), (3, 4, 0), (1, 1, 0)),            # trunc(153.6), trunc(204.8) ulps
        ((0.01, 0, -0.02), (1, 0, 0), (1, 0, 0)),      # near the origin: 2^-16 n
        ((0, "-0", 0), (0, -2, 0), (0, 1, 0)),         # leaves along -Ng; signed zeros
        ((5, 5, 5), (0, 0, 1), (1, 0, 0)),             # a direction in the plane takes Ng's side
        ((0.03125, -0.03125, 0.0312499981), (1, -1, 1), (1, 1, 1)),  # the 1/32 switch
        ((1e5, -2.5e4, 3e3), (0.3, -0.5, 0.8), (-1, 2, -3)),
        ((-7e30, 1e-3, 6e-9), (1e-40, 3e-41, -2e-40), (2, 0, -1)),  # a subnormal normal
        ((123.25, -0.01, 40), (3e38, -3e38, 1e38), (3e38, 3e38, -1e38)),  # huge vectors
    ]
    for _ in range(22):
        mag = 10.0 ** rng.uniform(-3, 6)
        p = [f32(rng.gauss(0, 1) * mag) for _ in range(3)]
        n = [f32(rng.gauss(0, 1)) for _ in range(3)]
        d = [f32(rng.gauss(0, 1)) for _ in range(3)]
        triples.append((p, n, d))

    def native(v):
        return [{"-0": -0.0}.get(x, x) if isinstance(x, str) else float(x) for x in v]

    points = [[json_f32(f32(x)) for x in native(p)] for p, _, _ in triples]
    normals = [[json_f32(f32(x)) for x in native(n)] for _, n, _ in triples]
    directions = [[json_f32(f32(x)) for x in native(d)] for _, _, d in triples]
    origins = [[json_f32(x) for x in offset_ray_origin(native(p), native(n), native(d))] for p, n, d in triples]
    steps = [{"op": "offset_ray_origins", "points": points, "normals": normals, "directions": directions,
              "expect_origins": origins, "record": "origins"},
             {"op": "offset_ray_origins", "points": [], "normals": [], "directions": [], "expect_origins": []}]

    def refused(point, normal, direction, message):
        steps.append({"op": "offset_ray_origins", "points": [[1, 2, 3], point], "normals": [[0, 0, 1], normal],
                      "directions": [[0, 0, 1], direction], "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
                      "expect_message": message})

    refused([1, "nan", 3], [0, 0, 1], [0, 0, 1], "points[1] = (1, nan, 3) is not finite")
    refused([1, 2, 3], [0, "inf", 1], [0, 0, 1], "normals[1] = (0, inf, 1) is not finite")
    refused([1, 2, 3], [0, "-0", 0], [0, 0, 1], "normals[1] = (0, -0, 0) is zero")
    refused([1, 2, 3], [0, 0, 1], [0, 0, 0], "directions[1] = (0, 0, 0) is zero")
    refused([1, -3.4028234663852886e38, 3], [0, 0, 1], [0, 0, 1], "within 256 ulps of FLT_MAX")
    write({"name": "ray_origins", "description": "coray_offset_ray_origins: Waechter and Binder's offset along "
           "the geometric normal to the side the direction leaves toward, bit for bit (256 ulps per unit of the "
           "normal, 2^-16 of it near the origin, signed zeros, the 1/32 switch, subnormal and huge vectors, "
           "random points at 1e-3 to 1e6); bad values named by array and index, nothing written.",
           "steps": steps})


def case_empty_and_degenerate():
    steps = [{"op": "device_create", "as": "d"}, {"op": "scene_create", "device": "d", "as": "s"},
             {"op": "scene_commit", "scene": "s"},
             {"op": "intersect1", "scene": "s", "ray": ray_json((0, 0, 0), (0, 0, 1)), "expect_hit": {"miss": True}},
             {"op": "occluded1", "scene": "s", "ray": ray_json((0, 0, 0), (1, 1, 1)), "expect_occluded": False},
             {"op": "geometry_create", "device": "d", "as": "flat"},
             {"op": "geometry_set_vertices", "geometry": "flat", "vertices": [[0, 0, 0], [1, 1, 0], [2, 2, 0], [5, 5, 5]]},
             {"op": "geometry_set_indices", "geometry": "flat", "indices": [[0, 1, 2], [3, 3, 1], [0, 0, 0]]},
             {"op": "geometry_commit", "geometry": "flat"},
             {"op": "geometry_info", "geometry": "flat",
              "expect": {"triangle_count": 3, "degenerate_count": 3, "vertex_count": 4, "committed": 1, "build_count": 1}},
             {"op": "instance_create", "device": "d", "geometry": "flat", "as": "i"},
             {"op": "scene_attach_instance", "scene": "s", "instance": "i", "expect_id": 0},
             {"op": "scene_commit", "scene": "s"},
             {"op": "intersect1", "scene": "s", "ray": ray_json((1, 1, -1), (0, 0, 1)), "expect_hit": {"miss": True}},
             {"op": "intersect1", "scene": "s", "ray": ray_json((1, 1, 3), (0, 0.0, -1)), "expect_hit": {"miss": True}},
             {"op": "geometry_create", "device": "d", "as": "empty"},
             {"op": "geometry_commit", "geometry": "empty"},
             {"op": "geometry_info", "geometry": "empty", "expect": {"triangle_count": 0, "committed": 1}},
             {"op": "instance_create", "device": "d", "geometry": "empty", "as": "j"},
             {"op": "scene_attach_instance", "scene": "s", "instance": "j", "expect_id": 1},
             {"op": "scene_commit", "scene": "s"},
             {"op": "scene_info", "scene": "s", "expect": {"instance_count": 2, "committed": 1, "commit_count": 3}},
             {"op": "intersect1", "scene": "s", "ray": ray_json((0, 0, 0), (0.1, 0.2, 1)), "expect_hit": {"miss": True}}]
    write({"name": "empty_and_degenerate", "description": "An empty scene, a mesh of only degenerate "
           "triangles (counted, skipped) and an empty mesh: every ray misses.", "steps": steps})


def case_bad_input():
    steps = [
        {"op": "device_create", "config": "isa=neon", "as": "bad", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "isa=neon"},
        {"op": "device_create", "config": "threads=many", "as": "bad", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "threads=many"},
        {"op": "device_create", "config": "colour=blue", "as": "bad", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "colour"},
        {"op": "device_create", "config": "isa=scalar,threads=1", "as": "d"},
        {"op": "geometry_create", "device": "d", "as": "g"},
        {"op": "geometry_set_vertices", "geometry": "g", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]},
        {"op": "geometry_set_indices", "geometry": "g", "indices": [[0, 1, 2], [0, 1, 3]]},
        {"op": "geometry_commit", "geometry": "g", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "index buffer entry 5 = 3 >= vertex count 3"},
        {"op": "geometry_info", "geometry": "g", "expect": {"committed": 0, "build_count": 0}},
        {"op": "geometry_set_vertices", "geometry": "g", "vertices": [[0, 0, 0], [1, "nan", 0], [0, 1, 0], [1, 1, 0]]},
        {"op": "geometry_commit", "geometry": "g", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "vertex buffer entry 1 has y = nan"},
        {"op": "geometry_set_vertices", "geometry": "g", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]},
        {"op": "geometry_commit", "geometry": "g"},
        {"op": "geometry_info", "geometry": "g", "expect": {"committed": 1, "build_count": 1, "triangle_count": 2}},
        {"op": "geometry_set_flags", "geometry": "g", "flags": ["bogus"], "expect_status": "CORAY_ERROR_INVALID_ARGUMENT"},
        {"op": "instance_create", "device": "d", "geometry": "g", "as": "i"},
        {"op": "instance_set_transform", "instance": "i", "transform": [1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0],
         "expect_status": "CORAY_ERROR_INVALID_ARGUMENT", "expect_message": "singular"},
        {"op": "instance_set_transform", "instance": "i", "transform": [1, 0, 0, "inf", 0, 1, 0, 0, 0, 0, 1, 0],
         "expect_status": "CORAY_ERROR_INVALID_ARGUMENT", "expect_message": "world_from_object[3]"},
        {"op": "scene_create", "device": "d", "as": "s"},
        {"op": "intersect1", "scene": "s", "ray": ray_json((0.2, 0.2, -1), (0, 0, 1)),
         "expect_status": "CORAY_ERROR_INVALID_OPERATION", "expect_message": "not been committed"},
        {"op": "scene_attach_instance", "scene": "s", "instance": "i", "expect_id": 0},
        {"op": "scene_commit", "scene": "s"},
        {"op": "intersect1", "scene": "s", "ray": ray_json((0.25, 0.5, -1), (0, 0, 1)),
         "expect_hit": {"t": 1.0, "primitive_id": 0, "instance_id": 0}},
        {"op": "geometry_create", "device": "d", "as": "raw"},
        {"op": "instance_create", "device": "d", "geometry": "raw", "as": "j"},
        {"op": "scene_attach_instance", "scene": "s", "instance": "j", "expect_id": 1},
        {"op": "scene_commit", "scene": "s", "expect_status": "CORAY_ERROR_INVALID_OPERATION",
         "expect_message": "instance 1 uses geometry 1, which has not been committed"},
        {"op": "intersect1", "scene": "s", "ray": ray_json((0.25, 0.5, -1), (0, 0, 1)),
         "expect_hit": {"t": 1.0, "primitive_id": 0, "instance_id": 0}},
        {"op": "scene_info", "scene": "s", "expect": {"instance_count": 1, "commit_count": 1}},
        {"op": "scene_detach_instance", "scene": "s", "id": 7, "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "instance_id = 7"},
        {"op": "scene_set_flags", "scene": "s", "flags": ["sparkly"], "expect_status": "CORAY_ERROR_INVALID_ARGUMENT"},
        {"op": "device_create", "as": "d2"},
        {"op": "scene_create", "device": "d2", "as": "s2"},
        {"op": "scene_attach_instance", "scene": "s2", "instance": "i", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "another device"},
        {"op": "release", "handle": "raw"},
        {"op": "release", "handle": "raw", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "not a live handle"},
        {"op": "geometry_commit", "geometry": "raw", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "not a live handle"},
    ]
    write({"name": "bad_input", "description": "Every class of bad input: config, indices, NaN, flags, "
           "singular transforms, query before commit, uncommitted geometry, another device's object, "
           "double release and use after release; failed commits keep the previous state.", "steps": steps})


def case_moving_instance():
    bv, bi = box(-1.0, 1.0)
    steps = scene_steps([("box", bv, bi, ())], [("a", "box", None), ("b", "box", [1, 0, 0, 5, 0, 1, 0, 0, 0, 0, 1, 0])],
                        scene_flags=("dynamic",))
    for k in range(1, 4):
        steps.append({"op": "instance_set_transform", "instance": "b", "transform": [1, 0, 0, 5, 0, 1, 0, 2.0 * k, 0, 0, 1, 0]})
        steps.append({"op": "scene_commit", "scene": "s"})
        steps.append({"op": "intersect1", "scene": "s", "ray": ray_json((5.2, 2.0 * k + 0.3, -5), (0, 0, 1)),
                      "expect_hit": {"t": 4.0, "instance_id": 1, "geometry_id": 0}})
        steps.append({"op": "intersect1", "scene": "s", "ray": ray_json((5.2, 2.0 * (k - 1) + 0.3, -5), (0, 0, 1)),
                      "expect_hit": {"miss": True}} if k > 1 else
                     {"op": "intersect1", "scene": "s", "ray": ray_json((0.2, 0.3, -5), (0, 0, 1)),
                      "expect_hit": {"t": 4.0, "instance_id": 0}})
    steps.append({"op": "geometry_info", "geometry": "box", "expect": {"build_count": 1}})
    steps.append({"op": "scene_info", "scene": "s", "expect": {"commit_count": 4, "instance_count": 2}})
    steps.append({"op": "scene_detach_instance", "scene": "s", "id": 0})
    steps.append({"op": "scene_commit", "scene": "s"})
    steps.append({"op": "intersect1", "scene": "s", "ray": ray_json((0.2, 0.3, -5), (0, 0, 1)), "expect_hit": {"miss": True}})
    write({"name": "moving_instance", "description": "Moving an instance and recommitting the scene rebuilds "
           "only the top level (the geometry's build_count stays 1); detaching removes it.", "steps": steps})


# ---------------------------------------------------------------------------------
# Rendering. Expected pixels are photometric formulas evaluated here in double
# precision (coray.h, "Lights": E = I cos(theta) / r^2, a Lambertian surface of
# reflectance rho shows rho / pi * E cd/m^2), along the pinhole camera's pixel-centre
# rays (src/render/camera_frame.h): dir = forward + (2 (x + 0.5) / W - 1) tan_w right
# + (1 - 2 (y + 0.5) / H) tan_h up.

SIZE = 33  # odd: the centre pixel looks straight down the axis
CENTRE = SIZE // 2
EYE = 5.0  # the default camera, at (0, 0, 5) looking at the origin, 45 degrees
INTENSITY = 100.0


def pixel_ray(x, y, width=SIZE, height=SIZE, fov=45.0):
    """The unnormalized direction of the default camera's ray through pixel (x, y):
    forward -z, right +x, up +y."""
    tan_h = math.tan(math.radians(fov) / 2)
    tan_w = tan_h * width / height
    return [(2 * (x + 0.5) / width - 1) * tan_w, (1 - 2 * (y + 0.5) / height) * tan_h, -1.0]


def plane_hit(x, y, z=0.0, width=SIZE, height=SIZE):
    """Where the ray of pixel (x, y) from (0, 0, EYE) meets the plane at height z."""
    d = pixel_ray(x, y, width, height)
    t = (z - EYE) / d[2]
    return [t * d[0], t * d[1], z]


def lambert(rho, intensity, light, point, normal=(0.0, 0.0, 1.0), falloff=1.0):
    """rho / pi * I * falloff * cos(theta) / r^2 for a point light at light."""
    to_light = sub(light, point)
    r2 = dot(to_light, to_light)
    n = math.sqrt(dot(normal, normal))
    cos = max(0.0, dot(to_light, normal) / (math.sqrt(r2) * n))
    return rho / math.pi * intensity * falloff * cos / r2


def smoothstep_falloff(cos_axis, inner, outer):
    """The spot fall-off of src/light/point_light_eval.h."""
    ci, co = math.cos(inner), math.cos(outer)
    t = min(max((cos_axis - co) / (ci - co), 0.0), 1.0)
    return t * t * (3 - 2 * t)


def grey_pixel(x, y, value, rel=1e-3, abs_tol=1e-6):
    return {"x": x, "y": y, "rgba": [value, value, value, 1.0], "rel": rel, "abs": abs_tol}


def luminance_pixel(x, y, value, rel=1e-3, abs_tol=1e-6):
    return {"x": x, "y": y, "luminance": value, "rel": rel, "abs": abs_tol}


QUAD = [[-10, -10, 0], [10, -10, 0], [10, 10, 0], [-10, 10, 0]]
QUAD_UV = [[0, 1], [1, 1], [1, 0], [0, 0]]


def lit_plane_steps(config="", lights=(("omni", {"type": "omni", "position": [0, 0, EYE], "intensity": INTENSITY}),),
                    aovs=()):
    """Device d, plane geometry g (20 x 20 at z = 0 facing +z), instance i, scene s with
    the lights attached and committed, the default camera c, a SIZE x SIZE framebuffer fb."""
    steps = [{"op": "device_create", "config": config, "as": "d"},
             {"op": "geometry_create", "device": "d", "as": "g"},
             {"op": "geometry_set_vertices", "geometry": "g", "vertices": QUAD},
             {"op": "geometry_set_indices", "geometry": "g", "indices": [[0, 1, 2], [0, 2, 3]]},
             {"op": "geometry_set_texcoords", "geometry": "g", "texcoords": QUAD_UV},
             {"op": "geometry_commit", "geometry": "g"},
             {"op": "instance_create", "device": "d", "geometry": "g", "as": "i"},
             {"op": "scene_create", "device": "d", "as": "s"},
             {"op": "scene_attach_instance", "scene": "s", "instance": "i", "expect_id": 0}]
    for k, (name, fields) in enumerate(lights):
        steps.append({"op": "light_create", "device": "d", "fields": fields, "as": name})
        steps.append({"op": "scene_attach_light", "scene": "s", "light": name, "expect_id": k})
    steps += [{"op": "scene_commit", "scene": "s"},
              {"op": "camera_create", "device": "d", "fields": {}, "as": "c"},
              {"op": "framebuffer_create", "device": "d", "width": SIZE, "height": SIZE, "aovs": list(aovs),
               "as": "fb"}]
    return steps


def render_step(pixels, stats=None, settings=None, record=None, **extra):
    step = {"op": "render", "scene": "s", "camera": "c", "framebuffer": "fb"}
    if settings is not None:
        step["settings"] = settings
    step.update(extra)
    step["expect_pixels"] = pixels
    if stats is not None:
        step["expect_stats"] = stats
    if record is not None:
        step["record"] = record
    return step


def centre_grey(value, rel=1e-3):
    return [grey_pixel(CENTRE, CENTRE, value, rel)]


def case_render_lambertian():
    steps = lit_plane_steps(aovs=("depth",))
    light = [0.0, 0.0, EYE]
    pixels = [grey_pixel(CENTRE, CENTRE, lambert(0.8, INTENSITY, light, plane_hit(CENTRE, CENTRE))),
              {"x": CENTRE, "y": CENTRE, "depth": EYE, "rel": 1e-5}]
    for x, y in [(0, 0), (SIZE - 1, CENTRE), (5, 27), (CENTRE, 2)]:
        pixels.append(grey_pixel(x, y, lambert(0.8, INTENSITY, light, plane_hit(x, y))))
        d = pixel_ray(x, y)
        pixels.append({"x": x, "y": y, "depth": EYE * math.sqrt(dot(d, d)) / -d[2], "rel": 1e-5})  # the distance
    n = SIZE * SIZE
    steps.append(render_step(pixels, {"primary_rays": n, "shadow_rays": n, "secondary_rays": 0},
                             expect_progress=True, record="spp1"))
    # Stratified samples: the pixel's mean, within 1% of its centre value.
    steps.append(render_step([grey_pixel(CENTRE, CENTRE, lambert(0.8, INTENSITY, light, [0, 0, 0]), rel=1e-2)],
                             {"primary_rays": 4 * n}, settings={"samples_per_pixel": 4, "seed": 3},
                             record="spp4"))
    # Ambient adds ambient * diffuse reflectance; a background shows only where rays miss.
    steps.append(render_step(centre_grey(lambert(0.8, INTENSITY, light, [0, 0, 0]) + 0.8 * 2.0),
                             settings={"ambient": [2, 2, 2], "background": [5, 5, 5]}))
    # Shading normals tilted by 60 degrees about x halve the cosine at the centre.
    tilted = [0.0, math.sin(math.radians(60)), math.cos(math.radians(60))]
    steps += [{"op": "geometry_set_normals", "geometry": "g", "normals": [tilted] * 4},
              {"op": "geometry_commit", "geometry": "g"},
              {"op": "scene_commit", "scene": "s"},
              render_step(centre_grey(lambert(0.8, INTENSITY, light, [0, 0, 0], normal=tilted))),
              {"op": "geometry_set_normals", "geometry": "g", "normals": []},
              {"op": "geometry_commit", "geometry": "g"},
              {"op": "scene_commit", "scene": "s"},
              render_step(centre_grey(lambert(0.8, INTENSITY, light, [0, 0, 0])), record="normals_removed")]
    write({"name": "render_lambertian_omni", "description": "A Lambertian plane under an omni light at the "
           "camera: every pixel is rho/pi * I cos(theta) / r^2 (cd/m^2, from a double-precision formula), "
           "depth is t; 4 stratified samples, ambient, tilted shading normals and their removal.",
           "steps": steps})


def case_render_spot_edge():
    inner, outer = 0.15, 0.3
    spot = {"type": "spot", "position": [0, 0, EYE], "direction": [0, 0, -1], "intensity": INTENSITY,
            "inner_angle": inner, "outer_angle": outer}
    steps = lit_plane_steps(lights=(("spot", spot),))
    steps.append({"op": "light_get", "light": "spot", "expect": spot})
    light = [0.0, 0.0, EYE]
    pixels = []
    for x in range(0, SIZE, 2):  # along the centre row: inside, across the edge, outside
        p = plane_hit(x, CENTRE)
        to_p = sub(p, light)
        cos_axis = -to_p[2] / math.sqrt(dot(to_p, to_p))
        f = smoothstep_falloff(cos_axis, inner, outer)
        pixels.append(luminance_pixel(x, CENTRE, lambert(0.8, INTENSITY, light, p, falloff=f), 1e-3, 1e-5))
    steps.append(render_step(pixels, {"primary_rays": SIZE * SIZE, "shadow_rays": [0, SIZE * SIZE - 1]},
                             record="spot"))
    # A hard edge: inner = outer.
    hard = dict(spot, inner_angle=0.25, outer_angle=0.25)
    steps += [{"op": "light_set", "light": "spot", "fields": hard},
              {"op": "scene_commit", "scene": "s"}]
    pixels = []
    for x in range(0, SIZE, 4):
        p = plane_hit(x, CENTRE)
        to_p = sub(p, light)
        angle = math.acos(-to_p[2] / math.sqrt(dot(to_p, to_p)))
        if abs(angle - 0.25) < 0.01:
            continue  # on the edge itself: either side is right
        f = 1.0 if angle < 0.25 else 0.0
        pixels.append(luminance_pixel(x, CENTRE, lambert(0.8, INTENSITY, light, p, falloff=f), 1e-3, 1e-6))
    steps.append(render_step(pixels))
    write({"name": "render_spot_edge", "description": "A spot light over a Lambertian plane: full intensity "
           "inside the inner cone, the smoothstep edge to the outer cone, nothing outside; then a hard edge "
           "(inner = outer).", "steps": steps})


def case_render_mirror():
    wall_z = 10.0
    steps = lit_plane_steps()
    steps += [{"op": "material_create", "device": "d", "fields": {"type": "mirror", "specular": [0.9, 0.9, 0.9]},
               "as": "mirror"},
              {"op": "instance_set_material", "instance": "i", "material": "mirror"},
              # A diffuse wall behind the camera, facing it (-z), seen only in the mirror.
              {"op": "geometry_create", "device": "d", "as": "wall"},
              {"op": "geometry_set_vertices", "geometry": "wall",
               "vertices": [[x, y, wall_z] for x, y, _ in QUAD]},
              {"op": "geometry_set_indices", "geometry": "wall", "indices": [[0, 2, 1], [0, 3, 2]]},
              {"op": "geometry_commit", "geometry": "wall"},
              {"op": "instance_create", "device": "d", "geometry": "wall", "as": "wall_i"},
              {"op": "scene_attach_instance", "scene": "s", "instance": "wall_i", "expect_id": 1},
              {"op": "scene_commit", "scene": "s"}]
    light = [0.0, 0.0, EYE]
    pixels = []
    for x, y in [(CENTRE, CENTRE), (0, 0), (SIZE - 1, 9), (7, CENTRE), (CENTRE, SIZE - 1)]:
        d = pixel_ray(x, y)
        p0 = plane_hit(x, y)
        r = [d[0], d[1], -d[2]]  # mirrored about z
        t = (wall_z - p0[2]) / r[2]
        p1 = [p0[0] + t * r[0], p0[1] + t * r[1], wall_z]
        pixels.append(grey_pixel(x, y, 0.9 * lambert(0.8, INTENSITY, light, p1, normal=(0, 0, -1))))
    n = SIZE * SIZE
    steps.append(render_step(pixels, {"primary_rays": n, "secondary_rays": n, "shadow_rays": [n, 2 * n]},
                             record="mirror"))
    # Without bounces the mirror is black (but covered).
    steps.append(render_step(centre_grey(0.0), {"secondary_rays": 0}, settings={"max_depth": 0}))
    write({"name": "render_mirror", "description": "An ideal mirror (reflectance 0.9) showing a Lambertian wall "
           "behind the camera: 0.9 * rho/pi * I cos / r^2 at the reflected point; max_depth 0 shows black.",
           "steps": steps})


def case_render_material_commit():
    steps = lit_plane_steps()
    light = [0.0, 0.0, EYE]
    at = lambda rho: centre_grey(lambert(rho, INTENSITY, light, [0, 0, 0]))  # noqa: E731
    steps += [render_step(at(0.8)),
              {"op": "material_create", "device": "d", "fields": {"diffuse": [0.4, 0.4, 0.4]}, "as": "half"},
              {"op": "geometry_set_material", "geometry": "g", "material": "half"},
              render_step(at(0.8)),  # not committed yet
              {"op": "scene_commit", "scene": "s"},
              render_step(at(0.4)),
              {"op": "material_create", "device": "d", "fields": {"diffuse": [0.2, 0.2, 0.2]}, "as": "dark"},
              {"op": "instance_set_material", "instance": "i", "material": "dark"},
              {"op": "scene_commit", "scene": "s"},
              render_step(at(0.2)),  # the instance's material overrides the geometry's
              {"op": "material_set", "material": "dark", "fields": {"diffuse": [0.6, 0.6, 0.6], "specular": [0.1, 0.1, 0.1]}},
              {"op": "material_get", "material": "dark",
               "expect": {"type": "phong", "diffuse": [0.6, 0.6, 0.6], "specular": [0.1, 0.1, 0.1], "exponent": 32,
                          "opacity": 1, "diffuse_texture": None}},
              render_step(at(0.2)),  # the change waits for the commit
              {"op": "scene_commit", "scene": "s"},
              # Phong with specular 0.1, exponent 32: at the centre the view is the light's
              # mirror direction, f = 0.6/pi + 0.1 * 34 / (2 pi).
              render_step(centre_grey((0.6 / math.pi + 0.1 * 34 / (2 * math.pi)) * INTENSITY / EYE ** 2, rel=2e-3)),
              {"op": "instance_set_material", "instance": "i", "material": None},
              {"op": "scene_commit", "scene": "s"},
              render_step(at(0.4)),
              {"op": "geometry_set_material", "geometry": "g", "material": None},
              {"op": "scene_commit", "scene": "s"},
              render_step(at(0.8)),
              # A texture multiplies the diffuse reflectance.
              {"op": "texture_create_rgba", "device": "d", "width": 2, "height": 2,
               "texels": [[0.5, 0.5, 0.5, 1.0]] * 4, "as": "t"},
              {"op": "texture_size", "texture": "t", "expect": {"width": 2, "height": 2, "levels": 2}},
              {"op": "texture_set_wrap", "texture": "t", "wrap_u": "clamp", "wrap_v": "repeat"},
              {"op": "material_create", "device": "d", "fields": {"diffuse": [1, 1, 1], "diffuse_texture": "t"},
               "as": "textured"},
              {"op": "release", "handle": "t"},  # the material holds the texture
              {"op": "material_get", "material": "textured", "expect": {"diffuse_texture": "t", "diffuse": [1, 1, 1]}},
              {"op": "instance_set_material", "instance": "i", "material": "textured"},
              {"op": "scene_commit", "scene": "s"},
              render_step(at(0.5), record="textured")]
    write({"name": "render_material_commit", "description": "Materials (geometry's, instance's, a texture's) "
           "and material changes reach a render only at the next scene commit.", "steps": steps})


def case_render_lights():
    steps = lit_plane_steps(lights=())
    light = [0.0, 0.0, EYE]
    at = lambda intensity: centre_grey(lambert(0.8, intensity, light, [0, 0, 0]))  # noqa: E731
    omni = lambda intensity: {"type": "omni", "position": [0, 0, EYE], "intensity": intensity}  # noqa: E731
    steps += [render_step(centre_grey(0.0), {"shadow_rays": 0}),  # no light: black, but covered
              {"op": "light_create", "device": "d", "fields": omni(100), "as": "a"},
              {"op": "light_create", "device": "d", "fields": omni(50), "as": "b"},
              {"op": "scene_attach_light", "scene": "s", "light": "a", "expect_id": 0},
              render_step(centre_grey(0.0)),  # attached, not committed
              {"op": "scene_commit", "scene": "s"},
              render_step(at(100)),
              {"op": "scene_attach_light", "scene": "s", "light": "b", "expect_id": 1},
              {"op": "scene_commit", "scene": "s"},
              render_step(at(150), {"shadow_rays": 2 * SIZE * SIZE}),
              {"op": "light_set", "light": "a", "fields": omni(200)},
              {"op": "light_get", "light": "a", "expect": omni(200)},
              render_step(at(150)),
              {"op": "scene_commit", "scene": "s"},
              render_step(at(250), record="two_lights"),
              {"op": "scene_detach_light", "scene": "s", "id": 0},
              {"op": "scene_detach_light", "scene": "s", "id": 0, "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
               "expect_message": "light_id = 0 is not attached"},
              {"op": "scene_attach_light", "scene": "s", "light": "b", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
               "expect_message": "already attached"},
              render_step(at(250)),
              {"op": "scene_commit", "scene": "s"},
              render_step(at(50)),
              {"op": "scene_attach_light", "scene": "s", "light": "a", "expect_id": 0},  # the lowest free id
              {"op": "scene_detach_light", "scene": "s", "id": 1},
              {"op": "scene_commit", "scene": "s"},
              render_step(at(200)),
              # A second scene shares the light.
              {"op": "scene_create", "device": "d", "as": "s2"},
              {"op": "scene_attach_instance", "scene": "s2", "instance": "i", "expect_id": 0},
              {"op": "scene_attach_light", "scene": "s2", "light": "a", "expect_id": 0},
              {"op": "scene_commit", "scene": "s2"},
              {"op": "render", "scene": "s2", "camera": "c", "framebuffer": "fb", "expect_pixels": at(200)},
              {"op": "release", "handle": "a"},  # the scenes keep it
              {"op": "render", "scene": "s2", "camera": "c", "framebuffer": "fb", "expect_pixels": at(200)},
              {"op": "light_get", "light": "a", "expect": {}, "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
               "expect_message": "not a live handle"},
              # Parallel light: E = lux * cos, no fall-off.
              {"op": "light_create", "device": "d", "fields": {"type": "parallel", "direction": [0, 0, -2],
                                                                "intensity": 1000}, "as": "sun"},
              {"op": "scene_attach_light", "scene": "s", "light": "sun", "expect_id": 1},
              {"op": "scene_detach_light", "scene": "s", "id": 0},
              {"op": "scene_commit", "scene": "s"},
              render_step([grey_pixel(x, y, 0.8 / math.pi * 1000) for x, y in [(CENTRE, CENTRE), (0, 0), (30, 4)]],
                          record="parallel")]
    write({"name": "render_lights", "description": "Lights attached, detached, changed and shared: each change "
           "shows after the next scene commit; ids are reused; a light is attached once per scene; "
           "a parallel light gives lux * cos everywhere.", "steps": steps})


def case_render_area_lights():
    """Area lights over the plane, each alone, against their closed-form illuminance at
    the point below their centre (E = rho / pi * E): a Lambertian disk of intensity I
    (along its normal) and radius R at height h gives E = I / (h^2 + R^2); a rectangle,
    the sum over its four corner rectangles a x b of L / 2 (a / A atan(b / A) + b / B
    atan(a / B)) with A = sqrt(a^2 + h^2), B = sqrt(b^2 + h^2), L = I / area; a line of
    isotropic elements of length l, E = I / (h sqrt(h^2 + l^2 / 4))."""
    h, samples = 5.0, 64
    steps = lit_plane_steps(lights=())
    steps[-2] = {"op": "camera_create", "device": "d", "fields": {"position": [0, 0, 4]}, "as": "c"}  # below the lights

    def corner(a, b):
        A, B = math.sqrt(a * a + h * h), math.sqrt(b * b + h * h)
        return 0.5 * (a / A * math.atan(b / A) + b / B * math.atan(a / B))

    radius, half, length = 1.0, 1.0, 3.0
    lights = [
        ("disk", {"type": "disk", "position": [0, 0, h], "direction": [0, 0, -1], "radius": radius,
                  "intensity": INTENSITY, "samples": samples}, INTENSITY / (h * h + radius * radius)),
        ("panel", {"type": "rectangle", "position": [-half, half, h], "edge_u": [2 * half, 0, 0],
                   "edge_v": [0, -2 * half, 0], "intensity": INTENSITY, "samples": samples},
         INTENSITY / (2 * half) ** 2 * 4 * corner(half, half)),
        ("tube", {"type": "linear", "position": [-length / 2, 0, h], "edge_u": [length, 0, 0],
                  "intensity": INTENSITY, "samples": samples},
         INTENSITY / (h * math.sqrt(h * h + length * length / 4))),
    ]
    n = SIZE * SIZE
    for name, fields, illuminance in lights:
        steps += [{"op": "light_create", "device": "d", "fields": fields, "as": name},
                  {"op": "light_get", "light": name, "expect": fields},
                  {"op": "scene_attach_light", "scene": "s", "light": name, "expect_id": 0},
                  {"op": "scene_commit", "scene": "s"},
                  render_step([luminance_pixel(CENTRE, CENTRE, 0.8 / math.pi * illuminance, 2e-3)],
                              {"primary_rays": n, "shadow_rays": samples * n}, record=name),
                  {"op": "scene_detach_light", "scene": "s", "id": 0}]
    write({"name": "render_area_lights", "description": "Disk, rectangle and linear area lights (64 stratified "
           "samples) over a Lambertian plane: the luminance below each matches its closed-form illuminance; "
           "one shadow ray per sample.", "steps": steps})


def case_render_errors():
    steps = lit_plane_steps(config="threads=1")
    steps[-1] = {"op": "framebuffer_create", "device": "d", "width": 256, "height": 256, "as": "fb"}
    bad = lambda settings, message: render_step([], settings=settings,  # noqa: E731
                                                expect_status="CORAY_ERROR_INVALID_ARGUMENT", expect_message=message)
    steps += [{"op": "scene_create", "device": "d", "as": "fresh"},
              {"op": "render", "scene": "fresh", "camera": "c", "framebuffer": "fb", "expect_pixels": [],
               "expect_status": "CORAY_ERROR_INVALID_OPERATION", "expect_message": "not been committed"},
              bad({"samples_per_pixel": 0}, "samples_per_pixel = 0 is outside [1, 65536]"),
              bad({"max_depth": 65}, "max_depth = 65 is outside [0, 64]"),
              bad({"background": [0, -1, 0]}, "background[1] = -1 must be finite and >= 0"),
              bad({"ambient": ["nan", 0, 0]}, "ambient[0] = nan must be finite and >= 0"),
              # Cancelled at the first progress call: the device and framebuffer go on working.
              render_step([], cancel_at=0, expect_progress=True, expect_status="CORAY_ERROR_CANCELLED"),
              render_step([luminance_pixel(128, 128, lambert(0.8, INTENSITY, [0, 0, EYE], plane_hit(128, 128, 0.0, 256, 256)))],
                          {"primary_rays": 256 * 256}, cancel_at=1000, expect_progress=True),
              # Objects of another device, dead objects.
              {"op": "device_create", "as": "d2"},
              {"op": "camera_create", "device": "d2", "fields": {}, "as": "c2"},
              {"op": "framebuffer_create", "device": "d2", "width": 4, "height": 4, "as": "fb2"},
              {"op": "render", "scene": "s", "camera": "c2", "framebuffer": "fb", "expect_pixels": [],
               "expect_status": "CORAY_ERROR_INVALID_ARGUMENT", "expect_message": "camera belongs to another device"},
              {"op": "render", "scene": "s", "camera": "c", "framebuffer": "fb2", "expect_pixels": [],
               "expect_status": "CORAY_ERROR_INVALID_ARGUMENT", "expect_message": "framebuffer belongs to another device"},
              {"op": "release", "handle": "c2"},
              {"op": "render", "scene": "s", "camera": "c2", "framebuffer": "fb", "expect_pixels": [],
               "expect_status": "CORAY_ERROR_INVALID_ARGUMENT", "expect_message": "not a live handle"},
              {"op": "release", "handle": "fb2"},
              {"op": "framebuffer_size", "framebuffer": "fb2", "expect": {},
               "expect_status": "CORAY_ERROR_INVALID_ARGUMENT", "expect_message": "not a live handle"}]
    write({"name": "render_errors", "description": "Render before commit, bad settings named, cancellation from "
           "the progress callback (a threads=1 device: certain), objects of another device, dead handles.",
           "steps": steps})


def case_bad_render_objects():
    steps = [{"op": "device_create", "as": "d"}, {"op": "device_create", "as": "d2"}]
    bad = "CORAY_ERROR_INVALID_ARGUMENT"

    def refused(op, fields, message, **extra):
        step = {"op": op, "device": "d", "fields": fields, "as": "never", "expect_status": bad,
                "expect_message": message}
        step.update(extra)
        steps.append(step)

    for fields, message in [
            ({"diffuse": [0.5, 1.5, 0.5]}, "diffuse[1] = 1.5 is outside [0, 1]"),
            ({"diffuse": [0.8, 0.8, 0.8], "specular": [0.1, 0.3, 0.1]},
             "diffuse[1] + specular[1] = 1.1 > 1: the material would create energy"),
            ({"type": "dielectric", "ior": 0.5}, "ior = 0.5 is outside [1, 4]"),
            ({"opacity": "nan"}, "opacity = nan is outside [0, 1]"),
            ({"emission": [-1, 0, 0]}, "emission[0] = -1 must be finite and >= 0"),
            ({"exponent": -3}, "exponent = -3 is outside"),
            ({"uv_scale": ["inf", 1]}, "uv_scale[0] = inf is not finite"),
            ({"type": "velvet"}, "is not a CorayMaterialType")]:
        refused("material_create", fields, message)
    steps += [{"op": "material_create", "device": "d", "fields": {"diffuse": [0.5, 0.5, 0.5]}, "as": "m"},
              {"op": "material_set", "material": "m", "fields": {"transmission": [1, 2, 1]}, "expect_status": bad,
               "expect_message": "transmission[1] = 2 is outside [0, 1]"},
              {"op": "material_get", "material": "m", "expect": {"diffuse": [0.5, 0.5, 0.5], "transmission": [1, 1, 1]}}]
    spot = {"type": "spot", "position": [0, 0, 1]}
    for fields, message in [
            (dict(spot, inner_angle=0.3, outer_angle=0.2), "inner_angle = 0.3 rad"),
            (dict(spot, outer_angle=2), "outer_angle = 2 rad"),
            (dict(spot, direction=[0, 0, 0]), "direction = (0, 0, 0) must be non-zero"),
            ({"type": "omni", "intensity": -1}, "intensity = -1 must be finite and >= 0"),
            ({"type": "omni", "color": [0, 0, 0]}, "color = (0, 0, 0) has luminance 0"),
            ({"type": "omni", "position": [0, "inf", 0]}, "position[1] = inf is not finite"),
            ({"type": "directed", "exponent": -1}, "exponent = -1 is outside [0, 10000]"),
            ({"type": "disk", "radius": 0}, "radius = 0 must be finite and > 0"),
            ({"type": "rectangle", "samples": 0}, "samples = 0 is outside [1, 4096]"),
            ({"type": "linear", "edge_u": [0, 0, 0]}, "edge_u = (0, 0, 0) must be non-zero"),
            ({"type": "rectangle", "edge_u": [1, 0, 0], "edge_v": [2, 0, 0]}, "edge_u = (1, 0, 0) and edge_v = (2, 0, 0)"),
            ({"type": "area"}, "is not a CorayLightType")]:
        refused("light_create", fields, message)
    panel = {"type": "rectangle", "position": [-0.5, 3, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1],
             "intensity": 250, "samples": 4}
    steps += [{"op": "light_create", "device": "d", "fields": panel, "as": "panel"},
              {"op": "light_get", "light": "panel", "expect": dict(panel, radius=0.5, color=[1, 1, 1])}]
    steps += [{"op": "light_create", "device": "d", "fields": {"type": "directed", "exponent": 4}, "as": "l"},
              {"op": "light_set", "light": "l", "fields": {"type": "directed", "exponent": 20000},
               "expect_status": bad, "expect_message": "exponent = 20000"},
              {"op": "light_get", "light": "l", "expect": {"type": "directed", "exponent": 4, "intensity": 100,
                                                           "direction": [0, 0, -1]}}]
    for fields, message in [
            ({"look_at": [0, 0, 5]}, "look_at = (0, 0, 5) equals position"),
            ({"up": [0, 0, 2]}, "up = (0, 0, 2) is parallel to the view direction"),
            ({"vertical_fov_degrees": 180}, "vertical_fov_degrees = 180 is outside (0, 180)"),
            ({"type": "thin_lens", "aperture_radius": -1}, "aperture_radius = -1 must be finite and >= 0"),
            ({"focus_distance": "nan"}, "focus_distance = nan is not finite"),
            ({"type": "fisheye"}, "is not a CorayCameraType")]:
        refused("camera_create", fields, message)
    steps += [{"op": "camera_create", "device": "d", "fields": {"type": "thin_lens", "position": [1, 2, 3],
                                                               "aperture_radius": 0.1}, "as": "c"},
              {"op": "camera_set", "camera": "c", "fields": {"position": [0, 0, 0], "look_at": [0, 0, 0]},
               "expect_status": bad, "expect_message": "equals position"},
              {"op": "camera_get", "camera": "c", "expect": {"type": "thin_lens", "position": [1, 2, 3],
                                                             "look_at": [0, 0, 0], "up": [0, 1, 0],
                                                             "vertical_fov_degrees": 45, "aperture_radius": 0.1}}]
    for width, height, aovs, message in [(0, 4, [], "width = 0 is outside 1..65536"),
                                         (4, 65537, [], "height = 65537 is outside 1..65536"),
                                         (4, 4, ["depth", "motion"], "has unknown bits 0x40000000")]:
        steps.append({"op": "framebuffer_create", "device": "d", "width": width, "height": height, "aovs": aovs,
                      "as": "never", "expect_status": bad, "expect_message": message})
    steps += [{"op": "framebuffer_create", "device": "d", "width": 7, "height": 3, "aovs": ["normal", "primitive_id"],
               "as": "fb"},
              {"op": "framebuffer_size", "framebuffer": "fb",
               "expect": {"width": 7, "height": 3, "aovs": ["primitive_id", "normal"]}}]
    steps += [{"op": "texture_create_rgba", "device": "d", "width": 0, "height": 1, "texels": [], "as": "never",
               "expect_status": bad, "expect_message": "both must be at least 1"},
              {"op": "texture_create_rgba", "device": "d", "width": 2, "height": 1,
               "texels": [[0, 0, 0, 1], [0, 0, "nan", 1]], "as": "never", "expect_status": bad,
               "expect_message": "rgba texel (x = 1, y = 0) channel 2 (B) = nan is not finite"},
              {"op": "texture_create_rgba", "device": "d", "width": 1, "height": 1, "texels": [[1, 1, 1, 1]],
               "as": "t"},
              {"op": "texture_set_wrap", "texture": "t", "wrap_u": "mirror", "wrap_v": "clamp", "expect_status": bad,
               "expect_message": "wrap_u = 1073741824 is not a CorayTextureWrap"}]
    # Shading attributes are checked at the geometry's commit.
    steps += [{"op": "geometry_create", "device": "d", "as": "g"},
              {"op": "geometry_set_vertices", "geometry": "g", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]},
              {"op": "geometry_set_indices", "geometry": "g", "indices": [[0, 1, 2]]},
              {"op": "geometry_set_normals", "geometry": "g", "normals": [[0, 0, 1], [0, 0, 1]]},
              {"op": "geometry_commit", "geometry": "g", "expect_status": bad,
               "expect_message": "normal count = 2 != vertex count 3"},
              {"op": "geometry_set_normals", "geometry": "g", "normals": [[0, 0, 1], [0, 0, 1], [0, "inf", 1]]},
              {"op": "geometry_commit", "geometry": "g", "expect_status": bad,
               "expect_message": "normal buffer entry 2 has y = inf (not finite)"},
              {"op": "geometry_set_normals", "geometry": "g", "normals": []},
              {"op": "geometry_set_texcoords", "geometry": "g", "texcoords": [[0, 0], [1, 0], [0, "nan"]]},
              {"op": "geometry_commit", "geometry": "g", "expect_status": bad,
               "expect_message": "texcoord buffer entry 2 has v = nan (not finite)"},
              {"op": "geometry_info", "geometry": "g", "expect": {"committed": 0}},
              {"op": "geometry_set_texcoords", "geometry": "g", "texcoords": [[0, 0], [1, 0], [0, 1]]},
              {"op": "geometry_commit", "geometry": "g"},
              # Objects of another device, dead objects.
              {"op": "material_create", "device": "d2", "fields": {}, "as": "m2"},
              {"op": "geometry_set_material", "geometry": "g", "material": "m2", "expect_status": bad,
               "expect_message": "another device"},
              {"op": "instance_create", "device": "d", "geometry": "g", "as": "i"},
              {"op": "instance_set_material", "instance": "i", "material": "m2", "expect_status": bad,
               "expect_message": "another device"},
              {"op": "light_create", "device": "d2", "fields": {}, "as": "l2"},
              {"op": "scene_create", "device": "d", "as": "s"},
              {"op": "scene_attach_light", "scene": "s", "light": "l2", "expect_status": bad,
               "expect_message": "light belongs to another device"},
              {"op": "release", "handle": "m"},
              {"op": "material_get", "material": "m", "expect": {}, "expect_status": bad,
               "expect_message": "not a live handle"},
              {"op": "geometry_set_material", "geometry": "g", "material": "m", "expect_status": bad,
               "expect_message": "not a live handle"},
              {"op": "release", "handle": "l"},
              {"op": "light_set", "light": "l", "fields": {}, "expect_status": bad,
               "expect_message": "not a live handle"},
              {"op": "scene_attach_light", "scene": "s", "light": "l", "expect_status": bad,
               "expect_message": "not a live handle"},
              {"op": "release", "handle": "c"},
              {"op": "camera_get", "camera": "c", "expect": {}, "expect_status": bad,
               "expect_message": "not a live handle"},
              {"op": "release", "handle": "t"},
              {"op": "texture_size", "texture": "t", "expect": {}, "expect_status": bad,
               "expect_message": "not a live handle"}]
    write({"name": "bad_render_objects", "description": "Every new object refuses bad parameters with the field "
           "named (materials, lights, cameras, framebuffers, textures, shading attributes at commit); a failed "
           "set changes nothing; objects of another device and dead handles are reported.", "steps": steps})


def case_scene_load():
    steps = [{"op": "device_create", "as": "d"},
             {"op": "scene_load", "device": "d", "path": "data/lit_plane.json", "as": "s", "camera_as": "c",
              "expect_settings": {"width": 33, "height": 33, "samples_per_pixel": 1, "max_depth": 3, "seed": 7,
                                  "background": [0, 0, 0], "ambient": [0, 0, 0], "aa_mode": "uniform"}},
             {"op": "scene_info", "scene": "s", "expect": {"instance_count": 1, "triangle_count": 2, "committed": 1}},
             {"op": "camera_get", "camera": "c", "expect": {"type": "pinhole", "position": [0, 0, 5],
                                                            "look_at": [0, 0, 0], "vertical_fov_degrees": 45}},
             {"op": "framebuffer_create", "device": "d", "width": SIZE, "height": SIZE, "as": "fb"},
             render_step([grey_pixel(x, y, lambert(0.5, INTENSITY, [0, 0, EYE], plane_hit(x, y)))
                          for x, y in [(CENTRE, CENTRE), (0, 0), (20, 30)]],
                         {"primary_rays": SIZE * SIZE, "shadow_rays": SIZE * SIZE},
                         settings={"max_depth": 3, "seed": 7}, record="lit_plane"),
             # The loaded scene is a scene like any other: change it and commit.
             {"op": "light_create", "device": "d", "fields": {"type": "omni", "position": [0, 0, EYE],
                                                               "intensity": 300}, "as": "extra"},
             {"op": "scene_attach_light", "scene": "s", "light": "extra"},
             {"op": "scene_commit", "scene": "s"},
             render_step(centre_grey(lambert(0.5, 4 * INTENSITY, [0, 0, EYE], [0, 0, 0]))),
             {"op": "scene_load", "device": "d", "path": "data/quad.obj", "as": "obj"},
             {"op": "scene_info", "scene": "obj", "expect": {"triangle_count": 2, "committed": 1}},
             {"op": "scene_load", "device": "d", "path": "data/syntax_error.json", "as": "never",
              "expect_status": "CORAY_ERROR_PARSE", "expect_message": "syntax_error.json:4:1: syntax error"},
             {"op": "scene_load", "device": "d", "path": "data/bad_value.json", "as": "never",
              "expect_status": "CORAY_ERROR_PARSE",
              "expect_message": "/materials/0/diffuse/1: diffuse[1] = 1.5 is outside [0, 1]"},
             {"op": "scene_load", "device": "d", "path": "data/notes.txt", "as": "never",
              "expect_status": "CORAY_ERROR_PARSE", "expect_message": "unknown scene file extension \".txt\""},
             {"op": "scene_load", "device": "d", "path": "data/no_such_scene.json", "as": "never",
              "expect_status": "CORAY_ERROR_IO", "expect_message": "no_such_scene.json: cannot open scene file"},
             {"op": "scene_load", "device": "d", "path": "data/missing_texture.json", "as": "never",
              "expect_status": "CORAY_ERROR_IO", "expect_message": "no_such_texture.png: cannot open texture file"}]
    write({"name": "scene_load", "description": "coray_scene_load of small files under tests/conformance/data: "
           "a JSON scene with camera and settings rendered to its analytic value, an OBJ, and bad files: "
           "syntax and values (CORAY_ERROR_PARSE), missing scene and texture files (CORAY_ERROR_IO).",
           "steps": steps})


def omni_lux(intensity, light, point, normal):
    """E = I cos(theta) / r^2 in double precision (0 for a sensor facing away)."""
    d = sub(light, point)
    r2 = dot(d, d)
    cos = dot(d, normal) / math.sqrt(r2 * dot(normal, normal))
    return intensity * max(cos, 0.0) / r2


def case_illuminance():
    bad = "CORAY_ERROR_INVALID_ARGUMENT"
    light, intensity = [0.0, 0.0, 2.0], 250.0
    sensors = [([0, 0, 0], [0, 0, 1]), ([1, 0, 0], [0, 0, 1]), ([0.5, -1.5, 0.25], [0, 0, 3]),
               ([2, 1, 0], [-1, 0, 1]), ([0, 0, 0], [0, 0, -1]), ([3, 0, 2], [-1, 0, 0])]
    steps = [{"op": "device_create", "as": "d"},
             {"op": "scene_create", "device": "d", "as": "s"},
             {"op": "illuminance", "scene": "s", "points": [[0, 0, 0]], "normals": [[0, 0, 1]],
              "expect_status": "CORAY_ERROR_INVALID_OPERATION", "expect_message": "has not been committed"},
             {"op": "light_create", "device": "d", "fields": {"type": "omni", "position": light,
                                                               "intensity": intensity}, "as": "l"},
             {"op": "scene_attach_light", "scene": "s", "light": "l"},
             {"op": "scene_commit", "scene": "s"},
             {"op": "illuminance", "scene": "s", "points": [p for p, _ in sensors],
              "normals": [n for _, n in sensors], "seed": 3,
              "expect_lux": [{"value": omni_lux(intensity, light, p, n), "rel": 1e-4} for p, n in sensors],
              "record": "omni"},
             {"op": "illuminance", "scene": "s", "points": [[0, 0, 0], [1, 0, 0]],
              "normals": [[0, 0, 1], [0, 0, 0]], "expect_status": bad, "expect_message": "normal 1 is (0, 0, 0)"},
             {"op": "illuminance", "scene": "s", "points": [[0, "nan", 0]], "normals": [[0, 0, 1]],
              "expect_status": bad, "expect_message": "point 0"},
             {"op": "illuminance", "scene": "s", "points": [], "normals": [], "expect_lux": []}]
    # An opaque quad between the light and the sensor at the origin; the second sensor sees the light.
    steps += [{"op": "geometry_create", "device": "d", "as": "quad"},
              {"op": "geometry_set_vertices", "geometry": "quad",
               "vertices": [[-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]]},
              {"op": "geometry_set_indices", "geometry": "quad", "indices": [[0, 1, 2], [0, 2, 3]]},
              {"op": "geometry_commit", "geometry": "quad"},
              {"op": "instance_create", "device": "d", "geometry": "quad", "as": "i"},
              {"op": "scene_attach_instance", "scene": "s", "instance": "i"},
              {"op": "scene_commit", "scene": "s"},
              {"op": "illuminance", "scene": "s", "points": [[0, 0, 0], [3, 0, 0]], "normals": [[0, 0, 1], [0, 0, 1]],
               "expect_lux": [{"value": 0.0}, {"value": omni_lux(intensity, light, [3, 0, 0], [0, 0, 1]),
                                               "rel": 1e-4}]}]
    # A uniform panorama of radiance Le: E = pi * Le on any sensor with nothing around it.
    le = 2.0
    steps += [{"op": "texture_create_rgba", "device": "d", "width": 8, "height": 4,
               "texels": [[le, le, le, 1]] * 32, "as": "sky"},
              {"op": "scene_create", "device": "d", "as": "env"},
              {"op": "scene_set_environment", "scene": "env", "texture": "sky", "scale": 1, "rotation_degrees": 30,
               "up": [0, 1, 0], "samples": 4096},
              {"op": "scene_commit", "scene": "env"},
              {"op": "illuminance", "scene": "env", "points": [[0, 0, 0], [5, -2, 1]],
               "normals": [[0, 1, 0], [0, 0, -1]],
               "expect_lux": [{"value": math.pi * le, "rel": 0.01}, {"value": math.pi * le, "rel": 0.01}],
               "record": "environment"},
              {"op": "scene_set_environment", "scene": "env", "texture": "sky", "scale": 0.5, "up": [0, 0, 1],
               "samples": 4096},
              {"op": "scene_commit", "scene": "env"},
              {"op": "illuminance", "scene": "env", "points": [[0, 0, 0]], "normals": [[0, 0, 1]],
               "expect_lux": [{"value": 0.5 * math.pi * le, "rel": 0.01}]},
              {"op": "scene_set_environment", "scene": "env", "texture": "sky", "samples": 0, "expect_status": bad,
               "expect_message": "samples"},
              {"op": "scene_set_environment", "scene": "env", "texture": "sky", "up": [0, 0, 0], "expect_status": bad,
               "expect_message": "up"},
              {"op": "scene_set_environment", "scene": "env", "texture": None},
              {"op": "scene_commit", "scene": "env"},
              {"op": "illuminance", "scene": "env", "points": [[0, 0, 0]], "normals": [[0, 1, 0]],
               "expect_lux": [{"value": 0.0}]}]
    write({"name": "illuminance", "description": "coray_illuminance: the cosine law E = I cos(theta) / r^2 of an "
           "omni light, a sensor shadowed by an opaque quad, a uniform panorama (coray_scene_set_environment) giving "
           "pi * Le within 1% at 4096 samples, and errors: before the first commit, a zero normal and a NaN point "
           "named by index, bad environment fields.", "steps": steps})


# ---------------------------------------------------------------------------------
# Goniometric (IES) lights. The expectations come from the photometric web itself,
# evaluated here in double precision: the luminaire frame of coray.h ("Lights": the
# nadir along direction, horizontal angle 0 along edge_u made perpendicular to it),
# type C angles theta = acos(-d.z) and phi = atan2(d.y, d.x) of the direction d in that
# frame, the bilinear candela between the web's angles (0 outside its vertical range),
# E = multiplier * I cos / r^2, and the flux as the exact integral of the bilinear web.

# An asymmetric 0-90 x 0-360 web: every horizontal angle has its own candela (equal
# at the nadir, where all of them meet; 0 on the horizon, so the light has no edge).
WEB_VERTICAL = [0.0, 30.0, 60.0, 90.0]
WEB_HORIZONTAL = [0.0, 90.0, 180.0, 270.0, 360.0]
WEB_CANDELA = [[100.0, 90.0, 50.0, 0.0],   # at horizontal angle 0 (the 0-180 plane, +x of the luminaire)
               [100.0, 140.0, 90.0, 0.0],  # 90
               [100.0, 60.0, 30.0, 0.0],   # 180
               [100.0, 110.0, 70.0, 0.0],  # 270
               [100.0, 90.0, 50.0, 0.0]]   # 360 = 0


def ies_text(vertical, horizontal, candela, tilt="TILT=NONE\n", photometric_type=1, test="conformance web"):
    lines = ["IESNA:LM-63-2002", f"[TEST] {test}", "[MANUFAC] coray conformance"]
    text = "\n".join(lines) + "\n" + tilt
    text += f"1 -1 1 {len(vertical)} {len(horizontal)} {photometric_type} 2 0 0 0\n1 1 20\n"
    text += " ".join(f"{a:g}" for a in vertical) + "\n" + " ".join(f"{a:g}" for a in horizontal) + "\n"
    for row in candela:
        text += " ".join(f"{c:g}" for c in row) + "\n"
    return text


ASYMMETRIC_IES = ies_text(WEB_VERTICAL, WEB_HORIZONTAL, WEB_CANDELA, test="asymmetric web")


def web_candela(theta, phi):
    """The bilinear candela of the web at (theta, phi) in degrees."""
    if theta < WEB_VERTICAL[0] or theta > WEB_VERTICAL[-1]:
        return 0.0
    phi %= 360.0

    def cell(angles, a):
        k = max(i for i in range(len(angles) - 1) if angles[i] <= a)
        return k, (a - angles[k]) / (angles[k + 1] - angles[k])

    v, t = cell(WEB_VERTICAL, theta)
    h, s = cell(WEB_HORIZONTAL, phi)
    row = lambda hh: WEB_CANDELA[hh][v] + t * (WEB_CANDELA[hh][v + 1] - WEB_CANDELA[hh][v])  # noqa: E731
    return row(h) + s * (row(h + 1) - row(h))


def web_flux():
    """The integral of the bilinear web over the sphere (lm per unit multiplier): per
    cell, the phi integral of a bilinear function is the trapezoid (linear in theta),
    and the integral of (a + b theta) sin(theta) is -a cos + b (sin - theta cos)."""
    total = 0.0
    for h in range(len(WEB_HORIZONTAL) - 1):
        dphi = math.radians(WEB_HORIZONTAL[h + 1] - WEB_HORIZONTAL[h])
        for v in range(len(WEB_VERTICAL) - 1):
            t0, t1 = math.radians(WEB_VERTICAL[v]), math.radians(WEB_VERTICAL[v + 1])
            i0 = dphi / 2 * (WEB_CANDELA[h][v] + WEB_CANDELA[h + 1][v])
            i1 = dphi / 2 * (WEB_CANDELA[h][v + 1] + WEB_CANDELA[h + 1][v + 1])
            b = (i1 - i0) / (t1 - t0)
            a = i0 - b * t0
            f = lambda x: -a * math.cos(x) + b * (math.sin(x) - x * math.cos(x))  # noqa: E731
            total += f(t1) - f(t0)
    # A numerical cross-check of the closed form (midpoint rule: 0.1 degree in theta and
    # 1 degree in phi, cells that never straddle a grid angle).
    n_t, n_p = 900, 360
    d_t, d_p = 90.0 / n_t, 360.0 / n_p
    numeric = 0.0
    for i in range(n_t):
        theta = (i + 0.5) * d_t
        numeric += math.sin(math.radians(theta)) * sum(web_candela(theta, (j + 0.5) * d_p) for j in range(n_p))
    numeric *= math.radians(d_t) * math.radians(d_p)
    assert abs(numeric - total) < 1e-5 * total, (numeric, total)
    return total


def luminaire_frame(aim, zero):
    """The rows x, y, z of the luminaire frame in world coordinates: z = -aim, x = zero
    made perpendicular to z, y = z x x."""
    aim, zero = [f32(a) for a in aim], [f32(a) for a in zero]
    n = math.sqrt(dot(aim, aim))
    z = [-a / n for a in aim]
    uz = dot(zero, z)
    x = [zero[k] - uz * z[k] for k in range(3)]
    n = math.sqrt(dot(x, x))
    x = [c / n for c in x]
    return x, cross(z, x), z


def goniometric_lux(multiplier, position, aim, zero, point, normal):
    """E = multiplier * I(theta, phi) * cos / r^2 at point (0 facing away or in the dark)."""
    position, point, normal = [f32(c) for c in position], [f32(c) for c in point], [f32(c) for c in normal]
    d = sub(point, position)
    r2 = dot(d, d)
    r = math.sqrt(r2)
    x, y, z = luminaire_frame(aim, zero)
    lx, ly, lz = dot(d, x) / r, dot(d, y) / r, dot(d, z) / r
    theta = math.degrees(math.acos(max(-1.0, min(1.0, -lz))))
    phi = math.degrees(math.atan2(ly, lx)) % 360.0
    cos = max(0.0, -dot(d, normal) / (r * math.sqrt(dot(normal, normal))))
    return f32(multiplier) * web_candela(theta, phi) * cos / r2


def flux_step(light, value, rel=1e-9, record=None, **extra):
    step = {"op": "light_get_flux", "light": light, "expect_lumens": {"value": value, "rel": rel}}
    if record:
        step["record"] = record
    step.update(extra)
    return step


def case_render_goniometric():
    bad, parse = "CORAY_ERROR_INVALID_ARGUMENT", "CORAY_ERROR_PARSE"
    flux = web_flux()
    with open(os.path.join(HERE, "data", "asymmetric_web.ies"), "w") as f:
        f.write(ASYMMETRIC_IES)
    # Aimed obliquely with a turned 0-degree plane: the frame is neither the identity
    # nor a rotation about one axis, so orientation errors (a swapped or mirrored axis,
    # phi measured the wrong way) change the pixels.
    placed = {"type": "goniometric", "position": [0.4, -0.3, 2.0], "direction": [0.35, 0.25, -1.0],
              "edge_u": [0.3, 1.0, 0.2], "intensity": 1.5}
    moved = {"type": "goniometric", "position": [-0.5, 0.6, 1.5], "direction": [-0.2, 0.1, -1.0],
             "edge_u": [1.0, -1.0, 0.0], "intensity": 2.0}
    steps = lit_plane_steps(lights=())
    steps += [{"op": "light_create_from_ies_data", "device": "d", "data": ASYMMETRIC_IES, "name": "asymmetric.ies",
               "fields": placed, "as": "g"},
              {"op": "light_get", "light": "g", "expect": dict(placed, up=[0, 1, 0], color=[1, 1, 1])},
              flux_step("g", 1.5 * flux, record="flux"),
              {"op": "scene_attach_light", "scene": "s", "light": "g", "expect_id": 0},
              {"op": "scene_commit", "scene": "s"},
              # The same light in a scene without geometry, for sensors anywhere.
              {"op": "scene_create", "device": "d", "as": "e"},
              {"op": "scene_attach_light", "scene": "e", "light": "g", "expect_id": 0},
              {"op": "scene_commit", "scene": "e"}]
    sensors = [([0, 0, 0], [0, 0, 1]), ([1.1, 0.2, 0], [0, 0, 1]), ([2, 1, 0], [0, 0, 1]), ([-1.5, 1.5, 0], [0, 0, 1]),
               ([-1, -2, 0.5], [0, 0, 1]), ([1.5, -1.5, 0], [0, 0, 1]), ([0.5, 1, 1], [0.2, -0.5, 1]),
               ([3, 0, 0], [-1, 0, 0.3]), ([0.4, -0.3, 3], [0, 0, -1]), ([1, 1, 0], [0, 0, -1])]

    def illuminance(light, record=None):
        step = {"op": "illuminance", "scene": "e", "points": [p for p, _ in sensors],
                "normals": [n for _, n in sensors],
                "expect_lux": [{"value": goniometric_lux(light["intensity"], light["position"], light["direction"],
                                                         light["edge_u"], p, n), "rel": 1e-4, "abs": 1e-6}
                               for p, n in sensors]}
        if record:
            step["record"] = record
        return step

    def pixels(light):
        out = []
        for y in range(0, SIZE, 4):
            for x in range(0, SIZE, 4):
                e = goniometric_lux(light["intensity"], light["position"], light["direction"], light["edge_u"],
                                    plane_hit(x, y), [0, 0, 1])
                out.append(luminance_pixel(x, y, 0.8 / math.pi * e, 1e-4, 1e-6))
        return out

    n = SIZE * SIZE
    steps += [illuminance(placed, "lux"),
              render_step(pixels(placed), {"primary_rays": n, "shadow_rays": n}, record="aimed"),
              # Moved, re-aimed and scaled by light_set: the photometry stays.
              {"op": "light_set", "light": "g", "fields": moved},
              {"op": "light_get", "light": "g", "expect": moved},
              flux_step("g", 2.0 * flux),
              illuminance(placed),  # not committed yet
              {"op": "scene_commit", "scene": "e"},
              {"op": "scene_commit", "scene": "s"},
              illuminance(moved, "lux_moved"),
              render_step(pixels(moved), record="moved"),
              # A failed set changes nothing.
              {"op": "light_set", "light": "g", "fields": dict(moved, edge_u=[0.4, -0.2, 2.0]), "expect_status": bad,
               "expect_message": "edge_u = (0.4, -0.2, 2) is parallel to direction = (-0.2, 0.1, -1)"},
              {"op": "light_set", "light": "g", "fields": dict(moved, up=[0, 0, 0]), "expect_status": bad,
               "expect_message": "up = (0, 0, 0) must be non-zero"},
              {"op": "light_get", "light": "g", "expect": dict(moved, up=[0, 1, 0])},
              # Another type and back: the light keeps its web.
              {"op": "light_set", "light": "g", "fields": {"type": "omni", "position": [0, 0, 3], "intensity": 50}},
              flux_step("g", 4 * math.pi * 50),
              {"op": "light_set", "light": "g", "fields": {"type": "goniometric", "position": [0, 0, 3],
                                                          "direction": [0, 0, -1]}},
              {"op": "light_get", "light": "g", "expect": {"type": "goniometric", "intensity": 1,
                                                           "edge_u": [1, 0, 0], "up": [0, 1, 0]}},
              flux_step("g", flux)]
    # From the file (the same text under data/), with the defaults of a NULL desc.
    steps += [{"op": "light_create_from_ies", "device": "d", "path": "data/asymmetric_web.ies", "as": "file"},
              {"op": "light_get", "light": "file", "expect": {"type": "goniometric", "position": [0, 0, 0],
                                                              "direction": [0, -1, 0], "edge_u": [1, 0, 0],
                                                              "up": [0, 1, 0], "intensity": 1}},
              flux_step("file", flux, record="flux_file"),
              {"op": "light_create_from_ies_data", "device": "d", "data": ASYMMETRIC_IES, "as": "unnamed"},
              flux_step("unnamed", flux)]
    # The lamp-tilt table of TILT=INCLUDE is read at the angle between the luminaire's
    # +Z (-direction) and up: 100 cd over the lower hemisphere (2 pi 100 lm) times 1,
    # 0.8 or 0.5 at 0, 45 or 90 degrees.
    tilted = ies_text([0, 90], [0], [[100, 100]], tilt="TILT=INCLUDE\n1\n3\n0 45 90\n1.0 0.8 0.5\n", test="tilt")
    hemisphere = 2 * math.pi * 100
    sideways = {"type": "goniometric", "direction": [0, 0, 1], "edge_u": [1, 0, 0]}
    steps += [{"op": "light_create_from_ies_data", "device": "d", "data": tilted, "name": "tilt.ies",
               "fields": sideways, "as": "tilt"},
              flux_step("tilt", 0.5 * hemisphere, 1e-6, record="flux_tilt_90"),
              {"op": "light_set", "light": "tilt", "fields": dict(sideways, up=[0, 0, -1])},
              flux_step("tilt", hemisphere, 1e-6),
              {"op": "light_set", "light": "tilt", "fields": {"type": "goniometric", "direction": [1, -1, 0],
                                                             "edge_u": [0, 0, 1], "up": [0, 1, 0]}},
              flux_step("tilt", 0.8 * hemisphere, 1e-5)]
    # The flux of every other type (coray.h: coray_light_get_flux), angles as float32.
    ci, co = math.cos(f32(0.2)), math.cos(f32(0.6))
    others = [("omni", {"type": "omni", "intensity": 100}, 4 * math.pi * 100),
              ("spot", {"type": "spot", "intensity": 100, "inner_angle": 0.2, "outer_angle": 0.6},
               2 * math.pi * 100 * ((1 - ci) + (ci - co) / 2)),
              ("directed", {"type": "directed", "intensity": 100, "exponent": 3}, 2 * math.pi * 100 / 4),
              ("linear", {"type": "linear", "intensity": 80}, 4 * math.pi * 80),
              ("disk", {"type": "disk", "intensity": 100}, math.pi * 100),
              ("rectangle", {"type": "rectangle", "intensity": 30}, math.pi * 30)]
    for name, fields, value in others:
        steps += [{"op": "light_create", "device": "d", "fields": fields, "as": name},
                  flux_step(name, value, 1e-12)]
    # Errors: nothing is created, and the messages name the problem.
    type_a = ASYMMETRIC_IES.replace("1 -1 1 4 5 1 2", "1 -1 1 4 5 3 2")
    steps += [{"op": "light_create", "device": "d", "fields": {"type": "parallel", "direction": [0, -1, 0]},
               "as": "sun"},
              flux_step("sun", 0, expect_status="CORAY_ERROR_INVALID_OPERATION", expect_message="a parallel light has no finite luminous flux"),
              {"op": "light_create_from_ies_data", "device": "d", "data": ASYMMETRIC_IES, "fields": {"type": "spot"},
               "as": "never", "expect_status": bad,
               "expect_message": "desc->type = 1: an IES file makes a goniometric light (type 7)"},
              {"op": "light_create_from_ies_data", "device": "d", "data": ASYMMETRIC_IES,
               "fields": {"edge_u": [0, 3, 0]}, "as": "never", "expect_status": bad,
               "expect_message": "edge_u = (0, 3, 0) is parallel to direction = (0, -1, 0)"},
              {"op": "light_create_from_ies_data", "device": "d", "data": ASYMMETRIC_IES,
               "fields": {"intensity": -2}, "as": "never", "expect_status": bad,
               "expect_message": "intensity = -2 must be finite and >= 0"},
              {"op": "light_create_from_ies_data", "device": "d", "data": type_a, "name": "type_a.ies",
               "as": "never", "expect_status": parse,
               "expect_message": "type_a.ies:5: photometric type 3 (type A, polar axis along the length) is not "
                                 "supported"},
              {"op": "light_create_from_ies_data", "device": "d", "data": ASYMMETRIC_IES[:-10], "name": None,
               "as": "never", "expect_status": parse, "expect_message": "ies data:13: the file ends before"},
              {"op": "light_create_from_ies_data", "device": "d",
               "data": ASYMMETRIC_IES.replace("100 60 30", "100 -60 30"), "name": "negative.ies", "as": "never",
               "expect_status": parse,
               "expect_message": "negative.ies:11: candela value -60 at horizontal angle 180, vertical angle 30 is "
                                 "negative"},
              {"op": "light_create_from_ies_data", "device": "d", "data": "", "name": "empty.ies", "as": "never",
               "expect_status": parse, "expect_message": "empty.ies"},
              {"op": "light_create_from_ies_data", "device": "d",
               "data": ASYMMETRIC_IES.replace("TILT=NONE", "TILT=lamp.tlt"), "name": "t.ies", "as": "never",
               "expect_status": parse, "expect_message": "t.ies:4: TILT=lamp.tlt names a separate tilt file"},
              {"op": "light_create_from_ies", "device": "d", "path": "data/no_such_luminaire.ies", "as": "never",
               "expect_status": "CORAY_ERROR_IO", "expect_message": "no_such_luminaire.ies"},
              {"op": "light_create_from_ies", "device": "d", "path": "data/lit_plane.json", "as": "never",
               "expect_status": parse, "expect_message": "lit_plane.json"},
              # No goniometric light without photometry.
              {"op": "light_create", "device": "d", "fields": {"type": "goniometric"}, "as": "never",
               "expect_status": bad, "expect_message": "a goniometric light needs its photometry"},
              {"op": "light_set", "light": "omni", "fields": {"type": "goniometric"}, "expect_status": bad,
               "expect_message": "a goniometric light needs its photometry"},
              {"op": "light_get", "light": "omni", "expect": {"type": "omni", "intensity": 100}},
              flux_step("omni", 4 * math.pi * 100),
              # Dead handles.
              {"op": "release", "handle": "file"},
              flux_step("file", flux, expect_status=bad, expect_message="not a live handle"),
              {"op": "device_create", "as": "gone"},
              {"op": "release", "handle": "gone"},
              {"op": "light_create_from_ies_data", "device": "gone", "data": ASYMMETRIC_IES, "as": "never",
               "expect_status": bad, "expect_message": "not a live handle"},
              {"op": "light_create_from_ies", "device": "gone", "path": "data/asymmetric_web.ies", "as": "never",
               "expect_status": bad, "expect_message": "not a live handle"}]
    write({"name": "render_goniometric", "description": "Goniometric (IES) lights: an asymmetric 0-90 x 0-360 "
           "web given inline (and as data/asymmetric_web.ies), aimed obliquely with a turned 0-degree plane over a "
           "Lambertian plane: illuminance and pixels against multiplier * I(theta, phi) cos / r^2 from the "
           "bilinear web in double precision; light_set moves and re-aims it keeping the photometry (also through "
           "another type and back); the flux as the exact integral of the web, the TILT=INCLUDE factor following "
           "the orientation and up, the flux of every other type; errors: a desc of another type, bad fields, "
           "parse errors (type A, truncated, negative candela, empty, TILT=<file> from memory), a missing file, "
           "goniometric without photometry, the flux of a parallel light, dead handles.", "steps": steps})



# ---------------------------------------------------------------------------------
# Tabulated-BRDF materials. The expectations come from the tables themselves,
# evaluated here in double precision as docs/brdf_format.md defines them: directions in
# the local shading frame (normal +z, tangent dp/du of the texture coordinates made
# perpendicular to the normal, bitangent n x t), theta = acos(z), phi = atan2(y, x) in
# [0, 2 pi), phi_diff = |atan2(cross, dot)| of the xy projections (folded into [0, pi]);
# per axis the cell found by binary search (constant beyond the first and last node),
# multilinear interpolation of the float32 node values; L = f * I cos / r^2.
#
# Tolerances: the renderer's lookup takes its angles from fast acos/atan2 (within 1e-6
# rad of the double-precision angles, docs/brdf_format.md), and the pixel's hit point
# and directions are float32 (a few 1e-7 rad more), so f may differ from the reference
# by up to 2e-6 * (L_0 + L_1 + L_2 [+ L_3]) + 4e-6 * max, L_k the table's largest
# |value step| / |axis step| along axis k: each pixel's abs tolerance is that bound
# times its E, plus rel 1e-5 for the float32 E and products.

TAU32 = 6.2831855  # float32(2 pi), the upper end of a phi axis (the float just above 2 pi)

ISO_AXES = [[0.0, 0.3, 0.65, 1.0, 1.5707964],     # theta_in: irregular
            [0.0, 0.2, 0.45, 0.8, 1.5707964],     # theta_out
            [0.0, 0.7, 1.6, 2.5, 3.1415927]]      # phi_diff, folded: [0, pi]
ANISO_AXES = [[0.0, 0.35, 0.8, 1.5707964],        # theta_in
              [0.0, 1.2, 2.9, 4.4, TAU32],        # phi_in, both ends listed
              [0.0, 0.25, 0.6, 1.5707964],        # theta_out
              [0.0, 1.0, 2.2, 3.6, 5.0, TAU32]]   # phi_out


def channels(v):
    """RGB of one node from a grey value (the channels differ, so a swapped channel shows)."""
    return [v, 0.8 * v + 0.01, 0.5 * v + 0.02]


def iso_value(a, n):
    """A node value of the isotropic table at angles a (theta_in, theta_out, phi_diff),
    indices n: a broad part and a lobe towards phi_diff = pi, irregular in phi_diff, that
    vanishes at theta_in = 0 and theta_out = 0 (where phi_diff is undefined, every
    phi_diff node must agree)."""
    ti, to = a[0], a[1]
    broad = 0.06 + 0.05 * math.cos(2.1 * ti) * (1 - 0.6 * to) + 0.03 * to
    lobe = 0.0 if n[0] == 0 or n[1] == 0 else 0.12 * math.sin(ti) * math.sin(to)
    return broad + lobe * [0.0, 0.1, 0.35, 0.8, 1.0][n[2]]


def aniso_value(a, n):
    """A node value of the anisotropic table at angles a (theta_in, phi_in, theta_out,
    phi_out), indices n: periodic in both phi (the 0 and 2 pi nodes agree), independent
    of phi_in at theta_in = 0 and of phi_out at theta_out = 0."""
    ti, to = a[0], a[2]
    pi_ = 0.0 if n[1] == len(ANISO_AXES[1]) - 1 else a[1]
    po = 0.0 if n[3] == len(ANISO_AXES[3]) - 1 else a[3]
    broad = 0.05 + 0.04 * math.cos(1.7 * ti) + 0.02 * to
    lobe = 0.0 if n[0] == 0 or n[2] == 0 else 0.15 * math.sin(ti + 0.3) * math.sin(to + 0.2)
    q = 0.55 + 0.45 * math.cos(2 * po - 0.8) * (0.6 + 0.4 * math.sin(pi_ + 0.3))
    return broad + lobe * q


def make_table(kind, axes, value, conserves_energy=True):
    """axes and rgb rounded to float32 (as the files store them), nodes in C order;
    value(angles, indices) gives a node's grey value."""
    axes = [[f32(a) for a in axis] for axis in axes]
    rgb = []

    def walk(angles, index):
        if len(angles) == len(axes):
            rgb.append([f32(c) for c in channels(value(angles, index))])
            return
        for n, a in enumerate(axes[len(angles)]):
            walk(angles + [a], index + [n])

    walk([], [])
    table = {"kind": kind, "axes": axes, "rgb": rgb}
    peak = max(max(c) for c in rgb)
    # f <= peak everywhere (the interpolant never exceeds a node), so the albedo (the
    # cosine-weighted integral over the hemisphere) is at most pi * peak < 1.
    assert (math.pi * peak < 0.95) == conserves_energy, peak
    return table


def table_strides(table):
    sizes = [len(a) for a in table["axes"]]
    strides = [1] * len(sizes)
    for k in range(len(sizes) - 2, -1, -1):
        strides[k] = strides[k + 1] * sizes[k + 1]
    return strides


def table_slopes(table):
    """Per axis, the largest |value step| / |axis step| over its cells and channels."""
    strides = table_strides(table)
    sizes = [len(a) for a in table["axes"]]
    slopes = [0.0] * len(sizes)
    for node, rgb in enumerate(table["rgb"]):
        for k, axis in enumerate(table["axes"]):
            i = node // strides[k] % sizes[k]
            if i + 1 < sizes[k]:
                nxt = table["rgb"][node + strides[k]]
                step = max(abs(a - b) for a, b in zip(nxt, rgb))
                slopes[k] = max(slopes[k], step / (axis[i + 1] - axis[i]))
    return slopes


def locate(axis, x):
    """The cell of x by binary search and its weight, constant beyond either end."""
    if x <= axis[0]:
        return 0, 0.0
    if x >= axis[-1]:
        return len(axis) - 2, 1.0
    lo, hi = 0, len(axis) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if axis[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - axis[lo]) / (axis[lo + 1] - axis[lo])


def table_lookup(table, coords):
    """The multilinear interpolant at the axis coordinates, in double."""
    strides = table_strides(table)
    cells = [locate(axis, x) for axis, x in zip(table["axes"], coords)]
    out = [0.0, 0.0, 0.0]
    for corner in range(1 << len(cells)):
        w, node = 1.0, 0
        for k, (i, t) in enumerate(cells):
            upper = (corner >> k) & 1
            w *= t if upper else 1.0 - t
            node += (i + upper) * strides[k]
        for c in range(3):
            out[c] += w * table["rgb"][node][c]
    return out


def brdf_angles(kind, wi, wo):
    """The table coordinates of a direction pair in the local frame (docs/brdf_format.md)."""
    theta = lambda z: math.acos(max(-1.0, min(1.0, z)))  # noqa: E731
    phi = lambda y, x: math.atan2(y, x) % (2 * math.pi)  # noqa: E731
    if kind == "anisotropic":
        return [theta(wi[2]), phi(wi[1], wi[0]), theta(wo[2]), phi(wo[1], wo[0])]
    d = math.atan2(wi[0] * wo[1] - wi[1] * wo[0], wi[0] * wo[0] + wi[1] * wo[1])
    return [theta(wi[2]), theta(wo[2]), abs(d) if kind == "isotropic" else d % (2 * math.pi)]


def table_text(table, name):
    """The text form: every number printed so that it reads back as the same float32."""
    names = {"isotropic": ["theta_in", "theta_out", "phi_diff"],
             "anisotropic": ["theta_in", "phi_in", "theta_out", "phi_out"]}[table["kind"]]
    lines = ["coray_brdf_text 1", "# written by tests/conformance/generate_cases.py", f"kind {table['kind']}",
             f"name {name}"]
    for axis_name, axis in zip(names, table["axes"]):
        lines += [f"axis {axis_name} {len(axis)}", " ".join(f"{a:.9g}" for a in axis)]
    lines.append("data")
    lines += [" ".join(f"{c:.9g}" for c in rgb) for rgb in table["rgb"]]
    return "\n".join(lines + ["end", ""])


def table_binary(table, name):
    """The binary form (docs/brdf_format.md), little-endian."""
    import struct
    kind = {"isotropic": 1, "isotropic_full": 2, "anisotropic": 3}[table["kind"]]
    axes = table["axes"]
    out = b"\x89CBRDF\r\n" + struct.pack("<3I", 1, kind, len(axes)) + struct.pack(f"<{len(axes)}I", *map(len, axes))
    out += struct.pack("<I", len(name)) + name.encode()
    for axis in axes:
        out += struct.pack(f"<{len(axis)}f", *axis)
    for rgb in table["rgb"]:
        out += struct.pack("<3f", *rgb)
    return out


ISO_TABLE = make_table("isotropic", ISO_AXES, iso_value)
ANISO_TABLE = make_table("anisotropic", ANISO_AXES, aniso_value)
ISO_TEXT = table_text(ISO_TABLE, "conformance isotropic")
ANISO_TEXT = table_text(ANISO_TABLE, "conformance anisotropic")
# A small table for the error steps (3 x 2 x 2 nodes of f = 0.2: albedo 0.2 pi).
SMALL_AXES = [[0.0, 0.6, 1.5707964], [0.0, 1.5707964], [0.0, 3.1415927]]
SMALL_TEXT = table_text(make_table("isotropic", SMALL_AXES, lambda a, n: 0.2), "small")


def tabulated_pixel(table, x, y, light, intensity, tangent_angle=0.0, emission=(0.0, 0.0, 0.0), opacity=1.0,
                    background=0.0):
    """The expected RGBA of pixel (x, y) of the plane z = 0 (normal +z, tangent at
    tangent_angle from +x) under an omni light: opacity * (emission + f I cos / r^2) +
    (1 - opacity) * background, with the abs tolerance from the table's slopes."""
    p = plane_hit(x, y)
    light = [f32(c) for c in light]
    to_light, to_eye = sub(light, p), sub([0.0, 0.0, EYE], p)
    r2 = dot(to_light, to_light)
    wi = [c / math.sqrt(r2) for c in to_light]
    wo = [c / math.sqrt(dot(to_eye, to_eye)) for c in to_eye]
    t = [math.cos(tangent_angle), math.sin(tangent_angle), 0.0]
    b = [-t[1], t[0], 0.0]  # n x t
    local = lambda w: [dot(w, t), dot(w, b), w[2]]  # noqa: E731
    f = table_lookup(table, brdf_angles(table["kind"], local(wi), local(wo)))
    e = f32(intensity) * wi[2] / r2
    peak = max(max(c) for c in table["rgb"])
    f_tol = 2e-6 * sum(table_slopes(table)) + 4e-6 * peak
    rgb = [f32(opacity) * (f32(em) + fc * e) + (1 - f32(opacity)) * background for fc, em in zip(f, emission)]
    return {"x": x, "y": y, "rgba": rgb + [1.0], "rel": 1e-5, "abs": f32(opacity) * f_tol * e + 1e-7}


def quad_texcoords(angle):
    """Texture coordinates of QUAD whose dp/du points at angle from +x: (u, v) = the
    vertex turned by -angle, / 20."""
    c, s = math.cos(angle), math.sin(angle)
    return [[(x * c + y * s) / 20, (-x * s + y * c) / 20] for x, y, _ in QUAD]


def case_render_tabulated():
    bad, parse = "CORAY_ERROR_INVALID_ARGUMENT", "CORAY_ERROR_PARSE"
    with open(os.path.join(HERE, "data", "tabulated_isotropic.txt"), "w") as f:
        f.write(ISO_TEXT)
    with open(os.path.join(HERE, "data", "tabulated_anisotropic.cbrdf"), "wb") as f:
        f.write(table_binary(ANISO_TABLE, "conformance anisotropic"))
    # The lamp off the axis, low over the plane: theta_in spans 0 .. 1.07 rad, the view
    # theta_out 0 .. 0.53, phi_diff all of [0, pi], so most cells of the table are seen.
    lamp = {"type": "omni", "position": [0.9, -0.6, 2.2], "intensity": 40}
    lamp_at = [f32(c) for c in lamp["position"]]
    grid = [(x, y) for y in range(0, SIZE, 4) for x in range(0, SIZE, 4)]

    def pixels(table, light, **extra):
        return [tabulated_pixel(table, x, y, light["position"], light["intensity"], **extra) for x, y in grid]

    n = SIZE * SIZE
    steps = lit_plane_steps(lights=(("lamp", lamp),))
    steps += [{"op": "material_create_from_brdf_data", "device": "d", "data": ISO_TEXT, "name": "iso.txt",
               "as": "iso"},
              {"op": "material_get", "material": "iso",
               "expect": {"type": "tabulated", "emission": [0, 0, 0], "opacity": 1, "diffuse_texture": None,
                          "diffuse": [0.8, 0.8, 0.8]}},
              {"op": "geometry_set_material", "geometry": "g", "material": "iso"},
              {"op": "geometry_commit", "geometry": "g"},
              # Not committed yet: the default material.
              render_step([grey_pixel(x, y, lambert(0.8, 40, lamp_at, plane_hit(x, y))) for x, y in grid[::9]]),
              {"op": "scene_commit", "scene": "s"},
              render_step(pixels(ISO_TABLE, lamp), {"primary_rays": n, "shadow_rays": n, "secondary_rays": 0},
                          record="isotropic"),
              # Emission and opacity apply: opacity * (emission + f E) + (1 - opacity) * background.
              {"op": "material_set", "material": "iso",
               "fields": {"type": "tabulated", "emission": [0.02, 0.04, 0.06], "opacity": 0.5}},
              {"op": "material_get", "material": "iso", "expect": {"type": "tabulated", "emission": [0.02, 0.04, 0.06],
                                                                   "opacity": 0.5}},
              {"op": "scene_commit", "scene": "s"},
              render_step(pixels(ISO_TABLE, lamp, emission=(0.02, 0.04, 0.06), opacity=0.5, background=0.25),
                          settings={"background": [0.25, 0.25, 0.25]}, record="emission_opacity"),
              # Another type and back: the material keeps its table.
              {"op": "material_set", "material": "iso", "fields": {"type": "phong", "diffuse": [0.5, 0.5, 0.5]}},
              {"op": "scene_commit", "scene": "s"},
              render_step([grey_pixel(x, y, lambert(0.5, 40, lamp_at, plane_hit(x, y))) for x, y in grid[::7]]),
              {"op": "material_set", "material": "iso", "fields": {"type": "tabulated"}},
              {"op": "scene_commit", "scene": "s"},
              render_step(pixels(ISO_TABLE, lamp)),
              # A texture does not apply to a table: refused, nothing changes.
              {"op": "texture_create_rgba", "device": "d", "width": 1, "height": 1, "texels": [[0.5, 0.5, 0.5, 1]],
               "as": "t"},
              {"op": "material_set", "material": "iso", "fields": {"type": "tabulated", "diffuse_texture": "t"},
               "expect_status": bad, "expect_message": "a tabulated material takes no texture"},
              {"op": "material_get", "material": "iso", "expect": {"type": "tabulated", "diffuse_texture": None,
                                                                   "opacity": 1}},
              {"op": "material_create_from_brdf_data", "device": "d", "data": SMALL_TEXT,
               "fields": {"diffuse_texture": "t"}, "as": "never", "expect_status": bad,
               "expect_message": "a tabulated material takes no texture"}]
    # The same table from the file under data/ (a NULL desc), on the instance (which
    # overrides the geometry's material): the same bits.
    steps += [{"op": "material_create_from_brdf", "device": "d", "path": "data/tabulated_isotropic.txt",
               "as": "iso_file"},
              {"op": "material_get", "material": "iso_file", "expect": {"type": "tabulated", "opacity": 1}},
              {"op": "instance_set_material", "instance": "i", "material": "iso_file"},
              {"op": "scene_commit", "scene": "s"},
              render_step(pixels(ISO_TABLE, lamp), record="isotropic_file")]
    # The anisotropic table on texture coordinates whose dp/du is turned by 35 and then
    # 110 degrees from +x: the tangent turns the highlight.
    moved = {"type": "omni", "position": [-0.7, 0.5, 1.8], "intensity": 30}
    for angle, source, record in [(35.0, "data", "anisotropic"), (110.0, "file", "anisotropic_turned")]:
        a = math.radians(angle)
        if source == "data":
            steps += [{"op": "light_set", "light": "lamp", "fields": moved},
                      {"op": "material_create_from_brdf_data", "device": "d", "data": ANISO_TEXT, "name": None,
                       "fields": {"type": "tabulated"}, "as": "aniso"}]
        else:
            steps += [{"op": "material_create_from_brdf", "device": "d", "path": "data/tabulated_anisotropic.cbrdf",
                       "fields": {}, "as": "aniso_file"}]
        steps += [{"op": "geometry_set_texcoords", "geometry": "g", "texcoords": quad_texcoords(a)},
                  {"op": "geometry_commit", "geometry": "g"},
                  {"op": "instance_set_material", "instance": "i",
                   "material": "aniso" if source == "data" else "aniso_file"},
                  {"op": "scene_commit", "scene": "s"},
                  render_step(pixels(ANISO_TABLE, moved, tangent_angle=a), record=record)]
    # Errors: nothing is created, and the messages name the problem.
    lines = SMALL_TEXT.split("\n")
    assert lines[5] == "0 0.600000024 1.57079637", lines[5]
    decreasing = "\n".join(lines[:5] + ["0 0.6 0.5"] + lines[6:])
    nan_value = SMALL_TEXT.replace("\ndata\n", "\ndata\nnan ", 1)
    hot = table_text(make_table("isotropic", SMALL_AXES, lambda a, n: 0.35, conserves_energy=False), "hot")
    steps += [{"op": "material_create_from_brdf_data", "device": "d", "data": SMALL_TEXT, "fields": {"type": "phong"},
               "as": "never", "expect_status": bad,
               "expect_message": "desc->type = 0: a BRDF table makes a tabulated material (type 3)"},
              {"op": "material_create_from_brdf_data", "device": "d", "data": SMALL_TEXT, "fields": {"type": "mirror"},
               "as": "never", "expect_status": bad, "expect_message": "desc->type = 1"},
              {"op": "material_create_from_brdf_data", "device": "d", "data": SMALL_TEXT, "fields": {"opacity": 2},
               "as": "never", "expect_status": bad, "expect_message": "opacity = 2"},
              {"op": "material_create_from_brdf", "device": "d", "path": "data/tabulated_isotropic.txt",
               "fields": {"type": "dielectric"}, "as": "never", "expect_status": bad,
               "expect_message": "desc->type = 2"},
              {"op": "material_create_from_brdf_data", "device": "d", "data": SMALL_TEXT[:-20], "name": "cut.txt",
               "as": "never", "expect_status": parse,
               "expect_message": "cut.txt:23:21: unexpected end of file, expected an rgb value"},
              {"op": "material_create_from_brdf_data", "device": "d", "data": decreasing, "name": "order.txt",
               "as": "never", "expect_status": parse,
               "expect_message": "order.txt:6:7: axis 0 (theta_in) value 2 = 0.5 is not greater than value 1 = 0.6"},
              {"op": "material_create_from_brdf_data", "device": "d", "data": nan_value, "name": "nan.txt",
               "as": "never", "expect_status": parse, "expect_message": "nan.txt:12:1: rgb value 0 (node 0, r) = nan is not finite"},
              {"op": "material_create_from_brdf_data", "device": "d",
               "data": SMALL_TEXT.replace("axis phi_diff", "axis phi_out"), "name": "axis.txt", "as": "never",
               "expect_status": parse, "expect_message": "table is phi_diff, got 'phi_out'"},
              {"op": "material_create_from_brdf_data", "device": "d", "data": "hello", "name": None, "as": "never",
               "expect_status": parse, "expect_message": "brdf data: not a coray BRDF table"},
              {"op": "material_create_from_brdf_data", "device": "d", "data": "", "name": "empty.txt",
               "as": "never", "expect_status": parse, "expect_message": "empty.txt: not a coray BRDF table"},
              # A table that would create energy: albedo 0.35 pi > 1 + 1e-3 at every incidence.
              {"op": "material_create_from_brdf_data", "device": "d", "data": hot, "name": "hot.txt", "as": "never",
               "expect_status": parse,
               "expect_message": "hot.txt: the table reflects more energy than it receives: directional albedo "
                                 f"{math.pi * f32(0.35):.6g} (channel r)"},
              {"op": "material_create_from_brdf", "device": "d", "path": "data/no_such_table.cbrdf", "as": "never",
               "expect_status": "CORAY_ERROR_IO", "expect_message": "no_such_table.cbrdf"},
              {"op": "material_create_from_brdf", "device": "d", "path": "data/lit_plane.json", "as": "never",
               "expect_status": parse, "expect_message": "lit_plane.json: not a coray BRDF table"},
              # No tabulated material without a table.
              {"op": "material_create", "device": "d", "fields": {"type": "tabulated"}, "as": "never",
               "expect_status": bad, "expect_message": "a tabulated material needs its BRDF table"},
              {"op": "material_create", "device": "d", "fields": {"diffuse": [0.4, 0.4, 0.4]}, "as": "plain"},
              {"op": "material_set", "material": "plain", "fields": {"type": "tabulated"}, "expect_status": bad,
               "expect_message": "a tabulated material needs its BRDF table"},
              {"op": "material_get", "material": "plain", "expect": {"type": "phong", "diffuse": [0.4, 0.4, 0.4]}},
              # Dead handles.
              {"op": "release", "handle": "plain"},
              {"op": "material_set", "material": "plain", "fields": {"type": "tabulated"}, "expect_status": bad,
               "expect_message": "not a live handle"},
              {"op": "device_create", "as": "gone"},
              {"op": "release", "handle": "gone"},
              {"op": "material_create_from_brdf_data", "device": "gone", "data": SMALL_TEXT, "as": "never",
               "expect_status": bad, "expect_message": "not a live handle"},
              {"op": "material_create_from_brdf", "device": "gone", "path": "data/tabulated_isotropic.txt",
               "as": "never", "expect_status": bad, "expect_message": "not a live handle"}]
    write({"name": "render_tabulated", "description": "Tabulated-BRDF materials: an isotropic table (irregular "
           "axes, a lobe towards phi_diff = pi) given inline in the text form (and as data/tabulated_isotropic.txt) "
           "on a plane under an omni light, every 4th pixel against f(wi, wo) I cos / r^2 from the table's "
           "trilinear interpolant in double precision (tolerances from the table's slopes and the 1e-6 rad angle "
           "error of the lookup); emission and opacity; another type and back keeping the table; an anisotropic "
           "table (text inline, binary data/tabulated_anisotropic.cbrdf) on texture coordinates turned by 35 and 110 "
           "degrees, quadrilinear in the local frame of dp/du; errors: a desc of another type or a bad field, "
           "corrupt tables (truncated, decreasing axis, NaN, wrong axis name, not a table, empty), a table with "
           "albedo > 1, a missing file, a texture refused, a tabulated desc on a plain material, dead handles.",
           "steps": steps})


def case_daylight():
    """The NREL SPA test vector (Reda & Andreas 2008, table A4.1): 2003-10-17 12:30:30 local,
    timezone -7, at NREL Golden; the sun light and the sky against the daylight info."""
    bad = "CORAY_ERROR_INVALID_ARGUMENT"
    spa = {"year": 2003, "month": 10, "day": 17, "hour": 12, "minute": 30, "second": 30, "timezone_hours": -7,
           "latitude": 39.742476, "longitude": -105.1786, "elevation_m": 1830.14, "pressure_mbar": 820,
           "temperature_c": 11}
    zenith, azimuth = 50.111622, 194.340241  # the SPA paper's values
    # What coray_daylight_compute gives for spa (the illuminances have no published reference:
    # they fix the library's Kasten-Young and Preetham values; the steps below check the sun
    # light and the sky against them).
    sun_lux, sky_lux = 98923.48208322226, 27523.574749135314
    z, a = math.radians(zenith), math.radians(azimuth)
    zup = dict(spa, up=[0, 0, 1], north=[0, 1, 0])
    horizontal = sun_lux * math.cos(z)  # E_sun cos z
    steps = [{"op": "device_create", "as": "d"},
             {"op": "daylight_compute", "fields": spa,
              "expect": {"zenith_degrees": {"value": zenith, "abs": 1e-3},
                         "azimuth_degrees": {"value": azimuth, "abs": 1e-3},
                         "sun_illuminance_lux": {"value": sun_lux, "rel": 1e-6},
                         "sky_horizontal_lux": {"value": sky_lux, "rel": 1e-3}},
              "record": "spa"},
             # Z up, north +Y: to_sun = (east, north, up) = (sin z sin a, sin z cos a, cos z).
             {"op": "daylight_compute", "fields": zup,
              "expect": {"zenith_degrees": {"value": zenith, "abs": 1e-3},
                         "to_sun": {"value": [math.sin(z) * math.sin(a), math.sin(z) * math.cos(a), math.cos(z)],
                                    "abs": 1e-5}},
              "record": "zup"},
             # The sun as a parallel light: E on a horizontal sensor = E_sun cos z.
             {"op": "light_create_sun", "device": "d", "fields": zup, "as": "sun"},
             {"op": "light_get", "light": "sun", "expect": {"type": "parallel", "intensity": sun_lux,
                                                             "color": [1, 1, 1]}},
             {"op": "scene_create", "device": "d", "as": "s"},
             {"op": "scene_attach_light", "scene": "s", "light": "sun"},
             {"op": "scene_commit", "scene": "s"},
             {"op": "illuminance", "scene": "s", "points": [[0, 0, 0], [3, -2, 1]], "normals": [[0, 0, 1], [0, 0, 1]],
              "expect_lux": [{"value": horizontal, "rel": 1e-4}] * 2, "record": "sun"},
             # The sky alone: its horizontal illuminance (Monte Carlo, 1024 samples) within 3%.
             {"op": "scene_create", "device": "d", "as": "sky"},
             {"op": "scene_set_sky", "scene": "sky", "fields": dict(zup, sky_samples=1024)},
             {"op": "scene_commit", "scene": "sky"},
             {"op": "illuminance", "scene": "sky", "points": [[0, 0, 0], [5, 1, 2]], "normals": [[0, 0, 1], [0, 0, 1]],
              "seed": 7, "expect_lux": [{"value": sky_lux, "rel": 0.03}] * 2, "record": "sky"},
             # At night (2:30 local) the sun is below the horizon: intensity 0.
             {"op": "light_create_sun", "device": "d", "fields": dict(spa, hour=2), "as": "night"},
             {"op": "light_get", "light": "night", "expect": {"type": "parallel", "intensity": 0}},
             # Errors, named.
             {"op": "daylight_compute", "fields": dict(spa, month=13), "expect_status": bad,
              "expect_message": "month = 13"},
             {"op": "light_create_sun", "device": "d", "fields": dict(spa, month=13), "as": "bad_sun",
              "expect_status": bad, "expect_message": "month = 13"},
             {"op": "scene_set_sky", "scene": "sky", "fields": dict(spa, north=[0, 1, 0]), "expect_status": bad,
              "expect_message": "not perpendicular to up"},
             {"op": "daylight_compute", "fields": dict(zup, north=[0, 0.5, 1]), "expect_status": bad,
              "expect_message": "not perpendicular to up"},
             # A released scene.
             {"op": "release", "handle": "sky"},
             {"op": "scene_set_sky", "scene": "sky", "fields": spa, "expect_status": bad,
              "expect_message": "not a live handle"}]
    write({"name": "daylight", "description": "Daylight: the NREL SPA test vector (zenith 50.111622, azimuth "
           "194.340241 within 1e-3 degrees), to_sun in Z-up scene axes, the sun as a parallel light giving "
           "E_sun cos z on a horizontal sensor, the sky (coray_scene_set_sky) giving sky_horizontal_lux within 3%, "
           "no sun at night, and errors: month 13, north not perpendicular to up, a released scene.",
           "steps": steps})


def pixel_to_world_x(px, width=SIZE, height=SIZE, fov=45.0):
    """World x on the plane z = 0 seen at continuous pixel column px (0 = the left edge)."""
    tan_h = math.tan(math.radians(fov) / 2)
    return EYE * (2 * px / width - 1) * tan_h * width / height


def pixel_to_world_y(py, width=SIZE, height=SIZE, fov=45.0):
    """World y on the plane z = 0 seen at continuous pixel row py (0 = the top edge)."""
    return EYE * (1 - 2 * py / height) * math.tan(math.radians(fov) / 2)


def case_render_adaptive_aa():
    """An emissive half-plane (x >= the edge, which runs through pixel column 20 a
    quarter pixel in) and a wire 0.1 pixel thin between pixel centres, on black, in
    every anti-aliasing mode. One 33 x 33 tile: the visibility map holds S x S samples
    per pixel plus a one-sample ring, (33 S + 2)^2 id-only rays."""
    emission = 10.0
    edge = pixel_to_world_x(20.25)
    wire_top, wire_bottom = pixel_to_world_y(8.1), pixel_to_world_y(8.2)  # row 8's centre is 8.5: missed
    wire_left, wire_right = pixel_to_world_x(2.0), pixel_to_world_x(15.0)
    steps = [{"op": "device_create", "config": "", "as": "d"},
             {"op": "material_create", "device": "d", "fields": {"diffuse": [0, 0, 0], "specular": [0, 0, 0],
                                                                 "emission": [emission] * 3}, "as": "glow"},
             {"op": "geometry_create", "device": "d", "as": "half"},
             {"op": "geometry_set_vertices", "geometry": "half",
              "vertices": [[edge, -10, 0], [10, -10, 0], [10, 10, 0], [edge, 10, 0]]},
             {"op": "geometry_set_indices", "geometry": "half", "indices": [[0, 1, 2], [0, 2, 3]]},
             {"op": "geometry_set_material", "geometry": "half", "material": "glow"},
             {"op": "geometry_commit", "geometry": "half"},
             {"op": "geometry_create", "device": "d", "as": "wire"},
             {"op": "geometry_set_vertices", "geometry": "wire",
              "vertices": [[wire_left, wire_bottom, 0], [wire_right, wire_bottom, 0], [wire_right, wire_top, 0],
                           [wire_left, wire_top, 0]]},
             {"op": "geometry_set_indices", "geometry": "wire", "indices": [[0, 1, 2], [0, 2, 3]]},
             {"op": "geometry_set_material", "geometry": "wire", "material": "glow"},
             {"op": "geometry_commit", "geometry": "wire"},
             {"op": "instance_create", "device": "d", "geometry": "half", "as": "half_i"},
             {"op": "instance_create", "device": "d", "geometry": "wire", "as": "wire_i"},
             {"op": "scene_create", "device": "d", "as": "s"},
             {"op": "scene_attach_instance", "scene": "s", "instance": "half_i", "expect_id": 0},
             {"op": "scene_attach_instance", "scene": "s", "instance": "wire_i", "expect_id": 1},
             {"op": "scene_commit", "scene": "s"},
             {"op": "camera_create", "device": "d", "fields": {}, "as": "c"},
             {"op": "framebuffer_create", "device": "d", "width": SIZE, "height": SIZE, "as": "fb"}]
    n = SIZE * SIZE
    inside, outside, on_edge, on_wire, below_wire = (25, 16), (19, 16), (20, 16), (5, 8), (5, 20)

    def at(p, value, abs_tol=1e-6, rel=1e-6):  # luminance: a miss has alpha 0
        return luminance_pixel(p[0], p[1], value, rel, abs_tol)

    # Off: one ray through each pixel centre whatever samples_per_pixel says; the wire
    # between centres is missed.
    steps.append(render_step([at(inside, emission), at(outside, 0.0), at(on_edge, emission), at(on_wire, 0.0)],
                             {"primary_rays": n, "visibility_rays": 0, "refined_pixels": 0},
                             settings={"aa_mode": "off", "samples_per_pixel": 16}))
    # Uniform 16: 4 x 4 stratified jitter, N-rooks in x: 4 of 16 samples lie left of the edge.
    steps.append(render_step([at(inside, emission), at(outside, 0.0), at(on_edge, 0.75 * emission, 0.02 * emission)],
                             {"primary_rays": 16 * n, "visibility_rays": 0, "refined_pixels": 0},
                             settings={"aa_mode": "uniform", "samples_per_pixel": 16, "seed": 5}))
    # Adaptive: flat pixels are exact from their corners; the edge pixel is its coverage;
    # the wire is caught by the visibility map and refined (its coverage is 0.1).
    for mode, S in (("adaptive", 4), ("adaptive_high", 6)):
        corners = (SIZE + 1) * (SIZE + 1)
        # Refined: the edge column and the wire's row (and neighbours the map may flag).
        # Each refined pixel adds at most 4 level-2 rays and 30 zigzag points.
        steps.append(render_step(
            [at(inside, emission), at(outside, 0.0), at(below_wire, 0.0),
             at(on_edge, 0.75 * emission, 0.05 * emission), at(on_wire, 0.1 * emission, 0.05 * emission)],
            {"visibility_rays": (SIZE * S + 2) ** 2, "refined_pixels": [SIZE + 13, 3 * SIZE + 3 * 15],
             "primary_rays": [corners, corners + (3 * SIZE + 3 * 15) * 34]},
            settings={"aa_mode": mode, "seed": 5}, record=mode))
    steps.append(render_step([], settings={"aa_mode": "bogus"}, expect_status="CORAY_ERROR_INVALID_ARGUMENT",
                             expect_message="aa_mode"))
    # Scene files choose the mode with render.aa.
    steps += [{"op": "scene_load", "device": "d", "path": "data/aa_adaptive_high.json", "as": "loaded",
               "expect_settings": {"aa_mode": "adaptive_high", "samples_per_pixel": 1}},
              {"op": "scene_load", "device": "d", "path": "data/bad_aa_mode.json", "as": "never",
               "expect_status": "CORAY_ERROR_PARSE",
               "expect_message": "/render/aa: expected one of \"uniform\", \"off\", \"adaptive\", "
                                 "\"adaptive_high\", got \"supersample\""}]
    write({"name": "render_adaptive_aa", "description": "Anti-aliasing modes on an emissive half-plane edge and a "
           "0.1-pixel wire: off ignores samples_per_pixel and misses the wire; uniform 16 gives the edge's "
           "coverage; the adaptive modes give exact flat pixels, the edge's coverage and the wire's, with the "
           "visibility-map rays and refined pixels counted; an unknown mode is refused; scene files set the mode "
           "(render.aa) and the loader refuses an unknown one.", "steps": steps})


def case_build_quality():
    """One mesh at each build quality, as a geometry and as a scene property: the same
    rays give the same hits (one brute-force expectation for all three levels), the
    getters and the info structs read back what was set, CORAY_SCENE_DYNAMIC builds the
    top level at low, bad values are refused and leave the previous one, and scene
    files set the levels ("build_quality")."""
    rng = random.Random(20261214)
    sv, si = icosphere(2)
    c, s = math.cos(0.5), math.sin(0.5)
    insts = [("a", "sphere", None), ("b", "sphere", [c, -s, 0, 1.2, s, c, 0, 0.3, 0, 0, 1, 0]),
             ("c", "sphere", [0.5, 0, 0, -0.8, 0, 1.5, 0, 0, 0, 0, 1, 0.6])]
    w = world([("sphere", sv, si, ())], insts)
    rays, exp = random_rays(rng, 48, w, (0, 0, 0), 2.0)
    occluded = [not e.get("miss", False) for e in exp]
    steps = [{"op": "device_create", "as": "d"},
             {"op": "geometry_create", "device": "d", "as": "sphere"},
             {"op": "geometry_get_build_quality", "geometry": "sphere", "expect": "medium"},
             {"op": "geometry_set_vertices", "geometry": "sphere", "vertices": sv},
             {"op": "geometry_set_indices", "geometry": "sphere", "indices": si},
             {"op": "scene_create", "device": "d", "as": "s"},
             {"op": "scene_get_build_quality", "scene": "s", "expect": "medium"}]
    for k, (name, gname, m) in enumerate(insts):
        steps.append({"op": "instance_create", "device": "d", "geometry": gname, "as": name})
        if m is not None:
            steps.append({"op": "instance_set_transform", "instance": name, "transform": m})
        steps.append({"op": "scene_attach_instance", "scene": "s", "instance": name, "expect_id": k})
    for k, level in enumerate(("low", "medium", "high"), 1):
        steps += [{"op": "geometry_set_build_quality", "geometry": "sphere", "quality": level},
                  {"op": "geometry_get_build_quality", "geometry": "sphere", "expect": level},
                  {"op": "geometry_commit", "geometry": "sphere"},
                  {"op": "geometry_info", "geometry": "sphere",
                   "expect": {"build_quality": level, "build_count": k, "triangle_count": len(si)}},
                  {"op": "scene_set_build_quality", "scene": "s", "quality": level},
                  {"op": "scene_get_build_quality", "scene": "s", "expect": level},
                  {"op": "scene_commit", "scene": "s"},
                  {"op": "scene_info", "scene": "s", "expect": {"top_build_quality": level, "commit_count": k}},
                  {"op": "intersect_stream", "scene": "s", "rays": rays, "expect_hits": exp, "record": level},
                  {"op": "occluded_stream", "scene": "s", "rays": rays, "expect_occluded": occluded}]
    steps += [
        # The level is set, not built, until the next commit.
        {"op": "geometry_set_build_quality", "geometry": "sphere", "quality": "low"},
        {"op": "geometry_info", "geometry": "sphere", "expect": {"build_quality": "high"}},
        {"op": "geometry_set_build_quality", "geometry": "sphere", "quality": "high"},
        # DYNAMIC: the top level at low whatever the property says, which reads back unchanged.
        {"op": "scene_set_flags", "scene": "s", "flags": ["dynamic"]},
        {"op": "scene_commit", "scene": "s"},
        {"op": "scene_info", "scene": "s", "expect": {"top_build_quality": "low"}},
        {"op": "scene_get_build_quality", "scene": "s", "expect": "high"},
        {"op": "intersect_stream", "scene": "s", "rays": rays, "expect_hits": exp},
        {"op": "scene_set_flags", "scene": "s", "flags": []},
        {"op": "scene_commit", "scene": "s"},
        {"op": "scene_info", "scene": "s", "expect": {"top_build_quality": "high"}},
        # Bad values are named and leave the previous level.
        {"op": "geometry_set_build_quality", "geometry": "sphere", "quality": "ultra",
         "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "quality = 1073741824 is not a CorayBuildQuality (0 low, 1 medium, 2 high)"},
        {"op": "geometry_get_build_quality", "geometry": "sphere", "expect": "high"},
        {"op": "scene_set_build_quality", "scene": "s", "quality": "ultra",
         "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "quality = 1073741824 is not a CorayBuildQuality"},
        {"op": "scene_get_build_quality", "scene": "s", "expect": "high"},
        # Scene files: the top level's build_quality, and each mesh's.
        {"op": "scene_load", "device": "d", "path": "data/build_quality.json", "as": "loaded"},
        {"op": "scene_get_build_quality", "scene": "loaded", "expect": "high"},
        {"op": "scene_info", "scene": "loaded", "expect": {"top_build_quality": "high", "instance_count": 2}},
        {"op": "scene_load", "device": "d", "path": "data/bad_build_quality.json", "as": "never",
         "expect_status": "CORAY_ERROR_PARSE",
         "expect_message": "/meshes/0/build_quality: expected one of \"low\", \"medium\", \"high\", got \"best\""}]
    write({"name": "build_quality", "description": "Build quality levels (low, medium, high) of a geometry's "
           "kd-tree and a scene's top level: the same rays give the same hits (one brute-force expectation) at "
           "every level, the getters and info read back the level set and built, CORAY_SCENE_DYNAMIC builds the "
           "top level at low, bad values are refused naming the value and keep the previous level, and scene "
           "files set the levels.", "steps": steps})


def case_triangle_tests(rng):
    """The default triangle test is watertight: rays aimed exactly at the shared
    diagonal of each face of a box far from the origin, at its shared edges and at its
    corners all hit, as single rays, packets and a stream. CORAY_SCENE_FAST_TRIANGLES
    (the projection test) still finds clear hits; it cannot be combined with ROBUST.
    Vertices beyond CORAY_MAX_COORDINATE (2^60) are refused at commit, naming the entry;
    a triangle just inside it is hit with a finite normal; an instance transform that
    takes it beyond is refused at the scene commit."""
    c = 1.0e6
    bv, bi = box(c - 1.0, c + 1.0)
    rays, expects = [], []
    # A point on a shared edge or at a corner of the box, approached from outside.
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    for a, b, cc, d in faces:
        for s_ in (0.25, 0.5, 0.8125):  # exactly representable: the point lies on the float diagonal
            p = [f32(bv[a][k] + s_ * (bv[cc][k] - bv[a][k])) for k in range(3)]
            centre = [c, c, c]
            out = [p[k] - centre[k] for k in range(3)]
            org = [f32(p[k] + 3.0 * out[k] + 0.375 * (k - 1)) for k in range(3)]
            d_ = [f32(p[k] - org[k]) for k in range(3)]
            rays.append(ray_json(org, d_))
    for corner in (0, 3, 5, 6, 7):
        p = bv[corner]
        org = [f32(p[k] + 2.0 * (p[k] - c)) for k in range(3)]
        rays.append(ray_json(org, [f32(p[k] - org[k]) for k in range(3)]))
    for r in rays:
        h = brute_force([(0, 0, bv, bi, IDENTITY, False)], ray_native(r))
        assert h, "an edge ray must hit the closed box"
        expects.append({"t": h[0][0], "t_tol": 1e-5, "geometry_id": 0, "instance_id": 0})
    steps = scene_steps([("box", bv, bi, ())], [("i", "box", None)])
    steps.append({"op": "intersect_stream", "scene": "s", "rays": rays, "expect_hits": expects})
    for k, r in enumerate(rays):
        steps.append({"op": "intersect1", "scene": "s", "ray": r, "expect_hit": expects[k]})
    for width in (4, 8, 16):
        steps.append({"op": "intersect_packet", "scene": "s", "width": width, "rays": rays[:width],
                      "valid": [True] * width, "expect_hits": expects[:width]})
    steps.append({"op": "occluded_stream", "scene": "s", "rays": rays, "expect_occluded": [True] * len(rays)})
    # The projection test on request: clear hits (face centres) are found.
    centre_ray = ray_json((c, c, c - 5.0), (0.0625, 0.125, 1.0))
    h = brute_force([(0, 0, bv, bi, IDENTITY, False)], ray_native(centre_ray))
    centre_hit = hit_expect(h[0])
    steps += [{"op": "scene_set_flags", "scene": "s", "flags": ["robust", "fast_triangles"],
               "expect_status": "CORAY_ERROR_INVALID_ARGUMENT", "expect_message": "asks for both"},
              {"op": "scene_set_flags", "scene": "s", "flags": ["fast_triangles"]},
              {"op": "scene_commit", "scene": "s"},
              {"op": "intersect1", "scene": "s", "ray": centre_ray, "expect_hit": centre_hit},
              {"op": "intersect_stream", "scene": "s", "rays": [centre_ray], "expect_hits": [centre_hit]},
              {"op": "scene_set_flags", "scene": "s", "flags": ["robust"]},
              {"op": "scene_commit", "scene": "s"},
              {"op": "intersect1", "scene": "s", "ray": rays[1], "expect_hit": expects[1]}]
    # Magnitudes: 2^61 refused, 2^59 accepted and hit with a finite normal.
    big = 2.0 ** 61
    near = 2.0 ** 59
    steps += [{"op": "geometry_create", "device": "d", "as": "far"},
              {"op": "geometry_set_vertices", "geometry": "far",
               "vertices": [[0, 0, 0], [1, 0, 0], [0, big, 0]]},
              {"op": "geometry_set_indices", "geometry": "far", "indices": [[0, 1, 2]]},
              {"op": "geometry_commit", "geometry": "far", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
               "expect_message": "vertex buffer entry 2 has y = 2.30584e+18, beyond CORAY_MAX_COORDINATE"},
              {"op": "geometry_info", "geometry": "far", "expect": {"committed": 0}},
              {"op": "geometry_set_vertices", "geometry": "far",
               "vertices": [[near, near, near], [-near, near, near], [near, -near, near]]},
              {"op": "geometry_commit", "geometry": "far"},
              {"op": "instance_create", "device": "d", "geometry": "far", "as": "fi"},
              {"op": "scene_create", "device": "d", "as": "fs"},
              {"op": "scene_attach_instance", "scene": "fs", "instance": "fi", "expect_id": 0}]
    far_ray = ray_json((near / 2, near / 4, 0.0), (0.0, 0.0, 1.0))
    fh = brute_force([(0, 1, [[near, near, near], [-near, near, near], [near, -near, near]], [[0, 1, 2]],
                       IDENTITY, False)], ray_native(far_ray))
    far_expect = hit_expect(fh[0])
    far_expect["t_tol"] = 1e-6
    steps += [{"op": "scene_commit", "scene": "fs"},
              {"op": "intersect1", "scene": "fs", "ray": far_ray, "expect_hit": far_expect},
              {"op": "intersect_stream", "scene": "fs", "rays": [far_ray], "expect_hits": [far_expect]}]
    # An instance transform that takes the mesh beyond the bound is refused at the
    # scene commit (naming the instance); the previous state stays.
    steps += [{"op": "instance_set_transform", "instance": "fi", "transform": [4, 0, 0, 0, 0, 4, 0, 0, 0, 0, 4, 0]},
              {"op": "scene_commit", "scene": "fs", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
               "expect_message": "instance 0 (geometry 1): its transform puts the mesh's bounds at x = -2.30584e+18, "
                                 "beyond CORAY_MAX_COORDINATE"},
              {"op": "intersect1", "scene": "fs", "ray": far_ray, "expect_hit": far_expect}]
    write({"name": "triangle_tests", "description": case_triangle_tests.__doc__.replace("\n    ", " ").strip(),
           "steps": steps})


def case_scene_objects():
    """coray_scene_get_instance and coray_scene_get_light: a new handle to an attached
    instance or light, also after the caller released its own, and of a loaded scene;
    changes through it show at the next commit; an id not attached is refused, naming
    it; releasing the obtained handle leaves the attachment."""
    bv, bi = box(-1.0, 1.0)
    steps = scene_steps([("box", bv, bi, ())], [("a", "box", None), ("b", "box", [1, 0, 0, 5, 0, 1, 0, 0, 0, 0, 1, 0])])
    probe = ray_json((5.2, 0.3, -5), (0, 0, 1))
    moved = ray_json((5.2, 3.3, -5), (0, 0, 1))
    steps += [
        {"op": "release", "handle": "b"},
        {"op": "scene_get_instance", "scene": "s", "id": 1, "as": "b2"},
        {"op": "intersect1", "scene": "s", "ray": probe, "expect_hit": {"t": 4.0, "instance_id": 1}},
        {"op": "instance_set_transform", "instance": "b2", "transform": [1, 0, 0, 5, 0, 1, 0, 3, 0, 0, 1, 0]},
        # Pending until the commit.
        {"op": "intersect1", "scene": "s", "ray": probe, "expect_hit": {"t": 4.0, "instance_id": 1}},
        {"op": "scene_commit", "scene": "s"},
        {"op": "intersect1", "scene": "s", "ray": probe, "expect_hit": {"miss": True}},
        {"op": "intersect1", "scene": "s", "ray": moved, "expect_hit": {"t": 4.0, "instance_id": 1, "geometry_id": 0}},
        {"op": "scene_get_instance", "scene": "s", "id": 2, "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "instance_id = 2 is not attached to this scene", "as": "none"},
        {"op": "release", "handle": "b2"},
        {"op": "scene_commit", "scene": "s"},
        {"op": "intersect1", "scene": "s", "ray": moved, "expect_hit": {"t": 4.0, "instance_id": 1}},
        {"op": "scene_detach_instance", "scene": "s", "id": 0},
        {"op": "scene_get_instance", "scene": "s", "id": 0, "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "instance_id = 0 is not attached to this scene", "as": "gone"},
        # Lights.
        {"op": "light_create", "device": "d", "fields": {"type": "omni", "position": [0, 3, 0], "intensity": 10},
         "as": "l"},
        {"op": "scene_attach_light", "scene": "s", "light": "l", "expect_id": 0},
        {"op": "release", "handle": "l"},
        {"op": "scene_get_light", "scene": "s", "id": 0, "as": "l2"},
        {"op": "light_get", "light": "l2", "expect": {"type": "omni", "position": [0, 3, 0], "intensity": 10}},
        {"op": "light_set", "light": "l2", "fields": {"type": "omni", "position": [0, 4, 0], "intensity": 20}},
        {"op": "scene_get_light", "scene": "s", "id": 0, "as": "l3"},
        {"op": "light_get", "light": "l3", "expect": {"position": [0, 4, 0], "intensity": 20}},
        {"op": "scene_get_light", "scene": "s", "id": 1, "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "light_id = 1 is not attached to this scene", "as": "none2"},
        {"op": "release", "handle": "l2"},
        {"op": "scene_commit", "scene": "s"},
        # A loaded scene's instance and light (data/lit_box.json: one box, one omni light).
        {"op": "scene_load", "device": "d", "path": "data/lit_box.json", "as": "ls"},
        {"op": "scene_get_instance", "scene": "ls", "id": 0, "as": "li"},
        {"op": "intersect1", "scene": "ls", "ray": ray_json((0.2, 0.3, -5), (0, 0, 1)),
         "expect_hit": {"t": 4.0, "instance_id": 0}},
        {"op": "instance_set_transform", "instance": "li", "transform": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 2]},
        {"op": "scene_commit", "scene": "ls"},
        {"op": "intersect1", "scene": "ls", "ray": ray_json((0.2, 0.3, -5), (0, 0, 1)),
         "expect_hit": {"t": 6.0, "instance_id": 0}},
        {"op": "scene_get_light", "scene": "ls", "id": 0, "as": "ll"},
        {"op": "light_get", "light": "ll", "expect": {"type": "omni", "position": [0, 3, 2], "intensity": 50}},
    ]
    write({"name": "scene_objects", "description": case_scene_objects.__doc__.replace("\n    ", " ").strip(),
           "steps": steps})


def case_sun_disk():
    """A parallel light with a disk (angular_radius, limb_darkening) and the sun's default disk: the penumbra of
    a straight edge seen by sensors facing the sun against the circular segment (uniform disk) and the
    limb-darkened profile integrated over strips, exactly dark and fully lit outside it, the point light (r = 0)
    unchanged, the fields through get, and errors naming the value."""
    bad = "CORAY_ERROR_INVALID_ARGUMENT"
    r = math.radians(0.2666)
    e = math.radians(40.0)
    h = 100.0
    edge_x = h / math.tan(e)  # the geometric shadow's edge on the ground is x = 0
    to_sun = [math.cos(e), 0.0, math.sin(e)]
    direction = [-c for c in to_sun]
    intensity = 1000.0

    def beta(x):  # the edge's angular distance from the sun's centre seen from (x, 0, 0)
        xr = x - edge_x
        return math.asin((h * to_sun[0] + xr * to_sun[2]) / math.hypot(h, xr))

    def x_at(t):  # the ground point whose edge is at t = tan(beta) / tan(r) disk radii
        b = math.atan(t * math.tan(r))
        lo, hi = edge_x - h / math.tan(e - 3 * r), edge_x - h / math.tan(e + 3 * r)
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if beta(mid) < b:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    def segment(t):
        t = max(-1.0, min(1.0, t))
        return 0.5 + (t * math.sqrt(1 - t * t) + math.asin(t)) / math.pi

    def limb(t, u, n=20000):  # Simpson over strips: 2 (1 - u) sqrt(1 - x^2) + u pi / 2 (1 - x^2)
        t = max(-1.0, min(1.0, t))
        strip = lambda x: 2 * (1 - u) * math.sqrt(max(1 - x * x, 0)) + u * math.pi / 2 * max(1 - x * x, 0)
        step = (1 + t) / n
        total = strip(-t) + strip(1.0) + sum(strip(-t + i * step) * (4 if i % 2 else 2) for i in range(1, n))
        return total * step / 3 / (math.pi * (1 - u / 3))

    ts = [-1.2, -0.6, 0.0, 0.6, 1.2]
    points = [[x_at(t), 0.0, 0.0] for t in ts]
    normals = [to_sun] * len(ts)
    # 1024 samples: each sensor's fraction within 0.015 of I (4.5 times the stated RMS 0.6 N^-0.75, sun_disk_test);
    # outside the penumbra exactly 0, or every sample (its cos(gamma) >= cos(r): rel 2e-5).
    def lux_expect(fraction_of):
        out = []
        for t in ts:
            if t < -1:
                out.append({"value": 0.0})
            elif t > 1:
                out.append({"value": intensity, "rel": 1e-4})
            else:
                out.append({"value": intensity * fraction_of(t), "abs": 0.015 * intensity})
        return out
    x0, x1 = edge_x - 20.0, edge_x
    disk = {"type": "parallel", "direction": direction, "intensity": intensity, "angular_radius": r, "samples": 1024}
    steps = [{"op": "device_create", "as": "d"},
             {"op": "geometry_create", "device": "d", "as": "edge"},
             {"op": "geometry_set_vertices", "geometry": "edge",
              "vertices": [[x0, -20, h], [x1, -20, h], [x1, 20, h], [x0, 20, h]]},
             {"op": "geometry_set_indices", "geometry": "edge", "indices": [[0, 1, 2], [0, 2, 3]]},
             {"op": "geometry_commit", "geometry": "edge"},
             {"op": "instance_create", "device": "d", "geometry": "edge", "as": "i"},
             {"op": "scene_create", "device": "d", "as": "s"},
             {"op": "scene_attach_instance", "scene": "s", "instance": "i"},
             {"op": "light_create", "device": "d", "fields": disk, "as": "sun"},
             {"op": "light_get", "light": "sun", "expect": {"type": "parallel", "angular_radius": r,
                                                             "limb_darkening": 0, "samples": 1024}},
             {"op": "scene_attach_light", "scene": "s", "light": "sun"},
             {"op": "scene_commit", "scene": "s"},
             {"op": "illuminance", "scene": "s", "points": points, "normals": normals, "seed": 5,
              "expect_lux": lux_expect(segment), "record": "penumbra"},
             # Limb darkening 0.6: the profile integrated numerically.
             {"op": "light_set", "light": "sun", "fields": dict(disk, limb_darkening=0.6)},
             {"op": "light_get", "light": "sun", "expect": {"limb_darkening": 0.6}},
             {"op": "scene_commit", "scene": "s"},
             {"op": "illuminance", "scene": "s", "points": points, "normals": normals, "seed": 5,
              "expect_lux": lux_expect(lambda t: limb(t, 0.6)), "record": "penumbra_limb"},
             # r = 0: the parallel light of one direction, its hard edge at x = 0 and E = I cos(theta).
             {"op": "light_set", "light": "sun", "fields": dict(disk, angular_radius=0)},
             {"op": "scene_commit", "scene": "s"},
             {"op": "illuminance", "scene": "s", "points": [[-0.05, 0, 0], [0.05, 0, 0]],
              "normals": [[0, 0, 1], [0, 0, 1]], "seed": 5,
              "expect_lux": [{"value": 0.0}, {"value": intensity * math.sin(e), "rel": 1e-6}], "record": "point"},
             # The sun's disk by default.
             {"op": "light_create_sun", "device": "d", "fields": {"latitude": 45}, "as": "day"},
             {"op": "light_get", "light": "day", "expect": {"type": "parallel", "angular_radius": 0.0046505,
                                                             "limb_darkening": 0, "samples": 16}},
             {"op": "light_create_sun", "device": "d", "fields": {"latitude": 45, "sun_angular_radius_degrees": 0,
                                                                  "sun_limb_darkening": 0.6}, "as": "hard"},
             {"op": "light_get", "light": "hard", "expect": {"angular_radius": 0, "limb_darkening": 0.6}},
             # Errors, naming the value.
             {"op": "light_create", "device": "d", "fields": dict(disk, angular_radius=-0.1), "as": "x",
              "expect_status": bad, "expect_message": "angular_radius = -0.1 rad (-5.729578 deg) is outside [0, pi/2)"},
             {"op": "light_create", "device": "d", "fields": dict(disk, angular_radius=math.pi / 2), "as": "x",
              "expect_status": bad, "expect_message": "is outside [0, pi/2)"},
             {"op": "light_create", "device": "d", "fields": dict(disk, angular_radius="nan"), "as": "x",
              "expect_status": bad, "expect_message": "angular_radius = nan rad"},
             {"op": "light_set", "light": "sun", "fields": dict(disk, limb_darkening=1.5),
              "expect_status": bad, "expect_message": "limb_darkening = 1.5 is outside [0, 1]"},
             {"op": "light_set", "light": "sun", "fields": dict(disk, samples=0),
              "expect_status": bad, "expect_message": "samples = 0 is outside [1, 4096]"},
             {"op": "light_create_sun", "device": "d", "fields": {"sun_angular_radius_degrees": 90}, "as": "x",
              "expect_status": bad, "expect_message": "sun_angular_radius_degrees = 90 is outside [0, 90)"},
             {"op": "light_create_sun", "device": "d", "fields": {"sun_limb_darkening": -1}, "as": "x",
              "expect_status": bad, "expect_message": "sun_limb_darkening = -1 is outside [0, 1]"}]
    write({"name": "sun_disk", "description": "A parallel light with a disk (angular_radius 0.2666 deg, 1024 "
           "samples): behind a straight edge 100 m up, sensors facing the sun receive the circular segment's fraction "
           "of I (uniform disk) or the numerically integrated limb-darkened profile (limb_darkening 0.6) within 1.5% "
           "of I, exactly 0 before the penumbra and I (rel 1e-4) after it; r = 0 keeps the hard edge and E = I cos "
           "theta; coray_light_create_sun's default disk 0.26645 deg and its 0; errors for r < 0, r >= pi/2, NaN, "
           "limb darkening outside [0, 1], samples 0, the daylight fields.",
           "steps": steps})


def case_packet_arrays():
    """Arrays of 16-ray packets (coray_intersect/occluded_packets16): camera-like rays
    from one eye in one direction octant, so that a run of four packets is traced as
    one frustum, and a leftover packet traced alone."""
    bv, bi = box(-1.0, 1.0)
    c, s = math.cos(0.5), math.sin(0.5)
    turned = [f32(x) for x in [c, 0, s, 3.0, 0, 1, 0, 0.5, -s, 0, c, 0.25]]  # about y, moved +x
    geoms = [("box", bv, bi, ())]
    insts = [("i0", "box", None), ("i1", "box", turned)]
    steps = scene_steps(geoms, insts)
    w = world(geoms, insts)
    eye = [-2.5, -2.25, -8.0]  # every target lies at larger x, y and z: one octant

    def stable_first(r):
        # The brute-force answer, if rays nudged a little either way agree with it
        # (no near tie, no grazed edge), else None.
        h, ok = safe_first(brute_force(w, ray_native(r)))
        if not ok:
            return False, None
        for k in range(3):
            for sign in (-1, 1):
                d = list(r["dir"])
                d[k] += sign * 2e-4 * max(abs(x) for x in d)
                h2, _ = safe_first(brute_force(w, ray_native(dict(r, dir=d))))
                if (h2 is None) != (h is None) or (h is not None and h2[5:7] != h[5:7]):
                    return False, None
        return True, h

    def pixel_ray(px, py):
        # 16 x 8 pixels over x in [-1.75, 4.85], y in [-1.5, 2.1] on the plane z = 0
        for attempt in range(20):
            jitter = 0.0137 * attempt
            target = [-1.75 + 6.6 * (px + 0.5 + jitter) / 16, -1.5 + 3.6 * (py + 0.5 + 0.7 * jitter) / 8, 0.0]
            r = ray_json(eye, [f32(x) for x in sub(target, eye)])
            ok, h = stable_first(r)
            if ok:
                return r, h
        raise RuntimeError(f"no stable ray near pixel {px}, {py}")

    def packet(x0, y0):
        # a 4x4 block of pixels, row by row
        return [pixel_ray(x0 + k % 4, y0 + k // 4) for k in range(16)]

    def packets_steps(blocks, valid, tfar_of=None):
        lanes = [lane for b in blocks for lane in packet(*b)]
        rays = [r for r, _ in lanes]
        hits = [h for _, h in lanes]
        isect = {"op": "intersect_packets16", "scene": "s", "rays": rays, "valid": valid,
                 "expect_hits": [hit_expect(h) if v else None for h, v in zip(hits, valid)]}
        occ_rays, occ = [], []
        for k, (r, h) in enumerate(zip(rays, hits)):
            tfar = tfar_of(k, h) if tfar_of else math.inf
            occ_rays.append(ray_json(r["org"], r["dir"], 0.0, tfar))
            occ.append(bool(brute_force(w, ray_native(occ_rays[-1]))) if valid[k] else None)
        occl = {"op": "occluded_packets16", "scene": "s", "rays": occ_rays, "valid": valid,
                "expect_occluded": occ}
        return isect, occl, hits

    # two packets (32 rays): an 8x4 strip, some lanes inactive
    valid2 = [k % 7 != 5 for k in range(32)]
    isect2, occl2, _ = packets_steps([(0, 0), (4, 0)], valid2)
    steps += [isect2, occl2]
    # five packets: an 8x8 tile as four 4x4 packets (one frustum) and a leftover packet
    # from the next tile; lanes off in several packets, the tile's last packet half off
    valid5 = [not (k in (3, 20, 37) or 56 <= k < 64 or k == 79) for k in range(80)]

    def tfar_of(k, h):
        # every third lane that hits stops halfway to its hit (not occluded), every
        # fifth just past it (occluded); the others are unbounded
        if h is None or k % 3 and k % 5:
            return math.inf
        return f32(h[0] * (0.5 if k % 3 == 0 else 1.01))

    isect5, occl5, hits5 = packets_steps([(8, 0), (12, 0), (8, 4), (12, 4), (0, 4)], valid5, tfar_of)
    steps += [isect5, occl5]
    active = [h for h, v in zip(hits5, valid5) if v]
    assert {h[6] for h in active if h} == {0, 1} and any(h is None for h in active)
    assert any(o is False for o, h in zip(occl5["expect_occluded"], hits5) if h)
    # no packets: NULL arrays with a count of 0
    steps.append({"op": "intersect_packets16", "scene": "s", "rays": [], "valid": [], "expect_hits": []})
    steps.append({"op": "occluded_packets16", "scene": "s", "rays": [], "valid": [], "expect_occluded": []})
    # errors: a NULL scene, a scene never committed
    one = isect2["rays"][:16]
    steps.append({"op": "intersect_packets16", "scene": None, "rays": one, "valid": [True] * 16,
                  "expect_hits": [None] * 16, "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
                  "expect_message": "scene is NULL"})
    steps.append({"op": "occluded_packets16", "scene": None, "rays": one, "valid": [True] * 16,
                  "expect_occluded": [None] * 16, "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
                  "expect_message": "scene is NULL"})
    steps.append({"op": "scene_create", "device": "d", "as": "raw"})
    steps.append({"op": "intersect_packets16", "scene": "raw", "rays": one, "valid": [True] * 16,
                  "expect_hits": [None] * 16, "expect_status": "CORAY_ERROR_INVALID_OPERATION",
                  "expect_message": "not been committed"})
    steps.append({"op": "occluded_packets16", "scene": "raw", "rays": one, "valid": [True] * 16,
                  "expect_occluded": [None] * 16, "expect_status": "CORAY_ERROR_INVALID_OPERATION",
                  "expect_message": "not been committed"})
    write({"name": "packet_arrays", "description": "Arrays of 16-ray packets (coray_intersect_packets16, "
           "coray_occluded_packets16) on a box and a turned, moved instance of it: camera rays from one eye, "
           "two packets, then an 8x8 tile as four packets (one frustum) and a leftover packet, with inactive "
           "lanes left untouched, occlusion with short segments, no packets, a NULL scene and an uncommitted "
           "one; expected hits from the double-precision brute-force intersector.", "steps": steps})

def main():
    os.makedirs(OUT, exist_ok=True)
    rng = random.Random(20261213)
    case_box_queries(rng)
    case_instances(rng)
    case_transparency()
    case_special_rays()
    case_ray_origins(random.Random(20260617))
    case_empty_and_degenerate()
    case_bad_input()
    case_moving_instance()
    case_render_lambertian()
    case_render_spot_edge()
    case_render_mirror()
    case_render_material_commit()
    case_render_lights()
    case_render_area_lights()
    case_render_errors()
    case_bad_render_objects()
    case_scene_load()
    case_illuminance()
    case_render_goniometric()
    case_render_tabulated()
    case_daylight()
    case_render_adaptive_aa()
    case_build_quality()
    case_triangle_tests(random.Random(20261224))
    case_scene_objects()
    case_packet_arrays()
    case_sun_disk()


if __name__ == "__main__":
    main()
