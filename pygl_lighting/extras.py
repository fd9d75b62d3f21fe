"""The optional dependencies (pyproject.toml's extras): a command that needs one says so in one
line, naming the extra to install, before it does any work."""

from __future__ import annotations

from importlib.util import find_spec

from .errors import PglError


def require(module: str, extra: str, why: str) -> None:
    """Raise a PglError unless ``module`` can be imported; ``why`` says what needs it."""
    if find_spec(module) is None:
        raise PglError(f"{why} needs {module}, which is not installed: pip install 'pygl_lighting[{extra}]'")
