"""The oracle: its two steps (``interpolate`` in batches, ``shade`` of each batch), what float32
may make of a pixel (``float32_reach``) against its definition, and the verdicts at the edges of
the maths: lights in the plane of a surface, degenerate triangles, opposed normals, a light at a
vertex, a camera that sees nothing."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
import trimesh

from pygl_lighting import oracle
from pygl_lighting.cli import main
from pygl_lighting.errors import MeshError, SceneError
from pygl_lighting.geometry import build_mesh
from pygl_lighting.model import Camera, FileMesh, Light, Material, PrimitiveMesh, Scene, SceneObject
from pygl_lighting.oracle import (
    barycentric_weights,
    float32_barycentrics,
    float32_reach,
    interpolate,
    reference_image,
    shade,
)
from pygl_lighting.oracle_report import compare_to_oracle
from pygl_lighting.scene_file import load_scene
from pygl_lighting.transforms import view_matrix
from pygl_lighting.verify import check_scene

from . import assets
from .test_gpu_vs_oracle import CASES
from .test_material_sources import CASES as SOURCE_CASES

SIZE = (96, 72)
SCENES = {  # several objects, spotlights with exponents, two-sided lighting, textures and maps
    "default scene": lambda f: load_scene(),
    "spotlights": lambda f: CASES["spotlights"](),
    "inside of a cut-open sphere, two-sided": lambda f: CASES["inside of a cut-open sphere, two-sided"](),
    "plane from below, two-sided": lambda f: CASES["plane from below, two-sided"](),
    "everything at once": lambda f: SOURCE_CASES["everything at once"](f),
    "two-sided, separate specular, modulated": lambda f: SOURCE_CASES["two-sided, separate specular, modulated"](f),
}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return assets.source_case_files(tmp_path_factory.mktemp("sources"))


@pytest.mark.parametrize("shading", ["fragment", "vertex", "hybrid"])
@pytest.mark.parametrize("name", SCENES)
def test_any_batch_of_pixels_shades_as_in_the_whole_image(renderer, files, monkeypatch, name, shading):
    """Small batches of scattered pixels, covered or not, give each pixel its colour in the whole
    image, and its float32 reach: what the check relies on when it looks only at the suspects."""
    scene = replace(SCENES[name](files), shading=shading)
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    ids = frame.ids
    whole = reference_image(scene, ids)
    some = np.random.default_rng(7).permutation(SIZE[0] * SIZE[1])[: SIZE[0] * SIZE[1] // 3]
    mask = np.zeros(SIZE[0] * SIZE[1], bool)
    mask[some] = True
    mask = mask.reshape(SIZE[::-1])
    reach = float32_reach(scene, ids, mask, whole, (frame.color,))
    monkeypatch.setattr(oracle, "_CHUNK", 97)
    seen = []
    for samples in interpolate(scene, ids, some):
        assert 0 < len(samples.pixels) <= 97
        assert (ids.reshape(-1, 2)[samples.pixels, 0] == samples.object + 1).all()
        np.testing.assert_allclose(shade(samples, scene), whole.reshape(-1, 4)[samples.pixels], rtol=0.0, atol=1e-12)
        seen.append(samples.pixels)
    covered = some[ids.reshape(-1, 2)[some, 0] > 0]
    assert covered.size and sorted(np.concatenate(seen)) == sorted(covered)
    batched = float32_reach(scene, ids, mask, whole, (frame.color,))
    np.testing.assert_allclose(batched.allowance, reach.allowance, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(batched.expected[0], reach.expected[0], rtol=0.0, atol=1e-12)
    assert (batched.near_switch == reach.near_switch).all() and (batched.undetermined == reach.undetermined).all()


def _allowance_by_rerunning(scene: Scene, ids: np.ndarray, pixels: np.ndarray) -> np.ndarray:
    """The allowance's sample position, texture and pow terms as float32_reach's docstring defines
    them, the whole pipeline re-run on the masked coverage for each variant."""
    masked = np.where(pixels[..., None], ids, 0)

    def spread(a: dict, b: dict, other: Scene = scene) -> np.ndarray:
        return np.abs(reference_image(scene, masked, **a) - reference_image(other, masked, **b)).max(axis=-1)

    h = oracle._GRADIENT_STEP
    height, width = ids.shape[:2]
    rows, cols = np.mgrid[0:height, 0:width]
    slope_x = spread({"sample_offset": (h, 0.0)}, {"sample_offset": (-h, 0.0)}) / (2.0 * h)
    slope_y = spread({"sample_offset": (0.0, h)}, {"sample_offset": (0.0, -h)}) / (2.0 * h)
    texels = spread({"texel_bias": -oracle.TEXEL_EPSILON}, {"texel_bias": oracle.TEXEL_EPSILON})

    def matte(m: Material | None) -> Material | None:
        return None if m is None else replace(m, specular=(0.0, 0.0, 0.0, 1.0))

    matte_scene = replace(scene, objects=tuple(
        replace(o, material=matte(o.material), back_material=matte(o.back_material)) for o in scene.objects))
    shininess = np.array([0.0] + [max(o.material.shininess, (o.back_material or o.material).shininess)
                                  for o in scene.objects])[masked[..., 0]]
    powered = spread({}, {}, matte_scene) * shininess
    for i, light in enumerate(scene.lights):
        if light.is_spot and light.spot_exponent > 0.0:
            without = replace(scene, lights=scene.lights[:i] + scene.lights[i + 1:])
            powered += spread({}, {}, without) * light.spot_exponent
    allowance = (oracle.SAMPLE_POSITION_EPSILON * (slope_x * (cols + 0.5) + slope_y * (height - rows - 0.5)) + texels
                 + powered * np.log(2.0) * oracle.POW_LOG2_EPSILON)
    return np.where(pixels, allowance, 0.0)


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
@pytest.mark.parametrize("name", SCENES)
def test_the_allowance_from_reshaded_samples_is_its_definition(renderer, files, monkeypatch, name, shading):
    """Away from the switches (where the batches hold them as the pixel has them) and without the
    attribute term (which only batches can compute: it moves what the pipeline interpolates), the
    allowance is its definition re-run through the whole pipeline."""
    scene = replace(SCENES[name](files), shading=shading)
    ids = renderer.render(scene, SIZE, "f4", ids=True).ids
    pixels = np.random.default_rng(3).random(SIZE[::-1]) < 0.5  # covered pixels and background
    with_attributes = float32_reach(scene, ids, pixels).allowance
    monkeypatch.setattr(oracle, "AMPLIFIED_ATTRIBUTE_ERROR", np.inf)  # the attribute term never counts
    reach = float32_reach(scene, ids, pixels)
    calm = pixels & (ids[..., 0] > 0) & ~reach.near_switch
    assert calm.sum() > 100 and (reach.allowance[calm] > 0).any() and (reach.allowance[~pixels] == 0).all()
    assert (with_attributes[calm] >= reach.allowance[calm]).all()  # the attribute term only adds
    definition = _allowance_by_rerunning(scene, ids, pixels)
    np.testing.assert_allclose(reach.allowance[calm], definition[calm], rtol=1e-9, atol=1e-15)


def test_the_oracle_imports_no_opengl_and_no_host_code():
    code = ("import sys, pygl_lighting.oracle; print(sorted(m for m in sys.modules if m.split('.')[:2] in ("
            "['moderngl'], ['pygl_lighting', 'gl'], ['pygl_lighting', 'uniforms'], ['pygl_lighting', 'variant'])))")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[]"


# The verdicts at the edges of the maths.

SHINY = Material(ambient=(0.15, 0.15, 0.15, 1.0), diffuse=(0.8, 0.8, 0.8, 1.0), specular=(1.0, 1.0, 1.0, 1.0),
                 shininess=10.0)
FLOOR = SceneObject("floor", PrimitiveMesh("plane", (("divisions", 4.0), ("size", 4.0))), material=SHINY)
ABOVE = Camera(eye=(0.0, 2.0, 3.0), target=(0.0, 0.0, 0.0), near=0.5, far=20.0)


def _in_the_plane(light: Light, **changes) -> Scene:
    """The floor (y = 0) lit by ``light`` lying in its plane: exactly N.L = 0 everywhere, so only
    the ambient terms remain, 0.2 x 0.15 = 0.03."""
    return Scene(camera=ABOVE, lights=(light,), objects=(FLOOR,), global_ambient=(0.2, 0.2, 0.2, 1.0), **changes)


IN_THE_PLANE = {
    "directional": lambda: _in_the_plane(Light("directional", (1.0, 0.0, 0.0))),
    "positional": lambda: _in_the_plane(Light("positional", (0.5, 0.0, 0.3))),
    "positional, unclamped, c0 = 0": lambda: _in_the_plane(Light("positional", (0.5, 0.0, 0.3),
                                                                 attenuation=(0.0, 1.0, 0.0)), attenuation="unclamped"),
}


@pytest.mark.parametrize("shading", ["fragment", "vertex", "hybrid"])
@pytest.mark.parametrize("name", IN_THE_PLANE)
def test_a_light_in_the_plane_of_a_surface_is_exactly_at_its_gate(renderer, name, shading):
    """The oracle's N.L is exactly 0 (world space keeps the scene's zeros), so its reference is the
    ambient 0.03 on every pixel; float32 may switch the highlight on or off at each pixel (per
    vertex, at each vertex), and the check compares each pixel with the side the GPU took."""
    scene = replace(IN_THE_PLANE[name](), shading=shading)
    check = check_scene(renderer, scene, SIZE)
    covered = check.frame.ids[..., 0] > 0
    assert covered.sum() > 1000
    np.testing.assert_allclose(check.reference[covered][:, :3], 0.2 * 0.15, rtol=1e-12)  # no highlight at all
    assert check.report.passed, check.report.format()


def test_the_sides_of_a_switch_do_not_cover_what_lies_between_them(renderer):
    """A pixel within float32 reach of the specular gate must be near one side or the other: the
    GPU value moved halfway from the side it took towards the other fails."""
    scene = IN_THE_PLANE["positional, unclamped, c0 = 0"]()
    check = check_scene(renderer, scene, SIZE)
    frame = check.frame
    suspects = (frame.ids[..., 0] > 0) & (np.abs(frame.color - check.reference).max(axis=-1) > 1e-3)
    assert suspects.sum() > 20, "the GPU takes the lit side on some pixels"
    bent = frame.color.copy()
    bent[suspects] = (0.5 * (frame.color[suspects] + check.reference[suspects])).astype(np.float32)
    reach = float32_reach(scene, frame.ids, suspects, check.reference, (bent,))
    report = compare_to_oracle(bent, reach.expected[0], frame.ids, scene.background, allowance=reach.allowance,
                               ambiguous=reach.ambiguous, undetermined=reach.undetermined)
    assert report.pixels_beyond_allowance >= 0.9 * suspects.sum(), report.format()


def test_a_wrong_highlight_in_the_plane_still_fails(renderer):
    """The sides are the equation's: a render of the lit side with shininess 11 instead of 10
    is near neither side."""
    scene = IN_THE_PLANE["positional, unclamped, c0 = 0"]()
    wrong = replace(scene, objects=(replace(FLOOR, material=replace(SHINY, shininess=11.0)),))
    frame = renderer.render(wrong, SIZE, "f4", ids=True)
    reference = reference_image(scene, frame.ids)
    suspects = (frame.ids[..., 0] > 0) & (np.abs(frame.color - reference).max(axis=-1) > 2e-5)
    reach = float32_reach(scene, frame.ids, suspects, reference, (frame.color,))
    report = compare_to_oracle(frame.color, reach.expected[0], frame.ids, scene.background, allowance=reach.allowance)
    assert report.pixels_beyond_allowance > 20, report.format()


def _write_mesh(path, positions, faces, normals):
    trimesh.Trimesh(np.asarray(positions, np.float64), np.asarray(faces), vertex_normals=np.asarray(normals),
                    process=False).export(path)
    return FileMesh(path)


def _slivers(path, exact: bool):
    """``assets.sliver_triangles`` (40 of them) as a mesh file."""
    positions, faces, normals = assets.sliver_triangles(np.random.default_rng(1), 40, exact)
    return _write_mesh(path, positions, faces, normals)


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
@pytest.mark.parametrize("exact", [True, False], ids=["zero area", "near zero area"])
def test_degenerate_triangles_in_a_mesh_file_get_the_right_verdict(renderer, tmp_path, shading, exact):
    """The GPU may rasterise a triangle that is degenerate in float64 (its float32 image is not):
    the oracle gives finite values everywhere and leaves out the pixels whose samples float32
    cannot place (counted), instead of failing them or extrapolating to NaN."""
    mesh = _slivers(tmp_path / "slivers.ply", exact)
    scene = Scene(camera=Camera(eye=(0.3, 0.2, 3.0)), lights=(Light("positional", (0.5, 0.5, 2.0)),),
                  objects=(SceneObject("slivers", mesh, material=SHINY),), shading=shading)
    check = check_scene(renderer, scene, SIZE)
    assert np.isfinite(check.reference).all()
    assert check.report.passed and check.report.covered_pixels > 1000, check.report.format()


def test_the_oracle_defines_the_pixels_of_a_zero_area_triangle(tmp_path):
    """Whatever a GPU covers with a zero-area triangle (here: every pixel, as coverage says so),
    the oracle's values are finite and its float32 reach leaves those pixels undetermined."""
    mesh = _write_mesh(tmp_path / "line.ply", [(-1.0, -1.0, 0.0), (1.0, 1.0, 0.0), (0.0, 0.0, 0.0)], [(0, 1, 2)],
                       [(0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.0)])
    try:
        build_mesh(mesh)
    except MeshError:
        pytest.skip("mesh loading drops zero-area triangles: this file holds none left")
    for shading in ("fragment", "vertex"):
        scene = Scene(lights=(Light("positional", (0.5, 0.5, 2.0)),), shading=shading,
                      objects=(SceneObject("line", mesh, material=SHINY),))
        ids = np.zeros((8, 8, 2), np.int32)
        ids[..., 0] = 1
        reference = reference_image(scene, ids)
        assert np.isfinite(reference).all()
        reach = float32_reach(scene, ids, ids[..., 0] > 0, reference, (reference.astype(np.float32),))
        assert reach.undetermined.all() and np.isfinite(reach.allowance).all()


