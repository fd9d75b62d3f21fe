"""Render a scene and check every pixel against the oracle: what ``pygl-lighting check`` runs."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .gl import Frame, Renderer
from .model import Scene
from .oracle import float32_reach, reference_image
from .oracle_report import abs_error, compare_to_oracle
from .verdict import Report, Tolerance, to_rgba8


@dataclass(frozen=True)
class Check:
    """The outcome of ``check_scene``: the report, and the images it was computed from."""

    report: Report
    frame: Frame  # the float32 render, with coverage ids
    reference: np.ndarray  # the oracle's float64 image


def check_scene(renderer: Renderer, scene: Scene, size: tuple[int, int], tolerance: Tolerance = Tolerance()) -> Check:
    """Render ``scene`` to float32 (with coverage) and RGBA8, recompute it with the oracle, and
    compare. What float32 may make of a pixel (``oracle.float32_reach``: the allowance, and the
    sides of the switches within reach) is computed only where a render is off the reference by
    more than the tolerance."""
    frame = renderer.render(scene, size, "f4", ids=True)
    frame8 = renderer.render(scene, size, "f1")
    ids = frame.ids
    assert ids is not None  # rendered with ids=True
    reference = reference_image(scene, ids)
    lsb = np.abs(frame8.color.astype(np.int16) - to_rgba8(reference)).max(axis=-1) / 255.0
    suspects = (ids[..., 0] > 0) & ((abs_error(frame.color, reference) > tolerance.max_abs)
                                          | (lsb > tolerance.threshold))
    reach = float32_reach(scene, ids, suspects, reference, (frame.color, frame8.color / 255.0))
    report = compare_to_oracle(frame.color, reach.expected[0], ids, scene.background, frame8.color,
                               reach.allowance, tolerance, expected_rgba8=reach.expected[1],
                               ambiguous=reach.ambiguous, undetermined=reach.undetermined)
    return Check(report, frame, reference)
