"""The host<->shader contract (pygl_lighting.interface) against the shader sources and the driver."""

from __future__ import annotations

import re

import pytest

from pygl_lighting.errors import RenderError
from pygl_lighting.gl.programs import ProgramCache, compile_program
from pygl_lighting.gl.renderer import check_interface
from pygl_lighting.interface import (
    ATTRIBUTES,
    README,
    SAMPLERS,
    UNIFORMS,
    defines,
    interface_of,
    is_builtin,
    with_generated_tables,
)
from pygl_lighting.shaders import SHADER_PAIRS, SOURCE_DIR, read_shader, shader_dir, with_defines
from pygl_lighting.shipped import checkout_dir
from pygl_lighting.variant import ShaderVariant

from .variants import host_interface_variants, stage_interface_variants


def test_every_interface_the_host_can_produce_matches_the_tables(ctx):
    """Compiled on the driver, each variant's active names are the tables' declared names (llvmpipe
    keeps every declared member) and include every needed one; check_interface agrees."""
    variants = host_interface_variants()
    assert len(variants) > len(stage_interface_variants()) == 332
    cache = ProgramCache(ctx)
    for variant in variants:
        program = cache.get(variant)
        active = {kind: {n for n in program if type(program[n]).__name__ == kind and not is_builtin(n)}
                  for kind in ("Attribute", "Uniform", "UniformBlock")}
        declared, needed = interface_of(variant), interface_of(variant, needed_only=True)
        assert needed.uniforms <= active["Uniform"], variant
        if "llvmpipe" in ctx.info["GL_RENDERER"]:
            assert active["Uniform"] == declared.uniforms, variant
        assert active["Attribute"] == declared.attributes, variant
        assert active["UniformBlock"] == declared.blocks, variant
        assert check_interface(program, variant) == active["Uniform"]


def test_every_table_name_is_in_the_shader_sources():
    sources = "\n".join((shader_dir() / SOURCE_DIR / name).read_text()
                        for name in sorted(p.name for p in (shader_dir() / SOURCE_DIR).iterdir()))
    for attribute in ATTRIBUTES:
        assert f"layout(location = {attribute.location}) in {attribute.glsl_type} {attribute.name};" in sources
    for sampler in SAMPLERS:
        assert f"uniform sampler2D {sampler.name};" in sources
    for uniform in UNIFORMS:
        declared = uniform.name.split(".")[0]
        assert re.search(rf"^uniform \w+ {re.escape(declared)};", sources, re.M), uniform.name
    assert len({s.unit for s in SAMPLERS}) == len(SAMPLERS)


def test_an_active_uniform_the_tables_do_not_know_is_refused(ctx):
    """A uniform the tables lack (a typo, or a shader edit the host was not told of) is an error
    naming the variant, not a value silently left unset."""
    variant = ShaderVariant()
    vertex_name, fragment_name = SHADER_PAIRS["fragment"]
    line = "    o_color = pgl_texture_environment(primary, secondary, uv);"
    fragment = read_shader(fragment_name)
    assert line in fragment and "\nvoid main()\n" in fragment
    fragment = fragment.replace(line, line[:-1] + " * u_typo;").replace("\nvoid main()\n", "\nuniform float u_typo;\nvoid main()\n")
    program = compile_program(ctx, with_defines(read_shader(vertex_name), defines(variant)),
                              with_defines(fragment, defines(variant)))
    with pytest.raises(RenderError, match=r"active uniforms the tables do not declare: u_typo") as error:
        check_interface(program, variant)
    assert "ShaderVariant(shading='fragment'" in str(error.value)


def test_a_needed_uniform_the_program_lacks_is_refused(ctx):
    flat = ShaderVariant(num_directional=0, num_point=0, ambient_source=None, diffuse_source=None,
                         specular_source=None, shininess_source=None, specular_model=None, attenuation_clamp=None,
                         local_viewer=None)
    program = ProgramCache(ctx).get(flat)
    with pytest.raises(RenderError, match=r"needs but the program lacks: .*u_normal_matrix"):
        check_interface(program, ShaderVariant())


def test_the_shader_readme_tables_are_generated_from_the_interface():
    text = (checkout_dir() / README).read_text(encoding="utf-8")
    assert with_generated_tables(text) == text, "run: python -m pygl_lighting.interface (shaders/README.md is stale)"
