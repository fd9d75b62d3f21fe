"""Culling with a proof: lights too weak to matter on an object, objects outside the view, and
back faces only where they cannot change the image (closed primitives and mesh files proven closed
and wound outward, wholly beyond the near plane, with a transform that keeps the winding)."""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import trimesh

from pygl_lighting import plan as plan_module
from pygl_lighting.culling import (
    LIGHT_EPSILON,
    back_faces_hidden,
    bounding_sphere,
    cone_maxima,
    light_bound,
    reaching_lights,
)
from pygl_lighting.gl import Renderer
from pygl_lighting.model import (
    Camera,
    FileMesh,
    Light,
    PrimitiveMesh,
    Scene,
    SceneObject,
    Transform,
)
from pygl_lighting.oracle import reference_image
from pygl_lighting.plan import plan_render
from pygl_lighting.scene_file import load_scene
from pygl_lighting.transforms import model_matrix, view_matrix
from pygl_lighting.verify import check_scene

from .scenes import LAMP, SHINY, SUN, primitives_scene, sphere_scene

SIZE = (96, 72)


def _far_lamps(count: int, distance: float) -> tuple[Light, ...]:
    """Point lights on a circle around the origin, strongly attenuated."""
    angles = np.linspace(0.0, 2.0 * np.pi, count, endpoint=False)
    return tuple(Light("positional", (distance * float(np.cos(a)), 1.0, distance * float(np.sin(a))),
                       diffuse=(1.0, 0.9, 0.8, 1.0), specular=(1.0, 1.0, 1.0, 1.0), attenuation=(1.0, 0.0, 50.0))
                 for a in angles)


def test_the_bounding_sphere_holds_every_vertex():
    from pygl_lighting.geometry import build_mesh
    from pygl_lighting.transforms import model_matrix, transform_points

    for obj in primitives_scene().objects:
        centre, radius = bounding_sphere(obj)
        world = transform_points(model_matrix(obj.transform), build_mesh(obj.mesh).positions)
        assert np.linalg.norm(world - centre, axis=1).max() <= radius * (1 + 1e-12), obj.name


def test_the_bounding_radius_scales_by_the_model_matrix_spectral_norm():
    """M = T R S: the largest |scale|, mirrored or not, is what an SVD of M's 3x3 part gives."""
    for obj in primitives_scene().objects:
        for scale in ((0.5, -2.0, 0.7), (-1.5, 1.5, 1.5), (0.3, 0.2, -0.1)):
            mirrored = replace(obj, transform=replace(obj.transform, scale=scale))
            unscaled = replace(obj, transform=Transform())
            norm = np.linalg.norm(model_matrix(mirrored.transform)[:3, :3], 2)
            assert bounding_sphere(mirrored)[1] == pytest.approx(bounding_sphere(unscaled)[1] * norm, rel=1e-12)


@pytest.mark.parametrize("attenuation", ["clamped", "unclamped"])
def test_a_lights_contribution_never_exceeds_its_bound(renderer, attenuation):
    """The oracle's image with a light, less the image without it, stays within the bound on every
    covered pixel (the oracle evaluates every light; the bound is what culling trusts)."""
    spot = replace(LAMP, vector=(0.0, 2.5, 0.5), spot_direction=(0.0, -1.0, -0.1), spot_cutoff_deg=25.0,
                   spot_exponent=3.0)
    lights = (LAMP, spot, replace(LAMP, vector=(3.0, 0.5, -1.0), attenuation=(0.2, 0.5, 0.3)))
    scene = replace(primitives_scene(), lights=lights, attenuation=attenuation)
    ids = renderer.render(scene, SIZE, ids=True).ids
    full = reference_image(scene, ids)
    for i, light in enumerate(lights):
        without = reference_image(replace(scene, lights=lights[:i] + lights[i + 1:]), ids)
        contribution = np.abs(full - without)[..., :3]
        for index, obj in enumerate(scene.objects):
            pixels = ids[..., 0] == index + 1
            assert contribution[pixels].max(initial=0.0) <= light_bound(scene, obj, light) + 1e-12, (i, obj.name)


def test_weak_lights_are_skipped_and_check_still_passes(renderer):
    """Sixteen far, strongly attenuated lamps add less than 1e-7 in all: the plan skips them, the
    render still matches the oracle of every light."""
    scene = sphere_scene(lights=(SUN, LAMP) + _far_lamps(16, 3000.0))
    plan = plan_render(scene, SIZE)
    assert (plan.lit_pairs, plan.skipped_lights) == (18, 16)
    (item,) = plan.items
    assert item.variant.num_point == 1
    report = check_scene(renderer, scene, SIZE).report
    assert report.passed and report.covered_pixels > 1000, report.format()


