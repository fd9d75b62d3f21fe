"""Render a scene and check every pixel against the oracle: what ``pygl-lighting check`` runs.
``judge`` is the part after the render, GL-free (the lab runs it in a thread of its own)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .model import Scene
from .oracle import float32_reach, reference_image
from .oracle_report import OracleReport, abs_error, compare_to_oracle
from .verdict import Report, Tolerance, to_rgba8

if TYPE_CHECKING:  # verify itself runs no GL: the caller's renderer does
    from .gl import Frame, Renderer


@dataclass(frozen=True)
class Check:
    """The outcome of ``check_scene``: the report, and the images it was computed from."""

    report: Report
    frame: Frame  # the float32 render, with coverage ids
    reference: np.ndarray  # the oracle's float64 image


# The stages of check_scene, in order, as it names them to its ``progress``.
CHECK_STAGES = ("render", "oracle", "comparison")


def check_scene(renderer: Renderer, scene: Scene, size: tuple[int, int], tolerance: Tolerance = Tolerance(),
                progress: Callable[[str], None] | None = None) -> Check:
    """Render ``scene`` to float32 (with coverage) and RGBA8, recompute it with the oracle, and
    compare. What float32 may make of a pixel (``oracle.float32_reach``: the allowance, and the
    sides of the switches within reach) is computed only where a render is off the reference by
    more than the tolerance. ``progress`` is called with each of CHECK_STAGES as it begins."""
    say = progress or (lambda stage: None)
    say("render")
    frame = renderer.render(scene, size, "f4", ids=True)
    frame8 = renderer.render(scene, size, "f1")
    assert frame.ids is not None  # rendered with ids=True
    say("oracle")
    reference = reference_image(scene, frame.ids)
    say("comparison")
    return Check(judge(scene, frame.color, frame8.color, frame.ids, reference, tolerance), frame, reference)


def judge(scene: Scene, color: np.ndarray, color8: np.ndarray, ids: np.ndarray, reference: np.ndarray,
          tolerance: Tolerance = Tolerance()) -> OracleReport:
    """The report on a render of ``scene`` (``color`` float32 and ``color8`` RGBA8 (H, W, 4), coverage
    ``ids``) against the oracle's ``reference`` image of it. What float32 may make of a pixel is
    computed only where a render is off the reference by more than the tolerance."""
    lsb = np.abs(color8.astype(np.int16) - to_rgba8(reference)).max(axis=-1) / 255.0
    suspects = (ids[..., 0] > 0) & ((abs_error(color, reference) > tolerance.max_abs) | (lsb > tolerance.threshold))
    reach = float32_reach(scene, ids, suspects, reference, (color, color8 / 255.0))
    return compare_to_oracle(color, reach.expected[0], ids, scene.background, color8, reach.allowance, tolerance,
                             expected_rgba8=reach.expected[1], ambiguous=reach.ambiguous,
                             undetermined=reach.undetermined)
