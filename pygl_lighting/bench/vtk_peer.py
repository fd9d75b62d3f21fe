"""VTK as a peer: the same meshes (our built vertices, not re-tessellated), camera and viewport,
lit per fragment by VTK's own Phong shader, or by it made Blinn-Phong through a shader replacement.

VTK's camera is left at the identity view; each actor's matrix is our view x model and the lights
are given in eye space, so VTK's model-view matrix is ours, and its projection is ours, set as an
explicit projection matrix. VTK's light model is narrower than ours (see ``unsupported``); what it
can express it computes as we do: a local viewer, f_att = 1/(c0 + c1 d + c2 d^2) unclamped, and
specular only where N.L > 0. Emission and the global ambient term become VTK's ambient colour.
VTK's shaders light every back face two-sided, the normal reversed where ``gl_FrontFacing`` is false;
a two-sided scene's back material becomes the actor's backface property, as a VTK user sets it
(a one-sided scene that shows back faces therefore differs from ours there, and the bench says so).
Offscreen without X through EGL (``VTK_DEFAULT_OPENGL_WINDOW=vtkEGLRenderWindow``, set here unless
already set).
"""

from __future__ import annotations

import os

os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkEGLRenderWindow")  # before vtk is imported

import numpy as np
import vtk
from vtkmodules.util import numpy_support

from ..geometry import build_mesh
from ..model import MATERIAL_TERMS, Light, Material, Scene, SceneObject, lit_materials, specular_model_of
from ..transforms import light_vector, model_matrix, projection_matrix, view_matrix

Size = tuple[int, int]


def unsupported(scene: Scene) -> str | None:
    """What in ``scene`` this mapping to VTK cannot express, or None."""
    if not scene.local_viewer:
        return "VTK always has a local viewer"
    for n, light in enumerate(scene.lights):
        if light.is_spot:
            return f"lights[{n}]: spotlights are not mapped to VTK"
        if any(light.ambient[:3]):
            return f"lights[{n}]: VTK lights have no ambient term"
        if light.diffuse[:3] != light.specular[:3]:
            return f"lights[{n}]: a VTK light has one colour for diffuse and specular"
    for obj in scene.objects:
        if obj.texture is not None or any(obj.sources.of(t) != "object" for t in MATERIAL_TERMS):
            return f"object {obj.name!r}: only per-object materials are mapped to VTK"
        if any(material.diffuse[3] != 1.0 for material in lit_materials(scene, obj)):
            return f"object {obj.name!r}: VTK blends translucent actors"
    return None


def blinn_phong_light_code(lights: tuple[Light, ...]) -> str:
    """GLSL for VTK's ``//VTK::Light::Impl``: our Blinn-Phong sum over VTK's light uniforms (VTK
    declares positions and attenuations only where some light is positional, hence per type)."""
    code = ["vec3 diffuse = vec3(0.0);", "vec3 specular = vec3(0.0);", "vec3 V = normalize(-vertexVC.xyz);"]
    for i, light in enumerate(lights):
        if light.type == "directional":
            code += ["{", f"  vec3 L = -lightDirectionVC{i};", "  float att = 1.0;"]
        else:
            code += ["{",
                     f"  vec3 toLight = lightPositionVC{i} - vertexVC.xyz;",
                     "  float d = length(toLight);",
                     "  vec3 L = toLight / d;",
                     f"  float att = 1.0 / (lightAttenuation{i}.x + lightAttenuation{i}.y * d"
                     f" + lightAttenuation{i}.z * d * d);"]
        code += ["  float NdotL = dot(normalVCVSOutput, L);",
                 f"  diffuse += att * max(NdotL, 0.0) * lightColor{i};",
                 "  if (NdotL > 0.0) {",
                 "    float NdotH = max(dot(normalVCVSOutput, normalize(L + V)), 0.0);",
                 f"    specular += att * pow(NdotH, specularPower) * lightColor{i};",
                 "  }",
                 "}"]
    code.append("fragOutput0 = vec4(ambientColor + diffuse * diffuseColor + specular * specularColor, opacity);")
    return "\n".join(code)


def _matrix(m: np.ndarray) -> vtk.vtkMatrix4x4:
    result = vtk.vtkMatrix4x4()
    result.DeepCopy(m.ravel().tolist())  # row-major, as ours
    return result


def _polydata(obj: SceneObject) -> vtk.vtkPolyData:
    """Our built mesh as VTK polydata: the same float32 positions, normals and triangles."""
    mesh = build_mesh(obj.mesh)
    points = vtk.vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(mesh.positions.astype(np.float32), deep=True))
    offsets = np.arange(0, mesh.indices.size + 1, 3, dtype=np.int64)
    cells = vtk.vtkCellArray()
    cells.SetData(numpy_support.numpy_to_vtkIdTypeArray(offsets, deep=True),
                  numpy_support.numpy_to_vtkIdTypeArray(mesh.indices.astype(np.int64).ravel(), deep=True))
    normals = numpy_support.numpy_to_vtk(mesh.normals.astype(np.float32), deep=True)
    normals.SetName("Normals")
    polydata = vtk.vtkPolyData()
    polydata.SetPoints(points)
    polydata.SetPolys(cells)
    polydata.GetPointData().SetNormals(normals)
    return polydata


