"""What the many-lamp scene generators share: a ball on the ground, and the scene file's layout
(one light or object a line, so that a diff of a regenerated file stays readable); and the
generated many-light family of ``benchmarks/many_lights.py --family``."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np


def ball(index: int, radius: float, x: float, z: float, material: dict) -> dict:
    """The scene-file object of a sphere of ``radius`` resting on the ground (y = 0) at (x, z)."""
    return {"name": f"ball_{index:02d}", "mesh": {"primitive": "sphere", "radius": round(radius, 4),
                                                  "segments": 48, "rings": 24},
            "transform": {"translate": [round(float(x), 4), round(radius, 4), round(float(z), 4)]},
            "material": material}


def lamp_scene(camera: dict, global_ambient: list[float], lights: list[dict], ground_size: float, ground: dict,
               balls: list[dict]) -> dict:
    """The scene file's data: clamped attenuation, a dark background, a square ground of
    ``ground_size`` (128 divisions) with material ``ground``, and ``balls``."""
    return {
        "format": "pygl_lighting/scene",
        "version": 1,
        "camera": camera,
        "global_ambient": global_ambient,
        "attenuation": "clamped",
        "background": [0.01, 0.01, 0.02, 1.0],
        "lights": lights,
        "objects": [{"name": "ground", "mesh": {"primitive": "plane", "size": ground_size, "divisions": 128},
                     "material": ground}, *balls],
    }


def write(data: dict, path: Path) -> None:
    """``data`` as a scene file at ``path``, a light or an object a line."""
    text = json.dumps(data, indent=None, separators=(", ", ": "))
    path.write_text(text.replace(', {"type"', ',\n  {"type"').replace(', {"name"', ',\n  {"name"') + "\n",
                    encoding="utf-8")


# The generated many-light family (benchmarks/many_lights.py --family): each scene draws
FAMILY_LIGHTS = (64, 256, 1024)  # its light count from these, uniformly
FAMILY_DIRECTIONAL = (1, 3)  # directional lights, uniform in [1, 3): dim (0.05-0.2) fill lights
FAMILY_SPOT_SHARE = 0.5  # of the positional lights: spotlights (cutoff 10-45 deg, exponent 0-16, within 30 deg of down)
FAMILY_REACH = (1.0, 3.0)  # where a lamp's bound falls to 1e-7, in lamp spacings (uniform)


def family_scene(seed: int) -> dict:
    """Scene-file data of one generated many-light scene: lamps scattered over a ground of 64
    divisions with 4-16 balls, FAMILY_* lights of random colours, seen from a random side at
    20-60 degrees of elevation."""
    from pygl_lighting.culling import LIGHT_EPSILON

    rng = np.random.default_rng(seed)
    count = int(rng.choice(FAMILY_LIGHTS))
    directional = int(rng.integers(*FAMILY_DIRECTIONAL))
    half = 64.0  # lamps 4 units apart at 1024: c2 within the scene format's 1e6
    spacing = 2.0 * half / np.sqrt(count - directional)
    lights: list[dict] = []
    for _ in range(directional):
        to_light = rng.normal(size=3)
        to_light[1] = abs(to_light[1]) + 0.5
        lights.append({"type": "directional", "to_light": [round(float(v), 4) for v in to_light],
                       "diffuse": [round(float(v), 4) for v in rng.uniform(0.05, 0.2, 3)],
                       "specular": [0.1, 0.1, 0.1]})
    for _ in range(count - directional):
        colour = [round(float(v), 4) for v in rng.uniform(0.3, 1.0, 3)]
        reach = spacing * rng.uniform(*FAMILY_REACH)
        light = {"type": "positional",
                 "position": [round(float(v), 4) for v in (rng.uniform(-half, half),
                                                                   rng.uniform(0.2, 1.5) * spacing,
                                                                   rng.uniform(-half, half))],
                 "attenuation": [1.0, 0.0, round(float((1.0 / LIGHT_EPSILON) / reach**2), 1)],
                 "ambient": [round(0.02 * c, 4) for c in colour], "diffuse": colour, "specular": colour}
        if rng.random() < FAMILY_SPOT_SHARE:
            tilt, turn = np.radians(rng.uniform(0.0, 30.0)), rng.uniform(0.0, 2.0 * np.pi)
            light |= {"spot_direction": [round(float(np.sin(tilt) * np.cos(turn)), 4), round(float(-np.cos(tilt)), 4),
                                         round(float(np.sin(tilt) * np.sin(turn)), 4)],
                      "spot_cutoff_deg": round(float(rng.uniform(10.0, 45.0)), 2),
                      "spot_exponent": round(float(rng.uniform(0.0, 16.0)), 2)}
        lights.append(light)
    material = {"ambient": [0.3, 0.3, 0.3], "diffuse": [0.7, 0.7, 0.7], "specular": [0.4, 0.4, 0.4], "shininess": 24}
    balls = [ball(k, float(rng.uniform(2.0, 6.0)), rng.uniform(-half / 2, half / 2), rng.uniform(-half / 2, half / 2),
                  material | {"shininess": float(rng.uniform(8.0, 96.0))}) for k in range(int(rng.integers(4, 17)))]
    azimuth, elevation = rng.uniform(0.0, 2.0 * np.pi), np.radians(rng.uniform(20.0, 60.0))
    eye = 1.2 * half * np.array([np.cos(elevation) * np.cos(azimuth), np.sin(elevation),
                                 np.cos(elevation) * np.sin(azimuth)])
    camera = {"eye": [round(float(v), 4) for v in eye], "target": [0.0, 0.0, 0.0], "fov_y_deg": 50.0,
              "near": 0.5, "far": 300.0}
    data = lamp_scene(camera, [0.05, 0.05, 0.05], lights, 2.0 * half, material, balls)
    data["objects"][0]["mesh"]["divisions"] = 64
    return data
