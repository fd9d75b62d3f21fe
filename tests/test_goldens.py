"""Goldens of the pictures people look at: the default scene and every example, at a small size.
They catch any visible change; the oracle tests say whether the change is right."""

from __future__ import annotations

from pathlib import Path

import pytest

from pygl_lighting.scene_file import load_scene

from .test_examples import EXAMPLES

GOLDENS = Path(__file__).resolve().parent / "goldens"
SIZE = (160, 100)
SCENES = {"default_scene": None} | {f"example_{path.stem}": path for path in EXAMPLES}


@pytest.mark.parametrize("name", SCENES)
def test_render_matches_its_golden(renderer, pgl_golden, name):
    scene = load_scene(SCENES[name])
    image = renderer.render(scene, SIZE, "f1").color
    pgl_golden.check(name, image, directory=GOLDENS, scene=scene, renderer=renderer, size=SIZE)
