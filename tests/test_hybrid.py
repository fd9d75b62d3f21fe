"""Hybrid shading: the Gouraud terms per vertex, the specular term per fragment. Its GPU render
against its own oracle is in test_gpu_vs_oracle and test_material_sources (every case, each
shading); here: a dropped specular is caught, and the hybrid is nearer the per-fragment ideal
than per-vertex shading where a highlight is tight and the mesh coarse."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from pygl_lighting.gl import Renderer
from pygl_lighting.gl import programs as programs_module
from pygl_lighting.model import PrimitiveMesh, TextureMap
from pygl_lighting.oracle import reference_image
from pygl_lighting.shaders import SHADER_PAIRS, read_shader
from pygl_lighting.verify import check_scene

from . import assets
from .scenes import sphere_scene, with_material

SIZE = (96, 72)
_FRAGMENT = SHADER_PAIRS["hybrid"][1]


def coarse_tight_highlight(shading: str):
    """A sphere of 16 x 32 quads with a shininess-200 highlight: where per-vertex shading errs most."""
    scene = with_material(sphere_scene(), shininess=200.0)
    sphere = replace(scene.objects[0], mesh=PrimitiveMesh("sphere", (("rings", 16.0), ("segments", 32.0))))
    return replace(scene, shading=shading, objects=(sphere,))


@pytest.mark.parametrize(("label", "old", "new"), [
    ("single colour", "pgl_texture_environment(vec4(min(primary.rgb + specular, 1.0), primary.a), vec3(0.0), uv)",
     "pgl_texture_environment(primary, vec3(0.0), uv)"),
    ("separate specular", "o_color = pgl_texture_environment(primary, specular, uv);",
     "o_color = pgl_texture_environment(primary, vec3(0.0), uv);"),
])
def test_dropping_the_per_fragment_specular_fails_check(ctx, monkeypatch, tmp_path, label, old, new):
    """Either way the specular joins the Gouraud colour (one sum; or, separate, after a texture)."""
    assert old in read_shader(_FRAGMENT), "the mutation no longer applies"
    scene = coarse_tight_highlight("hybrid")
    if label == "separate specular":  # it differs from one sum only under a texture
        texture = TextureMap(assets.checker_image(tmp_path / "checker.png", 4, 2, (255, 200, 90), (120, 255, 180)))
        scene = replace(scene, separate_specular=True, objects=(replace(scene.objects[0], texture=texture),))
    with Renderer(ctx) as renderer:
        assert check_scene(renderer, scene, SIZE).report.passed
    monkeypatch.setattr(programs_module, "read_shader",
                        lambda file: read_shader(file).replace(old, new) if file == _FRAGMENT else read_shader(file))
    with Renderer(ctx) as renderer:
        report = check_scene(renderer, scene, SIZE).report
    assert not report.passed and report.max_abs_error > 0.1, report.format()


def test_hybrid_is_much_nearer_the_per_fragment_ideal_than_per_vertex(renderer):
    """On the coarse sphere the per-vertex render misses the highlight by most of the colour range;
    the hybrid keeps only the Gouraud terms' interpolation error (measured at 256 x 192 against the
    per-fragment oracle: max 0.59 per vertex, 0.048 hybrid; mean 0.0151 and 0.0045)."""
    ids = renderer.render(coarse_tight_highlight("fragment"), SIZE, "f4", ids=True).ids
    covered = ids[..., 0] > 0
    ideal = reference_image(coarse_tight_highlight("fragment"), ids)
    error = {}
    for shading in ("vertex", "hybrid"):
        frame = renderer.render(coarse_tight_highlight(shading), SIZE, "f4", ids=True)
        assert (frame.ids == ids).all()
        error[shading] = np.abs(frame.color - ideal)[covered].max(axis=-1)
    assert error["vertex"].max() > 0.3 and error["hybrid"].max() < 0.15 * error["vertex"].max()
    assert error["hybrid"].mean() < 0.5 * error["vertex"].mean()
