"""The error budget: the render it picks is within the budget against the ideal, triangle by
triangle, the choice follows the error as the size changes, a mesh split into parts renders as the
whole, the measurement is cached and follows the scene (tests/test_budget_cache.py: the cache itself), and bad
budgets are one-line errors. Small sizes, on the session's GL context."""

from __future__ import annotations

import dataclasses
import json
import typing
from pathlib import Path

import numpy as np
import pytest

from pygl_lighting.cli import main
from pygl_lighting.errors import MeshError, SceneError
from pygl_lighting.export import ExportError, host_plan
from pygl_lighting.geometry import build_mesh
from pygl_lighting.model import ErrorBudget, MeshPart, Scene, Shading
from pygl_lighting.scene_file import parse_scene
from pygl_lighting.scene_writer import scene_json
from pygl_lighting.tradeoff.budget import (
    COST_ORDER,
    budget_scene,
    check_budget,
    choose,
    choose_for,
    measure,
    unsplit_ids,
    within,
)
from pygl_lighting.tradeoff.cache import CACHE_ENV, CandidateError, Measurement
from pygl_lighting.tradeoff.sweep import render_ideal
from pygl_lighting.verify import check_scene

from .test_cli import assert_one_error_line, write_scene

ONE_LSB, ABS_2E3 = ErrorBudget("lsb", 1.0), ErrorBudget("abs", 2e-3)


