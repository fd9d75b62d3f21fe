"""``pygl-lighting export``, ``defines`` and ``shaders-dir``: what another host program is given."""

from __future__ import annotations

import json
import shutil
import subprocess
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from pygl_lighting.cli import main
from pygl_lighting.export import (
    SCENE_DATA,
    VIEW_UNIFORMS,
    ExportError,
    contract_lines,
    host_contract,
    host_plan,
    interface_json,
    web_scene,
)
from pygl_lighting.interface import LIGHT_DTYPE, LIGHT_FIELDS, defines
from pygl_lighting.plan import RenderPlan
from pygl_lighting.scene_file import load_scene
from pygl_lighting.shaders import ES_DIR, shader_dir
from pygl_lighting.variant import ShaderVariant, portable_variant

REPO = Path(__file__).resolve().parents[1]
EXAMPLE = REPO / "examples" / "lecture_material_sources.json"  # three objects, three variants, two maps
GLSLANG = shutil.which("glslangValidator")


@pytest.mark.parametrize("target", ["glsl330", "glsl300es"])
def test_export_writes_a_linkable_pair_per_variant_and_the_interface(tmp_path, capsys, target):
    assert main(["export", str(EXAMPLE), "--target", target, "-o", str(tmp_path), "--size", "160x100"]) == 0
    written = {line.removeprefix("wrote ") for line in capsys.readouterr().out.splitlines()}
    data = json.loads((tmp_path / "interface.json").read_text())
    plan = host_plan(load_scene(EXAMPLE), (160, 100))
    assert data == json.loads(json.dumps(interface_json(plan, target)))
    assert len(data["variants"]) == len({item.variant for item in plan.items}) == 3
    assert written == {str(tmp_path / f) for v in data["variants"].values() for f in v["files"].values()} | {
        str(tmp_path / "interface.json"), str(tmp_path / "README.md"), str(tmp_path / SCENE_DATA)}
    for name, variant in data["variants"].items():
        vert = (tmp_path / variant["files"]["vert"]).read_text()
        assert vert.startswith("#version 300 es\n" if target == "glsl300es" else "#version 330 core\n")
        assert all(f"#define {key} {value}\n" in vert for key, value in variant["defines"].items()), name
        if GLSLANG:
            files = [str(tmp_path / variant["files"][s]) for s in ("vert", "frag")]
            result = subprocess.run([GLSLANG, "-l", *files], capture_output=True, text=True)
            assert result.returncode == 0, result.stdout
    # Each object's values are the plan's: the light block field by field, every uniform.
    for obj, item in zip(data["objects"], plan.items):
        block = np.frombuffer(item.lights, LIGHT_DTYPE)
        assert [light["position"] for light in obj["lights"]] == block["position"].tolist()
        assert set(obj["uniforms"]) == {name for name, _ in item.uniforms}
    layout = data["light_block"]
    assert layout["stride"] == 96 and [f["offset"] for f in layout["fields"]][:5] == [0, 16, 32, 48, 64]


def test_es_export_names_the_primitive_id_attribute_where_the_coverage_is_on():
    plan = host_plan(load_scene(EXAMPLE), (160, 100), ids=True)
    es = interface_json(plan, "glsl300es")["variants"]["variant0"]["attributes"]
    desktop = interface_json(plan, "glsl330")["variants"]["variant0"]["attributes"]
    assert [a["name"] for a in es] == [a["name"] for a in desktop] + ["a_primitive_id"]
    assert es[-1]["location"] == 5


def printed_defines(out: str, name: str) -> dict[str, str]:
    """The ``#define``s ``defines`` printed under object ``name``."""
    lines = out.split(f"\n{name}:\n", 1)[1].splitlines()
    block = lines[:next((i for i, line in enumerate(lines) if not line.startswith("  ")), len(lines))]
    return dict(line.split()[1:3] for line in block if line.startswith("  #define "))


@pytest.mark.parametrize("form", ["portable", "tuned"])
def test_defines_prints_each_objects_defines_and_what_the_host_fills(capsys, form):
    assert main(["defines", str(EXAMPLE), *([] if form == "portable" else ["--form", form])]) == 0
    out = capsys.readouterr().out
    for item in host_plan(load_scene(EXAMPLE), (960, 540), form=form).items:
        block = out.split(f"\n{item.name}:\n", 1)[1]
        for key, value in defines(item.variant).items():
            assert f"  #define {key} {value}\n" in block
        assert "\n".join(f"  {line}" for line in contract_lines(item.variant)) in block


def test_the_default_defines_are_the_portable_form(capsys):
    assert main(["defines"]) == 0
    out = capsys.readouterr().out
    scene = load_scene()
    for obj in scene.objects:
        expected = {key: str(value) for key, value in defines(portable_variant(scene, obj)).items()}
        assert printed_defines(out, obj.name) == expected
    assert "PGL_LIGHT_PRODUCTS 1" not in out and "read for every light: I_d\n" in out


