"""coray.Scene: attach/detach, commit, info, flags and every query form."""
from __future__ import annotations

import math

import numpy as np
import pytest

import coray
from coray._ffi import ffi
from conftest import build_scene, random_mesh, random_rays, unit_box
from test_geometry import Recorder, address

DOWN = ((0.25, 0.5, 2.0), (0.0, 0.0, -1.0))


def test_attach_detach_ids_and_info(device):
    vertices, indices = unit_box()
    geometry = coray.Geometry(device)
    geometry.set_vertices(vertices)
    geometry.set_indices(indices)
    geometry.commit()
    instance = coray.Instance(device, geometry)
    scene = coray.Scene(device)
    assert [scene.attach(instance) for _ in range(3)] == [0, 1, 2]
    scene.detach(1)
    assert sorted(scene.instances) == [0, 2]
    assert scene.attach(instance) == 1
    scene.commit()
    info = scene.info
    assert isinstance(info, coray.SceneInfo)
    assert info.instance_count == 3 and info.triangle_count == 36 and info.committed
    assert info.commit_count == 1
    assert info.bounds_lo == (0, 0, 0) and info.bounds_hi == (1, 1, 1)
    with pytest.raises(coray.InvalidArgument, match="instance_id = 7"):
        scene.detach(7)


def test_query_before_commit_raises_invalid_operation_with_message(device):
    scene = coray.Scene(device)
    rays = coray.make_rays([[0, 0, 0]], [[1, 0, 0]])
    queries = [lambda: scene.intersect(DOWN), lambda: scene.occluded(DOWN),
               lambda: scene.intersect_rays(rays), lambda: scene.occluded_rays(rays),
               lambda: scene.intersect_all(DOWN), lambda: scene.intersect_packet(np.tile(rays, 4)),
               lambda: scene.occluded_packet(np.tile(rays, 8))]
    for query in queries:
        with pytest.raises(coray.InvalidOperation) as caught:
            query()
        assert caught.value.status == coray.Status.ERROR_INVALID_OPERATION
        assert "not been committed" in caught.value.message


def test_commit_with_uncommitted_geometry_names_ids(device, box_scene):
    raw = coray.Geometry(device)
    box_scene.attach(coray.Instance(device, raw))
    with pytest.raises(coray.InvalidOperation, match="instance 1 uses geometry 1"):
        box_scene.commit()
    assert box_scene.intersect(DOWN)  # the previous committed state still answers


def test_instance_of_another_device(device, box_scene):
    with coray.Device() as other:
        with pytest.raises(coray.InvalidArgument, match="another device"):
            coray.Scene(other).attach(box_scene.instances[0])


def test_flags(device):
    scene = coray.Scene(device, robust=True)
    assert scene.robust and not scene.dynamic and scene.flags == coray.ROBUST
    scene.dynamic = True
    scene.robust = False
    assert scene.flags == coray.DYNAMIC
    with pytest.raises(coray.InvalidArgument):
        scene.flags = 0x40000000
    scene.commit()
    assert scene.info.flags == coray.DYNAMIC
    scene.fast_triangles = True
    assert scene.fast_triangles and scene.flags == coray.DYNAMIC | coray.FAST_TRIANGLES
    with pytest.raises(coray.InvalidArgument, match="asks for both"):
        scene.robust = True
    assert scene.flags == coray.DYNAMIC | coray.FAST_TRIANGLES  # the failed call changed nothing


def test_max_coordinate(device):
    assert coray.MAX_COORDINATE == 2.0 ** 60
    geometry = coray.Geometry(device)
    geometry.set_vertices(np.array([[0, 0, 0], [1, 0, 0], [0, 2.0 ** 61, 0]], dtype=np.float32))
    geometry.set_indices(np.array([[0, 1, 2]], dtype=np.uint32))
    with pytest.raises(coray.InvalidArgument, match="beyond CORAY_MAX_COORDINATE"):
        geometry.commit()


