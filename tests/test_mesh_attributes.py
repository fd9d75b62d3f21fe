"""Per-vertex texture coordinates, colours and gloss: primitives, and OBJ, PLY and glTF/GLB files."""

from __future__ import annotations

import base64
import copy
import itertools
import json
import re
import struct
from pathlib import Path

import numpy as np
import pytest

from pygl_lighting.errors import MeshError
from pygl_lighting.geometry import build_mesh, require
from pygl_lighting.model import FileMesh, PrimitiveMesh

PRIMITIVES = [
    PrimitiveMesh("sphere", (("rings", 6.0), ("segments", 8.0))),
    PrimitiveMesh("torus", (("segments", 8.0), ("sides", 6.0))),
    PrimitiveMesh("plane", (("divisions", 3.0), ("size", 3.0))),
    PrimitiveMesh("cube", (("size", 2.0),)),
]


def load(path: Path):
    return build_mesh(FileMesh(path))


@pytest.fixture
def obj_mesh(tmp_path):
    """Builds a mesh from OBJ text, in a fresh file each time (build_mesh caches by path)."""
    count = itertools.count()

    def build(text: str):
        path = tmp_path / f"m{next(count)}.obj"
        path.write_text(text)
        return load(path)

    return build


# ---- primitives --------------------------------------------------------------------------------


@pytest.mark.parametrize("source", PRIMITIVES, ids=lambda s: s.kind)
def test_primitive_texcoords_are_upright_seen_from_outside(source):
    """Over every triangle, cross(dP/du, dP/dv) points along the outward normal: u goes right and v
    up for a viewer facing the surface, so the image is not mirrored."""
    mesh = build_mesh(source)
    assert mesh.texcoords.shape == (len(mesh.positions), 2) and mesh.texcoords.dtype == np.float64
    assert mesh.texcoords.min() == 0.0 and mesh.texcoords.max() == 1.0
    assert mesh.colors is None and mesh.gloss is None
    p, t = mesh.positions[mesh.indices], mesh.texcoords[mesh.indices]
    edges = np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]], -1)  # (m, 3, 2)
    uv_edges = np.stack([t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]], -1)  # (m, 2, 2)
    jacobian = edges @ np.linalg.inv(uv_edges)  # columns dP/du, dP/dv
    tangent_normal = np.cross(jacobian[..., 0], jacobian[..., 1])
    tangent_normal /= np.linalg.norm(tangent_normal, axis=1, keepdims=True)
    normal = mesh.normals[mesh.indices].mean(axis=1)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    cosine = np.einsum("ij,ij->i", tangent_normal, normal)
    # flat faces exactly; curved ones within the coarse facets' angle
    assert cosine.min() > (1.0 - 1e-12 if source.kind in ("plane", "cube") else 0.8)


def test_sphere_texcoords_follow_longitude_and_latitude():
    mesh = build_mesh(PRIMITIVES[0])
    x, y, z = mesh.positions.T
    np.testing.assert_allclose(mesh.texcoords[:, 1], 1.0 - np.arccos(np.clip(y, -1, 1)) / np.pi, atol=1e-12)
    assert (mesh.texcoords[y == y.max(), 1] == 1.0).all() and (mesh.texcoords[y == y.min(), 1] == 0.0).all()
    inside = (np.abs(y) < 1.0 - 1e-9) & (mesh.texcoords[:, 0] < 1.0)  # off the poles and the seam's copy
    np.testing.assert_allclose(mesh.texcoords[inside, 0], np.mod(np.arctan2(x, z)[inside], 2 * np.pi) / (2 * np.pi),
                               atol=1e-12)


def test_torus_texcoords_are_the_ring_and_tube_angles():
    mesh = build_mesh(PRIMITIVES[1])
    x, y, z = mesh.positions.T
    ring = np.arctan2(x, z) / (2 * np.pi)
    tube = np.arctan2(y, np.hypot(x, z) - 1.0) / (2 * np.pi)
    for coordinate, turns in zip(mesh.texcoords.T, (ring, tube)):
        assert np.abs((coordinate - turns + 0.5) % 1.0 - 0.5).max() < 1e-12  # the same angle, modulo a turn


