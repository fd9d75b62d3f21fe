"""The stability suite: the equation, the oracle and the GPU at the extremes of their inputs.

Scenes and points drawn by hypothesis reach magnitudes from 1e-6 to 1e7, shininess from 0 (and
subnormal) to 10000, attenuation coefficients from 1e-6 to 1e6, grazing views, lights on, in and
behind surfaces, coincident lights, degenerate and near-degenerate triangles, opposed vertex
normals and window coordinates up to 8192. Every test asserts that nothing is NaN or Inf, on the
GPU or in the oracle, and measures the oracle against an independent evaluation in mpmath (34
digits) of the same inputs: the equation at points, and whole pixels (the transforms, the
perspective-correct barycentrics and the lighting).

The default profile (CI) draws 20 examples per test. ``--hypothesis-profile=thorough`` draws 400:
``test_the_equation_agrees_with_exact_arithmetic`` then shades 400 x 512 = 204,800 points with the
oracle's equation, and ``test_renders_at_the_extremes_pass_and_agree_with_exact_arithmetic``
makes 400 x 2 shadings x 2 targets = 1,600 GPU renders.

``python -m tests.test_stability`` prints the table of docs/stability.md: the largest errors
along each stress axis, the others at a calm base scene.
"""

from __future__ import annotations

import hashlib
import math
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import mpmath as mp
import numpy as np
import trimesh
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pygl_lighting.float32 import gpu_float, spot_cos_cutoff
from pygl_lighting.geometry import build_mesh
from pygl_lighting.lighting import Lighting, SpaceLight, SurfaceMaterial, Switches
from pygl_lighting.lighting import shade as lighting_equation
from pygl_lighting.model import Camera, FileMesh, Light, Material, PrimitiveMesh, Scene, SceneObject, Transform
from pygl_lighting.oracle import float32_reach
from pygl_lighting.verify import check_scene

from . import assets

