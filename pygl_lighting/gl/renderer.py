"""Rendering a scene with the shader pack, and reading the images back."""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from ..errors import RenderError
from ..geometry import build_mesh
from ..model import MAX_LIGHTS, MeshSource, Scene, lit_materials
from ..transforms import model_matrix, normal_matrix, projection_matrix, view_matrix
from ..uniforms import LIGHT_DTYPE, gpu_float, pack_lights
from ..variant import ShaderVariant, active_lights, variant_for
from .programs import ProgramCache

LIGHT_BLOCK = "pgl_LightBlock"
LIGHT_BLOCK_BINDING = 0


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
        ctx.disable(moderngl.CULL_FACE)
        view = view_matrix(scene.camera)
        projection = projection_matrix(scene.camera, size[0] / size[1])
        for index in _front_to_back(scene, view):
            obj = scene.objects[index]
            variant = variant_for(scene, obj, output_id=ids)
            program = self.programs.get(variant)
            model_view = view @ model_matrix(obj.transform)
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
            self._vao(variant, program, obj.mesh).render(moderngl.TRIANGLES)
        return target.draw

    def _mesh(self, source: MeshSource) -> _GpuMesh:
        gpu = self._meshes.get(source)
        if gpu is None:
            mesh = build_mesh(source)
            gpu = _GpuMesh(
                self.ctx.buffer(mesh.positions.astype("f4").tobytes()),
                self.ctx.buffer(mesh.normals.astype("f4").tobytes()),
                self.ctx.buffer(mesh.indices.astype("u4").tobytes()),
            )
            self._meshes[source] = gpu
            self.uploads += 1
        return gpu

    def _vao(self, variant: ShaderVariant, program: moderngl.Program, source: MeshSource) -> moderngl.VertexArray:
        key = (variant, source)
        vao = self._vaos.get(key)
        if vao is None:
            gpu = self._mesh(source)
            content = [(gpu.positions, "3f", "a_position")]
            if variant.needs_normal:
                content.append((gpu.normals, "3f", "a_normal"))
            vao = self.ctx.vertex_array(program, content, gpu.indices, index_element_size=4)
            self._vaos[key] = vao
        return vao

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
