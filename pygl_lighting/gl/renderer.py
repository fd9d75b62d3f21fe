"""Rendering a scene with the shader pack, and reading the images back: the renderer executes a
render plan (``pygl_lighting.plan``), binding exactly what the interface tables say."""

from __future__ import annotations

import ctypes
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import cast

import moderngl
import numpy as np

from ..culling import LIGHT_EPSILON
from ..errors import RenderError
from ..geometry import build_mesh, require
from ..interface import (
    LIGHT_BLOCK,
    LIGHT_BLOCK_BINDING,
    LIGHT_LIST_UNIT,
    LIGHT_TEXTURE_UNIT,
    LIST_ROW,
    MeshField,
    ProgramInterface,
    interface_of,
    is_builtin,
)
from ..model import Attribute, MeshSource, Scene, TextureMap
from ..plan import DrawItem, RenderPlan, plan_render
from ..progress import report
from ..textures import load_texture
from ..variant import ShaderVariant
from .context import gl_function
from .programs import ProgramCache

# What a renderer keeps between renders, least recently used released first: render targets (by
# size, format and coverage), programs (by variant), meshes (with their vertex arrays) and maps.
MAX_TARGETS = 4
MAX_PROGRAMS = 64
MAX_MESHES = 64
MAX_TEXTURES = 64

# moderngl sets repeat and clamp-to-edge itself; these wraps are set through glTexParameter.
_GL_TEXTURE_2D, _GL_TEXTURE_WRAP_S, _GL_TEXTURE_WRAP_T, _GL_TEXTURE_BORDER_COLOR = 0x0DE1, 0x2802, 0x2803, 0x1004
_GL_WRAPS = {"mirror": 0x8370, "border": 0x812D}  # GL_MIRRORED_REPEAT, GL_CLAMP_TO_BORDER
# The colour targets a render may use (moderngl's dtype: RGBA8 unorm, RGBA16F, RGBA32F) and what they read back as.
COLOR_DTYPES = {"f1": np.uint8, "f2": np.float16, "f4": np.float32}


@dataclass(frozen=True)
class Frame:
    """A rendered image, top row first. ``color`` (H, W, 4) is float32, float16 or uint8; ``ids``
    (H, W, 2) int32 holds (object index + 1, triangle index) per pixel, 0 for background, when requested.
    Both are flipped views of what GL read back (negative row stride), not copies."""

    color: np.ndarray
    ids: np.ndarray | None


@dataclass
class _GpuMesh:
    indices: moderngl.Buffer
    attributes: dict[MeshField, moderngl.Buffer]  # positions and normals; the others on first use
    # The mesh's vertex array per program: kept with the mesh, so releasing a mesh touches only its own.
    vaos: dict[ShaderVariant, moderngl.VertexArray] = field(default_factory=dict)

    def release(self) -> None:
        for vao in self.vaos.values():
            vao.release()
        for buffer in (self.indices, *self.attributes.values()):
            buffer.release()


@dataclass
class _Target:
    color: moderngl.Texture
    ids: moderngl.Texture | None
    depth: moderngl.Renderbuffer
    draw: moderngl.Framebuffer  # colour (+ ids) + depth
    color_only: moderngl.Framebuffer  # for clearing colour and depth
    ids_only: moderngl.Framebuffer | None  # for clearing the ids to integer 0

    def release(self) -> None:
        for framebuffer in (self.draw, self.color_only, self.ids_only):
            if framebuffer is not None:
                framebuffer.release()
        for image in (self.color, self.ids, self.depth):
            if image is not None:
                image.release()


