"""Triangle meshes: procedural primitives with exact normals, and mesh files through trimesh.

All meshes wind counter-clockwise seen from the side their normals point to. Texture coordinates
follow OpenGL: (0, 0) is the image's bottom-left corner and v grows upwards, whatever the file
format's own convention. No OpenGL here.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import MeshError
from .files import check_regular_file
from .mesh_files import check_mesh_file
from .model import Attribute, FileMesh, GltfPrimitive, MeshPart, MeshSource, PrimitiveMesh

if TYPE_CHECKING:
    import trimesh

# The largest texture coordinate a mesh file may hold, as scene files limit their numbers. Beyond a
# few thousand, float32 cannot place a sample within a texel of a large map: expect failed checks.
MAX_TEXCOORD = 1e6
# The largest vertex coordinate, in the file and placed by its scene nodes: scene files' limit too.
MAX_POSITION = 1e6
# The memory budget of one mesh: what building it takes at its peak, estimated before building it
# from a primitive's parameters or a file's size (rendering and checking it take a few times more).
MAX_MESH_BYTES = 2**30
# Peak bytes of building a mesh, measured with tracemalloc and rounded up: per vertex and per
# triangle of a primitive (a plane of 361 k vertices and 720 k triangles took 77.9 MB, spheres and
# tori less), and per byte of a mesh file (OBJ 8.7, STL 7.6-12.5, PLY 10.6-12.7, GLB 10.2-11.9,
# ASCII and binary), which limits files to 64 MiB.
BYTES_PER_VERTEX = 100
BYTES_PER_TRIANGLE = 60
BYTES_PER_FILE_BYTE = 16
MAX_MESH_FILE_BYTES = MAX_MESH_BYTES // BYTES_PER_FILE_BYTE
# A triangle is dropped as having zero area when twice its area is at most this fraction of its
# longest edge squared: float32's epsilon, below which the shader cannot tell it from a line.
FLAT_TRIANGLE = 2.0**-23
# The shortest vertex normal accepted (the shader normalises them).
MIN_NORMAL = 1e-6


@dataclass(frozen=True, eq=False)
class Mesh:
    """Indexed triangles: ``positions`` and ``normals`` (n, 3) float64, ``indices`` (m, 3) uint32,
    and optional per-vertex attributes, None where the mesh has none: ``texcoords`` (n, 2) float64,
    (0, 0) at the image's bottom-left; ``colors`` (n, 4) float64 RGBA in [0, 1]; ``gloss`` (n,)
    float64 in [0, 1], the factor that scales shininess. No triangle has zero area: those a source
    has are left out, and counted in ``dropped_triangles``."""

    positions: np.ndarray
    normals: np.ndarray
    indices: np.ndarray
    texcoords: np.ndarray | None = None
    colors: np.ndarray | None = None
    gloss: np.ndarray | None = None
    dropped_triangles: int = 0  # triangles of zero area (see FLAT_TRIANGLE) that the source had


# How require() names each attribute, and where a mesh file can carry it.
_ATTRIBUTE_NAMES: dict[Attribute, tuple[str, str]] = {
    "texcoords": ("texture coordinates",
                  "OBJ vt, PLY s/t or u/v vertex properties, glTF TEXCOORD_0 on a primitive with a material"),
    "colors": ("colours", "OBJ 'v x y z r g b', PLY red/green/blue[/alpha] vertex properties, glTF COLOR_0"),
    "gloss": ("gloss", "a PLY vertex property 'gloss', a glTF attribute _PGL_GLOSS"),
}


def describe(source: MeshSource) -> str:
    """How messages name a mesh: "the mesh file PATH", "the sphere primitive", "PATH:
    meshes[M].primitives[P]" (a glTF primitive), or a part of one."""
    if isinstance(source, MeshPart):
        return f"a part of {describe(source.mesh)}"
    if isinstance(source, GltfPrimitive):
        return f"{source.path}: meshes[{source.mesh}].primitives[{source.primitive}]"  # as GltfError words it
    return f"the mesh file {source.path}" if isinstance(source, FileMesh) else f"the {source.kind} primitive"


