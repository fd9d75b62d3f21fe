"""The error budget's measurements, kept between runs so that choosing again costs no oracle.

One file per measurement, ``KEY.measurement``, in ``cache_folder()``, named by a SHA-256 of
everything the measurement depends on (``measurement_key``): what the render reads, keyed on the
loaded data rather than on file names (each file mesh's built arrays, whatever files its loader
resolved for them: a glTF's buffers, an OBJ's material library; each map's texels), the scene's
fields, the shader texts the programs compile from and the package's own code, the size, the GL
renderer, the light culling epsilon and the frequencies measured.

An entry is a JSON line (what was measured: its key, the size, the objects, their triangle counts,
the frequencies), then the per-triangle errors, zlib-compressed: per frequency, every triangle's
float64 abs error, then its 8-bit error as one byte (it is at most 255). Reading one is bounded and
never blocks (a FIFO or a device in its place is not read), and anything odd (truncated, corrupt,
another key's, wrong types, a NaN or negative error) counts as absent: the budget measures again
and rewrites it. The folder holds at most MAX_ENTRIES entries and MAX_CACHE_BYTES; the least
recently used go first. No OpenGL here.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import json
import os
import re
import stat
import sys
import zlib
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any, get_args

import numpy as np

from .. import __version__
from ..geometry import build_mesh
from ..model import FileMesh, GltfPrimitive, Scene, Shading, TextureMap, base_mesh
from ..shaders import SHADER_PAIRS, read_shader
from ..textures import load_texture
from ..writing import write_atomically

FORMAT, VERSION = "pygl_lighting/budget-measurement", 3
# The folder tests and users can name instead of the platform's cache folder.
CACHE_ENV = "PYGL_LIGHTING_CACHE"
SUFFIX = ".measurement"
# The bounds of the folder, and of one entry (read back at most this many bytes; a measurement
# that compresses to more is not kept). The errors compress well: a triangle covering no pixel is
# all zeros.
MAX_ENTRIES = 64
MAX_CACHE_BYTES = 256 * 2**20
MAX_ENTRY_BYTES = 64 * 2**20
# The most an entry may decompress to: 9 bytes a triangle a frequency, for the most triangles a
# scene may have (a header claiming more is refused before anything is decompressed).
MAX_PAYLOAD_BYTES = 2**30
# Files of this folder the eviction counts: entries, and the previous format's KEY.json/KEY.npz pairs.
_CACHE_FILE = re.compile(r"[0-9a-f]{64}\.(measurement|json|npz)")
_ABS, _LSB = np.dtype("<f8"), np.dtype("u1")


@dataclass(frozen=True, eq=False)
class CandidateError:
    """One frequency's render against the ideal, per object (the scene's order) and per triangle
    (``build_mesh(obj.mesh).indices``' order): ``triangle_abs``, the largest abs error of its
    float32 render on each triangle's pixels (float64); ``triangle_lsb``, the largest 8-bit
    difference of its RGBA8 render there (int16). A triangle covering no pixel: 0."""

    shading: Shading
    triangle_abs: tuple[np.ndarray, ...]
    triangle_lsb: tuple[np.ndarray, ...]

    @cached_property
    def max_abs(self) -> tuple[float, ...]:
        """Per object, the largest abs error over its pixels (computed once: reasons ask per object)."""
        return tuple(float(e.max(initial=0.0)) for e in self.triangle_abs)

    @cached_property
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
    """Where measurements are kept: ``$PYGL_LIGHTING_CACHE`` where set, else ``pygl_lighting/budget``
    in the platform's cache folder (XDG_CACHE_HOME or ~/.cache on Linux, ~/Library/Caches on macOS,
    %LOCALAPPDATA% on Windows)."""
    override = os.environ.get(CACHE_ENV, "")
    return Path(override) if override else _platform_cache_home() / "pygl_lighting" / "budget"


def _platform_cache_home() -> Path:
    if sys.platform == "win32":
        local = os.environ.get("LOCALAPPDATA", "")
        return Path(local) if os.path.isabs(local) else Path.home() / "AppData" / "Local"
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches"
    home = os.environ.get("XDG_CACHE_HOME", "")  # the spec ignores a relative one
    return Path(home) if os.path.isabs(home) else Path.home() / ".cache"


def _add_array(digest: Any, label: str, values: np.ndarray | None) -> None:
    """Hash ``values`` with its label, dtype and shape, so that no two arrays hash alike."""
    if values is None:
        digest.update(f"{label}: none\n".encode())
        return
    values = np.ascontiguousarray(values)
    digest.update(f"{label}: {values.dtype.str} {values.shape}\n".encode())
    digest.update(values.data)  # contiguous: hashed without a copy


def _code_texts() -> list[tuple[str, str]]:
    """(name, text) of the code a measurement runs: the shader files the programs compile from,
    and the package's Python sources (the oracle's arithmetic among them)."""
    shaders = [(name, read_shader(name)) for pair in SHADER_PAIRS.values() for name in pair]
    package = Path(__file__).resolve().parent.parent
    sources = [(str(path.relative_to(package)), path.read_text(encoding="utf-8"))
               for path in sorted(package.rglob("*.py"))]
    return shaders + sources


def measurement_key(scene: Scene, size: tuple[int, int], gl_renderer: str, light_epsilon: float) -> str:
    """The SHA-256 (hex) naming the measurement of ``scene`` at ``size`` on ``gl_renderer``.

    Keyed on what the render reads once loaded, not on the files named: a mesh file's (or a glTF
    primitive's) built arrays
    (``build_mesh``, as the renderer and the oracle get them) follow every file its loader resolved,
    and a map's texels (``load_texture``) its image. Raises what those raise for a bad file."""
    digest = hashlib.sha256()
    header = {
        "scene": repr(dataclasses.replace(scene, budget=None, source="")),
        "size": list(size),
        "renderer": gl_renderer,
        "light_epsilon": light_epsilon,
        "shadings": list(get_args(Shading)),
        "version": __version__,
    }
    digest.update(json.dumps(header, sort_keys=True).encode() + b"\n")
    meshes = dict.fromkeys(base_mesh(obj.mesh) for obj in scene.objects)
    for source in (mesh for mesh in meshes if isinstance(mesh, FileMesh | GltfPrimitive)):
        mesh = build_mesh(source)
        for field in dataclasses.fields(mesh):
            value = getattr(mesh, field.name)
            _add_array(digest, f"{source.path} {field.name}",
                       value if value is None or isinstance(value, np.ndarray) else np.asarray(value))
    for path in dict.fromkeys(texture.path for texture in _maps(scene)):
        _add_array(digest, f"{path} texels", load_texture(path))
    for name, text in _code_texts():
        digest.update(f"{name}: {len(text)}\n{text}".encode())
    return digest.hexdigest()