def test_the_skipped_bounds_sum_to_at_most_epsilon():
    lamps = tuple(lamp for distance in np.geomspace(300.0, 5000.0, 8) for lamp in _far_lamps(2, float(distance)))
    scene = sphere_scene(lights=lamps)
    obj = scene.objects[0]
    bounds = sorted(light_bound(scene, obj, light) for light in scene.lights)
    assert bounds[0] < LIGHT_EPSILON < sum(bounds)  # some, not all, may be skipped
    kept = reaching_lights(scene, obj, scene.lights, LIGHT_EPSILON)
    skipped = [light_bound(scene, obj, light) for light in scene.lights if light not in kept]
    assert 0 < len(skipped) < len(bounds) and sum(skipped) <= LIGHT_EPSILON
    assert reaching_lights(scene, obj, scene.lights, 0.0) == scene.lights


def test_a_spotlight_facing_away_is_skipped():
    away = replace(LAMP, vector=(0.0, 3.0, 0.0), spot_direction=(0.0, 1.0, 0.0), spot_cutoff_deg=30.0)
    scene = sphere_scene(lights=(SUN, away))
    assert light_bound(scene, scene.objects[0], away) == 0.0
    assert plan_render(scene, SIZE).skipped_lights == 1
    assert plan_render(scene, SIZE, light_epsilon=0.0).skipped_lights == 0


_BLACK = {"ambient": (0.0, 0.0, 0.0, 1.0), "diffuse": (0.0, 0.0, 0.0, 1.0), "specular": (0.0, 0.0, 0.0, 1.0)}
# Lights where a bound's arithmetic meets 0/0, x/0 or 0 * inf on the unit sphere at the origin, with
# the defined bound of each: a light at the centre (distance 0), one on the surface with c0 = 0
# (f_att unbounded), the same light black (nothing, not 0 * inf), all-zero coefficients (the model
# takes them; a scene file does not) behind a cone that misses the sphere (nothing).
_DEGENERATE_LIGHTS = {
    "spotlight at the centre": (Light("positional", (0.0, 0.0, 0.0), spot_cutoff_deg=30.0, spot_exponent=2.0), 1.5),
    "on the surface, c0 = 0": (Light("positional", (1.0, 0.0, 0.0), attenuation=(0.0, 1.0, 0.0)), np.inf),
    "black, on the surface, c0 = 0": (Light("positional", (1.0, 0.0, 0.0), attenuation=(0.0, 1.0, 0.0), **_BLACK), 0.0),
    "no attenuation, cone missing": (Light("positional", (0.0, 0.0, 3.0), attenuation=(0.0, 0.0, 0.0),
                                           spot_direction=(0.0, 0.0, 1.0), spot_cutoff_deg=10.0), 0.0),
}


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
@pytest.mark.parametrize("name", sorted(_DEGENERATE_LIGHTS))
def test_degenerate_lights_get_their_defined_bound_without_a_numpy_warning(name, shading):
    """The bound of each degenerate light, and a plan with 12 of them (the light lists' bounds
    too), raise no RuntimeWarning: the answer is computed, not a NaN that happens to be masked."""
    light, bound = _DEGENERATE_LIGHTS[name]
    scene = sphere_scene(lights=(light,), attenuation="unclamped")
    scene = replace(scene, objects=tuple(replace(o, shading=shading) for o in scene.objects))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert light_bound(scene, scene.objects[0], light) == bound
        plan = plan_render(replace(scene, lights=(light,) * 12), SIZE)
        cones = cone_maxima((light,), np.eye(4), np.array([light.vector]), np.array([0.0]))
    kept = plan.lit_pairs - plan.skipped_lights
    assert kept == (0 if bound == 0.0 else 12) and (plan.items[0].light_list is None) == (kept == 0)
    assert cones.tolist() == [[1.0]]


def test_objects_outside_the_view_are_not_drawn_and_no_covered_pixel_is_lost(ctx):
    ball = PrimitiveMesh("sphere", (("rings", 12.0), ("segments", 24.0)))
    places = [(0.0, 0.0, 0.0), (0.0, 0.0, 8.0), (9.0, 0.0, 0.0), (-9.0, 0.0, 0.0), (0.0, 7.0, 0.0),
              (0.0, 0.0, -200.0), (1.3, 0.0, 0.0)]
    scene = sphere_scene(objects=tuple(SceneObject(f"ball{i}", ball, Transform(p, scale=(0.5, 0.5, 0.5)), SHINY)
                                       for i, p in enumerate(places)))
    plan = plan_render(scene, SIZE)
    assert set(plan.skipped_objects) == {"ball1", "ball2", "ball3", "ball4", "ball5"}
    culled = Renderer(ctx).render(scene, SIZE, ids=True).ids
    everything = Renderer(ctx, light_epsilon=0.0, cull_outside_view=False).render(scene, SIZE, ids=True).ids
    assert np.array_equal(culled, everything) and (culled[..., 0] == 7).any()


