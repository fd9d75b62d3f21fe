"""The lab's edits of a Scene: pure functions that return a new scene (dataclasses.replace). No GL.

Every edit keeps the scene within the rules of the scene file (``pygl_lighting.scene_file``), so
that whatever is tuned can be saved and read back: colours >= 0 (a material's diffuse colour and
the background in [0, 1]), exponents within the profile's range, attenuation coefficients that
are not all zero, a spotlight's cutoff in [0, 90], coordinates within the float32 range the format
allows. A value outside is clamped; an edit that the rules forbid outright raises EditRefused.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import replace
from typing import Any, Literal

import numpy as np

from pygl_lighting.model import (
    MAX_LIGHTS,
    AttenuationForm,
    Camera,
    Color,
    Light,
    ProfileName,
    Scene,
    SceneObject,
    Shading,
    SpecularModel,
    Vec3,
    map_materials,
)
from pygl_lighting.scene_file import MAX_MAGNITUDE, MIN_MAGNITUDE, PROFILES

LightKind = Literal["directional", "point", "spot"]  # as the panel names them; a spot is positional
LIGHT_KINDS: tuple[LightKind, ...] = ("directional", "point", "spot")
Side = Literal["front", "back"]
NEW_SPOT_CUTOFF_DEG = 30.0
WHITE: Color = (1.0, 1.0, 1.0, 1.0)
_MIN_ELEVATION_RAD = 0.05  # the orbit stays this far from the camera's up axis (the view must not be parallel to it)
_DISTANCE_RANGE = (0.05, 1000.0)  # of the eye from the target, while zooming


class EditRefused(Exception):
    """An edit the scene file's rules forbid; the message says why, for the user."""


# ---- light model -----------------------------------------------------------------------------

def set_profile(scene: Scene, profile: ProfileName) -> Scene:
    """Switch whose ranges the scene follows; under gl21 the attenuation becomes OpenGL's
    unclamped form, every exponent is clamped to 128 and hybrid shading becomes per vertex.
    Nothing else changes."""
    rules = PROFILES[profile]

    def allowed(shading: Shading) -> Shading:
        return "vertex" if shading == "hybrid" and not rules.hybrid else shading

    scene = replace(scene, profile=profile, attenuation=rules.attenuation or scene.attenuation)
    cap = rules.max_exponent
    return replace(
        scene,
        shading=allowed(scene.shading),
        lights=tuple(replace(l, spot_exponent=min(l.spot_exponent, cap)) for l in scene.lights),
        objects=tuple(replace(map_materials(o, lambda m: replace(m, shininess=min(m.shininess, cap))),
                              shading=None if o.shading is None else allowed(o.shading)) for o in scene.objects),
    )


def set_attenuation(scene: Scene, form: AttenuationForm) -> Scene:
    """Clamped (the lecture's min(1, ...)) or unclamped (OpenGL 2.1's) attenuation."""
    forced = PROFILES[scene.profile].attenuation
    if forced is not None and form != forced:
        raise EditRefused(f"the {scene.profile} profile uses OpenGL's {forced} attenuation; "
                          "switch the profile to lecture first")
    return replace(scene, attenuation=form)


def set_shading(scene: Scene, shading: Shading) -> Scene:
    """The scene-wide shading frequency (objects with their own keep it); gl21 has no hybrid, nor
    has a scene of more than MAX_LIGHTS lights."""
    if shading == "hybrid" and not PROFILES[scene.profile].hybrid:
        raise EditRefused(f"the {scene.profile} profile has no hybrid shading (OpenGL 2.1 lights per vertex or, "
                          "with a shader, per fragment); switch the profile to lecture first")
    if shading == "hybrid" and len(scene.lights) > MAX_LIGHTS:
        raise EditRefused(f"hybrid shading takes at most {MAX_LIGHTS} lights, not {len(scene.lights)}")
    return replace(scene, shading=shading)


def toggled(scene: Scene, switch: Literal["specular_model", "shading", "attenuation", "local_viewer",
                                          "two_sided", "separate_specular"]) -> Scene:
    """The light-model switch flipped: Phong / Blinn-Phong, per fragment / per vertex, clamped /
    unclamped, and the three booleans."""
    if switch == "specular_model":
        return replace(scene, specular_model="phong" if scene.specular_model == "blinn-phong" else "blinn-phong")
    if switch == "shading":
        return replace(scene, shading="vertex" if scene.shading == "fragment" else "fragment")
    if switch == "attenuation":
        return set_attenuation(scene, "unclamped" if scene.attenuation == "clamped" else "clamped")
    changes: dict[str, Any] = {switch: not getattr(scene, switch)}
    return replace(scene, **changes)


