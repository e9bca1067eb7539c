"""coray.render: photometric checks against rho/pi * I / r^2, materials through scene
commits, settings and stats, progress, cancellation and exceptions in the callback."""
from __future__ import annotations

import math
import threading

import numpy as np
import pytest

import coray
from conftest import (LIGHT_DISTANCE, LIGHT_INTENSITY, centre_luminance, lambert, plane_geometry,
                      lit_plane)

SIZE = 65  # odd: the centre pixel looks straight down the axis


def within(got: float, expected: float, rel: float = 0.01) -> bool:
    return abs(got - expected) <= rel * abs(expected)


def test_a_lambertian_plane_under_an_omni_light(device, lit):
    scene, _, _, _, camera = lit
    fb = coray.Framebuffer(device, SIZE, SIZE, aovs=["depth", "albedo", "primitive_id"])
    out, stats = coray.render(scene, camera, fb)
    assert out is fb
    assert within(centre_luminance(fb), lambert(0.8))  # the default material
    c = SIZE // 2
    assert fb.rgba[c, c, 3] == 1.0
    assert abs(fb.depth[c, c] - LIGHT_DISTANCE) < 1e-3
    assert np.allclose(fb.albedo[c, c], 0.8)
    assert fb.primitive_id[c, c] in (0, 1)
    assert stats.primary_rays == SIZE * SIZE and stats.shadow_rays == SIZE * SIZE
    assert stats.secondary_rays == 0 and stats.seconds >= 0 and stats.rays == 2 * SIZE * SIZE


