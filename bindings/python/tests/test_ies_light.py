"""Goniometric (IES) lights: Light.from_ies / from_ies_data, their errors (IoError,
ParseError, InvalidArgument), assignments keeping the photometry, Light.flux for every
type, the committed scene's illuminance against I cos / r^2, the lamp tilt and `up`."""
from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import numpy as np
import pytest

import coray

REPO = Path(__file__).resolve().parents[3]

# 100 cd below the horizon, 0 above (an axial 0-90 web: 100 at 0, 80 at 45, 0 at 90
# degrees), 1000 lm lamp.
DOWNLIGHT = ("IESNA:LM-63-2002\n[TEST] downlight\n[MANUFAC] coray tests\nTILT=NONE\n"
             "1 1000 1 3 1 1 2 0 0 0\n1 1 10\n0 45 90\n0\n100 80 0\n")

# 100 cd over the lower hemisphere, with a lamp-tilt table: factor 1 in the
# photometric position, 0.8 tilted by 45 degrees, 0.5 by 90.
TILTED = ("IESNA:LM-63-2002\n[TEST] tilt\nTILT=INCLUDE\n1\n3\n0 45 90\n1.0 0.8 0.5\n"
          "1 1000 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n100 100\n")


def downlight_candela(theta_deg: float) -> float:
    """The web of DOWNLIGHT, linear between its vertical angles."""
    if theta_deg <= 45.0:
        return 100.0 - 20.0 * theta_deg / 45.0
    if theta_deg <= 90.0:
        return 80.0 - 80.0 * (theta_deg - 45.0) / 45.0
    return 0.0


def linear_cell_flux(theta0: float, theta1: float, i0: float, i1: float) -> float:
    """2 pi * integral of the linear I(theta) sin(theta) d theta over one cell (radians):
    the antiderivative of (a + b t) sin t is -a cos t + b (sin t - t cos t)."""
    b = (i1 - i0) / (theta1 - theta0)
    a = i0 - b * theta0

    def f(t: float) -> float:
        return -a * math.cos(t) + b * (math.sin(t) - t * math.cos(t))

    return 2.0 * math.pi * (f(theta1) - f(theta0))


DOWNLIGHT_FLUX = (linear_cell_flux(0.0, math.pi / 4, 100.0, 80.0)
                  + linear_cell_flux(math.pi / 4, math.pi / 2, 80.0, 0.0))


def data_ies(name: str) -> Path:
    """A file of the repository's test data (tests/data/ies, see tests/data/SOURCES.md)."""
    path = REPO / "tests" / "data" / "ies" / name
    assert path.is_file(), f"test data file {path} is missing from the repository"
    return path


# -- construction ------------------------------------------------------------------

def test_goniometric_type_and_defaults():
    assert coray.LightType.GONIOMETRIC == 7
    gonio = coray.LightParams.defaults("goniometric")
    assert gonio.type is coray.LightType.GONIOMETRIC and gonio.intensity == 1
    assert gonio.direction == (0, -1, 0) and gonio.edge_u == (1, 0, 0) and gonio.up == (0, 1, 0)
    assert coray.LightParams().up == (0, 1, 0)


def test_from_ies_data_with_the_defaults(device):
    light = coray.Light.from_ies_data(device, DOWNLIGHT, "downlight.ies")
    assert isinstance(light, coray.Light) and light.device is device
    assert light.params == coray.LightParams.defaults(coray.LightType.GONIOMETRIC)
    assert light.flux == pytest.approx(DOWNLIGHT_FLUX, rel=1e-9)
    # bytes, bytearray and str give the same light.
    for data in (DOWNLIGHT.encode(), bytearray(DOWNLIGHT.encode()), memoryview(DOWNLIGHT.encode())):
        assert coray.Light.from_ies_data(device, data).flux == light.flux


