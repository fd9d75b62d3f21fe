"""What every comparison is held to and what it reports: one :class:`Tolerance` and one
:class:`Report` family, shared by the oracle check (``pygl-lighting check``,
:mod:`pygl_lighting.oracle_report`), the image diff (``pygl-lighting diff``,
:mod:`pygl_lighting.image_diff`) and the ``pgl_golden`` fixture, which runs one or the other. No
OpenGL here.
"""

from __future__ import annotations

import json
import math
import numbers
from abc import ABC, abstractmethod
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

LSB8 = 1.0 / 255.0  # one step at 8 bits
_DEFAULT_MAX_ABS = 2e-5  # a float32 render's error where shading is smooth (the README's accuracy table)
LABEL_WIDTH = 24  # report values start in this column


def to_rgba8(image: np.ndarray) -> np.ndarray:
    """Float RGBA in [0, 1] to 8 bits, rounding to nearest as GL's unorm conversion does."""
    return np.round(np.clip(image, 0.0, 1.0) * 255.0).astype(np.uint8)


@dataclass(frozen=True, kw_only=True)
class Tolerance:
    """How far an image may be from its reference, and why, when not the default.

    ``threshold`` (default 1/255, one step at 8 bits; in [0, 1]): the largest abs difference a
    channel may have from the reference, on the [0, 1] scale (8-bit codes count as code/255). The
    image diff and the golden comparison hold every pixel to it; the oracle check holds the RGBA8
    render to it, against the oracle's value rounded to 8 bits.

    ``max_abs`` (default 2e-5): the largest abs error of a float32 render against the float64
    oracle. Only the oracle check has a float64 truth to hold a float render to, so only it reads
    ``max_abs``. It adds each pixel's float32 allowance (``oracle.float32_reach``, zero except
    where the image is steep or float32 ill-conditioned) to ``max_abs``, and to ``threshold`` in
    whole LSBs, rounded up; within float32 reach of one of the equation's switches it compares a
    pixel with the side nearest the render.

    ``allowed_bad_pixels`` (default 0): how many pixels may exceed their bound and still pass (in
    the oracle check, on each of its two renders). NaN and Inf always fail.

    ``reason``: anything but the defaults needs one (why this comparison may be looser, or must be
    stricter), so that each exception is recorded where it is made.
    """

    threshold: float = LSB8
    max_abs: float = _DEFAULT_MAX_ABS
    allowed_bad_pixels: int = 0
    reason: str = ""

    def __post_init__(self) -> None:
        for name in ("threshold", "max_abs"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise TypeError(f"Tolerance.{name} must be a number, not {value!r}")
        if problem := threshold_problem(self.threshold):
            raise ValueError(f"Tolerance.threshold {problem}, not {self.threshold!r}")
        if not (math.isfinite(self.max_abs) and self.max_abs >= 0):
            raise ValueError(f"Tolerance.max_abs must be finite and >= 0, not {self.max_abs!r}")
        if isinstance(self.allowed_bad_pixels, bool) or not isinstance(self.allowed_bad_pixels, numbers.Integral):
            raise TypeError(f"Tolerance.allowed_bad_pixels must be an int, not {self.allowed_bad_pixels!r}")
        if self.allowed_bad_pixels < 0:
            raise ValueError(f"Tolerance.allowed_bad_pixels must be >= 0, not {self.allowed_bad_pixels}")
        if not self.is_default and not self.reason.strip():
            raise ValueError(
                f"Tolerance(threshold={self.threshold!r}, max_abs={self.max_abs!r}, allowed_bad_pixels="
                f"{self.allowed_bad_pixels}) differs from the default (1/255, 2e-5, 0): give a reason= saying why"
            )

    @property
    def is_default(self) -> bool:
        """True for the default threshold (1/255), max_abs (2e-5) and allowance (0)."""
        return (self.threshold, self.max_abs, self.allowed_bad_pixels) == (LSB8, _DEFAULT_MAX_ABS, 0)


def threshold_problem(value: float) -> str | None:
    """What is wrong with ``value`` as a :attr:`Tolerance.threshold`, or None when it is valid."""
    if not (math.isfinite(value) and 0.0 <= value <= 1.0):
        return "must be in [0, 1] (the images' scale; N/255 for N steps at 8 bits)"
    return None


@dataclass(frozen=True)
class Report(ABC):
    """The outcome of a comparison: :class:`~pygl_lighting.oracle_report.OracleReport` (a render
    against the oracle) or :class:`~pygl_lighting.image_diff.DiffReport` (an image against
    another). Every report has its ``tolerance``, ``passed``, ``format()`` and ``to_json()``."""

    tolerance: Tolerance

    @property
    @abstractmethod
    def passed(self) -> bool:
        """Whether the compared image is within the tolerance."""

    @abstractmethod
    def rows(self) -> list[tuple[str, str]]:
        """The report's (label, value) lines, before the tolerance's reason and the verdict."""

    def format(self) -> str:
        """The report as aligned lines of text (values from column 24), ending in PASS or FAIL."""
        rows = self.rows()
        if self.tolerance.reason:
            rows.append(("tolerance reason", self.tolerance.reason))
        lines = [f"{label:<{LABEL_WIDTH}}{value}" for label, value in rows]
        lines.append("PASS" if self.passed else "FAIL")
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        """The report as plain data, ``passed`` included; NaN/Inf floats stay floats."""
        return {**asdict(self), "passed": self.passed}

    def to_json(self, indent: int | None = 2) -> str:
        """The report as strict JSON: non-finite numbers become the strings "inf", "-inf", "nan"."""
        return json.dumps(json_safe(self.to_dict()), indent=indent, allow_nan=False)


def format_values(values: tuple[float, ...]) -> str:
    """A pixel's channel values as ``(0.123456, ...)``, for the reports' worst pixel."""
    return "(" + ", ".join(f"{v:.6f}" for v in values) + ")"


def json_safe(value: Any) -> Any:
    """``value`` (plain data) with non-finite floats as the strings "inf", "-inf", "nan", as strict JSON needs."""
    if isinstance(value, float) and not math.isfinite(value):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, dict):
        return {key: json_safe(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(item) for item in value]
    return value
