"""Reading and validating scene files (JSON, format "pygl_lighting/scene", version 1).

Every rule a scene breaks is reported as a SceneError naming the field path and the rule, e.g.
``lights[2].attenuation: coefficients must be finite and >= 0, not all zero``. The format is
documented in docs/scene-format.md.
"""

from __future__ import annotations

import json
import math
import typing
from collections.abc import Callable
from dataclasses import dataclass, replace
from functools import partial
from importlib import resources
from pathlib import Path
from typing import Any, TypeVar

from .errors import MeshError, SceneError, TextureError, json_type
from .files import check_regular_file
from .geometry import PRIMITIVE_PARAMS, build_mesh, check_budget, require
from .gltf_document import GLTF_SUFFIXES
from .model import (
    IDENTITY_MATRIX,
    MATERIAL_TERMS,
    MAX_LIGHTS,
    MAX_SCENE_LIGHTS,
    AttenuationForm,
    Camera,
    Color,
    ErrorBudget,
    FileMesh,
    Filter,
    GltfPrimitive,
    Light,
    LightType,
    Material,
    MaterialSources,
    MeshSource,
    PrimitiveMesh,
    ProfileName,
    Scene,
    SceneObject,
    Shading,
    Source,
    SpecularModel,
    TextureMap,
    Transform,
    Vec3,
    Wrap,
)
from .scene_size import MAX_OBJECTS, check_scene_size
from .textures import load_texture

FORMAT = "pygl_lighting/scene"
VERSION = 1
BLACK: Color = (0.0, 0.0, 0.0, 1.0)
WHITE: Color = (1.0, 1.0, 1.0, 1.0)


@dataclass(frozen=True)
class Profile:
    """What a profile changes in a scene file: defaults of fields not given, and ranges."""

    max_exponent: float  # shininess and spot exponent
    attenuation: AttenuationForm | None  # the default form; None: the lecture's choice of either
    local_viewer: bool
    shading: Shading
    first_light_only: bool  # OpenGL: light 0 is white, lights 1-7 black, unless given
    hybrid: bool  # whether "hybrid" shading is allowed (OpenGL 2.1's fixed function has none)
    max_lights: int  # OpenGL 2.1 has 8; past 8 the shader reads the lights from a texture


PROFILES: dict[ProfileName, Profile] = {
    "lecture": Profile(max_exponent=10_000.0, attenuation=None, local_viewer=True, shading="fragment",
                       first_light_only=False, hybrid=True, max_lights=MAX_SCENE_LIGHTS),
    "gl21": Profile(max_exponent=128.0, attenuation="unclamped", local_viewer=False, shading="vertex",
                    first_light_only=True, hybrid=False, max_lights=MAX_LIGHTS),
}
MAX_DIVISIONS = 4096  # per mesh parameter: 4096 x 4096 quads is already 33 M triangles
# Magnitudes the shader's float32 arithmetic handles without overflow, underflow or flushing:
MAX_MAGNITUDE = 1e6  # coordinates, colours, scales, attenuation coefficients
MIN_MAGNITUDE = 1e-6  # the smallest non-zero scale or attenuation coefficient
MAX_DEPTH_RATIO = 1e6  # far / near
MAX_SCENE_BYTES = 16 * 2**20  # a scene file's size: decoded, JSON took 6 to 10 times as much memory
# A term from the vertex or a map multiplies its factor by that source; without a factor the source
# alone gives the term (as GL_COLOR_MATERIAL does), and a gloss of 1 gives this shininess:
DEFAULT_GLOSS_SHININESS = 128.0  # OpenGL 2.1's largest shininess

T = TypeVar("T")
Choice = TypeVar("Choice", bound=str)
_MISSING = object()


def default_scene_path() -> Path:
    """The built-in default scene: a sphere and a torus on a plane, two lights."""
    return Path(str(resources.files("pygl_lighting") / "data" / "default_scene.json"))


