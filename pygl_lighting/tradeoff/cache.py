"""The error budget's measurements, kept between runs so that choosing again costs no oracle.

Two files per measurement under ``$XDG_CACHE_HOME/pygl_lighting/budget`` (``~/.cache`` when
XDG_CACHE_HOME is unset or relative), named by a SHA-256 of everything the measurement depends
on: the scene's content (every field, and the bytes of each mesh file and map it names), the
size, the GL renderer string, the light culling epsilon, the frequencies measured and this
build's version. ``KEY.json`` says what was measured (size, objects, frequencies, triangle
counts); ``KEY.npz`` holds the per-triangle errors. A pair that cannot be read, parsed or does
not match counts as absent. No OpenGL here.
"""

from __future__ import annotations

import dataclasses
import hashlib
import io
import json
import os
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any, get_args

import numpy as np

from .. import __version__
from ..errors import PglError
from ..model import FileMesh, GltfPrimitive, Scene, Shading, TextureMap, base_mesh
from ..writing import write_all_atomically

FORMAT, VERSION = "pygl_lighting/budget-measurement", 2


@dataclass(frozen=True, eq=False)
class CandidateError:
    """One frequency's render against the ideal, per object (the scene's order) and per triangle
    (``build_mesh(obj.mesh).indices``' order): ``triangle_abs``, the largest abs error of its
    float32 render on each triangle's pixels (float64); ``triangle_lsb``, the largest 8-bit
    difference of its RGBA8 render there (int16). A triangle covering no pixel: 0."""

    shading: Shading
    triangle_abs: tuple[np.ndarray, ...]
    triangle_lsb: tuple[np.ndarray, ...]

    @property
    def max_abs(self) -> tuple[float, ...]:
        """Per object, the largest abs error over its pixels."""
        return tuple(float(e.max(initial=0.0)) for e in self.triangle_abs)

    @property
    def max_lsb(self) -> tuple[int, ...]:
        """Per object, the largest 8-bit difference over its pixels."""
        return tuple(int(e.max(initial=0)) for e in self.triangle_lsb)


@dataclass(frozen=True, eq=False)
class Measurement:
    """Every candidate frequency measured on a scene at ``size``; ``objects``: the objects' names."""

    size: tuple[int, int]
    objects: tuple[str, ...]
    candidates: tuple[CandidateError, ...]

    @property
    def triangles(self) -> tuple[int, ...]:
        """Per object, how many triangles it has."""
        return tuple(len(e) for e in self.candidates[0].triangle_abs)


def cache_folder() -> Path:
    """Where measurements are kept (XDG's cache home, then ``pygl_lighting/budget``)."""
    home = os.environ.get("XDG_CACHE_HOME", "")
    base = Path(home) if os.path.isabs(home) else Path.home() / ".cache"
    return base / "pygl_lighting" / "budget"


def _files(scene: Scene) -> list[Path]:
    """The mesh files and maps ``scene`` reads, each once, in the order it names them."""
    paths: list[Path] = []
    for obj in scene.objects:
        mesh = base_mesh(obj.mesh)
        if isinstance(mesh, (FileMesh, GltfPrimitive)):  # (a glTF's buffers and images: keyed by its own bytes)
            paths.append(mesh.path)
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
            "objects": list(measurement.objects), "triangles": list(measurement.triangles),
            "shadings": [c.shading for c in measurement.candidates]}


def _array_name(shading: Shading, number: int, metric: str) -> str:
    return f"{shading}.{number}.{metric}"


def _to_npz(measurement: Measurement) -> bytes:
    arrays = {_array_name(c.shading, n, metric): values
              for c in measurement.candidates
              for metric, per_object in (("abs", c.triangle_abs), ("lsb", c.triangle_lsb))
              for n, values in enumerate(per_object)}
    buffer = io.BytesIO()
    np.savez(buffer, allow_pickle=False, **arrays)
    return buffer.getvalue()


def _from_files(data: Any, arrays: Any) -> Measurement:
    """The measurement in ``data`` (the JSON) and ``arrays`` (the loaded npz); KeyError, TypeError
    or ValueError when they are not one."""
    if data["format"] != FORMAT or data["version"] != VERSION:
        raise ValueError("another format")
    objects = tuple(str(name) for name in data["objects"])
    triangles = [int(count) for count in data["triangles"]]
    if len(triangles) != len(objects) or any(s not in get_args(Shading) for s in data["shadings"]):
        raise ValueError("the candidates do not match the objects")

    def per_object(shading: Shading, metric: str, dtype: str) -> tuple[np.ndarray, ...]:
        values = tuple(np.asarray(arrays[_array_name(shading, n, metric)]) for n in range(len(objects)))
        if any(v.shape != (count,) or v.dtype != dtype for v, count in zip(values, triangles)):
            raise ValueError(f"{shading} {metric}: not one value per triangle")
        return values

    candidates = tuple(CandidateError(s, per_object(s, "abs", "float64"), per_object(s, "lsb", "int16"))
                       for s in data["shadings"])
    if not candidates:
        raise ValueError("no candidate")
    width, height = data["size"]
    return Measurement((int(width), int(height)), objects, candidates)


def load_measurement(key: str) -> Measurement | None:
    """The measurement kept under ``key``, or None."""
    folder = cache_folder()
    try:
        data = json.loads((folder / f"{key}.json").read_text(encoding="utf-8"))
        with np.load(folder / f"{key}.npz", allow_pickle=False) as arrays:
            return _from_files(data, arrays)
    except (OSError, EOFError, UnicodeDecodeError, zipfile.BadZipFile, KeyError, TypeError, ValueError):
        return None


def store_measurement(key: str, measurement: Measurement) -> Path:
    """Keep ``measurement`` under ``key``; returns its JSON file (the npz lies beside it). OSError
    when the folder cannot be written."""
    path = cache_folder() / f"{key}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(_to_json(measurement), indent=1) + "\n"
    arrays = _to_npz(measurement)
    write_all_atomically([(path.with_suffix(".npz"), lambda temporary: temporary.write_bytes(arrays)),
                          (path, lambda temporary: temporary.write_text(text, encoding="utf-8"))])
    return path
