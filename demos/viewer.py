"""Interactive viewer: the shader pack in a glfw window, orbiting a scene.

    .venv/bin/python demos/viewer.py [SCENE] [--size 960x540]

Drag with the mouse or use the arrow keys to orbit, +/- (or the wheel) to zoom, P to switch between
Phong and Blinn-Phong, G between per-fragment and per-vertex (Gouraud) shading, A between clamped
and unclamped attenuation, S to save a screenshot, Esc to quit. With --frames N --screenshot OUT.png it draws N frames, saves the window and exits (the tests
run it that way under Xvfb). Needs the `window` extra (glfw) and a display.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import replace
from pathlib import Path

import glfw
import numpy as np
from PIL import Image

from pygl_lighting.errors import PglError
from pygl_lighting.gl import Renderer, create_context
from pygl_lighting.image_size import parse_size
from pygl_lighting.model import Scene
from pygl_lighting.scene_file import load_scene


class Orbit:
    """The camera's eye on a sphere around its target: yaw and pitch in radians, and a distance."""

    def __init__(self, scene: Scene) -> None:
        offset = np.subtract(scene.camera.eye, scene.camera.target)
        self.distance = float(np.linalg.norm(offset))
        self.yaw = math.atan2(offset[0], offset[2])
        self.pitch = math.asin(offset[1] / self.distance)

    def turn(self, d_yaw: float, d_pitch: float) -> None:
        self.yaw += d_yaw
        self.pitch = min(max(self.pitch + d_pitch, -1.5), 1.5)  # stay clear of the poles (up = +Y)

    def zoom(self, factor: float) -> None:
        self.distance = min(max(self.distance * factor, 0.5), 100.0)

    def apply(self, scene: Scene) -> Scene:
        c = scene.camera
        eye = np.asarray(c.target) + self.distance * np.array(
            [math.cos(self.pitch) * math.sin(self.yaw), math.sin(self.pitch), math.cos(self.pitch) * math.cos(self.yaw)]
        )
        return replace(scene, camera=replace(c, eye=tuple(float(v) for v in eye), up=(0.0, 1.0, 0.0)))


def screenshot(ctx, size: tuple[int, int], path: Path) -> None:
    pixels = np.frombuffer(ctx.screen.read(viewport=(0, 0, *size), components=3), np.uint8)
    Image.fromarray(pixels.reshape(size[1], size[0], 3)[::-1]).save(path)
    print(f"wrote {path}")


def run(scene: Scene, size: tuple[int, int], frames: int | None, shot: Path | None) -> None:
    if not glfw.init():
        raise SystemExit("viewer: glfw cannot start (no display? try xvfb-run)")
    try:
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        glfw.window_hint(glfw.RESIZABLE, False)
        window = glfw.create_window(*size, "pygl_lighting", None, None)
        if not window:
            raise SystemExit("viewer: cannot open an OpenGL 3.3 core window")
        glfw.make_context_current(window)
        ctx = create_context("current")
        renderer = Renderer(ctx)
        orbit = Orbit(scene)
        state = {"scene": scene, "drag": None}

        def on_key(win, key, scancode, action, mods):
            if action not in (glfw.PRESS, glfw.REPEAT):
                return
            steps = {glfw.KEY_LEFT: (-0.05, 0), glfw.KEY_RIGHT: (0.05, 0), glfw.KEY_UP: (0, 0.05), glfw.KEY_DOWN: (0, -0.05)}
            if key in steps:
                orbit.turn(*steps[key])
            elif key in (glfw.KEY_EQUAL, glfw.KEY_KP_ADD):
                orbit.zoom(0.9)
            elif key in (glfw.KEY_MINUS, glfw.KEY_KP_SUBTRACT):
                orbit.zoom(1.1)
            elif key == glfw.KEY_P:
                s = state["scene"]
                state["scene"] = replace(s, specular_model="phong" if s.specular_model == "blinn-phong" else "blinn-phong")
                print(f"specular model: {state['scene'].specular_model}")
            elif key == glfw.KEY_G:
                s = state["scene"]
                state["scene"] = replace(s, shading="vertex" if s.shading == "fragment" else "fragment")
                print(f"shading: per {state['scene'].shading}")
            elif key == glfw.KEY_A:
                s = state["scene"]
                state["scene"] = replace(s, attenuation="unclamped" if s.attenuation == "clamped" else "clamped")
                print(f"attenuation: {state['scene'].attenuation}")
            elif key == glfw.KEY_S:
                screenshot(ctx, size, Path("screenshot.png"))
            elif key == glfw.KEY_ESCAPE:
                glfw.set_window_should_close(win, True)

        def on_cursor(win, x, y):
            if state["drag"] is not None:
                last_x, last_y = state["drag"]
                orbit.turn(-(x - last_x) * 0.01, (y - last_y) * 0.01)
                state["drag"] = (x, y)

        def on_button(win, button, action, mods):
            state["drag"] = glfw.get_cursor_pos(win) if action == glfw.PRESS else None

        glfw.set_key_callback(window, on_key)
        glfw.set_cursor_pos_callback(window, on_cursor)
        glfw.set_mouse_button_callback(window, on_button)
        glfw.set_scroll_callback(window, lambda win, dx, dy: orbit.zoom(0.9 if dy > 0 else 1.1))

        drawn = 0
        while not glfw.window_should_close(window):
            target = renderer.draw(orbit.apply(state["scene"]), size, "f1")
            ctx.copy_framebuffer(ctx.screen, target)
            drawn += 1
            if frames is not None and drawn >= frames:
                if shot is not None:
                    screenshot(ctx, size, shot)
                break
            glfw.swap_buffers(window)
            glfw.poll_events()
    finally:
        glfw.terminate()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene", nargs="?", help="scene file (default: the built-in scene)")
    parser.add_argument("--size", type=parse_size, default=(960, 540), metavar="WxH",
                        help="window size (default 960x540)")
    parser.add_argument("--frames", type=int, help="draw this many frames, then exit")
    parser.add_argument("--screenshot", type=Path, help="with --frames: save the last frame here")
    args = parser.parse_args(argv)
    try:
        scene = load_scene(args.scene)
    except PglError as exc:
        print(f"viewer: error: {exc}", file=sys.stderr)
        return 2
    run(scene, args.size, args.frames, args.screenshot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
