"""What a render can skip with a proof: lights too weak to matter on an object, objects outside the
view, and back faces hidden behind front ones. No OpenGL here; the render plan applies it, and the
oracle keeps every light and object, so ``check`` verifies the bound on every render.

A light's largest possible contribution to any point of an object, per channel, is bounded over
the object's bounding sphere (centre c, radius r):

    f_att(d_min) * spot_max * (I_a k_a + I_d k_d + I_s k_s),   d_min = max(0, |L_pos - c| - r)

since max(N.L, 0) <= 1 and S <= 1; spot_max = max(cos theta_min, 0)^e, theta_min the smallest angle
between the cone's axis and the sphere (0 outside the cone: the whole sphere lies outside it);
k the largest constant over the object's materials, which a vertex colour or a texel in [0, 1]
only scales down. Clamping to [0, 1], a texture's modulation and per-vertex interpolation never
increase a difference. Lights are skipped, weakest first, while the sum of the skipped bounds
stays at most epsilon: the image then differs from the all-lights one by at most epsilon per
channel.

Back faces: seen from outside, a closed surface shows only its front faces: every line of sight
enters it (through a front face) before it leaves (through a back face), so each back-facing
fragment lies behind a front-facing one and the depth test would reject it anyway. Culling those
back faces before they are rasterised and shaded changes no pixel's coverage, only the time (on
llvmpipe it halves the triangles of a closed mesh and the fragments shaded on it); where a back
face would have won a depth tie against a nearly edge-on front face at a silhouette, the pixel now
keeps the front face's triangle.
"""

from __future__ import annotations

import itertools
import math
from functools import lru_cache

import numpy as np

from .geometry import build_mesh
from .model import (
    Camera,
    Light,
    MeshPart,
    MeshSource,
    PrimitiveMesh,
    Scene,
    SceneObject,
    lit_materials,
)
from .transforms import model_matrix, transform_points

# The default epsilon: 1e-7 per channel, below float32's resolution of a colour near 1 (2^-23 =
# 1.2e-7) and a 40,000th of an 8-bit step; the shader's own float32 arithmetic is off by more (about
# 1e-6), so a skip moves an 8-bit value only where the GPU's rounding already decides it by chance.
LIGHT_EPSILON = 1e-7
# Angular margin on a spotlight's cone: the GPU compares -L.D with cos(cutoff) in float32.
_CONE_MARGIN_RAD = 1e-3
# The primitives that are closed surfaces (the plane is open: from below it shows its back).
CLOSED_PRIMITIVES = frozenset({"sphere", "torus", "cube"})


@lru_cache(maxsize=256)
def _mesh_sphere(source: MeshSource) -> tuple[np.ndarray, float]:
    positions = build_mesh(source).positions
    if not len(positions):
        return np.zeros(3), 0.0
    centre = (positions.min(axis=0) + positions.max(axis=0)) / 2.0
    return centre, float(np.sqrt(((positions - centre) ** 2).sum(axis=1).max()))


def bounding_sphere(obj: SceneObject) -> tuple[np.ndarray, float]:
    """World-space centre and radius of a sphere holding every vertex of ``obj``."""
    centre, radius = _mesh_sphere(obj.mesh)
    m = model_matrix(obj.transform)
    return m[:3, :3] @ centre + m[:3, 3], radius * float(np.linalg.norm(m[:3, :3], 2))


def _attenuation_max(light: Light, d_min: float, clamped: bool) -> float:
    c0, c1, c2 = light.attenuation
    denominator = c0 + c1 * d_min + c2 * d_min * d_min  # the smallest over the sphere: c >= 0
    if clamped:
        return 1.0 if denominator <= 1.0 else 1.0 / denominator
    return math.inf if denominator <= 0.0 else 1.0 / denominator


def _spot_max(light: Light, to_centre: np.ndarray, distance: float, radius: float) -> float:
    if not light.is_spot or distance <= radius:
        return 1.0
    axis = np.asarray(light.spot_direction, np.float64)
    cosine = float(np.dot(to_centre, axis) / (distance * np.linalg.norm(axis)))
    theta_min = max(0.0, math.acos(max(-1.0, min(1.0, cosine))) - math.asin(radius / distance) - _CONE_MARGIN_RAD)
    if theta_min > math.radians(light.spot_cutoff_deg):
        return 0.0
    return max(math.cos(theta_min), 0.0) ** light.spot_exponent if light.spot_exponent else 1.0


def light_bound(scene: Scene, obj: SceneObject, light: Light) -> float:
    """The largest contribution ``light`` can make to one channel of any pixel of ``obj``."""
    materials = lit_materials(scene, obj)
    colours = np.zeros(3)
    for term in ("ambient", "diffuse", "specular"):
        k = np.max([getattr(m, term)[:3] for m in materials], axis=0)
        colours += np.asarray(getattr(light, term)[:3]) * k
    strength = float(colours.max())
    if light.type == "directional" or strength == 0.0:
        return strength
    centre, radius = bounding_sphere(obj)
    to_centre = centre - np.asarray(light.vector, np.float64)
    distance = float(np.linalg.norm(to_centre))
    d_min = max(0.0, distance - radius)
    attenuation = _attenuation_max(light, d_min, scene.attenuation == "clamped")
    factor = attenuation * _spot_max(light, to_centre, distance, radius)
    return factor * strength if factor else 0.0


def reaching_lights(scene: Scene, obj: SceneObject, lights: tuple[Light, ...], epsilon: float) -> tuple[Light, ...]:
    """``lights`` (in their order) less the weakest ones whose bounds sum to at most ``epsilon``;
    ``epsilon`` = 0 keeps them all."""
    if epsilon <= 0.0:
        return lights
    bounds = [light_bound(scene, obj, light) for light in lights]
    skipped, total = set(), 0.0
    for i in sorted(range(len(lights)), key=bounds.__getitem__):
        if total + bounds[i] > epsilon:
            break
        total += bounds[i]
        skipped.add(i)
    return tuple(light for i, light in enumerate(lights) if i not in skipped)


def in_view(camera: Camera, aspect: float, obj: SceneObject, view: np.ndarray) -> bool:
    """False only where ``obj``'s bounding sphere lies wholly outside the view frustum."""
    centre, radius = bounding_sphere(obj)
    c = view[:3, :3] @ centre + view[:3, 3]
    if c[2] - radius > -camera.near or c[2] + radius < -camera.far:
        return False
    tan_y = math.tan(math.radians(camera.fov_y_deg) / 2.0)
    tan_x = tan_y * aspect
    for nx, ny, t in ((1.0, 0.0, tan_x), (-1.0, 0.0, tan_x), (0.0, 1.0, tan_y), (0.0, -1.0, tan_y)):
        # the inward normal of a side plane through the eye: (nx, ny, -t) / |.|
        if (nx * c[0] + ny * c[1] - t * c[2]) / math.sqrt(1.0 + t * t) < -radius:
            return False
    return True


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
    open a view of the inside. File meshes are never culled (they may be open). A part of a mesh
    counts as its base: the error budget draws every part of it, so the front faces are all there."""
    base = obj.mesh.mesh if isinstance(obj.mesh, MeshPart) else obj.mesh
    if not (isinstance(base, PrimitiveMesh) and base.kind in CLOSED_PRIMITIVES):
        return False
    if np.linalg.det(model_view[:3, :3]) <= 0.0:
        return False
    depth = -transform_points(model_view, _box_corners(obj.mesh))[:, 2]  # distance in front of the eye
    return bool(np.all(depth > near))
