"""Scenes with many lights for the tests, built in code: a lit ground, a few spheres, a grid of lamps."""

from __future__ import annotations

import numpy as np

from pygl_lighting.model import Camera, Light, Material, PrimitiveMesh, Scene, SceneObject, Transform

GROUND = Material(ambient=(0.2, 0.2, 0.2, 1.0), diffuse=(0.7, 0.7, 0.7, 1.0), specular=(0.4, 0.4, 0.4, 1.0),
                  shininess=24.0)
BALL = Material(ambient=(0.3, 0.3, 0.3, 1.0), diffuse=(0.6, 0.5, 0.4, 1.0), specular=(0.9, 0.9, 0.9, 1.0),
                shininess=60.0)


def lamp_grid(count: int, span: float, height: float, quadratic: float, seed: int = 0) -> tuple[Light, ...]:
    """``count`` point lights on a square grid (filled row by row) over [-span, span]^2 at
    ``height``, with random colours and attenuation (1, 0, ``quadratic``)."""
    side = int(np.ceil(np.sqrt(count)))
    rng = np.random.default_rng(seed)
    coords = np.linspace(-span, span, side)
    lights = []
    for k in range(count):
        x, z = coords[k % side], coords[k // side]
        r, g, b = (float(c) for c in 0.3 + 0.7 * rng.random(3))
        lights.append(Light("positional", (float(x), height, float(z)), ambient=(0.02 * r, 0.02 * g, 0.02 * b, 1.0),
                            diffuse=(r, g, b, 1.0), specular=(r, g, b, 1.0), attenuation=(1.0, 0.0, quadratic)))
    return tuple(lights)


def lamp_grid_scene(count: int, span: float = 4.0, quadratic: float = 40.0, divisions: int = 16, **changes) -> Scene:
    """A ground (a plane of ``divisions`` squares a side) and three spheres under ``count`` lamps,
    seen from above and in front."""
    from dataclasses import replace

    scene = Scene(
        camera=Camera(eye=(0.0, 4.0, 7.0), target=(0.0, 0.0, 0.0), fov_y_deg=50.0, near=0.5, far=30.0),
        lights=lamp_grid(count, span, 0.4, quadratic),
        objects=(SceneObject("ground", PrimitiveMesh("plane", (("divisions", float(divisions)), ("size", 2.0 * span + 2.0))),
                             material=GROUND),
                 *(SceneObject(f"ball_{i}", PrimitiveMesh("sphere", (("rings", 16.0), ("segments", 32.0))),
                               Transform((x, 0.35, z), (0.0, 0.0, 0.0), (0.35, 0.35, 0.35)), BALL)
                   for i, (x, z) in enumerate(((-1.5, 0.5), (0.2, -0.4), (1.6, 1.2))))),
        global_ambient=(0.05, 0.05, 0.05, 1.0),
        background=(0.0, 0.0, 0.0, 1.0),
    )
    return replace(scene, **changes)


def lamps_everywhere_scene(**changes) -> Scene:
    """1024 lamps whose 1/d^2 tails reach the whole ground: at a ground point the lamps beyond the
    8 strongest still add several LSB, so no list may cut any; the ground is a plane of 128
    squares a side (16641 vertices)."""
    return lamp_grid_scene(1024, quadratic=40.0, divisions=128, **changes)
