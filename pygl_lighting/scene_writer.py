"""Writing a Scene as a scene file (JSON, format "pygl_lighting/scene", version 1): exactly what
``load_scene`` reads back, so a scene tuned in memory (in ``pygl-lighting lab``) is a file that
``pygl-lighting render`` and ``check`` accept.

Every field is written explicitly (no profile default is relied on); mesh files and maps are
written relative to the file's folder. Before anything is written, the data is read back with
``parse_scene`` and compared with the scene: a scene that breaks a rule of the format, or holds a
value the format cannot express, is a SceneError naming the field, and no file is written.
"""

from __future__ import annotations

import json
import os
from dataclasses import fields, is_dataclass
from pathlib import Path
from typing import Any

from .errors import SceneError
from .geometry import PRIMITIVE_PARAMS
from .model import (
    IDENTITY_MATRIX,
    MATERIAL_TERMS,
    Camera,
    FileMesh,
    GltfPrimitive,
    Light,
    Material,
    MaterialSources,
    MeshPart,
    MeshSource,
    Scene,
    SceneObject,
    TextureMap,
    Transform,
)
from .scene_file import FORMAT, VERSION, parse_scene
from .writing import write_atomically

_INLINE_WIDTH = 100  # an object or array that fits in this many characters is written on one line


def scene_data(scene: Scene, base_dir: Path) -> dict[str, Any]:
    """``scene`` as the JSON data of a scene file in ``base_dir`` (file names relative to it)."""
    return {
        "format": FORMAT,
        "version": VERSION,
        "profile": scene.profile,
        "camera": record_data(scene.camera, Camera),
        "global_ambient": list(scene.global_ambient),
        "specular_model": scene.specular_model,
        "attenuation": scene.attenuation,
        "shading": scene.shading,
        "local_viewer": scene.local_viewer,
        "two_sided": scene.two_sided,
        "separate_specular": scene.separate_specular,
        "background": list(scene.background),
        **({"budget": str(scene.budget)} if scene.budget is not None else {}),
        "lights": [light_data(light) for light in scene.lights],
        "objects": [object_data(obj, base_dir, f"objects[{n}]") for n, obj in enumerate(scene.objects)],
    }


def scene_json(scene: Scene, base_dir: Path) -> str:
    """The text of ``scene``'s file in ``base_dir``, checked as the module says; SceneError if the
    scene cannot be written exactly."""
    data = scene_data(scene, base_dir)
    read_back = parse_scene(json.loads(json.dumps(data)), base_dir=base_dir)
    if read_back != scene:
        where = _first_difference(scene, read_back, "") or ""
        raise SceneError(where, "this value cannot be written to a scene file exactly (it would read back "
                                "differently)")
    return _format(data, 0) + "\n"


def write_scene(scene: Scene, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
    """Write ``scene`` to ``path``; return the path. The text goes to a temporary file in the same
    folder first, then is renamed over ``path``, so no reader ever sees half a file.
    FileExistsError if ``path`` exists and not ``overwrite``; SceneError (nothing written) if the
    scene cannot be written exactly; OSError if the folder cannot be written."""
    path = Path(path)
    folder = path.parent.resolve()
    text = scene_json(scene, folder)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path}: already exists (not replaced)")
    write_atomically(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))
    return path


def record_data(value: Any, cls: type) -> dict[str, Any]:
    """Every field of a Camera or Transform (``cls``), tuples as lists."""
    return {f.name: _plain(getattr(value, f.name)) for f in fields(cls)}


def _plain(value: Any) -> Any:
    return list(value) if isinstance(value, tuple) else value


def light_data(light: Light) -> dict[str, Any]:
    """A light as a scene file's light record."""
    data: dict[str, Any] = {"type": light.type}
    if light.type == "directional":
        data["to_light"] = list(light.vector)
    else:
        data.update(position=list(light.vector), attenuation=list(light.attenuation),
                    spot_direction=list(light.spot_direction), spot_cutoff_deg=light.spot_cutoff_deg,
                    spot_exponent=light.spot_exponent)
    data.update(ambient=list(light.ambient), diffuse=list(light.diffuse), specular=list(light.specular))
    return data


