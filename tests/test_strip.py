"""``export --strip``: one variant's shader preprocessed exactly, compiling, and drawing the same pixels."""

from __future__ import annotations

import itertools
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pygl_lighting.cli import main
from pygl_lighting.errors import ShaderError
from pygl_lighting.export import TARGET_DIRS, host_plan, shader_pair
from pygl_lighting.gl import Renderer
from pygl_lighting.gl.programs import ProgramCache
from pygl_lighting.interface import defines
from pygl_lighting.scene_file import load_scene
from pygl_lighting.shaders import SHADER_PAIRS, read_shader, with_defines
from pygl_lighting.strip import expand, resolve, strip_shader
from pygl_lighting.variant import ShaderVariant, all_variants

REPO = Path(__file__).resolve().parents[1]
SCENES = [None, *sorted((REPO / "examples").glob("*.json"))]
GLSLANG = shutil.which("glslangValidator")
needs_glslang = pytest.mark.skipif(GLSLANG is None, reason="glslangValidator (Debian glslang-tools) is not installed")
_GLSL_TOKEN = re.compile(r"\w+|\S")


def scene_variants() -> list[ShaderVariant]:
    """Every variant the shipped scenes export, in both forms."""
    return list(dict.fromkeys(item.variant for path in SCENES for form in ("tuned", "portable")
                              for item in host_plan(load_scene(path), (160, 100), form=form).items))


def spread() -> list[ShaderVariant]:
    """The shipped scenes' variants and every 3000th of the validated families (about 70)."""
    return scene_variants() + list(itertools.islice(all_variants(), 0, None, 3000))


def directive_lines(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines() if line.lstrip().startswith("#")]


