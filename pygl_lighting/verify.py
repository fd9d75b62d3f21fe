"""Render a scene and check every pixel against the oracle: what ``pygl-lighting check`` runs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gl import Frame, Renderer
from .model import Scene
from .oracle import reference_image, float32_allowance
from .oracle_report import abs_error, compare_to_oracle
from .verdict import Report, Tolerance


@dataclass(frozen=True)
class Check:
    """The outcome of ``check_scene``: the report, and the images it was computed from."""

    report: Report
    frame: Frame  # the float32 render, with coverage ids
    reference: np.ndarray  # the oracle's float64 image


def check_scene(renderer: Renderer, scene: Scene, size: tuple[int, int], tolerance: Tolerance = Tolerance()) -> Check:
    """Render ``scene`` to float32 (with coverage) and RGBA8, recompute it with the oracle, and
    compare. The float32 allowance is computed only where the error exceeds the tolerance."""
    frame = renderer.render(scene, size, "f4", ids=True)
    frame8 = renderer.render(scene, size, "f1")
    reference = reference_image(scene, frame.ids)
    suspects = (frame.ids[..., 0] > 0) & (abs_error(frame.color, reference) > tolerance.max_abs)
    allowance = float32_allowance(scene, frame.ids, suspects) if suspects.any() else None
    report = compare_to_oracle(frame.color, reference, frame.ids, scene.background, frame8.color, allowance, tolerance)
    return Check(report, frame, reference)
