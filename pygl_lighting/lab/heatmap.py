"""The lab's error overlay: each covered pixel's signed error on a diverging colour map, shaded by
the render's brightness in grey. The hue is the error's alone (the surface's own colour is not
mixed in), so a red error reads on a red surface; the grey shading keeps the shapes. No GL.
"""

from __future__ import annotations

import numpy as np

# Moreland's cool-warm diverging map ("Diverging Color Maps for Scientific Visualization", 2009),
# sampled at 9 points from -1 to 1: blue (darker than the oracle), a neutral grey at 0, red (brighter).
COOL_WARM = np.array([[59, 76, 192], [98, 130, 234], [141, 176, 254], [184, 208, 249], [221, 221, 221],
                      [245, 196, 173], [244, 154, 123], [222, 96, 77], [180, 4, 38]], np.float64) / 255.0
INVALID_RGB = (0, 255, 0)  # NaN or Inf in the render
SHADE_FLOOR = 0.45  # the darkest shading of the map's colours (a black surface), so that they stay legible
_LUMA = np.array([0.2126, 0.7152, 0.0722])  # Rec. 709


def diverging(t: np.ndarray) -> np.ndarray:
    """The cool-warm colours of ``t`` (clipped to [-1, 1]) as float RGB in [0, 1], shape (..., 3)."""
    position = (np.clip(t, -1.0, 1.0) + 1.0) / 2.0 * (len(COOL_WARM) - 1)
    low = np.minimum(np.floor(position).astype(np.intp), len(COOL_WARM) - 2)
    weight = (position - low)[..., None]
    return COOL_WARM[low] * (1.0 - weight) + COOL_WARM[low + 1] * weight


def signed_error(image: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Per pixel, ``image - reference`` in its channel of the largest magnitude, with its sign (H, W);
    0 where either is not finite."""
    with np.errstate(invalid="ignore", over="ignore"):
        diff = image.astype(np.float64) - reference
    diff = np.where(np.isfinite(diff), diff, 0.0)
    channel = np.abs(diff).argmax(axis=-1)[..., None]
    return np.take_along_axis(diff, channel, axis=-1)[..., 0]


def error_overlay(image: np.ndarray, reference: np.ndarray, shown8: np.ndarray, covered: np.ndarray,
                  full_scale: float) -> np.ndarray:
    """The overlay of ``image``'s error against ``reference`` as RGBA8 (H, W, 4): the diverging
    colour of error / ``full_scale``, times the brightness of ``shown8`` (the RGBA8 frame on screen)
    from SHADE_FLOOR to 1; green where ``image`` is NaN or Inf; opaque on ``covered`` pixels and
    transparent elsewhere."""
    luma = (shown8[..., :3] / 255.0) @ _LUMA
    shade = SHADE_FLOOR + (1.0 - SHADE_FLOOR) * luma
    rgb = np.round(diverging(signed_error(image, reference) / full_scale) * shade[..., None] * 255.0).astype(np.uint8)
    rgb[~np.isfinite(image).all(axis=-1)] = INVALID_RGB
    alpha = np.where(covered, 255, 0).astype(np.uint8)
    return np.concatenate([rgb, alpha[..., None]], axis=-1)
