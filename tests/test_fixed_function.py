"""The gl21 profile against OpenGL's own fixed-function pipeline (Mesa, compatibility profile):
per-vertex lighting must match glLight/glMaterial/glLightModel within 1 LSB at 8 bits."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from pygl_lighting.scene_file import load_scene

from . import assets

ROOT = Path(__file__).resolve().parent.parent
SIZE = (160, 100)


def _scene(**changes) -> dict:
    scene = {
        "format": "pygl_lighting/scene", "version": 1, "profile": "gl21",
        "camera": {"eye": [0.5, 1.5, 4.0], "target": [0, 0, 0], "near": 0.5, "far": 20},
        "global_ambient": [0.1, 0.1, 0.12],
        "lights": [
            {"type": "directional", "to_light": [-0.4, 1.0, 0.5], "ambient": [0.05, 0.05, 0.05]},
            {"type": "positional", "position": [1.5, 1.0, 2.0], "attenuation": [0.5, 0.2, 0.1],
             "diffuse": [0.6, 0.5, 0.9], "specular": [0.8, 0.8, 0.8]},
        ],
        "objects": [
            {"name": "ball", "mesh": {"primitive": "sphere", "segments": 48, "rings": 24},
             "material": {"emission": [0.02, 0, 0], "ambient": [0.3, 0.2, 0.1], "diffuse": [0.7, 0.4, 0.2],
                          "specular": [0.9, 0.9, 0.9], "shininess": 40}},
            {"name": "floor", "mesh": {"primitive": "plane", "size": 5, "divisions": 16},
             "transform": {"translate": [0, -1, 0]},
             "material": {"diffuse": [0.6, 0.6, 0.6], "specular": [0.3, 0.3, 0.3], "shininess": 8}},
        ],
    }
    scene.update(changes)
    return scene


SCENES = {
    "directional and point lights": _scene(),
    "local viewer": _scene(local_viewer=True),
    "spotlights": None,  # examples/gl21_spotlights.json
    "two-sided open surfaces, texture alpha": None,  # examples/gl21_two_sided.json
    "two-sided, seen from below": _scene(
        two_sided=True, camera={"eye": [0.3, -3.0, 2.0], "target": [0, -1, 0], "near": 0.5, "far": 20},
        lights=[{"type": "positional", "position": [0.5, -2.0, 1.0], "attenuation": [1, 0, 0.05],
                 "spot_direction": [0, 1, -0.3], "spot_cutoff_deg": 50, "spot_exponent": 3}],
        objects=[{"name": "sheet", "mesh": {"primitive": "plane", "size": 4, "divisions": 12},
                  "transform": {"translate": [0, -1, 0], "rotate_deg": [15, 0, 10]},
                  "material": {"diffuse": [0.8, 0.2, 0.2]},
                  "back_material": {"ambient": [0.1, 0.3, 0.1], "diffuse": [0.2, 0.8, 0.3],
                                    "specular": [0.5, 0.5, 0.5], "shininess": 20}}]),
}


def _textured(separate_specular: bool, filter: str, wrap: str) -> dict:
    """The coloured ball (GL_COLOR_MATERIAL on ambient and diffuse) and the wide-UV floor, both
    modulated by a texture; the files are written next to the scene."""
    scene = _scene(separate_specular=separate_specular)
    ball, floor = scene["objects"]
    ball["mesh"] = {"file": "ball.ply"}
    ball["material"] = {"ambient": {"source": "vertex"}, "diffuse": {"source": "vertex"},
                        "specular": [0.9, 0.9, 0.9], "shininess": 40}
    ball["texture"] = {"map": "checker.png", "filter": filter}
    floor["mesh"] = {"file": "floor.obj"}
    floor["transform"] = {"translate": [0, -1, 0], "scale": [2.5, 1, 2.5]}
    floor["texture"] = {"map": "noise.png", "filter": filter, "wrap": wrap}
    if wrap == "border":
        floor["texture"]["border_color"] = [0.9, 0.7, 0.2, 0.6]
    return scene


SCENES |= {
    "vertex colour on emission": _scene(objects=[{
        "name": "ball", "mesh": {"file": "ball.ply"},
        "material": {"emission": {"source": "vertex"}, "diffuse": [0.3, 0.3, 0.3], "specular": [0.5, 0.5, 0.5],
                     "shininess": 10}}, _scene()["objects"][1]]),
    "texture, single colour, bilinear mirror": _textured(False, "bilinear", "mirror"),
    "texture, separate specular, nearest clamp": _textured(True, "nearest", "clamp"),
    "texture, separate specular, bilinear repeat": _textured(True, "bilinear", "repeat"),
    "texture, single colour, bilinear border": _textured(False, "bilinear", "border"),
}


EXAMPLE_FILES = {"spotlights": "gl21_spotlights.json", "two-sided open surfaces, texture alpha": "gl21_two_sided.json"}


def _scene_file(folder: Path, name: str) -> Path:
    if SCENES[name] is None:
        return ROOT / "examples" / EXAMPLE_FILES[name]
    assets.coloured_sphere_ply(folder / "ball.ply", rings=24, segments=48)
    assets.wide_uv_plane_obj(folder / "floor.obj", divisions=8)
    assets.checker_image(folder / "checker.png", 4, 4, (250, 250, 250), (90, 160, 240))
    assets.noise_image(folder / "noise.png", 9, 7)
    path = folder / "scene.json"
    path.write_text(json.dumps(SCENES[name]))
    return path


def _fixed_function(path: Path, backend: str) -> np.ndarray:
    """Fixed-function OpenGL's image of the scene file, on a compatibility context of ``backend``."""
    out = path.parent / f"fixed_{backend}.npy"
    subprocess.run([sys.executable, "-m", "pygl_lighting.gl.fixed_function", str(path), f"{SIZE[0]}x{SIZE[1]}",
                    str(out), backend], check=True, timeout=120,
                   env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"})
    return np.load(out)


@pytest.mark.parametrize("name", SCENES)
def test_gl21_per_vertex_matches_fixed_function_opengl(renderer, tmp_path, name):
    """On an EGL compatibility context, the path ours takes."""
    path = _scene_file(tmp_path, name)
    fixed = _fixed_function(path, "egl").astype(np.int16)
    scene = load_scene(path)
    assert scene.shading == "vertex" and scene.attenuation == "unclamped"
    ours = renderer.render(scene, SIZE, "f1").color.astype(np.int16)
    lit = (fixed[..., :3] != np.round(np.array(scene.background[:3]) * 255)).any(axis=-1)
    assert lit.mean() > 0.2, "the scene should cover much of the image"
    assert np.abs(ours - fixed).max() <= 1


@pytest.mark.parametrize("name", ["two-sided, seen from below", "texture, separate specular, bilinear repeat"])
def test_fixed_function_opengl_draws_the_same_image_on_osmesa(tmp_path, name):
    path = _scene_file(tmp_path, name)
    assert np.array_equal(_fixed_function(path, "osmesa"), _fixed_function(path, "egl"))


@pytest.mark.parametrize("backend", ["egl", "osmesa"])
def test_the_fixed_function_context_is_a_compatibility_profile(backend):
    script = ("from pygl_lighting.gl.fixed_function import FixedFunctionRenderer; "
              f"print(FixedFunctionRenderer({backend!r}).info)")
    info = subprocess.run([sys.executable, "-c", script], check=True, timeout=60, capture_output=True, text=True,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}).stdout
    assert "Compatibility Profile" in info and info.strip().endswith(f"via {backend}"), info
