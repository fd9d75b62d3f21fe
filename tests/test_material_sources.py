"""Material sources per term (object, vertex, texture), the texture environment and separate
specular: GPU against the oracle, both shading frequencies."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from pygl_lighting.model import (
    Camera,
    FileMesh,
    Material,
    MaterialSources,
    PrimitiveMesh,
    SceneObject,
    TextureMap,
    Transform,
)
from pygl_lighting.oracle import reference_image
from pygl_lighting.verify import check_scene

from . import assets
from .scenes import LAMP, SUN, sphere_scene

SIZE = (96, 72)
WHITE = (1.0, 1.0, 1.0, 1.0)
FACTORS = Material(emission=(0.1, 0.05, 0.0, 1.0), ambient=(0.6, 0.5, 0.4, 1.0), diffuse=(0.9, 0.8, 1.0, 0.9),
                   specular=(0.8, 0.9, 1.0, 1.0), shininess=60.0)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return assets.source_case_files(tmp_path_factory.mktemp("sources"))


def _object(mesh, sources=MaterialSources(), material=FACTORS, texture=None, back=None, transform=Transform()):
    return SceneObject("thing", mesh, transform, material, back, sources, texture)


def _sphere(files, **kwargs):
    return sphere_scene(objects=(_object(FileMesh(files["sphere"]), **kwargs),))


def _plane(files, **kwargs):
    """The wide-UV plane, seen from above at an angle."""
    return sphere_scene(camera=Camera(eye=(0.4, 2.2, 1.6), target=(0.0, 0.0, 0.0), fov_y_deg=50.0, near=0.5, far=20.0),
                        lights=(SUN, replace(LAMP, vector=(0.5, 1.0, 0.5))),
                        objects=(_object(FileMesh(files["plane"]), **kwargs),))


def _map(files, name, filter="bilinear", wrap=("repeat", "repeat")):
    return TextureMap(files[name], filter, wrap)


CASES = {
    "every colour term from the vertex": lambda f: _sphere(f, sources=MaterialSources(*("vertex",) * 4)),
    "shininess from the vertex gloss": lambda f: _sphere(f, sources=MaterialSources(shininess="vertex")),
    "diffuse from the vertex, GL_COLOR_MATERIAL style": lambda f: _sphere(
        f, sources=MaterialSources(ambient="vertex", diffuse="vertex"), material=replace(FACTORS, ambient=WHITE,
                                                                                         diffuse=WHITE)),
    "diffuse map, bilinear": lambda f: _sphere(f, sources=MaterialSources(diffuse=_map(f, "noise"))),
    "diffuse map, nearest": lambda f: _sphere(f, sources=MaterialSources(diffuse=_map(f, "checker", "nearest"))),
    "emission, ambient and specular maps": lambda f: _sphere(f, sources=MaterialSources(
        emission=_map(f, "noise_rgb"), ambient=_map(f, "noise", "nearest"), specular=_map(f, "noise_rgb", "nearest"))),
    "gloss map": lambda f: _sphere(f, sources=MaterialSources(shininess=_map(f, "gloss"))),
    "repeat, nearest": lambda f: _plane(f, sources=MaterialSources(diffuse=_map(f, "noise", "nearest"))),
    "clamp, bilinear": lambda f: _plane(f, sources=MaterialSources(diffuse=_map(f, "noise", wrap=("clamp", "clamp")))),
    "mirror, bilinear": lambda f: _plane(f, sources=MaterialSources(diffuse=_map(f, "noise", wrap=("mirror", "mirror")))),
    "mirror and clamp, nearest": lambda f: _plane(f, sources=MaterialSources(
        diffuse=_map(f, "noise", "nearest", ("mirror", "clamp")))),
    "border, bilinear, modulating": lambda f: _plane(f, texture=TextureMap(
        f["noise"], "bilinear", ("border", "repeat"), (0.9, 0.6, 0.2, 0.5))),
    "modulating texture": lambda f: _sphere(f, texture=_map(f, "checker")),
    "modulating texture, separate specular": lambda f: replace(_sphere(f, texture=_map(f, "checker")),
                                                               separate_specular=True),
    "separate specular without a texture": lambda f: replace(_sphere(f), separate_specular=True),
    "everything at once": lambda f: replace(_sphere(f, sources=MaterialSources(
        emission="vertex", ambient=_map(f, "noise_rgb"), diffuse="vertex", specular=_map(f, "noise"),
        shininess=_map(f, "gloss", "nearest")), texture=_map(f, "checker", "nearest")), separate_specular=True),
    "two-sided with sources": lambda f: replace(_plane(
        f, sources=MaterialSources(diffuse=_map(f, "noise"), shininess="object"),
        back=Material(diffuse=(0.2, 0.9, 0.3, 1.0), specular=(0.5, 0.5, 0.5, 1.0), shininess=10.0),
        transform=Transform(rotate_deg=(160.0, 0.0, 10.0))), two_sided=True),
    "two-sided, separate specular, modulated": lambda f: replace(_plane(
        f, sources=MaterialSources(specular=_map(f, "noise_rgb")), texture=_map(f, "checker"),
        back=Material(diffuse=(0.2, 0.9, 0.3, 1.0), specular=(0.9, 0.2, 0.2, 1.0), shininess=6.0),
        transform=Transform(rotate_deg=(160.0, 0.0, 10.0))), two_sided=True, separate_specular=True),
    "specular sums over 1, separate, coarse": lambda f: replace(sphere_scene(
        lights=(replace(SUN, specular=(3.0, 3.0, 3.0, 1.0)), replace(LAMP, specular=(2.0, 2.0, 2.0, 1.0))),
        objects=(_object(PrimitiveMesh("sphere", (("rings", 6.0), ("segments", 10.0))),
                         material=replace(FACTORS, shininess=4.0), texture=_map(f, "checker")),)),
        separate_specular=True),
    "RGBA modulating map": lambda f: _sphere(f, texture=_map(f, "noise", "nearest")),
    "gloss map from an RGB image (red channel)": lambda f: _sphere(f, sources=MaterialSources(
        shininess=_map(f, "noise_rgb", "nearest"))),
    "primitive with a map": lambda f: sphere_scene(objects=(
        _object(PrimitiveMesh("torus"), MaterialSources(diffuse=_map(f, "checker"), specular=_map(f, "noise")),
                transform=Transform(rotate_deg=(50.0, 20.0, 0.0))),)),
}


@pytest.mark.parametrize("shading", ["fragment", "vertex", "hybrid"])
@pytest.mark.parametrize("name", CASES)
def test_sources_match_the_oracle(renderer, files, name, shading):
    scene = replace(CASES[name](files), shading=shading)
    report = check_scene(renderer, scene, SIZE).report
    assert report.covered_pixels > 0.05 * SIZE[0] * SIZE[1], "the scene should cover part of the image"
    assert report.passed, report.format()


@pytest.mark.parametrize("change", ["texel", "filter", "wrap", "separate"])
def test_a_wrong_source_is_caught(renderer, files, change):
    """The comparison must see each of these mistakes, so it can fail for sources too."""
    scene = replace(_plane(files, sources=MaterialSources(diffuse=_map(files, "noise", "nearest", ("mirror", "repeat"))),
                           texture=_map(files, "checker")), separate_specular=True)
    obj = scene.objects[0]
    wrong = {
        "texel": lambda: replace(obj, sources=MaterialSources(diffuse=_map(files, "noise_rgb", "nearest", ("mirror", "repeat")))),
        "filter": lambda: replace(obj, sources=MaterialSources(diffuse=_map(files, "noise", "bilinear", ("mirror", "repeat")))),
        "wrap": lambda: replace(obj, sources=MaterialSources(diffuse=_map(files, "noise", "nearest", ("repeat", "repeat")))),
        "separate": lambda: obj,
    }[change]()
    wrong_scene = replace(scene, objects=(wrong,), separate_specular=change != "separate")
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    from pygl_lighting.oracle_report import compare_to_oracle

    reference = reference_image(wrong_scene, frame.ids)
    report = compare_to_oracle(frame.color, reference, frame.ids, scene.background)
    assert not report.passed and report.pixels_beyond_allowance > 50, report.format()


SPOT = replace(LAMP, spot_cutoff_deg=30.0, attenuation=(0.5, 0.1, 0.05))


def test_the_validated_variants_include_every_case(files):
    """What variant_for returns for these scenes, its lights set to the material family's one of
    each type (each with its own attenuation), is among the variants test_shaders compiles."""
    from pygl_lighting.variant import all_variants, variant_for

    compiled = set(all_variants())
    for name, make in CASES.items():
        for shading in ("fragment", "vertex", "hybrid"):
            scene = replace(make(files), shading=shading, lights=(SUN, LAMP, SPOT))
            for output_id in (False, True):
                assert variant_for(scene, scene.objects[0], output_id) in compiled, (name, shading)


def test_a_quarter_texel_shift_is_beyond_the_allowance(renderer, files):
    """The float32 allowance for texture samples is a few ulps of the texel coordinate: a sample a
    quarter of a texel off must still fail."""
    from pygl_lighting.oracle import float32_allowance
    from pygl_lighting.oracle_report import compare_to_oracle

    for texture in (_map(files, "noise", "nearest"), _map(files, "noise")):
        scene = _plane(files, sources=MaterialSources(diffuse=texture))
        frame = renderer.render(scene, SIZE, "f4", ids=True)
        covered = frame.ids[..., 0] > 0
        shifted = reference_image(scene, frame.ids, texel_bias=0.25 / (1.0 + 2.25 * 7 + 2.25 * 5))
        report = compare_to_oracle(frame.color, shifted, frame.ids, scene.background,
                                   allowance=float32_allowance(scene, frame.ids, covered))
        assert report.pixels_beyond_allowance > 50, (texture.filter, report.format())


def test_a_map_that_changes_on_disk_is_uploaded_again(renderer, tmp_path):
    path = assets.noise_image(tmp_path / "map.png", 4, 4, seed=5)
    scene = sphere_scene(objects=(_object(PrimitiveMesh("sphere"), MaterialSources(diffuse=TextureMap(path))),))
    assert check_scene(renderer, scene, SIZE).report.passed
    before = renderer.render(scene, SIZE, "f4").color.copy()
    assets.noise_image(path, 4, 4, seed=6)
    import os

    os.utime(path, ns=(os.stat(path).st_atime_ns, os.stat(path).st_mtime_ns + 10**9))  # a new mtime, surely
    report = check_scene(renderer, scene, SIZE).report
    assert report.passed, report.format()
    assert not np.array_equal(renderer.render(scene, SIZE, "f4").color, before)
