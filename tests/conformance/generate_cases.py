#!/usr/bin/env python3
"""Writes tests/conformance/cases/*.json.

Expected hits come from an independent double-precision brute-force intersector
(Moller-Trumbore over every world-space triangle), not from coray. Error cases are
written out by hand. Rerun after changing a case: python3 generate_cases.py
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
    write({"name": "special_rays", "description": "NaN, zero direction, tnear > tfar, tfar = 0 and -0 "
           "components; axis-aligned rays and a ray from inside (robust scene).", "steps": steps})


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


def main():
    os.makedirs(OUT, exist_ok=True)
    rng = random.Random(20261213)
    case_box_queries(rng)
    case_instances(rng)
    case_transparency()
    case_special_rays()
    case_empty_and_degenerate()
    case_bad_input()
    case_moving_instance()


if __name__ == "__main__":
    main()
