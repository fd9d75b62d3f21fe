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
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from .culling import (
    MANY_LIGHTS_TAIL,
    attenuation_maxima,
    attenuations,
    bounding_sphere,
    box_corners,
    cone_maxima,
    contribution_bounds,
    kept_lights,
    light_strengths,
    spot_maxima,
)
from .interface import CellGrid, ClusterGrid
from .model import Camera, Light, Scene, SceneObject
from .transforms import model_matrix, transform_points

TILE_SIZE = 16  # pixels; a tile's side
MAX_SLICES = 32  # depth slices over an object's depth range
MAX_CELLS = 16  # cells a side of a per-vertex draw's grid
_MARGIN = 1e-4  # relative widening of each cluster's box: far above float32's rounding of depth and pixel
BLOCK = 8  # tiles a side of the blocks whose lights are chosen first (see cluster_lists)


@dataclass(frozen=True)
class ClusterLists:
    """The clusters of one per-fragment draw and their light lists: ``grid`` (the shader's
    uniforms) and ``entries``, the R32I contents of ``u_light_list`` (offsets, then light indices)."""

    grid: ClusterGrid
    entries: np.ndarray

    def cluster(self, index: int) -> np.ndarray:
        """The light indices of cluster ``index``."""
        return list_of(self.entries, index)


@dataclass(frozen=True)
class CellLists:
    """The cells of one per-vertex draw and their light lists (as ``ClusterLists``)."""

    grid: CellGrid
    entries: np.ndarray


def list_of(entries: np.ndarray, index: int) -> np.ndarray:
    """The light indices of list ``index`` of light list ``entries``."""
    return entries[entries[index]:entries[index + 1]]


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
    """The light lists of ``obj``'s clusters at ``size`` (per fragment): of ``lights`` (with their
    ``indices`` in the light texture), as ``_lists`` chooses them, blocks of BLOCK x BLOCK tiles of
    one slice first."""
    grid = cluster_grid(scene.camera, obj, view, size)
    lo, hi = cluster_boxes(scene.camera, grid, size)
    nx, ny, slices = grid.counts
    blocks = (((s * ny + j) * nx + i).ravel()
              for s, by, bx in itertools.product(range(slices), range(0, ny, BLOCK), range(0, nx, BLOCK))
              for j, i in [np.meshgrid(np.arange(by, min(by + BLOCK, ny)), np.arange(bx, min(bx + BLOCK, nx)),
                                       indexing="ij")])
    return ClusterLists(grid, _lists(_Bound(scene, obj, lights, view), lo, hi, blocks, indices, epsilon))


def cell_grid(obj: SceneObject, view: np.ndarray) -> CellGrid:
    """The cells of ``obj``'s per-vertex draw: its eye-space bounding box (of its object-space box's
    corners, widened by the margin) cut into up to MAX_CELLS cubes a side of equal edges."""
    corners = transform_points(view @ model_matrix(obj.transform), box_corners(obj.mesh))
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    widen = _MARGIN * (np.abs(lo).max() + np.abs(hi).max()) + 1e-30
    lo, hi = lo - widen, hi + widen
    edge = (hi - lo).max() / MAX_CELLS
    counts = np.clip(np.ceil((hi - lo) / edge), 1, MAX_CELLS).astype(int)
    return CellGrid((int(counts[0]), int(counts[1]), int(counts[2])), tuple(float(v) for v in lo),  # type: ignore[arg-type]
                    tuple(float(v) for v in counts / (hi - lo)))  # type: ignore[arg-type]


def cell_boxes(grid: CellGrid) -> tuple[np.ndarray, np.ndarray]:
    """The eye-space boxes (lo, hi), each (cells, 3), of ``grid``'s cells (widened by the margin),
    in the shader's order: x fastest, then y, then z."""
    counts, origin, scale = np.array(grid.counts), np.array(grid.origin), np.array(grid.scale)
    z, y, x = (axis.ravel() for axis in np.meshgrid(*(np.arange(n) for n in counts[::-1]), indexing="ij"))
    cell = np.stack([x, y, z], axis=1).astype(np.float64)
    widen = _MARGIN * (np.abs(origin).max() + (counts / scale).max())
    return origin + cell / scale - widen, origin + (cell + 1.0) / scale + widen


