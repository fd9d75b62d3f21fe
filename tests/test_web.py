"""The WebGL2 page in a real browser: headless Chromium (SwiftShader) renders each shipped scene
with the ES pairs, and every pixel is checked against the oracle with the browser's own coverage,
the float32 allowance made for SwiftShader's rasteriser (oracle.SWIFTSHADER)."""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from pygl_lighting.model import Scene
from pygl_lighting.oracle import LLVMPIPE, SWIFTSHADER, Rasterizer, float32_reach, reference_image
from pygl_lighting.oracle_report import OracleReport, compare_to_oracle
from pygl_lighting.scene_file import default_scene_path, load_scene
from pygl_lighting.verdict import Tolerance, to_rgba8
from pygl_lighting.web_server import scene_files, serve_in_thread, url_of

from .browser import chromium_page

SIZE = (160, 100)
SCENES = list(scene_files())
READY = "window.pgl && window.pgl.ready"


# The page renders to RGBA8 only, so the check that applies is the RGBA8 one: 1 LSB plus the
# allowance, background exact, no pixel excepted.
TOLERANCE = Tolerance(max_abs=1.0, reason="RGBA8 only (the float view is not checked)")


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """The page's server on a free local port; its first scene, "watched", a copy of the default
    scene in a folder of the test's (so that a test can change the file)."""
    watched = tmp_path_factory.mktemp("web") / "watched.json"
    watched.write_text(default_scene_path().read_text())
    server, _ = serve_in_thread(watched)
    yield server
    server.shutdown()
    server.server_close()


@pytest.fixture(scope="module")
def page(server) -> Iterator[object]:
    """One browser for the module, on the page."""
    with chromium_page(url_of(server, "default_scene"), READY) as page:
        yield page


def browser_render(page, name: str) -> tuple[np.ndarray, np.ndarray]:
    """Scene ``name`` rendered by the page: RGBA8 colour and coverage ids, top row first."""
    return _pixels(page.evaluate("([name, w, h]) => window.pgl.render(name, w, h)", [name, *SIZE]))


def browser_frame(page) -> tuple[np.ndarray, np.ndarray]:
    """The scene on the page's screen (its edits included) rendered at SIZE: colour and ids."""
    return _pixels(page.evaluate("([w, h]) => window.pgl.frame(w, h)", list(SIZE)))


def _pixels(pixels: dict) -> tuple[np.ndarray, np.ndarray]:
    width, height = SIZE
    color = np.array(pixels["color"], np.uint8).reshape(height, width, 4)[::-1]
    ids = np.array(pixels["ids"], np.int32).reshape(height, width, 4)[::-1, :, :2]
    return color, ids


def oracle_report(name: str | Scene, color: np.ndarray, ids: np.ndarray,
                  rasterizer: Rasterizer = SWIFTSHADER) -> OracleReport:
    """The browser's RGBA8 render of scene ``name`` (or the scene itself) against the oracle, as
    ``verify.check_scene`` compares a desktop one: the sides of the switches within reach, the
    allowance with ``rasterizer``'s term."""
    scene = name if isinstance(name, Scene) else load_scene(scene_files()[name])
    reference = reference_image(scene, ids)
    actual = (color / 255.0).astype(np.float32)
    reach = float32_reach(scene, ids, ids[..., 0] > 0, reference, (actual,), rasterizer)
    background8 = to_rgba8(np.asarray(scene.background)) / 255.0  # what an RGBA8 target holds
    return compare_to_oracle(actual, reach.expected[0], ids, tuple(background8), color, reach.allowance, TOLERANCE,
                             ambiguous=reach.ambiguous, undetermined=reach.undetermined)


@pytest.mark.parametrize("name", SCENES)
def test_the_page_renders_each_scene_as_the_oracle_does(page, name):
    color, ids = browser_render(page, name)
    report = oracle_report(name, color, ids)
    assert report.covered_pixels > 0, name
    assert report.passed, report.format()


def test_the_browser_has_the_subpixel_grid_of_the_swiftshader_profile(page):
    """The allowance is made for SwiftShader's grid (oracle.SWIFTSHADER); another rasteriser
    in this place needs its own profile, measured."""
    renderer, bits = page.evaluate("""() => {
        const gl = document.createElement("canvas").getContext("webgl2");
        const info = gl.getExtension("WEBGL_debug_renderer_info");
        return [gl.getParameter(info.UNMASKED_RENDERER_WEBGL), gl.getParameter(gl.SUBPIXEL_BITS)];
    }""")
    assert "SwiftShader" in renderer and bits == SWIFTSHADER.subpixel_bits, (renderer, bits)


