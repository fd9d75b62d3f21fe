"""The GLSL sources: where they are, and how the host adds #defines to them. No OpenGL here.

Defines go right after the ``#version`` line, followed by ``#line 2`` so that compiler messages
still point at the file's own lines. Sources are never rewritten otherwise.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Sequence
from functools import cache
from pathlib import Path

from .errors import ShaderError
from .knobs import CONFIG_FILE, config_glsl
from .shipped import regenerate, shipped_dir

# The shipped pairs, by shading frequency: (vertex stage, fragment stage).
SHADER_PAIRS = {
    "fragment": ("pgl_per_fragment.vert", "pgl_per_fragment.frag"),  # Phong shading
    "vertex": ("pgl_per_vertex.vert", "pgl_per_vertex.frag"),  # Gouraud shading
    "hybrid": ("pgl_hybrid.vert", "pgl_hybrid.frag"),  # Gouraud terms per vertex, the specular per fragment
}
SOURCE_DIR = "src"  # the sources the shipped files are flattened from (they #include parts)
ES_DIR = "es300"  # the same pairs in GLSL ES 3.00 (WebGL2), made from the desktop files by to_es300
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


def with_defines(source: str, defines: dict[str, int | str], name: str = "<shader>",
                 comments: Sequence[str] = ()) -> str:
    """``source`` with ``#define NAME VALUE`` lines (then the ``comments`` lines, which must be
    GLSL comments) inserted after its ``#version`` line."""
    first, _, rest = source.partition("\n")
    if not first.startswith("#version"):
        raise ShaderError(f"{name}:1: the first line must be the #version directive")
    lines = [first] + [f"#define {key} {value}" for key, value in defines.items()] + [*comments, "#line 2", rest]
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


# GLSL ES 3.00 has no gl_PrimitiveID: with PGL_OUTPUT_ID the host feeds every vertex the index of
# its triangle (a de-indexed mesh, three vertices a triangle) and the fragment stage reads it flat.
ES_PRIMITIVE_ID_ATTRIBUTE = "a_primitive_id"
ES_PRIMITIVE_ID_LOCATION = 5
_ES_PRIMITIVE_ID_VARYING = "v_primitive_id"
_ES_PRECISION = ("precision highp float;", "precision highp int;", "precision highp sampler2D;",
                 "precision highp isampler2D;")


def _es_if_output_id(*lines: str) -> list[str]:
    """``lines`` under PGL_OUTPUT_ID, which may still be undefined here (ES forbids undefined names in #if)."""
    return ["#ifdef PGL_OUTPUT_ID", "#if PGL_OUTPUT_ID", *lines, "#endif", "#endif"]


def to_es300(desktop: str, name: str) -> str:
    """The GLSL ES 3.00 text of flattened desktop shader ``name``: ``#version 300 es``, highp
    defaults, and the coverage id from a flat per-triangle attribute instead of gl_PrimitiveID."""
    first, *rest = desktop.splitlines()
    if first != "#version 330 core":
        raise ShaderError(f"{name}:1: expected '#version 330 core', found {first!r}")
    note = (f"// GLSL ES 3.00 (WebGL2) made from shaders/{name} by `python -m pygl_lighting.shaders`; "
            f"PGL_OUTPUT_ID needs `in int {ES_PRIMITIVE_ID_ATTRIBUTE}` (location {ES_PRIMITIVE_ID_LOCATION}), "
            "the triangle's index at each vertex of a de-indexed mesh.")
    head = ["#version 300 es", note, *_ES_PRECISION]
    if name.endswith(".vert"):
        head += _es_if_output_id(f"layout(location = {ES_PRIMITIVE_ID_LOCATION}) in int {ES_PRIMITIVE_ID_ATTRIBUTE};",
                                 f"flat out int {_ES_PRIMITIVE_ID_VARYING};")
        body = "\n".join(rest)
        main_open = "void main()\n{\n"
        if body.count(main_open) != 1:
            raise ShaderError(f"{name}: expected one 'void main()' followed by '{{' on its own line")
        passed = "\n".join(_es_if_output_id(f"    {_ES_PRIMITIVE_ID_VARYING} = {ES_PRIMITIVE_ID_ATTRIBUTE};"))
        body = body.replace(main_open, f"{main_open}{passed}\n")
    else:
        head += _es_if_output_id(f"flat in int {_ES_PRIMITIVE_ID_VARYING};")
        body = "\n".join(rest).replace("gl_PrimitiveID", _ES_PRIMITIVE_ID_VARYING)
    body = re.sub(r"compiles as-is in(\s*//)? any GL 3\.3 core app",
                  r"compiles as-is in\1 any WebGL2 or OpenGL ES 3.0 app", body)
    return "\n".join([*head, body]) + "\n"


def shipped_texts() -> dict[str, str]:
    """Every shipped file's text, by its path in the shader pack: the flattened desktop pairs and
    their ES 3.00 versions in ``es300/``."""
    texts = {}
    for pair in SHADER_PAIRS.values():
        for name in pair:
            desktop = flatten(name)
            texts[name] = desktop
            texts[f"{ES_DIR}/{name}"] = to_es300(desktop, name)
    return texts


def write_shipped(checkout: Path) -> None:
    """Rewrite the repository ``checkout``'s generated source (``src/pgl_config.glsl``, from
    ``knobs.py``), then every shipped shader from the sources."""
    config = checkout / "shaders" / SOURCE_DIR / CONFIG_FILE
    config.write_text(config_glsl(), encoding="utf-8")
    print(f"wrote shaders/{SOURCE_DIR}/{CONFIG_FILE}")
    (checkout / "shaders" / ES_DIR).mkdir(exist_ok=True)
    for path, text in shipped_texts().items():
        (checkout / "shaders" / path).write_text(text, encoding="utf-8")
        print(f"wrote shaders/{path}")


if __name__ == "__main__":
    sys.exit(regenerate("pygl_lighting.shaders", write_shipped))
