"""The WebGL2 page's edits (pygl_lighting.web_edits) and the server's answers to them: the edited
scene's plan, the lab's clamps, one-line errors naming the edit's path, the file's stamp."""

from __future__ import annotations

import json
import os
import urllib.error
import urllib.parse
import urllib.request
from dataclasses import replace

import pytest

from pygl_lighting.errors import SceneError
from pygl_lighting.export import web_scene
from pygl_lighting.scene_file import default_scene_path, load_scene
from pygl_lighting.web_edits import apply_edits, editable, page_scene
from pygl_lighting.web_server import SCENE_SIZE, serve_in_thread, url_of

SCENE = load_scene(default_scene_path())


def test_edits_change_the_lights_and_materials_within_the_formats_rules():
    edited = apply_edits(SCENE, {"lights": {"1": {"diffuse": [1, 0.5, 0, 1], "vector": [1, 2, 3]}},
                                 "objects": {"0": {"diffuse": [2, 0.5, 0.5, 1], "shininess": 40}}})
    assert edited.lights[1] == replace(SCENE.lights[1], diffuse=(1.0, 0.5, 0.0, 1.0), vector=(1.0, 2.0, 3.0))
    floor = SCENE.objects[0]
    assert edited.objects[0] == replace(floor, material=replace(floor.material, diffuse=(1.0, 0.5, 0.5, 1.0),
                                                                shininess=40.0))  # a diffuse colour is <= 1
    assert editable(edited)["lights"][1]["diffuse"] == [1.0, 0.5, 0.0, 1.0]
    assert editable(edited)["objects"][0]["shininess"] == 40.0


def test_a_term_edited_to_zero_leaves_the_variant():
    """Why the server plans the edited scene: a specular colour edited to black drops the term."""
    black = {"objects": {"1": {"specular": [0, 0, 0, 1]}}}
    before, after = (page_scene(SCENE, SCENE_SIZE, text)["objects"][1]["defines"] for text in ("", json.dumps(black)))
    assert before != after
    assert page_scene(SCENE, SCENE_SIZE, "")["objects"] == web_scene(SCENE, SCENE_SIZE)["objects"]


@pytest.mark.parametrize(("edits", "message"), [
    ("[]", 'edits: expected an object with "lights" and "objects"'),
    ('{"lights": {"2": {}}}', "edits.lights.2: no such index (the scene has 2)"),
    ('{"lights": {"0": {"position": [0, 0, 1]}}}', "edits.lights.0: expected an object of vector, ambient, diffuse"),
    ('{"objects": {"1": {"diffuse": [1, 0.5]}}}', "edits.objects.1.diffuse: expected 4 numbers"),
    ('{"objects": {"1": {"shininess": "high"}}}', "edits.objects.1.shininess: expected a number"),
    ("{not json", "edits: invalid JSON"),
])
def test_a_bad_edit_is_a_one_line_error_naming_its_path(edits, message):
    with pytest.raises(SceneError) as error:
        page_scene(SCENE, SCENE_SIZE, edits)
    assert str(error.value).startswith(message)


def test_the_server_sends_the_edited_scene_and_the_files_stamp(tmp_path):
    scene_file = tmp_path / "mine.json"
    scene_file.write_text(default_scene_path().read_text())
    server, _ = serve_in_thread(scene_file)
    try:
        def get(route: str) -> bytes:
            return urllib.request.urlopen(url_of(server) + route, timeout=30).read()

        edits = {"objects": {"1": {"shininess": 12}}}
        query = urllib.parse.urlencode({"name": "mine", "edits": json.dumps(edits)})
        assert json.loads(get(f"scene.json?{query}"))["editable"]["objects"][1]["shininess"] == 12.0
        with pytest.raises(urllib.error.HTTPError) as error:
            get("scene.json?" + urllib.parse.urlencode({"name": "mine", "edits": "[]"}))
        assert error.value.code == 422
        stamp = json.loads(get("scene-stamp.json?name=mine"))["stamp"]
        replacement = tmp_path / "new.json"
        replacement.write_text(scene_file.read_text() + "\n")
        os.replace(replacement, scene_file)
        assert json.loads(get("scene-stamp.json?name=mine"))["stamp"] != stamp
    finally:
        server.shutdown()
        server.server_close()