def sphere(segments: int) -> dict:
    """A matte sphere under one directional light: per vertex, its error falls as it is tessellated
    more finely and grows as the image is sampled more densely (measured, llvmpipe: 128 segments
    are 1.3e-3 off at 16x16, 5.2e-3 at 64x64; 192 segments 1 LSB off at 64x64)."""
    return {
        "format": "pygl_lighting/scene", "version": 1,
        "camera": {"eye": [0, 0, 3.5], "target": [0, 0, 0]},
        "lights": [{"type": "directional", "to_light": [0.3, 0.4, 1], "diffuse": [0.8, 0.8, 0.8],
                    "specular": [0, 0, 0]}],
        "objects": [{"name": "ball", "mesh": {"primitive": "sphere", "segments": segments, "rings": segments // 2},
                     "material": {"diffuse": [0.7, 0.7, 0.7], "specular": [1, 1, 1], "shininess": 10}}],
    }


def shiny(data: dict) -> dict:
    """``data`` with a white highlight of shininess 60 on its first object."""
    data["lights"][0]["specular"] = [1, 1, 1]
    data["objects"][0]["material"]["shininess"] = 60
    return data


def candidate(shading: Shading, errors: list[list[float]], lsb: list[list[int]]) -> CandidateError:
    """A measured candidate from per-object lists of per-triangle errors."""
    return CandidateError(shading, tuple(np.array(e, np.float64) for e in errors),
                          tuple(np.array(e, np.int16) for e in lsb))


@pytest.fixture
def cache(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv(CACHE_ENV, str(folder))
    return folder


def test_every_frequency_has_a_place_in_the_cost_order():
    assert set(typing.get_args(Shading)) <= set(COST_ORDER)
    assert COST_ORDER[-1] == "fragment"


@pytest.mark.parametrize("budget", [ONE_LSB, ABS_2E3])
@pytest.mark.parametrize(("segments", "expected"), [(16, {"vertex", "fragment"}), (64, {"vertex", "fragment"}),
                                                     (192, {"vertex"})])
def test_the_budget_render_is_within_the_budget(renderer, cache, budget, segments, expected):
    scene = parse_scene(sphere(segments))
    size = (64, 64)
    ideal = render_ideal(renderer, scene, size)
    choice, source = choose_for(renderer, scene, size, budget, ideal)
    assert source == "measured now"
    result = check_budget(renderer, budget_scene(scene, choice), size, ideal, budget)
    assert result.passed, result.format()
    assert result.float32.coverage_differs == 0  # the parts cover the pixels the whole covers
    if budget == ONE_LSB:
        assert set(choice.objects[0].counts) == expected, choice.reasons
    if choice.per_object == (None,):  # the object as a whole was measured over the budget per vertex
        assert "per triangle (vertex " in choice.reasons[0] and "as one object: vertex" in choice.reasons[0]


def test_a_render_over_the_budget_fails_the_check(renderer):
    scene = parse_scene(sphere(16))
    ideal = render_ideal(renderer, scene, (64, 64))
    result = check_budget(renderer, dataclasses.replace(scene, shading="vertex"), (64, 64), ideal, ONE_LSB)
    assert not result.passed
    assert result.format().endswith("FAIL")


@pytest.mark.parametrize("budget", [ONE_LSB, ABS_2E3])
def test_the_choice_follows_the_error_as_the_size_grows(renderer, cache, budget):
    scene = parse_scene(sphere(128))
    small, large = (choose_for(renderer, scene, (side, side), budget)[0].objects[0].counts for side in (16, 64))
    assert set(small) == {"vertex"}
    assert set(large) == {"vertex", "fragment"} and large["fragment"] < large["vertex"]


def test_exact_is_per_fragment_without_measuring(renderer, cache):
    choice, source = choose_for(renderer, parse_scene(sphere(16)), (32, 32), ErrorBudget("exact"))
    assert (choice.per_object, source) == (("fragment",), "nothing to measure")
    assert not cache.exists()


def test_each_triangle_gets_its_own_cheapest_frequency():
    measurement = Measurement((8, 8), ("matte", "shiny", "glossy"), (
        candidate("vertex", [[1e-3, 5e-4], [0.2, 1e-3, 0.0], [0.2]], [[0, 0], [40, 1, 0], [40]]),
        candidate("fragment", [[1e-5, 1e-5], [1e-5, 1e-5, 1e-5], [1e-5]], [[0, 0], [1, 0, 0], [1]]),
    ))
    choice = choose(measurement, ONE_LSB)
    assert choice.per_object == ("vertex", None, "fragment")
    assert [obj.counts for obj in choice.objects] == [{"vertex": 2}, {"vertex": 2, "fragment": 1}, {"fragment": 1}]
    assert choice.objects[1].parts[0][1].tolist() == [1, 2]  # the triangles per vertex, in order
    assert choice.reasons[0].startswith("matte: vertex 0 LSB (RGBA8)")
    assert choice.reasons[1].startswith("shiny: per triangle (vertex 2, fragment 1 triangles)")
    assert choice.reasons[1].endswith("as one object: vertex 40 LSB (RGBA8), 0.2 (float32); "
                                      "fragment 1 LSB (RGBA8), 1e-05 (float32)")
    assert choice.reasons[2].endswith("within 1lsb; over: vertex 40 LSB (RGBA8), 0.2 (float32)")
    assert choose(measurement, ErrorBudget("abs", 0.5)).per_object == ("vertex", "vertex", "vertex")


def test_a_mixed_choice_renders_each_object_as_chosen_within_the_budget(renderer, cache):
    # A matte ball fine per vertex, and a shiny one whose highlight per vertex is many LSB off.
    data = sphere(128)
    shiny = json.loads(json.dumps(data["objects"][0])) | {"name": "shiny", "transform": {"translate": [1.2, 0, 0]}}
    shiny["material"]["specular"], shiny["material"]["shininess"] = [1, 1, 1], 60
    data["objects"][0]["transform"] = {"translate": [-1.2, 0, 0]}
    data["objects"][0]["mesh"] |= {"segments": 256, "rings": 128}
    data["objects"][0]["material"]["specular"] = [0, 0, 0]
    data["objects"].append(shiny)
    data["lights"][0]["specular"] = [1, 1, 1]
    data["camera"]["eye"] = [0, 0, 5]
    scene, size = parse_scene(data), (64, 32)
    ideal = render_ideal(renderer, scene, size)
    choice, _ = choose_for(renderer, scene, size, ONE_LSB, ideal)
    assert choice.per_object[0] == "vertex" and choice.per_object[1] != "vertex", choice.reasons
    rendered = budget_scene(scene, choice)
    assert [(o.name, o.shading) for o in rendered.objects] == [("ball", "vertex"), *(
        ("shiny", shading) for shading in choice.objects[1].counts)]
    result = check_budget(renderer, rendered, size, ideal, ONE_LSB)
    assert result.passed, result.format()


def test_gl21_never_chooses_hybrid(renderer):
    scene = parse_scene(sphere(16) | {"profile": "gl21"})
    measurement = measure(renderer, scene, (16, 16), render_ideal(renderer, scene, (16, 16)))
    assert [c.shading for c in measurement.candidates] == ["vertex", "fragment"]


def test_nothing_within_the_budget_falls_back_to_per_fragment():
    measurement = Measurement((8, 8), ("a",), (candidate("vertex", [[0.1]], [[30]]),
                                               candidate("fragment", [[0.01]], [[3]])))
    choice = choose(measurement, ONE_LSB)
    assert choice.per_object == ("fragment",)
    assert choice.reasons[-1].startswith("a: none within 1lsb (vertex 30 LSB")
    assert choice.reasons[-1].endswith("): per fragment, the ideal's own equation")


def test_the_second_run_uses_the_cache(tmp_path, cache, capsys):
    scene = write_scene(tmp_path / "ball.json", sphere(128))
    argv = ["render", str(scene), "--size", "16x16", "--budget", "1lsb", "-o", str(tmp_path / "out.png")]
    assert main(argv) == 0
    assert "budget     1lsb at 16x16: vertex for every object (measured now)" in capsys.readouterr().out
    assert [file.suffix for file in cache.iterdir()] == [".measurement"]
    assert main(argv) == 0
    assert "vertex for every object (from the cache)" in capsys.readouterr().out


def test_a_changed_scene_is_measured_again(tmp_path, cache, capsys):
    data = sphere(128)
    scene = write_scene(tmp_path / "ball.json", data)
    argv = ["render", str(scene), "--size", "16x16", "--budget", "1lsb", "-o", str(tmp_path / "out.png")]
    assert main(argv) == 0
    data["lights"][0]["specular"] = [1, 1, 1]  # a highlight per vertex misses
    write_scene(scene, data)
    assert main(argv) == 0
    out = capsys.readouterr().out
    # the highlight's triangles need the per-fragment specular, the others not
    assert "1lsb at 16x16: per triangle (vertex " in out and " hybrid " in out and "(measured now)" in out, out
    assert len(list(cache.glob("*.measurement"))) == 2


def test_check_budget_exit_status(tmp_path, cache, capsys):
    scene = write_scene(tmp_path / "ball.json", sphere(128))
    assert main(["check", str(scene), "--size", "16x16", "--budget", "1lsb"]) == 0
    assert capsys.readouterr().out.endswith("PASS\n")
    assert main(["check", str(scene), "--size", "16x16", "--budget", "exact"]) == 0
    assert "fragment for every object (nothing to measure)" in capsys.readouterr().out


def test_the_scene_files_budget_is_used(tmp_path, cache, capsys):
    data = sphere(128) | {"budget": "1lsb"}
    scene = write_scene(tmp_path / "ball.json", data)
    assert main(["render", str(scene), "--size", "16x16", "-o", str(tmp_path / "out.png")]) == 0
    assert "budget     1lsb at 16x16: vertex for every object" in capsys.readouterr().out
    assert main(["render", str(scene), "--size", "16x16", "--budget", "exact", "-o", str(tmp_path / "out.png")]) == 0
    assert "budget     exact at 16x16: fragment for every object" in capsys.readouterr().out


@pytest.mark.parametrize("text", ["2", "0", "1", "lsb", "0lsb", "1.5lsb", "nan", "-1e-3", "fast"])
def test_bad_budget_option(tmp_path, capsys, text):
    with pytest.raises(SystemExit) as info:
        main(["check", "--size", "8x8", f"--budget={text}"])
    assert info.value.code == 2
    assert_one_error_line(capsys.readouterr().err, "argument --budget", repr(text))


@pytest.mark.parametrize(("value", "rule"), [("2lsbs", "expected exact, 1lsb"), (0.001, "expected a string"),
                                             ("1.5", "a number in (0, 1)")])
def test_bad_budget_field(tmp_path, value, rule):
    with pytest.raises(SceneError) as info:
        parse_scene(sphere(16) | {"budget": value})
    assert info.value.where == "budget"
    assert rule in info.value.rule


@pytest.mark.parametrize(("text", "parsed"), [("exact", ErrorBudget("exact")), ("1LSB", ONE_LSB),
                                              ("3lsb", ErrorBudget("lsb", 3.0)), ("1e-3", ErrorBudget("abs", 1e-3))])
def test_budget_texts(text, parsed):
    assert ErrorBudget.parse(text) == parsed
    assert ErrorBudget.parse(str(parsed)) == parsed


def test_measure_covers_every_frequency(renderer):
    scene = parse_scene(sphere(16))
    measurement = measure(renderer, scene, (16, 16), render_ideal(renderer, scene, (16, 16)))
    assert [c.shading for c in measurement.candidates] == sorted(typing.get_args(Shading), key=COST_ORDER.index)
    assert measurement.objects == ("ball",)


def test_a_scene_with_a_budget_is_written_back_exactly(tmp_path):
    scene = parse_scene(sphere(16) | {"budget": "2lsb"}, base_dir=tmp_path)
    assert parse_scene(json.loads(scene_json(scene, tmp_path)), base_dir=tmp_path).budget == ErrorBudget("lsb", 2.0)


def split(scene: Scene, every: int) -> Scene:
    """``scene`` with its first object drawn as ``every`` parts (triangle i in part i % every), per fragment."""
    obj = scene.objects[0]
    count = len(build_mesh(obj.mesh).indices)
    parts = tuple(dataclasses.replace(obj, mesh=MeshPart(obj.mesh, np.arange(k, count, every, dtype=np.int32).tobytes()))
                  for k in range(every))
    return dataclasses.replace(scene, objects=parts + scene.objects[1:])


def test_a_mesh_split_into_parts_renders_as_the_whole(renderer):
    scene = parse_scene(shiny(sphere(24)))
    parts = split(scene, 3)
    whole, pieces = (renderer.render(s, (48, 48), "f4", ids=True) for s in (scene, parts))
    assert np.array_equal(whole.color, pieces.color)
    assert pieces.ids is not None and np.array_equal(unsplit_ids(parts, pieces.ids), whole.ids)
    assert check_scene(renderer, parts, (48, 48)).report.passed


def test_per_triangle_mixes_frequencies_and_shades_fewer_triangles_per_fragment(renderer, cache):
    scene = parse_scene(shiny(sphere(64)))
    size = (64, 64)
    ideal = render_ideal(renderer, scene, size)
    measurement = measure(renderer, scene, size, ideal)
    choice = choose(measurement, ONE_LSB)
    counts = choice.objects[0].counts
    assert set(counts) == set(COST_ORDER), choice.reasons
    # as one object, some triangles' highlight is over the budget per vertex and per hybrid
    per_object = next(c.shading for c in measurement.candidates if within(ONE_LSB, c.max_abs[0], c.max_lsb[0]))
    assert per_object == "fragment"
    assert counts["fragment"] < sum(counts.values()) // 100
    result = check_budget(renderer, budget_scene(scene, choice), size, ideal, ONE_LSB)
    assert result.passed and result.float32.coverage_differs == 0, result.format()


def test_a_part_of_a_mesh_is_refused_where_a_scene_is_written(tmp_path):
    parts = split(parse_scene(sphere(16)), 2)
    with pytest.raises(SceneError, match=r"objects\[0\]\.mesh: a part of a mesh"):
        scene_json(parts, tmp_path)
    with pytest.raises(ExportError, match=r"objects\[0\] 'ball': its mesh is a part of another"):
        host_plan(parts, (16, 16))


def test_a_part_beyond_its_base_is_a_mesh_error():
    base = parse_scene(sphere(16)).objects[0].mesh
    with pytest.raises(MeshError, match="a part of the sphere primitive: its triangles must be 1 or more of the base's"):
        build_mesh(MeshPart(base, np.array([0, 10_000], np.int32).tobytes()))