CAMERA = Camera(eye=(0.0, 0.0, 5.0), near=0.5)
SPHERE = PrimitiveMesh("sphere", (("radius", 1.0),))


def _hidden(mesh, transform=Transform(), camera=CAMERA) -> bool:
    obj = SceneObject("o", mesh, transform)
    return back_faces_hidden(obj, view_matrix(camera) @ model_matrix(obj.transform), camera.near)


def test_a_closed_primitive_in_front_of_the_eye_is_culled():
    assert _hidden(SPHERE)
    assert _hidden(PrimitiveMesh("torus"))
    assert _hidden(PrimitiveMesh("cube"), Transform(rotate_deg=(30.0, 20.0, 0.0), scale=(2.0, 0.5, 1.0)))


def test_an_open_primitive_is_not_culled():
    assert not _hidden(PrimitiveMesh("plane"))


def _ball() -> trimesh.Trimesh:
    return trimesh.creation.icosphere(subdivisions=3)


def _mesh_file(folder: Path, name: str, mesh: trimesh.Trimesh) -> FileMesh:
    path = folder / name
    mesh.export(path)
    return FileMesh(path)


@pytest.mark.parametrize("name", ["ball.ply", "ball.obj"])
def test_a_closed_mesh_file_in_front_of_the_eye_is_culled(tmp_path, name):
    assert _hidden(_mesh_file(tmp_path, name, _ball()))


def _open() -> trimesh.Trimesh:
    ball = _ball()
    return trimesh.Trimesh(ball.vertices, ball.faces[:-3], process=False)


def _one_face_flipped() -> trimesh.Trimesh:
    ball = _ball()
    faces = ball.faces.copy()
    faces[0] = faces[0][::-1]
    return trimesh.Trimesh(ball.vertices, faces, process=False)


def _inside_out() -> trimesh.Trimesh:
    ball = _ball()
    ball.invert()
    return ball


def _inside_out_piece_beside() -> trimesh.Trimesh:
    """An outward ball and a smaller inside-out one: the total signed volume is positive."""
    small = _inside_out().apply_scale(0.4).apply_translation((1.6, 0.0, 0.0))
    return trimesh.util.concatenate([_ball(), small])


def _dent_pushed_through() -> trimesh.Trimesh:
    """The ball's back cap pushed through its inside and out of its front: still closed, one piece
    wound consistently with a positive volume, but the cap shows the camera its back faces."""
    ball = _ball()
    vertices = ball.vertices.copy()
    vertices[vertices[:, 2] < -0.9, 2] += 2.6
    return trimesh.Trimesh(vertices, ball.faces, process=False)


SHOWS_BACK_FACES = {"open": _open, "one face flipped": _one_face_flipped, "inside out": _inside_out,
                    "an inside-out piece beside": _inside_out_piece_beside, "a dent pushed through": _dent_pushed_through}


@pytest.mark.parametrize("name", SHOWS_BACK_FACES)
def test_a_mesh_file_that_may_show_a_back_face_is_not_culled(tmp_path, name):
    mesh = SHOWS_BACK_FACES[name]()
    assert not _hidden(_mesh_file(tmp_path, "mesh.ply", mesh))


def test_the_pushed_through_dent_passes_trimeshs_own_checks():
    """What ``encloses_outward`` adds to is_watertight, is_winding_consistent and the signed volume."""
    for mesh in (_dent_pushed_through(), _inside_out_piece_beside()):
        assert mesh.is_watertight and mesh.is_winding_consistent and mesh.volume > 0.0


def test_a_closed_mesh_file_with_the_eye_inside_is_not_culled(tmp_path):
    ball = _mesh_file(tmp_path, "ball.ply", _ball())
    assert _hidden(ball, camera=Camera(eye=(0.0, 0.0, 1.6), near=0.5))
    assert not _hidden(ball, camera=Camera(eye=(0.0, 0.0, 0.5)))


def test_a_mirrored_object_is_not_culled():
    assert not _hidden(SPHERE, Transform(scale=(-1.0, 1.0, 1.0)))


@pytest.mark.parametrize("camera", [
    Camera(eye=(0.0, 0.0, 0.5)),  # the eye inside the sphere
    Camera(eye=(0.0, 0.0, 1.4), near=0.5),  # outside, but the near plane cuts the sphere open
], ids=["eye inside", "near plane cuts it"])
def test_a_mesh_the_eye_may_see_inside_is_not_culled(camera):
    assert not _hidden(SPHERE, camera=camera)


