"""A non-editable install (a built wheel) carries the shader pack, the default scene, the
gallery's mesh and map, the example scenes with the files they read and the example hosts, the
bench set and the lab."""

from __future__ import annotations

import json
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import pygl_lighting
from pygl_lighting.errors import ShaderError
from pygl_lighting.shipped import regenerate

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out), str(ROOT)],
                   check=True, timeout=300)
    (path,) = out.glob("pygl_lighting-*.whl")
    return path


def test_wheel_contains_the_shaders_and_default_scene(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    shaders = [p for p in (ROOT / "shaders").rglob("*") if p.is_file()]
    assert any(p.parent.name == "src" for p in shaders)
    for shader in shaders:
        assert f"pygl_lighting/shaders/{shader.relative_to(ROOT / 'shaders').as_posix()}" in names
    for data in ("default_scene.json", "coloured_sphere.ply", "checker.png"):
        assert f"pygl_lighting/data/{data}" in names


def test_wheel_contains_the_examples_and_the_files_they_read(wheel):
    archive = zipfile.ZipFile(wheel)
    examples = sorted(p.relative_to(ROOT / "examples").as_posix() for p in (ROOT / "examples").rglob("*")
                      if p.is_file())  # hosts/ too
    assert {"checker.png", "coloured_sphere.ply"} < set(examples) and len(examples) > 3
    for name in examples:  # real files, also where the source tree links them to pygl_lighting/data
        assert archive.read(f"pygl_lighting/examples/{name}") == (ROOT / "examples" / name).read_bytes(), name


def test_wheel_version_is_the_package_version(wheel):
    assert wheel.name.startswith(f"pygl_lighting-{pygl_lighting.__version__}-")


@pytest.fixture(scope="module")
def installed(wheel, tmp_path_factory) -> Path:
    """The wheel installed (non-editable) into a folder of its own."""
    target = tmp_path_factory.mktemp("site")
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)],
                   check=True, timeout=300)
    return target


def _run_installed(target: Path, args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    """``python args`` outside the source tree, with the installed copy first on the path."""
    return subprocess.run([sys.executable, *args], cwd=cwd, capture_output=True, text=True,
                          env={"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"}, timeout=300)


def test_installed_package_finds_its_shaders_and_renders(installed, tmp_path):
    target = installed
    probe = (
        "import pygl_lighting, pygl_lighting.shaders as s, sys;"
        "print(pygl_lighting.__file__); print(s.shader_dir());"
        "from pygl_lighting.cli import main;"
        "main(['gallery', '-o', 'gallery', '--size', '32x24']) == 0 or sys.exit('gallery failed');"
        "main(['examples', '-o', 'examples']) == 0 or sys.exit('examples failed');"
        "main(['check', 'examples/lecture_material_sources.json', '--size', '64x40']) == 0"
        " or sys.exit('example failed');"
        "sys.exit(main(['check', '--size', '64x48']))"
    )
    result = _run_installed(target, ["-c", probe], tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    package_file, shader_dir = result.stdout.splitlines()[:2]
    assert Path(package_file).is_relative_to(target) and Path(shader_dir).is_relative_to(target)
    assert result.stdout.count("PASS") == 2
    assert (tmp_path / "gallery" / "panels" / "18_material_per_vertex.png").is_file()  # the shipped PLY was read


@pytest.mark.parametrize("module", ["pygl_lighting.shaders", "pygl_lighting.interface"])
def test_the_generators_refuse_to_write_into_an_installed_package(installed, tmp_path, module):
    """They rewrite repository files: from an install they say so in one line, exit 2, write nothing."""
    package = installed / "pygl_lighting"
    before = {p: p.stat().st_mtime_ns for p in package.rglob("*") if p.is_file()}
    result = _run_installed(installed, ["-m", module], tmp_path)
    assert result.returncode == 2 and not result.stdout, result.stdout + result.stderr
    assert result.stderr == (f"python -m {module}: error: {installed}: not a pygl_lighting checkout (expected "
                             "pyproject.toml and shaders/src there); this rewrites the repository's files: run it "
                             "with a clone's pygl_lighting imported\n")
    assert {p: p.stat().st_mtime_ns for p in package.rglob("*") if p.is_file()} == before


def test_the_generators_write_into_this_checkout_and_report_a_bad_source(capsys):
    written: list[Path] = []
    assert regenerate("pygl_lighting.shaders", written.append) == 0 and written == [ROOT]

    def bad_source(checkout: Path) -> None:
        raise ShaderError(f"{checkout / 'shaders'}/src/x.vert:1: the first line must be the #version directive")

    assert regenerate("pygl_lighting.shaders", bad_source) == 2
    assert capsys.readouterr().err == (f"python -m pygl_lighting.shaders: error: {ROOT}/shaders/src/x.vert:1: "
                                       "the first line must be the #version directive\n")


def test_installed_package_has_the_bench_set_the_hosts_and_the_lab(installed, tmp_path):
    """`bench` without scenes, `examples` with the hosts and `lab` work from a wheel, not only a checkout."""
    probe = (
        "import sys; from pygl_lighting.bench.scenes import SET_FILE, load_set;"
        "print(SET_FILE); print(len(load_set(size=(8, 8))));"
        "from pygl_lighting.cli import main;"
        "main(['examples', '-o', 'examples']) == 0 or sys.exit('examples failed');"
        "main(['lab', '--help'])"
    )
    result = _run_installed(installed, ["-c", probe], tmp_path)
    assert result.returncode == 0, result.stdout + result.stderr
    set_file, count = result.stdout.splitlines()[:2]
    shipped_set = json.loads((ROOT / "benchmarks" / "scenes" / "set.json").read_text(encoding="utf-8"))
    assert Path(set_file).is_relative_to(installed) and int(count) == len(shipped_set["scenes"])
    assert (tmp_path / "examples" / "hosts" / "glfw_host.c").is_file()
    assert "usage: pygl-lighting lab" in result.stdout
