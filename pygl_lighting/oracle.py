"""The float64 reference image: the whole pipeline, given only which triangle covers each pixel.

The GPU is trusted for coverage alone (the ID target: object index + 1 and triangle index per
pixel). For every covered pixel centre the oracle redoes, in float64: the vertex transforms,
perspective-correct interpolation of the varyings, and the lighting, after interpolation (per
fragment) or at the vertices with the colour clamped, then interpolated (per vertex). No OpenGL
here, and no Python loop over pixels or triangles (only over objects and lights).
"""

from __future__ import annotations

from dataclasses import replace
from typing import Literal

import numpy as np

from .geometry import build_mesh, require
from .lighting import Lighting, SpaceLight, shade
from .model import Material, Scene, SceneObject, lit_materials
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


def _material_attributes(obj: SceneObject) -> dict[str, np.ndarray]:
    """The per-vertex arrays (n, c) that ``obj``'s material sources and texture read, by attribute;
    the mesh must have them (MeshError otherwise)."""
    arrays = {attribute: require(obj.mesh, attribute, f"object {obj.name!r}'s material") for attribute in obj.attributes}
    return {attribute: values.reshape(len(values), -1) for attribute, values in arrays.items()}


def _points(arrays: dict[str, np.ndarray]) -> PointAttributes:
    """PointAttributes from component-first arrays (c, k) by attribute; gloss becomes (k,)."""
    return PointAttributes(**{a: v[0] if a == "gloss" else v for a, v in arrays.items()})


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
    ``ids`` (H, W, 2), sampled at the pixel centres. ``space`` is where the lighting is computed;
    any space gives the same image. ``sample_offset`` (pixels, x right, y up) and
    ``gate_bias``, ``cone_bias`` (see ``lighting.Lighting``) and ``texel_bias`` (see
    ``surface.sample_map``) move the sample, the edges and the texture samples, for
    ``float32_allowance``.
    With ``absolute_weights``, per-vertex colours are blended with |b_i| instead of b_i (they differ
    where a pixel centre lies just outside its triangle): the bound that measuring needs."""
    height, width = ids.shape[:2]
    flat_ids = ids.reshape(-1, 2)
    objects, triangles = flat_ids[:, 0], flat_ids[:, 1]
    image = np.empty((height * width, 4))
    image[:] = scene.background
    view = view_matrix(scene.camera)
    clip_from_world = projection_matrix(scene.camera, width / height) @ view
    to_space = view if space == "eye" else np.eye(4)
    eye = transform_points(to_space, np.asarray([scene.camera.eye], np.float64))[0]
    # Viewer at infinity: eye space's +Z, the direction back towards the camera.
    view_direction = None if scene.local_viewer else to_space[:3, :3] @ np.linalg.inv(view[:3, :3]) @ [0.0, 0.0, 1.0]
    lighting = Lighting(
        lights=[SpaceLight(l, light_vector(to_space, l), to_space[:3, :3] @ np.asarray(l.spot_direction))
                for l in scene.lights],
        global_ambient=scene.global_ambient,
        specular_model=scene.specular_model,
        attenuation_form=scene.attenuation,
        eye=eye,
        view_direction=view_direction,
        gate_bias=gate_bias,
        cone_bias=cone_bias,
    )
    for index, obj in enumerate(scene.objects):
        pixels = np.flatnonzero(objects == index + 1)
        if len(pixels) == 0:
            continue
        mesh = build_mesh(obj.mesh)
        model = model_matrix(obj.transform)
        space_model = to_space @ model
        clip = transform_points(clip_from_world @ model, mesh.positions, homogeneous=True)
        positions = transform_points(space_model, mesh.positions)
        normals = mesh.normals @ normal_matrix(space_model).T

        attributes = _material_attributes(obj)
        names = list(attributes)
        materials = lit_materials(scene, obj)
        front, back = materials[0], materials[-1]

        def lit(P: np.ndarray, N: np.ndarray, points: dict[str, np.ndarray],
                facing_front: np.ndarray | bool = True) -> np.ndarray:
            """``shade``'s colours (4 or 7, k): front faces with the material; with two-sided
            lighting, back faces with the back material and the normal reversed."""
            def side(material: Material, where: np.ndarray | slice, sign: float) -> np.ndarray:
                surface = surface_material(material, obj.sources, _points({k: v[:, where] for k, v in points.items()}),
                                           texel_bias)
                return shade(P[:, where], sign * N[:, where], surface, lighting, scene.separate_specular)

            if not scene.two_sided:
                return side(front, slice(None), 1.0)
            facing_front = np.broadcast_to(facing_front, P.shape[1])
            out = np.empty((7 if scene.separate_specular else 4, P.shape[1]))
            out[:, facing_front] = side(front, facing_front, 1.0)
            out[:, ~facing_front] = side(back, ~facing_front, -1.0)
            return out

        covering = np.zeros(len(mesh.indices), bool)  # set up only the triangles that cover a pixel
        covering[triangles[pixels]] = True
        used = np.flatnonzero(covering)
        slot = np.zeros(len(mesh.indices), np.intp)
        slot[used] = np.arange(len(used))
        faces = mesh.indices[used]
        clip_xyw = clip[:, [0, 1, 3]][faces]
        # Counter-clockwise in window space is front facing (GL's default); the sign of the
        # homogeneous determinant gives the winding, vertices behind the eye included.
        front_facing = np.linalg.det(clip_xyw) > 0.0
        per_vertex = scene.shading == "vertex"
        vertex_points = {name: attributes[name].T for name in names}
        if per_vertex:  # the vertices lit and clamped, as fixed-function GL did; then blended
            colors = lit(positions.T, normals.T, vertex_points).T[faces]  # (t, 3 vertices, 4 or 7)
            if scene.two_sided:
                back_colors = lit(positions.T, normals.T, vertex_points, False).T[faces]
                colors = np.where(front_facing[:, None, None], colors, back_colors)
            planes = perspective_planes(clip_xyw)
            uv = attributes["texcoords"][faces] if obj.texture is not None else None  # for the texture environment
        else:  # position, normal and material attributes interpolated, then lit
            values = np.concatenate([positions, normals, *attributes.values()], axis=1)
            planes = interpolation_planes(clip_xyw, values[faces])
        # In chunks, so that the temporaries stay in the CPU's cache.
        for start in range(0, len(pixels), _CHUNK):
            chunk = pixels[start:start + _CHUNK]
            rows, cols = np.divmod(chunk, width)
            x, y = pixel_centres_ndc(rows, cols, width, height, sample_offset)
            triangle = slot[triangles[chunk]]
            if per_vertex:
                p = planes[triangle]  # (k, vertex, coefficient)
                weights = p[..., 0] + x[:, None] * p[..., 1] + y[:, None] * p[..., 2]
                weights /= weights.sum(axis=1, keepdims=True)
                pixel_uv = None if uv is None else np.einsum("kv,kvc->ck", weights, uv[triangle])
                if absolute_weights:
                    weights = np.abs(weights)
                blended = np.einsum("kv,kvc->ck", weights, colors[triangle])
            else:
                a, b, c = planes[:, :, triangle]
                plane = a + x * b + y * c
                interpolated = plane[:-1] / plane[-1]  # (m, k): the vertex values at the pixels
                split = np.split(interpolated[6:], np.cumsum([attributes[n].shape[1] for n in names])[:-1])
                points = dict(zip(names, split))
                blended = lit(interpolated[:3], interpolated[3:6], points, front_facing[triangle])
                pixel_uv = points.get("texcoords")
            image[chunk] = texture_environment(blended, obj.texture, pixel_uv, texel_bias).T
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
    """
    height, width = ids.shape[:2]
    masked = np.where(pixels[..., None], ids, 0)
    h = _GRADIENT_STEP

    def spread(a: dict, b: dict) -> np.ndarray:
        return np.abs(reference_image(scene, masked, **a) - reference_image(scene, masked, **b)).max(axis=-1)

    rows, cols = np.mgrid[0:height, 0:width]
    x_window, y_window = cols + 0.5, height - rows - 0.5
    slope_x = spread({"sample_offset": (h, 0.0)}, {"sample_offset": (-h, 0.0)}) / (2.0 * h)
    slope_y = spread({"sample_offset": (0.0, h)}, {"sample_offset": (0.0, -h)}) / (2.0 * h)
    # More permissive edges only add light, so this is the bound even where weights are negative.
    gate = spread({"gate_bias": -GATE_EPSILON, "cone_bias": -CONE_EPSILON, "absolute_weights": True,
                   "texel_bias": -TEXEL_EPSILON},
                  {"gate_bias": GATE_EPSILON, "cone_bias": CONE_EPSILON, "absolute_weights": True,
                   "texel_bias": TEXEL_EPSILON})
    exact = reference_image(scene, masked)

    def part_lost_in(other: Scene) -> np.ndarray:
        """How much of the exact image ``other`` lacks, per pixel."""
        return np.abs(exact - reference_image(other, masked)).max(axis=-1)

    def matte(m: Material | None) -> Material | None:
        return None if m is None else replace(m, specular=(0.0, 0.0, 0.0, 1.0))

    specular = part_lost_in(replace(scene, objects=tuple(
        replace(o, material=matte(o.material), back_material=matte(o.back_material)) for o in scene.objects)))
    shininess = np.array([0.0] + [max(m.shininess for m in lit_materials(scene, o)) for o in scene.objects])
    shininess = shininess[masked[..., 0]]
    powered = specular * shininess
    for i, light in enumerate(scene.lights):
        if light.is_spot and light.spot_exponent > 0.0:
            spotlit = part_lost_in(replace(scene, lights=scene.lights[:i] + scene.lights[i + 1:]))
            powered = powered + spotlit * light.spot_exponent
    allowance = (SAMPLE_POSITION_EPSILON * (slope_x * x_window + slope_y * y_window) + gate
                 + powered * np.log(2.0) * POW_LOG2_EPSILON)
    return np.where(pixels, allowance, 0.0)
