"""The shader pack's ``#define``s, declared once: the knobs (a default, the values allowed, a
variant's value), the named constants they take, the rules between knobs, and the conditions derived
from them. No OpenGL here.

``shaders/src/pgl_config.glsl`` is generated from these tables (``python -m pygl_lighting.shaders``),
and every condition is an expression that both evaluates in Python, as the GLSL preprocessor
evaluates it on the same defines, and writes itself out as the GLSL macro: the host's predicate
(``holds``), the shader's ``#if`` and the README's "declared when" column are one declaration.
"""

from __future__ import annotations

import textwrap
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from functools import cached_property

from .model import MATERIAL_TERMS, MaterialTerm
from .variant import COLOR_TERMS, ShaderVariant, SourceKind

DefineValue = int | str


# ---- expressions of the preprocessor --------------------------------------------------------

Evaluate = Callable[[ShaderVariant], int]  # an expression's value on a variant's defines


class Expr:
    """A ``#if`` expression over macros: ``function()`` computes it on a variant's defines as the
    preprocessor does (C's integer arithmetic, 1 for true); ``glsl()`` is its text."""

    def function(self) -> Evaluate:
        raise NotImplementedError

    def glsl(self) -> str:
        raise NotImplementedError


@dataclass(frozen=True)
class Macro(Expr):
    name: str

    def function(self) -> Evaluate:
        return _macro_function(self.name)

    def glsl(self) -> str:
        return self.name


@dataclass(frozen=True)
class Number(Expr):
    number: int

    def function(self) -> Evaluate:
        return lambda variant: self.number

    def glsl(self) -> str:
        return str(self.number)


_OPERATORS: dict[str, Callable[[int, int], int]] = {
    "==": lambda a, b: int(a == b), "!=": lambda a, b: int(a != b), "<": lambda a, b: int(a < b),
    ">": lambda a, b: int(a > b), "<=": lambda a, b: int(a <= b), ">=": lambda a, b: int(a >= b),
    "+": lambda a, b: a + b,
}


@dataclass(frozen=True)
class Operation(Expr):
    """``a op b op c ...``, left to right: ``||`` and ``&&`` (short-circuit, 0 or 1), a comparison
    of two operands, or a sum."""

    operator: str
    operands: tuple[Expr, ...]

    def function(self) -> Evaluate:
        parts = [o.function() for o in self.operands]
        if self.operator == "||":
            return lambda variant: int(any(part(variant) for part in parts))
        if self.operator == "&&":
            return lambda variant: int(all(part(variant) for part in parts))
        apply = _OPERATORS[self.operator]

        def evaluate(variant: ShaderVariant) -> int:
            result = parts[0](variant)
            for part in parts[1:]:
                result = apply(result, part(variant))
            return result
        return evaluate

    def glsl(self) -> str:
        return "(" + f" {self.operator} ".join(o.glsl() for o in self.operands) + ")"


@dataclass(frozen=True)
class Not(Expr):
    operand: Expr

    def function(self) -> Evaluate:
        operand = self.operand.function()
        return lambda variant: int(not operand(variant))

    def glsl(self) -> str:
        return f"!{self.operand.glsl()}"


@dataclass(frozen=True)
class TermFrom(Expr):
    """Whether material ``term`` is on and comes from ``source``: the function-like macro
    ``PGL_<TERM>_FROM(source)`` (shininess is on with the specular term)."""

    term: MaterialTerm
    source: SourceKind

    def function(self) -> Evaluate:
        return _term_from(self.term, SOURCE_DEFINES[self.source]).function()

    def glsl(self) -> str:
        return f"PGL_{self.term.upper()}_FROM({SOURCE_DEFINES[self.source]})"


Operand = Expr | str | int


def _expr(e: Operand) -> Expr:
    return e if isinstance(e, Expr) else Number(e) if isinstance(e, int) else Macro(e)


def any_of(*operands: Operand) -> Expr:
    return Operation("||", tuple(map(_expr, operands)))


