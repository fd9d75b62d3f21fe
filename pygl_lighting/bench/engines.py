"""The renderers the bench times, behind one interface: ours, fixed-function OpenGL, and VTK.

Each runs in a process of its own (see ``workers``), so that their OpenGL contexts never displace
one another and the process CPU time is the renderer's alone.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from ..culling import LIGHT_EPSILON
from ..model import Scene

Size = tuple[int, int]


class Engine(Protocol):
    """A renderer drawing scenes into RGBA8 targets of a given size."""

    def info(self) -> str:
        """What renders: the GL renderer string and version."""

    def unsupported(self, scene: Scene) -> str | None:
        """What in ``scene`` this renderer cannot express; None if it can render it."""

    def image(self, scene: Scene, size: Size) -> np.ndarray:
        """Render and read back (H, W, 4) uint8, top row first; the first call compiles and uploads."""

    def objects(self, scene: Scene, size: Size) -> np.ndarray | None:
        """Which object covers each pixel, (H, W) (index + 1, 0: background), where the renderer says."""

    def frame(self, scene: Scene, size: Size) -> None:
        """Draw one frame and wait until the GL has finished it; no readback."""


# Our renderer with one or all of the render plan's skips turned off, to time what each saves:
# engine name -> (light epsilon, cull objects outside the view, cull hidden back faces).
SKIP_ENGINES: dict[str, tuple[float, bool, bool]] = {
    "ours, nothing skipped": (0.0, False, False),
    "ours, every light": (0.0, True, True),
    "ours, every object": (LIGHT_EPSILON, False, True),
    "ours, back faces": (LIGHT_EPSILON, True, False),
}


class OursEngine:
    """Our shader pack through ``Renderer`` on the default context (EGL, else OSMesa), with the
    render plan's skips as ``skips`` say (light epsilon, view culling, back-face culling)."""

    def __init__(self, skips: tuple[float, bool, bool] = (LIGHT_EPSILON, True, True)) -> None:
        from ..gl import Renderer, create_context

        self.ctx = create_context()
        self.renderer = Renderer(self.ctx, *skips)

    def info(self) -> str:
        return f"{self.ctx.info['GL_RENDERER']}, OpenGL {self.ctx.info['GL_VERSION']} via {self.ctx.extra['backend']}"

    def unsupported(self, scene: Scene) -> str | None:
        return None

    def image(self, scene: Scene, size: Size) -> np.ndarray:
        return np.ascontiguousarray(self.renderer.render(scene, size, "f1").color)

    def objects(self, scene: Scene, size: Size) -> np.ndarray | None:
        ids = self.renderer.render(scene, size, "f1", ids=True).ids
        return None if ids is None else np.ascontiguousarray(ids[..., 0])

    def frame(self, scene: Scene, size: Size) -> None:
        self.renderer.draw(scene, size, "f1")
        self.ctx.finish()


class FixedFunctionEngine:
    """OpenGL's fixed-function lighting on a compatibility-profile context of ``backend``: EGL, the
    path ours takes, or OSMesa."""

    def __init__(self, backend: str) -> None:
        from ..gl.fixed_function import FixedFunctionRenderer

        self.renderer = FixedFunctionRenderer(backend)

    def info(self) -> str:
        return self.renderer.info

    def unsupported(self, scene: Scene) -> str | None:
        from ..gl.fixed_function import unsupported

        return unsupported(scene)

    def image(self, scene: Scene, size: Size) -> np.ndarray:
        return self.renderer.render(scene, size)

    def objects(self, scene: Scene, size: Size) -> np.ndarray | None:
        return None

    def frame(self, scene: Scene, size: Size) -> None:
        self.renderer.draw(scene, size)
        self.renderer.finish()


# engine name -> the backend of its compatibility-profile context.
FIXED_FUNCTION_ENGINES = {"fixed-function": "egl", "fixed-function, OSMesa": "osmesa"}


def open_engine(name: str) -> Engine:
    """The engine called ``name`` ("ours", one of SKIP_ENGINES or FIXED_FUNCTION_ENGINES, or "vtk");
    ImportError if VTK is missing."""
    if name == "ours":
        return OursEngine()
    if name in SKIP_ENGINES:
        return OursEngine(SKIP_ENGINES[name])
    if name in FIXED_FUNCTION_ENGINES:
        return FixedFunctionEngine(FIXED_FUNCTION_ENGINES[name])
    from .vtk_peer import VtkEngine

    return VtkEngine()
