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
from pygl_lighting.variant import LightNeeds, active_lights, light_needs

from .scenes import LAMP, SHINY, SUN, primitives_scene, sphere_scene
from .test_gpu_vs_oracle import OPENGL_DEFAULT_LIGHTS


def test_the_plan_needs_no_opengl():
    code = ("import sys; import pygl_lighting.plan as p; from pygl_lighting.scene_file import load_scene; "
            "p.plan_render(load_scene(), (64, 48), ids=True); "
            "assert not [m for m in sys.modules if m.split('.')[:2] in (['moderngl'], ['pygl_lighting', 'gl'])], sys.modules")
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
    products = {item.name: SHINY if item.variant.light_products else None for item in plan.items}
    assert blocks["ball0"] is blocks["ball1"] and blocks["ball0"] == pack_lights((SUN, LAMP), view, products["ball0"])
    assert blocks["ball2"] == pack_lights((SUN, LAMP, spot), view, products["ball2"])


def test_products_hold_light_times_material_and_the_directional_ambient_moves_to_the_model_ambient():
    scene = sphere_scene(lights=(SUN, LAMP))  # two lights of two colours each: products read fewer uniforms
    (item,) = plan_render(scene, (32, 32)).items
    assert item.variant.light_products and item.variant.light_one_color is None
    block = np.frombuffer(item.lights, LIGHT_DTYPE)
    for entry, light in zip(block, (SUN, LAMP)):
        for term in ("diffuse", "specular"):
            expected = np.multiply(getattr(light, term)[:3], getattr(SHINY, term)[:3], dtype=np.float64)
            assert np.array_equal(entry[term][:3], expected.astype(np.float32)), term
    assert not block[0]["ambient"][:3].any()  # the sun's: part of the model ambient
    assert np.array_equal(block[1]["ambient"][:3], np.float32(np.multiply(LAMP.ambient[:3], SHINY.ambient[:3])))
    model = (np.add(scene.global_ambient[:3], SUN.ambient[:3]) * SHINY.ambient[:3]).astype(np.float32)
    assert np.array_equal(np.float32(dict(item.uniforms)["u_light_model_ambient"][:3]), model)
    assert "u_material.ambient" not in interface_of(item.variant, needed_only=True).uniforms


def test_lights_of_one_colour_keep_their_colours_and_say_what_they_need():
    scene = sphere_scene(lights=OPENGL_DEFAULT_LIGHTS)  # eight lights: one colour each reads fewer than products
    (item,) = plan_render(scene, (32, 32)).items
    variant = item.variant
    assert (variant.light_products, variant.light_one_color, variant.light_ambient, variant.light_attenuation) == \
        (False, True, False, "none")
    block = np.frombuffer(item.lights, LIGHT_DTYPE)
    assert np.array_equal(block["diffuse"], np.float32([l.diffuse for l in active_lights(scene, scene.objects[0])]))


def test_two_sided_lighting_and_the_light_texture_never_take_products():
    two_sided = sphere_scene(lights=(SUN,), two_sided=True)
    (item,) = plan_render(two_sided, (32, 32), cull_back_faces=False).items
    assert item.variant.two_sided and item.variant.light_products is False
    (item,) = plan_render(sphere_scene(lights=(SUN,)), (32, 32), block_lights=0).items
    assert item.variant.light_texture and item.variant.light_products is False


def test_light_needs_leave_out_only_what_is_zero_one_or_equal():
    plain = replace(LAMP, ambient=(0.0, 0.0, 0.0, 1.0), attenuation=(1.0, 0.0, 0.0), specular=LAMP.diffuse)
    assert light_needs((plain,)) == LightNeeds(ambient=False, attenuation="none", one_color=True)
    dim = replace(plain, attenuation=(1.0, 0.0, 1e-6))
    assert light_needs((plain, dim)).attenuation == "each"
    assert light_needs((dim,)).attenuation == "each"  # one light: nothing to share
    assert light_needs((dim, replace(dim, vector=(0.0, 3.0, 0.0)), SUN)).attenuation == "shared"
    assert light_needs((plain, replace(plain, specular=(0.5, 0.6, 0.9, 0.5)))).one_color  # alpha unused
    assert not light_needs((plain, replace(plain, specular=(0.5, 0.6, 0.91, 1.0)))).one_color
    sun = replace(SUN, ambient=(0.1, 0.0, 0.0, 1.0))
    assert light_needs((plain, sun)).ambient and not light_needs((plain, sun), products=True).ambient


def test_one_attenuation_for_every_positional_light_is_read_once_from_the_block_only():
    lamps = (LAMP, replace(LAMP, vector=(-1.5, 1.0, 2.0)), SUN)
    (item,) = plan_render(sphere_scene(lights=lamps), (32, 32)).items
    assert item.variant.light_attenuation == "shared"
    (item,) = plan_render(sphere_scene(lights=lamps), (32, 32), block_lights=0).items
    assert item.variant.light_texture and item.variant.light_attenuation == "each"


def test_an_object_whose_back_faces_are_culled_is_lit_one_sided():
    """No back face of the closed sphere is drawn: no gl_FrontFacing select, no back material
    (and products again, as one-sided lighting takes them); with its back faces drawn, two-sided."""
    scene = sphere_scene(lights=(SUN,), two_sided=True)
    (culled,) = plan_render(scene, (32, 32)).items
    (drawn,) = plan_render(scene, (32, 32), cull_back_faces=False).items
    assert culled.cull_back_faces and not culled.variant.two_sided and culled.variant.light_products
    assert not any(name.startswith("u_back_material") for name, _ in culled.uniforms)
    assert not drawn.cull_back_faces and drawn.variant.two_sided
    assert any(name.startswith("u_back_material") for name, _ in drawn.uniforms)
