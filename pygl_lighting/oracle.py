"""The float64 reference image: the whole pipeline, given only which triangle covers each pixel.

The GPU is trusted for coverage alone (the ID target: object index + 1 and triangle index per
pixel). For every covered pixel centre the oracle redoes, in float64, in two steps:

- ``interpolate``: the vertex transforms and the perspective-correct interpolation at the sample
  of the position, normal and material attributes (per fragment), or the barycentric weights of
  the triangle's vertices (per vertex): ``SurfaceSamples``;
- ``shade``: the lighting of those samples, after interpolation (per fragment) or at the vertices
  with the colour clamped, then interpolated (per vertex), and the texture environment.

``reference_image`` composes them; ``float32_allowance`` re-shades the same samples with the
equation's edges moved. No OpenGL here, and no Python loop over pixels or triangles (only over
objects, lights and batches of pixels).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, fields, replace
from functools import partial
from typing import Literal

import numpy as np

from .geometry import build_mesh, require
from .lighting import Lighting, SpaceLight
from .lighting import shade as lighting_equation
from .model import Attribute, Material, Scene, SceneObject, lit_materials, specular_model_of
from .surface import PointAttributes, surface_material, texture_environment
from .transforms import light_vector, model_matrix, normal_matrix, projection_matrix, transform_points, view_matrix

LightingSpace = Literal["eye", "world"]
_CHUNK = 8192  # pixels per batch


# What the GPU's float32 arithmetic may legitimately change; see float32_allowance.
# A rasteriser evaluates varyings from plane equations anchored at the window origin, so its
# effective sample position is off by a few ulps of the window coordinate:
SAMPLE_POSITION_EPSILON = 2.0**-21  # 4 ulps; llvmpipe needs 2**-23 (measured, see README)
# N.L computed in float32 from an interpolated, normalised normal may round either way this close
# to the specular gate [N.L > 0] (normals carry the interpolation error of grazing views):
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
_GRADIENT_STEP = 1e-3  # pixels, for the central differences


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
        [X[:, j] * Y[:, k] - X[:, k] * Y[:, j], W[:, k] * Y[:, j] - W[:, j] * Y[:, k], X[:, k] * W[:, j] - X[:, j] * W[:, k]],
        axis=-1,
    )


def interpolation_planes(clip_xyw: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Per triangle, coefficients (3, m + 1, t) = (A, B, C) whose evaluation A + B x + C y at the
    NDC sample (x, y) gives the numerators (m) and the denominator (last) of the
    perspective-correct interpolation of the vertex ``values`` (t, 3, m)."""
    planes = perspective_planes(clip_xyw)  # (t, vertex, coefficient)
    numerator = np.einsum("tic,tim->cmt", planes, values)
    return np.concatenate([numerator, planes.sum(axis=1).T[:, None, :]], axis=1)


def _material_attributes(obj: SceneObject) -> dict[Attribute, np.ndarray]:
    """The per-vertex arrays (n, c) that ``obj``'s material sources and texture read, by attribute;
    the mesh must have them (MeshError otherwise)."""
    arrays = {attribute: require(obj.mesh, attribute, f"object {obj.name!r}'s material") for attribute in obj.attributes}
    return {attribute: values.reshape(len(values), -1) for attribute, values in arrays.items()}


def _points(arrays: dict[Attribute, np.ndarray]) -> PointAttributes:
    """PointAttributes from component-first arrays (c, k) by attribute; gloss becomes (k,)."""
    return PointAttributes(**{a: v[0] if a == "gloss" else v for a, v in arrays.items()})


@dataclass(frozen=True)
class SurfacePoints:
    """Points of an object's surface, component-first, in the lighting space: ``position`` and
    ``normal`` (3, n) (the normal not necessarily unit), and the material ``attributes`` there."""

    position: np.ndarray
    normal: np.ndarray
    attributes: PointAttributes

    def take(self, which: np.ndarray) -> SurfacePoints:
        """The points that ``which`` selects: a boolean mask (n,) or indices."""
        def pick(values: np.ndarray | None) -> np.ndarray | None:
            return None if values is None else values[..., which]

        attributes = PointAttributes(**{f.name: pick(getattr(self.attributes, f.name))
                                        for f in fields(PointAttributes)})
        return SurfacePoints(self.position[:, which], self.normal[:, which], attributes)


