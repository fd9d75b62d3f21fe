"""The lab (demos/lab.py) in a real window under Xvfb, driven by real input events (xdotool): each
scripted change gives the image the oracle computes for the changed scene. The tests wait on what
the lab prints after each event (a screenshot's path, a reload), never on a timer."""

from __future__ import annotations

import json
import os
import queue
import shutil
import subprocess
import sys
import threading
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pygl_lighting.gl import Renderer
from pygl_lighting.lab import edits
from pygl_lighting.lab.gizmos import drag_changes, gizmos, pick
from pygl_lighting.model import ErrorBudget, Scene
from pygl_lighting.oracle import reference_image
from pygl_lighting.scene_file import default_scene_path, load_scene
from pygl_lighting.tradeoff.budget import budget_scene, choose_for
from pygl_lighting.verdict import to_rgba8

ROOT = Path(__file__).resolve().parent.parent
LAB = ROOT / "demos" / "lab.py"
TIMEOUT_S = 120  # for one reply of the lab; llvmpipe on a loaded 2-core machine can be slow
needs_display = pytest.mark.skipif(shutil.which("Xvfb") is None, reason="Xvfb missing: scripts/setup.sh installs xvfb")
needs_xdotool = pytest.mark.skipif(shutil.which("xdotool") is None,
                                   reason="xdotool missing: scripts/setup.sh installs xdotool")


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


class LabWindow:
    """demos/lab.py on ``display``, its stdout read line by line, and xdotool to type and click."""

    def __init__(self, display: str, args: list[str], cwd: Path) -> None:
        self.env = {**os.environ, "DISPLAY": display}
        self.env.pop("PGL_BACKEND", None)
        self.stderr = cwd / "lab.stderr"
        self.process = subprocess.Popen([sys.executable, str(LAB), *args], cwd=cwd, env=self.env, text=True,
                                        stdout=subprocess.PIPE, stderr=self.stderr.open("w"))
        self.lines: queue.Queue[str] = queue.Queue()
        threading.Thread(target=self._read, daemon=True).start()
        self.window = self.expect("lab: ready, X window ").rsplit(" ", 1)[1]
        self.xdotool("windowfocus", "--sync", self.window)

    def _read(self) -> None:
        for line in self.process.stdout:
            self.lines.put(line.rstrip("\n"))
        self.lines.put("")  # end of output

    def expect(self, prefix: str) -> str:
        """The next line the lab prints that starts with ``prefix`` (earlier lines are skipped)."""
        while True:
            try:
                line = self.lines.get(timeout=TIMEOUT_S)
            except queue.Empty:
                raise AssertionError(f"the lab printed no {prefix!r} line; stderr: {self.stderr.read_text()}") from None
            if not line and self.process.poll() is not None:
                raise AssertionError(f"the lab ended before {prefix!r}; stderr: {self.stderr.read_text()}")
            if line.startswith(prefix):
                return line

    def xdotool(self, *args: str) -> None:
        subprocess.run(["xdotool", *args], env=self.env, check=True, timeout=30)

    def keys(self, *names: str) -> None:
        self.xdotool("key", *names)

    def screenshot(self) -> np.ndarray:
        """What the lab renders (S: the scene without panel or gizmos), RGBA8."""
        self.keys("s")
        path = Path(self.expect("wrote ").split(" ", 1)[1])
        return np.asarray(Image.open(path))

    def window_screenshot(self) -> np.ndarray:
        """The whole window (Shift+S: panel, gizmos and overlay included), RGB8."""
        self.keys("shift+s")
        path = Path(self.expect("wrote ").split(" ", 1)[1])
        return np.asarray(Image.open(path))

    def drag(self, start: tuple[int, int], end: tuple[int, int]) -> None:
        self.xdotool("mousemove", "--window", self.window, *map(str, start), "mousedown", "1",
                     "mousemove", "--window", self.window, *map(str, end), "mouseup", "1")

    def close(self) -> int:
        self.keys("Escape")
        return self.process.wait(timeout=TIMEOUT_S)


def assert_as_the_oracle_says(renderer: Renderer, shot: np.ndarray, scene: Scene) -> None:
    """``shot`` is the oracle's image of ``scene`` (coverage from a headless render), rounded to
    8 bits, within 1 LSB."""
    height, width = shot.shape[:2]
    ids = renderer.render(scene, (width, height), ids=True).ids
    expected = to_rgba8(reference_image(scene, ids)).astype(int)
    assert np.abs(shot.astype(int) - expected).max() <= 1