class Renderer:
    """Renders scenes on one context; programs, meshes and targets are created once and reused.
    ``light_epsilon``, ``cull_outside_view`` and ``cull_back_faces`` say what the render plan may
    skip (``pygl_lighting.culling``; 0 and False skip nothing)."""

    def __init__(self, ctx: moderngl.Context, light_epsilon: float = LIGHT_EPSILON,
                 cull_outside_view: bool = True, cull_back_faces: bool = True) -> None:
        self.ctx = ctx
        self.light_epsilon = light_epsilon
        self.cull_outside_view = cull_outside_view
        self.cull_back_faces = cull_back_faces
        self.programs = ProgramCache(ctx)
        self._meshes: OrderedDict[MeshSource, _GpuMesh] = OrderedDict()
        self._targets: OrderedDict[tuple[tuple[int, int], str, bool], _Target] = OrderedDict()
        self._textures: OrderedDict[TextureMap, tuple[np.ndarray, moderngl.Texture]] = OrderedDict()
        self._lights: moderngl.Buffer | None = None  # every draw's light block, at aligned offsets
        # The light texture (key None) and each draw's light lists (key: its object index), with
        # the array each was uploaded from: uploaded again only when the plan changes.
        self._light_data: dict[int | None, tuple[np.ndarray, moderngl.Texture]] = {}
        self._active: dict[ShaderVariant, frozenset[str]] = {}  # checked against the tables
        self._last_plan: tuple[tuple[object, ...], RenderPlan] | None = None
        self.uploads = 0  # how many meshes were uploaded (the tests check caching with it)

    def render(self, scene: Scene, size: tuple[int, int], dtype: str = "f4", ids: bool = False) -> Frame:
        """Render ``scene`` at ``size`` = (width, height) into an RGBA ``dtype`` target ("f4":
        float32, "f2": float16, "f1": 8-bit unorm) and read it back; with ``ids``, also the coverage the
        oracle needs."""
        self.draw(scene, size, dtype, ids)
        return self._read(size, dtype, ids)

    def render_plan(self, plan: RenderPlan) -> Frame:
        """Execute ``plan`` and read the image back (``render`` for a plan made elsewhere)."""
        self.execute(plan)
        return self._read(plan.size, plan.dtype, plan.ids)

    def _read(self, size: tuple[int, int], dtype: str, ids: bool) -> Frame:
        target = self._target(size, dtype, ids)
        width, height = size
        # GL's rows run bottom up; the returned arrays are flipped views, which costs no copy.
        color = np.empty((height, width, 4), COLOR_DTYPES[dtype])
        target.color.read_into(color)
        id_image = None
        if target.ids is not None:
            id_image = np.empty((height, width, 2), np.int32)
            target.ids.read_into(id_image)
            id_image = id_image[::-1]
        return Frame(color[::-1], id_image)

    def draw(self, scene: Scene, size: tuple[int, int], dtype: str = "f4", ids: bool = False) -> moderngl.Framebuffer:
        """Draw ``scene`` into the cached target for (size, dtype, ids) without reading it back;
        returns that framebuffer (e.g. to blit it to a window). The plan of the last scene drawn
        is kept, so redrawing an unchanged scene plans nothing."""
        key = (scene, size, dtype, ids, self.light_epsilon, self.cull_outside_view, self.cull_back_faces)
        if self._last_plan is None or self._last_plan[0] != key:
            plan = plan_render(scene, size, dtype, ids, self.light_epsilon, self.cull_outside_view,
                               self.cull_back_faces)
            self._last_plan = (key, plan)
        return self.execute(self._last_plan[1])

    @property
    def last_plan(self) -> RenderPlan | None:
        """The plan of the last scene drawn (what it drew and what culling skipped)."""
        return None if self._last_plan is None else self._last_plan[1]

    def execute(self, plan: RenderPlan) -> moderngl.Framebuffer:
        """Carry out ``plan``: first create and upload everything it needs (programs, meshes,
        attributes, maps, light blocks), then bind and draw item by item, so that no upload
        disturbs a binding a draw relies on. Returns the target's framebuffer."""
        programs = [self._program(item.variant) for item in plan.items]
        vaos = []
        for number, (item, (program, _)) in enumerate(zip(plan.items, programs)):
            report("uploading the meshes", number, len(plan.items), "objects")
            vaos.append(self._vao(item, program))
        textures = [[(unit, self._texture(texture)) for unit, texture in item.maps] for item in plan.items]
        light_ranges = self._upload_lights([item.lights for item in plan.items])
        light_texture = None if plan.light_texels is None else self._data_texture(None, plan.light_texels, "f4")
        light_lists = [None if item.light_list is None else self._data_texture(item.object_index, item.light_list, "i4")
                       for item in plan.items]
        target = self._target(plan.size, plan.dtype, plan.ids)

        ctx = self.ctx
        target.color_only.use()
        ctx.clear(*plan.background, depth=1.0)
        if target.ids_only is not None:
            target.ids_only.use()
            ctx.clear(0.0, 0.0, 0.0, 0.0)  # all-zero bits: integer 0 = background
        target.draw.use()
        ctx.enable(moderngl.DEPTH_TEST)
        for item, (program, active), vao, units, light_range, light_list in zip(plan.items, programs, vaos, textures,
                                                                                light_ranges, light_lists):
            if item.cull_back_faces:
                ctx.enable(moderngl.CULL_FACE)
            else:
                ctx.disable(moderngl.CULL_FACE)
            for name, value in item.uniforms:
                if name not in active:
                    continue  # declared, not needed, and dropped by the driver (check_interface said so)
                # The plan's uniforms are plain uniforms; moderngl's stub types program[name] as any member.
                uniform = cast(moderngl.Uniform, program[name])
                if isinstance(value, bytes):
                    uniform.write(value)
                else:
                    uniform.value = value
            for unit, gl_texture in units:
                gl_texture.use(unit)
            if light_list is not None:
                assert light_texture is not None  # a plan with light lists has the light texture
                light_texture.use(LIGHT_TEXTURE_UNIT)
                light_list.use(LIGHT_LIST_UNIT)
            if light_range is not None:
                assert self._lights is not None
                cast(moderngl.UniformBlock, program[LIGHT_BLOCK]).binding = LIGHT_BLOCK_BINDING  # a block, by name
                self._lights.bind_to_uniform_block(LIGHT_BLOCK_BINDING, offset=light_range[0], size=light_range[1])
            vao.render(moderngl.TRIANGLES)
        ctx.disable(moderngl.CULL_FACE)
        self._release_light_data({item.object_index for item in plan.items if item.light_list is not None}
                                 | ({None} if plan.light_texels is not None else set()))
        self._trim()
        return target.draw

    def _release_light_data(self, keep: set[int | None]) -> None:
        """Release the light texture and light lists this plan no longer draws with (they can be
        large: a list of millions of entries)."""
        for key in [key for key in self._light_data if key not in keep]:
            self._light_data.pop(key)[1].release()

    def _trim(self) -> None:
        """Release the least recently used meshes (with their vertex arrays), programs and maps beyond
        their bounds (after a draw, so that a plan needing more than the bounds still draws). Linear
        in what is released: the meshes go first, so a program released looks through MAX_MESHES."""
        while len(self._meshes) > MAX_MESHES:
            self._meshes.popitem(last=False)[1].release()
        for variant in self.programs.trim(MAX_PROGRAMS):
            self._active.pop(variant, None)
            for gpu in self._meshes.values():
                vao = gpu.vaos.pop(variant, None)
                if vao is not None:
                    vao.release()
        while len(self._textures) > MAX_TEXTURES:
            self._textures.popitem(last=False)[1][1].release()

    def release(self) -> None:
        """Free every GL object this renderer made (programs, meshes, maps, targets)."""
        for gpu in self._meshes.values():
            gpu.release()
        for _, gl_texture in self._textures.values():
            gl_texture.release()
        self._bind_default_framebuffer()
        for target in self._targets.values():
            target.release()
        if self._lights is not None:
            self._lights.release()
        for _, texture in self._light_data.values():
            texture.release()
        self._light_data.clear()
        self.programs.release()
        for cache in (self._meshes, self._textures, self._targets):
            cache.clear()
        self._active.clear()
        self._lights = self._last_plan = None

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()

    def _program(self, variant: ShaderVariant) -> tuple[moderngl.Program, frozenset[str]]:
        """The variant's program and its active uniforms, its interface checked once."""
        program = self.programs.get(variant)
        active = self._active.get(variant)
        if active is None:
            active = self._active[variant] = check_interface(program, variant)
        return program, active

    def _upload_lights(self, blocks: list[bytes]) -> list[tuple[int, int] | None]:
        """Write every draw's light block into one buffer, each at an offset the driver accepts
        for a uniform block; (offset, size) per draw, None for a draw without lights."""
        align = self.ctx.info["GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT"]
        ranges: list[tuple[int, int] | None] = []
        data = bytearray()
        for block in blocks:
            if not block:
                ranges.append(None)
                continue
            data += bytes(-len(data) % align)
            ranges.append((len(data), len(block)))
            data += block
        if data:
            if self._lights is None or self._lights.size < len(data):
                if self._lights is not None:
                    self._lights.release()
                self._lights = self.ctx.buffer(reserve=len(data))
            self._lights.write(bytes(data))
        return ranges

    def _data_texture(self, key: int | None, data: np.ndarray, dtype: str) -> moderngl.Texture:
        """A texture (nearest, no filtering: texelFetch only) holding ``data``: texels (rows, width,
        components), or light list entries (``_rows``); uploaded unless ``key``'s texture already
        holds this very array."""
        uploaded, texture = self._light_data.get(key, (None, None))
        if uploaded is data and texture is not None:
            return texture
        if texture is not None:
            texture.release()
        texels = data if data.ndim == 3 else _rows(data)
        rows, width, components = texels.shape
        largest = int(self.ctx.info["GL_MAX_TEXTURE_SIZE"])
        if max(rows, width) > largest:  # the driver would not say so: the draw would read nothing
            what = "the light texture" if key is None else f"object {key}'s light lists"
            raise RenderError(f"{what} need a {width}x{rows} texture, more than this GL's "
                              f"{largest} (GL_MAX_TEXTURE_SIZE; the light lists' rows are {LIST_ROW} wide)")
        try:
            texture = self.ctx.texture((width, rows), components, np.ascontiguousarray(texels), dtype=dtype)
        except moderngl.Error as exc:
            raise RenderError(f"cannot create a {width}x{rows} light texture: {exc}") from None
        texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self._light_data[key] = (data, texture)
        return texture

    def _mesh(self, source: MeshSource) -> _GpuMesh:
        gpu = self._meshes.get(source)
        if gpu is not None:
            self._meshes.move_to_end(source)
        else:
            mesh = build_mesh(source)
            gpu = _GpuMesh(self.ctx.buffer(mesh.indices.astype("u4").tobytes()), {
                "positions": self.ctx.buffer(mesh.positions.astype("f4").tobytes()),
                "normals": self.ctx.buffer(mesh.normals.astype("f4").tobytes()),
            })
            self._meshes[source] = gpu
            self.uploads += 1
        return gpu

    def _vao(self, item: DrawItem, program: moderngl.Program) -> moderngl.VertexArray:
        gpu = self._mesh(item.mesh)
        vao = gpu.vaos.get(item.variant)
        if vao is None:
            content = [(self._attribute(gpu, item, a.mesh_field), a.format, a.name) for a in item.attributes]
            vao = gpu.vaos[item.variant] = self.ctx.vertex_array(program, content, gpu.indices, index_element_size=4)
        return vao

    def _attribute(self, gpu: _GpuMesh, item: DrawItem, field: MeshField) -> moderngl.Buffer:
        """The buffer of a vertex attribute; MeshError if the mesh has none of an optional one."""
        buffer = gpu.attributes.get(field)
        if buffer is None:
            values = require(item.mesh, cast(Attribute, field), f"object {item.name!r}'s material")
            buffer = gpu.attributes[field] = self.ctx.buffer(values.astype("f4").tobytes())
        return buffer

    def _texture(self, texture: TextureMap) -> moderngl.Texture:
        """The map uploaded once (again when its file changes, as the oracle rereads it), as float32
        texels: llvmpipe filters 8-bit textures with 8-bit weights (off by up to 5e-3), float32 exactly."""
        texels = load_texture(texture.path)
        uploaded, gl_texture = self._textures.get(texture, (None, None))
        if uploaded is not texels or gl_texture is None:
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
        self._textures.move_to_end(texture)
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
        """The render target for (size, dtype, ids); the least recently used beyond MAX_TARGETS
        is released, so a renderer that sees many sizes holds a bounded amount of memory."""
        key = (size, dtype, ids)
        target = self._targets.get(key)
        if target is not None:
            self._targets.move_to_end(key)
            return target
        ctx = self.ctx
        try:
            color = ctx.texture(size, 4, dtype=dtype)
            depth = ctx.depth_renderbuffer(size)
            id_texture = ctx.texture(size, 2, dtype="i4") if ids else None
            attachments = [color] + ([id_texture] if id_texture else [])
            target = _Target(
                color=color,
                ids=id_texture,
                depth=depth,
                draw=ctx.framebuffer(attachments, depth),
                color_only=ctx.framebuffer([color], depth),
                ids_only=ctx.framebuffer([id_texture]) if id_texture else None,
            )
        except moderngl.Error as exc:
            raise RenderError(f"cannot create a {size[0]}x{size[1]} render target: {exc}") from None
        self._targets[key] = target
        if len(self._targets) > MAX_TARGETS:
            self._bind_default_framebuffer()
            while len(self._targets) > MAX_TARGETS:
                self._targets.popitem(last=False)[1].release()
        return target

    def _bind_default_framebuffer(self) -> None:
        """Bind framebuffer 0 before deleting targets: moderngl rebinds the last framebuffer used
        after creating one, and binding a deleted one is GL_INVALID_OPERATION."""
        self.ctx.detect_framebuffer(0).use()