@dataclass(frozen=True)
class SurfaceSamples:
    """One object's visible surface at k covered pixels, as ``interpolate`` finds it for ``shade``.

    Per fragment, ``points`` are the k surface points at the samples, interpolated. Per vertex,
    ``points`` are the vertices of the triangles that cover the pixels; each pixel's three are the
    ``points`` columns ``corners`` (3, k), to be blended with ``weights`` (3, k), the
    perspective-correct barycentrics at the sample (negative just outside the triangle). ``front``
    (k,) says whether the pixel's triangle faces the viewer; ``texcoords`` (2, k) are the texture
    coordinates at the samples, for the object's texture (None without one)."""

    object: int  # the index in scene.objects
    pixels: np.ndarray  # (k,) flat indices into the image, row-major
    space: LightingSpace  # of positions and normals
    view: np.ndarray  # world -> eye space, the camera's
    front: np.ndarray
    points: SurfacePoints
    texcoords: np.ndarray | None
    corners: np.ndarray | None = None  # per vertex only
    weights: np.ndarray | None = None  # per vertex only


def _distinct(indices: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray]:
    """The distinct values of ``indices`` (any shape, values in [0, size)), in increasing order,
    and where each of ``indices`` is among them (np.unique's inverse, in O(size) without sorting)."""
    present = np.zeros(size, bool)
    present[indices] = True
    values = np.flatnonzero(present)
    position = np.empty(size, np.intp)
    position[values] = np.arange(len(values))
    return values, position[indices]


def interpolate(scene: Scene, ids: np.ndarray, pixels: np.ndarray | None = None, space: LightingSpace = "eye",
                sample_offset: tuple[float, float] = (0.0, 0.0)) -> Iterator[SurfaceSamples]:
    """The surface ``scene`` shows at ``pixels`` (flat indices into the GPU's coverage ``ids``
    (H, W, 2), row-major; default: every covered pixel), sampled at the pixel centres moved by
    ``sample_offset`` (pixels, x right, y up), with positions and normals in ``space``: in batches
    of one object's pixels, at most _CHUNK each (in the order of ``pixels``), so that the
    temporaries stay in the CPU's cache. Pixels that no object covers are left out."""
    height, width = ids.shape[:2]
    flat_ids = ids.reshape(-1, 2)
    pixels = np.flatnonzero(flat_ids[:, 0] > 0) if pixels is None else np.asarray(pixels, np.intp)
    objects = flat_ids[pixels, 0]
    view = view_matrix(scene.camera)
    clip_from_world = projection_matrix(scene.camera, width / height) @ view
    to_space = view if space == "eye" else np.eye(4)
    for index, obj in enumerate(scene.objects):
        mine = pixels[objects == index + 1]
        if len(mine):
            model = model_matrix(obj.transform)
            yield from _object_samples(scene, index, mine, flat_ids[mine, 1], (width, height), space, view,
                                       sample_offset, clip_from_world @ model, to_space @ model)