def _lights_without(scene: Scene, term: str) -> Scene:
    return replace(scene, lights=tuple(replace(l, **{term: (0.0, 0.0, 0.0, 1.0)}) for l in scene.lights))


@needs_display
@needs_xdotool
def test_scripted_input_changes_the_image_as_the_oracle_says(display, tmp_path, renderer):
    """Toggle a term, change the shininess, drag a light, resize, check, save, reload: after each,
    the window's image is the oracle's for the scene the change should give."""
    scene_file = tmp_path / "scene.json"
    data = json.loads(default_scene_path().read_text())
    data["lights"][1]["position"] = [1.0, 1.8, 1.5]  # its gizmo well inside the window
    scene_file.write_text(json.dumps(data))
    scene = load_scene(scene_file)
    size = (240, 160)
    lab = LabWindow(display, [str(scene_file), "--size", "x".join(map(str, size)), "--no-panel",
                              "--save", str(tmp_path / "saved.json")], tmp_path)

    first = lab.screenshot()
    assert_as_the_oracle_says(renderer, first, scene)

    lab.keys("3")  # diffuse off
    no_diffuse = lab.screenshot()
    assert_as_the_oracle_says(renderer, no_diffuse, _lights_without(scene, "diffuse"))
    assert not np.array_equal(no_diffuse, first)
    lab.keys("3", "bracketright", "bracketright")  # diffuse on; the floor's shininess 8 -> 12.5
    scene = replace(scene, objects=(replace(scene.objects[0], material=replace(scene.objects[0].material,
                                                                               shininess=12.5)),) + scene.objects[1:])
    shinier = lab.screenshot()
    assert_as_the_oracle_says(renderer, shinier, scene)
    assert not np.array_equal(shinier, first)

    handle = next(h for g in gizmos(scene, size) for h in g.handles if h.part == "position")
    press = (round(handle.at[0]), round(handle.at[1]))
    release = (press[0] - 40, press[1] + 25)
    assert pick(gizmos(scene, size), press) == handle
    lab.drag(press, release)
    scene = edits.edit_light(scene, handle.light, **drag_changes(scene, size, handle, press, release))
    moved = lab.screenshot()
    assert_as_the_oracle_says(renderer, moved, scene)
    assert not np.array_equal(moved, shinier)

    lab.xdotool("windowsize", "--sync", lab.window, "200", "120")
    resized = lab.screenshot()
    assert resized.shape[:2] == (120, 200)
    assert_as_the_oracle_says(renderer, resized, scene)

    lab.keys("c")
    assert lab.expect("check: max").endswith("passed")

    lab.keys("ctrl+s")
    assert lab.expect("saved ") == f"saved {tmp_path / 'saved.json'}"
    assert load_scene(tmp_path / "saved.json") == scene

    data["objects"][1]["material"]["diffuse"] = [0.1, 0.8, 0.2]
    _replace_file(scene_file, json.dumps(data))
    lab.expect("reloaded ")
    reloaded = lab.screenshot()
    assert_as_the_oracle_says(renderer, reloaded, load_scene(scene_file))

    _replace_file(scene_file, "{ not json")
    assert "invalid JSON" in lab.expect("lab: error: ")
    assert np.array_equal(lab.screenshot(), reloaded)  # the last good scene stays
    assert lab.close() == 0


@needs_display
@needs_xdotool
def test_the_scene_is_drawn_beside_the_docked_panel(display, tmp_path, renderer):
    """With the panel shown, the scene is drawn left of it at that size, as the oracle says, and
    the window shows it there uncovered; H hides the panel, saying so, and the scene takes the
    whole window."""
    scene = load_scene(default_scene_path())
    lab = LabWindow(display, ["--size", "640x200", "--no-gizmos", "--ui-scale", "1"], tmp_path)
    docked = lab.screenshot()
    assert docked.shape[:2] == (200, 280)  # the panel is 360 wide at a UI scale of 1
    assert_as_the_oracle_says(renderer, docked, scene)
    assert np.array_equal(lab.window_screenshot()[:, :280], docked[..., :3])

    lab.keys("h")
    assert lab.expect("panel: ") == "panel: hidden, the scene 640x200 pixels"
    assert lab.screenshot().shape[:2] == (200, 640)
    assert lab.close() == 0


