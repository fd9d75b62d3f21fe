"""Every covered pixel of a GPU render against the float64 oracle, on small scenes."""

from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np
import pytest
import trimesh

from pygl_lighting.model import Camera, FileMesh, Light, Material, PrimitiveMesh, SceneObject, Transform, shading_of
from pygl_lighting.oracle import reference_image
from pygl_lighting.oracle_report import compare_to_oracle
from pygl_lighting.scene_file import load_scene
from pygl_lighting.verify import check_scene

from .scenes import LAMP, SUN, primitives_scene, sphere_scene, with_material

SIZE = (96, 72)
# Lights as OpenGL's defaults have them: specular = diffuse, no ambient colour, no attenuation.
OPENGL_DEFAULT_LIGHTS = tuple(
    Light("positional" if i % 2 else "directional", (np.cos(i) * 2, 1.0 + 0.1 * i, np.sin(i) * 2 + 1),
          ambient=(0.0, 0.0, 0.0, 1.0), diffuse=(0.25, 0.2, 0.1 + 0.02 * i, 1.0), specular=(0.25, 0.2, 0.1 + 0.02 * i, 1.0))
    for i in range(8))


def assert_matches_oracle(renderer, scene, size=SIZE):
    report = check_scene(renderer, scene, size).report
    assert report.covered_pixels > 0.05 * size[0] * size[1], "the scene should cover part of the image"
    assert report.passed, report.format()
    return report


BACK = Material(ambient=(0.05, 0.3, 0.1, 1.0), diffuse=(0.1, 0.7, 0.2, 1.0), specular=(0.5, 0.5, 0.5, 1.0),
                shininess=12.0)


def _from_below(two_sided: bool):
    """A tilted plane seen from underneath, lit from below too: only its back faces show."""
    floor = SceneObject("floor", PrimitiveMesh("plane", (("divisions", 6.0), ("size", 3.0))),
                        Transform(rotate_deg=(20.0, 0.0, 10.0)), sphere_scene().objects[0].material, BACK)
    return sphere_scene(two_sided=two_sided, camera=Camera(eye=(0.5, -3.0, 1.5), near=0.5, far=20.0),
                        lights=(replace(LAMP, vector=(1.0, -2.0, 1.0)), replace(SUN, vector=(0.2, -1.0, 0.3))),
                        objects=(floor,))


