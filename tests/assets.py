"""Texture images and meshes with vertex colours, gloss and texture coordinates, written for tests."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from pygl_lighting.geometry import build_mesh
from pygl_lighting.model import PrimitiveMesh


def write_image(path: Path, pixels: np.ndarray, mode: str | None = None) -> Path:
    """``pixels`` (H, W[, C]) uint8, top row first, saved by Pillow (the format from the suffix)."""
    Image.fromarray(np.ascontiguousarray(pixels, np.uint8), mode).save(path)
    return path


def noise_image(path: Path, width: int, height: int, channels: int = 4, seed: int = 0) -> Path:
    """Random texels: every texel differs from its neighbours, so a wrong sample shows."""
    pixels = np.random.default_rng(seed).integers(0, 256, (height, width, channels), dtype=np.uint8)
    return write_image(path, pixels if channels > 1 else pixels[..., 0])


def checker_image(path: Path, cells: int, cell_px: int, a: tuple[int, ...], b: tuple[int, ...]) -> Path:
    """A cells x cells checkerboard of colours ``a`` and ``b``."""
    index = (np.add.outer(np.arange(cells * cell_px) // cell_px, np.arange(cells * cell_px) // cell_px) % 2)
    return write_image(path, np.where(index[..., None] == 0, np.array(a), np.array(b)).astype(np.uint8))


def coloured_sphere_ply(path: Path, rings: int = 16, segments: int = 32, color: tuple[int, ...] | None = None,
                        gloss: float | None = None) -> Path:
    """A sphere (ASCII PLY) with normals, texture coordinates, vertex colours that vary with the
    position, and a gloss that grows from the south pole to the north; or the one RGBA8 ``color``
    and ``gloss`` everywhere, where given."""
    mesh = build_mesh(PrimitiveMesh("sphere", (("rings", float(rings)), ("segments", float(segments)))))
    p = mesh.positions
    colors = np.round(np.clip(np.stack([0.5 + 0.5 * p[:, 0], 0.5 + 0.5 * p[:, 1], 0.5 - 0.5 * p[:, 2],
                                        0.6 + 0.4 * p[:, 1]], 1), 0, 1) * 255).astype(int)
    glosses = 0.5 + 0.5 * p[:, 1]
    if color is not None:
        colors[:] = color
    if gloss is not None:
        glosses[:] = gloss
    lines = ["ply", "format ascii 1.0", f"element vertex {len(p)}",
             *(f"property float {n}" for n in ("x", "y", "z", "nx", "ny", "nz", "s", "t")),
             *(f"property uchar {n}" for n in ("red", "green", "blue", "alpha")), "property float gloss",
             f"element face {len(mesh.indices)}", "property list uchar int vertex_indices", "end_header"]
    for v in range(len(p)):
        lines.append(" ".join([*(f"{x:.9g}" for x in (*p[v], *mesh.normals[v], *mesh.texcoords[v])),
                               *(str(c) for c in colors[v]), f"{glosses[v]:.9g}"]))
    lines += [f"3 {a} {b} {c}" for a, b, c in mesh.indices]
    path.write_text("\n".join(lines) + "\n")
    return path


def wide_uv_plane_obj(path: Path, low: float = -1.25, high: float = 2.25, divisions: int = 4) -> Path:
    """A 2 x 2 plane in XZ facing +Y (OBJ) whose texture coordinates run from ``low`` to ``high``,
    so that every wrap mode shows."""
    s = np.linspace(-1.0, 1.0, divisions + 1)
    uv = np.linspace(low, high, divisions + 1)
    lines = []
    for row in range(divisions + 1):
        for col in range(divisions + 1):
            lines.append(f"v {s[col]:.9g} 0 {-s[row]:.9g}")
            lines.append(f"vt {uv[col]:.9g} {uv[row]:.9g}")
    lines.append("vn 0 1 0")
    for row in range(divisions):
        for col in range(divisions):
            a = row * (divisions + 1) + col + 1
            b, c, d = a + 1, a + divisions + 1, a + divisions + 2
            lines += [f"f {a}/{a}/1 {b}/{b}/1 {d}/{d}/1", f"f {a}/{a}/1 {d}/{d}/1 {c}/{c}/1"]
    path.write_text("\n".join(lines) + "\n")
    return path


def source_case_files(folder: Path) -> dict[str, Path]:
    """The maps and meshes of tests/test_material_sources.py's cases, written to ``folder``."""
    return {
        "noise": noise_image(folder / "noise.png", 7, 5),
        "noise_rgb": noise_image(folder / "noise_rgb.png", 6, 9, channels=3, seed=1),
        "gloss": noise_image(folder / "gloss.png", 5, 4, channels=1, seed=2),
        "checker": checker_image(folder / "checker.png", 4, 3, (230, 40, 20), (20, 60, 220)),
        "sphere": coloured_sphere_ply(folder / "sphere.ply"),
        "plane": wide_uv_plane_obj(folder / "plane.obj"),
    }


def sliver_triangles(rng: np.random.Generator, count: int, exact: bool) -> tuple[list, list, list]:
    """(positions, faces, normals): a square facing +Z, and in front of it ``count`` triangles of
    three collinear vertices across the view: ``exact``: on lines along which float64 keeps them
    collinear (zero area), else the middle vertex a rounding off the line (near zero area). Random
    vertex normals."""
    positions = [(-1.5, -1.0, 0.0), (1.5, -1.0, 0.0), (1.5, 1.0, 0.0), (-1.5, 1.0, 0.0)]
    faces, normals = [(0, 1, 2), (0, 2, 3)], [(0.0, 0.0, 1.0)] * 4
    for _ in range(count):
        a, b = rng.uniform(-1.2, 1.2, 3), rng.uniform(-1.2, 1.2, 3)
        if exact:
            a, b = np.round(a * 8) / 8, np.round(b * 8) / 8
        a[2] = b[2] = 0.3
        middle = (a + b) / 2 if exact else a + rng.uniform(0.1, 0.9) * (b - a)
        faces.append((len(positions), len(positions) + 1, len(positions) + 2))
        positions += [tuple(a), tuple(b), tuple(middle)]
        normals += [tuple(rng.normal(size=3)) for _ in range(3)]
    return positions, faces, normals
