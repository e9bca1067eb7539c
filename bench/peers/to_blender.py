"""Run inside Blender: builds a flat coray scene (scene_flatten's JSON) for Cycles on the
CPU and renders a list of jobs, timing each.

    blender -b --factory-startup -P to_blender.py -- FLAT.json JOBS.json RESULTS.json

JOBS.json: {"width", "height", "threads", "exposure", "jobs": [{"samples", "seed",
"out", "repeat"}]}; RESULTS.json gets, per job, the wall time of each of its `repeat`
render calls (scene sync, BVH build and sampling: Cycles 3.4 with persistent data
would keep the BVH, but also the first render's sample count). The sampling time alone is in Cycles' own
status lines, which peer_bench.py reads from Blender's output ("Sample 0/N" to
"Finished"). Each job's image is written as a float OpenEXR, linear.

What makes Cycles (a path tracer) compute coray's Whitted direct lighting:

* Bounces: no diffuse bounces; glossy and transmission bounces up to coray's
  max_depth, for the mirror and the glass. Cycles still traces a diffuse or rough
  glossy (Phong) ray at the last bounce, for the emission it may hit: every material
  is black to those rays ("Is Diffuse Ray", or "Is Glossy Ray" and not "Is Singular
  Ray"), so only ideal reflection and refraction carry light on, as in coray.
* Emission and the ambient term are Emission closures that light nothing: not
  sampled as lights (sample_as_light off), black to the rays above.
* Units: Cycles' pixel values are radiance for W/sr, as coray's are cd/m^2 for cd; a
  point light of P W has P / (4 pi) W/sr (measured: a white Lambert plane 1 m below
  4 pi W reads 1 / pi), an area light of P W has P / 4 W/sr along its normal
  (measured the same way), a sun of S W/m^2 gives irradiance S. Everything is scaled
  by `exposure`, as the POV-Ray export is.
* Spot and directed lights: Cycles' own spot multiplies by cos(angle) and has its own
  smoothing, so they are point lights with an IES profile tabulating coray's law
  (smoothstep between the cone cosines; cos^n), 0.25 degree steps. Cycles scales IES
  candela by 0.0706650768394 (measured against the plain point light: 1 / 14.15).
* Phong: Diffuse BSDF + GGX Glossy BSDF of colour `specular` and roughness
  sqrt(sqrt(2 / (4 n + 2))) (the inverse of coray's glTF mapping). An approximation:
  GGX's lobe is brighter than coray's normalized Phong lobe towards grazing incidence
  (the room reads 1.8% brighter in Cycles, 0.06% matte; peer_bench.py's means table
  shows both). Cycles has no Phong closure without OSL. Mirror: sharp
  Glossy. Glass: sharp Glass BSDF (its colour tints the reflection too).
* Box pixel filter of one pixel, no denoising, no clamping, light threshold 0,
  adaptive sampling off, fixed seed, fixed thread count.
"""
import json
import math
import sys
import time

import bpy
from mathutils import Matrix, Vector

IES_SCALE = 0.0706650768394  # Cycles' factor on IES candela values (see above)


def srgb_image(path):
    """scene_flatten's baked textures are sRGB PNGs."""
    image = bpy.data.images.load(path)
    image.colorspace_settings.name = "sRGB"
    return image


def ies_text(profile, steps=720):
    angles = [180.0 * i / steps for i in range(steps + 1)]
    values = [max(0.0, profile(math.radians(a))) for a in angles]
    lines = ["IESNA:LM-63-2002", "TILT=NONE", "1 -1 1 %d 1 1 2 0 0 0" % len(angles), "1 1 0",
             " ".join("%.4f" % a for a in angles), "0", " ".join("%.6g" % v for v in values)]
    return "\n".join(lines) + "\n"


def smoothstep(e0, e1, x):
    if e1 <= e0:
        return 1.0 if x >= e0 else 0.0
    t = min(1.0, max(0.0, (x - e0) / (e1 - e0)))
    return t * t * (3.0 - 2.0 * t)


def frame_matrix(position, x_axis, y_axis):
    """An object matrix whose local x, y, z are x_axis, y_axis, x_axis x y_axis."""
    x = Vector(x_axis).normalized()
    y = Vector(y_axis)
    y = (y - x * x.dot(y)).normalized()
    z = x.cross(y)
    m = Matrix.Identity(4)
    for r in range(3):
        m[r][0], m[r][1], m[r][2], m[r][3] = x[r], y[r], z[r], position[r]
    return m


