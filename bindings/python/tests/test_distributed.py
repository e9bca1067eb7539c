"""coray.distributed on a LocalCluster of 2 worker processes: tiles, frames,
illuminance chunks and daylight series bit-identical to one process; the scene loaded
once per worker; scene errors arriving as coray errors; a worker killed mid-render
losing nothing; the coray-dask command; the cost model."""
from __future__ import annotations

import copy
import json
import math
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

import coray
import coray.distributed as cd
from coray.distributed import _worker
from coray.distributed.cost import CostModel

import distributed
from distributed import Client, LocalCluster  # tools/bootstrap.sh installs dask[distributed]

SCENE = {
    "camera": {"position": [0.4, 1.6, 4.2], "look_at": [0, 0.5, 0], "fov": 45},
    "render": {"width": 192, "height": 128, "spp": 1, "ambient": 0.05},
    "materials": [{"name": "red", "diffuse": [0.7, 0.1, 0.1], "specular": 0.2, "exponent": 40},
                  {"name": "mirror", "type": "mirror"},
                  {"name": "floor", "diffuse": 0.6}],
    "meshes": [{"name": "ball", "material": "red", "sphere": {"radius": 0.5, "segments": 24, "rings": 12}},
               {"name": "chrome", "material": "mirror",
                "sphere": {"center": [0.7, 0.4, 0.3], "radius": 0.4, "segments": 24, "rings": 12}},
               {"name": "crate", "box": {"min": [-0.2, 0, -1.2], "max": [0.5, 0.7, -0.6]}},
               {"name": "ground", "material": "floor", "quad": {"center": [0, 0, 0], "size": 8, "normal": [0, 1, 0]}}],
    "instances": [{"mesh": "ball", "name": "ball", "transform": {"translate": [-0.6, 0.5, 0]}}],
    "lights": [{"type": "rectangle", "position": [-1, 3, -1], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1],
                "intensity": 40, "samples": 4},
               {"type": "spot", "position": [2, 3, 2], "look_at": [0, 0, 0], "intensity": 60}],
}

DAYLIGHT = {"year": 2024, "month": 6, "day": 21, "hour": 10, "latitude": 48.1, "longitude": 11.6,
            "timezone_hours": 2, "up": [0, 1, 0], "north": [0, 0, -1],
            "sky_width": 64, "sky_height": 32, "sky_samples": 8}


def write_scene(folder: Path, data: dict, name: str = "scene.json") -> Path:
    path = folder / name
    path.write_text(json.dumps(data))
    return path


def local_render(path: Path, **settings) -> np.ndarray:
    with coray.load_scene(path) as loaded:
        fb, _ = loaded.render(**settings)
        return np.array(fb.rgba)


def local_render_daylight(path: Path, daylight: dict, camera: dict | None = None) -> np.ndarray:
    with coray.load_scene(path) as loaded:
        fields = {k: tuple(v) if isinstance(v, list) else v for k, v in daylight.items()}
        dl = coray.Daylight(**fields)
        loaded.scene.attach_light(coray.Light.sun(loaded.device, dl))
        loaded.scene.set_sky(dl)
        loaded.scene.commit()
        if camera:
            loaded.camera.update(**camera)
        fb, _ = loaded.render()
        return np.array(fb.rgba)


@pytest.fixture(scope="module")
def client():
    # Two worker processes of one thread each, ports chosen by Dask, closed after the module.
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=40) as cluster, Client(cluster) as c:
        c.wait_for_workers(2, timeout=120)
        yield c


@pytest.fixture
def scene_path(tmp_path):
    return write_scene(tmp_path, SCENE)


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("render", [{"spp": 4}, {"aa": "adaptive"}, {"aa": "adaptive_high"}],
                         ids=["uniform", "adaptive", "adaptive_high"])
