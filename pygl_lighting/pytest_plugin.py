"""A pytest plugin to check renders against golden PNGs: the ``pgl_golden`` fixture.

Installed with pygl_lighting (entry point ``pytest11``), so any test run in the environment has it::

    def test_default_scene(pgl_golden):
        renderer = Renderer(create_context())
        scene, size = load_scene(), (48, 32)
        image = renderer.render(scene, size, "f1").color
        pgl_golden.check("default", image, scene=scene, renderer=renderer, size=size)

``check(name, image, *, directory=None, tolerance=Tolerance(), scene=None, renderer=None, size=None)``
compares ``image`` with the golden ``directory / f"{name}.png"`` using
:func:`pygl_lighting.testing.compare_images`. ``check(image, ...)`` names the golden after the
test, as pytest-regressions and pytest-mpl do: ``default_name``, the test's id without its folder
(``tests/test_x.py::test_y[a]`` gives ``test_x_test_y_a``), once a test (a second unnamed check
is a ValueError). ``directory`` defaults to ``--pgl-baseline-dir DIR`` (or the ini option
``pgl_baseline_dir``; relative to the rootdir), else ``goldens/`` beside the test's file (as
pytest-mpl defaults its baseline directory). ``image`` is an (H, W, 4) RGBA array,
uint8 or float in [0, 1] (a float render is compared as it is, and written to the golden rounded
to 8 bits as GL rounds; a golden cannot be written from NaN or Inf). ``tolerance`` is the
:class:`pygl_lighting.Tolerance` that ``pygl-lighting check`` and ``diff`` take too: the golden
comparison reads its ``threshold`` and ``allowed_bad_pixels``, the oracle comparison (below) all of it.

**Options.** ``--pgl-update-goldens`` writes (or rewrites) the goldens instead of comparing them;
``--pgl-write-missing`` writes only the goldens that do not exist yet (those checks pass) and
compares the others; the files written are listed at the end of the run. Without either, a
missing golden fails its check. ``--pgl-generate-summary=html`` writes ``summary.html`` in the
artifacts folder at the end of the run: each failed check's test, golden, message and images,
linked relative to the page (the failures of every xdist worker gathered). ``--pgl-artifacts DIR``
is where failures leave their evidence (default ``artifacts/pgl`` under the pytest rootdir): one
folder per check,
``<node id>/<name>/`` (both sanitised, so two checks in one test keep theirs apart), holding
``actual.png``, ``expected.png``, ``diff.png`` (the signed heatmap), ``triptych.png``
(actual | expected | diff, each panel captioned) and ``report.json``; a size mismatch writes only
the first two. Each check owns its folder: it first removes what an earlier run left there (only
those files; the folder goes too unless it holds files of yours), so after a pass there is nothing,
and after a failure only this run's evidence.

**Parallel runs (pytest-xdist).** ``pytest -n auto`` works: each worker is a process of its own, so
each makes its own GL context (take it in a session-scoped fixture, as this project's
``tests/conftest.py`` does), and the plugin's state is per worker. Nothing is shared that two
workers could write at once: the artifact folders are per test (node ids are unique, and a test runs
on one worker), goldens are written to a temporary file and renamed into place (a write that is
interrupted or races another never leaves half a PNG), and the workers' lists of written goldens are
gathered into the one summary at the end, which also names any golden that more than one test wrote
(the last write wins: give the checks different names). It needs pytest-xdist (in this project's
``test`` extra).

**Policy: goldens are compared only on Mesa llvmpipe.** Goldens are made on llvmpipe, and other
drivers (GPU vendors, other Mesa drivers) legitimately round differently, so their renders differ
from the goldens in the last bit or so: a tight golden comparison there would fail for no fault of
the shaders, and a loose one would hide real regressions. The float64 oracle, on the other hand,
holds on any driver (it accounts for float32 error per pixel). So:

* the renderer is llvmpipe (``GL_RENDERER`` contains "llvmpipe", see :func:`renderer_is_reference`):
  the image is compared with the golden at the given tolerance (default 1 LSB, no bad pixel);
* any other renderer, with ``scene``, ``renderer`` and ``size`` given: the golden comparison is
  replaced by the oracle comparison (:func:`pygl_lighting.verify.check_scene`, with the same
  tolerance), which must pass;
* any other renderer without them: the check is skipped (``pytest.skip``), saying why;
* ``--pgl-update-goldens`` on any other renderer fails: goldens must be made on llvmpipe (Mesa
  gives llvmpipe with ``LIBGL_ALWAYS_SOFTWARE=1``).

The GL context whose renderer decides is ``renderer.ctx`` when a renderer is given. Otherwise it is
``moderngl.get_context()`` at the first such check, kept for the session (only its ``GL_RENDERER``
is read): the context moderngl created last (the test's own, typically) or, when moderngl has none,
the GL context current on this thread. Only when there is no context at all does the plugin create
one, with :func:`pygl_lighting.gl.create_context`: a new context is made current, so creating one
beside the test's would break the test's later renders with its own context.
"""

