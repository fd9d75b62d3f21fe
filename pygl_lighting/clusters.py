"""Light lists for an object lit by more lights than the light block holds. No OpenGL here.

Each list serves some points of the object and leaves out lights whose bounds there (``culling``'s
bound at the nearest distance between the light and those points) are each below epsilon (1e-7),
weakest first while they sum to at most ``culling.MANY_LIGHTS_TAIL`` (4e-6), so the image differs
from the all-lights one by at most that per channel; the oracle skips by the same rule on its own,
finer bound (the points it shades), so ``check`` verifies the lists on every render.

Per vertex, each vertex of the object's mesh has its own list, bounded at the vertex itself; the
vertex shader finds it by ``gl_VertexID``.

Per fragment, the view is cut into clusters: screen tiles of ``TILE_SIZE`` pixels square, times
slices of eye-space depth, logarithmic over the object's depth range. A fragment of the object
lies in the cluster of its pixel and depth, so its list is bounded over that cluster's box (or
the object's bounding sphere, whichever is farther). The fragment shader finds its cluster from
``gl_FragCoord`` and its interpolated eye-space depth: the boxes are widened by ``_MARGIN``
(relative) so that float32 rounding at a boundary cannot put a point in a cluster whose box does
not hold it.

The entries: a pair (first, end) per list, so that lists alike are stored once (every light that
reaches everywhere makes every list the same), then the distinct lists. Past the light-list
texture's MAX_LIST_ENTRIES they fall back to coarser lists that still hold every light the
finer ones do: each block's candidates, then every light of the object; only the pairs
themselves can be too many (``RenderError``, up front).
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
    cone_maxima,
    contribution_bounds,
    kept_lights,
    light_strengths,
    spot_maxima,
)
from .errors import RenderError
from .geometry import build_mesh
from .interface import LIST_HEADER, MAX_LIST_ENTRIES, ClusterGrid
from .model import Camera, Light, Scene, SceneObject
from .transforms import model_matrix, transform_points

TILE_SIZE = 16  # pixels; a tile's side
MAX_SLICES = 32  # depth slices over an object's depth range
BLOCK_VERTICES = 64  # vertices a block whose lights are chosen first holds on average (see vertex_lists)
_MARGIN = 1e-4  # relative widening of each cluster's box: far above float32's rounding of depth and pixel
BLOCK = 8  # tiles a side of the blocks whose lights are chosen first (see cluster_lists)


@dataclass(frozen=True)
class ClusterLists:
    """The clusters of one per-fragment draw and their light lists: ``grid`` (the shader's
    uniforms) and ``entries``, the R32I contents of ``u_light_list`` (``light_list_entries``)."""

    grid: ClusterGrid
    entries: np.ndarray

    def cluster(self, index: int) -> np.ndarray:
        """The light indices of cluster ``index``."""
        return list_of(self.entries, index)


def list_of(entries: np.ndarray, index: int) -> np.ndarray:
    """The light indices of list ``index`` of light list ``entries``."""
    first, end = entries[LIST_HEADER * index:LIST_HEADER * index + 2]
    return entries[first:end]


def list_sizes(entries: np.ndarray, count: int) -> np.ndarray:
    """The lengths of the first ``count`` lists of light list ``entries``."""
    pairs = entries[:LIST_HEADER * count].reshape(count, LIST_HEADER)
    sizes: np.ndarray = pairs[:, 1] - pairs[:, 0]
    return sizes


def light_list_entries(lists: list[np.ndarray]) -> np.ndarray:
    """``u_light_list``'s entries for ``lists`` of light indices: a pair (first entry, end) per
    list, then the distinct lists, each once."""
    return _ListTable(len(lists)).filled(lists)


class _ListTable:
    """Light list entries being built: ``boxes`` pairs, each pointing at a distinct list."""

    def __init__(self, boxes: int) -> None:
        self.pairs = np.zeros((boxes, LIST_HEADER), np.int64)
        self.lists: list[np.ndarray] = []
        self.size = LIST_HEADER * boxes  # entries so far
        self._at: dict[bytes, tuple[int, int]] = {}

    def set(self, boxes: np.ndarray | int, lights: np.ndarray) -> None:
        """Box or boxes ``boxes`` read the list ``lights`` (stored unless an equal one is)."""
        key = lights.astype(np.int32).tobytes()
        at = self._at.get(key)
        if at is None:
            at = self._at[key] = (self.size, self.size + len(lights))
            self.lists.append(lights)
            self.size += len(lights)
        self.pairs[boxes] = at

    def filled(self, lists: list[np.ndarray]) -> np.ndarray:
        """The entries with box i reading ``lists[i]``."""
        for box, lights in enumerate(lists):
            self.set(box, lights)
        return self.entries()

    def entries(self) -> np.ndarray:
        return np.concatenate([self.pairs.ravel(), *self.lists]).astype(np.int32)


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
    bound = _Bound(scene, obj, lights, view)
    # A cluster that misses the object's bounding sphere holds none of its points: it gets no list.
    meets = _box_distance(lo, hi, bound.centre[None])[:, 0] <= bound.radius
    blocks = []
    for s, by, bx in itertools.product(range(slices), range(0, ny, BLOCK), range(0, nx, BLOCK)):
        j, i = np.meshgrid(np.arange(by, min(by + BLOCK, ny)), np.arange(bx, min(bx + BLOCK, nx)), indexing="ij")
        block = ((s * ny + j) * nx + i).ravel()
        blocks.append(block[meets[block]])
    return ClusterLists(grid, _lists(bound, lo, hi, blocks, indices, epsilon, f"object {obj.name!r}'s clusters"))


def vertex_lists(scene: Scene, obj: SceneObject, lights: tuple[Light, ...], indices: np.ndarray,
                 view: np.ndarray, epsilon: float) -> np.ndarray:
    """The light list entries of ``obj``'s vertices (per vertex): one list per vertex of its mesh,
    in the vertex buffer's order (the vertex shader's ``gl_VertexID``), of ``lights`` (with their
    ``indices`` in the light texture), as ``_lists`` chooses them at each vertex's own position,
    the vertices grouped into blocks by the cubes of a grid over their box (n^3 cubes for about
    BLOCK_VERTICES n^3 vertices: fewer blocks would keep more candidates, more cost more passes)."""
    points = transform_points(view @ model_matrix(obj.transform), build_mesh(obj.mesh).positions)
    lo, hi = points.min(axis=0), points.max(axis=0)
    side = max(1, round((len(points) / BLOCK_VERTICES) ** (1.0 / 3.0)))
    edge = max(float((hi - lo).max()) / side, 1e-30)
    cube = np.minimum(((points - lo) / edge).astype(np.int64), side - 1)
    key = (cube[:, 2] * side + cube[:, 1]) * side + cube[:, 0]
    order = np.argsort(key, kind="stable")
    blocks = np.split(order, np.flatnonzero(np.diff(key[order])) + 1)
    return _lists(_Bound(scene, obj, lights, view), points, points, blocks, indices, epsilon,
                  f"object {obj.name!r}'s vertices")


def _lists(bound: _Bound, lo: np.ndarray, hi: np.ndarray, blocks: Iterable[np.ndarray], indices: np.ndarray,
           epsilon: float, what: str) -> np.ndarray:
    """The light list entries of the boxes (lo, hi): each box of ``blocks`` leaves out lights whose
    bounds there are each at most ``epsilon`` and sum to at most MANY_LIGHTS_TAIL, weakest first
    (``epsilon`` 0 keeps every light everywhere); a box in no block gets an empty list.

    Two steps, each with half the tail: each of ``blocks`` (box indices) keeps the lights that the
    box around it does not let skip, and each of its boxes skips from those. A light skipped by the
    block is bounded at each of its boxes by its bound over the block, so each box's skipped lights
    still sum to at most MANY_LIGHTS_TAIL. Past MAX_LIST_ENTRIES each box reads its block's list
    (the first step's), and past that too every one of ``indices`` (``what`` names the boxes in
    the error where even the pairs are too many)."""
    boxes = len(lo)
    if LIST_HEADER * boxes + len(indices) > MAX_LIST_ENTRIES:
        raise RenderError(f"{what}: {boxes} light lists need {LIST_HEADER * boxes + len(indices)} entries at "
                          f"least, more than the light-list texture's {MAX_LIST_ENTRIES} (a smaller mesh or size)")
    fine, coarse = _ListTable(boxes), _ListTable(boxes)
    budget = MANY_LIGHTS_TAIL / 2.0 if epsilon > 0.0 else 0.0
    for block in blocks:
        if not len(block):
            continue
        block_lo, block_hi = lo[block].min(axis=0), hi[block].max(axis=0)
        candidates = np.flatnonzero(kept_lights(bound(block_lo[None], block_hi[None])[0], budget, epsilon))
        coarse.set(block, indices[candidates])
        if (bound.least(block_lo, block_hi, candidates) > epsilon).all():
            fine.set(block, indices[candidates])  # no box of the block can leave any out: none is at most epsilon
            continue
        kept = kept_lights(bound(lo[block], hi[block], candidates), budget, epsilon)
        for box, keep in zip(block, kept):
            fine.set(box, indices[candidates[keep]])
    for table in (fine, coarse):
        if table.size <= MAX_LIST_ENTRIES:
            return table.entries()
    every = _ListTable(boxes)
    every.set(np.arange(boxes), indices)
    return every.entries()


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

    def least(self, lo: np.ndarray, hi: np.ndarray, which: np.ndarray) -> np.ndarray:
        """Lower bounds (lights,) of the bounds of the lights ``which`` over any box inside the box
        (lo, hi) (each (3,)): at its farthest point from each light (a box inside is nearer, and a
        bound falls with distance), 0 for a spotlight (the cone over a smaller box may be smaller)."""
        far = np.linalg.norm(np.maximum(np.abs(self.eye[which] - lo), np.abs(self.eye[which] - hi)), axis=1)
        attenuation = attenuation_maxima(self.scene, self.attenuations[which],
                                         np.maximum(far, self.object_distance[which]))
        least = contribution_bounds(self.strength[which] * self.object_cones[which], self.positional[which],
                                    attenuation)
        return np.where(self.spots[which], 0.0, least)
