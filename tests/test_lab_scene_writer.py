"""pygl_lighting.scene_writer: what it writes is exactly what load_scene reads back, written
atomically, never over a file unless asked, and never for a scene the format cannot hold."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from pygl_lighting.errors import SceneError
from pygl_lighting.model import Light
from pygl_lighting.scene_file import load_scene
from pygl_lighting.scene_writer import write_scene

from . import assets

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.json"))


def _everything_scene(folder: Path) -> Path:
    """A scene file with what the examples may lack: a mesh and maps in a subfolder, every kind of
    source, a border wrap, a back material, spot and point lights, an object's own specular model
    and shading."""
    for sub in ("meshes", "maps"):
        (folder / sub).mkdir(parents=True)
    assets.coloured_sphere_ply(folder / "meshes" / "ball.ply")
    assets.noise_image(folder / "maps" / "noise.png", 5, 4)
    data = {
        "format": "pygl_lighting/scene", "version": 1, "profile": "gl21", "two_sided": True,
        "local_viewer": True, "separate_specular": True, "shading": "fragment",
        "lights": [
            {"type": "positional", "position": [1, 2, 3], "attenuation": [1, 0.1, 0.01], "spot_direction": [-1, -2, -3],
             "spot_cutoff_deg": 20, "spot_exponent": 128, "diffuse": [1, 0.5, 0.25]},
            {"type": "positional", "position": [-2, 1, 0], "ambient": [0.1, 0.1, 0.1]},
            {"type": "directional", "to_light": [0, 1, 1e-3]},
        ],
        "objects": [
            {"name": "ball", "mesh": {"file": "meshes/ball.ply"}, "specular_model": "phong",
             "transform": {"translate": [0.1, 0.2, 0.3], "rotate_deg": [10, 20, 30], "scale": [1, 2, 0.5]},
             "material": {"emission": {"source": "vertex", "factor": [0.1, 0, 0]},
                          "diffuse": {"source": "texture", "map": "maps/noise.png", "filter": "nearest",
                                      "wrap": ["border", "mirror"], "border_color": [1, 0.5, 0, 0.5]},
                          "specular": [0.9, 0.9, 0.9], "shininess": {"source": "vertex", "factor": 90}},
             "back_material": {"ambient": [0, 0.3, 0], "diffuse": [0.2, 0.2, 0.9, 0.5], "shininess": 3},
             "texture": {"map": "maps/noise.png", "wrap": "clamp"}},
            {"name": "floor", "mesh": {"primitive": "plane", "size": 4, "divisions": 3}, "shading": "vertex"},
        ],
    }
    path = folder / "everything.json"
    path.write_text(json.dumps(data))
    return path


@pytest.mark.parametrize("source", [None, *EXAMPLES, "everything"],
                         ids=["default scene", *(p.stem for p in EXAMPLES), "everything"])
def test_a_written_scene_reads_back_equal(tmp_path, source):
    scene = load_scene(_everything_scene(tmp_path / "in") if source == "everything" else source)
    out = tmp_path / "out" / "deeper"
    out.mkdir(parents=True)
    written = write_scene(scene, out / "scene.json")
    assert load_scene(written) == scene
    data = json.loads(written.read_text())
    for obj in data["objects"]:  # file names are relative to the written file
        assert not Path(obj["mesh"].get("file", "x")).is_absolute()
        for term in obj["material"].values():
            assert not (isinstance(term, dict) and Path(term.get("map", "x")).is_absolute())


def test_the_format_is_explicit_about_every_field(tmp_path):
    """A gl21 scene's lights 1-7 default to black: written out, they say their colours."""
    scene = load_scene(ROOT / "examples" / "gl21_spotlights.json")
    data = json.loads(write_scene(scene, tmp_path / "s.json").read_text())
    assert all({"ambient", "diffuse", "specular"} <= set(light) for light in data["lights"])
    assert data["profile"] == "gl21" and data["attenuation"] == "unclamped"


def test_an_existing_file_is_kept_unless_overwrite_is_asked_for(tmp_path):
    scene = load_scene()
    path = tmp_path / "scene.json"
    path.write_text("mine")
    with pytest.raises(FileExistsError, match="already exists"):
        write_scene(scene, path)
    assert path.read_text() == "mine"
    write_scene(scene, path, overwrite=True)
    assert load_scene(path) == scene
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scene.json"]  # no temporary file left


@pytest.mark.parametrize(("change", "where"), [
    (lambda s: replace(s, lights=(replace(s.lights[0], attenuation=(2.0, 0.0, 0.0)),) + s.lights[1:]),
     "lights[0].attenuation"),  # a directional light's attenuation: the format has no field for it
    (lambda s: replace(s, objects=(replace(s.objects[0], material=replace(s.objects[0].material,
                                                                          diffuse=(1.5, 0.0, 0.0, 1.0))),)),
     "objects[0].material.diffuse"),
    (lambda s: replace(s, profile="gl21"), "attenuation"),  # gl21 takes only the unclamped form
])
def test_a_scene_the_format_cannot_hold_is_refused_and_nothing_written(tmp_path, change, where):
    scene = change(load_scene())
    with pytest.raises(SceneError) as info:
        write_scene(scene, tmp_path / "scene.json")
    assert info.value.where == where
    assert list(tmp_path.iterdir()) == []


def test_a_light_written_from_code_reads_back(tmp_path):
    scene = replace(load_scene(), lights=(Light("positional", (0.0, 3.0, 0.0), spot_direction=(0.0, -1.0, 0.0),
                                                 spot_cutoff_deg=30.0, spot_exponent=2.5),))
    assert load_scene(write_scene(scene, tmp_path / "s.json")) == scene