@needs_display
@needs_xdotool
def test_the_ui_scale_scales_the_panel(display, tmp_path):
    lab = LabWindow(display, ["--size", "960x120", "--no-gizmos", "--ui-scale", "2"], tmp_path)
    assert lab.screenshot().shape[:2] == (120, 240)  # a panel 2 x 360 wide
    assert lab.close() == 0


@needs_display
@needs_xdotool
def test_each_key_prints_what_it_changed(display, tmp_path, monkeypatch, renderer):
    """As docs/lab.md says: H, Space, the arrows, zoom and U print a line each; after U the frame
    is drawn as the budget chose, as the oracle says."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))  # the budget's measurement
    lab = LabWindow(display, ["--size", "240x120", "--no-gizmos", "--no-panel"], tmp_path)
    def press(key: str, line: str) -> None:
        lab.keys(key)
        assert lab.expect(line.split(":")[0] + ":").startswith(line), key

    for key, line in [("h", "panel: shown, the scene "), ("h", "panel: hidden, the scene 240x120 pixels"),
                      ("Left", "camera: eye ("), ("minus", "camera: "), ("u", "budget: 1lsb at 240x120 (measured now)")]:
        press(key, line)
    scene = load_scene(default_scene_path())
    scene = replace(scene, camera=edits.zoom(edits.orbit(scene.camera, -0.05, 0.0), 1 / 0.9))
    choice, _ = choose_for(renderer, scene, (240, 120), ErrorBudget("lsb", 1.0))
    assert_as_the_oracle_says(renderer, lab.screenshot(), budget_scene(scene, choice))
    press("space", "spin: on")
    press("space", "spin: off")
    assert lab.close() == 0


def _replace_file(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` as an editor does: a new file renamed over the old one."""
    new = path.with_suffix(".new")
    new.write_text(text)
    os.replace(new, path)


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


@needs_display
@pytest.mark.parametrize("scene_file", [None, "mirrored map"], ids=["default scene", "mirrored and bordered map"])
def test_the_window_shows_the_same_picture_as_a_headless_render(display, tmp_path, ctx, scene_file):
    if scene_file is not None:
        scene_file = _mirrored_map_scene(tmp_path)
    shot = tmp_path / "lab.png"
    env = {**os.environ, "DISPLAY": display}
    env.pop("PGL_BACKEND", None)
    scene_args = [] if scene_file is None else [str(scene_file)]
    result = subprocess.run([sys.executable, str(LAB), *scene_args, "--size", "160x120", "--no-panel", "--no-gizmos",
                             "--frames", "3", "--screenshot", str(shot)], env=env, capture_output=True, text=True,
                            timeout=TIMEOUT_S, cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    window = np.asarray(Image.open(shot)).astype(int)
    headless = Renderer(ctx).render(load_scene(scene_file), (160, 120), "f1").color[..., :3].astype(int)
    assert window.shape == headless.shape
    assert np.abs(window - headless).max() <= 1
    assert sorted(p.name for p in tmp_path.iterdir() if p.suffix not in (".obj", ".png", ".json")) == []


@pytest.mark.parametrize(("args", "message"), [
    (["bad.json"], "bad.json: objects: must be a non-empty array of objects"),
    (["--screenshot", "x.png"], "error: --screenshot needs --frames"),
    (["--frames", "0"], "error: argument --frames: must be >= 1, not '0'"),
    (["--frames", "two"], "error: argument --frames: expected a whole number, not 'two'"),
    (["--size", "10"], "error: argument --size: expected WIDTHxHEIGHT"),
])
def test_bad_arguments_are_one_line_errors(tmp_path, args, message):
    (tmp_path / "bad.json").write_text('{"format": "pygl_lighting/scene", "version": 1, "objects": []}')
    env = {**os.environ}
    env.pop("DISPLAY", None)  # the arguments are checked before any window opens
    result = subprocess.run([sys.executable, str(LAB), *args], capture_output=True, text=True, timeout=60,
                            cwd=tmp_path, env=env)
    assert result.returncode == 2
    assert message in result.stderr.splitlines()[-1] and "Traceback" not in result.stderr
