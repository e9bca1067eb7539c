"""Tabulated-BRDF materials: Material.from_brdf / from_brdf_data (coray text and binary
tables, a Mitsuba .pbsdf), their errors (IoError, ParseError, InvalidArgument),
assignments keeping the table, the texture refusal, and rendered pixels against the
table."""
from __future__ import annotations

import dataclasses
import math
import os
import struct
from pathlib import Path
from typing import Callable

import numpy as np
import pytest

import coray

REPO = Path(__file__).resolve().parents[3]


def text_table(rgb: Callable[[int], tuple[float, float, float]], name: str = "test table") -> str:
    """An isotropic table on a 3 x 2 x 2 grid in the text form (docs/brdf_format.md):
    rgb(i) is node i's value, C order (theta_in slowest, phi_diff fastest)."""
    lines = ["coray_brdf_text 1", "# a test table", "kind isotropic", f"name {name}",
             "axis theta_in 3", "0 0.5 1.5707964", "axis theta_out 2", "0 1.5707964",
             "axis phi_diff 2", "0 3.1415927", "data"]
    lines += [" ".join(repr(float(v)) for v in rgb(i)) for i in range(12)]
    return "\n".join(lines + ["end", ""])


def lambert_table(rho: float) -> str:
    """A grey Lambertian table of albedo rho: f = rho / pi everywhere."""
    return text_table(lambda i: (rho / math.pi,) * 3, "lambert")


def binary_table(rgb: tuple[float, float, float], name: bytes = b"binary lambert") -> bytes:
    """The same grid in the binary form: magic, version, kind, axis count, sizes, name,
    axes, rgb (little-endian)."""
    head = b"\x89CBRDF\r\n" + struct.pack("<6I", 1, 1, 3, 3, 2, 2) + struct.pack("<I", len(name)) + name
    axes = struct.pack("<7f", 0, 0.5, 1.5707964, 0, 1.5707964, 0, 3.1415927)
    return head + axes + struct.pack("<3f", *rgb) * 12


def data_brdf(name: str) -> Path:
    """A file of the repository's test data (tests/data/brdf, see tests/data/SOURCES.md)."""
    path = REPO / "tests" / "data" / "brdf" / name
    assert path.is_file(), f"test data file {path} is missing from the repository"
    return path


TABULATED = coray.MaterialParams(type=coray.MaterialType.TABULATED)


# -- construction ------------------------------------------------------------------

def test_tabulated_type():
    assert coray.MaterialType.TABULATED == 3
    assert coray.MaterialParams(type="tabulated").normalized().type is coray.MaterialType.TABULATED


def test_from_brdf_data_with_the_defaults(device):
    material = coray.Material.from_brdf_data(device, lambert_table(0.5), "lambert.txt")
    assert isinstance(material, coray.Material) and material.device is device
    assert material.params == TABULATED
    # bytes, bytearray, memoryview and str give the same material; so does the binary form.
    data = lambert_table(0.5).encode()
    for given in (data, bytearray(data), memoryview(data), binary_table((0.1, 0.2, 0.3))):
        assert coray.Material.from_brdf_data(device, given).type is coray.MaterialType.TABULATED


def test_from_brdf_data_with_params_and_fields(device):
    material = coray.Material.from_brdf_data(device, lambert_table(0.5), None, emission=(0.25, 0.5, 1),
                                             opacity=0.75)
    assert material.type is coray.MaterialType.TABULATED
    assert material.emission == (0.25, 0.5, 1) and material.opacity == 0.75
    params = dataclasses.replace(TABULATED, emission=(2, 2, 2))
    assert coray.Material.from_brdf_data(device, lambert_table(0.5), params=params).params == params
    assert coray.Material.from_brdf_data(device, lambert_table(0.5), params=params, emission=3).emission == (3, 3, 3)