def require(source: MeshSource, attribute: Attribute, needed_for: str) -> np.ndarray:
    """The ``attribute`` array of the mesh ``source`` builds; raises MeshError, naming the mesh and
    saying that ``needed_for`` needs it and which file formats can carry it, when the mesh has none."""
    values = getattr(build_mesh(source), attribute)
    if values is None:
        what, carriers = _ATTRIBUTE_NAMES[attribute]
        # A file of several parts has an attribute only if every part has it (see _concatenate).
        parts = "; a file of several parts needs them on every part" if isinstance(source, FileMesh) else ""
        raise MeshError(f"{describe(source)}: {needed_for} needs per-vertex {what}, and the mesh has none "
                        f"({carriers}{parts})")
    return values


# Parameters each primitive takes, with their defaults: (name, default, must be an integer >= minimum).
PRIMITIVE_PARAMS: dict[str, dict[str, tuple[float, int | None]]] = {
    "sphere": {"radius": (1.0, None), "segments": (64, 3), "rings": (32, 2)},
    "torus": {"major_radius": (1.0, None), "minor_radius": (0.25, None), "segments": (64, 3), "sides": (32, 3)},
    "plane": {"size": (2.0, None), "divisions": (1, 1)},
    "cube": {"size": (1.0, None)},
}


def _grid_indices(rows: int, cols: int) -> np.ndarray:
    """Two triangles per cell of a (rows + 1) x (cols + 1) vertex grid, row-major."""
    r, c = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    a = (r * (cols + 1) + c).ravel()
    b, d = a + 1, a + cols + 1
    return np.concatenate([np.stack([a, d, b], 1), np.stack([b, d, d + 1], 1)]).astype(np.uint32)


def _sphere(radius: float, segments: int, rings: int) -> Mesh:
    theta = np.linspace(0.0, np.pi, rings + 1)[:, None]  # from the north pole (+Y) down
    phi = np.linspace(0.0, 2.0 * np.pi, segments + 1)[None, :]
    normals = np.stack(
        np.broadcast_arrays(np.sin(theta) * np.sin(phi), np.cos(theta), np.sin(theta) * np.cos(phi)), -1
    ).reshape(-1, 3)
    texcoords = np.stack(np.broadcast_arrays(phi / (2.0 * np.pi), 1.0 - theta / np.pi), -1).reshape(-1, 2)
    # Leave out the grid's triangles with two corners on a pole: the first row's first triangle of
    # each cell (see _grid_indices), and the last row's second.
    indices = _grid_indices(rings, segments)[segments:-segments]
    return Mesh(normals * radius, normals, indices, texcoords)


def _torus(major_radius: float, minor_radius: float, segments: int, sides: int) -> Mesh:
    """Around the Y axis; ``segments`` around the ring, ``sides`` around the tube."""
    u = np.linspace(0.0, 2.0 * np.pi, segments + 1)[:, None]
    v = np.linspace(0.0, 2.0 * np.pi, sides + 1)[None, :]
    centre = np.stack(np.broadcast_arrays(np.sin(u), 0.0 * u, np.cos(u)), -1)
    normals = np.stack(
        np.broadcast_arrays(np.cos(v) * np.sin(u), np.sin(v) + 0.0 * u, np.cos(v) * np.cos(u)), -1
    )
    positions = major_radius * centre + minor_radius * normals
    texcoords = np.stack(np.broadcast_arrays(u / (2.0 * np.pi), v / (2.0 * np.pi)), -1)
    return Mesh(positions.reshape(-1, 3), normals.reshape(-1, 3), _grid_indices(segments, sides),
                texcoords.reshape(-1, 2))


def _plane(size: float, divisions: int) -> Mesh:
    """A square in the XZ plane, facing +Y; v = 1 along its far (-Z) edge."""
    s = np.linspace(-size / 2.0, size / 2.0, divisions + 1)
    z, x = np.meshgrid(s, s, indexing="ij")
    positions = np.stack([x, np.zeros_like(x), z], -1).reshape(-1, 3)
    normals = np.tile([0.0, 1.0, 0.0], (len(positions), 1))
    texcoords = np.stack([x / size + 0.5, 0.5 - z / size], -1).reshape(-1, 2)
    return Mesh(positions, normals, _grid_indices(divisions, divisions), texcoords)


def _cube(size: float) -> Mesh:
    """Axis-aligned, centred at the origin; four vertices per face so each face has its own normal.

    Each face shows the whole image, upright seen from outside: u along ``u``, v along
    ``v = n x u``, so u x v = n.
    """
    corners, normals, texcoords, indices = _cube_faces()
    return Mesh(corners * size / 2.0, normals, indices, texcoords)


