"""What an error budget buys on the bench scenes: the render ``--budget`` chooses against per fragment.

For each scene of the bench set (or the files given) at its size, the budget's choice (measured, or
from the cache; per object, how many triangles each frequency shades), then the chosen render and
the per-fragment render timed interleaved round by round (draw + glFinish, readback excluded, as the
bench does), and the chosen render held to the budget against the ideal (``check --budget``). Prints
a markdown table; docs/tradeoff.md holds the measured one.

    .venv/bin/python benchmarks/budget_speedup.py [--budget 1lsb] [--frames 5] [--rounds 5] [SCENE ...]
"""

from __future__ import annotations

import argparse
from functools import partial

from pygl_lighting.arguments import whole_number
from pygl_lighting.bench.engines import OursEngine
from pygl_lighting.bench.scenes import from_files, load_set
from pygl_lighting.bench.timing import FrameStats, interleave, time_frames
from pygl_lighting.model import ErrorBudget, Scene, with_shading
from pygl_lighting.tradeoff.budget import Choice, budget_scene, check_budget, choose_for
from pygl_lighting.tradeoff.sweep import render_ideal


def _chosen(scene: Scene, choice: Choice) -> str:
    """Each object's frequency, or its triangles' counts by frequency where they take several."""
    return ", ".join(f"{obj.name} {chosen.shading}" if chosen.shading is not None else
                     f"{obj.name} " + " / ".join(f"{shading} {count}" for shading, count in chosen.counts.items())
                     for obj, chosen in zip(scene.objects, choice.objects))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenes", nargs="*", help="scene files (default: the bench set)")
    parser.add_argument("--budget", type=ErrorBudget.parse, default=ErrorBudget("lsb", 1.0))
    parser.add_argument("--frames", type=whole_number(1), default=5)
    parser.add_argument("--rounds", type=whole_number(1), default=5)
    args = parser.parse_args()
    engine = OursEngine()  # the bench's own frame: draw + glFinish, RGBA8
    renderer = engine.renderer
    print(f"renderer: {renderer.ctx.info['GL_RENDERER']}; budget {args.budget}; "
          f"medians of {args.rounds} interleaved rounds x {args.frames} frames")
    print("| scene | size | chosen, per object (triangles) | per fragment ms (wall / CPU) | budget ms (wall / CPU) "
          "| speedup (wall / CPU) | check --budget |")
    print("|---|---|---|---|---|---|---|")
    for bench in from_files(args.scenes, None) if args.scenes else load_set():
        ideal = render_ideal(renderer, bench.scene, bench.size)
        choice, _ = choose_for(renderer, bench.scene, bench.size, args.budget, ideal)
        chosen = budget_scene(bench.scene, choice)
        cases = {"fragment": with_shading(bench.scene, "fragment"), "budget": chosen}
        samples = interleave({name: partial(time_frames, partial(engine.frame, scene, bench.size))
                              for name, scene in cases.items()}, args.rounds, args.frames)
        fragment, budget = (FrameStats.of(samples[name]) for name in cases)
        verdict = check_budget(renderer, chosen, bench.size, ideal, args.budget)
        width, height = bench.size
        print(f"| {bench.name} | {width}×{height} | {_chosen(bench.scene, choice)} "
              f"| {fragment.wall.median:.1f} / {fragment.cpu.median:.1f} "
              f"| {budget.wall.median:.1f} / {budget.cpu.median:.1f} "
              f"| {fragment.wall.median / budget.wall.median:.2f}× / {fragment.cpu.median / budget.cpu.median:.2f}× "
              f"| {'PASS' if verdict.passed else 'FAIL'} ({verdict.rgba8.max_lsb} LSB max, "
              f"{verdict.rgba8.over_1_lsb} pixels over 1) |", flush=True)


if __name__ == "__main__":
    main()
