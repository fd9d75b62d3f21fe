"""Headless Chromium (Debian's, driven by Playwright) for the tests of the WebGL2 page and the JavaScript host."""

from __future__ import annotations

import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager

import pytest

CHROMIUM = shutil.which("chromium")
# WebGL2 on SwiftShader with nothing reaching the network (this machine has none: Chromium's background
# connections would each be refused).
CHROMIUM_ARGS = ["--no-sandbox", "--no-first-run", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--disable-quic"]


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
