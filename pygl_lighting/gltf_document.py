"""Reading a glTF 2.0 file: its JSON and its buffers (a ``.gltf`` with external files or data URIs,
or a ``.glb``: a 12-byte header, then a JSON chunk and a binary chunk, glTF 2.0 §4.4), and an
accessor's elements as a NumPy array. Every error names the file and the JSON path, e.g.
``scene.glb: accessors[3].count: must be an integer >= 1, not -2``. No OpenGL here.
"""

from __future__ import annotations

import base64
import binascii
import json
import math
import re
import struct
import urllib.parse
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from .errors import MeshError, json_type
from .files import check_regular_file

GLTF_SUFFIXES = (".gltf", ".glb")  # the file names read as glTF (a .glb is binary)
# A glTF file and each buffer it names may be at most this large: mesh files' limit (geometry's
# MAX_MESH_FILE_BYTES, 64 MiB; not imported: geometry imports this module, through mesh_files).
MAX_GLTF_BYTES = 64 * 2**20
_COMPONENT_TYPES = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_TYPE_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
DATA_URI = re.compile(  # a base64 data URI: its media type, parameters, payload
    r"data:([^,;]*)(;[^,]*)?;base64,(.*)", re.DOTALL)


class GltfError(MeshError):
    """A glTF file cannot be read: ``path: where: rule``, ``where`` the JSON path."""

    def __init__(self, path: Path, where: str, rule: str) -> None:
        super().__init__(f"{path}: {where}: {rule}" if where else f"{path}: {rule}")


