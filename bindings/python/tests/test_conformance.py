"""The Python runner of the conformance cases (tests/conformance/cases/*.json; format in
tests/conformance/FORMAT.md), through the Python API. Each case file is one test; an
op or field this runner does not know fails it — nothing is ever skipped.

CORAY_CONFORMANCE_CASES overrides the case folder; with CORAY_CONFORMANCE_OUT set,
``record`` steps write their raw hits (or rendered RGBA, lux, flux) to
$CORAY_CONFORMANCE_OUT/python/<case>.<name>.bin.
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
import struct
from pathlib import Path
from typing import Any, Callable, Optional

import numpy as np
import pytest

import coray
from coray._ffi import ffi, lib

REPO = Path(__file__).resolve().parents[3]
CASES_DIR = Path(os.environ.get("CORAY_CONFORMANCE_CASES") or REPO / "tests" / "conformance" / "cases")
CASES = sorted(CASES_DIR.glob("*.json"))

CONFORMANCE_DIR = CASES_DIR.parent  # scene_load paths are relative to it

GEOMETRY_FLAGS = {"transparent": coray.TRANSPARENT}
SCENE_FLAGS = {"robust": coray.ROBUST, "dynamic": coray.DYNAMIC, "fast_triangles": coray.FAST_TRIANGLES}
UNKNOWN_FLAG_BIT = 0x40000000  # as the C runner: an unknown name must be rejected by the library
UNKNOWN_ENUM = 0x40000000      # an enumerator name the runner does not know
AOV_NAMES = {"depth": coray.Plane.DEPTH, "normal": coray.Plane.NORMAL, "albedo": coray.Plane.ALBEDO,
             "primitive_id": coray.Plane.PRIMITIVE_ID}
MATERIAL_TYPES = {"phong": coray.MaterialType.PHONG, "mirror": coray.MaterialType.MIRROR,
                  "dielectric": coray.MaterialType.DIELECTRIC, "tabulated": coray.MaterialType.TABULATED}
LIGHT_TYPES = {"omni": coray.LightType.OMNI, "spot": coray.LightType.SPOT,
               "parallel": coray.LightType.PARALLEL, "directed": coray.LightType.DIRECTED,
               "linear": coray.LightType.LINEAR, "disk": coray.LightType.DISK,
               "rectangle": coray.LightType.RECTANGLE, "goniometric": coray.LightType.GONIOMETRIC}
CAMERA_TYPES = {"pinhole": coray.CameraType.PINHOLE, "thin_lens": coray.CameraType.THIN_LENS}
WRAP_MODES = {"repeat": coray.TextureWrap.REPEAT, "clamp": coray.TextureWrap.CLAMP}
BUILD_QUALITIES = {"low": coray.BuildQuality.LOW, "medium": coray.BuildQuality.MEDIUM,
                   "high": coray.BuildQuality.HIGH}
# Descriptor fields by kind: vectors (with their length) and scalars.
MATERIAL_VECTORS = {"diffuse": 3, "specular": 3, "transmission": 3, "emission": 3, "uv_scale": 2,
                    "uv_offset": 2}
MATERIAL_SCALARS = ("exponent", "ior", "opacity")
LIGHT_VECTORS = {"position": 3, "direction": 3, "color": 3, "edge_u": 3, "edge_v": 3, "up": 3}
LIGHT_SCALARS = ("intensity", "inner_angle", "outer_angle", "exponent", "radius", "angular_radius",
                 "limb_darkening")
LIGHT_INTS = ("samples",)
CAMERA_VECTORS = {"position": 3, "look_at": 3, "up": 3}
CAMERA_SCALARS = ("vertical_fov_degrees", "aperture_radius", "focus_distance")
SETTINGS_INTS = ("samples_per_pixel", "max_depth", "seed", "width", "height", "image_width", "image_height",
                 "window_x", "window_y")
SETTINGS_VECTORS = ("background", "ambient")
AA_MODES = {"uniform": coray.AaMode.UNIFORM, "off": coray.AaMode.OFF, "adaptive": coray.AaMode.ADAPTIVE,
            "adaptive_high": coray.AaMode.ADAPTIVE_HIGH}
STATS_COUNTS = ("primary_rays", "shadow_rays", "secondary_rays", "visibility_rays", "refined_pixels")


class CaseFailure(AssertionError):
    """A step's outcome differs from the case's expectation."""


def number(value: Any) -> float:
    """A JSON number or one of the strings "inf", "-inf", "nan", "-0"."""
    if isinstance(value, str):
        special = {"inf": math.inf, "-inf": -math.inf, "nan": math.nan, "-0": -0.0}
        if value not in special:
            raise CaseFailure(f"bad number string {value!r}")
        return special[value]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise CaseFailure(f"bad number {value!r}")
    return float(value)


def vectors(values: list) -> np.ndarray:
    """A list of [x, y, z] (numbers or the special strings) as an (N, 3) float32 array."""
    return np.array([[number(x) for x in v] for v in values], np.float32).reshape(-1, 3)


def ray_from(spec: dict) -> coray.Ray:
    unknown = set(spec) - {"org", "dir", "tnear", "tfar"}
    if unknown:
        raise CaseFailure(f"unknown ray fields {sorted(unknown)}")
    return coray.Ray(org=tuple(number(x) for x in spec["org"]),
                     dir=tuple(number(x) for x in spec["dir"]),
                     tnear=number(spec.get("tnear", 0.0)), tfar=number(spec.get("tfar", "inf")))


def rays_array(specs: list) -> np.ndarray:
    return coray.rays_from([ray_from(spec) for spec in specs])


def flags_from(names: list, known: dict[str, int]) -> int:
    flags = 0
    for name in names:
        flags |= known.get(name, UNKNOWN_FLAG_BIT)
    return flags


HIT_KEYS = {"miss", "t", "t_tol", "u", "v", "uv_tol", "geometry_id", "primitive_id",
            "instance_id", "Ng_dir"}


def check_lane_hits(hits, expects, sentinel: bytes, lane_name) -> None:
    """Each lane's hit against its expectation; None: an inactive lane, which must still
    hold the sentinel bytes it was given."""
    for lane, expect in enumerate(expects):
        where_lane = lane_name(lane)
        if expect is None:
            if hits[lane].tobytes() != sentinel:
                raise CaseFailure(f"{where_lane}: inactive lane was written")
        else:
            check_hit(expect, coray.Hit.from_record(hits[lane]), where_lane)


def check_hit(expect: dict, hit: coray.Hit, where: str) -> None:
    """Compare a hit with a hit expectation as FORMAT.md (and the C runner) do."""
    unknown = set(expect) - HIT_KEYS
    if unknown:
        raise CaseFailure(f"{where}: unknown hit expectation fields {sorted(unknown)}")

    def bad(what: str) -> None:
        raise CaseFailure(f"{where}: {what} (got {hit})")

    if expect.get("miss", False):
        if not (math.isinf(hit.t) and hit.t > 0) or any(
                i != coray.INVALID_ID for i in (hit.geometry_id, hit.primitive_id, hit.instance_id)):
            bad("expected a miss")
        return
    if hit.geometry_id == coray.INVALID_ID:
        bad("expected a hit")
    if "t" in expect:
        t, tol = float(expect["t"]), float(expect.get("t_tol", 1e-5))
        if not abs(hit.t - t) <= tol * max(1.0, abs(t)):
            bad(f"t differs from {t}")
    uv_tol = float(expect.get("uv_tol", 1e-5))
    for key in ("u", "v"):
        if key in expect and not abs(getattr(hit, key) - float(expect[key])) <= uv_tol:
            bad(f"{key} differs from {expect[key]}")
    for key in ("geometry_id", "primitive_id", "instance_id"):
        if key in expect and getattr(hit, key) != int(expect[key]):
            bad(f"{key} differs from {expect[key]}")
    if "Ng_dir" in expect:
        ng = np.array(hit.Ng, dtype=np.float64)
        norm = float(np.linalg.norm(ng))
        if not norm > 0:
            bad("Ng is zero")
        if np.any(np.abs(ng / norm - np.array(expect["Ng_dir"], dtype=np.float64)) > 1e-5):
            bad(f"Ng direction differs from {expect['Ng_dir']}")


def enum_from(name: Any, known: dict[str, Any], where: str) -> Any:
    if not isinstance(name, str):
        raise CaseFailure(f"{where}: enumerator {name!r} is not a name")
    return known.get(name, UNKNOWN_ENUM)


def f32(value: float) -> float:
    return float(np.float32(value))


def numbers(value: Any, size: int, where: str) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != size:
        raise CaseFailure(f"{where}: {value!r} is not {size} numbers")
    return tuple(number(x) for x in value)


def expect_equal(got: Any, want: Any, what: str, where: str) -> None:
    """Numbers (or tuples of them) compared after rounding the expectation to float32."""
    if isinstance(want, list):
        wanted = tuple(f32(number(x)) for x in want)
        if tuple(float(g) for g in got) != wanted:
            raise CaseFailure(f"{where}: {what} = {tuple(got)}, expected {wanted}")
    elif f32(number(want)) != float(got):
        raise CaseFailure(f"{where}: {what} = {got}, expected {f32(number(want))}")


def expect_build_quality(got: Any, want: str, what: str, where: str) -> None:
    """A build quality read back (a property or an info field) against the expected name."""
    name = next((n for n, v in BUILD_QUALITIES.items() if v == got), repr(got))
    if name != want:
        raise CaseFailure(f"{where}: {what} = {name}, expected {want}")


def check_info(expect: dict, info: Any, fields: set[str], where: str) -> None:
    for key, want in expect.items():
        if key not in fields:
            raise CaseFailure(f"{where}: unknown info field {key!r}")
        if key in ("build_quality", "top_build_quality"):
            expect_build_quality(getattr(info, key), want, key, where)
            continue
        got = int(getattr(info, key))
        if got != int(want):
            raise CaseFailure(f"{where}: {key} = {got}, expected {int(want)}")


class Runner:
    """Executes the steps of one case against the Python API."""

    def __init__(self, case_name: str) -> None:
        self.case_name = case_name
        self.named: dict[str, Any] = {}
        self.owned: list[Any] = []  # released at the end unless a step released them

    def get(self, step: dict, field: str, kind: type) -> Any:
        name = step[field]
        if name not in self.named:
            raise CaseFailure(f"step refers to unknown handle {name!r}")
        obj = self.named[name]
        if kind is not object and not isinstance(obj, kind):
            raise CaseFailure(f"handle {name!r} is a {type(obj).__name__}, not a {kind.__name__}")
        return obj

    def bind(self, step: dict, obj: Any) -> None:
        self.named[step["as"]] = obj
        self.owned.append(obj)

    def record(self, name: str, hits: np.ndarray) -> None:
        data = np.ascontiguousarray(hits, dtype=coray.HIT_DTYPE.newbyteorder("<"))
        self.record_bytes(name, data.tobytes())

    def record_bytes(self, name: str, data: bytes) -> None:
        root = os.environ.get("CORAY_CONFORMANCE_OUT")
        if not root:
            return
        folder = Path(root) / "python"
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{self.case_name}.{name}.bin").write_bytes(data)

    # -- ops --------------------------------------------------------------------

    def op_device_create(self, step: dict, where: str) -> None:
        self.bind(step, coray.Device(step.get("config")))

    def op_geometry_create(self, step: dict, where: str) -> None:
        self.bind(step, coray.Geometry(self.get(step, "device", coray.Device)))

    def op_geometry_set_vertices(self, step: dict, where: str) -> None:
        vertices = np.array([[number(x) for x in v] for v in step["vertices"]],
                            dtype=np.float32).reshape(-1, 3)
        self.get(step, "geometry", coray.Geometry).set_vertices(vertices)

    def op_geometry_set_indices(self, step: dict, where: str) -> None:
        indices = np.array([[int(i) for i in t] for t in step["indices"]],
                           dtype=np.int64).reshape(-1, 3)
        self.get(step, "geometry", coray.Geometry).set_indices((indices & 0xFFFFFFFF).astype(np.uint32))

    def op_geometry_set_flags(self, step: dict, where: str) -> None:
        self.get(step, "geometry", coray.Geometry).flags = flags_from(step["flags"], GEOMETRY_FLAGS)

    def op_geometry_commit(self, step: dict, where: str) -> None:
        self.get(step, "geometry", coray.Geometry).commit()

    def op_geometry_info(self, step: dict, where: str) -> None:
        info = self.get(step, "geometry", coray.Geometry).info
        check_info(step["expect"], info, {"triangle_count", "degenerate_count", "vertex_count",
                                          "committed", "build_count", "build_quality"}, where)

    def op_geometry_set_build_quality(self, step: dict, where: str) -> None:
        self.get(step, "geometry", coray.Geometry).build_quality = \
            enum_from(step["quality"], BUILD_QUALITIES, where)

    def op_geometry_get_build_quality(self, step: dict, where: str) -> None:
        expect_build_quality(self.get(step, "geometry", coray.Geometry).build_quality, step["expect"],
                             "build quality", where)

    def op_instance_create(self, step: dict, where: str) -> None:
        self.bind(step, coray.Instance(self.get(step, "device", coray.Device),
                                       self.get(step, "geometry", coray.Geometry)))

    def op_instance_set_transform(self, step: dict, where: str) -> None:
        matrix = [number(x) for x in step["transform"]]
        if len(matrix) != 12:
            raise CaseFailure(f"{where}: a transform has 12 numbers, not {len(matrix)}")
        self.get(step, "instance", coray.Instance).transform = matrix

    def op_scene_create(self, step: dict, where: str) -> None:
        self.bind(step, coray.Scene(self.get(step, "device", coray.Device)))

    def op_scene_set_flags(self, step: dict, where: str) -> None:
        self.get(step, "scene", coray.Scene).flags = flags_from(step["flags"], SCENE_FLAGS)

    def op_scene_attach_instance(self, step: dict, where: str) -> None:
        scene = self.get(step, "scene", coray.Scene)
        instance_id = scene.attach(self.get(step, "instance", coray.Instance))
        if "expect_id" in step and instance_id != int(step["expect_id"]):
            raise CaseFailure(f"{where}: attached as id {instance_id}, expected {step['expect_id']}")

    def op_scene_detach_instance(self, step: dict, where: str) -> None:
        self.get(step, "scene", coray.Scene).detach(int(step["id"]))

    def op_scene_commit(self, step: dict, where: str) -> None:
        self.get(step, "scene", coray.Scene).commit()

    def op_scene_info(self, step: dict, where: str) -> None:
        info = self.get(step, "scene", coray.Scene).info
        check_info(step["expect"], info, {"instance_count", "triangle_count", "committed",
                                          "commit_count", "top_build_quality"}, where)

    def op_scene_set_build_quality(self, step: dict, where: str) -> None:
        self.get(step, "scene", coray.Scene).build_quality = enum_from(step["quality"], BUILD_QUALITIES, where)

    def op_scene_get_build_quality(self, step: dict, where: str) -> None:
        expect_build_quality(self.get(step, "scene", coray.Scene).build_quality, step["expect"],
                             "build quality", where)

    def op_release(self, step: dict, where: str) -> None:
        obj = self.get(step, "handle", object)
        obj.release()  # a second release reaches C, which reports the dead handle
        self.owned = [o for o in self.owned if o is not obj]

    def op_intersect1(self, step: dict, where: str) -> None:
        hit = self.get(step, "scene", coray.Scene).intersect(ray_from(step["ray"]))
        check_hit(step["expect_hit"], hit, where)

    def op_occluded1(self, step: dict, where: str) -> None:
        occluded = self.get(step, "scene", coray.Scene).occluded(ray_from(step["ray"]))
        if occluded != bool(step["expect_occluded"]):
            raise CaseFailure(f"{where}: occluded = {occluded}")

    def _packet(self, step: dict, where: str) -> tuple[coray.Scene, int, np.ndarray, np.ndarray]:
        width = int(step["width"])
        rays = rays_array(step["rays"])
        if rays.shape != (width,) or len(step["valid"]) != width:
            raise CaseFailure(f"{where}: a packet needs exactly {width} rays and valid flags")
        valid = np.array([bool(v) for v in step["valid"]])
        return self.get(step, "scene", coray.Scene), width, rays, valid

    def op_intersect_packet(self, step: dict, where: str) -> None:
        scene, width, rays, valid = self._packet(step, where)
        out = np.frombuffer(b"\xee" * (width * coray.HIT_DTYPE.itemsize), dtype=coray.HIT_DTYPE).copy()
        sentinel = out[0].tobytes()  # 36 bytes of 0xEE
        hits = scene.intersect_packet(rays, valid, out=out)
        check_lane_hits(hits, step["expect_hits"], sentinel, lambda lane: f"{where} lane {lane}")

    def op_occluded_packet(self, step: dict, where: str) -> None:
        scene, width, rays, valid = self._packet(step, where)
        out = np.full(width, 0x5EED, dtype=np.int32)
        occluded = scene.occluded_packet(rays, valid, out=out)
        for lane, expect in enumerate(step["expect_occluded"]):
            if expect is None:
                if occluded[lane] != 0x5EED:
                    raise CaseFailure(f"{where} lane {lane}: inactive lane was written")
            elif bool(occluded[lane]) != bool(expect):
                raise CaseFailure(f"{where} lane {lane}: occluded = {occluded[lane]}")

    def _packet_array(self, step: dict, expect_field: str,
                      where: str) -> tuple[Optional[coray.Scene], np.ndarray, np.ndarray, list]:
        rays = rays_array(step["rays"]).reshape(-1)
        expect = step[expect_field]
        if rays.size % 16 or len(step["valid"]) != rays.size or len(expect) != rays.size:
            raise CaseFailure(f"{where}: 16 * count rays, valid flags and expectations are needed")
        valid = np.array([bool(v) for v in step["valid"]], dtype=bool)
        scene = None if step["scene"] is None else self.get(step, "scene", coray.Scene)
        return scene, rays, valid, expect

    @staticmethod
    def _null_scene_packets(rays: np.ndarray, valid: np.ndarray, occlusion: bool) -> None:
        """The packet-array query with a NULL scene, which the binding cannot express
        (a Scene is never None): through the C call, with the arrays the binding builds."""
        count, (packets, _owner), mask = coray.Scene._packet_array_rays(rays, valid)
        c_valid = ffi.from_buffer("int32_t[]", mask) if count else ffi.NULL
        if occlusion:
            out = np.zeros(max(rays.size, 1), np.int32)
            status = lib.coray_occluded_packets16(c_valid, ffi.NULL, packets,
                                                  ffi.from_buffer("int32_t[]", out), count)
        else:
            hits, _hits_owner = coray.scene.aligned_new("CorayHit16", 64, count=max(count, 1))
            status = lib.coray_intersect_packets16(c_valid, ffi.NULL, packets, hits, count)
        coray.check(status)
        raise CaseFailure("a NULL scene was accepted")

    def op_intersect_packets16(self, step: dict, where: str) -> None:
        scene, rays, valid, expect = self._packet_array(step, "expect_hits", where)
        if scene is None:
            self._null_scene_packets(rays, valid, occlusion=False)
        out = np.frombuffer(b"\xee" * (rays.size * coray.HIT_DTYPE.itemsize), dtype=coray.HIT_DTYPE).copy()
        sentinel = b"\xee" * coray.HIT_DTYPE.itemsize
        hits = scene.intersect_packets(rays, valid, out=out)
        check_lane_hits(hits, expect, sentinel, lambda k: f"{where} packet {k // 16} lane {k % 16}")

    def op_occluded_packets16(self, step: dict, where: str) -> None:
        scene, rays, valid, expect = self._packet_array(step, "expect_occluded", where)
        if scene is None:
            self._null_scene_packets(rays, valid, occlusion=True)
        occluded = scene.occluded_packets(rays, valid, out=np.full(rays.size, 0x5EED, dtype=np.int32))
        for k, e in enumerate(expect):
            where_lane = f"{where} packet {k // 16} lane {k % 16}"
            if e is None:
                if occluded[k] != 0x5EED:
                    raise CaseFailure(f"{where_lane}: inactive lane was written")
            elif bool(occluded[k]) != bool(e):
                raise CaseFailure(f"{where_lane}: occluded = {occluded[k]}")

    def op_intersect_stream(self, step: dict, where: str) -> None:
        rays = rays_array(step["rays"])
        hits = self.get(step, "scene", coray.Scene).intersect_rays(rays)
        if len(step["expect_hits"]) != len(rays):
            raise CaseFailure(f"{where}: {len(rays)} rays but {len(step['expect_hits'])} expectations")
        for k, expect in enumerate(step["expect_hits"]):
            check_hit(expect, coray.Hit.from_record(hits[k]), f"{where} ray {k}")
        if "record" in step:
            self.record(str(step["record"]), hits)

    def op_occluded_stream(self, step: dict, where: str) -> None:
        rays = rays_array(step["rays"])
        occluded = self.get(step, "scene", coray.Scene).occluded_rays(rays)
        for k, expect in enumerate(step["expect_occluded"]):
            if bool(occluded[k]) != bool(expect):
                raise CaseFailure(f"{where} ray {k}: occluded = {bool(occluded[k])}")

    def op_intersect_all1(self, step: dict, where: str) -> None:
        scene = self.get(step, "scene", coray.Scene)
        hits = scene.intersect_all(ray_from(step["ray"]), capacity=int(step["capacity"]))
        if hits.total_count != int(step["expect_count"]):
            raise CaseFailure(f"{where}: {hits.total_count} hits, expected {step['expect_count']}")
        expect = step["expect_hits"]
        if len(expect) > len(hits):
            raise CaseFailure(f"{where}: {len(expect)} hits expected, {len(hits)} returned")
        for k, e in enumerate(expect):
            check_hit(e, hits[k], f"{where} hit {k}")


    # -- shading attributes, materials, textures ------------------------------------

    def op_geometry_set_normals(self, step: dict, where: str) -> None:
        normals = np.array([[number(x) for x in n] for n in step["normals"]], np.float32).reshape(-1, 3)
        self.get(step, "geometry", coray.Geometry).set_normals(normals if len(normals) else None)

    def op_geometry_set_texcoords(self, step: dict, where: str) -> None:
        uv = np.array([[number(x) for x in t] for t in step["texcoords"]], np.float32).reshape(-1, 2)
        self.get(step, "geometry", coray.Geometry).set_texcoords(uv if len(uv) else None)

    def optional_handle(self, step: dict, field: str, kind: type) -> Any:
        return None if step[field] is None else self.get(step, field, kind)

    def op_geometry_set_material(self, step: dict, where: str) -> None:
        self.get(step, "geometry", coray.Geometry).material = self.optional_handle(step, "material", coray.Material)

    def op_instance_set_material(self, step: dict, where: str) -> None:
        self.get(step, "instance", coray.Instance).material = self.optional_handle(step, "material", coray.Material)

    def op_texture_create_rgba(self, step: dict, where: str) -> None:
        width, height = int(step["width"]), int(step["height"])
        texels = [[number(x) for x in t] for t in step["texels"]]
        if texels and len(texels) != width * height:
            raise CaseFailure(f"{where}: {len(texels)} texels for {width} x {height}")
        # [] (with a zero size) reaches C as NULL: from_array passes NULL for an empty array.
        array = np.array(texels, np.float32).reshape(height, width, 4) if texels else \
            np.zeros((height, width, 4), np.float32)
        self.bind(step, coray.Texture.from_array(self.get(step, "device", coray.Device), array))

    def op_texture_set_wrap(self, step: dict, where: str) -> None:
        self.get(step, "texture", coray.Texture).set_wrap(enum_from(step["wrap_u"], WRAP_MODES, where),
                                                          enum_from(step["wrap_v"], WRAP_MODES, where))

    def op_texture_size(self, step: dict, where: str) -> None:
        texture = self.get(step, "texture", coray.Texture)
        width, height = texture.size
        got = {"width": width, "height": height, "levels": texture.levels}
        check_info(step["expect"], type("Size", (), got), set(got), where)

    def material_params(self, fields: dict, where: str, default_type: str = "phong") -> coray.MaterialParams:
        params: dict[str, Any] = {"type": enum_from(default_type, MATERIAL_TYPES, where)}
        for key, value in fields.items():
            if key == "type":
                params[key] = enum_from(value, MATERIAL_TYPES, where)
            elif key in MATERIAL_VECTORS:
                params[key] = numbers(value, MATERIAL_VECTORS[key], where)
            elif key in MATERIAL_SCALARS:
                params[key] = number(value)
            elif key == "diffuse_texture":
                params[key] = None if value is None else self.get(fields, key, coray.Texture)
            elif key == "texture_alpha_is_opacity":
                params[key] = bool(value)
            else:
                raise CaseFailure(f"{where}: unknown material field {key!r}")
        return coray.MaterialParams(**params)

    def op_material_create(self, step: dict, where: str) -> None:
        params = self.material_params(step["fields"], where)
        self.bind(step, coray.Material(self.get(step, "device", coray.Device), params))

    def op_material_set(self, step: dict, where: str) -> None:
        self.get(step, "material", coray.Material).params = self.material_params(step["fields"], where)

    def op_material_get(self, step: dict, where: str) -> None:
        params = self.get(step, "material", coray.Material).params
        for key, want in step["expect"].items():
            got = getattr(params, key, None) if key in MATERIAL_VECTORS or key in MATERIAL_SCALARS or \
                key in ("type", "diffuse_texture", "texture_alpha_is_opacity") else None
            if key == "type":
                if got != enum_from(want, MATERIAL_TYPES, where):
                    raise CaseFailure(f"{where}: type = {got!r}, expected {want}")
            elif key == "diffuse_texture":
                wanted = None if want is None else self.named_handle(want)
                raw = None if got is None else int(ffi.cast("uintptr_t", got.handle))
                if raw != wanted:
                    raise CaseFailure(f"{where}: diffuse_texture is {raw}, expected {want} ({wanted})")
            elif key == "texture_alpha_is_opacity":
                if bool(got) != bool(want):
                    raise CaseFailure(f"{where}: texture_alpha_is_opacity = {got}")
            elif key in MATERIAL_VECTORS or key in MATERIAL_SCALARS:
                expect_equal(got, want, key, where)
            else:
                raise CaseFailure(f"{where}: unknown material field {key!r}")

    # -- tabulated (BRDF table) materials ---------------------------------------------

    def brdf_params(self, step: dict, where: str) -> Optional[coray.MaterialParams]:
        """The step's fields over coray_material_desc_init with type (default tabulated),
        or None (NULL) without fields."""
        return self.material_params(step["fields"], where, "tabulated") if "fields" in step else None

    def op_material_create_from_brdf(self, step: dict, where: str) -> None:
        device = self.get(step, "device", coray.Device)
        self.bind(step, coray.Material.from_brdf(device, CONFORMANCE_DIR / step["path"],
                                                 self.brdf_params(step, where)))

    def op_material_create_from_brdf_data(self, step: dict, where: str) -> None:
        data, name = step["data"], step.get("name")
        if not isinstance(data, str) or not (name is None or isinstance(name, str)):
            raise CaseFailure(f"{where}: data must be a string, name a string or null")
        device = self.get(step, "device", coray.Device)
        self.bind(step, coray.Material.from_brdf_data(device, data.encode("utf-8"), name,
                                                      self.brdf_params(step, where)))

    def named_handle(self, name: str) -> int:
        if name not in self.named:
            raise CaseFailure(f"unknown handle {name!r}")
        return int(ffi.cast("uintptr_t", self.named[name].handle))

    # -- lights, cameras ------------------------------------------------------------

    @staticmethod
    def desc_params(fields: dict, types: dict, vectors: dict, scalars: tuple, base: Any, where: str,
                    ints: tuple = ()) -> Any:
        values: dict[str, Any] = {}
        for key, value in fields.items():
            if key == "type":
                values[key] = enum_from(value, types, where)
            elif key in vectors:
                values[key] = numbers(value, vectors[key], where)
            elif key in scalars:
                values[key] = number(value)
            elif key in ints:
                values[key] = int(value)
            else:
                raise CaseFailure(f"{where}: unknown field {key!r}")
        return dataclasses.replace(base, **values)

    def light_params(self, fields: dict, where: str, default_type: str = "omni") -> coray.LightParams:
        base = coray.LightParams.defaults(enum_from(fields.get("type", default_type), LIGHT_TYPES, where))
        return self.desc_params(fields, LIGHT_TYPES, LIGHT_VECTORS, LIGHT_SCALARS, base, where, LIGHT_INTS)

    def camera_params(self, fields: dict, where: str) -> coray.CameraParams:
        return self.desc_params(fields, CAMERA_TYPES, CAMERA_VECTORS, CAMERA_SCALARS, coray.CameraParams(), where)

    @staticmethod
    def check_desc(params: Any, expect: dict, types: dict, vectors: dict, scalars: tuple, where: str,
                   ints: tuple = ()) -> None:
        for key, want in expect.items():
            if key == "type":
                if getattr(params, key) != enum_from(want, types, where):
                    raise CaseFailure(f"{where}: type = {getattr(params, key)!r}, expected {want}")
            elif key in vectors or key in scalars:
                expect_equal(getattr(params, key), want, key, where)
            elif key in ints:
                if getattr(params, key) != int(want):
                    raise CaseFailure(f"{where}: {key} = {getattr(params, key)}, expected {want}")
            else:
                raise CaseFailure(f"{where}: unknown field {key!r}")

    def op_light_create(self, step: dict, where: str) -> None:
        params = self.light_params(step["fields"], where)
        self.bind(step, coray.Light(self.get(step, "device", coray.Device), params))

    def op_light_set(self, step: dict, where: str) -> None:
        self.get(step, "light", coray.Light).params = self.light_params(step["fields"], where)

    def op_light_get(self, step: dict, where: str) -> None:
        self.check_desc(self.get(step, "light", coray.Light).params, step["expect"], LIGHT_TYPES,
                        LIGHT_VECTORS, LIGHT_SCALARS, where, LIGHT_INTS)

    def op_camera_create(self, step: dict, where: str) -> None:
        params = self.camera_params(step["fields"], where)
        self.bind(step, coray.Camera(self.get(step, "device", coray.Device), params))

    def op_camera_set(self, step: dict, where: str) -> None:
        self.get(step, "camera", coray.Camera).params = self.camera_params(step["fields"], where)

    def op_camera_get(self, step: dict, where: str) -> None:
        self.check_desc(self.get(step, "camera", coray.Camera).params, step["expect"], CAMERA_TYPES,
                        CAMERA_VECTORS, CAMERA_SCALARS, where)

    # -- goniometric lights, flux --------------------------------------------------

    def ies_params(self, step: dict, where: str) -> Optional[coray.LightParams]:
        """The step's fields over coray_light_desc_init(type, default goniometric), or
        None (NULL) without fields."""
        return self.light_params(step["fields"], where, "goniometric") if "fields" in step else None

    def op_light_create_from_ies(self, step: dict, where: str) -> None:
        device = self.get(step, "device", coray.Device)
        self.bind(step, coray.Light.from_ies(device, CONFORMANCE_DIR / step["path"], self.ies_params(step, where)))

    def op_light_create_from_ies_data(self, step: dict, where: str) -> None:
        data, name = step["data"], step.get("name")
        if not isinstance(data, str) or not (name is None or isinstance(name, str)):
            raise CaseFailure(f"{where}: data must be a string, name a string or null")
        device = self.get(step, "device", coray.Device)
        self.bind(step, coray.Light.from_ies_data(device, data.encode("utf-8"), name,
                                                  self.ies_params(step, where)))

    def op_light_get_flux(self, step: dict, where: str) -> None:
        known = {"op", "light", "expect_lumens", "record", "expect_status", "expect_message"}
        if set(step) - known:
            raise CaseFailure(f"{where}: unknown flux fields {sorted(set(step) - known)}")
        lumens = self.get(step, "light", coray.Light).flux
        if "expect_lumens" in step:
            expect = step["expect_lumens"]
            unknown = set(expect) - {"value", "rel", "abs"}
            if unknown:
                raise CaseFailure(f"{where}: unknown lumens fields {sorted(unknown)}")
            value, rel = number(expect["value"]), float(expect.get("rel", 1e-9))
            abs_tol = float(expect.get("abs", 0.0))
            if not abs(lumens - value) <= abs_tol + rel * abs(value):
                raise CaseFailure(f"{where}: flux = {lumens!r} lm, expected {value!r} (rel {rel}, abs {abs_tol})")
        if "record" in step:
            self.record_bytes(str(step["record"]), struct.pack("<d", lumens))

    def op_scene_attach_light(self, step: dict, where: str) -> None:
        light_id = self.get(step, "scene", coray.Scene).attach_light(self.get(step, "light", coray.Light))
        if "expect_id" in step and light_id != int(step["expect_id"]):
            raise CaseFailure(f"{where}: attached as light id {light_id}, expected {step['expect_id']}")

    def op_scene_detach_light(self, step: dict, where: str) -> None:
        self.get(step, "scene", coray.Scene).detach_light(int(step["id"]))

    def op_scene_get_instance(self, step: dict, where: str) -> None:
        self.bind(step, self.get(step, "scene", coray.Scene).instance(int(step["id"])))

    def op_scene_get_light(self, step: dict, where: str) -> None:
        self.bind(step, self.get(step, "scene", coray.Scene).light(int(step["id"])))

    # -- framebuffers and rendering ---------------------------------------------------

    def op_framebuffer_create(self, step: dict, where: str) -> None:
        bits = 0
        for name in step.get("aovs", []):
            bits |= int(AOV_NAMES.get(name, UNKNOWN_FLAG_BIT))
        self.bind(step, coray.Framebuffer(self.get(step, "device", coray.Device), int(step["width"]),
                                          int(step["height"]), bits))

    def op_framebuffer_size(self, step: dict, where: str) -> None:
        fb = self.get(step, "framebuffer", coray.Framebuffer)
        width, height = fb.size
        for key, want in step["expect"].items():
            if key == "width" and width != int(want) or key == "height" and height != int(want):
                raise CaseFailure(f"{where}: {key} = {width if key == 'width' else height}, expected {want}")
            if key == "aovs":
                bits = 0
                for name in want:
                    bits |= int(AOV_NAMES.get(name, UNKNOWN_FLAG_BIT))
                if int(fb.aovs) != bits:
                    raise CaseFailure(f"{where}: aovs = {int(fb.aovs):#x}, expected {bits:#x}")
            elif key not in ("width", "height"):
                raise CaseFailure(f"{where}: unknown framebuffer field {key!r}")

    def op_framebuffer_compare(self, step: dict, where: str) -> None:
        known = {"op", "framebuffer", "reference", "x", "y"}
        if set(step) - known:
            raise CaseFailure(f"{where}: unknown framebuffer_compare fields {sorted(set(step) - known)}")
        fb = self.get(step, "framebuffer", coray.Framebuffer)
        ref = self.get(step, "reference", coray.Framebuffer)
        x, y = int(step["x"]), int(step["y"])
        width, height = fb.size
        if x + width > ref.size[0] or y + height > ref.size[1]:
            raise CaseFailure(f"{where}: the framebuffer does not fit the reference at (x, y)")
        got, want = fb.rgba, ref.rgba[y:y + height, x:x + width]
        for row in range(height):
            if got[row].tobytes() != want[row].tobytes():
                raise CaseFailure(f"{where}: row {row} differs from the reference's row {y + row}")

    @staticmethod
    def render_settings(fields: dict, where: str) -> coray.RenderSettings:
        values: dict[str, Any] = {}
        for key, value in fields.items():
            if key in SETTINGS_INTS:
                values[key] = int(value)
            elif key in SETTINGS_VECTORS:
                values[key] = numbers(value, 3, where)
            elif key == "aa_mode":
                values[key] = AA_MODES.get(value, UNKNOWN_ENUM)
            else:
                raise CaseFailure(f"{where}: unknown render settings field {key!r}")
        return coray.RenderSettings(**values)

    def op_render(self, step: dict, where: str) -> None:
        known = {"op", "scene", "camera", "framebuffer", "settings", "cancel_at", "expect_progress",
                 "expect_pixels", "expect_stats", "record", "expect_status", "expect_message"}
        if set(step) - known:
            raise CaseFailure(f"{where}: unknown render fields {sorted(set(step) - known)}")
        scene = self.get(step, "scene", coray.Scene)
        camera = self.get(step, "camera", coray.Camera)
        fb = self.get(step, "framebuffer", coray.Framebuffer)
        settings = self.render_settings(step["settings"], where) if "settings" in step else None
        cancel_at = step.get("cancel_at")
        fractions: list[float] = []
        progress = None
        if cancel_at is not None or step.get("expect_progress"):
            def progress(fraction: float) -> bool:
                fractions.append(fraction)
                return cancel_at is None or len(fractions) - 1 != int(cancel_at)
        try:
            _, stats = coray.render(scene, camera, fb, settings, progress)
        except coray.Cancelled:
            if step.get("expect_progress"):
                self.check_progress(fractions, False, cancel_at, where)
            raise
        if step.get("expect_progress"):
            self.check_progress(fractions, True, cancel_at, where)
        rgba = np.array(fb.rgba)  # a copy: the view's reference is given back at once
        depth = np.array(fb.depth) if any("depth" in p for p in step["expect_pixels"]) else None
        for k, pixel in enumerate(step["expect_pixels"]):
            self.check_pixel(pixel, rgba, depth, f"{where} pixel {k}")
        for key, want in step.get("expect_stats", {}).items():
            if key not in STATS_COUNTS:
                raise CaseFailure(f"{where}: unknown stats field {key!r}")
            got = getattr(stats, key)
            lo, hi = (want, want) if not isinstance(want, list) else want
            if not int(lo) <= got <= int(hi):
                raise CaseFailure(f"{where}: {key} = {got}, expected {want}")
        if "record" in step:
            self.record_bytes(str(step["record"]), np.ascontiguousarray(rgba, dtype="<f4").tobytes())

    @staticmethod
    def check_progress(fractions: list, finished: bool, cancel_at: Any, where: str) -> None:
        if any(not 0.0 <= f <= 1.0 for f in fractions) or fractions != sorted(fractions):
            raise CaseFailure(f"{where}: progress fractions {fractions} leave [0, 1] or decrease")
        if finished and (not fractions or fractions[-1] != 1.0):
            raise CaseFailure(f"{where}: the last progress call was not 1.0 ({fractions[-1:]})")
        if not finished and cancel_at is not None and len(fractions) != int(cancel_at) + 1:
            raise CaseFailure(f"{where}: {len(fractions)} progress calls, the render was cancelled at call "
                              f"{cancel_at}")

    @staticmethod
    def check_pixel(pixel: dict, rgba: np.ndarray, depth: Optional[np.ndarray], where: str) -> None:
        unknown = set(pixel) - {"x", "y", "rgba", "luminance", "depth", "rel", "abs"}
        if unknown:
            raise CaseFailure(f"{where}: unknown pixel fields {sorted(unknown)}")
        x, y = int(pixel["x"]), int(pixel["y"])
        if not (0 <= y < rgba.shape[0] and 0 <= x < rgba.shape[1]):
            raise CaseFailure(f"{where}: pixel ({x}, {y}) is outside the image")
        rel, abs_tol = float(pixel.get("rel", 1e-3)), float(pixel.get("abs", 1e-6))
        value = rgba[y, x].astype(np.float64)
        if "rgba" in pixel:
            got, want = list(value), [number(v) for v in pixel["rgba"]]
        elif "luminance" in pixel:
            got = [0.2126 * value[0] + 0.7152 * value[1] + 0.0722 * value[2]]
            want = [number(pixel["luminance"])]
        elif "depth" in pixel:
            got, want = [float(depth[y, x])], [number(pixel["depth"])]
        else:
            raise CaseFailure(f"{where}: a pixel expectation needs rgba, luminance or depth")
        for g, w in zip(got, want):
            if not abs(g - w) <= abs_tol + rel * abs(w):
                raise CaseFailure(f"{where}: ({x}, {y}) = {got}, expected {want} (rel {rel}, abs {abs_tol})")

    # -- illuminance and environments ---------------------------------------------------

    def op_illuminance(self, step: dict, where: str) -> None:
        known = {"op", "scene", "points", "normals", "seed", "first_index", "expect_lux", "record", "expect_status",
                 "expect_message"}
        if set(step) - known:
            raise CaseFailure(f"{where}: unknown illuminance fields {sorted(set(step) - known)}")
        points, normals = vectors(step["points"]), vectors(step["normals"])
        lux = self.get(step, "scene", coray.Scene).illuminance(points, normals, int(step.get("seed", 0)),
                                                               int(step.get("first_index", 0)))
        if "expect_lux" in step:
            want = step["expect_lux"]
            if len(want) != len(lux):
                raise CaseFailure(f"{where}: {len(lux)} results, expect_lux has {len(want)}")
            for k, (got, expect) in enumerate(zip(lux, want)):
                unknown = set(expect) - {"value", "rel", "abs"}
                if unknown:
                    raise CaseFailure(f"{where}: unknown lux fields {sorted(unknown)}")
                value, rel = f32(number(expect["value"])), float(expect.get("rel", 1e-4))
                abs_tol = float(expect.get("abs", 1e-6))
                if not abs(float(got) - value) <= abs_tol + rel * abs(value):
                    raise CaseFailure(f"{where}: sensor {k} = {float(got)!r} lux, expected {value!r} "
                                      f"(rel {rel}, abs {abs_tol})")
        if "record" in step:
            self.record_bytes(str(step["record"]), np.ascontiguousarray(lux, dtype="<f4").tobytes())

    # -- ray origins -----------------------------------------------------------------

    def op_offset_ray_origins(self, step: dict, where: str) -> None:
        known = {"op", "points", "normals", "directions", "expect_origins", "record", "expect_status",
                 "expect_message"}
        if set(step) - known:
            raise CaseFailure(f"{where}: unknown offset_ray_origins fields {sorted(set(step) - known)}")
        origins = coray.offset_ray_origins(vectors(step["points"]), vectors(step["normals"]),
                                           vectors(step["directions"]))
        if "expect_origins" in step:
            want = vectors(step["expect_origins"])
            if want.shape != origins.shape:
                raise CaseFailure(f"{where}: {origins.shape} origins, expect_origins has {want.shape}")
            differ = np.flatnonzero(want.view(np.uint32) != origins.view(np.uint32))
            if differ.size:
                k = int(differ[0])
                raise CaseFailure(f"{where}: origin {k // 3} axis {k % 3} = {float(origins.flat[k])!r}, expected "
                                  f"{float(want.flat[k])!r} (bit for bit)")
        if "record" in step:
            self.record_bytes(str(step["record"]), np.ascontiguousarray(origins, dtype="<f4").tobytes())

    def op_scene_set_environment(self, step: dict, where: str) -> None:
        known = {"op", "scene", "texture", "scale", "rotation_degrees", "up", "samples", "expect_status",
                 "expect_message"}
        if set(step) - known:
            raise CaseFailure(f"{where}: unknown environment fields {sorted(set(step) - known)}")
        values: dict[str, Any] = {}
        for key in ("scale", "rotation_degrees"):
            if key in step:
                values[key] = number(step[key])
        if "up" in step:
            values["up"] = numbers(step["up"], 3, where)
        if "samples" in step:
            values["samples"] = int(step["samples"])
        texture = self.optional_handle(step, "texture", coray.Texture)
        self.get(step, "scene", coray.Scene).set_environment(texture, **values)

    # -- daylight -------------------------------------------------------------------

    DAYLIGHT_INTS = ("year", "month", "day", "hour", "minute", "sky_width", "sky_height", "sky_samples")
    DAYLIGHT_DOUBLES = ("second", "timezone_hours", "latitude", "longitude", "elevation_m", "pressure_mbar",
                        "temperature_c", "turbidity", "ground_albedo", "sun_angular_radius_degrees",
                        "sun_limb_darkening")
    DAYLIGHT_INFO = ("zenith_degrees", "azimuth_degrees", "sun_illuminance_lux", "sky_horizontal_lux")

    def daylight_params(self, fields: dict, where: str) -> coray.Daylight:
        """The fields over coray_daylight_desc_init(): doubles unrounded, up and north
        rounded to float32 (by the binding)."""
        values: dict[str, Any] = {}
        for key, value in fields.items():
            if key in self.DAYLIGHT_INTS:
                values[key] = int(value)
            elif key in self.DAYLIGHT_DOUBLES:
                values[key] = number(value)
            elif key in ("up", "north"):
                values[key] = numbers(value, 3, where)
            else:
                raise CaseFailure(f"{where}: unknown daylight field {key!r}")
        return coray.Daylight().replace(**values)

    @staticmethod
    def expect_close(got: tuple, expect: Any, key: str, where: str) -> None:
        if not isinstance(expect, dict) or set(expect) - {"value", "rel", "abs"}:
            raise CaseFailure(f"{where}: bad {key} expectation {expect!r}")
        want = expect["value"]
        wants = [number(w) for w in want] if len(got) > 1 else [number(want)]
        if len(wants) != len(got):
            raise CaseFailure(f"{where}: {key} expects {len(got)} numbers")
        rel, abs_tol = float(expect.get("rel", 1e-9)), float(expect.get("abs", 0.0))
        for k, (g, w) in enumerate(zip(got, wants)):
            if not abs(float(g) - w) <= abs_tol + rel * abs(w):
                raise CaseFailure(f"{where}: {key}[{k}] = {float(g)!r}, expected {w!r} (rel {rel}, abs {abs_tol})")

    def op_daylight_compute(self, step: dict, where: str) -> None:
        known = {"op", "fields", "expect", "record", "expect_status", "expect_message"}
        if set(step) - known:
            raise CaseFailure(f"{where}: unknown daylight_compute fields {sorted(set(step) - known)}")
        info = coray.daylight_compute(self.daylight_params(step["fields"], where))
        for key, expect in step.get("expect", {}).items():
            if key == "to_sun":
                self.expect_close(info.to_sun, expect, key, where)
            elif key in self.DAYLIGHT_INFO:
                self.expect_close((getattr(info, key),), expect, key, where)
            else:
                raise CaseFailure(f"{where}: unknown daylight info field {key!r}")
        if "record" in step:
            self.record_bytes(str(step["record"]), struct.pack("<dd3fdd", info.zenith_degrees, info.azimuth_degrees,
                                                               *info.to_sun, info.sun_illuminance_lux,
                                                               info.sky_horizontal_lux))

    def op_light_create_sun(self, step: dict, where: str) -> None:
        params = self.daylight_params(step["fields"], where)
        self.bind(step, coray.Light.sun(self.get(step, "device", coray.Device), params))

    def op_scene_set_sky(self, step: dict, where: str) -> None:
        params = self.daylight_params(step["fields"], where)
        self.get(step, "scene", coray.Scene).set_sky(params)

    # -- scene files ----------------------------------------------------------------

    def op_scene_load(self, step: dict, where: str) -> None:
        path = CONFORMANCE_DIR / step["path"]
        loaded = coray.load_scene(path, self.get(step, "device", coray.Device))
        self.bind(step, loaded.scene)
        if "camera_as" in step:
            self.named[step["camera_as"]] = loaded.camera
            self.owned.append(loaded.camera)
        else:
            loaded.camera.release()
        for key, want in step.get("expect_settings", {}).items():
            if key in SETTINGS_INTS:
                if getattr(loaded.settings, key) != int(want):
                    raise CaseFailure(f"{where}: settings {key} = {getattr(loaded.settings, key)}, expected {want}")
            elif key in SETTINGS_VECTORS:
                expect_equal(getattr(loaded.settings, key), want, key, where)
            elif key == "aa_mode":
                if int(loaded.settings.aa_mode) != int(AA_MODES.get(want, UNKNOWN_ENUM)):
                    raise CaseFailure(f"{where}: settings aa_mode = {loaded.settings.aa_mode!r}, expected {want}")
            else:
                raise CaseFailure(f"{where}: unknown render settings field {key!r}")

    # -- driver -----------------------------------------------------------------

    def run_step(self, index: int, step: dict) -> None:
        op = step.get("op")
        where = f"{self.case_name} step {index} ({op})"
        handler: Optional[Callable[[dict, str], None]] = getattr(self, f"op_{op}", None)
        if handler is None:
            raise CaseFailure(f"{where}: unknown op {op!r}")
        expected = step.get("expect_status", "CORAY_OK")
        try:
            handler(step, where)
        except coray.Error as error:
            if error.status_name != expected:
                raise CaseFailure(f"{where}: raised {error.status_name}, expected {expected} "
                                  f"(message: {error.message})") from error
            part = step.get("expect_message")
            if part is not None and part not in error.message:
                raise CaseFailure(f"{where}: message {error.message!r} lacks {part!r}") from error
            return
        if expected != "CORAY_OK":
            raise CaseFailure(f"{where}: returned CORAY_OK, expected {expected}")

    def release_all(self) -> None:
        for obj in reversed(self.owned):
            obj.release()
        self.owned.clear()
        self.named.clear()


def run_case(path: Path) -> None:
    case = json.loads(path.read_text(encoding="utf-8"))
    assert case["name"] == path.stem, f"case name {case['name']!r} != file name {path.stem!r}"
    runner = Runner(case["name"])
    try:
        for index, step in enumerate(case["steps"]):
            runner.run_step(index, step)
    except BaseException:
        try:
            runner.release_all()
        except coray.Error:
            pass  # the step's failure is the one to report
        raise
    runner.release_all()


def test_cases_exist() -> None:
    """No cases is a failure, not a silent pass."""
    assert CASES, f"no conformance cases in {CASES_DIR}"


@pytest.mark.parametrize("path", CASES, ids=[p.stem for p in CASES])
def test_conformance(path: Path) -> None:
    run_case(path)
