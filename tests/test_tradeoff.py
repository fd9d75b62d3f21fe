"""``pygl-lighting tradeoff``: the error against the ideal, the levers, the Pareto front, and the
command end to end with --quick (small sizes, one frame a variant: no timing is asserted)."""

from __future__ import annotations

import json
import typing
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pygl_lighting.cli import main
from pygl_lighting.culling import LIGHT_EPSILON
from pygl_lighting.geometry import build_mesh
from pygl_lighting.model import FileMesh, PrimitiveMesh, Shading
from pygl_lighting.scene_file import load_scene, parse_scene
from pygl_lighting.tradeoff.error import Ideal, error_stats, lsb_error, signed_error, triangle_maxima
from pygl_lighting.tradeoff.pareto import pareto_front
from pygl_lighting.tradeoff.report import FORMAT, VERSION
from pygl_lighting.tradeoff.sweep import measure_variant, render_ideal
from pygl_lighting.tradeoff.variants import Variant, sweep_variants, tessellated

from .test_budget import sphere
from .test_cli import assert_one_error_line, write_scene


def test_pareto_front_on_hand_made_points():
    points = [(3.0, 0.1), (1.0, 0.5), (2.0, 0.5), (2.0, 0.05), (5.0, 0.05), (4.0, 0.001), (1.0, 0.5)]
    # (2, 0.5) loses to (1, 0.5), (5, 0.05) to (2, 0.05), (3, 0.1) to (2, 0.05); the equal (1, 0.5) twice
    assert pareto_front(points) == [1, 6, 3, 5]
    assert pareto_front([]) == []
    assert pareto_front([(1.0, 1.0)]) == [0]


def _ideal(values: list[float], covered: list[bool]) -> Ideal:
    image = np.zeros((1, len(values), 4))
    image[0, :, 0] = values
    ids = np.zeros((1, len(values), 2), np.int32)
    ids[0, :, 0] = covered
    return Ideal(image, ids)


def test_error_stats_over_the_covered_pixels():
    ideal = _ideal([0.4, 0.4, 0.4, 0.9], [True, True, True, False])
    image = ideal.image.astype(np.float32).copy()
    image[0, 0, 0] += 3 / 255  # 3 LSB brighter
    image[0, 1, 2] -= 1e-4
    image[0, 3, 0] = 0.0  # background in both: not counted
    stats = error_stats(image, ideal, ideal.ids)
    assert stats.covered == 3
    assert stats.max_abs == pytest.approx(3 / 255, rel=1e-5)
    assert stats.mean == pytest.approx((3 / 255 + 1e-4) / 3, rel=1e-4)
    assert (stats.max_lsb, stats.over_1_lsb, stats.coverage_differs) == (3, 1, 0)
    signed = signed_error(image, ideal)
    assert signed[0, 0] > 0 > signed[0, 1]


def test_a_pixel_covered_in_the_render_only_counts():
    ideal = _ideal([0.5, 0.0], [True, False])
    ids = ideal.ids.copy()
    ids[0, 1, 0] = 1  # the render covers the second pixel, where the ideal has the background
    image = ideal.image.copy()
    image[0, 1, 0] = 0.25
    stats = error_stats(image, ideal, ids)
    assert (stats.covered, stats.coverage_differs, stats.max_abs) == (2, 1, 0.25)
    ids[0, 1, 1] = 2  # the render's triangle 2 of object 1
    lsb = triangle_maxima(lsb_error(image, ideal), ideal, ids, (3, 1))
    assert [m.tolist() for m in lsb] == [[0, 0, 64], [0]]


def test_nan_is_an_infinite_error():
    ideal = _ideal([0.5], [True])
    image = ideal.image.astype(np.float32)
    image[0, 0, 1] = np.nan
    assert error_stats(image, ideal, ideal.ids).max_abs == np.inf


def test_tessellation_scales_the_counts_of_primitives_only():
    sphere_mesh = PrimitiveMesh("sphere", (("radius", 2.0), ("rings", 32.0), ("segments", 64.0)))
    assert dict(tessellated(sphere_mesh, 0.25).params) == {"radius": 2.0, "rings": 8.0, "segments": 16.0}
    assert dict(tessellated(PrimitiveMesh("plane"), 0.25).params) == {"divisions": 1.0}  # its minimum
    assert dict(tessellated(PrimitiveMesh("torus"), 2.0).params) == {"segments": 128.0, "sides": 64.0}
    assert tessellated(PrimitiveMesh("cube"), 2.0) == PrimitiveMesh("cube")
    mesh_file = FileMesh(Path("x.obj"))
    assert tessellated(mesh_file, 0.5) is mesh_file
    assert len(build_mesh(tessellated(sphere_mesh, 0.5)).indices) < len(build_mesh(sphere_mesh).indices)


