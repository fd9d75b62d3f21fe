"""What the lab is tuning, without a window: the scene with the user's values, the per-term and
per-light toggles, the selection, and the scene the renderer is given. No GL.

A toggle never changes the user's values: ``shown_scene`` derives the scene to draw, with a
hidden term's colours zeroed (the render plan then picks a variant without that term) and the
lights that are switched off left out. What Save writes is the user's scene, or the toggled view
when asked for (``saved_scene``).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Literal

from pygl_lighting.model import Color, Light, Scene, SceneObject, map_materials

Term = Literal["emission", "ambient", "diffuse", "specular"]
TERMS: tuple[Term, ...] = ("emission", "ambient", "diffuse", "specular")


@dataclass(frozen=True)
class LabState:
    """``scene`` holds the user's values (camera included); ``hidden_terms`` the terms switched
    off; ``lights_off`` the indices of the lights switched off; ``selected`` the object the
    shininess keys change."""

    scene: Scene
    hidden_terms: frozenset[Term] = frozenset()
    lights_off: frozenset[int] = frozenset()
    selected: int = 0


def toggle_term(state: LabState, term: Term) -> LabState:
    return replace(state, hidden_terms=state.hidden_terms ^ {term})


def toggle_light(state: LabState, index: int) -> LabState:
    return replace(state, lights_off=state.lights_off ^ {index})


def select_next_object(state: LabState) -> LabState:
    return replace(state, selected=(state.selected + 1) % len(state.scene.objects))


def with_scene(state: LabState, scene: Scene) -> LabState:
    """``state`` on another scene (an edit's result, or a reload): toggles of lights that no longer
    exist are dropped, the selection kept in range."""
    return replace(state, scene=scene, lights_off=frozenset(i for i in state.lights_off if i < len(scene.lights)),
                   selected=min(state.selected, len(scene.objects) - 1))


def without_light(state: LabState, index: int, scene: Scene) -> LabState:
    """``state`` after light ``index`` was removed, giving ``scene``: the later lights' toggles move down."""
    off = frozenset(i - (i > index) for i in state.lights_off if i != index)
    return with_scene(replace(state, lights_off=off), scene)


def reloaded(state: LabState, loaded: Scene, previous_file: Scene) -> LabState:
    """``state`` on a scene read again from its file: the file's values replace the user's, but the
    camera the user orbited to stays unless the file's camera itself changed."""
    camera = state.scene.camera if loaded.camera == previous_file.camera else loaded.camera
    return with_scene(state, replace(loaded, camera=camera))


def shown_scene(state: LabState) -> Scene:
    """The scene to draw: the lights switched off left out, and each hidden term zeroed where it
    comes from: emission in the materials; ambient, diffuse and specular in the lights (and the
    global ambient), which leaves every material, and so the result's alpha, as it is."""
    scene, hidden = state.scene, state.hidden_terms
    lights = tuple(_light_without(light, hidden) for i, light in enumerate(scene.lights) if i not in state.lights_off)
    ambient = _black(scene.global_ambient) if "ambient" in hidden else scene.global_ambient
    objects = scene.objects if "emission" not in hidden else tuple(_without_emission(o) for o in scene.objects)
    return replace(scene, lights=lights, global_ambient=ambient, objects=objects)


def saved_scene(state: LabState, toggled_view: bool) -> Scene:
    """What Save writes: the user's scene, or with ``toggled_view`` the scene as shown."""
    return shown_scene(state) if toggled_view else state.scene


def _black(color: Color) -> Color:
    return (0.0, 0.0, 0.0, color[3])


def _light_without(light: Light, hidden: frozenset[Term]) -> Light:
    changes: dict[str, Any] = {term: _black(getattr(light, term)) for term in hidden if term != "emission"}
    return replace(light, **changes)


def _without_emission(obj: SceneObject) -> SceneObject:
    return map_materials(obj, lambda m: replace(m, emission=_black(m.emission)))
