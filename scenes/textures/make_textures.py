#!/usr/bin/env python3
"""Writes the demo scene's textures (scenes/demo.json), so that the PNGs committed
next to this script can be regenerated and checked. Standard library only (zlib),
deterministic output.

    python3 scenes/textures/make_textures.py    # writes floor_tiles.png here

floor_tiles.png: 256 x 256 sRGB, 4 x 4 square tiles in two alternating terracotta
tones with 4-texel grout lines and a faint per-tile variation, so that tiling
(uv_repeat in the scene) and texture filtering are both visible in a render.
"""
import math
import os
import struct
import zlib


def write_png(path, width, height, rows):
    """rows: one bytes object of width * 3 RGB bytes per row, top row first."""
    raw = b"".join(b"\x00" + row for row in rows)  # filter type 0 on every row

    def chunk(kind, data):
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # 8-bit RGB
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) +
                chunk(b"IEND", b""))


def floor_tiles(size=256, tiles=4, grout=4):
    tile = size // tiles
    light, dark, grout_rgb = (196, 120, 82), (164, 92, 62), (70, 66, 62)
    rows = []
    for y in range(size):
        row = bytearray()
        for x in range(size):
            tx, ty = x // tile, y // tile
            in_grout = (x % tile) < grout // 2 or (x % tile) >= tile - grout // 2 or \
                       (y % tile) < grout // 2 or (y % tile) >= tile - grout // 2
            if in_grout:
                rgb = grout_rgb
            else:
                base = light if (tx + ty) % 2 == 0 else dark
                # A small fixed variation per tile (a hash of its position).
                shade = ((tx * 73 + ty * 151) % 17) - 8
                rgb = tuple(max(0, min(255, c + shade)) for c in base)
            row += bytes(rgb)
        rows.append(bytes(row))
    return rows


# ---------------------------------------------------------------------------------
# Textures of the seed scenes (scenes/glass.json, scenes/room.json). Each is built
# from a deterministic value noise (an integer hash, no random module), so that the
# bytes never change between runs or Python versions.

def _hash(x, y, seed):
    h = (x * 374761393 + y * 668265263 + seed * 2147483647) & 0xFFFFFFFF
    h = ((h ^ (h >> 13)) * 1274126177) & 0xFFFFFFFF
    return ((h ^ (h >> 16)) & 0xFFFF) / 65535.0