def all_of(*operands: Operand) -> Expr:
    return Operation("&&", tuple(map(_expr, operands)))


def compare(a: Operand, operator: str, b: Operand) -> Expr:
    return Operation(operator, (_expr(a), _expr(b)))


def one_of(macro: str, values: tuple[DefineValue, ...]) -> Expr:
    """Whether ``macro`` is one of ``values`` (numbers, or names of constants)."""
    return any_of(*(compare(macro, "==", v) for v in values))


def _use(term: MaterialTerm) -> str:
    return "PGL_USE_SPECULAR" if term == "shininess" else f"PGL_USE_{term.upper()}"


def _term_from(term: MaterialTerm, source: str) -> Expr:
    return all_of(_use(term), compare(f"PGL_{term.upper()}_SOURCE", "==", source))


# ---- the knobs ------------------------------------------------------------------------------

SOURCE_DEFINES: dict[SourceKind, str] = {"object": "PGL_FROM_OBJECT", "vertex": "PGL_FROM_VERTEX",
                                         "texture": "PGL_FROM_TEXTURE"}


@dataclass(frozen=True)
class Constant:
    """A named value a knob takes (``#define PGL_PHONG 1``)."""

    define: str
    value: int
    doc: str


CONSTANTS: tuple[Constant, ...] = (
    Constant("PGL_PHONG", 1, "PGL_SPECULAR_MODEL: (R·V)^n"),
    Constant("PGL_BLINN_PHONG", 2, "PGL_SPECULAR_MODEL: (N·H)^n"),
    Constant("PGL_FROM_OBJECT", 0, "a material term's source: u_material's constant alone"),
    Constant("PGL_FROM_VERTEX", 1, "a material term's source: the constant times the vertex colour (gloss)"),
    Constant("PGL_FROM_TEXTURE", 2, "a material term's source: the constant times its map's texel"),
    # The terms a stage's pgl_lighting sums (PGL_STAGE_TERMS, which each stage that includes
    # pgl_lighting.glsl defines, not a knob).
    Constant("PGL_ALL_TERMS", 0, "PGL_STAGE_TERMS: every term"),
    Constant("PGL_GOURAUD_TERMS", 1, "PGL_STAGE_TERMS: emission, ambient and diffuse (the hybrid's vertex stage)"),
    Constant("PGL_SPECULAR_TERMS", 2, "PGL_STAGE_TERMS: the specular term alone, kept apart (the hybrid's fragment "
                                      "stage)"),
)


@dataclass(frozen=True)
class Knob:
    """A ``#define`` of the shader pack: its default in ``pgl_config.glsl``, the values it may take
    (an ``#error`` otherwise), its value for a variant, and what it means."""

    define: str
    default: DefineValue
    allowed: tuple[DefineValue, ...]
    value: Callable[[ShaderVariant], DefineValue]
    doc: str


_BOOLEAN = (0, 1)
_SOURCES = tuple(SOURCE_DEFINES.values())
_COUNTS = tuple(range(9))
# PGL_LIGHT_ATTENUATION's value for each way of reading the attenuation (variant.AttenuationRead).
_ATTENUATION_DEFINES = {"none": 0, "each": 1, "shared": 2}


def _source_knob(term: MaterialTerm) -> Knob:
    return Knob(f"PGL_{term.upper()}_SOURCE", "PGL_FROM_OBJECT", _SOURCES,
                lambda v: SOURCE_DEFINES[v.source(term) or "object"],
                f"where {term} comes from: `PGL_FROM_OBJECT` (0), `u_material`'s constant; `PGL_FROM_VERTEX` (1), "
                + ("× `a_gloss`" if term == "shininess" else "× `a_color`")
                + f"; `PGL_FROM_TEXTURE` (2), × the texel of `u_{term}_map`"
                + (" (red channel)" if term == "shininess" else ""))


