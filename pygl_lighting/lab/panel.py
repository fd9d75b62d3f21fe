"""The lab's panel, in Dear ImGui (imgui-bundle): each widget maps to an edit of ``edits.py`` or a
toggle of ``state.py``; what the panel keeps itself are its own options (what to show, where to
save). The window calls ``Panel.draw`` once per frame, between ImGui's new_frame and render.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np
from imgui_bundle import imgui

from pygl_lighting.interface import defines
from pygl_lighting.model import Color, Light, Material, Scene, SceneObject, TextureMap
from pygl_lighting.plan import RenderPlan
from pygl_lighting.scene_file import PROFILES
from pygl_lighting.variant import source_kind
from pygl_lighting.verdict import LSB8

from . import edits
from .budget_view import BudgetView
from .edits import LIGHT_KINDS, EditRefused
from .heatmap import COOL_WARM
from .layout import PANEL_WIDTH, panel_width
from .oracle_job import Checked, HeatmapSource, OracleJob
from .state import TERMS, LabState, toggle_light, toggle_term, with_scene, without_light

Command = Literal["check", "reload", "save", "overwrite", "screenshot", "window_screenshot", "benchmark",
                  "choose_budget"]
_LABEL_WIDTH = 130  # kept free for the labels right of the widgets, at a UI scale of 1
_LEGEND_HEIGHT = 10
_ERROR_COLOUR = imgui.ImVec4(1.0, 0.45, 0.4, 1.0)
_DIM_COLOUR = imgui.ImVec4(0.65, 0.65, 0.65, 1.0)
_HDR = imgui.ColorEditFlags_.float | imgui.ColorEditFlags_.hdr
_UNIT = imgui.ColorEditFlags_.float
_LOG = imgui.SliderFlags_.logarithmic | imgui.SliderFlags_.always_clamp
_SWITCHES = (("local viewer (V)", "local_viewer"), ("two-sided (T)", "two_sided"),
             ("separate specular", "separate_specular"))


@dataclass(frozen=True)
class PanelInfo:
    """What the window tells the panel each frame."""

    scene_file: str
    load_error: str | None  # the last reload's error; the scene shown is the last good one
    status: str
    frame_ms: Sequence[float]  # recent frame times, oldest first
    plan: RenderPlan | None  # of the frame on screen
    job: OracleJob | None  # a check in progress
    checked: Checked | None  # the check of the frame on screen
    stale_check: bool  # a check exists, of an earlier frame
    benchmark: str | None  # the last benchmark's result
    budget: BudgetView | None  # the budget's choice for the frame on screen
    stale_budget: bool  # a choice exists, for an earlier frame


@dataclass
class PanelOutcome:
    """What a frame of the panel did: the new state, the commands clicked, an edit refused."""

    state: LabState
    commands: set[Command] = field(default_factory=set)
    refusal: str | None = None


class Panel:
    """The panel and its own options."""

    def __init__(self, save_path: str, scale: float = 1.0, budget: str = "1lsb") -> None:
        self.visible = True
        self.scale = scale  # the UI scale: fonts and sizes
        self.width = PANEL_WIDTH * scale  # docked at the right edge; the user drags its left edge
        self.budget = budget  # the budget the Choose button applies, as typed
        self.save_path = save_path
        self.save_toggled_view = False
        self.confirm_overwrite = False  # the window asks: the save path exists
        self.show_gizmos = True
        self.show_heatmap = True
        self.heatmap_source: HeatmapSource = "float32"
        self.heatmap_auto_scale = True
        self.heatmap_scale_lsb = 2.0
        self.heatmap_opacity = 1.0
        self.spin = False
        self._outcome: PanelOutcome  # of the frame being drawn

    @property
    def heatmap_full_scale(self) -> float | None:
        """The error shown at full brightness; None: the largest error."""
        return None if self.heatmap_auto_scale else self.heatmap_scale_lsb * LSB8

    def draw(self, state: LabState, info: PanelInfo) -> PanelOutcome:
        self._outcome = PanelOutcome(state)
        display = imgui.get_io().display_size
        self.width = panel_width(self.width, display.x, self.scale)
        # Docked: placed and sized every frame, the user's drag of the left edge read back below.
        imgui.set_next_window_pos((display.x - self.width, 0), imgui.Cond_.always)
        imgui.set_next_window_size((self.width, display.y), imgui.Cond_.always)
        imgui.set_next_window_bg_alpha(1.0)
        flags = imgui.WindowFlags_.no_saved_settings | imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_collapse
        imgui.begin("pygl_lighting lab", None, flags)
        self.width = imgui.get_window_width()
        imgui.push_item_width(-_LABEL_WIDTH * self.scale)
        self._header(info)
        self._check(info)
        self._budget(info)
        if imgui.collapsing_header("Scene file"):
            self._file()
        if imgui.collapsing_header("Light model", imgui.TreeNodeFlags_.default_open):
            self._light_model()
        if imgui.collapsing_header("Terms", imgui.TreeNodeFlags_.default_open):
            self._terms()
        if imgui.collapsing_header("Lights"):
            self._lights()
        if imgui.collapsing_header("Objects"):
            self._objects()
        if imgui.collapsing_header("Shader variants"):
            self._variants(info.plan)
        imgui.pop_item_width()
        imgui.end()
        return self._outcome

    # ---- helpers -------------------------------------------------------------------------

    @property
    def _state(self) -> LabState:
        return self._outcome.state

    @property
    def _scene(self) -> Scene:
        return self._outcome.state.scene

    def _edit(self, edit: Callable[..., Scene], *args: object, **changes: object) -> None:
        """The state with ``edit(scene, *args, **changes)`` applied; a refusal is reported instead."""
        try:
            self._outcome.state = with_scene(self._state, edit(self._scene, *args, **changes))
        except EditRefused as exc:
            self._outcome.refusal = str(exc)

    def _command(self, command: Command) -> None:
        self._outcome.commands.add(command)

    # ---- sections ------------------------------------------------------------------------

    def _header(self, info: PanelInfo) -> None:
        imgui.text_wrapped(f"scene: {info.scene_file}")
        if info.load_error:
            imgui.push_text_wrap_pos(0.0)
            imgui.text_colored(_ERROR_COLOUR, f"reload failed, showing the last good scene:\n{info.load_error}")
            imgui.pop_text_wrap_pos()
        if info.status:
            imgui.text_wrapped(info.status)
        times = np.asarray(info.frame_ms, np.float32)
        if times.size:
            latest = float(np.median(times[-10:]))
            imgui.text(f"frame {latest:.1f} ms, {1000.0 / latest:.0f} FPS (drawn on change only)")
            imgui.plot_lines("##frame", times, graph_size=(-1, 40 * self.scale), scale_min=0.0)
        if imgui.button("Benchmark (B)"):
            self._command("benchmark")
        imgui.same_line()
        _, self.spin = imgui.checkbox("spin (Space)", self.spin)
        imgui.same_line()
        _, self.show_gizmos = imgui.checkbox("gizmos", self.show_gizmos)
        if info.benchmark:
            imgui.text_wrapped(info.benchmark)

    def _check(self, info: PanelInfo) -> None:
        imgui.separator_text("Error against the oracle")
        if info.job is not None:
            imgui.progress_bar(info.job.progress, (-1, 0), f"oracle {100 * info.job.progress:.0f} %")
        elif imgui.button("Check this frame (C)"):
            self._command("check")
        if info.checked is None:
            imgui.text_colored(_DIM_COLOUR, "the check is of an earlier frame: press C again" if info.stale_check
                               else "C computes the float64 oracle of this frame")
            return
        report = info.checked.report
        imgui.text(f"max {report.max_abs_error / LSB8:.3g} LSB   p99.9 {report.p999_abs_error / LSB8:.3g} LSB")
        imgui.text(f"pixels > 1 LSB: {report.pixels_over_1lsb} of {report.covered_pixels}   "
                   f"RGBA8 max {report.rgba8_max_lsb} LSB")
        imgui.text_colored(imgui.ImVec4(0.5, 1.0, 0.5, 1.0) if report.passed else _ERROR_COLOUR,
                           "passed" if report.passed else "FAILED: see the report below")
        if imgui.tree_node("report"):
            for name, value in report.rows():
                imgui.text_wrapped(f"{name}: {value}")
            imgui.tree_pop()
        _, self.show_heatmap = imgui.checkbox("heatmap", self.show_heatmap)
        self._legend(self.heatmap_full_scale or info.checked.largest_error(self.heatmap_source))
        if imgui.radio_button("float32 render", self.heatmap_source == "float32"):
            self.heatmap_source = "float32"
        imgui.same_line()
        if imgui.radio_button("RGBA8 on screen", self.heatmap_source == "rgba8"):
            self.heatmap_source = "rgba8"
        _, self.heatmap_auto_scale = imgui.checkbox("full scale = largest error", self.heatmap_auto_scale)
        if not self.heatmap_auto_scale:
            _, self.heatmap_scale_lsb = imgui.slider_float("full scale (LSB)", self.heatmap_scale_lsb, 1e-4, 64.0,
                                                           "%.4g", _LOG)
        _, self.heatmap_opacity = imgui.slider_float("opacity", self.heatmap_opacity, 0.0, 1.0)

    def _legend(self, full_scale: float) -> None:
        """The heatmap's colour bar, from -full scale (darker than the oracle) to +full scale (brighter)."""
        draw = imgui.get_window_draw_list()
        left, top = imgui.get_cursor_screen_pos()
        width, height = imgui.get_content_region_avail().x, _LEGEND_HEIGHT * self.scale
        codes = np.round(COOL_WARM * 255).astype(int).tolist()
        colours = [imgui.IM_COL32(red, green, blue, 255) for red, green, blue in codes]
        step = width / (len(colours) - 1)
        for i in range(len(colours) - 1):
            a, b = colours[i], colours[i + 1]
            draw.add_rect_filled_multi_color((left + i * step, top), (left + (i + 1) * step, top + height), a, b, b, a)
        imgui.dummy((width, height))
        lsb = full_scale / LSB8
        imgui.text(f"-{lsb:.3g} LSB darker")
        imgui.same_line(width / 2 - imgui.calc_text_size("0").x / 2)
        imgui.text("0")
        label = f"brighter +{lsb:.3g} LSB"
        imgui.same_line(width - imgui.calc_text_size(label).x)
        imgui.text(label)

    def _budget(self, info: PanelInfo) -> None:
        imgui.separator_text("Error budget")
        _, self.budget = imgui.input_text("budget", self.budget)
        imgui.same_line()
        if imgui.button("Choose (U)"):
            self._command("choose_budget")
        if info.budget is None:
            imgui.push_style_color(imgui.Col_.text, _DIM_COLOUR)
            imgui.text_wrapped("the choice is of an earlier frame: press U again" if info.stale_budget
                               else "U picks each object's cheapest shading within the budget (exact, Nlsb or 1e-3)")
            imgui.pop_style_color()
            return
        imgui.text_wrapped(f"drawn as {info.budget.choice.budget} chose ({info.budget.source}):")
        for name, what in info.budget.object_lines():
            imgui.bullet_text(f"{name}: {what}")
        if imgui.tree_node("why"):
            for reason in info.budget.choice.reasons:
                imgui.text_wrapped(reason)
            imgui.tree_pop()

    def _file(self) -> None:
        changed, self.save_path = imgui.input_text("save to", self.save_path)
        if changed:
            self.confirm_overwrite = False  # the confirmation was for the file named before
        if self.confirm_overwrite:
            imgui.text_colored(_ERROR_COLOUR, "this file exists:")
            imgui.same_line()
            if imgui.button("overwrite"):
                self._command("overwrite")
            imgui.same_line()
            if imgui.button("cancel"):
                self.confirm_overwrite = False
        elif imgui.button("Save (Ctrl+S)"):
            self._command("save")
        imgui.same_line()
        if imgui.button("Reload (R)"):
            self._command("reload")
        _, self.save_toggled_view = imgui.checkbox("save the toggled view (terms and lights off)",
                                                   self.save_toggled_view)
        imgui.text("screenshot:")
        imgui.same_line()
        if imgui.button("scene (S)"):
            self._command("screenshot")
        imgui.same_line()
        if imgui.button("window (Shift+S)"):
            self._command("window_screenshot")

    def _light_model(self) -> None:
        scene = self._scene
        for label, model in (("Blinn-Phong", "blinn-phong"), ("Phong (P)", "phong")):
            if imgui.radio_button(label, scene.specular_model == model):
                self._edit(replace, specular_model=model)
            imgui.same_line()
        imgui.new_line()
        for label, form in (("clamped", "clamped"), ("unclamped (A)", "unclamped")):
            if imgui.radio_button(label, scene.attenuation == form):
                self._edit(edits.set_attenuation, form)
            imgui.same_line()
        imgui.text("attenuation")
        for label, where in (("per fragment", "fragment"), ("per vertex (G)", "vertex"), ("hybrid", "hybrid")):
            if imgui.radio_button(label, scene.shading == where):
                self._edit(edits.set_shading, where)
            imgui.same_line()
        imgui.new_line()
        for label, name in _SWITCHES:
            changed, _ = imgui.checkbox(label, getattr(scene, name))
            if changed:
                self._edit(edits.toggled, name)
        profiles = list(PROFILES)
        changed, index = imgui.combo("profile", profiles.index(scene.profile), [str(p) for p in profiles])
        if changed:
            self._edit(edits.set_profile, profiles[index])
        colour = _color_edit("global ambient", scene.global_ambient, _HDR)
        if colour is not None:
            self._edit(edits.set_global_ambient, colour)
        colour = _color_edit("background", scene.background, _UNIT)
        if colour is not None:
            self._edit(edits.set_background, colour)

    def _terms(self) -> None:
        for key, term in enumerate(TERMS, start=1):
            changed, _ = imgui.checkbox(f"{term} ({key})", term not in self._state.hidden_terms)
            if changed:
                self._outcome.state = toggle_term(self._state, term)
            if key % 2:
                imgui.same_line(self.width / 2)

    def _lights(self) -> None:
        scene = self._scene
        removed = None
        for i, light in enumerate(scene.lights):
            imgui.push_id(f"light{i}")
            # ### : the id stays when the type changes
            if imgui.tree_node(f"light {i}: {edits.light_kind(light)}###light"):
                changed, _ = imgui.checkbox("on", i not in self._state.lights_off)
                if changed:
                    self._outcome.state = toggle_light(self._state, i)
                imgui.same_line()
                if imgui.small_button("remove"):
                    removed = i
                self._light(i, light)
                imgui.tree_pop()
            imgui.pop_id()
        if removed is not None:
            self._outcome.state = without_light(self._state, removed, edits.remove_light(self._scene, removed))
        for kind in LIGHT_KINDS:
            if imgui.button(f"add {kind}"):
                self._edit(edits.add_light, kind)
            imgui.same_line()
        imgui.new_line()

    def _light(self, i: int, light: Light) -> None:
        """The widgets of light ``i``: its type, vector, colours, attenuation and cone."""
        kind = edits.light_kind(light)
        changed, k = imgui.combo("type", LIGHT_KINDS.index(kind), list(LIGHT_KINDS))
        if changed:
            self._edit(edits.set_light_kind, i, LIGHT_KINDS[k])
        label = "towards light" if light.type == "directional" else "position"
        vector = _vec3_edit(label, light.vector, 0.02)
        if vector is not None:
            self._edit(edits.edit_light, i, vector=vector)
        for term in ("ambient", "diffuse", "specular"):
            colour = _color_edit(term, getattr(light, term), _HDR)
            if colour is not None:
                self._edit(edits.edit_light, i, **{term: colour})
        if light.type == "positional":
            attenuation = _vec3_edit("c0 c1 c2", light.attenuation, 0.005, 0.0, 100.0)
            if attenuation is not None:
                self._edit(edits.edit_light, i, attenuation=attenuation)
        if light.is_spot:
            axis = _vec3_edit("spot direction", light.spot_direction, 0.02)
            if axis is not None:
                self._edit(edits.edit_light, i, spot_direction=axis)
            changed, cutoff = imgui.slider_float("cutoff (deg)", light.spot_cutoff_deg, 0.0, 90.0)
            if changed:
                self._edit(edits.edit_light, i, spot_cutoff_deg=_from_widget(cutoff))
            cap = PROFILES[self._scene.profile].max_exponent
            changed, e = imgui.slider_float("spot exponent", light.spot_exponent, 0.0, cap, "%.2f", _LOG)
            if changed:
                self._edit(edits.edit_light, i, spot_exponent=_from_widget(e))

    def _objects(self) -> None:
        scene = self._scene
        for i, obj in enumerate(scene.objects):
            imgui.push_id(f"object{i}")
            if imgui.radio_button("##selected", self._state.selected == i):
                self._outcome.state = replace(self._state, selected=i)
            imgui.same_line()
            if imgui.tree_node(f"{obj.name}"):
                models = ["the scene's", "blinn-phong", "phong"]
                current = 0 if obj.specular_model is None else models.index(obj.specular_model)
                changed, m = imgui.combo("specular model", current, models)
                if changed:
                    self._edit(edits.set_object_specular_model, i, None if m == 0 else models[m])
                self._material(i, obj, "front")
                if scene.two_sided:
                    imgui.separator_text("back faces")
                    self._material(i, obj, "back")
                imgui.push_style_color(imgui.Col_.text, _DIM_COLOUR)
                for line in _sources(obj):
                    imgui.text_wrapped(line)
                imgui.pop_style_color()
                imgui.tree_pop()
            imgui.pop_id()
        imgui.text_colored(_DIM_COLOUR, "O selects the next object; [ and ] change its shininess")

    def _material(self, index: int, obj: SceneObject, side: edits.Side) -> None:
        material: Material = obj.material if side == "front" else obj.back_material or obj.material
        imgui.push_id(side)
        for term in ("emission", "ambient", "diffuse", "specular"):
            label = term if obj.sources.of(term) == "object" else f"{term} factor"  # x its source (listed below)
            colour = _color_edit(label, getattr(material, term), _UNIT if term == "diffuse" else _HDR,
                                 alpha=term == "diffuse")
            if colour is not None:
                self._edit(edits.edit_material, index, side, **{term: colour})
        cap = PROFILES[self._scene.profile].max_exponent
        label = "shininess" if obj.sources.shininess == "object" else "shininess factor"
        changed, n = imgui.slider_float(label, material.shininess, 0.0, cap, "%.2f", _LOG)
        if changed:
            self._edit(edits.edit_material, index, side, shininess=_from_widget(n))
        imgui.pop_id()

    def _variants(self, plan: RenderPlan | None) -> None:
        if plan is None:
            return
        imgui.text_wrapped(f"culling {plan.culling_summary()}")
        for item in plan.items:
            if imgui.tree_node(f"{item.name}##variant{item.object_index}"):
                for name, value in defines(item.variant).items():
                    imgui.text(f"{name} {value}")
                imgui.tree_pop()