def test_tiles_are_bit_identical_to_one_process(client, scene_path, tmp_path, render):
    with cd.ClusterScene(client, scene_path) as scene:
        fb, report = scene.render_tiled({"render": render}, tile=64, exr=tmp_path / "t.exr",
                                        png=tmp_path / "t.png")
        assert (report.tiles, report.tile, report.width, report.height) == (6, 64, 192, 128)
        got = np.array(fb.rgba)
    settings = {"samples_per_pixel": 4} if "spp" in render else {"aa_mode": render["aa"]}
    want = local_render(scene_path, **settings)
    assert same_bits(got, want)
    assert got[..., 3].max() == 1.0 and got[..., :3].max() > 0  # a lit image, not an empty one
    # The PNG written once from the assembled frame is the one-process PNG, byte for byte.
    with coray.load_scene(scene_path) as loaded:
        fb_local, _ = loaded.render(**settings)
        fb_local.write_png(tmp_path / "local.png", loaded.tonemap)
    assert (tmp_path / "t.png").read_bytes() == (tmp_path / "local.png").read_bytes()
    assert (tmp_path / "t.exr").stat().st_size > 0


def test_tiles_off_the_grid_are_refused_and_the_cost_model_chooses_one(client, scene_path):
    with cd.ClusterScene(client, scene_path) as scene:
        with pytest.raises(coray.InvalidArgument, match="multiple of 64"):
            scene.submit_tiles(tile=100)
        model = scene.cost_model(probe_pixels=2048)
        assert model.seconds_per_pixel > 0 and model.task_overhead > 0
        fb, report = scene.render_tiled(width=320, height=192, progress=False)
        assert report.model is not None and report.tile % 64 == 0
        assert report.tile == report.model.choose_tile(320, 192, 2)
        got = np.array(fb.rgba)
    assert same_bits(got, local_render(scene_path, width=320, height=192))


def test_the_scene_is_loaded_once_per_worker(client, scene_path):
    with cd.ClusterScene(client, scene_path) as scene:
        scene.render_tiled(tile=64)
        scene.render_tiled({"render": {"spp": 4}}, tile=64)
        loads = client.run(lambda digest=scene.digest: _worker._SCENES[digest].loads
                           if digest in _worker._SCENES else 0)
        # 12 tiles over two workers: each that ran any loaded the scene exactly once.
        assert sorted(loads.values())[-1] == 1 and sum(loads.values()) >= 1
        digest = scene.digest
    # close() unloads it everywhere.
    left = client.run(lambda d=digest: d in _worker._SCENES or d in _worker._SOURCES)
    assert not any(left.values())
    # Two open on the same scene share it; it goes with the last.
    with cd.ClusterScene(client, scene_path) as first:
        with cd.ClusterScene(client, scene_path) as second:
            assert first.digest == second.digest
            first.render_tiled(tile=64)
        fb, _ = first.render_tiled(tile=64)  # still there after the second closed
        assert same_bits(np.array(fb.rgba), local_render(scene_path))
    left = client.run(lambda d=digest: d in _worker._SCENES or d in _worker._SOURCES)
    assert not any(left.values())


