"""``pygl-lighting bench`` end to end on tiny scenes: the files it writes, their schema, the peers'
image checks, and its one-line errors. Nothing here is timed: the bench measures, tests check."""

from __future__ import annotations

import importlib.util
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pygl_lighting.bench import family
from pygl_lighting.bench.cases import select_cases
from pygl_lighting.bench.images import image_difference
from pygl_lighting.bench.scenes import DEFAULT_SIZE, load_set
from pygl_lighting.cli import main
from pygl_lighting.errors import PglError
from pygl_lighting.geometry import build_mesh
from pygl_lighting.scene_file import load_scene

HAVE_VTK = importlib.util.find_spec("vtk") is not None
ROUNDS, FRAMES = 1, 2
# Within what every peer can express: one colour per light, no light ambient, unclamped attenuation.
SCENE = {
    "format": "pygl_lighting/scene", "version": 1,
    "camera": {"eye": [0, 0.5, 3], "target": [0, 0, 0], "near": 0.5, "far": 10},
    "global_ambient": [0.1, 0.1, 0.1], "attenuation": "unclamped", "background": [0.05, 0.05, 0.1, 1],
    "lights": [{"type": "directional", "to_light": [-0.5, 1, 0.8],
                "diffuse": [0.8, 0.8, 0.7], "specular": [0.8, 0.8, 0.7]},
               {"type": "positional", "position": [1.5, 0.5, 1.5], "attenuation": [1, 0.2, 0.1],
                "diffuse": [0.3, 0.5, 0.9], "specular": [0.3, 0.5, 0.9]}],
    "objects": [{"name": "ball", "mesh": {"primitive": "sphere", "segments": 32, "rings": 16},
                 "material": {"ambient": [0.7, 0.2, 0.1], "diffuse": [0.7, 0.2, 0.1], "specular": [0.8, 0.8, 0.8],
                              "shininess": 30}}],
}
CASE_KEYS = {"scene", "case", "engine", "shading", "specular_model", "reproduces", "status", "reason", "image",
             "wall_ms", "cpu_ms", "ratio", "frames_ms"}


def bench(tmp_path: Path, scene: dict, capsys) -> tuple[dict, str]:
    """Run the bench with the peers on ``scene`` at 64x48; the JSON it wrote and its stdout."""
    path = tmp_path / "tiny.json"
    path.write_text(json.dumps(scene), encoding="utf-8")
    out = tmp_path / "out"
    status = main(["bench", str(path), "--size", "64x48", "--frames", str(FRAMES), "--rounds", str(ROUNDS),
                   "--peers", "-o", str(out)])
    assert status == 0
    assert (out / "bench.md").read_text(encoding="utf-8").startswith("# pygl-lighting bench")
    assert Image.open(out / "bench.png").size[0] > 0
    return json.loads((out / "bench.json").read_text(encoding="utf-8")), capsys.readouterr().out


def cases_by_name(data: dict) -> dict[str, dict]:
    return {case["case"]: case for case in data["cases"]}


def test_bench_runs_end_to_end_and_writes_its_files(tmp_path, capsys):
    data, stdout = bench(tmp_path, SCENE, capsys)
    assert (data["format"], data["version"]) == ("pygl_lighting/bench", 1)
    assert data["settings"] | {"frames": FRAMES, "rounds": ROUNDS, "peers": True} == data["settings"]
    machine = data["machine"]
    assert machine["cpu_count"] >= 1
    assert len(machine["load_average_before"]) == len(machine["load_average_after"]) == 3
    assert {"ours", "fixed-function", "fixed-function, OSMesa"} <= set(machine["renderers"])
    assert "(Compatibility Profile)" in machine["renderers"]["fixed-function"]
    assert machine["renderers"]["fixed-function"].endswith("via egl")
    triangles = len(build_mesh(load_scene(tmp_path / "tiny.json").objects[0].mesh).indices)
    assert data["scenes"] == [{"name": "tiny", "file": str(tmp_path / "tiny.json"), "size": [64, 48],
                               "triangles": triangles, "lights": 2}]
    cases = cases_by_name(data)
    expected = ["ours, per vertex", "GL fixed function", "GL fixed function, OSMesa", "ours, per fragment"]
    if HAVE_VTK:
        expected[4:] = ["VTK, Blinn-Phong", "ours, per fragment, Phong", "VTK, Phong"]
    else:
        assert "not installed" in data["unavailable"]["vtk"]
    assert list(cases) == expected
    for case in cases.values():
        assert set(case) == CASE_KEYS
        assert case["status"] == "timed", case
        assert len(case["frames_ms"]) == ROUNDS * FRAMES
        assert all(wall > 0 and cpu >= 0 for wall, cpu in case["frames_ms"])
        assert case["wall_ms"]["min"] <= case["wall_ms"]["median"]
        if case["reproduces"] is None:
            assert case["image"] is None and case["ratio"] is None
        else:
            assert case["image"]["max_abs_lsb"] <= 1 and case["image"]["coverage_difference"] == 0
            assert case["image"]["covered"] > 0.2 * 64 * 48
            assert case["ratio"]["wall"] > 0 and case["ratio"]["cpu"] > 0
    assert f"tiny: 64x48, {triangles} triangles, 2 lights" in stdout
    assert f"wrote {tmp_path / 'out' / 'bench.json'}" in stdout


