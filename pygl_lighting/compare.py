"""Comparing a GPU render with the oracle's reference image. No OpenGL here.

Never RMS alone: the report gives the max abs error, the 99.9th percentile, pixels off by more
than 1 LSB at 8 bits, the worst pixel and where it is, and NaN/Inf counts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

LSB = 1.0 / 255.0


def to_rgba8(image: np.ndarray) -> np.ndarray:
    """Float RGBA in [0, 1] to 8 bits, rounding to nearest as GL's unorm conversion does."""
    return np.round(np.clip(image, 0.0, 1.0) * 255.0).astype(np.uint8)


@dataclass(frozen=True)
class Tolerance:
    """What a render may differ from the oracle by.

    Float target: ``max_abs`` per covered pixel, plus, where given, that pixel's float32 allowance
    (``oracle.float32_allowance``: what float32 arithmetic may change where the image is nearly
    discontinuous: grazing silhouettes, highlights cut off at the terminator).
    RGBA8 target: ``max_lsb_rgba8`` from the oracle's rounded value on every pixel, plus the
    allowance in LSBs, rounded up.
    """

    max_abs: float = 2e-5
    max_lsb_rgba8: int = 1


@dataclass(frozen=True)
class Report:
    """The comparison of a float render (and, when given, an RGBA8 render) with the reference."""

    tolerance: Tolerance
    covered_pixels: int
    max_abs_error: float
    p999_abs_error: float
    pixels_over_1lsb: int
    pixels_over_tolerance: int  # error > tolerance.max_abs
    pixels_beyond_allowance: int  # error > tolerance.max_abs + the pixel's allowance
    worst_pixel: tuple[int, int]  # (x, y), y = 0 at the top
    worst_actual: tuple[float, ...]
    worst_expected: tuple[float, ...]
    nan_count: int
    inf_count: int
    reference_nonfinite: int  # NaN/Inf values in the oracle's image: the equation left undefined
    background_mismatches: int
    rgba8_max_lsb: int | None = None
    rgba8_pixels_beyond_allowance: int | None = None  # off by > max_lsb_rgba8 + the pixel's allowance

    @property
    def passed(self) -> bool:
        """No NaN/Inf, exact background, and no pixel beyond its tolerance plus allowance."""
        return (
            self.nan_count == 0
            and self.inf_count == 0
            and self.reference_nonfinite == 0
            and self.background_mismatches == 0
            and self.pixels_beyond_allowance == 0
            and not self.rgba8_pixels_beyond_allowance
        )

    def format(self) -> str:
        """The report as aligned lines of text, ending in PASS or FAIL."""
        fmt = lambda values: "(" + ", ".join(f"{v:.6f}" for v in values) + ")"  # noqa: E731
        tol = self.tolerance
        lines = [
            f"covered pixels          {self.covered_pixels}",
            f"max abs error           {self.max_abs_error:.3e}",
            f"99.9th percentile       {self.p999_abs_error:.3e}",
            f"{'pixels > ' + format(tol.max_abs, '.0e'):<24}{self.pixels_over_tolerance}, of which beyond their "
            f"float32 allowance: {self.pixels_beyond_allowance}",
            f"pixels > 1 LSB (float)  {self.pixels_over_1lsb}",
            f"worst pixel             x={self.worst_pixel[0]} y={self.worst_pixel[1]}  "
            f"gpu {fmt(self.worst_actual)}  oracle {fmt(self.worst_expected)}",
            f"NaN / Inf               {self.nan_count} / {self.inf_count} (oracle: {self.reference_nonfinite})",
            f"background mismatches   {self.background_mismatches}",
        ]
        if self.rgba8_max_lsb is not None:
            lines.append(
                f"RGBA8                   max {self.rgba8_max_lsb} LSB; pixels > {tol.max_lsb_rgba8} LSB beyond "
                f"their float32 allowance: {self.rgba8_pixels_beyond_allowance}"
            )
        if self.covered_pixels == 0:
            lines.append("warning: no object covers any pixel, so only the background was compared")
        lines.append("PASS" if self.passed else "FAIL")
        return "\n".join(lines)


def abs_error(actual: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """Per-pixel max abs error over the channels, (H, W); NaN counts as infinitely wrong."""
    error = np.abs(actual.astype(np.float64) - expected).max(axis=-1)
    return np.where(np.isnan(error), np.inf, error)


def compare(
    actual: np.ndarray,
    expected: np.ndarray,
    ids: np.ndarray,
    background: tuple[float, ...],
    actual_rgba8: np.ndarray | None = None,
    allowance: np.ndarray | None = None,
    tolerance: Tolerance = Tolerance(),
) -> Report:
    """Compare a float render ``actual`` with the reference ``expected`` (both (H, W, 4)) over the
    pixels the coverage ``ids`` marks; uncovered pixels must equal ``background`` exactly.
    ``allowance`` (H, W) is each pixel's extra tolerance, zero when not given."""
    covered = ids[..., 0] > 0
    error = abs_error(actual, expected)
    covered_error = np.where(covered, error, 0.0)
    worst_y, worst_x = np.unravel_index(np.argmax(covered_error), covered_error.shape)
    # A NaN allowance (where the reference is NaN) allows nothing.
    extra = np.zeros(error.shape) if allowance is None else np.nan_to_num(allowance, nan=0.0)
    background_f32 = np.asarray(background, np.float32)
    rgba8_max = rgba8_over = None
    if actual_rgba8 is not None:
        # Over every pixel: the background must round the same way too.
        lsb = np.abs(actual_rgba8.astype(np.int16) - to_rgba8(expected).astype(np.int16)).max(axis=-1)
        rgba8_max = int(lsb.max())
        rgba8_over = int((lsb > tolerance.max_lsb_rgba8 + np.ceil(extra * 255.0)).sum())
    values = error[covered]
    return Report(
        tolerance=tolerance,
        covered_pixels=int(covered.sum()),
        max_abs_error=float(values.max()) if values.size else 0.0,
        p999_abs_error=float(np.percentile(values, 99.9)) if values.size else 0.0,
        pixels_over_1lsb=int((values > LSB).sum()),
        pixels_over_tolerance=int((values > tolerance.max_abs).sum()),
        pixels_beyond_allowance=int((covered & (error > tolerance.max_abs + extra)).sum()),
        worst_pixel=(int(worst_x), int(worst_y)),
        worst_actual=tuple(float(v) for v in actual[worst_y, worst_x]),
        worst_expected=tuple(float(v) for v in expected[worst_y, worst_x]),
        nan_count=int(np.isnan(actual).sum()),
        inf_count=int(np.isinf(actual).sum()),
        reference_nonfinite=int((~np.isfinite(expected)).sum()),
        background_mismatches=int((~covered & (actual != background_f32).any(axis=-1)).sum()),
        rgba8_max_lsb=rgba8_max,
        rgba8_pixels_beyond_allowance=rgba8_over,
    )
