"""Every validation rule of pygl_lighting/scene_file.py: one broken field per test.

Each failing case asserts the SceneError's field path (``where``), its rule text, and the whole
message ``<source>: <where>: <rule>``. The base scene below is valid and small; every case
deep-copies it and breaks exactly one thing.
"""

from __future__ import annotations

import copy
import json
import os
from dataclasses import replace
from pathlib import Path

import pytest

from pygl_lighting import scene_file
from pygl_lighting.errors import SceneError
from pygl_lighting.model import FileMesh, Light, Material, PrimitiveMesh, shading_of
from pygl_lighting.scene_file import default_scene_path, load_scene, parse_scene
from pygl_lighting.scene_size import MAX_OBJECTS
from pygl_lighting.variant import variant_for

SOURCE = "<test>"

BASE: dict = {
    "format": "pygl_lighting/scene",
    "version": 1,
    "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_deg": 45, "near": 0.1, "far": 100},
    "global_ambient": [0.1, 0.1, 0.1],
    "specular_model": "phong",
    "attenuation": "unclamped",
    "background": [0.0, 0.0, 0.0, 1.0],
    "lights": [
        {"type": "directional", "to_light": [0, 1, 1], "ambient": [0, 0, 0], "diffuse": [1, 1, 1],
         "specular": [1, 1, 1]},
        {"type": "positional", "position": [1, 2, 3], "attenuation": [1, 0.1, 0.01]},
    ],
    "objects": [
        {"name": "ball", "mesh": {"primitive": "sphere", "radius": 1, "segments": 16, "rings": 8},
         "transform": {"translate": [0, 0, 0], "rotate_deg": [0, 0, 0], "scale": [1, 1, 1]},
         "material": {"emission": [0, 0, 0], "ambient": [0.2, 0.2, 0.2], "diffuse": [0.8, 0.8, 0.8],
                      "specular": [0.5, 0.5, 0.5], "shininess": 32}},
        {"name": "box", "mesh": {"primitive": "cube", "size": 1}},
    ],
}

ROOT_FIELDS = ("format, version, profile, camera, global_ambient, specular_model, attenuation, shading, "
               "local_viewer, two_sided, separate_specular, background, budget, lights, objects")
CAMERA_FIELDS = "eye, target, up, fov_y_deg, near, far"
DIRECTIONAL_FIELDS = "type, to_light, ambient, diffuse, specular"
POSITIONAL_FIELDS = ("type, position, attenuation, spot_direction, spot_cutoff_deg, spot_exponent, ambient, "
                     "diffuse, specular")
OBJECT_FIELDS = "name, mesh, transform, material, back_material, texture, specular_model, shading"
TRANSFORM_FIELDS = "translate, rotate_deg, scale"
MATERIAL_FIELDS = "emission, ambient, diffuse, specular, shininess"

FINITE = "must be finite (NaN and Infinity are not allowed)"
ATTENUATION_RULE = "coefficients must be finite and >= 0, not all zero"
SCALE_RULE = "scale must be non-zero on every axis (a zero scale leaves normals undefined)"
PRIMITIVES = "'sphere', 'torus', 'plane', 'cube'"


def base() -> dict:
    return copy.deepcopy(BASE)


def _parent(data: dict, path: tuple) -> tuple:
    for key in path[:-1]:
        data = data[key]
    return data, path[-1]


def put(*path_and_value):
    """A mutation that sets data[path...] = value."""
    *path, value = path_and_value

    def mutate(data: dict) -> None:
        parent, key = _parent(data, tuple(path))
        parent[key] = value

    return mutate


def drop(*path):
    """A mutation that deletes data[path...]."""

    def mutate(data: dict) -> None:
        parent, key = _parent(data, path)
        del parent[key]

    return mutate


def broken(mutate) -> dict:
    data = base()
    mutate(data)
    return data


def scene_error(data, base_dir: Path = Path("."), source: str = SOURCE) -> SceneError:
    with pytest.raises(SceneError) as info:
        parse_scene(data, base_dir, source)
    return info.value


def assert_error(err: SceneError, where: str, rule: str, source: str = SOURCE) -> None:
    assert err.where == where
    assert err.rule == rule
    assert where in str(err) and rule in str(err)
    location = f"{where}: " if where else ""
    assert str(err) == f"{source}: {location}{rule}"


def write_scene(path: Path, data: dict, raw: dict[str, str] | None = None) -> Path:
    """Write ``data`` as JSON; each ``"@KEY@"`` string value is replaced by the raw JSON text raw[KEY]."""
    text = json.dumps(data, indent=2)
    for key, replacement in (raw or {}).items():
        assert f'"@{key}@"' in text
        text = text.replace(f'"@{key}@"', replacement)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


# --------------------------------------------------------------------------------------------
# The base scene is valid (otherwise every failing case below would prove nothing).


def test_base_scene_is_valid_and_read_field_by_field():
    scene = parse_scene(base(), Path("."), SOURCE)
    assert scene.source == SOURCE
    assert scene.camera.eye == (0.0, 0.0, 5.0) and scene.camera.fov_y_deg == 45.0
    assert scene.camera.near == 0.1 and scene.camera.far == 100.0
    assert scene.specular_model == "phong" and scene.attenuation == "unclamped"
    assert scene.global_ambient == (0.1, 0.1, 0.1, 1.0)
    assert [light.type for light in scene.lights] == ["directional", "positional"]
    assert scene.lights[0].vector == (0.0, 1.0, 1.0)
    assert scene.lights[1].vector == (1.0, 2.0, 3.0)
    assert scene.lights[1].attenuation == (1.0, 0.1, 0.01)
    assert [o.name for o in scene.objects] == ["ball", "box"]
    assert scene.objects[0].mesh == PrimitiveMesh("sphere", (("radius", 1.0), ("rings", 8.0), ("segments", 16.0)))
    assert scene.objects[1].mesh == PrimitiveMesh("cube", (("size", 1.0),))
    assert scene.objects[0].material.shininess == 32.0
    assert scene.objects[0].material.specular == (0.5, 0.5, 0.5, 1.0)


# --------------------------------------------------------------------------------------------
# One case per rule: (mutation of the base scene, field path, rule text).

