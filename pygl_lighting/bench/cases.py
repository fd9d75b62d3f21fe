"""What the bench times on each scene: ours per vertex and per fragment, and the peers that must
render the same image as one of ours (with ``--peers``).

The scene's own shading and specular model are replaced by each case's, so that the same scene
file gives every case; a Phong case of ours runs only to pair with VTK's own Phong shader.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..model import Scene, Shading, SpecularModel


@dataclass(frozen=True)
class Case:
    """``engine`` renders the scene with ``shading`` and ``specular_model``; a peer's image must
    match that of the case named ``reproduces`` (ours), and its median is the ratio's divisor."""

    name: str
    engine: str  # "ours", "fixed-function" (EGL), "fixed-function, OSMesa" or "vtk"
    shading: Shading
    specular_model: SpecularModel
    reproduces: str | None = None

    def scene(self, scene: Scene) -> Scene:
        """``scene`` with this case's shading and specular model on every object."""
        objects = tuple(dataclasses.replace(o, specular_model=None, shading=None) for o in scene.objects)
        return dataclasses.replace(scene, shading=self.shading, specular_model=self.specular_model, objects=objects)


OURS_VERTEX = Case("ours, per vertex", "ours", "vertex", "blinn-phong")
OURS_FRAGMENT = Case("ours, per fragment", "ours", "fragment", "blinn-phong")
OURS_PHONG = Case("ours, per fragment, Phong", "ours", "fragment", "phong")
FIXED_FUNCTION = Case("GL fixed function", "fixed-function", "vertex", "blinn-phong", OURS_VERTEX.name)
FIXED_FUNCTION_OSMESA = Case("GL fixed function, OSMesa", "fixed-function, OSMesa", "vertex", "blinn-phong",
                             OURS_VERTEX.name)
VTK_BLINN_PHONG = Case("VTK, Blinn-Phong", "vtk", "fragment", "blinn-phong", OURS_FRAGMENT.name)
VTK_PHONG = Case("VTK, Phong", "vtk", "fragment", "phong", OURS_PHONG.name)

# What each of the render plan's skips saves: ours with it turned off, against ours (the ratio is
# ours with the skips / ours without).
SKIP_CASES = (
    Case("per vertex, nothing skipped", "ours, nothing skipped", "vertex", "blinn-phong", OURS_VERTEX.name),
    Case("per fragment, nothing skipped", "ours, nothing skipped", "fragment", "blinn-phong", OURS_FRAGMENT.name),
    Case("per fragment, every light", "ours, every light", "fragment", "blinn-phong", OURS_FRAGMENT.name),
    Case("per fragment, every object", "ours, every object", "fragment", "blinn-phong", OURS_FRAGMENT.name),
    Case("per fragment, back faces drawn", "ours, back faces", "fragment", "blinn-phong", OURS_FRAGMENT.name),
)

# Table order: each of ours next to its peer, then the skips.
ALL_CASES = (OURS_VERTEX, FIXED_FUNCTION, FIXED_FUNCTION_OSMESA, OURS_FRAGMENT, VTK_BLINN_PHONG, OURS_PHONG, VTK_PHONG,
             *SKIP_CASES)


def select_cases(engines: set[str]) -> list[Case]:
    """The cases the available ``engines`` can run: ours per vertex and per fragment always, each
    peer whose engine is there, and our Phong case only beside VTK's."""
    peers = [case for case in ALL_CASES if case.reproduces and case.engine in engines]
    wanted = {OURS_VERTEX.name, OURS_FRAGMENT.name} | {c.name for c in peers} | {c.reproduces for c in peers}
    return [case for case in ALL_CASES if case.name in wanted]
