"""More lights than the light block holds: the light texture with per-vertex (each vertex its own) and
clustered (per fragment) light lists, proven by the oracle of every light."""

from __future__ import annotations

import re
from dataclasses import replace

import numpy as np
import pytest

from pygl_lighting.clusters import (
    ClusterLists,
    cluster_boxes,
    cluster_lists,
    light_list_entries,
    list_of,
    list_sizes,
    vertex_lists,
)
from pygl_lighting.culling import (
    LIGHT_EPSILON,
    MANY_LIGHTS_TAIL,
    attenuation_maxima,
    attenuations,
    light_strengths,
)
from pygl_lighting.export import ExportError, web_scene
from pygl_lighting.geometry import build_mesh
from pygl_lighting.interface import (
    DIRECTIONAL_MARK,
    LIGHT_ROW,
    LIGHT_TEXELS,
    LIGHT_TEXTURE_LAYOUT,
    LIST_ROW,
    MAX_LIST_ENTRIES,
    ClusterGrid,
    defines,
)
from pygl_lighting.model import Light
from pygl_lighting.oracle import interpolate, reference_image
from pygl_lighting.plan import plan_render
from pygl_lighting.shaders import SOURCE_DIR, shader_dir
from pygl_lighting.transforms import model_matrix, transform_points, view_matrix
from pygl_lighting.variant import active_lights
from pygl_lighting.verify import check_scene, judge

from .many_lights import lamp_grid_scene, lamps_everywhere_scene

SIZE = (80, 60)
# Lamps that reach a grid cell or two above the epsilon (about 2 units: each cluster keeps a few),
# and lamps that reach everywhere (each cluster keeps all).
STEEP, GENTLE = 4e6, 40.0


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
@pytest.mark.parametrize("count, quadratic", [(9, GENTLE), (64, GENTLE), (64, STEEP), (1024, STEEP)],
                         ids=["9", "64", "64-steep", "1024-steep"])
def test_many_lights_pass_check_against_every_light(renderer, shading, count, quadratic):
    scene = lamp_grid_scene(count, quadratic=quadratic, shading=shading)
    check = check_scene(renderer, scene, SIZE)
    assert check.report.passed, check.report
    plan = renderer.last_plan
    assert plan is not None and plan.light_texels is not None
    ground = next(item for item in plan.items if item.name == "ground")
    assert ground.variant.light_texture and ground.variant.num_lights == 0 and ground.lights == b""
    assert ground.variant.point_lights_only and defines(ground.variant)["PGL_LIGHT_TEXTURE"] == 2  # lamps only
    if quadratic == GENTLE:
        assert check.frame.color[..., :3].max() > 0.2  # the lamps light the ground


def test_1024_gentle_lights_pass_check_per_fragment(renderer):
    """Every lamp reaches every pixel: the lists hold all 1024 everywhere."""
    check = check_scene(renderer, lamp_grid_scene(1024, quadratic=4000.0), (48, 36))
    assert check.report.passed, check.report


def test_up_to_eight_lights_keep_the_light_block(renderer):
    plan = plan_render(lamp_grid_scene(8), SIZE)
    assert plan.light_texels is None
    assert all(not item.variant.light_texture and item.light_list is None for item in plan.items)


def _ground_lists(scene, size=SIZE, epsilon=LIGHT_EPSILON) -> tuple[ClusterLists, tuple]:
    ground = scene.objects[0]
    lights = active_lights(scene, ground)
    return cluster_lists(scene, ground, lights, np.arange(len(lights)), view_matrix(scene.camera), size,
                         epsilon), lights