def test_frames_camera_daylight_instances_lights(client, scene_path, tmp_path):
    moved = {"transform": {"translate": [0.1, 0.5, 0.6]}}
    frames = {
        "defaults": {"render": {"width": 96, "height": 64}},
        "frames": [
            {"camera": {"position": [1.5, 1.2, 3.5]}},
            {"daylight": DAYLIGHT},
            {"instances": {"ball": moved}, "lights": {"1": {"intensity": 20}}},
            {"instances": {"0": moved, "chrome": {"transform": {"translate": [0, 0.5, 0]}}}},
            {},
        ],
    }
    with cd.ClusterScene(client, scene_path) as scene:
        got = dict(scene.iter_frames(frames))
        written = scene.render_frames({"frames": [{"render": {"width": 64, "height": 32}}]},
                                      output=str(tmp_path / "out" / "frame_{index:03d}.png"))
    assert sorted(got) == [0, 1, 2, 3, 4]
    small = {"width": 96, "height": 64}
    with coray.load_scene(scene_path) as loaded:
        loaded.camera.update(position=(1.5, 1.2, 3.5))
        fb, _ = loaded.render(**small)
        assert same_bits(got[0], np.array(fb.rgba))
    sky = local_render_daylight(write_scene(tmp_path, {**SCENE, "render": {**SCENE["render"], **small}},
                                            "small.json"), DAYLIGHT)
    assert same_bits(got[1], sky)
    patched = copy.deepcopy(SCENE)
    patched["instances"][0].update(moved)
    patched["lights"][1]["intensity"] = 20
    assert same_bits(got[2], local_render(write_scene(tmp_path, patched, "patched.json"), **small))
    # A mesh placed once by its own transform, named by the mesh's name.
    patched = copy.deepcopy(SCENE)
    patched["instances"][0].update(moved)
    next(m for m in patched["meshes"] if m["name"] == "chrome")["transform"] = {"translate": [0, 0.5, 0]}
    assert same_bits(got[3], local_render(write_scene(tmp_path, patched, "patched4.json"), **small))
    # The last frame is the file's own again (after daylight and patches on the same workers).
    assert same_bits(got[4], local_render(scene_path, **small))
    assert written == {0: str(tmp_path / "out" / "frame_000.png")}
    assert (tmp_path / "out" / "frame_000.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_transform_and_light_frames_keep_the_scene_loaded(client, scene_path, tmp_path):
    """Frames that only move instances and change lights are applied to the loaded
    scene in place (coray_scene_get_instance / coray_scene_get_light, one commit), on
    every worker, and back to the file's state; a material change reloads."""
    moves = [{"instances": {"ball": {"transform": {"translate": [0.1 * k, 0.5, 0.2 * k]}}},
              "lights": {"0": {"intensity": 10 + 10 * k}, "1": {"position": [2, 3, 2 - k]}}}
             for k in range(4)]
    frames = {"defaults": {"render": {"width": 64, "height": 48}}, "frames": moves + [{}]}
    with cd.ClusterScene(client, scene_path) as scene:
        got = dict(scene.iter_frames(frames))
        loads = client.run(lambda digest=scene.digest: _worker._SCENES[digest].loads
                           if digest in _worker._SCENES else 0)
        assert max(loads.values()) == 1, loads
        recoloured = dict(scene.iter_frames({"frames": [{"instances": {"ball": {"material": "floor"}},
                                                         "render": {"width": 32, "height": 24}}]}))
        loads = client.run(lambda digest=scene.digest: _worker._SCENES[digest].loads
                           if digest in _worker._SCENES else 0)
        assert max(loads.values()) == 2, loads
    small = {"width": 64, "height": 48}
    for k in range(4):
        patched = copy.deepcopy(SCENE)
        patched["instances"][0]["transform"] = {"translate": [0.1 * k, 0.5, 0.2 * k]}
        patched["lights"][0]["intensity"] = 10 + 10 * k
        patched["lights"][1]["position"] = [2, 3, 2 - k]
        assert same_bits(got[k], local_render(write_scene(tmp_path, patched, f"moved{k}.json"), **small)), k
    assert same_bits(got[4], local_render(scene_path, **small))
    patched = copy.deepcopy(SCENE)
    patched["instances"][0]["material"] = "floor"
    assert same_bits(recoloured[0], local_render(write_scene(tmp_path, patched, "recoloured.json"),
                                                 width=32, height=24))


def test_illuminance_chunks_and_daylight_series(client, scene_path):
    rng = np.random.default_rng(5)
    points = np.column_stack([rng.uniform(-2, 2, 3000), np.full(3000, 0.01), rng.uniform(-2, 2, 3000)])
    normals = np.tile([0.0, 1.0, 0.0], (3000, 1))
    times = [{**DAYLIGHT, "hour": h} for h in (6, 9, 12, 15, 18)]
    with cd.ClusterScene(client, scene_path) as scene:
        lux = scene.illuminance(points, normals, seed=3, chunk=700)
        series = scene.daylight_series(times, points[:200], normals[:200], chunk=2)
    with coray.load_scene(scene_path) as loaded:
        want = loaded.scene.illuminance(points, normals, seed=3)
    assert lux.dtype == np.float32 and same_bits(lux, want) and lux.max() > 0
    assert series.shape == (5, 200)
    for i, t in enumerate(times):
        with coray.load_scene(scene_path) as loaded:
            dl = coray.Daylight(**{k: tuple(v) if isinstance(v, list) else v for k, v in t.items()})
            loaded.scene.attach_light(coray.Light.sun(loaded.device, dl))
            loaded.scene.set_sky(dl)
            loaded.scene.commit()
            assert same_bits(series[i], loaded.scene.illuminance(points[:200], normals[:200]))
    assert series[2].mean() > series[0].mean()  # noon is brighter than 6 am


def test_bad_input_reports_the_scene_error(client, scene_path, tmp_path):
    with cd.ClusterScene(client, scene_path) as scene:
        with pytest.raises(coray.InvalidArgument, match="equals position"):
            scene.render_tiled({"camera": {"look_at": [0.4, 1.6, 4.2]}}, tile=64)
        with pytest.raises(coray.InvalidArgument, match="unknown field 'fov_degrees'"):
            dict(scene.iter_frames([{"camera": {"fov_degrees": 30}}]))
        with pytest.raises(coray.InvalidArgument, match="instance 'nothing' names no instance"):
            dict(scene.iter_frames([{"instances": {"nothing": {"transform": {"scale": 2}}}}]))
        with pytest.raises(coray.ParseError, match="intensity"):
            dict(scene.iter_frames([{"lights": {"0": {"intensity": -5}}}]))
        with pytest.raises(coray.InvalidArgument, match="unknown key 'camra'"):
            dict(scene.iter_frames([{"camra": {}}]))
        # A bad daylight fails its frame; the same worker's next frames are still right.
        with pytest.raises(coray.InvalidArgument, match="month"):
            dict(scene.iter_frames([{"daylight": {**DAYLIGHT, "month": 13}}]))
        fb, _ = scene.render_tiled(tile=64)
        assert same_bits(np.array(fb.rgba), local_render(scene_path))
    # A scene that does not parse: the loader's message, with the position.
    with pytest.raises(coray.ParseError, match=r"scene\.json:1:\d+: syntax error"):
        cd.ClusterScene(client, b'{"camera": {"position": [0, 0, 1], }')
    # A scene naming a missing mesh: the IO error naming it.
    bad = {**SCENE, "meshes": SCENE["meshes"] + [{"name": "teapot", "file": "teapot.obj"}]}
    with pytest.raises(coray.IOError, match="teapot.obj"):
        cd.ClusterScene(client, write_scene(tmp_path, bad, "bad.json"))


def test_a_killed_worker_loses_nothing(tmp_path):
    path = write_scene(tmp_path, {**SCENE, "render": {**SCENE["render"], "width": 384, "height": 256}})
    want = local_render(path, samples_per_pixel=9)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=50) as cluster, Client(cluster) as client:
        client.wait_for_workers(2, timeout=120)
        pids = client.run(os.getpid)
        killed: list[str] = []
        lock = threading.Lock()

        def on_tile(x, y, rgba):
            # After the first tile: kill the worker process that is running a tile now.
            with lock:
                if killed:
                    return
                busy = [addr for addr, keys in client.processing().items() if keys and addr in pids]
                if busy:
                    killed.append(busy[0])
                    os.kill(pids[busy[0]], signal.SIGKILL)

        with cd.ClusterScene(client, path) as scene:
            fb, report = scene.render_tiled({"render": {"spp": 9}}, tile=64, on_tile=on_tile)
            got = np.array(fb.rgba)
        assert killed, "no worker was busy after the first tile: nothing was killed"
    assert report.tiles == 24
    assert same_bits(got, want)