def test_plane_corners():
    mesh = build_mesh(PRIMITIVES[2])
    corners = {(-1.5, -1.5): (0.0, 1.0), (1.5, -1.5): (1.0, 1.0), (-1.5, 1.5): (0.0, 0.0), (1.5, 1.5): (1.0, 0.0)}
    for (x, z), uv in corners.items():
        (index,) = np.flatnonzero((mesh.positions[:, 0] == x) & (mesh.positions[:, 2] == z))
        assert tuple(mesh.texcoords[index]) == uv


def test_each_cube_face_shows_the_whole_image():
    mesh = build_mesh(PRIMITIVES[3])
    for face in range(6):
        corners = mesh.texcoords[4 * face:4 * face + 4]
        assert sorted(map(tuple, corners)) == [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)]


def test_build_mesh_is_cached():
    assert build_mesh(PRIMITIVES[0]) is build_mesh(PrimitiveMesh("sphere", (("rings", 6.0), ("segments", 8.0))))


# ---- require -----------------------------------------------------------------------------------


def test_require_returns_the_array_or_says_what_is_missing(tmp_path):
    sphere = PrimitiveMesh("sphere")
    assert require(sphere, "texcoords", "the texture") is build_mesh(sphere).texcoords
    with pytest.raises(MeshError, match=r"^the sphere primitive: the diffuse's source needs per-vertex colours, "
                                        r"and the mesh has none \(OBJ .*PLY red/green/blue.*glTF COLOR_0\)$"):
        require(sphere, "colors", "the diffuse's source")
    with pytest.raises(MeshError, match=r"^the sphere primitive: the shininess's source needs per-vertex gloss, "
                                        r"and the mesh has none \(a PLY vertex property 'gloss', a glTF attribute _PGL_GLOSS\)$"):
        require(sphere, "gloss", "the shininess's source")
    path = tmp_path / "x.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(MeshError, match=rf"^the mesh file {re.escape(str(path))}: the texture needs per-vertex "
                                        r"texture coordinates, and the mesh has none \(OBJ vt.*; a file of several parts needs them on every part\)$"):
        require(FileMesh(path), "texcoords", "the texture")


# ---- OBJ ---------------------------------------------------------------------------------------

TRIANGLE = "v 0 0 0{}\nv 1 0 0{}\nv 0 1 0{}\n"


def test_obj_texcoords_are_read_as_written(obj_mesh):
    """OBJ's vt already has (0, 0) at the image's bottom-left: the values pass through."""
    mesh = obj_mesh(TRIANGLE.format("", "", "") + "vt 0.125 0.25\nvt 0.875 0.25\nvt 0.125 0.75\nf 1/1 2/2 3/3\n")
    np.testing.assert_array_equal(mesh.texcoords, [[0.125, 0.25], [0.875, 0.25], [0.125, 0.75]])
    assert mesh.colors is None and mesh.gloss is None


def test_obj_vertex_colours_with_and_without_texcoords(obj_mesh):
    colours = (" 1 0 0", " 0 1 0", " 0.2 0.4 1")
    expected = [[1, 0, 0, 1], [0, 1, 0, 1], [0.2, 0.4, 1, 1]]
    np.testing.assert_allclose(obj_mesh(TRIANGLE.format(*colours) + "f 1 2 3\n").colors, expected, atol=0.5 / 255)
    textured = obj_mesh(TRIANGLE.format(*colours) + "vt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    np.testing.assert_allclose(textured.colors, expected, atol=0.5 / 255)
    np.testing.assert_array_equal(textured.texcoords, [[0, 0], [1, 0], [0, 1]])


def test_obj_texcoords_split_vertices_along_seams(obj_mesh):
    mesh = obj_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\n"
                         "f 1/1 2/2 3/3\nf 2/4 4/2 3/3\n")
    for triangle, expected in zip(mesh.indices, [[[0, 0], [1, 0], [0, 1]], [[0.5, 0.5], [1, 0], [0, 1]]]):
        np.testing.assert_array_equal(mesh.texcoords[triangle], expected)


def test_obj_bad_attributes_name_the_file(obj_mesh):
    with pytest.raises(MeshError, match=r"m\d+\.obj: texture coordinates of vertex 1 are not finite"):
        obj_mesh(TRIANGLE.format("", "", "") + "vt 0 0\nvt nan 0\nvt 0 1\nf 1/1 2/2 3/3\n")
    with pytest.raises(MeshError, match=r"m\d+\.obj: vertex colours must lie in \[0, 1\], and vertex 2 has "):
        obj_mesh(TRIANGLE.format(" 1 0 0", " 0 1 0", " 0 2 0") + "vt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n")