from __future__ import annotations

import hashlib
import html
import re
import shutil
from collections import Counter
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING, Any, NoReturn, overload

import pytest

from .writing import write_atomically

if TYPE_CHECKING:  # the heavy imports (NumPy, moderngl) wait until a check runs
    import moderngl
    import numpy as np

    from .gl import Renderer
    from .model import Scene
    from .verdict import Report, Tolerance

__all__ = ["GoldenChecker", "GoldenOutcome", "renderer_is_reference"]

REFERENCE_RENDERER = "llvmpipe"
UPDATE_OPTION = "--pgl-update-goldens"
WRITE_MISSING_OPTION = "--pgl-write-missing"
SUMMARY_FILE = "summary.html"  # --pgl-generate-summary=html, in the artifacts folder
ARTIFACT_FILES = ("actual.png", "expected.png", "diff.png", "triptych.png", "report.json")
GOLDENS_DIR = "goldens"  # the default directory, beside the test's file
_WORKER_OUTPUT = "pgl_written"  # an xdist worker's written goldens, sent to the controller
_WORKER_FAILURES = "pgl_failures"  # and its failed checks, for the summary


def renderer_is_reference(ctx: moderngl.Context) -> bool:
    """True when ``ctx`` is the renderer the goldens are made on (Mesa llvmpipe)."""
    return REFERENCE_RENDERER in str(ctx.info.get("GL_RENDERER", ""))


@dataclass(frozen=True)
class GoldenOutcome:
    """What a check did: ``mode`` is "written" (update mode), "golden" (compared with the golden)
    or "oracle" (compared with the oracle instead); ``report`` is the comparison's
    :class:`~pygl_lighting.verdict.Report` (a DiffReport or an OracleReport), None when written."""

    mode: str
    golden: Path
    report: Report | None = None


@dataclass(frozen=True)
class Failure:
    """A failed check, for the HTML summary: the test, the check's name, its golden, what it said,
    and its evidence (files in the artifacts folder; none when the golden is missing)."""

    nodeid: str
    name: str
    golden: str
    message: str
    files: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        return {"nodeid": self.nodeid, "name": self.name, "golden": self.golden, "message": self.message,
                "files": list(self.files)}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Failure:
        return cls(data["nodeid"], data["name"], data["golden"], data["message"], tuple(data["files"]))


def write_summary(artifacts: Path, failures: list[Failure]) -> Path:
    """``artifacts / SUMMARY_FILE``: a page with each failed check's test, golden, message and
    images (linked relative to the page, so the folder can be published as it is)."""
    def link(file: str) -> str:
        relative = html.escape(Path(file).relative_to(artifacts).as_posix()) if Path(file).is_relative_to(
            artifacts) else html.escape(Path(file).as_uri())
        name = html.escape(Path(file).name)
        if file.endswith("triptych.png"):
            return f'<a href="{relative}"><img src="{relative}" alt="{name}" style="max-width:100%"></a>'
        return f'<a href="{relative}">{name}</a>'

    sections = [f"<section><h2>{html.escape(f.nodeid)} &mdash; {html.escape(f.name)}</h2>"
                f"<p>golden <code>{html.escape(f.golden)}</code></p><pre>{html.escape(f.message)}</pre>"
                f"<p>{' '.join(link(file) for file in f.files)}</p></section>" for f in failures]
    page = ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>pgl_golden: failed checks</title></head>"
            f"<body><h1>pgl_golden: {len(failures)} failed check(s)</h1>{''.join(sections) or '<p>none</p>'}"
            "</body></html>\n")
    path = artifacts / SUMMARY_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, lambda temporary: temporary.write_text(page, encoding="utf-8"))
    return path


