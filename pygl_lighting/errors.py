"""Errors a user can cause and fix: each names what was wrong and where."""

from __future__ import annotations

from typing import Any


def json_type(value: Any) -> str:
    """How messages name a JSON value's type: "an object", "an array", "a string", "a number", ..."""
    return {dict: "an object", list: "an array", str: "a string", bool: "a boolean", type(None): "null"}.get(
        type(value), "a number")


class PglError(Exception):
    """Base class of every error the CLI reports as one line (exit status 2), without a traceback."""


class SceneError(PglError):
    """A scene file (or scene data) breaks a rule.

    ``where`` is the field path (``lights[2].attenuation``); ``source`` the file it came from.
    """

    def __init__(self, where: str, rule: str, source: str | None = None) -> None:
        self.where = where
        self.rule = rule
        self.source = source
        prefix = f"{source}: " if source else ""
        location = f"{where}: " if where else ""
        super().__init__(f"{prefix}{location}{rule}")


class MeshError(PglError):
    """A mesh file is missing, unreadable, or holds no usable triangles."""


class TextureError(PglError):
    """A texture image is missing, unreadable, or in a mode we cannot use."""


class ShaderError(PglError):
    """A shader failed to compile or link; the message lists ``file:line: message`` entries."""


class ContextError(PglError):
    """No OpenGL context could be created; the message says what to install."""


class RenderError(PglError):
    """The OpenGL driver refused a render target (e.g. too large for its memory)."""


class ImageError(PglError):
    """An image file is missing or unreadable, or an array is not an image."""


class ImageMismatchError(ImageError):
    """Two images to compare differ in size or channel count; the message names both."""
