"""The whole scene's limits: scenes within every per-mesh limit but too large together are refused
with one line naming the total and the limit (exit 2) before any mesh is built; a shared mesh's
bytes count once, its triangles per object; long jobs say how far they have come."""

from __future__ import annotations

import json

import pytest

from pygl_lighting import progress
from pygl_lighting.cli import main
from pygl_lighting.errors import SceneError
from pygl_lighting.geometry import build_mesh
from pygl_lighting.scene_file import parse_scene
from pygl_lighting.scene_size import MAX_MESH_BUILD_BYTES, MAX_OBJECTS, MAX_TRIANGLES, check_scene_size
from pygl_lighting.tradeoff.cache import CACHE_ENV

from .test_cli import assert_one_error_line


def scene(meshes: list[dict]) -> dict:
    """A scene of one object per mesh, side by side."""
    return {"format": "pygl_lighting/scene", "version": 1, "camera": {"eye": [0, 0, 6], "target": [0, 0, 0]},
            "lights": [{"type": "directional", "to_light": [0.3, 0.4, 1]}],
            "objects": [{"name": f"o{i}", "mesh": mesh, "transform": {"translate": [i % 3 - 1, 0, -(i // 3)]}}
                        for i, mesh in enumerate(meshes)]}


def sphere(segments: int, rings: int) -> dict:
    return {"primitive": "sphere", "segments": segments, "rings": rings}


# The scenes: each mesh within MAX_MESH_BYTES, the scene not.
TOO_LARGE = {
    "100,000 cubes": ([{"primitive": "cube", "size": 0.01 + i * 1e-6} for i in range(100_000)],
                      f"objects: 100,000 objects, more than the {MAX_OBJECTS:,} a scene may have (MAX_OBJECTS)"),
    "8 distinct spheres of 2000x2000": ([sphere(2000, 2000 - i) for i in range(8)],
                                        "the scene's 8 distinct meshes take about 6.5 GiB to build, more than the "
                                        "2 GiB a scene's meshes may together (MAX_MESH_BUILD_BYTES)"),
    "50 objects sharing one sphere of 2000x2000": ([sphere(2000, 2000)] * 50,
                                                   "the scene has 399,800,000 triangles drawn (each object draws all "
                                                   f"of its mesh's), more than the {MAX_TRIANGLES:,} a scene may"),
    "6 planes of 1500 divisions": ([{"primitive": "plane", "divisions": 1500 + i} for i in range(6)],
                                   "the scene's 6 distinct meshes take about 2.8 GiB to build"),
}


@pytest.mark.parametrize(("meshes", "message"), TOO_LARGE.values(), ids=TOO_LARGE.keys())
def test_a_scene_too_large_together_is_refused_before_any_mesh_is_built(tmp_path, capsys, meshes, message):
    path = tmp_path / "big.json"
    path.write_text(json.dumps(scene(meshes), separators=(",", ":")))
    build_mesh.cache_clear()
    assert main(["render", str(path), "--size", "16x16", "-o", str(tmp_path / "out.png")]) == 2
    assert_one_error_line(capsys.readouterr().err, f"{path}: objects: ", message)
    assert build_mesh.cache_info().currsize == 0
    assert not (tmp_path / "out.png").exists()


def test_a_shared_mesh_costs_its_bytes_once_and_its_triangles_per_object():
    big = sphere(2000, 1000)  # about 440 MB to build, 3,996,000 triangles
    shared = check_scene_size(parse_scene(scene([big] * 3)))
    assert (shared.objects, shared.meshes, shared.triangles) == (3, 1, 3 * 3_996_000)
    assert shared.build_bytes < MAX_MESH_BUILD_BYTES < 5 * shared.build_bytes
    with pytest.raises(SceneError, match=r"^<memory>: objects: the scene's 5 distinct meshes take about 2\.\d GiB"):
        check_scene_size(parse_scene(scene([sphere(2000, 1000 + i) for i in range(5)])))
    with pytest.raises(SceneError, match=r"^<memory>: objects: the scene has 19,980,000 triangles drawn"):
        check_scene_size(parse_scene(scene([big] * 5)))


def test_a_mesh_files_triangles_count_once_built(tmp_path):
    (tmp_path / "quad.obj").write_text("v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nf 1 2 3\nf 1 3 4\n")
    data = scene([{"file": "quad.obj"}] * 4)
    assert check_scene_size(parse_scene(data, base_dir=tmp_path)).triangles == 8


def test_long_jobs_say_how_far_they_have_come(tmp_path, capsys, monkeypatch):
    path = tmp_path / "cubes.json"
    path.write_text(json.dumps(scene([{"primitive": "cube"}] * 3)))
    argv = ["check", str(path), "--size", "16x16"]
    assert main(argv) == 0
    assert capsys.readouterr().err == ""  # stderr is no terminal here: nothing unasked for
    monkeypatch.setenv(progress.PROGRESS_ENV, "1")
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "cache"))
    monkeypatch.setattr(progress, "DELAY", 0.0)
    monkeypatch.setattr(progress, "INTERVAL", 0.0)
    assert main(argv) == 0
    lines = capsys.readouterr().err.splitlines()
    for stage in ("planning the draws", "uploading the meshes", "the oracle"):
        assert any(line.startswith(f"pygl-lighting: {stage}: ") and " of 3 objects (" in line for line in lines), lines
    assert main(["render", str(path), "--size", "16x16", "--budget", "1lsb", "-o", str(tmp_path / "o.png")]) == 0
    assert "pygl-lighting: measuring the budget: 0 of 3 frequencies (" in capsys.readouterr().err


def test_progress_waits_for_the_delay(monkeypatch, capsys):
    monkeypatch.setenv(progress.PROGRESS_ENV, "1")
    progress.start()
    progress.report("a stage", 1, 2, "steps")
    progress.stop()
    assert capsys.readouterr().err == ""
