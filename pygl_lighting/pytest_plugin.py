"""A pytest plugin to check renders against golden PNGs: the ``pgl_golden`` fixture.

Installed with pygl_lighting (entry point ``pytest11``), so any test run in the environment has it::

    def test_default_scene(pgl_golden):
        renderer = Renderer(create_context())
        scene, size = load_scene(), (48, 32)
        image = renderer.render(scene, size, "f1").color
        pgl_golden.check("default", image, directory=Path(__file__).parent / "goldens",
                         scene=scene, renderer=renderer, size=size)

``check(name, image, *, directory, tolerance=Tolerance(), scene=None, renderer=None, size=None)``
compares ``image`` ((H, W, 4) uint8 RGBA) with ``directory / f"{name}.png"`` using
:func:`pygl_lighting.testing.compare_images`.

**Options.** ``--pgl-update-goldens`` writes (or rewrites) the goldens instead of comparing them;
the files written are listed at the end of the run. ``--pgl-artifacts DIR`` is where failures leave
their evidence (default ``artifacts/pgl`` under the pytest rootdir): one folder per check,
``<node id>/<name>/`` (both sanitised, so two checks in one test keep theirs apart), holding
``actual.png``, ``expected.png``, ``diff.png`` (the signed heatmap), ``triptych.png``
(actual | expected | diff) and ``report.json``; a size mismatch writes only the first two. Each
check owns its folder: it first removes what an earlier run left there (only those files; the
folder goes too unless it holds files of yours), so after a pass there is nothing, and after a
failure only this run's evidence.

**Policy: goldens are compared only on Mesa llvmpipe.** Goldens are made on llvmpipe, and other
drivers (GPU vendors, other Mesa drivers) legitimately round differently, so their renders differ
from the goldens in the last bit or so: a tight golden comparison there would fail for no fault of
the shaders, and a loose one would hide real regressions. The float64 oracle, on the other hand,
holds on any driver (it accounts for float32 error per pixel). So:

* the renderer is llvmpipe (``GL_RENDERER`` contains "llvmpipe", see :func:`renderer_is_reference`):
  the image is compared with the golden at the given tolerance (default 1 LSB, no bad pixel);
* any other renderer, with ``scene``, ``renderer`` and ``size`` given: the golden comparison is
  replaced by the oracle comparison (:func:`pygl_lighting.verify.check_scene`), which must pass;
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
import re
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:  # the heavy imports (NumPy, moderngl) wait until a check runs
    import moderngl
    import numpy as np

    from .gl import Renderer
    from .model import Scene
    from .testing import Tolerance

__all__ = ["GoldenChecker", "GoldenOutcome", "renderer_is_reference"]

REFERENCE_RENDERER = "llvmpipe"
UPDATE_OPTION = "--pgl-update-goldens"
ARTIFACT_FILES = ("actual.png", "expected.png", "diff.png", "triptych.png", "report.json")


def renderer_is_reference(ctx: "moderngl.Context") -> bool:
    """True when ``ctx`` is the renderer the goldens are made on (Mesa llvmpipe)."""
    return REFERENCE_RENDERER in str(ctx.info.get("GL_RENDERER", ""))


@dataclass(frozen=True)
class GoldenOutcome:
    """What a check did: ``mode`` is "written" (update mode), "golden" (compared with the golden)
    or "oracle" (compared with the oracle instead); ``report`` is the DiffReport (golden), the
    verify.Check (oracle) or None (written)."""

    mode: str
    golden: Path
    report: Any = None


class _SessionState:
    """Per-run state, kept in the config's stash."""

    def __init__(self, config: pytest.Config) -> None:
        self.update: bool = bool(config.getoption("pgl_update_goldens"))
        option = config.getoption("pgl_artifacts")
        self.artifacts: Path = Path(option).absolute() if option else config.rootpath / "artifacts" / "pgl"
        self.written: list[Path] = []
        self._ctx: Any = None

    def context(self, renderer: Any) -> "moderngl.Context":
        if renderer is not None:
            return renderer.ctx
        if self._ctx is None:
            import moderngl

            try:
                ctx = moderngl.get_context()
            except RuntimeError:  # moderngl has no context and none is current: nothing to take over
                from .gl import create_context

                ctx = create_context()
            ctx.info  # read now, while it is current (moderngl caches it)
            self._ctx = ctx
        return self._ctx


_STATE = pytest.StashKey[_SessionState]()


def pytest_addoption(parser: pytest.Parser) -> None:
    group = parser.getgroup("pygl_lighting", "pygl_lighting golden images")
    group.addoption(UPDATE_OPTION, action="store_true", dest="pgl_update_goldens", default=False,
                    help="write (or rewrite) the pgl_golden goldens instead of comparing with them")
    group.addoption("--pgl-artifacts", dest="pgl_artifacts", default=None, metavar="DIR",
                    help="where failed pgl_golden checks write their images and report "
                         "(default: artifacts/pgl under the rootdir)")


def pytest_configure(config: pytest.Config) -> None:
    config.stash[_STATE] = _SessionState(config)