def test_build_quality(device):
    scene = coray.Scene(device)
    assert scene.build_quality is coray.BuildQuality.MEDIUM
    scene.commit()
    assert scene.info.top_build_quality is coray.BuildQuality.MEDIUM
    scene = coray.Scene(device, build_quality="low")
    assert scene.build_quality is coray.BuildQuality.LOW
    scene.build_quality = coray.BuildQuality.HIGH
    scene.commit()
    assert scene.info.top_build_quality is coray.BuildQuality.HIGH
    # DYNAMIC builds the top level at LOW; the property reads back unchanged.
    scene.dynamic = True
    scene.commit()
    assert scene.info.top_build_quality is coray.BuildQuality.LOW
    assert scene.build_quality is coray.BuildQuality.HIGH
    with pytest.raises(coray.InvalidArgument, match="quality = 3 is not a CorayBuildQuality"):
        scene.build_quality = 3
    assert scene.build_quality is coray.BuildQuality.HIGH


def test_same_hits_at_every_build_quality(device, rng):
    vertices, indices = random_mesh(rng, 2000)
    rays = random_rays(rng, 2000)
    geometry = coray.Geometry(device)
    geometry.set_vertices(vertices)
    geometry.set_indices(indices)
    scene = coray.Scene(device)
    for shift in (-1.5, 0.0, 1.5):
        scene.attach(coray.Instance(device, geometry, [1, 0, 0, shift, 0, 1, 0, 0, 0, 0, 1, 0]))
    results = []
    for quality in coray.BuildQuality:
        geometry.build_quality = scene.build_quality = quality
        geometry.commit()
        scene.commit()
        assert (geometry.info.build_quality, scene.info.top_build_quality) == (quality, quality)
        results.append(scene.intersect_rays(rays))
    assert np.count_nonzero(results[0]["primitive_id"] != coray.INVALID_ID) > 200
    for hits in results[1:]:
        assert hits.tobytes() == results[0].tobytes()


def test_empty_scene_misses(device):
    scene = coray.Scene(device)
    scene.commit()
    hit = scene.intersect(DOWN)
    assert not hit and hit.miss and math.isinf(hit.t)
    assert hit.geometry_id == hit.primitive_id == hit.instance_id == coray.INVALID_ID


def test_intersect_single_ray(box_scene):
    hit = box_scene.intersect(coray.Ray(org=(0.25, 0.5, 2.0), dir=(0, 0, -1)))
    assert hit and hit.t == pytest.approx(1.0)
    assert hit.geometry_id == 0 and hit.instance_id == 0 and hit.primitive_id in (2, 3)
    normal = np.array(hit.Ng) / np.linalg.norm(hit.Ng)
    np.testing.assert_allclose(normal, [0, 0, 1], atol=1e-6)
    # the other ray forms
    assert box_scene.intersect(DOWN) == hit
    record = coray.make_rays(*DOWN)
    assert box_scene.intersect(record[()]) == hit
    assert not box_scene.intersect((DOWN[0], DOWN[1], 0.0, 0.5))  # tfar before the box


def test_bad_rays_miss_or_raise(box_scene):
    assert not box_scene.intersect(((0.25, 0.5, math.nan), (0, 0, -1)))
    assert not box_scene.intersect(((0.25, 0.5, 2), (0, 0, 0)))
    with pytest.raises(coray.InvalidArgument):
        box_scene.intersect("ray")
    with pytest.raises(coray.InvalidArgument):
        box_scene.intersect(((0, 0), (0, 0, 1)))


def test_occluded(box_scene):
    assert box_scene.occluded(DOWN) is True
    assert box_scene.occluded((DOWN[0], DOWN[1], 0.0, 0.5)) is False


