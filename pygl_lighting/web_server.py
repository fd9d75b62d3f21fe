"""``pygl-lighting serve``: the WebGL2 page on a local HTTP server. No OpenGL here.

It serves only what the page needs: the page's files (``web/``), the shader pack's ES pairs
(``shaders/es300/``), the list of scenes, each scene as the page draws it (``export.web_scene``,
with the page's edits applied: ``web_edits``) and each scene file's stamp, which the page polls to
reload a file that changed. It binds 127.0.0.1 unless told otherwise, lists no folder, and answers
404 for any path that is not a regular file inside those roots after resolving ``..``,
percent-encoding and symbolic links.
"""

from __future__ import annotations

import json
import mimetypes
import threading
from functools import lru_cache
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import ClassVar
from urllib.parse import parse_qs, unquote, urlsplit

from .errors import PglError
from .lab.scene_watch import file_stamp
from .scene_file import default_scene_path, load_scene
from .shaders import ES_DIR, shader_dir
from .shipped import shipped_dir
from .web_edits import page_scene

HOST = "127.0.0.1"
SCENE_SIZE = (960, 540)  # the aspect the exported plan assumes; the page recomputes the projection
_TYPES = {".js": "text/javascript", ".html": "text/html", ".css": "text/css", ".json": "application/json",
          ".vert": "text/plain", ".frag": "text/plain"}


def web_dir() -> Path:
    """The page's files: inside the installed package, or the repository's top-level ``web/``."""
    return shipped_dir("web")


def scene_files(first: str | Path | None = None) -> dict[str, Path]:
    """The scenes the page's panel offers, by name: ``first`` (if given), the built-in scene, and
    the shipped examples."""
    paths = [Path(first)] if first else []
    paths += [default_scene_path(), *sorted(shipped_dir("examples").glob("*.json"))]
    return {path.stem: path.resolve() for path in dict.fromkeys(p.resolve() for p in paths)}


def inside(root: Path, relative: str) -> Path | None:
    """The regular file ``relative`` names under ``root``, or None if it is not one or lies
    outside ``root`` once ``..`` and symbolic links are resolved."""
    root = root.resolve()
    try:
        path = (root / relative).resolve()
    except (OSError, RuntimeError):
        return None
    return path if path.is_relative_to(root) and path.is_file() else None


class _Handler(BaseHTTPRequestHandler):
    scenes: ClassVar[dict[str, Path]]  # set by make_server, per server

    def log_message(self, format: str, *args: object) -> None:
        pass  # the URL printed at start is the whole interface; a log per request is noise

    def do_GET(self) -> None:
        url = urlsplit(self.path)
        route = unquote(url.path)
        if route in ("/", "/index.html"):
            self._file(inside(web_dir(), "index.html"))
        elif route == "/scenes.json":
            self._json(list(self.scenes))
        elif route == "/scene.json":
            query = parse_qs(url.query)
            self._scene(query.get("name", [""])[0], query.get("edits", [""])[0])
        elif route == "/scene-stamp.json":
            self._stamp(parse_qs(url.query).get("name", [""])[0])
        elif route.startswith("/web/"):
            self._file(inside(web_dir(), route[len("/web/"):]))
        elif route.startswith(f"/shaders/{ES_DIR}/"):
            self._file(inside(shader_dir() / ES_DIR, route[len(f"/shaders/{ES_DIR}/"):]))
        else:
            self._file(None)

    def _scene(self, name: str, edits: str) -> None:
        path = self.scenes.get(name)
        if path is None:
            self.send_error(HTTPStatus.NOT_FOUND, f"no scene {name!r}")
            return
        try:
            data = _scene_json(path, file_stamp(path), edits)
        except PglError as exc:
            self.send_error(HTTPStatus.UNPROCESSABLE_ENTITY, str(exc).splitlines()[0])
            return
        self._send(data, "application/json")

    def _stamp(self, name: str) -> None:
        path = self.scenes.get(name)
        if path is None:
            self.send_error(HTTPStatus.NOT_FOUND, f"no scene {name!r}")
            return
        self._json({"stamp": file_stamp(path)})

    def _json(self, value: object) -> None:
        self._send(json.dumps(value).encode(), "application/json")

    def _file(self, path: Path | None) -> None:
        if path is None:
            self.send_error(HTTPStatus.NOT_FOUND)
            return
        kind = _TYPES.get(path.suffix) or mimetypes.guess_type(path.name)[0] or "application/octet-stream"
        self._send(path.read_bytes(), kind)

    def _send(self, body: bytes, kind: str) -> None:
        self.send_response(HTTPStatus.OK)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        self.wfile.write(body)


@lru_cache(maxsize=64)  # a file version and an edit an entry: a dragged slider sends many edits
def _scene_json(path: Path, stamp: tuple[int, int, int] | None, edits: str) -> bytes:
    """The page's JSON for the scene file at ``path`` with ``edits`` (JSON, or empty), made again
    when the file changes (its ``stamp``)."""
    return json.dumps(page_scene(load_scene(path), SCENE_SIZE, edits)).encode()


def make_server(first_scene: str | Path | None = None, port: int = 0, host: str = HOST) -> ThreadingHTTPServer:
    """A server for the page, not yet serving (``port`` 0 picks a free one)."""
    handler = type("Handler", (_Handler,), {"scenes": scene_files(first_scene)})
    return ThreadingHTTPServer((host, port), handler)


def url_of(server: ThreadingHTTPServer, scene: str | None = None) -> str:
    """The page's address on ``server``, showing ``scene`` first when given."""
    host, port = server.server_address[:2]
    host = host.decode() if isinstance(host, bytes) else host
    return f"http://{host}:{port}/" + (f"?scene={scene}" if scene else "")


def serve(first_scene: str | Path | None, port: int) -> None:
    """Serve the page until interrupted, after printing its URL."""
    try:
        server = make_server(first_scene, port)
    except OSError as exc:
        raise PglError(f"--port {port}: cannot listen on {HOST} ({exc.strerror or exc})") from None
    first = next(iter(server.RequestHandlerClass.scenes))  # type: ignore[attr-defined]
    print(f"serving the WebGL2 page at {url_of(server, first)} (Ctrl-C stops)", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()


def serve_in_thread(first_scene: str | Path | None = None) -> tuple[ThreadingHTTPServer, threading.Thread]:
    """A server on a free port, serving from a daemon thread (for tests and scripts)."""
    server = make_server(first_scene)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    return server, thread