def test_from_brdf_reads_coray_files_and_a_pbsdf(device, tmp_path):
    text = tmp_path / "lambert.txt"
    text.write_text(lambert_table(0.8))
    binary = tmp_path / "lambert.cbrdf"
    binary.write_bytes(binary_table((0.2, 0.2, 0.2)))
    for given in (text, str(text), os.fsencode(text), binary, data_brdf("pbsdf/spectralon_lowres.pbsdf")):
        material = coray.Material.from_brdf(device, given)
        assert material.params == TABULATED
    assert coray.Material.from_brdf(device, binary, opacity=0.5).opacity == 0.5
    # The file's path stands in parse messages.
    cut = tmp_path / "cut.cbrdf"
    cut.write_bytes(binary_table((0.2, 0.2, 0.2))[:-5])
    with pytest.raises(coray.ParseError, match=r"cut\.cbrdf"):
        coray.Material.from_brdf(device, cut)


# -- errors ------------------------------------------------------------------------

def test_io_and_parse_errors(device, tmp_path):
    missing = tmp_path / "no" / "such" / "table.cbrdf"
    with pytest.raises(coray.IoError, match="table.cbrdf") as caught:
        coray.Material.from_brdf(device, missing)
    assert isinstance(caught.value, OSError) and caught.value.status is coray.Status.ERROR_IO
    assert isinstance(caught.value, FileNotFoundError) and caught.value.filename == str(missing)
    table = lambert_table(0.5)
    with pytest.raises(coray.ParseError, match=r"cut\.txt:") as caught:
        coray.Material.from_brdf_data(device, table[:-4], "cut.txt")
    assert isinstance(caught.value, ValueError) and caught.value.status_name == "CORAY_ERROR_PARSE"
    with pytest.raises(coray.ParseError, match="^coray_material_create_from_brdf_data: brdf data: not a coray BRDF"):
        coray.Material.from_brdf_data(device, b"hello")
    with pytest.raises(coray.ParseError, match="empty.txt"):
        coray.Material.from_brdf_data(device, b"", "empty.txt")
    with pytest.raises(coray.ParseError, match=r"d\.txt:6:7: axis 0 \(theta_in\) value 2"):
        coray.Material.from_brdf_data(device, table.replace("0 0.5 1.5707964", "0 0.5 0.4"), "d.txt")
    # Albedo pi * 0.5 > 1 + 1e-3: refused, naming the channel and the incident angle.
    hot = text_table(lambda i: (0.1, 0.5, 0.1))
    with pytest.raises(coray.ParseError, match=r"hot\.txt: the table reflects more energy than it receives: "
                                               r"directional albedo 1\.5708 \(channel g\) at theta_in"):
        coray.Material.from_brdf_data(device, hot, "hot.txt")


@pytest.mark.parametrize("fields, words", [
    (dict(type="phong"), r"desc->type = 0: a BRDF table makes a tabulated material \(type 3\)"),
    (dict(type=coray.MaterialType.MIRROR), r"desc->type = 1"),
    (dict(opacity=2), r"opacity = 2"),
    (dict(emission=(-1, 0, 0)), r"emission\[0\] = -1"),
    (dict(diffuse="grey"), r"diffuse = 'grey' is not a number or 3 numbers"),
])
def test_bad_descriptors_are_named(device, fields, words):
    with pytest.raises(coray.InvalidArgument, match=words):
        coray.Material.from_brdf_data(device, lambert_table(0.5), **fields)


def test_bad_arguments(device, tmp_path):
    table = lambert_table(0.5)
    with pytest.raises(coray.InvalidArgument, match="is not bytes or str"):
        coray.Material.from_brdf_data(device, 123)
    with pytest.raises(coray.InvalidArgument, match="name = 5 is not a str"):
        coray.Material.from_brdf_data(device, table, 5)
    with pytest.raises(coray.InvalidArgument, match="contains a NUL byte"):
        coray.Material.from_brdf_data(device, table, "a\0b")
    with pytest.raises(coray.InvalidArgument, match="is not a coray.Device"):
        coray.Material.from_brdf_data("device", table)
    with pytest.raises(coray.InvalidArgument, match="is not a coray.MaterialParams"):
        coray.Material.from_brdf_data(device, table, params={"opacity": 1})
    with pytest.raises(coray.InvalidArgument, match="path = 3.5 is not a str or os.PathLike"):
        coray.Material.from_brdf(device, 3.5)
    with pytest.raises(coray.InvalidArgument, match="contains a NUL byte"):
        coray.Material.from_brdf(device, str(tmp_path / "a\0.cbrdf"))
    with pytest.raises(TypeError, match="shininess"):
        coray.Material.from_brdf_data(device, table, shininess=2)
    dead = coray.Device()
    dead.release()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        coray.Material.from_brdf_data(dead, table)
    # Without a table there is no tabulated material.
    with pytest.raises(coray.InvalidArgument, match="a tabulated material needs its BRDF table"):
        coray.Material(device, type="tabulated")


