"""One primitive of a glTF 2.0 mesh as a Mesh, placed by its node's world matrix (baked into the
vertices, so a hierarchy with shear is drawn exactly). glTF's conventions become this package's:
texture coordinates have (0, 0) at the image's bottom-left (v' = 1 - v), and a matrix of negative
determinant reverses the winding (glTF 2.0 §3.7.4). A primitive without normals gets flat ones, as
the specification requires. No OpenGL here.
"""

from __future__ import annotations

import numpy as np

from .geometry import MAX_POSITION, MAX_TEXCOORD, Mesh
from .gltf_document import GltfDocument, read_gltf
from .model import GltfPrimitive

TRIANGLES = 4  # glTF's primitive mode for a triangle list (and its default)
GLOSS_ATTRIBUTE = "_PGL_GLOSS"  # an application attribute (glTF §3.7.2.1): the per-vertex gloss in [0, 1]


def primitive_where(source: GltfPrimitive) -> str:
    """The JSON path of the primitive ``source`` draws."""
    return f"meshes[{source.mesh}].primitives[{source.primitive}]"


def load_primitive(source: GltfPrimitive) -> Mesh:
    """The triangles of ``source``'s primitive, its normals, and the attributes it has
    (TEXCOORD_0, COLOR_0, _PGL_GLOSS), placed by ``source.matrix``. GltfError naming the JSON path
    for what cannot be read."""
    document = read_gltf(source.path)
    where = primitive_where(source)
    mesh = document.item(source.mesh, "meshes", "mesh")
    primitives = document.items("primitives", mesh, f"meshes[{source.mesh}]")
    if not 0 <= source.primitive < len(primitives):
        raise document.fail(f"meshes[{source.mesh}].primitives", f"has no primitive {source.primitive} "
                                                                 f"({len(primitives)} primitives)")
    primitive = primitives[source.primitive]
    if primitive.get("mode", TRIANGLES) != TRIANGLES:
        raise document.fail(f"{where}.mode", f"only triangle lists (mode 4) are drawn, not mode "
                                             f"{primitive.get('mode')!r} (points, lines, strips or fans)")
    if "targets" in primitive:
        raise document.fail(f"{where}.targets", "morph targets are not read: apply the shape keys before export")
    attributes = primitive.get("attributes")
    if not isinstance(attributes, dict) or "POSITION" not in attributes:
        raise document.fail(f"{where}.attributes", "must be an object with a POSITION accessor")
    at = f"{where}.attributes"
    positions = document.accessor(attributes["POSITION"], f"{at}.POSITION", ("VEC3",), floats_only=True)
    count = len(positions)
    indices = _indices(document, primitive, where, count)
    optional = {name: _attribute(document, attributes, name, at, count, kinds)
                for name, kinds in (("NORMAL", ("VEC3",)), ("TEXCOORD_0", ("VEC2",)), ("COLOR_0", ("VEC3", "VEC4")),
                                    (GLOSS_ATTRIBUTE, ("SCALAR",)))}
    normals = optional["NORMAL"]
    if normals is None:  # flat normals: each triangle its own three vertices
        corners = indices.ravel()
        positions = positions[corners]
        optional = {name: None if values is None else values[corners] for name, values in optional.items()}
        indices = np.arange(len(corners), dtype=np.int64).reshape(-1, 3)
        triangles = positions.reshape(-1, 3, 3)
        normals = np.repeat(np.cross(triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]), 3, axis=0)
    matrix = np.array(source.matrix, np.float64).reshape(4, 4).T  # glTF stores column-major
    linear = matrix[:3, :3]
    with np.errstate(all="ignore"):
        determinant = np.linalg.det(linear)
        if not np.isfinite(determinant) or determinant == 0.0:
            raise document.fail(where, "is placed by a singular matrix (a scale of 0, say): its normals are undefined")
        placed = positions @ linear.T + matrix[:3, 3]
        placed_normals = normals @ np.linalg.inv(linear)  # (inverse transpose) applied to row vectors
    _check_positions(document, f"{at}.POSITION", positions, "")
    _check_positions(document, f"{at}.POSITION", placed, " placed by its node")
    if not np.isfinite(placed_normals).all():
        raise document.fail(f"{at}.NORMAL", "a normal is not finite")
    if determinant < 0.0:
        indices = indices[:, [0, 2, 1]]
    return Mesh(placed, placed_normals, indices.astype(np.uint32), _texcoords(document, optional["TEXCOORD_0"], at),
                _colors(document, optional["COLOR_0"], at), _gloss(document, optional[GLOSS_ATTRIBUTE], at))


