"""Which shader a scene object needs: the variant key and its #defines. No OpenGL here.

A variant holds exactly what changes the compiled program: light counts per type, the specular
model, the attenuation form, which terms of the equation are non-zero, where each material term
comes from, the texture environment. Everything a term does not use is left out, so a scene's
program contains nothing the scene does not use.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass

from typing import Literal

from .model import (MAX_LIGHTS, Color, Light, MaterialTerm, Scene, SceneObject, Shading, Source, SpecularModel,
                    lit_materials)

SourceKind = Literal["object", "vertex", "texture"]
_SOURCE_DEFINES = {"object": "PGL_FROM_OBJECT", "vertex": "PGL_FROM_VERTEX", "texture": "PGL_FROM_TEXTURE"}


def _nonzero(color: Color) -> bool:
    return any(color[:3])


@dataclass(frozen=True)
class ShaderVariant:
    """The compile-time configuration of a shader pair: which pair (``shading``) and its knobs.
    Fields a variant does not use are None, so equal programs have equal keys."""

    shading: Shading = "fragment"
    num_directional: int = 1
    num_positional: int = 1
    use_emission: bool = True
    use_ambient: bool = True
    use_diffuse: bool = True
    use_specular: bool = True
    specular_model: SpecularModel | None = "blinn-phong"
    attenuation_clamp: bool | None = True
    output_id: bool = False
    num_spot: int = 0
    local_viewer: bool | None = True
    two_sided: bool = False
    emission_source: SourceKind | None = "object"
    ambient_source: SourceKind | None = "object"
    diffuse_source: SourceKind | None = "object"
    specular_source: SourceKind | None = "object"
    shininess_source: SourceKind | None = "object"
    modulate: bool = False  # an object texture multiplies the lit colour (GL_MODULATE)
    separate_specular: bool = False  # True only where it changes the result

    def source(self, term: MaterialTerm) -> SourceKind | None:
        """Where ``term`` comes from; None when the variant leaves the term out."""
        return getattr(self, f"{term}_source")

    def _terms_from(self, kind: SourceKind) -> bool:
        return any(self.source(t) == kind for t in ("emission", "ambient", "diffuse", "specular", "shininess"))

    @property
    def needs_color(self) -> bool:
        """Whether a colour term comes from the vertex colour (attribute a_color)."""
        return any(self.source(t) == "vertex" for t in ("emission", "ambient", "diffuse", "specular"))

    @property
    def needs_gloss(self) -> bool:
        """Whether shininess comes from the vertex's gloss (attribute a_gloss)."""
        return self.shininess_source == "vertex"

    @property
    def needs_texcoord(self) -> bool:
        """Whether a map is sampled (attribute a_texcoord)."""
        return self.modulate or self._terms_from("texture")

    @property
    def needs_normal(self) -> bool:
        """Whether the fragment stage reads v_normal (and the vertex stage a_normal)."""
        return self.use_diffuse or self.use_specular

    @property
    def needs_position(self) -> bool:
        """Whether the fragment stage reads v_position."""
        return bool(self.use_specular and self.local_viewer) or self.num_positional > 0 or self.num_spot > 0

    def defines(self) -> dict[str, int | str]:
        """The #defines for both stages of the pair (every knob, explicitly)."""
        return {
            "PGL_NUM_DIRECTIONAL_LIGHTS": self.num_directional,
            "PGL_NUM_POSITIONAL_LIGHTS": self.num_positional,
            "PGL_NUM_SPOT_LIGHTS": self.num_spot,
            "PGL_LOCAL_VIEWER": int(self.local_viewer is not False),
            "PGL_SPECULAR_MODEL": "PGL_PHONG" if self.specular_model == "phong" else "PGL_BLINN_PHONG",
            "PGL_ATTENUATION_CLAMP": int(self.attenuation_clamp is not False),
            "PGL_USE_EMISSION": int(self.use_emission),
            "PGL_USE_AMBIENT": int(self.use_ambient),
            "PGL_USE_DIFFUSE": int(self.use_diffuse),
            "PGL_USE_SPECULAR": int(self.use_specular),
            "PGL_TWO_SIDED": int(self.two_sided),
            "PGL_OUTPUT_ID": int(self.output_id),
            "PGL_EMISSION_SOURCE": _SOURCE_DEFINES[self.emission_source or "object"],
            "PGL_AMBIENT_SOURCE": _SOURCE_DEFINES[self.ambient_source or "object"],
            "PGL_DIFFUSE_SOURCE": _SOURCE_DEFINES[self.diffuse_source or "object"],
            "PGL_SPECULAR_SOURCE": _SOURCE_DEFINES[self.specular_source or "object"],
            "PGL_SHININESS_SOURCE": _SOURCE_DEFINES[self.shininess_source or "object"],
            "PGL_MODULATE_TEXTURE": int(self.modulate),
            "PGL_SEPARATE_SPECULAR": int(self.separate_specular),
        }


def _terms(scene: Scene, obj: SceneObject) -> tuple[bool, bool, bool]:
    """(ambient, diffuse, specular): whether each term can be non-zero on ``obj``."""
    lights = scene.lights
    materials = lit_materials(scene, obj)
    ambient = any(_nonzero(m.ambient) for m in materials) and (
        _nonzero(scene.global_ambient) or any(_nonzero(l.ambient) for l in lights)
    )
    diffuse = any(_nonzero(m.diffuse) for m in materials) and any(_nonzero(l.diffuse) for l in lights)
    specular = any(_nonzero(m.specular) for m in materials) and any(_nonzero(l.specular) for l in lights)
    return ambient, diffuse, specular


