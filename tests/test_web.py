"""The WebGL2 page in a real browser: headless Chromium (SwiftShader) renders each shipped scene
with the ES pairs, and every pixel is checked against the oracle with the browser's own coverage."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from pygl_lighting.oracle import float32_allowance, reference_image
from pygl_lighting.oracle_report import OracleReport, compare_to_oracle
from pygl_lighting.scene_file import load_scene
from pygl_lighting.verdict import Tolerance, to_rgba8
from pygl_lighting.web_server import scene_files, serve_in_thread, url_of

from .browser import SWIFTSHADER_BAD_PIXELS, chromium_page

SIZE = (160, 100)
SCENES = list(scene_files())
READY = "window.pgl && window.pgl.ready"


def tolerance(name: str) -> Tolerance:
    """The page renders to RGBA8 only, so the check that applies is the RGBA8 one: 1 LSB plus the
    float32 allowance, background exact; and SwiftShader's measured exceptions."""
    allowed = SWIFTSHADER_BAD_PIXELS.get(name, 0)
    reason = "RGBA8 only (the float view is not checked)" + (
        f"; {allowed} pixels for SwiftShader's coarser subpixel and subtexel precision" if allowed else "")
    return Tolerance(max_abs=1.0, allowed_bad_pixels=allowed, reason=reason)


@pytest.fixture(scope="module")
def page() -> Iterator[object]:
    """One browser for the module, on the page served from a free local port."""
    server, _ = serve_in_thread()
    try:
        with chromium_page(url_of(server), READY) as page:
            yield page
    finally:
        server.shutdown()
        server.server_close()


def browser_render(page, name: str) -> tuple[np.ndarray, np.ndarray]:
    """Scene ``name`` rendered by the page: RGBA8 colour and coverage ids, top row first."""
    width, height = SIZE
    pixels = page.evaluate("([name, w, h]) => window.pgl.render(name, w, h)", [name, width, height])
    color = np.array(pixels["color"], np.uint8).reshape(height, width, 4)[::-1]
    ids = np.array(pixels["ids"], np.int32).reshape(height, width, 4)[::-1, :, :2]
    return color, ids


def oracle_report(name: str, color: np.ndarray, ids: np.ndarray) -> OracleReport:
    scene = load_scene(scene_files()[name])
    reference = reference_image(scene, ids)
    allowance = float32_allowance(scene, ids, ids[..., 0] > 0)
    background8 = to_rgba8(np.asarray(scene.background)) / 255.0  # what an RGBA8 target holds
    return compare_to_oracle((color / 255.0).astype(np.float32), reference, ids, tuple(background8), color,
                             allowance, tolerance(name))


@pytest.mark.parametrize("name", SCENES)
def test_the_page_renders_each_scene_as_the_oracle_does(page, name):
    color, ids = browser_render(page, name)
    report = oracle_report(name, color, ids)
    assert report.covered_pixels > 0, name
    assert report.passed, report.format()


def _routed(page, pattern: str, edit) -> None:
    """Serve the files matching ``pattern`` edited by ``edit`` (text -> text) from now on."""
    def handle(route):
        response = route.fetch()
        route.fulfill(response=response, body=edit(response.text()))
    page.route(pattern, handle)


@pytest.mark.parametrize(("pattern", "edit"), [
    # a broken ES shader: the lit colour at 90 % (a wrong image, not a compile error)
    ("**/shaders/es300/pgl_per_fragment.frag",
     lambda text: text.replace("o_color = pgl_texture_environment(", "o_color = 0.9 * pgl_texture_environment(", 1)),
    # a wrong uniform upload: every mat3 sent transposed
    ("**/web/pgl.js", lambda text: text.replace("gl.uniformMatrix3fv(location, false, value)",
                                                "gl.uniformMatrix3fv(location, true, value)", 1)),
], ids=("broken-es-shader", "wrong-uniform-upload"))
def test_a_broken_shader_or_upload_fails_the_check(page, pattern, edit):
    """The check above can fail: one deliberate mistake in the shader or in the JavaScript."""
    name = SCENES[0]
    _routed(page, pattern, edit)
    try:
        page.reload()
        page.wait_for_function(READY)
        color, ids = browser_render(page, name)
    finally:
        page.unroute(pattern)
        page.reload()
        page.wait_for_function(READY)
    assert not oracle_report(name, color, ids).passed
