"""The example host programs (examples/hosts/): each draws an exported scene without pygl_lighting,
and its image is held to ours (``pygl-lighting render``) within 1 LSB."""

from __future__ import annotations

import ast
import functools
import os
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

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
HOSTS = EXAMPLES / "hosts"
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


def _c_toolchain() -> tuple[list[str], list[str]] | str:
    """(compiler, its flags for GLFW and libepoxy), or why the C host cannot be built here."""
    compiler = shutil.which("cc") or shutil.which("gcc")
    if compiler is None:
        return "no C compiler (scripts/setup.sh installs gcc)"
    if shutil.which("pkg-config") is None:
        return "no pkg-config (scripts/setup.sh installs it)"
    flags = subprocess.run(["pkg-config", "--cflags", "--libs", "glfw3", "epoxy"], capture_output=True, text=True)
    if flags.returncode != 0:
        return "GLFW or libepoxy headers missing (scripts/setup.sh installs libglfw3-dev, libepoxy-dev)"
    return [compiler], flags.stdout.split()


@pytest.fixture(scope="module")
def c_host(tmp_path_factory) -> Path:
    """examples/hosts/glfw_host.c compiled, warnings as errors."""
    toolchain = _c_toolchain()
    if isinstance(toolchain, str):
        pytest.skip(toolchain)
    if not os.environ.get("DISPLAY") and shutil.which("xvfb-run") is None:
        pytest.skip("no display and no xvfb-run (scripts/setup.sh installs xvfb) for GLFW's window")
    compiler, flags = toolchain
    binary = tmp_path_factory.mktemp("c_host") / "glfw_host"
    result = subprocess.run([*compiler, "-O2", "-Wall", "-Wextra", "-Werror", "-o", str(binary),
                             str(HOSTS / "glfw_host.c"), *flags, "-lm"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    return binary


@pytest.mark.parametrize("scene_path", [None, EXAMPLES / "lecture_material_sources.json"],
                         ids=["default scene", "maps with a mirrored wrap"])
def test_the_c_glfw_host_draws_our_image(tmp_path, gl_context, c_host, scene_path):
    scene = load_scene(scene_path)
    export_scene(scene, "glsl330", tmp_path, SIZE)
    out = tmp_path / "host.ppm"
    command = [str(c_host), str(tmp_path), str(out), str(SIZE[0]), str(SIZE[1])]
    if not os.environ.get("DISPLAY"):
        command = ["xvfb-run", "-a", *command]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    with gl_context:
        from pygl_lighting.gl import Renderer

        reference = Renderer(gl_context).render(scene, SIZE, "f1").color[..., :3].copy()
    report = compare_images(np.asarray(Image.open(out).convert("RGB")), reference, flip=False)
    assert report.passed, report.format()


class QuietHandler(SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:
        pass
