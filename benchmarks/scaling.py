"""How cost grows: ms per frame against triangles, pixels and lights (ours per vertex, per fragment
and within the error budget 1lsb; fixed-function GL and VTK where they apply), the log-log slope of
each curve, and the time to the first frame of a new scene and of a new variant.

Writes DIR/scaling.json, scaling.md and scaling.png (log-log, a panel per axis). The defaults are
the full ranges; give shorter ones for a smoke run:

    .venv/bin/python benchmarks/scaling.py [--triangles 1000,10000,100000,1000000]
        [--sizes 256x256,512x512,1280x720,1920x1080,3840x2160] [--lights 1,4,16,64,256,1024]
        [--frames 10] [--rounds 3] [--no-peers] [--no-budget] [-o scaling_results]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from pygl_lighting.arguments import parse_size, whole_number
from pygl_lighting.bench import scaling
from pygl_lighting.bench.scaling import BASE, axes, first_frames, markdown, measure_axis
from pygl_lighting.errors import PglError
from pygl_lighting.extras import require
from pygl_lighting.model import ErrorBudget


def _list(parse):
    def parse_list(text: str) -> list:
        return [parse(part) for part in text.split(",") if part] if text else []

    return parse_list


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--triangles", type=_list(whole_number(12)), default=[1_000, 10_000, 100_000, 1_000_000],
                        help="triangle counts of the sphere (comma-separated; empty: no triangle axis)")
    parser.add_argument("--sizes", type=_list(parse_size), default=[(256, 256), (512, 512), (1280, 720), (1920, 1080),
                                                                    (3840, 2160)],
                        help="image sizes, WxH comma-separated (empty: no pixel axis)")
    parser.add_argument("--lights", type=_list(whole_number(1)), default=[1, 4, 16, 64, 256, 1024],
                        help="light counts (comma-separated, at most 1024; empty: no light axis)")
    parser.add_argument("--frames", type=whole_number(1), default=10)
    parser.add_argument("--rounds", type=whole_number(1), default=3)
    parser.add_argument("--no-peers", action="store_true", help="ours only")
    parser.add_argument("--no-budget", action="store_true", help="no budget curve (it renders the ideal per point)")
    parser.add_argument("-o", "--output", type=Path, default=Path("scaling_results"))
    args = parser.parse_args()
    try:
        require("matplotlib", "plots", "scaling.png")
        used = axes(args.triangles, args.sizes, args.lights)
        budget = None if args.no_budget else ErrorBudget.parse("1lsb")
        measured = {axis.name: measure_axis(axis, args.frames, args.rounds, not args.no_peers, budget)
                    for axis in used}
        engines = ("ours", *(() if args.no_peers else ("fixed-function", "vtk")))
        firsts, unavailable = first_frames(engines, BASE.size, BASE.triangles)
        args.output.mkdir(parents=True, exist_ok=True)
        settings = {"frames": args.frames, "rounds": args.rounds, "base": {"triangles": BASE.triangles,
                                                                           "size": list(BASE.size),
                                                                           "lights": BASE.lights}}
        scaling.write_json(scaling.to_json(measured, used, firsts, unavailable, settings), args.output / "scaling.json")
        text = markdown(measured, used, firsts, unavailable)
        scaling.write_text(text, args.output / "scaling.md")
        if used:
            scaling.plot(measured, used, args.output / "scaling.png")
    except (PglError, OSError) as exc:
        print(f"scaling.py: {exc}", file=sys.stderr)
        return 2
    print(text, end="")
    print(f"wrote {args.output / 'scaling.json'}, scaling.md" + (", scaling.png" if used else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