SETTINGS = settings(deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
POINTS = 512  # points per example that the oracle's equation shades
EXACT_POINTS = 16  # of which mpmath evaluates these
EXACT_PIXELS = 12  # pixels per render that mpmath evaluates
DIGITS = 34
MAX_ABS = 2e-5  # the default tolerance, verdict.Tolerance().max_abs


# ---- The equation and the pipeline in mpmath, written from the equation, not from the oracle ----

def _mp(values) -> list:
    return [mp.mpf(float(v)) for v in values]


def _dot(a: list, b: list):
    return mp.fsum(x * y for x, y in zip(a, b))


def _unit(v: list) -> list:
    """v / |v|, and 0 for the zero vector (the product's defined answer)."""
    length = mp.sqrt(_dot(v, v))
    return [x / length for x in v] if length > 0 else [mp.mpf(0)] * 3


def _power(base, exponent):
    return mp.mpf(1) if exponent == 0 else base ** exponent


@dataclass(frozen=True)
class ExactLight:
    """A light as the shader receives it: its numbers, and the float32 ones for the cone and exponent."""

    light: Light
    vector: list
    axis: list
    cos_cutoff: mp.mpf
    exponent: mp.mpf


def exact_light(light: Light) -> ExactLight:
    return ExactLight(light, _mp(light.vector), _unit(_mp(light.spot_direction)),
                      mp.mpf(spot_cos_cutoff(light.spot_cutoff_deg)), mp.mpf(gpu_float(light.spot_exponent)))


def exact_shade(P: list, n: list, V: list, lights: list[ExactLight], material: Material, global_ambient, form: str,
                model: str, switches: list[tuple[bool, bool]] | None = None) -> tuple[list, list[tuple]]:
    """The RGBA colour at P with normal n and view vector V, clamped to [0, 1], and per light
    (N.L, -L.D - cos(cutoff) or None, distance or None): the equation of pygl_lighting.lighting."""
    N = _unit(n)
    ka, kd, ks = _mp(material.ambient[:3]), _mp(material.diffuse[:3]), _mp(material.specular[:3])
    shininess = mp.mpf(gpu_float(material.shininess))
    color = [e + g * a for e, g, a in zip(_mp(material.emission[:3]), _mp(global_ambient[:3]), ka)]
    edges = []
    for i, exact in enumerate(lights):
        light = exact.light
        if light.type == "directional":
            L, att, d = _unit(exact.vector), mp.mpf(1), None
        else:
            to_light = [a - b for a, b in zip(exact.vector, P)]
            d = mp.sqrt(_dot(to_light, to_light))
            L = [x / d for x in to_light] if d > 0 else [mp.mpf(0)] * 3
            c0, c1, c2 = _mp(light.attenuation)
            denominator = c0 + c1 * d + c2 * d * d
            if form == "clamped":
                att = 1 / max(denominator, mp.mpf(1))
            else:
                att = 1 / denominator if denominator > 0 else mp.mpf(0)
        n_dot_l = _dot(N, L)
        margin = None
        if light.is_spot:
            cosine = -_dot(L, exact.axis)
            margin = cosine - exact.cos_cutoff
            inside = margin >= 0 if switches is None else switches[i][1]
            att = att * (_power(max(cosine, mp.mpf(0)), exact.exponent) if inside else 0)
        gate = n_dot_l > 0 if switches is None else switches[i][0]
        if model == "phong":
            R = [2 * _dot(L, N) * x - y for x, y in zip(N, L)]
            cosine = max(_dot(R, V), mp.mpf(0))
        else:
            cosine = max(_dot(N, _unit([a + b for a, b in zip(L, V)])), mp.mpf(0))
        s = _power(cosine, shininess) if gate else mp.mpf(0)
        for c in range(3):
            color[c] += att * (_mp(light.ambient)[c] * ka[c] + _mp(light.diffuse)[c] * kd[c] * max(n_dot_l, 0)) \
                + att * _mp(light.specular)[c] * ks[c] * s
        edges.append((n_dot_l, margin, d))
    rgba = [min(max(c, mp.mpf(0)), mp.mpf(1)) for c in color] + [min(max(mp.mpf(material.diffuse[3]), 0), 1)]
    return rgba, edges


def _rotation(axis: int, degrees: float) -> mp.matrix:
    # Exact at quarter turns, as the scene's numbers mean them.
    quarter, rest = divmod(degrees, 90.0)
    c, s = ([(1, 0), (0, 1), (-1, 0), (0, -1)][int(quarter) % 4] if rest == 0.0
            else (mp.cos(mp.radians(degrees)), mp.sin(mp.radians(degrees))))
    m = mp.eye(4)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def exact_model(t: Transform) -> mp.matrix:
    """T * Rz * Ry * Rx * S."""
    m = mp.diag(_mp([*t.scale, 1.0]))
    for axis, degrees in enumerate(t.rotate_deg):
        m = _rotation(axis, degrees) * m
    translation = mp.eye(4)
    for i in range(3):
        translation[i, 3] = mp.mpf(t.translate[i])
    return translation * m


def exact_view(camera: Camera) -> mp.matrix:
    eye, target, up = _mp(camera.eye), _mp(camera.target), _mp(camera.up)
    f = _unit([a - b for a, b in zip(target, eye)])
    side = _unit([f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2], f[0] * up[1] - f[1] * up[0]])
    true_up = [side[1] * f[2] - side[2] * f[1], side[2] * f[0] - side[0] * f[2], side[0] * f[1] - side[1] * f[0]]
    m = mp.eye(4)
    for j in range(3):
        m[0, j], m[1, j], m[2, j] = side[j], true_up[j], -f[j]
    for i in range(3):
        m[i, 3] = -mp.fsum(m[i, j] * eye[j] for j in range(3))
    return m


def _apply(m: mp.matrix, p: list, w: int = 1) -> list:
    return [mp.fsum(m[i, j] * p[j] for j in range(3)) + w * m[i, 3] for i in range(m.rows)]


