"""The lecture gallery: every panel matches the oracle, the sheet matches its golden, the CLI writes it."""

from __future__ import annotations

import subprocess
import sys
import typing
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pygl_lighting.gallery import (
    FREQUENCY_LABELS,
    HEATMAP_FULL_SCALE_LSB,
    attenuation_plot,
    contact_sheet,
    frequency_panels,
    lecture_panels,
    rendered_panels,
)
from pygl_lighting.model import Shading
from pygl_lighting.verify import check_scene

GOLDENS = Path(__file__).resolve().parent / "goldens"
SMALL = (80, 60)
PANELS = lecture_panels()


@pytest.mark.parametrize("label, scene", PANELS, ids=[label for label, _ in PANELS])
def test_every_panel_matches_the_oracle(renderer, label, scene):
    report = check_scene(renderer, scene, SMALL).report
    assert report.covered_pixels > 0.1 * SMALL[0] * SMALL[1] and report.passed, report.format()


def test_the_figures_differ_where_the_lecture_says_they_do(renderer):
    images = {label: renderer.render(scene, SMALL, "f4").color for label, scene in PANELS}
    centre = (SMALL[1] // 2, SMALL[0] // 2)
    tiles = [images[f"diffuse: {t} deg"][centre][0] for t in ("0", "35", "70", "90", "110")]
    assert tiles[0] > tiles[1] > tiles[2] > tiles[3] >= tiles[4] == 0.0
    assert tiles[3] < 1e-6  # 90 degrees: cos is 0 up to the rounding of the light's direction
    assert (images["ambient: with"] >= images["ambient: without"]).all()
    assert not np.array_equal(images["Phong (R.V)^n"], images["Blinn-Phong (N.H)^n"])
    peaks = [images[f"glossiness n = {n}"][..., 1].max() for n in ("1", "5", "10", "100")]
    assert all(p > 0.9 for p in peaks)  # every highlight reaches white in green...
    spread = [(images[f"glossiness n = {n}"][..., 1] > 0.5).sum() for n in ("1", "5", "10", "100")]
    assert spread[0] > spread[1] > spread[2] > spread[3]  # ...and shrinks as n grows
    per_vertex, per_texel = images["material per vertex"], images["material per texel"]
    for image in (per_vertex, per_texel):  # the colour varies over the surface, not just the shade
        covered = image[..., 3] > 0
        hue = image[..., :3][covered] / np.maximum(image[..., :3][covered].sum(-1, keepdims=True), 1e-9)
        assert np.ptp(hue, axis=0).max() > 0.2
    single, separate = images["texture: single colour"], images["texture: separate specular"]
    assert (separate >= single - 1e-6).all()  # the highlight is no longer darkened by the texture
    assert (separate[..., 1] - single[..., 1]).max() > 0.3  # on the red cells it is white instead of red


def _rendered(renderer) -> list[tuple[str, np.ndarray]]:
    return rendered_panels(lambda scene: renderer.render(scene, SMALL, "f1", ids=True))


def test_every_shading_frequency_has_a_panel_and_an_error_heatmap_beside_it(renderer):
    assert set(FREQUENCY_LABELS) == set(typing.get_args(Shading))
    panels = _rendered(renderer)
    labels = [label for label, _ in panels]
    heatmaps = {}
    for label, _ in frequency_panels():
        at = labels.index(label)
        heatmap_label, heatmap = panels[at + 1]
        assert at % 2 == 0 and heatmap_label.endswith(" LSB"), labels  # in the same row of 4, right of it
        heatmaps[heatmap_label.split(" error")[0]] = (heatmap_label, heatmap)
    max_lsb = {frequency: int(label.split("max ")[1].split()[0]) for frequency, (label, _) in heatmaps.items()}
    assert max_lsb["per fragment"] <= 1  # the ideal is the per-fragment equation: rounding at most
    assert heatmaps["per fragment"][1][..., :3].max() <= round(255 / HEATMAP_FULL_SCALE_LSB)  # 1 LSB is dim
    assert max_lsb["per vertex"] > max_lsb["hybrid"] > HEATMAP_FULL_SCALE_LSB  # the highlight, then the diffuse
    vertex = heatmaps["per vertex"][1]
    assert (vertex[..., :3].max(axis=-1) == 255).sum() > 0.05 * SMALL[0] * SMALL[1]  # saturated, not a speck
    assert (vertex[..., 0] > 0).any() and (vertex[..., 2] > 0).any()  # too bright and too dark both show


def test_contact_sheet_matches_its_golden(renderer, pgl_golden):
    panels = _rendered(renderer)
    assert len(panels) == len(PANELS) + len(frequency_panels())
    sheet = contact_sheet(panels)
    rows = -(-len(panels) // 4)
    assert sheet.shape == (rows * (SMALL[1] + 18), 4 * SMALL[0], 4)
    pgl_golden.check("gallery", sheet, directory=GOLDENS)


def test_shipped_data_files_are_what_the_test_assets_make(tmp_path):
    """pygl_lighting/data/coloured_sphere.ply and checker.png were written by tests/assets.py."""
    from pygl_lighting.gallery import data_file

    from . import assets

    ply = assets.coloured_sphere_ply(tmp_path / "sphere.ply", rings=16, segments=32)
    assert ply.read_text() == data_file("coloured_sphere.ply").read_text()
    checker = assets.checker_image(tmp_path / "checker.png", 8, 8, (200, 40, 30), (235, 225, 200))
    with Image.open(checker) as made, Image.open(data_file("checker.png")) as shipped:
        assert np.array_equal(np.asarray(made), np.asarray(shipped))


def test_attenuation_plot(tmp_path):
    path = attenuation_plot(tmp_path / "attenuation.png")
    with Image.open(path) as image:
        assert image.size == (600, 400)


def test_gallery_command_writes_every_panel_the_sheet_and_the_plot(tmp_path):
    result = subprocess.run([sys.executable, "-m", "pygl_lighting", "gallery", "-o", str(tmp_path / "out"),
                             "--size", "64x48"], capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert len(list((tmp_path / "out" / "panels").glob("*.png"))) == len(PANELS) + len(frequency_panels())
    assert (tmp_path / "out" / "gallery.png").is_file() and (tmp_path / "out" / "attenuation.png").is_file()


def test_gallery_output_must_be_a_folder(tmp_path):
    (tmp_path / "file").write_text("x")
    result = subprocess.run([sys.executable, "-m", "pygl_lighting", "gallery", "-o", str(tmp_path / "file")],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2 and "is not a folder" in result.stderr


def test_rendered_panels_need_the_coverage_ids(renderer):
    with pytest.raises(ValueError, match=r"per vertex, coarse.*no coverage ids"):
        rendered_panels(lambda scene: renderer.render(scene, SMALL, "f1"))