def load_scene(path: str | Path | None = None) -> Scene:
    """Read and validate a scene file, or a glTF 2.0 file (``.gltf``, ``.glb``: see
    ``gltf_scene``), and check the whole scene is within its size limits (``scene_size``: objects,
    triangles drawn, mesh bytes); ``None`` loads the built-in default scene."""
    path = Path(path) if path is not None else default_scene_path()
    if path.suffix.lower() in GLTF_SUFFIXES:
        from .gltf_scene import load_gltf_scene  # imported here: it imports this module

        gltf_scene = load_gltf_scene(path)
        check_scene_size(gltf_scene)
        return gltf_scene
    try:
        check_regular_file(path, MAX_SCENE_BYTES)  # a FIFO would block the read, /dev/zero never end it
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise SceneError("", "scene file not found", str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise SceneError("", f"cannot read the scene file ({exc})", str(path)) from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise SceneError("", f"line {exc.lineno}, column {exc.colno}: invalid JSON: {exc.msg}", str(path)) from None
    except ValueError as exc:  # e.g. an integer literal over Python's digit limit
        raise SceneError("", f"invalid JSON: {exc}", str(path)) from None
    except RecursionError:
        raise SceneError("", "invalid JSON: nested too deeply", str(path)) from None
    scene = parse_scene(data, base_dir=path.parent, source=str(path))
    check_scene_size(scene)
    return scene


def parse_scene(data: Any, base_dir: Path = Path("."), source: str = "<memory>") -> Scene:
    """Validate already-decoded scene data (a dict as from ``json.load``)."""
    try:
        return _scene(data, base_dir, source)
    except SceneError as exc:
        raise SceneError(exc.where, exc.rule, source) from None


class _Fields:
    """The keys of one JSON object, taken one by one; what is left over at the end is unknown."""

    def __init__(self, data: Any, where: str) -> None:
        if not isinstance(data, dict):
            raise SceneError(where, f"must be an object, not {json_type(data)}")
        self.data = dict(data)
        self.where = where

    def path(self, key: str) -> str:
        return f"{self.where}.{key}" if self.where else key

    def take(self, key: str, parse: Callable[[Any, str], T], default: Any = _MISSING) -> T:
        if key not in self.data:
            if default is _MISSING:
                raise SceneError(self.path(key), "required field is missing")
            return default
        return parse(self.data.pop(key), self.path(key))

    def finish(self, known: list[str]) -> None:
        for key in self.data:
            raise SceneError(self.path(key), f"unknown field (expected one of: {', '.join(known)})")


def _brief(value: Any) -> str:
    """``repr(value)``, cut to 60 characters: a message stays one readable line."""
    text = repr(value)
    return text if len(text) <= 60 else f"{text[:50]}... ({len(text)} characters)"


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SceneError(where, f"must be a number, not {json_type(value)}")
    try:
        number = float(value)
    except OverflowError:
        raise SceneError(where, f"is an integer too large to be a float: must be at most {MAX_MAGNITUDE:g} in "
                         "magnitude (the shader computes in float32)") from None
    if not math.isfinite(number):
        raise SceneError(where, "must be finite (NaN and Infinity are not allowed)")
    if abs(number) > MAX_MAGNITUDE:
        raise SceneError(where, f"must be at most {MAX_MAGNITUDE:g} in magnitude (the shader computes in float32)")
    return number


def _numbers(value: Any, where: str, sizes: tuple[int, ...]) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) not in sizes:
        wanted = " or ".join(str(n) for n in sizes)
        raise SceneError(where, f"must be an array of {wanted} numbers")
    return tuple(_number(v, f"{where}[{i}]") for i, v in enumerate(value))


def _vec3(value: Any, where: str) -> Vec3:
    x, y, z = _numbers(value, where, (3,))
    return x, y, z


def _nonzero_vec3(value: Any, where: str) -> Vec3:
    v = _vec3(value, where)
    if not any(v):
        raise SceneError(where, "must not be the zero vector")
    return v


def _color(value: Any, where: str) -> Color:
    """RGB or RGBA, each channel finite and >= 0 (light intensities may exceed 1); alpha defaults to 1."""
    c = _numbers(value, where, (3, 4))
    if min(c) < 0.0:
        raise SceneError(where, "colour channels must be >= 0")
    return (*c, 1.0) if len(c) == 3 else c  # type: ignore[return-value]  # 3 or 4 numbers: _numbers checked


def _boolean(value: Any, where: str) -> bool:
    if not isinstance(value, bool):
        raise SceneError(where, f"must be true or false, not {json_type(value)}")
    return value


