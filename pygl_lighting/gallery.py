"""The lecture's figures as scenes, a labelled contact sheet of their renders, and a plot of the
attenuation curves. No OpenGL here: the caller renders the scenes (``pygl-lighting gallery`` does).

Each panel is an ordinary Scene, so it can also be checked against the oracle (the tests do). The
coarse sphere is shown at each shading frequency, each render followed by its signed error heatmap
against the ideal (the float64 per-fragment oracle).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from .image_diff import diff_heatmap
from .model import (
    Camera,
    FileMesh,
    Light,
    Material,
    MaterialSources,
    PrimitiveMesh,
    Scene,
    SceneObject,
    Shading,
    TextureMap,
    Transform,
)
from .tradeoff.error import error_stats, ideal_of
from .verdict import to_rgba8

if TYPE_CHECKING:
    from .gl import Frame

BLACK = (0.0, 0.0, 0.0, 1.0)
WHITE = (1.0, 1.0, 1.0, 1.0)
PANEL_SIZE = (200, 150)
_LABEL_HEIGHT = 18
# The shading frequencies, coarsest first, as the gallery labels them.
FREQUENCY_LABELS: dict[Shading, str] = {"vertex": "per vertex", "hybrid": "hybrid", "fragment": "per fragment"}
# An error heatmap is at full brightness from this many LSB: a per-vertex highlight's error still
# shows its shape, while a 1 LSB rounding is dim.
HEATMAP_FULL_SCALE_LSB = 16

_SPHERE = PrimitiveMesh("sphere", (("rings", 48.0), ("segments", 96.0)))
_COARSE_SPHERE = PrimitiveMesh("sphere", (("rings", 8.0), ("segments", 12.0)))
_RED = Material(ambient=(0.6, 0.1, 0.1, 1.0), diffuse=(0.8, 0.15, 0.1, 1.0), specular=BLACK)
_SHINY = replace(_RED, specular=(0.9, 0.9, 0.9, 1.0), shininess=30.0)
_KEY = Light("directional", (-0.5, 0.6, 0.8), ambient=BLACK, diffuse=WHITE, specular=WHITE)


def data_file(name: str) -> Path:
    """A file shipped in ``pygl_lighting/data``: ``coloured_sphere.ply`` (a sphere whose vertex
    colours follow its position, with a gloss per vertex) and ``checker.png`` (8 x 8 cells)."""
    return Path(str(resources.files("pygl_lighting") / "data" / name))


def _sphere_scene(material: Material = _RED, lights: tuple[Light, ...] = (_KEY,), **changes) -> Scene:
    scene = Scene(
        camera=Camera(eye=(0.0, 0.0, 3.6), fov_y_deg=40.0, near=1.0, far=10.0),
        lights=lights,
        objects=(SceneObject("sphere", _SPHERE, material=material),),
        global_ambient=BLACK,
        background=(0.12, 0.12, 0.14, 1.0),
    )
    return replace(scene, **changes)


def _towards(theta_deg: float) -> tuple[float, float, float]:
    """A direction at ``theta_deg`` from the camera axis, in the horizontal plane."""
    t = math.radians(theta_deg)
    return (-math.sin(t), 0.0, math.cos(t))


def _tile(theta_deg: float) -> Scene:
    """A square facing the camera lit at ``theta_deg`` from its normal: the diffuse figures."""
    material = Material(ambient=BLACK, diffuse=(0.8, 0.8, 0.8, 1.0), specular=BLACK)
    return Scene(
        camera=Camera(eye=(0.0, 0.0, 3.0), fov_y_deg=40.0, near=1.0, far=10.0),
        lights=(Light("directional", _towards(theta_deg), ambient=BLACK, diffuse=WHITE, specular=BLACK),),
        objects=(SceneObject("tile", PrimitiveMesh("plane", (("size", 1.6),)), Transform(rotate_deg=(90.0, 0.0, 0.0)),
                             material),),
        global_ambient=BLACK,
        background=(0.12, 0.12, 0.14, 1.0),
    )


def lecture_panels() -> list[tuple[str, Scene]]:
    """(label, scene) for each figure of the lecture that the renderer supports today, the shading
    frequencies (``frequency_panels``) last."""
    return _figures() + frequency_panels()


def _figures() -> list[tuple[str, Scene]]:
    ambient_light = replace(_KEY, ambient=(0.25, 0.25, 0.25, 1.0))
    lamp = Light("positional", (0.9, 0.6, 1.6), ambient=BLACK, diffuse=WHITE, specular=WHITE,
                 attenuation=(0.2, 0.3, 0.4))
    panels = [
        ("ambient: without", _sphere_scene(lights=(replace(_KEY, vector=(-1.0, 0.2, -0.3)),))),
        ("ambient: with", _sphere_scene(lights=(replace(ambient_light, vector=(-1.0, 0.2, -0.3)),))),
    ]
    panels += [(f"diffuse: {t:g} deg", _tile(t)) for t in (0.0, 35.0, 70.0, 90.0, 110.0)]
    panels += [
        ("specular: without", _sphere_scene()),
        ("specular: with", _sphere_scene(_SHINY)),
    ]
    panels += [(f"glossiness n = {n:g}", _sphere_scene(replace(_SHINY, shininess=n))) for n in (1.0, 5.0, 10.0, 100.0)]
    panels += [
        ("Phong (R.V)^n", _sphere_scene(replace(_SHINY, shininess=20.0), specular_model="phong")),
        ("Blinn-Phong (N.H)^n", _sphere_scene(replace(_SHINY, shininess=20.0), specular_model="blinn-phong")),
        ("directional light", _sphere_scene(_SHINY, lights=(replace(_KEY, vector=(0.9, 0.6, 1.6)),))),
        ("positional light", _sphere_scene(_SHINY, lights=(lamp,), attenuation="clamped")),
        ("material per object", _two_materials()),
        ("material per vertex", _sphere_scene(_WHITE_SHINY, objects=(
            SceneObject("sphere", FileMesh(data_file("coloured_sphere.ply")), material=_WHITE_SHINY,
                        sources=MaterialSources(ambient="vertex", diffuse="vertex")),))),
        ("material per texel", _textured(sources=MaterialSources(diffuse=_CHECKER))),
        ("texture: single colour", _textured(texture=_CHECKER)),
        ("texture: separate specular", _textured(texture=_CHECKER, separate_specular=True)),
    ]
    return panels


def frequency_panels() -> list[tuple[str, Scene]]:
    """(label, scene) of the coarse sphere lit at each shading frequency, coarsest first."""
    return [(f"{label}, coarse", _coarse(shading)) for shading, label in FREQUENCY_LABELS.items()]


def rendered_panels(render: Callable[[Scene], Frame]) -> list[tuple[str, np.ndarray]]:
    """(label, RGBA8 image) of every lecture panel rendered by ``render`` (an RGBA8 render with its
    coverage ids, e.g. ``Renderer.render(scene, size, "f1", ids=True)``), each shading frequency's
    followed by its error heatmap (``error_panel``)."""
    panels = [(label, render(scene).color) for label, scene in _figures()]
    for label, scene in frequency_panels():
        frame = render(scene)
        if frame.ids is None:
            raise ValueError(f"gallery panel {label!r}: the render has no coverage ids (render with ids=True)")
        panels += [(label, frame.color), error_panel(scene, frame.color, frame.ids)]
    return panels


def error_panel(scene: Scene, image: np.ndarray, ids: np.ndarray) -> tuple[str, np.ndarray]:
    """The signed error heatmap (``image_diff.diff_heatmap``: red too bright, blue too dark) of
    ``image``, an RGBA8 render of ``scene`` with coverage ``ids``, against the 8-bit codes of its
    ideal, labelled with its shading frequency and the largest error in LSB over the covered pixels."""
    ideal = ideal_of(scene, ids)
    heatmap = diff_heatmap(image, to_rgba8(ideal.image), full_scale=HEATMAP_FULL_SCALE_LSB / 255)
    opaque = np.full((*heatmap.shape[:2], 1), 255, np.uint8)
    label = f"{FREQUENCY_LABELS[scene.shading]} error: max {error_stats(image, ideal, ids).max_lsb} LSB"
    return label, np.concatenate((heatmap, opaque), axis=-1)


_WHITE_SHINY = replace(_SHINY, ambient=(0.3, 0.3, 0.3, 1.0), diffuse=WHITE)
_CHECKER = TextureMap(data_file("checker.png"), "nearest")


def _textured(sources: MaterialSources = MaterialSources(), texture: TextureMap | None = None, **changes) -> Scene:
    """A shiny white sphere turned so its checker map shows, its terms from ``sources``, modulated by
    ``texture``."""
    obj = SceneObject("sphere", _SPHERE, Transform(rotate_deg=(20.0, 30.0, 0.0)), _WHITE_SHINY, sources=sources,
                      texture=texture)
    return _sphere_scene(_WHITE_SHINY, objects=(obj,), **changes)


def _two_materials() -> Scene:
    blue = replace(_SHINY, ambient=(0.1, 0.2, 0.6, 1.0), diffuse=(0.1, 0.3, 0.8, 1.0))
    base = _sphere_scene()
    return replace(base, camera=replace(base.camera, eye=(0.0, 0.0, 5.0)), objects=(
        SceneObject("left", _SPHERE, Transform((-0.75, 0.0, 0.0), scale=(0.7, 0.7, 0.7)), _SHINY),
        SceneObject("right", _SPHERE, Transform((0.75, 0.0, 0.0), scale=(0.7, 0.7, 0.7)), blue),
    ))


def _coarse(shading: str) -> Scene:
    scene = _sphere_scene(replace(_SHINY, shininess=20.0), shading=shading)
    return replace(scene, objects=(replace(scene.objects[0], mesh=_COARSE_SPHERE),))


def contact_sheet(panels: list[tuple[str, np.ndarray]], columns: int = 4) -> np.ndarray:
    """The labelled panels (RGBA8 images of one size) in a grid, as one RGBA8 image."""
    from PIL import Image, ImageDraw

    height, width = panels[0][1].shape[:2]
    rows = math.ceil(len(panels) / columns)
    sheet = Image.new("RGBA", (columns * width, rows * (height + _LABEL_HEIGHT)), (255, 255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for i, (label, image) in enumerate(panels):
        x, y = (i % columns) * width, (i // columns) * (height + _LABEL_HEIGHT)
        sheet.paste(Image.fromarray(image, "RGBA"), (x, y + _LABEL_HEIGHT))
        draw.text((x + 4, y + 3), label, fill=(0, 0, 0, 255))
    return np.asarray(sheet)


def attenuation_plot(path: Path, c: tuple[float, float, float] = (0.2, 0.3, 0.4), max_distance: float = 5.0) -> Path:
    """Plot the physical 1/d^2, the lecture's min(1, 1/(c0 + c1 d + c2 d^2)) and OpenGL's unclamped
    1/(c0 + c1 d + c2 d^2) against the distance d, to a PNG at ``path``."""
    import matplotlib

    matplotlib.use("Agg")  # no display needed
    import matplotlib.pyplot as plt

    d = np.linspace(0.01, max_distance, 500)
    polynomial = c[0] + c[1] * d + c[2] * d * d
    figure, axes = plt.subplots(figsize=(6.0, 4.0), dpi=100)
    axes.plot(d, 1.0 / d**2, label="physical: 1 / d²", color="0.5", linestyle="--")
    axes.plot(d, 1.0 / polynomial, label=f"OpenGL 2.1: 1 / ({c[0]:g} + {c[1]:g} d + {c[2]:g} d²)", color="tab:blue")
    axes.plot(d, np.minimum(1.0, 1.0 / polynomial), label="lecture: min(1, same)", color="tab:red")
    axes.set(xlabel="distance d", ylabel="attenuation factor", ylim=(0.0, 5.5), xlim=(0.0, max_distance),
             title="Distance attenuation of a positional light")
    axes.legend()
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)
    return path
