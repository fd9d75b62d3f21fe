"""The scene model: plain, immutable dataclasses. No OpenGL here.

Colours are RGBA tuples (alpha used only where OpenGL uses it: the material's diffuse alpha is
the result's alpha). Positions and directions are in world space.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

Vec3 = tuple[float, float, float]
Color = tuple[float, float, float, float]

LightType = Literal["directional", "positional"]
SpecularModel = Literal["phong", "blinn-phong"]
AttenuationForm = Literal["clamped", "unclamped"]
# Where the equation is evaluated: per fragment (Phong shading), per vertex (Gouraud shading), or
# "hybrid": emission, ambient and diffuse per vertex, the specular term per fragment.
Shading = Literal["fragment", "vertex", "hybrid"]
ProfileName = Literal["lecture", "gl21"]  # whose defaults and ranges a scene file follows
Filter = Literal["nearest", "bilinear"]  # GL_NEAREST, GL_LINEAR; level 0 only, no mipmaps
Wrap = Literal["repeat", "clamp", "mirror", "border"]  # GL_REPEAT, _CLAMP_TO_EDGE, _MIRRORED_REPEAT, _CLAMP_TO_BORDER
MaterialTerm = Literal["emission", "ambient", "diffuse", "specular", "shininess"]
MATERIAL_TERMS: tuple[MaterialTerm, ...] = ("emission", "ambient", "diffuse", "specular", "shininess")
Attribute = Literal["colors", "gloss", "texcoords"]  # the optional per-vertex attributes of a mesh

MAX_LIGHTS = 8  # OpenGL 2.1's GL_MAX_LIGHTS minimum (the gl21 profile's limit), and the light block's bound
MAX_SCENE_LIGHTS = 1024  # a scene's limit otherwise: more than MAX_LIGHTS come from the light texture
BudgetKind = Literal["exact", "lsb", "abs"]


@dataclass(frozen=True)
class ErrorBudget:
    """How far a render may be from the ideal (the float64 per-fragment equation) when the host
    picks the cheapest shading for it (``pygl_lighting.tradeoff.budget``). "exact": per fragment,
    the ideal's own equation; "lsb": every channel of the RGBA8 render within ``bound`` 8-bit codes
    of the ideal's; "abs": every channel of the float32 render within ``bound`` of the ideal."""

    kind: BudgetKind
    bound: float = 0.0

    @classmethod
    def parse(cls, text: str) -> ErrorBudget:
        """``"exact"``, ``"NLSB"`` (N a whole number >= 1, e.g. ``"1lsb"``) or a number in (0, 1)
        such as ``"1e-3"``; ValueError saying what is expected otherwise."""
        expected = f"expected exact, 1lsb (N lsb for N 8-bit steps) or a number in (0, 1) such as 1e-3, not {text!r}"
        word = text.strip().lower()
        if word == "exact":
            return cls("exact")
        if word.endswith("lsb"):
            steps = word[:-3]
            if not steps.isdigit() or int(steps) < 1:
                raise ValueError(expected)
            return cls("lsb", float(int(steps)))
        try:
            value = float(word)
        except ValueError:
            raise ValueError(expected) from None
        if not 0.0 < value < 1.0:
            raise ValueError(expected)
        return cls("abs", value)

    def __str__(self) -> str:
        return {"exact": "exact", "lsb": f"{self.bound:g}lsb", "abs": f"{self.bound:g}"}[self.kind]


@dataclass(frozen=True)
class Light:
    """A light source; mirrors gl_LightSourceParameters.

    ``vector`` is the direction towards the light for a directional light (OpenGL's position
    with w = 0), or the light's position for a positional one. ``attenuation`` holds
    (c0, c1, c2) of f_att = 1 / (c0 + c1 d + c2 d^2); directional lights are never attenuated.
    A positional light with ``spot_cutoff_deg`` other than 180 is a spotlight: lit only within
    that angle of ``spot_direction``, by max(-L.D, 0)^spot_exponent.
    """

    type: LightType
    vector: Vec3
    ambient: Color = (0.0, 0.0, 0.0, 1.0)
    diffuse: Color = (1.0, 1.0, 1.0, 1.0)
    specular: Color = (1.0, 1.0, 1.0, 1.0)
    attenuation: Vec3 = (1.0, 0.0, 0.0)
    spot_direction: Vec3 = (0.0, 0.0, -1.0)
    spot_cutoff_deg: float = 180.0
    spot_exponent: float = 0.0

    @property
    def is_spot(self) -> bool:
        return self.type == "positional" and self.spot_cutoff_deg != 180.0


