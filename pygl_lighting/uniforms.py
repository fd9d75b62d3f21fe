"""Uniform data laid out as the shaders declare it. No OpenGL here.

LIGHT_DTYPE mirrors ``pgl_LightSourceParameters`` in the std140 block ``pgl_LightBlock``; its size
is checked against the driver's block size in the tests.
"""

from __future__ import annotations

import numpy as np

from .float32 import gpu_float, spot_cos_cutoff
from .model import Light
from .transforms import light_vector

LIGHT_DTYPE = np.dtype(
    [
        ("ambient", "<f4", 4),
        ("diffuse", "<f4", 4),
        ("specular", "<f4", 4),
        ("position", "<f4", 4),
        ("spotDirection", "<f4", 3),
        ("spotExponent", "<f4"),
        ("spotCosCutoff", "<f4"),
        ("constantAttenuation", "<f4"),
        ("linearAttenuation", "<f4"),
        ("quadraticAttenuation", "<f4"),
    ]
)


def pack_lights(lights: tuple[Light, ...], view: np.ndarray) -> bytes:
    """The std140 bytes of ``u_light[]``: lights moved to eye space by the view matrix."""
    block = np.zeros(len(lights), LIGHT_DTYPE)
    for i, light in enumerate(lights):
        vector = light_vector(view, light)
        if light.type == "directional":
            vector = vector / np.linalg.norm(vector)  # in float64, so no float32 underflow
        block[i]["position"] = (*vector, float(light.type == "positional"))
        spot = view[:3, :3] @ np.asarray(light.spot_direction, np.float64)
        block[i]["spotDirection"] = spot / np.linalg.norm(spot)
        block[i]["spotExponent"] = gpu_float(light.spot_exponent)
        block[i]["spotCosCutoff"] = spot_cos_cutoff(light.spot_cutoff_deg)
        block[i]["ambient"], block[i]["diffuse"], block[i]["specular"] = light.ambient, light.diffuse, light.specular
        c0, c1, c2 = light.attenuation
        block[i]["constantAttenuation"], block[i]["linearAttenuation"], block[i]["quadraticAttenuation"] = c0, c1, c2
    return block.tobytes()
