"""Every scene in examples/ loads and matches the oracle, and the examples exercise what they
show: without the specular gate the shaders fail the gate example."""

from __future__ import annotations

import re
from dataclasses import replace
from pathlib import Path

import pytest

from pygl_lighting.gl import Renderer, programs
from pygl_lighting.scene_file import load_scene
from pygl_lighting.verify import check_scene

EXAMPLES = sorted((Path(__file__).resolve().parent.parent / "examples").glob("*.json"))
SIZE = (160, 100)
# The specular gate [N.L > 0] in the shaders' text, however it is spelt around it (an if, a select).
GATE = re.compile(r"\bNdotL\s*>\s*0\.0\b")


def test_there_are_examples():
    assert len(EXAMPLES) >= 2


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_matches_the_oracle(renderer, path):
    report = check_scene(renderer, load_scene(path), SIZE).report
    assert report.covered_pixels > 1000 and report.passed, report.format()


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
def test_shaders_without_the_specular_gate_fail_the_gate_example(ctx, monkeypatch, shading):
    """A mutation test: the shader text with [N.L > 0] made true, compiled as the renderer compiles
    every program, must fail the check of examples/specular_gate.json, where a light behind the
    spheres would otherwise put highlights on their dark sides."""
    read = programs.read_shader
    replaced = []

    def without_gate(name: str) -> str:
        text, count = GATE.subn("true", read(name))
        replaced.append(count)
        return text

    monkeypatch.setattr(programs, "read_shader", without_gate)
    scene = replace(load_scene(next(p for p in EXAMPLES if p.stem == "specular_gate")), shading=shading)
    with Renderer(ctx) as renderer:  # its own program cache: the mutated shaders go no further
        report = check_scene(renderer, scene, SIZE).report
    assert sum(replaced) >= 1, "the gate's pattern no longer matches the shaders: update GATE"
    assert not report.passed and report.pixels_beyond_allowance > 500, report.format()
