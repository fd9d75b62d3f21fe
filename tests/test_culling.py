"""Back-face culling only where it cannot change the image: closed primitives wholly beyond the
near plane, with a transform that keeps the winding."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from pygl_lighting.culling import back_faces_hidden
from pygl_lighting.gl import renderer as renderer_module
from pygl_lighting.model import Camera, FileMesh, PrimitiveMesh, Scene, SceneObject, Transform
from pygl_lighting.scene_file import load_scene
from pygl_lighting.transforms import model_matrix, view_matrix

CAMERA = Camera(eye=(0.0, 0.0, 5.0), near=0.5)
SPHERE = PrimitiveMesh("sphere", (("radius", 1.0),))


def _hidden(mesh, transform=Transform(), camera=CAMERA) -> bool:
    obj = SceneObject("o", mesh, transform)
    return back_faces_hidden(obj, view_matrix(camera) @ model_matrix(obj.transform), camera.near)


def test_a_closed_primitive_in_front_of_the_eye_is_culled():
    assert _hidden(SPHERE)
    assert _hidden(PrimitiveMesh("torus"))
    assert _hidden(PrimitiveMesh("cube"), Transform(rotate_deg=(30.0, 20.0, 0.0), scale=(2.0, 0.5, 1.0)))


@pytest.mark.parametrize("mesh", [PrimitiveMesh("plane"), FileMesh(Path("any.obj"))], ids=["plane", "file"])
def test_an_open_or_unknown_mesh_is_not_culled(mesh):
    assert not _hidden(mesh)


def test_a_mirrored_object_is_not_culled():
    assert not _hidden(SPHERE, Transform(scale=(-1.0, 1.0, 1.0)))


@pytest.mark.parametrize("camera", [
    Camera(eye=(0.0, 0.0, 0.5)),  # the eye inside the sphere
    Camera(eye=(0.0, 0.0, 1.4), near=0.5),  # outside, but the near plane cuts the sphere open
], ids=["eye inside", "near plane cuts it"])
def test_a_mesh_the_eye_may_see_inside_is_not_culled(camera):
    assert not _hidden(SPHERE, camera=camera)


def test_the_default_scene_culls_its_sphere_and_torus_not_its_floor():
    scene = load_scene()
    view = view_matrix(scene.camera)
    culled = {o.name for o in scene.objects if back_faces_hidden(o, view @ model_matrix(o.transform), scene.camera.near)}
    assert culled == {"sphere", "torus"}


def _cut_sphere() -> Scene:
    """A sphere the near plane cuts open: its inside (back faces) shows through the cut."""
    return dataclasses.replace(load_scene(), camera=Camera(eye=(-1.1, 0.9, 1.2), target=(-1.1, 0.9, 0.0), near=0.5),
                               objects=tuple(o for o in load_scene().objects if o.name == "sphere"))


def _render(renderer, scene, monkeypatch, size=(160, 90), cull=None):
    """The frame as the renderer draws it, or with culling forced on (True) or off (False)."""
    if cull is not None:
        monkeypatch.setattr(renderer_module, "back_faces_hidden", lambda *args: cull)
    return renderer.render(scene, size, "f1", ids=True)


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
@pytest.mark.parametrize("scene", [load_scene, _cut_sphere], ids=["default scene", "cut sphere"])
@pytest.mark.parametrize("size", [(160, 90), (160, 100)])
def test_culling_changes_no_pixel_but_a_depth_tie(renderer, monkeypatch, scene, shading, size):
    """The default scene culls its closed sphere and torus (not its open floor); the cut sphere is
    not culled. The same object covers each pixel as without culling, and the same triangle but
    where a back face won a depth tie against a nearly edge-on front face at a silhouette (one
    pixel of the default scene at 160x100): elsewhere the colours are the same."""
    scene = dataclasses.replace(scene(), shading=shading)
    frame = _render(renderer, scene, monkeypatch, size)
    drawn = _render(renderer, scene, monkeypatch, size, cull=False)
    assert np.array_equal(frame.ids[..., 0], drawn.ids[..., 0])
    tie = frame.ids[..., 1] != drawn.ids[..., 1]
    assert tie.sum() <= 2
    assert np.array_equal(frame.color[~tie], drawn.color[~tie])


def test_culling_the_cut_sphere_would_change_it(renderer, monkeypatch):
    """The test above can fail: culling a sphere the near plane cuts open hides its inside."""
    scene = _cut_sphere()
    culled = _render(renderer, scene, monkeypatch, cull=True)
    drawn = _render(renderer, scene, monkeypatch, cull=False)
    assert (culled.ids[..., 0] == 0).sum() > (drawn.ids[..., 0] == 0).sum() + 100