CASES = [
    # format
    pytest.param(put("format", "pygl_lighting/scenes"), "format",
                 "must be 'pygl_lighting/scene', not 'pygl_lighting/scenes'", id="format-wrong"),
    pytest.param(drop("format"), "format", "required field is missing", id="format-missing"),
    pytest.param(put("format", 1), "format", "must be 'pygl_lighting/scene', not 1", id="format-number"),
    # version
    pytest.param(put("version", 2), "version", "unsupported version 2: this build reads version 1",
                 id="version-2"),
    pytest.param(put("version", True), "version", "unsupported version True: this build reads version 1",
                 id="version-true"),
    pytest.param(put("version", "1"), "version", "unsupported version '1': this build reads version 1",
                 id="version-string"),
    pytest.param(put("version", 0), "version", "unsupported version 0: this build reads version 1",
                 id="version-0"),
    pytest.param(drop("version"), "version", "required field is missing", id="version-missing"),
    # unknown fields, one per level
    pytest.param(put("colour", 1), "colour", f"unknown field (expected one of: {ROOT_FIELDS})",
                 id="unknown-root"),
    pytest.param(put("camera", "zoom", 2), "camera.zoom", f"unknown field (expected one of: {CAMERA_FIELDS})",
                 id="unknown-camera"),
    pytest.param(put("lights", 0, "spot_cutoff", 30), "lights[0].spot_cutoff",
                 f"unknown field (expected one of: {DIRECTIONAL_FIELDS})", id="unknown-light-directional"),
    pytest.param(put("lights", 1, "spot_cutoff", 30), "lights[1].spot_cutoff",
                 f"unknown field (expected one of: {POSITIONAL_FIELDS})", id="unknown-light-positional"),
    pytest.param(put("lights", 0, "position", [0, 0, 1]), "lights[0].position",
                 f"unknown field (expected one of: {DIRECTIONAL_FIELDS})", id="unknown-light-directional-position"),
    pytest.param(put("lights", 1, "to_light", [0, 0, 1]), "lights[1].to_light",
                 f"unknown field (expected one of: {POSITIONAL_FIELDS})", id="unknown-light-positional-to_light"),
    pytest.param(put("objects", 1, "colour", [1, 0, 0]), "objects[1].colour",
                 f"unknown field (expected one of: {OBJECT_FIELDS})", id="unknown-object"),
    pytest.param(put("objects", 0, "mesh", "size", 2), "objects[0].mesh.size",
                 "unknown field (expected one of: primitive, radius, segments, rings)", id="unknown-mesh-sphere"),
    pytest.param(put("objects", 1, "mesh", "radius", 2), "objects[1].mesh.radius",
                 "unknown field (expected one of: primitive, size)", id="unknown-mesh-cube"),
    pytest.param(put("objects", 0, "transform", "shear", [0, 0, 0]), "objects[0].transform.shear",
                 f"unknown field (expected one of: {TRANSFORM_FIELDS})", id="unknown-transform"),
    pytest.param(put("objects", 0, "material", "colour", [1, 1, 1]), "objects[0].material.colour",
                 f"unknown field (expected one of: {MATERIAL_FIELDS})", id="unknown-material"),
    # wrong types
    pytest.param(put("camera", [0, 0, 5]), "camera", "must be an object, not an array", id="type-camera-array"),
    pytest.param(put("camera", "fov_y_deg", "45"), "camera.fov_y_deg", "must be a number, not a string",
                 id="type-number-string"),
    pytest.param(put("camera", "near", True), "camera.near", "must be a number, not a boolean",
                 id="type-number-boolean"),
    pytest.param(put("camera", "far", None), "camera.far", "must be a number, not null", id="type-number-null"),
    pytest.param(put("camera", "eye", 5), "camera.eye", "must be an array of 3 numbers", id="type-vec3-number"),
    pytest.param(put("camera", "eye", [0, "0", 5]), "camera.eye[1]", "must be a number, not a string",
                 id="type-vec3-element"),
    pytest.param(put("global_ambient", {"r": 1}), "global_ambient", "must be an array of 3 or 4 numbers",
                 id="type-colour-object"),
    pytest.param(put("global_ambient", [0.1, [0.1], 0.1]), "global_ambient[1]", "must be a number, not an array",
                 id="type-colour-element"),
    pytest.param(put("specular_model", "gouraud"), "specular_model",
                 "must be one of 'blinn-phong', 'phong', not 'gouraud'", id="type-specular-model"),
    pytest.param(put("objects", 0, "specular_model", "gouraud"), "objects[0].specular_model",
                 "must be one of 'blinn-phong', 'phong', not 'gouraud'", id="type-object-specular-model"),
    pytest.param(put("attenuation", "linear"), "attenuation",
                 "must be one of 'clamped', 'unclamped', not 'linear'", id="type-attenuation-form"),
    pytest.param(put("lights", {"type": "directional"}), "lights", "must be an array, not an object",
                 id="type-lights-object"),
    pytest.param(put("lights", 1, "sun"), "lights[1]", "must be an object, not a string", id="type-light-string"),
    pytest.param(put("lights", 0, "type", "spot"), "lights[0].type",
                 "must be one of 'directional', 'positional', not 'spot'", id="type-light-type"),
    pytest.param(drop("lights", 0, "type"), "lights[0].type", "required field is missing", id="light-type-missing"),
    pytest.param(drop("lights", 0, "to_light"), "lights[0].to_light", "required field is missing",
                 id="light-to_light-missing"),
    pytest.param(drop("lights", 1, "position"), "lights[1].position", "required field is missing",
                 id="light-position-missing"),
    pytest.param(drop("objects"), "objects", "required field is missing", id="objects-missing"),
    pytest.param(put("objects", {"name": "ball"}), "objects", "must be a non-empty array of objects",
                 id="type-objects-object"),
    pytest.param(put("objects", 1, 7), "objects[1]", "must be an object, not a number", id="type-object-number"),
    pytest.param(put("objects", 0, "name", 7), "objects[0].name", "must be a non-empty string",
                 id="type-name-number"),
    pytest.param(put("objects", 0, "name", ""), "objects[0].name", "must be a non-empty string", id="name-empty"),
    pytest.param(drop("objects", 1, "mesh"), "objects[1].mesh", "required field is missing", id="mesh-missing"),
    pytest.param(put("objects", 0, "mesh", "sphere"), "objects[0].mesh", "must be an object, not a string",
                 id="type-mesh-string"),
    pytest.param(put("objects", 0, "mesh", {"file": 3}), "objects[0].mesh.file", "must be a non-empty string",
                 id="type-mesh-file-number"),
    pytest.param(put("objects", 0, "mesh", {"file": ""}), "objects[0].mesh.file", "must be a non-empty string",
                 id="mesh-file-empty"),
    pytest.param(put("objects", 0, "mesh", "radius", "1"), "objects[0].mesh.radius", "must be a number, not a string",
                 id="type-mesh-param-string"),
    pytest.param(put("objects", 0, "transform", [0, 0, 0]), "objects[0].transform",
                 "must be an object, not an array", id="type-transform-array"),
    pytest.param(put("objects", 0, "transform", "scale", "2"), "objects[0].transform.scale",
                 "must be a number, not a string", id="type-scale-string"),
    pytest.param(put("objects", 0, "material", None), "objects[0].material", "must be an object, not null",
                 id="type-material-null"),
    pytest.param(put("objects", 0, "material", "shininess", "32"), "objects[0].material.shininess",
                 "must be a number, not a string", id="type-shininess-string"),
    # arrays of the wrong length
    pytest.param(put("camera", "eye", [0, 5]), "camera.eye", "must be an array of 3 numbers", id="length-eye-2"),
    pytest.param(put("camera", "target", [0, 0, 0, 1]), "camera.target", "must be an array of 3 numbers",
                 id="length-target-4"),
    pytest.param(put("camera", "up", []), "camera.up", "must be an array of 3 numbers", id="length-up-0"),
    pytest.param(put("global_ambient", [0.1, 0.1]), "global_ambient", "must be an array of 3 or 4 numbers",
                 id="length-colour-2"),
    pytest.param(put("background", [0, 0, 0, 1, 0]), "background", "must be an array of 3 or 4 numbers",
                 id="length-colour-5"),
    pytest.param(put("lights", 0, "to_light", [0, 1]), "lights[0].to_light", "must be an array of 3 numbers",
                 id="length-to_light-2"),
    pytest.param(put("lights", 1, "attenuation", [1, 0]), "lights[1].attenuation", "must be an array of 3 numbers",
                 id="length-attenuation-2"),
    pytest.param(put("objects", 0, "transform", "translate", [1, 2, 3, 4]), "objects[0].transform.translate",
                 "must be an array of 3 numbers", id="length-translate-4"),
    pytest.param(put("objects", 0, "transform", "scale", [2, 2]), "objects[0].transform.scale",
                 "must be an array of 3 numbers", id="length-scale-2"),
    pytest.param(put("objects", 0, "material", "diffuse", [0.5]), "objects[0].material.diffuse",
                 "must be an array of 3 or 4 numbers", id="length-material-colour-1"),
    # negative colours (light colours may exceed 1, but never go below 0)
    pytest.param(put("lights", 0, "diffuse", [-0.1, 0, 0]), "lights[0].diffuse", "colour channels must be >= 0",
                 id="negative-light-diffuse"),
    pytest.param(put("lights", 1, "ambient", [0, 0, 0, -1]), "lights[1].ambient", "colour channels must be >= 0",
                 id="negative-light-alpha"),
    pytest.param(put("global_ambient", [0, -0.5, 0]), "global_ambient", "colour channels must be >= 0",
                 id="negative-global-ambient"),
    pytest.param(put("background", [0, 0, -0.01]), "background", "colour channels must be >= 0",
                 id="negative-background"),
    pytest.param(put("objects", 0, "material", "emission", [0, 0, -1]), "objects[0].material.emission",
                 "colour channels must be >= 0", id="negative-material-emission"),
    pytest.param(put("objects", 0, "material", "specular", [-1, 0, 0]), "objects[0].material.specular",
                 "colour channels must be >= 0", id="negative-material-specular"),
    # colours limited to [0, 1]
    pytest.param(put("objects", 0, "material", "diffuse", [1.01, 0.5, 0.5]), "objects[0].material.diffuse",
                 "colour channels must be in [0, 1]", id="material-diffuse-over-1"),
    pytest.param(put("objects", 0, "material", "diffuse", [0.5, 0.5, 0.5, 2]), "objects[0].material.diffuse",
                 "colour channels must be in [0, 1]", id="material-diffuse-alpha-over-1"),
    pytest.param(put("background", [0, 2, 0]), "background", "colour channels must be in [0, 1]",
                 id="background-over-1"),
    # camera
    pytest.param(put("camera", "target", [0, 0, 5]), "camera.target", "must differ from camera.eye",
                 id="camera-target-equals-eye"),
    pytest.param(put("camera", "up", [0, 0, 1]), "camera.up",
                 "must not be parallel to the viewing direction (target - eye)", id="camera-up-parallel"),
    pytest.param(put("camera", "up", [0, 0, -3]), "camera.up",
                 "must not be parallel to the viewing direction (target - eye)", id="camera-up-antiparallel"),
    pytest.param(put("camera", "up", [0, 0, 0]), "camera.up", "must not be the zero vector", id="camera-up-zero"),
    pytest.param(put("camera", "fov_y_deg", 0), "camera.fov_y_deg", "must be in (0, 180) degrees", id="fov-0"),
    pytest.param(put("camera", "fov_y_deg", 180), "camera.fov_y_deg", "must be in (0, 180) degrees", id="fov-180"),
    pytest.param(put("camera", "fov_y_deg", -30), "camera.fov_y_deg", "must be in (0, 180) degrees",
                 id="fov-negative"),
    pytest.param(put("camera", "fov_y_deg", 270), "camera.fov_y_deg", "must be in (0, 180) degrees", id="fov-270"),
    pytest.param(put("camera", "near", 0), "camera.near", "must satisfy 0 < near < far", id="near-0"),
    pytest.param(put("camera", "near", -1), "camera.near", "must satisfy 0 < near < far", id="near-negative"),
    pytest.param(put("camera", "near", 100), "camera.near", "must satisfy 0 < near < far", id="near-equals-far"),
    pytest.param(put("camera", "far", 0.05), "camera.near", "must satisfy 0 < near < far", id="far-below-near"),
    # lights
    pytest.param(put("lights", [{"type": "directional", "to_light": [0, 1, 0]}] * 1025), "lights",
                 "at most 1024 lights are supported, not 1025", id="lights-1025"),
    pytest.param(put("lights", 0, "to_light", [0, 0, 0]), "lights[0].to_light", "must not be the zero vector",
                 id="directional-to_light-zero"),
    pytest.param(put("lights", 0, "attenuation", [1, 0, 0]), "lights[0].attenuation",
                 f"unknown field (expected one of: {DIRECTIONAL_FIELDS})", id="directional-attenuation-unknown"),
    pytest.param(put("lights", 1, "attenuation", [1, -0.1, 0]), "lights[1].attenuation", ATTENUATION_RULE,
                 id="attenuation-negative"),
    pytest.param(put("lights", 1, "attenuation", [0, 0, 0]), "lights[1].attenuation", ATTENUATION_RULE,
                 id="attenuation-all-zero"),
    pytest.param(put("lights", 1, "attenuation", [0, 0, -1]), "lights[1].attenuation", ATTENUATION_RULE,
                 id="attenuation-negative-rest-zero"),
    # objects
    pytest.param(put("objects", []), "objects", "must be a non-empty array of objects", id="objects-empty"),
    pytest.param(put("objects", 1, "name", "ball"), "objects[1].name", "duplicate object name 'ball'",
                 id="objects-duplicate-name"),
    # meshes
    pytest.param(put("objects", 0, "mesh", {"primitive": "sphere", "file": "ball.obj"}), "objects[0].mesh",
                 "must have exactly one of 'primitive', 'file' or 'gltf'", id="mesh-both-primitive-and-file"),
    pytest.param(put("objects", 0, "mesh", {}), "objects[0].mesh",
                 "must have exactly one of 'primitive', 'file' or 'gltf'", id="mesh-neither-empty"),
    pytest.param(put("objects", 0, "mesh", {"radius": 1}), "objects[0].mesh",
                 "must have exactly one of 'primitive', 'file' or 'gltf'", id="mesh-neither-with-params"),
    pytest.param(put("objects", 0, "mesh", {"primitive": "cone"}), "objects[0].mesh.primitive",
                 f"must be one of {PRIMITIVES}, not 'cone'", id="mesh-unknown-primitive"),
    pytest.param(put("objects", 0, "mesh", "radius", 0), "objects[0].mesh.radius", "must be > 0",
                 id="size-sphere-radius-0"),
    pytest.param(put("objects", 0, "mesh", "radius", -1), "objects[0].mesh.radius", "must be > 0",
                 id="size-sphere-radius-negative"),
    pytest.param(put("objects", 1, "mesh", "size", 0), "objects[1].mesh.size", "must be > 0", id="size-cube-0"),
    pytest.param(put("objects", 1, "mesh", {"primitive": "plane", "size": -2}), "objects[1].mesh.size",
                 "must be > 0", id="size-plane-negative"),
    pytest.param(put("objects", 1, "mesh", {"primitive": "torus", "major_radius": 0}), "objects[1].mesh.major_radius",
                 "must be > 0", id="size-torus-major-0"),
    pytest.param(put("objects", 1, "mesh", {"primitive": "torus", "minor_radius": -0.1}),
                 "objects[1].mesh.minor_radius", "must be > 0", id="size-torus-minor-negative"),
    pytest.param(put("objects", 0, "mesh", "segments", 16.5), "objects[0].mesh.segments", "must be an integer in [3, 4096]",
                 id="segments-non-integer"),
    pytest.param(put("objects", 0, "mesh", "segments", 2), "objects[0].mesh.segments", "must be an integer in [3, 4096]",
                 id="segments-sphere-too-few"),
    pytest.param(put("objects", 0, "mesh", "segments", 5000), "objects[0].mesh.segments",
                 "must be an integer in [3, 4096]", id="segments-too-many"),
    pytest.param(put("objects", 0, "mesh", "rings", 1), "objects[0].mesh.rings", "must be an integer in [2, 4096]",
                 id="rings-sphere-too-few"),
    pytest.param(put("objects", 0, "mesh", "rings", 7.25), "objects[0].mesh.rings", "must be an integer in [2, 4096]",
                 id="rings-non-integer"),
    pytest.param(put("objects", 1, "mesh", {"primitive": "torus", "segments": 2}), "objects[1].mesh.segments",
                 "must be an integer in [3, 4096]", id="segments-torus-too-few"),
    pytest.param(put("objects", 1, "mesh", {"primitive": "torus", "sides": 2}), "objects[1].mesh.sides",
                 "must be an integer in [3, 4096]", id="sides-torus-too-few"),
    pytest.param(put("objects", 1, "mesh", {"primitive": "plane", "divisions": 0}), "objects[1].mesh.divisions",
                 "must be an integer in [1, 4096]", id="divisions-plane-0"),
    pytest.param(put("objects", 1, "mesh", {"primitive": "plane", "divisions": 1.5}), "objects[1].mesh.divisions",
                 "must be an integer in [1, 4096]", id="divisions-plane-non-integer"),
    # transforms
    pytest.param(put("objects", 0, "transform", "scale", [1, 0, 1]), "objects[0].transform.scale", SCALE_RULE,
                 id="scale-zero-y"),
    pytest.param(put("objects", 0, "transform", "scale", [1, 1, 0.0]), "objects[0].transform.scale", SCALE_RULE,
                 id="scale-zero-z"),
    pytest.param(put("objects", 0, "transform", "scale", 0), "objects[0].transform.scale", SCALE_RULE,
                 id="scale-scalar-zero"),
    # shininess
    pytest.param(put("objects", 0, "material", "shininess", -1), "objects[0].material.shininess",
                 "must be in [0, 10000]", id="shininess-negative"),
    pytest.param(put("objects", 0, "material", "shininess", 10000.5), "objects[0].material.shininess",
                 "must be in [0, 10000]", id="shininess-over-10000"),
]


