"""Shader programs, compiled once per variant and cached."""

from __future__ import annotations

import re
from collections import OrderedDict
from collections.abc import Callable

import moderngl

from ..errors import ShaderError
from ..interface import defines
from ..shaders import SHADER_PAIRS, format_compile_log, read_shader, with_defines
from ..variant import ShaderVariant

# moderngl's error text: "GLSL Compiler failed\n\nvertex_shader\n=============\n<driver log>"
_STAGE_HEADER = re.compile(r"^(vertex_shader|fragment_shader)\n=+\n", re.M)


def compile_program(
    ctx: moderngl.Context, vertex_source: str, fragment_source: str, names: tuple[str, str] = SHADER_PAIRS["fragment"]
) -> moderngl.Program:
    """Compile and link; a failure raises ShaderError with ``file:line: message`` lines, the files
    being ``names`` (vertex, fragment)."""
    try:
        return ctx.program(vertex_shader=vertex_source, fragment_shader=fragment_source)
    except moderngl.Error as exc:
        text = str(exc)
        parts = _STAGE_HEADER.split(text)
        if len(parts) < 3:  # a link error, or a driver that words it differently
            raise ShaderError(f"{names[0]} + {names[1]}: {text.strip()}") from None
        files = {"vertex_shader": names[0], "fragment_shader": names[1]}
        logs = [format_compile_log(log, files[stage]) for stage, log in zip(parts[1::2], parts[2::2])]
        raise ShaderError("\n".join(logs)) from None


class ProgramCache:
    """One linked program per ShaderVariant, compiled on first use from the texts ``read`` gives
    for a file name (None: the shipped pack's, ``read_shader``); ``trim`` releases the least
    recently used ones beyond a bound."""

    def __init__(self, ctx: moderngl.Context, read: Callable[[str], str] | None = None) -> None:
        self.ctx = ctx
        self._read = read
        self._programs: OrderedDict[ShaderVariant, moderngl.Program] = OrderedDict()
        self.compilations = 0  # how many programs were compiled (the tests check caching with it)

    def __len__(self) -> int:
        return len(self._programs)

    def get(self, variant: ShaderVariant) -> moderngl.Program:
        """The linked program for ``variant``, compiled the first time it is asked for."""
        program = self._programs.get(variant)
        if program is not None:
            self._programs.move_to_end(variant)
        else:
            vertex, fragment = self.sources(variant)
            program = compile_program(self.ctx, vertex, fragment, SHADER_PAIRS[variant.shading])
            self._programs[variant] = program
            self.compilations += 1
        return program

    def sources(self, variant: ShaderVariant) -> tuple[str, str]:
        """The (vertex, fragment) texts ``variant`` compiles from: the files with its defines written in."""
        read = self._read or read_shader
        vertex, fragment = (with_defines(read(name), defines(variant), name) for name in SHADER_PAIRS[variant.shading])
        return vertex, fragment

    def trim(self, keep: int) -> list[ShaderVariant]:
        """Release the least recently used programs beyond ``keep``; the variants released."""
        released = []
        while len(self._programs) > keep:
            variant, program = self._programs.popitem(last=False)
            program.release()
            released.append(variant)
        return released

    def release(self) -> None:
        """Free every program compiled so far."""
        for program in self._programs.values():
            program.release()
        self._programs.clear()