def _noise(x, y, seed, period_x=0, period_y=0):
    """Smooth value noise in [0, 1] at (x, y) in lattice units; tiles with the given
    periods (in lattice cells) when they are non-zero."""
    x0, y0 = int(x // 1), int(y // 1)
    fx, fy = x - x0, y - y0
    fx, fy = fx * fx * (3 - 2 * fx), fy * fy * (3 - 2 * fy)

    def h(i, j):
        if period_x:
            i %= period_x
        if period_y:
            j %= period_y
        return _hash(i, j, seed)
    a = h(x0, y0) + (h(x0 + 1, y0) - h(x0, y0)) * fx
    b = h(x0, y0 + 1) + (h(x0 + 1, y0 + 1) - h(x0, y0 + 1)) * fx
    return a + (b - a) * fy


def _fbm(x, y, seed, octaves=4, period=0):
    total, amp, norm = 0.0, 1.0, 0.0
    for o in range(octaves):
        f = 1 << o
        total += amp * _noise(x * f, y * f, seed + o, period * f, period * f)
        norm += amp
        amp *= 0.5
    return total / norm


def _mix(a, b, t):
    return tuple(int(round(max(0, min(255, ca + (cb - ca) * t)))) for ca, cb in zip(a, b))


def _image(width, height, pixel):
    rows = []
    for y in range(height):
        row = bytearray()
        for x in range(width):
            row += bytes(pixel(x, y))
        rows.append(bytes(row))
    return rows


def wood(size=256):
    """Table top: long grain along u, growth rings bent by noise; tiles in u and v."""
    light, dark = (176, 122, 78), (112, 68, 38)

    def px(x, y):
        u, v = x / size, y / size
        bend = _fbm(u * 4, v * 4, 11, 3, period=4)
        ring = 0.5 + 0.5 * math.sin(2 * math.pi * (v * 14 + bend * 3.0))
        streak = _fbm(u * 32, v * 2, 13, 2, period=2) * 0.35
        return _mix(light, dark, min(1.0, 0.55 * ring ** 3 + streak))
    return _image(size, size, px)


def parquet(size=256, planks=4):
    """Oak floor boards: `planks` boards across, each in lengths offset per row, a
    tone per board, grain along the board and thin dark joints; tiles."""
    board = size // planks

    def px(x, y):
        col = x // board
        length = size // 2
        shift = (col * 97) % length
        row = (y + shift) // length
        tone = _hash(col, row, 5)
        joint = (x % board) in (0, board - 1) or ((y + shift) % length) in (0, 1)
        if joint:
            return (58, 40, 26)
        base = _mix((196, 150, 100), (150, 104, 64), tone)
        grain = _fbm(x / size * 6, y / size * 48, 17 + col, 3, period=6)
        return _mix(base, (120, 82, 48), 0.45 * grain ** 2)
    return _image(size, size, px)


def wallpaper(size=128):
    """Regency stripes: broad sage stripes, a thin gold pin line, faint motifs."""
    def px(x, y):
        s = x % 64
        if s < 24:
            base = (168, 182, 160)
        elif s < 28 or 60 <= s:
            base = (196, 172, 110)
        else:
            base = (222, 220, 204)
        cx, cy = (x % 64) - 44, (y % 32) - 16
        if 28 <= s < 60 and cx * cx + 2 * cy * cy < 40:
            base = _mix(base, (176, 190, 168), 0.6)
        return _mix(base, (150, 150, 140), 0.12 * _fbm(x / 16, y / 16, 23, 2, period=8))
    return _image(size, size, px)


def linen(size=128, checks=8):
    """Table runner: a blue and white gingham weave (woven look: alternate threads)."""
    cell = size // checks

    def px(x, y):
        a, b = (x // cell) % 2, (y // cell) % 2
        blue = (a + b) / 2.0
        thread = 0.08 if (x + y) % 2 else 0.0
        return _mix((236, 232, 220), (52, 84, 150), blue - thread * (blue > 0))
    return _image(size, size, px)


def rattan(size=128):
    """Place mat: a basket weave of light straw strips."""
    strip = 16

    def px(x, y):
        over = ((x // strip) + (y // strip)) % 2
        t = (y % strip) / strip if over else (x % strip) / strip
        edge = abs(t - 0.5) * 2
        base = _mix((214, 184, 120), (160, 124, 70), edge ** 4 + 0.2 * _fbm(x / 8, y / 8, 29, 2, period=16))
        return base
    return _image(size, size, px)


def landscape(width=256, height=192):
    """A painting: evening sky, a sun, three ridges of hills, a lake."""
    def px(x, y):
        u, v = x / width, y / height
        horizon = 0.62
        if v < horizon:
            c = _mix((70, 110, 170), (238, 180, 120), (v / horizon) ** 1.5)
            d = (u - 0.7) ** 2 + ((v - 0.42) * 0.75) ** 2
            if d < 0.0025:
                c = (250, 226, 170)
            for k, (col, amp, base) in enumerate((((120, 120, 150), 0.06, 0.42), ((86, 104, 90), 0.05, 0.5),
                                                   ((56, 80, 52), 0.04, 0.57))):
                ridge = base + amp * (_fbm(u * 5, k * 7.0, 31 + k, 3) - 0.5) * 4
                if v > ridge:
                    c = _mix(col, (230, 190, 150), 0.15 * (1 - k / 3))
            return c
        w = _fbm(u * 40, v * 6, 37, 2)
        return _mix((60, 90, 120), (200, 170, 130), 0.35 * (1 - (v - horizon) / (1 - horizon)) + 0.2 * w)
    return _image(width, height, px)


def abstract(width=192, height=256):
    """A painting: blocks of colour between black bars, with brush-like texture."""
    xs, ys = (0, 70, 120, 192), (0, 90, 150, 210, 256)
    colours = [(200, 40, 30), (236, 230, 214), (30, 60, 150), (236, 230, 214), (240, 200, 40), (236, 230, 214),
               (236, 230, 214), (30, 30, 30), (200, 40, 30), (236, 230, 214), (30, 60, 150), (240, 200, 40)]

    def px(x, y):
        for bx in xs[1:-1]:
            if abs(x - bx) < 3:
                return (24, 24, 24)
        for by in ys[1:-1]:
            if abs(y - by) < 3:
                return (24, 24, 24)
        i = sum(1 for bx in xs[1:-1] if x > bx)
        j = sum(1 for by in ys[1:-1] if y > by)
        base = colours[(j * 3 + i) % len(colours)]
        return _mix(base, (120, 110, 100), 0.1 * _fbm(x / 4, y / 24, 41, 2))
    return _image(width, height, px)


def orange_peel(width=128, height=64):
    """Orange skin on a sphere's (u, v): dimpled orange, a small stalk scar at the pole."""
    def px(x, y):
        n = _fbm(x / 3, y / 3, 43, 2, period=0)
        c = _mix((236, 128, 20), (196, 92, 10), n)
        if y < 2:
            c = (120, 110, 50)
        return c
    return _image(width, height, px)


def apple_skin(width=128, height=64):
    """Apple skin: red streaks over yellow-green, denser towards the top."""
    def px(x, y):
        u, v = x / width, y / height
        streak = _fbm(u * 24, v * 3, 47, 3, period=24)
        red = min(1.0, 0.35 + 0.9 * streak * (1.2 - 0.6 * v))
        c = _mix((190, 196, 70), (170, 20, 24), red)
        return _mix(c, (240, 236, 200), 0.15 * (_hash(x, y, 53) > 0.97))
    return _image(width, height, px)


def book_cloth(size=64):
    """Book covers: a cloth weave in light grey; the materials tint it."""
    def px(x, y):
        t = 0.15 * ((x + (y // 2)) % 2) + 0.15 * _fbm(x / 4, y / 4, 59, 2, period=16)
        return _mix((232, 232, 232), (170, 170, 170), t)
    return _image(size, size, px)


def rug(size=256):
    """A wool rug: a madder-red field with a medallion, a navy border, fine noise."""
    def px(x, y):
        u, v = (x + 0.5) / size * 2 - 1, (y + 0.5) / size * 2 - 1
        m = max(abs(u), abs(v))
        if m > 0.88:
            c = (34, 40, 80) if m < 0.96 else (190, 160, 110)
        elif m > 0.82:
            c = (190, 160, 110)
        else:
            d = abs(u) + abs(v)
            c = (150, 40, 36)
            if d < 0.45:
                c = (34, 40, 80) if d > 0.35 else (200, 170, 110)
            elif abs(math.sin(u * 14) * math.sin(v * 14)) > 0.85:
                c = (176, 80, 54)
        return _mix(c, (90, 60, 50), 0.18 * _fbm(x / 3, y / 3, 61, 2))
    return _image(size, size, px)


SEED_SCENE_TEXTURES = [
    # (file, width, height, rows function): glass.json and room.json
    ("wood.png", 256, 256, wood),
    ("parquet.png", 256, 256, parquet),
    ("wallpaper.png", 128, 128, wallpaper),
    ("linen.png", 128, 128, linen),
    ("rattan.png", 128, 128, rattan),
    ("landscape.png", 256, 192, landscape),
    ("abstract.png", 192, 256, abstract),
    ("orange_peel.png", 128, 64, orange_peel),
    ("apple_skin.png", 128, 64, apple_skin),
    ("book_cloth.png", 64, 64, book_cloth),
    ("rug.png", 256, 256, rug),
]


if __name__ == "__main__":
    here = os.path.dirname(os.path.abspath(__file__))
    write_png(os.path.join(here, "floor_tiles.png"), 256, 256, floor_tiles())
    for name, width, height, make in SEED_SCENE_TEXTURES:
        write_png(os.path.join(here, name), width, height, make())