def test_from_ies_data_with_params_and_fields(device):
    params = coray.LightParams.defaults("goniometric")
    light = coray.Light.from_ies_data(device, DOWNLIGHT, None, params, position=(0, 3, 0), intensity=2.5,
                                      direction=(0, -1, 0.2), edge_u=(0, 0, 1), up=(0, 0, 1))
    assert light.type is coray.LightType.GONIOMETRIC
    assert (light.position, light.intensity) == ((0, 3, 0), 2.5)
    assert light.direction == (0, -1, np.float32(0.2)) and light.edge_u == (0, 0, 1) and light.up == (0, 0, 1)
    assert light.flux == pytest.approx(2.5 * DOWNLIGHT_FLUX, rel=1e-7)
    # params alone, and params overridden by a field.
    placed = coray.Light.from_ies_data(device, DOWNLIGHT, params=dataclasses.replace(params, intensity=3.0))
    assert placed.intensity == 3 and placed.flux == pytest.approx(3 * DOWNLIGHT_FLUX, rel=1e-7)
    assert coray.Light.from_ies_data(device, DOWNLIGHT, params=params, intensity=4).intensity == 4


def test_from_ies_reads_a_file_and_its_tilt_file(device, tmp_path):
    path = tmp_path / "downlight.ies"
    path.write_text(DOWNLIGHT)
    for given in (path, str(path), os.fsencode(path)):
        light = coray.Light.from_ies(device, given, intensity=2)
        assert light.type is coray.LightType.GONIOMETRIC and light.intensity == 2
        assert light.flux == pytest.approx(2 * DOWNLIGHT_FLUX, rel=1e-9)
    # TILT=<file>: read from the IES file's folder, refused from memory.
    (tmp_path / "lamp.tlt").write_text("1\n3\n0 45 90\n1.0 0.8 0.5\n")
    with_tilt_file = DOWNLIGHT.replace("TILT=NONE", "TILT=lamp.tlt")
    (tmp_path / "tilted.ies").write_text(with_tilt_file)
    # Aimed sideways (+x) with the world's up +y: tilted 90 degrees, factor 0.5.
    sideways = coray.Light.from_ies(device, tmp_path / "tilted.ies", direction=(1, 0, 0), edge_u=(0, 1, 0))
    assert sideways.flux == pytest.approx(0.5 * DOWNLIGHT_FLUX, rel=1e-6)
    with pytest.raises(coray.ParseError, match="t.ies"):
        coray.Light.from_ies_data(device, with_tilt_file, "t.ies")


def test_the_shared_roadway_file(device):
    light = coray.Light.from_ies(device, data_ies("roadway_lm63-1995_os8988_60w.ies"))
    assert light.flux == pytest.approx(9155.4, rel=0.002)  # SOURCES.md: stated 9155.7 lm
    light.intensity = 2
    assert light.flux == pytest.approx(2 * 9155.4, rel=0.002)


# -- errors ------------------------------------------------------------------------

def test_io_and_parse_errors(device, tmp_path):
    missing = tmp_path / "no" / "such" / "luminaire.ies"
    with pytest.raises(coray.IoError, match="luminaire.ies") as caught:
        coray.Light.from_ies(device, missing)
    assert isinstance(caught.value, OSError) and caught.value.status is coray.Status.ERROR_IO
    assert isinstance(caught.value, FileNotFoundError) and caught.value.filename == str(missing)
    type_a = DOWNLIGHT.replace("1 1000 1 3 1 1 2", "1 1000 1 3 1 3 2")
    with pytest.raises(coray.ParseError, match=r"type_a\.ies:.*photometric type") as caught:
        coray.Light.from_ies_data(device, type_a, "type_a.ies")
    assert isinstance(caught.value, ValueError) and caught.value.status_name == "CORAY_ERROR_PARSE"
    with pytest.raises(coray.ParseError, match="^coray_light_create_from_ies_data: ies data:"):
        coray.Light.from_ies_data(device, DOWNLIGHT[:-8])
    with pytest.raises(coray.ParseError):
        coray.Light.from_ies_data(device, b"", "empty.ies")
    (tmp_path / "bad.ies").write_text(type_a)
    with pytest.raises(coray.ParseError, match=r"bad\.ies:"):
        coray.Light.from_ies(device, tmp_path / "bad.ies")


