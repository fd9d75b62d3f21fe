"""The one place OpenGL contexts are created: headless EGL or OSMesa, or one a window made current;
a core profile for our renderer, or a compatibility one for fixed-function OpenGL (the peer and
reference of ``fixed_function``)."""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any, Literal

import moderngl

from ..errors import ContextError

BACKENDS = ("auto", "egl", "osmesa", "current")
REQUIRED_GL = 330
Profile = Literal["core", "compatibility"]

# OSMesa constants (GL/osmesa.h).
_OSMESA_FORMAT, _OSMESA_RGBA = 0x22, 0x1908
_OSMESA_DEPTH_BITS = 0x30
_OSMESA_PROFILE, _OSMESA_CORE_PROFILE, _OSMESA_COMPAT_PROFILE = 0x33, 0x34, 0x35
_OSMESA_CONTEXT_MAJOR_VERSION, _OSMESA_CONTEXT_MINOR_VERSION = 0x36, 0x37
_GL_UNSIGNED_BYTE = 0x1401
# EGL constants (EGL/egl.h, EGL/eglext.h).
_EGL_PLATFORM_SURFACELESS_MESA, _EGL_OPENGL_API, _EGL_NONE = 0x31DD, 0x30A2, 0x3038

_INSTALL_HINT = (
    "install Mesa's EGL (Debian: apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri) "
    "or OSMesa (Debian: apt-get install libosmesa6)"
)


def create_context(backend: str | None = None, profile: Profile = "core") -> moderngl.Context:
    """An OpenGL >= 3.3 context of ``profile``: core, or compatibility (fixed-function OpenGL
    beside the shaders; headless backends only).

    ``backend`` is ``"egl"`` or ``"osmesa"`` (headless), ``"auto"`` (EGL, then OSMesa if EGL cannot
    start), or ``"current"``: the context a window toolkit (glfw, Qt, ...) has made current, for
    interactive use. ``None`` reads the ``PGL_BACKEND`` environment variable, default ``auto``. The
    backend used is recorded in ``ctx.extra["backend"]``. A compatibility context on EGL is asked
    for as fixed-function programs get one there: the surfaceless platform, ``eglBindAPI(EGL_OPENGL_API)``
    and no profile bit (glcontext, which moderngl's EGL uses, makes core profiles only). Raises
    ContextError, saying what to install, on failure.
    """
    backend = backend or os.environ.get("PGL_BACKEND", "auto")
    if backend not in BACKENDS:
        raise ContextError(f"unknown OpenGL backend {backend!r} (expected one of: {', '.join(BACKENDS)})")
    if profile == "compatibility" and backend == "current":
        raise ContextError("a compatibility-profile context is made headless (egl or osmesa), not taken as current")
    makers: dict[str, Callable[[], moderngl.Context]] = (
        {"egl": _egl, "osmesa": _osmesa, "current": _current} if profile == "core"
        else {"egl": _egl_compatibility, "osmesa": partial(_osmesa, compatibility=True)})
    failures = []
    for name in ("egl", "osmesa") if backend == "auto" else (backend,):
        try:
            ctx = makers[name]()
        except Exception as exc:  # each backend fails in its own way; report them all
            failures.append(f"{name}: {exc}")
            continue
        if ctx.version_code < REQUIRED_GL:
            failures.append(f"{name}: OpenGL {ctx.version_code} is below the required {REQUIRED_GL}")
            continue
        ctx.extra = {**(ctx.extra or {}), "backend": name}
        return ctx
    raise ContextError("cannot create an OpenGL context (" + "; ".join(failures) + "); " + _INSTALL_HINT)


def gl_function(ctx: moderngl.Context, name: str, argtypes: list[Any], restype: Any = None) -> Callable[..., Any]:
    """OpenGL entry point ``name`` for ``ctx`` (made current), for the calls moderngl does not wrap.
    Contexts made here through ctypes (OSMesa, EGL's compatibility profile) look it up in their own
    library; glcontext's EGL and window contexts dispatch through GLVND's libOpenGL."""
    loader = (ctx.extra or {}).get("loader")
    if loader is not None:
        address = loader.proc(name)
        function = ctypes.CFUNCTYPE(restype, *argtypes)(address) if address else None
    else:
        library = ctypes.CDLL(ctypes.util.find_library("OpenGL") or ctypes.util.find_library("GL") or "libGL.so.1")
        function = getattr(library, name, None)
        if function is not None:
            function.restype, function.argtypes = restype, argtypes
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
    """A current OSMesa context drawing into ``surface`` (1x1 RGBA8: we draw into framebuffer objects,
    but OSMesa needs a default framebuffer to be current)."""

    lib: Any
    handle: int
    surface: ctypes.Array

    def proc(self, name: str) -> int:
        """The address of GL function ``name``, 0 if OSMesa has none."""
        return self.lib.OSMesaGetProcAddress(name.encode()) or 0

    def load_opengl_function(self, name: str) -> int:  # what moderngl.init_context asks its loader
        return self.proc(name)