def exact_pixel(scene: Scene, index: int, triangle: int, row: int, col: int, size: tuple[int, int]) -> list:
    """The RGBA colour of the pixel (row, col) that ``triangle`` of object ``index`` covers: the
    pipeline in mpmath, from the scene's numbers and the mesh's vertices."""
    width, height = size
    obj = scene.objects[index]
    mesh = build_mesh(obj.mesh)
    corners = mesh.indices[triangle]
    model = exact_model(obj.transform)
    view = exact_view(scene.camera)
    normal_matrix = (mp.matrix([[model[i, j] for j in range(3)] for i in range(3)]) ** -1).T
    world = [_apply(model, _mp(mesh.positions[c]))[:3] for c in corners]
    normals = [[mp.fsum(normal_matrix[i, j] * v for j, v in enumerate(_mp(mesh.normals[c]))) for i in range(3)]
               for c in corners]
    eye_space = [_apply(view, p)[:3] for p in world]
    focal = 1 / mp.tan(mp.radians(scene.camera.fov_y_deg) / 2)
    clip = [(focal * height / width * p[0], focal * p[1], -p[2]) for p in eye_space]  # x, y, w
    x = (mp.mpf(col) + mp.mpf(0.5)) * 2 / width - 1
    y = 1 - (mp.mpf(row) + mp.mpf(0.5)) * 2 / height
    system = mp.matrix([[c[0] - x * c[2] for c in clip], [c[1] - y * c[2] for c in clip], [1, 1, 1]])
    weights = mp.lu_solve(system, mp.matrix([0, 0, 1]))
    lights = [exact_light(l) for l in scene.lights]
    material = obj.material
    model_name = obj.specular_model or scene.specular_model
    eye = _mp(scene.camera.eye)
    backward = _unit([a - b for a, b in zip(eye, _mp(scene.camera.target))])

    def lit(P: list, n: list) -> list:
        V = _unit([a - b for a, b in zip(eye, P)]) if scene.local_viewer else backward
        return exact_shade(P, n, V, lights, material, scene.global_ambient, scene.attenuation, model_name)[0]

    def blend(values: list[list]) -> list:
        return [mp.fsum(weights[i] * values[i][c] for i in range(3)) for c in range(len(values[0]))]

    if scene.shading == "vertex":
        rgba = blend([lit(p, n) for p, n in zip(world, normals)])
    else:
        rgba = lit(blend(world), blend(normals))
    return [min(c, mp.mpf(1)) for c in rgba[:3]] + [rgba[3]]


# ---- Inputs at the extremes -----------------------------------------------------------------

def _log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(low), math.log10(high)).map(lambda e: 10.0 ** e)


unit = st.floats(0.0, 1.0)
# A coordinate of a direction or of a unit-scale position: 0, or at least 1e-3 in magnitude (the
# host normalises directions in float64, which a squared norm below 1e-308 underflows).
coordinate = st.one_of(st.just(0.0), st.floats(1e-3, 3.0), st.floats(-3.0, -1e-3))
colors = st.tuples(unit, unit, unit, st.just(1.0))
# Shininess 0, subnormal in float32 (the GPU flushes it to 0), tiny, anything up to 10000, 10000.
shininess = st.one_of(st.just(0.0), st.just(1e-40), _log_uniform(1e-6, 1.0), st.floats(0.0, 10000.0), st.just(1e4))
coefficient = st.one_of(st.just(0.0), _log_uniform(1e-6, 1e6))
attenuations = st.tuples(coefficient, coefficient, coefficient).filter(lambda c: sum(c) > 0.0)
materials = st.builds(Material, emission=colors.map(lambda c: tuple(0.2 * x for x in c[:3]) + (1.0,)), ambient=colors,
                      diffuse=colors, specular=colors, shininess=shininess)


def _spot(draw, light: Light) -> Light:
    if draw(st.booleans()):
        return light
    cutoff = draw(st.one_of(st.just(90.0), st.floats(0.5, 90.0)))
    return replace(light, spot_direction=draw(st.tuples(coordinate, coordinate, coordinate).filter(any)),
                   spot_cutoff_deg=cutoff, spot_exponent=draw(st.one_of(st.just(0.0), st.floats(0.0, 128.0))))


@dataclass(frozen=True)
class EquationCase:
    """Points, normals and a view to shade, with the lights and the material."""

    P: np.ndarray  # (3, k)
    normals: np.ndarray  # (3, k)
    eye: np.ndarray
    view_direction: np.ndarray | None
    lights: tuple[Light, ...]
    material: Material
    form: str
    model: str