def test_coray_dask_command(scene_path, tmp_path):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(Path(cd.__file__).parents[2])] + [env.get("PYTHONPATH", "")])
    run = subprocess.run(
        [sys.executable, "-m", "coray.distributed", "render", str(scene_path), "--local", "2", "--width", "128",
         "--height", "64", "--tile", "64", "-o", str(tmp_path / "cli.exr"), "--png", str(tmp_path / "cli.png"),
         "--no-progress"], env=env, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "128x64 in 2 tiles of 64 on 2 workers" in run.stderr
    with coray.load_scene(scene_path) as loaded:
        fb, _ = loaded.render(width=128, height=64)
        fb.write_png(tmp_path / "local.png", loaded.tonemap)
    assert (tmp_path / "cli.png").read_bytes() == (tmp_path / "local.png").read_bytes()
    bad = subprocess.run([sys.executable, "-m", "coray.distributed", "render", str(tmp_path / "none.json"),
                          "--local", "1", "-o", str(tmp_path / "x.exr")], env=env, capture_output=True,
                         text=True, timeout=300)
    assert bad.returncode == 1 and "none.json: no such scene file" in bad.stderr


def test_scene_source_ships_the_files_a_scene_names(tmp_path):
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    (tmp_path / "extra").mkdir()
    (tmp_path / "extra" / "notes.txt").write_text("x")
    data = {"meshes": [{"name": "t", "file": "meshes/tri.obj"}, {"name": "gone", "file": "gone.obj",
                                                                "optional": True}]}
    path = write_scene(tmp_path, data)
    source = cd.SceneSource.from_file(path, assets=["extra"])
    assert sorted(source.files) == ["extra/notes.txt", "meshes/tri.obj", "scene.json"]
    assert source.nbytes == sum(len(v) for v in source.files.values())
    assert source.digest == cd.SceneSource.from_file(path, assets=["extra"]).digest
    with pytest.raises(coray.InvalidArgument, match="outside the scene's folder"):
        cd.SceneSource.from_bytes(b"{}", assets={"../x.obj": b""})
    shared = cd.SceneSource.shared_path(path)
    assert shared.files == {} and shared.path == str(path) and shared.main_bytes() == path.read_bytes()


def test_cost_model_tiles():
    # Overhead dominating: one tile for one worker, one tile a worker for four (a
    # single wave); free tasks: many tiles, down to the grid.
    heavy = CostModel(seconds_per_pixel=1e-7, task_overhead=10.0)
    assert heavy.choose_tile(1024, 1024, 1) == 1024
    assert heavy.choose_tile(1024, 1024, 4) == 512
    free = CostModel(seconds_per_pixel=1e-6, task_overhead=0.0)
    assert free.makespan(1024, 1024, 64, 16) <= free.makespan(1024, 1024, 256, 16)
    model = CostModel(seconds_per_pixel=2e-6, task_overhead=0.02)
    for workers in (1, 2, 10, 100):
        tile = model.choose_tile(4096, 4096, workers)
        assert tile % 64 == 0
        best = model.makespan(4096, 4096, tile, workers)
        assert all(best <= model.makespan(4096, 4096, s, workers) * (1 + 1e-9) for s in range(64, 4097, 64))
    # More workers never make the projection slower, and speedup stays below the worker count.
    seconds = [model.projection(4096, 4096, w)["seconds"] for w in (1, 2, 10, 100)]
    assert seconds == sorted(seconds, reverse=True)
    p = model.projection(4096, 4096, 100)
    assert 1 < p["speedup"] <= 100 and p["tiles"] == math.ceil(4096 / p["tile"]) ** 2


def test_frame_descriptions_load_from_json(tmp_path):
    path = tmp_path / "frames.json"
    path.write_text(json.dumps({"defaults": {"render": {"spp": 4}},
                                "frames": [{"render": {"width": 10}}, {"camera": {"fov": 30}}]}))
    frames = cd.load_frames(path)
    assert frames == [{"render": {"spp": 4, "width": 10}}, {"render": {"spp": 4}, "camera": {"fov": 30}}]
    assert cd.load_frames('[{"output": "a.png"}]') == [{"output": "a.png"}]
    with pytest.raises(coray.ParseError):
        cd.load_frames("[{]")
    with pytest.raises(coray.InvalidArgument, match="frame 0 is int"):
        cd.load_frames([3])


def test_a_second_client_in_the_process(client, scene_path):
    # distributed.as_completed defaults to the last client made; a ClusterScene waits on
    # its own client's loop, so a newer client elsewhere in the process changes nothing.
    with Client(client.scheduler.address) as other:
        assert distributed.default_client() is other
        with cd.ClusterScene(client, scene_path) as scene:
            fb, _ = scene.render_tiled(tile=64)
            lux = scene.illuminance([[0, 0.01, 0]], [[0, 1, 0]])
        with cd.ClusterScene(other, scene_path) as scene:
            fb_other, _ = scene.render_tiled(tile=64)
    assert same_bits(np.array(fb.rgba), np.array(fb_other.rgba))
    assert lux.shape == (1,) and lux[0] > 0
