"""The shipped GLSL compiles as-is, and in every variant the host can produce (glslangValidator)."""

from __future__ import annotations

import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from pygl_lighting.gl.programs import ProgramCache
from pygl_lighting.shaders import FRAGMENT_SHADER, VERTEX_SHADER, read_shader, shader_dir, with_defines
from pygl_lighting.variant import ShaderVariant, all_variants

GLSLANG = shutil.which("glslangValidator")
pytestmark = pytest.mark.skipif(GLSLANG is None, reason="glslangValidator missing: scripts/setup.sh installs glslang-tools")


def _validate(*files: Path, defines: tuple[str, ...] = ()) -> str:
    """glslangValidator's complaints; '' when the files compile and link."""
    result = subprocess.run([GLSLANG, "-l", *defines, *map(str, files)], capture_output=True, text=True)
    return "" if result.returncode == 0 else result.stdout + result.stderr


def test_every_shipped_file_compiles_on_its_own():
    files = sorted(shader_dir().glob("*.vert")) + sorted(shader_dir().glob("*.frag"))
    assert {f.name for f in files} >= {VERTEX_SHADER, FRAGMENT_SHADER}
    for f in files:
        assert _validate(f) == "", f.name


def test_shipped_pair_links_with_defaults():
    assert _validate(shader_dir() / VERTEX_SHADER, shader_dir() / FRAGMENT_SHADER) == ""


def test_define_flags_as_a_foreign_app_would_pass_them():
    d = ("-DPGL_NUM_DIRECTIONAL_LIGHTS=0", "-DPGL_NUM_POSITIONAL_LIGHTS=3", "-DPGL_SPECULAR_MODEL=PGL_PHONG",
         "-DPGL_ATTENUATION_CLAMP=0")
    assert _validate(shader_dir() / VERTEX_SHADER, shader_dir() / FRAGMENT_SHADER, defines=d) == ""


def test_bad_knob_values_stop_compilation_with_a_message():
    out = _validate(shader_dir() / FRAGMENT_SHADER, defines=("-DPGL_NUM_POSITIONAL_LIGHTS=8",))
    assert "at most 8 lights" in out
    out = _validate(shader_dir() / FRAGMENT_SHADER, defines=("-DPGL_SPECULAR_MODEL=3",))
    assert "PGL_SPECULAR_MODEL must be" in out


@pytest.mark.slow
def test_every_host_variant_compiles_and_links(tmp_path):
    vertex, fragment = read_shader(VERTEX_SHADER), read_shader(FRAGMENT_SHADER)
    variants = list(all_variants())
    assert len(variants) == 3528  # the README quotes this count

    def check(indexed: tuple[int, ShaderVariant]) -> str:
        i, variant = indexed
        vs, fs = tmp_path / f"{i}.vert", tmp_path / f"{i}.frag"
        vs.write_text(with_defines(vertex, variant.vertex_defines()))
        fs.write_text(with_defines(fragment, variant.fragment_defines()))
        problem = _validate(vs, fs)
        return f"{variant}: {problem}" if problem else ""

    with ThreadPoolExecutor(max_workers=4) as pool:
        failures = [p for p in pool.map(check, enumerate(variants)) if p]
    assert failures == []


def test_a_spread_of_variants_links_on_the_real_driver(ctx):
    cache = ProgramCache(ctx)
    variants = list(all_variants())[::97]
    for variant in variants:
        cache.get(variant)
    assert cache.compilations == len(variants)
