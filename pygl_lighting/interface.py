"""The contract between the host and the shader pack, as data. No OpenGL here.

Every name that crosses between Python and GLSL is declared here once: the knobs (``#define``s
with their defaults), the vertex attributes and their locations, the uniforms with where their
values come from, the samplers and their texture units, and the light block with its std140 byte
layout and light order. A variant's defines come from ``KNOBS``; the render plan computes exactly
the uniforms this table says a variant needs, and the renderer refuses a program whose active
interface differs from it; ``shaders/README.md``'s tables are generated from it
(``python -m pygl_lighting.interface``). The tests compile every distinct stage interface and
compare the driver's active names with these tables.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from .errors import PglError
from .float32 import gpu_float
from .knobs import KNOBS, NEEDS_COLOR, NEEDS_GLOSS, NEEDS_NORMAL, NEEDS_TEXCOORD, Derived
from .knobs import defines as defines  # the variant's #defines, where the tables are (re-exported)
from .model import MATERIAL_TERMS, Color, Material, MaterialTerm
from .shipped import regenerate
from .transforms import normal_matrix
from .variant import ShaderVariant

Predicate = Callable[[ShaderVariant], bool]


def _always(variant: ShaderVariant) -> bool:
    return True


# ---- vertex attributes -----------------------------------------------------------------------

MeshField = Literal["positions", "normals", "colors", "texcoords", "gloss"]


@dataclass(frozen=True)
class VertexAttribute:
    """An ``in`` of the vertex stage at a fixed location, fed from a field of the mesh."""

    name: str
    location: int
    glsl_type: str
    format: str  # the buffer layout, as moderngl writes it
    mesh_field: MeshField
    needed: Predicate
    condition: str  # when it is declared, as the shader's preprocessor says it
    doc: str


def _attribute(name: str, location: int, glsl_type: str, mesh_field: MeshField, when: Derived | None,
               doc: str) -> VertexAttribute:
    """An attribute declared where ``when`` holds (always without one)."""
    return VertexAttribute(name, location, glsl_type, f"{int(glsl_type[-1]) if glsl_type[-1].isdigit() else 1}f",
                           mesh_field, when.holds if when else _always, when.define if when else "always", doc)


ATTRIBUTES: tuple[VertexAttribute, ...] = (
    _attribute("a_position", 0, "vec3", "positions", None, "object-space position"),
    _attribute("a_normal", 1, "vec3", "normals", NEEDS_NORMAL, "object-space normal"),
    _attribute("a_color", 2, "vec4", "colors", NEEDS_COLOR, "vertex colour (a colour term from the vertex)"),
    _attribute("a_texcoord", 3, "vec2", "texcoords", NEEDS_TEXCOORD,
               "texture coordinates, (0, 0) at the image's bottom left"),
    _attribute("a_gloss", 4, "float", "gloss", NEEDS_GLOSS, "gloss in [0, 1], scales the shininess"),
)


# ---- uniforms -------------------------------------------------------------------------------

UniformValue = bytes | float | int | tuple[float, ...]


@dataclass(frozen=True)
class ClusterGrid:
    """The view clusters of a per-fragment light texture draw: screen tiles of ``tile_size``
    pixels square, ``counts`` = (tiles across, tiles up, depth slices), and slice k holding the
    eye-space depths z0 * exp(k / scale) to z0 * exp((k + 1) / scale), ``depths`` = (z0, scale)."""

    tile_size: int
    counts: tuple[int, int, int]
    depths: tuple[float, float]


@dataclass(frozen=True)
class DrawInputs:
    """What one draw's uniform values are computed from (matrices in float64, eye space)."""

    model_view: np.ndarray
    projection: np.ndarray
    material: Material
    back_material: Material
    global_ambient: Color  # u_light_model_ambient's value (plan.model_ambient)
    object_id: int  # the object's index + 1 (0 is the background in the coverage output)
    clusters: ClusterGrid | None = None  # per fragment with the light texture


