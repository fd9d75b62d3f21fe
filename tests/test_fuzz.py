"""Fuzzing what the CLI reads: every generated bad input is one ``pygl-lighting: error: ...`` line on
stderr, exit status 2, no traceback, no hang.

The inputs come from a seeded generator, so every run sees the same ones: mutations of valid files
(scene JSON, OBJ, PLY, glTF/GLB, STL, PNG/JPEG) that break a rule whatever the random choices (an
index beyond the vertices, a field of the wrong type, a truncated binary layout, ...), bad command
lines, and the cases issue 10 lists. Each runs ``pygl_lighting.cli.main`` in process; a case that
is accepted instead of refused renders an 8x8 image.
"""

from __future__ import annotations

import base64
import copy
import io
import json
import os
import random
import signal
import struct
import warnings
import zlib
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from pygl_lighting.cli import main
from pygl_lighting.model import MAX_SCENE_LIGHTS
from pygl_lighting.scene_file import load_scene

PREFIX = "pygl-lighting: error: "
SEED = 10  # issue 10
SECONDS = 30  # per case: a blocked read or a parse that is not linear fails instead of hanging


@dataclass
class Case:
    """Files to write (name -> bytes; None makes a FIFO, b"/" a folder) and the command line."""

    id: str
    argv: list[str]
    files: dict[str, bytes | None] = field(default_factory=dict)


# ---- valid inputs, which the mutations break --------------------------------------------------------


