"""The float64 reference image: the whole pipeline, given only which triangle covers each pixel.

The GPU is trusted for coverage alone (the ID target: object index + 1 and triangle index per
pixel). For every covered pixel centre the oracle redoes, in float64, in two steps:

- ``interpolate``: the vertex transforms and the perspective-correct interpolation at the sample
  of the position, normal and material attributes (per fragment), or the barycentric weights of
  the triangle's vertices (per vertex): ``SurfaceSamples``;
- ``shade``: the lighting of those samples, after interpolation (per fragment) or at the vertices
  with the colour clamped, then interpolated (per vertex), or both (hybrid: the Gouraud terms per
  vertex, the specular term per fragment), and the texture environment.

``reference_image`` composes them. ``float32_reach`` says what the GPU's float32 arithmetic may
legitimately make of some pixels: an allowance for its smooth effects, and where a pixel sits
within float32 reach of one of the equation's switches (the specular gate, a spotlight's cone),
the colour of each side. No OpenGL here, and no Python loop over pixels or triangles (only over
objects, lights, batches of pixels and the sides of switches).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, fields, replace
from functools import partial
from typing import Literal

import numpy as np

from .culling import (
    MANY_LIGHTS_TAIL,
    attenuation_maxima,
    attenuations,
    cone_maxima,
    contribution_bounds,
    kept_lights,
    light_strengths,
)
from .geometry import build_mesh, require
from .lighting import Edges, Lighting, SpaceLight, Switches, edges
from .lighting import shade as lighting_equation
from .model import (
    MAX_LIGHTS,
    Attribute,
    Light,
    Material,
    Scene,
    SceneObject,
    Shading,
    lit_materials,
    map_materials,
    shading_of,
    specular_model_of,
)
from .progress import report
from .surface import PointAttributes, surface_material, texture_environment
from .transforms import light_vector, model_matrix, normal_matrix, projection_matrix, transform_points, view_matrix

LightingSpace = Literal["eye", "world"]
_CHUNK = 8192  # pixels per batch
# The most a light the oracle leaves out may give a pixel (1e-7 per channel, below float32's
# resolution of a colour near 1); scenes of at most MAX_LIGHTS keep every light.
ORACLE_SKIP = 1e-7
_TILE = 32  # pixels: the side of the tiles a batch is made of (8 of them)


# What the GPU's float32 arithmetic may legitimately change; see float32_reach.
# A rasteriser evaluates varyings from plane equations anchored at the window origin, so its
# effective sample position is off by a few ulps of the window coordinate:
SAMPLE_POSITION_EPSILON = 2.0**-21  # 4 ulps; llvmpipe needs 2**-23 (measured, see README)
# The eye-space position and normal the GPU interpolates are off by a few roundings of the
# magnitudes it computes them from (the vertex transform's products, the interpolation):
ATTRIBUTE_EPSILON = 2.0**-22  # 2 ulps; llvmpipe needs 2**-24 (measured near a light, see docs/oracle.md)
# Each varying's plane equation also rounds on its own: by about one rounding of its largest term
# (the slope times the window coordinate); llvmpipe needs a quarter of it (opposed vertex normals).
VARYING_EPSILON = 2.0**-24
# The share of the attributes' effect that the flat tolerance (2e-5, measured for smooth shading)
# covers: the allowance counts only what exceeds it.
AMPLIFIED_ATTRIBUTE_ERROR = 5e-6
# N.L computed in float32 from an interpolated, normalised normal may round either way this close
# to the specular gate [N.L > 0], and more where the normal is short or the light near (see _reach):
GATE_EPSILON = 1e-5
# -L.D against cos(cutoff) at a spotlight's rim: a few ulps of 1 (llvmpipe: about 1 ulp, 6e-8).
# In angle that is CONE_EPSILON / sin(cutoff): 1% of the radius of a 0.5 degree cone.
CONE_EPSILON = 1e-6
# GLSL computes pow(x, n) as exp2(n log2 x) and lets log2 be off by 2^-21 (absolute) on [0.5, 2],
# so x^n may be off by a relative n ln2 2^-21: 2.0e-5 at n = 60 (llvmpipe: 1.35e-5 at n = 128).
POW_LOG2_EPSILON = 2.0**-21
# A texture's sample position in texel coordinates is a float32 product of interpolated texture
# coordinates: relative error a few ulps (llvmpipe filters float32 textures exactly otherwise).
# Hardware that quantises bilinear weights to 8 bits would need 2**-9 texel (no GPU measured yet).
TEXEL_EPSILON = 2.0**-20
# The most switches within float32 reach of one pixel whose sides are enumerated (2^8 colours);
# a pixel with more is left undetermined.
MAX_SWITCHES = 8
# A rasteriser snaps window coordinates to a subpixel grid (llvmpipe: 1/256 pixel) before it decides
# which way a triangle faces: a triangle whose window-space area is within perimeter x this of 0
# may face either way, so with two-sided lighting both sides are legitimate at its pixels.
FACING_SNAP_PIXELS = 2.0**-8
_GRADIENT_STEP = 1e-3  # pixels, for the sample position's central differences


@dataclass(frozen=True)
class Rasterizer:
    """What a rasteriser does to the samples it interpolates at, beyond float32 arithmetic: the
    profile ``float32_reach`` adds to its allowance (docs/oracle.md, "Rasterizer profiles").

    ``subpixel_bits``: the rasteriser rounds window coordinates to 2^-subpixel_bits pixel (GL's
    SUBPIXEL_BITS). ``snapped_planes``: whether it also sets the varyings' plane equations up from
    those rounded vertices; then every varying is as if sampled at the pixel centre moved by the
    vertices' roundings blended with the barycentrics: anywhere in a square of half-width
    ``plane_snap_pixels``, half a grid step."""

    name: str
    subpixel_bits: int
    snapped_planes: bool

    @property
    def plane_snap_pixels(self) -> float:
        """How far, in x and in y, a varying's effective sample may lie from the pixel centre."""
        return 2.0 ** -(self.subpixel_bits + 1) if self.snapped_planes else 0.0


# Mesa llvmpipe, for which the float32 allowance is made: its 1/256 pixel grid decides coverage
# only (and facing: FACING_SNAP_PIXELS); lp_jit_setup_triangle sets the planes up from the float
# vertices, so nothing is added.
LLVMPIPE = Rasterizer("llvmpipe", subpixel_bits=8, snapped_planes=False)
# Chromium's SwiftShader: built with SWIFTSHADER_LEGACY_PRECISION=true (src/Vulkan/BUILD.gn), so
# SUBPIXEL_PRECISION_BITS is 4 (src/Vulkan/VkConfig.hpp); VertexRoutine rounds the window
# coordinates to 1/16 pixel and SetupRoutine sets every plane equation up from those integers.
SWIFTSHADER = Rasterizer("SwiftShader (Chromium)", subpixel_bits=4, snapped_planes=True)


def pixel_centres_ndc(
    rows: np.ndarray, cols: np.ndarray, width: int, height: int, offset: tuple[float, float] = (0.0, 0.0)
) -> tuple[np.ndarray, np.ndarray]:
    """NDC coordinates of pixel centres moved by ``offset`` (x right, y up, in pixels); row 0 is
    the top of the image."""
    return (
        (cols + 0.5 + offset[0]) * (2.0 / width) - 1.0,
        1.0 - (rows + 0.5 - offset[1]) * (2.0 / height),
    )


