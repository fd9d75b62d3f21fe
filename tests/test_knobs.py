"""The knobs and what they imply, declared once (pygl_lighting.knobs): pgl_config.glsl is generated
from the tables, and each derived macro's Python value is the GLSL preprocessor's on the same defines."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from pygl_lighting.knobs import (
    CONFIG_FILE,
    DERIVED,
    KNOBS,
    RULES,
    broken_rules,
    config_glsl,
    defines,
    macro_values,
)
from pygl_lighting.shaders import SOURCE_DIR, shader_dir, with_defines
from pygl_lighting.variant import ShaderVariant, all_variants

from .variants import host_interface_variants

GLSLANG = shutil.which("glslangValidator")
COUNTS = range(9)  # the values a count-like derived macro (PGL_NUM_LIGHTS) can take


def test_pgl_config_is_generated_from_the_knobs():
    text = (shader_dir() / SOURCE_DIR / CONFIG_FILE).read_text(encoding="utf-8")
    assert text == config_glsl(), f"run: python -m pygl_lighting.shaders (shaders/{SOURCE_DIR}/{CONFIG_FILE} is stale)"


def test_every_default_is_allowed_and_is_the_default_variants_value():
    assert all(knob.default in knob.allowed for knob in KNOBS)
    assert defines(ShaderVariant()) == {knob.define: knob.default for knob in KNOBS}
    assert broken_rules(ShaderVariant()) == []


def test_no_variant_the_host_makes_breaks_a_rule():
    """normalized never makes a variant the shader would refuse (every 16th of each family, and
    every interface representative; the glslang suite compiles them all)."""
    sample = [*list(all_variants())[::16], *host_interface_variants()]
    assert [(v, broken_rules(v)) for v in sample if broken_rules(v)] == []


def test_a_rule_catches_what_the_shader_refuses():
    both = ShaderVariant(light_texture=True)  # with the default counts 1, 1, 0
    assert broken_rules(both) == ["PGL_LIGHT_TEXTURE must be 0, 1 or 2, and with 1 or 2 every PGL_NUM_*_LIGHTS must be 0"]
    products = ShaderVariant(two_sided=True, light_products=True)
    assert [m.split(":")[0] for m in broken_rules(products)] == ["PGL_LIGHT_PRODUCTS holds one material's products in the light block"]
    assert len(RULES) == len({rule.message for rule in RULES})


def _probe(variant: ShaderVariant, index: int) -> str:
    """A vertex stage that, preprocessed, declares ``int m<index>_<MACRO>_<value>;`` for each
    derived macro and each rule (``PGL_RULE<k>``, 1 where broken)."""
    lines = ["#version 330 core", config_glsl().split("// What the knobs must satisfy.")[0]]
    for derived in DERIVED:
        lines += [f"#if {derived.define} == {k}\nint m{index}_{derived.define}_{k};\n#endif" for k in COUNTS]
    for k, rule in enumerate(RULES):
        lines += [f"#if {rule.broken.glsl()}\nint m{index}_PGL_RULE{k}_1;\n#else\nint m{index}_PGL_RULE{k}_0;\n#endif"]
    return with_defines("\n".join(lines), defines(variant)) + "\nvoid main() {}\n"


@pytest.mark.skipif(GLSLANG is None, reason="glslangValidator missing: scripts/setup.sh installs glslang-tools")
def test_derived_macros_and_rules_are_what_the_preprocessor_computes(tmp_path: Path):
    variants = host_interface_variants()
    files = []
    for i, variant in enumerate(variants):
        files.append(tmp_path / f"{i}.vert")
        files[-1].write_text(_probe(variant, i), encoding="utf-8")
    result = subprocess.run([GLSLANG, "-E", *map(str, files)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    seen: dict[int, dict[str, int]] = {}
    for index, name, value in re.findall(r"\bint m(\d+)_(PGL_\w+?)_(\d+);", result.stdout):
        seen.setdefault(int(index), {})[name] = int(value)
    for i, variant in enumerate(variants):
        python = {d.define: macro_values(variant)[d.define] for d in DERIVED}
        python |= {f"PGL_RULE{k}": rule.breaks(variant) for k, rule in enumerate(RULES)}
        assert seen[i] == python, variant