def test_a_peer_whose_image_differs_is_flagged_and_not_timed(tmp_path, capsys):
    # The lecture's clamped attenuation, min(1, f), with a light close enough for f > 1: fixed-function
    # OpenGL has no clamp, so its image is brighter near the light.
    scene = json.loads(json.dumps(SCENE))
    scene["attenuation"] = "clamped"
    scene["lights"][1]["attenuation"] = [0.2, 0, 0]
    data, stdout = bench(tmp_path, scene, capsys)
    fixed = cases_by_name(data)["GL fixed function"]
    assert fixed["status"] == "image differs"
    assert fixed["image"]["max_abs_lsb"] > 1 and fixed["image"]["pixels_over_1_lsb"] > 0
    assert fixed["wall_ms"] is None and fixed["frames_ms"] == [] and fixed["ratio"] is None
    # The name column is as wide as the longest case name, which depends on whether VTK is installed.
    assert re.search(r"GL fixed function +image differs", stdout)
    assert "image differs" in (tmp_path / "out" / "bench.md").read_text(encoding="utf-8")


@pytest.mark.skipif(not HAVE_VTK, reason="VTK is in the bench extra")
def test_vtk_lights_a_two_sided_scene_as_ours_back_material_included(tmp_path, capsys):
    """A plane seen from below, two-sided with a back material: only its back faces show."""
    scene = json.loads(json.dumps(SCENE))
    scene |= {"two_sided": True, "camera": {"eye": [0.5, -3, 1.5], "target": [0, 0, 0], "near": 0.5, "far": 20}}
    scene["lights"][1]["position"] = [1, -2, 1]
    scene["objects"] = [{"name": "sheet", "mesh": {"primitive": "plane", "size": 3, "divisions": 6},
                         "transform": {"rotate_deg": [20, 0, 10]}, "material": {"diffuse": [0.8, 0.2, 0.2]},
                         "back_material": {"ambient": [0.1, 0.3, 0.1], "diffuse": [0.2, 0.8, 0.3],
                                           "specular": [0.6, 0.6, 0.6], "shininess": 12}}]
    data, _ = bench(tmp_path, scene, capsys)
    for name in ("VTK, Blinn-Phong", "VTK, Phong"):
        case = cases_by_name(data)[name]
        assert case["status"] == "timed" and case["image"]["max_abs_lsb"] <= 1, case


def test_the_shipped_set_has_the_issues_scenes_and_the_default_scene():
    scenes = {s.name: s for s in load_set()}
    assert len(scenes) >= 5
    assert scenes["default scene"].file is None and scenes["default scene"].size == DEFAULT_SIZE
    assert {(s.size, len(s.scene.lights)) for s in scenes.values()} >= {
        ((512, 512), 1), ((800, 600), 3), ((1920, 1080), 8)}
    assert any(any(light.attenuation != (1.0, 0.0, 0.0) for light in s.scene.lights) and len(s.scene.lights) == 8
               for s in scenes.values()), "the many-lights scene has attenuated lights"
    assert load_set(size=(64, 48))[0].size == (64, 48)


def test_our_phong_case_runs_only_beside_vtks():
    names = [c.name for c in select_cases({"ours", "fixed-function"})]
    assert names == ["ours, per vertex", "GL fixed function", "ours, per fragment"]
    assert "ours, per fragment, Phong" in [c.name for c in select_cases({"ours", "vtk"})]


