"""The conformance runner itself: it must fail cases whose expectations are not met,
and unknown ops, rather than pass or skip them."""
from __future__ import annotations

import json
import math
import struct

import numpy as np
import pytest

import coray
import test_conformance as runner

SETUP = [
    {"op": "device_create", "as": "d"},
    {"op": "geometry_create", "device": "d", "as": "g"},
    {"op": "geometry_set_vertices", "geometry": "g", "vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]]},
    {"op": "geometry_set_indices", "geometry": "g", "indices": [[0, 1, 2]]},
    {"op": "geometry_commit", "geometry": "g"},
    {"op": "instance_create", "device": "d", "geometry": "g", "as": "i"},
    {"op": "scene_create", "device": "d", "as": "s"},
    {"op": "scene_attach_instance", "scene": "s", "instance": "i", "expect_id": 0},
    {"op": "scene_commit", "scene": "s"},
]
RAY = {"org": [0.25, 0.25, 1], "dir": [0, 0, -1]}


def run(tmp_path, steps, name="probe"):
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps({"name": name, "description": "runner self-test", "steps": SETUP + steps}))
    runner.run_case(path)


def test_a_correct_case_passes(tmp_path, monkeypatch):
    monkeypatch.setenv("CORAY_CONFORMANCE_OUT", str(tmp_path / "out"))
    run(tmp_path, [
        {"op": "intersect1", "scene": "s", "ray": RAY, "expect_hit": {"t": 1, "u": 0.25, "v": 0.25,
                                                                      "Ng_dir": [0, 0, 1]}},
        {"op": "intersect_stream", "scene": "s", "rays": [RAY, {"org": [5, 5, 1], "dir": [0, 0, -1]}],
         "expect_hits": [{"primitive_id": 0}, {"miss": True}], "record": "two"},
        {"op": "release", "handle": "g"},
        {"op": "release", "handle": "g", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "not a live handle"},
    ])
    data = (tmp_path / "out" / "python" / "probe.two.bin").read_bytes()
    hits = np.frombuffer(data, coray.HIT_DTYPE)
    assert len(data) == 72 and hits[0]["t"] == 1 and hits[1]["geometry_id"] == coray.INVALID_ID


@pytest.mark.parametrize("step, reason", [
    ({"op": "frobnicate"}, "unknown op"),
    ({"op": "intersect1", "scene": "s", "ray": RAY, "expect_hit": {"t": 2}}, "t differs"),
    ({"op": "intersect1", "scene": "s", "ray": RAY, "expect_hit": {"miss": True}}, "expected a miss"),
    ({"op": "intersect1", "scene": "s", "ray": RAY, "expect_hit": {"Ng_dir": [0, 0, -1]}}, "Ng"),
    ({"op": "intersect1", "scene": "s", "ray": RAY, "expect_hit": {"colour": 1}}, "unknown hit"),
    ({"op": "scene_commit", "scene": "s", "expect_status": "CORAY_ERROR_INVALID_OPERATION"},
     "returned CORAY_OK"),
    ({"op": "scene_detach_instance", "scene": "s", "id": 9}, "raised CORAY_ERROR_INVALID_ARGUMENT"),
    ({"op": "scene_detach_instance", "scene": "s", "id": 9,
      "expect_status": "CORAY_ERROR_INVALID_ARGUMENT", "expect_message": "no such words"}, "lacks"),
    ({"op": "scene_info", "scene": "s", "expect": {"instance_count": 3}}, "instance_count"),
    ({"op": "intersect_all1", "scene": "s", "ray": RAY, "capacity": 4, "expect_count": 2,
      "expect_hits": []}, "1 hits, expected 2"),
    ({"op": "occluded_packet", "scene": "s", "width": 4, "rays": [RAY] * 4,
      "valid": [True] * 4, "expect_occluded": [True, True, True, None]}, "inactive lane"),
    ({"op": "intersect_packets16", "scene": "s", "rays": [RAY] * 15, "valid": [True] * 15,
      "expect_hits": [{"t": 1}] * 15}, "16 \\* count"),
    ({"op": "intersect_packets16", "scene": "s", "rays": [RAY] * 32, "valid": [True] * 32,
      "expect_hits": [{"t": 1}] * 31 + [{"miss": True}]}, "packet 1 lane 15: expected a miss"),
    ({"op": "occluded_packets16", "scene": "s", "rays": [RAY] * 16, "valid": [True] * 16,
      "expect_occluded": [True] * 15 + [None]}, "inactive lane"),
    ({"op": "occluded_packets16", "scene": None, "rays": [RAY] * 16, "valid": [True] * 16,
      "expect_occluded": [None] * 16}, "raised CORAY_ERROR_INVALID_ARGUMENT"),
])
def test_a_wrong_expectation_fails(tmp_path, step, reason):
    with pytest.raises(AssertionError, match=reason):
        run(tmp_path, [step])