def set_global_ambient(scene: Scene, color: Color) -> Scene:
    return replace(scene, global_ambient=_color(color))


def set_background(scene: Scene, color: Color) -> Scene:
    return replace(scene, background=_color(color, unit=True))


# ---- lights ----------------------------------------------------------------------------------

def light_kind(light: Light) -> LightKind:
    """"directional", "point" (positional, no cone) or "spot"."""
    return "directional" if light.type == "directional" else "spot" if light.is_spot else "point"


def add_light(scene: Scene, kind: LightKind) -> Scene:
    """A white light of ``kind`` added after the others: a directional light from above and in
    front, or a positional one two units above the camera's target (a spot aims at the target)."""
    if len(scene.lights) >= MAX_LIGHTS:
        raise EditRefused(f"at most {MAX_LIGHTS} lights are supported")
    above = tuple(float(v) for v in np.add(scene.camera.target, (0.0, 2.0, 0.0)))
    light = Light("positional", above, diffuse=WHITE, specular=WHITE)  # type: ignore[arg-type]
    if kind == "directional":
        light = Light("directional", (0.0, 1.0, 0.5), diffuse=WHITE, specular=WHITE)
    elif kind == "spot":
        light = replace(light, spot_direction=(0.0, -1.0, 0.0), spot_cutoff_deg=NEW_SPOT_CUTOFF_DEG)
    return replace(scene, lights=scene.lights + (light,))


def remove_light(scene: Scene, index: int) -> Scene:
    return replace(scene, lights=scene.lights[:index] + scene.lights[index + 1:])


def set_light_kind(scene: Scene, index: int, kind: LightKind) -> Scene:
    """Light ``index`` as another kind, keeping its colours. Its vector is kept (a direction
    becomes a position and back; the zero position becomes the direction +Z); a new spot aims at
    the origin; what the new kind does not use returns to its default, so the file can say it."""
    light = scene.lights[index]
    if kind == light_kind(light):
        return scene
    defaults = Light("directional", (0.0, 0.0, 1.0))
    vector = light.vector if any(light.vector) else defaults.vector
    changed = replace(light, type="directional" if kind == "directional" else "positional", vector=vector,
                      spot_direction=defaults.spot_direction, spot_cutoff_deg=defaults.spot_cutoff_deg,
                      spot_exponent=defaults.spot_exponent)
    if kind == "directional":
        changed = replace(changed, attenuation=defaults.attenuation)
    elif kind == "spot":
        aim = tuple(-v for v in vector)
        changed = replace(changed, spot_direction=aim, spot_cutoff_deg=NEW_SPOT_CUTOFF_DEG)  # type: ignore[arg-type]
    return _with_light(scene, index, changed)


def edit_light(scene: Scene, index: int, **changes: object) -> Scene:
    """Light ``index`` with fields changed (vector, colours, attenuation, spot_direction,
    spot_cutoff_deg, spot_exponent), clamped to the format's rules; a zero direction, all-zero
    attenuation keeps the old value; the cutoff of a spot stays in [0, 90] and that of any other
    light at 180 (``set_light_kind`` makes a spot)."""
    old = scene.lights[index]
    new = replace(old, **changes)  # type: ignore[arg-type]
    cap = PROFILES[scene.profile].max_exponent
    vector = _vec3(new.vector)
    if new.type == "directional" and not any(vector):
        vector = old.vector
    spot_direction = _vec3(new.spot_direction) if any(new.spot_direction) else old.spot_direction
    cutoff = min(max(new.spot_cutoff_deg, 0.0), 90.0) if old.is_spot else old.spot_cutoff_deg
    new = replace(new, vector=vector, ambient=_color(new.ambient), diffuse=_color(new.diffuse),
                  specular=_color(new.specular), attenuation=_attenuation(new.attenuation, old.attenuation),
                  spot_direction=spot_direction, spot_cutoff_deg=cutoff,
                  spot_exponent=min(max(new.spot_exponent, 0.0), cap))
    return _with_light(scene, index, new)


def _with_light(scene: Scene, index: int, light: Light) -> Scene:
    return replace(scene, lights=scene.lights[:index] + (light,) + scene.lights[index + 1:])


# ---- materials -------------------------------------------------------------------------------

