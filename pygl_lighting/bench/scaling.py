"""How cost grows: ms per frame against triangles, pixels and lights, for ours per vertex, per
fragment and within the error budget ``1lsb``, and the peers where they apply, with the slope of
each curve on log-log axes; and the time to the first frame of a new scene and of a new variant.

Each axis varies one quantity of one base scene (a sphere lit by attenuated point lights on a
ground plane, seen from above) and keeps the others at ``BASE``. Ours and the peers are timed by
``run_bench`` (one process per renderer, interleaved rounds, images checked against ours); the
budget's render is chosen in this process (``choose_for``: it renders the ideal) and timed here,
as ``benchmarks/budget_speedup.py`` does. ``benchmarks/scaling.py`` is the command.
"""

from __future__ import annotations

import dataclasses
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path

import numpy as np

from ..model import ErrorBudget, Light, Scene
from ..scene_file import parse_scene
from ..writing import write_atomically
from . import BenchError
from .cases import FIXED_FUNCTION, OURS_FRAGMENT, OURS_VERTEX, VTK_BLINN_PHONG
from .engines import OursEngine
from .run import run_bench
from .scenes import BenchScene
from .timing import FrameStats, interleave, time_frames
from .workers import EngineProcess, EngineUnavailable

BUDGET = "ours, budget 1lsb"
CURVES = (OURS_VERTEX.name, FIXED_FUNCTION.name, OURS_FRAGMENT.name, VTK_BLINN_PHONG.name, BUDGET)


@dataclass(frozen=True)
class Base:
    """What an axis does not vary: triangles of the sphere, image size, lights."""

    triangles: int = 100_000
    size: tuple[int, int] = (960, 540)
    lights: int = 4


BASE = Base()


def fit_slope(xs: Sequence[float], ys: Sequence[float]) -> float:
    """The least-squares slope of log(y) against log(x): cost ~ x^slope. At least two distinct xs."""
    if len(set(xs)) < 2:
        raise ValueError("a slope needs at least two distinct x values")
    slope, _ = np.polyfit(np.log(np.asarray(xs, float)), np.log(np.asarray(ys, float)), 1)
    return float(slope)


def scaling_scene(triangles: int, lights: int) -> Scene:
    """The base scene with a sphere of about ``triangles`` triangles and ``lights`` attenuated point
    lights (coloured, on a spiral above it), within every peer's reach up to 8 lights."""
    rings = max(3, round(math.sqrt(triangles / 4)))
    placed = []
    for i in range(lights):
        angle, height = i * 2.39996, 1.5 + 2.5 * (i + 0.5) / lights  # the golden angle: no two alike
        radius = 2.0 + 0.5 * math.sin(3 * angle)
        color = [round((0.6 + 0.4 * math.cos(angle + k * 2.1)) * 1.5 / math.sqrt(lights), 4) for k in range(3)]
        placed.append({"type": "positional", "attenuation": [1.0, 0.1, 0.05],
                       "position": [round(radius * math.cos(angle), 4), round(height, 4),
                                    round(radius * math.sin(angle), 4)],
                       "diffuse": color, "specular": color})
    data = {"format": "pygl_lighting/scene", "version": 1, "attenuation": "unclamped",
            "camera": {"eye": [0.0, 2.5, 4.0], "target": [0.0, 0.0, 0.0], "near": 0.5, "far": 30.0},
            "global_ambient": [0.1, 0.1, 0.1], "lights": placed,
            "objects": [{"name": "ball", "mesh": {"primitive": "sphere", "segments": 2 * rings, "rings": rings},
                         "material": {"ambient": [0.6, 0.3, 0.2], "diffuse": [0.6, 0.3, 0.2],
                                      "specular": [0.7, 0.7, 0.7], "shininess": 40}},
                        {"name": "ground", "mesh": {"primitive": "plane", "size": 6, "divisions": 16},
                         "transform": {"translate": [0, -1, 0]},
                         "material": {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.5, 0.5, 0.5],
                                      "specular": [0.2, 0.2, 0.2], "shininess": 10}}]}
    return parse_scene(data, source="<scaling>")


@dataclass(frozen=True)
class Axis:
    """One quantity varied over ``values``; ``point(value)`` is the scene to time there."""

    name: str
    label: str
    values: tuple[int, ...]
    point: Callable[[int], BenchScene]