@pytest.mark.parametrize(("mutate", "where", "rule"), CASES)
def test_rule(mutate, where, rule):
    err = scene_error(broken(mutate))
    assert_error(err, where, rule)


NOT_AN_OBJECT = [
    pytest.param([], "must be an object, not an array", id="array"),
    pytest.param("scene", "must be an object, not a string", id="string"),
    pytest.param(None, "must be an object, not null", id="null"),
    pytest.param(1, "must be an object, not a number", id="number"),
]


@pytest.mark.parametrize(("data", "rule"), NOT_AN_OBJECT)
def test_root_must_be_an_object(data, rule):
    err = scene_error(data)
    assert err.where == ""
    assert err.rule == rule
    assert str(err) == f"{SOURCE}: {rule}"


# --------------------------------------------------------------------------------------------
# Values that are valid right at the edge of a rule (so the rules are not stricter than stated).

ACCEPTED = [
    pytest.param(put("camera", "fov_y_deg", 179.5), id="fov-179.5"),
    pytest.param(put("camera", "fov_y_deg", 0.5), id="fov-0.5"),
    pytest.param(put("camera", "up", [0, 1, 0.5]), id="up-not-perpendicular"),
    pytest.param(put("lights", [{"type": "directional", "to_light": [0, 1, 0]}] * 8), id="lights-8"),
    pytest.param(put("lights", []), id="lights-none"),
    pytest.param(drop("lights"), id="lights-missing"),
    pytest.param(put("lights", 1, "attenuation", [0, 0, 1]), id="attenuation-quadratic-only"),
    pytest.param(put("lights", 0, "diffuse", [4, 3, 2]), id="light-colour-over-1"),
    pytest.param(put("global_ambient", [2, 2, 2]), id="global-ambient-over-1"),
    pytest.param(put("objects", 0, "material", "specular", [1.5, 1.5, 1.5]), id="material-specular-over-1"),
    pytest.param(put("objects", 0, "material", "diffuse", [1, 1, 1, 1]), id="material-diffuse-1"),
    pytest.param(put("objects", 0, "material", "shininess", 0), id="shininess-0"),
    pytest.param(put("objects", 0, "material", "shininess", 10000), id="shininess-10000"),
    pytest.param(put("objects", 0, "mesh", "segments", 3), id="segments-3"),
    pytest.param(put("objects", 0, "mesh", "segments", 24.0), id="segments-integer-valued-float"),
    pytest.param(put("objects", 0, "mesh", "rings", 2), id="rings-2"),
    pytest.param(put("objects", 1, "mesh", {"primitive": "plane", "divisions": 1}), id="divisions-1"),
    pytest.param(put("objects", 0, "transform", "scale", [-1, 1, 1]), id="scale-negative-mirror"),
    pytest.param(put("objects", 0, "transform", "rotate_deg", [720, -90, 45]), id="rotate-any"),
]


