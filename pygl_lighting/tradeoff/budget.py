"""The error budget: render with the cheapest shading frequency whose measured error against the
ideal stays within the budget at this size, and verify a render against it.

**Cheapest** is a static cost order, ``COST_ORDER``: the less lighting runs per fragment, the
cheaper (per vertex, then hybrid, then per fragment; the sweeps in docs/tradeoff.md measure it on
every bench scene). Measured times would make the choice flip between frequencies that cost the
same on a small scene, from one run to the next.

Each frequency is measured per object: an object's pixels and their lighting do not depend on how
another object is lit, so each object gets its own cheapest frequency within the budget
(``SceneObject.shading``) and the whole image is within the budget when each object's pixels are.
"""

from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass

import numpy as np

from ..gl import Renderer
from ..model import ErrorBudget, Scene, Shading, with_shading
from .cache import CandidateError, Measurement, load_measurement, measurement_key, store_measurement
from .error import ErrorStats, Ideal, error_stats, object_maxima
from .sweep import render_ideal
from .variants import shadings_for

COST_ORDER = ("vertex", "hybrid", "fragment")  # cheapest first; every frequency must be here
EXACT: Shading = "fragment"  # the ideal's own equation


def candidates(scene: Scene) -> tuple[Shading, ...]:
    """The frequencies ``scene``'s profile allows (gl21: no hybrid), cheapest first."""
    return tuple(sorted(shadings_for(scene), key=COST_ORDER.index))


@dataclass(frozen=True)
class Choice:
    """What the budget chose: ``per_object``, each object's cheapest frequency within the budget
    (per fragment where none is), and the lines saying why (one an object)."""

    budget: ErrorBudget
    per_object: tuple[Shading, ...]
    reasons: tuple[str, ...]


def within(budget: ErrorBudget, max_abs: float, max_lsb: int) -> bool:
    """Whether errors of these sizes are within ``budget`` ("exact" holds per fragment alone)."""
    if budget.kind == "lsb":
        return max_lsb <= budget.bound
    return budget.kind == "abs" and max_abs <= budget.bound


def _renders(renderer: Renderer, scene: Scene, size: tuple[int, int]) -> list[tuple[np.ndarray, np.ndarray]]:
    """(colour, coverage ids) of ``scene`` rendered into a float32 target, then an RGBA8 one."""
    renders = []
    for dtype in ("f4", "f1"):
        frame = renderer.render(scene, size, dtype, ids=True)
        assert frame.ids is not None  # rendered with ids=True
        renders.append((frame.color, frame.ids))
    return renders


def measure(renderer: Renderer, scene: Scene, size: tuple[int, int], ideal: Ideal) -> Measurement:
    """Render ``scene`` with each candidate frequency into float32 and RGBA8 targets and measure
    each object against ``ideal``."""
    measured = []
    for shading in candidates(scene):
        f4, f1 = (object_maxima(color, ideal, ids, len(scene.objects))
                  for color, ids in _renders(renderer, with_shading(scene, shading), size))
        measured.append(CandidateError(shading, tuple(m[0] for m in f4), tuple(m[1] for m in f1)))
    return Measurement(size, tuple(obj.name for obj in scene.objects), tuple(measured))


def _errors(c: CandidateError, n: int) -> str:
    return f"{c.shading} {c.max_lsb[n]} LSB (RGBA8), {c.max_abs[n]:.3g} (float32)"


def exact_choice(budget: ErrorBudget, objects: int) -> Choice:
    """Per fragment for each of ``objects`` objects: what "exact" chooses, with nothing to measure."""
    return Choice(budget, (EXACT,) * objects, ("exact: per fragment, the ideal's own equation",))


def choose(measurement: Measurement, budget: ErrorBudget) -> Choice:
    """The choice ``budget`` makes from ``measurement``: for each object, the first candidate
    (cheapest first) whose errors on that object are within the budget."""
    if budget.kind == "exact":
        return exact_choice(budget, len(measurement.objects))
    per_object: list[Shading] = []
    reasons = []
    for n, name in enumerate(measurement.objects):
        over: list[str] = []
        for c in measurement.candidates:
            if within(budget, c.max_abs[n], c.max_lsb[n]):
                per_object.append(c.shading)
                reasons.append(f"{name}: {_errors(c, n)}, within {budget}" + "".join(f"; over: {e}" for e in over))
                break
            over.append(_errors(c, n))
        else:
            per_object.append(EXACT)
            reasons.append(f"{name}: none within {budget} ({'; '.join(over)}): per fragment, the ideal's own equation")
    return Choice(budget, tuple(per_object), tuple(reasons))


def budget_scene(scene: Scene, choice: Choice) -> Scene:
    """``scene`` as the budget renders it: each object with its chosen frequency."""
    return dataclasses.replace(scene, objects=tuple(dataclasses.replace(o, shading=shading)
                                                    for o, shading in zip(scene.objects, choice.per_object)))


def choose_for(renderer: Renderer, scene: Scene, size: tuple[int, int], budget: ErrorBudget,
               ideal: Ideal | None = None) -> tuple[Choice, str]:
    """The choice for ``scene`` at ``size``, and where its measurement came from: the cache, or
    measured now (against ``ideal`` when given, else the ideal computed here) and kept in the cache."""
    if budget.kind == "exact":
        return exact_choice(budget, len(scene.objects)), "nothing to measure"
    key = measurement_key(scene, size, renderer.ctx.info["GL_RENDERER"], renderer.light_epsilon)
    measurement = load_measurement(key)
    if measurement is not None:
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
    chosen = sorted(set(choice.per_object), key=COST_ORDER.index)
    summary = f"{chosen[0]} for every object" if len(chosen) == 1 else "per object"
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
        return within(self.budget, self.float32.max_abs, self.rgba8.max_lsb)

    def format(self) -> str:
        f, b = self.float32, self.rgba8
        rows = [("covered pixels", f"{f.covered} (an object's, in the ideal's coverage or the render's)"),
                ("float32: max abs", f"{f.max_abs:.3g} (p99.9 {f.p999:.3g}, mean {f.mean:.3g})"),
                ("RGBA8: max off", f"{b.max_lsb} LSB; {b.over_1_lsb} pixels over 1 LSB"),
                ("coverage", f"{f.coverage_differs} pixels covered otherwise than in the ideal")]
        return "\n".join([*(f"{label:<24}{value}" for label, value in rows), "PASS" if self.passed else "FAIL"])


def check_budget(renderer: Renderer, scene: Scene, size: tuple[int, int], ideal: Ideal,
                 budget: ErrorBudget) -> BudgetCheck:
    """Render ``scene`` into float32 and RGBA8 targets and hold both against ``ideal`` within ``budget``
    (not "exact": ``pygl-lighting check`` holds per fragment to the oracle's own tolerance)."""
    f4, f1 = (error_stats(color, ideal, ids) for color, ids in _renders(renderer, scene, size))
    return BudgetCheck(budget, f4, f1)