@dataclass(frozen=True, eq=False)
class GltfDocument:
    """A glTF file read: ``json`` its document, ``buffers`` the bytes of each of its buffers."""

    path: Path
    json: dict[str, Any]
    buffers: tuple[bytes, ...]

    def fail(self, where: str, rule: str) -> GltfError:
        """The error to raise for ``rule`` broken at the JSON path ``where``."""
        return GltfError(self.path, where, rule)

    def items(self, key: str, within: dict[str, Any] | None = None, where: str = "") -> list[dict[str, Any]]:
        """The array of objects ``key`` of ``within`` (default: the document), [] when absent."""
        values = (self.json if within is None else within).get(key, [])
        path = f"{where}.{key}" if where else key
        if not isinstance(values, list):
            raise self.fail(path, f"must be an array, not {json_type(values)}")
        for i, value in enumerate(values):
            if not isinstance(value, dict):
                raise self.fail(f"{path}[{i}]", f"must be an object, not {json_type(value)}")
        return values

    def index(self, value: Any, key: str, where: str) -> int:
        """``value`` checked to be an index into the document's array ``key`` (named at ``where``)."""
        count = len(self.items(key))
        if type(value) is not int or not 0 <= value < count:
            raise self.fail(where, f"must be an index into {key} (0 to {count - 1}), not {value!r}"
                            if count else f"names {key}[{value!r}], and the file has no {key}")
        return value

    def item(self, value: Any, key: str, where: str) -> dict[str, Any]:
        """The object ``key[value]``, ``value`` checked as ``index`` does."""
        return self.items(key)[self.index(value, key, where)]

    def mapping(self, container: dict[str, Any], key: str, where: str) -> dict[str, Any]:
        """The object ``container[key]`` ({} when absent), ``where`` the container's path."""
        value = container.get(key, {})
        if not isinstance(value, dict):
            raise self.fail(f"{where}.{key}" if where else key, f"must be an object, not {json_type(value)}")
        return value

    def array(self, value: Any, where: str) -> list[Any]:
        """``value``, checked to be a JSON array."""
        if not isinstance(value, list):
            raise self.fail(where, f"must be an array, not {json_type(value)}")
        return value

    def number(self, value: Any, where: str) -> float:
        """``value``, checked to be a finite number (not a boolean)."""
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            what = json_type(value) if value is not None else "missing"
            raise self.fail(where, f"must be a finite number, not {what}")
        return float(value)

    def numbers(self, value: Any, where: str, sizes: tuple[int, ...]) -> list[float]:
        """``value``, checked to be an array of one of ``sizes`` finite numbers."""
        if not isinstance(value, list) or len(value) not in sizes:
            raise self.fail(where, f"must be an array of {' or '.join(str(n) for n in sizes)} numbers")
        return [self.number(v, f"{where}[{i}]") for i, v in enumerate(value)]

    def accessor(self, value: Any, where: str, kinds: tuple[str, ...], floats_only: bool = False) -> np.ndarray:
        """The elements of the accessor ``value`` names (at ``where``): (count, components) float64,
        normalised integers mapped to [0, 1] (signed: [-1, 1]) as glTF §3.11 says, other integers as
        they are. ``kinds`` are the accessor types allowed (e.g. ("VEC3",)); ``floats_only`` refuses
        integer components."""
        index = self.index(value, "accessors", where)
        accessor = self.items("accessors")[index]
        at = f"accessors[{index}]"
        kind, component = accessor.get("type"), accessor.get("componentType")
        if kind not in kinds:
            raise self.fail(f"{at}.type", f"must be {' or '.join(kinds)} here ({where}), not {kind!r}")
        if type(component) is not int or component not in _COMPONENT_TYPES or (floats_only and component != 5126):
            allowed = "5126 (float)" if floats_only else ", ".join(str(c) for c in _COMPONENT_TYPES)
            raise self.fail(f"{at}.componentType", f"must be {allowed} here ({where}), not {component!r}")
        if "sparse" in accessor:
            raise self.fail(f"{at}.sparse", "sparse accessors are not read: export without sparse data")
        count = _integer(self, accessor, "count", at, minimum=1)
        if "bufferView" not in accessor:
            raise self.fail(f"{at}.bufferView", "an accessor without a buffer view (all zeros) holds no mesh data")
        view_index = self.index(accessor["bufferView"], "bufferViews", f"{at}.bufferView")
        view = self.items("bufferViews")[view_index]
        view_at = f"bufferViews[{view_index}]"
        buffer = self.index(view.get("buffer"), "buffers", f"{view_at}.buffer")
        view_offset = _integer(self, view, "byteOffset", view_at, default=0)
        view_length = _integer(self, view, "byteLength", view_at, minimum=1)
        if view_offset + view_length > len(self.buffers[buffer]):
            raise self.fail(view_at, f"bytes {view_offset} to {view_offset + view_length} lie beyond buffer "
                                     f"{buffer}'s {len(self.buffers[buffer])} bytes")
        dtype = np.dtype(_COMPONENT_TYPES[component]).newbyteorder("<")
        components = _TYPE_COMPONENTS[kind]
        element = dtype.itemsize * components
        stride = _integer(self, view, "byteStride", view_at, default=element)
        if stride < element:
            raise self.fail(f"{view_at}.byteStride",
                            f"{stride} is less than accessors[{index}]'s {element}-byte elements")
        offset = _integer(self, accessor, "byteOffset", at, default=0)
        end = offset + (count - 1) * stride + element
        if end > view_length:
            raise self.fail(at, f"{count:,} elements need {end:,} bytes of buffer view {view_index}, which has "
                                f"{view_length:,}")
        values = np.ndarray((count, components), dtype, buffer=self.buffers[buffer], offset=view_offset + offset,
                            strides=(stride, dtype.itemsize)).astype(np.float64)
        if accessor.get("normalized", False) and dtype.kind in "iu":
            values = np.maximum(values / float(np.iinfo(dtype.str).max), -1.0)
        return values


def _integer(document: GltfDocument, item: dict[str, Any], key: str, where: str, *, minimum: int = 0,
             default: int | None = None) -> int:
    value = item.get(key, default)
    if type(value) is not int or value < minimum:
        raise document.fail(f"{where}.{key}", f"must be an integer >= {minimum}, not {value!r}")
    return value


def read_gltf(path: Path) -> GltfDocument:
    """The document and buffers of the glTF file ``path`` (``.glb`` by its suffix, else JSON), read
    once until the file changes. GltfError naming the file and the JSON path for what cannot be read."""
    try:
        status = check_regular_file(path, MAX_GLTF_BYTES)
    except FileNotFoundError:
        raise GltfError(path, "", "glTF file not found") from None
    except OSError as exc:
        raise GltfError(path, "", f"cannot read the glTF file ({exc.strerror or exc})") from None
    return _read(path, status.st_mtime_ns, status.st_size)