def test_intersect_rays_is_zero_copy(box_scene, monkeypatch, rng):
    recorder = Recorder(coray.scene.lib)
    monkeypatch.setattr(coray.scene, "lib", recorder)
    rays = random_rays(rng, 64)
    out = np.empty(64, coray.HIT_DTYPE)
    hits = box_scene.intersect_rays(rays, out=out)
    assert hits is out
    _, ray_pointer, hit_pointer, count = recorder.args("coray_intersect_stream")
    assert address(ray_pointer) == rays.ctypes.data and address(hit_pointer) == out.ctypes.data
    assert count == 64
    occluded = box_scene.occluded_rays(rays)
    _, ray_pointer, flag_pointer, count = recorder.args("coray_occluded_stream")
    assert address(ray_pointer) == rays.ctypes.data and address(flag_pointer) == occluded.ctypes.data
    np.testing.assert_array_equal(occluded, hits["geometry_id"] != coray.INVALID_ID)


def test_intersect_rays_keeps_shape_and_handles_empty(box_scene, rng):
    rays = random_rays(rng, 12).reshape(3, 4)
    assert box_scene.intersect_rays(rays).shape == (3, 4)
    assert box_scene.occluded_rays(rays).shape == (3, 4)
    empty = np.empty(0, coray.RAY_DTYPE)
    assert box_scene.intersect_rays(empty).shape == (0,)
    assert box_scene.occluded_rays(empty).shape == (0,)


def test_intersect_rays_validates(box_scene, rng):
    rays = random_rays(rng, 8)
    with pytest.raises(coray.InvalidArgument, match="RAY_DTYPE"):
        box_scene.intersect_rays(np.zeros((8, 8), np.float32))
    with pytest.raises(coray.InvalidArgument, match="NumPy"):
        box_scene.intersect_rays([1, 2])
    with pytest.raises(coray.InvalidArgument, match="contiguous"):
        box_scene.intersect_rays(rays[::2])
    with pytest.raises(coray.InvalidArgument, match="shape"):
        box_scene.intersect_rays(rays, out=np.empty(7, coray.HIT_DTYPE))
    with pytest.raises(coray.InvalidArgument, match="dtype"):
        box_scene.occluded_rays(rays, out=np.empty(8, np.int32))
    readonly = np.empty(8, coray.HIT_DTYPE)
    readonly.flags.writeable = False
    with pytest.raises(coray.InvalidArgument, match="writeable"):
        box_scene.intersect_rays(rays, out=readonly)


def test_intersect_arrays(box_scene):
    origins = np.array([[0.25, 0.5, 2.0], [5, 5, 2]])
    hits = box_scene.intersect_arrays(origins, [0, 0, -1])
    assert hits["t"][0] == pytest.approx(1) and math.isinf(hits["t"][1])
    hits = box_scene.intersect_arrays(origins, [0, 0, -1], tfar=0.5)
    assert (hits["geometry_id"] == coray.INVALID_ID).all()
    np.testing.assert_array_equal(box_scene.occluded_arrays(origins, [0, 0, -1]), [True, False])
    with pytest.raises(coray.InvalidArgument):
        box_scene.intersect_arrays(np.zeros((2, 2)), [0, 0, 1])


def _assert_same_hits(single: list, batch: np.ndarray) -> None:
    for k, hit in enumerate(single):
        got = coray.Hit.from_record(batch[k])
        assert got.geometry_id == hit.geometry_id and got.instance_id == hit.instance_id, k
        if hit:
            assert got.t == pytest.approx(hit.t, rel=1e-5), k
            if got.primitive_id != hit.primitive_id:  # a tie between two triangles
                assert got.t == pytest.approx(hit.t, rel=1e-6), k


@pytest.mark.parametrize("robust", [False, True])
def test_intersect_rays_agrees_with_intersect_on_a_random_mesh(device, rng, robust):
    vertices, indices = random_mesh(rng)
    scene = build_scene(device, vertices, indices, robust=robust)
    rays = random_rays(rng, 2000)
    single = [scene.intersect(ray) for ray in rays]
    assert sum(bool(h) for h in single) > 200  # the test means something
    _assert_same_hits(single, scene.intersect_rays(rays))
    occluded = scene.occluded_rays(rays)
    np.testing.assert_array_equal(occluded, [bool(h) for h in single])


