"""OpenGL's own fixed-function lighting (glLight, glMaterial, glLightModel) on a compatibility-profile
context, EGL's (the path ours takes) or OSMesa's: the reference the gl21 profile must match, and a
peer the bench times ours against.

Fixed-function GL has no Phong (R.V) model, so scenes must use Blinn-Phong; it can take colour
terms from the vertex colour only as GL_COLOR_MATERIAL does (one term, or ambient and diffuse), and
maps only as the texture environment (GL_MODULATE), with the texels uploaded as float32 like ours.
Meshes live in vertex buffer objects and the image in a framebuffer object of RGBA8 and 24-bit depth,
as our renderer's do, so a frame costs what a tuned fixed-function program's would.

The context becomes the process's current one, and moderngl's (it displaces ours), hence the
command line, run in a process of its own: ``python -m pygl_lighting.gl.fixed_function SCENE.json
WIDTHxHEIGHT OUT.npy [egl|osmesa]`` writes the RGBA8 image, top row first.
"""

from __future__ import annotations

import ctypes
import sys
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import RenderError
from ..float32 import gpu_float
from ..geometry import Mesh, build_mesh
from ..model import (
    MATERIAL_TERMS,
    MAX_LIGHTS,
    MaterialTerm,
    MeshSource,
    Scene,
    SceneObject,
    TextureMap,
    specular_model_of,
)
from ..scene_file import load_scene
from ..textures import load_texture
from ..transforms import model_matrix, projection_matrix, view_matrix
from .context import create_context, gl_function

GL = {  # the enums used, from GL/gl.h and GL/glext.h
    "COLOR_BUFFER_BIT": 0x4000, "DEPTH_BUFFER_BIT": 0x100, "DEPTH_TEST": 0x0B71, "LIGHTING": 0x0B50,
    "NORMALIZE": 0x0BA1, "LIGHT0": 0x4000, "PROJECTION": 0x1701, "MODELVIEW": 0x1700,
    "AMBIENT": 0x1200, "DIFFUSE": 0x1201, "SPECULAR": 0x1202, "POSITION": 0x1203, "SPOT_DIRECTION": 0x1204,
    "SPOT_EXPONENT": 0x1205, "SPOT_CUTOFF": 0x1206, "CONSTANT_ATTENUATION": 0x1207,
    "LINEAR_ATTENUATION": 0x1208, "QUADRATIC_ATTENUATION": 0x1209, "EMISSION": 0x1600, "SHININESS": 0x1601,
    "FRONT": 0x0404, "BACK": 0x0405, "FRONT_AND_BACK": 0x0408, "LIGHT_MODEL_AMBIENT": 0x0B53,
    "LIGHT_MODEL_LOCAL_VIEWER": 0x0B51, "LIGHT_MODEL_TWO_SIDE": 0x0B52, "SMOOTH": 0x1D01,
    "VERTEX_ARRAY": 0x8074, "NORMAL_ARRAY": 0x8075, "FLOAT": 0x1406, "TRIANGLES": 0x0004,
    "UNSIGNED_INT": 0x1405, "UNSIGNED_BYTE": 0x1401, "RGBA": 0x1908,
    "COLOR_MATERIAL": 0x0B57, "AMBIENT_AND_DIFFUSE": 0x1602, "COLOR_ARRAY": 0x8076,
    "TEXTURE_COORD_ARRAY": 0x8078, "TEXTURE_2D": 0x0DE1, "RGBA32F": 0x8814, "TEXTURE_MIN_FILTER": 0x2801,
    "TEXTURE_MAG_FILTER": 0x2800, "NEAREST": 0x2600, "LINEAR": 0x2601, "TEXTURE_WRAP_S": 0x2802,
    "TEXTURE_WRAP_T": 0x2803, "REPEAT": 0x2901, "CLAMP_TO_EDGE": 0x812F, "MIRRORED_REPEAT": 0x8370,
    "TEXTURE_ENV": 0x2300, "TEXTURE_ENV_MODE": 0x2200, "MODULATE": 0x2100,
    "LIGHT_MODEL_COLOR_CONTROL": 0x81F8, "SINGLE_COLOR": 0x81F9, "SEPARATE_SPECULAR_COLOR": 0x81FA,
    "CLAMP_TO_BORDER": 0x812D, "TEXTURE_BORDER_COLOR": 0x1004,
    "ARRAY_BUFFER": 0x8892, "ELEMENT_ARRAY_BUFFER": 0x8893, "STATIC_DRAW": 0x88E4,
    "FRAMEBUFFER": 0x8D40, "RENDERBUFFER": 0x8D41, "RGBA8": 0x8058, "DEPTH_COMPONENT24": 0x81A6,
    "COLOR_ATTACHMENT0": 0x8CE0, "DEPTH_ATTACHMENT": 0x8D00, "FRAMEBUFFER_COMPLETE": 0x8CD5,
}
WRAP = {"repeat": "REPEAT", "clamp": "CLAMP_TO_EDGE", "mirror": "MIRRORED_REPEAT", "border": "CLAMP_TO_BORDER"}