def _use_knob(term: MaterialTerm) -> Knob:
    return Knob(f"PGL_USE_{term.upper()}", 1, _BOOLEAN, lambda v: int(v.uses(term)),
                f"0 removes the {term} term, and the attributes, varyings and uniforms only it needs")


KNOBS: tuple[Knob, ...] = (
    Knob("PGL_NUM_DIRECTIONAL_LIGHTS", 1, _COUNTS, lambda v: v.num_directional, "0–8 directional lights (w = 0)"),
    Knob("PGL_NUM_POINT_LIGHTS", 1, _COUNTS, lambda v: v.num_point, "0–8 point lights (positional, no cone)"),
    Knob("PGL_NUM_SPOT_LIGHTS", 0, _COUNTS, lambda v: v.num_spot,
         "0–8 spotlights (positional, with a cone); at most 8 lights in all (`#error` otherwise)"),
    Knob("PGL_LIGHT_TEXTURE", 0, (0, 1, 2), lambda v: (2 if v.point_lights_only else 1) if v.light_texture else 0,
         "1: any number of lights of any type from `u_light_texture`, through the light lists of "
         "`u_light_list` (per vertex the vertex's, per fragment its view cluster's); 2: the same, every light "
         "a point light (the loop's directional and cone paths compile away); the `PGL_NUM_*_LIGHTS` must be 0"),
    Knob("PGL_LOCAL_VIEWER", 1, _BOOLEAN, lambda v: int(v.local_viewer is not False),
         "1: V = normalize(eye − P); 0: V = (0, 0, 1) in eye space, a viewer at infinity (OpenGL's default)"),
    Knob("PGL_SPECULAR_MODEL", "PGL_BLINN_PHONG", ("PGL_PHONG", "PGL_BLINN_PHONG"),
         lambda v: "PGL_PHONG" if v.specular_model == "phong" else "PGL_BLINN_PHONG",
         "`PGL_PHONG` (1) or `PGL_BLINN_PHONG` (2)"),
    Knob("PGL_ATTENUATION_CLAMP", 1, _BOOLEAN, lambda v: int(v.attenuation_clamp is not False),
         "1: `min(1, 1/(c0 + c1·d + c2·d²))` (the lecture); 0: OpenGL 2.1's unclamped form"),
    Knob("PGL_LIGHT_ATTENUATION", 1, (0, 1, 2), lambda v: _ATTENUATION_DEFINES[v.light_attenuation or "each"],
         "0: every positional light has c = (1, 0, 0), so f_att = 1 and the attenuation is not read; 1: each "
         "light's own; 2: every positional light has the same, read once (the first positional light's; block only)"),
    Knob("PGL_LIGHT_AMBIENT", 1, _BOOLEAN, lambda v: int(v.light_ambient is not False),
         "0: every light's ambient colour is 0: the lights' ambient term is left out (`u_light_model_ambient` stays)"),
    Knob("PGL_LIGHT_ONE_COLOR", 0, _BOOLEAN, lambda v: int(bool(v.light_one_color)),
         "1: every light's specular colour equals its diffuse colour (OpenGL's defaults): one colour a light is read"),
    Knob("PGL_LIGHT_PRODUCTS", 0, _BOOLEAN, lambda v: int(bool(v.light_products)),
         "1: the block's colours are light × material products (`gl_FrontLightProduct`) and `u_light_model_ambient` "
         "is (a_global + the directional lights' I_a) × k_a; one-sided, light block only"),
    *(_use_knob(term) for term in COLOR_TERMS),
    Knob("PGL_TWO_SIDED", 0, _BOOLEAN, lambda v: int(v.two_sided),
         "1: back faces (`!gl_FrontFacing`) use `u_back_material` and the reversed normal"),
    Knob("PGL_OUTPUT_ID", 0, _BOOLEAN, lambda v: int(v.output_id),
         "1 adds `layout(location = 1) out ivec2 o_id` = (`u_object_id`, the triangle's index), "
         "the coverage the oracle reads"),
    *(_source_knob(term) for term in MATERIAL_TERMS),
    Knob("PGL_MODULATE_TEXTURE", 0, _BOOLEAN, lambda v: int(v.modulate),
         "1: `u_modulate_map` multiplies the lit colour (GL_MODULATE)"),
    Knob("PGL_SEPARATE_SPECULAR", 0, _BOOLEAN, lambda v: int(v.separate_specular),
         "1: the specular sum is clamped on its own and added after the modulation (GL_SEPARATE_SPECULAR_COLOR)"),
)