@dataclass(frozen=True)
class Material:
    """Per-object material; mirrors gl_MaterialParameters, with OpenGL 2.1's defaults."""

    emission: Color = (0.0, 0.0, 0.0, 1.0)
    ambient: Color = (0.2, 0.2, 0.2, 1.0)
    diffuse: Color = (0.8, 0.8, 0.8, 1.0)
    specular: Color = (0.0, 0.0, 0.0, 1.0)
    shininess: float = 0.0


@dataclass(frozen=True)
class TextureMap:
    """An image file sampled with texture coordinates (u, v), (0, 0) at the image's bottom-left
    corner as in OpenGL; ``wrap`` is (along u, along v); ``border_color`` is what "border" gives
    outside the image (GL's default: transparent black). Texel values are used as stored (c / 255,
    no sRGB decoding), as fixed-function OpenGL did, and only level 0 is sampled (no mipmaps)."""

    path: Path
    filter: Filter = "bilinear"
    wrap: tuple[Wrap, Wrap] = ("repeat", "repeat")
    border_color: Color = (0.0, 0.0, 0.0, 0.0)


# Where a material term comes from: the object's constant alone ("object"), or the constant times
# the vertex colour ("vertex"; for shininess the vertex's gloss), or times a map's texel.
Source = Literal["object", "vertex"] | TextureMap


@dataclass(frozen=True)
class MaterialSources:
    """Each term's source, shared by both sides of a two-sided object. The colour terms multiply
    their constant by the vertex colour (RGBA) or the texel (RGBA); shininess multiplies its
    constant by a gloss value in [0, 1]: the vertex's gloss, or the map's red channel."""

    emission: Source = "object"
    ambient: Source = "object"
    diffuse: Source = "object"
    specular: Source = "object"
    shininess: Source = "object"

    def of(self, term: MaterialTerm) -> Source:
        return getattr(self, term)

    def attribute(self, term: MaterialTerm) -> Attribute | None:
        """The per-vertex attribute ``term``'s source reads: the vertex colours (gloss, for
        shininess), texture coordinates for a map, None for the object's constant."""
        source = self.of(term)
        if source == "object":
            return None
        if source == "vertex":
            return "gloss" if term == "shininess" else "colors"
        return "texcoords"


