"""The error budget's cache: keyed on everything the measurement reads (each kind of file a scene
reaches, the shaders), a damaged or foreign entry is a miss and is rewritten, reading an entry never
blocks, the folder is bounded (least recently used first) and is the platform's cache folder."""

from __future__ import annotations

import json
import os
import shutil
import signal
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pygl_lighting import shaders
from pygl_lighting.cli import main
from pygl_lighting.geometry import build_mesh
from pygl_lighting.model import ErrorBudget
from pygl_lighting.scene_file import load_scene, parse_scene
from pygl_lighting.tradeoff import cache as budget_cache
from pygl_lighting.tradeoff.budget import choose_for
from pygl_lighting.tradeoff.cache import (
    CACHE_ENV,
    CandidateError,
    Measurement,
    cache_folder,
    entry_path,
    load_measurement,
    measurement_key,
    store_measurement,
)

from .test_budget import sphere
from .test_cli import write_scene
from .test_mesh_attributes import gltf_document

ONE_LSB = ErrorBudget("lsb", 1.0)
KEY = "ab" * 32


@pytest.fixture
def cache(tmp_path, monkeypatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv(CACHE_ENV, str(folder))
    return folder


def new_run() -> None:
    """Forget what this process loaded, as the next ``pygl-lighting`` run starts without it."""
    build_mesh.cache_clear()
    shaders.read_shader.cache_clear()


def measurement(errors: list[list[float]], lsb: list[list[int]]) -> Measurement:
    """A measurement of objects "a", "b", ... at 8x4, per vertex and per fragment, both with these errors."""
    candidates = tuple(CandidateError(s, tuple(np.array(e, np.float64) for e in errors),
                                      tuple(np.array(e, np.int16) for e in lsb)) for s in ("vertex", "fragment"))
    return Measurement((8, 4), tuple("abcdefgh"[:len(errors)]), candidates)


# ---- the key follows every file the render reads ---------------------------------------------------

def textured_scene(tmp_path: Path) -> tuple[Path, dict[str, Path]]:
    """A scene of a glTF mesh whose buffer is an external .bin (and which names an image), an OBJ
    with a material library, and a map; returns it and those files by kind."""
    positions = np.array([[-1, -1, 0], [1, -1, 0], [0, 1, 0]], np.float32)
    document, blob = gltf_document({"POSITION": positions, "NORMAL": np.tile(np.float32([0, 0, 1]), (3, 1)),
                                    "TEXCOORD_0": positions[:, :2] * 0.5 + 0.5}, material=True)
    document["buffers"][0]["uri"] = "tri.bin"
    document["images"], document["textures"] = [{"uri": "gltf_image.png"}], [{"source": 0}]
    document["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
    (tmp_path / "tri.gltf").write_text(json.dumps(document))
    (tmp_path / "tri.bin").write_bytes(blob)
    Image.fromarray(np.full((2, 2, 3), 90, np.uint8)).save(tmp_path / "gltf_image.png")
    (tmp_path / "quad.obj").write_text("mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\n"
                                       "vt 1 1\nvt 0 1\nvn 0 0 1\nusemtl m\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n")
    (tmp_path / "quad.mtl").write_text("newmtl m\nKd 1 0 0\n")
    Image.fromarray(np.full((4, 4, 3), 200, np.uint8)).save(tmp_path / "map.png")
    data = sphere(16)
    data["objects"] = [
        {"name": "tri", "mesh": {"file": "tri.gltf"}, "material": {"diffuse": [0.7, 0.7, 0.7]},
         "transform": {"translate": [-1.1, 0, 0]}},
        {"name": "quad", "mesh": {"file": "quad.obj"}, "material": {"diffuse": [0.7, 0.7, 0.7]},
         "texture": {"map": "map.png"}, "transform": {"translate": [1.1, 0, 0]}},
    ]
    files = {"gltf": tmp_path / "tri.gltf", "bin": tmp_path / "tri.bin", "gltf image": tmp_path / "gltf_image.png",
             "obj": tmp_path / "quad.obj", "mtl": tmp_path / "quad.mtl", "map": tmp_path / "map.png"}
    return write_scene(tmp_path / "scene.json", data), files


def _change_bin(path: Path) -> None:
    blob = bytearray(path.read_bytes())
    blob[0:4] = np.float32(-0.5).tobytes()  # the first vertex's x
    path.write_bytes(bytes(blob))


def _change_map(path: Path) -> None:
    Image.fromarray(np.full((4, 4, 3), 120, np.uint8)).save(path)


def _change_obj(path: Path) -> None:
    path.write_text(path.read_text().replace("v 1 1 0", "v 1 1.25 0"))


def _change_gltf(path: Path) -> None:
    document = json.loads(path.read_text())
    document["nodes"][0]["translation"] = [0, 0.25, 0]
    path.write_text(json.dumps(document))


def _key(scene_path: Path) -> str:
    new_run()
    return measurement_key(load_scene(scene_path), (16, 16), "llvmpipe", 1e-7)


@pytest.mark.parametrize("change", [_change_bin, _change_map, _change_obj, _change_gltf],
                         ids=["gltf's .bin", "map", "obj", "gltf"])
def test_a_change_to_any_file_the_render_reads_changes_the_key(tmp_path, change):
    scene, files = textured_scene(tmp_path)
    key = _key(scene)
    assert _key(scene) == key
    kind = {"_change_bin": "bin", "_change_map": "map", "_change_obj": "obj", "_change_gltf": "gltf"}[change.__name__]
    change(files[kind])
    assert _key(scene) != key


@pytest.mark.parametrize("kind", ["mtl", "gltf image"])
def test_a_file_the_mesh_names_but_the_render_does_not_read_leaves_the_key(tmp_path, kind):
    # The loader reads an OBJ's material library and a glTF's images, and the mesh it builds has
    # nothing of them (no colour, no map): the key is on what it builds, so the measurement stands.
    scene, files = textured_scene(tmp_path)
    key = _key(scene)
    if kind == "mtl":
        files[kind].write_text("newmtl m\nKd 0 1 0\nmap_Kd map.png\n")
    else:
        Image.fromarray(np.full((2, 2, 3), 10, np.uint8)).save(files[kind])
    assert _key(scene) == key


def test_a_changed_gltf_buffer_is_measured_again_through_the_cli(tmp_path, cache, capsys):
    scene, files = textured_scene(tmp_path)
    argv = ["render", str(scene), "--size", "16x16", "--budget", "1lsb", "-o", str(tmp_path / "out.png")]
    for change, source in [(None, "measured now"), (None, "from the cache"), (_change_bin, "measured now")]:
        if change is not None:
            change(files["bin"])
        new_run()
        assert main(argv) == 0
        assert f"({source})" in capsys.readouterr().out


def test_a_changed_shader_is_measured_again(tmp_path, cache, capsys, monkeypatch):
    scene = write_scene(tmp_path / "ball.json", sphere(128))
    argv = ["render", str(scene), "--size", "16x16", "--budget", "1lsb", "-o", str(tmp_path / "out.png")]
    new_run()
    assert main(argv) == 0
    assert main(argv) == 0
    assert "(from the cache)" in capsys.readouterr().out
    edited = tmp_path / "shaders"
    shutil.copytree(shaders.shader_dir(), edited)
    vertex = edited / shaders.SHADER_PAIRS["vertex"][0]
    vertex.write_text(vertex.read_text(encoding="utf-8") + "\n// edited\n", encoding="utf-8")
    monkeypatch.setattr(shaders, "shader_dir", lambda: edited)
    new_run()
    assert main(argv) == 0
    assert "(measured now)" in capsys.readouterr().out
    new_run()


def test_the_key_follows_the_size_the_renderer_and_epsilon(tmp_path):
    scene = parse_scene(sphere(16))
    key = measurement_key(scene, (16, 16), "llvmpipe", 1e-7)
    assert measurement_key(scene, (16, 16), "llvmpipe", 1e-7) == key
    for other in [((32, 16), "llvmpipe", 1e-7), ((16, 16), "another GL", 1e-7), ((16, 16), "llvmpipe", 0.0)]:
        assert measurement_key(scene, *other) != key


# ---- what is read back ----------------------------------------------------------------------------

def _truncate(path: Path) -> None:
    path.write_bytes(path.read_bytes()[:-7])


def _flip_a_byte(path: Path) -> None:
    data = bytearray(path.read_bytes())
    data[-10] ^= 0x5A
    path.write_bytes(bytes(data))


def _rewrite_header(change):
    def damage(path: Path) -> None:
        line, _, rest = path.read_bytes().partition(b"\n")
        header = json.loads(line)
        change(header)
        path.write_bytes(json.dumps(header).encode() + b"\n" + rest)
    return damage


def _store_with(error: float):
    """The entry with its first triangle's abs error replaced by ``error``, whole otherwise."""
    def damage(path: Path) -> None:
        line, _, compressed = path.read_bytes().partition(b"\n")
        payload = bytearray(zlib.decompress(compressed))
        payload[:8] = np.float64(error).tobytes()
        path.write_bytes(line + b"\n" + zlib.compress(bytes(payload)))
    return damage


def _another_keys_entry(path: Path) -> None:
    other = store_measurement("cd" * 32, measurement([[0.1, 0.2]], [[3, 1]]))
    shutil.copyfile(other, path)


def _fifo(path: Path) -> None:
    path.unlink()
    os.mkfifo(path)


def _link_to(target: str):
    def damage(path: Path) -> None:
        path.unlink()
        path.symlink_to(target)
    return damage


def _directory(path: Path) -> None:
    path.unlink()
    path.mkdir()


DAMAGES = {
    "empty": lambda path: path.write_bytes(b""),
    "truncated": _truncate,
    "a flipped byte": _flip_a_byte,
    "no header": lambda path: path.write_bytes(b"\x00" * 100),
    "header not JSON": lambda path: path.write_bytes(b"{not json\n" + path.read_bytes().partition(b"\n")[2]),
    "header a list": lambda path: path.write_bytes(b"[1]\n"),
    "header nested deeply": lambda path: path.write_bytes(b"[" * 100_000 + b"\n"),
    "size of strings": _rewrite_header(lambda h: h.update(size=["8", "4"])),
    "size of one side": _rewrite_header(lambda h: h.update(size=[8])),
    "a count of true": _rewrite_header(lambda h: h.update(triangles=[True])),
    "a negative count": _rewrite_header(lambda h: h.update(triangles=[-2])),
    "a huge count": _rewrite_header(lambda h: h.update(triangles=[10**30])),
    "more triangles than kept": _rewrite_header(lambda h: h.update(triangles=[3])),
    "an object name not a string": _rewrite_header(lambda h: h.update(objects=[1])),
    "an unknown frequency": _rewrite_header(lambda h: h.update(shadings=["vertex", "flat"])),
    "a frequency not a string": _rewrite_header(lambda h: h.update(shadings=[["vertex"]])),
    "a frequency twice": _rewrite_header(lambda h: h.update(shadings=["vertex", "vertex"])),
    "no frequency": _rewrite_header(lambda h: h.update(shadings=[])),
    "another version": _rewrite_header(lambda h: h.update(version=2)),
    "another key's entry": _another_keys_entry,
    "a negative error": _store_with(-0.25),
    "a NaN error": _store_with(float("nan")),
    "a FIFO": _fifo,
    "a link to /dev/zero": _link_to("/dev/zero"),
    "a link to a device that blocks": _link_to("/dev/tty"),
    "a directory": _directory,
}


@pytest.fixture
def no_hang():
    """Fail a test that blocks (reading a FIFO would wait for a writer) instead of hanging the suite."""
    def fail(*_):
        pytest.fail("blocked for 20 s")  # not an OSError, which the reader would take for a miss
    previous = signal.signal(signal.SIGALRM, fail)
    signal.alarm(20)
    yield
    signal.alarm(0)
    signal.signal(signal.SIGALRM, previous)


@pytest.mark.parametrize("damage", DAMAGES.values(), ids=DAMAGES.keys())
def test_a_damaged_entry_is_a_miss(cache, no_hang, damage):
    store_measurement(KEY, measurement([[0.1, 0.2]], [[3, 1]]))
    assert load_measurement(KEY) is not None
    damage(entry_path(KEY))
    assert load_measurement(KEY) is None


@pytest.mark.parametrize("damage", [DAMAGES["truncated"], DAMAGES["a FIFO"], DAMAGES["a NaN error"]],
                         ids=["truncated", "a FIFO", "a NaN error"])
def test_a_damaged_entry_is_measured_again_and_rewritten(renderer, cache, no_hang, damage):
    scene = parse_scene(sphere(16))
    choose_for(renderer, scene, (16, 16), ONE_LSB)
    (path,) = cache.iterdir()
    damage(path)
    assert choose_for(renderer, scene, (16, 16), ONE_LSB)[1] == "measured now"
    assert choose_for(renderer, scene, (16, 16), ONE_LSB)[1] == "from the cache"


def test_an_entry_of_another_scene_under_the_key_is_a_miss(renderer, cache):
    # Whole and plausible, but not this scene's objects: measured again rather than trusted.
    scene = parse_scene(sphere(16))
    choose_for(renderer, scene, (16, 16), ONE_LSB)
    (path,) = cache.iterdir()
    store_measurement(path.stem, measurement([[0.1, 0.2]], [[3, 1]]))
    assert choose_for(renderer, scene, (16, 16), ONE_LSB)[1] == "measured now"


def test_the_errors_round_trip(cache):
    kept = measurement([[0.5, np.inf, 0.0], [1e-9]], [[255, 3, 0], [0]])
    store_measurement(KEY, kept)
    loaded = load_measurement(KEY)
    assert loaded is not None and (loaded.size, loaded.objects, loaded.triangles) == ((8, 4), ("a", "b"), (3, 1))
    for got, expected in zip(loaded.candidates, kept.candidates):
        assert got.shading == expected.shading
        for values, wanted in [*zip(got.triangle_abs, expected.triangle_abs),
                               *zip(got.triangle_lsb, expected.triangle_lsb)]:
            assert values.dtype == wanted.dtype and values.tolist() == wanted.tolist()


# ---- bounded, least recently used first, in the platform's folder --------------------------------

def _keys(count: int) -> list[str]:
    return [f"{n:064x}" for n in range(count)]


def _age(key: str, seconds: int) -> None:
    os.utime(entry_path(key), (1_700_000_000 + seconds, 1_700_000_000 + seconds))


def test_the_least_recently_used_entries_are_evicted_past_the_count(cache, monkeypatch):
    monkeypatch.setattr(budget_cache, "MAX_ENTRIES", 3)
    keys = _keys(4)
    for age, key in enumerate(keys[:3]):
        store_measurement(key, measurement([[0.1]], [[1]]))
        _age(key, age)
    assert load_measurement(keys[0]) is not None  # a use: now the most recent
    (cache / "notes.txt").write_text("not the cache's")  # what the cache did not write stays
    store_measurement(keys[3], measurement([[0.1]], [[1]]))
    assert sorted(path.name for path in cache.iterdir()) == sorted(
        ["notes.txt", *(f"{key}.measurement" for key in (keys[0], keys[2], keys[3]))])


def test_the_entries_are_evicted_past_the_bytes(cache, monkeypatch):
    store_measurement(KEY, measurement([np.random.default_rng(1).random(1000).tolist()], [[1] * 1000]))
    size = entry_path(KEY).stat().st_size
    monkeypatch.setattr(budget_cache, "MAX_CACHE_BYTES", 2 * size + size // 2)
    keys = _keys(3)
    for age, key in enumerate(keys):
        store_measurement(key, measurement([np.random.default_rng(age).random(1000).tolist()], [[1] * 1000]))
        _age(key, age)
    store_measurement(KEY, measurement([np.random.default_rng(9).random(1000).tolist()], [[1] * 1000]))
    assert sorted(path.stem for path in cache.iterdir()) == sorted([keys[2], KEY])


def test_an_entry_over_its_bound_is_not_kept(cache, monkeypatch):
    monkeypatch.setattr(budget_cache, "MAX_ENTRY_BYTES", 100)
    with pytest.raises(budget_cache.EntryTooLargeError, match=r"more than the .* an entry may take"):
        store_measurement(KEY, measurement([np.random.default_rng(1).random(1000).tolist()], [[1] * 1000]))
    assert not entry_path(KEY).exists()


@pytest.mark.parametrize(("platform", "environment", "expected"), [
    ("linux", {"XDG_CACHE_HOME": "/x/cache"}, "/x/cache/pygl_lighting/budget"),
    ("linux", {"XDG_CACHE_HOME": "relative"}, "~/.cache/pygl_lighting/budget"),
    ("linux", {}, "~/.cache/pygl_lighting/budget"),
    ("darwin", {"XDG_CACHE_HOME": "/x/cache"}, "~/Library/Caches/pygl_lighting/budget"),
    ("win32", {"LOCALAPPDATA": "/c/Users/u/AppData/Local"}, "/c/Users/u/AppData/Local/pygl_lighting/budget"),
    ("win32", {}, "~/AppData/Local/pygl_lighting/budget"),
    ("darwin", {CACHE_ENV: "/tmp/mine"}, "/tmp/mine"),
])
def test_the_cache_is_in_the_platforms_cache_folder(monkeypatch, platform, environment, expected):
    for name in ("XDG_CACHE_HOME", "LOCALAPPDATA", CACHE_ENV):
        monkeypatch.delenv(name, raising=False)
    for name, value in environment.items():
        monkeypatch.setenv(name, value)
    monkeypatch.setattr(budget_cache.sys, "platform", platform)
    assert cache_folder() == Path(expected).expanduser()