def aim_matrix(position, direction):
    """Local -z along direction (where Cycles' lights and IES nadir point)."""
    d = Vector(direction).normalized()
    helper = Vector((0.0, 1.0, 0.0)) if abs(d.y) < 0.9 else Vector((1.0, 0.0, 0.0))
    x = helper.cross(-d)
    return frame_matrix(position, x, (-d).cross(x))


def gate(nodes, links, shader_socket):
    """Black for the rays a Whitted tracer does not have: diffuse ones, and glossy ones
    that are not singular (a Phong lobe's). Cycles traces them at the last bounce to
    pick up emission, which would make every ambient-lit surface light the others."""
    path = nodes.new("ShaderNodeLightPath")
    not_singular = nodes.new("ShaderNodeMath")
    not_singular.operation = "SUBTRACT"
    not_singular.inputs[0].default_value = 1.0
    links.new(path.outputs["Is Singular Ray"], not_singular.inputs[1])
    rough = nodes.new("ShaderNodeMath")
    rough.operation = "MULTIPLY"
    links.new(path.outputs["Is Glossy Ray"], rough.inputs[0])
    links.new(not_singular.outputs[0], rough.inputs[1])
    fac = nodes.new("ShaderNodeMath")
    fac.operation = "MAXIMUM"
    links.new(path.outputs["Is Diffuse Ray"], fac.inputs[0])
    links.new(rough.outputs[0], fac.inputs[1])
    black = nodes.new("ShaderNodeEmission")
    black.inputs["Strength"].default_value = 0.0
    mix = nodes.new("ShaderNodeMixShader")
    links.new(fac.outputs[0], mix.inputs[0])
    links.new(shader_socket, mix.inputs[1])
    links.new(black.outputs[0], mix.inputs[2])
    return mix.outputs[0]


def add(nodes, links, a, b):
    if a is None:
        return b
    node = nodes.new("ShaderNodeAddShader")
    links.new(a, node.inputs[0])
    links.new(b, node.inputs[1])
    return node.outputs[0]


def make_material(m, ambient, exposure):
    mat = bpy.data.materials.new(m["name"])
    mat.use_nodes = True
    if hasattr(mat.cycles, "sample_as_light"):
        mat.cycles.sample_as_light = False  # emission and ambient light nothing (as in coray)
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    for node in list(nodes):
        if node.type != "OUTPUT_MATERIAL":
            nodes.remove(node)
    output = nodes["Material Output"]
    shader = None
    if m["type"] == "mirror":
        g = nodes.new("ShaderNodeBsdfGlossy")
        g.distribution = "SHARP"
        g.inputs["Color"].default_value = (*m["specular"], 1.0)
        shader = g.outputs[0]
    elif m["type"] == "dielectric":
        g = nodes.new("ShaderNodeBsdfGlass")
        g.distribution = "SHARP"
        g.inputs["Color"].default_value = (*m["transmission"], 1.0)
        g.inputs["IOR"].default_value = m["ior"]
        shader = g.outputs[0]
    else:
        colour = None
        if m.get("texture"):
            tex = nodes.new("ShaderNodeTexImage")
            tex.image = srgb_image(m["texture"])
            tex.interpolation = "Linear"
            tex.extension = "EXTEND" if "clamp" in m.get("texture_wrap", []) else "REPEAT"
            colour = tex.outputs["Color"]
        d = nodes.new("ShaderNodeBsdfDiffuse")
        if colour is not None:
            links.new(colour, d.inputs["Color"])
        else:
            d.inputs["Color"].default_value = (*m["diffuse"], 1.0)
        shader = d.outputs[0]
        s = m["specular"]
        if max(s) > 0:
            g = nodes.new("ShaderNodeBsdfGlossy")
            g.distribution = "GGX"
            g.inputs["Color"].default_value = (*s, 1.0)
            g.inputs["Roughness"].default_value = math.sqrt(math.sqrt(2.0 / (4.0 * m["exponent"] + 2.0)))
            shader = add(nodes, links, shader, g.outputs[0])
        amb = [a * exposure for a in ambient]
        if max(amb) > 0:
            e = nodes.new("ShaderNodeEmission")
            e.inputs["Strength"].default_value = 1.0
            if colour is not None:
                mul = nodes.new("ShaderNodeMixRGB")
                mul.blend_type = "MULTIPLY"
                mul.inputs["Fac"].default_value = 1.0
                links.new(colour, mul.inputs["Color1"])
                mul.inputs["Color2"].default_value = (*amb, 1.0)
                links.new(mul.outputs[0], e.inputs["Color"])
            else:
                e.inputs["Color"].default_value = (*[amb[c] * m["diffuse"][c] for c in range(3)], 1.0)
            shader = add(nodes, links, shader, e.outputs[0])
    emission = [x * exposure for x in m["emission"]]
    if max(emission) > 0:
        e = nodes.new("ShaderNodeEmission")
        peak = max(emission)
        e.inputs["Color"].default_value = (*[x / peak for x in emission], 1.0)
        e.inputs["Strength"].default_value = peak
        shader = add(nodes, links, shader, e.outputs[0])
    links.new(gate(nodes, links, shader), output.inputs["Surface"])
    return mat


