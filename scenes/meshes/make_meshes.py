#!/usr/bin/env python3
"""Writes the procedural meshes of the seed scenes (scenes/car.json, glass.json,
room.json) as Wavefront OBJ files next to this script, so that the files committed
here can be regenerated and checked. Standard library only; deterministic (fixed
decimal formatting, no randomness but a seeded LCG): run it after changing it and
commit the .obj files with it.

    python3 scenes/meshes/make_meshes.py           # writes every mesh here
    python3 scenes/meshes/make_meshes.py --stats   # and prints triangles and bytes per file

Units are metres, +y up. Each file holds one material's triangles (the scene gives
the material), with per-vertex normals where a glossy surface must look smooth and
none (the renderer then uses geometric normals) where the surface is dark, matte or
finely tessellated, to keep the files small. Quads are written as OBJ quads (the
loader fan-triangulates them). Only the dielectric meshes need a consistent winding
(normals facing out of the glass); the renderer shades every other surface from
both sides.

Car (scenes/car.json): a four-door saloon 4.5 m long, 1.8 m wide, 1.43 m high, its
front towards +x, standing on y = 0, centred on the origin. The body is a loft of
superellipse sections along x (plan, side and section profiles below), wheel arches
cut into its lower edge, with a greenhouse lofted on top; parts of both surfaces
take other materials:
  car_body.obj       the painted shell: body, roof, A and C pillars
  car_glass.obj      windscreen, side windows, rear window: 5 mm slabs (outer and
                     inner surface, both facing out of the glass)
  car_trim.obj       black plastic: grille, front lip, rear diffuser, sills, window
                     seals, B pillars, door mirrors, door handles
  car_interior.obj   the dark cabin seen through the glass: its floor at the belt
                     line, dashboard, seats with headrests, steering wheel
  car_chrome.obj     the lamp reflectors (the body surface under the lenses)
  car_lamps.obj      headlamp lenses, 1 cm out from the body (clear, refracting)
  car_taillamps.obj  tail lamp covers, 1 cm out from the body (red, partly transparent)
  tire.obj           one tyre 225/45 R18 (outer radius 0.33 m, width 0.225 m) with
                     four circumferential grooves and angled sipes; axis +z, centred
                     on the origin (the scene places it four times)
  rim.obj            one five-spoke 18-inch rim with its brake disc, axis +z, the
                     spoke face towards +z

Glass (scenes/glass.json): lathed tableware, each on y = 0 about the +y axis. A
filled vessel is one closed solid of glass and water (one dielectric):
  wine_glass.obj, tumbler.obj, carafe.obj (filled), bowl.obj (solid glass),
  vase.obj (filled), plate.obj (porcelain), candlestick.obj, candle.obj,
  window_frame.obj (the window in the wall x = -2.5), chair.obj

Room (scenes/room.json): sofa.obj, armchair.obj (facing +z), bookcase.obj, coffee_frame.obj,
lamp_shade.obj (an open drum), pendant_shade.obj (an open cone; also the reading
lamp's head), sconce.obj (a half-cone uplighter), curtain.obj, plant.obj, pot.obj.
"""
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


# ---------------------------------------------------------------------------------
# Small vector helpers and the OBJ writer.

def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def normalize(a):
    n = math.sqrt(dot(a, a))
    return (a[0] / n, a[1] / n, a[2] / n) if n > 0 else (0.0, 1.0, 0.0)


def fmt(x, digits):
    s = "%.*f" % (digits, x)
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    if s in ("-0", ""):
        s = "0"
    return s


class Mesh:
    """Vertices (with optional normals and texture coordinates) and faces (3 or 4
    vertex indices, 0-based, counter-clockwise seen from the outside)."""

    def __init__(self, normals=True, texcoords=False):
        self.p, self.n, self.t, self.faces = [], [], [], []
        self.has_n, self.has_t = normals, texcoords

    def vertex(self, p, n=None, t=None):
        self.p.append(p)
        if self.has_n:
            self.n.append(normalize(n) if n is not None else (0.0, 1.0, 0.0))
        if self.has_t:
            self.t.append(t if t is not None else (0.0, 0.0))
        return len(self.p) - 1

    def face(self, *idx):
        self.faces.append(tuple(idx))

    def triangles(self):
        return sum(len(f) - 2 for f in self.faces)

    def append(self, other, transform=None):
        """Adds another mesh, optionally through transform(p, n) -> (p, n)."""
        base = len(self.p)
        for i, p in enumerate(other.p):
            n = other.n[i] if other.has_n else None
            if transform:
                p, n = transform(p, n)
            self.vertex(p, n if self.has_n else None, other.t[i] if (self.has_t and other.has_t) else None)
        for f in other.faces:
            self.face(*[base + i for i in f])

    def write(self, name, comment):
        path = os.path.join(HERE, name)
        lines = ["# %s (written by make_meshes.py; %d triangles)\n" % (comment, self.triangles())]
        for p in self.p:
            lines.append("v %s %s %s\n" % (fmt(p[0], 4), fmt(p[1], 4), fmt(p[2], 4)))
        if self.has_t:
            for t in self.t:
                lines.append("vt %s %s\n" % (fmt(t[0], 4), fmt(t[1], 4)))
        if self.has_n:
            for n in self.n:
                lines.append("vn %s %s %s\n" % (fmt(n[0], 3), fmt(n[1], 3), fmt(n[2], 3)))
        for f in self.faces:
            if self.has_n and self.has_t:
                refs = ["%d/%d/%d" % (i + 1, i + 1, i + 1) for i in f]
            elif self.has_n:
                refs = ["%d//%d" % (i + 1, i + 1) for i in f]
            elif self.has_t:
                refs = ["%d/%d" % (i + 1, i + 1) for i in f]
            else:
                refs = ["%d" % (i + 1) for i in f]
            lines.append("f " + " ".join(refs) + "\n")
        with open(path, "w", newline="\n") as out:
            out.write("".join(lines))
        return path


