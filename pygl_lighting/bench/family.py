"""The generated family: scenes like the ones users render, drawn from stated distributions with a
fixed seed, so that no lever can be tuned to a hand-made set (``pygl-lighting bench --family``).

Scene ``i`` of a family is drawn from its own generator, seeded with ``(seed, i)``: the first N scenes
of a family are the same whatever its count, and the same seed writes byte-identical files (scene
files, mesh files written through trimesh, maps through Pillow). ``benchmarks/README.md`` states the
distributions; the constants below are them.
"""

from __future__ import annotations

import colorsys
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from ..writing import write_atomically

FAMILY_SEED = 18
FAMILY_COUNT = 48
SET_NAME = "set.json"
SIZES = ((512, 512), (640, 480), (800, 600), (1024, 768), (1280, 720), (1920, 1080))
TRIANGLES = (2_000, 400_000)  # a scene's total, log-uniform
OBJECTS = (1, 4)
LIGHTS = (1, 8)
LIGHT_TYPES = {"directional": 0.3, "point": 0.45, "spot": 0.25}
P_ATTENUATED = 0.6  # a scene's positional lights are attenuated
P_SHARED_ATTENUATION = 0.4  # ... all with one (c0, c1, c2)
P_FILE_MESH = 0.7
FILE_FORMATS = ("ply", "obj", "glb")
P_OPEN = 0.3  # a file mesh is open (a terrain, a cup, a tube) rather than closed
P_VERTEX_COLORS = 0.3  # a file mesh carries per-vertex colours (ambient and diffuse from them)
P_TEXCOORDS = 0.4  # ... or texture coordinates (then a modulating map)
P_PRIMITIVE_TEXTURE = 0.3
P_TWO_SIDED = (0.15, 0.5)  # without, with an open mesh in the scene
P_LOCAL_VIEWER = 0.5
P_SEPARATE_SPECULAR = 0.3
P_LIGHT_AMBIENT = 0.3
P_SPECULAR_WHITE = 0.3  # a light's specular colour white rather than its diffuse colour
SHININESS = (1.0, 128.0)  # log-uniform
MAPS = ("checker", "stripes", "noise")

Rng = np.random.Generator


def generate_family(folder: Path, count: int = FAMILY_COUNT, seed: int = FAMILY_SEED) -> Path:
    """Write ``count`` scenes of the family of ``seed`` into ``folder`` (scene files, ``meshes/``,
    ``maps/``) and the bench set naming them with their sizes; return the set file's path."""
    (folder / "meshes").mkdir(parents=True, exist_ok=True)
    (folder / "maps").mkdir(exist_ok=True)
    for name in MAPS:
        _write_map(folder / "maps" / f"{name}.png", name)
    entries = []
    for index in range(count):
        rng = np.random.default_rng((seed, index))
        name = f"family_{index:02d}"
        scene, size = _scene(rng, name, folder)
        _write_text(folder / f"{name}.json", json.dumps(scene, indent=1) + "\n")
        entries.append({"name": name, "file": f"{name}.json", "size": f"{size[0]}x{size[1]}"})
    bench_set = {"format": "pygl_lighting/bench-set", "version": 1, "scenes": entries}
    _write_text(folder / SET_NAME, json.dumps(bench_set, indent=1) + "\n")
    return folder / SET_NAME


def _write_text(path: Path, text: str) -> None:
    write_atomically(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))


def _log_uniform(rng: Rng, low: float, high: float) -> float:
    return float(math.exp(rng.uniform(math.log(low), math.log(high))))


def _rounded(values: Any, digits: int = 4) -> list[float]:
    return [round(float(v), digits) for v in values]


def _hue_color(hue: float, saturation: float, value: float) -> list[float]:
    return _rounded(colorsys.hsv_to_rgb(hue % 1.0, saturation, value))