def perspective_planes(clip_xyw: np.ndarray) -> np.ndarray:
    """Per triangle, the coefficients (t, 3, 3) of its perspective-correct barycentrics as
    functions of the NDC sample position (x, y):

        weight_i(x, y) = e_i(x, y) / sum_j e_j(x, y),   e_i = p_i + q_i x + r_i y,   row i = (p_i, q_i, r_i)

    from the clip-space x, y, w of the vertices ``clip_xyw`` (t, 3, 3). The weights solve
    sum w_i (X_i - x W_i) = 0, sum w_i (Y_i - y W_i) = 0, sum w_i = 1, so e is the cross product of
    the first two rows, which is linear in x and y (the xy terms cancel): no division by w, and no
    clipping needed for vertices behind the eye.
    """
    X, Y, W = clip_xyw[..., 0], clip_xyw[..., 1], clip_xyw[..., 2]
    j, k = [1, 2, 0], [2, 0, 1]  # e_i = u_j v_k - u_k v_j with u = X - x W, v = Y - y W
    return np.stack(
        [X[:, j] * Y[:, k] - X[:, k] * Y[:, j], W[:, k] * Y[:, j] - W[:, j] * Y[:, k],
         X[:, k] * W[:, j] - X[:, j] * W[:, k]],
        axis=-1,
    )


