"""A flat coray scene (scene_flatten's JSON) as a POV-Ray 3.7 scene file.

The same world-space triangles (mesh2, with coray's shading normals and texture
coordinates), camera, lights and materials, written so that POV-Ray's Whitted tracer
computes what coray's does:

* Units. POV-Ray has no photometric units; every light colour, the ambient term and
  emission are multiplied by `exposure` (the driver picks it so the image mean is
  about 0.18, where POV-Ray's anti-aliasing thresholds mean what they say). Inverse
  square fall-off is `fade_power 2` with a small `fade_distance` D: POV-Ray then
  attenuates by 2 / (1 + (d / D)^2), i.e. 2 D^2 / d^2 to within (D / d)^2, so a light
  of I cd gets the colour I / (2 pi D^2) (the pi: coray's Lambert BRDF is rho / pi,
  POV-Ray's diffuse 1 is rho).
* Lights. omni: a point light. spot: `spotlight` with radius = inner and falloff =
  outer half-angle and tightness 0: POV-Ray's cubic_spline fall-off between the two
  cosines is coray's smoothstep. directed (I cos^n): a spotlight with radius and
  falloff 90 (no cone) and tightness n, which POV-Ray applies as cos^n. rectangle and
  disk: an `area_light` of sqrt(samples)^2 jittered points (coray's 16 samples: 4 x 4)
  at the centres of the cells of a grid over the light, made Lambertian by a spotlight
  of tightness 1 along the normal. parallel: a
  `parallel` light of colour E / pi.
* Materials. phong: diffuse 1 with the diffuse colour (or the baked texture, sRGB) as
  pigment, `phong` s (n + 2) / 2 with `phong_size` n (coray's normalized lobe without
  its cos(theta) factor, which POV-Ray's highlight lacks), ambient = the scene's
  ambient, emission = emission / pigment. mirror: reflection s. dielectric: Fresnel
  reflection, `conserve_energy`, ior, filter = transmission, and an opaque stand-in
  (`no_image no_reflection`) so that glass casts a shadow as it does in coray, where
  shadow rays do not pass through glass.
* max_trace_level = coray's max_depth + 1 (POV-Ray counts the camera ray), adc_bailout
  = coray's kMinPathWeight.
"""
import math
import os

FADE_DISTANCE = 0.01  # metres; see the module comment
MIN_PATH_WEIGHT = 1.0e-4  # coray's kMinPathWeight (src/render/integrator_impl.h)


def _v(x):
    return "<%.7g, %.7g, %.7g>" % tuple(x)


def _scaled(c, k):
    return [x * k for x in c]


def _sub(a, b):
    return [a[i] - b[i] for i in range(3)]


def _add(a, b):
    return [a[i] + b[i] for i in range(3)]


def _cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def _norm(a):
    n = math.sqrt(sum(x * x for x in a))
    return [x / n for x in a] if n > 0 else a


def _camera(flat, width, height):
    cam = flat["camera"]
    aspect = width / height
    hfov = 2.0 * math.degrees(math.atan(math.tan(math.radians(cam["fov"]) / 2.0) * aspect))
    # right = -x: POV-Ray is left-handed; a negative right vector makes it right-handed
    # like coray, so the same coordinates give the same (unmirrored) image.
    return ("camera { perspective location %s sky %s up y right -x*%.9g angle %.9g look_at %s }\n"
            % (_v(cam["position"]), _v(cam["up"]), aspect, hfov, _v(cam["look_at"])))


def _light(light, exposure):
    kind = light["type"]
    colour = _scaled(light["color"], light["intensity"] * exposure / (2.0 * math.pi * FADE_DISTANCE ** 2))
    fade = "fade_distance %g fade_power 2" % FADE_DISTANCE
    pos, axis = light["position"], light["direction"]
    if kind == "omni":
        return "light_source { %s rgb %s %s }\n" % (_v(pos), _v(colour), fade)
    if kind == "spot":
        return ("light_source { %s rgb %s spotlight point_at %s radius %.7g falloff %.7g tightness 0 %s }\n"
                % (_v(pos), _v(colour), _v(_add(pos, axis)), light["inner_angle_deg"], light["outer_angle_deg"],
                   fade))
    if kind == "directed":
        return ("light_source { %s rgb %s spotlight point_at %s radius 90 falloff 90 tightness %.7g %s }\n"
                % (_v(pos), _v(colour), _v(_add(pos, axis)), light["exponent"], fade))
    if kind == "parallel":
        colour = _scaled(light["color"], light["intensity"] * exposure / math.pi)
        far = _sub([0.0, 0.0, 0.0], _scaled(axis, 1.0e4))
        return "light_source { %s rgb %s parallel point_at <0, 0, 0> }\n" % (_v(far), _v(colour))
    if kind in ("rectangle", "disk"):
        n = max(1, int(round(math.sqrt(light["samples"]))))
        if kind == "rectangle":
            u, v = light["edge_u"], light["edge_v"]
            centre = _add(pos, _scaled(_add(u, v), 0.5))
            normal = _norm(_cross(u, v))
            shape = ""
        else:
            normal = axis
            helper = [0.0, 1.0, 0.0] if abs(normal[1]) < 0.9 else [1.0, 0.0, 0.0]
            u = _scaled(_norm(_cross(helper, normal)), 2.0 * light["radius"])
            v = _scaled(_norm(_cross(normal, u)), 2.0 * light["radius"])
            centre = pos
            shape = "circular"
        # POV-Ray puts its n points from edge to edge and jitters each within its cell;
        # (n - 1) / n of the edges puts them at the centres of n x n cells that tile the
        # light, as coray's stratified samples do (at the edges they would be hidden by
        # a window frame around the light, say).
        u, v = _scaled(u, (n - 1.0) / n), _scaled(v, (n - 1.0) / n)
        return ("light_source { %s rgb %s area_light %s, %s, %d, %d jitter %s "
                "spotlight point_at %s radius 90 falloff 90 tightness 1 %s }\n"
                % (_v(centre), _v(colour), _v(u), _v(v), n, n, shape, _v(_add(centre, normal)), fade))
    return "// light type %s: not exported\n" % kind