def grid(mesh, rows, cols, point, wrap_cols=False, keep=None, flip=False, with_normals=True):
    """A (rows x cols) parametric patch: point(i, j) for row i in [0, rows), column j
    in [0, cols). Normals by central differences. keep(i, j) selects the quads
    (between rows i, i+1 and columns j, j+1) to write; flip reverses the winding.
    Only the vertices of kept quads are written. Returns the grid of points."""
    pts = [[point(i, j) for j in range(cols)] for i in range(rows)]
    ncols = cols if wrap_cols else cols - 1
    idx = [[None] * cols for _ in range(rows)]

    def normal_at(i, j):
        i0, i1 = max(i - 1, 0), min(i + 1, rows - 1)
        if wrap_cols:
            j0, j1 = (j - 1) % cols, (j + 1) % cols
        else:
            j0, j1 = max(j - 1, 0), min(j + 1, cols - 1)
        du = sub(pts[i1][j], pts[i0][j])
        dv = sub(pts[i][j1], pts[i][j0])
        n = cross(du, dv)
        if dot(n, n) < 1e-20:  # a degenerate row (a pole): use the neighbouring row
            ii = i + 1 if i + 1 < rows else i - 1
            du = sub(pts[min(ii + 1, rows - 1)][j], pts[max(ii - 1, 0)][j])
            dv = sub(pts[ii][j1], pts[ii][j0])
            n = cross(du, dv)
        return scale(n, -1.0) if flip else n

    def vid(i, j):
        if idx[i][j] is None:
            idx[i][j] = mesh.vertex(pts[i][j], normal_at(i, j) if with_normals else None)
        return idx[i][j]

    for i in range(rows - 1):
        for j in range(ncols):
            if keep and not keep(i, j):
                continue
            j1 = (j + 1) % cols
            a, b, c, d = vid(i, j), vid(i + 1, j), vid(i + 1, j1), vid(i, j1)
            if flip:
                mesh.face(a, d, c, b)
            else:
                mesh.face(a, b, c, d)
    return pts


def lathe(mesh, profile, segments, start=0.0, sweep=2 * math.pi, radius_fn=None, axis="y", flip=False):
    """A surface of revolution: profile is a list of (r, h) points from one end to the
    other; the surface faces outwards when the profile runs upwards on its outer side
    (h increasing with r > 0). radius_fn(r, h, angle) may perturb the radius."""
    full = abs(sweep - 2 * math.pi) < 1e-9
    cols = segments if full else segments + 1

    def point(i, j):
        r, h = profile[i]
        a = start + sweep * j / segments
        if radius_fn:
            r = radius_fn(r, h, a, i)
        if axis == "y":
            return (r * math.cos(a), h, -r * math.sin(a))
        return (r * math.cos(a), r * math.sin(a), h)  # axis z

    return grid(mesh, len(profile), cols, point, wrap_cols=full, flip=not flip)