def make_mesh(mesh, material):
    me = bpy.data.meshes.new(mesh["name"])
    pos, idx = mesh["positions"], mesh["indices"]
    nv, nt = len(pos) // 3, len(idx) // 3
    me.vertices.add(nv)
    me.vertices.foreach_set("co", pos)
    me.loops.add(3 * nt)
    me.loops.foreach_set("vertex_index", idx)
    me.polygons.add(nt)
    me.polygons.foreach_set("loop_start", list(range(0, 3 * nt, 3)))
    me.polygons.foreach_set("loop_total", [3] * nt)
    if mesh["texcoords"]:
        uv = mesh["texcoords"]
        layer = me.uv_layers.new()
        flat_uv = []
        for v in idx:  # per loop; Blender's v = 0 is the image's bottom row
            flat_uv += [uv[2 * v], 1.0 - uv[2 * v + 1]]
        layer.data.foreach_set("uv", flat_uv)
    me.update(calc_edges=True)
    if mesh["normals"]:
        n = mesh["normals"]
        me.polygons.foreach_set("use_smooth", [True] * nt)
        me.use_auto_smooth = True
        me.normals_split_custom_set_from_vertices([tuple(n[3 * i:3 * i + 3]) for i in range(nv)])
    me.materials.append(material)
    obj = bpy.data.objects.new(mesh["name"], me)
    bpy.context.scene.collection.objects.link(obj)


def make_light(index, light, exposure):
    kind = light["type"]
    colour = light["color"]
    peak = max(colour)
    colour = [c / peak for c in colour]
    scale = peak * light["intensity"] * exposure
    profile = None
    if kind == "omni":
        data = bpy.data.lights.new("light%d" % index, "POINT")
        data.energy = 4.0 * math.pi * scale
    elif kind in ("spot", "directed"):
        data = bpy.data.lights.new("light%d" % index, "POINT")
        data.energy = 4.0 * math.pi * scale / IES_SCALE
        if kind == "spot":
            lo, hi = math.cos(math.radians(light["outer_angle_deg"])), math.cos(math.radians(light["inner_angle_deg"]))
            profile = lambda a: smoothstep(lo, hi, math.cos(a))  # noqa: E731
        else:
            n = light["exponent"]
            profile = lambda a: max(0.0, math.cos(a)) ** n  # noqa: E731
    elif kind == "parallel":
        data = bpy.data.lights.new("light%d" % index, "SUN")
        data.energy = scale
        data.angle = 0.0
    elif kind in ("rectangle", "disk"):
        data = bpy.data.lights.new("light%d" % index, "AREA")
        data.energy = 4.0 * scale
        if kind == "rectangle":
            data.shape = "RECTANGLE"
            data.size = Vector(light["edge_u"]).length
            data.size_y = Vector(light["edge_v"]).length
        else:
            data.shape = "DISK"
            data.size = 2.0 * light["radius"]
    else:
        print("to_blender: light type %s not exported" % kind)
        return
    data.color = colour
    if data.type == "POINT":
        data.shadow_soft_size = 0.0  # a point, as coray's (on an area light it would turn it off)
    if profile is not None:
        data.use_nodes = True
        text = bpy.data.texts.new("ies%d" % index)
        text.write(ies_text(profile))
        nt = data.node_tree
        ies = nt.nodes.new("ShaderNodeTexIES")
        ies.mode = "INTERNAL"
        ies.ies = text
        nt.links.new(ies.outputs["Fac"], nt.nodes["Emission"].inputs["Strength"])
    obj = bpy.data.objects.new("light%d" % index, data)
    pos = light["position"]
    if kind == "rectangle":
        u, v = Vector(light["edge_u"]), Vector(light["edge_v"])
        centre = Vector(pos) + 0.5 * (u + v)
        # Area lights emit along local -z: local x = u, y = -v faces u x v.
        obj.matrix_world = frame_matrix(centre, u, -v)
    elif kind in ("parallel", "disk", "spot", "directed"):
        obj.matrix_world = aim_matrix(pos if kind != "parallel" else (0, 0, 0), light["direction"])
    else:
        obj.location = pos
    if kind in ("rectangle", "disk"):
        obj.visible_camera = False  # coray's lights are not geometry
        obj.visible_transmission = False
    bpy.context.scene.collection.objects.link(obj)


