"""The float64 reference image: the whole pipeline, given only which triangle covers each pixel.

The GPU is trusted for coverage alone (the ID target: object index + 1 and triangle index per
pixel). For every covered pixel centre the oracle redoes, in float64: the vertex transforms,
perspective-correct barycentrics, interpolation of the varyings, and the lighting. No OpenGL here,
and no Python loop over pixels or triangles (only over objects and lights).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from .geometry import build_mesh
from .lighting import SpaceLight, shade
from .model import Scene
from .transforms import light_vector, model_matrix, normal_matrix, projection_matrix, transform_points, view_matrix

LightingSpace = Literal["eye", "world"]


# A float32 rasteriser evaluates varyings from plane equations anchored at the window origin, so
# its effective sample position is off by a few ulps of the window coordinate. This many:
SAMPLE_POSITION_EPSILON = 2.0**-21  # 4 ulps; llvmpipe needs 2**-23 (measured, see README)
_GRADIENT_STEP = 1e-3  # pixels, for the central differences of sample_position_allowance


def pixel_centres_ndc(
    rows: np.ndarray, cols: np.ndarray, width: int, height: int, offset: tuple[float, float] = (0.0, 0.0)
) -> tuple[np.ndarray, np.ndarray]:
    """NDC coordinates of pixel centres moved by ``offset`` (x right, y up, in pixels); row 0 is
    the top of the image."""
    return (
        (cols + 0.5 + offset[0]) * (2.0 / width) - 1.0,
        1.0 - (rows + 0.5 - offset[1]) * (2.0 / height),
    )


def perspective_barycentrics(clip: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Perspective-correct barycentrics (k, 3) of NDC points (x, y) in triangles given by their
    clip-space vertices ``clip`` (k, 3, 4).

    The weights b satisfy sum b_i (x_i - x w_i) = 0, sum b_i (y_i - y w_i) = 0, sum b_i = 1, so b is
    the cross product of those two rows, normalised to sum 1: no division by w, no clipping needed.
    """
    u = clip[..., 0] - x[:, None] * clip[..., 3]
    v = clip[..., 1] - y[:, None] * clip[..., 3]
    b = np.cross(u, v)
    return b / b.sum(axis=1, keepdims=True)


def reference_image(
    scene: Scene, ids: np.ndarray, space: LightingSpace = "eye", sample_offset: tuple[float, float] = (0.0, 0.0)
) -> np.ndarray:
    """The float64 RGBA image (H, W, 4) the equation gives for ``scene`` with the GPU's coverage
    ``ids`` (H, W, 2), sampled at the pixel centres (moved by ``sample_offset`` pixels, x right,
    y up). ``space`` is where the lighting is computed; any space gives the same image."""
    height, width = ids.shape[:2]
    image = np.empty((height, width, 4))
    image[:] = scene.background
    view = view_matrix(scene.camera)
    clip_from_world = projection_matrix(scene.camera, width / height) @ view
    to_space = view if space == "eye" else np.eye(4)
    eye = transform_points(to_space, np.asarray([scene.camera.eye], np.float64))[0]
    lights = [SpaceLight(l, light_vector(to_space, l)) for l in scene.lights]
    for index, obj in enumerate(scene.objects):
        rows, cols = np.nonzero(ids[..., 0] == index + 1)
        if len(rows) == 0:
            continue
        mesh = build_mesh(obj.mesh)
        model = model_matrix(obj.transform)
        faces = mesh.indices[ids[rows, cols, 1]]
        clip = np.concatenate([mesh.positions, np.ones((len(mesh.positions), 1))], axis=1) @ (clip_from_world @ model).T
        b = perspective_barycentrics(clip[faces], *pixel_centres_ndc(rows, cols, width, height, sample_offset))
        space_model = to_space @ model
        positions = transform_points(space_model, mesh.positions)
        normals = mesh.normals @ normal_matrix(space_model).T
        P = np.einsum("kj,kjd->kd", b, positions[faces])
        N = np.einsum("kj,kjd->kd", b, normals[faces])
        image[rows, cols] = shade(P, N, eye, obj.material, lights, scene.global_ambient,
                                  scene.specular_model, scene.attenuation)
    return image


def sample_position_allowance(scene: Scene, ids: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """How much each of ``pixels`` (an (H, W) mask) may differ from the reference because a float32
    rasteriser samples it a few ulps away from the exact centre:

        allowance = SAMPLE_POSITION_EPSILON * (|dI/dx| x_w + |dI/dy| y_w)

    with x_w, y_w the window coordinates (origin bottom left) and the colour gradient taken by
    central differences of the oracle. It matters only where shading changes fast across the
    screen: grazing silhouettes, where a triangle is seen edge-on. Zero outside ``pixels``.
    """
    height, width = ids.shape[:2]
    masked = np.where(pixels[..., None], ids, 0)
    h = _GRADIENT_STEP

    def slope(dx: float, dy: float) -> np.ndarray:
        ahead = reference_image(scene, masked, sample_offset=(dx, dy))
        behind = reference_image(scene, masked, sample_offset=(-dx, -dy))
        return np.abs(ahead - behind).max(axis=-1) / (2.0 * h)

    rows, cols = np.mgrid[0:height, 0:width]
    x_window, y_window = cols + 0.5, height - rows - 0.5
    allowance = SAMPLE_POSITION_EPSILON * (slope(h, 0.0) * x_window + slope(0.0, h) * y_window)
    return np.where(pixels, allowance, 0.0)
