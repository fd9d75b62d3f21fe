"""Render a scene with OpenGL's own fixed-function lighting (glLight, glMaterial, glLightModel) on a
compatibility-profile OSMesa context: the reference the gl21 profile must match.

Run as ``python tests/fixed_function.py SCENE.json WIDTHxHEIGHT OUT.npy``; it writes the RGBA8 image,
top row first. A separate process, because OSMesa's context would displace the test's own.
Fixed-function GL has no Phong (R.V) model, so scenes must use Blinn-Phong; it can take colour
terms from the vertex colour only as GL_COLOR_MATERIAL does (one term, or ambient and diffuse), and
maps only as the texture environment (GL_MODULATE), with the texels uploaded as float32 like ours.
"""

from __future__ import annotations

import ctypes
import sys

import numpy as np

from pygl_lighting.float32 import gpu_float
from pygl_lighting.geometry import build_mesh
from pygl_lighting.gl.context import osmesa_surface
from pygl_lighting.model import MATERIAL_TERMS
from pygl_lighting.scene_file import load_scene
from pygl_lighting.textures import load_texture
from pygl_lighting.transforms import model_matrix, projection_matrix, view_matrix

GL = {  # the enums used, from GL/gl.h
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
}
WRAP = {"repeat": "REPEAT", "clamp": "CLAMP_TO_EDGE", "mirror": "MIRRORED_REPEAT", "border": "CLAMP_TO_BORDER"}