# ---- PLY ---------------------------------------------------------------------------------------


def write_ply(path: Path, properties: list[tuple[str, str]], vertices: list[tuple], faces: list[tuple[int, ...]],
              binary: bool = False, face_texcoords: list[tuple[float, ...]] | None = None) -> Path:
    """A PLY file with the given vertex properties ((type, name) pairs) and triangles."""
    header = ["ply", f"format {'binary_little_endian' if binary else 'ascii'} 1.0", f"element vertex {len(vertices)}"]
    header += [f"property {kind} {name}" for kind, name in properties]
    header += [f"element face {len(faces)}", "property list uchar int vertex_indices"]
    header += ["property list uchar float texcoord"] * (face_texcoords is not None) + ["end_header"]
    corners = face_texcoords or [()] * len(faces)
    if not binary:
        rows = [" ".join(map(str, v)) for v in vertices]
        rows += [" ".join(map(str, (len(f), *f) + ((len(c), *c) if c else ()))) for f, c in zip(faces, corners)]
        path.write_text("\n".join(header + rows) + "\n")
        return path
    codes = {"float": "f", "uchar": "B", "double": "d"}
    vertex_format = "<" + "".join(codes[kind] for kind, _ in properties)
    body = b"".join(struct.pack(vertex_format, *v) for v in vertices)
    for f, c in zip(faces, corners):
        body += struct.pack(f"<B{len(f)}i", len(f), *f) + (struct.pack(f"<B{len(c)}f", len(c), *c) if c else b"")
    path.write_bytes(("\n".join(header) + "\n").encode() + body)
    return path


XYZ = [("float", "x"), ("float", "y"), ("float", "z")]
RGB = [("uchar", "red"), ("uchar", "green"), ("uchar", "blue")]


@pytest.mark.parametrize("binary", [False, True], ids=["ascii", "binary"])
def test_ply_vertex_colours_and_gloss(tmp_path, binary):
    vertices = [(0, 0, 0, 255, 0, 0, 0.25), (1, 0, 0, 0, 128, 0, 0.5), (0, 1, 0, 0, 0, 51, 1.0)]
    mesh = load(write_ply(tmp_path / "m.ply", XYZ + RGB + [("float", "gloss")], vertices, [(0, 1, 2)], binary))
    np.testing.assert_array_equal(mesh.colors, [[1, 0, 0, 1], [0, 128 / 255, 0, 1], [0, 0, 51 / 255, 1]])
    np.testing.assert_array_equal(mesh.gloss, [0.25, 0.5, 1.0])
    assert mesh.gloss.dtype == np.float64 and mesh.texcoords is None


@pytest.mark.parametrize("binary", [False, True], ids=["ascii", "binary"])
def test_ply_attributes_stay_on_their_vertices_in_file_order(tmp_path, binary):
    """With texture coordinates too, trimesh would re-index the vertices; ours keep the file's order,
    so colours, gloss and UVs stay together (vertex 0 is referenced by no face)."""
    properties = XYZ + RGB + [("uchar", "alpha"), ("float", "s"), ("float", "t"), ("float", "gloss")]
    vertices = [(9, 9, 9, 1, 2, 3, 4, 0.5, 0.5, 0.0), (1, 0, 0, 0, 255, 0, 128, 0.75, 0.25, 0.5),
                (0, 0, 0, 255, 0, 0, 255, 0.25, 0.25, 0.125), (0, 1, 0, 0, 0, 255, 255, 0.25, 0.75, 1.0),
                (1, 1, 0, 10, 20, 30, 40, 0.75, 0.75, 0.75)]
    mesh = load(write_ply(tmp_path / "m.ply", properties, vertices, [(2, 1, 4), (4, 3, 2)], binary))
    table = np.array(vertices, np.float64)
    np.testing.assert_array_equal(mesh.positions, table[:, :3])
    np.testing.assert_array_equal(mesh.colors, table[:, 3:7] / 255)
    # PLY's s, t: bottom-left, as written (trimesh gives (0, 0) to a vertex no face uses)
    np.testing.assert_array_equal(mesh.texcoords[1:], table[1:, 7:9])
    np.testing.assert_array_equal(mesh.gloss, table[:, 9])
    np.testing.assert_array_equal(mesh.indices, [[2, 1, 4], [4, 3, 2]])


