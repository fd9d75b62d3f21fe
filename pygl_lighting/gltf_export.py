"""A scene written as a glTF 2.0 file (``.gltf`` with its buffer embedded, or ``.glb``), as
docs/scene-format.md ("glTF 2.0 files") states: one node per object (its mesh in object space,
placed by translation, rotation and scale), the camera, each light a ``KHR_lights_punctual`` light, each material as
``KHR_materials_common`` and, for other viewers, the metal-rough core. What those cannot say (a
light's ambient, a general attenuation, a spot exponent, material sources, the scene's settings) is
in ``extras.pygl_lighting``, the scene-file record of each, so that ``load_scene`` reads back the
same scene; ``notes`` name what other viewers will not show. Maps are referred to by their files,
relative to the glTF file.
"""

from __future__ import annotations

import base64
import json
import math
import os
import struct
import urllib.parse
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import __version__
from .errors import SceneError
from .geometry import build_mesh
from .gltf_document import GLTF_SUFFIXES
from .gltf_materials import COMMON
from .gltf_mesh import GLOSS_ATTRIBUTE
from .gltf_scene import EXTRAS, GENERATOR, LIGHTS
from .model import (
    MATERIAL_TERMS,
    Light,
    Material,
    MeshSource,
    Scene,
    SceneObject,
    TextureMap,
    Transform,
    specular_model_of,
)
from .scene_writer import scene_data, scene_json
from .transforms import model_matrix, unit_vector

_FILTERS = {"nearest": 9728, "bilinear": 9729}
_WRAPS = {"repeat": 10497, "clamp": 33071, "mirror": 33648, "border": 33071}  # glTF has no border: clamp
_ARRAY_BUFFER, _ELEMENT_ARRAY_BUFFER = 34962, 34963
_FLOAT, _UNSIGNED_INT = 5126, 5125
_SETTINGS_LEFT_OUT = ("format", "version", "camera", "lights", "objects")


@dataclass(frozen=True)
class GltfFile:
    """A glTF file's bytes, and what viewers other than pygl-lighting will not show of the scene."""

    content: bytes
    notes: tuple[str, ...]


def gltf_file(scene: Scene, path: Path) -> GltfFile:
    """``scene`` as the glTF file ``path`` (its suffix picks JSON or GLB; maps relative to its
    folder). SceneError naming the field for a scene that has no exact form (as ``scene_json``)."""
    if path.suffix.lower() not in GLTF_SUFFIXES:
        raise SceneError("", f"{path}: a glTF file's name must end in .gltf or .glb")
    folder = path.parent.resolve()
    scene_json(scene, folder)  # the scene-file records below must read back exactly
    builder = _Builder(scene, folder)
    document = builder.document()
    binary = bytes(builder.binary)
    if path.suffix.lower() == ".glb":
        document["buffers"] = [{"byteLength": len(binary)}]
        return GltfFile(_glb(document, binary), tuple(builder.notes))
    document["buffers"] = [{"byteLength": len(binary),
                            "uri": "data:application/octet-stream;base64," + base64.b64encode(binary).decode()}]
    return GltfFile((json.dumps(document, indent=1, allow_nan=False) + "\n").encode(), tuple(builder.notes))


