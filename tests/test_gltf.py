"""glTF 2.0 in and out: a Blender-like file read as a scene (hierarchy, camera, lights, materials,
textures) and checked against the oracle; every example scene written as .gltf and .glb and read
back the same; the stated light mapping; and broken files refused in one line naming the JSON path."""

from __future__ import annotations

import copy
import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import trimesh

from pygl_lighting.cli import main
from pygl_lighting.errors import PglError
from pygl_lighting.geometry import build_mesh
from pygl_lighting.gltf_export import gltf_file
from pygl_lighting.lighting import attenuation
from pygl_lighting.model import GltfPrimitive, Scene, TextureMap
from pygl_lighting.scene_file import default_scene_path, load_scene
from pygl_lighting.scene_writer import write_scene
from pygl_lighting.shipped import shipped_dir
from pygl_lighting.verify import check_scene
from tests.gltf_files import blender_like, blender_like_document, write_gltf

SIZE = (64, 48)
EXAMPLES = sorted(shipped_dir("examples").glob("*.json"))


@pytest.fixture(autouse=True)
def image_cache(tmp_path_factory, monkeypatch):
    """Embedded images go to a cache of this test's own, not the user's."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path_factory.mktemp("cache")))


def _matrix(translation=(0, 0, 0), rotation=(0, 0, 0, 1), scale=(1, 1, 1)) -> np.ndarray:
    """T · R · S through trimesh's own quaternion code (w first), independent of the reader's."""
    x, y, z, w = rotation
    m = trimesh.transformations.quaternion_matrix([w, x, y, z])
    m[:3, :3] *= scale
    m[:3, 3] = translation
    return m


@pytest.mark.parametrize("name", ["blender.gltf", "blender.glb"])
def test_a_blender_like_file_reads_as_its_hierarchy_places_it(tmp_path, name):
    scene = load_scene(blender_like(tmp_path / name))
    document, _ = blender_like_document(embed_image=False)
    nodes = document["nodes"]
    root = _matrix(rotation=nodes[0]["rotation"], scale=nodes[0]["scale"])
    ball = root @ np.array(nodes[2]["matrix"]).reshape(4, 4).T
    floor = root @ _matrix(nodes[1]["translation"], scale=nodes[1]["scale"])
    assert [o.name for o in scene.objects] == ["Floor", "Ball"]
    sphere = trimesh.creation.icosphere(subdivisions=2)
    placed = build_mesh(scene.objects[1].mesh)
    np.testing.assert_allclose(placed.positions, trimesh.transform_points(sphere.vertices.astype(np.float32), ball),
                               atol=1e-12)
    np.testing.assert_allclose(placed.colors[:, :3], np.clip(sphere.vertices * 127 + 128, 0, 255).astype(np.uint8) / 255)
    quad = build_mesh(scene.objects[0].mesh)
    np.testing.assert_allclose(quad.positions[0], trimesh.transform_points([[-1, 0, 1]], floor)[0], atol=1e-12)
    np.testing.assert_array_equal(quad.texcoords, [[0, 0], [1, 0], [1, 1], [0, 1]])  # v flipped: OpenGL's origin
    # The camera: at its node's world position, looking down the node's -Z, its +Y up.
    camera_world = root @ _matrix(nodes[3]["translation"], nodes[3]["rotation"])
    np.testing.assert_allclose(scene.camera.eye, camera_world[:3, 3], atol=1e-12)
    forward = np.subtract(scene.camera.target, scene.camera.eye)
    np.testing.assert_allclose(forward, -camera_world[:3, 2] / np.linalg.norm(camera_world[:3, 2]), atol=1e-12)
    assert scene.camera.fov_y_deg == pytest.approx(math.degrees(0.8)) and scene.camera.far == 100.0
    # The lights: colour × intensity, inverse square, the spot's hard cone.
    sun, lamp, spot = scene.lights
    sun_world = root @ _matrix(rotation=nodes[4]["rotation"])
    np.testing.assert_allclose(sun.vector, sun_world[:3, 2], atol=1e-12)
    assert sun.type == "directional" and sun.diffuse == sun.specular == pytest.approx((0.8, 0.72, 0.64, 1.0))
    assert lamp.vector == (2.0, 2.5, 2.0) and lamp.attenuation == (0.0, 0.0, 1.0)
    assert lamp.diffuse == pytest.approx((3.0, 3.6, 6.0, 1.0)) and lamp.ambient[:3] == (0.0, 0.0, 0.0)
    assert spot.spot_cutoff_deg == pytest.approx(math.degrees(0.5)) and spot.spot_exponent == 0.0
    np.testing.assert_allclose(spot.spot_direction, -_matrix(rotation=nodes[6]["rotation"])[:3, 2], atol=1e-12)
    assert scene.attenuation == "unclamped"  # KHR's inverse square has no min(1, ...)
    # The materials: KHR_materials_common exactly, the metal-rough core as the note says.
    assert scene.objects[1].material.diffuse == (0.6, 0.2, 0.2, 1.0) and scene.objects[1].material.shininess == 40
    floor_material, sources = scene.objects[0].material, scene.objects[0].sources
    assert floor_material.specular[:3] == (0.04, 0.04, 0.04) and floor_material.shininess == pytest.approx(30.0)
    assert isinstance(sources.diffuse, TextureMap) and sources.diffuse == sources.ambient
    assert sources.diffuse.filter == "nearest" and sources.diffuse.wrap == ("clamp", "repeat")
    notes = "\n".join(scene.notes)
    assert "materials[0]: metal-rough approximated as Blinn-Phong" in notes and "sRGB" in notes
    assert "aspectRatio: not used" in notes


def test_a_blender_like_file_passes_check(tmp_path, renderer):
    scene = load_scene(blender_like(tmp_path / "blender.glb"))
    result = check_scene(renderer, scene, SIZE)
    assert result.report.passed, result.report.format()
    assert (result.frame.ids >= 0).sum() > 200  # the scene is in view: the floor and the ball cover pixels


def _round_trip_scenes() -> list[Path]:
    return [default_scene_path(), *EXAMPLES]


@pytest.mark.parametrize("suffix", [".gltf", ".glb"])
@pytest.mark.parametrize("source", _round_trip_scenes(), ids=lambda path: path.stem)
def test_a_scene_written_as_gltf_reads_back_the_same(tmp_path, renderer, source, suffix):
    scene = load_scene(source)
    out = tmp_path / f"scene{suffix}"
    out.write_bytes(gltf_file(scene, out).content)
    back = load_scene(out)
    assert all(isinstance(o.mesh, GltfPrimitive) for o in back.objects)

    def meshless(s: Scene) -> Scene:
        return replace(s, objects=tuple(replace(o, mesh=None) for o in s.objects))  # type: ignore[arg-type]

    assert meshless(back) == meshless(scene)
    for before, after in zip(scene.objects, back.objects):
        a, b = build_mesh(before.mesh), build_mesh(after.mesh)
        np.testing.assert_array_equal(a.positions.astype(np.float32), b.positions.astype(np.float32))
        np.testing.assert_array_equal(a.indices, b.indices)
        for attribute in ("texcoords", "colors", "gloss"):  # (texcoords: v flipped twice in float32)
            before_values, after_values = getattr(a, attribute), getattr(b, attribute)
            assert (before_values is None) == (after_values is None)
            if before_values is not None:
                np.testing.assert_allclose(after_values, before_values, atol=1e-7)
    # The vertices reach the shader as they did (float32), the object's transform too; a closed
    # primitive's back faces are culled and a glTF mesh's drawn, which may change a silhouette pixel.
    original = renderer.render(scene, SIZE, "f1").color.astype(int)
    read_back = renderer.render(back, SIZE, "f1").color.astype(int)
    assert np.abs(original - read_back).max() <= 1 and (original != read_back).any(axis=-1).sum() <= 2
    assert check_scene(renderer, back, SIZE).report.passed


def test_khr_inverse_square_is_this_equations_attenuation_exactly():
    """KHR: I = colour × intensity / d². Read as diffuse = colour × intensity, c = (0, 0, 1), the
    unclamped f_att = 1 / d² gives the same at every distance; the lecture's clamp would not."""
    d = np.array([0.1, 0.5, 1.0, 3.0, 40.0])
    color, intensity = np.array([0.5, 0.6, 1.0]), 6.0
    khr = color[None] * intensity / d[:, None] ** 2
    ours = (color * intensity)[None] * attenuation((0.0, 0.0, 1.0), d, "unclamped")[:, None]
    np.testing.assert_allclose(ours, khr, rtol=1e-15)
    assert not np.allclose((color * intensity)[None] * attenuation((0.0, 0.0, 1.0), d, "clamped")[:, None], khr)


