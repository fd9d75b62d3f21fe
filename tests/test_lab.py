"""The lab's logic without a window (demos/lighting_lab): toggles, edits, the orbit, gizmo drags,
reloads, the file watch and the background check. Headless GL only where an image is compared."""

from __future__ import annotations

import math
import os
import threading
from dataclasses import replace

import numpy as np
import pytest

from pygl_lighting.lab import edits
from pygl_lighting.lab.budget_view import BudgetView
from pygl_lighting.lab.edits import EditRefused
from pygl_lighting.lab.gizmos import PICK_RADIUS_PX, drag_changes, gizmos, pick
from pygl_lighting.lab.heatmap import COOL_WARM, diverging
from pygl_lighting.lab.layout import MIN_PANEL_WIDTH, MIN_SCENE_WIDTH, SceneArea, panel_width, scene_area
from pygl_lighting.lab.oracle_job import Checked, OracleJob
from pygl_lighting.lab.scene_watch import FileWatch
from pygl_lighting.lab.state import (
    LabState,
    reloaded,
    saved_scene,
    shown_scene,
    toggle_light,
    toggle_term,
    with_scene,
    without_light,
)
from pygl_lighting.model import MAX_LIGHTS, ErrorBudget, Light
from pygl_lighting.oracle import reference_image
from pygl_lighting.scene_file import load_scene
from pygl_lighting.scene_writer import write_scene
from pygl_lighting.tradeoff.budget import Choice, ObjectChoice
from pygl_lighting.transforms import view_matrix
from pygl_lighting.variant import variant_for
from pygl_lighting.verdict import to_rgba8
from pygl_lighting.verify import check_scene

from .scenes import LAMP, SUN, sphere_scene, with_material

SIZE = (64, 48)
SPOT = Light("positional", (0.5, 2.0, 1.0), diffuse=(0.9, 0.9, 0.7, 1.0), spot_direction=(-0.2, -1.0, -0.4),
             spot_cutoff_deg=25.0, spot_exponent=4.0)


# ---- per-term and per-light toggles ------------------------------------------------------------

@pytest.mark.parametrize("term", ["emission", "ambient", "diffuse", "specular"])
def test_a_hidden_term_renders_as_the_scene_without_that_material_term(renderer, term):
    """Hiding a term gives the oracle's image of the scene whose materials lack that term (the
    lecture's figures), drops it from the variant, and leaves the user's values as they were."""
    scene = sphere_scene()
    state = toggle_term(LabState(scene), term)
    shown = shown_scene(state)
    black = (0.0, 0.0, 0.0, scene.objects[0].material.diffuse[3])  # the diffuse alpha is the result's
    without = with_material(replace(scene, global_ambient=(0, 0, 0, 1)) if term == "ambient" else scene, **{term: black})
    ids = renderer.render(scene, SIZE, ids=True).ids
    assert np.array_equal(reference_image(shown, ids), reference_image(without, ids))
    assert not np.array_equal(reference_image(shown, ids), reference_image(scene, ids))
    assert not variant_for(shown, shown.objects[0]).uses(term)
    assert state.scene == scene and saved_scene(state, toggled_view=False) == scene
    assert saved_scene(state, toggled_view=True) == shown
    assert shown_scene(toggle_term(state, term)) == scene


def test_a_light_switched_off_is_left_out_and_removing_a_light_moves_the_later_toggles():
    scene = sphere_scene(lights=(SUN, LAMP, SPOT))
    state = toggle_light(LabState(scene), 2)
    assert shown_scene(state).lights == (SUN, LAMP)
    state = without_light(state, 0, edits.remove_light(scene, 0))
    assert state.scene.lights == (LAMP, SPOT) and state.lights_off == {1}
    assert shown_scene(state).lights == (LAMP,)
    assert with_scene(state, replace(scene, lights=(SUN,))).lights_off == frozenset()


# ---- edits stay within the scene file's rules -----------------------------------------------------

def test_light_edits_are_clamped_to_the_formats_rules():
    scene = sphere_scene(lights=(SUN, LAMP, SPOT))
    lamp = edits.edit_light(scene, 1, diffuse=(-1.0, 2.0, 0.5, 1.0), attenuation=(0.0, 0.0, 0.0)).lights[1]
    assert lamp.diffuse == (0.0, 2.0, 0.5, 1.0)  # light colours may exceed 1
    assert lamp.attenuation == LAMP.attenuation  # all zero is not an attenuation: the old one stays
    assert edits.edit_light(scene, 1, attenuation=(1.0, 1e-9, 0.5)).lights[1].attenuation == (1.0, 0.0, 0.5)
    spot = edits.edit_light(scene, 2, spot_cutoff_deg=120.0, spot_exponent=1e9).lights[2]
    assert spot.spot_cutoff_deg == 90.0 and spot.spot_exponent == 10_000.0
    assert edits.edit_light(scene, 1, spot_cutoff_deg=20.0).lights[1] == LAMP  # a point light stays one
    assert edits.edit_light(scene, 0, vector=(0.0, 0.0, 0.0)).lights[0] == SUN  # no direction towards nowhere