def _clusters(d: DrawInputs) -> ClusterGrid:
    assert d.clusters is not None, "a per-fragment light texture draw has its cluster grid"
    return d.clusters


def matrix_bytes(m: np.ndarray) -> bytes:
    """A matrix as a GLSL uniform receives it: float32, column-major."""
    return np.ascontiguousarray(m.T, dtype=np.float32).tobytes()


Stage = Literal["vertex", "fragment", "lighting"]  # "lighting": the stage that evaluates the equation


@dataclass(frozen=True)
class Uniform:
    """A uniform of the pair (struct members by their full name, as the driver lists them).
    ``declared``: when the source declares it; ``needed``: when the result depends on its value
    (a driver may drop a declared member it does not read, never a needed one)."""

    name: str
    glsl_type: str
    stage: Stage
    declared: Predicate
    needed: Predicate
    value: Callable[[DrawInputs], UniformValue]
    condition: str
    doc: str
    holds: Callable[[ShaderVariant], str] | None = None  # what it holds where that depends on the knobs

    def meaning(self, variant: ShaderVariant) -> str:
        """What the host puts in this uniform for ``variant``'s program."""
        return self.doc if self.holds is None else self.holds(variant)


def _uniform(name: str, glsl_type: str, stage: Stage, needed: Predicate, value: Callable[[DrawInputs], UniformValue],
             condition: str, doc: str, holds: Callable[[ShaderVariant], str] | None = None) -> Uniform:
    """A uniform that is declared exactly where it is needed."""
    return Uniform(name, glsl_type, stage, needed, needed, value, condition, doc, holds)


# The members of pgl_MaterialParameters: (field, GLSL type, when the shader reads it).
_MATERIAL_FIELDS: tuple[tuple[str, str, Predicate, str], ...] = (
    ("emission", "vec4", lambda v: v.uses("emission"), "when PGL_USE_EMISSION"),
    ("ambient", "vec4", lambda v: v.uses("ambient") and not v.light_products,
     "when PGL_USE_AMBIENT, without PGL_LIGHT_PRODUCTS"),
    ("diffuse", "vec4", _always, "always (its alpha is the result's alpha)"),
    ("specular", "vec4", lambda v: v.uses("specular") and not v.light_products,
     "when PGL_USE_SPECULAR, without PGL_LIGHT_PRODUCTS"),
    ("shininess", "float", lambda v: v.uses("specular"), "when PGL_USE_SPECULAR"),
)


def _material_value(side: str, field: str) -> Callable[[DrawInputs], UniformValue]:
    def value(d: DrawInputs) -> UniformValue:
        v = getattr(getattr(d, side), field)
        return gpu_float(v) if field == "shininess" else tuple(v)  # the exponent as the oracle uses it
    return value


def _material_uniforms(name: str, side: str, two_sided: bool) -> tuple[Uniform, ...]:
    """The members of a pgl_MaterialParameters uniform: the struct is declared whole (the back one
    only with PGL_TWO_SIDED); each member is needed where its term is on."""
    def on_side(predicate: Predicate) -> Predicate:
        return (lambda v: v.two_sided and predicate(v)) if two_sided else predicate

    declared = "with PGL_TWO_SIDED" if two_sided else "always"
    return tuple(Uniform(f"{name}.{field}", glsl_type, "lighting", on_side(_always), on_side(predicate),
                         _material_value(side, field), f"{declared}; read {condition}",
                         f"{'n' if field == 'shininess' else 'k_' + field} of the "
                         f"{'back' if two_sided else 'front'} material")
                 for field, glsl_type, predicate, condition in _MATERIAL_FIELDS)


