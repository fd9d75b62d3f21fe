"""Float64 4x4 matrices in the column-vector convention (p' = M @ p), as GLSL uses them.

pyrr builds the matrices; it returns them for row vectors, hence the transposes.
"""

from __future__ import annotations

import numpy as np
import pyrr

from .model import Camera, Light, Transform


def model_matrix(t: Transform) -> np.ndarray:
    """M = T * Rz * Ry * Rx * S."""
    m = np.diag([*t.scale, 1.0])
    for axis, degrees in zip(np.eye(3), t.rotate_deg):
        if degrees:
            rotation = pyrr.matrix44.create_from_axis_rotation(axis, np.radians(degrees), dtype=np.float64).T
            m = rotation @ m
    translation = np.eye(4)
    translation[:3, 3] = t.translate
    return translation @ m


def view_matrix(camera: Camera) -> np.ndarray:
    """World -> eye space: the eye at the origin looking down -Z, ``up`` towards +Y."""
    return pyrr.matrix44.create_look_at(
        np.asarray(camera.eye, np.float64),
        np.asarray(camera.target, np.float64),
        np.asarray(camera.up, np.float64),
        dtype=np.float64,
    ).T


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
