"""Render a scene with OpenGL's own fixed-function lighting (glLight, glMaterial, glLightModel) on a
compatibility-profile OSMesa context: the reference the gl21 profile must match.

Run as ``python tests/fixed_function.py SCENE.json WIDTHxHEIGHT OUT.npy``; it writes the RGBA8 image,
top row first. A separate process, because OSMesa's context would displace the test's own.
Fixed-function GL has no Phong (R.V) model, so scenes must use Blinn-Phong.
"""

from __future__ import annotations

import ctypes
import sys

import numpy as np

from pygl_lighting.geometry import build_mesh
from pygl_lighting.gl.context import osmesa_surface
from pygl_lighting.scene_file import load_scene
from pygl_lighting.transforms import model_matrix, projection_matrix, view_matrix
from pygl_lighting.uniforms import gpu_float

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
}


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
        draw(GL["TRIANGLES"], indices.size, GL["UNSIGNED_INT"], indices.ctypes.data)
    pixels = np.empty((height, width, 4), np.uint8)
    read_pixels(0, 0, width, height, GL["RGBA"], GL["UNSIGNED_BYTE"], pixels.ctypes.data)
    return pixels[::-1].copy()


if __name__ == "__main__":
    scene_file, size, out = sys.argv[1:4]
    w, h = (int(v) for v in size.split("x"))
    np.save(out, render(scene_file, w, h))