class _SessionState:
    """Per-run state, kept in the config's stash."""

    def __init__(self, config: pytest.Config) -> None:
        self.update: bool = bool(config.getoption("pgl_update_goldens"))
        self.write_missing: bool = bool(config.getoption("pgl_write_missing"))
        option = config.getoption("pgl_artifacts")
        self.artifacts: Path = Path(option).absolute() if option else config.rootpath / "artifacts" / "pgl"
        baseline = config.getoption("pgl_baseline_dir") or config.getini("pgl_baseline_dir")
        self.baseline: Path | None = config.rootpath / baseline if baseline else None  # absolute stays absolute
        self.summary: str | None = config.getoption("pgl_generate_summary")
        self.written: list[tuple[Path, str]] = []  # (golden, node id of the test that wrote it)
        self.failures: list[Failure] = []
        self._ctx: Any = None

    def context(self, renderer: Any) -> moderngl.Context:
        if renderer is not None:
            return renderer.ctx
        if self._ctx is None:
            import moderngl

            try:
                ctx = moderngl.get_context()
            except RuntimeError:  # moderngl has no context and none is current: nothing to take over
                from .gl import create_context

                ctx = create_context()
            _ = ctx.info  # read now, while it is current (moderngl caches it)
            self._ctx = ctx
        return self._ctx


_STATE = pytest.StashKey[_SessionState]()


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("pygl_lighting", "pygl_lighting golden images")
    group.addoption(UPDATE_OPTION, action="store_true", dest="pgl_update_goldens", default=False,
                    help="write (or rewrite) the pgl_golden goldens instead of comparing with them")
    group.addoption(WRITE_MISSING_OPTION, action="store_true", dest="pgl_write_missing", default=False,
                    help="write the pgl_golden goldens that do not exist yet (and pass those checks); compare the "
                         "others as usual")
    group.addoption("--pgl-artifacts", dest="pgl_artifacts", default=None, metavar="DIR",
                    help="where failed pgl_golden checks write their images and report "
                         "(default: artifacts/pgl under the rootdir)")
    group.addoption("--pgl-baseline-dir", dest="pgl_baseline_dir", default=None, metavar="DIR",
                    help="where the goldens are (relative to the rootdir), instead of goldens/ beside each test "
                         "file; a check's directory= still wins (ini: pgl_baseline_dir)")
    group.addoption("--pgl-generate-summary", dest="pgl_generate_summary", choices=("html",), default=None,
                    help=f"html: write {SUMMARY_FILE} in the artifacts folder, a page of every failed check with "
                         "its images and report")
    parser.addini("pgl_baseline_dir", "where the pgl_golden goldens are (relative to the rootdir)", default="")


def pytest_configure(config: pytest.Config) -> None:
    config.stash[_STATE] = _SessionState(config)


def pytest_sessionfinish(session: pytest.Session) -> None:
    """On an xdist worker: hand the goldens it wrote to the controller, which prints the summary."""
    workeroutput = getattr(session.config, "workeroutput", None)
    state = session.config.stash.get(_STATE, None)
    if workeroutput is not None and state is not None:
        workeroutput[_WORKER_OUTPUT] = [(str(path), nodeid) for path, nodeid in state.written]
        workeroutput[_WORKER_FAILURES] = [failure.to_json() for failure in state.failures]


@pytest.hookimpl(optionalhook=True)  # an xdist hook: known only where pytest-xdist is installed
def pytest_testnodedown(node: Any, error: Any) -> None:
    state = node.config.stash.get(_STATE, None)
    output = getattr(node, "workeroutput", {})  # a worker that crashed sent nothing
    if state is not None:
        state.written += [(Path(path), nodeid) for path, nodeid in output.get(_WORKER_OUTPUT, [])]
        state.failures += [Failure.from_json(data) for data in output.get(_WORKER_FAILURES, [])]


