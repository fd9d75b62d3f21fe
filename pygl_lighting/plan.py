"""The render plan: everything a render will bind and draw, decided before any OpenGL call.

``plan_render(scene, size, ...)`` turns a scene into draw items (the variant, its uniform values,
the light block's bytes, the maps with their texture units, the mesh and the attributes it
feeds), nearest object first. It is pure data: the tests inspect it without a context, and the
renderer executes it (uploads everything, then binds and draws). No OpenGL here.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .clusters import cluster_lists, vertex_lists
from .culling import LIGHT_EPSILON, back_faces_hidden, in_view, reaching_lights, strongest_lights
from .float32 import gpu_float, spot_cos_cutoff
from .interface import (
    ATTRIBUTES,
    DIRECTIONAL_MARK,
    LIGHT_DTYPE,
    LIGHT_ROW,
    LIGHT_TEXELS,
    LIGHT_TEXTURE_LAYOUT,
    SAMPLERS,
    UNIFORMS,
    ClusterGrid,
    DrawInputs,
    Sampler,
    UniformValue,
    VertexAttribute,
)
from .model import (
    MAX_LIGHTS,
    Color,
    Light,
    Material,
    MeshSource,
    Scene,
    SceneObject,
    TextureMap,
    lit_materials,
)
from .progress import report
from .transforms import light_vector, model_matrix, projection_matrix, unit_vector, view_matrix
from .variant import ShaderVariant, active_lights, in_shader_order, portable_variant, variant_for


@dataclass(frozen=True)
class DrawItem:
    """One object's draw: ``uniforms`` hold every uniform the variant's program declares (samplers
    with their units), ``lights`` the std140 bytes of its light block (empty without lights),
    ``light_list`` the entries of its light lists with the light texture (``clusters``; None
    otherwise), ``maps`` (unit, map) pairs; ``cull_back_faces`` where back faces are hidden behind
    front ones (``culling.back_faces_hidden``)."""

    object_index: int
    name: str
    variant: ShaderVariant
    mesh: MeshSource
    attributes: tuple[VertexAttribute, ...]
    uniforms: tuple[tuple[str, UniformValue], ...]
    lights: bytes
    light_list: np.ndarray | None
    maps: tuple[tuple[int, TextureMap], ...]
    cull_back_faces: bool


@dataclass(frozen=True)
class RenderPlan:
    """A whole render: the target (size, RGBA ``dtype``, coverage ``ids``), its clear colour, the
    draws in order, the light texture's texels (rows, LIGHT_ROW, 4) when a draw reads it (every
    scene light, in the scene's order), and what culling skipped: light x object pairs (of
    ``lit_pairs``, the pairs that could light something) and objects outside the view."""

    size: tuple[int, int]
    dtype: str
    ids: bool
    background: Color
    items: tuple[DrawItem, ...]
    light_texels: np.ndarray | None = None
    lit_pairs: int = 0
    skipped_lights: int = 0
    skipped_objects: tuple[str, ...] = ()

    def culling_summary(self) -> str:
        """One line: what culling skipped ("skipped N of M light x object pairs and ...")."""
        return (f"skipped {self.skipped_lights} of {self.lit_pairs} light x object pairs and "
                f"{len(self.skipped_objects)} object(s) outside the view")


def _times(light: Color, material: Color) -> Color:
    """A light x material product, per channel (alpha unused), in float64."""
    return (light[0] * material[0], light[1] * material[1], light[2] * material[2], 1.0)


def pack_lights(lights: tuple[Light, ...], view: np.ndarray, products: Material | None = None) -> bytes:
    """The std140 bytes of ``u_light[]``: lights moved to eye space by the view matrix. With
    ``products`` (PGL_LIGHT_PRODUCTS) each colour is the light's times that material's constant, and
    a directional light's ambient is 0: it is part of ``model_ambient``."""
    block = np.zeros(len(lights), LIGHT_DTYPE)
    for i, light in enumerate(lights):
        vector = light_vector(view, light)
        if light.type == "directional":
            vector = unit_vector(vector)  # in float64, so no float32 underflow
        block[i]["position"] = (*vector, float(light.type == "positional"))
        spot = view[:3, :3] @ np.asarray(light.spot_direction, np.float64)
        block[i]["spotDirection"] = unit_vector(spot)
        block[i]["spotExponent"] = gpu_float(light.spot_exponent)
        block[i]["spotCosCutoff"] = spot_cos_cutoff(light.spot_cutoff_deg)
        colors = light.ambient, light.diffuse, light.specular
        if products is not None:
            ambient = (0.0, 0.0, 0.0, 1.0) if light.type == "directional" else _times(light.ambient, products.ambient)
            colors = ambient, _times(light.diffuse, products.diffuse), _times(light.specular, products.specular)
        block[i]["ambient"], block[i]["diffuse"], block[i]["specular"] = colors
        c0, c1, c2 = light.attenuation
        block[i]["constantAttenuation"], block[i]["linearAttenuation"], block[i]["quadraticAttenuation"] = c0, c1, c2
    return block.tobytes()