def glslang_tokens(text: str, suffix: str, tmp_path: Path) -> list[str]:
    """The tokens of ``text`` after glslangValidator's own preprocessor (-E), directives left out."""
    path = tmp_path / f"shader.{suffix}"
    path.write_text(text)
    result = subprocess.run([GLSLANG, "-E", str(path)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    code = [line for line in result.stdout.splitlines() if not line.lstrip().startswith("#")]
    return _GLSL_TOKEN.findall(re.sub(r"//.*", "", "\n".join(code)))


def resolved_tokens(text: str, name: str) -> list[str]:
    """The tokens of the live code lines ``resolve`` keeps, macros expanded, as a preprocessor gives them."""
    resolved = resolve(text, name)
    code = [re.sub(r"//.*", "", line) for _, line in resolved.lines if not line.lstrip().startswith("#")]
    return expand(_GLSL_TOKEN.findall("\n".join(code)), resolved.macros, name)


@needs_glslang
def test_the_live_lines_are_what_glslangs_preprocessor_keeps(tmp_path):
    """The evaluator is exact: over a spread of variants, both targets and every stage, the code it
    keeps is token for token what glslangValidator -E gives."""
    for variant, target in itertools.product(spread(), ("glsl330", "glsl300es")):
        for name in SHADER_PAIRS[variant.shading]:
            text = with_defines(read_shader(TARGET_DIRS[target] + name), defines(variant), name)
            assert resolved_tokens(text, name) == glslang_tokens(text, name.rsplit(".", 1)[1], tmp_path), \
                (variant, target, name)


@needs_glslang
def test_stripped_pairs_compile_and_link_desktop_and_es(tmp_path):
    for variant, target in itertools.product(spread(), ("glsl330", "glsl300es")):
        pair = shader_pair(variant, target, strip=True)
        files = []
        for suffix, text in pair.items():
            assert [line for line in directive_lines(text) if not line.startswith(("#version", "#define"))] == []
            assert text.isascii()  # GLSL 3.30's character set, as the shipped files
            files.append(tmp_path / f"variant.{suffix}")
            files[-1].write_text(text)
        result = subprocess.run([GLSLANG, "-l", *map(str, files)], capture_output=True, text=True)
        assert result.returncode == 0, (variant, target, result.stdout)


class StrippedPrograms(ProgramCache):
    """The renderer's programs compiled from the stripped texts."""

    def sources(self, variant: ShaderVariant) -> tuple[str, str]:
        vertex, fragment = (strip_shader(text, name, [])
                            for text, name in zip(super().sources(variant), SHADER_PAIRS[variant.shading]))
        return vertex, fragment


@pytest.mark.parametrize("form", ["tuned", "portable"])
def test_stripped_programs_draw_the_same_pixels(renderer, ctx, form):
    """Every shipped scene, float32 target: the stripped programs' image equals the full ones' bit for bit."""
    stripped = Renderer(ctx, light_epsilon=0.0)
    stripped.programs = StrippedPrograms(ctx)
    try:
        for path in SCENES:
            plan = host_plan(load_scene(path), (128, 80), form=form)
            full, lean = renderer.render_plan(plan).color, stripped.render_plan(plan).color
            assert np.array_equal(full, lean), (path, np.abs(full - lean).max())
        assert stripped.programs.compilations > 0
    finally:
        stripped.release()


def test_a_firing_error_and_an_unknown_name_are_one_line_errors_with_the_line():
    with pytest.raises(ShaderError, match=r"^x.frag:4: #error \"too many\"$"):
        strip_shader("#version 330 core\n#define N 9\n#if N > 8\n#error \"too many\"\n#endif\n", "x.frag", [])
    with pytest.raises(ShaderError, match=r"^x.frag:2: #if: 'M' is no macro"):
        resolve("#version 330 core\n#if M\n#endif\n", "x.frag")
    with pytest.raises(ShaderError, match=r"^x.frag:2: #if without #endif"):
        resolve("#version 330 core\n#if 1\n", "x.frag")


@pytest.mark.parametrize(("expression", "value"), [
    ("1 + 2 * 3 == 7", 1), ("(1 + 2) * 3", 9), ("-7 / 2", -3), ("-7 % 2", -1), ("1 << 4 >> 2", 4),
    ("2 > 1 ? 10 : 20", 10), ("0 || 0 ? 1 : 0 ? 2 : 3", 3), ("!0 && ~0 == -1", 1), ("6 & 3 | 8 ^ 1", 11),
    ("F(2) == 3", 1), ("A", 3), ("010", 8), ("0x10", 16), ("1 || 1 && 0", 1), ("3 == 3 & 1", 1),
    ("2 + 3 << 1", 10), ("1 ? 2 : 0 ? 3 : 4", 2),
])
def test_the_evaluator_follows_cs_precedence_and_integer_rules(expression, value):
    text = f"#version 330 core\n#define A (1 + B)\n#define B 2\n#define F(x) (x + 1)\n#if ({expression}) == {value}\nyes;\n#endif\n"
    assert [line for _, line in resolve(text, "e.frag").lines][-1] == "yes;"


def test_stripping_keeps_the_used_and_drops_the_rest():
    variant = ShaderVariant(num_directional=1, num_point=0, specular_source=None, shininess_source=None,
                            specular_model=None, local_viewer=None, attenuation_clamp=None, light_attenuation=None,
                            light_one_color=None)
    full = shader_pair(variant, "glsl330")["frag"]
    lean = shader_pair(variant, "glsl330", strip=True)["frag"]
    assert "pgl_specular_factor" in full and "pgl_specular_factor" not in lean
    # the loop over no positional lights runs no time: it goes, and what only it calls
    assert "pgl_add_positional_light" in full and "pgl_add_positional_light" not in lean
    assert "for (int i = 0; i < PGL_NUM_DIRECTIONAL_LIGHTS; ++i) {" in lean
    assert "uniform pgl_MaterialParameters u_back_material;" in full
    assert "u_back_material;" not in lean and "pgl_fetch_light" not in lean
    assert "#define PGL_NUM_DIRECTIONAL_LIGHTS 1" in lean and "#define PGL_TWO_SIDED" not in lean
    assert "// pgl_LightBlock (std140, binding 0)" in lean  # the contract stays, after #version
    assert lean.startswith("#version 330 core\n// shaders/pgl_per_fragment.frag for one variant")


def test_export_strip_writes_stripped_pairs(tmp_path, capsys):
    assert main(["export", "--strip", "--size", "64x40", "-o", str(tmp_path)]) == 0
    frag = (tmp_path / "variant0.frag").read_text()
    assert not [line for line in directive_lines(frag) if line.startswith(("#if", "#ifdef", "#ifndef", "#line"))]
    assert len(frag.splitlines()) < 300
