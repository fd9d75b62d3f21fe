"""Headless Chromium for the tests of the WebGL2 page and the JavaScript host (DESIGN.md §6)."""

from __future__ import annotations

import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager

import pytest

CHROMIUM = shutil.which("chromium")
# WebGL2 on SwiftShader with nothing reaching the network.
CHROMIUM_ARGS = ["--no-sandbox", "--no-first-run", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--disable-quic"]
# SwiftShader is coarser than llvmpipe (for which the oracle's float32 allowance is made) in two
# places, measured at 160x100 (pixels beyond 1 LSB plus the allowance / covered): its subpixel grid
# on triangles about a pixel across (the default scene's torus: 15 / 10056, up to 6 LSB) and its
# texel selection (the material-sources scene's nearest-filtered checker floor flips texels at
# checker edges, 82 / 9766; its bilinear torus is up to 11 LSB off); Phong-vs-Blinn: 2 / 4240; the
# specular-gate scene's broad highlights: 2 / 4240, up to 3 LSB; the shading-frequencies scene's
# coarse spheres: 4, the per-vertex sphere's silhouette (up to 36 LSB) and tight highlights.
SWIFTSHADER_BAD_PIXELS = {"default_scene": 20, "lecture_material_sources": 100, "lecture_phong_vs_blinn": 4,
                          "lecture_shading_frequencies": 4, "specular_gate": 4}


@contextmanager
def chromium_page(url: str, ready: str) -> Iterator[object]:
    """A page of headless Chromium at ``url``, once the JavaScript expression ``ready`` is true;
    skips the test where Chromium or Playwright is missing."""
    if CHROMIUM is None:
        pytest.skip("chromium missing: scripts/setup.sh installs it")
    sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright missing: pip install -e '.[web]'")
    with tempfile.TemporaryDirectory() as profile, sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch_persistent_context(profile, executable_path=CHROMIUM, headless=True,
                                                                args=CHROMIUM_ARGS)
        try:
            page = browser.new_page()
            page.goto(url)
            page.wait_for_function(ready)
            yield page
        finally:
            browser.close()
