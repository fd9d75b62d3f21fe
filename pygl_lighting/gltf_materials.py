"""glTF 2.0 materials and textures as a scene file's material fields, as docs/scene-format.md's
"glTF 2.0 files" states: ``KHR_materials_common`` exactly; the metal-rough core mapped to
Blinn-Phong, approximately, in a note the user sees; a texture as a map file with its filter and
wrap (an embedded image kept in a cache folder, as a map is a file). No OpenGL here.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

from .errors import json_type
from .gltf_document import GltfDocument, uri_bytes, uri_path
from .scene_file import PROFILES
from .writing import write_atomically

COMMON = "KHR_materials_common"
F0_DIELECTRIC = 0.04  # the metal-rough core's specular reflectance of a non-metal (glTF 2.0 Appendix B)
_FILTERS = {9728: "nearest", 9729: "bilinear"}  # GL_NEAREST, GL_LINEAR
_WRAPS = {10497: "repeat", 33071: "clamp", 33648: "mirror"}  # GL_REPEAT, _CLAMP_TO_EDGE, _MIRRORED_REPEAT
_IMAGE_SUFFIXES = {"image/png": ".png", "image/jpeg": ".jpg"}


def image_cache_folder() -> Path:
    """Where images embedded in a glTF file are kept as files, named by their SHA-256 (XDG's cache
    home, then ``pygl_lighting/gltf-images``): a map is a file (``TextureMap.path``)."""
    from .tradeoff.cache import cache_folder

    return cache_folder().parent / "gltf-images"


class Materials:
    """The materials of one glTF document, each translated (and noted, through ``note(where,
    text)``) once; ``double_sided`` gathers the ``doubleSided`` values met."""

    def __init__(self, document: GltfDocument, note: Callable[[str, str], None]) -> None:
        self.document = document
        self.note = note
        self.translated: dict[int | None, dict[str, Any]] = {}
        self.double_sided: set[bool] = set()

    def fail(self, where: str, rule: str) -> Exception:
        return self.document.fail(where, rule)

    def fields(self, index: Any, where: str) -> dict[str, Any]:
        """An object's material fields (scene-file form) for the glTF material ``index`` (None: glTF's
        default material), each material translated (and noted) once."""
        if index is not None:
            index = self.document.index(index, "materials", where)
        if index not in self.translated:
            material = {} if index is None else self.document.items("materials")[index]
            at = "the default material" if index is None else f"materials[{index}]"
            double_sided = material.get("doubleSided", False)
            if not isinstance(double_sided, bool):
                raise self.fail(f"{at}.doubleSided", f"must be true or false, not {json_type(double_sided)}")
            self.double_sided.add(double_sided)
            extensions = self.document.mapping(material, "extensions", at)
            self.translated[index] = (self._common(extensions[COMMON], f"{at}.extensions.{COMMON}")
                                     if COMMON in extensions else self._metal_rough(material, at))
        return self.translated[index]

    def vertex_colours(self, fields: dict[str, Any], where: str) -> dict[str, Any]:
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
        terms["shininess"] = self.document.number(values.get("shininess", 0.0), f"{where}.values.shininess")
        transparency = self.document.number(values.get("transparency", 1.0), f"{where}.values.transparency")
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
        return self.document.numbers(value, where, (3, 4))

    def _metal_rough(self, material: dict[str, Any], at: str) -> dict[str, Any]:
        """The metal-rough core mapped to Blinn-Phong, approximately, as the note says."""
        pbr = material.get("pbrMetallicRoughness", {})
        if not isinstance(pbr, dict):
            raise self.fail(f"{at}.pbrMetallicRoughness", f"must be an object, not {json_type(pbr)}")
        base = self.document.numbers(pbr.get("baseColorFactor", [1.0, 1.0, 1.0, 1.0]), f"{at}.pbrMetallicRoughness."
                        "baseColorFactor", (4,))
        metallic = _unit(self.document, pbr.get("metallicFactor", 1.0), f"{at}.pbrMetallicRoughness.metallicFactor")
        roughness = _unit(self.document, pbr.get("roughnessFactor", 1.0), f"{at}.pbrMetallicRoughness.roughnessFactor")
        diffuse = [c * (1.0 - metallic) for c in base[:3]]
        specular = [F0_DIELECTRIC * (1.0 - metallic) + c * metallic for c in base[:3]]
        most = PROFILES["lecture"].max_exponent
        shininess = min(2.0 / roughness**4 - 2.0, most) if roughness > 0.0 else most
        emission = self.document.numbers(material.get("emissiveFactor", [0.0, 0.0, 0.0]), f"{at}.emissiveFactor", (3,))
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
        if "KHR_texture_transform" in self.document.mapping(info, "extensions", where):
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
            fields["filter"] = _known(self.document, sampler.get("magFilter", 9729), _FILTERS,
                                      f"{sampler_at}.magFilter")
            fields["wrap"] = [_known(self.document, sampler.get(key, 10497), _WRAPS, f"{sampler_at}.{key}")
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


def _unit(document: GltfDocument, value: Any, where: str) -> float:
    number = document.number(value, where)
    if not 0.0 <= number <= 1.0:
        raise document.fail(where, f"must be in [0, 1], not {number:g}")
    return number


def _known(document: GltfDocument, value: Any, names: dict[int, str], where: str) -> str:
    if type(value) is not int or value not in names:
        raise document.fail(where, f"must be one of {', '.join(str(k) for k in names)}, not {value!r}")
    return names[value]


def _alpha(color: Any) -> float:
    return color[3] if isinstance(color, list) and len(color) == 4 else 1.0