def model_ambient(scene: Scene, lights: tuple[Light, ...], products: Material | None) -> Color:
    """``u_light_model_ambient``: a_global, or with ``products`` (PGL_LIGHT_PRODUCTS) (a_global +
    the directional ``lights``' I_a) x that material's k_a, in float64 (a directional light's
    f_att is 1, so its ambient term is constant)."""
    if products is None:
        return scene.global_ambient
    total = np.add.reduce([np.asarray(scene.global_ambient[:3], np.float64),
                           *(np.asarray(l.ambient[:3], np.float64) for l in lights if l.type == "directional")])
    r, g, b = (float(c) for c in total)
    return _times((r, g, b, 1.0), products.ambient)


def _maps(obj: SceneObject, variant: ShaderVariant) -> list[tuple[Sampler, TextureMap]]:
    """The samplers ``variant`` has, with their maps: material terms from a map, and the texture."""
    maps = []
    for sampler in SAMPLERS:
        if sampler.needed(variant):
            texture = obj.texture if sampler.map == "modulate" else obj.sources.of(sampler.map)
            assert isinstance(texture, TextureMap), (obj.name, sampler.name)  # the variant says it is a map
            maps.append((sampler, texture))
    return maps


def front_to_back(scene: Scene, view: np.ndarray) -> list[int]:
    """Object indices, nearest origin first (eye-space depth): the depth test then rejects hidden
    fragments before they are shaded. Only the speed depends on the order."""
    depth = [-(view @ model_matrix(o.transform))[2, 3] for o in scene.objects]
    return sorted(range(len(scene.objects)), key=depth.__getitem__)


