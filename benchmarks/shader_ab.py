"""Shader pack A/B: the same scene drawn by two or more shader packs, frame by frame, in one process.

Run as ``.venv/bin/python benchmarks/shader_ab.py [SCENE] PACK PACK [...] [--size WxH]
[--shading fragment|vertex|hybrid] [--specular-model blinn-phong|phong] [--frames N]``, where a
PACK is a folder holding the shipped pairs (a checkout's ``shaders/``, e.g. of ``git worktree add``
of an older commit). The host (plan, variants, uniforms) is this checkout's; each pack gets a
renderer of its own on one context, and the packs' frames alternate (ABAB..., BABA... in the next
frame), so that the machine's load drifts alike on all of them. Each frame is ``Renderer.draw`` +
``ctx.finish()`` into RGBA8; its time is the process CPU time. Run with ``LP_NUM_THREADS=0`` for
llvmpipe's rasteriser in the timed thread.

Reported per pack: the median ms and the median of its per-frame ratios to the first pack's frame
drawn beside it (the paired ratio, steadier than a ratio of medians on a shared machine).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import NoReturn

from pygl_lighting.arguments import parse_size
from pygl_lighting.bench.cases import Case
from pygl_lighting.errors import PglError
from pygl_lighting.gl import Renderer, create_context
from pygl_lighting.gl.programs import ProgramCache
from pygl_lighting.scene_file import load_scene
from pygl_lighting.shaders import SHADER_PAIRS


def parse_args() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="+", type=Path, metavar="[SCENE] PACK",
                        help="a scene file (optional; the built-in scene otherwise), then two or more packs")
    parser.add_argument("--size", type=parse_size, default=(960, 540), metavar="WxH", help="default 960x540")
    parser.add_argument("--shading", choices=tuple(SHADER_PAIRS), default="fragment")
    parser.add_argument("--specular-model", choices=("blinn-phong", "phong"), default="blinn-phong")
    parser.add_argument("--frames", type=int, default=20, help="timed frames per pack (default 20)")
    return parser.parse_args()


def fail(message: str) -> NoReturn:
    print(f"shader_ab.py: {message}", file=sys.stderr)
    sys.exit(2)


def pack_reader(pack: Path) -> Callable[[str], str]:
    """The file reader of the pack in ``pack``; fails with one line if it lacks a shipped file."""
    missing = [name for pair in SHADER_PAIRS.values() for name in pair if not (pack / name).is_file()]
    if missing:
        fail(f"{pack}: not a shader pack (no {', '.join(missing)})")
    return lambda name: (pack / name).read_text(encoding="utf-8")


def main() -> None:
    args = parse_args()
    paths = list(args.paths)
    scene_path = paths.pop(0) if paths[0].is_file() else None
    if len(paths) < 2 or args.frames < 1:
        fail("give two or more packs and --frames of at least 1")
    readers = [pack_reader(pack) for pack in paths]
    case = Case("A/B", "ours", args.shading, args.specular_model)
    try:
        scene = case.scene(load_scene(scene_path))
        ctx = create_context()
        renderers = []
        for read in readers:
            renderer = Renderer(ctx)
            renderer.programs = ProgramCache(ctx, read=read)
            renderer.draw(scene, args.size, "f1")  # compiles, uploads, plans: not timed
            ctx.finish()
            renderers.append(renderer)
    except PglError as exc:
        fail(str(exc))
    times: list[list[float]] = [[] for _ in renderers]
    for frame in range(args.frames):
        order = range(len(renderers)) if frame % 2 == 0 else reversed(range(len(renderers)))
        for i in order:
            start = time.process_time()
            renderers[i].draw(scene, args.size, "f1")
            ctx.finish()
            times[i].append((time.process_time() - start) * 1e3)
    print(f"{scene_path or 'built-in scene'}, {args.size[0]}x{args.size[1]}, {args.shading}, "
          f"{args.specular_model}, {args.frames} frames a pack (process CPU ms)")
    for pack, pack_times in zip(paths, times):
        paired = statistics.median(t / t0 for t, t0 in zip(pack_times, times[0]))
        print(f"  {pack!s:40s} median {statistics.median(pack_times):8.2f}  paired ratio {paired:.3f}")


if __name__ == "__main__":
    main()
