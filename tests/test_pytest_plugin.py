"""The pytest plugin (pgl_golden fixture): inner test runs in a subprocess each, through pytester.

Subprocesses, because the inner tests create their own GL contexts, and in this process a new
moderngl context would take the current one away from the session's ``gl_context``.
"""

from __future__ import annotations

import json
from importlib.metadata import entry_points
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from PIL import Image

from pygl_lighting import pytest_plugin
from pygl_lighting.pytest_plugin import _sanitise, renderer_is_reference

pytest_plugins = ["pytester"]

INNER = '''
import os
from pathlib import Path

import pytest

from pygl_lighting.gl import Renderer, create_context
from pygl_lighting.scene_file import load_scene

GOLDENS = Path(__file__).parent / "goldens"
SIZE = (48, 32)


def render():
    renderer = Renderer(create_context())
    scene = load_scene()
    image = renderer.render(scene, SIZE, "f1").color.copy()
    bump = int(os.environ.get("PGL_BUMP", "0"))
    if bump:
        image[5, 7, 1] = min(255, int(image[5, 7, 1]) + bump) if image[5, 7, 1] < 128 else image[5, 7, 1] - bump
    return renderer, scene, image


def test_render(pgl_golden):
    renderer, scene, image = render()
    outcome = pgl_golden.check("default", image, directory=GOLDENS)
    assert outcome.mode == ("written" if pgl_golden.update else "golden")
'''

POLICY = '''
from pathlib import Path

import pytest

import pygl_lighting.pytest_plugin as plugin
from pygl_lighting.gl import Renderer, create_context
from pygl_lighting.scene_file import load_scene

GOLDENS = Path(__file__).parent / "goldens"
SIZE = (48, 32)


@pytest.fixture(autouse=True)
def not_llvmpipe(monkeypatch):
    monkeypatch.setattr(plugin, "renderer_is_reference", lambda ctx: False)


def test_oracle_instead(pgl_golden):
    renderer = Renderer(create_context())
    scene = load_scene()
    image = renderer.render(scene, SIZE, "f1").color
    outcome = pgl_golden.check("default", image, directory=GOLDENS, scene=scene, renderer=renderer, size=SIZE)
    assert outcome.mode == "oracle"
    assert outcome.report.report.passed


def test_skipped_without_scene(pgl_golden):
    image = Renderer(create_context()).render(load_scene(), SIZE, "f1").color
    pgl_golden.check("default", image, directory=GOLDENS)
    raise AssertionError("not reached: the check skips")
'''

ARTIFACTS = ("actual.png", "expected.png", "diff.png", "triptych.png", "report.json")


@pytest.fixture
def inner(pytester: pytest.Pytester) -> pytest.Pytester:
    pytester.makepyfile(test_inner=INNER)
    return pytester


def golden_of(pytester: pytest.Pytester) -> Path:
    return pytester.path / "goldens" / "default.png"


def test_entry_point_is_registered() -> None:
    names = {ep.name: ep.value for ep in entry_points(group="pytest11")}
    assert names.get("pygl_lighting") == "pygl_lighting.pytest_plugin"


def test_update_mode_writes_the_golden_and_passes(inner: pytest.Pytester) -> None:
    result = inner.runpytest_subprocess("--pgl-update-goldens")
    result.assert_outcomes(passed=1)
    golden = golden_of(inner)
    assert golden.is_file()
    with Image.open(golden) as image:
        assert image.mode == "RGBA" and image.size == (48, 32)
    result.stdout.fnmatch_lines(["*wrote 1 golden(s)*", f"*{golden}*"])


def test_second_run_compares_and_passes(inner: pytest.Pytester) -> None:
    inner.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=1)
    result = inner.runpytest_subprocess()
    result.assert_outcomes(passed=1)
    assert "wrote" not in result.stdout.str()
    assert not (inner.path / "artifacts").exists()


