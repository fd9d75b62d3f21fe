"""A render's error against the ideal: the float64 oracle of the per-fragment equation on the
scene as given. No OpenGL here.

A pixel counts as **covered** when an object covers its centre in the ideal's coverage or in the
render's own (a lever that moves a silhouette, such as tessellation, is charged for the pixels it
adds or loses); every metric is over the covered pixels. A pixel's error is that of its channel
farthest from the ideal (RGBA).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..errors import PglError
from ..model import Scene, with_shading
from ..oracle import reference_image
from ..oracle_report import abs_error
from ..verdict import to_rgba8

PERCENTILE = 99.9


@dataclass(frozen=True)
class Ideal:
    """The ideal ``image`` (H, W, 4) float64 and the coverage ``ids`` (H, W, 2) it was computed on."""

    image: np.ndarray
    ids: np.ndarray

    @cached_property
    def codes(self) -> np.ndarray:
        """The ideal's 8-bit codes (H, W, 4) as int16, rounded as GL's unorm conversion does."""
        return to_rgba8(self.image).astype(np.int16)


def ideal_scene(scene: Scene) -> Scene:
    """``scene`` lit per fragment, every object: the equation the ideal evaluates."""
    return with_shading(scene, "fragment")


def ideal_of(scene: Scene, ids: np.ndarray) -> Ideal:
    """The ideal of ``scene`` on the coverage ``ids`` of its own render (as ``Renderer.render`` gives them)."""
    return Ideal(reference_image(ideal_scene(scene), ids), np.ascontiguousarray(ids))


@dataclass(frozen=True)
class ErrorStats:
    """A render against the ideal over the ``covered`` pixels: the largest abs error, its
    99.9th percentile and mean (on the [0, 1] scale); the largest difference of the 8-bit codes
    (``to_rgba8`` of a float render, as GL rounds) and how many pixels differ by more than 1;
    ``coverage_differs``: pixels covered by another object (or the background) than in the ideal."""

    covered: int
    max_abs: float
    p999: float
    mean: float
    max_lsb: int
    over_1_lsb: int
    coverage_differs: int


def _values(image: np.ndarray) -> np.ndarray:
    """An RGBA image on the [0, 1] scale, float64: 8-bit codes / 255, floats as they are."""
    return image / 255.0 if image.dtype == np.uint8 else image.astype(np.float64)


def _codes(image: np.ndarray) -> np.ndarray:
    """An RGBA image's 8-bit codes as int16: as stored, or a float image rounded as GL's unorm conversion does."""
    return (image if image.dtype == np.uint8 else to_rgba8(np.nan_to_num(image, nan=0.0))).astype(np.int16)


def signed_error(image: np.ndarray, ideal: Ideal) -> np.ndarray:
    """(H, W) float64: per pixel, image - ideal in the channel where it is largest in magnitude
    (NaN counts as an infinite error)."""
    difference = _values(image) - ideal.image
    difference = np.where(np.isnan(difference), np.inf, difference)
    channel = np.abs(difference).argmax(axis=-1)[..., None]
    return np.take_along_axis(difference, channel, axis=-1)[..., 0]


def covered_pixels(ideal: Ideal, ids: np.ndarray) -> np.ndarray:
    """(H, W) bool: an object covers the pixel in the ideal's coverage or in ``ids``."""
    return (ideal.ids[..., 0] > 0) | (ids[..., 0] > 0)


def lsb_error(image: np.ndarray, ideal: Ideal) -> np.ndarray:
    """(H, W) int: the largest difference of a channel's 8-bit code from the ideal's."""
    return np.abs(_codes(image) - ideal.codes).max(axis=-1)


def error_stats(image: np.ndarray, ideal: Ideal, ids: np.ndarray) -> ErrorStats:
    """``image`` (H, W, 4; uint8, float16 or float32), rendered with coverage ``ids``, against ``ideal``.
    PglError when no pixel is covered (there is nothing to measure)."""
    covered = covered_pixels(ideal, ids)
    if not covered.any():
        raise PglError("no object covers any pixel at this size: there is no error to measure")
    error = abs_error(_values(image), ideal.image)[covered]
    lsb = lsb_error(image, ideal)[covered]
    with np.errstate(invalid="ignore"):  # a NaN pixel's infinite error: the percentile interpolates inf - inf
        p999 = float(np.percentile(error, PERCENTILE))
    return ErrorStats(
        covered=int(covered.sum()),
        max_abs=float(error.max()),
        p999=p999,
        mean=float(error.mean()),
        max_lsb=int(lsb.max()),
        over_1_lsb=int(np.count_nonzero(lsb > 1)),
        coverage_differs=int(np.count_nonzero(ideal.ids[..., 0] != ids[..., 0])),
    )


def triangle_maxima(error: np.ndarray, ideal: Ideal, ids: np.ndarray, triangles: Sequence[int]) -> list[np.ndarray]:
    """Per object (index order), the largest of the per-pixel ``error`` (H, W) over each of its
    ``triangles[n]`` triangles' pixels, in the ideal's coverage or in ``ids``: (triangles[n],)
    arrays of ``error``'s dtype, 0 for a triangle covering no pixel. One pass over the pixels for
    all objects: each triangle has a place in one array of every object's triangles."""
    starts = np.concatenate([[0], np.cumsum(triangles, dtype=np.int64)])
    maxima = np.zeros(starts[-1], error.dtype)
    for coverage in (ideal.ids, ids):
        covered = coverage[..., 0] > 0
        objects, triangle = coverage[..., 0][covered], coverage[..., 1][covered]
        np.maximum.at(maxima, starts[objects - 1] + triangle, error[covered])
    return np.split(maxima, starts[1:-1])
