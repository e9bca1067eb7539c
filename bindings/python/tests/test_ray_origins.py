"""coray.offset_ray_origins (coray_offset_ray_origins) and negative tnear: shadow rays
from the offset origins of hits on a box far from the world origin never hit their own
face where many from the hit points do; values, broadcasting, errors."""
from __future__ import annotations

import numpy as np
import pytest

import coray
from conftest import build_scene, unit_box


def test_values_and_shapes():
    assert coray.offset_ray_origins([1, 2, -3], [0, 0, 5], [0, 0, 1]).tolist() == [1.0, 2.0, -2.99993896484375]
    # The side follows the direction, not the normal's orientation.
    assert coray.offset_ray_origins([1, 2, -3], [0, 0, -5], [0, 0, -1]).tolist() == [1.0, 2.0, -3.00006103515625]
    points = np.array([[1, 2, -3], [0.01, 0, 0]], np.float32)
    out = coray.offset_ray_origins(points, [0, 0, 1], [[0, 0, 1], [1, 0, 1]])  # (3,) rows broadcast
    assert out.dtype == np.float32 and out.shape == (2, 3)
    assert out[1].tolist() == [np.float32(0.01), 0.0, np.float32(2.0 ** -16)]
    assert coray.offset_ray_origins(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3))).shape == (0, 3)


def test_errors_name_the_value():
    with pytest.raises(coray.InvalidArgument, match=r"normals\[1\] = \(0, 0, 0\) is zero"):
        coray.offset_ray_origins([[1, 2, 3], [4, 5, 6]], [[0, 0, 1], [0, 0, 0]], [0, 0, 1])
    with pytest.raises(coray.InvalidArgument, match=r"points\[0\] = \(nan, 0, 0\) is not finite"):
        coray.offset_ray_origins([np.nan, 0, 0], [0, 0, 1], [0, 0, 1])
    with pytest.raises(coray.InvalidArgument, match="expected \\(3,\\) or \\(N, 3\\)"):
        coray.offset_ray_origins([1, 2], [0, 0, 1], [0, 0, 1])
    with pytest.raises(coray.InvalidArgument, match="do not broadcast"):
        coray.offset_ray_origins(np.zeros((2, 3)), np.ones((3, 3)), [0, 0, 1])
    with pytest.raises(ValueError):  # InvalidArgument is a ValueError
        coray.offset_ray_origins([1, 2, 3], [0, 0, 1], [0, 0, 0])


def test_shadow_rays_from_offset_origins_miss_their_own_face(device, rng):
    vertices, indices = unit_box()
    far = np.float32(1e5)
    scene = build_scene(device, vertices * np.float32(1e3) + far, indices)
    # Primary rays from above onto the top face (z = far + 1000), shadow rays toward a light.
    count = 2000
    targets = far + rng.uniform(1, 999, (count, 3)).astype(np.float32)
    targets[:, 2] = far + 1000
    origins = targets + np.float32(3000) * np.array([0.2, 0.3, 1], np.float32)
    hits = scene.intersect_rays(coray.make_rays(origins, targets - origins))
    assert (hits["geometry_id"] != coray.INVALID_ID).all()
    rays = coray.make_rays(origins, targets - origins)
    points = np.stack([rays["org_" + a] + hits["t"] * rays["dir_" + a] for a in "xyz"], axis=1)
    normals = np.stack([hits["Ng_" + a] for a in "xyz"], axis=1)
    light = np.array([far + 500, far + 500, far + 5000], np.float32)
    to_light = light - points
    raw = scene.occluded_rays(coray.make_rays(points, to_light, 0.0, 1.0))
    offset = scene.occluded_rays(coray.make_rays(coray.offset_ray_origins(points, normals, to_light), to_light, 0.0, 1.0))
    assert offset.sum() == 0
    assert raw.sum() > count // 10


def test_negative_tnear_misses_minus_zero_does_not(box_scene):
    ray = coray.Ray(org=(0.5, 0.5, -2), dir=(0, 0, 1))
    assert box_scene.intersect(ray)
    assert not box_scene.intersect(ray._replace(tnear=-1.0))
    assert not box_scene.occluded(ray._replace(tnear=-1e-30))
    assert box_scene.intersect(ray._replace(tnear=-0.0)).t == pytest.approx(2.0)
    rays = coray.make_rays([[0.5, 0.5, -2]] * 3, [0, 0, 1], tnear=[-1.0, 0.0, -0.0])
    hits = box_scene.intersect_rays(rays)
    assert (hits["geometry_id"] != coray.INVALID_ID).tolist() == [False, True, True]