def axes(triangles: Sequence[int], sizes: Sequence[tuple[int, int]], lights: Sequence[int],
         base: Base = BASE) -> list[Axis]:
    """The three axes over these ranges (an empty range leaves its axis out)."""
    def by_triangles(n: int) -> BenchScene:
        return BenchScene(f"{n} triangles", scaling_scene(n, base.lights), base.size, None)

    def by_pixels(n: int) -> BenchScene:
        size = next(s for s in sizes if s[0] * s[1] == n)
        return BenchScene(f"{size[0]}x{size[1]}", scaling_scene(base.triangles, base.lights), size, None)

    def by_lights(n: int) -> BenchScene:
        return BenchScene(f"{n} lights", scaling_scene(base.triangles, n), base.size, None)

    every = [Axis("triangles", "triangles drawn", tuple(triangles), by_triangles),
             Axis("pixels", "pixels", tuple(w * h for w, h in sizes), by_pixels),
             Axis("lights", "lights", tuple(lights), by_lights)]
    return [axis for axis in every if axis.values]


@dataclass
class Curve:
    """One case's median ms per frame (wall, CPU) at each x it was timed at; its log-log slope."""

    name: str
    xs: list[float] = field(default_factory=list)
    wall: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)
    missing: list[str] = field(default_factory=list)  # "x: why" where not timed

    def slope(self, measure: str = "wall") -> float | None:
        ys = self.wall if measure == "wall" else self.cpu
        return fit_slope(self.xs, ys) if len(set(self.xs)) >= 2 else None


def measure_axis(axis: Axis, frames: int, rounds: int, peers: bool, budget: ErrorBudget | None) -> list[Curve]:
    """Every case's curve along ``axis``; x is the triangles drawn for the triangle axis."""
    curves = {name: Curve(name) for name in CURVES}
    engine = OursEngine() if budget is not None else None
    for value in axis.values:
        point = axis.point(value)
        x = float(point.triangles if axis.name == "triangles" else value)
        try:
            result = run_bench([point], frames, rounds, peers)
        except BenchError as exc:  # a peer's process died (say, VTK on 1024 lights): ours alone at this point
            if not peers:
                raise
            for case in (FIXED_FUNCTION, VTK_BLINN_PHONG):
                curves[case.name].missing.append(f"{x:g}: the run with the peers failed ({exc})")
            result = run_bench([point], frames, rounds, False)
        for r in result.results:
            if r.case.name not in curves:
                continue
            stats = r.stats
            if stats is None:
                curves[r.case.name].missing.append(f"{x:g}: {r.status}" + (f" ({r.reason})" if r.reason else ""))
            else:
                _add(curves[r.case.name], x, stats)
        for engine_name, why in result.unavailable.items():
            for case in (FIXED_FUNCTION, VTK_BLINN_PHONG):
                if case.engine == engine_name:
                    curves[case.name].missing.append(f"{x:g}: not run ({why})")
        if engine is not None and budget is not None:
            _add(curves[BUDGET], x, _time_budget(engine, point, budget, frames, rounds))
    return [curve for curve in curves.values() if curve.xs or curve.missing]


def _add(curve: Curve, x: float, stats: FrameStats) -> None:
    curve.xs.append(x)
    curve.wall.append(stats.wall.median)
    curve.cpu.append(stats.cpu.median)


def _time_budget(engine: OursEngine, point: BenchScene, budget: ErrorBudget, frames: int, rounds: int) -> FrameStats:
    """The budget's render of ``point`` (chosen against the ideal, or from the cache), timed in this process."""
    from ..tradeoff.budget import budget_scene, choose_for

    choice, _ = choose_for(engine.renderer, point.scene, point.size, budget)
    chosen = budget_scene(point.scene, choice)
    samples = interleave({"budget": partial(time_frames, partial(engine.frame, chosen, point.size))}, rounds, frames)
    return FrameStats.of(samples["budget"])


@dataclass(frozen=True)
class FirstFrame:
    """Seconds to a renderer's context (its process started and ready), to the first frame of a new
    scene (compile, upload, render, readback), and to that of a new variant of it (one more light
    type, a directional one: a new program of ours); and a warm frame's, for scale. Each is seen from
    this process, over the worker's pipe: a new scene's time holds one readback (ours: two renders,
    the second with coverage ids, which the bench's image check needs)."""

    engine: str
    context_s: float
    scene_s: float
    variant_s: float
    warm_frame_s: float