def test_off_axis_pixels_follow_the_cosine_law(device, lit):
    scene, _, _, _, camera = lit
    fb, _ = coray.render(scene, camera, coray.Framebuffer(device, SIZE, SIZE))
    tan_half = math.tan(math.radians(45) / 2)
    for x in (0, 10, 50):
        ndc = (2 * (x + 0.5) / SIZE - 1) * tan_half
        r2 = LIGHT_DISTANCE ** 2 * (1 + ndc ** 2)  # the plane point (5 ndc, 0, 0)
        cos = LIGHT_DISTANCE / math.sqrt(r2)
        expected = 0.8 / math.pi * LIGHT_INTENSITY * cos / r2
        assert within(float(fb.luminance()[SIZE // 2, x]), expected, 1e-3), x


def test_materials_show_after_the_next_scene_commit(device, lit):
    scene, geometry, instance, _, camera = lit
    fb = coray.Framebuffer(device, SIZE, SIZE)
    geometry.material = coray.Material(device, diffuse=0.4)
    coray.render(scene, camera, fb)
    assert within(centre_luminance(fb), lambert(0.8))  # not committed yet
    scene.commit()
    coray.render(scene, camera, fb)
    assert within(centre_luminance(fb), lambert(0.4))
    instance.material = dark = coray.Material(device, diffuse=0.2)  # overrides the geometry's
    scene.commit()
    coray.render(scene, camera, fb)
    assert within(centre_luminance(fb), lambert(0.2))
    dark.diffuse = 0.6
    coray.render(scene, camera, fb)
    assert within(centre_luminance(fb), lambert(0.2))
    scene.commit()
    coray.render(scene, camera, fb)
    assert within(centre_luminance(fb), lambert(0.6))


def test_a_texture_multiplies_the_diffuse_reflectance(device, lit):
    scene, _, instance, _, camera = lit
    texture = coray.Texture.from_array(device, np.full((8, 8, 4), 0.5, np.float32))
    instance.material = coray.Material(device, diffuse=1.0, diffuse_texture=texture)
    del texture
    scene.commit()
    fb, _ = coray.render(scene, camera, coray.Framebuffer(device, SIZE, SIZE))
    assert within(centre_luminance(fb), lambert(0.5))


def test_lights_attach_detach_and_change_at_commit(device, lit):
    scene, _, _, light, camera = lit
    fb = coray.Framebuffer(device, SIZE, SIZE)
    second = coray.Light.omni(device, (0, 0, LIGHT_DISTANCE), 50)
    second_id = scene.attach_light(second)
    coray.render(scene, camera, fb)
    assert within(centre_luminance(fb), lambert(0.8))
    scene.commit()
    coray.render(scene, camera, fb)
    assert within(centre_luminance(fb), lambert(0.8, 150))
    light.intensity = 300
    scene.detach_light(second_id)
    scene.commit()
    coray.render(scene, camera, fb)
    assert within(centre_luminance(fb), lambert(0.8, 300))


def test_settings_background_ambient_and_samples(device, lit):
    scene, _, _, _, camera = lit
    fb = coray.Framebuffer(device, 16, 16)
    settings = coray.RenderSettings(samples_per_pixel=4, ambient=2.0)
    _, stats = coray.render(scene, camera, fb, settings)
    assert stats.primary_rays == 16 * 16 * 4
    empty = coray.Scene(device)
    empty.commit()
    coray.render(empty, camera, fb, coray.RenderSettings(background=(1, 2, 3)))
    assert np.allclose(fb.rgba[..., :3], (1, 2, 3)) and (fb.rgba[..., 3] == 0).all()
    made, _ = coray.render(empty, camera, settings=coray.RenderSettings(width=7, height=3))
    assert made.size == (7, 3)


@pytest.mark.parametrize("settings, words", [
    (coray.RenderSettings(samples_per_pixel=0), r"samples_per_pixel = 0 is outside \[1, 65536\]"),
    (coray.RenderSettings(max_depth=65), r"max_depth = 65 is outside \[0, 64\]"),
    (coray.RenderSettings(background=(0, -1, 0)), r"background\[1\] = -1 must be finite and >= 0"),
    (coray.RenderSettings(ambient=math.nan), r"ambient\[0\] = nan must be finite and >= 0"),
    (coray.RenderSettings(seed=-1), r"seed = -1 is outside 0..2\^32-1"),
    (coray.RenderSettings(samples_per_pixel="many"), r"samples_per_pixel = 'many' is not an int"),
])
def test_bad_settings_are_named(device, lit, settings, words):
    scene, _, _, _, camera = lit
    with pytest.raises(coray.InvalidArgument, match=words):
        coray.render(scene, camera, coray.Framebuffer(device, 4, 4), settings)


def test_render_errors(device, lit):
    scene, _, _, _, camera = lit
    fb = coray.Framebuffer(device, 4, 4)
    fresh = coray.Scene(device)
    with pytest.raises(coray.InvalidOperation, match="not been committed"):
        coray.render(fresh, camera, fb)
    with pytest.raises(coray.InvalidArgument, match="is not a coray.Camera"):
        coray.render(scene, fb, fb)
    with pytest.raises(coray.InvalidArgument, match="is not a coray.Scene"):
        coray.render(camera, camera, fb)
    with pytest.raises(coray.InvalidArgument, match="is not a coray.Framebuffer"):
        coray.render(scene, camera, np.zeros((4, 4, 4), np.float32))
    with pytest.raises(coray.InvalidArgument, match="RenderSettings"):
        coray.render(scene, camera, fb, {"samples_per_pixel": 2})
    with pytest.raises(coray.InvalidArgument, match="not callable"):
        coray.render(scene, camera, fb, progress=0.5)
    other = coray.Device()
    with pytest.raises(coray.InvalidArgument, match="another device"):
        coray.render(scene, coray.Camera(other), fb)
    camera.release()
    with pytest.raises(coray.InvalidArgument, match="not a live handle"):
        coray.render(scene, camera, fb)


def test_progress_runs_on_the_calling_thread_and_ends_at_one(device, lit):
    scene, _, _, _, camera = lit
    calls: list[tuple[float, int]] = []
    fb = coray.Framebuffer(device, 300, 200)  # 5 x 4 tiles
    coray.render(scene, camera, fb, progress=lambda f: calls.append((f, threading.get_ident())))
    fractions = [f for f, _ in calls]
    assert fractions[-1] == 1.0 and fractions == sorted(fractions)
    assert all(0.0 <= f <= 1.0 for f in fractions)
    assert {t for _, t in calls} == {threading.get_ident()}
    coray.render(scene, camera, fb, progress=lambda f: True)  # True and None go on


@pytest.fixture
def one_thread():
    with coray.Device(threads=1) as d:  # the caller renders every tile: cancels at once
        yield d


def test_returning_false_cancels(one_thread):
    scene, _, _, _, camera = lit_plane(one_thread)
    fb = coray.Framebuffer(one_thread, 256, 256)  # 16 tiles
    calls = []

    def stop(fraction):
        calls.append(fraction)
        return False

    with pytest.raises(coray.CancelledError) as caught:
        coray.render(scene, camera, fb, progress=stop)
    assert caught.value.status_name == "CORAY_ERROR_CANCELLED"
    assert isinstance(caught.value, coray.Cancelled) and len(calls) == 1 and calls[0] < 1
    # The device works on; the next render completes.
    _, stats = coray.render(scene, camera, fb)
    assert stats.primary_rays == 256 * 256


def test_an_exception_in_the_callback_cancels_and_is_reraised(one_thread):
    scene, _, _, _, camera = lit_plane(one_thread)
    fb = coray.Framebuffer(one_thread, 256, 256)
    calls = []

    def boom(fraction):
        calls.append(fraction)
        raise ZeroDivisionError("the callback failed")

    with pytest.raises(ZeroDivisionError, match="the callback failed") as caught:
        coray.render(scene, camera, fb, progress=boom)
    assert len(calls) == 1  # cancelled at once, never called again
    assert any(entry.name == "boom" for entry in caught.traceback)  # the original traceback

    def interrupt(fraction):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        coray.render(scene, camera, fb, progress=interrupt)
    coray.render(scene, camera, fb)  # still usable


def test_an_exception_at_the_final_call_is_reraised(device, lit):
    scene, _, _, _, camera = lit
    fb = coray.Framebuffer(device, 8, 8)  # one tile: the only call is the final 1.0

    def late(fraction):
        if fraction == 1.0:
            raise RuntimeError("after the last tile")

    with pytest.raises(RuntimeError, match="after the last tile"):
        coray.render(scene, camera, fb, progress=late)


def test_a_spot_edge_and_a_mirror(device):
    geometry_plane = coray.Geometry(device)
    geometry_plane.set_vertices(np.array([[-10, -10, 0], [10, -10, 0], [10, 10, 0], [-10, 10, 0]], np.float32))
    geometry_plane.set_indices(np.array([[0, 1, 2], [0, 2, 3]], np.uint32))
    geometry_plane.commit()
    scene = coray.Scene(device)
    scene.attach(coray.Instance(device, geometry_plane))
    spot = coray.Light.spot(device, (0, 0, 5), (0, 0, -1), 100, inner_angle=0.1, outer_angle=0.2)
    scene.attach_light(spot)
    scene.commit()
    camera = coray.Camera(device)
    fb, _ = coray.render(scene, camera, coray.Framebuffer(device, SIZE, SIZE))
    lum = fb.luminance()
    assert within(float(lum[SIZE // 2, SIZE // 2]), lambert(0.8))
    assert float(lum[SIZE // 2, 0]) == 0.0  # far outside the cone
    # A mirror: the plane reflects the background, times its reflectance.
    scene.detach_light(0)
    geometry_plane.material = coray.Material(device, type="mirror", specular=0.5)
    scene.commit()
    fb, stats = coray.render(scene, camera, fb, coray.RenderSettings(background=(2, 2, 2)))
    assert np.allclose(fb.rgba[SIZE // 2, SIZE // 2, :3], 1.0, rtol=1e-5)
    assert stats.secondary_rays == SIZE * SIZE


def test_other_python_threads_run_during_a_render(one_thread):
    """cffi releases the GIL for the C call: another Python thread runs in the middle
    of the render (with the GIL held it could not run at all until the call returns,
    as no callback is given)."""
    import time

    scene, _, _, _, camera = lit_plane(one_thread)
    fb = coray.Framebuffer(one_thread, 1024, 1024)
    settings = coray.RenderSettings(samples_per_pixel=4)
    stamps: list[float] = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.001)

    worker = threading.Thread(target=tick)
    worker.start()
    try:
        start = time.perf_counter()
        coray.render(scene, camera, fb, settings)
        end = time.perf_counter()
    finally:
        stop.set()
        worker.join()
    margin = 0.25 * (end - start)
    assert end - start > 0.02, "the render is too short to tell"
    assert any(start + margin < t < end - margin for t in stamps)


def test_adaptive_anti_aliasing_refines_edges(device):
    # A small square on a black background: its edges need more than the corners.
    geometry = plane_geometry(device, half=1.0)
    scene = coray.Scene(device)
    scene.attach(coray.Instance(device, geometry))
    scene.attach_light(coray.Light.omni(device, (0, 0, LIGHT_DISTANCE), LIGHT_INTENSITY))
    scene.commit()
    camera = coray.Camera(device)
    assert coray.RenderSettings().aa_mode == coray.AaMode.UNIFORM
    assert [m.name for m in coray.AaMode][:4] == ["UNIFORM", "OFF", "ADAPTIVE", "ADAPTIVE_HIGH"]
    assert [int(m) for m in coray.AaMode][:4] == [0, 1, 2, 3]
    for mode in (coray.AaMode.ADAPTIVE, "adaptive_high"):
        settings = coray.RenderSettings(aa_mode=mode, width=32, height=32)
        fb, stats = coray.render(scene, camera, settings=settings)
        assert stats.visibility_rays > 0 and stats.refined_pixels > 0, mode
        assert 0 < stats.refined_pixels < 32 * 32
    _, uniform = coray.render(scene, camera, settings=coray.RenderSettings(width=32, height=32))
    assert uniform.visibility_rays == 0 and uniform.refined_pixels == 0
    _, off = coray.render(scene, camera, settings=coray.RenderSettings(
        aa_mode=coray.AaMode.OFF, samples_per_pixel=4, width=32, height=32))
    assert off.primary_rays == 32 * 32
    with pytest.raises(coray.InvalidArgument, match="aa_mode"):
        coray.render(scene, camera, settings=coray.RenderSettings(aa_mode=99, width=8, height=8))
    with pytest.raises(coray.InvalidArgument, match="aa_mode"):
        coray.RenderSettings(aa_mode="fancy")._to_c()
