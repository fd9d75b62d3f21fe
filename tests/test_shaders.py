"""The shipped GLSL compiles as-is, and in every variant the host can produce (glslangValidator)."""

from __future__ import annotations

import shutil
import subprocess
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from pygl_lighting.gl.programs import ProgramCache
from pygl_lighting.interface import defines
from pygl_lighting.shaders import (
    ES_DIR,
    SHADER_PAIRS,
    SOURCE_DIR,
    read_shader,
    shader_dir,
    shipped_texts,
    with_defines,
)
from pygl_lighting.variant import (
    ShaderVariant,
    all_variants,
    hybrid_variants,
    light_need_variants,
    light_structure_variants,
    material_variants,
)

from .variants import stage_interface_variants

GLSLANG = shutil.which("glslangValidator")
pytestmark = pytest.mark.skipif(GLSLANG is None, reason="glslangValidator missing: scripts/setup.sh installs glslang-tools")


def _validate(*files: Path, defines: tuple[str, ...] = ()) -> str:
    """glslangValidator's complaints; '' when the files compile and link."""
    result = subprocess.run([GLSLANG, "-l", *defines, *map(str, files)], capture_output=True, text=True)
    return "" if result.returncode == 0 else result.stdout + result.stderr


def _validate_each(*files: Path) -> str:
    """glslangValidator's complaints; '' when every file compiles on its own."""
    result = subprocess.run([GLSLANG, *map(str, files)], capture_output=True, text=True)
    return "" if result.returncode == 0 else result.stdout + result.stderr


PAIRS = list(SHADER_PAIRS.values())
SHIPPED = [name for pair in PAIRS for name in pair]
ES_SHIPPED = [f"{ES_DIR}/{name}" for name in SHIPPED]
PACKS = ("", f"{ES_DIR}/")  # desktop GLSL 3.30 at the top, GLSL ES 3.00 in es300/


@pytest.mark.parametrize("pack", PACKS, ids=("glsl330", "glsl300es"))
def test_every_shipped_file_compiles_on_its_own(pack):
    folder = shader_dir() / pack
    files = sorted(folder.glob("*.vert")) + sorted(folder.glob("*.frag"))
    assert sorted(f.name for f in files) == sorted(SHIPPED)
    for f in files:
        assert _validate(f) == "", f.name


@pytest.mark.parametrize("pack", PACKS, ids=("glsl330", "glsl300es"))
@pytest.mark.parametrize("pair", PAIRS, ids=lambda pair: pair[0].split(".")[0])
def test_shipped_pair_links_with_defaults(pair, pack):
    assert _validate(*(shader_dir() / f"{pack}{name}" for name in pair)) == ""


@pytest.mark.parametrize("pack", PACKS, ids=("glsl330", "glsl300es"))
@pytest.mark.parametrize("pair", PAIRS, ids=lambda pair: pair[0].split(".")[0])
def test_define_flags_as_a_foreign_app_would_pass_them(pair, pack):
    d = ("-DPGL_NUM_DIRECTIONAL_LIGHTS=0", "-DPGL_NUM_POINT_LIGHTS=3", "-DPGL_SPECULAR_MODEL=PGL_PHONG",
         "-DPGL_ATTENUATION_CLAMP=0", "-DPGL_OUTPUT_ID=1")
    assert _validate(*(shader_dir() / f"{pack}{name}" for name in pair), defines=d) == ""


@pytest.mark.parametrize("form", [1, 2], ids=("any-type", "point-lights"))
@pytest.mark.parametrize("pack", PACKS, ids=("glsl330", "glsl300es"))
@pytest.mark.parametrize("pair", PAIRS, ids=lambda pair: pair[0].split(".")[0])
def test_the_light_texture_as_a_foreign_app_would_ask_for_it(pair, pack, form):
    d = (f"-DPGL_LIGHT_TEXTURE={form}", "-DPGL_NUM_DIRECTIONAL_LIGHTS=0", "-DPGL_NUM_POINT_LIGHTS=0")
    output = _validate(*(shader_dir() / f"{pack}{name}" for name in pair), defines=d)
    if pair == SHADER_PAIRS["hybrid"]:  # the hybrid pair reads the light block alone, and says so
        assert "the hybrid pair reads at most 8 lights" in output
    else:
        assert output == ""


