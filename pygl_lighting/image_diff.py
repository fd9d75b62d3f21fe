"""Comparing an image with another (what ``pygl-lighting diff`` and the golden checks run), for CI
and for users; the public names are gathered in :mod:`pygl_lighting.testing`.

``compare_images(actual, expected, tolerance)`` returns a :class:`DiffReport`, held to a
:class:`~pygl_lighting.verdict.Tolerance` (its ``threshold`` and ``allowed_bad_pixels``). Never RMS alone: the
report gives the max abs error per channel, the pixels over the threshold (count and fraction), the
worst pixel with both values, PSNR, NaN/Inf counts per image and, when the ``flip-evaluator``
package is installed, NVIDIA FLIP's mean perceptual error.

**Images** are NumPy arrays (H, W) or (H, W, C) with C in 1..4, or paths to a PNG (anything Pillow
reads) or a ``.npy`` file. Row 0 is the top row, so pixel ``(x, y)`` is ``image[y, x]``. 8-bit
images (uint8 arrays, and PNGs, which Pillow reads as L, LA, RGB or RGBA at 8 bits) are converted
to float as ``code / 255``, so 1 LSB is exactly 1/255; uint16 arrays and 16-bit greyscale PNGs as
``code / 65535``; float arrays are used as they are (float64). Between two images of the same
integer type the difference is taken on the integer codes, so a difference of k LSB is exactly
``k / 255``. Both images must have the same height, width and channel count.

**Pass/fail.** A pixel is *bad* when any channel differs by more than ``tolerance.threshold`` or
is NaN/Inf in either image. The comparison passes when at most ``tolerance.allowed_bad_pixels``
pixels are bad and neither image holds a NaN or Inf (those always fail).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Union

import numpy as np

from .errors import ImageError, ImageMismatchError
from .files import check_regular_file
from .verdict import LSB8, Report, Tolerance, format_values, to_rgba8
from .writing import write_atomically

ImageLike = Union[np.ndarray, str, "os.PathLike[str]"]
TRIPTYCH_LABELS = ("actual", "expected", "diff")
_CAPTION_HEIGHT = 14  # px above each triptych panel; Pillow's default font, at (2, 1), ends by row 13


@dataclass(frozen=True)
class DiffReport(Report):
    """The comparison of ``actual`` with ``expected``; values are on the [0, 1] scale."""

    actual_name: str  # the path, or "actual" for an array
    expected_name: str
    size: tuple[int, int]  # (width, height)
    channels: int
    max_abs_error: tuple[float, ...]  # per channel; inf where a value is NaN/Inf in either image
    bad_pixels: int  # pixels with a channel over tolerance.threshold, or NaN/Inf in either image
    bad_fraction: float  # bad_pixels / (width * height)
    worst_pixel: tuple[int, int]  # (x, y), y = 0 at the top; the first in row order on a tie
    worst_actual: tuple[float, ...]
    worst_expected: tuple[float, ...]
    psnr_db: float  # peak 1.0, over the values finite in both images; inf when they are equal
    nan_actual: int  # NaN values (not pixels) in each image
    inf_actual: int
    nan_expected: int
    inf_expected: int
    flip_mean: float | None = None  # NVIDIA FLIP (LDR, RGB, alpha ignored); None without flip-evaluator

    @property
    def passed(self) -> bool:
        """No NaN/Inf in either image and at most ``tolerance.allowed_bad_pixels`` bad pixels."""
        nonfinite = self.nan_actual + self.inf_actual + self.nan_expected + self.inf_expected
        return nonfinite == 0 and self.bad_pixels <= self.tolerance.allowed_bad_pixels

    def rows(self) -> list[tuple[str, str]]:
        names = _channel_names(self.channels)
        tol = self.tolerance
        width, height = self.size
        flip = "not available (pip install flip-evaluator)" if self.flip_mean is None else f"{self.flip_mean:.6f}"
        return [
            ("actual", self.actual_name),
            ("expected", self.expected_name),
            ("size", f"{width}x{height}, {self.channels} channel(s)"),
            ("max abs error", "  ".join(f"{n} {v:.3e}" for n, v in zip(names, self.max_abs_error))),
            (f"pixels > {tol.threshold:.3e}", f"{self.bad_pixels} of {width * height} "
                                              f"({100 * self.bad_fraction:.4f}%), {tol.allowed_bad_pixels} allowed"),
            ("worst pixel", f"x={self.worst_pixel[0]} y={self.worst_pixel[1]}  "
                            f"actual {format_values(self.worst_actual)}  "
                            f"expected {format_values(self.worst_expected)}"),
            ("PSNR", f"{self.psnr_db:.2f} dB"),
            ("NaN / Inf", f"actual {self.nan_actual} / {self.inf_actual}, "
                          f"expected {self.nan_expected} / {self.inf_expected}"),
            ("FLIP (mean)", flip),
        ]


def load_image(source: ImageLike, name: str | None = None) -> np.ndarray:
    """An image as float64 (H, W, C), converted as the module docstring says; ``name`` is used in
    error messages (default: the path, or "image")."""
    return _load(source, name or _default_name(source, "image")).values


def compare_images(
    actual: ImageLike, expected: ImageLike, tolerance: Tolerance = Tolerance(), *, flip: bool = True
) -> DiffReport:
    """Compare ``actual`` with ``expected`` (arrays or file paths). ``flip=False`` skips FLIP.

    Raises :class:`ImageError` for a missing or unreadable file, :class:`ImageMismatchError` when
    the sizes or channel counts differ.
    """
    a, e = _pair(actual, expected)
    diff = _signed_diff(a, e)
    finite = np.isfinite(a.values) & np.isfinite(e.values)
    error = np.where(finite, np.abs(diff), np.inf)  # (H, W, C)
    pixel_error = error.max(axis=-1)
    bad = int((pixel_error > tolerance.threshold).sum())
    worst_y, worst_x = np.unravel_index(np.argmax(pixel_error), pixel_error.shape)
    height, width, channels = a.values.shape
    squares = np.square(diff[finite])
    mse = float(squares.mean()) if squares.size else math.nan
    psnr = math.inf if mse == 0 else (10 * math.log10(1.0 / mse) if math.isfinite(mse) else math.nan)
    return DiffReport(
        tolerance=tolerance,
        actual_name=a.name,
        expected_name=e.name,
        size=(width, height),
        channels=channels,
        max_abs_error=tuple(float(v) for v in error.reshape(-1, channels).max(axis=0)),
        bad_pixels=bad,
        bad_fraction=bad / (width * height),
        worst_pixel=(int(worst_x), int(worst_y)),
        worst_actual=tuple(float(v) for v in a.values[worst_y, worst_x]),
        worst_expected=tuple(float(v) for v in e.values[worst_y, worst_x]),
        psnr_db=psnr,
        nan_actual=int(np.isnan(a.values).sum()),
        inf_actual=int(np.isinf(a.values).sum()),
        nan_expected=int(np.isnan(e.values).sum()),
        inf_expected=int(np.isinf(e.values).sum()),
        flip_mean=_flip_mean(a.values, e.values) if flip else None,
    )


def diff_heatmap(
    actual: ImageLike, expected: ImageLike, tolerance: Tolerance = Tolerance(), *, full_scale: float | None = None
) -> np.ndarray:
    """A signed picture of ``actual - expected`` as RGB8 (H, W, 3).

    Each pixel shows its channel with the largest ``|actual - expected|``, with that channel's sign:
    red where actual > expected, blue where actual < expected, black where equal. Brightness is
    ``|d| / full_scale``, clipped to 1, and ``full_scale`` defaults to twice the threshold (2/255
    when the threshold is 0): a difference of exactly the threshold is half bright (128 of 255),
    so any pixel brighter than half is over tolerance. Green marks NaN/Inf in either image.
    """
    return _heatmap(*_pair(actual, expected), tolerance, full_scale)


def _heatmap(a: _Image, e: _Image, tolerance: Tolerance, full_scale: float | None) -> np.ndarray:
    scale = full_scale if full_scale is not None else 2 * (tolerance.threshold or LSB8)
    if not (math.isfinite(scale) and scale > 0):
        raise ValueError(f"full_scale must be finite and > 0, not {scale!r}")
    diff = _signed_diff(a, e)
    finite = (np.isfinite(a.values) & np.isfinite(e.values)).all(axis=-1)
    diff = np.where(np.isfinite(diff), diff, 0.0)
    channel = np.abs(diff).argmax(axis=-1)[..., None]
    signed = np.take_along_axis(diff, channel, axis=-1)[..., 0]
    level = np.round(np.clip(np.abs(signed) / scale, 0.0, 1.0) * 255.0).astype(np.uint8)
    out = np.zeros((*signed.shape, 3), np.uint8)
    out[..., 0] = np.where(signed > 0, level, 0)
    out[..., 2] = np.where(signed < 0, level, 0)
    out[~finite] = (0, 255, 0)
    return out


def triptych(
    actual: ImageLike, expected: ImageLike, tolerance: Tolerance = Tolerance(), *, full_scale: float | None = None
) -> np.ndarray:
    """``actual | expected | heatmap`` side by side under their captions, as RGBA8 (14 + H, 3 W, 4).

    Each panel is captioned ``actual``, ``expected`` or ``diff`` (:data:`TRIPTYCH_LABELS`) in
    Pillow's default font, black on white, in a 14-pixel strip above it, cut off at the panel's
    width. The images are shown clipped to [0, 1] with their own alpha (opaque when they have none;
    grey images as grey; NaN as 0); the heatmap (:func:`diff_heatmap`) is opaque.
    """
    a, e = _pair(actual, expected)
    heat = _heatmap(a, e, tolerance, full_scale)
    opaque = np.full(heat.shape[:2] + (1,), 255, np.uint8)
    panels = (_display_rgba8(a.values), _display_rgba8(e.values), np.concatenate([heat, opaque], axis=-1))
    width = heat.shape[1]
    return np.concatenate([np.concatenate([_caption(label, width), panel])
                           for label, panel in zip(TRIPTYCH_LABELS, panels)], axis=1)


def write_heatmap(
    path: str | os.PathLike[str], actual: ImageLike, expected: ImageLike, tolerance: Tolerance = Tolerance(),
    *, full_scale: float | None = None,
) -> Path:
    """Write :func:`diff_heatmap` as an RGB PNG to ``path``; return the path."""
    return _save_png(path, diff_heatmap(actual, expected, tolerance, full_scale=full_scale))


def write_triptych(
    path: str | os.PathLike[str], actual: ImageLike, expected: ImageLike, tolerance: Tolerance = Tolerance(),
    *, full_scale: float | None = None,
) -> Path:
    """Write :func:`triptych` as an RGBA PNG to ``path``; return the path."""
    return _save_png(path, triptych(actual, expected, tolerance, full_scale=full_scale))


# --------------------------------------------------------------------------------------------
# Internals.


@dataclass(frozen=True)
class _Image:
    name: str
    values: np.ndarray  # float64 (H, W, C)
    codes: np.ndarray | None = None  # the integer codes, for integer images
    scale: int | None = None  # values = codes / scale


_INTEGER_SCALES = {np.dtype(np.uint8): 255, np.dtype(np.uint16): 65535}


def _default_name(source: ImageLike | _Image, fallback: str) -> str:
    if isinstance(source, _Image):
        return source.name
    return os.fspath(source) if isinstance(source, (str, os.PathLike)) else fallback


def _load(source: ImageLike | _Image, name: str) -> _Image:
    if isinstance(source, _Image):
        return source
    if isinstance(source, np.ndarray):
        array = source
    elif isinstance(source, (str, os.PathLike)):
        array = _read_file(Path(source), name)
    else:
        raise TypeError(f"{name}: expected a NumPy array or a file path, not {type(source).__name__}")
    if array.ndim == 2:
        array = array[..., None]
    if array.ndim != 3 or not 1 <= array.shape[-1] <= 4 or array.shape[0] == 0 or array.shape[1] == 0:
        raise ImageError(f"{name}: not an image: expected shape (H, W) or (H, W, C) with C in 1..4, "
                         f"got {tuple(array.shape)}")
    scale = _INTEGER_SCALES.get(array.dtype)
    if scale is not None:
        return _Image(name, array.astype(np.float64) / scale, array, scale)
    if array.dtype.kind != "f":
        raise ImageError(f"{name}: unsupported pixel type {array.dtype} (use uint8, uint16 or float)")
    return _Image(name, array.astype(np.float64))


def _read_file(path: Path, name: str) -> np.ndarray:
    from PIL import Image, UnidentifiedImageError

    if not path.exists():
        raise ImageError(f"{name}: image file not found")
    if path.is_dir():
        raise ImageError(f"{name}: is a directory, not an image file")
    try:
        check_regular_file(path)  # a FIFO or a device would block the read, or never end
        if path.suffix.lower() == ".npy":
            return np.load(path, allow_pickle=False)
        with Image.open(path) as image:
            if image.mode.startswith("I;16"):
                return np.asarray(image, dtype=np.uint16)
            if image.mode not in ("L", "LA", "RGB", "RGBA"):
                return np.asarray(image.convert("RGBA"))
            return np.asarray(image)
    except (OSError, ValueError, EOFError, UnidentifiedImageError, Image.DecompressionBombError) as exc:
        raise ImageError(f"{name}: cannot read the image ({exc})") from None


def _describe(image: np.ndarray) -> str:
    height, width, channels = image.shape
    return f"{width}x{height} with {channels} channel(s)"


def _pair(actual: ImageLike | _Image, expected: ImageLike | _Image) -> tuple[_Image, _Image]:
    a = _load(actual, _default_name(actual, "actual"))
    e = _load(expected, _default_name(expected, "expected"))
    if a.values.shape != e.values.shape:
        raise ImageMismatchError(f"image sizes differ: {a.name} is {_describe(a.values)}, "
                                 f"{e.name} is {_describe(e.values)}")
    return a, e


def _signed_diff(a: _Image, e: _Image) -> np.ndarray:
    """actual - expected, float64; exact (on the integer codes) between images of one integer type."""
    with np.errstate(invalid="ignore", over="ignore"):
        if a.codes is not None and e.codes is not None and a.scale is not None and a.scale == e.scale:
            return (a.codes.astype(np.int64) - e.codes.astype(np.int64)) / a.scale
        return a.values - e.values


def _rgb_for_flip(image: np.ndarray) -> np.ndarray:
    rgb = image[..., :3] if image.shape[-1] >= 3 else np.repeat(image[..., :1], 3, axis=-1)
    return np.ascontiguousarray(np.clip(np.nan_to_num(rgb, nan=0.0, posinf=1.0, neginf=0.0), 0.0, 1.0),
                                dtype=np.float32)


def _flip_mean(actual: np.ndarray, expected: np.ndarray) -> float | None:
    """NVIDIA FLIP's mean error (LDR, sRGB inputs, RGB only), or None without ``flip_evaluator``."""
    try:
        import flip_evaluator
    except ImportError:
        return None
    _, mean, _ = flip_evaluator.evaluate(_rgb_for_flip(expected), _rgb_for_flip(actual), "LDR",
                                         applyMagma=False)
    return float(mean)