_u, _i, _f, _p, _z = ctypes.c_uint, ctypes.c_int, ctypes.c_float, ctypes.c_void_p, ctypes.c_ssize_t
# The entry points used: name -> (return type, argument types).
_FUNCTIONS: dict[str, tuple[Any, list[Any]]] = {
    "glEnable": (None, [_u]), "glDisable": (None, [_u]), "glClearColor": (None, [_f] * 4), "glClear": (None, [_u]),
    "glViewport": (None, [_i] * 4), "glShadeModel": (None, [_u]), "glFinish": (None, []),
    "glMatrixMode": (None, [_u]), "glLoadMatrixf": (None, [_p]),
    "glLightfv": (None, [_u, _u, _p]), "glLightf": (None, [_u, _u, _f]),
    "glLightModelfv": (None, [_u, _p]), "glLightModeli": (None, [_u, _i]),
    "glMaterialfv": (None, [_u, _u, _p]), "glMaterialf": (None, [_u, _u, _f]), "glColorMaterial": (None, [_u, _u]),
    "glEnableClientState": (None, [_u]), "glDisableClientState": (None, [_u]),
    "glVertexPointer": (None, [_i, _u, _i, _p]), "glNormalPointer": (None, [_u, _i, _p]),
    "glColorPointer": (None, [_i, _u, _i, _p]), "glTexCoordPointer": (None, [_i, _u, _i, _p]),
    "glDrawElements": (None, [_u, _i, _u, _p]), "glReadPixels": (None, [_i, _i, _i, _i, _u, _u, _p]),
    "glGenTextures": (None, [_i, _p]), "glBindTexture": (None, [_u, _u]), "glTexEnvi": (None, [_u, _u, _i]),
    "glTexImage2D": (None, [_u, _i, _i, _i, _i, _i, _u, _u, _p]), "glTexParameteri": (None, [_u, _u, _i]),
    "glTexParameterfv": (None, [_u, _u, _p]),
    "glGenBuffers": (None, [_i, _p]), "glBindBuffer": (None, [_u, _u]), "glBufferData": (None, [_u, _z, _p, _u]),
    "glGenFramebuffers": (None, [_i, _p]), "glBindFramebuffer": (None, [_u, _u]),
    "glGenRenderbuffers": (None, [_i, _p]), "glBindRenderbuffer": (None, [_u, _u]),
    "glRenderbufferStorage": (None, [_u, _u, _i, _i]), "glFramebufferRenderbuffer": (None, [_u, _u, _u, _u]),
    "glCheckFramebufferStatus": (_u, [_u]),
}
# The vertex arrays, by Mesh field: (client state, pointer function, components; glNormalPointer takes none).
_ARRAYS = {
    "positions": ("VERTEX_ARRAY", "glVertexPointer", 3), "normals": ("NORMAL_ARRAY", "glNormalPointer", None),
    "colors": ("COLOR_ARRAY", "glColorPointer", 4), "texcoords": ("TEXTURE_COORD_ARRAY", "glTexCoordPointer", 2),
}