def test_weights_on_a_degenerate_triangle_are_the_centroid():
    planes = np.zeros((3, 3, 2))  # two triangles of zero area: every plane coefficient 0
    np.testing.assert_array_equal(barycentric_weights(planes, np.zeros(2), np.zeros(2)), 1.0 / 3.0)
    at = float32_barycentrics(planes, np.zeros(2), np.zeros(2), (64, 64))
    np.testing.assert_array_equal(at.weights, 1.0 / 3.0)
    assert at.undetermined.all() and (at.interpolation_error == 0.0).all()


def test_opposed_vertex_normals_match_the_oracle(renderer, tmp_path):
    """Vertex normals that alternate in sign: the interpolated normal passes through zero, where
    float32's error in it turns N a long way."""
    n = 6
    grid = np.linspace(-1.0, 1.0, n + 1)
    x, y = np.meshgrid(grid, grid)
    positions = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], 1)
    signs = np.where((np.arange(len(positions)) * 7919) % 3 == 0, -1.0, 1.0)
    normals = np.array([0.3, 0.2, 1.0]) * signs[:, None]
    a = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    faces = np.concatenate([np.stack([a, a + 1, a + n + 2], 1), np.stack([a, a + n + 2, a + n + 1], 1)])
    mesh = _write_mesh(tmp_path / "opposed.ply", positions, faces, normals)
    scene = Scene(camera=Camera(eye=(0.2, 0.3, 2.8)), objects=(SceneObject("grid", mesh, material=SHINY),),
                  lights=(Light("positional", (0.5, 0.5, 1.5)), Light("directional", (-0.3, 0.2, 1.0))))
    for shading in ("fragment", "vertex"):
        report = check_scene(renderer, replace(scene, shading=shading), (160, 120)).report
        assert report.passed and report.covered_pixels > 5000, report.format()