def test_material_edits_are_clamped_and_the_back_material_starts_as_the_front():
    scene = sphere_scene()
    front = scene.objects[0].material
    edited = edits.edit_material(scene, 0, "front", diffuse=(1.5, 0.5, -0.1, 0.5), shininess=-3.0).objects[0]
    assert edited.material.diffuse == (1.0, 0.5, 0.0, 0.5) and edited.material.shininess == 0.0
    back = edits.edit_material(scene, 0, "back", shininess=7.0).objects[0]
    assert back.material == front and back.back_material == replace(front, shininess=7.0)


def test_the_gl21_profile_caps_exponents_and_takes_only_unclamped_attenuation():
    scene = edits.edit_material(sphere_scene(lights=(SUN, replace(SPOT, spot_exponent=500.0))), 0, "front",
                                shininess=300.0)
    gl21 = edits.set_profile(scene, "gl21")
    assert gl21.attenuation == "unclamped" and gl21.lights[1].spot_exponent == 128.0
    assert gl21.objects[0].material.shininess == 128.0
    with pytest.raises(EditRefused, match="gl21 profile uses OpenGL's unclamped attenuation"):
        edits.toggled(gl21, "attenuation")
    assert edits.edit_material(gl21, 0, "front", shininess=200.0).objects[0].material.shininess == 128.0
    assert edits.set_profile(gl21, "lecture").attenuation == "unclamped"  # nothing else changes


def test_hybrid_shading_is_lectures_only():
    scene = edits.set_shading(sphere_scene(), "hybrid")
    scene = replace(scene, objects=(replace(scene.objects[0], shading="hybrid"),))
    assert scene.shading == "hybrid"
    gl21 = edits.set_profile(scene, "gl21")  # OpenGL 2.1 has no hybrid: per vertex, its default
    assert gl21.shading == "vertex" and gl21.objects[0].shading == "vertex"
    with pytest.raises(EditRefused, match="gl21 profile has no hybrid shading"):
        edits.set_shading(gl21, "hybrid")


def test_lights_are_added_up_to_the_limit():
    scene = sphere_scene(lights=())
    for kind in ["directional", "point", "spot"] * 3:
        if len(scene.lights) == MAX_LIGHTS:
            with pytest.raises(EditRefused, match=f"at most {MAX_LIGHTS} lights"):
                edits.add_light(scene, kind)
        else:
            scene = edits.add_light(scene, kind)
            assert edits.light_kind(scene.lights[-1]) == kind
    assert len(scene.lights) == MAX_LIGHTS


def test_changing_a_lights_kind_keeps_its_colours_and_resets_what_the_kind_lacks():
    scene = sphere_scene(lights=(LAMP,))
    spot = edits.set_light_kind(scene, 0, "spot").lights[0]
    assert spot.is_spot and spot.vector == LAMP.vector and spot.diffuse == LAMP.diffuse
    assert np.allclose(spot.spot_direction, np.negative(LAMP.vector))  # aimed at the origin
    assert edits.set_light_kind(replace(scene, lights=(spot,)), 0, "point").lights[0] == LAMP
    directional = edits.set_light_kind(scene, 0, "directional").lights[0]
    assert directional == replace(LAMP, type="directional", attenuation=(1.0, 0.0, 0.0))


def test_shininess_steps():
    scene = edits.edit_material(sphere_scene(), 0, "front", shininess=0.0)
    values = []
    for up in (True, True, True, False, False, False, False):
        scene = edits.step_shininess(scene, 0, up)
        values.append(scene.objects[0].material.shininess)
    assert values == [1.0, 1.25, 1.5625, 1.25, 1.0, 0.0, 0.0]


