"""Rendering a scene with the shader pack, and reading the images back."""

from __future__ import annotations

from dataclasses import dataclass

import ctypes

import moderngl
import numpy as np

from ..culling import back_faces_hidden
from ..errors import RenderError
from ..geometry import build_mesh, require
from ..model import MATERIAL_TERMS, MAX_LIGHTS, MeshSource, Scene, SceneObject, TextureMap, lit_materials
from ..textures import load_texture
from ..transforms import model_matrix, normal_matrix, projection_matrix, view_matrix
from ..uniforms import LIGHT_DTYPE, gpu_float, pack_lights
from ..variant import ShaderVariant, active_lights, variant_for
from .context import gl_function
from .programs import ProgramCache

LIGHT_BLOCK = "pgl_LightBlock"
LIGHT_BLOCK_BINDING = 0
# Texture units: one per material map, then the texture environment's map.
TEXTURE_UNITS = {term: unit for unit, term in enumerate((*MATERIAL_TERMS, "modulate"))}
# The optional vertex attributes: (Mesh field, shader attribute, moderngl format).
_ATTRIBUTES = {"colors": ("a_color", "4f"), "texcoords": ("a_texcoord", "2f"), "gloss": ("a_gloss", "1f")}
# moderngl sets repeat and clamp-to-edge itself; these wraps are set through glTexParameter.
_GL_TEXTURE_2D, _GL_TEXTURE_WRAP_S, _GL_TEXTURE_WRAP_T, _GL_TEXTURE_BORDER_COLOR = 0x0DE1, 0x2802, 0x2803, 0x1004
_GL_WRAPS = {"mirror": 0x8370, "border": 0x812D}  # GL_MIRRORED_REPEAT, GL_CLAMP_TO_BORDER


@dataclass(frozen=True)
class Frame:
    """A rendered image, top row first. ``color`` (H, W, 4) is float32 or uint8; ``ids`` (H, W, 2)
    int32 holds (object index + 1, triangle index) per pixel, 0 for background, when requested.
    Both are flipped views of what GL read back (negative row stride), not copies."""

    color: np.ndarray
    ids: np.ndarray | None


@dataclass
class _GpuMesh:
    positions: moderngl.Buffer
    normals: moderngl.Buffer
    indices: moderngl.Buffer
    attributes: dict[str, moderngl.Buffer]  # the optional ones, uploaded on first use


@dataclass
class _Target:
    color: moderngl.Texture
    ids: moderngl.Texture | None
    draw: moderngl.Framebuffer  # colour (+ ids) + depth
    color_only: moderngl.Framebuffer  # for clearing colour and depth
    ids_only: moderngl.Framebuffer | None  # for clearing the ids to integer 0


def _front_to_back(scene: Scene, view: np.ndarray) -> list[int]:
    """Object indices, nearest origin first (eye-space depth): the depth test then rejects hidden
    fragments before they are shaded. Only the speed depends on the order."""
    depth = [-(view @ model_matrix(o.transform))[2, 3] for o in scene.objects]
    return sorted(range(len(scene.objects)), key=depth.__getitem__)


def _mat_bytes(m: np.ndarray) -> bytes:
    return np.ascontiguousarray(m.T, dtype=np.float32).tobytes()  # GLSL matrices are column-major