@st.composite
def equation_cases(draw) -> EquationCase:
    """Points at one magnitude; lights at a point, in the tangent plane of one, behind one, at
    random, coincident; normals random, axis-aligned (N.L exactly 0 for lights along another axis),
    opposed pairs and short; views grazing or not."""
    scale = draw(_log_uniform(1e-6, 1e7))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    P = rng.normal(size=(3, POINTS)) * scale
    normals = rng.normal(size=(3, POINTS))
    normals[:, ::4] = np.eye(3)[:, rng.integers(0, 3, POINTS)[::4]]  # axis-aligned
    normals[:, 1::8] *= draw(_log_uniform(1e-12, 1.0))  # short: a normal interpolated between opposed ones
    lights = []
    for _ in range(draw(st.integers(1, 4))):
        j = int(rng.integers(POINTS))
        placement = draw(st.sampled_from(["random", "at a point", "tangent", "behind", "coincident", "along an axis"]))
        if placement == "coincident" and lights:
            lights.append(replace(lights[-1], diffuse=draw(colors)))
            continue
        normal = normals[:, j] / np.linalg.norm(normals[:, j])
        tangent = np.cross(normal, rng.normal(size=3))
        offset = {"random": rng.normal(size=3) * scale, "at a point": np.zeros(3), "behind": -normal * scale,
                  "tangent": tangent * scale, "coincident": rng.normal(size=3) * scale,
                  "along an axis": np.eye(3)[rng.integers(3)] * scale}[placement]
        kind = draw(st.sampled_from(["positional", "directional"])) if placement != "at a point" else "positional"
        vector = tuple(offset if kind == "directional" and placement != "random" else P[:, j] + offset)
        if kind == "directional" and not any(vector):
            vector = (0.0, 1.0, 0.0)
        light = Light(kind, tuple(float(v) for v in vector), ambient=draw(colors), diffuse=draw(colors),
                      specular=draw(colors), attenuation=draw(attenuations))
        lights.append(_spot(draw, light) if kind == "positional" else light)
    grazing = draw(st.booleans())
    eye = P[:, 0] + normals[:, 0] * 0.0 + np.cross(normals[:, 0], rng.normal(size=3)) * scale if grazing \
        else rng.normal(size=3) * 3 * scale
    view_direction = None if draw(st.booleans()) else rng.normal(size=3)
    return EquationCase(P, normals, eye, view_direction, tuple(lights), draw(materials),
                        draw(st.sampled_from(["clamped", "unclamped"])), draw(st.sampled_from(["phong", "blinn-phong"])))


@SETTINGS
@given(case=equation_cases())
def test_the_equation_agrees_with_exact_arithmetic(case):
    """The oracle's float64 equation, given the switches as exact arithmetic decides them, is
    within 1e-9 of mpmath's (times the conditioning where a light is near the point) on sampled
    points, and finite on all of them."""
    lighting = Lighting([SpaceLight(l, np.asarray(l.vector, np.float64), np.asarray(l.spot_direction, np.float64))
                         for l in case.lights], (0.1, 0.1, 0.1, 1.0), case.model, case.form, case.eye,
                        case.view_direction)
    material = SurfaceMaterial.constant(case.material)
    with np.errstate(divide="raise", over="raise", invalid="raise"):  # underflow is harmless
        colour = lighting_equation(case.P, case.normals, material, lighting)
    assert np.isfinite(colour).all()
    exact_lights = [exact_light(l) for l in case.lights]
    with mp.workdps(DIGITS):
        rows = []
        for j in np.linspace(0, POINTS - 1, EXACT_POINTS).astype(int):
            P, n = _mp(case.P[:, j]), _mp(case.normals[:, j])
            V = _unit(_mp(case.view_direction)) if case.view_direction is not None else \
                _unit([a - b for a, b in zip(_mp(case.eye), P)])
            rgba, edges = exact_shade(P, n, V, exact_lights, case.material, (0.1, 0.1, 0.1, 1.0), case.form,
                                      case.model)
            switches = [(bool(e[0] > 0), True if e[1] is None else bool(e[1] >= 0)) for e in edges]
            rows.append((j, [float(c) for c in rgba], switches, edges))
    for j, rgba, switches, edges in rows:
        given = Switches(np.array([[s[0]] for s in switches]), np.array([[s[1]] for s in switches]))
        ours = lighting_equation(case.P[:, [j]], case.normals[:, [j]], material, lighting, switches=given)[:, 0]
        # Where a light is nearer the point than its coordinates are large, float64 places it
        # only to a relative 1e-16 of them: the tolerance grows with that ratio.
        size = np.abs(case.P[:, j]).max() + max([np.abs(l.vector).max() for l in case.lights])
        near = min([float(e[2]) for e in edges if e[2] is not None and e[2] > 0] or [math.inf])
        tolerance = 1e-9 * (1.0 + size / near)
        assert np.abs(ours - rgba).max() <= tolerance, (j, ours, rgba, edges)


