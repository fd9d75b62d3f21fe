"""The Pareto front of (cost, error) points: those no other point beats on both. No OpenGL here."""

from __future__ import annotations

from collections.abc import Sequence


def pareto_front(points: Sequence[tuple[float, float]]) -> list[int]:
    """The indices of the points (cost, error) that no other point dominates (as cheap or cheaper
    and as accurate or more, better in one), cheapest first. Equal points are all on the front."""
    order = sorted(range(len(points)), key=lambda i: points[i])
    front: list[int] = []
    for i in order:
        error = points[i][1]
        if not front or error < points[front[-1]][1] or points[i] == points[front[-1]]:
            front.append(i)
    return front
