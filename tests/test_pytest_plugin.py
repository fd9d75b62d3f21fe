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
SIZE = tuple(int(v) for v in os.environ.get("PGL_SIZE", "48x32").split("x"))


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
    assert outcome.report.passed and outcome.report.covered_pixels > 0


def test_skipped_without_scene(pgl_golden):
    image = Renderer(create_context()).render(load_scene(), SIZE, "f1").color
    pgl_golden.check("default", image, directory=GOLDENS)
    raise AssertionError("not reached: the check skips")
'''

# Two checks in one test, on plain arrays: the test has no GL context, so the plugin makes its own.
TWO_CHECKS = '''
from pathlib import Path

import numpy as np
import pytest


def test_two(pgl_golden):
    image = np.full((4, 6, 4), 200, np.uint8)
    with pytest.raises(pytest.fail.Exception):
        pgl_golden.check("one", image, directory=Path(__file__).parent / "goldens")
    pgl_golden.check("two", image, directory=Path(__file__).parent / "goldens")
'''

# A check without renderer= between two renders with the test's own context.
OWN_CONTEXT = '''
from pathlib import Path

import moderngl
import numpy as np

from pygl_lighting.gl import Renderer, create_context
from pygl_lighting.scene_file import load_scene


def test_own_context(pgl_golden):
    ctx = create_context()
    renderer, scene = Renderer(ctx), load_scene()
    before = renderer.render(scene, (48, 32), "f1").color.copy()
    outcome = pgl_golden.check("default", before, directory=Path(__file__).parent / "goldens")
    assert outcome.mode == ("written" if pgl_golden.update else "golden")
    assert moderngl.get_context() is ctx  # the plugin used the test's context and made none
    after = renderer.render(scene, (48, 32), "f1").color
    assert ctx.error == "GL_NO_ERROR"
    assert np.array_equal(before, after)
'''

ARTIFACTS = ("actual.png", "expected.png", "diff.png", "triptych.png", "report.json")


@pytest.fixture
def inner(pytester: pytest.Pytester) -> pytest.Pytester:
    pytester.makepyfile(test_inner=INNER)
    return pytester


def golden_of(pytester: pytest.Pytester) -> Path:
    return pytester.path / "goldens" / "default.png"


def artifacts_of(pytester: pytest.Pytester) -> Path:
    """The inner test_render's folder for its "default" check, under the default --pgl-artifacts."""
    return pytester.path / "artifacts" / "pgl" / "test_inner.py_test_render" / "default"


def fail_with_all_artifacts(inner: pytest.Pytester, monkeypatch: pytest.MonkeyPatch) -> Path:
    """Write the golden, then fail against it with a changed render; returns the artifacts folder."""
    inner.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=1)
    monkeypatch.setenv("PGL_BUMP", "10")
    inner.runpytest_subprocess().assert_outcomes(failed=1)
    folder = artifacts_of(inner)
    assert sorted(path.name for path in folder.iterdir()) == sorted(ARTIFACTS)
    return folder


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
    folder = base / "test_inner.py_test_render" / "default"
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
        assert triptych.size == (3 * 48, 14 + 32)  # the panels under their captions
    expected = np.asarray(Image.open(folder / "expected.png"))
    assert np.array_equal(expected, np.asarray(Image.open(golden_of(inner))))
    actual = np.asarray(Image.open(folder / "actual.png"))
    assert int(np.abs(actual.astype(int) - expected).max()) == 10


def test_a_passing_run_removes_the_artifacts_of_a_failing_one(inner: pytest.Pytester,
                                                              monkeypatch: pytest.MonkeyPatch) -> None:
    folder = fail_with_all_artifacts(inner, monkeypatch)
    monkeypatch.delenv("PGL_BUMP")
    inner.runpytest_subprocess().assert_outcomes(passed=1)
    assert not folder.parent.exists()  # the check's folder and the then empty test folder


def test_a_passing_run_keeps_the_users_files(inner: pytest.Pytester, monkeypatch: pytest.MonkeyPatch) -> None:
    folder = fail_with_all_artifacts(inner, monkeypatch)
    (folder / "notes.txt").write_text("mine\n")
    monkeypatch.delenv("PGL_BUMP")
    inner.runpytest_subprocess().assert_outcomes(passed=1)
    assert [path.name for path in folder.iterdir()] == ["notes.txt"]


def test_a_second_failure_leaves_no_stale_files(inner: pytest.Pytester, monkeypatch: pytest.MonkeyPatch) -> None:
    folder = fail_with_all_artifacts(inner, monkeypatch)
    monkeypatch.setenv("PGL_SIZE", "40x30")  # a size mismatch writes only actual.png and expected.png
    result = inner.runpytest_subprocess()
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*--pgl-update-goldens if the new size is intended*"])
    assert sorted(path.name for path in folder.iterdir()) == ["actual.png", "expected.png"]
    with Image.open(folder / "actual.png") as actual:
        assert actual.size == (40, 30)


def test_two_checks_in_one_test_keep_separate_artifacts(pytester: pytest.Pytester) -> None:
    pytester.makepyfile(test_two=TWO_CHECKS)
    goldens = {"one": np.zeros((4, 6, 4), np.uint8), "two": np.full((4, 6, 4), 100, np.uint8)}
    (pytester.path / "goldens").mkdir()
    for name, image in goldens.items():
        Image.fromarray(image, "RGBA").save(pytester.path / "goldens" / f"{name}.png")
    pytester.runpytest_subprocess().assert_outcomes(failed=1)
    for name, image in goldens.items():
        folder = pytester.path / "artifacts" / "pgl" / "test_two.py_test_two" / name
        assert sorted(path.name for path in folder.iterdir()) == sorted(ARTIFACTS), name
        assert np.array_equal(np.asarray(Image.open(folder / "expected.png")), image), name


def test_check_without_renderer_leaves_the_tests_context_current(pytester: pytest.Pytester) -> None:
    pytester.makepyfile(test_own=OWN_CONTEXT)
    pytester.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=1)
    pytester.runpytest_subprocess().assert_outcomes(passed=1)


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


# No directory=: the goldens go to goldens/ beside the test file (here in a subfolder of the rootdir).
DEFAULT_DIRECTORY = '''
import numpy as np


