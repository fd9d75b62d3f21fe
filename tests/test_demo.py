"""The glfw viewer in a real window under Xvfb: its picture is the headless render's."""

from __future__ import annotations

import json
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


def _mirrored_map_scene(folder: Path) -> Path:
    """A plane whose texture coordinates run from -1.25 to 2.25 under a mirrored, bordered map:
    wrap modes that only glTexParameteri sets, which must work in a window's context too."""
    from . import assets

    assets.wide_uv_plane_obj(folder / "plane.obj")
    assets.noise_image(folder / "noise.png", 5, 4)
    scene = {"format": "pygl_lighting/scene", "version": 1,
             "camera": {"eye": [0, 2.5, 1.5], "target": [0, 0, 0], "near": 0.5, "far": 10},
             "lights": [{"type": "directional", "to_light": [0.2, 1, 0.4]}],
             "objects": [{"name": "plane", "mesh": {"file": "plane.obj"},
                          "material": {"diffuse": {"source": "texture", "map": "noise.png", "filter": "nearest",
                                                   "wrap": ["mirror", "border"], "border_color": [1, 0.5, 0]}}}]}
    path = folder / "scene.json"
    path.write_text(json.dumps(scene))
    return path


@pytest.mark.parametrize("scene_file", [None, "mirrored map"], ids=["default scene", "mirrored and bordered map"])
def test_viewer_window_shows_the_same_picture_as_a_headless_render(display, tmp_path, ctx, scene_file):
    if scene_file is not None:
        scene_file = _mirrored_map_scene(tmp_path)
    shot = tmp_path / "viewer.png"
    env = {**os.environ, "DISPLAY": display}
    env.pop("PGL_BACKEND", None)
    scene_args = [] if scene_file is None else [str(scene_file)]
    result = subprocess.run([sys.executable, str(ROOT / "demos" / "viewer.py"), *scene_args, "--size", "160x120",
                             "--frames", "3", "--screenshot", str(shot)], env=env, capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    window = np.asarray(Image.open(shot)).astype(int)
    headless = Renderer(ctx).render(load_scene(scene_file), (160, 120), "f1").color[..., :3].astype(int)
    assert window.shape == headless.shape
    assert np.abs(window - headless).max() <= 1


def test_viewer_reports_a_bad_scene(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "pygl_lighting/scene", "version": 1, "objects": []}')
    result = subprocess.run([sys.executable, str(ROOT / "demos" / "viewer.py"), str(bad)],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert "objects: must be a non-empty array of objects" in result.stderr and "Traceback" not in result.stderr
