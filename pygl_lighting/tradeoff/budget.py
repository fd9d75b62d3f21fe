"""The error budget: render with the cheapest shading frequency whose measured error against the
ideal stays within the budget at this size, triangle by triangle, and verify a render against it.

**Cheapest** is a static cost order, ``COST_ORDER``: the less lighting runs per fragment, the
cheaper (per vertex, then hybrid, then per fragment; the sweeps in docs/tradeoff.md measure it on
every bench scene). Measured times would make the choice flip between frequencies that cost the
same on a small scene, from one run to the next.

Each frequency is measured per triangle: a pixel is shaded by the one triangle that covers it (the
coverage ids say which), its colour depends on that triangle's vertices and program alone, and every
program rasterises the same vertices to the same fragments. So each triangle gets its own cheapest
frequency within the budget on its pixels, and the whole image is within the budget when each
triangle's pixels are. An object whose triangles all take one frequency stays one object
(``SceneObject.shading``); one whose triangles take several is drawn as one part per frequency
(``MeshPart``), each with that frequency.
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..geometry import build_mesh
from ..gl import Renderer
from ..model import ErrorBudget, MeshPart, Scene, SceneObject, Shading, with_shading
from ..oracle_report import abs_error
from ..progress import report
from ..verdict import LABEL_WIDTH
from .cache import CandidateError, Measurement, load_measurement, measurement_key, store_measurement
from .error import ErrorStats, Ideal, error_stats, lsb_error, triangle_maxima
from .sweep import render_ideal
from .variants import shadings_for

COST_ORDER: tuple[Shading, ...] = ("vertex", "hybrid", "fragment")  # cheapest first; every frequency must be here
EXACT: Shading = "fragment"  # the ideal's own equation


def candidates(scene: Scene) -> tuple[Shading, ...]:
    """The frequencies ``scene``'s profile allows (gl21: no hybrid), cheapest first."""
    return tuple(sorted(shadings_for(scene), key=COST_ORDER.index))


@dataclass(frozen=True, eq=False)
class ObjectChoice:
    """One object's triangles by frequency: ``parts``, (frequency, the indices of the triangles it
    shades, int32 in ascending order), cheapest first, each with at least one triangle."""

    parts: tuple[tuple[Shading, np.ndarray], ...]

    @property
    def shading(self) -> Shading | None:
        """The object's one frequency, or None where its triangles take several."""
        return self.parts[0][0] if len(self.parts) == 1 else None

    @property
    def counts(self) -> dict[Shading, int]:
        """How many triangles each frequency shades (only those that shade any)."""
        return {shading: len(triangles) for shading, triangles in self.parts}


@dataclass(frozen=True, eq=False)
class Choice:
    """What the budget chose: per object, each triangle's cheapest frequency within the budget on
    its pixels (per fragment where none is), and the lines saying why (one an object)."""

    budget: ErrorBudget
    objects: tuple[ObjectChoice, ...]
    reasons: tuple[str, ...]

    @property
    def per_object(self) -> tuple[Shading | None, ...]:
        """Each object's one frequency, None where its triangles take several."""
        return tuple(obj.shading for obj in self.objects)


def within(budget: ErrorBudget, max_abs: float | np.ndarray, max_lsb: int | np.ndarray) -> np.ndarray:
    """Elementwise, whether errors of these sizes are within ``budget`` ("exact" holds per fragment alone)."""
    if budget.kind == "lsb":
        return np.asarray(max_lsb <= budget.bound)
    return np.asarray(max_abs <= budget.bound) & (budget.kind == "abs")


def _renders(renderer: Renderer, scene: Scene, size: tuple[int, int]) -> list[tuple[np.ndarray, np.ndarray]]:
    """(colour, coverage ids) of ``scene`` rendered into a float32 target, then an RGBA8 one."""
    renders = []
    for dtype in ("f4", "f1"):
        frame = renderer.render(scene, size, dtype, ids=True)
        assert frame.ids is not None  # rendered with ids=True
        renders.append((frame.color, frame.ids))
    return renders


def triangle_counts(scene: Scene) -> tuple[int, ...]:
    """How many triangles each object of ``scene`` draws."""
    return tuple(len(build_mesh(obj.mesh).indices) for obj in scene.objects)


def measure(renderer: Renderer, scene: Scene, size: tuple[int, int], ideal: Ideal) -> Measurement:
    """Render ``scene`` with each candidate frequency into float32 and RGBA8 targets and measure
    each triangle of each object against ``ideal``."""
    triangles = triangle_counts(scene)
    measured, frequencies = [], candidates(scene)
    for number, shading in enumerate(frequencies):
        report("measuring the budget", number, len(frequencies), "frequencies")
        (f4, f4_ids), (f1, f1_ids) = _renders(renderer, with_shading(scene, shading), size)
        measured.append(CandidateError(
            shading,
            tuple(triangle_maxima(abs_error(f4, ideal.image), ideal, f4_ids, triangles)),
            tuple(triangle_maxima(lsb_error(f1, ideal), ideal, f1_ids, triangles))))
    return Measurement(size, tuple(obj.name for obj in scene.objects), tuple(measured))