def _glb(document: dict[str, Any], binary: bytes) -> bytes:
    """A GLB file: the header, the JSON chunk (padded with spaces), the binary chunk (with zeros)."""
    text = json.dumps(document, allow_nan=False, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


class _Builder:
    """The document's arrays and the binary buffer, filled object by object."""

    def __init__(self, scene: Scene, folder: Path) -> None:
        self.scene = scene
        self.folder = folder
        self.records = scene_data(scene, folder)
        self.binary = bytearray()
        self.notes: list[str] = []
        self.arrays: dict[str, list[dict[str, Any]]] = {key: [] for key in (
            "nodes", "meshes", "materials", "accessors", "bufferViews", "images", "samplers", "textures")}
        self.primitives: dict[MeshSource, dict[str, Any]] = {}
        self.indices: dict[tuple[str, Any], int] = {}

    def document(self) -> dict[str, Any]:
        camera = self._camera()
        objects = [self._object(i, obj) for i, obj in enumerate(self.scene.objects)]
        lights = [self._light(i, light) for i, light in enumerate(self.scene.lights)]
        settings = {key: value for key, value in self.records.items() if key not in _SETTINGS_LEFT_OUT}
        document: dict[str, Any] = {
            "asset": {"version": "2.0", "generator": f"{GENERATOR} {__version__}"},
            "extensionsUsed": [COMMON, *([LIGHTS] if lights else [])],
            "scene": 0,
            "scenes": [{"nodes": [camera, *objects, *lights], "extras": {EXTRAS: {"settings": settings}}}],
            "cameras": [{"type": "perspective", "perspective": {
                "yfov": math.radians(self.scene.camera.fov_y_deg), "znear": self.scene.camera.near,
                "zfar": self.scene.camera.far}}],
            **{key: values for key, values in self.arrays.items() if values},
        }
        if lights:
            document["extensions"] = {LIGHTS: {"lights": [_khr_light(light) for light in self.scene.lights]}}
        return document

    def _add(self, key: str, item: dict[str, Any]) -> int:
        self.arrays[key].append(item)
        return len(self.arrays[key]) - 1

    def _once(self, key: str, identity: Any, make: Any) -> int:
        """The index of the ``key`` item for ``identity``, made (``make()``) the first time."""
        if (key, identity) not in self.indices:
            self.indices[(key, identity)] = self._add(key, make())
        return self.indices[(key, identity)]

    # ---- nodes ----------------------------------------------------------------------------------

    def _camera(self) -> int:
        camera = self.scene.camera
        forward = unit_vector(np.subtract(camera.target, camera.eye, dtype=np.float64))
        right = unit_vector(np.cross(forward, camera.up))
        axes = np.column_stack([right, np.cross(right, forward), -forward])  # glTF's camera looks down -Z
        return self._add("nodes", {"name": "camera", "camera": 0, "translation": list(camera.eye),
                                   "rotation": _quaternion(axes),
                                   "extras": {EXTRAS: {"camera": self.records["camera"]}}})

    def _object(self, index: int, obj: SceneObject) -> int:
        record = {key: value for key, value in self.records["objects"][index].items() if key not in ("name", "mesh")}
        primitive = dict(self._primitive(obj.mesh), material=self._material(index, obj))
        mesh = self._add("meshes", {"name": obj.name, "primitives": [primitive]})
        return self._add("nodes", {"name": obj.name, "mesh": mesh, **_trs(obj.transform),
                                   "extras": {EXTRAS: {"object": record}}})

    def _light(self, index: int, light: Light) -> int:
        node: dict[str, Any] = {"name": f"light {index}", "extensions": {LIGHTS: {"light": index}},
                                "extras": {EXTRAS: {"light": self.records["lights"][index]}}}
        if light.type == "directional":
            node["rotation"] = _quaternion(_axes_towards(-np.array(light.vector, np.float64)))
        else:
            node["translation"] = list(light.vector)
            if light.is_spot:
                node["rotation"] = _quaternion(_axes_towards(np.array(light.spot_direction, np.float64)))
        lost = _light_losses(light, self.scene)
        if lost:
            self.notes.append(f"lights[{index}]: KHR_lights_punctual cannot say {', '.join(lost)}: other viewers "
                              f"show it without (pygl-lighting reads it exactly from extras.{EXTRAS})")
        return self._add("nodes", node)

    # ---- meshes, materials, textures ------------------------------------------------------------

    def _primitive(self, source: MeshSource) -> dict[str, Any]:
        """The attributes and indices of a mesh, in object space; each mesh's data written once."""
        if source not in self.primitives:
            mesh = build_mesh(source)
            attributes = {"POSITION": self._accessor(mesh.positions, "VEC3", bounds=True),
                          "NORMAL": self._accessor(mesh.normals / np.linalg.norm(mesh.normals, axis=1)[:, None],
                                                   "VEC3")}
            if mesh.texcoords is not None:  # glTF's (0, 0) is the image's top-left
                attributes["TEXCOORD_0"] = self._accessor(np.column_stack([mesh.texcoords[:, 0],
                                                                           1.0 - mesh.texcoords[:, 1]]), "VEC2")
            if mesh.colors is not None:
                attributes["COLOR_0"] = self._accessor(mesh.colors, "VEC4")
            if mesh.gloss is not None:
                attributes[GLOSS_ATTRIBUTE] = self._accessor(mesh.gloss[:, None], "SCALAR")
            indices = self._accessor(mesh.indices.reshape(-1, 1), "SCALAR", _UNSIGNED_INT)
            self.primitives[source] = {"attributes": attributes, "indices": indices, "mode": 4}
        return self.primitives[source]

    def _accessor(self, values: np.ndarray, kind: str, component: int = _FLOAT, bounds: bool = False) -> int:
        data = np.ascontiguousarray(values, "<f4" if component == _FLOAT else "<u4")
        self.binary += b"\0" * (-len(self.binary) % 4)
        target = _ELEMENT_ARRAY_BUFFER if component == _UNSIGNED_INT else _ARRAY_BUFFER
        view = self._add("bufferViews", {"buffer": 0, "byteOffset": len(self.binary), "byteLength": data.nbytes,
                                         "target": target})
        self.binary += data.tobytes()
        accessor: dict[str, Any] = {"bufferView": view, "componentType": component, "count": len(data), "type": kind}
        if bounds:  # required of POSITION (glTF §3.7.2.1)
            accessor.update(min=data.min(axis=0).tolist(), max=data.max(axis=0).tolist())
        return self._add("accessors", accessor)

    def _material(self, index: int, obj: SceneObject) -> int:
        """KHR_materials_common with this object's constants (its diffuse map where it has one), and
        the metal-rough core nearest them for viewers without it (the inverse of the import's map)."""
        m: Material = obj.material
        values: dict[str, Any] = {term: list(getattr(m, term)) for term in ("ambient", "diffuse", "specular",
                                                                            "emission")}
        values["shininess"] = m.shininess
        pbr: dict[str, Any] = {"baseColorFactor": list(m.diffuse), "metallicFactor": 0.0,
                               "roughnessFactor": (2.0 / (m.shininess + 2.0)) ** 0.25}
        diffuse = obj.sources.diffuse
        if isinstance(diffuse, TextureMap):
            values["diffuse"] = pbr["baseColorTexture"] = {"index": self._texture(diffuse)}
        sourced = [term for term in MATERIAL_TERMS if obj.sources.of(term) != "object"
                   and not (term == "diffuse" and isinstance(diffuse, TextureMap))]
        lost = [f"the {term} term's source" for term in sourced]
        lost += ["the modulating texture"] * (obj.texture is not None)
        if lost:
            self.notes.append(f"objects[{index}] {obj.name!r}: KHR_materials_common cannot say {', '.join(lost)}: "
                              f"other viewers show the constants (pygl-lighting reads it exactly from extras.{EXTRAS})")
        technique = "PHONG" if specular_model_of(self.scene, obj) == "phong" else "BLINN"
        return self._add("materials", {
            "name": obj.name, "pbrMetallicRoughness": pbr, "emissiveFactor": [min(c, 1.0) for c in m.emission[:3]],
            "doubleSided": self.scene.two_sided, "extensions": {COMMON: {"technique": technique, "values": values}}})

    def _texture(self, texture: TextureMap) -> int:
        image = self._once("images", texture.path, lambda: {"uri": _relative_uri(texture.path, self.folder)})
        sampler = self._once("samplers", (texture.filter, texture.wrap), lambda: {
            "magFilter": _FILTERS[texture.filter], "minFilter": _FILTERS[texture.filter],
            "wrapS": _WRAPS[texture.wrap[0]], "wrapT": _WRAPS[texture.wrap[1]]})
        return self._once("textures", (image, sampler), lambda: {"source": image, "sampler": sampler})


def _khr_light(light: Light) -> dict[str, Any]:
    """A light as KHR_lights_punctual says it nearest: colour × intensity its diffuse colour, and a
    positional light's c2 folded into the intensity (inverse square: I / d² = diffuse / (c2 d²))."""
    rgb = light.diffuse[:3]
    peak = max(rgb)
    scale = light.attenuation[2] if light.type == "positional" and light.attenuation[2] > 0.0 else 1.0
    data: dict[str, Any] = {"type": "directional" if light.type == "directional" else
                            "spot" if light.is_spot else "point",
                            "color": [c / peak for c in rgb] if peak else [1.0, 1.0, 1.0], "intensity": peak / scale}
    if light.is_spot:
        cone = math.radians(light.spot_cutoff_deg)
        data["spot"] = {"innerConeAngle": cone, "outerConeAngle": cone}
    return data


def _light_losses(light: Light, scene: Scene) -> list[str]:
    """What of ``light`` KHR_lights_punctual (as ``_khr_light`` writes it) does not say."""
    lost = []
    if any(light.ambient[:3]):
        lost.append("its ambient colour")
    if light.specular[:3] != light.diffuse[:3]:
        lost.append("a specular colour other than its diffuse")
    if light.type == "positional":
        if light.attenuation[:2] != (0.0, 0.0) or light.attenuation[2] == 0.0:
            lost.append(f"the attenuation {list(light.attenuation)} (KHR's is inverse-square)")
        if scene.attenuation == "clamped":
            lost.append("the lecture's min(1, ...) clamp")
        if light.is_spot and light.spot_exponent != 0.0:
            lost.append(f"the spot exponent {light.spot_exponent:g}")
    return lost


def _trs(transform: Transform) -> dict[str, Any]:
    """The node fields of M = T · Rz · Ry · Rx · S (glTF's T · R · S)."""
    rotation = model_matrix(Transform(rotate_deg=transform.rotate_deg))[:3, :3]
    return {"translation": list(transform.translate), "rotation": _quaternion(rotation),
            "scale": list(transform.scale)}


def _axes_towards(direction: np.ndarray) -> np.ndarray:
    """A rotation taking glTF's light direction (local -Z) to ``direction``."""
    z = -unit_vector(direction)
    helper = np.array([0.0, 1.0, 0.0]) if abs(z[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = unit_vector(np.cross(helper, z))
    return np.column_stack([x, np.cross(z, x), z])


def _quaternion(rotation: np.ndarray) -> list[float]:
    """The unit quaternion [x, y, z, w] of a rotation matrix (Shepperd's method: the largest of the
    four squares first, so that nothing cancels)."""
    r = rotation
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    squares = [trace, r[0, 0], r[1, 1], r[2, 2]]
    largest = int(np.argmax(squares))
    if largest == 0:
        w = math.sqrt(1.0 + trace) / 2.0
        q = [(r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w), w]
    else:
        i = largest - 1
        j, k = (i + 1) % 3, (i + 2) % 3
        s = math.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k]) * 2.0
        q = [0.0, 0.0, 0.0, (r[k, j] - r[j, k]) / s]
        q[i], q[j], q[k] = s / 4.0, (r[j, i] + r[i, j]) / s, (r[k, i] + r[i, k]) / s
    length = math.sqrt(sum(c * c for c in q))
    return [float(c / length) for c in q]


def _relative_uri(path: Path, folder: Path) -> str:
    """``path`` as a URI relative to ``folder`` (with '..' where needed)."""
    return urllib.parse.quote(Path(os.path.relpath(path, folder)).as_posix())
