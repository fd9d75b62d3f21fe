"""Many-lights benchmark: 1024 lamps with clustered light lists against the 8 strongest lights of each object.

Measured (run as ``.venv/bin/python benchmarks/many_lights.py [--size 1920x1080] [--frames 10] [--rounds 3]
[--picture docs/many_lights.png]``):

1. ms per frame (``Renderer.execute`` of a plan + ``ctx.finish()``, f4 target, no readback) of
   ``scenes/lights_1024.json`` as rendered, per fragment and per vertex (every light that can
   reach an object: past 8, the light texture through its clusters' or cells' lists), and of the
   same scene keeping only the 8 strongest lights of each object (``plan_render(strongest=8)``,
   the light block), the four cases interleaved round by round; the ratio of medians is the cost
   of rendering every light. Planning (the lists) is timed once, apart.
2. the lights the lists hold: per covered pixel, its cluster's list length (per fragment), and per
   vertex of every object, its list's length (per vertex; the light block's count where it has one).
3. the light texture against the light block where the block holds every light: the shipped
   8-light and 3-light bench scenes, per fragment and per vertex, as rendered (the block) and with
   every lit object reading the texture (``plan_render(block_lights=0)``), interleaved.
4. the float64 oracle (``reference_image``, single-threaded) on the covered pixels, as pixel-lights
   per second counting the lights it evaluates (those ``oracle._reaching`` keeps per batch).

With ``--picture`` it writes the render beside a map of the light list length at each pixel.
With ``--family N`` it runs only section 1, on the first N scenes of the generated many-light
family (``lamp_scenes.family_scene``: directional, point and spot lights mixed), one scene at a
time, and reports each scene's ratios, their geometric mean and the worst.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # before numpy is imported: the oracle is measured single-threaded

import argparse  # noqa: E402
import time  # noqa: E402
from dataclasses import replace  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from lamp_scenes import family_scene  # noqa: E402

from pygl_lighting.arguments import parse_size  # noqa: E402
from pygl_lighting.bench.timing import FrameStats, interleave, time_frames  # noqa: E402
from pygl_lighting.clusters import ClusterLists, list_sizes  # noqa: E402
from pygl_lighting.geometry import build_mesh  # noqa: E402
from pygl_lighting.gl import Renderer, create_context  # noqa: E402
from pygl_lighting.interface import ClusterGrid  # noqa: E402
from pygl_lighting.oracle import _reaching, interpolate, reference_image  # noqa: E402
from pygl_lighting.plan import DrawItem, RenderPlan, plan_render  # noqa: E402
from pygl_lighting.scene_file import load_scene, parse_scene  # noqa: E402

SCENE = Path(__file__).resolve().parent / "scenes" / "lights_1024.json"


def parse_args() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=parse_size, default=(1920, 1080), metavar="WxH",
                        help="image size (default 1920x1080)")
    parser.add_argument("--frames", type=int, default=10, help="timed frames per case per round (default 10)")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (default 3)")
    parser.add_argument("--oracle-size", type=parse_size, default=(480, 270), metavar="WxH",
                        help="image size of the oracle's run (default 480x270)")
    parser.add_argument("--picture", type=Path, help="write the render and its light-list map to this PNG")
    parser.add_argument("--family", type=int, metavar="N", help="time the first N scenes of the generated family")
    return parser.parse_args()


def _grid(item: DrawItem) -> ClusterGrid:
    values = dict(item.uniforms)
    return ClusterGrid(int(values["u_light_tile_size"]), tuple(values["u_light_clusters"]),  # type: ignore[arg-type]
                       tuple(values["u_light_depths"]))  # type: ignore[arg-type]


def list_lengths(plan: RenderPlan, ids: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """Per pixel (H, W), the length of the light list its fragment read (its cluster's, or its
    object's block count), from the coverage ``ids`` and the eye-space ``depth`` (H, W)."""
    height, width = ids.shape[:2]
    lengths = np.zeros((height, width), np.int64)
    rows, cols = np.mgrid[0:height, 0:width]
    for item in plan.items:
        mine = ids[..., 0] == item.object_index + 1
        if item.light_list is None:
            lengths[mine] = item.variant.num_lights
            continue
        grid = _grid(item)
        lists = ClusterLists(grid, item.light_list)
        (nx, ny, slices), (z0, scale), tile = grid.counts, grid.depths, grid.tile_size
        tx, ty = np.minimum(cols // tile, nx - 1), np.minimum((height - 1 - rows) // tile, ny - 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            s = np.clip(np.floor(scale * np.log(np.maximum(depth, 1e-30) / z0)), 0, slices - 1).astype(int)
        cluster = (s * ny + ty) * nx + tx
        sizes = list_sizes(lists.entries, nx * ny * slices)
        lengths[mine] = sizes[cluster[mine]]
    return lengths


def vertex_list_lengths(plan: RenderPlan) -> np.ndarray:
    """Per vertex of each draw of a per-vertex ``plan``, the lights it loops over: its own list's
    length with the light texture, the block's count otherwise."""
    lengths = []
    for item in plan.items:
        if item.light_list is None:
            lengths.append(np.full(len(build_mesh(item.mesh).positions), item.variant.num_lights))
        else:
            lengths.append(list_sizes(item.light_list, len(build_mesh(item.mesh).positions)))
    return np.concatenate(lengths)


def eye_depth(scene, ids: np.ndarray) -> np.ndarray:
    """Each covered pixel's eye-space depth (the oracle's surface point), 0 elsewhere."""
    height, width = ids.shape[:2]
    depth = np.zeros(height * width)
    for samples in interpolate(scene, ids, space="eye"):
        depth[samples.pixels] = -samples.points.position[2]
    return depth.reshape(height, width)


def oracle_rate(scene, renderer: Renderer, size: tuple[int, int]) -> tuple[float, float, int]:
    """(pixel-lights per second counting the evaluated lights, mean lights evaluated per pixel,
    covered pixels) of one ``reference_image`` run."""
    ids = renderer.render(scene, size, "f4", ids=True).ids
    assert ids is not None
    evaluated = 0
    for samples in interpolate(scene, ids, space="world"):
        lights = _reaching(scene, scene.objects[samples.object], samples.points.position, np.eye(4))
        evaluated += len(lights) * len(samples.pixels)
    start = time.process_time()
    reference_image(scene, ids)
    seconds = time.process_time() - start
    covered = int((ids[..., 0] > 0).sum())
    return evaluated / seconds, evaluated / covered, covered


def write_picture(path: Path, image: np.ndarray, lengths: np.ndarray) -> None:
    """The render (RGBA8) beside the light-list length map (0 black to the largest white), labelled."""
    from PIL import Image, ImageDraw

    top = max(int(lengths.max()), 1)
    heat = (np.clip(lengths / top, 0.0, 1.0) ** 0.5 * 255).astype(np.uint8)
    heat_rgb = np.stack([heat, (heat * 0.8).astype(np.uint8), (255 - heat) * (heat > 0)], axis=-1).astype(np.uint8)
    sheet = np.concatenate([image[..., :3], heat_rgb], axis=1)
    picture = Image.fromarray(sheet)
    draw = ImageDraw.Draw(picture)
    width = image.shape[1]
    draw.text((8, 8), "1024 point lamps, clustered light lists (per fragment)", fill=(255, 255, 255))
    draw.text((width + 8, 8), f"lights in each pixel's list (black 0, white {top})", fill=(255, 255, 255))
    path.parent.mkdir(parents=True, exist_ok=True)
    picture.save(path)


def timed(renderer: Renderer, plans: dict[str, RenderPlan], args: argparse.Namespace) -> dict[str, FrameStats]:
    """Frame statistics of ``plans``, interleaved round by round."""
    def batch(plan: RenderPlan):
        def frames(count: int):
            def frame() -> None:
                renderer.execute(plan)
                renderer.ctx.finish()
            return time_frames(frame, count)
        return frames

    samples = interleave({name: batch(plan) for name, plan in plans.items()}, args.rounds, args.frames)
    return {name: FrameStats.of(s) for name, s in samples.items()}


def block_against_texture(renderer: Renderer, args: argparse.Namespace) -> None:
    """Section 3: the light texture against the block on the scenes the block holds."""
    print("| scene (at most 8 lights) | block ms | texture ms | texture / block (wall, cpu) |")
    print("|---|---|---|---|")
    for name in ("many_lights_8_attenuated.json", "three_objects_3_point_lights.json"):
        for shading in ("fragment", "vertex"):
            scene = replace(load_scene(SCENE.parent / name), shading=shading)
            plans = {"block": plan_render(scene, args.size), "texture": plan_render(scene, args.size, block_lights=0)}
            s = timed(renderer, plans, args)
            block, texture = s["block"], s["texture"]
            print(f"| {name}, per {shading} | {block.wall.median:.1f} | {texture.wall.median:.1f} | "
                  f"{texture.wall.median / block.wall.median:.2f}, {texture.cpu.median / block.cpu.median:.2f} |")


def every_against_strongest(renderer: Renderer, scene, args: argparse.Namespace
                            ) -> tuple[dict[str, RenderPlan], dict[str, float], dict[str, FrameStats]]:
    """Section 1 on ``scene``: the plans, the seconds each shading's planning took, the frame statistics."""
    plans, planned = {}, {}
    for shading in ("fragment", "vertex"):
        shaded = replace(scene, shading=shading)
        start = time.perf_counter()
        plans[f"per {shading}, every light"] = plan_render(shaded, args.size)
        planned[shading] = time.perf_counter() - start
        plans[f"per {shading}, 8 strongest per object"] = plan_render(shaded, args.size, strongest=8)
    return plans, planned, timed(renderer, plans, args)


def family(renderer: Renderer, args: argparse.Namespace) -> None:
    """Section 1 on the generated family: a row a scene, then the geometric mean and the worst."""
    print(f"generated family at {args.size[0]}x{args.size[1]}, {args.rounds} rounds x {args.frames} frames; "
          "every light / 8 strongest per object (wall, cpu)")
    print("| scene | lights (directional, point, spot) | per fragment | per vertex | planning s (fragment, vertex) |")
    print("|---|---|---|---|---|")
    ratios: dict[str, list[tuple[float, float]]] = {"fragment": [], "vertex": []}
    for seed in range(args.family):
        scene = parse_scene(family_scene(seed))
        _, planned, stats = every_against_strongest(renderer, scene, args)
        cells = []
        for shading, found in ratios.items():
            every, strongest = stats[f"per {shading}, every light"], stats[f"per {shading}, 8 strongest per object"]
            found.append((every.wall.median / strongest.wall.median, every.cpu.median / strongest.cpu.median))
            cells.append(f"{found[-1][0]:.2f}, {found[-1][1]:.2f}")
        spots = sum(l.is_spot for l in scene.lights)
        points = sum(l.type == "positional" for l in scene.lights) - spots
        print(f"| {seed} | {len(scene.lights)} ({len(scene.lights) - points - spots}, {points}, {spots}) | "
              f"{cells[0]} | {cells[1]} | {planned['fragment']:.1f}, {planned['vertex']:.1f} |")
    for shading, found in ratios.items():
        wall, cpu = np.array(found).T
        print(f"per {shading}: geometric mean {np.exp(np.log(wall).mean()):.2f}, {np.exp(np.log(cpu).mean()):.2f}; "
              f"worst {wall.max():.2f}, {cpu.max():.2f} (wall, cpu)")


def main() -> None:
    args = parse_args()
    scene = load_scene(SCENE)
    ctx = create_context()
    renderer = Renderer(ctx)
    if args.family:
        family(renderer, args)
        renderer.release()
        return
    plans, planned, stats = every_against_strongest(renderer, scene, args)
    print(f"{SCENE.name} at {args.size[0]}x{args.size[1]}, {args.rounds} rounds x {args.frames} frames, "
          f"GL renderer {ctx.info['GL_RENDERER']}; planning the lists took "
          + ", ".join(f"{seconds:.2f} s per {shading}" for shading, seconds in planned.items()))
    print("| case | median ms | min ms | cpu median ms | / 8 strongest (wall, cpu) |")
    print("|---|---|---|---|---|")
    for name, s in stats.items():
        base = stats[name.split(",")[0] + ", 8 strongest per object"]
        print(f"| {name} | {s.wall.median:.1f} | {s.wall.min:.1f} | {s.cpu.median:.1f} | "
              f"{s.wall.median / base.wall.median:.2f}, {s.cpu.median / base.cpu.median:.2f} |")

    block_against_texture(renderer, args)

    frame = renderer.render_plan(plan_render(scene, args.size, ids=True))
    assert frame.ids is not None
    lengths = list_lengths(plans["per fragment, every light"], frame.ids, eye_depth(scene, frame.ids))
    covered = frame.ids[..., 0] > 0
    print(f"lights in a covered pixel's list: mean {lengths[covered].mean():.2f}, "
          f"99th percentile {np.percentile(lengths[covered], 99):.0f}, max {lengths.max()}")
    for name in ("per vertex, every light", "per vertex, 8 strongest per object"):
        per_vertex = vertex_list_lengths(plans[name])
        print(f"lights a vertex loops over, {name.removeprefix('per vertex, ')}: mean {per_vertex.mean():.2f}, "
              f"99th percentile {np.percentile(per_vertex, 99):.0f}, max {per_vertex.max()}")
    rate, per_pixel, pixels = oracle_rate(scene, renderer, args.oracle_size)
    print(f"oracle at {args.oracle_size[0]}x{args.oracle_size[1]}: {pixels} covered pixels, "
          f"{per_pixel:.2f} lights evaluated a pixel, {rate / 1e6:.2f} M pixel-lights/s (one core)")
    if args.picture:
        image = renderer.render(scene, args.size, "f1").color
        write_picture(args.picture, image, lengths)
        print(f"wrote {args.picture}")
    renderer.release()


if __name__ == "__main__":
    main()
