"""Which shader a scene object needs: the variant key and its #defines. No OpenGL here.

A variant holds exactly what changes the compiled program: light counts per type, the specular
model, the attenuation form, which terms of the equation are non-zero. Everything a term does not
use is left out, so a scene's program contains nothing the scene does not use.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass

from .model import MAX_LIGHTS, Color, Light, Scene, SceneObject, Shading, SpecularModel, lit_materials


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


def variant_for(scene: Scene, obj: SceneObject, output_id: bool = False) -> ShaderVariant:
    """The smallest variant that renders ``obj`` under ``scene``'s lights exactly."""
    ambient, diffuse, specular = _terms(scene, obj)
    lights = active_lights(scene, obj)
    num_spot = sum(l.is_spot for l in lights)
    num_point = sum(l.type == "positional" for l in lights) - num_spot
    return ShaderVariant(
        shading=scene.shading,
        num_directional=len(lights) - num_point - num_spot,
        num_positional=num_point,
        num_spot=num_spot,
        use_emission=any(_nonzero(m.emission) for m in lit_materials(scene, obj)),
        use_ambient=ambient,
        use_diffuse=diffuse,
        use_specular=specular,
        specular_model=scene.specular_model if specular else None,
        attenuation_clamp=(scene.attenuation == "clamped") if num_point + num_spot else None,
        output_id=output_id,
        local_viewer=scene.local_viewer if specular else None,
        two_sided=scene.two_sided,
    )


def all_variants() -> Iterator[ShaderVariant]:
    """Every variant ``variant_for`` can return (the shader validation test compiles each)."""
    counts = [c for c in itertools.product(range(MAX_LIGHTS + 1), repeat=3) if sum(c) <= MAX_LIGHTS]
    for shading, two_sided, (nd, np_, ns) in itertools.product(("fragment", "vertex"), (False, True), counts):
        for emission, ambient, diffuse, specular, output_id in itertools.product((False, True), repeat=5):
            lights = nd + np_ + ns
            if lights and not (ambient or diffuse or specular):
                continue  # lights that no term uses are dropped
            if not lights and (diffuse or specular):
                continue  # these terms need a light
            for model, local in itertools.product(("phong", "blinn-phong"), (True, False)) if specular else [(None, None)]:
                for clamp in (True, False) if np_ + ns else (None,):
                    yield ShaderVariant(shading, nd, np_, emission, ambient, diffuse, specular, model, clamp,
                                        output_id, ns, local, two_sided)