def test_default_directory(pgl_golden):
    outcome = pgl_golden.check("plain", np.full((4, 6, 4), 200, np.uint8))
    assert outcome.golden == pgl_golden.default_directory / "plain.png"
'''

# A float render against the golden: written rounded to 8 bits, compared as it is.
FLOAT_RENDER = '''
import os

import numpy as np
import pytest

from pygl_lighting import Tolerance
from pygl_lighting.gl import Renderer, create_context
from pygl_lighting.scene_file import load_scene


def test_float_render(pgl_golden):
    renderer = Renderer(create_context())
    dtype = os.environ["PGL_DTYPE"]
    image = renderer.render(load_scene(), (48, 32), dtype).color.copy()
    if os.environ.get("PGL_NAN"):
        image[3, 4, 0] = np.nan
    tolerance = Tolerance(threshold=0.5 / 255, reason="a float render is within half an LSB of its rounding")
    outcome = pgl_golden.check("default", image, tolerance=tolerance if dtype == "f4" else None)
    assert outcome.mode == ("written" if pgl_golden.update else "golden")
'''

# The tolerance from ``pygl_lighting`` reaches the oracle comparison that replaces the golden one.
STRICT_ORACLE = POLICY.split("def test_oracle_instead")[0] + '''
from pygl_lighting import Tolerance


def test_strict_tolerance_reaches_the_oracle(pgl_golden):
    renderer = Renderer(create_context())
    scene = load_scene()
    image = renderer.render(scene, SIZE, "f1").color
    exact = Tolerance(threshold=0.0, max_abs=0.0, reason="no float32 error at all: must fail")
    pgl_golden.check("default", image, tolerance=exact, scene=scene, renderer=renderer, size=SIZE)
'''

# Two tests write one golden: the summary says so.
SAME_NAME = '''
import numpy as np


def test_one(pgl_golden):
    pgl_golden.check("same", np.zeros((4, 6, 4), np.uint8))


def test_two(pgl_golden):
    pgl_golden.check("same", np.full((4, 6, 4), 9, np.uint8))
'''

# Run with -n 2: the project's conftest (one context per worker), one golden and artifact folder per test.
PARALLEL = '''
import os
from pathlib import Path

import pytest

from pygl_lighting.scene_file import load_scene

SIZES = [(48, 32), (40, 30), (32, 24), (24, 16)]


@pytest.mark.parametrize("size", SIZES, ids=lambda size: f"{size[0]}x{size[1]}")
def test_render(renderer, pgl_golden, size):
    image = renderer.render(load_scene(), size, "f1").color.copy()
    image[5, 7, 1] ^= int(os.environ.get("PGL_FLIP_BITS", "0"))
    Path(f"worker_{size[0]}x{size[1]}.txt").write_text(f"{os.environ['PYTEST_XDIST_WORKER']} {os.getpid()}")
    pgl_golden.check(f"default_{size[0]}x{size[1]}", image)