@pytest.mark.parametrize("name", SCENES)
def test_the_swiftshader_term_allows_half_a_grid_step_and_no_more(renderer, name):
    """Without a browser: the oracle's own image sampled at a corner of the square that
    SwiftShader's snapped planes may move a sample in passes with its profile (gates crossed
    included) and fails without it; the same image twice as far off fails with it."""
    scene = load_scene(scene_files()[name])
    ids = renderer.render(scene, SIZE, "f1", ids=True).ids
    snap = SWIFTSHADER.plane_snap_pixels

    def moved(steps: float) -> np.ndarray:
        return to_rgba8(reference_image(scene, ids, sample_offset=(steps * snap, -steps * snap)))

    assert oracle_report(name, moved(1.0), ids).passed
    assert not oracle_report(name, moved(1.0), ids, LLVMPIPE).passed
    assert not oracle_report(name, moved(2.0), ids).passed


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
    # two small ones, so that SwiftShader's allowance is seen not to hide a real error:
    # every shininess sent 5 % high,
    ("**/web/pgl.js", lambda text: text.replace(
        "case gl.FLOAT: gl.uniform1f(location, value);",
        'case gl.FLOAT: gl.uniform1f(location, name.endsWith("shininess") ? 1.05 * value : value);', 1)),
    # every light 1 % dimmer (its ambient, diffuse and specular intensities)
    ("**/web/pgl.js", lambda text: text.replace(
        "const values = { ...light.fields };",
        "const values = Object.fromEntries(Object.entries(light.fields).map(([key, value]) => [key, "
        "['ambient', 'diffuse', 'specular'].includes(key) ? value.map((c) => 0.99 * c) : value]));", 1)),
], ids=("broken-es-shader", "wrong-uniform-upload", "shininess-5%-high", "lights-1%-dimmer"))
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


def test_the_controls_edit_a_light_and_a_material_as_the_oracle_of_the_edited_scene(server, page):
    """A light's colour and position and a material's specular colour and shininess, set in the
    page's controls: the page's image is the oracle's of the scene so edited, and not of the file's."""
    page.goto(url_of(server, "default_scene"))
    page.wait_for_function(READY)
    page.fill("#light-1-diffuse", "#ff8000")
    page.fill("#light-1-vector-0", "1.5")
    page.fill("#object-1-specular", "#336699")
    page.fill("#object-1-shininess", "30")
    page.evaluate("() => window.pgl.settled")
    assert page.text_content("#error") == ""
    color, ids = browser_frame(page)
    scene = load_scene(default_scene_path())
    lamp, sphere = scene.lights[1], scene.objects[1]
    edited = replace(scene, lights=(scene.lights[0], replace(lamp, diffuse=(1.0, 128 / 255, 0.0, 1.0),
                                                             vector=(1.5, *lamp.vector[1:]))),
                     objects=(scene.objects[0], replace(sphere, material=replace(
                         sphere.material, specular=(0x33 / 255, 0x66 / 255, 0x99 / 255, 1.0), shininess=30.0)),
                              *scene.objects[2:]))
    report = oracle_report(edited, color, ids)
    assert report.covered_pixels > 0
    assert report.passed, report.format()
    assert not oracle_report(scene, color, ids).passed


def test_the_page_draws_at_device_pixels_and_reloads_a_changed_file(server, page):
    """At a devicePixelRatio of 2 the canvas holds twice its CSS size in pixels; a scene file
    replaced on disk is drawn again from the file, as the oracle says."""
    cdp = page.context.new_cdp_session(page)
    cdp.send("Emulation.setDeviceMetricsOverride", {"width": 400, "height": 160, "deviceScaleFactor": 2,
                                                    "mobile": False})
    try:
        page.goto(url_of(server, "watched"))
        page.wait_for_function(READY)
        sizes = page.evaluate("() => { const c = document.getElementById('view'); "
                              "return [c.width, c.height, c.clientWidth, c.clientHeight]; }")
        assert sizes[:2] == [2 * sizes[2], 2 * sizes[3]] and sizes[2] > 0, sizes
        scene_file = server.RequestHandlerClass.scenes["watched"]
        data = json.loads(scene_file.read_text())
        data["objects"][1]["material"]["diffuse"] = [0.1, 0.8, 0.2]
        _replace_file(scene_file, json.dumps(data))
        page.wait_for_function("window.pgl.reloads === 1")
        color, ids = browser_frame(page)
    finally:
        cdp.send("Emulation.clearDeviceMetricsOverride")
        cdp.detach()
    report = oracle_report(load_scene(scene_file), color, ids)
    assert report.passed, report.format()
    assert not oracle_report(load_scene(default_scene_path()), color, ids).passed


def _replace_file(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` as an editor does: a new file renamed over the old one."""
    new = path.with_suffix(".new")
    new.write_text(text)
    os.replace(new, path)
