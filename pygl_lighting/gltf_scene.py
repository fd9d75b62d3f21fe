"""A glTF 2.0 file (``.gltf`` or ``.glb``) read as a scene, as docs/scene-format.md states (its
section "glTF 2.0 files").

The file is translated into a scene file's data, which ``scene_file.parse_scene`` then validates as
it does any scene file: each node's mesh primitives become objects placed by the node's world matrix
(``{"gltf": FILE, "mesh": M, "primitive": P, "matrix": [...]}``), its camera the scene's camera, its
``KHR_lights_punctual`` light a light. What glTF says exactly in this equation is converted exactly;
what it says that the equation cannot (an orthographic camera, a light's ``range``, a spot's smooth
cone falloff) is refused, naming the JSON path; what is approximated (the metal-rough material:
``gltf_materials``) is named in a note (``Scene.notes``) the user sees.
A file that ``export-gltf`` wrote (its ``asset.generator``) also carries the exact scene in
``extras.pygl_lighting``, which is read instead of the standard fields it refines.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from .errors import SceneError, json_type
from .geometry import build_mesh
from .gltf_document import GltfDocument, read_gltf
from .gltf_materials import COMMON, Materials
from .model import GltfPrimitive, Scene
from .scene_file import parse_scene

LIGHTS = "KHR_lights_punctual"
EXTRAS = "pygl_lighting"  # the key of this package's extras
GENERATOR = "pygl_lighting"  # how asset.generator starts in a file export-gltf wrote
_READ_EXTENSIONS = (LIGHTS, COMMON)
_TRS = ("translation", "rotation", "scale")
QUATERNION_TOLERANCE = 1e-5  # how far from 1 a rotation's length may be (glTF writers round to float32)
AXES_TOLERANCE = 1e-6  # the largest cosine between a camera's axes: beyond it the node shears the view


def load_gltf_scene(path: Path) -> Scene:
    """The scene a glTF file describes (see the module docstring). GltfError, naming the file and
    the JSON path, for what cannot be read or has no exact form here."""
    document = read_gltf(path)
    reader = _Reader(document)
    data = reader.scene_data()
    try:
        scene = parse_scene(data, base_dir=path.parent, source=str(path))
    except SceneError as exc:
        raise document.fail(reader.gltf_where(exc.where), exc.rule) from None
    return replace(scene, notes=tuple(reader.notes))


class _Reader:
    """One glTF document translated into scene-file data; ``notes`` gathers what was approximated,
    ``origins`` the glTF path each scene-file path came from (to word parse_scene's errors)."""

    def __init__(self, document: GltfDocument) -> None:
        self.document = document
        self.notes: list[str] = []
        self.origins: dict[str, str] = {}
        asset = document.json.get("asset")
        if not isinstance(asset, dict) or not str(asset.get("version", "")).startswith("2."):
            raise document.fail("asset.version", "must be \"2.0\": glTF 2.0 files are read")
        self.ours = str(asset.get("generator", "")).startswith(GENERATOR)
        self.materials = Materials(document, self.note)

    def fail(self, where: str, rule: str) -> Exception:
        return self.document.fail(where, rule)

    def note(self, where: str, text: str) -> None:
        self.notes.append(f"{self.document.path}: {where}: {text}")

    def gltf_where(self, where: str) -> str:
        """The glTF path a scene-file path came from, with the scene-file path after it."""
        origin = max((key for key in self.origins if where == key or where.startswith((f"{key}.", f"{key}["))),
                     key=len, default=None)
        return where if origin is None else f"{self.origins[origin]} (read as {where})"

    # ---- the scene and its nodes ----------------------------------------------------------------

    def scene_data(self) -> dict[str, Any]:
        document = self.document
        for i, name in enumerate(document.array(document.json.get("extensionsRequired", []), "extensionsRequired")):
            if name not in _READ_EXTENSIONS:
                raise self.fail(f"extensionsRequired[{i}]", f"{name!r} is required and not read here (this reader "
                                                            f"reads {', '.join(_READ_EXTENSIONS)})")
        scenes = document.items("scenes")
        if not scenes:
            raise self.fail("scenes", "the file has no scene to draw; a scene file can still name one of its "
                                      "meshes: {\"gltf\": FILE, \"mesh\": M}")
        index = document.index(document.json.get("scene", 0), "scenes", "scene")
        where = f"scenes[{index}]"
        data: dict[str, Any] = {"format": "pygl_lighting/scene", "version": 1, "attenuation": "unclamped",
                                "global_ambient": [0.0, 0.0, 0.0]}
        settings = self._extras(scenes[index], where, "settings")
        if settings is not None:
            if not isinstance(settings, dict) or {"format", "version", "lights", "objects", "camera"} & set(settings):
                raise self.fail(f"{where}.extras.{EXTRAS}.settings", "must be an object of a scene file's settings")
            data.update(settings)
            self.origins.update({key: f"{where}.extras.{EXTRAS}.settings.{key}" for key in settings})
        self.objects: list[dict[str, Any]] = []
        self.lights: list[dict[str, Any]] = []
        self.cameras: list[tuple[str, dict[str, Any]]] = []
        roots = self.document.array(scenes[index].get("nodes", []), f"{where}.nodes")
        seen: set[int] = set()
        for i, node in enumerate(roots):
            self._node(document.index(node, "nodes", f"{where}.nodes[{i}]"), np.eye(4), seen)
        self.origins["objects"] = f"{where}.nodes"
        self.origins["lights"] = f"extensions.{LIGHTS}.lights"
        if self.cameras:
            (camera_where, data["camera"]), *others = self.cameras
            self.origins["camera"] = camera_where
            if others:
                self.note(others[0][0], f"a second camera: the first, {camera_where}, is the scene's")
        else:
            self.note(where, "no camera: the default one (eye (0, 0, 5), looking at the origin) is used")
        if not self.ours:
            data["two_sided"] = True in self.materials.double_sided
            if False in self.materials.double_sided:
                self.note("materials", "back faces of single-sided materials are drawn (glTF culls them): "
                                       "seen only where a mesh is open")
        data["lights"], data["objects"] = self.lights, _unique_names(self.objects)
        return data

    def _extras(self, item: dict[str, Any], where: str, key: str) -> Any:
        """``item.extras.pygl_lighting[key]`` in a file export-gltf wrote, else None."""
        extras = item.get("extras")
        ours = extras.get(EXTRAS) if self.ours and isinstance(extras, dict) else None
        if ours is not None and not isinstance(ours, dict):
            raise self.fail(f"{where}.extras.{EXTRAS}", f"must be an object, not {json_type(ours)}")
        return None if ours is None else ours.get(key)

    def _node(self, index: int, parent: np.ndarray, seen: set[int]) -> None:
        where = f"nodes[{index}]"
        if index in seen:
            raise self.fail(where, "is reached twice (two parents, or a cycle): nodes form trees")
        seen.add(index)
        node = self.document.items("nodes")[index]
        if "skin" in node:
            raise self.fail(f"{where}.skin", "skinned meshes are not read: apply the armature before export")
        local = _local_matrix(self, node, where)
        with np.errstate(all="ignore"):  # an overflow is refused where the matrix is used
            world = parent @ local
        if "mesh" in node:
            self._objects(index, node, world, parent)
        if "camera" in node:
            self._camera(index, node, world)
        extensions = self.document.mapping(node, "extensions", where)
        if LIGHTS in extensions:
            self._light(index, node, extensions[LIGHTS], world)
        for i, child in enumerate(self.document.array(node.get("children", []), f"{where}.children")):
            self._node(self.document.index(child, "nodes", f"{where}.children[{i}]"), world, seen)

    # ---- meshes and materials -------------------------------------------------------------------

    def _objects(self, index: int, node: dict[str, Any], world: np.ndarray, parent: np.ndarray) -> None:
        """An object per primitive of the node's mesh."""
        where = f"nodes[{index}]"
        mesh_index = self.document.index(node["mesh"], "meshes", f"{where}.mesh")
        mesh_where = f"meshes[{mesh_index}]"
        primitives = self.document.items("primitives", self.document.items("meshes")[mesh_index], mesh_where)
        if not primitives:
            raise self.fail(f"{mesh_where}.primitives", "must hold at least one primitive")
        exact = self._extras(node, where, "object")
        name = str(node.get("name") or where)
        for p, primitive in enumerate(primitives):
            # A node export-gltf wrote places its mesh by the object's own transform (its extras).
            placement = parent if exact is not None else world
            with np.errstate(all="ignore"):
                determinant = np.linalg.det(placement[:3, :3])
            if not np.isfinite(determinant) or determinant == 0.0:
                raise self.fail(where, "its world transform is singular (a scale of 0, say): its normals are undefined")
            source = GltfPrimitive(self.document.path.resolve(), mesh_index, p,
                                   tuple(float(v) for v in placement.T.ravel()))
            build_mesh(source)  # what is wrong in the mesh is reported with its own path
            obj: dict[str, Any] = {"name": name if len(primitives) == 1 else f"{name}.{p}",
                                   "mesh": {"gltf": str(source.path), "mesh": mesh_index, "primitive": p,
                                            "matrix": list(source.matrix)}}
            self.origins[f"objects[{len(self.objects)}]"] = f"{mesh_where}.primitives[{p}] drawn by {where}"
            if exact is not None:
                if not isinstance(exact, dict) or {"name", "mesh"} & set(exact):
                    raise self.fail(f"{where}.extras.{EXTRAS}.object", "must be an object's fields but name and mesh")
                obj.update(exact)
                self.origins[f"objects[{len(self.objects)}]"] = f"{where}.extras.{EXTRAS}.object"
            else:
                material = primitive.get("material")
                fields = self.materials.fields(material, f"{mesh_where}.primitives[{p}].material")
                attributes = primitive.get("attributes", {})
                if fields.get("metal_rough") and isinstance(attributes, dict) and "COLOR_0" in attributes:
                    fields = self.materials.vertex_colours(fields, f"{mesh_where}.primitives[{p}].attributes.COLOR_0")
                obj.update({key: value for key, value in fields.items() if key != "metal_rough"})
                if material is not None:
                    self.origins[f"objects[{len(self.objects)}].material"] = f"materials[{material}]"
            self.objects.append(obj)

    # ---- cameras and lights ---------------------------------------------------------------------

    def _camera(self, index: int, node: dict[str, Any], world: np.ndarray) -> None:
        where = f"nodes[{index}].camera"
        exact = self._extras(node, f"nodes[{index}]", "camera")
        if exact is not None:
            self.cameras.append((f"nodes[{index}].extras.{EXTRAS}.camera", exact))
            return
        camera_index = self.document.index(node["camera"], "cameras", where)
        camera = self.document.items("cameras")[camera_index]
        at = f"cameras[{camera_index}]"
        if camera.get("type") != "perspective":
            raise self.fail(f"{at}.type", f"must be \"perspective\", not {camera.get('type')!r}: this renderer's "
                                          "cameras are perspective look-at cameras only")
        perspective = camera.get("perspective")
        if not isinstance(perspective, dict):
            raise self.fail(f"{at}.perspective", f"must be an object, not {json_type(perspective)}")
        if "zfar" not in perspective:
            raise self.fail(f"{at}.perspective.zfar", "is missing (an infinite projection): give the camera a far "
                                                      "clip distance; this renderer's projection is finite")
        values = {key: self.document.number(perspective.get(key), f"{at}.perspective.{key}")
                  for key in ("yfov", "znear", "zfar")}
        if "aspectRatio" in perspective:
            self.note(f"{at}.perspective.aspectRatio", "not used: the image's aspect (--size) is; yfov is kept")
        axes = world[:3, :3]
        units = axes / np.linalg.norm(axes, axis=0)
        cosines = np.abs(units.T @ units - np.eye(3))
        if not np.isfinite(cosines).all() or cosines.max() > AXES_TOLERANCE:
            raise self.fail(f"nodes[{index}]", "its world transform shears the camera (its axes are not "
                                               "perpendicular): a look-at camera cannot show that")
        eye = world[:3, 3]
        self.cameras.append((where, {"eye": eye.tolist(), "target": (eye - units[:, 2]).tolist(),
                                     "up": units[:, 1].tolist(), "fov_y_deg": math.degrees(values["yfov"]),
                                     "near": values["znear"], "far": values["zfar"]}))

    def _light(self, index: int, node: dict[str, Any], reference: Any, world: np.ndarray) -> None:
        """The node's KHR_lights_punctual light: colour × intensity as its diffuse and specular
        colour, no ambient; a point or spot light's inverse square 1 / d² as attenuation (0, 0, 1)."""
        where = f"nodes[{index}].extensions.{LIGHTS}"
        self.origins[f"lights[{len(self.lights)}]"] = where
        exact = self._extras(node, f"nodes[{index}]", "light")
        if exact is not None:
            self.origins[f"lights[{len(self.lights)}]"] = f"nodes[{index}].extras.{EXTRAS}.light"
            self.lights.append(exact)
            return
        if not isinstance(reference, dict):
            raise self.fail(where, f"must be an object {{\"light\": L}}, not {json_type(reference)}")
        root = self.document.mapping(self.document.json, "extensions", "")
        extension = self.document.mapping(root, LIGHTS, "extensions")
        lights = self.document.items("lights", extension, f"extensions.{LIGHTS}")
        light_index = reference.get("light")
        if type(light_index) is not int or not 0 <= light_index < len(lights):
            raise self.fail(f"{where}.light", f"must be an index into extensions.{LIGHTS}.lights "
                                              f"({len(lights)} lights), not {light_index!r}")
        light = lights[light_index]
        at = f"extensions.{LIGHTS}.lights[{light_index}]"
        self.origins[f"lights[{len(self.lights)}]"] = at
        kind = light.get("type")
        if kind not in ("directional", "point", "spot"):
            raise self.fail(f"{at}.type", f"must be directional, point or spot, not {kind!r}")
        color = self.document.numbers(light.get("color", [1.0, 1.0, 1.0]), f"{at}.color", (3,))
        intensity = self.document.number(light.get("intensity", 1.0), f"{at}.intensity")
        radiance = [c * intensity for c in color]
        data: dict[str, Any] = {"ambient": [0.0, 0.0, 0.0], "diffuse": radiance, "specular": radiance}
        axes = world[:3, :3]
        if kind == "directional":
            data.update(type="directional", to_light=(axes @ [0.0, 0.0, 1.0]).tolist())
        else:
            if "range" in light:
                raise self.fail(f"{at}.range", "KHR's range window (a smooth fall to zero at the range) has no "
                                               "exact form in 1 / (c0 + c1 d + c2 d²): remove it (without one the "
                                               "light is inverse-square, read exactly)")
            data.update(type="positional", position=world[:3, 3].tolist(), attenuation=[0.0, 0.0, 1.0])
        if kind == "spot":
            spot = light.get("spot", {})
            if not isinstance(spot, dict):
                raise self.fail(f"{at}.spot", f"must be an object, not {json_type(spot)}")
            inner = self.document.number(spot.get("innerConeAngle", 0.0), f"{at}.spot.innerConeAngle")
            outer = self.document.number(spot.get("outerConeAngle", math.pi / 4.0), f"{at}.spot.outerConeAngle")
            if inner != outer:
                raise self.fail(f"{at}.spot", f"innerConeAngle {inner:g} differs from outerConeAngle {outer:g}: "
                                              "KHR's smooth falloff between the cones has no exact form in GL's "
                                              "cutoff and exponent; it is exact with innerConeAngle = "
                                              "outerConeAngle (a hard edge: cutoff = the cone, exponent 0)")
            data.update(spot_direction=(axes @ [0.0, 0.0, -1.0]).tolist(), spot_cutoff_deg=math.degrees(outer),
                        spot_exponent=0.0)
        self.lights.append(data)


def _local_matrix(reader: _Reader, node: dict[str, Any], where: str) -> np.ndarray:
    """A node's local transform: its ``matrix`` (column-major), or T · R · S."""
    if "matrix" in node:
        if set(_TRS) & set(node):
            raise reader.fail(where, "has both a matrix and translation, rotation or scale")
        matrix = np.array(reader.document.numbers(node["matrix"], f"{where}.matrix", (16,))).reshape(4, 4).T
        if matrix[3].tolist() != [0.0, 0.0, 0.0, 1.0]:
            raise reader.fail(f"{where}.matrix", "must be affine: its last row must be 0, 0, 0, 1")
        return matrix
    t = reader.document.numbers(node.get("translation", [0.0, 0.0, 0.0]), f"{where}.translation", (3,))
    x, y, z, w = reader.document.numbers(node.get("rotation", [0.0, 0.0, 0.0, 1.0]), f"{where}.rotation", (4,))
    s = reader.document.numbers(node.get("scale", [1.0, 1.0, 1.0]), f"{where}.scale", (3,))
    length = math.sqrt(x * x + y * y + z * z + w * w)
    if abs(length - 1.0) > QUATERNION_TOLERANCE:
        raise reader.fail(f"{where}.rotation", f"must be a unit quaternion [x, y, z, w], not of length {length:.6g}")
    x, y, z, w = x / length, y / length, z / length, w / length
    rotation = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    matrix = np.eye(4)
    matrix[:3, :3] = rotation * np.array(s)
    matrix[:3, 3] = t
    return matrix


def _unique_names(objects: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Objects' names made unique, as a scene requires: a repeated name gets " (2)", " (3)", ..."""
    seen: dict[str, int] = {}
    for obj in objects:
        name = obj["name"]
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            obj["name"] = f"{name} ({seen[name]})"
    return objects