@pytest.mark.parametrize("custom", [False, True], ids=["default-dir", "pgl-artifacts"])
def test_changed_image_fails_and_writes_artifacts(inner: pytest.Pytester, monkeypatch: pytest.MonkeyPatch,
                                                  custom: bool) -> None:
    inner.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=1)
    monkeypatch.setenv("PGL_BUMP", "10")
    base = inner.path / "elsewhere" if custom else inner.path / "artifacts" / "pgl"
    result = inner.runpytest_subprocess(*(["--pgl-artifacts", str(base)] if custom else []))
    result.assert_outcomes(failed=1)
    folder = base / "test_inner.py_test_render"
    for name in ARTIFACTS:
        assert (folder / name).is_file(), name
    out = result.stdout.str()
    for name in ARTIFACTS:
        assert str(folder / name) in out
    result.stdout.fnmatch_lines(["*differs from the golden*", "*pixels > 3.922e-03*1 of 1536*", "FAIL"])
    report = json.loads((folder / "report.json").read_text())
    assert report["passed"] is False and report["bad_pixels"] == 1 and report["worst_pixel"] == [7, 5]
    assert abs(report["max_abs_error"][1] - 10 / 255) < 1e-12
    with Image.open(folder / "triptych.png") as triptych:
        assert triptych.size == (3 * 48, 32)
    expected = np.asarray(Image.open(folder / "expected.png"))
    assert np.array_equal(expected, np.asarray(Image.open(golden_of(inner))))
    actual = np.asarray(Image.open(folder / "actual.png"))
    assert int(np.abs(actual.astype(int) - expected).max()) == 10


def test_missing_golden_fails_with_the_hint(inner: pytest.Pytester) -> None:
    result = inner.runpytest_subprocess()
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines([f"*golden {golden_of(inner)} does not exist*--pgl-update-goldens*"])
    assert not golden_of(inner).exists()


def test_update_mode_rewrites_an_existing_golden(inner: pytest.Pytester, monkeypatch: pytest.MonkeyPatch) -> None:
    inner.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=1)
    before = np.asarray(Image.open(golden_of(inner)))
    monkeypatch.setenv("PGL_BUMP", "10")
    inner.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=1)
    after = np.asarray(Image.open(golden_of(inner)))
    assert int((before != after).any(axis=-1).sum()) == 1
    inner.runpytest_subprocess().assert_outcomes(passed=1)  # the bumped render now matches


def test_other_renderer_uses_the_oracle_or_skips(pytester: pytest.Pytester) -> None:
    pytester.makepyfile(test_policy=POLICY)
    result = pytester.runpytest_subprocess("-rs")
    result.assert_outcomes(passed=1, skipped=1)
    result.stdout.fnmatch_lines(["*SKIP*renderer*is not llvmpipe*pass scene=, renderer= and size=*"])


def test_update_mode_refuses_other_renderers(pytester: pytest.Pytester) -> None:
    pytester.makepyfile(test_policy=POLICY.replace("def test_skipped_without_scene", "def _unused"))
    result = pytester.runpytest_subprocess("--pgl-update-goldens")
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*refusing to write*goldens are made on llvmpipe*"])
    assert not (pytester.path / "goldens").exists()


# In-process unit checks (no GL context is created).


def test_renderer_is_reference() -> None:
    assert renderer_is_reference(SimpleNamespace(info={"GL_RENDERER": "llvmpipe (LLVM 15.0.6, 256 bits)"}))
    assert not renderer_is_reference(SimpleNamespace(info={"GL_RENDERER": "NVIDIA H100/PCIe/SSE2"}))
    assert not renderer_is_reference(SimpleNamespace(info={}))


def test_sanitise() -> None:
    assert _sanitise("tests/test_a.py::test_b[x-1/2]") == "tests_test_a.py_test_b_x-1_2"
    long = _sanitise("t.py::test_" + "x" * 300)
    assert len(long) <= 120 and long != _sanitise("t.py::test_" + "x" * 299 + "y")


@pytest.mark.parametrize("image", [np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4, 4), np.float32), [[0]]])
def test_check_rejects_non_rgba8(pgl_golden: pytest_plugin.GoldenChecker, tmp_path: Path, image: object) -> None:
    with pytest.raises(ValueError, match=r"\(H, W, 4\) uint8"):
        pgl_golden.check("x", image, directory=tmp_path)  # type: ignore[arg-type]