def _indices(document: GltfDocument, primitive: dict, where: str, count: int) -> np.ndarray:
    """The triangles' vertex indices, (m, 3) int64: the indices accessor's, or the vertices in order."""
    if "indices" in primitive:
        values = document.accessor(primitive["indices"], f"{where}.indices", ("SCALAR",)).ravel()
        component = document.items("accessors")[primitive["indices"]].get("componentType")
        if component not in (5121, 5123, 5125):
            raise document.fail(f"{where}.indices", "indices must be unsigned bytes, shorts or ints "
                                                     f"(componentType 5121, 5123 or 5125), not {component!r}")
        if values.max() >= count:
            raise document.fail(f"{where}.indices", f"index {int(values.max())} names a vertex beyond the "
                                                     f"{count} of POSITION")
    else:
        values = np.arange(count, dtype=np.float64)
    if len(values) % 3:
        raise document.fail(f"{where}.indices" if "indices" in primitive else f"{where}.attributes.POSITION",
                            f"{len(values)} vertices do not make whole triangles")
    return values.astype(np.int64).reshape(-1, 3)


def _attribute(document: GltfDocument, attributes: dict, name: str, at: str, count: int,
               kinds: tuple[str, ...]) -> np.ndarray | None:
    if name not in attributes:
        return None
    values = document.accessor(attributes[name], f"{at}.{name}", kinds)
    if len(values) != count:
        raise document.fail(f"{at}.{name}", f"has {len(values)} elements, POSITION {count}: one a vertex")
    return values


def _check_positions(document: GltfDocument, where: str, positions: np.ndarray, placed: str) -> None:
    """Finite and at most MAX_POSITION in magnitude, as scene files' numbers."""
    bad = ~(np.abs(positions) <= MAX_POSITION).all(axis=1)  # NaN compares false
    if bad.any():
        vertex = int(np.flatnonzero(bad)[0])
        raise document.fail(where, f"vertex {vertex}{placed} is at {tuple(float(c) for c in positions[vertex])}: "
                                   f"coordinates must be finite and at most {MAX_POSITION:g} in magnitude")


def _texcoords(document: GltfDocument, uv: np.ndarray | None, at: str) -> np.ndarray | None:
    if uv is None:
        return None
    if not (np.abs(uv) <= MAX_TEXCOORD).all():
        raise document.fail(f"{at}.TEXCOORD_0", f"texture coordinates must be finite and at most {MAX_TEXCOORD:g} "
                                                "in magnitude")
    return np.column_stack([uv[:, 0], 1.0 - uv[:, 1]])  # glTF's (0, 0) is the image's top-left


def _colors(document: GltfDocument, colors: np.ndarray | None, at: str) -> np.ndarray | None:
    if colors is None:
        return None
    _check_unit(document, f"{at}.COLOR_0", colors, "colours")
    return colors if colors.shape[1] == 4 else np.column_stack([colors, np.ones(len(colors))])


def _gloss(document: GltfDocument, gloss: np.ndarray | None, at: str) -> np.ndarray | None:
    if gloss is None:
        return None
    _check_unit(document, f"{at}.{GLOSS_ATTRIBUTE}", gloss, "gloss values")
    return gloss[:, 0]


def _check_unit(document: GltfDocument, where: str, values: np.ndarray, what: str) -> None:
    if not ((values >= 0.0) & (values <= 1.0)).all():
        raise document.fail(where, f"{what} must be in [0, 1]")
