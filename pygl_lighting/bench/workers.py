"""One process per engine, driven over a pipe: the bench's parent process only orchestrates.

Messages to a worker: ``("prepare", key, scene, size)`` answers ``("unsupported", reason)`` or
``("image", (rgba8, objects or None))``; ``("time", key, frames)`` answers ``("samples", [Sample, ...])``;
``("stop",)`` ends it. Any request may answer ``("error", message)``. On start a worker says ``("ready", info)``, or
``("unavailable", reason)`` when its engine cannot start (VTK not installed, no OSMesa).
"""

from __future__ import annotations

import contextlib
import multiprocessing
from collections.abc import Hashable
from functools import partial
from multiprocessing.connection import Connection
from typing import Any

from ..errors import PglError, RenderError
from ..model import Scene
from . import BenchError
from .timing import time_frames

Size = tuple[int, int]


class EngineUnavailable(Exception):
    """An engine could not start; the message says why."""


class EngineProcess:
    """A worker process running one engine (``engines.open_engine``'s names)."""

    def __init__(self, engine: str) -> None:
        self.engine = engine
        context = multiprocessing.get_context("spawn")  # a fresh interpreter: no inherited GL state
        self._connection, child = context.Pipe()
        self._process = context.Process(target=_serve, args=(child, engine), daemon=True)
        self._process.start()
        child.close()
        kind, detail = self._receive()
        if kind == "unavailable":
            self.close()
            raise EngineUnavailable(detail)
        self.info: str = detail

    def prepare(self, key: Hashable, scene: Scene, size: Size) -> tuple[str, Any]:
        """Compile, upload and render ``scene`` once: ("image", (rgba8, object numbers or None)) or
        ("unsupported", reason)."""
        self._connection.send(("prepare", key, scene, size))
        return self._receive()

    def time(self, key: Hashable, frames: int) -> list:
        """``frames`` timed frames of the case prepared as ``key``."""
        self._connection.send(("time", key, frames))
        return self._receive()[1]

    def close(self) -> None:
        if self._process.is_alive():
            with contextlib.suppress(OSError):  # the worker already went away
                self._connection.send(("stop",))
            self._process.join(timeout=10)
        if self._process.is_alive():
            self._process.kill()
        self._connection.close()

    def _receive(self) -> tuple[str, Any]:
        try:
            kind, detail = self._connection.recv()
        except EOFError:
            raise BenchError(f"the {self.engine} renderer's process died (exit status "
                             f"{self._process.exitcode}; see its messages above)") from None
        if kind == "error":
            raise BenchError(f"{self.engine}: {detail}")
        return kind, detail


def _serve(connection: Connection, engine_name: str) -> None:
    from .engines import open_engine

    try:
        engine = open_engine(engine_name)
        connection.send(("ready", engine.info()))
    except ImportError as exc:
        connection.send(("unavailable", f"{exc.name or exc} is not installed; pip install 'pygl_lighting[bench]'"))
        return
    except PglError as exc:
        connection.send(("unavailable", str(exc)))
        return
    cases: dict[Hashable, tuple[Scene, Size]] = {}
    while True:
        request = connection.recv()
        if request[0] == "stop":
            return
        try:
            if request[0] == "prepare":
                _, key, scene, size = request
                cases[key] = (scene, size)
                reason = engine.unsupported(scene)
                try:
                    images = None if reason else (engine.image(scene, size), engine.objects(scene, size))
                except RenderError as exc:  # beyond this GL's limits (e.g. the light lists' texture)
                    reason, images = str(exc), None
                connection.send(("unsupported", reason) if reason else ("image", images))
            else:
                _, key, frames = request
                scene, size = cases[key]
                connection.send(("samples", time_frames(partial(engine.frame, scene, size), frames)))
        except PglError as exc:
            connection.send(("error", str(exc)))