def _errors(c: CandidateError, n: int) -> str:
    return f"{c.shading} {c.max_lsb[n]} LSB (RGBA8), {c.max_abs[n]:.3g} (float32)"


def exact_choice(budget: ErrorBudget, triangles: Sequence[int]) -> Choice:
    """Per fragment for every triangle of objects of ``triangles`` triangles: what "exact" chooses,
    with nothing to measure."""
    objects = tuple(ObjectChoice(((EXACT, np.arange(count, dtype=np.int32)),)) for count in triangles)
    return Choice(budget, objects, ("exact: per fragment, the ideal's own equation",))


def _object_choice(measurement: Measurement, n: int, budget: ErrorBudget) -> ObjectChoice:
    """Object ``n``'s triangles, each with the first candidate (cheapest first) within the budget on
    its pixels, per fragment where none is."""
    fits = np.array([within(budget, c.triangle_abs[n], c.triangle_lsb[n]) for c in measurement.candidates])
    first = np.where(fits.any(axis=0), fits.argmax(axis=0), [c.shading for c in measurement.candidates].index(EXACT))
    parts = tuple((c.shading, np.flatnonzero(first == i).astype(np.int32))
                  for i, c in enumerate(measurement.candidates))
    return ObjectChoice(tuple((shading, triangles) for shading, triangles in parts if len(triangles)))


def _reason(measurement: Measurement, n: int, budget: ErrorBudget, chosen: ObjectChoice) -> str:
    """Why object ``n`` is shaded as ``chosen``: the errors of each candidate on the whole object."""
    name, measured = measurement.objects[n], measurement.candidates
    if chosen.shading is None:
        counts = ", ".join(f"{shading} {count}" for shading, count in chosen.counts.items())
        return (f"{name}: per triangle ({counts} triangles), each the cheapest within {budget} on its pixels; "
                f"as one object: {'; '.join(_errors(c, n) for c in measured)}")
    index = [c.shading for c in measured].index(chosen.shading)
    over, c = [_errors(cheaper, n) for cheaper in measured[:index]], measured[index]
    if within(budget, c.max_abs[n], c.max_lsb[n]):
        return f"{name}: {_errors(c, n)}, within {budget}" + "".join(f"; over: {e}" for e in over)
    return f"{name}: none within {budget} ({'; '.join(over + [_errors(c, n)])}): per fragment, the ideal's own equation"


def choose(measurement: Measurement, budget: ErrorBudget) -> Choice:
    """The choice ``budget`` makes from ``measurement``: for each triangle of each object, the first
    candidate (cheapest first) whose errors on that triangle's pixels are within the budget."""
    if budget.kind == "exact":
        return exact_choice(budget, measurement.triangles)
    objects = tuple(_object_choice(measurement, n, budget) for n in range(len(measurement.objects)))
    return Choice(budget, objects, tuple(_reason(measurement, n, budget, chosen) for n, chosen in enumerate(objects)))


def _part(obj: SceneObject, shading: Shading, triangles: np.ndarray) -> SceneObject:
    """``obj`` drawing only ``triangles`` (indices into its mesh's), shaded with ``shading``. Its
    mesh is never a part: the budget splits the objects of scene files, which cannot hold one."""
    assert not isinstance(obj.mesh, MeshPart), obj.name
    return dataclasses.replace(obj, mesh=MeshPart(obj.mesh, triangles.astype(np.int32).tobytes()), shading=shading)


def budget_scene(scene: Scene, choice: Choice) -> Scene:
    """``scene`` as the budget renders it: an object whose triangles take one frequency with it, one
    whose triangles take several as one part per frequency, cheapest first, each keeping the
    object's name (``unsplit_ids`` finds the object of a part's pixels by it)."""
    objects: list[SceneObject] = []
    for obj, chosen in zip(scene.objects, choice.objects):
        if chosen.shading is not None:
            objects.append(dataclasses.replace(obj, shading=chosen.shading))
        else:
            objects += [_part(obj, shading, triangles) for shading, triangles in chosen.parts]
    return dataclasses.replace(scene, objects=tuple(objects))


def unsplit_ids(scene: Scene, ids: np.ndarray) -> np.ndarray:
    """The coverage ``ids`` of a render of ``budget_scene``'s ``scene`` as the unsplit scene's
    render numbers them: a part's pixels as its object's (the first of its name: the objects of a
    scene file have distinct names, and its parts keep theirs) and its base mesh's triangle. One
    pass over the pixels: every part's triangle numbers lie in one array."""
    first_of: dict[str, int] = {}
    numbers = np.zeros(len(scene.objects) + 1, np.int32)
    for i, obj in enumerate(scene.objects):
        numbers[i + 1] = first_of.setdefault(obj.name, len(first_of)) + 1
    unsplit = ids.copy()
    unsplit[..., 0] = numbers[ids[..., 0]]
    parts = [(i + 1, np.frombuffer(obj.mesh.triangles, np.int32)) for i, obj in enumerate(scene.objects)
             if isinstance(obj.mesh, MeshPart)]
    if parts:
        is_part, start = np.zeros(len(numbers), bool), np.zeros(len(numbers), np.int64)
        numbered = [number for number, _ in parts]
        is_part[numbered] = True
        start[numbered] = np.cumsum([0] + [len(triangles) for _, triangles in parts[:-1]])
        mine = is_part[ids[..., 0]]
        base = np.concatenate([triangles for _, triangles in parts])
        unsplit[..., 1][mine] = base[start[ids[..., 0][mine]] + ids[..., 1][mine]]
    return unsplit