def _texture(material, ambient, exposure, folder):
    kind = material["type"]
    if kind == "mirror":
        return "texture { pigment { rgb 0 } finish { ambient 0 diffuse 0 reflection { rgb %s } } }" % _v(
            material["specular"])
    if kind == "dielectric":
        t = material["transmission"]
        return ("texture { pigment { rgbf <%.7g, %.7g, %.7g, 1> } "
                "finish { ambient 0 diffuse 0 reflection { 0, 1 fresnel on } conserve_energy } }"
                " interior { ior %.7g }" % (t[0], t[1], t[2], material["ior"]))
    if material.get("texture"):
        path = material["texture"]
        if os.path.dirname(os.path.abspath(path)) != os.path.abspath(folder):
            raise ValueError("%s: POV-Ray may read files in its working folder only" % path)
        wrap = "" if "clamp" not in material.get("texture_wrap", []) else " once"
        pigment = 'pigment { uv_mapping image_map { png "%s" gamma srgb interpolate 2%s } }' % (
            os.path.basename(path), wrap)
        colour = [1.0, 1.0, 1.0]
    else:
        colour = material["diffuse"]
        pigment = "pigment { rgb %s }" % _v(colour)
    # emission is multiplied by the pigment in POV-Ray: divide it out (a black channel
    # that emits gets a tiny pigment instead).
    emission = []
    for c in range(3):
        e = material["emission"][c] * exposure
        if e > 0 and colour[c] <= 0:
            colour = list(colour)
            colour[c] = 1e-6
            pigment = "pigment { rgb %s }" % _v(colour)
        emission.append(e / colour[c] if e > 0 else 0.0)
    s = sum(material["specular"]) / 3.0
    n = material["exponent"]
    finish = "ambient rgb %s emission rgb %s diffuse 1 specular 0" % (_v(_scaled(ambient, exposure)), _v(emission))
    if s > 0:
        finish += " phong %.7g phong_size %.7g" % (s * (n + 2.0) / 2.0, n)
    return "texture { %s finish { %s } }" % (pigment, finish)


def _mesh2(mesh, texture, extra=""):
    pos, idx = mesh["positions"], mesh["indices"]
    nv = len(pos) // 3
    out = ["mesh2 {\n vertex_vectors { %d" % nv]
    out += [",<%.7g,%.7g,%.7g>" % (pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]) for i in range(nv)]
    out.append("}\n")
    if mesh["normals"]:
        nrm = mesh["normals"]
        out.append(" normal_vectors { %d" % nv)
        out += [",<%.6g,%.6g,%.6g>" % (nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]) for i in range(nv)]
        out.append("}\n")
    if mesh["texcoords"]:
        uv = mesh["texcoords"]
        # POV-Ray's image v = 0 is the bottom row; coray's is the top row.
        out.append(" uv_vectors { %d" % nv)
        out += [",<%.7g,%.7g>" % (uv[2 * i], 1.0 - uv[2 * i + 1]) for i in range(nv)]
        out.append("}\n")
    nt = len(idx) // 3
    out.append(" face_indices { %d" % nt)
    out += [",<%d,%d,%d>" % (idx[3 * i], idx[3 * i + 1], idx[3 * i + 2]) for i in range(nt)]
    out.append("}\n %s\n %s\n}\n" % (extra, texture))
    return "".join(out)


def write_pov(flat, path, exposure, width, height):
    """Writes the .pov for a width x height render; returns the path."""
    folder = os.path.dirname(os.path.abspath(path))
    render = flat["render"]
    parts = ["// %s, exported by bench/peers/to_povray.py (exposure %g)\n" % (flat["source"], exposure),
             "#version 3.7;\n",
             "global_settings { assumed_gamma 1.0 ambient_light rgb 1 max_trace_level %d adc_bailout %g }\n"
             % (render["max_depth"] + 1, MIN_PATH_WEIGHT),
             "background { rgb %s }\n" % _v(_scaled(render["background"], exposure)),
             _camera(flat, width, height)]
    parts += [_light(light, exposure) for light in flat["lights"]]
    textures = [_texture(m, render["ambient"], exposure, folder) for m in flat["materials"]]
    for mesh in flat["meshes"]:
        material = flat["materials"][mesh["material"]]
        if material["type"] == "dielectric":
            parts.append(_mesh2(mesh, textures[mesh["material"]], "inside_vector <0, 0, 1> no_shadow"))
            parts.append(_mesh2(mesh, "texture { pigment { rgb 0 } }", "no_image no_reflection"))
        else:
            parts.append(_mesh2(mesh, textures[mesh["material"]]))
    with open(path, "w") as f:
        f.write("".join(parts))
    return path