def _unit_color(value: Any, where: str) -> Color:
    c = _color(value, where)
    if max(c) > 1.0:
        raise SceneError(where, "colour channels must be in [0, 1]")
    return c


def _choice(options: tuple[Choice, ...]) -> Callable[[Any, str], Choice]:
    """A parser of one of ``options``, typed as they are (a Literal's values give that Literal)."""
    def parse(value: Any, where: str) -> Choice:
        if value not in options:
            raise SceneError(where, f"must be one of {', '.join(repr(o) for o in options)}, not {_brief(value)}")
        return value

    return parse


SPECULAR_MODELS: tuple[SpecularModel, ...] = ("blinn-phong", "phong")
SHADINGS: tuple[Shading, ...] = typing.get_args(Shading)


def _scene(data: Any, base_dir: Path, source: str) -> Scene:
    f = _Fields(data, "")
    fmt = f.take("format", lambda v, w: v)
    if fmt != FORMAT:
        raise SceneError("format", f"must be {FORMAT!r}, not {_brief(fmt)}")
    version = f.take("version", lambda v, w: v)
    if type(version) is not int or version != VERSION:
        raise SceneError("version", f"unsupported version {_brief(version)}: this build reads version {VERSION}")
    profile_name = f.take("profile", _choice(tuple(PROFILES)), "lecture")
    profile = PROFILES[profile_name]
    defaults = Scene()
    attenuation: AttenuationForm = f.take("attenuation", _choice(("clamped", "unclamped")),
                                          profile.attenuation or defaults.attenuation)
    if profile.attenuation is not None and attenuation != profile.attenuation:
        raise SceneError("attenuation", f"the {profile_name} profile uses OpenGL's {profile.attenuation} form")
    scene = Scene(
        profile=profile_name,
        camera=f.take("camera", _camera, Camera()),
        global_ambient=f.take("global_ambient", _color, defaults.global_ambient),
        specular_model=f.take("specular_model", _choice(SPECULAR_MODELS), defaults.specular_model),
        attenuation=attenuation,
        shading=f.take("shading", _shading(profile), profile.shading),
        local_viewer=f.take("local_viewer", _boolean, profile.local_viewer),
        two_sided=f.take("two_sided", _boolean, defaults.two_sided),
        separate_specular=f.take("separate_specular", _boolean, defaults.separate_specular),
        background=f.take("background", _unit_color, defaults.background),
        budget=f.take("budget", _budget, None),
        lights=f.take("lights", lambda v, w: _lights(v, w, profile), ()),
        objects=f.take("objects", lambda v, w: _objects(v, w, base_dir, profile)),
        source=source,
    )
    f.finish(["format", "version", "profile", "camera", "global_ambient", "specular_model", "attenuation",
              "shading", "local_viewer", "two_sided", "separate_specular", "background", "budget", "lights", "objects"])
    _check_hybrid_lights(scene)
    return scene


def _check_hybrid_lights(scene: Scene) -> None:
    """Hybrid shading reads its lights from the light block alone: at most MAX_LIGHTS."""
    if len(scene.lights) <= MAX_LIGHTS:
        return
    hybrid = ["shading"] if scene.shading == "hybrid" and any(o.shading is None for o in scene.objects) else []
    hybrid += [f"objects[{i}].shading" for i, o in enumerate(scene.objects) if o.shading == "hybrid"]
    if hybrid:
        raise SceneError(hybrid[0], f"hybrid shading takes at most {MAX_LIGHTS} lights (the light block), "
                                    f"not {len(scene.lights)}: light those objects per fragment or per vertex")


def _budget(value: Any, where: str) -> ErrorBudget:
    if not isinstance(value, str):
        raise SceneError(where, f"expected a string such as \"1lsb\", \"1e-3\" or \"exact\", not {_brief(value)}")
    try:
        return ErrorBudget.parse(value)
    except ValueError as exc:
        raise SceneError(where, str(exc)) from None


def _record(data: Any, where: str, cls: type[T], parsers: dict[str, Callable[[Any, str], Any]]) -> T:
    """A dataclass read field by field; a field not given keeps the dataclass's default."""
    f = _Fields(data, where)
    defaults = cls()
    values = {name: f.take(name, parse, getattr(defaults, name)) for name, parse in parsers.items()}
    f.finish(list(parsers))
    return cls(**values)