@pytest.mark.parametrize("binary", [False, True], ids=["ascii", "binary"])
def test_ply_per_corner_texcoords_must_agree_at_shared_vertices(tmp_path, binary):
    vertices = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)]
    faces = [(0, 1, 2), (1, 3, 2)]
    agreeing = [(0, 0, 1, 0, 0, 1), (1, 0, 1, 1, 0, 1)]
    mesh = load(write_ply(tmp_path / "ok.ply", XYZ, vertices, faces, binary, agreeing))
    np.testing.assert_array_equal(mesh.texcoords, [[0, 0], [1, 0], [0, 1], [1, 1]])
    seam = [(0, 0, 1, 0, 0, 1), (0.5, 0, 1, 1, 0, 1)]  # vertex 1 at u = 1 in one face, 0.5 in the other
    with pytest.raises(MeshError, match=r"seam\.ply: the per-corner texture coordinates \(face property "
                                        r"'texcoord'\) differ between faces that share a vertex"):
        load(write_ply(tmp_path / "seam.ply", XYZ, vertices, faces, binary, seam))


def test_ply_face_colours_are_not_vertex_colours(tmp_path):
    path = tmp_path / "faces.ply"
    path.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nproperty uchar red\n"
                    "property uchar green\nproperty uchar blue\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n")
    assert load(path).colors is None


@pytest.mark.parametrize(("gloss", "message"), [
    (1.5, r"g\.ply: gloss must lie in \[0, 1\], and vertex 1 has 1\.5"),
    (-0.25, r"g\.ply: gloss must lie in \[0, 1\], and vertex 1 has -0\.25"),
    ("nan", r"g\.ply: gloss must lie in \[0, 1\], and vertex 1 has nan"),
])
def test_ply_gloss_out_of_range(tmp_path, gloss, message):
    vertices = [(0, 0, 0, 0.5), (1, 0, 0, gloss), (0, 1, 0, 1.0)]
    with pytest.raises(MeshError, match=message):
        load(write_ply(tmp_path / "g.ply", XYZ + [("float", "gloss")], vertices, [(0, 1, 2)]))


def test_ply_non_finite_texcoords(tmp_path):
    vertices = [(0, 0, 0, 0, 0), (1, 0, 0, 1, 0), (0, 1, 0, 0, "inf")]
    with pytest.raises(MeshError, match=r"uv\.ply: texture coordinates of vertex 2 are not finite"):
        load(write_ply(tmp_path / "uv.ply", XYZ + [("float", "s"), ("float", "t")], vertices, [(0, 1, 2)]))


# ---- glTF / GLB --------------------------------------------------------------------------------

_COMPONENT = {np.dtype("float32"): 5126, np.dtype("uint8"): 5121, np.dtype("uint16"): 5123}
_TYPE = {1: "SCALAR", 2: "VEC2", 3: "VEC3", 4: "VEC4"}


def gltf_document(attributes: dict[str, np.ndarray], material: bool, translations: tuple = ((0, 0, 0),)):
    """A glTF 2.0 document (JSON, binary buffer) with one triangle primitive, instanced once per
    translation; integer attributes are normalised, as COLOR_0 requires."""
    arrays = {**attributes, "indices": np.array([0, 1, 2], np.uint16)}
    views, accessors, blob = [], [], b""
    for name, array in arrays.items():
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": array.nbytes})
        accessor = {"bufferView": len(views) - 1, "componentType": _COMPONENT[array.dtype], "count": len(array),
                    "type": _TYPE[1 if array.ndim == 1 else array.shape[1]]}
        if name == "POSITION":
            accessor |= {"min": array.min(0).tolist(), "max": array.max(0).tolist()}
        if name != "indices" and array.dtype.kind == "u":
            accessor["normalized"] = True
        accessors.append(accessor)
        blob += array.tobytes() + b"\0" * (-array.nbytes % 4)
    primitive = {"attributes": {name: i for i, name in enumerate(attributes)}, "indices": len(attributes)}
    document = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": list(range(len(translations)))}],
        "nodes": [{"mesh": 0, "translation": list(t)} for t in translations],
        "meshes": [{"primitives": [primitive | ({"material": 0} if material else {})]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]}}],
        "buffers": [{"byteLength": len(blob)}], "bufferViews": views, "accessors": accessors,
    }
    return document, blob


