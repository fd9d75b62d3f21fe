"""A glTF 2.0 file (``.gltf`` or ``.glb``) read as a scene, as docs/gltf.md states.

The file is translated into a scene file's data, which ``scene_file.parse_scene`` then validates as
it does any scene file: each node's mesh primitives become objects placed by the node's world matrix
(``{"gltf": FILE, "mesh": M, "primitive": P, "matrix": [...]}``), its camera the scene's camera, its
``KHR_lights_punctual`` light a light. What glTF says exactly in this equation is converted exactly;
what it says that the equation cannot (an orthographic camera, a light's ``range``, a spot's smooth
cone falloff) is refused, naming the JSON path; the metal-rough material, which has no exact
Blinn-Phong form, is mapped as stated and named in a note (``Scene.notes``) the user sees.
A file that ``export-gltf`` wrote (its ``asset.generator``) also carries the exact scene in
``extras.pygl_lighting``, which is read instead of the standard fields it refines.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from .errors import SceneError, json_type
from .geometry import build_mesh
from .gltf_document import GltfDocument, read_gltf, uri_bytes, uri_path
from .model import GltfPrimitive, Scene
from .scene_file import PROFILES, parse_scene
from .writing import write_atomically

LIGHTS = "KHR_lights_punctual"
COMMON = "KHR_materials_common"
EXTRAS = "pygl_lighting"  # the key of this package's extras
GENERATOR = "pygl_lighting"  # how asset.generator starts in a file export-gltf wrote
_READ_EXTENSIONS = (LIGHTS, COMMON)
_FILTERS = {9728: "nearest", 9729: "bilinear"}  # GL_NEAREST, GL_LINEAR
_WRAPS = {10497: "repeat", 33071: "clamp", 33648: "mirror"}  # GL_REPEAT, _CLAMP_TO_EDGE, _MIRRORED_REPEAT
_IMAGE_SUFFIXES = {"image/png": ".png", "image/jpeg": ".jpg"}
_TRS = ("translation", "rotation", "scale")
QUATERNION_TOLERANCE = 1e-5  # how far from 1 a rotation's length may be (glTF writers round to float32)
AXES_TOLERANCE = 1e-6  # the largest cosine between a camera's axes: beyond it the node shears the view
F0_DIELECTRIC = 0.04  # the metal-rough core's specular reflectance of a non-metal (glTF 2.0 Appendix B)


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


def image_cache_folder() -> Path:
    """Where images embedded in a glTF file are kept as files, named by their SHA-256 (XDG's cache
    home, then ``pygl_lighting/gltf-images``): a map is a file (``TextureMap.path``)."""
    from .tradeoff.cache import cache_folder

    return cache_folder().parent / "gltf-images"


class _Reader:
    """One glTF document translated into scene-file data; ``notes`` gathers what was approximated,
    ``origins`` the glTF path each scene-file path came from (to word parse_scene's errors)."""

    def __init__(self, document: GltfDocument) -> None:
        self.document = document
        self.notes: list[str] = []
        self.origins: dict[str, str] = {}
        self.materials: dict[int | None, dict[str, Any]] = {}
        asset = document.json.get("asset")
        if not isinstance(asset, dict) or not str(asset.get("version", "")).startswith("2."):
            raise document.fail("asset.version", "must be \"2.0\": glTF 2.0 files are read")
        self.ours = str(asset.get("generator", "")).startswith(GENERATOR)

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
        for i, name in enumerate(_list(self, document.json.get("extensionsRequired", []), "extensionsRequired")):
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
        self.double_sided: set[bool] = set()
        roots = _list(self, scenes[index].get("nodes", []), f"{where}.nodes")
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
            data["two_sided"] = True in self.double_sided
            if False in self.double_sided:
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
        extensions = _mapping(self, node, "extensions", where)
        if LIGHTS in extensions:
            self._light(index, node, extensions[LIGHTS], world)
        for i, child in enumerate(_list(self, node.get("children", []), f"{where}.children")):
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
                fields = self._material(material, f"{mesh_where}.primitives[{p}].material")
                attributes = primitive.get("attributes", {})
                if fields.get("metal_rough") and isinstance(attributes, dict) and "COLOR_0" in attributes:
                    fields = self._vertex_colours(fields, f"{mesh_where}.primitives[{p}].attributes.COLOR_0")
                obj.update({key: value for key, value in fields.items() if key != "metal_rough"})
                if material is not None:
                    self.origins[f"objects[{len(self.objects)}].material"] = f"materials[{material}]"
            self.objects.append(obj)

    def _material(self, index: Any, where: str) -> dict[str, Any]:
        """An object's material fields (scene-file form) for the glTF material ``index`` (None: glTF's
        default material), each material translated (and noted) once."""
        if index is not None:
            index = self.document.index(index, "materials", where)
        if index not in self.materials:
            material = {} if index is None else self.document.items("materials")[index]
            at = "the default material" if index is None else f"materials[{index}]"
            double_sided = material.get("doubleSided", False)
            if not isinstance(double_sided, bool):
                raise self.fail(f"{at}.doubleSided", f"must be true or false, not {json_type(double_sided)}")
            self.double_sided.add(double_sided)
            extensions = _mapping(self, material, "extensions", at)
            self.materials[index] = (self._common(extensions[COMMON], f"{at}.extensions.{COMMON}")
                                     if COMMON in extensions else self._metal_rough(material, at))
        return self.materials[index]

    def _vertex_colours(self, fields: dict[str, Any], where: str) -> dict[str, Any]:
        """A metal-rough material's fields on a primitive with COLOR_0, which multiplies the base
        colour: the diffuse and ambient terms' source is the vertex, their factors as they were."""
        terms = dict(fields["material"])
        if isinstance(terms["diffuse"], dict):
            self.note(where, "not read: the baseColorTexture is the base colour's source (a term has one source)")
            return fields
        terms["diffuse"] = {"source": "vertex", "factor": terms["diffuse"]}
        terms["ambient"] = {"source": "vertex", "factor": terms["ambient"]}
        return {**fields, "material": terms}

    def _common(self, common: Any, where: str) -> dict[str, Any]:
        """KHR_materials_common (BLINN, PHONG, LAMBERT, CONSTANT): this equation's terms, exactly."""
        if not isinstance(common, dict):
            raise self.fail(where, f"must be an object, not {json_type(common)}")
        technique = common.get("technique")
        if technique not in ("BLINN", "PHONG", "LAMBERT", "CONSTANT"):
            raise self.fail(f"{where}.technique", f"must be BLINN, PHONG, LAMBERT or CONSTANT, not {technique!r}")
        values = common.get("values", {})
        if not isinstance(values, dict):
            raise self.fail(f"{where}.values", f"must be an object, not {json_type(values)}")
        unknown = set(values) - {"ambient", "diffuse", "specular", "emission", "shininess", "transparency"}
        if unknown:
            raise self.fail(f"{where}.values.{sorted(unknown)[0]}", "is not a term of the equation (ambient, diffuse, "
                                                                  "specular, emission, shininess, transparency)")
        black = [0.0, 0.0, 0.0, 1.0]
        terms: dict[str, Any] = {term: self._term(values.get(term, black), f"{where}.values.{term}")
                                 for term in ("emission", "ambient", "diffuse", "specular")}
        terms["shininess"] = _number(self, values.get("shininess", 0.0), f"{where}.values.shininess")
        transparency = _number(self, values.get("transparency", 1.0), f"{where}.values.transparency")
        if transparency != 1.0:  # the result's alpha is the diffuse alpha: KHR multiplies it by transparency
            diffuse = terms["diffuse"]
            if isinstance(diffuse, dict):
                raise self.fail(f"{where}.values.transparency", "must be 1 with a diffuse texture (the factor "
                                                                "would need the texture's alpha times it)")
            terms["diffuse"] = [*diffuse[:3], (diffuse[3] if len(diffuse) == 4 else 1.0) * transparency]
        if technique in ("LAMBERT", "CONSTANT"):
            terms["specular"], terms["shininess"] = black, 0.0
        if technique == "CONSTANT":
            terms["diffuse"] = [0.0, 0.0, 0.0, _alpha(terms["diffuse"])]
        return {"material": terms, "specular_model": "phong" if technique == "PHONG" else "blinn-phong"}

    def _term(self, value: Any, where: str) -> Any:
        """A KHR_materials_common value: a colour, or ``{"index": T}``, the texture alone."""
        if isinstance(value, dict):
            return {"source": "texture", **self._map(value, where)}
        return _numbers(self, value, where, (3, 4))

    def _metal_rough(self, material: dict[str, Any], at: str) -> dict[str, Any]:
        """The metal-rough core mapped to Blinn-Phong, approximately, as the note says."""
        pbr = material.get("pbrMetallicRoughness", {})
        if not isinstance(pbr, dict):
            raise self.fail(f"{at}.pbrMetallicRoughness", f"must be an object, not {json_type(pbr)}")
        base = _numbers(self, pbr.get("baseColorFactor", [1.0, 1.0, 1.0, 1.0]), f"{at}.pbrMetallicRoughness."
                        "baseColorFactor", (4,))
        metallic = _unit(self, pbr.get("metallicFactor", 1.0), f"{at}.pbrMetallicRoughness.metallicFactor")
        roughness = _unit(self, pbr.get("roughnessFactor", 1.0), f"{at}.pbrMetallicRoughness.roughnessFactor")
        diffuse = [c * (1.0 - metallic) for c in base[:3]]
        specular = [F0_DIELECTRIC * (1.0 - metallic) + c * metallic for c in base[:3]]
        most = PROFILES["lecture"].max_exponent
        shininess = min(2.0 / roughness**4 - 2.0, most) if roughness > 0.0 else most
        emission = _numbers(self, material.get("emissiveFactor", [0.0, 0.0, 0.0]), f"{at}.emissiveFactor", (3,))
        terms: dict[str, Any] = {"emission": emission, "ambient": diffuse, "diffuse": [*diffuse, base[3]],
                                 "specular": specular, "shininess": shininess}
        if "baseColorTexture" in pbr:
            texture = self._map(pbr["baseColorTexture"], f"{at}.pbrMetallicRoughness.baseColorTexture")
            terms["ambient"] = {"source": "texture", "factor": [*diffuse, 1.0], **texture}
            terms["diffuse"] = {"source": "texture", "factor": [*diffuse, base[3]], **texture}
        unread: list[str] = [key for key in ("normalTexture", "occlusionTexture", "emissiveTexture") if key in material]
        unread += ["pbrMetallicRoughness.metallicRoughnessTexture"] * ("metallicRoughnessTexture" in pbr)
        unread += [f"extensions.{name}" for name in material.get("extensions", {})]
        texels = "; baseColorTexture's texels used as stored (no sRGB decoding)" if "baseColorTexture" in pbr else ""
        self.note(at, f"metal-rough approximated as Blinn-Phong: diffuse = ambient = baseColor (1 - metallic), "
                      f"specular = lerp({F0_DIELECTRIC}, baseColor, metallic), shininess = 2 / roughness^4 - 2 = "
                      f"{shininess:.4g}{texels}" + (f"; not read: {', '.join(unread)}" if unread else ""))
        return {"material": terms, "metal_rough": True}

    def _map(self, info: Any, where: str) -> dict[str, Any]:
        """A texture reference as a scene file's map fields: the image's file, filter and wrap."""
        if not isinstance(info, dict):
            raise self.fail(where, f"must be a texture reference {{\"index\": T}}, not {json_type(info)}")
        if info.get("texCoord", 0) != 0:
            raise self.fail(f"{where}.texCoord", "only TEXCOORD_0 is read: use texCoord 0")
        if "KHR_texture_transform" in _mapping(self, info, "extensions", where):
            raise self.fail(f"{where}.extensions.KHR_texture_transform", "texture transforms are not read")
        index = self.document.index(info.get("index"), "textures", f"{where}.index")
        texture = self.document.items("textures")[index]
        at = f"textures[{index}]"
        if "source" not in texture:
            raise self.fail(f"{at}.source", "is missing: the texture has no image this reader can use (an "
                                            "extension's own, such as KHR_texture_basisu, is not read)")
        fields: dict[str, Any] = {"map": str(self._image(self.document.index(texture["source"], "images",
                                                                             f"{at}.source"))),
                                  "filter": "bilinear", "wrap": ["repeat", "repeat"]}
        if "sampler" in texture:
            sampler = self.document.item(texture["sampler"], "samplers", f"{at}.sampler")
            sampler_at = f"samplers[{texture['sampler']}]"
            fields["filter"] = _known(self, sampler.get("magFilter", 9729), _FILTERS, f"{sampler_at}.magFilter")
            fields["wrap"] = [_known(self, sampler.get(key, 10497), _WRAPS, f"{sampler_at}.{key}")
                              for key in ("wrapS", "wrapT")]
            if sampler.get("minFilter", 9729) != sampler.get("magFilter", 9729):
                self.note(f"{sampler_at}.minFilter", f"minification samples level 0 with the magFilter "
                                                     f"({fields['filter']}): there are no mipmaps here")
        return fields

    def _image(self, index: int) -> Path:
        """The file of image ``index``: its URI's, or for an embedded image (a data URI or a buffer
        view) a file in ``image_cache_folder()`` named by its content."""
        image = self.document.items("images")[index]
        where = f"images[{index}]"
        uri = image.get("uri")
        if isinstance(uri, str) and not uri.startswith("data:"):
            return uri_path(self.document, uri, f"{where}.uri")
        if uri is not None:
            data, media = uri_bytes(self.document, uri, f"{where}.uri")
        elif "bufferView" in image:
            view = self.document.item(image["bufferView"], "bufferViews", f"{where}.bufferView")
            view_at = f"bufferViews[{image['bufferView']}]"
            buffer = self.document.buffers[self.document.index(view.get("buffer"), "buffers", f"{view_at}.buffer")]
            start, length = view.get("byteOffset", 0), view.get("byteLength")
            if type(start) is not int or type(length) is not int or not 0 <= start <= start + length <= len(buffer):
                raise self.fail(view_at, f"byteOffset and byteLength must lie within buffer {view.get('buffer')}")
            data, media = buffer[start:start + length], image.get("mimeType", "")
        else:
            raise self.fail(where, "has neither a uri nor a bufferView")
        suffix = _IMAGE_SUFFIXES.get(str(media)) or (".png" if data.startswith(b"\x89PNG") else ".jpg")
        path = image_cache_folder() / f"{hashlib.sha256(data).hexdigest()}{suffix}"
        if not path.exists():
            try:
                path.parent.mkdir(parents=True, exist_ok=True)
                write_atomically(path, lambda temporary: temporary.write_bytes(data))
            except OSError as exc:
                raise self.fail(where, f"cannot keep the embedded image as {path} ({exc.strerror or exc})") from None
        return path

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
        values = {key: _number(self, perspective.get(key), f"{at}.perspective.{key}")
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
        extension = _mapping(self, _mapping(self, self.document.json, "extensions", ""), LIGHTS, "extensions")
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
        color = _numbers(self, light.get("color", [1.0, 1.0, 1.0]), f"{at}.color", (3,))
        intensity = _number(self, light.get("intensity", 1.0), f"{at}.intensity")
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
            inner = _number(self, spot.get("innerConeAngle", 0.0), f"{at}.spot.innerConeAngle")
            outer = _number(self, spot.get("outerConeAngle", math.pi / 4.0), f"{at}.spot.outerConeAngle")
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
        matrix = np.array(_numbers(reader, node["matrix"], f"{where}.matrix", (16,))).reshape(4, 4).T
        if matrix[3].tolist() != [0.0, 0.0, 0.0, 1.0]:
            raise reader.fail(f"{where}.matrix", "must be affine: its last row must be 0, 0, 0, 1")
        return matrix
    t = _numbers(reader, node.get("translation", [0.0, 0.0, 0.0]), f"{where}.translation", (3,))
    x, y, z, w = _numbers(reader, node.get("rotation", [0.0, 0.0, 0.0, 1.0]), f"{where}.rotation", (4,))
    s = _numbers(reader, node.get("scale", [1.0, 1.0, 1.0]), f"{where}.scale", (3,))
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


def _mapping(reader: _Reader, container: dict[str, Any], key: str, where: str) -> dict[str, Any]:
    """The object ``container[key]`` ({} when absent), ``where`` the container's path."""
    value = container.get(key, {})
    if not isinstance(value, dict):
        raise reader.fail(f"{where}.{key}" if where else key, f"must be an object, not {json_type(value)}")
    return value


def _list(reader: _Reader, value: Any, where: str) -> list[Any]:
    if not isinstance(value, list):
        raise reader.fail(where, f"must be an array, not {json_type(value)}")
    return value


def _number(reader: _Reader, value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise reader.fail(where, f"must be a finite number, not {json_type(value) if value is not None else 'missing'}")
    return float(value)


def _unit(reader: _Reader, value: Any, where: str) -> float:
    number = _number(reader, value, where)
    if not 0.0 <= number <= 1.0:
        raise reader.fail(where, f"must be in [0, 1], not {number:g}")
    return number


def _numbers(reader: _Reader, value: Any, where: str, sizes: tuple[int, ...]) -> list[float]:
    if not isinstance(value, list) or len(value) not in sizes:
        raise reader.fail(where, f"must be an array of {' or '.join(str(n) for n in sizes)} numbers")
    return [_number(reader, v, f"{where}[{i}]") for i, v in enumerate(value)]


def _known(reader: _Reader, value: Any, names: dict[int, str], where: str) -> str:
    if type(value) is not int or value not in names:
        raise reader.fail(where, f"must be one of {', '.join(str(k) for k in names)}, not {value!r}")
    return names[value]


def _alpha(color: Any) -> float:
    return color[3] if isinstance(color, list) and len(color) == 4 else 1.0


def _unique_names(objects: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Objects' names made unique, as a scene requires: a repeated name gets " (2)", " (3)", ..."""
    seen: dict[str, int] = {}
    for obj in objects:
        name = obj["name"]
        seen[name] = seen.get(name, 0) + 1
        if seen[name] > 1:
            obj["name"] = f"{name} ({seen[name]})"
    return objects
