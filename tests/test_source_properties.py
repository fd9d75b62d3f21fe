"""Properties of the material sources (hypothesis, on the GPU): a source that is the same everywhere
gives the same image as the constant it stands for, and a white texture changes nothing."""

from __future__ import annotations

import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from pygl_lighting.float32 import gpu_float
from pygl_lighting.model import FileMesh, MaterialSources, TextureMap

from . import assets
from .scenes import sphere_scene
from .test_properties import PROPERTY_SETTINGS

SIZE = (48, 40)
TERMS = ("emission", "ambient", "diffuse", "specular")
byte = st.integers(0, 255)
rgba = st.tuples(byte, byte, byte, byte)
unit = st.floats(0.0, 1.0)
factor = st.tuples(unit, unit, unit, unit)


def _render(renderer, scene) -> np.ndarray:
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    assert (frame.ids[..., 0] > 0).mean() > 0.2
    return frame.color


def _equal_images(a: np.ndarray, b: np.ndarray) -> None:
    # Different variants compile to differently ordered float32 arithmetic, and factor x source is
    # rounded once more than the constant: measured up to 2.9e-6 apart (1 LSB at 8 bits is 3.9e-3).
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-5)


@PROPERTY_SETTINGS
@given(term=st.sampled_from(TERMS), texel=rgba, constant=factor, shading=st.sampled_from(["fragment", "vertex"]),
       filter=st.sampled_from(["nearest", "bilinear"]), wrap=st.sampled_from(["repeat", "clamp", "mirror"]))
def test_a_one_colour_map_is_its_colour_as_a_constant(renderer, term, texel, constant, shading, filter, wrap):
    folder = Path(tempfile.mkdtemp())
    path = assets.write_image(folder / "flat.png", np.full((3, 5, 4), texel, np.uint8))
    value = tuple(gpu_float(f * (c / 255.0)) for f, c in zip(constant, texel))
    scene = sphere_scene(shading=shading)
    obj = scene.objects[0]
    mapped = replace(obj, material=replace(obj.material, **{term: constant}),
                     sources=replace(MaterialSources(), **{term: TextureMap(path, filter, (wrap, wrap))}))
    constant_only = replace(obj, material=replace(obj.material, **{term: value}))
    _equal_images(_render(renderer, replace(scene, objects=(mapped,))),
                  _render(renderer, replace(scene, objects=(constant_only,))))


@PROPERTY_SETTINGS
@given(terms=st.sets(st.sampled_from(TERMS), min_size=1), color=rgba, gloss=st.floats(0.0, 1.0),
       shading=st.sampled_from(["fragment", "vertex"]))
def test_one_vertex_colour_everywhere_is_that_colour_as_a_constant(renderer, terms, color, gloss, shading):
    folder = Path(tempfile.mkdtemp())
    path = assets.coloured_sphere_ply(folder / "ball.ply", rings=16, segments=32, color=color, gloss=gloss)
    scene = sphere_scene(shading=shading)
    obj = replace(scene.objects[0], mesh=FileMesh(path))
    c = tuple(v / 255.0 for v in color)
    from_vertex = replace(obj, sources=replace(MaterialSources(), shininess="vertex",
                                               **{t: "vertex" for t in terms}))
    constants = replace(obj, material=replace(obj.material, shininess=gpu_float(obj.material.shininess * gloss), **{
        t: tuple(gpu_float(a * b) for a, b in zip(getattr(obj.material, t), c)) for t in terms}))
    _equal_images(_render(renderer, replace(scene, objects=(from_vertex,))),
                  _render(renderer, replace(scene, objects=(constants,))))


@PROPERTY_SETTINGS
@given(separate=st.booleans(), filter=st.sampled_from(["nearest", "bilinear"]))
def test_a_white_texture_changes_nothing_per_fragment(renderer, separate, filter):
    """Per fragment, primary x 1 + secondary is the one clamped sum (all terms are >= 0)."""
    folder = Path(tempfile.mkdtemp())
    path = assets.write_image(folder / "white.png", np.full((4, 4, 4), 255, np.uint8))
    scene = sphere_scene()
    textured = replace(scene, separate_specular=separate,
                       objects=(replace(scene.objects[0], texture=TextureMap(path, filter)),))
    _equal_images(_render(renderer, textured), _render(renderer, scene))
