"""A scene's shaders and their contract, written out for someone else's host program. No OpenGL here.

``export_scene`` writes, for every variant the scene's render plan uses, the flattened shader
pair of a target (desktop GLSL 3.30 or GLSL ES 3.00) with the variant's ``#define``s written in,
an ``interface.json`` (attributes with locations, each object's uniform values, the light block's
byte layout and each object's lights, samplers with units and maps) and a short ``README.md``.
Everything comes from the render plan (``plan.plan_render``) and the interface tables
(``interface``), so an exported scene is exactly what ``pygl-lighting render`` draws.
"""

from __future__ import annotations

import base64
import json
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from .errors import PglError
from .geometry import build_mesh, require
from .interface import (
    LIGHT_BLOCK,
    LIGHT_BLOCK_BINDING,
    LIGHT_DTYPE,
    LIGHT_FIELDS,
    LIGHT_ORDER,
    SAMPLERS,
    UNIFORMS,
    UniformValue,
    defines,
    light_order,
)
from .model import MAX_LIGHTS, Light, MeshPart, Scene, TextureMap
from .plan import DrawItem, RenderPlan, plan_render
from .shaders import (
    ES_DIR,
    ES_PRIMITIVE_ID_ATTRIBUTE,
    ES_PRIMITIVE_ID_LOCATION,
    SHADER_PAIRS,
    read_shader,
    with_defines,
)
from .strip import strip_shader
from .textures import load_texture
from .transforms import model_matrix
from .variant import ShaderVariant, active_lights

Target = Literal["glsl330", "glsl300es"]
# Which knobs: "portable", the general contract (shaders/README.md: every light and term, each
# light's own values); "tuned", the render plan's (what `render` draws, tuned for llvmpipe).
Form = Literal["portable", "tuned"]
TARGET_DIRS: dict[Target, str] = {"glsl330": "", "glsl300es": f"{ES_DIR}/"}  # where each pack's pairs are
INTERFACE_FORMAT = "pygl-lighting-interface/1"
SCENE_DATA = "scene_data.json"  # what the example hosts (examples/hosts/) draw from


class ExportError(PglError):
    """An export that cannot be written."""


def variant_names(plan: RenderPlan) -> dict[ShaderVariant, str]:
    """A file stem for each distinct variant of ``plan``, in draw order: ``variant0``, ``variant1``..."""
    names: dict[ShaderVariant, str] = {}
    for item in plan.items:
        names.setdefault(item.variant, f"variant{len(names)}")
    return names


def shader_pair(variant: ShaderVariant, target: Target, strip: bool = False) -> dict[str, str]:
    """The pair's text with ``variant``'s defines written in, and what the host must fill for them
    (``contract_lines``), by file suffix ("vert", "frag"); with ``strip``, preprocessed for this
    variant alone (``strip.strip_shader``)."""
    pair = {}
    for name in SHADER_PAIRS[variant.shading]:
        source = read_shader(TARGET_DIRS[target] + name)
        if strip:
            note = (f"// shaders/{TARGET_DIRS[target]}{name} for one variant, made by `pygl-lighting export --strip`: "
                    "its #if branches resolved for these knobs, what it does not use removed.")
            header = [note, *contract_lines(variant)]
            text = strip_shader(with_defines(source, defines(variant), name), name, header)
        else:
            text = with_defines(source, defines(variant), name, contract_lines(variant))
        pair[name.rsplit(".", 1)[1]] = text
    return pair


def uniform_json(value: UniformValue) -> Any:
    """A uniform value as JSON: matrices (float32 bytes) as their column-major floats."""
    if isinstance(value, bytes):
        return np.frombuffer(value, np.float32).tolist()
    return list(value) if isinstance(value, tuple) else value


_LIGHT_FIELDS: Mapping[str, tuple[Any, ...]] = LIGHT_DTYPE.fields or {}  # structured: never None


def light_block_layout() -> dict[str, Any]:
    """The std140 light block: its name, binding, the array stride, and each field's byte offset."""
    fields = []
    for name, (kind, offset, *_) in _LIGHT_FIELDS.items():
        components = kind.shape[0] if kind.shape else 1
        fields.append({"name": name, "offset": offset, "type": f"vec{components}" if components > 1 else "float",
                       "components": components})
    return {"block": LIGHT_BLOCK, "layout": "std140", "binding": LIGHT_BLOCK_BINDING, "array": "u_light",
            "stride": LIGHT_DTYPE.itemsize, "order": list(LIGHT_ORDER), "fields": fields}


