"""The render plan: what a render binds and draws, decided without OpenGL."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from pygl_lighting.interface import LIGHT_DTYPE, SAMPLERS, interface_of
from pygl_lighting.model import MaterialSources, SceneObject, TextureMap, Transform
from pygl_lighting.plan import pack_lights, plan_render
from pygl_lighting.transforms import view_matrix
from pygl_lighting.variant import active_lights

from .scenes import LAMP, SHINY, SUN, primitives_scene, sphere_scene


def test_the_plan_needs_no_opengl():
    code = ("import sys; import pygl_lighting.plan as p; from pygl_lighting.scene_file import load_scene; "
            "p.plan_render(load_scene(), (64, 48), ids=True); "
            "assert not [m for m in sys.modules if m.startswith(('moderngl', 'pygl_lighting.gl'))], sys.modules")
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)


def test_each_item_holds_exactly_its_variants_interface():
    scene = primitives_scene()
    plan = plan_render(scene, (64, 48), ids=True)
    assert sorted(item.object_index for item in plan.items) == list(range(len(scene.objects)))
    for item in plan.items:
        declared = interface_of(item.variant)
        samplers = {s.name for s in SAMPLERS}
        assert {name for name, _ in item.uniforms} == declared.uniforms
        assert {a.name for a in item.attributes} == declared.attributes
        assert dict(item.uniforms)["u_object_id"] == item.object_index + 1
        assert not samplers & declared.uniforms and item.maps == ()
        lights = active_lights(scene, scene.objects[item.object_index])
        assert len(item.lights) == len(lights) * LIGHT_DTYPE.itemsize == item.variant.num_lights * LIGHT_DTYPE.itemsize


def test_items_are_ordered_nearest_first():
    near = SceneObject("near", sphere_scene().objects[0].mesh, Transform((0.0, 0.0, 2.0)), SHINY)
    far = SceneObject("far", near.mesh, Transform((0.0, 0.0, -4.0)), SHINY)
    plan = plan_render(sphere_scene(objects=(far, near)), (32, 32))
    assert [item.name for item in plan.items] == ["near", "far"]


def test_maps_get_their_samplers_units():
    a, b = TextureMap(Path("a.png")), TextureMap(Path("b.png"), wrap=("mirror", "border"))  # planned, never read
    obj = replace(sphere_scene().objects[0], sources=MaterialSources(emission=a, specular=b, shininess=a), texture=b)
    plan = plan_render(sphere_scene(objects=(obj,)), (32, 32))
    (item,) = plan.items
    units = {s.map: s.unit for s in SAMPLERS}
    assert item.maps == ((units["emission"], a), (units["specular"], b), (units["shininess"], a),
                         (units["modulate"], b))
    uniforms = dict(item.uniforms)
    assert [uniforms[f"u_{term}_map"] for term in ("emission", "specular", "shininess", "modulate")] == \
        [units[t] for t in ("emission", "specular", "shininess", "modulate")]
    assert "u_diffuse_map" not in uniforms


def test_light_bytes_are_in_eye_space_in_the_shaders_order():
    spot = replace(LAMP, spot_cutoff_deg=30.0)
    scene = sphere_scene(lights=(spot, LAMP, SUN))
    (item,) = plan_render(scene, (32, 32)).items
    block = np.frombuffer(item.lights, LIGHT_DTYPE)
    assert [tuple(b["position"][3:]) for b in block] == [(0.0,), (1.0,), (1.0,)]  # directional, point, spot
    assert block[2]["spotCosCutoff"] == np.float32(np.cos(np.radians(30.0)))
    assert np.isclose(np.linalg.norm(block[0]["position"][:3]), 1.0)


def test_a_scene_without_lights_plans_no_light_block():
    scene = sphere_scene(lights=())
    (item,) = plan_render(scene, (32, 32)).items
    assert item.lights == b"" and item.variant.num_lights == 0


def test_each_draw_gets_the_block_of_its_own_lights_packed_once_per_set():
    """Objects lit by the same lights share one block; an object a spotlight misses gets its own."""
    spot = replace(LAMP, vector=(0.0, 4.0, 0.0), spot_direction=(0.0, -1.0, 0.0), spot_cutoff_deg=5.0)
    mesh = sphere_scene().objects[0].mesh
    objects = tuple(SceneObject(f"ball{i}", mesh, Transform((x, 0.0, 0.0), scale=(0.3, 0.3, 0.3)), SHINY)
                    for i, x in enumerate([-1.0, 1.0, 0.0]))  # the last in the cone
    scene = sphere_scene(objects=objects, lights=(SUN, LAMP, spot))
    plan = plan_render(scene, (32, 32))
    view = view_matrix(scene.camera)
    blocks = {item.name: item.lights for item in plan.items}
    assert blocks["ball0"] is blocks["ball1"] and blocks["ball0"] == pack_lights((SUN, LAMP), view)
    assert blocks["ball2"] == pack_lights((SUN, LAMP, spot), view)