def edit_material(scene: Scene, index: int, side: Side, **changes: object) -> Scene:
    """Object ``index``'s front or back material with fields changed, clamped to the format's
    rules (the back material starts as a copy of the front one)."""
    obj = scene.objects[index]
    old = obj.material if side == "front" else obj.back_material or obj.material
    new = replace(old, **changes)  # type: ignore[arg-type]
    cap = PROFILES[scene.profile].max_exponent
    new = replace(new, emission=_color(new.emission), ambient=_color(new.ambient),
                  diffuse=_color(new.diffuse, unit=True), specular=_color(new.specular),
                  shininess=min(max(new.shininess, 0.0), cap))
    obj = replace(obj, material=new) if side == "front" else replace(obj, back_material=new)
    return _with_object(scene, index, obj)


def step_shininess(scene: Scene, index: int, up: bool) -> Scene:
    """Object ``index``'s shininess (front and back) one step up (x 1.25, from 0 to 1) or down
    (/ 1.25, from 1 to 0): the keyboard's [ and ]."""
    def step(n: float) -> float:
        if up:
            return n * 1.25 if n >= 1.0 else 1.0
        return n / 1.25 if n > 1.0 else 0.0

    sides: tuple[Side, ...] = ("front", "back") if scene.objects[index].back_material is not None else ("front",)
    for side in sides:
        obj = scene.objects[index]
        material = obj.material if side == "front" else obj.back_material
        assert material is not None
        scene = edit_material(scene, index, side, shininess=step(material.shininess))
    return scene


def set_object_specular_model(scene: Scene, index: int, model: SpecularModel | None) -> Scene:
    """Object ``index``'s own specular model, or None for the scene's."""
    return _with_object(scene, index, replace(scene.objects[index], specular_model=model))


def _with_object(scene: Scene, index: int, obj: SceneObject) -> Scene:
    return replace(scene, objects=scene.objects[:index] + (obj,) + scene.objects[index + 1:])


# ---- camera ----------------------------------------------------------------------------------

def orbit(camera: Camera, yaw: float, pitch: float) -> Camera:
    """The eye turned about the target: by ``yaw`` radians about the camera's up axis, then by
    ``pitch`` radians up (towards ``up``), staying clear of the up axis itself."""
    target = np.asarray(camera.target, np.float64)
    up = _unit(np.asarray(camera.up, np.float64))
    offset = _rotate(np.asarray(camera.eye, np.float64) - target, up, yaw)
    angle = math.acos(float(np.clip(np.dot(_unit(offset), up), -1.0, 1.0)))  # from the up axis
    turned = min(max(angle - pitch, _MIN_ELEVATION_RAD), math.pi - _MIN_ELEVATION_RAD)
    right = _unit(np.cross(up, offset))
    offset = _rotate(offset, right, turned - angle)  # about cross(up, offset), positive turns away from up
    return replace(camera, eye=_vec3(target + offset))


def zoom(camera: Camera, factor: float) -> Camera:
    """The eye moved towards (factor < 1) or away from the target, its distance kept in range."""
    target = np.asarray(camera.target, np.float64)
    offset = np.asarray(camera.eye, np.float64) - target
    distance = float(np.linalg.norm(offset))
    wanted = min(max(distance * factor, _DISTANCE_RANGE[0]), _DISTANCE_RANGE[1])
    return replace(camera, eye=_vec3(target + offset * (wanted / distance)))


def _rotate(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """``v`` rotated by ``angle`` radians about the unit ``axis`` (right-handed; Rodrigues)."""
    c, s = math.cos(angle), math.sin(angle)
    return v * c + np.cross(axis, v) * s + axis * np.dot(axis, v) * (1.0 - c)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


# ---- the format's ranges ---------------------------------------------------------------------

def _color(color: Color, unit: bool = False) -> Color:
    top = 1.0 if unit else MAX_MAGNITUDE
    return tuple(min(max(float(c), 0.0), top) for c in color)  # type: ignore[return-value]


def _vec3(v: Iterable[float]) -> Vec3:
    return tuple(min(max(float(c), -MAX_MAGNITUDE), MAX_MAGNITUDE) for c in v)  # type: ignore[return-value]


def _attenuation(wanted: Vec3, old: Vec3) -> Vec3:
    """Coefficients >= 0, each 0 or at least MIN_MAGNITUDE (the format's float32 rule); the old
    ones where all would be zero."""
    c = tuple(0.0 if v < MIN_MAGNITUDE else min(float(v), MAX_MAGNITUDE) for v in wanted)
    return c if any(c) else old  # type: ignore[return-value]