def test_a_texture_is_refused(device):
    texture = coray.Texture.from_array(device, np.ones((1, 1, 4), np.float32))
    with pytest.raises(coray.InvalidArgument, match="a tabulated material takes no texture"):
        coray.Material.from_brdf_data(device, lambert_table(0.5), diffuse_texture=texture)
    material = coray.Material.from_brdf_data(device, lambert_table(0.5))
    with pytest.raises(coray.InvalidArgument, match="a tabulated material takes no texture"):
        material.diffuse_texture = texture
    assert material.params == TABULATED  # nothing changed
    # As Phong the same material may take one.
    material.update(type="phong", diffuse_texture=texture)
    assert material.diffuse_texture is texture


# -- assignments keep the table --------------------------------------------------------

def test_set_keeps_the_table(device):
    material = coray.Material.from_brdf_data(device, lambert_table(0.5))
    material.update(emission=(1, 2, 3), opacity=0.5)
    assert material.type is coray.MaterialType.TABULATED
    assert material.emission == (1, 2, 3) and material.opacity == 0.5
    with pytest.raises(coray.InvalidArgument, match="opacity = -1"):
        material.opacity = -1
    assert material.opacity == 0.5
    # Another type and back: the material still has its table.
    material.params = coray.MaterialParams(diffuse=0.3)
    assert material.type is coray.MaterialType.PHONG
    material.type = "tabulated"
    assert material.type is coray.MaterialType.TABULATED and material.diffuse == pytest.approx((0.3,) * 3)
    material.params = TABULATED
    assert material.params == TABULATED
    # A material made without a table cannot become tabulated.
    plain = coray.Material(device)
    with pytest.raises(coray.InvalidArgument, match="needs its BRDF table"):
        plain.type = coray.MaterialType.TABULATED
    assert plain.type is coray.MaterialType.PHONG


# -- rendered --------------------------------------------------------------------------

def render_plane(device, material: coray.Material) -> np.ndarray:
    """A 20 x 20 plane at z = 0 (u along +x) under an omni light of 100 cd at the default
    camera (0, 0, 5), rendered 33 x 33: the RGBA plane."""
    geometry = coray.Geometry(device)
    geometry.set_vertices(np.array([[-10, -10, 0], [10, -10, 0], [10, 10, 0], [-10, 10, 0]], np.float32))
    geometry.set_indices(np.array([[0, 1, 2], [0, 2, 3]], np.uint32))
    geometry.set_texcoords(np.array([[0, 1], [1, 1], [1, 0], [0, 0]], np.float32))
    geometry.material = material
    geometry.commit()
    scene = coray.Scene(device)
    scene.attach(coray.Instance(device, geometry))
    scene.attach_light(coray.Light.omni(device, (0, 0, 5), 100))
    scene.commit()
    fb = coray.Framebuffer(device, 33, 33)
    coray.render(scene, coray.Camera(device), fb)
    return np.array(fb.rgba)


def test_a_lambert_table_renders_as_phong(device):
    table = render_plane(device, coray.Material.from_brdf_data(device, lambert_table(0.5)))
    phong = render_plane(device, coray.Material(device, diffuse=0.5))
    np.testing.assert_allclose(table, phong, rtol=1e-5, atol=1e-7)
    assert phong[16, 16, 1] == pytest.approx(0.5 / math.pi * 100 / 25, rel=1e-5)


def test_a_table_keeps_its_colour(device):
    # The centre pixel sees wi = wo = the normal: nodes 0 and 1 (theta_in = theta_out
    # = 0, either phi_diff), times E = 100 / 25 lux.
    coloured = text_table(lambda i: (0.2, 0.1, 0.05) if i < 2 else (0.01, 0.01, 0.01))
    rgba = render_plane(device, coray.Material.from_brdf_data(device, coloured))
    np.testing.assert_allclose(rgba[16, 16, :3], np.array([0.2, 0.1, 0.05]) * 100 / 25, rtol=1e-5)