def _from_widget(value: float) -> float:
    """A widget's float32 value as the shortest decimal that gives it (0.8, not 0.800000011920929)."""
    return float(str(np.float32(value)))


def _color_edit(label: str, color: Color, flags: int, alpha: bool = False) -> Color | None:
    """The colour picker's new value, or None when unchanged; RGB pickers keep the alpha."""
    if alpha:
        changed, value = imgui.color_edit4(label, list(color), flags)
    else:
        changed, value = imgui.color_edit3(label, list(color[:3]), flags)
        value = [*value, color[3]]
    return tuple(_from_widget(v) for v in value) if changed else None  # type: ignore[return-value]


def _vec3_edit(label: str, v: tuple[float, float, float], speed: float, low: float = 0.0,
               high: float = 0.0) -> tuple[float, float, float] | None:
    changed, value = imgui.drag_float3(label, list(v), speed, low, high)
    return tuple(_from_widget(c) for c in value) if changed else None  # type: ignore[return-value]


def _sources(obj: SceneObject) -> list[str]:
    """Where each term of ``obj`` comes from, when not its constant alone, and its texture."""
    lines = []
    for term in ("emission", "ambient", "diffuse", "specular", "shininess"):
        source = obj.sources.of(term)
        if source == "vertex":
            lines.append(f"{term} x the vertex {'gloss' if term == 'shininess' else 'colour'}")
        elif source_kind(source) == "texture":
            lines.append(f"{term} x {_describe_map(source)}")  # type: ignore[arg-type]
    if obj.texture is not None:
        lines.append(f"modulated by {_describe_map(obj.texture)}")
    return lines


def _describe_map(texture: TextureMap) -> str:
    return f"{texture.path.name} ({texture.filter}, wrap {'/'.join(texture.wrap)})"
