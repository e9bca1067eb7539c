"""The Python runner of the conformance cases (tests/conformance/cases/*.json; format in
tests/conformance/FORMAT.md), through the Python API. Each case file is one test; an
op or field this runner does not know fails it — nothing is ever skipped.

CORAY_CONFORMANCE_CASES overrides the case folder; with CORAY_CONFORMANCE_OUT set,
``record`` steps write their raw hits to $CORAY_CONFORMANCE_OUT/python/<case>.<name>.bin.
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Callable, Optional

import numpy as np
import pytest

import coray

REPO = Path(__file__).resolve().parents[3]
CASES_DIR = Path(os.environ.get("CORAY_CONFORMANCE_CASES") or REPO / "tests" / "conformance" / "cases")
CASES = sorted(CASES_DIR.glob("*.json"))

GEOMETRY_FLAGS = {"transparent": coray.TRANSPARENT}
SCENE_FLAGS = {"robust": coray.ROBUST, "dynamic": coray.DYNAMIC}
UNKNOWN_FLAG_BIT = 0x40000000  # as the C runner: an unknown name must be rejected by the library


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


def check_info(expect: dict, info: Any, fields: set[str], where: str) -> None:
    for key, want in expect.items():
        if key not in fields:
            raise CaseFailure(f"{where}: unknown info field {key!r}")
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
        root = os.environ.get("CORAY_CONFORMANCE_OUT")
        if not root:
            return
        folder = Path(root) / "python"
        folder.mkdir(parents=True, exist_ok=True)
        data = np.ascontiguousarray(hits, dtype=coray.HIT_DTYPE.newbyteorder("<"))
        (folder / f"{self.case_name}.{name}.bin").write_bytes(data.tobytes())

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
                                          "committed", "build_count"}, where)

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
                                          "commit_count"}, where)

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
        for lane, expect in enumerate(step["expect_hits"]):
            where_lane = f"{where} lane {lane}"
            if expect is None:
                if hits[lane].tobytes() != sentinel:
                    raise CaseFailure(f"{where_lane}: inactive lane was written")
            else:
                check_hit(expect, coray.Hit.from_record(hits[lane]), where_lane)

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
