"""``pygl-lighting examples -o DIR``: the shipped example scenes, with the mesh and map they read,
copied where a user can render them, and the example hosts (``hosts/``) that draw an export; files
already there are never replaced without --force."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pygl_lighting.cli import main
from pygl_lighting.scene_file import load_scene
from pygl_lighting.shipped import shipped_dir

REPO = Path(__file__).resolve().parents[1]
PREFIX = "pygl-lighting: error: "
SHIPPED = sorted(path.relative_to(REPO / "examples").as_posix() for path in (REPO / "examples").rglob("*")
                 if path.is_file())


def files_named(value: object) -> list[str]:
    """The mesh files and maps a scene's JSON names, at any depth."""
    if isinstance(value, dict):
        named = [item for key, item in value.items() if key in ("file", "map") and isinstance(item, str)]
        return named + [name for item in value.values() for name in files_named(item)]
    if isinstance(value, list):
        return [name for item in value for name in files_named(item)]
    return []


def test_the_examples_read_only_files_beside_them():
    """What makes a copied folder work: every file a scene names is in examples/ itself."""
    assert shipped_dir("examples") == REPO / "examples"
    named = set()
    for scene_file in (REPO / "examples").glob("*.json"):
        for name in files_named(json.loads(scene_file.read_text(encoding="utf-8"))):
            assert Path(name).name == name and (REPO / "examples" / name).is_file(), (scene_file.name, name)
            named.add(name)
    assert named == {"checker.png", "coloured_sphere.ply", "lace.png"}


def test_copies_every_example_and_the_files_they_read(tmp_path, capsys):
    out = tmp_path / "new" / "examples"
    assert main(["examples", "-o", str(out)]) == 0
    assert sorted(path.relative_to(out).as_posix() for path in out.rglob("*") if path.is_file()) == SHIPPED
    assert {"hosts/moderngl_host.py", "hosts/glfw_host.c", "hosts/webgl2_minimal.html"} < set(SHIPPED)
    for name in SHIPPED:
        copied = out / name
        assert not copied.is_symlink() and copied.read_bytes() == (REPO / "examples" / name).read_bytes()
    lines = capsys.readouterr().out.splitlines()
    assert lines == [f"wrote {out / name}" for name in SHIPPED]
    for scene_file in out.glob("*.json"):  # they load from the copy: their meshes and maps came along
        load_scene(scene_file)


def test_refuses_to_replace_existing_files_and_copies_nothing(tmp_path, capsys):
    (tmp_path / "gl21_spotlights.json").write_text("mine\n", encoding="utf-8")
    (tmp_path / "notes.txt").write_text("also mine\n", encoding="utf-8")
    assert main(["examples", "-o", str(tmp_path)]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err == (f"{PREFIX}-o: {tmp_path}: already holds gl21_spotlights.json; nothing was copied "
                            "(--force replaces them)\n")
    assert sorted(path.name for path in tmp_path.iterdir()) == ["gl21_spotlights.json", "notes.txt"]
    assert (tmp_path / "gl21_spotlights.json").read_text(encoding="utf-8") == "mine\n"


def test_force_replaces_them_and_says_so(tmp_path, capsys):
    (tmp_path / "gl21_spotlights.json").write_text("mine\n", encoding="utf-8")
    (tmp_path / "notes.txt").write_text("also mine\n", encoding="utf-8")
    assert main(["examples", "-o", str(tmp_path), "--force"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert f"wrote {tmp_path / 'gl21_spotlights.json'} (replaced the existing file)" in lines
    assert sum("replaced" in line for line in lines) == 1
    assert (tmp_path / "gl21_spotlights.json").read_bytes() == (REPO / "examples" / "gl21_spotlights.json").read_bytes()
    assert (tmp_path / "notes.txt").read_text(encoding="utf-8") == "also mine\n"


def test_output_that_is_a_file(tmp_path, capsys):
    (tmp_path / "afile").write_text("x\n", encoding="utf-8")
    assert main(["examples", "-o", str(tmp_path / "afile")]) == 2
    assert capsys.readouterr().err == f"{PREFIX}-o: {tmp_path / 'afile'}: is not a folder\n"


def test_output_is_required(capsys):
    with pytest.raises(SystemExit) as info:
        main(["examples"])
    assert info.value.code == 2
    assert "-o/--output" in capsys.readouterr().err


def test_the_example_lace_map_is_what_the_test_assets_make(tmp_path):
    """examples/lace.png (gl21_two_sided.json's modulating map: texels with alpha below 1, so that
    a texture environment modulating RGB only fails check) was written by tests/assets.py."""
    from PIL import Image

    from . import assets

    made = assets.checker_image(tmp_path / "lace.png", 4, 4, (240, 232, 214, 255), (150, 70, 40, 96))
    with Image.open(made) as ours, Image.open(REPO / "examples" / "lace.png") as shipped:
        assert shipped.mode == "RGBA" and np.array_equal(np.asarray(ours), np.asarray(shipped))
        assert np.asarray(shipped)[..., 3].min() < 255
