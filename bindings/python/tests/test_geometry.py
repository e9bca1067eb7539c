"""coray.Geometry: buffers (copy and shared), validation, flags, commit, info."""
from __future__ import annotations

import gc
import weakref

import numpy as np
import pytest

import coray
from coray._ffi import ffi
from conftest import unit_box

TRIANGLE = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)


class Recorder:
    """Stands in for ``lib`` in a module and records the calls it forwards."""

    def __init__(self, lib):
        self._lib = lib
        self.calls = []

    def __getattr__(self, name):
        target = getattr(self._lib, name)
        if not callable(target):
            return target

        def forward(*args):
            self.calls.append((name, args))
            return target(*args)

        return forward

    def args(self, name):
        return [args for called, args in self.calls if called == name][-1]


def address(pointer) -> int:
    return int(ffi.cast("uintptr_t", pointer))


def scene_of(device, geometry):
    scene = coray.Scene(device)
    scene.attach(coray.Instance(device, geometry))
    scene.commit()
    return scene


def test_commit_and_info(device):
    geometry = coray.Geometry(device)
    assert geometry.info.committed is False and geometry.info.build_count == 0
    vertices, indices = unit_box()
    geometry.set_vertices(vertices)
    geometry.set_indices(indices)
    geometry.commit()
    info = geometry.info
    assert isinstance(info, coray.GeometryInfo)
    assert (info.triangle_count, info.vertex_count, info.degenerate_count) == (12, 8, 0)
    assert info.committed and info.build_count == 1 and info.node_count >= 1
    assert info.geometry_id == geometry.id


def test_ids_count_up_per_device(device):
    assert [coray.Geometry(device).id for _ in range(3)] == [0, 1, 2]


def test_copy_converts_lists_and_other_dtypes(device):
    geometry = coray.Geometry(device)
    geometry.set_vertices(TRIANGLE.astype(np.float64).tolist())
    geometry.set_indices(np.array([[0, 1, 2]], np.int64))
    geometry.commit()
    assert geometry.info.triangle_count == 1
    assert geometry.shared_buffers == (None, None)


def test_copy_mode_does_not_see_later_changes(device):
    vertices = TRIANGLE.copy()
    geometry = coray.Geometry(device)
    geometry.set_vertices(vertices)
    geometry.set_indices([[0, 1, 2]])
    vertices += 10  # after the call: the copy is unaffected
    geometry.commit()
    assert scene_of(device, geometry).intersect(((0.2, 0.2, 1), (0, 0, -1)))


def test_shared_buffer_passes_the_array_pointer(device, monkeypatch):
    recorder = Recorder(coray.geometry.lib)
    monkeypatch.setattr(coray.geometry, "lib", recorder)
    vertices = TRIANGLE.copy()
    indices = np.array([[0, 1, 2]], np.uint32)
    geometry = coray.Geometry(device)
    geometry.set_vertices(vertices, copy=False)
    geometry.set_indices(indices, copy=False)
    _, data, count, stride, mode = recorder.args("coray_geometry_set_vertices")
    assert address(data) == vertices.ctypes.data and (count, stride) == (3, 12)
    assert mode == coray.geometry.lib.CORAY_BUFFER_SHARED
    _, data, count, stride, mode = recorder.args("coray_geometry_set_indices")
    assert address(data) == indices.ctypes.data and mode == coray.geometry.lib.CORAY_BUFFER_SHARED
    shared_vertices, shared_indices = geometry.shared_buffers
    assert np.shares_memory(shared_vertices, vertices) and np.shares_memory(shared_indices, indices)


def test_shared_buffer_is_read_at_each_commit(device):
    vertices = TRIANGLE.copy()
    geometry = coray.Geometry(device)
    geometry.set_vertices(vertices, copy=False)
    geometry.set_indices(np.array([[0, 1, 2]], np.uint32), copy=False)
    geometry.commit()
    scene = scene_of(device, geometry)
    ray = ((0.2, 0.2, 5), (0, 0, -1))
    assert scene.intersect(ray).t == pytest.approx(5)
    vertices[:, 2] = 2.0  # change the shared buffer, then commit again
    geometry.commit()
    scene.commit()
    assert scene.intersect(ray).t == pytest.approx(3)


def test_shared_strided_rows(device, monkeypatch):
    recorder = Recorder(coray.geometry.lib)
    monkeypatch.setattr(coray.geometry, "lib", recorder)
    padded = np.zeros((3, 4), np.float32)
    padded[:, :3] = TRIANGLE
    geometry = coray.Geometry(device)
    geometry.set_vertices(padded[:, :3], copy=False)
    _, data, count, stride, _ = recorder.args("coray_geometry_set_vertices")
    assert address(data) == padded.ctypes.data and stride == 16
    geometry.set_indices([[0, 1, 2]])
    geometry.commit()
    assert scene_of(device, geometry).intersect(((0.2, 0.2, 1), (0, 0, -1)))


def test_shared_buffer_is_kept_alive_until_replaced(device):
    geometry = coray.Geometry(device)
    vertices = TRIANGLE.copy()
    alive = weakref.ref(vertices)
    geometry.set_vertices(vertices, copy=False)
    del vertices
    gc.collect()
    assert alive() is not None
    geometry.set_indices([[0, 1, 2]])
    geometry.commit()  # reads the buffer only this object keeps
    assert geometry.info.vertex_count == 3
    geometry.set_vertices(TRIANGLE)  # replaced by a copy: the array may go
    gc.collect()
    assert alive() is None


