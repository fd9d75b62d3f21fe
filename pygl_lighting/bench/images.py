"""How far a peer's image is from ours: a timing of a different image is worthless."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import Color
from . import BenchError


@dataclass(frozen=True)
class ImageDifference:
    """RGBA8 images compared channel by channel, in 8-bit codes (LSB). ``coverage`` counts the
    pixels that are background in one image only (a difference in rasterisation, not shading);
    ``covered`` the pixels that are not background in ours."""

    max_abs: int
    over_1_lsb: int
    coverage: int
    covered: int

    @property
    def matches(self) -> bool:
        """Every pixel within 1 LSB, silhouettes included."""
        return self.max_abs <= 1


def image_difference(ours: np.ndarray, peer: np.ndarray, background: Color) -> ImageDifference:
    """Compare two (H, W, 4) uint8 images rendered over the ``background`` colour."""
    if ours.shape != peer.shape:
        raise BenchError(f"the images to compare differ in shape: {ours.shape} (ours) and {peer.shape}")
    difference = np.abs(ours.astype(np.int16) - peer.astype(np.int16)).max(axis=-1)
    clear = np.round(np.asarray(background) * 255).astype(np.int16)
    ours_covered = (ours != clear).any(axis=-1)
    peer_covered = (peer != clear).any(axis=-1)
    return ImageDifference(
        max_abs=int(difference.max()),
        over_1_lsb=int(np.count_nonzero(difference > 1)),
        coverage=int(np.count_nonzero(ours_covered != peer_covered)),
        covered=int(np.count_nonzero(ours_covered)),
    )
