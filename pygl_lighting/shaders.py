"""The GLSL sources: where they are, and how the host adds #defines to them. No OpenGL here.

Defines go right after the ``#version`` line, followed by ``#line 2`` so that compiler messages
still point at the file's own lines. Sources are never rewritten otherwise.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

from .errors import ShaderError
from .shipped import shipped_dir

# The shipped pairs, by shading frequency: (vertex stage, fragment stage).
SHADER_PAIRS = {
    "fragment": ("pgl_per_fragment.vert", "pgl_per_fragment.frag"),  # Phong shading
    "vertex": ("pgl_per_vertex.vert", "pgl_per_vertex.frag"),  # Gouraud shading
}
SOURCE_DIR = "src"  # the sources the shipped files are flattened from (they #include parts)
_INCLUDE = '#include "'


def shader_dir() -> Path:
    """The shader pack: inside the installed package, or the repository's top-level ``shaders/``."""
    return shipped_dir("shaders")


@cache
def read_shader(name: str) -> str:
    """The text of shader file ``name`` from the shader pack, read once."""
    path = shader_dir() / name
    try:
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ShaderError(f"{path}: cannot read shader ({exc.strerror})") from None


def with_defines(source: str, defines: dict[str, int | str], name: str = "<shader>") -> str:
    """``source`` with ``#define NAME VALUE`` lines inserted after its ``#version`` line."""
    first, _, rest = source.partition("\n")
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


def flatten(name: str) -> str:
    """The standalone text of shipped shader ``name``: its source in ``shaders/src`` with every
    ``#include "part"`` line replaced by that part, and a line saying so after ``#version``."""
    source = shader_dir() / SOURCE_DIR / name

    def expand(path: Path) -> list[str]:
        lines = []
        for line in path.read_text(encoding="utf-8").splitlines():
            stripped = line.strip()
            if stripped.startswith(_INCLUDE) and stripped.endswith('"'):
                lines += expand(path.parent / stripped[len(_INCLUDE):-1])
            else:
                lines.append(line)
        return lines

    first, *rest = expand(source)
    note = f"// Generated from shaders/{SOURCE_DIR}/{name} by `python -m pygl_lighting.shaders`: edit that source."
    return "\n".join([first, note, *rest]) + "\n"


def main() -> None:
    """Rewrite every shipped shader from its sources."""
    for pair in SHADER_PAIRS.values():
        for name in pair:
            (shader_dir() / name).write_text(flatten(name), encoding="utf-8")
            print(f"wrote shaders/{name}")


if __name__ == "__main__":
    main()