def _shading(profile: Profile) -> Callable[[Any, str], Shading]:
    """The parser of a shading frequency: one of SHADINGS, and not "hybrid" where ``profile`` has none."""
    choice = _choice(SHADINGS)

    def parse(value: Any, where: str) -> Shading:
        shading = choice(value, where)
        if shading == "hybrid" and not profile.hybrid:
            raise SceneError(where, "the gl21 profile has no 'hybrid' shading (OpenGL 2.1's fixed function lights "
                                    "per vertex): use 'vertex' or 'fragment', or the lecture profile")
        return shading
    return parse


def _camera(data: Any, where: str) -> Camera:
    camera = _record(data, where, Camera, {"eye": _vec3, "target": _vec3, "up": _nonzero_vec3,
                                           "fov_y_deg": _number, "near": _number, "far": _number})
    forward = [t - e for t, e in zip(camera.target, camera.eye)]
    if not any(forward):
        raise SceneError(f"{where}.target", "must differ from camera.eye")
    # Compare directions, not magnitudes, so that tiny vectors do not underflow the test.
    f_unit, u_unit = _unit(forward), _unit(camera.up)
    cross = [f_unit[1] * u_unit[2] - f_unit[2] * u_unit[1],
             f_unit[2] * u_unit[0] - f_unit[0] * u_unit[2],
             f_unit[0] * u_unit[1] - f_unit[1] * u_unit[0]]
    if math.hypot(*cross) <= 1e-6:
        raise SceneError(f"{where}.up", "must not be parallel to the viewing direction (target - eye)")
    if not 0.0 < camera.fov_y_deg < 180.0:
        raise SceneError(f"{where}.fov_y_deg", "must be in (0, 180) degrees")
    if not 0.0 < camera.near < camera.far:
        raise SceneError(f"{where}.near", "must satisfy 0 < near < far")
    if camera.far / camera.near > MAX_DEPTH_RATIO:
        raise SceneError(f"{where}.far", f"far / near must be at most {MAX_DEPTH_RATIO:g} (float32 depth)")
    return camera


def _unit(v: list[float] | tuple[float, ...]) -> list[float]:
    biggest = max(abs(c) for c in v)
    scaled = [c / biggest for c in v]
    length = math.hypot(*scaled)
    return [c / length for c in scaled]


def _attenuation(value: Any, where: str) -> Vec3:
    c = _numbers(value, where, (3,))
    if min(c) < 0.0 or not any(c):
        raise SceneError(where, "coefficients must be finite and >= 0, not all zero")
    if any(0.0 < v < MIN_MAGNITUDE for v in c):
        raise SceneError(where, f"each coefficient must be 0 or at least {MIN_MAGNITUDE:g} (float32 would lose it)")
    constant, linear, quadratic = c
    return constant, linear, quadratic


def _lights(data: Any, where: str, profile: Profile) -> tuple[Light, ...]:
    if not isinstance(data, list):
        raise SceneError(where, f"must be an array, not {json_type(data)}")
    if len(data) > profile.max_lights:
        in_profile = " in the gl21 profile" if profile.max_lights == MAX_LIGHTS else ""
        raise SceneError(where, f"at most {profile.max_lights} lights are supported{in_profile}, not {len(data)}")
    return tuple(_light(item, f"{where}[{i}]", i, profile) for i, item in enumerate(data))


def _light(data: Any, where: str, index: int, profile: Profile) -> Light:
    f = _Fields(data, where)
    kind: LightType = f.take("type", _choice(("directional", "positional")))
    d = Light(kind, (0.0, 0.0, 1.0))
    if profile.first_light_only and index > 0:
        d = replace(d, diffuse=BLACK, specular=BLACK)
    if kind == "directional":
        vector = f.take("to_light", _nonzero_vec3)
        attenuation = d.attenuation
        spot: dict[str, Any] = {}
        known = ["type", "to_light"]
    else:
        vector = f.take("position", _vec3)
        attenuation = f.take("attenuation", _attenuation, d.attenuation)
        spot = {
            "spot_direction": f.take("spot_direction", _nonzero_vec3, d.spot_direction),
            "spot_cutoff_deg": f.take("spot_cutoff_deg", _spot_cutoff, d.spot_cutoff_deg),
            "spot_exponent": f.take("spot_exponent", _exponent(profile), d.spot_exponent),
        }
        known = ["type", "position", "attenuation", *spot]
    light = Light(
        type=kind,
        vector=vector,
        ambient=f.take("ambient", _color, d.ambient),
        diffuse=f.take("diffuse", _color, d.diffuse),
        specular=f.take("specular", _color, d.specular),
        attenuation=attenuation,
        **spot,
    )
    f.finish(known + ["ambient", "diffuse", "specular"])
    return light


