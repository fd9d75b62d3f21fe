"""When back faces may be culled without changing the image. No OpenGL here.

Seen from outside, a closed surface shows only its front faces: every line of sight enters it
(through a front face) before it leaves (through a back face), so each back-facing fragment lies
behind a front-facing one and the depth test would reject it anyway. Culling those back faces
before they are rasterised and shaded then changes no pixel's triangle, only the time: on
llvmpipe it halves the triangles of a closed mesh and the fragments shaded on it.
"""

from __future__ import annotations

import itertools
from functools import lru_cache

import numpy as np

from .geometry import build_mesh
from .model import MeshSource, PrimitiveMesh, SceneObject
from .transforms import transform_points

# The primitives that are closed surfaces (the plane is open: from below it shows its back).
CLOSED_PRIMITIVES = frozenset({"sphere", "torus", "cube"})


@lru_cache(maxsize=64)
def _box_corners(source: MeshSource) -> np.ndarray:
    """The 8 corners (8, 3) of the mesh's object-space bounding box."""
    positions = build_mesh(source).positions
    return np.array(list(itertools.product(*zip(positions.min(axis=0), positions.max(axis=0)))), np.float64)


def back_faces_hidden(obj: SceneObject, model_view: np.ndarray, near: float) -> bool:
    """Whether every back face of ``obj`` is hidden behind a front face of it, so that culling
    back faces leaves the image as it is: the mesh is a closed primitive, ``model_view`` keeps its
    winding (a mirroring transform turns front faces clockwise), and its whole bounding box lies
    beyond the near plane, so that the eye is outside it and no front face is clipped away to
    open a view of the inside. File meshes are never culled (they may be open)."""
    if not (isinstance(obj.mesh, PrimitiveMesh) and obj.mesh.kind in CLOSED_PRIMITIVES):
        return False
    if np.linalg.det(model_view[:3, :3]) <= 0.0:
        return False
    depth = -transform_points(model_view, _box_corners(obj.mesh))[:, 2]  # distance in front of the eye
    return bool(np.all(depth > near))