def scene_data(mesh: dict | None = None, texture: str | None = None) -> dict:
    """A small scene using every kind of field: a textured cube (or ``mesh``) and a sphere."""
    first: dict[str, Any] = {"name": "thing", "mesh": mesh or {"primitive": "cube", "size": 1.5},
                             "transform": {"translate": [0, 0, 0], "rotate_deg": [10, 20, 0], "scale": [1, 1, 1]},
                             "material": {"diffuse": [0.8, 0.6, 0.4], "specular": [0.3, 0.3, 0.3], "shininess": 16}}
    if texture is not None:
        first["texture"] = {"map": texture, "filter": "nearest", "wrap": "clamp"}
    return {
        "format": "pygl_lighting/scene", "version": 1, "shading": "fragment", "two_sided": False,
        "camera": {"eye": [0, 1, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45, "near": 0.1, "far": 50},
        "global_ambient": [0.1, 0.1, 0.1],
        "lights": [{"type": "directional", "to_light": [0, 1, 1], "diffuse": [1, 1, 1]},
                   {"type": "positional", "position": [2, 2, 2], "attenuation": [1, 0.1, 0], "spot_cutoff_deg": 45,
                    "spot_direction": [-1, -1, -1], "spot_exponent": 2}],
        "objects": [first, {"name": "ball", "mesh": {"primitive": "sphere", "segments": 12, "rings": 6},
                            "back_material": {"diffuse": [0.5, 0.5, 0.5]}}],
    }


def scene_bytes(data: Any) -> bytes:
    return json.dumps(data).encode()


def png_bytes(mode: str = "RGB", size: tuple[int, int] = (4, 4), fmt: str = "PNG") -> bytes:
    buffer = io.BytesIO()
    Image.new(mode, size, 128 if mode in ("L", "1", "I", "F", "I;16") else (60, 120, 180, 255)[:len(mode)]).save(
        buffer, fmt)
    return buffer.getvalue()


def png_16bit(colour_type: int, channels: int) -> bytes:
    """A 2x2 PNG with 16 bits a channel (Pillow writes none in colour): 2 RGB, 6 RGBA, 4 LA, 0 grey."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    rows = b"".join(b"\x00" + b"\x12\x34" * channels * 2 for _ in range(2))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 16, colour_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


QUAD = [(-1.0, -1.0, 0.0), (1.0, -1.0, 0.0), (1.0, 1.0, 0.0), (-1.0, 1.0, 0.0)]
QUAD_FACES = [(0, 1, 2), (0, 2, 3)]


def obj_text(positions=QUAD, faces=QUAD_FACES) -> str:
    lines = [f"v {x} {y} {z}" for x, y, z in positions] + ["vt 0 0", "vt 1 0", "vt 1 1", "vt 0 1", "vn 0 0 1"]
    lines += ["f " + " ".join(f"{i + 1}/{i + 1}/1" for i in face) for face in faces]
    return "\n".join(lines) + "\n"


def ply_bytes(positions=QUAD, faces=QUAD_FACES, binary: bool = False, counts: list[int] | None = None) -> bytes:
    counts = counts or [len(face) for face in faces]
    header = ["ply", f"format {'binary_little_endian' if binary else 'ascii'} 1.0",
              f"element vertex {len(positions)}", "property float x", "property float y", "property float z",
              f"element face {len(faces)}", "property list uchar int vertex_indices", "end_header"]
    head = ("\n".join(header) + "\n").encode()
    if binary:
        body = b"".join(struct.pack("<3f", *p) for p in positions)
        body += b"".join(struct.pack("<B", n) + struct.pack(f"<{len(f)}i", *f) for n, f in zip(counts, faces))
        return head + body
    rows = [" ".join(repr(c) for c in p) for p in positions]
    rows += [" ".join(str(v) for v in (n, *f)) for n, f in zip(counts, faces)]
    return head + ("\n".join(rows) + "\n").encode()


def stl_binary(triangles: list[list[tuple[float, float, float]]], count: int | None = None) -> bytes:
    body = b"".join(struct.pack("<3f", 0, 0, 1) + b"".join(struct.pack("<3f", *p) for p in t) + b"\0\0"
                    for t in triangles)
    return b"\0" * 80 + struct.pack("<I", len(triangles) if count is None else count) + body


def stl_ascii(triangles: list[list[tuple[Any, Any, Any]]]) -> bytes:
    facets = "".join("facet normal 0 0 1\nouter loop\n" + "".join(f"vertex {x} {y} {z}\n" for x, y, z in t)
                     + "endloop\nendfacet\n" for t in triangles)
    return f"solid s\n{facets}endsolid s\n".encode()


QUAD_TRIANGLES = [[QUAD[i] for i in face] for face in QUAD_FACES]


def gltf_document(indices: list[int], positions: list[tuple[float, ...]], embed: bytes | None = None) -> tuple[dict, bytes]:
    """A glTF document with one indexed primitive, and its buffer's bytes (a data URI unless GLB)."""
    index_bytes = np.asarray(indices, "<u4").tobytes()
    data = index_bytes + np.asarray(positions, "<f4").tobytes()
    document = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0, "mode": 4}]}],
        "accessors": [{"componentType": 5125, "type": "SCALAR", "bufferView": 0, "count": len(indices)},
                      {"componentType": 5126, "type": "VEC3", "bufferView": 1, "count": len(positions)}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(index_bytes)},
                        {"buffer": 0, "byteOffset": len(index_bytes), "byteLength": len(data) - len(index_bytes)}],
        "buffers": [{"byteLength": len(data)}],
    }
    return document, data


def gltf_bytes(document: dict, data: bytes) -> bytes:
    document = copy.deepcopy(document)
    document["buffers"][0].setdefault("uri", "data:application/octet-stream;base64," + base64.b64encode(data).decode())
    return json.dumps(document).encode()


def glb_bytes(document: dict, data: bytes) -> bytes:
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    data += b"\0" * (-len(data) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(data), b"BIN\0") + data
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def mesh_scene_files(name: str, content: bytes | None) -> dict[str, bytes | None]:
    return {name: content, "scene.json": scene_bytes(scene_data(mesh={"file": name}))}


RENDER = ["render", "scene.json", "-o", "out.png", "--size", "8x8"]


# ---- generators: each yields bad inputs --------------------------------------------------------------