def _display_rgba8(image: np.ndarray) -> np.ndarray:
    channels = image.shape[-1]
    colour = image[..., :3] if channels >= 3 else np.repeat(image[..., :1], 3, axis=-1)
    alpha = image[..., -1:] if channels in (2, 4) else np.ones(image.shape[:2] + (1,))
    rgba = np.nan_to_num(np.concatenate([colour, alpha], axis=-1), nan=0.0, posinf=1.0, neginf=0.0)
    return to_rgba8(rgba)


def _caption(text: str, width: int) -> np.ndarray:
    """``text`` in Pillow's default font, black on opaque white, as RGBA8 (14, width, 4)."""
    from PIL import Image, ImageDraw

    strip = Image.new("RGBA", (width, _CAPTION_HEIGHT), (255, 255, 255, 255))
    ImageDraw.Draw(strip).text((2, 1), text, fill=(0, 0, 0, 255))
    return np.asarray(strip)


def _save_png(path: str | os.PathLike[str], pixels: np.ndarray) -> Path:
    from PIL import Image

    path = Path(path)
    # (H, W, 3) uint8 is RGB, (H, W, 4) RGBA
    write_atomically(path, lambda temporary: Image.fromarray(pixels).save(temporary, format="PNG"))
    return path


def _channel_names(channels: int) -> tuple[str, ...]:
    return {1: ("L",), 2: ("L", "A"), 3: ("R", "G", "B"), 4: ("R", "G", "B", "A")}[channels]
