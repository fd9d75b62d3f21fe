"""Material sources, maps and the texture environment in scene files: each form, each rule."""

from __future__ import annotations

import json

import numpy as np
import pytest

from pygl_lighting.model import Material, MaterialSources, TextureMap
from pygl_lighting.scene_file import DEFAULT_GLOSS_SHININESS, load_scene, parse_scene

from . import assets
from .test_scene_file import SOURCE, assert_error, base, scene_error


@pytest.fixture
def folder(tmp_path):
    assets.noise_image(tmp_path / "noise.png", 4, 3)
    assets.coloured_sphere_ply(tmp_path / "ball.ply", rings=4, segments=8)
    (tmp_path / "plain.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    return tmp_path


def _with(material=None, texture=None, back=None, mesh=None) -> dict:
    data = base()
    obj = data["objects"][0]
    if material is not None:
        obj["material"] = material
    if texture is not None:
        obj["texture"] = texture
    if back is not None:
        obj["back_material"] = back
    if mesh is not None:
        obj["mesh"] = mesh
    return data


def test_every_form_of_a_term(folder):
    data = _with(material={
        "emission": [0.1, 0.0, 0.0],
        "ambient": {"source": "vertex"},
        "diffuse": {"source": "texture", "map": "noise.png", "factor": [0.5, 1, 1, 0.8], "filter": "nearest",
                    "wrap": ["mirror", "clamp"]},
        "specular": {"source": "vertex", "factor": [0.3, 0.3, 0.3]},
        "shininess": {"source": "texture", "map": "noise.png"},
    }, texture={"map": "noise.png", "wrap": ["border", "clamp"], "border_color": [0.5, 0.5, 1]},
        mesh={"file": "ball.ply"})
    data["separate_specular"] = True
    scene = parse_scene(data, folder, SOURCE)
    obj = scene.objects[0]
    noise = (folder / "noise.png").resolve()
    assert DEFAULT_GLOSS_SHININESS == 128.0  # the default factor docs/scene-format.md documents
    assert obj.material == Material(emission=(0.1, 0.0, 0.0, 1.0), ambient=(1.0, 1.0, 1.0, 1.0),
                                    diffuse=(0.5, 1.0, 1.0, 0.8), specular=(0.3, 0.3, 0.3, 1.0),
                                    shininess=DEFAULT_GLOSS_SHININESS)
    assert obj.sources == MaterialSources("object", "vertex", TextureMap(noise, "nearest", ("mirror", "clamp")),
                                          "vertex", TextureMap(noise))
    assert obj.texture == TextureMap(noise, "bilinear", ("border", "clamp"), (0.5, 0.5, 1.0, 1.0))
    assert scene.separate_specular


def test_back_material_takes_the_front_sources_and_white_factors(folder):
    data = _with(material={"diffuse": {"source": "texture", "map": "noise.png"}},
                 back={"specular": [0.5, 0.5, 0.5]})
    data["two_sided"] = True
    obj = parse_scene(data, folder, SOURCE).objects[0]
    assert obj.back_material.diffuse == (1.0, 1.0, 1.0, 1.0)  # the map alone, as on the front
    assert obj.back_material.ambient == Material().ambient  # a term from the object keeps GL's default


BAD = {
    "unknown source": ({"diffuse": {"source": "texel"}}, None, "objects[0].material.diffuse.source",
                       "must be one of 'vertex', 'texture', not 'texel'"),
    "source missing": ({"diffuse": {"factor": [1, 1, 1]}}, None, "objects[0].material.diffuse.source",
                       "required field is missing"),
    "map missing": ({"diffuse": {"source": "texture"}}, None, "objects[0].material.diffuse.map",
                    "required field is missing"),
    "map on a vertex source": ({"diffuse": {"source": "vertex", "map": "noise.png"}}, "ball.ply",
                               "objects[0].material.diffuse.map", "unknown field (expected one of: source, factor)"),
    "bad filter": ({"diffuse": {"source": "texture", "map": "noise.png", "filter": "trilinear"}}, None,
                   "objects[0].material.diffuse.filter", "must be one of 'bilinear', 'nearest', not 'trilinear'"),
    "bad wrap": ({"diffuse": {"source": "texture", "map": "noise.png", "wrap": ["repeat", "edge"]}}, None,
                 "objects[0].material.diffuse.wrap[1]",
                 "must be one of 'repeat', 'clamp', 'mirror', 'border', not 'edge'"),
    "border colour without a border": ({"diffuse": {"source": "texture", "map": "noise.png",
                                                    "border_color": [1, 0, 0]}}, None,
                                       "objects[0].material.diffuse.border_color",
                                       "is only used with the wrap mode 'border'"),
    "border colour over 1": ({"diffuse": {"source": "texture", "map": "noise.png", "wrap": "border",
                                          "border_color": [2, 0, 0]}}, None,
                             "objects[0].material.diffuse.border_color", "colour channels must be in [0, 1]"),
    "wrap of 3": ({"diffuse": {"source": "texture", "map": "noise.png", "wrap": ["repeat"] * 3}}, None,
                  "objects[0].material.diffuse.wrap", "must be a wrap mode or an array of 2 (along u, along v)"),
    "diffuse factor over 1": ({"diffuse": {"source": "vertex", "factor": [2, 1, 1]}}, "ball.ply",
                              "objects[0].material.diffuse.factor", "colour channels must be in [0, 1]"),
    "shininess factor over the range": ({"shininess": {"source": "vertex", "factor": 20000}}, "ball.ply",
                                        "objects[0].material.shininess.factor", "must be in [0, 10000]"),
}


@pytest.mark.parametrize("name", BAD)
def test_bad_term(folder, name):
    material, mesh, where, rule = BAD[name]
    data = _with(material=material, mesh={"file": mesh} if mesh else None)
    assert_error(scene_error(data, folder), where, rule)


@pytest.mark.parametrize("mesh, attribute, what", [
    ({"primitive": "sphere"}, {"diffuse": {"source": "vertex"}}, "vertex colours"),
    ({"primitive": "sphere"}, {"shininess": {"source": "vertex"}}, "gloss"),
    ({"file": "plain.obj"}, {"diffuse": {"source": "texture", "map": "noise.png"}}, "texture coordinates"),
])
def test_a_source_the_mesh_cannot_feed_is_named(folder, mesh, attribute, what):
    term = next(iter(attribute))
    err = scene_error(_with(material=attribute, mesh=mesh), folder)
    assert err.where == f"objects[0].material.{term}"
    assert what in err.rule and ("plain.obj" in err.rule or "sphere primitive" in err.rule), err.rule


def test_an_object_texture_needs_texture_coordinates(folder):
    err = scene_error(_with(texture={"map": "noise.png"}, mesh={"file": "plain.obj"}), folder)
    assert err.where == "objects[0].texture" and "texture coordinates" in err.rule


def test_back_material_cannot_have_its_own_source(folder):
    data = _with(back={"diffuse": {"source": "vertex"}})
    assert_error(scene_error(data, folder), "objects[0].back_material.diffuse",
                 "must be a colour: a term's source (vertex or texture) is set in 'material' and shared by both sides")


@pytest.mark.parametrize("content, reason", [
    (None, "texture file not found"),
    (b"not an image", "cannot"),
    ("I;16", "mode 'I;16' is not supported"),
])
def test_bad_map_files_are_reported_with_their_field(folder, content, reason):
    path = folder / "bad.png"
    if isinstance(content, bytes):
        path.write_bytes(content)
    elif content is not None:
        from PIL import Image

        Image.fromarray((np.arange(12).reshape(3, 4) * 1000).astype(np.uint16)).save(path)
    data = _with(texture={"map": "bad.png"})
    err = scene_error(data, folder)
    assert err.where == "objects[0].texture.map"
    assert str(path) in err.rule and reason in err.rule, err.rule


def test_a_map_is_found_relative_to_the_scene_file(folder, tmp_path_factory):
    elsewhere = tmp_path_factory.mktemp("cwd")
    scene_path = folder / "scene.json"
    scene_path.write_text(json.dumps(_with(texture={"map": "noise.png"})))
    import os

    cwd = os.getcwd()
    os.chdir(elsewhere)
    try:
        assert load_scene(scene_path).objects[0].texture.path == (folder / "noise.png").resolve()
    finally:
        os.chdir(cwd)