@pytest.mark.parametrize("bad", [np.zeros((3, 2), np.float32), np.zeros(9, np.float32),
                                 np.zeros((3, 3, 1), np.float32)])
def test_bad_vertex_shape(device, bad):
    with pytest.raises(coray.InvalidArgument, match="shape"):
        coray.Geometry(device).set_vertices(bad)


def test_shared_requires_exact_dtype_and_layout(device):
    geometry = coray.Geometry(device)
    with pytest.raises(coray.InvalidArgument, match="dtype"):
        geometry.set_vertices(TRIANGLE.astype(np.float64), copy=False)
    with pytest.raises(coray.InvalidArgument, match="dtype"):
        geometry.set_indices(np.array([[0, 1, 2]], np.int32), copy=False)
    with pytest.raises(coray.InvalidArgument, match="strides"):
        geometry.set_vertices(np.asfortranarray(np.zeros((4, 3), np.float32)), copy=False)
    with pytest.raises(coray.InvalidArgument, match="NumPy"):
        geometry.set_vertices(TRIANGLE.tolist(), copy=False)
    # the same layouts are converted with copy=True
    geometry.set_vertices(np.asfortranarray(np.zeros((4, 3), np.float32)))


def test_bad_index_values(device):
    geometry = coray.Geometry(device)
    with pytest.raises(coray.InvalidArgument, match="outside uint32"):
        geometry.set_indices([[0, 1, -2]])
    with pytest.raises(coray.InvalidArgument, match="integer"):
        geometry.set_indices(np.array([[0, 1, 2]], np.float32))
    with pytest.raises(coray.InvalidArgument, match="number"):
        geometry.set_vertices(np.array([["a", "b", "c"]]))


def test_nan_vertex_names_the_entry_and_keeps_previous_state(device):
    geometry = coray.Geometry(device)
    geometry.set_vertices(TRIANGLE)
    geometry.set_indices([[0, 1, 2]])
    geometry.commit()
    bad = TRIANGLE.copy()
    bad[1, 1] = np.nan
    geometry.set_vertices(bad)
    with pytest.raises(coray.InvalidArgument) as caught:
        geometry.commit()
    assert "vertex buffer entry 1 has y = nan" in caught.value.message
    assert caught.value.status_name == "CORAY_ERROR_INVALID_ARGUMENT"
    assert geometry.info.build_count == 1 and geometry.info.committed


def test_index_out_of_range_names_the_entry(device):
    geometry = coray.Geometry(device)
    geometry.set_vertices(TRIANGLE)
    geometry.set_indices([[0, 1, 2], [0, 1, 3]])
    with pytest.raises(coray.InvalidArgument, match="index buffer entry 5 = 3 >= vertex count 3"):
        geometry.commit()


def test_empty_mesh(device):
    geometry = coray.Geometry(device)
    geometry.set_vertices(np.zeros((0, 3), np.float32))
    geometry.set_indices([])
    geometry.commit()
    assert geometry.info.triangle_count == 0
    assert not scene_of(device, geometry).intersect(((0, 0, 1), (0, 0, -1)))


def test_degenerate_triangles_are_counted(device):
    geometry = coray.Geometry(device)
    geometry.set_vertices(TRIANGLE)
    geometry.set_indices([[0, 1, 2], [0, 0, 1]])
    geometry.commit()
    assert geometry.info.degenerate_count == 1


def test_flags(device):
    geometry = coray.Geometry(device)
    assert geometry.flags == coray.OPAQUE and not geometry.transparent
    geometry.transparent = True
    assert geometry.flags == coray.TRANSPARENT and geometry.transparent
    with pytest.raises(coray.InvalidArgument):
        geometry.flags = 0x40000000
    assert geometry.flags == coray.TRANSPARENT
    geometry.set_vertices(TRIANGLE)
    geometry.set_indices([[0, 1, 2]])
    geometry.commit()
    assert geometry.info.flags == coray.TRANSPARENT
    geometry.transparent = False
    assert geometry.flags == coray.OPAQUE


def test_build_quality(device):
    geometry = coray.Geometry(device)
    assert geometry.build_quality is coray.BuildQuality.MEDIUM
    assert coray.Geometry(device, build_quality="high").build_quality is coray.BuildQuality.HIGH
    geometry.build_quality = coray.BuildQuality.LOW
    assert geometry.build_quality is coray.BuildQuality.LOW
    geometry.set_vertices(TRIANGLE)
    geometry.set_indices([[0, 1, 2]])
    geometry.commit()
    assert geometry.info.build_quality is coray.BuildQuality.LOW
    geometry.build_quality = "High"  # names in any case
    assert geometry.info.build_quality is coray.BuildQuality.LOW  # until the next commit
    geometry.commit()
    assert geometry.info.build_quality is coray.BuildQuality.HIGH
    # An unknown name is refused here; an unknown int by the library, which names it;
    # both keep the previous level.
    with pytest.raises(coray.InvalidArgument, match="build_quality = 'ultra' is not a BuildQuality"):
        geometry.build_quality = "ultra"
    with pytest.raises(coray.InvalidArgument, match="quality = 7 is not a CorayBuildQuality"):
        geometry.build_quality = 7
    with pytest.raises(coray.InvalidArgument, match="quality = -1 is not a CorayBuildQuality"):
        coray.Geometry(device, build_quality=-1)
    assert geometry.build_quality is coray.BuildQuality.HIGH


def test_wrong_owner_type():
    with pytest.raises(coray.InvalidArgument):
        coray.Geometry("device")