# The light texture's texture units: after the material maps and the modulation map (SAMPLERS).
LIGHT_TEXTURE_UNIT = len(MATERIAL_TERMS) + 1
LIGHT_LIST_UNIT = LIGHT_TEXTURE_UNIT + 1
# The light texture's layout (pgl_light_list.glsl's PGL_LIGHT_TEXELS, PGL_LIGHT_ROW, PGL_LIST_ROW):
LIGHT_TEXELS = 5  # RGBA32F texels a light: LIGHT_TEXTURE_LAYOUT
LIGHT_ROW = 320  # texels a row of the light texture: 64 lights
# The LIGHT_DTYPE field (or component) in each slot of a light's texels. Not the block's order:
# a point light's fields fill texels 0-3 (the colours' unused alphas hold the attenuation), so the
# shader fetches texel 4 only for a spotlight. Texel 0's w holds spotCosCutoff for a positional
# light and DIRECTIONAL_MARK for a directional one (no cutoff's cosine exceeds 1).
LIGHT_TEXTURE_LAYOUT: tuple[tuple[str, str, str, str], ...] = (
    ("position.x", "position.y", "position.z", "spotCosCutoff"),
    ("ambient.x", "ambient.y", "ambient.z", "constantAttenuation"),
    ("diffuse.x", "diffuse.y", "diffuse.z", "linearAttenuation"),
    ("specular.x", "specular.y", "specular.z", "quadraticAttenuation"),
    ("spotDirection.x", "spotDirection.y", "spotDirection.z", "spotExponent"),
)
DIRECTIONAL_MARK = 2.0  # texel 0's w of a directional light (pgl_light_list.glsl's PGL_DIRECTIONAL_MARK)
# The light lists (pgl_light_list.glsl's PGL_LIST_ROW): rows of 16384 entries, GL 4.1's least
# GL_MAX_TEXTURE_SIZE (llvmpipe's too), so that up to 16384 rows hold 16384^2 entries; lists of
# at most one row make a texture only as wide as they are (GL 3.3 guarantees 1024 texels).
LIST_ROW = 16384
MAX_LIST_ENTRIES = LIST_ROW * LIST_ROW
LIST_HEADER = 2  # entries a list's pair takes: its first entry and its end


def _per_fragment_texture(variant: ShaderVariant) -> bool:
    return variant.light_texture and variant.shading == "fragment"


UNIFORMS: tuple[Uniform, ...] = (
    _uniform("u_model_view", "mat4", "vertex", _always, lambda d: matrix_bytes(d.model_view), "always",
             "object -> eye space"),
    _uniform("u_projection", "mat4", "vertex", _always, lambda d: matrix_bytes(d.projection), "always",
             "eye -> clip space"),
    _uniform("u_normal_matrix", "mat3", "vertex", NEEDS_NORMAL.holds,
             lambda d: matrix_bytes(normal_matrix(d.model_view)), NEEDS_NORMAL.define,
             "inverse transpose of mat3(u_model_view)"),
    *_material_uniforms("u_material", "material", two_sided=False),
    *_material_uniforms("u_back_material", "back_material", two_sided=True),
    _uniform("u_light_model_ambient", "vec4", "lighting", lambda v: v.uses("ambient"),
             lambda d: tuple(d.global_ambient), "PGL_USE_AMBIENT",
             "a_global (GL_LIGHT_MODEL_AMBIENT); with PGL_LIGHT_PRODUCTS "
             "(a_global + the directional lights' I_a) × k_a",
             lambda v: "(a_global + the directional lights' I_a) x k_a" if v.light_products
             else "a_global (GL_LIGHT_MODEL_AMBIENT)"),
    _uniform("u_light_texture", "sampler2D", "lighting", lambda v: v.light_texture, lambda d: LIGHT_TEXTURE_UNIT,
             "PGL_LIGHT_TEXTURE", "the unit of the light texture ([layout](#light-texture-layout))"),
    _uniform("u_light_list", "isampler2D", "lighting", lambda v: v.light_texture, lambda d: LIGHT_LIST_UNIT,
             "PGL_LIGHT_TEXTURE", "the unit of the light lists ([layout](#light-texture-layout))"),
    _uniform("u_light_clusters", "ivec3", "fragment", _per_fragment_texture, lambda d: _clusters(d).counts,
             "PGL_LIGHT_TEXTURE, per fragment", "tiles across, tiles up, depth slices"),
    _uniform("u_light_tile_size", "int", "fragment", _per_fragment_texture, lambda d: _clusters(d).tile_size,
             "PGL_LIGHT_TEXTURE, per fragment", "a tile's side in pixels"),
    _uniform("u_light_depths", "vec2", "fragment", _per_fragment_texture, lambda d: _clusters(d).depths,
             "PGL_LIGHT_TEXTURE, per fragment", "(z0, s): eye-space depth z is in slice floor(s log(z / z0))"),
    _uniform("u_object_id", "int", "fragment", lambda v: v.output_id, lambda d: d.object_id, "PGL_OUTPUT_ID",
             "object index + 1, written to o_id"),
)