def unsupported(scene: Scene) -> str | None:
    """What in ``scene`` fixed-function OpenGL cannot express, or None if it can render it."""
    if len(scene.lights) > MAX_LIGHTS:
        return f"fixed-function OpenGL has {MAX_LIGHTS} lights, not {len(scene.lights)}"
    if any(specular_model_of(scene, obj) != "blinn-phong" for obj in scene.objects):
        return "fixed-function OpenGL has no Phong (R.V) model"
    for obj in scene.objects:
        terms = _vertex_terms(obj)
        if any(obj.sources.of(term) != "vertex" for term in terms):
            return f"object {obj.name!r}: fixed-function OpenGL has no material maps"
        if "shininess" in terms:
            return f"object {obj.name!r}: fixed-function OpenGL has no per-vertex gloss"
        if len(terms) > 1 and terms != ("ambient", "diffuse"):
            return f"object {obj.name!r}: GL_COLOR_MATERIAL takes one term, or ambient and diffuse"
    return None


def _vertex_terms(obj: SceneObject) -> tuple[MaterialTerm, ...]:
    """The material terms ``obj`` takes from somewhere other than its constants."""
    return tuple(t for t in MATERIAL_TERMS if obj.sources.of(t) != "object")


def _floats(*values: float) -> ctypes.Array:
    return (ctypes.c_float * len(values))(*values)


def _name(generate) -> int:
    """One new object name from a glGen* function."""
    name = (ctypes.c_uint * 1)()
    generate(1, name)
    return name[0]


@dataclass
class _Buffers:
    """A mesh's vertex buffer objects, by Mesh field ("indices" included); the count of indices."""

    mesh: Mesh
    names: dict[str, int]
    count: int


