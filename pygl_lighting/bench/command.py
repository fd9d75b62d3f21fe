"""The ``pygl-lighting bench`` subcommand: its options and what it does with them."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..arguments import parse_size, whole_number
from .family import FAMILY_COUNT, FAMILY_SEED

if TYPE_CHECKING:
    from .scenes import BenchScene

DEFAULT_OUTPUT = Path("bench_results")


def add_parser(commands: Any) -> None:
    """Add ``bench`` to the CLI's subcommands."""
    bench = commands.add_parser(
        "bench", help="time ours per vertex and per fragment on a set of scenes, against real peers (--peers)",
        description="Time frames (draw + glFinish, RGBA8, readback excluded) of each case on each scene, "
                    "the cases interleaved round by round; median and min per case. Without scenes: the "
                    "benchmark set in benchmarks/scenes/. With --peers, also real fixed-function OpenGL "
                    "(on EGL's compatibility profile, as ours, and on OSMesa's) and VTK (pip install "
                    "'pygl_lighting[bench]') on the same meshes and camera; a peer whose image is more than "
                    "1 LSB from ours is marked, not timed.")
    bench.add_argument("scenes", nargs="*", metavar="SCENE", help="scene files (default: the benchmark set)")
    bench.add_argument("--frames", type=whole_number(1), default=20, metavar="N",
                       help="timed frames per case per round (default 20)")
    bench.add_argument("--rounds", type=whole_number(1), default=3, metavar="R", help="interleaved rounds (default 3)")
    bench.add_argument("--size", type=parse_size, default=None, metavar="WxH",
                       help="image size for every scene (default: the set's size per scene; 960x540 for files)")
    bench.add_argument("--peers", action="store_true", help="also time fixed-function OpenGL and VTK")
    bench.add_argument("--skips", action="store_true",
                       help="also time ours without each of its skips (light, view and back-face culling)")
    bench.add_argument("--family", action="store_true",
                       help="run the generated family instead of the set: scenes like users' drawn from a fixed "
                            "seed, written into DIR/family/ (benchmarks/README.md states the distributions)")
    bench.add_argument("--family-count", type=whole_number(1), default=None, metavar="N",
                       help=f"with --family, its first N scenes (default {FAMILY_COUNT})")
    bench.add_argument("--family-seed", type=whole_number(0), default=None, metavar="S",
                       help=f"with --family, the seed it is drawn from (default {FAMILY_SEED})")
    bench.add_argument("-o", "--output", type=Path, default=DEFAULT_OUTPUT, metavar="DIR",
                       help=f"folder for bench.json, bench.md and bench.png (default {DEFAULT_OUTPUT})")


def run(args: argparse.Namespace) -> int:
    """Run the bench as ``args`` say; write the files; print the summary."""
    from ..extras import require
    from . import BenchError
    from .report import summary_text, write_chart, write_json, write_markdown
    from .run import run_bench

    if args.output.exists() and not args.output.is_dir():
        raise BenchError(f"-o: {args.output}: is not a folder")
    if args.family and args.scenes:
        raise BenchError("--family: give scene files or --family, not both")
    for option, value in (("--family-count", args.family_count), ("--family-seed", args.family_seed)):
        if value is not None and not args.family:
            raise BenchError(f"{option}: only with --family")
    require("matplotlib", "plots", "bench's chart (bench.png)")
    scenes = _scenes(args)
    try:
        result = run_bench(scenes, args.frames, args.rounds, args.peers, _progress_bar(), args.skips)
    except MemoryError:
        raise BenchError("out of memory; try a smaller --size") from None
    try:
        args.output.mkdir(parents=True, exist_ok=True)
        for name, write in (("bench.json", write_json), ("bench.md", write_markdown), ("bench.png", write_chart)):
            write(result, args.output / name)
    except OSError as exc:
        raise BenchError(f"-o: {args.output}: cannot write ({exc.strerror or exc})") from None
    print(summary_text(result))
    print(f"wrote {args.output / 'bench.json'}, bench.md, bench.png")
    return 0


def _scenes(args: argparse.Namespace) -> list[BenchScene]:
    """The scenes ``args`` name: the files, the generated family (written under the output folder), or the set."""
    from . import BenchError
    from .family import generate_family
    from .scenes import from_files, load_set

    if args.scenes:
        return from_files(args.scenes, args.size)
    if not args.family:
        return load_set(size=args.size)
    folder = args.output / "family"
    try:
        set_file = generate_family(folder, args.family_count or FAMILY_COUNT,
                                   FAMILY_SEED if args.family_seed is None else args.family_seed)
    except OSError as exc:
        raise BenchError(f"-o: {folder}: cannot write the family ({exc.strerror or exc})") from None
    return load_set(set_file, size=args.size)


def _progress_bar() -> Callable[[str, int], Any] | None:
    """tqdm's bars on stderr (the bench extra), or none without tqdm."""
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return lambda description, total: tqdm(desc=description, total=total, unit="step", leave=False)
