"""Properties of the equation and the pipeline (hypothesis): any lighting space, any rigid motion."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pygl_lighting.model import Camera, Light, Material, PrimitiveMesh, Scene, SceneObject, Transform
from pygl_lighting.oracle import float32_reach, reference_image
from pygl_lighting.verify import check_scene

SIZE = (48, 40)
# The number of examples comes from the hypothesis profile (tests/conftest.py): 20 by default,
# more with --hypothesis-profile=thorough.
PROPERTY_SETTINGS = settings(deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])

unit = st.floats(0.0, 1.0)
color = st.tuples(unit, unit, unit, st.just(1.0))
direction = st.tuples(*[st.floats(-1.0, 1.0)] * 3).filter(lambda v: math.hypot(*v) > 0.1)


@st.composite
def lights(draw) -> Light:
    kind = draw(st.sampled_from(["directional", "positional"]))
    vector = draw(direction)
    if kind == "positional":
        r = draw(st.floats(1.5, 4.0)) / math.hypot(*vector)
        vector = tuple(r * c for c in vector)
    spot = {}
    if kind == "positional" and draw(st.booleans()):
        axis = tuple(-c for c in vector)  # roughly towards the scene, give or take
        spot = {"spot_direction": tuple(a + b for a, b in zip(axis, draw(direction))),
                "spot_cutoff_deg": draw(st.sampled_from([90.0]) | st.floats(5.0, 90.0)),
                "spot_exponent": draw(st.floats(0.0, 64.0))}
    return Light(kind, vector, ambient=draw(color), diffuse=draw(color), specular=draw(color),
                 attenuation=draw(st.tuples(st.floats(0.05, 1.0), st.floats(0.0, 0.5), st.floats(0.0, 0.3))),
                 **spot)


@st.composite
def scenes(draw) -> Scene:
    material = Material(emission=draw(color), ambient=draw(color), diffuse=draw(color), specular=draw(color),
                        shininess=draw(st.floats(0.0, 200.0)))
    back = Material(ambient=draw(color), diffuse=draw(color), specular=draw(color), shininess=draw(st.floats(0.0, 50.0)))
    azimuth, elevation = draw(st.floats(0.0, 2 * math.pi)), draw(st.floats(-1.2, 1.2))
    distance = draw(st.floats(3.0, 5.0))
    eye = (distance * math.cos(elevation) * math.sin(azimuth), distance * math.sin(elevation),
           distance * math.cos(elevation) * math.cos(azimuth))
    return Scene(
        camera=Camera(eye=eye, target=(0.0, 0.0, 0.0), fov_y_deg=45.0, near=0.5, far=20.0),
        lights=tuple(draw(st.lists(lights(), min_size=1, max_size=3))),
        objects=(
            SceneObject("torus", PrimitiveMesh("torus", (("segments", 24.0), ("sides", 12.0))),
                        Transform((0.0, 0.0, 0.0), (0.0, draw(st.floats(0.0, 360.0)), 0.0), (1.0, 1.0, 1.0)), material),
            SceneObject("ball", PrimitiveMesh("sphere", (("rings", 12.0), ("segments", 24.0))),
                        Transform((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.5, 0.5, 0.5)), material),
            SceneObject("sheet", PrimitiveMesh("plane", (("divisions", 3.0), ("size", 3.0))),
                        Transform((0.0, -0.8, 0.0), (draw(st.floats(0.0, 360.0)), 0.0, 0.0), (1.0, 1.0, 1.0)),
                        material, back),
        ),
        global_ambient=draw(color),
        specular_model=draw(st.sampled_from(["phong", "blinn-phong"])),
        attenuation=draw(st.sampled_from(["clamped", "unclamped"])),
        shading=draw(st.sampled_from(["fragment", "vertex"])),
        local_viewer=draw(st.booleans()),
        two_sided=draw(st.booleans()),
    )


def _rounding_tolerance(scene: Scene) -> float:
    """How far two float64 evaluations of ``scene`` in different spaces may differ: 1e-9, or where
    a shininess n < 1 makes x^n steep at x = 0, what a rounding of x there (1e-15) becomes."""
    exponents = [m.shininess for o in scene.objects for m in (o.material, o.back_material) if m is not None]
    return max([1e-9] + [1e-15 ** n for n in exponents if 0.0 < n < 1.0])


@PROPERTY_SETTINGS
@given(scene=scenes())
def test_lighting_in_world_space_equals_eye_space(renderer, scene):
    """The lecture: both operands of every dot product may be in any space, as long as it is the same."""
    ids = renderer.render(scene, SIZE, "f4", ids=True).ids
    eye = reference_image(scene, ids, space="eye")
    world = reference_image(scene, ids, space="world")
    # Where N.L rounds to 0 in one space and not in the other, the specular gate may differ: the
    # world image takes one of the sides the eye image's switches have within reach.
    sides = float32_reach(scene, ids, ids[..., 0] > 0, eye, (world,))
    assert (np.abs(sides.expected[0] - world) <= _rounding_tolerance(scene)).all()


def _rotate_y(v: tuple[float, float, float], degrees: float) -> tuple[float, float, float]:
    a = math.radians(degrees)
    return (v[0] * math.cos(a) + v[2] * math.sin(a), v[1], -v[0] * math.sin(a) + v[2] * math.cos(a))


def _moved(scene: Scene, degrees: float, shift: tuple[float, float, float]) -> Scene:
    """The whole scene (objects, lights, camera) under one rigid motion: rotate about Y, then shift.
    (Objects turn only about X, then Y, so that the motion composes with their own rotation.)"""
    point = lambda p: tuple(a + b for a, b in zip(_rotate_y(p, degrees), shift))
    camera = replace(scene.camera, eye=point(scene.camera.eye), target=point(scene.camera.target),
                     up=_rotate_y(scene.camera.up, degrees))
    lights = tuple(replace(l, vector=_rotate_y(l.vector, degrees) if l.type == "directional" else point(l.vector),
                           spot_direction=_rotate_y(l.spot_direction, degrees))
                   for l in scene.lights)
    objects = tuple(
        replace(o, transform=replace(o.transform, translate=point(o.transform.translate),
                                     rotate_deg=(o.transform.rotate_deg[0], o.transform.rotate_deg[1] + degrees, 0.0)))
        for o in scene.objects
    )
    return replace(scene, camera=camera, lights=lights, objects=objects)


@PROPERTY_SETTINGS
@given(scene=scenes(), degrees=st.floats(-180.0, 180.0),
       shift=st.tuples(*[st.floats(-3.0, 3.0)] * 3))
def test_rigid_motion_of_the_whole_scene_leaves_the_image_unchanged(renderer, scene, degrees, shift):
    moved = _moved(scene, degrees, shift)
    before, after = check_scene(renderer, scene, SIZE), check_scene(renderer, moved, SIZE)
    assert before.report.passed and after.report.passed, after.report.format()
    # Rasterisation may flip a few edge pixels to the neighbouring triangle, never many.
    same = (before.frame.ids == after.frame.ids).all(axis=-1)
    assert same.mean() > 0.97
    # The oracle sees the same scene in eye space: its images agree wherever coverage does (up to
    # the specular gate, where N.L rounds to 0 in one and not in the other).
    ids = before.frame.ids
    sides = float32_reach(scene, ids, ids[..., 0] > 0, before.reference, (after.reference,))
    assert (np.abs(sides.expected[0] - after.reference) <= _rounding_tolerance(scene))[same].all()
    # So the two GPU images agree within what each may differ from its oracle (both passed above);
    # away from the edges (where a highlight or cone may switch), that is within 2 x 2e-5.
    calm = same & ~sides.near_switch
    allowed = 2 * 2e-5 + np.maximum(before.report.max_abs_error, after.report.max_abs_error)
    assert (np.abs(before.frame.color - after.frame.color)[calm] <= allowed).all()


@PROPERTY_SETTINGS
@given(scene=scenes())
def test_random_scenes_match_the_oracle(renderer, scene):
    report = check_scene(renderer, scene, SIZE).report
    assert report.passed, report.format()