def _maps(scene: Scene) -> list[TextureMap]:
    """Every map ``scene`` samples: each object's texture and material sources."""
    maps = []
    for obj in scene.objects:
        sources = [obj.texture, *(getattr(obj.sources, f.name) for f in dataclasses.fields(obj.sources))]
        maps += [source for source in sources if isinstance(source, TextureMap)]
    return maps


def entry_path(key: str) -> Path:
    """The file keeping ``key``'s measurement."""
    return cache_folder() / f"{key}{SUFFIX}"


def _encode(key: str, measurement: Measurement) -> bytes:
    header = {"format": FORMAT, "version": VERSION, "key": key, "size": list(measurement.size),
              "objects": list(measurement.objects), "triangles": list(measurement.triangles),
              "shadings": [c.shading for c in measurement.candidates]}
    payload = b"".join(np.concatenate([*c.triangle_abs, np.zeros(0)]).astype(_ABS).tobytes()
                       + np.concatenate([*c.triangle_lsb, np.zeros(0, np.int16)]).astype(_LSB).tobytes()
                       for c in measurement.candidates)
    return json.dumps(header).encode() + b"\n" + zlib.compress(payload, 6)


def _is_count(value: Any, least: int) -> bool:
    return type(value) is int and value >= least  # not bool, which is an int to Python


