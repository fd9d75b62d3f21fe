"""The oracle for the frame on screen, in a background thread, so that the window stays responsive.

The window renders the frame's float32 image with its coverage and its RGBA8 image (GL calls stay
on the window's thread); the job then computes the oracle's reference image batch by batch through
``interpolate`` and ``shade`` (so that it can say how far it is) and judges the frame against it as
``pygl-lighting check`` does (``pygl_lighting.verify.judge``). No GL here.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np

from pygl_lighting.model import Scene
from pygl_lighting.oracle import interpolate, shade
from pygl_lighting.oracle_report import OracleReport, abs_error
from pygl_lighting.verdict import Tolerance
from pygl_lighting.verify import judge

from .heatmap import error_overlay

_REFERENCE_SHARE = 0.9  # of the progress bar: the reference image; the rest is the allowance
_SMALLEST_SCALE = 1e-9  # the automatic full scale of an image equal to the oracle everywhere


HeatmapSource = Literal["float32", "rgba8"]  # the float32 render, or the RGBA8 image on screen


@dataclass(frozen=True, eq=False)  # compared by identity: one check is one object
class Checked:
    """A finished check: the report, and the renders and the oracle's reference it compares."""

    report: OracleReport
    color: np.ndarray  # float32 (H, W, 4), top row first
    color8: np.ndarray  # uint8 (H, W, 4): what the window shows
    reference: np.ndarray  # float64 (H, W, 4)
    covered: np.ndarray  # bool (H, W): the pixels an object covers

    def heatmap(self, source: HeatmapSource, full_scale: float | None) -> np.ndarray:
        """The signed error of ``source`` as an RGBA8 overlay (H, W, 4), ``heatmap.error_overlay``:
        blue where the render is darker than the oracle, grey where equal, red where brighter (green:
        NaN/Inf) at ``full_scale`` (default: the largest error), opaque on the covered pixels and
        transparent on the background (the report holds it to the float32 background exactly)."""
        scale = full_scale or self.largest_error(source)
        return error_overlay(self._image(source), self.reference, self.color8, self.covered, scale)

    def largest_error(self, source: HeatmapSource) -> float:
        """The largest finite error of ``source`` on a covered pixel (the heatmap's automatic full scale)."""
        error = np.where(self.covered, abs_error(self._image(source), self.reference), 0.0)
        return max(float(error[np.isfinite(error)].max(initial=0.0)), _SMALLEST_SCALE)

    def _image(self, source: HeatmapSource) -> np.ndarray:
        return self.color.astype(np.float64) if source == "float32" else self.color8 / 255.0


class OracleJob:
    """Checks ``scene``'s render (``color`` float32 and ``ids`` coverage, ``color8`` RGBA8) in a
    daemon thread. ``progress`` runs from 0 to 1; when ``done``, ``result`` or ``error`` is set,
    and ``wake`` has been called (e.g. glfw.post_empty_event, to wake a waiting event loop)."""

    def __init__(self, scene: Scene, color: np.ndarray, ids: np.ndarray, color8: np.ndarray,
                 wake: Callable[[], None], tolerance: Tolerance = Tolerance()) -> None:
        self.scene = scene
        self.progress = 0.0
        self.result: Checked | None = None
        self.error: str | None = None
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._run, args=(color, ids, color8, tolerance, wake), daemon=True)
        self._thread.start()

    @property
    def done(self) -> bool:
        return self._done.is_set()

    def wait(self, timeout: float | None = None) -> bool:
        """Block until the job is done (at most ``timeout`` seconds); whether it is."""
        return self._done.wait(timeout)

    def _run(self, color: np.ndarray, ids: np.ndarray, color8: np.ndarray, tolerance: Tolerance,
             wake: Callable[[], None]) -> None:
        try:
            reference = self._reference(ids)
            report = judge(self.scene, color, color8, ids, reference, tolerance)
            self.result = Checked(report, color, color8, reference, ids[..., 0] > 0)
            self.progress = 1.0
        except Exception as exc:  # shown in the panel: the window must survive a failed check
            self.error = f"{type(exc).__name__}: {exc}"
        finally:
            self._done.set()
            wake()

    def _reference(self, ids: np.ndarray) -> np.ndarray:
        """``oracle.reference_image(scene, ids)``, updating ``progress`` after each batch."""
        height, width = ids.shape[:2]
        image = np.empty((height * width, 4))
        image[:] = self.scene.background
        covered = max(int((ids[..., 0] > 0).sum()), 1)
        shaded = 0
        for samples in interpolate(self.scene, ids):
            image[samples.pixels] = shade(samples, self.scene)
            shaded += len(samples.pixels)
            self.progress = _REFERENCE_SHARE * shaded / covered
        return image.reshape(height, width, 4)
