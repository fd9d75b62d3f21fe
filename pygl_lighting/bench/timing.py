"""Timing frames: wall-clock and process CPU time per frame, cases interleaved round by round.

The one timing loop of the project (``pygl-lighting bench`` and ``benchmarks/bench_frame.py``).
A frame must wait until the GL has finished it (``ctx.finish()``), so its time is the GPU's.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TypeVar

K = TypeVar("K")


@dataclass(frozen=True)
class Sample:
    """One frame's wall-clock time and the CPU time of the whole process (all its threads, so
    llvmpipe's rasteriser threads too), in milliseconds."""

    wall_ms: float
    cpu_ms: float


@dataclass(frozen=True)
class Stats:
    """Median and minimum of some timings (ms)."""

    median: float
    min: float

    @classmethod
    def of(cls, values: list[float]) -> Stats:
        return cls(statistics.median(values), min(values))


@dataclass(frozen=True)
class FrameStats:
    """Wall-clock and CPU statistics of some frames."""

    wall: Stats
    cpu: Stats

    @classmethod
    def of(cls, samples: list[Sample]) -> FrameStats:
        return cls(Stats.of([s.wall_ms for s in samples]), Stats.of([s.cpu_ms for s in samples]))


def time_frames(frame: Callable[[], object], frames: int) -> list[Sample]:
    """Run ``frame`` once untimed (to warm the caches another case used), then ``frames`` times timed."""
    frame()
    samples = []
    for _ in range(frames):
        wall, cpu = time.perf_counter(), time.process_time()
        frame()
        samples.append(Sample((time.perf_counter() - wall) * 1e3, (time.process_time() - cpu) * 1e3))
    return samples


def interleave(batches: Mapping[K, Callable[[int], list[Sample]]], rounds: int, frames: int,
               done: Callable[[], object] = lambda: None) -> dict[K, list[Sample]]:
    """Each round, ask every case in turn for a batch of ``frames`` timed frames (``batches[case](frames)``),
    so that noise from other processes hits all cases alike; ``done()`` after each batch."""
    samples: dict[K, list[Sample]] = {case: [] for case in batches}
    for _ in range(rounds):
        for case, batch in batches.items():
            samples[case] += batch(frames)
            done()
    return samples