'''


def test_default_directory_is_goldens_beside_the_test_file(pytester: pytest.Pytester) -> None:
    pytester.mkpydir("sub")
    (pytester.path / "sub" / "test_default.py").write_text(DEFAULT_DIRECTORY)
    pytester.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=1)
    assert (pytester.path / "sub" / "goldens" / "plain.png").is_file()
    assert not (pytester.path / "goldens").exists()
    pytester.runpytest_subprocess().assert_outcomes(passed=1)


@pytest.mark.parametrize("golden_from", ["f1", "f4"])
def test_float_render_is_checked_against_the_golden(pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch,
                                                    golden_from: str) -> None:
    pytester.makepyfile(test_float=FLOAT_RENDER)
    monkeypatch.setenv("PGL_DTYPE", golden_from)
    pytester.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=1)
    with Image.open(pytester.path / "goldens" / "default.png") as golden:
        assert golden.mode == "RGBA" and golden.size == (48, 32)
    monkeypatch.setenv("PGL_DTYPE", "f4")
    pytester.runpytest_subprocess().assert_outcomes(passed=1)


def test_a_golden_is_not_written_from_nan(pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch) -> None:
    pytester.makepyfile(test_float=FLOAT_RENDER)
    monkeypatch.setenv("PGL_DTYPE", "f4")
    monkeypatch.setenv("PGL_NAN", "1")
    result = pytester.runpytest_subprocess("--pgl-update-goldens")
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*refusing to write*: the image holds 1 NaN/Inf value(s)*"])
    assert not (pytester.path / "goldens").exists()


def test_the_tolerance_reaches_the_oracle_comparison(pytester: pytest.Pytester) -> None:
    pytester.makepyfile(test_strict=STRICT_ORACLE)
    result = pytester.runpytest_subprocess()
    result.assert_outcomes(failed=1)
    result.stdout.fnmatch_lines(["*differs from the oracle*", "*pixels > 0e+00*",
                                 "*tolerance reason*no float32 error at all*", "FAIL"])


def test_two_tests_writing_one_golden_are_named_in_the_summary(pytester: pytest.Pytester) -> None:
    pytester.makepyfile(test_same=SAME_NAME)
    result = pytester.runpytest_subprocess("--pgl-update-goldens")
    result.assert_outcomes(passed=2)
    result.stdout.fnmatch_lines(["*wrote 1 golden(s)*", "*same.png was written by 2 checks*test_one*test_two*"])


def test_parallel_workers_keep_their_contexts_goldens_and_artifacts_apart(pytester: pytest.Pytester,
                                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    pytester.makeconftest((Path(__file__).parent / "conftest.py").read_text(encoding="utf-8"))
    pytester.makepyfile(test_parallel=PARALLEL)
    sizes = [(48, 32), (40, 30), (32, 24), (24, 16)]
    names = [f"default_{width}x{height}" for width, height in sizes]

    written = pytester.runpytest_subprocess("-n", "2", "--pgl-update-goldens")
    written.assert_outcomes(passed=4)
    written.stdout.fnmatch_lines(["*wrote 4 golden(s)*"])  # gathered from both workers
    assert "was written by" not in written.stdout.str()
    assert sorted(path.name for path in (pytester.path / "goldens").iterdir()) == sorted(f"{n}.png" for n in names)
    workers = {path.read_text() for path in pytester.path.glob("worker_*.txt")}
    assert len({worker.split()[0] for worker in workers}) == 2  # both workers rendered, each in its process
    assert len({worker.split()[1] for worker in workers}) == 2

    pytester.runpytest_subprocess("-n", "2").assert_outcomes(passed=4)
    assert not (pytester.path / "artifacts").exists()

    monkeypatch.setenv("PGL_FLIP_BITS", "16")
    pytester.runpytest_subprocess("-n", "2", "--pgl-generate-summary=html").assert_outcomes(failed=4)
    summary = (pytester.path / "artifacts" / "pgl" / "summary.html").read_text()
    assert "4 failed check(s)" in summary  # gathered from both workers
    for (width, height), name in zip(sizes, names):
        assert f"test_parallel.py::test_render[{width}x{height}]" in summary
        folder = pytester.path / "artifacts" / "pgl" / f"test_parallel.py_test_render_{width}x{height}" / name
        assert sorted(path.name for path in folder.iterdir()) == sorted(ARTIFACTS), name
        report = json.loads((folder / "report.json").read_text())
        assert report["size"] == [width, height] and report["bad_pixels"] == 1, name


# In-process unit checks (no GL context is created).


def test_renderer_is_reference() -> None:
    assert renderer_is_reference(SimpleNamespace(info={"GL_RENDERER": "llvmpipe (LLVM 15.0.6, 256 bits)"}))
    assert not renderer_is_reference(SimpleNamespace(info={"GL_RENDERER": "NVIDIA H100/PCIe/SSE2"}))
    assert not renderer_is_reference(SimpleNamespace(info={}))


def test_no_private_moderngl_api() -> None:
    assert "_store" not in Path(pytest_plugin.__file__).read_text(encoding="utf-8")


def test_sanitise() -> None:
    assert _sanitise("tests/test_a.py::test_b[x-1/2]") == "tests_test_a.py_test_b_x-1_2"
    long = _sanitise("t.py::test_" + "x" * 300)
    assert len(long) <= 120 and long != _sanitise("t.py::test_" + "x" * 299 + "y")


@pytest.mark.parametrize("image", [np.zeros((4, 4, 3), np.uint8), np.zeros((4, 4, 4), np.int32), [[0]]])
def test_check_rejects_what_is_not_rgba(pgl_golden: pytest_plugin.GoldenChecker, tmp_path: Path, image: object) -> None:
    with pytest.raises(ValueError, match=r"\(H, W, 4\) RGBA array, uint8 or float"):
        pgl_golden.check("x", image, directory=tmp_path)  # type: ignore[arg-type]


# pytest-regressions' and pytest-mpl's conventions: an unnamed check takes the test's id.
CONVENTIONS = '''
import os

