"""The structure of a mesh file, checked before trimesh parses it: trimesh trusts what a file states.

It reads an OBJ face index 0 as the last vertex, drops faces of fewer than 3 vertices and ignores
texture coordinate or normal indices beyond the file's; reads every ASCII PLY list with the first
row's length, whatever each row's count says, and a short body as fewer elements; and fills a glTF
accessor without a buffer view with zeros, whatever its count, and asserts a buffer's length. These
checks refuse such files, naming the line or element; what trimesh itself refuses (a corrupt
binary layout, an unknown format) it reports. Each check takes time linear in the file's size and
reads no other file, but for the status of those a glTF names. No OpenGL here.
"""

from __future__ import annotations

import base64
import binascii
import json
import os
import urllib.parse
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from .errors import MeshError
from .files import check_regular_file
from .gltf_document import DATA_URI, glb_chunks


def check_mesh_file(path: Path, data: bytes, max_bytes: int) -> None:
    """Raise MeshError, naming ``path`` and the line or element, where the file's structure is
    broken in a way trimesh would not report; ``max_bytes`` bounds a glTF accessor's memory."""
    suffix = path.suffix.lower()
    if suffix == ".obj":
        _check_obj(path, data)
    elif suffix == ".ply":
        _check_ply(path, data)
    elif suffix in (".gltf", ".glb"):
        _check_gltf(path, data, max_bytes)


def _text(path: Path, data: bytes) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise MeshError(f"{path}: line {line}: not UTF-8 text (byte {exc.start})") from None


# ---- OBJ ----------------------------------------------------------------------------------------

_OBJ_KINDS = ("vertex", "texture coordinate", "normal")


def _check_obj(path: Path, data: bytes) -> None:
    """Each v, vt and vn line holds numbers; each face 3 or more corners, 'v', 'v/vt', 'v/vt/vn' or
    'v//vn', whose indices name an element the file has: 1 to n counting from the first, -1 to -k
    counting back from the latest (OBJ has no index 0).

    A Python loop over every corner would take as long as trimesh's parse: the lines are classed,
    and the corners parsed, as NumPy arrays.
    """
    _text(path, data)  # trimesh reads OBJ as UTF-8
    lines = data.split(b"\n")
    heads = np.array([line.lstrip()[:3] for line in lines], dtype="S3").view(np.uint8).reshape(-1, 3)
    ends = np.isin(heads, np.frombuffer(b"\0 \t\r", np.uint8))  # the keyword ends at a blank or the line's end
    v, t, n, f = (ord(c) for c in "vtnf")
    elements = [np.flatnonzero((heads[:, 0] == v) & ends[:, 1]),  # the lines of each kind's elements
                np.flatnonzero((heads[:, 0] == v) & (heads[:, 1] == t) & ends[:, 2]),
                np.flatnonzero((heads[:, 0] == v) & (heads[:, 1] == n) & ends[:, 2])]
    for keyword, rows in zip((b"v", b"vt", b"vn"), elements):
        numbers = [lines[row].lstrip()[len(keyword):] for row in rows]
        if _numbers(b" ".join(numbers)) is None:  # trimesh fails on the first, not saying where
            row = next(row for row, text in zip(rows, numbers) if _numbers(text) is None)
            raise MeshError(f"{path}: line {row + 1}: not all numbers: {_quote(lines[row])}")
    _check_obj_faces(path, lines, np.flatnonzero((heads[:, 0] == f) & ends[:, 1]), elements)


def _check_obj_faces(path: Path, lines: list[bytes], faces: np.ndarray, elements: list[np.ndarray]) -> None:
    """The faces on lines ``faces``; ``elements`` are the lines of the v, vt and vn elements."""
    corners = [lines[row].lstrip()[1:] for row in faces]
    counts = [len(face.split()) for face in corners]
    short = next((i for i, count in enumerate(counts) if count < 3), None)
    if short is not None:
        raise MeshError(f"{path}: line {faces[short] + 1}: a face needs at least 3 vertices: "
                        f"{_quote(lines[faces[short]])}")
    fields = _corner_fields(b" ".join(corners))
    if fields is None:
        row = next(row for row, face in zip(faces, corners) if _corner_fields(face) is None)
        raise MeshError(f"{path}: line {row + 1}: each corner must be v, v/vt, v/vt/vn or v//vn, each an "
                        f"integer: {_quote(lines[row])}")
    values, kind, corner = fields
    row = np.repeat(faces, counts)[corner]
    before = np.zeros(len(values), np.int64)  # the elements of its kind before each index's line
    for k, rows in enumerate(elements):
        before[kind == k] = np.searchsorted(rows, row[kind == k])
    total = np.array([len(rows) for rows in elements])[kind]
    bad = (values == 0) | (values > total) | (-values > before)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        value, what = int(values[i]), _OBJ_KINDS[kind[i]]
        refers = ("index 0 (OBJ indices count from 1, or back from -1)" if value == 0 else
                  f"{what} {value} of {total[i]}" if value > 0
                  else f"{what} {value}, before the first ({before[i]} so far)")
        raise MeshError(f"{path}: line {row[i] + 1}: a face refers to {refers}: {_quote(lines[row[i]])}")


