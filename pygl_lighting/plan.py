"""The render plan: everything a render will bind and draw, decided before any OpenGL call.

``plan_render(scene, size, ...)`` turns a scene into draw items (the variant, its uniform values,
the light block's bytes, the maps with their texture units, the mesh and the attributes it
feeds), nearest object first. It is pure data: the tests inspect it without a context, and the
renderer executes it (uploads everything, then binds and draws). No OpenGL here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .interface import (ATTRIBUTES, LIGHT_DTYPE, SAMPLERS, UNIFORMS, DrawInputs, Sampler, UniformValue,
                        VertexAttribute)
from .model import Color, Light, MeshSource, Scene, SceneObject, TextureMap, lit_materials
from .transforms import light_vector, model_matrix, projection_matrix, view_matrix
from .uniforms import gpu_float, spot_cos_cutoff
from .variant import ShaderVariant, active_lights, variant_for


@dataclass(frozen=True)
class DrawItem:
    """One object's draw: ``uniforms`` hold every uniform the variant's program declares (samplers
    with their units), ``lights`` the std140 bytes of its light block (empty without lights),
    ``maps`` (unit, map) pairs."""

    object_index: int
    name: str
    variant: ShaderVariant
    mesh: MeshSource
    attributes: tuple[VertexAttribute, ...]
    uniforms: tuple[tuple[str, UniformValue], ...]
    lights: bytes
    maps: tuple[tuple[int, TextureMap], ...]


@dataclass(frozen=True)
class RenderPlan:
    """A whole render: the target (size, RGBA ``dtype``, coverage ``ids``), its clear colour, and
    the draws in order."""

    size: tuple[int, int]
    dtype: str
    ids: bool
    background: Color
    items: tuple[DrawItem, ...]


def pack_lights(lights: tuple[Light, ...], view: np.ndarray) -> bytes:
    """The std140 bytes of ``u_light[]``: lights moved to eye space by the view matrix."""
    block = np.zeros(len(lights), LIGHT_DTYPE)
    for i, light in enumerate(lights):
        vector = light_vector(view, light)
        if light.type == "directional":
            vector = vector / np.linalg.norm(vector)  # in float64, so no float32 underflow
        block[i]["position"] = (*vector, float(light.type == "positional"))
        spot = view[:3, :3] @ np.asarray(light.spot_direction, np.float64)
        block[i]["spotDirection"] = spot / np.linalg.norm(spot)
        block[i]["spotExponent"] = gpu_float(light.spot_exponent)
        block[i]["spotCosCutoff"] = spot_cos_cutoff(light.spot_cutoff_deg)
        block[i]["ambient"], block[i]["diffuse"], block[i]["specular"] = light.ambient, light.diffuse, light.specular
        c0, c1, c2 = light.attenuation
        block[i]["constantAttenuation"], block[i]["linearAttenuation"], block[i]["quadraticAttenuation"] = c0, c1, c2
    return block.tobytes()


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


def _item(scene: Scene, index: int, view: np.ndarray, projection: np.ndarray, ids: bool) -> DrawItem:
    obj = scene.objects[index]
    variant = variant_for(scene, obj, output_id=ids)
    materials = lit_materials(scene, obj)
    inputs = DrawInputs(view @ model_matrix(obj.transform), projection, materials[0], materials[-1],
                        scene.global_ambient, index + 1)
    maps = _maps(obj, variant)
    uniforms = [(u.name, u.value(inputs)) for u in UNIFORMS if u.declared(variant)]
    uniforms += [(sampler.name, sampler.unit) for sampler, _ in maps]
    lights = active_lights(scene, obj)
    return DrawItem(index, obj.name, variant, obj.mesh, tuple(a for a in ATTRIBUTES if a.needed(variant)),
                    tuple(uniforms), pack_lights(lights, view) if lights else b"",
                    tuple((sampler.unit, texture) for sampler, texture in maps))


def plan_render(scene: Scene, size: tuple[int, int], dtype: str = "f4", ids: bool = False) -> RenderPlan:
    """The plan for rendering ``scene`` at ``size`` = (width, height) into an RGBA ``dtype`` target
    ("f4" float32, "f1" 8-bit), with the coverage output when ``ids``."""
    view = view_matrix(scene.camera)
    projection = projection_matrix(scene.camera, size[0] / size[1])
    items = tuple(_item(scene, index, view, projection, ids) for index in front_to_back(scene, view))
    return RenderPlan(size, dtype, ids, scene.background, items)
