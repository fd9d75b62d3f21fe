"""Frame-time benchmark: the lighting shader against a flat-colour shader, readback, and the oracle.

Measured (run as ``.venv/bin/python benchmarks/bench_frame.py [--size 1920x1080] [--frames 10] [--rounds 3]``;
``pygl-lighting bench`` times ours against real peers on a set of scenes, with the same timing loop):

1. ms per frame (``Renderer.draw`` + ``ctx.finish()``, no readback, f4 target without ids) for the
   default scene lit by its 2 lights, by its directional light only, and the same geometry with every
   material turned into emission only, which compiles the flat-colour variant (no lights, no
   varyings). lit/flat is the cost of the lighting itself; the rest (clears, rasterising, depth, the
   vertex stage) is common to both. And the 2-light scene with every diffuse term from a bilinear
   map and the same map modulating the result: textured/lit is the cost of the two samples.
2. readback: ``Renderer.render`` (draw + read colour and ids) against ``draw`` + finish, f4 with ids.
3. the float64 oracle ``reference_image``, single-threaded, as pixel-lights per second
   (covered pixels * lights / seconds), for 2 lights and 1 light, at the full and at half size.

Cases are interleaved round by round, so that noise from other processes hits them alike; medians
(and minima) are reported because frame times have a long upper tail on a shared machine, and
ratios of medians cancel what is common to the machine.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"  # before numpy is imported: the oracle is measured single-threaded

import argparse  # noqa: E402
import dataclasses  # noqa: E402
from collections.abc import Callable  # noqa: E402

import moderngl  # noqa: E402
import numpy as np  # noqa: E402

from pygl_lighting.arguments import parse_size  # noqa: E402
from pygl_lighting.bench.timing import Sample, Stats, interleave, time_frames  # noqa: E402
from pygl_lighting.gallery import data_file  # noqa: E402
from pygl_lighting.gl import Renderer, create_context  # noqa: E402
from pygl_lighting.interface import defines as variant_defines  # noqa: E402
from pygl_lighting.knobs import NEEDS_NORMAL, NEEDS_POSITION  # noqa: E402
from pygl_lighting.model import Material, MaterialSources, Scene, TextureMap  # noqa: E402
from pygl_lighting.oracle import reference_image  # noqa: E402
from pygl_lighting.scene_file import load_scene  # noqa: E402
from pygl_lighting.variant import variant_for  # noqa: E402

Size = tuple[int, int]


def parse_args() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=parse_size, default=(1920, 1080), metavar="WxH",
                        help="image size (default 1920x1080)")
    parser.add_argument("--frames", type=int, default=10, help="timed frames per case per round (default 10)")
    parser.add_argument("--rounds", type=int, default=3, help="interleaved rounds (default 3)")
    parser.add_argument("--oracle-runs", type=int, default=5, help="timed oracle runs per case (default 5)")
    return parser.parse_args()


def flat_twin(scene: Scene) -> Scene:
    """Same geometry; each material emits its diffuse colour and has no light-dependent term."""
    def flat(m: Material) -> Material:
        return Material(emission=m.diffuse, ambient=(0.0, 0.0, 0.0, 1.0),
                        diffuse=(0.0, 0.0, 0.0, m.diffuse[3]), specular=(0.0, 0.0, 0.0, 1.0))
    objects = tuple(dataclasses.replace(o, material=flat(o.material)) for o in scene.objects)
    return dataclasses.replace(scene, objects=objects)


def textured_twin(scene: Scene) -> Scene:
    """Same scene; every diffuse term from the checker map, which also modulates the result."""
    checker = TextureMap(data_file("checker.png"))
    return dataclasses.replace(scene, objects=tuple(dataclasses.replace(
        o, sources=MaterialSources(diffuse=checker), texture=checker) for o in scene.objects))


def one_light(scene: Scene) -> Scene:
    return dataclasses.replace(scene, lights=tuple(l for l in scene.lights if l.type == "directional"))


def show_variants(label: str, scene: Scene, flat: bool = False) -> None:
    """Print each object's fragment defines; for a flat scene, assert it really is the flat variant."""
    for obj in scene.objects:
        variant = variant_for(scene, obj)
        defines = variant_defines(variant)
        normal, position = NEEDS_NORMAL.holds(variant), NEEDS_POSITION.holds(variant)
        print(f"  {label:8s} {obj.name:7s} {defines} normal={normal} position={position}")
        if flat:
            for name in ("PGL_USE_AMBIENT", "PGL_USE_DIFFUSE", "PGL_USE_SPECULAR",
                         "PGL_NUM_DIRECTIONAL_LIGHTS", "PGL_NUM_POINT_LIGHTS"):
                assert defines[name] == 0, (obj.name, name, defines[name])
            assert defines["PGL_USE_EMISSION"] == 1 and not (normal or position)