def first_frames(engines: Sequence[str], size: tuple[int, int], triangles: int) -> tuple[list[FirstFrame], dict]:
    """``FirstFrame`` of each engine that starts, and why each other did not."""
    scene = OURS_VERTEX.scene(scaling_scene(triangles, 1))
    sun = Light("directional", (0.3, 1.0, 0.5), diffuse=(0.4, 0.4, 0.5, 1.0), specular=(0.4, 0.4, 0.5, 1.0))
    variant = dataclasses.replace(scene, lights=(*scene.lights, sun))
    timings, unavailable = [], {}
    for name in engines:
        start = time.perf_counter()
        try:
            process = EngineProcess(name)
        except EngineUnavailable as exc:
            unavailable[name] = str(exc)
            continue
        try:
            context = time.perf_counter() - start
            seconds = []
            for key, shown in (("scene", scene), ("variant", variant)):
                start = time.perf_counter()
                process.prepare(key, shown, size)
                seconds.append(time.perf_counter() - start)
            warm = min(s.wall_ms for s in process.time("variant", 3)) / 1e3
        finally:
            process.close()
        timings.append(FirstFrame(name, context, seconds[0], seconds[1], warm))
    return timings, unavailable


def to_json(measured: dict[str, list[Curve]], axes_used: list[Axis], firsts: list[FirstFrame],
            unavailable: dict, settings: dict) -> dict:
    """Everything measured, as JSON data."""
    return {
        "format": "pygl_lighting/scaling", "version": 1, "settings": settings,
        "axes": {axis.name: {"label": axis.label, "curves": [
            {"case": c.name, "x": c.xs, "wall_ms": c.wall, "cpu_ms": c.cpu, "slope_wall": c.slope("wall"),
             "slope_cpu": c.slope("cpu"), "not_timed": c.missing} for c in measured[axis.name]]}
            for axis in axes_used},
        "first_frame": [dataclasses.asdict(f) for f in firsts],
        "unavailable": unavailable,
    }


def markdown(measured: dict[str, list[Curve]], axes_used: list[Axis], firsts: list[FirstFrame],
             unavailable: dict) -> str:
    """The tables: per axis, a row per x with each case's median ms, then each curve's slope; the first frames."""
    lines = ["# How cost grows", ""]
    for axis in axes_used:
        curves = measured[axis.name]
        lines += [f"## Against {axis.label}", "", "| " + " | ".join([axis.label, *(c.name for c in curves)]) + " |",
                  "|" + "---|" * (len(curves) + 1)]
        xs = sorted({x for c in curves for x in c.xs})
        for x in xs:
            cells = [f"{c.wall[c.xs.index(x)]:.1f}" if x in c.xs else "-" for c in curves]
            lines.append(f"| {x:g} | " + " | ".join(cells) + " |")
        slopes = [_slope_text(c) for c in curves]
        lines += ["| slope (log-log; CPU) | " + " | ".join(slopes) + " |", ""]
        lines += [f"- {c.name}, not timed at {m}" for c in curves for m in c.missing]
        lines.append("")
    lines += ["## Time to the first frame (s)", "",
              "| renderer | context | new scene (compile, upload, first render) | new variant | warm frame |",
              "|---|---|---|---|---|"]
    lines += [f"| {f.engine} | {f.context_s:.3f} | {f.scene_s:.3f} | {f.variant_s:.3f} | {f.warm_frame_s:.4f} |"
              for f in firsts]
    lines += [f"- {engine}: not run: {why}" for engine, why in unavailable.items()]
    return "\n".join(lines) + "\n"


def _slope_text(curve: Curve) -> str:
    wall, cpu = curve.slope("wall"), curve.slope("cpu")
    return "-" if wall is None or cpu is None else f"{wall:.2f} ({cpu:.2f})"


def plot(measured: dict[str, list[Curve]], axes_used: list[Axis], path: Path) -> None:
    """A log-log panel per axis, a line per case, its slope in the legend."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    figure, panels = plt.subplots(1, len(axes_used), figsize=(4.6 * len(axes_used), 4.0), squeeze=False)
    for ax, axis in zip(panels[0], axes_used):
        for curve in measured[axis.name]:
            if not curve.xs:
                continue
            slope = curve.slope()
            ax.plot(curve.xs, curve.wall, "o-", label=curve.name + ("" if slope is None else f" (slope {slope:.2f})"))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(axis.label)
        ax.set_ylabel("ms per frame (median)")
        ax.legend(fontsize=7)
        ax.grid(True, which="both", alpha=0.3)
    figure.tight_layout()
    write_atomically(path, lambda temporary: figure.savefig(temporary, dpi=110, format="png"))
    plt.close(figure)


def write_json(data: dict, path: Path) -> None:
    text = json.dumps(data, indent=1) + "\n"
    write_atomically(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))


def write_text(text: str, path: Path) -> None:
    write_atomically(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))
