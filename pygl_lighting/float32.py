"""The numbers a shader computes with: float32, subnormals flushed to zero. No OpenGL here.

The host sends uniforms through these functions and the oracle computes with the same values, so
both start from what the GPU really holds.
"""

from __future__ import annotations

import numpy as np

# The smallest normal float32 magnitude, 2^-126: many GPUs (llvmpipe among them) flush anything
# smaller to zero.
FLOAT32_TINY = float(np.finfo(np.float32).tiny)


def flush_subnormals(values: np.ndarray) -> np.ndarray:
    """``values`` with every magnitude below FLOAT32_TINY (a float32 subnormal) set to 0, as the
    GPU does to the result of float32 arithmetic."""
    return np.where(np.abs(values) < FLOAT32_TINY, 0.0, values)


def gpu_float(value: float) -> float:
    """``value`` as a shader receives it: rounded to float32, then flushed like every float32 result
    (``flush_subnormals``); the host sends this, and the oracle computes with it."""
    return float(flush_subnormals(np.asarray(np.float32(value))))


def spot_cos_cutoff(cutoff_deg: float) -> float:
    """cos(cutoff) as the shader receives it; exactly 0 at 90 degrees (cos(pi/2) is 6e-17 in
    floating point), so that a half-space spotlight lights the plane through its axis."""
    return 0.0 if cutoff_deg == 90.0 else gpu_float(np.cos(np.radians(cutoff_deg)))
