"""Culling with a proof: lights too weak to matter on an object, and objects outside the view."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from pygl_lighting.culling import LIGHT_EPSILON, bounding_sphere, light_bound, reaching_lights
from pygl_lighting.gl import Renderer
from pygl_lighting.model import Light, PrimitiveMesh, SceneObject, Transform
from pygl_lighting.oracle import reference_image
from pygl_lighting.plan import plan_render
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