def _leaves(data: Any, path: tuple = ()) -> Iterator[tuple[tuple, Any]]:
    yield path, data
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _leaves(value, (*path, key))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            yield from _leaves(value, (*path, index))


def _bad_values(path: tuple, value: Any) -> list[Any]:
    """Values that break any field holding ``value``: none is valid in any scene field of its kind."""
    nothing: list[Any] = [None, {}, True]
    if isinstance(value, bool):
        return [*nothing[:2], 5, "yes", []]
    if isinstance(value, (int, float)):
        return [*nothing, "bogus", [], 1e7, -1e7, float("nan"), float("inf"), 10**400]
    if isinstance(value, str):
        return [*nothing, 5, [], ""]
    if isinstance(value, list) and value and isinstance(value[0], (int, float)):
        return [*nothing, "bogus", [], [1, 2], ["a", "b", "c"]]
    if isinstance(value, list):  # lights, objects
        return [None, True, 5, "bogus", {}, [1, 2]]
    return [None, True, 5, "bogus", [], "unknown-field"]


def scene_cases(rng: random.Random, count: int) -> Iterator[Case]:
    base = scene_data(texture="map.png")
    files = {"map.png": png_bytes()}
    choices = [(path, bad) for path, value in _leaves(base) if path for bad in _bad_values(path, value)]
    for i, (path, bad) in enumerate(rng.sample(choices, count)):
        data = copy.deepcopy(base)
        parent = data
        for key in path[:-1]:
            parent = parent[key]
        if bad == "unknown-field":
            parent[path[-1]]["no_such_field"] = 1
        else:
            parent[path[-1]] = bad
        yield Case(f"scene-{i}-{'.'.join(map(str, path))}", RENDER, {**files, "scene.json": scene_bytes(data)})
    text = scene_bytes(base)
    for _ in range(12):  # a proper prefix of a JSON object is never valid JSON
        cut = rng.randrange(0, text.rindex(b"}"))
        yield Case(f"scene-truncated-{cut}", RENDER, {**files, "scene.json": text[:cut]})
    too_many = copy.deepcopy(base)
    too_many["lights"] *= MAX_SCENE_LIGHTS // len(base["lights"]) + 1
    duplicate = copy.deepcopy(base)
    duplicate["objects"][1]["name"] = "thing"
    empty = copy.deepcopy(base)
    empty["objects"] = []
    big_integer = text.replace(b'"fov_y_deg": 45', b'"fov_y_deg": ' + b"9" * 400)
    for name, content in [("not-utf8", text.replace(b"thing", b"th\xe9ng")), ("empty", b""), ("null", b"null"),
                          ("array", b"[]"), ("nested", b"[" * 100_000 + b"]" * 100_000), ("too-many-lights", scene_bytes(too_many)),
                          ("duplicate-name", scene_bytes(duplicate)), ("no-objects", scene_bytes(empty)),
                          ("400-digit-integer", big_integer), ("binary", bytes(range(256)) * 4)]:
        yield Case(f"scene-{name}", RENDER, {**files, "scene.json": content})


