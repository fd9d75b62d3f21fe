"""Representative shader variants for the tests that compile them."""

from __future__ import annotations

from functools import cache

from pygl_lighting.interface import SAMPLERS
from pygl_lighting.knobs import NEEDS_COLOR, NEEDS_GLOSS, NEEDS_NORMAL, NEEDS_POSITION, NEEDS_TEXCOORD
from pygl_lighting.variant import ShaderVariant, all_variants


@cache
def stage_interface_variants() -> tuple[ShaderVariant, ...]:
    """One variant for each distinct interface between the two stages of a pair (which varyings
    and outputs exist)."""
    representatives: dict[tuple, ShaderVariant] = {}
    for variant in all_variants():
        representatives.setdefault(_stages(variant), variant)
    return tuple(representatives.values())


@cache
def host_interface_variants() -> tuple[ShaderVariant, ...]:
    """The stage interfaces, one variant for each set of samplers in each shading, and both light
    storages per shading and sidedness: together they give every row of the interface tables both
    values, in every stage that declares it."""
    representatives: dict[tuple, ShaderVariant] = {}
    for variant in all_variants():
        representatives.setdefault(_stages(variant), variant)
        representatives.setdefault((variant.shading, frozenset(s.name for s in SAMPLERS if s.needed(variant))), variant)
        representatives.setdefault((variant.shading, variant.light_texture, variant.two_sided), variant)
    return tuple(dict.fromkeys(representatives.values()))


def _stages(variant: ShaderVariant) -> tuple:
    needs = (NEEDS_NORMAL, NEEDS_POSITION, NEEDS_COLOR, NEEDS_GLOSS, NEEDS_TEXCOORD)
    return (variant.shading, *(n.holds(variant) for n in needs), variant.output_id, variant.two_sided, variant.modulate,
            variant.separate_specular)
