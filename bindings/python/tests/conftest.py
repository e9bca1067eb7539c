"""pytest setup: make sure ``import coray`` finds the built package.

``python -m pytest`` run from bindings/python puts that folder first on sys.path,
where the source tree's coray/ shadows the installed package; unless the extension
was built in place there (``pip install -e``), that folder is taken off the path.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

SOURCE_ROOT = Path(__file__).resolve().parents[1]


def _built_in_place() -> bool:
    return any((SOURCE_ROOT / "coray").glob("_coray_cffi*"))


if not _built_in_place():
    sys.path[:] = [entry for entry in sys.path
                   if Path(entry or os.getcwd()).resolve() != SOURCE_ROOT]

import numpy as np  # noqa: E402
import pytest  # noqa: E402


def unit_box() -> tuple[np.ndarray, np.ndarray]:
    """The cube [0,1]^3 as 8 vertices and 12 outward-facing triangles."""
    vertices = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], np.float32)
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    triangles = [t for a, b, c, d in quads for t in ((a, b, c), (a, c, d))]
    return vertices, np.array(triangles, np.uint32)


def random_mesh(rng: np.random.Generator, triangles: int = 300) -> tuple[np.ndarray, np.ndarray]:
    """A soup of small random triangles in [-1, 1]^3."""
    centers = rng.uniform(-1, 1, (triangles, 1, 3))
    vertices = (centers + rng.normal(0, 0.15, (triangles, 3, 3))).reshape(-1, 3).astype(np.float32)
    return vertices, np.arange(3 * triangles, dtype=np.uint32).reshape(-1, 3)


def random_rays(rng: np.random.Generator, count: int) -> np.ndarray:
    """Rays from a sphere of radius 3 towards random points of [-1, 1]^3."""
    import coray

    origins = rng.normal(size=(count, 3))
    origins = 3 * origins / np.linalg.norm(origins, axis=1, keepdims=True)
    targets = rng.uniform(-1, 1, (count, 3))
    return coray.make_rays(origins, targets - origins)


def build_scene(device, vertices: np.ndarray, indices: np.ndarray, transforms=(None,), **flags):
    """A committed scene with one geometry attached once per transform."""
    import coray

    geometry = coray.Geometry(device)
    geometry.set_vertices(vertices)
    geometry.set_indices(indices)
    geometry.commit()
    scene = coray.Scene(device, **flags)
    for transform in transforms:
        scene.attach(coray.Instance(device, geometry, transform))
    scene.commit()
    return scene


@pytest.fixture
def device():
    import coray

    with coray.Device() as d:
        yield d


@pytest.fixture
def box_scene(device):
    return build_scene(device, *unit_box())


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(1234)
