"""Light gizmos in window coordinates, and what dragging one does. No GL: the window draws the
segments and handles (with Dear ImGui's draw list) and applies the drag's changes as an edit.

Window coordinates are pixels, x to the right and y down from the top-left corner, as the mouse
reports them. Each light gets handles: a positional light one at its position, a directional
light one on its arrow (at the camera's target plus the direction towards the light, the arrow
pointing the way the light travels), and a spot a second one on its axis inside the cone. A handle
moves in the plane through it parallel to the image, so it follows the mouse exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from pygl_lighting.model import Light, Scene, Vec3
from pygl_lighting.transforms import projection_matrix, view_matrix

Part = Literal["position", "direction", "spot"]
Point2 = tuple[float, float]
PICK_RADIUS_PX = 12.0  # a press this close to a handle grabs it
ARROW_LENGTH = 0.35  # the directional arrow's distance from the target, times the camera's distance to it
CONE_LENGTH = 0.2  # a spot's cone, times the camera's distance to its target
_ARROW_HEAD_PX = 9.0
_RIM_POINTS = 24


@dataclass(frozen=True)
class Handle:
    """A draggable point of light ``light``'s gizmo: ``at`` in window coordinates, ``world`` in
    world space."""

    light: int
    part: Part
    at: Point2
    world: tuple[float, float, float]


@dataclass(frozen=True)
class Gizmo:
    """What to draw for one light: line ``segments`` in window coordinates, and its handles."""

    light: int
    segments: tuple[tuple[Point2, Point2], ...]
    handles: tuple[Handle, ...]


class _View:
    """The camera of ``scene`` seen in a window of ``size`` (width, height)."""

    def __init__(self, scene: Scene, size: tuple[int, int]) -> None:
        camera = scene.camera
        self.size = size
        self.clip_from_world = projection_matrix(camera, size[0] / size[1]) @ view_matrix(camera)
        self.target = np.asarray(camera.target, np.float64)
        offset = self.target - np.asarray(camera.eye, np.float64)
        self.distance = float(np.linalg.norm(offset))
        self.forward = offset / self.distance

    def project(self, point: np.ndarray) -> Point2 | None:
        """``point``'s window coordinates; None behind the eye."""
        x, y, _, w = self.clip_from_world @ np.append(point, 1.0)
        if w <= 1e-9:
            return None
        width, height = self.size
        return (float((x / w + 1.0) * 0.5 * width), float((1.0 - y / w) * 0.5 * height))

    def on_plane(self, at: Point2, through: np.ndarray) -> np.ndarray:
        """Where the ray through window point ``at`` meets the plane through ``through`` parallel to the image."""
        width, height = self.size
        ndc = (2.0 * at[0] / width - 1.0, 1.0 - 2.0 * at[1] / height)
        inverse = np.linalg.inv(self.clip_from_world)
        near, far = (inverse @ np.array([*ndc, depth, 1.0]) for depth in (-1.0, 1.0))
        near, far = near[:3] / near[3], far[:3] / far[3]
        direction = far - near
        along = float(np.dot(direction, self.forward))
        if abs(along) < 1e-12:
            return through
        return near + direction * (float(np.dot(through - near, self.forward)) / along)


def gizmos(scene: Scene, size: tuple[int, int]) -> list[Gizmo]:
    """Every light's gizmo, in the order of ``scene.lights``."""
    view = _View(scene, size)
    return [_gizmo(view, index, light) for index, light in enumerate(scene.lights)]


def pick(found: list[Gizmo], cursor: Point2) -> Handle | None:
    """The handle nearest ``cursor`` within PICK_RADIUS_PX, if any."""
    handles = [h for g in found for h in g.handles]
    if not handles:
        return None
    nearest = min(handles, key=lambda h: math.dist(h.at, cursor))
    return nearest if math.dist(nearest.at, cursor) <= PICK_RADIUS_PX else None


def drag_changes(scene: Scene, size: tuple[int, int], handle: Handle, press: Point2, cursor: Point2) -> dict[str, Vec3]:
    """The light fields that dragging ``handle`` of ``scene`` (the scene when the button went
    down) from ``press`` to ``cursor`` gives: a new position, direction towards the light, or spot
    axis, each keeping the length it had (a direction's length does not matter to the equation,
    but keeps the file the user wrote recognisable)."""
    view = _View(scene, size)
    grabbed = np.asarray(handle.world)
    moved = grabbed + view.on_plane(cursor, grabbed) - view.on_plane(press, grabbed)
    light = scene.lights[handle.light]
    if handle.part == "position":
        return {"vector": _vec(moved)}
    origin = view.target if handle.part == "direction" else np.asarray(light.vector, np.float64)
    old = light.vector if handle.part == "direction" else light.spot_direction
    towards = moved - origin
    if not np.any(towards):
        return {}
    new = towards / np.linalg.norm(towards) * float(np.linalg.norm(old))
    return {"vector" if handle.part == "direction" else "spot_direction": _vec(new)}


def _gizmo(view: _View, index: int, light: Light) -> Gizmo:
    segments: list[tuple[Point2, Point2]] = []
    handles: list[Handle] = []

    def handle(part: Part, world: np.ndarray) -> None:
        at = view.project(world)
        if at is not None:
            handles.append(Handle(index, part, at, _vec(world)))

    def line(a: np.ndarray, b: np.ndarray) -> None:
        pa, pb = view.project(a), view.project(b)
        if pa is not None and pb is not None:
            segments.append((pa, pb))

    vector = np.asarray(light.vector, np.float64)
    if light.type == "directional":
        anchor = view.target + vector / np.linalg.norm(vector) * ARROW_LENGTH * view.distance
        tip = view.target + (anchor - view.target) * 0.45
        line(anchor, tip)
        segments.extend(_arrow_head(view.project(anchor), view.project(tip)))
        handle("direction", anchor)
        return Gizmo(index, tuple(segments), tuple(handles))
    handle("position", vector)
    if light.is_spot:
        axis = np.asarray(light.spot_direction, np.float64)
        axis /= np.linalg.norm(axis)
        length = CONE_LENGTH * view.distance
        rim = _cone_rim(vector, axis, math.radians(light.spot_cutoff_deg), length)
        for i, point in enumerate(rim):
            line(point, rim[(i + 1) % len(rim)])
            if i % (len(rim) // 4) == 0:
                line(vector, point)
        handle("spot", vector + axis * length)
        line(vector, vector + axis * length)
    return Gizmo(index, tuple(segments), tuple(handles))


def _cone_rim(apex: np.ndarray, axis: np.ndarray, cutoff: float, length: float) -> list[np.ndarray]:
    """Points on the circle where a cone of half-angle ``cutoff`` along ``axis`` is ``length`` long."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(axis[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u)
    v = np.cross(axis, u)
    return [apex + length * (math.cos(cutoff) * axis + math.sin(cutoff) * (math.cos(phi) * u + math.sin(phi) * v))
            for phi in np.linspace(0.0, 2.0 * math.pi, _RIM_POINTS, endpoint=False)]


def _arrow_head(tail: Point2 | None, tip: Point2 | None) -> list[tuple[Point2, Point2]]:
    """Two short strokes at ``tip``, back towards ``tail``, in window coordinates."""
    if tail is None or tip is None or math.dist(tail, tip) < 1e-6:
        return []
    back = math.atan2(tail[1] - tip[1], tail[0] - tip[0])
    return [(tip, (tip[0] + _ARROW_HEAD_PX * math.cos(back + s), tip[1] + _ARROW_HEAD_PX * math.sin(back + s)))
            for s in (-0.45, 0.45)]


def _vec(v: np.ndarray) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))