def write_gltf(path: Path, document: dict, blob: bytes) -> Path:
    """``.gltf`` with the buffer in a data URI, or ``.glb``: the binary container of JSON + BIN chunks."""
    if path.suffix == ".gltf":
        document["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
        path.write_text(json.dumps(document))
        return path
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    path.write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks)
    return path


POSITIONS = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
FILE_UV = np.array([[0.125, 0.25], [0.875, 0.25], [0.125, 0.75]], np.float32)  # glTF: (0, 0) at the top-left
COLOURS = np.array([[1, 0, 0, 1], [0, 1, 0, 0.5], [0, 0, 1, 0.25]], np.float32)


@pytest.mark.parametrize("suffix", [".gltf", ".glb"])
def test_gltf_texcoords_are_flipped_to_bottom_left_and_colours_kept(tmp_path, suffix):
    """A primitive with COLOR_0 and TEXCOORD_0 (and a material, without which trimesh drops UVs)."""
    document = gltf_document({"POSITION": POSITIONS, "COLOR_0": COLOURS, "TEXCOORD_0": FILE_UV}, material=True)
    mesh = load(write_gltf(tmp_path / f"m{suffix}", *document))
    np.testing.assert_allclose(mesh.texcoords, np.column_stack([FILE_UV[:, 0], 1.0 - FILE_UV[:, 1]]), atol=1e-7)
    np.testing.assert_array_equal(mesh.colors, COLOURS)
    assert mesh.gloss is None


@pytest.mark.parametrize("material", [False, True])
def test_gltf_8bit_colours_with_and_without_material(tmp_path, material):
    bytes_ = np.array([[255, 0, 0, 255], [0, 128, 0, 255], [0, 0, 51, 0]], np.uint8)
    document = gltf_document({"POSITION": POSITIONS, "COLOR_0": bytes_}, material)
    mesh = load(write_gltf(tmp_path / "m.glb", *document))
    np.testing.assert_array_equal(mesh.colors, bytes_ / 255)
    assert mesh.texcoords is None


def test_gltf_instances_are_placed_and_their_attributes_joined(tmp_path):
    document = gltf_document({"POSITION": POSITIONS, "COLOR_0": COLOURS, "TEXCOORD_0": FILE_UV}, material=True,
                             translations=((0, 0, 0), (5, 0, 0)))
    mesh = load(write_gltf(tmp_path / "two.glb", *document))
    assert len(mesh.positions) == 6 and len(mesh.colors) == 6 and len(mesh.texcoords) == 6
    assert sorted(mesh.positions[:, 0]) == [0, 0, 1, 5, 5, 6]
    np.testing.assert_array_equal(mesh.indices, [[0, 1, 2], [3, 4, 5]])
    np.testing.assert_array_equal(mesh.colors, np.vstack([COLOURS, COLOURS]))


def test_gltf_colour_out_of_range(tmp_path):
    bad = COLOURS.copy()
    bad[2, 1] = 1.5
    document = gltf_document({"POSITION": POSITIONS, "COLOR_0": bad, "TEXCOORD_0": FILE_UV}, material=True)
    with pytest.raises(MeshError, match=r"bad\.gltf: vertex colours must lie in \[0, 1\], and vertex 2 has "):
        load(write_gltf(tmp_path / "bad.gltf", *document))


@pytest.mark.parametrize("binary", [False, True], ids=["ascii", "binary"])
def test_a_files_own_normals_are_kept(tmp_path, binary):
    """Not the face normals trimesh would compute: PLY normals next to texture coordinates, OBJ vn,
    and glTF NORMAL turned by its node's rotation."""
    normals = np.array([[0.6, 0.0, 0.8], [0.0, 0.6, 0.8], [0.0, 0.0, 1.0]])
    properties = XYZ + [("float", "nx"), ("float", "ny"), ("float", "nz"), ("float", "s"), ("float", "t")]
    vertices = [(*p, *n, 0.5, 0.5) for p, n in zip(POSITIONS.tolist(), normals.tolist())]
    ply = load(write_ply(tmp_path / "n.ply", properties, vertices, [(0, 1, 2)], binary))
    np.testing.assert_allclose(ply.normals, normals, atol=1e-7)
    obj = tmp_path / "n.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0.6 0 0.8\nf 1//1 2//1 3//1\n")
    np.testing.assert_allclose(load(obj).normals, [[0.6, 0.0, 0.8]] * 3)
    document, blob = gltf_document({"POSITION": POSITIONS, "NORMAL": normals.astype(np.float32)}, material=False)
    document["nodes"][0]["rotation"] = [0.0, 0.0, np.sqrt(0.5), np.sqrt(0.5)]  # 90 degrees about +Z
    gltf = load(write_gltf(tmp_path / "n.glb", document, blob))
    np.testing.assert_allclose(gltf.normals, normals[:, [1, 0, 2]] * [-1, 1, 1], atol=1e-6)


