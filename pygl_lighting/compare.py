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

    On a float target: the max abs error over all covered pixels, and its 99.9th percentile. The
    two differ because at grazing silhouettes (N.V near 0) a float32 rasteriser's barycentrics are
    ill-conditioned: llvmpipe is off by up to ~1e-4 there however finely the mesh is tessellated,
    while the bulk of pixels stays below 1e-5. On RGBA8: LSBs from the oracle's rounded value.
    """

    max_abs: float = 2.5e-4
    p999_abs: float = 2e-5
    max_lsb_rgba8: int = 1


@dataclass(frozen=True)
class Report:
    """The comparison of a float render (and, when given, an RGBA8 render) with the reference."""

    covered_pixels: int
    max_abs_error: float
    p999_abs_error: float
    pixels_over_1lsb: int
    worst_pixel: tuple[int, int]  # (x, y), y = 0 at the top
    worst_actual: tuple[float, ...]
    worst_expected: tuple[float, ...]
    nan_count: int
    inf_count: int
    background_mismatches: int
    rgba8_max_lsb: int | None = None
    rgba8_pixels_over_1lsb: int | None = None

    def passed(self, tolerance: Tolerance = Tolerance()) -> bool:
        return (
            self.nan_count == 0
            and self.inf_count == 0
            and self.background_mismatches == 0
            and self.max_abs_error <= tolerance.max_abs
            and self.p999_abs_error <= tolerance.p999_abs
            and (self.rgba8_max_lsb is None or self.rgba8_max_lsb <= tolerance.max_lsb_rgba8)
        )

    def format(self, tolerance: Tolerance = Tolerance()) -> str:
        fmt = lambda values: "(" + ", ".join(f"{v:.6f}" for v in values) + ")"  # noqa: E731
        lines = [
            f"covered pixels          {self.covered_pixels}",
            f"max abs error           {self.max_abs_error:.3e}   (tolerance {tolerance.max_abs:.1e})",
            f"99.9th percentile       {self.p999_abs_error:.3e}   (tolerance {tolerance.p999_abs:.1e})",
            f"pixels > 1 LSB (float)  {self.pixels_over_1lsb}",
            f"worst pixel             x={self.worst_pixel[0]} y={self.worst_pixel[1]}  "
            f"gpu {fmt(self.worst_actual)}  oracle {fmt(self.worst_expected)}",
            f"NaN / Inf               {self.nan_count} / {self.inf_count}",
            f"background mismatches   {self.background_mismatches}",
        ]
        if self.rgba8_max_lsb is not None:
            lines.append(
                f"RGBA8 max error         {self.rgba8_max_lsb} LSB, {self.rgba8_pixels_over_1lsb} pixels > 1 LSB"
                f"   (tolerance {tolerance.max_lsb_rgba8} LSB)"
            )
        lines.append("PASS" if self.passed(tolerance) else "FAIL")
        return "\n".join(lines)


def compare(
    actual: np.ndarray,
    expected: np.ndarray,
    ids: np.ndarray,
    background: tuple[float, ...],
    actual_rgba8: np.ndarray | None = None,
) -> Report:
    """Compare a float render ``actual`` with the reference ``expected`` (both (H, W, 4)) over the
    pixels the coverage ``ids`` marks; uncovered pixels must equal ``background`` exactly."""
    covered = ids[..., 0] > 0
    nan_count = int(np.isnan(actual).sum())
    inf_count = int(np.isinf(actual).sum())
    error = np.abs(actual.astype(np.float64) - expected).max(axis=-1)
    error = np.where(np.isnan(error), np.inf, error)  # a NaN is the worst error there is
    covered_error = np.where(covered, error, 0.0)
    worst_y, worst_x = np.unravel_index(np.argmax(covered_error), covered_error.shape)
    background_f32 = np.asarray(background, np.float32)
    background_mismatches = int((~covered & (actual != background_f32).any(axis=-1)).sum())
    rgba8_max = rgba8_over = None
    if actual_rgba8 is not None:
        # Over every pixel: the background must round the same way too.
        lsb = np.abs(actual_rgba8.astype(np.int16) - to_rgba8(expected).astype(np.int16)).max(axis=-1)
        rgba8_max, rgba8_over = int(lsb.max()), int((lsb > 1).sum())
    values = error[covered]
    return Report(
        covered_pixels=int(covered.sum()),
        max_abs_error=float(values.max()) if values.size else 0.0,
        p999_abs_error=float(np.percentile(values, 99.9)) if values.size else 0.0,
        pixels_over_1lsb=int((values > LSB).sum()),
        worst_pixel=(int(worst_x), int(worst_y)),
        worst_actual=tuple(float(v) for v in actual[worst_y, worst_x]),
        worst_expected=tuple(float(v) for v in expected[worst_y, worst_x]),
        nan_count=nan_count,
        inf_count=inf_count,
        background_mismatches=background_mismatches,
        rgba8_max_lsb=rgba8_max,
        rgba8_pixels_over_1lsb=rgba8_over,
    )