def test_a_scene_file_can_name_a_gltf_primitive_and_writes_it_back(tmp_path):
    gltf = blender_like(tmp_path / "blender.gltf")
    data = json.loads(default_scene_path().read_text())
    data["objects"][1]["mesh"] = {"gltf": gltf.name, "mesh": 1, "matrix": [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 0, 1, 0, 1]}
    (tmp_path / "scene.json").write_text(json.dumps(data))
    scene = load_scene(tmp_path / "scene.json")
    mesh = scene.objects[1].mesh
    assert mesh == GltfPrimitive(gltf.resolve(), 1, 0, (2.0, 0, 0, 0, 0, 2.0, 0, 0, 0, 0, 2.0, 0, 0, 1.0, 0, 1.0))
    assert build_mesh(mesh).positions[:, 1].min() == pytest.approx(-1.0, abs=1e-6)  # radius 1 scaled by 2, up 1
    write_scene(scene, tmp_path / "again.json")
    assert load_scene(tmp_path / "again.json") == scene
    data["objects"][1]["mesh"]["matrix"][3] = 1
    (tmp_path / "scene.json").write_text(json.dumps(data))
    with pytest.raises(PglError, match=r"objects\[1\]\.mesh\.matrix: must be affine"):
        load_scene(tmp_path / "scene.json")