class Renderer:
    """Renders scenes on one context; programs, meshes and targets are created once and reused."""

    def __init__(self, ctx: moderngl.Context) -> None:
        self.ctx = ctx
        self.programs = ProgramCache(ctx)
        self._meshes: dict[MeshSource, _GpuMesh] = {}
        self._vaos: dict[tuple[ShaderVariant, MeshSource], moderngl.VertexArray] = {}
        self._targets: dict[tuple[tuple[int, int], str, bool], _Target] = {}
        self._textures: dict[TextureMap, tuple[np.ndarray, moderngl.Texture]] = {}
        self._lights = ctx.buffer(reserve=MAX_LIGHTS * LIGHT_DTYPE.itemsize)
        self.uploads = 0  # how many meshes were uploaded (the tests check caching with it)

    def render(self, scene: Scene, size: tuple[int, int], dtype: str = "f4", ids: bool = False) -> Frame:
        """Render ``scene`` at ``size`` = (width, height) into an RGBA ``dtype`` target ("f4":
        float32, "f1": 8-bit unorm) and read it back; with ``ids``, also the coverage the oracle needs."""
        self.draw(scene, size, dtype, ids)
        target = self._target(size, dtype, ids)
        width, height = size
        # GL's rows run bottom up; the returned arrays are flipped views, which costs no copy.
        color = np.empty((height, width, 4), np.float32 if dtype == "f4" else np.uint8)
        target.color.read_into(color)
        id_image = None
        if target.ids is not None:
            id_image = np.empty((height, width, 2), np.int32)
            target.ids.read_into(id_image)
            id_image = id_image[::-1]
        return Frame(color[::-1], id_image)

    def draw(self, scene: Scene, size: tuple[int, int], dtype: str = "f4", ids: bool = False) -> moderngl.Framebuffer:
        """Draw ``scene`` into the cached target for (size, dtype, ids) without reading it back;
        returns that framebuffer (e.g. to blit it to a window)."""
        target = self._target(size, dtype, ids)
        ctx = self.ctx
        target.color_only.use()
        ctx.clear(*scene.background, depth=1.0)
        if target.ids_only is not None:
            target.ids_only.use()
            ctx.clear(0.0, 0.0, 0.0, 0.0)  # all-zero bits: integer 0 = background
        target.draw.use()
        ctx.enable(moderngl.DEPTH_TEST)
        view = view_matrix(scene.camera)
        projection = projection_matrix(scene.camera, size[0] / size[1])
        for index in _front_to_back(scene, view):
            obj = scene.objects[index]
            variant = variant_for(scene, obj, output_id=ids)
            program = self.programs.get(variant)
            model_view = view @ model_matrix(obj.transform)
            if back_faces_hidden(obj, model_view, scene.camera.near):
                ctx.enable(moderngl.CULL_FACE)
            else:
                ctx.disable(moderngl.CULL_FACE)
            uniforms: dict[str, object] = {
                "u_model_view": _mat_bytes(model_view),
                "u_projection": _mat_bytes(projection),
                "u_normal_matrix": _mat_bytes(normal_matrix(model_view)),
                "u_light_model_ambient": scene.global_ambient,
                "u_object_id": index + 1,
            }
            for name, material in zip(("u_material", "u_back_material"), lit_materials(scene, obj)):
                uniforms |= {
                    f"{name}.emission": material.emission,
                    f"{name}.ambient": material.ambient,
                    f"{name}.diffuse": material.diffuse,
                    f"{name}.specular": material.specular,
                    f"{name}.shininess": gpu_float(material.shininess),
                }
            for map_name, texture in _maps(obj, variant).items():
                unit = TEXTURE_UNITS[map_name]
                self._texture(texture).use(unit)
                uniforms[f"u_{map_name}_map"] = unit
            for name, value in uniforms.items():
                if name in program:  # a variant leaves out the uniforms its terms do not use
                    if isinstance(value, bytes):
                        program[name].write(value)
                    else:
                        program[name].value = value
            lights = active_lights(scene, obj)
            if lights:
                self._lights.write(pack_lights(lights, view))
                program[LIGHT_BLOCK].binding = LIGHT_BLOCK_BINDING
                self._lights.bind_to_uniform_block(LIGHT_BLOCK_BINDING)
            self._vao(variant, program, obj).render(moderngl.TRIANGLES)
        ctx.disable(moderngl.CULL_FACE)
        return target.draw

    def _mesh(self, source: MeshSource) -> _GpuMesh:
        gpu = self._meshes.get(source)
        if gpu is None:
            mesh = build_mesh(source)
            gpu = _GpuMesh(
                self.ctx.buffer(mesh.positions.astype("f4").tobytes()),
                self.ctx.buffer(mesh.normals.astype("f4").tobytes()),
                self.ctx.buffer(mesh.indices.astype("u4").tobytes()),
                {},
            )
            self._meshes[source] = gpu
            self.uploads += 1
        return gpu

    def _vao(self, variant: ShaderVariant, program: moderngl.Program, obj: SceneObject) -> moderngl.VertexArray:
        key = (variant, obj.mesh)
        vao = self._vaos.get(key)
        if vao is None:
            gpu = self._mesh(obj.mesh)
            content = [(gpu.positions, "3f", "a_position")]
            if variant.needs_normal:
                content.append((gpu.normals, "3f", "a_normal"))
            needed = {"colors": variant.needs_color, "texcoords": variant.needs_texcoord, "gloss": variant.needs_gloss}
            for field, (attribute, layout) in _ATTRIBUTES.items():
                if needed[field]:
                    content.append((self._attribute(gpu, obj, field), layout, attribute))
            vao = self.ctx.vertex_array(program, content, gpu.indices, index_element_size=4)
            self._vaos[key] = vao
        return vao

    def _attribute(self, gpu: _GpuMesh, obj: SceneObject, field: str) -> moderngl.Buffer:
        """The buffer of an optional vertex attribute; MeshError if the mesh has none."""
        buffer = gpu.attributes.get(field)
        if buffer is None:
            values = require(obj.mesh, field, f"object {obj.name!r}'s material")  # type: ignore[arg-type]
            buffer = gpu.attributes[field] = self.ctx.buffer(values.astype("f4").tobytes())
        return buffer

    def _texture(self, texture: TextureMap) -> moderngl.Texture:
        """The map uploaded once (again when its file changes, as the oracle rereads it), as float32
        texels: llvmpipe filters 8-bit textures with 8-bit weights (off by up to 5e-3), float32 exactly."""
        texels = load_texture(texture.path)
        uploaded, gl_texture = self._textures.get(texture, (None, None))
        if uploaded is not texels:
            if gl_texture is not None:
                gl_texture.release()
            height, width = texels.shape[:2]
            try:
                gl_texture = self.ctx.texture((width, height), 4, texels, dtype="f4")
            except moderngl.Error as exc:
                raise RenderError(f"{texture.path}: cannot create a {width}x{height} texture: {exc}") from None
            gl_texture.filter = (moderngl.NEAREST,) * 2 if texture.filter == "nearest" else (moderngl.LINEAR,) * 2
            gl_texture.repeat_x, gl_texture.repeat_y = (mode == "repeat" for mode in texture.wrap)
            if set(texture.wrap) & set(_GL_WRAPS):
                self._set_wrap(gl_texture, texture)
            self._textures[texture] = (texels, gl_texture)
        return gl_texture

    def _set_wrap(self, gl_texture: moderngl.Texture, texture: TextureMap) -> None:
        """The wraps moderngl cannot set, and the border colour, through glTexParameter."""
        integer = gl_function(self.ctx, "glTexParameteri", [ctypes.c_uint, ctypes.c_uint, ctypes.c_int])
        floats = gl_function(self.ctx, "glTexParameterfv", [ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p])
        gl_texture.use(0)
        for axis, mode in zip((_GL_TEXTURE_WRAP_S, _GL_TEXTURE_WRAP_T), texture.wrap):
            if mode in _GL_WRAPS:
                integer(_GL_TEXTURE_2D, axis, _GL_WRAPS[mode])
        color = (ctypes.c_float * 4)(*texture.border_color)
        floats(_GL_TEXTURE_2D, _GL_TEXTURE_BORDER_COLOR, ctypes.addressof(color))

    def _target(self, size: tuple[int, int], dtype: str, ids: bool) -> _Target:
        key = (size, dtype, ids)
        target = self._targets.get(key)
        if target is None:
            ctx = self.ctx
            try:
                color = ctx.texture(size, 4, dtype=dtype)
                depth = ctx.depth_renderbuffer(size)
                id_texture = ctx.texture(size, 2, dtype="i4") if ids else None
                attachments = [color] + ([id_texture] if id_texture else [])
                target = _Target(
                    color=color,
                    ids=id_texture,
                    draw=ctx.framebuffer(attachments, depth),
                    color_only=ctx.framebuffer([color], depth),
                    ids_only=ctx.framebuffer([id_texture]) if id_texture else None,
                )
            except moderngl.Error as exc:
                raise RenderError(f"cannot create a {size[0]}x{size[1]} render target: {exc}") from None
            self._targets[key] = target
        return target


def _maps(obj: SceneObject, variant: ShaderVariant) -> dict[str, TextureMap]:
    """The maps ``variant`` samples, by unit name: material terms from a map, and "modulate"."""
    maps = {term: obj.sources.of(term) for term in MATERIAL_TERMS if variant.source(term) == "texture"}
    if variant.modulate:
        maps["modulate"] = obj.texture
    return maps  # type: ignore[return-value]