def _pixel_clusters(lists: ClusterLists, scene, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The ground's eye-space surface points (k, 3) at its covered pixels, as the oracle finds
    them, and each pixel's cluster as the fragment shader finds it (pgl_light_list.glsl), in float64."""
    height, width = ids.shape[:2]
    batches = [s for s in interpolate(scene, ids, space="eye") if s.object == 0]
    position = np.concatenate([s.points.position for s in batches], axis=1).T
    rows, cols = np.divmod(np.concatenate([s.pixels for s in batches]), width)
    (nx, ny, slices), (z0, scale), tile = lists.grid.counts, lists.grid.depths, lists.grid.tile_size
    tx, ty = np.minimum(cols // tile, nx - 1), np.minimum((height - 1 - rows) // tile, ny - 1)
    s = np.clip(np.floor(scale * np.log(-position[:, 2] / z0)).astype(int), 0, slices - 1)
    return position, (s * ny + ty) * nx + tx


def test_every_ground_point_lies_in_the_box_of_its_cluster(renderer):
    """The fragment shader's cluster of each covered pixel (from its pixel and eye-space depth)
    holds the surface point the oracle finds there, so the bound over the box bounds the light."""
    scene = lamp_grid_scene(64, quadratic=STEEP)
    lists, _ = _ground_lists(scene)
    ids = renderer.render(scene, SIZE, "f4", ids=True).ids
    position, cluster = _pixel_clusters(lists, scene, ids)
    lo, hi = cluster_boxes(scene.camera, lists.grid, SIZE)
    assert len(np.unique(cluster)) > 20
    assert np.all(lo[cluster] <= position) and np.all(position <= hi[cluster])


def test_the_lights_cut_from_a_cluster_are_each_below_epsilon_there_and_sum_to_at_most_the_tail():
    scene = lamp_grid_scene(64, quadratic=STEEP)
    lists, lights = _ground_lists(scene)
    lo, hi = cluster_boxes(scene.camera, lists.grid, SIZE)
    view = view_matrix(scene.camera)
    eye = np.array([view[:3, :3] @ np.asarray(l.vector) + view[:3, 3] for l in lights])
    strength = light_strengths(scene, scene.objects[0], lights)
    sizes = []
    for c in range(len(lo)):
        cut = np.setdiff1d(np.arange(len(lights)), lists.cluster(c))
        gap = np.maximum(np.maximum(lo[c] - eye[cut], eye[cut] - hi[c]), 0.0)
        bounds = strength[cut] * attenuation_maxima(scene, attenuations(lights)[cut], np.linalg.norm(gap, axis=1))
        assert bounds.max(initial=0.0) <= LIGHT_EPSILON and bounds.sum() <= MANY_LIGHTS_TAIL, c
        sizes.append(len(lists.cluster(c)))
    assert 0 < max(sizes) < len(lights)  # the steep lamps are culled, not all kept everywhere


def test_dropping_one_light_from_one_cluster_fails_check(renderer):
    """The lists are what check verifies: one light fewer in one cluster (the fullest cluster of the
    ground's pixels, its nearest light) puts those pixels far beyond check's tolerance (2e-5)."""
    scene = lamp_grid_scene(64, quadratic=GENTLE)
    plan = plan_render(scene, SIZE, ids=True)
    index = next(i for i, item in enumerate(plan.items) if item.name == "ground")
    ground = plan.items[index]
    assert ground.light_list is not None
    lists = ClusterLists(_grid(ground), ground.light_list)
    assert np.array_equal(lists.entries, _ground_lists(scene)[0].entries)  # the plan's are these
    frame = renderer.render_plan(plan)
    assert frame.ids is not None
    reference = reference_image(scene, frame.ids)
    assert np.abs(frame.color - reference).max() < 1e-4
    position, cluster = _pixel_clusters(lists, scene, frame.ids)
    target = int(np.bincount(cluster).argmax())
    kept = [lists.cluster(c) for c in range(int(np.prod(lists.grid.counts)))]
    centre = position[cluster == target].mean(axis=0)
    view = view_matrix(scene.camera)
    distance = [np.linalg.norm(view[:3, :3] @ np.asarray(scene.lights[i].vector) + view[:3, 3] - centre)
                for i in kept[target]]
    kept[target] = np.delete(kept[target], int(np.argmin(distance)))
    broken = replace(ground, light_list=light_list_entries(kept))
    broken_plan = replace(plan, items=plan.items[:index] + (broken,) + plan.items[index + 1:])
    assert np.abs(renderer.render_plan(broken_plan).color - reference).max() > 1e-3


def _boxes(item) -> int:
    """How many lists a draw item's light list entries hold: one a vertex, or one a cluster."""
    if item.variant.shading == "vertex":
        return len(build_mesh(item.mesh).positions)
    return int(np.prod(_grid(item).counts))


def _grid(item) -> ClusterGrid:
    """The cluster grid a draw item's uniforms carry."""
    values = dict(item.uniforms)
    return ClusterGrid(values["u_light_tile_size"], tuple(values["u_light_clusters"]), tuple(values["u_light_depths"]))


def test_the_light_texture_layout_is_the_shaders():
    text = (shader_dir() / SOURCE_DIR / "pgl_light_list.glsl").read_text()
    defined = dict(re.findall(r"^#define (PGL_\w+) (\d+)$", text, re.M))
    assert defined == {"PGL_LIGHT_TEXELS": str(LIGHT_TEXELS), "PGL_LIGHT_ROW": str(LIGHT_ROW),
                       "PGL_LIST_ROW": str(LIST_ROW), "PGL_LIGHTS_PER_ROW_LOG2": "6", "PGL_LIST_ROW_LOG2": "14"}
    assert LIGHT_ROW == LIGHT_TEXELS * 2**6 and LIST_ROW == 2**14
    assert len(LIGHT_TEXTURE_LAYOUT) == LIGHT_TEXELS
    assert re.search(r"^#define PGL_DIRECTIONAL_MARK (\S+)$", text, re.M).group(1) == str(DIRECTIONAL_MARK)


def test_exported_hosts_keep_the_light_block_and_refuse_more_lights():
    """The WebGL2 page and examples/hosts feed the light block: a scene with an object lit by more
    than 8 lights is refused with one line naming the object."""
    assert web_scene(lamp_grid_scene(8), SIZE)["objects"]
    with pytest.raises(ExportError, match=r"object '\w+': 9 lights can light it; .* at most 8 lights an object"):
        web_scene(lamp_grid_scene(9), SIZE)


def test_each_vertex_list_cuts_only_lights_below_epsilon_at_its_vertex():
    """Per vertex, list i is vertex i's (the vertex shader's gl_VertexID): the lights it leaves out
    are each at most epsilon at that vertex and sum to at most the tail, and the steep lamps leave
    most vertices short lists."""
    scene = lamp_grid_scene(64, quadratic=STEEP, shading="vertex")
    ground = scene.objects[0]
    view = view_matrix(scene.camera)
    lights = active_lights(scene, ground)
    entries = vertex_lists(scene, ground, lights, np.arange(len(lights)), view, LIGHT_EPSILON)
    positions = transform_points(model_matrix(ground.transform), build_mesh(ground.mesh).positions)
    assert entries[:2 * len(positions):2].min() == 2 * len(positions)  # a pair per vertex, then the lists
    at = np.array([l.vector for l in lights])
    strength = light_strengths(scene, ground, lights)
    sizes = []
    for vertex, position in enumerate(positions):
        cut = np.setdiff1d(np.arange(len(lights)), list_of(entries, vertex))
        distance = np.linalg.norm(at[cut] - position, axis=1)
        bounds = strength[cut] * attenuation_maxima(scene, attenuations(lights)[cut], distance)
        assert bounds.max(initial=0.0) <= LIGHT_EPSILON and bounds.sum() <= MANY_LIGHTS_TAIL, vertex
        sizes.append(len(cut))
    assert min(sizes) > 0 and np.median(len(lights) - np.array(sizes)) < len(lights) / 4


def test_the_light_texture_renders_what_the_block_does(renderer):
    """Forced on a scene the block holds (block_lights=0), with lights of every type, the texture
    path passes check's bound against the block's render."""
    lamps = lamp_grid_scene(8)
    lights = (Light(type="directional", vector=(0.3, 1.0, 0.2), attenuation=(1.0, 0.0, 0.0)),
              replace(lamps.lights[1], spot_direction=(0.0, -1.0, 0.0), spot_cutoff_deg=40.0, spot_exponent=2.0),
              *lamps.lights[2:])
    scene = replace(lamps, lights=lights)
    block = renderer.render_plan(plan_render(scene, SIZE))
    texture_plan = plan_render(scene, SIZE, block_lights=0)
    assert all(item.variant.light_texture and not item.variant.point_lights_only for item in texture_plan.items)
    assert {defines(item.variant)["PGL_LIGHT_TEXTURE"] for item in texture_plan.items} == {1}
    assert np.abs(renderer.render_plan(texture_plan).color - block.color).max() < 2e-5


def test_hybrid_shading_takes_at_most_eight_lights(tmp_path):
    """Hybrid reads the light block alone: the scene file, the variant and the budget's candidates say so."""
    from pygl_lighting.errors import SceneError
    from pygl_lighting.scene_file import parse_scene
    from pygl_lighting.tradeoff.variants import shadings_for
    from pygl_lighting.variant import normalized

    lamp = {"type": "positional", "position": [0, 1, 0]}
    data = {"format": "pygl_lighting/scene", "version": 1, "lights": [lamp] * 9,
            "objects": [{"name": "ball", "mesh": {"primitive": "sphere"}}, {"name": "top", "mesh": {"primitive": "cube"}}]}
    assert shadings_for(parse_scene(data)) == ("fragment", "vertex")
    with pytest.raises(SceneError) as info:
        parse_scene(data | {"shading": "hybrid"})
    assert info.value.where == "shading" and "at most 8 lights" in info.value.rule
    data["objects"][1]["shading"] = "hybrid"
    with pytest.raises(SceneError) as info:
        parse_scene(data)
    assert info.value.where == "objects[1].shading"
    assert "hybrid" in shadings_for(parse_scene(data | {"lights": [lamp] * 8}))
    with pytest.raises(ValueError, match="at most 8 lights"):
        normalized("hybrid", (0, 0, 0), {"specular": "object"}, specular_model="phong", attenuation_clamp=True,
                   local_viewer=True, two_sided=False, modulate=False, separate_specular=False, output_id=False,
                   light_texture=True)


def test_the_cone_bound_holds_over_each_sphere_and_is_nearly_reached():
    """culling.cone_maxima (the lists, the oracle, an object's bound) against the spot factor at
    points of each sphere (its centre and 4000 on its surface): never below it, and close to its
    largest one (the angular margin and the sampling apart)."""
    from pygl_lighting.culling import cone_maxima

    rng = np.random.default_rng(7)
    lights = tuple(Light(type="positional", vector=tuple(rng.uniform(-2, 2, 3)),
                         spot_direction=tuple(rng.normal(size=3)), spot_cutoff_deg=float(rng.choice([10.0, 45.0, 90.0])),
                         spot_exponent=float(rng.choice([0.0, 8.0]))) for _ in range(6))
    lights += (Light(type="positional", vector=(0.0, 1.0, 0.0)),)  # no cone: 1 everywhere
    centres, radii = rng.uniform(-3, 3, (40, 3)), rng.uniform(0.01, 1.5, 40)
    got = cone_maxima(lights, np.eye(4), centres, radii)
    surface = rng.normal(size=(4000, 3))
    surface /= np.linalg.norm(surface, axis=1, keepdims=True)
    sampled = np.ones_like(got)
    for k, light in enumerate(lights[:-1]):
        axis = np.asarray(light.spot_direction) / np.linalg.norm(light.spot_direction)
        for b, (centre, radius) in enumerate(zip(centres, radii)):
            to_points = np.concatenate([centre[None], centre + radius * surface]) - np.asarray(light.vector)
            cosine = to_points @ axis / np.linalg.norm(to_points, axis=1)
            inside = cosine >= np.cos(np.radians(light.spot_cutoff_deg))
            sampled[b, k] = np.where(inside, np.maximum(cosine, 0.0) ** light.spot_exponent, 0.0).max()
    assert np.all(got >= sampled - 1e-12)
    assert np.median(got - sampled) < 0.01 and (got - sampled).max() < 0.05
    assert (got == 0.0).any() and (got[:, :-1] == 1.0).any() and np.all(got[:, -1] == 1.0)


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
def test_spotlights_pass_check_and_their_cones_cut_the_lists(renderer, shading):
    """Narrow spotlights over the ground: the lists keep only the cones that reach each cluster or
    cell, far fewer than every light everywhere, and the render is the oracle's."""

    spots = tuple(Light(type="positional", vector=(x, 1.0, z), spot_direction=(0.0, -1.0, 0.0),
                        spot_cutoff_deg=20.0, spot_exponent=2.0, attenuation=(1.0, 0.0, 0.3))
                  for x in np.linspace(-3, 3, 6) for z in np.linspace(-3, 3, 6))
    scene = replace(lamp_grid_scene(9), lights=spots, shading=shading)
    check = check_scene(renderer, scene, SIZE)
    assert check.report.passed, check.report
    points = replace(scene, lights=tuple(replace(l, spot_cutoff_deg=180.0) for l in spots))
    with_cones, without = (next(item for item in plan.items if item.name == "ground")
                           for plan in (renderer.last_plan, plan_render(points, SIZE)))
    held = [list_sizes(item.light_list, _boxes(item)).sum() for item in (with_cones, without)]
    assert held[0] < 0.25 * held[1]  # the lights the lists hold, in all


def _sampled_check(renderer, scene, size, every: int):
    """check on every ``every``-th pixel (row-major) of a render at ``size``: the other pixels
    are set to the background in the renders and the coverage, so the oracle shades only the
    sampled ones (a full check of 1024 lights at 640x360 takes the oracle half a minute)."""
    frame, frame8 = renderer.render(scene, size, "f4", ids=True), renderer.render(scene, size, "f1")
    sampled = (np.arange(size[0] * size[1]) % every == 0).reshape(size[1], size[0], 1)
    ids = np.where(sampled, frame.ids, 0)
    color = np.where(sampled, frame.color, np.float32(scene.background))
    color8 = np.where(sampled, frame8.color, np.round(np.array(scene.background) * 255).astype(np.uint8))
    return judge(scene, color, color8, ids, reference_image(scene, ids)), frame


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
def test_1024_lamps_reaching_everywhere_render_and_check(renderer, shading):
    """Every list holds all 1024 lamps, one a vertex of the 16641 (17 M entries as one list each,
    past the 16384 rows of 1024 entries these lists had): lists alike are stored once, and the
    render is the oracle's on a sample of its pixels."""
    scene = lamps_everywhere_scene(shading=shading)
    report, frame = _sampled_check(renderer, scene, (160, 90), every=7)
    assert report.passed, report
    ground = next(item for item in renderer.last_plan.items if item.name == "ground")
    assert len(ground.light_list) == 2 * _boxes(ground) + 1024  # a pair a cluster or vertex, then the one list
    assert frame.color[..., :3].max() > 0.5


def test_1024_lamps_reaching_everywhere_fit_the_texture_at_640x360():
    """The issue's size: 25.6 k clusters of all 1024 lamps were 26 M entries, 25651 rows of 1024
    (past GL_MAX_TEXTURE_SIZE, refused); now their pairs and one list."""
    plan = plan_render(lamps_everywhere_scene(), (640, 360))
    for item in plan.items:
        assert len(item.light_list) == 2 * _boxes(item) + 1024 <= MAX_LIST_ENTRIES, item.name


def test_no_lamp_of_the_scene_reaching_everywhere_may_be_cut(renderer):
    """Its 8 strongest lamps alone are far off (the lamps beyond add more than 4 LSB)."""
    scene = lamps_everywhere_scene()
    every, strongest = (renderer.render_plan(plan_render(scene, SIZE, strongest=n)).color for n in (None, 8))
    assert np.abs(every - strongest)[..., :3].max() > 4 / 255


def test_light_lists_alike_share_their_entries():
    entries = light_list_entries([np.array([3, 5]), np.array([], np.int64), np.array([3, 5]), np.array([7])])
    assert [list(list_of(entries, i)) for i in range(4)] == [[3, 5], [], [3, 5], [7]]
    assert len(entries) == 2 * 4 + 3 and list(list_sizes(entries, 4)) == [2, 0, 2, 1]


@pytest.mark.parametrize("shading", ["fragment", "vertex"])
def test_lists_past_the_texture_fall_back_to_coarser_ones_that_pass_check(renderer, monkeypatch, shading):
    """With room for fewer entries than the finest lists take, each box reads its block's list
    (a superset), then every light; both pass check, and pairs beyond the room are an error
    naming the numbers."""
    from pygl_lighting import clusters
    from pygl_lighting.errors import RenderError

    scene = lamp_grid_scene(64, quadratic=STEEP, shading=shading)
    scene = replace(scene, objects=scene.objects[:1])  # the ground alone: the room is each object's

    def ground_list(room: int) -> tuple[np.ndarray, int]:
        monkeypatch.setattr(clusters, "MAX_LIST_ENTRIES", room)
        check = check_scene(renderer, scene, SIZE)
        assert check.report.passed, (room, check.report)
        ground = next(item for item in renderer.last_plan.items if item.name == "ground")
        return ground.light_list, _boxes(ground)

    finest, boxes = ground_list(10**9)
    coarse, _ = ground_list(len(finest) - 1)
    every, _ = ground_list(len(coarse) - 1)
    assert len(every) == 2 * boxes + 64 < len(coarse) < len(finest)
    for i in range(boxes):
        assert set(list_of(finest, i)) <= set(list_of(coarse, i)) <= set(range(64))
    monkeypatch.setattr(clusters, "MAX_LIST_ENTRIES", 2 * boxes + 63)
    with pytest.raises(RenderError, match=rf"object 'ground''s \w+: {boxes} light lists need {2 * boxes + 64} "
                                          rf"entries at least, more than the light-list texture's {2 * boxes + 63}"):
        renderer.render(scene, SIZE)
