"""The lab's window: glfw (OpenGL 3.3 core) with the renderer, the panel, the gizmos and the error
overlay. It maps input events to the edits of ``edits.py`` and ``state.py`` and draws a frame only
when something changed (an event, a reload, a check in progress, the spin or a benchmark): an idle
lab waits in ``glfw.wait_events_timeout``, waking twice a second to look at the scene file.
"""

from __future__ import annotations

import time
from collections import deque
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import glfw
import moderngl
import numpy as np
from imgui_bundle import imgui
from imgui_bundle.python_backends.glfw_backend import GlfwRenderer
from PIL import Image

from pygl_lighting.errors import PglError
from pygl_lighting.gl import Renderer, create_context
from pygl_lighting.model import Camera, ErrorBudget, Scene
from pygl_lighting.scene_file import load_scene
from pygl_lighting.scene_writer import write_scene
from pygl_lighting.tradeoff.budget import budget_scene, choose_for

from . import edits
from .budget_view import BudgetView
from .edits import EditRefused
from .gizmos import Handle, Point2, drag_changes, gizmos, pick
from .layout import SceneArea, panel_width, scene_area
from .oracle_job import Checked, OracleJob
from .panel import Command, Panel, PanelInfo
from .scene_watch import FileWatch
from .state import TERMS, LabState, reloaded, saved_scene, select_next_object, shown_scene, toggle_term, with_scene

WATCH_PERIOD_S = 0.5  # how often an idle lab looks at the scene file
PROGRESS_PERIOD_S = 0.1  # how often the progress bar is redrawn while the oracle runs
SETTLE_FRAMES = 3  # frames drawn after an event: ImGui spreads a click over frames, hovering takes one
BENCHMARK_FRAMES = 100
SPIN_RAD_PER_S = 0.6
ORBIT_RAD_PER_PX = 0.01
ORBIT_KEY_RAD = 0.05
ZOOM_STEP = 0.9
Window = Any  # glfw's window handle, a ctypes pointer
_TERM_KEYS = {glfw.KEY_1: 0, glfw.KEY_2: 1, glfw.KEY_3: 2, glfw.KEY_4: 3}
_SWITCH_KEYS = {glfw.KEY_P: "specular_model", glfw.KEY_G: "shading", glfw.KEY_A: "attenuation",
                glfw.KEY_V: "local_viewer", glfw.KEY_T: "two_sided"}
_ORBIT_KEYS = {glfw.KEY_LEFT: (-ORBIT_KEY_RAD, 0.0), glfw.KEY_RIGHT: (ORBIT_KEY_RAD, 0.0),
               glfw.KEY_UP: (0.0, ORBIT_KEY_RAD), glfw.KEY_DOWN: (0.0, -ORBIT_KEY_RAD)}
_CURSORS: dict[int, int] = {imgui.MouseCursor_.text_input: glfw.IBEAM_CURSOR,
                            imgui.MouseCursor_.resize_ew: glfw.HRESIZE_CURSOR,
                            imgui.MouseCursor_.resize_ns: glfw.VRESIZE_CURSOR,
                            imgui.MouseCursor_.hand: glfw.HAND_CURSOR}
_ZOOM_KEYS = {glfw.KEY_EQUAL: ZOOM_STEP, glfw.KEY_KP_ADD: ZOOM_STEP,
              glfw.KEY_MINUS: 1 / ZOOM_STEP, glfw.KEY_KP_SUBTRACT: 1 / ZOOM_STEP}


@dataclass(frozen=True)
class _Orbiting:
    last: Point2


@dataclass(frozen=True)
class _Dragging:
    handle: Handle
    press: Point2
    scene: Scene  # as it was when the button went down: the drag is computed from there