def pytest_terminal_summary(terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
    state = config.stash.get(_STATE, None)
    if state is None or getattr(config, "workerinput", None) is not None:  # the controller reports for all
        return
    if state.summary == "html":
        page = write_summary(state.artifacts, state.failures)
        terminalreporter.section("pgl_golden")
        terminalreporter.write_line(f"summary of {len(state.failures)} failed check(s): {page}")
    if not state.written:
        return
    writes = Counter(path for path, _ in state.written)
    terminalreporter.section("pgl_golden")
    terminalreporter.write_line(f"wrote {len(writes)} golden(s):")
    for path in sorted(writes):
        terminalreporter.write_line(f"  {path}")
    for path in sorted(path for path, count in writes.items() if count > 1):
        tests = ", ".join(sorted(nodeid for written, nodeid in state.written if written == path))
        terminalreporter.write_line(f"warning: {path} was written by {writes[path]} checks ({tests}); the last "
                                    "write wins: give the checks different names", yellow=True)


def _sanitise(nodeid: str) -> str:
    name = re.sub(r"[^\w.-]+", "_", nodeid).strip("_.") or "test"
    if len(name) > 120:  # keep paths short; the hash keeps long ids apart
        name = name[:100] + "_" + hashlib.sha1(nodeid.encode()).hexdigest()[:12]
    return name


class GoldenChecker:
    """The ``pgl_golden`` fixture's value; see the module docstring."""

    def __init__(self, state: _SessionState, nodeid: str, test_file: Path) -> None:
        self._state = state
        self.nodeid = nodeid
        self.default_directory = state.baseline or test_file.parent / GOLDENS_DIR
        # the test's id without its folder: unique among the tests whose goldens share a folder
        self.default_name = _sanitise(f"{test_file.stem}::{nodeid.split('::', 1)[-1]}")
        self._default_name_used = False

    @property
    def update(self) -> bool:
        """True with --pgl-update-goldens."""
        return self._state.update

    @property
    def artifacts_dir(self) -> Path:
        """This test's artifacts folder; each check's failure artifacts go in ``artifacts_dir / name``
        (sanitised)."""
        return self._state.artifacts / _sanitise(self.nodeid)

    def _artifacts_of(self, name: str) -> Path:
        return self.artifacts_dir / _sanitise(name)

    def _clear_artifacts(self, name: str) -> None:
        """Remove what an earlier run of this check left: our files only, then the folders if empty."""
        out = self._artifacts_of(name)
        for file in ARTIFACT_FILES:
            (out / file).unlink(missing_ok=True)
        for folder in (out, out.parent):
            if folder.is_dir() and not any(folder.iterdir()):
                folder.rmdir()

    @overload
    def check(self, name: str, image: np.ndarray, *, directory: str | Path | None = None,
              tolerance: Tolerance | None = None, scene: Scene | None = None, renderer: Renderer | None = None,
              size: tuple[int, int] | None = None) -> GoldenOutcome: ...

    @overload
    def check(self, name: np.ndarray, image: None = None, *, directory: str | Path | None = None,
              tolerance: Tolerance | None = None, scene: Scene | None = None, renderer: Renderer | None = None,
              size: tuple[int, int] | None = None) -> GoldenOutcome: ...

    def check(
        self,
        name: str | np.ndarray,
        image: np.ndarray | None = None,
        *,
        directory: str | Path | None = None,
        tolerance: Tolerance | None = None,
        scene: Scene | None = None,
        renderer: Renderer | None = None,
        size: tuple[int, int] | None = None,
    ) -> GoldenOutcome:
        """Check ``image`` (RGBA, uint8 or float) against ``directory / f"{name}.png"`` (or the
        oracle); fails the test with the report and the artifact paths when they differ.
        ``check(image)`` names the golden ``default_name`` (from the test's id; once a test).
        ``directory`` defaults to --pgl-baseline-dir, else ``goldens/`` beside the test's file,
        ``tolerance`` to ``Tolerance()`` (1 LSB, no bad pixel)."""
        import numpy as np

        from .verdict import Tolerance

        if image is None and not isinstance(name, str):
            if self._default_name_used:
                raise ValueError(f"pgl_golden.check: a second check(image) in {self.nodeid} would reuse the golden "
                                 f"{self.default_name!r}: name the checks, check(name, image)")
            self._default_name_used = True
            image, name = name, self.default_name
        if not isinstance(name, str):
            raise ValueError(f"pgl_golden.check: name must be a str, got {type(name).__name__}")

        tolerance = Tolerance() if tolerance is None else tolerance
        if not (isinstance(image, np.ndarray) and (image.dtype == np.uint8 or image.dtype.kind == "f")
                and image.ndim == 3 and image.shape[-1] == 4):
            raise ValueError("pgl_golden.check: image must be an (H, W, 4) RGBA array, uint8 or float, got "
                             + (f"{image.dtype} {image.shape}" if isinstance(image, np.ndarray)
                                else type(image).__name__))
        golden = (self.default_directory if directory is None else Path(directory)) / f"{name}.png"
        self._clear_artifacts(name)
        ctx = self._state.context(renderer)
        renderer_name = str(ctx.info.get("GL_RENDERER", "?"))
        reference = renderer_is_reference(ctx)

        if self.update or (self._state.write_missing and not golden.is_file()):
            if not reference:
                pytest.fail(f"pgl_golden: refusing to write {golden} on renderer {renderer_name!r}: goldens "
                            f"are made on {REFERENCE_RENDERER} (Mesa: LIBGL_ALWAYS_SOFTWARE=1)", pytrace=False)
            if nonfinite := int((~np.isfinite(image)).sum()):
                pytest.fail(f"pgl_golden: refusing to write {golden}: the image holds {nonfinite} NaN/Inf "
                            "value(s), which a PNG cannot keep", pytrace=False)
            return self._write(golden, image)

        if not reference:
            if scene is None or renderer is None or size is None:
                pytest.skip(f"pgl_golden {name!r}: renderer {renderer_name!r} is not {REFERENCE_RENDERER}, "
                            "where goldens differ in the last bit; pass scene=, renderer= and size= to "
                            "check against the oracle instead")
            return self._oracle(name, golden, scene, renderer, size, tolerance)

        if not golden.is_file():
            self._fail(name, golden, f"pgl_golden: golden {golden} does not exist; run pytest with {UPDATE_OPTION} "
                       f"or {WRITE_MISSING_OPTION} to create it")
        return self._compare(name, golden, image, tolerance)

    def _fail(self, name: str, golden: Path, message: str, files: tuple[Path, ...] = ()) -> NoReturn:
        """Fail the test with ``message``, kept for the HTML summary with the evidence ``files``."""
        self._state.failures.append(Failure(self.nodeid, name, str(golden), message, tuple(map(str, files))))
        pytest.fail(message, pytrace=False)

    # ----------------------------------------------------------------------------------------

    def _write(self, golden: Path, image: np.ndarray) -> GoldenOutcome:
        golden.parent.mkdir(parents=True, exist_ok=True)
        _save_rgba8(golden, image)  # no interrupted or racing write leaves half a PNG
        self._state.written.append((golden, self.nodeid))
        return GoldenOutcome("written", golden)

    def _oracle(self, name: str, golden: Path, scene: Scene, renderer: Renderer, size: tuple[int, int],
                tolerance: Tolerance) -> GoldenOutcome:
        from .verify import check_scene

        report = check_scene(renderer, scene, size, tolerance).report
        if not report.passed:
            self._fail(name, golden, f"pgl_golden {golden.stem!r}: the render differs from the oracle "
                       f"(renderer {renderer.ctx.info.get('GL_RENDERER', '?')!r}, golden comparison "
                       f"replaced by the oracle)\n{report.format()}")
        return GoldenOutcome("oracle", golden, report)

    def _compare(self, name: str, golden: Path, image: np.ndarray, tolerance: Tolerance) -> GoldenOutcome:
        from .errors import ImageMismatchError
        from .image_diff import compare_images, write_heatmap, write_triptych

        out = self._artifacts_of(name)
        try:
            report = compare_images(image, golden, tolerance)
        except ImageMismatchError as exc:
            out.mkdir(parents=True, exist_ok=True)
            _save_rgba8(out / "actual.png", image)
            shutil.copyfile(golden, out / "expected.png")
            self._fail(name, golden, f"pgl_golden {golden.stem!r}: {exc}; run pytest with {UPDATE_OPTION} if the "
                       f"new size is intended\nartifacts:\n  {out / 'actual.png'}\n  {out / 'expected.png'}",
                       (out / "actual.png", out / "expected.png"))
        if report.passed:
            return GoldenOutcome("golden", golden, report)
        out.mkdir(parents=True, exist_ok=True)
        paths = {Path(file).stem: out / file for file in ARTIFACT_FILES}
        _save_rgba8(paths["actual"], image)
        write_atomically(paths["expected"], partial(shutil.copyfile, golden))
        write_heatmap(paths["diff"], image, golden, tolerance)
        write_triptych(paths["triptych"], image, golden, tolerance)
        write_atomically(paths["report"], lambda path: path.write_text(report.to_json() + "\n", encoding="utf-8"))
        listing = "\n".join(f"  {key:<9} {path}" for key, path in paths.items())
        self._fail(name, golden, f"pgl_golden {golden.stem!r}: the render differs from the golden {golden}\n"
                   f"{report.format()}\nartifacts:\n{listing}", tuple(paths.values()))


def _save_rgba8(path: Path, image: np.ndarray) -> None:
    """``image`` as an RGBA PNG; a float image rounded to 8 bits as GL rounds (NaN as 0)."""
    import numpy as np
    from PIL import Image

    from .verdict import to_rgba8

    pixels = image if image.dtype == np.uint8 else to_rgba8(np.nan_to_num(image, nan=0.0))
    write_atomically(path, lambda temporary: Image.fromarray(np.ascontiguousarray(pixels), "RGBA").save(
        temporary, format="PNG"))


@pytest.fixture
def pgl_golden(request: pytest.FixtureRequest) -> GoldenChecker:
    """Check renders against golden PNGs; see :mod:`pygl_lighting.pytest_plugin`."""
    return GoldenChecker(request.config.stash[_STATE], request.node.nodeid, Path(request.node.path))