def readme_host_plan(plan: RenderPlan, variants: list[ShaderVariant]) -> RenderPlan:
    """``plan``'s block and uniforms (as shaders/README.md says to fill them, for the portable
    plan) drawn with the programs of ``variants``: a host that pasted those defines."""
    return replace(plan, items=tuple(replace(item, variant=v) for item, v in zip(plan.items, variants)))


def test_portable_defines_with_the_readme_block_draw_what_render_draws(renderer):
    """A host that fills the block with each light's own values (shaders/README.md) draws the
    scene right with the portable defines, and wrong with the tuned ones (products: the issue's
    134 LSB), which is why ``defines`` prints the portable form unless told otherwise."""
    scene, size = load_scene(), (96, 64)
    rendered = renderer.render(scene, size, "f1").color.astype(int)
    readme = host_plan(scene, size, form="portable")
    portable = [item.variant for item in readme.items]
    tuned = [item.variant for item in host_plan(scene, size).items]
    assert [item.name for item in readme.items] == [item.name for item in host_plan(scene, size).items]
    assert any(v.light_products for v in tuned) and not any(v.light_products for v in portable)
    drawn = renderer.render_plan(replace(readme_host_plan(readme, portable), dtype="f1")).color.astype(int)
    assert np.abs(drawn - rendered).max() <= 1
    wrong = renderer.render_plan(replace(readme_host_plan(readme, tuned), dtype="f1")).color.astype(int)
    assert np.abs(wrong - rendered).max() > 100


def test_the_host_contract_follows_the_knobs():
    products = ShaderVariant(light_products=True, light_one_color=None)
    general = ShaderVariant()
    fields = {f["name"]: f for f in host_contract(products)["light_block"]["fields"]}
    assert "I_d x k_d" in fields["diffuse"]["holds"] and "0 for a directional" in fields["ambient"]["holds"]
    assert {f["name"]: f["holds"] for f in host_contract(general)["light_block"]["fields"]}["diffuse"] == "I_d"
    uniforms = {u["name"]: u["holds"] for u in host_contract(products)["uniforms"]}
    assert "u_material.ambient" not in uniforms and "x k_a" in uniforms["u_light_model_ambient"]
    shared = host_contract(ShaderVariant(num_point=2, light_attenuation="shared"))["light_block"]
    assert {f["name"]: f["read_for"] for f in shared["fields"]}["linearAttenuation"].startswith("the first")
    assert shared["lights"] == ["directional", "point", "point"]
    assert [f.name for f in LIGHT_FIELDS] == list(LIGHT_DTYPE.names or ())


def test_shaders_dir_prints_the_pack_with_both_targets(capsys):
    assert main(["shaders-dir"]) == 0
    folder = Path(capsys.readouterr().out.strip())
    assert folder == shader_dir()
    assert (folder / "pgl_per_fragment.frag").is_file() and (folder / ES_DIR / "pgl_per_fragment.frag").is_file()


def test_export_into_a_file_is_a_one_line_error(tmp_path, capsys):
    (tmp_path / "afile").write_text("x")
    assert main(["export", "-o", str(tmp_path / "afile")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "afile" in err and "is not a folder" in err


def test_web_scene_leaves_the_view_to_the_page_and_keeps_every_light():
    scene = load_scene()
    data = web_scene(scene, (160, 100))
    assert sorted(o["name"] for o in data["objects"]) == sorted(o.name for o in scene.objects)  # none culled
    for obj in data["objects"]:
        assert not set(obj["uniforms"]) & set(VIEW_UNIFORMS)
        assert obj["defines"]["PGL_OUTPUT_ID"] == 1
        assert len(obj["lights"]) == obj["defines"]["PGL_NUM_DIRECTIONAL_LIGHTS"] + \
            obj["defines"]["PGL_NUM_POINT_LIGHTS"] + obj["defines"]["PGL_NUM_SPOT_LIGHTS"]
        positions = next(a for a in obj["attributes"] if a["name"] == "a_position")
        assert positions["components"] == 3


def test_web_scene_refuses_a_border_wrap_webgl_lacks(tmp_path):
    data = json.loads(EXAMPLE.read_text())
    for obj in data["objects"]:
        if "texture" in obj:
            obj["texture"]["wrap"] = ["border", "repeat"]
    shutil.copytree(REPO / "examples", tmp_path, dirs_exist_ok=True)  # the mesh and map it reads
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ExportError, match=r"textured torus.*WebGL2 has no 'border' wrap"):
        web_scene(load_scene(path), (160, 100))


def test_scene_data_states_its_matrix_order_and_what_a_lights_spot_fields_hold():
    scene = load_scene(REPO / "examples" / "gl21_spotlights.json")
    data = web_scene(scene, (160, 100))
    assert data["matrix_order"].startswith("column-major")
    for obj, scene_obj in zip(data["objects"], (scene.objects[item.object_index] for item in
                                                 host_plan(scene, (160, 100), ids=True).items)):
        assert obj["model"][12:15] == list(scene_obj.transform.translate)  # column-major: the translation last
    lights = [light for obj in data["objects"] for light in obj["lights"]]
    assert {light["fields"]["spotCosCutoff"] for light in lights if light["type"] == "directional"} == {-1.0}
    assert "spotCosCutoff -1" in data["lights_note"]