@pytest.mark.parametrize("entry, message", [
    ({"name": "a", "file": "x.json"}, "scenes[0]: expected the keys name, file, size, not file, name"),
    ({"name": "a", "file": None, "size": "64"}, "scenes[0].size: expected WIDTHxHEIGHT"),
    ({"name": "", "file": None, "size": "64x48"}, "scenes[0].name: expected a non-empty string"),
    ({"name": "a", "file": "missing.json", "size": "64x48"}, "missing.json: scene file not found"),
])
def test_a_bad_benchmark_set_is_one_error_naming_the_field(tmp_path, entry, message):
    path = tmp_path / "set.json"
    path.write_text(json.dumps({"format": "pygl_lighting/bench-set", "version": 1, "scenes": [entry]}))
    with pytest.raises(PglError) as error:
        load_set(path)
    assert message in str(error.value) and str(path) in str(error.value)


def test_bench_errors_are_one_line_with_exit_status_2(tmp_path, capsys):
    assert main(["bench", str(tmp_path / "missing.json"), "-o", str(tmp_path / "out")]) == 2
    (tmp_path / "file").write_text("")
    assert main(["bench", "-o", str(tmp_path / "file")]) == 2
    assert main(["bench", "--family-count", "3", "-o", str(tmp_path / "out")]) == 2
    assert main(["bench", "--family", "x.json", "-o", str(tmp_path / "out")]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 4
    assert "missing.json: scene file not found" in lines[0]
    assert lines[1].endswith("-o: " + str(tmp_path / "file") + ": is not a folder")
    assert lines[2].endswith("--family-count: only with --family")
    assert lines[3].endswith("--family: give scene files or --family, not both")


def test_without_vtk_the_bench_says_so_in_one_line_and_runs_the_rest(tmp_path, capsys, monkeypatch):
    fake = tmp_path / "no_vtk" / "vtk"
    fake.mkdir(parents=True)
    (fake / "__init__.py").write_text("raise ImportError(\"No module named 'vtk'\", name='vtk')\n")
    monkeypatch.syspath_prepend(str(fake.parent))  # the renderers' processes inherit sys.path
    data, stdout = bench(tmp_path, SCENE, capsys)
    assert list(cases_by_name(data)) == ["ours, per vertex", "GL fixed function", "GL fixed function, OSMesa",
                                         "ours, per fragment"]
    why = "vtk is not installed; pip install 'pygl_lighting[bench]'"
    assert data["unavailable"] == {"vtk": why}
    assert [line for line in stdout.splitlines() if "VTK" in line] == [f"VTK: not run: {why}"]


def test_a_difference_counts_against_a_peer_off_the_objects_edges_only():
    background = (0.0, 0.0, 0.0, 1.0)
    objects = np.zeros((8, 8), np.int32)
    objects[2:7, 2:7] = 1  # a 5x5 square: its inner 3x3 is off the edges
    ours = np.zeros((8, 8, 4), np.uint8)
    ours[..., 3] = 255
    ours[objects == 1] = (200, 100, 50, 255)
    peer = ours.copy()
    peer[2, 2] = (0, 0, 0, 255)  # an edge pixel, background in the peer: coverage
    peer[4, 4, 0] += 1  # within 1 LSB
    difference = image_difference(ours, objects, peer, background)
    assert (difference.max_abs, difference.over_1_lsb, difference.edge_over_1_lsb) == (1, 0, 1)
    assert (difference.coverage, difference.covered, difference.matches) == (1, 25, True)
    peer[3, 4, 1] += 2
    assert not image_difference(ours, objects, peer, background).matches
    assert image_difference(ours, objects, peer, background).over_1_lsb == 1


def test_skips_time_ours_without_each_skip_and_match_its_image(tmp_path, capsys):
    """--skips adds ours with the skips turned off: the same image (within 1 LSB off edges), and a
    ratio that says what the skips save. A far lamp makes light culling skip something, an object
    behind the camera view culling."""
    far = {"type": "positional", "position": [3000.0, 1.0, 0.0], "attenuation": [1.0, 0.0, 50.0],
           "diffuse": [1, 1, 1], "specular": [1, 1, 1]}
    behind = {"name": "behind", "mesh": {"primitive": "cube"}, "transform": {"translate": [0, 0, 8]}}
    scene = {**SCENE, "lights": [*SCENE["lights"], far], "objects": [*SCENE["objects"], behind]}
    path = tmp_path / "tiny.json"
    path.write_text(json.dumps(scene), encoding="utf-8")
    out = tmp_path / "out"
    assert main(["bench", str(path), "--size", "64x48", "--frames", str(FRAMES), "--rounds", str(ROUNDS),
                 "--skips", "-o", str(out)]) == 0
    cases = cases_by_name(json.loads((out / "bench.json").read_text(encoding="utf-8")))
    assert list(cases) == ["ours, per vertex", "ours, per fragment", "per vertex, nothing skipped",
                           "per fragment, nothing skipped", "per fragment, every light", "per fragment, every object",
                           "per fragment, back faces drawn"]
    for case in list(cases.values())[2:]:
        assert case["status"] == "timed", case
        assert case["image"]["max_abs_lsb"] <= 1 and case["image"]["coverage_difference"] == 0, case
        assert case["ratio"]["cpu"] > 0
    capsys.readouterr()


SHADER_AB = Path(__file__).resolve().parents[1] / "benchmarks" / "shader_ab.py"


def _shader_ab(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SHADER_AB.parents[1]), os.environ.get("PYTHONPATH", "")]))
    return subprocess.run([sys.executable, str(SHADER_AB), *args], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=300)


