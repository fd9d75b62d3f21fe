"""The WebGL2 page's edits of a scene: a light's colours and position (or direction), a material's
colours and shininess. The server applies them and sends the page the render plan of the edited
scene, because a colour that becomes zero (or stops being zero) changes the variant the plan
compiles. The lab's clamps apply (``pygl_lighting.lab.edits``), so the page's scene stays one the
scene file allows. No GL.

An edit is JSON: ``{"lights": {"1": {"diffuse": [r, g, b, a], "vector": [x, y, z]}},
"objects": {"0": {"specular": [r, g, b, a], "shininess": 40}}}``, keys the indices as strings.
"""

from __future__ import annotations

import json
import math
from typing import Any

from .errors import SceneError
from .export import web_scene
from .lab.edits import edit_light, edit_material
from .model import Scene

LIGHT_FIELDS = {"vector": 3, "ambient": 4, "diffuse": 4, "specular": 4}  # name: how many numbers
MATERIAL_FIELDS = {"emission": 4, "ambient": 4, "diffuse": 4, "specular": 4, "shininess": 1}


def editable(scene: Scene) -> dict[str, Any]:
    """What the page's controls show: each light's and each object's front material's editable values."""
    lights = [{"type": light.type, **{name: list(getattr(light, name)) for name in LIGHT_FIELDS}}
              for light in scene.lights]
    objects = [{"name": obj.name, **{name: _json_value(getattr(obj.material, name)) for name in MATERIAL_FIELDS}}
               for obj in scene.objects]
    return {"lights": lights, "objects": objects}


def apply_edits(scene: Scene, edits: Any) -> Scene:
    """``scene`` with ``edits`` (the JSON above) applied; SceneError naming the edit's path
    (``edits.lights.1.diffuse``) for anything else."""
    _require(isinstance(edits, dict) and set(edits) <= {"lights", "objects"}, "edits",
             'expected an object with "lights" and "objects"')
    for group, count, fields in (("lights", len(scene.lights), LIGHT_FIELDS),
                                 ("objects", len(scene.objects), MATERIAL_FIELDS)):
        by_index = edits.get(group, {})
        _require(isinstance(by_index, dict), f"edits.{group}", "expected an object of indices")
        for key, changes in by_index.items():
            where = f"edits.{group}.{key}"
            _require(key.isdigit() and int(key) < count, where, f"no such index (the scene has {count})")
            _require(isinstance(changes, dict) and set(changes) <= set(fields), where,
                     f"expected an object of {', '.join(fields)}")
            values = {name: _numbers(value, fields[name], f"{where}.{name}") for name, value in changes.items()}
            if group == "lights":
                scene = edit_light(scene, int(key), **values)
            else:
                scene = edit_material(scene, int(key), "front", **values)
    return scene


def page_scene(scene: Scene, size: tuple[int, int], edits_text: str) -> dict[str, Any]:
    """What the page draws: ``scene`` with ``edits_text`` (JSON, or empty for none) applied, as
    ``export.web_scene`` gives it for ``size``, with the values its controls show under "editable"."""
    if edits_text:
        try:
            edits = json.loads(edits_text)
        except json.JSONDecodeError as exc:
            raise SceneError("edits", f"invalid JSON ({exc.msg} at character {exc.pos})") from None
        scene = apply_edits(scene, edits)
    return {**web_scene(scene, size), "editable": editable(scene)}


def _json_value(value: float | tuple[float, ...]) -> float | list[float]:
    return list(value) if isinstance(value, tuple) else value


def _numbers(value: Any, count: int, where: str) -> Any:
    """``value`` as ``count`` finite numbers (a tuple, or one float for a count of 1)."""
    items = [value] if count == 1 else value
    ok = isinstance(items, list) and len(items) == count and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) for v in items)
    _require(ok, where, "expected a number" if count == 1 else f"expected {count} numbers")
    return float(items[0]) if count == 1 else tuple(float(v) for v in items)


def _require(condition: bool, where: str, rule: str) -> None:
    if not condition:
        raise SceneError(where, rule)