# ---- Scenes at the extremes, rendered -------------------------------------------------------

MESHES = Path(tempfile.mkdtemp(prefix="pgl_stability_"))


def _mesh_file(kind: str, positions: np.ndarray, faces: np.ndarray, normals: np.ndarray) -> FileMesh:
    """A PLY file of the mesh, named by its content (so that the mesh caches never mix two)."""
    data = np.concatenate([positions.ravel(), normals.ravel(), faces.ravel().astype(np.float64)])
    path = MESHES / f"{kind}_{hashlib.sha1(data.tobytes()).hexdigest()[:16]}.ply"
    if not path.exists():
        trimesh.Trimesh(positions, faces, vertex_normals=normals, process=False).export(path)
    return FileMesh(path)


def sliver_mesh(seed: int, exact: bool) -> FileMesh:
    """A square facing +Z with 24 triangles of collinear vertices in front of it: on float64
    lines (zero area) when ``exact``, else a rounding off them (near zero area)."""
    positions, faces, normals = assets.sliver_triangles(np.random.default_rng(seed), 24, exact)
    return _mesh_file("slivers", np.array(positions), np.array(faces), np.array(normals))


def opposed_mesh(seed: int) -> FileMesh:
    """A 6 x 6 grid facing +Z whose vertex normals point out of or into it at random."""
    n = 6
    grid = np.linspace(-1.0, 1.0, n + 1)
    x, y = np.meshgrid(grid, grid)
    positions = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], 1)
    signs = np.where(np.random.default_rng(seed).random(len(positions)) < 0.5, -1.0, 1.0)
    a = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    faces = np.concatenate([np.stack([a, a + 1, a + n + 2], 1), np.stack([a, a + n + 2, a + n + 1], 1)])
    return _mesh_file("opposed", positions, faces, np.array([0.3, 0.2, 1.0]) * signs[:, None])


SPHERE = PrimitiveMesh("sphere", (("rings", 10.0), ("segments", 20.0)))
FLOOR = PrimitiveMesh("plane", (("divisions", 4.0), ("size", 4.0)))


@dataclass(frozen=True)
class StressScene:
    """A scene to render at ``size``: a floor, a sphere on it, perhaps a mesh of slivers or of
    opposed normals, all times ``scale``."""

    scene: Scene
    size: tuple[int, int]


def stress_scene(scale: float = 1.0, elevation_deg: float = 30.0, lights: tuple[Light, ...] = (),
                 material: Material = Material(specular=(0.8, 0.8, 0.8, 1.0), shininess=40.0),
                 extra: FileMesh | None = None, size: tuple[int, int] = (160, 100), **changes) -> StressScene:
    """The floor (y = 0, 4 x 4) and a unit sphere resting on it, seen from ``elevation_deg``
    above the floor at a distance of 6, everything times ``scale``; ``extra`` stands at the back."""
    camera = Camera(eye=stress_eye(scale, elevation_deg), target=(0.0, 0.5 * scale, 0.0), fov_y_deg=40.0,
                    near=0.5 * scale, far=20.0 * scale)
    objects = [SceneObject("floor", FLOOR, Transform(scale=(scale,) * 3), material),
               SceneObject("sphere", SPHERE, Transform((0.0, scale, 0.0), scale=(scale,) * 3), material)]
    if extra is not None:
        objects.append(SceneObject("mesh", extra, Transform((0.0, 1.2 * scale, -1.5 * scale), scale=(scale,) * 3),
                                   material))
    return StressScene(Scene(camera=camera, lights=lights, objects=tuple(objects), global_ambient=(0.1, 0.1, 0.1, 1.0),
                             **changes), size)