def test_texture_coordinates_beyond_float32_range_are_refused(obj_mesh):
    with pytest.raises(MeshError, match=r"texture coordinates of vertex 1 exceed 1e\+06 in magnitude"):
        obj_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1e7 0\nvt 0 1\nf 1/1 2/2 3/3\n")


def test_texture_coordinates_on_only_some_parts_of_a_file_are_named_as_such(obj_mesh, tmp_path):
    path = tmp_path / "two.obj"
    path.write_text("o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n"
                    "o b\nv 2 0 0\nv 3 0 0\nv 2 1 0\nf 4 5 6\n")
    assert len(build_mesh(FileMesh(path)).positions) == 6 and build_mesh(FileMesh(path)).texcoords is None
    with pytest.raises(MeshError, match=r"a file of several parts needs them on every part\)$"):
        require(FileMesh(path), "texcoords", "the texture")


# ---- zero-area triangles, and what a file must not hold (issue 10 §4) -----------------------------


def test_zero_area_triangles_are_dropped_and_counted(obj_mesh):
    """A repeated corner and three corners on a line: the oracle could not interpolate over them."""
    mesh = obj_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\nf 1 2 4\n")
    np.testing.assert_array_equal(mesh.indices, [[0, 1, 2]])
    assert mesh.dropped_triangles == 2 and len(mesh.positions) == 4


def test_a_file_of_zero_area_triangles_only_is_refused(obj_mesh):
    with pytest.raises(MeshError, match=r"m0\.obj: no triangle has a non-zero area \(of 2\)$"):
        obj_mesh("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n")


@pytest.mark.parametrize("source", PRIMITIVES, ids=lambda s: s.kind)
def test_primitives_have_no_zero_area_triangles_to_drop(source):
    assert build_mesh(source).dropped_triangles == 0


def test_a_torus_whose_tube_meets_its_axis_drops_the_triangles_there():
    """Minor radius = major radius: the tube's inner ring of vertices is one point, and each of the
    8 x 2 cells beside it has a triangle with two corners there."""
    mesh = build_mesh(PrimitiveMesh("torus", (("major_radius", 1.0), ("minor_radius", 1.0), ("segments", 8.0),
                                              ("sides", 6.0))))
    assert mesh.dropped_triangles == 16 and len(mesh.indices) == 2 * 8 * 6 - 16


@pytest.mark.parametrize(("text", "message"), [
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", r"line 4: a face refers to index 0 \(OBJ indices count from 1"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", r"line 4: a face refers to vertex 9 of 3: 'f 1 2 9'$"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", r"line 5: a face refers to texture coordinate 2 of 1"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", r"line 4: a face refers to vertex -4, before the first \(3 so far\)"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", r"line 4: a face needs at least 3 vertices: 'f 1 2'$"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3.5\n", r"line 4: each corner must be v, v/vt, v/vt/vn or v//vn, each an integer"),
    ("v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", r"line 2: not all numbers: 'v 1 x 0'$"),
    ("v 1e300 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", r"vertex 0 is at \(1e\+300, 0\.0, 0\.0\): coordinates must be finite"),
    ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\n", r"the normal of vertex 0 is \(0\.0, 0\.0, 0\.0\), shorter than"),
])
def test_obj_faces_and_vertices_are_checked(obj_mesh, text, message):
    with pytest.raises(MeshError, match=r"m0\.obj: " + message):
        obj_mesh(text)


PLY_XYZ = [("float", "x"), ("float", "y"), ("float", "z")]


@pytest.mark.parametrize("binary", [False, True], ids=["ascii", "binary"])
@pytest.mark.parametrize("index", [3, 2**31 - 1, -1])
def test_ply_face_indices_must_name_a_vertex(tmp_path, binary, index):
    path = write_ply(tmp_path / "m.ply", PLY_XYZ, [tuple(p) for p in POSITIONS], [(0, 1, index)], binary)
    with pytest.raises(MeshError, match=rf"m\.ply: face 0 refers to vertex {index} of 3$"):
        load(path)


