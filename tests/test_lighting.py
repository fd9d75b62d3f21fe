"""The equation in float64 against values computed by hand: each term alone, the gates, attenuation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pygl_lighting.lighting import Lighting, SpaceLight, SurfaceMaterial, attenuation, power, safe_normalize, shade
from pygl_lighting.model import Light, Material

BLACK = (0.0, 0.0, 0.0, 1.0)
WHITE = (1.0, 1.0, 1.0, 1.0)
NO_MATERIAL = Material(emission=BLACK, ambient=BLACK, diffuse=(0.0, 0.0, 0.0, 1.0), specular=BLACK, shininess=0.0)


def _shade_one(material, lights, point=(0.0, 0.0, 0.0), normal=(0.0, 0.0, 1.0), eye=(0.0, 0.0, 5.0),
               global_ambient=BLACK, model="blinn-phong", form="clamped", view_direction=None) -> np.ndarray:
    lighting = Lighting(
        lights=[SpaceLight(l, np.asarray(l.vector, np.float64), np.asarray(l.spot_direction, np.float64))
                for l in lights],
        global_ambient=global_ambient, specular_model=model, attenuation_form=form,
        eye=np.asarray(eye, np.float64), view_direction=None if view_direction is None else np.asarray(view_direction))
    return shade(np.array([point], np.float64).T, np.array([normal], np.float64).T,
                 SurfaceMaterial.constant(material), lighting)[:, 0]


def _directional(theta_deg: float, **colors) -> Light:
    t = math.radians(theta_deg)
    return Light("directional", (math.sin(t), 0.0, math.cos(t)), **({"ambient": BLACK, "diffuse": BLACK,
                                                                      "specular": BLACK} | colors))


def test_emission_alone():
    m = Material(emission=(0.1, 0.2, 0.3, 1.0), ambient=BLACK, diffuse=(0, 0, 0, 1), specular=BLACK)
    np.testing.assert_allclose(_shade_one(m, []), [0.1, 0.2, 0.3, 1.0])


def test_global_ambient_times_material_ambient():
    m = Material(ambient=(0.5, 0.25, 1.0, 1.0), diffuse=(0, 0, 0, 1), specular=BLACK)
    np.testing.assert_allclose(_shade_one(m, [], global_ambient=(0.2, 0.4, 0.6, 1.0)), [0.1, 0.1, 0.6, 1.0])


def test_light_ambient_does_not_depend_on_the_normal():
    m = Material(ambient=(0.5, 0.5, 0.5, 1.0), diffuse=(0, 0, 0, 1), specular=BLACK)
    light = _directional(150.0, ambient=(0.4, 0.2, 0.0, 1.0))  # behind the surface
    np.testing.assert_allclose(_shade_one(m, [light]), [0.2, 0.1, 0.0, 1.0])


@pytest.mark.parametrize("theta, expected", [(0, 1.0), (35, math.cos(math.radians(35))),
                                             (70, math.cos(math.radians(70))), (90, 0.0), (120, 0.0), (180, 0.0)])
def test_diffuse_is_lambert_cosine_clamped_at_zero(theta, expected):
    m = replace_diffuse((0.8, 0.5, 0.2, 1.0))
    light = _directional(theta, diffuse=(1.0, 0.5, 1.0, 1.0))
    np.testing.assert_allclose(_shade_one(m, [light])[:3], np.array([0.8, 0.25, 0.2]) * expected, atol=1e-15)


def replace_diffuse(diffuse) -> Material:
    return Material(emission=BLACK, ambient=BLACK, diffuse=diffuse, specular=BLACK)


def _specular_material(n: float) -> Material:
    return Material(emission=BLACK, ambient=BLACK, diffuse=(0, 0, 0, 1), specular=(1.0, 0.5, 0.25, 1.0), shininess=n)


@pytest.mark.parametrize("n", [1.0, 5.0, 10.0, 100.0])
def test_phong_is_r_dot_v_to_the_n(n):
    # L at 30 deg from N in the XZ plane, so R is at -30 deg; V at -10 deg: angle(R, V) = 20 deg.
    light = _directional(30.0, specular=WHITE)
    v = math.radians(-10.0)
    eye = (5 * math.sin(v), 0.0, 5 * math.cos(v))
    got = _shade_one(_specular_material(n), [light], eye=eye, model="phong")
    np.testing.assert_allclose(got[:3], np.array([1.0, 0.5, 0.25]) * math.cos(math.radians(20.0)) ** n, rtol=1e-12)


@pytest.mark.parametrize("n", [1.0, 5.0, 10.0, 100.0])
def test_blinn_phong_is_n_dot_h_to_the_n(n):
    # L at 30 deg, V at 10 deg: H bisects them at 20 deg from N.
    light = _directional(30.0, specular=WHITE)
    v = math.radians(10.0)
    eye = (5 * math.sin(v), 0.0, 5 * math.cos(v))
    got = _shade_one(_specular_material(n), [light], eye=eye, model="blinn-phong")
    np.testing.assert_allclose(got[:3], np.array([1.0, 0.5, 0.25]) * math.cos(math.radians(20.0)) ** n, rtol=1e-12)


def test_specular_is_gated_by_n_dot_l():
    # L just below the surface; V mirrors it so that R.V = 1 and N.H > 0, yet no highlight.
    light = _directional(95.0, specular=WHITE)
    eye = (-5 * math.sin(math.radians(85.0)), 0.0, 5 * math.cos(math.radians(85.0)))
    for model in ("phong", "blinn-phong"):
        assert _shade_one(_specular_material(10.0), [light], eye=eye, model=model)[:3].tolist() == [0, 0, 0]


def test_shininess_zero_gives_full_specular_where_lit():
    light = _directional(80.0, specular=WHITE)
    got = _shade_one(_specular_material(0.0), [light], eye=(-5.0, 0.0, 0.1))  # R.V < 0, N.H small
    np.testing.assert_allclose(got[:3], [1.0, 0.5, 0.25])


def test_directional_light_is_not_attenuated():
    light = Light("directional", (0.0, 0.0, 1.0), ambient=BLACK, diffuse=WHITE, specular=BLACK, attenuation=(9.0, 9.0, 9.0))
    near = _shade_one(replace_diffuse(WHITE), [light], point=(0.0, 0.0, 0.0))
    far = _shade_one(replace_diffuse(WHITE), [light], point=(0.0, 0.0, -1000.0), eye=(0, 0, -995.0))
    np.testing.assert_allclose(near, far)
    np.testing.assert_allclose(near[:3], [1.0, 1.0, 1.0])


@pytest.mark.parametrize("c, d, clamped, unclamped", [
    ((1.0, 1.0, 1.0), 2.0, 1 / 7, 1 / 7),
    ((0.5, 0.0, 0.0), 3.0, 1.0, 2.0),
    ((0.0, 0.0, 1.0), 0.5, 1.0, 4.0),
    ((0.0, 0.0, 1.0), 4.0, 1 / 16, 1 / 16),
])
def test_attenuation_clamp_on_and_off(c, d, clamped, unclamped):
    assert attenuation(c, np.array([d]), "clamped")[0] == pytest.approx(clamped, rel=1e-15)
    assert attenuation(c, np.array([d]), "unclamped")[0] == pytest.approx(unclamped, rel=1e-15)


def test_positional_light_attenuates_every_term_with_distance():
    m = Material(emission=BLACK, ambient=(1.0, 1.0, 1.0, 1.0), diffuse=WHITE, specular=BLACK)
    light = Light("positional", (0.0, 0.0, 3.0), ambient=(0.1, 0.1, 0.1, 1.0), diffuse=(0.5, 0.5, 0.5, 1.0),
                  specular=BLACK, attenuation=(1.0, 0.5, 0.25))
    expected = (0.1 + 0.5) / (1.0 + 0.5 * 3.0 + 0.25 * 9.0)
    np.testing.assert_allclose(_shade_one(m, [light])[:3], [expected] * 3, rtol=1e-14)


def test_light_at_the_surface_point_lights_only_ambient():
    m = Material(emission=BLACK, ambient=WHITE, diffuse=WHITE, specular=WHITE, shininess=0.0)
    light = Light("positional", (0.0, 0.0, 0.0), ambient=(0.25, 0.25, 0.25, 1.0), diffuse=WHITE, specular=WHITE,
                  attenuation=(2.0, 0.0, 0.0))
    np.testing.assert_allclose(_shade_one(m, [light])[:3], [0.125] * 3)


def test_half_vector_of_zero_length_gives_no_blinn_highlight():
    # V = -L: H = normalize(0) = 0, so N.H = 0 and (N.H)^n = 0 for n > 0, 1 for n = 0.
    light = _directional(0.0, specular=WHITE)
    eye = (0.0, 0.0, -5.0)
    assert _shade_one(_specular_material(8.0), [light], eye=eye)[:3].tolist() == [0, 0, 0]
    np.testing.assert_allclose(_shade_one(_specular_material(0.0), [light], eye=eye)[:3], [1.0, 0.5, 0.25])


@pytest.mark.parametrize("n", [0.0, 8.0])
def test_a_point_at_the_eye_has_a_zero_view_vector(n):
    """With a local viewer, V = normalize(eye - P) = normalize(0) = 0 at the eye: Blinn-Phong's
    H is then L, so S = (N.L)^n; Phong's R.V is 0, so S = 0^n (1 for n = 0). (On screen such a point
    never covers a pixel: every triangle through the eye is seen edge-on.)"""
    light = _directional(40.0, specular=WHITE)
    k_s = np.array([1.0, 0.5, 0.25])
    blinn = _shade_one(_specular_material(n), [light], eye=(0.0, 0.0, 0.0), model="blinn-phong")
    np.testing.assert_allclose(blinn[:3], k_s * math.cos(math.radians(40.0)) ** n, rtol=1e-12)
    phong = _shade_one(_specular_material(n), [light], eye=(0.0, 0.0, 0.0), model="phong")
    np.testing.assert_allclose(phong[:3], k_s * (1.0 if n == 0.0 else 0.0), rtol=0, atol=0)


def test_zero_normal_gets_no_diffuse_or_specular():
    m = Material(emission=BLACK, ambient=(0.5, 0.5, 0.5, 1.0), diffuse=WHITE, specular=WHITE, shininess=0.0)
    light = _directional(0.0, ambient=(0.2, 0.2, 0.2, 1.0), diffuse=WHITE, specular=WHITE)
    np.testing.assert_allclose(_shade_one(m, [light], normal=(0.0, 0.0, 0.0))[:3], [0.1] * 3)


def test_result_is_clamped_and_alpha_is_diffuse_alpha():
    m = Material(emission=(2.0, 0.5, 0.0, 1.0), ambient=BLACK, diffuse=(0.0, 0.0, 0.0, 0.25), specular=BLACK)
    np.testing.assert_allclose(_shade_one(m, []), [1.0, 0.5, 0.0, 0.25])


def test_unnormalised_inputs_are_normalised():
    light = Light("directional", (0.0, 0.0, 7.0), ambient=BLACK, diffuse=WHITE, specular=BLACK)
    np.testing.assert_allclose(_shade_one(replace_diffuse(WHITE), [light], normal=(0.0, 0.0, 3.0))[:3], [1.0] * 3)


def test_helpers_define_the_undefined_cases():
    assert power(np.array([0.0]), 0.0)[0] == 1.0
    assert power(np.array([0.0]), 3.0)[0] == 0.0
    assert safe_normalize(np.zeros((3, 1))).tolist() == [[0.0], [0.0], [0.0]]


def test_zero_attenuation_denominator_is_defined():
    # c0 = 0 and the light exactly at the point: 1 clamped, 0 unclamped (never 1/0).
    assert attenuation((0.0, 0.0, 1.0), np.array([0.0]), "clamped")[0] == 1.0
    assert attenuation((0.0, 0.0, 1.0), np.array([0.0]), "unclamped")[0] == 0.0
    m = Material(emission=BLACK, ambient=WHITE, diffuse=WHITE, specular=WHITE)
    light = Light("positional", (0.0, 0.0, 0.0), ambient=(0.5, 0.5, 0.5, 1.0), attenuation=(0.0, 1.0, 0.0))
    np.testing.assert_allclose(_shade_one(m, [light], form="clamped")[:3], [0.5] * 3)
    np.testing.assert_allclose(_shade_one(m, [light], form="unclamped")[:3], [0.0] * 3)


def _spot(cutoff: float, exponent: float = 0.0, axis=(0.0, 0.0, -1.0)) -> Light:
    """A white spotlight 2 units above the surface point, pointing down along ``axis``."""
    return Light("positional", (0.0, 0.0, 2.0), ambient=BLACK, diffuse=WHITE, specular=BLACK,
                 spot_direction=axis, spot_cutoff_deg=cutoff, spot_exponent=exponent)


def test_spotlight_inside_its_cone_is_cos_to_the_exponent():
    t = math.radians(20.0)
    axis = (math.sin(t), 0.0, -math.cos(t))  # 20 degrees off the line to the point
    got = _shade_one(replace_diffuse(WHITE), [_spot(30.0, 8.0, axis)])
    np.testing.assert_allclose(got[:3], [math.cos(t) ** 8] * 3, rtol=1e-12)


def test_spotlight_outside_its_cone_lights_nothing_not_even_ambient():
    t = math.radians(31.0)
    light = replace_light(_spot(30.0, 0.0, (math.sin(t), 0.0, -math.cos(t))), ambient=(0.5, 0.5, 0.5, 1.0))
    m = Material(emission=BLACK, ambient=WHITE, diffuse=WHITE, specular=BLACK)
    assert _shade_one(m, [light])[:3].tolist() == [0.0, 0.0, 0.0]


def test_a_point_on_the_cone_edge_is_lit():
    # Axis along -z: the cone edge at 90 degrees is the plane z = 2 through the light; a point in it.
    light = _spot(90.0, 0.0)
    got = _shade_one(replace_diffuse(WHITE), [light], point=(3.0, 0.0, 2.0), normal=(-1.0, 0.0, 0.0))
    np.testing.assert_allclose(got[:3], [1.0] * 3)


def test_spot_cutoff_180_is_an_ordinary_point_light():
    assert not _spot(180.0).is_spot
    np.testing.assert_allclose(_shade_one(replace_diffuse(WHITE), [_spot(180.0, 50.0, (1.0, 0.0, 0.0))])[:3], [1.0] * 3)


def test_viewer_at_infinity_uses_one_view_direction():
    # With V = (0, 0, 1) everywhere, the Blinn highlight of a light at 40 degrees is at N.H = cos 20
    # wherever the eye is.
    light = _directional(40.0, specular=WHITE)
    far = _shade_one(_specular_material(10.0), [light], eye=(9.0, 0.0, 0.5), view_direction=(0.0, 0.0, 1.0))
    np.testing.assert_allclose(far[:3], np.array([1.0, 0.5, 0.25]) * math.cos(math.radians(20.0)) ** 10, rtol=1e-12)


def replace_light(light: Light, **changes) -> Light:
    from dataclasses import replace

    return replace(light, **changes)
