"""Which shader a scene object needs: the variant key. No OpenGL here.

A variant holds exactly what changes the compiled program: light counts per type, the specular
model, the attenuation form, which terms of the equation are on and where each comes from, the
texture environment. Everything a term does not use is left out (None), so a scene's program
contains nothing the scene does not use, and equal programs have equal keys. ``normalized`` is
the one place that says what a term or a light count leaves out; ``variant_for`` and the
enumerators of every variant both go through it. The #defines a variant compiles with are in
``interface.py``.

Light vocabulary (as OpenGL's): a *positional* light has a position (w = 1); it is a *spot*
light when it has a cone, a *point* light otherwise. A *directional* light has w = 0.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace
from functools import cache
from typing import Literal

from .model import (
    MATERIAL_TERMS,
    MAX_LIGHTS,
    Color,
    Light,
    MaterialTerm,
    Scene,
    SceneObject,
    Shading,
    Source,
    SpecularModel,
    TextureMap,
    lit_materials,
    shading_of,
    specular_model_of,
)

SourceKind = Literal["object", "vertex", "texture"]
# How the positional lights' attenuation is read: not at all (every light's is (1, 0, 0)), each
# light's own, or one for all (every positional light's is the same; from the light block only).
AttenuationRead = Literal["none", "each", "shared"]


@dataclass(frozen=True)
class LightNeeds:
    """What a set of lights needs a shader to read of them: their ambient colours (some light's is
    not 0), their attenuation (AttenuationRead), and one colour a light or two (``one_color``: each
    light's specular colour is its diffuse colour). The defaults read everything."""

    ambient: bool = True
    attenuation: AttenuationRead = "each"
    one_color: bool = False
SOURCE_KINDS: tuple[SourceKind, ...] = ("object", "vertex", "texture")
COLOR_TERMS: tuple[MaterialTerm, ...] = ("emission", "ambient", "diffuse", "specular")


def _nonzero(color: Color) -> bool:
    return any(color[:3])


@dataclass(frozen=True)
class ShaderVariant:
    """The compile-time configuration of a shader pair: which pair (``shading``) and its knobs.
    A term is on where its source is not None. Fields a variant does not use are None. Build
    variants with ``normalized`` (the defaults here are the shader files' own defaults)."""

    shading: Shading = "fragment"
    num_directional: int = 1
    num_point: int = 1
    num_spot: int = 0
    light_texture: bool = False  # the lights (any number) from the light texture, through light lists
    point_lights_only: bool = False  # with light_texture: every light of the scene is a point light
    emission_source: SourceKind | None = "object"
    ambient_source: SourceKind | None = "object"
    diffuse_source: SourceKind | None = "object"
    specular_source: SourceKind | None = "object"
    shininess_source: SourceKind | None = "object"
    specular_model: SpecularModel | None = "blinn-phong"
    attenuation_clamp: bool | None = True
    local_viewer: bool | None = True
    two_sided: bool = False
    output_id: bool = False
    modulate: bool = False  # an object texture multiplies the lit colour (GL_MODULATE)
    separate_specular: bool = False  # True only where it changes the result
    # What the lights themselves need read (None where nothing reads it): an ambient colour (some
    # light's is not 0), attenuation (AttenuationRead), and whether each light's specular colour
    # is its diffuse colour (one colour a light).
    light_ambient: bool | None = True
    light_attenuation: AttenuationRead | None = "each"
    light_one_color: bool | None = False
    # The block's colours are light x material products (OpenGL's gl_FrontLightProduct), the
    # directional lights' ambient ones in u_light_model_ambient: one-sided, from the block only.
    light_products: bool | None = False

    def source(self, term: MaterialTerm) -> SourceKind | None:
        """Where ``term`` comes from; None when the variant leaves the term out."""
        source: SourceKind | None = getattr(self, f"{term}_source")
        return source

    def uses(self, term: MaterialTerm) -> bool:
        """Whether ``term`` is part of the program."""
        return self.source(term) is not None

    @property
    def num_lights(self) -> int:
        """The light block's lights (0 with the light texture)."""
        return self.num_directional + self.num_point + self.num_spot

    @property
    def lit(self) -> bool:
        """Whether any light is part of the program (from the block or the texture)."""
        return self.num_lights > 0 or self.light_texture


def normalized(shading: Shading, lights: tuple[int, int, int], sources: dict[MaterialTerm, SourceKind | None], *,
               specular_model: SpecularModel, attenuation_clamp: bool, local_viewer: bool, two_sided: bool,
               modulate: bool, separate_specular: bool, output_id: bool, light_texture: bool = False,
               point_lights_only: bool = False, needs: LightNeeds = LightNeeds(),
               light_products: bool = False) -> ShaderVariant:
    """The variant for these settings with everything that cannot change the result left out:
    diffuse and specular need a light; lights need a term that uses them; shininess, the specular
    model and the viewer exist only with specular, the attenuation form only with positional
    lights; separate sums differ from one sum only where something comes between the sum and its
    clamp (the texture's modulation, or per-vertex clamping followed by interpolation); hybrid
    shading without a specular term is per-vertex shading; what the lights need read exists only
    where a term reads it (the lights' ambient colours with the ambient term, attenuation with
    positional lights, one colour a light with the specular term).
    ``lights`` = (directional, point, spot) counts, all 0 with ``light_texture`` (any number of
    lights of any type, from the light texture; with ``point_lights_only``, of point lights);
    ``sources`` a term's source or None (off). ``needs``: what the lights need read (each light's
    attenuation with the light texture); ``light_products``: whether the block holds light x
    material products (not with two-sided lighting or the light texture; the one colour a light
    then means nothing)."""
    on = dict(sources)
    if light_texture:
        if shading == "hybrid":
            raise ValueError(f"hybrid shading takes at most {MAX_LIGHTS} lights an object (the light block)")
        lights = (0, 0, 0)
    if not (sum(lights) or light_texture):
        on["diffuse"] = on["specular"] = None
    if not (on["ambient"] or on["diffuse"] or on["specular"]):
        lights, light_texture = (0, 0, 0), False
    specular = on["specular"] is not None
    if not specular:
        on["shininess"] = None
    if shading == "hybrid" and not specular:
        shading = "vertex"
    nd, np_, ns = lights
    lit = bool(sum(lights) or light_texture)
    positional = bool(np_ + ns or light_texture)
    products = light_products and not (two_sided or light_texture) if lit else None
    return ShaderVariant(
        shading=shading, num_directional=nd, num_point=np_, num_spot=ns, light_texture=light_texture,
        point_lights_only=light_texture and point_lights_only,
        **{f"{term}_source": on[term] for term in MATERIAL_TERMS},
        specular_model=specular_model if specular else None,
        attenuation_clamp=attenuation_clamp if np_ + ns or light_texture else None,
        local_viewer=local_viewer if specular else None,
        two_sided=two_sided, output_id=output_id, modulate=modulate,
        separate_specular=separate_specular and specular and (modulate or shading == "vertex"),
        light_ambient=needs.ambient if lit and on["ambient"] else None,
        light_attenuation=("each" if light_texture and needs.attenuation == "shared" else needs.attenuation)
        if positional else None,
        light_one_color=needs.one_color if lit and specular and not products else None,
        light_products=products,
    )


def _terms(scene: Scene, obj: SceneObject) -> dict[MaterialTerm, bool]:
    """Whether each term can be non-zero on ``obj`` (lights aside for emission)."""
    lights = scene.lights
    materials = lit_materials(scene, obj)

    def both(term: str, light_terms: Iterable[Color]) -> bool:
        return any(_nonzero(getattr(m, term)) for m in materials) and any(_nonzero(c) for c in light_terms)

    ambient = both("ambient", (scene.global_ambient, *(l.ambient for l in lights)))
    specular = both("specular", (l.specular for l in lights))
    return {"emission": any(_nonzero(m.emission) for m in materials), "ambient": ambient,
            "diffuse": both("diffuse", (l.diffuse for l in lights)), "specular": specular, "shininess": specular}


def active_lights(scene: Scene, obj: SceneObject) -> tuple[Light, ...]:
    """The lights that can light ``obj``, in the shader's order: directional, point, spot."""
    on = _terms(scene, obj)

    def contributes(light: Light) -> bool:
        return any(on[term] and _nonzero(getattr(light, term)) for term in ("ambient", "diffuse", "specular"))

    return in_shader_order([l for l in scene.lights if contributes(l)])


def in_shader_order(lights: Iterable[Light]) -> tuple[Light, ...]:
    """``lights`` in the light block's order: directional, point, spot (each in the given order)."""
    lights = tuple(lights)
    return (tuple(l for l in lights if l.type == "directional")
            + tuple(l for l in lights if l.type == "positional" and not l.is_spot)
            + tuple(l for l in lights if l.is_spot))


def source_kind(source: Source) -> SourceKind:
    """"object", "vertex" or "texture" (a TextureMap)."""
    return "texture" if isinstance(source, TextureMap) else source


def light_counts(lights: tuple[Light, ...]) -> tuple[int, int, int]:
    """(directional, point, spot) counts of ``lights``."""
    positional = sum(l.type == "positional" for l in lights)
    spot = sum(l.is_spot for l in lights)
    return len(lights) - positional, positional - spot, spot


def variant_for(scene: Scene, obj: SceneObject, output_id: bool = False,
                lights: tuple[Light, ...] | None = None, block_lights: int = MAX_LIGHTS) -> ShaderVariant:
    """The smallest variant that renders ``obj`` under ``scene``'s lights exactly, or under
    ``lights`` (a subset of ``active_lights``, e.g. without the ones culling skips): up to
    ``block_lights`` (at most MAX_LIGHTS) from the light block with compile-time counts (the
    faster loops), more from the light texture (its point-light form where every light of the scene
    is a point light: the light lists may hold any light that can light ``obj``, not only ``lights``)."""
    on = _terms(scene, obj)
    lights = active_lights(scene, obj) if lights is None else lights
    light_texture = len(lights) > min(block_lights, MAX_LIGHTS)
    products = not (scene.two_sided or light_texture) and prefers_products(on, lights)
    return normalized(
        shading_of(scene, obj), light_counts(lights),
        {term: source_kind(obj.sources.of(term)) if on[term] else None for term in MATERIAL_TERMS},
        specular_model=specular_model_of(scene, obj), attenuation_clamp=scene.attenuation == "clamped",
        local_viewer=scene.local_viewer, two_sided=scene.two_sided, modulate=obj.texture is not None,
        separate_specular=scene.separate_specular, output_id=output_id,
        light_texture=light_texture,
        point_lights_only=all(l.type == "positional" and not l.is_spot for l in scene.lights),
        # the light lists may hold any light that can light obj: what they need read is all of theirs
        needs=light_needs(active_lights(scene, obj) if light_texture else lights, products), light_products=products)


def portable_variant(scene: Scene, obj: SceneObject, output_id: bool = False) -> ShaderVariant:
    """The variant of the general contract (shaders/README.md) for ``obj``: every light of the scene
    (``in_shader_order``; past MAX_LIGHTS the light texture, every type) and every term, each light's
    own colours and attenuation read, no products. A host that fills the block and the material
    with the scene's values, as the README says, draws it right; ``variant_for``'s knobs are tuned
    for llvmpipe and change what the block must hold."""
    lights = in_shader_order(scene.lights)
    return normalized(
        shading_of(scene, obj), light_counts(lights),
        {term: source_kind(obj.sources.of(term)) for term in MATERIAL_TERMS},
        specular_model=specular_model_of(scene, obj), attenuation_clamp=scene.attenuation == "clamped",
        local_viewer=scene.local_viewer, two_sided=scene.two_sided, modulate=obj.texture is not None,
        separate_specular=scene.separate_specular, output_id=output_id, light_texture=len(lights) > MAX_LIGHTS)


def light_needs(lights: tuple[Light, ...], products: bool = False) -> LightNeeds:
    """What ``lights`` need a shader to read: the ambient colours where some light has one (with
    products, some positional light: the directional ones' are in u_light_model_ambient);
    attenuation where some positional light's is not (1, 0, 0), read once where two or more
    positional lights all have the same;
    one colour a light where each light's specular colour is its diffuse colour. Leaving out what
    is 0, 1 or equal changes no result."""
    ambient = (l for l in lights if not (products and l.type == "directional"))
    attenuations = [tuple(l.attenuation) for l in lights if l.type == "positional"]
    attenuation: AttenuationRead = ("none" if set(attenuations) <= {(1.0, 0.0, 0.0)}
                                    else "shared" if len(attenuations) > 1 and len(set(attenuations)) == 1
                                    else "each")
    return LightNeeds(any(_nonzero(l.ambient) for l in ambient), attenuation,
                      all(tuple(l.specular[:3]) == tuple(l.diffuse[:3]) for l in lights))


def prefers_products(on: dict[MaterialTerm, bool], lights: tuple[Light, ...]) -> bool:
    """Whether light x material products make a fragment read fewer uniform components than the
    lights' own colours with the material's constants, for the terms ``on`` and these ``lights``:
    in llvmpipe each distinct uniform component a fragment reads costs about as much as a light's
    arithmetic. Products read no constants (k_a, k_d, k_s) but two colours a light where one
    colour can serve both terms; so they pay for few lights, or lights whose colours differ."""
    n = len(lights)
    own, shared = light_needs(lights), light_needs(lights, products=True)
    reads_own = (3 * sum(on[t] for t in ("ambient", "diffuse", "specular"))
                 + 3 * n * (on["ambient"] and own.ambient)
                 + 3 * n * (on["diffuse"] or (on["specular"] and own.one_color))
                 + 3 * n * (on["specular"] and not own.one_color))
    reads_products = 3 * n * ((on["ambient"] and shared.ambient) + on["diffuse"] + on["specular"])
    return reads_products < reads_own


def _distinct(variants: Iterable[ShaderVariant]) -> tuple[ShaderVariant, ...]:
    return tuple(dict.fromkeys(variants))


# The light counts the hybrid family spreads over: none, one of each type, mixes, eight of each type.
_HYBRID_LIGHT_COUNTS: tuple[tuple[int, int, int], ...] = (
    (0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1), (2, 3, 3), (8, 0, 0), (0, 8, 0), (0, 0, 8))


# What the lights need read, and whether as products (_structures' light_needs): all of it, as
# the lights' own colours or as products.
_GENERAL_LIGHTS = (LightNeeds(), False)
_PRODUCT_LIGHTS = (LightNeeds(), True)


def _structures(shadings: tuple[Shading, ...], counts: Iterable[tuple[int, int, int] | None],
                light_needs: Iterable[tuple[LightNeeds, bool]] = (_GENERAL_LIGHTS,),
                local_viewers: tuple[bool, ...] = (True, False)) -> Iterator[ShaderVariant]:
    """Every light structure with these light ``counts`` (None: the light texture), with every
    material term from the object: specular models, ``local_viewers``, attenuation forms and term
    subsets, per shading, sidedness and coverage output, and each of ``light_needs`` (what the
    lights need read, and whether as products)."""
    models: tuple[SpecularModel, ...] = ("phong", "blinn-phong")
    return (normalized(shading, lights or (0, 0, 0), {**dict(zip(COLOR_TERMS, terms)), "shininess": "object"},
                       specular_model=model, attenuation_clamp=clamp, local_viewer=local, two_sided=two_sided,
                       modulate=False, separate_specular=False, output_id=output_id, light_texture=lights is None,
                       needs=needs, light_products=products)
            for shading, two_sided, lights, output_id, (needs, products) in itertools.product(
                shadings, (False, True), counts, (False, True), light_needs)
            for terms in itertools.product((None, "object"), repeat=4)
            for model, local, clamp in itertools.product(models, local_viewers, (True, False)))


def _materials(shadings: tuple[Shading, ...], light_sets: tuple[tuple[int, int, int], ...]) -> Iterator[ShaderVariant]:
    """Every combination of material sources and texture environment with these light sets, per
    shading, sidedness and coverage output, with the lights' own colours and with products (the
    material code reads its constants or leaves them to the products)."""
    return (normalized(shading, lights, {**dict(zip(COLOR_TERMS, terms)), "shininess": shininess},
                       specular_model="blinn-phong", attenuation_clamp=True, local_viewer=True, two_sided=two_sided,
                       modulate=modulate, separate_specular=separate, output_id=output_id,
                       needs=needs, light_products=products)
            for shading, two_sided, output_id, lights, (needs, products) in itertools.product(
                shadings, (False, True), (False, True), light_sets, (_GENERAL_LIGHTS, _PRODUCT_LIGHTS))
            for terms in itertools.product((None, *SOURCE_KINDS), repeat=4)
            for shininess, modulate, separate in itertools.product(SOURCE_KINDS, (False, True), (False, True)))


@cache
def light_structure_variants() -> tuple[ShaderVariant, ...]:
    """Every light structure ``variant_for`` can return per fragment and per vertex, with every
    material term from the object: all light counts of the block and both forms of the light
    texture, specular models, viewers, attenuation forms and term subsets."""
    counts: list[tuple[int, int, int] | None] = [
        (nd, np_, ns) for nd, np_, ns in itertools.product(range(MAX_LIGHTS + 1), repeat=3)
        if nd + np_ + ns <= MAX_LIGHTS]
    structures = _distinct(_structures(("fragment", "vertex"), [*counts, None]))
    return structures + tuple(replace(v, point_lights_only=True) for v in structures if v.light_texture)


@cache
def material_variants() -> tuple[ShaderVariant, ...]:
    """Every combination of material sources and texture environment ``variant_for`` can return
    per fragment and per vertex that ``light_structure_variants`` lacks, for each shading,
    sidedness and coverage output, with no lights and with one light of each type.

    The material code and the light loops are separate blocks of the shader, so these two families
    together cover what their full product would (tens of millions of variants)."""
    structures = set(light_structure_variants())
    return _distinct(v for v in _materials(("fragment", "vertex"), ((0, 0, 0), (1, 1, 1))) if v not in structures)


@cache
def hybrid_variants() -> tuple[ShaderVariant, ...]:
    """The hybrid pair's variants that the other families lack (hybrid shading without a specular
    term is per vertex): the light structures over a spread of light counts, and every material
    configuration with one light of each type. Its light loops and material code are the blocks
    the other families compile in full, so a spread covers the pair's own code."""
    others = set(light_structure_variants()) | set(material_variants())
    return _distinct(v for v in itertools.chain(_structures(("hybrid",), _HYBRID_LIGHT_COUNTS),
                                                _materials(("hybrid",), ((1, 1, 1),))) if v not in others)


@cache
def light_need_variants() -> tuple[ShaderVariant, ...]:
    """What the lights need read (each of the 24 combinations of light_ambient, light_attenuation,
    light_one_color and light_products) that the other families lack, over the light structures of
    one light of each type, a mix of all three and the light texture, in each shading, with a local
    viewer. These knobs change only the lines of one light's term, the same in every loop and for
    either viewer, so a spread covers them."""
    others = set(light_structure_variants()) | set(material_variants()) | set(hybrid_variants())
    attenuations: tuple[AttenuationRead, ...] = ("none", "each", "shared")
    needs = tuple((LightNeeds(ambient, attenuation, one_color), products) for ambient, attenuation, one_color, products
                  in itertools.product((False, True), attenuations, (False, True), (False, True)))
    counts = ((1, 0, 0), (0, 1, 0), (0, 0, 1), (2, 3, 3))
    spread = itertools.chain(_structures(("fragment", "vertex"), (*counts, None), needs, (True,)),
                             _structures(("hybrid",), counts, needs, (True,)))
    return _distinct(v for v in spread if v not in others)


def all_variants() -> Iterator[ShaderVariant]:
    """The variants the shader validation test compiles: every light structure and every material
    configuration per fragment and per vertex, the hybrid family and what the lights need read (see
    ``light_structure_variants``, ``material_variants``, ``hybrid_variants`` and ``light_need_variants``)."""
    yield from light_structure_variants()
    yield from material_variants()
    yield from hybrid_variants()
    yield from light_need_variants()