def test_the_default_scene_culls_its_sphere_and_torus_not_its_floor():
    scene = load_scene()
    view = view_matrix(scene.camera)
    culled = {o.name for o in scene.objects if back_faces_hidden(o, view @ model_matrix(o.transform), scene.camera.near)}
    assert culled == {"sphere", "torus"}


def _cut_sphere() -> Scene:
    """A sphere the near plane cuts open: its inside (back faces) shows through the cut."""
    return dataclasses.replace(load_scene(), camera=Camera(eye=(-1.1, 0.9, 1.2), target=(-1.1, 0.9, 0.0), near=0.5),
                               objects=tuple(o for o in load_scene().objects if o.name == "sphere"))


def _render(renderer, scene, monkeypatch, size=(160, 90), cull=None):
    """The frame as the renderer draws it, or with back-face culling forced on (True) or off (False)."""
    if cull is not None:
        monkeypatch.setattr(plan_module, "back_faces_hidden", lambda *args: cull)
    return renderer.render_plan(plan_module.plan_render(scene, size, "f1", ids=True))


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
@pytest.mark.parametrize("scene", [load_scene, _cut_sphere], ids=["default scene", "cut sphere"])
@pytest.mark.parametrize("size", [(160, 90), (160, 100)])
def test_culling_changes_no_pixel_but_a_depth_tie(renderer, monkeypatch, scene, shading, size):
    """The default scene culls its closed sphere and torus (not its open floor); the cut sphere is
    not culled. The same object covers each pixel as without culling, and the same triangle but
    where a back face won a depth tie against a nearly edge-on front face at a silhouette (one
    pixel of the default scene at 160x100): elsewhere the colours are the same."""
    scene = dataclasses.replace(scene(), shading=shading)
    frame = _render(renderer, scene, monkeypatch, size)
    drawn = _render(renderer, scene, monkeypatch, size, cull=False)
    assert np.array_equal(frame.ids[..., 0], drawn.ids[..., 0])
    tie = frame.ids[..., 1] != drawn.ids[..., 1]
    assert tie.sum() <= 2
    assert np.array_equal(frame.color[~tie], drawn.color[~tie])


def _file_sphere_scene(folder: Path, mesh: trimesh.Trimesh) -> Scene:
    """A user's scene: a mesh file, attenuated point lights of their own colours, two-sided lighting."""
    lamps = (replace(LAMP, diffuse=(0.9, 0.3, 0.2, 1.0), specular=(0.9, 0.5, 0.4, 1.0), attenuation=(1.0, 0.1, 0.05)),
             replace(LAMP, vector=(-2.0, 0.5, 1.5), diffuse=(0.2, 0.5, 0.9, 1.0), attenuation=(1.0, 0.2, 0.1)))
    ball = SceneObject("ball", _mesh_file(folder, "ball.ply", mesh), material=SHINY,
                       back_material=replace(SHINY, diffuse=(0.1, 0.9, 0.1, 1.0)))
    return sphere_scene(two_sided=True, lights=lamps, objects=(ball,))


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
def test_a_culled_mesh_file_is_lit_one_sided_and_changes_no_pixel_but_a_depth_tie(renderer, monkeypatch, tmp_path,
                                                                                   shading):
    scene = dataclasses.replace(_file_sphere_scene(tmp_path, _ball()), shading=shading)
    (item,) = plan_module.plan_render(scene, SIZE).items
    assert item.cull_back_faces and not item.variant.two_sided
    report = check_scene(renderer, scene, SIZE).report
    assert report.passed and report.covered_pixels > 1000, report.format()
    frame = _render(renderer, scene, monkeypatch)
    drawn = _render(renderer, scene, monkeypatch, cull=False)
    assert np.array_equal(frame.ids[..., 0], drawn.ids[..., 0])
    tie = frame.ids[..., 1] != drawn.ids[..., 1]
    assert tie.sum() <= 2
    assert np.array_equal(frame.color[~tie], drawn.color[~tie])


def test_culling_the_pushed_through_dent_would_change_it(renderer, monkeypatch, tmp_path):
    """The test of the dent can fail: culled, its cap's back faces, nearest the camera, vanish."""
    scene = _file_sphere_scene(tmp_path, _dent_pushed_through())
    culled = _render(renderer, scene, monkeypatch, cull=True)
    drawn = _render(renderer, scene, monkeypatch, cull=False)
    assert (culled.color != drawn.color).any(axis=-1).sum() > 100


def test_culling_the_cut_sphere_would_change_it(renderer, monkeypatch):
    """The test above can fail: culling a sphere the near plane cuts open hides its inside."""
    scene = _cut_sphere()
    culled = _render(renderer, scene, monkeypatch, cull=True)
    drawn = _render(renderer, scene, monkeypatch, cull=False)
    assert (culled.ids[..., 0] == 0).sum() > (drawn.ids[..., 0] == 0).sum() + 100