class VtkEngine:
    """One offscreen VTK render window per (scene, size), built on first use."""

    def __init__(self) -> None:
        self._windows: dict[tuple[Scene, Size], vtk.vtkRenderWindow] = {}

    def info(self) -> str:
        window = vtk.vtkRenderWindow()
        window.SetOffScreenRendering(1)
        window.SetSize(1, 1)
        window.Render()
        lines = window.ReportCapabilities().splitlines()
        renderer = next((line.split(":", 1)[1].strip() for line in lines if "renderer string" in line), "?")
        version = next((line.split(":", 1)[1].strip() for line in lines if "version string" in line
                        and "OpenGL" in line), "?")
        return f"VTK {vtk.vtkVersion.GetVTKVersion()}, {renderer}, OpenGL {version} via {window.GetClassName()}"

    def unsupported(self, scene: Scene) -> str | None:
        return unsupported(scene)

    def image(self, scene: Scene, size: Size) -> np.ndarray:
        window = self._window(scene, size)
        window.Render()
        pixels = vtk.vtkUnsignedCharArray()
        window.GetRGBACharPixelData(0, 0, size[0] - 1, size[1] - 1, 0, pixels)
        return numpy_support.vtk_to_numpy(pixels).reshape(size[1], size[0], 4)[::-1].copy()

    def objects(self, scene: Scene, size: Size) -> np.ndarray | None:
        return None

    def frame(self, scene: Scene, size: Size) -> None:
        window = self._window(scene, size)
        window.Render()
        window.WaitForCompletion()  # glFinish

    def _window(self, scene: Scene, size: Size) -> vtk.vtkRenderWindow:
        window = self._windows.get((scene, size))
        if window is None:
            window = self._windows[(scene, size)] = _build_window(scene, size)
        return window


def _build_window(scene: Scene, size: Size) -> vtk.vtkRenderWindow:
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*size)
    window.SetMultiSamples(0)
    window.SetAlphaBitPlanes(1)
    renderer = vtk.vtkRenderer()
    window.AddRenderer(renderer)
    renderer.SetBackground(*scene.background[:3])
    renderer.SetBackgroundAlpha(scene.background[3])
    renderer.AutomaticLightCreationOff()
    renderer.SetLightFollowCamera(False)
    camera = renderer.GetActiveCamera()  # the identity view: eye at the origin looking down -Z
    camera.SetPosition(0.0, 0.0, 0.0)
    camera.SetFocalPoint(0.0, 0.0, -1.0)
    camera.SetViewUp(0.0, 1.0, 0.0)
    camera.SetExplicitProjectionTransformMatrix(_matrix(projection_matrix(scene.camera, size[0] / size[1])))
    camera.SetUseExplicitProjectionTransformMatrix(True)
    view = view_matrix(scene.camera)
    for light in scene.lights:
        renderer.AddLight(_light(light_vector(view, light), light))
    for obj in scene.objects:
        renderer.AddActor(_actor(scene, obj, view))
    return window


def _light(vector: np.ndarray, light: Light) -> vtk.vtkLight:
    """A VTK scene light in eye space; a directional one shines from ``vector`` towards the origin."""
    result = vtk.vtkLight()
    result.SetLightTypeToSceneLight()
    result.SetPosition(*vector)
    result.SetFocalPoint(0.0, 0.0, 0.0)
    result.SetPositional(light.type == "positional")
    result.SetConeAngle(180.0)  # not a spotlight
    result.SetAttenuationValues(*light.attenuation)
    result.SetColor(*light.diffuse[:3])  # diffuse and specular alike
    result.SetIntensity(1.0)
    return result


def _actor(scene: Scene, obj: SceneObject, view: np.ndarray) -> vtk.vtkActor:
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputData(_polydata(obj))
    mapper.ScalarVisibilityOff()
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.SetUserMatrix(_matrix(view @ model_matrix(obj.transform)))
    materials = lit_materials(scene, obj)
    _set_material(actor.GetProperty(), scene, materials[0])
    if len(materials) > 1:  # two-sided: the back material, on back faces only
        back = vtk.vtkProperty()
        _set_material(back, scene, materials[1])
        actor.SetBackfaceProperty(back)
    if specular_model_of(scene, obj) == "blinn-phong":
        actor.GetShaderProperty().AddFragmentShaderReplacement(
            "//VTK::Light::Impl", True, blinn_phong_light_code(scene.lights), False)
    return actor


def _set_material(prop: vtk.vtkProperty, scene: Scene, material: Material) -> None:
    """``material`` as VTK's per-fragment property, emission and the global ambient term in its ambient colour."""
    ambient = np.add(material.emission[:3], np.multiply(scene.global_ambient[:3], material.ambient[:3]))
    prop.SetInterpolationToPhong()
    prop.SetAmbient(1.0)
    prop.SetAmbientColor(*ambient)
    prop.SetDiffuse(1.0)
    prop.SetDiffuseColor(*material.diffuse[:3])
    prop.SetSpecular(1.0)
    prop.SetSpecularColor(*material.specular[:3])
    prop.SetSpecularPower(material.shininess)