def _object_samples(scene: Scene, index: int, pixels: np.ndarray, triangles: np.ndarray, size: tuple[int, int],
                    space: LightingSpace, view: np.ndarray, sample_offset: tuple[float, float],
                    clip_from_object: np.ndarray, space_from_object: np.ndarray) -> Iterator[SurfaceSamples]:
    """``interpolate``'s work for object ``index``, at its ``pixels`` covered by its ``triangles``:
    the triangles and their vertices set up once, then the pixels in batches."""
    obj = scene.objects[index]
    mesh = build_mesh(obj.mesh)
    used, slot = _distinct(triangles, len(mesh.indices))  # only the triangles that cover a pixel
    vertices, corner = _distinct(mesh.indices[used], len(mesh.positions))  # (t, 3): their vertices
    clip_xyw = transform_points(clip_from_object, mesh.positions[vertices], homogeneous=True)[:, [0, 1, 3]][corner]
    # Counter-clockwise in window space is front facing (GL's default); the sign of the
    # homogeneous determinant gives the winding, vertices behind the eye included.
    front_facing = np.linalg.det(clip_xyw) > 0.0
    positions = transform_points(space_from_object, mesh.positions[vertices])
    normals = mesh.normals[vertices] @ normal_matrix(space_from_object).T
    attributes = {name: values[vertices] for name, values in _material_attributes(obj).items()}
    batches = _batches(pixels, slot, size, sample_offset)
    if scene.shading == "vertex":  # the vertices, to be lit and clamped as fixed-function GL did, then blended
        planes = np.ascontiguousarray(perspective_planes(clip_xyw).transpose(2, 1, 0))  # (coefficient, vertex, t)
        vertex_points = SurfacePoints(positions.T, normals.T, _points({name: v.T for name, v in attributes.items()}))
        for chunk, triangle, x, y in batches:
            p = np.take(planes, triangle, axis=2)  # (coefficient, vertex, k)
            weights = p[0] + x * p[1] + y * p[2]
            weights /= weights.sum(axis=0)
            # The vertices this batch lights, and each pixel's three among them:
            batch_triangles, batch_triangle = _distinct(triangle, len(corner))
            needed, batch_corner = _distinct(corner[batch_triangles], len(vertices))
            corners = np.take(batch_corner.T, batch_triangle, axis=1)
            points = vertex_points.take(needed)
            uv = None if obj.texture is None else _blend(points.attributes.texcoords, corners, weights)
            yield SurfaceSamples(index, chunk, space, view, front_facing[triangle], points, uv, corners, weights)
    else:  # position, normal and material attributes interpolated, to be lit
        values = np.concatenate([positions, normals, *attributes.values()], axis=1)
        planes = interpolation_planes(clip_xyw, values[corner])
        widths = np.cumsum([v.shape[1] for v in attributes.values()])[:-1]
        for chunk, triangle, x, y in batches:
            a, b, c = np.take(planes, triangle, axis=2)
            plane = a + x * b + y * c
            interpolated = plane[:-1] / plane[-1]  # (m, k): the vertex values at the samples
            points = SurfacePoints(interpolated[:3], interpolated[3:6],
                                   _points(dict(zip(attributes, np.split(interpolated[6:], widths)))))
            uv = None if obj.texture is None else points.attributes.texcoords
            yield SurfaceSamples(index, chunk, space, view, front_facing[triangle], points, uv)


def _batches(pixels: np.ndarray, slot: np.ndarray, size: tuple[int, int], sample_offset: tuple[float, float]
             ) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """``pixels`` (k,) and their triangles' ``slot`` (k,) in batches of at most _CHUNK, each with
    the NDC x and y of its samples (see ``pixel_centres_ndc``)."""
    width, height = size
    for start in range(0, len(pixels), _CHUNK):
        chunk = pixels[start:start + _CHUNK]
        rows, cols = np.divmod(chunk, width)
        yield (chunk, slot[start:start + _CHUNK], *pixel_centres_ndc(rows, cols, width, height, sample_offset))