def test_every_frequency_is_swept_with_every_lever():
    variants = sweep_variants(load_scene())
    shadings = set(typing.get_args(Shading))
    for lever in ("shading", "tessellation", "light culling", "target"):
        assert {v.shading for v in variants if v.lever == lever} == shadings, lever
    assert {v.light_epsilon for v in variants} == {0.0, LIGHT_EPSILON, 1 / 512}
    assert {v.target for v in variants} == {"f1", "f2", "f4"}
    assert len(set(variants)) == len(variants)
    assert len(sweep_variants(load_scene(), quick=True)) < len(variants)


def test_a_scene_without_primitives_to_tessellate_has_no_tessellation_lever():
    data = sphere(16)
    data["objects"][0]["mesh"] = {"primitive": "cube"}
    assert {v.tessellation for v in sweep_variants(parse_scene(data))} == {1.0}


def test_per_fragment_into_float32_is_the_ideal_and_per_vertex_is_not(renderer):
    scene = parse_scene(sphere(16))
    ideal = render_ideal(renderer, scene, (48, 48))
    fragment = measure_variant(renderer, scene, (48, 48), Variant("fragment", target="f4"), ideal)
    vertex = measure_variant(renderer, scene, (48, 48), Variant("vertex", target="f4"), ideal)
    assert fragment.error.max_abs < 1e-4
    assert vertex.error.max_abs > 1 / 255
    coarse = measure_variant(renderer, scene, (48, 48), Variant("fragment", tessellation=0.25, target="f4"), ideal)
    assert coarse.error.coverage_differs > 0  # a 4-segment sphere has another silhouette


def test_tradeoff_quick_writes_valid_files(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["tradeoff", "--quick", "--size", "48x32", "--frames", "1", "--rounds", "1", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    data = json.loads((out / "tradeoff.json").read_text())
    assert (data["format"], data["version"]) == (FORMAT, VERSION)
    assert data["settings"]["size"] == [48, 32]
    labels = [v["label"] for v in data["variants"]]
    assert len(labels) == len(sweep_variants(load_scene(), quick=True))
    for variant in data["variants"]:
        assert variant["label"] in printed
        assert len(variant["frames_ms"]) == 1
        assert 0 < variant["error"]["covered"] <= 48 * 32
    points = [(v["wall_ms"]["median"], v["error"]["max_abs"]) for v in data["variants"]]
    assert data["front"] and data["front"] == [labels[n] for n in pareto_front(points)]
    assert {v["label"] for v in data["variants"] if v["on_front"]} == set(data["front"])
    table = (out / "tradeoff.md").read_text()
    assert all(f"| {label} |" in table for label in labels)
    with Image.open(out / "tradeoff.png") as plot:
        assert plot.size[0] > 400
    heatmaps = sorted(out.glob("heatmap_*.png"))
    assert len(heatmaps) == len(data["front"])
    with Image.open(heatmaps[0]) as heatmap:
        assert heatmap.size == (48, 32)


@pytest.mark.parametrize(("argv", "fragments"), [
    (["--frames", "0"], ("argument --frames", "must be >= 1")),
    (["--rounds", "x"], ("argument --rounds", "expected a whole number")),
    (["--size", "0x4"], ("argument --size",)),
])
def test_bad_tradeoff_arguments(capsys, argv, fragments):
    with pytest.raises(SystemExit) as info:
        main(["tradeoff", *argv])
    assert info.value.code == 2
    assert_one_error_line(capsys.readouterr().err, *fragments)


def test_tradeoff_output_that_is_a_file(tmp_path, capsys):
    (tmp_path / "file").write_text("")
    assert main(["tradeoff", "--quick", "-o", str(tmp_path / "file")]) == 2
    assert_one_error_line(capsys.readouterr().err, "-o", "is not a folder")


def test_tradeoff_bad_scene(tmp_path, capsys):
    data = sphere(16)
    data["lights"][0]["type"] = "spot"
    scene = write_scene(tmp_path / "bad.json", data)
    assert main(["tradeoff", str(scene), "--quick", "-o", str(tmp_path / "out")]) == 2
    assert_one_error_line(capsys.readouterr().err, "bad.json", "lights[0].type")


def test_coarse_light_culling_skips_a_faint_light_within_its_epsilon(renderer):
    data = sphere(16)
    data["lights"].append({"type": "positional", "position": [0, 2, 2], "attenuation": [1000, 0, 0]})
    scene = parse_scene(data)  # the second light adds at most 1/1000 per channel
    ideal = render_ideal(renderer, scene, (32, 32))
    kept, culled = (measure_variant(renderer, scene, (32, 32), Variant("fragment", light_epsilon=e, target="f4"),
                                    ideal) for e in (0.0, 1 / 512))
    assert (kept.skipped_lights, culled.skipped_lights, culled.lit_pairs) == (0, 1, 2)
    assert kept.error.max_abs < 1e-4 < culled.error.max_abs <= 1 / 512
    assert renderer.light_epsilon == LIGHT_EPSILON  # each variant's epsilon is given back
