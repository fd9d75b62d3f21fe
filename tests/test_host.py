"""The GL host: caching, variants, uniform layout, compile errors, contexts."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
from dataclasses import replace

import numpy as np
import pytest

from pygl_lighting.errors import ShaderError
from pygl_lighting.gl.programs import ProgramCache, compile_program
from pygl_lighting.gl.renderer import MAX_TARGETS, Renderer
from pygl_lighting.interface import LIGHT_BLOCK, LIGHT_DTYPE
from pygl_lighting.knobs import NEEDS_NORMAL, NEEDS_POSITION
from pygl_lighting.model import (
    Camera,
    FileMesh,
    Light,
    Material,
    MaterialSources,
    PrimitiveMesh,
    SceneObject,
    TextureMap,
)
from pygl_lighting.shaders import SHADER_PAIRS, read_shader, with_defines
from pygl_lighting.variant import ShaderVariant, active_lights, variant_for
from pygl_lighting.verify import check_scene

from . import assets
from .scenes import LAMP, SUN, sphere_scene, with_material


def test_programs_and_meshes_are_made_once(ctx):
    renderer = Renderer(ctx)
    scene = sphere_scene()
    renderer.render(scene, (32, 32))
    compiled, uploaded = renderer.programs.compilations, renderer.uploads
    assert (compiled, uploaded) == (1, 1)
    for _ in range(3):
        renderer.render(scene, (32, 32))
        renderer.render(with_material(scene, diffuse=(0.1, 0.2, 0.3, 1.0)), (32, 32))  # same variant
    assert (renderer.programs.compilations, renderer.uploads) == (compiled, uploaded)
    renderer.render(scene, (32, 32), ids=True)  # the ID output is another variant, same mesh
    assert (renderer.programs.compilations, renderer.uploads) == (compiled + 1, uploaded)


def test_variant_leaves_out_zero_terms_and_unused_lights():
    scene = sphere_scene(lights=(SUN, LAMP, Light("positional", (0.0, 5.0, 0.0), diffuse=(0, 0, 0, 1),
                                                 specular=(0, 0, 0, 1))))
    full = variant_for(scene, scene.objects[0])
    assert (full.num_directional, full.num_point) == (1, 1)  # the black light is dropped
    matte = variant_for(scene, with_material(scene, specular=(0, 0, 0, 1), emission=(0, 0, 0, 1)).objects[0])
    assert not matte.uses("specular") and not matte.uses("emission") and matte.specular_model is None
    emissive = with_material(scene, ambient=(0, 0, 0, 1), diffuse=(0, 0, 0, 1), specular=(0, 0, 0, 1))
    flat = variant_for(emissive, emissive.objects[0])
    assert flat == ShaderVariant(shading="fragment", num_directional=0, num_point=0, specular_model=None,
                                 attenuation_clamp=None, output_id=False, num_spot=0, local_viewer=None,
                                 ambient_source=None, diffuse_source=None, specular_source=None,
                                 shininess_source=None, light_ambient=None, light_attenuation=None,
                                 light_one_color=None, light_products=None)
    assert not NEEDS_NORMAL.holds(flat) and not NEEDS_POSITION.holds(flat)
    assert active_lights(emissive, emissive.objects[0]) == ()


def test_light_order_is_directional_then_point_then_spot():
    spot = replace(LAMP, spot_cutoff_deg=30.0)
    scene = sphere_scene(lights=(spot, LAMP, SUN, LAMP))
    ordered = active_lights(scene, scene.objects[0])
    assert ordered == (SUN, LAMP, LAMP, spot)
    variant = variant_for(scene, scene.objects[0])
    assert (variant.num_directional, variant.num_point, variant.num_spot) == (1, 2, 1)


def test_compiled_program_holds_only_what_the_variant_uses(ctx):
    cache = ProgramCache(ctx)
    flat = cache.get(ShaderVariant(num_directional=0, num_point=0, ambient_source=None, diffuse_source=None,
                                   specular_source=None, shininess_source=None, specular_model=None,
                                   attenuation_clamp=None, local_viewer=None))
    assert "u_material.emission" in flat and "u_material.diffuse" in flat  # diffuse alpha is the alpha
    # (u_material is one struct passed whole, so all of its fields stay active.)
    for absent in ("u_light_model_ambient", "u_normal_matrix", LIGHT_BLOCK, "a_normal"):
        assert absent not in flat
    lit = cache.get(ShaderVariant())
    for present in ("u_light_model_ambient", "u_normal_matrix", LIGHT_BLOCK, "a_normal"):
        assert present in lit


@pytest.mark.parametrize("count", [1, 3, 8])
def test_light_block_layout_matches_numpy_dtype(ctx, count):
    assert LIGHT_DTYPE.itemsize == 96
    program = ProgramCache(ctx).get(ShaderVariant(num_directional=count, num_point=0))
    assert program[LIGHT_BLOCK].size == count * LIGHT_DTYPE.itemsize


def test_compile_errors_name_the_file_and_line(ctx):
    vertex_name, fragment_name = SHADER_PAIRS["fragment"]
    fragment = read_shader(fragment_name).replace("o_color = pgl_texture_environment(", "o_colour = pgl_texture_environment(", 1)
    line = next(i for i, text in enumerate(fragment.splitlines(), start=1) if "o_colour" in text)
    with pytest.raises(ShaderError) as err:
        compile_program(ctx, with_defines(read_shader(vertex_name), {}), with_defines(fragment, {"PGL_USE_AMBIENT": 0}))
    assert f"{fragment_name}:{line}:" in str(err.value)


def test_shader_without_version_line_is_rejected():
    with pytest.raises(ShaderError, match="#version"):
        with_defines("void main() {}\n", {"X": 1}, "x.frag")


def test_osmesa_backend_renders_the_same_image(ctx, tmp_path):
    """OSMesa runs in its own process: moderngl keeps one default context per process."""
    script = textwrap.dedent(
        """
        import numpy as np, sys
        from pygl_lighting.gl import Renderer, create_context
        from pygl_lighting.scene_file import load_scene
        ctx = create_context("osmesa")
        assert ctx.extra["backend"] == "osmesa", ctx.extra
        np.save(sys.argv[1], Renderer(ctx).render(load_scene(), (80, 60), "f4").color)
        """
    )
    assert ctx.extra["backend"] == "egl", "the session context should be EGL, or this compares OSMesa with itself"
    out = tmp_path / "osmesa.npy"
    subprocess.run([sys.executable, "-c", script, str(out)], check=True, timeout=120)
    from pygl_lighting.scene_file import load_scene

    egl = Renderer(ctx).render(load_scene(), (80, 60), "f4").color
    assert np.array_equal(np.load(out), egl)


def test_unknown_backend_is_a_clear_error():
    from pygl_lighting.errors import ContextError
    from pygl_lighting.gl import create_context

    with pytest.raises(ContextError, match="unknown OpenGL backend 'vulkan'"):
        create_context("vulkan")


def test_a_compatibility_profile_is_made_headless_only():
    from pygl_lighting.errors import ContextError
    from pygl_lighting.gl import create_context

    with pytest.raises(ContextError, match="compatibility-profile context is made headless"):
        create_context("current", "compatibility")


def test_missing_libraries_name_what_to_install():
    script = textwrap.dedent(
        """
        import ctypes.util, moderngl
        from pygl_lighting.gl import context
        def fail(*a, **k): raise OSError("libEGL.so.1: cannot open shared object file")
        moderngl.create_context = fail
        ctypes.CDLL = fail
        try:
            context.create_context("auto")
        except context.ContextError as exc:
            print(exc)
        """
    )
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60).stdout
    assert "egl:" in out and "osmesa:" in out and "apt-get install libosmesa6" in out


@pytest.mark.parametrize("wrap", ["mirror", "border"])
def test_a_new_map_with_a_gl_set_wrap_keeps_the_other_maps_bound(ctx, tmp_path, wrap):
    """An emission map on unit 0 and a diffuse map whose wrap is set through glTexParameter (which
    binds it to a unit to do so): the first render of a fresh renderer is already right, because
    every map is uploaded before any is bound for drawing."""
    files = assets.source_case_files(tmp_path)
    sources = MaterialSources(emission=TextureMap(files["noise_rgb"]),
                              diffuse=TextureMap(files["checker"], "nearest", (wrap, wrap)))
    obj = SceneObject("thing", FileMesh(files["plane"]), material=Material(emission=(1, 1, 1, 1)), sources=sources)
    scene = sphere_scene(camera=Camera(eye=(0.4, 2.2, 1.6), fov_y_deg=50.0, near=0.5, far=20.0), objects=(obj,))
    report = check_scene(Renderer(ctx), scene, (64, 48)).report
    assert report.covered_pixels > 1000 and report.passed, report.format()


def test_render_targets_are_bounded_and_released(ctx):
    scene = sphere_scene()
    with Renderer(ctx) as renderer:
        for width in range(16, 16 + 3 * MAX_TARGETS):
            renderer.render(scene, (width, 24))
        assert len(renderer._targets) == MAX_TARGETS
        image = renderer.render(scene, (40, 30)).color.copy()
    assert len(renderer._targets) == 0 and renderer.programs.compilations == 1
    with Renderer(ctx) as again:  # a released renderer's context renders on, unchanged
        assert np.array_equal(again.render(scene, (40, 30)).color, image)


def _rss_bytes() -> int:
    with open("/proc/self/statm") as statm:
        return int(statm.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_a_thousand_renders_at_varying_sizes_and_scenes_stay_within_a_memory_bound(ctx, monkeypatch):
    """Every cache is bounded (targets, programs, meshes with their vertex arrays, maps): 1000
    renders, each at its own size, cycling through 80 meshes and 3 variants with caches bounded at
    a few entries, grow the process by less than 64 MiB once the caches are full."""
    from pygl_lighting.gl import renderer as renderer_module

    for name, bound in (("MAX_PROGRAMS", 2), ("MAX_MESHES", 8), ("MAX_TARGETS", 4)):
        monkeypatch.setattr(renderer_module, name, bound)
    ball = sphere_scene().objects[0]
    scenes = [sphere_scene(objects=(replace(ball, mesh=PrimitiveMesh("sphere", (("rings", 8.0 + n), ("segments", 16.0)))),))
              for n in range(80)]
    scenes += [replace(scenes[0], shading="vertex"), replace(scenes[0], two_sided=True)]
    renderer = Renderer(ctx)
    for i in range(100):  # fill every cache to its bound
        renderer.render(scenes[i % len(scenes)], (16 + i, 12 + i // 2), "f1")
    start = _rss_bytes()
    for i in range(1000):
        renderer.render(scenes[i % len(scenes)], (24 + i % 400, 16 + (7 * i) % 300), "f1")
    grown = _rss_bytes() - start
    assert len(renderer._targets) <= 4 and len(renderer.programs) <= 2 and len(renderer._meshes) <= 8
    assert sum(len(gpu.vaos) for gpu in renderer._meshes.values()) <= 2 * 8
    assert grown < 64 * 2**20, f"grew by {grown / 2**20:.1f} MiB"
    renderer.release()