def render(scene_path: str, width: int, height: int) -> np.ndarray:
    osmesa = osmesa_surface((width, height), version=(2, 1), compatibility=True)

    def gl(name: str, *argtypes):
        return ctypes.CFUNCTYPE(None, *argtypes)(osmesa.proc(name))

    u, i, f, p = ctypes.c_uint, ctypes.c_int, ctypes.c_float, ctypes.c_void_p
    enable, clear_color, clear = gl("glEnable", u), gl("glClearColor", f, f, f, f), gl("glClear", u)
    matrix_mode, load_matrix = gl("glMatrixMode", u), gl("glLoadMatrixf", p)
    light_fv, light_f = gl("glLightfv", u, u, p), gl("glLightf", u, u, f)
    model_fv, model_i = gl("glLightModelfv", u, p), gl("glLightModeli", u, i)
    material_fv, material_f = gl("glMaterialfv", u, u, p), gl("glMaterialf", u, u, f)
    client_state, vertex_pointer = gl("glEnableClientState", u), gl("glVertexPointer", i, u, i, p)
    normal_pointer, draw = gl("glNormalPointer", u, i, p), gl("glDrawElements", u, i, u, p)
    read_pixels, viewport, shade_model = gl("glReadPixels", i, i, i, i, u, u, p), gl("glViewport", i, i, i, i), \
        gl("glShadeModel", u)
    disable, disable_client, color_material = gl("glDisable", u), gl("glDisableClientState", u), gl("glColorMaterial", u, u)
    color_pointer, texcoord_pointer = gl("glColorPointer", i, u, i, p), gl("glTexCoordPointer", i, u, i, p)
    tex_image, tex_parameter = gl("glTexImage2D", u, i, i, i, i, i, u, u, p), gl("glTexParameteri", u, u, i)
    tex_env, gen_textures, bind_texture = gl("glTexEnvi", u, u, i), gl("glGenTextures", i, p), gl("glBindTexture", u, u)
    tex_parameter_fv = gl("glTexParameterfv", u, u, p)

    def floats(*values) -> ctypes.Array:
        return (ctypes.c_float * len(values))(*values)

    def load(m: np.ndarray) -> None:
        load_matrix(np.ascontiguousarray(m.T, np.float32).ctypes.data)

    scene = load_scene(scene_path)
    assert scene.specular_model == "blinn-phong", "fixed-function OpenGL has no Phong (R.V) model"
    viewport(0, 0, width, height)
    clear_color(*scene.background)
    clear(GL["COLOR_BUFFER_BIT"] | GL["DEPTH_BUFFER_BIT"])
    for capability in ("DEPTH_TEST", "LIGHTING", "NORMALIZE"):
        enable(GL[capability])
    shade_model(GL["SMOOTH"])
    matrix_mode(GL["PROJECTION"])
    load(projection_matrix(scene.camera, width / height))
    matrix_mode(GL["MODELVIEW"])
    view = view_matrix(scene.camera)
    load(view)  # light positions and spot directions are transformed by it when given
    model_fv(GL["LIGHT_MODEL_AMBIENT"], floats(*scene.global_ambient))
    model_i(GL["LIGHT_MODEL_LOCAL_VIEWER"], int(scene.local_viewer))
    model_i(GL["LIGHT_MODEL_TWO_SIDE"], int(scene.two_sided))
    model_i(GL["LIGHT_MODEL_COLOR_CONTROL"], GL["SEPARATE_SPECULAR_COLOR" if scene.separate_specular else "SINGLE_COLOR"])
    tex_env(GL["TEXTURE_ENV"], GL["TEXTURE_ENV_MODE"], GL["MODULATE"])
    for n, light in enumerate(scene.lights):
        name = GL["LIGHT0"] + n
        enable(name)
        for term in ("ambient", "diffuse", "specular"):
            light_fv(name, GL[term.upper()], floats(*getattr(light, term)))
        light_fv(name, GL["POSITION"], floats(*light.vector, float(light.type == "positional")))
        light_fv(name, GL["SPOT_DIRECTION"], floats(*light.spot_direction))
        light_f(name, GL["SPOT_CUTOFF"], light.spot_cutoff_deg)
        light_f(name, GL["SPOT_EXPONENT"], gpu_float(light.spot_exponent))
        for key, c in zip(("CONSTANT", "LINEAR", "QUADRATIC"), light.attenuation):
            light_f(name, GL[f"{key}_ATTENUATION"], c)
    client_state(GL["VERTEX_ARRAY"])
    client_state(GL["NORMAL_ARRAY"])
    for obj in scene.objects:
        load(view @ model_matrix(obj.transform))
        sides = [("FRONT", obj.material), ("BACK", obj.back_material or obj.material)]
        for face, material in sides:
            for term in ("emission", "ambient", "diffuse", "specular"):
                material_fv(GL[face], GL[term.upper()], floats(*getattr(material, term)))
            material_f(GL[face], GL["SHININESS"], gpu_float(material.shininess))
        mesh = build_mesh(obj.mesh)
        positions = np.ascontiguousarray(mesh.positions, np.float32)
        normals = np.ascontiguousarray(mesh.normals, np.float32)
        indices = np.ascontiguousarray(mesh.indices, np.uint32)
        vertex_pointer(3, GL["FLOAT"], 0, positions.ctypes.data)
        normal_pointer(GL["FLOAT"], 0, normals.ctypes.data)
        from_vertex = [t for t in MATERIAL_TERMS if obj.sources.of(t) != "object"]
        assert all(obj.sources.of(t) == "vertex" for t in from_vertex), "fixed-function GL has no material maps"
        colors = np.ascontiguousarray(mesh.colors, np.float32) if from_vertex else None
        if colors is not None:
            mode = {("ambient", "diffuse"): "AMBIENT_AND_DIFFUSE"}.get(tuple(from_vertex), from_vertex[0].upper())
            assert mode == "AMBIENT_AND_DIFFUSE" or len(from_vertex) == 1, "GL_COLOR_MATERIAL takes one term"
            color_material(GL["FRONT_AND_BACK"], GL[mode])
            enable(GL["COLOR_MATERIAL"])
            client_state(GL["COLOR_ARRAY"])
            color_pointer(4, GL["FLOAT"], 0, colors.ctypes.data)
        texcoords = np.ascontiguousarray(mesh.texcoords, np.float32) if obj.texture else None
        if texcoords is not None:
            texels = np.ascontiguousarray(load_texture(obj.texture.path), np.float32)
            name = (ctypes.c_uint * 1)()
            gen_textures(1, name)
            bind_texture(GL["TEXTURE_2D"], name[0])
            tex_image(GL["TEXTURE_2D"], 0, GL["RGBA32F"], texels.shape[1], texels.shape[0], 0, GL["RGBA"], GL["FLOAT"],
                      texels.ctypes.data)
            texture_filter = GL["NEAREST" if obj.texture.filter == "nearest" else "LINEAR"]
            for parameter, value in (("TEXTURE_MIN_FILTER", texture_filter), ("TEXTURE_MAG_FILTER", texture_filter),
                                     ("TEXTURE_WRAP_S", GL[WRAP[obj.texture.wrap[0]]]),
                                     ("TEXTURE_WRAP_T", GL[WRAP[obj.texture.wrap[1]]])):
                tex_parameter(GL["TEXTURE_2D"], GL[parameter], value)
            tex_parameter_fv(GL["TEXTURE_2D"], GL["TEXTURE_BORDER_COLOR"], floats(*obj.texture.border_color))
            enable(GL["TEXTURE_2D"])
            client_state(GL["TEXTURE_COORD_ARRAY"])
            texcoord_pointer(2, GL["FLOAT"], 0, texcoords.ctypes.data)
        draw(GL["TRIANGLES"], indices.size, GL["UNSIGNED_INT"], indices.ctypes.data)
        for capability, array in (("COLOR_MATERIAL", "COLOR_ARRAY"), ("TEXTURE_2D", "TEXTURE_COORD_ARRAY")):
            disable(GL[capability])
            disable_client(GL[array])
    pixels = np.empty((height, width, 4), np.uint8)
    read_pixels(0, 0, width, height, GL["RGBA"], GL["UNSIGNED_BYTE"], pixels.ctypes.data)
    return pixels[::-1].copy()


if __name__ == "__main__":
    scene_file, size, out = sys.argv[1:4]
    w, h = (int(v) for v in size.split("x"))
    np.save(out, render(scene_file, w, h))
