"""Values as the command lines write them, parsed once for ``pygl-lighting``, the lab and the
benchmarks: image sizes ``WIDTHxHEIGHT`` and whole numbers. Made for argparse's ``type=``: a bad
value raises ``argparse.ArgumentTypeError`` saying what was expected, which argparse prints as one
error line, exit status 2."""

from __future__ import annotations

import argparse
from collections.abc import Callable

MAX_SIZE = 8192  # the oracle holds a few float64 images of this size: 2 GB each at 8192x8192


def parse_size(text: str) -> tuple[int, int]:
    """``"960x540"`` as ``(960, 540)``; each side in [1, 8192]."""
    try:
        width, height = (int(part) for part in text.lower().split("x"))
    except ValueError:  # not two parts, or a part that is not a whole number
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, e.g. 960x540, not {text!r}") from None
    if not (1 <= width <= MAX_SIZE and 1 <= height <= MAX_SIZE):
        raise argparse.ArgumentTypeError(f"width and height must be in [1, {MAX_SIZE}], not {text!r}")
    return width, height



def whole_number(minimum: int) -> Callable[[str], int]:
    """A parser of whole numbers >= ``minimum`` (``"3"`` as ``3``)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, not {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be >= {minimum}, not {text!r}")
        return value
    return parse
