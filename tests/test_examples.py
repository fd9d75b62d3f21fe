"""Every scene in examples/ loads and matches the oracle."""

from __future__ import annotations

from pathlib import Path

import pytest

from pygl_lighting.scene_file import load_scene
from pygl_lighting.verify import check_scene

EXAMPLES = sorted((Path(__file__).resolve().parent.parent / "examples").glob("*.json"))


def test_there_are_examples():
    assert len(EXAMPLES) >= 2


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_matches_the_oracle(renderer, path):
    report = check_scene(renderer, load_scene(path), (160, 100)).report
    assert report.covered_pixels > 1000 and report.passed, report.format()
