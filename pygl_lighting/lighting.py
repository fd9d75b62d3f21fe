"""The lighting equation in float64 NumPy, vectorised over surface points. No OpenGL here.

    I = k_e + a_global k_a
        + sum_i f_att,i spot_i ( I_a,i k_a + I_d,i k_d max(N.L, 0) + [N.L > 0] I_s,i k_s S )

with S = (R.V)^n (Phong, R = 2(N.L)N - L) or (N.H)^n (Blinn-Phong, H = (L+V)/|L+V|), and
f_att = min(1, 1/(c0 + c1 d + c2 d^2)) (clamped, the lecture) or unclamped (OpenGL 2.1) for
positional lights, 1 for directional ones; spot_i = max(-L.D, 0)^e inside a spotlight's cone
(-L.D >= cos(cutoff)), 0 outside, 1 for other lights. V points to the eye, or is the view direction
for a viewer at infinity. The result is clamped to [0, 1]; alpha = k_d alpha. With separate
specular, the specular terms form a second sum, clamped on its own (the texture environment adds
it after modulating the first; see ``surface.texture_environment``).

Undefined cases get the same answers as shaders/src/pgl_lighting.glsl: x^0 = 1, normalize(0) = 0,
and f_att where its denominator is 0.
Every light and every term is evaluated, whatever the shader variant leaves out, so comparing
against the GPU also checks that leaving things out changed nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .float32 import gpu_float, spot_cos_cutoff
from .model import AttenuationForm, Light, Material, SpecularModel


@dataclass(frozen=True)
class SpaceLight:
    """A light expressed in the space the lighting is computed in: ``vector`` is the direction
    towards the light (directional) or its position (positional); ``spot_direction`` the axis of
    its cone (spotlights)."""

    light: Light
    vector: np.ndarray
    spot_direction: np.ndarray


@dataclass(frozen=True)
class Lighting:
    """Everything but the material that the equation needs, in the space it is computed in."""

    lights: list[SpaceLight]
    global_ambient: tuple[float, ...]
    specular_model: SpecularModel
    attenuation_form: AttenuationForm
    eye: np.ndarray  # the viewer's position, for a local viewer
    view_direction: np.ndarray | None = None  # towards a viewer at infinity; None: local viewer


@dataclass(frozen=True)
class Switches:
    """The equation's on/off factors at k points, a row per light: the specular gate [N.L > 0],
    and whether the point is inside a spotlight's cone (-L.D >= cos(cutoff); True for other lights).
    ``shade`` decides them itself unless given; the oracle gives them to shade each side of an edge."""

    gate: np.ndarray  # (lights, k) bool
    cone: np.ndarray  # (lights, k) bool


@dataclass(frozen=True)
class Edges:
    """Where k points lie relative to each light's switches, a row per light: ``gate`` is N.L,
    ``cone`` is -L.D - cos(cutoff) (+inf for lights without a cone), ``distance`` the distance to
    the light (+inf for directional lights); and ``normal_length`` (k,) is |normal| before it was
    normalised. The oracle bounds how far float32 arithmetic may move the points across them."""

    gate: np.ndarray
    cone: np.ndarray
    distance: np.ndarray
    normal_length: np.ndarray

    def switches(self) -> Switches:
        """The switches as the equation decides them: N.L > 0, and -L.D >= cos(cutoff)."""
        return Switches(self.gate > 0.0, self.cone >= 0.0)


@dataclass(frozen=True)
class SurfaceMaterial:
    """The material at k surface points: RGBA ``emission``, ``ambient``, ``diffuse``, ``specular``
    (4, k) or (4, 1) for a constant, and ``shininess`` (k,) or a number, as the shader receives it."""

    emission: np.ndarray
    ambient: np.ndarray
    diffuse: np.ndarray
    specular: np.ndarray
    shininess: np.ndarray | float

    @classmethod
    def constant(cls, material: Material) -> SurfaceMaterial:
        """``material``'s uniforms, the same at every point."""
        def column(color: tuple[float, ...]) -> np.ndarray:
            return np.asarray(color, np.float64)[:, None]

        # The exponent as the shader receives it: x^n jumps at n = 0, where a tiny n may end up.
        return cls(column(material.emission), column(material.ambient), column(material.diffuse),
                   column(material.specular), gpu_float(material.shininess))


# Vectors below are component-first, (3, k): each component a contiguous row, which keeps the
# element-wise arithmetic fast.


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per-column dot product of (3, k) vectors (either may be (3, 1))."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def safe_normalize(v: np.ndarray) -> np.ndarray:
    """v / |v| for (3, k) vectors, and 0 where |v| = 0."""
    length = np.sqrt(dot(v, v))
    inverse = np.divide(1.0, length, out=np.zeros_like(length), where=length > 0.0)
    return v * inverse


def unit_direction(v: tuple[float, ...] | np.ndarray) -> np.ndarray:
    """A constant direction (3,) as a unit column (3, 1), scaled first so that a tiny or huge
    vector neither underflows nor overflows; 0 for the zero vector."""
    v = np.asarray(v, np.float64)
    largest = np.abs(v).max()
    return np.zeros((3, 1)) if largest == 0.0 else safe_normalize((v / largest)[:, None])


def power(base: np.ndarray, exponent: np.ndarray | float) -> np.ndarray:
    """base^exponent for base >= 0, with x^0 = 1 for every x (NumPy's 0.0**0.0 is 1, too)."""
    return np.ones_like(base) if np.isscalar(exponent) and exponent == 0.0 else base**exponent


