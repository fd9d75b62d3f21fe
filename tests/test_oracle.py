"""The oracle's two steps: ``interpolate`` in batches, ``shade`` of each batch, and the float32
allowance computed from re-shaded samples against its definition re-run the slow way."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest

from pygl_lighting import oracle
from pygl_lighting.model import Material, Scene
from pygl_lighting.oracle import float32_allowance, interpolate, reference_image, shade
from pygl_lighting.scene_file import load_scene

from . import assets
from .test_gpu_vs_oracle import CASES
from .test_material_sources import CASES as SOURCE_CASES

SIZE = (96, 72)
SCENES = {  # several objects, spotlights with exponents, two-sided lighting, textures and maps
    "default scene": lambda f: load_scene(),
    "spotlights": lambda f: CASES["spotlights"](),
    "inside of a cut-open sphere, two-sided": lambda f: CASES["inside of a cut-open sphere, two-sided"](),
    "plane from below, two-sided": lambda f: CASES["plane from below, two-sided"](),
    "everything at once": lambda f: SOURCE_CASES["everything at once"](f),
    "two-sided, separate specular, modulated": lambda f: SOURCE_CASES["two-sided, separate specular, modulated"](f),
}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return assets.source_case_files(tmp_path_factory.mktemp("sources"))


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
@pytest.mark.parametrize("name", SCENES)
def test_any_batch_of_pixels_shades_as_in_the_whole_image(renderer, files, monkeypatch, name, shading):
    """Small batches of scattered pixels, covered or not, give each pixel its colour in the whole
    image: what the allowance relies on when it interpolates only the suspects."""
    scene = replace(SCENES[name](files), shading=shading)
    ids = renderer.render(scene, SIZE, "f4", ids=True).ids
    whole = reference_image(scene, ids).reshape(-1, 4)
    some = np.random.default_rng(7).permutation(SIZE[0] * SIZE[1])[: SIZE[0] * SIZE[1] // 3]
    monkeypatch.setattr(oracle, "_CHUNK", 97)
    seen = []
    for samples in interpolate(scene, ids, some):
        assert 0 < len(samples.pixels) <= 97
        assert (ids.reshape(-1, 2)[samples.pixels, 0] == samples.object + 1).all()
        np.testing.assert_allclose(shade(samples, scene), whole[samples.pixels], rtol=0.0, atol=1e-12)
        seen.append(samples.pixels)
    covered = some[ids.reshape(-1, 2)[some, 0] > 0]
    assert covered.size and sorted(np.concatenate(seen)) == sorted(covered)


def _allowance_by_rerunning(scene: Scene, ids: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """``float32_allowance`` as its docstring defines it, the whole pipeline re-run on the masked
    coverage for each variant."""
    masked = np.where(pixels[..., None], ids, 0)

    def spread(a: dict, b: dict, other: Scene = scene) -> np.ndarray:
        return np.abs(reference_image(scene, masked, **a) - reference_image(other, masked, **b)).max(axis=-1)

    h = oracle._GRADIENT_STEP
    height, width = ids.shape[:2]
    rows, cols = np.mgrid[0:height, 0:width]
    slope_x = spread({"sample_offset": (h, 0.0)}, {"sample_offset": (-h, 0.0)}) / (2.0 * h)
    slope_y = spread({"sample_offset": (0.0, h)}, {"sample_offset": (0.0, -h)}) / (2.0 * h)
    edges = {"gate_bias": oracle.GATE_EPSILON, "cone_bias": oracle.CONE_EPSILON, "texel_bias": oracle.TEXEL_EPSILON}
    gate = spread({k: -v for k, v in edges.items()} | {"absolute_weights": True}, edges | {"absolute_weights": True})

    def matte(m: Material | None) -> Material | None:
        return None if m is None else replace(m, specular=(0.0, 0.0, 0.0, 1.0))

    matte_scene = replace(scene, objects=tuple(
        replace(o, material=matte(o.material), back_material=matte(o.back_material)) for o in scene.objects))
    shininess = np.array([0.0] + [max(o.material.shininess, (o.back_material or o.material).shininess)
                                  for o in scene.objects])[masked[..., 0]]
    powered = spread({}, {}, matte_scene) * shininess
    for i, light in enumerate(scene.lights):
        if light.is_spot and light.spot_exponent > 0.0:
            without = replace(scene, lights=scene.lights[:i] + scene.lights[i + 1:])
            powered += spread({}, {}, without) * light.spot_exponent
    allowance = (oracle.SAMPLE_POSITION_EPSILON * (slope_x * (cols + 0.5) + slope_y * (height - rows - 0.5)) + gate
                 + powered * np.log(2.0) * oracle.POW_LOG2_EPSILON)
    return np.where(pixels, allowance, 0.0)


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
@pytest.mark.parametrize("name", SCENES)
def test_the_allowance_from_reshaded_samples_equals_rerunning_the_pipeline(renderer, files, name, shading):
    scene = replace(SCENES[name](files), shading=shading)
    ids = renderer.render(scene, SIZE, "f4", ids=True).ids
    pixels = np.random.default_rng(3).random(SIZE[::-1]) < 0.5  # covered pixels and background
    allowance = float32_allowance(scene, ids, pixels)
    assert (allowance[pixels & (ids[..., 0] > 0)] > 0).any() and (allowance[~pixels] == 0).all()
    np.testing.assert_allclose(allowance, _allowance_by_rerunning(scene, ids, pixels), rtol=1e-9, atol=1e-15)


def test_the_oracle_imports_no_opengl_and_no_host_code():
    code = ("import sys, pygl_lighting.oracle; print(sorted(m for m in sys.modules if m.startswith("
            "('moderngl', 'pygl_lighting.gl', 'pygl_lighting.uniforms', 'pygl_lighting.variant'))))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[]"