def host_contract(variant: ShaderVariant) -> dict[str, Any]:
    """What a host must fill for ``variant``'s program, from the interface tables: the light
    block (its lights' types in order; each field's offset, which lights' the program reads, and
    what it must hold under these knobs), or the light texture; every uniform the result depends
    on, with what it holds; the samplers and their units."""
    layout = light_block_layout()
    offsets = {f["name"]: f for f in layout["fields"]}
    block = None
    if variant.num_lights:
        block = {"block": LIGHT_BLOCK, "binding": LIGHT_BLOCK_BINDING, "stride": layout["stride"],
                 "lights": light_order(variant),
                 "fields": [{"name": f.name, "offset": offsets[f.name]["offset"], "type": offsets[f.name]["type"],
                             "read_for": f.read(variant), "holds": f.holds(variant)} for f in LIGHT_FIELDS]}
    return {"light_block": block, "light_texture": variant.light_texture,
            "uniforms": [{"name": u.name, "type": u.glsl_type, "holds": _plain(u.meaning(variant))}
                         for u in UNIFORMS if u.needed(variant)],
            "samplers": [{"name": s.name, "unit": s.unit, "map": s.map} for s in SAMPLERS if s.needed(variant)]}


def _plain(doc: str) -> str:
    """A table's doc without its Markdown: a link to a README section as the section's name."""
    return re.sub(r"\[([^]]+)\]\(#[^)]*\)", r"\1 in the shader pack's README", doc)


def contract_lines(variant: ShaderVariant) -> list[str]:
    """``host_contract`` as GLSL comment lines, to paste beside the defines."""
    contract = host_contract(variant)
    lines = []
    if block := contract["light_block"]:
        lights = ", ".join(f"u_light[{i}] {kind}" for i, kind in enumerate(block["lights"]))
        lines.append(f"// {block['block']} (std140, binding {block['binding']}), {block['stride']} bytes a light: "
                     f"{lights}")
        for f in block["fields"]:
            read = f"read for {f['read_for']}" if f["read_for"] else "not read"
            lines.append(f"//   {f['offset']:>2} {f['type']:<5} {f['name']:<21} {read}: {f['holds']}")
    elif contract["light_texture"]:
        lines.append("// the lights: u_light_texture and u_light_list (shaders/README.md, Light texture layout)")
    else:
        lines.append("// no lights: the program has no light block")
    lines.append("// uniforms:")
    lines += [f"//   {u['type']:<5} {u['name']:<26} {u['holds']}" for u in contract["uniforms"]]
    lines += [f"//   unit {s['unit']} {s['name']:<21} the {s['map']} map" for s in contract["samplers"]]
    return lines


def lights_json(lights: bytes) -> list[dict[str, Any]]:
    """A draw's light block bytes as one dict of field values per light (eye space)."""
    block = np.frombuffer(lights, LIGHT_DTYPE)
    return [{name: np.asarray(light[name]).tolist() for name in _LIGHT_FIELDS} for light in block]


def attributes_json(variant: ShaderVariant, item: DrawItem, target: Target) -> list[dict[str, Any]]:
    """The vertex attributes the variant reads, with locations and the mesh field that feeds them."""
    rows = [{"name": a.name, "location": a.location, "type": a.glsl_type, "mesh_field": a.mesh_field}
            for a in item.attributes]
    if target == "glsl300es" and variant.output_id:
        rows.append({"name": ES_PRIMITIVE_ID_ATTRIBUTE, "location": ES_PRIMITIVE_ID_LOCATION, "type": "int",
                     "mesh_field": "the triangle's index, at each of its three vertices (a de-indexed mesh)"})
    return rows


def _maps_json(item: DrawItem) -> list[dict[str, Any]]:
    sampler_of = {s.unit: s for s in SAMPLERS}
    return [{"unit": unit, "sampler": sampler_of[unit].name, "path": str(texture.path), "filter": texture.filter,
             "wrap": list(texture.wrap), "border_color": list(texture.border_color)} for unit, texture in item.maps]