def defines(variant: ShaderVariant) -> dict[str, DefineValue]:
    """The #defines for both stages of ``variant``'s pair, every knob explicitly."""
    return {knob.define: knob.value(variant) for knob in KNOBS}


# ---- the conditions derived from the knobs -------------------------------------------------

@dataclass(frozen=True)
class Derived:
    """A macro the pack computes from the knobs (``#define PGL_NEEDS_NORMAL (...)``): a condition
    or a count. ``value(variant)`` is what the shader's ``#if`` sees on ``variant``'s defines."""

    define: str
    expr: Expr
    doc: str

    @cached_property
    def value(self) -> Evaluate:
        return self.expr.function()

    def holds(self, variant: ShaderVariant) -> bool:
        return bool(self.value(variant))


def _from_any(source: SourceKind, terms: tuple[MaterialTerm, ...]) -> Expr:
    return any_of(*(TermFrom(t, source) for t in terms))


FIRST_SPOT_LIGHT = Derived("PGL_FIRST_SPOT_LIGHT", Operation("+", (Macro("PGL_NUM_DIRECTIONAL_LIGHTS"),
                                                                   Macro("PGL_NUM_POINT_LIGHTS"))),
                           "u_light[]'s first spotlight: the block holds directional, point, then spot lights")
NUM_LIGHTS = Derived("PGL_NUM_LIGHTS", Operation("+", (Macro("PGL_FIRST_SPOT_LIGHT"), Macro("PGL_NUM_SPOT_LIGHTS"))),
                     "the light block's lights")
NEEDS_NORMAL = Derived("PGL_NEEDS_NORMAL", any_of("PGL_USE_DIFFUSE", "PGL_USE_SPECULAR"),
                       "the lighting reads the surface normal")
NEEDS_POSITION = Derived("PGL_NEEDS_POSITION",
                         any_of(all_of("PGL_USE_SPECULAR", "PGL_LOCAL_VIEWER"), compare("PGL_NUM_POINT_LIGHTS", ">", 0),
                                compare("PGL_NUM_SPOT_LIGHTS", ">", 0), "PGL_LIGHT_TEXTURE"),
                         "the lighting reads the surface position (a local viewer, or a positional light)")
NEEDS_COLOR = Derived("PGL_NEEDS_COLOR", _from_any("vertex", COLOR_TERMS), "a colour term comes from `a_color`")
NEEDS_GLOSS = Derived("PGL_NEEDS_GLOSS", TermFrom("shininess", "vertex"), "the shininess comes from `a_gloss`")
MATERIAL_MAPS = Derived("PGL_MATERIAL_MAPS", _from_any("texture", MATERIAL_TERMS), "a material term comes from a map")
NEEDS_TEXCOORD = Derived("PGL_NEEDS_TEXCOORD", any_of("PGL_MATERIAL_MAPS", "PGL_MODULATE_TEXTURE"),
                         "a map is sampled at `a_texcoord`")
VARYING_ALPHA = Derived("PGL_VARYING_ALPHA", any_of(TermFrom("diffuse", "vertex"), TermFrom("diffuse", "texture")),
    "the result's alpha k_d.a varies over a surface (the diffuse term from the vertex colour or a map); "
    "otherwise it is the material's constant")
SPLIT_SPECULAR = Derived("PGL_SPLIT_SPECULAR", all_of("PGL_SEPARATE_SPECULAR", "PGL_USE_SPECULAR"),
                         "the specular sum is kept apart (separate specular only matters with the term on)")