CASES = {
    "default scene": lambda: load_scene(),
    "blinn-phong": lambda: sphere_scene(),
    "phong": lambda: sphere_scene(specular_model="phong"),
    "unclamped attenuation": lambda: sphere_scene(attenuation="unclamped",
                                                  lights=(replace(LAMP, attenuation=(0.2, 0.05, 0.0)),)),
    "directional only": lambda: sphere_scene(lights=(SUN,)),
    "positional only": lambda: sphere_scene(lights=(LAMP,)),
    "no lights": lambda: sphere_scene(lights=()),
    "emission only": lambda: with_material(sphere_scene(), ambient=(0, 0, 0, 1), diffuse=(0, 0, 0, 1),
                                           specular=(0, 0, 0, 1), emission=(0.3, 0.6, 0.9, 1.0)),
    "shininess 0": lambda: with_material(sphere_scene(), shininess=0.0),
    "shininess 128": lambda: with_material(sphere_scene(), shininess=128.0),
    "eight lights": lambda: sphere_scene(lights=tuple(
        Light("positional" if i % 2 else "directional", (np.cos(i) * 2, 1.0 + 0.1 * i, np.sin(i) * 2 + 1),
              diffuse=(0.2, 0.15, 0.1, 1.0), specular=(0.2, 0.2, 0.2, 1.0), attenuation=(0.5, 0.1, 0.05))
        for i in range(8))),
    "eight lights of one colour, no ambient, no attenuation": lambda: sphere_scene(lights=OPENGL_DEFAULT_LIGHTS),
    "one light of each kind, light x material products": lambda: sphere_scene(
        lights=(SUN, LAMP, replace(LAMP, vector=(-1.0, 1.5, 2.0), spot_direction=(0.5, -0.7, -1.0),
                                   spot_cutoff_deg=35.0, spot_exponent=4.0))),
    "primitives with non-uniform scale": primitives_scene,
    "camera inside the light's clamp radius": lambda: sphere_scene(
        camera=Camera(eye=(0.0, 0.0, 1.6), fov_y_deg=80.0, near=0.1, far=10.0),
        lights=(Light("positional", (0.0, 0.0, 1.4), attenuation=(0.1, 0.0, 1.0)),)),
    "alpha from diffuse": lambda: with_material(sphere_scene(), diffuse=(0.5, 0.5, 0.5, 0.4)),
    "spotlights": lambda: sphere_scene(lights=(
        replace(LAMP, vector=(0.8, 1.5, 2.0), spot_direction=(-0.4, -0.6, -1.0), spot_cutoff_deg=18.0, spot_exponent=6.0),
        replace(SUN, diffuse=(0.2, 0.2, 0.2, 1.0)),
        replace(LAMP, vector=(-1.5, 0.0, 1.5), spot_direction=(1.0, 0.0, -1.0), spot_cutoff_deg=90.0),
        replace(LAMP, vector=(0.0, 2.5, 0.0), spot_direction=(0.0, -1.0, 0.0), spot_cutoff_deg=40.0, spot_exponent=128.0))),
    "spotlights facing away and sideways": lambda: sphere_scene(
        camera=Camera(eye=(0.0, 1.0, 4.0), fov_y_deg=60.0, near=0.5, far=20.0),
        lights=(replace(LAMP, vector=(0.0, 0.0, 1.2), spot_direction=(0.0, 0.0, 1.0), spot_cutoff_deg=60.0),
                replace(LAMP, vector=(0.0, 1.2, 0.0), spot_direction=(0.0, 1.0, 0.0), spot_cutoff_deg=90.0),
                replace(LAMP, vector=(1.2, 0.0, 0.0), spot_direction=(0.0, 0.0, -1.0), spot_cutoff_deg=90.0,
                        spot_exponent=3.0)),
        objects=(sphere_scene().objects[0],
                 SceneObject("floor", PrimitiveMesh("plane", (("divisions", 8.0), ("size", 6.0))),
                             Transform((0.0, -1.0, 0.0)), sphere_scene().objects[0].material))),
    "narrow spotlight": lambda: sphere_scene(lights=(
        replace(LAMP, vector=(0.0, 0.0, 3.0), spot_direction=(0.0, 0.0, -1.0), spot_cutoff_deg=5.0),)),
    "viewer at infinity": lambda: sphere_scene(local_viewer=False),
    "viewer at infinity, phong": lambda: sphere_scene(local_viewer=False, specular_model="phong"),
    "plane from below, one-sided": lambda: _from_below(two_sided=False),
    "plane from below, two-sided": lambda: _from_below(two_sided=True),
    "inside of a cut-open sphere, two-sided": lambda: sphere_scene(
        two_sided=True, camera=Camera(eye=(0.0, 0.3, 1.5), fov_y_deg=70.0, near=1.2, far=10.0),
        lights=(replace(LAMP, vector=(0.2, 0.1, 0.3)), SUN),
        objects=(replace(sphere_scene().objects[0], back_material=BACK),)),
    "mirrored and two-sided": lambda: sphere_scene(two_sided=True, objects=(replace(
        sphere_scene().objects[0], transform=Transform(scale=(-1.0, 1.0, 1.0)), back_material=BACK),)),
    "mirrored by a negative scale": lambda: sphere_scene(objects=(replace(
        sphere_scene().objects[0], transform=Transform(rotate_deg=(0.0, 30.0, 0.0), scale=(-1.0, 0.8, 1.0))),)),
    "light on the surface, c0 = 0, unclamped": lambda: sphere_scene(
        camera=Camera(eye=(0.0, 5.0, 0.0), up=(0.0, 0.0, -1.0)), attenuation="unclamped",
        lights=(Light("positional", (0.0, 0.0, 0.0), ambient=(0.0, 0.0, 0.0, 1.0), diffuse=(1.0, 0.0, 1.0, 1.0),
                      attenuation=(0.0, 1.0, 0.0)),),
        objects=(SceneObject("floor", PrimitiveMesh("plane", (("divisions", 2.0), ("size", 4.0)))),)),
}


