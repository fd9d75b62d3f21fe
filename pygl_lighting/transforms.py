"""Float64 4x4 matrices in the column-vector convention (p' = M @ p), as GLSL uses them.

pyrr builds the projection; it returns matrices for row vectors, hence the transpose.
"""

from __future__ import annotations

import numpy as np
import pyrr

from .errors import SceneError
from .model import Camera, Light, Transform

# The smallest |up x forward| (both unit) that leaves a view basis: below it, up is (nearly) zero
# or parallel to the viewing direction and the camera's roll is decided by rounding.
_MIN_BASIS_SINE = 1e-6


def _cos_sin(degrees: float) -> tuple[float, float]:
    """cos and sin of an angle in degrees, exact at multiples of 90 (np.cos(pi/2) is 6e-17), so that
    a quarter turn keeps zero coordinates zero and the planes they make exactly planar."""
    quarter, rest = divmod(degrees, 90.0)
    if rest == 0.0:
        return [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][int(quarter) % 4]
    radians = np.radians(degrees)
    return float(np.cos(radians)), float(np.sin(radians))


def _rotation(axis: int, degrees: float) -> np.ndarray:
    """The 4x4 rotation by ``degrees`` about the world axis ``axis`` (0 X, 1 Y, 2 Z), right-handed."""
    c, s = _cos_sin(degrees)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]  # the plane the rotation turns, from i towards j
    m = np.eye(4)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def model_matrix(t: Transform) -> np.ndarray:
    """M = T * Rz * Ry * Rx * S."""
    m = np.diag([*t.scale, 1.0])
    for axis, degrees in enumerate(t.rotate_deg):
        if degrees:
            m = _rotation(axis, degrees) @ m
    translation = np.eye(4)
    translation[:3, 3] = t.translate
    return translation @ m


def view_matrix(camera: Camera) -> np.ndarray:
    """World -> eye space: the eye at the origin looking down -Z, ``up`` towards +Y. Raises
    SceneError where eye, target and up leave no basis (target at the eye, up zero or parallel to
    the viewing direction, or numbers so large or small that the basis overflows or underflows)."""
    eye, target, up = (np.asarray(v, np.float64) for v in (camera.eye, camera.target, camera.up))
    with np.errstate(all="ignore"):  # overflow and underflow are what the checks below catch
        forward = unit_vector(target - eye)
        if not np.isfinite(forward).all():
            raise SceneError("camera", f"eye {camera.eye}, target {camera.target} and up {camera.up} give no "
                                       "view direction: target must differ from eye, with finite coordinates")
        side = np.cross(forward, unit_vector(up))
        sine = np.sqrt(side @ side)
        if not sine >= _MIN_BASIS_SINE:
            direction = tuple(float(x) for x in target - eye)
            raise SceneError("camera.up", f"{camera.up} leaves no view basis: it must be a non-zero vector not "
                                          f"parallel to the viewing direction (target - eye = {direction})")
    side = side / sine
    true_up = np.cross(side, forward)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = side, true_up, -forward
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def unit_vector(v: np.ndarray) -> np.ndarray:
    """v / |v|, scaled first so that tiny or huge components neither underflow nor overflow; NaN for 0."""
    v = v / np.abs(v).max()
    return v / np.sqrt(v @ v)


def projection_matrix(camera: Camera, aspect: float) -> np.ndarray:
    """Eye -> clip space (OpenGL's symmetric frustum, depth to [-1, 1])."""
    return pyrr.matrix44.create_perspective_projection(
        camera.fov_y_deg, aspect, camera.near, camera.far, dtype=np.float64
    ).T


def normal_matrix(model_view: np.ndarray) -> np.ndarray:
    """Inverse transpose of the upper 3x3: maps normals so they stay perpendicular to surfaces."""
    return np.linalg.inv(model_view[:3, :3]).T


def transform_points(m: np.ndarray, points: np.ndarray, homogeneous: bool = False) -> np.ndarray:
    """Apply a 4x4 matrix to (n, 3) points (w = 1): (n, 3) for an affine ``m``, or all four
    homogeneous coordinates (n, 4) with ``homogeneous`` (for a projection)."""
    if homogeneous:
        return points @ m[:, :3].T + m[:, 3]
    return points @ m[:3, :3].T + m[:3, 3]


def light_vector(m: np.ndarray, light: Light) -> np.ndarray:
    """A light's vector in the space ``m`` maps to: a direction is rotated, a position transformed.
    ``m`` must be rigid (a view matrix), or directions would be skewed."""
    v = np.asarray(light.vector, np.float64)
    return m[:3, :3] @ v if light.type == "directional" else transform_points(m, v[None])[0]
