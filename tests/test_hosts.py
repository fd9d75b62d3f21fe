"""The example host programs (examples/hosts/): each draws an exported scene without pygl_lighting,
and its image is held to ours (``pygl-lighting render``) within 1 LSB."""

from __future__ import annotations

import ast
import functools
import shutil
import subprocess
import sys
import threading
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from pygl_lighting.export import export_scene
from pygl_lighting.image_diff import compare_images
from pygl_lighting.scene_file import load_scene
from pygl_lighting.web_server import serve_in_thread, url_of

from .browser import chromium_page
from .test_web import READY, browser_render

HOSTS = Path(__file__).resolve().parents[1] / "examples" / "hosts"
SIZE = (160, 100)


@pytest.fixture(scope="module")
def ours(gl_context) -> np.ndarray:
    """The default scene as pygl-lighting render draws it (RGBA8, top row first)."""
    from pygl_lighting.gl import Renderer

    with gl_context:
        return Renderer(gl_context).render(load_scene(), SIZE, "f1").color.copy()


def test_the_python_host_imports_only_moderngl_numpy_and_pillow():
    tree = ast.parse((HOSTS / "moderngl_host.py").read_text())
    modules = {alias.name.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.Import) for alias in node.names}
    modules |= {node.module.split(".")[0] for node in ast.walk(tree) if isinstance(node, ast.ImportFrom) and node.module}
    assert modules == {"__future__", "argparse", "base64", "json", "pathlib", "moderngl", "numpy", "PIL"}


def test_the_python_moderngl_host_draws_our_image(tmp_path, ours):
    export_scene(load_scene(), "glsl330", tmp_path, SIZE)
    out = tmp_path / "host.png"
    result = subprocess.run([sys.executable, str(HOSTS / "moderngl_host.py"), str(tmp_path), str(out),
                             "--size", f"{SIZE[0]}x{SIZE[1]}"], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    report = compare_images(np.asarray(Image.open(out)), ours, flip=False)
    assert report.passed, report.format()


def test_the_single_file_webgl2_host_draws_the_pages_image(tmp_path):
    """In the same browser as the WebGL2 page (whose image test_web checks against the oracle): a
    rasterizer of its own (SwiftShader) covers edge pixels differently from ours (llvmpipe)."""
    export_scene(load_scene(), "glsl300es", tmp_path, SIZE)
    shutil.copy(HOSTS / "webgl2_minimal.html", tmp_path)
    handler = functools.partial(QuietHandler, directory=str(tmp_path))
    host_server = ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=host_server.serve_forever, daemon=True).start()
    page_server, _ = serve_in_thread()
    try:
        with chromium_page(url_of(page_server), READY) as page:
            color, _ = browser_render(page, "default_scene")
            page.goto(f"http://127.0.0.1:{host_server.server_address[1]}/webgl2_minimal.html?size={SIZE[0]}x{SIZE[1]}")
            page.wait_for_function("window.hostReady")
            pixels = np.array(page.evaluate("window.hostPixels()"), np.uint8).reshape(SIZE[1], SIZE[0], 4)[::-1]
    finally:
        for server in (host_server, page_server):
            server.shutdown()
            server.server_close()
    report = compare_images(pixels, color, flip=False)
    assert report.passed, report.format()


class QuietHandler(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:
        pass