def active_lights(scene: Scene, obj: SceneObject) -> tuple[Light, ...]:
    """The lights that can light ``obj``, in the shader's order: directional, point, spot."""
    ambient, diffuse, specular = _terms(scene, obj)

    def contributes(light: Light) -> bool:
        return (
            (ambient and _nonzero(light.ambient))
            or (diffuse and _nonzero(light.diffuse))
            or (specular and _nonzero(light.specular))
        )

    used = [l for l in scene.lights if contributes(l)]
    return (tuple(l for l in used if l.type == "directional")
            + tuple(l for l in used if l.type == "positional" and not l.is_spot)
            + tuple(l for l in used if l.is_spot))


def source_kind(source: Source) -> SourceKind:
    """"object", "vertex" or "texture" (a TextureMap)."""
    return source if isinstance(source, str) else "texture"  # type: ignore[return-value]


def variant_for(scene: Scene, obj: SceneObject, output_id: bool = False) -> ShaderVariant:
    """The smallest variant that renders ``obj`` under ``scene``'s lights exactly."""
    ambient, diffuse, specular = _terms(scene, obj)
    emission = any(_nonzero(m.emission) for m in lit_materials(scene, obj))
    used = {"emission": emission, "ambient": ambient, "diffuse": diffuse, "specular": specular, "shininess": specular}
    sources = {f"{term}_source": source_kind(obj.sources.of(term)) if on else None for term, on in used.items()}
    modulate = obj.texture is not None
    # Separate sums differ from one sum only where something comes between the sum and the clamp:
    # the texture's modulation, or per-vertex clamping followed by interpolation.
    separate = scene.separate_specular and specular and (modulate or scene.shading == "vertex")
    lights = active_lights(scene, obj)
    num_spot = sum(l.is_spot for l in lights)
    num_point = sum(l.type == "positional" for l in lights) - num_spot
    return ShaderVariant(
        shading=scene.shading,
        num_directional=len(lights) - num_point - num_spot,
        num_positional=num_point,
        num_spot=num_spot,
        use_emission=emission,
        use_ambient=ambient,
        use_diffuse=diffuse,
        use_specular=specular,
        specular_model=scene.specular_model if specular else None,
        attenuation_clamp=(scene.attenuation == "clamped") if num_point + num_spot else None,
        output_id=output_id,
        local_viewer=scene.local_viewer if specular else None,
        two_sided=scene.two_sided,
        modulate=modulate,
        separate_specular=separate,
        **sources,
    )


def light_structure_variants() -> Iterator[ShaderVariant]:
    """Every light structure ``variant_for`` can return, with every material term from the object:
    all light counts, specular models, viewers, attenuation forms and term subsets."""
    counts = [c for c in itertools.product(range(MAX_LIGHTS + 1), repeat=3) if sum(c) <= MAX_LIGHTS]
    for shading, two_sided, (nd, np_, ns) in itertools.product(("fragment", "vertex"), (False, True), counts):
        for emission, ambient, diffuse, specular, output_id in itertools.product((False, True), repeat=5):
            lights = nd + np_ + ns
            if lights and not (ambient or diffuse or specular):
                continue  # lights that no term uses are dropped
            if not lights and (diffuse or specular):
                continue  # these terms need a light
            terms = dict(zip(("emission", "ambient", "diffuse", "specular"), (emission, ambient, diffuse, specular)))
            for model, local in itertools.product(("phong", "blinn-phong"), (True, False)) if specular else [(None, None)]:
                for clamp in (True, False) if np_ + ns else (None,):
                    yield ShaderVariant(
                        shading=shading, num_directional=nd, num_positional=np_, num_spot=ns,
                        **{f"use_{t}": on for t, on in terms.items()},
                        **{f"{t}_source": "object" if on else None for t, on in terms.items()},
                        shininess_source="object" if specular else None,
                        specular_model=model, attenuation_clamp=clamp, output_id=output_id, local_viewer=local,
                        two_sided=two_sided)


def material_variants() -> Iterator[ShaderVariant]:
    """Every combination of material sources and texture environment ``variant_for`` can return
    that ``light_structure_variants`` lacks, for each shading, sidedness and coverage output, with no
    lights and with one light of each type.

    The material code and the light loops are separate blocks of the shader, so these two families
    together cover what their full product would (tens of millions of variants)."""
    kinds: tuple[SourceKind, ...] = ("object", "vertex", "texture")
    for shading, two_sided, output_id, lights in itertools.product(
            ("fragment", "vertex"), (False, True), (False, True), (0, 1)):
        for emission, ambient, diffuse, specular in itertools.product((None, *kinds), repeat=4):  # None: off
            if lights and not (ambient or diffuse or specular):
                continue
            if not lights and (diffuse or specular):
                continue
            terms = {"emission": emission, "ambient": ambient, "diffuse": diffuse, "specular": specular}
            for shininess, modulate in itertools.product(kinds if specular else (None,), (False, True)):
                for separate in (False, True) if specular and (modulate or shading == "vertex") else (False,):
                    if not (modulate or separate) and {*terms.values(), shininess} <= {None, "object"}:
                        continue  # a light structure variant
                    yield ShaderVariant(
                        shading=shading, num_directional=lights, num_positional=lights, num_spot=lights,
                        **{f"use_{t}": kind is not None for t, kind in terms.items()},
                        **{f"{t}_source": kind for t, kind in terms.items()}, shininess_source=shininess,
                        specular_model="blinn-phong" if specular else None,
                        attenuation_clamp=True if lights else None, output_id=output_id,
                        local_viewer=True if specular else None, two_sided=two_sided,
                        modulate=modulate, separate_specular=separate)


def all_variants() -> Iterator[ShaderVariant]:
    """The variants the shader validation test compiles: every light structure, and every material
    configuration (see ``light_structure_variants`` and ``material_variants``)."""
    yield from light_structure_variants()
    yield from material_variants()
