"""The whole measurement: start the renderers, render every case once and check the peers' images
against ours, then time the cases that may be timed, interleaved round by round."""

from __future__ import annotations

import contextlib
import os
import platform
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import UTC, datetime
from importlib import metadata
from typing import Any, Protocol

from . import BenchError
from .cases import Case, select_cases
from .engines import SKIP_ENGINES
from .images import ImageDifference, image_difference
from .scenes import BenchScene
from .timing import FrameStats, Sample, interleave
from .workers import EngineProcess, EngineUnavailable

PEER_ENGINES = ("fixed-function", "fixed-function, OSMesa", "vtk")


class ProgressBar(Protocol):
    """What the bench needs of a progress bar (tqdm's have it)."""

    def update(self, n: int = 1) -> Any: ...

    def close(self) -> Any: ...


class _Silent:
    """No progress bar."""

    def update(self, n: int = 1) -> None:
        pass

    def close(self) -> None:
        pass


@dataclass
class CaseResult:
    """One case on one scene. ``status``: "timed", "image differs" (a peer's image is more than
    1 LSB from ours somewhere off the objects' edges: not timed) or "unsupported" (the peer cannot
    express the scene)."""

    scene: BenchScene
    case: Case
    status: str = "timed"
    reason: str = ""
    difference: ImageDifference | None = None  # peers only
    samples: list[Sample] = field(default_factory=list)

    @property
    def stats(self) -> FrameStats | None:
        """None for a case not timed."""
        return FrameStats.of(self.samples) if self.samples else None


@dataclass(frozen=True)
class Ratio:
    """Ours / a peer: of the wall-clock medians, and of the CPU-time medians (steadier on a loaded machine)."""

    wall: float
    cpu: float


@dataclass
class BenchResult:
    frames: int
    rounds: int
    peers: bool
    machine: dict[str, Any]
    scenes: list[BenchScene]
    results: list[CaseResult]
    unavailable: dict[str, str]  # engine -> why it could not start

    def find(self, scene: BenchScene, case_name: str) -> CaseResult | None:
        return next((r for r in self.results if r.scene is scene and r.case.name == case_name), None)

    def ratio(self, result: CaseResult) -> Ratio | None:
        """For a timed peer: the medians of the case of ours it reproduces divided by its own."""
        ours = self.find(result.scene, result.case.reproduces) if result.case.reproduces else None
        ours_stats, peer_stats = (ours.stats if ours else None), result.stats
        if ours_stats is None or peer_stats is None:
            return None
        return Ratio(ours_stats.wall.median / peer_stats.wall.median, ours_stats.cpu.median / peer_stats.cpu.median)


def run_bench(scenes: list[BenchScene], frames: int, rounds: int, peers: bool,
              progress: Callable[[str, int], ProgressBar] | None = None, skips: bool = False) -> BenchResult:
    """Measure ``scenes``: ``rounds`` rounds of ``frames`` frames per case, with the peers if ``peers``
    and our renderer without each of its skips if ``skips``;
    ``progress(description, total)`` makes a progress bar (tqdm does), none by default. The renderers
    run in spawned processes, so a script calling this must do so under ``if __name__ == "__main__":``."""
    progress = progress or (lambda description, total: _Silent())
    load_before = os.getloadavg()
    processes: dict[str, EngineProcess] = {}
    unavailable: dict[str, str] = {}
    try:
        for engine in ("ours", *(PEER_ENGINES if peers else ()), *(SKIP_ENGINES if skips else ())):
            try:
                processes[engine] = EngineProcess(engine)
            except EngineUnavailable as exc:
                unavailable[engine] = str(exc)
        if "ours" in unavailable:
            raise BenchError(f"our renderer cannot start: {unavailable['ours']}")
        cases = select_cases(set(processes))
        results = _prepare(scenes, cases, processes, progress("rendering once, comparing", len(scenes) * len(cases)))
        timed = [r for r in results if r.status == "timed"]
        bar = progress("timing", rounds * len(timed))
        batches = {n: _batch(processes[r.case.engine], _key(r.scene, r.case, scenes)) for n, r in enumerate(timed)}
        samples = interleave(batches, rounds, frames, bar.update)
        bar.close()
        for n, r in enumerate(timed):
            r.samples = samples[n]
        renderers = {engine: process.info for engine, process in processes.items()}
    finally:
        for process in processes.values():
            process.close()
    machine = _machine(renderers, load_before, os.getloadavg())
    return BenchResult(frames, rounds, peers, machine, scenes, results, unavailable)


def _key(scene: BenchScene, case: Case, scenes: list[BenchScene]) -> tuple[int, str]:
    return scenes.index(scene), case.name


def _batch(process: EngineProcess, key: tuple[int, str]) -> Callable[[int], list[Sample]]:
    return lambda frames: process.time(key, frames)


def _prepare(scenes: list[BenchScene], cases: list[Case], processes: dict[str, EngineProcess],
             bar: ProgressBar) -> list[CaseResult]:
    """Render every case once (compiling and uploading), and compare each peer's image with ours."""
    results = []
    for bench_scene in scenes:
        ours_images = {}
        for case in cases:
            result = CaseResult(bench_scene, case)
            scene = case.scene(bench_scene.scene)
            kind, detail = processes[case.engine].prepare(_key(bench_scene, case, scenes), scene, bench_scene.size)
            if kind == "unsupported":
                result.status, result.reason = "unsupported", detail
            elif case.reproduces is None:
                ours_images[case.name] = detail
            elif case.reproduces not in ours_images:
                result.status, result.reason = "unsupported", f"{case.reproduces} did not render"
            else:
                ours, objects = ours_images[case.reproduces]
                result.difference = image_difference(ours, objects, detail[0], scene.background)
                if not result.difference.matches:
                    result.status = "image differs"
                    result.reason = f"{result.difference.max_abs} LSB from {case.reproduces}"
            results.append(result)
            bar.update()
    bar.close()
    return results


def _machine(renderers: dict[str, str], load_before: tuple[float, ...], load_after: tuple[float, ...]) -> dict:
    versions = {}
    for package in ("pygl_lighting", "moderngl", "numpy", "vtk"):
        with contextlib.suppress(metadata.PackageNotFoundError):  # vtk is optional
            versions[package] = metadata.version(package)
    return {
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "platform": platform.platform(),
        "processor": platform.machine(),
        "cpu_count": os.cpu_count(),
        "python": platform.python_version(),
        "LP_NUM_THREADS": os.environ.get("LP_NUM_THREADS"),
        "load_average_before": list(load_before),
        "load_average_after": list(load_after),
        "renderers": renderers,
        "versions": versions,
    }
