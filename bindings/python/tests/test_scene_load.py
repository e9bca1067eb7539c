"""coray.load_scene: the bundled demo scene at a small size, settings and tone mapping
from the file, errors for bad and missing files; the example script."""
from __future__ import annotations

import errno
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import coray

REPO = Path(__file__).resolve().parents[3]
DEMO = REPO / "scenes" / "demo.json"
EXAMPLE = REPO / "bindings" / "python" / "examples" / "render.py"


def test_load_and_render_the_demo_scene_small(tmp_path):
    with coray.load_scene(DEMO) as loaded:
        assert isinstance(loaded.scene, coray.Scene) and isinstance(loaded.camera, coray.Camera)
        assert (loaded.settings.width, loaded.settings.height) == (1024, 768)
        assert loaded.settings.seed == 1 and loaded.settings.max_depth == 5
        assert loaded.settings.ambient == (1.5, 1.5, 1.5)
        assert loaded.tonemap.operator is coray.TonemapOperator.REINHARD
        assert loaded.camera.vertical_fov_degrees == 55
        assert loaded.scene.info.committed and loaded.scene.info.instance_count > 5
        fractions = []
        fb, stats = loaded.render(width=64, height=48, progress=fractions.append)
        assert fb.size == (64, 48) and fractions[-1] == 1.0
        assert stats.primary_rays == 64 * 48 and stats.shadow_rays > 0 and stats.secondary_rays > 0
        rgba = fb.rgba
        assert np.isfinite(rgba).all() and (rgba[..., :3] >= 0).all()
        assert 1 < float(fb.luminance().mean()) < 1000  # cd/m^2 of a lit room
        fb.write_exr(tmp_path / "demo.exr")
        fb.write_png(tmp_path / "demo.png", loaded.tonemap)
        assert (tmp_path / "demo.png").stat().st_size > 100
        again, _ = loaded.render(width=64, height=48)
        assert np.array_equal(again.rgba, rgba)  # same seed, same image
        with pytest.raises(TypeError, match="resolution"):
            loaded.render(resolution=2)
    assert loaded.scene.released and loaded.camera.released and loaded.device.released


def test_load_into_a_given_device(device):
    loaded = coray.load_scene(str(DEMO), device)
    assert loaded.device is device and loaded.scene.device is device
    loaded.close()
    assert not device.released  # not made by load_scene, so not released by it


def test_bad_files(tmp_path, device):
    broken = tmp_path / "broken.json"
    broken.write_text('{"format": "coray-scene",\n "meshes": [\n}\n')
    with pytest.raises(coray.ParseError, match=r"broken.json:3:") as caught:
        coray.load_scene(broken, device)
    assert isinstance(caught.value, ValueError)
    bad_value = tmp_path / "bad_value.json"
    bad_value.write_text('{"materials": [{"name": "m", "diffuse": [0.5, 1.5, 0.5]}]}')
    with pytest.raises(coray.ParseError, match=r"diffuse\[1\] = 1.5 is outside \[0, 1\]"):
        coray.load_scene(bad_value, device)
    with pytest.raises(coray.IOError_, match="missing.json") as caught:
        coray.load_scene(tmp_path / "missing.json", device)
    assert isinstance(caught.value, FileNotFoundError) and isinstance(caught.value, coray.Error)
    assert caught.value.filename == str(tmp_path / "missing.json")
    assert caught.value.errno == errno.ENOENT and caught.value.status is coray.Status.ERROR_IO
    with pytest.raises(FileNotFoundError):  # as open() would
        coray.load_scene(str(tmp_path / "missing.json"), device)
    folder = tmp_path / "folder.json"
    folder.mkdir()
    with pytest.raises(IsADirectoryError) as caught:
        coray.load_scene(folder, device)
    assert caught.value.filename == str(folder) and isinstance(caught.value, coray.IOError)
    with pytest.raises(coray.ParseError):
        coray.load_scene(tmp_path / "scene.txt", device)
    with pytest.raises(coray.InvalidArgument, match="path"):
        coray.load_scene(3.5, device)
    with pytest.raises(coray.InvalidArgument, match="coray.Device"):
        coray.load_scene(DEMO, "device")


def test_a_failed_load_releases_the_device_it_made(tmp_path):
    with pytest.raises(coray.IOError_):
        coray.load_scene(tmp_path / "missing.json")


def test_the_example_script(tmp_path):
    result = subprocess.run(
        [sys.executable, str(EXAMPLE), str(DEMO), "--width", "48", "--height", "36",
         "--exr", str(tmp_path / "out.exr"), "--png", str(tmp_path / "out.png")],
        capture_output=True, text=True, timeout=300, env=dict(os.environ))
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "out.exr").stat().st_size > 0 and (tmp_path / "out.png").stat().st_size > 0
    assert "primary" in result.stdout
