"""The lighting equation in float64 NumPy, vectorised over surface points. No OpenGL here.

    I = k_e + a_global k_a
        + sum_i f_att,i ( I_a,i k_a + I_d,i k_d max(N.L, 0) + [N.L > 0] I_s,i k_s S )

with S = (R.V)^n (Phong, R = 2(N.L)N - L) or (N.H)^n (Blinn-Phong, H = (L+V)/|L+V|), and
f_att = min(1, 1/(c0 + c1 d + c2 d^2)) (clamped, the lecture) or unclamped (OpenGL 2.1) for
positional lights, 1 for directional ones. The result is clamped to [0, 1]; alpha = k_d alpha.

Undefined cases get the same answers as pgl_lighting.frag: x^0 = 1 and normalize(0) = 0.
Every light and every term is evaluated, whatever the shader variant leaves out, so comparing
against the GPU also checks that leaving things out changed nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import AttenuationForm, Light, Material, SpecularModel


@dataclass(frozen=True)
class SpaceLight:
    """A light expressed in the space the lighting is computed in: ``vector`` is the direction
    towards the light (directional) or its position (positional)."""

    light: Light
    vector: np.ndarray


def safe_normalize(v: np.ndarray) -> np.ndarray:
    """v / |v| along the last axis, and 0 where |v| = 0."""
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, length, out=np.zeros_like(v), where=length > 0.0)


def power(base: np.ndarray, exponent: float) -> np.ndarray:
    """base^exponent for base >= 0, with x^0 = 1 for every x."""
    return np.ones_like(base) if exponent == 0.0 else base**exponent


def attenuation(c: tuple[float, float, float], d: np.ndarray, form: AttenuationForm) -> np.ndarray:
    """f_att = 1 / (c0 + c1 d + c2 d^2), clamped to at most 1 in the ``clamped`` form."""
    with np.errstate(divide="ignore"):
        att = 1.0 / (c[0] + c[1] * d + c[2] * d * d)
    return np.minimum(att, 1.0) if form == "clamped" else att


def specular_factor(N: np.ndarray, L: np.ndarray, V: np.ndarray, shininess: float, model: SpecularModel) -> np.ndarray:
    """S = max(R.V, 0)^n (Phong) or max(N.H, 0)^n (Blinn-Phong); (k, 3) unit vectors in, (k,) out."""
    if model == "phong":
        R = 2.0 * _dot(L, N)[:, None] * N - L
        cosine = np.maximum(_dot(R, V), 0.0)
    else:
        cosine = np.maximum(_dot(N, safe_normalize(L + V)), 0.0)
    return power(cosine, shininess)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("ij,ij->i", a, b)


def _rgb(color: tuple[float, ...]) -> np.ndarray:
    return np.asarray(color[:3], np.float64)


def shade(
    P: np.ndarray,
    normals: np.ndarray,
    eye: np.ndarray,
    material: Material,
    lights: list[SpaceLight],
    global_ambient: tuple[float, ...],
    specular_model: SpecularModel,
    attenuation_form: AttenuationForm,
) -> np.ndarray:
    """RGBA colour (k, 4) at surface points ``P`` (k, 3) with (not necessarily unit) ``normals``,
    seen from ``eye``; all in one space."""
    N = safe_normalize(normals)
    V = safe_normalize(eye - P)
    k_a, k_d, k_s = _rgb(material.ambient), _rgb(material.diffuse), _rgb(material.specular)
    color = np.broadcast_to(_rgb(material.emission) + _rgb(global_ambient) * k_a, P.shape).copy()
    for space_light in lights:
        light = space_light.light
        if light.type == "directional":
            L = np.broadcast_to(safe_normalize(space_light.vector), P.shape)
            att = np.ones(len(P))
        else:
            to_light = space_light.vector - P
            d = np.linalg.norm(to_light, axis=-1)
            L = safe_normalize(to_light)
            att = attenuation(light.attenuation, d, attenuation_form)
        n_dot_l = _dot(N, L)
        term = _rgb(light.ambient) * k_a + _rgb(light.diffuse) * k_d * np.maximum(n_dot_l, 0.0)[:, None]
        lit = n_dot_l > 0.0
        if lit.any():
            s = specular_factor(N[lit], L[lit], V[lit], material.shininess, specular_model)
            term[lit] += _rgb(light.specular) * k_s * s[:, None]
        color += att[:, None] * term
    alpha = np.full((len(P), 1), material.diffuse[3])
    return np.concatenate([np.clip(color, 0.0, 1.0), alpha], axis=1)
