"""Write benchmarks/scenes/lights_1024.json: 1024 attenuated point lamps over a large lit ground,
with 64 small balls beside some of them, where no point of the ground is reached by more than 8 lamps above
culling's epsilon (1e-7 per channel); the script checks that on a fine grid of ground points
(cells' centres and lamps' feet included) before it writes.

    python benchmarks/lights_1024_scene.py

Each lamp's attenuation is chosen so that its largest contribution falls to the epsilon at
REACH x the grid's spacing: within that distance of any point there are at most 5 lamps of the
grid (4 at a cell's centre, 1 + 4 under a lamp; the next ring is at sqrt(2) spacings). With
f_att ~ 1/(c2 d^2), a lamp lights its surroundings visibly (above 1/255) only within about 1/200 of
its reach: the picture is of bright pools under the lamps, nearest the camera the largest.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from lamp_scenes import ball, lamp_scene, write

from pygl_lighting.culling import LIGHT_EPSILON

GRID = 32  # lamps a side
SPACING = 4.0
REACH = 1.4  # spacings: where a lamp's bound falls to the epsilon
HEIGHT = 0.0005  # the lamps' height above the ground: f_att = 0.9 at their feet
GROUND = {"ambient": [0.6, 0.6, 0.6], "diffuse": [0.6, 0.6, 0.6], "specular": [0.5, 0.5, 0.5], "shininess": 30}
BALL = {"ambient": [0.5, 0.45, 0.4], "diffuse": [0.5, 0.45, 0.4], "specular": [0.6, 0.6, 0.6], "shininess": 60}
LAMP_AMBIENT = 1.0  # the lamp's ambient colour, times its diffuse one
OUT = Path(__file__).resolve().parent / "scenes" / "lights_1024.json"


def _strength(colour: np.ndarray, material: dict) -> float:
    """culling.light_strengths for one lamp and material: the brightest channel of its three terms."""
    k = {term: np.asarray(material[term]) for term in ("ambient", "diffuse", "specular")}
    return float((LAMP_AMBIENT * colour * k["ambient"] + colour * k["diffuse"] + colour * k["specular"]).max())


def scene() -> dict:
    """The scene file's data."""
    rng = np.random.default_rng(1024)
    half = SPACING * (GRID - 1) / 2.0
    coords = np.linspace(-half, half, GRID)
    colours = 0.35 + 0.65 * rng.random((GRID * GRID, 3))
    colours /= colours.max(axis=1, keepdims=True)  # every lamp's brightest channel is 1
    strongest = max(_strength(np.ones(3), m) for m in (GROUND, BALL))
    reach = REACH * SPACING
    quadratic = (strongest / LIGHT_EPSILON - 1.0) / reach**2  # strongest / (1 + c2 reach^2) = epsilon
    lights = [{"type": "positional", "position": [float(coords[k % GRID]), HEIGHT, float(coords[k // GRID])],
               "attenuation": [1.0, 0.0, round(quadratic * 1.001, 1)],  # rounded up: the reach only shrinks
               "ambient": [round(LAMP_AMBIENT * c, 4) for c in colour],
               "diffuse": [round(float(c), 4) for c in colour], "specular": [round(float(c), 4) for c in colour]}
              for k, colour in enumerate(colours)]
    # A lamp is visible (above 1/255) only within about 1/200 of its reach: the camera stands low
    # beside one lamp, looking across its pool of light and the grid beyond; 64 small balls stand
    # on the ground beside the 8 x 8 lamps ahead, close enough to them to be lit.
    centre = GRID // 2
    foot = np.array([coords[centre], 0.0, coords[centre]])
    eye = [round(float(v), 4) for v in foot + (-0.09, 0.035, 0.09)]
    target = [round(float(v), 4) for v in foot + (0.03, 0.0, -0.03)]
    balls = []
    for k in range(64):
        i, j = centre + k % 8, centre - k // 8
        radius = float(rng.uniform(0.003, 0.006))
        angle = rng.uniform(0.0, 2.0 * np.pi)
        x, z = coords[i] + 0.012 * np.cos(angle), coords[j] + 0.012 * np.sin(angle)
        balls.append(ball(k, radius, x, z, BALL))
    camera = {"eye": eye, "target": target, "fov_y_deg": 60.0, "near": 0.002, "far": 400.0}
    return lamp_scene(camera, [0.05, 0.05, 0.06], lights, 2.0 * half + 2 * SPACING, GROUND, balls)


def most_lamps_reaching(data: dict, samples: int = 400) -> int:
    """The most lamps whose bound at one point of the ground (a fine grid of points over it,
    cells' centres and lamps' feet included) is above the epsilon."""
    lamps = np.array([l["position"] for l in data["lights"]])
    c2 = np.array([l["attenuation"][2] for l in data["lights"]])
    strongest = max(_strength(np.ones(3), m) for m in (GROUND, BALL))
    half = data["objects"][0]["mesh"]["size"] / 2.0
    most = 0
    for x in np.linspace(-half, half, samples + 1):
        points = np.stack([np.full(samples + 1, x), np.zeros(samples + 1), np.linspace(-half, half, samples + 1)], 1)
        d2 = ((points[:, None, :] - lamps[None]) ** 2).sum(axis=2)
        most = max(most, int((strongest / (1.0 + c2 * d2) > LIGHT_EPSILON).sum(axis=1).max()))
    return most


def main() -> None:
    data = scene()
    most = most_lamps_reaching(data)
    if most > 8:
        sys.exit(f"{most} lamps reach a point of the ground above {LIGHT_EPSILON}: at most 8 wanted")
    write(data, OUT)
    print(f"wrote {OUT}: {len(data['lights'])} lamps, {len(data['objects'])} objects, "
          f"at most {most} lamps reach a ground point above {LIGHT_EPSILON:g}")


if __name__ == "__main__":
    main()