def _scene(rng: Rng, name: str, folder: Path) -> tuple[dict, tuple[int, int]]:
    """One scene's data and image size."""
    size = SIZES[rng.integers(len(SIZES))]
    triangles = _log_uniform(rng, *TRIANGLES)
    count = int(rng.integers(OBJECTS[0], OBJECTS[1] + 1))
    objects, any_open = [], False
    for k in range(count):
        angle = 2 * math.pi * k / count + rng.uniform(-0.3, 0.3)
        ring = 0.0 if count == 1 else 1.7
        place = [ring * math.cos(angle), 0.0, ring * math.sin(angle)]
        obj, is_open = _object(rng, f"{name}_{k}", folder, triangles / count, place)
        objects.append(obj)
        any_open |= is_open
    two_sided = bool(rng.random() < P_TWO_SIDED[any_open])
    if two_sided:
        for obj in objects:
            if rng.random() < 0.5:
                obj["back_material"] = {"diffuse": _hue_color(rng.random(), rng.uniform(0.2, 0.8), 0.6),
                                        "specular": [0.2, 0.2, 0.2], "shininess": 8}
    scene = {
        "format": "pygl_lighting/scene", "version": 1,
        "camera": _camera(rng),
        "global_ambient": _rounded([rng.uniform(0.0, 0.25)] * 3),
        "attenuation": "unclamped",
        "local_viewer": bool(rng.random() < P_LOCAL_VIEWER),
        "two_sided": two_sided,
        "separate_specular": bool(rng.random() < P_SEPARATE_SPECULAR),
        "background": [*_rounded([rng.uniform(0.0, 0.15)] * 3), 1.0],
        "lights": _lights(rng),
        "objects": objects,
    }
    return scene, size


def _camera(rng: Rng) -> dict:
    azimuth, elevation = rng.uniform(0, 2 * math.pi), math.radians(rng.uniform(10, 45))
    distance = rng.uniform(4.5, 7.0)
    eye = [distance * math.cos(elevation) * math.cos(azimuth), distance * math.sin(elevation),
           distance * math.cos(elevation) * math.sin(azimuth)]
    return {"eye": _rounded(eye), "target": [0.0, 0.0, 0.0], "fov_y_deg": round(rng.uniform(35, 55), 1),
            "near": 0.5, "far": 30.0}


def _lights(rng: Rng) -> list[dict]:
    count = int(rng.integers(LIGHTS[0], LIGHTS[1] + 1))
    types = rng.choice(list(LIGHT_TYPES), size=count, p=list(LIGHT_TYPES.values()))
    attenuated = rng.random() < P_ATTENUATED
    shared = _attenuation(rng) if attenuated and rng.random() < P_SHARED_ATTENUATION else None
    first_hue = rng.random()
    lights = []
    for i, kind in enumerate(types):
        # distinct colours: hues spread round the circle, each light its own saturation and intensity
        intensity = rng.uniform(0.5, 1.0) * 1.5 / math.sqrt(count)
        diffuse = _hue_color(first_hue + i / count + rng.uniform(-0.05, 0.05), rng.uniform(0.1, 0.7), intensity)
        light: dict[str, Any] = {"type": "directional" if kind == "directional" else "positional"}
        azimuth, elevation = rng.uniform(0, 2 * math.pi), math.radians(rng.uniform(20, 70))
        direction = [math.cos(elevation) * math.cos(azimuth), math.sin(elevation),
                     math.cos(elevation) * math.sin(azimuth)]
        if kind == "directional":
            light["to_light"] = _rounded(direction)
        else:
            distance = rng.uniform(2.5, 5.0)
            position = [distance * d for d in direction]
            light["position"] = _rounded(position)
            light["attenuation"] = shared or (_attenuation(rng) if attenuated else [1.0, 0.0, 0.0])
            if kind == "spot":
                aim = np.array([rng.uniform(-0.5, 0.5), 0.0, rng.uniform(-0.5, 0.5)]) - np.array(position)
                light["spot_direction"] = _rounded(aim / np.linalg.norm(aim))
                light["spot_cutoff_deg"] = round(rng.uniform(15, 50), 1)
                light["spot_exponent"] = round(rng.uniform(0, 40), 1)
        light["ambient"] = (_rounded(np.array(diffuse) * rng.uniform(0.02, 0.1)) if rng.random() < P_LIGHT_AMBIENT
                            else [0.0, 0.0, 0.0])
        light["diffuse"] = diffuse
        light["specular"] = _rounded([intensity] * 3) if rng.random() < P_SPECULAR_WHITE else diffuse
        lights.append(light)
    return lights


def _attenuation(rng: Rng) -> list[float]:
    return _rounded([rng.uniform(0.6, 1.0), rng.uniform(0.0, 0.25), _log_uniform(rng, 0.01, 0.15)])


def _material(rng: Rng) -> dict:
    diffuse = _hue_color(rng.random(), rng.uniform(0.2, 0.8), rng.uniform(0.4, 0.9))
    material: dict[str, Any] = {
        "ambient": diffuse if rng.random() < 0.7 else [0.2, 0.2, 0.2],
        "diffuse": diffuse,
        "specular": _rounded([rng.uniform(0.1, 0.9)] * 3),
        "shininess": round(_log_uniform(rng, *SHININESS), 2),
    }
    if rng.random() < 0.1:
        material["emission"] = _rounded(np.array(diffuse) * 0.1)
    return material