def stress_eye(scale: float, elevation_deg: float) -> tuple[float, float, float]:
    """Where the stress scene's camera is: 6 x ``scale`` from the origin, ``elevation_deg`` above the floor."""
    elevation = math.radians(elevation_deg)
    return (0.0, 6.0 * scale * math.sin(elevation), 6.0 * scale * math.cos(elevation))


def sphere_vertex(scale: float, index: int) -> tuple[float, float, float]:
    """A vertex of the stress scene's sphere, in world space (exactly as the oracle places it)."""
    p = build_mesh(SPHERE).positions[index % len(build_mesh(SPHERE).positions)]
    return (float(p[0] * scale), float(p[1] * scale + scale), float(p[2] * scale))


@st.composite
def stress_scenes(draw) -> StressScene:
    scale = draw(_log_uniform(1e-6, 1e7))
    elevation = draw(st.one_of(st.floats(5.0, 80.0), _log_uniform(1e-3, 5.0)))
    lights: list[Light] = []
    for _ in range(draw(st.integers(1, 4))):
        placement = draw(st.sampled_from(["random", "in the floor", "at a sphere vertex", "on the sphere", "behind",
                                          "at the eye", "coincident", "directional", "directional in the floor"]))
        if placement == "coincident" and lights:
            lights.append(replace(lights[-1], specular=draw(colors)))
            continue
        x, y, z = draw(st.tuples(coordinate, coordinate, coordinate))
        if placement.startswith("directional"):
            vector = (x, 0.0 if placement.endswith("floor") else abs(y) + 0.1, z)
            light = Light("directional", vector if any(vector) else (1.0, 0.0, 0.0))
        else:
            on_sphere = np.array([x, y, z]) / (math.hypot(x, y, z) or 1.0) + [0.0, 1.0, 0.0]
            position = {"random": (x * scale, y * scale, z * scale), "coincident": (x * scale, y * scale, z * scale),
                        "in the floor": (x * scale, 0.0, z * scale),
                        "behind": (x * scale, -(abs(y) + 0.1) * scale, z * scale),
                        "at a sphere vertex": sphere_vertex(scale, draw(st.integers(0, 10**6))),
                        "on the sphere": tuple(float(c) * scale for c in on_sphere),
                        "at the eye": stress_eye(scale, elevation)}[placement]
            light = _spot(draw, Light("positional", position, attenuation=draw(attenuations)))
        lights.append(replace(light, ambient=tuple(0.2 * c for c in draw(colors)[:3]) + (1.0,), diffuse=draw(colors),
                              specular=draw(colors)))
    extra = draw(st.sampled_from([None, "slivers", "exact slivers", "opposed"]))
    seed = draw(st.integers(0, 1000))
    mesh = None if extra is None else opposed_mesh(seed) if extra == "opposed" else sliver_mesh(seed, extra == "exact slivers")
    size = draw(st.sampled_from([(48, 32), (64, 48), (96, 40), (8192, 6)]))
    return stress_scene(scale, elevation, tuple(lights), draw(materials), mesh, size,
                        specular_model=draw(st.sampled_from(["phong", "blinn-phong"])),
                        attenuation=draw(st.sampled_from(["clamped", "unclamped"])), local_viewer=draw(st.booleans()))


@dataclass(frozen=True)
class Measured:
    """One check of a stress scene: the report's figures and the oracle's error against mpmath."""

    covered: int
    max_error: float  # GPU against the oracle's side, over the compared pixels
    beyond: int  # pixels beyond tolerance + allowance (float render)
    ambiguous: int
    undetermined: int
    exact_error: float  # the oracle's colour nearest mpmath's against it, on sampled compared pixels
    exact_rejected: int  # sampled pixels where a GPU giving mpmath's colour would fail the check
    passed: bool


