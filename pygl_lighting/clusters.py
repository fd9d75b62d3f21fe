"""Clustered light lists for an object lit by more lights than the light block holds. No OpenGL here.

The view is cut into clusters: screen tiles of ``TILE_SIZE`` pixels square, times slices of
eye-space depth, logarithmic over the object's depth range. A fragment of the object lies in the
cluster of its pixel and depth, so a light's largest contribution to it is bounded by
``culling``'s bound at the nearest distance between the light and that cluster's box (or the
object's bounding sphere, whichever is farther). Each cluster's list leaves out lights whose
bounds are each below epsilon (1e-7), weakest first while they sum to at most
``culling.MANY_LIGHTS_TAIL`` (4e-6), so the image differs from the all-lights one by at most that
per channel; the oracle skips by the same rule on its own, finer bound (the points it shades), so
``check`` verifies the lists on every render.

The fragment shader finds its cluster from ``gl_FragCoord`` and its interpolated eye-space depth:
the boxes are widened by ``_MARGIN`` (relative) so that float32 rounding at a boundary cannot put
a point in a cluster whose box does not hold it.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from .culling import (
    MANY_LIGHTS_TAIL,
    attenuation_maxima,
    attenuations,
    bounding_sphere,
    kept_lights,
    light_strengths,
    spot_maxima,
)
from .interface import ClusterGrid
from .model import Camera, Light, Scene, SceneObject

TILE_SIZE = 32  # pixels; a tile's side
MAX_SLICES = 16  # depth slices over an object's depth range
_MARGIN = 1e-4  # relative widening of each cluster's box: far above float32's rounding of depth and pixel
BLOCK = 4  # tiles a side of the blocks whose lights are chosen first (see cluster_lists)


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
    the light texture), each cluster leaves out lights whose bounds there are each at most
    ``epsilon`` and sum to at most MANY_LIGHTS_TAIL, weakest first (``epsilon`` 0 keeps every light
    everywhere); a cluster whose box misses the object's bounding sphere holds none of its
    fragments and gets an empty list.

    Two steps, each with half the tail: a block of BLOCK x BLOCK tiles of one slice keeps the
    lights that its whole box does not let skip, and each of its clusters skips from those. A light
    skipped by the block is bounded at each of its clusters by its bound over the block, so each
    cluster's skipped lights still sum to at most MANY_LIGHTS_TAIL."""
    grid = cluster_grid(scene.camera, obj, view, size)
    lo, hi = cluster_boxes(scene.camera, grid, size)
    bound = _Bound(scene, obj, lights, view)
    nx, ny, slices = grid.counts
    lists: list[np.ndarray] = [_EMPTY] * len(lo)
    budget = MANY_LIGHTS_TAIL / 2.0 if epsilon > 0.0 else 0.0
    for s, by, bx in itertools.product(range(slices), range(0, ny, BLOCK), range(0, nx, BLOCK)):
        j, i = np.meshgrid(np.arange(by, min(by + BLOCK, ny)), np.arange(bx, min(bx + BLOCK, nx)), indexing="ij")
        clusters = ((s * ny + j) * nx + i).ravel()
        clusters = clusters[_box_distance(lo[clusters], hi[clusters], bound.centre[None])[:, 0] <= bound.radius]
        if not len(clusters):
            continue
        block_lo, block_hi = lo[clusters].min(axis=0), hi[clusters].max(axis=0)
        candidates = np.flatnonzero(kept_lights(bound(block_lo[None], block_hi[None])[0], budget, epsilon))
        kept = kept_lights(bound(lo[clusters], hi[clusters], candidates), budget, epsilon)
        for c, keep in zip(clusters, kept):
            lists[c] = indices[candidates[keep]]
    return ClusterLists(grid, light_list_entries(lists))


_EMPTY = np.zeros(0, np.int64)


def _box_distance(lo: np.ndarray, hi: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distances (boxes, points) from boxes (lo, hi each (boxes, 3)) to ``points`` (points, 3)."""
    gap = np.maximum(np.maximum(lo[:, None] - points, points - hi[:, None]), 0.0)
    distance: np.ndarray = np.linalg.norm(gap, axis=-1)
    return distance


class _Bound:
    """culling's bound of each light over eye-space boxes intersected with ``obj``'s bounding sphere:
    at the farther of the nearest distances to the box and to the sphere."""

    def __init__(self, scene: Scene, obj: SceneObject, lights: tuple[Light, ...], view: np.ndarray) -> None:
        self.scene, self.attenuations = scene, attenuations(lights)
        self.positional = np.array([l.type == "positional" for l in lights], bool)
        self.eye = np.array([view[:3, :3] @ np.asarray(l.vector, np.float64) + view[:3, 3]
                             for l in lights]).reshape(-1, 3)
        centre, self.radius = bounding_sphere(obj)
        self.centre = view[:3, :3] @ centre + view[:3, 3]
        self.object_distance = np.maximum(np.linalg.norm(self.eye - self.centre, axis=1) - self.radius, 0.0)
        self.strength = light_strengths(scene, obj, lights) * spot_maxima(obj, lights)

    def __call__(self, lo: np.ndarray, hi: np.ndarray, which: np.ndarray | None = None) -> np.ndarray:
        """The bounds (boxes, lights) of the lights ``which`` (default: all) over the boxes."""
        which = np.arange(len(self.strength)) if which is None else which
        distance = np.maximum(_box_distance(lo, hi, self.eye[which]), self.object_distance[which])
        attenuation = attenuation_maxima(self.scene, self.attenuations[which], distance)
        strength = self.strength[which]
        with np.errstate(invalid="ignore"):  # an unbounded attenuation times a black light: nothing
            return np.where(strength > 0.0, strength * np.where(self.positional[which], attenuation, 1.0), 0.0)