def interleaved(cases: dict[str, Callable[[], object]], rounds: int, frames: int) -> dict[str, Stats]:
    """Each case run once (compiling programs, uploading meshes), then timed round by round: wall ms."""
    for action in cases.values():
        action()
    batches = {name: (lambda n, action=action: time_frames(action, n)) for name, action in cases.items()}
    return {name: _wall(samples) for name, samples in interleave(batches, rounds, frames).items()}


def _wall(samples: list[Sample]) -> Stats:
    return Stats.of([s.wall_ms for s in samples])


def draw_case(renderer: Renderer, ctx: moderngl.Context, scene: Scene, size: Size, ids: bool) -> Callable[[], None]:
    def frame() -> None:
        renderer.draw(scene, size, "f4", ids)
        ctx.finish()
    return frame


def print_row(name: str, stats: Stats) -> None:
    print(f"  {name:34s} {stats.median:9.2f} {stats.min:9.2f}")


def oracle_rate(scene: Scene, ids: np.ndarray, runs: int) -> tuple[float, float]:
    """(median seconds, pixel-lights per second) of reference_image on this coverage."""
    seconds = _wall(time_frames(lambda: reference_image(scene, ids), runs)).median / 1e3
    covered = int(np.count_nonzero(ids[..., 0]))
    return seconds, covered * len(scene.lights) / seconds


def main() -> None:
    args = parse_args()
    size: Size = args.size
    ctx = create_context()
    renderer = Renderer(ctx)
    lit2 = load_scene()
    lit1, flat, textured = one_light(lit2), flat_twin(lit2), textured_twin(lit2)
    print(f"GL_RENDERER: {ctx.info['GL_RENDERER']}  (backend {ctx.extra['backend']}); "
          f"os.cpu_count() = {os.cpu_count()}")
    print(f"size {size[0]}x{size[1]}, {args.rounds} interleaved rounds x {args.frames} frames per case\n")
    print("Variants (fragment defines per object):")
    show_variants("lit 2L", lit2)
    show_variants("lit 1L", lit1)
    show_variants("flat", flat, flat=True)

    frames = interleaved({
        "(a) lit, 2 lights": draw_case(renderer, ctx, lit2, size, False),
        "(b) flat (emission only)": draw_case(renderer, ctx, flat, size, False),
        "(c) lit, 1 light (directional)": draw_case(renderer, ctx, lit1, size, False),
        "(d) lit, 2 lights, 2 maps": draw_case(renderer, ctx, textured, size, False),
    }, args.rounds, args.frames)
    print("\n1. draw + finish, f4, no ids          median ms    min ms")
    for name, values in frames.items():
        print_row(name, values)
    med = {name: stats.median for name, stats in frames.items()}
    flat_ms = med["(b) flat (emission only)"]
    print(f"  ratio lit/flat, 2 lights: {med['(a) lit, 2 lights'] / flat_ms:.2f}   "
          f"1 light: {med['(c) lit, 1 light (directional)'] / flat_ms:.2f}   "
          f"textured/lit, 2 lights: {med['(d) lit, 2 lights, 2 maps'] / med['(a) lit, 2 lights']:.2f}")

    readback = interleaved({
        "draw + finish": draw_case(renderer, ctx, lit2, size, True),
        "render (draw + readback)": lambda: renderer.render(lit2, size, "f4", ids=True),
    }, args.rounds, args.frames)
    print("\n2. readback, f4 + ids, 2 lights       median ms    min ms")
    for name, values in readback.items():
        print_row(name, values)
    cost = readback["render (draw + readback)"].median - readback["draw + finish"].median
    print(f"  readback cost (difference of medians): {cost:.2f} ms")

    print(f"\n3. oracle reference_image, 1 thread, median of {args.oracle_runs}")
    print(f"  {'case':22s} {'covered px':>10s} {'s/image':>8s} {'Mpixel-lights/s':>16s}")
    for scale in (1, 2):
        sub = (size[0] // scale, size[1] // scale)
        ids = renderer.render(lit2, sub, "f4", ids=True).ids
        assert ids is not None
        for scene in (lit2, lit1):
            seconds, rate = oracle_rate(scene, ids, args.oracle_runs)
            label = f"{sub[0]}x{sub[1]}, {len(scene.lights)} light(s)"
            print(f"  {label:22s} {np.count_nonzero(ids[..., 0]):10d} {seconds:8.3f} {rate / 1e6:16.2f}")


if __name__ == "__main__":
    main()