def box(mesh, lo, hi, transform=None):
    """An axis-aligned box with flat faces (4 vertices per face), optionally moved by
    transform(p) -> p (a rigid motion)."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    faces = [
        ((x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)),  # +x
        ((x0, y0, z1), (x0, y1, z1), (x0, y1, z0), (x0, y0, z0)),  # -x
        ((x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)),  # +y
        ((x0, y0, z1), (x0, y0, z0), (x1, y0, z0), (x1, y0, z1)),  # -y
        ((x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)),  # +z
        ((x1, y0, z0), (x0, y0, z0), (x0, y1, z0), (x1, y1, z0)),  # -z
    ]
    for quad in faces:
        if transform:
            quad = [transform(p) for p in quad]
        n = cross(sub(quad[2], quad[0]), sub(quad[3], quad[1]))
        ids = [mesh.vertex(p, n) for p in quad]
        mesh.face(*ids)


def rounded_box(mesh, lo, hi, radius, steps=3, transform=None):
    """A box with its edges and corners rounded by `radius` (smooth normals): each
    face of a cube, subdivided more finely near its edges, is pushed onto the
    rounded surface. transform(p) -> p may move it rigidly."""
    c = scale(add(lo, hi), 0.5)
    half = scale(sub(hi, lo), 0.5)
    radius = min(radius, *half)
    inner = tuple(h - radius for h in half)

    def to_surface(q):
        p = tuple(q[k] * half[k] for k in range(3))
        core = tuple(max(-inner[k], min(inner[k], p[k])) for k in range(3))
        d = normalize(sub(p, core))
        return add(c, add(core, scale(d, radius))), d

    def axis_samples(k):
        fr = radius / half[k]
        out = [-1.0 + fr * (1 - math.cos(0.5 * math.pi * t / steps)) for t in range(steps + 1)]
        return out + [-x for x in reversed(out)]

    for axis in range(3):
        u_axis, v_axis = [(1, 2), (2, 0), (0, 1)][axis]
        for sign in (-1.0, 1.0):
            us, vs = axis_samples(u_axis), axis_samples(v_axis)
            ids = []
            for a in us:
                row = []
                for b in vs:
                    q = [0.0, 0.0, 0.0]
                    q[axis], q[u_axis], q[v_axis] = sign, a, b
                    p, nrm = to_surface(q)
                    if transform:
                        p2 = transform(p)
                        nrm = sub(transform(add(p, nrm)), p2)
                        p = p2
                    row.append(mesh.vertex(p, nrm))
                ids.append(row)
            for i in range(len(us) - 1):
                for j in range(len(vs) - 1):
                    a_, b_, c_, d_ = ids[i][j], ids[i + 1][j], ids[i + 1][j + 1], ids[i][j + 1]
                    if sign > 0:
                        mesh.face(a_, b_, c_, d_)
                    else:
                        mesh.face(a_, d_, c_, b_)


def smoothstep(e0, e1, x):
    t = max(0.0, min(1.0, (x - e0) / (e1 - e0)))
    return t * t * (3 - 2 * t)


def spline(points, x):
    """Monotone piecewise cubic (Fritsch-Carlson) through points sorted by x."""
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    n = len(points)
    if x <= xs[0]:
        return ys[0]
    if x >= xs[-1]:
        return ys[-1]
    d = [(ys[k + 1] - ys[k]) / (xs[k + 1] - xs[k]) for k in range(n - 1)]
    m = [d[0]] + [0.0 if d[k - 1] * d[k] <= 0 else 0.5 * (d[k - 1] + d[k]) for k in range(1, n - 1)] + [d[-1]]
    for k in range(n - 1):
        if d[k] == 0:
            m[k] = m[k + 1] = 0.0
        else:
            a, b = m[k] / d[k], m[k + 1] / d[k]
            s = a * a + b * b
            if s > 9:
                t = 3 / math.sqrt(s)
                m[k], m[k + 1] = t * a * d[k], t * b * d[k]
    k = max(i for i in range(n - 1) if xs[i] <= x)
    h = xs[k + 1] - xs[k]
    t = (x - xs[k]) / h
    h00, h10 = 2 * t ** 3 - 3 * t ** 2 + 1, t ** 3 - 2 * t ** 2 + t
    h01, h11 = -2 * t ** 3 + 3 * t ** 2, t ** 3 - t ** 2
    return h00 * ys[k] + h10 * h * m[k] + h01 * ys[k + 1] + h11 * h * m[k + 1]


def spow(x, e):
    return math.copysign(abs(x) ** e, x)


# ---------------------------------------------------------------------------------
# The car.

CAR_LENGTH, CAR_HALF_WIDTH = 4.5, 0.9
WHEEL_X, WHEEL_Y, ARCH_RADIUS = (1.36, -1.36), 0.33, 0.375
# Side profile (x, y) from the rear (-x) to the front (+x): the top of the lower body
# (boot lid, belt line, bonnet) and its lower edge (sills, bumpers).
BODY_TOP = [(-2.25, 0.60), (-2.21, 0.78), (-2.12, 0.92), (-1.95, 0.985), (-1.5, 1.0), (-1.0, 0.985),
            (0.0, 0.955), (0.9, 0.905), (1.5, 0.84), (1.95, 0.77), (2.15, 0.70), (2.25, 0.52)]
BODY_BOTTOM = [(-2.25, 0.36), (-2.1, 0.27), (-1.8, 0.2), (-1.0, 0.17), (1.0, 0.17), (1.8, 0.19),
               (2.1, 0.24), (2.25, 0.33)]
# Greenhouse: the roof line from the rear window's foot to the windscreen's foot.
GREENHOUSE_REAR, GREENHOUSE_FRONT = -1.5, 0.93
ROOF = [(GREENHOUSE_REAR, 0.0), (-1.15, 1.22), (-0.8, 1.38), (-0.4, 1.43), (0.05, 1.43), (0.32, 1.38),
        (GREENHOUSE_FRONT, 0.0)]
SECTION_TOP, SECTION_BOTTOM = 4.0, 6.0   # superellipse exponents of the body section
GREENHOUSE_INSET = 0.86                  # greenhouse foot half-width / body half-width


def car_half_width(x):
    u = x / (0.5 * CAR_LENGTH)
    p = 4.5 if u > 0 else 6.0
    w = CAR_HALF_WIDTH * max(0.0, 1.0 - abs(u) ** p) ** (1.0 / p)
    return w * (1.0 - 0.06 * max(0.0, u) ** 2)


def car_bottom(x):
    y = spline(BODY_BOTTOM, x)
    for wx in WHEEL_X:
        d = x - wx
        if abs(d) < ARCH_RADIUS:
            y = max(y, WHEEL_Y + math.sqrt(ARCH_RADIUS ** 2 - d * d))
    return y


def body_section(x, theta):
    """Point of the lower body's section at station x, angle theta (0 = the +z side,
    pi/2 = top): a superellipse, rounder on top than below."""
    w = car_half_width(x)
    top, bottom = spline(BODY_TOP, x), car_bottom(x)
    yc, hh = 0.5 * (top + bottom), 0.5 * (top - bottom)
    c, s = math.cos(theta), math.sin(theta)
    n = SECTION_TOP if s > 0 else SECTION_BOTTOM
    return (x, yc + hh * spow(s, 2.0 / n), w * spow(c, 2.0 / n))


def greenhouse_foot(x):
    """Height and half-width where the greenhouse meets the body (1 cm inside it)."""
    w = car_half_width(x)
    top, bottom = spline(BODY_TOP, x), car_bottom(x)
    yc, hh = 0.5 * (top + bottom), 0.5 * (top - bottom)
    frac = (1.0 - GREENHOUSE_INSET ** SECTION_TOP) ** (1.0 / SECTION_TOP)
    return yc + hh * frac - 0.01, GREENHOUSE_INSET * w


def greenhouse_point(x, theta):
    foot, wg = greenhouse_foot(x)
    ends = [(GREENHOUSE_REAR, greenhouse_foot(GREENHOUSE_REAR)[0])] + ROOF[1:-1] + \
        [(GREENHOUSE_FRONT, greenhouse_foot(GREENHOUSE_FRONT)[0])]
    h = max(0.0, spline(ends, x) - foot)
    n = 2.6
    f = spow(math.sin(theta), 2.0 / n)
    z = wg * spow(math.cos(theta), 2.0 / n) * (1.0 - 0.24 * f)
    return (x, foot + h * f, z)


def car_meshes():
    body, glass, trim, interior = Mesh(), Mesh(), Mesh(normals=False), Mesh(normals=False)
    chrome, head_lens, tail_cover = Mesh(), Mesh(), Mesh()
    half = 0.5 * CAR_LENGTH
    stations = 151

    def station_x(i):
        t = -1.0 + 2.0 * i / (stations - 1)
        return half * math.sin(0.5 * math.pi * t)

    # Lower body, all around. Parts of its surface take other materials: the top of
    # the section inside the greenhouse's foot along the cabin is the dark cabin floor
    # (seen through the glass); grille, bumper lips and sills are black trim; the lamp
    # reflectors are chrome, under a clear lens (head lamps) or a red cover (tail
    # lamps) that follows the body 1 cm further out.
    cols = 64

    def body_pt(i, j):
        return body_section(station_x(i), 2 * math.pi * j / cols)

    def body_part(i, j):
        x = 0.5 * (station_x(i) + station_x(i + 1))
        th = 2 * math.pi * (j + 0.5) / cols
        p = body_section(x, th)
        n = normalize(cross(sub(body_pt(i + 1, j), body_pt(i, j)), sub(body_pt(i, j + 1), body_pt(i, j))))
        y, az = p[1], abs(p[2])
        a = math.atan2(math.sin(th), abs(math.cos(th)))   # up from the side of the section, either side
        w = car_half_width(x)
        if GREENHOUSE_REAR + 0.02 < x < GREENHOUSE_FRONT - 0.02 and math.sin(th) > 0 and \
                abs(math.cos(th)) ** (2.0 / SECTION_TOP) < GREENHOUSE_INSET - 0.02:
            return "cabin"
        if x > 1.5 and 0.44 < w < 0.78 and 0.16 < a < 0.52:
            return "head"      # the front corners, outboard of the grille
        if x < -1.5 and 0.34 < w < 0.8 and 0.45 < a < 1.05:
            return "tail"
        if x > 1.5 and w < 0.42 and -0.55 < a < 0.12:
            return "trim"      # grille
        return "paint"

    parts = {}

    def part_of(i, j):
        if (i, j) not in parts:
            parts[(i, j)] = body_part(i, j)
        return parts[(i, j)]

    for mesh, name in ((body, "paint"), (interior, "cabin"), (trim, "trim")):
        grid(mesh, stations, cols, body_pt, wrap_cols=True, keep=lambda i, j, name=name: part_of(i, j) == name)
    grid(chrome, stations, cols, body_pt, wrap_cols=True, keep=lambda i, j: part_of(i, j) in ("head", "tail"))

    def offset_pt(i, j, d=0.01):
        p = body_pt(i, j)
        i0, i1 = max(i - 1, 0), min(i + 1, stations - 1)
        n = normalize(cross(sub(body_pt(i1, j), body_pt(i0, j)), sub(body_pt(i, j + 1), body_pt(i, j - 1))))
        return add(p, scale(n, d))

    grid(head_lens, stations, cols, offset_pt, wrap_cols=True, keep=lambda i, j: part_of(i, j) == "head")
    grid(tail_cover, stations, cols, offset_pt, wrap_cols=True, keep=lambda i, j: part_of(i, j) == "tail")

    # Greenhouse: glass, roof and pillars (paint), B pillar (trim).
    gs = 73
    gcols = 44

    def gx(i):
        return GREENHOUSE_REAR + (GREENHOUSE_FRONT - GREENHOUSE_REAR) * i / (gs - 1)

    def g_pt(i, j):
        return greenhouse_point(gx(i), math.pi * j / (gcols - 1))

    side_band, rail_band = 0.92, 1.0   # theta limits (rad) from the foot: side glass, rail

    def part(i, j):
        x = 0.5 * (gx(i) + gx(i + 1))
        th = math.pi * (j + 0.5) / (gcols - 1)
        a = min(th, math.pi - th)
        if a < 0.05:
            return "trim"          # the window seal along the belt line
        if a < side_band:
            if -0.36 < x < -0.24:
                return "trim"      # B pillar
            if x < -1.02 or x > 0.86:
                return "paint"     # C pillar, the base of the A pillar
            return "glass"
        if a < rail_band:
            return "paint"         # A pillars, roof rails, C pillars
        if x > 0.36:
            return "glass"         # windscreen
        if x < -0.84:
            return "glass"         # rear window
        return "paint"             # roof

    grid(body, gs, gcols, g_pt, keep=lambda i, j: part(i, j) == "paint")
    grid(trim, gs, gcols, g_pt, keep=lambda i, j: part(i, j) == "trim")
    pts = grid(glass, gs, gcols, g_pt, keep=lambda i, j: part(i, j) == "glass")

    # The glass's inner surface, 5 mm in, facing into the cabin.
    def inner_pt(i, j):
        p = pts[i][j]
        i0, i1 = max(i - 1, 0), min(i + 1, gs - 1)
        j0, j1 = max(j - 1, 0), min(j + 1, gcols - 1)
        n = normalize(cross(sub(pts[i1][j], pts[i0][j]), sub(pts[i][j1], pts[i][j0])))
        return sub(p, scale(n, 0.005))

    grid(glass, gs, gcols, inner_pt, keep=lambda i, j: part(i, j) == "glass", flip=True)

    # Trim beside the body surface: door mirrors and handles.
    for zs in (-1.0, 1.0):
        # Door mirror: a stalk and a housing, by the A pillar's foot.
        foot, wg = greenhouse_foot(0.78)
        rounded_box(trim, (0.73, foot - 0.01, 0.0), (0.80, foot + 0.05, 0.12), 0.02, steps=2,
                    transform=lambda p, zs=zs, wg=wg: (p[0], p[1], zs * (wg - 0.02 + p[2])))
        rounded_box(trim, (0.71, foot + 0.03, 0.0), (0.82, foot + 0.13, 0.16), 0.04, steps=2,
                    transform=lambda p, zs=zs, wg=wg: (p[0], p[1], zs * (wg + 0.06 + p[2])))
        # Door handles on the front and rear doors.
        for hx in (0.05, -0.85):
            y = 0.86
            rounded_box(trim, (hx - 0.09, y - 0.018, -0.02), (hx + 0.09, y + 0.018, 0.012), 0.01, steps=1,
                        transform=lambda q, zs=zs, hx=hx: (q[0], q[1], zs * (car_half_width(hx) * 0.985 + q[2])))

    # Interior: dashboard, seats, steering wheel (left-hand drive: the driver at -z).
    rounded_box(interior, (0.28, 0.80, -0.6), (0.62, 0.99, 0.6), 0.05, steps=2)        # dashboard
    for z in (-0.34, 0.34):
        rounded_box(interior, (-0.32, 0.55, z - 0.22), (-0.14, 1.2, z + 0.22), 0.07, steps=2)    # front backrest
        rounded_box(interior, (-0.27, 1.18, z - 0.12), (-0.17, 1.31, z + 0.12), 0.045, steps=2)  # headrest
    rounded_box(interior, (-1.06, 0.55, -0.6), (-0.9, 1.12, 0.6), 0.08, steps=2)      # rear bench back
    for z in (-0.38, 0.38):
        rounded_box(interior, (-1.04, 1.1, z - 0.12), (-0.95, 1.21, z + 0.12), 0.045, steps=2)  # rear headrests
    # Steering wheel: a torus of radius 0.19 m, tilted back 25 degrees, with a hub.
    wheel = Mesh(normals=False)
    cx, cy, cz = 0.22, 1.02, -0.34
    ring = 12
    major, minor = 0.185, 0.016

    def local_torus(i, j):
        a, b = 2 * math.pi * i / 40, 2 * math.pi * j / ring
        r = major + minor * math.cos(b)
        return (minor * math.sin(b), r * math.sin(a), r * math.cos(a))  # axis +x

    ct, st = math.cos(math.radians(25.0)), math.sin(math.radians(25.0))

    def to_car(p):
        # Tilt the column axis (+x) up by 25 degrees about z, then move into the cabin.
        x, y, z = p
        return (cx + ct * x - st * y, cy + st * x + ct * y, cz + z)

    grid(wheel, 41, ring, lambda i, j: to_car(local_torus(i, j)), wrap_cols=True)
    rounded_box(wheel, (-0.03, -0.05, -0.06), (0.03, 0.05, 0.06), 0.02, transform=to_car)
    interior.append(wheel)
    return body, glass, trim, interior, chrome, head_lens, tail_cover


def tire_mesh():
    """Tyre 225/45 R18: outer radius 0.33 m, bead radius 0.2286 m, width 0.225 m."""
    m = Mesh(normals=False)
    bead, outer, half_w = 0.2286, 0.33, 0.1125
    profile = []
    # Inner sidewall (z = -half_w side) from the bead up to the shoulder.
    for k in range(8):
        t = k / 8
        r = bead + (outer - 0.018 - bead) * t
        bulge = 0.012 * math.sin(math.pi * t)
        profile.append((r, -half_w + 0.006 - bulge))
    # Shoulder, tread and the other shoulder: a rounded crown.
    n_crown = 40
    for k in range(n_crown + 1):
        t = k / n_crown
        z = -half_w + 2 * half_w * t
        e = abs(2 * t - 1)  # 0 in the middle, 1 at the edges
        r = outer - 0.018 * max(0.0, (e - 0.78) / 0.22) ** 2 if e > 0.78 else outer
        if e > 0.95:
            z = math.copysign(half_w - 0.004 * (1 - (e - 0.95) / 0.05), z)
        profile.append((r, z))
    for k in range(1, 9):
        t = k / 8
        r = outer - 0.018 - (outer - 0.018 - bead) * t
        bulge = 0.012 * math.sin(math.pi * t)
        profile.append((r, half_w - 0.006 + bulge))
    grooves = (-0.066, -0.022, 0.022, 0.066)
    sipes = 64

    def tread(r, h, a, i):
        if r < outer - 0.0005:
            return r
        if any(abs(h - g) < 0.0055 for g in grooves):
            return r - 0.008
        phase = a * sipes / (2 * math.pi) + (h / 0.04) * (1 if h > 0 else -1)
        if (phase - math.floor(phase)) < 0.14 and abs(h) > 0.03:
            return r - 0.006
        return r

    lathe(m, profile, 200, radius_fn=tread, axis="z")
    return m


def rim_mesh():
    """Five-spoke 18-inch rim with a brake disc, axis +z, the face at +z."""
    m = Mesh(normals=False)
    seg = 200
    # Barrel: the inside of the rim seen between the spokes (faces the axis).
    barrel = [(0.229, 0.1), (0.216, 0.092), (0.212, 0.0), (0.214, -0.1)]
    lathe(m, barrel, 120, axis="z", flip=False)
    # Lip: the outer flange.
    lip = [(0.212, 0.092), (0.224, 0.104), (0.231, 0.1), (0.232, 0.085)]
    lathe(m, lip, 120, axis="z")
    # Spoke face: a dish between the hub (r = 0.075) and the barrel (r = 0.212).
    rings = 24

    def face_pt(i, j):
        r = 0.06 + (0.214 - 0.06) * i / (rings - 1)
        a = 2 * math.pi * j / seg
        z = 0.098 - 0.03 * smoothstep(0.08, 0.2, r) + 0.004 * math.cos(math.pi * (r - 0.06) / 0.154)
        return (r * math.cos(a), r * math.sin(a), z)

    def spoke(i, j):
        r = 0.06 + (0.214 - 0.06) * (i + 0.5) / (rings - 1)
        if r < 0.1:
            return True  # the hub is solid
        a = 2 * math.pi * (j + 0.5) / seg
        sector = 2 * math.pi / 5
        d = (a + 0.5 * sector) % sector - 0.5 * sector
        half_width = (0.03 + 0.012 * (r - 0.1) / 0.114) / r   # spokes widen outwards
        return abs(d) < half_width

    # The dish faces +z: rows along r, columns along the angle (r x angle = +z).
    grid(m, rings, seg, face_pt, wrap_cols=True, keep=spoke)
    # Hub cap.
    cap = [(0.0, 0.103), (0.03, 0.102), (0.06, 0.098)]
    lathe(m, [(r, h) for r, h in reversed(cap)], 60, axis="z", flip=True)
    # Brake disc and hat, behind the spokes.
    disc = [(0.175, -0.02), (0.175, 0.005), (0.09, 0.005), (0.09, 0.03), (0.06, 0.03)]
    lathe(m, disc, 120, axis="z", flip=True)
    return m


# ---------------------------------------------------------------------------------
# Glassware and tableware (scenes/glass.json). Closed profiles (r, h) from the axis at
# the bottom, up the outside, over the rim, down the inside and back to the axis, so
# that each is one closed solid whose normals face out of the glass. A filled vessel
# is one solid of glass and water (their indices differ by 0.17; one dielectric).

def curve(f, a, b, n):
    return [f(a + (b - a) * k / n) for k in range(n + 1)]


def wine_glass_profile():
    foot_r, stem_r, top, fill = 0.036, 0.0042, 0.205, 0.17
    pts = [(0.0, 0.0), (foot_r * 0.96, 0.0), (foot_r, 0.0015), (foot_r * 0.95, 0.003)]
    pts += curve(lambda t: (stem_r + (foot_r * 0.9 - stem_r) * (1 - t) ** 3, 0.003 + 0.012 * t), 0.0, 1.0, 6)[1:]
    pts += [(stem_r, 0.03), (stem_r, 0.07)]

    def outer(h):  # the bowl from the stem (h = 0.078) to the rim
        t = (h - 0.078) / (top - 0.078)
        return 0.0075 + 0.0355 * math.sin(min(1.0, t / 0.55) * 0.5 * math.pi) ** 0.8 - 0.008 * max(0.0, (t - 0.55) / 0.45) ** 2
    pts += curve(lambda h: (outer(h), h), 0.078, top, 15)
    wall = 0.0014
    pts += [(outer(top) - 0.5 * wall, top + 0.0008)]
    pts += curve(lambda h: (outer(h) - wall, h), top, fill, 3)
    pts += [(0.0, fill)]
    return pts


def tumbler_profile():
    r0, r1, top, base, wall, fill = 0.033, 0.038, 0.105, 0.012, 0.0025, 0.096
    pts = [(0.0, 0.0), (r0 - 0.003, 0.0), (r0, 0.003)]
    pts += curve(lambda h: (r0 + (r1 - r0) * h / top, h), 0.004, top, 8)
    pts += [(r1 - 0.5 * wall, top + 0.001)]
    pts += curve(lambda h: (r0 + (r1 - r0) * h / top - wall, h), top, fill, 2)
    pts += [(0.0, fill)]
    return pts


def carafe_profile():
    top, fill = 0.27, 0.245

    def outer(h):
        if h < 0.16:  # a round belly
            return 0.045 + 0.03 * math.sin(math.pi * min(1.0, h / 0.2)) ** 0.7
        t = (h - 0.16) / (top - 0.16)
        return 0.075 * (1 - smoothstep(0.0, 0.55, t)) * 0.7 + 0.024 + 0.008 * smoothstep(0.75, 1.0, t)
    pts = [(0.0, 0.0), (0.042, 0.0), (0.045, 0.004)]
    pts += curve(lambda h: (outer(h), h), 0.006, top, 24)
    wall = 0.0025
    pts += [(outer(top) - 0.5 * wall, top + 0.0015)]
    pts += curve(lambda h: (outer(h) - wall, h), top, fill, 2)
    pts += [(0.0, fill)]
    return pts


def bowl_profile():
    """A thick solid glass fruit bowl (empty: the fruit sits in it)."""
    pts = [(0.0, 0.0), (0.06, 0.0), (0.062, 0.004)]
    pts += curve(lambda t: (0.062 + 0.078 * math.sin(0.5 * math.pi * t), 0.004 + 0.086 * t ** 1.6), 0.0, 1.0, 10)[1:]
    pts += [(0.142, 0.092), (0.136, 0.093)]
    pts += curve(lambda t: (0.134 * math.sin(0.5 * math.pi * (1 - t)) + 0.0, 0.09 - 0.074 * (1 - (1 - t) ** 1.6)),
                 0.0, 1.0, 10)[1:]
    pts += [(0.0, 0.016)]
    return pts


def vase_profile():
    """A heavy vase, solid glass below and water above, a flared rim."""
    top, fill = 0.24, 0.225

    def outer(h):
        t = h / top
        return 0.048 + 0.018 * math.sin(math.pi * t * 0.9) - 0.02 * smoothstep(0.6, 0.85, t) + 0.02 * smoothstep(0.85, 1.0, t)
    pts = [(0.0, 0.0), (0.044, 0.0), (0.048, 0.004)]
    pts += curve(lambda h: (outer(h), h), 0.006, top, 18)
    wall = 0.005
    pts += [(outer(top) - 0.5 * wall, top + 0.002)]
    pts += curve(lambda h: (outer(h) - wall, h), top, fill, 2)
    pts += [(0.0, fill)]
    return pts


def plate_profile():
    """A porcelain dinner plate, 27 cm across."""
    return [(0.0, 0.0), (0.075, 0.0), (0.078, 0.006), (0.085, 0.012), (0.11, 0.017), (0.132, 0.022), (0.135, 0.021),
            (0.134, 0.018), (0.11, 0.013), (0.085, 0.008), (0.075, 0.006), (0.0, 0.006)]


def candlestick_profile():
    pts = [(0.0, 0.0), (0.05, 0.0), (0.05, 0.006), (0.04, 0.012), (0.016, 0.02), (0.012, 0.04), (0.018, 0.06),
           (0.011, 0.08), (0.011, 0.17), (0.02, 0.185), (0.026, 0.19), (0.026, 0.196), (0.011, 0.198),
           (0.011, 0.203)]
    return pts + [(0.0, 0.203)]


def candle_profile():
    return [(0.0, 0.0), (0.0105, 0.0), (0.0105, 0.2), (0.009, 0.205), (0.0, 0.206)]


def glassware():
    out = {}
    for name, profile, segments, normals in (("wine_glass", wine_glass_profile(), 48, True),
                                             ("tumbler", tumbler_profile(), 48, True),
                                             ("carafe", carafe_profile(), 56, True),
                                             ("bowl", bowl_profile(), 56, True),
                                             ("vase", vase_profile(), 48, True),
                                             ("plate", plate_profile(), 48, True),
                                             ("candlestick", candlestick_profile(), 40, True),
                                             ("candle", candle_profile(), 24, True)):
        m = Mesh(normals=normals)
        lathe(m, profile, segments)
        out[name] = m
    return out


# ---------------------------------------------------------------------------------
# Furniture (scenes/room.json, scenes/glass.json), each standing on y = 0.

def chair_mesh():
    """A dining chair: seat 0.44 x 0.42 m at 0.46 m, a backrest of two posts and
    three rails, four tapered legs; facing +z (the sitter looks along +z)."""
    m = Mesh()
    rounded_box(m, (-0.22, 0.43, -0.21), (0.22, 0.47, 0.21), 0.015, steps=2)      # seat
    for x in (-0.19, 0.19):
        for z in (-0.18, 0.18):
            top = 0.43 if z > 0 else 0.95
            rounded_box(m, (x - 0.018, 0.0, z - 0.018), (x + 0.018, top, z + 0.018), 0.008, steps=1)
    for y in (0.62, 0.74, 0.86):
        rounded_box(m, (-0.19, y, -0.2), (0.19, y + 0.05, -0.165), 0.01, steps=1)   # back rails
    for z in (-0.18, 0.18):
        rounded_box(m, (-0.19, 0.16, z - 0.01), (0.19, 0.19, z + 0.01), 0.005, steps=1)  # stretchers
    return m


def sofa_mesh():
    """A three-seat sofa 2.1 m wide, 0.9 m deep, seat at 0.44 m, facing +z."""
    m = Mesh()
    rounded_box(m, (-1.05, 0.08, -0.45), (1.05, 0.36, 0.42), 0.05, steps=2)     # base
    rounded_box(m, (-1.05, 0.08, -0.45), (1.05, 0.85, -0.25), 0.07, steps=2)    # back
    for x0 in (-1.05, 0.87):
        rounded_box(m, (x0, 0.08, -0.45), (x0 + 0.18, 0.64, 0.44), 0.07, steps=2)   # arms
    for k in range(3):
        x0 = -0.87 + k * 0.58
        rounded_box(m, (x0 + 0.005, 0.36, -0.25), (x0 + 0.575, 0.47, 0.42), 0.05, steps=2)  # seat cushions
        rounded_box(m, (x0 + 0.01, 0.46, -0.26), (x0 + 0.57, 0.82, -0.1), 0.06, steps=2)    # back cushions
    for x in (-0.98, 0.98):
        for z in (-0.38, 0.36):
            rounded_box(m, (x - 0.025, 0.0, z - 0.025), (x + 0.025, 0.09, z + 0.025), 0.01, steps=1)
    return m


def armchair_mesh():
    """An armchair 0.85 m wide, facing +z."""
    m = Mesh()
    rounded_box(m, (-0.42, 0.08, -0.42), (0.42, 0.36, 0.4), 0.05, steps=2)
    rounded_box(m, (-0.42, 0.08, -0.42), (0.42, 0.85, -0.24), 0.07, steps=2)
    for x0 in (-0.42, 0.26):
        rounded_box(m, (x0, 0.08, -0.42), (x0 + 0.16, 0.62, 0.42), 0.07, steps=2)
    rounded_box(m, (-0.26, 0.36, -0.24), (0.26, 0.47, 0.4), 0.05, steps=2)
    for x in (-0.36, 0.36):
        for z in (-0.36, 0.34):
            rounded_box(m, (x - 0.025, 0.0, z - 0.025), (x + 0.025, 0.09, z + 0.025), 0.01, steps=1)
    return m


def lamp_shade_mesh(bottom_r, top_r, height, segments=48):
    """A drum or cone shade, open at both ends (a single surface, seen from both sides)."""
    m = Mesh()
    lathe(m, curve(lambda t: (bottom_r + (top_r - bottom_r) * t, height * t), 0.0, 1.0, 4), segments)
    return m


def plant_mesh():
    """Leaves of a potted plant (a fan of bent, pointed leaves), from a pot rim at
    y = 0: 14 leaves, each a strip of 10 x 2 quads."""
    m = Mesh()
    rng = 12345

    def rand():
        nonlocal rng
        rng = (1103515245 * rng + 12345) & 0x7FFFFFFF
        return rng / 0x7FFFFFFF

    for k in range(14):
        yaw = 2 * math.pi * k / 14 + 0.3 * rand()
        length = 0.35 + 0.25 * rand()
        rise = 0.9 + 0.5 * rand()
        width = 0.045 + 0.02 * rand()

        def pt(i, j, yaw=yaw, length=length, rise=rise, width=width):
            t = i / 10
            w = width * math.sin(math.pi * min(1.0, t * 1.15)) * (j - 1)
            r = length * t
            y = length * (rise * t - 1.1 * t * t)
            c, s = math.cos(yaw), math.sin(yaw)
            return (c * r - s * w, y + 0.02 * abs(j - 1), -(s * r + c * w))
        grid(m, 11, 3, pt)
    return m


def pot_mesh():
    """A plant pot with soil: rim radius 0.14 m, 0.3 m high (the plant's y = 0 at its rim)."""
    m = Mesh()
    lathe(m, [(0.0, 0.0), (0.1, 0.0), (0.14, 0.3), (0.15, 0.31), (0.13, 0.31), (0.13, 0.285), (0.0, 0.285)], 40)
    return m


def window_frame_mesh():
    """The glass scene's window in the wall x = -2.5: opening z in [-0.6, 0.6], y in
    [0.9, 2.25]; a 0.15 m reveal, a sill, a frame and a cross of glazing bars (the
    panes themselves are left out: open casements)."""
    m = Mesh(normals=False)
    x0, x1, top = -2.65, -2.5, 2.25
    box(m, (x0, 0.86, -0.6), (x1, 0.9, 0.6))          # reveal: bottom, top, sides
    box(m, (x0, top, -0.6), (x1, top + 0.04, 0.6))
    box(m, (x0, 0.9, -0.64), (x1, top, -0.6))
    box(m, (x0, 0.9, 0.6), (x1, top, 0.64))
    box(m, (x1 - 0.005, 0.86, -0.72), (x1 + 0.06, 0.9, 0.72))   # sill
    f = 0.05
    box(m, (x0 + 0.03, 0.9, -0.6), (x0 + 0.08, 0.9 + f, 0.6))   # frame
    box(m, (x0 + 0.03, top - f, -0.6), (x0 + 0.08, top, 0.6))
    box(m, (x0 + 0.03, 0.9, -0.6), (x0 + 0.08, top, -0.6 + f))
    box(m, (x0 + 0.03, 0.9, 0.6 - f), (x0 + 0.08, top, 0.6))
    box(m, (x0 + 0.035, 0.9, -0.02), (x0 + 0.075, top, 0.02))   # glazing bars
    box(m, (x0 + 0.035, 1.555, -0.6), (x0 + 0.075, 1.595, 0.6))
    return m


def coffee_frame_mesh():
    """The room's coffee table frame under its glass top: a rectangle of 2 cm steel
    bars at y in [0.38, 0.4] round x in [-1.05, 0.05], z in [-1.05, -0.45]."""
    m = Mesh(normals=False)
    x0, x1, z0, z1, y0, y1, b = -1.03, 0.03, -1.03, -0.47, 0.38, 0.4, 0.02
    box(m, (x0, y0, z0), (x1, y1, z0 + b))
    box(m, (x0, y0, z1 - b), (x1, y1, z1))
    box(m, (x0, y0, z0 + b), (x0 + b, y1, z1 - b))
    box(m, (x1 - b, y0, z0 + b), (x1, y1, z1 - b))
    return m


def sconce_mesh():
    """A wall sconce: a half-cone uplighter bowl 0.24 m wide, its flat back on the
    wall z = 0, open at the top (the light sits inside it)."""
    m = Mesh()
    profile = curve(lambda t: (0.03 + 0.09 * t ** 0.8, 0.12 * t), 0.0, 1.0, 5)
    lathe(m, [(0.0, 0.0)] + profile, 24, start=0.0, sweep=-math.pi)
    return m


def curtain_mesh(width, height, folds, depth=0.05):
    """A curtain hanging in folds: a sine-pleated sheet in the x-y plane (width along
    x from 0, top at y = height), pleats along z."""
    m = Mesh()
    cols = folds * 6 + 1

    def pt(i, j):
        y = height * i / 4
        x = width * j / (cols - 1)
        return (x, y, 0.5 * depth * math.sin(2 * math.pi * folds * j / (cols - 1)))
    grid(m, 5, cols, pt)
    return m


def bookcase_mesh():
    """A bookcase against the wall x = -2.75: 0.3 m deep, 1.4 m wide (z in [0, 1.4]),
    2.1 m high, five shelves (tops at 0.35, 0.75, 1.15, 1.55, 1.95 m)."""
    m = Mesh(normals=False)
    x0, x1 = -2.75, -2.45
    box(m, (x0, 0.0, -0.02), (x1, 2.1, 0.0))        # sides
    box(m, (x0, 0.0, 1.4), (x1, 2.1, 1.42))
    box(m, (x0, 2.08, -0.02), (x1, 2.12, 1.42))     # top
    box(m, (x0, 0.0, 0.0), (x1, 0.08, 1.4))         # plinth
    for y in (0.35, 0.75, 1.15, 1.55, 1.95):
        box(m, (x0, y - 0.025, 0.0), (x1, y, 1.4))
    box(m, (x0, 0.0, 0.0), (x0 + 0.01, 2.08, 1.4))  # back
    return m


# ---------------------------------------------------------------------------------

def main():
    written = []

    def out(mesh, name, comment):
        written.append((mesh.write(name, comment), mesh.triangles()))

    body, glass, trim, interior, chrome, head_lens, tail_cover = car_meshes()
    out(body, "car_body.obj", "car: painted body shell, roof and pillars")
    out(glass, "car_glass.obj", "car: windscreen, side and rear windows, 5 mm slabs")
    out(trim, "car_trim.obj", "car: black trim")
    out(interior, "car_interior.obj", "car: cabin")
    out(chrome, "car_chrome.obj", "car: lamp reflectors")
    out(head_lens, "car_lamps.obj", "car: headlamp lenses")
    out(tail_cover, "car_taillamps.obj", "car: tail lamp covers")
    out(tire_mesh(), "tire.obj", "tyre 225/45 R18, axis +z")
    out(rim_mesh(), "rim.obj", "five-spoke 18-inch rim and brake disc, axis +z")
    for name, mesh in glassware().items():
        out(mesh, name + ".obj", "glass scene: " + name.replace("_", " ") + ", base at y = 0, axis +y")
    out(window_frame_mesh(), "window_frame.obj", "glass scene: window reveal, sill, frame and bars")
    out(chair_mesh(), "chair.obj", "dining chair, facing +z")
    out(sofa_mesh(), "sofa.obj", "three-seat sofa, facing +z")
    out(armchair_mesh(), "armchair.obj", "armchair, facing +z")
    out(lamp_shade_mesh(0.25, 0.07, 0.24), "pendant_shade.obj", "pendant lamp shade, open cone")
    out(lamp_shade_mesh(0.2, 0.16, 0.28, 40), "lamp_shade.obj", "floor and table lamp shade, open drum")
    out(plant_mesh(), "plant.obj", "plant leaves")
    out(pot_mesh(), "pot.obj", "plant pot with soil")
    out(bookcase_mesh(), "bookcase.obj", "room: bookcase against the wall x = -2.75")
    out(coffee_frame_mesh(), "coffee_frame.obj", "room: coffee table frame")
    out(sconce_mesh(), "sconce.obj", "wall sconce bowl, back on z = 0")
    out(curtain_mesh(0.7, 2.4, 5), "curtain.obj", "curtain 0.7 m x 2.4 m in five folds")
    if "--stats" in sys.argv:
        total_bytes = 0
        for path, tris in written:
            size = os.path.getsize(path)
            total_bytes += size
            print("%-22s %8d triangles %9d bytes" % (os.path.basename(path), tris, size))
        print("%-22s %8d triangles %9d bytes" % ("total", sum(t for _, t in written), total_bytes))


if __name__ == "__main__":
    main()
