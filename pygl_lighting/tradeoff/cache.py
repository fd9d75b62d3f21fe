"""The error budget's measurements, kept between runs so that choosing again costs no oracle.

One JSON file per measurement under ``$XDG_CACHE_HOME/pygl_lighting/budget`` (``~/.cache`` when
XDG_CACHE_HOME is unset or relative), named by a SHA-256 of everything the measurement depends
on: the scene's content (every field, and the bytes of each mesh file and map it names), the
size, the GL renderer string, the light culling epsilon, the frequencies measured and this
build's version. A file that cannot be read or parsed counts as absent. No OpenGL here.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, get_args

from .. import __version__
from ..errors import PglError
from ..model import FileMesh, Scene, Shading, TextureMap
from ..writing import write_atomically

FORMAT, VERSION = "pygl_lighting/budget-measurement", 1


@dataclass(frozen=True)
class CandidateError:
    """One frequency's render against the ideal, per object (the scene's order): the largest abs
    error of its float32 render and the largest 8-bit difference of its RGBA8 render."""

    shading: Shading
    max_abs: tuple[float, ...]
    max_lsb: tuple[int, ...]


@dataclass(frozen=True)
class Measurement:
    """Every candidate frequency measured on a scene at ``size``; ``objects``: the objects' names."""

    size: tuple[int, int]
    objects: tuple[str, ...]
    candidates: tuple[CandidateError, ...]


def cache_folder() -> Path:
    """Where measurements are kept (XDG's cache home, then ``pygl_lighting/budget``)."""
    home = os.environ.get("XDG_CACHE_HOME", "")
    base = Path(home) if os.path.isabs(home) else Path.home() / ".cache"
    return base / "pygl_lighting" / "budget"


def _files(scene: Scene) -> list[Path]:
    """The mesh files and maps ``scene`` reads, each once, in the order it names them."""
    paths: list[Path] = []
    for obj in scene.objects:
        if isinstance(obj.mesh, FileMesh):
            paths.append(obj.mesh.path)
        maps = [obj.texture, *(getattr(obj.sources, f.name) for f in dataclasses.fields(obj.sources))]
        paths += [source.path for source in maps if isinstance(source, TextureMap)]
    return list(dict.fromkeys(paths))


def _digest(path: Path) -> str:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError as exc:
        raise PglError(f"{path}: cannot read it to key the budget's cache ({exc.strerror or exc})") from None


def measurement_key(scene: Scene, size: tuple[int, int], gl_renderer: str, light_epsilon: float) -> str:
    """The SHA-256 (hex) naming the measurement of ``scene`` at ``size`` on ``gl_renderer``."""
    content = {
        "scene": repr(dataclasses.replace(scene, budget=None, source="")),
        "files": {str(path): _digest(path) for path in _files(scene)},
        "size": list(size),
        "renderer": gl_renderer,
        "light_epsilon": light_epsilon,
        "shadings": list(get_args(Shading)),
        "version": __version__,
    }
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()


def _to_json(measurement: Measurement) -> dict[str, Any]:
    return {"format": FORMAT, "version": VERSION, "size": list(measurement.size),
            "objects": list(measurement.objects),
            "candidates": [dataclasses.asdict(c) for c in measurement.candidates]}


def _from_json(data: Any) -> Measurement:
    """The measurement in ``data``; KeyError, TypeError or ValueError when it is not one."""
    if data["format"] != FORMAT or data["version"] != VERSION:
        raise ValueError("another format")
    candidates = tuple(CandidateError(c["shading"], tuple(float(v) for v in c["max_abs"]),
                                      tuple(int(v) for v in c["max_lsb"])) for c in data["candidates"])
    objects = tuple(str(name) for name in data["objects"])
    if any(c.shading not in get_args(Shading) or len(c.max_abs) != len(objects) or len(c.max_lsb) != len(objects)
           for c in candidates):
        raise ValueError("candidates do not match the objects")
    width, height = data["size"]
    return Measurement((int(width), int(height)), objects, candidates)


def load_measurement(key: str) -> Measurement | None:
    """The measurement kept under ``key``, or None."""
    try:
        return _from_json(json.loads((cache_folder() / f"{key}.json").read_text(encoding="utf-8")))
    except (OSError, UnicodeDecodeError, KeyError, TypeError, ValueError):
        return None


def store_measurement(key: str, measurement: Measurement) -> Path:
    """Keep ``measurement`` under ``key``; returns its file. OSError when the folder cannot be written."""
    path = cache_folder() / f"{key}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(_to_json(measurement), indent=1) + "\n"
    write_atomically(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))
    return path
