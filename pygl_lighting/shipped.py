"""Folders that live at the repository's top level, where people copy them from, and that the
wheel carries inside the package (pyproject's force-include): ``shaders``, ``examples``, ``web`` and
``benchmarks/scenes``."""

from __future__ import annotations

import sys
from collections.abc import Callable
from importlib import resources
from pathlib import Path

from .errors import PglError

# What a checkout holds beside the package, and an installed package never does.
_CHECKOUT_MARKS = ("pyproject.toml", "shaders/src")


def shipped_dir(name: str) -> Path:
    """The shipped folder ``name``: inside the installed package, or the source tree's top level."""
    installed = Path(str(resources.files("pygl_lighting"))) / name
    if installed.is_dir():
        return installed
    return Path(__file__).resolve().parent.parent / name


def checkout_dir() -> Path:
    """The repository checkout the package is imported from: the folder above it, if it holds
    pyproject.toml and shaders/src (an installed package has neither beside it)."""
    root = Path(__file__).resolve().parent.parent
    missing = [mark for mark in _CHECKOUT_MARKS if not (root / mark).exists()]
    if missing:
        raise PglError(f"{root}: not a pygl_lighting checkout (expected {' and '.join(missing)} there); "
                       "this rewrites the repository's files: run it with a clone's pygl_lighting imported")
    return root


def regenerate(module: str, write: Callable[[Path], None]) -> int:
    """``python -m module``: ``write`` the repository files it generates into ``checkout_dir()``;
    0, or 2 with one line (what was wrong where) outside a checkout or on a bad source."""
    try:
        write(checkout_dir())
    except PglError as exc:
        print(f"python -m {module}: error: {exc}", file=sys.stderr)
        return 2
    return 0
