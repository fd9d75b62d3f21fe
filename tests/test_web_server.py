"""``pygl-lighting serve``'s server: only the page, the ES pairs and the scenes, on 127.0.0.1."""

from __future__ import annotations

import http.client
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from pygl_lighting import web_server
from pygl_lighting.web_server import inside, scene_files, serve_in_thread

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def server(tmp_path, monkeypatch):
    """The server with its page folder in tmp_path/web, holding index.html, app.js and a symbolic
    link to a file outside it; tmp_path/secret.txt lies next to that folder."""
    page = tmp_path / "web"
    page.mkdir()
    (page / "index.html").write_text("<html>page</html>")
    (page / "app.js").write_text("// app")
    (page / "sub").mkdir()
    (tmp_path / "secret.txt").write_text("the secret text")
    (page / "link.js").symlink_to(tmp_path / "secret.txt")
    monkeypatch.setattr(web_server, "web_dir", lambda: page)
    server, _ = serve_in_thread()
    yield server
    server.shutdown()
    server.server_close()


def get(server, path: str) -> tuple[int, bytes]:
    host, port = server.server_address[:2]
    connection = http.client.HTTPConnection(host, port, timeout=30)
    connection.request("GET", path)
    response = connection.getresponse()
    return response.status, response.read()


def test_it_listens_on_the_loopback_address_only(server):
    assert server.server_address[0] == "127.0.0.1"


def test_it_serves_the_page_the_scenes_and_the_es_shaders(server):
    assert get(server, "/") == (200, b"<html>page</html>")
    assert get(server, "/web/app.js") == (200, b"// app")
    status, body = get(server, "/scenes.json")
    assert status == 200 and json.loads(body) == list(scene_files())
    status, body = get(server, "/shaders/es300/pgl_per_fragment.frag")
    assert status == 200 and body.startswith(b"#version 300 es\n")
    status, body = get(server, "/scene.json?name=default_scene")
    assert status == 200 and json.loads(body)["format"] == "pygl-lighting-scene-data/1"


@pytest.mark.parametrize("path", [
    "/web/../secret.txt", "/web/%2e%2e/secret.txt", "/web/%2E%2E%2Fsecret.txt", "/web/..%2fsecret.txt",
    "/web/link.js",  # a symbolic link out of the folder
    "/web/", "/web/sub", "/web/sub/",  # no folder listings
    "/shaders/es300/../pgl_per_fragment.frag", "/shaders/src/pgl_config.glsl", "/shaders/es300/",
    "/scene.json?name=../secret", "/scene.json", "/etc/passwd", "//etc/passwd",
])
def test_nothing_outside_its_roots_and_no_listing(server, path):
    status, body = get(server, path)
    assert status == 404, (path, body[:80])
    assert b"the secret text" not in body


def test_inside_resolves_before_it_decides(tmp_path):
    (tmp_path / "a.txt").write_text("a")
    assert inside(tmp_path, "a.txt") == (tmp_path / "a.txt").resolve()
    assert inside(tmp_path / "missing", "../a.txt") is None
    assert inside(tmp_path, "") is None  # the folder itself


def test_serve_prints_the_url_and_serves_until_stopped(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    process = subprocess.Popen([sys.executable, "-m", "pygl_lighting", "serve", "--port", "0"], cwd=tmp_path, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        line = process.stdout.readline()
        assert line.startswith("serving the WebGL2 page at http://127.0.0.1:"), line + process.stderr.read()
        url = line.split()[5]
        host_port = url.removeprefix("http://").split("/")[0]
        connection = http.client.HTTPConnection(host_port, timeout=30)
        connection.request("GET", "/")
        assert connection.getresponse().status == 200
    finally:
        process.terminate()
        process.wait(timeout=30)


def test_serve_with_a_bad_scene_is_a_one_line_error(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    result = subprocess.run([sys.executable, "-m", "pygl_lighting", "serve", "missing.json"], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2 and result.stderr.count("\n") == 1 and "missing.json" in result.stderr
