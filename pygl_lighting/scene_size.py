"""The whole scene's size, bounded before anything expensive runs: its objects, the triangles its
draws rasterise and the memory its meshes take to build. Each mesh is within MAX_MESH_BYTES
(``geometry``); these bound them all together, so that no valid scene runs for minutes or exhausts
memory in silence. No OpenGL here.

A mesh several objects share is built and uploaded once, so its bytes count once; each object
draws all of its triangles (and the oracle lights each object's vertices), so triangles count per
object.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import SceneError
from .geometry import (
    BYTES_PER_FILE_BYTE,
    BYTES_PER_TRIANGLE,
    BYTES_PER_VERTEX,
    build_mesh,
    primitive_counts,
)
from .model import FileMesh, GltfPrimitive, MeshPart, MeshSource, PrimitiveMesh, Scene, base_mesh

# Measured on this project's machine (llvmpipe, 2 shared cores, 960x540): a render plans and draws
# an object in about 1 ms, llvmpipe rasterises about 5 M triangles a second, and check's oracle
# takes about twice a render: 10,000 cubes render in 8.4 s and check in 19 s (a first 1lsb budget,
# six renders and the ideal, 96 s); 8 M triangles drawn render in 15 s and check in 21 s. The meshes'
# build peak bounds the memory: rendering and checking take a few times that.
MAX_OBJECTS = 10_000
MAX_TRIANGLES = 16_000_000
MAX_MESH_BUILD_BYTES = 2 * 2**30


@dataclass(frozen=True)
class SceneSize:
    """What a scene costs: its ``objects``; the ``triangles`` its objects draw, each object all of
    its mesh's; the ``meshes`` it builds (a shared mesh once) and the bytes building them takes at
    its peak, estimated before building (a mesh file's from its size)."""

    objects: int
    triangles: int
    meshes: int
    build_bytes: int


def _build_bytes(source: PrimitiveMesh | FileMesh | GltfPrimitive) -> int:
    """The peak bytes of building ``source``, estimated as ``geometry`` bounds one mesh; a glTF
    primitive's are its built arrays' (one file holds many primitives, each baked by its own node's
    matrix, so the file's size bounds none of them; building reads only that primitive's accessors)."""
    if isinstance(source, GltfPrimitive):
        mesh = build_mesh(source)
        return sum(a.nbytes for a in vars(mesh).values() if isinstance(a, np.ndarray))
    if isinstance(source, FileMesh):
        try:
            return source.path.stat().st_size * BYTES_PER_FILE_BYTE
        except OSError:
            return 0  # building it says what is wrong with the file
    vertices, triangles = primitive_counts(source)
    return vertices * BYTES_PER_VERTEX + triangles * BYTES_PER_TRIANGLE


def _triangles(source: MeshSource) -> int:
    """How many triangles drawing ``source`` rasterises (a primitive's before any of zero area is
    dropped; a file's built, which its bytes' bound has already bounded)."""
    if isinstance(source, MeshPart):
        return len(source.triangles) // 4  # int32 indices
    if isinstance(source, PrimitiveMesh):
        return primitive_counts(source)[1]
    return len(build_mesh(source).indices)


def check_scene_size(scene: Scene) -> SceneSize:
    """``scene``'s size, after checking it is within MAX_OBJECTS, MAX_MESH_BUILD_BYTES and
    MAX_TRIANGLES, in that order: the bytes before building any mesh file (counting its
    triangles builds it). SceneError at ``objects``, naming the total and the limit, otherwise."""
    _within("objects", len(scene.objects), MAX_OBJECTS, "MAX_OBJECTS", "use fewer objects", scene)
    meshes = dict.fromkeys(base_mesh(obj.mesh) for obj in scene.objects)
    build_bytes = sum(_build_bytes(mesh) for mesh in meshes)
    if build_bytes > MAX_MESH_BUILD_BYTES:
        raise SceneError("objects", f"the scene's {len(meshes):,} distinct meshes take about "
                         f"{build_bytes / 2**30:.1f} GiB to build, more than the {MAX_MESH_BUILD_BYTES / 2**30:g} GiB "
                         "a scene's meshes may together (MAX_MESH_BUILD_BYTES): use coarser meshes, or share one "
                         "mesh between objects", scene.source)
    counts: dict[MeshSource, int] = {}
    triangles = sum(counts.setdefault(obj.mesh, _triangles(obj.mesh)) for obj in scene.objects)
    _within("triangles", triangles, MAX_TRIANGLES, "MAX_TRIANGLES", "use coarser meshes or fewer objects", scene)
    return SceneSize(len(scene.objects), triangles, len(meshes), build_bytes)


def _within(what: str, count: int, limit: int, name: str, advice: str, scene: Scene) -> None:
    if count > limit:
        drawn = " drawn (each object draws all of its mesh's)" if what == "triangles" else ""
        raise SceneError("objects", f"the scene has {count:,} {what}{drawn}, more than the {limit:,} a scene may "
                         f"({name}): {advice}", scene.source)