def barycentric_weights(p: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The perspective-correct barycentrics (3, k) at the NDC samples (x, y) from their triangles'
    ``perspective_planes`` ``p`` (coefficient, vertex, k); 1/3 each (the centroid, a defined
    answer) on a triangle of zero area, where they are 0 / 0."""
    e = p[0] + x * p[1] + y * p[2]
    with np.errstate(all="ignore"):
        weights = e / e.sum(axis=0)
    return np.where(np.isfinite(weights).all(axis=0), weights, 1.0 / 3.0)


@dataclass(frozen=True)
class Barycentrics:
    """The perspective-correct barycentrics at k samples, with what float32 makes of them (see
    ``float32_barycentrics``)."""

    weights: np.ndarray  # (3, k)
    undetermined: np.ndarray  # (k,) bool
    shift: np.ndarray  # (3, k): how far float32 may move each weight
    interpolation_error: np.ndarray  # (k,): the relative float32 error of a value interpolated there

    def take(self, which: np.ndarray) -> Barycentrics:
        """Those of the samples that ``which`` (a boolean mask (k,)) selects."""
        return Barycentrics(self.weights[:, which], self.undetermined[which], self.shift[:, which],
                            self.interpolation_error[which])


def float32_barycentrics(p: np.ndarray, x: np.ndarray, y: np.ndarray, size: tuple[int, int]) -> Barycentrics:
    """``barycentric_weights`` at the NDC samples (x, y), with what float32 makes of them.

    A GPU evaluates plane equations anchored at the window origin, which is as if each sample
    were SAMPLE_POSITION_EPSILON (x_w + y_w) pixels off (x_w, y_w: its window coordinates):

    - each varying has its own plane, rounded on its own: as if its weights moved by ``shift``,
      that offset times their slopes (``interpolate`` scales it to VARYING_EPSILON);
    - where that moves a weight by its whole range, 1, or more, the weights are ``undetermined``:
      only on a triangle too thin for float32 (zero area among them); they are 1/3 each there, a
      defined answer;
    - perspective-correct interpolation divides two such planes, a value's over w and 1 over w,
      which round apart: the ``interpolation_error`` of any interpolated value, relative, is that
      offset times the relative slope of 1 / w (large on a far, steep triangle far from the origin).
    """
    width, height = size
    e = p[0] + x * p[1] + y * p[2]
    total = e.sum(axis=0)  # proportional to 1 / w at the sample
    x_window, y_window = (x + 1.0) * (width / 2.0), (y + 1.0) * (height / 2.0)
    # The offsets in NDC units:
    offset_x = SAMPLE_POSITION_EPSILON * x_window * (2.0 / width)
    offset_y = SAMPLE_POSITION_EPSILON * y_window * (2.0 / height)
    with np.errstate(all="ignore"):  # a degenerate triangle divides by 0: that is what is detected
        weights = e / total
        # d weight_i / d x = (q_i - weight_i sum q) / sum e, and likewise in y
        shift = (np.abs(p[1] - weights * p[1].sum(axis=0)) * offset_x
                 + np.abs(p[2] - weights * p[2].sum(axis=0)) * offset_y) / np.abs(total)
        undetermined = ~(shift.max(axis=0) < 1.0)  # NaN included
        interpolation = (np.abs(p[1].sum(axis=0)) * offset_x + np.abs(p[2].sum(axis=0)) * offset_y) / np.abs(total)
    return Barycentrics(np.where(undetermined, 1.0 / 3.0, weights), undetermined, np.where(undetermined, 0.0, shift),
                        np.where(undetermined, 0.0, interpolation))


def _material_attributes(obj: SceneObject) -> dict[Attribute, np.ndarray]:
    """The per-vertex arrays (n, c) that ``obj``'s material sources and texture read, by attribute;
    the mesh must have them (MeshError otherwise)."""
    arrays = {attribute: require(obj.mesh, attribute, f"object {obj.name!r}'s material")
              for attribute in obj.attributes}
    return {attribute: values.reshape(len(values), -1) for attribute, values in arrays.items()}


def _points(arrays: dict[Attribute, np.ndarray]) -> PointAttributes:
    """PointAttributes from component-first arrays (c, k) by attribute; gloss becomes (k,)."""
    return PointAttributes(**{a: v[0] if a == "gloss" else v for a, v in arrays.items()})


@dataclass(frozen=True)
class SurfacePoints:
    """Points of an object's surface, component-first, in the lighting space: ``position`` and
    ``normal`` (3, n) (the normal not necessarily unit), the material ``attributes`` there, and how
    far the GPU's float32 arithmetic may move each component of the position and of the normal
    (n,), where ``interpolate`` was asked (see ``_object_samples``)."""

    position: np.ndarray
    normal: np.ndarray
    attributes: PointAttributes
    position_error: np.ndarray | None = None
    normal_error: np.ndarray | None = None

    def take(self, which: np.ndarray) -> SurfacePoints:
        """The points that ``which`` selects: a boolean mask (n,) or indices."""
        def pick(values: np.ndarray | None) -> np.ndarray | None:
            return None if values is None else values[..., which]

        attributes = PointAttributes(**{f.name: pick(getattr(self.attributes, f.name))
                                        for f in fields(PointAttributes)})
        return SurfacePoints(self.position[:, which], self.normal[:, which], attributes,
                             pick(self.position_error), pick(self.normal_error))


@dataclass(frozen=True)
class SurfaceSamples:
    """One object's visible surface at k covered pixels, as ``interpolate`` finds it for ``shade``.

    Per fragment, ``points`` are the k surface points at the samples, interpolated. Per vertex,
    ``points`` are the vertices of the triangles that cover the pixels; each pixel's three are the
    ``points`` columns ``corners`` (3, k), to be blended with ``weights`` (3, k), the
    perspective-correct barycentrics at the sample (negative just outside the triangle). ``front``
    (k,) says whether the pixel's triangle faces the viewer; ``texcoords`` (2, k) are the texture
    coordinates at the samples, for the object's texture (None without one); ``float32``, where
    ``interpolate`` was asked, what float32 makes of the barycentrics (``float32_barycentrics``:
    the samples on triangles too thin for float32, which are given their triangle's centroid, and
    the relative error of what the GPU interpolates); ``facing_in_reach`` (k,) marks the samples on
    triangles so nearly edge-on that a rasteriser's snapped coordinates may make them face the other
    way. Hybrid samples are per-vertex samples of the Gouraud terms whose ``fragment`` holds the
    per-fragment samples of the same pixels, for the specular term."""

    object: int  # the index in scene.objects
    pixels: np.ndarray  # (k,) flat indices into the image, row-major
    space: LightingSpace  # of positions and normals
    view: np.ndarray  # world -> eye space, the camera's
    front: np.ndarray
    points: SurfacePoints
    texcoords: np.ndarray | None
    float32: Barycentrics | None
    corners: np.ndarray | None = None  # per vertex only
    weights: np.ndarray | None = None  # per vertex only
    facing_in_reach: np.ndarray | None = None
    fragment: SurfaceSamples | None = None  # hybrid only

    def take(self, which: np.ndarray) -> SurfaceSamples:
        """The samples of the pixels that ``which`` (a boolean mask (k,)) selects."""
        def pick(values: np.ndarray | None) -> np.ndarray | None:
            return None if values is None else values[..., which]

        points = self.points if self.weights is not None else self.points.take(which)
        return SurfaceSamples(self.object, self.pixels[which], self.space, self.view, self.front[which], points,
                              pick(self.texcoords), None if self.float32 is None else self.float32.take(which),
                              pick(self.corners), pick(self.weights), pick(self.facing_in_reach),
                              None if self.fragment is None else self.fragment.take(which))

    def facing_the_other_way(self) -> SurfaceSamples:
        """The same samples with every triangle facing the other way."""
        fragment = None if self.fragment is None else self.fragment.facing_the_other_way()
        return replace(self, front=~self.front, fragment=fragment)

    def parts(self) -> tuple[SurfaceSamples, SurfaceSamples]:
        """A hybrid's per-vertex samples (of its Gouraud terms) and per-fragment samples (of its
        specular term), each on its own."""
        assert self.fragment is not None, "only hybrid samples have parts"
        return replace(self, fragment=None), self.fragment


def _distinct(indices: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray]:
    """The distinct values of ``indices`` (any shape, values in [0, size)), in increasing order,
    and where each of ``indices`` is among them (np.unique's inverse, in O(size) without sorting)."""
    present = np.zeros(size, bool)
    present[indices] = True
    values = np.flatnonzero(present)
    position = np.empty(size, np.intp)
    position[values] = np.arange(len(values))
    return values, position[indices]


def interpolate(scene: Scene, ids: np.ndarray, pixels: np.ndarray | None = None, space: LightingSpace = "world",
                sample_offset: tuple[float, float] = (0.0, 0.0), float32: bool = False) -> Iterator[SurfaceSamples]:
    """The surface ``scene`` shows at ``pixels`` (flat indices into the GPU's coverage ``ids``
    (H, W, 2), row-major; default: every covered pixel), sampled at the pixel centres moved by
    ``sample_offset`` (pixels, x right, y up), with positions and normals in ``space``: in batches
    of one object's pixels, at most _CHUNK each (in the order of ``pixels``; by default tile by
    tile, so that a batch is a compact patch of surface which fewer lights reach, see
    ``_reaching``), so that the temporaries stay in the CPU's cache. Pixels that no object covers
    are left out. With ``float32``, also what float32 makes of the samples (SurfaceSamples.float32
    and the points' errors), which ``float32_reach`` needs.

    World space is the default because the scene's own numbers are exact there: a light placed in
    the plane of a floor is at N.L = 0 exactly, where eye space would round it to +-1e-17."""
    height, width = ids.shape[:2]
    flat_ids = ids.reshape(-1, 2)
    pixels = _tile_order(np.flatnonzero(flat_ids[:, 0] > 0), width) if pixels is None else np.asarray(pixels, np.intp)
    objects = flat_ids[pixels, 0]
    view = view_matrix(scene.camera)
    clip_from_world = projection_matrix(scene.camera, width / height) @ view
    to_space = view if space == "eye" else np.eye(4)
    # Each object's pixels in their order, found by one stable sort, not a pass over them per object.
    order = np.argsort(objects, kind="stable")
    bounds = np.searchsorted(objects[order], np.arange(1, len(scene.objects) + 2))
    for index, obj in enumerate(scene.objects):
        report("the oracle", index, len(scene.objects), "objects")
        mine = pixels[order[bounds[index]:bounds[index + 1]]]
        if len(mine):
            model = model_matrix(obj.transform)
            yield from _object_samples(scene, index, mine, flat_ids[mine, 1], (width, height), space, view,
                                       sample_offset, clip_from_world @ model, to_space @ model, view @ model, float32)


def _float32_magnitudes(eye_from_object: np.ndarray, positions: np.ndarray, normals: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """The magnitudes the GPU computes each vertex's (n, 3) eye-space position and normal from,
    (n,) each: the largest sum of the magnitudes of the products the matrix-vector product adds
    (|M| |p| + |t| for positions); float32 gets each component right to a few ulps of it."""
    position = np.abs(positions) @ np.abs(eye_from_object[:3, :3]).T + np.abs(eye_from_object[:3, 3])
    normal = np.abs(normals) @ np.abs(normal_matrix(eye_from_object)).T
    return position.max(axis=1), normal.max(axis=1)


def _object_samples(scene: Scene, index: int, pixels: np.ndarray, triangles: np.ndarray, size: tuple[int, int],
                    space: LightingSpace, view: np.ndarray, sample_offset: tuple[float, float],
                    clip_from_object: np.ndarray, space_from_object: np.ndarray,
                    eye_from_object: np.ndarray, float32: bool) -> Iterator[SurfaceSamples]:
    """``interpolate``'s work for object ``index``, at its ``pixels`` covered by its ``triangles``:
    the triangles and their vertices set up once, then the pixels in batches.

    With ``float32``, the points' errors: ATTRIBUTE_EPSILON times the magnitudes the GPU computes
    them from (``_float32_magnitudes``), per fragment plus the interpolation's error, relative to
    them, and each varying's own plane's (``float32_barycentrics``)."""
    obj = scene.objects[index]
    mesh = build_mesh(obj.mesh)
    used, slot = _distinct(triangles, len(mesh.indices))  # only the triangles that cover a pixel
    vertices, corner = _distinct(mesh.indices[used], len(mesh.positions))  # (t, 3): their vertices
    clip_xyw = transform_points(clip_from_object, mesh.positions[vertices], homogeneous=True)[:, [0, 1, 3]][corner]
    # Counter-clockwise in window space is front facing (GL's default); the sign of the
    # homogeneous determinant gives the winding, vertices behind the eye included.
    front_facing = np.linalg.det(clip_xyw) > 0.0
    facing_in_reach = _facing_in_reach(clip_xyw, size)
    planes = np.ascontiguousarray(perspective_planes(clip_xyw).transpose(2, 1, 0))  # (coefficient, vertex, t)
    positions = transform_points(space_from_object, mesh.positions[vertices])
    normals = mesh.normals[vertices] @ normal_matrix(space_from_object).T
    position_size, normal_size = _float32_magnitudes(eye_from_object, mesh.positions[vertices], mesh.normals[vertices])
    attributes = {name: values[vertices] for name, values in _material_attributes(obj).items()}

    def batches() -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
        return _batches(pixels, slot, size, sample_offset)

    def per_vertex() -> Iterator[SurfaceSamples]:  # the vertices, to be lit and clamped as GL did, then blended
        errors = (ATTRIBUTE_EPSILON * position_size, ATTRIBUTE_EPSILON * normal_size) if float32 else (None, None)
        vertex_points = SurfacePoints(positions.T, normals.T, _points({name: v.T for name, v in attributes.items()}),
                                      *errors)
        for chunk, triangle, x, y in batches():
            weights, at = _weights(np.take(planes, triangle, axis=2), x, y, size, float32)
            # The vertices this batch lights, and each pixel's three among them:
            batch_triangles, batch_triangle = _distinct(triangle, len(corner))
            needed, batch_corner = _distinct(corner[batch_triangles], len(vertices))
            corners = np.take(batch_corner.T, batch_triangle, axis=1)
            points = vertex_points.take(needed)
            texcoords = points.attributes.texcoords
            uv = None if obj.texture is None or texcoords is None else _blend(texcoords, corners, weights)
            yield SurfaceSamples(index, chunk, space, view, front_facing[triangle], points, uv, at, corners, weights,
                                 facing_in_reach[triangle])

    def per_fragment() -> Iterator[SurfaceSamples]:  # position, normal and material attributes interpolated
        # (m, vertex, t): every value the samples interpolate, of each triangle's three vertices
        values = np.ascontiguousarray(np.concatenate([positions, normals, *attributes.values()], axis=1)[corner].T)
        # The GPU interpolates from the three vertices: their largest magnitudes bound the sample's error.
        sizes = position_size[corner].max(axis=1), normal_size[corner].max(axis=1)
        widths = np.cumsum([v.shape[1] for v in attributes.values()])[:-1]
        for chunk, triangle, x, y in batches():
            weights, at = _weights(np.take(planes, triangle, axis=2), x, y, size, float32)
            corner_values = np.take(values, triangle, axis=2)
            interpolated = _weighted(corner_values, weights)  # (m, k): the values at the samples
            errors = (None, None)
            if at is not None:
                # Each varying's own plane: its weights moved by their shift, for an error of
                # VARYING_EPSILON, not SAMPLE_POSITION_EPSILON, times the window coordinates.
                own = _weighted(np.abs(corner_values[:6] - interpolated[:6, None]), at.shift)
                own *= VARYING_EPSILON / SAMPLE_POSITION_EPSILON
                relative = ATTRIBUTE_EPSILON + at.interpolation_error
                errors = (relative * sizes[0][triangle] + own[:3].max(axis=0),
                          relative * sizes[1][triangle] + own[3:].max(axis=0))
            points = SurfacePoints(interpolated[:3], interpolated[3:6],
                                   _points(dict(zip(attributes, np.split(interpolated[6:], widths)))), *errors)
            uv = None if obj.texture is None else points.attributes.texcoords
            yield SurfaceSamples(index, chunk, space, view, front_facing[triangle], points, uv, at,
                                 facing_in_reach=facing_in_reach[triangle])

    shading = shading_of(scene, obj)
    if shading == "vertex":
        yield from per_vertex()
    elif shading == "fragment":
        yield from per_fragment()
    else:  # the same batches both ways
        for gouraud, specular in zip(per_vertex(), per_fragment()):
            yield replace(gouraud, fragment=specular)


def _weights(p: np.ndarray, x: np.ndarray, y: np.ndarray, size: tuple[int, int], float32: bool
             ) -> tuple[np.ndarray, Barycentrics | None]:
    """The barycentrics (3, k) at the samples, and with ``float32`` what float32 makes of them."""
    if not float32:
        return barycentric_weights(p, x, y), None
    at = float32_barycentrics(p, x, y, size)
    return at.weights, at


def _facing_in_reach(clip_xyw: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """Per triangle (t, 3, 3 clip x, y, w), whether its window-space area is within its perimeter
    x FACING_SNAP_PIXELS of 0 (vertices behind the eye: never; clipping decides there)."""
    w = clip_xyw[..., 2]
    ahead = (w > 0.0).all(axis=1)
    window = clip_xyw[..., :2] / np.where(w > 0.0, w, 1.0)[..., None] * (np.asarray(size) / 2.0)
    edges = np.roll(window, -1, axis=1) - window
    area = 0.5 * (edges[:, 0, 0] * edges[:, 1, 1] - edges[:, 0, 1] * edges[:, 1, 0])
    perimeter = np.linalg.norm(edges, axis=2).sum(axis=1)
    return ahead & (np.abs(area) <= perimeter * FACING_SNAP_PIXELS)


def _tile_order(pixels: np.ndarray, width: int) -> np.ndarray:
    """``pixels`` (flat, row-major) reordered tile by tile (_TILE pixels square, rows of tiles)."""
    rows, cols = np.divmod(pixels, width)
    return pixels[np.lexsort((pixels, cols // _TILE, rows // _TILE))]


def _batches(pixels: np.ndarray, slot: np.ndarray, size: tuple[int, int], sample_offset: tuple[float, float]
             ) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """``pixels`` (k,) and their triangles' ``slot`` (k,) in batches of at most _CHUNK, each with
    the NDC x and y of its samples (see ``pixel_centres_ndc``)."""
    width, height = size
    for start in range(0, len(pixels), _CHUNK):
        chunk = pixels[start:start + _CHUNK]
        rows, cols = np.divmod(chunk, width)
        yield (chunk, slot[start:start + _CHUNK], *pixel_centres_ndc(rows, cols, width, height, sample_offset))


def _weighted(at: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """The (c, k) sums over each pixel's three vertices of ``at`` (c, vertex, k) times ``weights`` (3, k)."""
    return at[:, 0] * weights[0] + at[:, 1] * weights[1] + at[:, 2] * weights[2]


def _blend(values: np.ndarray, corners: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``_weighted`` of the vertex ``values`` (c, n) at ``corners`` (3, k)."""
    return _weighted(np.take(values, corners, axis=1), weights)


Nudge = tuple[Literal["position", "normal"], int, float]


@dataclass(frozen=True)
class Variation:
    """How ``shade`` departs from the exact equation, for ``float32_reach``.

    ``state`` sets each point's switches that lie within float32 reach (see ``_within_reach``): bit
    r of it sets the point's r-th such switch (gates, then cones, in the order of the lights), so
    0 sets them all off and -1 all on; None leaves every switch as the equation decides it.
    ``nudge`` = (what, axis, sign) moves component ``axis`` of each point's "position" or "normal"
    by its float32 error, times ``sign``; ``texel_bias`` moves texture samples (surface.sample_map).
    ``decide_at``: points (one per point shaded) whose switches the shading takes. A nudged
    shading takes the switches of the points before the nudge: the allowance measures the smooth
    change, and the sides of the switches are enumerated instead."""

    state: int | None = None
    nudge: Nudge | None = None
    texel_bias: float = 0.0
    decide_at: SurfacePoints | None = None


EXACT = Variation()


@dataclass(frozen=True)
class _SceneLights:
    """The scene's lights as one object's samples see them: the equation's ``lighting``; each
    light's float32 position error (ATTRIBUTE_EPSILON times its largest eye-space coordinate, 0 for
    directional lights); and which of them the same numbers place (``groups``: an index per light,
    ``firsts``: a light of each group), whose switches float32 therefore decides alike."""

    lighting: Lighting
    errors: np.ndarray
    groups: np.ndarray
    firsts: np.ndarray


def _reaching(scene: Scene, obj: SceneObject, positions: np.ndarray, to_space: np.ndarray) -> tuple[Light, ...]:
    """The lights that reach ``positions`` (3, n; in the space ``to_space`` maps world space to,
    a rigid motion): every light of a scene of at most MAX_LIGHTS; of more, all but the weakest
    whose largest contributions to one channel at any of the points are each at most ORACLE_SKIP
    and sum to at most ``culling.MANY_LIGHTS_TAIL`` (``culling``'s bound at the nearest distance to
    the points' bounding box, widened by a millionth of its size for ``float32_reach``'s nudges, and
    a spotlight's cone over the box's bounding sphere)."""
    lights = scene.lights
    if not len(positions.T) or len(lights) <= MAX_LIGHTS:
        return lights
    lo, hi = positions.min(axis=1), positions.max(axis=1)
    margin = 1e-6 * (np.abs(lo).max() + np.abs(hi).max() + 1.0)
    at = np.array([light_vector(to_space, l) for l in lights])
    gap = np.maximum(np.maximum(lo - margin - at, at - hi - margin), 0.0)
    positional = np.array([l.type == "positional" for l in lights])
    centre, radius = (lo + hi) / 2.0, float(np.linalg.norm(hi - lo)) / 2.0 + 2.0 * margin
    strength = light_strengths(scene, obj, lights) * cone_maxima(lights, to_space, centre[None], np.array([radius]))[0]
    bounds = contribution_bounds(strength, positional,
                                 attenuation_maxima(scene, attenuations(lights), np.linalg.norm(gap, axis=1)))
    return tuple(l for l, keep in zip(lights, kept_lights(bounds, MANY_LIGHTS_TAIL, ORACLE_SKIP)) if keep)


def _scene_lights(scene: Scene, obj: SceneObject, samples: SurfaceSamples) -> _SceneLights:
    """The scene's lights that reach ``samples`` (``_reaching``), eye and viewer in the space of
    ``samples``, with ``obj``'s specular model."""
    view = samples.view
    to_space = view if samples.space == "eye" else np.eye(4)
    scene_lights = _reaching(scene, obj, samples.points.position, to_space)
    eye = transform_points(to_space, np.asarray([scene.camera.eye], np.float64))[0]
    # Viewer at infinity: eye space's +Z, the direction back towards the camera (in world space,
    # the view rotation's third row).
    view_direction = None if scene.local_viewer else (np.array([0.0, 0.0, 1.0]) if samples.space == "eye"
                                                      else view[2, :3].copy())
    lighting = Lighting(
        lights=[SpaceLight(l, light_vector(to_space, l), to_space[:3, :3] @ np.asarray(l.spot_direction))
                for l in scene_lights],
        global_ambient=scene.global_ambient,
        specular_model=specular_model_of(scene, obj),
        attenuation_form=scene.attenuation,
        eye=eye,
        view_direction=view_direction,
    )
    errors = np.array([0.0 if l.type == "directional" else ATTRIBUTE_EPSILON * np.abs(light_vector(view, l)).max()
                       for l in scene_lights])
    keys = [(l.type, l.vector) + ((l.spot_direction, l.spot_cutoff_deg) if l.is_spot else ()) for l in scene_lights]
    group_of: dict[tuple, int] = {}
    groups = np.array([group_of.setdefault(key, len(group_of)) for key in keys], np.intp)
    return _SceneLights(lighting, errors, groups, np.array([keys.index(key) for key in group_of], np.intp))


def _within_reach(points: SurfacePoints, normal: np.ndarray, lights: _SceneLights) -> tuple[Switches, np.ndarray]:
    """The switches at ``points`` (with ``normal``) as the equation decides them, and which of
    them float32 may decide either way (2 * groups, n): each group's gate, then each group's cone.

    A gate is within reach where |N.L| <= GATE_EPSILON + sqrt(3) (normal error / |normal| +
    position error / distance to the light), a cone where |-L.D - cos(cutoff)| <= CONE_EPSILON +
    sqrt(3) position error / distance: the first-order change of N.L and of -L.D when each
    component of the normal and of P - light moves by its error."""
    e: Edges = edges(points.position, normal, lights.lighting)
    position_error, normal_error = _point_errors(points)
    with np.errstate(divide="ignore", invalid="ignore"):  # a zero normal or distance: reach is infinite
        near = math.sqrt(3.0) * (position_error + lights.errors[:, None]) / e.distance
        gate_reach = GATE_EPSILON + math.sqrt(3.0) * normal_error / e.normal_length + near
        cone_reach = CONE_EPSILON + near
        gate = ~(np.abs(e.gate) > gate_reach)  # NaN (0 / 0) counts as within reach
        cone = np.isfinite(e.cone) & ~(np.abs(e.cone) > cone_reach)
    return e.switches(), np.concatenate([gate[lights.firsts], cone[lights.firsts]])


def _set_switches(exact: Switches, within: np.ndarray, state: int, lights: _SceneLights) -> Switches:
    """``exact`` with the switches ``within`` reach set by the bits of ``state`` (see Variation)."""
    rank = np.maximum(np.cumsum(within, axis=0) - 1, 0)
    on = (np.right_shift(state, rank) & 1).astype(bool)
    count = len(lights.firsts)
    gate = np.where(within[:count], on[:count], exact.gate[lights.firsts])
    cone = np.where(within[count:], on[count:], exact.cone[lights.firsts])
    return Switches(gate[lights.groups], cone[lights.groups])


def _nudged(points: SurfacePoints, normal: np.ndarray, nudge: Nudge | None) -> tuple[np.ndarray, np.ndarray]:
    """The points' position and ``normal`` with ``nudge`` applied (see Variation)."""
    if nudge is None:
        return points.position, normal
    what, axis, sign = nudge
    position = points.position.copy() if what == "position" else points.position
    normal = normal.copy() if what == "normal" else normal
    position_error, normal_error = _point_errors(points)
    moved, error = (position, position_error) if what == "position" else (normal, normal_error)
    moved[axis] += sign * error
    return position, normal


def _point_errors(points: SurfacePoints) -> tuple[np.ndarray, np.ndarray]:
    """The points' float32 position and normal errors, which only ``interpolate(float32=True)`` gives."""
    if points.position_error is None or points.normal_error is None:
        raise ValueError("these surface points carry no float32 errors: interpolate them with float32=True")
    return points.position_error, points.normal_error


def _float32_view(samples: SurfaceSamples) -> Barycentrics:
    """What float32 makes of the samples' barycentrics, which only ``interpolate(float32=True)`` gives."""
    if samples.float32 is None:
        raise ValueError("these surface samples carry no float32 view: interpolate them with float32=True")
    return samples.float32


def _lit(points: SurfacePoints, deciding: SurfacePoints, material: Material, sign: float, obj: SceneObject,
         scene: Scene, lights: _SceneLights, variation: Variation) -> np.ndarray:
    """``lighting.shade``'s colours (4 or 7, n) at ``points`` of ``obj`` with ``material``, the
    normal times ``sign``, as ``variation`` says; the switches are those of the points
    ``deciding`` (the same ones, or where a varied shading keeps them, see Variation)."""
    normal = sign * points.normal
    switches = None
    kept = variation.nudge is not None or variation.decide_at is not None
    if lights.lighting.lights and (variation.state is not None or kept):
        exact, within = _within_reach(deciding, sign * deciding.normal, lights)
        switches = exact if variation.state is None else _set_switches(exact, within, variation.state, lights)
    position, normal = _nudged(points, normal, variation.nudge)
    surface = surface_material(material, obj.sources, points.attributes, variation.texel_bias)
    return lighting_equation(position, normal, surface, lights.lighting, scene.separate_specular, switches)


def _point_colours(samples: SurfaceSamples, scene: Scene, variation: Variation) -> np.ndarray:
    """The lit colours (sides, 4 or 7, n) at the points of ``samples``: per fragment the pixels
    (one side: back faces, under two-sided lighting, already lit with the back material and the
    normal reversed); per vertex the vertices, lit with each material (two sides under two-sided
    lighting, the back one with the normal reversed)."""
    obj = scene.objects[samples.object]
    materials = lit_materials(scene, obj)
    deciding = samples.points if variation.decide_at is None else variation.decide_at
    lit = partial(_lit, obj=obj, scene=scene, lights=_scene_lights(scene, obj, samples), variation=variation)
    if samples.weights is not None:
        sides = zip(materials, (1.0, -1.0))
        return np.stack([lit(samples.points, deciding, material, sign) for material, sign in sides])
    if not scene.two_sided:
        return lit(samples.points, deciding, materials[0], 1.0)[None]
    front = samples.front
    colours = np.empty((1, 7 if scene.separate_specular else 4, len(samples.pixels)))
    colours[0][:, front] = lit(samples.points.take(front), deciding.take(front), materials[0], 1.0)
    colours[0][:, ~front] = lit(samples.points.take(~front), deciding.take(~front), materials[-1], -1.0)
    return colours


def _pixel_colours(samples: SurfaceSamples, colours: np.ndarray, weights: np.ndarray | None = None) -> np.ndarray:
    """The colours (c, k) at the pixels from ``_point_colours``'s: per vertex blended with
    ``weights`` (default: the samples'), each pixel taking its face's side."""
    if samples.weights is None:
        return colours[0]
    assert samples.corners is not None  # per vertex, corners come with the weights
    weights = samples.weights if weights is None else weights
    sides = [_blend(side, samples.corners, weights) for side in colours]
    return sides[0] if len(sides) == 1 else np.where(samples.front, sides[0], sides[1])


def _finish(samples: SurfaceSamples, scene: Scene, colours: np.ndarray, texel_bias: float = 0.0) -> np.ndarray:
    """The RGBA rows (k, 4) from the pixel colours (c, k): the object's texture environment."""
    return texture_environment(colours, scene.objects[samples.object].texture, samples.texcoords, texel_bias).T


def _hybrid_sum(gouraud: np.ndarray, specular: np.ndarray, separate_specular: bool) -> np.ndarray:
    """A hybrid's pixel colours from the pixel colours (7, k) of its parts, each lit with the
    specular sum kept apart: the Gouraud part's primary colour (interpolated, clamped per vertex)
    and the specular part's secondary colour (clamped per fragment). With separate specular they
    stay apart (7, k), for the texture environment; otherwise they are one colour (4, k), clamped."""
    primary, secondary = gouraud[:4], specular[4:]
    if separate_specular:
        return np.concatenate([primary, secondary])
    return np.concatenate([np.minimum(primary[:3] + secondary, 1.0), primary[3:]])


def _split(scene: Scene) -> Scene:
    """``scene`` with the specular sum kept apart (which a hybrid's parts are lit with)."""
    return replace(scene, separate_specular=True)


def _colours(samples: SurfaceSamples, scene: Scene, variation: Variation) -> np.ndarray:
    """The pixel colours (c, k) of ``samples`` before the texture environment."""
    if samples.fragment is None:
        return _pixel_colours(samples, _point_colours(samples, scene, variation))
    split = _split(scene)
    gouraud, specular = (_pixel_colours(part, _point_colours(part, split, variation)) for part in samples.parts())
    return _hybrid_sum(gouraud, specular, scene.separate_specular)


def shade(samples: SurfaceSamples, scene: Scene, variation: Variation = EXACT) -> np.ndarray:
    """The float64 RGBA colours (k, 4) the equation gives at ``samples``, a row per pixel in the
    order of ``samples.pixels``, departing from it as ``variation`` says. ``scene`` is the one they
    were interpolated for, or one that differs from it only in its materials and lights (the
    geometry is in the samples)."""
    return _finish(samples, scene, _colours(samples, scene, variation), variation.texel_bias)


def reference_image(
    scene: Scene,
    ids: np.ndarray,
    space: LightingSpace = "world",
    sample_offset: tuple[float, float] = (0.0, 0.0),
    texel_bias: float = 0.0,
) -> np.ndarray:
    """The float64 RGBA image (H, W, 4) the equation gives for ``scene`` with the GPU's coverage
    ``ids`` (H, W, 2), sampled at the pixel centres: ``shade`` of each batch ``interpolate`` gives,
    the background elsewhere. ``space`` is where the lighting is computed; any space gives the
    same image. ``sample_offset`` goes to ``interpolate``, ``texel_bias`` to ``shade``."""
    height, width = ids.shape[:2]
    image = np.empty((height * width, 4))
    image[:] = scene.background
    for samples in interpolate(scene, ids, space=space, sample_offset=sample_offset):
        image[samples.pixels] = shade(samples, scene, Variation(texel_bias=texel_bias))
    return image.reshape(height, width, 4)


@dataclass(frozen=True)
class Float32Reach:
    """What the GPU's float32 arithmetic may legitimately make of the pixels ``float32_reach`` was
    asked about (elsewhere: zero, False, the reference).

    ``allowance`` (H, W): how far a pixel may be from its side beyond the tolerance. ``expected``:
    per actual image (H, W, 4), the reference, except where a pixel lies within float32 reach of
    a switch and another side of it is nearer that image: that side. ``ambiguous`` (H, W): where
    some image took another side than the reference's; ``near_switch`` (H, W): where a switch is
    within float32 reach, whichever side the images took. ``undetermined`` (H, W): where float32
    decides nothing (see ``float32_barycentrics``, and MAX_SWITCHES), so the pixel is not compared."""

    allowance: np.ndarray
    expected: tuple[np.ndarray, ...]
    ambiguous: np.ndarray
    near_switch: np.ndarray
    undetermined: np.ndarray


def float32_reach(scene: Scene, ids: np.ndarray, pixels: np.ndarray, reference: np.ndarray | None = None,
                  actuals: Sequence[np.ndarray] = (), rasterizer: Rasterizer = LLVMPIPE) -> Float32Reach:
    """What float32 may make of ``pixels`` (an (H, W) mask): the ``allowance`` and, for each of
    the ``actuals`` (GPU images (H, W, 4) on the [0, 1] scale), the ``reference`` image with each
    pixel within reach of a switch replaced by the side nearest that image, if nearer; the
    ``rasterizer`` that rendered them adds its own term (see Rasterizer).

    The allowance adds up effects that are smooth, each a first-order bound from differences taken
    with the switches held as the pixel has them, so that no switch counts; the larger of the
    allowance as the equation decides the switches and with every switch within reach on:

    - sample position: SAMPLE_POSITION_EPSILON * (|dI/dx| x_w + |dI/dy| y_w), with x_w, y_w the
      window coordinates (origin bottom left), from central differences; it matters at grazing
      silhouettes;
    - attributes: the sum over the components a of the position and the normal of the larger
      change |I(a +- e) - I(a)|, e the component's float32 error (SurfacePoints: the vertex
      transform's, and per fragment the interpolation's, each varying's plane rounding on its
      own; the larger change, for kinks such as max(N.L, 0) at N.L = 0), plus |I| times the
      interpolation error (see ``float32_barycentrics``), less AMPLIFIED_ATTRIBUTE_ERROR: it
      matters near a light, where L turns fast, where opposed vertex normals make the
      interpolated normal short, in sharp highlights, on far steep triangles far from the origin;
    - texture samples: |I(texels moved out) - I(moved in)| by TEXEL_EPSILON (nearest texels may
      flip, bilinear weights move);
    - pow: the specular part of I times n ln2 POW_LOG2_EPSILON, the precision GLSL specifies for
      pow, and likewise the part from each spotlight times its exponent;
    - snapped planes: the largest |I(p + o) - I(p)| over the corners o of the square of half-width
      ``rasterizer.plane_snap_pixels`` (none for llvmpipe); per fragment the switches that move
      brings within reach count as within reach.

    Per vertex, the attribute effects are bounded at each vertex and blended with |weights|.
    The switches (gates and cones) are not smoothed over: every combination of the sides of the
    switches within reach of a pixel (per vertex: of its three vertices) is a colour float32 may
    give, and the one nearest the image stands for the pixel.
    """
    height, width = ids.shape[:2]
    allowance = np.zeros(height * width)
    ambiguous = np.zeros(height * width, bool)
    near_switch = np.zeros(height * width, bool)
    undetermined = np.zeros(height * width, bool)
    if actuals and reference is None:
        raise ValueError("float32_reach: the sides replace pixels of the reference, which is missing")
    expected = [] if reference is None else [reference.reshape(-1, 4).copy() for _ in actuals]
    flat_actuals = [actual.reshape(-1, 4) for actual in actuals]
    for interpolated in interpolate(scene, ids, np.flatnonzero(pixels), float32=True):
        rows = interpolated.pixels
        snap_term, samples = _snapped_planes(scene, ids, interpolated, rasterizer)
        allowance[rows] = _allowance(scene, ids, interpolated) + snap_term
        pixel_counts = _pixel_switch_counts(samples, scene)
        too_many = pixel_counts > MAX_SWITCHES
        undetermined[rows] = _float32_view(samples).undetermined | too_many
        sided = (pixel_counts > 0) & ~undetermined[rows]
        near_switch[rows] = sided
        if scene.two_sided and samples.facing_in_reach is not None and actuals:
            _take_the_nearer_facing(samples.take(samples.facing_in_reach & ~undetermined[rows]), scene,
                                    flat_actuals, expected, ambiguous, near_switch)
        if not (actuals and sided.any()):
            continue
        some, at = samples.take(sided), rows[sided]
        best = [image[at] for image in expected]
        errors = [_error(actual[at], b) for actual, b in zip(flat_actuals, best)]
        for candidate in _sides(some, scene):
            for b, error, actual in zip(best, errors, flat_actuals):
                candidate_error = _error(actual[at], candidate)
                nearer = candidate_error < error
                b[nearer], error[nearer] = candidate[nearer], candidate_error[nearer]
        for image, b in zip(expected, best):
            ambiguous[at] |= (b != image[at]).any(axis=1)
            image[at] = b
    return Float32Reach(allowance.reshape(height, width), tuple(e.reshape(height, width, 4) for e in expected),
                        *(mask.reshape(height, width) for mask in (ambiguous, near_switch, undetermined)))


def _take_the_nearer_facing(samples: SurfaceSamples, scene: Scene, actuals: Sequence[np.ndarray],
                            expected: list[np.ndarray], ambiguous: np.ndarray, near_switch: np.ndarray) -> None:
    """Where a nearly edge-on triangle may face either way (two-sided lighting), the other side's
    colour stands for a pixel in ``expected`` when it is nearer the actual image."""
    if not len(samples.pixels):
        return
    at = samples.pixels
    near_switch[at] = True
    flipped = shade(samples.facing_the_other_way(), scene)
    for image, actual in zip(expected, actuals):
        nearer = _error(actual[at], flipped) < _error(actual[at], image[at])
        ambiguous[at[nearer]] = True
        image[at[nearer]] = flipped[nearer]


def float32_allowance(scene: Scene, ids: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """``float32_reach``'s allowance (H, W) for ``pixels`` (an (H, W) mask), zero elsewhere."""
    return float32_reach(scene, ids, pixels).allowance


def _error(actual: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """The largest abs difference per row (k, 4) -> (k,); NaN counts as infinitely wrong."""
    error = np.abs(actual.astype(np.float64) - expected).max(axis=-1)
    return np.where(np.isnan(error), np.inf, error)


def _switch_counts(samples: SurfaceSamples, scene: Scene) -> tuple[np.ndarray, np.ndarray]:
    """How many switches lie within float32 reach of each pixel (k,), and of each point (n,) of
    ``samples`` (per vertex: a pixel has its three vertices'; under two-sided lighting a vertex
    counts those of the side that has more)."""
    obj = scene.objects[samples.object]
    lights = _scene_lights(scene, obj, samples)
    points = samples.points
    if not scene.lights:
        counts = np.zeros(points.position.shape[1], np.intp)
    elif samples.weights is not None:
        signs = (1.0, -1.0)[:len(lit_materials(scene, obj))]
        counts = np.max([_within_reach(points, sign * points.normal, lights)[1].sum(axis=0) for sign in signs], axis=0)
    else:
        sign = np.where(samples.front, 1.0, -1.0) if scene.two_sided else 1.0
        counts = _within_reach(points, sign * points.normal, lights)[1].sum(axis=0)
    pixel_counts = counts if samples.weights is None else counts[samples.corners].sum(axis=0)
    return pixel_counts, counts


def _pixel_switch_counts(samples: SurfaceSamples, scene: Scene) -> np.ndarray:
    """How many switches lie within float32 reach of each pixel (k,) of ``samples``; a hybrid's
    pixel has those of both its parts."""
    if samples.fragment is None:
        return _switch_counts(samples, scene)[0]
    gouraud, specular = samples.parts()
    return _switch_counts(gouraud, scene)[0] + _switch_counts(specular, scene)[0]


def _sides(samples: SurfaceSamples, scene: Scene) -> Iterator[np.ndarray]:
    """Every colour (k, 4) float32 may give the pixels of ``samples``, through the sides of the
    switches within its reach (a pixel with fewer switches than others gets some colours twice);
    a hybrid's, every side of its Gouraud part with every side of its specular part."""
    if samples.fragment is None:
        for colours in _side_colours(samples, scene):
            yield _finish(samples, scene, colours)
        return
    split = _split(scene)
    gouraud, specular = samples.parts()
    speculars = list(_side_colours(specular, split))
    for primary in _side_colours(gouraud, split):
        for secondary in speculars:
            yield _finish(samples, scene, _hybrid_sum(primary, secondary, scene.separate_specular))


def _side_colours(samples: SurfaceSamples, scene: Scene) -> Iterator[np.ndarray]:
    """``_sides``' colours for per-vertex or per-fragment samples, before the texture environment (c, k)."""
    pixel_counts, point_counts = _switch_counts(samples, scene)
    if samples.weights is None:
        for state in range(2 ** int(pixel_counts.max())):
            yield _colours(samples, scene, Variation(state=state))
        return
    # Per vertex: each vertex's colours for each state of its switches, then each pixel's three
    # vertices in every combination of their states.
    corners, weights = samples.corners, samples.weights
    assert corners is not None  # per vertex, corners come with the weights
    by_state = np.stack([_point_colours(samples, scene, Variation(state=state))
                         for state in range(2 ** int(point_counts.max()))])  # (state, side, c, n)
    bits = point_counts[corners]  # (3, k)
    offsets = np.cumsum(bits, axis=0) - bits
    for combination in range(2 ** int(pixel_counts.max())):
        states = np.right_shift(combination, offsets) & ((1 << bits) - 1)  # (3, k)
        at = [weights[j][:, None, None] * by_state[states[j], :, :, corners[j]] for j in range(3)]  # each (k, side, c)
        blended = at[0] + at[1] + at[2]  # sum()'s additions in its order, typed
        sides = np.moveaxis(blended, 0, -1)  # (side, c, k)
        yield sides[0] if len(sides) == 1 else np.where(samples.front, sides[0], sides[1])


def _spread(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The largest difference per pixel (row) of two sets of colours (k, 4)."""
    return np.abs(a - b).max(axis=-1)


def _channel_bound(delta: np.ndarray) -> np.ndarray:
    """The largest change (k,) of a final colour channel from changes ``delta`` (c, k) of the lit
    colours: with a secondary colour (c = 7) it adds to the primary's RGB."""
    if len(delta) == 7:
        return np.maximum((delta[:3] + delta[4:]).max(axis=0), delta[3])
    return delta.max(axis=0)


def _matte(scene: Scene) -> Scene:
    """``scene`` with every material's specular colour black."""
    black = (0.0, 0.0, 0.0, 1.0)
    return replace(scene, objects=tuple(map_materials(o, lambda m: replace(m, specular=black)) for o in scene.objects))


def _without(scene: Scene, light: int) -> Scene:
    """``scene`` without its light number ``light``."""
    return replace(scene, lights=scene.lights[:light] + scene.lights[light + 1:])


def _specular_alone(scene: Scene) -> Scene:
    """``scene`` with every material's emission, ambient and diffuse colour black (alpha too)."""
    black = (0.0, 0.0, 0.0, 0.0)
    return replace(scene, objects=tuple(map_materials(o, lambda m: replace(m, emission=black, ambient=black,
                                                                           diffuse=black))
                                        for o in scene.objects))


def _with_shading(scene: Scene, index: int, shading: Shading) -> Scene:
    """``scene`` with object ``index`` shaded at ``shading``."""
    objects = list(scene.objects)
    objects[index] = replace(objects[index], shading=shading)
    return replace(scene, objects=tuple(objects))


def _hybrid_parts(scene: Scene, index: int) -> tuple[Scene, Scene]:
    """The scenes a hybrid object ``index``'s parts are lit with: its Gouraud terms per vertex
    (specular black), and its specular term per fragment (the other terms black)."""
    return (_with_shading(_matte(scene), index, "vertex"), _with_shading(_specular_alone(scene), index, "fragment"))


def _reads_maps(obj: SceneObject) -> bool:
    """Whether ``obj`` samples a texture or a map for a material term."""
    return obj.texture is not None or any(not isinstance(obj.sources.of(term), str) for term in
                                          ("emission", "ambient", "diffuse", "specular", "shininess"))


def _allowance(scene: Scene, ids: np.ndarray, samples: SurfaceSamples) -> np.ndarray:
    """``float32_reach``'s allowance at the pixels of ``samples`` (k,): its smooth effects as the
    equation decides the switches, or with every switch within reach on if larger (a side may
    change faster than the exact one: a highlight the exact side gates off), and the texels'.
    A hybrid's is the sum of its parts': the Gouraud terms per vertex, the specular term per
    fragment, each alone (the texture environment and its clamp add no more than its parts' changes)."""
    if samples.fragment is not None:
        (gouraud, specular), (gouraud_scene, specular_scene) = samples.parts(), _hybrid_parts(scene, samples.object)
        return _allowance(gouraud_scene, ids, gouraud) + _allowance(specular_scene, ids, specular)
    smooth = np.maximum(_smooth_allowance(scene, ids, samples, EXACT),
                        _smooth_allowance(scene, ids, samples, Variation(state=-1)))
    if not _reads_maps(scene.objects[samples.object]):
        return smooth
    return smooth + _spread(shade(samples, scene, Variation(texel_bias=-TEXEL_EPSILON)),
                            shade(samples, scene, Variation(texel_bias=TEXEL_EPSILON)))


def _snapped_planes(scene: Scene, ids: np.ndarray, samples: SurfaceSamples, rasterizer: Rasterizer
                    ) -> tuple[np.ndarray, SurfaceSamples]:
    """The snapped planes' term of the allowance (k,), and ``samples`` with the switches that the
    snap may move brought within reach. The term is how far the colour moves when the samples move
    to a corner of the square of half-width ``rasterizer.plane_snap_pixels``, with the switches held
    (a finite step, not a slope, so that a nearest texel crossed counts); per fragment, each
    point's position and normal errors grow by how far the move takes them, so that a specular gate
    or a cone edge the move crosses has both sides enumerated (per vertex the points are vertices,
    which no snap moves)."""
    snap = rasterizer.plane_snap_pixels
    if snap == 0.0:
        return np.zeros(len(samples.pixels)), samples
    if samples.fragment is not None:  # a hybrid: the sum of its parts' terms, as for _allowance
        (gouraud, specular), (gouraud_scene, specular_scene) = samples.parts(), _hybrid_parts(scene, samples.object)
        gouraud_term, _ = _snapped_planes(gouraud_scene, ids, gouraud, rasterizer)
        specular_term, specular = _snapped_planes(specular_scene, ids, specular, rasterizer)
        return gouraud_term + specular_term, replace(samples, fragment=specular)
    centre = shade(samples, scene)
    held = replace(EXACT, decide_at=samples.points)
    points = samples.points
    colour, position, normal = [], [], []
    for offset in ((-snap, -snap), (-snap, snap), (snap, -snap), (snap, snap)):
        [at] = interpolate(scene, ids, samples.pixels, samples.space, offset)  # the same pixels: one batch
        colour.append(_spread(shade(at, scene, held), centre))
        position.append(np.abs(at.points.position - points.position).max(axis=0))
        normal.append(np.abs(at.points.normal - points.normal).max(axis=0))
    if samples.weights is not None:
        return np.max(colour, axis=0), samples
    position_error, normal_error = _point_errors(points)
    widened = replace(points, position_error=position_error + np.max(position, axis=0),
                      normal_error=normal_error + np.max(normal, axis=0))
    return np.max(colour, axis=0), replace(samples, points=widened)


def _smooth_allowance(scene: Scene, ids: np.ndarray, samples: SurfaceSamples, side: Variation) -> np.ndarray:
    """The sample position, attribute and pow terms of the allowance (k,), with the switches
    within reach as ``side`` sets them."""
    height, width = ids.shape[:2]
    h = _GRADIENT_STEP
    centre = _point_colours(samples, scene, side)
    lit = _finish(samples, scene, _pixel_colours(samples, centre))

    def slope(offset: tuple[float, float]) -> np.ndarray:
        def moved(sign: float) -> np.ndarray:
            [at] = interpolate(scene, ids, samples.pixels, samples.space, (sign * offset[0], sign * offset[1]))
            return shade(at, scene, replace(side, decide_at=samples.points))  # the same pixels: one batch
        return _spread(moved(1.0), moved(-1.0)) / (2.0 * h)

    rows, cols = np.divmod(samples.pixels, width)
    position = SAMPLE_POSITION_EPSILON * (slope((h, 0.0)) * (cols + 0.5) + slope((0.0, h)) * (height - rows - 0.5))

    delta = np.zeros_like(centre)
    for what in ("position", "normal"):
        for axis in range(3):
            plus, minus = (_point_colours(samples, scene, replace(side, nudge=(what, axis, sign)))
                           for sign in (1.0, -1.0))
            delta += np.maximum(np.abs(plus - centre), np.abs(centre - minus))
    weights = None if samples.weights is None else np.abs(samples.weights)
    # and the interpolated colour's own (per vertex the lit colour, per fragment vertex colours)
    interpolation = _float32_view(samples).interpolation_error * lit.max(axis=-1)
    attributes = _channel_bound(_pixel_colours(samples, delta, weights)) + interpolation
    attributes = np.maximum(attributes - AMPLIFIED_ATTRIBUTE_ERROR, 0.0)

    obj = scene.objects[samples.object]
    powered = _spread(lit, shade(samples, _matte(scene), side)) * max(m.shininess for m in lit_materials(scene, obj))
    for i, light in enumerate(scene.lights):
        if light.is_spot and light.spot_exponent > 0.0:
            powered = powered + _spread(lit, shade(samples, _without(scene, i), side)) * light.spot_exponent
    return position + attributes + powered * np.log(2.0) * POW_LOG2_EPSILON
