"""coray.Instance: transforms, validation, ownership of the geometry."""
from __future__ import annotations

import numpy as np
import pytest

import coray
from conftest import build_scene, unit_box


@pytest.fixture
def geometry(device):
    vertices, indices = unit_box()
    geometry = coray.Geometry(device)
    geometry.set_vertices(vertices)
    geometry.set_indices(indices)
    geometry.commit()
    return geometry


def test_default_transform_is_identity(device, geometry):
    instance = coray.Instance(device, geometry)
    assert instance.transform.dtype == np.float32 and instance.transform.shape == (3, 4)
    np.testing.assert_array_equal(instance.transform, coray.IDENTITY)
    assert instance.geometry is geometry and instance.device is device


@pytest.mark.parametrize("form", ["3x4", "12", "4x4"])
def test_transform_forms(device, geometry, form):
    matrix = np.array([[2, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0]], np.float32)
    value = {"3x4": matrix, "12": matrix.reshape(-1).tolist(),
             "4x4": np.vstack([matrix, [0, 0, 0, 1]])}[form]
    instance = coray.Instance(device, geometry, value)
    np.testing.assert_array_equal(instance.transform, matrix)


def test_transform_moves_the_hits(device):
    translate = np.array([[1, 0, 0, 10], [0, 1, 0, 0], [0, 0, 1, 0]], np.float32)
    scene = build_scene(device, *unit_box(), transforms=[translate])
    assert not scene.intersect(((0.5, 0.5, -1), (0, 0, 1)))
    hit = scene.intersect(((10.5, 0.5, -1), (0, 0, 1)))
    assert hit.t == pytest.approx(1) and hit.instance_id == 0


def test_bad_transforms_keep_the_previous_one(device, geometry):
    instance = coray.Instance(device, geometry)
    with pytest.raises(coray.InvalidArgument, match="singular"):
        instance.transform = [1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0]
    with pytest.raises(coray.InvalidArgument, match=r"world_from_object\[3\]"):
        instance.transform = [1, 0, 0, np.inf, 0, 1, 0, 0, 0, 0, 1, 0]
    with pytest.raises(coray.InvalidArgument, match="shape"):
        instance.transform = np.eye(3)
    with pytest.raises(coray.InvalidArgument, match="affine"):
        instance.transform = np.ones((4, 4))
    np.testing.assert_array_equal(instance.transform, coray.IDENTITY)


def test_geometry_of_another_device(device, geometry):
    with coray.Device() as other:
        with pytest.raises(coray.InvalidArgument) as caught:
            coray.Instance(other, geometry)
        assert caught.value.status_name == "CORAY_ERROR_INVALID_ARGUMENT"


def test_wrong_argument_types(device, geometry):
    with pytest.raises(coray.InvalidArgument):
        coray.Instance(device, device)
    with pytest.raises(coray.InvalidArgument):
        coray.Instance(geometry, geometry)