def osmesa_surface(compatibility: bool = False) -> OSMesaSurface:
    """Make an OpenGL 3.3 (or later) OSMesa context current: a core profile, or a compatibility one."""
    lib = ctypes.CDLL(ctypes.util.find_library("OSMesa") or "libOSMesa.so.8")
    lib.OSMesaCreateContextAttribs.restype = ctypes.c_void_p
    lib.OSMesaCreateContextAttribs.argtypes = [ctypes.POINTER(ctypes.c_int), ctypes.c_void_p]
    lib.OSMesaMakeCurrent.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int, ctypes.c_int]
    lib.OSMesaGetProcAddress.restype = ctypes.c_void_p
    lib.OSMesaGetProcAddress.argtypes = [ctypes.c_char_p]
    profile = _OSMESA_COMPAT_PROFILE if compatibility else _OSMESA_CORE_PROFILE
    attributes = (ctypes.c_int * 11)(
        _OSMESA_FORMAT, _OSMESA_RGBA, _OSMESA_DEPTH_BITS, 24, _OSMESA_PROFILE, profile,
        _OSMESA_CONTEXT_MAJOR_VERSION, 3, _OSMESA_CONTEXT_MINOR_VERSION, 3, 0,
    )
    handle = lib.OSMesaCreateContextAttribs(attributes, None)
    if not handle:
        kind = "compatibility" if compatibility else "core"
        raise ContextError(f"OSMesaCreateContextAttribs failed (no OpenGL 3.3 {kind} profile)")
    surface = (ctypes.c_ubyte * 4)()
    if not lib.OSMesaMakeCurrent(handle, surface, _GL_UNSIGNED_BYTE, 1, 1):
        raise ContextError("OSMesaMakeCurrent failed")
    return OSMesaSurface(lib, handle, surface)


def _osmesa(compatibility: bool = False) -> moderngl.Context:
    return _attach(osmesa_surface(compatibility))


@dataclass
class EGLContext:
    """A current EGL context with no surface (it draws into framebuffer objects)."""

    lib: Any
    display: int
    handle: int

    def proc(self, name: str) -> int:
        """The address of GL or EGL function ``name``, 0 if EGL has none."""
        return self.lib.eglGetProcAddress(name.encode()) or 0

    def load_opengl_function(self, name: str) -> int:  # what moderngl.init_context asks its loader
        return self.proc(name)


def _egl_compatibility() -> moderngl.Context:
    lib = ctypes.CDLL(ctypes.util.find_library("EGL") or "libEGL.so.1")
    lib.eglGetProcAddress.restype = ctypes.c_void_p
    lib.eglGetProcAddress.argtypes = [ctypes.c_char_p]
    lib.eglInitialize.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    lib.eglCreateContext.restype = ctypes.c_void_p
    lib.eglCreateContext.argtypes = [ctypes.c_void_p] * 4
    lib.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
    lib.eglGetError.restype = ctypes.c_int
    address = lib.eglGetProcAddress(b"eglGetPlatformDisplayEXT")
    if not address:
        raise ContextError("EGL has no eglGetPlatformDisplayEXT")
    get_display = ctypes.CFUNCTYPE(ctypes.c_void_p, ctypes.c_uint, ctypes.c_void_p, ctypes.c_void_p)(address)
    display = get_display(_EGL_PLATFORM_SURFACELESS_MESA, None, None)  # what EGL_PLATFORM=surfaceless selects
    if not display or not lib.eglInitialize(display, None, None):
        raise ContextError(f"eglInitialize failed on the surfaceless platform (0x{lib.eglGetError():x})")
    if not lib.eglBindAPI(_EGL_OPENGL_API):
        raise ContextError(f"eglBindAPI(EGL_OPENGL_API) failed (0x{lib.eglGetError():x})")
    # No config (EGL_KHR_no_config_context) and no attributes: no version or profile bit asks for
    # the compatibility profile, at the highest version the driver has.
    handle = lib.eglCreateContext(display, None, None, (ctypes.c_int * 1)(_EGL_NONE))
    if not handle:
        raise ContextError(f"eglCreateContext failed (0x{lib.eglGetError():x})")
    if not lib.eglMakeCurrent(display, None, None, handle):
        raise ContextError(f"eglMakeCurrent failed (0x{lib.eglGetError():x})")
    return _attach(EGLContext(lib, display, handle))


def _attach(loader: OSMesaSurface | EGLContext) -> moderngl.Context:
    """moderngl on the context ``loader`` made current, which ``ctx.extra["loader"]`` keeps alive."""
    moderngl.init_context(loader)
    ctx = moderngl.get_context()
    ctx.extra = {"loader": loader}
    return ctx