def object_data(obj: SceneObject, base_dir: Path, where: str) -> dict[str, Any]:
    """An object as a scene file's object record, file names relative to ``base_dir``; ``where`` its path."""
    data: dict[str, Any] = {
        "name": obj.name,
        "mesh": _mesh(obj.mesh, base_dir, f"{where}.mesh"),
        "transform": record_data(obj.transform, Transform),
        "material": _material(obj.material, obj.sources, base_dir),
    }
    if obj.back_material is not None:
        data["back_material"] = _material(obj.back_material, MaterialSources(), base_dir)
    if obj.texture is not None:
        data["texture"] = _texture_fields(obj.texture, base_dir)
    if obj.specular_model is not None:
        data["specular_model"] = obj.specular_model
    if obj.shading is not None:
        data["shading"] = obj.shading
    return data


def _mesh(mesh: MeshSource, base_dir: Path, where: str) -> dict[str, Any]:
    if isinstance(mesh, MeshPart):
        raise SceneError(where, "a part of a mesh (the error budget's split of an object) has no scene-file "
                                "form; write the scene before choosing within a budget")
    if isinstance(mesh, FileMesh):
        return {"file": _relative(mesh.path, base_dir)}
    if isinstance(mesh, GltfPrimitive):
        matrix = {} if mesh.matrix == IDENTITY_MATRIX else {"matrix": list(mesh.matrix)}
        return {"gltf": _relative(mesh.path, base_dir), "mesh": mesh.mesh, "primitive": mesh.primitive, **matrix}
    params = PRIMITIVE_PARAMS[mesh.kind]
    # Division counts are integers in the format; the model holds them as floats.
    return {"primitive": mesh.kind, **{name: int(value) if params[name][1] is not None else value
                                       for name, value in mesh.params}}


def _material(material: Material, sources: MaterialSources, base_dir: Path) -> dict[str, Any]:
    """Each term's constant, or its source with the constant as its factor."""
    data: dict[str, Any] = {}
    for term in MATERIAL_TERMS:
        value = _plain(getattr(material, term))
        source = sources.of(term)
        if source == "object":
            data[term] = value
        elif source == "vertex":
            data[term] = {"source": "vertex", "factor": value}
        else:
            data[term] = {"source": "texture", "factor": value, **_texture_fields(source, base_dir)}
    return data


def _texture_fields(texture: TextureMap, base_dir: Path) -> dict[str, Any]:
    data: dict[str, Any] = {"map": _relative(texture.path, base_dir), "filter": texture.filter,
                            "wrap": list(texture.wrap)}
    if "border" in texture.wrap:  # the format takes a border colour only with a border wrap
        data["border_color"] = list(texture.border_color)
    return data


def _relative(path: Path, base_dir: Path) -> str:
    """``path`` relative to ``base_dir`` (with '..' where needed), '/'-separated."""
    return Path(os.path.relpath(path, base_dir)).as_posix()


def _first_difference(a: Any, b: Any, where: str) -> str | None:
    """The field path of the first value that differs between two scenes (or parts of them)."""
    if is_dataclass(a) and type(a) is type(b):
        for f in fields(a):
            if f.compare:
                found = _first_difference(getattr(a, f.name), getattr(b, f.name), f"{where}.{f.name}".lstrip("."))
                if found is not None:
                    return found
        return None
    if isinstance(a, tuple) and isinstance(b, tuple) and len(a) == len(b) and any(is_dataclass(v) for v in a):
        for i, (x, y) in enumerate(zip(a, b)):
            found = _first_difference(x, y, f"{where}[{i}]")
            if found is not None:
                return found
        return None
    return None if a == b else where


def _format(value: Any, indent: int, prefix: int = 0) -> str:
    """JSON with an object or array on one line when it fits (after ``prefix`` characters at
    ``indent``), else one member per line."""
    inline = json.dumps(value, allow_nan=False)
    if not isinstance(value, (dict, list)) or indent + prefix + len(inline) <= _INLINE_WIDTH:
        return inline
    inner = indent + 2
    if isinstance(value, dict):
        members = [f"{' ' * inner}{json.dumps(k)}: {_format(v, inner, len(json.dumps(k)) + 2)}"
                   for k, v in value.items()]
        return "{\n" + ",\n".join(members) + "\n" + " " * indent + "}"
    return "[\n" + ",\n".join(" " * inner + _format(v, inner) for v in value) + "\n" + " " * indent + "]"