def measure(renderer, stress: StressScene, shading: str, seed: int = 0) -> Measured:
    """Check ``stress`` with ``shading``; assert that nothing is NaN or Inf; evaluate sampled
    compared pixels in mpmath and measure the exact colour against the colours the oracle counts
    legitimate for the pixel (its reference, or near a switch a side of it): ``exact_error`` is
    the distance, ``exact_rejected`` counts the pixels where it exceeds 1e-6 plus the allowance (a
    GPU that computed exactly would fail there). Where float64 itself decides nothing, as with a
    light at a vertex, which its rounding puts exactly on it and exact arithmetic a hair off, the
    distance may be large, and so is the allowance."""
    scene = replace(stress.scene, shading=shading)
    check = check_scene(renderer, scene, stress.size)
    report, frame = check.report, check.frame
    assert np.isfinite(frame.color).all() and np.isfinite(check.reference).all(), report.format()
    covered = frame.ids[..., 0] > 0
    picked = np.random.default_rng(seed).permutation(np.flatnonzero(covered))[:EXACT_PIXELS]
    mask = np.zeros(covered.size, bool)
    mask[picked] = True
    mask = mask.reshape(covered.shape)
    exact = check.reference.copy()
    with mp.workdps(DIGITS):
        for pixel in picked:
            row, col = divmod(int(pixel), stress.size[0])
            index, triangle = frame.ids[row, col]
            exact[row, col] = [float(c) for c in exact_pixel(scene, int(index) - 1, int(triangle), row, col, stress.size)]
    reach = float32_reach(scene, frame.ids, mask, check.reference, (exact,))
    assert np.isfinite(reach.allowance).all()
    compared = mask & ~reach.undetermined
    error = np.abs(reach.expected[0] - exact).max(axis=-1)
    rejected = compared & (error > 1e-6 + reach.allowance)
    return Measured(report.covered_pixels, report.max_abs_error, report.pixels_beyond_allowance,
                    report.ambiguous_pixels, report.undetermined_pixels, float(error[compared].max(initial=0.0)),
                    int(rejected.sum()), report.passed)


@SETTINGS
@given(stress=stress_scenes(), seed=st.integers(0, 1000))
def test_renders_at_the_extremes_pass_and_agree_with_exact_arithmetic(renderer, stress, seed):
    """Both shadings: no NaN or Inf in the render or the oracle; the check passes (a correct GPU
    is within float32's reach everywhere, or the pixel is reported undetermined); and on sampled
    pixels a GPU that gave the colour mpmath computes would pass too: it is, to 1e-6 plus the
    allowance, the oracle's reference or, near a switch, one of its sides."""
    for shading in ("fragment", "vertex"):
        measured = measure(renderer, stress, shading, seed)
        assert measured.passed or measured.covered == 0, (shading, stress, measured)
        assert measured.exact_rejected == 0, (shading, stress, measured)


# ---- The stability table: one stress axis at a time, from a calm base scene -------------------

BASE_LIGHTS = (Light("positional", (2.0, 3.0, 2.0), attenuation=(1.0, 0.05, 0.01)),
               Light("directional", (-0.5, 1.0, 0.3), diffuse=(0.4, 0.4, 0.5, 1.0), specular=(0.3, 0.3, 0.3, 1.0)))
LAMP = BASE_LIGHTS[0]


def _scaled(lights: tuple[Light, ...], scale: float) -> tuple[Light, ...]:
    return tuple(replace(l, vector=tuple(v * scale for v in l.vector)) if l.type == "positional" else l for l in lights)


def _placed(position) -> tuple[Light, ...]:
    return (replace(LAMP, vector=position), BASE_LIGHTS[1])