def pytest_terminal_summary(terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
    state = config.stash.get(_STATE, None)
    if state is None or not state.written:
        return
    terminalreporter.section("pgl_golden")
    terminalreporter.write_line(f"wrote {len(state.written)} golden(s):")
    for path in state.written:
        terminalreporter.write_line(f"  {path}")


def _sanitise(nodeid: str) -> str:
    name = re.sub(r"[^\w.-]+", "_", nodeid).strip("_.") or "test"
    if len(name) > 120:  # keep paths short; the hash keeps long ids apart
        name = name[:100] + "_" + hashlib.sha1(nodeid.encode()).hexdigest()[:12]
    return name


class GoldenChecker:
    """The ``pgl_golden`` fixture's value; see the module docstring."""

    def __init__(self, state: _SessionState, nodeid: str) -> None:
        self._state = state
        self.nodeid = nodeid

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

    def check(
        self,
        name: str,
        image: "np.ndarray",
        *,
        directory: str | Path,
        tolerance: "Tolerance | None" = None,
        scene: "Scene | None" = None,
        renderer: "Renderer | None" = None,
        size: tuple[int, int] | None = None,
    ) -> GoldenOutcome:
        """Check ``image`` against ``directory / f"{name}.png"`` (or the oracle); fails the test
        with the report and the artifact paths when they differ. ``tolerance`` defaults to
        ``Tolerance()`` (1 LSB, no bad pixel)."""
        import numpy as np

        from .testing import Tolerance

        tolerance = Tolerance() if tolerance is None else tolerance
        if not (isinstance(image, np.ndarray) and image.dtype == np.uint8 and image.ndim == 3
                and image.shape[-1] == 4):
            raise ValueError("pgl_golden.check: image must be an (H, W, 4) uint8 RGBA array, got "
                             + (f"{image.dtype} {image.shape}" if isinstance(image, np.ndarray)
                                else type(image).__name__))
        golden = Path(directory) / f"{name}.png"
        self._clear_artifacts(name)
        ctx = self._state.context(renderer)
        renderer_name = str(ctx.info.get("GL_RENDERER", "?"))
        reference = renderer_is_reference(ctx)

        if self.update:
            if not reference:
                pytest.fail(f"pgl_golden: refusing to write {golden} on renderer {renderer_name!r}: goldens "
                            f"are made on {REFERENCE_RENDERER} (Mesa: LIBGL_ALWAYS_SOFTWARE=1)", pytrace=False)
            return self._write(golden, image)

        if not reference:
            if scene is None or renderer is None or size is None:
                pytest.skip(f"pgl_golden {name!r}: renderer {renderer_name!r} is not {REFERENCE_RENDERER}, "
                            "where goldens differ in the last bit; pass scene=, renderer= and size= to "
                            "check against the oracle instead")
            return self._oracle(golden, scene, renderer, size)

        if not golden.is_file():
            pytest.fail(f"pgl_golden: golden {golden} does not exist; run pytest with {UPDATE_OPTION} "
                        "to create it", pytrace=False)
        return self._compare(name, golden, image, tolerance)

    # ----------------------------------------------------------------------------------------

    def _write(self, golden: Path, image: "np.ndarray") -> GoldenOutcome:
        import numpy as np
        from PIL import Image

        golden.parent.mkdir(parents=True, exist_ok=True)
        Image.fromarray(np.ascontiguousarray(image), "RGBA").save(golden, format="PNG")
        self._state.written.append(golden)
        return GoldenOutcome("written", golden)

    def _oracle(self, golden: Path, scene: "Scene", renderer: "Renderer", size: tuple[int, int]) -> GoldenOutcome:
        from .verify import check_scene

        result = check_scene(renderer, scene, size)
        if not result.report.passed:
            pytest.fail(f"pgl_golden {golden.stem!r}: the render differs from the oracle "
                        f"(renderer {renderer.ctx.info.get('GL_RENDERER', '?')!r}, golden comparison "
                        f"replaced by the oracle)\n{result.report.format()}", pytrace=False)
        return GoldenOutcome("oracle", golden, result)

    def _compare(self, name: str, golden: Path, image: "np.ndarray", tolerance: "Tolerance") -> GoldenOutcome:
        import numpy as np
        from PIL import Image

        from .testing import ImageMismatchError, compare_images, write_heatmap, write_triptych

        out = self._artifacts_of(name)
        try:
            report = compare_images(image, golden, tolerance)
        except ImageMismatchError as exc:
            out.mkdir(parents=True, exist_ok=True)
            Image.fromarray(np.ascontiguousarray(image), "RGBA").save(out / "actual.png", format="PNG")
            shutil.copyfile(golden, out / "expected.png")
            pytest.fail(f"pgl_golden {golden.stem!r}: {exc}; run pytest with {UPDATE_OPTION} if the new "
                        f"size is intended\nartifacts:\n  {out / 'actual.png'}\n  {out / 'expected.png'}",
                        pytrace=False)
        if report.passed:
            return GoldenOutcome("golden", golden, report)
        out.mkdir(parents=True, exist_ok=True)
        paths = {Path(file).stem: out / file for file in ARTIFACT_FILES}
        Image.fromarray(np.ascontiguousarray(image), "RGBA").save(paths["actual"], format="PNG")
        shutil.copyfile(golden, paths["expected"])
        write_heatmap(paths["diff"], image, golden, tolerance)
        write_triptych(paths["triptych"], image, golden, tolerance)
        paths["report"].write_text(report.to_json() + "\n", encoding="utf-8")
        listing = "\n".join(f"  {key:<9} {path}" for key, path in paths.items())
        pytest.fail(f"pgl_golden {golden.stem!r}: the render differs from the golden {golden}\n"
                    f"{report.format()}\nartifacts:\n{listing}", pytrace=False)


@pytest.fixture
def pgl_golden(request: pytest.FixtureRequest) -> GoldenChecker:
    """Check renders against golden PNGs; see :mod:`pygl_lighting.pytest_plugin`."""
    return GoldenChecker(request.config.stash[_STATE], request.node.nodeid)