def _corner_fields(text: bytes) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Of whitespace-separated corners: each index (as a float: any integer in the text fits), its
    kind (0 v, 1 vt, 2 vn) and the number of its corner; None if a corner is not v, v/vt, v/vt/vn or
    v//vn of integers."""
    corners = b" ".join(text.split())
    chars = np.frombuffer(corners, np.uint8)
    if not len(chars):
        return np.zeros(0), np.zeros(0, np.int64), np.zeros(0, np.int64)
    starts = np.concatenate([[0], np.flatnonzero(chars == ord(" ")) + 1])
    slash = np.flatnonzero(chars == ord("/"))
    double = slash[:-1][np.diff(slash) == 1]  # 'v//vn' leaves out vt
    slashes, doubles = (np.bincount(np.searchsorted(starts, at, side="right") - 1, minlength=len(starts))
                        for at in (slash, double))
    if ((slashes > 2) | (doubles > (slashes == 2))).any():
        return None
    per_corner = slashes + 1 - doubles
    values = _numbers(corners.replace(b"//", b" ").replace(b"/", b" "))
    whole = values is not None and (np.isfinite(values) & (values == np.round(values))).all()
    if values is None or len(values) != per_corner.sum() or not whole:
        return None
    token = np.repeat(np.arange(len(starts)), per_corner)
    position = np.arange(len(values)) - np.repeat(np.cumsum(per_corner) - per_corner, per_corner)
    kind = position + ((position == 1) & (doubles[token] == 1))
    return values, kind, token


def _numbers(text: str | bytes) -> np.ndarray | None:
    """The whitespace-separated numbers of ``text`` as floats, or None if a word is not a number."""
    text = text.decode() if isinstance(text, bytes) else text  # (checked to be UTF-8 before)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)  # NumPy's word for text it cannot parse
            values = np.fromstring(text, sep=" ")
    except ValueError:  # what later NumPy versions raise instead
        return None
    return values if len(values) == len(text.split()) else None


def _quote(line: bytes) -> str:
    return repr(line.decode("utf-8", "replace").strip()[:80])


# ---- PLY ----------------------------------------------------------------------------------------

_PLY_TYPES = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
              "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"}


def _check_ply(path: Path, data: bytes) -> None:
    """A well-formed header; in an ASCII file, each element's rows, each the length its properties
    and list counts say, with numbers only. (trimesh checks a binary body's length, and
    geometry checks its list counts.)"""
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise MeshError(f"{path}: not a PLY file (it must start with 'ply' and have an 'end_header' line)")
    header = _text(path, data[:end]).splitlines()
    ascii, elements = _ply_header(path, header)
    if ascii:
        body = data[end:].partition(b"\n")[2]
        _check_ply_ascii(path, _text(path, body), elements, len(header) + 2)


_PLY_FORMATS = ("ascii", "binary_little_endian", "binary_big_endian")


def _ply_header(path: Path, header: list[str]) -> tuple[bool, list[tuple[str, int, list[bool]]]]:
    """Whether the body is ASCII, and the elements: (name, count, one flag per property: True for a list)."""
    words = header[1].split() if len(header) > 1 else []
    if words[:1] != ["format"] or len(words) != 3 or words[1] not in _PLY_FORMATS:
        raise MeshError(f"{path}: line 2: must be 'format FORMAT 1.0', FORMAT one of {', '.join(_PLY_FORMATS)}")
    ascii = words[1] == "ascii"
    elements: list[tuple[str, int, list[bool]]] = []
    for number, line in enumerate(header[2:], 3):
        words = line.split()
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "element" and len(words) == 3 and words[2].isdigit():
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property" and elements and (
                (len(words) == 3 and words[1] in _PLY_TYPES)
                or (len(words) == 5 and words[1] == "list" and {words[2], words[3]} <= _PLY_TYPES)):
            elements[-1][2].append(words[1] == "list")
        else:
            raise MeshError(f"{path}: line {number}: not a PLY header line: {line.strip()[:80]!r}")
    return ascii, elements


