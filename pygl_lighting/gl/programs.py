"""Shader programs, compiled once per variant and cached."""

from __future__ import annotations

import re

import moderngl

from ..errors import ShaderError
from ..shaders import FRAGMENT_SHADER, VERTEX_SHADER, format_compile_log, read_shader, with_defines
from ..variant import ShaderVariant

# moderngl's error text: "GLSL Compiler failed\n\nvertex_shader\n=============\n<driver log>"
_STAGE_HEADER = re.compile(r"^(vertex_shader|fragment_shader)\n=+\n", re.M)
_STAGE_FILES = {"vertex_shader": VERTEX_SHADER, "fragment_shader": FRAGMENT_SHADER}


def compile_program(ctx: moderngl.Context, vertex_source: str, fragment_source: str) -> moderngl.Program:
    """Compile and link; a failure raises ShaderError with ``file:line: message`` lines."""
    try:
        return ctx.program(vertex_shader=vertex_source, fragment_shader=fragment_source)
    except moderngl.Error as exc:
        text = str(exc)
        parts = _STAGE_HEADER.split(text)
        if len(parts) < 3:  # a link error, or a driver that words it differently
            raise ShaderError(f"{VERTEX_SHADER} + {FRAGMENT_SHADER}: {text.strip()}") from None
        logs = [format_compile_log(log, _STAGE_FILES[stage]) for stage, log in zip(parts[1::2], parts[2::2])]
        raise ShaderError("\n".join(logs)) from None


class ProgramCache:
    """One linked program per ShaderVariant, compiled on first use."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self._programs: dict[ShaderVariant, moderngl.Program] = {}
        self.compilations = 0  # how many programs were compiled (the tests check caching with it)

    def get(self, variant: ShaderVariant) -> moderngl.Program:
        """The linked program for ``variant``, compiled the first time it is asked for."""
        program = self._programs.get(variant)
        if program is None:
            program = compile_program(
                self.ctx,
                with_defines(read_shader(VERTEX_SHADER), variant.vertex_defines(), VERTEX_SHADER),
                with_defines(read_shader(FRAGMENT_SHADER), variant.fragment_defines(), FRAGMENT_SHADER),
            )
            self._programs[variant] = program
            self.compilations += 1
        return program
