"""The levers that trade run time for error, each a variant of the scene the host renders as it
renders any scene. No OpenGL here.

A variant departs from the scene as given in its shading frequency (every object), the
tessellation of its primitives (each count of rings, segments, sides or divisions scaled; mesh
files and cubes as given), the light culling epsilon (``Renderer.light_epsilon``) and the colour
target's precision. The sweep crosses every frequency with each of the other levers in turn.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Literal, get_args

from ..culling import LIGHT_EPSILON
from ..geometry import PRIMITIVE_PARAMS
from ..model import MAX_LIGHTS, MeshSource, PrimitiveMesh, Scene, Shading, with_shading
from ..scene_file import MAX_DIVISIONS, PROFILES

SHADINGS: tuple[Shading, ...] = get_args(Shading)  # every frequency the host has, read once here
TESSELLATIONS = (0.25, 0.5, 1.0, 2.0)
QUICK_TESSELLATIONS = (0.5, 1.0)
COARSE_LIGHT_EPSILON = 1.0 / 512.0  # half an 8-bit step: a skipped light may move a pixel by that much
LIGHT_EPSILONS = (0.0, COARSE_LIGHT_EPSILON)  # besides the default, LIGHT_EPSILON
QUICK_LIGHT_EPSILONS = (COARSE_LIGHT_EPSILON,)
# Colour targets by Renderer dtype; RGBA8 is the base (what render writes and the bench times).
TARGET_NAMES = {"f1": "RGBA8", "f2": "RGBA16F", "f4": "RGBA32F"}
TARGETS = ("f2", "f4")  # besides the base
QUICK_TARGETS = ("f4",)
BASE_TARGET = "f1"
Lever = Literal["shading", "tessellation", "light culling", "target"]
LEVERS: tuple[Lever, ...] = get_args(Lever)


@dataclass(frozen=True)
class Variant:
    """The scene rendered with ``shading`` on every object, its primitives' counts times
    ``tessellation``, lights culled with ``light_epsilon``, into a ``target`` (Renderer dtype)."""

    shading: Shading
    tessellation: float = 1.0
    light_epsilon: float = LIGHT_EPSILON
    target: str = BASE_TARGET

    @property
    def lever(self) -> Lever:
        """The lever this variant moves besides the shading frequency ("shading" when none)."""
        if self.tessellation != 1.0:
            return "tessellation"
        if self.light_epsilon != LIGHT_EPSILON:
            return "light culling"
        if self.target != BASE_TARGET:
            return "target"
        return "shading"

    @property
    def label(self) -> str:
        """A short name, e.g. "vertex", "fragment x0.5 mesh", "vertex eps 0.00195", "fragment RGBA32F"."""
        detail = {"shading": "", "tessellation": f" x{self.tessellation:g} mesh",
                  "light culling": f" eps {self.light_epsilon:.3g}", "target": f" {TARGET_NAMES[self.target]}"}
        return self.shading + detail[self.lever]

    def scene(self, scene: Scene) -> Scene:
        """``scene`` as this variant renders it (the epsilon and target are the renderer's)."""
        objects = tuple(dataclasses.replace(obj, mesh=tessellated(obj.mesh, self.tessellation))
                        for obj in scene.objects)
        return with_shading(dataclasses.replace(scene, objects=objects), self.shading)


def tessellated(mesh: MeshSource, factor: float) -> MeshSource:
    """A primitive with each of its counts times ``factor``, rounded, within its minimum and
    MAX_DIVISIONS; a mesh file or a primitive without counts (a cube) as it is."""
    if not isinstance(mesh, PrimitiveMesh) or factor == 1.0:
        return mesh
    given = dict(mesh.params)
    params = dict(given)
    for name, (default, minimum) in PRIMITIVE_PARAMS[mesh.kind].items():
        if minimum is not None:
            params[name] = float(min(MAX_DIVISIONS, max(minimum, round(given.get(name, default) * factor))))
    return PrimitiveMesh(mesh.kind, tuple(sorted(params.items())))


def can_tessellate(scene: Scene) -> bool:
    """Whether some object is a primitive with counts to scale."""
    return any(isinstance(obj.mesh, PrimitiveMesh) and tessellated(obj.mesh, 2.0) != obj.mesh for obj in scene.objects)


def shadings_for(scene: Scene) -> tuple[Shading, ...]:
    """The frequencies ``scene`` may take: no hybrid in the gl21 profile or past MAX_LIGHTS lights."""
    hybrid = PROFILES[scene.profile].hybrid and len(scene.lights) <= MAX_LIGHTS
    return tuple(s for s in SHADINGS if s != "hybrid" or hybrid)


def sweep_variants(scene: Scene, quick: bool = False) -> list[Variant]:
    """The variants the tradeoff sweep measures on ``scene``: every frequency with each
    tessellation (none but x1 when the scene has nothing to tessellate), then with each other
    light epsilon, then into each other target; ``quick``: fewer of each."""
    tessellations = (QUICK_TESSELLATIONS if quick else TESSELLATIONS) if can_tessellate(scene) else (1.0,)
    epsilons = QUICK_LIGHT_EPSILONS if quick else LIGHT_EPSILONS
    targets = QUICK_TARGETS if quick else TARGETS
    shadings = shadings_for(scene)
    variants = [Variant(s, tessellation=t) for s in shadings for t in tessellations]
    variants += [Variant(s, light_epsilon=e) for s in shadings for e in epsilons]
    variants += [Variant(s, target=t) for s in shadings for t in targets]
    return variants