def _renderer_identity(renderer: Renderer) -> str:
    """The GL implementation that renders: its vendor, renderer and version strings."""
    info = renderer.ctx.info
    return " / ".join(str(info[name]) for name in ("GL_VENDOR", "GL_RENDERER", "GL_VERSION"))


def _fits(measurement: Measurement, scene: Scene, size: tuple[int, int]) -> bool:
    """Whether ``measurement`` is one of ``scene`` at ``size``: its size, objects, triangle counts and
    frequencies (a kept entry that does not fit is measured again, as a missing one)."""
    return (measurement.size == size and measurement.objects == tuple(obj.name for obj in scene.objects)
            and measurement.triangles == triangle_counts(scene)
            and tuple(c.shading for c in measurement.candidates) == candidates(scene))


def choose_for(renderer: Renderer, scene: Scene, size: tuple[int, int], budget: ErrorBudget,
               ideal: Ideal | None = None) -> tuple[Choice, str]:
    """The choice for ``scene`` at ``size``, and where its measurement came from: the cache, or
    measured now (against ``ideal`` when given, else the ideal computed here) and kept in the cache."""
    if budget.kind == "exact":
        return exact_choice(budget, triangle_counts(scene)), "nothing to measure"
    key = measurement_key(scene, size, _renderer_identity(renderer), renderer.light_epsilon)
    measurement = load_measurement(key)
    if measurement is not None and _fits(measurement, scene, size):
        return choose(measurement, budget), "from the cache"
    measurement = measure(renderer, scene, size, ideal or render_ideal(renderer, scene, size))
    try:
        store_measurement(key, measurement)
    except OSError as exc:
        print(f"pygl-lighting: warning: cannot keep the budget's measurement ({exc}); the next run measures again",
              file=sys.stderr)
    return choose(measurement, budget), "measured now"


def choice_lines(choice: Choice, size: tuple[int, int], source: str) -> list[str]:
    """What the budget chose and why, as the CLI prints it."""
    width, height = size
    chosen = set(choice.per_object)
    if None in chosen:
        totals = {shading: sum(obj.counts.get(shading, 0) for obj in choice.objects) for shading in COST_ORDER}
        summary = "per triangle (" + ", ".join(f"{s} {n}" for s, n in totals.items() if n) + " triangles)"
    elif len(chosen) == 1:
        summary = f"{next(iter(chosen))} for every object"
    else:
        summary = "per object"
    lines = [f"budget     {choice.budget} at {width}x{height}: {summary} ({source})"]
    return lines + [f"           {reason}" for reason in choice.reasons]


@dataclass(frozen=True)
class BudgetCheck:
    """A render against the ideal for ``check --budget``: the float32 and the RGBA8 render's errors."""

    budget: ErrorBudget
    float32: ErrorStats
    rgba8: ErrorStats

    @property
    def passed(self) -> bool:
        return bool(within(self.budget, self.float32.max_abs, self.rgba8.max_lsb))

    def format(self) -> str:
        f, b = self.float32, self.rgba8
        rows = [("covered pixels", f"{f.covered} (an object's, in the ideal's coverage or the render's)"),
                ("float32: max abs", f"{f.max_abs:.3g} (p99.9 {f.p999:.3g}, mean {f.mean:.3g})"),
                ("RGBA8: max off", f"{b.max_lsb} LSB; {b.over_1_lsb} pixels over 1 LSB"),
                ("coverage", f"{f.coverage_differs} pixels covered otherwise than in the ideal")]
        lines = [f"{label:<{LABEL_WIDTH}}{value}" for label, value in rows]
        return "\n".join([*lines, "PASS" if self.passed else "FAIL"])

    def to_dict(self) -> dict[str, object]:
        """The same figures as plain data (``check --json``'s report)."""
        return {"budget": str(self.budget), "float32": dataclasses.asdict(self.float32),
                "rgba8": dataclasses.asdict(self.rgba8), "passed": self.passed}


def check_budget(renderer: Renderer, scene: Scene, size: tuple[int, int], ideal: Ideal,
                 budget: ErrorBudget) -> BudgetCheck:
    """Render ``scene`` (as ``budget_scene`` gives it, parts and all) into float32 and RGBA8 targets
    and hold both against ``ideal`` within ``budget`` (not "exact": ``pygl-lighting check`` holds
    per fragment to the oracle's own tolerance)."""
    f4, f1 = (error_stats(color, ideal, unsplit_ids(scene, ids)) for color, ids in _renders(renderer, scene, size))
    return BudgetCheck(budget, f4, f1)
