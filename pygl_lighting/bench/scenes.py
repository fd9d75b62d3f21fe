"""The scenes a bench runs: the shipped benchmark set, or scene files given on the command line.

The set is ``benchmarks/scenes/set.json`` (the wheel carries the folder inside the package): a list
of entries ``{"name": ..., "file": SCENE.json or null for the built-in default scene, "size":
"WIDTHxHEIGHT"}``, the files relative to the set file. Adding a scene is adding a file and an entry.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import PglError
from ..geometry import build_mesh
from ..model import Scene
from ..scene_file import load_scene
from ..shipped import shipped_dir
from . import BenchError

SET_FILE = shipped_dir("benchmarks/scenes") / "set.json"
SET_FORMAT, SET_VERSION = "pygl_lighting/bench-set", 1
DEFAULT_SIZE = (960, 540)
_SIZE = re.compile(r"([1-9][0-9]{0,3})x([1-9][0-9]{0,3})")
_ENTRY_KEYS = ("name", "file", "size")


@dataclass(frozen=True)
class BenchScene:
    """A scene to time at ``size`` = (width, height); ``file`` as given (None: the built-in scene)."""

    name: str
    scene: Scene
    size: tuple[int, int]
    file: str | None

    @property
    def triangles(self) -> int:
        return sum(int(build_mesh(obj.mesh).indices.shape[0]) for obj in self.scene.objects)


def from_files(files: list[str], size: tuple[int, int] | None) -> list[BenchScene]:
    """Scene files given on the command line, named by their file names, at ``size`` (default 960x540)."""
    return [BenchScene(Path(file).stem, load_scene(file), size or DEFAULT_SIZE, file) for file in files]


def load_set(path: Path = SET_FILE, size: tuple[int, int] | None = None) -> list[BenchScene]:
    """The benchmark set in ``path``; ``size``, when given, replaces every entry's size."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise BenchError(f"{path}: no benchmark set here (it ships in the source tree); give scene files") from None
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise BenchError(f"{path}: cannot read the benchmark set ({exc})") from None
    if not isinstance(data, dict) or data.get("format") != SET_FORMAT or data.get("version") != SET_VERSION:
        raise BenchError(f"{path}: expected an object with \"format\": \"{SET_FORMAT}\", \"version\": {SET_VERSION}")
    entries = data.get("scenes")
    if not isinstance(entries, list) or not entries:
        raise BenchError(f"{path}: scenes: expected a non-empty list")
    scenes = [_entry(entry, f"scenes[{n}]", path, size) for n, entry in enumerate(entries)]
    names = [s.name for s in scenes]
    if len(set(names)) != len(names):
        raise BenchError(f"{path}: scenes: names must differ")
    return scenes


def _entry(entry: Any, where: str, path: Path, size: tuple[int, int] | None) -> BenchScene:
    def fail(field: str, rule: str) -> BenchError:
        return BenchError(f"{path}: {where}{'.' if field else ''}{field}: {rule}")

    if not isinstance(entry, dict):
        raise fail("", "expected an object with name, file and size")
    if sorted(entry) != sorted(_ENTRY_KEYS):
        raise fail("", f"expected the keys {', '.join(_ENTRY_KEYS)}, not {', '.join(sorted(entry)) or 'none'}")
    name, file, size_text = entry["name"], entry["file"], entry["size"]
    if not isinstance(name, str) or not name.strip():
        raise fail("name", "expected a non-empty string")
    if file is not None and not isinstance(file, str):
        raise fail("file", "expected a scene file name, or null for the built-in scene")
    match = _SIZE.fullmatch(size_text) if isinstance(size_text, str) else None
    if match is None:
        raise fail("size", f"expected WIDTHxHEIGHT (each 1 to 9999), e.g. 512x512, not {size_text!r}")
    try:
        scene = load_scene(path.parent / file if file is not None else None)
    except PglError as exc:
        raise fail("file", str(exc)) from None
    return BenchScene(name, scene, size or (int(match[1]), int(match[2])), file)
