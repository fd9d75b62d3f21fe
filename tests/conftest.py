"""Shared fixtures: one OpenGL context for the whole run, checked for GL errors around each test.

Session-scoped means one per process: under ``pytest -n auto`` (pytest-xdist) every worker makes
its own context at its first GL test and keeps it; a context is never shared between processes.
"""

from __future__ import annotations

import moderngl
import pytest
from hypothesis import settings

# The default run is derandomized, so CI sees the same examples every time; explore new ones
# with --hypothesis-profile=thorough.
settings.register_profile("default", max_examples=20, derandomize=True)
settings.register_profile("thorough", max_examples=400)
settings.load_profile("default")

from pygl_lighting.gl import Renderer, create_context  # noqa: E402 (after the profiles, which the plugin may use)


@pytest.fixture(scope="session")
def gl_context() -> moderngl.Context:
    return create_context()


@pytest.fixture
def ctx(gl_context: moderngl.Context):
    # Made current for the test: a test that creates another context (the CLI does) makes that one
    # current, and GL calls go to whichever context is current, not to the one they name.
    with gl_context:
        assert gl_context.error == "GL_NO_ERROR"
        yield gl_context
        assert gl_context.error == "GL_NO_ERROR"


@pytest.fixture(scope="session")
def session_renderer(gl_context: moderngl.Context) -> Renderer:
    return Renderer(gl_context)


@pytest.fixture
def renderer(ctx: moderngl.Context, session_renderer: Renderer) -> Renderer:
    return session_renderer
