"""How far a peer's image is from ours: a timing of a different image is worthless.

Shading must agree within 1 LSB everywhere off the objects' edges. On an edge (a pixel next to
another object or the background) which surface covers the pixel centre depends on the last bits
of the vertex transform, which each renderer rounds its own way (VTK composes P V M in double,
fixed-function GL premultiplies its matrices): those pixels are counted, not held against the peer.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from ..model import Color
from . import BenchError


@dataclass(frozen=True)
class ImageDifference:
    """RGBA8 images compared channel by channel, in 8-bit codes (LSB). ``max_abs`` and
    ``over_1_lsb`` are over the pixels off the objects' edges, ``edge_over_1_lsb`` counts the
    pixels on them over 1 LSB; ``coverage`` the pixels that are background in one image only;
    ``covered`` the pixels that are not background in ours."""

    max_abs: int
    over_1_lsb: int
    edge_over_1_lsb: int
    coverage: int
    covered: int

    @property
    def matches(self) -> bool:
        """Every pixel off the objects' edges within 1 LSB."""
        return self.max_abs <= 1


def object_edges(objects: np.ndarray) -> np.ndarray:
    """Pixels whose 3x3 neighbourhood holds another object (or the background) than their own,
    from an (H, W) image of object numbers, 0 for the background."""
    return ndimage.maximum_filter(objects, size=3) != ndimage.minimum_filter(objects, size=3)


def image_difference(ours: np.ndarray, objects: np.ndarray | None, peer: np.ndarray,
                     background: Color) -> ImageDifference:
    """Compare (H, W, 4) uint8 images rendered over ``background``; ``objects`` (H, W) is ours's
    object number per pixel (0: background); None: no pixel counts as an edge."""
    if ours.shape != peer.shape:
        raise BenchError(f"the images to compare differ in shape: {ours.shape} (ours) and {peer.shape}")
    difference = np.abs(ours.astype(np.int16) - peer.astype(np.int16)).max(axis=-1)
    edges = object_edges(objects) if objects is not None else np.zeros(difference.shape, bool)
    clear = np.round(np.asarray(background) * 255).astype(np.int16)
    ours_covered = (ours != clear).any(axis=-1)
    peer_covered = (peer != clear).any(axis=-1)
    inside = difference[~edges]
    return ImageDifference(
        max_abs=int(inside.max(initial=0)),
        over_1_lsb=int(np.count_nonzero(inside > 1)),
        edge_over_1_lsb=int(np.count_nonzero(difference[edges] > 1)),
        coverage=int(np.count_nonzero(ours_covered != peer_covered)),
        covered=int(np.count_nonzero(ours_covered)),
    )
