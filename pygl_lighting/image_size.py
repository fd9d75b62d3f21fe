"""Image sizes as the command lines write them, ``WIDTHxHEIGHT``: the one parser that
``pygl-lighting``, the viewer and the benchmarks use."""

from __future__ import annotations

import argparse

MAX_SIZE = 8192  # the oracle holds a few float64 images of this size: 2 GB each at 8192x8192


def parse_size(text: str) -> tuple[int, int]:
    """``"960x540"`` as ``(960, 540)``; each side in [1, 8192].

    Made for argparse's ``type=``: a bad value raises ``argparse.ArgumentTypeError`` saying what
    was expected, which argparse prints as one error line under the usage, exit status 2.
    """
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:  # not two parts, or a part that is not a whole number
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, e.g. 960x540, not {text!r}") from None
    if not (1 <= width <= MAX_SIZE and 1 <= height <= MAX_SIZE):
        raise argparse.ArgumentTypeError(f"width and height must be in [1, {MAX_SIZE}], not {text!r}")
    return width, height
