"""The GLSL sources: where they are, and how the host adds #defines to them. No OpenGL here.

Defines go right after the ``#version`` line, followed by ``#line 2`` so that compiler messages
still point at the file's own lines. Sources are never rewritten otherwise.
"""

from __future__ import annotations

import re
from functools import lru_cache
from importlib import resources
from pathlib import Path

from .errors import ShaderError

VERTEX_SHADER = "pgl_lighting.vert"
FRAGMENT_SHADER = "pgl_lighting.frag"


def shader_dir() -> Path:
    """The shader pack: inside the installed package, or the repository's top-level ``shaders/``."""
    installed = Path(str(resources.files("pygl_lighting"))) / "shaders"
    if installed.is_dir():
        return installed
    return Path(__file__).resolve().parent.parent / "shaders"


@lru_cache(maxsize=None)
def read_shader(name: str) -> str:
    """The text of shader file ``name`` from the shader pack, read once."""
    path = shader_dir() / name
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ShaderError(f"{path}: cannot read shader ({exc.strerror})") from None


def with_defines(source: str, defines: dict[str, int | str], name: str = "<shader>") -> str:
    """``source`` with ``#define NAME VALUE`` lines inserted after its ``#version`` line."""
    first, newline, rest = source.partition("\n")
    if not first.startswith("#version"):
        raise ShaderError(f"{name}:1: the first line must be the #version directive")
    lines = [first] + [f"#define {key} {value}" for key, value in defines.items()] + ["#line 2", rest]
    return "\n".join(lines)


# Mesa: "0:12(5): error: ..."; NVIDIA: "0(12) : error C0000: ..."; glslang: "ERROR: 0:12: ..."
_LOG_LINE = re.compile(r"^(?:ERROR: |WARNING: )?\d+[:(](\d+)\)?(?:\(\d+\))?\s*:\s*(.*)$")


def format_compile_log(log: str, name: str) -> str:
    """A driver's compile log as ``file:line: message`` lines (unrecognised lines kept as they are)."""
    out = []
    for raw in log.splitlines():
        raw = raw.strip()
        if not raw:
            continue
        m = _LOG_LINE.match(raw)
        out.append(f"{name}:{m.group(1)}: {m.group(2)}" if m else raw)
    return "\n".join(out)
