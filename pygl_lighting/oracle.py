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

from .geometry import build_mesh
from .lighting import SpaceLight, shade
from .model import Scene
from .transforms import light_vector, model_matrix, normal_matrix, projection_matrix, transform_points, view_matrix

LightingSpace = Literal["eye", "world"]
_CHUNK = 8192  # pixels per batch


# What the GPU's float32 arithmetic may legitimately change; see float32_allowance.
# A rasteriser evaluates varyings from plane equations anchored at the window origin, so its
# effective sample position is off by a few ulps of the window coordinate:
SAMPLE_POSITION_EPSILON = 2.0**-21  # 4 ulps; llvmpipe needs 2**-23 (measured, see README)
# N.L computed in float32 from interpolated, normalised vectors is off by a few ulps of 1, so the
# specular gate [N.L > 0] may fall either way this close to the terminator:
SPECULAR_GATE_EPSILON = 1e-5
# GLSL computes pow(x, n) as exp2(n log2 x) and lets log2 be off by 2^-21 (absolute) on [0.5, 2],
# so x^n may be off by a relative n ln2 2^-21: 2.0e-5 at n = 60 (llvmpipe: 1.35e-5 at n = 128).
POW_LOG2_EPSILON = 2.0**-21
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

        b_i(x, y) = e_i(x, y) / sum_j e_j(x, y),   e_i = a_i + b_i x + c_i y,   row i = (a_i, b_i, c_i)

    from the clip-space x, y, w of the vertices ``clip_xyw`` (t, 3, 3). The weights solve
    sum b_i (X_i - x W_i) = 0, sum b_i (Y_i - y W_i) = 0, sum b_i = 1, so e is the cross product of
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


def reference_image(
    scene: Scene,
    ids: np.ndarray,
    space: LightingSpace = "eye",
    sample_offset: tuple[float, float] = (0.0, 0.0),
    specular_gate: float = 0.0,
) -> np.ndarray:
    """The float64 RGBA image (H, W, 4) the equation gives for ``scene`` with the GPU's coverage
    ``ids`` (H, W, 2), sampled at the pixel centres. ``space`` is where the lighting is computed;
    any space gives the same image. ``sample_offset`` (pixels, x right, y up) and
    ``specular_gate`` (see ``lighting.shade``) move the sample and the gate, for ``float32_allowance``."""
    height, width = ids.shape[:2]
    flat_ids = ids.reshape(-1, 2)
    objects, triangles = flat_ids[:, 0], flat_ids[:, 1]
    image = np.empty((height * width, 4))
    image[:] = scene.background
    view = view_matrix(scene.camera)
    clip_from_world = projection_matrix(scene.camera, width / height) @ view
    to_space = view if space == "eye" else np.eye(4)
    eye = transform_points(to_space, np.asarray([scene.camera.eye], np.float64))[0]
    lights = [SpaceLight(l, light_vector(to_space, l)) for l in scene.lights]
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

        def lit(P: np.ndarray, N: np.ndarray) -> np.ndarray:
            return shade(P, N, eye, obj.material, lights, scene.global_ambient, scene.specular_model,
                         scene.attenuation, specular_gate)

        # What the vertex stage outputs: per fragment, position and normal (lit after
        # interpolation); per vertex, the clamped colour (lit before, as fixed-function GL did).
        per_vertex = scene.shading == "vertex"
        varyings = lit(positions.T, normals.T).T if per_vertex else np.concatenate([positions, normals], axis=1)
        covering = np.zeros(len(mesh.indices), bool)  # set up only the triangles that cover a pixel
        covering[triangles[pixels]] = True
        used = np.flatnonzero(covering)
        slot = np.zeros(len(mesh.indices), np.intp)
        slot[used] = np.arange(len(used))
        faces = mesh.indices[used]
        planes = interpolation_planes(clip[:, [0, 1, 3]][faces], varyings[faces])
        # In chunks, so that the temporaries stay in the CPU's cache.
        for start in range(0, len(pixels), _CHUNK):
            chunk = pixels[start:start + _CHUNK]
            rows, cols = np.divmod(chunk, width)
            x, y = pixel_centres_ndc(rows, cols, width, height, sample_offset)
            a, b, c = planes[:, :, slot[triangles[chunk]]]
            plane = a + x * b + y * c
            interpolated = plane[:-1] / plane[-1]  # (m, k): the varyings at the pixels
            image[chunk] = (interpolated if per_vertex else lit(interpolated[:3], interpolated[3:])).T
    return image.reshape(height, width, 4)


def float32_allowance(scene: Scene, ids: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """How much each of ``pixels`` (an (H, W) mask) may differ from the exact reference because
    the GPU computes in float32, zero outside ``pixels``. Two effects, both negligible except where
    the image is (nearly) discontinuous:

    - sample position: SAMPLE_POSITION_EPSILON * (|dI/dx| x_w + |dI/dy| y_w), with x_w, y_w the
      window coordinates (origin bottom left) and the colour gradient from central differences;
      it matters at grazing silhouettes, where a triangle is seen edge-on;
    - the specular gate: |I(gate at -e) - I(gate at +e)| with e = SPECULAR_GATE_EPSILON; it
      matters on the terminator (N.L = 0), where a highlight may be cut off;
    - pow: the specular part of I times n ln2 POW_LOG2_EPSILON, the precision GLSL specifies for
      pow; it matters in bright highlights of high shininess n.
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
    gate = spread({"specular_gate": -SPECULAR_GATE_EPSILON}, {"specular_gate": SPECULAR_GATE_EPSILON})
    matte = replace(scene, objects=tuple(
        replace(o, material=replace(o.material, specular=(0.0, 0.0, 0.0, 1.0))) for o in scene.objects))
    specular = np.abs(reference_image(scene, masked) - reference_image(matte, masked)).max(axis=-1)
    shininess = np.array([0.0] + [o.material.shininess for o in scene.objects])[masked[..., 0]]
    allowance = (SAMPLE_POSITION_EPSILON * (slope_x * x_window + slope_y * y_window) + gate
                 + specular * shininess * np.log(2.0) * POW_LOG2_EPSILON)
    return np.where(pixels, allowance, 0.0)
