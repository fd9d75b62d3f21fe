"""What a render can skip with a proof: lights too weak to matter on an object, objects outside the
view, and back faces hidden behind front ones. No OpenGL here; the render plan applies it, and the
oracle keeps every light and object (past MAX_LIGHTS lights, all but those provably below
LIGHT_EPSILON that sum to at most MANY_LIGHTS_TAIL), so ``check`` verifies the bound on every render.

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
face would have won a depth tie against a front face (at a silhouette, where the front face is
nearly edge-on, or on a wall thinner than the depth buffer resolves), the pixel now keeps the front
face's triangle. Nor is two-sided lighting needed there: every fragment drawn faces the eye, so the
one-sided program gives each the same colour (``plan``).

A mesh file is such a surface when ``encloses_outward`` proves it, in its object space:
- Closed: with vertices at the same position taken as one, every edge belongs to exactly two
  triangles, which run along it in opposite directions (trimesh's ``is_watertight`` and
  ``is_winding_consistent``). The triangles then bound the solid whose density at a point p is the
  surface's winding number w(p) around p; w changes by +1 where a line of sight enters through a
  front face (wound counter-clockwise seen from the eye) and by -1 where it leaves through a back face.
- Wound outward, with no part turned inside out: each connected piece has a positive signed volume
  V (the winding points its faces outward), and every triangle of it, joined to the piece's
  centroid c (the volume-weighted one), makes a tetrahedron of positive signed volume. The piece's
  solid is then the sum of those tetrahedra, all counted positively, so w(p) >= 0 everywhere (where a
  piece passes through itself so that w < 0 somewhere, as a dent pushed out through the far side
  does, some tetrahedron is negative: it fails, though its V is positive). A piece that is not
  star-shaped from its centroid (a torus, most scans) fails too, and keeps its back faces: the test
  is sufficient, not necessary.
- The eye outside: w = 0 outside the mesh's bounding box (some ray from there to infinity crosses
  no triangle), and the box lies wholly beyond the near plane (``back_faces_hidden``), which puts
  the eye outside it and keeps any front face from being clipped away to open a view of the inside.
  A model-view matrix that keeps orientation (det > 0) keeps every tetrahedron's sign, so the
  proof made in object space holds in eye space.
Along a line of sight from the eye w starts at 0 and never drops below 0, so the first surface it
meets raises w: a front face. The tests are computed in float64 on the positions and strict (a
tetrahedron of zero volume fails); the GPU rasterises their float32 roundings, where what rounding
can change is the depth ties above, as for the primitives.
"""

from __future__ import annotations

import itertools
import math
from functools import lru_cache

import numpy as np

from .geometry import build_mesh
from .model import (
    Camera,
    FileMesh,
    Light,
    MeshSource,
    PrimitiveMesh,
    Scene,
    SceneObject,
    base_mesh,
    lit_materials,
)
from .transforms import model_matrix, transform_points

# The default epsilon: 1e-7 per channel, below float32's resolution of a colour near 1 (2^-23 =
# 1.2e-7) and a 40,000th of an 8-bit step; the shader's own float32 arithmetic is off by more (about
# 1e-6), so a skip moves an 8-bit value only where the GPU's rounding already decides it by chance.
LIGHT_EPSILON = 1e-7
# With more lights than the light block holds, each light below LIGHT_EPSILON where it is left out
# (per view cluster, and in the oracle per batch of pixels) but their sum up to this: the tails of
# hundreds of attenuated lights, 1/(c2 d^2) each, add up to more than LIGHT_EPSILON everywhere, while
# 4e-6 is a fifth of check's float32 tolerance (2e-5) and a thousandth of an 8-bit step.
MANY_LIGHTS_TAIL = 4e-6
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
    """World-space centre and radius of a sphere holding every vertex of ``obj``: M = T R S
    stretches no length by more than the largest |scale| (M's spectral norm, without an SVD)."""
    centre, radius = _mesh_sphere(obj.mesh)
    m = model_matrix(obj.transform)
    return m[:3, :3] @ centre + m[:3, 3], radius * max(abs(s) for s in obj.transform.scale)


def attenuations(lights: tuple[Light, ...]) -> np.ndarray:
    """The lights' attenuation coefficients (lights, 3): c0, c1, c2."""
    return np.array([l.attenuation for l in lights], np.float64).reshape(-1, 3)


def attenuation_maxima(scene: Scene, c: np.ndarray, distance: np.ndarray) -> np.ndarray:
    """f_att's largest value (..., lights) over points at least ``distance`` from each light with
    coefficients ``c`` (lights, 3; ``attenuations``): c >= 0, so the denominator is smallest
    there; unclamped, a zero denominator is unbounded."""
    denominator = c[:, 0] + c[:, 1] * distance + c[:, 2] * distance * distance
    if scene.attenuation == "clamped":
        return 1.0 / np.maximum(denominator, 1.0)
    return np.divide(1.0, denominator, out=np.full_like(denominator, np.inf), where=denominator > 0.0)


