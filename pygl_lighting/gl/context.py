"""The one place OpenGL contexts are created: headless EGL or OSMesa, or one a window made current."""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import moderngl

from ..errors import ContextError

BACKENDS = ("auto", "egl", "osmesa", "current")
REQUIRED_GL = 330

# OSMesa constants (GL/osmesa.h).
_OSMESA_FORMAT, _OSMESA_RGBA = 0x22, 0x1908
_OSMESA_DEPTH_BITS = 0x30
_OSMESA_PROFILE, _OSMESA_CORE_PROFILE, _OSMESA_COMPAT_PROFILE = 0x33, 0x34, 0x35
_OSMESA_CONTEXT_MAJOR_VERSION, _OSMESA_CONTEXT_MINOR_VERSION = 0x36, 0x37
_GL_UNSIGNED_BYTE = 0x1401

_INSTALL_HINT = (
    "install Mesa's EGL (Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri) "
    "or OSMesa (Debian: apt-get install libosmesa6)"
)


def create_context(backend: str | None = None) -> moderngl.Context:
    """An OpenGL >= 3.3 core context.

    ``backend`` is ``"egl"`` or ``"osmesa"`` (headless), ``"auto"`` (EGL, then OSMesa if EGL cannot
    start), or ``"current"``: the context a window toolkit (glfw, Qt, ...) has made current, for
    interactive use. ``None`` reads the ``PGL_BACKEND`` environment variable, default ``auto``. The
    backend used is recorded in ``ctx.extra["backend"]``. Raises ContextError, saying what to
    install, on failure.
    """
    backend = backend or os.environ.get("PGL_BACKEND", "auto")
    if backend not in BACKENDS:
        raise ContextError(f"unknown OpenGL backend {backend!r} (expected one of: {', '.join(BACKENDS)})")
    failures = []
    for name in ("egl", "osmesa") if backend == "auto" else (backend,):
        try:
            ctx = {"egl": _egl, "osmesa": _osmesa, "current": _current}[name]()
        except Exception as exc:  # each backend fails in its own way; report them all
            failures.append(f"{name}: {exc}")
            continue
        if ctx.version_code < REQUIRED_GL:
            failures.append(f"{name}: OpenGL {ctx.version_code} is below the required {REQUIRED_GL}")
            continue
        ctx.extra = {**(ctx.extra or {}), "backend": name}
        return ctx
    raise ContextError("cannot create an OpenGL context (" + "; ".join(failures) + "); " + _INSTALL_HINT)


def gl_function(ctx: moderngl.Context, name: str, argtypes: list[Any]) -> Callable[..., Any]:
    """OpenGL entry point ``name`` for ``ctx`` (made current), for the few calls moderngl does not
    wrap. OSMesa has its own entry points; EGL and window contexts dispatch through GLVND's libOpenGL."""
    osmesa = (ctx.extra or {}).get("osmesa")
    if osmesa is not None:
        address = osmesa.proc(name)
        function = ctypes.CFUNCTYPE(None, *argtypes)(address) if address else None
    else:
        library = ctypes.CDLL(ctypes.util.find_library("OpenGL") or ctypes.util.find_library("GL") or "libGL.so.1")
        function = getattr(library, name, None)
        if function is not None:
            function.restype, function.argtypes = None, argtypes
    if function is None:
        raise ContextError(f"the OpenGL driver has no {name}")
    return function


def _egl() -> moderngl.Context:
    # moderngl's stub types the **settings values as dicts; glcontext takes backend="egl".
    return moderngl.create_context(standalone=True, backend="egl", require=REQUIRED_GL)  # type: ignore[arg-type]


def _current() -> moderngl.Context:
    return moderngl.create_context(require=REQUIRED_GL)


@dataclass
class OSMesaSurface:
    """A current OSMesa context drawing into ``surface`` (RGBA8, bottom row first)."""

    lib: Any
    handle: int
    surface: ctypes.Array
    size: tuple[int, int]

    def proc(self, name: str) -> int:
        """The address of GL function ``name``, 0 if OSMesa has none."""
        return self.lib.OSMesaGetProcAddress(name.encode()) or 0

    def load_opengl_function(self, name: str) -> int:  # what moderngl.init_context asks its loader
        return self.proc(name)


def osmesa_surface(size: tuple[int, int] = (1, 1), version: tuple[int, int] = (3, 3),
                   compatibility: bool = False) -> OSMesaSurface:
    """Make an OSMesa context current, drawing into its own RGBA8 buffer of ``size``: a core profile
    for ``create_context("osmesa")``, or a compatibility one (the tests' fixed-function reference)."""
    lib = ctypes.CDLL(ctypes.util.find_library("OSMesa") or "libOSMesa.so.8")
    lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
    lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
    lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int]
    lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
    lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
    profile = _OSMESA_COMPAT_PROFILE if compatibility else _OSMESA_CORE_PROFILE
    attributes = (ctypes.c_int * 11)(
        _OSMESA_FORMAT, _OSMESA_RGBA, _OSMESA_DEPTH_BITS, 24, _OSMESA_PROFILE, profile,
        _OSMESA_CONTEXT_MAJOR_VERSION, version[0], _OSMESA_CONTEXT_MINOR_VERSION, version[1], 0,
    )
    handle = lib.OSMesaCreateContextAttribs(attributes, None)
    if not handle:
        kind = "compatibility" if compatibility else "core"
        raise ContextError(f"OSMesaCreateContextAttribs failed (no OpenGL {version[0]}.{version[1]} {kind} profile)")
    surface = (ctypes.c_ubyte * (size[0] * size[1] * 4))()
    if not lib.OSMesaMakeCurrent(handle, surface, _GL_UNSIGNED_BYTE, *size):
        raise ContextError("OSMesaMakeCurrent failed")
    return OSMesaSurface(lib, handle, surface, size)


def _osmesa() -> moderngl.Context:
    # OSMesa needs a default framebuffer to be current; we render to our own FBOs, so 1x1 will do.
    osmesa = osmesa_surface()
    moderngl.init_context(osmesa)
    ctx = moderngl.get_context()
    ctx.extra = {"osmesa": osmesa}  # keep it alive as long as the context
    return ctx
