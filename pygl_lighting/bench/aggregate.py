"""The bench's figures over many scenes: for each peer, the geometric mean, 90th percentile and
worst of ours / peer across the scenes where it was timed, and the scenes it was not, with why.

A ratio is a ratio of medians on one scene (``BenchResult.ratio``); the geometric mean is the mean
that treats 2x faster and 2x slower alike; p90 is linear interpolation between order statistics
(NumPy's default); worst is the largest ratio and its scene. A scene where a peer was not timed
(unsupported, or its image differs from ours) is not counted, and is listed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .cases import ALL_CASES
from .run import BenchResult

MEASURES = ("wall", "cpu")


@dataclass(frozen=True)
class Spread:
    """Geometric mean, p90 and worst of some ratios, and the scene of the worst."""

    geometric_mean: float
    p90: float
    worst: float
    worst_scene: str

    @classmethod
    def of(cls, ratios: dict[str, float]) -> Spread:
        """The spread of ``ratios`` (scene name -> ratio, at least one)."""
        values = np.array(list(ratios.values()))
        worst_scene = max(ratios, key=lambda name: ratios[name])
        return cls(math.exp(float(np.mean(np.log(values)))), float(np.percentile(values, 90)),
                   float(values.max()), worst_scene)


@dataclass(frozen=True)
class PeerAggregate:
    """One peer (a case reproducing one of ours) over the run's scenes: its spreads by measure
    (None where no scene was timed), and each scene not counted, with its status and reason."""

    peer: str
    ours: str
    timed: int
    scenes: int
    spreads: dict[str, Spread | None]
    not_counted: tuple[tuple[str, str], ...]


def aggregate(result: BenchResult) -> list[PeerAggregate]:
    """A ``PeerAggregate`` per peer case that ran, in table order."""
    aggregates = []
    for case in ALL_CASES:
        rows = [r for r in result.results if r.case == case]
        if not rows or case.reproduces is None:
            continue
        ratios: dict[str, dict[str, float]] = {measure: {} for measure in MEASURES}
        not_counted = []
        for r in rows:
            ratio = result.ratio(r)
            if ratio is None:
                not_counted.append((r.scene.name, r.status + (f": {r.reason}" if r.reason else "")))
                continue
            ratios["wall"][r.scene.name], ratios["cpu"][r.scene.name] = ratio.wall, ratio.cpu
        spreads = {measure: Spread.of(values) if values else None for measure, values in ratios.items()}
        aggregates.append(PeerAggregate(case.name, case.reproduces, len(ratios["wall"]), len(rows), spreads,
                                        tuple(not_counted)))
    return aggregates


def aggregate_json(aggregates: list[PeerAggregate]) -> list[dict]:
    """The aggregates as JSON data."""
    return [{"peer": a.peer, "ours": a.ours, "timed_scenes": a.timed, "scenes": a.scenes,
             **{measure: None if spread is None else {"geometric_mean": spread.geometric_mean, "p90": spread.p90,
                                                      "worst": spread.worst, "worst_scene": spread.worst_scene}
                for measure, spread in a.spreads.items()},
             "not_counted": [{"scene": scene, "why": why} for scene, why in a.not_counted]} for a in aggregates]


def _cells(spread: Spread | None) -> list[str]:
    if spread is None:
        return ["-", "-", "-"]
    return [f"{spread.geometric_mean:.2f}", f"{spread.p90:.2f}", f"{spread.worst:.2f} ({spread.worst_scene})"]


def aggregate_table(aggregates: list[PeerAggregate]) -> tuple[list[str], list[list[str]]]:
    """Header and rows: a row per peer with its spreads (wall, then CPU) and what was not counted."""
    header = ["ours / peer", "scenes timed", "geometric mean", "p90", "worst", "CPU geometric mean", "CPU p90",
              "CPU worst", "not counted"]
    rows = [[f"{a.ours} / {a.peer}", f"{a.timed} of {a.scenes}", *_cells(a.spreads["wall"]),
             *_cells(a.spreads["cpu"]), _not_counted(a)] for a in aggregates]
    return header, rows


def _not_counted(a: PeerAggregate) -> str:
    """How many scenes were not counted, by status ("unsupported: 3, image differs: 1"), or "none"."""
    statuses: dict[str, int] = {}
    for _, why in a.not_counted:
        status = why.split(":")[0]
        statuses[status] = statuses.get(status, 0) + 1
    return ", ".join(f"{status}: {count}" for status, count in statuses.items()) or "none"


def aggregate_lines(aggregates: list[PeerAggregate]) -> list[str]:
    """The terminal's lines: per peer, its wall and CPU spreads and the scenes not counted."""
    lines = []
    for a in aggregates:
        wall, cpu = a.spreads["wall"], a.spreads["cpu"]
        text = (f"{a.ours} / {a.peer}: timed on {a.timed} of {a.scenes} scenes" +
                ("" if wall is None or cpu is None else
                 f"; geometric mean {wall.geometric_mean:.2f}x (CPU {cpu.geometric_mean:.2f}x), p90 {wall.p90:.2f}x "
                 f"(CPU {cpu.p90:.2f}x), worst {wall.worst:.2f}x on {wall.worst_scene} (CPU {cpu.worst:.2f}x on "
                 f"{cpu.worst_scene})"))
        if a.not_counted:
            text += f"; not counted: {_not_counted(a)}"
        lines.append(text)
    return lines