def test_every_edit_can_be_saved_and_read_back(tmp_path):
    scene = load_scene()
    for edit in (lambda s: edits.add_light(s, "spot"), lambda s: edits.set_light_kind(s, 1, "spot"),
                 lambda s: edits.edit_light(s, 2, spot_cutoff_deg=12.5, spot_exponent=3.0, ambient=(0.1, 0, 0, 1)),
                 lambda s: edits.set_light_kind(s, 0, "point"), lambda s: edits.set_light_kind(s, 0, "directional"),
                 lambda s: edits.edit_material(s, 1, "back", diffuse=(0.1, 0.2, 0.3, 0.4)),
                 lambda s: edits.toggled(s, "two_sided"), lambda s: edits.set_object_specular_model(s, 2, "phong"),
                 lambda s: replace(s, camera=edits.zoom(edits.orbit(s.camera, 0.7, -0.3), 0.5)),
                 lambda s: edits.set_background(s, (2.0, 0.5, 0.5, 1.0)), lambda s: edits.set_profile(s, "gl21")):
        scene = edit(scene)
        path = write_scene(scene, tmp_path / "scene.json", overwrite=True)
        assert load_scene(path) == scene


# ---- the camera --------------------------------------------------------------------------------

def test_orbiting_keeps_the_distance_and_the_up_vector_and_stays_off_the_up_axis():
    camera = load_scene().camera
    distance = math.dist(camera.eye, camera.target)
    turned = edits.orbit(camera, 0.4, 0.2)
    assert turned.up == camera.up and math.isclose(math.dist(turned.eye, turned.target), distance)
    around = camera
    for _ in range(8):
        around = edits.orbit(around, math.pi / 4, 0.0)
    assert np.allclose(around.eye, camera.eye)
    top = edits.orbit(camera, 0.0, 10.0)
    offset = np.subtract(top.eye, top.target)
    assert math.isclose(math.acos(offset[1] / np.linalg.norm(offset)), 0.05)
    assert math.isclose(math.dist(edits.zoom(camera, 1e-9).eye, camera.target), 0.05)


def test_a_reload_keeps_the_users_camera_unless_the_file_moved_it():
    file_scene = load_scene()
    state = with_scene(LabState(file_scene), replace(file_scene, camera=edits.orbit(file_scene.camera, 1.0, 0.0)))
    edited_file = with_material(file_scene, shininess=3.0)
    kept = reloaded(state, edited_file, file_scene)
    assert kept.scene == replace(edited_file, camera=state.scene.camera)
    moved = replace(edited_file, camera=replace(file_scene.camera, fov_y_deg=30.0))
    assert reloaded(state, moved, file_scene).scene == moved


# ---- gizmos ------------------------------------------------------------------------------------

def _handle(scene, part):
    return next(h for g in gizmos(scene, SIZE) for h in g.handles if h.part == part)


def test_dragging_a_positional_light_follows_the_mouse_at_its_depth():
    scene = sphere_scene(lights=(SUN, LAMP))
    handle = _handle(scene, "position")
    press = (handle.at[0] + 3.0, handle.at[1] - 2.0)  # grabbed a little off the centre
    assert pick(gizmos(scene, SIZE), press) == handle
    assert pick(gizmos(scene, SIZE), (handle.at[0] + PICK_RADIUS_PX + 1, handle.at[1])) is None
    moved = edits.edit_light(scene, 1, **drag_changes(scene, SIZE, handle, press, (press[0] + 10, press[1] + 5)))
    after = _handle(moved, "position")
    assert np.allclose(after.at, (handle.at[0] + 10, handle.at[1] + 5), atol=1e-6)
    view = view_matrix(scene.camera)
    depth = [(view @ np.append(light.vector, 1.0))[2] for light in (LAMP, moved.lights[1])]
    assert math.isclose(*depth)


@pytest.mark.parametrize("part", ["direction", "spot"])
def test_dragging_a_direction_handle_aims_the_direction_at_the_mouse_and_keeps_its_length(part):
    """The handle stays at its distance from its centre (the camera's target; the spot's
    position), on the line from the centre through the mouse."""
    centre = Light("positional", (0.0, 0.0, 0.0))  # at the camera's target: its handle projects it
    scene = sphere_scene(lights=(SUN, SPOT, centre if part == "direction" else SPOT))
    handle = _handle(scene, part)
    cursor = (handle.at[0] - 6, handle.at[1] + 4)
    moved = edits.edit_light(scene, handle.light, **drag_changes(scene, SIZE, handle, handle.at, cursor))
    field = "vector" if part == "direction" else "spot_direction"
    old, new = getattr(scene.lights[handle.light], field), getattr(moved.lights[handle.light], field)
    assert math.isclose(np.linalg.norm(old), np.linalg.norm(new)) and not np.allclose(old, new)
    at = np.array(_handle(moved, part).at)
    pivot = np.array(next(h.at for h in gizmos(scene, SIZE)[2].handles if h.part == "position"))
    towards_mouse, towards_handle = np.subtract(cursor, pivot), at - pivot
    cross = towards_mouse[0] * towards_handle[1] - towards_mouse[1] * towards_handle[0]
    assert abs(cross) < 1e-6 * np.linalg.norm(towards_mouse) ** 2
    assert math.dist(at, cursor) < math.dist(handle.at, cursor)