def _object(rng: Rng, name: str, folder: Path, triangles: float, place: list[float]) -> tuple[dict, bool]:
    """A scene object of about ``triangles`` triangles at ``place``, and whether its mesh is open."""
    material = _material(rng)
    obj: dict[str, Any] = {"name": name, "material": material}
    scale = rng.uniform(0.6, 1.0)
    is_open = False
    if rng.random() < P_FILE_MESH:
        is_open = bool(rng.random() < P_OPEN)
        extra = rng.random()
        colors, texcoords = extra < P_VERTEX_COLORS, P_VERTEX_COLORS <= extra < P_VERTEX_COLORS + P_TEXCOORDS
        file_format = FILE_FORMATS[rng.integers(len(FILE_FORMATS))]
        obj["mesh"] = {"file": _write_mesh(rng, folder, name, file_format, triangles, is_open, colors, texcoords)}
        if colors:
            material["diffuse"] = {"source": "vertex"}
            if rng.random() < 0.5:
                material["ambient"] = {"source": "vertex"}
        textured = texcoords
    else:
        obj["mesh"] = _primitive(rng, triangles)
        textured = bool(rng.random() < P_PRIMITIVE_TEXTURE)
        is_open = obj["mesh"]["primitive"] == "plane"
    if textured:
        obj["texture"] = {"map": f"maps/{MAPS[rng.integers(len(MAPS))]}.png",
                          "filter": "bilinear" if rng.random() < 0.7 else "nearest"}
    obj["transform"] = {"translate": _rounded(place), "rotate_deg": _rounded([0, rng.uniform(0, 360), 0], 1),
                        "scale": round(scale, 4)}
    return obj, is_open


def _primitive(rng: Rng, triangles: float) -> dict:
    kind = ("sphere", "torus", "cube", "plane")[rng.integers(4)]
    segments, rings = _sphere_counts(triangles)  # 2 x segments x rings triangles
    if kind == "sphere":
        return {"primitive": "sphere", "segments": segments, "rings": rings}
    if kind == "torus":
        return {"primitive": "torus", "major_radius": 0.8, "minor_radius": 0.3, "segments": segments, "sides": rings}
    if kind == "cube":
        return {"primitive": "cube", "size": 1.4}
    return {"primitive": "plane", "size": 2.5, "divisions": max(2, round(math.sqrt(triangles / 2)))}


def _write_mesh(rng: Rng, folder: Path, name: str, file_format: str, triangles: float, is_open: bool,
                colors: bool, texcoords: bool) -> str:
    """Write a mesh through trimesh into ``folder/meshes/name/``; its path relative to ``folder``."""
    import trimesh
    from PIL import Image

    shapes = OPEN_SHAPES if is_open else CLOSED_SHAPES
    mesh = shapes[rng.integers(len(shapes))](triangles)
    vertices = np.asarray(mesh.vertices)
    if colors:
        rgb = np.clip(0.25 + 0.75 * (vertices - vertices.min(0)) / np.ptp(vertices, axis=0).clip(1e-9), 0, 1)
        rgba = np.c_[np.round(rgb * 255), np.full(len(vertices), 255)].astype(np.uint8)
        mesh.visual = trimesh.visual.ColorVisuals(mesh, vertex_colors=rgba)
    elif texcoords:  # a planar projection: no seam, as a scanned or modelled mesh's atlas would have
        uv = (vertices[:, [0, 2]] - vertices[:, [0, 2]].min(0)) / np.ptp(vertices[:, [0, 2]], axis=0).clip(1e-9)
        mesh.visual = trimesh.visual.TextureVisuals(uv=uv * 2.0, image=Image.new("RGB", (2, 2), (255, 255, 255)))
    mesh_folder = folder / "meshes" / name
    mesh_folder.mkdir(parents=True, exist_ok=True)
    path = mesh_folder / f"{name}.{file_format}"
    files: dict[str, bytes] = {}
    if file_format == "obj":
        text, files = trimesh.exchange.obj.export_obj(
            mesh, include_normals=True, include_color=colors, include_texture=texcoords, return_texture=True,
            mtl_name=f"{name}.mtl")
        data = text.encode("utf-8")
    elif file_format == "ply":
        data = trimesh.exchange.ply.export_ply(mesh, encoding="binary", vertex_normal=True)
    else:
        data = trimesh.exchange.gltf.export_glb(mesh)
    for file_name, content in files.items():
        _write_bytes(mesh_folder / file_name, content)
    _write_bytes(path, data)
    return path.relative_to(folder).as_posix()


def _write_bytes(path: Path, data: bytes) -> None:
    write_atomically(path, lambda temporary: temporary.write_bytes(data))