def _rows(entries: np.ndarray) -> np.ndarray:
    """Light list ``entries`` as the rows (rows, LIST_ROW, 1) of ``u_light_list``, the last filled
    up; entries that fit one row make one row of their own length."""
    if len(entries) <= LIST_ROW:
        return entries.reshape(1, len(entries), 1)
    rows = -(-len(entries) // LIST_ROW)
    return np.concatenate([entries, np.zeros(rows * LIST_ROW - len(entries), np.int32)]).reshape(rows, LIST_ROW, 1)


def check_interface(program: moderngl.Program, variant: ShaderVariant) -> frozenset[str]:
    """The program's active uniforms, after checking its interface against the tables: every
    name the variant needs must be active, and every active name must be one the tables declare
    for the variant (a driver may drop a declared member it does not read). RenderError, naming
    the variant, otherwise."""
    members = {name: program[name] for name in program}
    active = ProgramInterface(
        frozenset(n for n, m in members.items() if isinstance(m, moderngl.Attribute) and not is_builtin(n)),
        frozenset(n for n, m in members.items() if isinstance(m, moderngl.Uniform)),
        frozenset(n for n, m in members.items() if isinstance(m, moderngl.UniformBlock)),
    )
    declared, needed = interface_of(variant), interface_of(variant, needed_only=True)
    problems = []
    for kind in ("attributes", "uniforms", "blocks"):
        have = getattr(active, kind)
        if missing := getattr(needed, kind) - have:
            problems.append(f"{kind} the variant needs but the program lacks: {', '.join(sorted(missing))}")
        if unknown := have - getattr(declared, kind):
            problems.append(f"active {kind} the tables do not declare: {', '.join(sorted(unknown))}")
    if problems:
        raise RenderError(f"the program of {variant} does not match pygl_lighting.interface: " + "; ".join(problems))
    return active.uniforms