def _spot_cutoff(value: Any, where: str) -> float:
    angle = _number(value, where)
    if not (0.0 <= angle <= 90.0 or angle == 180.0):
        raise SceneError(where, "must be in [0, 90] degrees, or 180 (no cone)")
    return angle


def _objects(data: Any, where: str, base_dir: Path, profile: Profile) -> tuple[SceneObject, ...]:
    if not isinstance(data, list) or not data:
        raise SceneError(where, "must be a non-empty array of objects")
    if len(data) > MAX_OBJECTS:  # before parsing them: 100,000 objects take seconds to parse
        raise SceneError(where, f"{len(data):,} objects, more than the {MAX_OBJECTS:,} a scene may have "
                         "(MAX_OBJECTS): use fewer objects")
    objects = tuple(_object(item, f"{where}[{i}]", base_dir, profile) for i, item in enumerate(data))
    seen: set[str] = set()
    for i, obj in enumerate(objects):
        if obj.name in seen:
            raise SceneError(f"{where}[{i}].name", f"duplicate object name {_brief(obj.name)}")
        seen.add(obj.name)
    return objects


def _object(data: Any, where: str, base_dir: Path, profile: Profile) -> SceneObject:
    f = _Fields(data, where)
    name = f.take("name", _name, where)
    mesh = f.take("mesh", lambda v, w: _mesh(v, w, base_dir))
    transform = f.take("transform", _transform, Transform())
    material, sources = f.take("material", lambda v, w: _material(v, w, profile, base_dir),
                               (Material(), MaterialSources()))
    back_material = f.take("back_material", lambda v, w: _back_material(v, w, profile, sources), None)
    texture = f.take("texture", lambda v, w: _texture_map(v, w, base_dir), None)
    specular_model = f.take("specular_model", _choice(SPECULAR_MODELS), None)
    shading = f.take("shading", _shading(profile), None)
    f.finish(["name", "mesh", "transform", "material", "back_material", "texture", "specular_model", "shading"])
    _check_mesh_attributes(mesh, sources, texture, where)
    return SceneObject(name, mesh, transform, material, back_material, sources, texture, specular_model, shading)


def _check_mesh_attributes(mesh: MeshSource, sources: MaterialSources, texture: TextureMap | None, where: str) -> None:
    """The mesh must carry what the sources read: vertex colours, gloss, texture coordinates."""
    needs = [(f"{where}.material.{term}", attribute, f"the {term} term's source")
             for term in MATERIAL_TERMS if (attribute := sources.attribute(term)) is not None]
    if texture is not None:
        needs.append((f"{where}.texture", "texcoords", "the object's texture"))
    for path, attribute, needed_for in needs:
        try:
            require(mesh, attribute, needed_for)
        except MeshError as exc:
            raise SceneError(path, str(exc)) from None


def _name(value: Any, where: str) -> str:
    if not isinstance(value, str) or not value:
        raise SceneError(where, "must be a non-empty string")
    return value


