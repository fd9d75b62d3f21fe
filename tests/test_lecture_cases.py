"""The lecture's figures as analytic values, on the GPU: a flat square facing the camera under a
directional light, with a viewer at infinity, so every pixel has the same N, L, V and H."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from pygl_lighting.model import Camera, Light, Material, PrimitiveMesh, Scene, SceneObject, Transform

BLACK = (0.0, 0.0, 0.0, 1.0)
SIZE = (32, 32)


def _square_under(light: Light, material: Material, global_ambient=BLACK, shading="fragment") -> Scene:
    """A square in the XY plane facing +Z (the camera), filling the view; V = (0, 0, 1) everywhere."""
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 3.0), fov_y_deg=30.0, near=1.0, far=10.0),
        lights=(light,),
        objects=(SceneObject("square", PrimitiveMesh("plane", (("size", 4.0),)), Transform(rotate_deg=(90.0, 0.0, 0.0)),
                             material),),
        global_ambient=global_ambient,
        local_viewer=False,
        shading=shading,
    )


def _directional(theta_deg: float, **colors) -> Light:
    """Towards the light at ``theta_deg`` from the normal (+Z), in the XZ plane."""
    t = math.radians(theta_deg)
    return Light("directional", (math.sin(t), 0.0, math.cos(t)), **({"ambient": BLACK} | colors))


def _pixels(renderer, scene: Scene) -> np.ndarray:
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    assert (frame.ids[..., 0] == 1).all(), "the square must fill the image"
    return frame.color.reshape(-1, 4).astype(np.float64)


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
@pytest.mark.parametrize("theta", [0.0, 35.0, 70.0, 90.0, 120.0])
def test_diffuse_is_the_cosine_of_the_angle(renderer, theta, shading):
    k_d = (0.9, 0.6, 0.3, 1.0)
    material = Material(ambient=BLACK, diffuse=k_d, specular=BLACK)
    light = _directional(theta, diffuse=(1.0, 1.0, 1.0, 1.0), specular=BLACK)
    expected = np.array(k_d[:3]) * max(math.cos(math.radians(theta)), 0.0)
    np.testing.assert_allclose(_pixels(renderer, _square_under(light, material, shading=shading))[:, :3],
                               np.broadcast_to(expected, (SIZE[0] * SIZE[1], 3)), atol=2e-6)


@pytest.mark.parametrize("model", ["phong", "blinn-phong"])
@pytest.mark.parametrize("n", [1.0, 5.0, 10.0, 100.0])
def test_glossiness_is_the_cosine_to_the_n(renderer, n, model):
    # L at 30 degrees, V = +Z: Blinn's H is at 15 degrees from N; Phong's R at 30 degrees from V.
    material = Material(ambient=BLACK, diffuse=(0.0, 0.0, 0.0, 1.0), specular=(1.0, 1.0, 1.0, 1.0), shininess=n)
    light = _directional(30.0, diffuse=BLACK, specular=(1.0, 1.0, 1.0, 1.0))
    scene = replace(_square_under(light, material), specular_model=model)
    angle = 15.0 if model == "blinn-phong" else 30.0
    expected = math.cos(math.radians(angle)) ** n
    # GLSL's pow may be off by a relative n ln2 2^-21 (see oracle.POW_LOG2_EPSILON).
    np.testing.assert_allclose(_pixels(renderer, scene)[:, :3], expected,
                               rtol=n * math.log(2.0) * 2.0**-21 + 1e-6, atol=1e-7)


@pytest.mark.parametrize("with_ambient, with_specular", [(False, False), (True, False), (False, True), (True, True)])
def test_terms_add_up(renderer, with_ambient, with_specular):
    """'luce finale = ambiente + riflessione diffusa + riflessione speculare + emissione'."""
    material = Material(emission=(0.05, 0.0, 0.0, 1.0), ambient=(0.5, 0.5, 0.5, 1.0), diffuse=(0.5, 0.4, 0.3, 1.0),
                        specular=(0.3, 0.3, 0.3, 1.0) if with_specular else BLACK, shininess=10.0)
    light = _directional(60.0, diffuse=(1.0, 1.0, 1.0, 1.0), specular=(1.0, 1.0, 1.0, 1.0),
                         ambient=(0.2, 0.2, 0.2, 1.0) if with_ambient else BLACK)
    global_ambient = (0.1, 0.1, 0.1, 1.0) if with_ambient else BLACK
    expected = np.array([0.05, 0.0, 0.0]) + np.array([0.5, 0.4, 0.3]) * 0.5
    if with_ambient:
        expected = expected + 0.5 * (0.1 + 0.2)
    if with_specular:
        expected = expected + 0.3 * math.cos(math.radians(30.0)) ** 10  # H at 30 degrees
    np.testing.assert_allclose(_pixels(renderer, _square_under(light, material, global_ambient))[:, :3],
                               np.broadcast_to(expected, (SIZE[0] * SIZE[1], 3)), atol=3e-6)