def _decode(data: bytes, key: str) -> Measurement:
    """The measurement in ``data``; ValueError (or UnicodeDecodeError, a ValueError) when it is not
    one of ``key``, whole and plausible."""
    line, newline, compressed = data.partition(b"\n")
    header = json.loads(line.decode("utf-8")) if newline else None
    if not isinstance(header, dict) or (header.get("format"), header.get("version"), header.get("key")) != (
            FORMAT, VERSION, key):
        raise ValueError("not this key's entry")
    size, objects, triangles, shadings = (header.get(name) for name in ("size", "objects", "triangles", "shadings"))
    if not (isinstance(size, list) and len(size) == 2 and all(_is_count(side, 1) for side in size)
            and isinstance(objects, list) and all(isinstance(name, str) for name in objects)
            and isinstance(triangles, list) and len(triangles) == len(objects)
            and all(_is_count(count, 0) for count in triangles)
            and isinstance(shadings, list) and shadings
            and all(shading in get_args(Shading) for shading in shadings)  # before set(): a list is unhashable
            and len(set(shadings)) == len(shadings)):
        raise ValueError("a field of the wrong type")
    total = sum(triangles)
    expected = len(shadings) * total * (_ABS.itemsize + _LSB.itemsize)
    if expected > MAX_PAYLOAD_BYTES:
        raise ValueError("more triangles than a scene may have")
    inflate = zlib.decompressobj()
    payload = inflate.decompress(compressed, expected + 1)  # never more than it should hold
    if len(payload) != expected or not inflate.eof or inflate.unused_data:
        raise ValueError("truncated or too long")
    bounds = np.cumsum(triangles)[:-1]
    candidates = []
    for n, shading in enumerate(shadings):
        start = n * total * (_ABS.itemsize + _LSB.itemsize)
        errors = np.frombuffer(payload, _ABS, total, start).astype(np.float64)
        if not (errors >= 0.0).all():  # NaN compares false
            raise ValueError("an impossible error")
        lsb = np.frombuffer(payload, _LSB, total, start + total * _ABS.itemsize).astype(np.int16)
        candidates.append(CandidateError(shading, tuple(np.split(errors, bounds)), tuple(np.split(lsb, bounds))))
    return Measurement((size[0], size[1]), tuple(objects), tuple(candidates))


def _read_entry(path: Path) -> bytes | None:
    """The bytes of the regular file ``path``, at most MAX_ENTRY_BYTES; None for anything else. It is
    opened without blocking and without following a link: a FIFO, a device or a link is not read."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_BINARY", 0)
    try:
        handle = os.open(path, flags)
    except OSError:
        return None
    try:
        status = os.fstat(handle)
        if not stat.S_ISREG(status.st_mode) or status.st_size > MAX_ENTRY_BYTES:
            return None
        with os.fdopen(handle, "rb", closefd=False) as file:
            data = file.read(MAX_ENTRY_BYTES + 1)
    except OSError:
        return None
    finally:
        os.close(handle)
    return data if len(data) <= MAX_ENTRY_BYTES else None


def load_measurement(key: str) -> Measurement | None:
    """The measurement kept under ``key``, or None when there is none or it is not whole and
    plausible; a hit counts as a use (the eviction keeps the most recently used)."""
    path = entry_path(key)
    data = _read_entry(path)
    if data is None:
        return None
    try:
        measurement = _decode(data, key)
    except (ValueError, zlib.error, RecursionError):  # json's and zlib's errors, a header nested too deeply
        return None
    with contextlib.suppress(OSError):
        os.utime(path)
    return measurement


class EntryTooLargeError(OSError):
    """A measurement that takes more than MAX_ENTRY_BYTES even compressed."""


def store_measurement(key: str, measurement: Measurement) -> Path:
    """Keep ``measurement`` under ``key`` (replacing whatever that entry held), then evict the least
    recently used entries beyond MAX_ENTRIES and MAX_CACHE_BYTES; returns the entry's file. OSError
    when the folder cannot be written, EntryTooLargeError when the entry would be over MAX_ENTRY_BYTES."""
    data = _encode(key, measurement)
    if len(data) > MAX_ENTRY_BYTES:
        raise EntryTooLargeError(f"{len(data) / 2**20:.0f} MiB, more than the {MAX_ENTRY_BYTES / 2**20:g} MiB "
                                 "an entry may take (MAX_ENTRY_BYTES)")
    path = entry_path(key)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_atomically(path, lambda temporary: temporary.write_bytes(data))
    evict(path.parent)
    return path


def evict(folder: Path) -> None:
    """Remove the least recently used cache files of ``folder`` (by modification time, which a hit
    renews) until at most MAX_ENTRIES remain, taking at most MAX_CACHE_BYTES. Only regular files
    named as the cache names them are counted or removed; one another process removed is skipped."""
    files = []
    for entry in os.scandir(folder):
        if _CACHE_FILE.fullmatch(entry.name):
            with contextlib.suppress(OSError):
                status = entry.stat(follow_symlinks=False)
                if stat.S_ISREG(status.st_mode):
                    files.append((status.st_mtime_ns, status.st_size, entry.path))
    files.sort(reverse=True)  # the most recently used first
    kept_bytes = 0
    for number, (_, size, name) in enumerate(files):
        kept_bytes += size
        if number >= MAX_ENTRIES or kept_bytes > MAX_CACHE_BYTES:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(name)