# ---- samplers -------------------------------------------------------------------------------

MapName = Literal["emission", "ambient", "diffuse", "specular", "shininess", "modulate"]


@dataclass(frozen=True)
class Sampler:
    """A ``sampler2D`` and the texture unit the host binds its map to."""

    name: str
    map: MapName  # a material term's map, or "modulate" (the texture environment's)
    unit: int
    stage: Stage
    needed: Predicate
    condition: str
    doc: str


def _term_sampler(unit: int, term: MaterialTerm) -> Sampler:
    use = "PGL_USE_SPECULAR" if term == "shininess" else f"PGL_USE_{term.upper()}"
    condition = f"{use} and PGL_{term.upper()}_SOURCE == PGL_FROM_TEXTURE"
    return Sampler(f"u_{term}_map", term, unit, "lighting", lambda v: v.source(term) == "texture", condition,
                   "the gloss map (red channel)" if term == "shininess" else f"the {term} map")


SAMPLERS: tuple[Sampler, ...] = (
    *(_term_sampler(unit, term) for unit, term in enumerate(MATERIAL_TERMS)),
    Sampler("u_modulate_map", "modulate", len(MATERIAL_TERMS), "fragment", lambda v: v.modulate,
            "PGL_MODULATE_TEXTURE", "the object's texture (GL_MODULATE)"),
)


# ---- the light block ------------------------------------------------------------------------

LIGHT_BLOCK = "pgl_LightBlock"  # std140, one pgl_LightSourceParameters u_light[] array
LIGHT_BLOCK_BINDING = 0
LIGHT_ORDER = ("directional", "point", "spot")  # u_light[]'s order: PGL_NUM_*_LIGHTS of each

# Mirrors pgl_LightSourceParameters (GL's gl_LightSourceParameters field names); std140 with no
# hidden padding, 96 bytes a light (the tests compare it with the driver's block size).
LIGHT_DTYPE = np.dtype(
    [
        ("ambient", "<f4", 4),
        ("diffuse", "<f4", 4),
        ("specular", "<f4", 4),
        ("position", "<f4", 4),
        ("spotDirection", "<f4", 3),
        ("spotExponent", "<f4"),
        ("spotCosCutoff", "<f4"),
        ("constantAttenuation", "<f4"),
        ("linearAttenuation", "<f4"),
        ("quadraticAttenuation", "<f4"),
    ]
)


LIGHT_FIELD_DOCS: dict[str, str] = {
    "ambient": "I_a, the light's ambient colour (alpha unused); with PGL_LIGHT_PRODUCTS I_a × k_a "
               "(0 for a directional light)",
    "diffuse": "I_d, the light's diffuse colour; with PGL_LIGHT_PRODUCTS I_d × k_d",
    "specular": "I_s, the light's specular colour; with PGL_LIGHT_PRODUCTS I_s × k_s",
    "position": "eye space; w = 0: `xyz` points towards a directional light; w = 1: a positional light's position",
    "spotDirection": "D, the cone's axis from the light, eye space, unit length (spotlights)",
    "spotExponent": "e (spotlights)",
    "spotCosCutoff": "cos(cutoff) (spotlights; exactly 0 at 90 degrees)",
    "constantAttenuation": "c0",
    "linearAttenuation": "c1",
    "quadraticAttenuation": "c2",
}