@pytest.mark.parametrize("fields, words", [
    (dict(type="spot"), r"desc->type = 1: an IES file makes a goniometric light \(type 7\)"),
    (dict(type=coray.LightType.OMNI), r"desc->type = 0"),
    (dict(intensity=-2), r"intensity = -2"),
    (dict(edge_u=(0, 3, 0)), r"edge_u = \(0, 3, 0\) is parallel to direction = \(0, -1, 0\)"),
    (dict(up=(0, 0, 0)), r"up = \(0, 0, 0\) must be non-zero"),
    (dict(up=(0, math.inf, 0)), r"up = \(0, inf, 0\) is not finite"),
    (dict(up=1), r"up = 1 is not 3 numbers"),
])
def test_bad_descriptors_are_named(device, fields, words):
    with pytest.raises(coray.InvalidArgument, match=words):
        coray.Light.from_ies_data(device, DOWNLIGHT, **fields)


def test_bad_arguments(device, tmp_path):
    with pytest.raises(coray.InvalidArgument, match="is not bytes or str"):
        coray.Light.from_ies_data(device, 123)
    with pytest.raises(coray.InvalidArgument, match="name = 5 is not a str"):
        coray.Light.from_ies_data(device, DOWNLIGHT, 5)
    with pytest.raises(coray.InvalidArgument, match="contains a NUL byte"):
        coray.Light.from_ies_data(device, DOWNLIGHT, "a\0b")
    with pytest.raises(coray.InvalidArgument, match="is not a coray.Device"):
        coray.Light.from_ies_data("device", DOWNLIGHT)
    with pytest.raises(coray.InvalidArgument, match="is not a coray.LightParams"):
        coray.Light.from_ies_data(device, DOWNLIGHT, params={"intensity": 2})
    with pytest.raises(coray.InvalidArgument, match="path = 3.5 is not a str or os.PathLike"):
        coray.Light.from_ies(device, 3.5)
    with pytest.raises(coray.InvalidArgument, match="contains a NUL byte"):
        coray.Light.from_ies(device, str(tmp_path / "a\0.ies"))
    with pytest.raises(TypeError, match="brightness"):
        coray.Light.from_ies_data(device, DOWNLIGHT, brightness=2)
    dead = coray.Device()
    dead.release()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        coray.Light.from_ies_data(dead, DOWNLIGHT)
    # Without photometry there is no goniometric light.
    with pytest.raises(coray.InvalidArgument, match="a goniometric light needs its photometry"):
        coray.Light(device, type="goniometric")


# -- assignments keep the photometry ---------------------------------------------------

def test_set_keeps_the_photometry(device):
    light = coray.Light.from_ies_data(device, DOWNLIGHT)
    light.update(position=(1, 4, 0), intensity=2, direction=(1, -1, 0))
    assert light.type is coray.LightType.GONIOMETRIC
    assert light.flux == pytest.approx(2 * DOWNLIGHT_FLUX, rel=1e-7)
    before = light.params
    with pytest.raises(coray.InvalidArgument, match=r"edge_u = \(1, -1, 0\) is parallel to direction"):
        light.edge_u = (1, -1, 0)
    with pytest.raises(coray.InvalidArgument, match=r"up = \(0, 0, 0\) must be non-zero"):
        light.up = (0, 0, 0)
    assert light.params == before
    # Another type and back: the light still has its web.
    light.params = coray.LightParams.defaults("omni")
    assert light.type is coray.LightType.OMNI and light.flux == pytest.approx(400 * math.pi, rel=1e-12)
    light.type = "goniometric"  # the other fields stay: intensity 100 is now the multiplier
    assert light.flux == pytest.approx(100 * DOWNLIGHT_FLUX, rel=1e-7)
    light.params = coray.LightParams.defaults("goniometric")
    assert light.flux == pytest.approx(DOWNLIGHT_FLUX, rel=1e-7)
    # A light made without photometry cannot become goniometric.
    omni = coray.Light.omni(device, (0, 0, 0))
    with pytest.raises(coray.InvalidArgument, match="needs its photometry"):
        omni.type = coray.LightType.GONIOMETRIC
    assert omni.type is coray.LightType.OMNI