RENDER_SETUP = [
    {"op": "light_create", "device": "d", "fields": {"type": "omni", "position": [0.25, 0.25, 1]}, "as": "l"},
    {"op": "scene_attach_light", "scene": "s", "light": "l", "expect_id": 0},
    {"op": "scene_commit", "scene": "s"},
    {"op": "camera_create", "device": "d", "fields": {"position": [0.25, 0.25, 1], "look_at": [0.25, 0.25, 0]},
     "as": "c"},
    {"op": "framebuffer_create", "device": "d", "width": 3, "height": 3, "as": "fb"},
]
RENDER = {"op": "render", "scene": "s", "camera": "c", "framebuffer": "fb"}


def test_a_correct_render_case_passes_and_records(tmp_path, monkeypatch):
    monkeypatch.setenv("CORAY_CONFORMANCE_OUT", str(tmp_path / "out"))
    expected = 0.8 / 3.141592653589793 * 100  # rho / pi * I / r^2 at r = 1
    run(tmp_path, RENDER_SETUP + [
        dict(RENDER, expect_pixels=[{"x": 1, "y": 1, "luminance": expected, "rel": 1e-3}],
             expect_stats={"primary_rays": 9, "shadow_rays": [0, 9]}, expect_progress=True, record="img"),
    ])
    data = np.frombuffer((tmp_path / "out" / "python" / "probe.img.bin").read_bytes(), "<f4")
    assert data.shape == (3 * 3 * 4,) and abs(data[4 * 4] - expected) < 1e-3 * expected


@pytest.mark.parametrize("step, reason", [
    (dict(RENDER, expect_pixels=[{"x": 1, "y": 1, "luminance": 1.0}]), "expected"),
    (dict(RENDER, expect_pixels=[{"x": 1, "y": 1, "colour": 1.0}]), "unknown pixel"),
    (dict(RENDER, expect_pixels=[{"x": 5, "y": 1, "luminance": 1.0}]), "outside the image"),
    (dict(RENDER, expect_pixels=[], expect_stats={"primary_rays": 10}), "primary_rays = 9"),
    (dict(RENDER, expect_pixels=[], exposure=2), "unknown render fields"),
    (dict(RENDER, expect_pixels=[], settings={"spp": 2}), "unknown render settings"),
    ({"op": "light_get", "light": "l", "expect": {"intensity": 99}}, "intensity"),
    ({"op": "material_create", "device": "d", "fields": {"shininess": 3}, "as": "m"}, "unknown material field"),
    ({"op": "scene_attach_light", "scene": "s", "light": "l", "expect_id": 0}, "already attached"),
])
def test_a_wrong_render_expectation_fails(tmp_path, step, reason):
    with pytest.raises(AssertionError, match=reason):
        run(tmp_path, RENDER_SETUP + [step])


IES = ("IESNA:LM-63-2002\n[TEST] runner\nTILT=NONE\n1 1000 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n"
       "100 100\n")  # 100 cd over the lower hemisphere: 200 pi lm
IES_LIGHT = {"op": "light_create_from_ies_data", "device": "d", "data": IES, "name": "runner.ies", "as": "g"}


def test_a_correct_flux_case_passes_and_records(tmp_path, monkeypatch):
    monkeypatch.setenv("CORAY_CONFORMANCE_OUT", str(tmp_path / "out"))
    run(tmp_path, [IES_LIGHT,
                   {"op": "light_get", "light": "g", "expect": {"type": "goniometric", "up": [0, 1, 0]}},
                   {"op": "light_get_flux", "light": "g", "expect_lumens": {"value": 200 * math.pi},
                    "record": "flux"},
                   {"op": "light_create_from_ies_data", "device": "d", "data": IES, "fields": {"type": "omni"},
                    "as": "never", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
                    "expect_message": "an IES file makes a goniometric light"}])
    data = (tmp_path / "out" / "python" / "probe.flux.bin").read_bytes()
    assert np.frombuffer(data, "<f8")[0] == pytest.approx(200 * math.pi, rel=1e-12)


@pytest.mark.parametrize("step, reason", [
    ({"op": "light_get_flux", "light": "g", "expect_lumens": {"value": 600}}, "flux = "),
    ({"op": "light_get_flux", "light": "g", "expect_lumens": {"value": 200 * math.pi, "tol": 1}},
     "unknown lumens fields"),
    ({"op": "light_get_flux", "light": "g", "lumens": 1}, "unknown flux fields"),
    ({"op": "light_get", "light": "g", "expect": {"up": [0, 0, 1]}}, "up = "),
    ({"op": "light_create_from_ies_data", "device": "d", "data": IES, "fields": {"tilt": 3}, "as": "x"},
     "unknown field"),
    ({"op": "light_create_from_ies_data", "device": "d", "data": ["not text"], "as": "x"}, "data must be a string"),
])
def test_a_wrong_flux_expectation_fails(tmp_path, step, reason):
    with pytest.raises(AssertionError, match=reason):
        run(tmp_path, [IES_LIGHT, step])


BRDF = ("coray_brdf_text 1\nkind isotropic\naxis theta_in 2\n0 1.5707964\naxis theta_out 2\n0 1.5707964\n"
        "axis phi_diff 2\n0 3.1415927\ndata\n" + "0.1 0.1 0.1\n" * 8 + "end\n")  # f = 0.1: albedo 0.1 pi