@dataclass(frozen=True)
class Camera:
    """A look-at camera with a symmetric perspective projection."""

    eye: Vec3 = (0.0, 0.0, 5.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_y_deg: float = 45.0
    near: float = 0.1
    far: float = 100.0


@dataclass(frozen=True)
class Transform:
    """Model transform M = T(translate) * Rz * Ry * Rx * S(scale): rotations about the world
    X, then Y, then Z axis, in degrees; ``scale`` may be non-uniform."""

    translate: Vec3 = (0.0, 0.0, 0.0)
    rotate_deg: Vec3 = (0.0, 0.0, 0.0)
    scale: Vec3 = (1.0, 1.0, 1.0)


@dataclass(frozen=True)
class PrimitiveMesh:
    """A procedural mesh with exact normals. ``params`` are sorted (name, value) pairs."""

    kind: Literal["sphere", "torus", "plane", "cube"]
    params: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class FileMesh:
    """A mesh read from a file by trimesh (OBJ, PLY, STL, glTF/GLB, ...)."""

    path: Path


IDENTITY_MATRIX: tuple[float, ...] = (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)


@dataclass(frozen=True)
class GltfPrimitive:
    """One primitive of one mesh of a glTF 2.0 file (``meshes[mesh].primitives[primitive]``), its
    vertices placed by ``matrix`` (16 numbers, column-major as glTF writes them): the world matrix
    of the node that draws it, so that any node hierarchy, shear included, is drawn exactly."""

    path: Path
    mesh: int
    primitive: int
    matrix: tuple[float, ...] = IDENTITY_MATRIX


@dataclass(frozen=True)
class MeshPart:
    """Some of another mesh's triangles: ``triangles``, int32 indices into the triangles of
    ``build_mesh(mesh)``, in the order the part draws them; the part keeps every vertex of its base,
    so each of its triangles is rasterised and lit as in the base. Internal (the error budget splits
    an object by shading frequency with it): a scene file cannot hold one. ``triangles`` is bytes so
    that a part is hashable cheaply (bytes caches its hash) as the renderer's mesh caches key it."""

    mesh: PrimitiveMesh | FileMesh | GltfPrimitive
    triangles: bytes


MeshSource = PrimitiveMesh | FileMesh | GltfPrimitive | MeshPart


def base_mesh(source: MeshSource) -> PrimitiveMesh | FileMesh | GltfPrimitive:
    """The mesh ``source`` draws triangles of: a part's base, else ``source`` itself."""
    return source.mesh if isinstance(source, MeshPart) else source


@dataclass(frozen=True)
class SceneObject:
    """One drawn object: a mesh placed by a transform, with a material (and, for two-sided
    lighting, a back material; None: the same as the front). ``sources`` say where each material
    term comes from; ``texture`` is a map that multiplies the lit colour (OpenGL's GL_MODULATE
    texture environment), applied after lighting. ``specular_model`` and ``shading`` override the
    scene's for this object (None: the scene's)."""

    name: str
    mesh: MeshSource
    transform: Transform = Transform()
    material: Material = Material()
    back_material: Material | None = None
    sources: MaterialSources = MaterialSources()
    texture: TextureMap | None = None
    specular_model: SpecularModel | None = None
    shading: Shading | None = None

    @property
    def attributes(self) -> tuple[Attribute, ...]:
        """The per-vertex attributes the sources and the texture read, each once."""
        wanted = [self.sources.attribute(term) for term in MATERIAL_TERMS]
        wanted.append("texcoords" if self.texture is not None else None)
        return tuple(dict.fromkeys(a for a in wanted if a is not None))


@dataclass(frozen=True)
class Scene:
    """Everything one render needs. ``lights`` keep the file's order. ``profile`` records whose
    defaults and ranges the scene file was read with (the rendering itself uses the fields)."""

    profile: ProfileName = "lecture"
    camera: Camera = Camera()
    lights: tuple[Light, ...] = ()
    objects: tuple[SceneObject, ...] = ()
    global_ambient: Color = (0.2, 0.2, 0.2, 1.0)
    specular_model: SpecularModel = "blinn-phong"
    attenuation: AttenuationForm = "clamped"
    shading: Shading = "fragment"
    local_viewer: bool = True  # False: V = the view direction everywhere (OpenGL's default)
    two_sided: bool = False  # back faces lit with the back material, normal reversed
    # GL_SEPARATE_SPECULAR_COLOR: the specular sum is added after an object's texture modulates
    # the rest (GL_SINGLE_COLOR, False: the texture modulates the specular term too)
    separate_specular: bool = False
    background: Color = (0.0, 0.0, 0.0, 1.0)
    budget: ErrorBudget | None = None  # render and check pick the cheapest shading within it
    source: str = field(default="<memory>", compare=False)
    # What reading the source approximated or left out (a glTF file's metal-rough materials, say),
    # one line each, for the user to see; empty for a scene file, which is read exactly.
    notes: tuple[str, ...] = field(default=(), compare=False)


def lit_materials(scene: Scene, obj: SceneObject) -> tuple[Material, ...]:
    """The materials ``obj`` is lit with: its own, and its back material when lighting is two-sided."""
    return (obj.material, obj.back_material or obj.material) if scene.two_sided else (obj.material,)


def specular_model_of(scene: Scene, obj: SceneObject) -> SpecularModel:
    """The specular model ``obj`` is lit with: its own, or the scene's."""
    return obj.specular_model or scene.specular_model


def shading_of(scene: Scene, obj: SceneObject) -> Shading:
    """Where the equation is evaluated on ``obj``: its own shading frequency, or the scene's."""
    return obj.shading or scene.shading


def with_shading(scene: Scene, shading: Shading) -> Scene:
    """``scene`` with every object shaded with ``shading`` (the objects' own frequencies cleared)."""
    return replace(scene, shading=shading, objects=tuple(replace(o, shading=None) for o in scene.objects))


def map_materials(obj: SceneObject, change: Callable[[Material], Material]) -> SceneObject:
    """``obj`` with ``change`` applied to its material and back material."""
    back = None if obj.back_material is None else change(obj.back_material)
    return replace(obj, material=change(obj.material), back_material=back)