def obj_cases(rng: random.Random) -> Iterator[Case]:
    n = len(QUAD)
    def face_with(value: str) -> str:
        lines = obj_text().splitlines()
        row = rng.choice([i for i, line in enumerate(lines) if line.startswith("f ")])
        corners = lines[row].split()
        corner = rng.randrange(1, 4)
        fields = corners[corner].split("/")
        fields[rng.randrange(3)] = value  # the vertex, texture coordinate or normal index
        corners[corner] = "/".join(fields)
        lines[row] = " ".join(corners)
        return "\n".join(lines) + "\n"

    cases = {f"index-0-{i}": face_with("0") for i in range(4)}
    cases |= {f"index-beyond-{i}": face_with(str(rng.randint(n + 1, 2**31))) for i in range(4)}
    cases |= {f"index-before-first-{i}": face_with(str(-rng.randint(n + 1, 2**31))) for i in range(3)}
    cases |= {f"index-not-integer-{i}": face_with(rng.choice(["x", "1e", "#"])) for i in range(2)}
    for bad in ("nan", "inf", "-inf", "1e300", "-1e300", "1e400", "1e7"):
        positions = [list(p) for p in QUAD]
        positions[rng.randrange(n)][rng.randrange(3)] = bad
        cases[f"coordinate-{bad}"] = obj_text(positions)
    cases["two-corner-face"] = obj_text() + "f 1 2\n"
    cases["one-corner-face"] = obj_text() + "f 3\n"
    cases["collinear"] = obj_text([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0), (3.0, 0.0, 0.0)])
    cases["repeated-corner"] = obj_text(faces=[(0, 0, 1), (2, 2, 2)])
    cases["no-faces"] = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
    cases["empty"] = ""
    cases["opposite-faces"] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\n"
    cases["zero-normal"] = obj_text().replace("vn 0 0 1", "vn 0 0 0")
    yield from (Case(f"obj-{name}", RENDER, mesh_scene_files("mesh.obj", text.encode())) for name, text in cases.items())
    for i in range(3):
        data = bytearray(obj_text().encode())
        data[rng.randrange(len(data))] = rng.choice([0xFF, 0xC0, 0x80])
        yield Case(f"obj-not-utf8-{i}", RENDER, mesh_scene_files("mesh.obj", bytes(data)))


def ply_cases(rng: random.Random) -> Iterator[Case]:
    n = len(QUAD)
    for binary in (False, True):
        kind = "binary" if binary else "ascii"
        cases: dict[str, bytes] = {}
        for i in range(3):
            face = [list(f) for f in QUAD_FACES]
            face[rng.randrange(2)][rng.randrange(3)] = rng.choice([n, rng.randint(n, 2**31 - 1), 2**31 - 1])
            cases[f"index-beyond-{i}"] = ply_bytes(faces=face, binary=binary)
            face = [list(f) for f in QUAD_FACES]
            face[rng.randrange(2)][rng.randrange(3)] = -rng.randint(1, 2**31)
            cases[f"index-negative-{i}"] = ply_bytes(faces=face, binary=binary)
        for bad in (float("nan"), float("inf"), 1e30, -1e7):
            positions = [list(p) for p in QUAD]
            positions[rng.randrange(n)][rng.randrange(3)] = bad
            cases[f"coordinate-{bad}"] = ply_bytes(positions, binary=binary)
        cases["collinear"] = ply_bytes([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0), (3.0, 0.0, 0.0)], binary=binary)
        valid = ply_bytes(binary=binary)
        body = valid.index(b"end_header\n") + len(b"end_header\n")
        for i in range(3):
            cases[f"truncated-{i}"] = valid[:rng.randrange(body, len(valid) - 1)]
        cases["extra-data"] = valid + (b"3 0 1 2\n" if not binary else b"\x03\0\0\0\0\1\0\0\0\2\0\0\0")
        cases["header-typo"] = valid.replace(b"property float y", b"property flaot y")
        cases["format-typo"] = valid.replace(b"format", b"formt")
        cases["no-end-header"] = valid.replace(b"end_header", b"end_headr")
        cases["vertex-count-huge"] = valid.replace(f"element vertex {n}".encode(), b"element vertex 4000000000")
        cases["face-count-huge"] = valid.replace(b"element face 2", b"element face 999999999")
        for count in (255, 0, 2, 4):
            cases[f"list-count-{count}"] = ply_bytes(binary=binary, counts=[3, count] if binary else [count, 3])
        yield from (Case(f"ply-{kind}-{name}", RENDER, mesh_scene_files("mesh.ply", data)) for name, data in cases.items())
    yield Case("ply-ascii-not-a-number", RENDER, mesh_scene_files("mesh.ply", ply_bytes().replace(b"1.0 1.0", b"1.0 x")))