@lru_cache(maxsize=1)
def _cube_faces() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The cube of side 2 (corners at +-1), its normals, texture coordinates and triangles: built
    once, as a scene of many cubes of different sizes would otherwise build them per cube."""
    corners: list[np.ndarray] = []
    normals: list[np.ndarray] = []
    texcoords: list[tuple[float, float]] = []
    indices: list[tuple[int, int, int]] = []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.roll(n, 1) if sign > 0 else -np.roll(n, 1)
            v = np.cross(n, u)
            base = len(corners)
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                corners.append(n + du * u + dv * v)
                normals.append(n)
                texcoords.append(((du + 1) / 2.0, (dv + 1) / 2.0))
            indices += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    arrays = np.array(corners), np.array(normals), np.array(indices, np.uint32), np.array(texcoords)
    for array in arrays:
        array.flags.writeable = False  # shared by every cube
    return arrays[0], arrays[1], arrays[3], arrays[2]


def _load_file(path: Path) -> Mesh:
    import trimesh  # imported here: loading it takes a while and only mesh files need it

    try:
        check_regular_file(path, MAX_MESH_FILE_BYTES)
        data = path.read_bytes()
    except FileNotFoundError:
        raise MeshError(f"{path}: mesh file not found") from None
    except OSError as exc:  # a FIFO, a device, a file over MAX_MESH_FILE_BYTES
        raise MeshError(f"{path}: cannot read mesh ({exc.strerror or exc})") from None
    check_mesh_file(path, data, MAX_MESH_BYTES)
    # A PLY keeps the file's vertex order: trimesh would otherwise re-index the vertices by their
    # texture coordinates and leave the properties it does not map (gloss, colours) on the wrong ones.
    options: dict[str, Any] = {"fix_texture": False} if path.suffix.lower() == ".ply" else {}
    # trimesh computes with what the checks refuse (NaN, 1e300): without NumPy's warnings on stderr.
    with np.errstate(all="ignore"):
        try:
            scene = trimesh.load_scene(path, process=False, resolver=_resolver(path), **options)
        except ImportError:  # trimesh guesses the encoding of text that is not UTF-8 with an optional module
            raise MeshError(f"{path}: cannot read mesh (not a valid binary file, and its text is not UTF-8)") from None
        except Exception as exc:  # trimesh raises many types for unreadable files
            reason = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
            raise MeshError(f"{path}: cannot read mesh ({reason})") from None
        parts = []
        for node in scene.graph.nodes_geometry:
            transform, name = scene.graph[node]
            geometry = scene.geometry[name]
            if isinstance(geometry, trimesh.Trimesh) and len(geometry.faces):
                parts.append(_file_part(path, geometry, transform))
    if not parts:
        raise MeshError(f"{path}: the file holds no triangles")
    return _concatenate(parts)


def _resolver(path: Path) -> trimesh.resolvers.FilePathResolver:
    """trimesh's reader of the files a mesh file names (an OBJ's material library and its images),
    refusing one that is not a regular file, which could block it: trimesh then reads the mesh
    without it, as without a missing one. (mesh_files checks a glTF's files before.)"""
    import trimesh

    class RegularFiles(trimesh.resolvers.FilePathResolver):
        def absolute(self, name: str) -> Path:
            target = super().absolute(name)
            if target.exists():
                check_regular_file(target)  # raises an OSError, which trimesh takes for a missing file
            return target

    return RegularFiles(str(path))


def _file_part(path: Path, geometry: trimesh.Trimesh, transform: np.ndarray) -> Mesh:
    """One mesh of a file placed by its scene node, as trimesh.Scene.to_mesh places it. The attributes
    are read from ``geometry`` itself: its copy loses a textured glTF primitive's vertex colours."""
    count = len(geometry.vertices)
    _check_positions(path, np.asarray(geometry.vertices, np.float64), "")
    faces = np.asarray(geometry.faces)
    _check_faces(path, geometry, faces, count)
    if not np.isfinite(transform).all():
        raise MeshError(f"{path}: a scene node's transform is not finite")
    placed = geometry.copy(include_cache=True)  # the cache holds the file's own normals
    placed.apply_transform(transform)
    positions = np.asarray(placed.vertices, np.float64)
    _check_positions(path, positions, " placed by its scene node")
    normals = np.asarray(placed.vertex_normals, np.float64)
    if not np.isfinite(normals).all():
        raise MeshError(f"{path}: the normal of vertex {_first(~np.isfinite(normals))} is not finite")
    return Mesh(positions, normals, faces.astype(np.uint32), _file_texcoords(path, geometry, count),
                _file_colors(path, geometry, count), _file_gloss(path, geometry, count))


def _check_positions(path: Path, positions: np.ndarray, placed: str) -> None:
    """Finite and at most MAX_POSITION in magnitude: checked before anything computes with them."""
    bad = ~(np.abs(positions) <= MAX_POSITION)  # NaN compares false
    if bad.any():
        vertex = _first(bad)
        raise MeshError(f"{path}: vertex {vertex}{placed} is at {tuple(float(c) for c in positions[vertex])}: "
                        f"coordinates must be finite and at most {MAX_POSITION:g} in magnitude")


def _check_faces(path: Path, geometry: trimesh.Trimesh, faces: np.ndarray, count: int) -> None:
    """Every index names a vertex; every binary PLY face list is as long as the first, the only
    length trimesh reads (it checks an ASCII file's lines before, in mesh_files)."""
    bad = (faces < 0) | (faces >= count)
    if bad.any():
        face = _first(bad)
        index = int(faces[face][bad[face]][0])
        raise MeshError(f"{path}: face {face} refers to vertex {index} of {count}")
    records = geometry.metadata.get("_ply_raw", {}).get("face", {}).get("data")
    for name in getattr(getattr(records, "dtype", None), "names", None) or ():
        if records.dtype[name].names:  # a binary PLY list: records of (length, values)
            lengths = records[name]["f0"]
            wrong = lengths != lengths[0]
            if wrong.any():
                face = _first(wrong)
                raise MeshError(f"{path}: face {face}'s list {name!r} has {lengths[face]} entries and face 0's "
                                f"{lengths[0]}: a binary PLY is read with one length for all")


def _file_texcoords(path: Path, geometry: trimesh.Trimesh, count: int) -> np.ndarray | None:
    # trimesh gives every format's UVs with (0, 0) at the bottom-left: OBJ and PLY store them so,
    # and it flips glTF's top-left v on loading.
    uv = getattr(geometry.visual, "uv", None)
    if uv is None:
        return None
    uv = np.asarray(uv, np.float64)
    if uv.shape != (count, 2):
        raise MeshError(f"{path}: texture coordinates must be one (u, v) pair per vertex, "
                        f"got shape {uv.shape} for {count} vertices")
    if not np.isfinite(uv).all():
        raise MeshError(f"{path}: texture coordinates of vertex {_first(~np.isfinite(uv))} are not finite")
    if (np.abs(uv) > MAX_TEXCOORD).any():
        raise MeshError(f"{path}: texture coordinates of vertex {_first(np.abs(uv) > MAX_TEXCOORD)} exceed "
                        f"{MAX_TEXCOORD:g} in magnitude (the shader computes in float32)")
    face = geometry.metadata.get("_ply_raw", {}).get("face")
    if face is not None and "texcoord" in face["properties"]:
        _check_ply_corner_texcoords(path, face["data"]["texcoord"], np.asarray(geometry.faces), uv)
    return uv


def _check_ply_corner_texcoords(path: Path, corners: np.ndarray, faces: np.ndarray, uv: np.ndarray) -> None:
    """Per-corner PLY texture coordinates (MeshLab's face property ``texcoord``) were stored per
    vertex, the last face's winning: that is only right where the faces sharing a vertex agree."""
    corners = corners["f1"] if corners.dtype.names else corners  # binary PLY: (count, values) records
    if corners.shape != (len(faces), 6) or not np.array_equal(uv[faces].reshape(-1, 6), corners):
        raise MeshError(f"{path}: the per-corner texture coordinates (face property 'texcoord') differ "
                        "between faces that share a vertex: split the vertices along the UV seams, or "
                        "store s, t per vertex")


def _file_colors(path: Path, geometry: trimesh.Trimesh, count: int) -> np.ndarray | None:
    from trimesh.visual import ColorVisuals  # trimesh is loaded: only mesh files come here

    visual = geometry.visual
    if isinstance(visual, ColorVisuals) and visual.kind == "vertex":
        values: Any = visual.vertex_colors
    else:
        # Beside texture coordinates trimesh keeps vertex colours as a vertex attribute: the mesh's
        # (OBJ, PLY) or the visual's (glTF). Face colours are not vertex colours: they stay None.
        values = geometry.vertex_attributes.get("color", getattr(visual, "vertex_attributes", {}).get("color"))
    if values is None:
        return None
    values = np.asarray(values)
    if values.ndim != 2 or values.shape[1] not in (3, 4) or len(values) != count:
        raise MeshError(f"{path}: vertex colours must be one RGB or RGBA colour per vertex, "
                        f"got shape {values.shape} for {count} vertices")
    if values.dtype.kind == "u":
        values = values / np.iinfo(values.dtype).max  # normalised integers: c / 255 for 8-bit colours
    elif values.dtype.kind == "f":
        values = values.astype(np.float64)
    else:
        raise MeshError(f"{path}: vertex colours of type {values.dtype} are not supported "
                        "(unsigned integers, or floats in [0, 1])")
    _check_unit_range(path, "vertex colours", values)
    return values if values.shape[1] == 4 else np.column_stack([values, np.ones(count)])


def _file_gloss(path: Path, geometry: trimesh.Trimesh, count: int) -> np.ndarray | None:
    # trimesh keeps the PLY properties it does not interpret only in its raw parse.
    vertex = geometry.metadata.get("_ply_raw", {}).get("vertex")
    if vertex is None or "gloss" not in vertex["properties"]:
        return None
    values = np.asarray(vertex["data"]["gloss"])
    if values.shape not in ((count,), (count, 1)) or values.dtype.kind not in "iuf":
        raise MeshError(f"{path}: the vertex property 'gloss' must be one number per vertex")
    values = values.astype(np.float64).reshape(count)
    _check_unit_range(path, "gloss", values)
    return values


def _check_unit_range(path: Path, what: str, values: np.ndarray) -> None:
    bad = ~(np.isfinite(values) & (values >= 0.0) & (values <= 1.0))
    if bad.any():
        vertex = _first(bad)
        raise MeshError(f"{path}: {what} must lie in [0, 1], and vertex {vertex} has {values[vertex]}")


def _first(bad: np.ndarray) -> int:
    """The first vertex (row) with a True entry."""
    return int(np.flatnonzero(bad.reshape(len(bad), -1).any(axis=1))[0])


def _concatenate(parts: list[Mesh]) -> Mesh:
    """One mesh of all ``parts``; an attribute only some parts have is dropped (None)."""
    if len(parts) == 1:
        return parts[0]

    def joined(attribute: str) -> np.ndarray | None:
        arrays = [getattr(part, attribute) for part in parts]
        return None if any(a is None for a in arrays) else np.concatenate(arrays)

    positions = np.concatenate([part.positions for part in parts])
    normals = np.concatenate([part.normals for part in parts])

    offsets = np.cumsum([0] + [len(part.positions) for part in parts[:-1]])
    indices = np.concatenate([part.indices + offset for part, offset in zip(parts, offsets)]).astype(np.uint32)
    return Mesh(positions, normals, indices, joined("texcoords"), joined("colors"), joined("gloss"))


@lru_cache(maxsize=64)
def build_mesh(source: MeshSource) -> Mesh:
    """The triangles of a mesh source, built once per distinct source, without those of zero area.

    Raises MeshError, naming the mesh and what is wrong, for a primitive over MAX_MESH_BYTES (before
    building it); a mesh file that is missing, not a regular file, over MAX_MESH_FILE_BYTES or
    malformed (an index beyond its vertices, a coordinate beyond MAX_POSITION, ...); a mesh whose
    triangles all have zero area; and a vertex normal shorter than MIN_NORMAL. A part is its base's
    built mesh with the part's triangles (see ``part_of``).
    """
    if isinstance(source, MeshPart):
        return part_of(build_mesh(source.mesh), source)
    if isinstance(source, FileMesh):
        mesh = _load_file(source.path)
    elif isinstance(source, GltfPrimitive):
        from .gltf_mesh import load_primitive  # imported here: it imports this module

        mesh = load_primitive(source)
    else:
        check_budget(source)
        builders: dict[str, Callable[..., Mesh]] = {"sphere": _sphere, "torus": _torus, "plane": _plane, "cube": _cube}
        mesh = builders[source.kind](**_primitive_values(source))
    flat = _flat_triangles(mesh.positions, mesh.indices)
    if flat.all():
        raise MeshError(f"{describe(source)}: no triangle has a non-zero area (of {len(flat)})")
    if flat.any():
        mesh = replace(mesh, indices=mesh.indices[~flat], dropped_triangles=int(flat.sum()))
    _check_normals(source, mesh)
    return mesh


def part_of(base: Mesh, part: MeshPart) -> Mesh:
    """``base`` with only ``part``'s triangles, in its order; every vertex is kept, so each triangle
    is drawn from the same vertex values as in ``base``. MeshError for an index beyond its triangles."""
    triangles = np.frombuffer(part.triangles, np.int32)
    if not len(triangles) or triangles.min() < 0 or triangles.max() >= len(base.indices):
        raise MeshError(f"{describe(part)}: its triangles must be 1 or more of the base's {len(base.indices)}")
    return replace(base, indices=base.indices[triangles], dropped_triangles=0)


def _check_normals(source: MeshSource, mesh: Mesh) -> None:
    """Every vertex a triangle uses has a normal of length at least MIN_NORMAL: the shader's float32
    cannot normalise a shorter one (its square underflows), nor give a zero one a direction."""
    used = np.zeros(len(mesh.positions), bool)
    used[mesh.indices.ravel()] = True
    short = used & ~(np.linalg.norm(mesh.normals, axis=1) >= MIN_NORMAL)
    if short.any():
        vertex = _first(short)
        raise MeshError(f"{describe(source)}: the normal of vertex {vertex} is "
                        f"{tuple(float(c) for c in mesh.normals[vertex])}, shorter than {MIN_NORMAL:g}: the file gives "
                        "a zero normal, or the faces around the vertex face opposite ways")


def _primitive_values(source: PrimitiveMesh) -> dict[str, float | int]:
    """Every parameter of a primitive, its default where not given; counts as integers."""
    defaults = PRIMITIVE_PARAMS[source.kind]
    values = {name: default for name, (default, _) in defaults.items()} | dict(source.params)
    return {name: int(value) if defaults[name][1] is not None else float(value) for name, value in values.items()}


def primitive_counts(source: PrimitiveMesh) -> tuple[int, int]:
    """The numbers of vertices and triangles a primitive builds (before any of zero area is dropped)."""
    v = _primitive_values(source)
    if source.kind == "sphere":  # less the triangles with two corners on a pole
        return int((v["rings"] + 1) * (v["segments"] + 1)), int(2 * (v["rings"] - 1) * v["segments"])
    if source.kind == "torus":
        return int((v["segments"] + 1) * (v["sides"] + 1)), int(2 * v["segments"] * v["sides"])
    if source.kind == "plane":
        return int((v["divisions"] + 1) ** 2), int(2 * v["divisions"] ** 2)
    return 24, 12


def check_budget(source: PrimitiveMesh) -> None:
    """Raise MeshError, before anything is built, when building ``source`` would take more than
    MAX_MESH_BYTES at its peak (BYTES_PER_VERTEX and BYTES_PER_TRIANGLE estimate it)."""
    vertices, triangles = primitive_counts(source)
    needed = vertices * BYTES_PER_VERTEX + triangles * BYTES_PER_TRIANGLE
    if needed > MAX_MESH_BYTES:
        counts = " or ".join(name for name, (_, minimum) in PRIMITIVE_PARAMS[source.kind].items() if minimum)
        raise MeshError(f"{describe(source)}: {vertices:,} vertices and {triangles:,} triangles take about "
                        f"{needed / 2**30:.1f} GiB to build, more than the {MAX_MESH_BYTES / 2**30:g} GiB a mesh may "
                        f"(MAX_MESH_BYTES): use fewer {counts}")


_CHUNK = 1 << 16  # triangles at a time: their corners take 72 bytes each


def _flat_triangles(positions: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Whether each triangle has zero area: twice its area at most FLAT_TRIANGLE times the square
    of its longest edge. Two corners at one point, or three on a line, give exactly zero."""
    flat = np.empty(len(indices), bool)
    for start in range(0, len(indices), _CHUNK):
        corners = positions[indices[start:start + _CHUNK]]  # (k, 3 corners, xyz)
        edges = corners[:, [1, 2, 0]] - corners
        twice_area = np.linalg.norm(np.cross(edges[:, 0], edges[:, 1]), axis=1)
        longest = np.einsum("kij,kij->ki", edges, edges).max(axis=1)
        flat[start:start + _CHUNK] = twice_area <= FLAT_TRIANGLE * longest
    return flat