AXES: dict[str, list[tuple[str, StressScene]]] = {
    "magnitude (every length times)": [(f"{s:g}", stress_scene(s, lights=_scaled(BASE_LIGHTS, s)))
                                       for s in (1e-6, 1e-3, 1.0, 1e3, 1e7)],
    "shininess": [(f"{n:g}", stress_scene(lights=BASE_LIGHTS, material=Material(specular=(0.8, 0.8, 0.8, 1.0), shininess=n)))
                  for n in (0.0, 1e-40, 1.0, 100.0, 1e4)],
    "attenuation c0 = c1 = c2, unclamped": [
        (f"{c:g}", stress_scene(lights=(replace(LAMP, attenuation=(c, c, c)), BASE_LIGHTS[1]), attenuation="unclamped"))
        for c in (1e-6, 1e-3, 1.0, 1e3, 1e6)],
    "view elevation above the floor (degrees)": [(f"{e:g}", stress_scene(elevation_deg=e, lights=BASE_LIGHTS))
                                                 for e in (45.0, 5.0, 0.5, 0.05, 0.005)],
    "light placement (unclamped, c = (0, 1, 0))": [
        (name, stress_scene(lights=tuple(replace(l, attenuation=(0.0, 1.0, 0.0)) if l.type == "positional" else l
                                         for l in _placed(position)), attenuation="unclamped"))
        for name, position in (("in the floor", (1.0, 0.0, 0.5)), ("at a sphere vertex", sphere_vertex(1.0, 64)),
                               ("on the sphere", (0.6, 1.8, 0.0)), ("behind the floor", (0.5, -1.0, 0.5)),
                               ("at the eye", stress_eye(1.0, 30.0)))],
    "coincident lights": [(f"{n}", stress_scene(lights=(LAMP,) * n)) for n in (1, 2, 4, 8)],
    "triangles": [("primitives", stress_scene(lights=BASE_LIGHTS)),
                  ("near zero area", stress_scene(lights=BASE_LIGHTS, extra=sliver_mesh(7, exact=False))),
                  ("zero area", stress_scene(lights=BASE_LIGHTS, extra=sliver_mesh(7, exact=True)))],
    "vertex normals": [("as the primitives have them", stress_scene(lights=BASE_LIGHTS)),
                       ("opposed", stress_scene(lights=BASE_LIGHTS, extra=opposed_mesh(7)))],
    "window width (height 64)": [(f"{w}", stress_scene(lights=BASE_LIGHTS, size=(w, 64))) for w in (256, 1024, 4096, 8192)],
}


def stability_rows(renderer) -> list[tuple[str, str, Measured, Measured]]:
    """Every row of the table: each axis value checked per fragment and per vertex."""
    return [(axis, value, measure(renderer, stress, "fragment"), measure(renderer, stress, "vertex"))
            for axis, values in AXES.items() for value, stress in values]


def test_every_row_of_the_stability_table_passes_and_agrees_with_exact_arithmetic(renderer):
    for axis, value, *shadings in stability_rows(renderer):
        for measured in shadings:
            assert measured.passed and measured.covered > 0, (axis, value, measured)
            assert measured.exact_rejected == 0 and measured.exact_error <= 1e-6, (axis, value, measured)


def stability_table(renderer) -> str:
    """docs/stability.md's table (Markdown), each cell per fragment / per vertex."""
    lines = ["| axis | value | covered pixels | max abs error | beyond allowance | ambiguous | undetermined "
             "| oracle vs mpmath | verdict |", "|---|---|---|---|---|---|---|---|---|"]
    for axis, value, f, v in stability_rows(renderer):
        def pair(field: str, form: str = "{}", f=f, v=v) -> str:
            return " / ".join(form.format(getattr(m, field)) for m in (f, v))
        lines.append(f"| {axis} | {value} | {f.covered} | {pair('max_error', '{:.2e}')} | {pair('beyond')} "
                     f"| {pair('ambiguous')} | {pair('undetermined')} | {pair('exact_error', '{:.1e}')} "
                     f"| {' / '.join('PASS' if m.passed else 'FAIL' for m in (f, v))} |")
    return "\n".join(lines)


if __name__ == "__main__":
    import sys

    from pygl_lighting.gl import Renderer, create_context

    with Renderer(create_context()) as table_renderer:
        sys.stdout.write(stability_table(table_renderer) + "\n")
