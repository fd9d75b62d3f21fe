"""The WebGL2 page in a real browser: headless Chromium (SwiftShader) renders each shipped scene
with the ES pairs, and every pixel is checked against the oracle with the browser's own coverage."""

from __future__ import annotations

import shutil
import tempfile
from collections.abc import Iterator

import numpy as np
import pytest

from pygl_lighting.oracle import float32_allowance, reference_image
from pygl_lighting.oracle_report import OracleReport, compare_to_oracle
from pygl_lighting.scene_file import load_scene
from pygl_lighting.verdict import Tolerance, to_rgba8
from pygl_lighting.web_server import scene_files, serve_in_thread, url_of

CHROMIUM = shutil.which("chromium")
# DESIGN.md §6: these flags give WebGL2 on SwiftShader with nothing reaching the network.
CHROMIUM_ARGS = ["--no-sandbox", "--no-first-run", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--disable-quic"]
SIZE = (160, 100)
SCENES = list(scene_files())
# The page renders to RGBA8 only, so the check that applies is the RGBA8 one: 1 LSB plus the float32
# allowance, background exact. SwiftShader is coarser than llvmpipe (for which the allowance is
# made) in two places, measured at 160x100 (bad pixels / covered): its subpixel grid on triangles
# about a pixel across (the default scene's torus: 15 / 10056, up to 6 LSB) and its texel
# selection (the material-sources scene's nearest-filtered checker floor flips texels at checker
# edges, 82 / 9766; its bilinear torus up to 11 LSB); the Phong-vs-Blinn scene: 2 / 4240.
SWIFTSHADER_BAD_PIXELS = {"default_scene": 20, "lecture_material_sources": 100, "lecture_phong_vs_blinn": 4}


def tolerance(name: str) -> Tolerance:
    allowed = SWIFTSHADER_BAD_PIXELS.get(name, 0)
    reason = "RGBA8 only (the float view is not checked)" + (
        f"; {allowed} pixels for SwiftShader's coarser subpixel and subtexel precision" if allowed else "")
    return Tolerance(max_abs=1.0, allowed_bad_pixels=allowed, reason=reason)

playwright_api = pytest.importorskip("playwright.sync_api", reason="Playwright missing: pip install -e '.[web]'")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="chromium missing: scripts/setup.sh installs it")


@pytest.fixture(scope="module")
def page() -> Iterator[object]:
    """One browser for the module, on the page served from a free local port."""
    server, _ = serve_in_thread()
    with tempfile.TemporaryDirectory() as profile, playwright_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch_persistent_context(profile, executable_path=CHROMIUM, headless=True,
                                                                args=CHROMIUM_ARGS)
        page = browser.new_page()
        page.goto(url_of(server))
        page.wait_for_function("window.pgl && window.pgl.ready")
        yield page
        browser.close()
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
        page.wait_for_function("window.pgl && window.pgl.ready")
        color, ids = browser_render(page, name)
    finally:
        page.unroute(pattern)
        page.reload()
        page.wait_for_function("window.pgl && window.pgl.ready")
    assert not oracle_report(name, color, ids).passed