def _mesh(data: Any, where: str, base_dir: Path) -> MeshSource:
    f = _Fields(data, where)
    # (with "gltf", "primitive" is the index of the glTF mesh's primitive)
    if ("primitive" in f.data and "gltf" not in f.data) + ("file" in f.data) + ("gltf" in f.data) != 1:
        raise SceneError(where, "must have exactly one of 'primitive', 'file' or 'gltf'")
    if "gltf" in f.data:
        return _gltf_mesh(f, base_dir)
    if "file" in f.data:
        path = f.take("file", _name)
        f.finish(["file"])
        resolved = _resolve(base_dir, path, f"{where}.file")
        if not resolved.exists() or resolved.is_dir():
            raise SceneError(f"{where}.file", f"mesh file not found: {resolved}")
        return _built(FileMesh(resolved), f"{where}.file")
    kind = f.take("primitive", _choice(tuple(PRIMITIVE_PARAMS)))
    params = []
    for name, (_, minimum) in PRIMITIVE_PARAMS[kind].items():
        value = f.take(name, _number, None)
        if value is None:
            continue
        if minimum is None and value <= 0.0:
            raise SceneError(f"{where}.{name}", "must be > 0")
        if minimum is None and value < MIN_MAGNITUDE:
            raise SceneError(f"{where}.{name}", f"must be at least {MIN_MAGNITUDE:g} (float32 would lose it)")
        if minimum is not None and (value != int(value) or not minimum <= value <= MAX_DIVISIONS):
            raise SceneError(f"{where}.{name}", f"must be an integer in [{minimum}, {MAX_DIVISIONS}]")
        params.append((name, value))
    f.finish(["primitive", *PRIMITIVE_PARAMS[kind]])
    mesh = PrimitiveMesh(kind, tuple(sorted(params)))  # type: ignore[arg-type]  # kind: a PRIMITIVE_PARAMS key
    try:
        check_budget(mesh)
    except MeshError as exc:
        raise SceneError(where, str(exc)) from None
    return mesh


def _gltf_mesh(f: _Fields, base_dir: Path) -> GltfPrimitive:
    """``{"gltf": FILE, "mesh": M, "primitive": P, "matrix": [16 numbers, column-major]}``: one
    primitive of a glTF file's mesh, placed by the matrix (default: the identity)."""
    path = _resolve(base_dir, f.take("gltf", _name), f.path("gltf"))
    mesh, primitive = f.take("mesh", _index), f.take("primitive", _index, 0)
    matrix = f.take("matrix", lambda v, w: _numbers(v, w, (16,)), IDENTITY_MATRIX)
    f.finish(["gltf", "mesh", "primitive", "matrix"])
    if matrix[3::4] != (0.0, 0.0, 0.0, 1.0):
        raise SceneError(f.path("matrix"), "must be affine: its last row (entries 3, 7, 11, 15) must be 0, 0, 0, 1")
    return _built(GltfPrimitive(path, mesh, primitive, matrix), f.where)


def _index(value: Any, where: str) -> int:
    if type(value) is not int or value < 0:
        raise SceneError(where, f"must be an integer >= 0, not {_brief(value)}")
    return value


M = TypeVar("M", FileMesh, GltfPrimitive)


def _built(mesh: M, where: str) -> M:
    """A mesh file, read now (build_mesh keeps it), so that what is wrong in it is reported with its field."""
    try:
        build_mesh(mesh)
    except MeshError as exc:
        raise SceneError(where, str(exc)) from None
    return mesh


def _resolve(base_dir: Path, name: str, where: str) -> Path:
    """A file name in a scene, relative to the scene's folder."""
    try:
        return (base_dir / name).resolve()
    except (OSError, ValueError, RuntimeError) as exc:  # a NUL in the name; a symlink loop
        raise SceneError(where, f"not a usable file name ({exc})") from None


def _scale(value: Any, where: str) -> Vec3:
    s = (_number(value, where),) * 3 if not isinstance(value, list) else _vec3(value, where)
    if not all(s):
        raise SceneError(where, "scale must be non-zero on every axis (a zero scale leaves normals undefined)")
    if min(abs(v) for v in s) < MIN_MAGNITUDE:
        raise SceneError(where, f"scale must be at least {MIN_MAGNITUDE:g} in magnitude on every axis")
    return s


def _transform(data: Any, where: str) -> Transform:
    return _record(data, where, Transform, {"translate": _vec3, "rotate_deg": _vec3, "scale": _scale})


def _exponent(profile: Profile) -> Callable[[Any, str], float]:
    """The parser of a shininess or spot exponent in ``profile``'s range."""

    def parse(value: Any, where: str) -> float:
        n = _number(value, where)
        if not 0.0 <= n <= profile.max_exponent:
            raise SceneError(where, f"must be in [0, {profile.max_exponent:g}]")
        return n

    return parse


