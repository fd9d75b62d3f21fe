"""The glfw viewer in a real window under Xvfb: its picture is the headless render's."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pygl_lighting.gl import Renderer
from pygl_lighting.scene_file import load_scene

ROOT = Path(__file__).resolve().parent.parent
pytestmark = pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb missing: scripts/setup.sh installs xvfb")


@pytest.fixture(scope="module")
def display():
    """A private X server; Xvfb picks a free display number and writes it to our pipe."""
    read_end, write_end = os.pipe()
    server = subprocess.Popen(["Xvfb", "-displayfd", str(write_end), "-screen", "0", "1024x768x24", "-nolisten", "tcp"],
                              pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_end)
    with os.fdopen(read_end) as pipe:
        number = pipe.readline().strip()
    assert number, "Xvfb did not start"
    yield f":{number}"
    server.terminate()
    server.wait(timeout=10)


def test_viewer_window_shows_the_same_picture_as_a_headless_render(display, tmp_path, ctx):
    shot = tmp_path / "viewer.png"
    env = {**os.environ, "DISPLAY": display}
    env.pop("PGL_BACKEND", None)
    result = subprocess.run([sys.executable, str(ROOT / "demos" / "viewer.py"), "--size", "160x120", "--frames", "3",
                             "--screenshot", str(shot)], env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    window = np.asarray(Image.open(shot)).astype(int)
    headless = Renderer(ctx).render(load_scene(), (160, 120), "f1").color[..., :3].astype(int)
    assert window.shape == headless.shape
    assert np.abs(window - headless).max() <= 1


def test_viewer_reports_a_bad_scene(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "pygl_lighting/scene", "version": 1, "objects": []}')
    result = subprocess.run([sys.executable, str(ROOT / "demos" / "viewer.py"), str(bad)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert "objects: must be a non-empty array of objects" in result.stderr and "Traceback" not in result.stderr