@pytest.mark.parametrize("width", coray.PACKET_WIDTHS)
def test_packets_agree_with_intersect(device, rng, width):
    vertices, indices = random_mesh(rng, 200)
    scene = build_scene(device, vertices, indices)
    rays = random_rays(rng, 8 * width + 3)
    single = [scene.intersect(ray) for ray in rays]
    for start, (packet, valid) in zip(range(0, rays.size, width), coray.iter_packets(rays, width)):
        hits = scene.intersect_packet(packet, valid)
        occluded = scene.occluded_packet(packet, valid)
        lanes = int(valid.sum())
        _assert_same_hits(single[start:start + lanes], hits[:lanes])
        np.testing.assert_array_equal(occluded[:lanes].astype(bool),
                                      [bool(h) for h in single[start:start + lanes]])
        # inactive lanes are left as they were: miss records / zero
        assert (hits[lanes:] == coray.MISS_RECORD).all() and (occluded[lanes:] == 0).all()


def test_packet_inactive_lanes_keep_out(box_scene):
    rays = coray.make_rays(np.tile([0.25, 0.5, 2.0], (4, 1)), [0, 0, -1])
    out = np.frombuffer(b"\xee" * (4 * 36), coray.HIT_DTYPE).copy()
    hits = box_scene.intersect_packet(rays, [True, False, True, False], out=out)
    assert hits is out and hits[0]["t"] == pytest.approx(1) and hits[2]["t"] == pytest.approx(1)
    assert hits[1].tobytes() == hits[3].tobytes() == b"\xee" * 36
    flags = box_scene.occluded_packet(rays, [0, 1, 0, 1], out=np.full(4, 7, np.int32))
    np.testing.assert_array_equal(flags, [7, 1, 7, 1])


def test_packet_validation(box_scene):
    rays = coray.make_rays(np.zeros((5, 3)), [0, 0, 1])
    with pytest.raises(coray.InvalidArgument, match="width"):
        box_scene.intersect_packet(rays)
    with pytest.raises(coray.InvalidArgument, match="valid"):
        box_scene.intersect_packet(rays[:4], [True, False])
    with pytest.raises(coray.InvalidArgument):
        box_scene.intersect_packet(rays[:4], out=np.empty(4, np.float32))
    hits = box_scene.intersect_packet([DOWN] * 4)  # a sequence of rays works too
    assert (hits["t"] == np.float32(1)).all()


