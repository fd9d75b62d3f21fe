"""Which shader a scene object needs: the variant key and its #defines. No OpenGL here.

A variant holds exactly what changes the compiled program: light counts per type, the specular
model, the attenuation form, which terms of the equation are non-zero. Everything a term does not
use is left out, so a scene's program contains nothing the scene does not use.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass

from .model import MAX_LIGHTS, Color, Light, Material, Scene, Shading, SpecularModel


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

    @property
    def needs_normal(self) -> bool:
        """Whether the fragment stage reads v_normal (and the vertex stage a_normal)."""
        return self.use_diffuse or self.use_specular

    @property
    def needs_position(self) -> bool:
        """Whether the fragment stage reads v_position."""
        return self.use_specular or self.num_positional > 0

    def defines(self) -> dict[str, int | str]:
        """The #defines for both stages of the pair (every knob, explicitly)."""
        return {
            "PGL_NUM_DIRECTIONAL_LIGHTS": self.num_directional,
            "PGL_NUM_POSITIONAL_LIGHTS": self.num_positional,
            "PGL_SPECULAR_MODEL": "PGL_PHONG" if self.specular_model == "phong" else "PGL_BLINN_PHONG",
            "PGL_ATTENUATION_CLAMP": int(self.attenuation_clamp is not False),
            "PGL_USE_EMISSION": int(self.use_emission),
            "PGL_USE_AMBIENT": int(self.use_ambient),
            "PGL_USE_DIFFUSE": int(self.use_diffuse),
            "PGL_USE_SPECULAR": int(self.use_specular),
            "PGL_OUTPUT_ID": int(self.output_id),
        }


def _terms(scene: Scene, material: Material) -> tuple[bool, bool, bool]:
    """(ambient, diffuse, specular): whether each term can be non-zero for this material."""
    lights = scene.lights
    ambient = _nonzero(material.ambient) and (
        _nonzero(scene.global_ambient) or any(_nonzero(l.ambient) for l in lights)
    )
    diffuse = _nonzero(material.diffuse) and any(_nonzero(l.diffuse) for l in lights)
    specular = _nonzero(material.specular) and any(_nonzero(l.specular) for l in lights)
    return ambient, diffuse, specular


def active_lights(scene: Scene, material: Material) -> tuple[Light, ...]:
    """The lights that can light this material, directional ones first (the shader's order)."""
    ambient, diffuse, specular = _terms(scene, material)

    def contributes(light: Light) -> bool:
        return (
            (ambient and _nonzero(light.ambient))
            or (diffuse and _nonzero(light.diffuse))
            or (specular and _nonzero(light.specular))
        )

    used = [l for l in scene.lights if contributes(l)]
    return tuple(l for l in used if l.type == "directional") + tuple(l for l in used if l.type == "positional")


def variant_for(scene: Scene, material: Material, output_id: bool = False) -> ShaderVariant:
    """The smallest variant that renders ``material`` under ``scene``'s lights exactly."""
    ambient, diffuse, specular = _terms(scene, material)
    lights = active_lights(scene, material)
    num_positional = sum(l.type == "positional" for l in lights)
    return ShaderVariant(
        shading=scene.shading,
        num_directional=len(lights) - num_positional,
        num_positional=num_positional,
        use_emission=_nonzero(material.emission),
        use_ambient=ambient,
        use_diffuse=diffuse,
        use_specular=specular,
        specular_model=scene.specular_model if specular else None,
        attenuation_clamp=(scene.attenuation == "clamped") if num_positional else None,
        output_id=output_id,
    )


def all_variants() -> Iterator[ShaderVariant]:
    """Every variant ``variant_for`` can return (the shader validation test compiles each)."""
    for shading, nd, np_ in itertools.product(("fragment", "vertex"), range(MAX_LIGHTS + 1), range(MAX_LIGHTS + 1)):
        if nd + np_ > MAX_LIGHTS:
            continue
        for emission, ambient, diffuse, specular, output_id in itertools.product((False, True), repeat=5):
            lights = nd + np_
            if lights and not (ambient or diffuse or specular):
                continue  # lights that no term uses are dropped
            if not lights and (diffuse or specular):
                continue  # these terms need a light
            for model in ("phong", "blinn-phong") if specular else (None,):
                for clamp in (True, False) if np_ else (None,):
                    yield ShaderVariant(shading, nd, np_, emission, ambient, diffuse, specular, model, clamp, output_id)