@pytest.mark.parametrize("attenuation", [(1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (0.1, 0.5, 0.5)])
def test_a_light_exactly_at_a_sphere_vertex_matches_the_oracle(renderer, attenuation):
    """Unclamped, per fragment: near the light L turns fast with float32's error in the position."""
    sphere = PrimitiveMesh("sphere", (("rings", 24.0), ("segments", 48.0)))
    vertex = build_mesh(sphere).positions[24 * 49 // 2 + 7]
    scene = Scene(camera=Camera(eye=(0.3, 0.6, 3.5)), attenuation="unclamped",
                  lights=(Light("positional", tuple(vertex), attenuation=attenuation),),
                  objects=(SceneObject("sphere", sphere, material=SHINY),))
    report = check_scene(renderer, scene, (320, 240)).report
    assert report.passed, report.format()


def test_a_check_that_covers_nothing_fails_and_says_so(renderer, tmp_path, capsys):
    behind = Scene(camera=Camera(eye=(0.0, 0.0, 5.0), target=(0.0, 0.0, 10.0)),
                   lights=(Light("directional", (0.0, 0.0, 1.0)),), objects=(SceneObject("ball", PrimitiveMesh("sphere")),))
    report = check_scene(renderer, behind, (32, 24)).report
    assert report.covered_pixels == 0 and not report.passed
    assert "no pixel of the scene is covered: " in report.format()
    path = tmp_path / "behind.json"
    path.write_text('{"format": "pygl_lighting/scene", "version": 1, "camera": {"eye": [0, 0, 5], '
                    '"target": [0, 0, 10]}, "objects": [{"name": "ball", "mesh": {"primitive": "sphere"}}]}')
    assert main(["check", str(path), "--size", "32x24"]) == 1
    out = capsys.readouterr().out
    assert "no pixel of the scene is covered: " in out and out.rstrip().endswith("FAIL")


def test_a_mesh_vertex_beyond_float32_never_passes(renderer, tmp_path):
    """A vertex at 1e300 becomes inf on the GPU and its triangle vanishes: the check must not pass
    on the background alone (the mesh may also be refused when it is loaded)."""
    mesh = _write_mesh(tmp_path / "far.obj", [(0.0, 0.0, 0.0), (1e300, 0.0, 0.0), (0.0, 1.0, 0.0)], [(0, 1, 2)],
                       [(0.0, 0.0, 1.0)] * 3)
    scene = Scene(lights=(Light("directional", (0.0, 0.0, 1.0)),), objects=(SceneObject("far", mesh, material=SHINY),))
    try:
        report = check_scene(renderer, scene, (32, 24)).report
    except MeshError:
        return
    assert not report.passed, report.format()


@pytest.mark.parametrize("camera, where", [
    (Camera(up=(0.0, 0.0, 0.0)), "camera.up"),
    (Camera(eye=(0.0, 0.0, 5.0), up=(0.0, 0.0, 1.0)), "camera.up"),
    (Camera(eye=(0.0, 3.0, 0.0), up=(0.0, 1e-300, 0.0)), "camera.up"),
    (Camera(eye=(0.0, 0.0, 0.0)), "camera"),
    (Camera(eye=(1.7e308, 0.0, 0.0), target=(-1.7e308, 0.0, 0.0)), "camera"),
])
def test_a_view_without_a_basis_is_refused(camera, where):
    with pytest.raises(SceneError) as error:
        view_matrix(camera)
    assert error.value.where == where


def test_a_tiny_up_vector_is_a_direction_like_any_other(renderer):
    """Only the direction of up matters: 1e-300 is as good as 1, and the check covers the sphere."""
    scene = replace(load_scene(), camera=replace(load_scene().camera, up=(0.0, 1e-300, 0.0)))
    np.testing.assert_allclose(view_matrix(scene.camera), view_matrix(replace(scene.camera, up=(0.0, 1.0, 0.0))))
    report = check_scene(renderer, scene, (64, 48)).report
    assert report.passed and report.covered_pixels > 500, report.format()


def test_an_edge_on_triangle_may_face_either_way_with_two_sided_lighting(renderer):
    """A ball inside a torus seen from above, lit from the side, two-sided: one of the ball's
    triangles covers a pixel while almost edge-on (window area -0.0012 px^2), and llvmpipe's snapped
    coordinates make it face away (black) where the exact winding says towards (red, 0.158). Both
    are legitimate: the pixel is ambiguous, not an error. (Found by test_properties.)"""
    from pygl_lighting.model import Camera, Light, Material, PrimitiveMesh, Scene, SceneObject, Transform
    from pygl_lighting.verify import check_scene

    red = Material(ambient=(0.0, 0.0, 0.0, 1.0), diffuse=(1.0, 0.0, 0.0, 1.0), specular=(0.0, 0.0, 0.0, 1.0))
    scene = Scene(
        camera=Camera(eye=(1.8314285511457284, 3.0972796972811922, 0.11281816723375347), near=0.5, far=20.0),
        lights=(Light("directional", (0.0, 0.0, 1.0), diffuse=(1.0, 0.0, 0.0, 1.0), specular=(0.0, 0.0, 0.0, 1.0)),),
        objects=(SceneObject("torus", PrimitiveMesh("torus", (("segments", 24.0), ("sides", 12.0))), material=red),
                 SceneObject("ball", PrimitiveMesh("sphere", (("rings", 12.0), ("segments", 24.0))),
                             Transform(scale=(0.5, 0.5, 0.5)), red)),
        global_ambient=(0.0, 0.0, 0.0, 1.0), specular_model="phong", local_viewer=False, two_sided=True)
    report = check_scene(renderer, scene, (48, 40)).report
    assert report.passed, report.format()
    assert report.ambiguous_pixels >= 1