SPECULAR_NEEDS_POSITION = Derived("PGL_SPECULAR_NEEDS_POSITION", all_of("PGL_USE_SPECULAR", "PGL_NEEDS_POSITION"),
                                  "the hybrid's fragment stage reads the position for the specular term")
SPECULAR_NEEDS_COLOR = Derived("PGL_SPECULAR_NEEDS_COLOR", TermFrom("specular", "vertex"),
                               "the hybrid's fragment stage reads the vertex colour for the specular term")
SPECULAR_NEEDS_TEXCOORD = Derived("PGL_SPECULAR_NEEDS_TEXCOORD",
                                  any_of(TermFrom("specular", "texture"), TermFrom("shininess", "texture"),
                                         "PGL_MODULATE_TEXTURE"),
                                  "the hybrid's fragment stage samples a map for the specular term")
DERIVED: tuple[Derived, ...] = (
    FIRST_SPOT_LIGHT, NUM_LIGHTS, NEEDS_NORMAL, NEEDS_POSITION, NEEDS_COLOR, NEEDS_GLOSS, MATERIAL_MAPS,
    NEEDS_TEXCOORD, VARYING_ALPHA, SPLIT_SPECULAR, SPECULAR_NEEDS_POSITION, SPECULAR_NEEDS_COLOR,
    SPECULAR_NEEDS_TEXCOORD)


_CONSTANTS = {c.define: c.value for c in CONSTANTS}
_KNOBS = {knob.define: knob for knob in KNOBS}
_DERIVED = {d.define: d for d in DERIVED}


def _macro_function(name: str) -> Evaluate:
    """The value of macro ``name`` (a constant, a knob or a derived macro) on a variant's defines."""
    if name in _CONSTANTS:
        constant = _CONSTANTS[name]
        return lambda variant: constant
    if name in _KNOBS:
        knob = _KNOBS[name].value
        return lambda variant: _CONSTANTS[v] if isinstance(v := knob(variant), str) else v
    return _DERIVED[name].value


def macro_values(variant: ShaderVariant) -> dict[str, int]:
    """Every macro of ``pgl_config.glsl`` on ``variant``'s defines, as the preprocessor computes it."""
    return {name: _macro_function(name)(variant) for name in (*_CONSTANTS, *_KNOBS, *_DERIVED)}


# ---- the rules between knobs ----------------------------------------------------------------

@dataclass(frozen=True)
class Rule:
    """Values of the knobs that stop compilation (``#if broken`` / ``#error message``)."""

    broken: Expr
    message: str

    @cached_property
    def breaks(self) -> Evaluate:
        return self.broken.function()


def _outside(knob: Knob) -> Expr:
    if knob.allowed == _COUNTS:
        return any_of(compare(knob.define, "<", 0), compare(knob.define, ">", 8))
    return Not(one_of(knob.define, knob.allowed))


_LIGHT_COUNTS = ("PGL_NUM_DIRECTIONAL_LIGHTS", "PGL_NUM_POINT_LIGHTS", "PGL_NUM_SPOT_LIGHTS")
_RULED_TOGETHER = (*_LIGHT_COUNTS, "PGL_LIGHT_TEXTURE", "PGL_LIGHT_ATTENUATION")

def _by_allowed(knobs: Iterable[Knob]) -> list[tuple[tuple[DefineValue, ...], list[Knob]]]:
    """``knobs`` grouped by the values they allow, in order: one rule a group."""
    groups: dict[tuple[DefineValue, ...], list[Knob]] = {}
    for knob in knobs:
        groups.setdefault(knob.allowed, []).append(knob)
    return list(groups.items())