# -- flux --------------------------------------------------------------------------

def test_flux_of_every_type(device):
    pi = math.pi
    assert coray.Light.omni(device, (0, 0, 0), 100).flux == pytest.approx(4 * pi * 100, rel=1e-12)
    spot = coray.Light.spot(device, (0, 0, 0), (0, 0, -1), 100, inner_angle=0.2, outer_angle=0.6)
    ci, co = math.cos(np.float32(0.2)), math.cos(np.float32(0.6))
    assert spot.flux == pytest.approx(2 * pi * 100 * ((1 - ci) + (ci - co) / 2), rel=1e-12)
    directed = coray.Light.directed(device, (0, 0, 0), (0, 0, -1), 100, exponent=3)
    assert directed.flux == pytest.approx(2 * pi * 100 / 4, rel=1e-12)
    assert coray.Light.disk(device, (0, 0, 0), (0, 0, -1), 0.5, 100).flux == pytest.approx(pi * 100, rel=1e-12)
    rectangle = coray.Light.rectangle(device, (0, 0, 0), (1, 0, 0), (0, 1, 0), 100)
    assert rectangle.flux == pytest.approx(pi * 100, rel=1e-12)
    assert coray.Light.linear(device, (0, 0, 0), (1, 0, 0), 100).flux == pytest.approx(4 * pi * 100, rel=1e-12)
    sun = coray.Light.parallel(device, (0, -1, 0), 1000)
    with pytest.raises(coray.InvalidOperation, match="a parallel light has no finite luminous flux"):
        sun.flux
    with pytest.raises(AttributeError):
        spot.flux = 3  # read-only
    spot.release()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        spot.flux


def test_lamp_tilt_follows_orientation_and_up(device):
    light = coray.Light.from_ies_data(device, TILTED, "tilt.ies", direction=(0, 0, 1), edge_u=(1, 0, 0))
    hemisphere = 2 * math.pi * 100  # 100 cd over the lower hemisphere
    assert light.flux == pytest.approx(0.5 * hemisphere, rel=1e-6)  # the nadir +z: tilted 90 deg from up +y
    light.up = (0, 0, -1)  # now the luminaire hangs in its photometric position
    assert light.flux == pytest.approx(hemisphere, rel=1e-6)
    light.update(direction=(1, -1, 0), edge_u=(0, 0, 1), up=(0, 1, 0))  # tilted 45 degrees
    assert light.flux == pytest.approx(0.8 * hemisphere, rel=1e-5)


# -- in a scene ----------------------------------------------------------------------

def test_illuminance_of_the_committed_light(device):
    scene = coray.Scene(device)
    light = coray.Light.from_ies_data(device, DOWNLIGHT, "downlight.ies", position=(0, 2, 0), intensity=1.5)
    scene.attach_light(light)
    scene.commit()
    thetas = [0.0, 22.5, 45.0, 60.0, 89.0]
    points = np.array([[2 * math.tan(math.radians(t)), 0, 0] for t in thetas], np.float32)
    normals = np.tile(np.array([0, 1, 0], np.float32), (len(thetas), 1))

    def expected(multiplier: float, theta: float) -> float:
        c = math.cos(math.radians(theta))
        return multiplier * downlight_candela(theta) * c / (2 / c) ** 2

    lux = scene.illuminance(points, normals)
    for got, theta in zip(lux, thetas):
        assert got == pytest.approx(expected(1.5, theta), rel=1e-4, abs=1e-6)
    # Moved and scaled through the properties: the scene sees it at its next commit.
    light.intensity = 3.0
    assert scene.illuminance(points, normals)[0] == pytest.approx(expected(1.5, 0.0), rel=1e-4)
    scene.commit()
    assert scene.illuminance(points, normals)[0] == pytest.approx(expected(3.0, 0.0), rel=1e-4)
    # Aimed up (+y): the floor lies in its dark upper hemisphere.
    light.direction = (0, 1, 0)
    scene.commit()
    assert np.all(scene.illuminance(points, normals) == 0)
