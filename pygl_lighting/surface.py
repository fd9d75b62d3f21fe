"""What a surface's vertex colours and maps do to the equation, in float64. No OpenGL here.

Each material term is its constant times its source (shaders/src/pgl_material.glsl):

    k = constant            (object)      k = constant * vertex colour      (vertex)
    k = constant * texel    (texture)     n = constant * gloss, gloss = the vertex's, or texel.r

and after lighting the texture environment (shaders/src/pgl_texture_env.glsl, GL_MODULATE):

    result = (min(primary.rgb * T.rgb + secondary, 1), primary.a * T.a)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .float32 import flush_subnormals
from .lighting import SurfaceMaterial
from .model import Material, MaterialSources, TextureMap
from .textures import load_texture, sample


@dataclass(frozen=True)
class PointAttributes:
    """The material attributes at k points (geometry.Mesh's names), each None where not read: RGBA
    ``colors`` (4, k), ``gloss`` (k,), ``texcoords`` (2, k)."""

    colors: np.ndarray | None = None
    gloss: np.ndarray | None = None
    texcoords: np.ndarray | None = None


def sample_map(texture: TextureMap, uv: np.ndarray, texel_bias: float = 0.0) -> np.ndarray:
    """The (4, k) texels of ``texture`` at ``uv`` (2, k); ``texel_bias`` moves the sample position
    by that fraction of its texel coordinates (plus one texel), for the float32 allowance."""
    texels = load_texture(texture.path)
    shift: float | np.ndarray = 0.0
    if texel_bias:
        height, width = texels.shape[:2]
        shift = texel_bias * (1.0 + np.abs(uv[0]) * width + np.abs(uv[1]) * height)
    return sample(texels, uv, texture.filter, texture.wrap, shift, texture.border_color)


def surface_material(material: Material, sources: MaterialSources, points: PointAttributes,
                     texel_bias: float = 0.0) -> SurfaceMaterial:
    """``material``'s constants times each term's source at the points."""
    base = SurfaceMaterial.constant(material)

    def factor(term: str) -> np.ndarray | None:
        source = sources.of(term)  # type: ignore[arg-type]
        if source == "object":
            return None
        if source == "vertex":
            return points.gloss if term == "shininess" else points.colors
        assert points.texcoords is not None  # a mapped term's mesh has them (the scene reader checks)
        texels = sample_map(source, points.texcoords, texel_bias)
        return texels[0] if term == "shininess" else texels

    colors = {}
    for term in ("emission", "ambient", "diffuse", "specular"):
        f = factor(term)
        colors[term] = getattr(base, term) if f is None else getattr(base, term) * f
    gloss = factor("shininess")
    shininess = base.shininess if gloss is None else base.shininess * gloss
    if gloss is not None:  # the float32 product, flushed to 0 where subnormal as on the GPU
        shininess = flush_subnormals(np.asarray(shininess))
    return SurfaceMaterial(shininess=shininess, **colors)


def texture_environment(lit: np.ndarray, texture: TextureMap | None, uv: np.ndarray | None,
                        texel_bias: float = 0.0) -> np.ndarray:
    """The fragment colour (4, k) from ``lighting.shade``'s colours ``lit``, (4, k) or with the
    secondary colour (7, k): modulated by ``texture``'s texels at ``uv`` (GL_MODULATE), then the
    secondary added and clamped."""
    if texture is None:
        primary = lit[:4]
    else:
        assert uv is not None  # an object with a texture has texture coordinates (the scene reader checks)
        primary = lit[:4] * sample_map(texture, uv, texel_bias)
    # The clamp matters even with neither: per vertex, a pixel centre a hair outside its triangle
    # extrapolates the clamped vertex colours past 1.
    rgb = primary[:3] if len(lit) == 4 else primary[:3] + lit[4:]
    return np.concatenate([np.minimum(rgb, 1.0), primary[3:]])
