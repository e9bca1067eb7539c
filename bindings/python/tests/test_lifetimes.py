"""Handle lifetimes: ffi.gc, owner references, release(), context managers, dead handles."""
from __future__ import annotations

import gc

import numpy as np
import pytest

import coray
from coray._ffi import ffi, lib
from conftest import unit_box


def is_live(raw) -> bool:
    """Whether a raw handle value is live (retain succeeds; the reference is given back)."""
    pointer = ffi.cast("void *", raw)
    if lib.coray_retain(pointer) != lib.CORAY_OK:
        return False
    assert lib.coray_release(pointer) == lib.CORAY_OK
    return True


def raw_of(obj) -> int:
    return int(ffi.cast("uintptr_t", obj.handle))


def make_instance(device):
    vertices, indices = unit_box()
    geometry = coray.Geometry(device)
    geometry.set_vertices(vertices)
    geometry.set_indices(indices)
    geometry.commit()
    return coray.Instance(device, geometry)


def test_garbage_collection_releases_the_handle():
    device = coray.Device()
    raw = raw_of(device)
    assert is_live(raw)
    del device
    gc.collect()
    assert not is_live(raw)


def test_owners_are_kept_by_python_references():
    device = coray.Device()
    instance = make_instance(device)  # only the instance refers to its geometry
    geometry_raw = raw_of(instance.geometry)
    scene = coray.Scene(device)
    scene.attach(instance)
    del instance, device
    gc.collect()
    assert is_live(geometry_raw)
    scene.commit()
    assert scene.intersect(((0.5, 0.5, 2), (0, 0, -1)))
    attached = scene.instances[0]
    assert attached.geometry.device is scene.device


def test_detach_drops_the_python_reference(device):
    scene = coray.Scene(device)
    instance_id = scene.attach(make_instance(device))
    raw = raw_of(scene.instances[instance_id])
    scene.detach(instance_id)
    gc.collect()
    assert not is_live(raw)  # the handle was released; the C object went at detach


def test_releasing_dependencies_early_is_safe(device):
    instance = make_instance(device)
    scene = coray.Scene(device)
    scene.attach(instance)
    instance.geometry.release()
    instance.release()
    device.release()
    scene.commit()  # the C library keeps what the scene uses
    assert scene.intersect(((0.5, 0.5, 2), (0, 0, -1)))


@pytest.mark.parametrize("kind", ["device", "geometry", "instance", "scene"])
def test_context_manager_releases_and_later_use_raises(kind):
    device = coray.Device()
    makers = {"device": lambda: device, "geometry": lambda: coray.Geometry(device),
              "instance": lambda: make_instance(device), "scene": lambda: coray.Scene(device)}
    with makers[kind]() as obj:
        raw = raw_of(obj)
        assert not obj.released
    assert obj.released and not is_live(raw) and "released" in repr(obj)
    use = {"device": lambda: obj.isa, "geometry": obj.commit if kind == "geometry" else None,
           "instance": lambda: obj.transform, "scene": obj.commit if kind == "scene" else None}[kind]
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        use()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        obj.release()  # a double release is reported by the library
    obj.__exit__(None, None, None)  # exiting again does nothing


def test_dead_handles_as_arguments(device):
    geometry = coray.Geometry(device)
    geometry.release()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        coray.Instance(device, geometry)
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        geometry.set_vertices(np.zeros((3, 3), np.float32))
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        geometry.info
    released_device = coray.Device()
    released_device.release()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        coray.Scene(released_device)
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        released_device.on_error = print
    scene = coray.Scene(device)
    scene.commit()
    instance = make_instance(device)
    instance.release()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        scene.attach(instance)
    scene.release()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        scene.intersect(((0, 0, 0), (1, 0, 0)))
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        scene.intersect_rays(coray.make_rays([[0, 0, 0]], [[1, 0, 0]]))
