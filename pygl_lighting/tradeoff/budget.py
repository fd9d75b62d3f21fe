"""The error budget: render with the cheapest shading frequency whose measured error against the
ideal stays within the budget at this size, and verify a render against it.

**Cheapest** is a static cost order, ``COST_ORDER``: the less lighting runs per fragment, the
cheaper (per vertex, then hybrid, then per fragment; the sweeps in docs/tradeoff.md measure it on
every bench scene). Measured times would make the choice flip between frequencies that cost the
same on a small scene, from one run to the next.

Each frequency is measured per object: an object's lighting does not depend on how another is lit,
so an object's own cheapest frequency within the budget is what it needs. Until objects carry a
shading of their own, ``budget_scene`` renders the whole scene with the cheapest frequency within
the budget on every object.
"""

from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass

import numpy as np

from ..gl import Renderer
from ..model import ErrorBudget, Scene, Shading
from .cache import CandidateError, Measurement, load_measurement, measurement_key, store_measurement
from .error import ErrorStats, Ideal, error_stats, object_maxima
from .sweep import render_ideal
from .variants import SHADINGS

COST_ORDER = ("vertex", "hybrid", "fragment")  # cheapest first; every frequency must be here
EXACT: Shading = "fragment"  # the ideal's own equation


def candidates() -> tuple[Shading, ...]:
    """The frequencies the host has, cheapest first."""
    return tuple(sorted(SHADINGS, key=COST_ORDER.index))


@dataclass(frozen=True)
class Choice:
    """What the budget chose: ``shading`` for the whole scene (the cheapest within the budget on
    every object, per fragment when none is), ``per_object`` each object's own cheapest, and the
    lines saying why (a measured candidate each, cheapest first, up to the one chosen)."""

    budget: ErrorBudget
    shading: Shading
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
    for shading in candidates():
        f4, f1 = (object_maxima(color, ideal, ids, len(scene.objects))
                  for color, ids in _renders(renderer, dataclasses.replace(scene, shading=shading), size))
        measured.append(CandidateError(shading, tuple(m[0] for m in f4), tuple(m[1] for m in f1)))
    return Measurement(size, tuple(obj.name for obj in scene.objects), tuple(measured))


def _describe(c: CandidateError, budget: ErrorBudget) -> str:
    worst = max(range(len(c.max_abs)), key=lambda n: (c.max_lsb[n], c.max_abs[n]), default=None)
    if worst is None:
        return f"{c.shading}: no object"
    passed = all(within(budget, a, b) for a, b in zip(c.max_abs, c.max_lsb))
    return (f"{c.shading}: {'within' if passed else 'over'} {budget}; largest error {c.max_lsb[worst]} LSB (RGBA8), "
            f"{c.max_abs[worst]:.3g} (float32)")


def exact_choice(budget: ErrorBudget, objects: int) -> Choice:
    """Per fragment for each of ``objects`` objects: what "exact" chooses, with nothing to measure."""
    return Choice(budget, EXACT, (EXACT,) * objects, ("exact: per fragment, the ideal's own equation",))


def choose(measurement: Measurement, budget: ErrorBudget) -> Choice:
    """The choice ``budget`` makes from ``measurement``."""
    if budget.kind == "exact":
        return exact_choice(budget, len(measurement.objects))
    per_object = []
    for n in range(len(measurement.objects)):
        fits = [c.shading for c in measurement.candidates if within(budget, c.max_abs[n], c.max_lsb[n])]
        per_object.append(fits[0] if fits else EXACT)
    reasons = []
    for c in measurement.candidates:
        reasons.append(_describe(c, budget))
        if all(within(budget, a, b) for a, b in zip(c.max_abs, c.max_lsb)):
            return Choice(budget, c.shading, tuple(per_object), tuple(reasons))
    reasons.append(f"none is within {budget}: per fragment, the ideal's own equation")
    return Choice(budget, EXACT, tuple(per_object), tuple(reasons))


def budget_scene(scene: Scene, choice: Choice) -> Scene:
    """``scene`` as the budget renders it: per scene, until objects carry a shading of their own."""
    return dataclasses.replace(scene, shading=choice.shading)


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


def choice_lines(choice: Choice, size: tuple[int, int], source: str, objects: tuple[str, ...]) -> list[str]:
    """What the budget chose and why, as the CLI prints it."""
    width, height = size
    lines = [f"budget     {choice.budget} at {width}x{height}: per {choice.shading} ({source})"]
    lines += [f"           {reason}" for reason in choice.reasons]
    if len(set(choice.per_object)) > 1:
        each = ", ".join(f"{name} {shading}" for name, shading in zip(objects, choice.per_object))
        lines.append(f"           per object: {each} (one frequency per scene for now)")
    return lines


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