BRDF_MATERIAL = {"op": "material_create_from_brdf_data", "device": "d", "data": BRDF, "name": "runner.txt",
                 "as": "tab"}


def test_a_correct_tabulated_case_passes(tmp_path):
    run(tmp_path, RENDER_SETUP + [
        BRDF_MATERIAL,
        {"op": "material_get", "material": "tab", "expect": {"type": "tabulated", "opacity": 1}},
        {"op": "geometry_set_material", "geometry": "g", "material": "tab"},
        {"op": "scene_commit", "scene": "s"},
        dict(RENDER, expect_pixels=[{"x": 1, "y": 1, "rgba": [10, 10, 10, 1], "rel": 1e-5}]),  # 0.1 * 100 / 1
        {"op": "material_create_from_brdf_data", "device": "d", "data": BRDF, "fields": {"type": "phong"},
         "as": "never", "expect_status": "CORAY_ERROR_INVALID_ARGUMENT",
         "expect_message": "a BRDF table makes a tabulated material"},
        {"op": "material_create_from_brdf_data", "device": "d", "data": BRDF, "fields": {"emission": [1, 1, 1]},
         "as": "glowing"},
        {"op": "material_get", "material": "glowing", "expect": {"type": "tabulated", "emission": [1, 1, 1]}},
    ])


@pytest.mark.parametrize("step, reason", [
    ({"op": "material_get", "material": "tab", "expect": {"type": "phong"}}, "type = "),
    ({"op": "material_create_from_brdf_data", "device": "d", "data": BRDF, "fields": {"table": 3}, "as": "x"},
     "unknown material field"),
    ({"op": "material_create_from_brdf_data", "device": "d", "data": [1, 2], "as": "x"}, "data must be a string"),
    ({"op": "material_create_from_brdf_data", "device": "d", "data": BRDF[:-4], "as": "x"},
     "raised CORAY_ERROR_PARSE"),
    ({"op": "material_create_from_brdf", "device": "d", "path": "data/tabulated_isotropic.txt",
      "expect_status": "CORAY_ERROR_IO", "as": "x"}, "returned CORAY_OK"),
])
def test_a_wrong_tabulated_expectation_fails(tmp_path, step, reason):
    with pytest.raises(AssertionError, match=reason):
        run(tmp_path, [BRDF_MATERIAL, step])


def test_case_name_must_match_the_file(tmp_path):
    path = tmp_path / "a.json"
    path.write_text(json.dumps({"name": "b", "steps": []}))
    with pytest.raises(AssertionError, match="file name"):
        runner.run_case(path)


DAYLIGHT = {"year": 2003, "month": 10, "day": 17, "hour": 12, "minute": 30, "second": 30, "timezone_hours": -7,
            "latitude": 39.742476, "longitude": -105.1786, "elevation_m": 1830.14, "pressure_mbar": 820,
            "temperature_c": 11}


def test_a_correct_daylight_case_passes_and_records(tmp_path, monkeypatch):
    monkeypatch.setenv("CORAY_CONFORMANCE_OUT", str(tmp_path / "out"))
    run(tmp_path, [{"op": "daylight_compute", "fields": DAYLIGHT,
                    "expect": {"zenith_degrees": {"value": 50.111622, "abs": 1e-3},
                               "to_sun": {"value": [0, 0, 0], "abs": 1}}, "record": "sun"},
                   {"op": "light_create_sun", "device": "d", "fields": DAYLIGHT, "as": "sun"},
                   {"op": "scene_set_sky", "scene": "s", "fields": dict(DAYLIGHT, sky_samples=1)},
                   {"op": "daylight_compute", "fields": dict(DAYLIGHT, month=13),
                    "expect_status": "CORAY_ERROR_INVALID_ARGUMENT", "expect_message": "month = 13"}])
    data = (tmp_path / "out" / "python" / "probe.sun.bin").read_bytes()
    assert len(data) == 44 and abs(struct.unpack_from("<d", data)[0] - 50.111622) < 1e-3


@pytest.mark.parametrize("step, reason", [
    ({"op": "daylight_compute", "fields": DAYLIGHT, "expect": {"zenith_degrees": {"value": 40}}},
     r"zenith_degrees\[0\] = "),
    ({"op": "daylight_compute", "fields": DAYLIGHT, "expect": {"to_sun": {"value": [0, 0, 0]}}}, r"to_sun\[0\] = "),
    ({"op": "daylight_compute", "fields": DAYLIGHT, "expect": {"elevation": {"value": 0}}},
     "unknown daylight info field"),
    ({"op": "daylight_compute", "fields": DAYLIGHT, "expect": {"azimuth_degrees": {"value": 194, "tol": 1}}},
     "bad azimuth_degrees expectation"),
    ({"op": "daylight_compute", "fields": dict(DAYLIGHT, altitude=3)}, "unknown daylight field"),
    ({"op": "light_create_sun", "device": "d", "fields": {"colour": 1}, "as": "x"}, "unknown daylight field"),
])
def test_a_wrong_daylight_expectation_fails(tmp_path, step, reason):
    with pytest.raises(AssertionError, match=reason):
        run(tmp_path, [step])