@pytest.mark.parametrize("shading", ["fragment", "vertex", "hybrid"])
@pytest.mark.parametrize("name", CASES)
def test_render_matches_oracle(renderer, name, shading):
    assert_matches_oracle(renderer, replace(CASES[name](), shading=shading))


def test_per_vertex_converges_to_per_fragment_as_tessellation_grows(renderer):
    """Gouraud's error is in the interpolation, so it shrinks as the triangles do."""
    differences = []
    for rings in (6, 12, 24, 48, 96):
        mesh = PrimitiveMesh("sphere", (("rings", float(rings)), ("segments", 2.0 * rings)))
        scene = sphere_scene(objects=(replace(sphere_scene().objects[0], mesh=mesh),))
        ids = renderer.render(scene, (128, 96), "f4", ids=True).ids
        covered = ids[..., 0] > 0
        per_fragment = reference_image(scene, ids)
        per_vertex = reference_image(replace(scene, shading="vertex"), ids)
        differences.append(np.abs(per_vertex - per_fragment)[covered].mean())
    assert all(b < 0.6 * a for a, b in itertools.pairwise(differences)), differences
    assert differences[-1] < 2e-3


def test_mesh_file_matches_oracle(renderer, tmp_path):
    path = tmp_path / "capsule.ply"
    trimesh.creation.capsule(height=1.0, radius=0.5, count=[24, 24]).export(path)
    scene = sphere_scene(objects=(SceneObject("capsule", FileMesh(path), material=sphere_scene().objects[0].material),))
    assert_matches_oracle(renderer, scene)


def test_background_is_exact_and_coverage_ids_are_consistent(renderer):
    scene = primitives_scene()
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    background = frame.ids[..., 0] == 0
    assert background.any() and not background.all()
    assert (frame.color[background] == np.float32(scene.background)).all()
    assert set(np.unique(frame.ids[..., 0])) <= set(range(len(scene.objects) + 1))
    for index, obj in enumerate(scene.objects, start=1):
        from pygl_lighting.geometry import build_mesh

        triangles = frame.ids[..., 1][frame.ids[..., 0] == index]
        assert triangles.size and triangles.max() < len(build_mesh(obj.mesh).indices)


def test_a_wrong_equation_is_caught(renderer):
    """The comparison must be able to fail: shade the oracle with a different shininess."""
    scene = sphere_scene()
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    wrong = reference_image(with_material(scene, shininess=41.0), frame.ids)
    report = compare_to_oracle(frame.color, wrong, frame.ids, scene.background)
    assert not report.passed
    assert report.max_abs_error > 1e-3 and report.pixels_beyond_allowance > 100


def test_rgba8_render_rounds_like_the_oracle(renderer):
    scene = sphere_scene()
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    frame8 = renderer.render(scene, SIZE, "f1")
    assert frame8.color.dtype == np.uint8
    report = compare_to_oracle(frame.color, reference_image(scene, frame.ids), frame.ids, scene.background,
                               frame8.color)
    assert report.rgba8_max_lsb <= 1


def test_default_scene_at_the_cli_size(renderer):
    report = assert_matches_oracle(renderer, load_scene(), (960, 540))
    assert report.p999_abs_error < 1e-5 and report.pixels_over_1lsb == 0


def test_float32_allowance_is_tiny_except_at_grazing_silhouettes(renderer):
    from pygl_lighting.oracle import float32_allowance

    scene = load_scene()
    frame = renderer.render(scene, (480, 270), "f4", ids=True)
    covered = frame.ids[..., 0] > 0
    allowance = float32_allowance(scene, frame.ids, covered)
    assert np.median(allowance[covered]) < 1e-6
    assert (allowance[covered] > 2e-5).mean() < 0.015  # silhouettes, and the sphere's sharpest highlight
    assert (allowance[~covered] == 0).all()