def interface_json(plan: RenderPlan, target: Target) -> dict[str, Any]:
    """What a host needs to draw ``plan`` with the exported pairs, as JSON-ready data."""
    names = variant_names(plan)
    first_item = {item.variant: item for item in reversed(plan.items)}
    variants = {}
    for variant, name in names.items():
        item = first_item[variant]
        variants[name] = {
            "shading": variant.shading,
            "files": {suffix: f"{name}.{suffix}" for suffix in ("vert", "frag")},
            "defines": defines(variant),
            "attributes": attributes_json(variant, item, target),
            "uniforms": [uniform for uniform, _ in item.uniforms if uniform not in {s.name for s in SAMPLERS}],
            "samplers": [{"name": s.name, "unit": s.unit, "map": s.map} for s in SAMPLERS if s.needed(variant)],
            "light_block": bool(item.lights),
            "host_fills": host_contract(variant),
        }
    objects = [{"name": item.name, "object_index": item.object_index, "variant": names[item.variant],
                "cull_back_faces": item.cull_back_faces,
                "uniforms": {name: uniform_json(value) for name, value in item.uniforms},
                "lights": lights_json(item.lights), "maps": _maps_json(item)} for item in plan.items]
    return {"format": INTERFACE_FORMAT, "target": target, "size": list(plan.size),
            "background": list(plan.background), "coordinate_space": "eye space: lights are already moved there "
            "by the view matrix; u_model_view is view x model", "matrix_order": MATRIX_ORDER,
            "light_block": light_block_layout(),
            "variants": variants, "objects": objects}


FORM_NOTES: dict[Form, str] = {
    "portable": "Its knobs are the portable form, the general contract of the shader pack's README: every light "
                "of the scene and every term, each light's own colours and attenuation. Fill the block and the "
                "uniforms with the scene's values, as that README says.",
    "tuned": "Its knobs are the tuned form, what `pygl-lighting render` draws (tuned for llvmpipe): they may "
             "change what the light block and the uniforms hold (e.g. `PGL_LIGHT_PRODUCTS 1`: light x material "
             "products), so fill them with the values this export gives, or export with `--form portable` to "
             "fill them yourself as the shader pack's README says.",
}


def _readme(scene: Scene, plan: RenderPlan, target: Target, form: Form, strip: bool) -> str:
    names = variant_names(plan)
    pairs = ("Each `variantN.vert`/`.frag` pair is preprocessed for its variant alone (`--strip`): no `#if` is "
             "left, nor any function, struct, uniform or `#define` it does not use; after `#version` come comments"
             if strip else "Each `variantN.vert`/`.frag` pair is standalone, its `#define`s written in after "
             "`#version`, followed by comments")
    lines = [f"# Shaders for {scene.source}", "",
             f"Exported by `pygl-lighting export --target {target} --form {form}{' --strip' * strip}` for a "
             f"{plan.size[0]}x{plan.size[1]} view.",
             f"{pairs} saying what the host must fill: the light block's lights and, field by field, "
             "what each holds under these knobs, and the uniforms (also `host_fills` in `interface.json`).",
             FORM_NOTES[form],
             "`interface.json` lists, per variant, the attributes (location, mesh field), uniforms, samplers "
             "(texture unit) and whether it reads the light block; per object, every uniform's value "
             "(matrices column-major), its lights as the std140 block's fields (eye space) and its maps.",
             f"`{SCENE_DATA}` has what the example hosts (examples/hosts/ in pygl_lighting's repository) draw: "
             "each object's de-indexed vertex attributes (base64 float32), model matrix, world-space lights, "
             "map texels, and the camera.",
             "", "| object | variant | shading |", "|---|---|---|"]
    lines += [f"| {item.name} | {names[item.variant]} | {item.variant.shading} |" for item in plan.items]
    if target == "glsl300es":
        lines += ["", f"GLSL ES has no gl_PrimitiveID: where `PGL_OUTPUT_ID` is 1, feed `{ES_PRIMITIVE_ID_ATTRIBUTE}` "
                  f"(int, location {ES_PRIMITIVE_ID_LOCATION}) the triangle's index on a de-indexed mesh."]
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class Export:
    """The files ``export_scene`` wrote."""

    files: tuple[Path, ...]