def gltf_cases(rng: random.Random) -> Iterator[Case]:
    n = len(QUAD)
    flat_indices = [i for face in QUAD_FACES for i in face]
    variants: dict[str, tuple[dict, bytes]] = {}
    for value in (n, 999_999, 2**32 - 1, rng.randint(n, 2**32 - 1)):
        indices = list(flat_indices)
        indices[rng.randrange(len(indices))] = value
        variants[f"index-{value}"] = gltf_document(indices, QUAD)
    for bad in (float("nan"), float("inf"), 1e30):
        positions = [list(p) for p in QUAD]
        positions[rng.randrange(n)][rng.randrange(3)] = bad
        variants[f"coordinate-{bad}"] = gltf_document(flat_indices, positions)
    document, data = gltf_document(flat_indices, QUAD)
    variants["short-buffer"] = document, data[:-8]
    def changed(change: Callable[[dict], None]) -> tuple[dict, bytes]:
        broken = copy.deepcopy(document)
        change(broken)
        return broken, data
    variants["accessor-count-beyond-view"] = changed(lambda d: d["accessors"][1].update(count=300))
    variants["accessor-count-negative"] = changed(lambda d: d["accessors"][1].update(count=-1))
    variants["accessor-count-string"] = changed(lambda d: d["accessors"][0].update(count="6"))
    variants["accessor-without-view-huge"] = changed(lambda d: d["accessors"].append(
        {"componentType": 5126, "type": "MAT4", "count": 10**12}))
    variants["accessor-unknown-type"] = changed(lambda d: d["accessors"][1].update(type="VEC7"))
    variants["view-beyond-buffer"] = changed(lambda d: d["bufferViews"][1].update(byteLength=4000))
    variants["view-of-missing-buffer"] = changed(lambda d: d["bufferViews"][1].update(buffer=3))
    variants["accessor-of-missing-view"] = changed(lambda d: d["accessors"][1].update(bufferView=9))
    variants["index-count-not-triangles"] = changed(lambda d: d["accessors"][0].update(count=5))
    variants["collinear"] = gltf_document(flat_indices, [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0), (3.0, 0.0, 0.0)])
    variants["node-scale-huge"] = changed(lambda d: d["nodes"][0].update(scale=[1e300, 1e300, 1e300]))
    for name, (doc, blob) in variants.items():
        yield Case(f"gltf-{name}", RENDER, mesh_scene_files("mesh.gltf", gltf_bytes(doc, blob)))
        if not name.startswith("accessor-count-string"):
            yield Case(f"glb-{name}", RENDER, mesh_scene_files("mesh.glb", glb_bytes(doc, blob)))
    external = copy.deepcopy(document)
    external["buffers"][0]["uri"] = "data.bin"
    yield Case("gltf-external-buffer-missing", RENDER, mesh_scene_files("mesh.gltf", json.dumps(external).encode()))
    yield Case("gltf-external-buffer-fifo", RENDER,
               {**mesh_scene_files("mesh.gltf", json.dumps(external).encode()), "data.bin": None})
    yield Case("gltf-external-buffer-short", RENDER,
               {**mesh_scene_files("mesh.gltf", json.dumps(external).encode()), "data.bin": data[:10]})
    yield Case("gltf-invalid-json", RENDER, mesh_scene_files("mesh.gltf", b'{"asset": '))
    glb = glb_bytes(document, data)
    for i in range(4):
        yield Case(f"glb-truncated-{i}", RENDER, mesh_scene_files("mesh.glb", glb[:rng.randrange(0, len(glb) - 1)]))
    for name, content in [("magic", b"gltf" + glb[4:]), ("version-1", glb[:4] + struct.pack("<I", 1) + glb[8:]),
                          ("length", glb[:8] + struct.pack("<I", len(glb) + 40) + glb[12:]),
                          ("json-chunk-garbage", glb[:20] + b"\xff" * 16 + glb[36:]), ("garbage", b"glTF" + b"\xff" * 50)]:
        yield Case(f"glb-{name}", RENDER, mesh_scene_files("mesh.glb", content))