def cell_lists(scene: Scene, obj: SceneObject, lights: tuple[Light, ...], indices: np.ndarray,
               view: np.ndarray, epsilon: float) -> CellLists:
    """The light lists of ``obj``'s cells (per vertex): of ``lights`` (with their ``indices`` in
    the light texture), as ``_lists`` chooses them, blocks of BLOCK^3 cells first."""
    grid = cell_grid(obj, view)
    lo, hi = cell_boxes(grid)
    nx, ny, nz = grid.counts
    blocks = (((k * ny + j) * nx + i).ravel()
              for bz, by, bx in itertools.product(range(0, nz, BLOCK), range(0, ny, BLOCK), range(0, nx, BLOCK))
              for k, j, i in [np.meshgrid(np.arange(bz, min(bz + BLOCK, nz)), np.arange(by, min(by + BLOCK, ny)),
                                          np.arange(bx, min(bx + BLOCK, nx)), indexing="ij")])
    return CellLists(grid, _lists(_Bound(scene, obj, lights, view), lo, hi, blocks, indices, epsilon))


def _lists(bound: _Bound, lo: np.ndarray, hi: np.ndarray, blocks: Iterable[np.ndarray], indices: np.ndarray,
           epsilon: float) -> np.ndarray:
    """The light list entries of the boxes (lo, hi): each leaves out lights whose bounds there are
    each at most ``epsilon`` and sum to at most MANY_LIGHTS_TAIL, weakest first (``epsilon`` 0
    keeps every light everywhere); a box that misses the object's bounding sphere holds none of
    its points and gets an empty list.

    Two steps, each with half the tail: each of ``blocks`` (box indices) keeps the lights that the
    box around it does not let skip, and each of its boxes skips from those. A light skipped by the
    block is bounded at each of its boxes by its bound over the block, so each box's skipped lights
    still sum to at most MANY_LIGHTS_TAIL."""
    lists: list[np.ndarray] = [_EMPTY] * len(lo)
    budget = MANY_LIGHTS_TAIL / 2.0 if epsilon > 0.0 else 0.0
    for block in blocks:
        block = block[_box_distance(lo[block], hi[block], bound.centre[None])[:, 0] <= bound.radius]
        if not len(block):
            continue
        block_lo, block_hi = lo[block].min(axis=0), hi[block].max(axis=0)
        candidates = np.flatnonzero(kept_lights(bound(block_lo[None], block_hi[None])[0], budget, epsilon))
        kept = kept_lights(bound(lo[block], hi[block], candidates), budget, epsilon)
        for box, keep in zip(block, kept):
            lists[box] = indices[candidates[keep]]
    return light_list_entries(lists)


_EMPTY = np.zeros(0, np.int64)


def _box_distance(lo: np.ndarray, hi: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Distances (boxes, points) from boxes (lo, hi each (boxes, 3)) to ``points`` (points, 3)."""
    gap = np.maximum(np.maximum(lo[:, None] - points, points - hi[:, None]), 0.0)
    distance: np.ndarray = np.linalg.norm(gap, axis=-1)
    return distance


class _Bound:
    """culling's bound of each light over eye-space boxes intersected with ``obj``'s bounding sphere:
    at the farther of the nearest distances to the box and to the sphere, and with a spotlight's
    cone over the smaller of the box's bounding sphere and the object's."""

    def __init__(self, scene: Scene, obj: SceneObject, lights: tuple[Light, ...], view: np.ndarray) -> None:
        self.scene, self.lights, self.view, self.attenuations = scene, lights, view, attenuations(lights)
        self.positional = np.array([l.type == "positional" for l in lights], bool)
        self.spots = np.array([l.is_spot for l in lights], bool)
        self.eye = np.array([view[:3, :3] @ np.asarray(l.vector, np.float64) + view[:3, 3]
                             for l in lights]).reshape(-1, 3)
        centre, self.radius = bounding_sphere(obj)
        self.centre = view[:3, :3] @ centre + view[:3, 3]
        self.object_distance = np.maximum(np.linalg.norm(self.eye - self.centre, axis=1) - self.radius, 0.0)
        self.strength = light_strengths(scene, obj, lights)
        self.object_cones = spot_maxima(obj, lights)

    def __call__(self, lo: np.ndarray, hi: np.ndarray, which: np.ndarray | None = None) -> np.ndarray:
        """The bounds (boxes, lights) of the lights ``which`` (default: all) over the boxes."""
        which = np.arange(len(self.strength)) if which is None else which
        distance = np.maximum(_box_distance(lo, hi, self.eye[which]), self.object_distance[which])
        attenuation = attenuation_maxima(self.scene, self.attenuations[which], distance)
        # A spotlight's cone over the box's bounding sphere, and over the object's: the smaller holds.
        strength = self.strength[which] * self.object_cones[which]
        if self.spots[which].any():
            cones = cone_maxima(tuple(self.lights[i] for i in which), self.view, (lo + hi) / 2.0,
                                np.linalg.norm(hi - lo, axis=1) / 2.0)
            strength = self.strength[which] * np.minimum(self.object_cones[which], cones)
        return contribution_bounds(strength, self.positional[which], attenuation)
