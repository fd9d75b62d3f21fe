"""Small scenes for the tests, built in code."""

from __future__ import annotations

from dataclasses import replace

from pygl_lighting.model import Camera, Light, Material, PrimitiveMesh, Scene, SceneObject, Transform

SHINY = Material(ambient=(0.3, 0.2, 0.1, 1.0), diffuse=(0.7, 0.4, 0.2, 1.0), specular=(0.8, 0.8, 0.8, 1.0),
                 emission=(0.02, 0.0, 0.03, 1.0), shininess=40.0)
SUN = Light("directional", (0.4, 0.8, 0.6), ambient=(0.05, 0.05, 0.05, 1.0), diffuse=(0.9, 0.85, 0.8, 1.0),
            specular=(1.0, 1.0, 1.0, 1.0))
LAMP = Light("positional", (1.5, 1.0, 2.0), ambient=(0.02, 0.03, 0.02, 1.0), diffuse=(0.5, 0.6, 0.9, 1.0),
             specular=(0.7, 0.7, 0.9, 1.0), attenuation=(0.4, 0.2, 0.1))


def sphere_scene(**changes) -> Scene:
    """A lit sphere, both kinds of light, seen from the front."""
    scene = Scene(
        camera=Camera(eye=(0.3, 0.6, 3.5), target=(0.0, 0.0, 0.0), fov_y_deg=40.0, near=0.5, far=20.0),
        lights=(SUN, LAMP),
        objects=(SceneObject("sphere", PrimitiveMesh("sphere", (("rings", 24.0), ("segments", 48.0))), material=SHINY),),
        global_ambient=(0.1, 0.1, 0.12, 1.0),
        background=(0.1, 0.2, 0.3, 1.0),
    )
    return replace(scene, **changes)


def with_material(scene: Scene, **changes) -> Scene:
    """``scene`` with every object's material changed."""
    return replace(scene, objects=tuple(replace(o, material=replace(o.material, **changes)) for o in scene.objects))


def primitives_scene() -> Scene:
    """One of each primitive, with rotations and a non-uniform scale (normals need the inverse transpose)."""
    return sphere_scene(
        camera=Camera(eye=(0.5, 2.5, 6.0), target=(0.0, 0.3, 0.0), fov_y_deg=45.0, near=0.5, far=30.0),
        objects=(
            SceneObject("floor", PrimitiveMesh("plane", (("divisions", 4.0), ("size", 6.0))), material=SHINY),
            SceneObject("ellipsoid", PrimitiveMesh("sphere"), Transform((-1.4, 0.8, 0.0), (0.0, 30.0, 20.0), (0.5, 0.9, 0.7)), SHINY),
            SceneObject("torus", PrimitiveMesh("torus"), Transform((1.3, 0.7, 0.3), (60.0, 10.0, 0.0), (0.8, 0.8, 0.8)), SHINY),
            SceneObject("cube", PrimitiveMesh("cube"), Transform((0.0, 0.5, -1.2), (15.0, 40.0, 0.0), (1.0, 0.6, 1.4)), SHINY),
        ),
    )