def stl_cases(rng: random.Random) -> Iterator[Case]:
    for bad in (float("nan"), float("inf"), 1e30, -1e7):
        triangles = [list(t) for t in QUAD_TRIANGLES]
        corner = list(triangles[rng.randrange(2)][rng.randrange(3)])
        corner[rng.randrange(3)] = bad
        triangles[0][0] = tuple(corner)
        yield Case(f"stl-binary-coordinate-{bad}", RENDER, mesh_scene_files("mesh.stl", stl_binary(triangles)))
        yield Case(f"stl-ascii-coordinate-{bad}", RENDER, mesh_scene_files("mesh.stl", stl_ascii(triangles)))
    flat = [[(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (2.0, 0.0, 0.0)]]
    yield Case("stl-binary-collinear", RENDER, mesh_scene_files("mesh.stl", stl_binary(flat)))
    yield Case("stl-ascii-collinear", RENDER, mesh_scene_files("mesh.stl", stl_ascii(flat)))
    valid = stl_binary(QUAD_TRIANGLES)
    for i in range(4):
        yield Case(f"stl-binary-truncated-{i}", RENDER, mesh_scene_files("mesh.stl", valid[:rng.randrange(84, len(valid) - 1)]))
    for count in (0, 3, 2**32 - 1):
        yield Case(f"stl-binary-count-{count}", RENDER, mesh_scene_files("mesh.stl", stl_binary(QUAD_TRIANGLES, count)))
    yield Case("stl-garbage", RENDER, mesh_scene_files("mesh.stl", b"\x00\xff" * 100))
    yield Case("stl-ascii-not-a-number", RENDER, mesh_scene_files("mesh.stl", stl_ascii(QUAD_TRIANGLES).replace(b"vertex 1.0", b"vertex x")))
    yield Case("stl-empty", RENDER, mesh_scene_files("mesh.stl", b""))


def texture_cases(rng: random.Random) -> Iterator[Case]:
    def textured(content: bytes | None, name: str = "map.png") -> dict[str, bytes | None]:
        return {name: content, "scene.json": scene_bytes(scene_data(texture=name))}

    for colour_type, channels, name in ((2, 3, "rgb"), (6, 4, "rgba"), (4, 2, "la"), (0, 1, "grey")):
        yield Case(f"png-16-bit-{name}", RENDER, textured(png_16bit(colour_type, channels)))
    for mode, fmt, suffix in (("1", "PNG", ".png"), ("I", "TIFF", ".tif"), ("F", "TIFF", ".tif"),
                              ("CMYK", "JPEG", ".jpg"), ("I;16", "PNG", ".png")):
        yield Case(f"image-mode-{mode}", RENDER, textured(png_bytes(mode, fmt=fmt), f"map{suffix}"))
    for fmt, suffix in (("PNG", ".png"), ("JPEG", ".jpg")):
        valid = png_bytes(size=(64, 64), fmt=fmt)
        for i in range(5):
            yield Case(f"{suffix[1:]}-truncated-{i}", RENDER,
                       textured(valid[:rng.randrange(0, len(valid) - 20)], f"map{suffix}"))
        for i in range(3):
            data = bytearray(valid)
            start = rng.randrange(0, 16)
            data[start:start + 4] = bytes(rng.randrange(256) for _ in range(4))
            yield Case(f"{suffix[1:]}-header-garbled-{i}", RENDER, textured(bytes(data), f"map{suffix}"))
    yield Case("png-too-wide", RENDER, textured(png_bytes("L", (16385, 1))))
    yield Case("png-over-texel-budget", RENDER, textured(png_bytes("L", (8193, 8192))))
    yield Case("texture-missing", RENDER, {"scene.json": scene_bytes(scene_data(texture="map.png"))})
    yield Case("texture-folder", RENDER, textured(b"/"))
    yield Case("texture-fifo", RENDER, textured(None))
    yield Case("texture-empty-file", RENDER, textured(b""))


def cli_cases(rng: random.Random) -> Iterator[Case]:
    scene = {"scene.json": scene_bytes(scene_data())}
    image = {"a.png": png_bytes(), "b.png": png_bytes(), "c.png": png_bytes(size=(5, 4))}
    for size in ("0x0", "8193x8", "8x-1", "x", "8x8x8", "axb", "", "1e3x8", rng.choice(["9999999x1", "1x99999999"])):
        yield Case(f"size-{size or 'empty'}", ["render", "scene.json", "-o", "out.png", f"--size={size}"], scene)
    yield Case("check-size-over-image-budget", ["check", "scene.json", "--size", "4096x4096"], scene)
    yield Case("gallery-size-over-image-budget", ["gallery", "-o", "gallery", "--size", "8192x8192"])
    for argv in (["render", "scene.json"], ["render", "scene.json", "-o", "out.jpg"], ["render", "-o", "out.png", "--float", "f.txt"],
                 ["render", "scene.json", "-o", "out.png", "--backend", "vulkan"], ["render", "--no-such-option"],
                 ["paint", "scene.json"], [], ["check", "a.json", "b.json"], ["gallery"], ["gallery", "-o", "scene.json"],
                 ["diff", "a.png"], ["diff", "a.png", "missing.png"], ["diff", "a.png", "c.png"],
                 ["diff", "a.png", "b.png", "--threshold", "nan"], ["diff", "a.png", "b.png", "--threshold", "1/0"],
                 ["diff", "a.png", "b.png", "--threshold=-1"], ["diff", "a.png", "b.png", "--allowed-bad-pixels", "-3"],
                 ["diff", "a.png", "b.png", "--allowed-bad-pixels", "2.5"], ["diff", "a.png", "b.png", "-o", "d.txt"],
                 ["diff", "scene.json", "b.png"], ["diff", "folder", "b.png"]):
        yield Case("args-" + ("-".join(argv) or "none"), argv, {**scene, **image, "folder": b"/"})
    yield Case("render-output-is-a-folder", ["render", "scene.json", "-o", "out.png"], {**scene, "out.png": b"/"})
    for name, files in (("fifo", {"scene.json": None}), ("folder", {"scene.json": b"/"}), ("missing", {})):
        yield Case(f"scene-file-{name}", RENDER, files)
        yield Case(f"check-scene-file-{name}", ["check", "scene.json", "--size", "8x8"], files)
    yield Case("scene-file-dev-zero", ["render", "/dev/zero", "-o", "out.png", "--size", "8x8"])
    yield Case("scene-file-over-size-limit", RENDER, {"scene.json": b" " * (16 * 2**20 + 1)})


def issue_cases() -> Iterator[Case]:
    """The inputs issue 10 lists, as given."""
    header = (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
              b"element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n")
    triangle = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
    for name, content in (("mesh.ply", header + b"3 0 1 2147483647\n"), ("mesh.ply", header + b"3 0 1 -1\n"),
                          ("mesh.ply", header + b"255 0 1 2\n"), ("mesh.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"),
                          ("mesh.obj", b"v 1e300 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"),
                          ("mesh.gltf", gltf_bytes(*gltf_document([0, 1, 999_999], triangle))),
                          ("mesh.glb", glb_bytes(*gltf_document([0, 1, 2**32 - 1], triangle)))):
        yield Case(f"issue-{name}-{len(content)}", RENDER, mesh_scene_files(name, content))
    for primitive in ({"primitive": "plane", "divisions": 4096}, {"primitive": "sphere", "segments": 4096, "rings": 4096}):
        yield Case(f"issue-{primitive['primitive']}-4096", RENDER, {"scene.json": scene_bytes(scene_data(mesh=primitive))})


def all_cases() -> list[Case]:
    rng = random.Random(SEED)
    generators = [scene_cases(rng, 110), obj_cases(rng), ply_cases(rng), gltf_cases(rng), stl_cases(rng),
                  texture_cases(rng), cli_cases(rng), issue_cases()]
    return [case for generator in generators for case in generator]


CASES = all_cases()


# ---- the assertions --------------------------------------------------------------------------------


def write_files(folder: Path, files: dict[str, bytes | None]) -> None:
    for name, content in files.items():
        path = folder / name
        if content is None:
            os.mkfifo(path)
        elif content == b"/":
            path.mkdir()
        else:
            path.write_bytes(content)


class Hung(Exception):
    """A case ran past SECONDS."""


@pytest.fixture
def deadline():
    def expire(signum, frame):
        raise Hung(f"no answer within {SECONDS} s")

    previous = signal.signal(signal.SIGALRM, expire)
    signal.alarm(SECONDS)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


def run(argv: list[str]) -> int:
    try:
        return main(argv)
    except SystemExit as exit:  # argparse
        return exit.code  # type: ignore[return-value]


def assert_one_error_line(code: int, out: str, err: str) -> None:
    assert code == 2, (code, out, err)
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(PREFIX), err
    assert out == ""


def test_there_are_at_least_300_cases_with_distinct_names():
    assert len(CASES) >= 300
    assert len({case.id for case in CASES}) == len(CASES)


@pytest.mark.parametrize("case", CASES, ids=lambda case: case.id)
def test_bad_input_is_one_error_line(case, tmp_path, monkeypatch, capsys, deadline):
    write_files(tmp_path, case.files)
    monkeypatch.chdir(tmp_path)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code = run(case.argv)
    out, err = capsys.readouterr()
    assert_one_error_line(code, out, err)
    # Python prints these on stderr (not DeprecationWarnings, outside __main__).
    assert not [str(w.message) for w in caught if not issubclass(w.category, (DeprecationWarning, PendingDeprecationWarning))]
    assert not (tmp_path / "out.png").is_file()


def test_a_fifo_to_diff_is_one_error_line(tmp_path, monkeypatch, capsys, deadline):
    write_files(tmp_path, {"a.png": None, "b.png": png_bytes()})
    monkeypatch.chdir(tmp_path)
    code = run(["diff", "a.png", "b.png"])
    out, err = capsys.readouterr()
    assert_one_error_line(code, out, err)


@pytest.mark.parametrize("kind", ["obj", "ply-ascii", "ply-binary", "gltf", "glb", "stl-binary", "stl-ascii", "scene"])
def test_the_inputs_before_mutation_are_valid(kind, tmp_path):
    """So that each case fails for its mutation, not for a mistake in the file it starts from."""
    document, data = gltf_document([i for face in QUAD_FACES for i in face], QUAD)
    files = {"obj": ("mesh.obj", obj_text().encode()), "ply-ascii": ("mesh.ply", ply_bytes()),
             "ply-binary": ("mesh.ply", ply_bytes(binary=True)), "gltf": ("mesh.gltf", gltf_bytes(document, data)),
             "glb": ("mesh.glb", glb_bytes(document, data)), "stl-binary": ("mesh.stl", stl_binary(QUAD_TRIANGLES)),
             "stl-ascii": ("mesh.stl", stl_ascii(QUAD_TRIANGLES)), "scene": ("map.png", png_bytes())}
    name, content = files[kind]
    write_files(tmp_path, {name: content})
    scene = scene_data(texture="map.png") if kind == "scene" else scene_data(mesh={"file": name})
    (tmp_path / "scene.json").write_bytes(scene_bytes(scene))
    assert len(load_scene(tmp_path / "scene.json").objects) == 2