def light_block_needed(variant: ShaderVariant) -> bool:
    return variant.num_lights > 0


@dataclass(frozen=True)
class LightField:
    """What a variant's program reads of one field of ``u_light[i]`` (``read``: for which lights
    of the block, "every light", "the spotlights", "the first positional light", or None: not
    read) and what the host must put in it (``holds``, ASCII: it goes into shader comments, and the
    shipped shaders are ASCII as GLSL 3.30's character set is)."""

    name: str
    read: Callable[[ShaderVariant], str | None]
    holds: Callable[[ShaderVariant], str]


def _product(light: str, material: str) -> Callable[[ShaderVariant], str]:
    return lambda v: f"{light} x {material} (the light x material product)" if v.light_products else light


def _attenuation_read(v: ShaderVariant) -> str | None:
    if v.num_point + v.num_spot == 0 or v.light_attenuation == "none":
        return None  # every positional light then has c = (1, 0, 0)
    return "the first positional light (one for all)" if v.light_attenuation == "shared" else "the positional lights"


def _always_read(v: ShaderVariant) -> str | None:
    return "every light"


def _spot_read(v: ShaderVariant) -> str | None:
    return "the spotlights" if v.num_spot else None


def _fixed(holds: str) -> Callable[[ShaderVariant], str]:
    return lambda v: holds


LIGHT_FIELDS: tuple[LightField, ...] = (
    LightField("ambient", lambda v: "every light" if v.uses("ambient") and v.light_ambient else None,
               lambda v: "I_a x k_a for a positional light, 0 for a directional one (its I_a x k_a is in "
                         "u_light_model_ambient)" if v.light_products else "I_a"),
    LightField("diffuse", lambda v: "every light" if v.uses("diffuse") or (v.uses("specular") and v.light_one_color)
               else None,
               lambda v: "I_d, which is also I_s (one colour a light)" if v.light_one_color
               else _product("I_d", "k_d")(v)),
    LightField("specular", lambda v: "every light" if v.uses("specular") and not v.light_one_color else None,
               _product("I_s", "k_s")),
    LightField("position", _always_read, lambda v: "eye space: w = 0 the direction towards a directional light, "
                                                   "w = 1 a positional light's position"),
    *(LightField(name, _spot_read, _fixed(holds)) for name, holds in (
        ("spotDirection", "D, eye space (normalised by the shader)"), ("spotExponent", "e"),
        ("spotCosCutoff", "cos(cutoff)"))),
    *(LightField(name, _attenuation_read, _fixed(holds)) for name, holds in (
        ("constantAttenuation", "c0"), ("linearAttenuation", "c1"), ("quadraticAttenuation", "c2"))),
)


def light_order(variant: ShaderVariant) -> list[str]:
    """The type of each ``u_light[i]`` of ``variant``'s block, in order."""
    return (["directional"] * variant.num_directional + ["point"] * variant.num_point
            + ["spot"] * variant.num_spot)


# ---- a variant's whole interface ------------------------------------------------------------

@dataclass(frozen=True)
class ProgramInterface:
    """Names of a program's attributes, uniforms (samplers included) and uniform blocks."""

    attributes: frozenset[str]
    uniforms: frozenset[str]
    blocks: frozenset[str]


def is_builtin(name: str) -> bool:
    """Whether an active name a driver lists is a GL built-in input, none of the tables' (the
    per-vertex light lists read ``gl_VertexID``): no name of ours starts with ``gl_``."""
    return name.startswith("gl_")


def interface_of(variant: ShaderVariant, needed_only: bool = False) -> ProgramInterface:
    """The names the tables say ``variant``'s program declares (with ``needed_only``: the ones
    whose values the result depends on, which every driver keeps active)."""
    def wanted(u: Uniform) -> bool:
        return u.needed(variant) if needed_only else u.declared(variant)

    return ProgramInterface(
        frozenset(a.name for a in ATTRIBUTES if a.needed(variant)),
        frozenset(u.name for u in UNIFORMS if wanted(u)) | frozenset(s.name for s in SAMPLERS if s.needed(variant)),
        frozenset({LIGHT_BLOCK}) if light_block_needed(variant) else frozenset(),
    )


