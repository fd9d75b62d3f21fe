"""Triangle meshes: procedural primitives with exact normals, and mesh files through trimesh.

All meshes wind counter-clockwise seen from the side their normals point to. No OpenGL here.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from .errors import MeshError
from .model import FileMesh, MeshSource, PrimitiveMesh


@dataclass(frozen=True, eq=False)
class Mesh:
    """Indexed triangles: ``positions`` and ``normals`` (n, 3) float64, ``indices`` (m, 3) uint32."""

    positions: np.ndarray
    normals: np.ndarray
    indices: np.ndarray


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
    indices = _grid_indices(rings, segments)
    # Drop the zero-area triangles that touch the poles.
    p = normals[indices]
    area2 = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    return Mesh(normals * radius, normals, indices[area2 > 1e-12])


def _torus(major_radius: float, minor_radius: float, segments: int, sides: int) -> Mesh:
    """Around the Y axis; ``segments`` around the ring, ``sides`` around the tube."""
    u = np.linspace(0.0, 2.0 * np.pi, segments + 1)[:, None]
    v = np.linspace(0.0, 2.0 * np.pi, sides + 1)[None, :]
    centre = np.stack(np.broadcast_arrays(np.sin(u), 0.0 * u, np.cos(u)), -1)
    normals = np.stack(
        np.broadcast_arrays(np.cos(v) * np.sin(u), np.sin(v) + 0.0 * u, np.cos(v) * np.cos(u)), -1
    )
    positions = major_radius * centre + minor_radius * normals
    return Mesh(positions.reshape(-1, 3), normals.reshape(-1, 3), _grid_indices(segments, sides))


def _plane(size: float, divisions: int) -> Mesh:
    """A square in the XZ plane, facing +Y."""
    s = np.linspace(-size / 2.0, size / 2.0, divisions + 1)
    z, x = np.meshgrid(s, s, indexing="ij")
    positions = np.stack([x, np.zeros_like(x), z], -1).reshape(-1, 3)
    normals = np.tile([0.0, 1.0, 0.0], (len(positions), 1))
    return Mesh(positions, normals, _grid_indices(divisions, divisions))


def _cube(size: float) -> Mesh:
    """Axis-aligned, centred at the origin; four vertices per face so each face has its own normal."""
    positions, normals, indices = [], [], []
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            u = np.roll(n, 1) if sign > 0 else -np.roll(n, 1)
            v = np.cross(n, u)
            base = len(positions)
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                positions.append((n + du * u + dv * v) * size / 2.0)
                normals.append(n)
            indices += [(base, base + 1, base + 2), (base, base + 2, base + 3)]
    return Mesh(np.array(positions), np.array(normals), np.array(indices, np.uint32))


def _load_file(path: Path) -> Mesh:
    import trimesh  # imported here: loading it takes a while and only mesh files need it

    if not path.is_file():
        raise MeshError(f"{path}: mesh file not found")
    try:
        loaded = trimesh.load(path, force="mesh", process=False)
    except Exception as exc:  # trimesh raises many types for unreadable files
        raise MeshError(f"{path}: cannot read mesh ({type(exc).__name__}: {exc})") from None
    faces = np.asarray(getattr(loaded, "faces", np.empty((0, 3))))
    if faces.ndim != 2 or len(faces) == 0:
        raise MeshError(f"{path}: the file holds no triangles")
    positions = np.asarray(loaded.vertices, np.float64)
    normals = np.asarray(loaded.vertex_normals, np.float64)
    if not (np.isfinite(positions).all() and np.isfinite(normals).all()):
        raise MeshError(f"{path}: vertex positions or normals are not finite")
    return Mesh(positions, normals, faces.astype(np.uint32))


@lru_cache(maxsize=64)
def build_mesh(source: MeshSource) -> Mesh:
    """The triangles of a mesh source, built once per distinct source."""
    if isinstance(source, FileMesh):
        return _load_file(source.path)
    defaults = PRIMITIVE_PARAMS[source.kind]
    values = {name: default for name, (default, _) in defaults.items()} | dict(source.params)
    builders = {"sphere": _sphere, "torus": _torus, "plane": _plane, "cube": _cube}
    kwargs = {
        name: int(value) if defaults[name][1] is not None else float(value) for name, value in values.items()
    }
    return builders[source.kind](**kwargs)
