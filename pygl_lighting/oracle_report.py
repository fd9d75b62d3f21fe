"""A GPU render measured against the oracle's reference image: :func:`compare_to_oracle` and its
:class:`OracleReport`. No OpenGL here; ``verify.check_scene`` renders and calls it.

Never RMS alone: the report gives the max abs error, the 99.9th percentile, pixels off by more
than 1 LSB at 8 bits, the worst pixel and where it is, and NaN/Inf counts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .verdict import LSB8, Report, Tolerance, format_values, to_rgba8


@dataclass(frozen=True)
class OracleReport(Report):
    """The comparison of a float render (and, when given, an RGBA8 render) with the reference.

    A covered pixel of the float render is bad when its error exceeds ``tolerance.max_abs`` plus
    its float32 allowance; a pixel of the RGBA8 render when it is off the oracle's rounded value by
    more than ``tolerance.threshold`` plus the allowance in LSBs, rounded up."""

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
    rgba8_pixels_beyond_allowance: int | None = None  # off by > threshold + the pixel's allowance

    @property
    def passed(self) -> bool:
        """No NaN/Inf, exact background, and at most ``tolerance.allowed_bad_pixels`` pixels beyond
        their tolerance plus allowance, on each render."""
        allowed = self.tolerance.allowed_bad_pixels
        return (
            self.nan_count == 0
            and self.inf_count == 0
            and self.reference_nonfinite == 0
            and self.background_mismatches == 0
            and self.pixels_beyond_allowance <= allowed
            and (self.rgba8_pixels_beyond_allowance or 0) <= allowed
        )

    def rows(self) -> list[tuple[str, str]]:
        tol = self.tolerance
        rows = [
            ("covered pixels", f"{self.covered_pixels}"),
            ("max abs error", f"{self.max_abs_error:.3e}"),
            ("99.9th percentile", f"{self.p999_abs_error:.3e}"),
            (f"pixels > {tol.max_abs:.0e}", f"{self.pixels_over_tolerance}, of which beyond their float32 "
                                            f"allowance: {self.pixels_beyond_allowance}"),
            ("pixels > 1 LSB (float)", f"{self.pixels_over_1lsb}"),
            ("worst pixel", f"x={self.worst_pixel[0]} y={self.worst_pixel[1]}  gpu {format_values(self.worst_actual)}"
                            f"  oracle {format_values(self.worst_expected)}"),
            ("NaN / Inf", f"{self.nan_count} / {self.inf_count} (oracle: {self.reference_nonfinite})"),
            ("background mismatches", f"{self.background_mismatches}"),
        ]
        if self.rgba8_max_lsb is not None:
            rows.append(("RGBA8", f"max {self.rgba8_max_lsb} LSB; pixels > {tol.threshold / LSB8:g} LSB beyond "
                                  f"their float32 allowance: {self.rgba8_pixels_beyond_allowance}"))
        if tol.allowed_bad_pixels:
            rows.append(("allowed bad pixels", f"{tol.allowed_bad_pixels} per render"))
        if self.covered_pixels == 0:
            rows.append(("warning", "no object covers any pixel, so only the background was compared"))
        return rows


def abs_error(actual: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """Per-pixel max abs error over the channels, (H, W); NaN counts as infinitely wrong."""
    error = np.abs(actual.astype(np.float64) - expected).max(axis=-1)
    return np.where(np.isnan(error), np.inf, error)


def compare_to_oracle(
    actual: np.ndarray,
    expected: np.ndarray,
    ids: np.ndarray,
    background: tuple[float, ...],
    actual_rgba8: np.ndarray | None = None,
    allowance: np.ndarray | None = None,
    tolerance: Tolerance = Tolerance(),
) -> OracleReport:
    """Compare a float render ``actual`` with the oracle's reference ``expected`` (both (H, W, 4))
    over the pixels the coverage ``ids`` marks; uncovered pixels must equal ``background`` exactly.
    ``actual_rgba8`` is the same scene rendered to RGBA8; ``allowance`` (H, W) is each pixel's
    float32 allowance, zero when not given."""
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
        # The LSBs beyond the allowance, on the [0, 1] scale as the image diff takes 8-bit codes (k / 255).
        beyond = (lsb - np.ceil(extra * 255.0)) / 255.0
        rgba8_over = int((beyond > tolerance.threshold).sum())
    values = error[covered]
    with np.errstate(invalid="ignore"):  # a NaN/Inf pixel (error inf) makes the percentile inf or NaN
        p999 = float(np.percentile(values, 99.9)) if values.size else 0.0
    return OracleReport(
        tolerance=tolerance,
        covered_pixels=int(covered.sum()),
        max_abs_error=float(values.max()) if values.size else 0.0,
        p999_abs_error=p999,
        pixels_over_1lsb=int((values > LSB8).sum()),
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