# ---- shaders/README.md's tables -------------------------------------------------------------

def _table(header: tuple[str, ...], rows: Sequence[tuple[object, ...]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _stage(stage: Stage) -> str:
    return "lit stage" if stage == "lighting" else stage


def _code(condition: str) -> str:
    """A condition with its macro names as code."""
    return re.sub(r"\b(PGL_\w+)", r"`\1`", condition)


def markdown_tables() -> dict[str, str]:
    """The interface tables of shaders/README.md, by section name."""
    names, fields = LIGHT_DTYPE.names, LIGHT_DTYPE.fields
    assert names is not None and fields is not None  # a structured dtype has both
    light_fields = []
    for name in names:
        kind, offset = fields[name][:2]
        light_fields.append((offset, f"`{name}`", f"`vec{kind.shape[0]}`" if kind.shape else "`float`",
                             LIGHT_FIELD_DOCS[name]))
    return {
        "knobs": _table(("define", "default", "meaning"), [(f"`{k.define}`", f"`{k.default}`", k.doc) for k in KNOBS]),
        "attributes": _table(("location", "attribute", "type", "declared when", "meaning"),
                             [(a.location, f"`{a.name}`", f"`{a.glsl_type}`", _code(a.condition), a.doc)
                              for a in ATTRIBUTES]),
        "uniforms": _table(("uniform", "type", "stage", "declared when", "value"),
                           [(f"`{u.name}`", f"`{u.glsl_type}`", _stage(u.stage), _code(u.condition), u.doc)
                            for u in UNIFORMS]
                           + [(f"`{LIGHT_BLOCK}`", "std140 uniform block", "lit stage", "any light",
                               f"`pgl_LightSourceParameters u_light[PGL_NUM_LIGHTS]`, in the order "
                               f"{', '.join(LIGHT_ORDER)} ([layout](#light-block-layout))")]),
        "samplers": _table(("unit the host uses", "sampler", "stage", "declared when", "map"),
                           [(s.unit, f"`{s.name}`", _stage(s.stage), _code(s.condition), s.doc) for s in SAMPLERS]),
        "light-block": _table(("offset", "field", "type", "meaning"), light_fields),
        "light-texture": _table(("texel", "x", "y", "z", "w"), _light_texels()),
    }


def _light_texels() -> list[tuple[object, ...]]:
    """Which LIGHT_DTYPE field each slot of a light's RGBA32F texels holds (LIGHT_TEXTURE_LAYOUT)."""
    return [(j, *(f"`{slot}`" for slot in texel)) for j, texel in enumerate(LIGHT_TEXTURE_LAYOUT)]


README = Path("shaders", "README.md")  # in the repository (shipped.checkout_dir)


def _marker(name: str, end: bool = False) -> str:
    return f"<!-- {'end' if end else 'begin'} generated: {name} (python -m pygl_lighting.interface) -->"


def with_generated_tables(text: str) -> str:
    """``text`` with each generated section (between its begin/end markers) replaced by the table."""
    for name, table in markdown_tables().items():
        begin, end = _marker(name), _marker(name, end=True)
        if begin not in text or end not in text:
            raise PglError(f"shaders/README.md: the markers of the {name!r} table are missing: {begin}")
        head, rest = text.split(begin, 1)
        _, tail = rest.split(end, 1)
        text = f"{head}{begin}\n{table}\n{end}{tail}"
    return text


def write_tables(checkout: Path) -> None:
    """Regenerate the tables of the repository ``checkout``'s shaders/README.md from this module."""
    readme = checkout / README
    readme.write_text(with_generated_tables(readme.read_text(encoding="utf-8")), encoding="utf-8")
    print(f"wrote the interface tables of {readme}", file=sys.stderr)


if __name__ == "__main__":
    sys.exit(regenerate("pygl_lighting.interface", write_tables))