_ROWS = 1 << 16  # rows whose numbers are parsed at once


def _check_ply_ascii(path: Path, body: str, elements: list[tuple[str, int, list[bool]]], first_line: int) -> None:
    """Each element's rows in turn, one a line, each as long as its properties and list lengths say,
    with numbers only; nothing after them but blank lines."""
    lines = body.splitlines()
    start = 0
    for name, count, lists in elements:
        if start + count > len(lines):
            raise MeshError(f"{path}: the file ends after {max(len(lines) - start, 0)} of its {count} {name} elements")
        for chunk in range(start, start + count, _ROWS):
            rows = [line.split() for line in lines[chunk:min(chunk + _ROWS, start + count)]]
            if _numbers(" ".join(" ".join(words) for words in rows)) is None:
                row = next(i for i, words in enumerate(rows) if _numbers(" ".join(words)) is None)
                raise MeshError(f"{path}: line {first_line + chunk + row} ({name} {chunk - start + row}): not all "
                                f"numbers: {' '.join(rows[row])[:80]!r}")
            for row, words in enumerate(rows):
                expected = _row_length(words, lists) if any(lists) else len(lists)
                if expected == len(words):
                    continue
                where = f"{path}: line {first_line + chunk + row} ({name} {chunk - start + row})"
                if expected is None:
                    raise MeshError(f"{where}: a list length must be a whole number")
                raise MeshError(f"{where}: {len(words)} values, where the header and the list lengths say {expected}")
        start += count
    extra = next((i for i in range(start, len(lines)) if lines[i].strip()), None)
    if extra is not None:
        raise MeshError(f"{path}: line {first_line + extra}: more data than the header's elements")


def _row_length(words: list[str], lists: list[bool]) -> int | None:
    """How many values a row with these properties holds, its list lengths read from ``words``;
    None for a list length that is not a whole number. (A missing one counts as 0.)"""
    position = 0
    for is_list in lists:
        if is_list and position < len(words):
            if not words[position].isdigit():
                return None
            position += int(words[position])
        position += 1
    return position


# ---- glTF / GLB ---------------------------------------------------------------------------------

_COMPONENT_BYTES = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}
_TYPE_COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}


def _check_gltf(path: Path, data: bytes, max_bytes: int) -> None:
    """Buffers hold the bytes they claim, views lie in their buffers, accessors in their views;
    an accessor without a view takes at most ``max_bytes``; referenced files are regular."""
    text, binary = glb_chunks(path, data) if path.suffix.lower() == ".glb" else (data, None)
    document = _json(path, text)
    if not isinstance(document, dict):
        raise MeshError(f"{path}: the glTF JSON must be an object")
    buffers = [_buffer_size(path, item, f"buffers[{i}]", binary if i == 0 else None)
               for i, item in enumerate(_objects(path, document, "buffers"))]
    views = []
    for i, view in enumerate(_objects(path, document, "bufferViews")):
        where = f"bufferViews[{i}]"
        buffer = _integer(path, view, "buffer", where)
        if buffer >= len(buffers):
            raise MeshError(f"{path}: {where}.buffer: there is no buffer {buffer} ({len(buffers)} buffers)")
        offset, length = _integer(path, view, "byteOffset", where, 0), _integer(path, view, "byteLength", where)
        if offset + length > buffers[buffer]:
            raise MeshError(f"{path}: {where}: bytes {offset} to {offset + length} lie beyond buffer {buffer}'s "
                            f"{buffers[buffer]} bytes")
        views.append((length, _integer(path, view, "byteStride", where, 0)))
    counts = [_check_accessor(path, accessor, f"accessors[{i}]", views, max_bytes)
              for i, accessor in enumerate(_objects(path, document, "accessors"))]
    for i, mesh in enumerate(_objects(path, document, "meshes")):
        for j, primitive in enumerate(_objects(path, mesh, "primitives", f"meshes[{i}].")):
            _check_triangles(path, primitive, f"meshes[{i}].primitives[{j}]", counts)
    for i, image in enumerate(_objects(path, document, "images")):
        if "uri" in image and not str(image["uri"]).startswith("data:"):  # else embedded in a buffer or the URI
            _referenced_file(path, image, f"images[{i}]")