@contextmanager
def glfw_window(size: tuple[int, int], title: str) -> Iterator[Window]:
    """A resizable glfw window with an OpenGL 3.3 core context, made current, and glfw ended
    afterwards; PglError without a display or such a context."""
    if not glfw.init():
        raise PglError("glfw cannot start: no display? (run under xvfb-run, or set DISPLAY)")
    try:
        glfw.window_hint(glfw.CONTEXT_VERSION_MAJOR, 3)
        glfw.window_hint(glfw.CONTEXT_VERSION_MINOR, 3)
        glfw.window_hint(glfw.OPENGL_PROFILE, glfw.OPENGL_CORE_PROFILE)
        glfw.window_hint(glfw.OPENGL_FORWARD_COMPAT, True)
        window = glfw.create_window(*size, title, None, None)
        if not window:
            raise PglError("cannot open an OpenGL 3.3 core window")
        glfw.make_context_current(window)
        yield window
    finally:
        glfw.terminate()


class Lab:
    """The lab on ``window`` (made current): ``state`` read from ``scene_path``; Save writes to
    ``save_path`` (asking before it replaces a file); screenshots go to ``shots``. ``continuous``
    draws every frame, as a plain render loop does (for comparing idle costs)."""

    def __init__(self, window: Window, state: LabState, scene_path: Path, save_path: Path, shots: Path,
                 continuous: bool = False, ui_scale: float | None = None) -> None:
        self.window = window
        self.ctx = create_context("current")
        self.renderer = Renderer(self.ctx)
        imgui.create_context()
        imgui.get_io().set_ini_filename(None)  # no imgui.ini left behind in the working folder
        self.imgui = GlfwRenderer(window, attach_callbacks=False)
        # ImGui resizes a window from its edges (the docked panel's left one) only with cursors to show.
        imgui.get_io().backend_flags |= imgui.BackendFlags_.has_mouse_cursors
        self.cursors: dict[int, Any] = {}
        scale = ui_scale if ui_scale is not None else glfw.get_window_content_scale(window)[0]
        imgui.get_style().scale_all_sizes(scale)
        imgui.get_style().font_scale_dpi = scale
        self.state = state
        self.scene_path = scene_path
        self.file_scene = state.scene  # the last good scene read from the file
        self.watch = FileWatch(scene_path)
        self.shots = shots
        self.continuous = continuous
        self.panel = Panel(str(save_path), scale, str(state.scene.budget or "1lsb"))
        self.budget: BudgetView | None = None
        self.reported_width: float | None = None  # the panel's width when it was last said
        self.load_error: str | None = None
        self.status = ""
        self.frame_ms: deque[float] = deque(maxlen=120)
        self.job: OracleJob | None = None
        self.checked: tuple[tuple[Scene, tuple[int, int]], Checked] | None = None
        self.heat: tuple[tuple[object, ...], moderngl.Texture] | None = None
        self.drag: _Orbiting | _Dragging | None = None
        # Where the last motion event put the mouse: on X, glfw.get_cursor_pos asks the server
        # where the pointer is now, which is not where it was when a queued press happened.
        self.cursor: Point2 = (0.0, 0.0)
        self.benchmark_left = 0
        self.benchmark_ms: list[float] = []
        self.benchmark: str | None = None
        self.window_shot: Path | None = None
        self.pending = SETTLE_FRAMES
        self.last_frame = time.perf_counter()
        self._connect()

    # ---- the loop --------------------------------------------------------------------------

    def run(self, frames: int | None = None, screenshot: Path | None = None) -> None:
        """Until the window closes, or ``frames`` frames were drawn (then the window is saved to
        ``screenshot``, if given)."""
        drawn = 0
        while not glfw.window_should_close(self.window):
            self._poll()
            busy = self.continuous or self.panel.spin or self.benchmark_left > 0 or frames is not None
            drew = False
            if busy or self.pending or self.job is not None:
                if frames is not None and drawn + 1 == frames and screenshot is not None:
                    self.window_shot = screenshot
                drew = self._frame()
                drawn += drew
                if drew and drawn == 1:
                    _say(f"lab: ready{_x11_window(self.window)}")
                if frames is not None and drawn >= frames:
                    break
            if drew and (busy or self.pending):
                glfw.poll_events()
            else:  # idle, or minimised: nothing to draw until an event comes
                glfw.wait_events_timeout(PROGRESS_PERIOD_S if self.job is not None else WATCH_PERIOD_S)

    def _poll(self) -> None:
        """The scene file and the oracle's thread."""
        if self.watch.changed():
            self.reload()
        if self.job is not None and self.job.done:
            job, self.job = self.job, None
            if job.result is not None:
                height, width = job.result.color.shape[:2]
                self.checked = ((job.scene, (width, height)), job.result)
                report = job.result.report
                self.say(f"check: max {report.max_abs_error:.3e}, p99.9 {report.p999_abs_error:.3e}, "
                         f"{report.pixels_over_1lsb} pixels > 1 LSB, {'passed' if report.passed else 'FAILED'}")
            else:
                self.say(f"check failed: {job.error}")

    def _frame(self) -> bool:
        """Draw one frame; False when the window has no area (minimised)."""
        self.pending = max(self.pending - 1, 0)
        width, height = glfw.get_framebuffer_size(self.window)
        framebuffer = (int(width), int(height))
        area = self._area()
        if 0 in area.pixels:
            return False
        start = time.perf_counter()
        self._animate(start)
        shown = self._drawn_scene()
        self.imgui.process_inputs()
        imgui.new_frame()
        self.ctx.screen.use()
        self.ctx.clear(*imgui.get_style().color_(imgui.Col_.window_bg))  # under the panel, while it is dragged
        target = self.renderer.draw(shown, area.pixels, "f1")
        self.ctx.copy_framebuffer(self.ctx.screen, target)  # to the left edge, the target's size
        self._overlay(shown, area)
        if self.panel.show_gizmos:
            self._draw_gizmos(area)
        if self.panel.visible:
            width_before = self.panel.width
            outcome = self.panel.draw(self.state, self._panel_info(shown, area))
            if outcome.state != self.state or self.panel.width != width_before:
                self.state = outcome.state
                self.touch()
            self._report_panel_width()
            if outcome.refusal:
                self.say(outcome.refusal)
            for command in sorted(outcome.commands):
                self._command(command)
        imgui.render()
        self._set_cursor()
        self.ctx.screen.use()
        self.imgui.render(imgui.get_draw_data())
        if self.window_shot is not None:
            self._save_window(self.window_shot, framebuffer)
        glfw.swap_buffers(self.window)
        elapsed = (time.perf_counter() - start) * 1000.0
        self.frame_ms.append(elapsed)
        if self.benchmark_left > 0:
            self._benchmark_frame(elapsed)
        return True

    def _animate(self, now: float) -> None:
        step, self.last_frame = min(now - self.last_frame, 0.1), now
        if self.panel.spin:
            self._set_camera(edits.orbit(self.state.scene.camera, SPIN_RAD_PER_S * step, 0.0))

    def _benchmark_frame(self, elapsed: float) -> None:
        self.benchmark_ms.append(elapsed)
        self.benchmark_left -= 1
        if self.benchmark_left == 0:
            median = float(np.median(self.benchmark_ms))
            self.benchmark = (f"benchmark: {len(self.benchmark_ms)} frames, median {median:.2f} ms "
                              f"({1000.0 / median:.1f} FPS)")
            self.say(self.benchmark)

    # ---- what the frame shows -------------------------------------------------------------

    def _area(self) -> SceneArea:
        """The window's part left of the docked panel (all of it while the panel is hidden)."""
        window = glfw.get_window_size(self.window)
        panel = panel_width(self.panel.width, window[0], self.panel.scale) if self.panel.visible else 0.0
        return scene_area(window, glfw.get_framebuffer_size(self.window), panel)

    def _current_budget(self) -> BudgetView | None:
        """The budget's choice, if it was made for the scene and size on screen now."""
        budget, shown = self.budget, shown_scene(self.state)
        return budget if budget is not None and (budget.scene, budget.size) == (shown, self._area().pixels) else None

    def _drawn_scene(self) -> Scene:
        """The scene shown, as the budget chose to draw it where its choice is of this frame."""
        budget = self._current_budget()
        return shown_scene(self.state) if budget is None else budget.drawn

    def _current_check(self, shown: Scene, size: tuple[int, int]) -> Checked | None:
        if self.checked is None or self.checked[0] != (shown, size):
            return None
        return self.checked[1]

    def _overlay(self, shown: Scene, area: SceneArea) -> None:
        """The signed error heatmap of the check of this very frame, if there is one."""
        size = area.pixels
        checked = self._current_check(shown, size)
        if checked is None or not self.panel.show_heatmap:
            return
        key = (checked, self.panel.heatmap_source, self.panel.heatmap_full_scale)
        if self.heat is None or self.heat[0] != key:
            if self.heat is not None:
                self.heat[1].release()
            pixels = checked.heatmap(self.panel.heatmap_source, self.panel.heatmap_full_scale)
            texture = self.ctx.texture(size, 4, np.ascontiguousarray(pixels).tobytes())
            texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self.heat = (key, texture)
        alpha = round(255 * self.panel.heatmap_opacity)
        imgui.get_background_draw_list().add_image(imgui.ImTextureRef(self.heat[1].glo), (0, 0), area.window,
                                                   col=imgui.IM_COL32(255, 255, 255, alpha))

    def _draw_gizmos(self, area: SceneArea) -> None:
        draw = imgui.get_background_draw_list()
        draw.push_clip_rect((0, 0), area.window)
        selected = self.drag.handle.light if isinstance(self.drag, _Dragging) else None
        for gizmo in gizmos(self.state.scene, area.window):
            light = self.state.scene.lights[gizmo.light]
            on = gizmo.light not in self.state.lights_off
            rgb = np.clip(light.diffuse[:3], 0.0, 1.0) if on else (0.4, 0.4, 0.4)
            red, green, blue = (int(round(255 * c)) for c in rgb)  # noqa: RUF046 (NumPy 1.x rounds to float64)
            fill = imgui.IM_COL32(red, green, blue, 255)
            chosen = gizmo.light == selected
            outline = imgui.IM_COL32(255, 220, 0, 255) if chosen else imgui.IM_COL32(255, 255, 255, 220)
            for a, b in gizmo.segments:
                draw.add_line(a, b, outline, 1.5)
            for handle in gizmo.handles:
                radius = 7.0 if handle.part != "spot" else 5.0
                draw.add_circle_filled(handle.at, radius, fill)
                draw.add_circle(handle.at, radius, outline, 0, 1.5)
                draw.add_text((handle.at[0] + 9, handle.at[1] - 7), outline, str(gizmo.light))
        draw.pop_clip_rect()

    def _report_panel_width(self) -> None:
        """Say the panel's width once a drag of its edge has ended (the window's size moves it too)."""
        if self.panel.width != self.reported_width and not imgui.is_mouse_down(imgui.MouseButton_.left):
            if self.reported_width is not None:
                self.say(f"panel: {self.panel.width:.0f} wide, the scene {_size(self._area().pixels)} pixels")
            self.reported_width = self.panel.width

    def _set_cursor(self) -> None:
        """The mouse cursor ImGui asks for (a resize arrow on the panel's edge, a text bar in a field)."""
        shape = _CURSORS.get(int(imgui.get_mouse_cursor()), glfw.ARROW_CURSOR)
        if shape not in self.cursors:
            self.cursors[shape] = glfw.create_standard_cursor(shape)
        glfw.set_cursor(self.window, self.cursors[shape])

    def _panel_info(self, shown: Scene, area: SceneArea) -> PanelInfo:
        checked = self._current_check(shown, area.pixels)
        budget = self._current_budget()
        return PanelInfo(scene_file=_shown_path(self.scene_path), load_error=self.load_error, status=self.status,
                         frame_ms=tuple(self.frame_ms), plan=self.renderer.last_plan, job=self.job, checked=checked,
                         stale_check=self.checked is not None and checked is None, benchmark=self.benchmark,
                         budget=budget, stale_budget=self.budget is not None and budget is None)

    # ---- commands ---------------------------------------------------------------------------

    def _command(self, command: Command) -> None:
        actions = {"check": self.check, "reload": self.reload, "save": self.save,
                   "overwrite": lambda: self.save(overwrite=True), "screenshot": self.screenshot,
                   "window_screenshot": self.request_window_screenshot, "benchmark": self.start_benchmark,
                   "choose_budget": self.choose_budget}
        actions[command]()
        self.touch()

    def say(self, message: str) -> None:
        """Show ``message`` in the panel, and print it."""
        self.status = message
        _say(message)

    def touch(self) -> None:
        """Something changed: draw the next frames."""
        self.pending = SETTLE_FRAMES

    def check(self) -> None:
        """Start the oracle on the frame on screen (its float32 render, coverage and RGBA8 image
        are rendered here, on the GL thread)."""
        shown, size = self._drawn_scene(), self._area().pixels
        if self.job is not None:
            self.say("check: the oracle is still computing the last one")
            return
        if 0 in size:
            return
        frame = self.renderer.render(shown, size, "f4", ids=True)
        frame8 = self.renderer.render(shown, size, "f1")
        assert frame.ids is not None
        self.job = OracleJob(shown, frame.color, frame.ids, frame8.color, glfw.post_empty_event)
        self.say("check: the oracle is computing this frame")

    def choose_budget(self) -> None:
        """The budget typed in the panel's choice for the frame on screen (measured, or from the
        cache), printed; the frame is drawn as it chose until the scene or the size changes."""
        try:
            budget = ErrorBudget.parse(self.panel.budget)
        except ValueError as exc:
            self.say(f"budget: {exc}")
            return
        shown, size = shown_scene(self.state), self._area().pixels
        choice, source = choose_for(self.renderer, shown, size, budget)
        self.budget = BudgetView(shown, size, choice, source, budget_scene(shown, choice))
        for line in self.budget.summary():
            _say(line)
        self.status = self.budget.summary()[0]

    def reload(self) -> None:
        """Read the scene file again; on an error, keep the last good scene and show the error."""
        try:
            loaded = load_scene(self.scene_path)
        except PglError as exc:
            self.load_error = str(exc)
            _say(f"lab: error: {exc}")
        else:
            self.state = reloaded(self.state, loaded, self.file_scene)
            self.file_scene = loaded
            self.load_error = None
            self.say(f"reloaded {self.scene_path}")
        self.touch()

    def save(self, overwrite: bool = False) -> None:
        path = Path(self.panel.save_path).expanduser()
        scene = saved_scene(self.state, self.panel.save_toggled_view)
        try:
            write_scene(scene, path, overwrite=overwrite)
        except FileExistsError:
            self.panel.visible = self.panel.confirm_overwrite = True
            self.say(f"{path} exists: overwrite it? (panel: Scene file)")
            return
        except (PglError, OSError) as exc:
            self.say(f"cannot save: {exc}")
            return
        self.panel.confirm_overwrite = False
        if path.resolve() == self.scene_path.resolve():
            self.watch.accept()
            self.file_scene = load_scene(path)
        self.say(f"saved {path}")

    def screenshot(self) -> None:
        """The scene as rendered (RGBA8, without the panel, gizmos or overlay), to the next free
        lab-NNNN.png."""
        frame = self.renderer.render(self._drawn_scene(), self._area().pixels, "f1")
        path = _next_free(self.shots, "lab")
        Image.fromarray(np.ascontiguousarray(frame.color)).save(path)
        self.say(f"wrote {path}")

    def request_window_screenshot(self) -> None:
        """The window as it is shown (panel, gizmos and overlay included), after the next frame."""
        self.window_shot = _next_free(self.shots, "lab-window")

    def start_benchmark(self) -> None:
        self.benchmark_left, self.benchmark_ms = BENCHMARK_FRAMES, []
        self.say(f"benchmark: drawing {BENCHMARK_FRAMES} frames")

    def _save_window(self, path: Path, size: tuple[int, int]) -> None:
        """The window's back buffer to ``path``, through an offscreen copy: moderngl's
        ctx.screen.read sets glReadBuffer on the default framebuffer, GL_INVALID_OPERATION in a
        core context."""
        texture = self.ctx.texture(size, 4)
        copy = self.ctx.framebuffer([texture])
        self.ctx.copy_framebuffer(copy, self.ctx.screen)
        pixels = np.frombuffer(copy.read(components=3), np.uint8).reshape(size[1], size[0], 3)[::-1]
        copy.release()
        texture.release()
        self.ctx.screen.use()
        Image.fromarray(pixels).save(path)
        self.say(f"wrote {path}")
        self.window_shot = None

    # ---- input ----------------------------------------------------------------------------

    def _connect(self) -> None:
        """Every glfw callback goes to ImGui first, then (unless ImGui wants it) to the lab."""
        glfw.set_key_callback(self.window, self._on_key)
        glfw.set_char_callback(self.window, self._on_char)
        glfw.set_mouse_button_callback(self.window, self._on_button)
        glfw.set_cursor_pos_callback(self.window, self._on_cursor)
        glfw.set_scroll_callback(self.window, self._on_scroll)
        glfw.set_window_size_callback(self.window, self._on_resize)
        glfw.set_framebuffer_size_callback(self.window, lambda *_: self.touch())
        glfw.set_window_refresh_callback(self.window, lambda *_: self.touch())
        glfw.set_window_focus_callback(self.window, lambda *_: self.touch())

    def _on_char(self, window: Window, char: int) -> None:
        self.imgui.char_callback(window, char)
        self.touch()

    def _on_resize(self, window: Window, width: int, height: int) -> None:
        self.imgui.resize_callback(window, width, height)
        self.touch()

    def _on_key(self, window: Window, key: int, scancode: int, action: int, mods: int) -> None:
        self.imgui.keyboard_callback(window, key, scancode, action, mods)
        self.touch()
        if action == glfw.RELEASE or imgui.get_io().want_capture_keyboard:
            return
        try:
            self._key(key, mods)
        except EditRefused as exc:
            self.say(str(exc))

    def _key(self, key: int, mods: int) -> None:
        scene = self.state.scene
        if key in _ORBIT_KEYS:
            self._set_camera(edits.orbit(scene.camera, *_ORBIT_KEYS[key]))
            self.say(f"camera: eye {_vector(self.state.scene.camera.eye)}")
        elif key in _ZOOM_KEYS:
            self._set_camera(edits.zoom(scene.camera, _ZOOM_KEYS[key]))
            camera = self.state.scene.camera
            self.say(f"camera: {np.linalg.norm(np.subtract(camera.eye, camera.target)):.4g} from the target")
        elif key in _SWITCH_KEYS:
            self.state = with_scene(self.state, edits.toggled(scene, _SWITCH_KEYS[key]))  # type: ignore[arg-type]
            new = self.state.scene
            self.say(f"{_SWITCH_KEYS[key].replace('_', ' ')}: {getattr(new, _SWITCH_KEYS[key])}")
        elif key in _TERM_KEYS:
            term = TERMS[_TERM_KEYS[key]]
            self.state = toggle_term(self.state, term)
            self.say(f"{term}: {'off' if term in self.state.hidden_terms else 'on'}")
        elif key in (glfw.KEY_LEFT_BRACKET, glfw.KEY_RIGHT_BRACKET):
            index = self.state.selected
            self.state = with_scene(self.state, edits.step_shininess(scene, index, key == glfw.KEY_RIGHT_BRACKET))
            self.say(f"{scene.objects[index].name}: shininess {self.state.scene.objects[index].material.shininess:g}")
        elif key == glfw.KEY_O:
            self.state = select_next_object(self.state)
            self.say(f"selected {self.state.scene.objects[self.state.selected].name}")
        elif key == glfw.KEY_S:
            {glfw.MOD_CONTROL: self.save, glfw.MOD_SHIFT: self.request_window_screenshot}.get(
                mods & (glfw.MOD_CONTROL | glfw.MOD_SHIFT), self.screenshot)()
        elif key == glfw.KEY_C:
            self.check()
        elif key == glfw.KEY_R:
            self.reload()
        elif key == glfw.KEY_U:
            self.choose_budget()
        elif key == glfw.KEY_H:
            self.panel.visible = not self.panel.visible
            shown = "shown" if self.panel.visible else "hidden"
            self.say(f"panel: {shown}, the scene {_size(self._area().pixels)} pixels")
        elif key == glfw.KEY_SPACE:
            self.panel.spin = not self.panel.spin
            self.say(f"spin: {'on' if self.panel.spin else 'off'}")
        elif key == glfw.KEY_B:
            self.start_benchmark()
        elif key == glfw.KEY_ESCAPE:
            self.say("quit")
            glfw.set_window_should_close(self.window, True)

    def _on_button(self, window: Window, button: int, action: int, mods: int) -> None:
        self.imgui.mouse_button_callback(window, button, action, mods)
        self.touch()
        if button != glfw.MOUSE_BUTTON_LEFT:
            return
        if action != glfw.PRESS:
            self.drag = None
            return
        if imgui.get_io().want_capture_mouse:
            return
        cursor = self.cursor
        shown = gizmos(self.state.scene, self._area().window) if self.panel.show_gizmos else []
        handle = pick(shown, cursor) if shown else None
        self.drag = _Orbiting(cursor) if handle is None else _Dragging(handle, cursor, self.state.scene)

    def _on_cursor(self, window: Window, x: float, y: float) -> None:
        # Where the event says, not the backend's glfw.get_cursor_pos (see self.cursor).
        imgui.get_io().add_mouse_pos_event(x, y)
        self.cursor = (x, y)
        self.touch()
        if isinstance(self.drag, _Orbiting):
            last = self.drag.last
            self._set_camera(edits.orbit(self.state.scene.camera, -(x - last[0]) * ORBIT_RAD_PER_PX,
                                         (y - last[1]) * ORBIT_RAD_PER_PX))
            self.drag = _Orbiting((x, y))
        elif isinstance(self.drag, _Dragging):
            d = self.drag
            changes = drag_changes(d.scene, self._area().window, d.handle, d.press, (x, y))
            self.state = with_scene(self.state, edits.edit_light(self.state.scene, d.handle.light, **changes))

    def _on_scroll(self, window: Window, dx: float, dy: float) -> None:
        self.imgui.scroll_callback(window, dx, dy)
        self.touch()
        if dy and not imgui.get_io().want_capture_mouse:
            self._set_camera(edits.zoom(self.state.scene.camera, ZOOM_STEP if dy > 0 else 1 / ZOOM_STEP))

    def _set_camera(self, camera: Camera) -> None:
        self.state = with_scene(self.state, replace(self.state.scene, camera=camera))


def _size(size: tuple[int, int]) -> str:
    return f"{size[0]}x{size[1]}"


def _vector(v: tuple[float, ...]) -> str:
    return "(" + ", ".join(f"{c:.4g}" for c in v) + ")"


def _next_free(folder: Path, stem: str) -> Path:
    """``folder/stem-NNNN.png`` with the first number not taken."""
    number = 1
    while (folder / f"{stem}-{number:04d}.png").exists():
        number += 1
    return folder / f"{stem}-{number:04d}.png"


def _x11_window(window: Window) -> str:
    """", X window ID" on X11 (what xdotool drives the window by), else nothing."""
    return f", X window {glfw.get_x11_window(window)}" if glfw.get_platform() == glfw.PLATFORM_X11 else ""


def _say(message: str) -> None:
    print(message, flush=True)


def _shown_path(path: Path) -> str:
    """``path`` relative to the working directory where it lies under it (shorter in the panel)."""
    try:
        return str(path.resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)