@pytest.mark.parametrize("mutate", ACCEPTED)
def test_accepted_at_the_edge(mutate):
    parse_scene(broken(mutate), Path("."), SOURCE)


def test_eight_lights_keep_their_order():
    data = base()
    data["lights"] = [{"type": "positional", "position": [i, 0, 0]} for i in range(8)]
    scene = parse_scene(data, Path("."), SOURCE)
    assert [light.vector[0] for light in scene.lights] == [float(i) for i in range(8)]


# --------------------------------------------------------------------------------------------
# NaN and Infinity: only reachable through the json module, so these go through a file.

NON_FINITE = [
    pytest.param(("camera", "fov_y_deg"), "NaN", "camera.fov_y_deg", id="nan-fov"),
    pytest.param(("camera", "eye", 1), "Infinity", "camera.eye[1]", id="infinity-eye"),
    pytest.param(("camera", "far"), "1e999", "camera.far", id="overflow-1e999-far"),
    pytest.param(("lights", 0, "diffuse", 0), "NaN", "lights[0].diffuse[0]", id="nan-light-colour"),
    pytest.param(("lights", 0, "to_light", 2), "-Infinity", "lights[0].to_light[2]", id="neg-infinity-to_light"),
    pytest.param(("lights", 1, "attenuation", 2), "Infinity", "lights[1].attenuation[2]", id="infinity-attenuation"),
    pytest.param(("lights", 1, "position", 0), "NaN", "lights[1].position[0]", id="nan-position"),
    pytest.param(("global_ambient", 2), "-1e999", "global_ambient[2]", id="overflow-neg-1e999-global-ambient"),
    pytest.param(("objects", 0, "mesh", "radius"), "Infinity", "objects[0].mesh.radius", id="infinity-radius"),
    pytest.param(("objects", 0, "mesh", "segments"), "NaN", "objects[0].mesh.segments", id="nan-segments"),
    pytest.param(("objects", 0, "transform", "scale"), "Infinity", "objects[0].transform.scale",
                 id="infinity-scalar-scale"),
    pytest.param(("objects", 0, "transform", "rotate_deg", 0), "NaN", "objects[0].transform.rotate_deg[0]",
                 id="nan-rotate"),
    pytest.param(("objects", 0, "material", "shininess"), "1e999", "objects[0].material.shininess",
                 id="overflow-1e999-shininess"),
    pytest.param(("objects", 0, "material", "diffuse", 1), "NaN", "objects[0].material.diffuse[1]",
                 id="nan-material-diffuse"),
]