import numpy as np
import pytest

VALUE = int(os.environ.get("PGL_VALUE", "200"))


@pytest.mark.parametrize("size", [(4, 6)])
def test_unnamed(pgl_golden, size):
    pgl_golden.check(np.full((*size, 4), VALUE, np.uint8))


def test_twice(pgl_golden):
    pgl_golden.check(np.full((4, 6, 4), VALUE, np.uint8))
    with pytest.raises(ValueError, match="name the checks"):
        pgl_golden.check(np.full((4, 6, 4), VALUE, np.uint8))
'''
DEFAULT_NAMES = ("test_conventions_test_unnamed_size0.png", "test_conventions_test_twice.png")


@pytest.fixture
def conventions(pytester: pytest.Pytester) -> pytest.Pytester:
    pytester.makepyfile(test_conventions=CONVENTIONS)
    return pytester


def test_an_unnamed_check_is_named_after_the_test(conventions: pytest.Pytester) -> None:
    conventions.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=2)
    assert sorted(path.name for path in (conventions.path / "goldens").iterdir()) == sorted(DEFAULT_NAMES)
    conventions.runpytest_subprocess().assert_outcomes(passed=2)


def test_the_baseline_dir_option_and_ini_say_where_the_goldens_are(conventions: pytest.Pytester) -> None:
    conventions.runpytest_subprocess("--pgl-update-goldens", "--pgl-baseline-dir", "base").assert_outcomes(passed=2)
    assert sorted(path.name for path in (conventions.path / "base").iterdir()) == sorted(DEFAULT_NAMES)
    assert not (conventions.path / "goldens").exists()
    conventions.runpytest_subprocess("--pgl-baseline-dir", "base").assert_outcomes(passed=2)
    conventions.runpytest_subprocess().assert_outcomes(failed=2)  # not in goldens/
    conventions.makeini("[pytest]\npgl_baseline_dir = base\n")
    conventions.runpytest_subprocess().assert_outcomes(passed=2)


def test_write_missing_writes_only_the_missing_goldens(conventions: pytest.Pytester,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    result = conventions.runpytest_subprocess("--pgl-write-missing")
    result.assert_outcomes(passed=2)
    assert "wrote 2 golden(s)" in result.stdout.str()
    golden = conventions.path / "goldens" / DEFAULT_NAMES[0]
    before = golden.read_bytes()
    monkeypatch.setenv("PGL_VALUE", "100")
    conventions.runpytest_subprocess("--pgl-write-missing").assert_outcomes(failed=2)  # compared, not rewritten
    assert golden.read_bytes() == before


def test_the_html_summary_shows_every_failed_check(conventions: pytest.Pytester,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    conventions.runpytest_subprocess("--pgl-update-goldens").assert_outcomes(passed=2)
    (conventions.path / "goldens" / DEFAULT_NAMES[1]).unlink()  # a missing golden fails too
    monkeypatch.setenv("PGL_VALUE", "100")
    result = conventions.runpytest_subprocess("--pgl-generate-summary=html")
    result.assert_outcomes(failed=2)
    artifacts = conventions.path / "artifacts" / "pgl"
    page = (artifacts / "summary.html").read_text()
    assert f"summary of 2 failed check(s): {artifacts / 'summary.html'}" in result.stdout.str()
    assert "test_conventions.py::test_unnamed[size0]" in page and "does not exist" in page
    triptych = "test_conventions.py_test_unnamed_size0/test_conventions_test_unnamed_size0/triptych.png"
    assert f'<img src="{triptych}"' in page and (artifacts / triptych).is_file()
    assert "max abs error" in page or "bad pixels" in page  # the report