def attenuation(c: tuple[float, float, float], d: np.ndarray, form: AttenuationForm) -> np.ndarray:
    """f_att = 1 / (c0 + c1 d + c2 d^2), clamped to at most 1 in the ``clamped`` form. Where the
    denominator is 0 (c0 = 0 at d = 0): 1 clamped, 0 unclamped."""
    denominator = c[0] + c[1] * d + c[2] * d * d
    if form == "clamped":
        return 1.0 / np.maximum(denominator, 1.0)
    return np.divide(1.0, denominator, out=np.zeros_like(denominator), where=denominator > 0.0)


def specular_factor(N: np.ndarray, L: np.ndarray, V: np.ndarray, shininess: np.ndarray | float,
                    model: SpecularModel) -> np.ndarray:
    """S = max(R.V, 0)^n (Phong, R = 2(L.N)N - L) or max(N.H, 0)^n (Blinn-Phong, H = (L+V)/|L+V|);
    (3, k) unit vectors in, (k,) out."""
    if model == "phong":
        R = 2.0 * dot(L, N) * N - L
        cosine = np.maximum(dot(R, V), 0.0)
    else:
        cosine = np.maximum(dot(N, safe_normalize(L + V)), 0.0)
    return power(cosine, shininess)


def _rgb(color: tuple[float, ...]) -> np.ndarray:
    return np.asarray(color[:3], np.float64)[:, None]


def spot_cosine(L: np.ndarray, space_light: SpaceLight) -> np.ndarray:
    """-L.D, the cosine of the angle between the spotlight's axis and the direction to the point; (k,)."""
    return -dot(L, unit_direction(space_light.spot_direction))


def spot_factor(cosine: np.ndarray, light: Light, inside: np.ndarray) -> np.ndarray:
    """max(-L.D, 0)^e where ``inside`` the cone (-L.D >= cos(cutoff), the edge included), else 0;
    ``cosine`` is -L.D, (k,) in and out."""
    return np.where(inside, power(np.maximum(cosine, 0.0), gpu_float(light.spot_exponent)), 0.0)


def _toward(space_light: SpaceLight, P: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """L (3, k), the unit vector from the points ``P`` to the light, and their distance to it (k,),
    None for a directional light."""
    if space_light.light.type == "directional":
        return unit_direction(space_light.vector), None
    to_light = np.asarray(space_light.vector, np.float64)[:, None] - P
    return safe_normalize(to_light), np.sqrt(dot(to_light, to_light))


def edges(P: np.ndarray, normals: np.ndarray, lighting: Lighting) -> Edges:
    """Where the points ``P`` (3, k) with ``normals`` (3, k) lie relative to each light's switches."""
    N = safe_normalize(normals)
    count, k = len(lighting.lights), P.shape[1]
    gate, cone, distance = np.empty((count, k)), np.full((count, k), np.inf), np.full((count, k), np.inf)
    for i, space_light in enumerate(lighting.lights):
        L, d = _toward(space_light, P)
        gate[i] = dot(N, L)
        if d is not None:
            distance[i] = d
        if space_light.light.is_spot:
            cone[i] = spot_cosine(L, space_light) - spot_cos_cutoff(space_light.light.spot_cutoff_deg)
    return Edges(gate, cone, distance, np.sqrt(dot(normals, normals)))


def shade(P: np.ndarray, normals: np.ndarray, material: SurfaceMaterial, lighting: Lighting,
          separate_specular: bool = False, switches: Switches | None = None) -> np.ndarray:
    """The RGBA colour (4, k), clamped to [0, 1], at surface points ``P`` (3, k) with (not
    necessarily unit) ``normals`` (3, k), all in the space of ``lighting``. With
    ``separate_specular``, (7, k): the primary colour without the specular terms, then the
    secondary RGB colour, their sum clamped on its own. ``switches``: the gates and cones as given
    instead of as the points decide them (see ``Switches``)."""
    k = P.shape[1]
    N = safe_normalize(normals)
    if lighting.view_direction is None:
        V = safe_normalize(np.asarray(lighting.eye, np.float64)[:, None] - P)
    else:
        V = safe_normalize(np.asarray(lighting.view_direction, np.float64)[:, None])
    k_a, k_d, k_s = material.ambient[:3], material.diffuse[:3], material.specular[:3]
    color = np.broadcast_to(material.emission[:3] + _rgb(lighting.global_ambient) * k_a, (3, k)).copy()
    specular = np.zeros((3, k)) if separate_specular else color  # where the specular terms go
    for i, space_light in enumerate(lighting.lights):
        light = space_light.light
        L, d = _toward(space_light, P)
        att = 1.0 if d is None else attenuation(light.attenuation, d, lighting.attenuation_form)
        if light.is_spot:
            cosine = spot_cosine(L, space_light)
            inside = cosine >= spot_cos_cutoff(light.spot_cutoff_deg) if switches is None else switches.cone[i]
            att = att * spot_factor(cosine, light, inside)
        n_dot_l = dot(N, L)
        gate = n_dot_l > 0.0 if switches is None else switches.gate[i]
        s = np.where(gate, specular_factor(N, L, V, material.shininess, lighting.specular_model), 0.0)
        color += att * (_rgb(light.ambient) * k_a + _rgb(light.diffuse) * k_d * np.maximum(n_dot_l, 0.0))
        specular += _rgb(light.specular) * k_s * (att * s)  # (k,) products first: one pass over (3, k)
    alpha = np.broadcast_to(material.diffuse[3:], (1, k))
    parts = [color, alpha, specular] if separate_specular else [color, alpha]
    return np.clip(np.concatenate(parts), 0.0, 1.0)