def _material(data: Any, where: str, profile: Profile, base_dir: Path) -> tuple[Material, MaterialSources]:
    """A material and where each of its terms comes from. A term is a constant (a colour, or a number
    for shininess), or ``{"source": "vertex" | "texture", "factor": ..., "map": ...}``."""
    f = _Fields(data, where)
    defaults, values, sources = Material(), {}, {}
    for term in MATERIAL_TERMS:
        constant = _constant(term, profile)
        value = f.data.get(term)
        if isinstance(value, dict):
            values[term], sources[term] = f.take(term, partial(_sourced_term, term=term, constant=constant,
                                                               base_dir=base_dir))
        else:
            values[term] = f.take(term, constant, getattr(defaults, term))
            sources[term] = "object"
    f.finish(list(MATERIAL_TERMS))
    return Material(**values), MaterialSources(**sources)


def _constant(term: str, profile: Profile) -> Callable[[Any, str], Any]:
    """The parser of a term's constant: shininess a number in the profile's range, diffuse a
    colour in [0, 1] (its alpha is the result's), the others colours >= 0."""
    return _exponent(profile) if term == "shininess" else _unit_color if term == "diffuse" else _color


def _default_factor(term: str) -> Any:
    """A sourced term's factor when none is given: the source alone, or for shininess a gloss of 1."""
    return DEFAULT_GLOSS_SHININESS if term == "shininess" else WHITE


def _sourced_term(data: Any, where: str, term: str, constant: Callable[[Any, str], Any],
                  base_dir: Path) -> tuple[Any, Source]:
    f = _Fields(data, where)
    kind = f.take("source", _choice(("vertex", "texture")))
    factor = f.take("factor", constant, _default_factor(term))
    if kind == "vertex":
        f.finish(["source", "factor"])
        return factor, "vertex"
    texture = _texture_fields(f, base_dir)
    f.finish(["source", "factor", *_TEXTURE_FIELDS])
    return factor, texture


def _back_material(data: Any, where: str, profile: Profile, sources: MaterialSources) -> Material:
    """The back faces' constants. Sources are the front material's (one per term and object), so a
    term that has one defaults to the same factor as a front term without one."""
    f = _Fields(data, where)
    for term in MATERIAL_TERMS:
        if isinstance(f.data.get(term), dict):
            raise SceneError(f.path(term), f"must be a {'number' if term == 'shininess' else 'colour'}: a term's "
                             "source (vertex or texture) is set in 'material' and shared by both sides")
    defaults = Material(**{term: _default_factor(term) for term in MATERIAL_TERMS if sources.of(term) != "object"})
    values = {term: f.take(term, _constant(term, profile), getattr(defaults, term)) for term in MATERIAL_TERMS}
    f.finish(list(MATERIAL_TERMS))
    return Material(**values)


_TEXTURE_FIELDS = ("map", "filter", "wrap", "border_color")


def _texture_fields(f: _Fields, base_dir: Path) -> TextureMap:
    """The map's file (read now, so that a bad image is reported with its field), filter and wrap."""
    name = f.take("map", _name)
    where = f.path("map")
    path = _resolve(base_dir, name, where)
    try:
        load_texture(path)
    except TextureError as exc:
        raise SceneError(where, str(exc)) from None
    filter_: Filter = f.take("filter", _choice(("bilinear", "nearest")), "bilinear")
    wrap = f.take("wrap", _wrap, ("repeat", "repeat"))
    border = f.take("border_color", _unit_color, None)
    if border is not None and "border" not in wrap:
        raise SceneError(f.path("border_color"), "is only used with the wrap mode 'border'")
    return TextureMap(path, filter_, wrap, border or TextureMap(path).border_color)


def _wrap(value: Any, where: str) -> tuple[Wrap, Wrap]:
    """One wrap mode for both axes, or [along u, along v]."""
    modes: Callable[[Any, str], Wrap] = _choice(("repeat", "clamp", "mirror", "border"))
    if isinstance(value, list):
        if len(value) != 2:
            raise SceneError(where, "must be a wrap mode or an array of 2 (along u, along v)")
        return modes(value[0], f"{where}[0]"), modes(value[1], f"{where}[1]")
    mode = modes(value, where)
    return mode, mode


def _texture_map(data: Any, where: str, base_dir: Path) -> TextureMap:
    f = _Fields(data, where)
    texture = _texture_fields(f, base_dir)
    f.finish(list(_TEXTURE_FIELDS))
    return texture
