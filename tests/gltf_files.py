"""Small glTF 2.0 files written by the tests (no downloads): a Blender-like scene with a node
hierarchy, a camera, the three KHR_lights_punctual types, a textured metal-rough material and a
KHR_materials_common one, as a .gltf with an external buffer or as a .glb with everything inside."""

from __future__ import annotations

import io
import json
import math
import struct
from pathlib import Path
from typing import Any

import numpy as np
import trimesh
from PIL import Image


class Buffer:
    """A glTF buffer being filled: accessors and views appended to a document."""

    def __init__(self, document: dict[str, Any]) -> None:
        self.document = document
        self.data = bytearray()

    def view(self, data: bytes) -> int:
        self.data += b"\0" * (-len(self.data) % 4)
        views = self.document.setdefault("bufferViews", [])
        views.append({"buffer": 0, "byteOffset": len(self.data), "byteLength": len(data)})
        self.data += data
        return len(views) - 1

    def accessor(self, values: np.ndarray, kind: str, dtype: str = "<f4", normalized: bool = False) -> int:
        array = np.ascontiguousarray(values, dtype)
        component = {"<f4": 5126, "<u4": 5125, "<u2": 5123, "u1": 5121}[dtype]
        accessor: dict[str, Any] = {"bufferView": self.view(array.tobytes()), "componentType": component,
                                    "count": len(array), "type": kind}
        if normalized:
            accessor["normalized"] = True
        accessors = self.document.setdefault("accessors", [])
        accessors.append(accessor)
        return len(accessors) - 1


def quaternion(axis: tuple[float, float, float], degrees: float) -> list[float]:
    """[x, y, z, w] of a rotation by ``degrees`` about ``axis``."""
    a = np.array(axis, float) / np.linalg.norm(axis)
    half = math.radians(degrees) / 2.0
    return [*(a * math.sin(half)).tolist(), math.cos(half)]


def checker_png() -> bytes:
    texels = np.kron(np.indices((4, 4)).sum(axis=0) % 2, np.ones((2, 2), int)).astype(np.uint8) * 200 + 40
    out = io.BytesIO()
    Image.fromarray(np.stack([texels, texels // 2, 255 - texels], -1), "RGB").save(out, "PNG")
    return out.getvalue()


def blender_like_document(embed_image: bool) -> tuple[dict[str, Any], Buffer]:
    """The document and its buffer; the checker image in the buffer (``embed_image``) or as checker.png."""
    document: dict[str, Any] = {"asset": {"version": "2.0", "generator": "Khronos glTF Blender I/O v4.2"},
                                "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_common"], "scene": 0}
    buffer = Buffer(document)
    # A quad facing +Y with texture coordinates (glTF's v down) and 16-bit indices; an icosphere
    # with 8-bit normalised vertex colours and 32-bit indices.
    positions = np.array([[-1, 0, 1], [1, 0, 1], [1, 0, -1], [-1, 0, -1]], float)
    quad = {"POSITION": buffer.accessor(positions, "VEC3"), "NORMAL": buffer.accessor(np.tile([0, 1, 0], (4, 1)), "VEC3"),
            "TEXCOORD_0": buffer.accessor(np.array([[0, 1], [1, 1], [1, 0], [0, 0]]), "VEC2")}
    quad_indices = buffer.accessor(np.array([0, 1, 2, 0, 2, 3]), "SCALAR", "<u2")
    ball = trimesh.creation.icosphere(subdivisions=2)
    colors = np.column_stack([np.clip(ball.vertices * 127 + 128, 0, 255), np.full(len(ball.vertices), 255)])
    sphere = {"POSITION": buffer.accessor(ball.vertices, "VEC3"), "NORMAL": buffer.accessor(ball.vertex_normals, "VEC3"),
              "COLOR_0": buffer.accessor(colors, "VEC4", "u1", normalized=True)}
    sphere_indices = buffer.accessor(ball.faces.ravel(), "SCALAR", "<u4")
    image: dict[str, Any] = ({"bufferView": buffer.view(checker_png()), "mimeType": "image/png"} if embed_image
                             else {"uri": "checker.png"})
    document.update(
        scenes=[{"name": "Scene", "nodes": [0, 5, 6]}],
        nodes=[
            {"name": "Root", "children": [1, 2, 3, 4], "rotation": quaternion((0, 1, 0), 30), "scale": [1.5, 1.5, 1.5]},
            {"name": "Floor", "mesh": 0, "translation": [0, -1, 0], "scale": [3, 1, 3]},
            {"name": "Ball", "mesh": 1, "matrix": [0.8, 0, 0, 0, 0, 1.2, 0, 0, 0, 0, 0.8, 0, 0.5, 0.2, 0, 1]},
            {"name": "Camera", "camera": 0, "translation": [0, 1.5, 5], "rotation": quaternion((1, 0, 0), -12)},
            {"name": "Sun", "rotation": quaternion((1, 0.3, 0), -60), "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"name": "Lamp", "translation": [2, 2.5, 2], "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"name": "Spot", "translation": [-2, 3, 1], "rotation": quaternion((1, 0, 0), -70),
             "extensions": {"KHR_lights_punctual": {"light": 2}}},
        ],
        meshes=[{"name": "Plane", "primitives": [{"attributes": quad, "indices": quad_indices, "material": 0}]},
                {"name": "Icosphere", "primitives": [{"attributes": sphere, "indices": sphere_indices, "material": 1}]}],
        cameras=[{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100.0,
                                                         "aspectRatio": 1.7778}}],
        materials=[
            {"name": "Checker", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "baseColorTexture": {"index": 0},
                                                         "metallicFactor": 0.0, "roughnessFactor": 0.5}},
            {"name": "Plastic", "extensions": {"KHR_materials_common": {"technique": "BLINN", "values": {
                "ambient": [0.1, 0.1, 0.1, 1], "diffuse": [0.6, 0.2, 0.2, 1], "specular": [0.5, 0.5, 0.5, 1],
                "shininess": 40}}}},
        ],
        textures=[{"source": 0, "sampler": 0}],
        samplers=[{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 10497}],
        images=[image],
        extensions={"KHR_lights_punctual": {"lights": [
            {"type": "directional", "color": [1, 0.9, 0.8], "intensity": 0.8},
            {"type": "point", "color": [0.5, 0.6, 1], "intensity": 6},
            {"type": "spot", "color": [1, 1, 1], "intensity": 9, "spot": {"innerConeAngle": 0.5, "outerConeAngle": 0.5}},
        ]}},
    )
    return document, buffer


def write_gltf(path: Path, document: dict[str, Any], buffer: Buffer) -> Path:
    """``document`` as a .gltf with its buffer beside it (``NAME.bin``), or as a .glb; checker.png beside it."""
    data = bytes(buffer.data)
    if path.suffix == ".glb":
        document["buffers"] = [{"byteLength": len(data)}]
        text = json.dumps(document).encode()
        text += b" " * (-len(text) % 4)
        data += b"\0" * (-len(data) % 4)
        chunks = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(data), b"BIN\0") + data
        path.write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks)
    else:
        (path.parent / f"{path.stem}.bin").write_bytes(data)
        document["buffers"] = [{"byteLength": len(data), "uri": f"{path.stem}.bin"}]
        path.write_text(json.dumps(document))
    (path.parent / "checker.png").write_bytes(checker_png())  # (whether the document names it or not)
    return path


def blender_like(path: Path) -> Path:
    """The Blender-like scene at ``path``: a .glb holds its image, a .gltf names checker.png."""
    document, buffer = blender_like_document(embed_image=path.suffix == ".glb")
    return write_gltf(path, document, buffer)