class FixedFunctionRenderer:
    """Renders scenes with fixed-function OpenGL on its own compatibility-profile context of
    ``backend`` ("egl" or "osmesa", as ``create_context``), made current on creation. Meshes, maps
    and targets are uploaded or created once and reused."""

    def __init__(self, backend: str = "egl") -> None:
        self.ctx = create_context(backend, "compatibility")  # we draw into FBOs
        self.gl: dict[str, Any] = {name: gl_function(self.ctx, name, arguments, result)
                                   for name, (result, arguments) in _FUNCTIONS.items()}
        self._targets: dict[tuple[int, int], int] = {}
        self._meshes: dict[MeshSource, _Buffers] = {}
        self._textures: dict[TextureMap, int] = {}

    @property
    def info(self) -> str:
        """The driver's GL_RENDERER and GL_VERSION, and the backend."""
        return f"{self.ctx.info['GL_RENDERER']}, OpenGL {self.ctx.info['GL_VERSION']} via {self.ctx.extra['backend']}"

    def render(self, scene: Scene, size: tuple[int, int]) -> np.ndarray:
        """Draw ``scene`` at ``size`` = (width, height) and read it back: RGBA8, top row first."""
        self.draw(scene, size)
        width, height = size
        pixels = np.empty((height, width, 4), np.uint8)
        self.gl["glReadPixels"](0, 0, width, height, GL["RGBA"], GL["UNSIGNED_BYTE"], pixels.ctypes.data)
        return pixels[::-1].copy()

    def finish(self) -> None:
        """Wait until the GL has finished drawing (glFinish)."""
        self.gl["glFinish"]()

    def draw(self, scene: Scene, size: tuple[int, int]) -> None:
        """Draw ``scene`` into the cached target of ``size``, setting all state, as a frame does;
        RenderError if fixed-function OpenGL cannot express the scene."""
        reason = unsupported(scene)
        if reason is not None:
            raise RenderError(f"{scene.source}: {reason}")
        gl = self.gl
        gl["glBindFramebuffer"](GL["FRAMEBUFFER"], self._target(size))
        gl["glViewport"](0, 0, *size)
        gl["glClearColor"](*scene.background)
        gl["glClear"](GL["COLOR_BUFFER_BIT"] | GL["DEPTH_BUFFER_BIT"])
        for capability in ("DEPTH_TEST", "LIGHTING", "NORMALIZE"):
            gl["glEnable"](GL[capability])
        gl["glShadeModel"](GL["SMOOTH"])
        gl["glMatrixMode"](GL["PROJECTION"])
        self._load_matrix(projection_matrix(scene.camera, size[0] / size[1]))
        gl["glMatrixMode"](GL["MODELVIEW"])
        view = view_matrix(scene.camera)
        self._load_matrix(view)  # light positions and spot directions are transformed by it when given
        self._set_light_model(scene)
        for obj in scene.objects:
            self._load_matrix(view @ model_matrix(obj.transform))
            self._set_materials(obj)
            self._draw_object(obj)

    def _load_matrix(self, m: np.ndarray) -> None:
        self.gl["glLoadMatrixf"](np.ascontiguousarray(m.T, np.float32).ctypes.data)

    def _set_light_model(self, scene: Scene) -> None:
        gl = self.gl
        gl["glLightModelfv"](GL["LIGHT_MODEL_AMBIENT"], _floats(*scene.global_ambient))
        gl["glLightModeli"](GL["LIGHT_MODEL_LOCAL_VIEWER"], int(scene.local_viewer))
        gl["glLightModeli"](GL["LIGHT_MODEL_TWO_SIDE"], int(scene.two_sided))
        control = "SEPARATE_SPECULAR_COLOR" if scene.separate_specular else "SINGLE_COLOR"
        gl["glLightModeli"](GL["LIGHT_MODEL_COLOR_CONTROL"], GL[control])
        gl["glTexEnvi"](GL["TEXTURE_ENV"], GL["TEXTURE_ENV_MODE"], GL["MODULATE"])
        for n, light in enumerate(scene.lights):
            name = GL["LIGHT0"] + n
            gl["glEnable"](name)
            for term in ("ambient", "diffuse", "specular"):
                gl["glLightfv"](name, GL[term.upper()], _floats(*getattr(light, term)))
            gl["glLightfv"](name, GL["POSITION"], _floats(*light.vector, float(light.type == "positional")))
            gl["glLightfv"](name, GL["SPOT_DIRECTION"], _floats(*light.spot_direction))
            gl["glLightf"](name, GL["SPOT_CUTOFF"], light.spot_cutoff_deg)
            gl["glLightf"](name, GL["SPOT_EXPONENT"], gpu_float(light.spot_exponent))
            for key, c in zip(("CONSTANT", "LINEAR", "QUADRATIC"), light.attenuation):
                gl["glLightf"](name, GL[f"{key}_ATTENUATION"], c)

    def _set_materials(self, obj: SceneObject) -> None:
        for face, material in (("FRONT", obj.material), ("BACK", obj.back_material or obj.material)):
            for term in ("emission", "ambient", "diffuse", "specular"):
                self.gl["glMaterialfv"](GL[face], GL[term.upper()], _floats(*getattr(material, term)))
            self.gl["glMaterialf"](GL[face], GL["SHININESS"], gpu_float(material.shininess))

    def _draw_object(self, obj: SceneObject) -> None:
        gl = self.gl
        buffers = self._mesh(obj.mesh)
        fields = ["positions", "normals"]
        terms = _vertex_terms(obj)
        if terms:
            mode = "AMBIENT_AND_DIFFUSE" if terms == ("ambient", "diffuse") else terms[0].upper()
            gl["glColorMaterial"](GL["FRONT_AND_BACK"], GL[mode])
            gl["glEnable"](GL["COLOR_MATERIAL"])
            fields.append("colors")
        if obj.texture is not None:
            gl["glBindTexture"](GL["TEXTURE_2D"], self._texture(obj.texture))
            gl["glEnable"](GL["TEXTURE_2D"])
            fields.append("texcoords")
        for field in fields:
            array, pointer, components = _ARRAYS[field]
            gl["glEnableClientState"](GL[array])
            gl["glBindBuffer"](GL["ARRAY_BUFFER"], self._buffer(buffers, field))
            gl[pointer](*(() if components is None else (components,)), GL["FLOAT"], 0, None)
        gl["glBindBuffer"](GL["ELEMENT_ARRAY_BUFFER"], buffers.names["indices"])
        gl["glDrawElements"](GL["TRIANGLES"], buffers.count, GL["UNSIGNED_INT"], None)
        for field in fields:
            gl["glDisableClientState"](GL[_ARRAYS[field][0]])
        gl["glDisable"](GL["COLOR_MATERIAL"])
        gl["glDisable"](GL["TEXTURE_2D"])

    def _mesh(self, source: MeshSource) -> _Buffers:
        buffers = self._meshes.get(source)
        if buffers is None:
            mesh = build_mesh(source)
            buffers = self._meshes[source] = _Buffers(mesh, {}, int(mesh.indices.size))
            indices = np.ascontiguousarray(mesh.indices, np.uint32)
            buffers.names["indices"] = self._upload(GL["ELEMENT_ARRAY_BUFFER"], indices)
        return buffers

    def _buffer(self, buffers: _Buffers, field: str) -> int:
        """The buffer of a vertex attribute (a Mesh field), uploaded on first use."""
        if field not in buffers.names:
            buffers.names[field] = self._upload(GL["ARRAY_BUFFER"], np.ascontiguousarray(getattr(buffers.mesh, field),
                                                                                       np.float32))
        return buffers.names[field]

    def _upload(self, target: int, data: np.ndarray) -> int:
        name = _name(self.gl["glGenBuffers"])
        self.gl["glBindBuffer"](target, name)
        self.gl["glBufferData"](target, data.nbytes, data.ctypes.data, GL["STATIC_DRAW"])
        return name

    def _texture(self, texture: TextureMap) -> int:
        name = self._textures.get(texture)
        if name is None:
            gl = self.gl
            texels = np.ascontiguousarray(load_texture(texture.path), np.float32)
            name = self._textures[texture] = _name(gl["glGenTextures"])
            gl["glBindTexture"](GL["TEXTURE_2D"], name)
            gl["glTexImage2D"](GL["TEXTURE_2D"], 0, GL["RGBA32F"], texels.shape[1], texels.shape[0], 0, GL["RGBA"],
                               GL["FLOAT"], texels.ctypes.data)
            texture_filter = GL["NEAREST" if texture.filter == "nearest" else "LINEAR"]
            for parameter, value in (("TEXTURE_MIN_FILTER", texture_filter), ("TEXTURE_MAG_FILTER", texture_filter),
                                     ("TEXTURE_WRAP_S", GL[WRAP[texture.wrap[0]]]),
                                     ("TEXTURE_WRAP_T", GL[WRAP[texture.wrap[1]]])):
                gl["glTexParameteri"](GL["TEXTURE_2D"], GL[parameter], value)
            gl["glTexParameterfv"](GL["TEXTURE_2D"], GL["TEXTURE_BORDER_COLOR"], _floats(*texture.border_color))
        return name

    def _target(self, size: tuple[int, int]) -> int:
        """The framebuffer object of ``size``: an RGBA8 and a 24-bit depth renderbuffer."""
        framebuffer = self._targets.get(size)
        if framebuffer is None:
            gl = self.gl
            framebuffer = _name(gl["glGenFramebuffers"])
            gl["glBindFramebuffer"](GL["FRAMEBUFFER"], framebuffer)
            for attachment, storage in (("COLOR_ATTACHMENT0", "RGBA8"), ("DEPTH_ATTACHMENT", "DEPTH_COMPONENT24")):
                renderbuffer = _name(gl["glGenRenderbuffers"])
                gl["glBindRenderbuffer"](GL["RENDERBUFFER"], renderbuffer)
                gl["glRenderbufferStorage"](GL["RENDERBUFFER"], GL[storage], *size)
                gl["glFramebufferRenderbuffer"](GL["FRAMEBUFFER"], GL[attachment], GL["RENDERBUFFER"], renderbuffer)
            if gl["glCheckFramebufferStatus"](GL["FRAMEBUFFER"]) != GL["FRAMEBUFFER_COMPLETE"]:
                raise RenderError(f"cannot create a {size[0]}x{size[1]} fixed-function render target")
            self._targets[size] = framebuffer
        return framebuffer


if __name__ == "__main__":
    scene_file, size_text, out, *backend = sys.argv[1:]
    width, height = (int(v) for v in size_text.split("x"))
    np.save(out, FixedFunctionRenderer(*backend).render(load_scene(scene_file), (width, height)))