@pytest.mark.parametrize(("path", "raw", "where"), NON_FINITE)
def test_non_finite_numbers_from_a_file(tmp_path, path, raw, where):
    data = broken(put(*path, "@X@"))
    scene_path = write_scene(tmp_path / "scene.json", data, {"X": raw})
    with pytest.raises(SceneError) as info:
        load_scene(scene_path)
    assert_error(info.value, where, FINITE, source=str(scene_path))


# --------------------------------------------------------------------------------------------
# File-level errors.


def test_missing_scene_file(tmp_path):
    path = tmp_path / "nowhere" / "scene.json"
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.where == ""
    assert str(info.value) == f"{path}: scene file not found"


def test_invalid_json_reports_line_and_column(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text('{\n  "format": "pygl_lighting/scene"\n  "version": 1\n}\n', encoding="utf-8")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.where == ""
    assert str(info.value) == f"{path}: line 3, column 3: invalid JSON: Expecting ',' delimiter"


def test_invalid_json_trailing_comma(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text('{"format": "pygl_lighting/scene",\n "version": 1,\n}', encoding="utf-8")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert str(info.value).startswith(f"{path}: line 3, column 1: invalid JSON: ")


def test_empty_file_is_invalid_json(tmp_path):
    path = tmp_path / "scene.json"
    path.write_bytes(b"")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert str(info.value).startswith(f"{path}: line 1, column 1: invalid JSON: ")


def test_non_utf8_file(tmp_path):
    path = tmp_path / "scene.json"
    path.write_bytes(b'{"format": "pygl_lighting/scene", "version": 1, "objects": [{"name": "caf\xe9"}]}')
    with pytest.raises(SceneError) as info:
        load_scene(path)
    message = str(info.value)
    assert message.startswith(f"{path}: cannot read the scene file (")
    assert "utf-8" in message and "0xe9" in message


def test_scene_path_is_a_directory(tmp_path):
    with pytest.raises(SceneError) as info:
        load_scene(tmp_path)
    assert str(info.value).startswith(f"{tmp_path}: cannot read the scene file (")


def test_root_not_an_object_in_a_file(tmp_path):
    path = tmp_path / "scene.json"
    path.write_text("[1, 2, 3]", encoding="utf-8")
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert str(info.value) == f"{path}: must be an object, not an array"


def test_source_file_path_appears_in_the_message(tmp_path):
    path = write_scene(tmp_path / "deep" / "my scene.json", broken(put("lights", 1, "attenuation", [0, 0, 0])))
    with pytest.raises(SceneError) as info:
        load_scene(path)
    err = info.value
    assert err.source == str(path)
    assert err.where == "lights[1].attenuation"
    assert str(err) == f"{path}: lights[1].attenuation: {ATTENUATION_RULE}"


def test_load_scene_accepts_a_string_path(tmp_path):
    path = write_scene(tmp_path / "scene.json", base())
    scene = load_scene(str(path))
    assert scene.source == str(path)
    assert [o.name for o in scene.objects] == ["ball", "box"]


def test_parse_scene_without_source_says_memory():
    with pytest.raises(SceneError) as info:
        parse_scene(broken(put("version", 2)))
    assert str(info.value) == "<memory>: version: unsupported version 2: this build reads version 1"


@pytest.mark.parametrize(
    ("mutate", "where"),
    [
        pytest.param(put("camera", "up", [0, 0, 1]), "camera.up", id="camera.up"),
        pytest.param(put("lights", 1, "attenuation", [0, 0, 0]), "lights[1].attenuation", id="lights[1].attenuation"),
        pytest.param(put("objects", 0, "mesh", "segments", 2.5), "objects[0].mesh.segments",
                     id="objects[0].mesh.segments"),
        pytest.param(put("version", 2), "version", id="version"),
    ],
)
def test_where_attribute_is_the_field_path(mutate, where):
    err = scene_error(broken(mutate))
    assert err.where == where
    assert err.source == SOURCE


# --------------------------------------------------------------------------------------------
# Mesh files: resolved relative to the scene file's folder, not the working directory.


def _file_mesh_scene(file: str) -> dict:
    return broken(put("objects", 0, "mesh", {"file": file}))


def test_missing_mesh_file_is_resolved_against_the_scene_folder(tmp_path, monkeypatch):
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    (elsewhere / "meshes").mkdir()
    (elsewhere / "meshes" / "bunny.obj").write_text("v 0 0 0\n", encoding="utf-8")  # must not be found
    monkeypatch.chdir(elsewhere)
    path = write_scene(tmp_path / "scenes" / "scene.json", _file_mesh_scene("meshes/bunny.obj"))
    with pytest.raises(SceneError) as info:
        load_scene(path)
    expected = (tmp_path / "scenes" / "meshes" / "bunny.obj").resolve()
    assert_error(info.value, "objects[0].mesh.file", f"mesh file not found: {expected}", source=str(path))


def test_existing_mesh_file_is_found_relative_to_the_scene_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    mesh = tmp_path / "scenes" / "meshes" / "tri.obj"
    mesh.parent.mkdir(parents=True)
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", encoding="utf-8")
    path = write_scene(tmp_path / "scenes" / "scene.json", _file_mesh_scene("meshes/tri.obj"))
    scene = load_scene(path)
    assert scene.objects[0].mesh == FileMesh(mesh.resolve())
    assert scene.objects[0].mesh.path.is_absolute()


def test_parse_scene_resolves_mesh_files_against_base_dir(tmp_path):
    mesh = tmp_path / "tri.obj"
    mesh.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", encoding="utf-8")
    scene = parse_scene(_file_mesh_scene("tri.obj"), tmp_path, SOURCE)
    assert scene.objects[0].mesh == FileMesh(mesh.resolve())
    err = scene_error(_file_mesh_scene("tri.obj"), tmp_path / "other")
    assert_error(err, "objects[0].mesh.file", f"mesh file not found: {(tmp_path / 'other' / 'tri.obj').resolve()}")


def test_mesh_file_that_is_a_directory_is_not_found(tmp_path):
    (tmp_path / "mesh.obj").mkdir()
    err = scene_error(_file_mesh_scene("mesh.obj"), tmp_path)
    assert_error(err, "objects[0].mesh.file", f"mesh file not found: {(tmp_path / 'mesh.obj').resolve()}")


def test_file_mesh_takes_no_primitive_parameters(tmp_path):
    (tmp_path / "tri.obj").write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", encoding="utf-8")
    err = scene_error(broken(put("objects", 0, "mesh", {"file": "tri.obj", "radius": 2})), tmp_path)
    assert_error(err, "objects[0].mesh.radius", "unknown field (expected one of: file)")


# --------------------------------------------------------------------------------------------
# The default scene, defaults, and colours.


def test_default_scene_loads():
    scene = load_scene()
    assert len(scene.lights) == 2
    assert len(scene.objects) == 3
    assert [light.type for light in scene.lights] == ["directional", "positional"]
    assert [o.name for o in scene.objects] == ["floor", "sphere", "torus"]
    assert scene.source == str(default_scene_path())
    assert load_scene(default_scene_path()) == scene


def test_minimal_scene_gets_the_documented_defaults():
    scene = parse_scene({"format": "pygl_lighting/scene", "version": 1,
                         "objects": [{"mesh": {"primitive": "cube"}}]}, Path("."), SOURCE)
    camera = scene.camera
    assert (camera.eye, camera.target, camera.up) == ((0.0, 0.0, 5.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    assert (camera.fov_y_deg, camera.near, camera.far) == (45.0, 0.1, 100.0)
    assert scene.global_ambient == (0.2, 0.2, 0.2, 1.0)
    assert scene.specular_model == "blinn-phong"
    assert scene.attenuation == "clamped"
    assert scene.background == (0.0, 0.0, 0.0, 1.0)
    assert scene.lights == ()
    obj = scene.objects[0]
    assert obj.name == "objects[0]"  # an unnamed object is named after its place
    assert obj.mesh == PrimitiveMesh("cube", ())
    assert obj.transform.translate == (0.0, 0.0, 0.0)
    assert obj.transform.rotate_deg == (0.0, 0.0, 0.0)
    assert obj.transform.scale == (1.0, 1.0, 1.0)


def test_light_without_colours_gets_white_diffuse_and_specular_black_ambient():
    data = base()
    data["lights"] = [{"type": "directional", "to_light": [0, 1, 0]}, {"type": "positional", "position": [0, 2, 0]}]
    scene = parse_scene(data, Path("."), SOURCE)
    for light in scene.lights:
        assert light.diffuse == (1.0, 1.0, 1.0, 1.0)
        assert light.specular == (1.0, 1.0, 1.0, 1.0)
        assert light.ambient == (0.0, 0.0, 0.0, 1.0)
        assert light.attenuation == (1.0, 0.0, 0.0)
    assert scene.lights[0] == Light("directional", (0.0, 1.0, 0.0))


def test_material_with_nothing_given_gets_opengl_defaults():
    data = base()
    data["objects"][0]["material"] = {}
    assert "material" not in data["objects"][1]  # and the second object gives no material at all
    scene = parse_scene(data, Path("."), SOURCE)
    for obj in scene.objects:
        m = obj.material
        assert m.ambient == (0.2, 0.2, 0.2, 1.0)
        assert m.diffuse == (0.8, 0.8, 0.8, 1.0)
        assert m.specular == (0.0, 0.0, 0.0, 1.0)
        assert m.emission == (0.0, 0.0, 0.0, 1.0)
        assert m.shininess == 0.0
        assert m == Material()


def test_rgb_colours_get_alpha_1_and_rgba_keeps_its_alpha():
    data = base()
    data["global_ambient"] = [0.1, 0.2, 0.3]
    data["background"] = [0.4, 0.5, 0.6, 0.25]
    data["lights"][0]["diffuse"] = [2.0, 1.5, 1.0]
    data["lights"][0]["specular"] = [0.5, 0.5, 0.5, 0.0]
    data["objects"][0]["material"]["diffuse"] = [0.3, 0.4, 0.5, 0.75]
    data["objects"][0]["material"]["emission"] = [0.01, 0.02, 0.03]
    scene = parse_scene(data, Path("."), SOURCE)
    assert scene.global_ambient == (0.1, 0.2, 0.3, 1.0)
    assert scene.background == (0.4, 0.5, 0.6, 0.25)
    assert scene.lights[0].diffuse == (2.0, 1.5, 1.0, 1.0)
    assert scene.lights[0].specular == (0.5, 0.5, 0.5, 0.0)
    assert scene.lights[0].ambient == (0.0, 0.0, 0.0, 1.0)
    assert scene.objects[0].material.diffuse == (0.3, 0.4, 0.5, 0.75)
    assert scene.objects[0].material.emission == (0.01, 0.02, 0.03, 1.0)


def test_scalar_scale_is_uniform():
    scene = parse_scene(broken(put("objects", 0, "transform", "scale", 2)), Path("."), SOURCE)
    assert scene.objects[0].transform.scale == (2.0, 2.0, 2.0)
    scene = parse_scene(broken(put("objects", 0, "transform", "scale", -0.5)), Path("."), SOURCE)
    assert scene.objects[0].transform.scale == (-0.5, -0.5, -0.5)


def test_primitive_parameters_are_sorted_and_only_those_given():
    data = broken(put("objects", 0, "mesh", {"segments": 12, "primitive": "torus", "minor_radius": 0.5}))
    scene = parse_scene(data, Path("."), SOURCE)
    assert scene.objects[0].mesh == PrimitiveMesh("torus", (("minor_radius", 0.5), ("segments", 12.0)))


def test_numbers_become_floats():
    scene = parse_scene(base(), Path("."), SOURCE)
    assert all(type(v) is float for v in scene.camera.eye)
    assert type(scene.camera.fov_y_deg) is float
    assert type(scene.objects[0].material.shininess) is float


def test_parse_scene_does_not_modify_its_input():
    data = base()
    parse_scene(data, Path("."), SOURCE)
    assert data == BASE


# --------------------------------------------------------------------------------------------
# Inputs that once raised something other than SceneError.


def test_huge_json_integer_is_a_scene_error(tmp_path):
    path = write_scene(tmp_path / "scene.json", broken(put("camera", "fov_y_deg", "@X@")), {"X": "1" + "0" * 400})
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.where == "camera.fov_y_deg"
    assert str(info.value).startswith(f"{path}: camera.fov_y_deg: ")


def test_integer_over_the_digit_limit_is_a_scene_error(tmp_path):
    path = write_scene(tmp_path / "scene.json", broken(put("camera", "far", "@X@")), {"X": "9" * 5000})
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert str(info.value).startswith(f"{path}: ")


def test_mesh_file_name_with_nul_is_a_scene_error(tmp_path):
    with pytest.raises(SceneError) as info:
        parse_scene(_file_mesh_scene("mesh\x00.obj"), tmp_path, SOURCE)
    assert info.value.where == "objects[0].mesh.file"


# --------------------------------------------------------------------------------------------
# Magnitudes the shader's float32 arithmetic cannot carry.

MAGNITUDE = "must be at most 1e+06 in magnitude (the shader computes in float32)"


@pytest.mark.parametrize("mutate, where, rule", [
    pytest.param(put("lights", 0, "diffuse", [1e39, 0, 1]), "lights[0].diffuse[0]", MAGNITUDE, id="huge-colour"),
    pytest.param(put("camera", "eye", [0, 0, 2e6]), "camera.eye[2]", MAGNITUDE, id="huge-coordinate"),
    pytest.param(put("lights", 1, "attenuation", [1e-45, 0, 0]), "lights[1].attenuation",
                 "each coefficient must be 0 or at least 1e-06 (float32 would lose it)", id="tiny-attenuation"),
    pytest.param(put("objects", 0, "transform", "scale", [1, 1, 1e-20]), "objects[0].transform.scale",
                 "scale must be at least 1e-06 in magnitude on every axis", id="tiny-scale"),
    pytest.param(put("camera", "near", 1e-5), "camera.far", "far / near must be at most 1e+06 (float32 depth)",
                 id="depth-ratio"),
    pytest.param(put("camera", "up", [0, 0, 1e-320]), "camera.up",
                 "must not be parallel to the viewing direction (target - eye)", id="tiny-parallel-up"),
    pytest.param(put("version", 1.0), "version", "unsupported version 1.0: this build reads version 1",
                 id="version-float"),
])
def test_float32_range_rules(mutate, where, rule):
    assert_error(scene_error(broken(mutate)), where, rule)


def test_tiny_but_valid_up_vector_is_accepted():
    scene = parse_scene(broken(put("camera", "up", [0, 1e-300, 0])), Path("."), SOURCE)
    assert scene.camera.up == (0.0, 1e-300, 0.0)


def test_mesh_file_symlink_loop_is_a_scene_error(tmp_path):
    (tmp_path / "loop.obj").symlink_to(tmp_path / "loop.obj")
    with pytest.raises(SceneError) as info:
        parse_scene(_file_mesh_scene("loop.obj"), tmp_path, SOURCE)
    assert info.value.where == "objects[0].mesh.file"


def test_deeply_nested_json_is_a_scene_error(tmp_path):
    path = tmp_path / "deep.json"
    path.write_text("[" * 200_000 + "]" * 200_000, encoding="utf-8")
    with pytest.raises(SceneError, match="nested too deeply"):
        load_scene(path)


def test_shading_frequency():
    assert parse_scene(base(), Path("."), SOURCE).shading == "fragment"
    assert parse_scene(broken(put("shading", "vertex")), Path("."), SOURCE).shading == "vertex"
    assert_error(scene_error(broken(put("shading", "gouraud"))), "shading",
                 "must be one of 'fragment', 'vertex', 'hybrid', not 'gouraud'")


def test_an_object_may_choose_its_shading_frequency():
    scene = parse_scene(broken(put("objects", 0, "shading", "vertex")), Path("."), SOURCE)
    mine, other = scene.objects[0], replace(scene.objects[0], shading=None)
    assert (shading_of(scene, mine), shading_of(scene, other)) == ("vertex", "fragment")
    assert (variant_for(scene, mine).shading, variant_for(scene, other).shading) == ("vertex", "fragment")
    assert_error(scene_error(broken(put("objects", 0, "shading", "gouraud"))), "objects[0].shading",
                 "must be one of 'fragment', 'vertex', 'hybrid', not 'gouraud'")


@pytest.mark.parametrize(("path", "where"), [(("shading",), "shading"), (("objects", 0, "shading"), "objects[0].shading")],
                         ids=["scene", "object"])
def test_the_gl21_profile_has_no_hybrid_shading(path, where):
    assert shading_of(*_scene_and_object(broken(put(*path, "hybrid")))) == "hybrid"
    data = broken(put(*path, "hybrid"))
    data["profile"] = "gl21"
    assert_error(scene_error(data), where, "the gl21 profile has no 'hybrid' shading (OpenGL 2.1's fixed function "
                                           "lights per vertex): use 'vertex' or 'fragment', or the lecture profile")


def _scene_and_object(data: dict):
    scene = parse_scene(data, Path("."), SOURCE)
    return scene, scene.objects[0]


def test_spotlight_fields():
    scene = parse_scene(broken(put("lights", 1, {"type": "positional", "position": [0, 3, 0], "spot_direction": [0, -1, 0],
                                                 "spot_cutoff_deg": 25, "spot_exponent": 12})), Path("."), SOURCE)
    light = scene.lights[1]
    assert light.is_spot and light.spot_direction == (0.0, -1.0, 0.0)
    assert (light.spot_cutoff_deg, light.spot_exponent) == (25.0, 12.0)
    assert not parse_scene(base(), Path("."), SOURCE).lights[1].is_spot


@pytest.mark.parametrize("mutate, where, rule", [
    pytest.param(put("lights", 1, "spot_cutoff_deg", 95), "lights[1].spot_cutoff_deg",
                 "must be in [0, 90] degrees, or 180 (no cone)", id="cutoff-95"),
    pytest.param(put("lights", 1, "spot_cutoff_deg", -1), "lights[1].spot_cutoff_deg",
                 "must be in [0, 90] degrees, or 180 (no cone)", id="cutoff-negative"),
    pytest.param(put("lights", 1, "spot_exponent", 10001), "lights[1].spot_exponent", "must be in [0, 10000]",
                 id="exponent-too-big"),
    pytest.param(put("lights", 1, "spot_direction", [0, 0, 0]), "lights[1].spot_direction",
                 "must not be the zero vector", id="direction-zero"),
    pytest.param(put("lights", 0, "spot_cutoff_deg", 30), "lights[0].spot_cutoff_deg",
                 f"unknown field (expected one of: {DIRECTIONAL_FIELDS})", id="spot-on-directional"),
    pytest.param(put("local_viewer", 1), "local_viewer", "must be true or false, not a number", id="local-viewer-number"),
])
def test_spotlight_and_viewer_rules(mutate, where, rule):
    assert_error(scene_error(broken(mutate)), where, rule)


def test_local_viewer_defaults_to_the_lecture():
    assert parse_scene(base(), Path("."), SOURCE).local_viewer is True
    assert parse_scene(broken(put("local_viewer", False)), Path("."), SOURCE).local_viewer is False


# --------------------------------------------------------------------------------------------
# Profiles: lecture (the default) and gl21 (OpenGL 2.1's defaults and ranges).


def _gl21(data: dict) -> dict:
    data["profile"] = "gl21"
    data.pop("attenuation")  # the base scene says "unclamped", which gl21 would accept anyway
    return data


def test_lecture_profile_defaults():
    data = base()
    for key in ("attenuation", "shading"):
        data.pop(key, None)
    data["lights"] = [{"type": "directional", "to_light": [0, 1, 0]}, {"type": "positional", "position": [0, 2, 0]}]
    scene = parse_scene(data, Path("."), SOURCE)
    assert (scene.profile, scene.attenuation, scene.shading, scene.local_viewer) == ("lecture", "clamped", "fragment", True)
    assert [l.diffuse for l in scene.lights] == [(1.0, 1.0, 1.0, 1.0)] * 2  # every light white unless given


def test_gl21_profile_defaults_are_opengls():
    data = _gl21(base())
    data["lights"] = [{"type": "directional", "to_light": [0, 1, 0]}, {"type": "positional", "position": [0, 2, 0]},
                      {"type": "positional", "position": [0, 2, 0], "diffuse": [0.5, 0.5, 0.5]}]
    data.pop("global_ambient")
    scene = parse_scene(data, Path("."), SOURCE)
    assert (scene.profile, scene.attenuation, scene.shading, scene.local_viewer) == ("gl21", "unclamped", "vertex", False)
    assert [l.diffuse for l in scene.lights] == [(1.0, 1.0, 1.0, 1.0), (0.0, 0.0, 0.0, 1.0), (0.5, 0.5, 0.5, 1.0)]
    assert [l.specular for l in scene.lights] == [(1.0, 1.0, 1.0, 1.0), (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 1.0)]
    assert scene.global_ambient == (0.2, 0.2, 0.2, 1.0)


@pytest.mark.parametrize("mutate, where, rule", [
    pytest.param(put("attenuation", "clamped"), "attenuation", "the gl21 profile uses OpenGL's unclamped form",
                 id="gl21-clamped-attenuation"),
    pytest.param(put("objects", 0, "material", "shininess", 129), "objects[0].material.shininess", "must be in [0, 128]",
                 id="gl21-shininess"),
    pytest.param(put("lights", 1, "spot_exponent", 128.5), "lights[1].spot_exponent", "must be in [0, 128]",
                 id="gl21-spot-exponent"),
])
def test_gl21_profile_ranges(mutate, where, rule):
    data = _gl21(base())
    mutate(data)
    assert_error(scene_error(data), where, rule)


def test_lecture_profile_allows_what_gl21_rejects():
    data = broken(put("objects", 0, "material", "shininess", 5000))
    data["attenuation"] = "clamped"
    assert parse_scene(data, Path("."), SOURCE).objects[0].material.shininess == 5000.0


def test_unknown_profile():
    assert_error(scene_error(broken(put("profile", "gl46"))), "profile", "must be one of 'lecture', 'gl21', not 'gl46'")


def test_the_gl21_profile_keeps_opengl_2_1s_eight_lights():
    data = base()
    data["profile"] = "gl21"
    data["lights"] = [{"type": "directional", "to_light": [0, 1, 0]}] * 9
    assert_error(scene_error(data), "lights", "at most 8 lights are supported in the gl21 profile, not 9")
    data["lights"] = data["lights"][:8]
    assert len(parse_scene(data, Path("."), SOURCE).lights) == 8


def test_two_sided_lighting_and_back_material():
    scene = parse_scene(base(), Path("."), SOURCE)
    assert scene.two_sided is False and scene.objects[0].back_material is None
    data = broken(put("two_sided", True))
    data["objects"][0]["back_material"] = {"diffuse": [0.1, 0.9, 0.1], "shininess": 3}
    scene = parse_scene(data, Path("."), SOURCE)
    assert scene.two_sided and scene.objects[0].back_material.diffuse == (0.1, 0.9, 0.1, 1.0)
    assert scene.objects[0].back_material.ambient == (0.2, 0.2, 0.2, 1.0)  # OpenGL's default, not the front's
    assert_error(scene_error(broken(put("objects", 0, "back_material", {"shininess": -1}))),
                 "objects[0].back_material.shininess", "must be in [0, 10000]")


def test_an_object_may_choose_its_specular_model(tmp_path):
    """examples/lecture_phong_vs_blinn.json: the left sphere is Phong, the right Blinn-Phong, each
    with its own program; an object without the field takes the scene's model."""
    scene = load_scene(Path(__file__).resolve().parent.parent / "examples" / "lecture_phong_vs_blinn.json")
    left, right = scene.objects
    assert (left.specular_model, right.specular_model) == ("phong", "blinn-phong")
    assert (variant_for(scene, left).specular_model, variant_for(scene, right).specular_model) == ("phong", "blinn-phong")
    plain = parse_scene(json.loads(json.dumps(BASE)))  # the scene says "phong", its objects nothing
    assert plain.objects[0].specular_model is None and variant_for(plain, plain.objects[0]).specular_model == "phong"


# --------------------------------------------------------------------------------------------
# Inputs that must not hang, mislead or exhaust memory (issue 10 §4).


@pytest.mark.parametrize("make", ["fifo", "device"])
def test_a_scene_that_is_not_a_regular_file_is_refused_before_it_is_opened(tmp_path, make):
    path = Path("/dev/zero") if make == "device" else tmp_path / "scene.json"
    if make == "fifo":
        os.mkfifo(path)  # opening it for reading would block until a writer comes
    kind = "a character device" if make == "device" else "a FIFO"
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert str(info.value) == f"{path}: cannot read the scene file (is {kind}, not a regular file)"


def test_a_scene_over_the_size_limit_is_refused_before_it_is_read(tmp_path, monkeypatch):
    monkeypatch.setattr(scene_file, "MAX_SCENE_BYTES", 100)
    path = write_scene(tmp_path / "scene.json", base())
    size = path.stat().st_size
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert str(info.value) == f"{path}: cannot read the scene file (is {size:,} bytes, more than the 100 allowed)"


def test_an_integer_too_large_for_a_float_is_named_as_such(tmp_path):
    path = write_scene(tmp_path / "scene.json", broken(put("camera", "fov_y_deg", "@X@")), {"X": "9" * 400})
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert_error(info.value, "camera.fov_y_deg", "is an integer too large to be a float: must be at most 1e+06 in "
                 "magnitude (the shader computes in float32)", source=str(path))


def test_a_long_value_is_cut_short_in_the_message():
    err = scene_error(broken(put("objects", 0, "mesh", "primitive", "x" * 1000)))
    assert err.rule == f"must be one of {PRIMITIVES}, not 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx... (1002 characters)"


def test_a_duplicate_name_among_many_objects_is_found(tmp_path):
    data = base()
    data["objects"] = [{"name": f"o{i}", "mesh": {"primitive": "cube"}} for i in range(MAX_OBJECTS - 1)]
    data["objects"].append({"name": "o123", "mesh": {"primitive": "cube"}})
    assert_error(scene_error(data), f"objects[{MAX_OBJECTS - 1}].name", "duplicate object name 'o123'")


def test_more_objects_than_a_scene_may_have_are_refused_before_they_are_parsed():
    data = base()
    data["objects"] = [{"name": "same", "mesh": {"primitive": "cube"}}] * (MAX_OBJECTS + 1)  # duplicates: unparsed
    assert_error(scene_error(data), "objects", f"{MAX_OBJECTS + 1:,} objects, more than the {MAX_OBJECTS:,} a scene "
                 "may have (MAX_OBJECTS): use fewer objects")


@pytest.mark.parametrize(("params", "where"), [
    ({"primitive": "plane", "divisions": 4096}, "the plane primitive: 16,785,409 vertices and 33,554,432 triangles"),
    ({"primitive": "sphere", "segments": 4096, "rings": 4096}, "the sphere primitive: 16,785,409 vertices"),
])
def test_a_primitive_over_the_memory_budget_is_refused_before_it_is_built(params, where):
    err = scene_error(broken(put("objects", 0, "mesh", params)))
    assert err.where == "objects[0].mesh"
    assert err.rule.startswith(where) and "more than the 1 GiB a mesh may (MAX_MESH_BYTES)" in err.rule


def test_a_primitive_size_too_small_for_float32():
    err = scene_error(broken(put("objects", 0, "mesh", "radius", 1e-300)))
    assert_error(err, "objects[0].mesh.radius", "must be at least 1e-06 (float32 would lose it)")


@pytest.mark.parametrize(("name", "content", "rule"), [
    ("mesh.ply", b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                 b"element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
                 b"3 0 1 2147483647\n", "face 0 refers to vertex 2147483647 of 3"),
    ("mesh.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
     "line 4: a face refers to index 0 (OBJ indices count from 1, or back from -1): 'f 0 1 2'"),
    ("mesh.obj", b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "no triangle has a non-zero area (of 1)"),
])
def test_what_is_wrong_in_a_mesh_file_names_the_scene_field_and_the_mesh_file(tmp_path, name, content, rule):
    (tmp_path / name).write_bytes(content)
    path = write_scene(tmp_path / "scene.json", _file_mesh_scene(name))
    with pytest.raises(SceneError) as info:
        load_scene(path)
    assert info.value.source == str(path) and info.value.where == "objects[0].mesh.file"
    assert str((tmp_path / name).resolve()) in info.value.rule and info.value.rule.endswith(rule)


def test_a_mesh_file_that_is_a_fifo_is_refused_without_opening_it(tmp_path):
    os.mkfifo(tmp_path / "mesh.obj")
    err = scene_error(_file_mesh_scene("mesh.obj"), tmp_path)
    assert_error(err, "objects[0].mesh.file",
                 f"{(tmp_path / 'mesh.obj').resolve()}: cannot read mesh (is a FIFO, not a regular file)")