RULES: tuple[Rule, ...] = (
    Rule(any_of(*(_outside(_KNOBS[name]) for name in _LIGHT_COUNTS), compare("PGL_NUM_LIGHTS", ">", 8)),
         "light counts must be >= 0 and at most 8 lights in all"),
    Rule(any_of(_outside(_KNOBS["PGL_LIGHT_TEXTURE"]), all_of("PGL_LIGHT_TEXTURE", "PGL_NUM_LIGHTS")),
         "PGL_LIGHT_TEXTURE must be 0, 1 or 2, and with 1 or 2 every PGL_NUM_*_LIGHTS must be 0"),
    Rule(any_of(_outside(_KNOBS["PGL_LIGHT_ATTENUATION"]),
                all_of(compare("PGL_LIGHT_ATTENUATION", "==", 2), "PGL_LIGHT_TEXTURE")),
         "PGL_LIGHT_ATTENUATION must be 0, 1 or 2, and 2 (one attenuation, from the light block) not with "
         "PGL_LIGHT_TEXTURE"),
    Rule(all_of("PGL_LIGHT_PRODUCTS", any_of("PGL_TWO_SIDED", "PGL_LIGHT_TEXTURE")),
         "PGL_LIGHT_PRODUCTS holds one material's products in the light block: not with PGL_TWO_SIDED or "
         "PGL_LIGHT_TEXTURE"),
    *(Rule(any_of(*(_outside(k) for k in group)),
           f"{', '.join(k.define for k in group)} must {'each ' if len(group) > 1 else ''}be "
           f"{' or '.join(map(str, allowed))}")
      for allowed, group in _by_allowed(k for k in KNOBS if k.define not in _RULED_TOGETHER)),
)


def broken_rules(variant: ShaderVariant) -> list[str]:
    """The messages of the rules ``variant``'s defines break (none for a variant ``normalized`` made)."""
    return [rule.message for rule in RULES if rule.breaks(variant)]


# ---- pgl_config.glsl ------------------------------------------------------------------------

CONFIG_FILE = "pgl_config.glsl"  # in shaders/src, included first by every stage
_ASCII = str.maketrans({"×": "x", "·": "*", "–": "-", "−": "-", "²": "^2", "`": None})
_WIDTH = 110


def _comment(text: str, first: str = "", indent: int = 0) -> list[str]:
    """``text`` as ASCII ``//`` lines (GLSL sources are ASCII), ``first`` before its first line."""
    lines = textwrap.wrap(text.translate(_ASCII), _WIDTH - 3 - indent, initial_indent=first,
                          subsequent_indent=" " * indent)
    return [f"// {line}" for line in lines]


def config_glsl() -> str:
    """The text of ``shaders/src/pgl_config.glsl``: the constants, every knob's guarded default,
    the derived macros and the rules (``#error``), with a comment on each."""
    out = [f"// ---- {CONFIG_FILE}: the knobs (pygl_lighting) " + "-" * 40,
           "// Generated from pygl_lighting/knobs.py by `python -m pygl_lighting.shaders`: edit that table.",
           "// Every knob is optional; compile both stages of a pair with the same defines.",
           "", "// The values knobs take."]
    out += [f"#define {c.define} {c.value}  // {c.doc.translate(_ASCII)}" for c in CONSTANTS]
    out += ["", "// The knobs: [default] and meaning."]
    for knob in KNOBS:
        out += _comment(knob.doc, f"{knob.define} [{knob.default}]: ", indent=4)
        out += [f"#ifndef {knob.define}", f"#define {knob.define} {knob.default}", "#endif"]
    out += ["", "// What the knobs imply."]
    out += _comment("Whether a material term is on and comes from a source (PGL_FROM_*); shininess is on with "
                    "the specular term.")
    out += [f"#define PGL_{term.upper()}_FROM(source) {_term_from(term, 'source').glsl()}" for term in MATERIAL_TERMS]
    for derived in DERIVED:
        out += _comment(derived.doc) + [f"#define {derived.define} {derived.expr.glsl()}"]
    out += ["", "// What the knobs must satisfy."]
    for rule in RULES:
        out += [f"#if {rule.broken.glsl()}", f'#error "pygl_lighting: {rule.message}"', "#endif"]
    out += [f"// ---- end of {CONFIG_FILE} " + "-" * 60]
    return "\n".join(out) + "\n"