def test_ascii_ply_lines_must_match_the_header(tmp_path):
    path = tmp_path / "m.ply"
    path.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n255 0 1 2\n")
    with pytest.raises(MeshError, match=r"m\.ply: line 13 \(face 0\): 4 values, where the header and the list "
                                        r"lengths say 256$"):
        load(path)


def test_binary_ply_face_lists_must_all_have_the_first_length(tmp_path):
    path = write_ply(tmp_path / "m.ply", PLY_XYZ, [tuple(p) for p in POSITIONS], [(0, 1, 2), (0, 1, 2)], binary=True)
    data = bytearray(path.read_bytes())
    data[-13] = 2  # the second face's list length: 3 -> 2, its bytes unchanged
    path.write_bytes(bytes(data))
    with pytest.raises(MeshError, match=r"m\.ply: face 1's list 'vertex_indices' has 2 entries and face 0's 3"):
        load(path)


@pytest.mark.parametrize("suffix", [".gltf", ".glb"])
def test_gltf_indices_and_buffers_are_checked(tmp_path, suffix):
    document, blob = gltf_document({"POSITION": POSITIONS}, material=False)
    with pytest.raises(MeshError, match=r"buffers\[0\]: holds \d+ bytes, fewer than its byteLength \d+$"):
        load(write_gltf(tmp_path / f"short{suffix}", copy.deepcopy(document), blob[:-4]))
    big = np.frombuffer(blob, np.uint8).copy()
    index_view = next(v for v in document["bufferViews"] if v["byteLength"] == 6)  # the uint16 indices
    big[index_view["byteOffset"] + 4:index_view["byteOffset"] + 6] = [0xFF, 0xFF]
    with pytest.raises(MeshError, match=r"face 0 refers to vertex 65535 of 3$"):
        load(write_gltf(tmp_path / f"index{suffix}", copy.deepcopy(document), big.tobytes()))


def test_a_mesh_file_over_the_size_limit_is_refused_before_it_is_read(tmp_path, monkeypatch):
    from pygl_lighting import geometry

    monkeypatch.setattr(geometry, "MAX_MESH_FILE_BYTES", 10)
    path = tmp_path / "m.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.raises(MeshError, match=r"m\.obj: cannot read mesh \(is 32 bytes, more than the 10 allowed\)$"):
        load(path)


def test_a_primitive_over_the_memory_budget_is_refused_before_it_is_built(monkeypatch):
    from pygl_lighting import geometry

    monkeypatch.setattr(geometry, "MAX_MESH_BYTES", 2**28)
    source = PrimitiveMesh("plane", (("divisions", 1200.0),))
    assert geometry.primitive_counts(source) == (1201**2, 2 * 1200**2)
    with pytest.raises(MeshError, match=r"^the plane primitive: 1,442,401 vertices and 2,880,000 triangles take about "
                                        r"0\.3 GiB to build, more than the 0\.25 GiB a mesh may \(MAX_MESH_BYTES\): use "
                                        r"fewer divisions$"):
        build_mesh(source)


@pytest.mark.parametrize("source", [
    PrimitiveMesh("sphere", (("rings", 5.0), ("segments", 7.0))), PrimitiveMesh("torus", (("segments", 5.0), ("sides", 4.0))),
    PrimitiveMesh("plane", (("divisions", 6.0),)), PrimitiveMesh("cube")], ids=lambda s: s.kind)
def test_primitive_counts_are_what_is_built(source):
    from pygl_lighting.geometry import primitive_counts

    mesh = build_mesh(source)
    assert primitive_counts(source) == (len(mesh.positions), len(mesh.indices))


def test_a_material_library_that_is_a_fifo_is_skipped_without_blocking(tmp_path):
    """trimesh would block opening it; it reads the mesh as without a missing library."""
    import os
    import signal

    os.mkfifo(tmp_path / "m.mtl")
    path = tmp_path / "m.obj"
    path.write_text("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    blocked = []

    def unblock(signum, frame):  # trimesh swallows what this raises: the list says it came
        blocked.append(signum)
        raise InterruptedError

    previous = signal.signal(signal.SIGALRM, unblock)
    signal.alarm(20)
    try:
        np.testing.assert_array_equal(load(path).indices, [[0, 1, 2]])
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    assert not blocked
