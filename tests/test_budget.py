"""The error budget: the render it picks is within the budget against the ideal, the choice follows
the error as the size changes, the measurement is cached and the cache follows the scene and the
files it reads, and bad budgets are one-line errors. Small sizes, on the session's GL context."""

from __future__ import annotations

import dataclasses
import json
import typing
from pathlib import Path

import pytest

from pygl_lighting.cli import main
from pygl_lighting.errors import SceneError
from pygl_lighting.model import ErrorBudget, Shading
from pygl_lighting.scene_file import load_scene, parse_scene
from pygl_lighting.scene_writer import scene_json
from pygl_lighting.tradeoff.budget import COST_ORDER, budget_scene, check_budget, choose, choose_for, measure
from pygl_lighting.tradeoff.cache import CandidateError, Measurement, measurement_key
from pygl_lighting.tradeoff.sweep import render_ideal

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


@pytest.fixture
def cache(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("XDG_CACHE_HOME", str(folder))
    return folder / "pygl_lighting" / "budget"


def test_every_frequency_has_a_place_in_the_cost_order():
    assert set(typing.get_args(Shading)) <= set(COST_ORDER)
    assert COST_ORDER[-1] == "fragment"


@pytest.mark.parametrize("budget", [ONE_LSB, ABS_2E3])
@pytest.mark.parametrize(("segments", "expected"), [(16, "fragment"), (64, "fragment"), (192, "vertex")])
def test_the_budget_render_is_within_the_budget(renderer, cache, budget, segments, expected):
    scene = parse_scene(sphere(segments))
    size = (64, 64)
    ideal = render_ideal(renderer, scene, size)
    choice, source = choose_for(renderer, scene, size, budget, ideal)
    assert source == "measured now"
    result = check_budget(renderer, budget_scene(scene, choice), size, ideal, budget)
    assert result.passed, result.format()
    if budget == ONE_LSB:
        assert choice.per_object == (expected,), choice.reasons
    if choice.per_object == ("fragment",):  # the cheaper frequencies were measured over the budget
        assert "over: vertex" in choice.reasons[0], choice.reasons


def test_a_render_over_the_budget_fails_the_check(renderer):
    scene = parse_scene(sphere(16))
    ideal = render_ideal(renderer, scene, (64, 64))
    result = check_budget(renderer, dataclasses.replace(scene, shading="vertex"), (64, 64), ideal, ONE_LSB)
    assert not result.passed
    assert result.format().endswith("FAIL")


@pytest.mark.parametrize("budget", [ONE_LSB, ABS_2E3])
def test_the_choice_follows_the_error_as_the_size_grows(renderer, cache, budget):
    scene = parse_scene(sphere(128))
    small, large = (choose_for(renderer, scene, (side, side), budget)[0].per_object for side in (16, 64))
    assert (small, large) == (("vertex",), ("fragment",))


def test_exact_is_per_fragment_without_measuring(renderer, cache):
    choice, source = choose_for(renderer, parse_scene(sphere(16)), (32, 32), ErrorBudget("exact"))
    assert (choice.per_object, source) == (("fragment",), "nothing to measure")
    assert not cache.exists()


def test_each_object_gets_its_own_cheapest_frequency():
    measurement = Measurement((8, 8), ("matte", "shiny"), (
        CandidateError("vertex", (1e-3, 0.2), (0, 40)),
        CandidateError("fragment", (1e-5, 1e-5), (0, 1)),
    ))
    choice = choose(measurement, ONE_LSB)
    assert choice.per_object == ("vertex", "fragment")
    assert choice.reasons[0].startswith("matte: vertex 0 LSB (RGBA8)")
    assert choice.reasons[1].endswith("within 1lsb; over: vertex 40 LSB (RGBA8), 0.2 (float32)")
    assert choose(measurement, ErrorBudget("abs", 0.5)).per_object == ("vertex", "vertex")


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
    assert tuple(obj.shading for obj in rendered.objects) == choice.per_object
    result = check_budget(renderer, rendered, size, ideal, ONE_LSB)
    assert result.passed, result.format()


def test_gl21_never_chooses_hybrid(renderer):
    scene = parse_scene(sphere(16) | {"profile": "gl21"})
    measurement = measure(renderer, scene, (16, 16), render_ideal(renderer, scene, (16, 16)))
    assert [c.shading for c in measurement.candidates] == ["vertex", "fragment"]


def test_nothing_within_the_budget_falls_back_to_per_fragment():
    measurement = Measurement((8, 8), ("a",), (CandidateError("vertex", (0.1,), (30,)),
                                               CandidateError("fragment", (0.01,), (3,))))
    choice = choose(measurement, ONE_LSB)
    assert choice.per_object == ("fragment",)
    assert choice.reasons[-1].startswith("a: none within 1lsb (vertex 30 LSB")
    assert choice.reasons[-1].endswith("): per fragment, the ideal's own equation")


def test_the_second_run_uses_the_cache(tmp_path, cache, capsys):
    scene = write_scene(tmp_path / "ball.json", sphere(128))
    argv = ["render", str(scene), "--size", "16x16", "--budget", "1lsb", "-o", str(tmp_path / "out.png")]
    assert main(argv) == 0
    assert "budget     1lsb at 16x16: vertex for every object (measured now)" in capsys.readouterr().out
    assert len(list(cache.iterdir())) == 1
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
    assert "hybrid for every object (measured now)" in out, out  # the highlight needs the per-fragment specular
    assert len(list(cache.iterdir())) == 2


def test_the_cache_key_follows_a_mesh_file_and_the_size(tmp_path):
    mesh = tmp_path / "quad.obj"
    mesh.write_text("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n")
    data = sphere(16)
    data["objects"][0]["mesh"] = {"file": "quad.obj"}
    scene = load_scene(write_scene(tmp_path / "quad.json", data))
    key = measurement_key(scene, (16, 16), "llvmpipe", 1e-7)
    assert measurement_key(scene, (16, 16), "llvmpipe", 1e-7) == key
    assert measurement_key(scene, (32, 16), "llvmpipe", 1e-7) != key
    assert measurement_key(scene, (16, 16), "another GL", 1e-7) != key
    mesh.write_text(mesh.read_text().replace("v 1 1 0", "v 1 1.5 0"))
    assert measurement_key(scene, (16, 16), "llvmpipe", 1e-7) != key


def test_a_corrupt_cache_file_is_measured_again(renderer, cache):
    scene = parse_scene(sphere(16))
    choose_for(renderer, scene, (16, 16), ONE_LSB)
    (file,) = cache.iterdir()
    file.write_text("{not json")
    assert choose_for(renderer, scene, (16, 16), ONE_LSB)[1] == "measured now"
    assert json.loads(file.read_text())["format"] == "pygl_lighting/budget-measurement"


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
