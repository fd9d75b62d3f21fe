"""What the error budget chose for the frame on screen, object by object, as the lab's panel and
stdout say it (``pygl_lighting.tradeoff.budget`` makes the choice). No GL.
"""

from __future__ import annotations

from dataclasses import dataclass

from pygl_lighting.model import Scene, Shading
from pygl_lighting.tradeoff.budget import Choice

SHADING_NAMES: dict[Shading, str] = {"vertex": "per vertex", "hybrid": "hybrid", "fragment": "per fragment"}


@dataclass(frozen=True, eq=False)  # compared by identity: one choice is one object
class BudgetView:
    """The budget's ``choice`` for ``scene`` (the scene shown, before the budget split it) at
    ``size`` pixels, where its measurement came from (``source``), and ``drawn``, the scene as the
    budget draws it (``tradeoff.budget.budget_scene``)."""

    scene: Scene
    size: tuple[int, int]
    choice: Choice
    source: str
    drawn: Scene

    def object_lines(self) -> list[tuple[str, str]]:
        """Per object: its name and what the budget chose for it, one frequency or, where its
        triangles take several, how many triangles each shades."""
        lines = []
        for obj, chosen in zip(self.scene.objects, self.choice.objects):
            if chosen.shading is not None:
                what = SHADING_NAMES[chosen.shading]
            else:
                what = "per triangle: " + ", ".join(f"{SHADING_NAMES[s]} {n}" for s, n in chosen.counts.items())
            lines.append((obj.name, what))
        return lines

    def summary(self) -> list[str]:
        """The lines the lab prints: the budget, one line an object, then the budget's reasons."""
        width, height = self.size
        return [f"budget: {self.choice.budget} at {width}x{height} ({self.source})",
                *(f"budget: {name}: {what}" for name, what in self.object_lines()),
                *(f"budget: why: {reason}" for reason in self.choice.reasons)]
