"""Values as the shaders receive them (float32, subnormals flushed). No OpenGL here."""

from __future__ import annotations

import numpy as np


def gpu_float(value: float) -> float:
    """``value`` as a shader receives it: rounded to float32, with subnormals flushed to zero as
    many GPUs do (llvmpipe among them); the host sends this, and the oracle computes with it."""
    single = np.float32(value)
    return 0.0 if abs(single) < np.finfo(np.float32).tiny else float(single)


def spot_cos_cutoff(cutoff_deg: float) -> float:
    """cos(cutoff) as the shader receives it; exactly 0 at 90 degrees (cos(pi/2) is 6e-17 in
    floating point), so that a half-space spotlight lights the plane through its axis."""
    return 0.0 if cutoff_deg == 90.0 else gpu_float(np.cos(np.radians(cutoff_deg)))