def _blend(values: np.ndarray, corners: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """The (c, k) sums over each pixel's three vertices of the vertex ``values`` (c, n) at ``corners``
    (3, k) times ``weights`` (3, k)."""
    at = np.take(values, corners, axis=1)  # (c, vertex, k)
    return at[:, 0] * weights[0] + at[:, 1] * weights[1] + at[:, 2] * weights[2]


def _lighting(scene: Scene, obj: SceneObject, samples: SurfaceSamples, gate_bias: float, cone_bias: float) -> Lighting:
    """The scene's lights, eye and viewer in the space of ``samples``, and ``obj``'s specular model."""
    view = samples.view
    to_space = view if samples.space == "eye" else np.eye(4)
    eye = transform_points(to_space, np.asarray([scene.camera.eye], np.float64))[0]
    # Viewer at infinity: eye space's +Z, the direction back towards the camera.
    view_direction = None if scene.local_viewer else to_space[:3, :3] @ np.linalg.inv(view[:3, :3]) @ [0.0, 0.0, 1.0]
    return Lighting(
        lights=[SpaceLight(l, light_vector(to_space, l), to_space[:3, :3] @ np.asarray(l.spot_direction))
                for l in scene.lights],
        global_ambient=scene.global_ambient,
        specular_model=specular_model_of(scene, obj),
        attenuation_form=scene.attenuation,
        eye=eye,
        view_direction=view_direction,
        gate_bias=gate_bias,
        cone_bias=cone_bias,
    )


def shade(samples: SurfaceSamples, scene: Scene, *, gate_bias: float = 0.0, cone_bias: float = 0.0,
          texel_bias: float = 0.0, absolute_weights: bool = False) -> np.ndarray:
    """The float64 RGBA colours (k, 4) the equation gives at ``samples``, a row per pixel in the
    order of ``samples.pixels``. ``scene`` is the one they were interpolated for, or one that
    differs from it only in its materials and lights (the geometry is in the samples).
    ``gate_bias``, ``cone_bias`` (see ``lighting.Lighting``) and ``texel_bias`` (see
    ``surface.sample_map``) move the edges and the texture samples, for ``float32_allowance``.
    With ``absolute_weights``, per-vertex colours are blended with |b_i| instead of b_i (they differ
    where a pixel centre lies just outside its triangle): the bound that measuring needs."""
    obj = scene.objects[samples.object]
    materials = lit_materials(scene, obj)  # with two-sided lighting, back faces get the last one, normal reversed
    lit = partial(_lit, obj=obj, scene=scene, lighting=_lighting(scene, obj, samples, gate_bias, cone_bias),
                  texel_bias=texel_bias)
    if samples.weights is not None:  # per vertex: the vertices lit, then each pixel's three blended
        weights = np.abs(samples.weights) if absolute_weights else samples.weights
        blended = _blend(lit(samples.points, materials[0], 1.0), samples.corners, weights)
        if scene.two_sided:
            back = _blend(lit(samples.points, materials[-1], -1.0), samples.corners, weights)
            blended = np.where(samples.front, blended, back)
    elif scene.two_sided:
        front = samples.front
        blended = np.empty((7 if scene.separate_specular else 4, len(samples.pixels)))
        blended[:, front] = lit(samples.points.take(front), materials[0], 1.0)
        blended[:, ~front] = lit(samples.points.take(~front), materials[-1], -1.0)
    else:
        blended = lit(samples.points, materials[0], 1.0)
    return texture_environment(blended, obj.texture, samples.texcoords, texel_bias).T


def _lit(points: SurfacePoints, material: Material, sign: float, obj: SceneObject, scene: Scene, lighting: Lighting,
         texel_bias: float) -> np.ndarray:
    """``lighting.shade``'s colours (4 or 7, n) at ``points`` of ``obj`` with ``material``, the
    normal times ``sign``."""
    surface = surface_material(material, obj.sources, points.attributes, texel_bias)
    return lighting_equation(points.position, sign * points.normal, surface, lighting, scene.separate_specular)


def reference_image(
    scene: Scene,
    ids: np.ndarray,
    space: LightingSpace = "eye",
    sample_offset: tuple[float, float] = (0.0, 0.0),
    gate_bias: float = 0.0,
    cone_bias: float = 0.0,
    absolute_weights: bool = False,
    texel_bias: float = 0.0,
) -> np.ndarray:
    """The float64 RGBA image (H, W, 4) the equation gives for ``scene`` with the GPU's coverage
    ``ids`` (H, W, 2), sampled at the pixel centres: ``shade`` of each batch ``interpolate`` gives,
    the background elsewhere. ``space`` is where the lighting is computed; any space gives the
    same image. ``sample_offset`` goes to ``interpolate``, the rest to ``shade``."""
    height, width = ids.shape[:2]
    image = np.empty((height * width, 4))
    image[:] = scene.background
    for samples in interpolate(scene, ids, space=space, sample_offset=sample_offset):
        image[samples.pixels] = shade(samples, scene, gate_bias=gate_bias, cone_bias=cone_bias,
                                      texel_bias=texel_bias, absolute_weights=absolute_weights)
    return image.reshape(height, width, 4)


def float32_allowance(scene: Scene, ids: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """How much each of ``pixels`` (an (H, W) mask) may differ from the exact reference because
    the GPU computes in float32, zero outside ``pixels``. These effects, all negligible except where
    the image is (nearly) discontinuous or steep:

    - sample position: SAMPLE_POSITION_EPSILON * (|dI/dx| x_w + |dI/dy| y_w), with x_w, y_w the
      window coordinates (origin bottom left) and the colour gradient from central differences;
      it matters at grazing silhouettes, where a triangle is seen edge-on;
    - the edges: |I(edges moved out) - I(edges moved in)|, by GATE_EPSILON for the specular gate
      on the terminator (N.L = 0), where a highlight may be cut off, and by CONE_EPSILON for the
      rim of a spotlight's cone; and by TEXEL_EPSILON for texture samples, where a nearest
      texel may flip to its neighbour and a bilinear weight moves;
    - pow: the specular part of I times n ln2 POW_LOG2_EPSILON, the precision GLSL specifies for
      pow, which matters in bright highlights of high shininess n; and likewise the part of I from
      each spotlight times its spot exponent.

    The pixels are interpolated once and shaded again for each variant; only the gradient's moved
    samples are interpolated anew.
    """
    allowance = np.zeros(ids.shape[:2])
    for samples in interpolate(scene, ids, np.flatnonzero(pixels)):
        allowance.reshape(-1)[samples.pixels] = _allowance(scene, ids, samples)
    return allowance


def _spread(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The largest difference per pixel (row) of two sets of colours (k, 4)."""
    return np.abs(a - b).max(axis=-1)


def _matte(scene: Scene) -> Scene:
    """``scene`` with every material's specular colour black."""
    def matte(m: Material | None) -> Material | None:
        return None if m is None else replace(m, specular=(0.0, 0.0, 0.0, 1.0))

    return replace(scene, objects=tuple(replace(o, material=matte(o.material), back_material=matte(o.back_material))
                                        for o in scene.objects))


def _allowance(scene: Scene, ids: np.ndarray, samples: SurfaceSamples) -> np.ndarray:
    """``float32_allowance`` at the pixels of ``samples`` (k,)."""
    height, width = ids.shape[:2]
    pixels = samples.pixels
    h = _GRADIENT_STEP

    def moved(offset: tuple[float, float]) -> np.ndarray:
        [at] = interpolate(scene, ids, pixels, sample_offset=offset)  # the same pixels: one batch
        return shade(at, scene)

    slope_x = _spread(moved((h, 0.0)), moved((-h, 0.0))) / (2.0 * h)
    slope_y = _spread(moved((0.0, h)), moved((0.0, -h))) / (2.0 * h)
    rows, cols = np.divmod(pixels, width)
    x_window, y_window = cols + 0.5, height - rows - 0.5
    # More permissive edges only add light, so this is the bound even where weights are negative.
    gate = _spread(
        shade(samples, scene, gate_bias=-GATE_EPSILON, cone_bias=-CONE_EPSILON, texel_bias=-TEXEL_EPSILON,
              absolute_weights=True),
        shade(samples, scene, gate_bias=GATE_EPSILON, cone_bias=CONE_EPSILON, texel_bias=TEXEL_EPSILON,
              absolute_weights=True))
    exact = shade(samples, scene)
    specular = _spread(exact, shade(samples, _matte(scene)))  # the specular part of each pixel
    powered = specular * max(m.shininess for m in lit_materials(scene, scene.objects[samples.object]))
    for i, light in enumerate(scene.lights):
        if light.is_spot and light.spot_exponent > 0.0:
            spotlit = _spread(exact, shade(samples, replace(scene, lights=scene.lights[:i] + scene.lights[i + 1:])))
            powered = powered + spotlit * light.spot_exponent
    return (SAMPLE_POSITION_EPSILON * (slope_x * x_window + slope_y * y_window) + gate
            + powered * np.log(2.0) * POW_LOG2_EPSILON)