def cone_maxima(lights: tuple[Light, ...], space: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """Per sphere (``centres`` (b, 3), ``radii`` (b,), in the space ``space`` (4, 4), a rigid motion,
    maps world space to) and light, the spot factor's largest value over the sphere (b, lights):
    cos(theta_min)^e, theta_min the smallest angle between the cone's axis and the sphere less
    _CONE_MARGIN_RAD; 1 without a cone or where the sphere holds the light, 0 where the sphere
    lies outside the cone."""
    maxima = np.ones((len(centres), len(lights)))
    spots = [i for i, light in enumerate(lights) if light.is_spot]
    if not spots:
        return maxima
    rotation = space[:3, :3]
    at = np.array([lights[i].vector for i in spots], np.float64) @ rotation.T + space[:3, 3]
    axes = np.array([lights[i].spot_direction for i in spots], np.float64) @ rotation.T
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    to_centre = centres[:, None, :] - at[None]
    distance = np.linalg.norm(to_centre, axis=2)
    inside = distance <= radii[:, None]
    outside = np.where(inside, 1.0, distance)  # > 0; inside, the factor is 1 whatever the angles give
    cosine = np.einsum("bsk,sk->bs", to_centre, axes) / outside
    spread = np.arcsin(np.clip(radii[:, None] / outside, 0.0, 1.0))
    theta_min = np.maximum(0.0, np.arccos(np.clip(cosine, -1.0, 1.0)) - spread - _CONE_MARGIN_RAD)
    cutoff = np.radians([lights[i].spot_cutoff_deg for i in spots])
    exponent = np.array([lights[i].spot_exponent for i in spots])
    factor = np.where(exponent > 0.0, np.maximum(np.cos(theta_min), 0.0) ** exponent, 1.0)
    maxima[:, spots] = np.where(inside, 1.0, np.where(theta_min > cutoff, 0.0, factor))
    return maxima


def contribution_bounds(strength: np.ndarray, positional: np.ndarray, attenuation: np.ndarray) -> np.ndarray:
    """The bound of each light's contribution (``light_strengths`` times the cone's bound), as
    ``strength`` times ``attenuation`` where ``positional`` (directional lights are never
    attenuated); a black light (or a cone that misses) bounds nothing, even with an unbounded attenuation."""
    factor = np.where(positional, attenuation, 1.0)
    bounds: np.ndarray = strength * np.where(strength > 0.0, factor, 0.0)  # never 0 * inf
    return bounds


def light_strengths(scene: Scene, obj: SceneObject, lights: tuple[Light, ...]) -> np.ndarray:
    """Per light, the largest channel of I_a k_a + I_d k_d + I_s k_s, each k the largest over
    ``obj``'s materials: what the light gives at most where f_att = spot = 1."""
    materials = lit_materials(scene, obj)
    colours = np.zeros((len(lights), 3))
    for term in ("ambient", "diffuse", "specular"):
        k = np.max([getattr(m, term)[:3] for m in materials], axis=0)
        colours += np.array([getattr(l, term)[:3] for l in lights], np.float64).reshape(-1, 3) * k
    return colours.max(axis=1, initial=0.0)


def spot_maxima(obj: SceneObject, lights: tuple[Light, ...]) -> np.ndarray:
    """Per light, its spot factor's largest value over ``obj``'s bounding sphere (1 without a cone)."""
    centre, radius = bounding_sphere(obj)
    maxima: np.ndarray = cone_maxima(lights, np.eye(4), centre[None], np.array([radius]))[0]
    return maxima


def light_bounds(scene: Scene, obj: SceneObject, lights: tuple[Light, ...]) -> np.ndarray:
    """Per light, the largest contribution it can make to one channel of any pixel of ``obj``."""
    centre, radius = bounding_sphere(obj)
    positional = np.array([l.type == "positional" for l in lights], bool)
    positions = np.array([l.vector for l in lights], np.float64).reshape(-1, 3)
    d_min = np.maximum(np.linalg.norm(positions - centre, axis=1) - radius, 0.0)
    attenuation = attenuation_maxima(scene, attenuations(lights), d_min)
    return contribution_bounds(light_strengths(scene, obj, lights) * spot_maxima(obj, lights), positional, attenuation)


def light_bound(scene: Scene, obj: SceneObject, light: Light) -> float:
    """The largest contribution ``light`` can make to one channel of any pixel of ``obj``."""
    return float(light_bounds(scene, obj, (light,))[0])


def kept_lights(bounds: np.ndarray, epsilon: float, each: float | None = None) -> np.ndarray:
    """Which lights stay, per row of ``bounds`` (..., lights): all but the weakest whose bounds sum
    to at most ``epsilon`` (0 keeps them all); with ``each``, only lights whose own bound is at
    most ``each`` may be left out."""
    if epsilon <= 0.0:
        return np.ones(bounds.shape, bool)
    if each is not None:
        bounds = np.where(bounds <= each, bounds, np.inf)
    order = np.argsort(bounds, axis=-1, kind="stable")
    skipped = np.cumsum(np.take_along_axis(bounds, order, axis=-1), axis=-1) <= epsilon
    kept = np.ones(bounds.shape, bool)
    np.put_along_axis(kept, order, ~skipped, axis=-1)
    return kept


def reaching_lights(scene: Scene, obj: SceneObject, lights: tuple[Light, ...], epsilon: float) -> tuple[Light, ...]:
    """``lights`` (in their order) less the weakest ones whose bounds sum to at most ``epsilon``;
    ``epsilon`` = 0 keeps them all."""
    if epsilon <= 0.0 or not lights:
        return lights
    kept = kept_lights(light_bounds(scene, obj, lights), epsilon)
    return tuple(light for light, keep in zip(lights, kept) if keep)


def strongest_lights(scene: Scene, obj: SceneObject, lights: tuple[Light, ...], count: int) -> tuple[Light, ...]:
    """The ``count`` of ``lights`` with the largest bounds on ``obj`` (in their order): not a proven
    skip, a baseline for comparisons."""
    if len(lights) <= count:
        return lights
    keep = set(np.argsort(-light_bounds(scene, obj, lights), kind="stable")[:count].tolist())
    return tuple(light for i, light in enumerate(lights) if i in keep)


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
def encloses_outward(source: PrimitiveMesh | FileMesh) -> bool:
    """Whether the mesh is a closed surface wound outward with no part turned inside out, so that
    an eye outside its bounding box sees none of its back faces (the proof is in the module's
    docstring): a closed primitive, or a mesh file that passes the tests there. Computed once per
    mesh (trimesh's edge grouping and a pass over the triangles: 0.8 s at 400k triangles here)."""
    if isinstance(source, PrimitiveMesh):
        return source.kind in CLOSED_PRIMITIVES
    import trimesh  # only mesh files come here, and build_mesh has loaded it

    mesh = build_mesh(source)
    # The same position is the same point of the surface, whatever the file's vertex order or
    # duplicates (UV seams): merged exactly, as trimesh's own merge would round them.
    points, inverse = np.unique(mesh.positions, axis=0, return_inverse=True)
    faces = inverse.reshape(-1)[mesh.indices.astype(np.int64)]
    surface = trimesh.Trimesh(points, faces, process=False)
    if not (surface.is_watertight and surface.is_winding_consistent):
        return False
    piece = trimesh.graph.connected_component_labels(surface.face_adjacency, node_count=len(faces))
    corners = points[faces]  # (triangles, 3 corners, xyz)
    pieces = int(piece.max()) + 1
    # Each piece's volume and centroid from tetrahedra on a point near it (its first vertex): the
    # sums do not depend on the point, and near it they lose the least to rounding.
    anchor = corners[np.unique(piece, return_index=True)[1], 0]
    volume = np.linalg.det(corners - anchor[piece][:, None]) / 6.0
    piece_volume = np.bincount(piece, volume, pieces)
    if not (piece_volume > 0.0).all():
        return False
    weighted = (corners.sum(axis=1) + anchor[piece]) / 4.0 * volume[:, None]
    centroid = np.stack([np.bincount(piece, weighted[:, k], pieces) for k in range(3)], axis=1) / piece_volume[:, None]
    return bool((np.linalg.det(corners - centroid[piece][:, None]) > 0.0).all())


@lru_cache(maxsize=64)
def box_corners(source: MeshSource) -> np.ndarray:
    """The 8 corners (8, 3) of the mesh's object-space bounding box."""
    positions = build_mesh(source).positions
    return np.array(list(itertools.product(*zip(positions.min(axis=0), positions.max(axis=0)))), np.float64)


def back_faces_hidden(obj: SceneObject, model_view: np.ndarray, near: float) -> bool:
    """Whether every back face of ``obj`` is hidden behind a front face of it, so that culling
    back faces leaves the image as it is: the mesh encloses a solid wound outward
    (``encloses_outward``: a closed primitive, or a mesh file proven so), ``model_view`` keeps its
    winding (a mirroring transform turns front faces clockwise), and its whole bounding box lies
    beyond the near plane, so that the eye is outside it and no front face is clipped away to
    open a view of the inside. A part of a mesh counts as its base: the error budget draws every
    part of it, so the front faces are all there."""
    if not encloses_outward(base_mesh(obj.mesh)):
        return False
    if np.linalg.det(model_view[:3, :3]) <= 0.0:
        return False
    depth = -transform_points(model_view, box_corners(obj.mesh))[:, 2]  # distance in front of the eye
    return bool(np.all(depth > near))