def make_camera(flat, width, height):
    cam = flat["camera"]
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(cam["fov"])
    data.clip_start = 1e-4
    data.clip_end = 1e5
    obj = bpy.data.objects.new("camera", data)
    pos, target, up = Vector(cam["position"]), Vector(cam["look_at"]), Vector(cam["up"])
    forward = (target - pos).normalized()
    right = forward.cross(up).normalized()
    obj.matrix_world = frame_matrix(pos, right, right.cross(forward))  # local -z = forward
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.scene.camera = obj


def setup_render(flat, spec):
    sc = bpy.context.scene
    sc.render.engine = "CYCLES"
    c = sc.cycles
    c.device = "CPU"
    c.use_adaptive_sampling = False
    c.use_denoising = False
    depth = flat["render"]["max_depth"]
    c.max_bounces = depth
    c.diffuse_bounces = 0
    c.glossy_bounces = depth
    c.transmission_bounces = depth
    c.transparent_max_bounces = depth
    c.volume_bounces = 0
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0
    c.light_sampling_threshold = 0.0
    c.blur_glossy = 0.0
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    sc.render.resolution_x = spec["width"]
    sc.render.resolution_y = spec["height"]
    sc.render.resolution_percentage = 100
    sc.render.threads_mode = "FIXED"
    sc.render.threads = spec["threads"]
    sc.render.use_compositing = False
    sc.render.use_sequencer = False
    sc.render.film_transparent = False
    sc.view_settings.view_transform = "Standard"
    sc.render.image_settings.file_format = "OPEN_EXR"
    sc.render.image_settings.color_depth = "32"
    sc.render.image_settings.exr_codec = "NONE"
    world = bpy.data.worlds.new("world")
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    bg.inputs["Color"].default_value = (*[x * spec["exposure"] for x in flat["render"]["background"]], 1.0)
    bg.inputs["Strength"].default_value = 1.0
    world.cycles.sampling_method = "NONE"  # the background lights nothing (as in coray)
    sc.world = world


def main():
    argv = sys.argv[sys.argv.index("--") + 1:]
    flat_path, jobs_path, results_path = argv
    with open(flat_path) as f:
        flat = json.load(f)
    with open(jobs_path) as f:
        spec = json.load(f)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    setup_render(flat, spec)
    materials = [make_material(m, flat["render"]["ambient"], spec["exposure"]) for m in flat["materials"]]
    for mesh in flat["meshes"]:
        make_mesh(mesh, materials[mesh["material"]])
    for i, light in enumerate(flat["lights"]):
        make_light(i, light, spec["exposure"])
    make_camera(flat, spec["width"], spec["height"])
    sc = bpy.context.scene
    results = {"blender": bpy.app.version_string, "jobs": []}
    for job in spec["jobs"]:
        sc.cycles.samples = job["samples"]
        sc.cycles.seed = job["seed"]
        calls = []
        for _ in range(max(1, job.get("repeat", 1))):
            t0 = time.perf_counter()
            bpy.ops.render.render()
            calls.append(time.perf_counter() - t0)
        bpy.data.images["Render Result"].save_render(job["out"])
        results["jobs"].append({"out": job["out"], "samples": job["samples"], "seed": job["seed"],
                                "call_seconds": calls})
        print("to_blender: %d samples, seed %d: render calls %s s" % (job["samples"], job["seed"],
                                                                     ", ".join("%.3f" % c for c in calls)), flush=True)
    with open(results_path, "w") as f:
        json.dump(results, f, indent=1)


main()