def _check_triangles(path: Path, primitive: dict, where: str, counts: list[int]) -> None:
    """A triangle list's indices (or, without any, its vertices) come in threes; trimesh fails on
    the reshape otherwise, without saying which primitive."""
    if primitive.get("mode", 4) != 4:
        return
    if "indices" in primitive:
        key, accessor, what = "indices", primitive["indices"], "indices"
    else:
        attributes = primitive.get("attributes")
        key, what = "attributes.POSITION", "vertices"
        accessor = attributes.get("POSITION") if isinstance(attributes, dict) else None
    if type(accessor) is not int or not 0 <= accessor < len(counts):
        raise MeshError(f"{path}: {where}.{key}: must name one of the {len(counts)} accessors, not {accessor!r}")
    if counts[accessor] % 3:
        raise MeshError(f"{path}: {where}.{key}: {counts[accessor]} {what} do not make whole triangles")


def _check_accessor(path: Path, accessor: dict, where: str, views: list[tuple[int, int]], max_bytes: int) -> int:
    """The accessor's count, once its elements lie in its buffer view (or without one, take at most
    ``max_bytes``)."""
    count = _integer(path, accessor, "count", where)
    kind, component = accessor.get("type"), accessor.get("componentType")
    if kind not in _TYPE_COMPONENTS or component not in _COMPONENT_BYTES:
        raise MeshError(f"{path}: {where}: unknown type {kind!r} or componentType {component!r}")
    size = _TYPE_COMPONENTS[kind] * _COMPONENT_BYTES[component]
    if "bufferView" not in accessor:  # trimesh allocates zeros for it
        if count * size > max_bytes:
            raise MeshError(f"{path}: {where}: {count:,} elements without a buffer view take {count * size:,} "
                            f"bytes, more than a mesh may ({max_bytes:,})")
        return count
    view = _integer(path, accessor, "bufferView", where)
    if view >= len(views):
        raise MeshError(f"{path}: {where}.bufferView: there is no buffer view {view} ({len(views)} views)")
    length, stride = views[view]
    end = _integer(path, accessor, "byteOffset", where, 0) + (count - 1) * max(stride, size) + size if count else 0
    if end > length:
        raise MeshError(f"{path}: {where}: {count:,} elements need {end:,} bytes of buffer view {view}, "
                        f"which has {length:,}")
    return count


def _json(path: Path, data: bytes) -> Any:
    try:
        return json.loads(_text(path, data))
    except (ValueError, RecursionError) as exc:  # json.JSONDecodeError is a ValueError
        raise MeshError(f"{path}: invalid glTF JSON ({exc})") from None


def _objects(path: Path, document: dict, key: str, where: str = "") -> list[dict]:
    items = document.get(key, [])
    if not isinstance(items, list) or not all(isinstance(item, dict) for item in items):
        raise MeshError(f"{path}: {where}{key}: must be an array of objects")
    return items


def _integer(path: Path, item: dict, key: str, where: str, default: int | None = None) -> int:
    value = item.get(key, default)
    if type(value) is not int or value < 0:
        raise MeshError(f"{path}: {where}.{key}: must be an integer >= 0, not {value!r}")
    return value


def _buffer_size(path: Path, buffer: dict, where: str, binary: bytes | None) -> int:
    """A buffer's byteLength, once its data (the GLB chunk, a data URI or a file) is known to hold it."""
    claimed = _integer(path, buffer, "byteLength", where)
    uri = buffer.get("uri")
    if uri is None:
        held = len(binary) if binary is not None else 0
    elif isinstance(uri, str) and uri.startswith("data:"):
        match = DATA_URI.fullmatch(uri)
        try:
            held = len(base64.b64decode(match.group(3) if match else "!", validate=True))
        except (binascii.Error, ValueError):
            raise MeshError(f"{path}: {where}.uri: not a base64 data URI") from None
    else:
        held = _referenced_file(path, buffer, where).st_size
    if held < claimed:
        raise MeshError(f"{path}: {where}: holds {held} bytes, fewer than its byteLength {claimed}")
    return claimed


def _referenced_file(path: Path, item: dict, where: str) -> os.stat_result:
    """The status of the file an item's "uri" names, relative to ``path``'s folder (not a data URI)."""
    uri = item.get("uri")
    if not isinstance(uri, str):
        raise MeshError(f"{path}: {where}.uri: must be a string")
    target = path.parent / urllib.parse.unquote(uri)
    try:
        return check_regular_file(target)
    except (OSError, ValueError) as exc:  # ValueError: a NUL in the name
        raise MeshError(f"{path}: {where}.uri: {target}: {getattr(exc, 'strerror', None) or exc}") from None