def light_texels(lights: tuple[Light, ...], view: np.ndarray) -> np.ndarray:
    """The light texture's RGBA32F texels (rows, LIGHT_ROW, 4): ``lights`` in eye space, each the
    LIGHT_TEXELS texels of LIGHT_TEXTURE_LAYOUT (the block entry's fields), rows filled up with zeros."""
    block = np.frombuffer(pack_lights(lights, view), LIGHT_DTYPE)
    per_row = LIGHT_ROW // LIGHT_TEXELS
    rows = -(-len(lights) // per_row)
    texels = np.zeros((rows * per_row, LIGHT_TEXELS, 4), np.float32)
    for j, texel in enumerate(LIGHT_TEXTURE_LAYOUT):
        for k, slot in enumerate(texel):
            name, _, component = slot.partition(".")
            texels[:len(lights), j, k] = block[name][:, "xyzw".index(component)] if component else block[name]
    texels[:len(lights), 0, 3][block["position"][:, 3] == 0.0] = DIRECTIONAL_MARK
    return texels.reshape(rows, LIGHT_ROW, 4)


class _LightTables:
    """What every draw of a plan reads of the scene's lights, built once per plan: each light's
    index in the light texture (the scene's order), and the light block of each set of lights
    (and material, for products)."""

    def __init__(self, scene: Scene, view: np.ndarray) -> None:
        self.index = {id(light): i for i, light in enumerate(scene.lights)}
        self._view = view
        self._blocks: dict[tuple[tuple[int, ...], Material | None], bytes] = {}

    def block(self, lights: tuple[Light, ...], products: Material | None) -> bytes:
        """``pack_lights(lights, view, products)``, packed once per set of the scene's lights and
        material."""
        key = (tuple(id(light) for light in lights), products)  # the scene holds them while the plan is made
        if key not in self._blocks:
            self._blocks[key] = pack_lights(lights, self._view, products)
        return self._blocks[key]


def _light_list(scene: Scene, obj: SceneObject, variant: ShaderVariant, candidates: tuple[Light, ...],
                tables: _LightTables, view: np.ndarray, size: tuple[int, int], light_epsilon: float
                ) -> tuple[np.ndarray | None, ClusterGrid | None]:
    """The light list entries of a draw that reads the light texture (light indices in the scene's
    order, of ``candidates``) and its cluster grid: per fragment each view cluster's list, per
    vertex each vertex's (no grid) (``clusters``)."""
    if not variant.light_texture:
        return None, None
    indices = np.array([tables.index[id(l)] for l in candidates], np.int64)
    if variant.shading == "vertex":
        return vertex_lists(scene, obj, candidates, indices, view, light_epsilon), None
    clusters = cluster_lists(scene, obj, candidates, indices, view, size, light_epsilon)
    return clusters.entries, clusters.grid


def _item(scene: Scene, index: int, view: np.ndarray, model_view: np.ndarray, projection: np.ndarray, ids: bool,
          candidates: tuple[Light, ...], lights: tuple[Light, ...], tables: _LightTables,
          culled: bool, size: tuple[int, int], light_epsilon: float, block_lights: int, portable: bool) -> DrawItem:
    obj = scene.objects[index]
    variant = (portable_variant(scene, obj, output_id=ids) if portable
               else variant_for(scene, obj, output_id=ids, lights=lights, block_lights=block_lights))
    light_list, clusters = _light_list(scene, obj, variant, candidates, tables, view, size, light_epsilon)
    materials = lit_materials(scene, obj)
    products = materials[0] if variant.light_products else None
    inputs = DrawInputs(model_view, projection, materials[0], materials[-1],
                        model_ambient(scene, lights, products), index + 1, clusters)
    maps = _maps(obj, variant)
    uniforms = [(u.name, u.value(inputs)) for u in UNIFORMS if u.declared(variant)]
    uniforms += [(sampler.name, sampler.unit) for sampler, _ in maps]
    block = tables.block(lights, products) if variant.num_lights else b""
    return DrawItem(index, obj.name, variant, obj.mesh, tuple(a for a in ATTRIBUTES if a.needed(variant)),
                    tuple(uniforms), block, light_list, tuple((sampler.unit, texture) for sampler, texture in maps),
                    culled)


def plan_render(scene: Scene, size: tuple[int, int], dtype: str = "f4", ids: bool = False,
                light_epsilon: float = LIGHT_EPSILON, cull_outside_view: bool = True,
                cull_back_faces: bool = True, strongest: int | None = None,
                block_lights: int = MAX_LIGHTS, portable: bool = False) -> RenderPlan:
    """The plan for rendering ``scene`` at ``size`` = (width, height) into an RGBA ``dtype`` target
    ("f4" float32, "f1" 8-bit), with the coverage output when ``ids``. Each object gets the lights
    that can reach it above ``light_epsilon`` in all (``culling.reaching_lights``; 0 keeps every
    light), objects wholly outside the view are not drawn unless ``cull_outside_view`` is False, and
    back faces hidden behind front ones are culled unless ``cull_back_faces`` is False; an object
    whose back faces are culled is lit one-sided (every fragment drawn faces the eye, so two-sided
    lighting would give each the same colour). With
    ``strongest`` an object keeps only that many of its lights, the strongest by culling's bound:
    an approximation (``check`` fails it), the baseline the many-lights benchmark times against.
    An object lit by more than ``block_lights`` (at most MAX_LIGHTS) reads them from the light
    texture; fewer (0: every lit object) only to measure the two against each other. ``portable``
    draws each object with ``variant.portable_variant`` (the general contract: every light of the
    scene, none culled, every term, no products) instead of the tuned ``variant_for``."""
    view = view_matrix(scene.camera)
    aspect = size[0] / size[1]
    projection = projection_matrix(scene.camera, aspect)
    tables = _LightTables(scene, view)
    items, skipped_objects, lit_pairs, skipped_lights = [], [], 0, 0
    for planned, index in enumerate(front_to_back(scene, view)):
        report("planning the draws", planned, len(scene.objects), "objects")
        obj = scene.objects[index]
        if cull_outside_view and not in_view(scene.camera, aspect, obj, view):
            skipped_objects.append(obj.name)
            continue
        model_view = view @ model_matrix(obj.transform)
        culled = cull_back_faces and back_faces_hidden(obj, model_view, scene.camera.near)
        lit_as = replace(scene, two_sided=False) if culled and scene.two_sided else scene
        candidates = in_shader_order(scene.lights) if portable else active_lights(lit_as, obj)
        lights = candidates if portable else reaching_lights(lit_as, obj, candidates, light_epsilon)
        if strongest is not None:
            lights = strongest_lights(lit_as, obj, lights, strongest)
        lit_pairs += len(candidates)
        skipped_lights += len(candidates) - len(lights)
        items.append(_item(lit_as, index, view, model_view, projection, ids, candidates, lights, tables, culled,
                           size, light_epsilon, block_lights, portable))
    texels = light_texels(scene.lights, view) if any(item.light_list is not None for item in items) else None
    return RenderPlan(size, dtype, ids, scene.background, tuple(items), texels, lit_pairs, skipped_lights,
                      tuple(skipped_objects))
