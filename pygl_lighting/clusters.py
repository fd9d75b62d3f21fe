"""Clustered light lists for an object lit by more lights than the light block holds. No OpenGL here.

The view is cut into clusters: screen tiles of ``TILE_SIZE`` pixels square, times slices of
eye-space depth, logarithmic over the object's depth range. A fragment of the object lies in the
cluster of its pixel and depth, so a light's largest contribution to it is bounded by
``culling``'s bound at the nearest distance between the light and that cluster's box (or the
object's bounding sphere, whichever is farther). Each cluster's list leaves out the weakest lights
whose bounds sum to at most epsilon, as ``culling.reaching_lights`` does for a whole object, so the
image differs from the all-lights one by at most epsilon per channel; the oracle keeps every light
(up to its own proven 1e-7), so ``check`` verifies the lists on every render.

The fragment shader finds its cluster from ``gl_FragCoord`` and its interpolated eye-space depth:
the boxes are widened by ``_MARGIN`` (relative) so that float32 rounding at a boundary cannot put
a point in a cluster whose box does not hold it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .culling import attenuation_maxima, bounding_sphere, kept_lights, light_strengths, spot_maxima
from .interface import ClusterGrid
from .model import Camera, Light, Scene, SceneObject

TILE_SIZE = 32  # pixels; a tile's side
MAX_SLICES = 16  # depth slices over an object's depth range
_MARGIN = 1e-4  # relative widening of each cluster's box: far above float32's rounding of depth and pixel
_CHUNK = 2048  # clusters whose bounds are computed at once (memory: chunk x lights floats)


@dataclass(frozen=True)
class ClusterLists:
    """The clusters of one draw and their light lists: ``grid`` (the shader's uniforms) and
    ``entries``, the R32I contents of ``u_light_list`` (offsets, then light indices)."""

    grid: ClusterGrid
    entries: np.ndarray

    def cluster(self, index: int) -> np.ndarray:
        """The light indices of cluster ``index``."""
        return self.entries[self.entries[index]:self.entries[index + 1]]


def light_list_entries(lists: list[np.ndarray]) -> np.ndarray:
    """``u_light_list``'s entries for ``lists`` of light indices: n + 1 offsets, then the lists."""
    sizes = np.array([len(l) for l in lists], np.int64)
    offsets = len(lists) + 1 + np.concatenate([[0], np.cumsum(sizes)])
    return np.concatenate([offsets, *lists]).astype(np.int32)


def depth_range(camera: Camera, obj: SceneObject, view: np.ndarray) -> tuple[float, float]:
    """The eye-space depths (distances in front of the eye) ``obj``'s bounding sphere spans, within
    the near and far planes."""
    centre, radius = bounding_sphere(obj)
    depth = -(view[:3, :3] @ centre + view[:3, 3])[2]
    near = max(camera.near, depth - radius)
    return near, max(near, min(camera.far, depth + radius))


def cluster_grid(camera: Camera, obj: SceneObject, view: np.ndarray, size: tuple[int, int]) -> ClusterGrid:
    """The clusters of ``obj``'s draw at ``size`` = (width, height): TILE_SIZE tiles, and up to
    MAX_SLICES logarithmic depth slices over its depth range."""
    z0, z1 = depth_range(camera, obj, view)
    span = math.log(z1 / z0)
    slices = max(1, min(MAX_SLICES, math.ceil(span / 0.05)))  # slices no thinner than 5 % of their depth
    scale = slices / span if span > 0.0 else 0.0
    tiles = (-(-size[0] // TILE_SIZE), -(-size[1] // TILE_SIZE))
    return ClusterGrid(TILE_SIZE, (tiles[0], tiles[1], slices), (z0, scale))


def cluster_boxes(camera: Camera, grid: ClusterGrid, size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """The eye-space boxes (lo, hi), each (clusters, 3), holding each cluster of ``grid`` (widened
    by the margin), in the shader's order: x fastest, then y, then slice."""
    width, height = size
    (nx, ny, slices), (z0, scale), t = grid.counts, grid.depths, grid.tile_size
    tan_y = math.tan(math.radians(camera.fov_y_deg) / 2.0)
    tan_x = tan_y * width / height
    steps = np.arange(slices + 1, dtype=np.float64)
    depths = z0 * np.exp(steps / scale) if scale > 0.0 else np.full(slices + 1, z0)
    near, far = depths[:-1] * (1.0 - _MARGIN), depths[1:] * (1.0 + _MARGIN)
    x = (2.0 * np.minimum(np.arange(nx + 1) * t, width) / width - 1.0) * tan_x  # tile edges, per unit depth
    y = (2.0 * np.minimum(np.arange(ny + 1) * t, height) / height - 1.0) * tan_y
    widen = _MARGIN * np.array([tan_x, tan_y])
    s, j, i = (axis.ravel() for axis in np.meshgrid(np.arange(slices), np.arange(ny), np.arange(nx), indexing="ij"))
    lo_xy = np.stack([x[i] - widen[0], y[j] - widen[1]], axis=1)
    hi_xy = np.stack([x[i + 1] + widen[0], y[j + 1] + widen[1]], axis=1)
    n, f = near[s, None], far[s, None]
    lo = np.concatenate([np.minimum(lo_xy * n, lo_xy * f), -f], axis=1)
    hi = np.concatenate([np.maximum(hi_xy * n, hi_xy * f), -n], axis=1)
    return lo, hi


def cluster_lists(scene: Scene, obj: SceneObject, lights: tuple[Light, ...], indices: np.ndarray,
                  view: np.ndarray, size: tuple[int, int], epsilon: float) -> ClusterLists:
    """The light lists of ``obj``'s clusters at ``size``: of ``lights`` (with their ``indices`` in
    the light texture), each cluster keeps all but the weakest whose bounds there sum to at most
    ``epsilon`` (0 keeps every light everywhere)."""
    grid = cluster_grid(scene.camera, obj, view, size)
    lo, hi = cluster_boxes(scene.camera, grid, size)
    positional = np.array([l.type == "positional" for l in lights])
    eye = np.array([view[:3, :3] @ np.asarray(l.vector, np.float64) + view[:3, 3] for l in lights]).reshape(-1, 3)
    centre, radius = bounding_sphere(obj)
    centre = view[:3, :3] @ centre + view[:3, 3]
    object_distance = np.maximum(np.linalg.norm(eye - centre, axis=1) - radius, 0.0)
    strength = light_strengths(scene, obj, lights) * spot_maxima(obj, lights)
    lists: list[np.ndarray] = []
    for start in range(0, len(lo), _CHUNK):
        gap = np.maximum(np.maximum(lo[start:start + _CHUNK, None] - eye, eye - hi[start:start + _CHUNK, None]), 0.0)
        distance = np.maximum(np.linalg.norm(gap, axis=2), object_distance)  # (clusters, lights)
        with np.errstate(invalid="ignore"):  # an unbounded attenuation times a black light: nothing
            bounds = np.where(strength > 0.0, strength * np.where(positional, attenuation_maxima(
                scene, lights, distance), 1.0), 0.0)
        lists += [indices[keep] for keep in kept_lights(bounds, epsilon)]
    return ClusterLists(grid, light_list_entries(lists))
