"""A GPU render measured against the oracle's reference image: :func:`compare_to_oracle` and its
:class:`OracleReport`. No OpenGL here; ``verify.check_scene`` renders and calls it.

Never RMS alone: the report gives the max abs error, the 99.9th percentile, pixels off by more
than 1 LSB at 8 bits, the worst pixel and where it is, and NaN/Inf counts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .verdict import LSB8, Report, Tolerance, format_values, to_rgba8

# The largest share of the covered pixels a passing check may leave uncompared (undetermined): past
# it, too little of the image was verified for a pass to mean anything. Ordinary scenes leave none
# (the default scene and every example at 160x100: 0); 9 to 64 lights lying in a floor's plane
# leave 12-19 % of it at 160x100, each pixel within reach of more switches than are enumerated.
MAX_UNDETERMINED_SHARE = 0.05


@dataclass(frozen=True)
class OracleReport(Report):
    """The comparison of a float render (and, when given, an RGBA8 render) with the reference.

    A compared pixel of the float render is bad when its error exceeds ``tolerance.max_abs`` plus
    its float32 allowance; a pixel of the RGBA8 render when it is off the oracle's rounded value by
    more than ``tolerance.threshold`` plus the allowance in LSBs, rounded up. Every covered pixel is
    compared but the undetermined ones (see ``oracle.float32_reach``); where a pixel lies within
    float32 reach of a switch of the equation, the reference is the side nearest the render, and
    the pixel counts as ambiguous when that is not the side exact arithmetic takes."""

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
    ambiguous_pixels: int = 0  # compared with another side of a switch than exact arithmetic's
    undetermined_pixels: int = 0  # covered, but left uncompared: float32 decides nothing there

    @property
    def compared_pixels(self) -> int:
        """The covered pixels that were compared with the reference."""
        return self.covered_pixels - self.undetermined_pixels

    @property
    def undetermined_share(self) -> float:
        """The share of the covered pixels left uncompared (0 with none covered)."""
        return self.undetermined_pixels / self.covered_pixels if self.covered_pixels else 0.0

    @property
    def passed(self) -> bool:
        """Some pixel compared, at most MAX_UNDETERMINED_SHARE of them left out, no NaN/Inf, exact
        background, and at most ``tolerance.allowed_bad_pixels`` pixels beyond their tolerance plus
        allowance, on each render."""
        allowed = self.tolerance.allowed_bad_pixels
        return (
            self.compared_pixels > 0
            and self.undetermined_share <= MAX_UNDETERMINED_SHARE
            and self.nan_count == 0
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
        if self.ambiguous_pixels:
            rows.append(("ambiguous pixels", f"{self.ambiguous_pixels}: within float32 reach of a switch (specular "
                                             "gate, spotlight cone), compared with the side the render took"))
        if self.undetermined_pixels:
            rows.append(("undetermined pixels", f"{self.undetermined_pixels} ({self.undetermined_share:.1%} of the "
                                                "covered): not compared, float32 cannot place their samples "
                                                "(triangles too thin) or decide their switches"))
        if tol.allowed_bad_pixels:
            rows.append(("allowed bad pixels", f"{tol.allowed_bad_pixels} per render"))
        if self.covered_pixels == 0:
            rows.append(("failed", "no pixel of the scene is covered: no object is in view, so nothing was "
                                   "compared (check the camera, the transforms and the mesh coordinates)"))
        elif self.compared_pixels == 0:
            rows.append(("failed", "no covered pixel could be compared: every one is undetermined"))
        elif self.undetermined_share > MAX_UNDETERMINED_SHARE:
            rows.append(("failed", f"{self.undetermined_share:.1%} of the covered pixels are undetermined, more than "
                                   f"the {MAX_UNDETERMINED_SHARE:.0%} a check may leave uncompared "
                                   "(MAX_UNDETERMINED_SHARE): too little was verified; move lights off the "
                                   "surfaces' planes, or render larger"))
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
    expected_rgba8: np.ndarray | None = None,
    ambiguous: np.ndarray | None = None,
    undetermined: np.ndarray | None = None,
) -> OracleReport:
    """Compare a float render ``actual`` with the oracle's reference ``expected`` (both (H, W, 4))
    over the pixels the coverage ``ids`` marks; uncovered pixels must equal ``background`` exactly.
    ``actual_rgba8`` is the same scene rendered to RGBA8, compared with ``expected_rgba8`` (default
    ``expected``) rounded; ``allowance`` (H, W) is each pixel's float32 allowance, zero when not
    given. ``ambiguous`` and ``undetermined`` (H, W) are ``oracle.float32_reach``'s masks: the
    first is counted, the second's pixels are left out."""
    covered = ids[..., 0] > 0
    left_out = np.zeros(covered.shape, bool) if undetermined is None else undetermined & covered
    compared = covered & ~left_out
    error = abs_error(actual, expected)
    compared_error = np.where(compared, error, 0.0)
    worst_y, worst_x = np.unravel_index(np.argmax(compared_error), compared_error.shape)
    # A NaN allowance (where the reference is NaN) allows nothing.
    extra = np.zeros(error.shape) if allowance is None else np.nan_to_num(allowance, nan=0.0)
    background_f32 = np.asarray(background, np.float32)
    rgba8_max = rgba8_over = None
    if actual_rgba8 is not None:
        rounded = to_rgba8(expected if expected_rgba8 is None else expected_rgba8)
        lsb = np.abs(actual_rgba8.astype(np.int16) - rounded.astype(np.int16)).max(axis=-1)
        lsb[left_out] = 0  # over every other pixel: the background must round the same way too
        rgba8_max = int(lsb.max())
        # The LSBs beyond the allowance, on the [0, 1] scale as the image diff takes 8-bit codes (k / 255).
        beyond = (lsb - np.ceil(extra * 255.0)) / 255.0
        rgba8_over = int((beyond > tolerance.threshold).sum())
    values = error[compared]
    with np.errstate(invalid="ignore"):  # a NaN/Inf pixel (error inf) makes the percentile inf or NaN
        p999 = float(np.percentile(values, 99.9)) if values.size else 0.0
    return OracleReport(
        tolerance=tolerance,
        covered_pixels=int(covered.sum()),
        max_abs_error=float(values.max()) if values.size else 0.0,
        p999_abs_error=p999,
        pixels_over_1lsb=int((values > LSB8).sum()),
        pixels_over_tolerance=int((values > tolerance.max_abs).sum()),
        pixels_beyond_allowance=int((compared & (error > tolerance.max_abs + extra)).sum()),
        worst_pixel=(int(worst_x), int(worst_y)),
        worst_actual=tuple(float(v) for v in actual[worst_y, worst_x]),
        worst_expected=tuple(float(v) for v in expected[worst_y, worst_x]),
        nan_count=int(np.isnan(actual).sum()),
        inf_count=int(np.isinf(actual).sum()),
        reference_nonfinite=int((~np.isfinite(expected)).sum()),
        background_mismatches=int((~covered & (actual != background_f32).any(axis=-1)).sum()),
        rgba8_max_lsb=rgba8_max,
        rgba8_pixels_beyond_allowance=rgba8_over,
        ambiguous_pixels=0 if ambiguous is None else int((ambiguous & compared).sum()),
        undetermined_pixels=int(left_out.sum()),
    )