def test_an_error_at_one_interior_pixel_is_caught(renderer):
    scene = sphere_scene()
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    reference = reference_image(scene, frame.ids)
    color = frame.color.copy()
    color[SIZE[1] // 2, SIZE[0] // 2, 1] += 1e-4  # the sphere's centre faces the camera
    from pygl_lighting.oracle import float32_allowance

    covered = frame.ids[..., 0] > 0
    report = compare_to_oracle(color, reference, frame.ids, scene.background,
                               allowance=float32_allowance(scene, frame.ids, covered))
    assert report.pixels_beyond_allowance == 1 and report.worst_pixel == (SIZE[0] // 2, SIZE[1] // 2)


def test_an_undefined_reference_fails_the_comparison(renderer):
    """A NaN in the oracle's image (the equation undefined somewhere) must never pass."""
    scene = sphere_scene()
    frame = renderer.render(scene, SIZE, "f4", ids=True)
    reference = reference_image(scene, frame.ids)
    reference[SIZE[1] // 2, SIZE[0] // 2] = np.nan
    from pygl_lighting.oracle import float32_allowance

    allowance = float32_allowance(scene, frame.ids, frame.ids[..., 0] > 0)
    allowance[SIZE[1] // 2, SIZE[0] // 2] = np.nan
    report = compare_to_oracle(frame.color, reference, frame.ids, scene.background, allowance=allowance)
    assert not report.passed and report.reference_nonfinite == 4 and report.pixels_beyond_allowance == 1


def test_mesh_file_without_normals_gets_normals_from_its_faces(renderer, tmp_path, caplog):
    from pygl_lighting.geometry import build_mesh

    path = tmp_path / "tetrahedron.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
    mesh = build_mesh(FileMesh(path))
    np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0)
    assert not [r for r in caplog.records if r.levelname in ("WARNING", "ERROR")]
    obj = SceneObject("tetrahedron", FileMesh(path), Transform(rotate_deg=(20.0, 30.0, 0.0)), sphere_scene().objects[0].material)
    assert_matches_oracle(renderer, sphere_scene(objects=(obj,)))


def test_objects_may_mix_shading_frequencies(renderer):
    """Each object takes its own shading (or the scene's): the mixed scene passes the check, and
    each object's pixels are those of the scene rendered with that object's shading everywhere."""
    scene = primitives_scene()
    frequencies = ("vertex", None, "fragment", "vertex")[:len(scene.objects)]
    mixed = replace(scene, shading="fragment", objects=tuple(
        replace(obj, shading=shading) for obj, shading in zip(scene.objects, frequencies)))
    assert {"vertex", "fragment"} <= {shading_of(mixed, obj) for obj in mixed.objects}
    assert_matches_oracle(renderer, mixed)
    frame = renderer.render(mixed, SIZE, "f4", ids=True)
    for shading in ("fragment", "vertex"):
        alone = renderer.render(replace(scene, shading=shading), SIZE, "f4", ids=True)
        mine = np.isin(frame.ids[..., 0], [i + 1 for i, obj in enumerate(mixed.objects)
                                           if shading_of(mixed, obj) == shading])
        assert mine.any() and (alone.ids[mine] == frame.ids[mine]).all()
        assert (alone.color[mine] == frame.color[mine]).all(), shading


def test_shared_attenuation_is_read_from_the_first_positional_light(ctx, monkeypatch):
    """Four directional lights, then four point lights of one attenuation (PGL_LIGHT_ATTENUATION 2):
    read from u_light[0], a directional light's (1, 0, 0), it must fail check."""
    from pygl_lighting.gl import Renderer
    from pygl_lighting.gl import programs as programs_module
    from pygl_lighting.shaders import read_shader
    from pygl_lighting.variant import variant_for

    scene = CASES["eight lights"]()
    scene = replace(scene, lights=tuple(replace(l, attenuation=(1.0, 0.6, 0.3) if l.type == "positional" else l.attenuation)
                                        for l in scene.lights))
    assert variant_for(scene, scene.objects[0]).light_attenuation == "shared"
    assert_matches_oracle(Renderer(ctx), scene)
    old = "pgl_LightSourceParameters c = u_light[PGL_NUM_DIRECTIONAL_LIGHTS];"
    assert old in read_shader("pgl_per_fragment.frag")
    monkeypatch.setattr(programs_module, "read_shader",
                        lambda name: read_shader(name).replace(old, "pgl_LightSourceParameters c = u_light[0];"))
    with Renderer(ctx) as renderer:
        assert not check_scene(renderer, scene, SIZE).report.passed
