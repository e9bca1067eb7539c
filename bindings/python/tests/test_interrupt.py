"""Ctrl-C during a render: SIGINT cancels coray_render within about one tile and
raises KeyboardInterrupt once it has returned, with or without a progress callback,
and nothing is printed as "Exception ignored" (no exception crosses into C)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

import coray

# A render of about 1e9 samples, tens of seconds on two cores uninterrupted: a SIGINT
# half a second after it starts must land in the middle of it.
CHILD = textwrap.dedent("""
    import signal, sys
    # As in an interactive Python, even where the test runner was started with SIGINT
    # ignored (a background job of a non-interactive shell).
    signal.signal(signal.SIGINT, signal.default_int_handler)
    import coray

    device = coray.Device(threads=2)
    plane = coray.Geometry(device)
    plane.set_vertices([[-10, -10, 0], [10, -10, 0], [10, 10, 0], [-10, 10, 0]])
    plane.set_indices([[0, 1, 2], [0, 2, 3]])
    plane.commit()
    scene = coray.Scene(device)
    scene.attach(coray.Instance(device, plane))
    scene.attach_light(coray.Light.omni(device, position=(0, 0, 5), intensity=100))
    scene.commit()
    camera = coray.Camera(device, position=(0, 0, 5), look_at=(0, 0, 0))
    framebuffer = coray.Framebuffer(device, 2048, 2048)   # 32 x 32 tiles
    settings = coray.RenderSettings(samples_per_pixel=256, background=1.0)
    fractions = []
    progress = fractions.append if sys.argv[1] == "callback" else None
    print("RENDERING", flush=True)
    try:
        coray.render(scene, camera, framebuffer, settings, progress)
    except KeyboardInterrupt:
        # Cancelled, not finished: the tiles not done are cleared (every finished
        # pixel is lit or background, so never all zero).
        cleared = bool((framebuffer.rgba == 0).all(axis=-1).any())
        last = fractions[-1] if fractions else None
        print(f"KEYBOARD_INTERRUPT cleared={cleared} last_fraction={last}", flush=True)
        sys.exit(0)
    print("RENDER_FINISHED", flush=True)
    sys.exit(3)
""")


def _environment() -> dict[str, str]:
    """The child imports the same coray as this test (installed or built in place)."""
    package_root = str(Path(coray.__file__).resolve().parents[1])
    env = dict(os.environ)
    env["PYTHONPATH"] = package_root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


@pytest.mark.skipif(not hasattr(signal, "SIGINT") or os.name != "posix", reason="POSIX signals")
@pytest.mark.parametrize("mode", ["no_callback", "callback"])
def test_sigint_cancels_the_render_and_raises_keyboard_interrupt(tmp_path, mode):
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    child = subprocess.Popen([sys.executable, str(script), mode], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=_environment(), cwd=tmp_path)
    try:
        assert child.stdout.readline().strip() == "RENDERING"
        time.sleep(0.5)  # coray_render is running by now, with the GIL released
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=120)  # generous; uninterrupted is far longer
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    assert "Exception ignored" not in err and "From cffi callback" not in err, err
    assert child.returncode == 0, (child.returncode, out, err)
    assert "KEYBOARD_INTERRUPT cleared=True" in out, (out, err)
    if mode == "callback":
        last = float(out.split("last_fraction=")[1].split()[0])
        assert 0.0 < last < 1.0, out