def export_scene(scene: Scene, target: Target, out: Path, size: tuple[int, int], form: Form = "tuned",
                 strip: bool = False) -> Export:
    """Write the scene's shader pairs, ``interface.json`` and ``README.md`` into folder ``out``,
    with the knobs of ``form``; with ``strip`` each pair preprocessed for its variant alone."""
    if out.exists() and not out.is_dir():
        raise ExportError(f"-o: {out}: is not a folder")
    plan = host_plan(scene, size, form=form)
    names = variant_names(plan)
    texts = {f"{name}.{suffix}": text for variant, name in names.items()
             for suffix, text in shader_pair(variant, target, strip).items()}
    texts["interface.json"] = json.dumps(interface_json(plan, target), indent=1) + "\n"
    files = {variant: {suffix: f"{name}.{suffix}" for suffix in ("vert", "frag")} for variant, name in names.items()}
    texts[SCENE_DATA] = json.dumps(scene_data(scene, plan, target, files)) + "\n"
    texts["README.md"] = _readme(scene, plan, target, form, strip)
    written = []
    try:
        out.mkdir(parents=True, exist_ok=True)
        for file_name, text in texts.items():
            (out / file_name).write_text(text, encoding="utf-8")
            written.append(out / file_name)
    except OSError as exc:
        raise ExportError(f"-o: {out}: cannot write ({exc.strerror or exc})") from None
    return Export(tuple(written))


def variants_by_object(scene: Scene, size: tuple[int, int], form: Form) -> list[tuple[str, ShaderVariant]]:
    """Each object's name and the variant of ``form`` its pair is compiled as, in draw order."""
    return [(item.name, item.variant) for item in host_plan(scene, size, form=form).items]


# ---- scene data: what a host draws from (the WebGL2 page, examples/hosts/) -------------------

SCENE_DATA_FORMAT = "pygl-lighting-scene-data/1"
# The uniforms the page computes itself from the camera it orbits (all others come from the plan).
VIEW_UNIFORMS = ("u_model_view", "u_projection", "u_normal_matrix")
# The GL names of the wraps; WebGL2 (ES 3.0) has no CLAMP_TO_BORDER.
_GL_WRAPS = {"repeat": "REPEAT", "clamp": "CLAMP_TO_EDGE", "mirror": "MIRRORED_REPEAT", "border": "CLAMP_TO_BORDER"}


MATRIX_ORDER = ("column-major: a matrix is its columns one after another (16 floats a mat4, 9 a mat3), as "
                "glUniformMatrix*fv reads them with transpose = GL_FALSE")
LIGHTS_NOTE = ("each light's 'vector' (the direction towards a directional light, a positional light's position) "
               "and 'spot_direction' are world space: the host moves them to eye space with the view matrix; "
               "'fields' holds the block's other fields. A light without a cone (a point light or a directional "
               "one) has spotCosCutoff -1 (cos 180 degrees) and the scene's spot_direction and spotExponent "
               "(default (0, 0, -1) and 0; 'fields' has the direction in eye space), none of which a shader reads: "
               "only the spotlights, the block's last PGL_NUM_SPOT_LIGHTS, do")


def _base64(array: np.ndarray, dtype: str) -> str:
    return base64.b64encode(np.ascontiguousarray(array, dtype).tobytes()).decode("ascii")


def _web_attributes(item: DrawItem) -> list[dict[str, Any]]:
    """The attributes' data de-indexed (three vertices a triangle), as the ES coverage id needs."""
    mesh = build_mesh(item.mesh)
    corners = mesh.indices.reshape(-1)
    rows = []
    for a in item.attributes:
        if a.mesh_field in ("positions", "normals"):
            values = getattr(mesh, a.mesh_field)
        else:
            values = require(item.mesh, a.mesh_field, f"object {item.name!r}'s material")
        values = np.asarray(values, np.float64).reshape(len(mesh.positions), -1)[corners]
        rows.append({"name": a.name, "location": a.location, "components": values.shape[1],
                     "data": _base64(values, "<f4")})
    return rows


def _web_map(unit: int, texture: TextureMap, target: Target, where: str) -> dict[str, Any]:
    """A map as float32 RGBA texels (row 0 the image's bottom row, as the host uploads them) and
    its GL filter and wraps."""
    if target == "glsl300es" and "border" in texture.wrap:
        raise ExportError(f"{where}: {texture.path}: WebGL2 has no 'border' wrap (no CLAMP_TO_BORDER)")
    texels = load_texture(texture.path)
    return {"unit": unit, "width": texels.shape[1], "height": texels.shape[0], "texels": _base64(texels, "<f4"),
            "filter": "NEAREST" if texture.filter == "nearest" else "LINEAR",
            "wrap": [_GL_WRAPS[wrap] for wrap in texture.wrap], "border_color": list(texture.border_color)}