def test_export_gltf_command_writes_and_says_what_other_viewers_miss(tmp_path, capsys):
    out = tmp_path / "default.glb"
    assert main(["export-gltf", "-o", str(out)]) == 0
    assert main(["export-gltf", "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert f"wrote {out} (replaced the existing file)" in captured.out
    assert "lights[1]: KHR_lights_punctual cannot say" in captured.err and "attenuation [0.3, 0.1, 0.04]" in captured.err
    assert main(["export-gltf", "-o", str(tmp_path / "x.gltf.json")]) == 2
    assert "must end in .gltf or .glb" in capsys.readouterr().err


def test_check_prints_the_import_notes(tmp_path, capsys):
    assert main(["check", str(blender_like(tmp_path / "blender.glb")), "--size", "32x24"]) == 0
    assert "pygl-lighting: note: " in capsys.readouterr().err


# ---- what cannot be read ----------------------------------------------------------------------

def _spot(d):
    d["extensions"]["KHR_lights_punctual"]["lights"][2]["spot"]["innerConeAngle"] = 0.3


BROKEN = {
    "orthographic": (lambda d: d["cameras"].__setitem__(0, {"type": "orthographic", "orthographic": {}}),
                     r"cameras\[0\]\.type: must be \"perspective\""),
    "no zfar": (lambda d: d["cameras"][0]["perspective"].pop("zfar"), r"cameras\[0\]\.perspective\.zfar: is missing"),
    "range": (lambda d: d["extensions"]["KHR_lights_punctual"]["lights"][1].__setitem__("range", 10),
              r"lights\[1\]\.range: KHR's range window"),
    "soft spot": (_spot, r"lights\[2\]\.spot: innerConeAngle 0\.3 differs"),
    "required extension": (lambda d: d.__setitem__("extensionsRequired", ["KHR_draco_mesh_compression"]),
                           r"extensionsRequired\[0\]: 'KHR_draco_mesh_compression' is required"),
    "lines": (lambda d: d["meshes"][0]["primitives"][0].__setitem__("mode", 1), r"meshes\[0\]\.primitives\[0\]\.mode"),
    "skin": (lambda d: d["nodes"][2].__setitem__("skin", 0), r"nodes\[2\]\.skin"),
    "quaternion": (lambda d: d["nodes"][0].__setitem__("rotation", [0, 0, 0, 2]), r"nodes\[0\]\.rotation: must be a unit"),
    "matrix and TRS": (lambda d: d["nodes"][2].__setitem__("scale", [1, 1, 1]), r"nodes\[2\]: has both a matrix"),
    "cycle": (lambda d: d["nodes"][1].__setitem__("children", [0]), r"nodes\[0\]: is reached twice"),
    "texCoord": (lambda d: d["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"].__setitem__("texCoord", 1),
                 r"baseColorTexture\.texCoord: only TEXCOORD_0"),
    "accessor beyond view": (lambda d: d["accessors"][0].__setitem__("count", 400), r"accessors\[0\]: 400 elements need"),
    "index beyond": (lambda d: d["accessors"][0].__setitem__("count", 3),
                     r"meshes\[0\]\.primitives\[0\]\.indices: index 3 names a vertex beyond the 3 of POSITION"),
    "version": (lambda d: d["asset"].__setitem__("version", "1.0"), r"asset\.version: must be \"2\.0\""),
    "light index": (lambda d: d["nodes"][5]["extensions"]["KHR_lights_punctual"].__setitem__("light", 7),
                    r"nodes\[5\]\.extensions\.KHR_lights_punctual\.light: must be an index"),
    "shininess": (lambda d: d["materials"][1]["extensions"]["KHR_materials_common"]["values"].__setitem__(
        "shininess", 1e5), r"materials\[1\] \(read as objects\[1\]\.material\.shininess\): must be in \[0, 10000\]"),
    "no scene": (lambda d: d.pop("scenes"), r"scenes: the file has no scene"),
}


@pytest.mark.parametrize("case", BROKEN, ids=str)
def test_a_broken_file_is_refused_naming_the_file_and_the_json_path(tmp_path, case):
    break_it, message = BROKEN[case]
    document, buffer = blender_like_document(embed_image=False)
    break_it(document)
    path = write_gltf(tmp_path / "broken.gltf", document, buffer)
    with pytest.raises(PglError, match=rf"^{path}: .*{message}"):
        load_scene(path)


def test_bytes_that_are_not_a_gltf_are_refused_in_one_line(tmp_path, capsys):
    good = blender_like(tmp_path / "good.glb").read_bytes()
    cases = {"truncated.glb": good[:len(good) // 2], "header.glb": good[:10], "json.gltf": b"{\"asset\": ",
             "text.glb": b"glTF" + b"\x02\0\0\0" + b"\0" * 12, "missing_buffer.gltf": json.dumps(
                 {"asset": {"version": "2.0"}, "buffers": [{"byteLength": 4, "uri": "nowhere.bin"}]}).encode()}
    for name, data in cases.items():
        (tmp_path / name).write_bytes(data)
        assert main(["render", str(tmp_path / name), "-o", str(tmp_path / "x.png")]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"pygl-lighting: error: {tmp_path / name}: ") and err.count("\n") == 1, err


def _paths(value, path=()):
    """Every place in a JSON value: (path of keys and indices, the value there)."""
    yield path, value
    items = value.items() if isinstance(value, dict) else enumerate(value) if isinstance(value, list) else ()
    for key, item in items:
        yield from _paths(item, (*path, key))


@pytest.mark.parametrize("suffix", [".gltf", ".glb"])
def test_fuzzed_documents_give_a_scene_or_one_error_never_a_traceback(tmp_path, suffix):
    """Every value of the Blender-like document (but the buffer's bytes) replaced by one of a few
    wrong values in turn, and left out: the reader gives a scene or a PglError, never another exception."""
    document, buffer = blender_like_document(embed_image=suffix == ".glb")
    places = [path for path, _ in _paths(document) if path]
    wrong = [None, -1, 2**40, "x", [], {}, 0.5, True, -0.0, 1e308]
    outcomes = {"scene": 0, "refused": 0}
    for i, (path, removed) in enumerate((path, removed) for path in places for removed in (False, True)):
        fuzzed = copy.deepcopy(document)
        target = fuzzed
        for key in path[:-1]:
            target = target[key]
        if removed:
            del target[path[-1]]
        else:
            target[path[-1]] = wrong[i // 2 % len(wrong)]
        gltf = write_gltf(tmp_path / f"fuzz{i}{suffix}", fuzzed, buffer)
        try:
            load_scene(gltf)
            outcomes["scene"] += 1
        except PglError as exc:
            assert str(exc).startswith(f"{gltf}: ") and "\n" not in str(exc)
            outcomes["refused"] += 1
    assert outcomes["refused"] > 200 and outcomes["scene"] > 50, outcomes


def test_a_mirroring_node_reverses_the_winding_so_front_faces_stay_outside(tmp_path):
    document, buffer = blender_like_document(embed_image=False)
    document["nodes"][2]["matrix"][0] = -0.8  # the ball mirrored in x: its determinant is negative
    mesh = build_mesh(load_scene(write_gltf(tmp_path / "mirrored.gltf", document, buffer)).objects[1].mesh)
    corners = mesh.positions[mesh.indices]
    by_winding = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    assert (np.einsum("ij,ij->i", by_winding, mesh.normals[mesh.indices].sum(axis=1)) > 0).all()


def test_vertex_colours_multiply_a_metal_rough_base_colour(tmp_path):
    document, buffer = blender_like_document(embed_image=False)
    document["materials"][1] = {"pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1.0], "metallicFactor": 0}}
    ball = load_scene(write_gltf(tmp_path / "coloured.gltf", document, buffer)).objects[1]
    assert ball.sources.diffuse == ball.sources.ambient == "vertex"
    assert ball.material.diffuse == (0.5, 0.5, 0.5, 1.0) and ball.material.ambient == (0.5, 0.5, 0.5, 1.0)


def test_a_scene_files_gltf_mesh_is_checked_where_it_is_named(tmp_path):
    gltf = blender_like(tmp_path / "blender.gltf")
    data = json.loads(default_scene_path().read_text())
    for mesh, message in (({"gltf": gltf.name, "mesh": 1, "primitive": 3}, r"meshes\[1\]\.primitives: has no primitive 3"),
                          ({"gltf": gltf.name, "mesh": 5}, r"mesh: must be an index into meshes"),
                          ({"gltf": gltf.name, "file": "x.ply", "mesh": 0}, "exactly one of"),
                          ({"gltf": gltf.name, "mesh": -1}, r"\.mesh: must be an integer >= 0")):
        data["objects"][0]["mesh"] = mesh
        (tmp_path / "scene.json").write_text(json.dumps(data))
        with pytest.raises(PglError, match=rf"scene\.json: objects\[0\]\.mesh.*{message}"):
            load_scene(tmp_path / "scene.json")


@pytest.mark.parametrize(("technique", "specular_model", "diffuse", "specular"), [
    ("BLINN", "blinn-phong", (0.6, 0.2, 0.2, 0.25), (0.5, 0.5, 0.5, 1.0)),
    ("PHONG", "phong", (0.6, 0.2, 0.2, 0.25), (0.5, 0.5, 0.5, 1.0)),
    ("LAMBERT", "blinn-phong", (0.6, 0.2, 0.2, 0.25), (0.0, 0.0, 0.0, 1.0)),
    ("CONSTANT", "blinn-phong", (0.0, 0.0, 0.0, 0.25), (0.0, 0.0, 0.0, 1.0)),
])
def test_khr_materials_common_techniques_are_this_equations_terms(tmp_path, technique, specular_model, diffuse,
                                                                   specular):
    document, buffer = blender_like_document(embed_image=False)
    common = document["materials"][1]["extensions"]["KHR_materials_common"]
    common["technique"] = technique
    common["values"]["transparency"] = 0.25  # times the diffuse alpha, the result's alpha
    ball = load_scene(write_gltf(tmp_path / "common.gltf", document, buffer)).objects[1]
    assert ball.specular_model == specular_model
    assert ball.material.diffuse == diffuse and ball.material.specular == specular
    assert ball.material.ambient == (0.1, 0.1, 0.1, 1.0)
