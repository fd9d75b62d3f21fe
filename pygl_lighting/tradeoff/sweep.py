"""The sweep: compute the ideal once, render every variant once to measure its error against it,
then time the variants interleaved round by round (draw + glFinish, readback excluded, as the bench
times) on one renderer."""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from ..bench.run import ProgressBar, _machine
from ..bench.timing import FrameStats, Sample, interleave, time_frames
from ..gl import Renderer
from ..model import Scene
from .error import ErrorStats, Ideal, error_stats, ideal_of, signed_error
from .pareto import pareto_front
from .variants import Variant


@dataclass
class VariantResult:
    """One variant: its error against the ideal, its signed error per pixel (H, W) float32, what
    light culling skipped (light x object pairs, of ``lit_pairs``), and its timed frames."""

    variant: Variant
    error: ErrorStats
    signed: np.ndarray
    skipped_lights: int
    lit_pairs: int
    samples: list[Sample] = field(default_factory=list)

    @property
    def timing(self) -> FrameStats:
        return FrameStats.of(self.samples)


@dataclass
class SweepResult:
    """Every variant measured on ``scene`` at ``size``; ``front``: the indices of the Pareto front
    of (median ms per frame, max abs error), fastest first."""

    scene: Scene
    size: tuple[int, int]
    frames: int
    rounds: int
    ideal_seconds: float  # the oracle's time for the ideal
    ideal_covered: int  # pixels an object covers in the ideal's coverage
    machine: dict[str, Any]
    results: list[VariantResult]
    front: list[int]


def measure_variant(renderer: Renderer, scene: Scene, size: tuple[int, int], variant: Variant,
                    ideal: Ideal) -> VariantResult:
    """Render ``variant`` of ``scene`` once (with its coverage) and measure it against ``ideal``."""
    epsilon, renderer.light_epsilon = renderer.light_epsilon, variant.light_epsilon
    try:
        frame = renderer.render(variant.scene(scene), size, variant.target, ids=True)
    finally:
        renderer.light_epsilon = epsilon
    assert frame.ids is not None and renderer.last_plan is not None  # rendered with ids=True, just now
    plan = renderer.last_plan
    return VariantResult(variant, error_stats(frame.color, ideal, frame.ids),
                         signed_error(frame.color, ideal).astype(np.float32), plan.skipped_lights, plan.lit_pairs)


def render_ideal(renderer: Renderer, scene: Scene, size: tuple[int, int]) -> Ideal:
    """The ideal of ``scene`` at ``size``, on the coverage of its render (the oracle keeps every light)."""
    frame = renderer.render(scene, size, "f4", ids=True)
    assert frame.ids is not None  # rendered with ids=True
    return ideal_of(scene, frame.ids)


def _frame(renderer: Renderer, scene: Scene, size: tuple[int, int], variant: Variant) -> None:
    renderer.light_epsilon = variant.light_epsilon
    renderer.draw(scene, size, variant.target)
    renderer.ctx.finish()


def _batch(renderer: Renderer, scene: Scene, size: tuple[int, int], variant: Variant, frames: int) -> list[Sample]:
    return time_frames(partial(_frame, renderer, variant.scene(scene), size, variant), frames)


def run_sweep(renderer: Renderer, scene: Scene, size: tuple[int, int], variants: list[Variant], frames: int,
              rounds: int, progress: Callable[[str, int], ProgressBar]) -> SweepResult:
    """Measure and time ``variants`` of ``scene`` at ``size`` (``rounds`` x ``frames`` frames each);
    ``progress(description, total)`` makes a progress bar. The renderer's light epsilon is restored."""
    epsilon = renderer.light_epsilon
    load_before = os.getloadavg()
    try:
        start = time.perf_counter()
        ideal = render_ideal(renderer, scene, size)
        ideal_seconds = time.perf_counter() - start
        bar = progress("measuring the error", len(variants))
        results = []
        for variant in variants:
            results.append(measure_variant(renderer, scene, size, variant, ideal))
            bar.update()
        bar.close()
        bar = progress("timing", rounds * len(variants))
        batches = {n: partial(_batch, renderer, scene, size, v) for n, v in enumerate(variants)}
        samples = interleave(batches, rounds, frames, bar.update)
        bar.close()
    finally:
        renderer.light_epsilon = epsilon
    for n, result in enumerate(results):
        result.samples = samples[n]
    info = renderer.ctx.info
    machine = _machine({"ours": f"{info['GL_RENDERER']}, OpenGL {info['GL_VERSION']}"}, load_before,
                       os.getloadavg())
    front = pareto_front([(r.timing.wall.median, r.error.max_abs) for r in results])
    covered = int(np.count_nonzero(ideal.ids[..., 0]))
    return SweepResult(scene, size, frames, rounds, ideal_seconds, covered, machine, results, front)