@lru_cache(maxsize=8)
def _read(path: Path, mtime_ns: int, size: int) -> GltfDocument:
    """``read_gltf``'s work, cached by the file's identity as well as its path."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise GltfError(path, "", f"cannot read the glTF file ({exc.strerror or exc})") from None
    text, binary = glb_chunks(path, data) if path.suffix.lower() == GLTF_SUFFIXES[1] else (data, None)
    try:
        document = json.loads(text.decode("utf-8"))
    except UnicodeDecodeError:
        raise GltfError(path, "", "the glTF JSON is not UTF-8 text") from None
    except (ValueError, RecursionError) as exc:  # json.JSONDecodeError is a ValueError
        raise GltfError(path, "", f"invalid glTF JSON ({exc})") from None
    if not isinstance(document, dict):
        raise GltfError(path, "", f"the glTF JSON must be an object, not {json_type(document)}")
    empty = GltfDocument(path, document, ())
    buffers = tuple(_buffer(empty, item, f"buffers[{i}]", binary if i == 0 else None)
                    for i, item in enumerate(empty.items("buffers")))
    return GltfDocument(path, document, buffers)


def glb_chunks(path: Path, data: bytes) -> tuple[bytes, bytes | None]:
    """The JSON chunk and the binary chunk (None without one) of a GLB file; GltfError (a
    MeshError) for bytes that are not one."""
    if len(data) < 20 or data[:4] != b"glTF":
        raise GltfError(path, "", "not a GLB file (it must start with 'glTF' and a 12-byte header)")
    version, length = struct.unpack_from("<II", data, 4)
    if version != 2 or length != len(data):
        raise GltfError(path, "", f"the GLB header says version {version} and {length} bytes; the file has "
                                  f"{len(data)} bytes (version 2 is read)")
    chunks, offset = [], 12
    while offset < len(data):
        if offset + 8 > len(data):
            raise GltfError(path, "", f"the GLB chunk header at byte {offset} is cut short")
        size, kind = struct.unpack_from("<I4s", data, offset)
        if offset + 8 + size > len(data):
            raise GltfError(path, "", f"the GLB chunk at byte {offset} claims {size} bytes past the end of the file")
        chunks.append((kind, data[offset + 8:offset + 8 + size]))
        offset += 8 + size
    if not chunks or chunks[0][0] != b"JSON":
        raise GltfError(path, "", "a GLB file's first chunk must be its JSON")
    binary = chunks[1][1] if len(chunks) > 1 and chunks[1][0] == b"BIN\x00" else None
    return chunks[0][1], binary


def _buffer(document: GltfDocument, buffer: dict[str, Any], where: str, binary: bytes | None) -> bytes:
    """A buffer's bytes (the GLB chunk, a data URI or a file beside the glTF), at least byteLength."""
    claimed = _integer(document, buffer, "byteLength", where, minimum=1)
    if "uri" in buffer:
        data = uri_bytes(document, buffer["uri"], f"{where}.uri")[0]
    elif binary is None:
        raise document.fail(f"{where}.uri", "is missing, and the file has no GLB binary chunk to stand for it")
    else:
        data = binary
    if len(data) < claimed:
        raise document.fail(where, f"holds {len(data)} bytes, fewer than its byteLength {claimed}")
    return data


def uri_bytes(document: GltfDocument, uri: Any, where: str) -> tuple[bytes, str]:
    """The bytes a URI names (a base64 data URI, or a file relative to the glTF's folder) and its
    media type (a data URI's; "" for a file)."""
    if not isinstance(uri, str):
        raise document.fail(where, f"must be a string, not {json_type(uri)}")
    if uri.startswith("data:"):
        match = DATA_URI.fullmatch(uri)
        try:
            return base64.b64decode(match.group(3) if match else "!", validate=True), match.group(1) if match else ""
        except (binascii.Error, ValueError):
            raise document.fail(where, "not a base64 data URI") from None
    target = uri_path(document, uri, where)
    try:
        check_regular_file(target, MAX_GLTF_BYTES)
        return target.read_bytes(), ""
    except OSError as exc:
        raise document.fail(where, f"{target}: {exc.strerror or exc}") from None


def uri_path(document: GltfDocument, uri: str, where: str) -> Path:
    """The file a relative URI names, beside the glTF file."""
    if "://" in uri or uri.startswith("/"):
        raise document.fail(where, f"{uri[:60]!r}: only relative file names and data URIs are read")
    try:
        return (document.path.parent / urllib.parse.unquote(uri)).resolve()
    except (OSError, ValueError, RuntimeError) as exc:  # a NUL in the name; a symlink loop
        raise document.fail(where, f"not a usable file name ({exc})") from None
