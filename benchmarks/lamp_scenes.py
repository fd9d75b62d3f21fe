"""What the many-lamp scene generators share: a ball on the ground, and the scene file's layout
(one light or object a line, so that a diff of a regenerated file stays readable)."""

from __future__ import annotations

import json
from pathlib import Path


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