def _camera_rays(count: int, origin=(0.5, 0.5, 3.0)) -> np.ndarray:
    """16 * count rays from one origin, through a grid on z = 0 that covers the unit
    box and the box moved by +2 in x (4x4 pixels a packet, packets in row order)."""
    k = np.arange(16 * count)
    x = -0.4 + 3.8 * ((k % 16) % 4 + 4 * (k // 16)) / (4 * count) + 0.0137
    y = -0.3 + 1.6 * ((k % 16) // 4) / 4 + 0.0291
    targets = np.stack([x, y, np.zeros_like(x)], axis=1)
    origins = np.tile(np.float32(origin), (k.size, 1))
    return coray.make_rays(origins, targets - origins)


@pytest.fixture
def two_box_scene(device):
    vertices, indices = unit_box()
    moved = [1, 0, 0, 2, 0, 1, 0, 0, 0, 0, 1, 0]
    return build_scene(device, vertices, indices, transforms=(None, moved))


@pytest.mark.parametrize("coherent", [True, False])
def test_packet_arrays_equal_single_packets(two_box_scene, rng, coherent):
    # 5 packets: a run of 4 (one frustum when coherent) and a leftover packet
    rays = _camera_rays(5) if coherent else random_rays(rng, 80)
    valid = np.ones(80, bool)
    valid[[3, 17, 18, 79]] = False
    valid[32:48] = False  # a whole packet inactive
    out = np.frombuffer(b"\xee" * (80 * 36), coray.HIT_DTYPE).copy()
    hits = two_box_scene.intersect_packets(rays, valid, out=out)
    assert hits is out
    flags = two_box_scene.occluded_packets(rays, valid, out=np.full(80, 7, np.int32))
    for p in range(5):
        lanes = slice(16 * p, 16 * p + 16)
        single = two_box_scene.intersect_packet(rays[lanes], valid[lanes])
        single_flags = two_box_scene.occluded_packet(rays[lanes], valid[lanes])
        active = valid[lanes]
        assert hits[lanes][active].tobytes() == single[active].tobytes(), p
        np.testing.assert_array_equal(flags[lanes][active], single_flags[active])
    assert (hits[~valid].view(np.uint8) == 0xEE).all() and (flags[~valid] == 7).all()
    if coherent:  # both boxes, misses and the instance ids are exercised
        assert set(hits["instance_id"][valid]) == {0, 1, coray.INVALID_ID}
    # the defaults: all lanes active, misses / zeros for a fresh result
    all_hits = two_box_scene.intersect_packets(rays)
    assert all_hits.shape == (80,) and all_hits.dtype == coray.HIT_DTYPE
    np.testing.assert_array_equal(all_hits[valid], hits[valid])
    np.testing.assert_array_equal(two_box_scene.occluded_packets(rays)[valid], flags[valid])
    # a sequence of rays works too
    hits = two_box_scene.intersect_packets([DOWN] * 16)
    assert (hits["t"] == np.float32(1)).all() and (hits["instance_id"] == 0).all()


def test_packet_arrays_validation(two_box_scene, device):
    rays = _camera_rays(2)
    with pytest.raises(coray.InvalidArgument, match="16"):
        two_box_scene.intersect_packets(rays[:20])
    with pytest.raises(ValueError, match="16"):
        two_box_scene.occluded_packets(rays.reshape(2, 16))
    with pytest.raises(coray.InvalidArgument, match="valid"):
        two_box_scene.intersect_packets(rays, np.ones(16, bool))
    with pytest.raises(coray.InvalidArgument, match="valid"):
        two_box_scene.occluded_packets(rays, np.ones(33, bool))
    with pytest.raises(coray.InvalidArgument, match="out"):
        two_box_scene.intersect_packets(rays, out=np.empty(16, coray.HIT_DTYPE))
    with pytest.raises(coray.InvalidArgument, match="out"):
        two_box_scene.occluded_packets(rays, out=np.empty(32, np.float32))
    with pytest.raises(coray.InvalidArgument):
        two_box_scene.intersect_packets(np.zeros(32, np.float32))
    # no packets: NULL pointers and a count of 0 are passed
    assert two_box_scene.intersect_packets(rays[:0]).shape == (0,)
    assert two_box_scene.occluded_packets([]).shape == (0,)
    with pytest.raises(coray.InvalidOperation, match="not been committed"):
        coray.Scene(device).intersect_packets(rays)
    with pytest.raises(coray.InvalidOperation, match="not been committed"):
        coray.Scene(device).occluded_packets(rays)


@pytest.mark.parametrize("c_type, alignment", [("CorayRay4", 16), ("CorayHit8", 32), ("CorayRay16", 64),
                                               ("CorayHit16", 64)])
def test_aligned_new_fallback(c_type, alignment):
    for force in (False, True):
        for _ in range(20):
            pointer, owner = coray.scene.aligned_new(c_type, alignment, force_fallback=force)
            assert address(pointer) % alignment == 0
            assert bytes(ffi.buffer(pointer)) == b"\0" * ffi.sizeof(c_type)
            assert owner is not None


@pytest.mark.parametrize("count", [1, 3, 5])
def test_aligned_new_arrays(count):
    for force in (False, True):
        for _ in range(20):
            pointer, owner = coray.scene.aligned_new("CorayHit16", 64, count=count, force_fallback=force)
            assert address(pointer) % 64 == 0 and ffi.typeof(pointer) == ffi.typeof("CorayHit16 *")
            size = count * ffi.sizeof("CorayHit16")
            assert bytes(ffi.buffer(pointer, size)) == b"\0" * size
            assert owner is not None


def test_misaligned_packet_is_rejected_by_c(box_scene):
    raw = ffi.new("char[]", 512 + 128)
    base = address(raw)
    misaligned = ffi.cast("CorayRay16 *", raw + ((-base) % 64) + 4)
    hits, _owner = coray.scene.aligned_new("CorayHit16", 64)
    valid = ffi.new("int32_t[]", [1] * 16)
    status = coray.scene.lib.coray_intersect16(valid, box_scene.handle, misaligned, hits)
    with pytest.raises(coray.InvalidArgument, match="not aligned to 64"):
        coray.check(status)


def _two_layer_scene(device):
    """A transparent quad at z=1 in front of an opaque quad at z=0 (seen from +z)."""
    quad = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
    faces = np.array([[0, 1, 2], [0, 2, 3]], np.uint32)
    scene = coray.Scene(device)
    for z, transparent in ((1.0, True), (0.0, False), (-1.0, False)):
        geometry = coray.Geometry(device)
        geometry.set_vertices(quad + np.float32([0, 0, z]))
        geometry.set_indices(faces)
        geometry.transparent = transparent
        geometry.commit()
        scene.attach(coray.Instance(device, geometry))
    scene.commit()
    return scene


def test_intersect_all_transparency(device):
    scene = _two_layer_scene(device)
    ray = ((0.3, 0.6, 2.0), (0, 0, -1))
    hits = scene.intersect_all(ray)
    assert isinstance(hits, coray.HitList) and not hits.truncated
    assert [h.geometry_id for h in hits] == [0, 1] and hits.total_count == 2
    assert [h.t for h in hits] == pytest.approx([1.0, 2.0])
    one = scene.intersect_all(ray, capacity=1)
    assert len(one) == 1 and one.total_count == 2 and one.truncated and one[0].geometry_id == 0
    none = scene.intersect_all(ray, capacity=0)
    assert len(none) == 0 and none.total_count == 2
    assert [h.geometry_id for h in scene.intersect_all(ray, capacity=None)] == [0, 1]
    assert scene.intersect(ray).geometry_id == 0  # first-hit queries still report it


def test_intersect_all_on_shared_edge_reports_surface_once(device):
    scene = _two_layer_scene(device)
    hits = scene.intersect_all(((0.5, 0.5, 2.0), (0, 0, -1)))  # on the diagonal of both quads
    assert [h.geometry_id for h in hits] == [0, 1]


def test_intersect_all_grows_past_16(device):
    quad = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
    geometry = coray.Geometry(device)
    geometry.set_vertices(np.concatenate([quad + np.float32([0, 0, z]) for z in range(20)]))
    geometry.set_indices(np.concatenate([[[4 * k, 4 * k + 1, 4 * k + 2]] for k in range(20)]))
    geometry.transparent = True
    geometry.commit()
    scene = coray.Scene(device)
    scene.attach(coray.Instance(device, geometry))
    scene.commit()
    ray = ((0.6, 0.2, 50.0), (0, 0, -1))
    assert len(scene.intersect_all(ray)) == 16 and scene.intersect_all(ray).total_count == 20
    hits = scene.intersect_all(ray, capacity=None)
    assert len(hits) == 20 and [h.t for h in hits] == sorted(h.t for h in hits)
    with pytest.raises(coray.InvalidArgument):
        scene.intersect_all(ray, capacity=-1)
