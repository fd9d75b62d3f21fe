"""Where the lab's panel and its scene go: the panel docked at the window's right edge, its full
height, as wide as the user drags it; the scene drawn in the rest, so the panel never covers it.
Sizes in the window's coordinates (what glfw's events and ImGui use) scale by the UI scale; the
scene's pixels are framebuffer pixels (more of them on a HiDPI screen). No GL.
"""

from __future__ import annotations

from dataclasses import dataclass

PANEL_WIDTH = 360.0  # at a UI scale of 1, in window coordinates
MIN_PANEL_WIDTH = 240.0
MIN_SCENE_WIDTH = 48.0  # what a panel dragged wide leaves of the scene, at a UI scale of 1


@dataclass(frozen=True)
class SceneArea:
    """The scene's part of the window, from its left edge: ``window`` in window coordinates (for
    the mouse, gizmos and overlay), ``pixels`` in framebuffer pixels (what is rendered)."""

    window: tuple[int, int]
    pixels: tuple[int, int]


def panel_width(wanted: float, window_width: float, scale: float) -> float:
    """The docked panel's width: ``wanted``, at least MIN_PANEL_WIDTH, but always leaving the scene
    MIN_SCENE_WIDTH of the window (both times ``scale``): a narrow window narrows the panel."""
    return max(min(max(wanted, MIN_PANEL_WIDTH * scale), window_width - MIN_SCENE_WIDTH * scale), 0.0)


def scene_area(window: tuple[int, int], framebuffer: tuple[int, int], panel: float) -> SceneArea:
    """The area left of a docked panel ``panel`` wide (0: no panel) in a ``window`` whose
    framebuffer is ``framebuffer`` pixels."""
    width = max(int(window[0] - panel), 0)
    ratio = framebuffer[0] / window[0] if window[0] else 1.0
    pixels = min(round(width * ratio), framebuffer[0]) if panel else framebuffer[0]
    return SceneArea((width, window[1]), (pixels, framebuffer[1]))