def test_the_shader_pack_a_b_runs_end_to_end_and_refuses_a_folder_without_the_pack(tmp_path):
    pack = SHADER_AB.parents[1] / "shaders"
    result = _shader_ab(str(pack), str(pack), "--size", "16x12", "--frames", "2", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    rows = [line for line in result.stdout.splitlines() if "paired ratio" in line]
    assert len(rows) == 2 and rows[0].endswith("paired ratio 1.000"), result.stdout
    (tmp_path / "empty").mkdir()
    result = _shader_ab(str(pack), "empty", cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.strip().splitlines() == [
        "shader_ab.py: empty: not a shader pack (no pgl_per_fragment.vert, pgl_per_fragment.frag, pgl_per_vertex.vert, "
        "pgl_per_vertex.frag, pgl_hybrid.vert, pgl_hybrid.frag)"]


def test_a_case_beyond_the_gl_limits_is_unsupported_not_an_abort(monkeypatch):
    """A render the GL cannot hold (say, light lists past GL_MAX_TEXTURE_SIZE) makes that case
    "unsupported" with the renderer's reason; the worker goes on serving the others."""
    import multiprocessing

    from pygl_lighting.bench import engines, workers
    from pygl_lighting.errors import RenderError

    class TooBig:
        def info(self) -> str:
            return "a renderer with small limits"

        def unsupported(self, scene) -> str | None:
            return None

        def image(self, scene, size):
            raise RenderError("object 0's light lists need a 1024x16658 texture, more than this GL's 16384")

    monkeypatch.setattr(engines, "open_engine", lambda name: TooBig())
    parent, child = multiprocessing.Pipe()
    parent.send(("prepare", "key", load_scene(), (8, 8)))
    parent.send(("stop",))
    workers._serve(child, "ours")
    assert parent.recv() == ("ready", "a renderer with small limits")
    assert parent.recv() == ("unsupported", "object 0's light lists need a 1024x16658 texture, more than this GL's 16384")


def _files(folder: Path) -> dict[str, bytes]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_the_family_is_valid_deterministic_and_its_first_scenes_are_a_smaller_familys(tmp_path):
    """Every scene of the default family loads; the same seed writes the same bytes, scene i of a
    family does not depend on its count; the family holds what the issue asks of it."""
    full = load_set(family.generate_family(tmp_path / "full"))
    assert len(full) == family.FAMILY_COUNT >= 40
    for bench_scene in full:
        load_scene(tmp_path / "full" / f"{bench_scene.name}.json")  # raises on an invalid scene
    small = _files(family.generate_family(tmp_path / "small", count=4).parent)
    big = _files(tmp_path / "full")
    assert {name: data for name, data in small.items() if name != family.SET_NAME} == {
        name: big[name] for name in small if name != family.SET_NAME}
    scenes = [s.scene for s in full]
    lights = [light for scene in scenes for light in scene.lights]
    attenuated = [any(light.attenuation != (1.0, 0.0, 0.0) for light in scene.lights if light.type == "positional")
                  for scene in scenes]
    assert sum(attenuated) >= len(scenes) / 2
    assert {light.type for light in lights} == {"directional", "positional"} and any(light.is_spot for light in lights)
    assert all(1 <= len(scene.lights) <= 8 for scene in scenes)
    assert {scene.two_sided for scene in scenes} == {scene.local_viewer for scene in scenes} == {True, False}
    assert {Path(name).suffix for name in big if name.startswith("meshes/")} >= {".ply", ".obj", ".glb"}
    objects = [obj for scene in scenes for obj in scene.objects]
    assert any(obj.texture is not None for obj in objects)
    assert any(obj.sources.of("diffuse") == "vertex" for obj in objects)
    assert {s.size for s in full} >= {(512, 512), (1920, 1080)}


def test_a_tiny_family_end_to_end_and_its_figures_over_the_scenes(tmp_path, capsys, monkeypatch):
    """``bench --family`` on 3 small scenes at 64x48, one of them with more lights than fixed-function
    GL has: the geometric mean, p90 and worst of each peer are those of its per-scene ratios, and
    the scene it cannot run is listed, not counted."""
    monkeypatch.setattr(family, "TRIANGLES", (500, 2_000))
    monkeypatch.setattr(family, "LIGHTS", (8, 9))  # 9 lights: beyond fixed-function GL's 8
    out = tmp_path / "out"
    assert main(["bench", "--family", "--family-count", "3", "--size", "64x48", "--frames", "1", "--rounds", "1",
                 "--peers", "-o", str(out)]) == 0
    stdout = capsys.readouterr().out
    data = json.loads((out / "bench.json").read_text(encoding="utf-8"))
    assert [s["name"] for s in data["scenes"]] == ["family_00", "family_01", "family_02"]
    fixed = [c for c in data["cases"] if c["case"] == "GL fixed function"]
    timed = {c["scene"]: c["ratio"] for c in fixed if c["ratio"] is not None}
    skipped = {c["scene"]: c for c in fixed if c["ratio"] is None}
    assert timed and any(c["reason"] == "fixed-function OpenGL has 8 lights, not 9" for c in skipped.values()), fixed
    (summary,) = [a for a in data["aggregates"] if a["peer"] == "GL fixed function"]
    assert (summary["ours"], summary["timed_scenes"], summary["scenes"]) == ("ours, per vertex", len(timed), 3)
    for measure in ("wall", "cpu"):
        ratios = np.array([ratio[measure] for ratio in timed.values()])
        assert summary[measure]["geometric_mean"] == pytest.approx(np.prod(ratios) ** (1 / len(ratios)))
        ranked = np.sort(ratios)
        rank = 0.9 * (len(ranked) - 1)  # p90 between the order statistics around rank 0.9 (n - 1)
        low = int(rank)
        p90 = ranked[low] + (rank - low) * (ranked[min(low + 1, len(ranked) - 1)] - ranked[low])
        assert summary[measure]["p90"] == pytest.approx(p90)
        assert summary[measure]["worst"] == ratios.max()
        assert timed[summary[measure]["worst_scene"]][measure] == ratios.max()
    assert [entry["scene"] for entry in summary["not_counted"]] == list(skipped)
    markdown = (out / "bench.md").read_text(encoding="utf-8")
    for scene in skipped:
        assert f"- GL fixed function, not counted: {scene} (unsupported: fixed-function OpenGL has 8 lights" in markdown
    assert f"ours, per vertex / GL fixed function: timed on {len(timed)} of 3 scenes; geometric mean" in stdout
    assert f"not counted: unsupported: {len(skipped)}" in stdout
    assert (out / "family" / "family_00.json").is_file()


def test_the_scaling_slope_is_the_least_squares_exponent_on_log_log_axes():
    from pygl_lighting.bench.scaling import fit_slope, scaling_scene

    xs = [1e3, 1e4, 1e5, 1e6]
    assert fit_slope(xs, [3 * x**1.5 for x in xs]) == pytest.approx(1.5)
    assert fit_slope(xs, [7.0] * 4) == pytest.approx(0.0, abs=1e-12)
    # off the line, the least-squares fit: log y = 0, 0, 2 log 10 at log x = 0, log 10, 2 log 10 gives slope 1
    assert fit_slope([1, 10, 100], [1, 1, 100]) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="two distinct x"):
        fit_slope([5, 5], [1, 2])
    scene = scaling_scene(10_000, 16)
    assert len(scene.lights) == 16 and all(light.attenuation != (1.0, 0.0, 0.0) for light in scene.lights)
    assert 8_000 < len(build_mesh(scene.objects[0].mesh).indices) < 12_000
