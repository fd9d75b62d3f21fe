"""Folders that live at the repository's top level, where people copy them from, and that the
wheel carries inside the package (pyproject's force-include): ``shaders`` and ``examples``."""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def shipped_dir(name: str) -> Path:
    """The shipped folder ``name``: inside the installed package, or the source tree's top level."""
    installed = Path(str(resources.files("pygl_lighting"))) / name
    if installed.is_dir():
        return installed
    return Path(__file__).resolve().parent.parent / name