@pytest.mark.parametrize("name", SHIPPED + ES_SHIPPED)
def test_shipped_files_are_generated_from_the_current_sources(name):
    """The standalone files must be what `python -m pygl_lighting.shaders` makes of shaders/src."""
    assert read_shader(name) == shipped_texts()[name], f"run: python -m pygl_lighting.shaders ({name} is stale)"
    assert "#include" not in read_shader(name)
    assert (shader_dir() / SOURCE_DIR / name.removeprefix(f"{ES_DIR}/")).is_file()


def test_es_files_are_es_300_with_highp_and_no_primitive_id():
    for name in ES_SHIPPED:
        es = read_shader(name)
        assert es.startswith("#version 300 es\n"), name
        assert all(f"precision highp {t};" in es for t in ("float", "int", "sampler2D", "isampler2D")), name
        assert "gl_PrimitiveID" not in es, name


def test_bad_knob_values_stop_compilation_with_a_message():
    for name in SHIPPED + ES_SHIPPED:
        out = _validate(shader_dir() / name, defines=("-DPGL_NUM_POINT_LIGHTS=8",))
        assert "at most 8 lights" in out, name
        out = _validate(shader_dir() / name, defines=("-DPGL_LIGHT_TEXTURE=1",))  # the default counts are 1, 1, 0
        assert "with 1 or 2 every PGL_NUM_*_LIGHTS must be 0" in out, name
        out = _validate(shader_dir() / name, defines=("-DPGL_LIGHT_TEXTURE=3", "-DPGL_NUM_DIRECTIONAL_LIGHTS=0",
                                                      "-DPGL_NUM_POINT_LIGHTS=0"))
        assert "PGL_LIGHT_TEXTURE must be 0, 1 or 2" in out, name
    for pack in PACKS:
        out = _validate(shader_dir() / f"{pack}pgl_per_fragment.frag", defines=("-DPGL_SPECULAR_MODEL=3",))
        assert "PGL_SPECULAR_MODEL must be" in out


def _write_pair(directory: Path, stem: str, variant: ShaderVariant, pack: str = "") -> list[Path]:
    files = []
    for name in SHADER_PAIRS[variant.shading]:
        path = directory / f"{stem}{Path(name).suffix}"
        path.write_text(with_defines(read_shader(f"{pack}{name}"), defines(variant)))
        files.append(path)
    return files


@pytest.mark.slow
@pytest.mark.parametrize(("pack", "stride"), [("", 1), (f"{ES_DIR}/", 8)], ids=("glsl330", "glsl300es"))
def test_every_host_variant_compiles(tmp_path, pack, stride):
    """Each stage of every variant of the three families (every light structure; every material and
    texture configuration; the hybrid's spread), compiled by glslangValidator in batches (one
    process compiles many files, each on its own), so that all 152,184 take about three minutes. The
    ES files are the same text with a fixed head, so every 8th variant of each family stands for them."""
    variants = list(all_variants())
    # shaders/README.md quotes these counts.
    counts = (len(light_structure_variants()), len(material_variants()), len(hybrid_variants()), len(light_need_variants()))
    assert counts == (98528, 25744, 12128, 15784)
    assert len(set(variants)) == len(variants) == sum(counts)
    variants = variants[::stride]
    batches = [variants[i:i + 500] for i in range(0, len(variants), 500)]

    def check(indexed: tuple[int, list[ShaderVariant]]) -> str:
        number, batch = indexed
        directory = tmp_path / str(number)
        directory.mkdir()
        files = [f for i, variant in enumerate(batch) for f in _write_pair(directory, str(i), variant, pack)]
        problem = _validate_each(*files)
        shutil.rmtree(directory)
        return problem

    with ThreadPoolExecutor(max_workers=2) as pool:
        failures = [p for p in pool.map(check, enumerate(batches)) if p]
    assert failures == []


@pytest.mark.parametrize("pack", PACKS, ids=("glsl330", "glsl300es"))
def test_every_stage_interface_links(tmp_path, pack):
    """The stages of a pair agree when compiled with the same defines: link one variant for each
    distinct interface between them (which varyings and outputs exist)."""
    representatives = stage_interface_variants()
    assert len(representatives) == 332
    for i, variant in enumerate(representatives):
        assert _validate(*_write_pair(tmp_path, str(i), variant, pack)) == "", variant


def test_a_spread_of_variants_links_on_the_real_driver(ctx):
    cache = ProgramCache(ctx)
    variants = list(light_structure_variants())[::97] + list(material_variants())[::17] + list(hybrid_variants())[::17]
    for variant in variants:
        cache.get(variant)
    assert cache.compilations == len(variants)
