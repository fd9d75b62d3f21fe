"""The ``pygl-lighting`` command: ``pygl_lighting.cli.main(argv)`` in process, and
``python -m pygl_lighting`` as a subprocess (cwd = a temporary folder).

User errors must come out as exactly one ``pygl-lighting: error: ...`` line on stderr, exit status
2, no traceback. Rendering goes through OpenGL (EGL, Mesa llvmpipe); images are kept small.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import pygl_lighting
from pygl_lighting.cli import COMMANDS, main
from pygl_lighting.scene_file import load_scene
from pygl_lighting.verdict import to_rgba8

REPO = Path(__file__).resolve().parents[1]
PREFIX = "pygl-lighting: error: "

SCENE = {
    "format": "pygl_lighting/scene",
    "version": 1,
    "camera": {"eye": [0, 0, 4], "target": [0, 0, 0]},
    "background": [0.1, 0.2, 0.3],
    "lights": [{"type": "directional", "to_light": [0, 1, 1]},
               {"type": "positional", "position": [1, 1, 2], "attenuation": [1, 0, 0]}],
    "objects": [{"name": "ball", "mesh": {"primitive": "sphere", "segments": 24, "rings": 12}}],
}


def run_cli(*args: str, cwd: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), *filter(None, [env.get("PYTHONPATH")])])
    return subprocess.run([sys.executable, "-m", "pygl_lighting", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=timeout)


def write_scene(path: Path, data: dict) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def bad_scene(tmp_path: Path) -> Path:
    data = json.loads(json.dumps(SCENE))
    data["lights"][1]["attenuation"] = [0, 0, 0]
    return write_scene(tmp_path / "bad.json", data)


def assert_one_error_line(stderr: str, *fragments: str) -> str:
    lines = stderr.splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith(PREFIX), stderr
    assert "Traceback" not in stderr
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
    return lines[0]


# --------------------------------------------------------------------------------------------
# Scene errors: one line, exit 2, no traceback; in process and as a subprocess.

ATTENUATION = "lights[1].attenuation: coefficients must be finite and >= 0, not all zero"


@pytest.mark.parametrize("command", ["render", "check"])
def test_bad_scene_subprocess(tmp_path, command):
    scene = bad_scene(tmp_path)
    extra = ["-o", "out.png"] if command == "render" else []
    result = run_cli(command, "bad.json", *extra, "--size", "32x24", cwd=tmp_path)
    assert result.returncode == 2
    line = assert_one_error_line(result.stderr, "bad.json", ATTENUATION)
    assert line == f"{PREFIX}bad.json: {ATTENUATION}"
    assert result.stdout == ""
    assert not (tmp_path / "out.png").exists()
    assert scene.exists()


@pytest.mark.parametrize("command", ["render", "check"])
def test_bad_scene_main(tmp_path, capsys, command):
    scene = bad_scene(tmp_path)
    extra = ["-o", str(tmp_path / "out.png")] if command == "render" else []
    assert main([command, str(scene), *extra, "--size", "32x24"]) == 2
    captured = capsys.readouterr()
    line = assert_one_error_line(captured.err, str(scene), ATTENUATION)
    assert line == f"{PREFIX}{scene}: {ATTENUATION}"
    assert captured.out == ""
    assert not (tmp_path / "out.png").exists()


@pytest.mark.parametrize("command", ["render", "check"])
def test_missing_scene_file(tmp_path, command):
    extra = ["-o", "out.png"] if command == "render" else []
    result = run_cli(command, "no_such_scene.json", *extra, "--size", "32x24", cwd=tmp_path)
    assert result.returncode == 2
    line = assert_one_error_line(result.stderr, "no_such_scene.json", "scene file not found")
    assert line == f"{PREFIX}no_such_scene.json: scene file not found"
    assert not (tmp_path / "out.png").exists()


def test_missing_scene_file_main(tmp_path, capsys):
    missing = tmp_path / "missing.json"
    assert main(["check", str(missing), "--size", "16x16"]) == 2
    assert_one_error_line(capsys.readouterr().err, str(missing), "scene file not found")


def test_invalid_json_scene(tmp_path):
    (tmp_path / "broken.json").write_text('{"format": "pygl_lighting/scene",,}', encoding="utf-8")
    result = run_cli("check", "broken.json", "--size", "16x16", cwd=tmp_path)
    assert result.returncode == 2
    assert_one_error_line(result.stderr, "broken.json", "line 1, column 34: invalid JSON")


def test_missing_mesh_file(tmp_path):
    data = json.loads(json.dumps(SCENE))
    data["objects"][0]["mesh"] = {"file": "meshes/bunny.obj"}
    write_scene(tmp_path / "scenes" / "scene.json", data)
    result = run_cli("render", "scenes/scene.json", "-o", "out.png", "--size", "32x24", cwd=tmp_path)
    assert result.returncode == 2
    expected = (tmp_path / "scenes" / "meshes" / "bunny.obj").resolve()
    assert_one_error_line(result.stderr, "scenes/scene.json", f"objects[0].mesh.file: mesh file not found: {expected}")
    assert not (tmp_path / "out.png").exists()


def test_unreadable_mesh_file(tmp_path):
    data = json.loads(json.dumps(SCENE))
    data["objects"][0]["mesh"] = {"file": "garbage.obj"}
    write_scene(tmp_path / "scene.json", data)
    (tmp_path / "garbage.obj").write_text("this is not a mesh\n", encoding="utf-8")
    result = run_cli("render", "scene.json", "-o", "out.png", "--size", "32x24", cwd=tmp_path)
    assert result.returncode == 2
    assert_one_error_line(result.stderr, "garbage.obj")
    assert not (tmp_path / "out.png").exists()


# --------------------------------------------------------------------------------------------
# Command-line values.


@pytest.mark.parametrize(
    ("size", "message"),
    [
        pytest.param("0x10", "width and height must be in [1, 8192], not '0x10'", id="zero-width"),
        pytest.param("10x0", "width and height must be in [1, 8192], not '10x0'", id="zero-height"),
        pytest.param("8193x10", "width and height must be in [1, 8192], not '8193x10'", id="too-wide"),
        pytest.param("abc", "expected WIDTHxHEIGHT, e.g. 960x540, not 'abc'", id="abc"),
        pytest.param("64", "expected WIDTHxHEIGHT, e.g. 960x540, not '64'", id="one-number"),
        pytest.param("64x48x2", "expected WIDTHxHEIGHT, e.g. 960x540, not '64x48x2'", id="three-numbers"),
        pytest.param("-4x4", "width and height must be in [1, 8192], not '-4x4'", id="negative"),
    ],
)
@pytest.mark.parametrize("command", ["render", "check"])
def test_bad_size_is_an_argparse_error(tmp_path, capsys, command, size, message):
    extra = ["-o", str(tmp_path / "out.png")] if command == "render" else []
    with pytest.raises(SystemExit) as info:
        main([command, *extra, f"--size={size}"])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert "usage: pygl-lighting" in err
    assert f"argument --size: {message}" in err
    assert "Traceback" not in err
    assert not (tmp_path / "out.png").exists()


@pytest.mark.parametrize("size", ["0x10", "abc"])
def test_bad_size_subprocess(tmp_path, size):
    result = run_cli("render", "-o", "out.png", "--size", size, cwd=tmp_path)
    assert result.returncode == 2
    assert "argument --size" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "out.png").exists()


def test_output_must_be_png(tmp_path):
    result = run_cli("render", "-o", "out.jpg", "--size", "32x24", cwd=tmp_path)
    assert result.returncode == 2
    line = assert_one_error_line(result.stderr, "out.jpg", ".png")
    assert line == f"{PREFIX}-o: out.jpg: the file name must end in .png"
    assert not (tmp_path / "out.jpg").exists()
    assert result.stdout == ""


def test_output_png_suffix_is_case_insensitive_but_npy_is_checked(tmp_path, capsys):
    assert main(["render", "-o", str(tmp_path / "a.PNG"), "--float", str(tmp_path / "a.txt"), "--size", "8x8"]) == 2
    line = assert_one_error_line(capsys.readouterr().err, "--float", "a.txt")
    assert line.endswith("the file name must end in .npy or .tif or .tiff")
    assert not (tmp_path / "a.PNG").exists()


def test_output_that_is_a_directory(tmp_path, capsys):
    (tmp_path / "dir.png").mkdir()
    assert main(["render", "-o", str(tmp_path / "dir.png"), "--size", "8x8"]) == 2
    line = assert_one_error_line(capsys.readouterr().err)
    assert line == f"{PREFIX}-o: {tmp_path / 'dir.png'}: is a directory"


def test_missing_output_option_is_an_argparse_error(tmp_path, capsys):
    with pytest.raises(SystemExit) as info:
        main(["render", "--size", "8x8"])
    assert info.value.code == 2
    assert "-o/--output" in capsys.readouterr().err


def test_no_command_is_an_argparse_error(capsys):
    with pytest.raises(SystemExit) as info:
        main([])
    assert info.value.code == 2
    assert "usage: pygl-lighting" in capsys.readouterr().err


# Every tool that takes --size reads it with the one parser, pygl_lighting.arguments.parse_size.
SIZE_TOOLS = {
    "cli": ["-m", "pygl_lighting", "render", "-o", "out.png"],
    "lab": ["-m", "pygl_lighting", "lab"],
    "bench_frame": [str(REPO / "benchmarks" / "bench_frame.py")],
    "shader_ab": [str(REPO / "benchmarks" / "shader_ab.py"), str(REPO / "shaders"), str(REPO / "shaders")],
}


@pytest.mark.parametrize(
    ("size", "message"),
    [
        ("200", "expected WIDTHxHEIGHT, e.g. 960x540, not '200'"),
        ("10x10x10", "expected WIDTHxHEIGHT, e.g. 960x540, not '10x10x10'"),
        ("0x10", "width and height must be in [1, 8192], not '0x10'"),
    ],
)
@pytest.mark.parametrize("tool", SIZE_TOOLS)
def test_every_tool_reads_sizes_with_the_one_parser(tmp_path, tool, size, message):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), *filter(None, [env.get("PYTHONPATH")])])
    result = subprocess.run([sys.executable, *SIZE_TOOLS[tool], "--size", size], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2, result.stdout + result.stderr
    assert "Traceback" not in result.stderr
    assert f"error: argument --size: {message}" in result.stderr.splitlines()[-1], result.stderr
    assert not (tmp_path / "out.png").exists()


def test_version(capsys):
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0
    assert capsys.readouterr().out == f"pygl-lighting {pygl_lighting.__version__}\n"


@pytest.mark.parametrize("command", [None, *COMMANDS])
def test_help_is_plain_text(capsys, command):
    with pytest.raises(SystemExit) as info:
        main(["--help"] if command is None else [command, "--help"])
    assert info.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith("usage: pygl-lighting")
    for markup in ("``", ":func:", ":class:", ":mod:", "**"):
        assert markup not in out, (markup, out)


def test_output_under_a_file_is_a_clear_error(tmp_path):
    (tmp_path / "afile").write_text("not a folder\n", encoding="utf-8")
    result = run_cli("render", "-o", "afile/out.png", "--size", "8x8", cwd=tmp_path)
    assert result.returncode == 2
    assert_one_error_line(result.stderr, "afile")


# --------------------------------------------------------------------------------------------
# Rendering.


def test_render_creates_folders_and_writes_rgba_png(tmp_path):
    result = run_cli("render", "-o", "sub/dir/out.png", "--size", "64x48", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    out = tmp_path / "sub" / "dir" / "out.png"
    assert result.stdout.splitlines() == [f"wrote {Path('sub/dir/out.png')}"]
    with Image.open(out) as image:
        assert image.format == "PNG"
        assert image.mode == "RGBA"
        assert image.size == (64, 48)
        pixels = np.asarray(image)
    assert pixels.shape == (48, 64, 4) and pixels.dtype == np.uint8
    background = to_rgba8(np.asarray(load_scene().background))
    is_background = (pixels == background).all(axis=-1)
    centre = is_background[16:32, 24:40]
    assert not centre.all(), "the centre of the default scene shows only background"
    assert is_background.any(), "some of the default scene's view is empty"
    assert (pixels[..., 3] == 255).all()  # every material and the background are opaque


def test_render_float_output(tmp_path):
    result = run_cli("render", "-o", "out.png", "--float", "x.npy", "--size", "64x48", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines() == ["wrote out.png", "wrote x.npy"]
    image = np.load(tmp_path / "x.npy")
    assert image.dtype == np.float32
    assert image.shape == (48, 64, 4)
    assert np.isfinite(image).all()
    assert image.min() >= 0.0 and image.max() <= 1.0
    with Image.open(tmp_path / "out.png") as png:
        rgba8 = np.asarray(png).astype(np.int16)
    # The float and the 8-bit render are the same picture, up to 1 LSB of rounding.
    assert np.abs(to_rgba8(image).astype(np.int16) - rgba8).max() <= 1
    assert image[..., :3].std() > 0.01  # not a flat image


def test_render_twice_says_it_replaced_the_file(tmp_path):
    first = run_cli("render", "-o", "out.png", "--size", "32x24", cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    assert first.stdout.strip() == "wrote out.png"
    assert "replaced" not in first.stdout
    second = run_cli("render", "-o", "out.png", "--size", "48x32", cwd=tmp_path)
    assert second.returncode == 0, second.stderr
    assert second.stdout.strip() == "wrote out.png (replaced the existing file)"
    with Image.open(tmp_path / "out.png") as image:
        assert image.size == (48, 32)


def test_render_a_scene_file_in_process(tmp_path, capsys):
    scene = write_scene(tmp_path / "scene.json", SCENE)
    out = tmp_path / "ball.png"
    assert main(["render", str(scene), "-o", str(out), "--size", "40x30"]) == 0
    assert capsys.readouterr().out.strip() == f"wrote {out}"
    with Image.open(out) as image:
        pixels = np.asarray(image)
    assert pixels.shape == (30, 40, 4)
    background = to_rgba8(np.asarray([0.1, 0.2, 0.3, 1.0]))
    assert (pixels[0, 0] == background).all()  # a corner misses the ball
    assert not (pixels[15, 20] == background).all()  # the centre hits it


def test_check_passes_on_the_default_scene(tmp_path):
    result = run_cli("check", "--size", "96x64", cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = result.stdout.splitlines()
    assert "PASS" in lines
    assert "FAIL" not in lines
    assert any(line.startswith("max abs error") for line in lines)
    assert any(line.startswith("renderer") and "96x64" in line for line in lines)
    assert "Traceback" not in result.stderr


def test_check_a_scene_file(tmp_path):
    write_scene(tmp_path / "scene.json", SCENE)
    result = run_cli("check", "scene.json", "--size", "48x32", cwd=tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].split() == ["scene", "scene.json"]
    assert lines[-1] == "PASS"
    assert any(line.startswith("max abs error") for line in lines)


def test_check_exits_1_when_the_render_is_off(monkeypatch, capsys):
    import pygl_lighting.verify as verify

    exact = verify.reference_image
    monkeypatch.setattr(verify, "reference_image", lambda scene, ids: exact(scene, ids) + 0.01)
    assert main(["check", "--size", "48x32"]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out and "max abs error" in out


def test_check_says_what_culling_skipped(tmp_path, capsys):
    """A far, strongly attenuated lamp is skipped by default and kept with --light-epsilon 0; both
    renders pass the oracle of every light."""
    far = {"type": "positional", "position": [3000.0, 1.0, 0.0], "attenuation": [1.0, 0.0, 50.0]}
    scene = write_scene(tmp_path / "scene.json", {**SCENE, "lights": [*SCENE["lights"], far]})
    for epsilon, skipped in (("1e-7", 1), ("0", 0)):
        assert main(["check", str(scene), "--size", "48x32", "--light-epsilon", epsilon]) == 0
        lines = capsys.readouterr().out.splitlines()
        culling = next(line for line in lines if line.startswith("culling"))
        assert f"skipped {skipped} of " in culling, culling


@pytest.mark.parametrize("value", ["-1", "2", "lots", "nan"])
def test_a_bad_light_epsilon_is_a_usage_error(capsys, value):
    with pytest.raises(SystemExit) as exit_:
        main(["check", "--light-epsilon", value])
    assert exit_.value.code == 2
    assert "--light-epsilon" in capsys.readouterr().err


@pytest.mark.parametrize(("command", "why"), [("gallery", "gallery's attenuation plot"),
                                              ("tradeoff", "tradeoff's plot (tradeoff.png)"),
                                              ("bench", "bench's chart (bench.png)")])
def test_a_plot_without_the_plots_extra_is_one_line_before_any_work(tmp_path, capsys, monkeypatch, command, why):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # as if not installed: find_spec gives None
    assert main([command, "-o", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err == (f"{PREFIX}{why} needs matplotlib, which is not installed: "
                                       "pip install 'pygl_lighting[plots]'\n")
    assert not (tmp_path / "out").exists()