def _sphere_counts(triangles: float) -> list[int]:
    """Segments and rings, two to one, of a grid of about ``triangles`` triangles (2 a cell)."""
    n = max(3, round(math.sqrt(triangles / 4)))
    return [2 * n, n]


def _sphere(triangles: float) -> Any:
    import trimesh

    return trimesh.creation.uv_sphere(radius=0.8, count=_sphere_counts(triangles / 2))  # it doubles the rings


def _torus(triangles: float) -> Any:
    import trimesh

    major, minor = _sphere_counts(triangles)
    return trimesh.creation.torus(0.7, 0.28, major_sections=major, minor_sections=minor)


def _capsule(triangles: float) -> Any:
    import trimesh

    return trimesh.creation.capsule(height=0.8, radius=0.45, count=_sphere_counts(triangles))


def _blob(triangles: float) -> Any:
    """An icosphere pushed in and out by smooth waves: an organic closed shape."""
    import trimesh

    subdivisions = int(np.clip(round(math.log(max(triangles, 20) / 20, 4)), 1, 6))
    mesh = trimesh.creation.icosphere(subdivisions=subdivisions, radius=0.8)
    v = np.asarray(mesh.vertices)
    bump = 1 + 0.12 * np.sin(3 * v[:, 0]) * np.sin(4 * v[:, 1]) * np.sin(2 * v[:, 2] + 1)
    return trimesh.Trimesh(v * bump[:, None], mesh.faces, process=False)


def _terrain(triangles: float) -> Any:
    """A height field over a square, facing up: open."""
    import trimesh

    n = max(4, round(math.sqrt(triangles / 2)))
    x, z = np.meshgrid(np.linspace(-1.2, 1.2, n + 1), np.linspace(-1.2, 1.2, n + 1))
    y = 0.15 * np.sin(2.5 * x) * np.cos(2 * z) - 0.5
    vertices = np.c_[x.ravel(), y.ravel(), z.ravel()]
    i = np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]
    a, b, c, d = i.ravel(), i.ravel() + 1, i.ravel() + n + 1, i.ravel() + n + 2
    faces = np.r_[np.c_[a, c, b], np.c_[b, c, d]]
    return trimesh.Trimesh(vertices, faces, process=False)


def _cup(triangles: float) -> Any:
    """A sphere with its top cut off: open, its inside visible from above."""
    import trimesh

    mesh = _sphere(triangles * 1.4)
    keep = mesh.vertices[mesh.faces].mean(axis=1)[:, 1] < 0.35
    return trimesh.Trimesh(mesh.vertices, mesh.faces[keep], process=False)


def _tube(triangles: float) -> Any:
    """A cylinder without its caps: open at both ends."""
    import trimesh

    sections, rows = _sphere_counts(triangles)
    angle = np.linspace(0, 2 * np.pi, sections, endpoint=False)
    height = np.linspace(-0.6, 0.6, rows + 1)
    vertices = np.array([[0.5 * np.cos(a), h, 0.5 * np.sin(a)] for h in height for a in angle])
    r, s = np.divmod(np.arange(rows * sections), sections)
    a, b = r * sections + s, r * sections + (s + 1) % sections
    faces = np.r_[np.c_[a, b + sections, b], np.c_[a, a + sections, b + sections]]
    return trimesh.Trimesh(vertices, faces, process=False)


CLOSED_SHAPES: tuple[Callable[[float], Any], ...] = (_sphere, _torus, _capsule, _blob)
OPEN_SHAPES: tuple[Callable[[float], Any], ...] = (_terrain, _cup, _tube)


def _write_map(path: Path, kind: str) -> None:
    """A modulating map: a checker, stripes, or smooth value noise (from a fixed seed)."""
    from PIL import Image

    n = 64
    y, x = np.mgrid[0:n, 0:n]
    if kind == "checker":
        grey = np.where((x // 8 + y // 8) % 2, 0.9, 0.45)
        rgb = np.stack([grey, grey, grey], -1)
    elif kind == "stripes":
        t = 0.5 + 0.5 * np.sin(x * 2 * np.pi / 16)
        rgb = np.stack([0.5 + 0.5 * t, 0.4 + 0.3 * t, 0.3 + 0.2 * t], -1)
    else:
        coarse = np.random.default_rng(0).random((9, 9, 3))
        rgb = 0.4 + 0.6 * coarse[y // 8, x // 8]
    image = Image.fromarray(np.round(rgb * 255).astype(np.uint8), "RGB")
    write_atomically(path, lambda temporary: image.save(temporary, format="PNG"))
