"""Write benchmarks/scenes/spotlights_1024.json: 1024 coloured spotlights in a 32 x 32 grid, each
pointing straight down at a large ground with 64 balls, for the README's many-lights picture.

    python benchmarks/spotlights_1024_scene.py
    pygl-lighting render benchmarks/scenes/spotlights_1024.json --size 1280x720 -o docs/many_lights.png

Point lamps with a 1/d^2 tail reach everything above culling's epsilon (1e-7) unless their
attenuation is so steep that their pools are tiny (benchmarks/scenes/lights_1024.json); a
spotlight's cone bounds its reach instead (culling's bound is 0 outside it), so each lamp here
lights a visible pool of its own and each cluster's list holds the few cones that reach it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from lamp_scenes import ball, lamp_scene, write

GRID = 32  # lamps a side
SPACING = 1.0
HEIGHT = 1.0  # the lamps' height above the ground
CUTOFF_DEG = 24.0  # a pool of radius HEIGHT tan(cutoff) ~ 0.45 spacings
GROUND = {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.7, 0.7, 0.7], "specular": [0.3, 0.3, 0.3], "shininess": 20}
BALL = {"ambient": [0.4, 0.4, 0.4], "diffuse": [0.8, 0.8, 0.8], "specular": [0.9, 0.9, 0.9], "shininess": 80}
OUT = Path(__file__).resolve().parent / "scenes" / "spotlights_1024.json"


def scene() -> dict:
    """The scene file's data."""
    rng = np.random.default_rng(2024)
    half = SPACING * (GRID - 1) / 2.0
    coords = np.linspace(-half, half, GRID)
    hues = rng.random(GRID * GRID)
    # A bright, saturated colour per lamp: the hue around the colour wheel, its brightest channel 1.
    colours = np.clip(np.abs((hues[:, None] * 6.0 + np.array([0.0, 4.0, 2.0])) % 6.0 - 3.0) - 1.0, 0.0, 1.0)
    lights = [{"type": "positional", "position": [float(coords[k % GRID]), HEIGHT, float(coords[k // GRID])],
               "spot_direction": [0, -1, 0], "spot_cutoff_deg": CUTOFF_DEG, "spot_exponent": 4,
               "attenuation": [1.0, 0.0, 0.3],
               "diffuse": [round(float(c), 4) for c in colour], "specular": [round(float(c), 4) for c in colour]}
              for k, colour in enumerate(colours)]
    balls = []
    for k in range(64):
        i, j = rng.integers(0, GRID - 1, 2)
        radius = float(rng.uniform(0.15, 0.3))
        x, z = coords[i], coords[j]  # under a lamp
        balls.append(ball(k, radius, x, z, BALL))
    camera = {"eye": [0.0, 5.0, 14.0], "target": [0.0, 0.0, 2.0], "fov_y_deg": 50.0, "near": 0.5, "far": 80.0}
    return lamp_scene(camera, [0.04, 0.04, 0.05], lights, 2.0 * half + 2 * SPACING, GROUND, balls)


def main() -> None:
    data = scene()
    write(data, OUT)
    print(f"wrote {OUT}: {len(data['lights'])} spotlights, {len(data['objects'])} objects")


if __name__ == "__main__":
    main()