def _web_light(light: Light, fields: dict[str, Any]) -> dict[str, Any]:
    """A light's view-independent block fields, and its world-space vectors for the page to move to eye space."""
    return {"type": light.type, "vector": list(light.vector), "spot_direction": list(light.spot_direction),
            "fields": fields}


def host_plan(scene: Scene, size: tuple[int, int], ids: bool = False, form: Form = "tuned") -> RenderPlan:
    """The plan another host draws from: no light or object culled (its camera may move, and it
    knows nothing of our culling), so every object is there with every light that can light it
    (``form`` "portable": every light of the scene, with the general contract's knobs); back faces
    are culled where they are hidden from the scene's camera, as ``render`` does.
    ExportError for an object drawn from a part of a mesh (the error budget's split: not a scene's)."""
    for n, obj in enumerate(scene.objects):
        if isinstance(obj.mesh, MeshPart):
            raise ExportError(f"objects[{n}] {obj.name!r}: its mesh is a part of another (the error budget's "
                              "split); export the scene as written, not the budget's render of it")
    return plan_render(scene, size, ids=ids, light_epsilon=0.0, cull_outside_view=False, portable=form == "portable")


def scene_data(scene: Scene, plan: RenderPlan, target: Target, shader_files: dict[ShaderVariant, dict[str, str]]
               ) -> dict[str, Any]:
    """What a host draws ``plan`` from: per object its pair's files (``shader_files``, by suffix)
    and defines, its uniforms less ``VIEW_UNIFORMS``, model matrix, lights (world-space vectors and
    the other block fields) and de-indexed attributes; the scene's camera and background."""
    objects = []
    for item in plan.items:
        obj = scene.objects[item.object_index]
        where = f"{scene.source}: object {item.name!r}"
        if item.variant.light_texture:  # the page and the example hosts feed the light block only
            raise ExportError(f"{where}: {len(active_lights(scene, obj))} lights can light it; exported hosts "
                              f"feed the light block, at most {MAX_LIGHTS} lights an object")
        objects.append({
            "name": item.name,
            "shaders": shader_files[item.variant],
            "defines": defines(item.variant),
            "model": model_matrix(obj.transform).T.reshape(-1).tolist(),  # column-major, float64
            "uniforms": {name: uniform_json(value) for name, value in item.uniforms if name not in VIEW_UNIFORMS},
            "view_uniforms": [name for name, _ in item.uniforms if name in VIEW_UNIFORMS],
            "lights": [_web_light(light, fields)
                       for light, fields in zip(active_lights(scene, obj), lights_json(item.lights))],
            "attributes": _web_attributes(item),
            "primitive_id_location": ES_PRIMITIVE_ID_LOCATION if target == "glsl300es" else None,
            "maps": [_web_map(unit, texture, target, where) for unit, texture in item.maps],
            "cull_back_faces": item.cull_back_faces,
        })
    camera = scene.camera
    return {"format": SCENE_DATA_FORMAT, "target": target, "source": scene.source,
            "matrix_order": MATRIX_ORDER, "lights_note": LIGHTS_NOTE, "background": list(scene.background),
            "camera": {"eye": list(camera.eye), "target": list(camera.target), "up": list(camera.up),
                       "fov_y_deg": camera.fov_y_deg, "near": camera.near, "far": camera.far},
            "light_block": light_block_layout(), "objects": objects}


def web_scene(scene: Scene, size: tuple[int, int]) -> dict[str, Any]:
    """What the WebGL2 page draws ``scene`` from: ``scene_data`` with the pack's ES pairs (the page
    writes the defines in) and the coverage output on, so a test can check the page's image."""
    plan = host_plan(scene, size, ids=True)
    files = {item.variant: {name.rsplit(".", 1)[1]: f"{ES_DIR}/{name}" for name in SHADER_PAIRS[item.variant.shading]}
             for item in plan.items}
    return scene_data(scene, plan, "glsl300es", files)