# ---- the scene file's watch, and the check in the background -----------------------------------------

def test_the_file_watch_sees_each_change_once(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text("a")
    watch = FileWatch(path)
    assert not watch.changed()
    os.utime(path, ns=(1, 1))
    assert watch.changed() and not watch.changed()
    replacement = tmp_path / "new.json"
    replacement.write_text("b")
    os.replace(replacement, path)
    assert watch.changed()
    path.unlink()
    assert watch.changed()
    path.write_text("c")
    watch.accept()
    assert not watch.changed()


def test_the_background_check_reports_what_check_scene_reports(renderer):
    scene = sphere_scene(lights=(SUN, LAMP, SPOT))
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    frame8 = renderer.render(scene, SIZE, "f1")
    woken = threading.Event()
    job = OracleJob(scene, frame.color, frame.ids, frame8.color, woken.set)
    assert job.wait(60) and woken.is_set() and job.error is None
    assert job.progress == 1.0
    assert job.result.report == check_scene(renderer, scene, SIZE).report
    heat = job.result.heatmap("float32", None)
    background = frame.ids[..., 0] == 0
    assert heat.shape == (*SIZE[::-1], 4) and (heat[background, 3] == 0).all()
    assert (heat[~background, 3] == 255).all()


# ---- the docked panel and the error overlay --------------------------------------------------------

def test_the_docked_panel_leaves_the_scene_the_rest_of_the_window():
    assert scene_area((640, 200), (640, 200), 360.0) == SceneArea((280, 200), (280, 200))
    assert scene_area((640, 200), (1280, 400), 360.0) == SceneArea((280, 200), (560, 400))  # HiDPI
    assert scene_area((640, 200), (640, 200), 0.0) == SceneArea((640, 200), (640, 200))  # hidden
    assert panel_width(600.0, 640.0, 1.0) == 640.0 - MIN_SCENE_WIDTH  # the scene keeps a strip
    assert panel_width(100.0, 640.0, 2.0) == 2 * MIN_PANEL_WIDTH
    assert panel_width(300.0, 200.0, 1.0) == 200.0 - MIN_SCENE_WIDTH  # a narrow window narrows the panel
    assert panel_width(300.0, 20.0, 1.0) == 0.0


def test_the_error_overlay_reads_on_a_coloured_surface():
    """On a saturated red surface, no error is neutral grey, an error brighter than the oracle red
    and one darker blue, once the overlay is laid over the frame as the window does."""
    red = np.broadcast_to(np.array([0.9, 0.05, 0.05, 1.0]), (1, 3, 4)).copy()
    color = red.copy()
    color[0, 1, 0] += 1e-3
    color[0, 2, 0] -= 1e-3
    color8 = to_rgba8(red)
    checked = Checked(None, color.astype(np.float32), color8, red, np.ones((1, 3), bool))  # type: ignore[arg-type]
    heat = checked.heatmap("float32", 1e-3).astype(float)
    alpha = heat[..., 3:] / 255.0
    equal, brighter, darker = (heat[..., :3] * alpha + color8[..., :3] * (1.0 - alpha))[0]
    assert np.ptp(equal) < 1.0
    assert brighter[0] > brighter[2] + 60 and darker[2] > darker[0] + 60
    assert (heat[..., 3] == 255).all()
    assert (diverging(np.array([-1.0, 0.0, 1.0])) == COOL_WARM[[0, 4, -1]]).all()


def test_the_budgets_choice_is_said_per_object():
    scene = sphere_scene()
    scene = replace(scene, objects=(*scene.objects, replace(scene.objects[0], name="twin")))
    split = ObjectChoice((("vertex", np.arange(3, dtype=np.int32)), ("fragment", np.arange(3, 5, dtype=np.int32))))
    choice = Choice(ErrorBudget("lsb", 1.0), (ObjectChoice((("hybrid", np.arange(5, dtype=np.int32)),)), split),
                    ("sphere: why one", "twin: why two"))
    view = BudgetView(scene, (64, 48), choice, "measured now", scene)
    assert view.object_lines() == [("sphere", "hybrid"), ("twin", "per triangle: per vertex 3, per fragment 2")]
    assert view.summary() == ["budget: 1lsb at 64x48 (measured now)", "budget: sphere: hybrid",
                              "budget: twin: per triangle: per vertex 3, per fragment 2",
                              "budget: why: sphere: why one", "budget: why: twin: why two"]
